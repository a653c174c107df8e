/* twp_vehicle: one vehicle's life: its ODE world built and settled at rest,
 * its steps, the public accessors of its state. The parts: twp_body.c,
 * twp_actuator.c, twp_contact.c, twp_solve.c, twp_sense.c. */
#include "twp_vehicle_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "twb_math.h"
#include "twm_kin.h"

/* Before time 0 the machine settles at rest into static equilibrium on its
 * tyres (brakes on, legs held) for SETTLE_TIME with velocity damping of
 * time constant SETTLE_TAU, so a run starts from rest on the ground instead
 * of from a drop; the damping is then off. The settling only has to reach
 * the static equilibrium, which the soft tyres (ERP and CFM from their
 * stiffness and damping for the step used, twp_soft) and the held joints
 * make the same at any step, so it steps at SETTLE_STEP (or the scenario's
 * step if longer): 100 steps instead of 500 at 1 ms. The tyres' vertical
 * mode (about 3.3 Hz) is resolved with 60 steps a period. */
#define SETTLE_TIME 0.5   /* s */
#define SETTLE_TAU 0.1    /* s */
#define SETTLE_STEP 0.005 /* s */
/* Longitudinal slip stiffness of a tyre per unit of its load, 1 (force per
 * unit slip over normal force): the slope at zero slip of the Brixius
 * traction equation for off-road tyres (ASABE D497), 0.88 x 7.5 (1 -
 * exp(-0.1 Bn)), which is 6.6 on firm ground (large mobility number Bn). It
 * is taken at the wheel's static share of the weight, m g / 4. */
#define TYRE_SLIP_PER_LOAD 6.6

/* Velocity damping of every body, 1 per step (ODE's bodies take the
 * world's damping when they are created, not when the world's changes). */
static void set_damping(const twp_vehicle *v, double scale)
{
  dBodyID b[TWP_MAX_BODIES];
  int n = twp__body_list(v, b);
  for (int i = 0; i < n; i++)
    dBodySetDamping(b[i], scale, scale);
}

/* Lets the machine come to rest (see SETTLE_TIME). Returns 0 or TWB_EODE. */
static int settle(twp_vehicle *v)
{
  double h = fmax(SETTLE_STEP, v->s->step);
  long long n = llround(SETTLE_TIME / h);
  set_damping(v, 1.0 - exp(-h / SETTLE_TAU));
  for (long long i = 0; i < n; i++) {
    int rc;
    twp__apply_actuators(v, 0.0, h);
    if ((rc = twp__physics_step(v, h)) != 0)
      return rc;
  }
  set_damping(v, 0.0);
  return 0;
}

/* Adds the initial forward speed (along x of the initial attitude R) to the
 * settled machine. */
static void set_initial_motion(twp_vehicle *v, const double R[3][3])
{
  double fwd[3] = {R[0][0], R[1][0], R[2][0]};
  dBodyID all[TWP_MAX_BODIES];
  double com[3];
  int n = twp__body_list(v, all);
  for (int i = 0; i < n; i++) {
    double u[3];
    twb_axpy(dBodyGetLinearVel(all[i]), v->s->speed, fwd, u);
    dBodySetLinearVel(all[i], u[0], u[1], u[2]);
  }
  for (int k = 0; k < 4; k++)
    v->spin_rate[k] = v->s->speed / v->c->r;
  twp__point_O(v, NULL, v->vO_prev);
  twp__com_motion(v, NULL, com, v->vcom_prev);
}

/* The scenario's initial joints into j0, checked against the chassis's
 * stops. Returns 0 or TWB_EPHYS with the reason in err. */
static int check_initial(const twp_vehicle *v, twm_joints *j0, char *err, size_t errlen)
{
  const twm_chassis *c = v->c;
  j0->gamma = v->s->gamma;
  for (int k = 0; k < 4; k++) {
    j0->theta[k] = isnan(v->s->theta[k]) ? c->leg_angle0 : v->s->theta[k];
    if (j0->theta[k] < c->leg_angle_min || j0->theta[k] > c->leg_angle_max) {
      snprintf(err, errlen, "%s: field 'initial.leg[%d]': %.2f deg is outside the chassis's stops [%.2f, %.2f] deg",
               v->s->path, k, j0->theta[k] * TWB_DEG_PER_RAD, c->leg_angle_min * TWB_DEG_PER_RAD,
               c->leg_angle_max * TWB_DEG_PER_RAD);
      return TWB_EPHYS;
    }
  }
  if (fabs(j0->gamma) > c->artic_max) {
    snprintf(err, errlen, "%s: field 'initial.artic': %.2f deg is beyond the chassis's stop %.2f deg", v->s->path,
             j0->gamma * TWB_DEG_PER_RAD, c->artic_max * TWB_DEG_PER_RAD);
    return TWB_EPHYS;
  }
  return 0;
}

/* v's world, its contact group and the untilted gravity. Returns 0 or
 * TWB_ENOMEM. */
static int make_world(twp_vehicle *v)
{
  if ((v->world = dWorldCreate()) == NULL || (v->contacts = dJointGroupCreate(0)) == NULL)
    return TWB_ENOMEM;
  twp_ground_gravity(v->c->gravity, 0.0, v->gvec);
  dWorldSetGravity(v->world, v->gvec[0], v->gvec[1], v->gvec[2]);
  if (v->s->quickstep)
    dWorldSetQuickStepNumIterations(v->world, v->s->iterations);
  return 0;
}

int twp_vehicle_create(const twm_chassis *c, const twp_scenario *s, const twp_ground *g, uint32_t id,
                       twp_vehicle **out, char *err, size_t errlen)
{
  twp_vehicle *v = calloc(1, sizeof *v);
  twm_joints j0;
  double R[3][3], centre_O[4][3], m, com[3];
  int rc;
  if (v == NULL) {
    snprintf(err, errlen, "out of memory building vehicle %u", (unsigned)id);
    return TWB_ENOMEM;
  }
  memset(&j0, 0, sizeof j0);
  *v = (twp_vehicle){.c = c, .s = s, .g = g, .id = id, .ode_seed = (unsigned long)(s->seed ^ id)};
  v->diag.vehicle_id = id;
  if ((rc = check_initial(v, &j0, err, errlen)) != 0)
    goto fail;
  if (twm_kin_wheel_centres(c, &j0, centre_O) != 0) {
    snprintf(err, errlen, "%s: initial joints rejected by the kinematics", s->path);
    rc = TWB_EPHYS;
    goto fail;
  }
  if ((rc = make_world(v)) != 0 || (rc = twp__build_bodies(v, &j0, TWB_CM33(centre_O), R)) != 0) {
    snprintf(err, errlen, "out of memory building vehicle %u", (unsigned)id);
    goto fail;
  }
  twp_vehicle_com(v, &m, com);
  v->slip_stiffness = TYRE_SLIP_PER_LOAD * m * c->gravity / 4.0;
  v->tyre_cz = isnan(s->tyre.damping) ? c->tyre_cz : s->tyre.damping;
  v->gamma0 = j0.gamma;
  memcpy(v->theta0, j0.theta, sizeof v->theta0);
  twp__init_controls(v, &j0, 0.0);
  if (settle(v) != 0) {
    snprintf(err, errlen, "%s: vehicle %u did not come to rest on the ground at the start", s->path, (unsigned)id);
    rc = TWB_EPHYS;
    goto fail;
  }
  twp__init_controls(v, &j0, s->speed);
  set_initial_motion(v, TWB_CM33(R));
  *out = v;
  return 0;
fail:
  twp_vehicle_destroy(v);
  return rc;
}

void twp_vehicle_destroy(twp_vehicle *v)
{
  if (v == NULL)
    return;
  for (int k = 0; k < 4; k++)
    if (v->tyre[k] != NULL)
      dGeomDestroy(v->tyre[k]);
  if (v->contacts != NULL)
    dJointGroupDestroy(v->contacts);
  if (v->world != NULL)
    dWorldDestroy(v->world);
  free(v);
}

int twp_vehicle_step(twp_vehicle *v)
{
  double h = v->s->step, t = twp_vehicle_time(v), vO[3], pO[3], pc[3], vc[3];
  int rc;
  v->phi = twp_ground_tilt(&v->s->ground, t);
  v->phi_dot = twp_ground_tilt_rate(&v->s->ground, t);
  twp_ground_gravity(v->c->gravity, v->phi, v->gvec);
  dWorldSetGravity(v->world, v->gvec[0], v->gvec[1], v->gvec[2]);
  twp__run_schedule(v, t);
  twp__apply_actuators(v, t, h);
  if ((rc = twp__physics_step(v, h)) != 0)
    return rc;
  twp__watch_episodes(v);
  v->n++;
  twp__point_O(v, pO, vO);
  twb_sub(vO, v->vO_prev, v->aO);
  for (int i = 0; i < 3; i++)
    v->aO[i] /= h;
  memcpy(v->vO_prev, vO, sizeof v->vO_prev);
  twp__com_motion(v, NULL, pc, vc);
  for (int i = 0; i < 3; i++)
    v->acom[i] = (vc[i] - v->vcom_prev[i]) / h;
  memcpy(v->vcom_prev, vc, sizeof v->vcom_prev);
  if (!twb_finite3(pO) || !twb_finite3(v->aO))
    return TWB_EODE;
  return twp_vehicle_tipped(v) ? TWP_STEP_TIPPED : 0;
}

int twp_vehicle_tipped(const twp_vehicle *v)
{
  return fabs(twp__tilt(v, NULL)) > v->s->tipover_angle;
}

void twp_vehicle_solver_stats(const twp_vehicle *v, twp_solver_stats *out)
{
  *out = v->solver;
}

double twp_vehicle_time(const twp_vehicle *v)
{
  return (double)v->n * v->s->step;
}

double twp_vehicle_table_tilt(const twp_vehicle *v)
{
  return v->phi;
}

const twm_chassis *twp_vehicle_chassis(const twp_vehicle *v)
{
  return v->c;
}

int twp_vehicle_tyres_slide(const twp_vehicle *v)
{
  return twp_tyre_slides(&v->s->tyre);
}

double twp_vehicle_tyre_damping(const twp_vehicle *v)
{
  return v->tyre_cz;
}

void twp_vehicle_joints(const twp_vehicle *v, twm_joints *j)
{
  memset(j, 0, sizeof *j);
  j->gamma = twp__artic_angle(v);
  j->gamma_dot = dJointGetHingeAngleRate(v->artic);
  for (int k = 0; k < 4; k++) {
    j->theta[k] = twp__leg_angle(v, k);
    j->theta_dot[k] = dJointGetHingeAngleRate(v->leg_j[k]);
  }
}
