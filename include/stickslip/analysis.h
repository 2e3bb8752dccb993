/* stickslip analysis layer: the tangent construction on the friction
 * characteristic (paper eqs 1-9), the steady rolling states of the drive and
 * their linear stability, limit cycles of transients, parameter sweeps and
 * stability maps (threaded), and a rainflow / Miner fatigue estimate of the
 * axle torque.
 *
 * Units are SI throughout (N, m, s, rad, Nm, Hz).  Nothing here prints: every
 * function returns an SS_* status and fills an ss_error; result structs are
 * plain data, complete enough for a command layer to print tables, CSV or
 * JSON without recomputing anything.  No global mutable state: every function
 * is safe to call from several threads at once on different outputs. */
#ifndef STICKSLIP_ANALYSIS_H
#define STICKSLIP_ANALYSIS_H

#include <signal.h>
#include <stddef.h>

#include "stickslip/model.h"
#include "stickslip/sim.h"

/* ---- Options shared by the characteristic and the equilibria ------------- */

/* Search settings.  ss_analysis_opts_default fills the defaults shown. */
typedef struct ss_analysis_opts {
  double s_max;   /* m/s, upper end of the slip range searched (10); the
                     equilibria widen it to where every root lies */
  double x_min;   /* m/s, smallest s - b on the log grid (1e-16; the steep rise
                     of (s-b)^alpha just above b is resolved down to here) */
  int n_grid;     /* points of the log grid in s - b from x_min to s_max (4000) */
  double xtol;    /* relative tolerance on the slip of a root, extremum or
                     inflection (1e-13) */
  int max_iter;   /* iteration limit of each GSL root / minimum search (200) */
  double ftol;    /* a minimum of |residual| below ftol * r Q tau0 counts as a
                     tangency (double root) (1e-9) */
} ss_analysis_opts;

void ss_analysis_opts_default(ss_analysis_opts *o);

/* ---- 1. Characteristic: the tangent construction (paper eqs 1-9) ---------- */

/* Variants of the construction. */
enum {
  SS_CHAR_EXACT = 0, /* every quantity at full precision */
  SS_CHAR_PAPER = 1  /* the paper's rounding, which reproduces eqs 1-9 */
};

/* The construction on the curve M_t(w) = r Q tau_pos(r w - v) of wheel rate
 * w (rad/s), paper Fig. 2bis:
 *   M   the maximum (adhesion limit): dtau/ds = 0;
 *   I   the inflection point of the descending branch: d2tau/ds2 = 0, s > s_M;
 *   the tangent at I:  m(w) = slope * w + intercept;
 *   R   the tangent's point on the vertical w = v/r, ordinate m_R;
 *   k_0 = (m_R - m_M) / (w_R - w_M), slope of the line RM (eq 4);
 *   M_0 = 2 m_R / u, K_m = 2 k_0 / u^2 (eqs 8, 9): the limiting motor line.
 * M and I are found with gsl_root_fsolver_brent on the closed-form dtau/ds and
 * d2tau/ds2 of the model (ss_tau_pos), bracketed on the log grid of the
 * options.
 *
 * SS_CHAR_PAPER, the rounding that reproduces every number the paper prints
 * except m_I (worked out by recomputing the chain; the reasons for each
 * difference are in the report layer's src/report/report_paperdata.c):
 *   1. the abscissas of M and I are rounded to 0.01 rad/s (3.24, 3.31);
 *   2. the ordinate of M is the exact maximum rounded to 1 Nm (25231), not the
 *      curve at the rounded abscissa (that would be 25210);
 *   3. the tangent is taken at the EXACT inflection (at w = 3.31 its slope
 *      would be -49441, not -49483), and its slope and intercept are rounded
 *      to 1 Nms/rad and 1 Nm: -49483, 186223 (printed 188223: a typo, since
 *      -49483*3.2 + 188223 = 29877 but the paper then uses 27877);
 *   4. m_R = slope * v/r + intercept with the rounded coefficients, rounded
 *      to 1 Nm: -49483*3.2 + 186223 = 27877.4 -> 27877 (exact: 27878.18);
 *   5. k_0 = (m_R - m_M)/(v/r - w_M) with the rounded m_R, m_M and w_M:
 *      (27877 - 25231)/(3.2 - 3.24) = -66150 exactly (exact: -73792: the
 *      interval 3.2 .. 3.2359 is 0.0359 rad/s, not 0.04);
 *   6. M_0 = 2 m_R/u = 15275.07, K_m = 2 k_0/u^2 = -9930.57 (not rounded
 *      further; the paper prints ~15275 and ~-9931).
 *   The ordinate of I in this variant is M_t(3.31) = 22435.0; the paper
 *   prints 22433 (2 Nm lower, not reproduced by any rounding tried; it enters
 *   nothing else).  The exact ordinate at the true inflection is 22221.8.
 * For other parameters the same rules are applied. */
typedef struct ss_characteristic {
  int variant;          /* SS_CHAR_* */
  double rQ;            /* Nm, r Q: torque per unit friction coefficient */
  double w_roll;        /* rad/s, v/r: zero slip */
  double s_M, w_M, m_M; /* maximum: slip m/s, wheel rate rad/s, torque Nm */
  double tau_M;         /* friction coefficient at M */
  double s_I, w_I, m_I; /* inflection: slip m/s, wheel rate rad/s, torque Nm */
  double tau_I;
  double slope;         /* Nms/rad, dM_t/dw at I (the tangent's slope) */
  double intercept;     /* Nm, the tangent's value at w = 0 */
  double w_R, m_R;      /* rad/s (= v/r), Nm: the tangent at w = v/r */
  double k0;            /* Nms/rad, slope of RM (eq 4) */
  double M0;            /* Nm, 2 m_R / u (eq 8) */
  double Km;            /* Nms/rad, 2 k_0 / u^2 (eq 9) */
  /* checks, exact variant's points: residuals of the defining equations */
  double d1_at_M;       /* dtau/ds at s_M (1/(m/s)), ~0 */
  double d2_at_I;       /* d2tau/ds2 at s_I (1/(m/s)^2), ~0 */
  int iter_M, iter_I;   /* Brent iterations */
} ss_characteristic;

/* Computes the construction.  opt may be NULL (defaults).  Returns
 * SS_ENOTFOUND with a message when the curve has no maximum in (b, s_max]
 * (e.g. c = 0 or a = 0: tau never decreases), no inflection beyond it, or
 * when the construction degenerates (w_M rounds to v/r in the paper variant,
 * or M lies at v/r); SS_EINVAL for invalid parameters; SS_ESOLVER if GSL does
 * not converge. */
int ss_characteristic_compute(const ss_params *p, int variant,
                              const ss_analysis_opts *opt,
                              ss_characteristic *out, ss_error *err);

/* What the paper printed, whether it applies to the parameters and why each
 * printed number differs from the construction are data of the report layer
 * (stickslip/report.h), not of the analysis. */

/* Sets p->M0 and p->Km to the limiting motor line RM of c (eqs 8, 9), through
 * the parameter table's validation.  p is unchanged on failure. */
int ss_params_set_motor_line(ss_params *p, const ss_characteristic *c, ss_error *err);

/* ---- 2. Equilibria and their stability ------------------------------------- */

/* Kind of a steady rolling state (both wheels at the same slip s). */
enum {
  SS_EQ_FORWARD = 1,  /* both wheels sliding forward, s > 0 */
  SS_EQ_BACKWARD = 2, /* both sliding backward, s < 0 (odd law) */
  SS_EQ_STUCK = 3     /* pure rolling, s = 0, torques inside the static bound */
};

/* Branch of the characteristic the state lies on (for backward states, of
 * |s| on the mirrored curve). */
enum {
  SS_BRANCH_NONE = 0,       /* stuck */
  SS_BRANCH_FLAT = 1,       /* 0 < |s| < b, where tau = tau0 */
  SS_BRANCH_ASCENDING = 2,  /* dMt/dw > 0: below the maximum M */
  SS_BRANCH_DESCENDING = 3  /* dMt/dw < 0: beyond M */
};

#define SS_EQ_NDOF 5 /* twist th2-th1, twist thr-u th2, z1, z2, zr */
#define SS_EQ_MAX 12

/* One eigenvalue of the linearised drive with its mode. */
typedef struct ss_eigen {
  double re, im;      /* 1/s */
  double freq;        /* Hz, |im| / (2 pi) */
  double zeta;        /* damping ratio -re/|lambda| (0 for a zero eigenvalue) */
  /* eigenvector, normalised to unit length with its largest component real
   * and positive; order (th2-th1, thr-u th2, z1, z2, zr) */
  double vec_re[SS_EQ_NDOF], vec_im[SS_EQ_NDOF];
} ss_eigen;

typedef struct ss_equilibrium {
  int kind;          /* SS_EQ_* */
  int branch;        /* SS_BRANCH_* */
  int tangent;       /* 1: a double root (line tangent to the curve) */
  double s;          /* m/s, slip of both wheels */
  double w;          /* rad/s, wheel rate v/r + s/r */
  double wr;         /* rad/s, rotor rate u w */
  double Mt;         /* Nm, friction torque per wheel */
  double Mm;         /* Nm, motor torque M0 + Km u s/r */
  double residual;   /* Nm, (u/2) Mm - Mt at the root (0 for stuck) */
  double dMt_dw;     /* Nms/rad, slope of the characteristic (0 stuck/flat) */
  double dline_dw;   /* Nms/rad, slope of the motor line (u^2/2) Km */
  double twist;      /* rad, th2 - th1 = Mt/k1 (stuck: (u/2) M0 / k1) */
  double rtwist;     /* rad, thr - u th2 = Mm/kr */
  double Mshaft;     /* Nm, k1 (th2 - th1) */
  /* linear stability.  Sliding states: the 5 eigenvalues of the linearised
   * drive in relative coordinates (rigid-body mode removed), sorted by real
   * part descending, then imaginary part descending.  Stuck state: the 2
   * eigenvalues of the rotor on the twist of the motor shaft with both
   * wheels held (neig = 2); it persists while the torques stay inside the
   * static bound (margin below). */
  int neig;
  ss_eigen eig[SS_EQ_NDOF];
  double max_re;     /* 1/s, largest real part */
  int stable;        /* 1 when max_re < 0 (and, stuck, margin > 0) */
  double bound_margin; /* Nm, stuck only: r Q tau0 - (u/2)|M0| (NaN otherwise) */
} ss_equilibrium;

typedef struct ss_equilibria {
  int n;                       /* number found (0 .. SS_EQ_MAX) */
  ss_equilibrium eq[SS_EQ_MAX]; /* backward (most negative slip first), stuck,
                                   forward (smallest slip first) */
  int n_stable;
  double grid_s_max;           /* m/s, the slip range searched: |s| <= this */
  int complete;                /* 1 when that range holds every root (the law's
                                  range and the motor line bound it); 0 when
                                  roots beyond it cannot be excluded */
} ss_equilibria;

/* Every steady rolling state: roots of (u/2)(M0 + Km u s/r) = r Q tau(s) on
 * the forward branch (0 < s <= S), on the backward branch with the odd
 * law (-S <= s < 0), where S = max(s_max, the largest slip at which the motor
 * line stays inside the law's range [r Q tau0, r Q max tau]; with Km = 0, where
 * the slip term still reaches the line): every root when that bound is finite
 * (complete = 1), else |s| <= s_max only (complete = 0), and the stuck state at s = 0 when (u/2)|M0| <=
 * r Q tau0.  Sign changes on the log grid are refined with Brent; grid
 * points where |residual| has a local minimum without a sign change are
 * refined with gsl_min_fminimizer_brent and give two roots when the minimum
 * crosses zero, or one tangent root when it touches it (ftol).  For each,
 * the eigenvalues via gsl_eigen_nonsymmv.  The law is that of p->friction:
 * exact (set-valued at zero slip, with the stuck state), or regularised
 * (tanh(s/eps) tau_pos: no stuck state, and the state near zero slip that
 * replaces it lies on the tanh rise, branch ASCENDING). */
int ss_equilibria_find(const ss_params *p, const ss_analysis_opts *opt,
                       ss_equilibria *out, ss_error *err);

/* The friction law sampled for a figure on the slip range [slo, shi] (m/s):
 * 3000 uniform samples plus 400 on each side refined geometrically towards
 * the flat zone's edges (where the law rises steeply), in ascending slip.
 * x is the slip s and y tau(s); when as_torque, x the wheel rate (s + v)/r
 * (rad/s) and y the friction torque r Q tau(s) (Nm).  For a law with a stuck
 * mode and slo < 0 < shi the set-valued part at s = 0 is the vertical
 * segment (0, -tau0), (0, +tau0) in place of s = 0 itself.  x and y have
 * room for cap (>= 8) points; returns the count, 0 when out of memory. */
size_t ss_law_curve(const ss_params *p, double slo, double shi, int as_torque, double *x,
                    double *y, size_t cap);

/* The motor line reduced to a wheel at the slip s (m/s) of both wheels:
 * (u/2)(M0 + Km u s/r) in Nm, the torque the motor gives each wheel; a
 * steady sliding state is where it meets r Q tau(s). */
double ss_motor_line(const ss_params *p, double s);

/* The same line against the wheel rate w (rad/s, s = r w - v):
 * *slope (Nms/rad) w + *intercept (Nm). */
void ss_motor_line_wheel(const ss_params *p, double *slope, double *intercept);

/* The state of a steady rolling of kind SS_EQ_* at slip s (m/s; ignored for
 * SS_EQ_STUCK, which rolls without slip): both wheels at slip s, the axle
 * twisted by Mt/k1 and the motor shaft by Mm/kr, th1 = 0 (the rigid-body
 * angle is free).  Fills y[SS_NY] and the wheel modes mode[2]; returns the
 * friction torque Mt of a wheel (Nm).  ss_rhs is zero there but for the
 * angles' rates. */
double ss_equilibrium_state(const ss_params *p, int kind, double s, double y[SS_NY],
                            signed char mode[2]);

/* The 5x5 linearisation of the drive around a sliding state of slip s on
 * both wheels (mode SS_FORWARD for s > 0, SS_BACKWARD for s < 0), in the
 * coordinates (th2-th1, thr-u th2, z1, z2, zr), built from ss_jac, row-major. */
void ss_linearise(const ss_params *p, double s, double A[SS_EQ_NDOF * SS_EQ_NDOF]);

/* Eigenvalues (and vectors) of a real n x n row-major matrix (n <= 5) with
 * gsl_eigen_nonsymmv, sorted as above.  Returns SS_ESOLVER on failure. */
int ss_eigen_solve(const double *A, int n, ss_eigen *out, ss_error *err);

/* The tracked equilibrium of a parameter study (see ss_stability_sigma). */
enum {
  SS_TRACK_LARGEST_SLIP = 0, /* the sliding state of largest |s| (default) */
  SS_TRACK_LEAST_STABLE = 1, /* the largest max_re over all states */
  SS_TRACK_MOST_STABLE = 2   /* the smallest max_re over all states */
};

/* Index into e->eq of the tracked state, -1 when there is none. */
int ss_equilibria_track(const ss_equilibria *e, int track);

/* ---- 3. Limit cycle --------------------------------------------------------- */

/* Poincare sections. */
enum {
  SS_SECTION_AUTO = 0,  /* stick events of wheel 1 if there are enough, else w1 */
  SS_SECTION_STICK = 1, /* stick-entry events of wheel 1 (exact times from the log) */
  SS_SECTION_W1 = 2     /* upward crossings of w1 through `level`, interpolated */
};

typedef struct ss_cycle_opts {
  int section;      /* SS_SECTION_* (AUTO) */
  double level;     /* rad/s, level of SS_SECTION_W1; NaN = mean of w1 over the
                       analysed window (NaN) */
  double t_settle;  /* s, crossings before this time are ignored (0) */
  double tol_period;/* relative agreement of the last two periods (1e-3) */
  double tol_amp;   /* agreement of the last two cycles' w1 range, relative to
                       that range (1e-2) */
  int max_multiplicity; /* try cycles of 1 .. this many section crossings
                           (period doubling) (4) */
  double amp_min;   /* rad/s: when w1 varies by less than this after t_settle
                       the run is at a steady state, not on a cycle (1e-6) */
  const ss_series_info *shaft; /* the series whose range on the cycle fills
                                  Mshaft_* (the axle torque, "Mshaft");
                                  NULL: they stay 0 */
} ss_cycle_opts;

void ss_cycle_opts_default(ss_cycle_opts *o);

/* Min and max of one registry series on the last cycle (on the output grid). */
typedef struct ss_series_range {
  const ss_series_info *si;
  double min, max, mean; /* in si->unit; mean is the time average */
} ss_series_range;

typedef struct ss_cycle {
  int found;          /* 1 when at least one full cycle was seen */
  int converged;      /* 1 when the last two cycles agree within the tolerances */
  int section;        /* the section used (SS_SECTION_STICK or SS_SECTION_W1) */
  double level;       /* rad/s, the w1 level used (NaN for stick events) */
  int multiplicity;   /* section crossings per cycle (1, or 2.. for period-k) */
  int n_crossings;    /* section crossings after t_settle */
  double t_start, t_end;  /* s, the last cycle */
  double period;      /* s */
  double freq;        /* Hz */
  double period_prev; /* s, the cycle before (NaN if none) */
  double dperiod;     /* relative difference |T - T_prev| / T */
  double amp_w1, amp_w1_prev; /* rad/s, max - min of w1 on the last two cycles */
  double damp;        /* |amp - amp_prev| / amp */
  double stick_frac[2]; /* fraction of the last cycle each wheel is stuck */
  double Mshaft_peak; /* Nm, largest |Mshaft| on the last cycle */
  double Mshaft_min, Mshaft_max, Mshaft_range; /* Nm */
  size_t nseries;     /* = ss_series_count() */
  ss_series_range *series; /* nseries entries in registry order; owned */
} ss_cycle;

/* Analyses a run.  opt may be NULL.  Returns SS_OK when at least one full
 * cycle was seen (found = 1; look at `converged`), SS_ENOTFOUND with found =
 * 0 and a message when there are fewer than two section crossings after
 * t_settle or w1 varies by less than amp_min (a steady state), SS_EINVAL /
 * SS_ENOMEM otherwise.  *out is always left in a state
 * that ss_cycle_free accepts; call it after every call.  Min and max are
 * those of the output grid points inside the cycle (resolution dt). */
int ss_cycle_analyse(const ss_run *run, const ss_cycle_opts *opt, ss_cycle *out,
                     ss_error *err);
void ss_cycle_free(ss_cycle *c);

/* The stick phases of wheel w (0 or 1) of a run inside [t0, t1], in time
 * order, from the wheel's mode at the start and the event log (exact times):
 * calls fn(a, b, ctx) for each phase [a, b] clipped to the window and of
 * positive length (a phase still open at the end ends where the run does).
 * Returns how many; 0 for a friction law without a stuck mode. */
typedef void (*ss_span_fn)(double a, double b, void *ctx);
size_t ss_run_stick_spans(const ss_run *run, int w, double t0, double t1, ss_span_fn fn,
                          void *ctx);

/* Runs the transient of p for t_chunk seconds, then keeps integrating in
 * chunks of t_chunk from the last state (the continuation starts at t = 0
 * from the previous end state: angles and rates copied into p's initial
 * state, the energy integrals restart at zero) until the cycle has converged or t_max seconds have been simulated
 * in total.  *run_out (may be NULL) receives the last chunk; its times start
 * at 0 and *t_offset (may be NULL) receives the time of its start.  Returns
 * SS_OK when converged, SS_ENOTFOUND when not converged by t_max (out still
 * filled), SS_EINTR when stopped, or the simulator's error. */
int ss_cycle_run_until(const ss_params *p, double t_chunk, double t_max,
                       const ss_cycle_opts *opt, const volatile sig_atomic_t *stop,
                       ss_cycle *out, ss_run **run_out, double *t_offset,
                       ss_error *err);

/* ---- 3b. Periodic orbits by shooting (MODEL.md section 6) ----------------- */

/* What a search for a periodic orbit found. */
enum {
  SS_ORBIT_CYCLE = 0,    /* a periodic orbit (stable or not: see stability) */
  SS_ORBIT_STEADY = 1,   /* no cycle: the motion settles to a steady state */
  SS_ORBIT_IRREGULAR = 2 /* not periodic: the returns to the section do not converge */
};
enum { SS_STAB_STABLE = 0, SS_STAB_UNSTABLE = 1, SS_STAB_NONHYPERBOLIC = 2 };
/* Kinds of Floquet multipliers of the reduced monodromy matrix. */
enum {
  SS_MULT_FLOW = 0,   /* the trivial 1 along the orbit (autonomous system) */
  SS_MULT_LOCKED = 1, /* an exact zero: a stuck phase erases a wheel's rate */
  SS_MULT_FREE = 2    /* decides stability */
};

#define SS_ORBIT_NRED 5 /* reduced coordinates: th2-th1, thr-u th2, z1, z2, zr */

typedef struct ss_orbit_opts {
  int section;        /* SS_SEC_NONE: automatic (stick entry of the wheel that
                         sticks on the transient, else an upward crossing of
                         z1 through the middle of its range) */
  int wheel;          /* wheel of a given section (0) */
  double level;       /* rad/s, z level of an SS_SEC_LEVEL section (NaN: auto) */
  double t_transient; /* s, longest transient that gives the first guess; it
                         ends early at wheel 1's second stick entry (2) */
  double tol;         /* Newton: converged when every free coordinate's
                         residual is below tol times its scale (the
                         larger of the coordinate's value and its range on
                         the orbit, at least 1e-6 rad or 1e-4 rad/s) (1e-5; the
                         section map itself is reproducible to about 1e-6
                         at rtol 1e-8, because the creep after a break-away
                         amplifies the integrator's error) */
  int max_iter;       /* Newton iterations (15); the search also ends when the
                         residual has not halved in 5 iterations */
  int max_k;          /* try period-k orbits, k = 1 .. max_k (2) */
  double t_return_max;/* s, no return to the section within this is none (5) */
  double amp_min;     /* rad/s: w1 varying less than this is a steady state (1e-6) */
  double unit_tol;    /* |mu| within 1 +- unit_tol is on the unit circle (1e-6) */
  int lyap_returns;   /* returns used to judge an orbit that did not converge (20) */
} ss_orbit_opts;

void ss_orbit_opts_default(ss_orbit_opts *o);

/* Exact statistics of one registry series over one period: extremes located
 * on CVODE's dense output (roots of the time derivative within each step,
 * and the values at every event), the time average by Simpson's rule on
 * each step, and the turning points in time order for a rainflow count. */
typedef struct ss_orbit_series {
  const ss_series_info *si;
  double min, max, mean;
  double t_min, t_max;   /* s after the section */
  size_t nturn;
  double *turn_t, *turn_v; /* owned */
} ss_orbit_series;

typedef struct ss_orbit {
  int verdict;            /* SS_ORBIT_* */
  int converged;          /* Newton converged */
  int iterations;         /* Newton iterations used */
  double residual;        /* scaled residual of the last iteration */
  double tol;             /* the tolerance it was held to */
  ss_section section;
  int k;                  /* section returns per period */
  ss_sim_state x0;        /* the state on the section (t = 0) */
  double period, freq;    /* s, Hz */
  /* monodromy: fixed-time (6 x 6, saltation matrices included) and the
   * derivative of the section map, both row-major in th1 th2 thr z1 z2 zr */
  double monodromy[SS_NX * SS_NX];
  double poincare[SS_NX * SS_NX];
  double rigid;           /* multiplier of the rigid-body direction (1) */
  int nmult;              /* SS_ORBIT_NRED */
  double mult_re[SS_ORBIT_NRED], mult_im[SS_ORBIT_NRED], mult_abs[SS_ORBIT_NRED];
  int mult_kind[SS_ORBIT_NRED]; /* SS_MULT_*; sorted by modulus, descending */
  int n_locked;
  double mu_max;          /* largest modulus of the free multipliers */
  int stability;          /* SS_STAB_* */
  int grazing;            /* events with a vanishing transversal speed */
  size_t nev;
  ss_event *ev;           /* events of one period, times after the section; owned */
  double stick_frac[2];
  int nstick[2];          /* stick entries per period */
  size_t nseries;
  ss_orbit_series *series; /* registry order; owned */
  /* SS_ORBIT_IRREGULAR / STEADY from the returns of the transient */
  int nreturns;
  double spread;          /* largest scaled distance between successive returns */
  double lyapunov;        /* 1/s, largest Lyapunov exponent estimate (NaN if none) */
  double decay;           /* amplitude ratio per return of a decaying motion */
  double t_searched;      /* s, transient time spent on the search */
  ss_stats st;            /* integrator statistics of the whole search */
} ss_orbit;

/* Newton shooting from `guess` (a state on the section sec, which must be a
 * stick entry of sec->wheel or a crossing of its level) for an orbit of k
 * returns.  Every iteration integrates the variational equations through the
 * events; converged when the residual is below o->tol.  Unstable orbits
 * converge as well.  On SS_OK *out holds the orbit (verdict CYCLE, or STEADY
 * when it has no amplitude); SS_ENOTFOUND when Newton did not converge (out
 * holds the last iterate's numbers).  Free *out with ss_orbit_free always. */
int ss_orbit_shoot(const ss_params *p, const ss_sim_state *guess, const ss_section *sec, int k,
                   const ss_orbit_opts *o, const volatile sig_atomic_t *stop, ss_orbit *out,
                   ss_error *err);

/* The orbit the drive reaches from `start` (NULL: the parameters' initial
 * state): a short transient gives the section and the first guess, Newton
 * shooting the orbit.  verdict CYCLE: a periodic orbit (if it is unstable,
 * the transient does not stay on it); STEADY: the motion decays (decay, the
 * ratio per return) or has no amplitude; IRREGULAR: no periodic orbit of up
 * to max_k returns near the transient (spread, lyapunov).  Returns SS_OK for
 * every verdict; errors only for invalid input, the solver or SS_EINTR. */
int ss_orbit_find(const ss_params *p, const ss_sim_state *start, const ss_orbit_opts *o,
                  const volatile sig_atomic_t *stop, ss_orbit *out, ss_error *err);

void ss_orbit_free(ss_orbit *orb);

/* The orbit's series by name (NULL if unknown). */
const ss_orbit_series *ss_orbit_series_find(const ss_orbit *orb, const char *name);


/* The small cycle born at a Hopf point of the steady state: at lambda_H +
 * offset (offset < 0 and > 0 are both tried, the given sign first), the
 * equilibrium plus eps times the critical eigenvector (eps in rad/s of z1:
 * 1e-2, 3e-3, 3e-2 are tried) on the section z1 = z1 of the equilibrium,
 * then Newton shooting.  On SS_OK *out is the cycle (at the parameter value
 * *lambda) and *subcritical is 1 when it lies on the side where the steady
 * state is stable (the cycle is then unstable: a subcritical Hopf), 0 when on
 * the unstable side.  SS_ENOTFOUND when no small cycle was found. */
int ss_orbit_from_hopf(const ss_params *p, const ss_param_info *param, double lambda_H,
                       double offset, const volatile sig_atomic_t *stop, ss_orbit *out,
                       double *lambda, int *subcritical, ss_error *err);

/* ---- 3c. Branches of periodic orbits (continuation in one parameter) ------ */

/* Special points on a branch of cycles. */
enum {
  SS_CP_FOLD = 1,     /* the branch turns back in the parameter (a multiplier at +1) */
  SS_CP_STAB_REAL = 2,/* a real multiplier crosses the unit circle at +1 without a turn
                         (a branch point) */
  SS_CP_PD = 3,       /* a real multiplier crosses at -1: period doubling */
  SS_CP_NS = 4,       /* a complex pair crosses the unit circle: Neimark-Sacker (torus) */
  SS_CP_EVENTS = 5    /* the event sequence of one period changes (a stick phase
                         appears or vanishes: grazing or sliding) */
};

/* One point of a branch: the cycle at that parameter value. */
typedef struct ss_cycle_point {
  double lambda;              /* the parameter's value */
  double period;              /* s */
  double w1_min, w1_max;      /* rad/s */
  double Mshaft_min, Mshaft_max; /* Nm */
  double mu_max;              /* largest free multiplier's modulus */
  int stability;              /* SS_STAB_* */
  double mult_re[SS_ORBIT_NRED], mult_im[SS_ORBIT_NRED];
  int mult_kind[SS_ORBIT_NRED];
  int nstick[2];              /* stick entries of each wheel a period */
  int nevents;                /* events a period (arming restarts left out) */
  double stick_frac[2];
  ss_sim_state x0;            /* the state on the section */
} ss_cycle_point;

typedef struct ss_cycle_special {
  int kind;                   /* SS_CP_* */
  double lambda;              /* located value */
  double period;              /* s, there */
  double mu_re, mu_im;        /* the multiplier that crosses (FOLD, STAB_*, PD, NS) */
  size_t point;               /* it lies between the branch's points point-1 and point */
  char what[160];             /* one line: what changes */
} ss_cycle_special;

#define SS_BRANCH_MAX_SPECIAL 32

typedef struct ss_cycle_branch {
  const ss_param_info *param;
  ss_section section;
  size_t n;
  ss_cycle_point *pt;         /* owned; in the order of the branch */
  int nspecial;
  ss_cycle_special special[SS_BRANCH_MAX_SPECIAL];
  int reached;                /* 1 when the branch reached the end value */
  char end[640];              /* why it ended */
  ss_stats st;
} ss_cycle_branch;

typedef struct ss_cycle_branch_opts {
  double ds;       /* first step, as a fraction of |to - from| (0.02) */
  double ds_min;   /* smallest step before the branch counts as lost (1e-4) */
  double ds_max;   /* largest step (0.1) */
  int max_points;  /* (400) */
  double tol;      /* corrector tolerance, as in ss_orbit_opts.tol (1e-5) */
  int max_iter;    /* corrector iterations per point (6) */
  int dir;         /* first step's direction in the parameter: 0 towards `to`,
                      +1 up, -1 down (a branch from a subcritical Hopf point
                      first runs away from `to`) (0) */
} ss_cycle_branch_opts;

void ss_cycle_branch_opts_default(ss_cycle_branch_opts *o);

/* Follows the cycle `start` (a converged orbit of p) in the parameter
 * `param` towards the value `to` by pseudo-arclength continuation of the
 * section map (Newton on P(x, lambda) = x with the arclength condition; the
 * parameter derivative by a difference), with step control.  Each point
 * holds the orbit's period, amplitudes, multipliers and stability; the
 * special points (folds, where the branch turns back; a real multiplier at
 * +1 or -1; a complex pair on the unit circle; a change of the event
 * sequence) are located between points by the secant rule along the
 * arclength.  The branch ends at `to`, after max_points, or when the
 * corrector fails at the smallest step (end says why).  Free with
 * ss_cycle_branch_free. */
int ss_cycle_continue(const ss_params *p, const ss_param_info *param, double to,
                      const ss_orbit *start, const ss_cycle_branch_opts *o,
                      const volatile sig_atomic_t *stop, ss_cycle_branch *out, ss_error *err);
void ss_cycle_branch_free(ss_cycle_branch *b);

/* ---- 3d. The onset of stick-slip over a second parameter ------------------- */

/* For each of n2 values of p2 (from2 .. to2, evenly, both ends), with the
 * other parameters of p:
 *   the Hopf point of the steady state in p1: the lowest point in [from1,
 *     to1] where a forward-slip branch loses stability to a complex pair
 *     (ss_branch_steady);
 *   the branch of cycles born there (ss_orbit_from_hopf), continued away from
 *     the Hopf point (ss_cycle_continue) until it is back above the Hopf point
 *     by `margin` of |p1| (or lost, or max_points; on to `margin_max` when it
 *     has no stable cycle by then): its folds, Neimark-Sacker,
 *     period-doubling points and event changes, located on the branch;
 *   from them: the lowest p1 of a stable cycle of that branch (the located
 *     stability change that bounds the lowest stable part: Neimark-Sacker,
 *     period doubling, a fold or branch point; the Hopf point itself when the
 *     small cycle is stable, a supercritical Hopf point), the lowest fold of
 *     cycles, and the hysteresis band Hopf - stable onset (negative when the
 *     stable cycles begin above the Hopf point: no hysteresis there).
 * Each value is located on its own branch (to the continuation's location
 * tolerance), not read off a grid.  The rows run on `threads` threads (each
 * continuation uses a second thread for its parameter derivative). */
typedef struct ss_onset_opts {
  double from1, to1;  /* range of p1 searched for the Hopf point (NaN: 0.5 .. 2
                         times p1's value in p) */
  double margin;      /* the branch ends this fraction of |p1| above the Hopf
                         point (0.05) */
  double margin_max;  /* when it has no stable cycle by then, it is followed
                         on up to this fraction above the Hopf point (0.3) */
  ss_cycle_branch_opts branch; /* the continuation (defaults, ds_max 0.2) */
  int threads;        /* 0: the online cores */
  const volatile sig_atomic_t *stop;
} ss_onset_opts;

void ss_onset_opts_default(ss_onset_opts *o);

typedef struct ss_onset_point {
  double x2;          /* p2's value */
  int status;         /* SS_OK, or why the row has no result (msg) */
  char msg[512];
  double hopf;        /* p1 at the Hopf point (NaN: none in the range) */
  double hopf_freq;   /* Hz */
  int subcritical;    /* 1: the small cycle lies where the steady state is
                         stable (unstable cycle, hysteresis possible); 0: supercritical */
  double stable_min;  /* lowest p1 of a stable cycle on the branch (NaN: none) */
  int stable_kind;    /* what bounds it: SS_CP_* or 0 for the Hopf point itself */
  double stable_period; /* s, the cycle there */
  int stable_sticks[2]; /* stick entries a period of each wheel there */
  double stick_min;   /* lowest p1 of a stable cycle with a stick phase (NaN:
                         none on the branch; above stable_min when the stable
                         small cycle of a supercritical Hopf point slides) */
  double fold;        /* lowest fold of cycles (NaN: none) */
  double fold_period; /* s */
  double band;        /* hopf - stable_min: the hysteresis band (NaN unknown) */
  int reached;        /* the branch came back above the Hopf point by margin */
  size_t npoints;     /* cycles on the branch */
  char end[640];      /* why the branch ended */
  ss_stats st;        /* integrator statistics of the row */
} ss_onset_point;

typedef struct ss_onset {
  const ss_param_info *p1, *p2;
  int n;
  ss_onset_point *pt; /* owned */
  ss_stats st;        /* integrator statistics of all rows */
} ss_onset;

/* p1 and p2 real-valued parameters that ss_branch_steady accepts (p1 != p2),
 * n2 >= 1.  Returns SS_OK (rows that failed carry their status and message),
 * SS_EINVAL for bad input, SS_EINTR when stopped (rows done are kept).  Free
 * with ss_onset_free always. */
int ss_onset_curve(const ss_params *p, const ss_param_info *p1, const ss_param_info *p2,
                   double from2, double to2, int n2, const ss_onset_opts *o, ss_onset *out,
                   ss_error *err);
/* One row: the same for p as it is (out->x2 is left NaN); *branch (may be
 * NULL) receives the branch of cycles (free it with ss_cycle_branch_free). */
int ss_onset_at(const ss_params *p, const ss_param_info *p1, const ss_onset_opts *o,
                ss_onset_point *out, ss_cycle_branch *branch, ss_error *err);
void ss_onset_free(ss_onset *o);

/* ---- 4. Sweeps and stability maps ------------------------------------------ */

#define SS_SWEEP_MAX_SERIES 8

typedef struct ss_sweep_spec {
  ss_params base;             /* every other parameter */
  const ss_param_info *p1;    /* swept parameter (required) */
  double from1, to1;
  int n1;                     /* >= 1; values from1 + i (to1-from1)/(n1-1) */
  const ss_param_info *p2;    /* second parameter for a map (NULL: 1-D) */
  double from2, to2;
  int n2;                     /* >= 1 (ignored when p2 is NULL) */
  int track;                  /* SS_TRACK_*: whose max_re is sigma */
  ss_analysis_opts eq_opts;
  /* optional transient per point */
  int transient;              /* 1: run one */
  double t_end;               /* s, length of the transient */
  double t_settle;            /* s, statistics only after this time */
  int nseries;                /* series whose min/max are kept (<= 8) */
  const ss_series_info *series[SS_SWEEP_MAX_SERIES];
  ss_cycle_opts cycle_opts;
  /* execution */
  int threads;                /* 0: all online cores */
  int shard_k, shard_n;       /* compute part k (0-based) of n (1 part: 0, 1) */
  void (*progress)(void *user, size_t done, size_t total); /* calling thread */
  void *user;
  const volatile sig_atomic_t *stop; /* may be NULL */
} ss_sweep_spec;

/* Fills spec with defaults: base = paper parameters, no parameter chosen,
 * n1 = n2 = 1, track LARGEST_SLIP, no transient (t_end 10, t_settle 5,
 * series w1 and Mshaft), threads 0, shard 0 of 1, no callbacks. */
void ss_sweep_spec_default(ss_sweep_spec *spec);

/* Grid value i (0 .. n-1) of n from `from` to `to`: from + i (to-from)/(n-1),
 * exactly `to` at i = n-1, `from` when n <= 1.  The values every sweep
 * computes at, and that its readers (files, merge, plots) must agree with. */
double ss_sweep_grid_value(double from, double to, int n, int i);
/* Global grid index gi of the spec (i1 fastest) as indices and values
 * (x2 = 0 for a 1-D sweep). */
void ss_sweep_grid_point(const ss_sweep_spec *spec, size_t gi, int *i1, int *i2, double *x1,
                         double *x2);

typedef struct ss_sweep_eq {
  int kind, branch, stable;
  double s;       /* m/s */
  double max_re;  /* 1/s */
  double freq;    /* Hz, of the eigenvalue with the largest real part */
} ss_sweep_eq;

/* One grid point.  The struct is zeroed before it is filled, so two results
 * can be compared with memcmp (as long as no message is long enough to need
 * msg_full, a pointer). */
typedef struct ss_sweep_point {
  size_t index;          /* global grid index i1 + n1 * i2 */
  int i1, i2;
  double x1, x2;         /* parameter values (x2 = 0 for a 1-D sweep) */
  int done;              /* 1 when computed (0 if the sweep was stopped first) */
  int eq_status;         /* SS_* of the equilibrium search */
  int n_eq;
  ss_sweep_eq eq[SS_EQ_MAX];
  int tracked;           /* index into eq of the tracked state, -1 none */
  double sigma;          /* 1/s, max_re of the tracked state (NaN none) */
  double sigma_freq;     /* Hz, frequency of its least stable mode */
  /* transient (when spec.transient) */
  int sim_status;        /* SS_* of ss_simulate */
  double smin[SS_SWEEP_MAX_SERIES], smax[SS_SWEEP_MAX_SERIES]; /* after t_settle */
  double stick_frac[2];  /* after t_settle, fraction of time stuck */
  int cycle_found, cycle_converged;
  double period;         /* s, NaN when no cycle */
  char msg[160];         /* why the search or the transient failed ("" if not);
                            shortened (ending in "...") when msg_full is set */
  char *msg_full;        /* the whole message when it does not fit msg, else
                            NULL; owned (freed by ss_sweep_result_free) */
} ss_sweep_point;

typedef struct ss_sweep_result {
  size_t total;          /* points in the whole grid, n1 * n2 */
  size_t first, count;   /* this shard: global indices first .. first+count-1 */
  size_t done;           /* points computed */
  int partial;           /* 1 when stopped before count points were done */
  int n1, n2;
  ss_sweep_point *pts;   /* count entries in grid order; owned */
} ss_sweep_result;

/* Runs the sweep.  Each point is independent; results are identical whatever
 * the thread count and in grid order (i1 fastest).  progress is called from
 * the calling thread.  When *stop becomes non-zero, running points finish or
 * are cut, no new ones start, done/partial say what was kept and SS_EINTR is
 * returned (the result is still filled).  A point whose own search or
 * transient fails records the status in the point; the sweep goes on.  With
 * a transient, SS_ELIMIT / SS_EINVAL up front (nothing computed) when the
 * simulator refuses it at a corner of the grid (maxpoints, the parameters). */
int ss_sweep_run(const ss_sweep_spec *spec, ss_sweep_result *out, ss_error *err);
/* A point whose equilibrium search failed, or (with transients) whose
 * transient did. */
int ss_sweep_point_failed(const ss_sweep_spec *sp, const ss_sweep_point *pt);
/* Points first .. first+count-1 of part k (0-based) of n of a grid of total
 * points: the split of a sweep's, map's or basin's shards. */
void ss_sweep_shard_range(size_t total, int k, int n, size_t *first, size_t *count);
void ss_sweep_result_free(ss_sweep_result *r);
/* Gives the points a stopped sweep did not compute (zeroed, done = 0) their
 * grid place (index, i1, i2, x1, x2), no tracked state (-1) and NaN sigma,
 * sigma_freq and period, so that readers of the result need not know. */
void ss_sweep_fill_pending(const ss_sweep_spec *spec, ss_sweep_result *r);

/* sigma(p): max_re of the tracked equilibrium (NaN when none), its frequency. */
int ss_stability_sigma(const ss_params *p, int track, const ss_analysis_opts *opt,
                       double *sigma, double *freq, ss_error *err);

typedef struct ss_boundary {
  const ss_param_info *param;
  double x;              /* the parameter value at the crossing (midpoint) */
  double lo, hi;         /* final bracket, hi - lo <= tol */
  double sigma_lo, sigma_hi; /* 1/s, of opposite signs */
  double freq;           /* Hz, of the mode that changes stability, at lo/hi */
  int destabilising;     /* 1 when the state loses stability as x increases */
  int iterations;
  double tol;            /* the tolerance asked for, in the parameter's unit */
  /* the state whose eigenvalue crosses zero, at lo */
  int state_index;       /* its index among the states (slip order) */
  ss_sweep_eq state;
  int tracked;           /* 1 when it is the tracked state on both sides */
  int other_stable;      /* index of another state stable on both sides, -1 none:
                            when >= 0 the drive keeps a stable state there */
  double x2;             /* a map's second parameter (the row), 0 for a 1-D sweep */
  int i2;
} ss_boundary;

/* A change in the number of steady states along the swept parameter: a fold
 * (saddle-node) where a pair of states appears or vanishes, or the stuck
 * state appearing.  Not a change of stability of any state. */
typedef struct ss_fold {
  const ss_param_info *param;
  double x;              /* the parameter value (midpoint of the bracket) */
  double lo, hi, tol;    /* final bracket, hi - lo <= tol */
  int n_lo, n_hi;        /* number of states at lo and at hi */
  int appear;            /* 1 when states appear as x increases */
  int npair;             /* states appearing / vanishing identified in pair[]:
                            2 for a pair, 1 for a single state, 0 not identified */
  ss_sweep_eq pair[2];   /* those states, at the side of the bracket where they
                            exist (slip, branch, stability) */
  double x2;             /* a map's row (0 for a 1-D sweep) */
  int i2;
  int iterations;
} ss_fold;

/* The crossing of zero by the tracked state's sigma on [lo, hi], bisected
 * to |hi - lo| <= tol.  SS_EINVAL if the ends do not bracket a sign change;
 * SS_ENOTFOUND when the sign change is only that of a change in the number
 * of states (a fold: the tracked state switches, none changes stability). */
int ss_stability_boundary(const ss_params *base, const ss_param_info *param, double lo,
                          double hi, double tol, int track, const ss_analysis_opts *opt,
                          ss_boundary *out, ss_error *err);

/* Along p1 of a sweep result computed with the same spec (for a map: in
 * every row of p2, holding p2 at the row's value), between neighbouring
 * points: every fold (the number of states changes; bisected on that number
 * to tol) and every stability boundary (the largest real part of a state
 * crosses zero while the number of states stays the same, each state
 * followed by its place in slip order; bisected to tol; `tracked` says
 * whether it is the tracked state), each list in grid order.  f may be NULL (folds not wanted).  SS_ELIMIT when
 * there were more than maxb / maxf (the first ones are filled). */
int ss_sweep_transitions(const ss_sweep_spec *spec, const ss_sweep_result *r, double tol,
                         ss_boundary *b, int maxb, int *nb, ss_fold *f, int maxf, int *nf,
                         ss_error *err);

/* 1 when fold f comes before boundary b in grid order (row i2, then x): the
 * order in which the two lists of ss_sweep_transitions are read together. */
int ss_fold_before(const ss_fold *f, const ss_boundary *b);

/* ss_sweep_transitions without the folds. */
int ss_sweep_boundaries(const ss_sweep_spec *spec, const ss_sweep_result *r, double tol,
                        ss_boundary *out, int max, int *n, ss_error *err);

/* The folds and boundaries of a sweep in arrays of their own (malloc'd,
 * freed by ss_sweep_found_free). */
typedef struct ss_sweep_found {
  ss_boundary *b;
  ss_fold *f;
  int nb, nf;
} ss_sweep_found;

/* ss_sweep_transitions into arrays grown (from 256 entries, 4 times each
 * time) until all fit or they would pass max entries (src/analysis/ana_found.c).
 * SS_OK; else the status of ss_sweep_transitions (SS_ELIMIT when more than
 * max, the first max kept) or SS_ENOMEM (nothing kept), with err set: the
 * found ones stay in out either way. */
int ss_sweep_find_transitions(const ss_sweep_spec *spec, const ss_sweep_result *r, double tol,
                              int max, ss_sweep_found *out, ss_error *err);
void ss_sweep_found_free(ss_sweep_found *t);

/* ---- 5. Fatigue: rainflow counting and Miner's rule ------------------------ */

typedef struct ss_rf_cycle {
  double range;  /* max - min of the cycle, in the series' unit */
  double mean;
  double count;  /* 1 for a full cycle, 0.5 for a half cycle (residue) */
  size_t i_start, i_end; /* indices into the input of its two reversals */
} ss_rf_cycle;

typedef struct ss_rainflow {
  size_t n;          /* cycles */
  ss_rf_cycle *c;    /* owned; in the order they were counted */
  size_t n_reversals;/* turning points after removing plateaus and the gate */
  double full, half; /* numbers of full and half cycles */
} ss_rainflow;

/* Rainflow counting per the rainflow practice of ASTM E1049-85 (reapproved
 * 2017), the three-point method: the series is reduced to its reversals (plateaus and
 * non-reversals removed; reversals of less than `gate` between neighbours
 * are filtered, gate = 0 keeps all); a range Y that is not larger than the
 * next range X is counted as one cycle, or as a half cycle when it contains
 * the starting point; the residue at the end is counted as half cycles.
 * The ASTM example -2,1,-3,5,-1,3,-4,4,-2 gives ranges 3 (0.5), 4 (1.5),
 * 6 (0.5), 8 (1), 9 (0.5).  Free with ss_rainflow_free. */
int ss_rainflow_count(const double *x, size_t n, double gate, ss_rainflow *out,
                      ss_error *err);
void ss_rainflow_free(ss_rainflow *r);

/* Counts per range bin: nbins bins of equal width over [0, range_max]
 * (range_max <= 0: the largest range); edges[nbins+1] and counts[nbins] are
 * filled (cycle counts, half cycles as 0.5).  A range equal to range_max goes
 * in the last bin. */
int ss_rainflow_histogram(const ss_rainflow *r, int nbins, double range_max, double *edges,
                          double *counts, ss_error *err);

/* S-N curve N(S) = N_ref (S_ref / S)^k of the stress range S, and the
 * conversion of a torque range to a stress range.  Defaults
 * (ss_sn_curve_default): shear stress in a solid round axle, S = 16 M /
 * (pi d^3) with d = 0.16 m; k = 5, S_ref = 100 MPa at N_ref = 2e6 cycles: the
 * shear-stress S-N curve of the IIW recommendations (Hobbacher, IIW document
 * XIII-2460-13 / 2016, FAT 100 with slope m = 5 for shear in parent metal),
 * the same slope Eurocode 3 (EN 1993-1-9, Fig. 7.2, fatigue strength curves
 * for shear stress ranges, N_C = 2e6) uses.  k = 3 (IIW, welded details in
 * normal stress) would be the choice for a welded attachment in bending;
 * the axle is loaded in torsion, hence k = 5.  No endurance limit (Miner's
 * elementary rule, S_cut = 0), which is conservative.  These are placeholders: a real axle's assessment
 * uses its own material and detail data (EN 13103/13104 for railway axles,
 * with notch factors at the wheel seats), which the caller should supply. */
typedef struct ss_sn_curve {
  double k;          /* slope exponent (5) */
  double S_ref;      /* Pa, reference stress range (100e6) */
  double N_ref;      /* cycles at S_ref (2e6) */
  double S_cut;      /* Pa, ranges below this do no damage (0) */
  double stress_per_unit; /* Pa per unit of the counted series: for torque in
                             Nm, 16/(pi d^3) with d = 0.16 m (1.2434e3 Pa/Nm) */
} ss_sn_curve;

void ss_sn_curve_default(ss_sn_curve *sn);

/* Shear stress per unit torque at the surface of a solid round shaft of
 * diameter d (m): 16/(pi d^3), Pa per Nm (tau = 16 M/(pi d^3)); and its
 * inverse, the diameter of a given stress per unit torque. */
double ss_shaft_stress_per_torque(double d);
double ss_shaft_diameter(double stress_per_torque);

/* Miner's damage of the rainflow cycles per bin of a histogram (edges[0 ..
 * nbins] as ss_rainflow_histogram gives them): the same rule as
 * ss_miner_damage, each cycle in the bin of its range (the last bin holds
 * its upper edge).  damage[0 .. nbins-1] is overwritten. */
void ss_miner_bins(const ss_rainflow *r, const ss_sn_curve *sn, int nbins, const double *edges,
                   double *damage);

typedef struct ss_damage {
  double damage;      /* Miner sum over the counted cycles */
  double duration;    /* s, the time the cycles were counted over */
  double per_second;  /* damage / duration, 1/s */
  double life_s;      /* s of operation until damage 1 (inf when 0) */
  double life_h;      /* h, same */
  double S_max;       /* Pa, largest stress range counted */
  double cycles;      /* total cycles (half cycles as 0.5) */
} ss_damage;

/* Miner sum of the rainflow cycles for the curve; duration > 0. */
int ss_miner_damage(const ss_rainflow *r, const ss_sn_curve *sn, double duration,
                    ss_damage *out, ss_error *err);

/* Rainflow and damage of one registry series of a run on the output points
 * nearest to [t0, t1].  periodic = 1 treats the window as one period of a
 * periodic load (e.g. the cycle's t_start, t_end): the closing point is
 * dropped and the samples are rotated to start and end at the largest
 * value, so that no spurious residue is counted and the damage of the cycle
 * divided by its period is the damage per second of steady operation.
 * periodic = 0 counts the window as it is (residue as half cycles).  The
 * cycles' indices refer to the run's output points.  rf may be NULL;
 * otherwise the caller frees it. */
int ss_run_fatigue(const ss_run *run, const ss_series_info *si, double t0, double t1,
                   double gate, int periodic, const ss_sn_curve *sn, ss_rainflow *rf,
                   ss_damage *out, ss_error *err);

/* The measures of a drive's run from t0 to its end (control compares them
 * with and without the adhesion controller): the stick entries of either
 * wheel after t0, the mean over the output points of the adhesion used
 * (tau1 + tau2)/2 and of the slip (s1 + s2)/2 (m/s; NaN without points),
 * the axle torque's range (Nm) and the axle's Miner life (h) under it with
 * the default S-N curve (ss_sn_curve_default; reversals under 1 Nm gated:
 * the solver's ripple of a steady torque is no load cycle); life_h is NaN
 * when the count fails, inf without cycles. */
typedef struct ss_drive_measure {
  int sticks;
  double tau, slip;        /* -, m/s */
  double msh_min, msh_max; /* Nm */
  double life_h;           /* h */
} ss_drive_measure;
void ss_run_drive_measure(const ss_run *run, double t0, ss_drive_measure *out);

/* Rainflow count and Miner damage of one series over one period of a
 * converged orbit, from its exact turning points (independent of any output
 * grid); damage per second = damage / period. */
int ss_orbit_fatigue(const ss_orbit *orb, const char *series, const ss_sn_curve *sn,
                     ss_rainflow *rf, ss_damage *out, ss_error *err);

/* ---- 6. Branches: continuation of steady states ------------------------------
 * The sliding steady states (both wheels at the same slip s) solve
 *   F(s, x) = (u/2)(M0 + Km u s/r) - sign(s) r Q tau(|s|) = 0
 * for a parameter x of the table.  A branch is a curve of solutions, followed
 * by pseudo-arclength continuation in the coordinates (xi, x / X), where
 * xi = ln(|s| - b) (the law's infinite slope at |s| = b+ is finite in xi) and
 * X = max(|from|, |to|, to - from): a tangent predictor, a Newton corrector
 * on F = 0 with the arclength condition, and step control (the step grows
 * after an easy correction, halves after a failed one or a sharp turn).
 * Along a branch, detected between neighbouring points and located by Brent
 * along the arclength of that step (every intermediate point corrected onto
 * the branch):
 *   fold (saddle-node of steady states): dF/ds changes sign (the branch turns
 *     back in x; a real eigenvalue crosses zero);
 *   Hopf point: a complex pair of eigenvalues crosses Re = 0 (test function:
 *     the real part of that pair, followed by its frequency).
 * Branches start from every sliding state ss_equilibria_find gives at the
 * ends and at interior points of [from, to], each continued both ways until
 * it leaves [from, to], reaches the flat zone (|s| - b below sigma_min: the
 * flat zone 0 < |s| < b and, regularised, the tanh rise are not followed),
 * a slip of 1e6 m/s, or max_points.  Seeds on a branch already computed are
 * skipped.  The stuck state (exact law only: s = 0 while (u/2)|M0| <= r Q
 * tau0) is not on these branches: the parameter intervals where it exists
 * are given separately, with its stability there. */

/* Settings.  ss_branch_opts_default fills the defaults shown. */
typedef struct ss_branch_opts {
  double h0, h_min, h_max; /* arclength steps in the scaled coordinates (0.01, 1e-9, 0.05) */
  double max_dxi;          /* largest step in xi = ln(|s| - b) (0.1) */
  double max_dx;           /* largest step in x / X (0.01) */
  int max_points;          /* per branch (20000) */
  double ftol;             /* Newton: |F| below ftol r Q (1e-12) */
  double loc_tol;          /* special points: bracket in arclength below this (1e-13) */
  int n_seeds;             /* interior seed points (8) */
  double sigma_min;        /* m/s, |s| - b where a branch ends at the flat zone (1e-13) */
  const volatile sig_atomic_t *stop; /* non-zero: stop, SS_EINTR (NULL) */
} ss_branch_opts;

void ss_branch_opts_default(ss_branch_opts *o);

/* One point of a branch. */
typedef struct ss_branch_point {
  double x;          /* the parameter's value */
  double s;          /* m/s, slip of both wheels */
  double w;          /* rad/s, wheel rate (v + s)/r */
  double max_re;     /* 1/s, largest real part of the 5 eigenvalues */
  double freq;       /* Hz, frequency of that (least stable) mode */
  int stable;        /* max_re < 0 */
  int n_unstable;    /* eigenvalues with Re > 0 */
  double pair_re;    /* 1/s, real part of the least stable complex pair (NaN: none) */
  double pair_freq;  /* Hz, its frequency */
  double dFds;       /* Nm/(m/s), dF/ds: zero at a fold */
  int special;       /* index into ss_branches.sp of a special point located
                        at this point (the point inserted there), -1 none */
  /* the step that led here (for locating points within it) */
  double xi, xs;     /* the scaled coordinates */
  double t_xi, t_xs; /* unit tangent at this point, oriented along the branch */
} ss_branch_point;

/* Why a branch ends (at either end). */
enum {
  SS_BEND_LIMIT = 0,     /* the parameter reaches from or to */
  SS_BEND_FLAT = 1,      /* |s| reaches b: the flat zone, or the stuck state */
  SS_BEND_SLIP = 2,      /* |s| beyond 1e6 m/s */
  SS_BEND_STEP = 3,      /* the corrector failed at the smallest step */
  SS_BEND_POINTS = 4,    /* max_points reached */
  SS_BEND_RANGE = 5      /* the parameter leaves its table range */
};

enum { SS_SP_FOLD = 1, SS_SP_HOPF = 2 };

/* A located special point. */
typedef struct ss_branch_special {
  int kind;          /* SS_SP_* */
  int branch;        /* index into ss_branches.b */
  size_t point;      /* index of the branch point it is (inserted at its place) */
  double x, s, w;    /* parameter, slip m/s, wheel rate rad/s */
  double freq;       /* Hz, Hopf: Im/(2 pi) of the critical pair; fold: 0 */
  ss_eigen eig;      /* the critical eigenvalue with its eigenvector (Hopf: Im > 0;
                        fold: the real eigenvalue nearest zero) */
  double test;       /* the test function there: Hopf Re (1/s), fold dF/ds */
  int stable_before, stable_after; /* the branch's stability on either side, in
                                      the order of the branch's points */
  int destabilising; /* Hopf: 1 when the pair moves to Re > 0 as x increases */
} ss_branch_special;

typedef struct ss_branch {
  int dir;              /* +1 forward slip, -1 backward */
  size_t n;
  ss_branch_point *pt;  /* in arclength order; owned */
  int end[2];           /* SS_BEND_* at pt[0] and at pt[n-1] */
} ss_branch;

/* A parameter interval where the stuck state exists with one stability. */
typedef struct ss_stuck_interval {
  double lo, hi;        /* ends (located to loc_tol of the range) */
  int stable;           /* its 2 eigenvalues (rotor on the motor shaft) have Re < 0 */
  double max_re;        /* 1/s, at the middle */
} ss_stuck_interval;

#define SS_STUCK_MAX 8

typedef struct ss_branches {
  const ss_param_info *param;
  double from, to;
  int nb;
  ss_branch *b;          /* owned */
  int nsp;
  ss_branch_special *sp; /* owned; ordered by x */
  int n_stuck;           /* intervals (exact law; 0 when it never exists) */
  ss_stuck_interval stuck[SS_STUCK_MAX];
  int n_steps;           /* corrector steps in all */
} ss_branches;

/* Continues the steady states of p in `param` over [from, to] (from < to).
 * Accepted parameters: the vehicle, motor and friction entries except the
 * choice `friction`.  o may be NULL.  Returns SS_OK (also when there is no
 * sliding state anywhere: nb = 0), SS_EINVAL with a message for a bad
 * parameter or range, SS_EINTR when o->stop was set (what was computed is
 * kept); free *out with ss_branches_free always. */
int ss_branch_steady(const ss_params *p, const ss_param_info *param, double from, double to,
                     const ss_branch_opts *o, ss_branches *out, ss_error *err);
void ss_branches_free(ss_branches *b);

/* Folds and Hopf points in two parameters: for each of n2 values of p2
 * (from2 .. to2, evenly, both ends), the steady-state branches in p1 over
 * [from1, to1] and their special points, located as in ss_branch_steady.
 * Curves through the rows: a Hopf point's mode is the rank of its frequency
 * among the distinct frequencies (within 1%) of the row's Hopf points of its
 * slip direction, highest first (the matrix depends on the state only
 * through the friction slope, so one pair crosses at one frequency wherever
 * it crosses); its crossing is its rank in p1 among that mode's points.  A
 * fold's mode is 0 and its crossing its rank in p1 among the row's folds of
 * its direction. */
typedef struct ss_bif2_point {
  int kind;             /* SS_SP_* */
  int row;              /* 0 .. n2-1 */
  int mode, crossing;   /* the curve it lies on (see above) */
  int curve;            /* index into ss_bif2.curves of the continued curve
                           through it, -1 when none passes through it */
  double x1, x2;        /* p1 at the point, the row's p2 */
  double s, freq;       /* m/s, Hz (Hopf) */
  int dir;              /* +1 forward, -1 backward slip */
} ss_bif2_point;

/* A fold or Hopf curve continued in (p1, p2): pseudo-arclength on
 *   F(s, p1, p2) = 0  and  G(s, p1, p2) = 0,
 * G = dF/ds for a fold, the real part of the tracked pair (followed by its
 * frequency) for a Hopf point, in the coordinates (ln(|s| - b), p1 / X1,
 * p2 / X2).  Started from every special point of the grid's rows that no
 * curve computed before passes through, continued both ways until p2
 * leaves [from2, to2] (the end point solved on the limit), p1 leaves
 * [from1, to1], the slip reaches b, a Hopf pair turns real (a
 * Bogdanov-Takens point: freq -> 0), or max_points. */
typedef struct ss_curve2_point {
  double x1, x2;        /* the two parameters */
  double s;             /* m/s */
  double freq;          /* Hz (Hopf), 0 for a fold */
} ss_curve2_point;

enum {
  SS_CEND_LIMIT2 = 0,   /* p2 reaches from2 or to2 */
  SS_CEND_LIMIT1 = 1,   /* p1 leaves [from1, to1] */
  SS_CEND_FLAT = 2,     /* the slip reaches b */
  SS_CEND_REAL = 3,     /* the Hopf pair's frequency goes to zero */
  SS_CEND_STEP = 4,     /* the corrector failed at the smallest step */
  SS_CEND_POINTS = 5    /* max_points */
};

typedef struct ss_curve2 {
  int kind;             /* SS_SP_FOLD or SS_SP_HOPF */
  int dir;              /* slip direction */
  size_t n;
  ss_curve2_point *pt;  /* owned, in arclength order, by increasing p2 at the start */
  int end[2];           /* SS_CEND_* at pt[0] and pt[n-1] */
} ss_curve2;

typedef struct ss_bif2 {
  const ss_param_info *p1, *p2;
  double from1, to1, from2, to2;
  int n2;
  size_t n;
  ss_bif2_point *pt;    /* owned; row by row, in order of p1 within a row */
  int ncurves;
  ss_curve2 *curves;    /* owned */
  double max_dev;       /* largest |p1| difference between a row's located
                           point and its curve's solution on that row */
} ss_bif2;

/* The rows, then (n2 > 1) the curves.  SS_EINTR when o->stop was set (the
 * result is freed). */
int ss_branch_bif2(const ss_params *p, const ss_param_info *p1, double from1, double to1,
                   const ss_param_info *p2, double from2, double to2, int n2,
                   const ss_branch_opts *o, ss_bif2 *out, ss_error *err);
void ss_bif2_free(ss_bif2 *b);
/* The Hopf curve of H (at least 2 points) closest to the onset rows' Hopf
 * points (mean distance in p1, p2 counting 1e-9 as much), -1 when none is
 * or no row has a Hopf point. */
int ss_onset_hopf_curve(const ss_onset *O, const ss_bif2 *H);

/* ---- Claims: what the paper's section 3 says of a transient, measured ------ */

/* The fundamental of a sampled signal x[0..n-1] (step dt) taken as one
 * period: its projection on cos and sin of 2 pi k/n (orthogonal over a whole
 * period).  For x = m + A sin(2 pi k/n + p): mean m, amplitude A, freq
 * 1/(n dt), share 1. */
typedef struct ss_harmonic {
  size_t n;         /* samples */
  double mean;      /* mean of the samples */
  double amplitude; /* amplitude of the fundamental, units of x */
  double freq;      /* Hz, 1 / (n dt): the fundamental's frequency */
  double share;     /* share of the variance (about the mean) in the
                       fundamental, 0..1; NaN for a constant signal */
} ss_harmonic;

/* SS_EINVAL when n < 9 (too few samples for a period) or dt is not
 * positive; otherwise SS_OK. */
int ss_harmonic_fundamental(const double *x, size_t n, double dt, ss_harmonic *out,
                            ss_error *err);

/* Options of ss_run_claims_measure.  ss_run_claims_opts_default fills the
 * defaults shown. */
typedef struct ss_run_claims_opts {
  int wheel;       /* the wheel measured: 0 (w1, Mt1) or 1 (w2, Mt2) (0) */
  double t_from;   /* s, break-aways from here on count as episodes (5) */
  double conv_tol; /* relative: a cycle's range counts as the final one when
                      within conv_tol of it (0.01) */
} ss_run_claims_opts;

void ss_run_claims_opts_default(ss_run_claims_opts *o);

/* What the paper's claims of section 3 need from one transient.  Counts are
 * complete (no cap); a quantity that cannot be measured is NaN. */
typedef struct ss_run_claims {
  double wmin_all;     /* rad/s, lowest rate of either wheel over the run */
  int n_stick;         /* stick entries of both wheels (SS_EV_STICK) */
  int n_through;       /* passages through zero slip of both wheels */
  double stick_w_err;  /* rad/s, largest |w - v/r| of a stuck wheel at an
                          output point (0: exactly at zero slip) */
  /* slip episodes of the wheel: from a break-away at t >= t_from to its next
   * stick entry or passage through zero slip (or the run's end) */
  int episodes;        /* those spanning more than one output step */
  double w_at_peak_friction; /* rad/s, mean rate where the wheel's friction
                                torque peaks in an episode */
  int n_creep;         /* break-aways after which the rate passes w_M */
  double creep_time;   /* s, mean time from such a break-away until the
                          rate first exceeds w_M (the creep on the
                          ascending branch) */
  /* the wheel's rate range between successive stick entries of it */
  int n_ranges;        /* stick entries of the wheel minus one (0 below 3
                          entries: then the ranges are NaN) */
  double amp_first, amp_last; /* rad/s, the first and the last range */
  double t_conv;       /* s, the stick entry from which every range is
                          within conv_tol of the last */
  /* on the cycle given (NaN without one) */
  double wmax_cycle;   /* rad/s, peak of the wheel rate on the output grid */
  ss_harmonic wr;      /* the rotor rate's fundamental over the cycle
                          (share NaN with fewer than 9 samples) */
} ss_run_claims;

/* Measures a run: r its transient, w_M (rad/s) the abscissa of the
 * characteristic's maximum (NaN: no creep time), cyc its limit cycle (NULL
 * or not found: no cycle quantities), o NULL for the defaults.  SS_EINVAL
 * for an empty run or a bad wheel, SS_ENOMEM; *out is filled on SS_OK. */
int ss_run_claims_measure(const ss_run *r, double w_M, const ss_cycle *cyc,
                          const ss_run_claims_opts *o, ss_run_claims *out, ss_error *err);

#endif
