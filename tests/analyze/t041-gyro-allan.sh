#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# t041-gyro-allan.sh - `ditherlab allan` end to end: the NBS 1000-point
# set as a text file against the published values (all seven deviations),
# run-file input from `ditherlab synth` (a gap, three gyros) with the
# gyro's ARW recovered, formats (csv/json/HDF5 through h5py), and errors.
. "$(dirname "$0")/../lib.sh"

# NBS-14 1000-point data from its generator (SP 1065), one value per line
"$PYTHON" - "$T/nbs.txt" <<'PY'
import sys
n, out = 1234567890, []
for i in range(1000):
    out.append(repr(n / 2147483647.0))
    n = (16807 * n) % 2147483647
open(sys.argv[1], "w").write("\n".join(out) + "\n")
PY
check "nbs text input, all deviations" $DITHERLAB allan "$T/nbs.txt" \
	--dev adev,oadev,mdev,tdev,hdev,ohdev,totdev --taus 1,10,100 --format json \
	--no-summary --output "$T/nbs.h5"
$DITHERLAB allan "$T/nbs.txt" --dev adev,oadev,mdev,tdev,hdev,ohdev,totdev \
	--taus 1,10,100 --format json --no-summary >"$T/nbs.json" 2>/dev/null
check "nbs values to the published digits" "$PYTHON" - "$T" <<'PY'
import sys, json, h5py
T = sys.argv[1]
pub = {"adev": (2.922319e-01, 9.965736e-02, 3.897804e-02),
       "oadev": (2.922319e-01, 9.159953e-02, 3.241343e-02),
       "mdev": (2.922319e-01, 6.172376e-02, 2.170921e-02),
       "tdev": (1.687202e-01, 3.563623e-01, 1.253382e+00),
       "hdev": (2.943883e-01, 1.052754e-01, 3.910860e-02),
       "ohdev": (2.943883e-01, 9.581083e-02, 3.237638e-02),
       "totdev": (2.922319e-01, 9.134743e-02, 3.406530e-02)}
d = json.load(open(T + "/nbs.json"))
p = d["provenance"]   # formats/provenance.md
assert p["ditherlab_version"] and p["source_kind"] == "allan" and "--dev" in p["command_line"]
assert len(p["source_file"]) == len(p["source_sha256"]) == 1 and len(p["source_sha256"][0]) == 64
seen = set()
for t in d["tables"]:
    dev = t["title"].split()[-1]
    seen.add(dev)
    vals = [r["dev_deg_h"] for r in t["rows"]]
    assert [r["tau_s"] for r in t["rows"]] == [1, 10, 100], t["rows"]
    for v, p in zip(vals, pub[dev]):   # 7 published digits
        assert abs(v / p - 1) < 2e-6, (dev, v, p)
    for r in t["rows"]:
        assert r["lo_deg_h"] < r["dev_deg_h"] < r["hi_deg_h"] and r["edf"] > 0
assert seen == set(pub), seen
with h5py.File(T + "/nbs.h5", "r") as f:
    g = [k for k in f if k.endswith(" mdev")][0]
    assert abs(f[g]["dev_deg_h"][1] - 6.172376e-02) < 1e-8
PY

# a run file with three gyros and a 30 s gap on gyro 2
$DITHERLAB synth --channels "$SRC/testdata/paper-imu.channels" -o "$T/run.h5" \
	--duration 2000 --rate 64 --gap g2:500:30 -q >/dev/null 2>&1
check "run file, csv" $DITHERLAB allan "$T/run.h5" --format csv --taus decade
$DITHERLAB allan "$T/run.h5" --format csv --taus decade >"$T/run.csv" 2>"$T/run.err"
grep -q "g2: 30 of 2000 samples missing" "$T/run.err" && ok "gap warned with count" ||
	not_ok "gap warned with count"
check "arw of the synthetic gyros near Table 6" "$PYTHON" - "$T/run.csv" <<'PY'
import sys, csv, io
text = open(sys.argv[1]).read()
blocks = [b for b in text.split("\n\n") if b.strip()]
summ = [b for b in blocks if "bias_instability_deg_h" in b][0]
rows = list(csv.DictReader(io.StringIO("\n".join(l for l in summ.splitlines() if not l.startswith("#")))))
assert [r["gyro"] for r in rows] == ["g1", "g2", "g3"], rows
# synth's defaults are the paper's Table 6 ARW: 0.00065, 0.00057, 0.00041
for r, arw in zip(rows, (0.00065, 0.00057, 0.00041)):
    assert abs(float(r["arw_deg_rt_h"]) / arw - 1) < 0.06, (r, arw)
g2 = [b for b in blocks if b.startswith("# %s g2 oadev" % sys.argv[1].replace(".csv", ".h5"))][0]
assert "30 missing, 2 gap-free segments" in g2
PY

check_fails "unknown deviation" 2 "unknown deviation 'xdev'" $DITHERLAB allan "$T/nbs.txt" --dev xdev
check_fails "tau not a multiple" 1 'tau 1.5 s is not a multiple' \
	$DITHERLAB allan "$T/nbs.txt" --taus 1.5
check_fails "no input" 2 'no input' $DITHERLAB allan
printf 'x\n' >"$T/empty.csv"
check_fails "header only" 1 'empty\.csv: no data lines' $DITHERLAB allan "$T/empty.csv"
check_fails "unknown gyro" 1 "no gyro 'g7'" $DITHERLAB allan "$T/run.h5" --gyro g7
$DITHERLAB allan "$T/nbs.txt" --output "$T/nbs.h5" >/dev/null 2>&1
[ $? = 1 ] && ok "existing output needs --force" || not_ok "existing output needs --force"
done_testing
