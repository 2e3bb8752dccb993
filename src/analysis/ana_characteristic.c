/* The tangent construction of paper eqs 1-9 on the friction torque curve
 * M_t(w) = r Q tau_pos(r w - v): maximum M, inflection I of the descending
 * branch, tangent at I, its point R on w = v/r, the line RM and the limiting
 * motor line (M0, Km).  Exact and with the paper's rounding (analysis.h). */
#include <math.h>
#include <stdlib.h>

#include "ana_internal.h"

typedef struct {
  const ss_params *p;
  int order; /* 1: dtau/ds, 2: d2tau/ds2 */
} dctx;

/* The derivative of the given order at s = b + x. */
static double deriv(double x, void *v) {
  dctx *c = v;
  double d1, d2;
  ss_tau_pos(c->p, ss_law_flat(c->p) + x, &d1, &d2);
  return c->order == 1 ? d1 : d2;
}

/* First sign change of deriv(order) from `from` to `to` on the grid beyond
 * x_start, refined with Brent.  Returns SS_OK, SS_ENOTFOUND or SS_ESOLVER. */
static int find_change(const ss_params *p, const ss_analysis_opts *o, const double *x, int n,
                       int order, double x_start, double *root, int *iter) {
  dctx c = {p, order};
  double xprev = NAN, fprev = NAN;
  for (int k = 1; k < n; k++) {
    if (x[k] <= x_start) continue;
    double f = deriv(x[k], &c);
    if (!isfinite(f)) continue;
    if (!isnan(fprev)) {
      int want = order == 1 ? (fprev > 0 && f <= 0) : (fprev < 0 && f >= 0);
      if (want) {
        if (f == 0) {
          *root = x[k];
          *iter = 0;
          return SS_OK;
        }
        return ssi_brent_root(deriv, &c, xprev, x[k], o->xtol, o->max_iter, root, iter);
      }
    }
    xprev = x[k];
    fprev = f;
  }
  return SS_ENOTFOUND;
}

static double torque(const ss_params *p, double w, double *dMdw) {
  double d1, rQ = p->r * p->Q;
  double tau = ss_tau_pos(p, p->r * w - p->v, &d1, NULL);
  if (dMdw) *dMdw = rQ * d1 * p->r;
  return rQ * tau;
}

int ss_characteristic_compute(const ss_params *p, int variant, const ss_analysis_opts *opt,
                              ss_characteristic *out, ss_error *err) {
  ss_analysis_opts o;
  int rc = ss_params_check(p, err);
  if (rc) return rc;
  if ((rc = ssi_opts(opt, &o, err))) return rc;
  if (variant != SS_CHAR_EXACT && variant != SS_CHAR_PAPER)
    return ss_error_set(err, SS_EINVAL, "characteristic variant %d: accepted 0 (exact), 1 (paper)",
                        variant);
  double b = ss_law_flat(p);
  if (ss_law_get(p)->range(p) < o.s_max) o.s_max = ss_law_get(p)->range(p);
  if (!(o.s_max > b + o.x_min))
    return ss_error_set(err, SS_EINVAL, "s_max = %g m/s must exceed b + x_min = %g m/s", o.s_max,
                        b + o.x_min);
  double *x = malloc(sizeof(double) * (size_t)o.n_grid);
  if (!x) return ss_error_set(err, SS_ENOMEM, "out of memory for a %d-point slip grid", o.n_grid);
  ssi_log_grid(p, &o, x, o.n_grid);

  ss_characteristic c = {0};
  c.variant = variant;
  c.rQ = p->r * p->Q;
  c.w_roll = p->v / p->r;
  double xM, xI;
  rc = find_change(p, &o, x, o.n_grid, 1, ss_law_get(p)->smooth_from(p), &xM, &c.iter_M);
  if (rc == SS_OK) {
    rc = find_change(p, &o, x, o.n_grid, 2, xM, &xI, &c.iter_I);
    if (rc == SS_ENOTFOUND) {
      free(x);
      return ss_error_set(err, SS_ENOTFOUND,
                          "the friction curve has a maximum at s = %.6g m/s but no inflection "
                          "of its descending branch for s <= s_max = %g m/s",
                          b + xM, o.s_max);
    }
  } else if (rc == SS_ENOTFOUND && ss_law_get(p) != ss_law_at(0)) {
    free(x);
    return ss_error_set(err, SS_ENOTFOUND,
                        "the friction curve has no maximum for b < s <= s_max = %g m/s "
                        "(tau never decreases on the range of the %s law)",
                        o.s_max, ss_law_get(p)->name);
  } else if (rc == SS_ENOTFOUND) {
    free(x);
    return ss_error_set(err, SS_ENOTFOUND,
                        "the friction curve has no maximum for b < s <= s_max = %g m/s "
                        "(tau never decreases: a = %g, c = %g, beta = %g)",
                        o.s_max, p->a, p->c, p->beta);
  }
  free(x);
  if (rc)
    return ss_error_set(err, rc, "Brent did not converge on the %s of the characteristic",
                        c.iter_I ? "inflection" : "maximum");

  double d1, d2;
  c.s_M = b + xM;
  c.s_I = b + xI;
  ss_tau_pos(p, c.s_M, &c.d1_at_M, NULL);
  ss_tau_pos(p, c.s_I, &d1, &c.d2_at_I);
  (void)d2;
  double wM = (p->v + c.s_M) / p->r, wI = (p->v + c.s_I) / p->r, slope;
  double mM = torque(p, wM, NULL), mI = torque(p, wI, &slope);
  double intercept = mI - slope * wI;
  double wR = c.w_roll;
  if (variant == SS_CHAR_EXACT) {
    c.w_M = wM;
    c.m_M = mM;
    c.w_I = wI;
    c.m_I = mI;
    c.slope = slope;
    c.intercept = intercept;
    c.m_R = mI + slope * (wR - wI); /* point-slope form */
  } else {
    c.w_M = round(wM * 100) / 100;
    c.m_M = round(mM);
    c.w_I = round(wI * 100) / 100;
    c.m_I = round(torque(p, c.w_I, NULL));
    c.slope = round(slope);
    c.intercept = round(intercept);
    c.m_R = round(c.slope * wR + c.intercept);
    c.s_M = p->r * c.w_M - p->v;
    c.s_I = p->r * c.w_I - p->v;
  }
  c.tau_M = c.m_M / c.rQ;
  c.tau_I = c.m_I / c.rQ;
  c.w_R = wR;
  if (fabs(wR - c.w_M) <= 1e-12 * wR)
    return ss_error_set(err, SS_ENOTFOUND,
                        "the line RM is vertical: w_M = %.6g rad/s coincides with v/r = %.6g "
                        "rad/s%s",
                        c.w_M, wR, variant == SS_CHAR_PAPER ? " after rounding to 0.01" : "");
  c.k0 = (c.m_R - c.m_M) / (wR - c.w_M);
  c.M0 = 2 * c.m_R / p->u;
  c.Km = 2 * c.k0 / (p->u * p->u);
  *out = c;
  return SS_OK;
}

int ss_params_set_motor_line(ss_params *p, const ss_characteristic *c, ss_error *err) {
  ss_params q = *p;
  int rc = ss_param_set(&q, ss_param_find("M0"), c->M0, err);
  if (!rc) rc = ss_param_set(&q, ss_param_find("Km"), c->Km, err);
  if (!rc) *p = q;
  return rc;
}
