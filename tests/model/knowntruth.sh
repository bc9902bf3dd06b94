# SPDX-License-Identifier: GPL-3.0-or-later
# knowntruth.sh - the known-truth block and run of issue 14, for the tests
# of ods, model torque, model fit and the trim optimisation (sourced after
# tests/lib.sh).  Built without ditherlab's model code: tests/model/truthrun.py
# (refmodel.py's independent numpy model) computes the 24 complex
# accelerations, writes them as tones plus noise into a 24-channel WAV and
# an RLG CSV, and `ditherlab acquire` imports them.
#
#   truth_run DIR [truthrun.py run options]   (e.g. --duration 60 --seed 2)
#
# leaves in DIR:
#   true.imu        testdata/paper-imu-before.imu with the block's centroid
#                   moved to (3, -2, 4) mm and the off-diagonal inertia
#                   elements set to -1500, 900, -1200 kg mm^2 (xy, xz, yz;
#                   nominal -109, 661, -355): what model fit must recover
#   torques.json    the three complex dither torques (tests/model/truth-torques.json)
#   run.h5          the run (acquired from run.wav + run-rlg.csv), 30 s,
#                   noise 2e-4 m/s^2 RMS per channel, seed 1; the gyros
#                   dither at true.imu's in-system resonances
#   run-truth.json  the truth: per gyro freq_Hz, torque_Nm, dither_arcsec and
#                   the complex acceleration of every channel (truthrun.py's
#                   text says the shape and the phase convention)
TRUTH_NOMINAL_IMU=$SRC/testdata/paper-imu-before.imu
TRUTH_CHANNELS=$SRC/testdata/paper-imu.channels
TRUTH_CENTROID_MM=3,-2,4
TRUTH_OFFDIAG_KG_MM2=-1500,900,-1200

truth_run() {
	dir=$1; shift
	mkdir -p "$dir" &&
		"$PYTHON" "$SRC/tests/model/truthrun.py" imu "$TRUTH_NOMINAL_IMU" "$dir/true.imu" \
			--centroid-mm=$TRUTH_CENTROID_MM --inertia-offdiag-kg-mm2=$TRUTH_OFFDIAG_KG_MM2 &&
		cp "$SRC/tests/model/truth-torques.json" "$dir/torques.json" &&
		"$PYTHON" "$SRC/tests/model/truthrun.py" run "$dir/true.imu" "$TRUTH_CHANNELS" \
			"$dir/torques.json" "$dir/run" --noise 0.0002 --ditherlab "$DITHERLAB" "$@"
}
