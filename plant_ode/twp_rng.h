/* twp_rng: the plant's own seeded random numbers (xoshiro256**), so runs are
 * reproducible and independent of libc's rand(). */
#ifndef TWP_RNG_H
#define TWP_RNG_H

#include <stdint.h>

typedef struct twp_rng {
  uint64_t s[4];
} twp_rng;

/* Seeds the generator from one 64-bit value (expanded by splitmix64). */
void twp_rng_seed(twp_rng *r, uint64_t seed);

/* Next 64 random bits. */
uint64_t twp_rng_next(twp_rng *r);

/* Uniform double in [0, 1). */
double twp_rng_uniform(twp_rng *r);

/* Standard normal deviate (Box-Muller, one value per call). */
double twp_rng_gauss(twp_rng *r);

#endif
