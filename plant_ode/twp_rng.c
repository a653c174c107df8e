/* twp_rng: xoshiro256** seeded by splitmix64 (Blackman and Vigna, 2018). */
#include "twp_rng.h"

#include <math.h>

#include "twb_math.h"

static uint64_t splitmix64(uint64_t *x)
{
  uint64_t z = (*x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

static uint64_t rotl(uint64_t x, int k)
{
  return (x << k) | (x >> (64 - k));
}

void twp_rng_seed(twp_rng *r, uint64_t seed)
{
  uint64_t x = seed;
  for (int i = 0; i < 4; i++)
    r->s[i] = splitmix64(&x);
}

uint64_t twp_rng_next(twp_rng *r)
{
  uint64_t *s = r->s;
  uint64_t result = rotl(s[1] * 5, 7) * 9;
  uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}

double twp_rng_uniform(twp_rng *r)
{
  return (double)(twp_rng_next(r) >> 11) * 0x1.0p-53;
}

double twp_rng_gauss(twp_rng *r)
{
  double u1 = 1.0 - twp_rng_uniform(r); /* (0, 1]: log is finite */
  double u2 = twp_rng_uniform(r);
  return sqrt(-2.0 * log(u1)) * cos(2.0 * TWB_PI * u2);
}
