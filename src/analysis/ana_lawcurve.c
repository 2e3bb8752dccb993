/* The friction law sampled for a figure: dense where the law bends, with the
 * set-valued part at zero slip as a vertical segment. */
#include <math.h>
#include <stdlib.h>

#include "ana_internal.h"

/* Points of uniform sampling, and of geometric refinement on each side. */
#define CURVE_UNIFORM 3000
#define CURVE_GEOMETRIC 400

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* Samples of the slip on [lo, hi] (m/s): uniform, plus geometric towards the
 * edges of the flat zone (zero slip) where the law rises steeply, plus the
 * edges themselves.  Returns the count (<= cap); sorted. */
static size_t slip_samples(const ss_params *p, double lo, double hi, double *sv, size_t cap) {
  size_t n = 0;
  const size_t NU = CURVE_UNIFORM;
  for (size_t i = 0; i < NU && n < cap; i++) sv[n++] = lo + (hi - lo) * (double)i / (double)(NU - 1);
  double b = ss_law_flat(p);
  for (int side = -1; side <= 1; side += 2)
    for (int k = 0; k <= CURVE_GEOMETRIC && n + 2 < cap; k++) {
      double d = pow(10.0, -12.0 + 12.0 * k / (double)CURVE_GEOMETRIC) * (hi - lo);
      double x = side * (b + d);
      if (x > lo && x < hi) sv[n++] = x;
    }
  if (lo < 0 && hi > 0 && n + 4 < cap) {
    sv[n++] = b, sv[n++] = -b;
  }
  qsort(sv, n, sizeof *sv, cmp_double);
  return n;
}

size_t ss_law_curve(const ss_params *p, double slo, double shi, int as_torque, double *x,
                    double *y, size_t cap) {
  if (cap < 8) return 0;
  double *sv = malloc(sizeof(double) * cap);
  if (!sv) return 0;
  size_t m = slip_samples(p, slo, shi, sv, cap - 4), n = 0;
  double scale = as_torque ? p->r * p->Q : 1.0;
  int exact = ss_friction_modes(p);
  int jumped = 0;
  for (size_t i = 0; i < m && n + 3 < cap; i++) {
    double sl = sv[i];
    if (exact && !jumped && sl >= 0 && slo < 0) {
      /* the set-valued part at s = 0 */
      double t0 = ss_tau_static(p);
      x[n] = 0, y[n] = -t0 * scale, n++;
      x[n] = 0, y[n] = t0 * scale, n++;
      jumped = 1;
      if (sl == 0) continue;
    }
    double tau = ss_tau_law(p, sl, NULL, NULL);
    if (exact && sl == 0) continue;
    x[n] = sl;
    y[n] = tau * scale;
    n++;
  }
  if (as_torque)
    for (size_t i = 0; i < n; i++) x[i] = (x[i] + p->v) / p->r;
  free(sv);
  return n;
}
