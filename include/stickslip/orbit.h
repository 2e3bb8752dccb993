/* stickslip analysis layer, limit cycles read off transients, and periodic orbits found by
 * shooting with their saltation multipliers.
 *
 * Units are SI throughout (N, m, s, rad, Nm, Hz).  Nothing here prints: every
 * function returns an SS_* status and fills an ss_error; results are plain
 * data.  stickslip/analysis.h includes this header with the others. */
#ifndef STICKSLIP_ORBIT_H
#define STICKSLIP_ORBIT_H

#include <signal.h>
#include <stddef.h>

#include "stickslip/steady.h"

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

/* Min and max of one registry series on the last cycle (on the dense output
 * for the series a run records turning points of, else the output grid). */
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

/* The stick phases of wheel w (0 or 1; a description's run: contact w) of a
 * run inside [t0, t1], in time order, from the wheel's mode at the start and
 * the event log (exact times): calls fn(a, b, ctx) for each phase [a, b]
 * clipped to the window and of positive length (a phase still open at the
 * end ends where the run does).  Returns how many; 0 for a friction law
 * without a stuck mode (the run's drive's: the contact's, else the table's). */
typedef void (*ss_span_fn)(double a, double b, void *ctx);
size_t ss_run_stick_spans(const ss_run *run, int w, double t0, double t1, ss_span_fn fn,
                          void *ctx);

/* ---- 3b. Periodic orbits by shooting (doc/model.md section 6) ------------- */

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

#define SS_ORBIT_NRED 5 /* the paper's reduced coordinates: th2-th1, thr-u th2, z1, z2, zr */
/* Any drive (system.h): the mechanical state's 2 n entries, and the reduced
 * coordinates (one angle less for each part that rolls: its rigid-body
 * rotation) at most as many. */
#define SS_ORBIT_NX_MAX (2 * SS_SYS_MAX)
#define SS_ORBIT_NRED_MAX (2 * SS_SYS_MAX)

/* A quantity of a description's state whose extremes, mean and turning
 * points an orbit on it reports (the description's series: the caller names
 * them, ss_sys_orbit_find evaluates them). */
enum {
  SS_QTY_RATE = 0,   /* g (rho + z) of coordinate idx: an inertia's rate (rad/s) */
  SS_QTY_TWIST = 1,  /* elastic link idx's twist (rad) */
  SS_QTY_TORQUE = 2, /* its torque k e + c e' (Nm) */
  SS_QTY_SLIP = 3,   /* contact idx's slip (m/s) */
  SS_QTY_TAU = 4,    /* its adhesion coefficient Mt / (r Q) */
  SS_QTY_MT = 5,     /* its friction torque (Nm) */
  SS_QTY_MOTOR = 6   /* motor idx's torque (Nm) */
};
typedef struct ss_quantity {
  const char *name, *unit; /* copied into the orbit */
  int kind;                /* SS_QTY_* */
  int idx;
  double g;                /* SS_QTY_RATE: the inertia's gear factor on its coordinate */
} ss_quantity;
#define SS_ORBIT_QTY_MAX 256
/* The value of q at the state y with the contacts' modes mode. */
double ss_quantity_value(const ss_system *sys, const ss_quantity *q, const double *y,
                         const int *mode);

typedef struct ss_orbit_opts {
  int section;        /* SS_SEC_NONE: automatic (stick entry of the wheel that
                         sticks on the transient, else an upward crossing of
                         z1 through the middle of its range) */
  int wheel;          /* wheel of the section, 0 or 1; -1 (the default): wheel 1
                         for a given section, and for the automatic one the
                         wheel that sticks (wheel 1 first).  A wheel given with
                         the automatic section: its stick entries when it
                         sticks on the transient, else its level crossings */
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
  /* A description's orbit (ss_sys_orbit_find, not the paper's drive): the
   * series whose statistics it keeps (NULL: none), and which coordinate a
   * level section crosses.  section SS_SEC_RATE with wheel = a coordinate
   * (any inertia's), SS_SEC_STICK / SS_SEC_LEVEL with wheel = a contact. */
  const ss_quantity *qty;
  int nqty;
  /* (NULL) called with the start of every pass the shooting integrates, on
   * the calling thread, newton 1 for a Newton iterate (which may continue a
   * stuck phase beyond the static bound: the section map's extension), 0
   * for a given start or an adopted return (every stuck contact strictly
   * inside its bound r Q tau(0+)): what tests see of the iteration */
  void (*on_pass)(void *user, const ss_system *sys, const ss_sys_state *start, int newton);
  ss_progress_fn progress; /* (NULL) ss_orbit_find's progress in SS_RUN_PARTS-ths:
                              the first guess's transient to 80%, then each period
                              tried; calling thread */
  void *user;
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
  ss_sim_state x0;        /* the state on the section (t = 0), the paper's drive */
  ss_sys_state sys_x0;    /* the same on any drive (the paper's: its layout) */
  int nx, nred, nc;       /* the sizes: 2 n, the reduced coordinates, the contacts */
  double period, freq;    /* s, Hz */
  /* monodromy: fixed-time (nx x nx, saltation matrices included) and the
   * derivative of the section map, both row-major (row stride nx) in the
   * mechanical state (the paper's: th1 th2 thr z1 z2 zr) */
  double monodromy[SS_ORBIT_NX_MAX * SS_ORBIT_NX_MAX];
  double poincare[SS_ORBIT_NX_MAX * SS_ORBIT_NX_MAX];
  double rigid;           /* multiplier of the rigid-body direction (1) */
  int nmult;              /* nred (SS_ORBIT_NRED for the paper's drive) */
  double mult_re[SS_ORBIT_NRED_MAX], mult_im[SS_ORBIT_NRED_MAX], mult_abs[SS_ORBIT_NRED_MAX];
  int mult_kind[SS_ORBIT_NRED_MAX]; /* SS_MULT_*; sorted by modulus, descending */
  int n_locked;
  double mu_max;          /* largest modulus of the free multipliers */
  int stability;          /* SS_STAB_* */
  int grazing;            /* events with a vanishing transversal speed */
  size_t nev;
  ss_event *ev;           /* events of one period, times after the section; owned */
  double stick_frac[SS_SYS_NC_MAX]; /* per contact (the paper's: per wheel) */
  int nstick[SS_SYS_NC_MAX];        /* stick entries per period */
  size_t nseries;
  ss_orbit_series *series; /* registry order (a description's: opts' qty); owned */
  ss_series_info *qinfo;   /* a description's series' names and units; owned */
  /* SS_ORBIT_IRREGULAR / STEADY from the returns of the transient */
  int nreturns;
  double spread;          /* largest scaled distance between successive returns */
  double lyapunov;        /* 1/s, largest Lyapunov exponent estimate (NaN if none) */
  double decay;           /* amplitude ratio per return of a decaying motion */
  double t_searched;      /* s, transient time spent on the search */
  double z_lo, z_hi;      /* rad/s, range of z1 = w1 - v/r (a description's: of the
                             section's coordinate) over the second half of
                             the scouting transient (NaN when it was not seen) */
  double xrange[SS_ORBIT_NRED_MAX]; /* the reduced coordinates' ranges over one period
                             (rad, rad/s; the continuation's scales) */
  int level_missed;       /* 1: the motion ranged but never crossed the level
                             section upward within t_return_max (verdict STEADY) */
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

/* The same on any system (a description's: ss_system_build; the paper's
 * drive as ss_system_from_params gives the numbers above, bit for bit), with
 * p's solver settings.  start NULL: the system's rolling state.  The
 * section and the guess by contact (stick, level) or coordinate (SS_SEC_RATE);
 * the series those of o->qty (a description) or the registry's (the
 * paper's drive).  A moving vehicle or a controller is refused by name. */
int ss_sys_orbit_find(const ss_system *sys, const ss_params *p, const ss_sys_state *start,
                      const ss_orbit_opts *o, const volatile sig_atomic_t *stop, ss_orbit *out,
                      ss_error *err);
int ss_sys_orbit_shoot(const ss_system *sys, const ss_params *p, const ss_sys_state *guess,
                       const ss_section *sec, int k, const ss_orbit_opts *o,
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

#endif
