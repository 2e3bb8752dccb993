/* stickslip analysis layer, attractors: which attractor a start state
 * reaches (identified by its cycle found by shooting, or the steady state, or
 * "irregular"), sweeps that follow the attractor of the previous point up and
 * down a parameter (hysteresis), and basins: a grid of start states over two
 * coordinates, each point classified, the attractors grouped into categories.
 *
 * Part of the analysis layer (it links into the same library and prints
 * nothing); a header of its own so that it can grow without touching
 * analysis.h.  Units are SI. */
#ifndef STICKSLIP_ATTRACTOR_H
#define STICKSLIP_ATTRACTOR_H

#include <signal.h>
#include <stddef.h>

#include "stickslip/analysis.h"

/* What a start state reaches. */
enum {
  SS_ATT_NONE = 0,      /* not computed (stopped first) */
  SS_ATT_STEADY = 1,    /* a steady state (rolling with creep, or stuck) */
  SS_ATT_CYCLE = 2,     /* a stable periodic orbit */
  SS_ATT_IRREGULAR = 3, /* neither: a motion of finite amplitude that stays off
                           every stable periodic orbit shooting finds */
  SS_ATT_FAILED = 4,    /* the transient or the search failed (msg says why) */
  SS_ATT_UNSETTLED = 5  /* a motion of small amplitude (w1 varies by less than
                           irregular_amp) still drifting after the retries: e.g.
                           just past a Hopf point, where it grows very slowly */
};

typedef struct ss_attractor_opts {
  double t_transient; /* s, transient from the start before the search (5) */
  int retries;        /* when shooting finds an unstable cycle (the motion was
                         near it, not on an attractor), a stable cycle the
                         motion is not on (see tol_on), or an irregular motion
                         with no positive Lyapunov exponent, the transient is
                         continued by t_transient and the search repeated, up
                         to this many times (2); then the verdict is IRREGULAR
                         (or UNSETTLED) */
  double tol_on;      /* rad/s: the motion is on a stable cycle shooting found
                         when w1's extremes over max(3 periods, 0.3 s) from the
                         transient's end are within this of the cycle's (0.05):
                         Newton can land on a cycle other than the one the
                         motion is near */
  double irregular_amp; /* rad/s: below this range of w1 a motion that does not
                           settle is UNSETTLED, not IRREGULAR (0.05) */
  ss_orbit_opts orbit;/* the search from the transient's end (ss_orbit_find) */
  /* two attractors are the same when of one kind and: cycles, periods within
   * tol_period relative (or in a ratio of 2, 3 or 4 within it: one orbit
   * found as a cycle of k and of n k returns) and w1's extremes within tol_w;
   * steady states,
   * slips within tol_s; irregular (unsettled) motions always */
  double tol_period;  /* (1e-3) */
  double tol_w;       /* rad/s (0.02) */
  double tol_s;       /* m/s (1e-5) */
} ss_attractor_opts;

void ss_attractor_opts_default(ss_attractor_opts *o);

typedef struct ss_attractor {
  int kind;           /* SS_ATT_* */
  int status;         /* SS_OK, or the error of kind FAILED / SS_EINTR */
  /* the cycle (kind CYCLE; NaN / 0 otherwise) */
  double period, freq;/* s, Hz */
  int k;              /* section returns per period */
  double mu_max;      /* largest free Floquet multiplier's modulus */
  int nstick[2];      /* stick entries of each wheel a period */
  /* w1 and the axle torque on the attractor: the cycle's exact extremes; for
   * a steady state its value; for an irregular motion the range over the
   * second half of the last transient (on its output grid) */
  double w1_min, w1_max;         /* rad/s */
  double Mshaft_min, Mshaft_max; /* Nm */
  /* the steady state (kind STEADY): the equilibrium nearest to where the
   * motion settled (ss_equilibria_find), its slip and kind (SS_EQ_*) */
  double slip;        /* m/s */
  int eq_kind;
  /* irregular: the largest Lyapunov exponent of the section returns (1/s,
   * NaN when not estimated) and the period and largest multiplier of the
   * unstable cycle shooting found inside the motion (NaN when none) */
  double lyapunov;
  double unstable_period, unstable_mu;
  ss_sim_state end;   /* where a following point starts (t = 0): the cycle's
                         section state, else the end of the transient */
  double t_sim;       /* s simulated in transients (shooting not counted) */
  char msg[160];      /* why it failed ("" otherwise) */
  /* A description's attractor (ss_sys_attractor_find; 0 on the paper's
   * drive): the steady states it settles to, bit i for state i + 1 of
   * ss_system_steady_all's list (equilibria's numbers; a drive of parts that
   * nothing couples settles to one state of each), and a cycle's stick
   * entries per period of each of its nc contacts (nstick[0..1] the first
   * two's).  w1 and Mshaft above are then the two quantities the caller
   * names (an inertia's rate, a shaft's torque). */
  unsigned eq_set;
  int nc;
  int nstick_c[SS_SYS_NC_MAX];
  ss_sys_state sys_end; /* end on any drive (a description's follow: its layout;
                           w1 and Mshaft are then the quantities ss_follow_spec's
                           col_w and col_m name, nstick the first two contacts',
                           slip contact 1's) */
} ss_attractor;

/* The attractor the drive reaches from `start` (NULL: the parameters'
 * initial state, eq 19): a transient of o->t_transient, then ss_orbit_find
 * from its end; a stable cycle is the attractor when the motion is on it
 * (tol_on); a steady verdict is matched to the nearest steady state; an
 * unstable cycle, a stable one the motion is not on, or an irregular motion
 * without a positive Lyapunov exponent make the transient go on (o->retries
 * times) before the motion is called irregular (or unsettled); a failed
 * search does the same (FAILED when every search failed).  Returns SS_OK for
 * every verdict (a failing transient gives kind FAILED with status and msg),
 * SS_EINVAL for bad options, SS_EINTR when stopped. */
int ss_attractor_find(const ss_params *p, const ss_sim_state *start, const ss_attractor_opts *o,
                      const volatile sig_atomic_t *stop, ss_attractor *out, ss_error *err);
/* What tells apart the two uses of a description's finder (a basin's and a
 * following sweep's): which quantities stand for w1 and Mshaft, how a steady
 * verdict finds its state, whether a cycle is reduced. */
enum {
  SS_ATT_MATCH_PARTS = 0, /* each part's nearest state in its contacts' slips
                             (the largest difference): eq_set says which */
  SS_ATT_MATCH_SLIP1 = 1  /* the one state nearest by contact 1's slip */
};
typedef struct ss_sys_attractor_way {
  int q_w, q_m;              /* the quantities of o->orbit.qty whose ranges stand for
                                w1 and Mshaft (names set; q_m < 0: none) */
  int match;                 /* SS_ATT_MATCH_* */
  const ss_sys_steadies *eq; /* the states matched (ss_system_steady_all of sys);
                                NULL: computed when a steady verdict first needs them */
  int reduce;                /* 1: a cycle of k returns that repeats a shorter one is
                                given as that one (a basin's); 0: as shooting found it */
} ss_sys_attractor_way;

/* The same on a drive description's system (ss_system_build; constant
 * speed and no controller, else SS_EINVAL by name, ss_system_need_constant),
 * with p's solver settings: transients by ss_sys_simulate, the search by
 * ss_sys_orbit_find with o->orbit (its qty the series), a steady verdict
 * matched to eq's states as way says, the quantities way names reported as
 * w1 and Mshaft.  out->sys_end receives where a following point starts
 * (t = 0), as ss_attractor.end on the paper's drive.  start NULL: the
 * system's rolling state. */
int ss_sys_attractor_find(const ss_system *sys, const ss_params *p, const ss_sys_state *start,
                          const ss_attractor_opts *o, const ss_sys_attractor_way *way,
                          const volatile sig_atomic_t *stop, ss_attractor *out, ss_error *err);

/* 1 when a and b are the same attractor within o's tolerances (o may be NULL). */
int ss_attractor_same(const ss_attractor *a, const ss_attractor *b, const ss_attractor_opts *o);

/* ---- Following sweeps ------------------------------------------------------- */

enum { SS_FOLLOW_UP = 1, SS_FOLLOW_DOWN = 2, SS_FOLLOW_BOTH = 3 };

typedef struct ss_follow_spec {
  ss_params base;                 /* every other parameter */
  const ss_param_info *param;     /* the swept parameter */
  double from, to;                /* from < to */
  int n;                          /* points, >= 2 */
  int dirs;                       /* SS_FOLLOW_* */
  ss_attractor_opts att;
  int threads;                    /* 0: one per direction (at most 2), else 1 or 2 */
  /* > 0: only the first first[k] points of the k-th direction followed (up
   * before down) are computed, the others are left as a stop leaves them
   * (the points an interrupted follow computed, computed again); 0: all */
  int first[2];
  void (*progress)(void *user, size_t done, size_t total); /* calling thread */
  void *user;
  const volatile sig_atomic_t *stop; /* may be NULL */
  /* A drive description (NULL: the paper's drive of base): the swept
   * parameter is dparam (param NULL), each point's system built with base's
   * friction treatment and integrated with its solver settings, the
   * attractor judged on the series att.orbit.qty (its w1 and Mshaft columns:
   * the first rate of contact 1's inertia and the first shaft torque among
   * them), its steady states ss_system_steady_all's.  The same transients,
   * searches, retries and tolerances as on the paper's drive. */
  const ss_drive *drive;
  const char *dparam;
} ss_follow_spec;

/* spec with defaults: paper parameters, no parameter, n = 2, both directions,
 * ss_attractor_opts_default, threads 0. */
void ss_follow_spec_default(ss_follow_spec *s);

typedef struct ss_follow_point {
  int dir;                        /* SS_FOLLOW_UP or SS_FOLLOW_DOWN */
  int i;                          /* grid index (0 at from) */
  double x;                       /* the parameter's value */
  int done;
  ss_attractor a;
} ss_follow_point;

typedef struct ss_follow_result {
  size_t n;                       /* rows: the up direction's in increasing x,
                                     then the down direction's in decreasing x */
  ss_follow_point *pt;            /* owned */
  size_t done;
  int partial;                    /* stopped early */
} ss_follow_result;

/* Follows the attractor along the grid: up starts at `from` from the
 * parameters' initial state and each next point (larger x) starts from the
 * previous point's attractor (ss_attractor.end); down the same from `to`
 * downwards.  Sequential within a direction; the two directions run on two
 * threads.  A failed point restarts its successor from the initial state.
 * SS_EINTR when stopped (what is done is kept, done < n); with `first`, SS_OK
 * when those points were computed (partial when they are not all). */
int ss_follow_run(const ss_follow_spec *spec, ss_follow_result *out, ss_error *err);
/* Whether two neighbouring points of a direction lie on different
 * attractors: a different kind, or cycles whose periods differ by more than
 * a fifth of the shorter (the 6 Hz and the 40 Hz stick-slip). */
int ss_follow_jump(const ss_attractor *a, const ss_attractor *b);
void ss_follow_result_free(ss_follow_result *r);

/* ---- Basins ----------------------------------------------------------------- */

/* Coordinates of a start state a basin can vary. */
enum {
  SS_BC_W1 = 0,     /* rad/s, absolute rate of wheel 1 */
  SS_BC_W2 = 1,     /* rad/s, wheel 2 */
  SS_BC_WR = 2,     /* rad/s, rotor */
  SS_BC_TWIST = 3,  /* rad, axle twist phi2 - phi1 */
  SS_BC_RTWIST = 4, /* rad, motor shaft twist phir - u phi2 */
  SS_BC_COUNT = 5
};

/* Name ("w1", "w2", "wr", "twist", "rtwist"), unit and a label in pango
 * markup for coordinate c; NULL for an unknown one.  ss_basin_coord_find:
 * -1 when the name is unknown. */
const char *ss_basin_coord_name(int c);
const char *ss_basin_coord_unit(int c);
const char *ss_basin_coord_label(int c);
int ss_basin_coord_find(const char *name);

/* Where the coordinates not on the grid come from. */
enum {
  SS_BASE_INITIAL = 0, /* the parameters' initial state (eq 19) */
  SS_BASE_STEADY = 1,  /* the stable sliding steady state (of largest slip;
                          SS_ENOTFOUND when there is none) */
  SS_BASE_GIVEN = 2    /* the state in ss_basin_spec.given (e.g. a cycle's
                          section state) */
};

/* A coordinate of a description's start state (ss_basin_spec.sys). */
enum { SS_BSC_RATE = 1, SS_BSC_TWIST = 2 };
typedef struct ss_basin_sysc {
  int kind;      /* SS_BSC_RATE: an inertia's absolute rate (rad/s), g (rho + z) of
                    coordinate idx; SS_BSC_TWIST: elastic link idx's twist (rad) */
  int idx;
  double g;      /* RATE: the inertia's gear factor on its coordinate */
  char name[64]; /* its series' name: "w.wheel1", "axle.twist" */
} ss_basin_sysc;

typedef struct ss_basin_spec {
  ss_params base;
  int base_state;             /* SS_BASE_* */
  double given[SS_NY];        /* the base state of SS_BASE_GIVEN */
  int c1, c2;                 /* coordinates (SS_BC_*), different */
  double from1, to1, from2, to2;
  int n1, n2;                 /* >= 1 each; values as in a sweep (both ends) */
  ss_attractor_opts att;
  int threads;                /* 0: all online cores */
  int shard_k, shard_n;       /* part k (0-based) of n of the grid (i1 fastest) */
  /* NULL: every point of the shard; else one flag per point of the shard:
   * only those flagged are computed, the others are left as a stop leaves
   * them (the points an interrupted basin computed, computed again) */
  const unsigned char *only;
  void (*progress)(void *user, size_t done, size_t total);
  void *user;
  const volatile sig_atomic_t *stop;
  /* A drive description's basin (NULL: the paper's drive of base, which then
   * gives only the solver's settings): its system (constant speed, no
   * controller), the grid's coordinates sc[0], sc[1] (c1, c2 unused), the
   * quantities whose ranges the attractors report (qty[0] a rate, qty[1] a
   * torque or kind -1; their names qname) and the drive's name.
   * base_state INITIAL is its rolling state, STEADY its stable sliding
   * steady state (of each part, the largest slip), GIVEN is not taken. */
  const ss_system *sys;
  ss_basin_sysc sc[2];
  ss_quantity qty[2];
  char qname[2][64], qunit[2][16];
  char drive[64];
} ss_basin_spec;

void ss_basin_spec_default(ss_basin_spec *s);

#define SS_BASIN_MAX_CAT 32

/* An attractor found on the grid. */
typedef struct ss_basin_cat {
  int id;                     /* 0 .. ncat-1 in the order: steady states by slip,
                                 cycles by period, irregular, unsettled, failed */
  char label[96];             /* "rolling s = 0.0123 m/s", "cycle T = 0.02560 s" */
  ss_attractor a;             /* the first grid point's (in grid order) of it */
  size_t count;               /* grid points that reach it */
} ss_basin_cat;

typedef struct ss_basin_result {
  int n1, n2;
  size_t total, first, count; /* grid, this shard's first index and size */
  size_t done;
  int partial;
  double x0[SS_NY];           /* the base state (the coordinates off the grid) */
  int *cat;                   /* count entries: category of each point (-1 not
                                 computed); owned */
  ss_attractor *pt;           /* count entries; owned */
  int ncat;
  ss_basin_cat cats[SS_BASIN_MAX_CAT]; /* beyond SS_BASIN_MAX_CAT distinct
                                 attractors the last is "other" */
  /* a description's basin: the base state (the system's layout, sys->dim
   * entries) and the steady states its categories number (owned) */
  double sys_x0[SS_SYS_NY_MAX];
  ss_sys_steadies *eq;
  ss_system *sys;             /* a copy of the spec's system (owned) */
} ss_basin_result;

/* Grid coordinate which (1, 2) of s: its name, unit and a label in pango
 * markup (the paper's ss_basin_coord_*, a description's series name), and
 * its value in the base state of r. */
const char *ss_basin_spec_name(const ss_basin_spec *s, int which);
const char *ss_basin_spec_unit(const ss_basin_spec *s, int which);
const char *ss_basin_spec_label(const ss_basin_spec *s, int which);
double ss_basin_base_value(const ss_basin_spec *s, const ss_basin_result *r, int which);
/* A description's start state of grid point (i1, i2): the base state x0
 * (sys->dim entries) with the two coordinates set: a rate by its
 * coordinate's relative rate, the twists together by the least change of
 * the angles that gives both and keeps every other link's twist.  SS_EINVAL
 * when the links' twists are not independent (a loop). */
int ss_basin_start_sys(const ss_basin_spec *s, const double *x0, int i1, int i2,
                       ss_sys_state *st, ss_error *err);
/* Groups the computed points' attractors of r (pt[i] with a kind, not
 * stopped) into categories as ss_basin_run does (grid order, sp->att's
 * tolerances), orders and labels them, sets cat[] (-1 for the others): the
 * categories of a grid merged from its shards. */
void ss_basin_categorise(const ss_basin_spec *sp, ss_basin_result *r);

/* Value of grid coordinate 1 or 2 (which = 1, 2) at index i. */
double ss_basin_value(const ss_basin_spec *s, int which, int i);

/* The start state of grid point (i1, i2): the base state x0 (of
 * ss_basin_result, or any state) with the two coordinates set; the axle's
 * twist is set before the motor shaft's (whatever the order of c1, c2), and
 * setting the axle's twist keeps the motor shaft's.  Modes from the state
 * (ss_sim_state_from_y). */
void ss_basin_start(const ss_basin_spec *s, const double x0[SS_NY], int i1, int i2,
                    ss_sim_state *st);

/* Computes the basin: every point's start state is the base state with the
 * two coordinates set, its attractor by ss_attractor_find, on a pool of
 * threads (the result does not depend on their number); then the categories.
 * SS_EINVAL for a bad spec, SS_ENOTFOUND when base_state is STEADY and there
 * is no stable sliding state, SS_EINTR when stopped (partial).  With `only`,
 * SS_OK when every flagged point was computed (partial when some are not
 * flagged).  Free with ss_basin_result_free. */
int ss_basin_run(const ss_basin_spec *spec, ss_basin_result *out, ss_error *err);
void ss_basin_result_free(ss_basin_result *r);

#endif
