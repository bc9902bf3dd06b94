#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The single-node Slurm harness (tests/campaign/slurm-cluster.sh) that
# `campaign --slurm`'s test runs on, proved on its own: the node is this
# host as the kernel describes it, a job array runs every index with the
# submitter's environment, an afterok job runs only after all of it and is
# cancelled when an element fails (what `campaign --slurm` relies on for
# its --finish job), two clusters on one machine are independent, stop
# ends exactly the daemons start started, and where slurmd cannot run the
# harness says why instead of passing silently.
. "$(dirname "$0")/../lib.sh"

slurm_up
H=$SLURM_HARNESS

# the node: this host's short name, its CPUs, its memory (within 2 %)
read -r node cpus mem state <<<"$(sinfo -h -N -o '%N %c %m %t')"
mt=$(awk '/^MemTotal:/ {print int($2 / 1024)}' /proc/meminfo)
if [ "$node" = "$(hostname -s)" ] && [ "$cpus" = "$(getconf _NPROCESSORS_ONLN)" ] &&
	[ "$state" = idle ] && [ $((mem * 100)) -ge $((mt * 98)) ] && [ "$mem" -le "$mt" ]; then
	ok "node $node: $cpus CPUs, $mem MB, idle"
else
	not_ok "node: sinfo says '$node $cpus $mem $state', host $(hostname -s) $(getconf _NPROCESSORS_ONLN) CPUs $mt MB"
fi
if grep -q "^StateSaveLocation=$SLURM_DIR/state$" "$SLURM_CONF" &&
	grep -q "^SlurmdSpoolDir=$SLURM_DIR/spool$" "$SLURM_CONF" &&
	grep -q '^ProctrackType=proctrack/linuxproc$' "$SLURM_CONF" &&
	grep -q '^TaskPlugin=task/none$' "$SLURM_CONF"; then
	ok "state, spool and logs in the temporary directory; linuxproc, task/none"
else not_ok "slurm.conf"; sed 's/^/# /' "$SLURM_CONF"; fi

# an array of 4 and a job that depends on all of it
W=$T/work
mkdir -p "$W"
export DL_PROBE=probe-$$
cat >"$W/element.sh" <<'EOF'
#!/bin/sh
echo "$SLURM_ARRAY_TASK_ID $SLURM_ARRAY_JOB_ID $DL_PROBE" >"out.$SLURM_ARRAY_TASK_ID"
sleep 1
EOF
J=$(sbatch --parsable --array=0-3 -D "$W" -o "$W/slurm-%A_%a.out" "$W/element.sh")
K=$(sbatch --parsable --kill-on-invalid-dep=yes --dependency=afterok:"$J" -D "$W" -o "$W/dep.out" \
	--wrap 'cat out.0 out.1 out.2 out.3 >all')
if [ -n "$J" ] && [ -n "$K" ]; then ok "sbatch: array $J, dependent $K"; else not_ok "sbatch: '$J' '$K'"; fi
if bash "$H" wait "$SLURM_DIR" 90 "$J" "$K" >"$T/states"; then ok "array and dependent left the queue"; else
	not_ok "jobs still queued after 90 s"; fi
want=$(printf '%s COMPLETED 0:0\n' "${J}_0" "${J}_1" "${J}_2" "${J}_3" "$K" | sort)
if [ "$(sort "$T/states")" = "$want" ]; then ok "4 elements and the dependent COMPLETED, exit 0"; else
	not_ok "job states"; sed 's/^/# /' "$T/states"; fi
want=$(for i in 0 1 2 3; do echo "$i $J $DL_PROBE"; done)
if [ "$(cat "$W/all" 2>/dev/null)" = "$want" ]; then ok "each index ran once, with the submitter's environment"; else
	not_ok "array outputs"; sed 's/^/# /' "$W"/all "$W"/*.out 2>&1 | head; fi
# the dependent started no earlier than the last element ended (whole
# seconds, as slurmctld keeps them)
tsec() { date -d "$1" +%s; }
last=0
for i in 0 1 2 3; do
	e=$(tsec "$(scontrol -o show job "${J}_$i" | grep -o 'EndTime=[^ ]*' | cut -d= -f2)")
	[ "$e" -gt "$last" ] && last=$e
done
s=$(tsec "$(scontrol -o show job "$K" | grep -o 'StartTime=[^ ]*' | cut -d= -f2)")
if [ "$s" -ge "$last" ]; then ok "afterok: dependent started at or after the last element's end"; else
	not_ok "dependent started $s before the array ended $last"; fi

# an element that fails: the afterok job never runs and is cancelled
J2=$(sbatch --parsable --array=0-2 -D "$W" -o /dev/null --wrap 'exit $((SLURM_ARRAY_TASK_ID == 1))')
K2=$(sbatch --parsable --kill-on-invalid-dep=yes --dependency=afterok:"$J2" -D "$W" -o /dev/null --wrap 'touch ran')
bash "$H" wait "$SLURM_DIR" 90 "$J2" "$K2" >"$T/states2"
if grep -qx "${J2}_1 FAILED 1:0" "$T/states2" && grep -qx "$K2 CANCELLED 0:0" "$T/states2" &&
	[ ! -e "$W/ran" ] && scontrol show job "$K2" | grep -q DependencyNeverSatisfied; then
	ok "a failed element: the afterok job is cancelled, never run"
else not_ok "failed element"; sed 's/^/# /' "$T/states2"; fi

# a second cluster beside the first; stopping it leaves the first alone
D2=$T/slurm2
if out2=$(bash "$H" start "$D2" 2>"$T/s2.err"); then ok "a second cluster on the same host"; else
	not_ok "second cluster"; sed 's/^/# /' "$T/s2.err" | head; fi
pids2=$(awk '{print $2}' "$D2/pids" 2>/dev/null)
pids1=$(awk '{print $2}' "$SLURM_DIR/pids")
bash "$H" stop "$D2"
gone=1
for p in $pids2; do [ -d "/proc/$p" ] && [ "$(awk '/^State:/ {print $2}' /proc/$p/status)" != Z ] && gone=0; done
alive=1
for p in $pids1; do [ -d "/proc/$p" ] || alive=0; done
if [ -n "$pids2" ] && [ $gone = 1 ] && [ ! -e "$D2" ]; then ok "stop: its 3 daemons ended, its state removed"; else
	not_ok "stop left $pids2 or $D2"; fi
if [ $alive = 1 ] && [ "$(sinfo -h -N -o %t)" = idle ]; then ok "the other cluster's daemons untouched, node idle"; else
	not_ok "stopping one cluster touched the other"; fi

# where slurmd cannot run (here: not root) the harness skips and says why
st=0
msg=$(setpriv --reuid=65534 --regid=65534 --clear-groups bash "$H" start "$T/nobody" 2>&1) || st=$?
if [ $st = 77 ] && echo "$msg" | grep -Eq '^skip: slurmd must run as root.*uid 65534'; then
	ok "not root: exit 77, '$msg'"
else not_ok "non-root start: status $st, '$msg'"; fi

done_testing
