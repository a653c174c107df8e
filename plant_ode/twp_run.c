/* twp_run: the scenario runner shared by tiltwin-plant, the tests and the bench. */
#include "twp_run.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "twb_error.h"
#include "twm_chassis.h"
#include "twm_margins.h"
#include "twp_dds.h"
#include "twp_fault.h"
#include "twp_ground.h"
#include "twp_log.h"
#include "twp_ode.h"

#define MAX_EVENTS 8

typedef struct delayed {
  double release;           /* s, global time to publish it */
  double delay;             /* s */
  tiltwin_ChassisState st;
} delayed;

/* One scenario of the run, with what it is built from. */
typedef struct group {
  twp_scenario s;
  twm_chassis c;
  twp_ground *g;
} group;

typedef struct vslot {
  const group *grp;         /* its scenario */
  twp_vehicle *v;
  twp_faults faults;
  uint32_t id;
  long long start_step;     /* global step at which it starts */
  long long steps;          /* own steps taken */
  long long max_steps;
  int done;
  uint64_t seq;
  delayed *q;               /* ring of delayed state samples */
  int q_cap, q_head, q_n;
  int pending;              /* a command waits for its time */
  int64_t pending_t_ns;
  twp_command cmd;
  int64_t doomed_ns;        /* ns, start of the stretch of negative true dynamic energy margin
                               the vehicle is in; -1: none */
} vslot;

typedef struct run_ctx {
  const twp_run_opts *o;
  group *grp;               /* the scenarios, side by side on one clock */
  int ngrp;
  double step;              /* s, common ODE step */
  double rate;              /* Hz, common publish rate */
  vslot *veh;
  int n;
  int per;                  /* steps per sample */
  twp_log *log;
  twp_dds *dds;
  twp_run_stats st;
  char *err;
  size_t errlen;
} run_ctx;

void twp_run_opts_default(twp_run_opts *o)
{
  memset(o, 0, sizeof *o);
  o->use_dds = 1;
  o->realtime = 1;
  tw_dds_opts_default(&o->dds);
}

static double now_s(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void sleep_until(double wall)
{
  struct timespec ts;
  ts.tv_sec = (time_t)floor(wall);
  ts.tv_nsec = (long)((wall - floor(wall)) * 1e9);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR)
    ;
}

/* ------------------------------------------------------------ set-up */

static void apply_overrides(const twp_run_opts *o, twp_scenario *s)
{
  if (o->rate > 0.0)
    s->rate = o->rate;
  if (o->fleet > 0)
    s->fleet = o->fleet;
  if (o->duration > 0.0)
    s->duration = o->duration;
  if (o->have_seed)
    s->seed = o->seed;
}

/* The common clock: every scenario must share the first one's step and
 * rate, and the rate must divide the step rate. Returns 0 or TWB_EINVAL. */
static int check_clock(run_ctx *r, const twp_scenario *s)
{
  double per;
  if (r->ngrp == 1) {
    r->step = s->step;
    r->rate = s->rate;
  } else if (s->step != r->step || s->rate != r->rate) {
    snprintf(r->err, r->errlen, "%s: step %g s and rate %g Hz differ from the first scenario's (%g s, %g Hz)",
             s->path, s->step, s->rate, r->step, r->rate);
    return TWB_EINVAL;
  }
  per = 1.0 / (r->rate * r->step);
  r->per = (int)floor(per + 0.5);
  if (r->rate > 1000.0 || fabs(per - r->per) > 1e-6 || r->per < 1) {
    snprintf(r->err, r->errlen, "--rate %g: must be at most 1000 Hz and divide the step rate %g Hz", r->rate,
             1.0 / r->step);
    return TWB_EINVAL;
  }
  return 0;
}

/* Scenario path with its chassis and ground. Returns 0 or a TWB code with
 * the reason in r->err. */
static int load_group(run_ctx *r, const char *path, group *gr)
{
  int rc = twp_scenario_load(path, r->o->chassis, &gr->s, r->err, r->errlen);
  if (rc != 0)
    return rc;
  apply_overrides(r->o, &gr->s);
  r->ngrp++;
  if ((rc = check_clock(r, &gr->s)) != 0)
    return rc;
  if ((rc = twm_chassis_load(gr->s.chassis, &gr->c, r->err, r->errlen)) != 0) {
    char why[512];
    snprintf(why, sizeof why, "%s", r->err);
    if (r->o->chassis != NULL)
      snprintf(r->err, r->errlen, "--chassis: %s", why);
    else
      snprintf(r->err, r->errlen, "%s: field 'chassis': %s", gr->s.path, why);
    return rc;
  }
  return twp_ground_create(&gr->s.ground, &gr->g, r->err, r->errlen);
}

static int out_of_memory(run_ctx *r)
{
  snprintf(r->err, r->errlen, "out of memory");
  return TWB_ENOMEM;
}

static int load_inputs(run_ctx *r)
{
  int n = 1 + (r->o->more != NULL ? r->o->n_more : 0), rc;
  if ((r->grp = calloc((size_t)n, sizeof *r->grp)) == NULL)
    return out_of_memory(r);
  for (int i = 0; i < n; i++)
    if ((rc = load_group(r, i == 0 ? r->o->scenario : r->o->more[i - 1], &r->grp[i])) != 0)
      return rc;
  return 0;
}

static int make_queue(vslot *vs)
{
  double d = twp_faults_max_delay(&vs->grp->s);
  if (d <= 0.0)
    return 0;
  vs->q_cap = (int)ceil(d * vs->grp->s.rate) + 2;
  vs->q = calloc((size_t)vs->q_cap, sizeof *vs->q);
  return vs->q == NULL ? TWB_ENOMEM : 0;
}

/* The slot of vehicle id, or NULL. */
static vslot *find_vehicle(run_ctx *r, uint32_t id)
{
  for (int i = 0; i < r->n; i++)
    if (r->veh[i].id == id)
      return &r->veh[i];
  return NULL;
}

static int make_vehicle(run_ctx *r, const group *gr, int i)
{
  vslot *vs = &r->veh[r->n];
  int rc;
  vs->grp = gr;
  vs->id = gr->s.base_id + (uint32_t)i;
  vs->doomed_ns = -1;
  if (find_vehicle(r, vs->id) != NULL) {
    snprintf(r->err, r->errlen, "%s: vehicle id %u is already taken by another scenario of this run",
             gr->s.path, (unsigned)vs->id);
    return TWB_EINVAL;
  }
  vs->start_step = llround(i * gr->s.stagger / r->step);
  vs->max_steps = llround(gr->s.duration / r->step);
  rc = twp_vehicle_create(&gr->c, &gr->s, gr->g, vs->id, &vs->v, r->err, r->errlen);
  r->n++;
  if (rc != 0)
    return rc;
  if (make_queue(vs) != 0)
    return out_of_memory(r);
  twp_faults_init(&vs->faults, &gr->s, vs->id);
  return 0;
}

static int make_fleet(run_ctx *r)
{
  int total = 0, rc;
  for (int g = 0; g < r->ngrp; g++)
    total += r->grp[g].s.fleet;
  if ((r->veh = calloc((size_t)total, sizeof *r->veh)) == NULL)
    return out_of_memory(r);
  for (int g = 0; g < r->ngrp; g++)
    for (int i = 0; i < r->grp[g].s.fleet; i++)
      if ((rc = make_vehicle(r, &r->grp[g], i)) != 0)
        return rc;
  return 0;
}

static int open_outputs(run_ctx *r)
{
  int rc;
  if (r->o->log_path != NULL && (rc = twp_log_open(r->o->log_path, &r->log, r->err, r->errlen)) != 0)
    return rc;
  if (r->o->use_dds && (rc = twp_dds_open(&r->o->dds, &r->dds, r->err, r->errlen)) != 0)
    return rc;
  return 0;
}

static void teardown(run_ctx *r)
{
  twp_dds_close(r->dds);
  if (twp_log_close(r->log) != 0 && r->err[0] == '\0')
    snprintf(r->err, r->errlen, "%s: writing the log failed", r->o->log_path);
  for (int i = 0; i < r->n; i++) {
    twp_vehicle_destroy(r->veh[i].v);
    free(r->veh[i].q);
  }
  free(r->veh);
  for (int g = 0; g < r->ngrp; g++)
    twp_ground_destroy(r->grp[g].g);
  free(r->grp);
}

/* ------------------------------------------------------------ publishing */

static int64_t to_ns(double t)
{
  return (int64_t)llround(t * 1e9);
}

static int publish_state(run_ctx *r, const tiltwin_ChassisState *st, double delay)
{
  int rc;
  r->st.samples++;
  if (r->log != NULL)
    twp_log_state(r->log, st, delay);
  if (r->dds != NULL && (rc = twp_dds_write_state(r->dds, st)) != 0) {
    snprintf(r->err, r->errlen, "writing ChassisState of vehicle %u failed", (unsigned)st->vehicle_id);
    return rc;
  }
  return 0;
}

static int release_delayed(run_ctx *r, vslot *vs, double T)
{
  while (vs->q_n > 0 && vs->q[vs->q_head].release <= T + 1e-12) {
    delayed *d = &vs->q[vs->q_head];
    int rc = publish_state(r, &d->st, d->delay);
    if (rc == 0 && r->o->on_late != NULL)
      r->o->on_late(r->o->user, &d->st, to_ns(d->release));
    vs->q_head = (vs->q_head + 1) % vs->q_cap;
    vs->q_n--;
    if (rc != 0)
      return rc;
  }
  return 0;
}

/* The state goes out now, later (delay fault) or never (drop fault). */
static int route_state(run_ctx *r, vslot *vs, const tiltwin_ChassisState *st, double T, int *published)
{
  double delay = twp_faults_delay(&vs->faults);
  *published = 0;
  if (twp_faults_drop(&vs->faults))
    return 0;
  if (delay <= 0.0 || vs->q == NULL) {
    *published = 1;
    return publish_state(r, st, 0.0);
  }
  if (vs->q_n == vs->q_cap) /* cannot happen with the ring sized for the largest delay; stay bounded */
    release_delayed(r, vs, INFINITY);
  vs->q[(vs->q_head + vs->q_n) % vs->q_cap] = (delayed){T + delay, delay, *st};
  vs->q_n++;
  return 0;
}

static int sample(run_ctx *r, vslot *vs, double T)
{
  tiltwin_ChassisState st;
  tiltwin_PlantTruth tr;
  int published, rc;
  memset(&st, 0, sizeof st);
  memset(&tr, 0, sizeof tr);
  twp_vehicle_sense(vs->v, &st, &tr);
  st.vehicle_id = tr.vehicle_id = vs->id;
  st.seq = tr.seq = ++vs->seq;
  st.t_ns = tr.t_ns = to_ns(T);
  tr.active_faults = twp_faults_active(&vs->faults);
  twp_faults_apply(&vs->faults, &st);
  if ((rc = route_state(r, vs, &st, T, &published)) != 0)
    return rc;
  if (fabs(tr.tilt_angle) >= TWM_FOOTPRINT_ROLL_MAX) /* rolled so far that the footprint margins lose their meaning */
    ;
  else if (tr.dyn_energy_margin >= 0.0) /* NaN (no load on the wheels: falling) leaves it */
    vs->doomed_ns = -1;
  else if (tr.dyn_energy_margin < 0.0 && vs->doomed_ns < 0)
    vs->doomed_ns = tr.t_ns;
  if (r->log != NULL)
    twp_log_truth(r->log, &tr, twp_vehicle_table_tilt(vs->v));
  if (r->dds != NULL && (rc = twp_dds_write_truth(r->dds, &tr)) != 0) {
    snprintf(r->err, r->errlen, "writing PlantTruth of vehicle %u failed", (unsigned)vs->id);
    return rc;
  }
  if (r->o->on_sample != NULL)
    r->o->on_sample(r->o->user, published ? &st : NULL, &tr, vs->v);
  return 0;
}

/* ------------------------------------------------------------ stepping */

static int update_faults(run_ctx *r, vslot *vs, double T)
{
  twp_fault_event ev[MAX_EVENTS];
  int n, rc = twp_faults_update(&vs->faults, vs->v, twp_vehicle_time(vs->v), ev, MAX_EVENTS, &n);
  if (rc != 0) {
    snprintf(r->err, r->errlen, "vehicle %u: applying a fault failed", (unsigned)vs->id);
    return rc;
  }
  for (int i = 0; r->log != NULL && i < n; i++)
    twp_log_fault(r->log, vs->id, to_ns(T), &vs->grp->s.fault[ev[i].index], ev[i].index, ev[i].start);
  return 0;
}

/* Logs the episode events the vehicle queued in its last step (time T, s). */
static void log_episodes(run_ctx *r, vslot *vs, double T)
{
  twp_vehicle_event ev[TWP_EV_KINDS * 4];
  int n = twp_vehicle_events(vs->v, ev, TWP_EV_KINDS * 4);
  for (int i = 0; r->log != NULL && i < n; i++)
    twp_log_episode(r->log, vs->id, to_ns(T), &ev[i]);
}

/* The vehicle's run ends at T (s) for why: its open episodes end, then the
 * event, and its instance is disposed. */
static int finish(run_ctx *r, vslot *vs, double T, const char *why)
{
  int rc;
  vs->done = 1;
  twp_vehicle_end_episodes(vs->v);
  log_episodes(r, vs, T);
  if (r->log != NULL)
    twp_log_event(r->log, vs->id, to_ns(T), why);
  if (r->dds != NULL && (rc = twp_dds_dispose(r->dds, vs->id)) != 0) {
    snprintf(r->err, r->errlen, "disposing vehicle %u failed", (unsigned)vs->id);
    return rc;
  }
  return 0;
}

static int tick(run_ctx *r, vslot *vs, long long N)
{
  double h = r->step, T = (double)(N + 1) * h;
  int rc, tipped;
  if (vs->pending && to_ns(T - h) >= vs->pending_t_ns) {
    twp_vehicle_command(vs->v, &vs->cmd);
    vs->pending = 0;
    /* Logged: who commanded the machine is a safety question (docs/security.md). */
    if (r->log != NULL && (rc = twp_log_event(r->log, vs->id, to_ns(T - h), "command")) != 0)
      return rc;
  }
  if ((rc = update_faults(r, vs, T - h)) != 0)
    return rc;
  rc = twp_vehicle_step(vs->v);
  if (rc < 0) {
    snprintf(r->err, r->errlen, "vehicle %u: the ODE step at t = %.3f s failed", (unsigned)vs->id, T - h);
    return rc;
  }
  tipped = rc == TWP_STEP_TIPPED;
  log_episodes(r, vs, T);
  r->st.steps++;
  vs->steps++;
  if ((rc = release_delayed(r, vs, T)) != 0)
    return rc;
  if (vs->steps % r->per == 0 || vs->steps >= vs->max_steps || tipped)
    if ((rc = sample(r, vs, T)) != 0)
      return rc;
  if (tipped) {
    r->st.tipped++;
    /* Told in hindsight: the first instant the true dynamic energy margin
     * stayed negative until the tip-over, when it became inevitable. */
    if (r->log != NULL && vs->doomed_ns >= 0)
      twp_log_event(r->log, vs->id, vs->doomed_ns, "tip_inevitable");
    return finish(r, vs, T, "tipover");
  }
  return vs->steps >= vs->max_steps ? finish(r, vs, T, "finish") : 0;
}

/* ------------------------------------------------------------ commands */

static void to_command(const tiltwin_ActuatorCommand *a, twp_command *c)
{
  for (int k = 0; k < 4; k++) {
    c->leg_mode[k] = (int)a->leg_mode[k];
    c->leg_target[k] = a->leg_target[k];
    c->drive_torque[k] = a->drive_torque[k];
  }
  c->steer_mode = (int)a->steer_mode;
  c->steer_target = a->steer_target;
}

static int command_ok(const tiltwin_ActuatorCommand *a)
{
  int ok = a->steer_mode >= tiltwin_ACT_HOLD && a->steer_mode <= tiltwin_ACT_ACCEL;
  for (int k = 0; k < 4; k++)
    ok = ok && a->leg_mode[k] >= tiltwin_ACT_HOLD && a->leg_mode[k] <= tiltwin_ACT_ACCEL;
  return ok;
}

static int poll_commands(run_ctx *r)
{
  tiltwin_ActuatorCommand a;
  int rc;
  while ((rc = twp_dds_take_command(r->dds, &a, r->err, r->errlen)) == 1) {
    vslot *vs = find_vehicle(r, a.vehicle_id);
    if (vs == NULL)
      continue;
    if (!command_ok(&a)) {
      fprintf(stderr, "tiltwin-plant: vehicle %u: command with an unknown actuator mode ignored\n",
              (unsigned)a.vehicle_id);
      continue;
    }
    to_command(&a, &vs->cmd);
    vs->pending = 1;
    vs->pending_t_ns = a.t_ns;
  }
  return rc;
}

/* ------------------------------------------------------------ the loop */

static int step_fleet(run_ctx *r, long long N, int *active)
{
  *active = 0;
  for (int i = 0; i < r->n; i++) {
    vslot *vs = &r->veh[i];
    int rc;
    if (vs->done)
      continue;
    *active = 1;
    if (N < vs->start_step)
      continue;
    if ((rc = tick(r, vs, N)) != 0)
      return rc;
  }
  return 0;
}

static int main_loop(run_ctx *r)
{
  double wall0 = now_s(), h = r->step;
  int active = 1, rc = 0;
  long long N;
  if (r->o->service != NULL && twb_service_ready(r->o->service) != 0)
    fprintf(stderr, "tiltwin-plant: systemd's notification socket refused READY=1\n");
  for (N = 0; active; N++) {
    if (r->o->stop != NULL && *r->o->stop)
      break;
    if ((rc = step_fleet(r, N, &active)) != 0)
      break;
    if ((N + 1) % r->per != 0)
      continue;
    if (r->o->service != NULL)
      twb_service_alive(r->o->service);
    if (r->dds != NULL && (rc = poll_commands(r)) != 0)
      break;
    if (r->o->realtime)
      sleep_until(wall0 + (double)(N + 1) * h);
  }
  if (r->o->service != NULL)
    twb_service_stopping(r->o->service);
  r->st.sim_time = (double)N * h;
  r->st.wall_time = now_s() - wall0;
  return rc;
}

/* The run's result for the set-up's code rc: a scenario, chassis, option
 * or log path it rejects is bad input; lacking memory or DDS is a failure. */
static int setup_result(int rc)
{
  if (rc == 0)
    return TWP_RUN_OK;
  return rc == TWB_ENOMEM || rc == TWB_EDDS ? TWP_RUN_FAILED : TWP_RUN_BADINPUT;
}

int twp_run(const twp_run_opts *o, twp_run_stats *stats, char *err, size_t errlen)
{
  run_ctx r;
  int rc, result;
  memset(&r, 0, sizeof r);
  r.o = o;
  r.err = err;
  r.errlen = errlen;
  if (errlen > 0)
    err[0] = '\0';
  if (twp_ode_init() != 0) {
    snprintf(err, errlen, "cannot initialise ODE");
    return TWP_RUN_FAILED;
  }
  if ((rc = load_inputs(&r)) == 0 && (rc = make_fleet(&r)) == 0 && (rc = open_outputs(&r)) == 0)
    result = main_loop(&r) == 0 ? TWP_RUN_OK : TWP_RUN_FAILED; /* anything failing while running */
  else
    result = setup_result(rc);
  teardown(&r);
  twp_ode_close();
  if (result == TWP_RUN_OK && err[0] != '\0')
    result = TWP_RUN_FAILED;
  if (stats != NULL)
    *stats = r.st;
  return result;
}
