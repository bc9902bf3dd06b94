#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t020-peaks.sh - `ditherlab peaks` on a synthetic before/after pair whose
# coupled amplitudes are the columns of the paper's Table 9: the table
# comes back (amplitudes to 3 decimals, reduction ratios to 0.1 point) with
# its summary, from run files and from spectrum files, in every format.
. "$(dirname "$0")/../lib.sh"
# FFTW wisdom goes to the scratch directory, not the user's cache
export DITHERLAB_FFTW_WISDOM="$T/fftw-wisdom"

CH="$SRC/testdata/paper-imu.channels"
# point 1 X,Y,Z ... point 8 X,Y,Z (Table 9)
BEFORE=(1.976 0.623 0.846 0.201 0.305 0.704 0.631 0.754 0.451 0.655 0.189 0.594
	0.571 5.631 0.455 0.268 0.539 0.318 1.034 0.463 2.069 1.455 0.433 1.839)
AFTER=(0.208 0.041 0.338 0.175 0.104 0.326 0.354 0.223 0.139 0.318 0.047 0.240
	0.168 2.702 0.254 0.058 0.140 0.208 0.166 0.101 0.649 0.176 0.111 0.507)

# tones: coupled component with the table's amplitude, the two
# same-direction components at 0.8 / 0.9 / 1.0 m/s^2 (gyro 1 / 2 / 3)
tones() {
	local -n amp=$1
	for i in $(seq 0 23); do
		p=$((i / 3 + 1)); a=$((i % 3))
		case $a in
		0) echo "--tone ${p}x:570.37:${amp[$i]} --tone ${p}x:490.13:0.8 --tone ${p}x:669.81:1.0" ;;
		1) echo "--tone ${p}y:490.13:${amp[$i]} --tone ${p}y:570.37:0.9 --tone ${p}y:669.81:1.0" ;;
		2) echo "--tone ${p}z:669.81:${amp[$i]} --tone ${p}z:490.13:0.8 --tone ${p}z:570.37:0.9" ;;
		esac
	done
}
check "synth before" "$DITHERLAB" synth --channels "$CH" --duration 30 --noise 0.0001 --seed 1 \
	--label before $(tones BEFORE) -q -o "$T/before.h5"
check "synth after" "$DITHERLAB" synth --channels "$CH" --duration 30 --noise 0.0001 --seed 2 \
	--label after $(tones AFTER) -q -o "$T/after.h5"

check "peaks before after (markdown)" "$DITHERLAB" peaks "$T/before.h5" "$T/after.h5" --quiet -o "$T/t9.md"
for line in "| 1 | X-axis | 570 | 570.37 | 1.976 | 0.208 | 89.5% |" \
	"| 1 | Y-axis | 490 | 490.13 | 0.623 | 0.041 | 93.4% |" \
	"| 4 | X-axis | 570 | 570.37 | 0.655 | 0.318 | 51.5% |" \
	"| 4 | Z-axis | 670 | 669.81 | 0.594 | 0.240 | 59.6% |" \
	"| 5 | Y-axis | 490 | 490.13 | 5.631 | 2.702 | 52.0% |" \
	"| 8 | Z-axis | 670 | 669.81 | 1.839 | 0.507 | 72.4% |" \
	"24 of 24 groups attenuated; 20 of 24 attenuated by more than 50%; largest attenuation 93.4% (point 1 Y-axis, 490.13 Hz)"; do
	if grep -qF -- "$line" "$T/t9.md"; then ok "table has: $line"; else not_ok "table lacks: $line"; sed 's/^/# /' "$T/t9.md" | head -40; fi
done

check "peaks --format csv" "$DITHERLAB" peaks "$T/before.h5" "$T/after.h5" --quiet --format csv -o "$T/t9.csv"
check "CSV is Table 9 (every row)" $PYTHON - "$T/t9.csv" "${BEFORE[*]}" "${AFTER[*]}" <<'PY'
import sys, csv
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith('#'))]
b = [float(v) for v in sys.argv[2].split()]
a = [float(v) for v in sys.argv[3].split()]
# the paper's printed ratios; point 1 Z prints 54.1 % although its own
# amplitudes 0.846 -> 0.338 give 60.0 % (a misprint in the paper)
paper = [89.5, 93.4, 54.1, 12.9, 65.9, 53.7, 43.9, 70.4, 69.2, 51.5, 75.1, 59.6,
         70.6, 52.0, 44.2, 78.4, 74.0, 34.6, 83.9, 78.2, 68.6, 87.9, 74.4, 72.4]
coupled = [r for r in rows if r['component'] == 'coupled']
same = [r for r in rows if r['component'] == 'same']
assert len(coupled) == 24 and len(same) == 48
for i, r in enumerate(coupled):
    assert int(r['point']) == i // 3 + 1 and r['axis'] == 'xyz'[i % 3]
    assert float(r['before_m_s2']) == b[i], (i, r)
    assert float(r['after_m_s2']) == a[i], (i, r)
    want = round(1000 * (b[i] - a[i]) / b[i]) / 10
    assert float(r['reduction_percent']) == want, (i, r, want)
    if i != 2:
        assert want == paper[i]
for r in same:
    assert float(r['before_m_s2']) in (0.8, 0.9, 1.0), r
PY
check "peaks --format json" "$DITHERLAB" peaks "$T/before.h5" "$T/after.h5" --quiet --format json -o "$T/t9.json"
check "JSON summary and frequencies" $PYTHON - "$T/t9.json" <<'PY'
import sys, json
d = json.load(open(sys.argv[1]))
s = d['summary']
assert (s['groups'], s['attenuated'], s['over_50_percent']) == (24, 24, 20), s
assert round(1000 * s['max_reduction']) / 10 == 93.4
nom = {490: 490.13, 570: 570.37, 670: 669.81}
for r in d['rows']:
    for k in ('before', 'after'):
        assert abs(r[k]['frequency_Hz'] - nom[r['nominal_Hz']]) < 0.02, r
p = d['provenance']   # formats/provenance.md
assert p['ditherlab_version'] and p['source_kind'] == 'peaks' and 'peaks' in p['command_line']
assert len(p['source_file']) == 2 and all(len(h) == 64 for h in p['source_sha256']), p
PY
check "peaks --format html" "$DITHERLAB" peaks "$T/before.h5" "$T/after.h5" --quiet --format html -o "$T/t9.html"
if grep -q "<td>93.4%</td>" "$T/t9.html" && grep -q "<table id=\"table9-coupled\">" "$T/t9.html"; then ok "html table"; else not_ok "html table"; fi

# from spectrum files (flat-top this time): the same table
check "spectrum before (flattop)" "$DITHERLAB" spectrum "$T/before.h5" -o "$T/b.h5" --window flattop --quiet
check "spectrum after (flattop)" "$DITHERLAB" spectrum "$T/after.h5" -o "$T/a.h5" --window flattop --quiet
check "peaks of spectrum files" "$DITHERLAB" peaks "$T/b.h5" "$T/a.h5" -o "$T/t9f.md"
if diff <(grep '^| [0-9]' "$T/t9.md" | cut -d'|' -f1-3,6-) <(grep '^| [0-9]' "$T/t9f.md" | cut -d'|' -f1-3,6-) >"$T/d"; then
	ok "flattop spectrum files give the same table"; else not_ok "flattop table differs"; sed 's/^/# /' "$T/d" | head; fi
grep -q "window flattop" "$T/t9f.md" && ok "table records the window" || not_ok "table records the window"

# one run: coupled and same-direction components listed
check "peaks of one run" "$DITHERLAB" peaks "$T/before.h5" --quiet -o "$T/one.md"
grep -qF "| 5 | Y-axis | 490 | 490.13 | 5.631 |" "$T/one.md" && ok "single-run coupled row" || not_ok "single-run coupled row"
grep -qF "| 5 | Y-axis | 570 | 570.37 | 0.900 |" "$T/one.md" && ok "single-run same-direction row" || not_ok "single-run same-direction row"

# override: treat 670 Hz as the coupled component of x
check "peaks --coupled x=670" "$DITHERLAB" peaks "$T/before.h5" --quiet --coupled x=670 --format csv -o "$T/ov.csv"
grep -q "^coupled,1,x,670,669.81,1.000" "$T/ov.csv" && ok "override applied" || { not_ok "override applied"; head -3 "$T/ov.csv"; }

check_fails "peaks with three inputs" 2 "one or two" "$DITHERLAB" peaks a b c
check_fails "peaks of a missing file" 1 "nope.h5" "$DITHERLAB" peaks "$T/nope.h5"
check_fails "bad --coupled" 2 "coupled" "$DITHERLAB" peaks "$T/before.h5" --coupled w=5
check_fails "search band outside the spectrum" 1 "no spectral line|edge" "$DITHERLAB" peaks "$T/b.h5" --coupled x=900
done_testing
