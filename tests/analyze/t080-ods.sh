#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t080-ods.sh - `ditherlab ods` against the known truth of issue 14: a block
# whose products of inertia and centroid are not the nominal file's, driven
# by three known complex dither torques; the accelerations come from the
# independent numpy model (tests/model/truthrun.py), the run from a WAV
# through `acquire`.  Amplitudes within 0.5 % and phases within 0.5 deg;
# the ODS file read by h5py equals the JSON; CSV and Markdown hold the
# same records; amplitudes are `peaks`'s, phases and coherences scipy's;
# gap segments are `spectrum`'s;
# bad input is a one-line error.
. "$(dirname "$0")/../lib.sh"
. "$SRC/tests/model/knowntruth.sh"
CHK="$PYTHON $SRC/tests/analyze/odscheck.py"
TAB=$SRC/testdata/paper-imu.channels
D=$DITHERLAB

check "the known-truth run (numpy model, WAV, acquire)" truth_run $T/t
R=$T/t/run.h5
# the perturbed block reads the same in both models: what `model torque` and
# `model fit` are tested against is the block the run came from
check "truth IMU: ditherlab model frf equals refmodel's (1e-5 dB, 1e-3 deg)" sh -c \
	"$D model frf $T/t/true.imu --fmin 480 --fmax 680 --step 0.5 --quiet -o $T/frf.csv &&
	 $PYTHON $SRC/tests/model/refmodel.py frf $T/t/true.imu 480 680 0.5 >$T/ref.csv &&
	 $PYTHON -c \"import numpy as np, sys
a = np.loadtxt('$T/frf.csv', delimiter=',', comments='#', skiprows=4)
b = np.loadtxt('$T/ref.csv', delimiter=',')
m = b[:, 1::2] > -250
sys.exit(not (a.shape == b.shape and np.abs(a[:, 1::2] - b[:, 1::2])[m].max() < 1e-5 and
              np.abs((a[:, 2::2] - b[:, 2::2] + 180) % 360 - 180)[m].max() < 1e-3))\""
check "ods -o ODS.h5 --format json" sh -c "$D ods -q $R -o $T/ods.h5 --format json >$T/ods.json"
check "amplitudes within 0.5 %, phases within 0.5 deg of the truth" $CHK truth $T/t/run-truth.json $T/ods.json
sed 's/^/# /' $T/.out
check "flat-top, 1 Hz, --reference 1x" sh -c "$D ods -q $R --window flattop --resolution 1 --reference 1x --format json >$T/ft.json"
check "... also within 0.5 % and 0.5 deg" $CHK truth $T/t/run-truth.json $T/ft.json
sed 's/^/# /' $T/.out
check "--span 5:25 --select 1,2,5x" sh -c "$D ods -q $R --span 5:25 --select 1,2,5x --format csv >$T/sel.csv"
check "... 7 channels per gyro" sh -c "test \$(grep -c '^g[0-9]' $T/sel.csv) = 21 && grep -q '^g2,.*,5x,5,x,' $T/sel.csv"
check "ODS.h5 read by h5py equals the JSON, hashed run" $CHK h5 $T/ods.h5 $T/ods.json $R
check "ods ODS.h5 prints the file's shapes" sh -c "$D ods $T/ods.h5 --format json >$T/back.json"
check_fails "... refusing a run's options" 2 "ods.h5 is an ODS file: its shapes were taken with its own options" \
	$D ods $T/ods.h5 --window flattop
check_fails "... and --reference" 2 "ods.h5 is an ODS file" $D ods $T/ods.h5 --reference 1x
check "... the records of the run's" $PYTHON -c "import json,sys; a,b=(json.load(open(p))['records'] for p in sys.argv[1:]); sys.exit(a!=b)" $T/ods.json $T/back.json
check "csv and md" sh -c "$D ods -q $R --format csv >$T/ods.csv && $D ods -q $R >$T/ods.md"
check "json, csv and md hold the same records" $CHK shapes $T/ods.json $T/ods.csv $T/ods.md
check "phases and coherences equal scipy.signal.csd / coherence" $CHK scipy $R $T/ods.json
check "--span 5:25" sh -c "$D ods -q $R --span 5:25 --format json >$T/span.json"
check "... equal scipy's on samples 5..25 s" $CHK scipy $R $T/span.json 5:25
check "a noisy run (1 m/s^2 RMS, coherence down to 0.3)" $D synth -q --channels $TAB --duration 12 \
	--tone 1x:490.3:0.6 --tone 1x:570.6:0.6 --tone 1x:669.8:0.6 --tone all:490.3:0.05 \
	--tone all:570.6:0.05:90 --tone all:669.8:0.05:-45 --noise 1.0 -o $T/noisy.h5
check "... ods" sh -c "$D ods -q $T/noisy.h5 --format json >$T/noisy.json"
check "... phases and coherences equal scipy's" $CHK scipy $T/noisy.h5 $T/noisy.json
check "peaks of the same run" sh -c "$D peaks -q $R --format json >$T/peaks.json"
check "amplitudes are the peaks estimator's" $CHK peaks $T/ods.json $T/peaks.json

# a gap in point 4's channels: segments skipped and counted as `spectrum` does
check "run with a gap" $D synth -q --channels $TAB --duration 12 --tone all:490.3:0.3 \
	--tone all:570.6:0.2 --tone all:669.8:0.1 --noise 0.01 --gap 4:5:0.25 -o $T/gap.h5
check "spectrum of it" $D spectrum -q $T/gap.h5 -o $T/gap-spec.h5
check_warns "ods warns of the skipped segments" "gap.h5: gyro g1: [0-9]+ segments skipped because they touch a gap" \
	sh -c "$D ods -q $T/gap.h5 --format json >$T/gap.json"
check "... and counts them as spectrum" $CHK gaps $T/gap.json $T/gap-spec.h5

# ---- bad input: one line each, exit 1 ----
sed '/^\[gyro/,$d' $TAB >$T/nogyro.channels
$D synth -q --channels $T/nogyro.channels --duration 4 --tone all:490:0.3 -o $T/nogyro.h5
check_fails "a run without gyros" 1 "nogyro.h5: the run's channel table has no gyros" $D ods $T/nogyro.h5
sed 's/^dither_Hz = 570/dither_Hz = 600/' $TAB >$T/f600.channels
$D acquire -q --from $T/t/run.wav --rlg $T/t/run-rlg.csv --channels $T/f600.channels -o $T/f600.h5
check_fails "a dither frequency that is not in the run" 1 \
	"f600.h5: gyro g2: no dither tone found within 5 Hz of its nominal 600 Hz .*check the channel table's dither_Hz" \
	$D ods $T/f600.h5
check "--gyro g3,g1 leaves the one not found out" sh -c "$D ods -q $T/f600.h5 --gyro g3,g1 --format csv >$T/g31.csv"
check "... g3's rows, then g1's" sh -c "test \$(grep -c '^g3,' $T/g31.csv) = 24 && test \$(grep -c '^g1,' $T/g31.csv) = 24 &&
	! grep -q '^g2,' $T/g31.csv && grep -m1 '^g[0-9]' $T/g31.csv | grep -q '^g3,'"
check_fails "--gyro g4 of a 3-gyro run" 1 "run.h5: --gyro g4: the run has 3 gyros" $D ods $R --gyro g4
check_fails "... nor within --search 1 of the right one" 1 "gyro g1: no dither tone found within 1 Hz of its nominal 490 Hz" \
	$D ods $R --search 1
$D synth -q --channels $TAB --duration 4 --tone 1x:490:0.3 --tone 1x:570:0.3 --tone 1x:670:0.3 --noise 0 -o $T/dead.h5
check_fails "a dead reference" 1 "dead.h5: reference channel 2x has no response at gyro g1's 490.000 Hz" \
	$D ods $T/dead.h5 --reference 2x
check_warns "dead channels are warned of" "dead.h5: gyro g1: 23 channels with no response at 490.000 Hz" $D ods -q $T/dead.h5
$D synth -q --channels $TAB --duration 4 --noise 0 -o $T/zero.h5
check_fails "an all-zero run" 1 "zero.h5: gyro g1: no response at all within 5 Hz" $D ods $T/zero.h5
check_fails "--reference not a channel" 1 "run.h5: --reference 9x: no such channel among the 24 analysed" \
	$D ods $R --reference 9x
check_fails "--reference outside --select" 1 "--reference 3x: no such channel among the 6 analysed" \
	$D ods $R --select 1,2 --reference 3x
check_fails "--average peak-hold" 1 "an ODS needs linear \(rms\) averaging" $D ods $R --average peak-hold
check_fails "a span without a whole segment" 1 "shorter than one spectral segment" $D ods $R --span 0:1.5
check_fails "two runs" 2 "ods: error: expected one run file" $D ods $R $R

# ---- the reader refuses damaged ODS files ----
cat >$T/damage.py <<'PY'
import shutil, sys, h5py, numpy as np
src, out, what = sys.argv[1:4]
shutil.copy(src, out)
f = h5py.File(out, "r+")
if what == "coherence":
    L = f["lines"][()]; L["coherence"][3] = 2.0; f["lines"][...] = L
elif what == "reference":
    G = f["gyros"][()]; G["reference"][1] = 99; f["gyros"][...] = G
elif what == "rank":
    L = f["lines"][()]; del f["lines"]; f["lines"] = np.stack([L, L])
elif what == "attr":
    del f["ods"].attrs["resolution_Hz"]
elif what == "count":
    L = f["lines"][()]; del f["lines"]; f["lines"] = L[:-1]
PY
for w in "coherence:/lines: record 3: .*coherence outside 0..1" "reference:/gyros: record 1 .*reference 99" \
	"rank:/lines: has 2 dimensions, expected 1" "attr:/ods: attribute 'resolution_Hz' is missing" \
	"count:/lines: 71 records, /gyros' n_lines add up to 72"; do
	$PYTHON $T/damage.py $T/ods.h5 $T/bad.h5 ${w%%:*}
	check_fails "damaged ODS file (${w%%:*}) refused by the reader" 1 "bad.h5: ${w#*:}" \
		$D ods $T/bad.h5
done
done_testing
