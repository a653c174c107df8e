/* test_plant_steer_geometry: one steering convention, derived from geometry
 * in both the model and the plant. For gamma = -20, -10, +10, +20 deg the
 * model's kinematics (twm_kin, twm_mass) and the plant's ODE bodies after
 * settling at rest on level ground (idle_flat: no drive, brakes on) give
 * the turn centre (where the front and the rear axle line meet, in O's xy
 * plane), the front axle's turn radius R_f and the lateral CoM shift in O.
 * Checked: gamma > 0 turns right (centre on -y) and shifts the CoM toward
 * the centre, in both; the model's R_f is the closed form
 * (L_f cos gamma + L_r) / sin gamma and its CoM shift follows the rear
 * bodies turned about O's z axis;
 * the plant agrees with the model within the tolerances below. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "twb_math.h"
#include "twm_chassis.h"
#include "twm_kin.h"
#include "twm_mass.h"
#include "twp_ground.h"
#include "twp_ode.h"
#include "twp_scenario.h"
#include "twp_vehicle.h"

/* Settling time (s): the tyre bounce (about 20 rad/s, damped) has died out
 * well within it; the last SETTLE_CHECK_S must move no wheel by more than
 * SETTLE_TOL_M. */
#define SETTLE_S 1.5
#define SETTLE_CHECK_S 0.1
#define SETTLE_TOL_M 1e-5

/* Plant against model. Both build the same rigid bodies from the same file;
 * at rest the plant holds each joint with its servo motor against the
 * standing load, so what is left between them is the constraint solver's
 * joint error, bounded here by TOL_JOINT_RAD (measured: below 4e-7 rad on
 * the legs, 3e-8 rad on the articulation). The sizes' tolerances follow from
 * it through the closed forms: R_f moves by |dR_f/dgamma| = (L_f + L_r cos
 * gamma) / sin^2 gamma per radian of articulation and by about
 * L1 sin(theta0) / |sin gamma| per radian of each leg (L_f, L_r move); the
 * CoM's y by |S_r,x| / m per radian of articulation and by less than L1 per
 * radian of a leg (a rear leg's swing moves its CoM along the turned rear
 * frame's x). A sign error or a frame built at another angle is off by far
 * more. */
#define TOL_JOINT_RAD 1e-5

typedef struct turn {
  double gamma;       /* rad, the articulation the geometry was taken at */
  double theta[TWM_NWHEELS]; /* rad, the leg angles it was taken at */
  double centre[2];   /* m, turn centre in O's xy plane */
  double radius_f;    /* m, front axle midpoint to the centre, signed: > 0 for a right turn (centre on -y) */
  double com_y;       /* m, lateral CoM position in O */
} turn;

/* Where the line through a0, a1 meets the line through b0, b1, in the xy
 * plane. Returns 0, or -1 when they are parallel. */
static int meet(const double a0[3], const double a1[3], const double b0[3], const double b1[3], double p[2])
{
  double d[2] = {a1[0] - a0[0], a1[1] - a0[1]}, e[2] = {b1[0] - b0[0], b1[1] - b0[1]};
  double w[2] = {b0[0] - a0[0], b0[1] - a0[1]};
  double den = d[0] * e[1] - d[1] * e[0];
  if (fabs(den) < 1e-12)
    return -1;
  double s = (w[0] * e[1] - w[1] * e[0]) / den;
  p[0] = a0[0] + s * d[0];
  p[1] = a0[1] + s * d[1];
  return 0;
}

/* The turn of wheel centres c (O) with the CoM com (O) at joints j.
 * Returns 0 or -1 (axle lines parallel). */
static int turn_of(const double c[4][3], const double com[3], const twm_joints *j, turn *t)
{
  double mid[2] = {0.5 * (c[TWM_FL][0] + c[TWM_FR][0]), 0.5 * (c[TWM_FL][1] + c[TWM_FR][1])};
  t->gamma = j->gamma;
  memcpy(t->theta, j->theta, sizeof t->theta);
  t->com_y = com[1];
  if (meet(c[TWM_FL], c[TWM_FR], c[TWM_RL], c[TWM_RR], t->centre) != 0)
    return -1;
  double r = hypot(t->centre[0] - mid[0], t->centre[1] - mid[1]);
  t->radius_f = t->centre[1] < 0.0 ? r : -r;
  return 0;
}

static void stance(const twm_chassis *c, double gamma, twm_joints *j)
{
  memset(j, 0, sizeof *j);
  j->gamma = gamma;
  for (int k = 0; k < TWM_NWHEELS; k++)
    j->theta[k] = c->leg_angle0;
}

/* The model's turn at gamma (legs at leg_angle0). */
static int model_turn(const twm_chassis *c, double gamma, turn *t)
{
  twm_joints j;
  twm_bodyset b;
  double cen[4][3], com[3];
  stance(c, gamma, &j);
  if (twm_kin_wheel_centres(c, &j, cen) != TWB_OK || twm_mass_bodies(c, &j, &b) != TWB_OK)
    return -1;
  twm_mass_total(&b, NULL, com, NULL);
  return turn_of(TWB_CM33(cen), com, &j, t);
}

/* What the articulation moves: the first moment S_r (kg m, x and y in the
 * rear frame) of the bodies that turn with the rear frame (rear frame, rear
 * legs), the total mass m (kg) and the CoM's y (m) at gamma = 0. Turning
 * them by gamma about O's z axis moves the CoM's y to
 * y0 + (sin(gamma) S_r,x + (cos(gamma) - 1) S_r,y) / m. */
typedef struct rear_moment {
  double S[2]; /* kg m, S_r,x and S_r,y */
  double m;    /* kg */
  double y0;   /* m */
} rear_moment;

static int rear_moment_of(const twm_chassis *c, rear_moment *r)
{
  static const int rear[] = {TWM_BODY_REAR, TWM_BODY_LEG0 + TWM_RL, TWM_BODY_LEG0 + TWM_RR};
  twm_joints j;
  twm_bodyset b;
  double com[3];
  stance(c, 0.0, &j);
  if (twm_mass_bodies(c, &j, &b) != TWB_OK)
    return -1;
  twm_mass_total(&b, &r->m, com, NULL);
  r->y0 = com[1];
  r->S[0] = r->S[1] = 0.0;
  for (size_t i = 0; i < sizeof rear / sizeof rear[0]; i++)
    for (int a = 0; a < 2; a++)
      r->S[a] += b.body[rear[i]].mass * b.body[rear[i]].com[a];
  return 0;
}

/* Steps v by n steps; 0, or -1 when it fails or tips. */
static int step_n(twp_vehicle *v, long n)
{
  for (long i = 0; i < n; i++)
    if (twp_vehicle_step(v) != 0)
      return -1;
  return 0;
}

/* Largest wheel-centre move (m) between a and b. */
static double max_move(const double a[4][3], const double b[4][3])
{
  double d = 0.0;
  for (int k = 0; k < 4; k++)
    d = fmax(d, hypot(hypot(a[k][0] - b[k][0], a[k][1] - b[k][1]), a[k][2] - b[k][2]));
  return d;
}

/* The plant's turn: scenario s built at articulation gamma, settled. The
 * geometry is taken at the plant's own gamma (reported in t->gamma). */
static int plant_turn(const twm_chassis *c, twp_scenario *s, const twp_ground *g, double gamma, turn *t)
{
  twp_vehicle *v = NULL;
  twm_joints j;
  double cen[4][3], before[4][3], com[3], moved;
  char err[256];
  int rc = -1;
  s->gamma = gamma;
  if (twp_vehicle_create(c, s, g, 1, &v, err, sizeof err) != 0) {
    fprintf(stderr, "gamma %.0f deg: %s\n", gamma * TWB_DEG_PER_RAD, err);
    return -1;
  }
  if (step_n(v, lround((SETTLE_S - SETTLE_CHECK_S) / s->step)) != 0)
    goto out;
  twp_vehicle_wheel_centres_O(v, before);
  if (step_n(v, lround(SETTLE_CHECK_S / s->step)) != 0)
    goto out;
  twp_vehicle_wheel_centres_O(v, cen);
  twp_vehicle_com_O(v, com);
  twp_vehicle_joints(v, &j);
  moved = max_move(TWB_CM33(before), TWB_CM33(cen));
  if (moved > SETTLE_TOL_M) {
    fprintf(stderr, "gamma %.0f deg: not settled (a wheel moved %.2g m in the last %.1f s)\n",
            gamma * TWB_DEG_PER_RAD, moved, SETTLE_CHECK_S);
    goto out;
  }
  rc = turn_of(TWB_CM33(cen), com, &j, t);
out:
  twp_vehicle_destroy(v);
  return rc;
}

/* Largest |theta_k - leg_angle0| (rad) of t's legs. */
static double leg_error(const twm_chassis *c, const turn *t)
{
  double e = 0.0;
  for (int k = 0; k < TWM_NWHEELS; k++)
    e = fmax(e, fabs(t->theta[k] - c->leg_angle0));
  return e;
}

/* Signs, the model's closed forms, plant against model at one gamma. */
static int check(const twm_chassis *c, const rear_moment *rm, const turn *mt, const turn *pt)
{
  double g = mt->gamma, lf = c->b1 + c->L1 * cos(c->leg_angle0), lr = c->b2 + c->L1 * cos(c->leg_angle0);
  double r_closed = (lf * cos(g) + lr) / sin(g);
  double y_closed = rm->y0 + (sin(g) * rm->S[0] + (cos(g) - 1.0) * rm->S[1]) / rm->m;
  int ok = 1, right = g > 0.0;
  printf("gamma %+5.1f deg: centre y %+8.3f m (plant %+8.3f); R_f %+8.3f m (closed form %+8.3f, plant %+.2e m off); "
         "CoM y %+.4f m (closed form %+.4f, plant %+.2e m off); plant joints off: gamma %.1e, legs %.1e rad\n",
         g * TWB_DEG_PER_RAD, mt->centre[1], pt->centre[1], mt->radius_f, r_closed, pt->radius_f - mt->radius_f,
         mt->com_y, y_closed, pt->com_y - mt->com_y, fabs(pt->gamma - g), leg_error(c, pt));
  /* gamma > 0 steers right: the centre on -y, the CoM toward it; the mirror for gamma < 0 */
  ok &= (mt->centre[1] < 0.0) == right && (pt->centre[1] < 0.0) == right;
  ok &= (mt->radius_f > 0.0) == right && (pt->radius_f > 0.0) == right;
  ok &= (mt->com_y < rm->y0) == right && (pt->com_y < rm->y0) == right;
  /* the centre lies on the front axle line, R_f and the CoM shift have their closed forms */
  ok &= fabs(mt->centre[0] - lf) < 1e-9 && fabs(mt->radius_f - r_closed) < 1e-9 * fabs(r_closed);
  ok &= fabs(mt->com_y - y_closed) < 1e-9;
  /* the plant: the same geometry within what its joints' hold error allows */
  double tol_r = ((lf + lr * cos(g)) / (sin(g) * sin(g)) + 2.0 * c->L1 * sin(c->leg_angle0) / fabs(sin(g)));
  ok &= fabs(pt->gamma - g) < TOL_JOINT_RAD && leg_error(c, pt) < TOL_JOINT_RAD;
  ok &= fabs(pt->radius_f - mt->radius_f) < tol_r * TOL_JOINT_RAD;
  ok &= fabs(pt->com_y - mt->com_y) < (fabs(rm->S[0]) / rm->m + c->L1) * TOL_JOINT_RAD;
  return ok;
}

int main(int argc, char **argv)
{
  static const double gammas_deg[] = {-20.0, -10.0, 10.0, 20.0};
  static twp_scenario s;
  twm_chassis c;
  twp_ground *g = NULL;
  rear_moment rm;
  char err[256];
  int ok = 1;
  if (argc != 2) {
    fprintf(stderr, "usage: %s idle_flat.json\n", argv[0]);
    return 2;
  }
  if (twp_scenario_load(argv[1], NULL, &s, err, sizeof err) != 0 ||
      twm_chassis_load(s.chassis, &c, err, sizeof err) != 0) {
    fprintf(stderr, "%s\n", err);
    return 2;
  }
  if (rear_moment_of(&c, &rm) != 0 || twp_ode_init() != 0)
    return 1;
  if (twp_ground_create(&s.ground, &g, err, sizeof err) != 0) {
    fprintf(stderr, "%s\n", err);
    twp_ode_close();
    return 1;
  }
  for (size_t i = 0; i < sizeof gammas_deg / sizeof gammas_deg[0]; i++) {
    turn mt, pt;
    double gamma = gammas_deg[i] * TWB_RAD_PER_DEG;
    if (model_turn(&c, gamma, &mt) != 0 || plant_turn(&c, &s, g, gamma, &pt) != 0) {
      fprintf(stderr, "gamma %.0f deg: no geometry (see above, or the axle lines are parallel)\n", gammas_deg[i]);
      ok = 0;
      continue;
    }
    ok &= check(&c, &rm, &mt, &pt);
  }
  twp_ground_destroy(g);
  twp_ode_close();
  return ok ? 0 : 1;
}
