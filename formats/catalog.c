/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * catalog.c - the run catalog in SQLite (see catalog.h, catalog.md).
 *
 * Everything that can fail returns a one-line reason naming the
 * database.  The schema is created only in a database that holds no
 * table yet, inside an IMMEDIATE transaction, so two processes starting
 * on a new file at once agree on one schema; any other file is checked
 * (SQLite header, application_id, user_version) and refused when it is
 * not ours.  Nothing here ever deletes or truncates a database file.
 */
#include "catalog.h"
#include "runfile.h"
#include "../common/sha256.h"

#include <errno.h>
#include <limits.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

struct cat_db {
	sqlite3 *db;
	char path[4096];
};

/* How long a writer waits for another one before giving up: a Slurm
 * array of hundreds of tasks finishing together queues on the lock. */
#define CAT_BUSY_MS 30000

/* DITHERLAB_CATALOG_TIMEOUT (seconds) overrides it: a site whose array
 * tasks queue longer raises it, a test lowers it. */
static int busy_ms(void)
{
	const char *e = getenv("DITHERLAB_CATALOG_TIMEOUT");
	char *end;
	double s = e ? strtod(e, &end) : -1;

	return e && end != e && !*end && s >= 0 && s <= 86400 ? (int)(s * 1000) : CAT_BUSY_MS;
}

static const char schema_sql[] =
	"CREATE TABLE runs("
	" id INTEGER PRIMARY KEY AUTOINCREMENT, path TEXT NOT NULL UNIQUE, sha256 TEXT NOT NULL,"
	" size INTEGER NOT NULL, mtime_ns INTEGER NOT NULL, inode INTEGER NOT NULL,"
	" imu_serial TEXT NOT NULL, label TEXT NOT NULL, test_number TEXT NOT NULL,"
	" operator TEXT NOT NULL, start_utc TEXT NOT NULL, duration_s REAL NOT NULL,"
	" sample_rate_hz REAL NOT NULL, rlg_rate_hz REAL NOT NULL,"
	" n_channels INTEGER NOT NULL, n_gyros INTEGER NOT NULL, gyros TEXT NOT NULL,"
	" n_gaps INTEGER NOT NULL, closed_cleanly INTEGER NOT NULL, writing INTEGER NOT NULL,"
	" indexed_utc TEXT NOT NULL);"
	"CREATE INDEX runs_sha256 ON runs(sha256);"
	"CREATE TABLE run_groups("
	" run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,"
	" grp TEXT NOT NULL, completeness REAL NOT NULL, PRIMARY KEY(run_id, grp));"
	"CREATE TABLE results("
	" id INTEGER PRIMARY KEY AUTOINCREMENT, task TEXT NOT NULL, campaign TEXT NOT NULL, kind TEXT NOT NULL,"
	" options TEXT NOT NULL, key TEXT NOT NULL, output TEXT NOT NULL,"
	" output_sha256 TEXT NOT NULL, output_size INTEGER NOT NULL,"
	" output_mtime_ns INTEGER NOT NULL, version TEXT NOT NULL, started_utc TEXT NOT NULL,"
	" wall_s REAL NOT NULL, exit_status INTEGER NOT NULL, error TEXT NOT NULL);"
	"CREATE INDEX results_task ON results(task, id);"
	"CREATE INDEX results_key ON results(key, id);"
	"CREATE TABLE result_inputs("
	" result_id INTEGER NOT NULL REFERENCES results(id) ON DELETE CASCADE,"
	" position INTEGER NOT NULL, path TEXT NOT NULL, sha256 TEXT NOT NULL,"
	" PRIMARY KEY(result_id, position));";

static int sql_fail(struct cat_db *c, struct dl_err *err, const char *what)
{
	int rc = sqlite3_extended_errcode(c->db);

	if ((rc & 0xff) == SQLITE_BUSY || (rc & 0xff) == SQLITE_LOCKED)
		return dl_fail(err, DL_EIO, "%s: %s: the database is locked by another process",
			       c->path, what);
	return dl_fail(err, DL_EIO, "%s: %s: %s", c->path, what, sqlite3_errmsg(c->db));
}

/* Runs statements that return no rows. */
static int exec(struct cat_db *c, const char *sql, struct dl_err *err)
{
	if (sqlite3_exec(c->db, sql, NULL, NULL, NULL) != SQLITE_OK)
		return sql_fail(c, err, "cannot update the catalog");
	return 0;
}

static sqlite3_stmt *prepare(struct cat_db *c, const char *sql, struct dl_err *err)
{
	sqlite3_stmt *st = NULL;

	if (sqlite3_prepare_v2(c->db, sql, -1, &st, NULL) != SQLITE_OK) {
		sql_fail(c, err, "cannot read the catalog");
		return NULL;
	}
	return st;
}

/* The integer a single-value query returns, or a DL_E* code. */
static int64_t query_int(struct cat_db *c, const char *sql, struct dl_err *err)
{
	sqlite3_stmt *st = prepare(c, sql, err);
	int64_t v;

	if (!st)
		return DL_EIO;
	if (sqlite3_step(st) != SQLITE_ROW) {
		sql_fail(c, err, "cannot read the catalog");
		sqlite3_finalize(st);
		return DL_EIO;
	}
	v = sqlite3_column_int64(st, 0);
	sqlite3_finalize(st);
	return v;
}

/* A new file gets the schema; an existing one must be ours. */
static int check_or_create(struct cat_db *c, bool writable, struct dl_err *err)
{
	int64_t app, ver, ntab;

	if ((app = query_int(c, "PRAGMA application_id", err)) < 0 && err->code)
		return DL_EIO;
	ver = query_int(c, "PRAGMA user_version", err);
	ntab = query_int(c, "SELECT count(*) FROM sqlite_master", err);
	if (err->code)
		return err->code;
	if (app == CAT_APPLICATION_ID) {
		if (ver > CAT_SCHEMA_VERSION)
			return dl_fail(err, DL_EINVAL,
				       "%s: catalog schema version %lld is newer than this "
				       "ditherlab's (%d): refused",
				       c->path, (long long)ver, CAT_SCHEMA_VERSION);
		if (ver < 1)
			return dl_fail(err, DL_EINVAL,
				       "%s: catalog without a schema version: refused", c->path);
		return 0;
	}
	if (ntab > 0 || app != 0)
		return dl_fail(err, DL_EINVAL,
			       "%s: not a ditherlab catalog (an SQLite database of another "
			       "application, application_id 0x%08llx): refused, left as it is",
			       c->path, (unsigned long long)(uint32_t)app);
	if (!writable)
		return dl_fail(err, DL_EINVAL, "%s: an empty database, not a catalog yet", c->path);
	if (exec(c, "BEGIN IMMEDIATE", err))
		return err->code;
	/* another process may have made the schema while we waited */
	ntab = query_int(c, "SELECT count(*) FROM sqlite_master", err);
	if (!err->code && ntab == 0) {
		char pragma[128];

		snprintf(pragma, sizeof pragma, "PRAGMA application_id=%d; PRAGMA user_version=%d;",
			 CAT_APPLICATION_ID, CAT_SCHEMA_VERSION);
		if (!exec(c, schema_sql, err))
			exec(c, pragma, err);
	}
	if (err->code) {
		sqlite3_exec(c->db, "ROLLBACK", NULL, NULL, NULL);
		return err->code;
	}
	return exec(c, "COMMIT", err);
}

struct cat_db *cat_open(const char *path, unsigned flags, struct dl_err *err)
{
	struct cat_db *c;
	struct stat st;
	bool exists = stat(path, &st) == 0, ro = flags & CAT_READONLY;
	int oflags = ro ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE;

	if (!exists && (errno != ENOENT || !(flags & CAT_CREATE))) {
		dl_fail(err, DL_EIO, "%s: cannot open the catalog: %s", path, strerror(errno));
		return NULL;
	}
	if (exists && !S_ISREG(st.st_mode)) {
		dl_fail(err, DL_EINVAL, "%s: not a regular file: refused", path);
		return NULL;
	}
	if (exists && st.st_size > 0) {
		/* a file SQLite would call corrupt is named before SQLite sees it */
		char head[16] = { 0 };
		FILE *f = fopen(path, "rb");

		if (!f || fread(head, 1, 16, f) != 16 || memcmp(head, "SQLite format 3", 16)) {
			if (f)
				fclose(f);
			dl_fail(err, DL_EINVAL,
				"%s: not an SQLite database: refused, left as it is", path);
			return NULL;
		}
		fclose(f);
	}
	if (!exists)
		oflags |= SQLITE_OPEN_CREATE;
	c = dl_calloc(1, sizeof *c);
	dl_strlcpy(c->path, path, sizeof c->path);
	if (sqlite3_open_v2(path, &c->db, oflags, NULL) != SQLITE_OK) {
		dl_fail(err, DL_EIO, "%s: cannot open the catalog: %s", path,
			c->db ? sqlite3_errmsg(c->db) : "out of memory");
		cat_close(c, NULL);
		return NULL;
	}
	sqlite3_extended_result_codes(c->db, 1);
	sqlite3_busy_timeout(c->db, busy_ms());
	if (check_or_create(c, !ro, err) ||
	    (!ro && exec(c, "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;", err)) ||
	    exec(c, "PRAGMA foreign_keys=ON", err)) {
		cat_close(c, NULL);
		return NULL;
	}
	return c;
}

int cat_close(struct cat_db *c, struct dl_err *err)
{
	int rc = 0;

	if (!c)
		return 0;
	if (sqlite3_close(c->db) != SQLITE_OK)
		rc = dl_fail(err, DL_EIO, "%s: cannot close the catalog", c->path);
	free(c);
	return rc;
}

const char *cat_add_outcome_name(enum cat_add_outcome o)
{
	static const char *const names[] = { "added", "unchanged", "updated", "moved",
					     "duplicate" };
	return (unsigned)o < 5 ? names[o] : "?";
}

int cat_stat(const char *path, int64_t *size, int64_t *mtime_ns, int64_t *inode, struct dl_err *err)
{
	struct stat st;

	if (stat(path, &st))
		return dl_fail(err, DL_EIO, "%s: %s", path, strerror(errno));
	if (!S_ISREG(st.st_mode))
		return dl_fail(err, DL_EINVAL, "%s: not a regular file", path);
	*size = st.st_size;
	*mtime_ns = (int64_t)st.st_mtim.tv_sec * 1000000000 + st.st_mtim.tv_nsec;
	*inode = (int64_t)st.st_ino;
	return 0;
}

static void col_text(sqlite3_stmt *st, int i, char *dst, size_t n)
{
	const unsigned char *t = sqlite3_column_text(st, i);

	dl_strlcpy(dst, t ? (const char *)t : "", n);
}

#define RUN_COLS \
	"id, path, sha256, size, mtime_ns, inode, imu_serial, label, test_number, operator," \
	" start_utc, duration_s, sample_rate_hz, rlg_rate_hz, n_channels, n_gyros, gyros," \
	" n_gaps, closed_cleanly, writing, indexed_utc"

static int read_groups(struct cat_db *c, struct cat_run *r, struct dl_err *err)
{
	sqlite3_stmt *st =
		prepare(c, "SELECT grp, completeness FROM run_groups WHERE run_id=? ORDER BY rowid",
			err);

	if (!st)
		return DL_EIO;
	sqlite3_bind_int64(st, 1, r->id);
	r->n_groups = 0;
	while (sqlite3_step(st) == SQLITE_ROW && r->n_groups < CAT_MAX_GROUPS) {
		col_text(st, 0, r->group[r->n_groups], sizeof r->group[0]);
		r->completeness[r->n_groups++] = sqlite3_column_double(st, 1);
	}
	sqlite3_finalize(st);
	return 0;
}

static void run_from_row(sqlite3_stmt *st, struct cat_run *r)
{
	memset(r, 0, sizeof *r);
	r->id = sqlite3_column_int64(st, 0);
	col_text(st, 1, r->path, sizeof r->path);
	col_text(st, 2, r->sha256, sizeof r->sha256);
	r->size = sqlite3_column_int64(st, 3);
	r->mtime_ns = sqlite3_column_int64(st, 4);
	r->inode = sqlite3_column_int64(st, 5);
	col_text(st, 6, r->imu_serial, sizeof r->imu_serial);
	col_text(st, 7, r->label, sizeof r->label);
	col_text(st, 8, r->test_number, sizeof r->test_number);
	col_text(st, 9, r->operator_name, sizeof r->operator_name);
	col_text(st, 10, r->start_utc, sizeof r->start_utc);
	r->duration_s = sqlite3_column_double(st, 11);
	r->sample_rate_Hz = sqlite3_column_double(st, 12);
	r->rlg_rate_Hz = sqlite3_column_double(st, 13);
	r->n_channels = sqlite3_column_int(st, 14);
	r->n_gyros = sqlite3_column_int(st, 15);
	col_text(st, 16, r->gyros, sizeof r->gyros);
	r->n_gaps = sqlite3_column_int(st, 17);
	r->closed_cleanly = sqlite3_column_int(st, 18);
	r->writing = sqlite3_column_int(st, 19);
	col_text(st, 20, r->indexed_utc, sizeof r->indexed_utc);
}

/* One run selected by `where` with one text parameter: 1 found, 0 not. */
static int run_where(struct cat_db *c, const char *where, const char *arg, struct cat_run *r,
		     struct dl_err *err)
{
	char sql[512];
	sqlite3_stmt *st;
	int found;

	snprintf(sql, sizeof sql, "SELECT " RUN_COLS " FROM runs WHERE %s ORDER BY id LIMIT 1",
		 where);
	if (!(st = prepare(c, sql, err)))
		return DL_EIO;
	sqlite3_bind_text(st, 1, arg, -1, SQLITE_TRANSIENT);
	found = sqlite3_step(st) == SQLITE_ROW;
	if (found)
		run_from_row(st, r);
	sqlite3_finalize(st);
	if (found && read_groups(c, r, err))
		return DL_EIO;
	return found;
}

/* The metadata a run file holds about itself, into r (path, stat and
 * hash are the caller's). */
static int read_run_meta(const char *path, struct cat_run *r, struct dl_err *err)
{
	int pid = rf_writer_pid(path);
	struct rf_reader *rd = rf_open(path, pid ? RF_OPEN_SWMR : 0, err);
	const struct rf_meta *m;
	const struct chantab *t;
	const struct rf_gap *gaps;
	int ng;
	size_t len = 0;

	if (!rd && !pid) /* a killed writer leaves the file in SWMR state */
		rd = rf_open(path, RF_OPEN_SWMR, (dl_err_reset(err), err));
	if (!rd)
		return DL_EINVAL;
	m = rf_meta(rd);
	t = rf_chantab(rd);
	dl_strlcpy(r->imu_serial, m->run.imu_serial, sizeof r->imu_serial);
	dl_strlcpy(r->label, m->run.label, sizeof r->label);
	dl_strlcpy(r->test_number, m->run.test_number, sizeof r->test_number);
	dl_strlcpy(r->operator_name, m->run.operator_name, sizeof r->operator_name);
	dl_strlcpy(r->start_utc, m->start_iso, sizeof r->start_utc);
	r->sample_rate_Hz = m->sample_rate_Hz;
	r->rlg_rate_Hz = m->rlg_rate_Hz;
	r->duration_s = m->sample_rate_Hz > 0 ? (double)m->n_rows / m->sample_rate_Hz : 0;
	if (m->rlg_rate_Hz > 0 && (double)m->n_rlg_seconds > r->duration_s)
		r->duration_s = (double)m->n_rlg_seconds;
	r->n_channels = m->n_channels;
	r->n_gyros = m->n_gyros;
	r->gyros[0] = 0;
	for (int g = 0; g < t->n_gyros && len < sizeof r->gyros - 40; g++)
		len += (size_t)snprintf(r->gyros + len, sizeof r->gyros - len, "%sg%d:%c:%g",
					g ? "," : "", g + 1, t->gyro[g].axis, t->gyro[g].dither_Hz);
	r->n_groups = 0;
	for (int p = 1; p <= t->n_points && r->n_groups < CAT_MAX_GROUPS; p++) {
		snprintf(r->group[r->n_groups], sizeof r->group[0], "P%d", p);
		r->completeness[r->n_groups++] = rf_completeness(rd, p);
	}
	for (int g = 0; g < t->n_gyros && r->n_groups < CAT_MAX_GROUPS; g++) {
		snprintf(r->group[r->n_groups], sizeof r->group[0], "G%d", g + 1);
		r->completeness[r->n_groups++] = rf_completeness(rd, RF_GROUP_GYRO_BASE + g);
	}
	ng = rf_gaps(rd, &gaps, err);
	r->n_gaps = ng > 0 ? ng : 0;
	r->closed_cleanly = m->closed_cleanly;
	r->writing = pid != 0;
	rf_close_reader(rd);
	if (ng < 0)
		return ng;
	return 0;
}

static int bind_run(sqlite3_stmt *st, const struct cat_run *r)
{
	int i = 1;

	sqlite3_bind_text(st, i++, r->path, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, i++, r->sha256, -1, SQLITE_TRANSIENT);
	sqlite3_bind_int64(st, i++, r->size);
	sqlite3_bind_int64(st, i++, r->mtime_ns);
	sqlite3_bind_int64(st, i++, r->inode);
	sqlite3_bind_text(st, i++, r->imu_serial, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, i++, r->label, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, i++, r->test_number, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, i++, r->operator_name, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, i++, r->start_utc, -1, SQLITE_TRANSIENT);
	sqlite3_bind_double(st, i++, r->duration_s);
	sqlite3_bind_double(st, i++, r->sample_rate_Hz);
	sqlite3_bind_double(st, i++, r->rlg_rate_Hz);
	sqlite3_bind_int(st, i++, r->n_channels);
	sqlite3_bind_int(st, i++, r->n_gyros);
	sqlite3_bind_text(st, i++, r->gyros, -1, SQLITE_TRANSIENT);
	sqlite3_bind_int(st, i++, r->n_gaps);
	sqlite3_bind_int(st, i++, r->closed_cleanly);
	sqlite3_bind_int(st, i++, r->writing);
	sqlite3_bind_text(st, i++, r->indexed_utc, -1, SQLITE_TRANSIENT);
	return i;
}

/* Inserts r (id 0) or replaces the row r->id, with its groups, in one
 * transaction. */
static int store_run(struct cat_db *c, struct cat_run *r, struct dl_err *err)
{
	static const char ins[] =
		"INSERT INTO runs(path, sha256, size, mtime_ns, inode, imu_serial, label,"
		" test_number, operator, start_utc, duration_s, sample_rate_hz, rlg_rate_hz,"
		" n_channels, n_gyros, gyros, n_gaps, closed_cleanly, writing, indexed_utc)"
		" VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)";
	static const char upd[] =
		"UPDATE runs SET path=?, sha256=?, size=?, mtime_ns=?, inode=?, imu_serial=?,"
		" label=?, test_number=?, operator=?, start_utc=?, duration_s=?,"
		" sample_rate_hz=?, rlg_rate_hz=?, n_channels=?, n_gyros=?, gyros=?, n_gaps=?,"
		" closed_cleanly=?, writing=?, indexed_utc=? WHERE id=?";
	sqlite3_stmt *st = NULL;
	int next;

	if (exec(c, "BEGIN IMMEDIATE", err))
		return err->code;
	if (!(st = prepare(c, r->id ? upd : ins, err)))
		goto fail;
	next = bind_run(st, r);
	if (r->id)
		sqlite3_bind_int64(st, next, r->id);
	if (sqlite3_step(st) != SQLITE_DONE) {
		sql_fail(c, err, "cannot index the run");
		goto fail;
	}
	sqlite3_finalize(st);
	st = NULL;
	if (!r->id)
		r->id = sqlite3_last_insert_rowid(c->db);
	if (!(st = prepare(c, "DELETE FROM run_groups WHERE run_id=?", err)))
		goto fail;
	sqlite3_bind_int64(st, 1, r->id);
	if (sqlite3_step(st) != SQLITE_DONE)
		goto sqlfail;
	sqlite3_finalize(st);
	if (!(st = prepare(c, "INSERT INTO run_groups(run_id, grp, completeness) VALUES(?,?,?)",
			   err)))
		goto fail;
	for (int g = 0; g < r->n_groups; g++) {
		sqlite3_reset(st);
		sqlite3_bind_int64(st, 1, r->id);
		sqlite3_bind_text(st, 2, r->group[g], -1, SQLITE_TRANSIENT);
		sqlite3_bind_double(st, 3, r->completeness[g]);
		if (sqlite3_step(st) != SQLITE_DONE)
			goto sqlfail;
	}
	sqlite3_finalize(st);
	return exec(c, "COMMIT", err);
sqlfail:
	sql_fail(c, err, "cannot index the run");
fail:
	sqlite3_finalize(st);
	sqlite3_exec(c->db, "ROLLBACK", NULL, NULL, NULL);
	return err->code ? err->code : DL_EIO;
}

int cat_add_run(struct cat_db *c, const char *path, enum cat_add_outcome *outcome,
		struct cat_run *run, struct dl_err *err)
{
	struct cat_run cur, other;
	char real[PATH_MAX];
	int found, rc;

	memset(&cur, 0, sizeof cur);
	if (!realpath(path, real))
		return dl_fail(err, DL_EIO, "%s: %s", path, strerror(errno));
	if (cat_stat(real, &cur.size, &cur.mtime_ns, &cur.inode, err))
		return err->code;
	dl_strlcpy(cur.path, real, sizeof cur.path);
	if ((found = run_where(c, "path=?", real, run, err)) < 0)
		return found;
	/* a file that is being written changes without its stat changing in
	 * between two quick looks only by chance: always re-read it */
	if (found && !run->writing && run->size == cur.size && run->mtime_ns == cur.mtime_ns &&
	    run->inode == cur.inode) {
		*outcome = CAT_UNCHANGED;
		return 0;
	}
	if ((rc = read_run_meta(real, &cur, err))) {
		/* the reader's message names the file already (dl_fail must not
		 * format err->msg into itself) */
		char why[sizeof err->msg];
		size_t n = strlen(real);

		dl_strlcpy(why, err->msg, sizeof why);
		return dl_fail(err, rc, "%s: not indexed: %s", path,
			       !strncmp(why, real, n) && !strncmp(why + n, ": ", 2) ? why + n + 2
										    : why);
	}
	if (sha256_file(real, cur.sha256, err))
		return err->code;
	dl_utc_now(cur.indexed_utc, &(int64_t){ 0 });
	if (found) {
		/* the same path with new content (or a grown live file) */
		*outcome = strcmp(run->sha256, cur.sha256) ? CAT_UPDATED : CAT_UNCHANGED;
		cur.id = run->id;
	} else {
		if ((found = run_where(c, "sha256=?", cur.sha256, &other, err)) < 0)
			return found;
		if (found && access(other.path, F_OK) == 0) {
			*outcome = CAT_DUPLICATE;
			*run = other;
			return 0;
		}
		*outcome = found ? CAT_MOVED : CAT_ADDED;
		cur.id = found ? other.id : 0;
	}
	if ((rc = store_run(c, &cur, err)))
		return rc;
	*run = cur;
	return 0;
}

int cat_list_runs(struct cat_db *c, const struct cat_filter *f,
		  int (*fn)(const struct cat_run *r, void *ctx), void *ctx, struct dl_err *err)
{
	sqlite3_stmt *st = prepare(
		c,
		"SELECT " RUN_COLS
		" FROM runs WHERE (?1='' OR imu_serial=?1) AND"
		" (?2='' OR label=?2) AND (?3='' OR test_number=?3) AND (?4='' OR start_utc>=?4)"
		" ORDER BY start_utc, path",
		err);
	struct cat_run r;
	int n = 0, step;

	if (!st)
		return DL_EIO;
	sqlite3_bind_text(st, 1, f && f->imu ? f->imu : "", -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, 2, f && f->label ? f->label : "", -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, 3, f && f->test ? f->test : "", -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, 4, f && f->since ? f->since : "", -1, SQLITE_TRANSIENT);
	while ((step = sqlite3_step(st)) == SQLITE_ROW) {
		run_from_row(st, &r);
		if (read_groups(c, &r, err)) {
			n = DL_EIO;
			break;
		}
		n++;
		if (fn && fn(&r, ctx))
			break;
	}
	if (step != SQLITE_ROW && step != SQLITE_DONE)
		n = sql_fail(c, err, "cannot read the catalog");
	sqlite3_finalize(st);
	return n;
}

int cat_find_run(struct cat_db *c, const char *key, struct cat_run *r, struct dl_err *err)
{
	char real[PATH_MAX], pattern[80];
	size_t n = strlen(key);

	if (realpath(key, real))
		return run_where(c, "path=?", real, r, err);
	if (n >= 8 && n <= 64 && strspn(key, "0123456789abcdef") == n) {
		snprintf(pattern, sizeof pattern, "%s*", key);
		return run_where(c, "sha256 GLOB ?", pattern, r, err);
	}
	return run_where(c, "path=?", key, r, err);
}

int cat_forget_run(struct cat_db *c, const char *key, struct dl_err *err)
{
	struct cat_run r;
	sqlite3_stmt *st;
	int found = cat_find_run(c, key, &r, err);

	if (found <= 0)
		return found;
	if (!(st = prepare(c, "DELETE FROM runs WHERE id=?", err)))
		return DL_EIO;
	sqlite3_bind_int64(st, 1, r.id);
	found = sqlite3_step(st) == SQLITE_DONE ? 1 : sql_fail(c, err, "cannot forget the run");
	sqlite3_finalize(st);
	return found;
}

/* ------------------------------------------------------------ results */

#define RES_COLS \
	"id, task, campaign, kind, options, key, output, output_sha256, output_size," \
	" output_mtime_ns, version, started_utc, wall_s, exit_status, error"

int cat_add_result(struct cat_db *c, struct cat_result *r, struct dl_err *err)
{
	sqlite3_stmt *st = NULL;
	int i = 1;

	if (exec(c, "BEGIN IMMEDIATE", err))
		return err->code;
	if (!(st = prepare(c,
			   "INSERT INTO results(task, campaign, kind, options, key, output,"
			   " output_sha256, output_size, output_mtime_ns, version, started_utc,"
			   " wall_s, exit_status, error) VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
			   err)))
		goto fail;
	sqlite3_bind_text(st, i++, r->task, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, i++, r->campaign, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, i++, r->kind, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, i++, r->options, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, i++, r->key, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, i++, r->output, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, i++, r->output_sha256, -1, SQLITE_TRANSIENT);
	sqlite3_bind_int64(st, i++, r->output_size);
	sqlite3_bind_int64(st, i++, r->output_mtime_ns);
	sqlite3_bind_text(st, i++, r->version, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, i++, r->started_utc, -1, SQLITE_TRANSIENT);
	sqlite3_bind_double(st, i++, r->wall_s);
	sqlite3_bind_int(st, i++, r->exit_status);
	sqlite3_bind_text(st, i++, r->error, -1, SQLITE_TRANSIENT);
	if (sqlite3_step(st) != SQLITE_DONE)
		goto sqlfail;
	sqlite3_finalize(st);
	r->id = sqlite3_last_insert_rowid(c->db);
	/* rows a DELETE without foreign keys (the sqlite3 shell's default)
	 * left behind must not be taken for this result's */
	if (!(st = prepare(c, "DELETE FROM result_inputs WHERE result_id=?", err)))
		goto fail;
	sqlite3_bind_int64(st, 1, r->id);
	if (sqlite3_step(st) != SQLITE_DONE)
		goto sqlfail;
	sqlite3_finalize(st);
	if (!(st = prepare(c,
			   "INSERT INTO result_inputs(result_id, position, path, sha256)"
			   " VALUES(?,?,?,?)",
			   err)))
		goto fail;
	for (int k = 0; k < r->n_inputs; k++) {
		sqlite3_reset(st);
		sqlite3_bind_int64(st, 1, r->id);
		sqlite3_bind_int(st, 2, k);
		sqlite3_bind_text(st, 3, r->inputs[k].path, -1, SQLITE_TRANSIENT);
		sqlite3_bind_text(st, 4, r->inputs[k].sha256, -1, SQLITE_TRANSIENT);
		if (sqlite3_step(st) != SQLITE_DONE)
			goto sqlfail;
	}
	sqlite3_finalize(st);
	return exec(c, "COMMIT", err);
sqlfail:
	sql_fail(c, err, "cannot record the result");
fail:
	sqlite3_finalize(st);
	sqlite3_exec(c->db, "ROLLBACK", NULL, NULL, NULL);
	return err->code ? err->code : DL_EIO;
}

static int read_inputs(struct cat_db *c, struct cat_result *r, struct dl_err *err)
{
	sqlite3_stmt *st = prepare(
		c, "SELECT path, sha256 FROM result_inputs WHERE result_id=? ORDER BY position",
		err);

	if (!st)
		return DL_EIO;
	sqlite3_bind_int64(st, 1, r->id);
	r->n_inputs = 0;
	while (sqlite3_step(st) == SQLITE_ROW) {
		char path[4096], sha[65];

		col_text(st, 0, path, sizeof path);
		col_text(st, 1, sha, sizeof sha);
		cat_result_add_input(r, path, sha);
	}
	sqlite3_finalize(st);
	return 0;
}

void cat_result_add_input(struct cat_result *r, const char *path, const char *sha256)
{
	r->inputs = dl_realloc(r->inputs, (size_t)(r->n_inputs + 1) * sizeof *r->inputs);
	dl_strlcpy(r->inputs[r->n_inputs].path, path, sizeof r->inputs[0].path);
	dl_strlcpy(r->inputs[r->n_inputs++].sha256, sha256, sizeof r->inputs[0].sha256);
}

void cat_result_release(struct cat_result *r)
{
	free(r->inputs);
	r->inputs = NULL;
	r->n_inputs = 0;
}

static void result_from_row(sqlite3_stmt *st, struct cat_result *r)
{
	cat_result_release(r);
	memset(r, 0, sizeof *r);
	r->id = sqlite3_column_int64(st, 0);
	col_text(st, 1, r->task, sizeof r->task);
	col_text(st, 2, r->campaign, sizeof r->campaign);
	col_text(st, 3, r->kind, sizeof r->kind);
	col_text(st, 4, r->options, sizeof r->options);
	col_text(st, 5, r->key, sizeof r->key);
	col_text(st, 6, r->output, sizeof r->output);
	col_text(st, 7, r->output_sha256, sizeof r->output_sha256);
	r->output_size = sqlite3_column_int64(st, 8);
	r->output_mtime_ns = sqlite3_column_int64(st, 9);
	col_text(st, 10, r->version, sizeof r->version);
	col_text(st, 11, r->started_utc, sizeof r->started_utc);
	r->wall_s = sqlite3_column_double(st, 12);
	r->exit_status = sqlite3_column_int(st, 13);
	col_text(st, 14, r->error, sizeof r->error);
}

/* Results selected by `where` with up to two text parameters, newest
 * first, each to fn (NULL: the first into *one). */
static int results_where(struct cat_db *c, const char *where, const char *a1, const char *a2,
			 int limit, int (*fn)(const struct cat_result *r, void *ctx), void *ctx,
			 struct cat_result *one, struct dl_err *err)
{
	char sql[512];
	sqlite3_stmt *st;
	struct cat_result *r = one ? one : dl_calloc(1, sizeof *r);
	int n = 0, step;

	snprintf(sql, sizeof sql, "SELECT " RES_COLS " FROM results WHERE %s ORDER BY id DESC%s",
		 where, limit ? " LIMIT 1" : "");
	if (!(st = prepare(c, sql, err))) {
		if (!one)
			free(r);
		return DL_EIO;
	}
	if (a1)
		sqlite3_bind_text(st, 1, a1, -1, SQLITE_TRANSIENT);
	if (a2)
		sqlite3_bind_text(st, 2, a2, -1, SQLITE_TRANSIENT);
	while ((step = sqlite3_step(st)) == SQLITE_ROW) {
		result_from_row(st, r);
		if (read_inputs(c, r, err)) {
			n = DL_EIO;
			break;
		}
		n++;
		if (fn && fn(r, ctx))
			break;
	}
	if (n >= 0 && step != SQLITE_ROW && step != SQLITE_DONE)
		n = sql_fail(c, err, "cannot read the catalog");
	sqlite3_finalize(st);
	if (!one) {
		cat_result_release(r);
		free(r);
	}
	return n;
}

int cat_last_result(struct cat_db *c, const char *task, struct cat_result *r, struct dl_err *err)
{
	return results_where(c, "task=?1", task, NULL, 1, NULL, NULL, r, err);
}

int cat_result_by_key(struct cat_db *c, const char *key, const char *output, struct cat_result *r,
		      struct dl_err *err)
{
	return results_where(c, "key=?1 AND output=?2 AND exit_status=0", key, output, 1, NULL,
			     NULL, r, err);
}

int cat_list_results(struct cat_db *c, const char *task,
		     int (*fn)(const struct cat_result *r, void *ctx), void *ctx,
		     struct dl_err *err)
{
	return results_where(c, task ? "task=?1" : "1", task, NULL, 0, fn, ctx, NULL, err);
}

int cat_forget_results(struct cat_db *c, const char *task, struct dl_err *err)
{
	sqlite3_stmt *st = prepare(c, "DELETE FROM results WHERE ?1='*' OR task=?1", err);
	int n;

	if (!st)
		return DL_EIO;
	sqlite3_bind_text(st, 1, task, -1, SQLITE_TRANSIENT);
	n = sqlite3_step(st) == SQLITE_DONE ? sqlite3_changes(c->db)
					    : sql_fail(c, err, "cannot forget results");
	sqlite3_finalize(st);
	return n;
}
