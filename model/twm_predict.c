/* twm_predict: tilt predictions over a horizon for a rigid body about a
 * support edge, and for the articulated chassis under prescribed leg and
 * steering accelerations (coefficients from the six bodies each step). */
#include "twm_predict.h"

#include <math.h>
#include <string.h>

#include "twm_kin.h"
#include "twm_mass.h"
#include "twm_turn.h"
#include "twb_math.h"

/* Central-difference time step (s) for the stance frame's velocity. */
#define TWM_PREDICT_FD 1e-5

static void fill_prediction(twm_prediction *out)
{
  out->peak_tilt = out->run.peak_phi;
  out->time_to_peak = out->run.t_peak;
  out->tips_over = out->run.tipped;
  out->time_to_tip = out->run.tipped ? out->run.t_tip : NAN;
}

static int run_prediction(twm_tilt_solver *sol, twm_tilt_config *cfg, const twm_tilt_config *cfg_in,
                          double phi0, double phi_dot0, double horizon, int nout,
                          twm_prediction *out)
{
  if (cfg_in) {
    cfg->tyre_k = cfg_in->tyre_k;
    cfg->tyre_c = cfg_in->tyre_c;
    cfg->method = cfg_in->method;
    cfg->dt_fixed = cfg_in->dt_fixed;
    cfg->rtol = cfg_in->rtol;
    cfg->atol = cfg_in->atol;
    cfg->stop_at_tip = cfg_in->stop_at_tip;
  }
  memset(out, 0, sizeof *out);
  int rc = twm_tilt_run(sol, cfg, phi0, phi_dot0, horizon, nout, &out->run);
  if (rc == TWB_OK)
    fill_prediction(out);
  return rc;
}

/* ---- rigid body ---- */

static int rigid_coeffs(double t, void *user, twm_tilt_coeffs *out)
{
  (void)t;
  *out = *(const twm_tilt_coeffs *)user;
  return TWB_OK;
}

int twm_predict_rigid(twm_tilt_solver *sol, const twm_support *s, int edge, double mass,
                      const double inertia[3][3], const double accel[3], double gravity,
                      double phi0, double phi_dot0, double horizon, int nout,
                      const twm_tilt_config *cfg_in, twm_prediction *out)
{
  if (!sol || !s || !inertia || !out || edge < 0 || edge >= s->n || !isfinite(mass) ||
      !isfinite(gravity) || (accel && !twb_finite3(accel)))
    return TWB_EINVAL;
  if (!(mass > 0.0) || !(gravity > 0.0))
    return TWB_EPHYS;
  const twm_edge *e = &s->edge[edge];
  twm_bodyset b = {.n = 1};
  b.body[0].mass = mass;
  memcpy(b.body[0].com, s->com, sizeof b.body[0].com);
  memcpy(b.body[0].inertia, inertia, sizeof b.body[0].inertia);
  twm_tilt_coeffs k;
  twm_tilt_coeffs_from_bodies(&b, e->p, e->tip_axis, &k);
  twm_tilt_config cfg = twm_tilt_default_config();
  memcpy(cfg.axis, e->tip_axis, sizeof cfg.axis);
  for (int i = 0; i < 3; i++)
    cfg.gravity[i] = (i == 2 ? -gravity : 0.0) - (accel ? accel[i] : 0.0);
  cfg.coeffs = rigid_coeffs;
  cfg.user = &k;
  return run_prediction(sol, &cfg, cfg_in, phi0, phi_dot0, horizon, nout, out);
}

int twm_predict_bodies(twm_tilt_solver *sol, const twm_bodyset *b, const double axis_point[3],
                       const double u[3], const double g_eff[3], double phi0, double phi_dot0,
                       double horizon, int nout, const twm_tilt_config *cfg_in,
                       twm_prediction *out)
{
  if (!sol || !b || !axis_point || !u || !g_eff || !out || b->n < 1 || b->n > TWM_NBODIES ||
      !twb_finite3(axis_point) || !twb_finite3(u) || !twb_finite3(g_eff))
    return TWB_EINVAL;
  twm_tilt_coeffs k;
  twm_tilt_config cfg = twm_tilt_default_config();
  twm_tilt_coeffs_from_bodies(b, axis_point, u, &k);
  memcpy(cfg.axis, u, sizeof cfg.axis);
  memcpy(cfg.gravity, g_eff, sizeof cfg.gravity);
  cfg.coeffs = rigid_coeffs;
  cfg.user = &k;
  return run_prediction(sol, &cfg, cfg_in, phi0, phi_dot0, horizon, nout, out);
}

/* ---- prescribed joint motion ---- */

/* One joint from (q0, v0) at constant acceleration acc, rate clamped to
 * |v| <= vmax, angle stopped at [qmin, qmax] (velocity zero at the stop). */
static void joint_at(double q0, double v0, double acc, double vmax, double qmin, double qmax,
                     double t, double *q, double *v, double *a)
{
  double target = acc > 0.0 ? vmax : -vmax;
  double t1 = acc != 0.0 ? (target - v0) / acc : INFINITY;
  if (!(t1 > 0.0))
    t1 = 0.0; /* already at or beyond the rate limit: coast */
  double tc = fmin(t, t1);
  *q = q0 + v0 * tc + 0.5 * acc * tc * tc;
  *v = v0 + acc * tc;
  *a = t < t1 ? acc : 0.0;
  if (t > t1) {
    *q += *v * (t - t1);
  }
  if (*q > qmax || *q < qmin) {
    *q = fmin(qmax, fmax(qmin, *q));
    *v = 0.0;
    *a = 0.0;
  }
}

/* Times (s, > 0) where joint (q0, v0, acc) reaches its rate limit or a
 * stop: up to two, appended to t[*n]. */
static void joint_breaks(double q0, double v0, double acc, double vmax, double qmin, double qmax,
                         double *t, int *n)
{
  if (acc == 0.0 && v0 == 0.0)
    return;
  double target = acc > 0.0 ? vmax : -vmax;
  double t1 = acc != 0.0 ? fmax(0.0, (target - v0) / acc) : 0.0;
  if (acc != 0.0 && t1 > 0.0)
    t[(*n)++] = t1;
  /* the stop: bisection on the monotone-in-time distance to the limit */
  double q, v, a, lo = 0.0, hi = 1.0;
  for (int i = 0; i < 12; i++, hi *= 2.0) {
    joint_at(q0, v0, acc, vmax, qmin, qmax, hi, &q, &v, &a);
    if (v == 0.0 && a == 0.0)
      break;
  }
  if (!(v == 0.0 && a == 0.0))
    return; /* not within ~1 hour */
  for (int i = 0; i < 60; i++) {
    double mid = 0.5 * (lo + hi);
    joint_at(q0, v0, acc, vmax, qmin, qmax, mid, &q, &v, &a);
    if (v == 0.0 && a == 0.0)
      hi = mid;
    else
      lo = mid;
  }
  t[(*n)++] = hi;
}

/* Sorted restart times of all joints' kinks into cfg. */
static void motion_breaks(const twm_chassis *c, const twm_joints *j0, twm_tilt_config *cfg)
{
  double t[2 * (TWM_NWHEELS + 1)];
  int n = 0;
  joint_breaks(j0->gamma, j0->gamma_dot, j0->gamma_ddot, c->steer_rate_max, -c->artic_max,
               c->artic_max, t, &n);
  for (int k = 0; k < TWM_NWHEELS; k++)
    joint_breaks(j0->theta[k], j0->theta_dot[k], j0->theta_ddot[k], c->leg_rate_max,
                 c->leg_angle_min, c->leg_angle_max, t, &n);
  for (int i = 1; i < n; i++) /* insertion sort, n <= 10 */
    for (int k = i; k > 0 && t[k] < t[k - 1]; k--) {
      double x = t[k];
      t[k] = t[k - 1];
      t[k - 1] = x;
    }
  cfg->n_breaks = n < TWM_TILT_MAXBREAKS ? n : TWM_TILT_MAXBREAKS;
  memcpy(cfg->breaks, t, (size_t)cfg->n_breaks * sizeof t[0]);
}

void twm_predict_joints_at(const twm_chassis *c, const twm_joints *j0, double t, twm_joints *out)
{
  *out = *j0;
  joint_at(j0->gamma, j0->gamma_dot, j0->gamma_ddot, c->steer_rate_max, -c->artic_max,
           c->artic_max, t, &out->gamma, &out->gamma_dot, &out->gamma_ddot);
  for (int k = 0; k < TWM_NWHEELS; k++)
    joint_at(j0->theta[k], j0->theta_dot[k], j0->theta_ddot[k], c->leg_rate_max,
             c->leg_angle_min, c->leg_angle_max, t, &out->theta[k], &out->theta_dot[k],
             &out->theta_ddot[k]);
}

/* The axis frame W in O: origin at wheel a's ground contact, e1 along the
 * axis (wheel a -> wheel b), e3 the initial ground normal n0 made normal to
 * e1, e2 = e3 x e1; R = [e1 e2 e3] maps W to O. Only the axis wheels move
 * it: the lifted side's legs do not change the tilt's reference. */
typedef struct stance_frame {
  double o[3];
  double R[3][3];
} stance_frame;

static int stance_at(const twm_chassis_tilt *ct, const double n0[3], const double cen[4][3],
                     stance_frame *f)
{
  double e1[3], e2[3], e3[3];
  twb_sub(cen[ct->wheel_b], cen[ct->wheel_a], e1);
  if (!(twb_unit(e1) > 0.0))
    return TWB_EGEOM;
  twb_axpy(n0, -twb_dot(n0, e1), e1, e3);
  if (!(twb_unit(e3) > 1e-6))
    return TWB_EGEOM;
  twb_cross(e3, e1, e2);
  for (int i = 0; i < 3; i++) {
    f->R[i][0] = e1[i];
    f->R[i][1] = e2[i];
    f->R[i][2] = e3[i];
    f->o[i] = cen[ct->wheel_a][i] - ct->chassis->r * e3[i];
  }
  return TWB_OK;
}

/* Upward normal (in O) of the plane of wheel centres a, b, c and the sign
 * s such that a right-hand turn about s e1 lifts wheel c. */
static int initial_plane(const twm_chassis_tilt *ct, const double cen[4][3], double n0[3],
                         double *sgn)
{
  double e1[3], ac[3];
  twb_sub(cen[ct->wheel_b], cen[ct->wheel_a], e1);
  twb_sub(cen[ct->wheel_c], cen[ct->wheel_a], ac);
  double len = twb_unit(e1);
  twb_cross(e1, ac, n0);
  if (!(twb_unit(n0) > 1e-9 * len))
    return TWB_EGEOM;
  *sgn = 1.0;
  if (n0[2] < 0.0) {
    for (int i = 0; i < 3; i++)
      n0[i] = -n0[i];
    *sgn = -1.0;
  }
  return TWB_OK;
}

/* Angular velocity (in O) and origin velocity of W from frames at t -+ h. */
static void stance_rates(const stance_frame *m, const stance_frame *p, const stance_frame *f,
                         double h, double w[3], double v[3])
{
  double Rd[3][3], Om[3][3];
  for (int i = 0; i < 3; i++) {
    v[i] = (p->o[i] - m->o[i]) / (2.0 * h);
    for (int k = 0; k < 3; k++)
      Rd[i][k] = (p->R[i][k] - m->R[i][k]) / (2.0 * h);
  }
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++)
      Om[i][k] = Rd[i][0] * f->R[k][0] + Rd[i][1] * f->R[k][1] + Rd[i][2] * f->R[k][2];
  w[0] = 0.5 * (Om[2][1] - Om[1][2]);
  w[1] = 0.5 * (Om[0][2] - Om[2][0]);
  w[2] = 0.5 * (Om[1][0] - Om[0][1]);
}

/* Body k (in O, velocities relative to O) into W, velocities relative to W. */
static void body_to_stance(twm_body_state *b, const stance_frame *f, const double w[3],
                           const double v[3])
{
  double r[3], wxr[3], rel[3], x[3], tmp[3][3], Rt[3][3];
  twb_sub(b->com, f->o, r);
  twb_cross(w, r, wxr);
  for (int i = 0; i < 3; i++)
    rel[i] = b->vel[i] - v[i] - wxr[i];
  twb_mtv(f->R, r, x);
  memcpy(b->com, x, sizeof x);
  twb_mtv(f->R, rel, b->vel);
  twb_sub(b->omega, w, rel);
  twb_mtv(f->R, rel, b->omega);
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++)
      Rt[i][k] = f->R[k][i];
  memcpy(tmp, b->inertia, sizeof tmp);
  twb_rotate_tensor((const double(*)[3])Rt, (const double(*)[3])tmp, b->inertia); /* R^T I R */
}

/* The joints at t moved by s seconds along their current rates. */
static void joints_shift(const twm_joints *j, double s, twm_joints *out)
{
  *out = *j;
  out->gamma += s * j->gamma_dot;
  for (int k = 0; k < TWM_NWHEELS; k++)
    out->theta[k] += s * j->theta_dot[k];
}

/* Coefficients between two kinks are analytic in time, so they are
 * interpolated at Chebyshev points of the first kind on segments of at most
 * CHEB_SPAN seconds (first kind: no node sits on a kink). Values packed as
 * J, B, M, r_c (3), phi_touch. */
#define CHEB_NODES 11  /* degree 10: interpolation error below CVODE's (docs/model.md) */
#define CHEB_SPAN 0.5 /* s */
enum { CF_J = 0, CF_B, CF_M, CF_R, CF_TOUCH = CF_R + 3, CF_A, CF_N = CF_A + 3 };

typedef struct cheb_seg {
  int valid;
  double t0, t1;                 /* s, segment */
  double f[CHEB_NODES][CF_N];    /* values at the nodes */
} cheb_seg;

typedef struct chassis_ctx {
  const twm_chassis_tilt *ct;
  const twm_tilt_config *cfg; /* its breaks bound the segments */
  double n0[3]; /* initial ground normal in O */
  double sgn;   /* tilt axis u = sgn e1 */
  double u[3];  /* tilt axis in W */
  cheb_seg seg[2]; /* the two most recent segments */
  int next_slot;   /* which one to replace */
  double node[CHEB_NODES];   /* cos((2j+1) pi / 2N) on [-1, 1] */
  double weight[CHEB_NODES]; /* barycentric weights (-1)^j sin((2j+1) pi / 2N) */
  double to_tilt[3][3]; /* a ground-fixed vector in O at t = 0 -> tilt-frame coordinates */
  double a0[3];         /* m/s^2, the turn's acceleration at the CoM at t = 0, in O */
} chassis_ctx;

/* Tilt (rad) at which lifted wheel centre c (in W) is r above the ground:
 * z(phi) = c_y sin(s phi) + c_z cos(s phi) = r, the root where z rises with
 * phi and that lies nearest the current stance. */
static double touch_angle(const double c[3], double s, double r)
{
  double rho = hypot(c[1], c[2]);
  if (!(rho > r))
    return -M_PI / 2; /* cannot reach the ground: never touches in range */
  double beta = atan2(c[1], c[2]), d = acos(r / rho);
  double a1 = s * (beta - d), a2 = s * (beta + d);
  double rise1 = s * (c[1] * cos(s * a1) - c[2] * sin(s * a1));
  return rise1 > 0.0 ? a1 : a2;
}

/* The lifted side's touchdown tilt: the first of its wheels to meet the
 * ground as phi falls. */
static double lifted_touch(const chassis_ctx *cx, const stance_frame *f, const double cen[4][3])
{
  double best = -INFINITY;
  for (int k = 0; k < TWM_NWHEELS; k++) {
    if (k == cx->ct->wheel_a || k == cx->ct->wheel_b)
      continue;
    double r[3], w[3];
    twb_sub(cen[k], f->o, r);
    twb_mtv(f->R, r, w);
    best = fmax(best, touch_angle(w, cx->sgn, cx->ct->chassis->r));
  }
  return best;
}

/* W at joints j (and the wheel centres there). */
static int frame_at(const chassis_ctx *cx, const twm_joints *j, stance_frame *f,
                    double cen[4][3])
{
  if (twm_kin_wheel_centres(cx->ct->chassis, j, cen) != TWB_OK)
    return TWB_EINVAL;
  return stance_at(cx->ct, cx->n0, (const double(*)[3])cen, f);
}

/* No joint moves at this instant (joints_shift leaves j as it is). */
static int joints_rates_zero(const twm_joints *j)
{
  int zero = j->gamma_dot == 0.0;
  for (int k = 0; k < TWM_NWHEELS; k++)
    zero = zero && j->theta_dot[k] == 0.0;
  return zero;
}

/* Poses b0 with no joint moving: their velocities zero, as twm_mass_bodies
 * gives them at zero rates. */
static void still_bodies(const twm_bodyset *b0, twm_bodyset *b)
{
  *b = *b0;
  for (int k = 0; k < b->n; k++) {
    memset(b->body[k].vel, 0, sizeof b->body[k].vel);
    memset(b->body[k].omega, 0, sizeof b->body[k].omega);
  }
}

/* The same joint angles, to the bit. */
static int same_angles(const twm_joints *a, const twm_joints *b)
{
  int same = a->gamma == b->gamma;
  for (int k = 0; k < TWM_NWHEELS; k++)
    same = same && a->theta[k] == b->theta[k];
  return same;
}

/* The acceleration (m/s^2, in O) at the CoM of bodies b of the machine
 * driving at ct->speed with joints j (wheel centres cen): the front frame's
 * planar motion, its yaw from the articulation (twm_turn). */
static void turn_accel_O(const twm_chassis_tilt *ct, const twm_joints *j, const double cen[4][3],
                         const twm_bodyset *b, double a[3])
{
  double L_f, L_r, mass, com[3], axle[3];
  twm_turn_axles(cen, j->gamma, &L_f, &L_r);
  double w = twm_turn_yaw_rate(ct->speed, j->gamma, j->gamma_dot, L_f, L_r);
  double w_dot = twm_turn_yaw_accel(ct->speed, j->gamma, j->gamma_dot, j->gamma_ddot, L_f, L_r);
  twm_mass_total(b, &mass, com, NULL); /* the CoM alone */
  for (int i = 0; i < 3; i++)
    axle[i] = 0.5 * (cen[TWM_FL][i] + cen[TWM_FR][i]);
  twm_turn_accel(ct->speed, w, w_dot, axle, com, a);
}

static int chassis_coeffs_eval(double t, const chassis_ctx *cx, twm_tilt_coeffs *out)
{
  const twm_chassis_tilt *ct = cx->ct;
  twm_joints j, jm, jp;
  stance_frame f, fm, fp;
  twm_bodyset b;
  double w[3], v[3], zero[3] = {0.0, 0.0, 0.0}, cen[4][3], cm[4][3], a[3] = {0.0, 0.0, 0.0};
  twm_predict_joints_at(ct->chassis, &ct->j0, t, &j);
  joints_shift(&j, -TWM_PREDICT_FD, &jm);
  joints_shift(&j, TWM_PREDICT_FD, &jp);
  /* the bodies' wheel centres are twm_kin_wheel_centres' to the bit */
  int rc = TWB_OK;
  if (ct->bodies0 != NULL && joints_rates_zero(&j) && same_angles(&j, &ct->j0))
    still_bodies(ct->bodies0, &b); /* no joint moves: the caller's poses serve */
  else
    rc = twm_mass_bodies(ct->chassis, &j, &b);
  if (rc == TWB_OK) {
    memcpy(cen, b.wheel_centre, sizeof cen);
    rc = stance_at(ct, cx->n0, (const double(*)[3])cen, &f);
  }
  if (rc == TWB_OK && joints_rates_zero(&j)) { /* jm = jp = j: the frame stands still */
    fm = fp = f;
  } else {
    rc = rc ? rc : frame_at(cx, &jm, &fm, cm);
    rc = rc ? rc : frame_at(cx, &jp, &fp, cm);
  }
  if (rc != TWB_OK)
    return rc;
  if (ct->speed != 0.0)
    turn_accel_O(ct, &j, (const double(*)[3])cen, &b, a);
  stance_rates(&fm, &fp, &f, TWM_PREDICT_FD, w, v);
  for (int k = 0; k < b.n; k++)
    body_to_stance(&b.body[k], &f, w, v);
  twm_tilt_coeffs_from_bodies(&b, zero, cx->u, out);
  out->phi_touch = lifted_touch(cx, &f, (const double(*)[3])cen);
  if (ct->speed != 0.0) {
    twb_axpy(a, -1.0, cx->a0, a);
    twb_mv(cx->to_tilt, a, out->accel);
  }
  return TWB_OK;
}

/* The segment [t0, t1) containing t: between consecutive breaks, cut into
 * pieces of at most CHEB_SPAN. */
static void segment_bounds(const chassis_ctx *cx, double t, double *t0, double *t1)
{
  double lo = 0.0, hi = INFINITY;
  for (int i = 0; i < cx->cfg->n_breaks; i++) {
    double b = cx->cfg->breaks[i];
    if (b <= t)
      lo = fmax(lo, b);
    else
      hi = fmin(hi, b);
  }
  double k = floor((t - lo) / CHEB_SPAN);
  *t0 = lo + k * CHEB_SPAN;
  *t1 = fmin(*t0 + CHEB_SPAN, hi);
}

static void cheb_init(chassis_ctx *cx)
{
  for (int j = 0; j < CHEB_NODES; j++) {
    double th = (2 * j + 1) * M_PI / (2 * CHEB_NODES);
    cx->node[j] = cos(th);
    cx->weight[j] = (j % 2 ? -1.0 : 1.0) * sin(th);
  }
}

static int cheb_build(const chassis_ctx *cx, double t0, double t1, cheb_seg *s)
{
  double mid = 0.5 * (t0 + t1), half = 0.5 * (t1 - t0);
  twm_tilt_coeffs k;
  for (int j = 0; j < CHEB_NODES; j++) {
    int rc = chassis_coeffs_eval(mid + half * cx->node[j], cx, &k);
    if (rc != TWB_OK)
      return rc;
    s->f[j][CF_J] = k.J;
    s->f[j][CF_B] = k.B;
    s->f[j][CF_M] = k.mass;
    for (int i = 0; i < 3; i++)
      s->f[j][CF_R + i] = k.r_c[i];
    s->f[j][CF_TOUCH] = k.phi_touch;
    for (int i = 0; i < 3; i++)
      s->f[j][CF_A + i] = k.accel[i];
  }
  s->t0 = t0;
  s->t1 = t1;
  s->valid = 1;
  return TWB_OK;
}

/* Barycentric interpolation on segment s. */
static void cheb_eval(const chassis_ctx *cx, const cheb_seg *s, double t, twm_tilt_coeffs *out)
{
  double x = (2.0 * t - s->t0 - s->t1) / (s->t1 - s->t0), num[CF_N] = {0}, den = 0.0;
  for (int j = 0; j < CHEB_NODES; j++) {
    double d = x - cx->node[j];
    if (d == 0.0) {
      memcpy(num, s->f[j], sizeof num);
      den = 1.0;
      break;
    }
    double w = cx->weight[j] / d;
    for (int i = 0; i < CF_N; i++)
      num[i] += w * s->f[j][i];
    den += w;
  }
  memset(out, 0, sizeof *out);
  out->J = num[CF_J] / den;
  out->B = num[CF_B] / den;
  out->mass = num[CF_M] / den;
  for (int i = 0; i < 3; i++)
    out->r_c[i] = num[CF_R + i] / den;
  out->phi_touch = num[CF_TOUCH] / den;
  for (int i = 0; i < 3; i++)
    out->accel[i] = num[CF_A + i] / den;
}

/* Coefficients at t from the segment interpolants (built on first use). */
static int chassis_coeffs(double t, void *user, twm_tilt_coeffs *out)
{
  chassis_ctx *cx = user;
  double t0, t1;
  segment_bounds(cx, t, &t0, &t1);
  for (int i = 0; i < 2; i++)
    if (cx->seg[i].valid && cx->seg[i].t0 == t0 && cx->seg[i].t1 == t1) {
      cheb_eval(cx, &cx->seg[i], t, out);
      return TWB_OK;
    }
  cheb_seg *s = &cx->seg[cx->next_slot];
  cx->next_slot ^= 1;
  int rc = cheb_build(cx, t0, t1, s);
  if (rc != TWB_OK) {
    s->valid = 0;
    return rc;
  }
  cheb_eval(cx, s, t, out);
  return TWB_OK;
}

/* Direct evaluation (reference mode): every request rebuilds the bodies. */
static int chassis_coeffs_exact(double t, void *user, twm_tilt_coeffs *out)
{
  return chassis_coeffs_eval(t, user, out);
}

/* No joint moves now or later. */
static int joints_still(const twm_joints *j)
{
  int still = j->gamma_dot == 0.0 && j->gamma_ddot == 0.0;
  for (int k = 0; k < TWM_NWHEELS; k++)
    still = still && j->theta_dot[k] == 0.0 && j->theta_ddot[k] == 0.0;
  return still;
}

static int wheels_ok(const twm_chassis_tilt *ct)
{
  int a = ct->wheel_a, b = ct->wheel_b, c = ct->wheel_c;
  return a >= 0 && a < TWM_NWHEELS && b >= 0 && b < TWM_NWHEELS && c >= 0 && c < TWM_NWHEELS &&
         a != b && a != c && b != c && twb_finite3(ct->g_eff_O) && isfinite(ct->speed);
}

/* The map of a ground-fixed vector given in O at t = 0 (stance frame f0,
 * tilted by phi0 about u) to untilted tilt-frame coordinates. */
static void o_to_tilt(const stance_frame *f0, const double u[3], double phi0, double M[3][3])
{
  for (int c = 0; c < 3; c++) {
    double e[3] = {c == 0, c == 1, c == 2}, w[3], r[3];
    twb_mtv(f0->R, e, w);
    twb_rotate(u, phi0, w, r);
    for (int i = 0; i < 3; i++)
      M[i][c] = r[i];
  }
}

/* The turn's acceleration at t = 0 that the caller's g_eff_O already holds
 * (turn_change_only), else none. */
static int turn_baseline(const twm_chassis_tilt *ct, const double cen[4][3], double a0[3])
{
  twm_bodyset b;
  memset(a0, 0, 3 * sizeof a0[0]);
  if (ct->speed == 0.0 || !ct->turn_change_only)
    return TWB_OK;
  if (ct->bodies0 != NULL) { /* the turn reads the bodies' masses and CoMs only */
    turn_accel_O(ct, &ct->j0, cen, ct->bodies0, a0);
    return TWB_OK;
  }
  int rc = twm_mass_bodies(ct->chassis, &ct->j0, &b);
  if (rc == TWB_OK)
    turn_accel_O(ct, &ct->j0, cen, &b, a0);
  return rc;
}

int twm_predict_chassis(twm_tilt_solver *sol, const twm_chassis_tilt *ct, double phi0,
                        double phi_dot0, double horizon, int nout, const twm_tilt_config *cfg_in,
                        twm_prediction *out)
{
  if (!sol || !ct || !ct->chassis || !out || !wheels_ok(ct) || !isfinite(phi0))
    return TWB_EINVAL;
  chassis_ctx cx = {.ct = ct, .sgn = 1.0};
  cheb_init(&cx);
  stance_frame f0;
  const stance_frame *f0c = &f0;
  double cen[4][3];
  int rc = TWB_OK;
  if (ct->bodies0 != NULL) /* at j0's angles: its wheel centres are twm_kin_wheel_centres' */
    memcpy(cen, ct->bodies0->wheel_centre, sizeof cen);
  else if (twm_kin_wheel_centres(ct->chassis, &ct->j0, cen) != TWB_OK)
    return TWB_EINVAL;
  rc = initial_plane(ct, (const double(*)[3])cen, cx.n0, &cx.sgn);
  rc = rc ? rc : stance_at(ct, cx.n0, (const double(*)[3])cen, &f0);
  if (rc != TWB_OK)
    return rc;
  cx.u[0] = cx.sgn;
  o_to_tilt(f0c, cx.u, phi0, cx.to_tilt);
  if ((rc = turn_baseline(ct, (const double(*)[3])cen, cx.a0)) != TWB_OK)
    return rc;
  twm_tilt_config cfg = twm_tilt_default_config();
  memcpy(cfg.axis, cx.u, sizeof cfg.axis);
  if (twb_norm(ct->g_eff_O) > 0.0) {
    double gw[3];
    twb_mtv(f0c->R, ct->g_eff_O, gw); /* untilted axis-frame coordinates ... */
    twb_rotate(cx.u, phi0, gw, cfg.gravity); /* ... of a ground-fixed vector */
  } else {
    cfg.gravity[2] = -ct->chassis->gravity;
  }
  motion_breaks(ct->chassis, &ct->j0, &cfg);
  cx.cfg = &cfg;
  cfg.coeffs = ct->exact_coeffs ? chassis_coeffs_exact : chassis_coeffs;
  cfg.user = &cx;
  twm_tilt_coeffs still;
  if (joints_still(&ct->j0)) { /* one rigid body: evaluate the coefficients once */
    if ((rc = chassis_coeffs_eval(0.0, &cx, &still)) != TWB_OK)
      return rc;
    cfg.coeffs = rigid_coeffs;
    cfg.user = &still;
  }
  return run_prediction(sol, &cfg, cfg_in, phi0, phi_dot0, horizon, nout, out);
}
