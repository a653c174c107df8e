/* twmon_core: the monitor object, its vehicle table (sorted by id), the
 * vehicles that left, and forgetting vehicles (left or silent). */
#include "twmon_core.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "twmon_internal.h"

_Static_assert(TW_VAL_COUNT <= 32, "rejected_seen holds one bit per tw_val_result");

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

/* A record with nothing received yet. NULL when out of memory. */
static twmon_vehicle *vehicle_new(const twmon *m, uint32_t id)
{
  twmon_vehicle *v = calloc(1, sizeof *v);
  if (v == NULL)
    return NULL;
  v->id = id;
  v->heard_ns = m->now_ns;
  tw_val_clock_init(&v->clock[TWMON_SRC_PLANT]);
  tw_val_clock_init(&v->clock[TWMON_SRC_TWIN]);
  return v;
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
  twmon_vehicle *v = vehicle_new(m, id);
  if (v == NULL)
    return NULL;
  memmove(&m->v[i + 1], &m->v[i], (m->n - i) * sizeof *m->v);
  m->v[i] = v;
  m->n++;
  return v;
}

bool twmon__rejected(twmon *m, twmon_vehicle *v, twmon_source src, tw_val_result r)
{
  bool first = !(v->rejected_seen[src] & (1u << r));
  if (src == TWMON_SRC_PLANT)
    m->st.states_rejected[r]++;
  else
    m->st.estimates_rejected[r]++;
  v->rejected_seen[src] |= 1u << r;
  return first;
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
  m->now_ns = INT64_MIN;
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
  free(m->gone);
  free(m);
}

/* ------------------------------------------------------------ leaving */

/* Index of id in the list of vehicles that left, or ngone. */
static size_t gone_index(const twmon *m, uint32_t id)
{
  size_t i = 0;
  while (i < m->ngone && m->gone[i].id != id)
    i++;
  return i;
}

bool twmon__serves(twmon *m, uint32_t id)
{
  if (tw_shard_serves(&m->cfg.shard, id))
    return true;
  m->st.outside_shard++; /* partitions keep them out; a twin sharded with another N lets some in */
  return false;
}

twmon_vehicle *twmon__for_sample(twmon *m, uint32_t id, bool revive, bool *gone)
{
  twmon_vehicle *v = twmon__lookup(m, id);
  size_t i;
  if (gone != NULL)
    *gone = false;
  if (v != NULL)
    return v;
  if ((i = gone_index(m, id)) < m->ngone) { /* only a vehicle not in the table can have left */
    if (!revive) {
      if (gone != NULL)
        *gone = true;
      return NULL;
    }
    m->gone[i] = m->gone[--m->ngone];
  }
  return twmon__get_or_add(m, id);
}

/* Puts id on the list of vehicles that left; without memory it is left
 * off (its late estimates would then count as a new vehicle's). */
static void gone_add(twmon *m, uint32_t id, int64_t rx_ns)
{
  if (gone_index(m, id) < m->ngone)
    return;
  if (m->ngone == m->cap_gone) {
    size_t cap = m->cap_gone ? 2 * m->cap_gone : 16;
    twmon_gone *ng = realloc(m->gone, cap * sizeof *ng);
    if (ng == NULL)
      return;
    m->gone = ng;
    m->cap_gone = cap;
  }
  m->gone[m->ngone++] = (twmon_gone){id, rx_ns};
}

/* Clears v's active alerts for `reason`, at its last data time (an alert
 * restored from the log of a vehicle never heard of since: at its raise
 * time). True when none is left active (a clear not recorded stays). */
static bool clear_all(twmon *m, twmon_vehicle *v, const char *reason)
{
  bool left = false;
  for (int k = 0; k < TWMON_NKINDS; k++) {
    if (!v->slot[k].h.active)
      continue;
    twmon_alert_msg msg = {0.0, 0.0, ""};
    int64_t t = v->have_state ? v->state_t_ns : v->have_est ? v->est_t_ns : v->slot[k].raise_t_ns;
    snprintf(msg.reason, sizeof msg.reason, "%s", reason);
    twmon__clear(m, v, k, t, &msg);
    left = left || v->slot[k].h.active;
  }
  return !left;
}

void twmon_vehicle_left(twmon *m, uint32_t vehicle_id)
{
  int found;
  size_t i = find_pos(m, vehicle_id, &found);
  if (!found)
    return;
  twmon_vehicle *v = m->v[i];
  if (!clear_all(m, v, "vehicle left the fleet (instance disposed)"))
    return; /* not recorded: keep the vehicle, retry when it leaves again */
  gone_add(m, vehicle_id, v->heard_ns == INT64_MIN ? m->now_ns : v->heard_ns);
  free(v);
  memmove(&m->v[i], &m->v[i + 1], (m->n - i - 1) * sizeof *m->v);
  m->n--;
}

/* Silent for more than evict_after at now_ns, counting from `since` (ns). */
static bool silent(const twmon *m, int64_t since, int64_t now_ns)
{
  return (double)(now_ns - since) / TWMON_NS_PER_S > m->cfg.evict_after;
}

/* Drops the vehicles that left more than evict_after before now_ns. */
static void gone_expire(twmon *m, int64_t now_ns)
{
  for (size_t i = 0; i < m->ngone;) {
    if (m->gone[i].rx_ns == INT64_MIN)
      m->gone[i].rx_ns = now_ns;
    if (silent(m, m->gone[i].rx_ns, now_ns))
      m->gone[i] = m->gone[--m->ngone];
    else
      i++;
  }
}

size_t twmon_evict(twmon *m, int64_t now_ns)
{
  char reason[sizeof ((twmon_alert_msg *)0)->reason];
  size_t kept = 0, n = 0;
  m->now_ns = now_ns;
  snprintf(reason, sizeof reason, "vehicle evicted: no sample for %g s", m->cfg.evict_after);
  for (size_t i = 0; i < m->n; i++) {
    twmon_vehicle *v = m->v[i];
    if (v->heard_ns == INT64_MIN)
      v->heard_ns = now_ns; /* known from the log only: silent from now */
    if (silent(m, v->heard_ns, now_ns) && clear_all(m, v, reason)) {
      free(v);
      n++;
    } else {
      m->v[kept++] = v;
    }
  }
  m->n = kept;
  gone_expire(m, now_ns);
  m->st.evicted += n;
  return n;
}

/* ------------------------------------------------------------ queries */

size_t twmon_vehicle_count(const twmon *m)
{
  return m->n;
}

size_t twmon_vehicle_capacity(const twmon *m)
{
  return m->cap;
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
