/* twf_fleet: shard, role, warm-up gate and the watch over the other twins. */
#include "twf_fleet.h"

#include <stdlib.h>
#include <string.h>

#include "tw_qos.h"
#include "twb_error.h"

#define USER_DATA_FMT "tiltwin-twin shard=%u/%u strength=%d"
#define WATCH_BATCH 16
/* After a stall, estimates are computed but not published this long: half a
 * state deadline, far below the estimate deadline, far above the few ms the
 * queued states take to drain. */
#define TWF_STALL_QUIET_NS (TW_QOS_STATE_DEADLINE_NS / 2)

twf_config twf_default_config(void)
{
  twf_config c = {{0, 0}, false, 0.0};
  return c;
}

static int32_t strength_of(const twf_config *cfg)
{
  return cfg->standby ? TW_QOS_STRENGTH_STANDBY : TW_QOS_STRENGTH_PRIMARY;
}

dds_entity_t twf_state_reader_create(dds_entity_t pp, const twf_config *cfg)
{
  return tw_shard_endpoint_create(pp, TW_TOPIC_STATE, TW_ROLE_READER, &cfg->shard, NULL, NULL);
}

dds_entity_t twf_estimate_writer_create(dds_entity_t pp, const twf_config *cfg, int worker, FILE *log)
{
  char ud[64];
  dds_guid_t g;
  tw_endpoint_cfg c = tw_endpoint_default_cfg();
  dds_entity_t wr;
  snprintf(ud, sizeof ud, USER_DATA_FMT, cfg->shard.index, cfg->shard.count, strength_of(cfg));
  c.strength = strength_of(cfg);
  c.user_data = ud;
  c.manual_liveliness = true; /* alive while its worker runs (twf_alive_tick) */
  /* in its buckets' partitions: a monitor of the same shard reads them alone */
  wr = tw_shard_endpoint_create(pp, TW_TOPIC_ESTIMATE, TW_ROLE_WRITER, &cfg->shard, &c, NULL);
  if (wr < 0 || log == NULL || dds_get_guid(wr, &g) != DDS_RETCODE_OK)
    return wr;
  /* the writer's GUID is what readers see (dds_get_matched_publication_data) */
  if (cfg->shard.count > 0)
    fprintf(log, "tiltwin-twin: shard %u/%u", cfg->shard.index, cfg->shard.count);
  else
    fprintf(log, "tiltwin-twin: every vehicle (no --shard)");
  fprintf(log, ", %s (ownership strength %d), worker %d's estimate writer ", cfg->standby ? "standby" : "primary",
          c.strength, worker);
  for (int k = 0; k < 16; k++)
    fprintf(log, "%02x", g.v[k]);
  fprintf(log, "\n");
  return wr;
}

/* ------------------------------------------------------------ liveliness */

void twf_alive_init(twf_alive *a, dds_entity_t wr, int64_t now_ns)
{
  a->wr = wr;
  a->last_ns = now_ns;
  a->failures = 0;
}

void twf_alive_wrote(twf_alive *a, int64_t now_ns)
{
  a->last_ns = now_ns;
}

void twf_alive_tick(twf_alive *a, int64_t now_ns, FILE *log, int worker)
{
  dds_return_t rc;
  if (now_ns - a->last_ns < TWF_ALIVE_EVERY_NS)
    return;
  /* Cyclone 0.10.2 renews the lease of a writer still alive; one that has
   * lapsed (after a hang) comes back with its next write, not with this. */
  if ((rc = dds_assert_liveliness(a->wr)) == DDS_RETCODE_OK) {
    a->last_ns = now_ns;
    return;
  }
  if (a->failures++ == 0 && log != NULL)
    fprintf(log, "tiltwin-twin: worker %d: asserting its estimate writer's liveliness failed: %s (counted from now "
                 "on)\n", worker, dds_strretcode(rc));
}

/* ------------------------------------------------------------ warm-up gate */

void twf_gate_init(twf_gate *g, const twf_config *cfg, int64_t now_ns)
{
  g->stall_ns = TW_QOS_ESTIMATE_LEASE_NS;
  g->last_ns = now_ns;
  g->open_ns = now_ns + (int64_t)(cfg->warmup * 1e9);
  g->hold_first = cfg->standby ? TWF_STANDBY_HOLD : 0;
  g->stalls = 0;
  g->held_back = 0;
}

void twf_gate_tick(twf_gate *g, int64_t now_ns, FILE *log, int worker)
{
  int64_t gap = now_ns - g->last_ns;
  g->last_ns = now_ns;
  if (gap <= g->stall_ns)
    return;
  /* Readers gave this twin's vehicles to the standby after one lease. What
   * its reader takes first now are states queued during the stall, which the
   * standby has estimated already: computed, not published, for a moment
   * (the socket's backlog drains in a few ms). Not for the warm-up: the
   * vehicles come back with the first estimate its writer sends, and that
   * may be one it still held from before the stall (a retransmit); a long
   * quiet time would leave them without estimates (docs/twin.md "Fleets"). */
  g->stalls++;
  if (g->open_ns < now_ns + TWF_STALL_QUIET_NS)
    g->open_ns = now_ns + TWF_STALL_QUIET_NS;
  if (log != NULL)
    fprintf(log, "tiltwin-twin: worker %d stalled for %.3f s (stopped or starved)\n", worker, (double)gap * 1e-9);
}

bool twf_gate_open(const twf_gate *g)
{
  return g->last_ns >= g->open_ns;
}

bool twf_gate_pass(twf_gate *g, const tiltwin_TwinEstimate *e)
{
  if (twf_gate_open(g) && e->seq > g->hold_first)
    return true;
  g->held_back++;
  return false;
}

void twf_gate_print(const twf_gate *g, int worker, FILE *log)
{
  if (g->held_back > 0 || g->stalls > 0)
    fprintf(log, "tiltwin-twin: worker %d: %llu estimates held back in the warm-up, %llu stalls\n", worker,
            (unsigned long long)g->held_back, (unsigned long long)g->stalls);
}

/* ------------------------------------------------------------ the watch */

typedef struct peer {
  dds_guid_t key;  /* one TwinEstimate writer of another twin (one per worker) */
  dds_guid_t participant; /* that twin's participant */
  tw_shard shard;
  int32_t strength;
} peer;

struct twf_watch {
  dds_entity_t rd;     /* DCPSPublication */
  dds_guid_t self;     /* this twin's participant */
  twf_config cfg;
  FILE *log;
  peer *peers;
  size_t n, cap;
  bool changed;        /* a twin came or went since the coverage was last checked */
  bool reported[TW_SHARD_BUCKETS]; /* uncovered in the last coverage report */
  int32_t without_primary;         /* buckets uncovered at the last check; -1 before the first */
  uint64_t conflicts;
};

int twf_watch_create(dds_entity_t pp, const twf_config *cfg, FILE *log, twf_watch **out)
{
  twf_watch *w = calloc(1, sizeof *w);
  if (w == NULL)
    return TWB_ENOMEM;
  w->cfg = *cfg;
  w->log = log;
  w->changed = true;
  w->without_primary = -1;
  if (dds_get_guid(pp, &w->self) != DDS_RETCODE_OK ||
      (w->rd = dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, NULL, NULL)) < 0) {
    free(w);
    return TWB_EDDS;
  }
  *out = w;
  return 0;
}

void twf_watch_destroy(twf_watch *w)
{
  if (w == NULL)
    return;
  (void)dds_delete(w->rd);
  free(w->peers);
  free(w);
}

static peer *find_peer(twf_watch *w, const dds_guid_t *key)
{
  for (size_t i = 0; i < w->n; i++)
    if (memcmp(&w->peers[i].key, key, sizeof *key) == 0)
      return &w->peers[i];
  return NULL;
}

/* True when a writer of the twin with participant GUID pp is known already. */
static bool has_participant(const twf_watch *w, const dds_guid_t *pp)
{
  for (size_t i = 0; i < w->n; i++)
    if (memcmp(&w->peers[i].participant, pp, sizeof *pp) == 0)
      return true;
  return false;
}

/* The shard and strength a twin's writer announces; false for any other writer. */
static bool parse_twin(const dds_builtintopic_endpoint_t *ep, tw_shard *sh, int32_t *strength)
{
  void *ud = NULL;
  size_t sz = 0;
  char buf[64];
  bool ok;
  if (strcmp(ep->topic_name, tw_topic_name(TW_TOPIC_ESTIMATE)) != 0 || !dds_qget_userdata(ep->qos, &ud, &sz))
    return false;
  ok = sz > 0 && sz < sizeof buf;
  if (ok) {
    memcpy(buf, ud, sz);
    buf[sz] = '\0';
    ok = sscanf(buf, USER_DATA_FMT, &sh->index, &sh->count, strength) == 3 && sh->index < sh->count + (sh->count == 0);
  }
  dds_free(ud);
  return ok;
}

/* True when twin p serves vehicles of this one at the same strength. */
static bool conflicts_with(const twf_watch *w, const peer *p)
{
  return p->strength == strength_of(&w->cfg) && tw_shard_overlap(&p->shard, &w->cfg.shard);
}

static void check_conflict(twf_watch *w, const peer *p)
{
  if (!conflicts_with(w, p))
    return;
  w->conflicts++;
  if (w->log != NULL)
    fprintf(w->log,
            "tiltwin-twin: shard configuration error: another twin (shard %u/%u) serves vehicles of this one's "
            "(shard %u/%u) at the same strength %d: two %s; readers keep one by GUID (check --shard and --standby)\n",
            p->shard.index, p->shard.count, w->cfg.shard.index, w->cfg.shard.count, p->strength,
            w->cfg.standby ? "standbys" : "primaries");
}

static void add_peer(twf_watch *w, const dds_builtintopic_endpoint_t *ep)
{
  peer p;
  bool known_twin;
  if (memcmp(&ep->participant_key, &w->self, sizeof w->self) == 0 || find_peer(w, &ep->key) != NULL ||
      !parse_twin(ep, &p.shard, &p.strength))
    return;
  if (w->n == w->cap) {
    size_t cap = w->cap ? 2 * w->cap : 8;
    peer *np = realloc(w->peers, cap * sizeof *np);
    if (np == NULL)
      return; /* out of memory: this twin goes unwatched, nothing else breaks */
    w->peers = np;
    w->cap = cap;
  }
  /* a twin's workers' writers announce the same shard and strength: judged once per twin */
  known_twin = has_participant(w, &ep->participant_key);
  p.key = ep->key;
  p.participant = ep->participant_key;
  w->peers[w->n++] = p;
  w->changed = true;
  if (!known_twin)
    check_conflict(w, &p);
}

static void drop_peer(twf_watch *w, const dds_guid_t *key)
{
  peer *p = find_peer(w, key);
  if (p == NULL)
    return;
  *p = w->peers[--w->n];
  w->changed = true;
}

static bool bucket_has_primary(const twf_watch *w, uint32_t b)
{
  tw_shard one = {b, TW_SHARD_BUCKETS};
  if (!w->cfg.standby && tw_shard_overlap(&w->cfg.shard, &one))
    return true;
  for (size_t i = 0; i < w->n; i++)
    if (w->peers[i].strength == TW_QOS_STRENGTH_PRIMARY && tw_shard_overlap(&w->peers[i].shard, &one))
      return true;
  return false;
}

/* Says which buckets have no primary, when that set changed. */
static void check_coverage(twf_watch *w)
{
  bool now[TW_SHARD_BUCKETS];
  char list[128];
  size_t used = 0;
  uint32_t missing = 0;
  bool same = true;
  for (uint32_t b = 0; b < TW_SHARD_BUCKETS; b++) {
    now[b] = !bucket_has_primary(w, b);
    same = same && now[b] == w->reported[b];
    if (now[b] && missing++ < 8 && used < sizeof list)
      used += (size_t)snprintf(list + used, sizeof list - used, "%s%u", missing > 1 ? ", " : "", b);
  }
  w->without_primary = (int32_t)missing;
  if (same)
    return;
  memcpy(w->reported, now, sizeof now);
  if (w->log == NULL)
    return;
  if (missing == 0)
    fprintf(w->log, "tiltwin-twin: every vehicle bucket has a primary twin\n");
  else
    fprintf(w->log, "tiltwin-twin: no primary twin serves %u of %u vehicle buckets (vehicle_id %% %u = %s%s)\n",
            missing, TW_SHARD_BUCKETS, TW_SHARD_BUCKETS, list, missing > 8 ? ", ..." : "");
}

void twf_watch_poll(twf_watch *w, int64_t now_ns, int64_t settle_ns)
{
  void *buf[WATCH_BATCH];
  dds_sample_info_t info[WATCH_BATCH];
  dds_return_t n;
  do {
    memset(buf, 0, sizeof buf);
    if ((n = dds_take(w->rd, buf, info, WATCH_BATCH, WATCH_BATCH)) <= 0)
      break;
    for (int i = 0; i < n; i++) {
      const dds_builtintopic_endpoint_t *ep = buf[i];
      if (info[i].valid_data && info[i].instance_state == DDS_IST_ALIVE)
        add_peer(w, ep);
      else
        drop_peer(w, &ep->key);
    }
    (void)dds_return_loan(w->rd, buf, n);
  } while (n == WATCH_BATCH);
  if (w->changed && now_ns >= settle_ns) {
    w->changed = false;
    check_coverage(w);
  }
}

void twf_watch_view_get(const twf_watch *w, twf_watch_view *out)
{
  out->conflicting = 0;
  for (size_t i = 0; i < w->n; i++) {
    bool first = conflicts_with(w, &w->peers[i]);
    /* one twin, however many workers' writers it has */
    for (size_t j = 0; first && j < i; j++)
      first = memcmp(&w->peers[j].participant, &w->peers[i].participant, sizeof w->peers[i].participant) != 0;
    out->conflicting += first;
  }
  out->conflicts = w->conflicts;
  out->without_primary = w->without_primary;
}
