/* Calibration of a friction law (stickslip/fit.h, src/analysis/ana_fit.c) on
 * characteristics sampled from a known law: without noise the fit returns
 * the law from a wrong start; with noise of known size its 1-sigma
 * intervals cover the true values in about 68% of the seeds, the residual
 * deviation is the noise's, and the tangent construction's M_0 and K_m are
 * covered by their propagated intervals; parameters the data cannot tell
 * apart (the paper's b at measured slips, Polach's C, a and b together) are
 * flagged instead of reported confidently; bad input is refused. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "stickslip/fit.h"
#include "noise.h"


#define NPT 60
static double S[NPT], T[NPT];

/* NPT slips log-spaced over [lo, hi], tau of the law of p plus noise. */
static void sample(const ss_params *p, double lo, double hi, double sigma) {
  for (int i = 0; i < NPT; i++) {
    S[i] = lo * pow(hi / lo, i / (NPT - 1.0));
    T[i] = ss_tau_pos(p, S[i], NULL, NULL) + sigma * gauss();
  }
}

static double get(const ss_params *p, const char *name) {
  return ss_param_get(p, ss_param_find(name));
}
static void put(ss_params *p, const char *name, double x) {
  ss_error e;
  CHECK(ss_param_set(p, ss_param_find(name), x, &e) == SS_OK, "%s", e.msg);
}

static void test_exact(void) {
  ss_params truth, start, fit;
  ss_params_default(&truth);
  sample(&truth, 1e-3, 1, 0);
  start = truth;
  put(&start, "a", 1.5), put(&start, "c", 4.5), put(&start, "alpha", 0.3),
      put(&start, "beta", 0.7), put(&start, "tau0", 0.12);
  ss_fit_points d = {NPT, S, T, NULL};
  ss_fit_law_opts o;
  ss_fit_law_opts_default(&start, &o);
  ss_fit_result r;
  ss_error e = {0};
  CHECK(ss_fit_law(&start, &d, &o, &fit, &r, &e) == SS_OK, "%s", e.msg);
  CHECK(r.np == 5, "free parameters %d (tau0 a c alpha beta)", r.np);
  const char *names[] = {"tau0", "a", "c", "alpha", "beta"};
  for (int k = 0; k < 5; k++) CHECK_REL(get(&fit, names[k]), get(&truth, names[k]), 1e-7);
  CHECK(r.rms < 1e-10, "rms %g", r.rms);
  CHECK(!(r.flags & (SS_FIT_NOT_CONVERGED | SS_FIT_NEAR_SINGULAR | SS_FIT_CORRELATED)),
        "flags %u", r.flags);
  CHECK(get(&fit, "b") == get(&start, "b") && get(&fit, "delta") == get(&start, "delta"),
        "held parameters unchanged");
  /* the construction after the fit is the truth's: M0 15275.6-ish of eq 8 */
  CHECK(r.have_down, "construction");
  ss_characteristic ch;
  ss_characteristic_compute(&truth, SS_CHAR_EXACT, NULL, &ch, &e);
  CHECK_REL(r.down_after[SS_FIT_M0], ch.M0, 1e-6);
  CHECK_REL(r.down_after[SS_FIT_KM], ch.Km, 1e-5);
  printf("exact: %d iterations, M0 %.2f Nm, Km %.1f Nms/rad\n", r.iterations,
         r.down_after[SS_FIT_M0], r.down_after[SS_FIT_KM]);
}

/* Coverage of the 1-sigma intervals over seeds. */
static void test_coverage(void) {
  ss_params truth, start, fit;
  ss_params_default(&truth);
  start = truth;
  put(&start, "a", 1.3), put(&start, "c", 6.5), put(&start, "alpha", 0.25), put(&start, "beta", 0.9);
  const char *names[] = {"tau0", "a", "c", "alpha", "beta"};
  ss_characteristic ch;
  ss_error e = {0};
  ss_characteristic_compute(&truth, SS_CHAR_EXACT, NULL, &ch, &e);
  const double sigma = 0.003;
  int seeds = 40, in = 0, total = 0, in_down = 0, total_down = 0, bad = 0;
  double sres = 0;
  for (int k = 0; k < seeds; k++) {
    sample(&truth, 1e-3, 1, sigma);
    ss_fit_points d = {NPT, S, T, NULL};
    ss_fit_law_opts o;
    ss_fit_law_opts_default(&start, &o);
    ss_fit_result r;
    if (ss_fit_law(&start, &d, &o, &fit, &r, &e) != SS_OK || (r.flags & SS_FIT_NOT_CONVERGED)) {
      bad++;
      continue;
    }
    for (int j = 0; j < r.np; j++) {
      CHECK(strcmp(r.par[j]->name, names[j]) == 0, "parameter %d is %s", j, r.par[j]->name);
      in += fabs(r.value[j] - get(&truth, names[j])) <= r.se[j];
      total++;
    }
    double want[2] = {ch.M0, ch.Km};
    for (int j = 0; j < 2 && r.have_down; j++) {
      in_down += fabs(r.down_after[SS_FIT_M0 + j] - want[j]) <= r.down_se[SS_FIT_M0 + j];
      total_down++;
    }
    sres += r.s_resid / seeds;
  }
  CHECK(bad == 0, "%d fits failed", bad);
  double cov = (double)in / total, cov_down = (double)in_down / total_down;
  printf("coverage of the 1-sigma intervals: %.3f of %d (parameters), %.3f of %d (M0, Km); "
         "residual deviation %.5f (noise %.5f)\n", cov, total, cov_down, total_down, sres, sigma);
  /* 200 intervals: 0.68 +- 3 binomial standard deviations (0.033) */
  CHECK(cov > 0.58 && cov < 0.78, "coverage %.3f", cov);
  CHECK(cov_down > 0.5 && cov_down < 0.86, "construction coverage %.3f", cov_down);
  CHECK_REL(sres, sigma, 0.08);
}

/* What the data cannot determine is flagged. */
static void test_identifiability(void) {
  ss_params truth, start, fit;
  ss_params_default(&truth);
  sample(&truth, 1e-3, 1, 0.003);
  start = truth;
  ss_fit_points d = {NPT, S, T, NULL};
  ss_fit_law_opts o;
  ss_fit_law_opts_default(&start, &o);
  o.hold &= ~1u << 2; /* release b (the third of tau0 a b c ...) */
  ss_fit_result r;
  ss_error e = {0};
  CHECK(ss_fit_law(&start, &d, &o, &fit, &r, &e) == SS_OK, "%s", e.msg);
  CHECK(r.np == 6, "np %d", r.np);
  CHECK(r.flags & (SS_FIT_NEAR_SINGULAR | SS_FIT_CORRELATED | SS_FIT_AT_BOUND),
        "b at slips of 1e-3 m/s and more is not determined: flags %u, se(b) %g, cond %g",
        r.flags, r.se[2], r.cond);
  /* the default fit of the same data is clean */
  ss_fit_law_opts_default(&start, &o);
  CHECK(ss_fit_law(&start, &d, &o, &fit, &r, &e) == SS_OK, "%s", e.msg);
  CHECK(!(r.flags & (SS_FIT_NEAR_SINGULAR | SS_FIT_CORRELATED)), "clean fit flagged: %u, cond %g, "
        "worst corr %g", r.flags, r.cond, r.worst_corr);

  /* Polach: wet data from a dry start; then C, a and b together */
  ss_params_default(&truth);
  truth.law = SS_LAW_POLACH;
  put(&truth, "pol_mu0", 0.30), put(&truth, "pol_B", 0.20), put(&truth, "pol_kA", 0.30),
      put(&truth, "pol_kS", 0.10);
  sample(&truth, 1e-4, 3, 0.0005);
  ss_params_default(&start);
  start.law = SS_LAW_POLACH;
  put(&start, "pol_kA", 0.9);
  ss_fit_law_opts_default(&start, &o);
  CHECK(ss_fit_law(&start, &d, &o, &fit, &r, &e) == SS_OK, "%s", e.msg);
  CHECK(r.np == 6, "polach np %d", r.np);
  for (int j = 0; j < r.np; j++) {
    double t = get(&truth, r.par[j]->name);
    CHECK(fabs(r.value[j] - t) <= 4 * r.se[j] + 1e-12 * fabs(t), "polach %s: %g +- %g, truth %g",
          r.par[j]->name, r.value[j], r.se[j], t);
  }
  o.hold = 0; /* C, a and b all free: only C a^2 b is seen */
  CHECK(ss_fit_law(&start, &d, &o, &fit, &r, &e) == SS_OK, "%s", e.msg);
  CHECK(r.flags & (SS_FIT_NEAR_SINGULAR | SS_FIT_CORRELATED),
        "C, a, b together not flagged: flags %u, cond %g", r.flags, r.cond);
}

static void test_errors(void) {
  ss_params p, fit;
  ss_params_default(&p);
  ss_fit_law_opts o;
  ss_fit_law_opts_default(&p, &o);
  ss_fit_result r;
  ss_error e = {0};
  double s[3] = {0.01, 0.02, 0.03}, t[3] = {0.3, 0.3, 0.3}, w[3] = {1, 0, 1};
  ss_fit_points d = {3, s, t, NULL};
  CHECK(ss_fit_law(&p, &d, &o, &fit, &r, &e) == SS_EINVAL &&
            strstr(e.msg, "3 points in the slip range, fewer than the 5 free parameters"),
        "%s", e.msg);
  double sn[3] = {0.01, -0.02, 0.03};
  ss_fit_points dn = {3, sn, t, NULL};
  CHECK(ss_fit_law(&p, &dn, &o, &fit, &r, &e) == SS_EINVAL && strstr(e.msg, "point 2: slip -0.02"),
        "%s", e.msg);
  ss_fit_points dw = {3, s, t, w};
  CHECK(ss_fit_law(&p, &dw, &o, &fit, &r, &e) == SS_EINVAL && strstr(e.msg, "point 2: weight 0"),
        "%s", e.msg);
  p.law = SS_LAW_TABLE;
  CHECK(ss_fit_law(&p, &d, &o, &fit, &r, &e) == SS_EINVAL && strstr(e.msg, "no parameters"),
        "%s", e.msg);
}

int main(void) {
  test_exact();
  test_coverage();
  test_identifiability();
  test_errors();
  return check_result("fit");
}
