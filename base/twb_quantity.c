/* twb_quantity: the project's one unit table and the readers of
 * [value, "unit"] in input files (scalars, vectors, tensors, point lists). */
#include "twb_quantity.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "twb_error.h"
#include "twb_math.h"

typedef struct unit_def {
  const char *name;
  twb_kind kind;
  double to_si; /* SI = value * to_si */
} unit_def;

/* The SI unit of each kind comes first among its units (twb_kind_si). */
static const unit_def UNITS[] = {
  {"m", TWB_LENGTH, 1.0},           {"mm", TWB_LENGTH, 1e-3},
  {"cm", TWB_LENGTH, 1e-2},         {"km", TWB_LENGTH, 1e3},
  {"rad", TWB_ANGLE, 1.0},          {"deg", TWB_ANGLE, TWB_RAD_PER_DEG},
  {"s", TWB_TIME, 1.0},             {"ms", TWB_TIME, 1e-3},
  {"min", TWB_TIME, 60.0},          {"Hz", TWB_FREQUENCY, 1.0},
  {"kHz", TWB_FREQUENCY, 1e3},      {"m/s", TWB_SPEED, 1.0},
  {"km/h", TWB_SPEED, 1.0 / 3.6},   {"rad/s", TWB_ANGULAR_RATE, 1.0},
  {"deg/s", TWB_ANGULAR_RATE, TWB_RAD_PER_DEG},
  {"rad/s^2", TWB_ANGULAR_ACCEL, 1.0},
  {"deg/s^2", TWB_ANGULAR_ACCEL, TWB_RAD_PER_DEG},
  {"m/s^2", TWB_ACCEL, 1.0},        {"kg", TWB_MASS, 1.0},
  {"t", TWB_MASS, 1e3},             {"N", TWB_FORCE, 1.0},
  {"kN", TWB_FORCE, 1e3},           {"N m", TWB_TORQUE, 1.0},
  {"kN m", TWB_TORQUE, 1e3},        {"N/m", TWB_STIFFNESS, 1.0},
  {"kN/m", TWB_STIFFNESS, 1e3},     {"N s/m", TWB_DAMPING, 1.0},
  {"kN s/m", TWB_DAMPING, 1e3},     {"kg m^2", TWB_INERTIA, 1.0},
  {"t m^2", TWB_INERTIA, 1e3},       {"N/rad", TWB_CORNERING, 1.0},
  {"kN/rad", TWB_CORNERING, 1e3},   {"N/deg", TWB_CORNERING, TWB_DEG_PER_RAD},
  {"kN/deg", TWB_CORNERING, 1e3 * TWB_DEG_PER_RAD},
};
#define NUNITS (sizeof UNITS / sizeof UNITS[0])

static const char *const KIND_NAMES[TWB_KINDS] = {
  "length", "angle", "time", "frequency", "speed", "angular rate", "angular acceleration",
  "acceleration", "mass", "force", "torque", "stiffness", "damping", "inertia", "cornering stiffness"};

/* The unit suffixes of the old key-suffix convention ("yaw_deg"), longest
 * first, and the unit each meant. */
static const struct old_suffix {
  const char *suffix;
  const char *unit;
} OLD_SUFFIXES[] = {
  {"_deg_s", "deg/s"}, {"_m_s", "m/s"}, {"_deg", "deg"}, {"_dps", "deg/s"},
  {"_hz", "Hz"},       {"_kg", "kg"},   {"_m", "m"},     {"_s", "s"},
};

/* What one reader expects: the field, its kind and range, its shape. */
typedef struct req {
  const char *path;
  twb_kind kind;
  double lo, hi;   /* SI */
  int rank;        /* 0 a scalar, 1 n values, 2 rows of n values */
  int n;           /* values (rank 1) or values per row (rank 2) */
  int rmin, rmax;  /* rows (rank 2) */
  const unit_def *unit; /* the file's unit, once found */
  char *err;
  size_t errlen;
} req;

const char *twb_kind_name(twb_kind kind)
{
  return ((int)kind >= 0 && kind < TWB_KINDS) ? KIND_NAMES[kind] : "?";
}

const char *twb_kind_si(twb_kind kind)
{
  for (size_t i = 0; i < NUNITS; i++)
    if (UNITS[i].kind == kind)
      return UNITS[i].name;
  return "?";
}

static const unit_def *unit_find(const char *u)
{
  for (size_t i = 0; i < NUNITS; i++)
    if (strcmp(UNITS[i].name, u) == 0)
      return &UNITS[i];
  return NULL;
}

int twb_unit_find(const char *u, twb_kind *kind, double *to_si)
{
  const unit_def *d = u != NULL ? unit_find(u) : NULL;
  if (d == NULL)
    return TWB_EPARSE;
  *kind = d->kind;
  *to_si = d->to_si;
  return TWB_OK;
}

/* Writes "field 'PATH': problem" into err; returns code. */
__attribute__((format(printf, 5, 6))) static int qfail(char *err, size_t errlen, int code, const char *path,
                                                        const char *fmt, ...)
{
  char msg[320];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  if (err != NULL && errlen > 0)
    snprintf(err, errlen, "field '%s': %s", path, msg);
  return code;
}

/* "a" or "an" before a kind's name. */
static const char *article(twb_kind kind)
{
  return strchr("aeiou", twb_kind_name(kind)[0]) != NULL ? "an" : "a";
}

/* "a length unit (m, mm, cm, km)" into buf. */
static const char *kind_units(twb_kind kind, char *buf, size_t n)
{
  size_t len = (size_t)snprintf(buf, n, "%s %s unit (", article(kind), twb_kind_name(kind));
  const char *sep = "";
  for (size_t i = 0; i < NUNITS && len < n; i++)
    if (UNITS[i].kind == kind) {
      len += (size_t)snprintf(buf + len, n - len, "%s%s", sep, UNITS[i].name);
      sep = ", ";
    }
  if (len < n)
    snprintf(buf + len, n - len, ")");
  return buf;
}

/* The form the reader expects, "[[3 numbers], \"unit\"]", into buf. */
static const char *shape_text(const req *r, char *buf, size_t n)
{
  if (r->rank == 0)
    snprintf(buf, n, "[value, \"unit\"]");
  else if (r->rank == 1)
    snprintf(buf, n, "[[%d numbers], \"unit\"]", r->n);
  else if (r->rmin == r->rmax)
    snprintf(buf, n, "[[%d rows of %d numbers], \"unit\"]", r->rmin, r->n);
  else
    snprintf(buf, n, "[[%d to %d rows of %d numbers], \"unit\"]", r->rmin, r->rmax, r->n);
  return buf;
}

/* Whether item has the form [anything, "unit"]. */
static int is_unit_pair(const cJSON *item)
{
  return cJSON_IsArray(item) && cJSON_GetArraySize(item) == 2 && cJSON_IsString(cJSON_GetArrayItem(item, 1));
}

/* Whether item looks like the value alone, its unit left out. */
static int looks_bare(const cJSON *item, int rank)
{
  const cJSON *e;
  if (rank == 0)
    return cJSON_IsNumber(item);
  if (!cJSON_IsArray(item) || cJSON_GetArraySize(item) == 0)
    return 0;
  cJSON_ArrayForEach(e, item)
  {
    if (!cJSON_IsNumber(e) && !cJSON_IsArray(e))
      return 0;
  }
  return 1;
}

/* The file's text of item ("0.35", "[1,2,3]") into buf. */
static const char *json_text(const cJSON *item, char *buf, size_t n)
{
  char *s = cJSON_PrintUnformatted(item);
  snprintf(buf, n, "%s", s != NULL ? s : "...");
  cJSON_free(s);
  return buf;
}

/* item is not [value, "unit"] of the expected shape: says what to write. */
static int bad_form(const req *r, const cJSON *item)
{
  char units[128], shape[64], text[96];
  kind_units(r->kind, units, sizeof units);
  if (looks_bare(item, r->rank))
    return qfail(r->err, r->errlen, TWB_EPARSE, r->path, "no unit; write [%s, \"unit\"] with %s",
                 json_text(item, text, sizeof text), units);
  return qfail(r->err, r->errlen, TWB_EPARSE, r->path, "expected %s with %s", shape_text(r, shape, sizeof shape),
               units);
}

/* Splits item = [value, "unit"]: *value, and r->unit checked for its kind. */
static int split(req *r, const cJSON *item, const cJSON **value)
{
  const cJSON *u;
  char units[128];
  if (item == NULL)
    return qfail(r->err, r->errlen, TWB_EPARSE, r->path, "missing");
  if (!is_unit_pair(item))
    return bad_form(r, item);
  *value = cJSON_GetArrayItem(item, 0);
  u = cJSON_GetArrayItem(item, 1);
  r->unit = unit_find(u->valuestring);
  if (r->unit == NULL)
    return qfail(r->err, r->errlen, TWB_EPARSE, r->path, "unknown unit '%s'; expected %s", u->valuestring,
                 kind_units(r->kind, units, sizeof units));
  if (r->unit->kind != r->kind)
    return qfail(r->err, r->errlen, TWB_EPARSE, r->path, "unit '%s' is %s %s unit; expected %s", u->valuestring,
                 article(r->unit->kind), twb_kind_name(r->unit->kind),
                 kind_units(r->kind, units, sizeof units));
  return TWB_OK;
}

/* One number v of the value (at "element ..." where), converted and checked. */
static int convert(const req *r, const cJSON *v, const char *where, double *out)
{
  const unit_def *u = r->unit;
  double x;
  if (!cJSON_IsNumber(v))
    return qfail(r->err, r->errlen, TWB_EPARSE, r->path, "%s is not a number", where[0] ? where : "value");
  x = v->valuedouble * u->to_si;
  if (!isfinite(x))
    return qfail(r->err, r->errlen, TWB_EPHYS, r->path, "%s%snot finite", where, where[0] ? ": " : "");
  if (!(x >= r->lo && x <= r->hi))
    return qfail(r->err, r->errlen, TWB_EPHYS, r->path, "%s%s%g %s is outside [%g, %g] %s", where,
                 where[0] ? ": " : "", v->valuedouble, u->name, r->lo / u->to_si, r->hi / u->to_si, u->name);
  *out = x;
  return TWB_OK;
}

/* arr must be an array of r->n numbers (row `row`, -1 for a rank-1 value). */
static int read_row(const req *r, const cJSON *arr, int row, double *out)
{
  char shape[64], where[48];
  if (!cJSON_IsArray(arr) || cJSON_GetArraySize(arr) != r->n)
    return qfail(r->err, r->errlen, TWB_EPARSE, r->path, "expected %s", shape_text(r, shape, sizeof shape));
  for (int i = 0; i < r->n; i++) {
    int rc;
    if (row < 0)
      snprintf(where, sizeof where, "element %d", i);
    else
      snprintf(where, sizeof where, "element [%d][%d]", row, i);
    if ((rc = convert(r, cJSON_GetArrayItem(arr, i), where, &out[i])) != TWB_OK)
      return rc;
  }
  return TWB_OK;
}

/* Reads item of r's shape into out (rank 2: *rows rows). */
static int read_req(req *r, const cJSON *item, double *out, int *rows)
{
  const cJSON *value = NULL;
  char shape[64];
  int rc = split(r, item, &value), nr;
  if (rc != TWB_OK)
    return rc;
  if (r->rank == 0)
    return convert(r, value, "", out);
  if (r->rank == 1)
    return read_row(r, value, -1, out);
  nr = cJSON_IsArray(value) ? cJSON_GetArraySize(value) : -1;
  if (nr < r->rmin || nr > r->rmax)
    return qfail(r->err, r->errlen, TWB_EPARSE, r->path, "expected %s", shape_text(r, shape, sizeof shape));
  for (int k = 0; k < nr; k++)
    if ((rc = read_row(r, cJSON_GetArrayItem(value, k), k, out + k * r->n)) != TWB_OK)
      return rc;
  *rows = nr;
  return TWB_OK;
}

int twb_quantity_scalar(const cJSON *item, const char *path, twb_kind kind, double lo, double hi,
                        double *out, char *err, size_t errlen)
{
  req r = {path, kind, lo, hi, 0, 1, 0, 0, NULL, err, errlen};
  return read_req(&r, item, out, NULL);
}

int twb_quantity_array(const cJSON *item, const char *path, twb_kind kind, int n, double lo, double hi,
                       double *out, char *err, size_t errlen)
{
  req r = {path, kind, lo, hi, 1, n, 0, 0, NULL, err, errlen};
  return read_req(&r, item, out, NULL);
}

int twb_quantity_vec3(const cJSON *item, const char *path, twb_kind kind, double lo, double hi,
                      double out[3], char *err, size_t errlen)
{
  return twb_quantity_array(item, path, kind, 3, lo, hi, out, err, errlen);
}

int twb_quantity_tensor3(const cJSON *item, const char *path, twb_kind kind, double lo, double hi,
                         double out[3][3], char *err, size_t errlen)
{
  int rows;
  req r = {path, kind, lo, hi, 2, 3, 3, 3, NULL, err, errlen};
  return read_req(&r, item, &out[0][0], &rows);
}

int twb_quantity_points(const cJSON *item, const char *path, twb_kind kind, int min_n, int max_n,
                        double lo, double hi, double (*out)[3], int *n, char *err, size_t errlen)
{
  req r = {path, kind, lo, hi, 2, 3, min_n, max_n, NULL, err, errlen};
  return read_req(&r, item, &out[0][0], n);
}

int twb_quantity_number(const cJSON *item, const char *path, double lo, double hi, double *out,
                        char *err, size_t errlen)
{
  if (item == NULL)
    return qfail(err, errlen, TWB_EPARSE, path, "missing");
  if (is_unit_pair(item))
    return qfail(err, errlen, TWB_EPARSE, path, "a plain number (dimensionless), not [value, \"unit\"]");
  if (!cJSON_IsNumber(item))
    return qfail(err, errlen, TWB_EPARSE, path, "must be a number");
  if (!isfinite(item->valuedouble))
    return qfail(err, errlen, TWB_EPHYS, path, "not finite");
  if (!(item->valuedouble >= lo && item->valuedouble <= hi))
    return qfail(err, errlen, TWB_EPHYS, path, "%g is outside [%g, %g]", item->valuedouble, lo, hi);
  *out = item->valuedouble;
  return TWB_OK;
}

static int is_allowed(const char *key, const char *const *allowed)
{
  for (; *allowed != NULL; allowed++)
    if (strcmp(*allowed, key) == 0)
      return 1;
  return 0;
}

/* "field 'PREFIX.KEY': old form; write \"NEW\": [VALUE, \"UNIT\"]" (or the
 * value as it is when it already has its unit). */
static int old_form_fail(const char *prefix, const char *key, const char *new_key, const cJSON *value,
                         const char *unit, char *err, size_t errlen)
{
  char path[160], text[96];
  if (prefix[0] == '\0')
    snprintf(path, sizeof path, "%s", key);
  else
    snprintf(path, sizeof path, "%s.%s", prefix, key);
  json_text(value, text, sizeof text);
  if (is_unit_pair(value))
    return qfail(err, errlen, TWB_EPARSE, path, "old form; write \"%s\": %s", new_key, text);
  return qfail(err, errlen, TWB_EPARSE, path, "old form; write \"%s\": [%s, \"%s\"]", new_key, text, unit);
}

int twb_quantity_old_form(const cJSON *obj, const cJSON *member, const char *prefix,
                          const char *const *allowed, char *err, size_t errlen)
{
  const char *key = member->string;
  size_t klen = strlen(key);
  const cJSON *value = cJSON_GetObjectItemCaseSensitive(obj, "value");
  if (strcmp(key, "unit") == 0 && value != NULL && !is_unit_pair(value) && is_allowed("value", allowed))
    return old_form_fail(prefix, key, "value", value, cJSON_IsString(member) ? member->valuestring : "unit", err,
                         errlen);
  for (size_t i = 0; i < sizeof OLD_SUFFIXES / sizeof OLD_SUFFIXES[0]; i++) {
    size_t slen = strlen(OLD_SUFFIXES[i].suffix);
    char stem[64];
    if (klen <= slen || klen - slen >= sizeof stem || strcmp(key + klen - slen, OLD_SUFFIXES[i].suffix) != 0)
      continue;
    memcpy(stem, key, klen - slen);
    stem[klen - slen] = '\0';
    if (is_allowed(stem, allowed))
      return old_form_fail(prefix, key, stem, member, OLD_SUFFIXES[i].unit, err, errlen);
  }
  return TWB_OK;
}
