/* trp_model: the twin's tilt model about the tilting side's edge (the
 * paper's tilting axis) from one sensor state. */
#include "trp_model.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "twb_math.h"
#include "twm_attitude.h"
#include "twm_kin.h"
#include "twm_predict.h"
#include "twt_engine.h"

/* Horizontal tip axis u along the wheel centres a -> b (Gl), oriented so
 * that a right-hand rotation about it lifts the centre c (tips outward).
 * Returns 0 or TWB_EGEOM (a and b on one vertical). */
static int tip_axis(double cen[4][3], int a, int b, int c, double u[3])
{
  static const double up[3] = {0.0, 0.0, 1.0};
  double e[3], ac[3], in[3], len;
  twb_sub(cen[b], cen[a], e);
  len = hypot(e[0], e[1]); /* the horizontal part's length */
  if (!(len > 1e-6))
    return TWB_EGEOM;
  u[0] = e[0] / len;
  u[1] = e[1] / len;
  u[2] = 0.0;
  /* up x u is horizontal, left of u: it must point toward c (inward) */
  twb_cross(up, u, in);
  twb_sub(cen[c], cen[a], ac);
  if (twb_dot(in, ac) < 0.0) {
    u[0] = -u[0];
    u[1] = -u[1];
  }
  return TWB_OK;
}

int trp_model_side(twm_tilt_solver *sol, const trp_model_in *in, trp_model_out *out)
{
  const tiltwin_ChassisState *s;
  double R[3][3], cen_O[4][3], cen[4][3], u[3], g_Gl[3];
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
    twb_mv(TWB_CM33(R), cen_O[k], cen[k]);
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
  g_Gl[0] = g_Gl[1] = 0.0;
  g_Gl[2] = -in->chassis->gravity;
  ct.chassis = in->chassis;
  ct.wheel_a = out->wheel_a;
  ct.wheel_b = out->wheel_b;
  ct.wheel_c = out->wheel_c;
  /* gravity, in O from the attitude, and the paper's driving direction: the
   * machine moves on at its speed and yaws with the articulation */
  twb_mtv(TWB_CM33(R), g_Gl, ct.g_eff_O);
  ct.speed = in->steers ? s->vel[0] : 0.0;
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
