/* tw_traj: a TwinEstimate's trajectory in either form (see tw_traj.h). */
#include "tw_traj.h"

#include <stddef.h>

#include "twb_error.h"

static void attach_seq(dds_sequence_float *q, float *buf)
{
  q->_buffer = buf;
  q->_maximum = tiltwin_MAX_PRED;
  q->_length = 0;
  q->_release = false;
}

void tw_traj_attach(tiltwin_TwinEstimate *e, tw_traj_store *s)
{
  attach_seq(&e->traj_t, s->t);
  attach_seq(&e->traj_angle, s->angle);
  attach_seq(&e->traj_rate, s->rate);
  e->trajectory._length = 0;
}

static int reserve_seq(dds_sequence_float *q)
{
  if (q->_buffer == NULL && (q->_buffer = dds_sequence_float_allocbuf(tiltwin_MAX_PRED)) == NULL)
    return TWB_ENOMEM;
  q->_maximum = tiltwin_MAX_PRED;
  q->_release = true;
  return TWB_OK;
}

int tw_traj_reserve(tiltwin_TwinEstimate *e)
{
  if (reserve_seq(&e->traj_t) != TWB_OK || reserve_seq(&e->traj_angle) != TWB_OK ||
      reserve_seq(&e->traj_rate) != TWB_OK)
    return TWB_ENOMEM;
  return TWB_OK;
}

void tw_traj_set(tiltwin_TwinEstimate *e, uint32_t k, float t, float angle, float rate)
{
  e->traj_t._buffer[k] = t;
  e->traj_angle._buffer[k] = angle;
  e->traj_rate._buffer[k] = rate;
}

void tw_traj_set_length(tiltwin_TwinEstimate *e, uint32_t n)
{
  e->traj_t._length = e->traj_angle._length = e->traj_rate._length = n;
}

int tw_traj_is_current(const tiltwin_TwinEstimate *e)
{
  return e->traj_t._length > 0 || e->traj_angle._length > 0 || e->traj_rate._length > 0 ||
         e->trajectory._length == 0;
}

static uint32_t min_u32(uint32_t a, uint32_t b)
{
  return a < b ? a : b;
}

uint32_t tw_traj_length(const tiltwin_TwinEstimate *e)
{
  if (!tw_traj_is_current(e))
    return e->trajectory._length;
  return min_u32(e->traj_t._length, min_u32(e->traj_angle._length, e->traj_rate._length));
}

tiltwin_TiltPoint tw_traj_point(const tiltwin_TwinEstimate *e, uint32_t k)
{
  if (!tw_traj_is_current(e))
    return e->trajectory._buffer[k];
  return (tiltwin_TiltPoint){e->traj_t._buffer[k], e->traj_angle._buffer[k], e->traj_rate._buffer[k]};
}
