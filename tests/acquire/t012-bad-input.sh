#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t012-bad-input.sh - bad input gets one clear line naming file and line,
# exit 1, and never a partial or overwritten output: a DBC with errors, a
# channel table whose signals the DBC lacks, logs that are garbage or
# truncated, audio files with a wrong channel count or a corrupt header,
# an existing output without --force.
. "$(dirname "$0")/../lib.sh"
TAB=$SRC/testdata/paper-imu.channels
$DITHERLAB synth -q --channels $TAB --duration 3 --candump $T/ok.log -o $T/ref.h5
printf 'BO_ 256 ACC1_BLOCK: 64 DAQ\n SG_ ACC1_SAMPLE_INDEX : 0|32@1+ (1,0) [0|0] "" X\n SG_ ACC1_X_0 : 500|24@1- (1,0) [0|0] "" X\n' >$T/bad.dbc
check_fails "DBC error names its line" 1 "bad.dbc:3: SG_ ACC1_X_0: Intel bits 500\|24 run past the 64-byte message" \
	$DITHERLAB acquire --from $T/ok.log --channels $TAB --dbc $T/bad.dbc -o $T/o1.h5
printf 'BO_ 256 ACC1_BLOCK: 64 DAQ\n SG_ ACC1_SAMPLE_INDEX : 0|32@1+ (1,0) [0|0] "" X\n' >$T/short.dbc
check_fails "DBC without the table's signals" 1 "channel 1x: the DBC has no signal ACC1_X" \
	$DITHERLAB acquire --from $T/ok.log --channels $TAB --dbc $T/short.dbc -o $T/o2.h5
head -c 100000 /dev/urandom | base64 >$T/garbage.log
check_fails "garbage log: an error, first bad line named" 1 "garbage.log: no frame of the protocol in [0-9]+ lines .*first malformed: line does not start with '\('" \
	$DITHERLAB acquire --from $T/garbage.log --channels $TAB -o $T/g.h5
{ cat $T/garbage.log; cat $T/ok.log; } >$T/mixed.log
$DITHERLAB acquire --from $T/mixed.log --channels $TAB -o $T/m.h5 2>$T/err
[ $? = 0 ] && grep -q "mixed.log:1: first malformed: line does not start with '('" $T/err &&
	$PYTHON $SRC/tests/acquire/runcmp.py $T/ref.h5 $T/m.h5 >/dev/null &&
	ok "garbage before a good log: counted, first line named, data intact" || { not_ok "mixed log"; sed 's/^/# /' $T/err; }
check_fails "garbage log with --strict" 1 "garbage.log:1: malformed: line does not start" \
	$DITHERLAB acquire --strict --from $T/garbage.log --channels $TAB -o $T/g2.h5
head -c 123457 $T/ok.log >$T/trunc.log
$DITHERLAB acquire --from $T/trunc.log --channels $TAB -o $T/t.h5 2>$T/err
[ $? = 0 ] && grep -Eq "trunc.log:[0-9]+: first malformed: .*\(last line is truncated\)" $T/err &&
	ok "truncated log: last line rejected as truncated" || { not_ok "truncated log"; sed 's/^/# /' $T/err; }
check_fails "existing output is kept without --force" 1 "exists" \
	$DITHERLAB acquire --from $T/ok.log --channels $TAB -o $T/t.h5
check "--force overwrites" $DITHERLAB acquire -q --force --from $T/ok.log --channels $TAB -o $T/t.h5
check "the overwritten file is the full run" $PYTHON $SRC/tests/acquire/runcmp.py $T/ref.h5 $T/t.h5
check_fails "missing input" 1 "cannot open '$T/nope.log'" \
	$DITHERLAB acquire --from $T/nope.log --channels $TAB -o $T/n.h5
sox -n -r 2048 -b 24 -c 4 $T/four.wav synth 1 sine 10
check_fails "audio with too few channels" 1 "four.wav: the file has 4 channels, the channel table needs 24" \
	$DITHERLAB acquire --from $T/four.wav --channels $TAB -o $T/a.h5
sox -D -n -r 2048 -b 24 -c 24 $T/full.wav synth 3 sine 100
head -c 200000 $T/full.wav >$T/cut.wav
$DITHERLAB acquire --from $T/cut.wav --channels $TAB -o $T/cut.h5 2>$T/err
[ $? = 0 ] && grep -q "cut.wav: file is truncated: 3368 sample frames" $T/err && ok "truncated WAV: imported, missing frames counted" ||
	{ not_ok "truncated WAV"; sed 's/^/# /' $T/err; }
head -c 4000 /dev/urandom >$T/corrupt.wav
check_fails "audio with a corrupt header" 1 "corrupt.wav: cannot read as an audio file" \
	$DITHERLAB acquire --from $T/corrupt.wav --channels $TAB -o $T/c.h5
ls $T | grep -Eq '^(o1|o2|g|g2|n|a|c)\.h5' && not_ok "failed imports left files: $(ls $T)" || ok "no output left by failed imports"
ls -a $T | grep -q 'tmp' && not_ok "temporary files left: $(ls -a $T)" || ok "no temporary files left"
check_fails "usage error" 2 "--from FILE is required" $DITHERLAB acquire --channels $TAB -o $T/x.h5
done_testing
