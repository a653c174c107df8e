/* twmon_retain: the alerts the monitor keeps, on the Alert topic and in its
 * log: every active alert (raised, not cleared) and a window of the most
 * recently cleared ones, bounded by count and by age, with their records in
 * the order they happened. Pure bookkeeping: no DDS, no files. */
#ifndef TWMON_RETAIN_H
#define TWMON_RETAIN_H

#include <stddef.h>
#include <stdint.h>

#include "tiltwin.h"

typedef struct twmon_retain twmon_retain; /* opaque */

/* One record; a non-zero return stops an iteration and is passed on. */
typedef int (*twmon_retain_fn)(void *ud, const tiltwin_Alert *a);

/* An empty set that keeps at most `keep` cleared alerts, each for less than
 * keep_ns (ns, on the caller's clock) after its clear. NULL when out of
 * memory. Destroy with twmon_retain_destroy (NULL is ignored). */
twmon_retain *twmon_retain_create(size_t keep, int64_t keep_ns);
void twmon_retain_destroy(twmon_retain *r);

/* Adds one recorded event at time now_ns (ns). A RAISED record opens its
 * alert; a CLEARED one completes it (or opens one holding only the clear,
 * when the raise is not kept) and puts it in the window as the newest. A
 * record whose alert already has one of that state replaces it in place.
 * Returns 0, TWB_EINVAL (state out of range) or TWB_ENOMEM; on error nothing
 * changed. */
int twmon_retain_add(twmon_retain *r, const tiltwin_Alert *a, int64_t now_ns);

/* Drops the cleared alerts outside the window at now_ns, oldest clear first:
 * beyond `keep`, or cleared keep_ns or more before now_ns. Each one's
 * CLEARED record goes to forget (may be NULL) before it is dropped; forget
 * must not change r. Returns how many were dropped. */
size_t twmon_retain_expire(twmon_retain *r, int64_t now_ns, twmon_retain_fn forget, void *ud);

/* Hands every kept record to fn in the order they were added (so a replay
 * of them restores the same active alerts). Returns 0, or fn's first
 * non-zero result. */
int twmon_retain_each(const twmon_retain *r, twmon_retain_fn fn, void *ud);

/* Records kept (one per active alert, one or two per cleared alert in the
 * window); active alerts; cleared alerts in the window. */
size_t twmon_retain_records(const twmon_retain *r);
size_t twmon_retain_active(const twmon_retain *r);
size_t twmon_retain_cleared(const twmon_retain *r);

#endif
