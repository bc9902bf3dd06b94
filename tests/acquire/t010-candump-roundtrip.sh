#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t010-candump-roundtrip.sh - synth -> candump log -> import gives the same
# run, sample for sample, as synth -> run file; and so does the same log
# after passing through independent tools: python-can's candump reader and
# writer, can-utils log2asc/asc2log and canplayer (when the kernel has
# AF_CAN), plus the syntax variants other can-utils versions write (FD
# flags ##5, CRLF, padded interface names, 9-digit time stamps).
. "$(dirname "$0")/../lib.sh"
TAB=$SRC/testdata/paper-imu.channels
CMP="$PYTHON $SRC/tests/acquire/runcmp.py"
# frame-aligned gap on point 3 (1.5 s + 0.75 s = 3072 + 1536 samples) and a
# gyro gap; 6 s = 2048 blocks of 6 samples
check "synth run file and candump log" \
	$DITHERLAB synth -q --channels $TAB --duration 6 --seed 7 \
	--tone all:490:0.3 --tone 2y:570.37:0.6 --noise 0.05 \
	--gap 3:1.5:0.75 --gap g2:2:1 -o $T/ref.h5 --candump $T/syn.log
check "import of our log" $DITHERLAB acquire -q --from $T/syn.log --channels $TAB -o $T/imp.h5
check "same run as synth wrote" $CMP $T/ref.h5 $T/imp.h5
check "imported run passes the schema validator" $DITHERLAB validate $T/imp.h5

# python-can: CanutilsLogReader -> CanutilsLogWriter
cat >$T/pc.py <<'PY'
import sys, can
w = can.CanutilsLogWriter(sys.argv[2])
n = 0
for m in can.CanutilsLogReader(sys.argv[1]):
    w.on_message_received(m)
    n += 1
w.stop()
print(n)
PY
check "python-can rewrites the log" $PYTHON $T/pc.py $T/syn.log $T/pc.log
check "python-can's log imports" $DITHERLAB acquire -q --from $T/pc.log --channels $TAB -o $T/pc.h5
check "python-can round trip: same run" $CMP $T/ref.h5 $T/pc.h5

# python-can reading our log sees exactly our frames (count and payloads)
cat >$T/pcheck.py <<'PY'
import sys, can
n = fd = 0
for m in can.CanutilsLogReader(sys.argv[1]):
    n += 1
    fd += m.is_fd and len(m.data) == 64 and m.bitrate_switch
print(n, fd)
PY
want=$(grep -c '#' $T/syn.log)
wantfd=$(grep -c '##' $T/syn.log)
got=$($PYTHON $T/pcheck.py $T/syn.log)
[ "$got" = "$want $wantfd" ] && ok "python-can reads $want frames ($wantfd FD, BRS)" || not_ok "python-can reads '$got', want '$want $wantfd'"

# can-utils log2asc / asc2log (asc2log re-bases time stamps: compare data)
check "log2asc" log2asc -I $T/syn.log -O $T/x.asc can0
check "asc2log" asc2log -I $T/x.asc -O $T/back.log
check "asc round trip imports" $DITHERLAB acquire -q --from $T/back.log --channels $TAB -o $T/asc.h5
check "asc round trip: same data" $CMP $T/ref.h5 $T/asc.h5 --ignore-start

# canplayer needs an AF_CAN socket even for stdout=; skip where there is none
# (probe without -n: can-utils 2020.11 canplayer has no -n and would
# always fail the probe)
if canplayer -t -I /dev/null stdout=can0 >/dev/null 2>&1; then
	check "canplayer replays" sh -c "canplayer -t -I $T/syn.log stdout=can0 >$T/cp.out"
	sed -E 's/^\(([0-9.]+)\) +stdout /(\1) can0 /' $T/cp.out >$T/cp.log
	check "canplayer output imports" $DITHERLAB acquire -q --from $T/cp.log --channels $TAB -o $T/cp.h5
	check "canplayer round trip: same data" $CMP $T/ref.h5 $T/cp.h5 --ignore-start
else
	ok "canplayer round trip # SKIP no AF_CAN socket in this kernel (canplayer opens one even for stdout=); t016 runs it in a VM"
fi

# syntax of other writers: new can-utils FD flags, CRLF, padded names
# next to a second interface, 9-digit time stamps
sed -E 's/##1/##5/' $T/syn.log >$T/v1.log
sed -E 's/$/\r/' $T/syn.log >$T/v2.log
sed -E 's/ can0 /    can0 /; 1i (1798761600.000001) vcan10 7FF#00' $T/syn.log >$T/v3.log
sed -E 's/^\(([0-9]+)\.([0-9]{6})\)/(\1.\2000)/' $T/syn.log >$T/v4.log
for v in 1 2 3 4; do
	$DITHERLAB acquire -q --from $T/v$v.log --channels $TAB -o $T/v$v.h5 2>/dev/null
	check "variant $v imports identically" $CMP $T/ref.h5 $T/v$v.h5
done
done_testing
