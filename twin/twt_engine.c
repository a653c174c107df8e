/* twt_engine: per-vehicle model pipeline of the twin (validate, estimate
 * contacts, support, margins; the prediction is twt_predict.c), free of DDS. */
#include "twt_engine.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "tw_validate.h"
#include "twm_attitude.h"
#include "twb_error.h"
#include "twb_math.h"
#include "twm_estimate.h"
#include "twm_margins.h"
#include "twm_mass.h"
#include "twm_support.h"
#include "twm_tilt.h"
#include "twt_internal.h"

/* rad/s: the fastest the plane under a machine's wheels turns. A wheel
 * climbing a face at angle a raises its centre at v tan a; across the 2.2 m
 * track at the 5 m/s of the paper's run over a 45 deg stone face that is
 * 2.3 rad/s, and a 0.3 m step under a 0.7 m tyre (its contact normal 55 deg
 * from vertical at first touch) 3.2 rad/s. A fitted ground that turns faster
 * than 4 rad/s from the ground last seen (2.3 deg in a 10 ms sample) is not
 * the ground (twm_est_sensors.max_ground_turn). */
#define GROUND_TURN_RATE 4.0

/* The prediction's tolerances. The model's own (1e-8, 1e-10 rad) serve the
 * reproduction, whose table compares integrators; the twin publishes its
 * trajectory in single precision (6e-8 relative) against alert thresholds of
 * degrees and tenths of a second. At 1e-6 and 1e-8 rad a prediction moves by
 * at most 6e-7 rad and 4e-7 s from the model's tolerances on seven shipped
 * scenarios (test_twin_engine bounds it at 1e-5 on a grid of starts), and
 * costs a fifth less. */
#define TWT_PRED_RTOL 1e-6
#define TWT_PRED_ATOL 1e-8

#define RATE_GAP_S 0.1 /* s: rates further apart say nothing of the acceleration between them */
#define EVICT_SCAN_NS 1000000000LL /* ns between scans of the table for silent vehicles */

twt_config twt_default_config(void)
{
  twt_config c = {.horizon = 3.0,
                  .nout = 31,
                  .method = TWM_TILT_RK,
                  .pred_rtol = TWT_PRED_RTOL,
                  .pred_atol = TWT_PRED_ATOL,
                  .predict_every = 0.1,
                  .reuse_angle_tol = 0.01,
                  .reuse_rate_tol = 0.05,
                  .stance_rate = 0.02,
                  .evict_after = 60.0,
                  .tyre_damping = NAN,
                  .log = NULL};
  return c;
}

static uint64_t now_ns(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

/* ------------------------------------------------------------ vehicle table */

static size_t slot_of(uint32_t id, size_t cap)
{
  return (size_t)((id * 2654435761u) & (uint32_t)(cap - 1));
}

static twt__vehicle *table_find(twt_engine *e, uint32_t id)
{
  for (size_t i = slot_of(id, e->cap);; i = (i + 1) & (e->cap - 1)) {
    if (!e->tab[i].used)
      return NULL;
    if (e->tab[i].id == id)
      return &e->tab[i];
  }
}

static twt__vehicle *table_insert_slot(twt__vehicle *tab, size_t cap, uint32_t id)
{
  size_t i = slot_of(id, cap);
  while (tab[i].used)
    i = (i + 1) & (cap - 1);
  return &tab[i];
}

static int table_grow(twt_engine *e)
{
  size_t ncap = e->cap * 2;
  twt__vehicle *nt = calloc(ncap, sizeof *nt);
  if (nt == NULL)
    return TWB_ENOMEM;
  for (size_t i = 0; i < e->cap; i++)
    if (e->tab[i].used)
      *table_insert_slot(nt, ncap, e->tab[i].id) = e->tab[i];
  free(e->tab);
  e->tab = nt;
  e->cap = ncap;
  return TWB_OK;
}

/* The vehicle's record, created when new; NULL when out of memory. */
static twt__vehicle *table_get(twt_engine *e, uint32_t id)
{
  twt__vehicle *v = table_find(e, id);
  if (v != NULL)
    return v;
  if (2 * (e->count + 1) > e->cap && table_grow(e) != TWB_OK)
    return NULL;
  v = table_insert_slot(e->tab, e->cap, id);
  memset(v, 0, sizeof *v);
  v->id = id;
  v->used = 1;
  tw_val_clock_init(&v->clock);
  v->heard_ns = e->now_ns;
  e->count++;
  e->c.vehicles++;
  return v;
}

/* Empties slot i; backward-shift deletion keeps every probe chain intact
 * (an entry further along the chain may move into slot i). */
static void table_remove(twt_engine *e, size_t i)
{
  for (size_t j = (i + 1) & (e->cap - 1); e->tab[j].used; j = (j + 1) & (e->cap - 1)) {
    size_t home = slot_of(e->tab[j].id, e->cap);
    if (((j - home) & (e->cap - 1)) >= ((j - i) & (e->cap - 1))) {
      e->tab[i] = e->tab[j];
      i = j;
    }
  }
  e->tab[i].used = 0;
  e->count--;
}

void twt_engine_forget(twt_engine *e, uint32_t vehicle_id)
{
  twt__vehicle *v = table_find(e, vehicle_id);
  if (v != NULL)
    table_remove(e, (size_t)(v - e->tab));
}

size_t twt_engine_evict(twt_engine *e, int64_t now_ns, twt_evicted_fn *evicted, void *user)
{
  size_t n = 0;
  e->now_ns = now_ns;
  if (e->next_scan_ns != TW_VAL_NO_CLOCK && now_ns < e->next_scan_ns)
    return 0;
  e->next_scan_ns = now_ns + EVICT_SCAN_NS;
  for (size_t i = 0; i < e->cap;) {
    twt__vehicle *v = &e->tab[i];
    if (v->used && v->heard_ns == INT64_MIN)
      v->heard_ns = now_ns; /* heard before the engine had a clock: silent from now */
    if (v->used && (double)(now_ns - v->heard_ns) * 1e-9 > e->cfg.evict_after) {
      uint32_t id = v->id;
      table_remove(e, i); /* slot i may hold another vehicle now: look again */
      if (evicted != NULL)
        evicted(user, id);
      n++;
    } else {
      i++;
    }
  }
  e->c.evicted += n;
  return n;
}

/* ------------------------------------------------------------ lifecycle */

int twt_engine_create(const twm_chassis *chassis, const twt_config *cfg, twt_engine **out)
{
  twt_engine *e;
  twm_bodyset b;
  twm_joints j0 = {0};
  int rc;
  if (chassis == NULL || out == NULL || (cfg && (cfg->nout < 2 || cfg->nout > TWM_TILT_MAXOUT ||
                                                 !(cfg->horizon > 0.0) || !(cfg->evict_after > 0.0) ||
                                                 !(cfg->pred_rtol > 0.0) || !(cfg->pred_atol > 0.0))))
    return TWB_EINVAL;
  if ((e = calloc(1, sizeof *e)) == NULL)
    return TWB_ENOMEM;
  e->chassis = *chassis;
  e->cfg = cfg ? *cfg : twt_default_config();
  e->limits = tw_val_limits_default();
  e->now_ns = e->next_scan_ns = TW_VAL_NO_CLOCK;
  for (int k = 0; k < TWM_NWHEELS; k++)
    j0.theta[k] = chassis->leg_angle0;
  if ((rc = twm_mass_bodies(chassis, &j0, &b)) != TWB_OK)
    goto free_engine;
  twm_mass_total(&b, &e->mass, NULL, NULL);
  e->cap = 64;
  if ((e->tab = calloc(e->cap, sizeof *e->tab)) == NULL) {
    rc = TWB_ENOMEM;
    goto free_engine;
  }
  if ((rc = twm_tilt_create(&e->solver)) != TWB_OK)
    goto free_table;
  *out = e;
  return TWB_OK;
free_table:
  free(e->tab);
free_engine:
  free(e);
  return rc;
}

void twt_engine_destroy(twt_engine *e)
{
  if (e == NULL)
    return;
  twm_tilt_destroy(e->solver);
  twm_bounce_destroy(e->bounce);
  free(e->tab);
  free(e);
}

int twt_engine_command(twt_engine *e, const tiltwin_ActuatorCommand *cmd)
{
  twt__vehicle *v = table_get(e, cmd->vehicle_id);
  if (v == NULL)
    return TWB_ENOMEM;
  v->heard_ns = e->now_ns;
  v->moving = 0;
  for (int k = 0; k < TWM_NWHEELS; k++) {
    v->leg_acc[k] = (cmd->leg_mode[k] == tiltwin_ACT_ACCEL && isfinite(cmd->leg_target[k])) ? cmd->leg_target[k] : 0.0;
    if (cmd->leg_mode[k] == tiltwin_ACT_RATE || cmd->leg_mode[k] == tiltwin_ACT_ACCEL)
      v->moving |= 1u << k;
  }
  v->steer_acc = (cmd->steer_mode == tiltwin_ACT_ACCEL && isfinite(cmd->steer_target)) ? cmd->steer_target : 0.0;
  if (cmd->steer_mode == tiltwin_ACT_RATE || cmd->steer_mode == tiltwin_ACT_ACCEL)
    v->moving |= 1u << TWM_NWHEELS;
  return TWB_OK;
}

/* ------------------------------------------------------------ pipeline */

/* Accelerations at this sample's time (the legs' swings, the front frame's
 * body rate) from its n rates and the last accepted sample's, dt before: the
 * difference over that interval is the rate of change at its middle, carried
 * to this sample along its change since the interval before (change,
 * change_dt before; the one-sided second-order difference, 3 w_k - 4 w_k-1 +
 * w_k-2 over 2 dt when evenly spaced). The difference alone lags half a
 * sample: in a strike, where the frame's roll acceleration changes by 3 to
 * 5 rad/s^2 a sample, that put several kN on a wheel in the air. First order
 * when there is no interval before (change_dt 0); zero for a vehicle's
 * first sample or after a gap of over RATE_GAP_S. change takes this interval's
 * difference. */
void twt__rate_change(const double *now, const double *last, double *change, int n, double dt, double change_dt,
                      double *acc)
{
  int fresh = dt > 0.0 && dt <= RATE_GAP_S;
  for (int k = 0; k < n; k++) {
    double d = fresh ? (now[k] - last[k]) / dt : 0.0;
    acc[k] = fresh && change_dt > 0.0 ? d + (d - change[k]) * dt / (dt + change_dt) : d;
    change[k] = d;
  }
}

void twt_joints_of_state(const tiltwin_ChassisState *s, const double leg_acc[4], double steer_acc, twm_joints *j)
{
  j->gamma = s->artic_angle;
  j->gamma_dot = s->artic_rate;
  j->gamma_ddot = steer_acc;
  for (int k = 0; k < TWM_NWHEELS; k++) {
    j->theta[k] = s->leg_angle[k];
    j->theta_dot[k] = s->leg_rate[k];
    j->theta_ddot[k] = leg_acc[k];
  }
}

/* Contacts, loads and mass properties in Gl. */
static int estimate_geometry(const twt_engine *e, twt__vehicle *v, const tiltwin_ChassisState *s, twt__estimate *x)
{
  double n_O[3];
  double com_O[3], I_O[3][3], mass;
  twm_est_sensors sens = {.have_f = 1};
  int rc;
  if ((rc = twm_attitude_frame(s->att_q, x->R)) != TWB_OK)
    return rc;
  for (int i = 0; i < 3; i++) /* Gl's z axis (up) in O is R's third row */
    sens.down_O[i] = -x->R[2][i];
  memcpy(sens.f_O, s->accel, sizeof sens.f_O);
  memcpy(sens.cyl_force, s->leg_cyl_force, sizeof sens.cyl_force);
  memcpy(sens.drive_torque, s->drive_torque, sizeof sens.drive_torque);
  memcpy(sens.theta_ddot, x->leg_acc, sizeof sens.theta_ddot);
  memcpy(sens.omega_O, s->gyro, sizeof sens.omega_O);
  memcpy(sens.omega_dot_O, x->omega_dot, sizeof sens.omega_dot_O);
  twb_mtv(TWB_CM33(x->R), v->ground_Gl, sens.ground_hint_O); /* the ground last seen under three or more wheels */
  sens.max_ground_turn = GROUND_TURN_RATE * x->dt;
  sens.doubt_coplanar = v->last_loaded != TWM_NWHEELS;
  if ((rc = twm_mass_poses(&e->chassis, &x->j, &x->bodies)) != TWB_OK || /* no velocities: nobody reads them */
      (rc = twm_estimate_contacts_at(&e->chassis, &x->j, &x->bodies, &sens, x->p, x->in_contact, x->load, n_O)) !=
          TWB_OK)
    return rc;
  twm_mass_total(&x->bodies, &mass, com_O, I_O);
  twb_mv(TWB_CM33(x->R), com_O, x->com);
  twb_rotate_tensor(TWB_CM33(x->R), TWB_CM33(I_O), x->inertia);
  x->loaded = 0;
  for (int k = 0; k < TWM_NWHEELS; k++)
    x->loaded += x->in_contact[k] != 0;
  if (x->loaded >= 3) /* remember the ground, for when the wheels lift */
    twb_mv(TWB_CM33(x->R), n_O, v->ground_Gl);
  v->last_loaded = x->loaded;
  return TWB_OK;
}

/* The loads the margins need, in Gl. */
static void margin_input(const twt_engine *e, const tiltwin_ChassisState *s, const twt__estimate *x,
                         twm_margin_input *in)
{
  *in = twm_margin_input_default();
  in->mass = e->mass;
  in->gravity = e->chassis.gravity;
  twb_mv(TWB_CM33(x->R), s->accel, in->accel); /* specific force f = a - g, so a = f + g */
  in->accel[2] -= e->chassis.gravity;
  twb_mv(TWB_CM33(x->R), s->gyro, in->omega);
  twb_mv(TWB_CM33(x->R), s->vel, in->vel); /* O's velocity, moved to the CoM: v_c = v_O + w x com */
  double wxc[3];
  twb_cross(in->omega, x->com, wxc);
  for (int i = 0; i < 3; i++)
    in->vel[i] += wxc[i];
  memcpy(in->inertia, x->inertia, sizeof in->inertia);
  in->has_wheel_loads = 1;
  memcpy(in->wheel_load, x->load, sizeof in->wheel_load);
  in->edge_slides = e->cfg.tyres_slide;
}

/* Support polygon and margins. With three or four wheels loaded the polygon
 * is theirs; with two, the machine balances on the line through them, which
 * is then the critical edge of the four-wheel polygon. The tilt axis that is
 * published and predicted is the footprint edge of twm_margins_tip_axis. */
static int estimate_margins(const twt_engine *e, const tiltwin_ChassisState *s, twt__estimate *x)
{
  twm_margin_input in;
  twm_margins statik;
  int on_pair, rc;
  const int *mask = x->loaded == 3 ? x->in_contact : NULL;
  margin_input(e, s, x, &in);
  if ((rc = twm_support_build((const double(*)[3])x->p, mask, TWM_NWHEELS, x->com, &x->sup)) != TWB_OK ||
      (rc = twm_margins_compute(&x->sup, &in, &x->mar)) != TWB_OK)
    return rc;
  if (mask == NULL) {
    x->foot = x->sup;
    x->foot_mar = x->mar;
  } else if ((rc = twm_support_build((const double(*)[3])x->p, NULL, TWM_NWHEELS, x->com, &x->foot)) != TWB_OK ||
             (rc = twm_margins_compute(&x->foot, &in, &x->foot_mar)) != TWB_OK) { /* all of them: published */
    return rc;
  }
  x->edge = x->mar.critical_edge;
  /* The axis is chosen under gravity alone (docs/twin.md: the measured
   * load, instantaneous or lasting, picks the wrong side in a strike) */
  memset(in.accel, 0, sizeof in.accel);
  if ((rc = twm_margins_dynamic(&x->foot, &in, &x->foot_mar, &statik)) != TWB_OK) /* the same motion */
    return rc;
  x->tip = twm_margins_tip_axis(&x->foot, &statik, x->in_contact, &on_pair);
  x->over_barrier = statik.edge[x->tip].dyn_energy < 0.0;
  if (on_pair)
    x->edge = x->tip;
  return TWB_OK;
}


static void fill_geometry(const twt__estimate *x, tiltwin_TwinEstimate *out)
{
  const twm_edge *ed = &x->foot.edge[x->tip];
  memcpy(out->contact, x->p, sizeof out->contact);
  for (int k = 0; k < TWM_NWHEELS; k++)
    out->in_contact[k] = x->in_contact[k] != 0;
  out->polygon_n = (uint8_t)x->sup.n;
  for (int i = 0; i < x->sup.n; i++)
    out->polygon[i] = (uint8_t)x->sup.index[i];
  out->critical_edge = (uint8_t)x->edge;
  memcpy(out->axis_point, ed->p, sizeof out->axis_point);
  out->axis_wheels[0] = (uint8_t)ed->from;
  out->axis_wheels[1] = (uint8_t)ed->to;
  memcpy(out->axis_dir, ed->tip_axis, sizeof out->axis_dir); /* tilting outward is right-handed about it */
  memcpy(out->com, x->com, sizeof out->com);
}

/* The static margin is the support polygon's (McGhee and Frank: the least
 * over its edges, not the force-angle critical edge's) or, on two wheels,
 * the tilt axis's, as the truth defines both; the energy and
 * force-angle margins are the tilt axis's, the footprint edge the machine
 * would tip over. Over a diagonal of three loaded wheels, or a diagonal pair,
 * the machine only rocks onto a lifted wheel: its margins there said
 * "tipping" on every rock over rough ground (nominal.json: 56 TIP_WARNING in
 * 0.695 vehicle-hours, the true margin high). */
static void fill_margins(const twt__estimate *x, tiltwin_TwinEstimate *out)
{
  const twm_edge_margin *m = &x->foot_mar.edge[x->tip];
  out->static_margin = x->loaded == 2 ? x->foot_mar.edge[x->tip].static_margin : x->mar.static_margin;
  out->esm = m->esm;
  out->nesm = m->nesm;
  out->fa_angle = m->force_angle;
  out->fa_measure = m->force_angle_measure;
  out->dyn_energy_margin = m->dyn_energy;
  out->ssf = x->mar.ssf;
  out->ltr = isfinite(x->mar.ltr) ? x->mar.ltr : 0.0;
}

/* Counts and (once per vehicle and reason) logs a rejected sample; returns TWB_EREJECTED. */
static int reject(twt_engine *e, twt__vehicle *v, tw_val_result r, const char *why)
{
  e->c.rejected++;
  e->c.rejected_by[r]++;
  if (e->cfg.log != NULL && !(v->logged & (1u << r))) {
    fprintf(e->cfg.log, "tiltwin-twin: vehicle %u: rejected sample (%s); further '%s' rejections of this vehicle are only counted\n",
            v->id, why, tw_val_name(r));
    fflush(e->cfg.log);
  }
  v->logged |= 1u << r;
  return TWB_EREJECTED;
}

/* Gaps in seq between accepted samples are samples never seen (overwritten
 * or lost); a rejected sample in between was seen. One with a seq beyond
 * this one (garbage) hides one gap sample: skipped may count low, never high. */
static void count_gap(twt_engine *e, twt__vehicle *v, uint64_t seq)
{
  if (v->last_seq != 0 && seq > v->last_seq + 1) {
    uint64_t gap = seq - v->last_seq - 1;
    e->skipped += gap > v->rejected_after ? gap - v->rejected_after : 0;
  }
  v->last_seq = seq;
  v->rejected_after = 0;
}

/* Validates s and moves the vehicle's clock and seq for an accepted one;
 * *dt gets the s since the vehicle's last accepted sample (0 for its first,
 * and for one whose clock went back: another run, whose history is dropped). */
static tw_val_result admit(twt_engine *e, twt__vehicle *v, const tiltwin_ChassisState *s, double *dt, char *detail,
                           size_t detail_len)
{
  tw_val_result r = tw_validate_state_at(s, &e->limits, &v->clock, e->now_ns, detail, detail_len);
  int64_t prev_t_ns = v->clock.t_ns;
  v->heard_ns = e->now_ns;
  tw_val_clock_note(&v->clock, s->t_ns, e->now_ns, r);
  if (r != TW_VAL_OK) {
    v->rejected_after += s->seq > v->last_seq;
    return r;
  }
  count_gap(e, v, s->seq);
  *dt = prev_t_ns == INT64_MIN ? 0.0 : (double)(s->t_ns - prev_t_ns) * 1e-9;
  if (*dt < 0.0) {
    *dt = 0.0;
    memset(v->leg_rate, 0, sizeof v->leg_rate);
    memset(v->gyro, 0, sizeof v->gyro);
    v->change_dt = 0.0;
    memset(v->ground_Gl, 0, sizeof v->ground_Gl);
    v->last_loaded = 0;
    v->ground_h_ok = 0;
    memset(v->ground4_Gl, 0, sizeof v->ground4_Gl);
    v->pred.valid = 0;
  }
  return r;
}

int twt_engine_process(twt_engine *e, const tiltwin_ChassisState *s, tiltwin_TwinEstimate *out,
                       tw_val_result *why)
{
  twt__estimate x;
  char detail[160];
  uint64_t t0 = now_ns(), t1, t2, t3, t4;
  twt__vehicle *v = table_get(e, s->vehicle_id);
  tw_val_result r;
  int rc;
  e->c.samples++;
  if (v == NULL)
    return TWB_ENOMEM;
  r = admit(e, v, s, &x.dt, detail, sizeof detail);
  if (why != NULL)
    *why = r;
  t1 = now_ns();
  e->c.ns_validate += t1 - t0;
  if (r != TW_VAL_OK)
    return reject(e, v, r, detail);
  twt__rate_change(s->leg_rate, v->leg_rate, v->leg_rate_change, TWM_NWHEELS, x.dt, v->change_dt, x.leg_acc);
  twt__rate_change(s->gyro, v->gyro, v->gyro_change, 3, x.dt, v->change_dt, x.omega_dot);
  v->change_dt = x.dt > 0.0 && x.dt <= RATE_GAP_S ? x.dt : 0.0;
  memcpy(v->leg_rate, s->leg_rate, sizeof v->leg_rate);
  memcpy(v->gyro, s->gyro, sizeof v->gyro);
  twt_joints_of_state(s, v->leg_acc, v->steer_acc, &x.j);
  rc = estimate_geometry(e, v, s, &x);
  if (rc == TWB_OK && e->cfg.tyres_slide)
    twt__track_ground(e, v, s, &x);
  if (rc == TWB_OK)
    rc = estimate_margins(e, s, &x);
  t2 = now_ns();
  e->c.ns_estimate += t2 - t1;
  if (rc != TWB_OK) {
    e->c.model_errors++;
    return rc;
  }
  out->vehicle_id = s->vehicle_id;
  out->seq = ++v->est_seq;
  out->state_seq = s->seq;
  out->t_ns = s->t_ns;
  out->horizon = e->cfg.horizon;
  fill_geometry(&x, out);
  fill_margins(&x, out);
  t3 = now_ns();
  e->c.ns_margins += t3 - t2;
  rc = twt__predict(e, v, s, &x, out);
  t4 = now_ns();
  e->c.ns_predict += t4 - t3;
  if (rc != TWB_OK) {
    e->c.model_errors++;
    return rc;
  }
  e->c.estimates++;
  out->compute_ns = (int64_t)(t4 - t0);
  return TWB_OK;
}

void twt_engine_counters(const twt_engine *e, twt_counters *out, uint64_t *skipped)
{
  *out = e->c;
  if (skipped != NULL)
    *skipped = e->skipped;
}

size_t twt_engine_active(const twt_engine *e)
{
  return e->count;
}

size_t twt_engine_capacity(const twt_engine *e)
{
  return e->cap;
}

double twt_engine_contact_threshold(const twt_engine *e)
{
  return TWM_EST_LOAD_FRACTION * e->mass * e->chassis.gravity / 4.0;
}

void twt_counters_add(twt_counters *sum, const twt_counters *c)
{
  sum->samples += c->samples;
  sum->estimates += c->estimates;
  sum->rejected += c->rejected;
  for (int r = 0; r < TW_VAL_COUNT; r++)
    sum->rejected_by[r] += c->rejected_by[r];
  sum->model_errors += c->model_errors;
  sum->predictions += c->predictions;
  sum->reused += c->reused;
  sum->rest_shortcuts += c->rest_shortcuts;
  sum->vehicles += c->vehicles;
  sum->evicted += c->evicted;
  sum->ns_validate += c->ns_validate;
  sum->ns_estimate += c->ns_estimate;
  sum->ns_margins += c->ns_margins;
  sum->ns_predict += c->ns_predict;
}

static double clock_s(clockid_t id)
{
  struct timespec ts;
  return clock_gettime(id, &ts) == 0 ? (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec : NAN;
}

void twt_counters_print(const twt_counters *c, uint64_t skipped, size_t active, int stamped, FILE *f)
{
  double t_s = stamped ? clock_s(CLOCK_REALTIME) : NAN, cpu_s = stamped ? clock_s(CLOCK_PROCESS_CPUTIME_ID) : NAN;
  fputc('{', f);
  if (isfinite(t_s) && isfinite(cpu_s)) /* a clock that cannot be read leaves the line unstamped */
    fprintf(f, "\"t_s\":%.6f,\"cpu_s\":%.3f,", t_s, cpu_s);
  fprintf(f,
          "\"samples\":%llu,\"estimates\":%llu,\"rejected\":%llu,\"skipped\":%llu,\"model_errors\":%llu,"
          "\"predictions\":%llu,\"reused\":%llu,\"rest_shortcuts\":%llu,\"vehicles\":%llu,\"active_vehicles\":%zu,"
          "\"evicted\":%llu,"
          "\"ns_validate\":%llu,\"ns_estimate\":%llu,\"ns_margins\":%llu,\"ns_predict\":%llu,\"rejected_by\":{",
          (unsigned long long)c->samples, (unsigned long long)c->estimates, (unsigned long long)c->rejected,
          (unsigned long long)skipped, (unsigned long long)c->model_errors,
          (unsigned long long)c->predictions, (unsigned long long)c->reused, (unsigned long long)c->rest_shortcuts,
          (unsigned long long)c->vehicles, active, (unsigned long long)c->evicted, (unsigned long long)c->ns_validate,
          (unsigned long long)c->ns_estimate, (unsigned long long)c->ns_margins,
          (unsigned long long)c->ns_predict);
  for (int r = 1, first = 1; r < TW_VAL_COUNT; r++) {
    if (c->rejected_by[r] == 0)
      continue;
    fprintf(f, "%s\"%s\":%llu", first ? "" : ",", tw_val_name((tw_val_result)r),
            (unsigned long long)c->rejected_by[r]);
    first = 0;
  }
  fprintf(f, "}}\n");
  fflush(f);
}

void twt_engine_print_counters(const twt_engine *e, FILE *f)
{
  twt_counters_print(&e->c, e->skipped, e->count, 0, f);
}
