/* twmon_hyst: a raise/clear state machine with separate conditions and hold
 * times, so a noisy signal near its threshold gives one alert, not a storm. */
#ifndef TWMON_HYST_H
#define TWMON_HYST_H

#include <stdbool.h>
#include <stdint.h>

typedef struct twmon_hyst_cfg {
  int64_t raise_hold_ns; /* ns, the raise condition must hold this long (0: raise on the first sample) */
  int64_t clear_hold_ns; /* ns, the clear condition must hold this long before the alert clears */
} twmon_hyst_cfg;

typedef struct twmon_hyst {
  bool active;      /* alert raised and not yet cleared */
  bool pending;     /* the condition for the next transition holds since since_ns */
  int64_t since_ns; /* ns, data time the pending condition began */
} twmon_hyst;

typedef enum twmon_hyst_event { TWMON_HYST_NONE, TWMON_HYST_RAISE, TWMON_HYST_CLEAR } twmon_hyst_event;

/* Feeds one sample at data time t_ns. While inactive only raise_cond
 * matters, while active only clear_cond (a sample satisfying neither resets
 * the pending timer). Returns the transition that is due; it does not flip
 * `active`: the caller does that with twmon_hyst_set once the alert is
 * recorded, so a failed record is retried on the next sample. Time going
 * backwards restarts the pending timer. */
twmon_hyst_event twmon_hyst_step(twmon_hyst *h, const twmon_hyst_cfg *cfg, bool raise_cond, bool clear_cond,
                                 int64_t t_ns);

/* Sets the state after a transition was recorded (or restored from a log). */
void twmon_hyst_set(twmon_hyst *h, bool active);

#endif
