#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t060-gyro-inputs.sh - gyro series inputs that used to be read wrongly or
# refused (issue 11): quoted CSV fields, a TSV whose last field is empty
# (a missing sample), a 3-D .npy array (refused, not read as 2-D), and a
# damaged or non-HDF5 .h5 file (refused as not HDF5, not parsed as text).
# Values are checked against numpy reading the same files.
. "$(dirname "$0")/../lib.sh"
cd "$T" || exit 1

"$PYTHON" - <<'PY' || exit 1
import numpy as np
rng = np.random.default_rng(7)
a = rng.normal(0.01, 0.003, (400, 2))
with open("quoted.csv", "w") as f:
    f.write('"time","g1","g2"\n')
    for i, (x, y) in enumerate(a):
        f.write('"%d","%.17g","%.17g"\n' % (i, x, y))
with open("empty-last.tsv", "w") as f:
    f.write("g1\tg2\n")
    for i, (x, y) in enumerate(a):
        f.write("%.17g\t%s\n" % (x, "" if i % 50 == 7 else "%.17g" % y))
b = a.copy(); b[7::50, 1] = np.nan
np.save("ref-tsv.npy", b)
np.save("cube.npy", rng.normal(size=(2, 3, 4)))
open("hello.h5", "w").write("hello\n1\n2\n")
PY

# bias (mean rate) and valid-sample counts, as numpy computes them
"$DITHERLAB" accuracy quoted.csv --accuracy-window 10 --format csv >q.csv 2>q.err
check "quoted CSV fields are read" test -s q.csv
"$DITHERLAB" accuracy empty-last.tsv --accuracy-window 10 --format csv >e.csv 2>e.err
check "a TSV with an empty last field is read" test -s e.csv
"$PYTHON" - <<'PY' && ok "quoted CSV and TSV values equal numpy's" || not_ok "quoted CSV and TSV values equal numpy's"
import csv, numpy as np, sys
def rows(path):
    lines = [l for l in open(path) if not l.startswith("#")]
    return list(csv.DictReader(lines))
ok = True
a = np.genfromtxt("quoted.csv", delimiter=",", skip_header=1, converters={k: (lambda s: float(s.strip(b'"'))) for k in range(3)})
a = np.array([list(r) for r in a])[:, 1:]
for r, g in zip(rows("q.csv"), range(2)):
    ok &= abs(float(r["bias_deg_h"]) - a[:, g].mean()) <= 1e-6 * abs(a[:, g].mean())
    ok &= r["windows"] == "40"
b = np.load("ref-tsv.npy")
for r, g in zip(rows("e.csv"), range(2)):
    m = np.nanmean(b[:, g])
    ok &= abs(float(r["bias_deg_h"]) - m) <= 1e-6 * abs(m)
# gyro 2 lost one sample in 8 of the 40 windows
ok &= [r["gapped_windows"] for r in rows("e.csv")] == ["0", "8"]
sys.exit(0 if ok else 1)
PY

check_fails "a 3-D .npy is refused, naming its shape" 1 "cube.npy: .npy shape \(2, 3, 4\)" \
	"$DITHERLAB" allan cube.npy
check_fails "a text file named .h5 is refused as not HDF5 (accuracy)" 1 \
	"hello.h5: not an HDF5 file" "$DITHERLAB" accuracy hello.h5
check_fails "a text file named .h5 is refused as not HDF5 (allan)" 1 \
	"hello.h5: not an HDF5 file" "$DITHERLAB" allan hello.h5
"$DITHERLAB" synth --channels "$SRC/testdata/paper-imu.channels" --duration 300 --rate 8 \
	-q -o run.h5 || exit 1
cp run.h5 damaged.h5
printf 'hello\n1\n2\n' | dd of=damaged.h5 conv=notrunc status=none
check_fails "a run file with its signature overwritten is refused as not HDF5" 1 \
	"damaged.h5: not an HDF5 file" "$DITHERLAB" accuracy damaged.h5
done_testing
