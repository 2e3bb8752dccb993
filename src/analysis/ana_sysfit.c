/* A drive description fitted to a measured time history
 * (ss_sys_fit_history, stickslip/fit.h): every trial sets the parameters
 * by name on a copy of the description (ss_drive_set), builds its system,
 * simulates from its rolling state at the record's first time and
 * resamples the named quantities onto the measurement times through the
 * integrator's dense output (a step observer, the step's modes); weighted
 * residuals (yhat - y) / scale, each series' scale its measured standard
 * deviation over the record; GSL's multifit_nlinear trust region (Levenberg-
 * Marquardt) in unknowns that keep a positive parameter positive (its
 * logarithm); the Jacobian by central differences of whole runs (2 runs per
 * parameter and iteration); the covariance s^2 (J^T J)^-1 at the solution. */
#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip/fit.h"
#include "stickslip/orbit.h"

#define SYSFIT_XTOL 1e-7
#define SYSFIT_GTOL 1e-10
#define SYSFIT_FAILED_RES 1e6

typedef struct sysfit {
  const ss_sys_fit_spec *sp;
  ss_drive *d;
  ss_system *sys;
  double x0[SS_FIT_PARAMS_MAX], sc[SS_FIT_PARAMS_MAX];
  int logmap[SS_FIT_PARAMS_MAX];
  double scale[SS_FIT_SERIES_MAX];
  double *yhat, *yp, *ym;
  double *S;            /* m x np: d yhat / d x (physical values), sens var */
  ss_system *sysp;      /* 2 np: the system at x_k +- its step (a series' own derivative) */
  ss_fit_cost cost;
  ss_error last;
  int stopped;
} sysfit;

typedef struct resample {
  const ss_sys_fit_spec *sp;
  const ss_system *sys;
  size_t next;
  double *yhat, *y;
} resample;

static int on_step(void *ud, const ss_integrator *it, double t0, double t1) {
  resample *r = ud;
  (void)t0;
  const int *mode = ss_integrator_modes(it);
  while (r->next < r->sp->n && r->sp->t[r->next] <= t1) {
    if (ss_integrator_dky(it, r->sp->t[r->next], 0, r->y)) return SS_ESOLVER;
    for (int j = 0; j < r->sp->nser; j++)
      r->yhat[r->next * (size_t)r->sp->nser + (size_t)j] =
          ss_quantity_value(r->sys, &r->sp->q[j], r->y, mode);
    r->next++;
  }
  return SS_OK;
}

/* The sensitivities' run: the resampling above with, at each time, every
 * series' derivative in the parameters, d q / d x_k = grad_y q . s_k (the
 * state's columns, summed over an alias's targets) + its own at fixed state
 * (central differences on the systems at x_k +- h). */
typedef struct var_resample {
  resample r;
  const sysfit *f;
  int nt, np, owner[SS_SENS_MAX]; /* the columns' parameters */
  double hx[SS_FIT_PARAMS_MAX];   /* the own derivatives' steps (0: not analytic) */
  double *S;
} var_resample;

/* Row i's series and their derivatives at t (state y, modes mode, columns Sx). */
static void var_row(var_resample *v, size_t i, const double *y, const int *mode,
                    const double *Sx) {
  const ss_sys_fit_spec *sp = v->f->sp;
  const ss_system *sys = v->r.sys;
  int nx = 2 * sys->n;
  double yy[SS_SYS_NY_MAX + 8];
  memcpy(yy, y, sizeof(double) * (size_t)sys->dim);
  for (int j = 0; j < sp->nser; j++) {
    const ss_quantity *q = &sp->q[j];
    size_t m = i * (size_t)sp->nser + (size_t)j;
    v->r.yhat[m] = ss_quantity_value(sys, q, y, mode);
    double g[SS_ORBIT_NX_MAX];
    for (int a = 0; a < nx; a++) {
      double keep = yy[a], h = 1e-6 * fmax(fabs(keep), 1e-3);
      yy[a] = keep + h;
      double up = ss_quantity_value(sys, q, yy, mode);
      yy[a] = keep - h;
      g[a] = (up - ss_quantity_value(sys, q, yy, mode)) / (2 * h);
      yy[a] = keep;
    }
    for (int k = 0; k < v->np; k++) {
      if (!(v->hx[k] > 0)) continue;
      double d = (ss_quantity_value(&v->f->sysp[2 * k], q, y, mode) -
                  ss_quantity_value(&v->f->sysp[2 * k + 1], q, y, mode)) / (2 * v->hx[k]);
      for (int c = 0; Sx && c < v->nt; c++)
        if (v->owner[c] == k)
          for (int a = 0; a < nx; a++) d += g[a] * Sx[a * v->nt + c];
      v->S[m * (size_t)v->np + (size_t)k] = d;
    }
  }
}

static int var_step(void *ud, const ss_integrator *it, double t0, double t1) {
  var_resample *v = ud;
  (void)t0;
  const ss_sys_fit_spec *sp = v->f->sp;
  const int *mode = ss_integrator_modes(it);
  double Sx[SS_ORBIT_NX_MAX * SS_SENS_MAX];
  while (v->r.next < sp->n && sp->t[v->r.next] <= t1) {
    double t = sp->t[v->r.next];
    if (ss_integrator_dky(it, t, 0, v->r.y) || ss_integrator_param_sens_at(it, t, Sx))
      return SS_ESOLVER;
    var_row(v, v->r.next, v->r.y, mode, Sx);
    v->r.next++;
  }
  return SS_OK;
}

static double value_of(const sysfit *f, int k, double u) {
  return f->logmap[k] ? f->x0[k] * exp(u) : f->x0[k] + f->sc[k] * u;
}

/* The description at the physical values x into *d and its system into *sys. */
static int build_at(const sysfit *f, const double *x, ss_drive *d, ss_system *sys,
                    ss_error *err) {
  const ss_sys_fit_spec *sp = f->sp;
  *d = *sp->d;
  for (int k = 0; k < sp->np; k++) {
    int rc = ss_drive_set(d, sp->par[k], x[k], err);
    if (rc) return rc;
  }
  return ss_system_build_ctl(d, sp->friction, sp->eps, sp->ctl, sys, err);
}

/* The response at the physical values x into yhat; with S (sens var) its
 * sensitivities d yhat / d x into S (m x np) for the parameters the
 * equations have a derivative in (*analytic bit k), from the variational
 * equations of the same run (the transients' integrator with them). */
static int response_sens(sysfit *f, const double *x, double *yhat, double *S, unsigned *analytic,
                         ss_error *err);

static int response(sysfit *f, const double *x, double *yhat, ss_error *err) {
  return response_sens(f, x, yhat, NULL, NULL, err);
}

static int response_sens(sysfit *f, const double *x, double *yhat, double *S, unsigned *analytic,
                         ss_error *err) {
  const ss_sys_fit_spec *sp = f->sp;
  int rc = build_at(f, x, f->d, f->sys, err);
  if (rc) return rc;
  var_resample *v = NULL;
  ss_sys_par tp[SS_SENS_MAX];
  if (S) {
    *analytic = 0;
    if (!(v = calloc(1, sizeof *v))) return ss_error_set(err, SS_ENOMEM, "out of memory");
    v->f = f, v->np = sp->np, v->S = S;
    ss_drive *dd = malloc(sizeof *dd);
    if (!dd) rc = ss_error_set(err, SS_ENOMEM, "out of memory");
    ss_error skip = {0};
    /* a controller's or a moving vehicle's states have no columns */
    int plain = !rc && ss_system_need_constant(f->sys, "sens var", &skip) == SS_OK;
    for (int k = 0; plain && !rc && k < sp->np; k++) {
      int n = 0;
      if (ss_system_par_of(f->sys, f->d, sp->par[k], tp + v->nt, SS_SENS_MAX - v->nt, &n,
                           &skip))
        continue; /* by differences of runs */
      double xs[SS_FIT_PARAMS_MAX];
      memcpy(xs, x, sizeof xs);
      v->hx[k] = 1e-6 * (fabs(x[k]) > 0 ? fabs(x[k]) : 1);
      for (int q = 0; q < 2 && !rc; q++) {
        xs[k] = x[k] + (q ? -v->hx[k] : v->hx[k]);
        if (build_at(f, xs, dd, &f->sysp[2 * k + q], &skip)) v->hx[k] = 0;
      }
      if (!(v->hx[k] > 0)) continue;
      for (int c = 0; c < n; c++) v->owner[v->nt + c] = k;
      v->nt += n;
      *analytic |= 1u << k;
    }
    free(dd);
    if (rc) {
      free(v);
      return rc;
    }
  }
  ss_sys_state st;
  ss_sys_initial_state(f->sys, &st);
  st.t = sp->t[0];
  ss_integrator *it = NULL;
  rc = v && v->nt ? ss_sys_integrator_new_transient_var(f->sys, sp->p, &st, &it, err)
                  : ss_sys_integrator_new_transient(f->sys, sp->p, &st, &it, err);
  if (!rc && v && v->nt) rc = ss_integrator_set_param_sens(it, v->nt, tp, NULL, err);
  if (rc) {
    ss_integrator_free(it);
    free(v);
    return rc;
  }
  double y[SS_SYS_NY_MAX + 8];
  resample r = {sp, f->sys, 0, yhat, y};
  /* the first time is the start itself (the rolling state: no parameter
   * of these moves it) */
  const int *mode = st.mode;
  for (int j = 0; j < sp->nser; j++) yhat[j] = ss_quantity_value(f->sys, &sp->q[j], st.y, mode);
  r.next = 1;
  if (v) {
    v->r = r;
    var_row(v, 0, st.y, mode, NULL);
    ss_integrator_set_observer(it, var_step, NULL, v);
  } else {
    ss_integrator_set_observer(it, on_step, NULL, &r);
  }
  int why = 0;
  rc = ss_integrator_advance(it, sp->t[sp->n - 1], NULL, sp->stop, &why, err);
  ss_step_info info;
  ss_integrator_step_info(it, &info);
  f->cost.sims++;
  f->cost.steps += info.st.steps;
  ss_integrator_free(it);
  if (v) r.next = v->r.next;
  free(v);
  if (rc == SS_EINTR) f->stopped = 1;
  if (rc == SS_OK && r.next < sp->n) rc = ss_error_set(err, SS_ESOLVER, "the run ended early");
  return rc;
}

static void to_x(const sysfit *f, const gsl_vector *u, double *x) {
  for (int k = 0; k < f->sp->np; k++) x[k] = value_of(f, k, gsl_vector_get(u, (size_t)k));
}

static void residuals(const sysfit *f, const double *yhat, gsl_vector *r) {
  const ss_sys_fit_spec *sp = f->sp;
  for (size_t i = 0; i < sp->n; i++)
    for (int j = 0; j < sp->nser; j++) {
      size_t m = i * (size_t)sp->nser + (size_t)j;
      gsl_vector_set(r, m, (yhat[m] - sp->y[m]) / f->scale[j]);
    }
}

static int fit_f(const gsl_vector *u, void *ud, gsl_vector *r) {
  sysfit *f = ud;
  double x[SS_FIT_PARAMS_MAX];
  to_x(f, u, x);
  if (f->stopped) return GSL_EBADFUNC;
  if (response(f, x, f->yhat, &f->last)) {
    if (f->stopped) return GSL_EBADFUNC;
    gsl_vector_set_all(r, SYSFIT_FAILED_RES);
    return GSL_SUCCESS;
  }
  residuals(f, f->yhat, r);
  return GSL_SUCCESS;
}

/* Central differences in the unknowns, step h_rel in u (log-mapped: a
 * relative step of the value). */
static int fit_df(const gsl_vector *u, void *ud, gsl_matrix *J) {
  sysfit *f = ud;
  const ss_sys_fit_spec *sp = f->sp;
  double h = sp->h_rel > 0 ? sp->h_rel : 1e-4;
  size_t m = sp->n * (size_t)sp->nser;
  unsigned analytic = 0;
  if (!sp->sens_fd) {
    double x[SS_FIT_PARAMS_MAX];
    to_x(f, u, x);
    if (response_sens(f, x, f->yp, f->S, &analytic, &f->last)) {
      if (f->stopped) return GSL_EBADFUNC;
      analytic = 0;
    }
    for (int k = 0; k < sp->np; k++) {
      if (!(analytic >> k & 1u)) continue;
      double dx = f->logmap[k] ? x[k] : f->sc[k]; /* d x / d u */
      for (size_t i = 0; i < m; i++)
        gsl_matrix_set(J, i, (size_t)k,
                       f->S[i * (size_t)sp->np + (size_t)k] * dx / f->scale[i % (size_t)sp->nser]);
    }
  }
  for (int k = 0; k < sp->np; k++) {
    if (analytic >> k & 1u) continue;
    double x[SS_FIT_PARAMS_MAX];
    to_x(f, u, x);
    double uk = gsl_vector_get(u, (size_t)k);
    x[k] = value_of(f, k, uk + h);
    int a = response(f, x, f->yp, &f->last);
    x[k] = value_of(f, k, uk - h);
    int b = a ? a : response(f, x, f->ym, &f->last);
    if (f->stopped) return GSL_EBADFUNC;
    for (size_t i = 0; i < m; i++) {
      int j = (int)(i % (size_t)sp->nser);
      double d = a || b ? 0 : (f->yp[i] - f->ym[i]) / (2 * h * f->scale[j]);
      gsl_matrix_set(J, i, (size_t)k, d);
    }
  }
  return GSL_SUCCESS;
}

int ss_sys_fit_sens(const ss_sys_fit_spec *sp, double *yhat, double *S, ss_fit_cost *cost,
                    ss_error *err) {
  size_t m = sp->n * (size_t)sp->nser;
  sysfit f = {.sp = sp};
  f.d = malloc(sizeof *f.d);
  f.sys = malloc(sizeof *f.sys);
  f.yp = malloc(sizeof(double) * m);
  f.ym = malloc(sizeof(double) * m);
  f.sysp = malloc(sizeof *f.sysp * 2 * (size_t)(sp->np > 0 ? sp->np : 1));
  double x[SS_FIT_PARAMS_MAX];
  int rc = f.d && f.sys && f.yp && f.ym && f.sysp ? SS_OK : ss_error_set(err, SS_ENOMEM, "out of memory");
  for (int k = 0; !rc && k < sp->np; k++)
    if (!isfinite(x[k] = ss_drive_get(sp->d, sp->par[k], err))) rc = SS_EINVAL;
  unsigned analytic = 0;
  if (!rc) rc = response_sens(&f, x, yhat, sp->sens_fd ? NULL : S, &analytic, err);
  double h = sp->h_rel > 0 ? sp->h_rel : 1e-4;
  for (int k = 0; !rc && k < sp->np; k++) {
    if (analytic >> k & 1u) continue;
    double xs[SS_FIT_PARAMS_MAX], dx = h * (fabs(x[k]) > 0 ? fabs(x[k]) : 1);
    memcpy(xs, x, sizeof xs);
    xs[k] = x[k] + dx;
    if ((rc = response(&f, xs, f.yp, err))) break;
    xs[k] = x[k] - dx;
    if ((rc = response(&f, xs, f.ym, err))) break;
    for (size_t i = 0; i < m; i++) S[i * (size_t)sp->np + (size_t)k] = (f.yp[i] - f.ym[i]) / (2 * dx);
  }
  if (cost) *cost = f.cost;
  free(f.d), free(f.sys), free(f.yp), free(f.ym), free(f.sysp);
  return rc;
}

void ss_sys_fit_result_free(ss_sys_fit_result *r) {
  if (!r) return;
  free(r->yhat), free(r->yhat0);
  r->yhat = r->yhat0 = NULL;
}

int ss_sys_fit_history(const ss_sys_fit_spec *sp, ss_drive *fitted, ss_sys_fit_result *r,
                       ss_error *err) {
  memset(r, 0, sizeof *r);
  if (sp->np < 1 || sp->np > SS_FIT_PARAMS_MAX)
    return ss_error_set(err, SS_EINVAL, "%d parameters to fit: accepted 1 to %d", sp->np,
                        SS_FIT_PARAMS_MAX);
  if (sp->nser < 1 || sp->nser > SS_FIT_SERIES_MAX)
    return ss_error_set(err, SS_EINVAL, "%d series: accepted 1 to %d", sp->nser,
                        SS_FIT_SERIES_MAX);
  size_t m = sp->n * (size_t)sp->nser;
  if (sp->n < 2 || m <= (size_t)sp->np)
    return ss_error_set(err, SS_EINVAL, "%zu measurement times of %d series for %d parameters: "
                        "too few", sp->n, sp->nser, sp->np);
  for (size_t i = 0; i < sp->n; i++) {
    if (!isfinite(sp->t[i]) || (i && !(sp->t[i] > sp->t[i - 1])))
      return ss_error_set(err, SS_EINVAL, "the record's times must increase: row %zu, t = %g s",
                          i + 1, sp->t[i]);
    for (int j = 0; j < sp->nser; j++)
      if (!isfinite(sp->y[i * (size_t)sp->nser + (size_t)j]))
        return ss_error_set(err, SS_EINVAL, "row %zu: %s is not a number", i + 1,
                            sp->q[j].name);
  }
  sysfit f = {.sp = sp};
  f.d = malloc(sizeof *f.d);
  f.sys = malloc(sizeof *f.sys);
  f.yhat = malloc(sizeof(double) * m);
  f.yp = malloc(sizeof(double) * m);
  f.ym = malloc(sizeof(double) * m);
  f.S = malloc(sizeof(double) * m * (size_t)sp->np);
  f.sysp = malloc(sizeof *f.sysp * 2 * (size_t)sp->np);
  r->yhat = malloc(sizeof(double) * m);
  r->yhat0 = malloc(sizeof(double) * m);
  gsl_vector *u = gsl_vector_calloc((size_t)sp->np);
  gsl_matrix *cov = gsl_matrix_alloc((size_t)sp->np, (size_t)sp->np);
  gsl_multifit_nlinear_workspace *w = NULL;
  int rc = SS_OK;
  if (!f.d || !f.sys || !f.yhat || !f.yp || !f.ym || !f.S || !f.sysp || !r->yhat || !r->yhat0 ||
      !u || !cov) {
    rc = ss_error_set(err, SS_ENOMEM, "out of memory");
    goto done;
  }
  r->np = sp->np;
  for (int k = 0; k < sp->np; k++) {
    double x = ss_drive_get(sp->d, sp->par[k], err);
    if (!isfinite(x)) {
      rc = SS_EINVAL;
      goto done;
    }
    f.x0[k] = r->start[k] = x;
    f.logmap[k] = x > 0;
    f.sc[k] = fabs(x) > 0 ? fabs(x) : 1;
  }
  for (int j = 0; j < sp->nser; j++) {
    double s1 = 0, s2 = 0;
    for (size_t i = 0; i < sp->n; i++) s1 += sp->y[i * (size_t)sp->nser + (size_t)j];
    s1 /= (double)sp->n;
    for (size_t i = 0; i < sp->n; i++) {
      double e = sp->y[i * (size_t)sp->nser + (size_t)j] - s1;
      s2 += e * e;
    }
    f.scale[j] = r->scale[j] = sqrt(s2 / (double)sp->n) > 0 ? sqrt(s2 / (double)sp->n) : 1;
  }
  if ((rc = response(&f, f.x0, r->yhat0, err))) {
    if (rc != SS_EINTR && rc != SS_EINVAL) rc = SS_ESOLVER;
    goto done;
  }
  gsl_multifit_nlinear_fdf fdf = {.f = fit_f, .df = fit_df, .n = m, .p = (size_t)sp->np,
                                  .params = &f};
  gsl_multifit_nlinear_parameters fp = gsl_multifit_nlinear_default_parameters();
  w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fp, m, (size_t)sp->np);
  if (!w) {
    rc = ss_error_set(err, SS_ENOMEM, "out of memory");
    goto done;
  }
  /* two passes with several series: the first weighted by each series'
   * spread, the second by its own residual RMS there (its noise), so that a
   * series measured more precisely than its spread suggests counts as much
   * as it tells (the errors then those of the noise) */
  int passes = sp->nser > 1 ? 2 : 1;
  for (int pass = 0; pass < passes; pass++) {
    if (pass) {
      double x1[SS_FIT_PARAMS_MAX];
      to_x(&f, gsl_multifit_nlinear_position(w), x1);
      if ((rc = response(&f, x1, f.yhat, err))) goto done;
      for (int j = 0; j < sp->nser; j++) {
        double q = 0;
        for (size_t i = 0; i < sp->n; i++) {
          double e = f.yhat[i * (size_t)sp->nser + (size_t)j] - sp->y[i * (size_t)sp->nser + (size_t)j];
          q += e * e;
        }
        q = sqrt(q / (double)sp->n);
        if (q > 1e-12 * f.scale[j]) f.scale[j] = q;
      }
      gsl_vector_memcpy(u, gsl_multifit_nlinear_position(w));
    }
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    int info = 0, st = gsl_multifit_nlinear_init(u, &fdf, w);
    if (st == GSL_SUCCESS)
      st = gsl_multifit_nlinear_driver((size_t)(sp->max_iter > 0 ? sp->max_iter : 50),
                                       SYSFIT_XTOL, SYSFIT_GTOL, 0.0, NULL, NULL, &info, w);
    gsl_set_error_handler(old);
    r->iterations += (int)gsl_multifit_nlinear_niter(w);
    if (f.stopped) {
      rc = ss_error_set(err, SS_EINTR, "the fit was interrupted after %d iterations",
                        r->iterations);
      goto done;
    }
    if (st == GSL_EMAXITER) r->flags |= SS_FIT_NOT_CONVERGED;
    else if (st != GSL_SUCCESS && st != GSL_ENOPROG) {
      rc = ss_error_set(err, SS_ESOLVER, "the fit failed: %s (last trial: %s)", gsl_strerror(st),
                        f.last.msg);
      goto done;
    }
  }
  for (int j = 0; j < sp->nser; j++) r->scale[j] = f.scale[j];
  gsl_vector_memcpy(u, gsl_multifit_nlinear_position(w));
  double x[SS_FIT_PARAMS_MAX];
  to_x(&f, u, x);
  for (int k = 0; k < sp->np; k++) r->value[k] = x[k];
  /* the response, the Jacobian and the covariance at the solution */
  if ((rc = response(&f, x, r->yhat, err))) goto done;
  gsl_vector *res = gsl_vector_alloc(m);
  gsl_matrix *J = gsl_matrix_alloc(m, (size_t)sp->np);
  if (!res || !J) {
    gsl_vector_free(res), gsl_matrix_free(J);
    rc = ss_error_set(err, SS_ENOMEM, "out of memory");
    goto done;
  }
  residuals(&f, r->yhat, res);
  double chi2;
  gsl_blas_ddot(res, res, &chi2);
  fit_df(u, &f, J);
  r->n = sp->n;
  r->dof = (int)m - sp->np;
  r->s_resid = sqrt(chi2 / r->dof);
  for (int j = 0; j < sp->nser; j++) {
    double s = 0;
    for (size_t i = 0; i < sp->n; i++) {
      double e = r->yhat[i * (size_t)sp->nser + (size_t)j] - sp->y[i * (size_t)sp->nser + (size_t)j];
      s += e * e;
    }
    r->rms_series[j] = sqrt(s / (double)sp->n);
  }
  gsl_multifit_nlinear_covar(J, 0.0, cov);
  for (int a = 0; a < sp->np; a++) {
    double da = f.logmap[a] ? x[a] : f.sc[a];
    for (int b = 0; b < sp->np; b++) {
      double db = f.logmap[b] ? x[b] : f.sc[b];
      gsl_matrix_set(cov, (size_t)a, (size_t)b,
                     gsl_matrix_get(cov, (size_t)a, (size_t)b) * da * db * chi2 / r->dof);
    }
  }
  for (int a = 0; a < sp->np; a++) r->se[a] = sqrt(gsl_matrix_get(cov, (size_t)a, (size_t)a));
  for (int a = 0; a < sp->np; a++)
    for (int b = 0; b < sp->np; b++) {
      double c = gsl_matrix_get(cov, (size_t)a, (size_t)b) / (r->se[a] * r->se[b]);
      r->corr[a * sp->np + b] = c;
      if (a != b && fabs(c) > 0.99) r->flags |= SS_FIT_CORRELATED;
    }
  gsl_vector_free(res);
  gsl_matrix_free(J);
  if (fitted) {
    *fitted = *sp->d;
    for (int k = 0; k < sp->np && rc == SS_OK; k++) rc = ss_drive_set(fitted, sp->par[k], x[k], err);
  }
done:
  r->cost = f.cost;
  if (w) gsl_multifit_nlinear_free(w);
  gsl_vector_free(u);
  gsl_matrix_free(cov);
  free(f.d), free(f.sys), free(f.yhat), free(f.yp), free(f.ym), free(f.S), free(f.sysp);
  return rc;
}
