/* bench_mon_data: synthetic input the monitor benchmarks share. */
#ifndef BENCH_MON_DATA_H
#define BENCH_MON_DATA_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "tiltwin.h"

/* A valid ChassisState of vehicle vid at data time t_ns (ns): level legs, a
 * calm roll of about 0.02 rad toward the right edge. */
static inline void bench_mon_fill_state(tiltwin_ChassisState *s, uint32_t vid, uint64_t seq, int64_t t_ns)
{
  double roll = 0.02 + 0.01 * sin(1e-9 * (double)t_ns + vid);
  memset(s, 0, sizeof *s);
  s->vehicle_id = vid;
  s->seq = seq;
  s->t_ns = t_ns;
  s->att_q[0] = cos(roll / 2);
  s->att_q[1] = sin(roll / 2);
  s->accel[2] = 9.81;
  for (int k = 0; k < 4; k++) {
    s->leg_length[k] = 0.9;
    s->leg_cyl_force[k] = 4.0e4;
  }
}

#endif
