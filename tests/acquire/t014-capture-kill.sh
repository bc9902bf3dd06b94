#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t014-capture-kill.sh - what a kill -9 of `ditherlab capture` costs, on a
# real SocketCAN bus in the qemu VM of scripts/vcan-vm.  canplayer sends a
# 12 s synthetic run in real time on vcan0; capture (with --log) and, as
# the independent witness, can-utils' candump record it; at a random
# moment canplayer is paused (SIGSTOP), capture killed with SIGKILL and a
# marker frame put on the bus with cansend, so the witness tells exactly
# what was sent before the kill.  Five times; for each killed run file (as it is, a SWMR
# read) the test checks:
#   - it validates as it is, and `info` says it was killed (and, inside
#     the VM where its raw log is, whether that log ends mid-line);
#   - what it kept is exactly the sent prefix: rows and RLG seconds equal
#     the witness's import of the same frames;
#   - it lost at most 1 s of accelerometer data and 1 s of RLG data
#     (sent before the kill, not in the file).
# The worst case is printed.  The program under test runs inside the VM
# (under `make SAN=1 test` the ASan build).
. "$(dirname "$0")/../lib.sh"
TAB=$SRC/testdata/paper-imu.channels
RUNS=${RUNS:-5}

# 512 S/s (683 frames/s): the VM's CPU is emulated and the host shared,
# and at 2048 S/s three programs parsing and formatting every frame can
# fall behind real time; what the kernel has queued but capture not read
# yet is lost too, and would measure the emulator, not the capture
# (the sanitizer build, three times slower, at 256 S/s)
rate=512
case "$DITHERLAB" in */build-san/*) rate=256 ;; esac
sed "s/^sample_rate_Hz = .*/sample_rate_Hz = $rate/" $TAB >$T/imu.channels
TAB=$T/imu.channels
check "synth: 12 s, real-time candump log" \
	$DITHERLAB synth -q --channels $TAB --duration 12 --seed 19 \
	--tone all:$((rate / 4)):0.3 --noise 0.05 -o $T/ref.h5 --candump $T/syn.log

cat >$T/vm.sh <<'EOF'
D=$1 runs=$2
. ./vmsteps.sh
for k in $(seq "$runs"); do
	# capture first in line for the CPU, as a lab machine runs nothing
	# else: here canplayer and candump share one emulated CPU with it
	$D capture -q --iface vcan0 --channels imu.channels --log /tmp/cap$k.log \
		-o /tmp/cap$k.h5 --wait 60 >cap$k.out 2>&1 &
	cap=$!
	renice -n -15 -p $cap >/dev/null
	# on the VM's own disk: a 9p write per frame would load the emulated CPU
	candump -L -d -r 33554432 -T 1500 vcan0 >/tmp/wit$k.log 2>wit$k.err &
	wit=$!
	i=0   # both listen (slow to start on a loaded emulated CPU)
	while [ "$(grep -c '^ *vcan0 .* raw$' /proc/net/can/rcvlist_all)" -lt 2 ] && [ $i -lt 600 ]; do
		i=$((i + 1)); sleep 0.1
	done
	[ $i -lt 600 ] || { echo "vm-fail run $k: capture and candump never bound"; cat /proc/net/can/rcvlist_all; kill $cap $wit; continue; }
	canplayer -I syn.log vcan0=can0 &
	play=$!
	# a random moment 4 .. 10 s into the run (the emulated CPU spends its
	# first seconds translating the code of the first flushes)
	s=$((RANDOM % 600 + 400))
	sleep "$(printf '%d.%02d' $((s / 100)) $((s % 100)))"
	# the sender pauses, capture dies, a marker goes on the bus: what the
	# witness has before the marker is exactly what was sent before the kill
	kill -STOP $play
	kill -9 $cap
	cansend vcan0 7FF#4B494C4C      # "KILL"
	wait $cap
	[ $? = 137 ] && echo "vm-ok run $k: capture killed by SIGKILL" || echo "vm-fail run $k: capture was not killed"
	kill -9 $play
	wait $play
	wait $wit
	$D info /tmp/cap$k.h5 >info$k.txt 2>&1
	res $? "run $k: info reads the killed run file"
	cp /tmp/cap$k.h5 /tmp/cap$k.log /tmp/wit$k.log .
	res $? "run $k: run file, raw log and witness copied out"
done
EOF
vm_run $((3 * RUNS)) --with $DITHERLAB --with canplayer --with candump --with cansend \
	--timeout 400 $T/vm.sh $DITHERLAB $RUNS

for k in $(seq $RUNS); do
	[ -s $T/cap$k.h5 ] || { not_ok "run $k: no run file"; continue; }
	check "run $k: the killed file validates as it is" $DITHERLAB validate $T/cap$k.h5
	grep -q 'crashed or was killed' $T/info$k.txt && ok "run $k: info says it was killed" \
		|| not_ok "run $k: info: $(head -2 $T/info$k.txt)"
	if [ "$(tail -c 1 $T/cap$k.log | od -An -c | tr -d ' ')" = '\n' ]; then
		! grep -q 'ends mid-line' $T/info$k.txt && ok "run $k: raw log ends with a whole line, info says nothing" \
			|| not_ok "run $k: info says a whole log was cut"
	else
		grep -q "raw log: */tmp/cap$k.log ends mid-line" $T/info$k.txt && ok "run $k: raw log cut mid-line, info says so" \
			|| not_ok "run $k: raw log cut, info silent: $(grep 'raw log' $T/info$k.txt)"
	fi
	# the witness: frames before the marker, marker removed
	grep -m1 -n ' 7FF#4B494C4C' $T/wit$k.log >$T/mark || { not_ok "run $k: no kill marker on the bus"; continue; }
	head -n $(($(cut -d: -f1 $T/mark) - 1)) $T/wit$k.log >$T/sent$k.log
	check "run $k: the witness's frames import" $DITHERLAB acquire -q --from $T/sent$k.log \
		--channels $TAB -o $T/sent$k.h5
	check "run $k: kept = the sent prefix exactly, lost <= 1 s accelerometer and <= 1 s RLG (h5py)" \
		$PYTHON - $T/cap$k.h5 $T/sent$k.h5 $T/loss <<'PY'
import subprocess, sys, shutil, h5py, numpy as np
cap, sent, out = sys.argv[1:4]
shutil.copy(cap, cap + ".c")
subprocess.run(["h5clear", "-s", "--increment=0", cap + ".c"], check=True)
f, w = h5py.File(cap + ".c", "r"), h5py.File(sent, "r")
fs = f["accel"].attrs["sample_rate_Hz"]
st = f["quality/status"][()]
assert st["closed_cleanly"] == 0
rows, secs = int(st["accel_rows"]), int(st["rlg_seconds"])
# the same start (kernel stamps: ns in capture, us in candump's log)
assert abs(int(f["run"].attrs["start_time_unix_ns"]) - int(w["run"].attrs["start_time_unix_ns"])) <= 1500
sent_rows, sent_secs = w["accel/counts"].shape[0], w["rlg/counts"].shape[0]
assert rows <= sent_rows and secs <= sent_secs, (rows, sent_rows, secs, sent_secs)
assert (f["accel/counts"][:rows] == w["accel/counts"][:rows]).all(), "kept samples differ from the sent ones"
assert (f["accel/counts"][:rows] != -2**31).all(), "holes in what was kept"
assert (f["rlg/second_index"][:secs] == w["rlg/second_index"][:secs]).all()
assert (f["rlg/counts"][:secs] == w["rlg/counts"][:secs]).all() and f["rlg/valid"][:secs].all()
# RLG seconds the witness saw whole (every gyro's datum) before the kill
whole = int(np.argmin(np.r_[w["rlg/valid"][()].all(axis=1), False]))
la, lr = (sent_rows - rows) / fs, whole - secs
print("kept %.3f s and %d RLG s of %.3f s / %d RLG s sent: lost %.3f s accel, %d s RLG"
      % (rows / fs, secs, sent_rows / fs, whole, la, lr))
open(out, "a").write("%.3f %d\n" % (la, lr))
assert la <= 1.0 and lr <= 1, "lost too much"
PY
	sed 's/^/# /' $T/.out
done
[ -s $T/loss ] && echo "# worst case over $(wc -l <$T/loss) kills: $(sort -n $T/loss | tail -1 | awk '{print $1 " s accelerometer"}'), $(sort -n -k2 $T/loss | tail -1 | awk '{print $2 " s RLG"}')"
done_testing
