/* tiltwin-calc: stability margins and tilt predictions from JSON on stdin
 * (or a chassis file), printed as JSON on stdout. Bad input: one line on
 * stderr and exit status 2. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "twb_cli.h"
#include "twb_error.h"
#include "twb_math.h"
#include "twb_quantity.h"
#include "twm_chassis.h"
#include "twm_kin.h"
#include "twm_margins.h"
#include "twm_mass.h"
#include "twm_predict.h"

#define PROG "tiltwin-calc"
#define CALC_MAX_INPUT (1 << 20) /* bytes of JSON accepted on stdin */
#define CALC_FAIL 1              /* exit status for a computation failure */
#define CALC_MAX_FIXED_STEPS 1e6 /* steps of the fixed-step method over the horizon: bounds its time */

/* Everything the margins and predict subcommands read, in SI. */
typedef struct calc_input {
  int n;
  double contacts[TWM_SUPPORT_MAX][3]; /* m, G frame */
  double com[3];                       /* m, G frame */
  twm_margin_input m;
  int edge;
  double tilt_rate; /* rad/s, initial outward tilt rate */
  double tilt0;     /* rad, initial tilt */
  double horizon;   /* s */
  double dt;        /* s, fixed step */
  int samples, method;
} calc_input;

/* The keys of the input JSON (margins reads the first eleven). */
static const char *const KEYS[] = {"contacts", "com", "mass", "gravity", "accel", "inertia", "velocity",
                                   "omega", "moment", "force", "wheel_loads", "edge", "tilt_rate",
                                   "horizon", "tilt", "method", "dt", "samples", NULL};

/* One-line error about a field; returns TWB_CLI_BAD. */
static int bad(const char *field, const char *problem)
{
  fprintf(stderr, PROG ": field '%s': %s\n", field, problem);
  return TWB_CLI_BAD;
}

/* One-line error without a field; returns TWB_CLI_BAD. */
static int bad_msg(const char *what, const char *problem)
{
  fprintf(stderr, PROG ": %s: %s\n", what, problem);
  return TWB_CLI_BAD;
}

/* A twb_quantity message ("field 'x': problem") on stderr; returns TWB_CLI_BAD. */
static int bad_quantity(const char *msg)
{
  fprintf(stderr, PROG ": %s\n", msg);
  return TWB_CLI_BAD;
}

static void usage(FILE *f)
{
  fputs("usage: tiltwin-calc margins < state.json\n"
        "       tiltwin-calc predict < state.json\n"
        "       tiltwin-calc chassis FILE\n"
        "       tiltwin-calc scenarios FILE [TILT_RATE_DPS]\n"
        "       tiltwin-calc --help | --version\n"
        "Physical values are [value, \"unit\"], vectors [[x, y, z], \"unit\"]; counts plain numbers.\n"
        "margins: {\"contacts\": [[[x,y,z], ...], \"m\"] (3 or 4, G frame z up, polygon order),\n"
        "          \"com\": [[x,y,z], \"m\"], \"mass\": [m, \"kg\"], optional \"gravity\": [9.81, \"m/s^2\"],\n"
        "          \"accel\" [[ax,ay,az], \"m/s^2\"], \"inertia\" [[[3 x 3]], \"kg m^2\"], \"velocity\"\n"
        "          (m/s), \"omega\" (rad/s), \"moment\" (N m), \"force\" (N), \"wheel_loads\"\n"
        "          [[FL,FR,RL,RR], \"N\"]}\n"
        "predict: the same plus \"inertia\" (required), \"edge\" (index), \"tilt_rate\": [w, \"deg/s\"],\n"
        "          \"horizon\": [t, \"s\"], optional \"tilt\": [phi, \"deg\"], \"method\" (\"cvode\"|\"fixed\"),\n"
        "          \"dt\": [0.1, \"s\"] (the fixed step, at least horizon/1e6),\n"
        "          \"samples\" (2..64, default 31)\n"
        "chassis: margins of FILE's default stance on level ground\n"
        "scenarios: the paper's leg and steering adjustments while tilting right from\n"
        "          TILT_RATE_DPS (default 60), 3 s predictions on FILE's chassis\n"
        "          (steering to the tilting side: +30 deg/s^2, gamma > 0 steers right)\n"
        "Output JSON on stdout; bad input: one line on stderr, exit status 2.\n",
        f);
}

/* Reads all of stdin into a NUL-terminated buffer (caller frees), NULL on error. */
static char *read_stdin(void)
{
  size_t cap = 4096, len = 0;
  char *buf = malloc(cap);
  while (buf) {
    size_t got = fread(buf + len, 1, cap - len - 1, stdin);
    len += got;
    if (got == 0)
      break;
    if (len + 1 >= cap) {
      char *nb = cap >= CALC_MAX_INPUT ? NULL : realloc(buf, cap * 2);
      if (!nb) {
        free(buf);
        return NULL;
      }
      buf = nb;
      cap *= 2;
    }
  }
  if (buf)
    buf[len] = '\0';
  return buf;
}

/* ---- field readers: 0 ok, TWB_CLI_BAD after printing the error ---- */

/* Unknown keys are refused, old-form ones ("tilt_rate_dps") with the new form. */
static int check_keys(const cJSON *o)
{
  const cJSON *it;
  char msg[320];
  cJSON_ArrayForEach(it, o)
  {
    int known = 0;
    for (const char *const *k = KEYS; *k != NULL && !known; k++)
      known = strcmp(*k, it->string) == 0;
    if (known)
      continue;
    if (twb_quantity_old_form(o, it, "", KEYS, msg, sizeof msg) != 0)
      return bad_quantity(msg);
    return bad(it->string, "unknown key");
  }
  return 0;
}

/* [value, "unit"] of kind into *out (SI); *out untouched when absent and not required. */
static int get_scalar(const cJSON *o, const char *name, twb_kind kind, int required, double *out)
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, name);
  char msg[320];
  if (!it && !required)
    return 0;
  if (twb_quantity_scalar(it, name, kind, -INFINITY, INFINITY, out, msg, sizeof msg) != 0)
    return bad_quantity(msg);
  return 0;
}

/* [[x, y, z], "unit"] of kind into out (SI), as get_scalar. */
static int get_vec3(const cJSON *o, const char *name, twb_kind kind, int required, double out[3])
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, name);
  char msg[320];
  if (!it && !required)
    return 0;
  if (twb_quantity_vec3(it, name, kind, -INFINITY, INFINITY, out, msg, sizeof msg) != 0)
    return bad_quantity(msg);
  return 0;
}

/* The inertia tensor (kg m^2), which must be symmetric. */
static int get_inertia(const cJSON *o, int required, double out[3][3])
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, "inertia");
  char msg[320];
  if (!it && !required)
    return 0;
  if (twb_quantity_tensor3(it, "inertia", TWB_INERTIA, -INFINITY, INFINITY, out, msg, sizeof msg) != 0)
    return bad_quantity(msg);
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < i; k++)
      if (fabs(out[i][k] - out[k][i]) > 1e-9 * (fabs(out[i][k]) + fabs(out[k][i]) + 1e-300))
        return bad("inertia", "must be symmetric");
  return 0;
}

static int get_contacts(const cJSON *o, calc_input *in)
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, "contacts");
  char msg[320];
  if (twb_quantity_points(it, "contacts", TWB_LENGTH, 3, TWM_SUPPORT_MAX, -INFINITY, INFINITY, in->contacts,
                          &in->n, msg, sizeof msg) != 0)
    return bad_quantity(msg);
  return 0;
}

static int get_wheel_loads(const cJSON *o, twm_margin_input *m)
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, "wheel_loads");
  char msg[320];
  if (!it)
    return 0;
  if (twb_quantity_array(it, "wheel_loads", TWB_FORCE, TWM_NWHEELS, 0.0, INFINITY, m->wheel_load, msg,
                         sizeof msg) != 0)
    return bad_quantity(msg);
  m->has_wheel_loads = 1;
  return 0;
}

/* Fields shared by margins and predict. */
static int read_state(const cJSON *o, calc_input *in)
{
  twm_margin_input *m = &in->m;
  if (!cJSON_IsObject(o))
    return bad_msg("input", "must be a JSON object");
  if (check_keys(o) || get_contacts(o, in) || get_vec3(o, "com", TWB_LENGTH, 1, in->com) ||
      get_scalar(o, "mass", TWB_MASS, 1, &m->mass) || get_scalar(o, "gravity", TWB_ACCEL, 0, &m->gravity) ||
      get_vec3(o, "accel", TWB_ACCEL, 0, m->accel) || get_inertia(o, 0, m->inertia) ||
      get_vec3(o, "velocity", TWB_SPEED, 0, m->vel) || get_vec3(o, "omega", TWB_ANGULAR_RATE, 0, m->omega) ||
      get_vec3(o, "moment", TWB_TORQUE, 0, m->moment) || get_vec3(o, "force", TWB_FORCE, 0, m->force) ||
      get_wheel_loads(o, m))
    return TWB_CLI_BAD;
  if (!(m->mass > 0.0))
    return bad("mass", "must be positive (kg)");
  if (!(m->gravity > 0.0))
    return bad("gravity", "must be positive (m/s^2)");
  return 0;
}

static int get_method(const cJSON *o, calc_input *in)
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, "method");
  in->method = TWM_TILT_CVODE;
  if (!it)
    return 0;
  if (cJSON_IsString(it) && strcmp(it->valuestring, "cvode") == 0)
    return 0;
  if (cJSON_IsString(it) && strcmp(it->valuestring, "fixed") == 0) {
    in->method = TWM_TILT_FIXED;
    return 0;
  }
  return bad("method", "must be \"cvode\" or \"fixed\"");
}

/* A whole plain number in lo..hi; *out untouched when absent and not required. */
static int get_int(const cJSON *o, const char *name, int required, int lo, int hi, int *out)
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, name);
  char msg[320];
  double v;
  if (!it && !required)
    return 0;
  if (twb_quantity_number(it, name, lo, hi, &v, msg, sizeof msg) != 0)
    return bad_quantity(msg);
  if (v != floor(v))
    return bad(name, "must be a whole number");
  *out = (int)v;
  return 0;
}

static int read_predict(const cJSON *o, calc_input *in)
{
  in->samples = 31;
  in->dt = 0.1;
  if (get_inertia(o, 1, in->m.inertia) || get_int(o, "edge", 1, 0, in->n - 1, &in->edge) ||
      get_scalar(o, "tilt_rate", TWB_ANGULAR_RATE, 1, &in->tilt_rate) ||
      get_scalar(o, "horizon", TWB_TIME, 1, &in->horizon) || get_scalar(o, "tilt", TWB_ANGLE, 0, &in->tilt0) ||
      get_scalar(o, "dt", TWB_TIME, 0, &in->dt) || get_method(o, in) ||
      get_int(o, "samples", 0, 2, TWM_TILT_MAXOUT, &in->samples))
    return TWB_CLI_BAD;
  if (!(in->horizon > 0.0) || in->horizon > 3600.0)
    return bad("horizon", "must be in (0, 3600] s");
  if (!(in->dt > 0.0))
    return bad("dt", "must be positive (s)");
  if (in->method == TWM_TILT_FIXED && in->horizon / in->dt > CALC_MAX_FIXED_STEPS)
    return bad("dt", "too small: the fixed method takes at most 1e6 steps over the horizon");
  return 0;
}

/* Parses the JSON text (from stdin) into *in; with_predict adds the predict fields. */
static int read_input(const char *text, calc_input *in, int with_predict)
{
  cJSON *root = cJSON_Parse(text);
  if (!root)
    return bad_msg("stdin", "not valid JSON");
  memset(in, 0, sizeof *in);
  in->m = twm_margin_input_default();
  int rc = read_state(root, in);
  if (rc == 0 && with_predict)
    rc = read_predict(root, in);
  cJSON_Delete(root);
  return rc;
}

/* ---- output ---- */

static void add_num_or_null(cJSON *o, const char *name, double v)
{
  if (isfinite(v))
    cJSON_AddNumberToObject(o, name, v);
  else
    cJSON_AddNullToObject(o, name);
}

static cJSON *edge_json(const twm_support *s, const twm_margins *mg, int i)
{
  const twm_edge_margin *e = &mg->edge[i];
  cJSON *o = cJSON_CreateObject();
  cJSON_AddNumberToObject(o, "from", s->edge[i].from);
  cJSON_AddNumberToObject(o, "to", s->edge[i].to);
  cJSON_AddNumberToObject(o, "static_margin_m", e->static_margin);
  cJSON_AddNumberToObject(o, "nesm_m", e->nesm);
  cJSON_AddNumberToObject(o, "esm_j", e->esm);
  cJSON_AddNumberToObject(o, "force_angle_deg", e->force_angle * TWB_DEG_PER_RAD);
  cJSON_AddNumberToObject(o, "force_angle_measure", e->force_angle_measure);
  cJSON_AddNumberToObject(o, "tip_angle_deg", e->tip_angle * TWB_DEG_PER_RAD);
  cJSON_AddNumberToObject(o, "dynamic_energy_j", e->dyn_energy);
  add_num_or_null(o, "ssf", e->ssf);
  return o;
}

static cJSON *margins_json(const twm_support *s, const twm_margins *mg)
{
  cJSON *root = cJSON_CreateObject(), *edges = cJSON_AddArrayToObject(root, "edges");
  for (int i = 0; i < mg->n; i++)
    cJSON_AddItemToArray(edges, edge_json(s, mg, i));
  cJSON_AddNumberToObject(root, "critical_edge", mg->critical_edge);
  cJSON_AddNumberToObject(root, "static_margin_m", mg->static_margin);
  cJSON_AddNumberToObject(root, "nesm_m", mg->nesm);
  cJSON_AddNumberToObject(root, "esm_j", mg->esm);
  cJSON_AddNumberToObject(root, "force_angle_deg", mg->force_angle * TWB_DEG_PER_RAD);
  cJSON_AddNumberToObject(root, "force_angle_measure", mg->force_angle_measure);
  cJSON_AddNumberToObject(root, "dynamic_energy_j", mg->dyn_energy);
  add_num_or_null(root, "ltr", mg->ltr);
  return root;
}

/* Prints and frees root; returns 0 or CALC_FAIL. */
static int print_json(cJSON *root)
{
  char *text = root ? cJSON_Print(root) : NULL;
  cJSON_Delete(root);
  if (!text) {
    fprintf(stderr, PROG ": out of memory printing JSON\n");
    return CALC_FAIL;
  }
  puts(text);
  cJSON_free(text);
  return 0;
}

static int model_error(int rc, const char *what)
{
  if (rc == TWB_EGEOM)
    return bad("contacts", "degenerate or non-convex polygon (give the points in polygon order)");
  if (rc == TWB_EINVAL || rc == TWB_EPHYS)
    return bad_msg("input", twb_strerror(rc));
  fprintf(stderr, PROG ": %s: %s\n", what, twb_strerror(rc));
  return CALC_FAIL;
}

/* ---- subcommands ---- */

/* margins and predict take the JSON text read from stdin (NUL-terminated). */
static int cmd_margins(const char *text)
{
  calc_input in;
  twm_support s;
  twm_margins mg;
  int rc = read_input(text, &in, 0);
  if (rc)
    return rc;
  if ((rc = twm_support_from_polygon((const double(*)[3])in.contacts, in.n, in.com, &s)))
    return model_error(rc, "support");
  if ((rc = twm_margins_compute(&s, &in.m, &mg)))
    return model_error(rc, "margins");
  return print_json(margins_json(&s, &mg));
}

static cJSON *prediction_json(const twm_prediction *p)
{
  cJSON *root = cJSON_CreateObject();
  cJSON_AddNumberToObject(root, "peak_tilt_deg", p->peak_tilt * TWB_DEG_PER_RAD);
  cJSON_AddNumberToObject(root, "time_to_peak_s", p->time_to_peak);
  cJSON_AddBoolToObject(root, "tips_over", p->tips_over);
  add_num_or_null(root, "time_to_tip_s", p->time_to_tip);
  add_num_or_null(root, "touchdown_s", p->run.touched ? p->run.t_touch : NAN);
  cJSON_AddNumberToObject(root, "end_s", p->run.t_end);
  cJSON *traj = cJSON_AddArrayToObject(root, "trajectory");
  for (int i = 0; i < p->run.n; i++) {
    const twm_tilt_sample *sm = &p->run.sample[i];
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "t_s", sm->t);
    cJSON_AddNumberToObject(o, "tilt_deg", sm->phi * TWB_DEG_PER_RAD);
    cJSON_AddNumberToObject(o, "tilt_rate_dps", sm->phi_dot * TWB_DEG_PER_RAD);
    cJSON_AddItemToArray(traj, o);
  }
  return root;
}

static int cmd_predict(const char *text)
{
  calc_input in;
  twm_support s;
  twm_prediction p;
  twm_tilt_solver *sol = NULL;
  int rc = read_input(text, &in, 1);
  if (rc)
    return rc;
  if ((rc = twm_support_from_polygon((const double(*)[3])in.contacts, in.n, in.com, &s)))
    return model_error(rc, "support");
  if ((rc = twm_tilt_create(&sol)))
    return model_error(rc, "solver");
  twm_tilt_config cfg = twm_tilt_default_config();
  cfg.method = in.method;
  cfg.dt_fixed = in.dt;
  rc = twm_predict_rigid(sol, &s, in.edge, in.m.mass, (const double(*)[3])in.m.inertia,
                         in.m.accel, in.m.gravity, in.tilt0, in.tilt_rate,
                         in.horizon, in.samples, &cfg, &p);
  twm_tilt_destroy(sol);
  if (rc)
    return model_error(rc, "predict");
  return print_json(prediction_json(&p));
}

/* Contacts and CoM of the default stance (leg_angle0, gamma 0) on level
 * ground, O axes taken as G axes. */
static int default_stance(const twm_chassis *c, double p[TWM_NWHEELS][3], double com[3],
                          double *mass)
{
  twm_joints j;
  twm_bodyset b;
  memset(&j, 0, sizeof j);
  for (int k = 0; k < TWM_NWHEELS; k++)
    j.theta[k] = c->leg_angle0;
  int rc = twm_kin_wheel_centres(c, &j, p);
  rc = rc ? rc : twm_mass_bodies(c, &j, &b);
  if (rc)
    return rc;
  for (int k = 0; k < TWM_NWHEELS; k++)
    p[k][2] -= c->r;
  twm_mass_total(&b, mass, com, NULL);
  return TWB_OK;
}

static int cmd_chassis(const char *path)
{
  twm_chassis c;
  char err[256];
  double p[TWM_NWHEELS][3], com[3], mass;
  twm_support s;
  twm_margins mg;
  if (twm_chassis_load(path, &c, err, sizeof err)) {
    fprintf(stderr, PROG ": %s\n", err);
    return TWB_CLI_BAD;
  }
  twm_margin_input in = twm_margin_input_default();
  int rc = default_stance(&c, p, com, &mass);
  rc = rc ? rc : twm_support_build((const double(*)[3])p, NULL, TWM_NWHEELS, com, &s);
  in.mass = mass;
  in.gravity = c.gravity;
  rc = rc ? rc : twm_margins_compute(&s, &in, &mg);
  if (rc)
    return model_error(rc, path);
  cJSON *root = margins_json(&s, &mg);
  cJSON_AddStringToObject(root, "chassis", c.name);
  cJSON_AddNumberToObject(root, "mass_kg", mass);
  cJSON *jc = cJSON_CreateDoubleArray(com, 3);
  cJSON_AddItemToObject(root, "com_m", jc);
  return print_json(root);
}

/* The paper's adjustments, tilting right about FR-RR (FL lifted). */
typedef struct scenario {
  const char *name;
  int legs[TWM_NWHEELS]; /* which legs get the leg acceleration */
  double leg_acc;        /* rad/s^2 */
  double steer_acc;      /* rad/s^2, gamma > 0 steers right (to the tilting side; docs/kinematics.md) */
} scenario;

static const scenario SCENARIOS[] = {
    {"no adjustment", {0, 0, 0, 0}, 0.0, 0.0},
    {"lift tilting-side legs", {0, 1, 0, 1}, 60.0 * TWB_RAD_PER_DEG, 0.0},
    {"shorten tilting-side legs", {0, 1, 0, 1}, -60.0 * TWB_RAD_PER_DEG, 0.0},
    {"lift other-side legs", {1, 0, 1, 0}, 60.0 * TWB_RAD_PER_DEG, 0.0},
    {"shorten other-side legs", {1, 0, 1, 0}, -60.0 * TWB_RAD_PER_DEG, 0.0},
    {"steer to the tilting side", {0, 0, 0, 0}, 0.0, 30.0 * TWB_RAD_PER_DEG},
    {"steer away from the tilting side", {0, 0, 0, 0}, 0.0, -30.0 * TWB_RAD_PER_DEG},
};

static cJSON *scenario_json(twm_tilt_solver *sol, const twm_chassis *c, const scenario *sc,
                            double rate, int *rc)
{
  twm_chassis_tilt ct = {0};
  twm_prediction p;
  memset(&ct, 0, sizeof ct);
  ct.chassis = c;
  ct.wheel_a = TWM_FR;
  ct.wheel_b = TWM_RR;
  ct.wheel_c = TWM_FL;
  for (int k = 0; k < TWM_NWHEELS; k++) {
    ct.j0.theta[k] = c->leg_angle0;
    ct.j0.theta_ddot[k] = sc->legs[k] * sc->leg_acc;
  }
  ct.j0.gamma_ddot = sc->steer_acc;
  *rc = twm_predict_chassis(sol, &ct, 0.0, rate, 3.0, 31, NULL, &p);
  if (*rc)
    return NULL;
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "case", sc->name);
  cJSON_AddNumberToObject(o, "steer_accel_dps2", sc->steer_acc * TWB_DEG_PER_RAD);
  cJSON_AddNumberToObject(o, "peak_tilt_deg", p.peak_tilt * TWB_DEG_PER_RAD);
  cJSON_AddNumberToObject(o, "time_to_peak_s", p.time_to_peak);
  cJSON_AddNumberToObject(o, "mean_decel_dps2", rate / p.time_to_peak * TWB_DEG_PER_RAD);
  cJSON_AddBoolToObject(o, "tips_over", p.tips_over);
  add_num_or_null(o, "touchdown_s", p.run.touched ? p.run.t_touch : NAN);
  return o;
}

/* The paper's comparison (docs/model.md section 6) for chassis FILE;
 * rate_arg (deg/s) NULL: 60. */
static int cmd_scenarios(const char *path, const char *rate_arg)
{
  twm_chassis c;
  twm_tilt_solver *sol = NULL;
  char err[256];
  double rate_dps = 60.0;
  if (rate_arg && twb_cli_number(PROG, "TILT_RATE_DPS", rate_arg, 1e-3, 1e4, &rate_dps) != 0)
    return TWB_CLI_BAD;
  if (twm_chassis_load(path, &c, err, sizeof err)) {
    fprintf(stderr, PROG ": %s\n", err);
    return TWB_CLI_BAD;
  }
  int rc = twm_tilt_create(&sol);
  if (rc)
    return model_error(rc, "solver");
  cJSON *root = cJSON_CreateObject();
  cJSON_AddNumberToObject(root, "tilt_rate_dps", rate_dps);
  cJSON *cases = cJSON_AddArrayToObject(root, "cases");
  for (size_t i = 0; rc == 0 && i < sizeof SCENARIOS / sizeof SCENARIOS[0]; i++) {
    cJSON *o = scenario_json(sol, &c, &SCENARIOS[i], rate_dps / TWB_DEG_PER_RAD, &rc);
    if (o)
      cJSON_AddItemToArray(cases, o);
  }
  twm_tilt_destroy(sol);
  if (rc) {
    cJSON_Delete(root);
    return model_error(rc, path);
  }
  return print_json(root);
}

/* Runs cmd (margins or predict) on all of stdin. */
static int cmd_stdin(int (*cmd)(const char *text))
{
  char *text = read_stdin();
  if (!text)
    return bad_msg("stdin", "cannot read input (at most 1 MiB)");
  int rc = cmd(text);
  free(text);
  return rc;
}

/* The subcommand and its arguments (argv[0] is the subcommand). */
static int run(int argc, char **argv)
{
  if (argc < 1)
    return bad_msg("usage", "missing subcommand (margins, predict, chassis FILE, scenarios FILE; see --help)");
  if (argc == 1 && strcmp(argv[0], "margins") == 0)
    return cmd_stdin(cmd_margins);
  if (argc == 1 && strcmp(argv[0], "predict") == 0)
    return cmd_stdin(cmd_predict);
  if (argc == 2 && strcmp(argv[0], "chassis") == 0)
    return cmd_chassis(argv[1]);
  if ((argc == 2 || argc == 3) && strcmp(argv[0], "scenarios") == 0)
    return cmd_scenarios(argv[1], argc == 3 ? argv[2] : NULL);
  fprintf(stderr, PROG ": usage: bad subcommand or arguments '%s' (see --help)\n", argv[0]);
  return TWB_CLI_BAD;
}

int main(int argc, char **argv)
{
  static const struct option options[] = {TWB_CLI_LONG_OPTIONS, {NULL, 0, NULL, 0}};
  int first, rc = twb_cli_parse(PROG, argc, argv, options, usage, NULL, NULL, &first);
  if (rc != 0)
    return rc == 1 ? 0 : rc;
  return run(argc - first, argv + first);
}
