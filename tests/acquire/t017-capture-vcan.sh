#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t017-capture-vcan.sh - `ditherlab capture` on a real SocketCAN bus: in a
# qemu VM (scripts/vcan-vm; the host kernel may have no AF_CAN) canplayer
# sends a synthetic run's candump log on vcan0 while `ditherlab capture`
# and, as the independent witness, can-utils' candump both record it.  The
# captured run must hold the synthetic samples, its --log must re-import
# to the same run, and its frames and kernel time stamps must be candump's,
# line for line.  The binary under test runs inside the VM (under
# `make SAN=1 test` the ASan build).  A VM that cannot run is a failure.
. "$(dirname "$0")/../lib.sh"
TAB=$SRC/testdata/paper-imu.channels
CMP="$PYTHON $SRC/tests/acquire/runcmp.py"

# 3 s at 2048 S/s (whole blocks), a gap on point 3, a missing RLG second
check "synth run file and candump log" \
	$DITHERLAB synth -q --channels $TAB --duration 3 --seed 17 \
	--tone all:490:0.3 --tone 7x:533.3:0.5 --noise 0.05 \
	--gap 3:1.5:0.75 --gap g2:1:1 -o $T/ref.h5 --candump $T/syn.log
cp $TAB $T/imu.channels
n=$(grep -c '^(' $T/syn.log)

# runs in the VM, in $T, as: vm.sh DITHERLAB N; prints vm-ok / vm-fail lines.
# The run file is written on the VM's tmpfs (HDF5 locks its files; 9p
# shares do not lock) and copied out after.
cat >$T/vm.sh <<'EOF'
D=$1 n=$2
. ./vmsteps.sh
$D capture -q --iface vcan0 --channels imu.channels --rcvbuf 33554432 \
	--log /tmp/cap.log -o /tmp/cap.h5 --wait 60 >capture.out 2>&1 &
dl=$!
candump -L -d -r 33554432 -n "$n" -T 10000 vcan0 >bus.log 2>candump.err &
cd_pid=$!
# both sockets in vcan0's receive list
wait_bound 2 "capture and candump"
canplayer -t -g 0 -I syn.log vcan0=can0
res $? "canplayer -t -g 0 -I syn.log vcan0=can0"
wait $cd_pid
res $? "candump recorded the bus"
# candump has all frames, so the kernel has queued them to capture too;
# give it a moment to drain its socket, then Ctrl-C
sleep 1
kill -INT $dl
wait $dl
res $? "ditherlab capture ended cleanly on SIGINT"
cp /tmp/cap.h5 /tmp/cap.log .
res $? "run file and log copied out"
EOF
vm_run 4 --with $DITHERLAB --with canplayer --with candump --timeout 150 $T/vm.sh $DITHERLAB $n
grep -q '^vm-fail' $T/vm.out && sed 's/^/# /' $T/capture.out | head -5

# the captured run: the synthetic samples (the start is the VM's clock)
check "captured run passes the schema validator" $DITHERLAB validate $T/cap.h5
check "captured run: same samples as synth" $CMP $T/ref.h5 $T/cap.h5 --ignore-start
check "capture's --log imports" $DITHERLAB acquire -q --from $T/cap.log --channels $TAB -o $T/caplog.h5
check "capture's --log: the same run, start time included" $CMP $T/cap.h5 $T/caplog.h5

# the witness: candump saw every frame, none dropped, and the same frames
# with the same kernel time stamps as capture's log (ns there, us here; FD
# flags ##5 from old candump on this kernel = BRS + FDF, capture writes ##1)
got=$(grep -c '^(' $T/bus.log)
[ "$got" = "$n" ] && ok "candump recorded all $n frames" || not_ok "candump recorded $got of $n frames"
[ "$(grep -c DROPCOUNT $T/bus.log)" = 0 ] && ok "candump: no drops" || not_ok "candump: $(grep -m1 DROPCOUNT $T/bus.log)"
norm() { sed -E 's/^\(([0-9]+\.[0-9]{6})[0-9]*\)/(\1)/; s/##4/##0/; s/##5/##1/; s/##6/##2/; s/##7/##3/' "$1"; }
norm $T/cap.log >$T/cap.n
norm $T/bus.log >$T/bus.n
if cmp -s $T/cap.n $T/bus.n; then
	ok "capture's log = candump's log: $n frames, time stamps to the us"
else
	not_ok "capture's log and candump's log differ"
	diff $T/cap.n $T/bus.n | head -6 | sed 's/^/# /'
fi
check "candump's log imports" $DITHERLAB acquire -q --from $T/bus.log --channels $TAB -o $T/bus.h5
check "candump's capture: same samples as ditherlab's" $CMP $T/cap.h5 $T/bus.h5 --ignore-start
# start = first block's stamp - 6 samples; candump's stamps are truncated
# to the us and a us log's start is rounded to the us: within 1.5 us
d=$($PYTHON -c 'import sys, h5py
a, b = (int(h5py.File(f, "r")["run"].attrs["start_time_unix_ns"]) for f in sys.argv[1:])
print(a - b)' $T/cap.h5 $T/bus.h5)
[ "${d#-}" -le 1500 ] 2>/dev/null && ok "start times agree ($d ns apart)" || not_ok "start times $d ns apart (want <= 1500)"
done_testing
