/* GSL one-dimensional root and minimum searches used by the characteristic
 * and the equilibria, and the slip grid they start from.  Callers guarantee
 * the preconditions GSL checks (a sign change, a bracketing minimum), so GSL's
 * error handler (which aborts by default, and is process-global state we do
 * not touch) is never reached. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_roots.h>
#include <math.h>

#include "ana_internal.h"

typedef struct {
  ssi_fn f;
  void *ctx;
} thunk;

static double call(double x, void *v) {
  thunk *t = v;
  return t->f(x, t->ctx);
}

int ssi_brent_root(ssi_fn f, void *ctx, double lo, double hi, double xtol, int max_iter,
                   double *root, int *iter) {
  thunk t = {f, ctx};
  gsl_function F = {call, &t};
  gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!s) return SS_ENOMEM;
  if (lo > hi) {
    double tmp = lo;
    lo = hi;
    hi = tmp;
  }
  gsl_root_fsolver_set(s, &F, lo, hi);
  int status = GSL_CONTINUE, it = 0;
  double r = 0.5 * (lo + hi);
  while (status == GSL_CONTINUE && it < max_iter) {
    it++;
    if (gsl_root_fsolver_iterate(s) != GSL_SUCCESS) break;
    r = gsl_root_fsolver_root(s);
    double a = gsl_root_fsolver_x_lower(s), b = gsl_root_fsolver_x_upper(s);
    status = gsl_root_test_interval(a, b, 0, xtol);
    if (f(r, ctx) == 0) status = GSL_SUCCESS;
  }
  gsl_root_fsolver_free(s);
  *root = r;
  if (iter) *iter = it;
  return status == GSL_SUCCESS ? SS_OK : SS_ESOLVER;
}

int ssi_brent_min(ssi_fn f, void *ctx, double lo, double guess, double hi, double xtol,
                  int max_iter, double *xmin, double *fmin) {
  thunk t = {f, ctx};
  gsl_function F = {call, &t};
  gsl_min_fminimizer *s = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
  if (!s) return SS_ENOMEM;
  gsl_min_fminimizer_set(s, &F, guess, lo, hi);
  int status = GSL_CONTINUE, it = 0;
  while (status == GSL_CONTINUE && it < max_iter) {
    it++;
    if (gsl_min_fminimizer_iterate(s) != GSL_SUCCESS) break;
    double a = gsl_min_fminimizer_x_lower(s), b = gsl_min_fminimizer_x_upper(s);
    status = gsl_min_test_interval(a, b, 0, xtol);
  }
  *xmin = gsl_min_fminimizer_x_minimum(s);
  *fmin = gsl_min_fminimizer_f_minimum(s);
  gsl_min_fminimizer_free(s);
  return status == GSL_SUCCESS ? SS_OK : SS_ESOLVER;
}

void ssi_log_grid(const ss_params *p, const ss_analysis_opts *o, double *x, int n) {
  double b = ss_law_flat(p), lo = log(o->x_min), hi = log(o->s_max - b);
  x[0] = 0;
  for (int k = 1; k < n; k++) x[k] = exp(lo + (hi - lo) * (double)(k - 1) / (double)(n - 2));
  x[n - 1] = o->s_max - b;
}

void ss_analysis_opts_default(ss_analysis_opts *o) {
  o->s_max = 10;
  o->x_min = 1e-16;
  o->n_grid = 4000;
  o->xtol = 1e-13;
  o->max_iter = 200;
  o->ftol = 1e-9;
}

int ssi_opts(const ss_analysis_opts *opt, ss_analysis_opts *o, ss_error *err) {
  if (opt)
    *o = *opt;
  else
    ss_analysis_opts_default(o);
  if (!(o->x_min > 0) || !(o->s_max > o->x_min) || !isfinite(o->s_max))
    return ss_error_set(err, SS_EINVAL,
                        "slip range x_min = %g, s_max = %g m/s: need 0 < x_min < s_max", o->x_min,
                        o->s_max);
  if (o->n_grid < 3 || o->n_grid > 100000000)
    return ss_error_set(err, SS_EINVAL, "n_grid = %d: accepted 3 .. 1e8", o->n_grid);
  if (!(o->xtol > 0) || !(o->xtol < 1))
    return ss_error_set(err, SS_EINVAL, "xtol = %g: accepted (0, 1)", o->xtol);
  if (o->max_iter < 1) return ss_error_set(err, SS_EINVAL, "max_iter = %d: need >= 1", o->max_iter);
  if (!(o->ftol >= 0)) return ss_error_set(err, SS_EINVAL, "ftol = %g: need >= 0", o->ftol);
  return SS_OK;
}

int ssi_solve(double *A, double *b, int n, double rel, double *x) {
  for (int c = 0; c < n; c++) {
    int pv = c;
    for (int i = c + 1; i < n; i++)
      if (fabs(A[i * n + c]) > fabs(A[pv * n + c])) pv = i;
    double big = 0;
    for (int j = 0; j < n && rel > 0; j++) big = fmax(big, fabs(A[c * n + j]));
    if (!(fabs(A[pv * n + c]) > rel * fmax(big, 1e-300))) return -1;
    if (pv != c) {
      for (int j = 0; j < n; j++) {
        double t = A[c * n + j];
        A[c * n + j] = A[pv * n + j], A[pv * n + j] = t;
      }
      double t = b[c];
      b[c] = b[pv], b[pv] = t;
    }
    for (int i = c + 1; i < n; i++) {
      double f = A[i * n + c] / A[c * n + c];
      for (int j = c; j < n; j++) A[i * n + j] -= f * A[c * n + j];
      b[i] -= f * b[c];
    }
  }
  for (int i = n - 1; i >= 0; i--) {
    double a = b[i];
    for (int j = i + 1; j < n; j++) a -= A[i * n + j] * x[j];
    x[i] = a / A[i * n + i];
  }
  for (int i = 0; i < n; i++)
    if (!isfinite(x[i])) return -1;
  return 0;
}
