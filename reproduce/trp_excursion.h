/* trp_excursion: finds the first tilt excursion in a sampled tilt history
 * (obstacle contact, start of the free tilt, peak) and its average tilting
 * angular acceleration, as tiltwin-reproduce defines them (docs/reproduction.md). */
#ifndef TRP_EXCURSION_H
#define TRP_EXCURSION_H

#include "twb_error.h"

/* One sample of the tilt, outward positive (toward the tilting side). */
typedef struct trp_sample {
  double t;    /* s */
  double tilt; /* rad, outward positive */
  double rate; /* rad/s, outward positive */
} trp_sample;

typedef struct trp_excursion {
  int contact;      /* index of the first sample whose outward rate exceeds the onset */
  int start;        /* index of the start of the free tilt: the largest outward rate
                       from contact up to the peak */
  int peak;         /* index of the largest outward tilt from contact up to the first
                       sample whose outward rate is <= 0 */
  double t_start;   /* s, time of the start sample */
  double start_tilt; /* rad, outward tilt at the start sample */
  double w0;        /* rad/s, outward rate at the start sample */
  double t_peak;    /* s, where the outward rate crosses zero (linear interpolation
                       between the last positive and the first non-positive sample) */
  double peak_tilt; /* rad, outward tilt at the peak sample */
  double avg_accel; /* rad/s^2, w0 / (t_peak - t_start): the mean deceleration of
                       the free tilt, positive when the tilt slows down */
} trp_excursion;

/* Scans s[0..n-1] (time increasing) for the first excursion whose outward
 * rate exceeds onset_rate (rad/s, > 0). Returns 0 with *out filled, or a
 * TWB_EINVAL (NULL, n < 2, onset_rate <= 0), TWB_ENOONSET, TWB_ENOPEAK or
 * TWB_EDATA (then *out is untouched). */
int trp_excursion_find(const trp_sample *s, int n, double onset_rate, trp_excursion *out);

#endif
