#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t130-swmr-kill.sh - an in-place (SWMR) run file after its writer dies:
#   (a) `synth --live` killed (SIGKILL) at 100 random moments: each file
#       validates as it is (a SWMR read, as the reader does), its status
#       never counts more rows than /accel/counts holds (h5py), and after
#       `h5clear -s --increment=0` it validates too;
#   (b) while a writer has the file open, validate says "being written"
#       instead of suggesting h5clear, and info says "still writing";
#   (c) info on a killed file says exactly what to run (h5clear -s
#       --increment=0 FILE: after a full disk plain -s cannot open it);
#   (d) a full disk (RLIMIT_FSIZE) stops `synth --live` with an error, not
#       a crash, and the file readers had seen is left, not deleted,
#       marked not closed cleanly, readable and valid up to its last flush.
. "$(dirname "$0")/../lib.sh"
CH=$SRC/testdata/paper-imu.channels
LIVE="$DITHERLAB synth --channels $CH --duration 120 -q --noise 0.05 --live 0.002"

# (a) the kills; the driver prints one line per problem and a summary
check "(a) 100 kills of synth --live: valid as is and after h5clear, status rows <= rows" \
	$PYTHON - "$T" "$DITHERLAB" "$CH" <<'EOF'
import os, random, signal, subprocess, sys, time
import h5py
T, D, CH = sys.argv[1:4]
rng = random.Random(20261216)
bad, worst = [], 0
for k in range(100):
    path = "%s/k%d.h5" % (T, k)
    p = subprocess.Popen([D, "synth", "--channels", CH, "--duration", "120", "-q",
                          "--noise", "0.05", "--live", "0.002", "-o", path])
    t0 = time.time()
    while not os.path.exists(path) and time.time() - t0 < 20:
        time.sleep(0.005)
    time.sleep(0.1 + rng.random() * 0.3)        # past the first flushes
    p.send_signal(signal.SIGKILL)
    p.wait()
    v = subprocess.run([D, "validate", path], capture_output=True, text=True)
    if v.returncode:
        bad.append("kill %d: validate as is: %s" % (k, v.stderr.strip().splitlines()[:3]))
    subprocess.run(["h5clear", "-s", "--increment=0", path], capture_output=True)
    try:
        with h5py.File(path, "r") as f:
            st = f["quality/status"][()]
            rows = f["accel/counts"].shape[0]
            if st["accel_rows"] > rows or st["rlg_seconds"] > f["rlg/counts"].shape[0]:
                bad.append("kill %d: status counts %d rows, /accel/counts has %d" % (k, st["accel_rows"], rows))
            worst = max(worst, rows - st["accel_rows"])
    except (OSError, KeyError) as e:
        bad.append("kill %d: h5py: %s" % (k, e))
    v = subprocess.run([D, "validate", path], capture_output=True, text=True)
    if v.returncode:
        bad.append("kill %d: validate after h5clear: %s" % (k, v.stderr.strip().splitlines()[:3]))
    os.unlink(path)
print("100 kills, %d problems; rows past the status at most %d" % (len(bad), worst))
for kind in ("as is", "status counts", "after h5clear", "h5py"):
    for b in [b for b in bad if kind in b][:5]:
        print(b)
races = [b for b in bad if "status counts" in b]
if races:
    print("%d kills left a status counting rows the dataset lacks" % len(races))
sys.exit(1 if bad else 0)
EOF
sed 's/^/# /' $T/.out | head -3

# (b) a writer at work: paced at 0.1 s per second of data (12 s in all) so
# that it is still writing when validate and info look, however fast the
# machine (at the kill tests' pace of 0.002 it can finish in 0.3 s)
${LIVE% *} 0.1 -o $T/busy.h5 &
w=$!
for i in $(seq 200); do [ -s $T/busy.h5 ] && break; sleep 0.05; done
sleep 0.5
check_fails "(b) validate while synth --live writes: 'being written', no h5clear advice" 1 \
	'being written \(process [0-9]+ has it open\); run validate after it closes' \
	$DITHERLAB validate $T/busy.h5
grep -q h5clear $T/.err && not_ok "(b) validate suggested h5clear on an active file" || ok "(b) no h5clear advice while it is written"
$DITHERLAB info $T/busy.h5 >$T/busy.txt 2>&1
grep -q "still writing (process $w)" $T/busy.txt && ok "(b) info: still writing (process $w)" \
	|| not_ok "(b) info: $(head -1 $T/busy.txt)"
kill -9 $w
wait $w 2>/dev/null

# (c) the same file, its writer killed
$DITHERLAB info $T/busy.h5 >$T/dead.txt 2>&1
grep -q 'crashed or was killed' $T/dead.txt && grep -q "h5clear -s --increment=0 $T/busy.h5" $T/dead.txt \
	&& ok "(c) info after the kill: crashed, run 'h5clear -s FILE'" || not_ok "(c) info: $(head -4 $T/dead.txt)"
check "(c) validate reads the killed file as is" $DITHERLAB validate $T/busy.h5
h5clear -s --increment=0 $T/busy.h5 && ok "(c) the command info gave works" || not_ok "(c) h5clear failed"
check "(c) after it, h5dump opens the file" h5dump -H $T/busy.h5

# (d) a full disk after a few seconds of data (3 MB file size limit)
(trap '' XFSZ; ulimit -f 3000; exec $LIVE -o $T/full.h5) 2>$T/full.err
st=$?
[ $st = 1 ] && grep -q '^ditherlab: error: .*full.h5: cannot write' $T/full.err \
	&& ok "(d) full disk: one-line error, exit 1" || not_ok "(d) full disk: exit $st: $(head -2 $T/full.err)"
[ -e $T/full.h5 ] && ok "(d) the in-place file is left" || not_ok "(d) the in-place file was deleted"
check "(d) it validates as it is" $DITHERLAB validate $T/full.h5
check "(d) not closed cleanly, seconds of data readers had seen (h5py after h5clear)" \
	$PYTHON - $T/full.h5 <<'EOF'
import subprocess, sys, h5py
subprocess.run(["h5clear", "-s", "--increment=0", sys.argv[1]], check=True)
f = h5py.File(sys.argv[1], "r")
st = f["quality/status"][()]
assert st["closed_cleanly"] == 0, st
assert st["accel_rows"] >= 5 * 2048 and f["accel/counts"].shape[0] >= st["accel_rows"], (st, f["accel/counts"].shape)
assert (f["accel/counts"][: st["accel_rows"]] != -2**31).all()
print("%d rows kept" % st["accel_rows"])
EOF
done_testing
