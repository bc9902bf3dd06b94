# SPDX-License-Identifier: GPL-3.0-or-later
# monlib.sh - what the monitor's shell tests share (sourced after
# ../lib.sh): starting `ditherlab monitor` on a free port.
#
# D is the program, CH the paper's channel table; the test runs in $T.
# The writer (W) and monitor (M) a test starts never outlive it.
D=$DITHERLAB
CH=$SRC/testdata/paper-imu.channels
cd "$T" || exit 1
W= M=
trap 'kill -9 $W $M 2>/dev/null; rm -rf "$T"' EXIT

# mon_start RUN.h5 [OPTIONS...]: starts the monitor in the background on
# 127.0.0.1:0, sets M (its pid) and PORT (exported; empty if it did not
# start within 5 s).  The caller's trap must kill $M.
mon_start() {
	"$DITHERLAB" monitor "$@" --listen 127.0.0.1:0 2>"$T/mon.err" &
	M=$!
	for _ in $(seq 50); do grep -q 'serving' "$T/mon.err" && break; sleep 0.1; done
	PORT=$(grep -oE 'http://127.0.0.1:[0-9]+/' "$T/mon.err" | grep -oE '[0-9]+/$' | tr -d /)
	export PORT
}
