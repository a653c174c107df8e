/* trp_side_run: the model about the tilting side's edge (trp_model) from
 * the plant's free-tilt start, by method: its numbers, and its trajectory
 * again, finer, for the figures. */
#include <math.h>
#include <string.h>

#include "trp_internal.h"
#include "trp_model.h"
#include "twb_error.h"

/* The figures' model curves: 64 samples 0.01 s apart (the fixed step's
 * ends fall on samples), twice the plant's free tilt. */
#define PLOT_HORIZON (0.01 * (TRP_MODEL_NOUT - 1)) /* s */

static int side_run(const trp_plant_result *p, twm_tilt_solver *sol, const trp_model_in *in, trp_model_out *out)
{
  int rc = trp_model_side(sol, in, out);
  if (rc != TWB_OK)
    fprintf(stderr, TRP_PROG ": %s: model: %s\n", p->sc.path, twb_strerror(rc));
  return rc == TWB_OK ? 0 : 1;
}

int trp__run_side_model(const trp_plant_result *p, twm_tilt_solver *sol, int method, trp_model_result *m)
{
  tiltwin_ActuatorCommand cmd;
  trp_model_in in;
  trp_model_out out;
  trp__command_at(&p->sc, p->t_vehicle, p->start.vehicle_id, &cmd, m);
  in.chassis = &p->chassis;
  in.state = &p->start;
  memcpy(in.leg_acc, m->leg_acc, sizeof in.leg_acc);
  in.steer_acc = m->steer_acc;
  in.side = p->sc.tilting_side;
  in.method = method;
  in.horizon = TRP_MODEL_HORIZON;
  in.nout = TRP_MODEL_NOUT;
  in.steers = !twp_tyre_slides(&p->sc.tyre);
  if (side_run(p, sol, &in, &out) != 0)
    return 1;
  m->edge[0] = out.wheel_a;
  m->edge[1] = out.wheel_b;
  m->roll_sign = -p->sc.tilting_side;
  m->tilt0 = out.phi0;
  m->rate0 = out.rate0;
  m->peak = out.peak;
  m->stance_peak = NAN;
  m->t_peak = out.t_peak;
  m->avg_accel = out.t_peak > 0.0 ? out.rate0 / out.t_peak : NAN;
  m->tips = out.tips;
  m->tracks = out.t_peak > 0.0;
  in.horizon = PLOT_HORIZON;
  if (side_run(p, sol, &in, &out) != 0)
    return 1;
  m->trace_n = out.n;
  memcpy(m->trace, out.traj, (size_t)out.n * sizeof m->trace[0]);
  return 0;
}
