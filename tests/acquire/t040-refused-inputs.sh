#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t040-refused-inputs.sh - inputs that used to be accepted silently (issue
# 10): each is now an error, or is imported with a warning naming both
# values and a run file that our own validator accepts.  The inputs come
# from independent writers: sox (24-bit WAVs), scipy.io.wavfile (float
# WAVs with NaN / inf / beyond +-1), Python's wave module (a hostile
# header), python-can (candump logs); h5py reads the results back.
. "$(dirname "$0")/../lib.sh"
TAB=$SRC/testdata/paper-imu.channels
MIN=-2147483648

# ---- audio: --full-scale that overdrives is clipped, counted, valid
sox -D -n -r 2048 -b 24 -c 24 $T/hot.wav synth 2 sine 100 vol 0.9
$DITHERLAB acquire --full-scale 2 --from $T/hot.wav --channels $TAB -o $T/hot.h5 2>$T/err
st=$?
[ $st = 0 ] && grep -Eq "hot.wav: [0-9]+ samples beyond the 24-bit range clipped at --full-scale 2 V" $T/err &&
	ok "--full-scale 2 on a 0.9 FS file: imported, clipping warned" || { not_ok "--full-scale clip (exit $st)"; sed 's/^/# /' $T/err; }
check "... and the run passes our own validate" $DITHERLAB validate $T/hot.h5
cat >$T/clipcount.py <<'PY'
# The clip count in /quality/rejects equals numpy's count of file samples
# whose doubled value is beyond the 24-bit range; every stored count fits.
import sys, h5py, numpy as np, scipy.io.wavfile as wf
rate, x = wf.read(sys.argv[1])
s = x.astype(np.int64) >> 8                       # 24-bit samples
want = int(np.count_nonzero(np.abs(2 * s) > 8388608))
f = h5py.File(sys.argv[2], "r")
rej = [(int(r), t.decode()) for r, c, t in f["quality/rejects"][()].tolist() if c == b"clipped"]
c = f["accel/counts"][()]
got = int(rej[0][1].split()[0]) if rej else -1
ok = want > 0 and got == want and c.max() <= 8388607 and c.min() >= -8388608
print("clipped: numpy %d, run %d; counts %d..%d" % (want, got, c.min(), c.max()))
sys.exit(0 if ok else 1)
PY
check "clip count in /quality/rejects = numpy's count, counts within 24 bits" \
	$PYTHON $T/clipcount.py $T/hot.wav $T/hot.h5
check_fails "--strict refuses clipping" 1 "hot.wav: .* clipped .*--strict" \
	$DITHERLAB acquire --strict --full-scale 2 --from $T/hot.wav --channels $TAB -o $T/hot2.h5

# ---- audio: a rate other than the table's is named with both values
sox -D -n -r 4096 -b 24 -c 24 $T/r4096.wav synth 1 sine 100 vol 0.5
check_warns "4096 S/s file with a 2048 S/s table: warning names both rates" \
	"r4096.wav: the file's sample rate 4096 S/s is not the channel table's 2048 S/s" \
	$DITHERLAB acquire --from $T/r4096.wav --channels $TAB -o $T/r4096.h5

# ---- channel table: one audio channel feeding two table channels
sed 's/^\[point 1\]$/[point 1]\ny_audio_channel = 1/' $TAB >$T/dup.channels
line=$(grep -n '^y_audio_channel = 1' $T/dup.channels | cut -d: -f1)
check_fails "duplicated audio_channel: error at its line naming both channels" 1 \
	"dup.channels:$line: channel 1y uses audio_channel 1, already used by channel 1x" \
	$DITHERLAB acquire --from $T/r4096.wav --channels $T/dup.channels -o $T/dup.h5

# ---- spectrum: --to past the end, --fmax above Nyquist
$DITHERLAB synth -q --channels $TAB --duration 4 -o $T/s4.h5
check_warns "--span past the end: warning names both times" "s4.h5: --span end 10 s is past the end of the run \(4.000 s\)" \
	$DITHERLAB spectrum --quiet $T/s4.h5 --span :10 -o $T/s4-spec.h5
check_warns "--fmax above Nyquist: warning names both frequencies" \
	"s4.h5: --fmax 5000 Hz is above the Nyquist frequency 1024 Hz \(2048 S/s\)" \
	$DITHERLAB spectrum --quiet $T/s4.h5 --fmax 5000 -o $T/s4-spec2.h5

# ---- float WAV: NaN is a gap, beyond +-1 / inf clipped, empty is an error
cat >$T/mkfloat.py <<'PY'
import sys, numpy as np, scipy.io.wavfile as wf
d = sys.argv[1]
x = np.zeros((2048, 24), dtype=np.float32)
x[:, 0] = 0.5 * np.sin(0.1 * np.arange(2048))
x[100:102, 0] = np.nan          # point 1, rows 100-101
x[500, 4] = np.nan              # point 2 (channel 2y), row 500
x[700, 2] = 1.5                 # beyond full scale
x[701, 2] = np.inf
x[702, 2] = -np.inf
x[703, 2] = 1.0                 # exactly full scale: not counted
wf.write(d + "/nan.wav", 2048, x)
wf.write(d + "/empty.wav", 2048, np.zeros((0, 24), dtype=np.int32))
PY
check "scipy writes float WAVs" $PYTHON $T/mkfloat.py $T
$DITHERLAB acquire --from $T/nan.wav --channels $TAB -o $T/nan.h5 2>$T/err
st=$?
[ $st = 0 ] && grep -q "nan.wav: 3 NaN samples" $T/err && grep -q "nan.wav: 3 samples beyond the 24-bit range clipped" $T/err &&
	ok "NaN and out-of-range float samples: warned with counts" || { not_ok "float WAV (exit $st)"; sed 's/^/# /' $T/err; }
check "... the run passes our own validate" $DITHERLAB validate $T/nan.h5
cat >$T/nancheck.py <<'PY'
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
c = f["accel/counts"][()]
gaps = sorted(tuple(int(v) for v in g) for g in f["quality/gaps"][()].tolist())
comp = {int(r[0]): float(r[4]) for r in f["quality/completeness"][()].tolist()}
bad = []
if gaps != [(1, 100, 2), (2, 500, 1)]:
    bad.append("gaps %s" % gaps)
if not (np.all(c[100:102, 0:3] == np.iinfo(np.int32).min) and np.all(c[500, 3:6] == np.iinfo(np.int32).min)):
    bad.append("gap rows are not the fill value")
if np.count_nonzero(c == np.iinfo(np.int32).min) != 3 * 3:
    bad.append("%d fill values, want 9" % np.count_nonzero(c == np.iinfo(np.int32).min))
if list(c[700:704, 2]) != [8388607, 8388607, -8388608, 8388607]:
    bad.append("clipped values %s" % list(c[700:704, 2]))
if not (abs(comp[1] - 2046 / 2048) < 1e-12 and abs(comp[2] - 2047 / 2048) < 1e-12):
    bad.append("completeness %s" % comp)
print("; ".join(bad) or "ok")
sys.exit(1 if bad else 0)
PY
check "NaN rows are gap records + fill values, clipped at +-2^23, completeness < 100 %" $PYTHON $T/nancheck.py $T/nan.h5
check_fails "zero-frame WAV is an error" 1 "empty.wav: the file holds no sample frames" \
	$DITHERLAB acquire --from $T/empty.wav --channels $TAB -o $T/empty.h5
printf 'second,g1,g2,g3\n' >$T/head.csv
check_fails "header-only RLG CSV is an error naming the CSV" 1 "head.csv: no RLG data" \
	$DITHERLAB acquire --from $T/r4096.wav --rlg $T/head.csv --channels $TAB -o $T/head.h5

# ---- a hostile header: 2e9 S/s in 1.2 kB (written with Python's struct:
# its byte rate, 1.44e11, does not fit the 32-bit field and wraps)
cat >$T/mkrate.py <<'PY'
import sys, struct
ch, rate, frames = 24, 2000000000, 16
data = bytes(ch * 3 * frames)
fmt = struct.pack("<HHLLHH", 1, ch, rate, (rate * ch * 3) & 0xFFFFFFFF, ch * 3, 24)
body = b"WAVE" + b"fmt " + struct.pack("<L", len(fmt)) + fmt + b"data" + struct.pack("<L", len(data)) + data
open(sys.argv[1], "wb").write(b"RIFF" + struct.pack("<L", len(body)) + body)
PY
$PYTHON $T/mkrate.py $T/fast.wav
check_fails "a header claiming 2e9 S/s is refused (schema limit 1e6)" 1 \
	"fast.wav: the header's sample rate 2000000000 S/s is out of range \(0, 1e\+06\]" \
	$DITHERLAB acquire --from $T/fast.wav --channels $TAB -o $T/fast.h5

# ---- times: overflowing log time stamps, start times out of range
$DITHERLAB synth -q --channels $TAB --duration 2 --candump $T/syn.log
cat >$T/mklog.py <<'PY'
# python-can writes the log again, and a first frame of its own (after a
# large stamp python-can would clamp every later one to it); the test
# then sets that frame's stamp to 999999999999999999 s (18 digits, more
# than a float holds).
import sys, can
msgs = list(can.CanutilsLogReader(sys.argv[1]))
first = msgs[0]
w = can.CanutilsLogWriter(sys.argv[2] + ".head", channel="can0")
w.on_message_received(first)
w.stop()
w = can.CanutilsLogWriter(sys.argv[2] + ".body", channel="can0")
for m in msgs[1:]:
    w.on_message_received(m)
w.stop()
PY
check "python-can writes the log" $PYTHON $T/mklog.py $T/syn.log $T/huge.log
sed -E 's/^\([0-9]+\./(999999999999999999./' $T/huge.log.head | cat - $T/huge.log.body >$T/huge.log
$DITHERLAB acquire --from $T/huge.log --channels $TAB -o $T/huge.h5 2>$T/err
st=$?
start=$($PYTHON -c "import h5py,sys; print(h5py.File(sys.argv[1],'r')['run'].attrs['start_time_utc'].decode())" $T/huge.h5 2>/dev/null)
[ $st = 0 ] && grep -q "huge.log:1: first malformed: timestamp 999999999999999999 s is after 2200-01-01" $T/err &&
	case $start in 2027-01-01T*) true ;; *) false ;; esac &&
	ok "a 999999999999999999 s time stamp is a malformed line; the start is the log's real one ($start)" ||
	{ not_ok "huge time stamp (exit $st, start '$start')"; sed 's/^/# /' $T/err; }
# 10 digits, above 2^31: an int32 accumulator would overflow
head -1 $T/huge.log.body | sed -E 's/^\(([0-9]+)\.[0-9]{6}\)/(\1.9999999999)/' >$T/frac.log
cat $T/huge.log.body >>$T/frac.log
$DITHERLAB acquire --strict --from $T/frac.log --channels $TAB -o $T/frac.h5 2>$T/err
grep -q "frac.log:1: malformed: timestamp has 10 decimal places, not 6 or 9" $T/err && [ "$(wc -l <$T/err)" = 1 ] &&
	ok "a 10-digit time stamp fraction: one clean error (no overflow: UBSan build too)" ||
	{ not_ok "10-digit fraction"; sed 's/^/# /' $T/err; }
for v in 1e300 -1e12; do
	printf '[run]\nduration_s = 1\nstart_unix_s = %s\n' $v >$T/t.scenario
	check_fails "scenario start_unix_s = $v: error at its line" 1 "t.scenario:3: \[run\] start_unix_s = $v is out of range \[0, 7258118400\]" \
		$DITHERLAB synth -q --channels $TAB --scenario $T/t.scenario -o $T/t$v.h5
done
for v in 1e15 9e18 -5; do
	check_fails "--start-time $v is refused" 2 "--start-time: '$v' is outside 1970-01-01 .. 2200-01-01" \
		$DITHERLAB synth -q --channels $TAB --duration 1 --start-time $v -o $T/st.h5
done
$DITHERLAB acquire -q --start-time 0 --from $T/syn.log --channels $TAB -o $T/st0.h5
ns=$($PYTHON -c "import h5py,sys; print(int(h5py.File(sys.argv[1],'r')['run'].attrs['start_time_unix_ns']))" $T/st0.h5)
[ "$ns" = 0 ] && ok "--start-time 0 is kept (1970-01-01), not replaced by the log's time" || not_ok "--start-time 0 gave $ns"

# ---- synth --audio x.flac with 24 channels: said before anything is written
check_fails "FLAC with 24 channels: refused, naming 8, 24 and the alternatives" 1 \
	"x.flac: FLAC holds at most 8 channels, the channel table needs 24 .*use .wav, .w64 or .caf" \
	$DITHERLAB synth -q --channels $TAB --duration 1 -o $T/flac-run.h5 --audio $T/x.flac
[ ! -e $T/x.flac ] && [ ! -e $T/flac-run.h5 ] && ok "... and nothing was written" || not_ok "files written: $(ls $T | grep flac)"
check "CAF holds 24 channels" $DITHERLAB synth -q --channels $TAB --duration 1 --audio $T/x.caf
check "... and imports" $DITHERLAB acquire -q --from $T/x.caf --channels $TAB -o $T/caf.h5

# ---- docs: paths the README names exist; make test/demo make ./ditherlab
missing=""
for p in $(grep -oE '(tests|scripts|formats|testdata)/[A-Za-z0-9_./-]+\.(sh|py|md|dbc|channels|imu|scenario)' $SRC/README.md | sort -u); do
	[ -e "$SRC/$p" ] || missing="$missing $p"
done
[ -z "$missing" ] && ok "every file the README names exists" || not_ok "README names missing files:$missing"
for target in test demo; do
	make -C $SRC -n -B $target 2>/dev/null | grep -q 'ln -sf .*ditherlab ditherlab' &&
		ok "make $target makes the ./ditherlab link" || not_ok "make $target does not make ./ditherlab"
done
grep -q '~20 MB' $SRC/README.md && not_ok "README still says ~20 MB for the import" || ok "README import memory matches the measured 28-29 MB"
done_testing
