# SPDX-License-Identifier: GPL-3.0-or-later
"""checkrun.py RUN.h5 EXPECT.json - the run file's gap records, frame
counts and rejected-line examples must be exactly as expected (h5py)."""
import json
import sys
import h5py
import numpy as np

f = h5py.File(sys.argv[1], "r")
exp = json.load(open(sys.argv[2]))
bad = []
gaps = sorted([int(g), int(a), int(c)] for g, a, c in f["quality/gaps"][()].tolist())
if gaps != exp["gaps"]:
    bad.append("gaps %s, want %s" % (gaps, exp["gaps"]))
counts = {c.decode(): int(n) for c, n in f["quality/frame_counts"][()].tolist()}
for k, v in exp["frames"].items():
    if counts.get(k) != v:
        bad.append("frames %s = %s, want %d" % (k, counts.get(k), v))
rej = [int(r) for r, c, t in f["quality/rejects"][()].tolist() if c == b"malformed"]
if rej != exp["malformed_lines"]:
    bad.append("malformed lines %s, want %s" % (rej, exp["malformed_lines"]))
cnt = f["accel/counts"]
for g, first, n in exp["gaps"]:
    if g < 1000:
        blk = cnt[first:first + n, 3 * (g - 1):3 * g]
        if not np.all(blk == np.iinfo(np.int32).min):
            bad.append("point %d rows %d+%d not RF_MISSING" % (g, first, n))
        if first > 0 and np.any(cnt[first - 1, 3 * (g - 1):3 * g] == np.iinfo(np.int32).min):
            bad.append("point %d row %d before the gap is missing" % (g, first - 1))
comp = {int(r[0]): float(r[4]) for r in f["quality/completeness"][()].tolist()}
rows = cnt.shape[0]
for g, first, n in exp["gaps"]:
    if g < 1000 and abs(comp[g] - (rows - n) / rows) > 1e-12:
        bad.append("completeness of point %d = %g" % (g, comp[g]))
for m in bad:
    print("checkrun:", m)
sys.exit(1 if bad else 0)
