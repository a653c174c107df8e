/* fuzz_log: libFuzzer target for the monitor's alert log reader, through its
 * public API on a file holding the input (in /dev/shm): torn and corrupted
 * tails. No input may crash, leak or trip a sanitizer; a refused log
 * (TWB_EPARSE) is left byte for byte as it was; an accepted one is cut back
 * to whole records, takes one more, and opens again with exactly that one
 * more record and nothing torn. */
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

static int count_record(void *ud, const tiltwin_Alert *a)
{
  (void)a;
  ++*(size_t *)ud;
  return 0;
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

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  twmon_log_info info;
  twmon_log *log = NULL;
  size_t seen = 0;
  char err[512];
  put_file(g_path, data, size);
  int rc = twmon_log_open(g_path, count_record, &seen, &info, &log, err, sizeof err);
  if (rc == TWB_EPARSE) {
    FUZZ_CHECK(seen == 0, "records handed over from a refused log");
    FUZZ_CHECK(same_file(g_path, data, size), "a refused log was changed");
    return 0;
  }
  if (rc == TWB_ENOMEM)
    return 0;
  FUZZ_CHECK(rc == 0, "open: %s (%s)", twb_strerror(rc), err);
  FUZZ_CHECK(info.records == seen && info.torn_bytes <= size, "%zu records, %zu seen, %zu torn of %zu",
             info.records, seen, info.torn_bytes, size);
  size_t before = seen;
  uint64_t last = info.last_id == UINT64_MAX ? 0 : info.last_id;
  tiltwin_Alert a = next_alert(last);
  rc = twmon_log_append(log, &a, err, sizeof err);
  twmon_log_close(log);
  FUZZ_CHECK(rc == 0, "append: %s", err);
  seen = 0;
  rc = twmon_log_open(g_path, count_record, &seen, &info, &log, err, sizeof err);
  FUZZ_CHECK(rc == 0, "reopen after a repair and an append: %s (%s)", twb_strerror(rc), err);
  FUZZ_CHECK(seen == before + 1 && info.torn_bytes == 0 && info.last_id >= a.alert_id,
             "reopen: %zu records (want %zu), %zu torn, last id %llu", seen, before + 1, info.torn_bytes,
             (unsigned long long)info.last_id);
  twmon_log_close(log);
  return 0;
}
