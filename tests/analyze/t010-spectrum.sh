#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t010-spectrum.sh - `ditherlab spectrum` against scipy.signal.welch on the
# same data read with h5py (every window, PSD and power scaling, 1e-6
# relative), the CSV and UFF 58/58b exports read back independently, gap
# skipping, provenance, and bad input.
. "$(dirname "$0")/../lib.sh"
# FFTW wisdom goes to the scratch directory, not the user's cache
export DITHERLAB_FFTW_WISDOM="$T/fftw-wisdom"

CH="$SRC/testdata/paper-imu.channels"
run="$T/run.h5"
check "synth a 20 s run" "$DITHERLAB" synth --channels "$CH" --duration 20 --noise 0.05 \
	--tone 1x:570.37:0.623 --tone 3y:490.13:1.5 --tone all:669.81:0.2 --tone all:100:0.3 \
	-q -o "$run"

for w in hann flattop hamming blackman-harris rect; do
	check "spectrum --window $w" "$DITHERLAB" spectrum "$run" -o "$T/spec-$w.h5" --window $w --quiet --no-wisdom
done

cat >"$T/welch.py" <<'PY'
import sys, h5py, numpy as np, scipy.signal as ss
run, spec, win = sys.argv[1], sys.argv[2], sys.argv[3]
names = {'hann': 'hann', 'flattop': 'flattop', 'hamming': 'hamming',
         'blackman-harris': 'blackmanharris', 'rect': 'boxcar'}
with h5py.File(run, 'r') as f:
    counts = f['/accel/counts']
    conv = f['/accel/conversion'][()]
    off = f['/accel/offset'][()]
    fs = float(f['/accel'].attrs['sample_rate_Hz'])
    x = counts[()] * conv + off
with h5py.File(spec, 'r') as s:
    g = s['/spectrum']
    psd, rms, peak = g['psd'][()], g['rms'][()], g['peak'][()]
    fr = g['frequency_Hz'][()]
    assert g.attrs['window'].decode() == win, g.attrs['window']
    nper = int(g.attrs['segment_length']); hop = int(g.attrs['hop'])
    assert s.attrs['format'].decode() == 'ditherlab-spectrum'
    assert 'spectrum' in s['provenance'].attrs['command_line'].decode()   # formats/provenance.md
    assert s['provenance'].attrs['source_kind'] == b'spectrum' and s.attrs['format_version'] == 2
    assert s['provenance'].attrs['source_file'].decode() == run
    nav = s['/channels']['n_averages']
assert nper == 4096 and hop == 2048, (nper, hop)
worst = 0.0
for c in range(x.shape[1]):
    f1, p1 = ss.welch(x[:, c], fs=fs, window=names[win], nperseg=nper, noverlap=nper - hop,
                      detrend='constant', scaling='density')
    f2, p2 = ss.welch(x[:, c], fs=fs, window=names[win], nperseg=nper, noverlap=nper - hop,
                      detrend='constant', scaling='spectrum')
    n = psd.shape[1]
    assert np.allclose(f1[:n], fr, rtol=0, atol=1e-12)
    # line 0 is excluded: after mean removal it is rounding noise in both
    for ours, ref in ((psd[c, 1:], p1[1:n]), (rms[c, 1:] ** 2, p2[1:n])):
        rel = np.max(np.abs(ours - ref) / ref)
        worst = max(worst, rel)
    # peak = sqrt(2) * rms off DC
    assert np.allclose(peak[c, 1:], np.sqrt(2) * rms[c, 1:], rtol=1e-12)
assert worst < 1e-6, worst
assert (nav == (x.shape[0] - nper) // hop + 1).all()
print('%s: max relative difference to scipy.signal.welch %.2e' % (win, worst))
PY
for w in hann flattop hamming blackman-harris rect; do
	check "$w equals scipy.signal.welch within 1e-6" $PYTHON "$T/welch.py" "$run" "$T/spec-$w.h5" $w
done

# non-default settings: 1 Hz lines, 75 % overlap, linear detrend, span
check "spectrum with 1 Hz, 75% overlap, linear detrend, --from/--to" \
	"$DITHERLAB" spectrum "$run" -o "$T/s1.h5" --resolution 1 --overlap 0.75 --detrend linear \
	--span 2:12 --select 1x,3 --fmax 0 --asd --quiet
check "1 Hz spectrum equals scipy (linear detrend, span, channel subset)" $PYTHON - "$run" "$T/s1.h5" <<'PY'
import sys, h5py, numpy as np, scipy.signal as ss
with h5py.File(sys.argv[1], 'r') as f:
    x = f['/accel/counts'][4096:24576, :] * f['/accel/conversion'][()] + f['/accel/offset'][()]
with h5py.File(sys.argv[2], 'r') as s:
    g = s['/spectrum']
    psd, asd = g['psd'][()], g['asd'][()]
    names = [n.decode() for n in s['/channels']['name']]
    assert names == ['1x', '3x', '3y', '3z'], names
    assert abs(g.attrs['time_from_s'] - 2) < 1e-12 and abs(g.attrs['time_to_s'] - 12) < 1e-12
    assert psd.shape == (4, 1025), psd.shape
    assert abs(g.attrs['enbw_Hz'] - 1.5) < 1e-12
for i, c in enumerate([0, 6, 7, 8]):
    _, p = ss.welch(x[:, c], fs=2048, window='hann', nperseg=2048, noverlap=1536, detrend='linear')
    assert np.max(np.abs(psd[i, 1:] - p[1:]) / p[1:]) < 1e-6
    assert np.allclose(asd[i], np.sqrt(psd[i]), rtol=1e-12)
PY

# the parallel-inflate reader and the plain HDF5 reads give the same bits
check "spectrum --plain-reads" "$DITHERLAB" spectrum "$run" -o "$T/plain.h5" --plain-reads --no-wisdom --quiet
check "plain and parallel reads identical" $PYTHON -c "
import h5py, numpy as np
a = h5py.File('$T/plain.h5')['/spectrum/psd'][()]; b = h5py.File('$T/spec-hann.h5')['/spectrum/psd'][()]
assert np.array_equal(a, b)"
# FFTW wisdom is saved after planning and reused
check "spectrum with wisdom" "$DITHERLAB" spectrum "$run" -o "$T/w1.h5" --quiet
if grep -q "fftw_wisdom" "$T/fftw-wisdom" 2>/dev/null; then ok "FFTW wisdom saved"; else not_ok "FFTW wisdom saved"; fi
check "second run with the cached wisdom" "$DITHERLAB" spectrum "$run" -o "$T/w2.h5" --quiet
check "spectra with and without wisdom agree" $PYTHON -c "
import h5py, numpy as np, sys
a = h5py.File('$T/w1.h5')['/spectrum/psd'][()]; b = h5py.File('$T/spec-hann.h5')['/spectrum/psd'][()]
assert np.allclose(a[:, 1:], b[:, 1:], rtol=1e-9, atol=0)"

# exports
check "spectrum with CSV and UFF exports" "$DITHERLAB" spectrum "$run" -o "$T/e.h5" \
	--csv "$T/e.csv" --uff "$T/e.uff" --quiet
check "spectrum UFF binary, PSD" "$DITHERLAB" spectrum "$run" --uff "$T/eb.uff" \
	--uff-format binary --uff-quantity psd --quiet
check "CSV and UFF 58/58b read back by an independent parser" $PYTHON - "$T/e.h5" "$T/e.csv" "$T/e.uff" "$T/eb.uff" "$SRC/tests/formats" <<'PY'
import sys, csv, h5py, numpy as np
sys.path.insert(0, sys.argv[5])
import uff58_parse
with h5py.File(sys.argv[1], 'r') as s:
    peak, psd = s['/spectrum/peak'][()], s['/spectrum/psd'][()]
    fr = s['/spectrum/frequency_Hz'][()]
rows = list(csv.reader(open(sys.argv[2])))
assert rows[0][0] == 'frequency_Hz'
assert rows[0][1] == 'point 1 x peak (m/s^2)' and rows[0][24] == 'point 8 z peak (m/s^2)', rows[0][:2]
data = np.array(rows[1:], float)
assert data.shape == (1601, 25)
assert np.allclose(data[:, 0], fr) and np.allclose(data[:, 1:].T, peak, rtol=1e-9, atol=0)
for path, ref, ftype, binary in ((sys.argv[3], peak, 12, False), (sys.argv[4], psd, 9, True)):
    sets = uff58_parse.parse(path)
    assert [d['type'] for d in sets[:2]] == [151, 164]
    fns = [d for d in sets if d['type'] == 58]
    assert len(fns) == 24
    for i, d in enumerate(fns):
        assert d['binary'] == binary and d['func_type'] == ftype
        assert d['rsp_node'] == i // 3 + 1 and d['rsp_dir'] == i % 3 + 1, (d['rsp_node'], d['rsp_dir'])
        assert d['n'] == 1601 and d['dx'] == 0.5 and d['abscissa']['data_type'] == 18
        assert d['ordinate']['data_type'] == 12 and d['ordinate']['units'].startswith(('m/s^2', '(m/s^2)^2'))
        assert 'window hann' in d['id'][1], d['id'][1]
        r = np.array(d['re'])
        tol = 0 if binary else 1e-11
        assert np.all(np.abs(r - ref[i]) <= tol * np.abs(ref[i])), i
print('csv + 2 uff files ok')
PY

# gaps: segments that touch one are skipped and counted
check "synth a run with a gap" "$DITHERLAB" synth --channels "$CH" --duration 10 --gap 2:3:0.5 -q -o "$T/gap.h5"
"$DITHERLAB" spectrum "$T/gap.h5" -o "$T/gap-s.h5" --quiet 2>"$T/gap.err"
if grep -q "channel 2x: 2 segments skipped" "$T/gap.err"; then ok "gap warning names channel and count"; else not_ok "gap warning"; cat "$T/gap.err"; fi
check "skipped segments recorded per channel" $PYTHON - "$T/gap-s.h5" <<'PY'
import sys, h5py
c = h5py.File(sys.argv[1], 'r')['/channels']
sk, av = list(c['n_skipped']), list(c['n_averages'])
assert sk == [0, 0, 0, 2, 2, 2] + [0] * 18, sk
assert av == [9, 9, 9, 7, 7, 7] + [9] * 18, av
PY

check "spectrum of the gap run with --plain-reads" "$DITHERLAB" spectrum "$T/gap.h5" -o "$T/gap-p.h5" --plain-reads --quiet
check "gap run: plain and parallel reads identical" $PYTHON -c "
import h5py, numpy as np
a = h5py.File('$T/gap-p.h5'); b = h5py.File('$T/gap-s.h5')
assert np.array_equal(a['/spectrum/psd'][()], b['/spectrum/psd'][()])
assert list(a['/channels']['n_skipped']) == list(b['/channels']['n_skipped'])"

# older spectrum files: version 1 kept the provenance on the root group
check "make version-1 and version-3 copies of a spectrum file" $PYTHON - "$T/spec-hann.h5" "$T/v1.h5" "$T/v3.h5" <<'PY'
import sys, shutil, h5py
src, v1, v3 = sys.argv[1:4]
shutil.copy(src, v1)
with h5py.File(v1, "r+") as f:
    for k, v in f["provenance"].attrs.items():
        if k != "source_kind":
            f.attrs[k] = v
    del f["provenance"]
    f.attrs["format_version"] = 1
shutil.copy(src, v3)
with h5py.File(v3, "r+") as f:
    f.attrs["format_version"] = 3
PY
"$DITHERLAB" peaks "$T/spec-hann.h5" 2>/dev/null | grep '^|' >"$T/p2.md"
"$DITHERLAB" peaks "$T/v1.h5" 2>/dev/null | grep '^|' >"$T/p1.md"
if [ -s "$T/p2.md" ] && cmp -s "$T/p1.md" "$T/p2.md"; then ok "a version-1 spectrum file gives the same table"; else not_ok "version-1 spectrum file"; fi
check_fails "an unknown spectrum version is refused, naming the versions read" 1 "unsupported spectrum file version 3 .*reads 1 and 2" \
	"$DITHERLAB" peaks "$T/v3.h5"

# bad input
check_fails "missing run file" 1 "nonexistent.h5" "$DITHERLAB" spectrum "$T/nonexistent.h5" -o "$T/x.h5"
check_fails "resolution that does not divide fs" 1 "does not divide" "$DITHERLAB" spectrum "$run" -o "$T/x.h5" --resolution 0.3
check_fails "unknown window" 2 "unknown window" "$DITHERLAB" spectrum "$run" -o "$T/x.h5" --window kaiser
check_fails "unknown channel" 2 "no channel '9x'" "$DITHERLAB" spectrum "$run" -o "$T/x.h5" --select 9x
check_fails "empty span" 1 "time span" "$DITHERLAB" spectrum "$run" -o "$T/x.h5" --span 30:
check_fails "existing output without --force" 1 "exist" "$DITHERLAB" spectrum "$run" -o "$T/e.h5" --quiet
if [ ! -e "$T/x.h5" ] && ! ls "$T"/x.h5.* >/dev/null 2>&1; then ok "no output left behind after failures"; else not_ok "output left behind"; fi
printf 'not hdf5\n' >"$T/junk.h5"
check_fails "garbage input" 1 "junk.h5" "$DITHERLAB" spectrum "$T/junk.h5" -o "$T/x.h5"
done_testing
