/* twm_estimate: contacts and wheel loads of the four wheels from joint
 * angles, IMU gravity direction and leg cylinder forces (no ground map). */
#include "twm_estimate.h"

#include <math.h>
#include <string.h>

#include "twm_kin.h"
#include "twm_mass.h"
#include "twb_math.h"

/* Below this horizontal lever (as a fraction of L1) the wheel is nearly
 * under its pivot and the cylinder force says nothing about the load. */
#define EST_MIN_LEVER_FRACTION 1e-3
/* cos(45 deg): a fitted ground normal further than this from vertical is
 * not believed (the wheel centres do not describe the ground then). */
#define EST_MIN_NORMAL_COS 0.70710678118654752
/* m: four loaded wheel centres this close to one plane (the distance
 * between the diagonals FL-RR and FR-RL) show the ground by themselves, so
 * their plane is taken even when it turned more than the above (the machine
 * stands on new ground); about the spread of the tyres' static deflections
 * (a 60 kN wheel load on 1.9e6 N/m is 3 cm). */
#define EST_COPLANAR_TOL 0.05

/* Per-wheel geometry the balance needs, all in O. */
typedef struct est_leg {
  double centre[3]; /* m, wheel centre */
  double pivot[3];  /* m, pivot, current */
  double axis[3];   /* 1, swing axis (+theta direction), current */
  double com[3];    /* m, CoM of arm + wheel */
  double mass;      /* kg, arm + wheel */
  double I_axis;    /* kg m^2, arm + wheel about the swing axis */
  double I_com[3][3]; /* kg m^2, arm + wheel about its CoM, O axes */
  double theta_dot; /* rad/s, swing rate */
  double held;      /* N m, about the swing axis: the cylinder's torque and the leg's weight under
                       the effective gravity at its CoM (the same for any ground normal) */
  double turn;      /* N m, about the swing axis: frame_turn_moment */
} est_leg;

int twm_estimate_frame(const double gravity_O[3], double R[3][3])
{
  if (!gravity_O || !R)
    return TWB_EINVAL;
  double gn = twb_norm(gravity_O);
  if (!(gn > 0.0) || !isfinite(gn))
    return TWB_EINVAL;
  double z[3] = {-gravity_O[0] / gn, -gravity_O[1] / gn, -gravity_O[2] / gn};
  double x[3] = {1.0, 0.0, 0.0}, y[3];
  if (fabs(z[0]) > 0.99) { /* O's x axis (nearly) vertical: keep O's y axis horizontal instead */
    double yo[3] = {0.0, 1.0, 0.0};
    twb_axpy(yo, -z[1], z, y);
    twb_cross(y, z, x);
  } else {
    twb_axpy(x, -z[0], z, x);
  }
  double xn = twb_norm(x);
  for (int i = 0; i < 3; i++)
    x[i] /= xn;
  twb_cross(z, x, y);
  for (int i = 0; i < 3; i++) {
    R[0][i] = x[i];
    R[1][i] = y[i];
    R[2][i] = z[i];
  }
  return TWB_OK;
}

/* Moment of inertia of body b about the line through p along unit u:
 * u^T I u + m |u x (x - p)|^2. */
static double axis_inertia(const twm_body_state *b, const double p[3], const double u[3])
{
  double r[3], ur[3], Iu[3];
  twb_axpy(b->com, -1.0, p, r);
  twb_cross(u, r, ur);
  twb_mv(TWB_CM33(b->inertia), u, Iu);
  return twb_dot(u, Iu) + b->mass * twb_dot(ur, ur);
}

/* The legs' pivots, axes, wheel centres and mass properties at joints j;
 * b: the bodies at j (twm_mass_bodies). */
static int gather_legs(const twm_chassis *c, const twm_joints *j, const twm_bodyset *bs, est_leg leg[4],
                       double *mass)
{
  const twm_body_state *b = bs->body;
  double Tframe[2][4][4]; /* the front frame's pose (the identity) and the rear frame's */
  twm_mass_total(bs, mass, NULL, NULL);
  twm_kin_rear_transform(0.0, Tframe[0]);
  twm_kin_rear_transform(j->gamma, Tframe[1]);
  for (int k = 0; k < TWM_NWHEELS; k++) {
    double P[3], w[3];
    const double(*T)[4] = TWM_CT44(Tframe[k >= TWM_RL]);
    twm_kin_pivot0(c, k, P, w);
    twm_T_apply(T, P, leg[k].pivot);
    for (int i = 0; i < 3; i++)
      leg[k].axis[i] = T[i][0] * w[0] + T[i][1] * w[1] + T[i][2] * w[2];
    memcpy(leg[k].centre, bs->wheel_centre[k], sizeof leg[k].centre); /* twm_mass_bodies made them at j */
    memcpy(leg[k].com, b[TWM_BODY_LEG0 + k].com, sizeof leg[k].com);
    leg[k].mass = b[TWM_BODY_LEG0 + k].mass;
    leg[k].I_axis = axis_inertia(&b[TWM_BODY_LEG0 + k], leg[k].pivot, leg[k].axis);
    memcpy(leg[k].I_com, b[TWM_BODY_LEG0 + k].inertia, sizeof leg[k].I_com);
    leg[k].theta_dot = j->theta_dot[k];
  }
  return TWB_OK;
}

/* Lever h of a force along unit dir at point x about the leg's swing axis:
 * its moment about the axis is |F| h, h = ((x - pivot) x dir) . axis. */
static double lever(const est_leg *L, const double x[3], const double dir[3])
{
  double d[3], m[3];
  twb_axpy(x, -1.0, L->pivot, d);
  twb_cross(d, dir, m);
  return twb_dot(m, L->axis);
}

/* Moment about the leg's swing axis of the traction force tau / r that a
 * drive torque tau sets up at the contact p, along the rolling direction:
 * the ground tangent normal to the swing axis, forward (+x in O: the rear
 * frame turns less than 90 deg), for a wheel turning forward. */
static double traction_moment(const twm_chassis *c, const est_leg *L, const double p[3], const double n[3],
                              double tau)
{
  double d[3], rp[3], m[3];
  twb_cross(L->axis, n, d);
  double dn = twb_norm(d);
  if (!(dn > 0.0) || tau == 0.0)
    return 0.0;
  if (d[0] < 0.0) /* swing axes of mirrored legs point either way; forward is +x */
    dn = -dn;
  for (int i = 0; i < 3; i++)
    d[i] *= tau / (c->r * dn);
  twb_axpy(p, -1.0, L->pivot, rp);
  twb_cross(rp, d, m);
  return twb_dot(m, L->axis);
}

/* The effective gravity (m/s^2, O axes) at point x of the front frame (m, in
 * O): g_eff, the frame's at the IMU (O), less the acceleration of x relative
 * to O in the rotating frame, omega_dot x x + omega x (omega x x). The rear
 * frame turns with it but for the articulation's rate, which is left out. */
static void frame_load_at(const twm_est_sensors *in, const double g_eff[3], const double x[3], double out[3])
{
  double a[3], wx[3], wwx[3];
  twb_cross(in->omega_dot_O, x, a);
  twb_cross(in->omega_O, x, wx);
  twb_cross(in->omega_O, wx, wwx);
  for (int i = 0; i < 3; i++)
    out[i] = g_eff[i] - a[i] - wwx[i];
}

/* The moment about the swing axis (N m, +theta sense) that the leg's
 * turning with the frame asks of it and the frame's reference leaves out
 * (frame_load_at moves only its CoM; I_axis theta_ddot is the swing
 * itself): the leg turns at w_b = omega + theta_dot w, so its Euler
 * equation about the CoM needs I (omega_dot + omega x theta_dot w) +
 * w_b x I w_b, and its CoM, moving at v = theta_dot w x r in the frame,
 * the Coriolis acceleration 2 omega x v. Returned as the reaction,
 * minus these, along w. A strike's pitch acceleration of 10 rad/s^2 on the
 * default leg (210 kg m^2 about the axis) is 2.1 kN m: 2.5 kN of load on
 * a wheel in the air. */
static double frame_turn_moment(const est_leg *L, const twm_est_sensors *in)
{
  double wb[3], sw[3], ws[3], alpha[3], Ia[3], Iwb[3], gyro[3], r[3], v[3], cor[3], rc[3];
  for (int i = 0; i < 3; i++) {
    sw[i] = L->theta_dot * L->axis[i];
    wb[i] = in->omega_O[i] + sw[i];
  }
  twb_cross(in->omega_O, sw, ws);
  for (int i = 0; i < 3; i++)
    alpha[i] = in->omega_dot_O[i] + ws[i];
  twb_mv(TWB_CM33(L->I_com), alpha, Ia);
  twb_mv(TWB_CM33(L->I_com), wb, Iwb);
  twb_cross(wb, Iwb, gyro);
  twb_axpy(L->com, -1.0, L->pivot, r);
  twb_cross(sw, r, v);
  twb_cross(in->omega_O, v, cor);
  twb_cross(r, cor, rc);
  return -twb_dot(L->axis, Ia) - twb_dot(L->axis, gyro) - 2.0 * L->mass * twb_dot(L->axis, rc);
}

/* Loads for ground normal n (unit, up, in O): contact p = c - r n; balance
 * about the pivot of leg and wheel together, in the frame's accelerating
 * reference: F lever_cyl + m_leg (g - a) . h_com + M_traction + M_turn -
 * N h_contact = I_axis theta_ddot (the drive motor's torque is internal to
 * leg and wheel; the traction it causes is not). N acts along n: the ground's
 * side force lies along the swing axis and turns nothing about it, so the
 * balance gives the normal force itself, the load a tyre deflects under
 * (taken along gravity, it read 1 / cos(slope) too high on a slope). */
static int loads_for_normal(const twm_chassis *c, const est_leg leg[4], const double n[3],
                            const twm_est_sensors *in, double p[4][3], double N[4])
{
  const double down_n[3] = {-n[0], -n[1], -n[2]};
  for (int k = 0; k < TWM_NWHEELS; k++) {
    twb_axpy(leg[k].centre, -c->r, n, p[k]);
    double h = lever(&leg[k], p[k], down_n);
    if (!(fabs(h) > EST_MIN_LEVER_FRACTION * c->L1))
      return TWB_EGEOM;
    double mt = traction_moment(c, &leg[k], p[k], n, in->drive_torque[k]);
    N[k] = (leg[k].held + mt + leg[k].turn - leg[k].I_axis * in->theta_ddot[k]) / h;
  }
  return TWB_OK;
}

/* The moments on each leg that no ground normal changes (held, turn). */
static void leg_moments(const twm_chassis *c, const double g_eff[3], const twm_est_sensors *in, est_leg leg[4])
{
  for (int k = 0; k < TWM_NWHEELS; k++) {
    double g_leg[3];
    frame_load_at(in, g_eff, leg[k].com, g_leg);
    leg[k].held = in->cyl_force[k] * c->leg_cyl_lever + leg[k].mass * lever(&leg[k], leg[k].com, g_leg);
    leg[k].turn = frame_turn_moment(&leg[k], in);
  }
}

/* The hint (the ground last seen, any length; zero: none) as a unit normal
 * in h. Returns 1, or 0 when there is none or it is steeper than 45 deg. */
static int unit_hint(const double hint[3], const double ghat[3], double h[3])
{
  double hn = twb_norm(hint);
  if (!(hn > 0.0) || -twb_dot(hint, ghat) < EST_MIN_NORMAL_COS * hn)
    return 0;
  for (int i = 0; i < 3; i++)
    h[i] = hint[i] / hn;
  return 1;
}

int twm_estimate_wheel_plane(const double p[4][3], const int loaded[4], const double down[3], double t[3],
                             double *twist)
{
  int idx[4], m = 0;
  double u[3], v[3], d[3];
  for (int k = 0; k < TWM_NWHEELS; k++)
    if (loaded[k])
      idx[m++] = k;
  if (m < 3)
    return 0;
  if (m == 4) {
    twb_axpy(p[TWM_RR], -1.0, p[TWM_FL], u);
    twb_axpy(p[TWM_RL], -1.0, p[TWM_FR], v);
  } else {
    twb_axpy(p[idx[1]], -1.0, p[idx[0]], u);
    twb_axpy(p[idx[2]], -1.0, p[idx[0]], v);
  }
  twb_cross(u, v, t);
  double len = twb_norm(t);
  if (!(len > 0.0) || !isfinite(len))
    return 0;
  double s = twb_dot(t, down) < 0.0 ? 1.0 / len : -1.0 / len;
  for (int i = 0; i < 3; i++)
    t[i] *= s;
  twb_axpy(p[TWM_FR], -1.0, p[TWM_FL], d);
  *twist = m == 4 ? fabs(twb_dot(d, t)) : 0.0;
  return m;
}

/* The ground normal n (unit, up, in O): the plane through the loaded wheel
 * centres when three or four are loaded, it is within 45 deg of vertical,
 * and it turned at most max_turn (rad; <= 0: any) from the hint or four
 * coplanar centres show it; else the hint; else -ghat (level ground). A
 * plane that turns faster than ground can under a moving machine means a
 * wheel taken for loaded is in the air (the static leg balance lags a wheel
 * leaving the ground while the chassis rolls fast), and the plane through
 * its centre is not the ground. */
static void fit_normal(const est_leg leg[4], const int loaded[4], const double ghat[3],
                       const double hint[3], double max_turn, int doubt_coplanar, double n[3])
{
  double t[3], h[3], twist, centres[4][3];
  int have_hint = unit_hint(hint, ghat, h), m;
  for (int i = 0; i < 3; i++)
    n[i] = have_hint ? h[i] : -ghat[i];
  for (int k = 0; k < TWM_NWHEELS; k++)
    memcpy(centres[k], leg[k].centre, sizeof centres[k]);
  m = twm_estimate_wheel_plane(TWB_CM33(centres), loaded, ghat, t, &twist);
  if (m == 0 || -twb_dot(t, ghat) < EST_MIN_NORMAL_COS)
    return;
  if (have_hint && max_turn > 0.0 && twb_dot(t, h) < cos(fmin(max_turn, M_PI)) &&
      !(m == 4 && !doubt_coplanar && twist <= EST_COPLANAR_TOL))
    return;
  memcpy(n, t, sizeof t);
}

static int inputs_ok(const twm_chassis *c, const twm_joints *j, const twm_est_sensors *in, double p[4][3],
                     int in_contact[4], double load[4])
{
  if (!c || !j || !in || !p || !in_contact || !load || !twb_finite3(in->f_O))
    return 0;
  if (!twb_finite3(in->omega_O) || !twb_finite3(in->omega_dot_O))
    return 0;
  for (int k = 0; k < TWM_NWHEELS; k++)
    if (!isfinite(in->cyl_force[k]) || !isfinite(in->drive_torque[k]) || !isfinite(in->theta_ddot[k]))
      return 0;
  return 1;
}

int twm_estimate_contacts(const twm_chassis *c, const twm_joints *j, const twm_est_sensors *in,
                          double p_Gl[4][3], int in_contact[4], double wheel_load[4], double normal_O[3])
{
  twm_bodyset b;
  if (!inputs_ok(c, j, in, p_Gl, in_contact, wheel_load))
    return TWB_EINVAL;
  int rc = twm_mass_bodies(c, j, &b);
  if (rc != TWB_OK)
    return rc;
  return twm_estimate_contacts_at(c, j, &b, in, p_Gl, in_contact, wheel_load, normal_O);
}

int twm_estimate_contacts_at(const twm_chassis *c, const twm_joints *j, const twm_bodyset *bodies,
                             const twm_est_sensors *in, double p_Gl[4][3], int in_contact[4], double wheel_load[4],
                             double normal_O[3])
{
  double R[3][3], ghat[3], g_eff[3], n[3], mass, p[4][3];
  est_leg leg[4];
  if (!bodies || !inputs_ok(c, j, in, p_Gl, in_contact, wheel_load))
    return TWB_EINVAL;
  int rc = twm_estimate_frame(in->down_O, R);
  if (rc == TWB_OK)
    rc = gather_legs(c, j, bodies, leg, &mass);
  if (rc != TWB_OK)
    return rc;
  for (int i = 0; i < 3; i++) /* third row of R is up: ghat = -R[2] */
    ghat[i] = -R[2][i];
  for (int i = 0; i < 3; i++) {
    n[i] = -ghat[i];
    /* the weight the legs feel relative to the frame: g - a = -f */
    g_eff[i] = in->have_f ? -in->f_O[i] : c->gravity * ghat[i];
  }
  double threshold = TWM_EST_LOAD_FRACTION * mass * c->gravity / 4.0;
  leg_moments(c, g_eff, in, leg);
  for (int pass = 0; pass < 2; pass++) { /* pass 0: vertical normal; pass 1: fitted */
    if ((rc = loads_for_normal(c, leg, n, in, p, wheel_load)) != TWB_OK)
      return rc;
    for (int k = 0; k < TWM_NWHEELS; k++)
      in_contact[k] = wheel_load[k] > threshold;
    if (pass == 0)
      fit_normal(leg, in_contact, ghat, in->ground_hint_O, in->max_ground_turn, in->doubt_coplanar, n);
  }
  for (int k = 0; k < TWM_NWHEELS; k++)
    twb_mv(TWB_CM33(R), p[k], p_Gl[k]);
  if (normal_O != NULL)
    memcpy(normal_O, n, sizeof n);
  return TWB_OK;
}
