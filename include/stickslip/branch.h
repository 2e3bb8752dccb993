/* stickslip analysis layer, continuation in one parameter of cycles and of steady states, the
 * onset of stick-slip over a second parameter, and Hopf curves in two.
 *
 * Units are SI throughout (N, m, s, rad, Nm, Hz).  Nothing here prints: every
 * function returns an SS_* status and fills an ss_error; results are plain
 * data.  stickslip/analysis.h includes this header with the others. */
#ifndef STICKSLIP_BRANCH_H
#define STICKSLIP_BRANCH_H

#include <signal.h>
#include <stddef.h>

#include "stickslip/orbit.h"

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
  ss_sim_state x0;            /* the state on the section (the paper's drive) */
  ss_sys_state sys_x0;        /* the same on any drive (a description's: its layout;
                                 w1 and Mshaft above are then its columns col_w, col_m
                                 of the branch) */
} ss_cycle_point;

typedef struct ss_cycle_special {
  int kind;                   /* SS_CP_* */
  double lambda;              /* located value */
  double period;              /* s, there */
  double mu_re, mu_im;        /* the multiplier that crosses (FOLD, STAB_*, PD, NS) */
  size_t point;               /* it lies between the branch's points point-1 and point */
  char what[160];             /* one line: what changes */
  /* SS_CP_EVENTS, once ss_cycle_branch_classify has named it (nsb 0: not
   * classified): the nonsmooth bifurcation, from cycles shot directly at lo
   * and hi, the two sides of the change */
  int nsb;                    /* SS_NSB_* */
  int nsb_wheel;              /* the wheel whose events change (0, 1; -1: both or none) */
  double lo, hi;              /* the parameter's values shot on both sides */
  double mu_lo, mu_hi;        /* the largest free multiplier's modulus there */
  int stab_lo, stab_hi;       /* SS_STAB_* there */
  int locked_lo, locked_hi;   /* exact zero multipliers (stuck phases) there */
  int mu_jump;                /* 1: the multipliers jump across the change: the count of
                                 zeros changes, or |mu| by more than 3e-4 max(1, |mu|)
                                 (the shooting's reproducibility) plus 3 times what its
                                 slopes on both sides give over the bracket */
  char nsb_what[360];         /* one line: what it is and what the multipliers do */
} ss_cycle_special;

/* Nonsmooth bifurcations of a cycle, where its event sequence changes (after
 * di Bernardo et al., Piecewise-smooth Dynamical Systems, 2008, ch. 8, and
 * Leine and Nijmeijer 2004, ch. 7: "sliding" on the surface s = 0 is a
 * stuck wheel here). */
enum {
  SS_NSB_NONE = 0,      /* not classified */
  SS_NSB_GRAZING = 1,   /* grazing of the zero-slip surface outside the stick band: a
                           wheel starts (or stops) passing through zero slip */
  SS_NSB_CROSSING = 2,  /* crossing-sliding: a passage through zero slip becomes a
                           short stick phase */
  SS_NSB_GRAZING_SLIDING = 3, /* grazing-sliding: the slip touches zero inside the stick
                                 band and a short stick phase appears where it had none */
  SS_NSB_SWITCHING = 4, /* switching-sliding: a stick phase ends into slip of the
                           other sign (the exit from sticking switches side) */
  SS_NSB_ADDING = 5,    /* adding-sliding: just after a break-away the slip returns to
                           zero and a second stick phase is added (a stick phase splits) */
  SS_NSB_OTHER = 6      /* several changes at once, or one not named above */
};

#define SS_BRANCH_MAX_SPECIAL 32

typedef struct ss_cycle_branch {
  const ss_param_info *param;
  ss_section section;
  size_t n;
  ss_cycle_point *pt;         /* owned; in the order of the branch */
  int nspecial;
  ss_cycle_special special[SS_BRANCH_MAX_SPECIAL];
  int k;                      /* section returns a period (2 on a period-doubled branch) */
  int reached;                /* 1 when the branch reached the end value */
  int stopped;                /* 1 when it was stopped (SS_EINTR): the points so far */
  int named;                  /* 1: ss_cycle_branch_classify named its event changes;
                                 -1: it was stopped (the names cleared); 0: not asked */
  char end[640];              /* why it ended */
  ss_stats st;
  /* The parameter's name and unit (param's on the paper's drive; param is
   * NULL on a description), and on a description the series that give
   * the points' w1 and Mshaft columns ("" when the drive has none). */
  char pname[64], punit[24];
  char col_w[64], col_m[64];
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
  ss_progress_fn progress; /* (NULL) after each point: how far the parameter is from
                              its start towards `to`, in SS_RUN_PARTS-ths (0 while
                              the branch runs the other way); calling thread */
  void *user;
  size_t stop_after; /* (0: none) the branch stops as Ctrl-C stops it (SS_EINTR, stopped,
                        the same end) once it holds this many points: the replay of an
                        interrupted branch (save) */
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

/* The same on a drive description d (stickslip/drive.h; the vehicle at
 * constant speed, no controller): the branch in its parameter `param` (an
 * element's, ss_drive_find's names and aliases: axle.c, M0), the system at
 * each value built by ss_system_build_ctl with p's friction treatment, eps
 * and gains and integrated with p's solver settings.  start: a converged
 * cycle of d (ss_sys_orbit_find or ss_sys_orbit_shoot on it), oo the orbit
 * options it was found with (its quantities are each point's series: the
 * points' w1 columns are the first rate of contact 1's inertia among them,
 * Mshaft the first shaft torque; col_w and col_m name them).  The same
 * continuation, step control and special points as ss_cycle_continue (a
 * change of the event sequence is located here and named by
 * ss_sys_cycle_branch_classify); nstick and stick_frac are the first
 * two contacts', the multipliers the five largest. */
int ss_sys_cycle_continue(const ss_drive *d, const char *param, const ss_params *p, double to,
                          const ss_orbit *start, const ss_orbit_opts *oo,
                          const ss_cycle_branch_opts *o, const volatile sig_atomic_t *stop,
                          ss_cycle_branch *out, ss_error *err);

/* The small cycle born at the Hopf point lambda_H of a description's
 * steady state in `param` (ss_system_hopf locates it): at lambda_H +
 * offset (then - offset), the sliding steady state whose complex pair is
 * nearest Re = 0 plus eps times the pair's eigenvector (eps in rad/s of
 * contact 1's coordinate: 1e-2, 3e-3, 3e-2), on the section where that
 * coordinate's rate crosses its steady value upward, then Newton shooting
 * (ss_sys_orbit_shoot with oo).  As ss_orbit_from_hopf: *lambda the value,
 * *subcritical 1 when the cycle lies where the steady state is stable. */
int ss_sys_orbit_from_hopf(const ss_drive *d, const char *param, const ss_params *p,
                           double lambda_H, double offset, const ss_orbit_opts *oo,
                           const volatile sig_atomic_t *stop, ss_orbit *out, double *lambda,
                           int *subcritical, ss_error *err);

/* ---- 3c'. Labels, branch switching, nonsmooth points (ana_switch.c,
 * ana_nonsmooth.c) ---------------------------------------------------------- */

/* The label of special point i of b, as AUTO and MatCont number them: its
 * kind's short name (LPC, BP, PD, NS; for a change of the event sequence the
 * classified kind: GR grazing, CS crossing-, GS grazing-, SW switching-, AS
 * adding-sliding, EV not classified or other) and its count along the branch
 * among the points of that name: PD1, GS2.  "" when i is out of range. */
void ss_cycle_special_label(const ss_cycle_branch *b, int i, char *buf, size_t size);
/* The index of the special point labelled label (case-insensitive), -1 when
 * there is none. */
int ss_cycle_special_find(const ss_cycle_branch *b, const char *label);
/* "grazing", "crossing-sliding", ... for SS_NSB_*. */
const char *ss_nsb_name(int k);

/* Branch switching at special point i of b (p: the parameters b was
 * continued with, its parameter at any value):
 *   SS_CP_PD: the period-doubled cycle (b->k * 2 returns a period), shot at
 *     lambda_PD +- offset from the cycle there plus or minus a small multiple
 *     of the eigenvector of its multiplier nearest -1 (the section map's);
 *   SS_CP_STAB_REAL (a multiplier +1 that is not a fold: a branch point):
 *     the cycle of the other branch, shot at lambda_BP +- offset from the
 *     cycle there along the eigenvector of that multiplier.
 * A cycle that converges back onto b's own (its section state within the
 * orbit's scale times 10 tol of b's cycle there) does not count.  On SS_OK
 * *q are the parameters at the start, *out the start cycle (free it with
 * ss_orbit_free), *dir the side (+1, -1) it lies on, the way the new branch
 * first runs, and *primary the period of b's cycle at lambda (s).
 * SS_EINVAL for a special point of another kind (the message names the kinds
 * accepted), SS_ENOTFOUND when no cycle other than b's was found. */
typedef struct ss_switch_opts {
  double offset;   /* the parameter's step off the point, as a fraction of the
                      branch's step there (0.25; tried x1, x4, x0.25, both sides) */
  double amp;      /* the perturbation's size, as a fraction of the cycle's range of
                      each coordinate (1e-2; tried x1, x3, x0.3) */
  double tol;      /* shooting tolerance (1e-6) */
} ss_switch_opts;
void ss_switch_opts_default(ss_switch_opts *o);
int ss_cycle_switch_start(const ss_params *p, const ss_cycle_branch *b, int i,
                          const ss_switch_opts *o, const volatile sig_atomic_t *stop,
                          ss_params *q, ss_orbit *out, int *dir, double *primary,
                          ss_error *err);

/* Names each change of the event sequence (SS_CP_EVENTS) of b: the cycles on
 * both sides of it are shot directly (from the branch's points before and
 * after, bisecting in the parameter until the two sides are within rel_width
 * of |lambda| apart, 1e-7 when 0), their event sequences compared wheel by
 * wheel (SS_NSB_*), their multipliers and stability recorded, the special
 * point's nsb fields filled.  p: the parameters b was continued with.  A
 * change that is a new mode on the section (the branch re-shot there) or
 * whose sides do not converge stays SS_NSB_NONE with nsb_what saying why.
 * Returns SS_OK (b->named = 1), SS_EINTR when stopped (then no point is
 * named, b->named = -1). */
int ss_cycle_branch_classify(const ss_params *p, ss_cycle_branch *b, double rel_width,
                             const volatile sig_atomic_t *stop, ss_error *err);
/* The same for a branch of a description's cycles (ss_sys_cycle_continue): d the drive it
 * was continued on (its parameter b->pname set at each value shot), p the settings it was
 * continued with; the wheels are its first two contacts. */
int ss_sys_cycle_branch_classify(const ss_drive *d, const ss_params *p, ss_cycle_branch *b,
                                 double rel_width, const volatile sig_atomic_t *stop,
                                 ss_error *err);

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
 *     small cycle is stable, a supercritical Hopf point), the lowest p1 of a
 *     stable stick-slip cycle (one with a stick phase), the interval where a
 *     cycle without stick is stable (an oscillation of the sliding drive, not
 *     stick-slip), the lowest fold of cycles, and the hysteresis band Hopf -
 *     the stable stick-slip onset (negative when the stable stick-slip cycles
 *     begin above the Hopf point: no hysteresis there);
 *   where the drive's last stable state below stick-slip ends without a
 *     stable stick-slip cycle of the branch there, what it does just above
 *     (probed by transients: irregular stick-slip, a cycle of another branch).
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
  int probes;         /* at most this many transients probe how stick-slip
                         begins (ss_onset_point.onset; 8, 0: none) */
  const volatile sig_atomic_t *stop;
  ss_progress_fn progress; /* (NULL) rows done of the curve's rows, calling thread */
  void *user;
  const struct ss_onset_halt *halt; /* (NULL) the replay of an interrupted curve (save):
                                       ss_onset_curve's n2 rows, ss_onset_at's one row,
                                       each stopped where it stopped then */
  const struct ss_onset_chart_halt *chart_halt; /* (NULL) the same for the curves of
                                       ss_onset_chart_compute (bif2.h) */
} ss_onset_opts;

void ss_onset_opts_default(ss_onset_opts *o);

/* How stick-slip begins where the drive leaves its last stable state below it
 * (rolling at the Hopf point, or the stable oscillation without stick at its
 * upper end): what the drive does just above (ss_onset_point.onset). */
enum {
  SS_ONSET_UNKNOWN = 0,   /* not determined (the probe failed or was stopped) */
  SS_ONSET_CYCLE = 1,     /* a stable stick-slip cycle of the branch exists there
                             (stick_min <= onset_at): no probe needed */
  SS_ONSET_IRREGULAR = 2, /* irregular stick-slip motion: no stable cycle */
  SS_ONSET_OTHER = 3,     /* a stable stick-slip cycle of another branch */
  SS_ONSET_SLIDING = 4,   /* a stable cycle without stick of another branch */
  SS_ONSET_STEADY = 5,    /* the motion settles to a steady state */
  SS_ONSET_UNSETTLED = 6  /* a small motion still drifting after the transients */
};

/* Where a row of the onset stopped (Ctrl-C), so that a replay stops it there
 * again (ss_onset_opts.halt) and computes the same row: */
enum {
  SS_OH_ALL = 0,    /* not stopped: the row ran to its end */
  SS_OH_NONE = 1,   /* nothing computed (not started, or stopped in the Hopf search) */
  SS_OH_BRANCH = 2, /* the Hopf point and the first `cycles` cycles of its branch
                       (0: the Hopf point alone) */
  SS_OH_MORE = 3,   /* the whole branch (`cycles`), and the first `more` cycles of the
                       branch followed on beyond the margin (0: none yet) */
  SS_OH_PROBES = 4  /* the branches, and the first `probes` probes above the onset */
};
typedef struct ss_onset_halt {
  int stage;     /* SS_OH_* */
  size_t cycles, more;
  int probes;
} ss_onset_halt;
/* "all", "none", "N" (BRANCH), "N+M" (MORE), "N+Mp K" as "N+MpK" or "NpK" (PROBES);
 * ss_onset_halt_parse reads it back (0, or -1 when it is none of these). */
void ss_onset_halt_format(const ss_onset_halt *h, char *buf, size_t size);
int ss_onset_halt_parse(const char *text, ss_onset_halt *h);

typedef struct ss_onset_point {
  double x2;          /* p2's value */
  int status;         /* SS_OK, or why the row has no result (msg) */
  char msg[512];
  double hopf;        /* p1 at the Hopf point (NaN: none in the range) */
  double hopf_freq;   /* Hz */
  int subcritical;    /* 1: the small cycle lies where the steady state is
                         stable (unstable cycle, hysteresis possible); 0: supercritical */
  double stable_min;  /* lowest p1 of a stable cycle on the branch, with or
                         without stick (NaN: none) */
  int stable_kind;    /* what bounds it: SS_CP_* or 0 for the Hopf point itself */
  double stable_period; /* s, the cycle there */
  int stable_sticks[2]; /* stick entries a period of each wheel there */
  double stick_min;   /* lowest p1 of a stable stick-slip cycle (a cycle with a
                         stick phase) on the branch (NaN: none) */
  int stick_kind;     /* what bounds it: SS_CP_* (SS_CP_EVENTS: a stable cycle
                         starts sticking there), -1 the branch's last point */
  double stick_period; /* s, the cycle there */
  /* the stable oscillation of the sliding drive: a cycle of the branch without
   * stick, stable for p1 in [slide_lo, slide_hi] (the stable small cycle of a
   * supercritical Hopf point); NaN when the branch has none */
  double slide_lo, slide_hi;
  int slide_kind;     /* what ends it at slide_hi: SS_CP_* (SS_CP_EVENTS: it
                         starts sticking, and is a stick-slip cycle above),
                         -1 the branch's end */
  double fold;        /* lowest fold of cycles (NaN: none) */
  double fold_period; /* s */
  double band;        /* hopf - stick_min: the hysteresis band, where stable
                         rolling and stable stick-slip coexist (negative: the
                         branch's stable stick-slip begins above the Hopf point;
                         NaN: no stable stick-slip cycle on the branch) */
  /* how stick-slip begins: where the last stable state below it ends
   * (onset_at: the Hopf point, or slide_hi), and what the drive does just
   * above: SS_ONSET_CYCLE when the branch has a stable stick-slip cycle there;
   * otherwise attractors probed at onset_at + k * 0.2% (k = 1 .. 8, each
   * from the previous one's end, the first from the oscillation's state or
   * from eq 19) until two in a row are stable stick-slip cycles of one
   * family: IRREGULAR when a probe below them is irregular or they reach
   * cycles that do not continue into each other */
  int onset;          /* SS_ONSET_* (see probe_onset in ana_onset.c) */
  double onset_at;
  double probe_at;    /* p1 of the first probe (NaN: none) */
  int probe_n;        /* probes below periodic stick-slip */
  double probe_w1_min, probe_w1_max; /* rad/s, w1 over those probes' attractors */
  double periodic_from; /* the first of two probes in a row on stable stick-slip
                           cycles of one family (NaN: none up to probe_to) */
  double periodic_period; /* s, that cycle */
  double probe_to;    /* the last value probed */
  int reached;        /* the branch came back above the Hopf point by margin */
  size_t npoints;     /* cycles on the branch */
  char end[640];      /* why the branch ended */
  ss_stats st;        /* integrator statistics of the row */
  ss_onset_halt halt; /* where it stopped (SS_OH_ALL: it did not) */
} ss_onset_point;

typedef struct ss_onset {
  const ss_param_info *p1, *p2;
  int n;
  ss_onset_point *pt; /* owned */
  ss_stats st;        /* integrator statistics of all rows */
} ss_onset;

/* p1 and p2 real-valued parameters that ss_branch_steady accepts (p1 != p2),
 * n2 >= 1.  Returns SS_OK (rows that failed carry their status and message),
 * SS_EINVAL for bad input, SS_EINTR when stopped (rows done are kept; a row
 * stopped midway keeps what the part of its branch computed shows, with
 * status SS_EINTR and reached 0).  Free with ss_onset_free always. */
int ss_onset_curve(const ss_params *p, const ss_param_info *p1, const ss_param_info *p2,
                   double from2, double to2, int n2, const ss_onset_opts *o, ss_onset *out,
                   ss_error *err);
/* One row: the same for p as it is (out->x2 is left NaN); *branch (may be
 * NULL) receives the branch of cycles (free it with ss_cycle_branch_free). */
int ss_onset_at(const ss_params *p, const ss_param_info *p1, const ss_onset_opts *o,
                ss_onset_point *out, ss_cycle_branch *branch, ss_error *err);
void ss_onset_free(ss_onset *o);
/* One row on a drive description d (its parameters p1 and, for the caller's
 * curve, any other set in d): the lowest Hopf point in [from1, to1] where a
 * steady state loses stability as p1 increases (ss_system_hopf), the branch
 * of cycles from it (ss_sys_orbit_from_hopf, ss_sys_cycle_continue with oo's
 * series and o->branch) until margin |p1| above the Hopf point, and from
 * it, as ss_onset_at: the lowest stable cycle, the lowest stable stick-slip
 * cycle, the folds, the interval of a stable cycle without stick and the
 * band.  The probes by transients are the paper's drive's so far: onset is
 * SS_ONSET_CYCLE when the branch has a stable stick-slip cycle at the Hopf
 * point, else SS_ONSET_UNKNOWN; the margin_max extension is not made. */
int ss_sys_onset_at(const ss_drive *d, const char *p1, const ss_params *p,
                    const ss_orbit_opts *oo, const ss_onset_opts *o, double from1, double to1,
                    ss_onset_point *out, ss_cycle_branch *branch, ss_error *err);
/* "stick-slip cycle", "irregular", "cycle off the branch", "cycle without
 * stick", "steady", "unsettled" or "unknown" for SS_ONSET_*. */
const char *ss_onset_kind_name(int k);
/* The row in words (p1 its PARAM1): the oscillation without stick and the
 * interval where it is stable, how stick-slip begins (a stable cycle and the
 * band, or irregular motion and where it becomes periodic), the branch's own
 * stable stick-slip.  The command, the files, the figure and the report use
 * it, so that they say the same. */
void ss_onset_describe(const ss_onset_point *r, const ss_param_info *p1, char *buf,
                       size_t size);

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
  double max_dx;           /* largest step in x / X (0.01; a two-parameter curve's 2 max_dx) */
  int min_points2;         /* a two-parameter curve across p2's whole range [from2, to2] has at
                              least this many points: its step in p2 / X2 is at most that
                              range's 1 / (min_points2 - 1) (0: no such bound) */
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

/* Whether steady states can be continued in pi (a vehicle, motor or friction
 * parameter, not a choice): SS_OK, or SS_EINVAL with the message that names
 * the accepted ones.  Completion offers only those. */
int ss_branch_param_ok(const ss_param_info *pi, ss_error *err);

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

#endif
