/* trp_bounce_run: the machine as a free multibody on its tyres (twm_bounce)
 * from the plant's free-tilt start, for tyres that make no lateral force:
 * its first excursion, found as the plant's is. */
#include <math.h>
#include <string.h>

#include "trp_internal.h"
#include "twb_error.h"
#include "twm_bounce.h"
#include "twm_attitude.h"
#include "twm_kin.h"
#include "twt_engine.h"

/* Samples of the run: 5 ms apart over 1.275 s, past the plant's first peak
 * (at most 0.45 s after the start) and the landing that ends it. */
#define NOUT 256
#define SPACING 0.005 /* s */

/* The plant's tilt (twp__tilt) of the front frame in sample o on level
 * ground, and its rate. */
static void level_tilt(const twm_bounce_sample *o, double *tilt, double *rate)
{
  static const double zero[3] = {0.0, 0.0, 0.0}, up[3] = {0.0, 0.0, 1.0};
  twm_pose P;
  double w[3], y[3], z[3];
  twm_pose_from_quat(o->att_q, zero, &P);
  twb_mv(TWB_CM33(P.R), o->gyro, w);
  for (int i = 0; i < 3; i++) {
    y[i] = P.R[i][1];
    z[i] = P.R[i][2];
  }
  *tilt = twm_frame_roll(y, z, up, w, rate);
}

int trp__run_bounce_model(const trp_plant_result *p, trp_model_result *m)
{
  twm_bounce_sample out[NOUT];
  trp_sample s[NOUT];
  twm_bounce_solver *sol;
  twm_bounce_start st;
  tiltwin_ActuatorCommand cmd;
  trp_excursion x;
  int rc;
  trp__command_at(&p->sc, p->t_vehicle, p->start.vehicle_id, &cmd, m);
  m->roll_sign = -p->sc.tilting_side;
  m->tracks = 0;
  m->peak = m->t_peak = m->avg_accel = m->stance_peak = NAN;
  if (!twp_tyre_slides(&p->sc.tyre))
    return 0;
  memset(&st, 0, sizeof st);
  twt_joints_of_state(&p->start, m->leg_acc, m->steer_acc, &st.j0);
  memcpy(st.att_q, p->start.att_q, sizeof st.att_q);
  memcpy(st.gyro, p->start.gyro, sizeof st.gyro);
  memcpy(st.vel_O, p->start.vel, sizeof st.vel_O);
  memcpy(st.com, p->start_com, sizeof st.com);
  st.ground = p->sc.ground.shape; /* the scenario's plane, without its obstacles (docs/model.md 4.7) */
  st.ground.n_obstacles = 0;
  st.tyre_k = p->chassis.tyre_kz;
  st.tyre_c = isnan(p->sc.tyre.damping) ? p->chassis.tyre_cz : p->sc.tyre.damping;
  if ((rc = twm_bounce_create(&sol)) == TWB_OK) {
    rc = twm_bounce_run(sol, &p->chassis, &st, SPACING * (NOUT - 1), NOUT, out);
    twm_bounce_destroy(sol);
  }
  if (rc != TWB_OK) {
    fprintf(stderr, TRP_PROG ": %s: tyre model: %s\n", p->sc.path, twb_strerror(rc));
    return 1;
  }
  for (int i = 0; i < NOUT; i++) {
    double tilt, rate;
    level_tilt(&out[i], &tilt, &rate);
    s[i].t = out[i].t;
    s[i].tilt = -p->sc.tilting_side * tilt;
    s[i].rate = -p->sc.tilting_side * rate;
  }
  m->rate0 = s[0].rate;
  m->tilt0 = s[0].tilt;
  /* the start is the plant's largest outward rate: the tilt is already free */
  rc = trp_excursion_find(s, NOUT, TRP_ONSET_RATE, &x);
  m->tracks = rc == TWB_OK && x.contact == 0;
  m->peak = m->tracks ? x.peak_tilt : NAN;
  m->t_peak = m->tracks ? x.t_peak : NAN;
  m->avg_accel = m->tracks ? m->rate0 / x.t_peak : NAN;
  m->trace_n = 0;
  return 0;
}
