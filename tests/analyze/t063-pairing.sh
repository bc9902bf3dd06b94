#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t063-pairing.sh - what is compared with what (issue 11).  Gyros pair by
# sensitive axis, not by position: with two channel tables whose gyros'
# axes and dither frequencies are swapped, `accuracy --before/--after` and
# `report` compare the y gyro with the y gyro (checked against accuracies
# computed with numpy from /rlg read by h5py).  Runs pair by test number
# when they carry one (given in the other order they still pair test with
# test, and Table 10's test column shows the runs' numbers); a run whose
# label names the other side is warned about by accuracy, report, peaks;
# peaks warns when its two runs are of different tests.
. "$(dirname "$0")/../lib.sh"
export DITHERLAB_FFTW_WISDOM="$T/fftw-wisdom"
CH="$SRC/testdata/paper-imu.channels"
cd "$T" || exit 1
# the same IMU with gyros 1 and 2 swapped: g1 on x at 570 Hz, g2 on y at 490 Hz
"$PYTHON" - "$CH" <<'PY' || exit 1
import re, sys
t = open(sys.argv[1]).read()
t = t.replace("[gyro 1]\naxis = y\ndither_Hz = 490", "[gyro 1]\naxis = @X\ndither_Hz = @570")
t = t.replace("[gyro 2]\naxis = x\ndither_Hz = 570", "[gyro 2]\naxis = y\ndither_Hz = 490")
t = t.replace("@X", "x").replace("@570", "570")
assert t.count("axis = x") >= 1 and "[gyro 1]\naxis = x" in t
open("swapped.channels", "w").write(t)
PY
syn() { "$DITHERLAB" synth --duration 1000 --rate 8 -q "$@" || exit 1; }
syn --channels "$CH" --seed 1 --label before --test-number 7 --gyro-terms g1:arw=0.004 --gyro-terms g2:arw=0.0005 -o b7.h5
syn --channels "$CH" --seed 2 --label before --test-number 9 --gyro-terms g1:arw=0.004 --gyro-terms g2:arw=0.0005 -o b9.h5
syn --channels swapped.channels --seed 3 --label after --test-number 7 --gyro-terms g1:arw=0.0006 --gyro-terms g2:arw=0.003 -o a7.h5
syn --channels swapped.channels --seed 4 --label after --test-number 9 --gyro-terms g1:arw=0.0006 --gyro-terms g2:arw=0.003 -o a9.h5

# after runs given in the other order: still test 7 with 7, 9 with 9
"$DITHERLAB" accuracy --before b7.h5 b9.h5 --after a9.h5 a7.h5 --format csv >t10.csv 2>acc.err
check "accuracy with swapped gyro tables and runs in another order" test -s t10.csv
"$DITHERLAB" report --before b7.h5 b9.h5 --after a9.h5 a7.h5 --quiet -o r.html 2>rep.err
check "report with swapped gyro tables and runs in another order" test -s r.html
cat >pair.py <<'PY'
import csv, h5py, numpy as np, re, sys
from html.parser import HTMLParser
def acc(path):
    """accuracy per gyro axis, numpy from /rlg (h5py)"""
    with h5py.File(path) as f:
        g = f["rlg/gyros"][...]
        rate = f["rlg"].attrs["rate_Hz"]
        out = {}
        for k in range(len(g)):
            y = np.where(f["rlg/valid"][:, k] == 1,
                         f["rlg/counts"][:, k] * g["scale_arcsec_per_count"][k] * rate, np.nan)
            m = y[: len(y) // 100 * 100].reshape(-1, 100).mean(axis=1)
            out[g["axis"][k].decode()] = (g["name"][k].decode(), m.std(ddof=1))
    return out
def table10_csv(path):
    lines = open(path).read().split("\n\n")
    block = [b for b in lines if b.startswith("# Repeatability")][0]
    return [r for r in csv.reader(l for l in block.splitlines() if not l.startswith("#"))][1:]
class T(HTMLParser):
    def __init__(s):
        super().__init__(); s.rows, s.on, s.cell = [], False, None
    def handle_starttag(s, tag, a):
        a = dict(a)
        if tag == "table": s.on = a.get("id") == "table10"
        if s.on and tag == "tr": s.rows.append([])
        if s.on and tag == "td": s.cell = ""
    def handle_data(s, d):
        if s.cell is not None: s.cell += d
    def handle_endtag(s, tag):
        if tag == "td" and s.cell is not None: s.rows[-1].append(s.cell.strip()); s.cell = None
        if tag == "table": s.on = False
which = sys.argv[1]
if which == "csv":
    rows = table10_csv("t10.csv")
else:
    p = T(); p.feed(open("r.html").read()); rows = [r for r in p.rows if r]
ref = {t: (acc("b%s.h5" % t), acc("a%s.h5" % t)) for t in ("7", "9")}
ok = len(rows) == 6
for test, gyro, before, after, *_ in rows:
    b, a = ref[test]
    bname = gyro.split(" / ")[0]
    axis = [x for x in b if b[x][0] == bname][0]
    ok &= abs(float(before) - b[axis][1]) <= 1e-4 * b[axis][1]
    ok &= abs(float(after) - a[axis][1]) <= 1e-4 * a[axis][1]
    ok &= gyro == (bname if a[axis][0] == bname else "%s / %s" % (bname, a[axis][0]))
    print("#", test, gyro, axis, before, after, "%.4e %.4e" % (b[axis][1], a[axis][1]))
ok &= sorted(set(r[0] for r in rows)) == ["7", "9"]
sys.exit(0 if ok else 1)
PY
"$PYTHON" pair.py csv >pair-csv.out 2>&1 && ok "accuracy pairs gyros by axis and runs by test number (numpy)" ||
	{ not_ok "accuracy pairs gyros by axis and runs by test number (numpy)"; cat pair-csv.out | head; }
"$PYTHON" pair.py html >pair-html.out 2>&1 && ok "report Table 10 pairs gyros by axis and runs by test number (numpy)" ||
	{ not_ok "report Table 10 pairs gyros by axis and runs by test number (numpy)"; cat pair-html.out | head; }

# numbering that goes on across the builds (after runs are tests 4, 5): in order, warned
syn --channels "$CH" --seed 21 --label after --test-number 4 -o a4.h5
syn --channels "$CH" --seed 22 --label after --test-number 5 -o a5.h5
"$DITHERLAB" accuracy --before b7.h5 b9.h5 --after a4.h5 a5.h5 --format csv >t45.csv 2>t45.err
if grep -q "share no test number (b7.h5 is test 7, a4.h5 test 4): paired in the order given" t45.err &&
   grep -q "^7 / 4,g1," t45.csv && grep -q "^9 / 5,g3," t45.csv; then
	ok "runs numbered on across builds pair in order, with a warning and both numbers"; else
	not_ok "runs numbered on across builds pair in order, with a warning and both numbers"
	sed 's/^/# /' t45.err; grep '/' t45.csv | sed 's/^/# /' | head -3; fi

# gyros that cannot pair by axis (two on x): refused with both descriptions
"$DITHERLAB" synth --channels swapped.channels --duration 1000 --rate 8 -q --seed 8 -o q2.h5 || exit 1
"$PYTHON" -c "
import h5py
with h5py.File('q2.h5', 'r+') as f:
    g = f['rlg/gyros'][...]; g['axis'][2] = b'x'; f['rlg/gyros'][...] = g" || exit 1
check_fails "gyros that do not pair by axis are refused, naming both" 1 \
	"b7.h5 and q2.h5: the gyros do not pair by sensitive axis: b7.h5 has g1 \(y axis, 490 Hz\), g2 \(x axis, 570 Hz\), g3 \(z axis, 670 Hz\); q2.h5 has g1 \(x axis, 570 Hz\), g2 \(y axis, 490 Hz\), g3 \(x axis, 670 Hz\)" \
	"$DITHERLAB" accuracy --before b7.h5 --after q2.h5
check_fails "runs whose test numbers match only in part are refused" 1 \
	"b9.h5 is test 9, but no after run is \(the after runs are tests 7, 4\)" \
	"$DITHERLAB" accuracy --before b7.h5 b9.h5 --after a7.h5 a4.h5

# labels that contradict the side; runs of different tests
check_fails "accuracy warns when an after run's label says before" 0 \
	"b7.h5: given as an after run, but its label is 'before'" \
	"$DITHERLAB" accuracy --before a7.h5 --after b7.h5
check_fails "report warns when a before run's label says after" 0 \
	"a7.h5: given as a before run, but its label is 'after'" \
	"$DITHERLAB" report --before a7.h5 --after b7.h5 --quiet -o r2.html
syn --channels "$CH" --seed 1 --label before --test-number 1 --duration 8 --rate 2048 -o vb1.h5
syn --channels "$CH" --seed 2 --label after --test-number 2 --duration 8 --rate 2048 -o va2.h5
"$DITHERLAB" peaks va2.h5 vb1.h5 --quiet >/dev/null 2>peaks.err
if grep -q "va2.h5: given as the before input, but its label is 'after'" peaks.err &&
   grep -q "vb1.h5: given as the after input, but its label is 'before'" peaks.err &&
   grep -q "va2.h5 is test 2 but vb1.h5 is test 1" peaks.err; then
	ok "peaks warns about inputs the wrong way round and of different tests"; else
	not_ok "peaks warns about inputs the wrong way round and of different tests"; sed 's/^/# /' peaks.err; fi
# report: vibration pairs by test number too (after runs given 2, 1)
syn --channels "$CH" --seed 3 --label before --test-number 2 --duration 8 --rate 2048 -o vb2.h5
syn --channels "$CH" --seed 4 --label after --test-number 1 --duration 8 --rate 2048 -o va1.h5
"$DITHERLAB" report --before vb1.h5 vb2.h5 --after va2.h5 va1.h5 --no-gyro --quiet -o v.html 2>/dev/null
if grep -q "Test pair 1: vb1.h5 (before) vs va1.h5 (after)" v.html &&
   grep -q "Test pair 2: vb2.h5 (before) vs va2.h5 (after)" v.html; then
	ok "report pairs vibration runs by test number"; else
	not_ok "report pairs vibration runs by test number"; grep -o "Test pair [^<]*" v.html | sed 's/^/# /'; fi

# peaks: after's gyro table puts 490 Hz on x (before's has 570 Hz there)
"$PYTHON" - "$CH" <<'PY' || exit 1
import sys
t = open(sys.argv[1]).read()
t = t.replace("[gyro 1]\naxis = y", "[gyro 1]\naxis = @").replace("[gyro 2]\naxis = x", "[gyro 2]\naxis = y")
open("axes.channels", "w").write(t.replace("axis = @", "axis = x"))
PY
"$DITHERLAB" synth --channels axes.channels --duration 8 -q --seed 3 --label after -o vx.h5 || exit 1
check_fails "peaks refuses spectra whose gyro tables put different dithers on an axis" 1 \
	"different dither frequencies on the x axis \(570 Hz before, 490 Hz after\)" \
	"$DITHERLAB" peaks vb1.h5 vx.h5 --quiet
done_testing
