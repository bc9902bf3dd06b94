#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t016-canplayer.sh - the same synthetic log played through can-utils'
# canplayer imports identically: (a) `canplayer stdout=can0` replay, and
# (b) a real bus pass, canplayer sending on vcan0 while candump records it.
# canplayer opens an AF_CAN socket even for stdout=, and the host kernel
# may have none, so both run inside a qemu VM with Debian's stock kernel
# and a vcan0 (scripts/vcan-vm); the logs come back through the shared
# scratch directory and are imported and compared on the host with the
# binary under test (under `make SAN=1 test` that is the ASan build; the VM
# itself runs only can-utils).  A VM that cannot be prepared (no qemu, no
# kernel package from the Debian archive) is a failure, not a skip.
. "$(dirname "$0")/../lib.sh"
TAB=$SRC/testdata/paper-imu.channels
CMP="$PYTHON $SRC/tests/acquire/runcmp.py"
# the kernel cache is shared by the normal and the SAN build

# 3 s at 2048 S/s (1024 whole blocks of 6 samples: synth does not send a
# partial last block), a frame-aligned gap on point 3, a missing RLG second
check "synth run file and candump log" \
	$DITHERLAB synth -q --channels $TAB --duration 3 --seed 16 \
	--tone all:490:0.3 --tone 5z:611.5:0.4 --noise 0.05 \
	--gap 3:1.5:0.75 --gap g2:1:1 -o $T/ref.h5 --candump $T/syn.log
n=$(grep -c '^(' $T/syn.log)

# runs in the VM, in $T; prints "vm-ok WHAT" / "vm-fail WHAT" lines
cat >$T/vm.sh <<'EOF'
. ./vmsteps.sh
n=$(grep -c '^(' syn.log)
# (a) stdout= hook: prints the lines logged on can0 instead of sending
canplayer -t -g 0 -I syn.log stdout=can0 >cp.log
res $? "canplayer -t -I syn.log stdout=can0"
# (b) the bus: candump (drop monitor, 16 MiB receive buffer, stops after
# n frames or 10 s of silence) records what canplayer sends on vcan0
candump -L -d -r 16777216 -n "$n" -T 10000 vcan0 >bus.log 2>candump.err &
pid=$!
wait_bound 1 candump
canplayer -t -g 0 -I syn.log vcan0=can0
res $? "canplayer -t -g 0 -I syn.log vcan0=can0"
wait $pid
res $? "candump -L -d -n $n vcan0"
cat candump.err
EOF
vm_run 3 --with canplayer --with candump --timeout 100 $T/vm.sh

# (a) canplayer's replay: same lines, same run (time stamps kept with -t)
check "stdout replay imports" $DITHERLAB acquire -q --from $T/cp.log --channels $TAB -o $T/cp.h5
check "stdout replay: same run" $CMP $T/ref.h5 $T/cp.h5

# (b) the bus pass: every frame went through the kernel (interface vcan0,
# FD flags as this kernel reports them, new time stamps), none dropped
got=$(grep -c '^(' $T/bus.log)
[ "$got" = "$n" ] && ok "candump recorded all $n frames" || not_ok "candump recorded $got of $n frames"
drops=$(grep -c DROPCOUNT $T/bus.log)
[ "$drops" = 0 ] && ok "no DROPCOUNT lines" || not_ok "$drops DROPCOUNT lines: $(grep -m1 DROPCOUNT $T/bus.log)"
onbus=$(grep -c '^([0-9.]*) vcan0 ' $T/bus.log)
[ "$onbus" = "$n" ] && ok "frames logged on vcan0" || not_ok "$onbus of $n frames logged on vcan0"
if awk '{ t = substr($1, 2, length($1) - 2) + 0; if (t < p) exit 1; p = t }' $T/bus.log; then
	ok "bus time stamps never go back"
else
	not_ok "bus time stamps go back"
fi
cmp -s $T/syn.log $T/bus.log && not_ok "bus log is a byte copy of the input (not from the bus)" || ok "bus log is candump's, not a copy"
# interface names do not matter: frames are decoded by ID
check "bus capture imports (interface vcan0)" $DITHERLAB acquire -q --from $T/bus.log --channels $TAB -o $T/bus.h5
check "bus capture: same samples (start time is the VM's clock)" $CMP $T/ref.h5 $T/bus.h5 --ignore-start
done_testing
