/* An orbit diagram (sweep ... peaks S): the maxima a sweep records at a
 * point are the maxima of the run that continues its transient, as an
 * independent run from t = 0 shows them; a periodic stick-slip cycle's repeat
 * with its period (the largest the transient's own max of w1); K caps them; the
 * sweep's threads do not change them; a sweep without peaks records none. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip/analysis.h"

/* The maxima among the reversals of w1 over [ta, tb] of run (as the sweep
 * reads them: interior reversals above the one before, not below the next). */
static int run_maxima(const ss_run *run, double ta, double tb, double *out, int max) {
  double *t = NULL, *v = NULL;
  size_t n = 0;
  ss_error e;
  if (ss_run_reversals(run, ss_series_find("w1"), ta, tb, &t, &v, &n, &e)) return -1;
  int k = 0;
  for (size_t i = 1; i + 1 < n && k < max; i++)
    if (v[i] > v[i - 1] && v[i] >= v[i + 1]) out[k++] = v[i];
  free(t), free(v);
  return k;
}

static void spec_at(ss_sweep_spec *sp, double from, double to, int n, int K) {
  ss_sweep_spec_default(sp);
  sp->p1 = ss_param_find("M0"), sp->from1 = from, sp->to1 = to, sp->n1 = n;
  sp->transient = 1, sp->t_end = 4, sp->t_settle = 2;
  sp->peaks = ss_series_find("w1"), sp->peaks_returns = K;
  sp->threads = 1;
}

int main(void) {
  ss_error err;
  /* 15300 Nm: the paper's periodic stick-slip (period 0.166 s) */
  ss_sweep_spec sp;
  spec_at(&sp, 15300, 15300, 1, 12);
  ss_sweep_result r;
  CHECK(ss_sweep_run(&sp, &r, &err) == SS_OK, "sweep: %s", err.msg);
  const ss_sweep_point *pt = &r.pts[0];
  CHECK(pt->npeaks == 12 && pt->peaks, "12 returns asked, %d recorded", pt->npeaks);
  /* the cycle has two maxima of w1 a period (a small one in the slip after
   * the break-away, the large one): the maxima repeat every second return,
   * and the larger is the transient's max after settling */
  double lo = INFINITY, hi = -INFINITY;
  for (int k = 0; k < pt->npeaks; k++) lo = fmin(lo, pt->peaks[k]), hi = fmax(hi, pt->peaks[k]);
  for (int k = 0; k + 2 < pt->npeaks; k++)
    CHECK(fabs(pt->peaks[k + 2] - pt->peaks[k]) < 1e-6 * hi, "maxima %d and %d: %.12g, %.12g",
          k + 1, k + 3, pt->peaks[k], pt->peaks[k + 2]);
  CHECK(hi - lo > 0.5, "two different maxima a period: %.6g .. %.6g", lo, hi);
  CHECK(fabs(hi - pt->smax[0]) < 1e-6 * hi, "maxima %.12g, the transient's max of w1 %.12g", hi,
        pt->smax[0]);
  CHECK(hi > sp.base.v / sp.base.r + 0.5, "a stick-slip cycle's maximum %.6g is well above v/r",
        hi);

  /* the same maxima in one run from t = 0 that goes on past the transient */
  ss_params q = sp.base;
  q.M0 = 15300;
  ss_run *run = NULL;
  CHECK(ss_simulate(&q, 2 * sp.t_end, NULL, &run, &err) == SS_OK, "run: %s", err.msg);
  double want[12];
  int nw = run ? run_maxima(run, sp.t_end, run->t[run->n - 1], want, 12) : 0;
  CHECK(nw == 12, "the independent run has %d maxima after %g s", nw, sp.t_end);
  for (int k = 0; k < nw && k < pt->npeaks; k++)
    CHECK(fabs(pt->peaks[k] - want[k]) < 1e-6 * want[k], "maximum %d: %.12g, independently %.12g",
          k + 1, pt->peaks[k], want[k]);
  ss_run_free(run);

  /* K caps them; two threads over three points give the same values */
  ss_sweep_spec s3;
  spec_at(&s3, 15160, 15300, 3, 5);
  ss_sweep_result r1, r2;
  CHECK(ss_sweep_run(&s3, &r1, &err) == SS_OK, "3 points: %s", err.msg);
  s3.threads = 2;
  CHECK(ss_sweep_run(&s3, &r2, &err) == SS_OK, "3 points, 2 threads: %s", err.msg);
  for (size_t i = 0; i < 3; i++) {
    CHECK(r1.pts[i].npeaks >= 1 && r1.pts[i].npeaks <= 5, "point %zu: %d maxima (K = 5)", i,
          r1.pts[i].npeaks);
    CHECK(r1.pts[i].npeaks == r2.pts[i].npeaks &&
              memcmp(r1.pts[i].peaks, r2.pts[i].peaks,
                     sizeof(double) * (size_t)r1.pts[i].npeaks) == 0,
          "point %zu: the maxima differ between 1 and 2 threads", i);
  }
  /* without peaks nothing is recorded */
  s3.peaks = NULL, s3.threads = 1;
  ss_sweep_result r0;
  CHECK(ss_sweep_run(&s3, &r0, &err) == SS_OK, "no peaks: %s", err.msg);
  CHECK(r0.pts[0].npeaks == 0 && r0.pts[0].peaks == NULL, "a sweep without peaks has none");
  /* peaks need the transient; K in 1 .. SS_SWEEP_MAX_PEAKS */
  ss_sweep_spec bad;
  spec_at(&bad, 15300, 15300, 1, 0);
  ss_sweep_result rb;
  CHECK(ss_sweep_run(&bad, &rb, &err) == SS_EINVAL && strstr(err.msg, "returns"), "K = 0: %s",
        err.msg);
  spec_at(&bad, 15300, 15300, 1, 5);
  bad.transient = 0;
  CHECK(ss_sweep_run(&bad, &rb, &err) == SS_EINVAL && strstr(err.msg, "transient"),
        "no transient: %s", err.msg);
  ss_sweep_result_free(&r), ss_sweep_result_free(&r1), ss_sweep_result_free(&r2);
  ss_sweep_result_free(&r0);
  return check_result("sweep_peaks");
}
