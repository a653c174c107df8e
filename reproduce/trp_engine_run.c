/* trp_engine_run: the twin engine (CVODE, as the twin runs) fed the plant's
 * published states with the situation's prescribed accelerations, as the
 * twin would receive them; it picks its own tilt edge. */
#include <math.h>
#include <string.h>

#include "trp_internal.h"
#include "tw_traj.h"
#include "twb_error.h"
#include "twt_engine.h"

/* +1 when tipping outward over the estimate's critical edge rolls the front
 * frame positively (to the right), -1 when to the left: the sign of the tip
 * axis axis_dir (outward tilt is right-handed about it) along the machine's
 * forward direction (front minus rear contacts). */
static int roll_sign_of(const tiltwin_TwinEstimate *e)
{
  double fwd[3];
  twb_axpy(e->contact[0], 1.0, e->contact[1], fwd);
  twb_sub(fwd, e->contact[2], fwd);
  twb_sub(fwd, e->contact[3], fwd);
  return twb_dot(e->axis_dir, fwd) >= 0.0 ? 1 : -1;
}

/* Peak of the engine's trajectory (absolute, like its tilt_angle): the
 * largest sample; for a smooth solution (CVODE) refined by the parabola
 * through it and its neighbours. The fixed step's samples are linear
 * between step ends, which fall on samples (TRP_MODEL_SPACING divides
 * 0.1 s), so there the largest sample is the peak. */
static double trajectory_peak(const tiltwin_TwinEstimate *e, int smooth)
{
  uint32_t n = tw_traj_length(e), k = 0;
  double y0, y1, y2, den;
  for (uint32_t i = 1; i < n; i++)
    if (tw_traj_point(e, i).angle > tw_traj_point(e, k).angle)
      k = i;
  if (!smooth || k == 0 || k + 1 >= n)
    return tw_traj_point(e, k).angle;
  y0 = tw_traj_point(e, k - 1).angle;
  y1 = tw_traj_point(e, k).angle;
  y2 = tw_traj_point(e, k + 1).angle;
  den = y0 - 2.0 * y1 + y2; /* < 0 at a strict maximum */
  return den < 0.0 ? y1 - (y0 - y2) * (y0 - y2) / (8.0 * den) : y1;
}

static void no_prediction(trp_model_result *m)
{
  m->peak = m->stance_peak = m->t_peak = m->avg_accel = NAN;
  m->tips = 0;
  m->tracks = 0;
}

static void fill_engine(const tiltwin_TwinEstimate *est, int tilting_side, trp_model_result *m)
{
  int n = est->polygon_n, ce = est->critical_edge;
  m->edge[0] = est->polygon[ce];
  m->edge[1] = est->polygon[(ce + 1) % n];
  m->roll_sign = roll_sign_of(est);
  m->tilt0 = est->tilt_angle;
  m->rate0 = est->tilt_rate;
  m->peak = trajectory_peak(est, 1);
  m->stance_peak = est->peak_tilt;
  m->t_peak = est->time_to_peak;
  m->avg_accel = m->t_peak > 0.0 ? m->rate0 / m->t_peak : NAN;
  m->tips = est->tips_over;
  m->tracks = m->roll_sign == -tilting_side && m->t_peak > 0.0;
  for (int k = 0; k < 4; k++)
    m->in_contact[k] = est->in_contact[k];
}

/* A twin engine configured as tiltwin-reproduce runs it: CVODE on every
 * sample (no re-use), the model's horizon and samples, told the tyres.
 * Returns 0 or 1 (said). */
static int open_engine(const trp_plant_result *p, twt_engine **e)
{
  twt_config cfg = twt_default_config();
  int rc;
  cfg.predict_every = 0.0;
  cfg.horizon = TRP_MODEL_HORIZON;
  cfg.nout = TRP_MODEL_NOUT;
  cfg.log = stderr;
  cfg.tyres_slide = twp_tyre_slides(&p->sc.tyre); /* the twin knows the machine's tyres, as in tiltwin-score */
  cfg.tyre_damping = isnan(p->sc.tyre.damping) ? p->chassis.tyre_cz : p->sc.tyre.damping;
  if ((rc = twt_engine_create(&p->chassis, &cfg, e)) != TWB_OK) {
    fprintf(stderr, TRP_PROG ": twin engine: %s\n", twb_strerror(rc));
    return 1;
  }
  return 0;
}

/* Feeds engine e the state st at vehicle time t_vehicle (s) with the
 * scenario's accelerations in force then, and fills m from its estimate; a
 * stance or an unusable state is a result (no prediction), not a failure.
 * Returns 0 or 1 (said). */
static int feed(const trp_plant_result *p, twt_engine *e, const tiltwin_ChassisState *st, double t_vehicle,
                trp_model_result *m)
{
  twt_counters before, after;
  tiltwin_ActuatorCommand cmd;
  tiltwin_TwinEstimate est;
  tw_traj_store traj;
  int rc;
  trp__command_at(&p->sc, t_vehicle, st->vehicle_id, &cmd, m);
  memset(&est, 0, sizeof est);
  tw_traj_attach(&est, &traj);
  twt_engine_counters(e, &before, NULL);
  if ((rc = twt_engine_command(e, &cmd)) == TWB_OK)
    rc = twt_engine_process(e, st, &est, NULL);
  twt_engine_counters(e, &after, NULL);
  if (rc == TWB_EREJECTED || rc == TWB_ENOMEM) {
    fprintf(stderr, TRP_PROG ": %s: twin engine: %s\n", p->sc.path,
            rc == TWB_EREJECTED ? "the validator refused a state" : twb_strerror(rc));
    return 1;
  }
  no_prediction(m);
  if (rc == TWB_OK)
    fill_engine(&est, p->sc.tilting_side, m);
  m->stance = rc == TWB_OK && after.rest_shortcuts > before.rest_shortcuts;
  if (m->stance)
    m->tracks = 0; /* no tilt predicted */
  return 0;
}

int trp__run_engine_at(const trp_plant_result *p, trp_model_result *m)
{
  twt_engine *e;
  trp_model_result scratch;
  int rc = open_engine(p, &e);
  for (int i = 0; rc == 0 && i < p->pub_n && p->pub_tv[i] < p->t_vehicle; i++)
    rc = feed(p, e, &p->pub[i], p->pub_tv[i], &scratch);
  if (rc == 0)
    rc = feed(p, e, &p->start, p->t_vehicle, m);
  twt_engine_destroy(e);
  return rc;
}

int trp__scan_engine(trp_plant_result *p)
{
  twt_engine *e;
  trp_model_result m;
  int rc = open_engine(p, &e);
  p->scan_n = p->scan_tracking = p->scan_stance = 0;
  for (int i = 0; rc == 0 && i < p->pub_n; i++) {
    memset(&m, 0, sizeof m);
    rc = feed(p, e, &p->pub[i], p->pub_tv[i], &m);
    if (rc != 0 || p->pub[i].t_ns < (int64_t)llround(p->t_contact * 1e9))
      continue;
    p->scan_n++;
    p->scan_tracking += m.tracks;
    p->scan_stance += m.stance;
  }
  twt_engine_destroy(e);
  return rc;
}
