#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t065-report-recommend.sh - the report's recommendation section: given
# the design `model optimize` wrote (--design) and the torques it used,
# the page names the same changes in the same words and shows every
# component with the numbers optimize's --changes JSON holds (read back
# here from the HTML); a design that is not a change of the before build,
# or --torques without a design, is a one-line error.
. "$(dirname "$0")/../lib.sh"
. "$(dirname "$0")/reportruns.sh"
B=$SRC/testdata/paper-imu-before.imu
cd "$T" || exit 1
report_runs 0 0 || exit 1
page() { # OUT ARGS: the report of the two vibration runs (their per-second gyro data too)
	_o=$1
	shift
	"$DITHERLAB" report --before before.h5 --after after.h5 --before-imu "$B" \
		--after-imu "$SRC/testdata/paper-imu-after.imu" --quiet -o "$_o" "$@"
}
cat >torques.json <<'EOF2'
{"torques": [{"gyro": "g1", "torque_Nm": [0.010, 0.002]},
             {"gyro": "g2", "torque_Nm": [0.0, 0.015]},
             {"gyro": "g3", "torque_Nm": [-0.012, 0.0]}]}
EOF2
"$DITHERLAB" model optimize "$B" --free m,k1-4 --torques torques.json --max-global 1500 \
	--max-local 300 -q -o design.imu --changes changes.json >/dev/null 2>&1
check "the report with the design" page r.html --design design.imu --torques torques.json
check "has the recommendation, its words and every component as optimize predicted" \
	"$PYTHON" - r.html changes.json <<'EOF2'
import sys, json, re, html
page = open(sys.argv[1]).read()
c = json.load(open(sys.argv[2]))
sec = re.search(r'<section id="recommendation">(.*?)</section>', page, re.S).group(1)
assert "torques.json (identified by model torque)" in sec
items = [html.unescape(x) for x in re.findall(r"<li>(.*?)</li>", sec)]
assert items == [ch["text"] for ch in c["changes"][:3]], (items, c["changes"][:3])
rows = re.findall(r"<tr><td>(\w+)</td><td>(g\d)</td><td>[^<]*</td><td>([^<]+)</td>"
                  r"<td>([^<]+)</td><td>([^<]+)</td></tr>", sec)
assert len(rows) == 24, len(rows)
comp = {k["channel"]: k for k in c["components"]}
for ch, g, before, after, db in rows:
    k = comp[ch]
    assert k["gyro"] == g
    assert abs(float(before) / abs(complex(*k["before"])) - 1) < 1e-3
    # the page re-derives the design from the file, which rounds it: a
    # component the design cancels by 50 dB may move by 1e-5 of where it
    # started; the page prints 4 digits
    b0, a0 = abs(complex(*k["before"])), abs(complex(*k["after"]))
    assert abs(float(after) - a0) < 1e-5 * b0 + 6e-4 * a0, (ch, after, a0)
    if a0 > 1e-3 * b0:
        assert abs(float(db) - k["change_dB"]) < 0.01, (ch, db, k["change_dB"])
m = re.search(r"\(<b>([-+0-9.]+) dB</b>\)", sec)
assert abs(float(m.group(1)) - c["rms_change_dB"]) < 0.06
EOF2
check "without --design there is no such section" sh -c '! grep -q "id=\"recommendation\"" "$0"' \
	"$(page r0.html && echo r0.html)"
check_fails "a design that changes the block is refused, in one line" 1 \
	"the \[imu\] mass properties or the gyros differ" page r2.html --design "$SRC/testdata/paper-imu-after.imu"
check_fails "--torques without --design is a usage error" 2 "--torques is for the recommendation" \
	page r3.html --torques torques.json
done_testing
