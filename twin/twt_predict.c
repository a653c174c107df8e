/* twt_predict: the twin's prediction stage: the tilt about the tip axis,
 * the rest shortcut, the reuse of the last prediction while it holds, and a
 * new prediction of the chassis about the axis under the lasting gravity. */
#include <math.h>
#include <string.h>

#include "tw_traj.h"
#include "twb_error.h"
#include "twb_math.h"
#include "twm_attitude.h"
#include "twm_predict.h"
#include "twt_internal.h"

/* Tilt of the chassis about edge ed now: the angle, about the edge, of the
 * far wheel's contact above the plane through the edge tilted like the
 * ground, while that wheel is in the air and at most two carry load (the
 * machine on one side, on one wheel, or flying); 0 while it is down (every
 * wheel of the polygon, or a diagonal pair the machine balances on: it
 * stands on the far wheel, whatever the edge's other wheel does). On two
 * wheels the ground is the one last seen under three or more (ground_Gl):
 * the chassis pivots on the ground it lifted from, and its far wheel lands
 * there, not where level ground would be (on a side slope or in a hollow of
 * rough ground the two differ by more than the alert's threshold). On one
 * wheel or none (thrown up by a strike) that plane may be tilted by the
 * obstacle itself, a wheel on top of it, and level is the better guess. */
static double stance_tilt(const twt__estimate *x, const twm_edge *ed, int far, const double ground_Gl[3])
{
  static const double level[3] = {0.0, 0.0, 1.0};
  const double *n = x->loaded == 2 && twb_norm(ground_Gl) > 0.5 ? ground_Gl : level;
  double d[3], up[3], w[3], h, run;
  if (x->loaded > 2 || x->in_contact[far])
    return 0.0;
  twb_axpy(n, -twb_dot(n, ed->axis), ed->axis, up); /* the ground's normal across the edge */
  twb_cross(up, ed->axis, w);
  if (twb_unit(up) < 1e-6 || twb_unit(w) < 1e-6)
    return 0.0;
  twb_sub(x->p[far], ed->p, d);
  h = twb_dot(d, up);
  run = twb_dot(d, w) * (twb_dot(w, ed->inward) < 0.0 ? -1.0 : 1.0); /* toward the polygon, in the ground's plane */
  return run > 1e-6 ? atan2(h, run) : 0.0;
}

/* The wheel off edge ed whose landing ends a tilt about it (the stance's
 * third point): the first in the polygon, but on a diagonal pair the one of
 * the pair (the machine stands on it, whatever the other off-edge wheel
 * does); -1 when the polygon has none. */
static int far_wheel(const twt__estimate *x, const twm_edge *ed)
{
  int far = -1;
  for (int i = 0; i < x->foot.n; i++) {
    int k = x->foot.index[i];
    if (k != ed->from && k != ed->to && (far < 0 || (x->loaded == 2 && x->in_contact[k] && !x->in_contact[far])))
      far = k;
  }
  return far;
}

/* The chassis stands in its stance (no tilt dynamics to predict) when every
 * wheel of the polygon carries load, the net support force passes inside
 * the polygon (force angle > 0) and the tilting kinetic energy could not
 * carry it over the edge (dynamic energy margin > 0). The one-degree-of-
 * freedom tilt starts only once a side unloads, which the next samples'
 * cylinder forces show; and the tilt rate about the axis is below
 * stance_rate, because the load estimate (a static balance of each leg)
 * lags a wheel that is leaving the ground. */
static int in_stance(const twt_engine *e, const twt__estimate *x, double phi_dot0)
{
  const twm_edge_margin *m = &x->mar.edge[x->edge];
  return x->loaded == TWM_NWHEELS && m->force_angle > 0.0 && m->dyn_energy > 0.0 &&
         fabs(phi_dot0) < e->cfg.stance_rate;
}

static void fill_rest(const twt_engine *e, double tilt, tiltwin_TwinEstimate *out)
{
  uint32_t n = (uint32_t)e->cfg.nout;
  out->peak_tilt = tilt;
  out->time_to_peak = 0.0;
  out->tips_over = false;
  out->time_to_tip = -1.0;
  tw_traj_set_length(out, n);
  for (uint32_t k = 0; k < n; k++)
    tw_traj_set(out, k, (float)(e->cfg.horizon * k / (n - 1)), (float)tilt, 0.0f);
}

/* Keeps a fresh prediction in the vehicle's record, angles absolute
 * (measured tilt + phi - phi0); after touchdown the chassis rests. */
static void store_prediction(const twt_engine *e, twt__vehicle *v, const twm_prediction *p, int64_t t_ns,
                             const twm_edge *ed, double tilt, double phi0)
{
  uint32_t n = (uint32_t)e->cfg.nout, k;
  v->pred.valid = 1;
  v->pred.t_ns = t_ns;
  v->pred.from = ed->from;
  v->pred.to = ed->to;
  v->pred.peak = tilt + p->peak_tilt - phi0; /* absolute, like tilt_angle */
  v->pred.t_peak = p->time_to_peak;
  v->pred.tips = p->tips_over != 0;
  v->pred.t_tip = p->tips_over ? p->time_to_tip : -1.0;
  for (k = 0; k < (uint32_t)p->run.n && k < n; k++) {
    v->pred.angle[k] = (float)(tilt + p->run.sample[k].phi - phi0);
    v->pred.rate[k] = (float)p->run.sample[k].phi_dot;
  }
  for (; k < n && p->run.touched && !p->tips_over; k++) {
    v->pred.angle[k] = (float)(tilt - phi0);
    v->pred.rate[k] = 0.0f;
  }
  v->pred.n = k;
}

/* The stored trajectory at time tau (s after it was made), linearly
 * interpolated; 0 when tau is beyond its end. */
static int pred_at(const twt_engine *e, const twt__vehicle *v, double tau, float *angle, float *rate)
{
  double spacing = e->cfg.horizon / (e->cfg.nout - 1), u = tau / spacing;
  uint32_t k = (uint32_t)u;
  double w = u - k;
  if (v->pred.n == 0 || tau < 0.0 || k >= v->pred.n || (k + 1 == v->pred.n && w > 1e-9))
    return 0;
  if (k + 1 == v->pred.n)
    w = 0.0;
  *angle = (float)(v->pred.angle[k] + w * (k + 1 < v->pred.n ? v->pred.angle[k + 1] - v->pred.angle[k] : 0.0));
  *rate = (float)(v->pred.rate[k] + w * (k + 1 < v->pred.n ? v->pred.rate[k + 1] - v->pred.rate[k] : 0.0));
  return 1;
}

/* The vehicle's stored prediction still describes this sample: same edge,
 * younger than predict_every, the same side of the edge's energy barrier
 * (near its top a state within the tolerances below can have energy to
 * spare where the prediction had none: reused, a prediction that does not
 * tip held TIP_IMMINENT back by up to predict_every), and the measured tilt
 * and rate within the tolerances of what it predicted for now. */
static int prediction_holds(const twt_engine *e, const twt__vehicle *v, const twt__estimate *x, int64_t t_ns,
                            double tilt, double rate)
{
  const twm_edge *ed = &x->foot.edge[x->tip];
  float a, r;
  double age = (double)(t_ns - v->pred.t_ns) * 1e-9;
  if (!v->pred.valid || age >= e->cfg.predict_every || v->pred.from != ed->from || v->pred.to != ed->to ||
      v->pred.over_barrier != x->over_barrier)
    return 0;
  if (!pred_at(e, v, age, &a, &r))
    return 0;
  return fabs(a - tilt) <= e->cfg.reuse_angle_tol && fabs(r - rate) <= e->cfg.reuse_rate_tol;
}

/* Publishes the vehicle's stored prediction, shifted to start at t_ns. */
static void emit_prediction(const twt_engine *e, const twt__vehicle *v, int64_t t_ns, tiltwin_TwinEstimate *out)
{
  double age = (double)(t_ns - v->pred.t_ns) * 1e-9, spacing = e->cfg.horizon / (e->cfg.nout - 1);
  uint32_t k;
  out->peak_tilt = v->pred.peak;
  out->time_to_peak = fmax(0.0, v->pred.t_peak - age);
  out->tips_over = v->pred.tips != 0;
  out->time_to_tip = v->pred.tips ? fmax(0.0, v->pred.t_tip - age) : -1.0;
  for (k = 0; k < (uint32_t)e->cfg.nout; k++) {
    float angle, rate;
    if (!pred_at(e, v, spacing * k + age, &angle, &rate))
      break;
    tw_traj_set(out, k, (float)(spacing * k), angle, rate);
  }
  tw_traj_set_length(out, k);
}

/* The prescribed motion over the horizon: a joint keeps its measured rate
 * only under a rate or acceleration command; otherwise its hydraulics hold
 * it, and the rate it shows now (a leg kicked by a bump) dies out at once. */
static void hold_uncommanded(const twt__vehicle *v, twm_joints *j)
{
  for (int k = 0; k < TWM_NWHEELS; k++)
    if (!(v->moving & (1u << k)))
      j->theta_dot[k] = 0.0;
  if (!(v->moving & (1u << TWM_NWHEELS)))
    j->gamma_dot = 0.0;
}

/* The gravity (O axes) the prediction tilts under, seconds ahead: gravity
 * from the attitude. The turn's load that lasts is the one the articulation
 * makes (twm_predict_chassis adds it from the joints: both axles rolling
 * without side slip); a yaw rate the articulation does not explain is not a
 * turn that lasts: a strike kicks the frame round for a moment, and a tyre
 * that slides gives no centripetal force at all (measured: the ADAMS-tyre
 * strike yaws the machine at 0.43 rad/s with the articulation straight,
 * which as a turn at 3.7 m/s would push 1.6 m/s^2 sideways for the whole
 * horizon). The accelerometer's reading, and pitch or roll rates times speed,
 * are not used either: over a bump they spike for milliseconds and in a
 * bounce the accelerometer reads free fall. The margins use the
 * instantaneous load. */
static void lasting_gravity(const twt_engine *e, const twt__estimate *x, double g_O[3])
{
  const double g_Gl[3] = {0.0, 0.0, -e->chassis.gravity};
  twb_mtv(TWB_CM33(x->R), g_Gl, g_O);
}

/* The tilt rate the prediction starts from: the angular momentum about the
 * axis over the inertia about it, L / I_a (twm_margins' axis momentum and
 * inertia: u . (I_c w + m r x v_c) over u^T I_c u + m |u x r|^2). For a
 * machine pivoting on the axis (v_c = w x r) it is the measured rate about
 * the axis; for one riding on other wheels or thrown up by a strike, its
 * wheels on the axis land first, and an impact on them keeps the angular
 * momentum about the axis: a machine spinning about its CoM turns about the
 * edge it lands on more slowly than it spins. Which case holds the load
 * estimate cannot tell in a strike (a static balance of each leg lags a
 * wheel leaving the ground), and need not: the momentum covers both. The
 * measured rate serves when the inertia is unknown. */
static double start_rate(const twt__estimate *x, double measured)
{
  const twm_edge_margin *m = &x->foot_mar.edge[x->tip];
  return m->axis_inertia > 0.0 ? m->axis_momentum / m->axis_inertia : measured;
}

int twt__predict(twt_engine *e, twt__vehicle *v, const tiltwin_ChassisState *s, const twt__estimate *x,
                 tiltwin_TwinEstimate *out)
{
  const twm_edge *ed = &x->foot.edge[x->tip];
  double tilt, phi0, phi_dot0;
  twm_chassis_tilt ct = {0};
  twm_tilt_config cfg = twm_tilt_default_config();
  twm_prediction p;
  int far = far_wheel(x, ed), rc;
  if (twm_attitude_tilt(s->att_q, ed->tip_axis, &tilt) != TWB_OK ||
      twm_attitude_tilt_rate(s->att_q, s->gyro, ed->tip_axis, &phi_dot0) != TWB_OK)
    return TWB_EINVAL;
  out->tilt_angle = tilt;
  out->tilt_rate = phi_dot0;
  if (far < 0)
    return TWB_EGEOM;
  if (in_stance(e, x, phi_dot0)) {
    e->c.rest_shortcuts++;
    v->pred.valid = 0;
    fill_rest(e, tilt, out);
    return TWB_OK;
  }
  if (prediction_holds(e, v, x, s->t_ns, tilt, phi_dot0)) {
    e->c.reused++;
    emit_prediction(e, v, s->t_ns, out);
    return TWB_OK;
  }
  ct.j0 = x->j;
  hold_uncommanded(v, &ct.j0);
  if (e->cfg.tyres_slide && v->ground_h_ok) {
    e->c.predictions++;
    if ((rc = twt__predict_bounce(e, v, s, x, ed, &ct.j0)) != TWB_OK)
      return rc;
    v->pred.over_barrier = x->over_barrier;
    emit_prediction(e, v, s->t_ns, out);
    return TWB_OK;
  }
  phi0 = stance_tilt(x, ed, far, v->ground_Gl);
  ct.chassis = &e->chassis;
  ct.bodies0 = &x->bodies; /* at the same angles: hold_uncommanded changes rates only */
  ct.wheel_a = ed->from;
  ct.wheel_b = ed->to;
  ct.wheel_c = far;
  lasting_gravity(e, x, ct.g_eff_O);
  ct.speed = e->cfg.tyres_slide ? 0.0 : s->vel[0]; /* the articulation's turn over the horizon */
  cfg.method = e->cfg.method;
  cfg.rtol = e->cfg.pred_rtol;
  cfg.atol = e->cfg.pred_atol;
  e->c.predictions++;
  rc = twm_predict_chassis(e->solver, &ct, phi0, start_rate(x, phi_dot0), e->cfg.horizon, e->cfg.nout, &cfg, &p);
  if (rc != TWB_OK)
    return rc;
  store_prediction(e, v, &p, s->t_ns, ed, tilt, phi0);
  v->pred.over_barrier = x->over_barrier;
  emit_prediction(e, v, s->t_ns, out);
  return TWB_OK;
}
