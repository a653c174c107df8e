/* twmon_snapshot: a plain copy of what the monitor knows, taken by the
 * thread that owns the core (the DDS loop) and read by others (the HTTP
 * threads' metrics, JSON and live view) without touching the core. */
#ifndef TWMON_SNAPSHOT_H
#define TWMON_SNAPSHOT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "twmon_core.h"

/* One vehicle. NaN marks what is not known yet. */
typedef struct twmon_row {
  uint32_t id;
  double tilt;             /* rad, measured about the last estimate's tilt axis */
  double tilt_rate;        /* rad/s */
  double pred_tilt;        /* rad, the tilt the twin predicted for the last state's time */
  double static_margin;    /* m, the last estimate's */
  double dem;              /* J, dynamic energy margin */
  double fa;               /* N m, force-angle measure */
  double time_to_tip;      /* s, after the last estimate's time; NaN when no tip is predicted */
  double state_age;        /* s, since the last accepted ChassisState arrived */
  double est_age;          /* s, since the last accepted TwinEstimate arrived */
  double twin_lag;         /* s, the last accepted state's data time less the last accepted estimate's: how
                              far the twin is behind (STALE_TWIN beyond stale_twin); NaN without both */
  int64_t state_t_ns;      /* ns, data time of the last accepted state (0: none) */
  bool active[TWMON_NKINDS];    /* alert of that kind active */
  uint64_t alert_id[TWMON_NKINDS]; /* ... its id */
} twmon_row;

typedef struct twmon_snapshot {
  int64_t t_ns;                 /* ns, monotonic time it was taken */
  uint32_t monitor_id;
  tw_shard shard;               /* the vehicles monitored (count 0: every vehicle) */
  twmon_stats st;               /* the core's counters */
  size_t active[TWMON_NKINDS];  /* active alerts by kind, over all vehicles */
  size_t n;                     /* vehicles */
  twmon_row *rows;              /* sorted by id */
} twmon_snapshot;

/* Copies m's state at monotonic time now_ns (ns) into *out (rows allocated:
 * twmon_snapshot_free). Returns 0 or TWB_ENOMEM (*out then empty). */
int twmon_snapshot_take(const twmon *m, int64_t now_ns, twmon_snapshot *out);

/* The row of vehicle id, or NULL. */
const twmon_row *twmon_snapshot_find(const twmon_snapshot *s, uint32_t id);

/* Frees the rows (the struct itself is the caller's). */
void twmon_snapshot_free(twmon_snapshot *s);

#endif
