#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# An imported run records where it came from: the log's name and its
# SHA-256 (hashed while it is read, so large logs too), checked against
# sha256sum; the command line and the channel table text.
. "$(dirname "$0")/../lib.sh"

CH="$SRC/testdata/paper-imu.channels"
"$DITHERLAB" synth --channels "$CH" --duration 3 -q --tone 1x:570:1 --candump "$T/run.log" -o "$T/synth.h5"
check "import the log" "$DITHERLAB" acquire -q --from "$T/run.log" --channels "$CH" -o "$T/run.h5"
want=$(sha256sum "$T/run.log" | cut -d' ' -f1)
check "source_sha256 is the log's SHA-256" "$PYTHON" - "$T/run.h5" "$want" "$T/run.log" <<'PY'
import sys, h5py
f = h5py.File(sys.argv[1], "r")
p = f["provenance"].attrs
assert p["source_sha256"].decode() == sys.argv[2], (p["source_sha256"], sys.argv[2])
assert p["source_kind"] == b"candump" and p["source_file"].decode() == sys.argv[3]
assert b"acquire" in p["command_line"]
assert b"[point 8]" in f["provenance/config_text"][()]
PY
done_testing
