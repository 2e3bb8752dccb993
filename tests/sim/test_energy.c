/* Test 3: energy balance over the paper's 10 s transient.  Motor work minus
 * the work of the friction torques equals the change of kinetic plus elastic
 * energy, to a relative 1e-6 of the motor work at tight tolerance, at every
 * output point, through every stick phase. */
#include "simtest.h"

static void check_balance(double rtol, double atol, double rel) {
  ss_params p;
  ss_params_default(&p);
  p.rtol = rtol;
  p.atol = atol;
  ss_run *r = run_case(&p, 10);
  const ss_series_info *eb = ss_series_find("Ebal"), *wm = ss_series_find("Wm"),
                       *ds = ss_series_find("Dslip");
  double wm_end = ss_series_value(r, wm, r->n - 1), worst = 0, ds_prev = 0, ds_drop = 0;
  for (size_t k = 0; k < r->n; k++) {
    double v = fabs(ss_series_value(r, eb, k));
    if (v > worst) worst = v;
    double d = ss_series_value(r, ds, k);
    if (ds_prev - d > ds_drop) ds_drop = ds_prev - d;
    ds_prev = d;
  }
  int sticks = count_events(r, -1, SS_EV_STICK, 0, 10);
  printf("rtol %g: max |Wm - Wf - dE| = %.3g J, Wm(10) = %.6g J, %d stick events\n", rtol, worst,
         wm_end, sticks);
  CHECK(sticks > 100, "the run must pass through many stick phases: %d", sticks);
  CHECK(worst <= rel * wm_end, "energy balance %.3g J > %.1g of %.6g J", worst, rel, wm_end);
  /* Slip dissipation never decreases (beyond round-off of the re-stick band). */
  CHECK(ds_drop < 1e-6, "slip dissipation decreased by %.3g J", ds_drop);
  /* The motor did work and the drive dissipated: the split is physical. */
  CHECK(wm_end > 1e6 && ds_prev > 0, "Wm %.3g, Dslip %.3g", wm_end, ds_prev);
  ss_run_free(r);
}

/* With the dampers c1, cr (not in the paper) the balance closes as well: the
 * dampers' dissipation rides in Wf and Dslip (model.h).  Checked against the
 * trapezoidal integrals over the output grid of the slip power (Mt1 s1 +
 * Mt2 s2) / r and of the dampers' power c1 (w1 - w2)^2 + cr (wr - u w2)^2,
 * written out here: Dslip is their sum. */
static void check_damped(double c1, double cr, double M0) {
  ss_params p;
  ss_params_default(&p);
  p.rtol = 1e-10, p.atol = 1e-12;
  p.c1 = c1, p.cr = cr, p.M0 = M0;
  p.dt = 1e-4;
  ss_run *r = run_case(&p, 2);
  const ss_series_info *eb = ss_series_find("Ebal"), *wm = ss_series_find("Wm"),
                       *ds = ss_series_find("Dslip"), *w1 = ss_series_find("w1"),
                       *w2 = ss_series_find("w2"), *wr = ss_series_find("wr"),
                       *s1 = ss_series_find("s1"), *s2 = ss_series_find("s2"),
                       *m1 = ss_series_find("Mt1"), *m2 = ss_series_find("Mt2");
  double worst = 0, slip = 0, damp = 0, ps = 0, pd = 0;
  for (size_t k = 0; k < r->n; k++) {
    worst = fmax(worst, fabs(ss_series_value(r, eb, k)));
    double a = ss_series_value(r, w1, k) - ss_series_value(r, w2, k);
    double b = ss_series_value(r, wr, k) - p.u * ss_series_value(r, w2, k);
    double P_s = (ss_series_value(r, m1, k) * ss_series_value(r, s1, k) +
                  ss_series_value(r, m2, k) * ss_series_value(r, s2, k)) / p.r;
    double P_d = c1 * a * a + cr * b * b;
    if (k) {
      double h = r->t[k] - r->t[k - 1];
      slip += 0.5 * h * (P_s + ps), damp += 0.5 * h * (P_d + pd);
    }
    ps = P_s, pd = P_d;
  }
  double wm_end = ss_series_value(r, wm, r->n - 1), ds_end = ss_series_value(r, ds, r->n - 1);
  int sticks = count_events(r, -1, SS_EV_STICK, 0, 2);
  printf("c1 %g cr %g M0 %g: max |Ebal| %.3g J of Wm %.6g J; Dslip %.6g J = slip %.6g + dampers "
         "%.6g J (trapezoid), %d stick events\n", c1, cr, M0, worst, wm_end, ds_end, slip, damp,
         sticks);
  CHECK(worst <= 1e-6 * wm_end, "damped energy balance %.3g J of %.6g J", worst, wm_end);
  CHECK(damp > 1e-3 * ds_end, "the dampers must dissipate: %.3g J of %.3g", damp, ds_end);
  CHECK(fabs(ds_end - (slip + damp)) <= 2e-3 * ds_end, "Dslip %.8g against slip %.8g + dampers "
        "%.8g", ds_end, slip, damp);
  ss_run_free(r);
}

int main(void) {
  check_damped(325, 63, 15300);   /* paper-damped.drive */
  check_damped(5000, 500, 17000); /* ten times that and more */
  check_balance(1e-10, 1e-12, 1e-6); /* the bar */
  check_balance(1e-8, 1e-10, 1e-6);  /* also at the default tolerance */
  return check_result("energy");
}
