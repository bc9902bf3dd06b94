#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The command line: help, version, per-command usage, exit codes, errors.
. "$(dirname "$0")/../lib.sh"

check "--version" sh -c "'$DITHERLAB' --version | grep -q '^ditherlab version [0-9]'"
check "help lists commands" sh -c "'$DITHERLAB' help | grep -q 'synth' && '$DITHERLAB' help | grep -q 'validate'"
for cmd in $("$DITHERLAB" help | awk '/^commands:/{on=1; next} on && !NF {exit} on {print $1}'); do
	check "help $cmd shows usage with an example" sh -c "'$DITHERLAB' help $cmd | grep -q '^usage: ditherlab' && '$DITHERLAB' help $cmd | grep -q 'example'"
	check "$cmd --help" sh -c "'$DITHERLAB' $cmd --help | grep -q '^usage: ditherlab'"
done
check_fails "unknown command exits 2" 2 "'frobnicate' is not a ditherlab command" "$DITHERLAB" frobnicate
check_fails "no command exits 2" 2 "usage: ditherlab" "$DITHERLAB"
check_fails "unknown option exits 2" 2 "ditherlab synth: error" "$DITHERLAB" synth --bogus
check_fails "bad number exits 2" 2 "--duration: 'ten' is not a number" "$DITHERLAB" synth --channels x --duration ten -o y
check_fails "missing input exits 1" 1 "^ditherlab: error: .*nope.channels: cannot open" "$DITHERLAB" synth --channels "$T/nope.channels" -o "$T/x.h5"
printf '[daq]\nsample_rate_Hz = 2048\n[point 1]\nposition_mm = 1,2\n' >"$T/bad.channels"
check_fails "bad channel table names file and line" 1 "bad.channels:4: position_mm" "$DITHERLAB" synth --channels "$T/bad.channels" -o "$T/x.h5"
done_testing
