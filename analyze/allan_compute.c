/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * allan_compute.c - a whole Allan curve (allan_compute, see allan.h): the
 * deviations at a list of factors, then per tau the power-law noise type
 * (analyze/noiseid.h), the EDF and the confidence interval, on the
 * process's worker pool.  The noise ID runs in the threads of the sums as
 * they come free; the intervals follow once the noise type of every tau
 * is known (a tau where the ID fails takes its neighbour's).  It sits
 * above allan.c, which computes one deviation at a time, because the
 * noise ID reads the phase that allan.c keeps (allan_priv.h says why the
 * files are split).
 */
#include "allan_priv.h"
#include "chisq.h"
#include "noiseid.h"
#include "../common/workers.h"

#include <math.h>
#include <string.h>

/* A parallel for over point indices. */
struct pfor {
	const struct allan *a;
	double tau0;
	enum allan_dev dev;
	struct allan_point *p;
	size_t n;
	double conf;
	void (*fn)(struct pfor *f, size_t k, struct noiseid_work *w);
	size_t next;       /* atomic */
	struct pfor *then; /* more work the same threads take on after this */
};

/* Runs f's items, then those of f->then ..., sharing the scratch memory. */
static void pfor_drain(struct pfor *f, struct noiseid_work *w)
{
	for (; f; f = f->then) {
		size_t k;

		while ((k = __atomic_fetch_add(&f->next, 1, __ATOMIC_RELAXED)) < f->n)
			f->fn(f, k, w);
	}
}

static void pfor_worker(void *arg)
{
	struct noiseid_work w = { NULL, 0 };

	pfor_drain(arg, &w);
	noiseid_work_release(&w);
}

static void point_deviation(struct pfor *f, size_t k, struct noiseid_work *w)
{
	struct allan_point *p = &f->p[k];

	p->tau = p->m * f->tau0;
	p->dev = allan_deviation(f->a, f->dev, p->m, &p->n_terms);
}

static int diff_order(enum allan_dev dev)
{
	return dev == ALLAN_HDEV || dev == ALLAN_OHDEV ? 3 : 2;
}

/* noise ID; a failure (too few averages) is marked by alpha_measured */
static void point_noise(struct pfor *f, size_t k, struct noiseid_work *w)
{
	struct allan_point *p = &f->p[k];

	p->alpha_measured = noiseid_alpha(f->a, p->m, diff_order(f->dev) - 1, &p->alpha, w, NULL) ==
			    0;
}

static void point_interval(struct pfor *f, size_t k, struct noiseid_work *w)
{
	struct allan_point *p = &f->p[k];

	p->edf = allan_edf(f->a, f->dev, p->m, p->alpha);
	chisq_dev_interval(p->dev, p->edf, f->conf, &p->lo, &p->hi);
}

static void run_pfor(struct pfor *f, void (*fn)(struct pfor *, size_t, struct noiseid_work *),
		     int threads)
{
	f->fn = fn;
	f->next = 0;
	workers_run(pfor_worker, f, threads);
}

#define SERIAL_INTERVALS 8 /* fewer points (~5 us each): not worth a job */

/* alpha ranges the EDF method covers: alpha + 2d > 1 */
static int clamp_alpha(enum allan_dev dev, int alpha)
{
	int lo = dev == ALLAN_TOTDEV ? -2 : 2 - 2 * diff_order(dev);

	return alpha < lo ? lo : alpha > 2 ? 2 : alpha;
}

/* After the noise ID per tau: where it failed (too few averages) the last
 * identified alpha is carried on (white FM before the first); then EDF
 * and interval. */
static void add_intervals(struct pfor *f, int threads)
{
	int alpha = 0;

	for (size_t k = 0; k < f->n; k++) {
		if (f->p[k].alpha_measured)
			alpha = f->p[k].alpha;
		f->p[k].alpha = clamp_alpha(f->dev, alpha);
	}
	if (f->n > SERIAL_INTERVALS) {
		run_pfor(f, point_interval, threads);
		return;
	}
	for (size_t k = 0; k < f->n; k++)
		point_interval(f, k, NULL);
}

int allan_compute(const struct allan *a, enum allan_dev dev, const size_t *m, size_t nm,
		  const struct allan_opts *opts, struct allan_point *out, size_t *nout,
		  struct dl_err *err)
{
	struct allan_info info;
	struct pfor f, id;
	bool ci = !(opts && opts->no_ci);
	int threads = opts ? opts->threads : 1;
	double conf = opts && opts->confidence > 0 ? opts->confidence : erf(M_SQRT1_2);
	size_t k = 0;

	allan_get_info(a, &info);
	f = (struct pfor){ .a = a, .tau0 = info.tau0, .dev = dev, .p = out, .n = nm };
	id = (struct pfor){
		.a = a, .tau0 = info.tau0, .dev = dev, .p = out, .n = nm, .fn = point_noise
	};
	*nout = 0;
	if ((unsigned)dev >= ALLAN_NDEV)
		return dl_fail(err, DL_EUSAGE, "unknown deviation %d", (int)dev);
	if (!(conf > 0 && conf < 1))
		return dl_fail(err, DL_EUSAGE, "confidence %g is not in (0, 1)", conf);
	for (size_t i = 0; i < nm; i++)
		if (m[i] < 1 || (i && m[i] <= m[i - 1]))
			return dl_fail(err, DL_EUSAGE,
				       "averaging factors must be ascending and >= 1");
	memset(out, 0, nm * sizeof *out);
	for (size_t i = 0; i < nm; i++)
		out[i].m = m[i];
	/* the noise ID per tau runs in the same threads, after the sums */
	if (nm && (dev == ALLAN_OADEV || dev == ALLAN_OHDEV)) {
		allan_overlapping(a, dev, m, nm, out, threads, ci ? pfor_worker : NULL, &id);
	} else {
		f.then = ci ? &id : NULL;
		run_pfor(&f, point_deviation, threads);
	}
	for (size_t i = 0; i < nm; i++)
		if (out[i].n_terms >= 2) /* one term has no spread: as allantools */
			out[k++] = out[i];
	*nout = k;
	if (!ci) {
		for (size_t i = 0; i < k; i++)
			out[i].edf = out[i].lo = out[i].hi = NAN;
		return 0;
	}
	f.then = NULL;
	f.n = k;
	f.conf = conf;
	add_intervals(&f, threads);
	return 0;
}
