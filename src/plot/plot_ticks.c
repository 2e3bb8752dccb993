/* Axis ticks at 1-2-5 steps with clean labels and an engineering factor. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plot_internal.h"

/* Makes [lo, hi] finite and non-empty. */
static void sane_range(double *lo, double *hi) {
  if (!isfinite(*lo) || !isfinite(*hi)) {
    if (isfinite(*lo)) *hi = *lo;
    else if (isfinite(*hi)) *lo = *hi;
    else *lo = 0, *hi = 1;
  }
  if (*lo > *hi) {
    double t = *lo;
    *lo = *hi;
    *hi = t;
  }
  double scale = fmax(fabs(*lo), fabs(*hi));
  if (*hi - *lo <= scale * 1e-12) {
    double d = scale > 0 ? scale * 0.1 : 1.0;
    *lo -= d;
    *hi += d;
  }
}

/* The k-th candidate step, 1-2-5 ascending from 10^e. */
static double cand_step(int e, int k) {
  static const double m[3] = {1, 2, 5};
  return m[k % 3] * pow(10.0, e + k / 3);
}

static void first_last(double lo, double hi, double step, double *k0, double *k1) {
  double tol = 1e-9;
  *k0 = ceil(lo / step - tol);
  *k1 = floor(hi / step + tol);
}

static void clamp_max(int *max_ticks) {
  if (*max_ticks < 2) *max_ticks = 2;
  if (*max_ticks > SS_MAX_TICKS) *max_ticks = SS_MAX_TICKS;
}

void ss_ticks_widen(double *lo, double *hi, int max_ticks) {
  clamp_max(&max_ticks);
  sane_range(lo, hi);
  double raw = (*hi - *lo) / (max_ticks - 1);
  int e = (int)floor(log10(raw)) - 1;
  for (int k = 0; k < 12; k++) {
    double step = cand_step(e, k);
    double a = floor(*lo / step + 1e-9), b = ceil(*hi / step - 1e-9);
    if (b - a + 1 <= max_ticks) {
      *lo = a * step;
      *hi = b * step;
      if (*lo == 0) *lo = 0; /* no -0 */
      return;
    }
  }
}

static const char *const superscript[10] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};

void ss_ticks_compute(double lo, double hi, int max_ticks, ss_ticks *t) {
  memset(t, 0, sizeof *t);
  clamp_max(&max_ticks);
  sane_range(&lo, &hi);
  double raw = (hi - lo) / (max_ticks - 1);
  int e = (int)floor(log10(raw)) - 1;
  double step = cand_step(e, 0), k0 = 0, k1 = 0;
  for (int k = 0; k < 12; k++) {
    step = cand_step(e, k);
    first_last(lo, hi, step, &k0, &k1);
    if (k1 - k0 + 1 <= max_ticks) break;
  }
  t->step = step;
  int n = (int)(k1 - k0 + 1);
  if (n < 0) n = 0;
  if (n > SS_MAX_TICKS) n = SS_MAX_TICKS;
  t->n = n;
  double maxabs = 0;
  for (int i = 0; i < n; i++) {
    double v = (k0 + i) * step;
    if (fabs(v) < step * 1e-9) v = 0;
    t->value[i] = v;
    maxabs = fmax(maxabs, fabs(v));
  }
  int exp3 = 0;
  if (maxabs >= 1e4 || (maxabs > 0 && maxabs < 1e-2))
    exp3 = 3 * (int)floor(log10(maxabs) / 3.0 + 1e-9);
  t->exp3 = exp3;
  double scale = pow(10.0, -exp3);
  double sstep = step * scale;
  int dec = (int)-floor(log10(sstep) + 1e-9);
  if (dec < 0) dec = 0;
  for (int i = 0; i < n; i++) {
    char buf[24];
    double v = t->value[i] * scale;
    snprintf(buf, sizeof buf, "%.*f", dec, v);
    if (buf[0] == '-') {
      /* "-0.0" style labels of a rounded zero become "0.0". */
      int allzero = 1;
      for (const char *c = buf + 1; *c; c++)
        if (*c != '0' && *c != '.') allzero = 0;
      if (allzero) snprintf(t->label[i], sizeof t->label[i], "%s", buf + 1);
      else snprintf(t->label[i], sizeof t->label[i], "\xE2\x88\x92%s", buf + 1);
    } else {
      snprintf(t->label[i], sizeof t->label[i], "%s", buf);
    }
  }
  if (exp3) {
    char sup[20] = "";
    int a = exp3 < 0 ? -exp3 : exp3;
    char digits[12];
    snprintf(digits, sizeof digits, "%d", a);
    if (exp3 < 0) strcat(sup, "⁻");
    for (const char *c = digits; *c; c++) strcat(sup, superscript[*c - '0']);
    snprintf(t->factor, sizeof t->factor, "×10%s", sup);
  }
}
