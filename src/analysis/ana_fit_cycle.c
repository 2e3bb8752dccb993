/* The drive fitted to a measured limit cycle (stickslip/fit.h): the
 * features of a measured oscillation (period, w1's extremes, the stick
 * fractions) found robustly in a time history, and the least squares of
 * those of the computed cycle against them.  Each parameter vector's cycle
 * comes from Newton shooting started on the last converged cycle (the first
 * from ss_orbit_find); its sensitivities are central differences of
 * converged cycles, checked against twice the step at the solution. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ana_internal.h"
#include "stickslip/fit.h"

/* Stopping tests, as the history's. */
#define CYC_XTOL 1e-6
#define CYC_GTOL 1e-10
/* The stuck band: this many noise deviations (and at least this much, so
 * that a record without noise still has one). */
#define CYC_BAND_SIGMAS 4.0
#define CYC_BAND_MIN 1e-6
/* The systematic error of a stick fraction: this many samples per cycle. */
#define CYC_EDGE_SAMPLES 2.0
/* A residual where a trial has no cycle. */
#define CYC_FAILED_RES 1e6

static const char *const feat_name[SS_FIT_CYC_N] = {"period", "w1max", "w1min", "stick1",
                                                    "stick2"};
static const char *const feat_unit[SS_FIT_CYC_N] = {"s", "rad/s", "rad/s", "", ""};

const char *ss_fit_cycle_feature(int k, const char **unit) {
  if (k < 0 || k >= SS_FIT_CYC_N) return NULL;
  if (unit) *unit = feat_unit[k];
  return feat_name[k];
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Noise of a sampled signal from its second differences (robust: the
 * median absolute deviation; a smooth signal's second differences are far
 * below the noise at the sampling rates of a test). */
static double noise_of(const double *w, size_t n) {
  if (n < 5) return 0;
  double *d = malloc((n - 2) * sizeof *d);
  if (!d) return NAN;
  for (size_t i = 1; i + 1 < n; i++) d[i - 1] = fabs(w[i + 1] - 2 * w[i] + w[i - 1]);
  qsort(d, n - 2, sizeof *d, cmp_double);
  double med = d[(n - 2) / 2];
  free(d);
  return 1.4826 * med / sqrt(6.0);
}

/* The time w spends within band of w_roll over [ta, tb], sampled at
 * t[0..n-1], the crossings of the band's edges interpolated linearly. */
static double band_time(const double *t, const double *w, size_t n, double ta, double tb,
                        double w_roll, double band) {
  double in = 0;
  for (size_t i = 0; i + 1 < n; i++) {
    double a = fmax(t[i], ta), b = fmin(t[i + 1], tb);
    if (!(b > a)) continue;
    double fa = band - fabs(w[i] - w_roll), fb = band - fabs(w[i + 1] - w_roll);
    if (fa >= 0 && fb >= 0) in += b - a;
    else if (fa >= 0 || fb >= 0) in += (b - a) * (fa >= 0 ? fa : fb) / fabs(fa - fb);
  }
  return in;
}

/* Half the samples of the least-squares parabola an extreme is read from. */
#define CYC_PEAK_HALF 5

/* The extreme (sign +1 a maximum, -1 a minimum) of w[i0 .. i1-1] read off the
 * least-squares parabola through the samples within CYC_PEAK_HALF of the
 * extreme sample k: the extreme sample itself is biased by the noise (the
 * smallest of many noisy samples of a stuck phase lies two deviations
 * below it); the parabola's value at its vertex, kept inside the samples,
 * averages it out. */
static double vertex(const double *t, const double *w, size_t i0, size_t i1, int sign, size_t k);
static double extreme(const double *t, const double *w, size_t i0, size_t i1, int sign,
                      double noise, double *resol) {
  size_t k = i0;
  for (size_t i = i0; i < i1; i++)
    if (sign * w[i] > sign * w[k]) k = i;
  /* what the sampling leaves open: half the step to the nearer-valued
   * neighbour */
  double dl = k > i0 ? fabs(w[k] - w[k - 1]) : INFINITY, dr = k + 1 < i1 ? fabs(w[k + 1] - w[k]) : INFINITY;
  *resol = isfinite(fmin(dl, dr)) ? 0.5 * fmin(dl, dr) : 0;
  /* the true extreme lies inside the extreme sample (not beyond it: a
   * parabola through a corner, the stick entry's, overshoots) and within
   * three noise deviations of it */
  double v = vertex(t, w, i0, i1, sign, k), lim = w[k] - sign * 3 * (isfinite(noise) ? noise : 0);
  if (sign * v > sign * w[k]) v = w[k];
  if (sign * v < sign * lim) v = lim;
  return v;
}

static double vertex(const double *t, const double *w, size_t i0, size_t i1, int sign, size_t k) {
  size_t a = k > i0 + CYC_PEAK_HALF ? k - CYC_PEAK_HALF : i0;
  size_t b = k + CYC_PEAK_HALF + 1 < i1 ? k + CYC_PEAK_HALF + 1 : i1;
  if (b - a < 3) return w[k];
  /* fit w = c0 + c1 x + c2 x^2, x = t - t[k], by the normal equations */
  double S[5] = {0}, R[3] = {0};
  for (size_t i = a; i < b; i++) {
    double x = t[i] - t[k], p = 1;
    for (int q = 0; q < 5; q++) {
      S[q] += p;
      if (q < 3) R[q] += p * w[i];
      p *= x;
    }
  }
  double A[3][4] = {{S[0], S[1], S[2], R[0]}, {S[1], S[2], S[3], R[1]}, {S[2], S[3], S[4], R[2]}};
  for (int c = 0; c < 3; c++) {
    int piv = c;
    for (int r = c + 1; r < 3; r++)
      if (fabs(A[r][c]) > fabs(A[piv][c])) piv = r;
    if (!(fabs(A[piv][c]) > 0)) return w[k];
    for (int q = 0; q < 4; q++) {
      double tmp = A[c][q];
      A[c][q] = A[piv][q], A[piv][q] = tmp;
    }
    for (int r = 0; r < 3; r++)
      if (r != c) {
        double f = A[r][c] / A[c][c];
        for (int q = 0; q < 4; q++) A[r][q] -= f * A[c][q];
      }
  }
  double c0 = A[0][3] / A[0][0], c1 = A[1][3] / A[1][1], c2 = A[2][3] / A[2][2];
  double xa = t[a] - t[k], xb = t[b - 1] - t[k], xv = c2 != 0 ? -c1 / (2 * c2) : 0;
  if (!(xv >= xa && xv <= xb) || sign * c2 > 0) { /* no vertex inside: the fit's extreme end */
    double fa = c0 + c1 * xa + c2 * xa * xa, fb = c0 + c1 * xb + c2 * xb * xb,
           f0 = c0;
    double best = sign * fa > sign * fb ? fa : fb;
    return sign * f0 > sign * best ? f0 : best;
  }
  return c0 + c1 * xv + c2 * xv * xv;
}

/* Mean and standard error of x[0..n-1]. */
static void mean_se(const double *x, int n, double *mean, double *se) {
  double s = 0, q = 0;
  for (int i = 0; i < n; i++) s += x[i];
  *mean = s / n;
  for (int i = 0; i < n; i++) q += (x[i] - *mean) * (x[i] - *mean);
  *se = n > 1 ? sqrt(q / (n - 1) / n) : NAN;
}

int ss_fit_cycle_measure(const double *t, const double *w1, const double *w2, size_t n,
                         double w_roll, ss_fit_cycle_data *d, ss_error *err) {
  memset(d, 0, sizeof *d);
  d->noise[0] = d->noise[1] = NAN;
  if (n < 8) return ss_error_set(err, SS_ENOTFOUND, "%zu times: too few for a cycle", n);
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < n; i++) lo = fmin(lo, w1[i]), hi = fmax(hi, w1[i]);
  d->noise[0] = noise_of(w1, n);
  if (w2) d->noise[1] = noise_of(w2, n);
  if (!(hi - lo > 10 * d->noise[0]))
    return ss_error_set(err, SS_ENOTFOUND, "w1 ranges over %g rad/s, within its noise (%g): no "
                        "oscillation", hi - lo, d->noise[0]);
  /* upward crossings of the middle, with a hysteresis of a quarter of the
   * range so that noise does not make extra ones */
  double mid = 0.5 * (lo + hi), hys = 0.25 * (hi - lo);
  enum { MAXC = 4096 };
  double *tc = malloc(MAXC * sizeof *tc);
  if (!tc) return ss_error_set(err, SS_ENOMEM, "out of memory");
  int nc = 0, armed = w1[0] < mid - hys;
  for (size_t i = 1; i < n && nc < MAXC; i++) {
    if (w1[i] < mid - hys) armed = 1;
    if (armed && w1[i - 1] < mid && w1[i] >= mid) {
      double f = (mid - w1[i - 1]) / (w1[i] - w1[i - 1]);
      tc[nc++] = t[i - 1] + f * (t[i] - t[i - 1]);
      armed = 0;
    }
  }
  int ncyc = nc - 1;
  if (ncyc < 3) {
    free(tc);
    return ss_error_set(err, SS_ENOTFOUND, "%d whole cycle%s of w1 in the record: at least 3 are "
                        "needed", ncyc < 0 ? 0 : ncyc, ncyc == 1 ? "" : "s");
  }
  double *f[SS_FIT_CYC_N];
  double *buf = malloc((size_t)ncyc * SS_FIT_CYC_N * sizeof *buf);
  if (!buf) {
    free(tc);
    return ss_error_set(err, SS_ENOMEM, "out of memory");
  }
  for (int k = 0; k < SS_FIT_CYC_N; k++) f[k] = buf + (size_t)k * (size_t)ncyc;
  for (int w = 0; w < 2; w++) {
    double nz = d->noise[w];
    d->stuck_band[w] = fmax(CYC_BAND_SIGMAS * (isfinite(nz) ? nz : 0), CYC_BAND_MIN);
  }
  size_t i = 0;
  double res_ext[2] = {0, 0};
  for (int c = 0; c < ncyc; c++) {
    double a = tc[c], b = tc[c + 1], mx, mn, st[2] = {0, 0}, r1, r2;
    while (i < n && t[i] < a) i++;
    size_t j = i;
    while (j < n && t[j] < b) j++;
    mx = extreme(t, w1, i, j, 1, d->noise[0], &r1), mn = extreme(t, w1, i, j, -1, d->noise[0], &r2);
    res_ext[0] += r1 / ncyc, res_ext[1] += r2 / ncyc;
    size_t i0 = i ? i - 1 : 0, i1 = j < n ? j + 1 : n;
    st[0] = band_time(t + i0, w1 + i0, i1 - i0, a, b, w_roll, d->stuck_band[0]);
    if (w2) st[1] = band_time(t + i0, w2 + i0, i1 - i0, a, b, w_roll, d->stuck_band[1]);
    f[SS_FIT_CYC_PERIOD][c] = b - a;
    f[SS_FIT_CYC_W1MAX][c] = mx;
    f[SS_FIT_CYC_W1MIN][c] = mn;
    f[SS_FIT_CYC_STICK1][c] = st[0] / (b - a);
    f[SS_FIT_CYC_STICK2][c] = st[1] / (b - a);
  }
  for (int k = 0; k < SS_FIT_CYC_N; k++) {
    if (k == SS_FIT_CYC_STICK2 && !w2) continue;
    mean_se(f[k], ncyc, &d->value[k], &d->sigma[k]);
    /* a feature that does not scatter (a stick fraction of 0 in every
     * cycle, extremes at the same sample): the resolution of the samples */
    double res = k == SS_FIT_CYC_PERIOD ? (t[n - 1] - t[0]) / (double)(n - 1) / sqrt(12.0)
                 : k <= SS_FIT_CYC_W1MIN ? fmax(d->noise[0], 1e-9)
                                         : (t[n - 1] - t[0]) / (double)(n - 1) /
                                               d->value[SS_FIT_CYC_PERIOD] / sqrt(12.0);
    if (!(d->sigma[k] > res / sqrt((double)ncyc))) d->sigma[k] = res / sqrt((double)ncyc);
    /* where a band's edge falls in a noisy record is uncertain by about a
     * sample at each end of a stick phase, the same in every cycle: an error
     * that does not average out */
    /* an extreme: the noise (the extreme sample of a noisy phase is biased)
     * and the sampling, the same in every cycle */
    if (k == SS_FIT_CYC_W1MAX || k == SS_FIT_CYC_W1MIN)
      d->sigma[k] = hypot(d->sigma[k], hypot(isfinite(d->noise[0]) ? d->noise[0] : 0,
                                             res_ext[k - SS_FIT_CYC_W1MAX]));
    if (k >= SS_FIT_CYC_STICK1) {
      double edge = CYC_EDGE_SAMPLES * (t[n - 1] - t[0]) / (double)(n - 1) /
                    d->value[SS_FIT_CYC_PERIOD];
      d->sigma[k] = hypot(d->sigma[k], edge);
    }
    d->have[k] = 1;
  }
  d->ncycles = ncyc;
  free(buf);
  free(tc);
  return SS_OK;
}

/* ---- The computed cycle's features --------------------------------------------------- */

typedef struct cyc_ctx {
  ss_params p;
  const ss_fit_cycle_data *d;
  int np, nf, idx[SS_FIT_CYC_N];
  ssi_fit_map map;
  ss_orbit_opts oo;
  ss_sim_state guess;   /* the last converged cycle's section state */
  ss_section sec;
  int k, have_guess;
  long orbits;
  double h_rel;
  const volatile sig_atomic_t *stop;
  int stopped;
  ss_error ferr;
  int failed;
} cyc_ctx;

static double *slot(ss_params *p, const ss_param_info *pi) {
  return (double *)((char *)p + pi->offset);
}
static double scale_of(double x) { return fabs(x) > 0 ? fabs(x) : 1; }

static void features(const ss_orbit *orb, double out[SS_FIT_CYC_N]) {
  const ss_orbit_series *w = ss_orbit_series_find(orb, "w1");
  out[SS_FIT_CYC_PERIOD] = orb->period;
  out[SS_FIT_CYC_W1MAX] = w ? w->max : NAN;
  out[SS_FIT_CYC_W1MIN] = w ? w->min : NAN;
  out[SS_FIT_CYC_STICK1] = orb->stick_frac[0];
  out[SS_FIT_CYC_STICK2] = orb->stick_frac[1];
}

/* Samples of one period of the cycle for its stick fractions as measured. */
#define CYC_PERIOD_SAMPLES 4000

/* The stick fractions as a record shows them: the share of a period each
 * wheel spends within the record's stuck band of the rolling rate (stuck,
 * or creeping too slowly for the tachometer to tell), on one period
 * simulated from the cycle's section state. */
static int band_fractions(const ss_params *p, const ss_orbit *orb, const ss_fit_cycle_data *d,
                          double out[SS_FIT_CYC_N], ss_error *err) {
  ss_params q = *p;
  q.dt = orb->period / CYC_PERIOD_SAMPLES;
  ss_run *run = NULL;
  int rc = ss_simulate_from(&q, &orb->x0, orb->period, NULL, &run, err);
  if (rc) {
    ss_run_free(run);
    return rc;
  }
  double *w = malloc(run->n * sizeof *w);
  if (!w) {
    ss_run_free(run);
    return ss_error_set(err, SS_ENOMEM, "out of memory");
  }
  static const char *const names[2] = {"w1", "w2"};
  for (int k = 0; k < 2; k++) {
    ss_series_fill(run, ss_series_find(names[k]), w);
    out[SS_FIT_CYC_STICK1 + k] =
        band_time(run->t, w, run->n, run->t[0], run->t[run->n - 1], p->v / p->r,
                  d->stuck_band[k] > 0 ? d->stuck_band[k] : d->stuck_band[0]) /
        orb->period;
  }
  free(w);
  ss_run_free(run);
  return SS_OK;
}

/* The cycle at p: shooting from the last one, else a search from the
 * parameters' start.  keep: it becomes the next guess. */
static int cycle_at(cyc_ctx *c, const ss_params *p, int keep, double out[SS_FIT_CYC_N],
                    ss_error *err) {
  ss_orbit orb;
  int rc = SS_ENOTFOUND;
  if (c->have_guess) {
    rc = ss_orbit_shoot(p, &c->guess, &c->sec, c->k, &c->oo, c->stop, &orb, err);
    c->orbits++;
    if (rc == SS_OK && orb.verdict != SS_ORBIT_CYCLE) rc = SS_ENOTFOUND;
    if (rc) ss_orbit_free(&orb);
  }
  if (rc && rc != SS_EINTR) {
    rc = ss_orbit_find(p, NULL, &c->oo, c->stop, &orb, err);
    c->orbits++;
    if (rc == SS_OK && orb.verdict != SS_ORBIT_CYCLE) {
      rc = ss_error_set(err, SS_ENOTFOUND, "no limit cycle at these values (%s)",
                        orb.verdict == SS_ORBIT_STEADY ? "the motion settles to a steady state"
                                                       : "the motion is not periodic");
      ss_orbit_free(&orb);
    } else if (rc) {
      ss_orbit_free(&orb);
    }
  }
  if (rc) return rc;
  features(&orb, out);
  if (c->d->stuck_band[0] > 0 && (rc = band_fractions(p, &orb, c->d, out, err))) {
    ss_orbit_free(&orb);
    return rc;
  }
  if (keep) {
    c->guess = orb.x0, c->sec = orb.section, c->k = orb.k, c->have_guess = 1;
  }
  ss_orbit_free(&orb);
  return SS_OK;
}

static int cyc_f(const gsl_vector *u, void *ctx, gsl_vector *f) {
  cyc_ctx *c = ctx;
  if (c->stop && *c->stop) return c->stopped = 1, GSL_EBADFUNC;
  ssi_fit_map_set(&c->map, &c->p, u);
  double m[SS_FIT_CYC_N];
  ss_error e = {0};
  int rc = cycle_at(c, &c->p, 0, m, &e);
  if (rc == SS_EINTR) return c->stopped = 1, GSL_EBADFUNC;
  if (rc) c->failed++, c->ferr = e;
  for (int i = 0; i < c->nf; i++) {
    int q = c->idx[i];
    gsl_vector_set(f, (size_t)i, rc ? CYC_FAILED_RES : (m[q] - c->d->value[q]) / c->d->sigma[q]);
  }
  return GSL_SUCCESS;
}

/* The features' derivatives at p (central differences, relative step h). */
static int cyc_sens(cyc_ctx *c, const ss_params *p, double h, double *S, ss_error *err) {
  double m0[SS_FIT_CYC_N];
  int rc = cycle_at(c, p, 1, m0, err);
  if (rc) return rc;
  for (int k = 0; k < c->np; k++) {
    ss_params q = *p;
    double *x = slot(&q, c->map.par[k]), x0 = *x, dh = h * scale_of(x0), up[SS_FIT_CYC_N],
           dn[SS_FIT_CYC_N];
    *x = x0 + dh;
    if ((rc = cycle_at(c, &q, 0, up, err))) return rc;
    *x = x0 - dh;
    if ((rc = cycle_at(c, &q, 0, dn, err))) return rc;
    for (int i = 0; i < c->nf; i++) {
      int f = c->idx[i];
      S[i * c->np + k] = (up[f] - dn[f]) / (2 * dh);
    }
  }
  return SS_OK;
}

static int cyc_df(const gsl_vector *u, void *ctx, gsl_matrix *J) {
  cyc_ctx *c = ctx;
  if (c->stop && *c->stop) return c->stopped = 1, GSL_EBADFUNC;
  ssi_fit_map_set(&c->map, &c->p, u);
  double S[SS_FIT_CYC_N * SS_FIT_PARAMS_MAX];
  ss_error e = {0};
  int rc = cyc_sens(c, &c->p, c->h_rel, S, &e);
  if (rc) {
    if (rc == SS_EINTR) c->stopped = 1;
    c->failed++, c->ferr = e;
    return GSL_EBADFUNC;
  }
  for (int i = 0; i < c->nf; i++)
    for (int k = 0; k < c->np; k++)
      gsl_matrix_set(J, (size_t)i, (size_t)k,
                     S[i * c->np + k] / c->d->sigma[c->idx[i]] *
                         ssi_fit_map_dx(&c->map, k, gsl_vector_get(u, (size_t)k)));
  return GSL_SUCCESS;
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int ss_fit_cycle(const ss_params *p, const ss_fit_cycle_data *d, const ss_fit_hist_opts *o,
                 ss_params *fitted, ss_fit_cycle_result *r, ss_error *err) {
  memset(r, 0, sizeof *r);
  double wall0 = now_s();
  cyc_ctx *c = calloc(1, sizeof *c);
  if (!c) return ss_error_set(err, SS_ENOMEM, "out of memory");
  c->p = *p, c->d = d, c->np = o->np, c->stop = o->stop;
  c->h_rel = o->h_rel > 0 ? o->h_rel : SS_FIT_CYCLE_STEP;
  r->h_rel = c->h_rel;
  ss_orbit_opts_default(&c->oo);
  int rc = SS_OK;
  gsl_vector *u0 = NULL;
  for (int k = 0; k < SS_FIT_CYC_N; k++)
    if (d->have[k]) {
      if (!(d->sigma[k] > 0) || !isfinite(d->value[k])) {
        rc = ss_error_set(err, SS_EINVAL, "the %s %g with standard error %g: accepted a finite "
                          "value and an error above 0", feat_name[k], d->value[k], d->sigma[k]);
        goto done;
      }
      c->idx[c->nf++] = k;
    }
  if (c->np < 1 || c->np > SS_FIT_PARAMS_MAX || c->np > c->nf) {
    rc = ss_error_set(err, SS_EINVAL, "%d parameter%s to fit from %d feature%s of the cycle: "
                      "accepted 1 to %d", c->np, c->np == 1 ? "" : "s", c->nf,
                      c->nf == 1 ? "" : "s", c->nf < SS_FIT_PARAMS_MAX ? c->nf : SS_FIT_PARAMS_MAX);
    goto done;
  }
  if ((rc = ssi_fit_map_init(&c->map, p, o, &r->fit, err))) goto done;
  if ((rc = cycle_at(c, p, 1, r->model0, err))) {
    if (rc == SS_OK) rc = SS_ENOTFOUND;
    goto done;
  }
  u0 = gsl_vector_calloc((size_t)c->np);
  if (!u0) {
    rc = ss_error_set(err, SS_ENOMEM, "out of memory");
    goto done;
  }
  ssi_fit_solve_spec sp = {.fdf = {.f = cyc_f, .df = cyc_df, .n = (size_t)c->nf,
                                   .p = (size_t)c->np, .params = c},
                           .max_iter = o->max_iter > 0 ? o->max_iter : 50, .xtol = CYC_XTOL,
                           .gtol = CYC_GTOL, .stopped = &c->stopped, .failed = &c->failed,
                           .last = "; the last trial: ", .ferr = &c->ferr};
  if ((rc = ssi_fit_solve(&sp, u0, &r->fit, err))) goto done;
  ssi_fit_map_set(&c->map, &c->p, u0);
  ssi_fit_map_values(&c->map, &c->p, 0, &r->fit);
  double S[SS_FIT_CYC_N * SS_FIT_PARAMS_MAX], S2[SS_FIT_CYC_N * SS_FIT_PARAMS_MAX];
  if ((rc = cyc_sens(c, &c->p, 2 * c->h_rel, S2, err)) ||
      (rc = cyc_sens(c, &c->p, c->h_rel, S, err)) ||
      (rc = cycle_at(c, &c->p, 1, r->model, err)))
    goto done;
  double J[SS_FIT_CYC_N * SS_FIT_PARAMS_MAX], res[SS_FIT_CYC_N];
  for (int k = 0; k < c->np; k++) {
    double big = 0, diff = 0;
    for (int i = 0; i < c->nf; i++) {
      double sg = d->sigma[c->idx[i]], a = S[i * c->np + k] / sg, b = S2[i * c->np + k] / sg;
      big += a * a, diff += (a - b) * (a - b);
    }
    r->sens_check = fmax(r->sens_check, big > 0 ? sqrt(diff / big) : 0);
  }
  for (int i = 0; i < c->nf; i++) {
    int q = c->idx[i];
    res[i] = (r->model[q] - d->value[q]) / d->sigma[q];
    for (int k = 0; k < c->np; k++) J[i * c->np + k] = S[i * c->np + k] / d->sigma[q];
  }
  ssi_fit_covariance(J, res, (size_t)c->nf, 1, NULL, &r->fit);
  *fitted = c->p;
done:
  r->orbits = c->orbits;
  r->wall = now_s() - wall0;
  gsl_vector_free(u0);
  free(c);
  return rc;
}
