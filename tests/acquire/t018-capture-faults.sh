#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t018-capture-faults.sh - `ditherlab capture` on a real SocketCAN stack: inside
# the qemu VM of scripts/vcan-vm (the host kernel has no AF_CAN), canplayer
# sends a synthetic run on vcan0 while capture records it.
#   (a) the captured run equals the synth run sample for sample, its raw
#       log re-imports to the same run, the file validates, h5py reads it,
#       and it was readable (SWMR) while the capture ran;
#   (b) a link taken down and up mid-capture is recorded as events and the
#       capture carries on;
#   (c) a receive buffer far too small for a burst: the kernel drops
#       frames, and stored + dropped is exactly what was sent (SO_RXQ_OVFL
#       accounting), with the lost samples recorded as gaps.
# On the host: the clean "SocketCAN is not available" error, no file left.
# The program under test runs in the VM (with its shared libraries); under
# `make SAN=1 test` that is the ASan build.
. "$(dirname "$0")/../lib.sh"
TAB=$SRC/testdata/paper-imu.channels
CMP="$PYTHON $SRC/tests/acquire/runcmp.py"

# ---- on the host: no SocketCAN here (or, on a host with it, no vcan9) ----
check_fails "host: capture without SocketCAN or interface fails cleanly" 1 \
	'^ditherlab: error: vcan9: (SocketCAN is not available in this kernel|no such network interface)' \
	$DITHERLAB capture --iface vcan9 --channels $TAB -o $T/none.h5 --log $T/none.log
[ ! -e $T/none.h5 ] && [ ! -e $T/none.log ] && ok "host: no run file or log left behind" \
	|| not_ok "host: files left behind"
check_fails "capture needs --iface" 2 'iface' $DITHERLAB capture --channels $TAB -o $T/x.h5

check "synth run file and candump log" \
	$DITHERLAB synth -q --channels $TAB --duration 3 --seed 17 \
	--tone all:490:0.3 --tone 2y:570.37:0.5 --noise 0.05 \
	--gap 4:1.5:0.75 --gap g3:1:1 -o $T/ref.h5 --candump $T/syn.log
n=$(grep -c '^(' $T/syn.log)

# the VM sees only $T (and the programs given with --with)
cp $TAB $T/imu.channels
cat >$T/vm.sh <<EOF
DL=$DITHERLAB
TAB=imu.channels
EOF
cat >>$T/vm.sh <<'EOF'
. ./vmsteps.sh
# (a) + (b): capture; mid-way the link goes down and up; then the run
$DL capture -q --iface vcan0 --channels $TAB -o cap.h5 --log cap.log --wait 60 \
	--label vm-capture >cap.out 2>cap.err &
pid=$!
wait_bound 1 capture
ip link set vcan0 down; sleep 0.3; ip link set vcan0 up; sleep 0.3
canplayer -t -g 0 -I syn.log vcan0=can0
res $? "canplayer sent the run"
sleep 0.5
wait_file cap.h5 capture
$DL info cap.h5 >live-info.txt 2>&1
res $? "info reads the growing run file (SWMR)"
sleep 1.2
kill -INT $pid
wait $pid
res $? "capture ended by SIGINT, exit 0"
cat cap.err
# (c): 4 KiB receive buffer, a burst of the whole log
$DL capture -q --iface vcan0 --channels $TAB -o drop.h5 --rcvbuf 4096 --wait 60 \
	>drop.out 2>drop.err &
pid=$!
wait_bound 1 capture
canplayer -t -g 0 -I syn.log vcan0=can0
res $? "canplayer burst"
sleep 1.5
kill -TERM $pid
wait $pid
res $? "capture ended by SIGTERM, exit 0"
cat drop.err
EOF
vm_run 5 --with $DITHERLAB --with canplayer --timeout 200 $T/vm.sh

# (a) the captured run
grep -q 'still writing' $T/live-info.txt && grep -q 'samples per channel' $T/live-info.txt \
	&& ok "info during the capture: a growing file with samples" || not_ok "live info: $(head -3 $T/live-info.txt)"
check "captured run validates" $DITHERLAB validate $T/cap.h5
check "captured run: same samples as synth" $CMP $T/ref.h5 $T/cap.h5 --ignore-start
got=$(grep -c '^(' $T/cap.log)
[ "$got" = "$n" ] && ok "raw log has all $n frames" || not_ok "raw log has $got of $n frames"
check "raw log re-imports" $DITHERLAB acquire -q --from $T/cap.log --channels $TAB -o $T/relog.h5
check "raw log: same samples" $CMP $T/ref.h5 $T/relog.h5 --ignore-start
# (b) events and the file's own account of itself, read with h5py;
# (c) every frame sent is stored or counted as dropped by the kernel
cat >$T/check.py <<'EOF'
import sys, h5py
path, n, want_drops = sys.argv[1], int(sys.argv[2]), sys.argv[3] == "drops"
f = h5py.File(path, "r")
s = lambda v: v.decode() if isinstance(v, bytes) else v
ev = [(s(e["kind"]), s(e["text"])) for e in f["events"][()]]
assert ev and ev[-1][0] == "stop", "last event is not the stop: %s" % ev
assert f["quality/status"][()]["closed_cleanly"] == 1, "not closed cleanly"
assert s(f["provenance"].attrs["source_kind"]) == "socketcan"
fc = {s(r["cause"]): int(r["count"]) for r in f["quality/frame_counts"][()]}
total = sum(fc.values())
assert total == n, "frames accounted %d, sent %d: %s" % (total, n, fc)
if want_drops:
    # After a long kernel drop the few frames left in the buffer can stand
    # alone far past the last stored block: the assembler holds such
    # strays and counts them malformed ("outlier"), never stores them at
    # a guessed time.  A handful at most; every frame is still accounted.
    assert fc["dropped"] > 0 and fc["malformed"] <= 8, fc
    assert fc["stored"] + fc["dropped"] + fc["malformed"] == n, fc
    miss = sum(int(g["count"]) for g in f["quality/gaps"][()])
    assert miss > 0, "drops but no gap records"
    print("stored %d + dropped %d = %d sent; %d samples in gaps" % (fc["stored"], fc["dropped"], n, miss))
else:
    assert fc["stored"] == n, fc
    texts = " | ".join(t for _, t in ev)
    assert any(k == "link" and "link down" in t for k, t in ev), "no link-down event: %s" % ev
    assert any(k == "link" and "link up" in t for k, t in ev), "no link-up event: %s" % ev
    stop = ev[-1]
    dur = f["accel/counts"].shape[0] / f["accel"].attrs["sample_rate_Hz"]
    t_stop = f["events"][-1]["time_s"]
    assert t_stop >= dur, "stop event at %.3f s, before the last sample (%.3f s)" % (t_stop, dur)
    print("events:", texts)
EOF
check "capture: link down recorded, stop event last, all $n frames stored (h5py)" \
	$PYTHON $T/check.py $T/cap.h5 $n events
check "drop run validates" $DITHERLAB validate $T/drop.h5
check "4 KiB buffer: stored + kernel-dropped = sent, gaps recorded (h5py)" \
	$PYTHON $T/check.py $T/drop.h5 $n drops
grep -q 'frames dropped by the kernel' $T/vm.out && ok "capture warned about the kernel drops" \
	|| not_ok "no drop warning in the capture's summary"
done_testing
