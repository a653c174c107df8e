/* twmon_alert: names of alert kinds, severities and states, and the JSON
 * line form of a tiltwin_Alert shared by the alert log and --json output. */
#ifndef TWMON_ALERT_H
#define TWMON_ALERT_H

#include <stddef.h>

#include "tiltwin.h"

#define TWMON_NKINDS 5 /* tiltwin_AlertKind values 0..4 */

/* Library error codes: negative, 0 is success. */
enum {
  TWMON_OK = 0,
  TWMON_EINVAL = -1, /* bad argument or value */
  TWMON_EPARSE = -2, /* malformed JSON or alert log line */
  TWMON_EIO = -3,    /* a file could not be read, written or synced */
  TWMON_ENOMEM = -4, /* out of memory */
  TWMON_EBUSY = -5   /* the alert log is locked by another monitor */
};

/* Short name of an error code (static storage). */
const char *twmon_strerror(int err);

/* "TIP_WARNING", "TIP_IMMINENT", "DIVERGENCE", "STALE_PLANT", "STALE_TWIN"; "?" when out of range. */
const char *twmon_kind_name(int kind);
/* "INFO", "WARNING", "CRITICAL"; "?" when out of range. */
const char *twmon_severity_name(int sev);
/* "RAISED", "CLEARED"; "?" when out of range. */
const char *twmon_state_name(int state);

/* Writes `a` as one JSON object without a newline into buf (NUL-terminated).
 * Returns its length, or TWMON_ENOMEM, or TWMON_EINVAL when it does not fit. */
int twmon_alert_to_json(const tiltwin_Alert *a, char *buf, size_t buflen);

/* Parses one JSON object made by twmon_alert_to_json into *a. Returns 0, or
 * TWMON_EPARSE with a one-line reason naming the field in err. Integers
 * beyond 2^53 (times) are rounded to double precision by the JSON parser. */
int twmon_alert_from_json(const char *text, size_t len, tiltwin_Alert *a, char *err, size_t errlen);

#endif
