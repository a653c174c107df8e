/* twf_fleet: what makes one tiltwin-twin a member of a fleet of twins: its
 * shard (which vehicles' states it reads), its role (primary or hot standby:
 * the ownership strength of its TwinEstimate writer), the warm-up gate that
 * keeps a twin quiet after its start until its history is warm, and
 * the watch over the other twins that reports two primaries for one shard
 * and vehicles no primary serves. */
#ifndef TWF_FLEET_H
#define TWF_FLEET_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include <dds/dds.h>

#include "tiltwin.h"
#include "tw_qos.h"
#include "tw_shard.h"

#define TWF_STANDBY_HOLD 20 /* estimates: 0.2 s (TW_QOS_ESTIMATE_LEASE_NS) of a vehicle at 100 Hz */

typedef struct twf_config {
  tw_shard shard; /* count 0: every vehicle */
  bool standby;   /* publish at TW_QOS_STRENGTH_STANDBY instead of _PRIMARY */
  double warmup;  /* s: after the start, compute but publish nothing this long */
} twf_config;

/* No sharding, primary, no warm-up: a lone twin as before fleets. */
twf_config twf_default_config(void);

/* The ChassisState reader of the shard's partitions. Returns it, or a
 * negative DDS return code. */
dds_entity_t twf_state_reader_create(dds_entity_t pp, const twf_config *cfg);

/* Worker `worker`'s TwinEstimate writer: ownership strength of the role,
 * USER_DATA "tiltwin-twin shard=K/N strength=S" for the other twins' watch,
 * liveliness MANUAL_BY_TOPIC with the estimate lease (the worker keeps it
 * alive: every write, twf_alive_tick); its shard, role, worker and GUID said
 * in one line on log (may be NULL). Returns it, or a negative DDS return code. */
dds_entity_t twf_estimate_writer_create(dds_entity_t pp, const twf_config *cfg, int worker, FILE *log);

/* The liveliness of one worker's estimate writer (MANUAL_BY_TOPIC, the
 * estimate lease): every write renews it; a worker that has neither written
 * nor asserted for TWF_ALIVE_EVERY_NS asserts it, so an idle worker stays
 * alive while a hung one loses its writer, and its vehicles go to the
 * standby, one lease after its last write. The worker's loop must come
 * round at least that often (its waitset's timeout). */
#define TWF_ALIVE_EVERY_NS (TW_QOS_ESTIMATE_LEASE_NS / 4)

typedef struct twf_alive {
  dds_entity_t wr;   /* the worker's estimate writer */
  int64_t last_ns;   /* monotonic time of its last write or assertion, ns */
  uint64_t failures; /* dds_assert_liveliness calls that failed */
} twf_alive;

/* Starts keeping writer wr alive from monotonic now_ns (it was just made). */
void twf_alive_init(twf_alive *a, dds_entity_t wr, int64_t now_ns);

/* A write on the writer succeeded at monotonic now_ns (that renewed its lease). */
void twf_alive_wrote(twf_alive *a, int64_t now_ns);

/* Once per loop of the worker: dds_assert_liveliness when TWF_ALIVE_EVERY_NS
 * has passed since the last write or assertion. A failure is counted and
 * said on log (may be NULL) the first time only. */
void twf_alive_tick(twf_alive *a, int64_t now_ns, FILE *log, int worker);

/* The warm-up gate of one worker thread: closed for the warm-up after the
 * start, so a restarted primary takes its vehicles back from the standby
 * only once its own history is warm; and briefly after a stall. */
typedef struct twf_gate {
  int64_t stall_ns;    /* a loop gap longer than this is a stall (the estimate lease) */
  int64_t last_ns;     /* monotonic time the loop last ran, ns */
  int64_t open_ns;     /* publishing allowed from this monotonic time, ns */
  uint64_t hold_first; /* a vehicle's first this many estimates are not published (a standby's) */
  uint64_t stalls;     /* stalls seen */
  uint64_t held_back;  /* estimates computed but not published while closed */
} twf_gate;

/* A gate closed for cfg->warmup from now_ns (open at once with no warm-up). */
void twf_gate_init(twf_gate *g, const twf_config *cfg, int64_t now_ns);

/* Called once per loop of the worker at monotonic now_ns: a gap since the
 * last call longer than the estimate lease (the process was stopped or
 * starved: readers have handed its vehicles to the standby) is counted, said
 * on log (may be NULL), and closes the gate for 50 ms, so that the states
 * queued meanwhile are not published again after the standby's. */
void twf_gate_tick(twf_gate *g, int64_t now_ns, FILE *log, int worker);

/* True when the gate is open at its last tick (warm-up and stall quiet over);
 * a standby's new vehicles are held back even so (twf_gate_pass). */
bool twf_gate_open(const twf_gate *g);

/* True when estimate e may be published now; counts one held back when not.
 * A standby holds back each vehicle's first TWF_STANDBY_HOLD estimates (its
 * seq, the engine's count per vehicle): one estimate lease at 100 Hz, so a
 * live primary owns a new vehicle before the standby's estimates reach the
 * readers, and a dead one's new vehicles still get theirs within a lease. */
bool twf_gate_pass(twf_gate *g, const tiltwin_TwinEstimate *e);

/* One line on log with the gate's counts (nothing when both are 0). */
void twf_gate_print(const twf_gate *g, int worker, FILE *log);

/* The watch over the other twins (DCPSPublication, the builtin topic). */
typedef struct twf_watch twf_watch;

/* Starts watching from participant pp with this twin's cfg; reports go to
 * log. Returns 0, or TWB_EDDS / TWB_ENOMEM; *out owned by the caller. */
int twf_watch_create(dds_entity_t pp, const twf_config *cfg, FILE *log, twf_watch **out);
void twf_watch_destroy(twf_watch *w);

/* Takes what discovery learnt since the last call and reports, once per
 * change: another twin at the same strength over vehicles of this shard
 * (two primaries, or two standbys; once per twin, whatever its number of
 * workers' writers), and, from settle_ns (monotonic) on,
 * buckets no primary serves. now_ns: monotonic. */
void twf_watch_poll(twf_watch *w, int64_t now_ns, int64_t settle_ns);

/* What the watch sees of the fleet now, for /metrics. */
typedef struct twf_watch_view {
  uint32_t conflicting;    /* other twins present at this one's strength over its vehicles */
  uint64_t conflicts;      /* such twins seen since the start */
  int32_t without_primary; /* vehicle buckets (of TW_SHARD_BUCKETS) no primary serves; -1 until settled */
} twf_watch_view;

/* The view after the last twf_watch_poll, from the thread that polls. */
void twf_watch_view_get(const twf_watch *w, twf_watch_view *out);

#endif
