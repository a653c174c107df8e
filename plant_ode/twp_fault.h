/* twp_fault: scheduled faults of one vehicle: switches plant faults on and
 * off in the simulation, corrupts sensor samples, drops and delays samples,
 * and reports every onset and end as an event for the log. */
#ifndef TWP_FAULT_H
#define TWP_FAULT_H

#include <stdint.h>

#include "tiltwin.h"
#include "twp_rng.h"
#include "twp_scenario.h"
#include "twp_vehicle.h"

/* An onset (start = 1) or end (start = 0) of scenario fault `index`. */
typedef struct twp_fault_event {
  int index; /* into s->fault */
  int start; /* 1 onset, 0 end */
} twp_fault_event;

typedef struct twp_faults {
  const twp_scenario *s;
  twp_rng rng;                          /* noise and drops; seeded by scenario seed and vehicle id */
  unsigned char state[TWP_MAX_FAULTS];  /* 0 pending, 1 active, 2 over */
  double frozen_vec[TWP_MAX_FAULTS][4]; /* held sensor values of a freeze (rad, rad/s, m/s^2 or 1 by sensor) */
  int capture[TWP_MAX_FAULTS];          /* a freeze waits for its first sample */
} twp_faults;

/* Prepares the faults of scenario s for vehicle id. */
void twp_faults_init(twp_faults *f, const twp_scenario *s, uint32_t id);

/* Starts and ends the faults due at time t (s since the vehicle's start),
 * applying plant faults to v; writes up to max events to ev and their count
 * to *n. Returns 0 or the vehicle call's TWB_EINVAL / TWB_ENOMEM. */
int twp_faults_update(twp_faults *f, twp_vehicle *v, double t, twp_fault_event *ev, int max, int *n);

/* Bit set of the active fault kinds (bit k: kind k). */
uint32_t twp_faults_active(const twp_faults *f);

/* Applies the active sensor faults to a sample. */
void twp_faults_apply(twp_faults *f, tiltwin_ChassisState *st);

/* 1 when this sample is to be dropped (draws from the RNG only while a drop fault is active). */
int twp_faults_drop(twp_faults *f);

/* Delay (s) to hold samples back now, 0 when none. */
double twp_faults_delay(const twp_faults *f);

/* Largest delay any fault of s asks for (s), to size the queue. */
double twp_faults_max_delay(const twp_scenario *s);

#endif
