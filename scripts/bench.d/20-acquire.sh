#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# 20-acquire.sh - candump import speed and memory: a 1-hour, 24-channel,
# 2048 S/s capture with its RLG frames (9.8 million CAN FD frames), written
# by `ditherlab synth --candump`, imported into a run file (parse, decode,
# assemble, HDF5 with shuffle+deflate), against python-can reading the same
# log (CanutilsLogReader, frames only, nothing written); and the same
# import with --dry-run (everything but the HDF5 writing, whose deflate is
# most of the full import's time).  Peak memory of the import is measured
# for a 10-minute and the 1-hour log.
set -eu
: "${BENCH_DIR:?}" "${DITHERLAB:?}" "${PYTHON:=/usr/bin/python3}"
TAB=testdata/paper-imu.channels
d=$BENCH_DIR/acquire
mkdir -p "$d"
"$DITHERLAB" synth -q --channels $TAB --duration 3600 --seed 1 --tone all:490:0.3 \
	--noise 0.02 --candump "$d/1h.log"
"$DITHERLAB" synth -q --channels $TAB --duration 600 --seed 1 --tone all:490:0.3 \
	--noise 0.02 --candump "$d/10m.log"
bytes=$(stat -c %s "$d/1h.log")
frames=$(grep -c '#' "$d/1h.log")
t0=$(date +%s.%N)
/usr/bin/time -f %M -o "$d/mem1h" "$DITHERLAB" acquire -q --from "$d/1h.log" --channels $TAB -o "$d/1h.h5"
t1=$(date +%s.%N)
"$DITHERLAB" acquire -q --dry-run --from "$d/1h.log" --channels $TAB
t1d=$(date +%s.%N)
/usr/bin/time -f %M -o "$d/mem10m" "$DITHERLAB" acquire -q --from "$d/10m.log" --channels $TAB -o "$d/10m.h5"
cat >"$d/pc.py" <<'PY'
import sys, can
n = 0
for m in can.CanutilsLogReader(sys.argv[1]):
    n += 1
print(n)
PY
t2=$(date +%s.%N)
pyframes=$("$PYTHON" "$d/pc.py" "$d/1h.log")
t3=$(date +%s.%N)
rm -f "$d/1h.log" "$d/10m.log" "$d/1h.h5" "$d/10m.h5"
awk -v b="$bytes" -v f="$frames" -v pf="$pyframes" -v ours="$(echo "$t1 - $t0" | bc)" \
	-v dry="$(echo "$t1d - $t1" | bc)" -v py="$(echo "$t3 - $t2" | bc)" -v m1="$(cat "$d/mem1h")" -v m10="$(cat "$d/mem10m")" 'BEGIN {
	printf "## candump import (1 h, 24 channels at 2048 S/s + 3 RLG, %d frames, %.0f MB)\n\n", f, b / 1e6
	printf "| what | ditherlab acquire | python-can CanutilsLogReader | ratio |\n|---|---|---|---|\n"
	printf "| wall time | %.1f s (parse, decode, assemble, write HDF5) | %.1f s (read only, %d frames) | %.1fx |\n", ours, py, pf, py / ours
	printf "| throughput | %.0f MB/s, %.2f M frames/s | %.1f MB/s, %.3f M frames/s | %.1fx |\n", b / 1e6 / ours, f / 1e6 / ours, b / 1e6 / py, pf / 1e6 / py, py / ours
	printf "| --dry-run (parse, decode, assemble, count; no HDF5) | %.1f s, %.0f MB/s, %.2f M frames/s | %.1f s | %.1fx |\n", dry, b / 1e6 / dry, f / 1e6 / dry, py, py / dry
	printf "| peak memory | %.1f MB (1 h log), %.1f MB (10 min log) | | |\n\n", m1 / 1024, m10 / 1024
}'
