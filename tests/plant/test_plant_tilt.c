/* test_plant_tilt: on the tilt table the uphill wheels lift off at the static
 * tip angle that the model library computes for the same machine (within 1 deg). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "twm_margins.h"
#include "twm_support.h"
#include "twp_run.h"

#define DEG (180.0 / M_PI)

typedef struct table {
  int have_rest;          /* the model's tip angle is computed from the last sample before tilting */
  double tip_model;       /* rad, static tip angle of the downhill edge (FR-RR) */
  double lift_off;        /* rad, table angle when both uphill wheels are off; NaN until then */
  int tipped;
} table;

/* Tip angle of the edge joining wheels a and b, from the truth contacts and CoM. */
static double model_tip_angle(const tiltwin_PlantTruth *tr, const twm_chassis *c, double mass, int a, int b)
{
  twm_support s;
  twm_margins m;
  twm_margin_input in = twm_margin_input_default();
  int inc[4] = {1, 1, 1, 1};
  if (twm_support_build((const double(*)[3])tr->contact, inc, 4, tr->com, &s) != 0)
    return NAN;
  in.mass = mass;
  in.gravity = c->gravity;
  if (twm_margins_compute(&s, &in, &m) != 0)
    return NAN;
  for (int i = 0; i < s.n; i++) {
    int f = s.edge[i].from, t = s.edge[i].to;
    if ((f == a && t == b) || (f == b && t == a))
      return m.edge[i].tip_angle;
  }
  return NAN;
}

static void on_sample(void *user, const tiltwin_ChassisState *st, const tiltwin_PlantTruth *tr, const twp_vehicle *v)
{
  table *t = user;
  double phi = twp_vehicle_table_tilt(v), mass, com[3];
  (void)st;
  if (phi == 0.0) {
    twp_vehicle_com(v, &mass, com);
    t->tip_model = model_tip_angle(tr, twp_vehicle_chassis(v), mass, 1, 3);
    t->have_rest = 1;
    return;
  }
  if (isnan(t->lift_off) && !tr->in_contact[0] && !tr->in_contact[2])
    t->lift_off = phi;
}

int main(int argc, char **argv)
{
  twp_run_opts o;
  twp_run_stats stats;
  table t = {0, NAN, NAN, 0};
  char err[256];
  if (argc != 2) {
    fprintf(stderr, "usage: %s tilt_table.json\n", argv[0]);
    return 2;
  }
  twp_run_opts_default(&o);
  o.scenario = argv[1];
  o.use_dds = 0;
  o.realtime = 0;
  o.on_sample = on_sample;
  o.user = &t;
  if (twp_run(&o, &stats, err, sizeof err) != TWP_RUN_OK) {
    fprintf(stderr, "run failed: %s\n", err);
    return 1;
  }
  printf("tilt table: uphill wheels lift off at %.2f deg; model static tip angle %.2f deg; tipped over: %d\n",
         t.lift_off * DEG, t.tip_model * DEG, stats.tipped);
  if (!t.have_rest || isnan(t.tip_model) || isnan(t.lift_off) || stats.tipped != 1)
    return 1;
  return fabs(t.lift_off - t.tip_model) * DEG < 1.0 ? 0 : 1;
}
