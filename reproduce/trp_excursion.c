/* trp_excursion: first tilt excursion (contact, free-tilt start, peak) of a
 * sampled tilt history and its average tilting angular acceleration. */
#include "trp_excursion.h"

#include <math.h>
#include <stddef.h>

static int samples_valid(const trp_sample *s, int n)
{
  for (int i = 0; i < n; i++) {
    if (!isfinite(s[i].t) || !isfinite(s[i].tilt) || !isfinite(s[i].rate))
      return 0;
    if (i > 0 && !(s[i].t > s[i - 1].t))
      return 0;
  }
  return 1;
}

static int first_onset(const trp_sample *s, int n, double onset_rate)
{
  for (int i = 0; i < n; i++)
    if (s[i].rate > onset_rate)
      return i;
  return -1;
}

/* First index after from whose rate is <= 0, or -1. */
static int first_turn(const trp_sample *s, int n, int from)
{
  for (int i = from + 1; i < n; i++)
    if (s[i].rate <= 0.0)
      return i;
  return -1;
}

/* Index of the largest value of field (rate or tilt) over [a, b]. */
static int argmax(const trp_sample *s, int a, int b, int use_rate)
{
  int best = a;
  for (int i = a + 1; i <= b; i++) {
    double v = use_rate ? s[i].rate : s[i].tilt, w = use_rate ? s[best].rate : s[best].tilt;
    if (v > w)
      best = i;
  }
  return best;
}

int trp_excursion_find(const trp_sample *s, int n, double onset_rate, trp_excursion *out)
{
  int c, turn;
  double r0, r1, t_zero;
  trp_excursion x;
  if (s == NULL || out == NULL || n < 2 || !(onset_rate > 0.0))
    return TWB_EINVAL;
  if (!samples_valid(s, n))
    return TWB_EDATA;
  if ((c = first_onset(s, n, onset_rate)) < 0)
    return TWB_ENOONSET;
  if ((turn = first_turn(s, n, c)) < 0)
    return TWB_ENOPEAK;
  r0 = s[turn - 1].rate; /* > 0 */
  r1 = s[turn].rate;     /* <= 0 */
  t_zero = s[turn - 1].t + (s[turn].t - s[turn - 1].t) * r0 / (r0 - r1);
  x.contact = c;
  x.start = argmax(s, c, turn, 1);
  x.peak = argmax(s, c, turn, 0);
  x.t_start = s[x.start].t;
  x.start_tilt = s[x.start].tilt;
  x.w0 = s[x.start].rate;
  x.t_peak = t_zero;
  x.peak_tilt = s[x.peak].tilt;
  x.avg_accel = x.w0 / (t_zero - x.t_start);
  *out = x;
  return 0;
}

