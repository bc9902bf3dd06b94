#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t064-report-verdict.sh - summary figures that misled (issue 11).  The
# gyro verdict follows a stated rule (better after only when every gyro's
# mean accuracy improved by at least the threshold; here g2 got worse
# while 4 of 6 comparisons improved, which the old majority called
# "better after"), recomputed in Python from the page's Table 10;
# amplitudes print with enough decimals to show a -6.4 % change (synth
# tones 0.0050 -> 0.00532 m/s^2); a pair where every component grew says
# so instead of "largest attenuation -4900 %"; a run without RLG data
# does not make "lowest completeness 0.000 %"; a report with gyro data on
# one side only names that side and offers --no-gyro, which works.
. "$(dirname "$0")/../lib.sh"
export DITHERLAB_FFTW_WISDOM="$T/fftw-wisdom"
CH="$SRC/testdata/paper-imu.channels"
cd "$T" || exit 1
syn() { "$DITHERLAB" synth --channels "$CH" -q "$@" || exit 1; }
for t in 1 2; do
	syn --duration 2000 --rate 8 --seed $t --label before --test-number $t \
		--gyro-terms all:arw=0.002 -o gb$t.h5
	syn --duration 2000 --rate 8 --seed $((t + 10)) --label after --test-number $t \
		--gyro-terms g1:arw=0.001 --gyro-terms g2:arw=0.003 --gyro-terms g3:arw=0.001 -o ga$t.h5
done
"$DITHERLAB" report --before gb1.h5 gb2.h5 --after ga1.h5 ga2.h5 --quiet -o g.html 2>/dev/null
cat >verdict.py <<'PY'
import re, sys
from html.parser import HTMLParser
class P(HTMLParser):
    def __init__(s):
        super().__init__(); s.rows, s.on, s.cell, s.spans, s.span = [], False, None, {}, None
    def handle_starttag(s, tag, a):
        a = dict(a)
        if tag == "table": s.on = a.get("id") == "table10"
        if s.on and tag == "tr": s.rows.append([])
        if s.on and tag == "td": s.cell = ""
        if tag == "span" and a.get("class"): s.span = a["class"]; s.spans[s.span] = ""
    def handle_data(s, d):
        if s.cell is not None: s.cell += d
        if s.span: s.spans[s.span] += d
    def handle_endtag(s, tag):
        if tag == "td" and s.cell is not None: s.rows[-1].append(s.cell.strip()); s.cell = None
        if tag == "span": s.span = None
        if tag == "table": s.on = False
p = P(); p.feed(open(sys.argv[1]).read())
rows = [r for r in p.rows if r]
thr = 1e-4
g = {}
for test, gyro, b, a, *_ in rows:
    g.setdefault(gyro, []).append((float(b), float(a)))
trend = []
for k, v in g.items():
    mb = sum(x[0] for x in v) / len(v); ma = sum(x[1] for x in v) / len(v)
    trend.append("imp" if mb - ma >= thr else "deg" if ma - mb > thr else "same")
want = ("better after" if all(t == "imp" for t in trend) else "worse after" if all(t == "deg" for t in trend)
        else "about the same" if all(t == "same" for t in trend) else "mixed")
n_imp = sum(float(a) <= float(b) - thr for _, _, b, a, *_ in rows)
print("# trends", trend, "verdict", p.spans.get("gyro-verdict"), "want", want, "improved", n_imp, "of", len(rows))
ok = p.spans.get("gyro-verdict") == want == sys.argv[2] and n_imp * 2 > len(rows)
ok &= "Rule: better after when every gyro's mean accuracy improved" in open(sys.argv[1]).read()
sys.exit(0 if ok else 1)
PY
"$PYTHON" verdict.py g.html mixed >v.out 2>&1 && ok "gyro verdict: mixed when g2's mean got worse (4 of 6 improved)" ||
	{ not_ok "gyro verdict: mixed when g2's mean got worse (4 of 6 improved)"; sed 's/^/# /' v.out | head; }

# small amplitudes: 0.0050 -> 0.00532 must not print as 0.005 -> 0.005
syn --duration 8 --tone all:490.13:0.3 --tone all:570.37:0.0050 --tone all:670.2:0.2 --noise 0.00002 --label before -o vb.h5
syn --duration 8 --tone all:490.13:0.2 --tone all:570.37:0.00532 --tone all:670.2:0.1 --noise 0.00002 --label after -o va.h5
"$DITHERLAB" peaks vb.h5 va.h5 --format csv --quiet -o small.csv
"$PYTHON" - <<'PY' && ok "amplitudes show the change their -6.4 % ratio shows" || not_ok "amplitudes show the change their -6.4 % ratio shows"
import csv, sys
rows = [r for r in csv.DictReader(l for l in open("small.csv") if not l.startswith("#"))]
small = [r for r in rows if r["nominal_Hz"] == "570"]
ok = len(small) == 24
for r in small:
    b, a = float(r["before_m_s2"]), float(r["after_m_s2"])
    ok &= r["before_m_s2"] != r["after_m_s2"] and r["reduction_percent"] == "-6.4"
    half = 0.5 * 10 ** -len(r["after_m_s2"].split(".")[1])         # of the last printed digit
    ok &= abs(b - 0.0050) <= half + 1e-6 and abs(a - 0.00532) <= half + 1e-6   # the synthesized amplitudes
big = [r for r in rows if r["nominal_Hz"] == "490"][0]
ok &= len(big["before_m_s2"].split(".")[1]) == 3                 # the paper's 3 decimals otherwise
sys.exit(0 if ok else 1)
PY

# every coupled component grew 50 times: no "largest attenuation -4900 %"
syn --duration 8 --tone all:490.13:0.01 --tone all:570.37:0.01 --tone all:670.2:0.01 --noise 0.00001 --label before -o ub.h5
syn --duration 8 --tone all:490.13:0.5 --tone all:570.37:0.5 --tone all:670.2:0.5 --noise 0.00001 --label after -o ua.h5
"$DITHERLAB" peaks ub.h5 ua.h5 --quiet >up.md
if grep -q "none attenuated: the smallest increase is point [0-9] [XYZ]-axis, after = 50 x before" up.md &&
   ! grep -q "largest attenuation -" up.md; then ok "peaks: a pair where everything grew says none attenuated (after = 50 x before)"; else
	not_ok "peaks: a pair where everything grew says none attenuated (after = 50 x before)"; grep -i summary up.md | sed 's/^/# /'; fi

"$DITHERLAB" report --before ub.h5 --after ua.h5 --quiet -o up.html 2>/dev/null
if grep -q 'none reduced: the smallest increase is after = <span class="min-increase">50</span> &#215; before' up.html &&
   ! grep -q 'largest reduction' up.html; then ok "report: a pair where everything grew says none reduced"; else
	not_ok "report: a pair where everything grew says none reduced"; grep -o 'id="verdict-coupled".\{0,300\}' up.html | sed 's/^/# /'; fi

# a run without RLG data (audio import): no 0.000 % gyro completeness
syn --duration 8 --tone all:490.13:0.3 --tone all:570.37:0.2 --tone all:670.2:0.1 --noise 0.01 --audio x.wav -o xa.h5
"$DITHERLAB" acquire --from x.wav --channels "$CH" --label after -q -o norlg.h5 2>/dev/null || exit 1
"$DITHERLAB" report --before vb.h5 --after norlg.h5 --quiet -o q.html 2>/dev/null
if grep -q 'every channel group 100% complete' q.html && ! grep -q 'lowest completeness 0.000%' q.html; then
	ok "a run without RLG data is not 0 % complete"; else
	not_ok "a run without RLG data is not 0 % complete"; grep -o 'lowest completeness[^<]*' q.html | sed 's/^/# /'; fi

# gyro data on one side only
check_fails "report with gyro data on one side names that side and offers --no-gyro" 1 \
	"1 before run but 0 after runs have gyro data: the after side lacks gyro data \(va.h5: 8 s of RLG data is shorter than two 100 s accuracy windows.*--no-gyro" \
	"$DITHERLAB" report --before vb.h5 gb1.h5 --after va.h5 --quiet -o n.html
check "report --no-gyro leaves the gyro sections out" "$DITHERLAB" report --before vb.h5 gb1.h5 --after va.h5 \
	--no-gyro --quiet -o n.html
done_testing
