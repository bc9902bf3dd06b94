#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t052-report-charts.sh - the report's charts as a reader sees them, read
# back from the SVG with xml.etree (no rendering): in every chart the
# legend lies outside the plot area, inside the chart and clear of the
# title, and no curve, marker or interval bar passes under it (segments
# walked at 0.5 px, the clip path applied); each axis labels its ticks in
# one notation (all plain or all powers of ten).  Four gyro tests per side
# give the Allan charts eight legend entries.  Figure 7 is the 3 x 3 array:
# columns one exciting gyro, rows one responding axis, "direct" exactly on
# the diagonal, and every cell's curve passes, at the responding gyro's
# in-system resonance, through the value `ditherlab model peaks --format
# json` gives (coupled peaks, direct peaks and resonances, to 0.3 dB and
# 1 Hz after mapping pixels back through the cell's tick labels).
. "$(dirname "$0")/../lib.sh"
. "$(dirname "$0")/reportruns.sh"
export DITHERLAB_FFTW_WISDOM="$T/fftw-wisdom"
export SOURCE_DATE_EPOCH=1800000000
cd "$T" || exit 1

check "runs: a vibration pair, four gyro tests per side" report_runs 4 2000
check "report" report_page report.html
for s in before after; do
	"$DITHERLAB" model peaks "$SRC/testdata/paper-imu-$s.imu" --format json -o peaks-$s.json
done

cat >charts.py <<'PY'
import json, re, sys
import xml.etree.ElementTree as ET

NS = "{http://www.w3.org/2000/svg}"
CHAR_W, TEXT_H = 5.6, 10     # generous glyph box of 10 px Helvetica
fails = []
def check(cond, what):
    if not cond:
        fails.append(what)

def num(e, a, d=0.0):
    return float(e.get(a, d))

def text_of(e):
    return "".join(e.itertext())

def text_box(e):
    """Box of a <text> from its anchor (the label's length x CHAR_W)."""
    w = CHAR_W * len(text_of(e))
    x, y = num(e, "x"), num(e, "y")
    x0 = {"middle": x - w / 2, "end": x - w}.get(e.get("text-anchor"), x)
    return (x0, y - TEXT_H, x0 + w, y + 2)

def union(boxes):
    return (min(b[0] for b in boxes), min(b[1] for b in boxes),
            max(b[2] for b in boxes), max(b[3] for b in boxes))

def overlap(a, b):
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]

def inside(p, b):
    return b[0] <= p[0] <= b[2] and b[1] <= p[1] <= b[3]

def path_points(d):
    """Vertices and 0.5 px samples of every segment of a path (M L V h)."""
    toks = re.findall(r"[MLVHhv]|-?[\d.]+", d)
    pts, cur, i = [], None, 0
    def seg(a, b):
        n = max(1, int(max(abs(b[0] - a[0]), abs(b[1] - a[1])) / 0.5))
        pts.extend((a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n) for k in range(n + 1))
    while i < len(toks):
        c = toks[i]
        if c in "ML":
            p = (float(toks[i + 1]), float(toks[i + 2])); i += 3
            if c == "L" and cur: seg(cur, p)
            else: pts.append(p)
            cur = p
        elif c == "V":
            p = (cur[0], float(toks[i + 1])); i += 2; seg(cur, p); cur = p
        elif c == "h":
            p = (cur[0] + float(toks[i + 1]), cur[1]); i += 2; seg(cur, p); cur = p
        else:
            i += 1
    return pts

def data_points(svg):
    """Every drawn data point: paths and circles under a clip path."""
    pts = []
    def walk(e, clipped):
        clipped = clipped or bool(e.get("clip-path"))
        if clipped and e.tag == NS + "path":
            pts.extend(path_points(e.get("d", "")))
        elif clipped and e.tag == NS + "circle":
            pts.append((num(e, "cx"), num(e, "cy")))
        for c in e:
            walk(c, clipped)
    walk(svg, False)
    return pts

def legend_box(svg):
    g = [e for e in svg.iter(NS + "g") if e.get("class") == "legend"]
    if not g:
        return None
    boxes = []
    for e in g[0].iter():
        if e.tag == NS + "rect":
            boxes.append((num(e, "x"), num(e, "y"), num(e, "x") + num(e, "width"), num(e, "y") + num(e, "height")))
        elif e.tag == NS + "line":
            boxes.append((min(num(e, "x1"), num(e, "x2")), min(num(e, "y1"), num(e, "y2")),
                          max(num(e, "x1"), num(e, "x2")), max(num(e, "y1"), num(e, "y2"))))
        elif e.tag == NS + "text":
            boxes.append(text_box(e))
    return union(boxes)

def plot_rect(svg):
    r = svg.find(NS + "defs/" + NS + "clipPath/" + NS + "rect")
    return (num(r, "x"), num(r, "y"), num(r, "x") + num(r, "width"), num(r, "y") + num(r, "height"))

def tick_groups(svg):
    """Tick labels grouped per axis: x labels share y, y labels share x."""
    legend = {id(t) for g in svg.iter(NS + "g") if g.get("class") == "legend" for t in g.iter()}
    groups = {}
    for t in svg.iter(NS + "text"):
        if id(t) in legend or t.get("font-weight") or t.get("transform") or t.get("font-size"):
            continue
        a = t.get("text-anchor")
        key = ("y", t.get("x")) if a == "end" else ("x", t.get("y")) if a == "middle" else None
        if key:
            groups.setdefault(key, []).append(t)
    return [g for g in groups.values() if len(g) >= 2]

html = open("report.html", encoding="utf-8").read()
svgs = [ET.fromstring(s) for s in re.findall(r"<svg\b.*?</svg>", html, re.S)]
check(len(svgs) == 24 + 3 + 3 + 9, "39 charts (%d)" % len(svgs))
under = 0
for k, svg in enumerate(svgs):
    title = next((text_of(t) for t in svg.iter(NS + "text") if t.get("font-weight")), "chart %d" % k)
    W, H = num(svg, "width"), num(svg, "height")
    plot, box = plot_rect(svg), legend_box(svg)
    if box is None:
        fails.append("%s: no legend" % title)
        continue
    check(not overlap(box, plot), "%s: legend %s overlaps the plot area %s" % (title, box, plot))
    check(0 <= box[0] and box[2] <= W and 0 <= box[1] and box[3] <= H,
          "%s: legend %s outside the %gx%g chart" % (title, box, W, H))
    for t in svg.iter(NS + "text"):
        if t.get("font-weight"):
            check(not overlap(box, text_box(t)), "%s: legend overlaps the title" % title)
    pts = [p for p in data_points(svg) if inside(p, plot)]
    check(len(pts) > 10, "%s: data points found (%d)" % (title, len(pts)))
    hidden = [p for p in pts if inside(p, box)]
    under += bool(hidden)
    check(not hidden, "%s: %d data points under the legend, e.g. %s" % (title, len(hidden), hidden[:2]))
    for g in tick_groups(svg):
        labels = [(text_of(t), t.find(NS + "tspan") is not None) for t in g if text_of(t) != "0"]
        kinds = {p for _, p in labels}
        check(len(kinds) == 1, "%s: one axis mixes plain and power labels: %s" % (
            title, [l for l, _ in labels]))
check(under == 0, "%d charts hide data under their legend" % under)

# Figure 7: 3 x 3, the direct terms on the diagonal, each cell through the
# model's Table 4 value at the responding gyro's resonance
ref = [json.load(open("peaks-%s.json" % s))["files"][0] for s in ("before", "after")]
fig = re.search(r'<div class="grid" id="figure7"[^>]*>(.*?)</div>', html, re.S)
cells = [ET.fromstring(s) for s in re.findall(r"<svg\b.*?</svg>", fig.group(1), re.S)] if fig else []
check(len(cells) == 9, "Figure 7 has 9 cells (%d)" % len(cells))

def axis_map(svg, cls_axis):
    """Data value of a pixel from the cell's linear tick labels."""
    groups = tick_groups(svg)
    xs = [g for g in groups if g[0].get("text-anchor") == "middle"][0]
    ys = [g for g in groups if g[0].get("text-anchor") == "end"][0]
    if cls_axis == "x":
        a, b = xs[0], xs[-1]
        p0, p1, v0, v1 = num(a, "x"), num(b, "x"), float(text_of(a)), float(text_of(b))
    else:
        a, b = ys[0], ys[-1]
        p0, p1, v0, v1 = num(a, "y") - 4, num(b, "y") - 4, float(text_of(a)), float(text_of(b))
    return lambda px: v0 + (px - p0) * (v1 - v0) / (p1 - p0)

letters = {}
for n, svg in enumerate(cells):
    row, col = divmod(n, 3)
    title = next(text_of(t) for t in svg.iter(NS + "text") if t.get("font-weight"))
    m = re.match(r"(\w+) dither \u2192 (\w+) \((direct|coupled)\)$", title)
    check(m is not None, "Figure 7 title %r" % title)
    if not m:
        continue
    a, b, kind = m.groups()
    check((kind == "direct") == (row == col), "cell %d,%d is %s" % (row, col, kind))
    letters.setdefault(("col", col), a)
    letters.setdefault(("row", row), b)
    check(letters[("col", col)] == a and letters[("row", row)] == b,
          "column %d excites one gyro, row %d one axis (%s)" % (col, row, title))
    fx, fy = axis_map(svg, "x"), axis_map(svg, "y")
    dots = [(num(c, "cx"), num(c, "cy")) for c in svg.iter(NS + "circle")]
    curves = [path_points(p.get("d")) for p in svg.iter(NS + "path") if p.get("clip-path")]
    check(len(dots) == 2 and len(curves) == 2, "%s: a curve and a dot per build" % title)
    for s in range(min(2, len(dots))):
        want_f = ref[s]["dither_resonances_Hz"][str(row + 1)]
        want_db = (ref[s]["direct_peaks_dB"][str(col + 1)] if row == col
                   else ref[s]["coupled_peaks_dB"]["H_%sr%s" % (a, b)])
        f, db = fx(dots[s][0]), fy(dots[s][1])
        check(abs(f - want_f) < 1.0, "%s build %d: dot at %.2f Hz, model peaks %.2f" % (title, s, f, want_f))
        check(abs(db - want_db) < 0.3, "%s build %d: dot at %.2f dB, model peaks %.2f" % (title, s, db, want_db))
        check(any(abs(p[0] - dots[s][0]) < 0.06 and abs(p[1] - dots[s][1]) < 0.06 for p in curves[s]),
              "%s build %d: the curve passes through its dot" % (title, s))
        if row == col:
            top = min(curves[s], key=lambda p: p[1])
            check(abs(fx(top[0]) - want_f) < 2.5, "%s: direct peak at %.1f Hz, resonance %.1f" % (
                title, fx(top[0]), want_f))
for f in fails[:30]:
    print(f)
sys.exit(1 if fails else 0)
PY
check "legends off the data, one notation per axis, Figure 7 against model peaks" "$PYTHON" charts.py
done_testing
