#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t020-dbc-canmatrix.sh - our DBC reader agrees with canmatrix (an
# independent reader) on formats/ditherlab.dbc and on the bits of Intel
# and Motorola signals of every length (tests/formats/dbc_cross.py).
. "$(dirname "$0")/../lib.sh"
check "ditherlab.dbc and signal bits agree with canmatrix" \
	$PYTHON $SRC/tests/formats/dbc_cross.py $DITHERLAB $SRC $T
# the log we write decodes the same with canmatrix as with our decoder
$DITHERLAB synth -q --channels $SRC/testdata/paper-imu.channels --duration 3 \
	--tone all:100:2 --candump $T/syn.log
cat >$T/cm.py <<'PY'
import sys, canmatrix.formats
db = canmatrix.formats.loadp_flat(sys.argv[1])
n = 0
for line in open(sys.argv[2]):
    ts, iface, fr = line.split()
    cid, data = fr.split("#", 1)
    data = bytes.fromhex(data[2:] if data.startswith("#") else data)
    f = db.frame_by_id(canmatrix.ArbitrationId(int(cid, 16)))
    d = f.decode(data)
    n += 1
    print(n, f.name, " ".join("%s=%.17g" % (s.name, float(d[s.name].raw_value)) for s in f.signals))
PY
$PYTHON $T/cm.py $SRC/formats/ditherlab.dbc $T/syn.log 2>/dev/null >$T/cm.txt
$DITHERLAB acquire --decode $T/syn.log >$T/ours.txt
[ -s $T/cm.txt ] && cmp -s $T/cm.txt $T/ours.txt && ok "our log: canmatrix and ditherlab decode $(wc -l <$T/ours.txt) frames identically" ||
	{ not_ok "decodes differ"; diff $T/cm.txt $T/ours.txt | head -5 | sed 's/^/# /'; }
done_testing
