#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# SWMR: a reader opened while another process appends sees the data grow,
# both h5py in SWMR mode (an independent reader) and `ditherlab info`.
. "$(dirname "$0")/../lib.sh"

CH="$SRC/testdata/paper-imu.channels"
# 8 s of data, one second flushed every 0.3 s of wall time
"$DITHERLAB" synth --channels "$CH" --duration 8 -q --tone 1x:570:1 --live 0.3 -o "$T/live.h5" &
writer=$!

check "h5py SWMR reader sees the file grow" "$PYTHON" - "$T/live.h5" "$writer" <<'PY'
import sys, time, os, h5py
path, pid = sys.argv[1], int(sys.argv[2])
deadline = time.time() + 30
while not os.path.exists(path) and time.time() < deadline:
    time.sleep(0.02)
f = None
while f is None and time.time() < deadline:
    try:
        f = h5py.File(path, "r", libver="latest", swmr=True)
    except OSError:
        time.sleep(0.05)
d = f["accel/counts"]
seen = []
while time.time() < deadline:
    d.refresh()
    n = d.shape[0]
    if not seen or n != seen[-1]:
        seen.append(n)
        if n > 0:
            d[n - 1, 0]  # the newest row is readable
    if n == 8 * 2048:
        break
    time.sleep(0.05)
print("sizes seen:", seen)
assert seen == sorted(seen), seen
assert len([s for s in seen if s > 0]) >= 3, seen
assert seen[-1] == 8 * 2048, seen
PY

# ditherlab's own reader on a growing file
"$DITHERLAB" synth --channels "$CH" --duration 30 -q --live 0.2 -o "$T/live2.h5" &
w2=$!
# the file takes its name once its schema is made (a loaded machine: wait)
for i in $(seq 300); do [ -e "$T/live2.h5" ] && break; sleep 0.05; done
sleep 1.5
"$DITHERLAB" info "$T/live2.h5" >"$T/info.txt" 2>&1
st=$?
if [ $st = 0 ] && grep -q "not closed" "$T/info.txt"; then ok "info reads a file while it is written"; else
	not_ok "info reads a file while it is written"; sed 's/^/# /' "$T/info.txt"; fi
kill $w2 2>/dev/null
wait $writer
check "the finished live file is valid" "$DITHERLAB" validate "$T/live.h5"
wait $w2 2>/dev/null
done_testing
