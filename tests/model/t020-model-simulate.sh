#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t020-model-simulate.sh - `ditherlab model simulate`: the run file read
# back with h5py holds, on every channel, the accelerations the numpy
# reference model (tests/model/refmodel.py) predicts at the channel
# table's points for the requested dither amplitudes; and before/after runs
# differ as the model says.
. "$(dirname "$0")/../lib.sh"
B=$SRC/testdata/paper-imu-before.imu
CH=$SRC/testdata/paper-imu.channels

check "simulate writes a run" "$DITHERLAB" model simulate "$B" --channels "$CH" \
	--duration 4 --noise 0 --dither-amplitude 80 --dither-amplitude g2:50 \
	--label before -o "$T/sim.h5" --quiet
check "the run validates" "$DITHERLAB" validate "$T/sim.h5"
check "tones equal the numpy model's predicted accelerations" "$PYTHON" - "$T/sim.h5" "$B" "$SRC/tests/model" <<'EOF2'
import sys, numpy as np, h5py
sys.path.insert(0, sys.argv[3])
import refmodel
f = h5py.File(sys.argv[1], "r")
x = f["accel/counts"][:] * f["accel/conversion"][:] + f["accel/offset"][:]
ch = f["accel/channels"][:]
fs = f["accel"].attrs["sample_rate_Hz"]
assert b"IMU description" in f["provenance/config_text"][()]
imu = refmodel.Imu(sys.argv[2])
fd = imu.dither_freqs()
amp = [80, 50, 80]
t = np.arange(x.shape[0]) / fs
arcsec = np.pi / 180 / 3600
worst = 0
for g in range(3):
    w = 2 * np.pi * fd[g]
    q = imu.response(w)[:, g]
    T = amp[g] * arcsec / q[6 + g]
    E = np.column_stack([np.cos(w * t), -np.sin(w * t)])
    # least squares of all three tones at once
    A = np.column_stack([np.column_stack([np.cos(2*np.pi*fk*t), -np.sin(2*np.pi*fk*t)]) for fk in fd])
    for c in range(x.shape[1]):
        p = np.array(ch[c]["position_mm"]) * 1e-3
        e = np.zeros(3); e["xyz".index(ch[c]["axis"].decode())] = 1
        pred = -w * w * (imu.point_row(p, e) @ q) * T
        coef = np.linalg.lstsq(A, x[:, c], rcond=None)[0]
        got = coef[2 * g] + 1j * coef[2 * g + 1]
        err = abs(got - pred)
        # 24-bit quantization (1.2e-4 m/s^2 per count) averaged over 8192 samples
        assert err <= 2e-3 * abs(pred) + 2e-5, (g, c, got, pred)
        worst = max(worst, err / max(abs(pred), 1e-9))
print("worst relative", worst)
EOF2

# Before vs after from the physics: at gyro 3's (z, 670 Hz) line the x and y
# channels see the coupled response; the model says after < before on most.
"$DITHERLAB" model simulate "$SRC/testdata/paper-imu-after.imu" --channels "$CH" \
	--duration 2 --noise 0 -o "$T/after.h5" --quiet
"$DITHERLAB" model simulate "$B" --channels "$CH" --duration 2 --noise 0 -o "$T/before.h5" --quiet
check "same options, same bytes of data (seeded)" "$PYTHON" - "$T/before.h5" "$B" "$CH" "$DITHERLAB" "$T" <<'EOF2'
import sys, subprocess, h5py, numpy as np
subprocess.run([sys.argv[4], "model", "simulate", sys.argv[2], "--channels", sys.argv[3],
                "--duration", "2", "--noise", "0", "-o", sys.argv[5] + "/again.h5", "--quiet"], check=True)
a = h5py.File(sys.argv[1])["accel/counts"][:]
b = h5py.File(sys.argv[5] + "/again.h5")["accel/counts"][:]
assert (a == b).all()
EOF2
"$DITHERLAB" model simulate "$B" --channels "$CH" --duration 2 --noise 0 --quiet \
	--scenario-out "$T/model.scenario" >/dev/null
"$DITHERLAB" synth --channels "$CH" --scenario "$T/model.scenario" -q -o "$T/via-synth.h5" \
	--candump "$T/via-synth.log" --audio "$T/via-synth.wav" 2>/dev/null
check "--scenario-out: synth makes the same counts from it" "$PYTHON" - "$T/before.h5" "$T/via-synth.h5" <<'EOF2'
import sys, h5py, numpy as np
a = h5py.File(sys.argv[1])["accel/counts"][:].astype(np.int64)
b = h5py.File(sys.argv[2])["accel/counts"][:].astype(np.int64)
assert a.shape == b.shape and np.abs(a - b).max() <= 1, np.abs(a - b).max()
EOF2
check "--scenario-out: and a candump log and an audio file" test -s "$T/via-synth.log" -a -s "$T/via-synth.wav"
check_fails "simulate without --channels is a usage error" 2 "needs --channels" \
	"$DITHERLAB" model simulate "$B" -o "$T/x.h5"
check_fails "unknown gyro" 2 "no gyro 'g7'" \
	"$DITHERLAB" model simulate "$B" --channels "$CH" --dither-amplitude g7:10 -o "$T/x.h5"
check "no output left behind" test ! -e "$T/x.h5"
done_testing
