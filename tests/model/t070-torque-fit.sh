#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t070-torque-fit.sh - `ditherlab model torque` and `ditherlab model fit`
# against the known truth of issue 14 (tests/model/knowntruth.sh: a block
# with other products of inertia and an offset centre of mass, three known
# complex torques, the run made by the independent numpy model and
# imported by `acquire`):
#   - torque with the true IMU: every torque within 1% and the shape
#     residual below -30 dB, from the run and from its ODS file alike;
#   - fit from the nominal IMU with products and centroid free: each
#     within 3 standard errors of the truth, residual cut by >= 20 dB, the
#     fitted file (read back with configparser) explains the run;
#   - bad input, each one line and exit 1: a run without the IMU file's
#     gyros, frequencies that do not match, unknown --free names, all-zero
#     coherence.
. "$(dirname "$0")/../lib.sh"
. "$SRC/tests/model/knowntruth.sh"
NOM=$TRUTH_NOMINAL_IMU
cd "$T" || exit 1

check "the known-truth run is made" truth_run "$T"
check "model torque with the true IMU (run)" "$DITHERLAB" model torque true.imu run.h5 \
	--format json -o tq-run.json --quiet
check "the run's ODS file" "$DITHERLAB" ods run.h5 -o ods.h5 --quiet
check "model torque with the true IMU (ODS file)" "$DITHERLAB" model torque true.imu ods.h5 \
	--format json -o tq-ods.json --quiet
check "torques within 1%, residual below -30 dB, dither amplitudes within 1%" "$PYTHON" - <<'PY'
import json, math, sys
truth = json.load(open("run-truth.json"))["gyros"]
bad = []
for name in ("tq-run.json", "tq-ods.json"):
    res = json.load(open(name))
    assert [r["gyro"] for r in res] == [g["gyro"] for g in truth], name
    for g, r in zip(truth, res):
        acc = {a["channel"]: complex(*a["accel"]) for a in g["accel"]}
        ch = {c["channel"]: c for c in r["channels"]}
        assert len(ch) == 24, (name, len(ch))
        # the ODS reference channel is the one measured real and positive:
        # identified torque = true torque x conj(phase of its true accel)
        ref = [c for c, v in ch.items() if v["measured"][1] == 0 and v["measured"][0] > 0]
        assert len(ref) == 1, ref
        rot = acc[ref[0]] / abs(acc[ref[0]])
        T = complex(*g["torque_Nm"])
        Ti = complex(*r["torque_Nm"]) * rot
        e = abs(Ti - T) / abs(T)
        db = 20 * math.log10(r["residual_rel"])
        ea = abs(r["dither_arcsec"] / g["dither_arcsec"] - 1)
        print("# %s %s: torque error %.2e, residual %.1f dB, dither %.3f vs %.3f arcsec" %
              (name, g["gyro"], e, db, r["dither_arcsec"], g["dither_arcsec"]))
        if not (e < 0.01 and db < -30 and ea < 0.01):
            bad.append((name, g["gyro"], e, db, ea))
if bad:
    sys.exit("off: %s" % bad)
PY
if cmp -s tq-run.json tq-ods.json; then ok "the run and its ODS file give the same numbers"
else not_ok "the run and its ODS file give the same numbers"; fi

# ---- model fit from the nominal IMU
check "model fit --free products,com" sh -c "'$DITHERLAB' model fit '$NOM' run.h5 \
	--free products,com -o fitted.imu --quiet >fit.txt"
check "within 3 standard errors of the truth, residual cut by >= 20 dB" "$PYTHON" - \
	"$TRUTH_CENTROID_MM" "$TRUTH_OFFDIAG_KG_MM2" <<'PY'
import configparser, re, sys
cx = [float(v) for v in sys.argv[1].split(",")]
off = [float(v) for v in sys.argv[2].split(",")]
# products are minus the tensor's off-diagonal elements (formats/imu-file.md)
want = {"pxy": -off[0], "pxz": -off[1], "pyz": -off[2], "cx": cx[0], "cy": cx[1], "cz": cx[2]}
txt = open("fit.txt").read()
est = {}
for m in re.finditer(r"^  (pxy|pxz|pyz|cx|cy|cz)\s+(\S+)\s+(\S+)", txt, re.M):
    est[m.group(1)] = (float(m.group(2)), float(m.group(3)))
assert sorted(est) == sorted(want), est
bad = []
for k, (x, se) in est.items():
    print("# %s = %g +- %g (truth %g, %.1f se)" % (k, x, se, want[k], abs(x - want[k]) / se))
    if not (se > 0 and abs(x - want[k]) <= 3 * se):
        bad.append(k)
m = re.search(r"before (\S+) dB, after (\S+) dB", txt)
b, a = float(m.group(1)), float(m.group(2))
print("# residual %.1f -> %.1f dB" % (b, a))
if a > b - 20:
    bad.append("residual cut only %.1f dB" % (b - a))
# the fitted file, read with configparser, holds the estimates
cp = configparser.ConfigParser(inline_comment_prefixes=(";",), comment_prefixes=(";", "#"))
cp.read("fitted.imu")
I = [float(v) for v in cp["imu"]["inertia_kg_mm2"].split(",")]
c = [float(v) for v in cp["imu"]["centroid_mm"].split(",")]
for k, v in (("pxy", -I[1]), ("pxz", -I[2]), ("pyz", -I[5]), ("cx", c[0]), ("cy", c[1]), ("cz", c[2])):
    if abs(v - est[k][0]) > 1e-4 * max(1, abs(v)):
        bad.append("file %s %g" % (k, v))
if I[1] != I[3] or I[2] != I[6] or I[5] != I[7]:
    bad.append("tensor not symmetric")
if not open("fitted.imu").readline().startswith("; written by ditherlab"):
    bad.append("no provenance header")
if bad:
    sys.exit("off: %s" % bad)
PY
check "model torque with the fitted IMU" "$DITHERLAB" model torque fitted.imu run.h5 \
	--format json -o tq-fitted.json --quiet
check "the fitted IMU explains the run (below -30 dB)" "$PYTHON" -c '
import json, math
r = json.load(open("tq-fitted.json"))
db = [20 * math.log10(g["residual_rel"]) for g in r]
assert len(db) == 3 and max(db) < -30, db'
# flexures free too: the measured frequencies pin them (the truth's are the
# nominal 490/570/670 Hz) and the products stay where they were
check "model fit --free products,com,dither" sh -c "'$DITHERLAB' model fit '$NOM' run.h5 \
	--free products,com,dither -o fitted-f.imu --quiet >fit-f.txt"
check "flexures and products within 3 standard errors" "$PYTHON" - "$TRUTH_OFFDIAG_KG_MM2" <<'PY'
import re, sys
off = [float(v) for v in sys.argv[1].split(",")]
want = {"pxy": -off[0], "pxz": -off[1], "pyz": -off[2], "f1": 490, "f2": 570, "f3": 670}
est = {m.group(1): (float(m.group(2)), float(m.group(3))) for m in
       re.finditer(r"^  (pxy|pxz|pyz|f1|f2|f3)\s+(\S+)\s+(\S+)", open("fit-f.txt").read(), re.M)}
assert sorted(est) == sorted(want), est
bad = [k for k, (x, se) in est.items() if not (se > 0 and abs(x - want[k]) <= 3 * se)]
for k, (x, se) in sorted(est.items()):
    print("# %s = %g +- %g (truth %g)" % (k, x, se, want[k]))
if bad:
    sys.exit("off: %s" % bad)
PY
"$DITHERLAB" model fit "$NOM" run.h5 --free products,com,kiso --starts 3 --seed 5 -o r1.imu \
	--quiet >/dev/null 2>&1
"$DITHERLAB" model fit "$NOM" run.h5 --free products,com,kiso --starts 3 --seed 5 -o r2.imu \
	--quiet >/dev/null 2>&1
if [ -s r1.imu ] && cmp -s <(sed 1d r1.imu) <(sed 1d r2.imu); then ok "seeded multi-start fit: the same file twice"
else not_ok "seeded multi-start fit: the same file twice"; fi
check_warns "a parameter on its bound is named" "pxy ended on a bound" \
	"$DITHERLAB" model fit "$NOM" run.h5 --free products --bounds pxy=0:100 -o b.imu --quiet

# ---- bad input
grep -v '^\[gyro 3\]' "$TRUTH_CHANNELS" | awk '/^\[gyro 3\]/ { skip = 1 } /^\[/ && !/gyro 3/ { skip = 0 } !skip' >no-g3.channels
sed -i '/^axis = z$/,/^serial = RLG-C11$/d' no-g3.channels
"$DITHERLAB" synth --channels no-g3.channels --duration 4 --tone all:491.6:0.3 \
	--tone all:572.2:0.3 -q -o no-g3.h5
check_fails "a run without the IMU file's gyros" 1 "no-g3.h5: no gyro on the z axis, where .* has gyro 3" \
	"$DITHERLAB" model torque "$NOM" no-g3.h5 --quiet
sed 's/^dither_Hz = 490$/dither_Hz = 420/' "$NOM" >slow.imu
check_fails "frequencies that do not match" 1 "run.h5: gyro 1 dithers at 491.6.. Hz, but slow.imu puts" \
	"$DITHERLAB" model torque slow.imu run.h5 --quiet
check_fails "unknown --free names" 1 "--free: unknown parameter 'mass'" \
	"$DITHERLAB" model fit "$NOM" run.h5 --free products,mass -o x.imu
check_fails "--bounds on a parameter not free" 1 "--bounds: 'cx=0:1': cx is not a free parameter" \
	"$DITHERLAB" model fit "$NOM" run.h5 --free products --bounds cx=0:1 -o x.imu
"$PYTHON" - <<'PY'
import h5py, shutil
shutil.copy("ods.h5", "nocoh.h5")
with h5py.File("nocoh.h5", "r+") as f:
    L = f["lines"][()]
    L["coherence"][L["gyro"] == 1] = 0
    f["lines"][...] = L
PY
check_fails "all-zero coherence" 1 "nocoh.h5: gyro 2 at .* Hz: the coherence of every channel is 0" \
	"$DITHERLAB" model torque "$NOM" nocoh.h5
check_fails "fit needs -o" 2 "fit needs -o FITTED.imu" "$DITHERLAB" model fit "$NOM" run.h5 --free com
for f in x.imu; do [ ! -e "$f" ] || not_ok "no output on error ($f)"; done
done_testing
