/* twmon_divergence: the twin's kept predictions and the DIVERGENCE alert on
 * the low-passed residual between a state and the prediction made before it. */
#include "twmon_core.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "twmon_internal.h"
#include "twmon_tilt.h"
#include "tw_traj.h"
#include "twb_math.h"
#include "twm_attitude.h"

static const twmon_pred *ring_at(const twmon_vehicle *v, int k) /* k = 0: newest */
{
  return &v->ring[(v->ring_head - k + TWMON_RING) % TWMON_RING];
}

void twmon__ring_push(twmon *m, twmon_vehicle *v, const tiltwin_TwinEstimate *e)
{
  int64_t spacing = twmon__s_to_ns(m->cfg.div_lead / 4.0);
  if (twmon_ground_normal(e, v->ground))
    v->have_ground = true;
  /* Not kept before the ground is known (a machine settling on its wheels at
   * the start): its residual would hold the ground's whole slope. */
  if (!v->have_ground)
    return;
  if (v->ring_n > 0) {
    const twmon_pred *newest = ring_at(v, 0);
    if (e->t_ns < newest->t_ns)
      v->ring_n = 0; /* the twin restarted its clock: old predictions mean nothing now */
    else if (e->t_ns < newest->t_ns + spacing)
      return;
  }
  v->ring_head = (v->ring_head + 1) % TWMON_RING;
  if (v->ring_n < TWMON_RING)
    v->ring_n++;
  twmon_pred *p = &v->ring[v->ring_head];
  p->t_ns = e->t_ns;
  memcpy(p->axis_dir, e->axis_dir, sizeof p->axis_dir);
  memcpy(p->ground, v->ground, sizeof p->ground);
  p->horizon = e->horizon;
  p->n = tw_traj_length(e);
  for (uint32_t k = 0; k < p->n; k++)
    p->pts[k] = tw_traj_point(e, k);
}

/* Predicted angle and rate of p at dt s after its time: 0, or TWB_EINVAL
 * when dt is outside the trajectory or its horizon. */
static int pred_at(const twmon_pred *p, double dt, double *angle, double *rate)
{
  if (p->n == 0 || dt < p->pts[0].t || dt > p->pts[p->n - 1].t || dt > p->horizon)
    return TWB_EINVAL;
  uint32_t k = 0;
  while (k + 1 < p->n && p->pts[k + 1].t < dt)
    k++;
  const tiltwin_TiltPoint *a = &p->pts[k], *b = &p->pts[k + 1 < p->n ? k + 1 : k];
  double span = (double)b->t - (double)a->t;
  double f = span > 0 ? (dt - a->t) / span : 0.0;
  *angle = a->angle + f * ((double)b->angle - a->angle);
  *rate = a->rate + f * ((double)b->rate - a->rate);
  return 0;
}

/* The newest kept prediction made at least div_lead before t_ns; NULL when
 * there is none, or it was made before the last ground impact, which it
 * could not know of. */
static const twmon_pred *pred_for(const twmon *m, const twmon_vehicle *v, int64_t t_ns)
{
  int64_t lead = twmon__s_to_ns(m->cfg.div_lead);
  for (int k = 0; k < v->ring_n; k++) {
    const twmon_pred *p = ring_at(v, k);
    if (p->t_ns <= t_ns - lead && p->t_ns < t_ns)
      return p->t_ns < v->impact_ns ? NULL : p;
  }
  return NULL;
}

/* First-order low-pass of the n residuals raw in data time (time constant
 * div_tau); restarts from the raw values after a gap of 5 time constants or
 * time going back. */
static void low_pass(const twmon_config *c, twmon_lowpass *lp, int64_t t_ns, const double *raw, int n)
{
  double dt = (double)(t_ns - lp->t_ns) / TWMON_NS_PER_S;
  bool restart = !lp->have || dt < 0.0 || dt > 5.0 * c->div_tau || c->div_tau <= 0.0;
  double k = restart ? 1.0 : 1.0 - exp(-dt / c->div_tau);
  for (int i = 0; i < n; i++)
    lp->x[i] += k * (raw[i] - lp->x[i]);
  lp->have = true;
  lp->t_ns = t_ns;
}

/* A ground impact: the specific force (the accelerometer, O axes) jumping
 * faster than div_impact between this state and the last (at most
 * TWMON_IMU_MAX_GAP apart). A wheel striking or landing changes the support
 * force within a sample; the machine's own motion (its legs, drive and
 * articulation, a load shifting) does not. Predictions made before it could
 * not know of it and are not compared; the tilt residual's low-pass starts
 * again from zero with the first prediction made after it. */
static void step_impact(twmon *m, twmon_vehicle *v, const tiltwin_ChassisState *s)
{
  double dt = (double)(s->t_ns - v->imu_t_ns) / TWMON_NS_PER_S, d[3];
  twb_sub(s->accel, v->imu_f, d);
  if (m->cfg.div_impact > 0.0 && v->have_imu && dt > 0.0 && dt <= TWMON_IMU_MAX_GAP &&
      twb_norm(d) > m->cfg.div_impact * dt) {
    m->st.impacts++;
    v->impact_ns = s->t_ns;
    v->lp_restart = true;
  }
  memcpy(v->imu_f, s->accel, sizeof v->imu_f);
}

/* The IMU checked against itself: the gyro (the mean of this reading and the
 * last) against the rate that turns the last attitude into this one. Ground
 * input moves both alike, so unlike the predictions this residual stays near
 * zero over rough ground and strikes, and a biased, noisy or frozen rate or
 * attitude channel shows whatever the machine does. Its RMS over the
 * low-pass (the square root of the low-passed squared norm) sees a bias and
 * a noise alike: a zero-mean noise the low-pass of the residual itself would
 * average away. Returns the RMS (rad/s), or -1 while there is none. */
static double step_imu(const twmon_config *c, twmon_vehicle *v, const tiltwin_ChassisState *s)
{
  double dt = (double)(s->t_ns - v->imu_t_ns) / TWMON_NS_PER_S, w[3], r[3];
  bool fresh = v->have_imu && dt > 0.0 && dt <= TWMON_IMU_MAX_GAP &&
               twm_attitude_body_rate(v->imu_q, s->att_q, dt, w) == TWB_OK;
  if (fresh) {
    for (int i = 0; i < 3; i++)
      r[i] = 0.5 * (s->gyro[i] + v->imu_gyro[i]) - w[i];
    double r2 = twb_dot(r, r);
    low_pass(c, &v->lp_imu, s->t_ns, &r2, 1);
  }
  memcpy(v->imu_q, s->att_q, sizeof v->imu_q);
  memcpy(v->imu_gyro, s->gyro, sizeof v->imu_gyro);
  v->imu_t_ns = s->t_ns;
  v->have_imu = true;
  return v->lp_imu.have ? sqrt(fmax(v->lp_imu.x[0], 0.0)) : -1.0;
}

/* The low-passed tilt residual against the prediction made div_lead before
 * s, relative to the ground (docs/monitor.md), into *fa; 0 when there is
 * none (no such prediction, s beyond its trajectory), 1 otherwise. */
static int step_prediction(twmon *m, twmon_vehicle *v, const tiltwin_ChassisState *s, double *fa, double *raw_out,
                           double *lead_out)
{
  const twmon_pred *p = pred_for(m, v, s->t_ns);
  double pa, pr, ma, mr;
  double lead = p ? (double)(s->t_ns - p->t_ns) / TWMON_NS_PER_S : 0.0;
  if (p == NULL || pred_at(p, lead, &pa, &pr) != 0)
    return 0;
  if (twmon_measured_tilt(s->att_q, p->axis_dir, &ma) != 0 ||
      twmon_measured_tilt_rate(s->att_q, s->gyro, p->axis_dir, &mr) != 0)
    return 0;
  v->have_pred_tilt = true;
  v->pred_tilt = pa;
  /* The tilt residual relative to the ground: less what the ground under
   * the wheels turned about the axis since the prediction was made, which no
   * twin without a ground map can predict (over 0.25 s on rough ground it
   * turns by about as much as the residual's threshold). */
  double ground_turn = twmon_plane_tilt(v->ground, p->axis_dir) - twmon_plane_tilt(p->ground, p->axis_dir);
  double raw[2] = {ma - pa - ground_turn, mr - pr};
  if (v->lp_restart) /* after an impact: from zero, this residual weighing nothing yet */
    v->lp_pred = (twmon_lowpass){.have = true, .t_ns = s->t_ns};
  v->lp_restart = false;
  low_pass(&m->cfg, &v->lp_pred, s->t_ns, raw, 2);
  twmon__run_add(&m->st.res_angle, raw[0]);
  twmon__run_add(&m->st.res_rate, raw[1]);
  twmon__run_add(&m->st.res_angle_lp, v->lp_pred.x[0]);
  twmon__run_add(&m->st.res_rate_lp, v->lp_pred.x[1]);
  *fa = v->lp_pred.x[0];
  *raw_out = raw[0];
  *lead_out = lead;
  return 1;
}

void twmon__step_divergence(twmon *m, twmon_vehicle *v, const tiltwin_ChassisState *s)
{
  const twmon_config *c = &m->cfg;
  step_impact(m, v, s);
  double fr = step_imu(c, v, s), fa = 0.0, raw = 0.0, lead = 0.0;
  int have_pred = step_prediction(m, v, s, &fa, &raw, &lead);
  if (fr < 0.0 && !have_pred)
    return;
  /* No new evidence: the tilt residual stays as last seen, so a silent twin
   * neither raises nor clears by it; after an impact until a prediction made
   * since is due there is none, which raises nothing and clears nothing. */
  bool unknown = !have_pred && v->lp_restart;
  if (!have_pred && v->lp_pred.have && !unknown)
    fa = v->lp_pred.x[0];
  fr = fmax(fr, 0.0);
  twmon__run_add(&m->st.res_kin_lp, fr);
  bool by_angle = fabs(fa) > c->div_angle;
  bool raise = by_angle || fr > c->div_rate;
  bool clear = !unknown && fabs(fa) < c->div_clear_frac * c->div_angle && fr < c->div_clear_frac * c->div_rate;
  twmon_hyst_cfg hc = {twmon__s_to_ns(c->div_time), twmon__s_to_ns(c->div_clear_time)};
  twmon_hyst_event ev = twmon_hyst_step(&v->slot[tiltwin_ALERT_DIVERGENCE].h, &hc, raise, clear, s->t_ns);
  if (ev == TWMON_HYST_NONE)
    return;
  bool angle_value = by_angle || !raise;
  twmon_alert_msg msg = {angle_value ? fabs(fa) : fr, angle_value ? c->div_angle : c->div_rate, ""};
  if (have_pred)
    snprintf(msg.reason, sizeof msg.reason,
             "low-passed residuals: tilt %+.4f rad against the prediction at %.2f s lead (raw %+.4f), "
             "gyro against attitude %.4f rad/s RMS",
             fa, lead, raw, fr);
  else
    snprintf(msg.reason, sizeof msg.reason, "gyro against attitude %.4f rad/s RMS (no prediction to compare)", fr);
  twmon__transition(m, v, tiltwin_ALERT_DIVERGENCE, ev, s->t_ns, &msg);
}
