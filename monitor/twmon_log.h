/* twmon_log: the monitor's crash-safe alert log, one JSON line per alert
 * event (raise or clear), appended and fsync'ed before the event counts, and
 * rewritten atomically to the records that must be kept (compaction). */
#ifndef TWMON_LOG_H
#define TWMON_LOG_H

#include <stddef.h>
#include <stdint.h>

#include "twmon_alert.h"

typedef struct twmon_log twmon_log; /* opaque: an open, locked log file */

/* Called once per record found in the log at open, in file order; a non-zero
 * return aborts the open with that code. */
typedef int (*twmon_log_record_fn)(void *ud, const tiltwin_Alert *a);

typedef struct twmon_log_info {
  size_t records;     /* records read at open */
  uint64_t last_id;   /* largest alert_id among them, 0 when none */
  size_t torn_bytes;  /* bytes of an unfinished last line cut off at open */
  int created;        /* 1 when the file did not exist */
} twmon_log_info;

/* Opens (creating it when missing) and exclusively locks the log at path,
 * checks every line, then hands every record to fn (may be NULL) in file
 * order, cuts off a torn tail (an unparseable final segment without a
 * newline: a crash mid-append) and fsyncs the cut. Returns 0 and the log in
 * *out (caller closes it), or TWB_EIO, TWB_EBUSY (another monitor holds
 * it), TWB_EPARSE (a complete line that is no record: damage, or not an
 * alert log; the file is left untouched and fn never called; err names the
 * line), fn's own error, or TWB_ENOMEM; err gets a one-line reason naming
 * the file. A temporary file left by a compaction that a crash interrupted
 * is deleted (the log under its own name is whole either way). */
int twmon_log_open(const char *path, twmon_log_record_fn fn, void *ud, twmon_log_info *info, twmon_log **out,
                   char *err, size_t errlen);

/* Appends `a` as one line with a single write, without syncing: the line is
 * durable only after the next twmon_log_sync (group commit: one fsync for all
 * the events of a processing pass). Returns 0, or TWB_EIO (the file is cut
 * back to its previous length) or TWB_EINVAL (does not encode), with a
 * one-line reason in err. */
int twmon_log_write(twmon_log *log, const tiltwin_Alert *a, char *err, size_t errlen);

/* fsyncs every line written so far (and the directory, while a compaction's
 * rename is not yet durable). Returns 0 when they are on stable storage,
 * else TWB_EIO (reason in err); lines stay pending for a retry. */
int twmon_log_sync(twmon_log *log, char *err, size_t errlen);

/* twmon_log_write then twmon_log_sync: 0 only when `a` is on stable storage. */
int twmon_log_append(twmon_log *log, const tiltwin_Alert *a, char *err, size_t errlen);

/* Records in the file now, and its size in bytes. */
size_t twmon_log_records(const twmon_log *log);
uint64_t twmon_log_bytes(const twmon_log *log);

/* Hands records to fn one by one (the records a compaction keeps); returns
 * 0, or fn's first non-zero result. */
typedef int (*twmon_log_source_fn)(void *src, twmon_log_record_fn fn, void *ud);

/* Rewrites the log to the records source(src, ...) hands over, in that order,
 * atomically: they go into a temporary file beside it (path + ".compact"),
 * locked like the log, which is fsync'ed and renamed over the log, then the
 * directory is fsync'ed; appends continue in the new file. A crash at any
 * point leaves the old log or the new one under the log's name, never a mix
 * (twmon_log_open deletes a left-over temporary file). Call it with every
 * written line synced. Returns 0; or, with a reason in err, TWB_EIO,
 * TWB_EINVAL (a record does not encode), TWB_ENOMEM or source's own error
 * before the rename: the log is unchanged and stays in use; or TWB_EIO after
 * it (the directory did not sync): the new log is in use and twmon_log_sync
 * syncs the directory until that works. */
int twmon_log_compact(twmon_log *log, twmon_log_source_fn source, void *src, char *err, size_t errlen);

/* The steps of a compaction, for tests that crash it on purpose. */
typedef enum twmon_log_step {
  TWMON_LOG_STEP_CREATED, /* the temporary file exists, empty */
  TWMON_LOG_STEP_PARTIAL, /* its first record is written, the others not */
  TWMON_LOG_STEP_WRITTEN, /* every record written, not synced */
  TWMON_LOG_STEP_SYNCED,  /* the temporary file fsync'ed */
  TWMON_LOG_STEP_RENAMED, /* renamed over the log, the directory not synced, the old file still open */
  TWMON_LOG_STEP_DONE,    /* the directory fsync'ed; appends go to the new file */
  TWMON_LOG_STEP_COUNT
} twmon_log_step;

/* Test hook: fn(ud, step) runs after each step of every compaction (NULL: none). */
typedef void (*twmon_log_step_fn)(void *ud, twmon_log_step step);
void twmon_log_set_step_hook(twmon_log *log, twmon_log_step_fn fn, void *ud);

/* Closes and unlocks; NULL is ignored. */
void twmon_log_close(twmon_log *log);

#endif
