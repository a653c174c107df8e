/* twmon_recorder: the monitor's record of its alerts, between the core and
 * the outside. Every event goes into the log (twmon_log, one fsync per
 * processing pass); once durable it joins the kept set (twmon_retain: every
 * active alert, the window of cleared ones) and is handed on to be published;
 * cleared alerts leaving the window are handed on to be taken off the topic;
 * the log is compacted to the kept set when it has outgrown it. No DDS. */
#ifndef TWMON_RECORDER_H
#define TWMON_RECORDER_H

#include <stddef.h>
#include <stdint.h>

#include "twmon_core.h"
#include "twmon_log.h"
#include "twmon_retain.h"

typedef struct twmon_recorder twmon_recorder; /* opaque */

/* Where durable events go (each may be NULL): publish gets every new event
 * once it is on stable storage, forget the CLEARED record of every alert that
 * left the window. Return values are ignored. */
typedef struct twmon_recorder_sink {
  twmon_retain_fn publish;
  twmon_retain_fn forget;
  void *ud;
} twmon_recorder_sink;

typedef struct twmon_recorder_stats {
  size_t log_records;   /* records in the log file */
  uint64_t log_bytes;   /* its size */
  size_t kept;          /* records it must keep (kept set, and the record that carries the largest id) */
  size_t active;        /* alerts raised, not cleared */
  size_t cleared;       /* cleared alerts in the window */
  uint64_t forgotten;   /* cleared alerts that left the window */
  uint64_t compactions; /* of the log, since open */
  uint64_t syncs;       /* commits that synced events to the log (successful or not) */
  double last_sync_s;   /* s, wall time the last of them spent in the fsync */
} twmon_recorder_stats;

/* Opens the log at path (twmon_log_open) with the window and slack of cfg:
 * every record goes to restore (the core's twmon_restore; may be NULL) and
 * into the kept set at now_ns (ns, the caller's monotonic clock: a restored
 * cleared alert's age counts from here); then the window is applied and the
 * log compacted when due. Publish the kept set with twmon_recorder_each.
 * Returns 0 and the recorder in *out, or twmon_log_open's errors (err
 * names the reason); a failed compaction is no error: *compact_rc (may be
 * NULL) gets twmon_recorder_compact's result, its reason in err. */
int twmon_recorder_open(const char *path, const twmon_config *cfg, twmon_log_record_fn restore, void *ud,
                        int64_t now_ns, twmon_log_info *info, int *compact_rc, twmon_recorder **out, char *err,
                        size_t errlen);

/* The core's emit step: writes `a` to the log (not yet synced) and holds it
 * for the next commit. Returns 0, or twmon_log_write's errors (reason in err)
 * or TWB_ENOMEM: the event did not happen. */
int twmon_recorder_write(twmon_recorder *r, const tiltwin_Alert *a, char *err, size_t errlen);

/* Events written and not yet committed. */
size_t twmon_recorder_pending(const twmon_recorder *r);

/* End of a processing pass at now_ns (ns): syncs the log, and when that
 * worked, adds the pass's events to the kept set and hands them to
 * sink->publish in order, then drops the cleared alerts that left the
 * window (sink->forget). Returns 0; TWB_EIO when the sync failed (the
 * events stay pending for the next commit; reason in err); TWB_ENOMEM when
 * an event could not join the kept set (it is durable and published, but
 * the log is no longer compacted until a restart). */
int twmon_recorder_commit(twmon_recorder *r, int64_t now_ns, const twmon_recorder_sink *sink, char *err,
                          size_t errlen);

/* Compacts the log to the kept set when it holds more than cfg's log_slack
 * records, and more than the kept set has, beyond the kept set, and nothing
 * is pending; after a failure, not again before log_slack more records.
 * Returns 1 when it compacted, 0 when not due, or twmon_log_compact's
 * errors (reason in err; the log stays valid). */
int twmon_recorder_compact(twmon_recorder *r, char *err, size_t errlen);

/* Every kept record in event order (what a late-joining reader must get). */
int twmon_recorder_each(const twmon_recorder *r, twmon_retain_fn fn, void *ud);

void twmon_recorder_get_stats(const twmon_recorder *r, twmon_recorder_stats *st);

/* The log itself (for the tests' compaction step hook). */
twmon_log *twmon_recorder_log(twmon_recorder *r);

/* Closes the log; pending events are lost (commit first). NULL is ignored. */
void twmon_recorder_close(twmon_recorder *r);

#endif
