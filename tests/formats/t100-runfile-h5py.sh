#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# A run written by `ditherlab synth` read by independent tools: h5py (the
# values, converted with the documented attributes, equal what synth was
# asked for) and h5dump.
. "$(dirname "$0")/../lib.sh"

CH="$SRC/testdata/paper-imu.channels"
check "synth writes a run" "$DITHERLAB" synth --channels "$CH" --duration 4 -q \
	--noise 0 --tone 1x:570.37:0.623:30 --tone 8z:490.13:1.839 --tone all:300.5:0.2:0:0.5 \
	--gyro-terms all:arw=0,bias=0.25 --gyro-terms g2:bias=-0.5 --no-earth-rate \
	--gap 3:1:0.25 --gap g2:2:1 --label before --imu-serial IMU-001 --temperature 23.5 \
	-o "$T/run.h5"

check "h5py reads the documented values" "$PYTHON" - "$T/run.h5" <<'PY'
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
assert f.attrs["format"] == b"ditherlab-run" and f.attrs["format_version"] == 1
fs = f["accel"].attrs["sample_rate_Hz"]
counts = f["accel/counts"][...]
conv = f["accel/conversion"][...]; off = f["accel/offset"][...]
ch = f["accel/channels"][...]
missing = f["accel"].attrs["missing_value"]
assert counts.shape == (4 * 2048, 24), counts.shape
assert fs == 2048
t = np.arange(counts.shape[0]) / fs
def expected(name):
    x = 0.2 * np.sin(2*np.pi*300.5*t) + 0.1 * np.sin(2*np.pi*2*300.5*t)
    if name == b"1x": x += 0.623 * np.sin(2*np.pi*570.37*t + np.radians(30))
    if name == b"8z": x += 1.839 * np.sin(2*np.pi*490.13*t)
    return x
lsb = abs(conv[0])
for i in range(24):
    assert ch["index"][i] == i and ch["name"][i] == b"%d%s" % (i // 3 + 1, b"xyz"[i % 3:i % 3 + 1])
    good = counts[:, i] != missing
    phys = counts[good, i] * conv[i] + off[i]
    err = np.max(np.abs(phys - expected(ch["name"][i])[good]))
    # rounding to the nearest count: at most half an LSB
    assert err <= 0.5 * lsb * (1 + 1e-9), (i, err, lsb)
    assert abs(conv[i] - 1.0 / 2**23 / 0.010 * 9.80665) < 1e-18
# the gap: point 3 (channels 6-8) rows 2048..2559 missing, and recorded
assert np.all(counts[2048:2560, 6:9] == missing) and np.all(counts[2560:, 6:9] != missing)
gaps = f["quality/gaps"][...]
assert len(gaps) == 2 and gaps[0]["group"] == 3 and gaps[0]["first"] == 2048 and gaps[0]["count"] == 512
# gyros: 4 seconds, bias only -> counts = bias x 1 s / 0.001 arcsec
rc = f["rlg/counts"][...]; rv = f["rlg/valid"][...]
scale = f["rlg/gyros"]["scale_arcsec_per_count"]
assert rc.shape == (4, 3)
rate = rc * scale[None, :]
assert np.allclose(rate[:, 0], 0.25, atol=0.001) and np.allclose(rate[rv[:, 1] == 1, 1], -0.5, atol=0.001)
assert list(rv[:, 1]) == [1, 1, 0, 1] and gaps[1]["group"] == 1001
comp = f["quality/completeness"][...]
assert abs(comp["fraction"][2] - (8192 - 512) / 8192) < 1e-12
run = f["run"].attrs
assert run["label"] == b"before" and run["imu_serial"] == b"IMU-001" and run["temperature_C"] == 23.5
prov = f["provenance"].attrs
assert prov["source_kind"] == b"synth" and b"synth" in prov["command_line"] and len(prov["source_sha256"]) == 64
assert f["quality/status"][()]["closed_cleanly"] == 1
PY

check "h5dump reads the schema" sh -c "h5dump -H '$T/run.h5' | grep -q 'DATASET \"counts\"' && h5dump -d /accel/conversion '$T/run.h5' | grep -q '0.000116'"

check "same seed gives identical data" sh -c "
	'$DITHERLAB' synth --channels '$CH' --duration 3 -q --seed 7 --tone 2y:100:1 --gyro-terms all:bi=0.01,rrw=0.001 -o '$T/a.h5' &&
	'$DITHERLAB' synth --channels '$CH' --duration 3 -q --seed 7 --tone 2y:100:1 --gyro-terms all:bi=0.01,rrw=0.001 -o '$T/b.h5' &&
	'$DITHERLAB' synth --channels '$CH' --duration 3 -q --seed 8 --tone 2y:100:1 -o '$T/c.h5' &&
	h5diff '$T/a.h5' '$T/b.h5' /accel/counts && h5diff '$T/a.h5' '$T/b.h5' /rlg/counts &&
	! h5diff -q '$T/a.h5' '$T/c.h5' /accel/counts"

check_fails "existing output is not overwritten" 1 "file exists" \
	"$DITHERLAB" synth --channels "$CH" --duration 1 -q -o "$T/a.h5"
check_fails "tone above Nyquist is refused" 2 "Nyquist" \
	"$DITHERLAB" synth --channels "$CH" --duration 1 -q --tone 1x:1500:1 -o "$T/n.h5"
check "no partial file left after a refused run" test ! -e "$T/n.h5"
done_testing
