#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t019-capture-service.sh - scripts/ditherlab-capture@.service: its
# sandbox figure (`systemd-analyze security`, offline, on this host) is
# at most 3.0 and is the one the README states; and the unit still
# captures.  The qemu VM of scripts/vcan-vm has no systemd, so its
# ExecStart line (read from the unit, %i = vcan0) runs there under the
# unit's User/Group (numeric ids), UMask, NoNewPrivileges and capability
# sets (ambient, inheritable, bounding: CAP_NET_ADMIN only) with
# util-linux setpriv.  Checked: it records canplayer's frames into the
# run directory, the run equals the synthetic one, the files are owned by
# the service user with mode 0640, the process ran with uid 999, no
# capability but CAP_NET_ADMIN and no_new_privs, and it ends cleanly on
# the unit's KillSignal (SIGINT).  Not exercised (systemd applies them):
# the mount namespace (ProtectSystem, PrivateTmp, ProtectHome...), the
# seccomp filters (SystemCallFilter, RestrictAddressFamilies) and IP
# accounting (IPAddressDeny).
. "$(dirname "$0")/../lib.sh"
UNIT=$SRC/scripts/ditherlab-capture@.service
TAB=$SRC/testdata/paper-imu.channels
CMP="$PYTHON $SRC/tests/acquire/runcmp.py"

# --- the figure ---
cp "$UNIT" "$T/ditherlab-capture@can0.service"
systemd-analyze security --offline=true "$T/ditherlab-capture@can0.service" >"$T/sec.out" 2>&1
fig=$(sed -n 's/.*Overall exposure level for ditherlab-capture@can0.service: \([0-9.]*\) .*/\1/p' "$T/sec.out")
if [ -n "$fig" ] && awk -v f="$fig" 'BEGIN { exit !(f <= 3.0) }'; then
	ok "systemd-analyze security: $fig (at most 3.0)"; else
	not_ok "systemd-analyze security: '$fig' (want <= 3.0)"; tail -3 "$T/sec.out" | sed 's/^/# /'; fi
grep -q "ditherlab-capture@can0.service\` rates it $fig OK" "$UNIT" &&
	ok "the unit's comment states $fig" || not_ok "the unit's comment does not state $fig"
grep -q "ditherlab-capture@can0.service\` rates it $fig OK" "$SRC/README.md" &&
	ok "the README states $fig" || not_ok "the README does not state $fig"
# every exposure that remains is explained in the unit's comment
for k in $(grep '^✗' "$T/sec.out" | awk '{print $2}' | sed 's/=.*//; s,/.*,,' | sort -u); do
	grep -q "^#.*$k=" "$UNIT" && ok "exposure $k explained" || not_ok "exposure $k not explained in the unit"
done

# --- the unit's settings, as systemd would read them ---
key() { sed -n "s/^$1=//p" "$UNIT" | tail -1; }
[ "$(key User)" = ditherlab ] && ok "User=ditherlab" || not_ok "User=$(key User)"
[ "$(key CapabilityBoundingSet)" = CAP_NET_ADMIN ] && [ "$(key AmbientCapabilities)" = CAP_NET_ADMIN ] &&
	ok "capabilities: CAP_NET_ADMIN only" || not_ok "capabilities: $(key AmbientCapabilities) / $(key CapabilityBoundingSet)"
[ "$(key NoNewPrivileges)" = yes ] && ok "NoNewPrivileges=yes" || not_ok "NoNewPrivileges=$(key NoNewPrivileges)"
umask_=$(key UMask)
# ExecStart as systemd runs it for instance vcan0: %i expanded, %% -> %
exec_start=$(key ExecStart | sed 's/%i/vcan0/g; s/%%/%/g')
printf '%s\n' "$exec_start" | grep -q '^/bin/sh -c ' || not_ok "ExecStart is not /bin/sh -c: $exec_start"
printf 'CHANNELS=/etc/ditherlab/imu.channels\nARGS=--label service --reorder-rows 4096\n' >"$T/capture-vcan0.env"
cp "$TAB" "$T/imu.channels"
# the command in the VM: the installed path is the binary under test
printf '%s\n' "${exec_start#/bin/sh -c }" | sed "s|^'||; s|'\$||; s|/usr/local/bin/ditherlab|$DITHERLAB|" >"$T/exec.sh"

check "synth run file and candump log" \
	$DITHERLAB synth -q --channels $TAB --duration 3 --seed 19 --tone all:490:0.3 \
	--noise 0.05 -o $T/ref.h5 --candump $T/syn.log
n=$(grep -c '^(' $T/syn.log)

cat >$T/vm.sh <<'EOF'
D=$1 umask_=$2 setpriv=$3   # util-linux's, not busybox's applet
. ./vmsteps.sh
mkdir -p /var/lib/ditherlab/runs /etc/ditherlab
cp imu.channels /etc/ditherlab/   # the share ($T) is root's, mode 0700
chown 999:999 /var/lib/ditherlab/runs
chmod 0750 /var/lib/ditherlab/runs
# EnvironmentFile=, then ExecStart under User/Group/UMask/caps/NoNewPrivileges
set -a; . ./capture-vcan0.env; set +a
( umask "$umask_"; exec "$setpriv" --reuid=999 --regid=999 --clear-groups --no-new-privs \
	--inh-caps=-all,+net_admin --ambient-caps=-all,+net_admin --bounding-set=-all,+net_admin \
	/bin/sh -c "$(cat exec.sh)" ) >service.out 2>&1 &
svc=$!
wait_bound 1 "the service's capture"
# setpriv and sh exec: $svc is the capture process now
grep -E '^(Name|Uid|Gid|CapInh|CapPrm|CapEff|CapBnd|CapAmb|NoNewPrivs)' /proc/$svc/status >proc.status
# at the log's own pace, as a DAQ sends (3 s), so the capture keeps up
# however loaded the host is; then a moment to drain the socket
canplayer -I syn.log vcan0=can0
res $? "canplayer sent the log"
sleep 2
kill -INT $svc
wait $svc
res $? "the service's capture ended cleanly on SIGINT (KillSignal)"
ls -ln /var/lib/ditherlab/runs >runs.ls
cp /var/lib/ditherlab/runs/vcan0-*.h5 cap.h5 && cp /var/lib/ditherlab/runs/vcan0-*.log cap.log
res $? "run file and log copied out"
EOF
vm_run 3 --with $DITHERLAB --with canplayer --with setpriv --timeout 150 \
	$T/vm.sh $DITHERLAB "$umask_" "$(command -v setpriv)"
grep -q '^vm-fail' $T/vm.out && sed 's/^/# /' $T/service.out | head -5

# what the process was allowed (from /proc/PID/status in the VM)
st() { awk -v k="$1:" '$1 == k { print $2 }' "$T/proc.status"; }
[ "$(st Uid)" = "999" ] && [ "$(st Gid)" = "999" ] && ok "ran as uid/gid 999" ||
	not_ok "ran as uid $(st Uid) gid $(st Gid)"
cap_net_admin=0000000000001000
[ "$(st CapEff)" = $cap_net_admin ] && [ "$(st CapAmb)" = $cap_net_admin ] &&
	[ "$(st CapBnd)" = $cap_net_admin ] && ok "capabilities: CAP_NET_ADMIN only (effective, ambient, bounding)" ||
	not_ok "capabilities: $(tr '\n' ' ' <"$T/proc.status")"
[ "$(st NoNewPrivs)" = 1 ] && ok "no_new_privs set" || not_ok "NoNewPrivs $(st NoNewPrivs)"
# the files: the service user's, group-readable only (UMask=0027)
if [ "$(grep -c ' 999 *999 ' "$T/runs.ls")" = 2 ] && [ "$(grep -c '^-rw-r----- ' "$T/runs.ls")" = 2 ]; then
	ok "run file and log: owner 999, mode 0640"; else
	not_ok "files in the run directory:"; sed 's/^/# /' "$T/runs.ls"; fi
check "the service's run passes the validator" $DITHERLAB validate $T/cap.h5
check "the service's run: the synthetic samples" $CMP $T/ref.h5 $T/cap.h5 --ignore-start
got=$(grep -c '^(' $T/cap.log)
[ "$got" = "$n" ] && ok "its raw log holds all $n frames" || not_ok "its raw log holds $got of $n frames"
done_testing
