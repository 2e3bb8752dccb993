/* Ticks: 1-2-5 steps, clean labels, a real minus sign, common factors. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "plot_internal.h" /* ss_ticks_widen: not the public API */
#include "ticktest.h"

static void expect(double lo, double hi, int max, const char *labels, const char *factor,
                   double step) {
  ss_ticks t;
  tick_labels(ss_ticks_compute, "", lo, hi, max, labels, &t);
  CHECK(strcmp(t.factor, factor) == 0, "[%g, %g]: factor '%s', want '%s'", lo, hi, t.factor,
        factor);
  CHECK_REL(t.step, step, 1e-12);
  CHECK(t.n <= max, "[%g, %g]: %d ticks, max %d", lo, hi, t.n, max);
  for (int i = 0; i < t.n; i++) {
    CHECK(t.value[i] >= lo - 1e-9 * fabs(hi - lo) && t.value[i] <= hi + 1e-9 * fabs(hi - lo),
          "tick %g outside [%g, %g]", t.value[i], lo, hi);
    double k = t.value[i] / t.step;
    CHECK(fabs(k - round(k)) < 1e-9, "tick %g not a multiple of %g", t.value[i], t.step);
  }
}

int main(void) {
  expect(0, 10, 6, "0 2 4 6 8 10", "", 2);
  expect(0, 10, 11, "0 1 2 3 4 5 6 7 8 9 10", "", 1);
  expect(0, 1, 6, "0.0 0.2 0.4 0.6 0.8 1.0", "", 0.2);
  expect(0.1, 0.3, 5, "0.10 0.15 0.20 0.25 0.30", "", 0.05);
  expect(29.8, 31.0, 7, "29.8 30.0 30.2 30.4 30.6 30.8 31.0", "", 0.2);
  expect(-1, 3, 5, "\xE2\x88\x92" "1 0 1 2 3", "", 1);
  expect(-0.6e-3, 2.4e-3, 6, "\xE2\x88\x92" "0.5 0.0 0.5 1.0 1.5 2.0", "×10⁻³", 5e-4);
  expect(15000, 30000, 5, "15 20 25 30", "×10³", 5000);
  expect(15000, 30000, 9, "16 18 20 22 24 26 28 30", "×10³", 2000);
  expect(-5e6, 5e6, 6, "\xE2\x88\x92" "4 \xE2\x88\x92" "2 0 2 4", "×10⁶", 2e6);
  expect(0, 0.025, 6, "0.000 0.005 0.010 0.015 0.020 0.025", "", 0.005);
  expect(0, 0.0025, 6, "0.0 0.5 1.0 1.5 2.0 2.5", "×10⁻³", 0.0005);
  expect(100, 900, 5, "200 400 600 800", "", 200);
  /* Floating noise never shows: 0.1 + 0.2 style sums. */
  expect(0.3, 0.9000000001, 7, "0.3 0.4 0.5 0.6 0.7 0.8 0.9", "", 0.1);

  /* Degenerate ranges stay sane. */
  ss_ticks t;
  ss_ticks_compute(3.2, 3.2, 6, &t);
  CHECK(t.n >= 2 && t.value[0] < 3.2 && t.value[t.n - 1] > 3.2, "zero range around 3.2: %d", t.n);
  ss_ticks_compute(0, 0, 6, &t);
  CHECK(t.n >= 2 && t.value[0] <= 0 && t.value[t.n - 1] >= 0, "zero range at 0: %d", t.n);
  ss_ticks_compute(NAN, INFINITY, 6, &t);
  CHECK(t.n >= 2, "non-finite range gives ticks: %d", t.n);
  ss_ticks_compute(5, 1, 6, &t);
  CHECK(t.n >= 2 && t.value[0] >= 1 && t.value[t.n - 1] <= 5, "reversed range: %d", t.n);

  /* Widening ends on ticks. */
  double lo = 29.89, hi = 35.6;
  ss_ticks_widen(&lo, &hi, 7);
  CHECK(lo == 28 && hi == 36, "widen [29.89, 35.6] -> [%g, %g], want [28, 36]", lo, hi);
  lo = 0.0, hi = 0.4925;
  ss_ticks_widen(&lo, &hi, 7);
  CHECK_NEAR(lo, 0, 1e-15);
  CHECK_NEAR(hi, 0.5, 1e-12);
  lo = -47000, hi = 23000;
  ss_ticks_widen(&lo, &hi, 6);
  CHECK(lo == -60000 && hi == 40000, "widen -> [%g, %g]", lo, hi);
  return check_result("plot_ticks");
}
