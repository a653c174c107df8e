/* test_plant_paper: the source paper's run (obstacle under the right front
 * tyre, 5 m/s) and its adjustments: the chassis tilts to the other (left)
 * side and settles back, and every state passes the contract's validator;
 * peak tilts printed beside the paper's ADAMS values. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "tw_validate.h"
#include "plant_test.h"
#include "twb_math.h"

#define SETTLE_WINDOW 0.5  /* s at the end of the run */
#define SETTLED_SPREAD 0.5 /* deg: settled when the tilt varies less than this in that window */
#define LEVEL_TILT 1.0     /* deg: without adjustment it settles back level, within this */
#define FIRST_TILT 2.0     /* deg: the first excursion beyond this shows the side it tilts to */

typedef struct peak {
  double min_tilt, max_tilt;   /* rad */
  double end_lo, end_hi;       /* rad, tilt range in the final window */
  double t_end;                /* s, duration */
  int all_down;                /* all tyres in contact at the last sample */
  double first;                /* rad, the first tilt beyond FIRST_TILT (0 until then) */
  int invalid;                 /* states the contract's validator rejects */
  int64_t prev_t;              /* ns, previous state time */
} peak;

static void on_sample(void *user, const tiltwin_ChassisState *st, const tiltwin_PlantTruth *tr, const twp_vehicle *v)
{
  peak *p = user;
  double t = 1e-9 * (double)tr->t_ns;
  (void)v;
  if (st != NULL) {
    tw_val_limits lim = tw_val_limits_default();
    char why[160];
    if (tw_validate_state(st, &lim, p->prev_t, why, sizeof why) != TW_VAL_OK) {
      if (p->invalid++ == 0)
        fprintf(stderr, "invalid state: %s\n", why);
    }
    p->prev_t = st->t_ns;
  }
  if (p->first == 0.0 && fabs(tr->tilt_angle) > FIRST_TILT / TWB_DEG_PER_RAD)
    p->first = tr->tilt_angle;
  p->min_tilt = fmin(p->min_tilt, tr->tilt_angle);
  p->max_tilt = fmax(p->max_tilt, tr->tilt_angle);
  if (t > p->t_end - SETTLE_WINDOW) {
    p->end_lo = fmin(p->end_lo, tr->tilt_angle);
    p->end_hi = fmax(p->end_hi, tr->tilt_angle);
  }
  p->all_down = tr->in_contact[0] && tr->in_contact[1] && tr->in_contact[2] && tr->in_contact[3];
}

typedef struct situation {
  const char *file;
  const char *label;
  double adams_deg;            /* the paper's ADAMS peak tilt */
} situation;

static const situation cases[] = {
  {"paper_obstacle.json", "no adjustment (all series)", -13.57},
  {"paper_tilt_lift.json", "1b lift tilting-side legs", -12.63},
  {"paper_tilt_shorten.json", "1c shorten tilting-side legs", -14.84},
  {"paper_other_lift.json", "2b lift other-side legs", -13.77},
  {"paper_other_shorten.json", "2c shorten other-side legs", -13.38},
  {"paper_steer_toward.json", "3b steer toward tilting side", -13.32},
  {"paper_steer_away.json", "3c steer away from tilting side", -14.69},
};

static int run_one(const char *dir, const situation *s, peak *p)
{
  char path[1024];
  twp_run_opts o;
  snprintf(path, sizeof path, "%s/%s", dir, s->file);
  *p = (peak){INFINITY, -INFINITY, INFINITY, -INFINITY, 6.0, 0, 0.0, 0, INT64_MIN};
  o = plant_test_opts(path, on_sample, p);
  return plant_test_run(&o, NULL);
}

int main(int argc, char **argv)
{
  int fails = 0;
  if (argc != 2) {
    fprintf(stderr, "usage: %s config/scenarios\n", argv[0]);
    return 2;
  }
  printf("%-34s %11s %12s %16s %10s\n", "situation", "peak (deg)", "ADAMS (deg)", "end tilt (deg)", "max right");
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    peak p;
    int ok;
    if (run_one(argv[1], &cases[i], &p) != 0)
      return 1;
    /* first tilts to the left (negative roll) and settles; the base run,
     * tilting left more than it ever tilts right, settles back level
     * (adjusted legs keep their offset) */
    ok = p.first < 0.0 && (p.end_hi - p.end_lo) * TWB_DEG_PER_RAD < SETTLED_SPREAD && p.all_down && p.invalid == 0;
    if (i == 0)
      ok = ok && -p.min_tilt > p.max_tilt && fmax(fabs(p.end_lo), fabs(p.end_hi)) * TWB_DEG_PER_RAD < LEVEL_TILT;
    printf("%-34s %11.2f %12.2f %7.2f .. %5.2f %10.2f %s\n", cases[i].label, p.min_tilt * TWB_DEG_PER_RAD, cases[i].adams_deg,
           p.end_lo * TWB_DEG_PER_RAD, p.end_hi * TWB_DEG_PER_RAD, p.max_tilt * TWB_DEG_PER_RAD, ok ? "" : "FAIL");
    fails += !ok;
  }
  return fails == 0 ? 0 : 1;
}
