#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Run-file writing: samples/s into a compressed run file (24 channels,
# 2048 S/s, one-second appends) against h5py writing the same data with the
# same chunks (one second x 24 channels) and filters (shuffle + deflate 2).
set -eu
SECONDS_OF_DATA=${BENCH_RUNFILE_SECONDS:-1200}
W="$BENCH_DIR/runfile"
mkdir -p "$W"
"$BUILD/tests/bench/runfile_bench" testdata/paper-imu.channels "$SECONDS_OF_DATA" "$W/ours.h5" "$W/raw.bin" >"$W/ours.txt"
read ours_s samples ours_bytes <"$W/ours.txt"
"$PYTHON" - "$W/raw.bin" "$W" "$samples" >"$W/h5py.txt" <<'PY'
import sys, time, h5py, numpy as np
raw, w, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
data = np.fromfile(raw, dtype=np.int32).reshape(-1, 24)
import os
def write(path, per_second, sync=False):
    t0 = time.perf_counter()
    with h5py.File(path, "w", libver=("v110", "v110")) as f:
        d = f.create_dataset("counts", shape=(0, 24), maxshape=(None, 24), dtype=np.int32,
                             chunks=(2048, 24), shuffle=True, compression="gzip", compression_opts=2)
        if per_second:
            for r in range(0, len(data), 2048):
                blk = data[r:r + 2048]
                d.resize(r + len(blk), axis=0)
                d[r:r + len(blk)] = blk
        else:
            d.resize(len(data), axis=0)
            d[:] = data
    if sync:  # what ditherlab does before renaming into place
        fd = os.open(path, os.O_RDONLY); os.fsync(fd); os.close(fd)
    return time.perf_counter() - t0
print(write(w + "/h5py-sync.h5", True, True), write(w + "/h5py-append.h5", True), write(w + "/h5py-once.h5", False))
PY
read h5_sync h5_append h5_once <"$W/h5py.txt"
"$PYTHON" - "$ours_s" "$samples" "$ours_bytes" "$h5_sync" "$h5_append" "$h5_once" "$SECONDS_OF_DATA" <<'PY'
import sys
ours, n, size, hs, ha, ho, secs = map(float, sys.argv[1:])
print("## Run-file writing (%d s of 24-channel 2048 S/s data, tones + noise)" % secs)
print()
print("| writer | time (s) | samples/s | ratio (h5py time / ours) |")
print("|---|---|---|---|")
print("| ditherlab rf_append_accel, 1 s appends, fsync + rename | %.3f | %.3g | 1.00 |" % (ours, n / ours))
print("| h5py, 1 s appends, fsync (like for like) | %.3f | %.3g | %.2f |" % (hs, n / hs, hs / ours))
print("| h5py, 1 s appends, no fsync | %.3f | %.3g | %.2f |" % (ha, n / ha, ha / ours))
print("| h5py, one write of the whole array | %.3f | %.3g | %.2f |" % (ho, n / ho, ho / ours))
print()
print("Compression: %.0f bytes on disk for %d samples = %.2f bytes/sample; "
      "ratio %.2f against int32, %.2f against packed 24-bit." % (size, n, size / n, 4 * n / size, 3 * n / size))
print("Real-time margin: %.0fx faster than a 24-channel 2048 S/s capture produces data." % (secs / ours))
print()
PY
