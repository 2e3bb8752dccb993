/* Benchmark (not a test): the time-history fit of three parameters (kr, Km,
 * M0) to a 2 s record at 1 ms of the paper case (w1, wr and Mshaft from the
 * paper's start, noise 0.01 rad/s, 0.02 rad/s, 200 Nm), from a start 3%, 2%
 * and 1% off: iterations, simulations, integrator steps and wall time, for
 * each sensitivity method, in the same run: the variational sensitivities
 * through the stick events (ss_fit_sens_var) and central differences of
 * whole runs (ss_fit_sens_fd).  Run:
 *   build/tests/analysis/bench_fit */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "stickslip/fit.h"
#include "noise.h"


int main(void) {
  static const struct {
    const char *name;
    ss_fit_sens_fn fn;
  } methods[] = {{"variational equations", ss_fit_sens_var},
                 {"central differences of runs", ss_fit_sens_fd}};
  ss_params truth, start, fit;
  ss_params_default(&truth);
  size_t n = 2001;
  double *t = malloc(n * sizeof *t), *y = malloc(3 * n * sizeof *y), *sg = malloc(3 * n * sizeof *sg);
  for (size_t i = 0; i < n; i++) t[i] = (double)i * 1e-3;
  ss_fit_record rec = {n, t, 3, {ss_series_find("w1"), ss_series_find("wr"), ss_series_find("Mshaft")},
                       y, sg};
  ss_error e = {0};
  if (ss_fit_sens_fd(&truth, NULL, &rec, 0, n, 0, NULL, 0, y, NULL, NULL, &e)) {
    fprintf(stderr, "record: %s\n", e.msg);
    return 1;
  }
  double noise[] = {0.01, 0.02, 200};
  for (size_t i = 0; i < n; i++)
    for (int j = 0; j < 3; j++) y[i * 3 + j] += noise[j] * gauss(), sg[i * 3 + j] = noise[j];
  /* one response with its sensitivities at the truth: to the fit's three
   * parameters, and to six */
  for (int np = 3; np <= 6; np += 3) {
    const ss_param_info *par[] = {ss_param_find("kr"), ss_param_find("Km"), ss_param_find("M0"),
                                  ss_param_find("k1"), ss_param_find("tau0"), ss_param_find("a")};
    double *yh = malloc(3 * n * sizeof *yh), *S[2];
    S[0] = malloc(3 * (size_t)np * n * sizeof *S[0]), S[1] = malloc(3 * (size_t)np * n * sizeof *S[1]);
    printf("one response and its sensitivities to %s over the 2 s:\n",
           np == 3 ? "kr, Km, M0" : "kr, Km, M0, k1, tau0, a");
    for (int k = 0; k < 2; k++) {
      ss_fit_cost cost = {0};
      clock_t c0 = clock();
      int rc = methods[k].fn(&truth, NULL, &rec, 0, n, np, par, 0, yh, S[k], &cost, &e);
      double cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
      printf("  %-30s %ld runs, %ld steps, CPU %.3f s%s\n", methods[k].name, cost.sims,
             cost.steps, cpu, rc ? " (failed)" : "");
    }
    double big = 0, diff = 0;
    for (size_t i = 0; i < 3 * (size_t)np * n; i++)
      big += S[1][i] * S[1][i], diff += (S[0][i] - S[1][i]) * (S[0][i] - S[1][i]);
    printf("  the two differ by %.2g of the columns' RMS\n", sqrt(diff / big));
    free(yh), free(S[0]), free(S[1]);
  }
  start = truth;
  start.kr = 34e4 * 0.97, start.Km = -10000 * 1.02, start.M0 = 15300 * 1.01;
  printf("fit of kr, Km, M0 to 2 s of the paper case at 1 ms (3 series, 6003 values)\n");
  printf("%-30s %5s %6s %9s %7s %6s  %s\n", "sensitivities", "iter", "runs", "steps", "wall s",
         "CPU s",
         "fitted (truth 340000, -10000, 15300)");
  for (int grow = 0; grow <= 3; grow += 3)
  for (size_t k = 0; k < sizeof methods / sizeof methods[0]; k++) {
    printf("%s\n", grow ? "the window growing in 3 stages (0.25, 0.5, 1 s) before the whole"
                        : "the whole window at once");
    ss_fit_hist_opts o;
    ss_fit_hist_opts_default(&o);
    o.np = 3, o.par[0] = ss_param_find("kr"), o.par[1] = ss_param_find("Km");
    o.par[2] = ss_param_find("M0");
    o.sens = methods[k].fn;
    o.grow_stages = grow;
    ss_fit_hist_result r;
    clock_t c0 = clock();
    int rc = ss_fit_history(&start, NULL, &rec, &o, &fit, &r, &e);
    double cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
    if (rc) {
      printf("%-30s failed: %s\n", methods[k].name, e.msg);
      continue;
    }
    printf("%-30s %5d %6ld %9ld %7.2f %6.2f  %.6g +- %.2g, %.6g +- %.2g, %.6g +- %.2g%s\n",
           methods[k].name, r.fit.iterations, r.cost.sims, r.cost.steps, r.wall, cpu, r.fit.value[0],
           r.fit.se[0], r.fit.value[1], r.fit.se[1], r.fit.value[2], r.fit.se[2],
           r.fit.flags & SS_FIT_NOT_CONVERGED ? " (not converged)" : "");
    printf("  sqrt(chi^2/dof) %.4g; sensitivities %s differ by %.2g\n", r.fit.s_resid,
           methods[k].fn == ss_fit_sens_var ? "and central differences of step 1e-6"
                                            : "at twice the step",
           r.sens_check);
    ss_fit_hist_free(&r);
  }
  free(t), free(y), free(sg);
  return 0;
}
