# SPDX-License-Identifier: GPL-3.0-or-later
# lib.sh - helpers for the shell tests tests/<module>/t*.sh.
#
# A shell test is a script of checks; each `check NAME CMD...` or
# `ok NAME` / `not_ok NAME` prints one TAP line that tests/run counts.
# $DITHERLAB is the program under test, $PYTHON the Debian python3 (with
# h5py, scipy, python-can), $T a scratch directory removed at exit,
# $SRC the source tree.

set -u
: "${DITHERLAB:?}"
: "${PYTHON:=/usr/bin/python3}"
SRC=$(cd "$(dirname "$0")/../.." && pwd)
T=$(mktemp -d /tmp/dlsh-XXXXXX)
trap 'rm -rf "$T"' EXIT
_n=0
_failed=0

ok() { _n=$((_n + 1)); echo "ok $_n - $1"; }
not_ok() { _n=$((_n + 1)); _failed=1; echo "not ok $_n - $1"; }

# check NAME CMD... : passes when CMD exits 0; shows its output if not.
check() {
	name=$1; shift
	if "$@" >"$T/.out" 2>&1; then ok "$name"; else
		not_ok "$name"; sed 's/^/# /' "$T/.out" | head -20; fi
}

# check_fails NAME STATUS PATTERN CMD... : CMD must exit with STATUS and
# print a line matching PATTERN (grep -E) on stderr.
check_fails() {
	name=$1; want=$2; pat=$3; shift 3
	"$@" >"$T/.out" 2>"$T/.err"
	st=$?
	if [ "$st" = "$want" ] && grep -Eq -- "$pat" "$T/.err"; then ok "$name"; else
		not_ok "$name"; echo "# exit $st (wanted $want), stderr:"; sed 's/^/# /' "$T/.err" | head -10; fi
}

# check_warns NAME PATTERN CMD... : CMD must exit 0 and print a line
# matching PATTERN (grep -E) on stderr (a warning).
check_warns() {
	name=$1; pat=$2; shift 2
	check_fails "$name" 0 "$pat" "$@"
}

# vm_run STEPS ARGS... : runs scripts/vcan-vm --share $T ARGS (a SocketCAN
# VM; its script sources ./vmsteps.sh, copied into $T here, and prints
# "vm-ok WHAT" / "vm-fail WHAT" lines) with output in
# $T/vm.out and $T/vm.err; each such line becomes a TAP line, and STEPS
# vm-ok lines must come.  A VM that cannot run fails the test with the
# reason and ends it.  The kernel cache is shared by the normal and SAN runs.
vm_run() {
	steps=$1; shift
	cp "$SRC/tests/vmsteps.sh" "$T/vmsteps.sh"
	VCAN_VM_CACHE=${VCAN_VM_CACHE:-$SRC/build/vcan-vm} \
		"$SRC/scripts/vcan-vm" --share "$T" "$@" >"$T/vm.out" 2>"$T/vm.err"
	st=$?
	if [ $st != 0 ]; then
		why=$(grep -m1 -E '^vcan-vm: (cannot run|timed out)' "$T/vm.err" || tail -1 "$T/vm.err")
		not_ok "VM run (scripts/vcan-vm, status $st): $why"
		sed 's/^/# /' "$T/vm.err" "$T/vm.out" | head -30
		done_testing
	fi
	while read -r what rest; do
		case "$what" in
		vm-ok) ok "in the VM: $rest" ;;
		vm-fail) not_ok "in the VM: $rest" ;;
		esac
	done <"$T/vm.out"
	if [ "$(grep -c '^vm-ok' "$T/vm.out")" = "$steps" ]; then ok "all $steps VM steps reported"; else
		not_ok "VM steps missing"; sed 's/^/# /' "$T/vm.out" | head -20; fi
}

# slurm_up : starts a single-node Slurm cluster (tests/campaign/
# slurm-cluster.sh) with its state in $SLURM_DIR=$T/slurm, exports
# SLURM_CONF, and stops it when the test exits.  Where slurmd cannot run
# here the whole test is skipped with the harness's reason on the plan
# line (tests/run shows it), so call it before the first check; any
# other failure to start fails the test.
slurm_up() {
	SLURM_DIR=$T/slurm
	SLURM_HARNESS=$SRC/tests/campaign/slurm-cluster.sh
	out=$(bash "$SLURM_HARNESS" start "$SLURM_DIR" 2>"$T/.slurm.err")
	st=$?
	if [ $st = 77 ]; then
		echo "1..0 # SKIP ${out#skip: }"
		exit 0
	fi
	if [ $st != 0 ]; then
		not_ok "start a single-node Slurm cluster (status $st)"
		sed 's/^/# /' "$T/.slurm.err" | head -40
		done_testing
	fi
	trap 'bash "$SLURM_HARNESS" stop "$SLURM_DIR"; rm -rf "$T"' EXIT
	trap 'exit 1' INT TERM HUP
	eval "$out"
	ok "single-node Slurm cluster up ($SLURM_CONF)"
}

done_testing() { echo "1..$_n"; exit $_failed; }
