/*
 * specopts.h - the spectrum options shared by `ditherlab spectrum` and
 * `ditherlab peaks` (which computes spectra when given run files), and
 * loading either kind of input.
 */
#ifndef DL_SPECOPTS_H
#define DL_SPECOPTS_H

#include <getopt.h>
#include <stdbool.h>
#include "../analyze/specrun.h"

enum {
	SO_RESOLUTION = 1000, SO_FMAX, SO_WINDOW, SO_OVERLAP, SO_AVERAGE,
	SO_EXP_AVERAGES, SO_DETREND, SO_FROM, SO_TO, SO_CHANNELS, SO_THREADS,
	SO_NO_WISDOM, SO_QUIET, SO_PLAIN_READS,
};

/* The getopt_long entries of the shared options (spread into a table). */
#define SPECOPTS_LONGOPTS                                               \
	{ "resolution", required_argument, NULL, SO_RESOLUTION },       \
	{ "fmax", required_argument, NULL, SO_FMAX },                   \
	{ "window", required_argument, NULL, SO_WINDOW },               \
	{ "overlap", required_argument, NULL, SO_OVERLAP },             \
	{ "average", required_argument, NULL, SO_AVERAGE },             \
	{ "exp-averages", required_argument, NULL, SO_EXP_AVERAGES },   \
	{ "detrend", required_argument, NULL, SO_DETREND },             \
	{ "from", required_argument, NULL, SO_FROM },                   \
	{ "to", required_argument, NULL, SO_TO },                       \
	{ "channels", required_argument, NULL, SO_CHANNELS },           \
	{ "threads", required_argument, NULL, SO_THREADS },             \
	{ "no-wisdom", no_argument, NULL, SO_NO_WISDOM },               \
	{ "quiet", no_argument, NULL, SO_QUIET },                       \
	{ "plain-reads", no_argument, NULL, SO_PLAIN_READS }

/* Usage lines of the shared options (a string literal). */
#define SPECOPTS_USAGE                                                                      \
	"  --resolution HZ     line spacing (default 0.5); segment = fs / HZ samples\n"       \
	"  --fmax HZ           highest line kept (default 800; 0 = Nyquist)\n"                \
	"  --window W          hann (default), flattop, hamming, blackman-harris, rect\n"     \
	"  --overlap F         segment overlap fraction (default 0.5)\n"                      \
	"  --average A         rms (default), peak-hold, exponential\n"                       \
	"  --exp-averages N    time constant of exponential averaging (default 8)\n"          \
	"  --detrend D         none, mean (default), linear\n"                                \
	"  --from S, --to S    analyse only this span of the run, seconds\n"                  \
	"  --channels LIST     channels: names (1x,3z), point numbers (2 = 2x,2y,2z)\n"       \
	"  --threads N         worker threads besides the reading one (default 2)\n"                                  \
	"  --no-wisdom         do not load or save FFTW wisdom\n"                             \
	"  --quiet             no progress line\n"                                            \
	"  --plain-reads       inflate on the reading thread only (slower; for checks)\n"

struct specopts {
	struct specrun_opts run;
	const char *channels;     /* --channels text, applied per input */
	bool quiet;
	bool no_wisdom;
	bool fmax_given;          /* --fmax given (checked against the run) */
};

void specopts_init(struct specopts *s);

/* Handles option `c` if it is a shared one; returns false otherwise.
 * Bad values are usage errors (exit 2). */
bool specopts_handle(struct specopts *s, const char *cmd, int c,
		     const char *arg);

/* Loads `path`: a spectrum file as it is, a run file through Welch with
 * the options.  Exits with a one-line error on failure. */
void specopts_load(struct specopts *s, const char *cmd, const char *path,
		   struct specfile *out);

#endif
