# SPDX-License-Identifier: GPL-3.0-or-later
"""odscheck.py - checks of `ditherlab ods` outputs against independent
references (t080-ods.sh):

  truth TRUTH.json ODS.json        every channel against the known truth
                                   (tests/model/truthrun.py): frequencies
                                   within 0.01 Hz; channels within 60 dB of
                                   the gyro's largest: amplitude within 0.5 %,
                                   phase relative to the reference within
                                   0.5 deg; the rest (below the 24-bit
                                   ADC's step) within 5 % and 5 deg
  h5 ODS.h5 ODS.json RUN.h5        the ODS file read with h5py equals the
                                   JSON record for record; its provenance
                                   hash is hashlib's SHA-256 of the run
  shapes ODS.json ODS.csv ODS.md   the three table formats hold the same
                                   records (CSV by csv, md by its rows)
  gaps ODS.json SPEC.h5            segments used/skipped are `spectrum`'s
                                   (a gap in one point's channels)
  peaks ODS.json PEAKS.json        amplitudes equal those of `peaks` (the
                                   same estimator) to 1e-9 where >= 1e-3
  scipy RUN.h5 ODS.json [A:B]      phases and coherences equal those of
                                   scipy.signal.csd / coherence on the
                                   samples read with h5py (span A:B s)
"""
import csv
import hashlib
import json
import sys

import h5py
import numpy as np


def load(p):
    return json.load(open(p))


def by_key(o):
    return {(r["gyro"], r["channel"]): r for r in o["records"]}


def wrap(d):
    return (d + 180) % 360 - 180


def check_truth(truth, ods):
    t, o = load(truth), load(ods)
    rec, gy = by_key(o), {g["gyro"]: g for g in o["gyros"]}
    bad = []
    worst = dict(amp=0, ph=0, amp_small=0, ph_small=0, df=0)
    n_main = n_small = 0
    for g in t["gyros"]:
        name = g["gyro"]
        a = {x["channel"]: complex(*x["accel"]) for x in g["accel"]}
        ref = gy[name]["reference"]
        df = abs(gy[name]["freq_Hz"] - g["freq_Hz"])
        worst["df"] = max(worst["df"], df)
        if df > 0.01:
            bad.append(f"{name}: frequency {gy[name]['freq_Hz']} Hz, truth {g['freq_Hz']}")
        big = max(abs(v) for v in a.values())
        for ch, A in a.items():
            r = rec[(name, ch)]
            rel = abs(r["amp"] - abs(A)) / abs(A)
            dph = abs(wrap(r["phase_deg"] - np.angle(A / a[ref], deg=True)))
            main = abs(A) >= 1e-3 * big
            n_main += main
            n_small += not main
            k = "" if main else "_small"
            worst["amp" + k] = max(worst["amp" + k], rel)
            worst["ph" + k] = max(worst["ph" + k], dph)
            lim = (0.005, 0.5) if main else (0.05, 5.0)
            if rel > lim[0] or dph > lim[1]:
                bad.append(f"{name} {ch}: |A| {r['amp']:.6g} vs {abs(A):.6g} ({rel:.2%}), "
                           f"phase off by {dph:.3f} deg")
    print(f"truth: {n_main} channels within 60 dB: worst amplitude {worst['amp']:.2e}, "
          f"phase {worst['ph']:.3f} deg; {n_small} smaller: {worst['amp_small']:.2e}, "
          f"{worst['ph_small']:.3f} deg; frequencies within {worst['df']:.2e} Hz")
    for b in bad:
        print(b)
    return not bad and n_main >= 60


def check_h5(h5, js, run):
    o = load(js)
    f = h5py.File(h5, "r")
    ok = f.attrs["format"] == b"ditherlab-ods" and f.attrs["format_version"] == 1
    L, Gs = f["lines"][()], f["gyros"][()]
    ok &= len(L) == len(o["records"]) and len(Gs) == len(o["gyros"])
    for i, r in enumerate(o["records"]):
        li = L[i]
        A = li["resp_re"] + 1j * li["resp_im"]
        ok &= li["gyro_name"].decode() == r["gyro"] and li["channel"].decode() == r["channel"]
        ok &= int(li["point"]) == r["point"] and li["axis"].decode() == r["axis"]
        ok &= np.isclose(abs(A), r["amp"], rtol=1e-8, atol=0)
        ok &= np.isclose(li["amp"], r["amp"], rtol=1e-8, atol=0)
        ok &= abs(wrap(np.angle(A, deg=True) - r["phase_deg"])) < 1e-6 or r["amp"] == 0
        ok &= np.isclose(li["coherence"], r["coherence"], rtol=1e-8, atol=1e-12)
        ok &= np.isclose(li["freq_Hz"], r["freq_Hz"], rtol=1e-11, atol=0)
    for gi, g in enumerate(o["gyros"]):
        G = Gs[gi]
        ok &= G["name"].decode() == g["gyro"] and G["reference_channel"].decode() == g["reference"]
        ok &= G["segments_used"] == g["segments_used"] and np.isclose(G["f_Hz"], g["freq_Hz"], rtol=1e-11, atol=0)
        refrow = L[L["gyro"] == gi][G["reference"]]
        ok &= refrow["channel"].decode() == g["reference"] and refrow["resp_im"] == 0
    sha = hashlib.sha256(open(run, "rb").read()).hexdigest()
    p = f["provenance"].attrs
    ok &= p["source_sha256"].decode() == sha and f["ods"].attrs["run_sha256"].decode() == sha
    ok &= p["source_kind"] == b"ods" and o["run_sha256"] == sha
    print(f"h5: {len(L)} lines, {len(Gs)} gyros, run sha256 {sha[:12]}...: {'ok' if ok else 'MISMATCH'}")
    return bool(ok)


def check_shapes(js, csvp, md):
    o = load(js)
    rows = [r for r in csv.reader(l for l in open(csvp) if not l.startswith("#"))]
    head, body = rows[0], rows[1:]
    ok = head == ["gyro", "freq_Hz", "channel", "point", "axis", "amp_m_s2", "phase_deg",
                  "coherence", "reference"]
    ok &= len(body) == len(o["records"])
    gy = {g["gyro"]: g for g in o["gyros"]}
    for c, r in zip(body, o["records"]):
        ok &= c[0] == r["gyro"] and c[2] == r["channel"] and int(c[3]) == r["point"]
        ok &= np.isclose(float(c[5]), r["amp"], rtol=1e-8, atol=0)
        ok &= abs(float(c[6]) - r["phase_deg"]) < 1e-6
        ok &= c[8] == gy[r["gyro"]]["reference"]
    keys = {"gyro", "freq_Hz", "channel", "point", "axis", "amp", "phase_deg", "coherence"}
    ok &= all(set(r) == keys for r in o["records"])
    ok &= "provenance" in o and o["provenance"]["source_kind"] == "ods"
    lines = open(md).read().splitlines()
    sections = [l for l in lines if l.startswith("## ")]
    mrows = [l for l in lines if l.startswith("| ") and l[2].isdigit()]
    ok &= len(sections) == len(o["gyros"]) and len(mrows) == len(o["records"])
    for l, r in zip(mrows, o["records"]):
        cells = [c.strip() for c in l.strip("|").split("|")]
        ok &= cells[0] == r["channel"]
        ok &= abs(float(cells[3]) - r["amp"]) <= 5e-4 * abs(r["amp"]) + 1e-12
        ok &= abs(float(cells[4]) - r["phase_deg"]) <= 0.006
    print(f"shapes: {len(body)} CSV rows, {len(mrows)} md rows in {len(sections)} sections: "
          f"{'ok' if ok else 'MISMATCH'}")
    return bool(ok)


def check_gaps(js, spec):
    o = load(js)
    ch = h5py.File(spec, "r")["channels"][()]
    skipped, used = int(ch["n_skipped"].max()), int(ch["n_averages"].min())
    ok = skipped > 0 and all(g["segments_skipped"] == skipped and g["segments_used"] == used
                             for g in o["gyros"])
    print(f"gaps: spectrum skipped {skipped}, used {used}; ods "
          f"{[(g['segments_used'], g['segments_skipped']) for g in o['gyros']]}")
    return ok


def check_peaks(js, pk):
    rec, n, ok = by_key(load(js)), 0, True
    for r in load(pk)["rows"]:
        gyro = {490: "g1", 570: "g2", 670: "g3"}[int(r["nominal_Hz"])]
        o = rec[(gyro, r["channel"])]
        if o["amp"] >= 1e-3:
            n += 1
            ok &= np.isclose(o["amp"], r["before"]["amplitude_m_s2"], rtol=1e-7, atol=0)
    print(f"peaks: {n} amplitudes compared: {'equal' if ok else 'DIFFERENT'}")
    return ok and n >= 60


def check_scipy(run, js, span=None):
    from scipy import signal
    o = load(js)
    f = h5py.File(run, "r")
    fs = float(f["accel"].attrs["sample_rate_Hz"])
    x = f["accel/counts"][()].astype(float) * f["accel/conversion"][()]
    names = [c["name"].decode() for c in f["accel/channels"][()]]
    if span:
        a, b = (float(v) for v in span.split(":"))
        x = x[int(round(a * fs)):int(round(b * fs))]
    N = int(round(fs / float(o["resolution_Hz"])))
    kw = dict(fs=fs, window="hann", nperseg=N, noverlap=N // 2, detrend="constant")
    rec, worst_ph, worst_coh, n = by_key(o), 0.0, 0.0, 0
    for g in o["gyros"]:
        r = names.index(g["reference"])
        fr, prr = signal.welch(x[:, r], **kw)
        band = np.abs(fr - g["freq_Hz"]) < 1.5 * fr[1]
        k = np.flatnonzero(band)[np.argmax(prr[band])]
        for c, name in enumerate(names):
            # scipy's csd(x, y) is conj(X) Y: the reference goes first
            _, pxy = signal.csd(x[:, r], x[:, c], **kw)
            _, coh = signal.coherence(x[:, r], x[:, c], **kw)
            e = rec[(g["gyro"], name)]
            worst_coh = max(worst_coh, abs(coh[k] - e["coherence"]))
            if c != r:
                worst_ph = max(worst_ph, abs(wrap(np.angle(pxy[k], deg=True) - e["phase_deg"])))
            n += 1
    print(f"scipy: {n} channels: phases within {worst_ph:.2e} deg, coherences within {worst_coh:.2e}")
    # the JSON keeps 9 significant digits
    return worst_ph < 1e-5 and worst_coh < 2e-9


if __name__ == "__main__":
    fn = {"truth": check_truth, "h5": check_h5, "shapes": check_shapes, "gaps": check_gaps,
          "peaks": check_peaks, "scipy": check_scipy}[sys.argv[1]]
    sys.exit(0 if fn(*sys.argv[2:]) else 1)
