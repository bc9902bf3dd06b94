#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# 30-spectrum.sh - spectra of a 1-hour, 24-channel run at 2048 and 8192 S/s:
# `ditherlab spectrum` against scipy.signal.welch on the same data read with
# h5py (same window, overlap and segment length; Hann, 50 %, 0.5 Hz
# lines), wall time and peak memory (RSS) of each, and the largest relative
# difference of the two PSDs.  A 6-minute run shows that our memory does
# not grow with the run's length.
set -eu
: "${BENCH_DIR:?}" "${DITHERLAB:?}" "${PYTHON:=/usr/bin/python3}"
CH="$(pwd)/testdata/paper-imu.channels"
W="$BENCH_DIR/spectrum"
mkdir -p "$W"

cat >"$W/welch.py" <<'PY'
import sys, h5py, numpy as np, scipy.signal as ss
run, out = sys.argv[1], sys.argv[2]
with h5py.File(run, 'r') as f:
    fs = float(f['/accel'].attrs['sample_rate_Hz'])
    counts = f['/accel/counts'][()]
    conv, off = f['/accel/conversion'][()], f['/accel/offset'][()]
nper = int(round(fs / 0.5))
lines = int(800 / 0.5) + 1
res = np.empty((counts.shape[1], lines))
for c in range(counts.shape[1]):
    x = counts[:, c] * conv[c] + off[c]
    _, p = ss.welch(x, fs=fs, window='hann', nperseg=nper, noverlap=nper // 2,
                    detrend='constant', scaling='density')
    res[c] = p[:lines]
np.save(out, res)
PY

cat >"$W/compare.py" <<'PY'
import sys, h5py, numpy as np
ref = np.load(sys.argv[2])
with h5py.File(sys.argv[1], 'r') as s:
    psd = s['/spectrum/psd'][()]
print('%.1e' % np.max(np.abs(psd[:, 1:] - ref[:, 1:]) / ref[:, 1:]))
PY

# "seconds peak_MiB" of a command: the faster of two runs (the machine
# may be shared), the larger memory
measure() {
	for i in 1 2; do
		/usr/bin/time -f '%e %M' -o "$W/time$i" "$@" >/dev/null 2>"$W/err" || { cat "$W/err" >&2; exit 1; }
	done
	cat "$W/time1" "$W/time2" | awk 'NR == 1 || $1 < t { t = $1 } $2 > m { m = $2 } END { printf "%s %.0f\n", t, m / 1024 }'
}

echo "## Spectra: ditherlab spectrum vs scipy.signal.welch (h5py read)"
echo
echo "24 channels, Hann, 50 % overlap, 0.5 Hz lines to 800 Hz, RMS averaging; wall seconds (the faster of two runs each), peak RSS; load average at start: $(cut -d' ' -f1 /proc/loadavg)."
echo
echo "| run | ditherlab | scipy.signal.welch | speed ratio | memory ratio | max PSD difference |"
echo "|---|---|---|---|---|---|"
for rate in ${RATES:-2048 8192}; do
	run="$W/run-$rate.h5"
	short="$W/short-$rate.h5"
	"$DITHERLAB" synth --channels "$CH" --rate $rate --duration 3600 --noise 0.05 \
		--tone all:490.13:0.5 --tone all:570.37:0.6 --tone all:669.81:0.4 -q --force -o "$run"
	"$DITHERLAB" synth --channels "$CH" --rate $rate --duration 360 --noise 0.05 \
		--tone all:490.13:0.5 -q --force -o "$short"
	# warm-up: plans the FFT once and caches FFTW wisdom
	"$DITHERLAB" spectrum "$short" -o "$W/warm.h5" --force --quiet
	set -- $(measure "$DITHERLAB" spectrum "$short" -o "$W/short-spec.h5" --force --quiet)
	short_mem=$2
	set -- $(measure "$DITHERLAB" spectrum "$run" -o "$W/spec.h5" --force --quiet)
	ours_t=$1 ours_m=$2
	set -- $(measure $PYTHON "$W/welch.py" "$run" "$W/ref.npy")
	py_t=$1 py_m=$2
	diff=$($PYTHON "$W/compare.py" "$W/spec.h5" "$W/ref.npy")
	echo "| 1 h at $rate S/s | ${ours_t} s, ${ours_m} MiB (6-min run: ${short_mem} MiB) | ${py_t} s, ${py_m} MiB | $(awk "BEGIN{printf \"%.1fx faster\", $py_t/$ours_t}") | $(awk "BEGIN{printf \"%.0fx less\", $py_m/$ours_m}") | $diff relative |"
	rm -f "$run" "$short" "$W/ref.npy"
done
echo
