/* twp_scenario_internal: what the scenario parser's files share (not for
 * callers): the parse context, the field readers, the sections parsed in
 * twp_scenario_ground.c and twp_scenario_events.c. */
#ifndef TWP_SCENARIO_INTERNAL_H
#define TWP_SCENARIO_INTERNAL_H

#include <stddef.h>

#include <cjson/cJSON.h>

#include "twb_error.h"
#include "twb_math.h"
#include "twb_quantity.h"
#include "twp_scenario.h"

/* The parse: the first error wins; later readers do nothing harmful. */
typedef struct twp__sctx {
  const char *file; /* the scenario named on the command line */
  char *err;
  size_t errlen;
  int rc;           /* first error code, 0 while fine */
} twp__sctx;

/* Records the first error as "FILE: field 'FIELD': problem". */
void twp__sc_fail(twp__sctx *c, int code, const char *field, const char *fmt, ...)
  __attribute__((format(printf, 4, 5)));

/* out = "prefix.key" ("key" for prefix ""). */
void twp__sc_join(char *out, size_t n, const char *prefix, const char *key);

/* Rejects keys of obj not in the NULL-terminated list; an old-form key
 * ("yaw_deg", "unit" beside "value") gets the new form in its message. */
void twp__sc_keys(twp__sctx *c, const cJSON *obj, const char *prefix, const char *const *allowed);

/* A plain (dimensionless) number in [lo, hi]; *out = def when absent and
 * not required (obj may be NULL: absent). */
void twp__sc_num(twp__sctx *c, const cJSON *obj, const char *prefix, const char *key, double lo, double hi,
                 int required, double def, double *out);

/* A physical value [value, "unit"] of kind, in SI in [lo, hi] (SI); *out =
 * def (SI) when absent and not required. */
void twp__sc_qty(twp__sctx *c, const cJSON *obj, const char *prefix, const char *key, twb_kind kind, double lo,
                 double hi, int required, double def, double *out);

/* n physical values [[v0, ...], "unit"] into out (untouched when absent,
 * unspecified when wrong). Returns 1 when read, 0 when absent or wrong. */
int twp__sc_array(twp__sctx *c, const cJSON *obj, const char *prefix, const char *key, twb_kind kind, int n,
                  double lo, double hi, int required, double *out);

/* A string field; NULL when absent (an error when required). */
const char *twp__sc_str(twp__sctx *c, const cJSON *obj, const char *prefix, const char *key, int required);

/* Index of s in names[0..n-1], or -1 with an error naming field. */
int twp__sc_pick(twp__sctx *c, const char *field, const char *s, const char *const *names, int n);

/* An object member (NULL when absent; an error when present but no object). */
const cJSON *twp__sc_obj(twp__sctx *c, const cJSON *obj, const char *prefix, const char *key);

/* The sections of twp_scenario_ground.c and twp_scenario_events.c. */
void twp__sc_ground(twp__sctx *c, const cJSON *doc, twp_ground_spec *g);
void twp__sc_schedule(twp__sctx *c, const cJSON *doc, twp_scenario *s);
void twp__sc_faults(twp__sctx *c, const cJSON *doc, twp_scenario *s);

#endif
