#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# t010-catalog.sh - `ditherlab catalog`: six runs of two IMUs indexed, the
# list against the metadata h5py reads from the files, the schema as the
# sqlite3 shell sees it, unchanged/moved/duplicate files, a run still
# being written, forget, and databases that are not ours (another
# application's, a text file, a corrupt one, a locked one) refused and
# left byte for byte as they were.
. "$(dirname "$0")/../lib.sh"
CH="$SRC/testdata/paper-imu.channels"
mkdir -p "$T/runs/sub"
i=0
for spec in IMU-A:1 IMU-A:2 IMU-B:1; do
	imu=${spec%:*} t=${spec#*:}
	i=$((i + 1))
	"$DITHERLAB" synth --channels "$CH" --duration 3 -q --seed $i --imu-serial "$imu" \
		--label before --test-number "$t" --operator "op $i" \
		--start-time "2026-0$i-10T08:00:00Z" -o "$T/runs/b-$imu-$t.h5"
	"$DITHERLAB" synth --channels "$CH" --duration 3 -q --seed 1$i --imu-serial "$imu" \
		--label after --test-number "$t" --gap 2:1:0.5 \
		--start-time "2026-0$i-11T08:00:00Z" -o "$T/runs/sub/a-$imu-$t.h5"
done
DB="$T/runs.db"

check "add a directory indexes the six runs (recursively)" sh -c "
	'$DITHERLAB' catalog '$DB' add '$T/runs' >'$T/add1' 2>'$T/add1.err' &&
	test \$(grep -c '^added' '$T/add1') = 6 && grep -q '6 added' '$T/add1.err'"
check "catalog list --format json equals the metadata h5py reads" sh -c "
	'$DITHERLAB' catalog '$DB' list --format json >'$T/list.json' &&
	'$PYTHON' - '$T/list.json' '$T/runs' <<'PY'
import sys, json, glob, os, hashlib, h5py
rows = json.load(open(sys.argv[1]))['tables'][0]['rows']
files = sorted(glob.glob(sys.argv[2] + '/**/*.h5', recursive=True))
assert len(rows) == 6 == len(files), (len(rows), len(files))
by_path = {r['path']: r for r in rows}
for p in files:
    r = by_path[os.path.realpath(p)]
    f = h5py.File(p, 'r')
    run = f['run'].attrs
    # restab writes an empty cell as null, a numeric-looking one as a number
    s = lambda v: '' if v is None else v.decode() if isinstance(v, bytes) else str(v)
    assert r['sha256'] == hashlib.sha256(open(p, 'rb').read()).hexdigest()
    assert r['size'] == os.stat(p).st_size
    assert s(r['imu_serial']) == s(run['imu_serial']) and s(r['label']) == s(run['label'])
    assert s(r['test']) == s(run['test_number']) and s(r['operator']) == s(run['operator'])
    assert s(r['start_utc']) == s(run['start_time_utc'])
    fs = f['accel'].attrs['sample_rate_Hz']
    assert r['sample_rate_Hz'] == fs and r['rlg_rate_Hz'] == f['rlg'].attrs['rate_Hz']
    assert abs(r['duration_s'] - f['accel/counts'].shape[0] / fs) < 1e-12
    assert r['channels'] == f['accel/counts'].shape[1] and r['gyros'] == len(f['rlg/gyros'])
    g = f['rlg/gyros'][...]
    axes = ','.join('%s:%s:%g' % (n.decode(), a.decode(), d)
                    for n, a, d in zip(g['name'], g['axis'], g['dither_Hz']))
    assert r['gyro_axes'] == axes, (r['gyro_axes'], axes)
    assert r['gaps'] == len(f['quality/gaps'])
    assert r['closed_cleanly'] == ('yes' if f['quality/status'][()]['closed_cleanly'] else 'no')
    comp = f['quality/completeness'][...]
    for grp, name, frac in zip(comp['group'], comp['name'], comp['fraction']):
        col = ('G%d' % (grp - 999)) if grp >= 1000 else ('P%d' % grp)
        assert abs(r[col] - frac) < 1e-15, (p, col, r[col], frac)
print('ok')
PY"
check "the sqlite3 shell reads the schema: application_id, user_version, WAL, rows" sh -c "
	test \"\$(sqlite3 '$DB' 'PRAGMA application_id; PRAGMA user_version; PRAGMA journal_mode;' | tr '\n' ' ')\" = '1145848660 1 wal ' &&
	test \$(sqlite3 '$DB' 'SELECT count(*) FROM runs') = 6 &&
	test \$(sqlite3 '$DB' \"SELECT count(*) FROM run_groups WHERE grp='P2' AND completeness < 1\") = 3"
check "a second add re-hashes nothing: all unchanged" sh -c "
	'$DITHERLAB' catalog '$DB' add '$T/runs' 2>&1 | grep -q '0 added, 0 updated, 0 moved, 6 unchanged'"
check "list filters: --imu, --label, --test, --since" sh -c "
	test \$('$DITHERLAB' catalog '$DB' list --imu IMU-A --format csv | grep -c '^/') = 4 &&
	test \$('$DITHERLAB' catalog '$DB' list --label after --test 1 --format csv | grep -c '^/') = 2 &&
	test \$('$DITHERLAB' catalog '$DB' list --since 2026-02-11 --format csv | grep -c '^/') = 3"
mv "$T/runs/b-IMU-B-1.h5" "$T/moved.h5"
cp "$T/runs/b-IMU-A-1.h5" "$T/copy.h5"
check "a moved file updates its row, a copy is a duplicate" sh -c "
	'$DITHERLAB' catalog '$DB' add '$T/moved.h5' '$T/copy.h5' >'$T/add2' &&
	grep -q '^moved .*moved.h5' '$T/add2' && grep -q '^duplicate .*copy.h5' '$T/add2' &&
	test \$(sqlite3 '$DB' 'SELECT count(*) FROM runs') = 6 &&
	test \"\$(sqlite3 '$DB' \"SELECT path FROM runs WHERE path LIKE '%moved.h5'\")\" = \"\$(realpath '$T/moved.h5')\""
check "show prints the run and its metadata" sh -c "
	'$DITHERLAB' catalog '$DB' show '$T/moved.h5' | grep -q '^imu serial *IMU-B' &&
	sha=\$(sha256sum '$T/moved.h5' | cut -c1-12) && '$DITHERLAB' catalog '$DB' show \$sha | grep -q moved.h5"
check "forget removes the row, never the file" sh -c "
	'$DITHERLAB' catalog '$DB' forget '$T/moved.h5' | grep -q forgot &&
	test -f '$T/moved.h5' && test \$(sqlite3 '$DB' 'SELECT count(*) FROM runs') = 5 &&
	test \$(sqlite3 '$DB' 'SELECT count(*) FROM run_groups') = 55"
check_fails "forget of a run not in the catalog" 1 "not in the catalog" \
	"$DITHERLAB" catalog "$DB" forget "$T/moved.h5"

# a run still being written: indexed as such, re-read when it has grown
"$DITHERLAB" synth --channels "$CH" --duration 8 --live 0.4 -q --label before \
	--imu-serial LIVE -o "$T/live.h5" &
live=$!
n=0
while [ ! -e "$T/live.h5" ] && [ $n -lt 100 ]; do sleep 0.1; n=$((n + 1)); done
sleep 1
check "a run still being written is indexed as such" sh -c "
	'$DITHERLAB' catalog '$DB' add '$T/live.h5' | grep -q 'still being written' &&
	test \$(sqlite3 '$DB' \"SELECT writing || closed_cleanly FROM runs WHERE imu_serial='LIVE'\") = 10"
wait $live
check "... and updated once it is complete" sh -c "
	'$DITHERLAB' catalog '$DB' add '$T/live.h5' | grep -q '^updated' &&
	test \$(sqlite3 '$DB' \"SELECT writing || closed_cleanly || (duration_s = 8) FROM runs WHERE imu_serial='LIVE'\") = 011"

echo "not a run" >"$T/text.h5"
check_fails "a file that is not a run file is not indexed" 1 "text.h5: not indexed: " \
	"$DITHERLAB" catalog "$DB" add "$T/text.h5"
mkdir -p "$T/tree/out"
cp "$T/runs/sub/a-IMU-A-1.h5" "$T/tree/"
"$DITHERLAB" spectrum "$T/tree/a-IMU-A-1.h5" -q -o "$T/tree/out/spec.h5"
check "in a directory, an .h5 that is not a run (a campaign's spectrum) is skipped and named" sh -c "
	'$DITHERLAB' catalog '$DB' add '$T/tree' >'$T/tree.out' 2>'$T/tree.err' &&
	grep -qx 'skipped    $T/tree/out/spec.h5: not indexed: not a ditherlab run file (root attribute format is not .ditherlab-run.)' '$T/tree.out' &&
	grep -q '1 .h5 files in directories not run files' '$T/tree.err'"

# databases that are not ours: refused, never written
sqlite3 "$T/other.db" 'CREATE TABLE accounts(id INTEGER, name TEXT); INSERT INTO accounts VALUES(1, "x");'
printf 'id,name\n1,x\n' >"$T/text.db"
cp "$DB" "$T/corrupt.db"
# overwrite the pages after the first with garbage (the header stays valid)
"$PYTHON" -c "
import sys
f = open(sys.argv[1], 'r+b'); f.seek(4096); f.write(b'\xa5' * 8192)" "$T/corrupt.db"
sqlite3 "$T/corrupt.db" 'PRAGMA wal_checkpoint' >/dev/null 2>&1 || :
for db in other text corrupt; do sha256sum "$T/$db.db" >"$T/$db.sum"; done
check_fails "another application's SQLite database is refused" 1 "other.db: not a ditherlab catalog" \
	"$DITHERLAB" catalog "$T/other.db" add "$T/copy.h5"
check_fails "a text file is refused" 1 "text.db: not an SQLite database" \
	"$DITHERLAB" catalog "$T/text.db" add "$T/copy.h5"
check_fails "a corrupt catalog is an error" 1 "corrupt.db: .*(malformed|not a database|corrupt)" \
	"$DITHERLAB" catalog "$T/corrupt.db" add "$T/copy.h5"
check "... and none of the three was written" sh -c "
	for db in other text corrupt; do sha256sum -c --quiet '$T/'\$db.sum || exit 1; done"

# a lock held longer than the wait: an error, the database untouched
"$PYTHON" - "$DB" "$T/locked" <<'PY' &
import sqlite3, sys, time, os
c = sqlite3.connect(sys.argv[1], isolation_level=None)
c.execute('BEGIN EXCLUSIVE')
open(sys.argv[2], 'w').close()
time.sleep(4)
c.execute('ROLLBACK')
PY
locker=$!
n=0
while [ ! -e "$T/locked" ] && [ $n -lt 100 ]; do sleep 0.1; n=$((n + 1)); done
before=$(sqlite3 "$DB" 'SELECT count(*) FROM runs' 2>/dev/null || echo busy)
check_fails "a locked catalog: an error after the wait" 1 "locked by another process" \
	env DITHERLAB_CATALOG_TIMEOUT=0.5 "$DITHERLAB" catalog "$DB" add "$T/moved.h5"
check "a lock shorter than the wait is waited for" \
	env DITHERLAB_CATALOG_TIMEOUT=20 "$DITHERLAB" catalog "$DB" add "$T/moved.h5"
wait $locker
check "the catalog is intact after the lock" sh -c "
	test \"\$(sqlite3 '$DB' 'PRAGMA integrity_check')\" = ok &&
	test \$(sqlite3 '$DB' 'SELECT count(*) FROM runs') = 7"

# a writer killed mid-way leaves a consistent database
for k in 1 2 3 4 5 6 7 8; do cp "$T/runs/b-IMU-A-1.h5" "$T/runs/k$k.h5"; "$PYTHON" -c "
import sys; f = open(sys.argv[1], 'r+b'); f.seek(0, 2); f.write(b'%d' * 1)" "$T/runs/k$k.h5" 2>/dev/null || :; done
"$DITHERLAB" catalog "$DB" add "$T/runs" -q 2>/dev/null &
killer=$!
sleep 0.05
kill -9 $killer 2>/dev/null
wait $killer 2>/dev/null
check "a catalog add killed with SIGKILL leaves the database consistent" sh -c "
	test \"\$(sqlite3 '$DB' 'PRAGMA integrity_check')\" = ok &&
	test \$(sqlite3 '$DB' 'SELECT count(*) FROM runs r WHERE (SELECT count(*) FROM run_groups g WHERE g.run_id = r.id) != 11') = 0"
check_fails "a sub-command that does not exist" 2 "did you mean 'list'" \
	"$DITHERLAB" catalog "$DB" lst
done_testing
