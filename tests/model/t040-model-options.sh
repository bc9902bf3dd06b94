#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t040-model-options.sh - what `ditherlab model` promises in its help and
# prints: every example of `help model` runs as written; simulate takes -q,
# --scenario-out and a dither switched off (the run then carries no tone at
# that gyro's frequency, read back with h5py); frf labels every line of a
# fine grid with its own frequency; modes gives full precision in json/csv
# (checked against the numpy reference model); the optimizer names NLopt's
# results and the variables it left on a bound; peaks states its dB reference.
. "$(dirname "$0")/../lib.sh"
B=$SRC/testdata/paper-imu-before.imu
CH=$SRC/testdata/paper-imu.channels
REF=$SRC/tests/model/refmodel.py

# Every example of the help, run from the source tree with its outputs in $T.
"$DITHERLAB" help model >"$T/help.txt"
"$PYTHON" - "$T/help.txt" "$T" >"$T/examples.sh" <<'EOF'
import sys, re, shlex
t = open(sys.argv[1]).read().split("examples:")[1].replace("\\\n", " ")
for line in t.splitlines():
    w = shlex.split(line)
    if not w or w[0] != "ditherlab":
        continue
    for i in range(len(w) - 1):   # outputs go to the scratch directory
        if w[i] == "-o":
            w[i + 1] = sys.argv[2] + "/" + w[i + 1]
    print(" ".join(shlex.quote(x) for x in w[1:]))
EOF
# the examples' run (torque, fit): a short run of the demo's before build,
# beside the source tree's testdata
mkdir "$T/ex" && ln -s "$SRC/testdata" "$T/ex/testdata"
"$DITHERLAB" synth -q --channels "$CH" --scenario "$SRC/testdata/paper-before.scenario" \
	--duration 8 -o "$T/ex/before.h5"
n=0
while read -r args; do
	n=$((n + 1))
	eval "set -- $args"
	check "help model example $n runs: ditherlab $*" sh -c 'cd "$0" && "$@" --quiet >/dev/null' \
		"$T/ex" "$DITHERLAB" "$@"
done <"$T/examples.sh"
check "help model has 8 examples" test "$n" = 8
check "help model documents --scenario-out and -q" sh -c 'grep -q -- "--scenario-out FILE" "$0" && grep -q -- "-q, --quiet" "$0"' "$T/help.txt"

# simulate: -q, --dither-torque G:0 switches gyro 2 off, --scenario-out.
check "simulate -q with gyro 2 switched off" "$DITHERLAB" model simulate "$B" --channels "$CH" \
	--duration 4 --noise 0 --dither-torque g2:0 -q -o "$T/off.h5" --scenario-out "$T/off.scenario"
check_fails "a negative torque is refused" 2 "must be >= 0" "$DITHERLAB" model simulate "$B" \
	--channels "$CH" --dither-torque g2:-1 -o "$T/neg.h5"
check "the run has gyros 1 and 3's tones and none of gyro 2's (h5py, least squares)" \
	"$PYTHON" - "$T/off.h5" "$B" "$SRC/tests/model" <<'EOF'
import sys, numpy as np, h5py
sys.path.insert(0, sys.argv[3])
import refmodel
f = h5py.File(sys.argv[1], "r")
x = f["accel/counts"][:] * f["accel/conversion"][:] + f["accel/offset"][:]
fs = f["accel"].attrs["sample_rate_Hz"]
fd = refmodel.Imu(sys.argv[2]).dither_freqs()
t = np.arange(x.shape[0]) / fs
A = np.column_stack([g(2 * np.pi * fk * t) for fk in fd for g in (np.cos, np.sin)])
c, *_ = np.linalg.lstsq(A, x, rcond=None)
amp = np.hypot(c[0::2], c[1::2])          # gyro x channel
assert amp[1].max() < 1e-6 * amp.max(), amp[1].max()
assert amp[0].min() > 1e-3 and amp[2].min() > 1e-3, (amp[0].min(), amp[2].min())
EOF
check "the scenario holds 2 x 24 tones" test "$(grep -c '^\[tone ' "$T/off.scenario")" = 48

# frf: a 1e-4 Hz grid keeps its digits (6 significant digits made it 493.82 x4).
"$DITHERLAB" model frf "$B" --fmin 493.8203 --fmax 493.8206 --step 0.0001 -q -o "$T/fine.csv"
check "frf labels each line of a fine grid with its frequency" \
	test "$(grep -v '^[#f]' "$T/fine.csv" | cut -d, -f1 | tr '\n' ' ')" = "493.8203 493.8204 493.8205 493.8206 "
"$DITHERLAB" model frf "$B" --fmin 100 --fmax 100.2 --step 0.05 --format json -q -o "$T/fine.json"
check "frf json f_Hz as asked" "$PYTHON" -c '
import json, sys
assert json.load(open(sys.argv[1]))["f_Hz"] == [100, 100.05, 100.1, 100.15, 100.2]' "$T/fine.json"

# modes: json and csv at full precision, equal to numpy's eigenproblem.
"$DITHERLAB" model modes "$B" --format json -o "$T/modes.json"
"$DITHERLAB" model modes "$B" --format csv -o "$T/modes.csv"
"$PYTHON" "$REF" objective "$B" >"$T/obj.txt"
check "modes json: in-system dither frequencies equal numpy's to 1e-10" "$PYTHON" - "$T/modes.json" "$T/obj.txt" <<'EOF'
import sys, json
j = json.load(open(sys.argv[1]))
t = {x["title"]: x for x in j["tables"]}
rows = t["dither modes"]["rows"]
ref = [float(v) for v in open(sys.argv[2]).read().split()[1:]]
for r, f in zip(rows, ref):
    assert abs(r["in_system_Hz"] / f - 1) < 1e-10, (r["in_system_Hz"], f)
assert len(t["modes"]["rows"]) == 9 and len(t["mode shapes"]["rows"]) == 9
q = {r["quantity"]: r["value"] for r in t["decoupling"]["rows"]}
assert abs(q["eq25_Pxy"] * 1e6 - 109.0) < 1e-6, q["eq25_Pxy"]
EOF
check "modes csv: the same numbers" "$PYTHON" - "$T/modes.csv" "$T/modes.json" <<'EOF'
import sys, json, csv
j = json.load(open(sys.argv[2]))
rows = [r for r in csv.reader(open(sys.argv[1])) if r and not r[0].startswith("#")]
f = [float(r[1]) for r in rows[1:10]]
assert f == [r["f_Hz"] for r in j["tables"][0]["rows"]], f
EOF
check_fails "modes --format bad" 2 "text, csv, json" "$DITHERLAB" model modes "$B" --format xml

# optimize: NLopt results by name, every variable left on a bound named.
"$DITHERLAB" model optimize "$B" --max-global 300 --max-local 60 -q -o "$T/o.imu" >"$T/o.txt" 2>"$T/o.err"
check "optimize names NLopt's results" grep -q "NLopt: global stage NLOPT_MAXEVAL_REACHED" "$T/o.txt"
check "optimize warns naming the variables on bounds" "$PYTHON" - "$T/o.err" "$T/o.imu" <<'EOF'
import sys, re, configparser
w = open(sys.argv[1]).read()
m = re.search(r"warning: (\d+) of 12 variables ended on a bound: (.*); the optimum", w)
assert m, w
named = dict(re.findall(r"(\w\d) = (-?[\d.]+) mm", m.group(2)))
cp = configparser.ConfigParser(inline_comment_prefixes=(";",))
cp.read(sys.argv[2])
bounds = {"x": (80, 100), "z": None}
on = set()
for i in range(1, 9):
    x, y, z = map(float, cp[f"isolator {i}"]["position_mm"].split(","))
    zlo, zhi = (43, 63) if i in (1, 2, 5, 6) else (-51, -31)
    if i <= 4 and min(abs(x - 80), abs(x - 100)) < 1e-4:
        on.add(f"x{i}")
    if min(abs(z - zlo), abs(z - zhi)) < 1e-4:
        on.add(f"z{i}")
assert set(named) == on and int(m.group(1)) == len(on), (named, on)
EOF
check "peaks states its dB reference" sh -c '"$0" model peaks "$1" | grep -q "dB re 1 rad/(N m)"' "$DITHERLAB" "$B"
done_testing
