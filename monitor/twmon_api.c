/* twmon_api: the JSON behind the live view, also for other tools:
 * /api/vehicles, /api/vehicles/ID (with its tilt over the last minute and
 * its alert history), /api/alerts?since=ALERT_ID (docs/http.md). */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "twmon_alert.h"
#include "twmon_http_internal.h"

#define JSON_TYPE "application/json"

void twmon__row_json(twh_buf *b, const twmon_row *r)
{
  twh_buf_printf(b, "{\"id\":%u,\"tilt_rad\":", r->id);
  twh_buf_json_num(b, r->tilt);
  twh_buf_puts(b, ",\"tilt_rate_rad_s\":");
  twh_buf_json_num(b, r->tilt_rate);
  twh_buf_puts(b, ",\"pred_tilt_rad\":");
  twh_buf_json_num(b, r->pred_tilt);
  twh_buf_puts(b, ",\"static_margin_m\":");
  twh_buf_json_num(b, r->static_margin);
  twh_buf_puts(b, ",\"dem_j\":");
  twh_buf_json_num(b, r->dem);
  twh_buf_puts(b, ",\"fa_nm\":");
  twh_buf_json_num(b, r->fa);
  twh_buf_puts(b, ",\"time_to_tip_s\":");
  twh_buf_json_num(b, r->time_to_tip);
  twh_buf_puts(b, ",\"state_age_s\":");
  twh_buf_json_num(b, r->state_age);
  twh_buf_puts(b, ",\"estimate_age_s\":");
  twh_buf_json_num(b, r->est_age);
  twh_buf_puts(b, ",\"twin_lag_s\":");
  twh_buf_json_num(b, r->twin_lag);
  twh_buf_puts(b, ",\"alerts\":{");
  int any = 0;
  for (int k = 0; k < TWMON_NKINDS; k++) {
    if (!r->active[k])
      continue;
    twh_buf_printf(b, "%s\"%s\":%llu", any++ ? "," : "", twmon_kind_name(k), (unsigned long long)r->alert_id[k]);
  }
  twh_buf_puts(b, "}}");
}

void twmon__fleet_json(twh_buf *b, const twmon_web_snap *w)
{
  twh_buf_printf(b, "{\"monitor_id\":%u,\"t_s\":%.3f,\"vehicles\":[", w->s.monitor_id, (double)w->s.t_ns * 1e-9);
  for (size_t i = 0; i < w->s.n; i++) {
    if (i > 0)
      twh_buf_put(b, ",", 1);
    twmon__row_json(b, &w->s.rows[i]);
  }
  twh_buf_puts(b, "]}");
}

/* The columns of the live stream's fleet event: name and row field. */
static const struct {
  const char *name;
  size_t offset; /* of a double in twmon_row */
} columns[] = {
  {"tilt_rad", offsetof(twmon_row, tilt)},           {"tilt_rate_rad_s", offsetof(twmon_row, tilt_rate)},
  {"pred_tilt_rad", offsetof(twmon_row, pred_tilt)}, {"static_margin_m", offsetof(twmon_row, static_margin)},
  {"dem_j", offsetof(twmon_row, dem)},               {"fa_nm", offsetof(twmon_row, fa)},
  {"time_to_tip_s", offsetof(twmon_row, time_to_tip)}, {"state_age_s", offsetof(twmon_row, state_age)},
  {"estimate_age_s", offsetof(twmon_row, est_age)},   {"twin_lag_s", offsetof(twmon_row, twin_lag)},
};

void twmon__fleet_columns(twh_buf *b, const twmon_web_snap *w)
{
  const twmon_snapshot *s = &w->s;
  twh_buf_printf(b, "{\"monitor_id\":%u,\"t_s\":%.3f,\"id\":[", s->monitor_id, (double)s->t_ns * 1e-9);
  for (size_t i = 0; i < s->n; i++)
    twh_buf_printf(b, "%s%u", i ? "," : "", s->rows[i].id);
  for (size_t c = 0; c < sizeof columns / sizeof columns[0]; c++) {
    twh_buf_printf(b, "],\"%s\":[", columns[c].name);
    for (size_t i = 0; i < s->n; i++) {
      if (i > 0)
        twh_buf_put(b, ",", 1);
      twh_buf_json_short(b, *(const double *)((const char *)&s->rows[i] + columns[c].offset));
    }
  }
  twh_buf_puts(b, "],\"alerts\":[");
  for (size_t i = 0; i < s->n; i++) {
    unsigned bits = 0;
    for (int k = 0; k < TWMON_NKINDS; k++)
      bits |= (unsigned)s->rows[i].active[k] << k;
    twh_buf_printf(b, "%s%u", i ? "," : "", bits);
  }
  twh_buf_puts(b, "]}");
}

void twmon__alert_json(twh_buf *b, const tiltwin_Alert *a)
{
  char line[1024];
  if (twmon_alert_to_json(a, line, sizeof line) >= 0)
    twh_buf_puts(b, line);
  else
    twh_buf_puts(b, "null");
}

void twmon__track_json(twh_buf *b, const twmon_track *t)
{
  static const char *const key[3] = {"t_s", "tilt_rad", "pred_tilt_rad"};
  twh_buf_puts(b, "{");
  for (int f = 0; f < 3; f++) {
    twh_buf_printf(b, "%s\"%s\":[", f ? "," : "", key[f]);
    for (int i = 0; i < t->n; i++) {
      int k = (t->head - t->n + i + TWMON_TRACK_POINTS) % TWMON_TRACK_POINTS;
      double x = f == 0 ? t->t[k] : f == 1 ? (double)t->tilt[k] : (double)t->pred[k];
      if (i > 0)
        twh_buf_put(b, ",", 1);
      twh_buf_json_num(b, x);
    }
    twh_buf_puts(b, "]");
  }
  twh_buf_puts(b, "}");
}

static void not_found(twh_response *res, const char *why)
{
  res->status = 404;
  twh_buf_printf(&res->body, "{\"error\":\"%s\"}\n", why);
  res->content_type = JSON_TYPE;
}

static void bad_request(twh_response *res, const char *why)
{
  res->status = 400;
  twh_buf_printf(&res->body, "{\"error\":\"%s\"}\n", why);
  res->content_type = JSON_TYPE;
}

/* A whole number 0..max from s; -1 when s is no such number. */
static long long whole(const char *s, unsigned long long max)
{
  char *end;
  errno = 0;
  if (s == NULL || *s < '0' || *s > '9')
    return -1;
  unsigned long long v = strtoull(s, &end, 10);
  return *end != '\0' || errno != 0 || v > max ? -1 : (long long)v;
}

void twmon__api_vehicles(twmon_http *h, const twh_request *req, twh_response *res)
{
  (void)req;
  twh_ref *ref = twh_share_acquire(h->share, NULL);
  twmon_web_snap *w = (twmon_web_snap *)twh_ref_get(ref);
  res->content_type = JSON_TYPE;
  if (w == NULL)
    twh_buf_puts(&res->body, "{\"vehicles\":[]}");
  else
    twh_buf_put(&res->body, twmon__fleet_of(w)->p, twmon__fleet_of(w)->len);
  twh_buf_put(&res->body, "\n", 1);
  twh_share_release(h->share, ref);
}

/* Alert filters of a request: vehicle, kind, state (each may be absent). */
typedef struct alert_filter {
  long long since;   /* events of alerts with a larger id */
  long long vehicle; /* -1: any */
  int kind, state;   /* -1: any */
} alert_filter;

static bool matches(const alert_filter *f, const tiltwin_Alert *a)
{
  return (long long)a->alert_id > f->since && (f->vehicle < 0 || a->vehicle_id == (uint64_t)f->vehicle) &&
         (f->kind < 0 || (int)a->kind == f->kind) && (f->state < 0 || (int)a->state == f->state);
}

/* The ring's matching events, oldest first, as a JSON array: copied under
 * the lock (a memcpy the DDS loop may wait for), rendered outside it. */
static void events_json(twmon_http *h, const alert_filter *f, twh_buf *b)
{
  tiltwin_Alert *copy = malloc(TWMON_EVENTS * sizeof *copy);
  size_t n = 0;
  if (copy == NULL) {
    b->failed = true;
    return;
  }
  pthread_mutex_lock(&h->ev_lock);
  uint64_t first = h->ev_total > TWMON_EVENTS ? h->ev_total - TWMON_EVENTS : 0;
  for (uint64_t k = first; k < h->ev_total; k++)
    if (matches(f, &h->ev[k % TWMON_EVENTS]))
      copy[n++] = h->ev[k % TWMON_EVENTS];
  pthread_mutex_unlock(&h->ev_lock);
  twh_buf_put(b, "[", 1);
  for (size_t i = 0; i < n; i++) {
    if (i > 0)
      twh_buf_put(b, ",", 1);
    twmon__alert_json(b, &copy[i]);
  }
  twh_buf_put(b, "]", 1);
  free(copy);
}

/* index of name in the kind (state) names, -1 when absent, -2 when unknown. */
static int name_index(const char *s, const char *(*name)(int), int count)
{
  if (s == NULL)
    return -1;
  for (int k = 0; k < count; k++)
    if (strcmp(s, name(k)) == 0)
      return k;
  return -2;
}

void twmon__api_alerts(twmon_http *h, const twh_request *req, twh_response *res)
{
  const char *since = twh_request_arg(req, "since"), *veh = twh_request_arg(req, "vehicle");
  alert_filter f = {since ? whole(since, INT64_MAX) : 0, veh ? whole(veh, UINT32_MAX) : -1,
                    name_index(twh_request_arg(req, "kind"), twmon_kind_name, TWMON_NKINDS),
                    name_index(twh_request_arg(req, "state"), twmon_state_name, 2)};
  if (f.since < 0 || (veh != NULL && f.vehicle < 0) || f.kind == -2 || f.state == -2) {
    bad_request(res, "since and vehicle take whole numbers, kind an alert kind (TIP_IMMINENT, ...), "
                     "state RAISED or CLEARED");
    return;
  }
  res->content_type = JSON_TYPE;
  twh_buf_puts(&res->body, "{\"alerts\":");
  events_json(h, &f, &res->body);
  twh_buf_puts(&res->body, "}\n");
}

/* A copy of vehicle id's track (malloc'ed, the caller frees it), or NULL
 * when it has none (or out of memory). */
static twmon_track *track_copy(twmon_http *h, uint32_t id)
{
  size_t lo = 0, hi;
  twmon_track *t = malloc(sizeof *t);
  if (t == NULL)
    return NULL;
  pthread_mutex_lock(&h->track_lock);
  hi = h->ntracks;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (h->tracks[mid]->id < id)
      lo = mid + 1;
    else
      hi = mid;
  }
  bool found = lo < h->ntracks && h->tracks[lo]->id == id;
  if (found)
    *t = *h->tracks[lo];
  pthread_mutex_unlock(&h->track_lock);
  if (!found) {
    free(t);
    return NULL;
  }
  return t;
}

/* /api/vehicles/ID: its row (the snapshot's; for a vehicle that left the
 * fleet less than 10 min ago, its last one, with "in_fleet": false), its
 * tilt history and its alert events. 404 for a vehicle not known. */
void twmon__api_vehicle(twmon_http *h, const char *id, twh_response *res)
{
  long long vid = whole(id, UINT32_MAX);
  if (vid < 0) {
    bad_request(res, "a vehicle id is a whole number");
    return;
  }
  twmon_track *t = track_copy(h, (uint32_t)vid);
  twh_ref *ref = twh_share_acquire(h->share, NULL);
  const twmon_web_snap *w = twh_ref_get(ref);
  const twmon_row *r = w != NULL ? twmon_snapshot_find(&w->s, (uint32_t)vid) : NULL;
  if (r == NULL && t == NULL) {
    twh_share_release(h->share, ref);
    not_found(res, "no such vehicle in the fleet");
    return;
  }
  res->content_type = JSON_TYPE;
  twh_buf_printf(&res->body, "{\"in_fleet\":%s,\"vehicle\":", r != NULL ? "true" : "false");
  twmon__row_json(&res->body, r != NULL ? r : &t->last);
  twh_share_release(h->share, ref);
  twh_buf_puts(&res->body, ",\"history\":");
  if (t != NULL)
    twmon__track_json(&res->body, t);
  else
    twh_buf_puts(&res->body, "null");
  free(t);
  twh_buf_puts(&res->body, ",\"alerts\":");
  alert_filter f = {0, vid, -1, -1};
  events_json(h, &f, &res->body);
  twh_buf_puts(&res->body, "}\n");
}
