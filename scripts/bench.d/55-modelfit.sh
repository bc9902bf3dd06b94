#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# 55-modelfit.sh - model updating (model/modelfit.h): `ditherlab model fit`
# of 3 runs with 8 free parameters (goal: under 2 s), and one evaluation of
# its objective (re-assemble the model, one solve per gyro and run, the
# torques projected out) against a numpy implementation of the same
# objective (tests/model/refmodel.py fit-cost), which must agree.  The
# runs come from the known-truth fixture (tests/model/truthrun.py: the
# independent numpy model, acquired as a recording).
set -eu
nom=testdata/paper-imu-before.imu
ref=tests/model/refmodel.py
w=$BENCH_DIR/modelfit
free=products,com,kiso,J2
mkdir -p "$w"
export OPENBLAS_NUM_THREADS=1

"$PYTHON" tests/model/truthrun.py imu "$nom" "$w/true.imu" --centroid-mm=3,-2,4 \
	--inertia-offdiag-kg-mm2=-1500,900,-1200
for k in 1 2 3; do
	# three runs of the same build with other drive torques, as repeated tests
	echo "{\"torque_Nm\": {\"g1\": [0.00$((k + 2)), 0.002], \"g2\": [-0.003, 0.00$((k + 3))], \"g3\": [0.002, -0.00$k]}}" >"$w/t$k.json"
	"$PYTHON" tests/model/truthrun.py run "$w/true.imu" testdata/paper-imu.channels "$w/t$k.json" \
		"$w/run$k" --duration 10 --noise 0.0002 --seed $k --ditherlab "$DITHERLAB" >/dev/null
	"$DITHERLAB" ods "$w/run$k.h5" -o "$w/ods$k.h5" --quiet --force >/dev/null
done

best_of() { # best wall time of N runs of a command, seconds
	n=$1; shift
	b=""
	for i in $(seq "$n"); do
		t0=$(date +%s.%N)
		"$@" >"$w/fit.txt"
		t1=$(date +%s.%N)
		b=$(echo "$t0 $t1 $b" | awk '{d=$2-$1; if ($3=="" || d<$3) print d; else print $3}')
	done
	echo "$b"
}
fit_ods=$(best_of 3 "$DITHERLAB" model fit "$nom" "$w/ods1.h5" "$w/ods2.h5" "$w/ods3.h5" \
	--free "$free" -o "$w/fitted.imu" --force --quiet)
fit_info=$(awk '/iterations,/ { it = $1 " iterations, " $3 " evaluations" } /^residual/ { r = "residual " $7 " -> " $10 " dB" } END { print it "; " r }' "$w/fit.txt")
fit_run=$(best_of 1 "$DITHERLAB" model fit "$nom" "$w/run1.h5" "$w/run2.h5" "$w/run3.h5" \
	--free "$free" -o "$w/fitted-runs.imu" --force --quiet)

# one objective evaluation, both in-process, best of N, alternating
ours=1 np_t=1
for round in 1 2 3; do
	"$BUILD/tests/bench/fit_bench" "$nom" "$free" 300 5 "$w/ods1.h5" "$w/ods2.h5" "$w/ods3.h5" >"$w/fb.txt"
	set -- $(sed -n 1p "$w/fb.txt")
	ours=$(echo "$ours $1" | awk '{ print ($2 < $1) ? $2 : $1 }')
	c0=$2 c1=$3
	x1=$(sed -n 2p "$w/fb.txt")
	x0=$(sed -n 3p "$w/fb.txt")
	t=$("$PYTHON" "$ref" bench-fit-cost "$nom" "$w/ods1.h5,$w/ods2.h5,$w/ods3.h5" 100 $x1)
	np_t=$(echo "$np_t $t" | awk '{ print ($2 < $1) ? $2 : $1 }')
done
n0=$("$PYTHON" "$ref" fit-cost "$nom" "$w/ods1.h5,$w/ods2.h5,$w/ods3.h5" $x0)
n1=$("$PYTHON" "$ref" fit-cost "$nom" "$w/ods1.h5,$w/ods2.h5,$w/ods3.h5" $x1)
echo "$c0 $n0 $c1 $n1" | awk '{ for (i = 1; i <= 3; i += 2) { d = $i / $(i+1) - 1; if (d < 0) d = -d; if (d > 1e-9) { print "fit objective differs from numpy: " $0 > "/dev/stderr"; exit 1 } } }'

echo "## Model updating (model fit)"
echo
echo "| what | ditherlab | numpy (same objective) | numpy time / ours |"
echo "|---|---|---|---|"
awk -v t="$fit_ods" -v i="$fit_info" 'BEGIN { printf "| model fit, 3 ODS files, 8 free parameters (products, com, kiso, J2), MINPACK LM: %s (goal < 2 s) | %.3f s | - | - |\n", i, t }'
awk -v t="$fit_run" 'BEGIN { printf "| the same from the 3 runs (10 s each, ODS computed inside) | %.3f s | - | - |\n", t }'
awk -v o="$ours" -v n="$np_t" -v c="$c0" 'BEGIN { printf "| one objective evaluation, 3 runs x 3 gyros x 24 channels, 8 parameters (cost %.10g, equal to numpy'"'"'s here and at a moved point) | %.1f us | %.1f us | %.1f |\n", c, o*1e6, n*1e6, n/o }'
echo
