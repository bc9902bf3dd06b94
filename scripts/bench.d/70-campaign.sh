#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# 70-campaign.sh - `ditherlab campaign` on a 24-run campaign (12
# before/after pairs of 1 h runs, 4 IMU serials x 3 tests; accelerometers
# at a token 8 S/s as the demo's gyro runs, the RLG data at 1 S/s):
# spectrum and allan per run, accuracy per pair, and the campaign tables,
# with -j 1 and -j 2, against what an engineer would otherwise run: the
# same 60 commands in a shell loop.  The difference between the campaign
# at -j 1 and the loop is the catalog's cost per task (hashing, the
# result row, the child process); the up-to-date rerun is the cost of
# knowing there is nothing to do.
set -eu
w=$BENCH_DIR/campaign
rm -rf "$w"
mkdir -p "$w/runs"
ch=testdata/paper-imu.channels
n=0
for imu in A B C D; do
	for t in 1 2 3; do
		n=$((n + 1))
		"$DITHERLAB" synth --channels "$ch" --duration 3600 --rate 8 --seed $n -q \
			--imu-serial IMU-$imu --label before --test-number $t -o "$w/runs/b-$imu-$t.h5"
		"$DITHERLAB" synth --channels "$ch" --duration 3600 --rate 8 --seed $((n + 100)) -q \
			--imu-serial IMU-$imu --label after --test-number $t \
			--gyro-terms g1:arw=0.00058 -o "$w/runs/a-$imu-$t.h5"
	done
done
cat >"$w/camp.ini" <<'EOF'
[campaign]
name = bench campaign
catalog = camp.db
output = out
runs = runs/*.h5
[spectrum]
resolution = 0.5
[allan]
threads = 1
[accuracy]
EOF

now() { date +%s.%N; }
campaign() { # -j N: a fresh catalog and output tree, wall time
	rm -rf "$w/out" "$w"/camp.db*
	t0=$(now)
	"$DITHERLAB" campaign "$w/camp.ini" -q -j "$1" >/dev/null
	t1=$(now)
	echo "$t0 $t1" | awk '{print $2 - $1}'
}
loop() { # the same commands by hand, one after the other
	rm -rf "$w/loop"
	mkdir -p "$w/loop"
	t0=$(now)
	for r in "$w"/runs/*.h5; do
		s=$(basename "$r" .h5)
		"$DITHERLAB" spectrum "$r" --resolution 0.5 -q -o "$w/loop/$s.h5"
		"$DITHERLAB" allan "$r" --threads 1 --format csv -q >"$w/loop/$s-allan.csv"
	done
	for imu in A B C D; do
		for t in 1 2 3; do
			"$DITHERLAB" accuracy --before "$w/runs/b-$imu-$t.h5" \
				--after "$w/runs/a-$imu-$t.h5" --format csv -q >"$w/loop/$imu-$t.csv"
		done
	done
	t1=$(now)
	echo "$t0 $t1" | awk '{print $2 - $1}'
}

best2() { # the better of two runs: the machine is shared
	a=$("$@")
	b=$("$@")
	echo "$a $b" | awk '{print ($1 < $2) ? $1 : $2}'
}
tl=$(best2 loop)
t1=$(best2 campaign 1)
t2=$(best2 campaign 2)
t0=$(now)
"$DITHERLAB" campaign "$w/camp.ini" -q -j 2 >/dev/null
t3=$(now)
up=$(echo "$t0 $t3" | awk '{print $2 - $1}')
tasks=$(sqlite3 "$w/camp.db" "SELECT count(*) FROM results WHERE kind NOT LIKE 'campaign-%'")
tasksum=$(sqlite3 "$w/camp.db" "SELECT sum(wall_s) FROM results WHERE kind NOT LIKE 'campaign-%'")
size=$(du -sh "$w/runs" | cut -f1)

echo "## Campaign (campaign/*.c, formats/catalog.c)"
echo
echo "24 runs of 1 h ($size), $tasks tasks (spectrum and allan per run, accuracy per pair) and the campaign tables:"
echo
echo "| what | wall time (best of 2) | note |"
echo "|---|---|---|"
echo "$tl $t1 $t2 $up $tasks $tasksum" | awk '{
	printf "| the same commands in a shell loop | %.2f s | what one would otherwise run |\n", $1
	printf "| campaign -j 1 | %.2f s | catalog cost per task: %.0f ms (campaign - loop) / tasks |\n", $2, ($2 - $1) / $5 * 1000
	printf "| campaign -j 2 | %.2f s | speed-up over -j 1: %.2fx (2 cores shared with the rest of the machine) |\n", $3, $2 / $3
	printf "| campaign again, all up to date | %.3f s | %.1f ms per task to know it is current |\n", $4, $4 / ($5 + 1) * 1000
	printf "| sum of the task wall times | %.2f s | as recorded in the catalog (results.wall_s) |\n", $6
}'
echo
