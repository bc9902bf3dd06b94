#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# 50-model.sh - the IMU model (model/): one Eq. 28 objective evaluation and
# a 1601-line FRF sweep against a numpy implementation of the same model
# (tests/model/refmodel.py), and a full default optimization.
set -eu
imu=testdata/paper-imu-before.imu
ref=tests/model/refmodel.py
w=$BENCH_DIR/model
mkdir -p "$w"

best_of() { # best wall time of N runs of a command, seconds
	n=$1; shift
	b=""
	for i in $(seq "$n"); do
		t0=$(date +%s.%N)
		"$@" >/dev/null
		t1=$(date +%s.%N)
		b=$(echo "$t0 $t1 $b" | awk '{d=$2-$1; if ($3=="" || d<$3) print d; else print $3}')
	done
	echo "$b"
}

# numpy gets one BLAS thread too: threads only slow down 9 x 9 problems.
export OPENBLAS_NUM_THREADS=1
# FRF: both end to end (process start, model, 1601 x 3 solves, the same
# CSV of 181 columns written); numpy's sweep alone as well.
ours_frf=$(best_of 5 "$DITHERLAB" model frf "$imu" --fmin 0 --fmax 800 --step 0.5 --quiet --force -o "$w/frf.csv")
np_frf_cmd=$(best_of 2 "$PYTHON" "$ref" frf "$imu" 0 800 0.5)
np_frf=$("$PYTHON" "$ref" bench-frf "$imu" 3)

# One objective evaluation, both timed in-process, best of N, alternating
# so that both see the same load: ours as the optimizer pays it (move the
# isolators, re-assemble the stiffness, the modes, 3 solves:
# tests/bench/model_bench.c); numpy: build + objective.  Both report F of
# the file's layout, which must agree.
ours_eval=1 np_eval=1
for round in 1 2 3; do
	set -- $("$BUILD/tests/bench/model_bench" "$imu" 300 20)
	ours_eval=$(echo "$ours_eval $1" | awk '{ print ($2 < $1) ? $2 : $1 }')
	ours_F=$2
	t=$("$PYTHON" "$ref" bench-objective "$imu" 100)
	np_eval=$(echo "$np_eval $t" | awk '{ print ($2 < $1) ? $2 : $1 }')
done
np_F=$("$PYTHON" "$ref" objective "$imu" | cut -d' ' -f1)
echo "$ours_F $np_F" | awk '{ d = $1 / $2 - 1; if (d < 0) d = -d; if (d > 1e-9) { print "objective differs from numpy: " $0 > "/dev/stderr"; exit 1 } }'

# Full optimization with the defaults (CRS2 6000 + BOBYQA 1500 at most).
t0=$(date +%s.%N)
"$DITHERLAB" model optimize "$imu" --quiet --force -o "$w/opt.imu" >"$w/opt.txt"
t1=$(date +%s.%N)
opt_wall=$(echo "$t0 $t1" | awk '{printf "%.2f", $2-$1}')
opt_evals=$(awk '/global \+/ { for (i = 1; i <= NF; i++) { if ($i == "global") g = $(i-1); if ($i == "BOBYQA") l = $(i-1) } } END { print g " + " l }' "$w/opt.txt")
opt_gain=$(awk '/before .* after/ { print $2 " -> " $4 " " $5 " " $6 }' "$w/opt.txt")

echo "## IMU model (model/)"
echo
echo "| what | ditherlab | numpy (same model) | numpy time / ours |"
echo "|---|---|---|---|"
awk -v o="$ours_frf" -v n="$np_frf_cmd" 'BEGIN { printf "| FRF sweep, 1601 lines x 3 excitations x 30 responses, whole command with CSV | %.1f ms | %.1f ms | %.1f |\n", o*1e3, n*1e3, n/o }'
awk -v n="$np_frf" 'BEGIN { printf "| numpy sweep alone (no start-up, no CSV): %.1f ms; most of both whole-command times is number formatting | | | |\n", n*1e3 }'
awk -v o="$ours_eval" -v n="$np_eval" -v f="$ours_F" 'BEGIN { printf "| one Eq. 28 objective evaluation (move isolators, re-assemble, modes, 3 solves; F = %.12g, equal to numpy'"'"'s) | %.1f us | %.1f us | %.1f |\n", f, o*1e6, n*1e6, n/o }'
echo "| full optimization (12 variables, CRS2 + BOBYQA, seed 1) | $opt_wall s wall, $opt_evals evaluations, F $opt_gain | - | - |"
echo
