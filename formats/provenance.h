/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * provenance.h - where an output came from, recorded the same way in every
 * output ditherlab writes: one HDF5 layout (a /provenance group, the run
 * file's), one JSON shape (a "provenance" object with the same names) and
 * one line of text for tables in Markdown, CSV and HTML.  The layout is
 * documented in formats/provenance.md; run files, spectrum files and
 * result-table files all point there.
 *
 * A writer fills a struct provenance (what made the output, from which
 * sources) and hands it to prov_write_h5, prov_write_json or prov_text; the
 * strings are the caller's and must outlive those calls.
 */
#ifndef DL_PROVENANCE_H
#define DL_PROVENANCE_H

#include <hdf5.h>
#include <stdint.h>
#include <stdio.h>
#include "../common/dl.h"

#define PROV_GROUP "/provenance"
#define PROV_CONFIG "/provenance/config_text"
#define PROV_MAX_SOURCES 64

struct prov_source {
	const char *file;   /* as given on the command line */
	const char *sha256; /* hex SHA-256, "" when not computed */
};

struct provenance {
	const char *command_line;
	const char *source_kind; /* how the output was made: for a run "synth",
				      * "candump", "audio", "socketcan", "model";
				      * for a result the analysis, "spectrum", ... */
	const char *raw_log;     /* a capture's candump log; NULL: no attribute */
	const char *config_text; /* configuration the output was made with */
	const char *created_utc; /* NULL: now */
	int n_sources;
	struct prov_source source[PROV_MAX_SOURCES];
	char hash[PROV_MAX_SOURCES][65]; /* the SHA-256s prov_add_hashed computed */
};

/* Adds a source with a known hash (NULL or "" when none).  Sources beyond
 * PROV_MAX_SOURCES are dropped.  Cannot fail. */
void prov_add_source(struct provenance *p, const char *file, const char *sha256);

/* Adds a source and hashes it when it holds at most max_bytes (0: any
 * size; a larger file is listed without a hash).  Returns 0 / on error
 * (unreadable) a DL_E* code. */
int prov_add_hashed(struct provenance *p, const char *file, uint64_t max_bytes, struct dl_err *err);

/* Creates the /provenance group of an open HDF5 file: attributes
 * ditherlab_version, created_utc, command_line, source_kind, source_file
 * and source_sha256 (one line per source, joined by newlines; one source
 * is just its name), raw_log when given, and the scalar string dataset
 * config_text.  p may be NULL (all empty).  Returns 0 / -1 on an HDF5
 * failure. */
int prov_write_h5(hid_t file, const struct provenance *p);

/* Replaces source_sha256 of an existing /provenance group (a source hashed
 * while it was read).  Returns 0 / -1 on an HDF5 failure. */
int prov_set_sha256_h5(hid_t file, const char *hex);

/* Writes the JSON object {"ditherlab_version", "created_utc",
 * "command_line", "source_kind", "source_file": [...], "source_sha256":
 * [...]} (raw_log and config_text when given), without a newline after
 * it.  Cannot fail (errors show in ferror(f)). */
void prov_write_json(FILE *f, const struct provenance *p);

/* The one-line text form: "ditherlab VERSION: COMMAND; inputs: FILE
 * (sha256 HEX), FILE".  Truncated to n - 1 characters. */
void prov_text(const struct provenance *p, char *buf, size_t n);

#endif
