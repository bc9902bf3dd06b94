#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t010-model-cli.sh - `ditherlab model` against an independent numpy model
# (tests/model/refmodel.py: configparser + the direct 9-DOF derivation),
# output formats, bad input, and the optimizer's reproducibility and
# quality against the paper's Table 3 layout.
. "$(dirname "$0")/../lib.sh"
B=$SRC/testdata/paper-imu-before.imu
A=$SRC/testdata/paper-imu-after.imu
REF=$SRC/tests/model/refmodel.py

# FRF sweep: every Table 2 and accelerometer response, dB and phase.
"$DITHERLAB" model frf "$B" --fmin 0 --fmax 800 --step 0.5 -o "$T/frf.csv" --quiet
check "frf writes 1601 lines" test "$(grep -vc '^[#f]' "$T/frf.csv")" = 1601
"$PYTHON" "$REF" frf "$B" 0 800 0.5 >"$T/ref.csv"
check "frf equals the numpy direct derivation (1e-5 dB, 1e-3 deg)" "$PYTHON" - "$T/frf.csv" "$T/ref.csv" <<'EOF'
import sys, numpy as np
a = np.loadtxt(sys.argv[1], delimiter=",", comments="#", skiprows=4)
b = np.loadtxt(sys.argv[2], delimiter=",")
assert a.shape == b.shape == (1601, 1 + 2 * 3 * 30), a.shape
m = b[:, 1::2] > -250
ddb = np.abs(a[:, 1::2] - b[:, 1::2])[m].max()
dph = np.abs((a[:, 2::2] - b[:, 2::2] + 180) % 360 - 180)[m].max()
print(ddb, dph)
assert ddb < 1e-5 and dph < 1e-3
EOF

"$DITHERLAB" model frf "$A" --fmin 480 --fmax 500 --step 0.25 --format json -o "$T/frf.json"
"$DITHERLAB" model frf "$A" --fmin 480 --fmax 500 --step 0.25 -o "$T/frf2.csv"
check "json and csv carry the same numbers and provenance" "$PYTHON" - "$T/frf.json" "$T/frf2.csv" "$A" <<'EOF'
import sys, json, numpy as np
j = json.load(open(sys.argv[1]))
c = np.loadtxt(sys.argv[2], delimiter=",", comments="#", skiprows=4)
p = j["provenance"]   # formats/provenance.md
assert p["source_file"] == [sys.argv[3]] and len(p["source_sha256"][0]) == 64, p
assert "model frf" in p["command_line"] and p["source_kind"] == "model" and p["ditherlab_version"]
assert j["damping"] in ("paper", "per-element")
assert len(j["f_Hz"]) == 81 and len(j["responses"]) == 90
for k, r in enumerate(j["responses"]):
    assert np.allclose(r["dB"], c[:, 1 + 2 * k], atol=1e-6)
r = [r for r in j["responses"] if r["excitation"] == "g1" and r["response"] == "ry"][0]
# gyro 1 dithers about y: its direct response peaks at the in-system resonance
f = np.array(j["f_Hz"])[np.argmax(r["dB"])]
assert abs(f - 491.5) <= 0.25, f
EOF

"$DITHERLAB" model peaks --format json "$B" "$A" -o "$T/peaks.json"
check "peaks as JSON: the same numbers as the text table" "$PYTHON" - "$T/peaks.json" "$DITHERLAB" "$B" "$A" <<'EOF'
import sys, json, subprocess
j = json.load(open(sys.argv[1]))
txt = subprocess.run([sys.argv[2], "model", "peaks", sys.argv[3], sys.argv[4]], check=True,
                     capture_output=True, text=True).stdout.splitlines()
names = txt[1].split()[4:]
for f, line in zip(j["files"], [l for l in txt if l.startswith(("/", "t")) and "change" not in l]):
    vals = dict(zip(names, map(float, line.split()[1:])))
    for k, v in vals.items():
        assert abs(f["coupled_peaks_dB"][k] - v) < 0.006, (k, v)
assert len(j["files"]) == 2 and j["damping"] == "per-element"
EOF

# A skewed redundant layout: 4 gyros on a cone, not along the axes.
"$PYTHON" - "$B" "$T/skew.imu" <<'EOF'
import re, sys, math
t = open(sys.argv[1]).read()
t = t[:t.index("[gyro 1]")]
c = 1 / math.sqrt(3)
for g, (ax, f, p) in enumerate([((c, c, c), 490, (30, 30, 30)), ((c, -c, -c), 530, (30, -30, -30)),
                                 ((-c, c, -c), 610, (-30, 30, -30)), ((-c, -c, c), 670, (-30, -30, 30))]):
    t += f"[gyro {g+1}]\naxis = {ax[0]}, {ax[1]}, {ax[2]}\ndither_Hz = {f}\nposition_mm = {p[0]}, {p[1]}, {p[2]}\n\n"
t += "[accel 1]\nposition_mm = 75, -70, 55\n[accel 2]\nposition_mm = -75, 70, -55\naxes = zy\n"
open(sys.argv[2], "w").write(t)
EOF
"$DITHERLAB" model frf "$T/skew.imu" --fmin 400 --fmax 700 --step 1 -o "$T/skew.csv" --quiet
"$PYTHON" "$REF" frf "$T/skew.imu" 400 700 1 >"$T/skewref.csv"
check "skewed 4-gyro layout: 10 DOF, FRFs equal numpy's" "$PYTHON" - "$T/skew.csv" "$T/skewref.csv" <<'EOF'
import sys, numpy as np
a = np.loadtxt(sys.argv[1], delimiter=",", comments="#", skiprows=4)
b = np.loadtxt(sys.argv[2], delimiter=",")
assert a.shape == b.shape == (301, 1 + 2 * 4 * 11), a.shape
m = b[:, 1::2] > -250
assert np.abs(a[:, 1::2] - b[:, 1::2])[m].max() < 1e-5
assert np.abs((a[:, 2::2] - b[:, 2::2] + 180) % 360 - 180)[m].max() < 1e-3
EOF
check "skewed layout: modes and peaks run" sh -c '"$0" model modes "$1" | grep -q "10 DOF" && "$0" model peaks "$1" | grep -q H_g1r2' "$DITHERLAB" "$T/skew.imu"

# Objective and dither resonances against numpy.
"$DITHERLAB" model peaks "$B" >"$T/peaks.txt"
"$PYTHON" "$REF" objective "$B" >"$T/obj.txt"
check "Eq. 28 objective and in-system resonances equal numpy's (1e-9)" "$PYTHON" - "$T/peaks.txt" "$T/obj.txt" <<'EOF'
import sys, re
t = open(sys.argv[1]).read()
F = float(re.search(r"F = (\S+)", t).group(1))
fr = [float(x) for x in re.findall(r"gyro \d+ (\S+) Hz", t)]
ref = open(sys.argv[2]).read().split()
assert abs(F / float(ref[0]) - 1) < 1e-9, (F, ref[0])
for a, b in zip(fr, ref[1:]):
    assert abs(a - float(b)) < 1e-3, (a, b)
EOF

"$DITHERLAB" model modes "$B" >"$T/modes.txt"
check "modes: 9 modes, 3 dither modes near 490/570/670 Hz" "$PYTHON" - "$T/modes.txt" <<'EOF'
import sys, re
t = open(sys.argv[1]).read()
rows = re.findall(r"^\s+(\d+)\s+([\d.]+)\s+(\w+)\s", t, re.M)
assert len([r for r in rows if int(r[0]) <= 9]) >= 9
ins = [float(x) for x in re.findall(r"in-system\s+([\d.]+) Hz", t)]
assert len(ins) == 3 and all(abs(a - b) < 5 for a, b in zip(ins, (490, 570, 670))), ins
# Table 1 layout: elastic centre at the mean isolator position (5.6, -2.6, 5.8 mm)
assert "elastic centre of the isolators: 5.600 -2.600 5.800 mm" in t
assert "Pxy = 109.0  Pxz = -661.0  Pyz = 355.0" in t
EOF

# Bad input: one line naming FILE:LINE, exit 1; usage errors exit 2.
printf '[imu]\nmass_kg = 9.1\ninertia_kg_mm2 = 1,2\n' >"$T/bad.imu"
check_fails "bad IMU file names FILE:LINE" 1 "bad.imu:3: 'inertia_kg_mm2' needs 9 numbers" \
	"$DITHERLAB" model modes "$T/bad.imu"
sed '/^\[gyros\]/,$d' "$B" >"$T/nogyro.imu"
check "modes of an IMU without gyros: 6 DOF" sh -c '"$0" model modes "$1" | grep -q "6 DOF"' "$DITHERLAB" "$T/nogyro.imu"
check_fails "no gyros, nothing to decouple" 1 "no \[gyro N\] sections" "$DITHERLAB" model peaks "$T/nogyro.imu"
check_fails "missing file" 1 "cannot open" "$DITHERLAB" model modes "$T/nope.imu"
check_fails "unknown sub-command" 2 "not a model sub-command" "$DITHERLAB" model bogus "$B"
check_fails "bad sweep" 2 "step" "$DITHERLAB" model frf "$B" --step 0
check_fails "optimize needs -o" 2 "needs -o" "$DITHERLAB" model optimize "$B"
check_fails "bad --free" 1 "no isolator named '9'" "$DITHERLAB" model optimize "$B" --free x9 -o "$T/x.imu"
check_fails "bad --bounds" 1 "not a free variable" "$DITHERLAB" model optimize "$B" --free x1-4 --bounds z1=1:2 -o "$T/x.imu"
check "no output left behind after failures" test ! -e "$T/x.imu"
"$DITHERLAB" model frf "$B" -o "$T/exists.csv" --fmax 10 --quiet
check_fails "existing output is not overwritten" 1 "exists" "$DITHERLAB" model frf "$B" -o "$T/exists.csv" --fmax 10

# Optimizer: same seed, same layout; at least as good as Table 3; in bounds.
mkdir -p "$T/r1" "$T/r2"
(cd "$T/r1" && "$DITHERLAB" model optimize "$B" --seed 5 --max-global 1500 --max-local 400 -o opt.imu --quiet >out.txt)
(cd "$T/r2" && "$DITHERLAB" model optimize "$B" --seed 5 --max-global 1500 --max-local 400 -o opt.imu --quiet >out.txt)
check "same seed gives the same optimized file" cmp "$T/r1/opt.imu" "$T/r2/opt.imu"
check "the optimized file is a valid IMU description" "$DITHERLAB" model modes "$T/r1/opt.imu"
# Table 3's positions with Table 1's mass properties: the paper's layout on our model.
"$PYTHON" - "$B" "$A" "$T/t3.imu" <<'EOF'
import re, sys
b, a = open(sys.argv[1]).read(), open(sys.argv[2]).read()
pat = r"^\[isolator \d+\]\nposition_mm = .*$"
for x, y in zip(re.findall(pat, b, re.M), re.findall(pat, a, re.M)):
    b = b.replace(x, y)
open(sys.argv[3], "w").write(b)
EOF
"$DITHERLAB" model peaks "$T/t3.imu" >"$T/t3.txt"
"$DITHERLAB" model peaks "$T/r1/opt.imu" >"$T/opt.txt"
check "optimized layout is at least as good as Table 3, within the paper's bounds" \
	"$PYTHON" - "$T/t3.txt" "$T/opt.txt" "$T/r1/opt.imu" <<'EOF'
import sys, re, configparser
F = lambda p: float(re.search(r"F = (\S+)", open(p).read()).group(1))
assert F(sys.argv[2]) <= F(sys.argv[1]), (F(sys.argv[2]), F(sys.argv[1]))
cp = configparser.ConfigParser(inline_comment_prefixes=(";",))
cp.read(sys.argv[3])
for i in range(1, 9):
    x, y, z = map(float, cp[f"isolator {i}"]["position_mm"].split(","))
    if i <= 4:
        assert 80 - 1e-9 <= x <= 100 + 1e-9, (i, x)
    lo, hi = (43, 63) if i in (1, 2, 5, 6) else (-51, -31)
    assert lo - 1e-9 <= z <= hi + 1e-9, (i, z)
EOF
check "README's reading: Table 3 positions move peaks < 0.2 dB; products of inertia drive the change" \
	"$PYTHON" - "$DITHERLAB" "$B" "$A" "$T/t3.imu" <<'EOF'
import sys, subprocess, re, math
out = subprocess.run([sys.argv[1], "model", "peaks"] + sys.argv[2:5], check=True,
                     capture_output=True, text=True).stdout
names = out.splitlines()[1].split()[4:]
ch = [dict(zip(names, map(float, l.split()[2:]))) for l in out.splitlines() if "change (dB)" in l]
after, t3 = ch
assert all(abs(v) < 0.2 for v in t3.values()), t3
# coupled peak ~ product of inertia: Pyz 355 -> 209, Pxz 661 -> 569, Pxy 109 -> 124 kg mm^2
for k, r in (("H_yrz", 209 / 355), ("H_zry", 209 / 355), ("H_xrz", 569 / 661),
             ("H_zrx", 569 / 661), ("H_xry", 124 / 109), ("H_yrx", 124 / 109)):
    assert abs(after[k] - 20 * math.log10(r)) < 0.5, (k, after[k], 20 * math.log10(r))
EOF
check "ISRES and ESCH run too" sh -c '"$0" model optimize "$1" --algorithm isres --max-global 300 --max-local 50 --quiet -o "$2/i.imu" >/dev/null && "$0" model optimize "$1" --algorithm esch --max-global 300 --max-local 0 --free x1-4 --bounds x1-4=85:95 --quiet -o "$2/e.imu" >/dev/null' "$DITHERLAB" "$B" "$T"
check "optimized file records provenance and marks changes" \
	grep -q "written by ditherlab.*model optimize" "$T/r1/opt.imu"
check "Table 3 and Table 4 printed" grep -q "change (dB)" "$T/r1/out.txt"
done_testing
