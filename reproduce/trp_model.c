/* trp_model: the twin's tilt model about the tilting side's edge (the
 * paper's tilting axis) from one sensor state. */
#include "trp_model.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "twm_attitude.h"
#include "twm_kin.h"
#include "twm_predict.h"
#include "twt_engine.h"

/* out = R v (R row-major 3x3). */
static void rotate(double R[3][3], const double v[3], double out[3])
{
  for (int i = 0; i < 3; i++)
    out[i] = R[i][0] * v[0] + R[i][1] * v[1] + R[i][2] * v[2];
}

/* Horizontal tip axis u along the wheel centres a -> b (Gl), oriented so
 * that a right-hand rotation about it lifts the centre c (tips outward).
 * Returns 0 or TWB_EGEOM (a and b on one vertical). */
static int tip_axis(double cen[4][3], int a, int b, int c, double u[3])
{
  double e[2] = {cen[b][0] - cen[a][0], cen[b][1] - cen[a][1]}, len = hypot(e[0], e[1]), run;
  if (!(len > 1e-6))
    return TWB_EGEOM;
  u[0] = e[0] / len;
  u[1] = e[1] / len;
  u[2] = 0.0;
  /* z x u is horizontal, left of u: it must point toward c (inward) */
  run = -u[1] * (cen[c][0] - cen[a][0]) + u[0] * (cen[c][1] - cen[a][1]);
  if (run < 0.0) {
    u[0] = -u[0];
    u[1] = -u[1];
  }
  return TWB_OK;
}

int trp_model_side(twm_tilt_solver *sol, const trp_model_in *in, trp_model_out *out)
{
  const tiltwin_ChassisState *s;
  double R[3][3], cen_O[4][3], cen[4][3], u[3];
  int rc, lifted[2];
  twm_chassis_tilt ct = {0};
  twm_tilt_config cfg = twm_tilt_default_config();
  twm_prediction pr;
  if (sol == NULL || in == NULL || out == NULL || in->chassis == NULL || in->state == NULL ||
      (in->side != 1 && in->side != -1))
    return TWB_EINVAL;
  s = in->state;
  twt_joints_of_state(s, in->leg_acc, in->steer_acc, &ct.j0);
  if ((rc = twm_attitude_frame(s->att_q, R)) != TWB_OK ||
      (rc = twm_kin_wheel_centres(in->chassis, &ct.j0, cen_O)) != TWB_OK)
    return rc;
  for (int k = 0; k < TWM_NWHEELS; k++)
    rotate(R, cen_O[k], cen[k]);
  out->wheel_a = in->side > 0 ? TWM_FL : TWM_FR;
  out->wheel_b = in->side > 0 ? TWM_RL : TWM_RR;
  lifted[0] = in->side > 0 ? TWM_FR : TWM_FL;
  lifted[1] = in->side > 0 ? TWM_RR : TWM_RL;
  /* the lifted side's lower wheel lands first: phi = 0 when it is down */
  out->wheel_c = cen[lifted[1]][2] < cen[lifted[0]][2] ? lifted[1] : lifted[0];
  if ((rc = tip_axis(cen, out->wheel_a, out->wheel_b, out->wheel_c, u)) != TWB_OK ||
      (rc = twm_attitude_tilt(s->att_q, u, &out->phi0)) != TWB_OK ||
      (rc = twm_attitude_tilt_rate(s->att_q, s->gyro, u, &out->rate0)) != TWB_OK)
    return rc;
  ct.chassis = in->chassis;
  ct.wheel_a = out->wheel_a;
  ct.wheel_b = out->wheel_b;
  ct.wheel_c = out->wheel_c;
  /* gravity alone (the paper's model: no inertial load), in O from the attitude */
  for (int i = 0; i < 3; i++)
    ct.g_eff_O[i] = -in->chassis->gravity * R[2][i];
  cfg.method = in->method;
  rc = twm_predict_chassis(sol, &ct, out->phi0, out->rate0, in->horizon, in->nout, &cfg, &pr);
  if (rc != TWB_OK)
    return rc;
  out->peak = pr.peak_tilt;
  out->t_peak = pr.time_to_peak;
  out->tips = pr.tips_over;
  out->n = pr.run.n;
  memcpy(out->traj, pr.run.sample, (size_t)pr.run.n * sizeof out->traj[0]);
  return TWB_OK;
}
