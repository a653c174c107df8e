/* twmon_http: tiltwin-monitor's HTTP side: /metrics (Prometheus), the JSON
 * API (/api/vehicles, /api/vehicles/ID, /api/alerts), the live view's event
 * stream (/api/events, server-sent events) and its static files (/). The
 * DDS loop feeds it through the twmon_http_* calls below and publishes a
 * snapshot of the core every period; the HTTP threads (twh_server) read
 * only snapshots and two small locked rings (alert events, tilt history),
 * so a slow or hostile client never delays the DDS path. docs/http.md. */
#ifndef TWMON_HTTP_H
#define TWMON_HTTP_H

#include <stddef.h>
#include <stdint.h>

#include "twh_server.h"
#include "twmon_core.h"
#include "twmon_recorder.h"

typedef struct twmon_http twmon_http; /* opaque */

/* Starts serving on srv's address (its handler is set here) with the live
 * view's files from web_dir (NULL or missing files: / answers 404, the rest
 * works). Returns 0 and *out, or twh_server_start's errors (reason in err)
 * or TWB_ENOMEM. */
int twmon_http_start(const twh_config *srv, const char *web_dir, twmon_http **out, char *err, size_t errlen);

/* The server (its port and URL). */
const twh_server *twmon_http_server(const twmon_http *h);

/* DDS loop: alert a was written to the log while the core processed a
 * sample taken from its reader at monotonic taken_ns (0: raised by a sweep,
 * from silence: not timed). */
void twmon_http_emitted(twmon_http *h, const tiltwin_Alert *a, int64_t taken_ns);

/* DDS loop: alert event a is durable and published at monotonic now_ns:
 * the state-to-alert latency of a raise is observed; the event joins the
 * history /api/alerts and the live view show at the pass's twmon_http_tick. */
void twmon_http_published(twmon_http *h, const tiltwin_Alert *a, int64_t now_ns);

/* DDS loop, after every pass: takes the fsync time of a new group commit
 * from st, moves the pass's alert events into the history, and every period
 * (100 ms) publishes a snapshot of m at monotonic now_ns. It never waits for
 * an HTTP thread: what finds a lock held is kept and tried on the next pass.
 * Returns 0, or TWB_ENOMEM (no new snapshot this time). */
int twmon_http_tick(twmon_http *h, const twmon *m, const twmon_recorder_stats *st, int64_t now_ns);

/* Ends the live streams, stops the server, frees everything. NULL is ignored. */
void twmon_http_stop(twmon_http *h);

#endif
