/* twc_world: one run of dds mode: the real tiltwin-plant (one per plant
 * host), tiltwin-twin and tiltwin-monitor as separate processes, on loopback
 * (a discovery tag of the run's own) or on hosts simulated by network
 * namespaces on one bridge; the run's network fault (nftables inside a
 * host's namespace) or process fault (SIGKILL, SIGSTOP) at its time; after
 * the plants end, a late-joining reader of the Alert topic beside the
 * monitor. Every process is stopped by pid and every namespace deleted on
 * every way out. */
#ifndef TWC_WORLD_H
#define TWC_WORLD_H

#include <stddef.h>

#include "twc_gen.h"
#include "twc_spec.h"

enum { TWC_PROG_PLANT, TWC_PROG_TWIN, TWC_PROG_MONITOR, TWC_PROG_TOPIC, TWC_NPROG };

typedef struct twc_world_opts {
  const twc_spec *spec;
  const twc_run *run;
  const char *dir;               /* the run's folder (created): logs, stderr of each process, DDS configuration */
  const char *prog[TWC_NPROG];   /* the programs' paths */
  const char *ns_prefix;         /* its namespaces' names begin with it (unique to the campaign and the run) */
  const char *tag;               /* the Discovery tag of its processes */
  const char *mon_opt;           /* a threshold option of the monitor ("--div-angle") and its value, or NULL */
  const char *mon_val;
  double duration;               /* s, the plants' run */
} twc_world_opts;

typedef struct twc_world_result {
  double dist_start, dist_end;   /* s on the plants' clock: the fault applied, healed; NaN: not */
  int monitor_at_end;            /* 1: the monitor ran at the end, the late reader read it */
  int plants_failed;             /* plants that exited with a non-zero status */
} twc_world_result;

/* Runs the world of o->run; its files in o->dir: plant-HOST.jsonl (the
 * plant's log), alerts.jsonl (the monitor's), late.jsonl (the late reader's
 * samples), NAME.err. Returns 0, or TWB_EIO with one line in err (a process
 * did not start, a namespace could not be made, the plants did not end). */
int twc_world_run(const twc_world_opts *o, twc_world_result *res, char *err, size_t errlen);

/* Deletes every network namespace whose name begins with prefix, and the
 * notification sockets /tmp/PREFIX*.sock (what a killed worker left).
 * Returns how many namespaces. */
int twc_world_sweep(const char *prefix);

#endif
