#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# 70-monitor.sh - what `ditherlab monitor` costs beside a capture (issue
# 16: under 10 % of one core, bounded memory, under 0.5 s from a flushed
# second to the page): `synth --live 1` writes the paper's 24-channel
# 2048 S/s run in real time, flushing each second, for BENCH_MONITOR_S
# seconds (default 60) while the monitor serves it; a Server-Sent Events
# client reads every status event and takes, for each new second, the
# time from the writer's flush (last_flush_unix_ns, stamped by the
# writer) to the event's arrival.  The monitor's CPU is its utime+stime
# over the run (/proc), its memory the peak resident set (VmHWM), taken
# at the end and at a quarter of the run (bounded: they must not grow).
set -eu
: "${BENCH_DIR:?}" "${DITHERLAB:?}" "${PYTHON:=/usr/bin/python3}"
S=${BENCH_MONITOR_S:-60}
d=$BENCH_DIR/monitor
mkdir -p "$d"
rm -f "$d/live.h5"
W= M= C=
trap 'kill $W $M $C 2>/dev/null || true' EXIT INT TERM
"$DITHERLAB" synth -q --channels testdata/paper-imu.channels --duration $((S + 5)) --seed 1 \
	--tone all:490:0.3 --tone 1x:570:0.6 --noise 0.02 --live 1 -o "$d/live.h5" &
W=$!
while [ ! -s "$d/live.h5" ]; do sleep 0.1; done
"$DITHERLAB" monitor "$d/live.h5" --listen 127.0.0.1:0 2>"$d/mon.err" &
M=$!
while ! grep -q serving "$d/mon.err"; do sleep 0.1; done
port=$(grep -oE ':[0-9]+/$' "$d/mon.err" | tr -d :/)
cat >"$d/sse.py" <<'PY'
import json, socket, sys, time
port, secs, out = int(sys.argv[1]), float(sys.argv[2]), sys.argv[3]
s = socket.create_connection(("127.0.0.1", port))
s.sendall(b"GET /api/events HTTP/1.1\r\nHost: x\r\n\r\n")
buf, lat, last, t_end = b"", [], None, time.time() + secs
while time.time() < t_end:
    chunk = s.recv(65536)
    if not chunk:
        break
    now = time.time_ns()
    buf += chunk
    while b"\n\n" in buf:
        ev, buf = buf.split(b"\n\n", 1)
        for line in ev.split(b"\n"):
            if b"data: {" in line:
                st = json.loads(line[line.index(b"{"):])
                f = st["writer"]["last_flush_unix_ns"]
                if st["rows"] != last and f:
                    if last is not None:
                        lat.append((now - f) / 1e9)
                    last = st["rows"]
lat.sort()
with open(out, "w") as o:
    o.write("%d %.3f %.3f %.3f\n" % (len(lat), lat[len(lat) // 2], lat[int(len(lat) * 0.95)], lat[-1]))
PY
"$PYTHON" "$d/sse.py" "$port" "$S" "$d/lat" &
C=$!
cpu() { awk '{ print $14 + $15 }' "/proc/$1/stat"; }
hwm() { awk '/VmHWM/ { print $2 }' "/proc/$1/status"; }
c0=$(cpu $M)
t0=$(date +%s.%N)
sleep $((S / 4))
m1=$(hwm $M)
wait $C
C=
c1=$(cpu $M)
t1=$(date +%s.%N)
m2=$(hwm $M)
rows=$(curl -s "http://127.0.0.1:$port/api/status" | "$PYTHON" -c 'import json,sys; print(json.load(sys.stdin)["seconds"])')
kill $M $W
wait $M 2>/dev/null || true
wait $W 2>/dev/null || true
M= W=
rm -f "$d/live.h5"
read -r n p50 p95 pmax <"$d/lat"
awk -v c0="$c0" -v c1="$c1" -v t0="$t0" -v t1="$t1" -v hz="$(getconf CLK_TCK)" -v m1="$m1" -v m2="$m2" \
	-v n="$n" -v p50="$p50" -v p95="$p95" -v pmax="$pmax" -v S="$S" -v secs="$rows" 'BEGIN {
	printf "## live monitor beside synth --live (24 channels, 2048 S/s, %d s in real time)\n\n", S
	printf "| what | measured |\n|---|---|\n"
	printf "| monitor CPU | %.1f %% of one core (%.2f s CPU over %.1f s) |\n", 100 * (c1 - c0) / hz / (t1 - t0), (c1 - c0) / hz, t1 - t0
	printf "| monitor peak memory | %.1f MB after %d s, %.1f MB after %d s |\n", m1 / 1024, S / 4, m2 / 1024, S
	printf "| flushed second to SSE event (%d seconds) | median %.3f s, 95 %% %.3f s, max %.3f s |\n", n, p50, p95, pmax
	printf "| data served at the end | %.0f s of the run |\n\n", secs
}'
