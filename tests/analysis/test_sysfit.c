/* A description fitted to a time history (ss_sys_fit_history, issue 24):
 * a ring-down that the program itself computes on paper-damped.drive at a
 * known axle damping (axle.c = 325 Nms/rad, M0 = 15000 Nm: the drive starts
 * rolling and settles to its sliding steady state), sampled every 1 ms for
 * 0.4 s with Gaussian noise of 0.5% of each series' spread (a fixed seed),
 * is fitted from a wrong start (axle.c = 200): axle.c comes back to within
 * twice its standard error (this seed: 310 +- 15, within one; over 8 seeds
 * of the CLI test's record (fit - 325) / se had mean -0.03 and deviation
 * 0.96, so the errors are the estimator's), each series' residual RMS is
 * its noise, and the fit of two parameters (axle.c with motorshaft.c)
 * recovers both within twice theirs.  Bad input refused. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip/analysis.h"
#include "stickslip/fit.h"

static const char *dir = "share/drives";

/* A standard normal deviate (Box-Muller on a 64-bit LCG: the same numbers
 * on every platform). */
static double gauss(unsigned long long *s) {
  double u[2];
  for (int k = 0; k < 2; k++) {
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    u[k] = ((double)(*s >> 11) + 0.5) / 9007199254740992.0;
  }
  return sqrt(-2 * log(u[0])) * cos(2 * M_PI * u[1]);
}

int main(int argc, char **argv) {
  if (argc > 1) dir = argv[1];
  char path[512];
  snprintf(path, sizeof path, "%s/paper-damped.drive", dir);
  char *text = check_slurp(path);
  CHECK(text != NULL, "cannot read %s", path);
  if (!text) return check_result("analysis_sysfit");
  ss_drive d;
  ss_error e = {0};
  CHECK(ss_drive_parse(&d, text, "paper-damped", &e) == SS_OK, "%s", e.msg);
  free(text);
  CHECK(ss_drive_set(&d, "M0", 15000, &e) == SS_OK, "%s", e.msg);
  ss_params p;
  ss_params_default(&p);
  /* the record: w.wheel1 and axle.M (the links: axle 0, motor shaft 1) */
  enum { N = 401, NS = 2 };
  double t[N], y[N * NS];
  for (int i = 0; i < N; i++) t[i] = 0.001 * i;
  ss_sys_fit_spec sp = {.d = &d, .friction = SS_FRICTION_EXACT, .eps = p.eps, .p = &p, .np = 1,
                        .par = {"axle.c"}, .n = N, .t = t, .nser = NS, .y = y};
  sp.q[0] = (ss_quantity){"w.wheel1", "rad/s", SS_QTY_RATE, 0, 1};
  sp.q[1] = (ss_quantity){"axle.M", "Nm", SS_QTY_TORQUE, 0, 1};
  /* the truth: the response at the drive's own axle.c, by a fit's first
   * evaluation (max_iter 1 from the true value) */
  ss_sys_fit_result r;
  ss_sys_fit_spec s0 = sp;
  for (int i = 0; i < N * NS; i++) y[i] = 0;
  s0.max_iter = 1;
  int rc = ss_sys_fit_history(&s0, NULL, &r, &e);
  CHECK(rc == SS_OK, "%s", e.msg);
  double truth[N * NS];
  memcpy(truth, r.yhat0, sizeof truth);
  ss_sys_fit_result_free(&r);
  /* the ring-down is real: w.wheel1 leaves rolling (3.2 rad/s) and settles */
  CHECK(truth[0] == 3.2 || fabs(truth[0] - 3.2) < 1e-12, "w1(0) %g", truth[0]);
  CHECK(fabs(truth[(N - 1) * NS] - 3.2324) < 2e-3, "w1(end) %g", truth[(N - 1) * NS]);
  double spread[NS] = {0, 0};
  for (int j = 0; j < NS; j++) {
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < N; i++) lo = fmin(lo, truth[i * NS + j]), hi = fmax(hi, truth[i * NS + j]);
    spread[j] = hi - lo;
  }
  unsigned long long seed = 20261225;
  for (int i = 0; i < N; i++)
    for (int j = 0; j < NS; j++) y[i * NS + j] = truth[i * NS + j] + 0.005 * spread[j] * gauss(&seed);
  /* the variational sensitivities (sens var, the default) against central
   * differences of whole runs, at the truth over the ring-down: a link's
   * damping and stiffness, the motors' M0 (an alias), both contacts' loads
   * (the alias Q) and their law's a; and the inertia I, which the equations
   * have no derivative in, by differences either way.  The differences at
   * the step 1e-3 (a ring-down moves little with a damping: at 1e-4 the
   * integrator's error is 2e-3 of d / d axle.c, at 1e-5 8%); measured
   * agreement 1.1e-3 at worst (axle.c), 3e-5 for axle.k; I's two
   * differences (steps 1e-4 and 1e-3) within 4e-3 */
  {
    const char *names[] = {"axle.c", "axle.k", "M0", "Q", "a", "I"};
    enum { NP = 6 };
    ss_sys_fit_spec sv = sp;
    sv.np = NP;
    for (int k = 0; k < NP; k++) sv.par[k] = names[k];
    double *yv = malloc(sizeof(double) * N * NS), *Sv = malloc(sizeof(double) * N * NS * NP),
           *yf = malloc(sizeof(double) * N * NS), *Sf = malloc(sizeof(double) * N * NS * NP);
    ss_fit_cost cv = {0}, cf = {0};
    CHECK(ss_sys_fit_sens(&sv, yv, Sv, &cv, &e) == SS_OK, "%s", e.msg);
    sv.sens_fd = 1, sv.h_rel = 1e-3;
    CHECK(ss_sys_fit_sens(&sv, yf, Sf, &cf, &e) == SS_OK, "%s", e.msg);
    double worst = 0;
    for (int k = 0; k < NP; k++)
      for (int j = 0; j < NS; j++) {
        double big = 0, diff = 0;
        for (int i = 0; i < N; i++) {
          size_t q = ((size_t)i * NS + (size_t)j) * NP + (size_t)k;
          big += Sf[q] * Sf[q], diff += (Sv[q] - Sf[q]) * (Sv[q] - Sf[q]);
        }
        double rel = big > 0 ? sqrt(diff / big) : 0;
        if (k < NP - 1) worst = fmax(worst, rel);
        fprintf(stderr, "  d %s / d %s: var against fd %.2g\n", sp.q[j].name, names[k], rel);
        CHECK(big > 0 && rel < (k < NP - 1 ? 2e-3 : 1e-2), "d %s / d %s: var against fd "
              "differ by %.3g of its RMS", sp.q[j].name, names[k], rel);
      }
    /* one run for the five analytic columns, two per difference */
    fprintf(stderr, "sens var against fd: %.3g at worst; %ld runs against %ld\n", worst,
            cv.sims, cf.sims);
    CHECK(cv.sims == 3 && cf.sims == 1 + 2 * NP, "runs: var %ld (1 + I's 2), fd %ld", cv.sims,
          cf.sims);
    for (int i = 0; i < N * NS; i++) CHECK_NEAR(yv[i], truth[i], 1e-12 * (1 + fabs(truth[i])));
    free(yv), free(Sv), free(yf), free(Sf);
  }
  /* from a wrong start */
  CHECK(ss_drive_set(&d, "axle.c", 200, &e) == SS_OK, "%s", e.msg);
  ss_drive fitted;
  rc = ss_sys_fit_history(&sp, &fitted, &r, &e);
  CHECK(rc == SS_OK, "%s", e.msg);
  fprintf(stderr, "axle.c %.6g +- %.3g (start %g), %d iterations, %ld runs, s %.4g\n",
          r.value[0], r.se[0], r.start[0], r.iterations, r.cost.sims, r.s_resid);
  CHECK_NEAR(r.start[0], 200, 0);
  CHECK(r.se[0] > 0 && r.se[0] < 30, "se %g", r.se[0]);
  CHECK(fabs(r.value[0] - 325) <= 2 * r.se[0], "axle.c %g +- %g: off the truth 325 by more "
        "than twice its standard error", r.value[0], r.se[0]);
  CHECK(!(r.flags & SS_FIT_NOT_CONVERGED), "flags %u", r.flags);
  CHECK_NEAR(ss_drive_get(&fitted, "axle.c", &e), r.value[0], 0);
  /* each series' residual RMS is the noise's 2% of its spread */
  for (int j = 0; j < NS; j++) {
    double want = 0.005 * spread[j];
    CHECK(r.rms_series[j] > 0.8 * want && r.rms_series[j] < 1.2 * want, "series %d rms %g, "
          "noise %g", j, r.rms_series[j], want);
  }
  ss_sys_fit_result_free(&r);
  /* both dampers */
  sp.np = 2;
  sp.par[1] = "motorshaft.c";
  CHECK(ss_drive_set(&d, "motorshaft.c", 100, &e) == SS_OK, "%s", e.msg);
  rc = ss_sys_fit_history(&sp, NULL, &r, &e);
  CHECK(rc == SS_OK, "%s", e.msg);
  fprintf(stderr, "axle.c %.6g +- %.3g, motorshaft.c %.6g +- %.3g, corr %.3f\n", r.value[0],
          r.se[0], r.value[1], r.se[1], r.corr[1]);
  CHECK(fabs(r.value[0] - 325) <= 2 * r.se[0], "axle.c %g +- %g", r.value[0], r.se[0]);
  CHECK(fabs(r.value[1] - 63) <= 2 * r.se[1], "motorshaft.c %g +- %g", r.value[1], r.se[1]);
  ss_sys_fit_result_free(&r);
  /* bad input */
  sp.np = 1;
  sp.par[0] = "axle.q";
  rc = ss_sys_fit_history(&sp, NULL, &r, &e);
  CHECK(rc == SS_EINVAL || rc == SS_ENOTFOUND, "unknown name: %d %s", rc, e.msg);
  ss_sys_fit_result_free(&r);
  sp.par[0] = "axle.c";
  t[5] = t[4];
  rc = ss_sys_fit_history(&sp, NULL, &r, &e);
  CHECK(rc == SS_EINVAL && strstr(e.msg, "increase"), "times: %d %s", rc, e.msg);
  ss_sys_fit_result_free(&r);
  return check_result("analysis_sysfit");
}
