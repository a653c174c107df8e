/* test_plant_tyre: the tyre modes and the plant's episode events. The
 * Fiala lateral force against its closed form (the function, and each
 * tyre's force at its slip on a side slope); zero cornering stiffness gives
 * no lateral force (the machine slides down a side slope at g sin); the rim
 * bottoms where a rock presses the tyre to its section height and not on
 * flat driving; relief and hard-stop events where a closed form says
 * when. Prints the paper run's peaks in the stick and the ADAMS (fiala,
 * C_alpha = 0) modes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "plant_test.h"
#include "twb_math.h"
#include "twm_chassis.h"
#include "twp_tyre.h"

#define MAX_LINE 8192
#define MAX_EVENTS 256

static int fails;

static void check(int ok, const char *what)
{
  printf("%s %s\n", ok ? "ok  " : "FAIL", what);
  fails += !ok;
}

/* ------------------------------------------------------------ closed form */

/* The Fiala lateral force written out as its polynomial (Pacejka, Tyre and
 * Vehicle Dynamics, the brush model with a parabolic pressure), N. */
static double fiala_poly(double c, double mu, double fz, double t)
{
  double ts = 3.0 * mu * fz / c;
  if (fabs(t) >= ts)
    return -copysign(mu * fz, t);
  return -(c * t - c * c * t * fabs(t) / (3.0 * mu * fz) + c * c * c * t * t * t / (27.0 * mu * mu * fz * fz));
}

static void test_closed_form(void)
{
  const double c = 2.93e5, mu = 0.7, fz = 4.4e4, slips[] = {0.005, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0};
  double worst = 0.0, sl = 3.0 * mu * fz / c;
  for (size_t i = 0; i < sizeof slips / sizeof slips[0]; i++)
    for (int s = -1; s <= 1; s += 2) {
      double t = s * slips[i], f = twp_tyre_fiala_lateral(c, mu, fz, t), g = fiala_poly(c, mu, fz, t);
      worst = fmax(worst, fabs(f - g) / fabs(g));
      printf("     tan(alpha) %+6.3f: F %+10.1f N, closed form %+10.1f N\n", t, f, g);
    }
  check(worst < 1e-12, "Fiala force equals its closed form at 14 slips (both signs)");
  /* slope c at zero slip, bounded on both sides; full sliding at 3 mu fz / c */
  check(fabs(twp_tyre_fiala_lateral(c, mu, fz, 1e-6) + c * 1e-6) < 1e-4 * c * 1e-6, "slope -C_alpha at zero slip");
  check(fabs(twp_tyre_fiala_lateral(c, mu, fz, sl) + mu * fz) < 1e-9 * mu * fz &&
            fabs(twp_tyre_fiala_lateral(c, mu, fz, 0.9 * sl)) < mu * fz,
        "saturates at mu Fz exactly at tan(alpha) = 3 mu Fz / C_alpha, not before");
  check(twp_tyre_fiala_lateral(0.0, mu, fz, 0.3) == 0.0 && twp_tyre_fiala_secant(0.0, mu, fz, 0.3) == 0.0,
        "C_alpha = 0: no lateral force at any slip");
  check(fabs(twp_tyre_fiala_secant(c, mu, fz, 0.05) * 0.05 - fabs(fiala_poly(c, mu, fz, 0.05))) < 1e-6,
        "the secant times the slip is the force");
}

/* ------------------------------------------------------------ runs */

typedef struct stats {
  double min_tilt, max_tilt;   /* rad */
  double max_fz[4], max_fy[4]; /* N, |fy| */
  double max_defl[4];          /* m */
  double ratio_fy;             /* largest |fy| / fz over loaded tyres */
  double c_alpha, mu;          /* the Fiala check's parameters (c_alpha 0: no check) */
  double t_check;              /* s, check from here on */
  double fiala_err;            /* 1, largest |fy - F(tan alpha)| / max(|F|, 1 kN) */
  double sum_fy, n_sum;        /* lateral force sum, accumulated, and its samples */
  double mean_slip, n_slip;
  double com_y[3];             /* m, CoM y at 0.5, 1.0, 1.5 s */
} stats;

static void on_sample(void *user, const tiltwin_ChassisState *st, const tiltwin_PlantTruth *tr, const twp_vehicle *v)
{
  stats *s = user;
  double t = 1e-9 * (double)tr->t_ns, sum = 0.0;
  (void)st;
  s->min_tilt = fmin(s->min_tilt, tr->tilt_angle);
  s->max_tilt = fmax(s->max_tilt, tr->tilt_angle);
  for (int k = 0; k < 4; k++) {
    twp_tyre_state ts;
    twp_vehicle_tyre(v, k, &ts);
    s->max_fz[k] = fmax(s->max_fz[k], ts.fz);
    s->max_fy[k] = fmax(s->max_fy[k], fabs(ts.fy));
    s->max_defl[k] = fmax(s->max_defl[k], ts.deflection);
    if (ts.fz > 1e3)
      s->ratio_fy = fmax(s->ratio_fy, fabs(ts.fy) / ts.fz);
    sum += ts.fy;
    if (s->c_alpha > 0.0 && t >= s->t_check) {
      double f = twp_tyre_fiala_lateral(s->c_alpha, s->mu, ts.fz, ts.tan_alpha);
      s->fiala_err = fmax(s->fiala_err, fabs(ts.fy - f) / fmax(fabs(f), 1e3));
      s->mean_slip += fabs(ts.tan_alpha);
      s->n_slip++;
    }
  }
  if (t >= s->t_check) {
    s->sum_fy += sum;
    s->n_sum++;
  }
  for (int i = 0; i < 3; i++)
    if (fabs(t - 0.5 * (i + 1)) < 1e-6)
      s->com_y[i] = tr->com[1];
}

typedef struct event {
  char name[32];
  int start, wheel;
  double t, peak;
} event;

typedef struct run {
  stats s;
  event ev[MAX_EVENTS];
  int n_ev;
  double mass;   /* kg */
} run;

static void read_events(const char *log, run *r)
{
  FILE *f = fopen(log, "r");
  char line[MAX_LINE];
  r->n_ev = 0;
  while (f != NULL && fgets(line, sizeof line, f) != NULL && r->n_ev < MAX_EVENTS) {
    cJSON *o = cJSON_Parse(line);
    const cJSON *ph = cJSON_GetObjectItemCaseSensitive(o, "phase"), *w = cJSON_GetObjectItemCaseSensitive(o, "wheel");
    const cJSON *p = cJSON_GetObjectItemCaseSensitive(o, "peak");
    if (cJSON_IsString(ph)) {
      event *e = &r->ev[r->n_ev++];
      snprintf(e->name, sizeof e->name, "%s", cJSON_GetObjectItemCaseSensitive(o, "event")->valuestring);
      e->start = strcmp(ph->valuestring, "start") == 0;
      e->wheel = cJSON_IsNumber(w) ? (int)w->valuedouble : -1;
      e->t = 1e-9 * cJSON_GetObjectItemCaseSensitive(o, "t_ns")->valuedouble;
      e->peak = cJSON_IsNumber(p) ? p->valuedouble : NAN;
    }
    cJSON_Delete(o);
  }
  if (f != NULL)
    fclose(f);
}

/* Runs scenario dir/file with the Fiala check at c_alpha (0: none) from
 * t_check (s); its log in out/. Returns 0 or -1. */
static int run_one(const char *dir, const char *file, const char *out, double c_alpha, double t_check, run *r)
{
  char path[1024], log[1024];
  twp_run_opts o;
  twm_chassis c;
  char err[256];
  snprintf(path, sizeof path, "%s/%s", dir, file);
  snprintf(log, sizeof log, "%s/tyre_%s.jsonl", out, file);
  memset(r, 0, sizeof *r);
  r->s.min_tilt = INFINITY;
  r->s.max_tilt = -INFINITY;
  r->s.c_alpha = c_alpha;
  r->s.t_check = t_check;
  if (twm_chassis_load(PROJECT_CHASSIS, &c, err, sizeof err) != 0) {
    fprintf(stderr, "%s\n", err);
    return -1;
  }
  r->s.mu = c.tyre_mu;
  r->mass = c.front.mass + c.rear.mass + 4.0 * (c.leg.mass + c.wheel.mass);
  o = plant_test_opts(path, on_sample, &r->s);
  o.log_path = log;
  if (plant_test_run(&o, NULL) != 0)
    return -1;
  read_events(log, r);
  return 0;
}

/* The first event of name (start or end) of wheel (-2: any), or NULL. */
static const event *find(const run *r, const char *name, int start, int wheel)
{
  for (int i = 0; i < r->n_ev; i++)
    if (strcmp(r->ev[i].name, name) == 0 && r->ev[i].start == start && (wheel == -2 || r->ev[i].wheel == wheel))
      return &r->ev[i];
  return NULL;
}

static int count(const run *r, const char *name, int start)
{
  int n = 0;
  for (int i = 0; i < r->n_ev; i++)
    n += strcmp(r->ev[i].name, name) == 0 && r->ev[i].start == start;
  return n;
}

/* Every episode that starts ends (the run ends them at its end). */
static int balanced(const run *r)
{
  static const char *const names[] = {"leg_relief", "leg_stop", "artic_stop", "tyre_bottoming"};
  for (int i = 0; i < 4; i++)
    if (count(r, names[i], 1) != count(r, names[i], 0))
      return 0;
  return 1;
}

static double max4(const double x[4])
{
  return fmax(fmax(x[0], x[1]), fmax(x[2], x[3]));
}

static void print_run(const char *label, const run *r)
{
  printf("     %-24s peak tilt %+6.2f deg (max %+5.2f); peak Fz %6.1f %6.1f %6.1f %6.1f kN; peak |Fy| %5.1f %5.1f %5.1f "
         "%5.1f kN; max deflection %3.0f %3.0f %3.0f %3.0f mm\n",
         label, r->s.min_tilt * TWB_DEG_PER_RAD, r->s.max_tilt * TWB_DEG_PER_RAD, r->s.max_fz[0] / 1e3,
         r->s.max_fz[1] / 1e3, r->s.max_fz[2] / 1e3, r->s.max_fz[3] / 1e3, r->s.max_fy[0] / 1e3, r->s.max_fy[1] / 1e3,
         r->s.max_fy[2] / 1e3, r->s.max_fy[3] / 1e3, r->s.max_defl[0] * 1e3, r->s.max_defl[1] * 1e3,
         r->s.max_defl[2] * 1e3, r->s.max_defl[3] * 1e3);
}

/* ------------------------------------------------------------ the cases */

/* Fiala on a 10 deg side slope: each tyre's force is the closed form's at
 * its slip; together they carry m g sin(10 deg); the slip is the linear
 * estimate's (m g sin / 4 / C_alpha). */
static int test_side_slope(const char *data, const char *out)
{
  const double c_alpha = 2.93e5, slope = 10.0 * TWB_RAD_PER_DEG;
  double need, slip;
  run r;
  if (run_one(data, "fiala_side_slope.json", out, c_alpha, 2.0, &r) != 0)
    return -1;
  need = r.mass * 9.81 * sin(slope);
  slip = r.s.mean_slip / r.s.n_slip;
  printf("     side slope: lateral force %.0f N (m g sin %.0f N), mean slip %.4f (linear estimate %.4f), largest "
         "difference from the closed form %.2e of it\n",
         r.s.sum_fy / r.s.n_sum, need, slip, need / 4.0 / c_alpha, r.s.fiala_err);
  check(r.s.fiala_err < 0.03, "side slope: every tyre's lateral force within 3 % (or 30 N) of the Fiala force at its slip");
  check(fabs(r.s.sum_fy / r.s.n_sum / need - 1.0) < 0.03, "side slope: the lateral forces carry m g sin within 3 %");
  check(slip > 0.7 * need / 4.0 / c_alpha && slip < 1.5 * need / 4.0 / c_alpha,
        "side slope: slip between 0.7 and 1.5 x the linear estimate");
  if (run_one(data, "fiala_side_slope_c0.json", out, 0.0, 0.0, &r) != 0)
    return -1;
  {
    double a = -(r.s.com_y[2] - 2.0 * r.s.com_y[1] + r.s.com_y[0]) / 0.25, g = 9.81 * sin(slope) * cos(slope);
    printf("     side slope, C_alpha = 0: largest |Fy| / Fz %.2e; slides at %.3f m/s^2 across (g sin cos %.3f)\n",
           r.s.ratio_fy, a, g);
    check(r.s.ratio_fy < 1e-6, "C_alpha = 0: no lateral force (|Fy| < 1e-6 Fz)");
    check(fabs(a / g - 1.0) < 0.03, "C_alpha = 0: slides down the slope at g sin within 3 %");
  }
  return 0;
}

/* The paper's run in both modes: relief on the struck leg, no lateral force
 * with C_alpha = 0 where the stick mode has some. */
static int test_paper(const char *scen, const char *out, const twm_chassis *c)
{
  run stick, adams;
  const event *e;
  if (run_one(scen, "paper_obstacle.json", out, 0.0, 0.0, &stick) != 0 ||
      run_one(scen, "paper_obstacle_adams.json", out, 0.0, 0.0, &adams) != 0)
    return -1;
  print_run("paper_obstacle (stick)", &stick);
  print_run("paper_obstacle_adams", &adams);
  e = find(&stick, "leg_relief", 1, 1);
  printf("     struck leg (1) at relief from %.3f s, peak %.0f N\n", e ? e->t : NAN,
         find(&stick, "leg_relief", 0, 1) ? find(&stick, "leg_relief", 0, 1)->peak : NAN);
  check(e != NULL && e->t > 0.35 && e->t < 0.6, "strike: leg 1's cylinder reaches relief as its tyre climbs (0.35-0.6 s)");
  e = find(&stick, "leg_relief", 0, 1);
  check(e != NULL && e->peak > 0.995 * c->leg_cyl_fmax && e->peak < 1.01 * c->leg_cyl_fmax,
        "strike: the relief episode's peak is the cylinder's force limit (within -0.5 / +1 %)");
  check(balanced(&stick) && balanced(&adams), "strike: every episode that starts ends");
  check(stick.s.ratio_fy > 0.05 && adams.s.ratio_fy < 1e-6,
        "strike: lateral forces with the stick tyre (> 5 % of Fz), none with C_alpha = 0 (< 1e-6 Fz)");
  check(count(&adams, "tyre_bottoming", 1) == 0 && max4(adams.s.max_defl) < c->tyre_section_height,
        "strike: the hump does not press a tyre to its section height");
  return 0;
}

/* A rock edge bottoms the struck rim (peak above what the tyre alone
 * carries at its section height); flat driving does not. */
static int test_bottoming(const char *data, const char *out, const twm_chassis *c)
{
  run r;
  const event *s, *e;
  if (run_one(data, "fiala_step.json", out, 0.0, 0.0, &r) != 0)
    return -1;
  print_run("fiala_step", &r);
  s = find(&r, "tyre_bottoming", 1, 1);
  e = find(&r, "tyre_bottoming", 0, 1);
  printf("     rim 1 bottoms from %.3f to %.3f s, peak %.0f N (tyre at its section height %.0f N)\n", s ? s->t : NAN,
         e ? e->t : NAN, e ? e->peak : NAN, c->tyre_kz * c->tyre_section_height);
  check(s != NULL && e != NULL && e->t > s->t && e->peak > c->tyre_kz * c->tyre_section_height,
        "rock edge: rim 1 bottoms, start and end, peak above kz x section height");
  check(balanced(&r), "rock edge: every episode that starts ends");
  if (run_one(data, "fiala_flat.json", out, 0.0, 0.0, &r) != 0)
    return -1;
  print_run("fiala_flat", &r);
  check(count(&r, "tyre_bottoming", 1) == 0 && max4(r.s.max_defl) > 0.01 && max4(r.s.max_defl) < 0.05,
        "flat driving: no bottoming (deflection 10-50 mm)");
  return 0;
}

/* Legs at their 20 deg/s limit from 20 deg from 0.2 s reach the 45 deg
 * stop at 1.45 s; the steering at 20 deg/s from 0.2 s its 42 deg stop at
 * 2.3 s. A stop carries more than its motor's limit. */
static int test_stops(const char *data, const char *out, const twm_chassis *c)
{
  run r;
  const event *e;
  int legs = 1;
  if (run_one(data, "stops.json", out, 0.0, 0.0, &r) != 0)
    return -1;
  for (int k = 0; k < 4; k++) {
    const event *s = find(&r, "leg_stop", 1, k), *x = find(&r, "leg_stop", 0, k);
    printf("     leg %d on its stop at %.3f s, peak %.0f N m\n", k, s ? s->t : NAN, x ? x->peak : NAN);
    legs = legs && s != NULL && s->t > 1.40 && s->t < 1.50 && x != NULL &&
           x->peak > c->leg_cyl_fmax * c->leg_cyl_lever;
  }
  check(legs, "legs: each leg_stop starts at 1.40-1.50 s (closed form 1.45 s), peak above the cylinder's torque");
  e = find(&r, "artic_stop", 1, -1);
  printf("     articulation on its stop at %.3f s, peak %.0f N m\n", e ? e->t : NAN,
         find(&r, "artic_stop", 0, -1) ? find(&r, "artic_stop", 0, -1)->peak : NAN);
  check(e != NULL && e->t > 2.25 && e->t < 2.35 && find(&r, "artic_stop", 0, -1)->peak > c->steer_torque_max,
        "steering: artic_stop at 2.25-2.35 s (closed form 2.3 s), peak above the steering's torque");
  check(balanced(&r), "stops: every episode that starts ends");
  return 0;
}

int main(int argc, char **argv)
{
  twm_chassis c;
  char err[256];
  if (argc != 4) {
    fprintf(stderr, "usage: %s config/scenarios tests/plant/data OUT_DIR\n", argv[0]);
    return 2;
  }
  if (twm_chassis_load(PROJECT_CHASSIS, &c, err, sizeof err) != 0) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  test_closed_form();
  if (test_side_slope(argv[2], argv[3]) != 0 || test_paper(argv[1], argv[3], &c) != 0 ||
      test_bottoming(argv[2], argv[3], &c) != 0 || test_stops(argv[2], argv[3], &c) != 0)
    return 1;
  return fails == 0 ? 0 : 1;
}
