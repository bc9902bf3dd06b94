# SPDX-License-Identifier: GPL-3.0-or-later
"""runcmp.py A.h5 B.h5 [--ignore-start] - exit 0 if two run files hold the
same data sample for sample (accelerometer counts, RLG counts/validity/
second indices, gap records, channel conversions), read with h5py (an
independent HDF5 reader).  Start times must agree within 1 us unless
--ignore-start (tools like asc2log re-base time stamps)."""
import sys
import h5py
import numpy as np

a, b = sys.argv[1], sys.argv[2]
ignore_start = "--ignore-start" in sys.argv
fa, fb = h5py.File(a, "r"), h5py.File(b, "r")
bad = []


def same(path):
    x, y = fa[path][()], fb[path][()]
    if x.shape != y.shape:
        bad.append("%s: shape %s vs %s" % (path, x.shape, y.shape))
    elif not np.array_equal(x, y):
        n = np.sum(x != y) if x.dtype.names is None else -1
        bad.append("%s: %s values differ" % (path, n))


for p in ("accel/counts", "accel/conversion", "rlg/counts", "rlg/valid",
          "rlg/second_index"):
    same(p)
ga = sorted(map(tuple, fa["quality/gaps"][()].tolist()))
gb = sorted(map(tuple, fb["quality/gaps"][()].tolist()))
if ga != gb:
    bad.append("gaps: %s vs %s" % (ga[:8], gb[:8]))
if not ignore_start:
    sa = fa["run"].attrs["start_time_unix_ns"]
    sb = fb["run"].attrs["start_time_unix_ns"]
    if abs(int(sa) - int(sb)) > 1000:
        bad.append("start time %d vs %d ns" % (sa, sb))
for m in bad:
    print("runcmp: %s vs %s: %s" % (a, b, m))
print("runcmp: %d rows x %d channels, %d gaps compared" %
      (fa["accel/counts"].shape + (len(ga),)))
sys.exit(1 if bad else 0)
