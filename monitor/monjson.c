/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * monjson.c - the monitor's answers (monitor.h, mon_route): the JSON
 * documents of formats/monitor-api.md rendered from the rings monstate.c
 * keeps.  Everything here reads memory only (no HDF5), so a request
 * costs microseconds whatever the run.
 *
 * Numbers are printed with 12 significant digits (the API promises
 * spectra equal to scipy's within 1e-6 relative, and %.12g keeps the
 * rounding a million times below that); NaN and infinities, which JSON
 * cannot say, are null.
 */
#include "monpriv.h"
#include "../analyze/peaks.h"
#include "../common/json.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MON_STALL_S 5.0 /* a live writer silent this long is "stalled" */

static void jnum(FILE *f, double x)
{
	if (isfinite(x))
		fprintf(f, "%.12g", x);
	else
		fputs("null", f);
}

static void jkey(FILE *f, const char *k)
{
	dl_json_string(f, k);
	fputc(':', f);
}

static void jstr(FILE *f, const char *k, const char *v)
{
	jkey(f, k);
	dl_json_string(f, v);
}

static FILE *begin(char **buf, size_t *len)
{
	FILE *f = open_memstream(buf, len);
	if (!f)
		abort(); /* only out of memory, which the library does not survive */
	return f;
}

static void finish(struct mon_reply *rep, int status, FILE *f, char *const *buf, const size_t *len)
{
	fclose(f);
	rep->status = status;
	rep->content_type = "application/json";
	rep->body = *buf;
	rep->len = *len;
}

static void error_reply(struct mon_reply *rep, int status, const char *msg)
{
	char *buf;
	size_t len;
	FILE *f = begin(&buf, &len);

	fputc('{', f);
	jstr(f, "error", msg);
	fputs("}\n", f);
	finish(rep, status, f, &buf, &len);
}

static void utc(FILE *f, const char *k, int64_t ns)
{
	char iso[40];

	jkey(f, k);
	if (!ns) {
		fputs("null", f);
		return;
	}
	dl_utc_format(ns, iso);
	dl_json_string(f, iso);
}

static const char *writer_state(const struct mon *m, double age_s)
{
	if (m->meta.closed_cleanly)
		return "finished";
	if (!m->writer_pid)
		return "stopped";
	return age_s > MON_STALL_S ? "stalled" : "writing";
}

static void group_name(int32_t group, char *buf, size_t n)
{
	rf_group_name(group, buf, n);
}

/* ---------------------------------------------------------- /api/status */

static void status_body(struct mon *m, FILE *f)
{
	const struct rf_meta *mt = &m->meta;
	double fs = mt->sample_rate_Hz;
	int64_t now = dl_realtime_ns();
	double age = mt->last_flush_unix_ns ? (double)(now - mt->last_flush_unix_ns) * 1e-9 : NAN;
	char name[32];

	fputs("{\"api\":1,", f);
	jstr(f, "file", m->path);
	fprintf(f, ",\"generation\":%llu,", (unsigned long long)m->generation);
	utc(f, "server_time_utc", now);
	fprintf(f, ",\"server_time_unix_ns\":%lld,\"writer\":{", (long long)now);
	jstr(f, "state", writer_state(m, age));
	fprintf(f, ",\"pid\":%d,", m->writer_pid);
	utc(f, "last_flush_utc", mt->last_flush_unix_ns);
	fprintf(f, ",\"last_flush_unix_ns\":%lld,\"last_flush_age_s\":",
		(long long)mt->last_flush_unix_ns);
	jnum(f, age);
	fprintf(f, "},\"closed_cleanly\":%s,\"sample_rate_Hz\":",
		mt->closed_cleanly ? "true" : "false");
	jnum(f, fs);
	fprintf(f, ",\"rows\":%lld,\"rows_in_file\":%lld,\"expected_rows\":%lld,\"seconds\":",
		(long long)m->usable_rows, (long long)mt->n_rows, (long long)mt->expected_rows);
	jnum(f, (double)m->usable_rows / fs);
	fprintf(f, ",\"rlg_seconds\":%lld,", (long long)m->usable_seconds);
	jstr(f, "start_utc", mt->start_iso);
	fputc(',', f);
	int64_t end_ns = 0;
	if (mt->run.start_unix_ns || mt->start_iso[0])
		end_ns = mt->run.start_unix_ns + llround((double)m->usable_rows / fs * 1e9);
	utc(f, "data_end_utc", end_ns);
	fputs(",\"run\":{", f);
	jstr(f, "imu_serial", mt->run.imu_serial);
	fputc(',', f);
	jstr(f, "label", mt->run.label);
	fputc(',', f);
	jstr(f, "operator", mt->run.operator_name);
	fputc(',', f);
	jstr(f, "test_number", mt->run.test_number);
	fputc(',', f);
	jstr(f, "description", mt->run.description);
	fputs("},\"frames\":{", f);
	for (int c = 0; c < RF_FRAMES_NCAUSES; c++)
		fprintf(f, "%s\"%s\":%llu", c ? "," : "", rf_frame_cause_names[c],
			(unsigned long long)m->frames[c]);
	fputs("},\"completeness\":[", f);
	for (int p = 1; p <= m->tab->n_points + m->tab->n_gyros; p++) {
		int32_t g = p <= m->tab->n_points ? p
						  : RF_GROUP_GYRO_BASE + p - m->tab->n_points - 1;
		group_name(g, name, sizeof(name));
		fprintf(f, "%s{", p > 1 ? "," : "");
		jstr(f, "group", name);
		fputs(",\"fraction\":", f);
		jnum(f, m->complete[p - 1]);
		fputc('}', f);
	}
	fprintf(f, "],\"gaps\":%lld,\"events\":%lld,\"last_events\":[", (long long)m->n_gaps,
		(long long)m->n_events);
	int64_t e0 = m->n_events > MON_LAST_RECORDS ? m->n_events - MON_LAST_RECORDS : 0;
	for (int64_t i = e0; i < m->n_events; i++) {
		const struct rf_event *e = &m->last_events[i % MON_LAST_RECORDS];
		fprintf(f, "%s{\"time_s\":", i > e0 ? "," : "");
		jnum(f, e->time_s);
		fputc(',', f);
		jstr(f, "kind", e->kind);
		fputc(',', f);
		jstr(f, "text", e->text);
		fputc('}', f);
	}
	fputs("],\"channels\":[", f);
	for (int c = 0; c < m->tab->n_channels; c++)
		fprintf(f, "%s\"%s\"", c ? "," : "", m->tab->ch[c].name);
	fputs("],\"monitored\":[", f);
	for (int k = 0; k < m->n_sel; k++)
		fprintf(f, "%s\"%s\"", k ? "," : "", m->tab->ch[m->sel[k].index].name);
	fputs("],\"gyros\":[", f);
	for (int g = 0; g < m->tab->n_gyros; g++) {
		fprintf(f, "%s{", g ? "," : "");
		jstr(f, "name", m->tab->gyro[g].name);
		fprintf(f, ",\"axis\":\"%c\",\"dither_Hz\":", m->tab->gyro[g].axis);
		jnum(f, m->tab->gyro[g].dither_Hz);
		fputc('}', f);
	}
	fputs("],\"span_s\":", f);
	jnum(f, (double)m->span_rows / fs);
	fputs(",\"resolution_Hz\":", f);
	jnum(f, spec_plan_config(m->plan)->resolution_Hz);
	fputc(',', f);
	jstr(f, "window", win_name(m->opts.window));
	fprintf(f, ",\"segment_length\":%zu,\"hop\":%zu,\"segments_in_span\":%d,", m->seg_len,
		m->hop, m->n_segs);
	jstr(f, "reference", m->have_reference ? m->reference : "");
	fputc(',', f);
	jstr(f, "reference_kind", m->have_reference ? m->reference_kind : "");
	fputs(",\"read_error\":", f);
	if (m->read_error[0])
		dl_json_string(f, m->read_error);
	else
		fputs("null", f);
	fputs("}\n", f);
}

char *mon_status_json(struct mon *m, size_t *len)
{
	char *buf;
	FILE *f = begin(&buf, len);

	status_body(m, f);
	fclose(f);
	return buf;
}

/* -------------------------------------------------------- span spectra */

int mon_span_segments(const struct mon *m, int64_t *j0)
{
	int64_t first = (m->origin + (int64_t)m->hop - 1) / (int64_t)m->hop;
	int64_t from = m->seg_next - m->n_segs;

	*j0 = from > first ? from : first;
	return m->seg_next > *j0 ? (int)(m->seg_next - *j0) : 0;
}

int mon_span_power(const struct mon *m, int k, double *out, int *skipped)
{
	const struct mon_chan *mc = &m->sel[k];
	int64_t j0;
	int n = mon_span_segments(m, &j0), used = 0;

	*skipped = 0;
	for (int64_t j = j0; j < j0 + n; j++) {
		size_t slot = (size_t)(j % m->n_segs);
		if (!mc->seg_ok[slot]) {
			(*skipped)++;
			continue;
		}
		const double *p = mc->seg + slot * m->lines;
		for (size_t l = 0; l < m->lines; l++)
			out[l] = used ? out[l] + p[l] : p[l];
		used++;
	}
	for (size_t l = 0; l < m->lines && used; l++)
		out[l] /= used;
	return used;
}

/* Power per line into quantity q, as spectrum.c's spec_acc_result does
 * from its sums (power P = 2|X|^2/S1^2, one-sided except DC/Nyquist). */
static double power_to(const struct mon *m, enum spec_quantity q, size_t k, double pw)
{
	const struct win_metrics *w = spec_plan_window(m->plan);
	double fs = m->meta.sample_rate_Hz;

	switch (q) {
	case SPEC_Q_PEAK: return sqrt(pw * (k == 0 ? 1.0 : 2.0));
	case SPEC_Q_RMS: return sqrt(pw);
	case SPEC_Q_POWER: return pw;
	case SPEC_Q_PSD: return pw * w->sum * w->sum / (fs * w->sum_sq);
	case SPEC_Q_ASD: return sqrt(pw * w->sum * w->sum / (fs * w->sum_sq));
	}
	return NAN;
}

static const struct {
	const char *name, *unit;
	enum spec_quantity q;
} quantities[] = {
	{ "psd", "(m/s^2)^2/Hz", SPEC_Q_PSD },  { "asd", "m/s^2/sqrt(Hz)", SPEC_Q_ASD },
	{ "peak", "m/s^2", SPEC_Q_PEAK },       { "rms", "m/s^2", SPEC_Q_RMS },
	{ "power", "(m/s^2)^2", SPEC_Q_POWER },
};

/* Index in m->sel of the channel named by `arg`, or -1 with the reply. */
static int monitored_channel(const struct mon *m, const char *arg, struct mon_reply *rep)
{
	char msg[256];
	int c;

	if (!arg || !arg[0]) {
		error_reply(rep, 400, "channel=NAME is required (e.g. channel=1x)");
		return -1;
	}
	if (strlen(arg) > 15 || (c = cht_find_channel(m->tab, arg)) < 0) {
		snprintf(msg, sizeof(msg), "no channel '%.32s' in the run (names look like 1x)",
			 arg);
		error_reply(rep, 404, msg);
		return -1;
	}
	for (int k = 0; k < m->n_sel; k++)
		if (m->sel[k].index == c)
			return k;
	snprintf(msg, sizeof(msg), "channel %s is not monitored (see --channels)",
		 m->tab->ch[c].name);
	error_reply(rep, 404, msg);
	return -1;
}

/* A decimal number in [lo, hi], the whole argument. */
static bool parse_num(const char *s, double lo, double hi, double *out)
{
	char *end;
	double v;

	if (!s || !*s || strlen(s) > 32)
		return false;
	v = strtod(s, &end);
	if (*end || !isfinite(v) || v < lo || v > hi)
		return false;
	*out = v;
	return true;
}

/* The span's first and end rows; false (reply filled) before the first
 * segment completes. */
static bool span_rows(const struct mon *m, struct mon_reply *rep, int64_t *j0, int *n)
{
	char msg[256];

	*n = mon_span_segments(m, j0);
	if (*n)
		return true;
	snprintf(msg, sizeof(msg),
		 "no complete segment yet: %lld rows read, a segment is %zu rows (%g s)",
		 (long long)(m->consumed - m->origin), m->seg_len,
		 (double)m->seg_len / m->meta.sample_rate_Hz);
	error_reply(rep, 503, msg);
	return false;
}

static void span_fields(const struct mon *m, FILE *f, int64_t j0, int n)
{
	int64_t first = j0 * (int64_t)m->hop;
	int64_t end = (j0 + n - 1) * (int64_t)m->hop + (int64_t)m->seg_len;
	double fs = m->meta.sample_rate_Hz;

	fprintf(f, "\"first_row\":%lld,\"end_row\":%lld,\"from_s\":", (long long)first,
		(long long)end);
	jnum(f, (double)first / fs);
	fputs(",\"to_s\":", f);
	jnum(f, (double)end / fs);
	fprintf(f, ",\"segments\":%d", n);
}

static void spectrum(struct mon *m, mon_arg_fn arg, void *ctx, struct mon_reply *rep)
{
	const char *qs = arg(ctx, "quantity"), *av = arg(ctx, "average"), *fm = arg(ctx, "fmax");
	int k = monitored_channel(m, arg(ctx, "channel"), rep), n, skipped = 0, used;
	size_t qi = 0, lines = m->lines;
	bool expo = false;
	double fmax = m->meta.sample_rate_Hz / 2, df = spec_plan_config(m->plan)->resolution_Hz;
	int64_t j0;

	if (k < 0)
		return;
	if (qs) {
		for (qi = 0; qi < sizeof(quantities) / sizeof(quantities[0]); qi++)
			if (!strcmp(qs, quantities[qi].name))
				break;
		if (qi == sizeof(quantities) / sizeof(quantities[0]))
			return error_reply(rep, 400,
					   "quantity must be psd, asd, peak, rms or power");
	}
	if (av && strcmp(av, "block") && !(expo = !strcmp(av, "exponential")))
		return error_reply(rep, 400, "average must be block or exponential");
	if (fm && !parse_num(fm, 0, 1e7, &fmax))
		return error_reply(rep, 400, "fmax must be a number of Hz >= 0");
	if ((size_t)floor(fmax / df) + 1 < lines)
		lines = (size_t)floor(fmax / df) + 1;
	if (!span_rows(m, rep, &j0, &n))
		return;
	double *pw = dl_malloc(m->lines * sizeof(double));
	const struct mon_chan *mc = &m->sel[k];
	used = mon_span_power(m, k, pw, &skipped);
	if (expo) {
		memcpy(pw, mc->expavg, m->lines * sizeof(double));
		used = mc->n_exp > 0;
	}
	if (!used) {
		free(pw);
		return error_reply(rep, 503,
				   expo ? "no segment without missing samples yet"
					: "every segment of the span has missing samples (a gap)");
	}
	char *buf;
	size_t len;
	FILE *f = begin(&buf, &len);
	fputc('{', f);
	jstr(f, "channel", m->tab->ch[mc->index].name);
	fputc(',', f);
	jstr(f, "quantity", quantities[qi].name);
	fputc(',', f);
	jstr(f, "unit", quantities[qi].unit);
	fputc(',', f);
	jstr(f, "average", expo ? "exponential" : "block");
	fputc(',', f);
	jstr(f, "window", win_name(m->opts.window));
	fprintf(f, ",\"segment_length\":%zu,\"hop\":%zu,", m->seg_len, m->hop);
	span_fields(m, f, j0, n);
	fprintf(f, ",\"averages\":%lld,\"skipped\":%d,\"exponential_averages\":%lld,\"df_Hz\":",
		expo ? (long long)mc->n_exp : (long long)used, expo ? 0 : skipped,
		(long long)mc->n_exp);
	jnum(f, df);
	fprintf(f, ",\"lines\":%zu,\"dither_Hz\":[", lines);
	for (int g = 0; g < m->tab->n_gyros; g++) {
		fputs(g ? "," : "", f);
		jnum(f, m->tab->gyro[g].dither_Hz);
	}
	fputs("],\"values\":[", f);
	for (size_t l = 0; l < lines; l++) {
		fputs(l ? "," : "", f);
		jnum(f, power_to(m, quantities[qi].q, l, pw[l]));
	}
	fputs("]}\n", f);
	free(pw);
	finish(rep, 200, f, &buf, &len);
}

/* ---------------------------------------------------------- /api/levels */

/* Writes one component and returns its amplitude (NAN: no estimate). */
static double component(const struct mon *m, FILE *f, const double *amp, int g)
{
	struct dl_err err = DL_ERR_INIT;
	struct pk_estimate e;
	double f0 = m->tab->gyro[g].dither_Hz, df = spec_plan_config(m->plan)->resolution_Hz;

	fputc('{', f);
	jstr(f, "gyro", m->tab->gyro[g].name);
	fputs(",\"nominal_Hz\":", f);
	jnum(f, f0);
	if (pk_estimate(amp, m->lines, df, m->opts.window, m->seg_len, f0 - MON_SEARCH_HZ,
			f0 + MON_SEARCH_HZ, &e, &err)) {
		fputs(",\"freq_Hz\":null,\"amplitude\":null,", f);
		jstr(f, "why", err.msg);
	} else {
		fputs(",\"freq_Hz\":", f);
		jnum(f, e.freq_Hz);
		fputs(",\"amplitude\":", f);
		jnum(f, e.amplitude);
	}
	fputc('}', f);
	return err.msg[0] ? NAN : e.amplitude;
}

static void levels(struct mon *m, struct mon_reply *rep)
{
	int64_t j0;
	int n, skipped;

	if (!span_rows(m, rep, &j0, &n))
		return;
	char *buf;
	size_t len;
	FILE *f = begin(&buf, &len);
	double *pw = dl_malloc(m->lines * sizeof(double));
	fputs("{\"unit\":\"m/s^2 peak\",", f);
	span_fields(m, f, j0, n);
	fputs(",\"search_Hz\":", f);
	jnum(f, MON_SEARCH_HZ);
	fputc(',', f);
	jstr(f, "reference", m->have_reference ? m->reference : "");
	fputs(",\"channels\":[", f);
	for (int k = 0; k < m->n_sel; k++) {
		const struct cht_channel *c = &m->tab->ch[m->sel[k].index];
		int used = mon_span_power(m, k, pw, &skipped);
		int cg = cht_gyro_on_axis(m->tab, c->axis);
		fprintf(f, "%s{", k ? "," : "");
		jstr(f, "name", c->name);
		fprintf(f, ",\"point\":%d,\"axis\":\"%c\",\"averages\":%d,\"skipped\":%d", c->point,
			c->axis, used, skipped);
		if (!used) {
			fputs(",\"coupled\":null,\"others\":[],\"limit\":null,\"over_limit\":null,",
			      f);
			jstr(f, "why", "every segment of the span has missing samples (a gap)");
			fputc('}', f);
			continue;
		}
		for (size_t l = 0; l < m->lines; l++)
			pw[l] = power_to(m, SPEC_Q_PEAK, l, pw[l]);
		fputs(",\"coupled\":", f);
		double level = cg < 0 ? NAN : component(m, f, pw, cg);
		if (cg < 0)
			fputs("null", f);
		fputs(",\"reference\":", f);
		jnum(f, m->have_reference ? m->ref_level[c->index] : NAN);
		double lim = m->have_reference ? m->limit[c->index] : NAN;
		fputs(",\"limit\":", f);
		jnum(f, lim);
		fprintf(f, ",\"over_limit\":%s",
			isnan(lim) || isnan(level) ? "null"
			: level > lim              ? "true"
						   : "false");
		fputs(",\"others\":[", f);
		for (int g = 0, first = 1; g < m->tab->n_gyros; g++) {
			if (g == cg)
				continue;
			fputs(first ? "" : ",", f);
			first = 0;
			component(m, f, pw, g);
		}
		fputs("]}", f);
	}
	fputs("]}\n", f);
	free(pw);
	finish(rep, 200, f, &buf, &len);
}

/* ---------------------------------------------------------- /api/health */

/* The bins of the span (the open one included) merged per channel. */
static void span_health(const struct mon *m, int c, struct mon_hstat *h, int64_t *first_bin)
{
	int64_t b0 = m->hbin_next - (m->n_hbins - 1);

	if (b0 < 0)
		b0 = 0;
	*first_bin = b0;
	memset(h, 0, sizeof(*h));
	for (int64_t b = b0; b <= m->hbin_next; b++)
		mon_hstat_merge(h, &m->hbins[(size_t)(b % m->n_hbins) * (size_t)m->meta.n_channels +
					     (size_t)c]);
}

static void flag(FILE *f, bool on, const char *name, bool *first)
{
	if (!on)
		return;
	fprintf(f, "%s\"%s\"", *first ? "" : ",", name);
	*first = false;
}

static void health(struct mon *m, struct mon_reply *rep)
{
	char *buf, name[32];
	size_t len;
	FILE *f = begin(&buf, &len);
	double fs = m->meta.sample_rate_Hz;
	int64_t b0 = 0;
	struct mon_hstat h;

	fputc('{', f);
	span_health(m, 0, &h, &b0);
	int64_t from = m->origin + b0 * m->bin_rows;
	fputs("\"from_s\":", f);
	jnum(f, (double)from / fs);
	fputs(",\"to_s\":", f);
	jnum(f, (double)m->consumed / fs);
	fputs(",\"channels\":[", f);
	for (int c = 0; c < m->tab->n_channels; c++) {
		const struct cht_channel *ch = &m->tab->ch[c];
		double conv = fabs(ch->conversion), sd = NAN, mean = NAN, peak = NAN;
		bool first = true;
		span_health(m, c, &h, &b0);
		if (h.n) {
			sd = sqrt(h.m2 / (double)h.n) * conv;
			mean = h.mean * ch->conversion + ch->offset;
			double lo = fabs(h.min * ch->conversion + ch->offset);
			double hi = fabs(h.max * ch->conversion + ch->offset);
			peak = lo > hi ? lo : hi;
		}
		int grp = ch->point - 1;
		int64_t run_missing = grp >= 0 && grp < CHT_MAX_POINTS ? m->gap_missing[grp] : 0;
		fprintf(f, "%s{", c ? "," : "");
		jstr(f, "name", ch->name);
		fprintf(f, ",\"samples\":%lld,\"missing\":%lld,\"missing_in_run\":%lld,\"rms\":",
			(long long)h.n, (long long)h.missing, (long long)run_missing);
		jnum(f, sd);
		fputs(",\"dc\":", f);
		jnum(f, mean);
		fputs(",\"peak\":", f);
		jnum(f, peak);
		fprintf(f,
			",\"peak_to_peak_counts\":%lld,\"clipped\":%lld,\"zeros\":%lld,\"flags\":[",
			h.n ? (long long)h.max - h.min : 0LL, (long long)h.clipped,
			(long long)h.zeros);
		flag(f, !h.n, "no_data", &first);
		flag(f, h.n && h.zeros == h.n, "dead", &first);
		flag(f, h.n && h.zeros < h.n && (int64_t)h.max - h.min <= MON_FLAT_COUNTS, "flat",
		     &first);
		flag(f, h.clipped > 0, "clipping", &first);
		flag(f, h.n && fabs(h.mean) > MON_DC_FRACTION * MON_CLIP_HI, "dc_offset", &first);
		flag(f, h.missing > 0, "missing", &first);
		flag(f, run_missing > 0, "gaps_in_run", &first);
		fputs("]}", f);
	}
	fprintf(f, "],\"gaps\":{\"records\":%lld,\"missing\":[", (long long)m->n_gaps);
	bool first = true;
	for (int p = 0; p < m->tab->n_points + m->tab->n_gyros; p++) {
		int slot = p < m->tab->n_points ? p : CHT_MAX_POINTS + p - m->tab->n_points;
		int32_t g = p < m->tab->n_points ? p + 1
						 : RF_GROUP_GYRO_BASE + p - m->tab->n_points;
		if (!m->gap_missing[slot])
			continue;
		group_name(g, name, sizeof(name));
		fprintf(f, "%s{", first ? "" : ",");
		first = false;
		jstr(f, "group", name);
		fprintf(f, ",\"samples\":%lld}", (long long)m->gap_missing[slot]);
	}
	fputs("],\"last\":[", f);
	int64_t g0 = m->n_gaps > MON_LAST_RECORDS ? m->n_gaps - MON_LAST_RECORDS : 0;
	for (int64_t i = g0; i < m->n_gaps; i++) {
		const struct rf_gap *g = &m->last_gaps[i % MON_LAST_RECORDS];
		double rate = g->group >= RF_GROUP_GYRO_BASE ? m->meta.rlg_rate_Hz : fs;
		group_name(g->group, name, sizeof(name));
		fprintf(f, "%s{", i > g0 ? "," : "");
		jstr(f, "group", name);
		fprintf(f, ",\"first\":%lld,\"count\":%lld,\"start_s\":", (long long)g->first,
			(long long)g->count);
		jnum(f, (double)g->first / rate);
		fputs(",\"length_s\":", f);
		jnum(f, (double)g->count / rate);
		fputc('}', f);
	}
	fputs("]}}\n", f);
	finish(rep, 200, f, &buf, &len);
}

/* ---------------------------------------------------------- /api/gyros */

static void gyros(struct mon *m, struct mon_reply *rep)
{
	char *buf;
	size_t len;
	FILE *f = begin(&buf, &len);
	int ng = m->meta.n_gyros;
	int64_t n = m->rlg_consumed < MON_GYRO_SECONDS ? m->rlg_consumed : MON_GYRO_SECONDS;
	int64_t r0 = m->rlg_consumed - n;

	fprintf(f, "{\"unit\":\"deg/h\",\"rate_Hz\":");
	jnum(f, m->meta.rlg_rate_Hz);
	fprintf(f, ",\"first_row\":%lld,\"first_second_index\":%lld,\"rows\":%lld,\"gyros\":[",
		(long long)r0, (long long)(m->meta.rlg_first_second + r0), (long long)n);
	for (int g = 0; g < ng; g++) {
		double sum = 0;
		int64_t valid = 0;
		fprintf(f, "%s{", g ? "," : "");
		jstr(f, "name", m->tab->gyro[g].name);
		fprintf(f, ",\"axis\":\"%c\",\"dither_Hz\":", m->tab->gyro[g].axis);
		jnum(f, m->tab->gyro[g].dither_Hz);
		fputs(",\"rate\":[", f);
		for (int64_t i = r0; i < m->rlg_consumed; i++) {
			double v = m->rate[(size_t)(i % MON_GYRO_SECONDS) * (size_t)ng + (size_t)g];
			fputs(i > r0 ? "," : "", f);
			jnum(f, v);
			if (isfinite(v)) {
				sum += v;
				valid++;
			}
		}
		fprintf(f, "],\"valid\":%lld,\"mean\":", (long long)valid);
		jnum(f, valid ? sum / (double)valid : NAN);
		fputc('}', f);
	}
	fputs("]}\n", f);
	finish(rep, 200, f, &buf, &len);
}

bool mon_route(struct mon *m, const char *path, mon_arg_fn arg, void *ctx, struct mon_reply *rep)
{
	memset(rep, 0, sizeof(*rep));
	if (!strcmp(path, "/api/status")) {
		char *buf;
		size_t len;
		FILE *f = begin(&buf, &len);
		status_body(m, f);
		finish(rep, 200, f, &buf, &len);
	} else if (!strcmp(path, "/api/spectrum")) {
		spectrum(m, arg, ctx, rep);
	} else if (!strcmp(path, "/api/levels")) {
		levels(m, rep);
	} else if (!strcmp(path, "/api/health")) {
		health(m, rep);
	} else if (!strcmp(path, "/api/gyros")) {
		gyros(m, rep);
	} else {
		return false;
	}
	return true;
}
