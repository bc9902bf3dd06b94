#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# slurm-cluster.sh - a throw-away single-node Slurm cluster for the tests,
# from Debian's munge, slurmctld, slurmd and slurm-client.
#
# The campaign's --slurm path has to be tested on a real Slurm, not on a
# stand-in for sbatch: the array indices, the afterok dependency and the
# environment a job sees are Slurm's behaviour, and only Slurm shows them.
# Everything the cluster needs lives in one state directory: a munge key
# generated for this cluster only, its own munged socket, slurm.conf,
# StateSaveLocation, SlurmdSpoolDir, logs and the daemons' PIDs.  Nothing
# under /etc or /run is touched, no systemd is needed (the daemons run in
# the foreground as our own children, so the PIDs we record are exactly
# theirs), and the ports are free ones picked at start, so two test runs
# on one machine (a worktree each) get two independent clusters.
#
#   slurm-cluster.sh start DIR [CONF-LINE...]
#                                 DIR must not exist; prints the line
#                                 "export SLURM_CONF=DIR/slurm.conf" on
#                                 success (exit 0).  Exit 77 with one
#                                 line "skip: WHY" where slurmd cannot run
#                                 here (not root; cgroups or privileges a
#                                 container withholds); any other failure
#                                 exits 1 with the reason and the logs.
#                                 CONF-LINEs ("MaxArraySize=3") are added
#                                 to slurm.conf, for a site's limits.
#   slurm-cluster.sh wait DIR SECONDS JOBID...
#                                 waits until the jobs left the queue, then
#                                 prints "JOBID STATE EXITCODE" per job (per
#                                 array element); exit 1 on the time limit.
#   slurm-cluster.sh stop DIR     cancels the cluster's jobs, ends exactly
#                                 the daemons start started (checked by PID
#                                 and program name) and removes DIR.
#
# The node is this host under its real short hostname with the CPUs and
# memory `slurmd -C` measures, in a partition "dltest".  Process tracking
# is proctrack/linuxproc and task/none, so neither cgroups nor a systemd
# scope are needed; there is no accounting (sacct does not work), which
# is why `wait` reads the states from slurmctld (kept for MinJobAge).
set -u

die() { echo "slurm-cluster: $*" >&2; exit 1; }
skip() { echo "skip: $*"; exit 77; }

# dump_logs DIR: the daemons' own words, for a failure message
dump_logs() {
	for f in "$1"/log/*; do
		[ -s "$f" ] || continue
		echo "--- $f" >&2
		grep -vE 'pmix|mpi/|MPI: ' "$f" | tail -15 >&2
	done
}

# free_ports N: N TCP ports nothing listens on now (the kernel picks them)
free_ports() {
	/usr/bin/python3 - "$1" <<'PY'
import socket, sys
socks = [socket.socket() for _ in range(int(sys.argv[1]))]
for s in socks:
    s.bind(("", 0))
print(" ".join(str(s.getsockname()[1]) for s in socks))
PY
}

# alive PID NAME: PID is a live process running program NAME (guards
# against killing a recycled PID)
alive() {
	[ -r "/proc/$1/cmdline" ] || return 1
	case $(tr '\0' ' ' <"/proc/$1/cmdline") in
	*"$2"*) ;;
	*) return 1 ;;
	esac
	# a zombie has ended: it is only waiting for its parent to reap it
	[ "$(awk '/^State:/ {print $2}' "/proc/$1/status" 2>/dev/null)" != Z ]
}

# start_daemon DIR NAME CMD...: runs CMD in the background with its output
# in DIR/log/NAME.out and records its PID in DIR/pids
start_daemon() {
	d=$1 name=$2
	shift 2
	setsid "$@" </dev/null >"$d/log/$name.out" 2>&1 &
	echo "$name $!" >>"$d/pids"
}

dead() { ! alive "$@"; }

pid_of() { awk -v n="$2" '$1 == n {print $2}' "$1/pids"; }

# poll SECONDS CMD...: retries CMD every 0.2 s until it succeeds or the
# time is up (status 1)
poll() {
	end=$(($(date +%s) + $1))
	shift
	until "$@" >/dev/null 2>&1; do
		[ "$(date +%s)" -ge "$end" ] && return 1
		sleep 0.2
	done
}

munge_ok() { munge -S "$1/munge/munge.sock" -n | unmunge -S "$1/munge/munge.sock"; }
node_idle() { [ "$(sinfo -h -N -o %t 2>/dev/null)" = idle ]; }

cmd_start() {
	d=$1
	shift
	[ -e "$d" ] && die "$d exists: start makes a fresh state directory"
	[ "$(id -u)" = 0 ] || skip "slurmd must run as root to start jobs as their users, and we are uid $(id -u)"
	for p in /usr/sbin/munged /usr/sbin/slurmctld /usr/sbin/slurmd sbatch sinfo squeue scontrol munge; do
		command -v "$p" >/dev/null || die "$p is missing: scripts/install-deps test installs munge, slurmctld, slurmd and slurm-client"
	done
	mkdir -p "$d" || die "cannot create $d"
	d=$(cd "$d" && pwd)
	mkdir -p "$d/munge" "$d/sock" "$d/state" "$d/spool" "$d/log"
	# munged insists its key is private and its socket directory open
	chmod 700 "$d/munge"
	chmod 755 "$d" "$d/sock"
	: >"$d/pids"
	head -c 1024 /dev/urandom >"$d/munge/munge.key" && chmod 400 "$d/munge/munge.key" ||
		die "cannot write the munge key in $d/munge"

	# munged as root needs --force (the Debian service runs it as "munge";
	# here the key and socket are ours alone, so root is no wider)
	start_daemon "$d" munged /usr/sbin/munged --foreground --force \
		--key-file="$d/munge/munge.key" --socket="$d/sock/munge.sock" \
		--pid-file="$d/munge/munged.pid" --log-file="$d/log/munged.log" \
		--seed-file="$d/munge/munged.seed"
	ln -s ../sock/munge.sock "$d/munge/munge.sock"
	if ! poll 10 munge_ok "$d"; then
		dump_logs "$d"
		cmd_stop "$d" 2>/dev/null
		die "munged did not answer on its socket within 10 s"
	fi

	host=$(hostname -s)
	# the node as slurmd measures it: a RealMemory above the real one
	# would put the node in INVAL state
	node=$(/usr/sbin/slurmd -C 2>/dev/null | grep -m1 '^NodeName=')
	[ -n "$node" ] || { cmd_stop "$d"; die "slurmd -C did not describe this node"; }
	read -r pctl pd <<<"$(free_ports 2)"
	cat >"$d/slurm.conf" <<EOF
# a single-node test cluster made by tests/campaign/slurm-cluster.sh
ClusterName=dltest
SlurmctldHost=$host
SlurmctldPort=$pctl
SlurmdPort=$pd
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$d/sock/munge.sock
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
MailProg=/bin/true
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
SlurmctldPidFile=$d/state/slurmctld.pid
SlurmdPidFile=$d/spool/slurmd.pid
ReturnToService=2
# finished jobs stay visible to scontrol for 10 minutes (there is no sacct)
MinJobAge=600
# a test cluster schedules at once: no 3 s batch delay, no 2 s between
# scheduler passes (the defaults suit a busy cluster, not a 1-minute test)
SchedulerParameters=batch_sched_delay=0,sched_min_interval=100000
$node State=UNKNOWN
PartitionName=dltest Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
	for line in "$@"; do echo "$line" >>"$d/slurm.conf"; done
	export SLURM_CONF=$d/slurm.conf
	start_daemon "$d" slurmctld /usr/sbin/slurmctld -D -f "$SLURM_CONF"
	if ! poll 20 scontrol ping; then
		dump_logs "$d"
		cmd_stop "$d" 2>/dev/null
		die "slurmctld did not answer within 20 s"
	fi
	start_daemon "$d" slurmd /usr/sbin/slurmd -D -f "$SLURM_CONF"
	if ! poll 30 node_idle; then
		why=""
		if ! alive "$(pid_of "$d" slurmd)" slurmd; then
			why=$(grep -hE 'fatal|error' "$d/log/slurmd.log" "$d/log/slurmd.out" 2>/dev/null |
				grep -vE 'pmix|mpi/|MPI: ' | head -1)
		fi
		case $why in
		*cgroup* | *ermission* | *"not permitted"* | *namespace* | *capabilit*)
			cmd_stop "$d" 2>/dev/null
			skip "slurmd cannot start here: $why"
			;;
		esac
		state=$(sinfo -h -N -o %t 2>&1)
		dump_logs "$d"
		cmd_stop "$d" 2>/dev/null
		die "the node did not become idle within 30 s (sinfo: ${state:-nothing}${why:+; slurmd: $why})"
	fi
	echo "export SLURM_CONF=$d/slurm.conf"
}

cmd_wait() {
	d=$1 secs=$2
	shift 2
	export SLURM_CONF=$d/slurm.conf
	ids=$(echo "$@" | tr ' ' ,)
	end=$(($(date +%s) + secs))
	while [ -n "$(squeue -h -j "$ids" -o %i 2>/dev/null)" ]; do
		if [ "$(date +%s)" -ge "$end" ]; then
			echo "slurm-cluster: jobs $ids still queued after $secs s:" >&2
			squeue -j "$ids" >&2
			return 1
		fi
		sleep 0.5
	done
	# one line per job (per array element): id, state, exit code
	for j in "$@"; do
		scontrol -o show job "$j" | tr ' ' '\n' |
			awk -F= '$1 == "JobId" {id = $2} $1 == "ArrayJobId" {aj = $2}
				$1 == "ArrayTaskId" {at = $2}
				$1 == "JobState" {st = $2}
				$1 == "ExitCode" {ec = $2; print (at != "" ? aj "_" at : id), st, ec; id = aj = at = st = ""}'
	done
}

cmd_stop() {
	d=$1
	[ -f "$d/pids" ] || { [ -d "$d" ] && rm -rf "$d"; return 0; }
	export SLURM_CONF=$d/slurm.conf
	# the jobs first, while slurmd can still end their steps
	if [ -f "$SLURM_CONF" ] && scontrol ping >/dev/null 2>&1; then
		scancel --quiet --user="$(id -un)" 2>/dev/null
		poll 10 test -z "$(squeue -h -o %i 2>/dev/null)"
	fi
	# then the daemons, newest first: slurmd, slurmctld, munged
	for name in slurmd slurmctld munged; do
		pid=$(pid_of "$d" "$name")
		[ -n "$pid" ] && alive "$pid" "$name" && kill "$pid"
	done
	for name in slurmd slurmctld munged; do
		pid=$(pid_of "$d" "$name")
		[ -n "$pid" ] || continue
		if ! poll 10 dead "$pid" "$name"; then
			alive "$pid" "$name" && kill -9 "$pid"
			echo "slurm-cluster: $name ($pid) ignored SIGTERM for 10 s, killed" >&2
		fi
	done
	rm -rf "$d"
}

case ${1:-} in
start) [ $# -ge 2 ] || die "usage: slurm-cluster.sh start DIR [CONF-LINE...]"; shift; cmd_start "$@" ;;
wait) [ $# -ge 4 ] || die "usage: slurm-cluster.sh wait DIR SECONDS JOBID..."; shift; cmd_wait "$@" ;;
stop) [ $# = 2 ] || die "usage: slurm-cluster.sh stop DIR"; cmd_stop "$2" ;;
*) die "usage: slurm-cluster.sh start|wait|stop DIR ..." ;;
esac
