/* stickslip analysis layer, sweeps and stability maps over one or two parameters (threaded), the
 * stability boundaries and folds found on them.
 *
 * Units are SI throughout (N, m, s, rad, Nm, Hz).  Nothing here prints: every
 * function returns an SS_* status and fills an ss_error; results are plain
 * data.  stickslip/analysis.h includes this header with the others. */
#ifndef STICKSLIP_SWEEP_H
#define STICKSLIP_SWEEP_H

#include <signal.h>
#include <stddef.h>

#include "stickslip/steady.h"
#include "stickslip/orbit.h"

/* ---- 4. Sweeps and stability maps ------------------------------------------ */

#define SS_SWEEP_MAX_SERIES 8
#define SS_SWEEP_MAX_PEAKS 10000
#define SS_SWEEP_PEAKS_SPAN 10 /* the peaks' run: at most this many t_end */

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
  /* an orbit diagram (needs the transient): the maxima of series `peaks` on
   * the attractor, found on the integrator's dense output (ss_run_reversals)
   * in the run that continues the transient of t_end, until peaks_returns of
   * them or t_end * SS_SWEEP_PEAKS_SPAN s more (a state at rest has none) */
  const ss_series_info *peaks; /* NULL: none */
  int peaks_returns;          /* K >= 1 (SS_SWEEP_MAX_PEAKS at most; default 64) */
  ss_quantity peaks_qty;      /* on a description: peaks' quantity (ss_sys_run_peaks) */
  /* A drive description (NULL: the paper's drive of base; borrowed, for the
   * run).  Then p1 and p2 are the description's parameters by name
   * (ss_sweep_drive_param: "axle.c", an alias "M0"), each point's states are
   * ss_system_steady_all's (kind by the contacts' modes, branch NONE, s the
   * first part's slip; tracked and sigma as for the paper's drive), its
   * transient ss_sys_simulate's from the description's rolling state, the
   * series (ss_sweep_drive_series: the description's names, "w.wheel1",
   * "axle.M") evaluated by drive_series on the run's output points, stick
   * fractions of its first two contacts (on the output points), the period
   * the mean time between the first contact's stick entries after t_settle
   * (three at least; converged when every interval is within 1e-3 of it),
   * the peaks those of peaks_qty (ss_sys_run_peaks, continuing the
   * transient), no boundary search.  The text is what the files record (ss_drive_write),
   * name what the tables say. */
  const ss_drive *drive;
  const char *drive_text;     /* borrowed; NULL for the paper's drive */
  char drive_name[64];
  double (*drive_series)(const void *ctx, int j, const ss_run *run, size_t k);
  const void *drive_ctx;
  /* execution */
  int threads;                /* 0: all online cores */
  int shard_k, shard_n;       /* compute part k (0-based) of n (1 part: 0, 1) */
  /* NULL: every point of the shard; else one flag per point of the shard:
   * only those flagged are computed, the others are left as a stop leaves
   * them (the points an interrupted sweep computed, computed again) */
  const unsigned char *only;
  void (*progress)(void *user, size_t done, size_t total); /* calling thread */
  void *user;
  const volatile sig_atomic_t *stop; /* may be NULL */
} ss_sweep_spec;

/* Fills spec with defaults: base = paper parameters, no parameter chosen,
 * n1 = n2 = 1, track LARGEST_SLIP, no transient (t_end 10, t_settle 5,
 * series w1 and Mshaft), threads 0, shard 0 of 1, no callbacks. */
void ss_sweep_spec_default(ss_sweep_spec *spec);

/* The table entry of a description's parameter or series by name, for
 * ss_sweep_spec.p1, p2 and series: interned (the same name and unit give
 * the same pointer for the program's life; static storage, at most 256
 * of each), NULL when full.  Only name, symbol (the name) and unit are
 * filled; the range is the description's (ss_drive_set checks it). */
const ss_param_info *ss_sweep_drive_param(const char *name, const char *unit);
const ss_series_info *ss_sweep_drive_series(const char *name, const char *unit);
/* The unit of a description's series by its name's form (w.X rad/s, X.twist
 * rad, X.M and X.Mt Nm, X.s m/s, X.tau and X.mode none, Wm Wf Dslip Ekin
 * Epot J, t s). */
const char *ss_sweep_drive_series_unit(const char *name);

/* The orbit diagram of a description's point: the maxima of q (in time
 * order, at most K of them, into *peaks, malloc'd, *n of them) on the
 * integrator's dense output of sys from start, found by sampling each step
 * and refining each bracketed maximum by golden sections (so independent of
 * any output step; the run's first and last points are no maxima), run in
 * pieces of `piece` s until K maxima or `pieces` pieces.  SS_EINTR when
 * stopped (nothing kept); another status keeps the maxima found. */
int ss_sys_run_peaks(const ss_system *sys, const ss_params *p, const ss_sys_state *start,
                     const ss_quantity *q, double piece, int pieces, int K,
                     const volatile sig_atomic_t *stop, double **peaks, int *n, ss_error *err);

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
 * msg_full, a pointer, and no peaks were recorded: another pointer). */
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
  /* the orbit diagram's maxima (spec.peaks): npeaks values in time order
   * (NULL when none); owned (freed by ss_sweep_result_free) */
  int npeaks;
  double *peaks;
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
 * returned (the result is still filled).  With `only`, SS_OK when every
 * flagged point was computed (partial when some are not flagged).  A point
 * whose own search or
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

#endif
