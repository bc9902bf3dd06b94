#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t030-model-uff.sh - `ditherlab model frf --uff`: UFF dataset 58 FRFs read
# back with the independent parser tests/formats/uff58_parse.py equal the
# numpy reference model's complex FRFs; ASCII and binary.
. "$(dirname "$0")/../lib.sh"
B=$SRC/testdata/paper-imu-before.imu

for enc in ascii binary; do
	flag=""
	[ $enc = binary ] && flag=--uff-binary
	"$DITHERLAB" model frf "$B" --fmin 400 --fmax 700 --step 0.5 --quiet \
		--uff "$T/frf-$enc.uff" $flag -o "$T/frf-$enc.csv"
	check "UFF58 ($enc) FRFs equal numpy's" "$PYTHON" - "$T/frf-$enc.uff" "$B" "$SRC" <<'EOF2'
import sys, numpy as np
sys.path.insert(0, sys.argv[3] + "/tests/formats")
sys.path.insert(0, sys.argv[3] + "/tests/model")
import uff58_parse, refmodel
sets = uff58_parse.parse(sys.argv[1])
assert [d["type"] for d in sets[:2]] == [151, 164]
fns = [d for d in sets if d["type"] == 58]
imu = refmodel.Imu(sys.argv[2])
freqs = 400 + 0.5 * np.arange(601)
H = imu.frf(freqs)                       # lines x gyros x responses
ng, nr = H.shape[1], H.shape[2]
assert len(fns) == ng * nr, len(fns)
for g in range(ng):
    for r in range(nr):
        d = fns[g * nr + r]
        assert d["func_type"] == 4 and d["ord_type"] == 6 and d["n"] == 601
        assert d["ref_node"] == 101 + g
        assert d["denominator"]["label"] == "Dither torque"
        if r < 6:
            assert (d["rsp_node"], d["rsp_dir"]) == (101 + g, r + 1)
        else:
            assert d["rsp_node"] == (r - 6) // 3 + 1 and d["rsp_dir"] == (r - 6) % 3 + 1
        got = np.array(d["re"]) + 1j * np.array(d["im"])
        ref = H[:, g, r]
        scale = np.abs(ref).max()
        assert np.abs(got - ref).max() <= max(1e-9 * scale, 1e-300), (g, r, np.abs(got - ref).max(), scale)
# gyro 1 dithers about y: direct response dir 5 of node 101, reference 101 dir 5
assert fns[4]["ref_dir"] == 5 and fns[4]["rsp_dir"] == 5
EOF2
done
check_fails "--uff-binary needs --uff" 2 "needs --uff" "$DITHERLAB" model frf "$B" --uff-binary
done_testing
