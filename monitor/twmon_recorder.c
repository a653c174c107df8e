/* twmon_recorder: group commit of alert events into the log, the kept set
 * that follows it, the window, and when to compact the log. */
#include "twmon_recorder.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

struct twmon_recorder {
  twmon_log *log;
  twmon_retain *kept;
  size_t slack;            /* records, cfg's log_slack */
  tiltwin_Alert *pending;  /* written to the log, waiting for its fsync */
  size_t npending, cap_pending;
  uint64_t max_id;         /* largest alert id recorded */
  tiltwin_Alert anchor;    /* the last record of alert max_id once it left the window: */
  bool has_anchor;         /* ... the compacted log keeps it, so that ids continue after it */
  bool incomplete;         /* an event missed the kept set: compacting would lose it */
  size_t retry_at;         /* after a failed compaction, not before the log holds this many records */
  uint64_t forgotten, compactions;
  uint64_t syncs;          /* commits with events to sync */
  double last_sync_s;      /* s, the last one's fsync */
};

/* A new largest id means a new alert: it is kept (active), no anchor needed. */
static void note_id(twmon_recorder *r, uint64_t id)
{
  if (id > r->max_id) {
    r->max_id = id;
    r->has_anchor = false;
  }
}

typedef struct expiry {
  twmon_recorder *r;
  const twmon_recorder_sink *sink; /* may be NULL */
} expiry;

/* twmon_retain_fn: a cleared alert leaves the window. */
static int on_forget(void *ud, const tiltwin_Alert *a)
{
  expiry *x = ud;
  if (a->alert_id >= x->r->max_id) {
    x->r->anchor = *a;
    x->r->has_anchor = true;
  }
  x->r->forgotten++;
  if (x->sink != NULL && x->sink->forget != NULL)
    (void)x->sink->forget(x->sink->ud, a);
  return 0;
}

static void expire(twmon_recorder *r, int64_t now_ns, const twmon_recorder_sink *sink)
{
  expiry x = {r, sink};
  (void)twmon_retain_expire(r->kept, now_ns, on_forget, &x);
}

static size_t kept_records(const twmon_recorder *r)
{
  return twmon_retain_records(r->kept) + (r->has_anchor ? 1 : 0);
}

typedef struct replay_ctx {
  twmon_recorder *r;
  twmon_log_record_fn restore;
  void *ud;
  int64_t now_ns;
} replay_ctx;

/* twmon_log_record_fn: one record of the log at open, into the core and the kept set. */
static int replay(void *ud, const tiltwin_Alert *a)
{
  replay_ctx *c = ud;
  int rc = c->restore != NULL ? c->restore(c->ud, a) : 0;
  if (rc == 0)
    rc = twmon_retain_add(c->r->kept, a, c->now_ns);
  note_id(c->r, a->alert_id);
  return rc;
}

int twmon_recorder_open(const char *path, const twmon_config *cfg, twmon_log_record_fn restore, void *ud,
                        int64_t now_ns, twmon_log_info *info, int *compact_rc, twmon_recorder **out, char *err,
                        size_t errlen)
{
  twmon_log_info li;
  twmon_recorder *r = calloc(1, sizeof *r);
  int rc = TWB_ENOMEM;
  if (r == NULL)
    return TWB_ENOMEM;
  r->slack = cfg->log_slack;
  r->kept = twmon_retain_create(cfg->alert_keep, (int64_t)llround(cfg->alert_keep_age * 1e9));
  if (r->kept == NULL)
    goto free_r;
  replay_ctx c = {r, restore, ud, now_ns};
  if ((rc = twmon_log_open(path, replay, &c, &li, &r->log, err, errlen)) != 0)
    goto free_r;
  expire(r, now_ns, NULL); /* nothing published yet */
  rc = twmon_recorder_compact(r, err, errlen);
  if (compact_rc != NULL)
    *compact_rc = rc;
  if (info != NULL)
    *info = li;
  *out = r;
  return 0;
free_r:
  twmon_retain_destroy(r->kept);
  free(r);
  return rc;
}

int twmon_recorder_write(twmon_recorder *r, const tiltwin_Alert *a, char *err, size_t errlen)
{
  if (r->npending == r->cap_pending) {
    size_t cap = r->cap_pending ? 2 * r->cap_pending : 64;
    tiltwin_Alert *np = realloc(r->pending, cap * sizeof *np);
    if (np == NULL) {
      if (err != NULL)
        snprintf(err, errlen, "out of memory for alert %llu", (unsigned long long)a->alert_id);
      return TWB_ENOMEM;
    }
    r->pending = np;
    r->cap_pending = cap;
  }
  int rc = twmon_log_write(r->log, a, err, errlen);
  if (rc == 0)
    r->pending[r->npending++] = *a;
  return rc;
}

size_t twmon_recorder_pending(const twmon_recorder *r)
{
  return r->npending;
}

int twmon_recorder_commit(twmon_recorder *r, int64_t now_ns, const twmon_recorder_sink *sink, char *err,
                          size_t errlen)
{
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  int rc = twmon_log_sync(r->log, err, errlen);
  if (r->npending > 0) { /* the group commit's cost, for the monitor's fsync histogram */
    clock_gettime(CLOCK_MONOTONIC, &t1);
    r->syncs++;
    r->last_sync_s = (double)(t1.tv_sec - t0.tv_sec) + (double)(t1.tv_nsec - t0.tv_nsec) * 1e-9;
  }
  if (rc != 0)
    return rc;
  for (size_t i = 0; i < r->npending; i++) {
    const tiltwin_Alert *a = &r->pending[i];
    note_id(r, a->alert_id);
    if (twmon_retain_add(r->kept, a, now_ns) != 0 && !r->incomplete) {
      r->incomplete = true;
      rc = TWB_ENOMEM;
      if (err != NULL)
        snprintf(err, errlen, "out of memory for the kept alerts: the log is not compacted again before a restart");
    }
    if (sink != NULL && sink->publish != NULL)
      (void)sink->publish(sink->ud, a);
  }
  r->npending = 0;
  expire(r, now_ns, sink);
  return rc;
}

/* twmon_log_source_fn: what the compacted log holds, in event order. */
static int kept_source(void *src, twmon_log_record_fn fn, void *ud)
{
  const twmon_recorder *r = src;
  int rc = r->has_anchor ? fn(ud, &r->anchor) : 0;
  return rc != 0 ? rc : twmon_retain_each(r->kept, fn, ud);
}

static bool compaction_due(const twmon_recorder *r)
{
  size_t records = twmon_log_records(r->log), kept = kept_records(r);
  if (r->npending > 0 || r->incomplete || records < r->retry_at || records <= kept)
    return false;
  return records - kept > r->slack && records - kept > kept;
}

int twmon_recorder_compact(twmon_recorder *r, char *err, size_t errlen)
{
  if (!compaction_due(r))
    return 0;
  int rc = twmon_log_compact(r->log, kept_source, r, err, errlen);
  if (rc != 0) {
    r->retry_at = twmon_log_records(r->log) + r->slack;
    return rc;
  }
  r->compactions++;
  return 1;
}

int twmon_recorder_each(const twmon_recorder *r, twmon_retain_fn fn, void *ud)
{
  return twmon_retain_each(r->kept, fn, ud);
}

void twmon_recorder_get_stats(const twmon_recorder *r, twmon_recorder_stats *st)
{
  st->log_records = twmon_log_records(r->log);
  st->log_bytes = twmon_log_bytes(r->log);
  st->kept = kept_records(r);
  st->active = twmon_retain_active(r->kept);
  st->cleared = twmon_retain_cleared(r->kept);
  st->forgotten = r->forgotten;
  st->compactions = r->compactions;
  st->syncs = r->syncs;
  st->last_sync_s = r->last_sync_s;
}

twmon_log *twmon_recorder_log(twmon_recorder *r)
{
  return r->log;
}

void twmon_recorder_close(twmon_recorder *r)
{
  if (r == NULL)
    return;
  twmon_log_close(r->log);
  twmon_retain_destroy(r->kept);
  free(r->pending);
  free(r);
}
