/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * slurm_test.c - --slurm-opt's KEY=VALUE list becomes sbatch's own
 * option spellings, and a value sbatch would misread (a space, a quote,
 * a second '=') or an unknown key is refused naming the item.  The
 * submission itself is tested on a real Slurm (t091-campaign-slurm.sh).
 */
#include "../test.h"
#include "../../campaign/slurm.h"

TEST(options_become_sbatch_spellings)
{
	struct cslurm_opts o = { 0 };
	struct dl_err err = DL_ERR_INIT;
	ASSERT_INT(cslurm_opts_add(&o, "partition=debug,time=1:30:00", &err), 0);
	ASSERT_INT(cslurm_opts_add(&o, "mem=2G", &err), 0);
	ASSERT_INT(cslurm_opts_add(&o, "cpus-per-task=2,max-running=4", &err), 0);
	ASSERT_INT(cslurm_opts_add(&o, "constraint=ib&avx2,account=lab-7", &err), 0);
	ASSERT_INT(o.n, 6);
	ASSERT_STR(o.arg[0], "--partition=debug");
	ASSERT_STR(o.arg[1], "--time=1:30:00");
	ASSERT_STR(o.arg[2], "--mem=2G");
	ASSERT_STR(o.arg[3], "--cpus-per-task=2");
	ASSERT_STR(o.arg[4], "--constraint=ib&avx2");
	ASSERT_STR(o.arg[5], "--account=lab-7");
	ASSERT_INT(o.max_running, 4);
	/* a key again: the later value, in the same place (as sbatch) */
	ASSERT_INT(cslurm_opts_add(&o, "time=2-00:00:00", &err), 0);
	ASSERT_INT(o.n, 6);
	ASSERT_STR(o.arg[1], "--time=2-00:00:00");
}

TEST(bad_items_are_refused_by_name)
{
	static const struct {
		const char *spec, *says;
	} bad[] = {
		{ "partition", "'partition' is not KEY=VALUE" },
		{ "partition=", "'partition=' is not KEY=VALUE" },
		{ "=debug", "'=debug' is not KEY=VALUE" },
		{ "nodes=4", "unknown key 'nodes'" },
		{ "partition=de bug", "' ' is not allowed in a partition" },
		{ "partition=a'b", "''' is not allowed in a partition" },
		{ "time=1h", "'h' is not allowed in a time" },
		{ "mem=2G=3", "'=' is not allowed in a mem" },
		{ "max-running=0", "max-running=0 is not a count" },
		{ "max-running=x", "max-running=x is not a count" },
		{ "time=1:00,,mem=1G", "an empty item" },
	};
	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		struct cslurm_opts o = { 0 };
		struct dl_err err = DL_ERR_INIT;
		ASSERT_MSG(cslurm_opts_add(&o, bad[i].spec, &err) == DL_EINVAL, "%s accepted",
			   bad[i].spec);
		ASSERT_MSG(strstr(err.msg, bad[i].says), "%s: '%s' does not say \"%s\"",
			   bad[i].spec, err.msg, bad[i].says);
	}
}
