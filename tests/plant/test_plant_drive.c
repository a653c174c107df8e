/* test_plant_drive: the wheel drive, which acts in the tyre contacts (the
 * wheels have no bodies, docs/plant.md "Drive"). Three runs from data/:
 * driving level at 5 m/s the locked drive does not wind up (the tyre's slip
 * takes up the rolling radii's difference) and the wheels turn at v/r; a
 * torque from rest gives the speed of the closed form sum(T / r_loaded) t / m;
 * braked facing up a 45 deg slope the rear brakes hold at their torque limit
 * while the machine rolls back and their wheels roll with the ground. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plant_test.h"

/* Wind-up bound, N m per wheel: the tyre slip takes up the radii's
 * difference (a few mm in 656) at a slip stiffness of about 290 kN, under
 * 1 kN m; the rigid tyre reached 16 to 19 kN m. */
#define WINDUP_MAX 2000.0

typedef struct drive_watch {
  double t_from;            /* s, samples from here on are checked */
  double max_torque;        /* N m, max |drive_torque| */
  double max_spin_err;      /* rad/s, max |wheel_speed - v/r| (level run) */
  double min_rear_torque;   /* N m, min |drive_torque| of the rear wheels */
  double max_rear_spin;     /* rad/s, max rear wheel_speed (steep run) */
  double vel_end;           /* m/s, forward speed at the last checked sample */
  double torque_in;         /* N m, drive_torque of wheel 0 inside the torque action */
  double fn[4];             /* N, truth normal forces at the first sample */
  int n;
  twm_chassis c;
} drive_watch;

static void on_sample(void *user, const tiltwin_ChassisState *st, const tiltwin_PlantTruth *tr, const twp_vehicle *v)
{
  drive_watch *w = user;
  double t = twp_vehicle_time(v);
  if (st == NULL)
    return;
  if (w->n++ == 0) {
    w->c = *twp_vehicle_chassis(v);
    memcpy(w->fn, tr->normal_force, sizeof w->fn);
  }
  if (t < w->t_from)
    return;
  for (int k = 0; k < 4; k++) {
    w->max_torque = fmax(w->max_torque, fabs(st->drive_torque[k]));
    w->max_spin_err = fmax(w->max_spin_err, fabs(st->wheel_speed[k] - 5.0 / w->c.r));
  }
  w->min_rear_torque = fmin(w->min_rear_torque, fmin(fabs(st->drive_torque[2]), fabs(st->drive_torque[3])));
  w->max_rear_spin = fmax(w->max_rear_spin, fmax(st->wheel_speed[2], st->wheel_speed[3]));
  if (t <= 2.5)
    w->vel_end = st->vel[0];
  if (t > 1.0 && t < 2.0)
    w->torque_in = st->drive_torque[0];
}

static int run(const char *dir, const char *file, double t_from, drive_watch *w)
{
  char path[1024];
  twp_run_opts o;
  snprintf(path, sizeof path, "%s/%s", dir, file);
  memset(w, 0, sizeof *w);
  w->t_from = t_from;
  w->min_rear_torque = INFINITY;
  w->max_rear_spin = -INFINITY;
  o = plant_test_opts(path, on_sample, w);
  return plant_test_run(&o, NULL) != 0 || w->n == 0 ? 1 : 0;
}

static int level(const char *dir)
{
  drive_watch w;
  if (run(dir, "drive_level.json", 1.0, &w) != 0)
    return 0;
  printf("level, 5 m/s: max |drive torque| %.0f N m (bound %.0f); max |spin - v/r| %.2e rad/s; speed %.3f m/s\n",
         w.max_torque, WINDUP_MAX, w.max_spin_err, w.vel_end);
  /* the machine rolls on the loaded radius, a few per cent below r */
  return w.max_torque < WINDUP_MAX && w.max_spin_err < 1e-9 && w.vel_end > 4.6 && w.vel_end < 5.0;
}

/* Speed after 2 s of 5 kN m on every wheel from rest: each tyre pushes
 * T / (r - fn / kz) (its loaded radius at rest), the machine of mass
 * sum(fn) / g takes it all (no spin inertia, rolling resistance or slope).
 * Within 2 %: under acceleration the load moves rearward and the loaded
 * radii with it (measured 0.9 %). */
static int torque(const char *dir)
{
  drive_watch w;
  double f = 0.0, m = 0.0, want;
  if (run(dir, "drive_torque.json", 0.0, &w) != 0)
    return 0;
  for (int k = 0; k < 4; k++) {
    f += 5000.0 / (w.c.r - w.fn[k] / w.c.tyre_kz);
    m += w.fn[k] / w.c.gravity;
  }
  want = f / m * 2.0;
  printf("torque 4 x 5 kN m for 2 s: speed %.3f m/s, closed form %.3f m/s; drive torque reported %.1f N m\n",
         w.vel_end, want, w.torque_in);
  return fabs(w.vel_end - want) < 0.02 * want && fabs(w.torque_in - 5000.0) < 1e-6;
}

static int steep(const char *dir)
{
  drive_watch w;
  if (run(dir, "drive_steep_brake.json", 0.2, &w) != 0)
    return 0;
  printf("braked up 45 deg: rear drive torque min %.1f N m (limit %.0f); rear wheel spin max %.3f rad/s; "
         "speed %.3f m/s\n",
         w.min_rear_torque, w.c.drive_torque_max, w.max_rear_spin, w.vel_end);
  /* the rear brakes slip at their limit: the wheels roll back with the ground */
  return fabs(w.min_rear_torque - w.c.drive_torque_max) < 1e-3 * w.c.drive_torque_max && w.max_rear_spin < 0.0 &&
         w.vel_end < -0.1;
}

int main(int argc, char **argv)
{
  int ok = 1;
  if (argc != 2) {
    fprintf(stderr, "usage: %s DATA_DIR\n", argv[0]);
    return 2;
  }
  ok &= level(argv[1]);
  ok &= torque(argv[1]);
  ok &= steep(argv[1]);
  return ok ? 0 : 1;
}
