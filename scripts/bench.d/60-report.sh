#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# 60-report.sh - `ditherlab report` on the demo's inputs (two 120 s
# vibration runs from the Table 9 scenarios, four 3 h gyro runs at 8 S/s,
# both IMU files) against what an engineer would otherwise run for the
# same tables: spectrum x2 + peaks + accuracy + allan + model peaks.  The
# report also hashes every input, sweeps the model's FRFs and predicts the
# accelerations, and writes the charts.
set -eu
w=$BENCH_DIR/report
mkdir -p "$w"
ch=testdata/paper-imu.channels
export DITHERLAB_FFTW_WISDOM="$w/wisdom"

for l in before after; do
	"$DITHERLAB" synth --channels "$ch" --scenario testdata/paper-$l.scenario --label $l \
		--imu-serial IMU-BENCH --gap 4:30:0.25 -q --force -o "$w/$l.h5"
done
for t in 1 2; do
	"$DITHERLAB" synth --channels "$ch" --duration 10800 --rate 8 --seed $t -q --force -o "$w/gb$t.h5"
	"$DITHERLAB" synth --channels "$ch" --duration 10800 --rate 8 --seed $((t + 10)) -q --force \
		--gyro-terms g1:arw=0.00058 --gyro-terms g2:arw=0.00055 --gyro-terms g3:arw=0.00034 -o "$w/ga$t.h5"
done

best_of() { # best wall time of N runs of a command, seconds
	n=$1; shift
	b=""
	for i in $(seq "$n"); do
		t0=$(date +%s.%N)
		"$@" >/dev/null 2>&1
		t1=$(date +%s.%N)
		b=$(echo "$t0 $t1 $b" | awk '{d=$2-$1; if ($3=="" || d<$3) print d; else print $3}')
	done
	echo "$b"
}

report() {
	"$DITHERLAB" report --before "$w/before.h5" "$w/gb1.h5" "$w/gb2.h5" \
		--after "$w/after.h5" "$w/ga1.h5" "$w/ga2.h5" \
		--before-imu testdata/paper-imu-before.imu --after-imu testdata/paper-imu-after.imu \
		--window flattop --quiet --force -o "$w/report.html"
}
separate() {
	"$DITHERLAB" spectrum "$w/before.h5" --window flattop --quiet --force -o "$w/bs.h5"
	"$DITHERLAB" spectrum "$w/after.h5" --window flattop --quiet --force -o "$w/as.h5"
	"$DITHERLAB" peaks "$w/bs.h5" "$w/as.h5" --force -o "$w/t9.md"
	"$DITHERLAB" accuracy --before "$w/gb1.h5" "$w/gb2.h5" --after "$w/ga1.h5" "$w/ga2.h5"
	"$DITHERLAB" allan "$w/gb1.h5" "$w/ga1.h5" "$w/gb2.h5" "$w/ga2.h5"
	"$DITHERLAB" model peaks testdata/paper-imu-before.imu testdata/paper-imu-after.imu
}

ours=$(best_of 3 report)
sep=$(best_of 3 separate)
size=$(wc -c <"$w/report.html")
charts=$(grep -o '<svg ' "$w/report.html" | wc -l)

echo "## Before/after report (report/report*.c)"
echo
echo "| what | ditherlab report | the separate commands for the same tables | separate / report |"
echo "|---|---|---|---|"
awk -v o="$ours" -v s="$sep" -v z="$size" -v c="$charts" 'BEGIN {
	printf "| demo inputs (2 x 120 s at 2048 S/s, 4 x 3 h gyro runs, 2 IMU files) to one page of %.0f kB, %d charts | %.2f s | %.2f s (spectrum x2, peaks, accuracy, allan, model peaks; no charts) | %.2f |\n", z / 1e3, c, o, s, s / o }'
echo
