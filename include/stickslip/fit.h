/* stickslip analysis layer: calibration.  A friction law fitted to a
 * measured characteristic (slip velocity against adhesion coefficient) by
 * nonlinear least squares, with the uncertainty of what was fitted and what
 * it changes downstream (the tangent construction's m_R, k_0, M_0, K_m).
 *
 * The solver is GSL's multifit_nlinear (trust region, Levenberg-Marquardt)
 * with the law's analytic derivatives in its parameters (ss_law.tau_par).
 * Bounds: each free parameter keeps to its range in the parameter table,
 * through a logistic map of an unbounded unknown; the standard errors are
 * those of the parameters themselves, from the Jacobian at the solution,
 * covariance s^2 (J^T W J)^-1 with s^2 the residual variance.  Nothing here
 * prints. */
#ifndef STICKSLIP_FIT_H
#define STICKSLIP_FIT_H

#include <stddef.h>

#include "stickslip/steady.h"

#define SS_FIT_PARAMS_MAX 8

/* Measured points: slip velocity s (m/s, >= 0), adhesion coefficient tau,
 * weights w (NULL: all 1; otherwise > 0, e.g. 1/sigma^2). */
typedef struct ss_fit_points {
  size_t n;
  const double *s, *tau, *w;
} ss_fit_points;

typedef struct ss_fit_law_opts {
  unsigned hold;   /* bit i: the law's i-th parameter (ss_law.params order) held */
  double s_from, s_to; /* the slips fitted, inclusive (0 and INFINITY: all) */
  int max_iter;    /* trust-region iterations, default 200 */
} ss_fit_law_opts;

/* The law's parameters held unless asked for: the paper's b (below the
 * resolution of any measured slip) and delta (a numerical blend), Polach's
 * contact semi-axes a and b (only C a^2 b enters the law: C stands for all
 * three). */
unsigned ss_fit_law_default_hold(const ss_params *p);
void ss_fit_law_opts_default(const ss_params *p, ss_fit_law_opts *o);

/* Flags of a fit's result. */
enum {
  SS_FIT_NOT_CONVERGED = 1u << 0, /* the iteration limit came first */
  SS_FIT_NEAR_SINGULAR = 1u << 1, /* the scaled Jacobian's condition is above 1e7 */
  SS_FIT_CORRELATED = 1u << 2,    /* two parameters' correlation above 0.99 in size */
  SS_FIT_AT_BOUND = 1u << 3,      /* a parameter ended at its range's end */
  SS_FIT_NO_DOF = 1u << 4         /* as many points as free parameters: no scatter left */
};

/* What the construction gives: m_R, k_0, M_0, K_m (exact variant). */
enum { SS_FIT_MR = 0, SS_FIT_K0, SS_FIT_M0, SS_FIT_KM, SS_FIT_NDOWN };

typedef struct ss_fit_result {
  int np;                                  /* free parameters */
  const ss_param_info *par[SS_FIT_PARAMS_MAX];
  double start[SS_FIT_PARAMS_MAX], value[SS_FIT_PARAMS_MAX], se[SS_FIT_PARAMS_MAX];
  int at_bound[SS_FIT_PARAMS_MAX];
  double corr[SS_FIT_PARAMS_MAX * SS_FIT_PARAMS_MAX];
  size_t n;          /* points fitted (inside the slip range) */
  int dof;           /* n - np */
  double rms;        /* root mean square of tau's residuals (unweighted) */
  double s_resid;    /* residual standard deviation of the weighted residuals,
                        sqrt(chi^2 / dof): about 1 when the weights are
                        1/sigma^2 of the scatter, about the scatter unweighted */
  double cond;       /* condition number of the Jacobian, columns scaled by |value| */
  int iterations;
  unsigned flags;    /* SS_FIT_* */
  int worst_i, worst_j; /* the most correlated pair (-1: np < 2) */
  double worst_corr;
  /* downstream: the construction before and after, with its propagated
   * standard error (delta method over the covariance); have_down 0 when the
   * fitted or the starting law has no construction (no maximum, say) */
  int have_down;
  double down_before[SS_FIT_NDOWN], down_after[SS_FIT_NDOWN], down_se[SS_FIT_NDOWN];
} ss_fit_result;

/* Fits the law of p (paper or polach) to d over the options' slip range,
 * starting from p's values.  *fitted receives p with the fitted values (p is
 * not changed).  SS_EINVAL for a law without parameters (a table), too few
 * points (fewer than the free parameters), a negative slip, a bad weight;
 * SS_ESOLVER when the solver fails at its first step. */
int ss_fit_law(const ss_params *p, const ss_fit_points *d, const ss_fit_law_opts *o,
               ss_params *fitted, ss_fit_result *r, ss_error *err);

#endif
