#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t050-report.sh - `ditherlab report`: a before/after pair of vibration runs
# (the paper's Table 9 amplitudes, testdata/paper-*.scenario), two gyro runs
# per side and the two IMU files make one HTML page.  Checked with the
# Python standard library: the page parses (html.parser, balanced tags),
# every inline SVG is well-formed XML, nothing external is referenced; the
# Table 9 numbers equal `ditherlab peaks --format csv`, Table 10 and its
# summary equal `ditherlab accuracy --format csv`, the Table 6 summary
# equals `ditherlab allan --format csv`, the summary verdict's counts are
# those of the CSV; refusing to overwrite, --force, a bad input file (one
# error line, no output), runs without RLG data and runs without tones.
. "$(dirname "$0")/../lib.sh"
export DITHERLAB_FFTW_WISDOM="$T/fftw-wisdom"
export SOURCE_DATE_EPOCH=1800000000

CH="$SRC/testdata/paper-imu.channels"
cd "$T" || exit 1
for l in before after; do
	"$DITHERLAB" synth --channels "$CH" --scenario "$SRC/testdata/paper-$l.scenario" --duration 8 \
		--label $l --imu-serial IMU-T50 --test-number 1 --operator "A. Tester" \
		--location "lab <2>" --gap 4:3:0.25 -q -o $l.h5 || exit 1
done
for t in 1 2; do
	"$DITHERLAB" synth --channels "$CH" --duration 1000 --rate 8 --seed $t --label before \
		--test-number $t -q -o gb$t.h5 || exit 1
	"$DITHERLAB" synth --channels "$CH" --duration 1000 --rate 8 --seed $((t + 10)) --label after \
		--test-number $t --gyro-terms g1:arw=0.00058 --gyro-terms g2:arw=0.00055 --gyro-terms g3:arw=0.00034 \
		-q -o ga$t.h5 || exit 1
done

check "report with runs and IMU files" "$DITHERLAB" report --before before.h5 gb1.h5 gb2.h5 \
	--after after.h5 ga1.h5 ga2.h5 --before-imu "$SRC/testdata/paper-imu-before.imu" \
	--after-imu "$SRC/testdata/paper-imu-after.imu" --window flattop --quiet -o report.html
"$DITHERLAB" peaks before.h5 after.h5 --window flattop --format csv --quiet -o t9.csv
"$DITHERLAB" accuracy --before gb1.h5 gb2.h5 --after ga1.h5 ga2.h5 --format csv >acc.csv 2>/dev/null
"$DITHERLAB" allan gb1.h5 ga1.h5 gb2.h5 ga2.h5 --format csv >allan.csv 2>/dev/null

cat >"$T/check.py" <<'PY'
import csv, io, re, sys
import xml.etree.ElementTree as ET
from html.parser import HTMLParser

VOID = {"meta", "br", "hr", "img", "input", "link", "col", "wbr"}

class Page(HTMLParser):
    """Tag balance, tables by id (rows of cell texts), spans by class."""
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.errors = [], []
        self.tables, self.order = {}, []
        self.cur, self.row, self.cell = None, None, None
        self.section, self.spans, self.span = None, {}, None
        self.external = []
        self.th_cols = {}
    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        for k in ("src", "href"):
            if k in a:
                self.external.append(a[k])
        if tag == "script":
            self.external.append("<script>")
        if tag not in VOID:
            self.stack.append(tag)
        if tag == "section":
            self.section = a.get("id")
        if tag == "table":
            tid = a.get("id") or "%s#%d" % (self.section, sum(1 for t in self.order if t.startswith("%s#" % self.section)))
            self.cur = tid
            self.tables[tid] = []
            self.order.append(tid)
            self.th_cols[tid] = []
        if tag == "tr" and self.cur:
            self.row = []
        if tag in ("td", "th") and self.row is not None:
            self.cell = ""
            if tag == "th" and "data-col" in a:
                self.th_cols[self.cur].append(a["data-col"])
            if "title" in a:
                self.cell_title = a["title"]
            else:
                self.cell_title = None
        if tag == "span" and "class" in a:
            self.span = a["class"]
            self.spans[self.span] = ""
    def handle_endtag(self, tag):
        if tag in VOID:
            return
        if not self.stack or self.stack[-1] != tag:
            self.errors.append("unbalanced </%s> at %s (open: %s)" % (tag, self.getpos(), self.stack[-3:]))
        else:
            self.stack.pop()
        if tag in ("td", "th") and self.cell is not None:
            self.row.append(self.cell_title if self.cell_title else self.cell.strip())
            self.cell = None
        if tag == "tr" and self.row is not None:
            self.tables[self.cur].append(self.row)
            self.row = None
        if tag == "table":
            self.cur = None
        if tag == "span":
            self.span = None
        if tag == "section":
            self.section = None
    def handle_data(self, d):
        if self.cell is not None:
            self.cell += d
        if self.span:
            self.spans[self.span] += d

fails = []
def check(cond, what):
    if not cond:
        fails.append(what)

html = open("report.html", encoding="utf-8").read()
p = Page()
p.feed(html)
p.close()
check(not p.errors, "HTML tags balanced: %s" % p.errors[:3])
check(not p.stack, "all tags closed: %s" % p.stack)
check(not p.external, "no external references or scripts: %s" % p.external[:3])
svgs = re.findall(r"<svg\b.*?</svg>", html, re.S)
check(len(svgs) == 24 + 3 + 3 + 9, "charts: 24 spectra, 3 accuracy, 3 Allan, 9 FRF (%d)" % len(svgs))
for i, s in enumerate(svgs):
    try:
        ET.fromstring(s)
    except ET.ParseError as e:
        fails.append("svg %d is not well-formed XML: %s" % (i, e))
ids = re.findall(r'\bid="([^"]+)"', html)
check(len(ids) == len(set(ids)), "ids unique")
check("lab &lt;2&gt;" in html, "metadata escaped")
check("A. Tester" in html and "IMU-T50" in html, "operator and serial in the header")

# Table 9 against ditherlab peaks
rows = list(csv.DictReader(l for l in open("t9.csv") if not l.startswith("#")))
coupled = [r for r in rows if r["component"] == "coupled"]
same = [r for r in rows if r["component"] == "same"]
t9c, t9s = p.tables["table9-1-coupled"][1:], p.tables["table9-1-same"][1:]
check(len(t9c) == 24 and len(t9s) == 48, "Table 9 has 24 coupled and 48 same-direction rows")
for html_rows, csv_rows, what in ((t9c, coupled, "coupled"), (t9s, same, "same-direction")):
    for h, c in zip(html_rows, csv_rows):
        want = [c["point"], c["axis"].upper() + "-axis", c["nominal_Hz"], c["frequency_Hz"],
                c["before_m_s2"], c["after_m_s2"], c["reduction_percent"] + "%"]
        check(h == want, "Table 9 %s row %s equals peaks CSV %s" % (what, h, want))
red = [float(r["reduction_percent"]) for r in coupled]
check(p.spans.get("n-coupled") == "24", "verdict: 24 coupled components")
check(p.spans.get("n-over-half") == str(sum(v > 50 for v in red)), "verdict: over-half count %s" % p.spans.get("n-over-half"))
check(p.spans.get("n-attenuated") == str(sum(v > 0 for v in red)), "verdict: attenuated count")
check(p.spans.get("max-reduction") == "%.1f" % max(red), "verdict: max reduction %s" % p.spans.get("max-reduction"))
check(p.spans.get("n-over-half") == "20", "Table 9 of the paper: 20 of 24 over 50%")

# Table 10 and its summary against ditherlab accuracy
def csv_tables(path):
    out, title, lines = {}, None, []
    for l in open(path).read().split("\n") + [""]:
        if l.startswith("# ") and title is None:
            title = l[2:]
        elif l.startswith("#"):
            continue
        elif l == "":
            if title:
                out[title] = list(csv.reader(lines))
            title, lines = None, []
        else:
            lines.append(l)
    return out
acc = csv_tables("acc.csv")
t10 = acc["Repeatability of the measured accuracy (Table 10)"]
check(p.th_cols["table10"] == t10[0], "Table 10 columns %s" % p.th_cols["table10"])
check(p.tables["table10"][1:] == t10[1:], "Table 10 equals accuracy CSV:\n%s\n%s" % (p.tables["table10"][1:], t10[1:]))
t10s = acc["Table 10 summary"]
check(p.tables["table10-summary"][1:] == t10s[1:], "Table 10 summary equals accuracy CSV")
check(p.tables["accuracy-runs"][1:] == acc["Gyro accuracy"][1:], "per-run accuracy equals accuracy CSV")
trends = [r[5] for r in t10[1:]]
check(p.spans.get("n-improved") == str(trends.count("Improvement")), "verdict: improved count")
check(p.spans.get("n-compared") == str(len(trends)) == "6", "verdict: 6 comparisons")
check(p.spans.get("n-degraded") == str(trends.count("Degradation")), "verdict: degraded count")

# Table 6 summary against ditherlab allan
al = csv_tables("allan.csv")["Gyro summary (Table 6 style)"]
check(p.tables["table6"][1:] == al[1:], "Table 6 summary equals allan CSV:\n%s\n%s" % (p.tables["table6"][1:3], al[1:3]))

# model: Table 4 has before, after and change rows of six coupled peaks
t4 = p.tables["table4"]
check(len(t4) == 4 and len(t4[0]) == 8, "Table 4 shape %s" % [len(r) for r in t4])
for k in range(1, 7):
    b, a, d = float(t4[1][k]), float(t4[2][k]), float(t4[3][k])
    check(abs((a - b) - d) <= 0.1 + 1e-9, "Table 4 change column %d (within the rounding)" % k)
mv = p.tables["model-vs-measured"][1:]
check(len(mv) == 24, "model beside measured: 24 coupled rows")
for h, c in zip(mv, coupled):
    check(h[2] == c["before_m_s2"] and h[3] == c["after_m_s2"], "model table measured columns")

# data quality: the 0.25 s gap of point 4 shows as 96.88 % of 8 s
q = p.tables["quality-table"]
hdr = q[0]
row = [r for r in q if r[0] == "before.h5"][0]
check(row[hdr.index("P4")] == "96.88" and row[hdr.index("P1")] == "100", "completeness of point 4: %s" % row)
use = {r[0]: r for r in p.tables["run-use"][1:]}
check("Nyquist" in use["gb1.h5"][1] and use["gb1.h5"][2].startswith("used"), "gyro run: no spectra, gyro used")
check(use["before.h5"][1] == "used" and "shorter than two" in use["before.h5"][2], "vibration run: spectra, no gyro")
# provenance: every input with its SHA-256
import hashlib
inputs = p.tables["inputs"]
for f in ("before.h5", "after.h5", "gb1.h5", "ga2.h5"):
    h = hashlib.sha256(open(f, "rb").read()).hexdigest()
    check(any(r[1] == f and r[2] == h for r in inputs), "provenance lists %s with its sha256" % f)
check("2027-01-15T08:00:00Z" in html, "report date from SOURCE_DATE_EPOCH")

for f in fails:
    print(f)
sys.exit(1 if fails else 0)
PY
check "page, SVGs and every table check out" "$PYTHON" check.py

# overwrite protection
sha=$(sha256sum report.html)
check_fails "refuses to overwrite" 1 "report.html: file exists \(use --force" \
	"$DITHERLAB" report --before before.h5 --after after.h5 --quiet -o report.html
if [ "$(sha256sum report.html)" = "$sha" ]; then ok "report untouched"; else not_ok "report untouched"; fi
check "--force overwrites" "$DITHERLAB" report --before before.h5 --after after.h5 --quiet \
	--force -o report.html
sha=$(sha256sum report.html)
"$DITHERLAB" report --before before.h5 --after after.h5 --quiet --force -o report.html 2>/dev/null
if [ "$(sha256sum report.html)" = "$sha" ]; then ok "same inputs, same command: byte-identical page"
else not_ok "same inputs, same command: byte-identical page"; fi
if ! grep -q 'id="table10"' report.html && grep -q "No before/after pair of runs holds enough RLG data" report.html &&
	grep -q 'id="table9-1"' report.html; then
	ok "vibration runs only: Table 9, gyro sections skipped with a note"
else not_ok "vibration runs only: Table 9, gyro sections skipped with a note"; fi

# bad input: one error line naming the file, no output, no temporary file
echo "not a run file" >bad.h5
"$DITHERLAB" report --before before.h5 --after bad.h5 --quiet -o bad.html 2>err.txt
st=$?
if [ $st = 1 ] && [ "$(wc -l <err.txt)" = 1 ] && grep -q "bad.h5" err.txt && [ ! -e bad.html ] &&
	[ -z "$(ls | grep 'bad.html')" ]; then ok "bad input: one line, exit 1, no output"
else not_ok "bad input: one line, exit 1, no output"; echo "# exit $st"; sed 's/^/# /' err.txt; fi
check_fails "missing file" 1 "nonexistent.h5" \
	"$DITHERLAB" report --before nonexistent.h5 --after after.h5 --quiet -o x.html
[ ! -e x.html ] && ok "no output for a missing file" || not_ok "no output for a missing file"
check_fails "unequal gyro pairs" 1 "2 before runs but 1 after run have gyro data" \
	"$DITHERLAB" report --before gb1.h5 gb2.h5 --after ga1.h5 --quiet -o y.html
check_fails "usage: no after run" 2 "after" "$DITHERLAB" report --before before.h5 -o z.html
check_fails "usage: one IMU file" 2 "before-imu" "$DITHERLAB" report --before before.h5 \
	--after after.h5 --after-imu "$SRC/testdata/paper-imu-after.imu" -o z.html

# runs without tones and a gyro-only pair
"$DITHERLAB" synth --channels "$CH" --duration 4 --noise 0.01 -q -o quiet-b.h5
"$DITHERLAB" synth --channels "$CH" --duration 4 --noise 0.01 --seed 2 -q -o quiet-a.h5
check "report of runs without dither tones" "$DITHERLAB" report --before quiet-b.h5 \
	--after quiet-a.h5 --quiet -o quiet.html
if grep -q "Less than 10 dB over the spectrum floor" quiet.html && grep -q "24 of 24 coupled components stand less than 10 dB" quiet.html; then
	ok "no tones: the table says its amplitudes are noise"; else not_ok "no tones: the table says its amplitudes are noise"; fi
check "gyro runs only" "$DITHERLAB" report --before gb1.h5 --after ga1.h5 --quiet -o gyro.html
if grep -q 'id="table10"' gyro.html && ! grep -q 'id="table9-1"' gyro.html &&
	grep -q "No pair of runs with dither spectra" gyro.html; then ok "gyro only: Table 10, no Table 9"
else not_ok "gyro only: Table 10, no Table 9"; fi
check "SVGs of the gyro-only page are XML" "$PYTHON" -c "
import re, xml.etree.ElementTree as ET
h = open('gyro.html').read()
s = re.findall(r'<svg\b.*?</svg>', h, re.S)
assert len(s) == 6, len(s)
[ET.fromstring(x) for x in s]"
# two test pairs: two Table 9 sections, the verdict counts both
check "two vibration pairs" "$DITHERLAB" report --before before.h5 before.h5 --after after.h5 after.h5 \
	--quiet -o two.html
check "two pairs: 48 components, 40 over half, two tables" "$PYTHON" -c "
import re
h = open('two.html').read()
assert 'id=\"table9-2\"' in h and 'id=\"spectra-2\"' in h
assert re.search(r'class=\"n-coupled\">48<', h) and re.search(r'class=\"n-over-half\">40<', h)"

# a run imported from an audio file has no RLG data
"$DITHERLAB" synth --channels "$CH" --scenario "$SRC/testdata/paper-before.scenario" --duration 4 \
	-q -o wb.h5 --audio wb.wav
"$DITHERLAB" synth --channels "$CH" --scenario "$SRC/testdata/paper-after.scenario" --duration 4 \
	-q -o wa.h5 --audio wa.wav
"$DITHERLAB" acquire --from wb.wav --channels "$CH" -o wavb.h5 2>/dev/null
"$DITHERLAB" acquire --from wa.wav --channels "$CH" -o wava.h5 2>/dev/null
check "report of runs without RLG data" "$DITHERLAB" report --before wavb.h5 --after wava.h5 --quiet -o wav.html
if grep -q '<td class="l w">no RLG data</td>' wav.html && grep -q 'id="table9-1"' wav.html &&
	! grep -q 'id="table10"' wav.html; then ok "no RLG data: noted, gyro sections skipped"
else not_ok "no RLG data: noted, gyro sections skipped"; fi
# a damaged candump import (lines 500 and 900 twice, one garbage line):
# rejected frames by cause, and the run's events
"$DITHERLAB" synth --channels "$CH" --scenario "$SRC/testdata/paper-before.scenario" --duration 4 \
	-q --candump cb.log 2>/dev/null
awk 'NR == 500 { print; print "garbage" } NR == 900 { print } { print }' cb.log >cb-damaged.log
"$DITHERLAB" acquire --from cb-damaged.log --channels "$CH" -o cb.h5 2>/dev/null
check "report of an imported log" "$DITHERLAB" report --before cb.h5 --after wava.h5 --quiet -o cb.html
if grep -q '<td class="bad" title="duplicate 2, malformed 1">3</td>' cb.html &&
	grep -q 'id="events"' cb.html && grep -q "no RLG data in the source" cb.html; then
	ok "rejected frames by cause, events listed"
else not_ok "rejected frames by cause, events listed"; grep -o '<td class="bad"[^<]*</td>' cb.html | head -3; fi
done_testing
