#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# t020-campaign.sh - `ditherlab campaign` on six runs (three before/after
# pairs of two IMU serials): the per-pair tables equal `ditherlab peaks`
# and `accuracy` run by hand, every result row matches its file
# (sha256sum), a second run has nothing to do in under a second, one
# changed option or input recomputes exactly its dependents, a task
# killed with SIGKILL is redone and leaves no partial output, and bad
# campaign files are one-line errors.
. "$(dirname "$0")/../lib.sh"
CH="$SRC/testdata/paper-imu.channels"
mkdir -p "$T/c/runs"
cd "$T/c" || exit 1
# 210 s: two 100 s accuracy windows; tones at the dither frequencies
synth_run() { # SERIAL TEST LABEL SEED [extra options]
	s=$1 t=$2 l=$3 seed=$4
	shift 4
	if [ "$l" = before ]; then amp="--tone all:490.13:0.3 --tone 1x:570.37:0.623 --tone 2z:670.2:0.2"
	else amp="--tone all:490.13:0.2 --tone 1x:570.37:0.3 --tone 2z:670.2:0.15"; fi
	"$DITHERLAB" synth --channels "$CH" --duration 210 -q --seed "$seed" --imu-serial "$s" \
		--label "$l" --test-number "$t" $amp "$@" -o "runs/$l-$s-$t.h5"
}
synth_run IMU-A 1 before 1
synth_run IMU-A 1 after 2
synth_run IMU-A 2 before 3
synth_run IMU-A 2 after 4
synth_run IMU-B 1 before 5
synth_run IMU-B 1 after 6 --gyro-terms g1:arw=0.0004
cat >camp.ini <<'EOF'
[campaign]
name = t020 campaign
catalog = camp.db
output = out
runs = runs/*.h5

[spectrum]
resolution = 1

[peaks]
window = flattop

[accuracy]
EOF

check "campaign -j 2 runs the 12 tasks and the campaign tables" sh -c "
	'$DITHERLAB' campaign camp.ini -j 2 2>err && grep -q '13 tasks to run, 0 up to date; 13 done, 0 failed' err"
check "per-pair peaks tables equal ditherlab peaks run by hand" sh -c "
	for p in IMU-A:1 IMU-A:2 IMU-B:1; do s=\${p%:*} t=\${p#*:}
		'$DITHERLAB' peaks runs/before-\$s-\$t.h5 runs/after-\$s-\$t.h5 --window flattop --format csv | tail -n +2 >hand-peaks-\$s-t\$t.csv &&
		f=\$(ls out/peaks/\$s-t\$t-*.csv) && tail -n +2 \$f | cmp - hand-peaks-\$s-t\$t.csv || exit 1
	done"
check "per-pair accuracy tables equal ditherlab accuracy run by hand" sh -c "
	for p in IMU-A:1 IMU-A:2 IMU-B:1; do s=\${p%:*} t=\${p#*:}
		'$DITHERLAB' accuracy --before \$PWD/runs/before-\$s-\$t.h5 --after \$PWD/runs/after-\$s-\$t.h5 --format csv >hand-acc-\$s-t\$t.csv &&
		cmp out/accuracy/\$s-t\$t.csv hand-acc-\$s-t\$t.csv || exit 1
	done"
check "campaign Table 9 and Table 10: the pair values and numpy/scipy statistics of them" "$PYTHON" - <<'PY'
import csv, json, numpy as np
from scipy import stats
pairs = ['IMU-A-t1', 'IMU-A-t2', 'IMU-B-t1']
def rows(path):  # the rows of every table of one of our CSV files (blank-line separated)
    out, block = [], []
    for l in open(path).read().split('\n') + ['']:
        if l.strip():
            if not l.startswith('#'): block.append(l)
        elif block:
            out += list(csv.DictReader(block)); block = []
    return out
peaks = {p: [r for r in rows('hand-peaks-%s.csv' % p) if r['component'] == 'coupled'] for p in pairs}
tabs = {t['title']: t for t in json.load(open('out/campaign.json'))['tables']}
t9 = tabs['Table 9 across pairs: reduction ratio of the coupled component']['rows']
assert len(t9) == 24
for i, row in enumerate(t9):
    x = np.array([float(peaks[p][i]['reduction_percent']) for p in pairs])
    assert (str(row['point']), row['axis']) == (peaks['IMU-A-t1'][i]['point'], peaks['IMU-A-t1'][i]['axis'])
    assert [row[p + '_percent'] for p in pairs] == list(x), (row, x)
    assert np.isclose(row['mean_percent'], x.mean(), rtol=1e-9, atol=1e-9)
    assert np.isclose(row['std_percent'], x.std(ddof=1), rtol=1e-9, atol=1e-9)
    assert row['min_percent'] == x.min() and row['max_percent'] == x.max()
t10 = {}
for p in pairs:
    acc = [r for r in rows('hand-acc-%s.csv' % p) if 'change_deg_h' in r and r.get('trend')]
    for r in acc:
        t10.setdefault(r['gyro'], []).append(float(r['change_deg_h']))
g = tabs['Table 10 across tests per gyro']['rows']
assert [r['gyro'] for r in g] == ['g1', 'g2', 'g3']
for r in g:
    d = np.array(t10[r['gyro']])
    lo, hi = stats.t.interval(0.95, len(d) - 1, loc=d.mean(), scale=d.std(ddof=1) / np.sqrt(len(d)))
    assert r['comparisons'] == 3 and np.isclose(r['mean_change_deg_h'], d.mean(), rtol=1e-9)
    assert np.isclose(r['std_change_deg_h'], d.std(ddof=1), rtol=1e-9)
    assert np.isclose(r['ci_lo_deg_h'], lo, rtol=1e-8) and np.isclose(r['ci_hi_deg_h'], hi, rtol=1e-8), (r, lo, hi)
    assert r['verdict'] == ('better after' if hi < 0 else 'worse after' if lo > 0 else 'no significant change')
b = {r['imu_serial']: r for r in tabs['Per IMU build']['rows']}
assert b['IMU-A']['pairs'] == 2 and b['IMU-B']['pairs'] == 1
xa = [float(r['reduction_percent']) for p in pairs[:2] for r in peaks[p]]
assert np.isclose(b['IMU-A']['coupled_mean_percent'], np.mean(xa), rtol=1e-9)
PY
check "the campaign report: verdict, tables with data-col names, charts, pair links" sh -c "
	grep -q 'id=\"verdict\"' out/campaign.html && grep -q 'id=\"campaign-table9\"' out/campaign.html &&
	grep -q 'id=\"campaign-table10\"' out/campaign.html && grep -q 'id=\"chart-table9\"' out/campaign.html &&
	grep -q 'data-col=\"mean_percent\"' out/campaign.html && grep -q 'href=\"peaks/IMU-B-t1-' out/campaign.html &&
	! grep -qi '<script' out/campaign.html"
check "--finish alone remakes the tables from the catalog" sh -c "
	cp out/campaign.md first.md && rm out/campaign.md &&
	'$DITHERLAB' campaign camp.ini --dry-run | grep -q 'run   campaign tables  *output missing' &&
	'$DITHERLAB' campaign camp.ini --finish -q && cmp first.md out/campaign.md"
check "the spectra equal ditherlab spectrum run by hand (h5diff)" sh -c "
	'$DITHERLAB' spectrum runs/after-IMU-B-1.h5 --resolution 1 -q -o hand.h5 &&
	h5diff -q hand.h5 out/spectrum/after-IMU-B-1-*.h5 /spectrum"
check "every output's newest result row has its SHA-256 (sqlite3, sha256sum)" sh -c "
	test \$(sqlite3 camp.db \"SELECT count(*) FROM results WHERE exit_status = 0 AND kind NOT LIKE 'campaign-%'\") = 12 &&
	test \$(sqlite3 camp.db \"SELECT count(DISTINCT output) FROM results WHERE kind LIKE 'campaign-%'\") = 4 &&
	sqlite3 -separator '  ' camp.db 'SELECT output_sha256, output FROM results r WHERE id = (SELECT max(id) FROM results WHERE output = r.output)' | sha256sum -c --quiet &&
	test \$(sqlite3 camp.db \"SELECT count(*) FROM result_inputs i JOIN results r ON r.id = i.result_id WHERE r.kind = 'peaks'\") = 6"
t0=$(date +%s%N)
"$DITHERLAB" campaign camp.ini -j 2 2>second.err
t1=$(date +%s%N)
check "a second run has nothing to do" grep -q '^campaign: 0 tasks to run, 13 up to date$' second.err
ms=$(((t1 - t0) / 1000000))
if [ $ms -lt 1000 ]; then ok "... in under a second ($ms ms)"; else not_ok "... took $ms ms"; fi

# one option changed: exactly the peaks tasks, with the reason
sed -i 's/^window = flattop/window = flattop\nsearch = 4/' camp.ini
check "one changed option: exactly the three peaks tasks (and the tables), with the reason" sh -c "
	'$DITHERLAB' campaign camp.ini --dry-run >dry &&
	test \$(grep -c ' run ' dry) = 4 && test \$(grep ' run ' dry | grep -c 'peaks/.*options changed') = 3 &&
	grep -q ' run   campaign tables' dry && grep -q '^4 tasks to run, 9 up to date' dry"
check "... and the run does exactly those" sh -c "
	'$DITHERLAB' campaign camp.ini -q &&
	test \$(sqlite3 camp.db \"SELECT count(*) FROM results WHERE kind = 'peaks'\") = 6 &&
	test \$(sqlite3 camp.db \"SELECT count(*) FROM results WHERE kind != 'peaks' AND kind NOT LIKE 'campaign-%'\") = 9"
# one input changed: its spectrum and the pair's tasks
rm runs/after-IMU-A-2.h5
synth_run IMU-A 2 after 44
check "one changed input: exactly its spectrum and its pair's tasks" sh -c "
	'$DITHERLAB' campaign camp.ini --dry-run >dry &&
	grep ' run ' dry | awk '{print \$3}' | tr '\n' ' ' | grep -qx 'spectrum/after-IMU-A-2 peaks/IMU-A-t2 accuracy/IMU-A-t2 campaign ' &&
	grep -q 'input changed: .*after-IMU-A-2.h5' dry"
check "--plan-out writes the task list; --task N runs one task" sh -c "
	'$DITHERLAB' campaign camp.ini --plan-out plan.tsv &&
	grep -q '^# tasks	12$' plan.tsv && n=\$(awk -F'\t' '\$2 == \"peaks/IMU-A-t2\" {print \$1}' plan.tsv) &&
	test \"\$(awk -F'\t' '\$3 == \"todo\" {print \$2}' plan.tsv | tr '\n' ' ')\" = 'spectrum/after-IMU-A-2 peaks/IMU-A-t2 accuracy/IMU-A-t2 ' &&
	'$DITHERLAB' campaign camp.ini --task \$n &&
	'$DITHERLAB' campaign camp.ini --dry-run | grep -q '^3 tasks to run, 10 up to date'"
# the rest as Slurm array elements would run them: concurrently, each
# writing its row into the one catalog, then the tables alone
for n in $(awk -F'\t' '$3 == "todo" {print $1}' plan.tsv); do
	"$DITHERLAB" campaign camp.ini --task "$n" -q &
done
wait
check "tasks run concurrently (--task N) all record their rows; --finish then makes the tables" sh -c "
	'$DITHERLAB' campaign camp.ini --dry-run | grep -q '^1 tasks to run, 12 up to date' &&
	'$DITHERLAB' campaign camp.ini --finish -q &&
	'$DITHERLAB' campaign camp.ini 2>&1 | grep -q '^campaign: 0 tasks to run, 13 up to date' &&
	test \"\$(sqlite3 camp.db 'PRAGMA integrity_check')\" = ok"

# a task killed with SIGKILL midway: recorded as killed, no output under
# its final name, redone by the next run
cat >>camp.ini <<'EOF'

[report]
EOF
"$DITHERLAB" campaign camp.ini -j 1 -q 2>kill.err &
runner=$!
victim=
n=0
while [ -z "$victim" ] && [ $n -lt 400 ]; do
	victim=$(pgrep -P $runner -f 'ditherlab report' | head -1)
	n=$((n + 1))
	[ -n "$victim" ] || sleep 0.02
done
sleep 0.2
kill -9 "$victim" 2>/dev/null
wait $runner
st=$?
killed=$(sqlite3 camp.db "SELECT task FROM results WHERE exit_status = 137")
check "the killed task is recorded (exit 137) and the campaign fails" sh -c "
	test $st = 1 && test -n '$killed' && grep -q 'killed by signal 9' kill.err"
check "... no output under the killed task's final name" sh -c "
	out=\$(sqlite3 camp.db \"SELECT output FROM results WHERE exit_status = 137\") && test ! -e \"\$out\""
check "... the next run redoes it, with the reason, and leaves no temporary file" sh -c "
	'$DITHERLAB' campaign camp.ini --dry-run | grep '$killed' | grep -q 'failed last time (exit 137' &&
	'$DITHERLAB' campaign camp.ini -q && test -z \"\$(find out -name '*.tmp-*')\" &&
	test \$(ls out/report/*.html | wc -l) = 3"
# the runner itself killed: its children end with it, nothing partial stays
sqlite3 camp.db "DELETE FROM results WHERE kind = 'report'"
"$DITHERLAB" campaign camp.ini -j 2 -q 2>/dev/null &
runner=$!
n=0
while ! pgrep -P $runner >/dev/null && [ $n -lt 400 ]; do sleep 0.02; n=$((n + 1)); done
sleep 0.3
kill -9 $runner
wait $runner 2>/dev/null
sleep 1
check "a runner killed with SIGKILL: its tasks end too, nothing partial stays" sh -c "
	! pgrep -f '[d]itherlab report.*$T' >/dev/null &&
	'$DITHERLAB' campaign camp.ini -q && test -z \"\$(find out -name '*.tmp-*')\" &&
	'$DITHERLAB' campaign camp.ini 2>&1 | grep -q '0 tasks to run' && grep -q 'href=\"report/IMU-A-t1.html\"' out/campaign.html"

# bad campaign files: one line naming the file and line
bad() { # NAME PATTERN: the campaign in bad.ini must fail with PATTERN
	check_fails "$1" 1 "$2" "$DITHERLAB" campaign bad.ini --dry-run
}
printf '[campaign]\ncatalog = camp.db\noutput = out\npairs = explicit\n[pair p1]\nbefore = runs/before-IMU-A-1.h5\nafter = runs/nowhere.h5\n[peaks]\n' >bad.ini
bad "a campaign naming a missing run" "bad.ini:7: .*nowhere.h5: No such file"
printf '[campaign]\ncatalog = camp.db\noutput = out\nruns = runs/*.h5 old/*.h5\n[peaks]\n' >bad.ini
bad "a glob that matches nothing" "bad.ini:4: runs: 'old/\\*.h5' matches no file"
printf '[campaign]\ncatalog = camp.db\noutput = out\nruns = runs/*.h5\n[odss]\n' >bad.ini
bad "an unknown analysis" "bad.ini:5: unknown analysis \\[odss\\]"
printf '[campaign]\ncatalog = camp.db\noutput = out\nruns = runs/*.h5\n[peaks]\nserch = 4\n' >bad.ini
bad "an option the analysis does not take" "bad.ini:6: peaks has no option --serch; did you mean --search\\?"
printf '[campaign]\ncatalog = camp.db\noutput = out\nruns = runs/*.h5\n[peaks]\nformat = json\n' >bad.ini
bad "an option the campaign sets itself" "bad.ini:6: \\[peaks\\] format: the campaign sets it"
sed '/^\[gyro 3\]/,$d' "$CH" >two-gyros.channels
"$DITHERLAB" synth --channels two-gyros.channels --duration 3 -q --imu-serial IMU-C \
	--label after --test-number 1 -o two.h5
printf '[campaign]\ncatalog = camp.db\noutput = out\npairs = explicit\n[pair mixed]\nbefore = runs/before-IMU-A-1.h5\nafter = two.h5\n[peaks]\n' >bad.ini
bad "a pair with mismatched gyro sets" "bad.ini:5: pair mixed: the gyro sets differ: .* has 3 \\(g1:y,g2:x,g3:z\\), .* has 2"
printf '[campaign]\ncatalog = camp.db\noutput = out\nruns = runs/before-*.h5\n[peaks]\n' >bad.ini
bad "a run without its partner" "before-IMU-A-1.h5 \\(IMU IMU-A test 1\\) has no after run"
sqlite3 notours.db 'CREATE TABLE t(a)'
sha256sum notours.db >notours.sum
printf '[campaign]\ncatalog = notours.db\noutput = out\nruns = runs/*.h5\n[peaks]\n' >bad.ini
bad "a catalog that is not ours" "notours.db: not a ditherlab catalog"
check "... and it was not written" sha256sum -c --quiet notours.sum
done_testing
