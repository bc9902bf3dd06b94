#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t013-import-edges.sh - how the assembler places a log's first frames and
# accounts for what is missing at the edges of a run (issue 10):
#   (a) RLG seconds missing at the start are gap records, and completeness
#       counts from the run's first sample (sample 0 is in DAQ second 0);
#   (b) the start time is the time of sample 0 from the block with the
#       lowest index, even when a later block is the log's first line;
#   (c) one stray block far ahead on the first line is an outlier, counted
#       malformed, and every real frame is stored (before: all "late");
#   (d) an RLG second of INT64_MAX (a DBC with a 64-bit second) is
#       malformed "out of range", not undefined behaviour or stored;
#   (e) a log cut mid-line (its writer killed): `info` says so.
# The reference is the same log unmodified, imported, read with h5py.
. "$(dirname "$0")/../lib.sh"
TAB=$SRC/testdata/paper-imu.channels
CMP="$PYTHON $SRC/tests/acquire/runcmp.py"
imp() { log=$1 out=$2; shift 2; $DITHERLAB acquire -q --from $log --channels $TAB -o $out "$@"; }

check "synth: 12 s with gyros, as a candump log" \
	$DITHERLAB synth -q --channels $TAB --duration 12 --seed 13 --noise 0.05 \
	--tone all:490:0.3 -o $T/ref.h5 --candump $T/syn.log
check "the unmodified log imports" imp $T/syn.log $T/clean.h5

# (a) no RLG datum for DAQ seconds 0, 1, 2 (IDs 0x080-0x082)
$PYTHON - $T/syn.log $T/nostart.log <<'EOF'
import sys
out = []
for l in open(sys.argv[1]):
    f = l.split()[2]
    if f[:3] in ("080", "081", "082") and int.from_bytes(bytes.fromhex(f[4:12]), "little") < 3:
        continue
    out.append(l)
open(sys.argv[2], "w").writelines(out)
EOF
check "(a) log without the first 3 RLG seconds imports" imp $T/nostart.log $T/nostart.h5
check "(a) 12 RLG rows from DAQ second 0, seconds 0-2 gap records, 75 % complete (h5py)" \
	$PYTHON - $T/nostart.h5 $T/clean.h5 <<'EOF'
import sys, h5py, numpy as np
f, ref = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
sec = f["rlg/second_index"][()]
assert list(sec) == list(range(12)), sec
assert not f["rlg/valid"][:3].any() and f["rlg/valid"][3:].all()
assert (f["rlg/counts"][3:] == ref["rlg/counts"][3:]).all()
gaps = sorted((int(g["group"]), int(g["first"]), int(g["count"])) for g in f["quality/gaps"][()])
assert gaps == [(1000, 0, 3), (1001, 0, 3), (1002, 0, 3)], gaps
c = {int(r["group"]): (int(r["expected"]), int(r["received"]), r["fraction"]) for r in f["quality/completeness"][()]}
for g in (1000, 1001, 1002):
    assert c[g] == (12, 9, 0.75), c[g]
EOF
check "(a) it validates (every missing second is in a gap record)" $DITHERLAB validate $T/nostart.h5
$DITHERLAB info $T/nostart.h5 >$T/nostart.txt
grep -q 'gyros 75.0000% 75.0000% 75.0000%' $T/nostart.txt && grep -q 'DAQ seconds 0..11' $T/nostart.txt \
	&& ok "(a) info: gyros 75 %, DAQ seconds 0..11" || not_ok "(a) info: $(grep -E 'complete|gyro data' $T/nostart.txt)"

# (b) ACC1's block of samples 600..605 moved to the top of the log
$PYTHON - $T/syn.log $T/reorder.log <<'EOF'
import sys
ls = open(sys.argv[1]).readlines()
i = next(k for k, l in enumerate(ls) if l.split()[2].startswith("100##")
         and int.from_bytes(bytes.fromhex(l.split()[2][6:14]), "little") == 600)
open(sys.argv[2], "w").writelines([ls[i]] + ls[:i] + ls[i + 1:])
EOF
check "(b) log whose first line is the block of sample 600 imports" imp $T/reorder.log $T/reorder.h5
check "(b) same run as the unmodified log, start time included" $CMP $T/clean.h5 $T/reorder.h5

# (c) a stray ACC1 block of index 1000000 (8 min ahead) on the first line
$PYTHON - $T/syn.log $T/stray.log <<'EOF'
import sys
ls = open(sys.argv[1]).readlines()
ts, ifc, fr = ls[0].split()
stray = "100##1" + (1000000).to_bytes(4, "little").hex().upper() + fr[14:]
open(sys.argv[2], "w").writelines(["%s %s %s\n" % (ts, ifc, stray)] + ls)
EOF
check "(c) log with a stray first frame imports" imp $T/stray.log $T/stray.h5
check "(c) same samples as the unmodified log" $CMP $T/clean.h5 $T/stray.h5
check "(c) every real frame stored, the stray alone malformed as an outlier (h5py)" \
	$PYTHON - $T/stray.h5 $T/syn.log <<'EOF'
import sys, h5py
f = h5py.File(sys.argv[1], "r")
n = sum(1 for _ in open(sys.argv[2]))
fc = {r["cause"].decode(): int(r["count"]) for r in f["quality/frame_counts"][()]}
assert fc["stored"] == n and fc["malformed"] == 1 and fc["late"] == 0, fc
rej = [r["text"].decode() for r in f["quality/rejects"][()]]
assert any("index 1000000" in t and "outlier" in t for t in rej), rej
EOF

# (d) RLG1 with a 64-bit second (FD, 12 bytes), one datum of INT64_MAX
sed -e 's/^BO_ 128 RLG1_DATUM: 8 DAQ/BO_ 128 RLG1_DATUM: 12 DAQ/' \
	-e 's/^ SG_ RLG1_SECOND : 0|32@1+ (1,0) \[0|4294967295\]/ SG_ RLG1_SECOND : 0|64@1+ (1,0) [0|0]/' \
	-e 's/^ SG_ RLG1_ANGLE : 32|32@1-/ SG_ RLG1_ANGLE : 64|32@1-/' $SRC/formats/ditherlab.dbc >$T/s64.dbc
echo 'BA_ "VFrameFormat" BO_ 128 14;' >>$T/s64.dbc
$PYTHON - $T/syn.log $T/s64.log <<'EOF'
import sys
out = []
for l in open(sys.argv[1]):
    ts, ifc, fr = l.split()
    if fr.startswith("080#"):
        sec = int.from_bytes(bytes.fromhex(fr[4:12]), "little")
        fr = "080##1" + sec.to_bytes(8, "little").hex().upper() + fr[12:20]
        if sec == 0:
            out.append("%s %s 080##1%s01000000\n" % (ts, ifc, (2**63 - 1).to_bytes(8, "little").hex().upper()))
    out.append("%s %s %s\n" % (ts, ifc, fr))
open(sys.argv[2], "w").writelines(out)
EOF
imp $T/s64.log $T/s64.h5 --dbc $T/s64.dbc 2>$T/s64.err
st=$?
[ $st = 0 ] && ! grep -q 'runtime error' $T/s64.err && ok "(d) 64-bit RLG second log imports (no sanitizer report)" \
	|| { not_ok "(d) import exit $st"; head -5 $T/s64.err | sed 's/^/# /'; }
check "(d) INT64_MAX second malformed 'out of range', the gyro data as before (h5py)" \
	$PYTHON - $T/s64.h5 $T/clean.h5 <<'EOF'
import sys, h5py
f, ref = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
fc = {r["cause"].decode(): int(r["count"]) for r in f["quality/frame_counts"][()]}
assert fc["malformed"] == 1, fc
rej = [r["text"].decode() for r in f["quality/rejects"][()]]
assert any("9223372036854775807 is out of range" in t for t in rej), rej
assert (f["rlg/counts"][()] == ref["rlg/counts"][()]).all() and f["rlg/valid"][()].all()
EOF

# (e) the log cut in the middle of its last line
head -c -20 $T/syn.log >$T/cut.log
imp $T/cut.log $T/cut.h5 2>/dev/null
$DITHERLAB info $T/cut.h5 >$T/cut.txt
grep -q "$T/cut.log ends mid-line" $T/cut.txt && ok "(e) info: the log ends mid-line" \
	|| not_ok "(e) info does not say the log was cut: $(grep source $T/cut.txt)"
$DITHERLAB info $T/clean.h5 | grep -q 'mid-line' && not_ok "(e) info says a whole log was cut" \
	|| ok "(e) info: nothing said of a whole log"
done_testing
