/* lg_record: loads the ChassisState samples of one vehicle from a plant log
 * (tiltwin-plant --log, JSON lines, docs/plant.md) for the load generator. */
#ifndef LG_RECORD_H
#define LG_RECORD_H

#include <stddef.h>
#include <stdint.h>

#include "tiltwin.h"

typedef struct lg_record {
  tiltwin_ChassisState *state; /* samples in file order (owned) */
  size_t n;                    /* how many */
  uint32_t vehicle_id;         /* the vehicle they belong to */
  int64_t period_ns;           /* ns, median spacing of their t_ns */
} lg_record;

/* Reads the "state" lines of vehicle `vehicle_id` (or, when it is
 * UINT32_MAX, of the first vehicle in the file) from `path`. Returns 0, or
 * -1 with a one-line message naming file, line and field in err (bad file:
 * the caller exits with status 2). On success the caller frees with
 * lg_record_free. */
int lg_record_load(const char *path, uint32_t vehicle_id, lg_record *out, char *err, size_t errlen);

void lg_record_free(lg_record *r);

#endif
