/* twm_mass: the six bodies' mass properties and joint-induced velocities in
 * frame O, and their totals (parallel-axis theorem). */
#include "twm_mass.h"

#include <math.h>
#include <string.h>

#include "twm_kin.h"
#include "twb_math.h"

static void set_body(twm_body_state *s, const twm_body *b)
{
  s->mass = b->mass;
  memcpy(s->com, b->com, sizeof s->com);
  memcpy(s->inertia, b->inertia, sizeof s->inertia);
  memset(s->vel, 0, sizeof s->vel);
  memset(s->omega, 0, sizeof s->omega);
}

/* Moves body s from frame coordinates into O by the frame pose T (positions
 * and inertia axes). */
static void displace_body(twm_body_state *s, const double T[4][4])
{
  double R[3][3];
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++)
      R[i][k] = T[i][k];
  twm_T_apply(T, s->com, s->com);
  twb_rotate_tensor(TWB_CM33(R), TWB_CM33(s->inertia), s->inertia);
}

/* Arm + wheel of the front-left leg lumped into one body in the leg frame
 * (origin at the pivot, x along the arm; the wheel centre is at (L1, 0, 0)). */
static void lump_leg(const twm_chassis *c, twm_body_state *s)
{
  const twm_body *arm = &c->leg, *wh = &c->wheel;
  double wc[3] = {wh->com[0] + c->L1, wh->com[1], wh->com[2]};
  double m = arm->mass + wh->mass, d[3];
  memset(s, 0, sizeof *s);
  s->mass = m;
  for (int i = 0; i < 3; i++)
    s->com[i] = (arm->mass * arm->com[i] + wh->mass * wc[i]) / m;
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++)
      s->inertia[i][k] = arm->inertia[i][k] + wh->inertia[i][k];
  twb_axpy(arm->com, -1.0, s->com, d);
  twb_add_parallel_axis(s->inertia, arm->mass, d);
  twb_axpy(wc, -1.0, s->com, d);
  twb_add_parallel_axis(s->inertia, wh->mass, d);
}

/* Turns the lumped front-left leg body into leg k's, in leg k's pivot frame
 * (twm_kin_leg_transform): mirror by diag(s, l, 1). */
static void mirror_leg(int k, twm_body_state *s)
{
  double D[3] = {(k == TWM_FL || k == TWM_FR) ? 1.0 : -1.0,
                 (k == TWM_FL || k == TWM_RL) ? 1.0 : -1.0, 1.0};
  for (int i = 0; i < 3; i++) {
    s->com[i] = D[i] * s->com[i];
    for (int m = 0; m < 3; m++)
      s->inertia[i][m] *= D[i] * D[m];
  }
}

/* Sets omega and the CoM velocity of body s from the spatial twist of its
 * joint chain: rear articulation (if rear) and leg swing k (if k >= 0);
 * Trear: the rear frame's pose when rear, else the identity (what
 * twm_kin_rear_transform gives for 0). */
static void joint_velocity(const twm_chassis *c, const twm_joints *j, int rear, int k,
                           const double Trear[4][4], twm_body_state *s)
{
  double v[3] = {0.0, 0.0, 0.0}, om[3] = {0.0, 0.0, 0.0};
  if (rear) { /* xi_gamma: w = z through O */
    om[2] = j->gamma_dot;
    double z[3] = {0.0, 0.0, j->gamma_dot};
    twb_cross(z, s->com, v);
  }
  if (k >= 0) { /* xi_k moved by the articulation: axis R_gamma w_k through R_gamma P_k */
    double P[3], w[3], wk[3], Pk[3], d[3], vk[3];
    const double(*T)[4] = Trear;
    twm_kin_pivot0(c, k, P, w);
    twm_T_apply(T, P, Pk);
    for (int i = 0; i < 3; i++)
      wk[i] = (T[i][0] * w[0] + T[i][1] * w[1] + T[i][2] * w[2]) * j->theta_dot[k];
    twb_axpy(s->com, -1.0, Pk, d);
    twb_cross(wk, d, vk);
    twb_axpy(v, 1.0, vk, v);
    twb_axpy(om, 1.0, wk, om);
  }
  memcpy(s->vel, v, sizeof v);
  memcpy(s->omega, om, sizeof om);
}

static int rates_finite(const twm_joints *j)
{
  if (!isfinite(j->gamma) || !isfinite(j->gamma_dot))
    return 0;
  for (int k = 0; k < TWM_NWHEELS; k++)
    if (!isfinite(j->theta[k]) || !isfinite(j->theta_dot[k]))
      return 0;
  return 1;
}

/* Wheel k's centre in O under its leg transform T, computed as
 * twm_kin_wheel_centres does (same operations, same order: same bits). */
static void wheel_centre(const twm_chassis *c, int k, const double (*T)[4], double out[3])
{
  double P[3], w[3];
  twm_kin_pivot0(c, k, P, w);
  double c0[3] = {w[1] * c->L1, 0.0, 0.0}; /* in the pivot frame; w[1] = s_k */
  twm_T_apply(T, c0, out);
}

/* twm_mass_bodies, with the joint-induced velocities when moving, else
 * with vel and omega left zero (set_body's and lump_leg's). */
static int bodies_at(const twm_chassis *c, const twm_joints *j, int moving, twm_bodyset *out)
{
  if (!c || !j || !out || !rates_finite(j))
    return TWB_EINVAL;
  double T[4][4], Trear[4][4], Tfront[4][4];
  out->n = TWM_NBODIES;
  set_body(&out->body[TWM_BODY_FRONT], &c->front);
  set_body(&out->body[TWM_BODY_REAR], &c->rear);
  twm_kin_rear_transform(j->gamma, Trear); /* once: the rear body and both rear legs use it */
  twm_kin_rear_transform(0.0, Tfront);
  displace_body(&out->body[TWM_BODY_REAR], TWM_CT44(Trear));
  if (moving)
    joint_velocity(c, j, 1, -1, TWM_CT44(Trear), &out->body[TWM_BODY_REAR]);
  twm_body_state leg;
  lump_leg(c, &leg);
  for (int k = 0; k < TWM_NWHEELS; k++) {
    twm_body_state *s = &out->body[TWM_BODY_LEG0 + k];
    int rear = k >= TWM_RL;
    *s = leg;
    mirror_leg(k, s);
    twm_kin_leg_transform_at(c, j, k, TWM_CT44(Trear), T);
    displace_body(s, TWM_CT44(T));
    if (moving)
      joint_velocity(c, j, rear, k, TWM_CT44(rear ? Trear : Tfront), s);
    wheel_centre(c, k, TWM_CT44(T), out->wheel_centre[k]);
  }
  return TWB_OK;
}

int twm_mass_bodies(const twm_chassis *c, const twm_joints *j, twm_bodyset *out)
{
  return bodies_at(c, j, 1, out);
}

int twm_mass_poses(const twm_chassis *c, const twm_joints *j, twm_bodyset *out)
{
  return bodies_at(c, j, 0, out);
}

void twm_mass_total(const twm_bodyset *b, double *mass, double com[3], double inertia[3][3])
{
  double m = 0.0, x[3] = {0.0, 0.0, 0.0}, I[3][3] = {{0.0}};
  int n = b->n < TWM_NBODIES ? b->n : TWM_NBODIES;
  int whole = com != NULL || inertia != NULL; /* the mass alone needs no CoM */
  for (int i = 0; i < n; i++) {
    m += b->body[i].mass;
    if (whole)
      twb_axpy(x, b->body[i].mass, b->body[i].com, x);
  }
  for (int i = 0; i < 3; i++)
    x[i] = m > 0.0 ? x[i] / m : 0.0;
  for (int i = 0; m > 0.0 && inertia != NULL && i < n; i++) {
    double d[3];
    for (int r = 0; r < 3; r++)
      for (int k = 0; k < 3; k++)
        I[r][k] += b->body[i].inertia[r][k];
    twb_axpy(b->body[i].com, -1.0, x, d);
    twb_add_parallel_axis(I, b->body[i].mass, d);
  }
  if (mass)
    *mass = m;
  if (com)
    memcpy(com, x, sizeof x);
  if (inertia)
    memcpy(inertia, I, sizeof I);
}
