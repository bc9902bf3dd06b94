#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t060-model-trim.sh - `model optimize` over the variables that drive
# coupling at the dither frequencies (trim masses, isolator stiffness) with
# given torques, checked against the numpy reference model
# (tests/model/refmodel.py: the trim masses added as point masses there,
# by another route), and the loop closed: both designs simulated with the
# same torques and analysed by `spectrum` + `peaks`, and by `ods`, show the predicted
# per-component changes within 1 dB.  Then bad input, each one line.
. "$(dirname "$0")/../lib.sh"
B=$SRC/testdata/paper-imu-before.imu
CH=$SRC/testdata/paper-imu.channels
REF=$SRC/tests/model/refmodel.py
D=$DITHERLAB

# torques as `model torque` writes them (one record per gyro), chosen here
cat >"$T/torques.json" <<'EOF2'
[{"gyro": "g1", "torque_Nm": [0.010, 0.002], "dither_arcsec": 61.2, "residual_rel": 0.01, "channels": []},
 {"gyro": "g2", "torque_Nm": [0.0, 0.015], "dither_arcsec": 70.0, "residual_rel": 0.02, "channels": []},
 {"gyro": "g3", "torque_Nm": [-0.012, 0.0], "dither_arcsec": 42.0, "residual_rel": 0.01, "channels": []}]
EOF2

check "optimize over trim masses and isolator stiffness with identified torques" \
	"$D" model optimize "$B" --free m,k1-8 --torques "$T/torques.json" --max-global 3000 \
	--max-local 800 -q -o "$T/opt.imu" --changes "$T/changes.json"
"$D" model optimize "$B" --free m,k1-8 --torques "$T/torques.json" --max-global 3000 \
	--max-local 800 -q -o "$T/opt2.imu" >"$T/opt.txt" 2>&1
check "it names what to change in words" grep -Eq '^1\. add [0-9.]+ g at trim site [A-D] .*: RMS coupled acceleration -[0-9.]+ dB; point [1-8] [XYZ] at [0-9.]+ Hz \(g[1-3]\) -[0-9.]+ dB' "$T/opt.txt"
check "and says the torques are the identified ones" grep -q "torques: $T/torques.json (identified)" "$T/opt.txt"
check "the design file carries the trim masses, marked" grep -Eq '^mass_g = [0-9.]+   ; optimized, was 0.000$' "$T/opt.imu"
check "the same seed gives the same design" cmp <(grep -v '^;' "$T/opt.imu") <(grep -v '^;' "$T/opt2.imu")

"$PYTHON" "$REF" coupled "$B" "$T/torques.json" >"$T/ref0.json"
"$PYTHON" "$REF" coupled "$T/opt.imu" "$T/torques.json" >"$T/ref1.json"
check "predicted components before and after equal numpy's (trim masses by another route)" \
	"$PYTHON" - "$T/changes.json" "$T/ref0.json" "$T/ref1.json" <<'EOF2'
import sys, json, math
c = json.load(open(sys.argv[1]))
r0, r1 = json.load(open(sys.argv[2])), json.load(open(sys.argv[3]))
assert len(c["components"]) == 24
worst = 0
for k in c["components"]:
    for side, r in (("before", r0), ("after", r1)):
        a, b = complex(*k[side]), complex(*r[k["channel"]]["acc"])
        assert k["gyro"] == r[k["channel"]]["gyro"], k
        # relative to the component's starting level: the design file
        # rounds values to 4-5 digits, and a component the design cancels
        # by 60 dB magnifies that 1000 times relative to itself
        worst = max(worst, abs(a - b) / abs(complex(*r0[k["channel"]]["acc"])))
    db = 20 * math.log10(abs(complex(*k["after"])) / abs(complex(*k["before"])))
    assert abs(db - k["change_dB"]) < 1e-9
print("worst difference relative to the starting level", worst)
assert worst < 1e-4
assert c["rms_change_dB"] < -10, c["rms_change_dB"]
assert c["changes"][0]["variable"][0] == "m" and c["changes"][0]["rms_change_dB"] < 0
EOF2

"$D" model optimize "$B" --free m,k1-8 --torques "$T/torques.json" --objective coupled-max \
	--max-global 3000 --max-local 800 -q -o "$T/optmax.imu" --changes "$T/changes-max.json" >/dev/null
check "coupled-max: a lower largest component than the RMS design, a higher RMS" \
	"$PYTHON" - "$T/changes.json" "$T/changes-max.json" <<'EOF2'
import sys, json
r, m = (json.load(open(f)) for f in sys.argv[1:3])
print(r["max_after"], m["max_after"], r["rms_after"], m["rms_after"])
assert m["max_after"] <= r["max_after"] and r["rms_after"] <= m["rms_after"]
assert abs(max(abs(complex(*k["after"])) for k in m["components"]) / m["max_after"] - 1) < 1e-9
EOF2

# ---- closing the loop: simulate both designs with the same torques ----
for n in before opt; do
	imu=$B
	[ $n = opt ] && imu=$T/opt.imu
	"$D" model simulate "$imu" --channels "$CH" --torques "$T/torques.json" --duration 20 \
		--noise 0.0005 -q -o "$T/$n.h5" >/dev/null &&
		"$D" spectrum "$T/$n.h5" --window flattop -q -o "$T/$n-spec.h5" ||
		not_ok "simulate and spectrum of $n"
done
"$D" peaks "$T/before-spec.h5" "$T/opt-spec.h5" --format json -o "$T/peaks.json"
# what the bench can see: the same noise without any tone, read by peaks
"$D" synth --channels "$CH" --duration 20 --noise 0.0005 -q -o "$T/floor.h5" &&
	"$D" spectrum "$T/floor.h5" --window flattop -q -o "$T/floor-spec.h5" &&
	"$D" peaks "$T/floor-spec.h5" --format json -o "$T/floor.json"
check "measured per-component changes (peaks) equal the predicted ones within 1 dB" \
	"$PYTHON" - "$T/changes.json" "$T/peaks.json" "$T/floor.json" <<'EOF2'
import sys, json, math
c = json.load(open(sys.argv[1]))
rows = {r["channel"]: r for r in json.load(open(sys.argv[2]))["rows"] if r["component"] == "coupled"}
floor = max(r["before"]["amplitude_m_s2"] for r in json.load(open(sys.argv[3]))["rows"])
worst, n = 0, 0
for k in c["components"]:
    r = rows[k["channel"]]
    pa = abs(complex(*k["after"]))
    ma = r["after"]["amplitude_m_s2"]
    assert abs(r["before"]["amplitude_m_s2"] / abs(complex(*k["before"])) - 1) < 0.05, k
    if pa < 10 * floor:
        # predicted below what 20 dB above the noise can confirm: the
        # measurement must then be down there too
        assert ma < 10 * floor + pa, (k["channel"], ma, floor)
        continue
    meas = 20 * math.log10(ma / r["before"]["amplitude_m_s2"])
    worst = max(worst, abs(meas - k["change_dB"]))
    n += 1
print(f"{n} of 24 components 20 dB above the noise floor {floor:.2e} m/s^2;"
      f" worst |measured - predicted| {worst:.3f} dB")
assert n >= 16 and worst < 1.0
EOF2

for n in before opt; do
	"$D" ods "$T/$n.h5" --format json -q >"$T/$n-ods.json" || not_ok "ods of $n"
done
check "and the operating shapes (ods) show them too, within 1 dB" \
	"$PYTHON" - "$T/changes.json" "$T/before-ods.json" "$T/opt-ods.json" "$T/floor.json" <<'EOF2'
import sys, json, math
c = json.load(open(sys.argv[1]))
amp = [{(r["gyro"], r["channel"]): r["amp"] for r in json.load(open(f))["records"]}
       for f in sys.argv[2:4]]
floor = max(r["before"]["amplitude_m_s2"] for r in json.load(open(sys.argv[4]))["rows"])
worst, n = 0, 0
for k in c["components"]:
    key = (k["gyro"], k["channel"])
    if abs(complex(*k["after"])) < 10 * floor:
        continue
    meas = 20 * math.log10(amp[1][key] / amp[0][key])
    worst = max(worst, abs(meas - k["change_dB"]))
    n += 1
print(n, "components; worst", worst, "dB")
assert n >= 16 and worst < 1.0
EOF2

# ---- the physics: the trim masses meet the paper's Eq. 25 where they can ----
"$D" model optimize "$B" --free m -q -o "$T/mass.imu" >/dev/null 2>&1
check "trim masses alone drive Pxz and Pyz to ~0 (Eq. 25); Pxy, which no site can reach, stays" \
	"$PYTHON" - "$D" "$B" "$T/mass.imu" <<'EOF2'
import sys, re, subprocess
def products(imu):
    out = subprocess.run([sys.argv[1], "model", "modes", imu], check=True, capture_output=True,
                         text=True).stdout
    return [float(x) for x in re.search(r"Pxy = (\S+)  Pxz = (\S+)  Pyz = (\S+) kg mm", out).groups()]
p0, p1 = products(sys.argv[2]), products(sys.argv[3])
print(p0, p1)
# every trim site of the file lies in the plane x = 0 or y = 0: none adds to Pxy
assert abs(p1[1]) < 0.05 * abs(p0[1]) and abs(p1[2]) < 0.05 * abs(p0[2])
assert abs(p1[0] - p0[0]) < 0.15 * abs(p0[0])
EOF2

# ---- without identified torques: the assumption is said ----
check_warns "without --torques the assumed drive is named" \
	"torques assumed: each gyro driven for 60 arcsec peak dither" \
	"$D" model optimize "$B" --free mA,mC --max-global 200 --max-local 50 -q -o "$T/o3.imu"
check "and today's Eq. 28 optimize says nothing of components" sh -c \
	"'$D' model optimize '$B' --max-global 100 --max-local 10 -q -o '$T/o4.imu' | grep -c 'coupled components' | grep -qx 0"

"$D" model optimize "$B" --objective eq28 --torques "$T/torques.json" --max-global 1000 \
	--max-local 200 -q -o "$T/o5.imu" --changes "$T/eq28.json" >/dev/null 2>&1
check "today's isolator-position optimum (Eq. 28) moves the coupled components by < 1 dB RMS" \
	"$PYTHON" -c 'import json, sys; c = json.load(open(sys.argv[1])); print(c["rms_change_dB"]); assert abs(c["rms_change_dB"]) < 1 and c["changes"][0]["variable"][0] in "xz"' "$T/eq28.json"

# ---- bad input: one line each, naming the file and the problem ----
bad_torques() { # NAME PATTERN JSON
	printf '%s\n' "$3" >"$T/bad.json"
	check_fails "$1" 1 "$2" "$D" model optimize "$B" --free mA,mB --torques "$T/bad.json" -q -o "$T/x.imu"
	check "  in one line" test "$(wc -l <"$T/.err")" = 1
}
bad_torques "torques naming a gyro the IMU file lacks" "bad.json: record 4: gyro 'g4' is not in the IMU file \(it has 3 gyros\)" \
	'[{"gyro":"g1","torque_Nm":[1,0]},{"gyro":"g2","torque_Nm":[1,0]},{"gyro":"g3","torque_Nm":[1,0]},{"gyro":"g4","torque_Nm":[1,0]}]'
bad_torques "torques missing a gyro" "bad.json: no torque for gyro g3" \
	'[{"gyro":"g1","torque_Nm":[1,0]},{"gyro":"g2","torque_Nm":[1,0]}]'
bad_torques "a gyro twice" "record 2: gyro 'g1' given twice" \
	'[{"gyro":"g1","torque_Nm":[1,0]},{"gyro":"g1","torque_Nm":[1,0]}]'
bad_torques "a torque that is not [re, im]" "record 1 \(g1\): \"torque_Nm\" must be \[re, im\]" \
	'[{"gyro":"g1","torque_Nm":0.01}]'
bad_torques "not JSON" "bad.json: not JSON: " '[{"gyro": "g1", '
printf '%s\n' '[{"gyro":"g1","torque_Nm":[1,0]},{"gyro":"g2","torque_Nm":[1,0]},{"gyro":"g3","torque_Nm":[1,0]},{"gyro":"g4","torque_Nm":[1,0]}]' >"$T/bad.json"
check_fails "simulate refuses a torques file naming g4" 1 "bad.json: record 4: gyro 'g4' is not in the IMU file" \
	"$D" model simulate "$B" --channels "$CH" --torques "$T/bad.json" -o "$T/x.h5" -q
check_fails "--torques with --dither-amplitude is a usage error" 2 "no --dither-amplitude or --dither-torque with it" \
	"$D" model simulate "$B" --channels "$CH" --torques "$T/torques.json" --dither-amplitude 30 -o "$T/x.h5"
check_fails "an unknown trim site" 1 "'mQ': no trim site named 'Q'" \
	"$D" model optimize "$B" --free mQ,mA -q -o "$T/x.imu"
check_fails "bounds outside a site's mass range" 1 "bounds 'mA=0:900': outside the trim site's mass_range" \
	"$D" model optimize "$B" --free mA,mB --bounds mA=0:900 -q -o "$T/x.imu"
check_fails "a stiffness factor of 0" 1 "a stiffness factor is a percentage > 0" \
	"$D" model optimize "$B" --free k1-2 --bounds k1=0:150 -q -o "$T/x.imu"
sed 's/^position_mm = 70, 0, 55$/position_mm = 700, 0, 55/' "$B" >"$T/off.imu"
check_fails "a trim site off the block" 1 "off.imu:[0-9]+: trim site A: x = 700 mm is off the block" \
	"$D" model modes "$T/off.imu"
sed 's/^mass_range_g = 0, 200$/mass_range_g = 50, 20/' "$B" >"$T/range.imu"
check_fails "a bad mass range" 1 "range.imu:[0-9]+: mass_range must be MIN, MAX with 0 <= MIN < MAX, got 50, 20 g" \
	"$D" model modes "$T/range.imu"
sed 's/^mass_range_g = 0, 200$/mass_range_g = 0, 200\nmaximum = 3/' "$B" >"$T/key.imu"
check_fails "an unknown key in a trim section" 1 "key.imu:[0-9]+: unknown key 'maximum' in \[trim A\]" \
	"$D" model modes "$T/key.imu"
done_testing
