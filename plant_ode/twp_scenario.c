/* twp_scenario: parses scenario files with cJSON into a twp_scenario (the
 * file, its "extends" chain, the top-level sections; the ground, schedule
 * and faults in twp_scenario_ground.c and twp_scenario_events.c); every error
 * names the file, the field and the problem. */
#include "twp_scenario.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "twp_scenario_internal.h"

#define MAX_EXTENDS 8
#define MAX_FILE_BYTES (4 * 1024 * 1024)

/* ------------------------------------------------------------ field readers */

void twp__sc_fail(twp__sctx *c, int code, const char *field, const char *fmt, ...)
{
  char msg[320];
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

/* Records the first error from a twb_quantity reader ("field 'F': problem"). */
static void fail_quantity(twp__sctx *c, int code, const char *msg)
{
  if (c->rc != 0)
    return;
  c->rc = code;
  if (c->errlen > 0)
    snprintf(c->err, c->errlen, "%s: %s", c->file, msg);
}

void twp__sc_join(char *out, size_t n, const char *prefix, const char *key)
{
  if (prefix[0] == '\0')
    snprintf(out, n, "%s", key);
  else
    snprintf(out, n, "%s.%s", prefix, key);
}

static int allowed_key(const char *key, const char *const *allowed)
{
  for (; *allowed != NULL; allowed++)
    if (strcmp(*allowed, key) == 0)
      return 1;
  return 0;
}

void twp__sc_keys(twp__sctx *c, const cJSON *obj, const char *prefix, const char *const *allowed)
{
  const cJSON *it;
  cJSON_ArrayForEach(it, obj)
  {
    char f[160], msg[320];
    int rc;
    if (allowed_key(it->string, allowed))
      continue;
    if ((rc = twb_quantity_old_form(obj, it, prefix, allowed, msg, sizeof msg)) != 0) {
      fail_quantity(c, rc, msg);
      continue;
    }
    twp__sc_join(f, sizeof f, prefix, it->string);
    twp__sc_fail(c, TWB_EPARSE, f, "unknown key");
  }
}

/* obj's member key, or NULL (an error when required) with its path in f. */
static const cJSON *member(twp__sctx *c, const cJSON *obj, const char *prefix, const char *key, int required,
                           char *f, size_t n)
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(obj, key);
  twp__sc_join(f, n, prefix, key);
  if (it == NULL && required)
    twp__sc_fail(c, TWB_EPARSE, f, "missing");
  return it;
}

void twp__sc_num(twp__sctx *c, const cJSON *obj, const char *prefix, const char *key, double lo, double hi,
                 int required, double def, double *out)
{
  char f[160], msg[320];
  const cJSON *it = member(c, obj, prefix, key, required, f, sizeof f);
  int rc;
  *out = def;
  if (it != NULL && (rc = twb_quantity_number(it, f, lo, hi, out, msg, sizeof msg)) != 0) {
    *out = def;
    fail_quantity(c, rc, msg);
  }
}

void twp__sc_qty(twp__sctx *c, const cJSON *obj, const char *prefix, const char *key, twb_kind kind, double lo,
                 double hi, int required, double def, double *out)
{
  char f[160], msg[320];
  const cJSON *it = member(c, obj, prefix, key, required, f, sizeof f);
  int rc;
  *out = def;
  if (it != NULL && (rc = twb_quantity_scalar(it, f, kind, lo, hi, out, msg, sizeof msg)) != 0) {
    *out = def;
    fail_quantity(c, rc, msg);
  }
}

int twp__sc_array(twp__sctx *c, const cJSON *obj, const char *prefix, const char *key, twb_kind kind, int n,
                  double lo, double hi, int required, double *out)
{
  char f[160], msg[320];
  const cJSON *it = member(c, obj, prefix, key, required, f, sizeof f);
  int rc;
  if (it == NULL)
    return 0;
  if ((rc = twb_quantity_array(it, f, kind, n, lo, hi, out, msg, sizeof msg)) != 0) {
    fail_quantity(c, rc, msg);
    return 0;
  }
  return 1;
}

const char *twp__sc_str(twp__sctx *c, const cJSON *obj, const char *prefix, const char *key, int required)
{
  char f[160];
  const cJSON *it = member(c, obj, prefix, key, required, f, sizeof f);
  if (it == NULL)
    return NULL;
  if (!cJSON_IsString(it)) {
    twp__sc_fail(c, TWB_EPARSE, f, "must be a string");
    return NULL;
  }
  return it->valuestring;
}

/* A true/false field; *out unchanged when absent. */
static void get_bool(twp__sctx *c, const cJSON *obj, const char *prefix, const char *key, int *out)
{
  char f[160];
  const cJSON *it = member(c, obj, prefix, key, 0, f, sizeof f);
  if (it == NULL)
    return;
  if (!cJSON_IsBool(it))
    twp__sc_fail(c, TWB_EPARSE, f, "must be true or false");
  else
    *out = cJSON_IsTrue(it);
}

int twp__sc_pick(twp__sctx *c, const char *field, const char *s, const char *const *names, int n)
{
  for (int i = 0; i < n; i++)
    if (names[i] != NULL && strcmp(names[i], s) == 0)
      return i;
  twp__sc_fail(c, TWB_EPARSE, field, "unknown value \"%s\"", s);
  return -1;
}

const cJSON *twp__sc_obj(twp__sctx *c, const cJSON *obj, const char *prefix, const char *key)
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(obj, key);
  if (it != NULL && !cJSON_IsObject(it)) {
    char f[160];
    twp__sc_join(f, sizeof f, prefix, key);
    twp__sc_fail(c, TWB_EPARSE, f, "must be an object");
    return NULL;
  }
  return it;
}

/* ------------------------------------------------------------ files and extends */

/* The JSON object in the n bytes at buf (read from path); NULL on error. */
static cJSON *parse_json(twp__sctx *c, const char *buf, size_t n, const char *path)
{
  cJSON *root = cJSON_ParseWithLength(buf, n);
  if (root == NULL || !cJSON_IsObject(root)) {
    const char *at = cJSON_GetErrorPtr();
    long off = (root == NULL && at != NULL && at >= buf && at <= buf + n) ? (long)(at - buf) : 0;
    twp__sc_fail(c, TWB_EPARSE, "(document)", "%s is not a JSON object (syntax error near byte %ld)", path,
                 off);
    cJSON_Delete(root);
    root = NULL;
  }
  return root;
}

static cJSON *read_json(twp__sctx *c, const char *path, const char *field)
{
  FILE *f = fopen(path, "rb");
  char *buf;
  long n;
  cJSON *root;
  if (f == NULL) {
    twp__sc_fail(c, TWB_EIO, field, "cannot open %s", path);
    return NULL;
  }
  if (fseek(f, 0, SEEK_END) != 0 || (n = ftell(f)) < 0 || n > MAX_FILE_BYTES || fseek(f, 0, SEEK_SET) != 0) {
    fclose(f);
    twp__sc_fail(c, TWB_EIO, field, "cannot read %s (or larger than %d bytes)", path, MAX_FILE_BYTES);
    return NULL;
  }
  buf = malloc((size_t)n + 1);
  if (buf == NULL || fread(buf, 1, (size_t)n, f) != (size_t)n) {
    free(buf);
    fclose(f);
    twp__sc_fail(c, TWB_EIO, field, "cannot read %s", path);
    return NULL;
  }
  fclose(f);
  buf[n] = '\0';
  root = parse_json(c, buf, (size_t)n, path);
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
static void fix_chassis_path(twp__sctx *c, cJSON *doc, const char *file)
{
  cJSON *ch = cJSON_GetObjectItemCaseSensitive(doc, "chassis");
  char full[TWP_PATH_MAX];
  if (ch == NULL)
    return;
  if (!cJSON_IsString(ch)) {
    twp__sc_fail(c, TWB_EPARSE, "chassis", "must be a string (a file path)");
    return;
  }
  resolve(file, ch->valuestring, full, sizeof full);
  cJSON_SetValuestring(ch, full);
}

static cJSON *load_merged(twp__sctx *c, const char *path, int depth);

/* doc (read from path, depth files down the chain; consumed) with its
 * "extends" chain merged in; NULL on error. */
static cJSON *merge_extends(twp__sctx *c, cJSON *doc, const char *path, int depth)
{
  cJSON *ext, *base;
  char base_path[TWP_PATH_MAX];
  fix_chassis_path(c, doc, path);
  ext = cJSON_DetachItemFromObjectCaseSensitive(doc, "extends");
  if (ext == NULL)
    return doc;
  if (!cJSON_IsString(ext)) {
    twp__sc_fail(c, TWB_EPARSE, "extends", "must be a string (a file path)");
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

/* The document at path with its "extends" chain merged in; NULL on error. */
static cJSON *load_merged(twp__sctx *c, const char *path, int depth)
{
  cJSON *doc;
  if (depth > MAX_EXTENDS) {
    twp__sc_fail(c, TWB_EPARSE, "extends", "chain deeper than %d (a loop?) at %s", MAX_EXTENDS, path);
    return NULL;
  }
  if ((doc = read_json(c, path, depth == 0 ? "(file)" : "extends")) == NULL)
    return NULL;
  return merge_extends(c, doc, path, depth);
}

/* ------------------------------------------------------------ sections */

static void parse_top(twp__sctx *c, const cJSON *d, twp_scenario *s)
{
  static const char *const keys[] = {"name", "chassis", "duration", "step", "rate", "seed", "solver",
                                     "fleet", "initial", "tilting_side", "tipover", "ground",
                                     "tyre", "schedule", "faults", "comment", NULL};
  static const char *const sides[] = {"right", NULL, "left"};
  double seed;
  const char *name, *side, *ch;
  twp__sc_keys(c, d, "", keys);
  name = twp__sc_str(c, d, "", "name", 0);
  snprintf(s->name, sizeof s->name, "%s", name ? name : "unnamed");
  ch = twp__sc_str(c, d, "", "chassis", s->chassis[0] == '\0');
  if (ch != NULL && s->chassis[0] == '\0')
    snprintf(s->chassis, sizeof s->chassis, "%s", ch);
  twp__sc_qty(c, d, "", "duration", TWB_TIME, 1e-3, 1e5, 1, 0.0, &s->duration);
  twp__sc_qty(c, d, "", "step", TWB_TIME, 1e-5, 0.01, 0, 0.001, &s->step);
  twp__sc_qty(c, d, "", "rate", TWB_FREQUENCY, 0.1, 1000.0, 0, 100.0, &s->rate);
  twp__sc_num(c, d, "", "seed", 0, 9007199254740991.0, 0, 1.0, &seed);
  s->seed = (uint64_t)seed;
  side = twp__sc_str(c, d, "", "tilting_side", 0);
  s->tilting_side = side ? twp__sc_pick(c, "tilting_side", side, sides, 3) - 1 : 1;
  twp__sc_qty(c, d, "", "tipover", TWB_ANGLE,
              5.0 * TWB_RAD_PER_DEG, 90.0 * TWB_RAD_PER_DEG, 0, 60.0 * TWB_RAD_PER_DEG, &s->tipover_angle);
}

static void parse_solver(twp__sctx *c, const cJSON *d, twp_scenario *s)
{
  static const char *const keys[] = {"kind", "iterations", "speculative", NULL};
  static const char *const kinds[] = {"step", "quickstep", NULL};
  const cJSON *o = twp__sc_obj(c, d, "", "solver");
  const char *k;
  double it;
  s->quickstep = 0;
  s->iterations = 0;
  s->speculative = 1;
  if (o == NULL)
    return;
  twp__sc_keys(c, o, "solver", keys);
  k = twp__sc_str(c, o, "solver", "kind", 1);
  if (k != NULL)
    s->quickstep = twp__sc_pick(c, "solver.kind", k, kinds, 2);
  twp__sc_num(c, o, "solver", "iterations", 1, 1000, 0, 50, &it);
  s->iterations = (int)it;
  get_bool(c, o, "solver", "speculative", &s->speculative);
}

int twp_tyre_slides(const twp_tyre_spec *t)
{
  return t->mode == TWP_TYRE_FIALA && t->cornering == 0.0;
}

/* "tyre": {"mode": "stick" | "fiala", "cornering_stiffness" (fiala only,
 * default 0), "damping" (default: the chassis's cz)}. */
static void parse_tyre(twp__sctx *c, const cJSON *d, twp_tyre_spec *t)
{
  static const char *const keys[] = {"mode", "cornering_stiffness", "damping", NULL};
  static const char *const modes[] = {"stick", "fiala", NULL};
  const cJSON *o = twp__sc_obj(c, d, "", "tyre");
  const char *m;
  *t = (twp_tyre_spec){TWP_TYRE_STICK, 0.0, NAN};
  if (o == NULL)
    return;
  twp__sc_keys(c, o, "tyre", keys);
  if ((m = twp__sc_str(c, o, "tyre", "mode", 1)) != NULL)
    t->mode = twp__sc_pick(c, "tyre.mode", m, modes, 2);
  twp__sc_qty(c, o, "tyre", "cornering_stiffness", TWB_CORNERING, 0.0, 1e8, 0, 0.0, &t->cornering);
  twp__sc_qty(c, o, "tyre", "damping", TWB_DAMPING, 0.0, 1e8, 0, NAN, &t->damping);
  if (t->mode != TWP_TYRE_FIALA && cJSON_GetObjectItemCaseSensitive(o, "cornering_stiffness") != NULL)
    twp__sc_fail(c, TWB_EPARSE, "tyre.cornering_stiffness", "only the \"fiala\" mode has a cornering stiffness");
}

static void parse_fleet(twp__sctx *c, const cJSON *d, twp_scenario *s)
{
  static const char *const keys[] = {"base_id", "count", "stagger", NULL};
  const cJSON *o = twp__sc_obj(c, d, "", "fleet");
  double id = 1, n = 1;
  s->stagger = 0.0;
  if (o != NULL) {
    twp__sc_keys(c, o, "fleet", keys);
    twp__sc_num(c, o, "fleet", "base_id", 0, 4e9, 0, 1, &id);
    twp__sc_num(c, o, "fleet", "count", 1, 1024, 0, 1, &n);
    twp__sc_qty(c, o, "fleet", "stagger", TWB_TIME, 0, 1e4, 0, 0, &s->stagger);
  }
  s->base_id = (uint32_t)id;
  s->fleet = (int)n;
}

static void parse_initial(twp__sctx *c, const cJSON *d, twp_scenario *s)
{
  static const char *const keys[] = {"x", "y", "yaw", "speed", "artic", "leg", NULL};
  const cJSON *o = twp__sc_obj(c, d, "", "initial");
  for (int k = 0; k < 4; k++)
    s->theta[k] = NAN;
  s->pos[0] = s->pos[1] = 0.0;
  s->yaw = s->speed = s->gamma = 0.0;
  if (o == NULL)
    return;
  twp__sc_keys(c, o, "initial", keys);
  twp__sc_qty(c, o, "initial", "x", TWB_LENGTH, -1e4, 1e4, 0, 0, &s->pos[0]);
  twp__sc_qty(c, o, "initial", "y", TWB_LENGTH, -1e4, 1e4, 0, 0, &s->pos[1]);
  twp__sc_qty(c, o, "initial", "yaw", TWB_ANGLE,
              -360.0 * TWB_RAD_PER_DEG, 360.0 * TWB_RAD_PER_DEG, 0, 0, &s->yaw);
  twp__sc_qty(c, o, "initial", "speed", TWB_SPEED, -15, 15, 0, 0, &s->speed);
  twp__sc_qty(c, o, "initial", "artic", TWB_ANGLE,
              -60.0 * TWB_RAD_PER_DEG, 60.0 * TWB_RAD_PER_DEG, 0, 0, &s->gamma);
  twp__sc_array(c, o, "initial", "leg", TWB_ANGLE, 4,
                -90.0 * TWB_RAD_PER_DEG, 90.0 * TWB_RAD_PER_DEG, 0, s->theta);
}

/* Cross-field checks once every field is read. */
static void check_timing(twp__sctx *c, twp_scenario *s)
{
  double per = 1.0 / (s->rate * s->step);
  if (fabs(per - floor(per + 0.5)) > 1e-6 || floor(per + 0.5) < 1.0)
    twp__sc_fail(c, TWB_EPHYS, "rate", "%g Hz is not a whole divisor of the step rate %g Hz", s->rate,
                 1.0 / s->step);
}

/* Clears *out and names it after path, with the chassis override. */
static void start(twp_scenario *out, const char *path, const char *chassis_override)
{
  memset(out, 0, sizeof *out);
  snprintf(out->path, sizeof out->path, "%s", path);
  if (chassis_override != NULL)
    snprintf(out->chassis, sizeof out->chassis, "%s", chassis_override);
}

/* Reads the merged document doc (NULL: it failed) into out and frees it. */
static int finish(twp__sctx *c, cJSON *doc, twp_scenario *out)
{
  if (doc == NULL)
    return c->rc ? c->rc : TWB_EPARSE;
  parse_top(c, doc, out);
  parse_solver(c, doc, out);
  parse_fleet(c, doc, out);
  parse_tyre(c, doc, &out->tyre);
  parse_initial(c, doc, out);
  twp__sc_ground(c, doc, &out->ground);
  twp__sc_schedule(c, doc, out);
  twp__sc_faults(c, doc, out);
  if (c->rc == 0)
    check_timing(c, out);
  cJSON_Delete(doc);
  return c->rc;
}

int twp_scenario_load(const char *path, const char *chassis_override, twp_scenario *out, char *err,
                      size_t errlen)
{
  twp__sctx c = {path, err, errlen, 0};
  if (path == NULL || out == NULL)
    return TWB_EINVAL;
  start(out, path, chassis_override);
  return finish(&c, load_merged(&c, path, 0), out);
}

int twp_scenario_parse(const char *text, size_t len, const char *path, const char *chassis_override,
                       twp_scenario *out, char *err, size_t errlen)
{
  twp__sctx c = {path, err, errlen, 0};
  cJSON *doc;
  if (text == NULL || path == NULL || out == NULL)
    return TWB_EINVAL;
  start(out, path, chassis_override);
  doc = parse_json(&c, text, len, path);
  return finish(&c, doc ? merge_extends(&c, doc, path, 0) : NULL, out);
}
