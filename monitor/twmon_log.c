/* twmon_log: append-only JSON-lines alert log with fsync and torn-tail recovery. */
#include "twmon_log.h"

#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#define LINE_MAX_BYTES 2048

struct twmon_log {
  int fd;
  off_t size;   /* bytes of complete records */
  int unsynced; /* lines written since the last fsync */
  char path[4096];
};

typedef struct load_ctx {
  const char *path;
  twmon_log_record_fn fn;
  void *ud;
  twmon_log_info *info;
  char *err;
  size_t errlen;
} load_ctx;

static int io_fail(char *err, size_t errlen, const char *path, const char *what)
{
  if (err != NULL)
    snprintf(err, errlen, "%s: %s: %s", path, what, strerror(errno));
  return TWB_EIO;
}

/* fsync of the directory holding path, so a new file's name is durable too:
 * 0, or TWB_EIO (errno set). */
static int sync_dir(const char *path)
{
  char copy[4096];
  snprintf(copy, sizeof copy, "%s", path);
  int dfd = open(dirname(copy), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0)
    return TWB_EIO;
  int rc = fsync(dfd) == 0 ? 0 : TWB_EIO;
  close(dfd);
  return rc;
}

/* Opens path read-write-append, creating it when missing (*created set). */
static int open_file(const char *path, int *created)
{
  int fd = open(path, O_RDWR | O_APPEND | O_CLOEXEC);
  *created = 0;
  if (fd >= 0 || errno != ENOENT)
    return fd;
  fd = open(path, O_RDWR | O_APPEND | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd >= 0)
    *created = 1;
  return fd;
}

/* Whole file into a NUL-terminated buffer (caller frees). */
static char *read_all(int fd, off_t *len)
{
  struct stat st;
  if (fstat(fd, &st) != 0)
    return NULL;
  char *buf = malloc((size_t)st.st_size + 1);
  if (buf == NULL)
    return NULL;
  off_t got = 0;
  while (got < st.st_size) {
    ssize_t n = pread(fd, buf + got, (size_t)(st.st_size - got), got);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0) {
      free(buf);
      return NULL;
    }
    got += n;
  }
  buf[got] = '\0';
  *len = got;
  return buf;
}

static int blank(const char *p, size_t n)
{
  for (size_t i = 0; i < n; i++)
    if (p[i] != ' ' && p[i] != '\t' && p[i] != '\r')
      return 0;
  return 1;
}

/* Parses buf line by line. Every complete line (ended by a newline) must be
 * a record or blank: anything else is damage, not a crash, and the file is
 * refused untouched. Only the final segment without a newline may be torn
 * (a crash mid-append, or zeros where the data never reached the disk);
 * *good_end is the offset after the last good record. With deliver set, each
 * record goes to the callback (run it only once the whole file checked out). */
static int parse_records(load_ctx *c, const char *buf, off_t len, int deliver, off_t *good_end, int *needs_newline)
{
  off_t pos = 0;
  long lineno = 0;
  *good_end = 0;
  *needs_newline = 0;
  while (pos < len) {
    const char *nl = memchr(buf + pos, '\n', (size_t)(len - pos));
    size_t n = nl ? (size_t)(nl - (buf + pos)) : (size_t)(len - pos);
    tiltwin_Alert a;
    char why[160];
    int rc;
    lineno++;
    if (!blank(buf + pos, n)) {
      if (twmon_alert_from_json(buf + pos, n, &a, why, sizeof why) != 0) {
        if (nl == NULL)
          return 0; /* torn tail: *good_end stays before it */
        if (c->err != NULL)
          snprintf(c->err, c->errlen, "%s: line %ld: %s (damaged, or not an alert log; left untouched)", c->path,
                   lineno, why);
        return TWB_EPARSE;
      }
      if ((rc = deliver && c->fn ? c->fn(c->ud, &a) : 0) != 0) {
        if (c->err != NULL)
          snprintf(c->err, c->errlen, "%s: line %ld: record rejected (%s)", c->path, lineno, twb_strerror(rc));
        return rc;
      }
      if (deliver) {
        c->info->records++;
        if (a.alert_id > c->info->last_id)
          c->info->last_id = a.alert_id;
      }
      *needs_newline = (nl == NULL);
    }
    pos += (off_t)n + (nl ? 1 : 0);
    *good_end = pos;
  }
  return 0;
}

/* Reads the records and repairs the tail: cut a torn line, end the last line. */
static int load(twmon_log *log, load_ctx *c)
{
  off_t len = 0, good_end = 0;
  int needs_newline = 0;
  char *buf = read_all(log->fd, &len);
  if (buf == NULL)
    return io_fail(c->err, c->errlen, c->path, "cannot read");
  int rc = parse_records(c, buf, len, 0, &good_end, &needs_newline);
  if (rc == 0)
    rc = parse_records(c, buf, len, 1, &good_end, &needs_newline);
  free(buf);
  if (rc != 0)
    return rc;
  c->info->torn_bytes = (size_t)(len - good_end);
  if (good_end < len && ftruncate(log->fd, good_end) != 0)
    return io_fail(c->err, c->errlen, c->path, "cannot cut the torn last line");
  log->size = good_end;
  if (needs_newline) {
    if (write(log->fd, "\n", 1) != 1)
      return io_fail(c->err, c->errlen, c->path, "cannot end the last line");
    log->size++;
  }
  if ((good_end < len || needs_newline) && fsync(log->fd) != 0)
    return io_fail(c->err, c->errlen, c->path, "cannot sync");
  return 0;
}

int twmon_log_open(const char *path, twmon_log_record_fn fn, void *ud, twmon_log_info *info, twmon_log **out,
                   char *err, size_t errlen)
{
  twmon_log_info dummy;
  load_ctx c = {path, fn, ud, info ? info : &dummy, err, errlen};
  int rc;
  memset(c.info, 0, sizeof *c.info);
  twmon_log *log = calloc(1, sizeof *log);
  if (log == NULL)
    return TWB_ENOMEM;
  snprintf(log->path, sizeof log->path, "%s", path);
  if ((log->fd = open_file(path, &c.info->created)) < 0) {
    rc = io_fail(err, errlen, path, "cannot open");
    goto free_log;
  }
  if (flock(log->fd, LOCK_EX | LOCK_NB) != 0) {
    rc = errno == EWOULDBLOCK ? TWB_EBUSY : TWB_EIO;
    io_fail(err, errlen, path, "cannot lock (another monitor uses this log?)");
    goto close_fd;
  }
  if (c.info->created && sync_dir(path) != 0) {
    rc = io_fail(err, errlen, path, "cannot sync its directory");
    goto close_fd;
  }
  if ((rc = load(log, &c)) != 0)
    goto close_fd;
  *out = log;
  return 0;
close_fd:
  close(log->fd);
free_log:
  free(log);
  return rc;
}

/* write() until done: 0, or TWB_EIO (errno set). */
static int write_all(int fd, const char *p, size_t n)
{
  while (n > 0) {
    ssize_t w = write(fd, p, n);
    if (w < 0 && errno == EINTR)
      continue;
    if (w <= 0)
      return TWB_EIO;
    p += w;
    n -= (size_t)w;
  }
  return 0;
}

int twmon_log_write(twmon_log *log, const tiltwin_Alert *a, char *err, size_t errlen)
{
  char line[LINE_MAX_BYTES];
  int n = twmon_alert_to_json(a, line, sizeof line - 1);
  if (n < 0) {
    if (err != NULL)
      snprintf(err, errlen, "%s: alert %llu does not encode", log->path, (unsigned long long)a->alert_id);
    return TWB_EINVAL;
  }
  line[n++] = '\n';
  if (write_all(log->fd, line, (size_t)n) != 0) {
    int rc = io_fail(err, errlen, log->path, "cannot append");
    if (ftruncate(log->fd, log->size) != 0) /* no partial line left behind */
      rc = io_fail(err, errlen, log->path, "cannot append, nor cut back a partial line");
    return rc;
  }
  log->size += n;
  log->unsynced = 1;
  return 0;
}

int twmon_log_sync(twmon_log *log, char *err, size_t errlen)
{
  if (!log->unsynced)
    return 0;
  if (fsync(log->fd) != 0)
    return io_fail(err, errlen, log->path, "cannot sync");
  log->unsynced = 0;
  return 0;
}

int twmon_log_append(twmon_log *log, const tiltwin_Alert *a, char *err, size_t errlen)
{
  int rc = twmon_log_write(log, a, err, errlen);
  return rc != 0 ? rc : twmon_log_sync(log, err, errlen);
}

void twmon_log_close(twmon_log *log)
{
  if (log == NULL)
    return;
  (void)fsync(log->fd);
  close(log->fd); /* releases the flock */
  free(log);
}
