/* The drive fitted to a measured limit cycle (stickslip/fit.h): the
 * features of a measured oscillation (period, w1's extremes, the stick
 * fractions) found robustly in a time history, and the least squares of
 * those of the computed cycle against them.  Each parameter vector's cycle
 * comes from Newton shooting started on the last converged cycle (the first
 * from ss_orbit_find).  Its sensitivities (sens var, the default) are
 * the periodic orbit's own: the implicit function theorem on the shooting
 * system x* = P(x*, p), with the Poincare map's derivatives in the state
 * and in the parameters from one variational pass (the saltation matrices
 * at every event, sim.h), then a second pass from x* carrying d x* / d p
 * gives the extremes' (at the extremes' times: the envelope theorem), the
 * period's (the last return's time) and the stuck bands' crossing times.
 * sens fd: central differences of converged cycles.  Either is checked at
 * the solution, var against fd, fd against twice its step. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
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
  /* the first cycle against the later half: does the record settle? */
  for (int k = SS_FIT_CYC_PERIOD; ncyc >= 6 && k <= SS_FIT_CYC_W1MAX; k++) {
    int h = ncyc / 2, m = ncyc - h;
    double late, se;
    mean_se(f[k] + h, m, &late, &se);
    double floor = k == SS_FIT_CYC_PERIOD ? (t[n - 1] - t[0]) / (double)(n - 1) / sqrt(12.0)
                                          : fmax(isfinite(d->noise[0]) ? d->noise[0] : 0, 1e-9);
    double z = fabs(f[k][0] - late) / fmax(se * sqrt((double)m), floor);
    if (z > d->unsettled_z)
      d->unsettled_z = z, d->unsettled_k = k, d->unsettled_first = f[k][0],
      d->unsettled_late = late;
  }
  d->ncycles = ncyc;
  d->t_cross = tc[0], d->level = mid;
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
  double t_wmax, t_wmin; /* s after the section: w1's extremes on the guess */
  int sens_fd;           /* central differences of cycles instead of the orbit's own */
  long orbits, passes;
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
/* One period T of the cycle through x0, CYC_PERIOD_SAMPLES samples, and
 * room for a series of it in *w (both freed by the caller, also on failure). */
static int period_run(const ss_params *p, const ss_sim_state *x0, double T, ss_run **run,
                      double **w, ss_error *err) {
  ss_params q = *p;
  q.dt = T / CYC_PERIOD_SAMPLES;
  *run = NULL, *w = NULL;
  int rc = ss_simulate_from(&q, x0, T, NULL, run, err);
  if (rc) return rc;
  *w = malloc(2 * (*run)->n * sizeof **w);
  return *w ? SS_OK : ss_error_set(err, SS_ENOMEM, "out of memory");
}

static const char *const wheel_rate[2] = {"w1", "w2"};

static int band_fractions(const ss_params *p, const ss_orbit *orb, const ss_fit_cycle_data *d,
                          double out[SS_FIT_CYC_N], ss_error *err) {
  ss_run *run;
  double *w;
  int rc = period_run(p, &orb->x0, orb->period, &run, &w, err);
  if (rc) {
    free(w);
    ss_run_free(run);
    return rc;
  }
  for (int k = 0; k < 2; k++) {
    ss_series_fill(run, ss_series_find(wheel_rate[k]), w);
    out[SS_FIT_CYC_STICK1 + k] =
        band_time(run->t, w, run->n, run->t[0], run->t[run->n - 1], p->v / p->r,
                  d->stuck_band[k] > 0 ? d->stuck_band[k] : d->stuck_band[0]) /
        orb->period;
  }
  free(w);
  ss_run_free(run);
  return SS_OK;
}

int ss_fit_cycle_trace(const ss_params *p, const ss_sim_state *x0, double T, double level,
                       double t_align, const double *t, size_t n, double *w1, double *w2,
                       ss_error *err) {
  ss_run *run;
  double *w;
  int rc = period_run(p, x0, T, &run, &w, err);
  size_t m = run ? run->n : 0;
  if (!rc) {
    ss_series_fill(run, ss_series_find(wheel_rate[0]), w);
    ss_series_fill(run, ss_series_find(wheel_rate[1]), w + m);
  }
  /* the cycle's own upward crossing of the level */
  double tc = NAN;
  for (size_t i = 1; !rc && i < m && isnan(tc); i++)
    if (w[i - 1] < level && w[i] >= level)
      tc = run->t[i - 1] + (level - w[i - 1]) / (w[i] - w[i - 1]) * (run->t[i] - run->t[i - 1]);
  if (!rc && isnan(tc))
    rc = ss_error_set(err, SS_ENOTFOUND, "w1 does not cross %g rad/s on the computed cycle",
                      level);
  for (size_t i = 0; !rc && i < n; i++) {
    double ph = fmod(t[i] - t_align, T);
    if (ph < 0) ph += T;
    double tau = run->t[0] + fmod(tc - run->t[0] + ph, T);
    size_t lo = 0, hi = m - 1; /* the samples about tau */
    while (hi - lo > 1) {
      size_t mid = (lo + hi) / 2;
      if (run->t[mid] <= tau) lo = mid;
      else hi = mid;
    }
    double f = run->t[hi] > run->t[lo] ? (tau - run->t[lo]) / (run->t[hi] - run->t[lo]) : 0;
    f = fmin(fmax(f, 0), 1);
    w1[i] = w[lo] + f * (w[hi] - w[lo]);
    if (w2) w2[i] = w[m + lo] + f * (w[m + hi] - w[m + lo]);
  }
  free(w);
  ss_run_free(run);
  return rc;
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
    const ss_orbit_series *w = ss_orbit_series_find(&orb, "w1");
    c->t_wmax = w ? w->t_max : NAN, c->t_wmin = w ? w->t_min : NAN;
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

/* The features' derivatives at p by central differences of converged
 * cycles (relative step h), the columns k with bit k of cols set. */
static int cyc_sens_fd(cyc_ctx *c, const ss_params *p, double h, unsigned cols, double *S,
                       ss_error *err) {
  int rc = SS_OK;
  for (int k = 0; k < c->np; k++) {
    if (!(cols >> k & 1u)) continue;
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

/* ---- The orbit's own sensitivities ------------------------------------------------- */

/* The paper's reduced coordinates (ana_orbit.c's, ssi_paper_reduce). */
#define CYC_NR SS_ORBIT_NRED

/* rad/s: w1 this close to v/r rolls (the integrator sets a stuck wheel's
 * slip to exactly 0; a slip within roundoff of 0 is a stick entry). */
#define CYC_ROLL_EPS 1e-10
/* Subdivisions of a step searched for a stuck band's crossings. */
#define CYC_BAND_SUB 8
/* Bisections of a crossing's time. */
#define CYC_BAND_BISECT 48

/* The second pass: from x* with d x* / d p, the total derivatives along
 * the orbit at the extremes' times and at the bands' crossings. */
typedef struct cyc_pass {
  const ss_params *p;
  int np;
  double t0, tq[2];    /* the start; w1's max and min */
  int got[2];
  double dq[2][SS_FIT_PARAMS_MAX];   /* d z1 / d p there */
  double band[2];      /* the bands on z1, z2 (0: none) */
  double din[2][SS_FIT_PARAMS_MAX];  /* d (time within the band) / d p */
  int bad;
} cyc_pass;

static double band_g(const cyc_pass *v, int w, const double *y) {
  return fabs(y[SS_Z1 + w]) - v->band[w];
}

static int pass_step(void *ud, const ss_integrator *it, double t0, double t1) {
  cyc_pass *v = ud;
  double y[SS_NY], S[SS_NX * SS_SENS_MAX];
  for (int q = 0; q < 2; q++)
    if (!v->got[q] && v->tq[q] <= t1 - v->t0) {
      double t = fmax(v->t0 + v->tq[q], t0);
      if (ss_integrator_dky(it, t, 0, y) || ss_integrator_param_sens_at(it, t, S))
        return v->bad = 1, SS_ESOLVER;
      /* an extreme where wheel 1 rolls (stuck, or at its stick entry: a
       * corner, where the envelope theorem does not hold) is v/r, which
       * none of these parameters moves */
      int rolls = fabs(y[SS_Z1]) <= CYC_ROLL_EPS;
      for (int k = 0; k < v->np; k++) v->dq[q][k] = rolls ? 0 : S[SS_Z1 * v->np + k];
      v->got[q] = 1;
    }
  for (int w = 0; w < 2; w++) {
    if (!(v->band[w] > 0)) continue;
    double ta = t0, ga;
    if (ss_integrator_dky(it, ta, 0, y)) return v->bad = 1, SS_ESOLVER;
    ga = band_g(v, w, y);
    for (int j = 1; j <= CYC_BAND_SUB; j++) {
      double tb = t0 + (t1 - t0) * j / CYC_BAND_SUB, gb;
      if (ss_integrator_dky(it, tb, 0, y)) return v->bad = 1, SS_ESOLVER;
      gb = band_g(v, w, y);
      if ((ga < 0) != (gb < 0)) { /* a crossing of the band's edge in (ta, tb] */
        double lo = ta, hi = tb, glo = ga;
        for (int b = 0; b < CYC_BAND_BISECT; b++) {
          double mid = 0.5 * (lo + hi);
          ss_integrator_dky(it, mid, 0, y);
          double gm = band_g(v, w, y);
          if ((gm < 0) == (glo < 0)) lo = mid, glo = gm;
          else hi = mid;
        }
        double tc = 0.5 * (lo + hi), yd[SS_NY];
        if (ss_integrator_dky(it, tc, 0, y) || ss_integrator_dky(it, tc, 1, yd) ||
            ss_integrator_param_sens_at(it, tc, S))
          return v->bad = 1, SS_ESOLVER;
        double zd = yd[SS_Z1 + w];
        if (!(fabs(zd) > 0)) return v->bad = 1, SS_ESOLVER; /* grazing the edge */
        /* the crossing moves by -s_z / z'; entering the band (ga >= 0) it
         * shortens the time within, leaving lengthens it */
        for (int k = 0; k < v->np; k++) {
          double dt = -S[(SS_Z1 + w) * v->np + k] / zd;
          v->din[w][k] += ga < 0 ? dt : -dt;
        }
      }
      ta = tb, ga = gb;
    }
  }
  return SS_OK;
}

/* Solves (I - A) X = B in place of B (A n x n, B n x m, row-major). */
static int solve_fixed(int n, const double *A, int m, double *B) {
  gsl_matrix *M = gsl_matrix_alloc((size_t)n, (size_t)n);
  gsl_permutation *P = gsl_permutation_alloc((size_t)n);
  gsl_vector *b = gsl_vector_alloc((size_t)n), *x = gsl_vector_alloc((size_t)n);
  int rc = M && P && b && x ? SS_OK : SS_ENOMEM, sg;
  for (int i = 0; !rc && i < n; i++)
    for (int j = 0; j < n; j++) gsl_matrix_set(M, (size_t)i, (size_t)j, (i == j) - A[i * n + j]);
  if (!rc && (gsl_linalg_LU_decomp(M, P, &sg) || !(fabs(gsl_linalg_LU_det(M, sg)) > 0)))
    rc = SS_ESOLVER;
  for (int k = 0; !rc && k < m; k++) {
    for (int i = 0; i < n; i++) gsl_vector_set(b, (size_t)i, B[i * m + k]);
    if (gsl_linalg_LU_solve(M, P, b, x)) rc = SS_ESOLVER;
    for (int i = 0; !rc && i < n; i++) B[i * m + k] = gsl_vector_get(x, (size_t)i);
  }
  gsl_matrix_free(M), gsl_permutation_free(P), gsl_vector_free(b), gsl_vector_free(x);
  return rc;
}

/* k returns from the guess (c's cycle at p) on a variational integrator
 * with the columns par started at S0 (NULL: 0), observed by v (may be
 * NULL); *it is left to the caller to free. */
static int var_pass(cyc_ctx *c, const ss_params *p, int np, const ss_sys_par *par,
                    const double *S0, cyc_pass *v, ss_integrator **it, ss_error *err) {
  int rc = ss_integrator_new(p, &c->guess, 1, it, err);
  if (!rc) rc = ss_integrator_set_param_sens(*it, np, par, S0, err);
  if (rc) return rc;
  if (v) ss_integrator_set_observer(*it, pass_step, NULL, v);
  ss_orbit_opts *o = &c->oo;
  int why = SS_ADV_END;
  double t_lim = c->guess.t + o->t_return_max * c->k;
  for (int n = 0; !rc && n < c->k; n++) {
    rc = ss_integrator_advance(*it, t_lim, &c->sec, c->stop, &why, err);
    if (!rc && why != SS_ADV_SECTION)
      rc = ss_error_set(err, SS_ENOTFOUND, "the cycle did not return to its section");
  }
  c->passes++;
  if (!rc && v && v->bad) rc = ss_error_set(err, SS_ESOLVER, "a stuck band's edge is grazed");
  return rc;
}

/* The features' derivatives at p from the orbit's variational equations,
 * for the columns whose parameter the equations have a derivative in (bit
 * k of *cols; the others are left, their bits kept); the cycle at p is the
 * guess, m0 its features. */
static int cyc_sens_var(cyc_ctx *c, const ss_params *p, const double *m0, unsigned *cols,
                        double *S, ss_error *err) {
  ss_sys_par sp[SS_FIT_PARAMS_MAX];
  int col[SS_FIT_PARAMS_MAX], na = 0;
  for (int k = 0; k < c->np; k++)
    if (ss_rhs_par_known(p, c->map.par[k]))
      col[na] = k, sp[na++] = (ss_sys_par){.kind = SS_SP_TABLE, .pi = c->map.par[k]};
  if (!na) return SS_OK;
  /* pass 1: the Poincare map's derivatives at x*, in x and in p */
  ss_integrator *it = NULL;
  double Px[SS_NX * SS_NX], Phi[SS_NX * SS_NX], Pp[SS_NX * SS_SENS_MAX], Sf[SS_NX * SS_SENS_MAX];
  int rc = var_pass(c, p, na, sp, NULL, NULL, &it, err);
  if (!rc && (ss_integrator_fundamental(it, Phi, Px) || ss_integrator_param_sens(it, Sf, Pp)))
    rc = ss_error_set(err, SS_ESOLVER, "the cycle's variational equations");
  ss_integrator_free(it), it = NULL;
  if (rc) return rc;
  /* the free coordinates: not the section's rate, nor a stuck wheel's */
  int fr[CYC_NR], nfree = 0;
  for (int i = 0; i < CYC_NR; i++) {
    int w = i - 2;
    if (w >= 0 && w < 2 && (w == c->sec.wheel || c->guess.mode[w] == SS_STUCK)) continue;
    fr[nfree++] = i;
  }
  /* A = R Px L on them, B = R Pp: (I - A) d r = B */
  double Ar[CYC_NR * CYC_NR], A[CYC_NR * CYC_NR], B[CYC_NR * SS_SENS_MAX], red[CYC_NR],
      col_x[SS_NY] = {0}, xl[SS_NY];
  ssi_paper_reduce_map(p, Px, Ar);
  for (int i = 0; i < nfree; i++)
    for (int j = 0; j < nfree; j++) A[i * nfree + j] = Ar[fr[i] * CYC_NR + fr[j]];
  for (int k = 0; k < na; k++) {
    for (int i = 0; i < SS_NX; i++) col_x[i] = Pp[i * na + k];
    ssi_paper_reduce(p, col_x, red);
    for (int i = 0; i < nfree; i++) B[i * na + k] = red[fr[i]];
  }
  if ((rc = solve_fixed(nfree, A, na, B)))
    return ss_error_set(err, rc, "the cycle's shooting system is singular in its free "
                        "coordinates: no sensitivities (sens fd)");
  double S0[SS_NX * SS_SENS_MAX];
  for (int k = 0; k < na; k++) {
    double r[CYC_NR] = {0};
    for (int i = 0; i < nfree; i++) r[fr[i]] = B[i * na + k];
    ssi_paper_lift(p, r, xl);
    for (int i = 0; i < SS_NX; i++) S0[i * na + k] = xl[i];
  }
  /* pass 2: from x* moving with p */
  cyc_pass v = {.p = p, .np = na, .t0 = c->guess.t, .tq = {c->t_wmax, c->t_wmin}};
  int bands = c->d->stuck_band[0] > 0;
  for (int w = 0; bands && w < 2; w++)
    v.band[w] = c->d->stuck_band[w] > 0 ? c->d->stuck_band[w] : c->d->stuck_band[0];
  rc = var_pass(c, p, na, sp, S0, &v, &it, err);
  double dT[SS_FIT_PARAMS_MAX] = {0};
  if (!rc) {
    /* the last return's time: the section state moves by f+ dT beside the
     * fixed-time columns (sim.h) */
    const ss_sim_state *e = ss_integrator_state(it);
    double f[SS_NY];
    ss_rhs(p, e->mode, e->y, f);
    ss_integrator_param_sens(it, Sf, Pp);
    double ff = 0;
    for (int i = 0; i < SS_NX; i++) ff += f[i] * f[i];
    for (int k = 0; k < na; k++) {
      double s = 0;
      for (int i = 0; i < SS_NX; i++) s += f[i] * (Pp[i * na + k] - Sf[i * na + k]);
      dT[k] = ff > 0 ? s / ff : 0;
    }
    /* a band the cycle ends within gains what the period gains */
    for (int w = 0; bands && w < 2; w++)
      if (band_g(&v, w, e->y) < 0)
        for (int k = 0; k < na; k++) v.din[w][k] += dT[k];
    if (!v.got[0] || !v.got[1])
      rc = ss_error_set(err, SS_ESOLVER, "w1's extremes lie outside the cycle's pass");
  }
  ss_integrator_free(it);
  if (rc) return rc;
  double T = m0[SS_FIT_CYC_PERIOD];
  for (int a = 0; a < na; a++) {
    int k = col[a];
    double d[SS_FIT_CYC_N] = {dT[a], v.dq[0][a], v.dq[1][a], 0, 0};
    for (int w = 0; bands && w < 2; w++) /* F = in / T */
      d[SS_FIT_CYC_STICK1 + w] = v.din[w][a] / T - m0[SS_FIT_CYC_STICK1 + w] * dT[a] / T;
    for (int i = 0; i < c->nf; i++) S[i * c->np + k] = d[c->idx[i]];
    *cols &= ~(1u << k);
  }
  return SS_OK;
}

/* The features' derivatives at p: the orbit's own where it has them (the
 * stick fractions only through the stuck bands: the orbit's own stuck
 * phases, without bands, by differences), differences of cycles for the
 * rest and with fd (relative step h); model (may be NULL) the features. */
static int cyc_sens(cyc_ctx *c, const ss_params *p, double h, int fd, double *S, double *model,
                    ss_error *err) {
  double own[SS_FIT_CYC_N], *m0 = model ? model : own;
  int rc = cycle_at(c, p, 1, m0, err);
  if (rc) return rc;
  unsigned cols = (1u << c->np) - 1;
  int stick_rows = 0;
  for (int i = 0; i < c->nf; i++) stick_rows |= c->idx[i] >= SS_FIT_CYC_STICK1;
  if (!fd && !(stick_rows && !(c->d->stuck_band[0] > 0)) &&
      (rc = cyc_sens_var(c, p, m0, &cols, S, err)))
    return rc;
  return cyc_sens_fd(c, p, h, cols, S, err);
}

static int cyc_df(const gsl_vector *u, void *ctx, gsl_matrix *J) {
  cyc_ctx *c = ctx;
  if (c->stop && *c->stop) return c->stopped = 1, GSL_EBADFUNC;
  ssi_fit_map_set(&c->map, &c->p, u);
  double S[SS_FIT_CYC_N * SS_FIT_PARAMS_MAX];
  ss_error e = {0};
  int rc = cyc_sens(c, &c->p, c->h_rel, c->sens_fd, S, NULL, &e);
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

/* c's fit of o's parameters of p to d, checked; r's parameters noted. */
static int cyc_setup(cyc_ctx *c, const ss_params *p, const ss_fit_cycle_data *d,
                     const ss_fit_hist_opts *o, ss_fit_result *r, ss_error *err) {
  c->p = *p, c->d = d, c->np = o->np, c->stop = o->stop;
  c->sens_fd = o->sens == ss_fit_sens_fd;
  c->h_rel = o->h_rel > 0 ? o->h_rel : SS_FIT_CYCLE_STEP;
  ss_orbit_opts_default(&c->oo);
  for (int k = 0; k < SS_FIT_CYC_N; k++)
    if (d->have[k]) {
      if (!(d->sigma[k] > 0) || !isfinite(d->value[k]))
        return ss_error_set(err, SS_EINVAL, "the %s %g with standard error %g: accepted a "
                            "finite value and an error above 0", feat_name[k], d->value[k],
                            d->sigma[k]);
      c->idx[c->nf++] = k;
    }
  if (c->np < 1 || c->np > SS_FIT_PARAMS_MAX || c->np > c->nf)
    return ss_error_set(err, SS_EINVAL, "%d parameter%s to fit from %d feature%s of the cycle: "
                        "accepted 1 to %d", c->np, c->np == 1 ? "" : "s", c->nf,
                        c->nf == 1 ? "" : "s",
                        c->nf < SS_FIT_PARAMS_MAX ? c->nf : SS_FIT_PARAMS_MAX);
  return ssi_fit_map_init(&c->map, p, o, r, err);
}

int ssi_fit_cycle_sens(const ss_params *p, const ss_fit_cycle_data *d,
                       const ss_fit_hist_opts *o, double *model, double *S, long *cost,
                       ss_error *err) {
  cyc_ctx *c = calloc(1, sizeof *c);
  if (!c) return ss_error_set(err, SS_ENOMEM, "out of memory");
  ss_fit_result fr;
  int rc = cyc_setup(c, p, d, o, &fr, err);
  if (!rc) rc = cyc_sens(c, &c->p, c->h_rel, c->sens_fd, S, model, err);
  if (cost) cost[0] = c->orbits, cost[1] = c->passes;
  free(c);
  return rc;
}

int ss_fit_cycle(const ss_params *p, const ss_fit_cycle_data *d, const ss_fit_hist_opts *o,
                 ss_params *fitted, ss_fit_cycle_result *r, ss_error *err) {
  memset(r, 0, sizeof *r);
  double wall0 = now_s();
  cyc_ctx *c = calloc(1, sizeof *c);
  if (!c) return ss_error_set(err, SS_ENOMEM, "out of memory");
  gsl_vector *u0 = NULL;
  int rc = cyc_setup(c, p, d, o, &r->fit, err);
  r->sens_fd = c->sens_fd, r->h_rel = c->h_rel;
  if (rc) goto done;
  if ((rc = cycle_at(c, p, 1, r->model0, err))) goto done;
  r->x0_start = c->guess;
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
  /* the sensitivities at the solution, checked: the orbit's own against
   * differences at the step, differences against twice it */
  if ((rc = cyc_sens(c, &c->p, c->sens_fd ? 2 * c->h_rel : c->h_rel, 1, S2, NULL, err)) ||
      (rc = cyc_sens(c, &c->p, c->h_rel, c->sens_fd, S, NULL, err)) ||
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
  r->x0 = c->guess;
  *fitted = c->p;
done:
  r->orbits = c->orbits, r->passes = c->passes;
  r->wall = now_s() - wall0;
  gsl_vector_free(u0);
  free(c);
  return rc;
}
