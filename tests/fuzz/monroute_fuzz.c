/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * monroute_fuzz.c - libFuzzer target for what the monitor parses from a
 * client or its command line: a request URL with its query string
 * (mon_route_url: the route, the query split and decoded, channel names,
 * numbers and enums of /api/spectrum), a --listen address
 * (mon_parse_listen) and a channel selection (cht_select).  The monitor
 * answers from a small run made once per process (8 s, one point, with a
 * gap), so every route renders real documents.
 */
#include "fuzzutil.h"
#include "../../formats/provenance.h"
#include "../../monitor/monitor.h"
#include "../../monitor/monserver.h"
#include "../../sim/synth.h"

#include <sys/socket.h>

static struct mon *mon;

/* The run the routes answer from; aborts when it cannot be made (the
 * target is then broken, not the input). */
static struct mon *fuzz_monitor(void)
{
	struct synth_scenario *sc = calloc(1, sizeof(*sc));
	struct synth_write_opts wo = { .rf_flags = RF_CREATE_FORCE };
	struct rf_run_info info = { .temperature_C = 20 };
	struct mon_opts o;
	struct dl_err err = DL_ERR_INIT;
	char path[256];
	struct synth *s;

	scenario_defaults(sc);
	sc->duration_s = 8;
	if (scenario_parse_tone(&sc->tone[sc->n_tones++], fuzz_table(), "1z:64:0.5", &err) ||
	    scenario_parse_gap(&sc->gap[sc->n_gaps++], fuzz_table(), "1:5:0.5", &err) ||
	    !(s = synth_create(sc, fuzz_table(), &err)) ||
	    synth_write_run(s, fuzz_path("mon.h5", path, sizeof(path)), &info, NULL, &wo, &err))
		abort();
	synth_destroy(s);
	free(sc);
	mon_opts_defaults(&o);
	o.span_s = 4;
	o.resolution_Hz = 1;
	if (!(mon = mon_open(path, &o, &err)))
		abort();
	unlink(path); /* the open reader keeps it */
	return mon;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct mon_reply rep;
	struct sockaddr_storage sa;
	struct dl_err err = DL_ERR_INIT;
	int idx[CHT_MAX_CHANNELS];
	char *text = malloc(size + 1);

	if (!mon)
		fuzz_monitor();
	memcpy(text, data, size);
	text[size] = 0;
	if (mon_route_url(mon, text, &rep))
		free(rep.body);
	(void)mon_parse_listen(text, &sa, &err);
	(void)cht_select(mon_chantab(mon), text, idx, &err);
	free(text);
	return 0;
}
