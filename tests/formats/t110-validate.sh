#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# `ditherlab validate` accepts a good run and rejects damaged ones, each
# with a message that says what is wrong, and never crashes.
. "$(dirname "$0")/../lib.sh"

CH="$SRC/testdata/paper-imu.channels"
"$DITHERLAB" synth --channels "$CH" --duration 5 -q --tone all:490:0.5 --gap 2:1:0.5 -o "$T/good.h5"
check "a synthetic run is valid" "$DITHERLAB" validate "$T/good.h5"

# damage COPY 'python statements' : a copy of the good run changed by h5py
damage() {
	cp "$T/good.h5" "$T/$1.h5"
	"$PYTHON" - "$T/$1.h5" "$2" <<'PY'
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r+")
exec(sys.argv[2])
f.close()
PY
}

damage nodset 'del f["rlg/valid"]'
check_fails "missing dataset" 1 "/rlg/valid: required dataset is missing" "$DITHERLAB" validate "$T/nodset.h5"
damage type 'c = f["accel/conversion"][...]; del f["accel/conversion"]; f["accel/conversion"] = c.astype(np.float32)'
check_fails "wrong type" 1 "/accel/conversion: type is float32, expected float64" "$DITHERLAB" validate "$T/type.h5"
damage length 's = f["rlg/second_index"][...]; del f["rlg/second_index"]; f.create_dataset("rlg/second_index", data=s[:3])'
check_fails "inconsistent lengths" 1 "/rlg/second_index: 3 rows, /rlg/counts has 5" "$DITHERLAB" validate "$T/length.h5"
damage nconv 'del f["accel/offset"]; f["accel/offset"] = np.zeros(23)'
check_fails "one value per channel" 1 "/accel/offset: 23 values, expected one per channel" "$DITHERLAB" validate "$T/nconv.h5"
damage uncovered 'd = f["accel/counts"]; d[100:110, 0:3] = -2**31'
check_fails "missing samples not covered by a gap" 1 "point 1: 10 samples are missing .* gap records cover 0" "$DITHERLAB" validate "$T/uncovered.h5"
damage format 'f.attrs["format"] = np.bytes_("something-else")'
check_fails "not a ditherlab run" 1 "attribute 'format' is 'something-else'" "$DITHERLAB" validate "$T/format.h5"
damage status 's = f["quality/status"][()]; s["accel_rows"] = 99; f["quality/status"][()] = s'
check_fails "status disagrees with the data" 1 "accel_rows is 99 but /accel/counts has 10240 rows" "$DITHERLAB" validate "$T/status.h5"

size=$(stat -c %s "$T/good.h5")
head -c $((size / 2)) "$T/good.h5" >"$T/half.h5"
check_fails "truncated file" 1 "half.h5: (HDF5 cannot open it|.*truncated)" "$DITHERLAB" validate "$T/half.h5"
head -c 1000 "$T/good.h5" >"$T/head.h5"
check_fails "file cut after the superblock" 1 "head.h5: " "$DITHERLAB" validate "$T/head.h5"
echo "time,value" >"$T/text.h5"
check_fails "not an HDF5 file" 1 "text.h5: not an HDF5 file" "$DITHERLAB" validate "$T/text.h5"
check_fails "no such file" 1 "nope.h5: cannot open" "$DITHERLAB" validate "$T/nope.h5"
check_fails "info on a truncated file fails cleanly" 1 "half.h5" "$DITHERLAB" info "$T/half.h5"

# Damage at random offsets must never crash the validator (exit 0 or 1 only).
crashed=0
for i in $(seq 1 25); do
	cp "$T/good.h5" "$T/rand.h5"
	off=$(( (i * 104729) % size ))
	printf '\377\377\377\377\377\377\377\377' | dd of="$T/rand.h5" bs=1 seek=$off conv=notrunc 2>/dev/null
	timeout 60 "$DITHERLAB" validate "$T/rand.h5" >/dev/null 2>&1
	st=$?
	if [ $st -gt 1 ]; then crashed=1; echo "# offset $off: exit $st"; fi
done
[ $crashed = 0 ] && ok "random byte damage never crashes validate" || not_ok "random byte damage never crashes validate"
done_testing
