/* twh_share: hands immutable snapshots from the thread that owns the state
 * (the DDS loop) to the HTTP threads. Publishing swaps one pointer under a
 * mutex; readers take a counted reference and read without any lock, so a
 * slow reader never holds up the publisher, and a snapshot is freed by
 * whoever drops its last reference. Waiters (live streams) are woken on
 * every publish. */
#ifndef TWH_SHARE_H
#define TWH_SHARE_H

#include <stdint.h>

typedef void twh_free_fn(void *obj);

typedef struct twh_share twh_share; /* opaque */
typedef struct twh_ref twh_ref;     /* opaque: one reference to a snapshot */

/* An empty exchange whose snapshots are freed with free_fn. Returns 0 and
 * *out, or TWB_ENOMEM. */
int twh_share_create(twh_free_fn *free_fn, twh_share **out);

/* Frees the current snapshot and the exchange: every reference must have
 * been released and no thread may wait on it. NULL is ignored. */
void twh_share_destroy(twh_share *s);

/* Makes obj (owned by the exchange from now on) the current snapshot,
 * version + 1, and wakes the waiters. Returns 0, or TWB_ENOMEM (obj is
 * freed, the previous snapshot stays current). */
int twh_share_publish(twh_share *s, void *obj);

/* As twh_share_publish, for a publisher that must never wait: when the
 * mutex is held by a reader at that instant (a reader preempted inside its
 * few instructions under the lock, at a lower priority), returns TWB_EBUSY
 * at once and obj stays the caller's (try again later). */
int twh_share_try_publish(twh_share *s, void *obj);

/* A reference to the current snapshot (NULL when none was published yet),
 * and its version in *version (may be NULL). Release it. */
twh_ref *twh_share_acquire(twh_share *s, uint64_t *version);
const void *twh_ref_get(const twh_ref *r);
void twh_share_release(twh_share *s, twh_ref *r);

/* Blocks until a version newer than `seen` is published, the exchange is
 * closed, or timeout_ms passed. Returns the current version; 0 once closed. */
uint64_t twh_share_wait(twh_share *s, uint64_t seen, int timeout_ms);

/* Wakes every waiter for good (before the HTTP server is stopped, so that
 * live streams end). */
void twh_share_close(twh_share *s);

#endif
