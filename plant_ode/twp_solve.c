/* twp_solve: one physics step of the vehicle: its contacts and the ODE step,
 * first solved speculatively without bounds where that is the bounded
 * problem's solution.
 *
 * In most steps no inequality of the LCP is active: every contact pushes,
 * every motor stays below its force limit and every tyre sticks. ODE's
 * direct solver factors the rows without bounds in one go but pivots each
 * bounded row in one at a time, which is most of the cost of a step
 * (profile: dLCP pivoting 60 % of the run time). So the step is first
 * solved with the motors' force limits and the tyres' friction limits
 * lifted and the contacts stated as unbounded rows (twp_contact.c); when
 * that solution keeps within the bounds, it satisfies every condition of
 * the bounded problem (each such row strictly inside its bounds) and is the
 * bounded problem's solution, so it is kept. Otherwise the bodies are put
 * back and the step is solved again with all bounds. A bound that was
 * active stays so for a while (a lifted wheel, a sliding tyre, a cylinder
 * at its relief pressure): that motor or tyre keeps its bounds in the next
 * SPEC_HOLD speculative solves while the others are still lifted. The
 * physics is unchanged; results agree to round-off. Motors at a stop keep
 * their limit (ODE applies a powered joint's limit force explicitly there).
 * The iterative solver (quickstep) gains nothing from it and always solves
 * with the bounds. */
#include "twp_vehicle_internal.h"

#include <string.h>

#include "twb_math.h"

/* A failed try costs about one step; holding the constraint that failed it
 * for SPEC_HOLD steps keeps that overhead near 1/SPEC_HOLD (1.6 %) while
 * the constraint stays active. */
#define SPEC_HOLD 64

typedef struct body_state {
  dReal pos[3], q[4], lv[3], av[3], f[3], t[3];
} body_state;

static void save_bodies(const twp_vehicle *v, body_state st[TWP_MAX_BODIES])
{
  dBodyID b[TWP_MAX_BODIES];
  int n = twp__body_list(v, b);
  for (int i = 0; i < n; i++) {
    memcpy(st[i].pos, dBodyGetPosition(b[i]), sizeof st[i].pos);
    memcpy(st[i].q, dBodyGetQuaternion(b[i]), sizeof st[i].q);
    memcpy(st[i].lv, dBodyGetLinearVel(b[i]), sizeof st[i].lv);
    memcpy(st[i].av, dBodyGetAngularVel(b[i]), sizeof st[i].av);
    memcpy(st[i].f, dBodyGetForce(b[i]), sizeof st[i].f);
    memcpy(st[i].t, dBodyGetTorque(b[i]), sizeof st[i].t);
  }
}

static void restore_bodies(twp_vehicle *v, const body_state st[TWP_MAX_BODIES])
{
  dBodyID b[TWP_MAX_BODIES];
  int n = twp__body_list(v, b);
  for (int i = 0; i < n; i++) {
    dBodySetPosition(b[i], st[i].pos[0], st[i].pos[1], st[i].pos[2]);
    dBodySetQuaternion(b[i], st[i].q);
    dBodySetLinearVel(b[i], st[i].lv[0], st[i].lv[1], st[i].lv[2]);
    dBodySetAngularVel(b[i], st[i].av[0], st[i].av[1], st[i].av[2]);
    dBodySetForce(b[i], st[i].f[0], st[i].f[1], st[i].f[2]);
    dBodySetTorque(b[i], st[i].t[0], st[i].t[1], st[i].t[2]);
  }
}

static dJointID motor_hinge(const twp_vehicle *v, int i)
{
  return i == 0 ? v->artic : v->leg_j[i - 1];
}

static const dJointFeedback *motor_feedback(const twp_vehicle *v, int i)
{
  return i == 0 ? &v->fb_artic : &v->fb_leg[i - 1];
}

/* Lifts the force limit of every powered motor that is off its stops and
 * not held, and marks the tyres not held for unbounded rows. The hinge
 * angles are this step's (twp__apply_actuators runs before every step). */
static void relax(twp_vehicle *v)
{
  for (int k = 0; k < 4; k++)
    v->tyre_relaxed[k] = v->hold[TWP_N_MOTORS + k] == 0;
  for (int i = 0; i < TWP_N_MOTORS; i++) {
    dJointID j = motor_hinge(v, i);
    double a = v->motor_q[i];
    v->motor_fmax[i] = dJointGetHingeParam(j, dParamFMax);
    v->relaxed[i] = v->hold[i] == 0 && v->motor_fmax[i] > 0.0 && a > dJointGetHingeParam(j, dParamLoStop) &&
                    a < dJointGetHingeParam(j, dParamHiStop);
    if (v->relaxed[i])
      dJointSetHingeParam(j, dParamFMax, dInfinity);
  }
}

static void restore_motors(twp_vehicle *v)
{
  memset(v->tyre_relaxed, 0, sizeof v->tyre_relaxed);
  for (int i = 0; i < TWP_N_MOTORS; i++)
    if (v->relaxed[i]) {
      dJointSetHingeParam(motor_hinge(v, i), dParamFMax, v->motor_fmax[i]);
      v->relaxed[i] = 0;
    }
}

/* Did the speculative solve keep lifted motor i within its limit? (Off
 * its stops a hinge's torque about its axis is its motor's alone.) */
static int motor_within(const twp_vehicle *v, int i)
{
  return !v->relaxed[i] || fabs(twp__hinge_torque(motor_hinge(v, i), motor_feedback(v, i))) <= v->motor_fmax[i];
}

/* Did relaxed tyre k push and stick: each normal force at least 0 and each
 * friction row's force within the bound the bounded solve gives it
 * (twp_contact.c), in the directions t1 and t2 = n x t1 ODE uses? */
static int tyre_within(const twp_vehicle *v, int k)
{
  double mu = twp__tyre_mu(v);
  if (!v->tyre_relaxed[k])
    return 1;
  for (int i = 0; i < v->n_contacts[k]; i++) {
    const twp__tyre_contact *tc = &v->tc[k][i];
    const dReal *f = v->fb_contact[k][i].f1, *n = v->contact_geom[k][i].normal;
    double t2[3], fn = twb_dot(f, n);
    twb_cross(n, tc->t1, t2);
    if (!(fn >= 0.0) || !(fabs(twb_dot(f, tc->t1)) <= (tc->lim1 > 0.0 ? tc->lim1 : mu * fn)) ||
        (tc->two && !(fabs(twb_dot(f, t2)) <= mu * fn)))
      return 0;
  }
  return 1;
}

/* Is the speculative solution the bounded problem's? Every motor and tyre
 * that broke a bound is held (SPEC_HOLD). */
static int speculation_holds(twp_vehicle *v)
{
  int ok = 1;
  for (int i = 0; i < TWP_N_MOTORS + 4; i++)
    if (!(i < TWP_N_MOTORS ? motor_within(v, i) : tyre_within(v, i - TWP_N_MOTORS))) {
      v->hold[i] = SPEC_HOLD;
      ok = 0;
    }
  return ok;
}

/* One step less for every held motor and tyre. */
static void count_down_holds(twp_vehicle *v)
{
  for (int i = 0; i < TWP_N_MOTORS + 4; i++)
    if (v->hold[i] > 0)
      v->hold[i]--;
}

/* ODE's step of h (s) with the vehicle's own ODE random state and its
 * diagnostics bound. Returns 0 or TWB_EODE. */
static int ode_step(twp_vehicle *v, double h)
{
  twp_ode_diag *prev = twp_ode_bind(&v->diag);
  int ok;
  v->diag.t = twp_vehicle_time(v);
  dRandSetSeed(v->ode_seed);
  ok = v->s->quickstep ? dWorldQuickStep(v->world, h) : dWorldStep(v->world, h);
  v->ode_seed = dRandGetSeed();
  twp_ode_bind(prev);
  return ok ? 0 : TWB_EODE;
}

/* After a speculative solve: keeps it if it is the bounded problem's
 * solution, else puts the bodies back (saved) and solves the step again
 * with all bounds. Returns 0 or TWB_EODE. */
static int keep_or_redo(twp_vehicle *v, double h, const body_state saved[TWP_MAX_BODIES])
{
  int rc;
  twp__gather_rows(v);
  if (speculation_holds(v)) {
    v->solver.kept++;
    return 0;
  }
  v->solver.failed++;
  twp__clear_contacts(v);
  restore_bodies(v, saved);
  restore_motors(v);
  if ((rc = twp__make_contacts(v, h)) != 0)
    return rc;
  return ode_step(v, h);
}

int twp__physics_step(twp_vehicle *v, double h)
{
  body_state saved[TWP_MAX_BODIES];
  int rc, spec = !v->s->quickstep && v->s->speculative;
  count_down_holds(v);
  twp__find_contacts(v);
  if (spec) {
    save_bodies(v, saved);
    relax(v);
  }
  if ((rc = twp__make_contacts(v, h)) != 0 || (rc = ode_step(v, h)) != 0)
    goto fail;
  if (spec && (rc = keep_or_redo(v, h, saved)) != 0)
    goto fail;
  restore_motors(v);
  twp__read_contacts(v);
  return 0;
fail:
  restore_motors(v);
  twp__clear_contacts(v);
  return rc;
}
