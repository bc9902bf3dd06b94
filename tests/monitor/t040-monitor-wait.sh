#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t040-monitor-wait.sh - the monitor started before its writer (--wait):
# it waits for the run file to appear, then serves it as it grows; a file
# that never comes is one line and exit 1 when the wait is over; SIGTERM
# while waiting ends it cleanly.  No process is left running.
. "$(dirname "$0")/../lib.sh"
. "$(dirname "$0")/monlib.sh"


t0=$(date +%s.%N)
check_fails "--wait for a file that never comes: one line, exit 1" 1 "never.h5: cannot open" \
	"$D" monitor never.h5 --wait 1 --print /api/status
check "  after the wait, not before" sh -c "echo \"\$(date +%s.%N) - $t0 >= 1\" | bc | grep -qx 1"

"$D" monitor late.h5 --wait 30 --listen 127.0.0.1:0 2>wait.err &
M=$!
sleep 0.5
kill -TERM "$M"
for _ in $(seq 30); do kill -0 "$M" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$M" 2>/dev/null; then not_ok "SIGTERM while waiting ends the monitor"; else
	wait "$M"; check "SIGTERM while waiting ends the monitor (exit 0)" test $? = 0; fi
M=

# started first; the writer comes a second later
(sleep 1; exec "$D" synth -q --channels "$CH" --duration 20 --tone 1x:570:0.6 --live 0.25 -o live.h5) &
W=$!
mon_start live.h5 --wait 30 --span 4
check "the monitor serves once the file appears" test -n "$PORT"
cat >grow.py <<'PY'
import json, os, time, urllib.request
def status():
    with urllib.request.urlopen("http://127.0.0.1:%s/api/status" % os.environ["PORT"], timeout=10) as r:
        return json.loads(r.read())
a = status()
time.sleep(1.5)
b = status()
assert b["rows"] > a["rows"] > 0 and b["writer"]["state"] == "writing", (a["rows"], b["rows"], b["writer"])
print(a["rows"], "->", b["rows"])
PY
check "  and follows it as it grows" "$PYTHON" grow.py
kill -TERM "$M"
wait "$M"
check "  and stops cleanly (exit 0)" test $? = 0
M=
kill -9 "$W" 2>/dev/null
wait "$W" 2>/dev/null
W=
done_testing
