/* test_plant_steer: a scheduled steering action moves the articulation as
 * commanded. On slope_tipover (steer away from the tilting side at a rate):
 * the articulation rate equals the commanded rate, the angle turns by rate x
 * duration toward the side the action names and holds after it; without the
 * action (data/slope_no_steer.json) the articulation stays straight. Both
 * runs must tip over (the scenario is the demo's tip-over vehicle). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plant_test.h"
#include "twp_scenario.h"
#include "twb_math.h"

/* The steering servo reaches the commanded rate within one step (the motor
 * is a velocity servo with 120 kN m against a small articulation inertia);
 * samples from SETTLE_S after the onset on must hold it. */
#define SETTLE_S 0.02

typedef struct steer_watch {
  twp_action act;      /* the steering action (value signed: rad/s) */
  double gamma_start;  /* rad, articulation at the onset */
  double gamma_end;    /* rad, at the end of the action */
  double gamma_hold;   /* rad, 0.2 s after its end (or the last sample before tipping) */
  double max_rate_err; /* rad/s, max |artic_rate - value| inside the action */
  double max_abs;      /* rad, max |artic_angle| over the run */
  int n_in;            /* samples inside the action */
} steer_watch;

static void on_sample(void *user, const tiltwin_ChassisState *st, const tiltwin_PlantTruth *tr, const twp_vehicle *v)
{
  steer_watch *w = user;
  double T = twp_vehicle_time(v), t0 = w->act.t, t1 = w->act.t + w->act.duration;
  (void)tr;
  if (st == NULL)
    return;
  w->max_abs = fmax(w->max_abs, fabs(st->artic_angle));
  if (T <= t0)
    w->gamma_start = st->artic_angle;
  if (T > t0 + SETTLE_S && T < t1 - SETTLE_S) {
    w->max_rate_err = fmax(w->max_rate_err, fabs(st->artic_rate - w->act.value));
    w->n_in++;
  }
  if (T <= t1)
    w->gamma_end = st->artic_angle;
  if (T > t1 && T <= t1 + 0.2)
    w->gamma_hold = st->artic_angle;
}

static int run(const char *path, steer_watch *w, twp_run_stats *stats)
{
  twp_run_opts o = plant_test_opts(path, on_sample, w);
  return plant_test_run(&o, stats) != 0 ? 1 : 0;
}

/* The first steering action of the scenario at path. */
static int steer_action(const char *path, int *tilting_side, twp_action *a)
{
  static twp_scenario s;
  char err[256];
  if (twp_scenario_load(path, NULL, &s, err, sizeof err) != 0) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  *tilting_side = s.tilting_side;
  for (int i = 0; i < s.n_actions; i++)
    if (s.action[i].target == TWP_ACT_STEER && s.action[i].mode == TWP_MODE_RATE && isfinite(s.action[i].duration)) {
      *a = s.action[i];
      return 0;
    }
  fprintf(stderr, "%s: no steering action in rate mode with a duration\n", path);
  return 1;
}

static int check_steered(const steer_watch *w, int tilting_side, const twp_run_stats *st)
{
  double turn = w->gamma_end - w->gamma_start, want = w->act.value * w->act.duration;
  int ok = 1;
  printf("steer: commanded %.2f deg/s for %.2f s; rate error max %.4f deg/s over %d samples; turned %.3f deg "
         "(want %.3f); %.3f deg 0.2 s after; tipped %d\n",
         w->act.value * TWB_DEG_PER_RAD, w->act.duration, w->max_rate_err * TWB_DEG_PER_RAD, w->n_in, turn * TWB_DEG_PER_RAD, want * TWB_DEG_PER_RAD,
         w->gamma_hold * TWB_DEG_PER_RAD, st->tipped);
  /* away from the tilting side: gamma < 0 turns left (docs/plant.md), so its sign is the tilting side's */
  ok &= (w->act.value > 0.0) == (tilting_side > 0);
  ok &= w->n_in > 50;
  ok &= w->max_rate_err < 0.02 * fabs(w->act.value);
  ok &= fabs(turn - want) < 0.02 * fabs(want);
  /* HOLD keeps the angle of the end (servo gain 10 1/s: within 0.5 deg) */
  ok &= fabs(w->gamma_hold - w->gamma_end) < 0.5 / TWB_DEG_PER_RAD;
  ok &= st->tipped == 1;
  return ok;
}

int main(int argc, char **argv)
{
  steer_watch w, w0;
  twp_run_stats st, st0;
  int side;
  if (argc != 3) {
    fprintf(stderr, "usage: %s slope_tipover.json slope_no_steer.json\n", argv[0]);
    return 2;
  }
  memset(&w, 0, sizeof w);
  memset(&w0, 0, sizeof w0);
  if (steer_action(argv[1], &side, &w.act) != 0 || run(argv[1], &w, &st) != 0)
    return 1;
  w0.act = w.act;
  if (run(argv[2], &w0, &st0) != 0)
    return 1;
  printf("without steering: max |artic| %.5f deg; tipped %d\n", w0.max_abs * TWB_DEG_PER_RAD, st0.tipped);
  if (!check_steered(&w, side, &st))
    return 1;
  /* held straight, the servo yields only a little to the tip-over's loads (as in HOLD above) */
  return (w0.max_abs < 0.5 / TWB_DEG_PER_RAD && st0.tipped == 1) ? 0 : 1;
}
