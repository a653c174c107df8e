/* twm_chassis: chassis parameter files (JSON via cJSON, a unit on every
 * physical field) to SI twm_chassis, and the physical checks on it. */
#include "twm_chassis.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "twb_quantity.h"

/* Largest chassis file accepted (bytes); real ones are a few kB. */
#define CH_MAX_FILE (1L << 20)
/* Relative tolerance of the inertia symmetry and triangle-inequality checks. */
#define CH_INERTIA_RTOL 1e-9

/* The kind of tyre.mu, a plain number (dimensionless), beside twb_kind's. */
#define CH_PLAIN TWB_KINDS

/* What a scalar field must satisfy. */
enum rule { R_FINITE, R_POSITIVE, R_NONNEG };

/* One scalar field: JSON group (NULL: top level), key, kind, rule, place. */
typedef struct field_def {
  const char *group;
  const char *key;
  twb_kind kind; /* or CH_PLAIN */
  enum rule rule;
  size_t off;
} field_def;

#define F(g, k, kind, rule, member) {g, k, kind, rule, offsetof(twm_chassis, member)}
static const field_def FIELDS[] = {
  F(NULL, "gravity", TWB_ACCEL, R_POSITIVE, gravity),
  F("geometry", "a", TWB_LENGTH, R_POSITIVE, a),
  F("geometry", "b1", TWB_LENGTH, R_POSITIVE, b1),
  F("geometry", "b2", TWB_LENGTH, R_POSITIVE, b2),
  F("geometry", "pivot_z", TWB_LENGTH, R_FINITE, pivot_z),
  F("geometry", "L1", TWB_LENGTH, R_POSITIVE, L1),
  F("geometry", "r", TWB_LENGTH, R_POSITIVE, r),
  F("geometry", "tyre_width", TWB_LENGTH, R_POSITIVE, tyre_width),
  F("stops", "leg_angle0", TWB_ANGLE, R_FINITE, leg_angle0),
  F("stops", "leg_angle_min", TWB_ANGLE, R_FINITE, leg_angle_min),
  F("stops", "leg_angle_max", TWB_ANGLE, R_FINITE, leg_angle_max),
  F("stops", "artic_max", TWB_ANGLE, R_POSITIVE, artic_max),
  F("tyre", "kz", TWB_STIFFNESS, R_POSITIVE, tyre_kz),
  F("tyre", "cz", TWB_DAMPING, R_NONNEG, tyre_cz),
  F("tyre", "mu", CH_PLAIN, R_POSITIVE, tyre_mu),
  F("tyre", "section_height", TWB_LENGTH, R_POSITIVE, tyre_section_height),
  F("actuators", "leg_cyl_lever", TWB_LENGTH, R_POSITIVE, leg_cyl_lever),
  F("actuators", "leg_cyl_fmax", TWB_FORCE, R_POSITIVE, leg_cyl_fmax),
  F("actuators", "leg_rate_max", TWB_ANGULAR_RATE, R_POSITIVE, leg_rate_max),
  F("actuators", "steer_torque_max", TWB_TORQUE, R_POSITIVE, steer_torque_max),
  F("actuators", "steer_rate_max", TWB_ANGULAR_RATE, R_POSITIVE, steer_rate_max),
  F("actuators", "drive_torque_max", TWB_TORQUE, R_POSITIVE, drive_torque_max),
};
#undef F
#define NFIELDS (sizeof FIELDS / sizeof FIELDS[0])

/* The four bodies under "bodies". */
typedef struct body_def {
  const char *key;
  size_t off;
} body_def;

static const body_def BODIES[] = {
  {"front", offsetof(twm_chassis, front)},
  {"rear", offsetof(twm_chassis, rear)},
  {"leg", offsetof(twm_chassis, leg)},
  {"wheel", offsetof(twm_chassis, wheel)},
};
#define NBODIES (sizeof BODIES / sizeof BODIES[0])

static const char *const GROUPS[] = {"geometry", "stops", "tyre", "actuators"};
#define NGROUPS (sizeof GROUPS / sizeof GROUPS[0])
static const char *const BODY_KEYS[] = {"mass", "com", "inertia"};

/* Parse context: file name for messages, error buffer. */
typedef struct ctx {
  const char *file;
  char *err;
  size_t errlen;
} ctx;

/* Writes "FILE: field 'path': problem" (FILE omitted when c->file is NULL)
 * and returns code. */
__attribute__((format(printf, 4, 5))) static int fail(const ctx *c, int code, const char *path, const char *fmt, ...)
{
  char msg[256];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  if (c->err && c->errlen > 0) {
    if (c->file)
      snprintf(c->err, c->errlen, "%s: field '%s': %s", c->file, path, msg);
    else
      snprintf(c->err, c->errlen, "field '%s': %s", path, msg);
  }
  return code;
}

static void join_path(char *out, size_t n, const char *a, const char *b)
{
  if (a)
    snprintf(out, n, "%s.%s", a, b);
  else
    snprintf(out, n, "%s", b);
}

static double *field_ptr(twm_chassis *ch, size_t off)
{
  return (double *)(void *)((char *)ch + off);
}

static const double *field_cptr(const twm_chassis *ch, size_t off)
{
  return (const double *)(const void *)((const char *)ch + off);
}

/* The message of a twb_quantity reader, "field 'path': problem", behind
 * "FILE: "; returns code. */
static int fail_quantity(const ctx *c, int code, const char *msg)
{
  if (c->err && c->errlen > 0)
    snprintf(c->err, c->errlen, "%s%s%s", c->file ? c->file : "", c->file ? ": " : "", msg);
  return code;
}

/* Fails on keys of obj not in the list and on repeated keys (typos and
 * copy-paste slips must not pass silently). */
static int check_keys(const ctx *c, const char *where, const cJSON *obj, const char *const *keys,
                      size_t nkeys)
{
  const cJSON *it;
  cJSON_ArrayForEach(it, obj) {
    char path[96];
    size_t i = 0;
    join_path(path, sizeof path, where, it->string);
    while (i < nkeys && strcmp(it->string, keys[i]) != 0)
      i++;
    if (i == nkeys)
      return fail(c, TWB_EPARSE, path, "unknown key");
    for (const cJSON *o = it->next; o; o = o->next)
      if (strcmp(o->string, it->string) == 0)
        return fail(c, TWB_EPARSE, path, "given twice");
  }
  return TWB_OK;
}

/* Returns the member key of obj or fails "missing". */
static int get_member(const ctx *c, const cJSON *obj, const char *group, const char *key,
                      const cJSON **out)
{
  char path[96];
  join_path(path, sizeof path, group, key);
  *out = cJSON_GetObjectItemCaseSensitive(obj, key);
  if (!*out)
    return fail(c, TWB_EPARSE, path, "missing");
  return TWB_OK;
}

static int read_scalar(const ctx *c, const cJSON *root, const field_def *f, twm_chassis *ch)
{
  const cJSON *obj = root, *item;
  char path[96], msg[256];
  double *out = field_ptr(ch, f->off);
  int rc;
  if (f->group && (rc = get_member(c, root, NULL, f->group, &obj)) != TWB_OK)
    return rc;
  if (!cJSON_IsObject(obj))
    return fail(c, TWB_EPARSE, f->group, "expected an object");
  if ((rc = get_member(c, obj, f->group, f->key, &item)) != TWB_OK)
    return rc;
  join_path(path, sizeof path, f->group, f->key);
  if (f->kind == CH_PLAIN)
    rc = twb_quantity_number(item, path, -INFINITY, INFINITY, out, msg, sizeof msg);
  else
    rc = twb_quantity_scalar(item, path, f->kind, -INFINITY, INFINITY, out, msg, sizeof msg);
  return rc != TWB_OK ? fail_quantity(c, rc, msg) : TWB_OK;
}

/* A body's mass, CoM and inertia (ranges: twm_chassis_validate). */
static int read_body_fields(const ctx *c, const cJSON *obj, const char *where, twm_body *b)
{
  const cJSON *item[3];
  char path[3][96], msg[256];
  int rc = TWB_OK;
  for (int i = 0; i < 3; i++) {
    if ((rc = get_member(c, obj, where, BODY_KEYS[i], &item[i])) != TWB_OK)
      return rc;
    join_path(path[i], sizeof path[i], where, BODY_KEYS[i]);
  }
  rc = twb_quantity_scalar(item[0], path[0], TWB_MASS, -INFINITY, INFINITY, &b->mass, msg, sizeof msg);
  if (rc == TWB_OK)
    rc = twb_quantity_vec3(item[1], path[1], TWB_LENGTH, -INFINITY, INFINITY, b->com, msg, sizeof msg);
  if (rc == TWB_OK)
    rc = twb_quantity_tensor3(item[2], path[2], TWB_INERTIA, -INFINITY, INFINITY, b->inertia, msg, sizeof msg);
  return rc != TWB_OK ? fail_quantity(c, rc, msg) : TWB_OK;
}

static int read_body(const ctx *c, const cJSON *bodies, const body_def *bd, twm_chassis *ch)
{
  const cJSON *obj;
  twm_body *b = (twm_body *)(void *)((char *)ch + bd->off);
  char where[64];
  int rc;
  snprintf(where, sizeof where, "bodies.%s", bd->key);
  if ((rc = get_member(c, bodies, "bodies", bd->key, &obj)) != TWB_OK)
    return rc;
  if (!cJSON_IsObject(obj))
    return fail(c, TWB_EPARSE, where, "expected an object");
  if ((rc = check_keys(c, where, obj, BODY_KEYS, 3)) != TWB_OK)
    return rc;
  return read_body_fields(c, obj, where, b);
}

static int read_groups_and_bodies(const ctx *c, const cJSON *root, twm_chassis *ch)
{
  static const char *const top[] = {"name", "description", "gravity", "geometry", "stops",
                                    "tyre", "actuators", "bodies"};
  int rc = check_keys(c, NULL, root, top, sizeof top / sizeof top[0]);
  for (size_t g = 0; rc == TWB_OK && g < NGROUPS; g++) {
    const cJSON *obj = cJSON_GetObjectItemCaseSensitive(root, GROUPS[g]);
    const char *keys[16];
    size_t n = 0;
    for (size_t i = 0; i < NFIELDS && n < 16; i++)
      if (FIELDS[i].group && strcmp(FIELDS[i].group, GROUPS[g]) == 0)
        keys[n++] = FIELDS[i].key;
    if (cJSON_IsObject(obj))
      rc = check_keys(c, GROUPS[g], obj, keys, n);
  }
  for (size_t i = 0; rc == TWB_OK && i < NFIELDS; i++)
    rc = read_scalar(c, root, &FIELDS[i], ch);
  const cJSON *bodies = NULL;
  if (rc == TWB_OK && (rc = get_member(c, root, NULL, "bodies", &bodies)) == TWB_OK &&
      !cJSON_IsObject(bodies))
    rc = fail(c, TWB_EPARSE, "bodies", "expected an object");
  static const char *const bkeys[] = {"front", "rear", "leg", "wheel"};
  if (rc == TWB_OK)
    rc = check_keys(c, "bodies", bodies, bkeys, NBODIES);
  for (size_t i = 0; rc == TWB_OK && i < NBODIES; i++)
    rc = read_body(c, bodies, &BODIES[i], ch);
  return rc;
}

static int read_name(const ctx *c, const cJSON *root, twm_chassis *ch)
{
  const cJSON *name;
  int rc = get_member(c, root, NULL, "name", &name);
  if (rc != TWB_OK)
    return rc;
  if (!cJSON_IsString(name))
    return fail(c, TWB_EPARSE, "name", "expected a string");
  if (strlen(name->valuestring) >= sizeof ch->name)
    return fail(c, TWB_EPARSE, "name", "longer than %zu characters", sizeof ch->name - 1);
  snprintf(ch->name, sizeof ch->name, "%s", name->valuestring);
  const cJSON *desc = cJSON_GetObjectItemCaseSensitive(root, "description");
  if (desc && !cJSON_IsString(desc))
    return fail(c, TWB_EPARSE, "description", "expected a string");
  return TWB_OK;
}

/* Reads the whole file into a NUL-terminated malloc'd buffer (caller frees). */
static int slurp(const ctx *c, const char *path, char **out)
{
  FILE *f = fopen(path, "rb");
  if (!f) {
    if (c->err && c->errlen > 0)
      snprintf(c->err, c->errlen, "%s: cannot open: %s", path, strerror(errno));
    return TWB_EIO;
  }
  char *buf = malloc(CH_MAX_FILE + 1);
  if (!buf)
    goto close_file;
  size_t n = fread(buf, 1, CH_MAX_FILE + 1, f);
  if (ferror(f)) {
    if (c->err && c->errlen > 0)
      snprintf(c->err, c->errlen, "%s: cannot read: %s", path, strerror(errno));
    goto free_buf;
  }
  if (n > CH_MAX_FILE) {
    if (c->err && c->errlen > 0)
      snprintf(c->err, c->errlen, "%s: cannot read: larger than %ld bytes", path, CH_MAX_FILE);
    goto free_buf;
  }
  buf[n] = '\0';
  fclose(f);
  *out = buf;
  return TWB_OK;
free_buf:
  free(buf);
  fclose(f);
  return TWB_EIO;
close_file:
  fclose(f);
  return TWB_ENOMEM;
}

/* 1-based line of position at in text (0 when unknown). */
static int line_of(const char *text, const char *at)
{
  int line = 1;
  if (!at)
    return 0;
  for (const char *p = text; *p && p < at; p++)
    line += *p == '\n';
  return line;
}

/* Parses the NUL-terminated text of c->file into *out and validates it. */
static int parse_text(const ctx *c, const char *text, twm_chassis *out)
{
  const char *where = NULL;
  int rc = TWB_OK;
  cJSON *root = cJSON_ParseWithOpts(text, &where, 1);
  if (!root) {
    if (c->err && c->errlen > 0)
      snprintf(c->err, c->errlen, "%s: malformed JSON at line %d", c->file, line_of(text, where));
    return TWB_EPARSE;
  }
  memset(out, 0, sizeof *out);
  if (!cJSON_IsObject(root))
    rc = fail(c, TWB_EPARSE, "(top level)", "expected a JSON object");
  if (rc == TWB_OK)
    rc = read_name(c, root, out);
  if (rc == TWB_OK)
    rc = read_groups_and_bodies(c, root, out);
  if (rc == TWB_OK) {
    char msg[256];
    rc = twm_chassis_validate(out, msg, sizeof msg);
    if (rc != TWB_OK && c->err && c->errlen > 0)
      snprintf(c->err, c->errlen, "%s: %s", c->file, msg);
  }
  cJSON_Delete(root);
  return rc;
}

/* Clears err; TWB_EINVAL with "NAME: bad argument" when a pointer is NULL. */
static int check_args(const char *name, const void *in, const twm_chassis *out, char *err, size_t errlen)
{
  if (err && errlen > 0)
    err[0] = '\0';
  if (name && in && out)
    return TWB_OK;
  if (err && errlen > 0)
    snprintf(err, errlen, "%s: bad argument", name ? name : "(null path)");
  return TWB_EINVAL;
}

int twm_chassis_load(const char *path, twm_chassis *out, char *err, size_t errlen)
{
  ctx c = {path, err, errlen};
  char *text = NULL;
  int rc = check_args(path, path, out, err, errlen);
  if (rc == TWB_OK)
    rc = slurp(&c, path, &text);
  if (rc != TWB_OK)
    return rc;
  rc = parse_text(&c, text, out);
  free(text);
  return rc;
}

int twm_chassis_parse(const char *text, size_t len, const char *name, twm_chassis *out, char *err,
                      size_t errlen)
{
  ctx c = {name, err, errlen};
  int rc = check_args(name, text, out, err, errlen);
  if (rc != TWB_OK)
    return rc;
  char *copy = malloc(len + 1);
  if (!copy)
    return TWB_ENOMEM;
  memcpy(copy, text, len);
  copy[len] = '\0';
  rc = parse_text(&c, copy, out);
  free(copy);
  return rc;
}

/* ---- validation ---- */

/* Eigenvalues of a symmetric 3x3 matrix, ascending (closed form, Smith 1961). */
static void sym_eigenvalues(const double A[3][3], double ev[3])
{
  double p1 = A[0][1] * A[0][1] + A[0][2] * A[0][2] + A[1][2] * A[1][2];
  double q = (A[0][0] + A[1][1] + A[2][2]) / 3.0;
  double p2 = (A[0][0] - q) * (A[0][0] - q) + (A[1][1] - q) * (A[1][1] - q) +
              (A[2][2] - q) * (A[2][2] - q) + 2.0 * p1;
  double p = sqrt(p2 / 6.0);
  if (p == 0.0) {
    ev[0] = ev[1] = ev[2] = q;
    return;
  }
  double B[3][3];
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++)
      B[i][k] = (A[i][k] - (i == k ? q : 0.0)) / p;
  double detB = B[0][0] * (B[1][1] * B[2][2] - B[1][2] * B[2][1]) -
                B[0][1] * (B[1][0] * B[2][2] - B[1][2] * B[2][0]) +
                B[0][2] * (B[1][0] * B[2][1] - B[1][1] * B[2][0]);
  double r = fmax(-1.0, fmin(1.0, detB / 2.0));
  double phi = acos(r) / 3.0;
  ev[2] = q + 2.0 * p * cos(phi);
  ev[0] = q + 2.0 * p * cos(phi + 2.0 * M_PI / 3.0);
  ev[1] = 3.0 * q - ev[0] - ev[2];
}

static int check_inertia(const ctx *c, const char *path, const double I[3][3])
{
  double scale = 0.0, ev[3];
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++) {
      if (!isfinite(I[i][k]))
        return fail(c, TWB_EPHYS, path, "not finite");
      scale = fmax(scale, fabs(I[i][k]));
    }
  for (int i = 0; i < 3; i++)
    for (int k = i + 1; k < 3; k++)
      if (fabs(I[i][k] - I[k][i]) > CH_INERTIA_RTOL * scale)
        return fail(c, TWB_EPHYS, path, "not symmetric ([%d][%d] != [%d][%d])", i, k, k, i);
  sym_eigenvalues(I, ev);
  if (!(ev[0] > CH_INERTIA_RTOL * scale))
    return fail(c, TWB_EPHYS, path, "not positive definite (principal moment %g kg m^2)", ev[0]);
  if (ev[0] + ev[1] < ev[2] * (1.0 - CH_INERTIA_RTOL))
    return fail(c, TWB_EPHYS, path,
                "principal moments %g, %g, %g kg m^2 break the triangle inequality", ev[0],
                ev[1], ev[2]);
  return TWB_OK;
}

static int check_body(const ctx *c, const char *key, const twm_body *b)
{
  char path[96];
  snprintf(path, sizeof path, "bodies.%s.mass", key);
  if (!isfinite(b->mass))
    return fail(c, TWB_EPHYS, path, "not finite");
  if (!(b->mass > 0.0))
    return fail(c, TWB_EPHYS, path, "must be positive (got %g kg)", b->mass);
  snprintf(path, sizeof path, "bodies.%s.com", key);
  for (int i = 0; i < 3; i++)
    if (!isfinite(b->com[i]))
      return fail(c, TWB_EPHYS, path, "not finite");
  snprintf(path, sizeof path, "bodies.%s.inertia", key);
  return check_inertia(c, path, b->inertia);
}

/* The SI unit of a field's kind for messages ("" for a plain number) and
 * the space before it. */
static const char *unit_si(twb_kind k)
{
  return k == CH_PLAIN ? "" : twb_kind_si(k);
}

static const char *unit_sep(twb_kind k)
{
  return k == CH_PLAIN ? "" : " ";
}

static int check_scalar(const ctx *c, const twm_chassis *ch, const field_def *f)
{
  char path[96];
  double v = *field_cptr(ch, f->off);
  join_path(path, sizeof path, f->group, f->key);
  if (!isfinite(v))
    return fail(c, TWB_EPHYS, path, "not finite");
  if (f->rule == R_POSITIVE && !(v > 0.0))
    return fail(c, TWB_EPHYS, path, "must be positive (got %g%s%s)", v, unit_sep(f->kind), unit_si(f->kind));
  if (f->rule == R_NONNEG && v < 0.0)
    return fail(c, TWB_EPHYS, path, "must not be negative (got %g%s%s)", v, unit_sep(f->kind), unit_si(f->kind));
  return TWB_OK;
}

/* Stops in order and inside the range where the geometry means something:
 * -90 deg < min < angle0 < max < 90 deg (the wheel stays on its side of
 * the pivot), 0 < artic_max < 90 deg; wheels of one axle must not overlap;
 * the tyre's section is part of its radius. */
static int check_relations(const ctx *c, const twm_chassis *ch)
{
  const double half_pi = 0.5 * M_PI;
  if (!(ch->leg_angle_min > -half_pi))
    return fail(c, TWB_EPHYS, "stops.leg_angle_min", "must be above -90 deg");
  if (!(ch->leg_angle_min < ch->leg_angle0))
    return fail(c, TWB_EPHYS, "stops.leg_angle0", "stops out of order: leg_angle_min must be < leg_angle0");
  if (!(ch->leg_angle0 < ch->leg_angle_max))
    return fail(c, TWB_EPHYS, "stops.leg_angle_max", "stops out of order: leg_angle0 must be < leg_angle_max");
  if (!(ch->leg_angle_max < half_pi))
    return fail(c, TWB_EPHYS, "stops.leg_angle_max", "must be below 90 deg");
  if (!(ch->artic_max < half_pi))
    return fail(c, TWB_EPHYS, "stops.artic_max", "must be below 90 deg");
  if (!(ch->tyre_width < 2.0 * ch->a))
    return fail(c, TWB_EPHYS, "geometry.tyre_width", "left and right tyres overlap (width >= 2 a)");
  if (!(ch->tyre_section_height < ch->r))
    return fail(c, TWB_EPHYS, "tyre.section_height", "must be below the tyre radius r (the rim inside it)");
  return TWB_OK;
}

int twm_chassis_validate(const twm_chassis *ch, char *err, size_t errlen)
{
  ctx c = {NULL, err, errlen};
  if (!ch)
    return TWB_EINVAL;
  int rc = TWB_OK;
  for (size_t i = 0; rc == TWB_OK && i < NFIELDS; i++)
    rc = check_scalar(&c, ch, &FIELDS[i]);
  for (size_t i = 0; rc == TWB_OK && i < NBODIES; i++)
    rc = check_body(&c, BODIES[i].key,
                    (const twm_body *)(const void *)((const char *)ch + BODIES[i].off));
  if (rc == TWB_OK)
    rc = check_relations(&c, ch);
  return rc;
}
