/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * imuresp-uff.c - a model FRF sweep as UFF dataset 58 functions (function
 * type 4, FRF), one per excitation and response, through formats/uff.h.
 *
 * Nodes and directions: the response of gyro g's cavity is node 100 + g
 * (directions 1-3 translation x, y, z, 4-6 rotation); accelerometer point k
 * (1-based, the IMU file's order) is node k, direction 1-3 for an x/y/z
 * axis and 0 for a skewed one.  The reference (excitation) is node 100 + g,
 * direction 4-6 for a dither axis along x/y/z, 0 for a skewed one.  The
 * denominator is the dither torque in N m (UFF has no torque type: force
 * with length exponent 1).
 */
#include "imuresp.h"
#include "../formats/uff.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* 1..3 for a unit vector along x/y/z, else 0. */
static int axis_dir(const double *a)
{
	for (int k = 0; k < 3; k++)
		if (fabs(fabs(a[k]) - 1) < 1e-9)
			return (a[k] > 0 ? 1 : -1) * (k + 1);
	return 0;
}

/* Point index (1-based) and direction of accelerometer channel k. */
static void accel_node(const struct imu_desc *d, int k, int *node, int *dir)
{
	for (int i = 0; i < d->n_accels; i++) {
		if (k < d->acc[i].n_axes) {
			*node = i + 1;
			*dir = axis_dir(d->acc[i].axis[k]);
			return;
		}
		k -= d->acc[i].n_axes;
	}
	*node = *dir = 0;
}

static void set_ordinate(struct uff58 *r, int resp)
{
	if (resp < 3)
		r->ordinate = (struct uff58_axis){ UFF_SDT_DISPLACEMENT, 1,  0, 0,
						   "Displacement",       "m" };
	else if (resp < IMR_TABLE2)
		r->ordinate = (struct uff58_axis){ UFF_SDT_GENERAL, 0, 0, 0, "Rotation", "rad" };
	else
		r->ordinate = (struct uff58_axis){ UFF_SDT_ACCELERATION, 1,      0, 0,
						   "Acceleration",       "m/s^2" };
	r->denominator = (struct uff58_axis){ UFF_SDT_FORCE, 1, 1, 0, "Dither torque", "N m" };
	r->abscissa = (struct uff58_axis){ UFF_SDT_FREQUENCY, 0, 0, 0, "Frequency", "Hz" };
}

int imr_write_uff(const char *path, const struct imodel *m, const struct imu_desc *d,
		  double fmin_Hz, double step_Hz, int n, const double complex *H, bool binary,
		  bool force, const char *command, struct dl_err *err)
{
	int ng = imodel_ngyros(m), nr = IMR_TABLE2 + imr_n_accel(d), rc = 0;
	char app[64], id1[256], id2[1200], id4[1200], name[64];
	struct uff_header h = { "ditherlab IMU model", d->name, app };
	double *re = dl_malloc(sizeof(double) * (size_t)n);
	double *im = dl_malloc(sizeof(double) * (size_t)n);
	struct uff_writer *w;
	struct uff58 r;

	snprintf(app, sizeof(app), "ditherlab %s", DITHERLAB_VERSION);
	snprintf(id2, sizeof(id2), "imu %s sha256 %.16s", d->path, d->sha256);
	snprintf(id4, sizeof(id4), "%s", command ? command : "");
	w = uff_create(path, binary ? UFF_BINARY : UFF_ASCII, &h, force, err);
	if (!w) {
		free(re);
		free(im);
		return err->code ? err->code : DL_EIO;
	}
	for (int g = 0; g < ng && !rc; g++)
		for (int k = 0; k < nr && !rc; k++) {
			const struct imu_gyro *gy = imodel_gyro(m, g);
			int dir = axis_dir(gy->axis);
			for (int l = 0; l < n; l++) {
				double complex z = H[((size_t)l * ng + g) * nr + k];
				re[l] = creal(z);
				im[l] = cimag(z);
			}
			uff58_init(&r);
			imr_response_name(d, k, name, sizeof(name));
			snprintf(id1, sizeof(id1), "FRF g%s.%s per N m of gyro %s dither torque",
				 gy->name, name, gy->name);
			r.id[0] = id1;
			r.id[1] = id2;
			r.id[2] = imodel_paper_damping(m) ? "damping paper (Eq. 15)"
							  : "damping per element";
			r.id[3] = id4;
			r.func_type = UFF_FT_FRF;
			r.func_id = g * nr + k + 1;
			r.rsp_entity = "IMU";
			r.ref_entity = "IMU";
			r.ref_node = 100 + g + 1;
			r.ref_dir = dir ? (dir > 0 ? 1 : -1) * (abs(dir) + 3) : 0;
			if (k < IMR_TABLE2) {
				r.rsp_node = 100 + g + 1;
				r.rsp_dir = k + 1;
			} else {
				accel_node(d, k - IMR_TABLE2, &r.rsp_node, &r.rsp_dir);
			}
			r.complex_data = true;
			r.n = (size_t)n;
			r.x_min = fmin_Hz;
			r.dx = step_Hz;
			r.re = re;
			r.im = im;
			set_ordinate(&r, k);
			rc = uff58_write(w, &r, err);
		}
	free(re);
	free(im);
	if (rc) {
		uff_abort(w);
		return rc;
	}
	return uff_close(w, err);
}
