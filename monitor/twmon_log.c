/* twmon_log: append-only JSON-lines alert log with fsync, torn-tail recovery
 * and atomic compaction (temporary file, fsync, rename, directory fsync). */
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

#define TEMP_SUFFIX ".compact"

struct twmon_log {
  int fd;
  off_t size;       /* bytes of complete records */
  size_t records;   /* records in the file */
  int unsynced;     /* lines written since the last fsync */
  int dir_unsynced; /* a compaction's rename not yet made durable */
  twmon_log_step_fn hook;
  void *hook_ud;
  char path[4096];
  char temp[4096 + sizeof TEMP_SUFFIX];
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
  log->records = c->info->records;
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

/* Opens and locks the file at path (*created set when it is new). It must
 * still be the file under that name once locked: a compaction of the holder
 * renames a new file over the name and then drops the lock of the old one,
 * which is no log any more. Returns the fd, or -1 with *rc set. */
static int open_locked(const char *path, int *created, int *rc, char *err, size_t errlen)
{
  for (int attempt = 0; attempt < 3; attempt++) {
    struct stat by_fd, by_name;
    int fd = open_file(path, created);
    if (fd < 0) {
      *rc = io_fail(err, errlen, path, "cannot open");
      return -1;
    }
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
      *rc = errno == EWOULDBLOCK ? TWB_EBUSY : TWB_EIO;
      io_fail(err, errlen, path, "cannot lock (another monitor uses this log?)");
      close(fd);
      return -1;
    }
    if (fstat(fd, &by_fd) == 0 && stat(path, &by_name) == 0 && by_fd.st_dev == by_name.st_dev &&
        by_fd.st_ino == by_name.st_ino)
      return fd;
    close(fd);
  }
  *rc = TWB_EBUSY;
  if (err != NULL)
    snprintf(err, errlen, "%s: replaced while being locked (another monitor compacts this log?)", path);
  return -1;
}

/* Deletes the temporary file of a compaction that a crash interrupted: the
 * log under its own name is whole either way. 0 or TWB_EIO. */
static int remove_stale_temp(twmon_log *log, char *err, size_t errlen)
{
  if (unlink(log->temp) == 0 || errno == ENOENT)
    return 0;
  return io_fail(err, errlen, log->temp, "cannot delete this left-over of an interrupted compaction");
}

int twmon_log_open(const char *path, twmon_log_record_fn fn, void *ud, twmon_log_info *info, twmon_log **out,
                   char *err, size_t errlen)
{
  twmon_log_info dummy;
  load_ctx c = {path, fn, ud, info ? info : &dummy, err, errlen};
  int rc = 0;
  memset(c.info, 0, sizeof *c.info);
  twmon_log *log = calloc(1, sizeof *log);
  if (log == NULL)
    return TWB_ENOMEM;
  snprintf(log->path, sizeof log->path, "%s", path);
  snprintf(log->temp, sizeof log->temp, "%s" TEMP_SUFFIX, log->path);
  if ((log->fd = open_locked(path, &c.info->created, &rc, err, errlen)) < 0)
    goto free_log;
  if (c.info->created && sync_dir(path) != 0) {
    rc = io_fail(err, errlen, path, "cannot sync its directory");
    goto close_fd;
  }
  if ((rc = remove_stale_temp(log, err, errlen)) != 0 || (rc = load(log, &c)) != 0)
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

/* Encodes `a` as one line and writes it to fd with a single write. Returns
 * the bytes written, TWB_EINVAL (does not encode) or TWB_EIO (errno set; a
 * part of the line may be in the file). */
static int write_line(int fd, const tiltwin_Alert *a)
{
  char line[LINE_MAX_BYTES];
  int n = twmon_alert_to_json(a, line, sizeof line - 1);
  if (n < 0)
    return TWB_EINVAL;
  line[n++] = '\n';
  return write_all(fd, line, (size_t)n) == 0 ? n : TWB_EIO;
}

static int encode_fail(const twmon_log *log, const tiltwin_Alert *a, char *err, size_t errlen)
{
  if (err != NULL)
    snprintf(err, errlen, "%s: alert %llu does not encode", log->path, (unsigned long long)a->alert_id);
  return TWB_EINVAL;
}

int twmon_log_write(twmon_log *log, const tiltwin_Alert *a, char *err, size_t errlen)
{
  int n = write_line(log->fd, a);
  if (n == TWB_EINVAL)
    return encode_fail(log, a, err, errlen);
  if (n < 0) {
    int rc = io_fail(err, errlen, log->path, "cannot append");
    if (ftruncate(log->fd, log->size) != 0) /* no partial line left behind */
      rc = io_fail(err, errlen, log->path, "cannot append, nor cut back a partial line");
    return rc;
  }
  log->size += n;
  log->records++;
  log->unsynced = 1;
  return 0;
}

int twmon_log_sync(twmon_log *log, char *err, size_t errlen)
{
  if (log->unsynced && fsync(log->fd) != 0)
    return io_fail(err, errlen, log->path, "cannot sync");
  log->unsynced = 0;
  if (log->dir_unsynced && sync_dir(log->path) != 0)
    return io_fail(err, errlen, log->path, "cannot sync its directory after a compaction");
  log->dir_unsynced = 0;
  return 0;
}

int twmon_log_append(twmon_log *log, const tiltwin_Alert *a, char *err, size_t errlen)
{
  int rc = twmon_log_write(log, a, err, errlen);
  return rc != 0 ? rc : twmon_log_sync(log, err, errlen);
}

size_t twmon_log_records(const twmon_log *log)
{
  return log->records;
}

uint64_t twmon_log_bytes(const twmon_log *log)
{
  return (uint64_t)log->size;
}

void twmon_log_set_step_hook(twmon_log *log, twmon_log_step_fn fn, void *ud)
{
  log->hook = fn;
  log->hook_ud = ud;
}

/* ------------------------------------------------------------ compaction */

typedef struct temp_file {
  twmon_log *log;
  int fd;
  off_t size;
  size_t records;
  char *err;
  size_t errlen;
} temp_file;

static void step(const twmon_log *log, twmon_log_step s)
{
  if (log->hook != NULL)
    log->hook(log->hook_ud, s);
}

/* twmon_log_record_fn: one kept record into the temporary file. */
static int put_record(void *ud, const tiltwin_Alert *a)
{
  temp_file *t = ud;
  int n = write_line(t->fd, a);
  if (n == TWB_EINVAL)
    return encode_fail(t->log, a, t->err, t->errlen);
  if (n < 0)
    return io_fail(t->err, t->errlen, t->log->temp, "cannot write");
  t->size += n;
  if (t->records++ == 0)
    step(t->log, TWMON_LOG_STEP_PARTIAL);
  return 0;
}

/* Creates, locks and fills the temporary file and makes it durable; it is
 * not yet the log. Returns 0, or an error with t->fd closed (or never opened). */
static int fill_temp(temp_file *t, twmon_log_source_fn source, void *src)
{
  twmon_log *log = t->log;
  int rc;
  t->fd = open(log->temp, O_RDWR | O_APPEND | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (t->fd < 0)
    return io_fail(t->err, t->errlen, log->temp, "cannot create");
  if (flock(t->fd, LOCK_EX | LOCK_NB) != 0) {
    rc = io_fail(t->err, t->errlen, log->temp, "cannot lock");
    goto close_fd;
  }
  step(log, TWMON_LOG_STEP_CREATED);
  if ((rc = source(src, put_record, t)) != 0) {
    if (t->err != NULL && rc != TWB_EIO && rc != TWB_EINVAL)
      snprintf(t->err, t->errlen, "%s: kept records: %s", log->path, twb_strerror(rc));
    goto close_fd;
  }
  step(log, TWMON_LOG_STEP_WRITTEN);
  if (fsync(t->fd) != 0) {
    rc = io_fail(t->err, t->errlen, log->temp, "cannot sync");
    goto close_fd;
  }
  step(log, TWMON_LOG_STEP_SYNCED);
  return 0;
close_fd:
  close(t->fd);
  return rc;
}

int twmon_log_compact(twmon_log *log, twmon_log_source_fn source, void *src, char *err, size_t errlen)
{
  temp_file t = {log, -1, 0, 0, err, errlen};
  int rc = fill_temp(&t, source, src);
  if (rc == 0 && rename(log->temp, log->path) != 0) {
    rc = io_fail(err, errlen, log->temp, "cannot rename over the log");
    close(t.fd);
  }
  if (rc != 0) {
    (void)unlink(log->temp); /* the log is untouched; at worst the next open deletes it */
    return rc;
  }
  step(log, TWMON_LOG_STEP_RENAMED);
  close(log->fd); /* the old file, now nameless: its lock goes with it */
  log->fd = t.fd;
  log->size = t.size;
  log->records = t.records;
  log->unsynced = 0;
  log->dir_unsynced = 1;
  if (sync_dir(log->path) != 0)
    return io_fail(err, errlen, log->path, "compacted, but cannot sync its directory (retried at the next sync)");
  log->dir_unsynced = 0;
  step(log, TWMON_LOG_STEP_DONE);
  return 0;
}

void twmon_log_close(twmon_log *log)
{
  if (log == NULL)
    return;
  (void)fsync(log->fd);
  if (log->dir_unsynced)
    (void)sync_dir(log->path);
  close(log->fd); /* releases the flock */
  free(log);
}
