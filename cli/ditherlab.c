/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * ditherlab.c - the program's entry point: finds the subcommand in the
 * table below and runs it, git-style.
 *
 *   ditherlab CMD [options]      run a command
 *   ditherlab help [CMD]         list commands, or one command's usage
 *   ditherlab CMD --help         the same usage text
 *   ditherlab --version
 */
#include "cli.h"
#include "commands.h"

#include <hdf5.h>
#include <stdio.h>
#include <string.h>

void cli_set_command_line(int argc, char **argv);

static int cmd_help(int argc, char **argv);
static const struct cmd_help help_help = {
	"usage: ditherlab help [<command>]\n"
	"       ditherlab help --options <command>\n",
	"Lists the commands, or prints one command's usage with an example.\n"
	"--options lists every option the command takes, one a line (for\n"
	"completion and for the test that checks the usage against them).\n",
	NULL,
	"example:\n    ditherlab help synth\n",
	NULL, /* no sub-commands */
};

/* clang-format off: one row per command reads as the table it is */
static const struct cmd commands[] = {
	/* name, function, summary, usage: one row per cli/cmd-<name>.c,
	 * in the order of the workflow (what `ditherlab help` lists) */
	{ "capture", cmd_capture, "record a live test from SocketCAN into a run file",
	  &cmd_capture_help },
	{ "monitor", cmd_monitor, "serve a live view of a run file being written (browser, JSON)",
	  &cmd_monitor_help },
	{ "acquire", cmd_acquire, "import a candump log or audio file into a run file",
	  &cmd_acquire_help },
	{ "synth", cmd_synth, "generate a synthetic run (tones, noise, gyro errors, gaps)",
	  &cmd_synth_help },
	{ "info", cmd_info, "summarise a run file", &cmd_info_help },
	{ "validate", cmd_validate, "check run files against the schema", &cmd_validate_help },
	{ "spectrum", cmd_spectrum, "Welch spectra of a run (HDF5, CSV, UFF 58)",
	  &cmd_spectrum_help },
	{ "peaks", cmd_peaks, "coupled-vibration peak tables (the paper's Table 9)",
	  &cmd_peaks_help },
	{ "ods", cmd_ods, "operating deflection shapes at the gyros' dither frequencies",
	  &cmd_ods_help },
	{ "accuracy", cmd_accuracy, "gyro accuracy (std of 100 s means), bias, Table 10",
	  &cmd_accuracy_help },
	{ "allan", cmd_allan, "Allan deviations with EDF/CI, gyro noise coefficients",
	  &cmd_allan_help },
	{ "model", cmd_model,
	  "IMU dynamic model: modes, FRFs, decoupling optimizer, simulated runs", &cmd_model_help },
	{ "report", cmd_report,
	  "before/after comparison report (HTML: Tables 9, 10, 6, 4, spectra, Allan)",
	  &cmd_report_help },
	{ "catalog", cmd_catalog, "the run catalog (SQLite): index runs, list, show, forget",
	  &cmd_catalog_help },
	{ "campaign", cmd_campaign,
	  "reprocess a test campaign: only what changed, on every core; campaign tables",
	  &cmd_campaign_help },
	{ "help", cmd_help, "list commands, or show one command's usage", &help_help },
};
/* clang-format on */

#define NCOMMANDS (sizeof(commands) / sizeof(commands[0]))

const struct cmd *cli_find(const char *name)
{
	for (size_t i = 0; i < NCOMMANDS; i++)
		if (!strcmp(commands[i].name, name))
			return &commands[i];
	return NULL;
}

/* "'frobnicate' is not a ditherlab command", with the closest one */
noreturn static void unknown_command(const char *name)
{
	const char *names[NCOMMANDS], *near;

	for (size_t i = 0; i < NCOMMANDS; i++)
		names[i] = commands[i].name;
	near = po_closest(name, names, (int)NCOMMANDS);
	if (near)
		usage_error(NULL, "'%s' is not a ditherlab command; did you mean '%s'?", name,
			    near);
	usage_error(NULL, "'%s' is not a ditherlab command", name);
}

static void list_commands(FILE *out)
{
	fprintf(out,
		"usage: ditherlab [--version] [help] <command> [<args>]\n\n"
		"ditherlab: vibration testing of ring-laser-gyro IMUs\n\n"
		"commands:\n");
	for (size_t i = 0; i < NCOMMANDS; i++)
		fprintf(out, "   %-12s %s\n", commands[i].name, commands[i].summary);
	fprintf(out, "\n'ditherlab help <command>' shows a command's options and an example.\n");
}

static int cmd_help(int argc, char **argv)
{
	const struct cmd *c;

	bool list = argc > 1 && !strcmp(argv[1], "--options");

	if (argc < 2 + list) {
		list_commands(stdout);
		return EXIT_OK;
	}
	c = cli_find(argv[1 + list]);
	if (!c)
		unknown_command(argv[1 + list]);
	if (list)
		po_list(stdout, c->help);
	else
		po_print_help(stdout, c->help);
	return EXIT_OK;
}

/*
 * HDF5's own exit handler closes every file still open.  After a write
 * failed (a full disk) the writer's H5Fclose fails too and leaves the file
 * half closed; die() then exits and HDF5's handler crashed on it.  So HDF5
 * registers no exit handler: a command that returns closes the library
 * here, one that dies leaves nothing to save (its output was aborted).
 */
static int run(const struct cmd *c, int argc, char **argv)
{
	int rc;

	H5dont_atexit();
	rc = c->fn(argc, argv);
	H5close();
	return rc;
}

int main(int argc, char **argv)
{
	const struct cmd *c;

	cli_set_command_line(argc, argv);
	/* every output is renamed into place only when the command succeeds;
	 * temporary files go at exit and on SIGINT/SIGTERM (outfile.h) */
	outfile_defer_commits(true);
	outfile_install_cleanup();
	if (argc < 2) {
		list_commands(stderr);
		return EXIT_USAGE;
	}
	if (!strcmp(argv[1], "--version") || !strcmp(argv[1], "version")) {
		printf("ditherlab version %s\n", DITHERLAB_VERSION);
		return cli_finish(EXIT_OK);
	}
	if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))
		return cli_finish(cmd_help(1, argv));
	c = cli_find(argv[1]);
	if (!c)
		unknown_command(argv[1]);
	if (cli_wants_help(argc - 1, argv + 1)) {
		po_print_help(stdout, c->help);
		return cli_finish(EXIT_OK);
	}
	return cli_finish(run(c, argc - 1, argv + 1));
}
