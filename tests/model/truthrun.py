# SPDX-License-Identifier: GPL-3.0-or-later
"""truthrun.py - runs with a known truth for issue 14 (ods, model torque,
model fit, trim optimisation), built WITHOUT ditherlab's model code: the
responses come from refmodel.py (an independent numpy derivation of the
9-DOF model), the samples are written as a 24-channel float WAV (scipy's
writer) with an RLG side-file CSV, and `ditherlab acquire` imports them as
any measured recording.

A block whose mass properties are not the nominal file's:

    truthrun.py imu NOMINAL.imu OUT.imu [--centroid-mm X,Y,Z]
                [--inertia-offdiag-kg-mm2 IXY,IXZ,IYZ]

writes NOMINAL.imu with `centroid_mm` and the off-diagonal elements of
`inertia_kg_mm2` replaced (tensor elements, i.e. MINUS the products of
inertia, as formats/imu-file.md says; the diagonal is kept).

The truth of a run:

    truthrun.py accel IMU CHANNELS TORQUES.json      -> truth JSON on stdout

TORQUES.json: {"torque_Nm": {"g1": [re, im], "g2": [...], ...},
               "freq_Hz": {"g1": 490.8, ...}}        (freq_Hz optional)
Gyro gN is the N-th [gyro] of the IMU file and the N-th of the channel
table (their axes must agree).  A gyro without freq_Hz dithers at its
in-system resonance (refmodel's dither mode, the undamped eigenfrequency
with the largest share of that gyro's flexure energy).  The truth JSON:

    {"imu": ..., "channels": ..., "gyros": [
       {"gyro": "g1", "axis": "y", "freq_Hz": f, "torque_Nm": [re, im],
        "dither_arcsec": peak flexure angle of the gyro itself,
        "accel": [{"channel": "1x", "point": 1, "axis": "x",
                   "accel": [re, im]}, ...]}, ...]}

with the measured acceleration of a channel a(t) = sum over gyros of
Re(accel e^{i 2 pi f t}) (m/s^2; ditherlab's ODS convention), in the
channel table's order, at the table's point positions and axes.

A run:

    truthrun.py run IMU CHANNELS TORQUES.json PREFIX [--duration S]
                [--noise M_S2] [--seed N] [--ditherlab PATH]

writes PREFIX.wav (the sum of the tones plus white Gaussian noise of
--noise m/s^2 RMS per channel, default 0.002; 30 s by default),
PREFIX-rlg.csv (one datum per second per gyro: a constant rate plus
noise, as a DAQ sends), PREFIX-truth.json (the above plus duration,
noise, seed) and, with ditherlab from --ditherlab or $DITHERLAB,
PREFIX.h5 through `ditherlab acquire`.
"""
import argparse
import configparser
import json
import os
import re
import subprocess
import sys

import numpy as np
from scipy.io import wavfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import refmodel  # noqa: E402

G = 9.80665
FULL_COUNTS = 2.0 ** 23
ARCSEC = 180 / np.pi * 3600


def read_channels(path):
    """The channel table's points, axes, audio scaling and gyros, read with
    configparser (not ditherlab's libinih reader)."""
    cp = configparser.ConfigParser(inline_comment_prefixes=(";",), comment_prefixes=(";", "#"))
    cp.optionxform = str
    cp.read(path)
    daq = cp["daq"]
    fs = float(daq["sample_rate_Hz"])
    chans = []
    p = 1
    while f"point {p}" in cp:
        sec = cp[f"point {p}"]
        pos = np.array(refmodel.nums(sec["position_mm"])) * 1e-3
        for a in "xyz":
            def key(k, dflt):
                return float(sec.get(f"{a}_{k}", sec.get(k, daq.get(k, dflt))))
            sens = key("sensitivity_mV_per_g", "10")
            fsv = key("full_scale_V", "1.0")
            sign = float(sec.get(f"{a}_sign", "1"))
            assert float(sec.get(f"{a}_offset_m_per_s2", "0")) == 0, "offsets are not modelled"
            assert f"{a}_audio_channel" not in sec, "audio channels must be in table order"
            # m/s^2 that a full-scale (1.0) audio sample stands for
            chans.append(dict(name=f"{p}{a}", point=p, axis=a, pos=pos,
                              e=np.eye(3)["xyz".index(a)],
                              full=sign * fsv / (sens / 1000) * G))
        p += 1
    gyros = []
    g = 1
    while f"gyro {g}" in cp:
        sec = cp[f"gyro {g}"]
        gyros.append(dict(name=f"g{g}", axis=sec["axis"].strip(),
                          scale=float(sec.get("scale_arcsec_per_count", "1"))))
        g += 1
    return fs, chans, gyros


def truth(imu_path, chan_path, spec):
    imu = refmodel.Imu(imu_path)
    fs, chans, gyros = read_channels(chan_path)
    if len(gyros) != imu.ng:
        sys.exit(f"{chan_path} has {len(gyros)} gyros, {imu_path} {imu.ng}")
    f_mode = imu.dither_freqs()
    out = []
    for g, gy in enumerate(gyros):
        n = imu.gyro[g]["n"]
        if abs(n["xyz".index(gy["axis"])]) < 0.999:
            sys.exit(f"gyro {g + 1}: axis {gy['axis']} in {chan_path}, {n} in {imu_path}")
        T = complex(*spec["torque_Nm"][gy["name"]])
        f = float(spec.get("freq_Hz", {}).get(gy["name"], f_mode[g]))
        w = 2 * np.pi * f
        q = imu.response(w)[:, g] * T
        acc = []
        for c in chans:
            a = -w * w * (imu.point_row(c["pos"], c["e"]) @ q)
            acc.append(dict(channel=c["name"], point=c["point"], axis=c["axis"],
                            accel=[a.real, a.imag]))
        out.append(dict(gyro=gy["name"], axis=gy["axis"], freq_Hz=f, torque_Nm=[T.real, T.imag],
                        dither_arcsec=abs(q[6 + g]) * ARCSEC, accel=acc))
    return dict(imu=imu_path, channels=chan_path, sample_rate_Hz=fs, gyros=out)


def write_run(t, chan_path, prefix, duration, noise, seed, ditherlab):
    fs, chans, gyros = read_channels(chan_path)
    rng = np.random.default_rng(seed)
    n = int(round(duration * fs))
    tt = np.arange(n) / fs
    x = rng.normal(0.0, noise, (n, len(chans)))
    for g in t["gyros"]:
        e = np.exp(2j * np.pi * g["freq_Hz"] * tt)
        for c, a in enumerate(g["accel"]):
            x[:, c] += (complex(*a["accel"]) * e).real
    full = np.array([c["full"] for c in chans])
    samples = (x / full).astype(np.float32)
    if np.abs(samples).max() >= 1:
        sys.exit("the accelerations exceed the ADC's full scale: smaller torques")
    wavfile.write(prefix + ".wav", int(fs), samples)
    with open(prefix + "-rlg.csv", "w") as f:
        f.write("second," + ",".join(g["name"] for g in gyros) + "\n")
        for s in range(int(duration)):
            # a constant rate (arcsec/s) plus angle noise, in the DAQ's counts
            counts = [round((10.0 + 2 * k + rng.normal(0, 0.01)) / g["scale"])
                      for k, g in enumerate(gyros)]
            f.write(f"{s}," + ",".join(str(c) for c in counts) + "\n")
    t.update(duration_s=duration, noise_m_s2=noise, seed=seed)
    with open(prefix + "-truth.json", "w") as f:
        json.dump(t, f, indent=1)
    if ditherlab:
        subprocess.run([ditherlab, "acquire", "-q", "--from", prefix + ".wav", "--rlg",
                        prefix + "-rlg.csv", "--channels", chan_path, "--label", "truth",
                        "-o", prefix + ".h5"], check=True)


def write_imu(src, dst, centroid, offdiag):
    text = open(src).read()
    if centroid is not None:
        text, k = re.subn(r"(?m)^centroid_mm\s*=.*$",
                          "centroid_mm = " + ", ".join(f"{v:.9g}" for v in centroid), text)
        assert k == 1, "the nominal file needs one centroid_mm line"
    if offdiag is not None:
        m = re.search(r"(?m)^inertia_kg_mm2\s*=(.*)$", text)
        assert m, "the nominal file needs an inertia_kg_mm2 line"
        I = np.array(refmodel.nums(m.group(1))).reshape(3, 3)
        I[0, 1] = I[1, 0] = offdiag[0]
        I[0, 2] = I[2, 0] = offdiag[1]
        I[1, 2] = I[2, 1] = offdiag[2]
        np.linalg.cholesky(I)  # still positive definite
        text = text[:m.start()] + "inertia_kg_mm2 = " + ", ".join(
            f"{v:.9g}" for v in I.ravel()) + text[m.end():]
    open(dst, "w").write(text)


def main():
    ap = argparse.ArgumentParser(description="known-truth runs (see the module text)")
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("imu")
    p.add_argument("nominal")
    p.add_argument("out")
    p.add_argument("--centroid-mm", type=refmodel.nums)
    p.add_argument("--inertia-offdiag-kg-mm2", type=refmodel.nums)
    p = sub.add_parser("accel")
    p.add_argument("imu")
    p.add_argument("channels")
    p.add_argument("torques")
    p = sub.add_parser("run")
    p.add_argument("imu")
    p.add_argument("channels")
    p.add_argument("torques")
    p.add_argument("prefix")
    p.add_argument("--duration", type=float, default=30.0)
    p.add_argument("--noise", type=float, default=0.002)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--ditherlab", default=os.environ.get("DITHERLAB"))
    a = ap.parse_args()
    if a.cmd == "imu":
        write_imu(a.nominal, a.out, a.centroid_mm, a.inertia_offdiag_kg_mm2)
        return
    t = truth(a.imu, a.channels, json.load(open(a.torques)))
    if a.cmd == "accel":
        json.dump(t, sys.stdout, indent=1)
        print()
    else:
        write_run(t, a.channels, a.prefix, a.duration, a.noise, a.seed, a.ditherlab)


if __name__ == "__main__":
    main()
