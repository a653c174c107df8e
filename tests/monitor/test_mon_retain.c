/* Unit tests of the alerts the monitor keeps: twmon_retain's window by count
 * and by age and its event order, twmon_recorder's restore, publish, forget
 * and compaction bound, ids that continue when the newest alert has left the
 * window, and the options that set the window. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cmocka.h>

#include "mon_test.h"
#include "tw_tempdir.h"
#include "twmon_opts.h"
#include "twmon_recorder.h"

#define MAXREC 4096

typedef struct seen {
  uint64_t id[MAXREC];
  int state[MAXREC];
  int n;
} seen;

/* twmon_retain_fn: appends the record's id and state. */
static int note(void *ud, const tiltwin_Alert *a)
{
  seen *s = ud;
  if (s->n >= MAXREC)
    return TWB_ENOMEM;
  s->id[s->n] = a->alert_id;
  s->state[s->n++] = (int)a->state;
  return 0;
}

static tiltwin_Alert alert(uint64_t id, int state)
{
  tiltwin_Alert a;
  memset(&a, 0, sizeof a);
  a.alert_id = id;
  a.vehicle_id = (uint32_t)id;
  a.kind = tiltwin_ALERT_STALE_PLANT;
  a.severity = tiltwin_SEV_WARNING;
  a.state = (tiltwin_AlertState)state;
  a.raise_t_ns = 1000;
  a.clear_t_ns = state == tiltwin_ALERT_CLEARED ? 2000 : 0;
  snprintf(a.reason, sizeof a.reason, "alert %llu", (unsigned long long)id);
  return a;
}

static void add(twmon_retain *r, uint64_t id, int state, int64_t now_ns)
{
  tiltwin_Alert a = alert(id, state);
  assert_int_equal(twmon_retain_add(r, &a, now_ns), 0);
}

/* Asserts that s holds exactly the (id, state) pairs of want, in order. */
static void assert_seen(const seen *s, const uint64_t *ids, const int *states, int n)
{
  assert_int_equal(s->n, n);
  for (int i = 0; i < n; i++) {
    assert_int_equal(s->id[i], ids[i]);
    assert_int_equal(s->state[i], states[i]);
  }
}

enum { R = tiltwin_ALERT_RAISED, C = tiltwin_ALERT_CLEARED };

/* ------------------------------------------------------------ twmon_retain */

/* keep 2: clears in the order 2, 4, 1 push out 2 first (oldest clear, not lowest id). */
static void window_by_count(void **state)
{
  (void)state;
  twmon_retain *r = twmon_retain_create(2, INT64_MAX);
  seen gone = {.n = 0}, all = {.n = 0};
  for (uint64_t id = 1; id <= 4; id++)
    add(r, id, R, 0);
  add(r, 2, C, 0);
  add(r, 4, C, 0);
  assert_int_equal(twmon_retain_expire(r, 0, note, &gone), 0);
  add(r, 1, C, 0);
  assert_int_equal(twmon_retain_expire(r, 0, note, &gone), 1);
  assert_seen(&gone, (uint64_t[]){2}, (int[]){C}, 1);
  assert_int_equal(twmon_retain_active(r), 1);
  assert_int_equal(twmon_retain_cleared(r), 2);
  assert_int_equal(twmon_retain_records(r), 5);
  assert_int_equal(twmon_retain_each(r, note, &all), 0);
  assert_seen(&all, (uint64_t[]){1, 3, 4, 4, 1}, (int[]){R, R, R, C, C}, 5);
  twmon_retain_destroy(r);
}

/* keep_ns 10: an alert cleared at t leaves at t + 10, not before. */
static void window_by_age(void **state)
{
  (void)state;
  twmon_retain *r = twmon_retain_create(100, 10);
  seen gone = {.n = 0};
  add(r, 1, R, 0);
  add(r, 2, R, 0);
  add(r, 1, C, 100);
  add(r, 2, C, 105);
  assert_int_equal(twmon_retain_expire(r, 109, note, &gone), 0);
  assert_int_equal(twmon_retain_expire(r, 110, note, &gone), 1);
  assert_int_equal(twmon_retain_expire(r, 114, note, &gone), 0);
  assert_int_equal(twmon_retain_expire(r, 115, note, &gone), 1);
  assert_seen(&gone, (uint64_t[]){1, 2}, (int[]){C, C}, 2);
  assert_int_equal(twmon_retain_records(r), 0);
  twmon_retain_destroy(r);
}

/* A clear whose raise is not kept, a repeated record, a bad state, keep 0. */
static void odd_records(void **state)
{
  (void)state;
  twmon_retain *r = twmon_retain_create(0, INT64_MAX);
  seen all = {.n = 0};
  add(r, 7, C, 0); /* e.g. the record a compaction keeps for the largest id */
  add(r, 8, R, 0);
  tiltwin_Alert again = alert(8, R);
  snprintf(again.reason, sizeof again.reason, "replaced");
  assert_int_equal(twmon_retain_add(r, &again, 0), 0);
  tiltwin_Alert bad = alert(9, 2);
  assert_int_equal(twmon_retain_add(r, &bad, 0), TWB_EINVAL);
  assert_int_equal(twmon_retain_records(r), 2);
  assert_int_equal(twmon_retain_expire(r, 0, NULL, NULL), 1); /* keep 0: no cleared one stays */
  assert_int_equal(twmon_retain_each(r, note, &all), 0);
  assert_seen(&all, (uint64_t[]){8}, (int[]){R}, 1);
  twmon_retain_destroy(r);
}

/* 20000 alerts through a window of 100, cleared out of order: the kept set
 * matches a plain reference at every step (the hash survives growth and
 * deletions). */
static void many_alerts_against_reference(void **state)
{
  (void)state;
  enum { N = 20000, KEEP = 100 };
  static int where[N + 1]; /* 0 unknown or gone, 1 active, 2 cleared in the window */
  static uint64_t order[N];  /* the clears, oldest first */
  size_t nclear = 0, oldest = 0, in_window = 0, active = 0;
  twmon_retain *r = twmon_retain_create(KEEP, INT64_MAX);
  memset(where, 0, sizeof where);
  uint64_t next = 1;
  srand(7);
  for (int step = 0; step < 3 * N; step++) {
    uint64_t id = 1 + (uint64_t)rand() % (next > 1 ? next - 1 : 1);
    if (next <= N && (rand() % 2 == 0 || active == 0)) {
      add(r, next, R, 0);
      where[next++] = 1;
      active++;
    } else if (id < next && where[id] == 1) {
      add(r, id, C, 0);
      where[id] = 2;
      order[nclear++] = id;
      active--;
      in_window++;
    }
    size_t dropped = twmon_retain_expire(r, 0, NULL, NULL);
    size_t want = in_window > KEEP ? in_window - KEEP : 0;
    assert_int_equal(dropped, want);
    for (; want > 0; want--, in_window--)
      where[order[oldest++]] = 0;
    assert_int_equal(twmon_retain_active(r), active);
    assert_int_equal(twmon_retain_cleared(r), in_window);
    assert_int_equal(twmon_retain_records(r), active + 2 * in_window);
  }
  assert_true(nclear > N / 2);
  twmon_retain_destroy(r);
}

/* ------------------------------------------------------------ twmon_recorder */

static twmon_config config(uint32_t keep, uint32_t slack)
{
  twmon_config c = twmon_config_default();
  c.alert_keep = keep;
  c.log_slack = slack;
  return c;
}

static twmon_recorder *open_rec(const char *path, const twmon_config *c, seen *restored, twmon_log_info *info)
{
  char err[256];
  twmon_recorder *r = NULL;
  int crc = 0;
  if (restored != NULL)
    restored->n = 0;
  if (twmon_recorder_open(path, c, restored ? note : NULL, restored, 0, info, &crc, &r, err, sizeof err) != 0)
    fail_msg("%s", err);
  assert_true(crc >= 0);
  return r;
}

/* Writes and commits one event; the sink sees what is published and forgotten. */
static void event(twmon_recorder *r, uint64_t id, int state, const twmon_recorder_sink *sink)
{
  char err[256];
  tiltwin_Alert a = alert(id, state);
  assert_int_equal(twmon_recorder_write(r, &a, err, sizeof err), 0);
  assert_int_equal(twmon_recorder_pending(r), 1);
  assert_int_equal(twmon_recorder_commit(r, 0, sink, err, sizeof err), 0);
  assert_int_equal(twmon_recorder_pending(r), 0);
}

/* Published in order once durable; what leaves the window is forgotten;
 * reopened, the core gets every record and the kept set is the window. */
static void publish_forget_restore(void **state)
{
  (void)state;
  char path[256];
  seen pub = {.n = 0}, gone = {.n = 0}, restored, kept = {.n = 0};
  twmon_config c = config(2, 1000000);
  twmon_log_info info;
  tw_temp_path("twmon_retain_", "alerts.jsonl", path, sizeof path);
  twmon_recorder *r = open_rec(path, &c, NULL, NULL);
  twmon_recorder_sink pub_sink = {note, NULL, &pub}, gone_sink = {NULL, note, &gone};
  event(r, 1, R, &pub_sink);
  event(r, 2, R, &pub_sink);
  event(r, 3, R, &pub_sink);
  event(r, 1, C, &gone_sink);
  event(r, 3, C, &gone_sink);
  event(r, 4, R, &gone_sink);
  event(r, 4, C, &gone_sink);
  assert_seen(&pub, (uint64_t[]){1, 2, 3}, (int[]){R, R, R}, 3);
  assert_seen(&gone, (uint64_t[]){1}, (int[]){C}, 1);
  twmon_recorder_close(r);
  r = open_rec(path, &c, &restored, &info);
  assert_int_equal(restored.n, 7);
  assert_int_equal(info.last_id, 4);
  assert_int_equal(twmon_recorder_each(r, note, &kept), 0);
  assert_seen(&kept, (uint64_t[]){2, 3, 3, 4, 4}, (int[]){R, R, C, R, C}, 5);
  twmon_recorder_close(r);
  c.alert_keep = 1; /* a smaller window at restart applies at once */
  r = open_rec(path, &c, &restored, NULL);
  kept.n = 0;
  assert_int_equal(twmon_recorder_each(r, note, &kept), 0);
  assert_seen(&kept, (uint64_t[]){2, 4, 4}, (int[]){R, R, C}, 3);
  twmon_recorder_close(r);
  tw_temp_remove(path);
}

/* keep 0 and slack 0: every cleared alert leaves at once and the log is
 * compacted to the active ones, plus the last record of the newest alert,
 * so that ids continue after a restart. */
static void ids_continue_after_compaction(void **state)
{
  (void)state;
  char path[256], err[256];
  seen restored;
  twmon_config c = config(0, 0);
  twmon_log_info info;
  twmon_recorder_stats st;
  tw_temp_path("twmon_retain_", "alerts.jsonl", path, sizeof path);
  twmon_recorder *r = open_rec(path, &c, NULL, NULL);
  event(r, 1, R, NULL);
  for (uint64_t id = 2; id <= 6; id++) {
    event(r, id, R, NULL);
    event(r, id, C, NULL);
    assert_true(twmon_recorder_compact(r, err, sizeof err) >= 0);
  }
  twmon_recorder_get_stats(r, &st);
  assert_true(st.compactions >= 1);
  assert_int_equal(st.active, 1);
  assert_int_equal(st.cleared, 0);
  assert_int_equal(st.forgotten, 5);
  assert_int_equal(st.kept, 2); /* alert 1's raise, alert 6's clear */
  twmon_recorder_close(r);
  r = open_rec(path, &c, &restored, &info);
  assert_int_equal(info.last_id, 6);
  assert_true(restored.n <= 4);
  assert_int_equal(restored.id[0] == 6 || restored.id[restored.n - 1] == 6, 1);
  twmon_recorder_get_stats(r, &st);
  assert_int_equal(st.active, 1);
  twmon_recorder_close(r);
  tw_temp_remove(path);
}

/* Raising and clearing 1500 alerts with a window of 20 and slack 50: the
 * log never holds more than the kept records plus max(slack, kept) plus
 * the pass's events, and its byte count is the file's. */
static void log_stays_bounded(void **state)
{
  (void)state;
  char path[256], err[256];
  twmon_config c = config(20, 50);
  twmon_recorder_stats st;
  struct stat fs;
  tw_temp_path("twmon_retain_", "alerts.jsonl", path, sizeof path);
  twmon_recorder *r = open_rec(path, &c, NULL, NULL);
  size_t most = 0;
  for (uint64_t id = 1; id <= 1500; id++) {
    event(r, id, R, NULL);
    if (id > 5) /* five stay active */
      event(r, id - 5, C, NULL);
    assert_true(twmon_recorder_compact(r, err, sizeof err) >= 0);
    twmon_recorder_get_stats(r, &st);
    size_t bound = st.kept + (st.kept > c.log_slack ? st.kept : c.log_slack) + 1;
    assert_true(st.log_records <= bound);
    assert_true(st.kept <= 5 + 2 * 20 + 1);
    most = st.log_records > most ? st.log_records : most;
  }
  assert_true(most > 50); /* it did grow to the slack before compacting */
  assert_true(st.compactions > 25);
  assert_int_equal(stat(path, &fs), 0);
  assert_int_equal((uint64_t)fs.st_size, st.log_bytes);
  twmon_recorder_close(r);
  tw_temp_remove(path);
}

/* ------------------------------------------------------------ options */

static void window_options(void **state)
{
  (void)state;
  twmon_opts o;
  char err[256];
  char *good[] = {"m", "--alert-keep", "5", "--alert-keep-age", "2.5", "--log-slack", "0"};
  assert_int_equal(twmon_opts_parse(&o, 7, good, err, sizeof err), 0);
  assert_int_equal(o.cfg.alert_keep, 5);
  assert_double_equal(o.cfg.alert_keep_age, 2.5, 0.0);
  assert_int_equal(o.cfg.log_slack, 0);
  char *dflt[] = {"m"};
  assert_int_equal(twmon_opts_parse(&o, 1, dflt, err, sizeof err), 0);
  assert_int_equal(o.cfg.alert_keep, 1000);
  assert_double_equal(o.cfg.alert_keep_age, 3600.0, 0.0);
  assert_int_equal(o.cfg.log_slack, 4096);
  char *bad[][3] = {{"m", "--alert-keep", "1.5"},      {"m", "--alert-keep", "-1"},
                    {"m", "--alert-keep", "1000001"},  {"m", "--alert-keep-age", "-1"},
                    {"m", "--alert-keep-age", "nan"},  {"m", "--log-slack", "x"}};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    assert_int_equal(twmon_opts_parse(&o, 3, bad[i], err, sizeof err), TWB_EINVAL);
    assert_non_null(strstr(err, bad[i][1]));
  }
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(window_by_count),         cmocka_unit_test(window_by_age),
    cmocka_unit_test(odd_records),             cmocka_unit_test(many_alerts_against_reference),
    cmocka_unit_test(publish_forget_restore),  cmocka_unit_test(ids_continue_after_compaction),
    cmocka_unit_test(log_stays_bounded),       cmocka_unit_test(window_options),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
