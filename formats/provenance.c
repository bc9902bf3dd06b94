/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * provenance.c - the one provenance record of every output (see
 * provenance.h and formats/provenance.md).
 *
 * Lists of sources go into the HDF5 group as newline-joined strings, so a
 * file made from one source (every run file) holds plain scalar strings,
 * as run files always did, and a reader needs no variable-length types.
 */
#include "provenance.h"
#include "h5attr.h"
#include "../common/json.h"
#include "../common/sha256.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

void prov_add_source(struct provenance *p, const char *file, const char *sha256)
{
	if (p->n_sources >= PROV_MAX_SOURCES)
		return;
	p->source[p->n_sources].file = file ? file : "";
	p->source[p->n_sources].sha256 = sha256 ? sha256 : "";
	p->n_sources++;
}

int prov_add_hashed(struct provenance *p, const char *file, uint64_t max_bytes, struct dl_err *err)
{
	struct stat st;
	char *hex;
	int rc;

	if (p->n_sources >= PROV_MAX_SOURCES)
		return 0;
	hex = p->hash[p->n_sources];
	hex[0] = '\0';
	if (max_bytes && (stat(file, &st) != 0 || (uint64_t)st.st_size > max_bytes)) {
		prov_add_source(p, file, "");
		return 0;
	}
	if ((rc = sha256_file(file, hex, err)))
		return rc;
	prov_add_source(p, file, hex);
	return 0;
}

/* The sources' file names (which = 0) or hashes (1), one per line. */
static char *joined(const struct provenance *p, int which)
{
	size_t len = 1;
	char *s;

	for (int i = 0; i < p->n_sources; i++)
		len += strlen(which ? p->source[i].sha256 : p->source[i].file) + 1;
	s = dl_calloc(1, len);
	for (int i = 0; i < p->n_sources; i++) {
		if (i)
			strcat(s, "\n");
		strcat(s, which ? p->source[i].sha256 : p->source[i].file);
	}
	return s;
}

static const char *or_empty(const char *s)
{
	return s ? s : "";
}

/* created_utc as given, or now. */
static const char *created(const struct provenance *p, char iso[32])
{
	if (p->created_utc && *p->created_utc)
		return p->created_utc;
	dl_utc_now(iso, NULL);
	return iso;
}

int prov_write_h5(hid_t file, const struct provenance *p)
{
	static const struct provenance empty;
	char iso[32], *files, *shas;
	const char *cfg;
	hid_t g, t, sp, d;
	int rc = 0;

	if (!p)
		p = &empty;
	if ((g = H5Gcreate2(file, PROV_GROUP, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)) < 0)
		return -1;
	files = joined(p, 0);
	shas = joined(p, 1);
	rc |= h5a_write_str(g, "ditherlab_version", DITHERLAB_VERSION);
	rc |= h5a_write_str(g, "created_utc", created(p, iso));
	rc |= h5a_write_str(g, "command_line", or_empty(p->command_line));
	rc |= h5a_write_str(g, "source_kind", or_empty(p->source_kind));
	rc |= h5a_write_str(g, "source_file", files);
	rc |= h5a_write_str(g, "source_sha256", shas);
	if (p->raw_log)
		rc |= h5a_write_str(g, "raw_log", p->raw_log);
	free(files);
	free(shas);
	H5Gclose(g);
	/* The configuration text can be long: a scalar string dataset. */
	cfg = or_empty(p->config_text);
	t = h5a_string_type(strlen(cfg) + 1);
	sp = H5Screate(H5S_SCALAR);
	d = H5Dcreate2(file, PROV_CONFIG, t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
	if (d < 0 || H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, cfg) < 0)
		rc = -1;
	if (d >= 0)
		H5Dclose(d);
	H5Sclose(sp);
	H5Tclose(t);
	return rc ? -1 : 0;
}

int prov_set_sha256_h5(hid_t file, const char *hex)
{
	hid_t g = H5Gopen2(file, PROV_GROUP, H5P_DEFAULT);
	int rc;

	if (g < 0)
		return -1;
	if (H5Aexists(g, "source_sha256") > 0)
		H5Adelete(g, "source_sha256");
	rc = h5a_write_str(g, "source_sha256", or_empty(hex));
	H5Gclose(g);
	return rc;
}

static void json_member(FILE *f, const char *name, const char *value)
{
	fprintf(f, ", \"%s\": ", name);
	dl_json_string(f, value);
}

static void json_list(FILE *f, const char *name, const struct provenance *p, int which)
{
	fprintf(f, ", \"%s\": [", name);
	for (int i = 0; i < p->n_sources; i++) {
		fputs(i ? ", " : "", f);
		dl_json_string(f, which ? p->source[i].sha256 : p->source[i].file);
	}
	fputc(']', f);
}

void prov_write_json(FILE *f, const struct provenance *p)
{
	static const struct provenance empty;
	char iso[32];

	if (!p)
		p = &empty;
	fprintf(f, "{\"ditherlab_version\": \"%s\"", DITHERLAB_VERSION);
	json_member(f, "created_utc", created(p, iso));
	json_member(f, "command_line", or_empty(p->command_line));
	json_member(f, "source_kind", or_empty(p->source_kind));
	json_list(f, "source_file", p, 0);
	json_list(f, "source_sha256", p, 1);
	if (p->raw_log)
		json_member(f, "raw_log", p->raw_log);
	if (p->config_text)
		json_member(f, "config_text", p->config_text);
	fputc('}', f);
}

void prov_text(const struct provenance *p, char *buf, size_t n)
{
	size_t len;

	snprintf(buf, n, "ditherlab %s: %s; inputs: ", DITHERLAB_VERSION,
		 or_empty(p->command_line));
	for (int i = 0; i < p->n_sources && (len = strlen(buf)) + 1 < n; i++) {
		const struct prov_source *s = &p->source[i];
		if (*s->sha256)
			snprintf(buf + len, n - len, "%s%s (sha256 %s)", i ? ", " : "", s->file,
				 s->sha256);
		else
			snprintf(buf + len, n - len, "%s%s", i ? ", " : "", s->file);
	}
}
