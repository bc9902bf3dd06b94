#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# A disk that fills up while `synth` or `acquire` writes a run file: the
# command says so in one line and exits 1, never with a signal (HDF5's exit
# handler used to crash on the writer's failed close), and leaves no file
# under the final name nor a temporary one.  The disk is a 2 MiB tmpfs
# mounted for the test (root; CI runs as root), filled to 7 levels so the
# failure comes at different points of the write.
. "$(dirname "$0")/../lib.sh"

if [ "$(id -u)" != 0 ]; then
	echo "1..0 # SKIP needs root to mount a small tmpfs"
	exit 0
fi
CH="$SRC/testdata/paper-imu.channels"
"$DITHERLAB" synth --channels "$CH" --duration 10 -q --candump "$T/syn.log" -o "$T/syn.h5" >/dev/null 2>&1
D="$T/disk"
mkdir -p "$D"
if ! mount -t tmpfs -o size=2m tmpfs "$D"; then
	not_ok "mount a 2 MiB tmpfs at $D"
	done_testing
fi
trap 'umount "$D"; rm -rf "$T"' EXIT

# full KIB CMD... : CMD with the disk already holding KIB KiB
full() {
	kib=$1; shift
	rm -f "$D"/* "$D"/.[!.]*
	head -c "${kib}K" /dev/zero >"$D/fill" 2>/dev/null
	"$@" >"$T/.out" 2>"$T/.err"
	st=$?
	left=$(ls -A "$D" | grep -v '^fill$' | tr '\n' ' ')
	what="$(basename "$2") with ${kib} KiB of 2048 used"
	if [ $st = 1 ] && [ "$(grep -c . "$T/.err")" = 1 ] &&
		grep -q "^ditherlab: error: $D/x.h5: " "$T/.err" && [ -z "$left" ]; then
		ok "$what: one-line error, exit 1, nothing left"
	else
		not_ok "$what: exit $st, left '$left'"; sed 's/^/# /' "$T/.err" | head -5
	fi
}

for kib in 1450 1550 1650 1750 1850 1950 2040; do
	full $kib "$DITHERLAB" synth --channels "$CH" --duration 10 -q -o "$D/x.h5"
	full $kib "$DITHERLAB" acquire --from "$T/syn.log" --channels "$CH" -q -o "$D/x.h5"
done
done_testing
