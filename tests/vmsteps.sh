# SPDX-License-Identifier: GPL-3.0-or-later
# vmsteps.sh - helpers for the scripts that tests run inside the SocketCAN
# VM (tests/lib.sh vm_run copies this file into the shared directory, so
# a VM script starts with `. ./vmsteps.sh`).  Each step prints one line
# that vm_run turns into a TAP line.

# res STATUS WHAT : "vm-ok WHAT" if STATUS is 0, else "vm-fail WHAT (status S)"
res() { if [ "$1" = 0 ]; then echo "vm-ok $2"; else echo "vm-fail $2 (status $1)"; fi; }

# wait_bound N WHO : waits (up to 10 s) until N raw CAN sockets listen on
# vcan0, so nothing sent afterwards can miss them; "vm-fail" if they never do
wait_bound() {
	i=0
	while [ "$(grep -c '^ *vcan0 .* raw$' /proc/net/can/rcvlist_all)" -lt "$1" ]; do
		i=$((i + 1))
		[ $i -le 200 ] || { echo "vm-fail $2 never bound to vcan0"; return 1; }
		sleep 0.05
	done
}

# wait_file PATH WHO : waits (up to 10 s) until PATH exists: a capture
# creates its run file under a temporary name and renames it once the
# schema is written, a moment after the first frames (slow in the VM)
wait_file() {
	i=0
	while [ ! -e "$1" ]; do
		i=$((i + 1))
		[ $i -le 200 ] || { echo "vm-fail $2: $1 never appeared"; return 1; }
		sleep 0.05
	done
}
