/* twp_log: the plant's JSON-lines log: one line per published state and
 * truth sample, per fault onset and end, per vehicle event (tip-over,
 * finish) and per start and end of an episode (relief, stops, bottoming). Same scenario and seed: byte-identical file. Format: docs/plant.md. */
#ifndef TWP_LOG_H
#define TWP_LOG_H

#include <stddef.h>
#include <stdint.h>

#include "tiltwin.h"
#include "twp_scenario.h"
#include "twp_vehicle.h"

typedef struct twp_log twp_log;

/* Opens (truncates) path for writing. Returns 0, or TWB_EIO / TWB_ENOMEM
 * with a reason in err. */
int twp_log_open(const char *path, twp_log **out, char *err, size_t errlen);

/* Flushes and closes; returns 0, or TWB_EIO when any write failed. NULL is fine. */
int twp_log_close(twp_log *log);

/* The writers below return 0, or TWB_ENOMEM / TWB_EIO when the record could
 * not be built or written (twp_log_close reports it too). */

/* One state sample; delay_s > 0 when it was held back by a delay fault. */
int twp_log_state(twp_log *log, const tiltwin_ChassisState *st, double delay_s);

/* One truth sample; table_tilt (rad) is the tilt table's angle (0 otherwise). */
int twp_log_truth(twp_log *log, const tiltwin_PlantTruth *tr, double table_tilt);

/* A fault onset (start = 1) or end of fault ft of vehicle id at t_ns. */
int twp_log_fault(twp_log *log, uint32_t id, int64_t t_ns, const twp_fault *ft, int index, int start);

/* A vehicle event ("tipover", "finish", "dropped", "command": an ActuatorCommand took effect). */
int twp_log_event(twp_log *log, uint32_t id, int64_t t_ns, const char *what);

/* The start or end of episode ev of vehicle id at t_ns: an "event" record
 * named after its kind with "phase" start or end, "wheel" (not for the
 * articulation) and, at the end, "peak" (SI: N or N m, twp_vehicle_event). */
int twp_log_episode(twp_log *log, uint32_t id, int64_t t_ns, const twp_vehicle_event *ev);

#endif
