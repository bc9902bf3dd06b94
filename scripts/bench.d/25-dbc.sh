#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# 25-dbc.sh - DBC reading speed at 100k signals, the size where the old
# linear lookups made it quadratic (49 s): one CAN FD message multiplexing
# 100 000 signals with a comment each, and 12 500 messages of 8 signals
# with a comment, a value table and a frame-format attribute each.  Timed
# `acquire --dbc FILE --dump-dbc` (parse, lay out, check overlaps, print);
# target under 1 s each.
set -eu
: "${BENCH_DIR:?}" "${DITHERLAB:?}" "${PYTHON:=/usr/bin/python3}"
d=$BENCH_DIR/dbc
mkdir -p "$d"
"$PYTHON" - "$d" <<'PY'
import sys
d, n = sys.argv[1], 100000
mux = ['VERSION ""', 'BU_: DAQ', 'BO_ 2147483904 BIG: 64 DAQ', ' SG_ SW M : 0|32@1+ (1,0) [0|0] "" DAQ']
mux += [' SG_ S%d m%d : %d|8@1+ (1,0) [0|0] "" DAQ' % (i, i, 32 + 8 * (i % 60)) for i in range(n)]
mux += ['CM_ SG_ 2147483904 S%d "c";' % i for i in range(n)]
open(d + "/mux.dbc", "w").write("\n".join(mux) + "\n")
many = ['VERSION ""', 'BU_: DAQ']
for m in range(n // 8):
    many.append('BO_ %d M%d: 64 DAQ' % (0x80000000 | m, m))
    many += [' SG_ S%d_%d : %d|64@1- (1,0) [0|0] "" DAQ' % (m, k, 64 * k) for k in range(8)]
many.append('BA_DEF_ BO_ "VFrameFormat" ENUM "StandardCAN","ExtendedCAN","StandardCAN_FD","ExtendedCAN_FD";')
many.append('BA_DEF_DEF_ "VFrameFormat" "ExtendedCAN_FD";')
for m in range(n // 8):
    many.append('CM_ SG_ %d S%d_0 "signal";' % (0x80000000 | m, m))
    many.append('BA_ "VFrameFormat" BO_ %d 3;' % (0x80000000 | m))
    many.append('VAL_ %d S%d_1 0 "off" 1 "on";' % (0x80000000 | m, m))
open(d + "/many.dbc", "w").write("\n".join(many) + "\n")
PY
# wall and CPU (user + sys) seconds: on a loaded machine the CPU time is
# what the parser costs
for f in mux many; do
	/usr/bin/time -f "%e %U %S" -o "$d/$f.time" "$DITHERLAB" acquire --dbc "$d/$f.dbc" --dump-dbc >/dev/null
done
awk -v a="$(cat "$d/mux.time")" -v b="$(cat "$d/many.time")" 'BEGIN {
	split(a, x, " "); split(b, y, " ")
	printf "## DBC reading, 100 000 signals (acquire --dump-dbc)\n\n"
	printf "| DBC | wall | CPU | target |\n|---|---|---|---|\n"
	printf "| one message multiplexing 100 000 signals, a comment each | %.2f s | %.2f s | < 1 s (was 49 s: linear lookups) |\n", x[1], x[2] + x[3]
	printf "| 12 500 messages x 8 signals, comment + VAL_ + BA_ each | %.2f s | %.2f s | < 1 s |\n\n", y[1], y[2] + y[3]
}'
rm -rf "$d"
