#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t030-monitor-reference.sh - the before-build levels beside the live ones
# (--reference) and the channel selection (--select), through --print:
# the reference's coupled levels are the amplitudes it was synthesised
# with (1 %), the same from the run file or from its spectrum file; a
# level-limits table gives each channel the limit its lines say and flags
# the levels above it; only the selected channels have spectra and levels.
. "$(dirname "$0")/../lib.sh"
. "$(dirname "$0")/monlib.sh"

"$D" synth -q --channels "$CH" --duration 20 --seed 5 --tone 1x:570:0.8 --tone 2y:490.2:0.5 \
	--label before -o before.h5 || exit 1
"$D" synth -q --channels "$CH" --duration 12 --seed 6 --tone 1x:570:0.6 --tone 2y:490.2:0.2 \
	--label after -o after.h5 || exit 1
"$D" spectrum -q before.h5 --resolution 0.5 -o before-spec.h5 || exit 1

cat >ref.py <<'PY'
import json, sys
L = json.load(open(sys.argv[1]))
assert L["reference"].endswith(sys.argv[2]), L["reference"]
lv = {c["name"]: c for c in L["channels"]}
for ch, live, ref in (("1x", 0.6, 0.8), ("2y", 0.2, 0.5)):
    assert abs(lv[ch]["coupled"]["amplitude"] / live - 1) < 0.01, lv[ch]
    assert abs(lv[ch]["reference"] / ref - 1) < 0.01, lv[ch]
print({c: (lv[c]["coupled"]["amplitude"], lv[c]["reference"]) for c in ("1x", "2y")})
PY
check "--reference RUN.h5: its coupled levels beside the live ones" sh -c \
	"'$D' monitor after.h5 --reference before.h5 --print /api/levels >l1.json && '$PYTHON' ref.py l1.json before.h5"
check "--reference SPECTRUM.h5: the same from a spectrum file" sh -c \
	"'$D' monitor after.h5 --reference before-spec.h5 --print /api/levels >l2.json && '$PYTHON' ref.py l2.json before-spec.h5"
check_fails "--reference that is missing: one line, exit 1" 1 "no-such.h5" \
	"$D" monitor after.h5 --reference no-such.h5 --print /api/levels
check_fails "--reference that is no run, spectrum file or limits table: FILE:LINE" 1 "paper-imu.channels:1: expected" \
	"$D" monitor after.h5 --reference "$CH" --print /api/levels

# ---- a level-limits table (formats/level-limits.md) ----
cat >limits.txt <<'LIM'
# coupled dither level limits, m/s^2 peak
all  1.0
y    0.15      # every y axis
1    0.7       # every axis of point 1
1x,  0.5
LIM
cat >lim.py <<'PY'
import json, sys
L = json.load(open(sys.argv[1]))
lv = {c["name"]: c for c in L["channels"]}
want = {"1x": 0.5, "1y": 0.7, "1z": 0.7, "2x": 1.0, "2y": 0.15, "3y": 0.15, "8z": 1.0}
for ch, lim in want.items():
    assert lv[ch]["limit"] == lim, (ch, lv[ch]["limit"], lim)
# live levels: 1x 0.6 > 0.5, 2y 0.2 > 0.15; the rest is noise, far below
over = sorted(c for c in lv if lv[c]["over_limit"])
assert over == ["1x", "2y"], over
assert all(lv[c]["reference"] is None for c in lv)
print("limits", {c: lv[c]["limit"] for c in want}, "over:", over)
PY
check "--reference TABLE: limits per channel, point, axis, all; levels above flagged" sh -c \
	"'$D' monitor after.h5 --reference limits.txt --print /api/levels >l3.json && '$PYTHON' lim.py l3.json"
# bad tables: one line naming FILE:LINE, exit 1
while IFS='|' read -r name text pat; do
	printf "$text" >bad.txt
	check_fails "limits table with $name" 1 "bad.txt:$pat" \
		"$D" monitor after.h5 --reference bad.txt --print /api/levels
done <<'BAD'
a name that is no channel of the run|all 1.0\n9z 0.5\n|2: '9z' names no channel
a limit that is not positive|1x -0.5\n|1: limit '-0.5' is not a positive number
three fields on a line|1x 0.5 0.6\n|1: expected 'CHANNEL LIMIT'
no limits at all|# nothing\n\n| no limits in it
BAD

cat >sel.py <<'PY'
import json, subprocess, sys
D = sys.argv[1]
def show(url):
    p = subprocess.run([D, "monitor", "after.h5", "--select", "2y,1", "--print", url],
                       capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr
rc, out, _ = show("/api/status")
assert rc == 0 and json.loads(out)["monitored"] == ["2y", "1x", "1y", "1z"], out[:200]
rc, out, _ = show("/api/levels")
assert [c["name"] for c in json.loads(out)["channels"]] == ["2y", "1x", "1y", "1z"]
rc, _, err = show("/api/spectrum?channel=3x")
assert rc == 1 and "HTTP 404" in err and "not monitored" in err, err
rc, out, _ = show("/api/health")  # health covers every channel
assert len(json.loads(out)["channels"]) == 24
print("selection honoured")
PY
check "--select: spectra and levels of the selected channels only" "$PYTHON" sel.py "$D"
done_testing
