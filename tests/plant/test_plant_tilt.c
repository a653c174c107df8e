/* test_plant_tilt: on the tilt table the uphill wheels lift off at the static
 * tip angle that the model library computes for the same machine (within 1 deg),
 * and before lift-off the IMU reads as on a real tilting table: attitude roll
 * (relative to gravity) = table angle + the chassis's roll on the table, the
 * specific force's roll the same, the gyro's x the table's rate. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "twm_margins.h"
#include "twm_support.h"
#include "plant_test.h"
#include "twb_math.h"

typedef struct table {
  int have_rest;          /* the model's tip angle is computed from the last sample before tilting */
  double tip_model;       /* rad, static tip angle of the downhill edge (FR-RR) */
  double lift_off;        /* rad, table angle when both uphill wheels are off; NaN until then */
  int tipped;
  double prev_phi;        /* rad, table angle at the previous sample */
  double prev_t;          /* s, its time */
  int n_imu;              /* samples checked before lift-off */
  double err_att;         /* rad, max |roll(att_q) - (phi + truth tilt)| */
  double err_table;       /* rad, max |roll(att_q) - phi| */
  double err_acc;         /* rad, max |roll of the specific force - roll(att_q)| */
  double err_gyro;        /* rad/s, max |gyro x - (table rate + truth tilt rate)| */
  double roll_at_lift;    /* rad, attitude roll at the last checked sample */
} table;

/* Roll (rad) of a body -> gravity-frame quaternion (w, x, y, z), Z-Y-X angles. */
static double quat_roll(const double q[4])
{
  return atan2(2.0 * (q[0] * q[1] + q[2] * q[3]), 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]));
}

/* IMU checks while all four wheels carry load and the table is turning. */
static void check_imu(table *t, const tiltwin_ChassisState *st, const tiltwin_PlantTruth *tr, double phi)
{
  double T = (double)st->t_ns * 1e-9, roll = quat_roll(st->att_q), rate = (phi - t->prev_phi) / (T - t->prev_t);
  double roll_acc = atan2(st->accel[1], st->accel[2]), prev = t->prev_phi;
  t->prev_phi = phi;
  t->prev_t = T;
  /* from the second sample of the turning table on, so that the rate is its own */
  if (!(tr->in_contact[0] && tr->in_contact[1] && tr->in_contact[2] && tr->in_contact[3]) || prev <= 0.0)
    return;
  t->n_imu++;
  t->err_att = fmax(t->err_att, fabs(roll - (phi + tr->tilt_angle)));
  t->err_table = fmax(t->err_table, fabs(roll - phi));
  t->err_acc = fmax(t->err_acc, fabs(roll_acc - roll));
  t->err_gyro = fmax(t->err_gyro, fabs(st->gyro[0] - (rate + tr->tilt_rate)));
  t->roll_at_lift = roll;
}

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
  if (st != NULL && isnan(t->lift_off))
    check_imu(t, st, tr, phi);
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
  twp_run_stats stats;
  table t = {.tip_model = NAN, .lift_off = NAN};
  if (argc != 2) {
    fprintf(stderr, "usage: %s tilt_table.json\n", argv[0]);
    return 2;
  }
  twp_run_opts o = plant_test_opts(argv[1], on_sample, &t);
  if (plant_test_run(&o, &stats) != 0)
    return 1;
  printf("tilt table: uphill wheels lift off at %.2f deg; model static tip angle %.2f deg; tipped over: %d\n",
         t.lift_off * TWB_DEG_PER_RAD, t.tip_model * TWB_DEG_PER_RAD, stats.tipped);
  printf("IMU before lift-off (%d samples, roll %.2f deg at the last): max |roll - (table + chassis roll)| %.4f deg, "
         "|roll - table| %.3f deg, |specific-force roll - roll| %.3f deg, |gyro x - (table + chassis roll rate)| %.4f deg/s\n",
         t.n_imu, t.roll_at_lift * TWB_DEG_PER_RAD, t.err_att * TWB_DEG_PER_RAD, t.err_table * TWB_DEG_PER_RAD, t.err_acc * TWB_DEG_PER_RAD, t.err_gyro * TWB_DEG_PER_RAD);
  if (!t.have_rest || isnan(t.tip_model) || isnan(t.lift_off) || stats.tipped != 1 || t.n_imu < 100)
    return 1;
  /* tolerances: 0.05 deg and 0.01 deg/s cover the Z-Y-X roll's coupling with the
   * chassis's small pitch and yaw; 1 deg the tyres' compression on the downhill
   * side; 0.2 deg the chassis's own small accelerations on its tyres */
  if (t.err_att * TWB_DEG_PER_RAD > 0.05 || t.err_table * TWB_DEG_PER_RAD > 1.0 || t.err_acc * TWB_DEG_PER_RAD > 0.2 || t.err_gyro * TWB_DEG_PER_RAD > 0.01)
    return 1;
  return fabs(t.lift_off - t.tip_model) * TWB_DEG_PER_RAD < 1.0 ? 0 : 1;
}
