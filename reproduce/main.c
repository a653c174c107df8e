/* tiltwin-reproduce: the source paper's nine situations (three series of
 * three), our ODE plant standing in for its ADAMS runs beside our analytic
 * model about the tilting side's edge (CVODE and the paper's 0.1 s fixed
 * step) and beside the twin engine as it runs; prints one table and writes
 * it as JSON (docs/reproduction.md). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sys/stat.h>

#include <cjson/cJSON.h>

#include "trp_excursion.h"
#include "trp_model.h"
#include "trp_plot.h"
#include "twm_chassis.h"
#include "twb_error.h"
#include "twm_tilt.h"
#include "twp_run.h"
#include "twp_scenario.h"
#include "twt_engine.h"

#define NSIT 9
#define NSERIES 3
#define NMETHOD 2
#define DEG 0.017453292519943295 /* rad per degree */

/* Onset of the obstacle strike: the outward tilt rate first above 1 deg/s.
 * Rolling on level ground the plant's tilt rate stays below 1e-5 deg/s;
 * the strike drives it to tens of deg/s within 0.1 s, so any threshold in
 * between finds the same excursion; 1 deg/s is far from both. */
#define ONSET_RATE (1.0 * DEG)
/* --quick simulates the first 2 s of each situation (the excursion of every
 * paper_* scenario peaks before 1 s); the full run is the scenario's. */
#define QUICK_DURATION 2.0
/* Model trajectory: the most samples the engine keeps (64), spaced a
 * quarter of the paper's 0.1 s step so that the fixed-step method's step
 * ends are samples; the horizon this gives (1.575 s) is five times the
 * plant's time from the start of the free tilt to its peak (about 0.3 s). */
#define MODEL_NOUT 64
#define MODEL_SPACING 0.025
#define MODEL_HORIZON (MODEL_SPACING * (MODEL_NOUT - 1))
/* The figures' model curves: 64 samples 0.01 s apart (the fixed step's
 * ends fall on samples), twice the plant's free tilt. */
#define PLOT_HORIZON (0.01 * (MODEL_NOUT - 1))

/* One situation of the paper and the paper's numbers for it (its "Result
 * comparison" section and Table 1). NAN: the paper gives no number. */
typedef struct situation {
  const char *name;     /* our label */
  const char *file;     /* scenario file in the scenarios directory */
  int series;           /* 1..3 */
  const char *wording;  /* the paper's wording */
  double adams_accel;   /* deg/s^2, paper's ADAMS average angular acceleration */
  double adams_peak;    /* deg, paper's ADAMS maximum tilting angle */
  double calc_accel;    /* deg/s^2, paper's calculated (dynamic analysis) */
  double calc_peak;     /* deg, paper's calculated */
  double adams_change;  /* %, paper's Table 1 change rate, signed (NAN for the base) */
  double calc_change;   /* %, same, calculation */
} situation;

static const situation SIT[NSIT] = {
  {"none", "paper_obstacle.json", 1, "tilting without adjustment", 133.72, -13.57, 126.44, -10.19, NAN, NAN},
  {"tilt_lift", "paper_tilt_lift.json", 1, "lifting the tilting-side legs at 60 deg/s^2", 146.41, -12.63, 136.10,
   -9.12, 9.49, 7.64},
  {"tilt_shorten", "paper_tilt_shorten.json", 1, "shortening the tilting-side legs at 60 deg/s^2", 122.5, -14.84,
   112.10, -11.55, -8.39, -11.34},
  {"none", "paper_obstacle.json", 2, "tilting without adjustment", 133.72, -13.57, 126.44, -10.19, NAN, NAN},
  {"other_lift", "paper_other_lift.json", 2, "lifting the other-side legs at 60 deg/s^2", 128.97, -13.77, 121.35,
   -10.32, -3.55, -4.03},
  {"other_shorten", "paper_other_shorten.json", 2, "shortening the other-side legs at 60 deg/s^2", 136.81, -13.38,
   130.45, -10.13, 2.31, 3.17},
  {"none", "paper_obstacle.json", 3, "tilting without adjustment", 133.72, -13.57, 126.44, -10.19, NAN, NAN},
  {"steer_toward", "paper_steer_toward.json", 3, "turning to the tilting side at 30 deg/s^2", 139.03, -13.32,
   136.55, -9.44, 3.91, 8.0},
  {"steer_away", "paper_steer_away.json", 3, "turning off the tilting side at 30 deg/s^2", 124.08, -14.69, 115.48,
   -10.93, -7.21, -8.67},
};

/* The paper's "average error of the change rate between simulation and
 * calculation" per series, %. */
static const double PAPER_SERIES_ERROR[NSERIES] = {2.4, 0.67, 2.75};

static const int METHOD[NMETHOD] = {TWM_TILT_CVODE, TWM_TILT_FIXED};
static const char *const METHOD_KEY[NMETHOD + 1] = {"model_cvode", "model_fixed", "twin_engine"};

typedef struct options {
  const char *out;       /* output directory or NULL */
  const char *dir;       /* scenarios directory */
  int quick;             /* 1: QUICK_DURATION per situation */
  int plots;             /* 1: draw the figures with gnuplot (when out is set) */
} options;

/* What one plant run gave. */
typedef struct plant_result {
  twp_scenario sc;               /* the scenario as loaded */
  twm_chassis chassis;           /* its chassis */
  double duration;               /* s, simulated per situation */
  int tipped;                    /* the plant tipped over */
  trp_excursion x;               /* the first excursion (outward positive) */
  double t_contact;              /* s, obstacle contact (onset) */
  double run_peak;               /* rad, largest outward tilt of the whole run (later excursions too) */
  double t_vehicle;              /* s, vehicle time of the free-tilt start (schedule clock) */
  tiltwin_ChassisState start;    /* the sensor state at the free-tilt start */
  int start_contact[4];          /* wheels touching the ground then (PlantTruth) */
  int scan_n;                    /* published samples from contact to peak fed to the twin engine */
  int scan_tracking;             /* ... from which it predicted this excursion */
  int scan_stance;               /* ... which it took for a stance */
  trp_sample *trace;             /* every sample of the run (outward positive), owned */
  int trace_n;
} plant_result;

/* What one model run gave, outward positive about its critical edge. */
typedef struct model_result {
  int edge[2];          /* wheels of the critical edge (from, to) */
  int roll_sign;        /* +1: outward over that edge is a positive roll (to the right), -1: to the left */
  double tilt0;         /* rad, tilt about the edge at the start */
  double rate0;         /* rad/s, tilt rate about the edge at the start */
  double peak;          /* rad, predicted peak tilt, absolute (like tilt0) */
  double stance_peak;   /* rad, the engine's peak_tilt field: relative to the stance through its
                           contacts (NAN for the side model) */
  int tracks;           /* 1: the prediction is about an edge on the tilting side and the tilt rises */
  double t_peak;        /* s after the start */
  double avg_accel;     /* rad/s^2, rate0 / t_peak */
  int tips;             /* predicted to tip over within the horizon */
  int stance;           /* twin engine: it took the state for a stance (no tilt to predict) */
  int in_contact[4];    /* twin engine: wheels it estimated loaded */
  double leg_acc[4];    /* rad/s^2, prescribed leg accelerations given to the model */
  double steer_acc;     /* rad/s^2, prescribed steering acceleration */
  int trace_n;          /* side model: trajectory for the figures (PLOT_HORIZON) */
  twm_tilt_sample trace[TWM_TILT_MAXOUT];
} model_result;

/* Results of a row: model[0..NMETHOD-1] the model about the tilting side's
 * edge by method, model[TWIN] the twin engine as it runs (its own edge). */
#define TWIN NMETHOD
typedef struct row {
  const situation *sit;
  plant_result *plant;      /* shared between rows of the same scenario */
  model_result model[NMETHOD + 1];
} row;

/* ------------------------------------------------------------ arguments */

static void usage(FILE *f)
{
  fprintf(f, "usage: tiltwin-reproduce [--out DIR] [--scenarios DIR] [--quick] [--no-plots]\n"
             "  --out DIR     write reproduce.json, table.md, runs/*.csv, figures.gp and the figures\n"
             "                fig7_tilting_side.png, fig8_other_side.png, fig9_steering.png into DIR\n"
             "  --scenarios   the folder of the paper_*.json scenarios (default: the source tree's)\n"
             "  --quick       simulate the first 2 s of each situation (the excursion peaks before 1 s)\n"
             "  --no-plots    write everything but the figures (no gnuplot needed)\n");
}

static int parse_args(int argc, char **argv, options *o)
{
  o->out = NULL;
  o->dir = TILTWIN_SOURCE_CONFIG "/scenarios";
  o->quick = 0;
  o->plots = 1;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "--quick") == 0) {
      o->quick = 1;
    } else if (strcmp(a, "--no-plots") == 0) {
      o->plots = 0;
    } else if (strcmp(a, "--out") == 0 || strcmp(a, "--scenarios") == 0) {
      if (i + 1 >= argc || argv[i + 1][0] == '\0') {
        fprintf(stderr, "tiltwin-reproduce: %s needs a value\n", a);
        return -1;
      }
      *(a[2] == 'o' ? &o->out : &o->dir) = argv[++i];
    } else if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      usage(stdout);
      exit(0);
    } else {
      fprintf(stderr, "tiltwin-reproduce: unknown argument '%s'\n", a);
      usage(stderr);
      return -1;
    }
  }
  return 0;
}

/* ------------------------------------------------------------ plant */

typedef struct collector collector;
static int scan_engine(const collector *c, plant_result *p);

/* Collects the plant's samples: tilt outward positive, the sensor state and
 * the vehicle's clock of each. */
struct collector {
  int side;                  /* +1: tilting left (negative roll), -1: right */
  int n, cap, oom;
  trp_sample *s;
  tiltwin_ChassisState *st;
  double *tv;                /* s, vehicle time */
  unsigned char *contact;    /* bit k: wheel k touches (PlantTruth.in_contact) */
};

static int collector_grow(collector *c)
{
  int cap = c->cap ? 2 * c->cap : 1024;
  trp_sample *s = realloc(c->s, (size_t)cap * sizeof *s);
  if (s == NULL)
    return -1;
  c->s = s;
  tiltwin_ChassisState *st = realloc(c->st, (size_t)cap * sizeof *st);
  if (st == NULL)
    return -1;
  c->st = st;
  double *tv = realloc(c->tv, (size_t)cap * sizeof *tv);
  if (tv == NULL)
    return -1;
  c->tv = tv;
  unsigned char *ct = realloc(c->contact, (size_t)cap * sizeof *ct);
  if (ct == NULL)
    return -1;
  c->contact = ct;
  c->cap = cap;
  return 0;
}

static void collector_free(collector *c)
{
  free(c->s);
  free(c->st);
  free(c->tv);
  free(c->contact);
}

static void on_sample(void *user, const tiltwin_ChassisState *st, const tiltwin_PlantTruth *tr, const twp_vehicle *v)
{
  collector *c = user;
  if (st == NULL || c->oom)
    return;
  if (c->n == c->cap && collector_grow(c) != 0) {
    c->oom = 1;
    return;
  }
  /* Plant roll is positive with the left side up (tilting right). */
  c->s[c->n].t = (double)tr->t_ns * 1e-9;
  c->s[c->n].tilt = -c->side * tr->tilt_angle;
  c->s[c->n].rate = -c->side * tr->tilt_rate;
  c->st[c->n] = *st;
  c->tv[c->n] = twp_vehicle_time(v);
  c->contact[c->n] = 0;
  for (int k = 0; k < 4; k++)
    c->contact[c->n] |= (unsigned char)(tr->in_contact[k] ? 1u << k : 0u);
  c->n++;
}

/* Sample rate: every ODE step, at most 1000 Hz (twp_run's limit). */
static double sample_rate(double step)
{
  double k = ceil(1.0 / (1000.0 * step) - 1e-9);
  return 1.0 / ((k < 1.0 ? 1.0 : k) * step);
}

/* Loads the scenario and its chassis. Returns 0 or 2 (bad file, said on stderr). */
static int load_inputs(const char *path, plant_result *p)
{
  char err[600];
  if (twp_scenario_load(path, NULL, &p->sc, err, sizeof err) != 0) {
    fprintf(stderr, "tiltwin-reproduce: %s\n", err);
    return 2;
  }
  if (twm_chassis_load(p->sc.chassis, &p->chassis, err, sizeof err) != 0) {
    fprintf(stderr, "tiltwin-reproduce: %s\n", err);
    return 2;
  }
  return 0;
}

/* Finds the excursion in the collected samples and keeps its start state.
 * Returns 0 or 1 (said on stderr). */
static int analyse_plant(const collector *c, plant_result *p)
{
  int rc = trp_excursion_find(c->s, c->n, ONSET_RATE, &p->x);
  if (rc != 0) {
    fprintf(stderr, "tiltwin-reproduce: %s: plant: %s\n", p->sc.path, twb_strerror(rc));
    return 1;
  }
  p->t_contact = c->s[p->x.contact].t;
  p->run_peak = c->s[0].tilt;
  for (int i = 1; i < c->n; i++)
    p->run_peak = fmax(p->run_peak, c->s[i].tilt);
  p->t_vehicle = c->tv[p->x.start];
  p->start = c->st[p->x.start];
  for (int k = 0; k < 4; k++)
    p->start_contact[k] = (c->contact[p->x.start] >> k) & 1u;
  return 0;
}

/* Runs the plant of the scenario at path without DDS as fast as it goes.
 * Returns 0, 1 (simulation failed) or 2 (bad input); said on stderr. */
static int run_plant(const char *path, int quick, plant_result *p)
{
  twp_run_opts o;
  twp_run_stats stats;
  collector c = {0};
  char err[600];
  int rc = load_inputs(path, p);
  if (rc != 0)
    return rc;
  c.side = p->sc.tilting_side;
  twp_run_opts_default(&o);
  o.scenario = path;
  o.use_dds = 0;
  o.realtime = 0;
  o.fleet = 1;
  o.rate = sample_rate(p->sc.step);
  o.duration = quick ? fmin(QUICK_DURATION, p->sc.duration) : 0.0;
  p->duration = quick ? o.duration : p->sc.duration;
  o.on_sample = on_sample;
  o.user = &c;
  rc = twp_run(&o, &stats, err, sizeof err);
  if (rc != TWP_RUN_OK) {
    fprintf(stderr, "tiltwin-reproduce: %s: plant: %s\n", path, err);
    goto free_samples;
  }
  if (c.oom) {
    fprintf(stderr, "tiltwin-reproduce: %s: out of memory for the samples\n", path);
    rc = 1;
    goto free_samples;
  }
  p->tipped = stats.tipped > 0;
  rc = analyse_plant(&c, p);
  if (rc == 0)
    rc = scan_engine(&c, p);
  p->trace = c.s; /* the run's history is kept for the CSV and the figures */
  p->trace_n = c.n;
  c.s = NULL;
free_samples:
  collector_free(&c);
  return rc;
}

/* ------------------------------------------------------------ model */

/* The scenario's prescribed accelerations in force at vehicle time t as an
 * ActuatorCommand (joints without an acceleration action hold). */
static void command_at(const twp_scenario *sc, double t, uint32_t id, tiltwin_ActuatorCommand *cmd)
{
  memset(cmd, 0, sizeof *cmd);
  cmd->vehicle_id = id;
  for (int k = 0; k < 4; k++)
    cmd->leg_mode[k] = tiltwin_ACT_HOLD;
  cmd->steer_mode = tiltwin_ACT_HOLD;
  for (int i = 0; i < sc->n_actions; i++) {
    const twp_action *a = &sc->action[i];
    if (a->mode != TWP_MODE_ACCEL || t < a->t || t >= a->t + a->duration)
      continue;
    if (a->target == TWP_ACT_STEER) {
      cmd->steer_mode = tiltwin_ACT_ACCEL;
      cmd->steer_target = a->value;
    }
    for (int k = 0; k < 4 && a->target == TWP_ACT_LEG; k++)
      if (a->mask & (1u << k)) {
        cmd->leg_mode[k] = tiltwin_ACT_ACCEL;
        cmd->leg_target[k] = a->value;
      }
  }
}

/* +1 when tipping outward over the estimate's critical edge rolls the front
 * frame positively (to the right), -1 when to the left: the sign of the tip
 * axis axis_dir (outward tilt is right-handed about it) along the machine's
 * forward direction (front minus rear contacts). */
static int roll_sign_of(const tiltwin_TwinEstimate *e)
{
  double d = 0.0;
  for (int i = 0; i < 3; i++)
    d += e->axis_dir[i] * (e->contact[0][i] + e->contact[1][i] - e->contact[2][i] - e->contact[3][i]);
  return d >= 0.0 ? 1 : -1;
}

/* Peak of the engine's trajectory (absolute, like its tilt_angle): the
 * largest sample; for a smooth solution (CVODE) refined by the parabola
 * through it and its neighbours. The fixed step's samples are linear
 * between step ends, which fall on samples (MODEL_SPACING divides 0.1 s),
 * so there the largest sample is the peak. */
static double trajectory_peak(const tiltwin_TwinEstimate *e, int smooth)
{
  const tiltwin_TiltPoint *p = e->trajectory._buffer;
  uint32_t n = e->trajectory._length, k = 0;
  double y0, y1, y2, den;
  for (uint32_t i = 1; i < n; i++)
    if (p[i].angle > p[k].angle)
      k = i;
  if (!smooth || k == 0 || k + 1 >= n)
    return p[k].angle;
  y0 = p[k - 1].angle;
  y1 = p[k].angle;
  y2 = p[k + 1].angle;
  den = y0 - 2.0 * y1 + y2; /* < 0 at a strict maximum */
  return den < 0.0 ? y1 - (y0 - y2) * (y0 - y2) / (8.0 * den) : y1;
}

/* The prescribed accelerations of a command (ACT_ACCEL targets, else 0). */
static void accels_of(const tiltwin_ActuatorCommand *cmd, model_result *m)
{
  for (int k = 0; k < 4; k++)
    m->leg_acc[k] = cmd->leg_mode[k] == tiltwin_ACT_ACCEL ? cmd->leg_target[k] : 0.0;
  m->steer_acc = cmd->steer_mode == tiltwin_ACT_ACCEL ? cmd->steer_target : 0.0;
}

static void no_prediction(model_result *m)
{
  m->peak = m->stance_peak = m->t_peak = m->avg_accel = NAN;
  m->tips = 0;
  m->tracks = 0;
}

static void fill_engine(const tiltwin_TwinEstimate *est, int tilting_side, model_result *m)
{
  int n = est->polygon_n, ce = est->critical_edge;
  m->edge[0] = est->polygon[ce];
  m->edge[1] = est->polygon[(ce + 1) % n];
  m->roll_sign = roll_sign_of(est);
  m->tilt0 = est->tilt_angle;
  m->rate0 = est->tilt_rate;
  m->peak = trajectory_peak(est, 1);
  m->stance_peak = est->peak_tilt;
  m->t_peak = est->time_to_peak;
  m->avg_accel = m->t_peak > 0.0 ? m->rate0 / m->t_peak : NAN;
  m->tips = est->tips_over;
  m->tracks = m->roll_sign == -tilting_side && m->t_peak > 0.0;
  for (int k = 0; k < 4; k++)
    m->in_contact[k] = est->in_contact[k];
}

/* Feeds the plant's free-tilt start state to a fresh twin engine (CVODE,
 * as the twin runs) with the situation's prescribed accelerations; the
 * engine picks its own tilt edge. A state the model cannot use or a stance
 * is a result (no prediction), not a failure. Returns 0 or 1 (said on stderr). */
static int run_engine_at(const plant_result *p, const tiltwin_ChassisState *st, double t_vehicle, model_result *m)
{
  twt_config cfg = twt_default_config();
  twt_engine *e;
  twt_counters cnt;
  tiltwin_ActuatorCommand cmd;
  tiltwin_TwinEstimate est;
  tiltwin_TiltPoint traj[tiltwin_MAX_PRED];
  int rc;
  cfg.predict_every = 0.0;
  cfg.horizon = MODEL_HORIZON;
  cfg.nout = MODEL_NOUT;
  cfg.log = stderr;
  if ((rc = twt_engine_create(&p->chassis, &cfg, &e)) != TWB_OK) {
    fprintf(stderr, "tiltwin-reproduce: twin engine: %s\n", twb_strerror(rc));
    return 1;
  }
  command_at(&p->sc, t_vehicle, st->vehicle_id, &cmd);
  accels_of(&cmd, m);
  memset(&est, 0, sizeof est);
  est.trajectory._buffer = traj;
  est.trajectory._maximum = tiltwin_MAX_PRED;
  if ((rc = twt_engine_command(e, &cmd)) == TWB_OK)
    rc = twt_engine_process(e, st, &est);
  twt_engine_counters(e, &cnt, NULL);
  twt_engine_destroy(e);
  if (rc > 0 || rc == TWB_ENOMEM) {
    fprintf(stderr, "tiltwin-reproduce: %s: twin engine: %s\n", p->sc.path,
            rc > 0 ? "the validator refused the start state" : twb_strerror(rc));
    return 1;
  }
  no_prediction(m);
  if (rc == TWB_OK)
    fill_engine(&est, p->sc.tilting_side, m);
  m->stance = rc == TWB_OK && cnt.predictions == 0;
  if (m->stance)
    m->tracks = 0; /* no tilt predicted */
  return 0;
}

/* The twin engine on the free-tilt start state. */
static int run_engine(const plant_result *p, model_result *m)
{
  return run_engine_at(p, &p->start, p->t_vehicle, m);
}

/* The twin engine on every published sample (the scenario's rate) from the
 * contact to the peak, each fed to a fresh engine: how many of them it
 * predicts this excursion from (tracks) or takes for a stance. Returns 0
 * or 1 (said on stderr). */
static int scan_engine(const collector *c, plant_result *p)
{
  int every = (int)lround(1.0 / (p->sc.rate * (c->s[1].t - c->s[0].t)));
  model_result m;
  p->scan_n = p->scan_tracking = p->scan_stance = 0;
  for (int i = p->x.contact; i < c->n && c->s[i].t < p->x.t_peak; i += every > 0 ? every : 1) {
    memset(&m, 0, sizeof m);
    if (run_engine_at(p, &c->st[i], c->tv[i], &m) != 0)
      return 1;
    p->scan_n++;
    p->scan_tracking += m.tracks;
    p->scan_stance += m.stance;
  }
  return 0;
}

static int side_run(const plant_result *p, twm_tilt_solver *sol, const trp_model_in *in, trp_model_out *out)
{
  int rc = trp_model_side(sol, in, out);
  if (rc != TWB_OK)
    fprintf(stderr, "tiltwin-reproduce: %s: model: %s\n", p->sc.path, twb_strerror(rc));
  return rc == TWB_OK ? 0 : 1;
}

/* The model about the tilting side's edge (trp_model) by method: its
 * numbers, and its trajectory again over PLOT_HORIZON for the figures.
 * Returns 0 or 1 (said on stderr). */
static int run_side_model(const plant_result *p, twm_tilt_solver *sol, int method, model_result *m)
{
  tiltwin_ActuatorCommand cmd;
  trp_model_in in;
  trp_model_out out;
  command_at(&p->sc, p->t_vehicle, p->start.vehicle_id, &cmd);
  accels_of(&cmd, m);
  in.chassis = &p->chassis;
  in.state = &p->start;
  memcpy(in.leg_acc, m->leg_acc, sizeof in.leg_acc);
  in.steer_acc = m->steer_acc;
  in.side = p->sc.tilting_side;
  in.method = method;
  in.horizon = MODEL_HORIZON;
  in.nout = MODEL_NOUT;
  if (side_run(p, sol, &in, &out) != 0)
    return 1;
  m->edge[0] = out.wheel_a;
  m->edge[1] = out.wheel_b;
  m->roll_sign = -p->sc.tilting_side;
  m->tilt0 = out.phi0;
  m->rate0 = out.rate0;
  m->peak = out.peak;
  m->stance_peak = NAN;
  m->t_peak = out.t_peak;
  m->avg_accel = out.t_peak > 0.0 ? out.rate0 / out.t_peak : NAN;
  m->tips = out.tips;
  m->tracks = out.t_peak > 0.0;
  /* the same run again, finer, for the figures */
  in.horizon = PLOT_HORIZON;
  if (side_run(p, sol, &in, &out) != 0)
    return 1;
  m->trace_n = out.n;
  memcpy(m->trace, out.traj, (size_t)out.n * sizeof m->trace[0]);
  return 0;
}

/* ------------------------------------------------------------ derived numbers */

/* Change rate of x against the base, %. */
static double change_pct(double x, double base)
{
  return 100.0 * (x - base) / base;
}

/* The series' base row (no adjustment). */
static const row *base_of(const row *rows, int series)
{
  for (int i = 0; i < NSIT; i++)
    if (rows[i].sit->series == series && isnan(rows[i].sit->adams_change))
      return &rows[i];
  return NULL;
}

static double plant_accel(const row *r)
{
  return r->plant->x.avg_accel / DEG;
}

/* Model results by index: 0..NMETHOD-1 the side model, TWIN the engine
 * (NAN when it did not predict the excursion). */
static double model_accel(const row *r, int m)
{
  return r->model[m].tracks ? r->model[m].avg_accel / DEG : NAN;
}

/* Paper convention (and the plant's): negative = tilting to the left. */
static double plant_peak_signed(const row *r)
{
  return -r->plant->sc.tilting_side * r->plant->x.peak_tilt / DEG;
}

static double model_peak_signed(const row *r, int m)
{
  return m < NMETHOD || r->model[m].tracks ? r->model[m].roll_sign * r->model[m].peak / DEG : NAN;
}

/* Change rates of the row's average acceleration: plant, CVODE, fixed. */
static void row_changes(const row *rows, const row *r, double ch[1 + NMETHOD])
{
  const row *b = base_of(rows, r->sit->series);
  ch[0] = change_pct(plant_accel(r), plant_accel(b));
  for (int m = 0; m < NMETHOD; m++)
    ch[1 + m] = change_pct(model_accel(r, m), model_accel(b, m));
}

/* Mean |model change - plant change| over the series' adjusted rows, %. */
static double series_error(const row *rows, int series, int m)
{
  double sum = 0.0, ch[1 + NMETHOD];
  int n = 0;
  for (int i = 0; i < NSIT; i++) {
    if (rows[i].sit->series != series || isnan(rows[i].sit->adams_change))
      continue;
    row_changes(rows, &rows[i], ch);
    sum += fabs(ch[1 + m] - ch[0]);
    n++;
  }
  return n ? sum / n : NAN;
}

/* The paper's finding for an adjustment, judged from a pair of numbers
 * against the base: helps (average acceleration up and |peak| down), hurts
 * (both the other way), mixed, or n/a (a number missing). */
typedef enum { V_NA, V_HELPS, V_HURTS, V_MIXED } verdict;
static const char *const VERDICT_NAME[] = {"n/a", "helps", "hurts", "mixed"};

static verdict judge(double accel, double peak, double base_accel, double base_peak)
{
  int up, down;
  if (!isfinite(accel) || !isfinite(peak) || !isfinite(base_accel) || !isfinite(base_peak))
    return V_NA;
  up = accel > base_accel;
  down = fabs(peak) < fabs(base_peak);
  return up && down ? V_HELPS : (!up && !down ? V_HURTS : V_MIXED);
}

/* Verdicts of row r: 0 paper ADAMS, 1 paper calc, 2 plant, 3.. models. */
#define NVERDICT (3 + NMETHOD)
static const char *const VERDICT_KEY[NVERDICT] = {"paper_adams", "paper_calc", "plant", "model_cvode", "model_fixed"};

static void row_verdicts(const row *rows, const row *r, verdict v[NVERDICT])
{
  const row *b = base_of(rows, r->sit->series);
  v[0] = judge(r->sit->adams_accel, r->sit->adams_peak, b->sit->adams_accel, b->sit->adams_peak);
  v[1] = judge(r->sit->calc_accel, r->sit->calc_peak, b->sit->calc_accel, b->sit->calc_peak);
  v[2] = judge(plant_accel(r), plant_peak_signed(r), plant_accel(b), plant_peak_signed(b));
  for (int m = 0; m < NMETHOD; m++)
    v[3 + m] = judge(model_accel(r, m), model_peak_signed(r, m), model_accel(b, m), model_peak_signed(b, m));
}

/* The row named name (its first occurrence). */
static const row *row_named(const row *rows, const char *name)
{
  for (int i = 0; i < NSIT; i++)
    if (strcmp(rows[i].sit->name, name) == 0)
      return &rows[i];
  return NULL;
}

/* The paper's "lifting the tilting-side legs is more effective than
 * shortening the other side's": change of tilt_lift > change of
 * other_shorten. k as in row_verdicts; -1 when a number is missing. */
static int lift_beats_shorten(const row *rows, int k)
{
  const row *a = row_named(rows, "tilt_lift"), *b = row_named(rows, "other_shorten");
  double ca[1 + NMETHOD], cb[1 + NMETHOD], x, y;
  if (k < 2) {
    x = k == 0 ? a->sit->adams_change : a->sit->calc_change;
    y = k == 0 ? b->sit->adams_change : b->sit->calc_change;
  } else {
    row_changes(rows, a, ca);
    row_changes(rows, b, cb);
    x = ca[k - 2];
    y = cb[k - 2];
  }
  return isfinite(x) && isfinite(y) ? x > y : -1;
}

/* ------------------------------------------------------------ the table */

/* The table's columns: Markdown header, text width, left-aligned, a "|"
 * after it in the text table (end of a group). */
#define NCOL 22
typedef struct column {
  const char *md;
  int width, left, bar;
} column;
static const column COL[NCOL] = {
  {"s", 1, 1, 0},           {"situation", 14, 1, 0},  {"start (s)", 5, 0, 0},   {"rate0 (deg/s)", 6, 0, 1},
  {"peak plant", 6, 0, 0},  {"peak CVODE", 6, 0, 0},  {"peak fixed", 6, 0, 0},  {"peak twin", 6, 0, 0},
  {"peak ADAMS*", 6, 0, 0}, {"peak calc*", 6, 0, 1},  {"accel plant", 6, 0, 0}, {"accel CVODE", 6, 0, 0},
  {"accel fixed", 6, 0, 0}, {"accel twin", 6, 0, 0},  {"accel ADAMS*", 6, 0, 0}, {"accel calc*", 6, 0, 1},
  {"change plant", 6, 0, 0}, {"change CVODE", 6, 0, 0}, {"change fixed", 6, 0, 0}, {"change ADAMS*", 6, 0, 0},
  {"change calc*", 6, 0, 1}, {"twin scan", 5, 1, 0},
};
typedef char cell_text[24];

/* v as "%.Pf" (with a sign when signed), or "n/a" when it is not finite. */
static void fmt(cell_text c, double v, int prec, int with_sign)
{
  if (!isfinite(v))
    snprintf(c, sizeof(cell_text), "n/a");
  else
    snprintf(c, sizeof(cell_text), with_sign ? "%+.*f" : "%.*f", prec, v);
}

/* Six cells from k on: plant, CVODE, fixed, twin, ADAMS*, calc*. */
static int model_cells(const row *r, double (*of)(const row *, int), double plant, double adams, double calc,
                       int prec, cell_text *c, int k)
{
  fmt(c[k++], plant, prec, 0);
  for (int m = 0; m <= TWIN; m++)
    fmt(c[k++], of(r, m), prec, 0);
  fmt(c[k++], adams, prec, 0);
  fmt(c[k++], calc, prec, 0);
  return k;
}

/* The row's cells, in COL's order. */
static void row_cells(const row *rows, const row *r, cell_text c[NCOL])
{
  const situation *s = r->sit;
  double ch[1 + NMETHOD];
  int k = 4;
  snprintf(c[0], sizeof c[0], "%d", s->series);
  snprintf(c[1], sizeof c[1], "%s", s->name);
  fmt(c[2], r->plant->x.t_start, 3, 0);
  fmt(c[3], r->plant->x.w0 / DEG, 1, 0);
  k = model_cells(r, model_peak_signed, plant_peak_signed(r), s->adams_peak, s->calc_peak, 2, c, k);
  k = model_cells(r, model_accel, plant_accel(r), s->adams_accel, s->calc_accel, 1, c, k);
  if (isnan(s->adams_change)) {
    for (int i = 0; i < 5; i++)
      snprintf(c[k++], sizeof c[0], "-");
  } else {
    row_changes(rows, r, ch);
    for (int i = 0; i < 1 + NMETHOD; i++)
      fmt(c[k++], ch[i], 2, 1);
    fmt(c[k++], s->adams_change, 2, 1);
    fmt(c[k++], s->calc_change, 2, 1);
  }
  snprintf(c[k], sizeof c[0], "%d/%d", r->plant->scan_tracking, r->plant->scan_n);
}

static void print_row(const row *rows, const row *r)
{
  cell_text c[NCOL];
  row_cells(rows, r, c);
  for (int i = 0; i < NCOL; i++) {
    printf(COL[i].left ? "%s%-*s" : "%s%*s", i ? " " : "", COL[i].width, c[i]);
    if (COL[i].bar)
      printf(" |");
  }
  printf("\n");
}

static void print_verdicts(const row *rows, const row *r)
{
  verdict v[NVERDICT];
  if (isnan(r->sit->adams_change))
    return;
  row_verdicts(rows, r, v);
  printf("  %-14s", r->sit->name);
  for (int k = 0; k < NVERDICT; k++)
    printf(k + 1 < NVERDICT ? " %-12s" : " %s\n", VERDICT_NAME[v[k]]);
}

static void print_table(const row *rows, const options *o)
{
  printf("tiltwin-reproduce: the paper's nine situations%s; plant = our ODE plant (for the paper's ADAMS), CVODE / fixed =\n"
         "our model about the tilting side's edge (CVODE / the paper's 0.1 s step), twin = the twin engine as it runs\n",
         o->quick ? " [quick]" : "");
  printf("tilt: negative = to the left; start = free-tilt start (largest outward rate), rate0 = plant's rate there;\n"
         "peak = first excursion's peak; avg accel = start rate / time from start to peak; n/a = no such number\n");
  printf("%-16s %5s %6s |%-42s |%-42s |%-35s | %s\n", "", "start", "rate0", " peak tilt (deg)",
         " avg tilt accel (deg/s^2)", " change of avg accel (%)", "twin");
  printf("%-16s %5s %6s |", "s situation", "(s)", "(dps)");
  for (int k = 0; k < 2; k++)
    printf(" %6s %6s %6s %6s %6s %6s |", "plant", "CVODE", "fixed", "twin", "ADAMS*", "calc*");
  printf(" %6s %6s %6s %6s %6s | %s\n", "plant", "CVODE", "fixed", "ADAMS*", "calc*", "scan");
  for (int i = 0; i < NSIT; i++)
    print_row(rows, &rows[i]);
  printf("* the paper's numbers, quoted (ADAMS simulation and its calculation); every other number is computed in this run\n");
  printf("twin scan k/n: of the n published samples from contact to peak, each fed to a fresh twin engine, k gave a\n"
         "prediction of this excursion (its critical edge on the tilting side and a rising tilt)\n");
  printf("mean |change of model - change of plant| over each series' two adjustments (%%):\n");
  for (int s = 1; s <= NSERIES; s++)
    printf("  series %d: CVODE %5.2f  fixed %5.2f  (paper*, its calculation vs ADAMS: %.2f)\n", s,
           series_error(rows, s, 0), series_error(rows, s, 1), PAPER_SERIES_ERROR[s - 1]);
  printf("the paper's findings (helps: avg accel up and |peak| down; hurts: both the other way):\n");
  printf("  %-14s", "");
  for (int k = 0; k < NVERDICT; k++)
    printf(k + 1 < NVERDICT ? " %-12s" : " %s\n", VERDICT_KEY[k]);
  for (int i = 0; i < NSIT; i++)
    print_verdicts(rows, &rows[i]);
  printf("  %-14s", "lift > o.short");
  for (int k = 0; k < NVERDICT; k++) {
    int b = lift_beats_shorten(rows, k);
    printf(k + 1 < NVERDICT ? " %-12s" : " %s\n", b < 0 ? "n/a" : b ? "yes" : "no");
  }
}

/* ------------------------------------------------------------ files */

/* fopen for writing, the reason on stderr when it fails. */
static FILE *open_out(const char *path)
{
  FILE *f = fopen(path, "w");
  if (f == NULL)
    fprintf(stderr, "tiltwin-reproduce: %s: %s\n", path, strerror(errno));
  return f;
}

/* fclose that reports a failed write (ferror or fclose). Returns 0 or 1. */
static int close_out(FILE *f, const char *path)
{
  int bad = ferror(f);
  if (fclose(f) != 0)
    bad = 1;
  if (bad)
    fprintf(stderr, "tiltwin-reproduce: %s: write failed\n", path);
  return bad ? 1 : 0;
}

/* ------------------------------------------------------------ JSON */

/* Adds a number, or null when it is not finite. */
static void add_num(cJSON *o, const char *k, double v)
{
  if (isfinite(v))
    cJSON_AddNumberToObject(o, k, v);
  else
    cJSON_AddNullToObject(o, k);
}

static const char *side_name(int side)
{
  return side > 0 ? "left" : "right";
}

static cJSON *plant_json(const row *r)
{
  const plant_result *p = r->plant;
  cJSON *o = cJSON_CreateObject(), *ic;
  add_num(o, "duration_s", p->duration);
  add_num(o, "contact_s", p->t_contact);
  add_num(o, "start_s", p->x.t_start);
  add_num(o, "start_tilt_deg", -p->sc.tilting_side * p->x.start_tilt / DEG);
  add_num(o, "start_rate_dps", p->x.w0 / DEG);
  ic = cJSON_AddArrayToObject(o, "start_in_contact");
  for (int k = 0; k < 4; k++)
    cJSON_AddItemToArray(ic, cJSON_CreateBool(p->start_contact[k]));
  add_num(o, "peak_s", p->x.t_peak);
  add_num(o, "peak_tilt_deg", plant_peak_signed(r));
  add_num(o, "avg_accel_dps2", plant_accel(r));
  add_num(o, "run_peak_tilt_deg", -p->sc.tilting_side * p->run_peak / DEG);
  add_num(o, "tipover_deg", p->sc.tipover_angle / DEG);
  cJSON_AddBoolToObject(o, "tipped", p->tipped);
  cJSON_AddNumberToObject(o, "twin_scan_samples", p->scan_n);
  cJSON_AddNumberToObject(o, "twin_scan_tracking", p->scan_tracking);
  cJSON_AddNumberToObject(o, "twin_scan_stance", p->scan_stance);
  return o;
}

static cJSON *model_json(const row *r, int m)
{
  const model_result *x = &r->model[m];
  cJSON *o = cJSON_CreateObject(), *a;
  cJSON_AddStringToObject(o, "method", m == 1 ? "fixed_0.1s" : "cvode");
  a = cJSON_AddArrayToObject(o, "edge_wheels");
  cJSON_AddItemToArray(a, cJSON_CreateNumber(x->edge[0]));
  cJSON_AddItemToArray(a, cJSON_CreateNumber(x->edge[1]));
  cJSON_AddStringToObject(o, "side", x->roll_sign < 0 ? "left" : x->roll_sign > 0 ? "right" : "none");
  add_num(o, "start_tilt_deg", x->tilt0 / DEG);
  add_num(o, "start_rate_dps", x->rate0 / DEG);
  add_num(o, "peak_tilt_deg", model_peak_signed(r, m));
  if (m == TWIN) {
    cJSON *ic = cJSON_AddArrayToObject(o, "in_contact_estimated");
    for (int k = 0; k < 4; k++)
      cJSON_AddItemToArray(ic, cJSON_CreateBool(x->in_contact[k]));
    cJSON_AddBoolToObject(o, "tracks_excursion", x->tracks);
    add_num(o, "engine_peak_tilt_field_deg", x->stance_peak / DEG);
  }
  add_num(o, "time_to_peak_s", x->t_peak);
  add_num(o, "avg_accel_dps2", model_accel(r, m));
  cJSON_AddBoolToObject(o, "tips_over", x->tips);
  a = cJSON_AddArrayToObject(o, "leg_accel_dps2");
  for (int k = 0; k < 4; k++)
    cJSON_AddItemToArray(a, cJSON_CreateNumber(x->leg_acc[k] / DEG));
  add_num(o, "steer_accel_dps2", x->steer_acc / DEG);
  return o;
}

static cJSON *paper_json(const situation *s)
{
  cJSON *o = cJSON_CreateObject();
  add_num(o, "adams_peak_tilt_deg", s->adams_peak);
  add_num(o, "adams_avg_accel_dps2", s->adams_accel);
  add_num(o, "calc_peak_tilt_deg", s->calc_peak);
  add_num(o, "calc_avg_accel_dps2", s->calc_accel);
  if (!isnan(s->adams_change)) {
    add_num(o, "adams_change_pct", s->adams_change);
    add_num(o, "calc_change_pct", s->calc_change);
  }
  return o;
}

static cJSON *row_json(const row *rows, const row *r)
{
  cJSON *o = cJSON_CreateObject();
  double ch[1 + NMETHOD];
  cJSON_AddNumberToObject(o, "series", r->sit->series);
  cJSON_AddStringToObject(o, "name", r->sit->name);
  cJSON_AddStringToObject(o, "paper_wording", r->sit->wording);
  cJSON_AddStringToObject(o, "scenario", r->plant->sc.path);
  cJSON_AddStringToObject(o, "tilting_side", side_name(r->plant->sc.tilting_side));
  cJSON_AddItemToObject(o, "plant", plant_json(r));
  for (int m = 0; m <= TWIN; m++)
    cJSON_AddItemToObject(o, METHOD_KEY[m], model_json(r, m));
  if (!isnan(r->sit->adams_change)) {
    cJSON *c = cJSON_AddObjectToObject(o, "change_pct");
    row_changes(rows, r, ch);
    add_num(c, "plant", ch[0]);
    for (int m = 0; m < NMETHOD; m++)
      add_num(c, METHOD_KEY[m], ch[1 + m]);
  }
  cJSON_AddItemToObject(o, "paper", paper_json(r->sit));
  return o;
}

static cJSON *series_json(const row *rows)
{
  cJSON *a = cJSON_CreateArray();
  for (int s = 1; s <= NSERIES; s++) {
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "series", s);
    for (int m = 0; m < NMETHOD; m++) {
      char k[64];
      snprintf(k, sizeof k, "%s_mean_abs_change_error_pct", METHOD_KEY[m]);
      add_num(o, k, series_error(rows, s, m));
    }
    add_num(o, "paper_calc_vs_adams_mean_abs_change_error_pct", PAPER_SERIES_ERROR[s - 1]);
    cJSON_AddItemToArray(a, o);
  }
  return a;
}

static cJSON *findings_json(const row *rows)
{
  cJSON *o = cJSON_CreateObject(), *a = cJSON_AddArrayToObject(o, "adjustments"), *l;
  verdict v[NVERDICT];
  for (int i = 0; i < NSIT; i++) {
    cJSON *e;
    if (isnan(rows[i].sit->adams_change))
      continue;
    row_verdicts(rows, &rows[i], v);
    e = cJSON_CreateObject();
    cJSON_AddStringToObject(e, "situation", rows[i].sit->name);
    for (int k = 0; k < NVERDICT; k++)
      cJSON_AddStringToObject(e, VERDICT_KEY[k], VERDICT_NAME[v[k]]);
    cJSON_AddItemToArray(a, e);
  }
  l = cJSON_AddObjectToObject(o, "tilt_lift_beats_other_shorten");
  for (int k = 0; k < NVERDICT; k++) {
    int b = lift_beats_shorten(rows, k);
    if (b < 0)
      cJSON_AddNullToObject(l, VERDICT_KEY[k]);
    else
      cJSON_AddBoolToObject(l, VERDICT_KEY[k], b);
  }
  return o;
}

static cJSON *definitions_json(void)
{
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "sign", "tilt angles are the front frame's roll relative to the ground plane, negative = "
                                     "tilting to the left (the paper's convention for its right-side obstacle)");
  cJSON_AddStringToObject(o, "contact", "first plant sample whose outward tilt rate exceeds onset_rate_dps");
  cJSON_AddStringToObject(o, "start", "free-tilt start: the plant sample with the largest outward tilt rate between "
                                      "contact and the peak");
  cJSON_AddStringToObject(o, "peak", "first excursion's peak: the largest outward tilt before the outward rate first "
                                     "turns <= 0; its time is the rate's zero crossing, interpolated");
  cJSON_AddStringToObject(o, "avg_accel", "average tilting angular acceleration: outward rate at the start divided by "
                                          "the time from the start to the peak (mean deceleration, positive)");
  cJSON_AddStringToObject(o, "model", "model_cvode, model_fixed: the twin's model (twm_predict_chassis, CVODE or the "
                                      "paper's 0.1 s fixed step) about the tilting side's edge (the paper's tilting "
                                      "axis) from the plant's sensor state at the start, with the scenario's "
                                      "accelerations in force then; tilt relative to the plane through that edge and "
                                      "the lower lifted-side contact; avg accel = its start rate / its time to peak");
  cJSON_AddStringToObject(o, "twin_engine", "the same state and accelerations through the twin's pipeline "
                                            "(twt_engine_command ACT_ACCEL, twt_engine_process, predict_every 0), which "
                                            "picks its own critical edge; peak = the peak of its trajectory (absolute, "
                                            "like its tilt_angle); null when it did not predict this excursion "
                                            "(tracks_excursion false: its edge is on the other side, or the tilt does "
                                            "not rise about it)");
  cJSON_AddStringToObject(o, "change_pct", "100 (x - x_base) / x_base of the average acceleration, as the paper's Table 1");
  cJSON_AddStringToObject(o, "paper", "objects named paper and keys starting paper_ hold the paper's published numbers "
                                      "or verdicts computed from them");
  cJSON_AddStringToObject(o, "findings", "helps: average acceleration up and |peak| down against no adjustment; "
                                         "hurts: both the other way; mixed: one each");
  add_num(o, "onset_rate_dps", ONSET_RATE / DEG);
  return o;
}

/* Writes the whole result to path. Returns 0 or 1 (said on stderr). */
static int write_json(const row *rows, const options *opt, const char *path)
{
  cJSON *root = cJSON_CreateObject(), *a;
  char *text;
  FILE *f;
  int rc = 1;
  cJSON_AddStringToObject(root, "tool", "tiltwin-reproduce");
  cJSON_AddBoolToObject(root, "quick", opt->quick);
  cJSON_AddStringToObject(root, "scenarios_dir", opt->dir);
  cJSON_AddItemToObject(root, "definitions", definitions_json());
  a = cJSON_AddArrayToObject(root, "situations");
  for (int i = 0; i < NSIT; i++)
    cJSON_AddItemToArray(a, row_json(rows, &rows[i]));
  cJSON_AddItemToObject(root, "series", series_json(rows));
  cJSON_AddItemToObject(root, "findings", findings_json(rows));
  text = cJSON_Print(root);
  cJSON_Delete(root);
  if (text == NULL) {
    fprintf(stderr, "tiltwin-reproduce: out of memory for the JSON\n");
    return 1;
  }
  if ((f = open_out(path)) != NULL) {
    fputs(text, f);
    fputc('\n', f);
    rc = close_out(f, path);
  }
  cJSON_free(text);
  return rc;
}

/* ------------------------------------------------------------ Markdown */

static void md_line(FILE *f, cell_text *c, int n)
{
  for (int i = 0; i < n; i++)
    fprintf(f, "| %s ", c[i]);
  fprintf(f, "|\n");
}

static void md_table(FILE *f, const row *rows)
{
  cell_text c[NCOL];
  for (int i = 0; i < NCOL; i++)
    snprintf(c[i], sizeof c[i], "%s", COL[i].md);
  md_line(f, c, NCOL);
  for (int i = 0; i < NCOL; i++)
    snprintf(c[i], sizeof c[i], "%s", COL[i].left ? "---" : "---:");
  md_line(f, c, NCOL);
  for (int i = 0; i < NSIT; i++) {
    row_cells(rows, &rows[i], c);
    md_line(f, c, NCOL);
  }
}

static void md_series(FILE *f, const row *rows)
{
  fprintf(f, "| series | CVODE vs plant | fixed 0.1 s vs plant | paper*: calculation vs ADAMS |\n"
             "| --- | ---: | ---: | ---: |\n");
  for (int s = 1; s <= NSERIES; s++)
    fprintf(f, "| %d | %.2f | %.2f | %.2f |\n", s, series_error(rows, s, 0), series_error(rows, s, 1),
            PAPER_SERIES_ERROR[s - 1]);
}

static void md_findings(FILE *f, const row *rows)
{
  verdict v[NVERDICT];
  fprintf(f, "| adjustment |");
  for (int k = 0; k < NVERDICT; k++)
    fprintf(f, " %s |", VERDICT_KEY[k]);
  fprintf(f, "\n| --- |");
  for (int k = 0; k < NVERDICT; k++)
    fprintf(f, " --- |");
  fprintf(f, "\n");
  for (int i = 0; i < NSIT; i++) {
    if (isnan(rows[i].sit->adams_change))
      continue;
    row_verdicts(rows, &rows[i], v);
    fprintf(f, "| %s |", rows[i].sit->name);
    for (int k = 0; k < NVERDICT; k++)
      fprintf(f, " %s |", VERDICT_NAME[v[k]]);
    fprintf(f, "\n");
  }
  fprintf(f, "| lifting the tilting side beats shortening the other side |");
  for (int k = 0; k < NVERDICT; k++) {
    int b = lift_beats_shorten(rows, k);
    fprintf(f, " %s |", b < 0 ? "n/a" : b ? "yes" : "no");
  }
  fprintf(f, "\n");
}

/* table.md: the table, the series errors and the findings. Returns 0 or 1. */
static int write_markdown(const row *rows, const options *o, const char *path)
{
  FILE *f = open_out(path);
  if (f == NULL)
    return 1;
  fprintf(f, "# The paper's nine situations: plant against model%s\n\n", o->quick ? " (quick: first 2 s)" : "");
  fprintf(f, "Written by tiltwin-reproduce (docs/reproduction.md defines every column). Peak tilt in deg, "
             "negative = to the left; accel = the average tilting angular acceleration (deg/s^2) of the "
             "first excursion; change = its change rate against no adjustment (%%). plant = our ODE plant "
             "(for the paper's ADAMS); CVODE, fixed = our model about the tilting side's edge (CVODE, the "
             "paper's 0.1 s step); twin = the twin engine as it runs; * = the paper's numbers, quoted.\n\n");
  md_table(f, rows);
  fprintf(f, "\nMean |change of model - change of plant| over each series' two adjustments (%%):\n\n");
  md_series(f, rows);
  fprintf(f, "\nThe paper's findings (helps: average acceleration up and |peak| down; hurts: both the "
             "other way; mixed: one each):\n\n");
  md_findings(f, rows);
  return close_out(f, path);
}


/* ------------------------------------------------------------ runs and figures */

static const char *const FIGURE_PNG[NSERIES] = {"fig7_tilting_side.png", "fig8_other_side.png", "fig9_steering.png"};
static const char *const FIGURE_TITLE[NSERIES] = {
  "Figure 7: the tilting-side legs lifted or shortened at 60 deg/s^2",
  "Figure 8: the other-side legs lifted or shortened at 60 deg/s^2",
  "Figure 9: steering toward and away from the tilting side at 30 deg/s^2"};
#define RUNS_DIR "runs"

/* runs/NAME_SOURCE.csv (relative to the output directory). */
static void run_csv_name(char *buf, size_t len, const row *r, int source)
{
  snprintf(buf, len, RUNS_DIR "/%s_%s.csv", r->sit->name, source == 0 ? "plant" : METHOD_KEY[source - 1]);
}

/* DIR/rel. Returns 0, or 1 when it does not fit (said on stderr). */
static int out_path(char *buf, size_t len, const char *dir, const char *rel)
{
  if (snprintf(buf, len, "%s/%s", dir, rel) < (int)len)
    return 0;
  fprintf(stderr, "tiltwin-reproduce: --out %s: path too long\n", dir);
  return 1;
}

static int csv_out(const options *o, const char *rel, const char *header, int ncol, const double *const *col, int n)
{
  char path[TWP_PATH_MAX + 64], err[TWP_PATH_MAX + 128];
  if (out_path(path, sizeof path, o->out, rel) != 0)
    return 1;
  if (trp_csv_write(path, header, ncol, col, n, err, sizeof err) != 0) {
    fprintf(stderr, "tiltwin-reproduce: %s\n", err);
    return 1;
  }
  return 0;
}

/* The plant's whole run: time, tilt (the paper's sign) and the outward tilt and rate. */
static int write_plant_csv(const row *r, const options *o)
{
  const plant_result *p = r->plant;
  int n = p->trace_n, rc;
  double *buf = malloc((size_t)(n > 0 ? n : 1) * 4 * sizeof *buf);
  const double *col[4];
  char rel[128];
  if (buf == NULL) {
    fprintf(stderr, "tiltwin-reproduce: out of memory for the CSV\n");
    return 1;
  }
  for (int i = 0; i < n; i++) {
    buf[i] = p->trace[i].t;
    buf[n + i] = -p->sc.tilting_side * p->trace[i].tilt / DEG;
    buf[2 * n + i] = p->trace[i].tilt / DEG;
    buf[3 * n + i] = p->trace[i].rate / DEG;
  }
  for (int c = 0; c < 4; c++)
    col[c] = buf + (size_t)c * (size_t)n;
  run_csv_name(rel, sizeof rel, r, 0);
  rc = csv_out(o, rel, "t_s,tilt_deg,outward_tilt_deg,outward_rate_dps", 4, col, n);
  free(buf);
  return rc;
}

/* The side model's trajectory on the plant's clock (from the free-tilt start). */
static int write_model_csv(const row *r, int m, const options *o)
{
  const model_result *x = &r->model[m];
  double t[TWM_TILT_MAXOUT], phi[TWM_TILT_MAXOUT], rate[TWM_TILT_MAXOUT];
  const double *col[3] = {t, phi, rate};
  char rel[128];
  for (int i = 0; i < x->trace_n; i++) {
    t[i] = r->plant->x.t_start + x->trace[i].t;
    phi[i] = x->trace[i].phi / DEG;
    rate[i] = x->trace[i].phi_dot / DEG;
  }
  run_csv_name(rel, sizeof rel, r, 1 + m);
  return csv_out(o, rel, "t_s,outward_tilt_deg,outward_rate_dps", 3, col, x->trace_n);
}

/* Each situation's runs once (the base appears in every series). */
static int write_runs(const row *rows, const options *o)
{
  int rc = 0;
  for (int i = 0; i < NSIT && rc == 0; i++) {
    if (row_named(rows, rows[i].sit->name) != &rows[i])
      continue;
    rc = write_plant_csv(&rows[i], o);
    for (int m = 0; m < NMETHOD && rc == 0; m++)
      rc = write_model_csv(&rows[i], m, o);
  }
  return rc;
}

/* Figure of series s: tilting angular velocity of each situation, plant
 * (solid), CVODE (dashed) and the fixed step (dotted), from just before
 * the contact to after the latest peak. */
static void series_figure(const row *rows, int s, trp_figure *g, char names[][128], char titles[][96])
{
  int colour = 0;
  g->png = FIGURE_PNG[s - 1];
  g->title = FIGURE_TITLE[s - 1];
  g->xlabel = "time (s)";
  g->ylabel = "tilting angular velocity toward the tilting side (deg/s)";
  g->xmin = INFINITY;
  g->xmax = -INFINITY;
  g->n = 0;
  for (int i = 0; i < NSIT; i++) {
    const row *r = row_named(rows, rows[i].sit->name);
    if (rows[i].sit->series != s)
      continue;
    g->xmin = fmin(g->xmin, r->plant->t_contact - 0.05);
    g->xmax = fmax(g->xmax, r->plant->x.t_peak + 0.3);
    for (int src = 0; src <= NMETHOD; src++, g->n++) {
      trp_curve *c = &g->curve[g->n];
      run_csv_name(names[g->n], 128, r, src);
      snprintf(titles[g->n], 96, "%s: %s", r->sit->name, src == 0 ? "plant" : src == 1 ? "model, CVODE" : "model, 0.1 s step");
      c->csv = names[g->n];
      c->xcol = 1;
      c->ycol = src == 0 ? 4 : 3;
      c->title = titles[g->n];
      c->colour = colour;
      c->dash = src;
    }
    colour++;
  }
}

/* figures.gp, and gnuplot run on it. Returns 0 or 1 (said on stderr). */
static int write_figures(const row *rows, const options *o)
{
  trp_figure fig[NSERIES];
  char names[NSERIES][TRP_PLOT_MAXCURVES][128], titles[NSERIES][TRP_PLOT_MAXCURVES][96];
  char path[TWP_PATH_MAX + 64], err[TWP_PATH_MAX + 128];
  FILE *f;
  for (int s = 1; s <= NSERIES; s++)
    series_figure(rows, s, &fig[s - 1], names[s - 1], titles[s - 1]);
  if (out_path(path, sizeof path, o->out, "figures.gp") != 0 || (f = open_out(path)) == NULL)
    return 1;
  if (trp_plot_script(f, fig, NSERIES) != 0) {
    fprintf(stderr, "tiltwin-reproduce: %s: a title or file name with a single quote\n", path);
    fclose(f);
    return 1;
  }
  if (close_out(f, path) != 0)
    return 1;
  if (!o->plots)
    return 0;
  if (trp_plot_run(o->out, "figures.gp", err, sizeof err) != 0) {
    fprintf(stderr, "tiltwin-reproduce: %s\n", err);
    return 1;
  }
  return 0;
}

/* mkdir that accepts an existing directory. Returns 0 or 2 (not a
 * directory and cannot be made one: a bad --out; said on stderr). */
static int make_dir(const char *path)
{
  struct stat st;
  if (mkdir(path, 0777) == 0)
    return 0;
  if (errno == EEXIST && stat(path, &st) == 0 && S_ISDIR(st.st_mode))
    return 0;
  fprintf(stderr, "tiltwin-reproduce: --out: %s: %s\n", path, errno == EEXIST ? "not a directory" : strerror(errno));
  return 2;
}

/* o->out and its runs folder, made before anything runs. Returns 0 or 2
 * (bad --out; said on stderr). */
static int make_out_dirs(const options *o)
{
  char runs[TWP_PATH_MAX + 64];
  if (out_path(runs, sizeof runs, o->out, RUNS_DIR) != 0 || make_dir(o->out) != 0 || make_dir(runs) != 0)
    return 2;
  return 0;
}

/* Everything into o->out (made by make_out_dirs). Returns 0 or 1 (a write
 * failed; said on stderr). */
static int write_outputs(const row *rows, const options *o)
{
  char json[TWP_PATH_MAX + 64], md[TWP_PATH_MAX + 64];
  if (out_path(json, sizeof json, o->out, "reproduce.json") != 0 ||
      out_path(md, sizeof md, o->out, "table.md") != 0)
    return 1;
  if (write_json(rows, o, json) != 0 || write_markdown(rows, o, md) != 0 || write_runs(rows, o) != 0)
    return 1;
  return write_figures(rows, o);
}

/* ------------------------------------------------------------ main */

/* Runs the plant of row i, or shares an earlier row's run of the same file. */
static int plant_for_row(row *rows, int i, plant_result *store, const options *o)
{
  char path[TWP_PATH_MAX];
  for (int j = 0; j < i; j++)
    if (strcmp(SIT[j].file, SIT[i].file) == 0) {
      rows[i].plant = rows[j].plant;
      return 0;
    }
  if (snprintf(path, sizeof path, "%s/%s", o->dir, SIT[i].file) >= (int)sizeof path) {
    fprintf(stderr, "tiltwin-reproduce: --scenarios %s: path too long\n", o->dir);
    return 2;
  }
  rows[i].plant = &store[i];
  return run_plant(path, o->quick, &store[i]);
}

static int run_all(row *rows, plant_result *store, const options *o)
{
  twm_tilt_solver *sol;
  int rc = twm_tilt_create(&sol);
  if (rc != TWB_OK) {
    fprintf(stderr, "tiltwin-reproduce: model: %s\n", twb_strerror(rc));
    return 1;
  }
  for (int i = 0; i < NSIT && rc == 0; i++) {
    rows[i].sit = &SIT[i];
    if ((rc = plant_for_row(rows, i, store, o)) != 0)
      break;
    for (int m = 0; m < NMETHOD && rc == 0; m++)
      rc = run_side_model(rows[i].plant, sol, METHOD[m], &rows[i].model[m]);
    if (rc == 0)
      rc = run_engine(rows[i].plant, &rows[i].model[TWIN]);
  }
  twm_tilt_destroy(sol);
  return rc;
}

int main(int argc, char **argv)
{
  options o;
  row rows[NSIT];
  plant_result *store;
  int rc;
  if (parse_args(argc, argv, &o) != 0 || (o.out != NULL && make_out_dirs(&o) != 0))
    return 2;
  if ((store = calloc(NSIT, sizeof *store)) == NULL) {
    fprintf(stderr, "tiltwin-reproduce: out of memory\n");
    return 1;
  }
  memset(rows, 0, sizeof rows);
  rc = run_all(rows, store, &o);
  if (rc == 0) {
    print_table(rows, &o);
    if (o.out != NULL)
      rc = write_outputs(rows, &o);
  }
  for (int i = 0; i < NSIT; i++)
    free(store[i].trace);
  free(store);
  return rc;
}
