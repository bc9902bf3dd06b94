#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# OADEV against a numpy implementation of the same estimator (the
# cumulative-sum algorithm of allantools: phase = cumsum of the mean-removed
# rate, then per tau the overlapping second-difference sum): octave taus on
# 1e6 and 1e7 points, all taus on 1e5 points.  Both sides are timed
# in-process, best of N (the shared machine is noisy), on the same data;
# ditherlab with 2 threads and its full output (EDF, noise ID, intervals),
# and also end to end as a process (reading the .npy, printing).  Results
# must agree within 1e-9 relative at every tau.
set -eu
W="$BENCH_DIR/allan"
mkdir -p "$W"
"$PYTHON" - "$W" <<'PY'
import sys, numpy as np
w = sys.argv[1]
rng = np.random.default_rng(2026)
for n in (100000, 1000000, 10000000):
    # a gyro-like series: Earth-rate offset + ARW
    np.save("%s/y%d.npy" % (w, n), 10.0 + 0.03 * rng.standard_normal(n))
PY
cat >"$W/np_oadev.py" <<'PY'
import sys, time, json, numpy as np
def oadev(y, rate, ms):
    x = np.concatenate(([0.0], np.cumsum(y - np.mean(y)))) / rate
    out = []
    for m in ms:
        d2, d1, d0 = x[2 * m:], x[m:], x
        n = min(len(d0), len(d1), len(d2))
        v = d2[:n] - 2 * d1[:n] + d0[:n]
        out.append(np.sqrt(np.sum(v * v) / (2.0 * n)) / m * rate)
    return out
path, kind, reps = sys.argv[1], sys.argv[2], int(sys.argv[3])
y = np.load(path)
n = len(y)
ms = [2 ** k for k in range(64) if 2 ** k < n // 2] if kind == "octave" else list(range(1, (n + 1) // 2))
best = 1e99
for r in range(reps):
    t = time.perf_counter()
    devs = oadev(y, 1.0, ms)
    best = min(best, time.perf_counter() - t)
json.dump({"time": best, "m": ms, "dev": devs}, open(sys.argv[4], "w"))
PY

run_case() {   # n kind reps
	n=$1; kind=$2; reps=$3
	"$PYTHON" "$W/np_oadev.py" "$W/y$n.npy" "$kind" "$reps" "$W/np$n$kind.json"
	t0=$(date +%s.%N)
	"$DITHERLAB" allan "$W/y$n.npy" --dev oadev --taus "$kind" --format csv \
		--no-summary --threads 2 --timing --repeat "$reps" >"$W/dl$n$kind.csv" 2>"$W/dl$n$kind.err"
	t1=$(date +%s.%N)
	"$PYTHON" - "$W" "$n" "$kind" "$t0" "$t1" "$reps" <<'PY'
import sys, json, csv, re
w, n, kind, t0, t1, reps = sys.argv[1], int(sys.argv[2]), sys.argv[3], float(sys.argv[4]), float(sys.argv[5]), int(sys.argv[6])
ref = json.load(open("%s/np%d%s.json" % (w, n, kind)))
rows = [r for r in csv.DictReader(l for l in open("%s/dl%d%s.csv" % (w, n, kind)) if not l.startswith("#"))]
ours_m = [int(r["m"]) for r in rows]
assert ours_m == ref["m"], "tau lists differ: %d vs %d taus" % (len(ours_m), len(ref["m"]))
worst = max(abs(float(r["dev_deg_h"]) / d - 1) for r, d in zip(rows, ref["dev"]))
assert worst < 1e-9, "results differ by %g relative" % worst
t_ours = float(re.search(r"analysis ([0-9.]+) s", open("%s/dl%d%s.err" % (w, n, kind)).read()).group(1))
# the end-to-end process ran the analysis reps times: count one
e2e = (t1 - t0) - (reps - 1) * t_ours
print("| OADEV %s taus, %.0e points (%d taus) | %.1f ms | %.1f ms | %.1fx | %.0f ms, %.1fx | %.1e |" % (
    kind, n, len(ours_m), 1e3 * t_ours, 1e3 * ref["time"], ref["time"] / t_ours,
    1e3 * e2e, ref["time"] / e2e, worst))
PY
}

echo "## Allan deviation (OADEV) against numpy (allantools' cumulative-sum algorithm)"
echo
echo "| case | ditherlab (analysis, 2 threads, with EDF/CI) | numpy (same estimator, no CI) | ratio | ditherlab end to end (process), ratio | max rel. difference |"
echo "|---|---|---|---|---|---|"
run_case 1000000 octave 20
run_case 10000000 octave 3
run_case 100000 all 2
echo
