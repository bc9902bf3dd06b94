#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t030-audio.sh - audio files: a 24-channel WAV written by sox (an
# independent writer; tone 20 + 10 i Hz on file channel i+1, half full
# scale) imports with each tone at the right amplitude in m/s^2: 0.5 x
# 1.0 V full scale / 10 mV/g = 50 g = 490.3325 m/s^2, twice that with
# --full-scale 2; 16- and 32-bit integer and 32-bit float from sox too.  synth --audio in RF64, W64
# and FLAC imports sample for sample; RLG data come from a CSV or candump
# side file, or are recorded as absent.
. "$(dirname "$0")/../lib.sh"
TAB=$SRC/testdata/paper-imu.channels
CMP="$PYTHON $SRC/tests/acquire/runcmp.py"
args=""
for i in $(seq 0 23); do args="$args sine $((20 + 10 * i))"; done
check "sox writes a 24-channel 24-bit WAV" sox -D -n -r 2048 -b 24 -c 24 $T/tones.wav synth 3 $args vol 0.5
check "import" $DITHERLAB acquire -q --from $T/tones.wav --channels $TAB -o $T/tones.h5
check "audio import passes the schema validator" $DITHERLAB validate $T/tones.h5
check "each channel's tone at 490.3325 m/s^2" $PYTHON $SRC/tests/acquire/tones.py $T/tones.h5 20 10 490.3325
check "--full-scale 2 V doubles it" $DITHERLAB acquire -q --full-scale 2 --from $T/tones.wav --channels $TAB -o $T/fs2.h5
check "... to 980.665 m/s^2" $PYTHON $SRC/tests/acquire/tones.py $T/fs2.h5 20 10 980.665
check "sox writes 32-bit float" sox -D -n -r 2048 -e floating-point -b 32 -c 24 $T/float.wav synth 3 $args vol 0.5
check "float WAV imports" $DITHERLAB acquire -q --from $T/float.wav --channels $TAB -o $T/float.h5
check "float tones at 490.3325 m/s^2" $PYTHON $SRC/tests/acquire/tones.py $T/float.h5 20 10 490.3325
for bits in 16 32; do
	sox -D -n -r 2048 -b $bits -c 24 $T/i$bits.wav synth 3 $args vol 0.5
	$DITHERLAB acquire -q --from $T/i$bits.wav --channels $TAB -o $T/i$bits.h5 2>/dev/null
	check "$bits-bit integer WAV tones at 490.3325 m/s^2" $PYTHON $SRC/tests/acquire/tones.py $T/i$bits.h5 20 10 490.3325
done
cat >$T/absent.py <<'PY'
import sys, h5py
f = h5py.File(sys.argv[1], "r")
comp = {int(r[0]): float(r[4]) for r in f["quality/completeness"][()].tolist()}
ev = [e[2] for e in f["events"][()].tolist()]
ok = all(comp[1000 + g] == 0 for g in range(3)) and any(b"no RLG data" in e for e in ev) \
    and f["rlg/counts"].shape[0] == 0 and f["provenance"].attrs["source_kind"] == b"audio"
sys.exit(0 if ok else 1)
PY
check "no side file: RLG recorded as absent" $PYTHON $T/absent.py $T/tones.h5
check_fails "--strict: no RLG data is an error" 1 "tones.wav: no RLG data .*--strict" \
	$DITHERLAB acquire --strict --from $T/tones.wav --channels $TAB -o $T/strict.h5
[ ! -e $T/strict.h5 ] && ok "--strict left no file" || not_ok "--strict left a file"

# synth --audio: every container, sample for sample (24-bit keeps counts)
check "synth run, W64, RF64, RLG CSV, candump" $DITHERLAB synth -q --channels $TAB --duration 3 \
	--tone all:300:5 --noise 0.5 -o $T/ref.h5 --audio $T/s.w64 --audio-rlg $T/s.csv --candump $T/s.log
check "synth RF64" $DITHERLAB synth -q --channels $TAB --duration 3 --tone all:300:5 --noise 0.5 --audio $T/s.rf64
check "W64 + CSV side file imports" $DITHERLAB acquire -q --from $T/s.w64 --rlg $T/s.csv --channels $TAB -o $T/w64.h5
check "W64 + CSV: same run" $CMP $T/ref.h5 $T/w64.h5 --ignore-start
check "RF64 + candump side file imports" sh -c "$DITHERLAB acquire -q --from $T/s.rf64 --rlg $T/s.log --channels $TAB -o $T/rf64.h5 2>/dev/null"
check "RF64 + candump: same run" $CMP $T/ref.h5 $T/rf64.h5 --ignore-start
check "soxi reads our RF64" sh -c "soxi -c $T/s.rf64 | grep -qx 24"
# FLAC holds at most 8 channels: a 2-point table
sed -n '/^\[daq\]/,/^\[point 3\]/p' $TAB | sed '$d' >$T/two.channels
check "synth FLAC (6 channels)" $DITHERLAB synth -q --channels $T/two.channels --duration 3 \
	--tone all:100:3 -o $T/ref2.h5 --audio $T/s.flac
check "FLAC imports" $DITHERLAB acquire -q --from $T/s.flac --channels $T/two.channels -o $T/flac.h5
check "FLAC: same samples" $CMP $T/ref2.h5 $T/flac.h5 --ignore-start
check_fails "24 channels do not fit FLAC" 1 "x.flac: FLAC holds at most 8 channels, the channel table needs 24" \
	$DITHERLAB synth -q --channels $TAB --duration 1 --audio $T/x.flac
done_testing
