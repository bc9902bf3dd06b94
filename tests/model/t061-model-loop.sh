#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t061-model-loop.sh - the whole loop of issue 14 on the known truth
# (tests/model/knowntruth.sh: a block with other products of inertia and
# an offset centre of mass than the nominal file, three known torques, the
# run made by the independent numpy model and imported by `acquire`):
#   measured run -> `model fit` (products, centroid) -> `model torque` with
#   the fitted model -> `model optimize` of the fitted model over the trim
#   sites with those torques -> `model simulate` of the design with the
#   identified torques -> `ods`: every coupled component the bench can
#   see changes as predicted, within 1 dB, both against a simulation of
#   the fitted model and against the measured run itself.
# And on the truth: the design's trim masses bolted to the TRUE block
# (truthrun.py, refmodel.py's independent model) change the components as
# the fitted model predicted (within 1 dB, the components 20 dB above the
# noise), which is what a fitted model is for.
. "$(dirname "$0")/../lib.sh"
. "$SRC/tests/model/knowntruth.sh"
NOM=$TRUTH_NOMINAL_IMU
CH=$TRUTH_CHANNELS
D=$DITHERLAB
cd "$T" || exit 1

check "the known-truth run is made" truth_run "$T"
check "model fit of the nominal IMU (products, centroid)" \
	"$D" model fit "$NOM" run.h5 --free products,com -o fitted.imu --quiet
check "model torque with the fitted model" \
	"$D" model torque fitted.imu run.h5 --format json -o identified.json --quiet
check "optimize the fitted model over the trim sites with the identified torques" \
	"$D" model optimize fitted.imu --free m --torques identified.json -q -o design.imu \
	--changes changes.json
check "the design is a change of trim masses only" sh -c \
	'grep -q "^mass_g = .*; optimized, was 0.000$" design.imu && ! grep -q "k_axial.*optimized" design.imu'

# the design's components as measurements: simulated with the identified
# torques (the issue's loop), and the fitted model likewise for "before"
for n in fitted design; do
	"$D" model simulate $n.imu --channels "$CH" --torques identified.json --duration 30 \
		--noise 0.0002 -q -o sim-$n.h5 >/dev/null &&
		"$D" ods sim-$n.h5 --format json -q >sim-$n-ods.json || not_ok "simulate and ods of $n"
done
"$D" ods run.h5 --format json -q >run-ods.json
# the truth with the design's trim masses: true.imu plus the mass_g lines
awk 'FNR == NR { if ($0 ~ /^\[/) t = $0; if ($0 ~ /^mass_g = /) m[t] = $3; next }
	/^\[/ { u = $0 } { print } /^position_mm = / && (u in m) { print "mass_g = " m[u]; delete m[u] }' \
	design.imu true.imu >true-design.imu
check "the true block with the design's masses is made" "$PYTHON" "$SRC/tests/model/truthrun.py" \
	run true-design.imu "$CH" torques.json truedesign --noise 0.0002 --ditherlab "$D"
"$D" ods truedesign.h5 --format json -q >truedesign-ods.json
# the noise floor of these runs, read the same way
"$D" synth --channels "$CH" --duration 30 --noise 0.0002 -q -o floor.h5 &&
	"$D" spectrum floor.h5 -q -o floor-spec.h5 && "$D" peaks floor-spec.h5 --format json -o floor.json

cat >compare.py <<'EOF2'
import sys, json, math
c = json.load(open("changes.json"))
floor = max(r["before"]["amplitude_m_s2"] for r in json.load(open("floor.json"))["rows"])
amp = lambda f: {(r["gyro"], r["channel"]): r["amp"] for r in json.load(open(f))["records"]}
before, after = amp(sys.argv[1]), amp(sys.argv[2])
worst, n = 0, 0
for k in c["components"]:
    key = (k["gyro"], k["channel"])
    if abs(complex(*k["after"])) < 10 * floor or before[key] < 10 * floor:
        continue
    meas = 20 * math.log10(after[key] / before[key])
    worst = max(worst, abs(meas - k["change_dB"]))
    n += 1
print(f"# {sys.argv[1]} -> {sys.argv[2]}: {n} components 20 dB over the floor "
      f"{floor:.1e} m/s^2, worst |measured - predicted| {worst:.2f} dB, RMS change "
      f"predicted {c['rms_change_dB']:.1f} dB")
assert n >= int(sys.argv[3]) and worst < 1.0, (n, worst)
EOF2
check "simulated design vs simulated fitted model: the predicted changes within 1 dB" \
	"$PYTHON" compare.py sim-fitted-ods.json sim-design-ods.json 16
check "simulated design vs the measured run: within 1 dB" \
	"$PYTHON" compare.py run-ods.json sim-design-ods.json 16
check "the true block with the design's masses vs the measured run: within 1 dB" \
	"$PYTHON" compare.py run-ods.json truedesign-ods.json 16
done_testing
