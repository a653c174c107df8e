/* twmon_log: the monitor's crash-safe alert log, one JSON line per alert
 * event (raise or clear), appended and fsync'ed before the event counts. */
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
 * the file. */
int twmon_log_open(const char *path, twmon_log_record_fn fn, void *ud, twmon_log_info *info, twmon_log **out,
                   char *err, size_t errlen);

/* Appends `a` as one line with a single write, without syncing: the line is
 * durable only after the next twmon_log_sync (group commit: one fsync for all
 * the events of a processing pass). Returns 0, or TWB_EIO (the file is cut
 * back to its previous length) or TWB_EINVAL (does not encode), with a
 * one-line reason in err. */
int twmon_log_write(twmon_log *log, const tiltwin_Alert *a, char *err, size_t errlen);

/* fsyncs every line written so far. Returns 0 when they are on stable
 * storage, else TWB_EIO (reason in err); lines stay pending for a retry. */
int twmon_log_sync(twmon_log *log, char *err, size_t errlen);

/* twmon_log_write then twmon_log_sync: 0 only when `a` is on stable storage. */
int twmon_log_append(twmon_log *log, const tiltwin_Alert *a, char *err, size_t errlen);

/* Closes and unlocks; NULL is ignored. */
void twmon_log_close(twmon_log *log);

#endif
