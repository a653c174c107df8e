/* twmon_truth: the validation mode: the twin's estimate against the plant's
 * truth of the same seq (axis angle and distance, static margin error),
 * while the truth's roll is below TWM_FOOTPRINT_ROLL_MAX. */
#include "twmon_core.h"

#include <math.h>
#include <string.h>

#include "twb_math.h"
#include "twm_margins.h"
#include "twmon_internal.h"
#include "twmon_tilt.h"

unsigned twmon__wheel_pair(const uint8_t w[2])
{
  return (w[0] < 4 && w[1] < 4) ? (1u << w[0]) | (1u << w[1]) : 0u;
}

void twmon__keep_attitude(twmon_vehicle *v, const tiltwin_ChassisState *s)
{
  v->att_seq[s->seq % TWMON_ATT_RING] = s->seq;
  memcpy(v->att_q[s->seq % TWMON_ATT_RING], s->att_q, sizeof v->att_q[0]);
}

/* The attitude of the vehicle's accepted state `seq`, or NULL. */
static const double *attitude_of(const twmon_vehicle *v, uint64_t seq)
{
  int k = (int)(seq % TWMON_ATT_RING);
  return seq != 0 && v->att_seq[k] == seq ? v->att_q[k] : NULL;
}

/* Twin against truth for the same seq: the truth (world G) is brought into
 * the twin's heading-free frame Gl with that state's attitude, and each axis
 * is taken relative to its own CoM (O's position in G is not on the wire). */
void twmon__compare_truth(twmon *m, twmon_vehicle *v)
{
  const twmon_est_summary *e = &v->est;
  const twmon_truth_summary *t = &v->truth;
  if (!e->valid || !t->valid || e->state_seq != t->seq || v->compared_seq == t->seq)
    return;
  const double *q = attitude_of(v, t->seq);
  double pe[3], pt_g[3], pt[3], dt[3], ang, dist;
  twb_sub(e->axis_point, e->com, pe);
  twb_sub(t->axis_point, t->com, pt_g);
  if (q == NULL || twmon_world_to_level(q, pt_g, pt) != 0 || twmon_world_to_level(q, t->axis_dir, dt) != 0)
    return;
  ang = twmon_angle_between(e->axis_dir, dt);
  dist = twmon_line_distance(pe, e->axis_dir, pt, dt);
  if (ang < 0.0 || dist < 0.0)
    return;
  v->compared_seq = t->seq;
  twmon__run_add(&m->st.val_margin, e->static_margin - t->static_margin);
  m->st.val_compared++;
  if (e->axis_pair != t->axis_pair)
    return; /* another edge: on level ground left and right tie, which one is named is arbitrary */
  m->st.val_same_axis++;
  twmon__run_add(&m->st.val_axis_angle, ang);
  twmon__run_add(&m->st.val_axis_dist, dist);
}

void twmon_on_truth(twmon *m, const tiltwin_PlantTruth *t)
{
  if (!twmon__serves(m, t->vehicle_id))
    return;
  twmon_vehicle *v = twmon__for_sample(m, t->vehicle_id, false, NULL);
  if (v == NULL)
    return; /* it left (its last truths may follow its dispose), or out of memory */
  m->st.truths++;
  twmon_truth_summary *s = &v->truth;
  s->valid = isfinite(t->static_margin) && fabs(t->tilt_angle) < TWM_FOOTPRINT_ROLL_MAX;
  s->seq = t->seq;
  memcpy(s->axis_point, t->axis_point, sizeof s->axis_point);
  memcpy(s->axis_dir, t->axis_dir, sizeof s->axis_dir);
  memcpy(s->com, t->com, sizeof s->com);
  s->axis_pair = twmon__wheel_pair(t->axis_wheels);
  s->static_margin = t->static_margin;
  twmon__compare_truth(m, v);
}
