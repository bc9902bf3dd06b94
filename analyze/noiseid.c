/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * noiseid.c - power-law noise identification (lag-1 autocorrelation) and
 * the IEEE 952/647 five-term gyro model: slope reading and NNLS fit.
 * See noiseid.h.
 */
#include "noiseid.h"
#include "ksum.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MIN_AVERAGES 32
#define NOISEID_MIN_EDF 10
#define BI_FACTOR 0.6642824702679861 /* sqrt(2 ln 2 / pi) */

/*
 * The m-averages the identification looks at, NAN between runs of
 * consecutive ones.  Long records are sampled: at most NOISEID_BLOCKS
 * blocks of NOISEID_BLOCK consecutive averages spread evenly over the
 * record (the lag-1 estimate then has a standard error of ~0.008, far
 * below the 0.25 steps it must resolve).  *nv counts the averages kept.
 */
#define NOISEID_BLOCK 1024
#define NOISEID_BLOCKS 16

static double *averages(const struct allan *a, size_t m, struct noiseid_work *w, size_t *len,
			size_t *nv)
{
	struct allan_info in;
	size_t total = 0, stride, k = 0, g = 0, need;
	double *v, scale;

	allan_get_info(a, &in);
	scale = 1 / (m * in.tau0);
	for (size_t s = 0; s < in.n_segments; s++) {
		size_t L;
		allan_segment(a, s, &L, NULL);
		total += (L - 1) / m;
	}
	stride = total > (size_t)NOISEID_BLOCK * NOISEID_BLOCKS ? total / NOISEID_BLOCKS
								: total + 1;
	/* values kept, plus one separator per block and per segment */
	need = (stride > total ? total : NOISEID_BLOCK * NOISEID_BLOCKS) + NOISEID_BLOCKS +
	       in.n_segments + 1;
	if (w->cap < need) {
		free(w->v);
		w->v = dl_malloc(need * sizeof *w->v);
		w->cap = need;
	}
	v = w->v;
	*nv = 0;
	for (size_t s = 0; s < in.n_segments; s++) {
		size_t L;
		const double *x = allan_segment(a, s, &L, NULL);
		size_t K = (L - 1) / m;

		/* blocks [q stride, q stride + BLOCK) of the global index g */
		for (size_t q = 0; q < (stride > total ? 1 : NOISEID_BLOCKS); q++) {
			size_t b0 = stride > total ? 0 : q * stride;
			size_t b1 = stride > total ? total : b0 + NOISEID_BLOCK;
			size_t j0 = b0 > g ? b0 - g : 0, j1 = b1 > g ? b1 - g : 0;

			if (j1 > K)
				j1 = K;
			for (size_t j = j0; j < j1; j++)
				v[k++] = (x[(j + 1) * m] - x[j * m]) * scale;
			if (j1 > j0) {
				*nv += j1 - j0;
				v[k++] = NAN;
			}
		}
		g += K;
	}
	*len = k;
	return v;
}

/* Sums over one run v[0..n) of values, four partial sums each (so the
 * adds do not wait on each other): of (v_i - mean)^2 and of the
 * neighbour products (v_i - mean)(v_{i+1} - mean). */
static void run_moments(const double *v, size_t n, double mean, double *den, double *num)
{
	double d[4] = { 0 }, c[4] = { 0 };
	size_t i = 0;

	for (; i + 5 <= n; i += 4)
		for (int k = 0; k < 4; k++) {
			double a = v[i + k] - mean;

			d[k] += a * a;
			c[k] += a * (v[i + k + 1] - mean);
		}
	for (; i < n; i++) {
		double a = v[i] - mean;

		d[0] += a * a;
		if (i + 1 < n)
			c[0] += a * (v[i + 1] - mean);
	}
	*den += (d[0] + d[1]) + (d[2] + d[3]);
	*num += (c[0] + c[1]) + (c[2] + c[3]);
}

/* end of the run of values that starts at i (four at a time first) */
static size_t run_end(const double *v, size_t i, size_t len)
{
	while (i + 4 <= len && !(isnan(v[i]) | isnan(v[i + 1]) | isnan(v[i + 2]) | isnan(v[i + 3])))
		i += 4;
	while (i < len && !isnan(v[i]))
		i++;
	return i;
}

/* lag-1 autocorrelation over pairs that are both present: runs of values
 * between NANs (at most a block), plain sums inside a run, compensated
 * across runs */
static double lag1(const double *v, size_t len)
{
	struct ksum ms = { 0, 0 };
	double mean, num = 0, den = 0;
	size_t n = 0;

	for (size_t i = 0, e; i < len; i = e + 1) {
		e = run_end(v, i, len);
		ksum_add(&ms, sum4(v + i, e - i));
		n += e - i;
	}
	mean = ksum_value(&ms) / n;
	for (size_t i = 0, e; i < len; i = e + 1) {
		e = run_end(v, i, len);
		run_moments(v + i, e - i, mean, &den, &num);
	}
	return den > 0 ? (double)(num / den) : 0;
}

/* first differences in place, within segments; returns the new count */
static size_t difference(double *v, size_t len)
{
	size_t n = 0;

	for (size_t i = 0; i < len; i++) {
		if (isnan(v[i]))
			continue;
		if (i + 1 < len && !isnan(v[i + 1])) {
			v[i] = v[i + 1] - v[i];
			n++;
		} else {
			v[i] = NAN;
		}
	}
	return n;
}

void noiseid_work_release(struct noiseid_work *w)
{
	if (w) {
		free(w->v);
		w->v = NULL;
		w->cap = 0;
	}
}

/* Divides the averages by the largest of them: the lag-1 autocorrelation
 * does not change, and its sums of products cannot overflow (a series of
 * +-1e300 made them inf and the ratio NAN). */
static void normalise(double *v, size_t len)
{
	double big = 0;

	for (size_t i = 0; i < len; i++)
		if (fabs(v[i]) > big)
			big = fabs(v[i]);
	if (big > 0 && isfinite(big))
		for (size_t i = 0; i < len; i++)
			v[i] /= big;
}

int noiseid_alpha(const struct allan *a, size_t m, int dmax, int *alpha, struct noiseid_work *w,
		  struct dl_err *err)
{
	struct noiseid_work own = { NULL, 0 };
	size_t len, nv;
	double *v = averages(a, m, w ? w : &own, &len, &nv);
	int d = 0, rc = 0;

	normalise(v, len);

	for (;;) {
		double r1, rho;

		if (nv < MIN_AVERAGES) {
			rc = dl_fail(err, DL_EINVAL,
				     "%zu averages at m = %zu: too few "
				     "to identify the noise",
				     nv, m);
			break;
		}
		r1 = lag1(v, len);
		rho = r1 / (1 + r1);
		if (isnan(rho)) {
			rc = dl_fail(err, DL_EINVAL,
				     "averages at m = %zu are not finite: "
				     "cannot identify the noise",
				     m);
			break;
		}
		/* r1 = -1 (a strictly alternating series) gives -inf: the
		 * bluest noise there is, alpha = 2 */
		rho = fmax(rho, -1.0);
		if (rho < 0.25 || d >= dmax) {
			*alpha = (int)(-lround(2 * rho)) - 2 * d;
			break;
		}
		nv = difference(v, len);
		d++;
	}
	noiseid_work_release(&own);
	return rc;
}

/* ---- the five-term model ---- */

static const char *const term_names[NOISE_NTERMS] = { "quantization", "angle random walk",
						      "bias instability", "rate random walk",
						      "rate ramp" };
static const char *const term_units[NOISE_NTERMS] = { "arcsec", "deg/sqrt(h)", "deg/h",
						      "deg/h/sqrt(h)", "deg/h/h" };
static const double term_slope[NOISE_NTERMS] = { -1, -0.5, 0, 0.5, 1 };

const char *noiseid_term_name(enum noise_term t)
{
	return (unsigned)t < NOISE_NTERMS ? term_names[t] : "?";
}

const char *noiseid_term_unit(enum noise_term t)
{
	return (unsigned)t < NOISE_NTERMS ? term_units[t] : "?";
}

/* ADEV in deg/h at tau s; 1 deg/h x 1 s = 1 arcsec, 1 h = 3600 s */
double noiseid_term_adev(enum noise_term t, double c, double tau)
{
	switch (t) {
	case NOISE_Q: return sqrt(3.0) * c / tau;
	case NOISE_ARW: return c * 60.0 / sqrt(tau);
	case NOISE_BI: return BI_FACTOR * c;
	case NOISE_RRW: return c * sqrt(tau / 3600.0 / 3.0);
	case NOISE_RAMP: return c * (tau / 3600.0) / M_SQRT2;
	default: return NAN;
	}
}

static void model_clear(struct noise_model *out)
{
	for (int t = 0; t < NOISE_NTERMS; t++)
		out->coef[t] = out->sigma[t] = out->tau_read[t] = NAN;
}

/* local log-log slope at point i (mean of the two neighbouring chords) */
static double local_slope(const struct allan_point *p, size_t n, size_t i)
{
	double s = 0;
	int k = 0;

	if (i > 0) {
		s += log(p[i].dev / p[i - 1].dev) / log(p[i].tau / p[i - 1].tau);
		k++;
	}
	if (i + 1 < n) {
		s += log(p[i + 1].dev / p[i].dev) / log(p[i + 1].tau / p[i].tau);
		k++;
	}
	return k ? s / k : NAN;
}

static double rel_halfwidth(const struct allan_point *p)
{
	return isfinite(p->lo) && isfinite(p->hi) ? 0.5 * (p->hi - p->lo) / p->dev : NAN;
}

/* usable for reading: a positive point with enough degrees of freedom */
static bool readable(const struct allan_point *p)
{
	return p->dev > 0 && p->edf >= NOISEID_MIN_EDF;
}

/* Bias instability: the minimum of the readable part of the curve, if the
 * curve turns up after it significantly (a later point's lower confidence
 * bound above the minimum; else the floor is not reached, or it is noise)
 * and its local slope is within 1/4 of flat. */
static void read_floor(const struct allan_point *pts, size_t n, struct noise_model *out)
{
	size_t best = n;
	bool rises = false;

	for (size_t i = 0; i < n; i++)
		if (readable(&pts[i]) && (best == n || pts[i].dev < pts[best].dev))
			best = i;
	for (size_t i = best + 1; i < n && best < n; i++)
		rises |= readable(&pts[i]) && pts[i].lo > pts[best].dev;
	if (best == n || !rises || fabs(local_slope(pts, n, best)) > 0.25)
		return;
	out->coef[NOISE_BI] = pts[best].dev / BI_FACTOR;
	out->sigma[NOISE_BI] = out->coef[NOISE_BI] * rel_halfwidth(&pts[best]);
	out->tau_read[NOISE_BI] = pts[best].tau;
}

void noiseid_read_slopes(const struct allan_point *pts, size_t n, struct noise_model *out)
{
	model_clear(out);
	for (int t = 0; t < NOISE_NTERMS; t++) {
		double lsum = 0, wsum = 0, best_edf = -1, best_rel = NAN, best_tau = NAN;
		int k = 0;

		if (t == NOISE_BI)
			continue;
		for (size_t i = 0; i < n; i++) {
			/* points with few degrees of freedom have slopes that
			 * wander by chance: they are not read */
			if (!readable(&pts[i]) ||
			    fabs(local_slope(pts, n, i) - term_slope[t]) > 0.125)
				continue;
			/* weighted by EDF: the best-determined points lead */
			lsum += pts[i].edf * log(pts[i].dev / noiseid_term_adev(t, 1, pts[i].tau));
			wsum += pts[i].edf;
			if (pts[i].edf > best_edf) {
				best_edf = pts[i].edf;
				best_rel = rel_halfwidth(&pts[i]);
				best_tau = pts[i].tau;
			}
			k++;
		}
		if (k < 2)
			continue;
		out->coef[t] = exp(lsum / wsum);
		out->sigma[t] = out->coef[t] * best_rel;
		out->tau_read[t] = best_tau;
	}
	read_floor(pts, n, out);
}

/* Solves the k x k system G th = h (Gauss-Jordan, partial pivoting) and
 * leaves G^-1 in inv.  Returns false if singular. */
static bool solve(int k, double G[5][5], double h[5], double th[5], double inv[5][5])
{
	double A[5][10];

	for (int i = 0; i < k; i++)
		for (int j = 0; j < 2 * k; j++)
			A[i][j] = j < k ? G[i][j] : (j - k == i);
	for (int c = 0; c < k; c++) {
		int p = c;
		for (int r = c + 1; r < k; r++)
			if (fabs(A[r][c]) > fabs(A[p][c]))
				p = r;
		if (fabs(A[p][c]) < 1e-300)
			return false;
		for (int j = 0; j < 2 * k; j++) {
			double t = A[c][j];
			A[c][j] = A[p][j];
			A[p][j] = t;
		}
		for (int r = 0; r < k; r++) {
			double f;
			if (r == c)
				continue;
			f = A[r][c] / A[c][c];
			for (int j = 0; j < 2 * k; j++)
				A[r][j] -= f * A[c][j];
		}
	}
	for (int i = 0; i < k; i++) {
		th[i] = 0;
		for (int j = 0; j < k; j++) {
			inv[i][j] = A[i][k + j] / A[i][i];
			th[i] += inv[i][j] * h[j];
		}
	}
	return true;
}

struct fit_data {
	size_t n;
	double *A; /* n x 5, weighted and column-scaled */
	double *b; /* n */
	double scale[NOISE_NTERMS];
};

/* Least squares on the columns in `set` (bit mask).  Returns the residual
 * sum of squares, or INFINITY if the solution is not >= 0. */
static double fit_subset(const struct fit_data *f, unsigned set, double th_out[5],
			 double var_out[5])
{
	int idx[5], k = 0;
	double G[5][5] = { { 0 } }, h[5] = { 0 }, th[5], inv[5][5];
	double rss = 0;

	for (int t = 0; t < NOISE_NTERMS; t++)
		if (set & (1u << t))
			idx[k++] = t;
	for (size_t i = 0; i < f->n; i++) {
		const double *row = f->A + i * NOISE_NTERMS;
		for (int r = 0; r < k; r++) {
			h[r] += row[idx[r]] * f->b[i];
			for (int c = 0; c < k; c++)
				G[r][c] += row[idx[r]] * row[idx[c]];
		}
	}
	if (!solve(k, G, h, th, inv))
		return INFINITY;
	for (int r = 0; r < k; r++)
		if (th[r] < 0)
			return INFINITY;
	for (size_t i = 0; i < f->n; i++) {
		double e = -f->b[i];
		for (int r = 0; r < k; r++)
			e += th[r] * f->A[i * NOISE_NTERMS + idx[r]];
		rss += e * e;
	}
	for (int t = 0; t < NOISE_NTERMS; t++)
		th_out[t] = var_out[t] = 0;
	for (int r = 0; r < k; r++) {
		th_out[idx[r]] = (double)th[r];
		var_out[idx[r]] = (double)inv[r][r];
	}
	return (double)rss;
}

int noiseid_fit(const struct allan_point *pts, size_t n, struct noise_model *out,
		struct dl_err *err)
{
	struct fit_data f = { 0 };
	double best = INFINITY, th[5], var[5], bth[5] = { 0 }, bvar[5] = { 0 };

	model_clear(out);
	f.A = dl_calloc(n ? n : 1, NOISE_NTERMS * sizeof *f.A);
	f.b = dl_calloc(n ? n : 1, sizeof *f.b);
	for (size_t i = 0; i < n; i++) {
		/* relative residual (model - s2) / s2 weighted by sqrt(edf / 2) */
		double s2 = pts[i].dev * pts[i].dev, w;

		if (!(s2 > 0) || !(pts[i].edf > 0))
			continue;
		w = sqrt(pts[i].edf / 2) / s2;
		for (int t = 0; t < NOISE_NTERMS; t++) {
			double g = noiseid_term_adev(t, 1, pts[i].tau);
			f.A[f.n * NOISE_NTERMS + t] = g * g * w;
		}
		f.b[f.n++] = sqrt(pts[i].edf / 2);
	}
	if (f.n < 2) {
		free(f.A);
		free(f.b);
		return dl_fail(err, DL_EINVAL, "%zu usable points: the model fit needs 2", f.n);
	}
	/* scale columns to unit norm so the normal equations are balanced */
	for (int t = 0; t < NOISE_NTERMS; t++) {
		double s = 0;
		for (size_t i = 0; i < f.n; i++)
			s += (double)f.A[i * NOISE_NTERMS + t] * f.A[i * NOISE_NTERMS + t];
		f.scale[t] = s > 0 ? (double)sqrt(s) : 1;
		for (size_t i = 0; i < f.n; i++)
			f.A[i * NOISE_NTERMS + t] /= f.scale[t];
	}
	for (unsigned set = 1; set < (1u << NOISE_NTERMS); set++) {
		double r = fit_subset(&f, set, th, var);
		if (r < best) {
			best = r;
			memcpy(bth, th, sizeof th);
			memcpy(bvar, var, sizeof var);
		}
	}
	for (int t = 0; t < NOISE_NTERMS; t++) {
		double theta = bth[t] / f.scale[t], sd = sqrt(bvar[t]) / f.scale[t];

		out->coef[t] = sqrt(theta);
		/* delta method: d sqrt(theta) = d theta / (2 sqrt(theta)) */
		out->sigma[t] = theta > 0 ? sd / (2 * out->coef[t]) : NAN;
	}
	free(f.A);
	free(f.b);
	return isfinite(best) ? 0 : dl_fail(err, DL_EINVAL, "the model fit found no solution");
}
