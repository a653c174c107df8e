/* twmon_alert: names of alert kinds, severities and states, and the JSON
 * line form of a tiltwin_Alert shared by the alert log and --json output. */
#ifndef TWMON_ALERT_H
#define TWMON_ALERT_H

#include <stddef.h>

#include "tiltwin.h"
#include "twb_error.h"

#define TWMON_NKINDS 5 /* tiltwin_AlertKind values 0..4 */

/* "TIP_WARNING", "TIP_IMMINENT", "DIVERGENCE", "STALE_PLANT", "STALE_TWIN"; "?" when out of range. */
const char *twmon_kind_name(int kind);
/* "INFO", "WARNING", "CRITICAL"; "?" when out of range. */
const char *twmon_severity_name(int sev);
/* "RAISED", "CLEARED"; "?" when out of range. */
const char *twmon_state_name(int state);

/* Writes `a` as one JSON object without a newline into buf (NUL-terminated).
 * Returns its length, or TWB_ENOMEM, or TWB_EINVAL when it does not fit. */
int twmon_alert_to_json(const tiltwin_Alert *a, char *buf, size_t buflen);

/* Parses one JSON object made by twmon_alert_to_json into *a. Returns 0, or
 * TWB_EPARSE with a one-line reason naming the field in err. Integers
 * beyond 2^53 (times) are rounded to double precision by the JSON parser. */
int twmon_alert_from_json(const char *text, size_t len, tiltwin_Alert *a, char *err, size_t errlen);

#endif
