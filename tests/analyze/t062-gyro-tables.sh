#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t062-gyro-tables.sh - gyro tables that were silently short, rounded or
# unclear (issue 11): `allan --taus` names each tau the series cannot
# support (warning) and fails when none is left (it printed an empty
# table, exit 0); `accuracy` on a run shorter than two windows says which
# --window would do; the HDF5 outputs of `allan` and `accuracy` hold full
# precision (checked against numpy to 1e-12, where the printed tables
# have 7 digits); multi-file `allan` headings name the file; the default
# confidence is shown as erf(1/sqrt 2), not 0.6827; a noise term the fit
# does not resolve is "not resolved" (NaN in HDF5, null in JSON), not 0.
. "$(dirname "$0")/../lib.sh"
cd "$T" || exit 1
"$PYTHON" - <<'PY' || exit 1
import numpy as np
r = np.random.default_rng(11)
np.savetxt("a.txt", r.normal(0.3, 0.05, 3000), fmt="%.17g")
np.savetxt("b.txt", r.normal(-0.1, 0.04, 3000), fmt="%.17g")
np.savetxt("short.txt", r.normal(0, 0.05, 60), fmt="%.17g")
PY

"$DITHERLAB" allan a.txt --taus 1,10,2000,5000 --no-summary --format csv >taus.csv 2>taus.err
st=$?
if [ $st = 0 ] && grep -q "a.txt: col1: oadev at tau 2000 s: no term" taus.err &&
   grep -q "a.txt: col1: oadev at tau 5000 s: no term" taus.err &&
   [ "$(grep -c 'no term' taus.err)" = 2 ]; then ok "allan --taus warns for each tau left out"; else
	not_ok "allan --taus warns for each tau left out"; sed 's/^/# /' taus.err; fi
check_fails "allan --taus with no tau the series supports fails" 1 \
	"a.txt: col1: oadev: no tau the series supports" "$DITHERLAB" allan a.txt --taus 5000

check_fails "accuracy on 60 s suggests an --accuracy-window" 1 \
	"short.txt: col1: 0 whole 100 s windows without a gap in 60 s: the accuracy needs 2; use --accuracy-window 30 or shorter" \
	"$DITHERLAB" accuracy short.txt

"$DITHERLAB" accuracy a.txt b.txt --output acc.h5 >acc.md 2>/dev/null || exit 1
"$DITHERLAB" allan a.txt b.txt --taus 1,10,100 --output allan.h5 --format json >allan.json 2>/dev/null || exit 1
"$DITHERLAB" allan a.txt b.txt --taus 1,10,100 >allan.md 2>/dev/null || exit 1
"$PYTHON" - <<'PY' && ok "HDF5 outputs hold full precision (numpy, 1e-12)" || not_ok "HDF5 outputs hold full precision (numpy, 1e-12)"
import h5py, numpy as np, sys
ok = True
ys = [np.loadtxt(n) for n in ("a.txt", "b.txt")]
with h5py.File("acc.h5") as f:
    g = f[[k for k in f if "Gyro accuracy" in k][0]]
    for i, y in enumerate(ys):
        ref = y.reshape(-1, 100).mean(axis=1).std(ddof=1)
        ok &= abs(g["accuracy_deg_h"][i] - ref) <= 1e-12 * ref
        ok &= abs(g["bias_deg_h"][i] - y.mean()) <= 1e-12 * abs(y.mean())
def oadev(y, m):
    x = np.concatenate(([0], np.cumsum(y - y.mean())))
    d = x[2*m:] - 2 * x[m:-m] + x[:-2*m]
    return np.sqrt((d**2).sum() / (2 * m * m * len(d)))
with h5py.File("allan.h5") as f:
    for i, y in enumerate(ys):
        g = f[[k for k in f if "oadev" in k][i]]
        for j, m in enumerate((1, 10, 100)):
            ok &= abs(g["dev_deg_h"][j] - oadev(y, m)) <= 1e-12 * oadev(y, m)
            ok &= g["tau_s"][j] == m
sys.exit(0 if ok else 1)
PY
if grep -q "^## a.txt col1 noise coefficients" allan.md && grep -q "^## b.txt col1 noise coefficients" allan.md; then
	ok "noise-coefficient headings name the file"; else not_ok "noise-coefficient headings name the file"; grep '^##' allan.md | sed 's/^/# /'; fi
conf=$("$PYTHON" -c "import math; print('%.7g' % (100 * math.erf(2 ** -0.5)))")
if grep -q "at $conf % (1 sigma, erf(1/sqrt 2)) confidence" acc.md && grep -q "at $conf % (1 sigma" allan.md; then
	ok "the default confidence is shown as $conf % (erf(1/sqrt 2))"; else
	not_ok "the default confidence is shown as $conf % (erf(1/sqrt 2))"; grep -h confidence acc.md allan.md | sed 's/^/# /'; fi
"$PYTHON" - <<'PY' && ok "unresolved noise terms: 'not resolved', NaN in HDF5, null in JSON" || not_ok "unresolved noise terms: 'not resolved', NaN in HDF5, null in JSON"
import h5py, json, math, sys
summ = [l for l in open("allan.md") if l.startswith("| a.txt | col1 |")][0].split("|")
j = json.load(open("allan.json"))
row = [t for t in j["tables"] if t["title"].startswith("Gyro summary")][0]["rows"][0]
with h5py.File("allan.h5") as f:
    g = f[[k for k in f if "Gyro summary" in k][0]]
    bi = g["bias_instability_deg_h"][0]
# white noise: the fit puts no weight on bias instability or RRW
ok = summ[4].strip() == "not resolved" and summ[6].strip() == "not resolved"
ok &= row["bias_instability_deg_h"] is None and math.isnan(bi)
ok &= abs(row["arw_deg_rt_h"] - 0.05 / 60) < 0.1 * 0.05 / 60   # sigma sqrt(tau0) / 60
sys.exit(0 if ok else 1)
PY
done_testing
