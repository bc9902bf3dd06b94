#!/bin/sh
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

# One objective evaluation: ours from a 4000-evaluation CRS2 run (dsygv +
# 3 zgesv + re-assembly per evaluation); numpy: build + objective.
"$DITHERLAB" model optimize "$imu" --max-global 4000 --max-local 0 --quiet --force -o "$w/o1.imu" >"$w/o1.txt"
ours_eval=$(awk '/global \+/ { for (i = 1; i <= NF; i++) { if ($i == "global") e = $(i-1); if ($i == "s") s = $(i-1) } } END { printf "%.9f", s / e }' "$w/o1.txt")
np_eval=$("$PYTHON" "$ref" bench-objective "$imu" 300)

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
awk -v o="$ours_eval" -v n="$np_eval" 'BEGIN { printf "| one Eq. 28 objective evaluation | %.1f us | %.1f us | %.1f |\n", o*1e6, n*1e6, n/o }'
echo "| full optimization (12 variables, CRS2 + BOBYQA, seed 1) | $opt_wall s wall, $opt_evals evaluations, F $opt_gain | - | - |"
echo
