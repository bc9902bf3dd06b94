/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * imusim.c - model-predicted accelerations as synth tones (sim/imusim.h).
 */
#include "imusim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ARCSEC (M_PI / (180.0 * 3600.0))

void imsim_drive_defaults(struct imsim_drive *drv)
{
	memset(drv, 0, sizeof(*drv));
	for (int g = 0; g < IMU_MAX_GYROS; g++)
		drv->amplitude_arcsec[g] = 60;
}

/* Displacement functional of channel ch of the table. */
static void channel_row(const struct imodel *m, const struct cht_channel *ch, double *row)
{
	double p[3], a[3] = { 0, 0, 0 };

	for (int i = 0; i < 3; i++)
		p[i] = ch->position_mm[i] * 1e-3;
	a[ch->axis - 'x'] = 1;
	imodel_point_translation(m, p, a, row);
}

int imsim_tones(const struct imodel *m, const struct chantab *t, const struct imsim_drive *drv,
		struct synth_scenario *sc, struct imsim_report *rep, struct dl_err *err)
{
	int n = imodel_ndof(m), ng = imodel_ngyros(m), rc;
	double complex X[IMODEL_MAX_DOF * IMU_MAX_GYROS];
	double row[IMODEL_MAX_DOF];
	double fs = sc->sample_rate_Hz > 0 ? sc->sample_rate_Hz : t->sample_rate_Hz;

	memset(rep, 0, sizeof(*rep));
	if (sc->n_tones + ng * t->n_channels > SYNTH_MAX_TONES)
		return dl_fail(err, DL_EINVAL,
			       "%d gyros x %d channels is more than the %d tones "
			       "a synthetic run can hold",
			       ng, t->n_channels, SYNTH_MAX_TONES);
	rc = imodel_dither_freqs(m, rep->f_Hz, err);
	if (rc)
		return rc;
	for (int g = 0; g < ng; g++) {
		double w = 2 * M_PI * rep->f_Hz[g];
		double complex T;
		bool by_torque = drv->torque_given[g] || drv->torque_Nm[g] > 0;
		if (by_torque ? drv->torque_Nm[g] == 0 : drv->amplitude_arcsec[g] == 0)
			continue; /* switched off: no drive, no tones */
		if (rep->f_Hz[g] >= fs / 2)
			return dl_fail(err, DL_EINVAL,
				       "gyro %s dithers at %.1f Hz, not below the "
				       "Nyquist frequency %.1f Hz of %s",
				       imodel_gyro(m, g)->name, rep->f_Hz[g], fs / 2, t->path);
		rc = imodel_dither_response(m, w, X, err);
		if (rc)
			return rc;
		/* torque for the requested dither amplitude, phi phase 0 */
		if (by_torque)
			T = drv->torque_Nm[g] * cexp(I * drv->torque_phase_rad[g]);
		else
			T = drv->amplitude_arcsec[g] * ARCSEC / X[g * n + 6 + g];
		rep->torque_Nm[g] = cabs(T);
		rep->amplitude_arcsec[g] = cabs(T * X[g * n + 6 + g]) / ARCSEC;
		for (int c = 0; c < t->n_channels; c++) {
			double complex a = 0;
			struct synth_tone *tn = &sc->tone[sc->n_tones++];
			channel_row(m, &t->ch[c], row);
			for (int k = 0; k < n; k++)
				a += row[k] * X[g * n + k];
			a *= -w * w * T;
			memset(tn, 0, sizeof(*tn));
			tn->channel = c;
			tn->freq_Hz = rep->f_Hz[g];
			tn->amplitude = cabs(a);
			/* synth writes A sin(w t + phase); Re(a e^{iwt}) is
			 * |a| sin(w t + arg a + pi/2) */
			tn->phase_rad = carg(a) + M_PI / 2;
		}
	}
	return 0;
}

static void write_tones(FILE *f, const struct synth_scenario *sc, const struct chantab *t)
{
	for (int i = 0; i < sc->n_tones; i++) {
		const struct synth_tone *tn = &sc->tone[i];
		const char *ch = tn->channel >= 0 ? t->ch[tn->channel].name : "all";
		int k = 1;
		/* number of this channel's tone: the k-th gyro */
		for (int j = 0; j < i; j++)
			k += sc->tone[j].channel == tn->channel;
		fprintf(f,
			"\n[tone %s-g%d]\nchannel = %s\nfreq_Hz = %.9f\namplitude = %.9g\n"
			"phase_deg = %.9f\n",
			ch, k, ch, tn->freq_Hz, tn->amplitude, tn->phase_rad * 180 / M_PI);
	}
}

int imsim_write_scenario(const struct synth_scenario *sc, const struct chantab *t, const char *path,
			 const char *header, bool force, struct dl_err *err)
{
	struct outfile of;
	FILE *f = imu_text_begin(&of, path, header, force, err);

	if (!f)
		return err->code ? err->code : DL_EIO;
	fprintf(f, "\n[run]\nduration_s = %.9g\nseed = %llu\nnoise_rms = %.9g\n", sc->duration_s,
		(unsigned long long)sc->seed, sc->noise_rms);
	if (sc->sample_rate_Hz > 0)
		fprintf(f, "sample_rate_Hz = %.9g\n", sc->sample_rate_Hz);
	write_tones(f, sc, t);
	return imu_text_end(f, &of, err);
}

int imsim_check_gyros(const struct imu_desc *d, const struct chantab *t,
		      void (*note)(void *user, const char *msg), void *user)
{
	char msg[1400];
	int n = 0;

	for (int g = 0; g < d->n_gyros; g++) {
		const double *ax = d->gyro[g].axis;
		for (int k = 0; k < 3; k++) {
			int tg;
			if (fabs(fabs(ax[k]) - 1) > 1e-9)
				continue;
			tg = cht_gyro_on_axis(t, (char)('x' + k));
			if (tg < 0)
				snprintf(
					msg, sizeof(msg),
					"%s: no gyro on axis %c, the IMU file's gyro %s dithers about it",
					t->path, 'x' + k, d->gyro[g].name);
			else if (fabs(t->gyro[tg].dither_Hz - d->gyro[g].dither_Hz) > 10)
				snprintf(
					msg, sizeof(msg),
					"%s: gyro on axis %c dithers at %g Hz, the IMU file's at %g Hz",
					t->path, 'x' + k, t->gyro[tg].dither_Hz,
					d->gyro[g].dither_Hz);
			else
				continue;
			note(user, msg);
			n++;
		}
	}
	return n;
}

char *imsim_config_text(const struct imu_desc *d, const struct chantab *t)
{
	size_t n = strlen(d->text) + strlen(t->text) + strlen(d->path) + strlen(t->path) + 64;
	char *out = dl_malloc(n);

	snprintf(out, n, "; IMU description %s\n%s\n; channel table %s\n%s", d->path, d->text,
		 t->path, t->text);
	return out;
}

void imsim_scenario_header(char *buf, size_t n, const struct imu_desc *d, const struct chantab *t)
{
	/* short lines: libinih reads at most 200 characters a line */
	snprintf(
		buf, n,
		"written by ditherlab %s model simulate\n"
		"the accelerations that the IMU model of\n  %.150s\n"
		"  (sha256 %s)\npredicts at the points of\n  %.150s\n"
		"use: ditherlab synth --channels TABLE --scenario THIS [--candump LOG] [--audio WAV]",
		DITHERLAB_VERSION, d->path, d->sha256, t->path);
}
