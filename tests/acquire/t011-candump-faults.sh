#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t011-candump-faults.sh - a log with deliberately dropped, duplicated,
# reordered and late frames, garbage and bad frames imports with exactly
# those gaps and counts recorded (tests/acquire/mangle.py says what was
# done, checkrun.py reads the run file with h5py).
. "$(dirname "$0")/../lib.sh"
TAB=$SRC/testdata/paper-imu.channels
check "clean log" $DITHERLAB synth -q --channels $TAB --duration 3 --seed 3 \
	--tone all:100:1 --candump $T/clean.log
check "mangle" $PYTHON $SRC/tests/acquire/mangle.py $T/clean.log $T/bad.log $T/expect.json
$DITHERLAB acquire --from $T/bad.log --channels $TAB --reorder-rows 1024 -o $T/bad.h5 2>$T/warn
st=$?
[ $st = 0 ] && ok "import succeeds with warnings" || not_ok "import exit $st"
check "damaged import passes the schema validator" $DITHERLAB validate $T/bad.h5
check "gaps, counts and reject lines exact" $PYTHON $SRC/tests/acquire/checkrun.py $T/bad.h5 $T/expect.json
grep -q "warning: .*bad.log: 3 duplicate frames dropped" $T/warn && ok "warns about duplicates" || not_ok "no duplicate warning"
grep -q "warning: .*bad.log: 5 frames dropped before the log" $T/warn && ok "warns about DROPCOUNT drops" || not_ok "no drop warning"
l=$($PYTHON -c "import json;print(json.load(open('$T/expect.json'))['malformed_lines'][0])")
grep -q "bad.log:$l: first malformed:" $T/warn && ok "first malformed line named ($l)" || { not_ok "first malformed line"; sed 's/^/# /' $T/warn; }
$DITHERLAB acquire --dry-run --from $T/bad.log --channels $TAB --reorder-rows 1024 2>$T/dry
# the same warnings, except that a dry run says it wrote no run file
sed 's/: wrote .*//; s/: dry run.*//; s/ (recorded in the run file)//' $T/warn >$T/w1
sed 's/: wrote .*//; s/: dry run.*//; s/ (dry run: no run file written)//' $T/dry >$T/w2
cmp -s $T/w1 $T/w2 && grep -q "dry run, nothing written: 6144 rows" $T/dry && ok "--dry-run reports the same, writes nothing" || { not_ok "--dry-run"; diff $T/w1 $T/w2 | sed 's/^/# /'; }
check_fails "--strict makes the first problem an error" 1 "bad.log:[0-9]+: .*\(--strict\)" \
	$DITHERLAB acquire -q --strict --from $T/bad.log --channels $TAB --reorder-rows 1024 -o $T/strict.h5
[ ! -e $T/strict.h5 ] && ok "--strict leaves no output" || not_ok "--strict left a file"
done_testing
