/* sys_bad: the bad-sample makers of the garbage test, one per rejection
 * reason of the validator (idl/tw_validate.h): each turns a good sample into
 * one the validator rejects for exactly that reason. Adding a reason to the
 * validator means adding one line to a table in sys_bad.c. */
#ifndef SYS_BAD_H
#define SYS_BAD_H

#include <stdbool.h>
#include <stddef.h>

#include "tiltwin.h"

/* Spoils s, a good sample whose t_ns is already set after t_prev_ns (ns, the
 * vehicle's last good sample); j counts this maker's earlier samples (to
 * alternate between the fields of one reason). */
typedef void (*sys_state_spoil)(tiltwin_ChassisState *s, long j, long long t_prev_ns);

typedef struct sys_state_maker {
  const char *name;   /* the maker, for the test's output ("nan", "gyro-range", ...) */
  const char *reason; /* the tw_val_name the validator must reject it with */
  sys_state_spoil spoil;
} sys_state_maker;

/* Room sys_est_spoil may need for trajectory points: more than MAX_PRED. */
#define SYS_BAD_MAX_POINTS (tiltwin_MAX_PRED + 2)

/* Trajectory points e's traj_* sequences may point to (not released with e). */
typedef struct sys_bad_points {
  float t[SYS_BAD_MAX_POINTS], angle[SYS_BAD_MAX_POINTS], rate[SYS_BAD_MAX_POINTS];
} sys_bad_points;

/* Spoils e, a good estimate, its trajectory's points (if any) in pts. */
typedef void (*sys_est_spoil)(tiltwin_TwinEstimate *e, sys_bad_points *pts);

typedef struct sys_est_maker {
  const char *name;
  const char *reason;
  sys_est_spoil spoil;
} sys_est_maker;

/* The tables and their lengths. */
extern const sys_state_maker sys_state_makers[];
extern const size_t sys_state_maker_count;
extern const sys_est_maker sys_est_makers[];
extern const size_t sys_est_maker_count;

/* True when the validator knows a reason of this name: makers of a reason
 * it does not know yet are left out of the run. */
bool sys_bad_reason_known(const char *reason);

/* Name of the first reason of the validator no maker covers, or NULL when
 * every one has a maker. */
const char *sys_bad_uncovered(void);

/* What the validator says of maker m's sample s (the vehicle's last good
 * sample at t_prev_ns): 0 when it rejects it for m's reason, else -1 after
 * one line on stderr naming what it said. */
int sys_bad_check_state(const sys_state_maker *m, const tiltwin_ChassisState *s, long long t_prev_ns);

/* As sys_bad_check_state for an estimate maker's sample. */
int sys_bad_check_estimate(const sys_est_maker *m, const tiltwin_TwinEstimate *e);

/* A good estimate of vehicle id, number seq, at data time t_ns (ns): unit
 * axis, a 2 s horizon, no trajectory, every other number 0. */
void sys_bad_good_estimate(tiltwin_TwinEstimate *e, uint32_t id, unsigned long long seq, long long t_ns);

#endif
