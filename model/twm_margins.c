/* twm_margins: per-edge and overall tip-over stability margins (static,
 * energy, normalised energy, force-angle, dynamic energy, SSF, LTR). */
#include "twm_margins.h"

#include <math.h>
#include <string.h>

#include "twb_math.h"
#include "twm_estimate.h"

twm_margin_input twm_margin_input_default(void)
{
  twm_margin_input in;
  memset(&in, 0, sizeof in);
  in.gravity = 9.81;
  return in;
}

static int input_ok(const twm_margin_input *in)
{
  if (!twb_finite3(in->accel) || !twb_finite3(in->force) || !twb_finite3(in->moment) ||
      !twb_finite3(in->vel) || !twb_finite3(in->omega) || !isfinite(in->mass) ||
      !isfinite(in->gravity))
    return 0;
  for (int i = 0; i < 3; i++)
    if (!twb_finite3(in->inertia[i]))
      return 0;
  for (int k = 0; k < TWM_NWHEELS; k++)
    if (in->has_wheel_loads && !isfinite(in->wheel_load[k]))
      return 0;
  return 1;
}

/* The work (J) to turn the CoM about edge e's tip axis into the plane
 * through the edge along up (N: the opposite of the constant load the
 * support carries, m g ez statically), unsigned, and in *ty, *tx the
 * arguments whose atan2 is that rotation (rad, negative when the CoM is
 * already past the plane). The CoM moves on a circle of radius |R| about the
 * edge, so only the part of up normal to the edge works: |up_n| (|R| - R .
 * unit(up_n)). *along: 1 for a load along the edge, which does not resist
 * turning about it (no work, tip angle 0). */
static double barrier_parts(const twm_edge *e, const double up[3], double *ty, double *tx, int *along)
{
  const double *u = e->tip_axis;
  double R[3], un[3], rz[3];
  for (int k = 0; k < 3; k++)
    R[k] = -e->l[k];
  twb_axpy(up, -twb_dot(u, up), u, un);
  double f = twb_norm(un);
  *along = !(f > 0.0);
  if (*along)
    return 0.0;
  twb_cross(R, un, rz);
  *ty = twb_dot(rz, u);
  *tx = twb_dot(R, un);
  return f * twb_norm(R) - twb_dot(R, un);
}

/* The work signed like the tip angle, the angle in *tip_angle. */
static double barrier(const twm_edge *e, const double up[3], double *tip_angle)
{
  double y = 0.0, x = 0.0;
  int along;
  double work = barrier_parts(e, up, &y, &x, &along);
  *tip_angle = along ? 0.0 : atan2(y, x);
  return *tip_angle >= 0.0 ? work : -work;
}

/* barrier's signed work alone (the angle's sign, not the angle). */
static double barrier_work(const twm_edge *e, const double up[3])
{
  double y = 0.0, x = 0.0;
  int along;
  double work = barrier_parts(e, up, &y, &x, &along);
  return along || twb_atan2_nonneg(y, x) ? work : -work;
}

/* Static margin, tip angle, (N)ESM and SSF of edge e for CoM x_c. */
static void energy_margins(const twm_edge *e, const double x_c[3], double m, double g,
                           twm_edge_margin *out)
{
  double d[3], up[3] = {0.0, 0.0, 1.0};
  twb_sub(x_c, e->p, d);
  out->static_margin = twb_dot(d, e->inward);
  out->nesm = barrier(e, up, &out->tip_angle);
  out->esm = m * g * out->nesm;
  out->ssf = tan(out->tip_angle);
}

/* Papadopoulos-Rey force angle of edge e for net force f_r and moment n_r. */
static void force_angle(const twm_edge *e, const double f_r[3], const double n_r[3],
                        twm_edge_margin *out)
{
  const double *a = e->axis;
  double ll = twb_norm(e->l), lh[3], f[3], n[3], lxn[3], fs[3];
  out->force_angle = 0.0;
  out->force_angle_measure = 0.0;
  if (!(ll > 0.0))
    return; /* CoM on the edge line: no lever, no margin */
  for (int k = 0; k < 3; k++)
    lh[k] = e->l[k] / ll;
  twb_axpy(f_r, -twb_dot(a, f_r), a, f);
  double na = twb_dot(a, n_r);
  for (int k = 0; k < 3; k++)
    n[k] = na * a[k];
  twb_cross(lh, n, lxn);
  twb_axpy(f, 1.0 / ll, lxn, fs);
  double fn = twb_norm(fs);
  if (!(fn > 0.0))
    return;
  double fh[3] = {fs[0] / fn, fs[1] / fn, fs[2] / fn}, lxf[3], dv[3];
  double c = fmax(-1.0, fmin(1.0, twb_dot(lh, fh)));
  twb_cross(e->l, fs, lxf);
  double sgn = twb_dot(lxf, e->tip_axis) >= 0.0 ? 1.0 : -1.0;
  out->force_angle = sgn * acos(c);
  double lf = twb_dot(e->l, fh);
  for (int k = 0; k < 3; k++)
    dv[k] = -e->l[k] + lf * fh[k]; /* d_i: edge to the force line */
  out->force_angle_measure = out->force_angle * twb_norm(dv) * fn;
}

/* Where the ground holds edge e: its centre of pressure, the loads of its
 * wheels that carry load (above the contact estimate's threshold: a thrown
 * machine often touches with one end only), or with neither loaded the
 * lower end, which lands first. */
static void edge_hold_point(const twm_edge *e, const twm_margin_input *in, double pt[3])
{
  if (in->has_wheel_loads && e->from >= 0 && e->from < TWM_NWHEELS && e->to >= 0 && e->to < TWM_NWHEELS) {
    double th = TWM_EST_LOAD_FRACTION * in->mass * in->gravity / 4.0;
    double a = in->wheel_load[e->from] > th ? in->wheel_load[e->from] : 0.0;
    double b = in->wheel_load[e->to] > th ? in->wheel_load[e->to] : 0.0;
    if (a + b > 0.0) {
      for (int i = 0; i < 3; i++)
        pt[i] = (a * e->p[i] + b * e->q[i]) / (a + b);
      return;
    }
  }
  memcpy(pt, e->p[2] <= e->q[2] ? e->p : e->q, 3 * sizeof pt[0]);
}

/* The CoM velocity whose moment about edge e is tilting momentum: all of it
 * where the tyres grip (a landing on the edge stops the edge, so the
 * momentum about it is kept and turns into tilt), less the edge's own
 * horizontal slide across itself where they make no lateral force (the
 * edge slides on through the landing: the machine translates, it does not
 * tilt). The slide is the body's velocity where the ground holds the edge
 * (edge_hold_point): under yaw an edge slides differently along its length. */
static void tilting_velocity(const twm_edge *e, const double x_c[3], const twm_margin_input *in, double v[3])
{
  const double z[3] = {0.0, 0.0, 1.0};
  double pt[3], rh[3], wr[3], ve[3], l[3];
  memcpy(v, in->vel, 3 * sizeof v[0]);
  twb_cross(z, e->tip_axis, l); /* horizontal, across the edge */
  double ln = twb_norm(l);
  if (!in->edge_slides || !(ln > 1e-9))
    return;
  edge_hold_point(e, in, pt);
  twb_sub(x_c, pt, rh);
  twb_cross(in->omega, rh, wr);
  twb_sub(in->vel, wr, ve);
  twb_axpy(v, -twb_dot(ve, l) / (ln * ln), l, v);
}

/* The dynamic energy margin of edge e: the work to tip over it against
 * the load the support carries now, f_r = m (g - a) + external force
 * (Ghasempoor and Sepehri's effective gravity), less the tilting energy
 * already heading there (momentum L about the edge, inertia I about it). */
static double dyn_energy(const twm_edge *e, const double f_r[3], double L, double I)
{
  double up[3] = {-f_r[0], -f_r[1], -f_r[2]};
  double w = barrier_work(e, up);
  if (L > 0.0 && I > 0.0)
    w -= L * L / (2.0 * I);
  return w;
}

/* Axis inertia, angular momentum about the edge, dynamic energy margin. */
static void dynamic_margin(const twm_edge *e, const double x_c[3], const twm_margin_input *in,
                           const double f_r[3], twm_edge_margin *out)
{
  const double *u = e->tip_axis;
  double r[3], uxr[3], Iu[3], Iw[3], rxv[3], v[3];
  twb_sub(x_c, e->p, r);
  twb_cross(u, r, uxr);
  twb_mv(in->inertia, u, Iu);
  out->axis_inertia = twb_dot(u, Iu) + in->mass * twb_dot(uxr, uxr);
  twb_mv(in->inertia, in->omega, Iw);
  tilting_velocity(e, x_c, in, v);
  twb_cross(r, v, rxv);
  out->axis_momentum = twb_dot(u, Iw) + in->mass * twb_dot(u, rxv);
  out->dyn_energy = dyn_energy(e, f_r, out->axis_momentum, out->axis_inertia);
}

static void overall(twm_margins *m)
{
  const twm_edge_margin *e = m->edge;
  m->critical_edge = 0;
  m->static_margin = e[0].static_margin;
  m->nesm = e[0].nesm;
  m->esm = e[0].esm;
  m->force_angle = e[0].force_angle;
  m->force_angle_measure = e[0].force_angle_measure;
  m->dyn_energy = e[0].dyn_energy;
  m->ssf = e[0].ssf;
  for (int i = 1; i < m->n; i++) {
    if (e[i].force_angle_measure < m->force_angle_measure) {
      m->force_angle_measure = e[i].force_angle_measure;
      m->critical_edge = i;
    }
    m->static_margin = fmin(m->static_margin, e[i].static_margin);
    m->nesm = fmin(m->nesm, e[i].nesm);
    m->esm = fmin(m->esm, e[i].esm);
    m->force_angle = fmin(m->force_angle, e[i].force_angle);
    m->dyn_energy = fmin(m->dyn_energy, e[i].dyn_energy);
    m->ssf = fmin(m->ssf, e[i].ssf);
  }
}

static double load_transfer(const twm_margin_input *in)
{
  if (!in->has_wheel_loads)
    return NAN;
  double left = in->wheel_load[TWM_FL] + in->wheel_load[TWM_RL];
  double right = in->wheel_load[TWM_FR] + in->wheel_load[TWM_RR];
  double sum = left + right;
  return sum > 0.0 ? (right - left) / sum : NAN;
}

/* Checks s and in and sets f_r, the net support force (N); returns 0 or the
 * error of twm_margins_compute. */
static int support_force(const twm_support *s, const twm_margin_input *in, double f_r[3])
{
  if (!s || !in || s->n < 3 || s->n > TWM_SUPPORT_MAX || !input_ok(in))
    return TWB_EINVAL;
  if (!(in->mass > 0.0) || !(in->gravity > 0.0))
    return TWB_EPHYS;
  for (int k = 0; k < 3; k++)
    f_r[k] = in->mass * ((k == 2 ? -in->gravity : 0.0) - in->accel[k]) + in->force[k];
  return twb_norm(f_r) > 0.0 ? TWB_OK : TWB_EPHYS;
}

/* Every edge's margins into out (full: all of them; else the dynamic
 * energy margin, axis inertia and momentum alone, those two from motion
 * when it is not NULL). */
static int margins_of(const twm_support *s, const twm_margin_input *in, int full, const twm_margins *motion,
                      twm_margins *out)
{
  double f_r[3];
  if (!s || !in || !out) /* here, not only in support_force: else GCC's link-time pass warns of a NULL s in the loop */
    return TWB_EINVAL;
  if (motion != NULL && (motion == out || motion->n != s->n))
    return TWB_EINVAL;
  int rc = support_force(s, in, f_r);
  if (rc != TWB_OK)
    return rc;
  memset(out, 0, sizeof *out);
  out->n = s->n;
  for (int i = 0; i < s->n; i++) {
    twm_edge_margin *o = &out->edge[i];
    if (full) {
      energy_margins(&s->edge[i], s->com, in->mass, in->gravity, o);
      force_angle(&s->edge[i], f_r, in->moment, o);
    }
    if (motion == NULL) {
      dynamic_margin(&s->edge[i], s->com, in, f_r, o);
      continue;
    }
    o->axis_inertia = motion->edge[i].axis_inertia;
    o->axis_momentum = motion->edge[i].axis_momentum;
    o->dyn_energy = dyn_energy(&s->edge[i], f_r, o->axis_momentum, o->axis_inertia);
  }
  if (full) {
    overall(out);
    out->ltr = load_transfer(in);
  }
  return TWB_OK;
}

int twm_margins_compute(const twm_support *s, const twm_margin_input *in, twm_margins *out)
{
  return margins_of(s, in, 1, NULL, out);
}

int twm_margins_dynamic(const twm_support *s, const twm_margin_input *in, const twm_margins *motion,
                        twm_margins *out)
{
  return margins_of(s, in, 0, motion, out);
}

/* The pair of contact indices of edge i, as a bit set. */
static int pair_code(const twm_support *s, int i)
{
  return (1 << s->edge[i].from) | (1 << s->edge[i].to);
}

int twm_margins_tip_edge(const twm_support *s, const twm_margins *m)
{
  int best = 0;
  for (int i = 1; i < m->n; i++) {
    double d = m->edge[i].dyn_energy - m->edge[best].dyn_energy;
    double tol = 1e-4 * fmax(1.0, fabs(m->edge[best].dyn_energy));
    if (d < -tol || (fabs(d) <= tol && pair_code(s, i) < pair_code(s, best)))
      best = i;
  }
  return best;
}

/* Index of the edge of s between contacts a and b, or -1. */
static int edge_between(const twm_support *s, int a, int b)
{
  for (int i = 0; i < s->n; i++)
    if ((s->edge[i].from == a && s->edge[i].to == b) || (s->edge[i].from == b && s->edge[i].to == a))
      return i;
  return -1;
}

int twm_margins_tip_axis(const twm_support *foot, const twm_margins *m, const int in_contact[TWM_NWHEELS],
                         int *on_pair)
{
  int pair[TWM_NWHEELS], np = 0, e;
  for (int k = 0; k < TWM_NWHEELS; k++)
    if (in_contact[k])
      pair[np++] = k;
  e = np == 2 ? edge_between(foot, pair[0], pair[1]) : -1;
  if (on_pair != NULL)
    *on_pair = e >= 0;
  return e >= 0 ? e : twm_margins_tip_edge(foot, m);
}
