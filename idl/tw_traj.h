/* tw_traj: a TwinEstimate's predicted trajectory in either form the
 * contract has carried it (docs/topics.md): the traj_t, traj_angle and
 * traj_rate sequences of floats today's twins send, which Cyclone copies
 * whole, or the sequence of TiltPoint of older twins, which it serialises a
 * member at a time. Readers go through tw_traj_length and tw_traj_point and
 * never ask which; a writer attaches a tw_traj_store and fills it. */
#ifndef TW_TRAJ_H
#define TW_TRAJ_H

#include <stdint.h>

#include "tiltwin.h"

/* One estimate's trajectory as its writer holds it. */
typedef struct tw_traj_store {
  float t[tiltwin_MAX_PRED];     /* s after the state's t_ns */
  float angle[tiltwin_MAX_PRED]; /* rad */
  float rate[tiltwin_MAX_PRED];  /* rad/s */
} tw_traj_store;

/* Points e's traj_* sequences at s's arrays (s stays the caller's, is not
 * released with e and must outlive e's use), maximum MAX_PRED, no points;
 * the old trajectory member empty. */
void tw_traj_attach(tiltwin_TwinEstimate *e, tw_traj_store *s);

/* Gives e (zeroed, or as tw_traj_reserve left it) traj_* sequences of its
 * own, MAX_PRED points each, dds_alloc'd and released with e: a reader's
 * sample that takes after take refill without allocating. Returns 0 or
 * TWB_ENOMEM (what was allocated stays e's, released with it). */
int tw_traj_reserve(tiltwin_TwinEstimate *e);

/* Sets point k (k < MAX_PRED) of an estimate tw_traj_attach has prepared:
 * t s after its state, angle rad, rate rad/s. */
void tw_traj_set(tiltwin_TwinEstimate *e, uint32_t k, float t, float angle, float rate);

/* Gives such an estimate n points (n <= MAX_PRED). */
void tw_traj_set_length(tiltwin_TwinEstimate *e, uint32_t n);

/* Points in e's trajectory: the traj_* sequences' when they hold any (the
 * shortest of the three; the validator refuses unequal ones), else those of
 * the old trajectory member. */
uint32_t tw_traj_length(const tiltwin_TwinEstimate *e);

/* Point k < tw_traj_length(e) of e's trajectory. */
tiltwin_TiltPoint tw_traj_point(const tiltwin_TwinEstimate *e, uint32_t k);

/* 1 when e carries its trajectory in the traj_* sequences (today's twins, or
 * no trajectory at all), 0 when in the old trajectory member. */
int tw_traj_is_current(const tiltwin_TwinEstimate *e);

#endif
