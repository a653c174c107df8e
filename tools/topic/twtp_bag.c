/* twtp_bag: the recording, an SQLite file (docs/topic.md has the schema):
 * batched inserts in WAL mode while recording, checked opening and ordered
 * reading for info, export and play. Every SQLite error becomes TWB_EIO
 * (or TWB_EPARSE for a file that is no valid recording) here. */
#include <inttypes.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <sqlite3.h>

#include "twb_cli.h"
#include "twb_error.h"
#include "twtp.h"

#define APP_ID 0x54575450 /* "TWTP": PRAGMA application_id of every recording */

struct twtp_bag {
  sqlite3 *db;
  sqlite3_stmt *insert; /* NULL when opened for reading */
  bool in_txn;
  unsigned topics; /* bit set of tw_topic_id listed in table topics */
};

static const char SCHEMA[] =
  "PRAGMA application_id = 1415009360;" /* APP_ID */
  "PRAGMA user_version = 1;"            /* TWTP_FORMAT_VERSION */
  "CREATE TABLE metadata (key TEXT PRIMARY KEY, value TEXT NOT NULL);"
  "CREATE TABLE topics (name TEXT PRIMARY KEY, type TEXT NOT NULL, encoding TEXT NOT NULL);"
  "CREATE TABLE messages (id INTEGER PRIMARY KEY, topic TEXT NOT NULL REFERENCES topics (name),"
  " vehicle_id INTEGER NOT NULL, t_ns INTEGER NOT NULL, recv_ns INTEGER NOT NULL, src_ns INTEGER NOT NULL,"
  " data BLOB NOT NULL, kind INTEGER NOT NULL DEFAULT 0);";

_Static_assert(APP_ID == 1415009360, "SCHEMA spells APP_ID in decimal");
_Static_assert(TWTP_FORMAT_VERSION == 1, "SCHEMA spells the format version");

/* The SQLite error of db as the reason in err (NULL: not wanted); returns code. */
static int db_error(sqlite3 *db, const char *what, int code, char *err, size_t errlen)
{
  if (err != NULL)
    snprintf(err, errlen, "%s: %s", what, db != NULL ? sqlite3_errmsg(db) : "out of memory");
  return code;
}

static int exec(sqlite3 *db, const char *sql, char *err, size_t errlen)
{
  return sqlite3_exec(db, sql, NULL, NULL, NULL) == SQLITE_OK ? 0 : db_error(db, sql, TWB_EIO, err, errlen);
}

static int add_topics(twtp_bag *bag, unsigned mask, char *err, size_t errlen)
{
  sqlite3_stmt *st;
  int rc = 0;
  if (sqlite3_prepare_v2(bag->db, "INSERT INTO topics VALUES (?, ?, ?)", -1, &st, NULL) != SQLITE_OK)
    return db_error(bag->db, "topics", TWB_EIO, err, errlen);
  for (int i = 0; i < TW_TOPIC_COUNT && rc == 0; i++) {
    if (!(mask & 1u << i))
      continue;
    sqlite3_bind_text(st, 1, tw_topic_name((tw_topic_id)i), -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 2, tw_topic_descriptor((tw_topic_id)i)->m_typename, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 3, "cdr", -1, SQLITE_STATIC);
    if (sqlite3_step(st) != SQLITE_DONE)
      rc = db_error(bag->db, "topics", TWB_EIO, err, errlen);
    sqlite3_reset(st);
  }
  sqlite3_finalize(st);
  bag->topics = mask;
  return rc;
}

static int add_metadata(sqlite3 *db, char *err, size_t errlen)
{
  char sql[256];
  snprintf(sql, sizeof sql,
           "INSERT INTO metadata VALUES ('format_version', '%d'), ('writer', '" TWTP_PROG " %s'),"
           " ('created_ns', '%" PRId64 "')",
           TWTP_FORMAT_VERSION, twb_cli_version_string(), twtp_wall_ns());
  return exec(db, sql, err, errlen);
}

int twtp_bag_create(const char *path, unsigned mask, twtp_bag **out, char *err, size_t errlen)
{
  struct stat sb;
  twtp_bag *bag;
  int rc;
  if (stat(path, &sb) == 0) {
    snprintf(err, errlen, "%s exists (a recording is never overwritten)", path);
    return TWB_EINVAL;
  }
  if ((bag = calloc(1, sizeof *bag)) == NULL)
    return TWB_ENOMEM;
  if (sqlite3_open_v2(path, &bag->db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, NULL) != SQLITE_OK) {
    rc = db_error(bag->db, path, TWB_EIO, err, errlen);
    goto fail;
  }
  /* WAL with synchronous NORMAL: a commit survives the process's death
   * (SIGKILL) without an fsync per commit; a power cut may lose the last ones. */
  if ((rc = exec(bag->db, "PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL;", err, errlen)) != 0 ||
      (rc = exec(bag->db, SCHEMA, err, errlen)) != 0 || (rc = add_metadata(bag->db, err, errlen)) != 0 ||
      (rc = add_topics(bag, mask, err, errlen)) != 0)
    goto fail;
  if (sqlite3_prepare_v2(bag->db, "INSERT INTO messages (topic, vehicle_id, t_ns, recv_ns, src_ns, data, kind)"
                         " VALUES (?, ?, ?, ?, ?, ?, ?)", -1, &bag->insert, NULL) != SQLITE_OK) {
    rc = db_error(bag->db, "messages", TWB_EIO, err, errlen);
    goto fail;
  }
  *out = bag;
  return 0;
fail:
  sqlite3_close(bag->db);
  free(bag);
  return rc;
}

int twtp_bag_put(twtp_bag *bag, const twtp_msg *m)
{
  sqlite3_stmt *st = bag->insert;
  if (!bag->in_txn) {
    if (exec(bag->db, "BEGIN", NULL, 0) != 0)
      return TWB_EIO;
    bag->in_txn = true;
  }
  sqlite3_bind_text(st, 1, tw_topic_name(m->topic), -1, SQLITE_STATIC);
  sqlite3_bind_int64(st, 2, m->vehicle_id);
  sqlite3_bind_int64(st, 3, m->t_ns);
  sqlite3_bind_int64(st, 4, m->recv_ns);
  sqlite3_bind_int64(st, 5, m->src_ns);
  sqlite3_bind_blob(st, 6, m->data, (int)m->size, SQLITE_STATIC);
  sqlite3_bind_int(st, 7, (int)m->kind);
  int r = sqlite3_step(st);
  sqlite3_reset(st);
  return r == SQLITE_DONE ? 0 : TWB_EIO;
}

int twtp_bag_commit(twtp_bag *bag)
{
  if (!bag->in_txn)
    return 0;
  bag->in_txn = false;
  return exec(bag->db, "COMMIT", NULL, 0) == 0 ? 0 : TWB_EIO;
}

/* The single integer a pragma or query returns into *v. */
static int query_int(sqlite3 *db, const char *sql, int64_t *v)
{
  sqlite3_stmt *st;
  int rc = TWB_EPARSE;
  if (sqlite3_prepare_v2(db, sql, -1, &st, NULL) != SQLITE_OK)
    return TWB_EPARSE;
  if (sqlite3_step(st) == SQLITE_ROW) {
    *v = sqlite3_column_int64(st, 0);
    rc = 0;
  }
  sqlite3_finalize(st);
  return rc;
}

/* quick_check's verdict: 0 when "ok", else its first complaint in err. */
static int check_file(sqlite3 *db, const char *path, char *err, size_t errlen)
{
  sqlite3_stmt *st;
  int rc = TWB_EPARSE;
  if (sqlite3_prepare_v2(db, "PRAGMA quick_check(1)", -1, &st, NULL) != SQLITE_OK)
    return db_error(db, path, TWB_EPARSE, err, errlen);
  int r = sqlite3_step(st);
  const unsigned char *verdict = r == SQLITE_ROW ? sqlite3_column_text(st, 0) : NULL;
  if (verdict != NULL && strcmp((const char *)verdict, "ok") == 0)
    rc = 0;
  else if (verdict != NULL) {
    snprintf(err, errlen, "%s: damaged: %s", path, verdict);
    for (char *c = err; *c != '\0'; c++)
      *c = *c == '\n' ? ' ' : *c; /* one line */
  }
  else
    db_error(db, path, TWB_EPARSE, err, errlen);
  sqlite3_finalize(st);
  return rc;
}

/* The recording's topics (table topics) into bag->topics. */
static int read_topics(twtp_bag *bag, const char *path, char *err, size_t errlen)
{
  sqlite3_stmt *st;
  int r;
  if (sqlite3_prepare_v2(bag->db, "SELECT name FROM topics", -1, &st, NULL) != SQLITE_OK)
    return db_error(bag->db, path, TWB_EPARSE, err, errlen);
  while ((r = sqlite3_step(st)) == SQLITE_ROW) {
    tw_topic_id id;
    const char *name = (const char *)sqlite3_column_text(st, 0);
    if (name == NULL || twtp_topic_parse(name, &id) != 0) {
      snprintf(err, errlen, "%s: unknown topic '%s' in table topics", path, name ? name : "(null)");
      sqlite3_finalize(st);
      return TWB_EPARSE;
    }
    bag->topics |= 1u << id;
  }
  sqlite3_finalize(st);
  return r == SQLITE_DONE ? 0 : db_error(bag->db, path, TWB_EPARSE, err, errlen);
}

/* A recording of ours in a version we read, with our tables. */
static int check_recording(twtp_bag *bag, const char *path, char *err, size_t errlen)
{
  int64_t app = 0, version = 0;
  sqlite3_stmt *st;
  int rc;
  if ((rc = check_file(bag->db, path, err, errlen)) != 0)
    return rc;
  if (query_int(bag->db, "PRAGMA application_id", &app) != 0 || app != APP_ID) {
    snprintf(err, errlen, "%s is no tiltwin-topic recording (SQLite application id %" PRId64 ")", path, app);
    return TWB_EPARSE;
  }
  if (query_int(bag->db, "PRAGMA user_version", &version) != 0 || version < 1 || version > TWTP_FORMAT_VERSION) {
    snprintf(err, errlen, "%s has format version %" PRId64 "; this tiltwin-topic reads version %d", path,
             version, TWTP_FORMAT_VERSION);
    return TWB_EPARSE;
  }
  if (sqlite3_prepare_v2(bag->db, "SELECT topic, vehicle_id, t_ns, recv_ns, src_ns, data, kind FROM messages", -1, &st,
                         NULL) != SQLITE_OK) {
    snprintf(err, errlen, "%s: table messages lacks a column: %s", path, sqlite3_errmsg(bag->db));
    return TWB_EPARSE;
  }
  sqlite3_finalize(st);
  return read_topics(bag, path, err, errlen);
}

int twtp_bag_open(const char *path, twtp_bag **out, char *err, size_t errlen)
{
  struct stat sb;
  twtp_bag *bag;
  int rc;
  if (stat(path, &sb) != 0 || !S_ISREG(sb.st_mode)) {
    snprintf(err, errlen, "%s: no such recording", path);
    return TWB_EIO;
  }
  if ((bag = calloc(1, sizeof *bag)) == NULL)
    return TWB_ENOMEM;
  /* Read-write so that SQLite can recover a recorder's WAL after a crash;
   * nothing here writes. A read-only file is opened read-only. */
  int r = sqlite3_open_v2(path, &bag->db, SQLITE_OPEN_READWRITE, NULL);
  if (r == SQLITE_READONLY || r == SQLITE_CANTOPEN) {
    sqlite3_close(bag->db);
    r = sqlite3_open_v2(path, &bag->db, SQLITE_OPEN_READONLY, NULL);
  }
  if (r != SQLITE_OK) {
    rc = db_error(bag->db, path, TWB_EIO, err, errlen);
    goto fail;
  }
  if ((rc = check_recording(bag, path, err, errlen)) != 0)
    goto fail;
  *out = bag;
  return 0;
fail:
  sqlite3_close(bag->db);
  free(bag);
  return rc;
}

unsigned twtp_bag_topics(const twtp_bag *bag)
{
  return bag->topics;
}

/* One row of messages (topic, vehicle_id, t_ns, recv_ns, src_ns, data) into m. */
static int row_msg(sqlite3_stmt *st, twtp_msg *m, char *err, size_t errlen)
{
  const char *topic = (const char *)sqlite3_column_text(st, 0);
  int64_t vehicle = sqlite3_column_int64(st, 1);
  if (topic == NULL || twtp_topic_parse(topic, &m->topic) != 0 || vehicle < 0 || vehicle > UINT32_MAX) {
    snprintf(err, errlen, "message %lld: unknown topic or vehicle", (long long)sqlite3_column_int64(st, 6));
    return TWB_EPARSE;
  }
  m->vehicle_id = (uint32_t)vehicle;
  m->t_ns = sqlite3_column_int64(st, 2);
  m->recv_ns = sqlite3_column_int64(st, 3);
  m->src_ns = sqlite3_column_int64(st, 4);
  int64_t kind = sqlite3_column_int64(st, 7);
  if (kind < TWTP_SAMPLE || kind > TWTP_UNREGISTER) {
    snprintf(err, errlen, "message %lld: unknown kind %lld", (long long)sqlite3_column_int64(st, 6), (long long)kind);
    return TWB_EPARSE;
  }
  m->kind = (twtp_kind)kind;
  m->data = sqlite3_column_blob(st, 5);
  m->size = (size_t)sqlite3_column_bytes(st, 5);
  if (m->size > TWTP_MAX_DATA || (m->data == NULL && m->size > 0)) {
    snprintf(err, errlen, "message %lld: data of %zu bytes", (long long)sqlite3_column_int64(st, 6), m->size);
    return TWB_EPARSE;
  }
  return 0;
}

/* Every row of query (the columns of row_msg, then data_order_ns) through fn. */
static int each(twtp_bag *bag, const char *query, unsigned mask, twtp_msg_fn *fn, void *user, char *err,
                size_t errlen)
{
  sqlite3_stmt *st;
  int r, rc = 0;
  if (sqlite3_prepare_v2(bag->db, query, -1, &st, NULL) != SQLITE_OK)
    return db_error(bag->db, "messages", TWB_EPARSE, err, errlen);
  while (rc == 0 && (r = sqlite3_step(st)) == SQLITE_ROW) {
    twtp_msg m;
    m.data_order_ns = sqlite3_column_int64(st, 8);
    if ((rc = row_msg(st, &m, err, errlen)) == 0 && (mask & 1u << m.topic))
      rc = fn(user, &m);
  }
  if (rc == 0 && r != SQLITE_DONE)
    rc = db_error(bag->db, "messages", TWB_EPARSE, err, errlen);
  sqlite3_finalize(st);
  return rc;
}

int twtp_bag_each(twtp_bag *bag, unsigned mask, twtp_msg_fn *fn, void *user, char *err, size_t errlen)
{
  return each(bag, "SELECT topic, vehicle_id, t_ns, recv_ns, src_ns, data, id, kind, t_ns FROM messages ORDER BY id",
              mask, fn, user, err, errlen);
}

int twtp_bag_each_by_data_time(twtp_bag *bag, unsigned mask, twtp_msg_fn *fn, void *user, char *err,
                               size_t errlen)
{
  return each(bag,
              "SELECT topic, vehicle_id, t_ns, recv_ns, src_ns, data, id, kind, CASE WHEN kind = 0 THEN t_ns ELSE"
              " (SELECT p.t_ns + (messages.recv_ns - p.recv_ns) FROM messages p WHERE p.kind = 0 AND p.id < messages.id"
              " AND p.topic = messages.topic AND p.vehicle_id = messages.vehicle_id ORDER BY p.id DESC LIMIT 1)"
              " END AS o FROM messages ORDER BY o, id",
              mask, fn, user, err, errlen);
}

int twtp_bag_summary(twtp_bag *bag, twtp_row_fn *fn, void *user, char *err, size_t errlen)
{
  sqlite3_stmt *st;
  int r, rc = 0;
  if (sqlite3_prepare_v2(bag->db, "SELECT topic, vehicle_id, count(*), min(t_ns), max(t_ns), min(recv_ns),"
                         " max(recv_ns) FROM messages WHERE kind = 0 GROUP BY topic, vehicle_id ORDER BY topic, vehicle_id",
                         -1, &st, NULL) != SQLITE_OK)
    return db_error(bag->db, "messages", TWB_EPARSE, err, errlen);
  while (rc == 0 && (r = sqlite3_step(st)) == SQLITE_ROW) {
    const char *topic = (const char *)sqlite3_column_text(st, 0);
    twtp_bag_row row;
    if (topic == NULL || twtp_topic_parse(topic, &row.topic) != 0) {
      snprintf(err, errlen, "messages of unknown topic '%s'", topic ? topic : "(null)");
      rc = TWB_EPARSE;
      break;
    }
    row.vehicle_id = (uint32_t)sqlite3_column_int64(st, 1);
    row.count = sqlite3_column_int64(st, 2);
    row.t_first_ns = sqlite3_column_int64(st, 3);
    row.t_last_ns = sqlite3_column_int64(st, 4);
    row.recv_first_ns = sqlite3_column_int64(st, 5);
    row.recv_last_ns = sqlite3_column_int64(st, 6);
    fn(user, &row);
  }
  if (rc == 0 && r != SQLITE_DONE)
    rc = db_error(bag->db, "messages", TWB_EPARSE, err, errlen);
  sqlite3_finalize(st);
  return rc;
}

int twtp_bag_close(twtp_bag *bag)
{
  int rc = 0;
  if (bag == NULL)
    return 0;
  if (bag->insert != NULL) {
    rc = twtp_bag_commit(bag);
    sqlite3_finalize(bag->insert);
    /* Back to a rollback journal: the WAL is checkpointed into the file and
     * removed, so the recording is one file to copy. */
    if (exec(bag->db, "PRAGMA journal_mode = DELETE", NULL, 0) != 0)
      rc = TWB_EIO;
  }
  if (sqlite3_close(bag->db) != SQLITE_OK)
    rc = TWB_EIO;
  free(bag);
  return rc;
}
