/* twt_bounce: the twin's prediction on tyres that slide: the machine as a
 * free body on its tyres (twm_bounce) from the state, about the same tip
 * edge as the rigid tilt, and the ground it needs: where the ground is
 * under O, from the loaded wheels' deflections, carried through a flight by
 * O's measured velocity (docs/twin.md, "Tyres that slide"). */
#include <math.h>
#include <string.h>

#include "twb_error.h"
#include "twb_math.h"
#include "twm_attitude.h"
#include "twm_bounce.h"
#include "twm_kin.h"
#include "twt_internal.h"

/* The ground's unit normal (Gl) the machine stands or flies over: the one
 * last seen under all four wheels while the machine stood still (body rate
 * under stance_rate), else level. Under three it may be an obstacle's (a
 * wheel on a hump tilts it by the hump's height over the track), which a
 * landing does not meet; in motion the plane of the wheels tilts with their
 * deflections' difference (5 cm over the 2.2 m track is 1.3 deg, which at
 * 5 m/s carries a height integrated along it off by 0.1 m/s). */
static void ground_normal(const twt__vehicle *v, double n[3])
{
  static const double level[3] = {0.0, 0.0, 1.0};
  memcpy(n, twb_norm(v->ground4_Gl) > 0.5 ? v->ground4_Gl : level, 3 * sizeof(double));
}

void twt__track_ground(const twt_engine *e, twt__vehicle *v, const tiltwin_ChassisState *s, const twt__estimate *x)
{
  double n[3], v_Gl[3], h = 0.0, w = 0.0;
  if (x->loaded == TWM_NWHEELS && twb_norm(s->gyro) < e->cfg.stance_rate)
    memcpy(v->ground4_Gl, v->ground_Gl, sizeof v->ground4_Gl);
  ground_normal(v, n);
  /* on each loaded wheel the ground lies the tyre's radius less its
   * deflection (load / k) under the wheel's centre; weighted by the load, as
   * a wheel leaving the ground still reads a few kN for a few samples */
  for (int k = 0; k < TWM_NWHEELS; k++)
    if (x->in_contact[k] && x->load[k] > 0.0) {
      double c[3];
      twb_mv(TWB_CM33(x->R), x->bodies.wheel_centre[k], c);
      h += x->load[k] * (-twb_dot(n, c) + e->chassis.r - x->load[k] / e->chassis.tyre_kz);
      w += x->load[k];
    }
  if (v->ground_h_ok) { /* O's climb since the last sample */
    twb_mv(TWB_CM33(x->R), s->vel, v_Gl);
    v->ground_h += twb_dot(n, v_Gl) * x->dt;
  }
  if (w > 0.0 && !v->ground_h_ok) {
    v->ground_h = h / w;
    v->ground_h_ok = 1;
  } else if (w > 0.0) { /* the wheels pull it toward their ground over TWT_GROUND_TAU */
    v->ground_h += (h / w - v->ground_h) * (1.0 - exp(-x->dt / TWT_GROUND_TAU));
  }
}

/* The CoM's lever about the edge through wheels a and b in sample o, seen
 * from above, positive toward inward's side (the support). */
static double lever_about(const twm_bounce_sample *o, int a, int b, const double inward[3])
{
  double e[3], w[3], d[3], len;
  twb_sub(o->wheel[b], o->wheel[a], e);
  len = hypot(e[0], e[1]);
  if (!(len > 1e-6))
    return 0.0;
  w[0] = -e[1] / len;
  w[1] = e[0] / len;
  w[2] = 0.0;
  if (twb_dot(w, inward) < 0.0) {
    w[0] = -w[0];
    w[1] = -w[1];
  }
  twb_sub(o->com, o->wheel[a], d);
  return twb_dot(d, w);
}

/* The run into the vehicle's stored prediction: the tilt and its rate about
 * the edge's tip axis, the first peak, and the tip: the first sample whose
 * CoM has passed the edge while still tilting outward. */
static void store_bounce(twt__vehicle *v, const twm_bounce_sample *o, int n, const twm_edge *ed, int64_t t_ns)
{
  int peaked = 0;
  double lever_prev = 0.0;
  v->pred.valid = 1;
  v->pred.t_ns = t_ns;
  v->pred.from = ed->from;
  v->pred.to = ed->to;
  v->pred.tips = 0;
  v->pred.t_tip = -1.0;
  for (int k = 0; k < n; k++) {
    double a = 0.0, r = 0.0, lever = lever_about(&o[k], ed->from, ed->to, ed->inward);
    (void)twm_attitude_tilt(o[k].att_q, ed->tip_axis, &a);
    (void)twm_attitude_tilt_rate(o[k].att_q, o[k].gyro, ed->tip_axis, &r);
    v->pred.angle[k] = (float)a;
    v->pred.rate[k] = (float)r;
    if (k == 0 || (!peaked && a > v->pred.peak)) {
      v->pred.peak = a;
      v->pred.t_peak = o[k].t;
    }
    peaked |= k > 0 && r <= 0.0 && v->pred.rate[k - 1] > 0.0f;
    if (!v->pred.tips && lever < 0.0 && r >= 0.0) {
      double f = k > 0 && lever_prev > 0.0 ? lever_prev / (lever_prev - lever) : 1.0;
      v->pred.tips = 1;
      v->pred.t_tip = k > 0 ? o[k - 1].t + f * (o[k].t - o[k - 1].t) : 0.0;
    }
    lever_prev = lever;
  }
  v->pred.n = (uint32_t)n;
}

/* The plane of unit upward normal n that O (Gl's origin) is h above, as a
 * twm_ground: z = z0 + sx x + sy y through the point -h n. */
static void plane_through(const double n[3], double h, twm_ground *g)
{
  twm_ground_flat(g);
  g->slope_x = -n[0] / n[2];
  g->slope_y = -n[1] / n[2];
  g->z0 = -h * n[2] - g->slope_x * (-h * n[0]) - g->slope_y * (-h * n[1]);
}

int twt__predict_bounce(twt_engine *e, twt__vehicle *v, const tiltwin_ChassisState *s, const twt__estimate *x,
                        const twm_edge *ed, const twm_joints *j0)
{
  twm_bounce_sample o[TWM_TILT_MAXOUT];
  twm_bounce_start st;
  double n[3];
  int rc;
  memset(&st, 0, sizeof st);
  st.j0 = *j0;
  twm_quat_from_R(TWB_CM33(x->R), st.att_q);
  memcpy(st.gyro, s->gyro, sizeof st.gyro);
  memcpy(st.com, x->com, sizeof st.com);
  memcpy(st.vel_O, s->vel, sizeof st.vel_O);
  ground_normal(v, n);
  plane_through(n, v->ground_h, &st.ground);
  st.tyre_k = e->chassis.tyre_kz;
  st.tyre_c = isnan(e->cfg.tyre_damping) ? e->chassis.tyre_cz : e->cfg.tyre_damping;
  if (e->bounce == NULL && (rc = twm_bounce_create(&e->bounce)) != TWB_OK)
    return rc;
  if ((rc = twm_bounce_run(e->bounce, &e->chassis, &st, e->cfg.horizon, e->cfg.nout, o)) != TWB_OK)
    return rc;
  store_bounce(v, o, e->cfg.nout, ed, s->t_ns);
  return TWB_OK;
}
