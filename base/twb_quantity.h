/* twb_quantity: the one reader of physical values in input files. A value is
 * written [value, "unit"], a vector [[x, y, z], "unit"], a tensor or a list of
 * points [[[...], ...], "unit"]; the unit must be of the kind the field
 * expects and is converted to SI here, from the project's one unit table.
 * Dimensionless numbers (friction factors, counts, seeds) stay plain numbers.
 *
 * Every reader takes the field's path for messages ("initial.yaw") and an
 * error buffer; on failure it returns TWB_EPARSE (missing, wrong shape,
 * unknown unit, unit of another kind) or TWB_EPHYS (not finite, out of range)
 * and writes one line "field 'PATH': problem" into err (when errlen > 0),
 * leaving *out unspecified. */
#ifndef TWB_QUANTITY_H
#define TWB_QUANTITY_H

#include <stddef.h>

#include <cjson/cJSON.h>

/* Physical kinds; each accepts the units of the table in twb_quantity.c. */
typedef enum twb_kind {
  TWB_LENGTH,        /* m */
  TWB_ANGLE,         /* rad */
  TWB_TIME,          /* s */
  TWB_FREQUENCY,     /* Hz */
  TWB_SPEED,         /* m/s */
  TWB_ANGULAR_RATE,  /* rad/s */
  TWB_ANGULAR_ACCEL, /* rad/s^2 */
  TWB_ACCEL,         /* m/s^2 */
  TWB_MASS,          /* kg */
  TWB_FORCE,         /* N */
  TWB_TORQUE,        /* N m */
  TWB_STIFFNESS,     /* N/m */
  TWB_DAMPING,       /* N s/m */
  TWB_INERTIA,       /* kg m^2 */
  TWB_CORNERING,     /* N/rad, a force per angle (tyre cornering stiffness) */
  TWB_KINDS
} twb_kind;

/* The kind's name ("length", ...) and SI unit ("m", ...); "?" for no kind. */
const char *twb_kind_name(twb_kind kind);
const char *twb_kind_si(twb_kind kind);

/* Looks up the unit named u: its kind and the factor that takes a value in it
 * to SI (SI = value * factor). Returns 0 or TWB_EPARSE (unknown unit). */
int twb_unit_find(const char *u, twb_kind *kind, double *to_si);

/* item = [value, "unit"] of kind `kind`: *out = value * factor, finite and in
 * [lo, hi] (SI, inclusive; -INFINITY/INFINITY for no bound). item NULL:
 * "missing". */
int twb_quantity_scalar(const cJSON *item, const char *path, twb_kind kind, double lo, double hi,
                        double *out, char *err, size_t errlen);

/* item = [[v0, ..., v(n-1)], "unit"]: n values into out, each as above. */
int twb_quantity_array(const cJSON *item, const char *path, twb_kind kind, int n, double lo, double hi,
                       double *out, char *err, size_t errlen);

/* item = [[x, y, z], "unit"]: twb_quantity_array with n = 3. */
int twb_quantity_vec3(const cJSON *item, const char *path, twb_kind kind, double lo, double hi,
                      double out[3], char *err, size_t errlen);

/* item = [[[a, b, c], [d, e, f], [g, h, i]], "unit"]: a 3x3 tensor (row
 * major), each component finite and in [lo, hi]. */
int twb_quantity_tensor3(const cJSON *item, const char *path, twb_kind kind, double lo, double hi,
                         double out[3][3], char *err, size_t errlen);

/* item = [[[x, y, z], ...], "unit"]: between min_n and max_n points of 3
 * values each into out; *n = how many. */
int twb_quantity_points(const cJSON *item, const char *path, twb_kind kind, int min_n, int max_n,
                        double lo, double hi, double (*out)[3], int *n, char *err, size_t errlen);

/* A plain (dimensionless) number: finite and in [lo, hi]; a [value, "unit"]
 * here is refused. item NULL: "missing". */
int twb_quantity_number(const cJSON *item, const char *path, double lo, double hi, double *out,
                        char *err, size_t errlen);

/* For a member of obj whose key is none of `allowed` (NULL-terminated): when
 * the key is the old way of writing an allowed one, a unit suffix on it
 * ("yaw_deg", "t_s", "speed_m_s") or "unit" beside a "value", writes "field
 * 'PREFIX.KEY': old form; write \"yaw\": [0, \"deg\"]" (with the file's own
 * value) and returns TWB_EPARSE; otherwise returns 0 and leaves err alone.
 * prefix "" is the top level. */
int twb_quantity_old_form(const cJSON *obj, const cJSON *member, const char *prefix,
                          const char *const *allowed, char *err, size_t errlen);

#endif
