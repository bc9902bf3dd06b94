#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# `campaign --slurm` on a real single-node Slurm (slurm-cluster.sh): the
# tasks a local run would do go to a job array, the campaign tables to an
# afterok job, and the outputs are the local run's: the same catalog rows
# (task, options, key, inputs' SHA-256s, status), every output file the
# same bytes up to its provenance (each file's SHA-256 checked against
# the catalog with sha256sum; HDF5 compared with h5py without /provenance).
# A site's MaxArraySize splits the array (the cluster here has 5); a rerun
# with nothing to do submits nothing, with only the tables out of date
# just the finish job; one changed option submits exactly
# the tasks --dry-run says; a failing task cancels the tables job and is
# submitted again next time; bad --slurm-opt, --slurm with --task, no
# sbatch, a partition Slurm refuses: each one line and a non-zero exit,
# with nothing queued and nothing left behind.
. "$(dirname "$0")/../lib.sh"

slurm_up MaxArraySize=5
H=$SLURM_HARNESS
CH=$SRC/testdata/paper-imu.channels
# a directory name with a space and a quote: the batch scripts quote it
W="$T/o'neil campaign"
mkdir -p "$W/runs"
cd "$W" || exit 1

# 6 runs: IMU serials A1 (tests 1, 2) and B2 (test 1), before and after
seed=1
for r in A1:1 A1:2 B2:1; do
	imu=${r%:*} t=${r#*:}
	for label in before after; do
		"$DITHERLAB" synth --channels "$CH" --duration 20 --seed $seed -q \
			--imu-serial "$imu" --label "$label" --test-number "$t" \
			-o "runs/$imu-t$t-$label.h5" || not_ok "synth $imu $t $label"
		seed=$((seed + 1))
	done
done
cat >camp.ini <<'EOF'
[campaign]
name = slurm test
catalog = catalog.db
output = out
runs = runs/*.h5

[spectrum]
[allan]
[peaks]
window = flattop
[accuracy]
accuracy-window = 5
[report]
EOF

# results without their times: what a local and a Slurm run must share.
# A pair's HTML report says when it was made, so its SHA-256 differs
# between two runs, and so does the key of the campaign tables made from
# it: those two are provenance here; every other key and input hash is
# compared.
rows() {
	sqlite3 -separator ' | ' catalog.db \
		"SELECT r.task, r.kind, r.options,
		        CASE WHEN r.kind LIKE 'campaign-%' THEN 'from reports' ELSE r.key END,
		        r.output, r.version, r.exit_status, r.error,
		        group_concat(i.position || '=' ||
		                     CASE WHEN i.path LIKE '%.html' THEN 'html' ELSE i.sha256 END, ',')
		 FROM results r LEFT JOIN result_inputs i ON i.result_id = r.id
		 GROUP BY r.id ORDER BY r.task"
}
# every output's SHA-256 as recorded equals sha256sum's of the file
sha_ok() {
	sqlite3 -separator ' ' catalog.db "SELECT output_sha256, output FROM results WHERE exit_status = 0" |
		while read -r sha path; do
			[ "$(sha256sum "$path" | cut -d' ' -f1)" = "$sha" ] || { echo "$path: $sha"; exit 1; }
		done
}

# the planned tasks that would run (not the tables, index "-")
planned() { "$DITHERLAB" campaign camp.ini --dry-run | awk '$1 ~ /^[0-9]+$/ && $2 == "run" {print $1}'; }

# 1. the local run, for reference; then the tree and catalog go
ntasks=$(planned | wc -l)
check "local campaign -j 2" "$DITHERLAB" campaign camp.ini -j 2 -q
rows >"$T/local.rows"
check "local: recorded SHA-256s are the files'" sha_ok
if [ "$ntasks" -gt 5 ] && [ -f out/campaign.html ] && grep -q '^campaign/' "$T/local.rows"; then
	ok "local: $ntasks tasks and the campaign tables"
else not_ok "local: $ntasks tasks, tables $(ls out)"; fi
mv out "$T/local-out"
rm -f catalog.db catalog.db-wal catalog.db-shm

# 2. on Slurm: the array (2 parts: MaxArraySize 5) and the finish job
if "$DITHERLAB" campaign camp.ini --slurm --slurm-opt partition=dltest,time=10 \
	>"$T/sub.out" 2>"$T/sub.err"; then ok "campaign --slurm submitted"; else
	not_ok "campaign --slurm"; sed 's/^/# /' "$T/sub.err"; fi
arrays=$(awk '$1 == "array" {print $2}' "$T/sub.out")
fin=$(awk '$1 == "finish" {print $2}' "$T/sub.out")
nparts=$(echo "$arrays" | wc -w)
want_parts=$(((ntasks + 4) / 5))
if [ "$nparts" = "$want_parts" ] && [ -n "$fin" ] &&
	grep -q "$ntasks tasks to run, submitted to Slurm" "$T/sub.err"; then
	ok "$ntasks tasks in $nparts arrays of at most 5, finish job $fin"
else not_ok "submission: $nparts arrays (wanted $want_parts), finish '$fin'"; sed 's/^/# /' "$T/sub.out" "$T/sub.err"; fi
# the finish job waits for every part (afterok on each)
dep=$(scontrol -o show job "$fin" | grep -o 'Dependency=[^ ]*')
miss=0
for a in $arrays; do case $dep in *"afterok:${a}_*"*) ;; *) miss=1 ;; esac; done
[ $miss = 0 ] && ok "finish job depends on all arrays ($dep)" || not_ok "finish dependency: $dep"
# shellcheck disable=SC2086
if bash "$H" wait "$SLURM_DIR" 120 $arrays "$fin" >"$T/states"; then ok "jobs left the queue"; else
	not_ok "jobs still queued after 120 s"; fi
if [ "$(grep -c ' COMPLETED 0:0$' "$T/states")" = $((ntasks + 1)) ] && [ "$(wc -l <"$T/states")" = $((ntasks + 1)) ]; then
	ok "$ntasks elements and the finish job COMPLETED"
else
	not_ok "job states"; sed 's/^/# /' "$T/states"
	for f in out/slurm/*/*.log; do echo "# --- $f"; sed 's/^/# /' "$f" | tail -5; done
fi
sub=$(ls -d out/slurm/*/ 2>/dev/null)
if [ "$(echo "$sub" | wc -l)" = 1 ] && [ -f "$sub/tasks.list" ] && [ -f "$sub/task.sbatch" ] &&
	[ -f "$sub/finish.sbatch" ] && [ "$(wc -l <"$sub/tasks.list")" = "$ntasks" ]; then
	ok "task list, scripts and logs in out/slurm/<stamp>/"
else not_ok "submission directory: $sub"; fi

# 3. the outputs equal the local run's
rows >"$T/slurm.rows"
if diff "$T/local.rows" "$T/slurm.rows" >"$T/rows.diff"; then ok "catalog rows equal the local run's"; else
	not_ok "catalog rows differ"; sed 's/^/# /' "$T/rows.diff" | head -20; fi
check "slurm: recorded SHA-256s are the files'" sha_ok
check "every output equals the local one up to provenance" $PYTHON - "$T/local-out" out <<'PY'
import json, os, re, sys, h5py, numpy as np
a, b = sys.argv[1], sys.argv[2]
def files(root):
    out = set()
    for d, dirs, fs in os.walk(root):
        rel = os.path.relpath(d, root)
        if rel.split(os.sep)[0] in ("slurm", "logs"):
            continue
        out |= {os.path.normpath(os.path.join(rel, f)) for f in fs}
    return out
fa, fb = files(a), files(b)
assert fa == fb, ("files differ", sorted(fa ^ fb))
assert fa, "no outputs"
def h5items(path):
    items = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if name.split("/")[0] == "provenance":
                return
            for k, v in obj.attrs.items():
                items[name + "@" + k] = np.asarray(v).tobytes()
            if isinstance(obj, h5py.Dataset):
                items[name] = obj[()].tobytes() if obj.shape != () else np.asarray(obj[()]).tobytes()
        f.visititems(visit)
        for k, v in f.attrs.items():
            items["@" + k] = np.asarray(v).tobytes()
    return items
for rel in sorted(fa):
    pa, pb = os.path.join(a, rel), os.path.join(b, rel)
    if rel.endswith(".h5"):
        ia, ib = h5items(pa), h5items(pb)
        assert ia.keys() == ib.keys(), (rel, sorted(ia.keys() ^ ib.keys()))
        bad = [k for k in ia if ia[k] != ib[k]]
        assert not bad, (rel, bad[:5])
    elif rel.endswith(".json"):
        def strip(o):
            if isinstance(o, dict):
                return {k: strip(v) for k, v in o.items() if k != "provenance"}
            if isinstance(o, list):
                return [strip(v) for v in o]
            return o
        ja, jb = strip(json.load(open(pa))), strip(json.load(open(pb)))
        assert ja == jb, (rel, "JSON differs")
    else:
        # text: only the lines with when and by which command it was made
        # may differ (the one-line provenance "ditherlab V: COMMAND;
        # inputs: ...", a report's "made at" lines)
        made = re.compile(rb"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ|ditherlab \d+\.\d+\.\d+: ")
        la = [l for l in open(pa, "rb") if not made.search(l)]
        lb = [l for l in open(pb, "rb") if not made.search(l)]
        assert len(la) > 3, (rel, "nearly empty")
        assert la == lb, (rel, [x for x in zip(la, lb) if x[0] != x[1]][:2])
print(len(fa), "files")
PY

# 4. nothing to do: nothing submitted, said so
before=$(squeue -h | wc -l)
if "$DITHERLAB" campaign camp.ini --slurm >"$T/again.out" 2>"$T/again.err" &&
	grep -q '0 tasks to run: nothing submitted' "$T/again.err" && [ ! -s "$T/again.out" ] &&
	[ "$(ls -d out/slurm/*/ | wc -l)" = 1 ] && [ "$(squeue -h | wc -l)" = "$before" ]; then
	ok "rerun: 0 tasks, nothing submitted"
else not_ok "rerun"; sed 's/^/# /' "$T/again.out" "$T/again.err"; fi

# 4b. only the tables out of date (one of them removed): the finish job
# alone, no array
rm out/campaign.md
if "$DITHERLAB" campaign camp.ini --slurm >"$T/tab.out" 2>"$T/tab.err" &&
	! grep -q '^array' "$T/tab.out" && fin3=$(awk '$1 == "finish" {print $2}' "$T/tab.out") &&
	[ -n "$fin3" ] && grep -q 'only the campaign tables are out of date' "$T/tab.err"; then
	bash "$H" wait "$SLURM_DIR" 60 "$fin3" >"$T/states3"
	if [ "$(cat "$T/states3")" = "$fin3 COMPLETED 0:0" ] && [ -s out/campaign.md ] &&
		"$DITHERLAB" campaign camp.ini --dry-run | grep -q '^0 tasks to run'; then
		ok "tables only: one job, no array; the tables are back"
	else not_ok "tables-only job"; sed 's/^/# /' "$T/states3"; fi
else not_ok "tables only: submission"; sed 's/^/# /' "$T/tab.out" "$T/tab.err"; fi

# 5. one option changed: exactly the tasks --dry-run lists are submitted
sed -i 's/^window = flattop$/window = hann/' camp.ini
want=$(planned)
if "$DITHERLAB" campaign camp.ini --slurm -q >"$T/chg.out" 2>"$T/chg.err"; then
	arr=$(awk '$1 == "array" {print $2}' "$T/chg.out")
	fin2=$(awk '$1 == "finish" {print $2}' "$T/chg.out")
	sub2=$(ls -td out/slurm/*/ | head -1)
	if [ "$(cat "$sub2/tasks.list")" = "$want" ] && [ -n "$want" ]; then
		ok "changed option: tasks $(echo $want) submitted, as --dry-run lists"
	else not_ok "changed option: submitted $(cat "$sub2/tasks.list" | tr '\n' ' '), dry run $want"; fi
	# shellcheck disable=SC2086
	bash "$H" wait "$SLURM_DIR" 60 $arr "$fin2" >"$T/states2"
	if ! grep -qv ' COMPLETED 0:0$' "$T/states2" &&
		"$DITHERLAB" campaign camp.ini --dry-run | grep -q '^0 tasks to run'; then
		ok "after the jobs: the campaign is up to date"
	else not_ok "after the changed run"; sed 's/^/# /' "$T/states2"; fi
else not_ok "changed option: --slurm failed"; sed 's/^/# /' "$T/chg.err"; fi

# 5b. tasks that fail (100 s accuracy windows in 20 s runs): their
# elements FAILED, the tables job cancelled, never run; the next --slurm
# submits exactly those tasks again
sed -i 's/^accuracy-window = 5$/accuracy-window = 100/' camp.ini
want=$(planned)
"$DITHERLAB" campaign camp.ini --slurm -q >"$T/fail.out" 2>"$T/fail.err"
arr=$(awk '$1 == "array" {print $2}' "$T/fail.out")
fin4=$(awk '$1 == "finish" {print $2}' "$T/fail.out")
# shellcheck disable=SC2086
bash "$H" wait "$SLURM_DIR" 60 $arr "$fin4" >"$T/states4"
nf=$(grep -c ' FAILED 1:0$' "$T/states4")
if [ "$nf" = "$(echo "$want" | wc -l)" ] && [ "$nf" -ge 1 ] && grep -qx "$fin4 CANCELLED 0:0" "$T/states4" &&
	scontrol show job "$fin4" | grep -q DependencyNeverSatisfied && [ "$(planned)" = "$want" ]; then
	ok "$nf failing tasks: elements FAILED, tables job cancelled; still to run"
else not_ok "failing tasks"; sed 's/^/# /' "$T/states4" "$T/fail.err"; fi
"$DITHERLAB" campaign camp.ini --slurm -q >"$T/fail2.out" 2>&1
sub5=$(ls -td out/slurm/*/ | head -1)
if [ "$(cat "$sub5/tasks.list")" = "$want" ]; then ok "the next --slurm submits the failed tasks again"; else
	not_ok "resubmitted $(cat "$sub5/tasks.list" | tr '\n' ' '), wanted $(echo $want)"; fi
# shellcheck disable=SC2046
scancel $(awk '{print $2}' "$T/fail2.out")
sed -i 's/^accuracy-window = 100$/accuracy-window = 5/' camp.ini
poll_empty() { for _ in $(seq 50); do [ -z "$(squeue -h)" ] && return 0; sleep 0.2; done; return 1; }
poll_empty

# 6. bad input: one line, non-zero, nothing queued or left behind
nsub=$(ls -d out/slurm/*/ | wc -l)
check_fails "--slurm-opt unknown key" 2 "unknown key 'nodes'" \
	"$DITHERLAB" campaign camp.ini --slurm --slurm-opt nodes=4
check_fails "--slurm-opt value with a space" 2 "' ' is not allowed in a partition" \
	"$DITHERLAB" campaign camp.ini --slurm --slurm-opt "partition=a b"
check_fails "--slurm-opt without --slurm" 2 "--slurm-opt is for --slurm" \
	"$DITHERLAB" campaign camp.ini --slurm-opt time=5
check_fails "--slurm with --task" 2 "--slurm submits the tasks to Slurm: --task runs them here" \
	"$DITHERLAB" campaign camp.ini --slurm --task 0
sed -i 's/^window = hann$/window = blackman-harris/' camp.ini
check_fails "no sbatch on PATH" 1 "sbatch not found on PATH.*slurm-client" \
	env PATH=/nonexistent "$DITHERLAB" campaign camp.ini --slurm
check_fails "a partition Slurm refuses" 1 "sbatch refused the job.*invalid partition" \
	"$DITHERLAB" campaign camp.ini --slurm --slurm-opt partition=nosuch
if [ "$(ls -d out/slurm/*/ | wc -l)" = "$nsub" ] && [ -z "$(squeue -h)" ]; then
	ok "refused submissions: nothing queued, no directory left"
else not_ok "refused submissions left jobs or directories"; squeue; ls out/slurm; fi

done_testing
