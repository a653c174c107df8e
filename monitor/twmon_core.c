/* twmon_core: the monitor object and its vehicle table (sorted by id). */
#include "twmon_core.h"

#include <stdlib.h>
#include <string.h>

#include "twmon_internal.h"

/* Index of id, or of where it would go (*found 0). */
static size_t find_pos(const twmon *m, uint32_t id, int *found)
{
  size_t lo = 0, hi = m->n;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (m->v[mid]->id < id)
      lo = mid + 1;
    else
      hi = mid;
  }
  *found = lo < m->n && m->v[lo]->id == id;
  return lo;
}

twmon_vehicle *twmon__lookup(const twmon *m, uint32_t id)
{
  int found;
  size_t i = find_pos(m, id, &found);
  return found ? m->v[i] : NULL;
}

twmon_vehicle *twmon__get_or_add(twmon *m, uint32_t id)
{
  int found;
  size_t i = find_pos(m, id, &found);
  if (found)
    return m->v[i];
  if (m->n == m->cap) {
    size_t cap = m->cap ? 2 * m->cap : 64;
    twmon_vehicle **nv = realloc(m->v, cap * sizeof *nv);
    if (nv == NULL)
      return NULL;
    m->v = nv;
    m->cap = cap;
  }
  twmon_vehicle *v = calloc(1, sizeof *v);
  if (v == NULL)
    return NULL;
  v->id = id;
  memmove(&m->v[i + 1], &m->v[i], (m->n - i) * sizeof *m->v);
  m->v[i] = v;
  m->n++;
  return v;
}

twmon *twmon_create(const twmon_config *cfg, twmon_emit_fn emit, void *ud)
{
  twmon *m = calloc(1, sizeof *m);
  if (m == NULL)
    return NULL;
  m->cfg = *cfg;
  m->emit = emit;
  m->ud = ud;
  m->next_id = 1;
  m->lim = tw_val_limits_default();
  return m;
}

void twmon_destroy(twmon *m)
{
  if (m == NULL)
    return;
  for (size_t i = 0; i < m->n; i++)
    free(m->v[i]);
  free(m->v);
  free(m);
}

void twmon_vehicle_left(twmon *m, uint32_t vehicle_id)
{
  int found;
  size_t i = find_pos(m, vehicle_id, &found);
  if (!found)
    return;
  twmon_vehicle *v = m->v[i];
  for (int k = 0; k < TWMON_NKINDS; k++) {
    if (!v->slot[k].h.active)
      continue;
    twmon_alert_msg msg = {0.0, 0.0, "vehicle left the fleet (instance disposed)"};
    twmon__clear(m, v, k, v->have_state ? v->state_t_ns : v->est_t_ns, &msg);
    if (v->slot[k].h.active)
      return; /* not recorded: keep the vehicle, retry when it leaves again */
  }
  free(v);
  memmove(&m->v[i], &m->v[i + 1], (m->n - i - 1) * sizeof *m->v);
  m->n--;
}

size_t twmon_vehicle_count(const twmon *m)
{
  return m->n;
}

size_t twmon_active_count(const twmon *m, int kind)
{
  size_t n = 0;
  if (kind < 0 || kind >= TWMON_NKINDS)
    return 0;
  for (size_t i = 0; i < m->n; i++)
    n += m->v[i]->slot[kind].h.active;
  return n;
}

const twmon_stats *twmon_get_stats(const twmon *m)
{
  return &m->st;
}
