#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t250-monitor-page.sh - the monitor's page in a real browser, against a
# live server on a run being written.
#
# `ditherlab synth --live` writes the paper's after run in real time (a
# 0.5 s gap on point 3, channel 5y dead); `ditherlab monitor` serves it;
# headless Chromium, driven over the DevTools protocol (cdp.py, stdlib
# only), loads the page and runs its scripts.  Checked from the DOM and
# against the file itself read with h5py (never against the page's own
# earlier output):
#   - every chart drew data that ends after the file's length when the
#     page was opened, and the page redraws at least four times in 5 s,
#     the median redraw under 3 s after the writer's flush (0.5 s is
#     `make bench`'s to measure: this runs beside the whole suite);
#   - the spectrum of each selected channel, every vertex mapped back
#     through the drawn log amplitude and frequency axes, is
#     scipy.signal.welch of the same rows read with h5py (to 0.1 px); its
#     dither markers sit at the file's /rlg/gyros dither frequencies; the
#     channel selector changes what is drawn, and the quantity chooser
#     (PSD drawn is scipy's density the same way);
#   - the peaks table under the spectrum gives every selected channel's
#     tone of each gyro as the scenario has it (1 %, 0.05 Hz), the coupled
#     one (the gyro on that axis, per the file) in bold;
#   - the bar chart has a bar per measuring axis whose height, mapped
#     back, is the scenario's coupled amplitude, and a mark at the
#     reference run's (--reference, a finished run of the before build);
#   - the health table flags the dead channel and only it;
#   - completeness so far: point 3's is the file's share of rows not
#     missing, every other group's 100 %; the gap count is the file's;
#   - each gyro's drawn rate is the file's counts x scale x rate;
#   - a screenshot shows the curves in their colours where the spectrum
#     is (the rendering, not only the DOM);
#   - a writer frozen with SIGSTOP is shown stalled, one killed with
#     SIGKILL stopped, each in a banner, and the last data stay drawn;
#     after the monitor itself stops, a lost-connection banner;
#   - a finished run (closed cleanly) is said to be finished, and drawn;
#     with --select 1,2 the selector and the bars have those 6 channels;
#   - no console error, exception or failed request while the server runs.
# MONITOR_SCREENSHOT=PATH keeps the screenshot (docs/monitor.png is one).
. "$(dirname "$0")/../lib.sh"
cd "$T" || exit 1

CHROMIUM=$(command -v chromium || command -v chromium-browser)
if [ -z "$CHROMIUM" ]; then
	not_ok "chromium installed (scripts/install-deps test)"
	done_testing
fi

# Every process this test starts is stopped on every way out.
pids=""
stop_all() {
	[ -s "$T/chrome.pid" ] && pids="$pids $(cat "$T/chrome.pid")"
	for p in $pids; do kill "$p" 2>/dev/null; done
	for p in $pids; do { wait "$p"; } 2>/dev/null; done
	rm -rf "$T"
}
trap stop_all EXIT

free_port() { "$PYTHON" -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
# A finished run (closed cleanly) of the before build: the reference whose
# levels the live page shows beside the after build's, and served by a
# second monitor showing points 1 and 2 only.
"$DITHERLAB" synth --channels "$SRC/testdata/paper-imu.channels" --scenario "$SRC/testdata/paper-before.scenario" \
	--duration 8 -q -o done.h5
port2=$(free_port)
"$DITHERLAB" monitor done.h5 --listen "127.0.0.1:$port2" --select 1,2 2>monitor2.err &
pids="$pids $!"
# The live run, the after build.
port=$(free_port)
"$DITHERLAB" synth --channels "$SRC/testdata/paper-imu.channels" --scenario "$SRC/testdata/paper-after.scenario" \
	--duration 600 --live 1 --gap 3:3:0.5 --dead 5y -q -o run.h5 2>synth.err &
synth=$!
pids="$pids $synth"
# The monitor opens a file that exists; synth names it once its schema is in.
for _ in $(seq 100); do [ -f run.h5 ] && break; sleep 0.1; done
"$DITHERLAB" monitor run.h5 --listen "127.0.0.1:$port" --reference done.h5 2>monitor.err &
monitor=$!
pids="$pids $monitor"

cat >page.py <<'PY'
import json, os, re, signal, sys, time, urllib.request
import h5py
import numpy as np
import scipy.signal
from PIL import Image
sys.path.insert(0, os.environ["SRC"] + "/tests/monitor")
from cdp import Browser

base = "http://127.0.0.1:%s" % os.environ["PORT"]
fails = []
def check(cond, what):
    print(("ok    " if cond else "FAIL  ") + what)
    if not cond:
        fails.append(what)

def api(path):
    with urllib.request.urlopen(base + path, timeout=10) as r:
        return json.load(r)

def file_seconds():
    """Seconds of data in the file now, read with h5py as any reader would."""
    with h5py.File("run.h5", "r", libver="latest", swmr=True) as f:
        c = f["accel/counts"]
        c.refresh()
        return c.shape[0] / f["accel"].attrs["sample_rate_Hz"]

with h5py.File("run.h5", "r", libver="latest", swmr=True) as f:
    gyros = f["rlg/gyros"][...]
    dither = {g["name"].decode(): float(g["dither_Hz"]) for g in gyros}
    names = [n.decode() for n in f["accel/channels"]["name"]]
    fs = float(f["accel"].attrs["sample_rate_Hz"])

# the scenario's coupled amplitude of every measuring axis
def coupled_of(build):
    out, sec = {}, None
    for line in open(os.environ["SRC"] + "/testdata/paper-%s.scenario" % build):
        m = re.match(r"\[tone (\w+)-coupled\]", line)
        if m:
            sec = m.group(1)
        m = re.match(r"amplitude = ([\d.]+)", line)
        if m and sec:
            out[sec] = float(m.group(1))
            sec = None
    return out
coupled, coupled_ref = coupled_of("after"), coupled_of("before")
# every tone of the live (after) scenario: channel -> [(freq, amplitude)]
tones, cur = {}, {}
for line in open(os.environ["SRC"] + "/testdata/paper-after.scenario") :
    m = re.match(r"(channel|freq_Hz|amplitude) = ([\w.]+)", line)
    if m:
        cur[m.group(1)] = m.group(2)
    if len(cur) == 3:
        tones.setdefault(cur["channel"], []).append((float(cur["freq_Hz"]), float(cur["amplitude"])))
        cur = {}

# the server answers, the first spectrum segment is in, and the file
# holds a few seconds (the page is opened on a run well under way)
end, up = time.time() + 30, False
while time.time() < end and not up:
    try:
        api("/api/spectrum?channel=1x")
        up = True
    except Exception:
        time.sleep(0.3)
if not up:
    check(False, "the monitor serves /api/spectrum within 30 s")
    sys.exit(1)
while file_seconds() < 5 and time.time() < end + 10:
    time.sleep(0.2)

def spectrum_drawn(quantity):
    """The spectrum chart as drawn, every vertex mapped back through the
    drawn axes (decade ticks: 10 with the exponent as superscript, or
    plain numbers; linear frequency ticks) and compared with
    scipy.signal.welch of the same rows read with h5py, in the quantity
    of formats/monitor-api.md.  Returns the curves' channels and the
    frequency axis (Hz of a pixel, Hz per pixel)."""
    drawn = b.eval("[...document.querySelectorAll('#spectrum path[data-channel]')].map((p) => "
                   "[p.dataset.channel, Number(p.dataset.points), p.dataset.quantity, Number(p.dataset.firstRow), "
                   "Number(p.dataset.endRow), p.getAttribute('d')])")
    yt = b.eval("[...document.querySelectorAll('#spectrum g.axes text[text-anchor=end]')].map((t) => "
                "[t.firstChild.textContent, t.querySelector('tspan') ? t.querySelector('tspan').textContent : null, "
                "Number(t.getAttribute('y')) - 4])")
    dec = [(np.log10(float(a)) if e is None else float(e)) for a, e, _ in yt]
    check(len(dec) >= 3 and np.allclose(np.diff(dec), 1),
          "%s: log axis, a tick at every decade (%s)" % (quantity, [a + ("^" + e if e else "") for a, e, _ in yt]))
    ypx = [y for _, _, y in yt]
    decades_per_px = (dec[-1] - dec[0]) / (ypx[-1] - ypx[0])
    value = lambda py: 10 ** (dec[0] + (py - ypx[0]) * decades_per_px)
    xt = b.eval("[...document.querySelectorAll('#spectrum g.axes text[text-anchor=middle]')]"
                ".filter((t) => /^[\\d.]+$/.test(t.textContent))"
                ".map((t) => [Number(t.textContent), Number(t.getAttribute('x'))])")
    (f0, x0), (f1, x1) = xt[0], xt[-1]
    hz = lambda px: f0 + (px - x0) * (f1 - f0) / (x1 - x0)
    hz_per_px = (f1 - f0) / (x1 - x0)
    st = api("/api/status")
    N, H = int(round(fs / st["resolution_Hz"])), int(round(fs / st["resolution_Hz"] / 2))
    w = scipy.signal.get_window("hann", N)
    enbw = fs * np.sum(w ** 2) / np.sum(w) ** 2
    with h5py.File("run.h5", "r", libver="latest", swmr=True) as f:
        for ch, n, q, r0, r1, dpath in drawn:
            k = names.index(ch)
            x = f["accel/counts"][r0:r1, k] * f["accel/conversion"][k] + f["accel/offset"][k]
            fr, p = scipy.signal.welch(x, fs, window="hann", nperseg=N, noverlap=N - H, detrend="constant",
                                       scaling="density")
            ref = {"psd": p, "asd": np.sqrt(p), "rms": np.sqrt(p * enbw), "peak": np.sqrt(2 * p * enbw)}[quantity]
            if quantity == "peak":
                ref[0] = np.sqrt(p[0] * enbw)   # DC: peak = rms
            pts = np.array([[float(a), float(b2)] for a, b2 in re.findall(r"[ML]([\d.]+) ([\d.]+)", dpath)])
            fd, vd = hz(pts[:, 0]), value(pts[:, 1])
            line = np.rint(fd / (fs / N)).astype(int)
            # 0.1 px: the page writes coordinates to 0.05 px; tick labels 4 px off the line
            xerr = np.max(np.abs(fd - line * fs / N)) / hz_per_px
            yerr = np.max(np.abs(np.log10(vd) - np.log10(ref[line]))) / abs(decades_per_px)
            check(q == quantity and n == len(ref) and len(pts) == n and xerr < 0.1 and yerr < 0.1,
                  "%s: the %d drawn lines are scipy.signal.welch of rows %d-%d (%s), worst %.3f px in x, "
                  "%.3f px in y" % (ch, len(pts), r0, r1, q, xerr, yerr))
    return [c[0] for c in drawn], hz, hz_per_px

# a timeout's SIGTERM ends the checks through the finally below, which
# closes Chromium; its pid is also left for the shell's trap
signal.signal(signal.SIGTERM, lambda *_: sys.exit("stopped by SIGTERM (timeout)"))
b = Browser(os.environ["CHROMIUM"], os.path.abspath("profile"), os.path.abspath("chrome.log"))
open("chrome.pid", "w").write("%d\n" % b.proc.pid)
try:
    # ---- a finished run: said so, its data drawn
    b.open("http://127.0.0.1:%s/" % os.environ["PORT2"])
    fin = b.wait_for("document.body.dataset.writer === 'finished' && "
                     "Number(document.getElementById('spectrum').dataset.points) > 0 && "
                     "Number(document.getElementById('levels').dataset.points) > 0 && "
                     "document.getElementById('banner').textContent", 20)
    check(bool(fin) and "finished" in fin, "a finished run: %r" % fin)
    listed = b.eval("[...document.querySelectorAll('#chsel input')].map((c) => c.value)")
    nbars = b.eval("document.querySelectorAll('#levels rect[data-channel]').length")
    check(listed == ["1x", "1y", "1z", "2x", "2y", "2z"] and nbars == 6,
          "--select 1,2: the selector lists %s, %d bars" % (listed, nbars))
    check(not b.errors, "no console error on the finished run's page: %s" % (b.errors[:5],))

    # ---- the live run
    t_open = file_seconds()
    b.open(base + "/")
    DATA = "(id) => Object.assign({}, document.getElementById(id).dataset)"
    newest = ("['spectrum','levels','gyros','health'].every((id) => "
              "Number(document.getElementById(id).dataset.newestS) > %r)" % t_open)
    check(b.wait_for(newest, 40), "every chart drew data ending after the %.1f s the file held at load" % t_open)
    u1, t1 = int(b.eval("document.body.dataset.updates")), time.monotonic()
    b.pump(5)
    u2, t2 = int(b.eval("document.body.dataset.updates")), time.monotonic()
    check(u2 - u1 >= 4, "%d redraws in %.1f s (the server pushes each second)" % (u2 - u1, t2 - t1))
    lags = [int(v) for v in (b.eval("document.body.dataset.lagMs") or "").split()]
    # The issue asks for 0.5 s, which `make bench` measures on a quiet
    # machine (here the median is 0.15-0.3 s at a load of 2); this test
    # shares two cores with the whole suite (1 s medians at a load of 15),
    # so it catches only a page that redraws late or not on every push.
    check(len(lags) >= 4 and 0 < np.median(lags) < 3000,
          "a flushed second is on the page in under 3 s (median %s ms of %s)" % (
              np.median(lags) if lags else "-", lags))
    d = {k: b.eval("(%s)('%s')" % (DATA, k)) for k in ("spectrum", "levels", "gyros", "health")}
    check(float(d["spectrum"]["newestS"]) <= file_seconds() + 1e-9, "the spectrum's data are in the file")

    # ---- spectrum: every line of each selected channel, log axis, markers
    sel = b.eval("[...document.querySelectorAll('#chsel input:checked')].map((c) => c.value)")
    check(sel == ["1x", "1y", "1z"], "point 1's axes selected at start (%s)" % sel)
    curves, hz, hz_per_px = spectrum_drawn("peak")
    check(curves == sel, "one curve per selected channel")
    marks = b.eval("[...document.querySelectorAll('#spectrum line.dither')].map((l) => Number(l.getAttribute('x1')))")
    check(len(marks) == len(dither), "a dither marker per gyro (%d)" % len(marks))
    for (name, fd), px in zip(sorted(dither.items()), marks):
        check(abs(hz(px) - fd) < 0.5 * hz_per_px, "%s marker at %.2f Hz, the file's dither %.2f Hz" % (name, hz(px), fd))

    # ---- levels: a bar per axis, heights the scenario's coupled amplitudes
    bars = b.eval("[...document.querySelectorAll('#levels rect[data-channel]')].map((r) => "
                  "[r.dataset.channel, Number(r.getAttribute('y')), Number(r.getAttribute('height'))])")
    # the dead 5y has no tone to estimate: no bar, or one of height 0
    check(sorted(c for c, _, _ in bars if c != "5y") == sorted(n for n in names if n != "5y"),
          "a bar per live measuring axis (%d)" % len(bars))
    yt = b.eval("[...document.querySelectorAll('#levels g.axes text[text-anchor=end]')]"
                ".map((t) => [Number(t.textContent), Number(t.getAttribute('y')) - 4])")
    (v0, p0), (v1, p1) = yt[0], yt[-1]
    level = lambda py: v0 + (py - p0) * (v1 - v0) / (p1 - p0)
    px_per_unit = abs((p1 - p0) / (v1 - v0))
    bad = []
    for ch, y, h in bars:
        got, want = level(y), coupled.get(ch, 0.0)
        if ch == "5y":
            want = 0.0  # dead: reads zero
        if abs(got - want) > 0.01 * want + 1.0 / px_per_unit:
            bad.append("%s %.3f (scenario %.3f)" % (ch, got, want))
    check(not bad, "bar heights are the scenario's coupled amplitudes to 1%% + 1 px: %s" % bad[:4])
    refs = b.eval("[...document.querySelectorAll('#levels line.reference')].map((l) => "
                  "Number(l.getAttribute('y1')))")
    bad = []
    for (ch, _, _), y in zip(bars, refs):
        got, want = level(y), coupled_ref[ch]
        if abs(got - want) > 0.01 * want + 1.0 / px_per_unit:
            bad.append("%s %.3f (before scenario %.3f)" % (ch, got, want))
    check(len(refs) == len(bars) and not bad,
          "a reference mark per axis at the before run's coupled amplitude to 1%% + 1 px: %s" % bad[:4])

    # ---- the peaks table under the spectrum: every gyro's tone, as read
    cells = b.eval("[...document.querySelectorAll('#peaks tbody td[data-gyro]')].map((td) => "
                   "[td.parentNode.dataset.channel, td.dataset.gyro, td.textContent, td.classList.contains('coupled')])")
    bad, seen = [], set()
    for ch, g, text, bold in cells:
        m = re.match(r"([\d.e+-]+) at ([\d.]+) Hz", text)
        fd = dither[g]
        want = [t for t in tones.get(ch, []) if abs(t[0] - fd) < 5]
        on_axis = gyros["axis"][sorted(dither).index(g)].decode() == ch[-1]
        if not m or len(want) != 1 or abs(float(m.group(1)) / want[0][1] - 1) > 0.01 or \
                abs(float(m.group(2)) - want[0][0]) > 0.05 or bold != on_axis:
            bad.append("%s %s %r (scenario %s)" % (ch, g, text, want))
        seen.add(ch)
    check(len(cells) == len(sel) * len(dither) and seen == set(sel) and not bad,
          "the peaks table: each selected channel's tone of every gyro, amplitude to 1%%, frequency to "
          "0.05 Hz, the coupled one bold: %s" % bad[:3])

    # ---- health: the dead channel flagged, the others not flat
    rows = b.eval("[...document.querySelectorAll('#health tbody tr')].map((r) => "
                  "[r.cells[0].textContent, r.dataset.flagged || ''])")
    check(len(rows) == len(names), "a health row per channel (%d)" % len(rows))
    flat = [c for c, f in rows if re.search(r"flat|disconnected|dead", f)]
    check(flat == ["5y"], "only the dead channel 5y is flagged flat (%s)" % flat)

    # ---- completeness of the data so far and the gap count, from the file
    comp = b.eval("(() => { const t = document.getElementById('complete'); return [Number(t.dataset.rows), "
                  "[...t.tBodies[0].rows].map((r) => [r.cells[0].textContent, r.cells[1].textContent])]; })()")
    rows_seen, table = comp
    with h5py.File("run.h5", "r", libver="latest", swmr=True) as f:
        c = f["accel/counts"]
        col = c[:rows_seen, names.index("3x")]
        lost = int(np.sum(col == f["accel"].attrs["missing_value"]))
        n_gaps = f["quality/gaps"].shape[0]
    shown = dict(table)
    want = 100.0 * (rows_seen - lost) / rows_seen
    got = float(shown.get("point 3", "nan %").split()[0])
    check(lost == 1024 and abs(got - want) < 0.0006,
          "point 3 complete so far: %.3f %% shown, %.4f %% in the file (%d of %d rows missing)" % (
              got, want, lost, rows_seen))
    check(all(v == "100.0 %" for k, v in table if k != "point 3"), "every other group 100.0 %% so far (%s)" % table)
    tiles = dict(b.eval("[...document.querySelectorAll('#tiles .tile')].map((t) => "
                        "[t.querySelector('.k').textContent, t.querySelector('.v').textContent])"))
    check(tiles.get("gaps") == str(n_gaps), "gaps tile %s, the file's /quality/gaps has %d" % (tiles.get("gaps"), n_gaps))

    # ---- gyros
    # each gyro's drawn curve, mapped back through the chart's tick labels,
    # is its rate in the file: counts x scale x rate (formats/runfile.md)
    g = b.eval("(() => { const s = document.getElementById('gyros'), t = (a) => "
               "[...s.querySelectorAll('g.axes text[text-anchor=' + a + ']')].filter((e) => /^-?[\\d.]+$/.test(e.textContent))"
               ".map((e) => [Number(e.textContent), Number(e.getAttribute(a === 'end' ? 'y' : 'x'))]);"
               " return {x: t('middle'), y: t('end'), paths: [...s.querySelectorAll('path[data-gyro]')]"
               ".map((p) => [p.dataset.gyro, p.getAttribute('d')])}; })()")
    (a0, ax0), (a1, ax1) = g["x"][0], g["x"][-1]
    (b0, by0), (b1, by1) = g["y"][0], g["y"][-1]
    by0, by1 = by0 - 4, by1 - 4   # labels sit 4 px below their grid line
    check([n for n, _ in g["paths"]] == sorted(dither), "a rate curve per gyro (%s)" % [n for n, _ in g["paths"]])
    with h5py.File("run.h5", "r", libver="latest", swmr=True) as f:
        r = f["rlg"]
        for k, (name, dpath) in enumerate(g["paths"]):
            pts = np.array([[float(u), float(v)] for u, v in re.findall(r"[ML]([\d.]+) ([\d.]+)", dpath)])
            t = a0 + (pts[:, 0] - ax0) * (a1 - a0) / (ax1 - ax0)
            rate = b0 + (pts[:, 1] - by0) * (b1 - b0) / (by1 - by0)
            rows = np.rint(t * r.attrs["rate_Hz"] - 1).astype(int)
            want = r["counts"][rows, k] * gyros["scale_arcsec_per_count"][k] * r.attrs["rate_Hz"]
            px = abs((by1 - by0) / (b1 - b0))
            err = np.max(np.abs(rate - want)) * px
            check(len(pts) >= 5 and np.all(r["valid"][rows, k] == 1) and err < 0.15,
                  "%s: %d drawn seconds are the file's rate to %.3f px" % (name, len(pts), err))

    # ---- the channel selector
    b.eval("[...document.querySelectorAll('#chsel button')].find((x) => x.textContent === 'all z').click()")
    check(b.wait_for("document.querySelectorAll('#spectrum path[data-channel]').length === 8", 10),
          "'all z' draws the eight z channels")
    b.eval("[...document.querySelectorAll('#chsel button')].find((x) => x.textContent === 'none').click()")
    b.eval("document.querySelector('#chsel input[value=\"1x\"]').click()")
    b.eval("document.querySelector('#chsel input[value=\"1y\"]').click()")
    b.eval("document.querySelector('#chsel input[value=\"1z\"]').click()")
    check(b.wait_for("document.querySelectorAll('#spectrum path[data-channel]').length === 3", 10),
          "unticking and ticking channels redraws 1x 1y 1z")
    # the quantity chooser: PSD drawn is scipy's density
    b.eval("(() => { const s = document.getElementById('quantity'); s.value = 'psd';"
           " s.dispatchEvent(new Event('change')); })()")
    check(b.wait_for("[...document.querySelectorAll('#spectrum path[data-channel]')]"
                     ".every((p) => p.dataset.quantity === 'psd')", 10), "'PSD' redraws the spectrum as PSD")
    spectrum_drawn("psd")
    b.eval("(() => { const s = document.getElementById('quantity'); s.value = 'peak';"
           " s.dispatchEvent(new Event('change')); })()")
    b.wait_for("[...document.querySelectorAll('#spectrum path[data-channel]')]"
               ".every((p) => p.dataset.quantity === 'peak')", 10)
    b.pump(1.5)

    # ---- the rendering: curve colours inside the spectrum's box
    b.screenshot("monitor.png")
    box = b.eval("(() => { const r = document.getElementById('spectrum').getBoundingClientRect();"
                 " return [r.left, r.top + scrollY, r.right, r.bottom + scrollY]; })()")
    cols = b.eval("[...document.querySelectorAll('#spectrum path[data-channel]')].map((p) => p.getAttribute('stroke'))")
    rgb = np.asarray(Image.open("monitor.png").convert("RGB")).astype(int)
    x0, y0, x1, y1 = [int(round(v)) for v in box]
    inner = rgb[y0:y1, x0:x1]
    for c in cols:
        want = np.array([int(c[i:i + 2], 16) for i in (1, 3, 5)])
        n = int(np.sum(np.all(np.abs(inner - want) <= 40, axis=2)))
        check(n > 300, "screenshot: %d pixels of curve colour %s in the spectrum" % (n, c))
    errors_live = list(b.errors)

    # ---- the writer hangs (SIGSTOP): stalled after 5 s without a flush
    synth = int(os.environ["SYNTH_PID"])
    os.kill(synth, signal.SIGSTOP)
    t_stop = time.monotonic()
    stalled = b.wait_for("document.body.dataset.writer === 'stalled' && "
                         "document.getElementById('banner').textContent.includes('STALLED')", 15)
    check(bool(stalled), "a stopped (SIGSTOP) writer is shown stalled after %.1f s" % (time.monotonic() - t_stop))

    # ---- the writer dies
    os.kill(synth, signal.SIGKILL)
    t_kill = time.monotonic()
    state = b.wait_for("['stopped','crashed'].includes(document.body.dataset.writer) && "
                       "document.getElementById('banner').classList.contains('show') && "
                       "document.body.dataset.writer", 20)
    check(bool(state), "after SIGKILL of the writer: '%s' in %.1f s, banner: %r" % (
        state, time.monotonic() - t_kill, b.eval("document.getElementById('banner').textContent")))
    check(int(b.eval("document.getElementById('spectrum').dataset.points")) > 1000 and
          int(b.eval("document.getElementById('levels').dataset.points")) == len(names),
          "the last data are still drawn after the writer stopped")
    check(not b.errors, "no console error, exception or failed request: %s" % (b.errors[:5],))
    if os.environ.get("MONITOR_SCREENSHOT"):
        os.replace("monitor.png", os.environ["MONITOR_SCREENSHOT"])

    # ---- the monitor goes away: the page says it is blind
    os.kill(int(os.environ["MONITOR_PID"]), signal.SIGTERM)
    lost = b.wait_for("document.getElementById('banner').textContent.includes('connection')", 15)
    check(bool(lost), "after the monitor stopped: a lost-connection banner")
finally:
    b.close()
sys.exit(1 if fails else 0)
PY
# (the braces keep bash's "Killed" notice of the writer out of the output)
{ PORT=$port PORT2=$port2 SYNTH_PID=$synth MONITOR_PID=$monitor CHROMIUM=$CHROMIUM SRC=$SRC \
	timeout 240 "$PYTHON" page.py >page.out 2>&1; } 2>/dev/null
st=$?
while read -r word rest; do
	case $word in
	ok) ok "$rest" ;;
	FAIL) not_ok "$rest" ;;
	esac
done <page.out
if [ $st = 0 ]; then ok "browser checks ran to the end"; else
	not_ok "browser checks ran to the end (status $st)"; grep -v -E '^(ok|FAIL) ' page.out | tail -15 | sed 's/^/# /'
	sed 's/^/# monitor: /' monitor.err | tail -5
fi
done_testing
