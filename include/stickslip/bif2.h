/* stickslip analysis layer, bifurcations of the stick-slip cycles continued in two parameters:
 * folds of cycles (LPC), Neimark-Sacker points (NS) and period doublings (PD) as curves, on
 * the section map of the shooting (orbit.h) with its saltation multipliers.
 *
 * Units are SI throughout.  Nothing here prints: every function returns an SS_* status and
 * fills an ss_error; results are plain data.  stickslip/analysis.h includes this header. */
#ifndef STICKSLIP_BIF2_H
#define STICKSLIP_BIF2_H

#include <signal.h>
#include <stddef.h>

#include "stickslip/branch.h"

/* ---- 3e. The section map and its derivatives ----------------------------------------------
 * P(x; p1, p2): from a state x on the section (the free reduced coordinates of orbit.h: the
 * twists and rates but for the section wheel's rate and the rates of wheels stuck there) k
 * returns later.  A = dP/dx from the variational equations with a saltation matrix at every
 * event (the projected section map, no trivial multiplier); dP/dp from the sim layer's
 * forward parameter sensitivities (ss_integrator_set_param_sens: S' = J S + df/dp, through
 * every event), with the seam's central differences of the shooting (dparam_jobs and
 * dparam_finish in ana_bif2.c) for a parameter without an analytic derivative; dA/dp and
 * dA/dx (second derivatives) by differences of A, the monodromy at shifted x and p. */
typedef struct ss_cmap {
  int n;                        /* free coordinates */
  int idx[SS_ORBIT_NRED];       /* which reduced coordinates they are */
  double x1[SS_ORBIT_NRED];     /* P(x): the free coordinates after k returns */
  double A[SS_ORBIT_NRED * SS_ORBIT_NRED]; /* dP/dx, n x n row-major */
  double dP[2][SS_ORBIT_NRED];  /* dP/dp1, dP/dp2 (when asked): the sim layer's forward
                                   parameter sensitivities through the events (sens = 1), or
                                   the seam's differences for a parameter without them */
  double dP_fd[2][SS_ORBIT_NRED]; /* the seam's central differences, for checks */
  int sens;
  double period;                /* s */
  int nstick[2], nevents;       /* the event sequence of the pass (arming left out) */
  double z1_lo, z1_hi;          /* rad/s, z1's range over the pass (at the steps' ends) */
  int same_modes;               /* the return arrives in the section state's modes */
} ss_cmap;

/* Evaluates the map of the k-return orbit through s0 (a state on sec) for the parameters p
 * with p1, p2 (NULL: not varied) at x (n free coordinates in the order of out->idx; NULL:
 * s0's own); dparam: also dP/dp1 and dP/dp2 (the sensitivities, and the central
 * differences of relative step 1e-4 in dP_fd).  SS_ENOTFOUND when no return within the
 * orbit options' t_return_max. */
int ss_cmap_eval(const ss_params *p, const ss_param_info *p1, const ss_param_info *p2,
                 const ss_sim_state *s0, const ss_section *sec, int k, const double *x,
                 int dparam, ss_cmap *out, ss_error *err);

/* The same on a drive description d (constant speed, no controller), p1 and p2 its
 * parameters by name (both needed), s0 a state of d on sec in its layout, x the free
 * coordinates (NULL: s0's own), p the solver's settings; the reduction and the
 * sensitivities as ss_sys_c2c_continue (below) has them: sens = 1 when both parameters have
 * them (links' k and c, motors' M0 and Km, a contact's load), else dP is dP_fd. */
int ss_sys_cmap_eval(const ss_drive *d, const char *p1, const char *p2, const ss_params *p,
                     const ss_sys_state *s0, const ss_section *sec, int k, const double *x,
                     int dparam, ss_cmap *out, ss_error *err);

/* ---- 3f. Curves of cycle bifurcations ---------------------------------------------------------
 * Defining systems on the section map, in the unknowns (x, p1, p2), by Newton with a
 * pseudo-arclength condition (scaled coordinates: x by the coordinates' ranges on the start
 * cycle, p1 and p2 by the curve's ranges):
 *   LPC:  P(x) - x = 0,  g = 0 for the bordered system [[A - I, b], [c^T, 0]] [v; g] = [0; 1]
 *         (b, c the left and right null vectors of A - I at the last point);
 *   PD:   the same with A + I;
 *   NS:   P(x) - x = 0,  |mu|^2 - 1 = 0 for the complex pair mu = e^(+-i theta) of A followed
 *         from point to point (theta, the angle, reported).
 * The fixed point's parameter columns are the sensitivities' dP/dp (3e); the multiplier
 * condition's x columns are differences of A (second derivatives of P by differences of the
 * monodromy), its parameter columns differences of A at p +- h (h = 1e-4 of p; 1e-6 when the
 * start does not converge with that and both parameters have the sensitivities: the narrow
 * windows of the irregular region need the small one); computed at a point's first corrector
 * iteration and reused (a chord) for the others.  The event sequence may change along a curve (a stick phase appearing: the map is
 * continuous there and the curve goes on); the wheels' modes on the section may not (the
 * curve ends, saying so). */
enum { SS_C2C_LPC = 1, SS_C2C_NS = 2, SS_C2C_PD = 3 };

/* Codimension-two points (and other points) named along a curve. */
enum {
  SS_C2S_R1 = 1,      /* 1:1 resonance: the NS pair meets at +1 (the NS curve ends on an LPC
                         curve); on an LPC curve, a second multiplier at +1 there */
  SS_C2S_R2 = 2,      /* 1:2 resonance: the NS pair meets at -1 (ends on a PD curve) */
  SS_C2S_R3 = 3,      /* 1:3 resonance: theta = 2 pi / 3 */
  SS_C2S_R4 = 4,      /* 1:4 resonance: theta = pi / 2 */
  SS_C2S_LPNS = 5,    /* fold-Neimark-Sacker: a complex pair of the other multipliers on the
                         unit circle (an LPC curve meets an NS curve) */
  SS_C2S_LPPD = 6,    /* fold-flip: another multiplier at -1 */
  SS_C2S_CUSP = 7,    /* PD curve: another multiplier at -1 */
  SS_C2S_NSNS = 8,    /* double NS, or NS with another complex pair */
  SS_C2S_HOPF = 9,    /* the cycle shrinks to the steady state: the curve meets the Hopf
                         curve (a generalised Hopf point for LPC) */
  SS_C2S_EVENTS = 10  /* the event sequence changes (a stick phase appears or vanishes) */
};

enum {
  SS_C2E_LIMIT2 = 0,  /* p2 reached the end of its range (the point solved there) */
  SS_C2E_LIMIT1 = 1,  /* p1 left its range */
  SS_C2E_STEP = 2,    /* the corrector failed at the smallest step */
  SS_C2E_POINTS = 3,  /* the point limit */
  SS_C2E_MODES = 4,   /* the wheels' modes on the section change */
  SS_C2E_REAL = 5,    /* NS: the pair turned real (a 1:1 or 1:2 point, named) */
  SS_C2E_SMALL = 6,   /* the cycle shrank to the steady state (meets the Hopf curve) */
  SS_C2E_STOP = 7     /* stopped (Ctrl-C) */
};

typedef struct ss_c2c_point {
  double x1, x2;          /* p1, p2 */
  double period;          /* s */
  double mu_re, mu_im;    /* the critical multiplier (LPC +1, PD -1, NS e^(i theta), Im > 0) */
  double theta;           /* rad, NS: the pair's angle; LPC 0, PD pi */
  double g;               /* the multiplier condition's residual there */
  double z1_lo, z1_hi;    /* rad/s, range of z1 = w1 - v/r on the cycle */
  int nstick[2], nevents; /* the event sequence of one period */
  int nmult;              /* the free coordinates' multipliers (of A), by modulus */
  double mult_re[SS_ORBIT_NRED], mult_im[SS_ORBIT_NRED];
  int n_out;              /* multipliers outside the unit circle, the critical ones left out */
  ss_sim_state x0;        /* the state on the section (the paper's drive) */
  ss_sys_state sys_x0;    /* the same on a description (ss_sys_c2c_continue; x0 is then 0) */
  ss_section section;     /* the section it lies on, and its returns a period (the curve's
                             start's, until the wheels' modes there change: then a new level) */
  int k;
} ss_c2c_point;

typedef struct ss_c2c_special {
  int kind;               /* SS_C2S_* */
  size_t point;           /* between points point-1 and point (of the curve as stored) */
  double x1, x2;          /* located (by the secant rule on the two points' test values) */
  char what[200];
} ss_c2c_special;

#define SS_C2C_MAX_SPECIAL 32

typedef struct ss_c2c_curve {
  int kind;               /* SS_C2C_* */
  const ss_param_info *p1, *p2;
  ss_section section;
  int k;
  size_t n;
  ss_c2c_point *pt;       /* owned; ordered by increasing p2 at the ends */
  int start;              /* index of the start point */
  int nspecial;
  ss_c2c_special special[SS_C2C_MAX_SPECIAL];
  int end[2];             /* SS_C2E_* at pt[0] and pt[n-1] */
  char end_what[2][200];
  int newton_iters, passes; /* corrector iterations and section-map passes in all */
  int stopped;            /* 1 when a walk was stopped (Ctrl-C, or stop_after) */
  size_t walked[2];       /* points after the start the first walk (along the start's
                             tangent) and the second took: what stop_after replays */
  int walk_end[2];        /* SS_C2E_* of the first and the second walk (SS_C2E_STOP: that
                             walk was stopped; the others it ran to its end) */
  ss_stats st;
} ss_c2c_curve;

typedef struct ss_c2c_opts {
  double from1, to1;      /* p1's range (NaN: its table range) */
  double from2, to2;      /* p2's range (both needed) */
  double ds, ds_min, ds_max; /* arclength steps in the scaled coordinates (0.02, 1e-4, 0.04) */
  int max_points;         /* both directions together (200) */
  double tol;             /* the fixed point: every scaled residual below (1e-6) */
  double gtol;            /* the multiplier condition (1e-6) */
  int max_iter;           /* corrector iterations a point (6) */
  double start_shift;     /* the start's p1 may move at most this (relative to |p1|) from the
                             located point given (1e-3): else it is refused */
  double amp_min;         /* rad/s: a z1 range below ends the curve (SS_C2E_SMALL) (1e-4) */
  int threads;            /* the Jacobian's passes on this many threads (2; 1: none) */
  const volatile sig_atomic_t *stop;
  ss_progress_fn progress; /* points done of max_points, calling thread (NULL) */
  void *user;
  int stop_after[2];      /* (-1: none) the first and the second walk stop as Ctrl-C stops
                             them once they hold this many points (ss_c2c_curve.walked of an
                             interrupted curve: its replay, save) */
} ss_c2c_opts;

void ss_c2c_opts_default(ss_c2c_opts *o);

/* The curve of kind through the located special point of a one-parameter branch: s0 a cycle
 * state on sec (a branch point next to it) at the parameters p, p1's value x1 the located
 * value (the branch's special point), p2 p's value.  First the defining system at fixed p2
 * from there (Newton in x and p1): refused with SS_ENOTFOUND ("not a ...") when it does not
 * converge, when p1 moves by more than start_shift, or when the multiplier condition is met
 * by no multiplier of that kind (a start that is not such a bifurcation).  Then continued
 * both ways.  Free with ss_c2c_free always. */
int ss_c2c_continue(const ss_params *p, const ss_param_info *p1, const ss_param_info *p2,
                    int kind, const ss_sim_state *s0, const ss_section *sec, int k, double x1,
                    const ss_c2c_opts *o, ss_c2c_curve *out, ss_error *err);
void ss_c2c_free(ss_c2c_curve *c);

/* The same on a drive description d (stickslip/drive.h; constant speed, no controller): p1
 * and p2 its parameters by name (ss_drive_find's: axle.c, an alias M0), s0 a cycle state of
 * d on sec (a description's layout, as ss_cycle_point.sys_x0 of ss_sys_cycle_continue's
 * branch) at d's values with p1 = x1; p the solver's settings, friction treatment and
 * gains (ss_system_build_ctl).  Each pass builds the equations at its (p1, p2); the reduced
 * coordinates are the shooting's of the description (at most SS_ORBIT_NRED: a drive of
 * three inertias with two rolling parts' angles, as the paper's; else SS_EINVAL naming
 * the count); dP/dp by the seam's central differences (no sensitivities); the curve's p1
 * and p2 are ss_sweep_drive_param's entries (name and unit), its points' states in sys_x0,
 * nstick the first two contacts'. */
int ss_sys_c2c_continue(const ss_drive *d, const char *p1, const char *p2, const ss_params *p,
                        int kind, const ss_sys_state *s0, const ss_section *sec, int k,
                        double x1, const ss_c2c_opts *o, ss_c2c_curve *out, ss_error *err);

/* The p1 of curve c at p2 = x2 (the point solved on the curve at that p2 from the
 * bracketing points, Newton in x and p1; the one nearest near1 when several); SS_ENOTFOUND
 * when the curve does not reach x2.  *at (may be NULL) receives the point. */
int ss_c2c_at(const ss_params *p, const ss_c2c_curve *c, double x2, double near1,
              const ss_c2c_opts *o, double *x1, ss_c2c_point *at, ss_error *err);

/* "LPC", "NS", "PD"; the special point's short name ("R1", "R2", "R3", "R4", "LPNS", "LPPD",
 * "CP", "NSNS", "GH", "EV"); the end's words. */
const char *ss_c2c_kind_name(int kind);
const char *ss_c2c_special_name(int kind);
const char *ss_c2c_end_name(int end);

/* The cycle branch's special point that starts a curve of kind: SS_CP_FOLD for LPC, SS_CP_NS
 * for NS, SS_CP_PD for PD. */
int ss_c2c_branch_kind(int kind);

/* ---- 3g. The onset of stick-slip from the curves ----------------------------------------------
 * branch onset rebuilt on the curves: a row is a point of each curve at the row's p2, not a
 * branch per row.  One branch of cycles is continued (ss_onset_at) at p's own p2 (clamped into
 * the range); from its located points the fold of cycles (the lowest fold) and the
 * Neimark-Sacker point that bounds its stable stick-slip cycles are continued over [from2, to2]
 * (ss_c2c_continue, the two curves side by side on two threads).  Each row: the Hopf point of
 * the steady state at its p2 and its criticality (ss_orbit_from_hopf, as ss_onset_at), the
 * fold and the NS point solved on their curves at that p2 (ss_c2c_at); the stable stick-slip
 * cycles begin at the NS point where the NS curve is, and, beyond the 1:1 point where the NS
 * curve ends on the fold curve, at the fold (the upper branch from the fold is stable there);
 * band = Hopf - that; where stick-slip begins above the Hopf point the probes of ss_onset_at
 * (o->probes) say what the drive does.  Not from the curves: the oscillation without stick of a
 * supercritical Hopf point (slide_lo, slide_hi stay NaN). */
/* Where an interrupted chart stopped, so that a replay (save: branch onset ... curves stop
 * ...) stops it there again (ss_onset_opts.chart_halt) and keeps the same curves and rows; the
 * rows' own halts are ss_onset_point.halt (SS_OH_ALL, SS_OH_NONE: not computed, SS_OH_PROBES
 * with cycles 0: stopped after that many probes), replayed by ss_onset_opts.halt. */
enum {
  SS_OCH_ALL = 0,         /* the curves ran to their ends */
  SS_OCH_NONE = 1,        /* stopped before the curves (in the start branch): nothing kept */
  SS_OCH_CURVES = 2       /* stopped within the curves (walked): the rows not computed */
};
typedef struct ss_onset_chart_halt {
  int stage;              /* SS_OCH_* */
  int walked[2][2];       /* CURVES: the fold curve's [0] and the NS curve's [1] first and second
                             walk, the points each had when it stopped (-1: ran to its end) */
} ss_onset_chart_halt;

typedef struct ss_onset_chart {
  ss_onset rows;          /* the table (p1, p2, n, pt) */
  double start2;          /* p2 of the branch the curves start from */
  int have_lpc, have_ns;
  ss_c2c_curve lpc, ns;   /* owned (when have_*) */
  double r1_x2;           /* p2 where the NS curve ends on the fold curve (NaN: it does not) */
  int r1_side;            /* +1: beyond r1_x2 upwards in p2 the fold bounds; -1 downwards */
  char why_lpc[200], why_ns[200]; /* why a curve is missing */
  double wall_curves, wall_rows; /* s */
  ss_stats st;
  ss_onset_chart_halt halt; /* where the curves stopped (SS_OCH_ALL: they did not) */
} ss_onset_chart;

/* The Hopf curve drawn with the chart (ss_branch_bif2 over the chart's p2 range, n2 = 2) is
 * continued with ss_branch_opts.min_points2 = SS_ONSET_CHART_HOPF_POINTS: at least that many
 * of its own points across the range, as the fold and NS curves have over a range of 10000
 * Nms/rad (the default steps give 39 over Km -14000 .. -4000). */
#define SS_ONSET_CHART_HOPF_POINTS 50

int ss_onset_chart_compute(const ss_params *p, const ss_param_info *p1, const ss_param_info *p2,
                           double from2, double to2, int n2, const ss_onset_opts *o,
                           const ss_c2c_opts *co, ss_onset_chart *out, ss_error *err);
void ss_onset_chart_free(ss_onset_chart *c);

#endif
