/* twmon_http_internal: what the files of the monitor's HTTP side share:
 * the published snapshot, the tilt tracks and the alert-event ring, and the
 * renderers (twmon_metrics.c: the exposition; twmon_api.c: the JSON). */
#ifndef TWMON_HTTP_INTERNAL_H
#define TWMON_HTTP_INTERNAL_H

#include <pthread.h>
#include <stdbool.h>

#include "twh_buf.h"
#include "twh_prom.h"
#include "twh_server.h"
#include "twh_share.h"
#include "twmon_http.h"
#include "twmon_snapshot.h"

#define TWMON_TRACK_POINTS 600 /* tilt history per vehicle: 60 s at the 10 Hz of the snapshots */
#define TWMON_EVENTS 4096      /* alert events kept for /api/alerts and the pages */
#define TWMON_PENDING 256      /* alerts written and not yet published, timed for their latency */
#define TWMON_GONE_KEEP_NS 600000000000LL /* a vehicle that left keeps its page for 10 min */

/* One published snapshot: immutable once shared, but for the fleet JSON the
 * first reader renders (once) for all the live streams. */
typedef struct twmon_web_snap {
  twmon_snapshot s;
  twmon_recorder_stats rec; /* the alert log's size and compactions */
  twh_hist fsync;           /* s, per group commit */
  twh_hist latency;         /* s, sample taken to alert published */
  pthread_mutex_t json_lock;
  bool json_done;
  twh_buf fleet_json;       /* /api/vehicles' answer, rendered on first use */
  bool stream_done;
  twh_buf stream_json;      /* the "fleet" event's data (columns), rendered on first use */
} twmon_web_snap;

/* Tilt history of one vehicle (a ring, data times of its states). */
typedef struct twmon_track {
  uint32_t id;
  int n, head;              /* points held, index of the next write */
  int64_t last_t_ns;        /* ns, data time of the newest point */
  twmon_row last;           /* the vehicle's row in the last snapshot it was in */
  int64_t gone_ns;          /* ns, monotonic time it left the snapshots; 0 while in them */
  double t[TWMON_TRACK_POINTS];     /* s, data time */
  float tilt[TWMON_TRACK_POINTS];   /* rad, measured (NaN: none) */
  float pred[TWMON_TRACK_POINTS];   /* rad, predicted for that time (NaN: none) */
} twmon_track;

typedef struct twmon_pending {
  uint64_t id;      /* alert_id of a raise written to the log */
  int64_t taken_ns; /* ns, monotonic take of the sample that raised it */
} twmon_pending;

struct twmon_http {
  twh_server *srv;
  twh_share *share;         /* twmon_web_snap */
  /* owned by the DDS loop */
  twh_hist fsync, latency;
  uint64_t syncs_seen;
  twmon_pending pending[TWMON_PENDING];
  size_t npending;
  int64_t next_tick_ns;
  twmon_web_snap *staged;   /* a snapshot not yet published: the exchange was busy */
  tiltwin_Alert *stage_ev;  /* events not yet in the ring (its lock was busy), TWMON_EVENTS */
  size_t nstage;
  /* shared, each under its lock; the DDS loop only ever try-locks them,
   * so a reader preempted under a lock (its threads run at a lower
   * priority) never makes the DDS loop wait */
  pthread_mutex_t ev_lock;
  tiltwin_Alert *ev;        /* ring of TWMON_EVENTS */
  uint64_t ev_total;        /* events ever appended: event k is at ev[k % TWMON_EVENTS] */
  pthread_mutex_t track_lock;
  twmon_track **tracks;     /* sorted by id: the vehicles of the last snapshot, and those that
                               left it less than TWMON_GONE_KEEP_NS ago */
  size_t ntracks;
  /* the live view's files, read at start */
  char *file[3];
  size_t file_len[3];
};

/* twmon_metrics.c: the whole exposition of snapshot w. */
void twmon__metrics(const twmon_web_snap *w, twh_buf *b);

/* twmon_api.c: a vehicle's row as a JSON object; the fleet (every row,
 * worst first is the page's job) as the data of a "fleet" event; alert
 * event a as JSON; the events of the ring after `since` (alert id) that
 * match the filters of req (vehicle, kind, state) as /api/alerts answers. */
void twmon__row_json(twh_buf *b, const twmon_row *r);
void twmon__fleet_json(twh_buf *b, const twmon_web_snap *w);
/* twmon_api.c: the live stream's fleet event: the same by columns ("id",
 * "tilt_rad", ..., "alerts": bit k set while kind k is active), numbers to 5
 * digits: a third of the bytes, sent 10 times a second to every view. */
void twmon__fleet_columns(twh_buf *b, const twmon_web_snap *w);
void twmon__alert_json(twh_buf *b, const tiltwin_Alert *a);
void twmon__track_json(twh_buf *b, const twmon_track *t);

/* twmon_api.c: the answers of /api/vehicles, /api/vehicles/ID and /api/alerts. */
void twmon__api_vehicles(twmon_http *h, const twh_request *req, twh_response *res);
void twmon__api_vehicle(twmon_http *h, const char *id, twh_response *res);
void twmon__api_alerts(twmon_http *h, const twh_request *req, twh_response *res);

/* twmon_http.c: /api/vehicles' answer of w, and its fleet event's data
 * (each rendered once, by the first reader, and shared). */
const twh_buf *twmon__fleet_of(twmon_web_snap *w);
const twh_buf *twmon__stream_of(twmon_web_snap *w);

#endif
