/* The drive fitted to a measured limit cycle (stickslip/fit.h,
 * ana_fit_cycle.c):
 *  - the features measured in a transient of the paper case once it is on
 *    its cycle (2 to 5 s, at 1 ms, noise 0.002 rad/s) agree with the
 *    shooting's periodic orbit: the period to 2e-4 s, w1's extremes to
 *    0.01 rad/s, the stick fractions, each wheel's time within the stuck
 *    band of the rolling rate (the creep after a break-away counts), to
 *    0.03 of one period simulated from the orbit; every one within three
 *    of its reported standard errors;
 *  - fitted for kr and Km from 6% and 5% off, the cycle's features return
 *    the truth within three standard errors, with the orbit's own
 *    sensitivities (variational passes, no differences of cycles but the
 *    final check's), which agree with the differences at the solution;
 *  - the orbit's own sensitivities (the implicit function theorem on the
 *    shooting system, variational passes) of every feature to Km, M0 and
 *    the law's a agree with central differences of converged cycles to
 *    3e-3 of each feature's largest one at the step 3e-5 (measured: 1.5e-3
 *    at worst), closer than at 1e-4 (the differences converge on them), and
 *    cost one shooting and two passes instead of 1 + 2 per parameter
 *    (features measured with stuck bands; the period and extremes given
 *    directly, w1's minimum where it rolls moving with none of them);
 *  - plot fit's overlay of the fitted cycle on the record (ss_fit_cycle_trace)
 *    matches three measured periods, the start's cycle does not;
 *  - too few cycles, and more parameters than features, are refused. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip/fit.h"
#include "noise.h"
#include "stickslip/orbit.h"
#include "ana_internal.h"


/* w1, w2 of a run at p from t0 to t1 at 1 ms, with noise. */
static size_t record(const ss_params *p, double t0, double t1, double noise, double **t,
                     double **w1, double **w2) {
  ss_params q = *p;
  q.dt = 1e-3;
  ss_run *run = NULL;
  ss_error e = {0};
  CHECK(ss_simulate(&q, t1, NULL, &run, &e) == SS_OK, "%s", e.msg);
  size_t k0 = ss_run_index(run, t0), n = run->n - k0;
  *t = malloc(n * sizeof **t), *w1 = malloc(n * sizeof **w1), *w2 = malloc(n * sizeof **w2);
  const ss_series_info *a = ss_series_find("w1"), *b = ss_series_find("w2");
  for (size_t i = 0; i < n; i++) {
    (*t)[i] = run->t[k0 + i];
    (*w1)[i] = ss_series_value(run, a, k0 + i) + noise * gauss();
    (*w2)[i] = ss_series_value(run, b, k0 + i) + noise * gauss();
  }
  ss_run_free(run);
  return n;
}

/* The features measured in a record of p from t0 to t1 (noise 0.002
 * rad/s); the record's columns kept in *t, *w1, *w2 (free them). */
static size_t measured(const ss_params *p, double t0, double t1, ss_fit_cycle_data *d, double **t,
                       double **w1, double **w2) {
  size_t n = record(p, t0, t1, 0.002, t, w1, w2);
  ss_error e = {0};
  CHECK(ss_fit_cycle_measure(*t, *w1, *w2, n, p->v / p->r, d, &e) == SS_OK, "%s", e.msg);
  return n;
}

static void test_measure(void) {
  ss_params p;
  ss_params_default(&p);
  double *t, *w1, *w2;
  ss_fit_cycle_data d;
  ss_error e = {0};
  measured(&p, 2, 5, &d, &t, &w1, &w2);
  ss_orbit_opts oo;
  ss_orbit_opts_default(&oo);
  ss_orbit orb;
  CHECK(ss_orbit_find(&p, NULL, &oo, NULL, &orb, &e) == SS_OK && orb.verdict == SS_ORBIT_CYCLE,
        "%s", e.msg);
  const ss_orbit_series *w = ss_orbit_series_find(&orb, "w1");
  double want[] = {orb.period, w->max, w->min, 0, 0};
  /* the band's share of one period of the orbit, sampled finely */
  ss_params q = p;
  q.dt = orb.period / 20000;
  ss_run *run = NULL;
  CHECK(ss_simulate_from(&q, &orb.x0, orb.period, NULL, &run, &e) == SS_OK, "%s", e.msg);
  for (size_t i = 0; run && i < run->n; i++)
    for (int k = 0; k < 2; k++)
      if (fabs(ss_series_value(run, ss_series_find(k ? "w2" : "w1"), i) - p.v / p.r) <
          d.stuck_band[k])
        want[SS_FIT_CYC_STICK1 + k] += 1.0 / (double)run->n;
  ss_run_free(run);
  CHECK(want[SS_FIT_CYC_STICK1] > orb.stick_frac[0], "the band holds the stuck phase and more");
  double tol[] = {2e-4, 1e-2, 1e-2, 3e-2, 3e-2};
  for (int k = 0; k < SS_FIT_CYC_N; k++) {
    CHECK(d.have[k] && fabs(d.value[k] - want[k]) < tol[k] &&
              fabs(d.value[k] - want[k]) < 3 * d.sigma[k],
          "%s: measured %.6g +- %.2g, the cycle's %.6g", ss_fit_cycle_feature(k, NULL),
          d.value[k], d.sigma[k], want[k]);
    printf("%s: measured %.6g +- %.2g, the orbit's %.6g\n", ss_fit_cycle_feature(k, NULL),
           d.value[k], d.sigma[k], want[k]);
  }
  CHECK(d.ncycles >= 15 && fabs(d.noise[0] - 0.002) < 4e-4, "%d cycles, noise %.4g",
        d.ncycles, d.noise[0]);
  ss_orbit_free(&orb);
  /* a settled record passes; one from t = 0, with the drive's first
   * cycles still growing out of the start, is flagged (its first cycle is
   * far outside the later ones' scatter) */
  CHECK(d.unsettled_z < SS_FIT_CYC_UNSETTLED, "the settled record flagged: %.3g sd",
        d.unsettled_z);
  free(t), free(w1), free(w2);
  ss_fit_cycle_data d0;
  measured(&p, 0, 3, &d0, &t, &w1, &w2);
  CHECK(d0.unsettled_z > SS_FIT_CYC_UNSETTLED, "the record from t = 0: %.3g sd (%s %.6g "
        "against %.6g)", d0.unsettled_z, ss_fit_cycle_feature(d0.unsettled_k, NULL),
        d0.unsettled_first, d0.unsettled_late);
  printf("unsettled: settled record %.3g sd, from t = 0 %.3g sd\n", d.unsettled_z, d0.unsettled_z);
  /* too few cycles */
  CHECK(ss_fit_cycle_measure(t, w1, w2, 400, p.v / p.r, &d, &e) == SS_ENOTFOUND &&
            strstr(e.msg, "at least 3 are needed"), "%s", e.msg);
  free(t), free(w1), free(w2);
}

static void test_fit(void) {
  ss_params truth, start, fit;
  ss_params_default(&truth);
  double *t, *w1, *w2;
  ss_fit_cycle_data d;
  ss_error e = {0};
  measured(&truth, 2, 5, &d, &t, &w1, &w2);
  start = truth;
  start.kr = 33e4, start.Km = -10200;
  ss_fit_hist_opts o;
  ss_fit_hist_opts_default(&o);
  o.np = 2, o.par[0] = ss_param_find("kr"), o.par[1] = ss_param_find("Km");
  ss_fit_cycle_result r;
  int rc = ss_fit_cycle(&start, &d, &o, &fit, &r, &e);
  CHECK(rc == SS_OK, "%s", e.msg);
  if (rc == SS_OK) {
    double want[] = {34e4, -10000};
    for (int k = 0; k < 2; k++)
      CHECK(r.fit.se[k] > 0 && fabs(r.fit.value[k] - want[k]) < 3 * r.fit.se[k] &&
                r.fit.se[k] < 0.02 * fabs(want[k]),
            "%s = %.6g +- %.3g, truth %.6g", r.fit.par[k]->name, r.fit.value[k], r.fit.se[k],
            want[k]);
    for (int k = 0; k < SS_FIT_CYC_N; k++)
      printf("  %s: measured %.6g +- %.2g, fitted cycle %.6g, start %.6g\n",
             ss_fit_cycle_feature(k, NULL), d.value[k], d.sigma[k], r.model[k], r.model0[k]);
    CHECK(r.sens_check < 0.05 && !r.sens_fd && r.passes >= 2 * r.fit.iterations,
          "the cycle's sensitivities (%s, %ld passes) against differences differ by %.3g",
          r.sens_fd ? "fd" : "var", r.passes, r.sens_check);
    CHECK(!(r.fit.flags & (SS_FIT_NOT_CONVERGED | SS_FIT_NEAR_SINGULAR)), "flags %#x",
          r.fit.flags);
    /* plot fit's overlay (ss_fit_cycle_trace): the fitted cycle laid over the
     * record by its upward crossing of w1's middle matches three measured
     * periods from there to 0.012 rad/s RMS (measured 0.0072: the noise's
     * 0.002 and the crossing's and the period's errors on the steep slip
     * phases), the start's cycle (5% longer) 30 times worse */
    size_t i0 = 0, m = 0;
    while (t[i0] < d.t_cross) i0++;
    while (t[i0 + m] < d.t_cross + 3 * d.value[SS_FIT_CYC_PERIOD]) m++;
    double *a = malloc(m * sizeof *a), *b = malloc(m * sizeof *b), rms[2] = {0, 0};
    for (int q = 0; q < 2; q++) {
      CHECK(ss_fit_cycle_trace(q ? &start : &fit, q ? &r.x0_start : &r.x0,
                               q ? r.model0[SS_FIT_CYC_PERIOD] : r.model[SS_FIT_CYC_PERIOD],
                               d.level, d.t_cross, t + i0, m, a, b, &e) == SS_OK, "%s", e.msg);
      for (size_t i = 0; i < m; i++) rms[q] += (a[i] - w1[i0 + i]) * (a[i] - w1[i0 + i]) / (double)m;
      rms[q] = sqrt(rms[q]);
    }
    printf("  the cycle laid over 3 periods of the record: w1's RMS difference %.3g rad/s "
           "fitted, %.3g at the start\n", rms[0], rms[1]);
    CHECK(rms[0] < 0.012 && rms[1] > 10 * rms[0], "overlay RMS %g fitted, %g start", rms[0],
          rms[1]);
    free(a), free(b);
    printf("cycle fit: kr %.6g +- %.3g, Km %.6g +- %.3g; %d iterations, %ld cycles, %.2f s, "
           "sensitivities against differences differ by %.2g\n", r.fit.value[0], r.fit.se[0],
           r.fit.value[1], r.fit.se[1], r.fit.iterations, r.orbits, r.wall, r.sens_check);
  }
  /* more parameters than features */
  ss_fit_cycle_data one = {{1, 0, 0, 0, 0}, {0.17, 0, 0, 0, 0}, {1e-3, 0, 0, 0, 0}, 0, {0, 0}, {0, 0}, 0, 0, 0, 0, 0, 0};
  CHECK(ss_fit_cycle(&start, &one, &o, &fit, &r, &e) == SS_EINVAL &&
            strstr(e.msg, "2 parameters to fit from 1 feature of the cycle"), "%s", e.msg);
  free(t), free(w1), free(w2);
}

/* The orbit's sensitivities against differences of cycles, on d: within
 * tol of each feature's largest at the step 3e-5, and nearer there than at
 * 1e-4 (the differences converge on them: the features are not smooth
 * enough in the parameters for 1e-4 to be within 1e-3). */
static void sens_agree(const ss_params *p, const ss_fit_cycle_data *d, const char *what,
                       double tol) {
  ss_fit_hist_opts o;
  ss_fit_hist_opts_default(&o);
  const char *names[] = {"Km", "M0", "a"};
  o.np = 3;
  for (int k = 0; k < o.np; k++) o.par[k] = ss_param_find(names[k]);
  double m[SS_FIT_CYC_N], S[SS_FIT_CYC_N * 3], F[2][SS_FIT_CYC_N * 3];
  long cv[2], cf[2];
  ss_error e = {0};
  CHECK(ssi_fit_cycle_sens(p, d, &o, m, S, cv, &e) == SS_OK, "%s: %s", what, e.msg);
  CHECK(cv[1] == 2 && cv[0] == 1, "%s: %ld cycles and %ld passes", what, cv[0], cv[1]);
  o.sens = ss_fit_sens_fd;
  for (int h = 0; h < 2; h++) {
    o.h_rel = h ? 3e-5 : 1e-4;
    CHECK(ssi_fit_cycle_sens(p, d, &o, m, F[h], cf, &e) == SS_OK, "%s: %s", what, e.msg);
    CHECK(cf[1] == 0 && cf[0] == 1 + 2 * o.np, "%s: %ld cycles (fd)", what, cf[0]);
  }
  int i = 0;
  for (int f = 0; f < SS_FIT_CYC_N; f++) {
    if (!d->have[f]) continue;
    double big = 0, err[2] = {0, 0};
    for (int k = 0; k < o.np; k++)
      big = fmax(big, fabs(F[1][i * o.np + k]) * fabs(ss_param_get(p, o.par[k])));
    for (int k = 0; k < o.np; k++) {
      double x = fabs(ss_param_get(p, o.par[k])), a = S[i * o.np + k] * x;
      for (int h = 0; h < 2; h++) err[h] = fmax(err[h], fabs(a - F[h][i * o.np + k] * x));
      printf("%s: d %s / d ln %s: orbit %.8g, differences %.8g (1e-4) %.8g (3e-5)\n", what,
             ss_fit_cycle_feature(f, NULL), names[k], a, F[0][i * o.np + k] * x,
             F[1][i * o.np + k] * x);
    }
    if (big > 1e-6)
      CHECK(err[1] <= tol * big && err[1] < err[0], "%s: %s: the orbit's and the differences' "
            "sensitivities differ by %.3g at 3e-5, %.3g at 1e-4 (largest %.4g)", what,
            ss_fit_cycle_feature(f, NULL), err[1], err[0], big);
    else
      CHECK(err[1] <= 1e-6 && err[0] <= 1e-6, "%s: %s: no sensitivity, yet %.3g", what,
            ss_fit_cycle_feature(f, NULL), err[1]);
    i++;
  }
}

static void test_sens(void) {
  ss_params p;
  ss_params_default(&p);
  double *t, *w1, *w2;
  ss_fit_cycle_data d;
  measured(&p, 2, 3, &d, &t, &w1, &w2);
  sens_agree(&p, &d, "bands", 3e-3);
  ss_fit_cycle_data dd = {{1, 1, 1, 0, 0}, {0.17, 3.3, 3.2, 0, 0}, {1e-3, 1e-3, 1e-3, 0, 0}, 0,
                          {0, 0}, {0, 0}, 0, 0, 0, 0, 0, 0};
  sens_agree(&p, &dd, "direct", 3e-3);
  free(t), free(w1), free(w2);
}

int main(void) {
  test_sens();
  test_measure();
  test_fit();
  return check_result("fit_cycle");
}
