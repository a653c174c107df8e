/* twm_chassis: load and check chassis parameter files (JSON, units on every
 * physical field) into a twm_chassis, converting everything to SI. */
#ifndef TWM_CHASSIS_H
#define TWM_CHASSIS_H

#include <stddef.h>

#include "twm_types.h"

/* Reads the chassis file at path (format: config/chassis/README.md) into
 * *out, converted to SI, and checks it with twm_chassis_validate().
 * Returns 0, or TWB_EIO (unreadable), TWB_EPARSE (malformed JSON, missing
 * field, wrong type, unknown or wrong-kind unit, unknown key), TWB_EPHYS
 * (physically impossible value), TWB_EINVAL (NULL argument). On error *out is
 * unspecified and err (if errlen > 0) holds one line
 * "FILE: field 'group.name': problem". */
int twm_chassis_load(const char *path, twm_chassis *out, char *err, size_t errlen);

/* As twm_chassis_load, from the len bytes at text (a file's contents, not
 * necessarily NUL-terminated; a NUL ends the JSON as in a file) with name
 * standing for the file in messages. Returns as twm_chassis_load, with
 * TWB_ENOMEM in place of TWB_EIO. */
int twm_chassis_parse(const char *text, size_t len, const char *name, twm_chassis *out, char *err,
                      size_t errlen);

/* Checks a chassis for physical sense: finite values, positive masses and
 * lengths, symmetric positive-definite inertias obeying the triangle
 * inequality, stops in order (min < angle0 < max), positive limits.
 * Returns 0 or TWB_EPHYS with err = "field 'group.name': problem"
 * (TWB_EINVAL for NULL c). */
int twm_chassis_validate(const twm_chassis *c, char *err, size_t errlen);

#endif
