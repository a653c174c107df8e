/* twt_http: tiltwin-twin's HTTP side: /metrics in the Prometheus text
 * format from the workers' counter snapshots (each copied under its
 * worker's lock after every batch), served by twh_server in its own
 * threads. The names: docs/http.md. */
#ifndef TWT_HTTP_H
#define TWT_HTTP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "twh_prom.h"
#include "twh_server.h"
#include "tw_shard.h"
#include "twt_engine.h"

/* What /metrics shows: the workers' snapshots added up. */
typedef struct twt_http_view {
  twt_counters c;          /* the engines' counters */
  uint64_t skipped;        /* samples never processed (twt_engine_counters) */
  size_t active;           /* vehicles tracked now */
  uint64_t write_failures; /* TwinEstimate writes that failed */
  int workers;             /* worker threads */
  int workers_hung;        /* of them, not come round their loop within the estimate lease (0.2 s) */
  int workers_warming;     /* of them, holding their estimates back (the warm-up, or just after a stall) */
  tw_shard shard;          /* the vehicles this twin serves (count 0: every vehicle) */
  bool standby;            /* its role: hot standby (lower ownership strength), else primary */
  uint32_t conflicting;    /* other twins present at this one's strength over its vehicles */
  uint64_t conflicts;      /* such twins seen since the start */
  int32_t without_primary; /* vehicle buckets no primary serves, as this twin sees the fleet; -1: not yet known */
  twh_hist latency;        /* s, sample taken from the reader to its estimate written */
  twh_hist per_take;       /* ChassisStates each take returned (1 .. the batch of 256) */
} twt_http_view;

/* Fills *out with the current view, in an HTTP thread (it may only copy
 * under the workers' locks). */
typedef void twt_gather_fn(void *ud, twt_http_view *out);

/* The latency histogram's empty form (its buckets: 50 us to 1 s). */
void twt_latency_init(twh_hist *h);

/* The states-per-take histogram's empty form (its buckets: 1, 2, 4 .. 256):
 * takes of one state are a twin ahead of its fleet, full batches one that
 * has fallen behind. */
void twt_per_take_init(twh_hist *h);

/* The whole exposition of v. */
void twt_http_metrics(const twt_http_view *v, twh_buf *b);

typedef struct twt_http twt_http; /* opaque */

/* Serves /metrics on srv's address from gather(ud, ...). Returns 0 and
 * *out, or twh_server_start's errors (reason in err) or TWB_ENOMEM. */
int twt_http_start(const twh_config *srv, twt_gather_fn *gather, void *ud, twt_http **out, char *err,
                   size_t errlen);

const twh_server *twt_http_server(const twt_http *h);

/* Stops serving (joins the HTTP threads). NULL is ignored. */
void twt_http_stop(twt_http *h);

#endif
