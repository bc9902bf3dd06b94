#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t053-report-tables.sh - the report's tables against what the README
# promises, and the folding of unchanged same-direction tables.
#   README: the table of ids and `data-col` names in its report section is
#   read (a `<n>` stands for a number or a name); over three pages (the
#   full report, one with an audio import and its event, one of a
#   changed same-direction tone) every listed id is found, each of its
#   tables has exactly the listed columns in order and a data-col on every
#   header cell, and every table of the pages is listed.
#   folding: the paper's runs keep the same-direction tones (48 rows at
#   0.0 %), so that table sits in a closed <details> under one line saying
#   so, every row still there and equal to `ditherlab peaks --format csv`;
#   after halving one same-direction tone the table stands open with that
#   row at 50.0 %.
. "$(dirname "$0")/../lib.sh"
. "$(dirname "$0")/reportruns.sh"
export DITHERLAB_FFTW_WISDOM="$T/fftw-wisdom"
export SOURCE_DATE_EPOCH=1800000000
cd "$T" || exit 1
CH="$SRC/testdata/paper-imu.channels"

check "runs: a vibration pair, two gyro tests per side" report_runs 2 1000
# a design to recommend (the recommendation section's table)
"$DITHERLAB" model optimize "$SRC/testdata/paper-imu-before.imu" --free m --max-global 300 \
	--max-local 50 -q -o design.imu >/dev/null 2>&1
check "report" report_page report.html --design design.imu
"$DITHERLAB" peaks before.h5 after.h5 --format csv --quiet -o t9.csv
# events: a run imported from an audio file notes that it has no RLG data
"$DITHERLAB" synth --channels "$CH" --scenario "$SRC/testdata/paper-after.scenario" --duration 4 \
	-q -o wa.h5 --audio wa.wav
"$DITHERLAB" acquire --from wa.wav --channels "$CH" -o wav.h5 2>/dev/null
check "report with events" "$DITHERLAB" report --before before.h5 --after wav.h5 --quiet -o events.html
# a same-direction tone of point 1's x axis halved after
awk '/^\[tone 1x-g1\]/ { s = 1 } s && /^amplitude/ { $0 = "amplitude = 1.00"; s = 0 } { print }' \
	"$SRC/testdata/paper-after.scenario" >changed.scenario
"$DITHERLAB" synth --channels "$CH" --scenario changed.scenario --duration 8 -q -o changed.h5
check "report with a changed same-direction tone" "$DITHERLAB" report --before before.h5 \
	--after changed.h5 --quiet -o changed.html

cat >tables.py <<'PY'
import csv, re, sys
from html.parser import HTMLParser

fails = []
def check(cond, what):
    if not cond:
        fails.append(what)

class Tables(HTMLParser):
    """Tables: id, data-col per header cell (None if missing), row cells;
    and for each table whether it sits in a <details> (and its summary)."""
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.tables, self.cur, self.cell, self.row = [], None, None, None
        self.details, self.summary, self.in_summary = [], {}, False
    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "details":
            self.details.append(a)
        elif tag == "summary":
            self.in_summary, self.summary_text = True, ""
        elif tag == "table":
            self.cur = {"id": a.get("id"), "cols": [], "rows": [],
                        "details": dict(self.details[-1]) if self.details else None,
                        "summary": self.summary.get(len(self.details)) if self.details else None}
            self.tables.append(self.cur)
        elif tag == "tr" and self.cur:
            self.row = []
        elif tag in ("td", "th") and self.cur:
            self.cell = ""
            if tag == "th":
                self.cur["cols"].append(a.get("data-col"))
    def handle_endtag(self, tag):
        if tag == "details":
            self.details.pop()
        elif tag == "summary":
            self.in_summary = False
            self.summary[len(self.details)] = self.summary_text
        elif tag == "table":
            self.cur = None
        elif tag == "tr" and self.row is not None and self.cur:
            self.cur["rows"].append(self.row)
            self.row = None
        elif tag in ("td", "th") and self.cell is not None:
            self.row.append(self.cell.strip())
            self.cell = None
    def handle_data(self, d):
        if self.cell is not None:
            self.cell += d
        if self.in_summary:
            self.summary_text += d

def tables(path):
    p = Tables()
    p.feed(open(path, encoding="utf-8").read())
    return p.tables

pages = {f: tables(f) for f in ("report.html", "events.html", "changed.html")}

# --- the README's list
readme = open(sys.argv[1], encoding="utf-8").read()
sec = readme[readme.index("### `ditherlab report`"):]
sec = sec[:sec.index("\n## ")]
rows = [l for l in sec.split("\n") if l.startswith("| `")]
listed = []
def pattern(tok):
    return "".join("[A-Za-z0-9]+" if p.startswith("<") else re.escape(p)
                   for p in re.split(r"(<[^>]+>)", tok) if p)
for l in rows:
    cells = [c.strip() for c in l.strip("|").split("|")]
    if len(cells) != 3:
        continue
    ids = re.findall(r"`([^`]+)`", cells[0])
    cols = re.findall(r"`([^`]+)`", cells[2])
    for i in ids:
        listed.append((i, re.compile(pattern(i) + "$"), cols))
check(len(listed) == 16, "README lists the report's tables (%d)" % len(listed))

def cols_match(have, want):
    """have (data-col names) against want (README tokens, <n> = 1+ columns)."""
    rx = "".join("((?:%s),)+" % pattern(w) if "<" in w else re.escape(w) + "," for w in want)
    return re.fullmatch(rx, "".join(h + "," for h in have)) is not None

for name, rx, want in listed:
    found = [t for tabs in pages.values() for t in tabs if t["id"] and rx.match(t["id"])]
    check(found, "README's table %s is in a page" % name)
    for t in found:
        check(None not in t["cols"], "%s: every header cell has a data-col: %s" % (t["id"], t["cols"]))
        check(None in t["cols"] or cols_match(t["cols"], want),
              "%s: columns %s, README says %s" % (t["id"], t["cols"], want))
for f, tabs in pages.items():
    for t in tabs:
        check(t["id"], "%s: a table without id (columns %s)" % (f, t["cols"]))
        check(not t["id"] or any(rx.match(t["id"]) for _, rx, _ in listed),
              "%s: table %s is not in the README" % (f, t["id"]))

# --- folding
byid = {t["id"]: t for t in pages["report.html"]}
same = byid.get("table9-1-same")
ref = list(csv.DictReader(l for l in open("t9.csv") if not l.startswith("#")))
ref = [r for r in ref if r["component"] == "same"]
check(same and same["details"] is not None and "open" not in same["details"],
      "unchanged same-direction table folded (closed <details>)")
check(same and re.search(r"All 48 same-direction components unchanged", same["summary"] or ""),
      "the folded table's one line: %r" % (same and same["summary"]))
check(same and len(same["rows"]) == 49 and all(
    h[4:] == [c["before_m_s2"], c["after_m_s2"], c["reduction_percent"] + "%"]
    for h, c in zip(same["rows"][1:], ref)), "folded rows equal the peaks CSV")
coupled = byid.get("table9-1-coupled")
check(coupled and coupled["details"] is None, "the coupled table is never folded")
ch = {t["id"]: t for t in pages["changed.html"]}.get("table9-1-same") or {"details": 0, "rows": []}
check(ch["details"] is None, "a changed same-direction table stands open")
row = [r for r in ch["rows"] if r[:3] == ["1", "X-axis", "490"]]
check(row and row[0][4:] == ["2.000", "1.000", "50.0%"], "point 1 X 490 Hz halved: %s" % row)
for f in fails[:30]:
    print(f)
sys.exit(1 if fails else 0)
PY
check "README's ids and data-col names are the page's; unchanged tables folded" \
	"$PYTHON" tables.py "$SRC/README.md"
done_testing
