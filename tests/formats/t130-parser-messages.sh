#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t130-parser-messages.sh - what the input parsers say (issue 11): one
# line, `FILE:LINE: problem`, the right file and line, both values or both
# keys; long comment lines accepted in every INI file (inih reads 200-byte
# lines); bad scenario values exit 1 with FILE:LINE, not 2.
. "$(dirname "$0")/../lib.sh"
TAB=$SRC/testdata/paper-imu.channels
IMU=$SRC/testdata/paper-imu-before.imu
long=$(printf 'c%.0s' $(seq 400))

# ---- long lines: comments of any length; the limit named otherwise
{ echo "; $long"; cat $TAB; } >$T/long.channels
sed "s/^sample_rate_Hz = 2048.*/sample_rate_Hz = 2048   ; $long/" $TAB >$T/inline.channels
{ echo "; $long"; cat $IMU; } >$T/long.imu
printf '; %s\n[run]\nduration_s = 1   ; %s\n' "$long" "$long" >$T/long.scenario
check "a 400-character comment line in a channel table" $DITHERLAB synth -q --channels $T/long.channels --duration 1 -o $T/l1.h5
check "a 400-character inline comment in a channel table" $DITHERLAB synth -q --channels $T/inline.channels --duration 1 -o $T/l2.h5
check "a 400-character comment line in an IMU file" $DITHERLAB model modes $T/long.imu
check "long comments in a scenario" $DITHERLAB synth -q --channels $TAB --scenario $T/long.scenario -o $T/l3.h5
n=$(( $(grep -n '^\[point 1\]' $TAB | cut -d: -f1) + 1 ))
sed "${n}i serial = $long" $TAB >$T/longval.channels
check_fails "a 400-character value: the limit and the line named" 1 \
	"longval.channels:$n: line is longer than 197 characters without its comment" \
	$DITHERLAB synth -q --channels $T/longval.channels --duration 1 -o $T/l4.h5

# ---- DBC: a string that runs past its line gives one line
printf 'BO_ 256 X: 8 DAQ\n SG_ A : 0|8@1+ (1,0) [0|0] "m/s X\n SG_ B : 8|8@1+ (1,0) [0|0] "" X\n "\n' >$T/unterm.dbc
$DITHERLAB acquire --dbc $T/unterm.dbc --dump-dbc >/dev/null 2>$T/err
st=$?
[ $st = 1 ] && [ "$(wc -l <$T/err)" = 1 ] && grep -q "unterm.dbc:3: .*missing '\"'" $T/err &&
	ok "unterminated DBC string: one line, FILE:LINE, says a quote is missing" ||
	{ not_ok "unterminated DBC string (exit $st)"; sed 's/^/# /' $T/err; }

# ---- RLG side files are named in their own warnings and errors
sox -D -n -r 2048 -b 24 -c 24 $T/rec.wav synth 3 sine 100 vol 0.5
printf 'second,g1,g2,g3\n0,1,2,3\n1,1,2,3\n1,1,2,3\n' >$T/rlg.csv
$DITHERLAB acquire --from $T/rec.wav --rlg $T/rlg.csv --channels $TAB -o $T/r1.h5 2>$T/err
grep -q "rlg.csv: 3 duplicate frames dropped" $T/err && ! grep -q "rec.wav: 3 duplicate" $T/err &&
	ok "RLG CSV second repeated (3 gyros): the warning names the CSV" || { not_ok "CSV warning"; sed 's/^/# /' $T/err; }
check_fails "RLG CSV duplicate with --strict: the CSV's name and line" 1 "rlg.csv:4: duplicate frame" \
	$DITHERLAB acquire --strict --from $T/rec.wav --rlg $T/rlg.csv --channels $TAB -o $T/r2.h5
$DITHERLAB synth -q --channels $TAB --duration 3 --candump $T/side.log
sed -i '3s/.*/not a candump line/' $T/side.log
check_warns "RLG candump side log: the first malformed line is named in the side log" "side.log:3: first malformed" \
	$DITHERLAB acquire --from $T/rec.wav --rlg $T/side.log --channels $TAB -o $T/r3.h5

# ---- channel table: two gyros on one signal
sed 's/^\[gyro 2\]$/[gyro 2]\nsignal = RLG1_ANGLE/' $TAB >$T/g2.channels
line=$(grep -n '^\[gyro 2\]' $T/g2.channels | cut -d: -f1)
check_fails "two gyros sharing a signal: which two, which signal, where" 1 \
	"g2.channels:$line: gyros g1 and g2 both use signal RLG1_ANGLE" \
	$DITHERLAB synth -q --channels $T/g2.channels --duration 1 -o $T/g2.h5

# ---- scenario values: exit 1 with FILE:LINE (not a usage error)
printf '[run]\nduration_s = 1e9\n' >$T/d.scenario
check_fails "duration_s out of range: FILE:LINE, both value and range" 1 "d.scenario:2: \[run\] duration_s = 1e9 is out of range \(0, 2592000\]" \
	$DITHERLAB synth -q --channels $TAB --scenario $T/d.scenario -o $T/d.h5
printf '[run]\nsample_rate_Hz = 1e12\n' >$T/r.scenario
check_fails "sample_rate_Hz = 1e12: an error at its line, no crash" 1 "r.scenario:2: \[run\] sample_rate_Hz = 1e12 is out of range" \
	$DITHERLAB synth -q --channels $TAB --scenario $T/r.scenario -o $T/r.h5
printf '[run]\nduration_s = 2\n\n[tone hi]\nchannel = 1x\nfreq_Hz = 5000\namplitude = 1\n' >$T/n.scenario
check_fails "a tone above Nyquist: FILE:LINE with the frequency and Nyquist" 1 \
	"n.scenario:6: tone freq_Hz 5000 is not below the Nyquist frequency 1024 Hz \(2048 S/s\)" \
	$DITHERLAB synth -q --channels $TAB --scenario $T/n.scenario -o $T/n.h5
printf '[run]\nduration_s = 10\n\n[gap late]\ngroup = 3\nstart_s = 700\nlength_s = 1\n' >$T/g.scenario
check_fails "a gap after the end of the run: FILE:LINE, not dropped silently" 1 \
	"g.scenario:6: gap start_s 700 is not inside the run \(10 s\)" \
	$DITHERLAB synth -q --channels $TAB --scenario $T/g.scenario -o $T/g.h5
check_fails "... and as --gap, a usage error" 2 "a --gap starting at 7 s is not inside the run \(5 s\)" \
	$DITHERLAB synth -q --channels $TAB --duration 5 --gap 3:7:1 -o $T/g.h5
check_fails "mains hum above Nyquist is refused, not aliased" 2 "mains 1500 Hz is not below the Nyquist frequency 1024 Hz" \
	$DITHERLAB synth -q --channels $TAB --duration 1 --mains 0.1 --mains-freq 1500 -o $T/m.h5

# ---- IMU files
mline=$(grep -n '^mass_kg' $IMU | head -1 | cut -d: -f1)
sed "${mline}a mass_g = 9100" $IMU >$T/two.imu
check_fails "mass_kg and mass_g both given: both keys named" 1 \
	"two.imu:$((mline + 1)): 'mass_g' and 'mass_kg' \(line $mline\) in \[imu\]" \
	$DITHERLAB model modes $T/two.imu
sed '/^mass_kg = /d' $IMU >$T/nomass.imu
$DITHERLAB model modes $T/nomass.imu 2>$T/err
grep -q "nomass.imu:[0-9]*: \[imu\]: missing mass_kg" $T/err && ! grep -q "imu imu" $T/err &&
	ok "missing mass: [imu], not [imu imu]" || { not_ok "missing mass"; sed 's/^/# /' $T/err; }
first=$(grep -n '^\[' $IMU | head -1 | cut -d: -f1)
check_fails "an IMU file as a channel table: the first bad section's header line" 1 \
	"paper-imu-before.imu:$first: unknown section \[imu\]" \
	$DITHERLAB synth -q --channels $IMU --duration 1 -o $T/imu.h5
printf '[run]\nduration_s = 2\n\n[tone a]\nchannel = 1x\namplitude = 1\n' >$T/nf.scenario
check_fails "a tone without freq_Hz: its section's line" 1 "nf.scenario:4: \[tone a\] has no freq_Hz" \
	$DITHERLAB synth -q --channels $TAB --scenario $T/nf.scenario -o $T/nf.h5

# ---- --dry-run writes no run file and says so
$DITHERLAB synth -q --channels $TAB --duration 3 --gap 2:1:0.5 --candump $T/gap.log
$DITHERLAB acquire --dry-run --from $T/gap.log --channels $TAB 2>$T/err
grep -q "gap(s), .* samples missing (dry run: no run file written)" $T/err && ! grep -q "recorded in the run file" $T/err &&
	ok "--dry-run gap warning does not claim a run file" || { not_ok "--dry-run"; sed 's/^/# /' $T/err; }
done_testing
