/* A friction law fitted to a measured characteristic (stickslip/fit.h):
 * GSL's multifit_nlinear trust region on the residuals sqrt(w) (tau(s) -
 * tau_measured), in unbounded unknowns u mapped onto each parameter's range
 * by x = lo + (hi - lo) / (1 + exp(-u)); the Jacobian from the law's
 * analytic parameter derivatives times dx/du.  The covariance, correlations
 * and condition are those of the physical parameters, from one SVD of the
 * Jacobian at the solution with its columns scaled by the values. */
#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ana_internal.h"
#include "stickslip/fit.h"

/* The solver's stopping tests (GSL's xtol, gtol): relative steps and
 * gradients this small leave the parameters unchanged to their printed
 * digits; ftol is GSL's recommended 0 for this driver. */
#define FIT_XTOL 1e-12
#define FIT_GTOL 1e-12
/* A logistic unknown past this size has its parameter within 1e-6 of the
 * range's width of an end: the fit reports it at the bound. */
#define FIT_U_BOUND 13.8
/* The start is moved this fraction of the range inside an end it sits on
 * (Polach's dry kA = 1 is the end of its range): the map has no finite
 * unknown there. */
#define FIT_START_INSIDE 1e-9
/* Relative step of the central differences of the construction in the
 * fitted parameters (the construction is smooth in them). */
#define FIT_DOWN_STEP 1e-5

typedef struct law_par {
  const ss_param_info *pi;
  double lo, hi;
} law_par;

/* The law's parameters in their order (ss_law.params). */
static int law_params(const ss_law *law, law_par *out) {
  char names[256];
  snprintf(names, sizeof names, "%s", law->params);
  int n = 0;
  for (char *save = NULL, *t = strtok_r(names, " ", &save); t && n < SS_FIT_PARAMS_MAX;
       t = strtok_r(NULL, " ", &save)) {
    const ss_param_info *pi = ss_param_find(t);
    if (!pi) continue;
    out[n++] = (law_par){pi, pi->min, pi->max};
  }
  return n;
}

static double *slot(ss_params *p, const ss_param_info *pi) {
  return (double *)((char *)p + pi->offset);
}

unsigned ss_fit_law_default_hold(const ss_params *p) {
  const ss_law *law = ss_law_get(p);
  law_par lp[SS_FIT_PARAMS_MAX];
  int n = law_params(law, lp);
  unsigned hold = 0;
  static const char *const held[] = {"b", "delta", "pol_a", "pol_b", NULL};
  for (int i = 0; i < n; i++)
    for (int j = 0; held[j]; j++)
      if (strcmp(lp[i].pi->name, held[j]) == 0) hold |= 1u << i;
  return hold;
}

void ss_fit_law_opts_default(const ss_params *p, ss_fit_law_opts *o) {
  o->hold = ss_fit_law_default_hold(p);
  o->s_from = 0;
  o->s_to = INFINITY;
  o->max_iter = 200;
}

typedef struct fit_ctx {
  ss_params p;   /* the working parameters */
  int np;
  law_par par[SS_FIT_PARAMS_MAX];
  int idx[SS_FIT_PARAMS_MAX]; /* each free parameter's index in the law's order */
  size_t n;
  double *s, *tau, *sw; /* the points used, sqrt of their weights */
  const ss_law *law;
} fit_ctx;

static double to_x(const law_par *lp, double u) { return lp->lo + (lp->hi - lp->lo) / (1 + exp(-u)); }
static double dx_du(const law_par *lp, double u) {
  double e = exp(-fabs(u)), sg = u >= 0 ? 1 / (1 + e) : e / (1 + e);
  return (lp->hi - lp->lo) * sg * (1 - sg);
}
static double to_u(const law_par *lp, double x) {
  double q = (x - lp->lo) / (lp->hi - lp->lo);
  if (q < FIT_START_INSIDE) q = FIT_START_INSIDE;
  if (q > 1 - FIT_START_INSIDE) q = 1 - FIT_START_INSIDE;
  return log(q / (1 - q));
}

static void set_u(fit_ctx *c, const gsl_vector *u) {
  for (int k = 0; k < c->np; k++)
    *slot(&c->p, c->par[k].pi) = to_x(&c->par[k], gsl_vector_get(u, (size_t)k));
}

static int f_res(const gsl_vector *u, void *ctx, gsl_vector *f) {
  fit_ctx *c = ctx;
  set_u(c, u);
  for (size_t i = 0; i < c->n; i++)
    gsl_vector_set(f, i, c->sw[i] * (c->law->tau(&c->p, c->s[i], NULL, NULL) - c->tau[i]));
  return GSL_SUCCESS;
}

/* The weighted Jacobian in the physical parameters (du = 0) or in u. */
static void jac_x(fit_ctx *c, gsl_matrix *J, const gsl_vector *u) {
  double g[16];
  for (size_t i = 0; i < c->n; i++) {
    c->law->tau_par(&c->p, c->s[i], g);
    for (int k = 0; k < c->np; k++) {
      double d = c->sw[i] * g[c->idx[k]];
      if (u) d *= dx_du(&c->par[k], gsl_vector_get(u, (size_t)k));
      gsl_matrix_set(J, i, (size_t)k, d);
    }
  }
}

static int df_res(const gsl_vector *u, void *ctx, gsl_matrix *J) {
  fit_ctx *c = ctx;
  set_u(c, u);
  jac_x(c, J, u);
  return GSL_SUCCESS;
}

/* The points inside the slip range, checked. */
static int take_points(fit_ctx *c, const ss_fit_points *d, const ss_fit_law_opts *o,
                       ss_error *err) {
  c->s = malloc((d->n + 1) * sizeof *c->s);
  c->tau = malloc((d->n + 1) * sizeof *c->tau);
  c->sw = malloc((d->n + 1) * sizeof *c->sw);
  if (!c->s || !c->tau || !c->sw) return ss_error_set(err, SS_ENOMEM, "out of memory");
  c->n = 0;
  for (size_t i = 0; i < d->n; i++) {
    double s = d->s[i], t = d->tau[i], w = d->w ? d->w[i] : 1;
    if (!isfinite(s) || s < 0)
      return ss_error_set(err, SS_EINVAL, "point %zu: slip %g m/s: accepted finite, >= 0 (the "
                          "positive branch of the law is fitted)", i + 1, s);
    if (!isfinite(t))
      return ss_error_set(err, SS_EINVAL, "point %zu: adhesion %g is not finite", i + 1, t);
    if (!(w > 0) || !isfinite(w))
      return ss_error_set(err, SS_EINVAL, "point %zu: weight %g: accepted above 0", i + 1, w);
    if (s < o->s_from || s > o->s_to) continue;
    c->s[c->n] = s, c->tau[c->n] = t, c->sw[c->n] = sqrt(w);
    c->n++;
  }
  if (c->n < (size_t)c->np)
    return ss_error_set(err, SS_EINVAL, "%zu point%s in the slip range, fewer than the %d "
                        "free parameter%s", c->n, c->n == 1 ? "" : "s", c->np,
                        c->np == 1 ? "" : "s");
  return SS_OK;
}

/* Covariance, correlations and condition at the solution (ana_internal.h);
 * without dof the errors are unknown (NaN); rms of the unweighted residuals. */
static void uncertainty(fit_ctx *c, ss_fit_result *r, double cov[]) {
  size_t n = c->n;
  gsl_matrix *J = gsl_matrix_alloc(n, (size_t)c->np);
  double *res = malloc(n * sizeof *res), sq = 0;
  if (J && res) {
    jac_x(c, J, NULL);
    for (size_t i = 0; i < n; i++) {
      double e = c->law->tau(&c->p, c->s[i], NULL, NULL) - c->tau[i];
      sq += e * e;
      res[i] = c->sw[i] * e;
    }
    ssi_fit_covariance(J->data, res, n, NAN, cov, r);
    r->rms = sqrt(sq / (double)n);
  }
  free(res);
  gsl_matrix_free(J);
}

static int construction(const ss_params *p, double out[SS_FIT_NDOWN]) {
  ss_characteristic ch;
  ss_error e;
  if (ss_characteristic_compute(p, SS_CHAR_EXACT, NULL, &ch, &e) != SS_OK) return -1;
  out[SS_FIT_MR] = ch.m_R, out[SS_FIT_K0] = ch.k0, out[SS_FIT_M0] = ch.M0, out[SS_FIT_KM] = ch.Km;
  return 0;
}

/* The construction before and after, and its standard error by the delta
 * method: var = g^T C g with g its central differences in the parameters. */
static void downstream(fit_ctx *c, const ss_params *before, ss_fit_result *r, const double *cov) {
  r->have_down = construction(before, r->down_before) == 0 &&
                 construction(&c->p, r->down_after) == 0;
  if (!r->have_down) return;
  double g[SS_FIT_PARAMS_MAX][SS_FIT_NDOWN];
  for (int k = 0; k < c->np; k++) {
    ss_params q = c->p;
    double *x = slot(&q, c->par[k].pi), x0 = *x, h = FIT_DOWN_STEP * (fabs(x0) > 0 ? fabs(x0) : 1);
    double up[SS_FIT_NDOWN], dn[SS_FIT_NDOWN];
    *x = x0 + h;
    int ok = construction(&q, up) == 0;
    *x = x0 - h;
    ok = ok && construction(&q, dn) == 0;
    for (int j = 0; j < SS_FIT_NDOWN; j++) g[k][j] = ok ? (up[j] - dn[j]) / (2 * h) : NAN;
  }
  for (int j = 0; j < SS_FIT_NDOWN; j++) {
    double v = 0;
    for (int a = 0; a < c->np; a++)
      for (int b = 0; b < c->np; b++) v += g[a][j] * cov[a * c->np + b] * g[b][j];
    r->down_se[j] = sqrt(v);
  }
}

int ss_fit_law(const ss_params *p, const ss_fit_points *d, const ss_fit_law_opts *o,
               ss_params *fitted, ss_fit_result *r, ss_error *err) {
  memset(r, 0, sizeof *r);
  fit_ctx *c = calloc(1, sizeof *c);
  if (!c) return ss_error_set(err, SS_ENOMEM, "out of memory");
  c->p = *p;
  c->law = ss_law_get(p);
  int rc = SS_OK;
  gsl_vector *u0 = NULL;
  double *cov = NULL;
  if (!c->law->tau_par) {
    rc = ss_error_set(err, SS_EINVAL, "the %s law has no parameters to fit (fit law paper or "
                      "fit law polach)", c->law->name);
    goto done;
  }
  law_par all[SS_FIT_PARAMS_MAX];
  int nall = law_params(c->law, all);
  for (int i = 0; i < nall; i++)
    if (!(o->hold & (1u << i))) c->idx[c->np] = i, c->par[c->np++] = all[i];
  if (c->np == 0) {
    rc = ss_error_set(err, SS_EINVAL, "every parameter of the %s law is held: nothing to fit",
                      c->law->name);
    goto done;
  }
  if ((rc = take_points(c, d, o, err))) goto done;
  r->np = c->np;
  r->n = c->n;
  u0 = gsl_vector_alloc((size_t)c->np);
  cov = malloc(sizeof *cov * (size_t)(c->np * c->np));
  if (!u0 || !cov) {
    rc = ss_error_set(err, SS_ENOMEM, "out of memory");
    goto done;
  }
  for (int k = 0; k < c->np; k++) {
    r->par[k] = c->par[k].pi;
    r->start[k] = ss_param_get(p, c->par[k].pi);
    gsl_vector_set(u0, (size_t)k, to_u(&c->par[k], r->start[k]));
  }
  ssi_fit_solve_spec sp = {.fdf = {.f = f_res, .df = df_res, .n = c->n, .p = (size_t)c->np,
                                   .params = c},
                           .max_iter = o->max_iter > 0 ? o->max_iter : 200, .xtol = FIT_XTOL,
                           .gtol = FIT_GTOL};
  if ((rc = ssi_fit_solve(&sp, u0, r, err))) goto done;
  gsl_vector *u = u0;
  set_u(c, u);
  for (int k = 0; k < c->np; k++) {
    r->value[k] = ss_param_get(&c->p, c->par[k].pi);
    r->at_bound[k] = fabs(gsl_vector_get(u, (size_t)k)) > FIT_U_BOUND;
    if (r->at_bound[k]) r->flags |= SS_FIT_AT_BOUND;
  }
  uncertainty(c, r, cov);
  downstream(c, p, r, cov);
  *fitted = c->p;
done:
  gsl_vector_free(u0);
  free(cov);
  free(c->s);
  free(c->tau);
  free(c->sw);
  free(c);
  return rc;
}
