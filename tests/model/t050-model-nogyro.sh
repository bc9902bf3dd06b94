#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# An IMU file without [gyro N] sections where a command needs the dither
# excitation (frf, optimize): a one-line error and exit 1, and under
# `make SAN=1 test` no LeakSanitizer report (the model was built and then
# lost on that error path; LSan's exit status 23 fails the check).
. "$(dirname "$0")/../lib.sh"

awk '/^\[gyro/ { skip = 1; next } /^\[/ { skip = 0 } !skip' \
	"$SRC/testdata/paper-imu-before.imu" >"$T/nogyro.imu"
for sub in "frf" "optimize -o $T/opt.imu"; do
	# shellcheck disable=SC2086
	check_fails "model ${sub%% *} without gyros: one error, exit 1" 1 \
		"^ditherlab: error: $T/nogyro.imu: no \[gyro N\] sections" \
		env ASAN_OPTIONS=detect_leaks=1 "$DITHERLAB" model $sub "$T/nogyro.imu"
done
check "model modes without gyros works" "$DITHERLAB" model modes "$T/nogyro.imu"
done_testing
