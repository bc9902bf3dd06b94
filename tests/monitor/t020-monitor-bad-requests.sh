#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t020-monitor-bad-requests.sh - the monitor facing a hostile or broken
# network (issue 16): unknown paths, ".." paths (sent raw, as curl would
# not), other methods, a request body, a 1 MB header, 200 connections at
# once, clients that connect and never send or never read, bad query
# arguments.  Each must be answered with a 4xx/5xx or dropped, and the
# server must still serve the page and the API after all of them.  Bad
# command lines get one line and exit 2.  No server is left running.
. "$(dirname "$0")/../lib.sh"
. "$(dirname "$0")/monlib.sh"

"$D" synth -q --channels "$CH" --duration 12 --tone 1x:570:0.6 -o run.h5 || exit 1

check_fails "--listen without a port" 2 "monitor: error: --listen 'localhost:': expected HOST:PORT" \
	"$D" monitor run.h5 --listen localhost:
check_fails "--listen with a bad host" 2 "'300.1.1.1' is not an IPv4 address" \
	"$D" monitor run.h5 --listen 300.1.1.1:80
check_fails "--listen port out of range" 2 "port 70000 is above 65535" "$D" monitor run.h5 --listen :70000
check_fails "--select an unknown channel" 1 "--select: no channel '9q' in the run" \
	"$D" monitor run.h5 --select 1x,9q --print /api/status
check_fails "--span shorter than a segment" 1 "--span 1 s is shorter than one segment" \
	"$D" monitor run.h5 --span 1 --print /api/status
check_fails "--resolution not a divisor of the rate" 1 "resolution" \
	"$D" monitor run.h5 --resolution 0.3 --print /api/status
check_fails "not a run file" 1 "not an HDF5 file" "$D" monitor "$CH" --print /api/status
check_fails "--print an unknown route" 1 "not an API route" "$D" monitor run.h5 --print /etc/passwd
check_fails "--print a bad argument: HTTP 400 on one line" 1 "HTTP 400 .*quantity must be" \
	"$D" monitor run.h5 --print '/api/spectrum?channel=1x&quantity=volts'
check_fails "--channels is --select here too" 2 "monitor: error: --channels is now --select" \
	"$D" monitor run.h5 --channels 1x

mon_start run.h5
check "the monitor says where it serves" test -n "$PORT"

cat >bad.py <<'PY'
import os, socket, threading, time, json
PORT = int(os.environ["PORT"])

def raw(req, timeout=10):
    """Sends raw bytes, returns the status code, or None if dropped."""
    s = socket.create_connection(("127.0.0.1", PORT), timeout=timeout)
    try:
        s.sendall(req)
        data = b""
        while b"\r\n" not in data:
            chunk = s.recv(4096)
            if not chunk:
                break
            data += chunk
        return int(data.split()[1]) if data.startswith(b"HTTP/1.") else None
    except (ConnectionResetError, BrokenPipeError, socket.timeout):
        return None
    finally:
        s.close()

def get(path):
    return raw(b"GET " + path + b" HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")

def serving():
    assert get(b"/") == 200 and get(b"/api/status") == 200, "not serving"

want = {
    b"/nothing": 404, b"/api": 404, b"/api/statusx": 404, b"/index.htm": 404,
    b"/../../etc/passwd": 400, b"/api/../api/status": 400, b"/%2e%2e/etc/passwd": 400,
    b"/api/spectrum": 400, b"/api/spectrum?channel=": 400,
    b"/api/spectrum?channel=1x&fmax=-1": 400, b"/api/spectrum?channel=1x&fmax=nan": 400,
    b"/api/spectrum?channel=1x&average=median": 400, b"/api/spectrum?channel=q9": 404,
    b"/api/spectrum?channel=" + b"x" * 3000: 404,
    b"/api/spectrum?channel=1x&quantity=peak&fmax=1e6": 200, b"/api/spectrum?channel=1x&fmax=1e300": 400,
}
for path, code in want.items():
    got = get(path)
    assert got == code, (path[:60], got, code)
assert raw(b"POST /api/status HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\n\r\nhello") == 405
assert raw(b"DELETE / HTTP/1.1\r\nHost: x\r\n\r\n") == 405
assert raw(b"GET /api/status HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\n\r\nhello") in (400, None)
assert raw(b"BLAH\r\n\r\n") in (400, None)
print("paths and methods answered")
serving()

# a 1 MB header: refused (431) or dropped, never served
big = raw(b"GET /api/status HTTP/1.1\r\nHost: x\r\nX-Big: " + b"a" * (1 << 20) + b"\r\n\r\n")
assert big in (431, 413, 400, None), big
serving()
print("1 MB header:", big)

# 200 connections at once, each asking for the status
res = [None] * 200
def one(i):
    try:
        res[i] = get(b"/api/status")
    except OSError as e:
        res[i] = None
th = [threading.Thread(target=one, args=(i,)) for i in range(200)]
for t in th: t.start()
for t in th: t.join(30)
assert all(r in (200, 503, None) for r in res), set(res)
ok = sum(r == 200 for r in res)
assert ok >= 32, ok
serving()
print("200 at once:", ok, "answered 200,", res.count(None), "dropped")

# clients that never send, never finish a header, never read their stream
idle = [socket.create_connection(("127.0.0.1", PORT)) for _ in range(10)]
half = socket.create_connection(("127.0.0.1", PORT)); half.sendall(b"GET /api/status HTTP/1.1\r\nHo")
deaf = []
for _ in range(20):  # more streams than allowed: the extra ones get 503
    s = socket.create_connection(("127.0.0.1", PORT))
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1024)
    s.sendall(b"GET /api/events HTTP/1.1\r\nHost: x\r\n\r\n")
    deaf.append(s)
time.sleep(3)
serving()
st = raw(b"GET /api/events HTTP/1.1\r\nHost: x\r\n\r\n", timeout=5)
assert st in (503, 200), st
for s in idle + deaf + [half]:
    s.close()
time.sleep(1)
serving()
# a stream works once the deaf ones are gone
s = socket.create_connection(("127.0.0.1", PORT), timeout=5)
s.sendall(b"GET /api/events HTTP/1.1\r\nHost: x\r\n\r\n")
buf = b""
while buf.count(b"event: status") < 2:
    buf += s.recv(65536)
s.close()
print("idle, half-sent and never-reading clients survived; streams flow")
PY
if "$PYTHON" bad.py >bad.out 2>&1; then ok "bad requests answered or dropped, still serving after each"; else
	not_ok "bad requests answered or dropped, still serving after each"; fi
sed "s/^/# /" bad.out
check "the page is HTML and the 404 names the routes" sh -c "
	curl -s http://127.0.0.1:$PORT/ | grep -q '<html' &&
	curl -s http://127.0.0.1:$PORT/x | grep -q '/api/status'"
check "responses forbid outside resources (CSP)" sh -c \
	"curl -sI http://127.0.0.1:$PORT/ | grep -qi \"content-security-policy: default-src 'none'\""

kill -INT "$M"
for _ in $(seq 50); do kill -0 "$M" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$M" 2>/dev/null; then not_ok "SIGINT stops the monitor within 5 s"; else
	wait "$M"; check "SIGINT stops the monitor cleanly (exit 0)" test $? = 0; fi
M=
done_testing
