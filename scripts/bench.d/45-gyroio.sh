#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# 45-gyroio.sh - reading gyro inputs: the load rate of a 1e7-point float64
# .npy (80 MB) by `ditherlab allan --timing` against numpy.load of the
# same file, both once in a fresh process with the file in the page
# cache, best of 5 processes; and the peak
# memory (RSS) and wall time of accuracy, allan and report on a 10-minute
# and on a 3-hour run (24 channels at 2048 S/s + 3 RLG): flat, because the
# run's accelerometer data is streamed (spectra) or never read (gyro
# statistics).
set -eu
: "${BENCH_DIR:?}" "${DITHERLAB:?}" "${PYTHON:=/usr/bin/python3}"
CH=testdata/paper-imu.channels
w=$BENCH_DIR/gyroio
mkdir -p "$w"

"$PYTHON" -c "
import numpy as np
np.save('$w/y.npy', 10.0 + 0.03 * np.random.default_rng(5).standard_normal(10000000))"
bytes=$(stat -c %s "$w/y.npy")
ours=99
for i in 1 2 3 4 5; do
	"$DITHERLAB" allan "$w/y.npy" --taus 1 --no-ci --no-summary --threads 1 --timing >/dev/null 2>"$w/t.err"
	t=$(sed -n 's/.*loading the input \([0-9.]*\) s.*/\1/p' "$w/t.err")
	ours=$(echo "$ours $t" | awk '{ print ($2 < $1) ? $2 : $1 }')
done
# numpy likewise once per process (a script loads its file once; later
# loads in one process reuse memory the first one faulted in)
np=99
for i in 1 2 3 4 5; do
	t=$("$PYTHON" -c "
import numpy as np, time
t = time.perf_counter(); y = np.load('$w/y.npy'); print(time.perf_counter() - t)")
	np=$(echo "$np $t" | awk '{ print ($2 < $1) ? $2 : $1 }')
done
rm -f "$w/y.npy"

# "seconds peak_MB" of a command
run() {
	/usr/bin/time -f '%e %M' -o "$w/time" "$@" >/dev/null 2>"$w/err" || { cat "$w/err" >&2; exit 1; }
	awk '{ printf "%s %.1f", $1, $2 / 1024 }' "$w/time"
}
for d in 600 10800; do
	"$DITHERLAB" synth --channels "$CH" --duration $d --seed 1 --tone all:490.13:0.3 \
		--tone all:570.37:0.2 --noise 0.02 -q --force -o "$w/run$d.h5"
	eval "size$d=\$(stat -c %s \"$w/run$d.h5\")"
	eval "acc$d=\"\$(run \"$DITHERLAB\" accuracy \"$w/run$d.h5\")\""
	eval "allan$d=\"\$(run \"$DITHERLAB\" allan \"$w/run$d.h5\")\""
	eval "rep$d=\"\$(run \"$DITHERLAB\" report --before \"$w/run$d.h5\" --after \"$w/run$d.h5\" --quiet --force -o \"$w/r.html\")\""
	rm -f "$w/run$d.h5"
done

echo "## Gyro inputs: .npy load rate, memory of accuracy / allan / report"
echo
echo "Load average at start: $(cut -d' ' -f1 /proc/loadavg)."
echo
echo "| what | ditherlab | numpy.load | ratio |"
echo "|---|---|---|---|"
awk -v o="$ours" -v n="$np" -v b="$bytes" 'BEGIN {
	printf "| load a 1e7-point float64 .npy (%.0f MB, page cache), once per process, best of 5 | %.1f ms, %.2f GB/s | %.1f ms, %.2f GB/s | %.2fx |\n", b / 1e6, o * 1e3, b / o / 1e9, n * 1e3, b / n / 1e9, n / o }'
echo
echo "| command (wall time, peak RSS) | 10-minute run ($((size600 / 1000000)) MB) | 3-hour run ($((size10800 / 1000000)) MB) |"
echo "|---|---|---|"
for c in acc allan rep; do
	eval "a=\$${c}600 b=\$${c}10800"
	case $c in acc) name="accuracy RUN" ;; allan) name="allan RUN" ;; rep) name="report --before RUN --after RUN (spectra + gyro statistics)" ;; esac
	echo "$a $b" | awk -v n="$name" '{ printf "| %s | %.2f s, %.1f MB | %.2f s, %.1f MB |\n", n, $1, $2, $3, $4 }'
done
echo
