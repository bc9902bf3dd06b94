/*
 * modelcli.c - what the `ditherlab model` sub-commands share
 * (cli/modelcli.h).
 */
#include "modelcli.h"
#include "../model/decouple.h"

#include <errno.h>
#include <string.h>

static const struct option common_opts[] = {
	{ "paper-damping", no_argument, NULL, O_PAPER },
	{ "force", no_argument, NULL, O_FORCE },
	{ "quiet", no_argument, NULL, 'q' },
	{ "output", required_argument, NULL, 'o' },
};

void model_make_opts(struct option *all, const struct option *own, int n_own)
{
	int k = 0;

	for (size_t i = 0; i < sizeof(common_opts) / sizeof(common_opts[0]); i++)
		all[k++] = common_opts[i];
	for (int i = 0; i < n_own; i++)
		all[k++] = own[i];
	memset(&all[k], 0, sizeof(all[k]));
}

bool model_common_opt(struct model_args *a, int c)
{
	switch (c) {
	case O_PAPER: a->paper_damping = true; return true;
	case O_FORCE: a->force = true; return true;
	case 'q': a->quiet = true; return true;
	case 'o': a->out = optarg; return true;
	default: return false;
	}
}

void model_claim(const struct model_args *a, int argc, char **argv, unsigned how)
{
	for (int k = optind; k < argc; k++)
		cli_input(argv[k]);
	cli_output(a->out, a->force, how);
}

void model_load(struct imu_desc *d, const char *path)
{
	struct dl_err err = DL_ERR_INIT;

	if (imu_load(d, path, &err))
		die_err(&err);
}

struct imodel *model_build(const struct imu_desc *d, const struct model_args *a)
{
	struct dl_err err = DL_ERR_INIT;
	struct imodel *m;

	/* checked before the model exists: dying with it held only here
	 * left LeakSanitizer a lost block to report */
	if (strcmp(a->sub, "modes") && d->n_gyros == 0)
		die("%s: no [gyro N] sections: there is no dither excitation to %s",
		    d->path, !strcmp(a->sub, "frf") ? "respond to" : "decouple");
	if (!(m = imodel_create(d, a->paper_damping ? IMODEL_PAPER_DAMPING : 0, &err)))
		die_err(&err);
	return m;
}

FILE *model_open_out(struct outfile *of, const struct model_args *a)
{
	struct dl_err err = DL_ERR_INIT;
	FILE *f;

	if (!a->out)
		return stdout;
	if (outfile_begin_stream(of, a->out, a->force, &err))
		die_err(&err);
	f = outfile_fopen(of);
	if (!f) {
		outfile_abort(of);
		die("%s: cannot create: %s", a->out, strerror(errno));
	}
	return f;
}

void model_close_out(FILE *f, struct outfile *of, const struct model_args *a)
{
	struct dl_err err = DL_ERR_INIT;

	if (f == stdout) {
		if (fflush(f))
			die("stdout: write error");
		return;
	}
	if (fflush(f) || ferror(f)) {
		fclose(f);
		outfile_abort(of);
		die("%s: write error", a->out);
	}
	fclose(f);
	if (outfile_commit(of, &err))
		die_err(&err);
}

void model_peaks_of(const struct imodel *m, double pk[IMU_MAX_GYROS][IMU_MAX_GYROS],
		     double *f, const char *path)
{
	struct dl_err err = DL_ERR_INIT;

	if (dcp_peaks(m, pk, f, &err))
		die("%s: %s", path, err.msg);
}

