/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * modelcli.h - what the `ditherlab model` sub-commands share: the common
 * options (--paper-damping, --force, -q, -o), loading the IMU file and
 * building its model (or exiting with one line), and the output stream
 * (a temporary file renamed into place, or stdout).  The sub-commands
 * are cli/cmd-model.c (modes, frf, peaks and the dispatch),
 * cli/cmd-model-optimize.c and cli/cmd-model-simulate.c.
 */
#ifndef DL_MODELCLI_H
#define DL_MODELCLI_H

#include <stdbool.h>
#include <stdio.h>
#include "cli.h"
#include "parseopt.h"
#include "../formats/imu.h"
#include "../model/imumodel.h"
#include "../model/torqueid.h"
#include <complex.h>

/* Options every sub-subcommand shares. */
struct model_args {
	const char *sub;
	bool paper_damping, force, quiet;
	const char *out;
};

#define SUB "model"

/* The shared settings, and their table (the sub-commands' tables include
 * it; `help model` shows it once). */
extern struct model_args model_args;
extern const struct po_opt model_common_opts[];

/* Each sub-command's table, for `help model`. */
extern const struct po_opt model_optimize_opts[], model_simulate_opts[], model_torque_opts[],
	model_fit_opts[];

/* Parses a sub-command's argv (argv[0] its name) with its table; returns
 * the number of positional arguments, left in argv[0..]. */
int model_parse(const struct po_opt *opts, int argc, char **argv);

/* Before any work: the files argv[0..n-1] are inputs, -o an output. */
void model_claim(const struct model_args *a, int n, char **argv, unsigned how);

/* The IMU description at path, or exit 1 naming the problem. */
void model_load(struct imu_desc *d, const char *path);

/* Its model (with --paper-damping's damping), or exit 1; a description
 * without gyros exits for every sub but modes. */
struct imodel *model_build(const struct imu_desc *d, const struct model_args *a);

/* Table 4's peaks and the in-system resonances they are read at, or exit 1. */
void model_peaks_of(const struct imodel *m, double pk[IMU_MAX_GYROS][IMU_MAX_GYROS], double *f,
		    const char *path);

/* The torques a design's coupled responses are predicted with: the
 * identified ones of torques_path (formats/torques.h; NULL: none), or the
 * assumption (each gyro driven for 60 arcsec peak dither in m's design),
 * whose words go into source (n bytes).  Exits 1 naming a bad file. */
void model_torques(const struct imu_desc *d, const struct imodel *m, const char *torques_path,
		   double complex *torque, char *source, size_t n);

/* The output: -o's temporary file, or stdout without -o.  _close_out
 * checks for write errors and renames the file into place. */
FILE *model_open_out(struct outfile *of, const struct model_args *a);
void model_close_out(FILE *f, struct outfile *of, const struct model_args *a);

/*
 * The measured operating shapes of `path` matched to d's gyros and
 * accelerometer channels (model/torqueid.h): an ODS file as it is, a run
 * file through analyze/ods.h with its defaults and `reference` (NULL:
 * the largest channel per gyro).  Exits with one line on error.
 */
void model_measure(const struct imu_desc *d, const char *path, const char *reference, bool quiet,
		   struct tqid_meas *out);

/* The sub-commands in their own files. */
int model_sub_optimize(struct model_args *a, int argc, char **argv);
int model_sub_simulate(struct model_args *a, int argc, char **argv);
int model_sub_torque(struct model_args *a, int argc, char **argv);
int model_sub_fit(struct model_args *a, int argc, char **argv);

#endif
