/* Crash safety of the alert log's compaction: a child process compacts a log
 * through twmon_recorder and is SIGKILLed at each step of it (the log's step
 * hook); on restart every active alert is there, ids continue, no record is
 * duplicated or made up, the kept set is whole, the temporary file is gone,
 * and the next compaction works. */
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include "mon_test.h"
#include "tw_tempdir.h"
#include "twmon_recorder.h"

#define KEEP 5      /* cleared alerts kept */
#define SLACK 50    /* compaction beyond this many lines more than the kept set */
#define ACTIVE 4    /* alerts 1..4 stay raised */
#define CYCLED 30   /* alerts 5..34 raised and cleared before the child runs */
#define LAST_ID 36  /* the child raises and clears 35, raises 36 */
#define MAXREC 128

typedef struct records {
  uint64_t id[MAXREC];
  int state[MAXREC];
  int n;
} records;

static int collect(void *ud, const tiltwin_Alert *a)
{
  records *r = ud;
  if (r->n >= MAXREC)
    return TWB_ENOMEM;
  r->id[r->n] = a->alert_id;
  r->state[r->n++] = (int)a->state;
  return 0;
}

static twmon_config config(void)
{
  twmon_config c = twmon_config_default();
  c.alert_keep = KEEP;
  c.log_slack = SLACK;
  return c;
}

/* Writes and commits one event; 0 or -1. */
static int event(twmon_recorder *r, uint64_t id, int state)
{
  tiltwin_Alert a;
  memset(&a, 0, sizeof a);
  a.alert_id = id;
  a.vehicle_id = (uint32_t)id;
  a.kind = tiltwin_ALERT_TIP_WARNING;
  a.state = (tiltwin_AlertState)state;
  snprintf(a.reason, sizeof a.reason, "alert %llu", (unsigned long long)id);
  return twmon_recorder_write(r, &a, NULL, 0) == 0 && twmon_recorder_commit(r, 0, NULL, NULL, 0) == 0 ? 0 : -1;
}

/* The log before the crash: ACTIVE raised alerts, CYCLED raised and cleared
 * ones; just short of a compaction. */
static void prepare(const char *path)
{
  twmon_config c = config();
  twmon_recorder *r = NULL;
  char err[256];
  assert_int_equal(twmon_recorder_open(path, &c, NULL, NULL, 0, NULL, NULL, &r, err, sizeof err), 0);
  for (uint64_t id = 1; id <= ACTIVE; id++)
    assert_int_equal(event(r, id, tiltwin_ALERT_RAISED), 0);
  for (uint64_t id = ACTIVE + 1; id <= ACTIVE + CYCLED; id++) {
    assert_int_equal(event(r, id, tiltwin_ALERT_RAISED), 0);
    assert_int_equal(event(r, id, tiltwin_ALERT_CLEARED), 0);
  }
  twmon_recorder_stats st;
  twmon_recorder_get_stats(r, &st);
  assert_int_equal(st.compactions, 0);
  twmon_recorder_close(r);
}

static void die_at(void *ud, twmon_log_step step)
{
  if (step == *(const twmon_log_step *)ud)
    raise(SIGKILL);
}

/* The child: one more cycled alert and one more active one, then the
 * compaction that is now due, killed at `step` (TWMON_LOG_STEP_COUNT: never).
 * Exit status 0 when it completed, 2 when something failed before. */
static void child(const char *path, twmon_log_step step)
{
  twmon_config c = config();
  twmon_recorder *r = NULL;
  if (twmon_recorder_open(path, &c, NULL, NULL, 0, NULL, NULL, &r, NULL, 0) != 0)
    _exit(2);
  twmon_log_set_step_hook(twmon_recorder_log(r), die_at, &step);
  if (event(r, 35, tiltwin_ALERT_RAISED) != 0 || event(r, 35, tiltwin_ALERT_CLEARED) != 0 ||
      event(r, 36, tiltwin_ALERT_RAISED) != 0 || twmon_recorder_compact(r, NULL, 0) != 1)
    _exit(2);
  twmon_recorder_close(r);
  _exit(0);
}

static int count(const records *r, uint64_t id, int state)
{
  int n = 0;
  for (int i = 0; i < r->n; i++)
    n += r->id[i] == id && r->state[i] == state;
  return n;
}

/* What a restart must find in the log at path, whatever it holds: the active
 * alerts, the last id, no record twice, none that never happened, the whole
 * kept set. Returns the number of records. */
static int check_log(const char *path)
{
  char err[256], temp[300];
  records got = {.n = 0};
  twmon_log *log;
  twmon_log_info info;
  struct stat st;
  if (twmon_log_open(path, collect, &got, &info, &log, err, sizeof err) != 0)
    fail_msg("%s", err);
  twmon_log_close(log);
  snprintf(temp, sizeof temp, "%s.compact", path);
  assert_int_not_equal(stat(temp, &st), 0);
  assert_int_equal(info.last_id, LAST_ID);
  assert_int_equal(info.torn_bytes, 0);
  for (int i = 0; i < got.n; i++) {
    assert_int_equal(count(&got, got.id[i], got.state[i]), 1);
    assert_true(got.id[i] >= 1 && got.id[i] <= LAST_ID);
    assert_true(got.state[i] == tiltwin_ALERT_RAISED || got.id[i] > ACTIVE);
    assert_false(got.id[i] == LAST_ID && got.state[i] == tiltwin_ALERT_CLEARED);
  }
  for (uint64_t id = 1; id <= LAST_ID; id++) {
    int active = id <= ACTIVE || id == LAST_ID, windowed = id > 35 - KEEP && id <= 35;
    if (active) /* raised and never cleared: restored as active */
      assert_int_equal(count(&got, id, tiltwin_ALERT_RAISED), 1);
    if (windowed)
      assert_int_equal(count(&got, id, tiltwin_ALERT_RAISED) + count(&got, id, tiltwin_ALERT_CLEARED), 2);
  }
  return got.n;
}

static void crash_at(twmon_log_step step)
{
  char path[256], err[256];
  tw_temp_path("twmon_crash_", "alerts.jsonl", path, sizeof path);
  prepare(path);
  fflush(NULL);
  pid_t pid = fork();
  assert_true(pid >= 0);
  if (pid == 0)
    child(path, step);
  int status = 0;
  assert_int_equal(waitpid(pid, &status, 0), pid);
  if (step == TWMON_LOG_STEP_COUNT)
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  else
    assert_true(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  int all = 2 * CYCLED + ACTIVE + 3, kept = ACTIVE + 1 + 2 * KEEP;
  int n = check_log(path);
  /* Before the rename the old log is whole; from the rename on the new one. */
  assert_int_equal(n, step >= TWMON_LOG_STEP_RENAMED ? kept : all);
  /* The restarted monitor compacts what is still due, and nothing is lost. */
  twmon_config c = config();
  twmon_recorder *r = NULL;
  records restored = {.n = 0};
  int crc = 0;
  assert_int_equal(twmon_recorder_open(path, &c, collect, &restored, 0, NULL, &crc, &r, err, sizeof err), 0);
  assert_int_equal(crc, n == all ? 1 : 0);
  assert_int_equal(restored.n, n);
  twmon_recorder_close(r);
  assert_int_equal(check_log(path), kept);
  tw_temp_remove(path);
}

static void crash_after_created(void **state)
{
  (void)state;
  crash_at(TWMON_LOG_STEP_CREATED);
}

static void crash_mid_write(void **state)
{
  (void)state;
  crash_at(TWMON_LOG_STEP_PARTIAL);
}

static void crash_before_sync(void **state)
{
  (void)state;
  crash_at(TWMON_LOG_STEP_WRITTEN);
}

static void crash_before_rename(void **state)
{
  (void)state;
  crash_at(TWMON_LOG_STEP_SYNCED);
}

static void crash_before_dir_sync(void **state)
{
  (void)state;
  crash_at(TWMON_LOG_STEP_RENAMED);
}

static void crash_after_dir_sync(void **state)
{
  (void)state;
  crash_at(TWMON_LOG_STEP_DONE);
}

static void no_crash(void **state)
{
  (void)state;
  crash_at(TWMON_LOG_STEP_COUNT);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(crash_after_created),   cmocka_unit_test(crash_mid_write),
    cmocka_unit_test(crash_before_sync),     cmocka_unit_test(crash_before_rename),
    cmocka_unit_test(crash_before_dir_sync), cmocka_unit_test(crash_after_dir_sync),
    cmocka_unit_test(no_crash),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
