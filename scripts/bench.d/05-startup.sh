#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# 05-startup.sh - what a process pays before it does any work: the wall
# time of `ditherlab --version` and of a one-line `model frf` (loads the
# IMU file, assembles the model, one LAPACK solve), over that of
# /bin/true (the dynamic loader and exec alone), against a Python process
# that imports numpy (what a numpy script pays before its first line).
# Mean of N runs each, interleaved so that load changes hit all alike;
# also the CPU time (user + system) per run, which a busy machine inflates
# less than the wall time.
set -eu
: "${BENCH_DIR:?}" "${DITHERLAB:?}" "${PYTHON:=/usr/bin/python3}"
N=${BENCH_STARTUP_RUNS:-200}
imu=testdata/paper-imu-before.imu
w=$BENCH_DIR/startup
mkdir -p "$w"

# mean wall seconds of one run of a command, over $1 runs
mean_of() {
	n=$1; shift
	t0=$(date +%s.%N)
	i=0
	while [ $i -lt "$n" ]; do
		"$@" >/dev/null 2>&1
		i=$((i + 1))
	done
	t1=$(date +%s.%N)
	echo "$t0 $t1 $n" | awk '{ printf "%.6f", ($2 - $1) / $3 }'
}

# mean CPU seconds (user + system) of one run, over $1 runs
cpu_of() {
	n=$1; shift
	/usr/bin/time -f '%U %S' -o "$w/cpu" sh -c 'n=$1; shift; i=0; while [ $i -lt "$n" ]; do "$@" >/dev/null 2>&1; i=$((i + 1)); done' sh "$n" "$@"
	awk -v n="$n" '{ printf "%.6f", ($1 + $2) / n }' "$w/cpu"
}

tt=0 tv=0 tf=0
for round in 1 2 3 4; do
	tt=$(echo "$tt $(mean_of $((N / 4)) /bin/true)" | awk '{ print $1 + $2 / 4 }')
	tv=$(echo "$tv $(mean_of $((N / 4)) "$DITHERLAB" --version)" | awk '{ print $1 + $2 / 4 }')
	tf=$(echo "$tf $(mean_of $((N / 4)) "$DITHERLAB" model frf "$imu" --fmin 490 --fmax 490 -q --force -o "$w/one.csv")" | awk '{ print $1 + $2 / 4 }')
done
tp=$(mean_of 10 "$PYTHON" -c "import numpy")
ct=$(cpu_of "$N" /bin/true)
cv=$(cpu_of "$N" "$DITHERLAB" --version)
cf=$(cpu_of "$N" "$DITHERLAB" model frf "$imu" --fmin 490 --fmax 490 -q --force -o "$w/one.csv")
cp=$(cpu_of 10 "$PYTHON" -c "import numpy")
libs=$(ldd "$DITHERLAB" | grep -c '=>')
threads="not counted (no strace)"
if command -v strace >/dev/null; then
	threads=$(strace -f -qq -e trace=clone,clone3 "$DITHERLAB" --version 2>&1 >/dev/null | grep -c clone || true)
fi

echo "## Process start-up"
echo
echo "Mean wall time of $N runs each (interleaved in 4 rounds); load average at start: $(cut -d' ' -f1 /proc/loadavg).  ditherlab loads $libs shared libraries; threads started by \`--version\`: $threads."
echo
echo "| what | wall time per run | over /bin/true | CPU time per run | over /bin/true |"
echo "|---|---|---|---|---|"
awk -v t="$tt" -v v="$tv" -v f="$tf" -v p="$tp" -v ct="$ct" -v cv="$cv" -v cf="$cf" -v cp="$cp" 'BEGIN {
	printf "| /bin/true (exec + dynamic loader) | %.2f ms | - | %.2f ms | - |\n", t * 1e3, ct * 1e3
	printf "| ditherlab --version | %.2f ms | %.2f ms | %.2f ms | %.2f ms |\n", v * 1e3, (v - t) * 1e3, cv * 1e3, (cv - ct) * 1e3
	printf "| ditherlab model frf, one line (IMU file, model, one solve, CSV) | %.2f ms | %.2f ms | %.2f ms | %.2f ms |\n", f * 1e3, (f - t) * 1e3, cf * 1e3, (cf - ct) * 1e3
	printf "| python3 -c \"import numpy\" (a numpy script before its first line) | %.1f ms | %.1f ms (%.0fx ditherlab --version) | %.1f ms | %.1f ms (%.0fx) |\n", p * 1e3, (p - t) * 1e3, (p - t) / (v - t), cp * 1e3, (cp - ct) * 1e3, (cp - ct) / (cv - ct)
}'
echo
