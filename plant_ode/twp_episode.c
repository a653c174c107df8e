/* twp_episode: the episodes the plant reports from its joints and tyres
 * after every step (twp_vehicle.h's TWP_EV_*): when each starts and ends,
 * and its peak, queued for the runner's log. */
#include "twp_vehicle_internal.h"

/* A motor is at its force limit (the cylinder's relief valve open) when
 * its torque is within this fraction of the limit: the bounded solve puts
 * it on the bound to round-off. */
#define LIMIT_RTOL 1e-6

/* An episode ends once its condition has not held for EPISODE_GAP: a leg
 * held on its stop or a cylinder near relief touch and leave their bound
 * from step to step, and those are one episode. Short against the
 * machine's motions (the tyres' bounce half-period is 0.15 s), long against
 * the solver's step. */
#define EPISODE_GAP 0.02 /* s */

static const char *const EVENT_NAMES[TWP_EV_KINDS] = {"leg_relief", "leg_stop", "artic_stop", "tyre_bottoming"};

const char *twp_event_name(int kind)
{
  return kind >= 0 && kind < TWP_EV_KINDS ? EVENT_NAMES[kind] : "?";
}

static void queue(twp_vehicle *v, int kind, int wheel, int start, double peak)
{
  if (v->n_ev < TWP__EVQ) /* cannot overflow when drained every step (TWP__EVQ) */
    v->evq[v->n_ev++] = (twp_vehicle_event){kind, wheel, start, peak};
}

/* Episode (kind, index) after a step of h (s) with its condition on (its
 * magnitude x now); gap (s) is how long the condition must stay off for it
 * to end. */
static void track(twp_vehicle *v, int kind, int index, int on, double x, double h, double gap)
{
  twp__episode *e = &v->ep[kind][index];
  int wheel = kind == TWP_EV_ARTIC_STOP ? -1 : index;
  if (on && !e->on) {
    *e = (twp__episode){1, 0.0, 0.0};
    queue(v, kind, wheel, 1, 0.0);
  }
  if (on) {
    e->peak = fmax(e->peak, fabs(x));
    e->off = 0.0;
  } else if (e->on && (e->off += h) >= gap - 1e-12) {
    e->on = 0;
    queue(v, kind, wheel, 0, e->peak);
  }
}

/* Is hinge j on one of its stops? (ODE holds it with the stop's row from
 * the angle of the stop on.) */
static int at_stop(dJointID j)
{
  double a = dJointGetHingeAngle(j);
  return a <= dJointGetHingeParam(j, dParamLoStop) || a >= dJointGetHingeParam(j, dParamHiStop);
}

void twp__watch_episodes(twp_vehicle *v)
{
  const twm_chassis *c = v->c;
  double ta = twp__hinge_torque(v->artic, &v->fb_artic), h = v->s->step, g = EPISODE_GAP;
  track(v, TWP_EV_ARTIC_STOP, 0, at_stop(v->artic), ta, h, g);
  for (int k = 0; k < 4; k++) {
    double t = twp__hinge_torque(v->leg_j[k], &v->fb_leg[k]);
    double fmax = c->leg_cyl_fmax * c->leg_cyl_lever * v->leg_factor[k];
    int stop = at_stop(v->leg_j[k]);
    track(v, TWP_EV_LEG_STOP, k, stop, t, h, g);
    track(v, TWP_EV_LEG_RELIEF, k, !stop && fmax > 0.0 && fabs(t) >= fmax * (1.0 - LIMIT_RTOL),
          t / c->leg_cyl_lever, h, g);
    track(v, TWP_EV_TYRE_BOTTOMING, k, v->bottomed[k], v->fn[k], h, g);
  }
}

int twp_vehicle_events(twp_vehicle *v, twp_vehicle_event *out, int max)
{
  int n = v->n_ev < max ? v->n_ev : max;
  for (int i = 0; i < n; i++)
    out[i] = v->evq[i];
  for (int i = n; i < v->n_ev; i++)
    v->evq[i - n] = v->evq[i];
  v->n_ev -= n;
  return n;
}

void twp_vehicle_end_episodes(twp_vehicle *v)
{
  for (int kind = 0; kind < TWP_EV_KINDS; kind++)
    for (int i = 0; i < 4; i++)
      track(v, kind, i, 0, 0.0, 0.0, 0.0);
}
