#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t051-report-print.sh - the report as Chromium renders and prints it.
#   print: `chromium --headless --print-to-pdf` of the page, every PDF page
#   rasterised by pdftoppm at 96 dpi; Chromium clips what is wider than the
#   text column at the page margin, and the print body keeps a 2 mm strip
#   free on each side of its content, so on every page the rightmost
#   non-white pixel column must stay 4 px (1 mm) inside the right margin of
#   the page's own @page rule (and the leftmost inside the left one);
#   screen: the page with a measuring script added, laid out by Chromium
#   (--dump-dom) at 1200 px: every table ends inside the 190 mm body
#   column, and in every chart the legend's rendered box (getBBox, real
#   glyph widths) lies inside the chart, outside the plot area and clear of
#   every other label.
# Needs chromium and poppler-utils (scripts/install-deps); without them the
# test fails and says so.
. "$(dirname "$0")/../lib.sh"
. "$(dirname "$0")/reportruns.sh"
export DITHERLAB_FFTW_WISDOM="$T/fftw-wisdom"
export SOURCE_DATE_EPOCH=1800000000
cd "$T" || exit 1

CHROMIUM=$(command -v chromium || command -v chromium-browser)
if [ -z "$CHROMIUM" ] || ! command -v pdftoppm >/dev/null; then
	not_ok "chromium and pdftoppm installed (scripts/install-deps)"
	done_testing
fi
chrome() {
	timeout 180 "$CHROMIUM" --headless --no-sandbox --disable-gpu --user-data-dir="$T/chrome" \
		--no-pdf-header-footer "$@" 2>>"$T/chrome.log"
}

check "runs: a vibration pair, four gyro tests per side" report_runs 4 2000
check "report" report_page report.html

# ---- print: nothing wider than the page
chrome --print-to-pdf="$T/report.pdf" report.html
if [ -s report.pdf ]; then ok "Chromium prints the page to PDF"; else
	not_ok "Chromium prints the page to PDF"; tail -5 "$T/chrome.log" | sed 's/^/# /'; fi
pdftoppm -r 96 -gray report.pdf page
cat >print.py <<'PY'
import glob, re, sys
import numpy as np

css = open("report.html", encoding="utf-8").read()
m = re.search(r"@page\{size:A4;margin:([\d.]+)mm ([\d.]+)mm\}", css)
side_mm = float(m.group(2))
pages = sorted(glob.glob("page-*.pgm"))
fails = []
if len(pages) < 5:
    fails.append("only %d pages" % len(pages))
for f in pages:
    raw = open(f, "rb").read()
    hdr = re.match(rb"P5\s+(\d+)\s+(\d+)\s+(\d+)\s", raw)
    w, h = int(hdr.group(1)), int(hdr.group(2))
    img = np.frombuffer(raw[hdr.end():], np.uint8)[:w * h].reshape(h, w)
    cols = np.nonzero((img < 250).any(axis=0))[0]   # any non-white, light borders too
    if not len(cols):
        continue
    left, right = w * side_mm / 210, w * (1 - side_mm / 210)
    if cols[-1] > right - 4 or cols[0] < left + 4:
        fails.append("%s: ink in columns %d..%d, text column %.1f..%.1f (clipped at the margin)" %
                     (f, cols[0], cols[-1], left, right))
print("\n".join(fails))
sys.exit(1 if fails else 0)
PY
check "every printed page fits its text column" "$PYTHON" print.py

# ---- screen: tables in the column, legends clear of plot and labels
cat >measure.js <<'JS'
<script>
addEventListener('load', function () {
  var out = {tables: [], charts: []}, b = document.body, cs = getComputedStyle(b);
  var right = b.getBoundingClientRect().left + parseFloat(cs.paddingLeft) + b.clientWidth -
              parseFloat(cs.paddingLeft) - parseFloat(cs.paddingRight);
  out.column_right = right;
  document.querySelectorAll('table').forEach(function (t) {
    out.tables.push([t.id, t.getBoundingClientRect().right]);
  });
  function box(e) { var r = e.getBBox(); return [r.x, r.y, r.x + r.width, r.y + r.height]; }
  document.querySelectorAll('svg.chart').forEach(function (s) {
    var g = s.querySelector('g.legend'), c = s.querySelector('clipPath rect'), texts = [];
    s.querySelectorAll('text').forEach(function (t) {
      if (!g || !g.contains(t)) texts.push([t.textContent, box(t)]);
    });
    out.charts.push({title: (s.querySelector('text[font-weight]') || {}).textContent,
                     w: s.width.baseVal.value, h: s.height.baseVal.value,
                     legend: g ? box(g) : null, plot: box(c), texts: texts});
  });
  var pre = document.createElement('pre');
  pre.id = 'measured';
  pre.textContent = JSON.stringify(out);
  b.appendChild(pre);
});
</script>
JS
"$PYTHON" -c "
h = open('report.html', encoding='utf-8').read()
open('measure.html', 'w', encoding='utf-8').write(h.replace('</body>', open('measure.js').read() + '</body>'))"
chrome --window-size=1200,900 --dump-dom measure.html >dom.html
cat >screen.py <<'PY'
import html, json, re, sys

m = re.search(r'<pre id="measured">(.*?)</pre>', open("dom.html", encoding="utf-8").read(), re.S)
if not m:
    print("no measurement in Chromium's DOM")
    sys.exit(1)
d = json.loads(html.unescape(m.group(1)))
fails = []
for tid, right in d["tables"]:
    if right > d["column_right"] + 1:
        fails.append("table %s ends at %.1f px, the column at %.1f" % (tid, right, d["column_right"]))
def overlap(a, b):
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]
if len(d["charts"]) != 39:
    fails.append("%d charts" % len(d["charts"]))
for c in d["charts"]:
    L = c["legend"]
    if L is None:
        fails.append("%s: no legend" % c["title"])
        continue
    if overlap(L, c["plot"]):
        fails.append("%s: rendered legend %s on the plot area %s" % (c["title"], L, c["plot"]))
    if L[0] < 0 or L[1] < 0 or L[2] > c["w"] or L[3] > c["h"]:
        fails.append("%s: rendered legend %s outside the %gx%g chart" % (c["title"], L, c["w"], c["h"]))
    for text, b in c["texts"]:
        if overlap(L, b):
            fails.append("%s: legend overlaps the label %r" % (c["title"], text))
print("\n".join(fails[:30]))
sys.exit(1 if fails else 0)
PY
check "Chromium's layout: tables in the 190 mm column, legends clear" "$PYTHON" screen.py
done_testing
