# SPDX-License-Identifier: GPL-3.0-or-later
"""tones.py RUN.h5 F0 DF A_MS2 - channel i (0-based) of the run must hold
a sine of F0 + i*DF Hz with peak amplitude A_MS2 m/s^2 (least-squares fit
at the known frequency, from the counts and conversions read with h5py)."""
import sys
import h5py
import numpy as np

f = h5py.File(sys.argv[1], "r")
f0, df, amp = map(float, sys.argv[2:5])
x = f["accel/counts"][()].astype(float) * f["accel/conversion"][()]
rate = float(f["accel"].attrs["sample_rate_Hz"])
t = np.arange(x.shape[0]) / rate
worst = 0
for c in range(x.shape[1]):
    w = 2 * np.pi * (f0 + c * df)
    m = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t)])
    coef = np.linalg.lstsq(m, x[:, c], rcond=None)[0]
    a = np.hypot(coef[0], coef[1])
    worst = max(worst, abs(a - amp) / amp)
print("tones: %d channels, worst relative amplitude error %.2e" % (x.shape[1], worst))
sys.exit(0 if worst < 1e-5 else 1)
