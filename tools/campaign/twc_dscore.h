/* twc_dscore: a dds run's outcome from its files: the plants' logs (the
 * truth: faults, margins, tip-overs), the monitor's alert log and the late
 * reader's samples, scored by tws_score's rules (the tracker) into the same
 * outcome fields as an inproc run, plus the STALE alerts from the network or
 * process fault on and whether the alert log and the late reader agree. */
#ifndef TWC_DSCORE_H
#define TWC_DSCORE_H

#include <stddef.h>

#include "twc_gen.h"
#include "twc_score.h"
#include "twc_world.h"

/* Run r's outcome into *o from the files in dir (twc_world_run's) and its
 * world's result w. Returns 0, or TWB_EIO / TWB_EPARSE / TWB_ENOMEM with one
 * line in err (a file missing or malformed); *o is then a failed outcome. */
int twc_dscore_outcome(const twc_spec *s, const twc_run *r, const char *dir, const twc_world_result *w,
                       twc_outcome *o, char *err, size_t errlen);

/* Run r's alerts_dropped in *o (scored from dir) against its baseline, the
 * run of its grid cell without a network or process fault (scored from
 * baseline_dir: the same plants and seed): a clear the baseline makes too,
 * of the same vehicle and kind in the same window, was not the fault's. No
 * change without a fault. Returns 0, or TWB_EIO / TWB_EPARSE / TWB_ENOMEM
 * with one line in err (*o then as it was). */
int twc_dscore_dropped_vs(const twc_spec *s, const twc_run *r, const char *dir, const char *baseline_dir,
                          twc_outcome *o, char *err, size_t errlen);

#endif
