/* twp_scenario: parses scenario files with cJSON into a twp_scenario; every
 * error names the file, the field and the problem. */
#include "twp_scenario.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "twm_types.h"

#define MAX_EXTENDS 8
#define MAX_FILE_BYTES (4 * 1024 * 1024)
#define DEG (M_PI / 180.0)

typedef struct pctx {
  const char *file; /* the scenario named on the command line */
  char *err;
  size_t errlen;
  int rc;           /* first error code, 0 while fine */
} pctx;

static const char *const fault_names[TWP_FAULT_KINDS] = {
  "sensor_bias", "sensor_noise", "sensor_freeze", "leg_stall", "leg_weaken",
  "leg_collapse", "tyre_loss", "payload_shift", "drop_samples", "delay_samples"};
static const char *const sensor_names[TWP_SENS_KINDS] = {"gyro", "accel", "attitude", "leg_angle", "artic_angle"};

const char *twp_fault_name(int kind)
{
  return (kind >= 0 && kind < TWP_FAULT_KINDS) ? fault_names[kind] : "(unknown fault)";
}

const char *twp_sensor_name(int sensor)
{
  return (sensor >= 0 && sensor < TWP_SENS_KINDS) ? sensor_names[sensor] : "(none)";
}

/* Records the first error as "FILE: field 'FIELD': problem". */
static void fail(pctx *c, int code, const char *field, const char *fmt, ...)
{
  char msg[256];
  va_list ap;
  if (c->rc != 0)
    return;
  c->rc = code;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  if (c->errlen > 0)
    snprintf(c->err, c->errlen, "%s: field '%s': %s", c->file, field, msg);
}

static void join(char *out, size_t n, const char *prefix, const char *key)
{
  if (prefix[0] == '\0')
    snprintf(out, n, "%s", key);
  else
    snprintf(out, n, "%s.%s", prefix, key);
}

/* Rejects keys of obj not in the NULL-terminated list. */
static void check_keys(pctx *c, const cJSON *obj, const char *prefix, const char *const *allowed)
{
  const cJSON *it;
  cJSON_ArrayForEach(it, obj)
  {
    int ok = 0;
    for (const char *const *a = allowed; *a != NULL && !ok; a++)
      ok = strcmp(*a, it->string) == 0;
    if (!ok) {
      char f[160];
      join(f, sizeof f, prefix, it->string);
      fail(c, TWB_EPARSE, f, "unknown key");
    }
  }
}

/* A number field in [lo, hi]; *out = def when absent and not required. */
static void get_num(pctx *c, const cJSON *obj, const char *prefix, const char *key, double lo, double hi,
                    int required, double def, double *out)
{
  char f[160];
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(obj, key);
  join(f, sizeof f, prefix, key);
  *out = def;
  if (it == NULL) {
    if (required)
      fail(c, TWB_EPARSE, f, "missing");
    return;
  }
  if (!cJSON_IsNumber(it)) {
    fail(c, TWB_EPARSE, f, "must be a number");
    return;
  }
  if (!isfinite(it->valuedouble) || it->valuedouble < lo || it->valuedouble > hi) {
    fail(c, TWB_EPHYS, f, "%g is outside [%g, %g]", it->valuedouble, lo, hi);
    return;
  }
  *out = it->valuedouble;
}

/* A string field; NULL when absent (an error when required). */
static const char *get_str(pctx *c, const cJSON *obj, const char *prefix, const char *key, int required)
{
  char f[160];
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(obj, key);
  join(f, sizeof f, prefix, key);
  if (it == NULL) {
    if (required)
      fail(c, TWB_EPARSE, f, "missing");
    return NULL;
  }
  if (!cJSON_IsString(it)) {
    fail(c, TWB_EPARSE, f, "must be a string");
    return NULL;
  }
  return it->valuestring;
}

/* A true/false field; *out unchanged when absent. */
static void get_bool(pctx *c, const cJSON *obj, const char *prefix, const char *key, int *out)
{
  char f[160];
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(obj, key);
  join(f, sizeof f, prefix, key);
  if (it == NULL)
    return;
  if (!cJSON_IsBool(it))
    fail(c, TWB_EPARSE, f, "must be true or false");
  else
    *out = cJSON_IsTrue(it);
}

/* Index of s in the NULL-terminated names, or -1 with an error. */
static int pick(pctx *c, const char *field, const char *s, const char *const *names, int n)
{
  for (int i = 0; i < n; i++)
    if (names[i] != NULL && strcmp(names[i], s) == 0)
      return i;
  fail(c, TWB_EPARSE, field, "unknown value \"%s\"", s);
  return -1;
}

/* An object member (NULL when absent; an error when present but no object). */
static const cJSON *get_obj(pctx *c, const cJSON *obj, const char *prefix, const char *key)
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(obj, key);
  if (it != NULL && !cJSON_IsObject(it)) {
    char f[160];
    join(f, sizeof f, prefix, key);
    fail(c, TWB_EPARSE, f, "must be an object");
    return NULL;
  }
  return it;
}

/* ------------------------------------------------------------ units */

typedef struct unit_info {
  const char *name;
  int dim;      /* 0 angle, 1 angular rate, 2 angular acceleration, 3 speed, 4 torque, 5 acceleration */
  double scale; /* to SI */
} unit_info;

static const unit_info units[] = {
  {"rad", 0, 1.0}, {"deg", 0, DEG}, {"rad/s", 1, 1.0}, {"deg/s", 1, DEG}, {"rad/s^2", 2, 1.0},
  {"deg/s^2", 2, DEG}, {"m/s", 3, 1.0}, {"km/h", 3, 1.0 / 3.6}, {"N m", 4, 1.0}, {"m/s^2", 5, 1.0}};

/* obj.value in obj.unit, which must have dimension dim; converted to SI. */
static double get_value(pctx *c, const cJSON *obj, const char *prefix, int dim)
{
  char f[160];
  double v;
  const char *u;
  get_num(c, obj, prefix, "value", -1e9, 1e9, 1, 0.0, &v);
  u = get_str(c, obj, prefix, "unit", 1);
  if (u == NULL)
    return 0.0;
  join(f, sizeof f, prefix, "unit");
  for (size_t i = 0; i < sizeof units / sizeof units[0]; i++) {
    if (strcmp(units[i].name, u) != 0)
      continue;
    if (units[i].dim != dim)
      fail(c, TWB_EPARSE, f, "unit \"%s\" is the wrong kind here", u);
    return v * units[i].scale;
  }
  fail(c, TWB_EPARSE, f, "unknown unit \"%s\"", u);
  return 0.0;
}

/* ------------------------------------------------------------ files and extends */

static cJSON *read_json(pctx *c, const char *path, const char *field)
{
  FILE *f = fopen(path, "rb");
  char *buf;
  long n;
  cJSON *root;
  if (f == NULL) {
    fail(c, TWB_EIO, field, "cannot open %s", path);
    return NULL;
  }
  if (fseek(f, 0, SEEK_END) != 0 || (n = ftell(f)) < 0 || n > MAX_FILE_BYTES || fseek(f, 0, SEEK_SET) != 0) {
    fclose(f);
    fail(c, TWB_EIO, field, "cannot read %s (or larger than %d bytes)", path, MAX_FILE_BYTES);
    return NULL;
  }
  buf = malloc((size_t)n + 1);
  if (buf == NULL || fread(buf, 1, (size_t)n, f) != (size_t)n) {
    free(buf);
    fclose(f);
    fail(c, TWB_EIO, field, "cannot read %s", path);
    return NULL;
  }
  fclose(f);
  buf[n] = '\0';
  root = cJSON_ParseWithLength(buf, (size_t)n);
  if (root == NULL || !cJSON_IsObject(root)) {
    const char *at = cJSON_GetErrorPtr();
    long off = (root == NULL && at != NULL && at >= buf && at <= buf + n) ? (long)(at - buf) : 0;
    fail(c, TWB_EPARSE, "(document)", "%s is not a JSON object (syntax error near byte %ld)", path, off);
    cJSON_Delete(root);
    root = NULL;
  }
  free(buf);
  return root;
}

/* dir of path (with the slash) into out; "" for a bare name. */
static void dir_of(const char *path, char *out, size_t n)
{
  const char *slash = strrchr(path, '/');
  size_t len = slash ? (size_t)(slash - path + 1) : 0;
  if (len >= n)
    len = n - 1;
  memcpy(out, path, len);
  out[len] = '\0';
}

static void resolve(const char *base_file, const char *rel, char *out, size_t n)
{
  char dir[TWP_PATH_MAX];
  if (rel[0] == '/') {
    snprintf(out, n, "%s", rel);
    return;
  }
  dir_of(base_file, dir, sizeof dir);
  snprintf(out, n, "%s%s", dir, rel);
}

/* Merges over into base (base owns the result): objects key by key, the rest replaced. */
static void merge(cJSON *base, const cJSON *over)
{
  const cJSON *it;
  cJSON_ArrayForEach(it, over)
  {
    cJSON *old = cJSON_GetObjectItemCaseSensitive(base, it->string);
    if (old != NULL && cJSON_IsObject(old) && cJSON_IsObject(it)) {
      merge(old, it);
      continue;
    }
    cJSON *copy = cJSON_Duplicate(it, 1);
    if (copy == NULL)
      continue;
    if (old != NULL)
      cJSON_ReplaceItemInObjectCaseSensitive(base, it->string, copy);
    else
      cJSON_AddItemToObject(base, it->string, copy);
  }
}

/* Makes relative "chassis" in doc (from file) absolute-ish (relative to cwd). */
static void fix_chassis_path(pctx *c, cJSON *doc, const char *file)
{
  cJSON *ch = cJSON_GetObjectItemCaseSensitive(doc, "chassis");
  char full[TWP_PATH_MAX];
  if (ch == NULL)
    return;
  if (!cJSON_IsString(ch)) {
    fail(c, TWB_EPARSE, "chassis", "must be a string (a file path)");
    return;
  }
  resolve(file, ch->valuestring, full, sizeof full);
  cJSON_SetValuestring(ch, full);
}

/* The document at path with its "extends" chain merged in; NULL on error. */
static cJSON *load_merged(pctx *c, const char *path, int depth)
{
  cJSON *doc, *ext, *base;
  char base_path[TWP_PATH_MAX];
  if (depth > MAX_EXTENDS) {
    fail(c, TWB_EPARSE, "extends", "chain deeper than %d (a loop?) at %s", MAX_EXTENDS, path);
    return NULL;
  }
  if ((doc = read_json(c, path, depth == 0 ? "(file)" : "extends")) == NULL)
    return NULL;
  fix_chassis_path(c, doc, path);
  ext = cJSON_DetachItemFromObjectCaseSensitive(doc, "extends");
  if (ext == NULL)
    return doc;
  if (!cJSON_IsString(ext)) {
    fail(c, TWB_EPARSE, "extends", "must be a string (a file path)");
    goto fail_ext;
  }
  resolve(path, ext->valuestring, base_path, sizeof base_path);
  if ((base = load_merged(c, base_path, depth + 1)) == NULL)
    goto fail_ext;
  merge(base, doc);
  cJSON_Delete(ext);
  cJSON_Delete(doc);
  return base;
fail_ext:
  cJSON_Delete(ext);
  cJSON_Delete(doc);
  return NULL;
}

/* ------------------------------------------------------------ sections */

static void parse_top(pctx *c, const cJSON *d, twp_scenario *s)
{
  static const char *const keys[] = {"name", "chassis", "duration_s", "step_s", "rate_hz", "seed", "solver",
                                     "fleet", "initial", "tilting_side", "tipover_deg", "ground",
                                     "schedule", "faults", "comment", NULL};
  static const char *const sides[] = {"right", NULL, "left"};
  double seed, tip;
  const char *name, *side, *ch;
  check_keys(c, d, "", keys);
  name = get_str(c, d, "", "name", 0);
  snprintf(s->name, sizeof s->name, "%s", name ? name : "unnamed");
  ch = get_str(c, d, "", "chassis", s->chassis[0] == '\0');
  if (ch != NULL && s->chassis[0] == '\0')
    snprintf(s->chassis, sizeof s->chassis, "%s", ch);
  get_num(c, d, "", "duration_s", 1e-3, 1e5, 1, 0.0, &s->duration);
  get_num(c, d, "", "step_s", 1e-5, 0.01, 0, 0.001, &s->step);
  get_num(c, d, "", "rate_hz", 0.1, 1000.0, 0, 100.0, &s->rate);
  get_num(c, d, "", "seed", 0, 9007199254740991.0, 0, 1.0, &seed);
  s->seed = (uint64_t)seed;
  side = get_str(c, d, "", "tilting_side", 0);
  s->tilting_side = side ? pick(c, "tilting_side", side, sides, 3) - 1 : 1;
  get_num(c, d, "", "tipover_deg", 5.0, 90.0, 0, 60.0, &tip);
  s->tipover_angle = tip * DEG;
}

static void parse_solver(pctx *c, const cJSON *d, twp_scenario *s)
{
  static const char *const keys[] = {"kind", "iterations", "speculative", NULL};
  static const char *const kinds[] = {"step", "quickstep", NULL};
  const cJSON *o = get_obj(c, d, "", "solver");
  const char *k;
  double it;
  s->quickstep = 0;
  s->iterations = 0;
  s->speculative = 1;
  if (o == NULL)
    return;
  check_keys(c, o, "solver", keys);
  k = get_str(c, o, "solver", "kind", 1);
  if (k != NULL)
    s->quickstep = pick(c, "solver.kind", k, kinds, 2);
  get_num(c, o, "solver", "iterations", 1, 1000, 0, 50, &it);
  s->iterations = (int)it;
  get_bool(c, o, "solver", "speculative", &s->speculative);
}

static void parse_fleet(pctx *c, const cJSON *d, twp_scenario *s)
{
  static const char *const keys[] = {"base_id", "count", "stagger_s", NULL};
  const cJSON *o = get_obj(c, d, "", "fleet");
  double id = 1, n = 1;
  s->stagger = 0.0;
  if (o != NULL) {
    check_keys(c, o, "fleet", keys);
    get_num(c, o, "fleet", "base_id", 0, 4e9, 0, 1, &id);
    get_num(c, o, "fleet", "count", 1, 1024, 0, 1, &n);
    get_num(c, o, "fleet", "stagger_s", 0, 1e4, 0, 0, &s->stagger);
  }
  s->base_id = (uint32_t)id;
  s->fleet = (int)n;
}

static void parse_leg_angles(pctx *c, const cJSON *o, twp_scenario *s)
{
  const cJSON *a = cJSON_GetObjectItemCaseSensitive(o, "leg_deg");
  for (int k = 0; k < 4; k++)
    s->theta[k] = NAN;
  if (a == NULL)
    return;
  if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != 4) {
    fail(c, TWB_EPARSE, "initial.leg_deg", "must be an array of 4 numbers (FL, FR, RL, RR)");
    return;
  }
  for (int k = 0; k < 4; k++) {
    const cJSON *e = cJSON_GetArrayItem(a, k);
    char f[64];
    snprintf(f, sizeof f, "initial.leg_deg[%d]", k);
    if (!cJSON_IsNumber(e) || fabs(e->valuedouble) > 90.0)
      fail(c, TWB_EPHYS, f, "must be a number in [-90, 90]");
    else
      s->theta[k] = e->valuedouble * DEG;
  }
}

static void parse_initial(pctx *c, const cJSON *d, twp_scenario *s)
{
  static const char *const keys[] = {"x_m", "y_m", "yaw_deg", "speed_m_s", "artic_deg", "leg_deg", NULL};
  const cJSON *o = get_obj(c, d, "", "initial");
  double yaw = 0, art = 0;
  s->pos[0] = s->pos[1] = 0.0;
  s->speed = 0.0;
  parse_leg_angles(c, o, s);
  if (o != NULL) {
    check_keys(c, o, "initial", keys);
    get_num(c, o, "initial", "x_m", -1e4, 1e4, 0, 0, &s->pos[0]);
    get_num(c, o, "initial", "y_m", -1e4, 1e4, 0, 0, &s->pos[1]);
    get_num(c, o, "initial", "yaw_deg", -360, 360, 0, 0, &yaw);
    get_num(c, o, "initial", "speed_m_s", -15, 15, 0, 0, &s->speed);
    get_num(c, o, "initial", "artic_deg", -60, 60, 0, 0, &art);
  }
  s->yaw = yaw * DEG;
  s->gamma = art * DEG;
}

static void parse_obstacle(pctx *c, const cJSON *o, const char *p, twm_ground *g)
{
  static const char *const keys[] = {"kind", "x_m", "y_m", "length_m", "width_m", "radius_m", "height_m", NULL};
  static const char *const kinds[] = {"block", "bump", NULL};
  const char *k;
  double x, y, len = 0, wid = 0, rad = 0, h;
  int kind = 0;
  char f[96];
  if (!cJSON_IsObject(o)) {
    fail(c, TWB_EPARSE, p, "must be an object");
    return;
  }
  check_keys(c, o, p, keys);
  k = get_str(c, o, p, "kind", 1);
  join(f, sizeof f, p, "kind");
  if (k != NULL)
    kind = pick(c, f, k, kinds, 2);
  get_num(c, o, p, "x_m", -1e4, 1e4, 1, 0, &x);
  get_num(c, o, p, "y_m", -1e4, 1e4, 1, 0, &y);
  get_num(c, o, p, "height_m", -2.0, 2.0, 1, 0, &h);
  if (kind == TWM_OBST_BLOCK) {
    get_num(c, o, p, "length_m", 0.01, 1e3, 1, 0, &len);
    get_num(c, o, p, "width_m", 0.01, 1e3, 1, 0, &wid);
  } else {
    get_num(c, o, p, "radius_m", 0.01, 1e2, 1, 0, &rad);
  }
  if (c->rc != 0)
    return;
  if (kind == TWM_OBST_BLOCK && h <= 0.0)
    fail(c, TWB_EPHYS, p, "a block needs height_m > 0 (use a bump with negative height for a pit)");
  else if (twm_ground_add(g, kind, x, y, kind == TWM_OBST_BLOCK ? len / 2 : rad, wid / 2, h) != 0)
    fail(c, TWB_EPHYS, p, "cannot add (more than %d obstacles, or a bad size)", TWM_GROUND_MAX_OBSTACLES);
}

static void parse_obstacles(pctx *c, const cJSON *gj, twp_ground_spec *g)
{
  const cJSON *a = cJSON_GetObjectItemCaseSensitive(gj, "obstacles"), *it;
  int i = 0;
  if (a == NULL)
    return;
  if (!cJSON_IsArray(a)) {
    fail(c, TWB_EPARSE, "ground.obstacles", "must be an array");
    return;
  }
  cJSON_ArrayForEach(it, a)
  {
    char p[64];
    snprintf(p, sizeof p, "ground.obstacles[%d]", i++);
    parse_obstacle(c, it, p, &g->shape);
  }
}

static void parse_rough(pctx *c, const cJSON *gj, twp_ground_spec *g)
{
  static const char *const keys[] = {"rms_m", "wavelength_m", "seed", NULL};
  const cJSON *o = get_obj(c, gj, "ground", "rough");
  double seed = 0;
  g->rough_rms = 0.0;
  g->rough_length = 1.0;
  if (o == NULL)
    return;
  check_keys(c, o, "ground.rough", keys);
  get_num(c, o, "ground.rough", "rms_m", 0.0, 0.5, 1, 0, &g->rough_rms);
  get_num(c, o, "ground.rough", "wavelength_m", 0.2, 100.0, 1, 0, &g->rough_length);
  get_num(c, o, "ground.rough", "seed", 0, 9007199254740991.0, 0, 1, &seed);
  g->rough_seed = (uint64_t)seed;
}

static void parse_extent(pctx *c, const cJSON *gj, twp_ground_spec *g)
{
  const cJSON *a = cJSON_GetObjectItemCaseSensitive(gj, "extent_m");
  static const double def[4] = {-20.0, 80.0, -10.0, 10.0};
  memcpy(g->extent, def, sizeof def);
  if (a == NULL)
    return;
  if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != 4) {
    fail(c, TWB_EPARSE, "ground.extent_m", "must be [x0, x1, y0, y1]");
    return;
  }
  for (int i = 0; i < 4; i++) {
    const cJSON *e = cJSON_GetArrayItem(a, i);
    if (!cJSON_IsNumber(e) || !isfinite(e->valuedouble)) {
      fail(c, TWB_EPARSE, "ground.extent_m", "element %d must be a number", i);
      return;
    }
    g->extent[i] = e->valuedouble;
  }
  if (!(g->extent[1] > g->extent[0] + 1.0 && g->extent[3] > g->extent[2] + 1.0))
    fail(c, TWB_EPHYS, "ground.extent_m", "needs x1 > x0 + 1 and y1 > y0 + 1");
}

static void parse_tilt(pctx *c, const cJSON *gj, twp_ground_spec *g)
{
  static const char *const keys[] = {"rate_deg_s", "start_s", "max_deg", NULL};
  const cJSON *o = get_obj(c, gj, "ground", "tilt");
  double rate = 0, mx = 0;
  g->tilt_start = 0.0;
  if (o != NULL) {
    check_keys(c, o, "ground.tilt", keys);
    get_num(c, o, "ground.tilt", "rate_deg_s", -10.0, 10.0, 1, 0, &rate);
    get_num(c, o, "ground.tilt", "start_s", 0.0, 1e4, 0, 0, &g->tilt_start);
    get_num(c, o, "ground.tilt", "max_deg", 0.0, 89.0, 0, 80.0, &mx);
  }
  g->tilt_rate = rate * DEG;
  g->tilt_max = mx * DEG;
}

static void parse_ground(pctx *c, const cJSON *d, twp_ground_spec *g)
{
  static const char *const keys[] = {"slope_deg", "slope_heading_deg", "friction", "obstacles", "rough",
                                     "extent_m", "cell_m", "tilt", NULL};
  const cJSON *gj = get_obj(c, d, "", "ground");
  double slope = 0, heading = 90;
  memset(g, 0, sizeof *g);
  twm_ground_flat(&g->shape);
  g->friction = 1.0;
  g->cell = 0.1;
  parse_extent(c, gj, g);
  parse_tilt(c, gj, g);
  parse_rough(c, gj, g);
  if (gj == NULL)
    return;
  check_keys(c, gj, "ground", keys);
  get_num(c, gj, "ground", "slope_deg", -45.0, 45.0, 0, 0, &slope);
  get_num(c, gj, "ground", "slope_heading_deg", -360, 360, 0, 90, &heading);
  get_num(c, gj, "ground", "friction", 0.05, 5.0, 0, 1.0, &g->friction);
  get_num(c, gj, "ground", "cell_m", 0.02, 1.0, 0, 0.1, &g->cell);
  twm_ground_set_slope(&g->shape, slope * DEG, heading * DEG);
  parse_obstacles(c, gj, g);
}

/* "which" of a leg action: a side name or an array of leg indices. */
static unsigned parse_which(pctx *c, const cJSON *o, const char *p, int tilting_side)
{
  static const char *const names[] = {"all", "left", "right", "front", "rear", "tilting", "other", NULL};
  static const unsigned masks[] = {0xF, 0x5, 0xA, 0x3, 0xC};
  const cJSON *w = cJSON_GetObjectItemCaseSensitive(o, "which");
  char f[96];
  unsigned m = 0;
  join(f, sizeof f, p, "which");
  if (cJSON_IsString(w)) {
    int i = pick(c, f, w->valuestring, names, 7);
    if (i < 0)
      return 0;
    if (i < 5)
      return masks[i];
    return ((i == 5) == (tilting_side > 0)) ? 0x5 : 0xA;
  }
  if (!cJSON_IsArray(w) || cJSON_GetArraySize(w) < 1) {
    fail(c, TWB_EPARSE, f, "must be a side (all, left, right, front, rear, tilting, other) or leg indices");
    return 0;
  }
  const cJSON *e;
  cJSON_ArrayForEach(e, w)
  {
    if (!cJSON_IsNumber(e) || e->valuedouble < 0 || e->valuedouble > 3 || e->valuedouble != (int)e->valuedouble) {
      fail(c, TWB_EPARSE, f, "leg indices must be integers 0..3 (FL, FR, RL, RR)");
      return 0;
    }
    m |= 1u << (int)e->valuedouble;
  }
  return m;
}

/* The unit dimension of a mode's value, or -1 when the mode takes none. */
static int mode_dim(int target, int mode)
{
  static const int joint_dim[] = {-1, 0, 1, 2};
  if (target != TWP_ACT_DRIVE)
    return (mode >= TWP_MODE_HOLD && mode <= TWP_MODE_ACCEL) ? joint_dim[mode] : -2;
  if (mode == TWP_MODE_SPEED)
    return 3;
  if (mode == TWP_MODE_TORQUE)
    return 4;
  return mode == TWP_MODE_COAST ? -1 : -2;
}

static void parse_action(pctx *c, const cJSON *o, const char *p, int tilting_side, twp_action *a)
{
  static const char *const keys[] = {"t_s", "duration_s", "actuator", "which", "mode", "value", "unit",
                                     "toward", "comment", NULL};
  static const char *const acts[] = {"legs", "steer", "drive", NULL};
  static const char *const modes[] = {"hold", "position", "rate", "accel", "speed", "torque", "coast", NULL};
  static const char *const toward[] = {"tilting", "away", NULL};
  const char *s;
  char f[96];
  int dim;
  if (!cJSON_IsObject(o)) {
    fail(c, TWB_EPARSE, p, "must be an object");
    return;
  }
  check_keys(c, o, p, keys);
  get_num(c, o, p, "t_s", 0.0, 1e5, 1, 0, &a->t);
  get_num(c, o, p, "duration_s", 1e-6, 1e5, 0, INFINITY, &a->duration);
  join(f, sizeof f, p, "actuator");
  s = get_str(c, o, p, "actuator", 1);
  a->target = s ? pick(c, f, s, acts, 3) : 0;
  join(f, sizeof f, p, "mode");
  s = get_str(c, o, p, "mode", 1);
  a->mode = s ? pick(c, f, s, modes, 7) : 0;
  if (c->rc != 0)
    return;
  if ((dim = mode_dim(a->target, a->mode)) == -2) {
    fail(c, TWB_EPARSE, f, "mode \"%s\" does not apply to actuator \"%s\"", modes[a->mode], acts[a->target]);
    return;
  }
  a->value = dim >= 0 ? get_value(c, o, p, dim) : 0.0;
  a->mask = a->target == TWP_ACT_STEER ? 1u : a->target == TWP_ACT_DRIVE ? 0xFu : parse_which(c, o, p, tilting_side);
  s = get_str(c, o, p, "toward", 0);
  if (s != NULL) {
    join(f, sizeof f, p, "toward");
    if (a->target != TWP_ACT_STEER)
      fail(c, TWB_EPARSE, f, "only steering has a direction toward or away from the tilting side");
    /* gamma > 0 turns the rear frame counter-clockwise (its tail to the
     * right), which turns the machine to the right: toward the left is gamma < 0. */
    else if (pick(c, f, s, toward, 2) >= 0)
      a->value = -fabs(a->value) * (strcmp(s, "tilting") == 0 ? tilting_side : -tilting_side);
  }
}

/* Parses the array d[key] into up to max entries, *n of them, calling
 * one(c, item, "key[i]", s, i) for each; errors name the entry. */
static void parse_list(pctx *c, const cJSON *d, const char *key, const char *what, int max, int *n,
                       twp_scenario *s, void (*one)(pctx *, const cJSON *, const char *, twp_scenario *, int))
{
  const cJSON *a = cJSON_GetObjectItemCaseSensitive(d, key), *it;
  *n = 0;
  if (a == NULL)
    return;
  if (!cJSON_IsArray(a)) {
    fail(c, TWB_EPARSE, key, "must be an array of %s", what);
    return;
  }
  cJSON_ArrayForEach(it, a)
  {
    char p[48];
    snprintf(p, sizeof p, "%s[%d]", key, *n);
    if (*n == max) {
      fail(c, TWB_EPARSE, p, "more than %d %s", max, what);
      return;
    }
    one(c, it, p, s, (*n)++);
  }
}

static void one_action(pctx *c, const cJSON *it, const char *p, twp_scenario *s, int i)
{
  parse_action(c, it, p, s->tilting_side, &s->action[i]);
}

static void parse_schedule(pctx *c, const cJSON *d, twp_scenario *s)
{
  parse_list(c, d, "schedule", "actions", TWP_MAX_ACTIONS, &s->n_actions, s, one_action);
}

/* The sensor fault's fields: sensor, axis/leg index, value in its unit. */
static void parse_sensor_fault(pctx *c, const cJSON *o, const char *p, twp_fault *ft)
{
  static const int dims[TWP_SENS_KINDS] = {1, 5, 0, 0, 0};
  static const int max_index[TWP_SENS_KINDS] = {2, 2, 2, 3, -1};
  const char *s = get_str(c, o, p, "sensor", 1);
  char f[96];
  double idx;
  join(f, sizeof f, p, "sensor");
  ft->sensor = s ? pick(c, f, s, sensor_names, TWP_SENS_KINDS) : 0;
  if (c->rc != 0)
    return;
  get_num(c, o, p, "index", -1, max_index[ft->sensor], 0, -1, &idx);
  ft->index = (int)idx;
  if (ft->kind != TWP_FAULT_SENSOR_FREEZE)
    ft->value = get_value(c, o, p, dims[ft->sensor]);
  if (ft->kind == TWP_FAULT_SENSOR_NOISE && ft->value < 0.0)
    fail(c, TWB_EPHYS, p, "a noise standard deviation must be >= 0");
}

static void parse_payload(pctx *c, const cJSON *o, const char *p, twp_fault *ft)
{
  const cJSON *a = cJSON_GetObjectItemCaseSensitive(o, "pos_m");
  char f[96];
  get_num(c, o, p, "mass_kg", 1.0, 1e5, 1, 0, &ft->value);
  join(f, sizeof f, p, "pos_m");
  if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != 3) {
    fail(c, TWB_EPARSE, f, "must be [x, y, z] in the front frame O, m");
    return;
  }
  for (int i = 0; i < 3; i++) {
    const cJSON *e = cJSON_GetArrayItem(a, i);
    if (!cJSON_IsNumber(e) || fabs(e->valuedouble) > 20.0) {
      fail(c, TWB_EPHYS, f, "element %d must be a number within 20 m of O", i);
      return;
    }
    ft->pos[i] = e->valuedouble;
  }
}

static void parse_fault_params(pctx *c, const cJSON *o, const char *p, twp_fault *ft)
{
  double idx;
  switch (ft->kind) {
  case TWP_FAULT_SENSOR_BIAS:
  case TWP_FAULT_SENSOR_NOISE:
  case TWP_FAULT_SENSOR_FREEZE:
    parse_sensor_fault(c, o, p, ft);
    break;
  case TWP_FAULT_LEG_STALL:
  case TWP_FAULT_LEG_COLLAPSE:
  case TWP_FAULT_LEG_WEAKEN:
    get_num(c, o, p, "leg", 0, 3, 1, 0, &idx);
    ft->index = (int)idx;
    if (ft->kind == TWP_FAULT_LEG_WEAKEN)
      get_num(c, o, p, "factor", 0.0, 0.999, 1, 0, &ft->value);
    break;
  case TWP_FAULT_TYRE_LOSS:
    get_num(c, o, p, "wheel", 0, 3, 1, 0, &idx);
    ft->index = (int)idx;
    get_num(c, o, p, "factor", 0.01, 0.999, 1, 0, &ft->value);
    break;
  case TWP_FAULT_PAYLOAD_SHIFT:
    parse_payload(c, o, p, ft);
    break;
  case TWP_FAULT_DROP_SAMPLES:
    get_num(c, o, p, "probability", 0.0, 1.0, 1, 0, &ft->value);
    break;
  default:
    get_num(c, o, p, "delay_s", 1e-3, 10.0, 1, 0, &ft->value);
    break;
  }
}

static void parse_fault(pctx *c, const cJSON *o, const char *p, twp_fault *ft)
{
  static const char *const keys[] = {"t_s", "duration_s", "kind", "sensor", "index", "value", "unit", "leg",
                                     "wheel", "factor", "mass_kg", "pos_m", "probability", "delay_s",
                                     "comment", NULL};
  const char *k;
  char f[96];
  if (!cJSON_IsObject(o)) {
    fail(c, TWB_EPARSE, p, "must be an object");
    return;
  }
  memset(ft, 0, sizeof *ft);
  ft->sensor = -1;
  ft->index = -1;
  check_keys(c, o, p, keys);
  get_num(c, o, p, "t_s", 0.0, 1e5, 1, 0, &ft->t);
  get_num(c, o, p, "duration_s", 1e-6, 1e5, 0, INFINITY, &ft->duration);
  join(f, sizeof f, p, "kind");
  k = get_str(c, o, p, "kind", 1);
  ft->kind = k ? pick(c, f, k, fault_names, TWP_FAULT_KINDS) : 0;
  if (c->rc == 0)
    parse_fault_params(c, o, p, ft);
}

static void one_fault(pctx *c, const cJSON *it, const char *p, twp_scenario *s, int i)
{
  parse_fault(c, it, p, &s->fault[i]);
}

static void parse_faults(pctx *c, const cJSON *d, twp_scenario *s)
{
  parse_list(c, d, "faults", "faults", TWP_MAX_FAULTS, &s->n_faults, s, one_fault);
}

/* Cross-field checks once every field is read. */
static void check_timing(pctx *c, twp_scenario *s)
{
  double per = 1.0 / (s->rate * s->step);
  if (fabs(per - floor(per + 0.5)) > 1e-6 || floor(per + 0.5) < 1.0)
    fail(c, TWB_EPHYS, "rate_hz", "%g Hz is not a whole divisor of the step rate %g Hz", s->rate, 1.0 / s->step);
}

int twp_scenario_load(const char *path, const char *chassis_override, twp_scenario *out, char *err,
                      size_t errlen)
{
  pctx c = {path, err, errlen, 0};
  cJSON *doc;
  if (path == NULL || out == NULL)
    return TWB_EINVAL;
  memset(out, 0, sizeof *out);
  snprintf(out->path, sizeof out->path, "%s", path);
  if (chassis_override != NULL)
    snprintf(out->chassis, sizeof out->chassis, "%s", chassis_override);
  if ((doc = load_merged(&c, path, 0)) == NULL)
    return c.rc ? c.rc : TWB_EPARSE;
  parse_top(&c, doc, out);
  parse_solver(&c, doc, out);
  parse_fleet(&c, doc, out);
  parse_initial(&c, doc, out);
  parse_ground(&c, doc, &out->ground);
  parse_schedule(&c, doc, out);
  parse_faults(&c, doc, out);
  if (c.rc == 0)
    check_timing(&c, out);
  cJSON_Delete(doc);
  return c.rc;
}
