/* twm_bounce: the chassis as one free multibody on its four tyres
 * (twm_bounce.h; docs/model.md section 4.7). */
#include "twm_bounce.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "twb_error.h"
#include "twb_math.h"
#include "twm_kin.h"
#include "twm_mass.h"
#include "twm_predict.h"
#include "twm_rk.h"

/* State: CoM position and velocity (Gl), attitude quaternion of O (w, x, y,
 * z), angular momentum about the CoM (Gl). */
enum { Y_X = 0, Y_V = 3, Y_Q = 6, Y_H = 10, NY = 13 };

#define RTOL 1e-8
#define WHEEL_DT 1e-5 /* s, central difference for the wheel centres' joint-driven velocity */

/* The machine's mass properties at time t relative to O (O axes): CoM c,
 * its joint-driven velocity cdot, inertia I about c, the joint motion's
 * angular momentum h about c, the wheel centres w. */
typedef struct mass_at {
  double M, c[3], cdot[3], I[3][3], h[3], wheel[TWM_NWHEELS][3];
} mass_at;

struct twm_bounce_solver {
  twm_rk_problem p;     /* the run's tolerances, right-hand side and roots */
  const twm_chassis *c; /* the run's, for the right-hand side */
  const twm_bounce_start *st;
  int still;            /* the joints hold still over the run: fixed is their mass properties */
  mass_at fixed;
  int plane;            /* the ground is a plane (no obstacles): n its unit normal, z0 on it */
  double n[3], z0;
};

/* The distance of point c from the ground along the normal n at its foot:
 * on a plane in closed form, else twm_ground_foot's iteration. */
static double ground_distance(const twm_bounce_solver *s, const double c[3], double n[3])
{
  if (!s->plane)
    return twm_ground_foot(&s->st->ground, c, n);
  memcpy(n, s->n, sizeof s->n);
  return n[0] * c[0] + n[1] * c[1] + n[2] * (c[2] - s->z0);
}

/* The mass properties of the six bodies at time t of the joint motion
 * prescribed from j0. Returns 0 or twm_mass_bodies' code. */
static int bodies_at_time(const twm_chassis *ch, const twm_joints *j0, double t, mass_at *m)
{
  twm_joints j;
  twm_bodyset bs;
  int rc;
  twm_predict_joints_at(ch, j0, t, &j);
  if ((rc = twm_mass_bodies(ch, &j, &bs)) != TWB_OK)
    return rc;
  memset(m, 0, sizeof *m);
  for (int k = 0; k < bs.n; k++) {
    const twm_body_state *b = &bs.body[k];
    m->M += b->mass;
    twb_axpy(m->c, b->mass, b->com, m->c);
    twb_axpy(m->cdot, b->mass, b->vel, m->cdot);
  }
  for (int i = 0; i < 3; i++) {
    m->c[i] /= m->M;
    m->cdot[i] /= m->M;
  }
  for (int k = 0; k < bs.n; k++) {
    const twm_body_state *b = &bs.body[k];
    double d[3], dv[3], Iw[3], dxv[3];
    twb_sub(b->com, m->c, d);
    twb_sub(b->vel, m->cdot, dv);
    for (int r = 0; r < 3; r++)
      for (int s = 0; s < 3; s++)
        m->I[r][s] += b->inertia[r][s];
    twb_add_parallel_axis(m->I, b->mass, d);
    twb_mv(TWB_CM33(b->inertia), b->omega, Iw);
    twb_cross(d, dv, dxv);
    for (int i = 0; i < 3; i++)
      m->h[i] += Iw[i] + b->mass * dxv[i];
  }
  memcpy(m->wheel, bs.wheel_centre, sizeof m->wheel);
  return TWB_OK;
}

/* x = A^-1 b for a symmetric positive definite 3x3 A (Cramer). */
static int solve3(const double A[3][3], const double b[3], double x[3])
{
  double c0[3] = {A[0][0], A[1][0], A[2][0]}, c1[3] = {A[0][1], A[1][1], A[2][1]},
         c2[3] = {A[0][2], A[1][2], A[2][2]}, t[3];
  twb_cross(c1, c2, t);
  double det = twb_dot(c0, t);
  if (!(fabs(det) > 0.0))
    return TWB_EGEOM;
  x[0] = twb_dot(b, t) / det;
  twb_cross(b, c2, t);
  x[1] = twb_dot(c0, t) / det;
  twb_cross(c1, b, t);
  x[2] = twb_dot(c0, t) / det;
  return TWB_OK;
}

static void quat_to_R(const double q[4], double R[3][3])
{
  static const double zero[3] = {0.0, 0.0, 0.0};
  twm_pose P;
  twm_pose_from_quat(q, zero, &P);
  memcpy(R, P.R, sizeof P.R);
}

/* The mass properties at t: computed once for joints that hold still. */
static int mass_properties(const twm_bounce_solver *s, double t, mass_at *m)
{
  if (s->still) {
    *m = s->fixed;
    return TWB_OK;
  }
  return bodies_at_time(s->c, &s->st->j0, t, m);
}

/* 1 when no joint moves or is accelerated from j. */
static int joints_still(const twm_joints *j)
{
  int still = j->gamma_dot == 0.0 && j->gamma_ddot == 0.0;
  for (int k = 0; k < TWM_NWHEELS; k++)
    still &= j->theta_dot[k] == 0.0 && j->theta_ddot[k] == 0.0;
  return still;
}

/* The machine's motion at t in state y: body rate w (O axes), tyre loads,
 * deflections and wheel centres (Gl); the derivative into dy when not NULL. */
typedef struct motion {
  double R[3][3], w[3], load[TWM_NWHEELS], defl[TWM_NWHEELS], centre[TWM_NWHEELS][3];
} motion;

static int eval(const twm_bounce_solver *s, double t, const double *y, double *dy, motion *mo)
{
  const twm_chassis *ch = s->c;
  const twm_bounce_start *st = s->st;
  mass_at m, mp, mm;
  double q[4], qn = 0.0, Hb[3], force[3] = {0.0, 0.0, 0.0}, torque[3] = {0.0, 0.0, 0.0};
  int rc;
  if ((rc = mass_properties(s, t, &m)) != TWB_OK)
    return rc;
  for (int i = 0; i < 4; i++)
    qn += y[Y_Q + i] * y[Y_Q + i];
  qn = sqrt(qn);
  for (int i = 0; i < 4; i++)
    q[i] = y[Y_Q + i] / qn;
  quat_to_R(q, mo->R);
  twb_mtv(TWB_CM33(mo->R), y + Y_H, Hb);
  for (int i = 0; i < 3; i++)
    Hb[i] -= m.h[i];
  if ((rc = solve3(TWB_CM33(m.I), Hb, mo->w)) != TWB_OK)
    return rc;
  if (st->tyre_c > 0.0 && ((rc = mass_properties(s, t + WHEEL_DT, &mp)) != TWB_OK ||
                           (rc = mass_properties(s, fmax(t - WHEEL_DT, 0.0), &mm)) != TWB_OK))
    return rc;
  for (int k = 0; k < TWM_NWHEELS; k++) {
    double d_O[3], d[3], cen[3], n[3], dist, f, arm[3], tq[3];
    twb_sub(m.wheel[k], m.c, d_O);
    twb_mv(TWB_CM33(mo->R), d_O, d);
    twb_axpy(y + Y_X, 1.0, d, cen);
    memcpy(mo->centre[k], cen, sizeof cen);
    dist = ground_distance(s, cen, n);
    mo->defl[k] = ch->r - dist;
    f = st->tyre_k * mo->defl[k];
    if (st->tyre_c > 0.0 && mo->defl[k] > 0.0) {
      /* the centre's velocity: the CoM's, the rotation's, the joints' */
      double wxd[3], dd[3], v_O[3], v[3], dt = t + WHEEL_DT - fmax(t - WHEEL_DT, 0.0);
      twb_cross(mo->w, d_O, wxd);
      for (int i = 0; i < 3; i++)
        dd[i] = ((mp.wheel[k][i] - mp.c[i]) - (mm.wheel[k][i] - mm.c[i])) / dt;
      twb_axpy(wxd, 1.0, dd, v_O);
      twb_mv(TWB_CM33(mo->R), v_O, v);
      twb_axpy(v, 1.0, y + Y_V, v);
      f -= st->tyre_c * twb_dot(n, v);
    }
    mo->load[k] = f > 0.0 && mo->defl[k] > 0.0 ? f : 0.0;
    /* the force acts at the foot on the ground, along its normal */
    twb_axpy(d, -dist, n, arm);
    twb_cross(arm, n, tq);
    twb_axpy(force, mo->load[k], n, force);
    twb_axpy(torque, mo->load[k], tq, torque);
  }
  if (dy == NULL)
    return TWB_OK;
  for (int i = 0; i < 3; i++) {
    dy[Y_X + i] = y[Y_V + i];
    dy[Y_V + i] = force[i] / m.M;
    dy[Y_H + i] = torque[i];
  }
  dy[Y_V + 2] -= ch->gravity;
  /* q' = q (0, w) / 2, on the unnormalised state (its norm is held by the
   * normalisation above, not by the derivative) */
  const double *p = y + Y_Q, *w = mo->w;
  dy[Y_Q + 0] = 0.5 * (-p[1] * w[0] - p[2] * w[1] - p[3] * w[2]);
  dy[Y_Q + 1] = 0.5 * (p[0] * w[0] + p[2] * w[2] - p[3] * w[1]);
  dy[Y_Q + 2] = 0.5 * (p[0] * w[1] + p[3] * w[0] - p[1] * w[2]);
  dy[Y_Q + 3] = 0.5 * (p[0] * w[2] + p[1] * w[1] - p[2] * w[0]);
  return TWB_OK;
}

/* The right-hand side into dy (when not NULL), and one root per tyre into
 * g (when not NULL): its deflection crossing zero, the spring's kink, where
 * a step ends. */
static int rk_fn(double t, const double *y, double *dy, double *g, void *user)
{
  motion mo;
  int rc = eval(user, t, y, dy, &mo);
  for (int k = 0; rc == TWB_OK && g && k < TWM_NWHEELS; k++)
    g[k] = mo.defl[k];
  return rc;
}

int twm_bounce_create(twm_bounce_solver **out)
{
  twm_bounce_solver *s;
  if (out == NULL)
    return TWB_EINVAL;
  if ((s = calloc(1, sizeof *s)) == NULL)
    return TWB_ENOMEM;
  *out = s;
  return TWB_OK;
}

void twm_bounce_destroy(twm_bounce_solver *s)
{
  free(s);
}

static int finite_n(const double *v, int n)
{
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i]))
      return 0;
  return 1;
}

/* 1 for a ground of finite numbers and at most its room of obstacles. */
static int ground_ok(const twm_ground *g)
{
  double p[3] = {g->z0, g->slope_x, g->slope_y};
  if (!finite_n(p, 3) || g->n_obstacles < 0 || g->n_obstacles > TWM_GROUND_MAX_OBSTACLES)
    return 0;
  for (int i = 0; i < g->n_obstacles; i++) {
    const twm_obstacle *o = &g->obstacle[i];
    double q[5] = {o->x, o->y, o->half_x, o->half_y, o->height};
    if (!finite_n(q, 5))
      return 0;
  }
  return 1;
}

/* y at t = 0 from st: the CoM's velocity is O's plus the rotation's and the
 * joints' share at the CoM; the angular momentum about the CoM I w + h. */
static int initial_state(const twm_bounce_solver *s, double *y)
{
  const twm_bounce_start *st = s->st;
  mass_at m;
  double R[3][3], wxc[3], v_O[3], L_O[3];
  int rc;
  if ((rc = mass_properties(s, 0.0, &m)) != TWB_OK)
    return rc;
  quat_to_R(st->att_q, R);
  twb_cross(st->gyro, m.c, wxc);
  for (int i = 0; i < 3; i++)
    v_O[i] = st->vel_O[i] + wxc[i] + m.cdot[i];
  twb_mv(TWB_CM33(m.I), st->gyro, L_O);
  for (int i = 0; i < 3; i++)
    L_O[i] += m.h[i];
  memcpy(y + Y_X, st->com, 3 * sizeof(double));
  twb_mv(TWB_CM33(R), v_O, y + Y_V);
  memcpy(y + Y_Q, st->att_q, 4 * sizeof(double));
  twb_mv(TWB_CM33(R), L_O, y + Y_H);
  return TWB_OK;
}

/* The run's problem: 13 states, a root per tyre either way, RTOL with
 * absolute tolerances per kind of state (L0: the angular momentum's scale,
 * kg m^2/s), no step longer than the samples' spacing. */
static void problem_set(twm_bounce_solver *s, double L0, double spacing)
{
  twm_rk_problem *p = &s->p;
  memset(p, 0, sizeof *p);
  p->n = NY;
  p->nroots = TWM_NWHEELS;
  p->fn = rk_fn;
  p->user = s;
  p->rtol = RTOL;
  for (int i = 0; i < NY; i++)
    p->atol[i] = i < Y_V ? 1e-9 : i < Y_Q ? 1e-8 : i < Y_H ? 1e-10 : 1e-10 * L0;
  p->hmax = spacing;
  p->max_steps = 200000;
}

static int sample_at(const twm_bounce_solver *s, double t, const double *y, twm_bounce_sample *o)
{
  motion mo;
  double qn = 0.0;
  int rc = eval(s, t, y, NULL, &mo);
  if (rc != TWB_OK)
    return rc;
  o->t = t;
  for (int i = 0; i < 4; i++)
    qn += y[Y_Q + i] * y[Y_Q + i];
  for (int i = 0; i < 4; i++)
    o->att_q[i] = y[Y_Q + i] / sqrt(qn);
  memcpy(o->gyro, mo.w, sizeof o->gyro);
  memcpy(o->com, y + Y_X, sizeof o->com);
  memcpy(o->com_vel, y + Y_V, sizeof o->com_vel);
  memcpy(o->load, mo.load, sizeof o->load);
  memcpy(o->wheel, mo.centre, sizeof o->wheel);
  return TWB_OK;
}

int twm_bounce_run(twm_bounce_solver *s, const twm_chassis *c, const twm_bounce_start *st, double horizon,
                   int nout, twm_bounce_sample *out)
{
  double y0[NY], L0;
  twm_rk r;
  int rc;
  if (s == NULL || c == NULL || st == NULL || out == NULL || !(horizon > 0.0) || !isfinite(horizon) ||
      nout < 2 || nout > TWM_BOUNCE_MAXOUT || !(st->tyre_k > 0.0) || !(st->tyre_c >= 0.0) ||
      !finite_n(st->att_q, 4) || !finite_n(st->gyro, 3) || !finite_n(st->com, 3) ||
      !finite_n(st->vel_O, 3) || !isfinite(st->tyre_k) || !isfinite(st->tyre_c) || !ground_ok(&st->ground))
    return TWB_EINVAL;
  s->c = c;
  s->st = st;
  s->plane = st->ground.n_obstacles == 0;
  if (s->plane) {
    s->n[0] = -st->ground.slope_x;
    s->n[1] = -st->ground.slope_y;
    s->n[2] = 1.0;
    twb_unit(s->n);
    s->z0 = st->ground.z0;
  }
  s->still = 0;
  if (joints_still(&st->j0)) {
    if ((rc = bodies_at_time(c, &st->j0, 0.0, &s->fixed)) != TWB_OK)
      return rc;
    s->still = 1;
  }
  if ((rc = initial_state(s, y0)) != TWB_OK)
    return rc;
  L0 = fmax(twb_norm(y0 + Y_H), 1.0);
  problem_set(s, L0, horizon / (nout - 1));
  if ((rc = twm_rk_start(&r, &s->p, 0.0, y0)) != TWB_OK || (rc = sample_at(s, 0.0, y0, &out[0])) != TWB_OK)
    return rc;
  for (int k = 1; k < nout; k++) {
    double tout = horizon * k / (nout - 1);
    while (r.t < tout) /* steps end at each tyre's kink and at tout */
      if ((rc = twm_rk_step(&r, tout, NULL)) != TWB_OK)
        return rc;
    if ((rc = sample_at(s, tout, r.y, &out[k])) != TWB_OK)
      return rc;
  }
  return TWB_OK;
}
