/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * imu.h - the IMU description file: what the dynamic model of model/
 * needs to know about one IMU build (sensor block mass properties,
 * isolators, dithered gyros, accelerometer points).
 *
 * The file is INI, read with libinih; its syntax is documented in
 * formats/imu-file.md and testdata/paper-imu-before.imu is the paper's IMU
 * before optimization.  Everything is converted to SI on reading (keys say
 * their unit: position_mm, k_axial_N_per_mm, inertia_kg_mm2, ...).  Every
 * key remembers the line it came from, so later checks and the optimizer's
 * rewritten copy (imu_write) can name and keep FILE:LINE.
 */
#ifndef DL_IMU_H
#define DL_IMU_H

#include <stdbool.h>
#include <stdio.h>
#include "../common/dl.h"
#include "../common/outfile.h"

#define IMU_MAX_ISOLATORS 32
#define IMU_MAX_GYROS 8
#define IMU_MAX_ACCELS 32
#define IMU_NAME_LEN 32
#define IMU_MAX_TRIMS 16

/* One rubber isolator between the ground (outer housing) and the block. */
struct imu_isolator {
	char name[IMU_NAME_LEN]; /* the section name after "isolator " */
	double pos[3];           /* m, in the IMU frame */
	double axis[3];          /* unit vector: the axial direction */
	double radial[3];        /* unit vector perpendicular to axis */
	double k_axial;          /* N/m */
	double k_radial;         /* N/m, along `radial` */
	double k_radial2;        /* N/m, along axis x radial */
	double loss_factor;      /* hysteretic eta */
	int pos_line;            /* line of the position key, 0 if none */
	int k_line[3];           /* lines of this section's own k_axial, k_radial,
	                  k_radial2 keys (0: from [isolators] or derived) */
	bool k_radial2_given;    /* k_radial2 set (else it equals k_radial) */
};

/* A trim site: a place on the block where a point mass may be bolted
 * (a balancing weight).  The installed mass is part of the block's mass
 * properties (model/trim.h folds it in); the range is what the optimizer
 * may choose from. */
struct imu_trim {
	char name[IMU_NAME_LEN];   /* the section name after "trim " */
	double pos[3];             /* m, in the IMU frame */
	double mass_min, mass_max; /* kg: what may be installed there */
	double mass;               /* kg: installed now (default 0) */
	int pos_line, mass_line;   /* lines of those keys (mass: 0 if none) */
};

/* One mechanically dithered gyro: its cavity turns about `axis` on a
 * torsional flexure fixed to the block. */
struct imu_gyro {
	char name[IMU_NAME_LEN];
	double axis[3];      /* unit dither (= sensitive) axis */
	double pos[3];       /* m: cavity centroid, on the dither axis */
	double mass;         /* kg, cavity mass */
	double J;            /* kg m^2, cavity inertia about axis */
	double J_transverse; /* kg m^2, about axes perpendicular */
	double k_dither;     /* N m/rad */
	double dither_Hz;    /* fixed-base sqrt(k/J)/2pi (derived) */
	double Q;            /* dither quality factor */
};

/* An accelerometer point (a triaxial sensor, or one axis of it). */
struct imu_accel {
	char name[IMU_NAME_LEN];
	double pos[3];        /* m */
	int n_axes;           /* 1..3 */
	double axis[3][3];    /* unit measuring axes */
	char axis_name[3][8]; /* "x", "y", "z" or "a1".. */
};

struct imu_desc {
	char name[64];
	double mass;              /* kg: the locked total or the bare block */
	double centroid[3];       /* m: of that mass */
	double inertia[3][3];     /* kg m^2 tensor about the centroid */
	bool includes_gyros;      /* mass/inertia include the cavities */
	bool paper_damping;       /* one factor on the whole K (Eq. 15) */
	double paper_loss_factor; /* that factor (default 0.2) */
	int n_isolators;
	struct imu_isolator iso[IMU_MAX_ISOLATORS];
	int n_gyros;
	struct imu_gyro gyro[IMU_MAX_GYROS];
	int n_accels;
	struct imu_accel acc[IMU_MAX_ACCELS];
	int n_trims;
	struct imu_trim trim[IMU_MAX_TRIMS];
	char *text; /* the file as read (for imu_write) */
	char path[1024];
	char sha256[65];
};

/*
 * Reads an IMU description file.  On error returns DL_EINVAL (or DL_EIO)
 * with "FILE:LINE: problem" in err.  The description must be released with
 * imu_release() in every case.
 */
int imu_load(struct imu_desc *d, const char *path, struct dl_err *err);

/* Same from a memory buffer of `len` bytes; `name` is used in messages. */
int imu_parse(struct imu_desc *d, const char *text, size_t len, const char *name,
	      struct dl_err *err);

/* Frees what imu_load allocated.  Accepts a zeroed description. */
void imu_release(struct imu_desc *d);

/*
 * Writes the description as read (d->text: comments and assumptions kept),
 * with every isolator position line replaced by the position d now holds,
 * after `header` as comment lines.  When `orig` is given, a changed
 * position gets a trailing "; optimized, was X Y Z" comment, and an
 * isolator stiffness or installed trim mass that differs from orig's is
 * written in its own section (its line replaced, or a new line after the
 * section's position), marked the same way.  Written through
 * common/outfile.h.  Returns 0 / on error a DL_E* code.
 */
int imu_write(const struct imu_desc *d, const struct imu_desc *orig, const char *path,
	      const char *header, bool force, struct dl_err *err);

/*
 * Starts an INI-style text output (an IMU file, a synth scenario): the
 * temporary file of `of` for `path`, opened, with `header` written as
 * "; " comment lines.  Returns the stream / NULL with detail in err.
 * Finish with imu_text_end, which closes, and commits or aborts.
 */
FILE *imu_text_begin(struct outfile *of, const char *path, const char *header, bool force,
		     struct dl_err *err);

/* Closes f and renames the file into place, or removes it if a write
 * failed.  Returns 0 / on error DL_EIO. */
int imu_text_end(FILE *f, struct outfile *of, struct dl_err *err);

/* One rewritten key of imu_write_edits. */
struct imu_edit {
	char section[IMU_NAME_LEN + 16]; /* "imu", "gyro 1", "isolator 3" */
	const char *keys[3];             /* the key's spellings (one per unit)
	                                    it replaces, NULL-ended; keys[0],
	                                    whose unit value is in, is written */
	char value[320];                 /* the new value text */
	char was[320];                   /* trailing comment ("" for none) */
};

/*
 * Writes the description as read (d->text) with each edit applied: the
 * line of the edit's key in its section replaced, or, where the section
 * does not set the key (it came from a default section), a new line right
 * below the section header.  `header` as comment lines first; through
 * common/outfile.h.  Returns 0 / on error a DL_E* code (DL_EINVAL: an
 * edit's section is not in the file).
 */
int imu_write_edits(const struct imu_desc *d, const struct imu_edit *e, int n, const char *path,
		    const char *header, bool force, struct dl_err *err);

/* Index of the isolator named `name` ("1", "front-left"), or -1. */
int imu_find_isolator(const struct imu_desc *d, const char *name);

/* Index of the trim site named `name` ("A"), or -1. */
int imu_find_trim(const struct imu_desc *d, const char *name);

#endif
