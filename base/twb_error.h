/* twb_error: the project's one error space. Every library function that can
 * fail returns 0 (or a count, where its contract says so) on success and one
 * of these negative codes on failure; each code means one thing everywhere,
 * and twb_strerror() names it. Errors of Cyclone, ODE, SUNDIALS and the C
 * library are translated into these at the module that calls them. */
#ifndef TWB_ERROR_H
#define TWB_ERROR_H

enum {
  TWB_OK = 0,
  TWB_EINVAL = -1,   /* bad argument or value */
  TWB_EPARSE = -2,   /* malformed input (file, JSON, log line) */
  TWB_EPHYS = -3,    /* physically impossible value */
  TWB_ENOMEM = -4,   /* out of memory */
  TWB_ESOLVER = -5,  /* CVODE failed */
  TWB_EGEOM = -6,    /* degenerate geometry (fewer than 3 contacts, ...) */
  TWB_EIO = -7,      /* a file could not be read, written or synced */
  TWB_EODE = -8,     /* ODE's step failed or the simulated state is no longer finite */
  TWB_EBUSY = -9,    /* locked by another process (the alert log) */
  TWB_ENOONSET = -10, /* a tilt history never exceeds the onset rate */
  TWB_ENOPEAK = -11, /* a tilt history has no peak before its end */
  TWB_EDATA = -12,   /* a non-finite sample or time not increasing */
  TWB_EDDS = -13,    /* a Cyclone DDS call failed */
  TWB_EREJECTED = -14 /* a sample refused by the validator (counted and logged by the reader) */
};

/* A short static description of a TWB_* code ("bad argument", ...);
 * "unknown error" for any other value. */
const char *twb_strerror(int code);

#endif
