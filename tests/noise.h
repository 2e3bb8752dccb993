/* The seeded noise of the C tests that fit synthetic records: xorshift64
 * from a fixed seed (each test file its own stream, the same every run) and
 * Box-Muller normal deviates. */
#ifndef STICKSLIP_TEST_NOISE_H
#define STICKSLIP_TEST_NOISE_H

#include <math.h>
#include <stdint.h>

static uint64_t rng = 88172645463325252ull;
static double uniform(void) {
  rng ^= rng << 13;
  rng ^= rng >> 7;
  rng ^= rng << 17;
  return ((double)(rng >> 11) + 0.5) / 9007199254740992.0;
}
static double gauss(void) { return sqrt(-2 * log(uniform())) * cos(2 * M_PI * uniform()); }

#endif
