# SPDX-License-Identifier: GPL-3.0-or-later
# reportruns.sh - sourced by the report's page tests (t051-t053): makes in
# the current directory a before/after pair of 8 s vibration runs with the
# paper's Table 9 amplitudes (testdata/paper-*.scenario, a 0.25 s gap in
# point 4, the demo's run metadata) and $1 gyro runs per side of $2 s at
# 8 S/s (gyro-before<t>.h5, gyro-after<t>.h5 as in the demo, the after ones
# with less ARW); then report_page OUT [ARGS] writes the report of all of
# them with both IMU files.  Needs lib.sh's $DITHERLAB and $SRC.
report_runs() {
	_ch="$SRC/testdata/paper-imu.channels"
	for _l in before after; do
		"$DITHERLAB" synth --channels "$_ch" --scenario "$SRC/testdata/paper-$_l.scenario" \
			--duration 8 --label $_l --imu-serial IMU-T05 --test-number 1 --gap 4:3:0.25 \
			--operator "A. Tester" --location "vibration lab" --temperature 22.5 \
			-q -o $_l.h5 || return 1
	done
	_t=1
	while [ $_t -le "$1" ]; do
		"$DITHERLAB" synth --channels "$_ch" --duration "$2" --rate 8 --seed $_t --label before \
			--test-number $_t -q -o gyro-before$_t.h5 || return 1
		"$DITHERLAB" synth --channels "$_ch" --duration "$2" --rate 8 --seed $((_t + 10)) \
			--label after --test-number $_t --gyro-terms g1:arw=0.00058 --gyro-terms g2:arw=0.00055 \
			--gyro-terms g3:arw=0.00034 -q -o gyro-after$_t.h5 || return 1
		_t=$((_t + 1))
	done
}

report_page() {
	_out=$1
	shift
	"$DITHERLAB" report --before before.h5 gyro-before*.h5 --after after.h5 gyro-after*.h5 \
		--before-imu "$SRC/testdata/paper-imu-before.imu" \
		--after-imu "$SRC/testdata/paper-imu-after.imu" --quiet -o "$_out" "$@"
}
