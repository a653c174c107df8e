/* Unit tests of twmon_log and twmon_alert: JSON round trip, append/reload,
 * id continuation, torn last line, damaged file, lock, compaction. */
#include <fcntl.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "mon_test.h"
#include "tw_tempdir.h"
#include "twmon_log.h"

#define MAXREC 16

typedef struct loaded {
  tiltwin_Alert rec[MAXREC];
  int n;
} loaded;

static int collect(void *ud, const tiltwin_Alert *a)
{
  loaded *l = ud;
  if (l->n >= MAXREC)
    return TWB_ENOMEM;
  l->rec[l->n++] = *a;
  return 0;
}

/* Opens the log at path (its records replayed into l, from l->rec[0], unless
 * l is NULL) and closes it again; the open must succeed. Returns what the
 * open found. */
static twmon_log_info open_close(const char *path, loaded *l)
{
  char err[256];
  twmon_log *log;
  twmon_log_info info;
  if (l != NULL)
    l->n = 0;
  int rc = twmon_log_open(path, l != NULL ? collect : NULL, l, &info, &log, err, sizeof err);
  if (rc != 0)
    fail_msg("%s", err);
  twmon_log_close(log);
  return info;
}

static tiltwin_Alert alert(uint64_t id, int kind, int state)
{
  tiltwin_Alert a;
  memset(&a, 0, sizeof a);
  a.vehicle_id = 4000000000u;
  a.alert_id = id;
  a.monitor_id = 3;
  a.kind = (tiltwin_AlertKind)kind;
  a.severity = tiltwin_SEV_CRITICAL;
  a.state = (tiltwin_AlertState)state;
  a.raise_t_ns = 1234567890123LL;
  a.clear_t_ns = state == tiltwin_ALERT_CLEARED ? 1234567990123LL : 0;
  a.value = 0.1 * (double)id;
  a.threshold = -2.5e4;
  snprintf(a.reason, sizeof a.reason, "reason \"%llu\"\twith escapes\\", (unsigned long long)id);
  return a;
}

static void assert_same(const tiltwin_Alert *a, const tiltwin_Alert *b)
{
  assert_int_equal(a->vehicle_id, b->vehicle_id);
  assert_int_equal(a->alert_id, b->alert_id);
  assert_int_equal(a->monitor_id, b->monitor_id);
  assert_int_equal(a->kind, b->kind);
  assert_int_equal(a->severity, b->severity);
  assert_int_equal(a->state, b->state);
  assert_int_equal(a->raise_t_ns, b->raise_t_ns);
  assert_int_equal(a->clear_t_ns, b->clear_t_ns);
  assert_double_equal(a->value, b->value, 0.0);
  assert_double_equal(a->threshold, b->threshold, 0.0);
  assert_string_equal(a->reason, b->reason);
}

static void write_raw(const char *path, const char *bytes, size_t n)
{
  int fd = open(path, O_WRONLY | O_APPEND);
  assert_true(fd >= 0);
  assert_int_equal(write(fd, bytes, n), (ssize_t)n);
  close(fd);
}

static off_t size_of(const char *path)
{
  struct stat st;
  assert_int_equal(stat(path, &st), 0);
  return st.st_size;
}

static void json_round_trip(void **state)
{
  (void)state;
  char buf[1024], err[160];
  tiltwin_Alert a = alert(77, tiltwin_ALERT_STALE_TWIN, tiltwin_ALERT_CLEARED), b;
  int n = twmon_alert_to_json(&a, buf, sizeof buf);
  assert_true(n > 0 && (size_t)n == strlen(buf));
  assert_null(strchr(buf, '\n'));
  assert_non_null(strstr(buf, "\"kind\":\"STALE_TWIN\""));
  assert_int_equal(twmon_alert_from_json(buf, (size_t)n, &b, err, sizeof err), 0);
  assert_same(&a, &b);
  a.value = NAN; /* no NaN in JSON: written as null, read back as NaN */
  n = twmon_alert_to_json(&a, buf, sizeof buf);
  assert_int_equal(twmon_alert_from_json(buf, (size_t)n, &b, err, sizeof err), 0);
  assert_true(isnan(b.value));
  assert_int_equal(twmon_alert_to_json(&a, buf, 10), TWB_EINVAL);
}

static void json_errors_name_the_field(void **state)
{
  (void)state;
  char err[160];
  tiltwin_Alert b;
  const char *no_kind = "{\"alert_id\":1,\"vehicle_id\":1,\"monitor_id\":1,\"severity\":\"INFO\",\"state\":\"RAISED\","
                        "\"raise_t_ns\":0,\"clear_t_ns\":0,\"value\":0,\"threshold\":0,\"reason\":\"\"}";
  assert_int_equal(twmon_alert_from_json(no_kind, strlen(no_kind), &b, err, sizeof err), TWB_EPARSE);
  assert_non_null(strstr(err, "kind"));
  const char *bad_id = "{\"alert_id\":1.5}";
  assert_int_equal(twmon_alert_from_json(bad_id, strlen(bad_id), &b, err, sizeof err), TWB_EPARSE);
  assert_non_null(strstr(err, "alert_id"));
  const char *torn = "{\"alert_id\":1,\"vehi";
  assert_int_equal(twmon_alert_from_json(torn, strlen(torn), &b, err, sizeof err), TWB_EPARSE);
  const char *trailing = "{}x";
  assert_int_equal(twmon_alert_from_json(trailing, strlen(trailing), &b, err, sizeof err), TWB_EPARSE);
}

/* Appends, closes, reopens: every record back in order, ids continue. */
static void append_and_reload(void **state)
{
  (void)state;
  char path[256], err[256];
  twmon_log *log;
  twmon_log_info info;
  loaded l = {.n = 0};
  tw_temp_path("twmon_log_", "alerts.jsonl", path, sizeof path);
  assert_int_equal(twmon_log_open(path, collect, &l, &info, &log, err, sizeof err), 0);
  assert_int_equal(info.created, 1);
  assert_int_equal(info.records, 0);
  tiltwin_Alert in[3] = {alert(1, tiltwin_ALERT_TIP_WARNING, tiltwin_ALERT_RAISED),
                         alert(2, tiltwin_ALERT_TIP_IMMINENT, tiltwin_ALERT_RAISED),
                         alert(1, tiltwin_ALERT_TIP_WARNING, tiltwin_ALERT_CLEARED)};
  assert_int_equal(twmon_log_append(log, &in[0], err, sizeof err), 0);
  assert_int_equal(twmon_log_write(log, &in[1], err, sizeof err), 0); /* group commit: two writes, one sync */
  assert_int_equal(twmon_log_write(log, &in[2], err, sizeof err), 0);
  assert_int_equal(twmon_log_sync(log, err, sizeof err), 0);
  assert_int_equal(twmon_log_sync(log, err, sizeof err), 0); /* nothing pending: no-op */
  twmon_log_close(log);
  info = open_close(path, &l);
  assert_int_equal(info.created, 0);
  assert_int_equal(info.records, 3);
  assert_int_equal(info.last_id, 2);
  assert_int_equal(info.torn_bytes, 0);
  assert_int_equal(l.n, 3);
  for (int i = 0; i < 3; i++)
    assert_same(&in[i], &l.rec[i]);
  tw_temp_remove(path);
}

/* A crash mid-append leaves part of a line: cut at open, earlier records kept. */
static void torn_last_line(void **state)
{
  (void)state;
  char path[256], err[256];
  twmon_log *log;
  twmon_log_info info;
  loaded l = {.n = 0};
  tw_temp_path("twmon_log_", "alerts.jsonl", path, sizeof path);
  assert_int_equal(twmon_log_open(path, NULL, NULL, &info, &log, err, sizeof err), 0);
  tiltwin_Alert a1 = alert(1, tiltwin_ALERT_DIVERGENCE, tiltwin_ALERT_RAISED);
  tiltwin_Alert a2 = alert(2, tiltwin_ALERT_STALE_PLANT, tiltwin_ALERT_RAISED);
  assert_int_equal(twmon_log_append(log, &a1, err, sizeof err), 0);
  assert_int_equal(twmon_log_append(log, &a2, err, sizeof err), 0);
  twmon_log_close(log);
  off_t good = size_of(path);
  const char torn[] = "{\"alert_id\":3,\"vehicle_id\":40";
  write_raw(path, torn, sizeof torn - 1);
  assert_int_equal(twmon_log_open(path, collect, &l, &info, &log, err, sizeof err), 0);
  assert_int_equal(info.records, 2);
  assert_int_equal(info.torn_bytes, sizeof torn - 1);
  assert_int_equal(info.last_id, 2);
  assert_int_equal(size_of(path), good);
  tiltwin_Alert a3 = alert(3, tiltwin_ALERT_STALE_PLANT, tiltwin_ALERT_CLEARED);
  assert_int_equal(twmon_log_append(log, &a3, err, sizeof err), 0);
  twmon_log_close(log);
  info = open_close(path, &l);
  assert_int_equal(info.records, 3);
  assert_int_equal(info.torn_bytes, 0);
  assert_same(&l.rec[2], &a3);
  tw_temp_remove(path);
}

/* Zeros after the last line (size grown, data lost) are a torn tail too;
 * a complete last record without its newline is kept and ended. */
static void zero_tail_and_missing_newline(void **state)
{
  (void)state;
  char path[256], line[1024];
  twmon_log_info info;
  tw_temp_path("twmon_log_", "alerts.jsonl", path, sizeof path);
  (void)open_close(path, NULL);
  tiltwin_Alert a = alert(5, tiltwin_ALERT_TIP_IMMINENT, tiltwin_ALERT_RAISED);
  int n = twmon_alert_to_json(&a, line, sizeof line);
  write_raw(path, line, (size_t)n);
  info = open_close(path, NULL);
  assert_int_equal(info.records, 1);
  assert_int_equal(info.torn_bytes, 0);
  assert_int_equal(size_of(path), n + 1);
  const char zeros[64] = {0};
  write_raw(path, zeros, sizeof zeros);
  info = open_close(path, NULL);
  assert_int_equal(info.records, 1);
  assert_int_equal(info.torn_bytes, sizeof zeros);
  assert_int_equal(info.last_id, 5);
  tw_temp_remove(path);
}

/* A bad line with good records after it is damage, not a crash: refused. */
static void damaged_middle_line(void **state)
{
  (void)state;
  char path[256], err[256], line[1024];
  twmon_log *log;
  twmon_log_info info;
  tw_temp_path("twmon_log_", "alerts.jsonl", path, sizeof path);
  assert_int_equal(twmon_log_open(path, NULL, NULL, &info, &log, err, sizeof err), 0);
  tiltwin_Alert a = alert(1, tiltwin_ALERT_TIP_WARNING, tiltwin_ALERT_RAISED);
  assert_int_equal(twmon_log_append(log, &a, err, sizeof err), 0);
  twmon_log_close(log);
  write_raw(path, "garbage\n", 8);
  a.alert_id = 2;
  int n = twmon_alert_to_json(&a, line, sizeof line - 1);
  line[n++] = '\n';
  write_raw(path, line, (size_t)n);
  off_t before = size_of(path);
  loaded l = {.n = 0};
  assert_int_equal(twmon_log_open(path, collect, &l, &info, &log, err, sizeof err), TWB_EPARSE);
  assert_non_null(strstr(err, path));
  assert_non_null(strstr(err, "line 2"));
  assert_int_equal(l.n, 0); /* nothing restored from a refused file */
  assert_int_equal(size_of(path), before);
  tw_temp_remove(path);
}

/* A file that is not an alert log (complete lines that are no records) is
 * refused and left untouched, even when its last line is the bad one. */
static void foreign_file_untouched(void **state)
{
  (void)state;
  char path[256], err[256];
  twmon_log *log;
  tw_temp_path("twmon_log_", "alerts.jsonl", path, sizeof path);
  int fd = open(path, O_WRONLY | O_CREAT | O_EXCL, 0644);
  assert_true(fd >= 0);
  close(fd);
  write_raw(path, "junk\n{\"alert_id\":1}\n", 21);
  assert_int_equal(twmon_log_open(path, NULL, NULL, NULL, &log, err, sizeof err), TWB_EPARSE);
  assert_non_null(strstr(err, "line 1"));
  assert_int_equal(size_of(path), 21);
  tw_temp_remove(path);
}

static void second_monitor_is_refused(void **state)
{
  (void)state;
  char path[256], err[256];
  twmon_log *log, *other = NULL;
  tw_temp_path("twmon_log_", "alerts.jsonl", path, sizeof path);
  assert_int_equal(twmon_log_open(path, NULL, NULL, NULL, &log, err, sizeof err), 0);
  assert_int_equal(twmon_log_open(path, NULL, NULL, NULL, &other, err, sizeof err), TWB_EBUSY);
  assert_null(other);
  twmon_log_close(log);
  assert_int_equal(twmon_log_open(path, NULL, NULL, NULL, &other, err, sizeof err), 0);
  twmon_log_close(other);
  assert_int_equal(twmon_log_open("/nonexistent-dir/x.jsonl", NULL, NULL, NULL, &other, err, sizeof err),
                   TWB_EIO);
  assert_non_null(strstr(err, "/nonexistent-dir/x.jsonl"));
  tw_temp_remove(path);
}

/* ------------------------------------------------------------ compaction */

typedef struct array_src {
  const tiltwin_Alert *rec;
  int n;
  int fail_after; /* records handed over before TWB_ENOMEM; -1: never */
} array_src;

/* twmon_log_source_fn over an array. */
static int from_array(void *src, twmon_log_record_fn fn, void *ud)
{
  const array_src *s = src;
  for (int i = 0; i < s->n; i++) {
    if (i == s->fail_after)
      return TWB_ENOMEM;
    int rc = fn(ud, &s->rec[i]);
    if (rc != 0)
      return rc;
  }
  return 0;
}

static int exists(const char *path)
{
  struct stat st;
  return stat(path, &st) == 0;
}

/* Ten records compacted to three: the file holds exactly those, in the given
 * order; appends go on into the new file; the lock stays held. */
static void compact_to_given_records(void **state)
{
  (void)state;
  char path[256], temp[300], err[256];
  twmon_log *log, *other = NULL;
  tiltwin_Alert all[10];
  loaded l = {.n = 0};
  tw_temp_path("twmon_log_", "alerts.jsonl", path, sizeof path);
  snprintf(temp, sizeof temp, "%s.compact", path);
  assert_int_equal(twmon_log_open(path, NULL, NULL, NULL, &log, err, sizeof err), 0);
  for (int i = 0; i < 10; i++) {
    all[i] = alert((uint64_t)(i / 2 + 1), tiltwin_ALERT_DIVERGENCE, i % 2);
    assert_int_equal(twmon_log_write(log, &all[i], err, sizeof err), 0);
  }
  assert_int_equal(twmon_log_sync(log, err, sizeof err), 0);
  assert_int_equal(twmon_log_records(log), 10);
  tiltwin_Alert keep[3] = {all[8], all[4], all[5]};
  array_src src = {keep, 3, -1};
  assert_int_equal(twmon_log_compact(log, from_array, &src, err, sizeof err), 0);
  assert_int_equal(twmon_log_records(log), 3);
  assert_int_equal((off_t)twmon_log_bytes(log), size_of(path));
  assert_false(exists(temp));
  assert_int_equal(twmon_log_open(path, NULL, NULL, NULL, &other, err, sizeof err), TWB_EBUSY);
  assert_int_equal(twmon_log_append(log, &all[9], err, sizeof err), 0);
  twmon_log_close(log);
  twmon_log_info info = open_close(path, &l);
  assert_int_equal(info.records, 4);
  assert_int_equal(info.last_id, 5);
  assert_same(&l.rec[0], &keep[0]);
  assert_same(&l.rec[1], &keep[1]);
  assert_same(&l.rec[2], &keep[2]);
  assert_same(&l.rec[3], &all[9]);
  tw_temp_remove(path);
}

/* A compaction whose records cannot all be had leaves the log as it was,
 * still in use, and no temporary file. */
static void failed_compaction_changes_nothing(void **state)
{
  (void)state;
  char path[256], temp[300], err[256];
  twmon_log *log;
  tiltwin_Alert a[4];
  loaded l = {.n = 0};
  tw_temp_path("twmon_log_", "alerts.jsonl", path, sizeof path);
  snprintf(temp, sizeof temp, "%s.compact", path);
  assert_int_equal(twmon_log_open(path, NULL, NULL, NULL, &log, err, sizeof err), 0);
  for (int i = 0; i < 4; i++) {
    a[i] = alert((uint64_t)i + 1, tiltwin_ALERT_STALE_TWIN, tiltwin_ALERT_RAISED);
    assert_int_equal(twmon_log_append(log, &a[i], err, sizeof err), 0);
  }
  off_t before = size_of(path);
  array_src src = {a, 4, 2};
  assert_int_equal(twmon_log_compact(log, from_array, &src, err, sizeof err), TWB_ENOMEM);
  assert_non_null(strstr(err, path));
  assert_false(exists(temp));
  assert_int_equal(size_of(path), before);
  assert_int_equal(twmon_log_records(log), 4);
  assert_int_equal(twmon_log_append(log, &a[0], err, sizeof err), 0); /* appends go on */
  twmon_log_close(log);
  (void)open_close(path, &l);
  assert_int_equal(l.n, 5);
  tw_temp_remove(path);
}

typedef struct probe {
  const char *path;
  int refused; /* steps at which a second open was refused as busy */
} probe;

/* twmon_log_step_fn: a second monitor tries the log at every step. */
static void try_open(void *ud, twmon_log_step step)
{
  probe *p = ud;
  twmon_log *other = NULL;
  char err[256];
  (void)step;
  if (twmon_log_open(p->path, NULL, NULL, NULL, &other, err, sizeof err) == TWB_EBUSY)
    p->refused++;
  twmon_log_close(other);
}

/* The lock holds through every step of a compaction: the temporary file is
 * locked before it gets the log's name. */
static void locked_while_compacting(void **state)
{
  (void)state;
  char path[256], err[256];
  twmon_log *log;
  tw_temp_path("twmon_log_", "alerts.jsonl", path, sizeof path);
  assert_int_equal(twmon_log_open(path, NULL, NULL, NULL, &log, err, sizeof err), 0);
  tiltwin_Alert a[2] = {alert(1, tiltwin_ALERT_TIP_WARNING, tiltwin_ALERT_RAISED),
                        alert(2, tiltwin_ALERT_TIP_WARNING, tiltwin_ALERT_RAISED)};
  for (int i = 0; i < 2; i++)
    assert_int_equal(twmon_log_append(log, &a[i], err, sizeof err), 0);
  probe p = {path, 0};
  twmon_log_set_step_hook(log, try_open, &p);
  array_src src = {a, 2, -1};
  assert_int_equal(twmon_log_compact(log, from_array, &src, err, sizeof err), 0);
  assert_int_equal(p.refused, TWMON_LOG_STEP_COUNT);
  twmon_log_close(log);
  tw_temp_remove(path);
}

/* A temporary file left by a compaction a crash interrupted is deleted at
 * open; the log itself is read as it is. */
static void stale_temp_deleted_at_open(void **state)
{
  (void)state;
  char path[256], temp[300], err[256];
  twmon_log *log;
  tw_temp_path("twmon_log_", "alerts.jsonl", path, sizeof path);
  snprintf(temp, sizeof temp, "%s.compact", path);
  assert_int_equal(twmon_log_open(path, NULL, NULL, NULL, &log, err, sizeof err), 0);
  tiltwin_Alert a = alert(3, tiltwin_ALERT_TIP_WARNING, tiltwin_ALERT_RAISED);
  assert_int_equal(twmon_log_append(log, &a, err, sizeof err), 0);
  twmon_log_close(log);
  int fd = open(temp, O_WRONLY | O_CREAT | O_EXCL, 0644);
  assert_true(fd >= 0);
  close(fd);
  write_raw(temp, "{\"alert_id\":9", 13);
  twmon_log_info info = open_close(path, NULL);
  assert_int_equal(info.records, 1);
  assert_int_equal(info.last_id, 3);
  assert_false(exists(temp));
  tw_temp_remove(path);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(json_round_trip),    cmocka_unit_test(json_errors_name_the_field),
    cmocka_unit_test(append_and_reload),  cmocka_unit_test(torn_last_line),
    cmocka_unit_test(zero_tail_and_missing_newline), cmocka_unit_test(damaged_middle_line),
    cmocka_unit_test(foreign_file_untouched), cmocka_unit_test(second_monitor_is_refused),
    cmocka_unit_test(compact_to_given_records), cmocka_unit_test(failed_compaction_changes_nothing),
    cmocka_unit_test(stale_temp_deleted_at_open), cmocka_unit_test(locked_while_compacting),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
