#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t010-monitor-live.sh - `ditherlab monitor` beside a writer (issue 16):
# `synth --live` writes a run with known tones, a gap and a dead channel
# while the monitor serves it; every answer is checked against what is
# known independently: the file read with h5py (rows), scipy.signal.welch
# of the same samples (spectrum, 1e-6 relative), the synthesised
# amplitudes (levels, 1 %), the synthesised faults (health).  Then the
# writer is killed with SIGKILL: the status must say so and the last data
# still be served.  No server is left running (trap).
. "$(dirname "$0")/../lib.sh"
. "$(dirname "$0")/monlib.sh"

# data at 4x real time, flushed every second; killed midway.  The planned
# 1200 s (300 s of wall time) only has to outlast the checks before the
# kill on a loaded machine: the file holds what was written when it dies.
"$D" synth -q --channels "$CH" --duration 1200 --noise 0.01 --seed 3 \
	--tone 1x:570:0.6 --tone 2y:490.3:0.4 --tone 3z:670:0.25 --dead 5y --gap 4:3:0.5 \
	--live 0.25 -o live.h5 &
W=$!
for _ in $(seq 50); do [ -s live.h5 ] && break; sleep 0.1; done
mon_start live.h5 --span 8
check "the monitor says where it serves" test -n "$PORT"

cat >get.py <<'PY'
import json, os, sys, urllib.request, urllib.error
def get(path):
    try:
        with urllib.request.urlopen("http://127.0.0.1:%s%s" % (os.environ["PORT"], path), timeout=10) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read())
PY

cat >growth.py <<'PY'
import time, h5py
from get import get
st1, a = get("/api/status")
time.sleep(1.5)
st2, b = get("/api/status")
assert st1 == 200 and st2 == 200
assert b["rows"] > a["rows"] > 0, (a["rows"], b["rows"])
assert b["writer"]["state"] == "writing", b["writer"]
# the rows served are rows the file holds, by an independent reader
with h5py.File("live.h5", "r", swmr=True, libver="latest") as f:
    n = f["accel/counts"].shape[0]
    st = f["quality/status"][()]
assert b["rows"] <= n, (b["rows"], n)
assert b["rows"] <= st["accel_rows"] + 2048 * 2, (b["rows"], st["accel_rows"])
assert b["sample_rate_Hz"] == 2048 and len(b["channels"]) == 24
print("rows", a["rows"], "->", b["rows"])
PY
check "/api/status follows the file's growth (h5py agrees)" "$PYTHON" growth.py

sleep 3 # a full 8 s span of data
cat >welch.py <<'PY'
import numpy as np, h5py, scipy.signal as sg
from get import get
for ch, q in (("1x", "psd"), ("2y", "peak"), ("5x", "asd")):
    st, s = get("/api/spectrum?channel=%s&quantity=%s" % (ch, q))
    assert st == 200, s
    a, b, N, H = s["first_row"], s["end_row"], s["segment_length"], s["hop"]
    assert s["averages"] >= 7 and s["skipped"] == 0, s["averages"]
    with h5py.File("live.h5", "r", swmr=True, libver="latest") as f:
        i = [n.decode() for n in f["accel/channels"]["name"]].index(ch)
        fs = f["accel"].attrs["sample_rate_Hz"]
        x = f["accel/counts"][a:b, i] * f["accel/conversion"][i] + f["accel/offset"][i]
    fr, p = sg.welch(x, fs, window="hann", nperseg=N, noverlap=N - H, detrend="constant",
                     scaling="density")
    w = sg.get_window("hann", N)
    enbw = fs * np.sum(w ** 2) / np.sum(w) ** 2
    want = {"psd": p, "asd": np.sqrt(p), "peak": np.sqrt(2 * p * enbw)}[q]
    if q == "peak":
        want[0] = np.sqrt(p[0] * enbw)
    got = np.array(s["values"])
    assert got.shape == want.shape, (got.shape, want.shape)
    rel = np.max(np.abs(got - want) / np.abs(want))
    assert rel < 1e-6, (ch, q, rel)
    print(ch, q, "rows", a, b, "max relative difference", rel)
PY
check "/api/spectrum equals scipy.signal.welch of the same rows (1e-6)" "$PYTHON" welch.py

cat >levels.py <<'PY'
from get import get
st, L = get("/api/levels")
assert st == 200, L
lv = {c["name"]: c for c in L["channels"]}
for ch, gyro, amp in (("1x", "g2", 0.6), ("2y", "g1", 0.4), ("3z", "g3", 0.25)):
    c = lv[ch]["coupled"]
    assert c["gyro"] == gyro, c
    assert abs(c["amplitude"] / amp - 1) < 0.01, (ch, c)
    print(ch, c["freq_Hz"], c["amplitude"])
assert abs(lv["2y"]["coupled"]["freq_Hz"] - 490.3) < 0.05, lv["2y"]
# a channel without a tone: the level is the noise floor, far below
assert lv["4x"]["coupled"]["amplitude"] < 0.01, lv["4x"]
PY
check "/api/levels: the synthesised coupled amplitudes within 1 %" "$PYTHON" levels.py

cat >health.py <<'PY'
from get import get
st, h = get("/api/health")
assert st == 200, h
fl = {c["name"]: c["flags"] for c in h["channels"]}
assert fl["5y"] == ["dead"], fl["5y"]
assert "dead" not in fl["5x"] and "flat" not in fl["5x"], fl["5x"]
for a in "xyz":
    assert "gaps_in_run" in fl["4" + a], fl["4" + a]
    c = [c for c in h["channels"] if c["name"] == "4" + a][0]
    assert c["missing_in_run"] == 1024, c
assert h["gaps"]["records"] == 1, h["gaps"]
g = h["gaps"]["last"][0]
assert g["group"] == "point 4" and g["start_s"] == 3 and g["length_s"] == 0.5, g
assert all(not f for n, f in fl.items() if n[0] not in "45"), fl
print("flags", {n: f for n, f in fl.items() if f})
PY
check "/api/health flags the dead channel and the gap" "$PYTHON" health.py

cat >gyros.py <<'PY'
import numpy as np, h5py
from get import get
st, g = get("/api/gyros")
assert st == 200 and len(g["gyros"]) == 3, g
r0, n = g["first_row"], g["rows"]
with h5py.File("live.h5", "r", swmr=True, libver="latest") as f:
    c = f["rlg/counts"][r0:r0 + n, :]
    sc = f["rlg/gyros"]["scale_arcsec_per_count"]
    rate = f["rlg"].attrs["rate_Hz"]
for k in range(3):
    want = c[:, k] * sc[k] * rate
    assert np.allclose(np.array(g["gyros"][k]["rate"], float), want, rtol=1e-9), k
print(n, "rows of 3 gyros agree")
PY
check "/api/gyros: the rates h5py computes from the counts" "$PYTHON" gyros.py

# ---- the writer dies: the monitor says so and keeps the last data ----
check "the writer is still writing when it is killed" kill -0 "$W"
kill -9 "$W"
wait "$W" 2>/dev/null
W=
sleep 2
cat >killed.py <<'PY'
import time, h5py
from get import get
st, s = get("/api/status")
assert st == 200 and s["writer"]["state"] == "stopped", s["writer"]
assert not s["closed_cleanly"] and s["rows"] > 0
time.sleep(1.2)
st, s2 = get("/api/status")
assert s2["rows"] == s["rows"], (s["rows"], s2["rows"])
st, sp = get("/api/spectrum?channel=1x")
assert st == 200 and sp["end_row"] <= s["rows"], sp.get("error")
st, L = get("/api/levels")
c = [c for c in L["channels"] if c["name"] == "1x"][0]["coupled"]
assert abs(c["amplitude"] / 0.6 - 1) < 0.01, c
print("stopped at", s["rows"], "rows; still served")
PY
check "after SIGKILL of the writer: state stopped, last data still served" "$PYTHON" killed.py

kill -TERM "$M"
st=0
for _ in $(seq 50); do kill -0 "$M" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$M" 2>/dev/null; then not_ok "SIGTERM stops the monitor within 5 s"; else
	wait "$M"; st=$?; check "SIGTERM stops the monitor cleanly (exit 0)" test "$st" = 0; fi
M=
done_testing
