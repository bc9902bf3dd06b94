#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# t040-gyro-table10.sh - `ditherlab accuracy`: Table 10 of the paper
# reproduced from per-run accuracies equal to the paper's numbers (five
# before/after test pairs, three gyros, 3 h at 1 Hz), trend column and
# summary included; the accuracy figure itself against numpy; result file
# through h5py; bad input.
. "$(dirname "$0")/../lib.sh"

# The paper's Table 10 (deg/h): test, gyro, before, after, trend.
cat >"$T/table10.txt" <<'TAB'
1 1 2.77e-3 2.66e-3 Improvement
1 2 2.83e-3 2.81e-3 Small perturbation
1 3 2.34e-3 1.94e-3 Improvement
2 1 2.84e-3 2.65e-3 Improvement
2 2 2.91e-3 2.93e-3 Small perturbation
2 3 2.31e-3 1.99e-3 Improvement
3 1 2.71e-3 2.54e-3 Improvement
3 2 2.81e-3 2.69e-3 Improvement
3 3 2.11e-3 2.01e-3 Improvement
4 1 2.83e-3 2.68e-3 Improvement
4 2 2.72e-3 2.75e-3 Small perturbation
4 3 2.15e-3 1.98e-3 Improvement
5 1 2.81e-3 2.69e-3 Improvement
5 2 2.88e-3 2.75e-3 Improvement
5 3 2.21e-3 1.93e-3 Improvement
TAB

# Runs whose accuracy (std, N-1, of the 108 non-overlapping 100 s means)
# is exactly the paper's figure: white noise plus a bias, rescaled about
# its mean.  numpy computes the figure independently.
"$PYTHON" - "$T" <<'PY' || exit 1
import sys, numpy as np
T = sys.argv[1]
rows = [l.split(None, 4) for l in open(T + "/table10.txt")]
acc = {}
for t, g, b, a, _ in rows:
    acc[(int(t), int(g), "before")] = float(b)
    acc[(int(t), int(g), "after")] = float(a)
rng = np.random.default_rng(10)
bias = [0.075, 0.11, 0.106]             # Table 6 bias drift, as offsets
def figure(y):
    return np.std(y.reshape(-1, 100).mean(axis=1), ddof=1)
for t in range(1, 6):
    for side in ("before", "after"):
        cols = []
        for g in range(1, 4):
            y = bias[g - 1] + 0.03 * rng.standard_normal(10800)
            y = y.mean() + (y - y.mean()) * acc[(t, g, side)] / figure(y)
            assert abs(figure(y) / acc[(t, g, side)] - 1) < 1e-12
            cols.append(y)
        with open("%s/%s%d.csv" % (T, side, t), "w") as f:
            f.write("time_s,g1,g2,g3\n")
            for i in range(10800):
                f.write("%d,%s\n" % (i, ",".join(repr(c[i]) for c in cols)))
PY

B="$T/before1.csv $T/before2.csv $T/before3.csv $T/before4.csv $T/before5.csv"
A="$T/after1.csv $T/after2.csv $T/after3.csv $T/after4.csv $T/after5.csv"
check "table10 runs" $DITHERLAB accuracy --before $B --after $A --format csv \
	--output "$T/t10.h5"
$DITHERLAB accuracy --before $B --after $A --format csv >"$T/t10.csv" 2>"$T/t10.err"

check "table10 equals the paper, trend column included" "$PYTHON" - "$T" <<'PY'
import sys, csv, io
T = sys.argv[1]
blocks = open(T + "/t10.csv").read().split("\n\n")
def table(text):
    lines = [l for l in text.splitlines() if l and not l.startswith("#")]
    return list(csv.DictReader(io.StringIO("\n".join(lines))))
t10 = table(blocks[1])
paper = [l.rstrip("\n").split(None, 4) for l in open(T + "/table10.txt")]
assert len(t10) == 15, len(t10)
for row, (t, g, b, a, trend) in zip(t10, paper):
    assert row["test"] == t and row["gyro"] == "g" + g, row
    assert abs(float(row["before_deg_h"]) - float(b)) < 1e-9, (row, b)
    assert abs(float(row["after_deg_h"]) - float(a)) < 1e-9, (row, a)
    assert row["trend"] == trend, (row, trend)
summ = table(blocks[2])
assert [r["improvement"] for r in summ] == ["5", "2", "5"], summ
assert [r["small_perturbation"] for r in summ] == ["0", "3", "0"], summ
assert [r["degradation"] for r in summ] == ["0", "0", "0"], summ
assert "# 12 improvement, 3 small perturbation, 0 degradation of 15" in blocks[2]
acc = table(blocks[0])
assert len(acc) == 30 and all(r["windows"] == "108" for r in acc)
# per-run accuracy to 7 digits, the chi-square interval for 107 dof
r = acc[0]
assert abs(float(r["accuracy_deg_h"]) - 2.77e-3) < 5e-10
assert abs(float(r["lo_deg_h"]) / 2.77e-3 - 0.9381121) < 1e-6
assert abs(float(r["hi_deg_h"]) / 2.77e-3 - 1.0760084) < 1e-6
PY

check "result file through h5py" "$PYTHON" - "$T" <<'PY'
import sys, h5py
T = sys.argv[1]
with h5py.File(T + "/t10.h5", "r") as f:
    p = f["provenance"].attrs   # formats/provenance.md
    assert p["ditherlab_version"] and p["created_utc"] and p["source_kind"] == b"accuracy"
    assert b"--before" in p["command_line"]
    files, shas = p["source_file"].decode().split("\n"), p["source_sha256"].decode().split("\n")
    assert len(files) == 10 and len(shas) == 10 and all(len(h) == 64 for h in shas), (files, shas)
    g = [k for k in f if "Table 10)" in k][0]
    trend = [t.decode() for t in f[g]["trend"][:]]
    assert trend.count("Improvement") == 12 and trend.count("Small perturbation") == 3
    assert abs(f[g]["before_deg_h"][0] - 2.77e-3) < 1e-9
PY

# threshold: at 2e-4 only g3 of tests 1, 2, 5 improved by that much
n=$($DITHERLAB accuracy --before $B --after $A --threshold 2e-4 --format csv 2>/dev/null |
	grep -c ',Improvement$')
[ "$n" = 3 ] && ok "threshold option" || not_ok "threshold option ($n)"

# degradation: swap before and after; 2.01 -> 2.11 is worse by exactly
# the threshold, not beyond it, so 11 of the 12 become Degradation
n=$($DITHERLAB accuracy --before $A --after $B --format csv 2>/dev/null | grep -c ',Degradation$')
[ "$n" = 11 ] && ok "degradation when worse" || not_ok "degradation when worse ($n)"

# span: the first hour is 36 windows
$DITHERLAB accuracy "$T/before1.csv" --gyro g2 --span 0:3600 --format json >"$T/span.json" 2>/dev/null
check "span rows" "$PYTHON" -c "
import json; d = json.load(open('$T/span.json'))
rows = d['tables'][0]['rows']
assert [r['span_s'] for r in rows] == ['0:10800', '0:3600'], rows
assert rows[1]['windows'] == 36 and rows[0]['windows'] == 108
"

# bad input
printf 'g1\n1.0\n2.0\nabc\n' >"$T/bad.csv"
check_fails "bad value names file and line" 1 'bad\.csv:4: column 1' \
	$DITHERLAB accuracy "$T/bad.csv"
check_fails "before/after must pair" 2 'compared in pairs' \
	$DITHERLAB accuracy --before $B --after "$T/after1.csv"
check_fails "missing file" 1 'nope\.csv' $DITHERLAB accuracy "$T/nope.csv"
printf '1\n2\nnan\n4\n' >"$T/short.txt"
check_fails "too short for two windows" 1 'short\.txt: col1: 1 whole 2 s windows' \
	$DITHERLAB accuracy "$T/short.txt" --accuracy-window 2
check_fails "bad span" 2 'span' $DITHERLAB accuracy "$T/before1.csv" --span 5:1
done_testing
