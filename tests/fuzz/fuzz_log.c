/* fuzz_log: libFuzzer target for the monitor's alert log reader, through its
 * public API on a file holding the input (in /dev/shm): torn and corrupted
 * tails. No input may crash, leak or trip a sanitizer; a refused log
 * (TWB_EPARSE) is left byte for byte as it was; an accepted one is cut back
 * to whole records, takes one more, is compacted to all of them, and opens
 * again with exactly those records, in order, and nothing torn. */
#include "fuzz.h"

#include <fcntl.h>
#include <unistd.h>

#include "twmon_log.h"

static char g_path[128]; /* this process's log file */

static void remove_log(void)
{
  unlink(g_path);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
  (void)argc;
  (void)argv;
  const char *dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  snprintf(g_path, sizeof g_path, "%s/tiltwin-fuzz-log-%ld.jsonl", dir, (long)getpid());
  atexit(remove_log);
  return 0;
}

/* Replaces the file at path by the size bytes at data. */
static void put_file(const char *path, const uint8_t *data, size_t size)
{
  int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  FUZZ_CHECK(fd >= 0, "cannot create %s", path);
  FUZZ_CHECK(write(fd, data, size) == (ssize_t)size, "cannot write %s", path);
  close(fd);
}

/* 1 when the file at path holds exactly the size bytes at data. */
static int same_file(const char *path, const uint8_t *data, size_t size)
{
  char *buf = malloc(size + 1);
  int fd = open(path, O_RDONLY | O_CLOEXEC);
  FUZZ_CHECK(buf != NULL && fd >= 0, "cannot read %s", path);
  ssize_t n = read(fd, buf, size + 1);
  close(fd);
  int same = n == (ssize_t)size && memcmp(buf, data, size) == 0;
  free(buf);
  return same;
}

/* The records an open hands over, in order. */
typedef struct records {
  tiltwin_Alert *a;
  size_t n, cap;
} records;

static int keep_record(void *ud, const tiltwin_Alert *a)
{
  records *r = ud;
  if (r->n == r->cap) {
    size_t cap = r->cap ? 2 * r->cap : 16;
    tiltwin_Alert *more = realloc(r->a, cap * sizeof *more);
    if (more == NULL)
      return TWB_ENOMEM;
    r->a = more;
    r->cap = cap;
  }
  r->a[r->n++] = *a;
  return 0;
}

/* twmon_log_source_fn: hands over the records of src. */
static int give_records(void *src, twmon_log_record_fn fn, void *ud)
{
  const records *r = src;
  int rc = 0;
  for (size_t i = 0; rc == 0 && i < r->n; i++)
    rc = fn(ud, &r->a[i]);
  return rc;
}

/* The record appended after an accepted open: the next alert id. */
static tiltwin_Alert next_alert(uint64_t last_id)
{
  tiltwin_Alert a;
  memset(&a, 0, sizeof a);
  a.vehicle_id = 2;
  a.alert_id = last_id + 1;
  a.monitor_id = 1;
  a.kind = tiltwin_ALERT_TIP_WARNING;
  a.severity = tiltwin_SEV_WARNING;
  a.state = tiltwin_ALERT_RAISED;
  a.raise_t_ns = 1000000000;
  a.value = 0.25;
  a.threshold = 0.3;
  snprintf(a.reason, sizeof a.reason, "fuzz \"append\"\n");
  return a;
}

/* Opens the log, cut back and repaired, keeping its records in r. */
static int open_log(records *r, twmon_log_info *info, twmon_log **log, char *err, size_t errlen)
{
  r->n = 0;
  return twmon_log_open(g_path, keep_record, r, info, log, err, errlen);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  static records kept, again; /* buffers reused from input to input */
  twmon_log_info info;
  twmon_log *log = NULL;
  char err[512];
  put_file(g_path, data, size);
  int rc = open_log(&kept, &info, &log, err, sizeof err);
  if (rc == TWB_EPARSE) {
    FUZZ_CHECK(kept.n == 0, "records handed over from a refused log");
    FUZZ_CHECK(same_file(g_path, data, size), "a refused log was changed");
    return 0;
  }
  if (rc == TWB_ENOMEM)
    return 0;
  FUZZ_CHECK(rc == 0, "open: %s (%s)", twb_strerror(rc), err);
  FUZZ_CHECK(info.records == kept.n && info.torn_bytes <= size, "%zu records, %zu seen, %zu torn of %zu",
             info.records, kept.n, info.torn_bytes, size);
  tiltwin_Alert a = next_alert(info.last_id == UINT64_MAX ? 0 : info.last_id);
  rc = twmon_log_append(log, &a, err, sizeof err);
  FUZZ_CHECK(rc == 0, "append: %s", err);
  FUZZ_CHECK(keep_record(&kept, &a) == 0, "out of memory");
  rc = twmon_log_compact(log, give_records, &kept, err, sizeof err);
  twmon_log_close(log);
  FUZZ_CHECK(rc == 0, "compact: %s", err);
  rc = open_log(&again, &info, &log, err, sizeof err);
  FUZZ_CHECK(rc == 0, "reopen after a repair, an append and a compaction: %s (%s)", twb_strerror(rc), err);
  FUZZ_CHECK(again.n == kept.n && info.torn_bytes == 0, "reopen: %zu records (want %zu), %zu torn", again.n,
             kept.n, info.torn_bytes);
  for (size_t i = 0; i < kept.n; i++)
    FUZZ_CHECK(again.a[i].alert_id == kept.a[i].alert_id && again.a[i].state == kept.a[i].state,
               "record %zu: alert %llu, want %llu", i, (unsigned long long)again.a[i].alert_id,
               (unsigned long long)kept.a[i].alert_id);
  twmon_log_close(log);
  return 0;
}
