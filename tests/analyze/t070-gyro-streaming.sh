#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t070-gyro-streaming.sh - accuracy, allan and report read a run file
# where it lies: their peak memory (RSS, /usr/bin/time) does not grow with
# the run's accelerometer data (they used to read the whole file into
# memory first: 417 MB for a 414 MB run); the report's progress lines name
# the run they work on (read through a pseudo-terminal, script(1)); a .npy
# read from its file, in chunks, through every dtype path, gives numpy's
# numbers.  No timing here: `make bench` measures the speeds.
. "$(dirname "$0")/../lib.sh"
CH=$SRC/testdata/paper-imu.channels

# peak RSS in kB of a command (under AddressSanitizer without its
# quarantine of freed memory, which would count every block ever freed)
rss() {
	ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}quarantine_size_mb=0:thread_local_quarantine_size_kb=0 \
		/usr/bin/time -f %M -o "$T/rss" "$@" >/dev/null 2>"$T/rss.err" || { cat "$T/rss.err" >&2; echo 0; return; }
	cat "$T/rss"
}

# the same 400 s of gyro data with ~25 MB and with ~0 of accelerometer data
"$DITHERLAB" synth --channels "$CH" --duration 400 --seed 4 --tone all:490:0.3 --noise 0.05 -q -o "$T/big.h5"
"$DITHERLAB" synth --channels "$CH" --duration 400 --seed 4 --rate 8 -q -o "$T/small.h5"
"$DITHERLAB" synth --channels "$CH" --duration 60 --seed 5 --tone all:490:0.3 --noise 0.05 -q -o "$T/short.h5"
size_kb=$(( $(stat -c %s "$T/big.h5") / 1024 ))
check "the big run holds > 20 MB of samples" test "$size_kb" -gt 20000
for cmd in accuracy allan; do
	b=$(rss "$DITHERLAB" $cmd "$T/big.h5")
	s=$(rss "$DITHERLAB" $cmd "$T/small.h5")
	check "$cmd: memory does not follow the accelerometer data ($b kB for $size_kb kB of run, $s kB for none)" \
		test "$b" -gt 0 -a "$s" -gt 0 -a "$b" -lt $((s + 8000))
done
b=$(rss "$DITHERLAB" report --before "$T/big.h5" --after "$T/big.h5" --quiet -o "$T/r1.html")
s=$(rss "$DITHERLAB" report --before "$T/short.h5" --after "$T/short.h5" --quiet -o "$T/r2.html")
check "report: memory of a 400 s pair within 8 MB of a 60 s pair ($b kB, $s kB)" \
	test "$b" -gt 0 -a "$s" -gt 0 -a "$b" -lt $((s + 8000))

# progress lines through a terminal: each names its run
script -qec "'$DITHERLAB' report --before '$T/big.h5' --after '$T/short.h5' -o '$T/r3.html'" /dev/null >"$T/pty.out"
check "report's progress lines name their run" "$PYTHON" - "$T/pty.out" <<'EOF'
import sys, re
text = open(sys.argv[1], errors="replace").read().replace("\x1b[K", "")
lines = [l for l in re.split(r"[\r\n]", text) if "%" in l and "(" in l]
assert lines, "no progress lines: " + repr(text[:300])
kinds = set()
for l in lines:
    assert "big.h5" in l or "short.h5" in l, l
    kinds.add(l.split()[0])
assert {"spectrum", "sha256"} <= kinds, kinds
EOF

# .npy read from the file: float64 in place, the other dtypes in 1 MiB chunks
"$PYTHON" - "$T" <<'EOF'
import sys, numpy as np
rng = np.random.default_rng(7)
x = np.round(rng.standard_normal((300001, 3)) * 1000)
np.save(sys.argv[1] + "/i16.npy", x.astype("<i2"))      # 1.8 MB: two chunks
np.save(sys.argv[1] + "/f32.npy", x.astype("<f4"))
np.save(sys.argv[1] + "/f64.npy", x[:, 1].copy())
np.save(sys.argv[1] + "/ref.npy", x)
EOF
check "a .npy of every path: accuracy and bias equal numpy's (int16 x 3, float32 x 3, float64)" \
	"$PYTHON" - "$DITHERLAB" "$T" <<'EOF'
import sys, subprocess, csv, numpy as np
dl, t = sys.argv[1:3]
x = np.load(t + "/ref.npy")
def table(f):
    out = subprocess.run([dl, "accuracy", t + "/" + f, "--format", "csv"], check=True,
                         capture_output=True, text=True).stdout
    return list(csv.DictReader(l for l in out.splitlines() if not l.startswith("#")))
for f, cols in (("i16.npy", [0, 1, 2]), ("f32.npy", [0, 1, 2]), ("f64.npy", [1])):
    rows = table(f)
    assert len(rows) == len(cols), (f, rows)
    for r, c in zip(rows, cols):
        y = x[:, c]
        means = y[:len(y) // 100 * 100].reshape(-1, 100).mean(axis=1)
        for got, want in ((float(r["bias_deg_h"]), y.mean()), (float(r["accuracy_deg_h"]), means.std(ddof=1))):
            assert abs(got - want) <= 1e-6 * abs(want), (f, c, got, want)
EOF
done_testing
