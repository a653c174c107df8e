/* twmon_snapshot: the monitor's state copied out of the core. */
#include "twmon_snapshot.h"

#include <stdlib.h>
#include <string.h>

#include "twmon_internal.h"

/* s since the monotonic arrival rx_ns, NaN without one. */
static double age(bool have, int64_t rx_ns, int64_t now_ns)
{
  return have ? (double)(now_ns - rx_ns) / TWMON_NS_PER_S : NAN;
}

static void fill_row(const twmon_vehicle *v, int64_t now_ns, twmon_row *r)
{
  r->id = v->id;
  r->tilt = v->have_tilt ? v->tilt : NAN;
  r->tilt_rate = v->have_tilt ? v->tilt_rate : NAN;
  r->pred_tilt = v->have_pred_tilt ? v->pred_tilt : NAN;
  r->static_margin = v->est.valid ? v->est.static_margin : NAN;
  r->dem = v->est.valid ? v->est.dem : NAN;
  r->fa = v->est.valid ? v->est.fa : NAN;
  r->time_to_tip = v->est.valid ? v->est.time_to_tip : NAN;
  r->state_age = age(v->have_state, v->state_rx_ns, now_ns);
  r->est_age = age(v->have_est, v->est_rx_ns, now_ns);
  r->twin_lag = v->have_state && v->have_est ? (double)(v->state_t_ns - v->est_t_ns) / TWMON_NS_PER_S : NAN;
  r->state_t_ns = v->have_state ? v->state_t_ns : 0;
  for (int k = 0; k < TWMON_NKINDS; k++) {
    r->active[k] = v->slot[k].h.active;
    r->alert_id[k] = v->slot[k].h.active ? v->slot[k].id : 0;
  }
}

int twmon_snapshot_take(const twmon *m, int64_t now_ns, twmon_snapshot *out)
{
  memset(out, 0, sizeof *out);
  out->t_ns = now_ns;
  out->monitor_id = m->cfg.monitor_id;
  out->shard = m->cfg.shard;
  out->st = m->st;
  if (m->n > 0 && (out->rows = malloc(m->n * sizeof *out->rows)) == NULL)
    return TWB_ENOMEM;
  out->n = m->n;
  for (size_t i = 0; i < m->n; i++) {
    fill_row(m->v[i], now_ns, &out->rows[i]);
    for (int k = 0; k < TWMON_NKINDS; k++)
      out->active[k] += out->rows[i].active[k];
  }
  return 0;
}

const twmon_row *twmon_snapshot_find(const twmon_snapshot *s, uint32_t id)
{
  size_t lo = 0, hi = s->n;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (s->rows[mid].id < id)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo < s->n && s->rows[lo].id == id ? &s->rows[lo] : NULL;
}

void twmon_snapshot_free(twmon_snapshot *s)
{
  free(s->rows);
  s->rows = NULL;
  s->n = 0;
}
