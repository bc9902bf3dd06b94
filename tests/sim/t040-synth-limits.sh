#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# synth's sizes come from the command line and scenario files: a sample
# rate past the channel table's 1e6 S/s limit is a usage error (it was an
# out-of-memory abort), and gaps of any start and length are cut to the
# run (an overflowing product gave a 9.2e18-sample gap record, and signed
# overflow in the gap test): the run validates and h5py reads the gap
# records cut to the run's end.
. "$(dirname "$0")/../lib.sh"

CH="$SRC/testdata/paper-imu.channels"
check_fails "--rate 1e12 is refused" 2 "sample rate 1e\+12 S/s is out of range \(0, 1e\+06\]" \
	"$DITHERLAB" synth --channels "$CH" --duration 1 --rate 1e12 -q -o "$T/r.h5"

# gaps GOOD_RUN WANT : h5py's list of (group, first, count) must be WANT
gaps() {
	"$PYTHON" - "$1" "$2" <<'PY'
import sys, h5py
g = [tuple(int(v) for v in r) for r in h5py.File(sys.argv[1], "r")["quality/gaps"][...]]
sys.exit(0 if repr(g) == sys.argv[2] else print(g) or 1)
PY
}
"$DITHERLAB" synth --channels "$CH" --duration 10 -q --gap 1:5:1e300 \
	--gap g1:3:1e300 -o "$T/g.h5" >/dev/null 2>&1
check "huge gaps: the run is valid" "$DITHERLAB" validate "$T/g.h5"
check "huge gaps are cut to the run" gaps "$T/g.h5" "[(1, 10240, 10240), (1000, 3, 7)]"

cat >"$T/s.scenario" <<'INI'
[run]
duration_s = 4
[gap far]
group = 3
start_s = 1
length_s = 1e308
INI
"$DITHERLAB" synth --channels "$CH" --scenario "$T/s.scenario" -q -o "$T/s.h5" >/dev/null 2>&1
check "a scenario gap of 1e308 s: the run is valid" "$DITHERLAB" validate "$T/s.h5"
check "a scenario gap of 1e308 s is cut to the run" gaps "$T/s.h5" "[(3, 2048, 6144)]"
done_testing
