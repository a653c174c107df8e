/* mon_fixture: what the monitor core's unit tests share: an emit sink that
 * records (and can refuse) events, calm states and estimates of a machine on
 * level ground, a monitor with the default configuration. */
#ifndef MON_FIXTURE_H
#define MON_FIXTURE_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "mon_test.h"
#include "tw_traj.h"
#include "twmon_core.h"

#define MS 1000000LL
#define S 1000000000LL

#define MAXREC 64

/* Emit sink: records every event; can refuse the next `refuse` events. */
typedef struct sink {
  tiltwin_Alert rec[MAXREC];
  int n;
  int refuse;
} sink;

static inline int sink_emit(void *ud, const tiltwin_Alert *a)
{
  sink *s = ud;
  if (s->refuse > 0) {
    s->refuse--;
    return TWB_EIO;
  }
  assert_true(s->n < MAXREC);
  s->rec[s->n++] = *a;
  return 0;
}

static inline int count(const sink *s, int kind, int state)
{
  int n = 0;
  for (int i = 0; i < s->n; i++)
    n += (int)s->rec[i].kind == kind && (int)s->rec[i].state == state;
  return n;
}

static inline const tiltwin_Alert *find(const sink *s, int kind, int state)
{
  for (int i = 0; i < s->n; i++)
    if ((int)s->rec[i].kind == kind && (int)s->rec[i].state == state)
      return &s->rec[i];
  return NULL;
}

static inline tiltwin_ChassisState state_at(uint32_t vid, uint64_t seq, int64_t t_ns, double roll)
{
  tiltwin_ChassisState s;
  memset(&s, 0, sizeof s);
  s.vehicle_id = vid;
  s.seq = seq;
  s.t_ns = t_ns;
  s.att_q[0] = cos(roll / 2); /* roll about +x: toward the right edge, tip axis +x */
  s.att_q[1] = sin(roll / 2);
  for (int k = 0; k < 4; k++) {
    s.leg_length[k] = 1.6;
    s.leg_cyl_force[k] = 4.0e4;
  }
  s.accel[2] = 9.81;
  return s;
}

/* The contacts of the machine's four wheels (x forward, y left, m). */
static const double wheel_x[4] = {1.5, 1.5, -1.5, -1.5}, wheel_y[4] = {1.1, -1.1, 1.1, -1.1};

/* A calm estimate about the right edge (tip axis +x), four wheels loaded on
 * level ground, flat predicted tilt `angle`. */
static inline tiltwin_TwinEstimate estimate_at(uint32_t vid, uint64_t seq, int64_t t_ns, double angle,
                                        tw_traj_store *pts, uint32_t npts)
{
  tiltwin_TwinEstimate e;
  memset(&e, 0, sizeof e);
  tw_traj_attach(&e, pts);
  e.vehicle_id = vid;
  e.seq = seq;
  e.state_seq = seq;
  e.t_ns = t_ns;
  e.axis_dir[0] = 1.0;
  e.axis_point[1] = -1.3;
  e.com[2] = 1.3;
  e.static_margin = 1.3;
  e.dyn_energy_margin = 1.0e5;
  e.fa_measure = 1.5e5;
  e.tilt_angle = angle;
  e.horizon = 2.0;
  e.time_to_tip = -1.0;
  for (int k = 0; k < 4; k++) {
    e.contact[k][0] = wheel_x[k];
    e.contact[k][1] = wheel_y[k];
    e.in_contact[k] = true;
  }
  for (uint32_t k = 0; k < npts; k++)
    tw_traj_set(&e, k, (float)(2.0 * k / (npts - 1)), (float)angle, 0.0f);
  tw_traj_set_length(&e, npts);
  return e;
}

static inline twmon *make(sink *s, twmon_config *c)
{
  memset(s, 0, sizeof *s);
  *c = twmon_config_default();
  twmon *m = twmon_create(c, sink_emit, s);
  assert_non_null(m);
  return m;
}

static inline uint32_t lcg(uint32_t *x)
{
  *x = *x * 1664525u + 1013904223u;
  return *x >> 8;
}

#endif
