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

#include <signal.h>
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

/* ---- The drive fitted to a measured time history ----------------------------
 *
 * A record: measurement times t[0..n-1] (s, strictly increasing) and nser
 * registry series measured at them, y[i*nser + j] series j at time t[i], and
 * optionally their standard deviations (same layout; NULL: each series is
 * weighted by its scale, the standard deviation of its measured values over
 * the window, so that series of different units count alike). */
#define SS_FIT_SERIES_MAX 8

typedef struct ss_fit_record {
  size_t n;
  const double *t;
  int nser;
  const ss_series_info *si[SS_FIT_SERIES_MAX];
  const double *y;
  const double *sigma;
} ss_fit_record;

/* The start of a simulated history, at the record's first time in the
 * window:
 *   SS_FIT_START_PARAMS: the parameters' initial state (phi1_0 .. wr_0),
 *     recomputed for every parameter vector tried (w1_0 "rolling" is v/r of
 *     the v tried);
 *   SS_FIT_START_STATE: the state y (relative coordinates, model.h) as given,
 *     its wheels' modes by the parameters tried (ss_sim_state_from_y);
 *   SS_FIT_START_DATA: the measured values at the first time, converted by
 *     the parameters tried: the rates w1 w2 wr, the axle's twist (or Mshaft)
 *     and the motor shaft's (rtwist or Mcoupling) where measured (not NaN),
 *     the others those of the tried parameters' steady sliding state whose
 *     slip is nearest the measured wheel's (the drive ran steadily before
 *     the record began); SS_EINVAL when it has none. */
enum { SS_FIT_START_PARAMS = 0, SS_FIT_START_STATE = 1, SS_FIT_START_DATA = 2 };

typedef struct ss_fit_start {
  int kind;          /* SS_FIT_START_* */
  double y[SS_NY];   /* STATE: the state */
  double w[3];       /* DATA: w1 w2 wr, rad/s (NaN: not measured) */
  double twist, Mshaft, rtwist, Mcoupling; /* DATA: rad, Nm (NaN: not measured) */
} ss_fit_start;

/* A DATA start from the record's row i0: the series w1 w2 wr twist Mshaft
 * rtwist Mcoupling where the record has them, NaN the others. */
void ss_fit_start_from_record(const struct ss_fit_record *rec, size_t i0, ss_fit_start *st);

/* How many simulations a response and its sensitivities cost. */
typedef struct ss_fit_cost {
  long sims;  /* transients integrated */
  long steps; /* their integrator steps */
} ss_fit_cost;

/* The model's response to a record: the series simulated at parameters p
 * from `start` over the record's times t[i0 .. i1-1], resampled onto them
 * through the integrator's dense output, yhat[(i - i0)*nser + j]; and, when
 * S is not NULL, their sensitivities to the np parameters par[] at p,
 * S[((i - i0)*nser + j)*np + k] = d yhat_ij / d par_k.  h_rel is the
 * method's step where it has one (0: its default).  Returns SS_OK, or the
 * simulator's error (SS_ESOLVER, SS_ECHATTER, ...) when a run fails.
 *
 * This is the seam a sensitivity method plugs into: the fit and its tests
 * take any function of this type: ss_fit_sens_var from the variational
 * equations through the stick events (their saltation matrices), the
 * default, and ss_fit_sens_fd, central finite differences of whole runs;
 * tests/analysis/test_fit_history.c runs every method in its table. */
typedef int (*ss_fit_sens_fn)(const ss_params *p, const ss_fit_start *start,
                              const ss_fit_record *rec, size_t i0, size_t i1, int np,
                              const ss_param_info *const *par, double h_rel, double *yhat,
                              double *S, ss_fit_cost *cost, ss_error *err);

/* Central finite differences: parameter k stepped by +-h_rel times its
 * scale (|value|, or 1 at 0), a whole run each way (2 np runs besides the
 * response's own).  The default step SS_FIT_FD_STEP: the paper case's d w1 /
 * d M0 over 0.3 s of stick-slip agrees to 3e-4 of its RMS between steps of
 * 1e-6, 3e-6 and 1e-5, and differs by 8% at 1e-4 (the difference's own
 * truncation error: the events move with the parameter); the fit checks it
 * against twice the step at the solution. */
#define SS_FIT_FD_STEP 1e-5
int ss_fit_sens_fd(const ss_params *p, const ss_fit_start *start, const ss_fit_record *rec,
                   size_t i0, size_t i1, int np, const ss_param_info *const *par, double h_rel,
                   double *yhat, double *S, ss_fit_cost *cost, ss_error *err);

/* The forward sensitivities of the variational equations (sim.h,
 * ss_integrator_set_param_sens): one run per response and sensitivities,
 * on CVODE's BDF (the integrator the variational equations ride on, the
 * response too, so that residuals and Jacobian are of one run), the
 * columns carried through every stick event by the saltation matrices; a
 * series' sensitivity from the state's and its own derivatives (its own by
 * central differences at fixed state, the start's d y0 / d p likewise).
 * Parameters the equations give no derivative in (ss_rhs_par_known: v, r,
 * u, the initial rates ...) and series that read the energy integrals take
 * ss_fit_sens_fd's differences of runs (h_rel then their step).  The drive
 * without a controller (SS_EINVAL otherwise). */
int ss_fit_sens_var(const ss_params *p, const ss_fit_start *start, const ss_fit_record *rec,
                    size_t i0, size_t i1, int np, const ss_param_info *const *par, double h_rel,
                    double *yhat, double *S, ss_fit_cost *cost, ss_error *err);

typedef struct ss_fit_hist_opts {
  int np;                                    /* parameters fitted, 1 .. SS_FIT_PARAMS_MAX */
  const ss_param_info *par[SS_FIT_PARAMS_MAX];
  double t_from, t_to;  /* the window of measurement times (-INFINITY, INFINITY: all) */
  int max_iter;         /* trust-region iterations (50) */
  ss_fit_sens_fn sens;  /* NULL: ss_fit_sens_var */
  double h_rel;         /* the sensitivities' step (0: the method's default) */
  const volatile sig_atomic_t *stop; /* polled between simulations (may be NULL) */
  int grow_stages;      /* > 0: the window grows in this many stages before the whole
                           one, from its first 2^-k (k = grow_stages, ..., 1), each
                           stage from the last one's values: a transient's phase
                           drifts over a long record, and a start that is a few
                           percent off falls into another minimum (0: the whole
                           window at once) */
} ss_fit_hist_opts;

void ss_fit_hist_opts_default(ss_fit_hist_opts *o);

typedef struct ss_fit_hist_result {
  ss_fit_result fit;    /* values, errors, correlations, condition, flags
                           (rms: of the weighted residuals; no downstream) */
  size_t i0, i1;        /* the record's rows fitted */
  int nser;
  double scale[SS_FIT_SERIES_MAX];     /* each series' weight scale (its sigma's RMS
                                          when sigma was given) */
  double rms_series[SS_FIT_SERIES_MAX]; /* RMS of each series' residual, its unit */
  double *yhat;         /* the fitted series at the rows fitted, as yhat above; owned */
  double *yhat0;        /* the same at the start values; owned */
  double sens_check;    /* the sensitivities at the solution against those of twice
                           the step (ss_fit_sens_var's: against ss_fit_sens_fd's at
                           the default step): the largest over the parameters of the
                           weighted column's RMS difference relative to its RMS */
  ss_fit_cost cost;     /* the whole fit's simulations (every stage's) */
  int stages;           /* windows fitted (1 without grow_stages) */
  double wall;          /* s */
} ss_fit_hist_result;

/* Fits o->par of p to the record by least squares (GSL's multifit_nlinear,
 * trust region, Levenberg-Marquardt) from p's values, each parameter kept
 * inside its range (a positive one through its logarithm, the others
 * linearly); *fitted receives p with the fitted values.  SS_EINVAL for bad
 * input (times not increasing, a non-finite value, fewer rows than
 * parameters, a parameter that is not a number of the table), SS_ESOLVER
 * when the start itself does not simulate, SS_EINTR when stopped.  Free r
 * with ss_fit_hist_free after any call. */
int ss_fit_history(const ss_params *p, const ss_fit_start *start, const ss_fit_record *rec,
                   const ss_fit_hist_opts *o, ss_params *fitted, ss_fit_hist_result *r,
                   ss_error *err);
void ss_fit_hist_free(ss_fit_hist_result *r);


/* ---- A drive description fitted to a measured time history ------------------
 *
 * Parameters by their names in the description (ss_drive_set: "axle.c",
 * "left.load", an alias such as "M0"), series as quantities of its state
 * (orbit.h's ss_quantity: an inertia's rate, a link's twist or torque, a
 * contact's slip, adhesion or torque, a motor's torque), measured at t[0 ..
 * n-1] (y[i nser + j]).  Every trial simulates from the description's
 * rolling state at t[0] (the record starts where the drive rolled) and
 * resamples onto the times through the dense output; residuals weighted by
 * each series' standard deviation over the record; least squares as
 * ss_fit_history's (a positive parameter through its logarithm); the
 * Jacobian from the variational sensitivities (ss_sys_fit_sens below) or,
 * with sens_fd, by central differences of whole runs (step h_rel in the
 * unknowns, 1e-4 by default). */
#include "stickslip/drive.h"
#include "stickslip/orbit.h"
typedef struct ss_sys_fit_spec {
  const ss_drive *d;            /* the description at the start values */
  int friction;                 /* SS_FRICTION_* and eps, as ss_system_build */
  double eps;
  const ss_params *ctl;         /* the controllers' settings (ss_system_build_ctl; may be NULL) */
  const ss_params *p;           /* the solver's settings */
  int np;
  const char *par[SS_FIT_PARAMS_MAX];
  size_t n;
  const double *t;
  int nser;
  ss_quantity q[SS_FIT_SERIES_MAX];
  const double *y;
  double h_rel;                 /* the differences' step (0: 1e-4) */
  int sens_fd;                  /* 1: every column by central differences of whole runs;
                                   0: the variational sensitivities (below) */
  int max_iter;                 /* 0: 50 */
  const volatile sig_atomic_t *stop;
} ss_sys_fit_spec;

typedef struct ss_sys_fit_result {
  int np;
  double start[SS_FIT_PARAMS_MAX], value[SS_FIT_PARAMS_MAX], se[SS_FIT_PARAMS_MAX];
  double corr[SS_FIT_PARAMS_MAX * SS_FIT_PARAMS_MAX];
  size_t n;
  int dof;
  double s_resid;               /* sqrt(chi^2 / dof) of the weighted residuals */
  double scale[SS_FIT_SERIES_MAX], rms_series[SS_FIT_SERIES_MAX];
  int iterations;
  unsigned flags;               /* SS_FIT_NOT_CONVERGED, SS_FIT_CORRELATED */
  ss_fit_cost cost;
  double *yhat, *yhat0;         /* fitted and start responses, n nser; owned */
} ss_sys_fit_result;

/* SS_EINVAL for bad input (a name the description has not, too few rows,
 * times not increasing), SS_ESOLVER when the start does not simulate,
 * SS_EINTR when stopped; *fitted (may be NULL) the description with the
 * fitted values.  Free r with ss_sys_fit_result_free after any call. */
int ss_sys_fit_history(const ss_sys_fit_spec *sp, ss_drive *fitted, ss_sys_fit_result *r,
                       ss_error *err);
void ss_sys_fit_result_free(ss_sys_fit_result *r);
/* The response (yhat, n nser) at the description's own values and its
 * sensitivities S (n nser x np, d yhat / d par_k in the parameters' units):
 * sens var the variational ones (ss_integrator_set_param_sens through every
 * stick event with its saltation matrix, on the transients' integrator: the
 * run the response is) for the parameters the equations have a derivative
 * in (ss_system_par_of: links' k and c, motors' M0 and Km, contacts' loads
 * and law parameters; an alias's targets summed), each series' own
 * derivative at fixed state by central differences; the other parameters,
 * and every one with sens fd, by central differences of whole runs
 * (relative step h_rel, 1e-4 by default).  What the fit's Jacobian is. */
int ss_sys_fit_sens(const ss_sys_fit_spec *sp, double *yhat, double *S, ss_fit_cost *cost,
                    ss_error *err);

/* ---- The drive fitted to a measured limit cycle -------------------------------------
 *
 * For a stick-slip record: the period, the extremes of w1 and the stick
 * fractions of both wheels of the measured oscillation against those of the
 * computed limit cycle (ss_orbit_find, then Newton shooting from the last
 * cycle for every parameter vector tried), which do not depend on the
 * unknown start state.  The features' sensitivities are the periodic
 * orbit's own (the default): the section state's d x* / d p from the
 * implicit function theorem on the shooting system x* = P(x*, p), the
 * Poincare map's derivatives in the state and in p from one variational
 * pass through the events (ss_integrator_fundamental, ss_integrator_param_sens:
 * the saltation matrices), then one pass from x* carrying it: the period's
 * derivative from the last return's time, the extremes' from d w1 / d p at
 * their times (the envelope theorem), the stick fractions' from the stuck
 * bands' crossing times.  Parameters without an analytic derivative (v r u
 * ...) and, without stuck bands, the stick fractions take central
 * differences of converged cycles, as every column does with sens fd. */
enum { SS_FIT_CYC_PERIOD = 0, SS_FIT_CYC_W1MAX, SS_FIT_CYC_W1MIN, SS_FIT_CYC_STICK1,
       SS_FIT_CYC_STICK2, SS_FIT_CYC_N };

/* The features' names as the command takes them: period w1max w1min stick1
 * stick2; their units s, rad/s, rad/s, -, -. */
const char *ss_fit_cycle_feature(int k, const char **unit);

/* How many standard deviations of a settled cycle the record's first
 * cycle may differ from its later ones before the fit warns (a false alarm
 * once in about 16000 records of a periodic oscillation with Gaussian
 * noise). */
#define SS_FIT_CYC_UNSETTLED 4.0

typedef struct ss_fit_cycle_data {
  int have[SS_FIT_CYC_N];     /* 1 where the feature is fitted */
  double value[SS_FIT_CYC_N];
  double sigma[SS_FIT_CYC_N]; /* its standard error (> 0) */
  int ncycles;                /* cycles measured (0: given directly) */
  double noise[2];            /* rad/s, the noise estimated on w1, w2 (NaN: none) */
  double stuck_band[2];       /* rad/s, |w - v/r| below this counts as stuck; the
                                 cycle's stick fractions are then taken the same way
                                 (a creep after break-away within the band counts);
                                 0: the cycle's own stuck phases */
  double t_cross, level;      /* s, rad/s: the record's first upward crossing of w1
                                 through the middle of its range, and that middle
                                 (where plot fit lays the computed cycle over the
                                 record; 0 when given directly) */
  /* Whether the record settles: the first cycle's period and w1 maximum
   * against the mean of the later half of the cycles, in standard
   * deviations of one of those later cycles (floored at the sampling's
   * resolution and the noise).  unsettled_z above SS_FIT_CYC_UNSETTLED means
   * the record holds a transient or is not periodic: feature
   * unsettled_k's first value unsettled_first against unsettled_late.
   * Measured from 6 cycles; 0 below. */
  double unsettled_z, unsettled_first, unsettled_late;
  int unsettled_k;
} ss_fit_cycle_data;

/* The features of a measured oscillation: w1 (and w2, may be NULL) at the
 * times t[0..n-1] (increasing).  Upward crossings of w1 through the middle
 * of its range (interpolated) split it into cycles; the period is the mean
 * of their lengths, w1's extremes the means of the cycles' extremes (each
 * read off a least-squares parabola through 11 samples about it, not the
 * noise-biased extreme sample), a wheel's stick fraction the mean share of
 * each cycle it spends within its stuck band of the rolling rate w_roll (4
 * noise deviations, the noise estimated from the second differences,
 * robustly: 1.4826 MAD / sqrt 6); each feature's standard error its scatter
 * over the cycles / sqrt(cycles), with what does not average out added: an
 * extreme's the noise and half a sample's step at it, a stick fraction's
 * two samples per cycle (where the band's edges fall).
 * SS_ENOTFOUND with fewer than 3 whole cycles. */
int ss_fit_cycle_measure(const double *t, const double *w1, const double *w2, size_t n,
                         double w_roll, ss_fit_cycle_data *d, ss_error *err);

typedef struct ss_fit_cycle_result {
  ss_fit_result fit;
  double model0[SS_FIT_CYC_N], model[SS_FIT_CYC_N]; /* the cycle at the start, fitted */
  long orbits;        /* limit cycles computed (Newton shootings or searches) */
  long passes;        /* variational passes of the orbit's own sensitivities */
  int sens_fd;        /* 1: the sensitivities were differences of cycles */
  double sens_check;  /* as the history's: the orbit's own against differences at the
                         step, differences against twice it */
  double h_rel;       /* the step used */
  double wall;        /* s */
  ss_sim_state x0_start, x0; /* the cycles' section states at the start and fitted */
} ss_fit_cycle_result;

/* Default relative step of the cycle's central differences: the paper
 * case's period moves by 2e-3 of itself for 1e-4 of M0, and shooting
 * converges its cycle to about 1e-7 of the period. */
#define SS_FIT_CYCLE_STEP 1e-4

/* Fits o->par (np, par, max_iter, h_rel, stop; sens: ss_fit_sens_fd takes
 * differences of cycles, anything else the orbit's own; the window unused)
 * of p to the features d has.  SS_EINVAL for more parameters than features,
 * SS_ENOTFOUND when the start has no limit cycle. */
int ss_fit_cycle(const ss_params *p, const ss_fit_cycle_data *d, const ss_fit_hist_opts *o,
                 ss_params *fitted, ss_fit_cycle_result *r, ss_error *err);

/* The limit cycle of p through the section state x0 (period T) at the
 * times t[0..n-1], w1 (and w2, may be NULL) into w1[], w2[]: one period
 * simulated (as the stick fractions are, 4000 samples) and repeated, its
 * phase such that w1 crosses `level` upward at t_align (the record's
 * t_cross: the measured cycle and the computed one laid over each other).
 * SS_ENOTFOUND when w1 does not cross the level on the cycle. */
int ss_fit_cycle_trace(const ss_params *p, const ss_sim_state *x0, double T, double level,
                       double t_align, const double *t, size_t n, double *w1, double *w2,
                       ss_error *err);

#endif
