/* Helpers shared by the analysis sources (not public API).  Names private to
 * a layer of the library start with ssi_ (the plotting layer's likewise, in
 * plot_impl.h); the public API's with ss_. */
#ifndef STICKSLIP_ANALYSIS_INTERNAL_H
#define STICKSLIP_ANALYSIS_INTERNAL_H

#include <gsl/gsl_multifit_nlinear.h>
#include <signal.h>
#include <stddef.h>

#include "stickslip/analysis.h"

/* A scalar function of one variable with its context. */
typedef double (*ssi_fn)(double x, void *ctx);

/* Brent root of f on [lo, hi] where f(lo), f(hi) are finite and of opposite
 * signs (flo, fhi given).  Converges to |hi-lo| <= xtol*|x|.  Returns SS_OK
 * with *root, or SS_ESOLVER when the iteration limit is reached (the best
 * estimate is still stored). */
int ssi_brent_root(ssi_fn f, void *ctx, double lo, double hi, double xtol, int max_iter,
                   double *root, int *iter);

/* Brent minimum of f on [lo, hi] from guess, which must satisfy
 * f(guess) < f(lo) and f(guess) < f(hi).  Returns SS_OK with *xmin, *fmin. */
int ssi_brent_min(ssi_fn f, void *ctx, double lo, double guess, double hi, double xtol,
                  int max_iter, double *xmin, double *fmin);

/* Solves A x = b (n x n, row-major; A and b overwritten, x may be b) by
 * Gaussian elimination with partial pivoting.  Returns 0, or -1 when a pivot
 * is not above rel times the largest entry of its row (rel 0: only an exact
 * zero is singular) or the solution is not finite. */
int ssi_solve(double *A, double *b, int n, double rel, double *x);

/* The log grid of x = s - b: x[0] = 0, x[1..n-1] log-spaced from x_min to
 * s_max - b.  x must hold n entries (n >= 3). */
void ssi_log_grid(const ss_params *p, const ss_analysis_opts *o, double *x, int n);

/* Options with defaults filled in when opt is NULL, validated. */
int ssi_opts(const ss_analysis_opts *opt, ss_analysis_opts *o, ss_error *err);

/* Time wheel w spends stuck within [ta, tb] of a run (from its event log). */
double ssi_stuck_time(const ss_run *run, int w, double ta, double tb);

/* A parallel for (ana_pool.c): task(ctx, i) for each i in 0 .. n-1, on `threads`
 * threads (<= 0: the online processors; never more than n), each thread
 * taking the next index from a shared counter.  task writes only item i's
 * output and returns 1 when item i counts as done.  When *stop becomes
 * non-zero no further item is started; the running ones finish.  progress
 * (may be NULL) is called from the calling thread with each new count of
 * items done, at least once, and last with the final count.  Returns the
 * count of items done.  Runs the items on the calling thread when no thread
 * can be started. */
typedef struct ssi_pool_spec {
  size_t n;
  int threads;
  int (*task)(void *ctx, size_t i);
  void *ctx;
  void (*progress)(void *user, size_t done, size_t total);
  void *user;
  const volatile sig_atomic_t *stop;
} ssi_pool_spec;

size_t ssi_parallel_for(const ssi_pool_spec *s);
/* The end of a pooled computation of count points of which `only` (may be
 * NULL: all) marks those asked for: *partial = 1 when fewer than count were
 * done; SS_EINTR ("WHAT stopped: D of N points done") when fewer than those
 * asked for were, else SS_OK. */
int ssi_pool_finish(const unsigned char *only, size_t count, size_t done, int *partial,
                    const char *what, ss_error *err);

/* The fits' uncertainty (ana_fit_history.c): from the weighted Jacobian J
 * (m x r->np, row-major, in the physical parameters r->value) and the
 * weighted residuals res at the solution, r's n, dof, rms (of res),
 * s_resid, cond, se (covariance s^2 (J^T J)^-1, s^2 = chi^2/dof, s2_no_dof
 * without dof), corr, the worst pair and the identifiability flags; the
 * covariance (np x np) also in cov_out unless NULL. */
struct ss_fit_result;
void ssi_fit_covariance(const double *J, const double *res, size_t m, double s2_no_dof,
                        double *cov_out, struct ss_fit_result *r);

/* The fits' least squares (ana_fit_history.c): GSL's trust-region
 * Levenberg-Marquardt on fdf from u (fdf.p entries; on SS_OK the solution),
 * at most max_iter iterations, done at xtol / gtol.  Sets r->iterations and
 * flags SS_FIT_NOT_CONVERGED at the iteration limit.  When fdf set *stopped
 * (NULL: the fit cannot be stopped) SS_EINTR; when GSL fails SS_ESOLVER
 * naming it and, if *failed (NULL: no evaluation can fail) counts failed
 * evaluations, `last` and ferr's message. */
/* Eigenvalues re + i im of the n x n matrix A (row-major) and their
 * vectors (vre, vim: component i of vector k at k n + i; unit length, the
 * largest component real positive; vim may be NULL), in GSL's order:
 * ana_equilibria.c's solve of the linearisation (what: "linearisation")
 * and of the larger monodromies. */
int ssi_eigen_any(const double *A, int n, const char *what, double *re, double *im,
                  double *vre, double *vim, ss_error *err);

/* The paper's drive's reduced coordinates (ana_orbit.c): x = R y of a
 * state y (d = th2 - th1, e = thr - u th2, z1, z2, zr), the lift y = L x
 * (th1 = -d, th2 = 0, thr = e; y has SS_NY entries, the others 0) and
 * Mr = R M L of a matrix of the mechanical state (SS_NX x SS_NX). */
void ssi_paper_reduce(const ss_params *p, const double *y, double *x);
void ssi_paper_lift(const ss_params *p, const double *x, double *y);
void ssi_paper_reduce_map(const ss_params *p, const double *M, double *Mr);

/* A description's reduced coordinates (ana_orbit.c, the shooting's: per part
 * that rolls its angles relative to its first coordinate, then every rate):
 * their number (*nang the angles, *iz1 the index of contact 1's rate), x = R
 * y, the lift y = L x (dim entries, the reference angles and the energies 0),
 * Mr = R M L of a 2 n x 2 n matrix, and the free coordinates of a section
 * state (all but the section's rate and the stuck contacts' rates).  Not for
 * the paper's drive of a table (ssi_paper_* above). */
int ssi_sys_reduction(const ss_system *sys, int *nang, int *iz1);
void ssi_sys_reduce(const ss_system *sys, const double *y, double *x);
void ssi_sys_lift(const ss_system *sys, const double *x, double *y);
void ssi_sys_reduce_map(const ss_system *sys, const double *M, double *Mr);
int ssi_sys_free_coords(const ss_system *sys, const ss_section *sec, const ss_sys_state *s,
                        int *idx);

/* The features d has of p's limit cycle (model, SS_FIT_CYC_N) and their
 * sensitivities to o's parameters, S[i np + k] for the i-th feature d has
 * (o->sens ss_fit_sens_fd: differences of cycles at o->h_rel, else the
 * orbit's own); cost[0] the cycles computed, cost[1] the variational
 * passes (may be NULL).  What ss_fit_cycle's Jacobian is made of. */
int ssi_fit_cycle_sens(const ss_params *p, const ss_fit_cycle_data *d,
                       const ss_fit_hist_opts *o, double *model, double *S, long *cost,
                       ss_error *err);

typedef struct ssi_fit_solve_spec {
  gsl_multifit_nlinear_fdf fdf;
  int max_iter;
  double xtol, gtol;
  const int *stopped, *failed;
  const char *last;       /* "; the last trial: " */
  const ss_error *ferr;   /* the last failed evaluation's error */
} ssi_fit_solve_spec;

int ssi_fit_solve(ssi_fit_solve_spec *s, gsl_vector *u, struct ss_fit_result *r, ss_error *err);

/* The history and cycle fits' parameters and GSL's unknowns u
 * (ana_fit_history.c): x = x0 e^u for a parameter >= 0 started above 0,
 * else x0 + sc u (sc = |x0|, 1 for 0), clamped to the parameter's range;
 * u = 0 is the start. */
typedef struct ssi_fit_map {
  int np;
  const ss_param_info *par[SS_FIT_PARAMS_MAX];
  double x0[SS_FIT_PARAMS_MAX], sc[SS_FIT_PARAMS_MAX];
  int logmap[SS_FIT_PARAMS_MAX];
} ssi_fit_map;

/* o->par's np (1 to SS_FIT_PARAMS_MAX, checked by the caller) parameters
 * at p's values, checked (numbers, each named once); r's par, start, np. */
int ssi_fit_map_init(ssi_fit_map *m, const ss_params *p, const ss_fit_hist_opts *o,
                     struct ss_fit_result *r, ss_error *err);
double ssi_fit_map_dx(const ssi_fit_map *m, int k, double u);
void ssi_fit_map_set(const ssi_fit_map *m, ss_params *p, const gsl_vector *u);
/* r's values at p, at a bound (flagged) within tol * |x| of an end. */
void ssi_fit_map_values(const ssi_fit_map *m, const ss_params *p, double tol,
                        struct ss_fit_result *r);

/* The parts of the attractor finders (ana_attractor.c for the paper's drive,
 * ana_sysattractor.c for a description's) that do not depend on the drive. */
struct ss_attractor;
struct ss_attractor_opts;
/* o: opt or the defaults; out cleared (NaN where nothing is known); SS_EINVAL
 * naming the options out of range. */
int ssi_att_begin(const struct ss_attractor_opts *opt, struct ss_attractor_opts *o,
                  struct ss_attractor *out, ss_error *err);
/* Marks out as stopped by the caller; the error to return (SS_EINTR). */
int ssi_att_stopped(struct ss_attractor *out, ss_error *err);
/* After a transient of t s (rc, run, e its result; run freed here when it
 * failed): 1 when the finder returns *ret (stopped, or FAILED with the
 * transient's message), else 0 with t counted in out->t_sim. */
int ssi_att_transient_failed(int rc, ss_run *run, const ss_error *e, double t,
                             struct ss_attractor *out, ss_error *err, int *ret);
/* After an orbit search (rc, e): 1 when it failed (orb freed; SS_EINTR: out
 * and err say stopped, else *nfail counted and out's status and msg say why,
 * the transient goes on), else 0 with out's status cleared. */
int ssi_att_search_failed(int rc, ss_orbit *orb, const ss_error *e, struct ss_attractor *out,
                          ss_error *err, int *nfail);
/* A verdict other than steady or a stable cycle: 1 when out is the answer (an
 * irregular motion with a positive Lyapunov exponent), else 0 with what the
 * motion was near noted. */
int ssi_att_judge_other(const ss_orbit *orb, const struct ss_attractor_opts *o,
                        struct ss_attractor *out);
/* The verdict when the retries are used up (returns SS_OK): FAILED when
 * every search failed, else IRREGULAR or UNSETTLED by w1's range. */
int ssi_att_give_up(int nfail, const struct ss_attractor_opts *o, struct ss_attractor *out);

#endif
