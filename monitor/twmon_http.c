/* twmon_http: the monitor's HTTP side: what the DDS loop hands over
 * (alerts, fsync times, snapshots every period), the routes, the live
 * view's event stream and its static files. */
#include "twmon_http.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "twb_error.h"
#include "twmon_http_internal.h"

#define PERIOD_NS 100000000LL /* snapshots, and so live updates, at 10 Hz */
#define STREAM_WAIT_MS 1000   /* a stream with no news sends a comment this often (finds dead clients) */

static const double fsync_le[] = {0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 1.0};
static const double latency_le[] = {0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 1.0};
#define COUNT(a) (sizeof(a) / sizeof(a)[0])

/* The live view's files: served from memory, nothing else under / is. */
static const struct {
  const char *path, *name, *type;
} files[3] = {
  {"/", "index.html", "text/html; charset=utf-8"},
  {"/app.js", "app.js", "text/javascript; charset=utf-8"},
  {"/style.css", "style.css", "text/css; charset=utf-8"},
};

/* ------------------------------------------------------------ snapshots */

static void snap_free(void *obj)
{
  twmon_web_snap *w = obj;
  twmon_snapshot_free(&w->s);
  twh_buf_free(&w->fleet_json);
  twh_buf_free(&w->stream_json);
  pthread_mutex_destroy(&w->json_lock);
  free(w);
}

const twh_buf *twmon__fleet_of(twmon_web_snap *w)
{
  pthread_mutex_lock(&w->json_lock);
  if (!w->json_done) {
    twmon__fleet_json(&w->fleet_json, w);
    w->json_done = true;
  }
  pthread_mutex_unlock(&w->json_lock);
  return &w->fleet_json;
}

const twh_buf *twmon__stream_of(twmon_web_snap *w)
{
  pthread_mutex_lock(&w->json_lock);
  if (!w->stream_done) {
    twmon__fleet_columns(&w->stream_json, w);
    w->stream_done = true;
  }
  pthread_mutex_unlock(&w->json_lock);
  return &w->stream_json;
}

/* A new track (no points yet), or NULL. */
static twmon_track *track_new(uint32_t id)
{
  twmon_track *t = calloc(1, sizeof *t);
  if (t != NULL)
    t->id = id;
  return t;
}

static void track_add(twmon_track *t, const twmon_row *r)
{
  if (r->state_t_ns == 0 || r->state_t_ns == t->last_t_ns)
    return;
  t->last_t_ns = r->state_t_ns;
  t->t[t->head] = (double)r->state_t_ns * 1e-9;
  t->tilt[t->head] = (float)r->tilt;
  t->pred[t->head] = (float)r->pred_tilt;
  t->head = (t->head + 1) % TWMON_TRACK_POINTS;
  if (t->n < TWMON_TRACK_POINTS)
    t->n++;
}

/* The tracks follow the snapshot's vehicles: a merge of two id-sorted lists.
 * A vehicle gone from the snapshot keeps its track (its page) for
 * TWMON_GONE_KEEP_NS; one whose track cannot be allocated has no history
 * for now. TWB_ENOMEM keeps the old tracks. */
static int tracks_update(twmon_http *h, const twmon_snapshot *s, int64_t now_ns)
{
  size_t cap = s->n + h->ntracks, n = 0, i = 0, j = 0;
  twmon_track **nt = cap ? malloc(cap * sizeof *nt) : NULL;
  if (cap > 0 && nt == NULL)
    return TWB_ENOMEM;
  if (pthread_mutex_trylock(&h->track_lock) != 0) { /* a reader holds it: this point is skipped */
    free(nt);
    return 0;
  }
  while (i < s->n || j < h->ntracks) {
    twmon_track *old = j < h->ntracks ? h->tracks[j] : NULL;
    if (i < s->n && (old == NULL || s->rows[i].id <= old->id)) {
      twmon_track *t = old != NULL && old->id == s->rows[i].id ? old : track_new(s->rows[i].id);
      j += t == old;
      if (t != NULL) {
        t->gone_ns = 0;
        t->last = s->rows[i];
        track_add(t, &s->rows[i]);
        nt[n++] = t;
      }
      i++;
      continue;
    }
    j++; /* old is no longer in the snapshot */
    if (old->gone_ns == 0)
      old->gone_ns = now_ns;
    if (now_ns - old->gone_ns < TWMON_GONE_KEEP_NS)
      nt[n++] = old;
    else
      free(old);
  }
  free(h->tracks);
  h->tracks = nt;
  h->ntracks = n;
  pthread_mutex_unlock(&h->track_lock);
  return 0;
}

/* The staged events into the ring, unless a reader holds its lock (then
 * next time; with the stage full, waiting for the lock: never lose one). */
static void flush_events(twmon_http *h)
{
  if (h->nstage == 0)
    return;
  if (pthread_mutex_trylock(&h->ev_lock) != 0) {
    if (h->nstage < TWMON_EVENTS)
      return;
    pthread_mutex_lock(&h->ev_lock);
  }
  for (size_t i = 0; i < h->nstage; i++)
    h->ev[h->ev_total++ % TWMON_EVENTS] = h->stage_ev[i];
  pthread_mutex_unlock(&h->ev_lock);
  h->nstage = 0;
}

/* Publishes the staged snapshot unless the exchange is busy (then it stays staged). */
static int publish_staged(twmon_http *h)
{
  if (h->staged == NULL)
    return 0;
  int rc = twh_share_try_publish(h->share, h->staged);
  if (rc == TWB_EBUSY)
    return 0;
  h->staged = NULL;
  return rc;
}

int twmon_http_tick(twmon_http *h, const twmon *m, const twmon_recorder_stats *st, int64_t now_ns)
{
  if (st->syncs != h->syncs_seen) {
    h->syncs_seen = st->syncs;
    twh_hist_observe(&h->fsync, st->last_sync_s);
  }
  flush_events(h);
  if (now_ns < h->next_tick_ns)
    return publish_staged(h);
  h->next_tick_ns = now_ns + PERIOD_NS;
  if (h->staged != NULL) { /* never got out: a fresh one replaces it */
    snap_free(h->staged);
    h->staged = NULL;
  }
  twmon_web_snap *w = calloc(1, sizeof *w);
  if (w == NULL)
    return TWB_ENOMEM;
  if (pthread_mutex_init(&w->json_lock, NULL) != 0) {
    free(w);
    return TWB_ENOMEM;
  }
  if (twmon_snapshot_take(m, now_ns, &w->s) != 0) {
    snap_free(w);
    return TWB_ENOMEM;
  }
  w->rec = *st;
  w->fsync = h->fsync;
  w->latency = h->latency;
  w->fleet_json = twh_buf_init();
  w->stream_json = twh_buf_init();
  int rc = tracks_update(h, &w->s, now_ns);
  h->staged = w;
  int rc2 = publish_staged(h);
  return rc != 0 ? rc : rc2;
}

/* ------------------------------------------------------------ alerts */

void twmon_http_emitted(twmon_http *h, const tiltwin_Alert *a, int64_t taken_ns)
{
  if (a->state != tiltwin_ALERT_RAISED || taken_ns == 0 || h->npending == TWMON_PENDING)
    return;
  h->pending[h->npending++] = (twmon_pending){a->alert_id, taken_ns};
}

void twmon_http_published(twmon_http *h, const tiltwin_Alert *a, int64_t now_ns)
{
  for (size_t i = 0; i < h->npending; i++) {
    if (h->pending[i].id != a->alert_id)
      continue;
    twh_hist_observe(&h->latency, (double)(now_ns - h->pending[i].taken_ns) * 1e-9);
    h->pending[i] = h->pending[--h->npending];
    break;
  }
  if (h->nstage == TWMON_EVENTS)
    flush_events(h);
  h->stage_ev[h->nstage++] = *a; /* into the ring at the pass's end (twmon_http_tick) */
}

/* ------------------------------------------------------------ live stream */

typedef struct stream {
  twmon_http *h;
  uint64_t version; /* of the last snapshot sent */
  uint64_t ev_next; /* the next alert event to send */
  bool started;
} stream;

/* The alert events after st->ev_next as "alert" events (those that fell out
 * of the ring meanwhile are skipped: the page reloads /api/alerts then). */
static void stream_alerts(stream *st, twh_buf *out)
{
  twmon_http *h = st->h;
  tiltwin_Alert a[16];
  size_t n;
  do {
    n = 0;
    pthread_mutex_lock(&h->ev_lock);
    if (h->ev_total > TWMON_EVENTS && st->ev_next < h->ev_total - TWMON_EVENTS)
      st->ev_next = h->ev_total - TWMON_EVENTS;
    while (st->ev_next < h->ev_total && n < COUNT(a))
      a[n++] = h->ev[st->ev_next++ % TWMON_EVENTS];
    pthread_mutex_unlock(&h->ev_lock);
    for (size_t i = 0; i < n; i++) {
      twh_buf_puts(out, "event: alert\ndata: ");
      twmon__alert_json(out, &a[i]);
      twh_buf_puts(out, "\n\n");
    }
  } while (n == COUNT(a));
}

/* twh_stream_fn: a "fleet" event per new snapshot and an "alert" event per
 * new alert event; a comment when nothing happened for STREAM_WAIT_MS. */
static int stream_next(void *ctx, twh_buf *out)
{
  stream *st = ctx;
  if (!st->started) {
    st->started = true;
    twh_buf_puts(out, "retry: 1000\n\n");
    return 1;
  }
  uint64_t v = twh_share_wait(st->h->share, st->version, STREAM_WAIT_MS);
  if (v == 0)
    return 0; /* shutting down */
  if (v == st->version) {
    twh_buf_puts(out, ": idle\n\n");
    return 1;
  }
  twh_ref *ref = twh_share_acquire(st->h->share, &st->version);
  twmon_web_snap *w = (twmon_web_snap *)twh_ref_get(ref);
  if (w != NULL) {
    const twh_buf *j = twmon__stream_of(w);
    twh_buf_puts(out, "event: fleet\ndata: ");
    twh_buf_put(out, j->p, j->len);
    twh_buf_puts(out, "\n\n");
  }
  twh_share_release(st->h->share, ref);
  stream_alerts(st, out);
  return 1;
}

static void events(twmon_http *h, twh_response *res)
{
  stream *st = calloc(1, sizeof *st);
  if (st == NULL) {
    res->status = 503;
    twh_buf_puts(&res->body, "out of memory\n");
    return;
  }
  st->h = h;
  pthread_mutex_lock(&h->ev_lock);
  st->ev_next = h->ev_total; /* the page reads the history from /api/alerts */
  pthread_mutex_unlock(&h->ev_lock);
  res->content_type = "text/event-stream";
  res->stream = stream_next;
  res->stream_ctx = st;
  res->stream_free = free;
}

/* ------------------------------------------------------------ routes */

static void metrics(twmon_http *h, twh_response *res)
{
  twh_ref *ref = twh_share_acquire(h->share, NULL);
  const twmon_web_snap *w = twh_ref_get(ref);
  if (w == NULL) {
    res->status = 503;
    twh_buf_puts(&res->body, "no snapshot yet\n");
  } else {
    res->content_type = TWH_PROM_CONTENT_TYPE;
    twmon__metrics(w, &res->body);
  }
  twh_share_release(h->share, ref);
}

static bool static_file(twmon_http *h, const char *path, twh_response *res)
{
  for (size_t i = 0; i < COUNT(files); i++) {
    if (strcmp(path, files[i].path) != 0 && !(i == 0 && strcmp(path, "/index.html") == 0))
      continue;
    if (h->file[i] == NULL)
      return false;
    res->content_type = files[i].type;
    twh_buf_put(&res->body, h->file[i], h->file_len[i]);
    return true;
  }
  return false;
}

/* twh_handler_fn: the routes (docs/http.md). */
static void handle(void *ud, const twh_request *req, twh_response *res)
{
  twmon_http *h = ud;
  const char *p = req->path;
  if (strcmp(p, "/metrics") == 0)
    metrics(h, res);
  else if (strcmp(p, "/api/vehicles") == 0)
    twmon__api_vehicles(h, req, res);
  else if (strncmp(p, "/api/vehicles/", 14) == 0)
    twmon__api_vehicle(h, p + 14, res);
  else if (strcmp(p, "/api/alerts") == 0)
    twmon__api_alerts(h, req, res);
  else if (strcmp(p, "/api/events") == 0)
    events(h, res);
  else if (!static_file(h, p, res)) {
    res->status = 404;
    twh_buf_puts(&res->body, "not found: the monitor serves /, /metrics and /api/ (docs/http.md)\n");
  }
}

/* ------------------------------------------------------------ lifetime */

/* Reads dir/name whole into *buf; false when it cannot (the file is then not served). */
static bool read_file(const char *dir, const char *name, char **buf, size_t *len)
{
  char path[4096];
  twh_buf b = twh_buf_init();
  char chunk[4096];
  size_t n;
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "rb");
  if (f == NULL)
    return false;
  while ((n = fread(chunk, 1, sizeof chunk, f)) > 0)
    twh_buf_put(&b, chunk, n);
  bool ok = !ferror(f) && !b.failed && b.len > 0;
  fclose(f);
  *len = b.len;
  *buf = ok ? twh_buf_take(&b) : NULL;
  twh_buf_free(&b);
  return ok;
}

static void free_all(twmon_http *h)
{
  for (size_t i = 0; i < h->ntracks; i++)
    free(h->tracks[i]);
  free(h->tracks);
  for (size_t i = 0; i < COUNT(files); i++)
    free(h->file[i]);
  free(h->ev);
  free(h->stage_ev);
  if (h->staged != NULL)
    snap_free(h->staged);
  twh_share_destroy(h->share);
  pthread_mutex_destroy(&h->ev_lock);
  pthread_mutex_destroy(&h->track_lock);
  free(h);
}

int twmon_http_start(const twh_config *srv, const char *web_dir, twmon_http **out, char *err, size_t errlen)
{
  twmon_http *h = calloc(1, sizeof *h);
  if (h == NULL)
    return TWB_ENOMEM;
  pthread_mutex_init(&h->ev_lock, NULL);
  pthread_mutex_init(&h->track_lock, NULL);
  int rc = twh_share_create(snap_free, &h->share);
  if (rc == 0 && ((h->ev = calloc(TWMON_EVENTS, sizeof *h->ev)) == NULL ||
                  (h->stage_ev = calloc(TWMON_EVENTS, sizeof *h->stage_ev)) == NULL))
    rc = TWB_ENOMEM;
  if (rc == 0)
    rc = twh_hist_init(&h->fsync, fsync_le, COUNT(fsync_le));
  if (rc == 0)
    rc = twh_hist_init(&h->latency, latency_le, COUNT(latency_le));
  for (size_t i = 0; rc == 0 && web_dir != NULL && i < COUNT(files); i++)
    (void)read_file(web_dir, files[i].name, &h->file[i], &h->file_len[i]);
  if (rc != 0) {
    snprintf(err, errlen, "HTTP: %s", twb_strerror(rc));
    free_all(h);
    return rc;
  }
  twh_config c = *srv;
  c.handler = handle;
  c.ud = h;
  if ((rc = twh_server_start(&c, &h->srv, err, errlen)) != 0) {
    free_all(h);
    return rc;
  }
  *out = h;
  return 0;
}

const twh_server *twmon_http_server(const twmon_http *h)
{
  return h->srv;
}

void twmon_http_stop(twmon_http *h)
{
  if (h == NULL)
    return;
  twh_share_close(h->share);
  twh_server_stop(h->srv);
  free_all(h);
}
