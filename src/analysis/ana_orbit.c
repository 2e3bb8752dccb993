/* Periodic orbits of the switched drive by shooting (doc/model.md section 6):
 * Newton on the map from a Poincare section back to it, its derivative from
 * the variational equations and the saltation matrix of every event; the
 * Floquet multipliers of the reduced monodromy matrix; exact extremes and
 * turning points of every series on CVODE's dense output; and, for an orbit
 * that does not close, the spread of the returns and the largest Lyapunov
 * exponent from the same matrices (Benettin).
 *
 * Everything here works on a system (stickslip/system.h): the paper's drive
 * is the system of its parameter table, whose reduction (th2-th1, thr-u th2,
 * z1, z2, zr) and series (the registry's) are the paper's own; any other
 * description's reduction removes one angle for each part that rolls, and
 * its series are the caller's quantities. */
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ana_internal.h"

#define NXM SS_ORBIT_NX_MAX
#define NRM SS_ORBIT_NRED_MAX
#define NCM SS_SYS_NC_MAX
#define NPHI (NXM * NXM)
#define NR SS_ORBIT_NRED
/* bisection steps for a stationary point inside a step */
#define BISECT 48
/* the smallest coordinate scales of the residual: rad, rad/s */
#define SCALE_ANGLE 1e-6
#define SCALE_RATE 1e-4
/* the trivial multiplier of a periodic orbit is 1 to within this */
#define FLOW_TOL 0.02
/* Newton iterations without halving the residual that end the search */
#define STALL 5
/* a multiplier this small relative to 1 is an exact zero (a locked rate) */
#define LOCKED_ABS 1e-9

void ss_orbit_opts_default(ss_orbit_opts *o) {
  o->section = SS_SEC_NONE;
  o->wheel = -1;
  o->level = NAN;
  o->t_transient = 2;
  o->tol = 1e-5;
  o->max_iter = 15;
  o->max_k = 2;
  o->t_return_max = 5;
  o->amp_min = 1e-6;
  o->unit_tol = 1e-6;
  o->lyap_returns = 20;
  o->qty = NULL;
  o->nqty = 0;
  o->on_pass = NULL;
  o->progress = NULL;
  o->user = NULL;
}

static void series_free(ss_orbit *orb) {
  for (size_t i = 0; i < orb->nseries; i++) {
    free(orb->series[i].turn_t);
    free(orb->series[i].turn_v);
  }
  free(orb->series);
  orb->series = NULL;
  orb->nseries = 0;
}

void ss_orbit_free(ss_orbit *orb) {
  if (!orb) return;
  series_free(orb);
  free(orb->ev);
  orb->ev = NULL;
  orb->nev = 0;
  free(orb->qinfo);
  orb->qinfo = NULL;
}

static void orbit_clear(ss_orbit *orb) {
  memset(orb, 0, sizeof *orb);
  orb->period = orb->freq = orb->residual = orb->mu_max = NAN;
  orb->spread = orb->lyapunov = orb->decay = orb->rigid = NAN;
  orb->z_lo = orb->z_hi = NAN;
}

const ss_orbit_series *ss_orbit_series_find(const ss_orbit *orb, const char *name) {
  for (size_t i = 0; i < orb->nseries; i++)
    if (strcmp(orb->series[i].si->name, name) == 0) return &orb->series[i];
  return NULL;
}

/* ---- the system and its reduced coordinates ------------------------------------ */

/* The system an orbit is computed on, with the reduction of its state:
 * reduced coordinate i is y[ra[i]] - rc[i] y[rb[i]] (rb[i] < 0: y[ra[i]]),
 * the lift y[k] = ls[k] x[li[k]] (li[k] < 0: 0), the angles first (nang of
 * them), then the n rates (rate of coordinate j at nang + j). */
typedef struct osys {
  const ss_params *p; /* the solver's settings (the paper's drive: its parameters) */
  const ss_system *sys;
  ss_system *own;     /* sys when built here */
  int n, nx, nr, nang, dim, nc, paper;
  int ra[NRM], rb[NRM];
  double rc[NRM];
  int li[NXM];
  double ls[NXM];
  double rigid[NXM];  /* the rigid-body direction (the first rolling part's) */
  const ss_quantity *qty; /* a description's series (NULL: the registry's, paper) */
  int nq;
} osys;

/* The reduction of a description: per part that rolls, the angles relative
 * to its first coordinate along the null vector of its links (the rigid
 * rotation); a part held to the frame keeps all its angles. */
static void reduction_general(osys *os) {
  const ss_system *S = os->sys;
  int n = S->n, ref[SS_SYS_MAX];
  double v[SS_SYS_MAX];
  for (int p = 0; p < SS_SYS_MAX; p++) ref[p] = -1;
  for (int j = 0; j < n; j++) v[j] = NAN;
  for (int j = 0; j < n; j++) {
    int p = S->part[j];
    if (S->framed[p] || ref[p] >= 0) continue;
    ref[p] = j;
    v[j] = 1;
    /* the links' ratios propagate the rigid rotation through the part */
    for (int changed = 1; changed;) {
      changed = 0;
      for (int l = 0; l < S->nl; l++) {
        const struct ss_sys_link *L = &S->link[l];
        if (L->b < 0) continue;
        if (!isnan(v[L->a]) && isnan(v[L->b]) && L->gb != 0)
          v[L->b] = L->ga * v[L->a] / L->gb, changed = 1;
        else if (!isnan(v[L->b]) && isnan(v[L->a]) && L->ga != 0)
          v[L->a] = L->gb * v[L->b] / L->ga, changed = 1;
      }
    }
  }
  int i = 0, first = -1;
  for (int k = 0; k < os->nx; k++) os->li[k] = -1, os->ls[k] = 1, os->rigid[k] = 0;
  for (int j = 0; j < n; j++) {
    int p = S->part[j];
    if (!S->framed[p] && first < 0) first = p;
    if (!S->framed[p] && p == first) os->rigid[j] = isnan(v[j]) ? 0 : v[j];
    if (!S->framed[p] && ref[p] == j) continue; /* th_ref = 0 on the lift */
    os->ra[i] = j;
    os->rb[i] = S->framed[p] || isnan(v[j]) ? -1 : ref[p];
    os->rc[i] = os->rb[i] < 0 ? 0 : v[j];
    os->li[j] = i;
    i++;
  }
  os->nang = i;
  for (int j = 0; j < n; j++) {
    os->ra[i] = n + j, os->rb[i] = -1, os->rc[i] = 0;
    os->li[n + j] = i;
    i++;
  }
  os->nr = i;
}

/* The paper's reduction: d = th2 - th1, e = thr - u th2, z1, z2, zr (the
 * coordinates of ss_linearise); the lift th1 = -d, th2 = 0, thr = e. */
static void reduction_paper(osys *os) {
  const ss_params *p = os->p;
  int ra[NR] = {SS_TH2, SS_THR, SS_Z1, SS_Z2, SS_ZR}, rb[NR] = {SS_TH1, SS_TH2, -1, -1, -1};
  double rc[NR] = {1, p->u, 0, 0, 0};
  for (int i = 0; i < NR; i++) os->ra[i] = ra[i], os->rb[i] = rb[i], os->rc[i] = rc[i];
  for (int k = 0; k < SS_NX; k++) os->li[k] = -1, os->ls[k] = 1, os->rigid[k] = 0;
  os->li[SS_TH1] = 0, os->ls[SS_TH1] = -1;
  os->li[SS_THR] = 1;
  os->li[SS_Z1] = 2, os->li[SS_Z2] = 3, os->li[SS_ZR] = 4;
  os->rigid[SS_TH1] = 1, os->rigid[SS_TH2] = 1, os->rigid[SS_THR] = p->u;
  os->nang = 2;
  os->nr = NR;
}

static void osys_setup(osys *os, const ss_system *sys, const ss_params *p) {
  os->sys = sys;
  os->p = p;
  os->n = sys->n;
  os->nx = 2 * sys->n;
  os->dim = sys->dim;
  os->nc = sys->nc;
  os->paper = sys->paper;
  if (os->paper) reduction_paper(os);
  else reduction_general(os);
}

/* The paper's drive of p. */
static int osys_paper(osys *os, const ss_params *p, ss_error *err) {
  memset(os, 0, sizeof *os);
  os->own = malloc(sizeof *os->own);
  if (!os->own) return ss_error_set(err, SS_ENOMEM, "orbit: out of memory");
  int rc = ss_system_from_params(p, os->own, err);
  if (rc) {
    free(os->own);
    os->own = NULL;
    return rc;
  }
  osys_setup(os, os->own, p);
  return SS_OK;
}

/* The paper's reduction and lift of p alone (no system: not for passes). */
static void osys_paper_reduction(osys *os, const ss_params *p) {
  memset(os, 0, sizeof *os);
  os->p = p, os->n = 3, os->nx = SS_NX, os->dim = SS_NY, os->nc = 2, os->paper = 1;
  reduction_paper(os);
}

static void osys_free(osys *os) {
  free(os->own);
  os->own = NULL;
}

/* The paper's layout of a state of its drive. */
static void to_paper(const ss_sys_state *g, ss_sim_state *st) {
  memset(st, 0, sizeof *st);
  st->t = g->t;
  memcpy(st->y, g->y, sizeof st->y);
  for (int w = 0; w < 2; w++) st->mode[w] = g->mode[w], st->armed[w] = g->armed[w];
}

static void from_paper(const ss_sim_state *st, ss_sys_state *g) {
  memset(g, 0, sizeof *g);
  g->t = st->t;
  memcpy(g->y, st->y, sizeof st->y);
  for (int w = 0; w < 2; w++) g->mode[w] = st->mode[w], g->armed[w] = st->armed[w];
}

static void reduce(const osys *os, const double *y, double *x) {
  for (int i = 0; i < os->nr; i++)
    x[i] = os->rb[i] < 0 ? y[os->ra[i]] : y[os->ra[i]] - os->rc[i] * y[os->rb[i]];
}

/* The state with the reference angles 0 and zero energies that reduces to x. */
static void lift(const osys *os, const double *x, double *y) {
  memset(y, 0, sizeof(double) * (size_t)os->dim);
  for (int k = 0; k < os->nx; k++)
    if (os->li[k] >= 0) y[k] = os->ls[k] < 0 ? -x[os->li[k]] : x[os->li[k]];
}

/* R (nr x nx) with x = R y, and L (nx x nr) with y = L x. */
static void reduce_matrix(const osys *os, double *R) {
  int nx = os->nx;
  memset(R, 0, sizeof(double) * (size_t)(os->nr * nx));
  for (int i = 0; i < os->nr; i++) {
    R[i * nx + os->ra[i]] = 1;
    if (os->rb[i] >= 0) R[i * nx + os->rb[i]] = -os->rc[i];
  }
}

static void lift_matrix(const osys *os, double *L) {
  int nr = os->nr;
  memset(L, 0, sizeof(double) * (size_t)(os->nx * nr));
  for (int k = 0; k < os->nx; k++)
    if (os->li[k] >= 0) L[k * nr + os->li[k]] = os->ls[k];
}

/* Mr = R M L (nr x nr) of an nx x nx matrix M. */
static void reduce_map(const osys *os, const double *M, double *Mr) {
  const int nx = os->nx, nr = os->nr;
  double *R = malloc(sizeof(double) * (size_t)(3 * nx * nr));
  if (!R) {
    for (int i = 0; i < nr * nr; i++) Mr[i] = NAN;
    return;
  }
  double *L = R + nx * nr, *ML = L + nx * nr;
  reduce_matrix(os, R);
  lift_matrix(os, L);
  for (int i = 0; i < nx; i++)
    for (int j = 0; j < nr; j++) {
      double a = 0;
      for (int k = 0; k < nx; k++) a += M[i * nx + k] * L[k * nr + j];
      ML[i * nr + j] = a;
    }
  for (int i = 0; i < nr; i++)
    for (int j = 0; j < nr; j++) {
      double a = 0;
      for (int k = 0; k < nx; k++) a += R[i * nx + k] * ML[k * nr + j];
      Mr[i * nr + j] = a;
    }
  free(R);
}

void ssi_paper_reduce(const ss_params *p, const double *y, double *x) {
  osys os;
  osys_paper_reduction(&os, p);
  reduce(&os, y, x);
}

void ssi_paper_lift(const ss_params *p, const double *x, double *y) {
  osys os;
  osys_paper_reduction(&os, p);
  lift(&os, x, y);
}

/* The paper's reduction of a 6 x 6 matrix in th1 th2 thr z1 z2 zr (ana_internal.h). */
void ssi_paper_reduce_map(const ss_params *p, const double *M, double *Mr) {
  osys os;
  osys_paper_reduction(&os, p);
  reduce_map(&os, M, Mr);
}

/* The coordinate of contact c, and the contact on coordinate j (-1: none);
 * the paper's reduction alone (no system) its wheels on th1, th2. */
static int dof_of(const osys *os, int c) { return os->sys ? os->sys->contact[c].dof : c; }
static int contact_on(const osys *os, int j) {
  return os->sys ? os->sys->contact_of[j] : j < 2 ? j : -1;
}

/* The coordinate whose rate the section fixes. */
static int section_dof(const osys *os, const ss_section *sec) {
  return sec->kind == SS_SEC_RATE ? sec->wheel : dof_of(os, sec->wheel);
}

/* The rate at which contact c has zero slip (the paper's: 0). */
static double stuck_rate(const osys *os, int c) {
  return os->paper ? 0 : ss_system_zero_slip_rate(os->sys, c);
}

/* The free coordinates of a section state: all but the section's rate
 * (zero slip at a stick entry, the level at a crossing) and the rates of
 * contacts stuck at the section.  Returns their number. */
static int free_coords(const osys *os, const ss_section *sec, const ss_sys_state *s, int *idx) {
  int n = 0, sd = section_dof(os, sec);
  for (int i = 0; i < os->nr; i++) {
    if (i >= os->nang) {
      int j = i - os->nang, c = contact_on(os, j);
      if (j == sd || (c >= 0 && s->mode[c] == SS_STUCK)) continue;
    }
    idx[n++] = i;
  }
  return n;
}

/* A description's reduction (ana_internal.h): the shooting's, of sys. */
int ssi_sys_reduction(const ss_system *sys, int *nang, int *iz1) {
  osys os;
  memset(&os, 0, sizeof os);
  osys_setup(&os, sys, NULL);
  if (nang) *nang = os.nang;
  if (iz1) *iz1 = os.nang + dof_of(&os, 0);
  return os.nr;
}

void ssi_sys_reduce(const ss_system *sys, const double *y, double *x) {
  osys os;
  memset(&os, 0, sizeof os);
  osys_setup(&os, sys, NULL);
  reduce(&os, y, x);
}

void ssi_sys_lift(const ss_system *sys, const double *x, double *y) {
  osys os;
  memset(&os, 0, sizeof os);
  osys_setup(&os, sys, NULL);
  lift(&os, x, y);
}

void ssi_sys_reduce_map(const ss_system *sys, const double *M, double *Mr) {
  osys os;
  memset(&os, 0, sizeof os);
  osys_setup(&os, sys, NULL);
  reduce_map(&os, M, Mr);
}

int ssi_sys_free_coords(const ss_system *sys, const ss_section *sec, const ss_sys_state *s,
                        int *idx) {
  osys os;
  memset(&os, 0, sizeof os);
  osys_setup(&os, sys, NULL);
  return free_coords(&os, sec, s, idx);
}

/* The torque stuck contact c needs beyond its static bound (> 0: it does
 * not hold; the integrator's rule: strictly inside the bound holds). */
static double bound_excess(const osys *os, int c, const double *y) {
  return fabs(ss_system_needed(os->sys, c, y, NULL)) - ss_system_bound(os->sys, c);
}

/* The first stuck contact of s that does not hold (-1: every one holds). */
static int beyond_bound(const osys *os, const ss_sys_state *s) {
  for (int c = 0; c < os->nc; c++)
    if (s->mode[c] == SS_STUCK && !(bound_excess(os, c, s->y) < 0)) return c;
  return -1;
}

/* ---- the series an orbit follows ------------------------------------------------- */

double ss_quantity_value(const ss_system *S, const ss_quantity *q, const double *y,
                         const int *mode) {
  int n = S->n;
  switch (q->kind) {
  case SS_QTY_RATE: return q->g * (S->rho[q->idx] + y[n + q->idx]);
  case SS_QTY_TWIST:
  case SS_QTY_TORQUE: {
    const struct ss_sys_link *L = &S->link[q->idx];
    double e = L->ga * y[L->a] - (L->b >= 0 ? L->gb * y[L->b] : 0);
    if (q->kind == SS_QTY_TWIST) return e;
    double er = L->ga * y[n + L->a] - (L->b >= 0 ? L->gb * y[n + L->b] : 0);
    return L->k * e + L->c * er;
  }
  case SS_QTY_SLIP: return ss_system_slip(S, q->idx, y);
  case SS_QTY_TAU:
  case SS_QTY_MT: {
    double Mt = ss_system_friction(S, q->idx, mode[q->idx], y, NULL);
    const ss_params *p = &S->contact[q->idx].p;
    return q->kind == SS_QTY_MT ? Mt : Mt / (p->r * p->Q);
  }
  case SS_QTY_MOTOR: return ss_system_motor_torque(S, q->idx, y);
  default: return NAN;
  }
}

/* ---- one pass over k returns: end state, matrices, series ---------------------- */

typedef struct tracker {
  const osys *os;
  int on;            /* collect series statistics */
  size_t ns;
  ss_orbit_series *s;
  size_t *cap;       /* turning point capacity per series */
  double *last_d;    /* last time derivative per series (NaN: none) */
  double *last_v;    /* last value per series */
  int have_last;     /* last_v, last_d belong to the current step's start */
  double t_start;
  double range_lo[NRM], range_hi[NRM];
  int nomem;
  /* the events of the pass */
  ss_event *ev;       /* the pass's events (owned), times from its start */
  size_t nev;
  int nstick[NCM];
} tracker;

static double series_at(const osys *os, size_t i, const ss_series_info *si, double t,
                        const double *y, const int *mode, const double *y0) {
  if (!os->paper) return ss_quantity_value(os->sys, &os->qty[i], y, mode);
  if (!si->eval) return t;
  signed char m[2] = {(signed char)mode[0], (signed char)mode[1]};
  return si->eval(os->p, t, y, m, y0);
}

/* d/dt of a series along the motion: a central difference along y' (the
 * series are smooth functions of the state within a mode). */
static double series_rate(const osys *os, size_t i, const ss_series_info *si, double t,
                          const double *y, const double *yd, const int *mode, const double *y0) {
  if (os->paper && !si->eval) return 1;
  double n = 0, nd = 0;
  for (int k = 0; k < os->nx; k++) n += y[k] * y[k], nd += yd[k] * yd[k];
  double h = 1e-6 * (sqrt(n) + 1e-3) / (sqrt(nd) + 1e-300);
  double ya[SS_SYS_NY_MAX], yb[SS_SYS_NY_MAX];
  for (int k = 0; k < os->dim; k++) ya[k] = y[k] + h * yd[k], yb[k] = y[k] - h * yd[k];
  return (series_at(os, i, si, t + h, ya, mode, y0) - series_at(os, i, si, t - h, yb, mode, y0)) /
         (2 * h);
}

static void add_turn(tracker *tr, size_t i, double t, double v) {
  ss_orbit_series *s = &tr->s[i];
  if (s->nturn == tr->cap[i]) {
    size_t nc = tr->cap[i] ? 2 * tr->cap[i] : 16;
    double *a = realloc(s->turn_t, nc * sizeof *a);
    if (!a) { tr->nomem = 1; return; }
    s->turn_t = a;
    double *b = realloc(s->turn_v, nc * sizeof *b);
    if (!b) { tr->nomem = 1; return; }
    s->turn_v = b;
    tr->cap[i] = nc;
  }
  s->turn_t[s->nturn] = t - tr->t_start;
  s->turn_v[s->nturn] = v;
  s->nturn++;
}

static void see_value(tracker *tr, size_t i, double t, double v) {
  ss_orbit_series *s = &tr->s[i];
  if (v < s->min) s->min = v, s->t_min = t - tr->t_start;
  if (v > s->max) s->max = v, s->t_max = t - tr->t_start;
}

/* A sign change of the series' rate between ta and tb on the current step:
 * bisect for the stationary point, record it as an extreme candidate and a
 * turning point. */
static void stationary(tracker *tr, const ss_integrator *it, size_t i, double ta, double da,
                       double tb, const int *mode, const double *y0) {
  const osys *os = tr->os;
  const ss_series_info *si = tr->s[i].si;
  double y[SS_SYS_NY_MAX], yd[SS_SYS_NY_MAX];
  for (int k = 0; k < BISECT && tb - ta > 1e-15 * fabs(tb); k++) {
    double tm = 0.5 * (ta + tb);
    if (ss_integrator_dky(it, tm, 0, y) || ss_integrator_dky(it, tm, 1, yd)) break;
    double dm = series_rate(os, i, si, tm, y, yd, mode, y0);
    if ((dm > 0) == (da > 0)) ta = tm, da = dm;
    else tb = tm;
  }
  double tm = 0.5 * (ta + tb);
  if (ss_integrator_dky(it, tm, 0, y)) return;
  double v = series_at(os, i, si, tm, y, mode, y0);
  see_value(tr, i, tm, v);
  add_turn(tr, i, tm, v);
}

typedef struct pass_ud {
  tracker *tr;
  const double *y0;
} pass_ud;

/* The modes of the step an observer sees. */
static const int *step_modes(const osys *os, const ss_integrator *it) {
  return os->paper ? ss_integrator_state(it)->mode : ss_integrator_modes(it);
}

static int on_step(void *ud, const ss_integrator *it, double t0, double t1) {
  pass_ud *pu = ud;
  tracker *tr = pu->tr;
  const osys *os = tr->os;
  const int *mode = step_modes(os, it); /* the step's modes (events come after it) */
  double y[SS_SYS_NY_MAX], yd[SS_SYS_NY_MAX];
  if (ss_integrator_dky(it, t1, 0, y)) return SS_ESOLVER;
  double x[NRM];
  reduce(os, y, x);
  for (int i = 0; i < os->nr; i++) {
    tr->range_lo[i] = fmin(tr->range_lo[i], x[i]);
    tr->range_hi[i] = fmax(tr->range_hi[i], x[i]);
  }
  if (!tr->on) return SS_OK;
  /* values and rates at the step's start (after an event, or the first
   * step), then at its end; a rate that changes sign in between is a
   * stationary point inside the step */
  size_t ns = tr->ns;
  if (!tr->have_last) {
    double ya[SS_SYS_NY_MAX];
    if (ss_integrator_dky(it, t0, 0, ya) || ss_integrator_dky(it, t0, 1, yd)) return SS_ESOLVER;
    for (size_t i = 0; i < ns; i++) {
      double v = series_at(os, i, tr->s[i].si, t0, ya, mode, pu->y0);
      double d = series_rate(os, i, tr->s[i].si, t0, ya, yd, mode, pu->y0);
      /* a kink at an event: a turning point when the rate changes sign */
      if (!isnan(tr->last_d[i]) && (tr->last_d[i] > 0) != (d > 0) && d != 0)
        add_turn(tr, i, t0, v);
      see_value(tr, i, t0, v);
      tr->last_v[i] = v;
      tr->last_d[i] = d;
    }
    tr->have_last = 1;
  }
  if (ss_integrator_dky(it, t1, 1, yd)) return SS_ESOLVER;
  double h = t1 - t0;
  for (size_t i = 0; i < ns; i++) {
    ss_orbit_series *s = &tr->s[i];
    double v = series_at(os, i, s->si, t1, y, mode, pu->y0);
    double d = series_rate(os, i, s->si, t1, y, yd, mode, pu->y0);
    see_value(tr, i, t1, v);
    if ((tr->last_d[i] > 0) != (d > 0) && d != 0 && tr->last_d[i] != 0)
      stationary(tr, it, i, t0, tr->last_d[i], t1, mode, pu->y0);
    /* Hermite (Euler-Maclaurin) quadrature, fourth order */
    s->mean += 0.5 * h * (tr->last_v[i] + v) + h * h / 12 * (tr->last_d[i] - d);
    tr->last_v[i] = v;
    tr->last_d[i] = d;
  }
  return tr->nomem ? SS_ENOMEM : SS_OK;
}

static int on_event(void *ud, const ss_event *ev, const double *yb, const double *ya,
                    const int *mb, const int *ma) {
  pass_ud *pu = ud;
  tracker *tr = pu->tr;
  if (!tr->on) return SS_OK;
  for (size_t i = 0; i < tr->ns; i++) {
    see_value(tr, i, ev->t, series_at(tr->os, i, tr->s[i].si, ev->t, yb, mb, pu->y0));
    see_value(tr, i, ev->t, series_at(tr->os, i, tr->s[i].si, ev->t, ya, ma, pu->y0));
  }
  tr->have_last = 0;
  return SS_OK;
}

typedef struct pass {
  ss_sys_state end;
  double poincare[NPHI], monodromy[NPHI];
  double period;
  int returned; /* all k returns happened */
  ss_stats st;
  int grazing;
} pass;

/* Integrates k returns from s0 on sec; variational when M is wanted.  The
 * matrices are left alone without the variational equations.  newton: s0
 * is a Newton iterate (for o->on_pass). */
static int one_pass(const osys *os, const ss_sys_state *s0, const ss_section *sec, int k,
                    int variational, int newton, tracker *tr, const ss_orbit_opts *o,
                    const volatile sig_atomic_t *stop, pass *out, ss_error *err) {
  ss_integrator *it = NULL;
  out->returned = 0, out->period = 0, out->grazing = 0;
  memset(&out->st, 0, sizeof out->st);
  if (o->on_pass) o->on_pass(o->user, os->sys, s0, newton);
  int rc = ss_sys_integrator_new(os->sys, os->p, s0, variational, &it, err);
  if (rc) return rc;
  pass_ud pu = {tr, s0->y};
  tr->t_start = s0->t;
  for (int i = 0; i < os->nr; i++) tr->range_lo[i] = INFINITY, tr->range_hi[i] = -INFINITY;
  ss_integrator_set_observer(it, on_step, on_event, &pu);
  int why = SS_ADV_END, n = 0;
  double t_lim = s0->t + o->t_return_max * k;
  while (n < k) {
    rc = ss_integrator_advance(it, t_lim, sec, stop, &why, err);
    if (rc || why != SS_ADV_SECTION) break;
    n++;
  }
  /* the pass's events, from the integrator's own log, timed from the start */
  size_t nev;
  const ss_event *ev = ss_integrator_events(it, &nev);
  tr->ev = nev ? malloc(nev * sizeof *tr->ev) : NULL;
  tr->nev = tr->ev ? nev : 0;
  for (size_t i = 0; i < tr->nev; i++) {
    tr->ev[i] = ev[i];
    tr->ev[i].t -= s0->t;
    if (ev[i].kind == SS_EV_STICK) tr->nstick[ev[i].wheel]++;
  }
  if (nev && !tr->ev && !rc) rc = ss_error_set(err, SS_ENOMEM, "orbit: out of memory");
  out->returned = n == k;
  out->end = *ss_integrator_sys_state(it);
  out->period = out->end.t - s0->t;
  out->st = *ss_integrator_stats(it);
  if (variational && !rc) ss_integrator_fundamental(it, out->monodromy, out->poincare);
  ss_integrator_free(it);
  return rc;
}

static void tracker_init(tracker *tr, const osys *os, int on, size_t *cap, double *last_d,
                         ss_orbit_series *s, const ss_series_info *qinfo) {
  memset(tr, 0, sizeof *tr);
  tr->os = os;
  tr->on = on;
  if (!on) return;
  tr->ns = os->paper ? ss_series_count() : (size_t)os->nq;
  tr->s = s;
  tr->cap = cap;
  tr->last_d = last_d;
  tr->last_v = last_d + tr->ns;
  for (size_t i = 0; i < tr->ns; i++) {
    memset(&s[i], 0, sizeof s[i]);
    s[i].si = os->paper ? ss_series_at(i) : &qinfo[i];
    s[i].min = INFINITY, s[i].max = -INFINITY;
    cap[i] = 0;
    last_d[i] = NAN;
  }
}

/* The series count an orbit on os follows. */
static size_t series_count(const osys *os) {
  return os->paper ? ss_series_count() : (size_t)os->nq;
}

/* A description's series' names and units, owned by the orbit. */
static ss_series_info *quantity_infos(const osys *os) {
  if (os->paper || os->nq <= 0) return NULL;
  size_t names = 0;
  for (int i = 0; i < os->nq; i++)
    names += strlen(os->qty[i].name) + 1 + strlen(os->qty[i].unit ? os->qty[i].unit : "") + 1;
  ss_series_info *si = calloc(1, sizeof *si * (size_t)os->nq + names);
  if (!si) return NULL;
  char *w = (char *)(si + os->nq);
  for (int i = 0; i < os->nq; i++) {
    size_t a = strlen(os->qty[i].name) + 1;
    const char *u = os->qty[i].unit ? os->qty[i].unit : "";
    memcpy(w, os->qty[i].name, a);
    si[i].name = si[i].label = w;
    w += a;
    memcpy(w, u, strlen(u) + 1);
    si[i].unit = w;
    w += strlen(u) + 1;
    si[i].desc = "";
  }
  return si;
}

/* ---- multipliers ------------------------------------------------------------------ */

/* Eigenvalues (re, im) and the real parts of the eigenvectors of the n x n
 * matrix A (vr[k * n + i]: component i of vector k): the paper's size by the
 * equilibria's solver (sorted), larger ones by the same GSL solve unsorted. */
static int eigen(const double *A, int n, double *re, double *im, double *vr, ss_error *err) {
  if (n <= SS_EQ_NDOF) {
    ss_eigen e[SS_EQ_NDOF];
    int rc = ss_eigen_solve(A, n, e, err);
    if (rc) return rc;
    for (int k = 0; k < n; k++) {
      re[k] = e[k].re, im[k] = e[k].im;
      for (int i = 0; i < n; i++) vr[k * n + i] = e[k].vec_re[i];
    }
    return SS_OK;
  }
  return ssi_eigen_any(A, n, "monodromy", re, im, vr, NULL, err);
}

static void multipliers(const osys *os, ss_orbit *orb, const ss_orbit_opts *o, ss_error *err) {
  const int nx = os->nx, nr = os->nr;
  double Mr[NRM * NRM];
  reduce_map(os, orb->monodromy, Mr);
  /* the rigid-body direction (the paper's (1, 1, u, 0, 0, 0)) */
  double Mv = 0, vv = 0;
  for (int i = 0; i < nx; i++) {
    double a = 0;
    for (int j = 0; j < nx; j++) a += orb->monodromy[i * nx + j] * os->rigid[j];
    Mv += a * os->rigid[i];
    vv += os->rigid[i] * os->rigid[i];
  }
  orb->rigid = vv > 0 ? Mv / vv : NAN; /* NaN: every part held to the frame */
  orb->nmult = 0;
  double ere[NRM], eim[NRM], *evr = malloc(sizeof(double) * (size_t)(nr * nr));
  if (!evr || eigen(Mr, nr, ere, eim, evr, err)) {
    free(evr);
    return;
  }
  /* the field at the section state, reduced: the flow multiplier's vector */
  double f[SS_SYS_NY_MAX], fr[NRM];
  ss_system_rhs(os->sys, orb->sys_x0.mode, orb->sys_x0.y, f);
  double *rr = malloc(sizeof(double) * (size_t)(nr * nx));
  if (!rr) {
    free(evr);
    return;
  }
  reduce_matrix(os, rr);
  double fn = 0;
  for (int i = 0; i < nr; i++) {
    fr[i] = 0;
    for (int j = 0; j < nx; j++) fr[i] += rr[i * nx + j] * f[j];
    fn += fr[i] * fr[i];
  }
  free(rr);
  fn = sqrt(fn);
  int flow = -1;
  double best = -1;
  for (int i = 0; i < nr; i++) {
    if (fabs(eim[i]) > 1e-9) continue;
    double dot = 0, n2 = 0;
    for (int j = 0; j < nr; j++) dot += evr[i * nr + j] * fr[j], n2 += evr[i * nr + j] * evr[i * nr + j];
    double c = fabs(dot) / (sqrt(n2) * fn + 1e-300) - fabs(ere[i] - 1);
    if (c > best) best = c, flow = i;
  }
  free(evr);
  /* sort by modulus, descending */
  int ord[NRM];
  for (int i = 0; i < nr; i++) ord[i] = i;
  for (int i = 0; i < nr; i++)
    for (int j = i + 1; j < nr; j++)
      if (hypot(ere[ord[j]], eim[ord[j]]) > hypot(ere[ord[i]], eim[ord[i]])) {
        int t = ord[i];
        ord[i] = ord[j];
        ord[j] = t;
      }
  /* Exact zeros come from stuck phases alone (a stuck phase erases its
   * wheel's rate, doc/model.md section 6): the smallest multipliers below
   * LOCKED_ABS are locked, at most one for each contact that is stuck on the
   * cycle; any other small multiplier (a regularised or creeping wheel's
   * strong damping) is a free one with its value. */
  int can_lock = 0;
  for (int w = 0; w < os->nc; w++) can_lock += orb->nstick[w] > 0 || orb->sys_x0.mode[w] == SS_STUCK;
  orb->nmult = nr;
  orb->n_locked = 0;
  orb->mu_max = 0;
  for (int r = 0; r < nr; r++) {
    int i = ord[r];
    orb->mult_re[r] = ere[i];
    orb->mult_im[r] = eim[i];
    orb->mult_abs[r] = hypot(ere[i], eim[i]);
    orb->mult_kind[r] = i == flow ? SS_MULT_FLOW : SS_MULT_FREE;
  }
  for (int r = nr - 1; r >= 0 && orb->n_locked < can_lock; r--)
    if (orb->mult_kind[r] == SS_MULT_FREE && orb->mult_abs[r] < LOCKED_ABS) {
      orb->mult_kind[r] = SS_MULT_LOCKED;
      orb->n_locked++;
    }
  for (int r = 0; r < nr; r++)
    if (orb->mult_kind[r] == SS_MULT_FREE) orb->mu_max = fmax(orb->mu_max, orb->mult_abs[r]);
  orb->stability = orb->mu_max < 1 - o->unit_tol   ? SS_STAB_STABLE
                   : orb->mu_max > 1 + o->unit_tol ? SS_STAB_UNSTABLE
                                                   : SS_STAB_NONHYPERBOLIC;
}

/* ---- Newton shooting ----------------------------------------------------------------- */

static int check_opts(const ss_orbit_opts *o, ss_error *err) {
  if (!(o->tol > 0 && o->tol < 1) || o->max_iter < 1 || o->max_k < 1 || o->max_k > 8 ||
      !(o->t_return_max > 0) || !(o->t_transient >= 0) || !(o->amp_min >= 0) ||
      !(o->unit_tol > 0) || o->lyap_returns < 2)
    return ss_error_set(err, SS_EINVAL,
                        "orbit options: tol %g (0..1), max_iter %d (>= 1), max_k %d (1..8), "
                        "t_return_max %g (> 0), t_transient %g (>= 0) out of range",
                        o->tol, o->max_iter, o->max_k, o->t_return_max, o->t_transient);
  return SS_OK;
}

static int check_section(const osys *os, const ss_section *sec, const ss_sys_state *g,
                         ss_error *err) {
  const char *what = os->paper ? "wheel" : "contact";
  if (!sec || (sec->kind != SS_SEC_STICK && sec->kind != SS_SEC_LEVEL &&
               !(sec->kind == SS_SEC_RATE && !os->paper)))
    return ss_error_set(err, SS_EINVAL, "shooting needs a stick or level section");
  int lim = sec->kind == SS_SEC_RATE ? os->n : os->nc;
  if (sec->wheel < 0 || sec->wheel >= lim)
    return ss_error_set(err, SS_EINVAL, "shooting: section on %s %d: accepted 1 .. %d",
                        sec->kind == SS_SEC_RATE ? "coordinate" : what, sec->wheel + 1, lim);
  if (sec->kind == SS_SEC_STICK && g->mode[sec->wheel] != SS_STUCK)
    return ss_error_set(err, SS_EINVAL,
                        "shooting on the stick entries of %s %d needs a start with that %s "
                        "stuck", what, sec->wheel + 1, what);
  if (sec->kind != SS_SEC_STICK && !isfinite(sec->level))
    return ss_error_set(err, SS_EINVAL, "level section: the level is not a number");
  return SS_OK;
}

/* Solves the n x n system A d = b (row-major) by LU; 0 on success. */
static int solve_n(const double *A, const double *b, int n, double *d) {
  gsl_matrix *M = gsl_matrix_alloc((size_t)n, (size_t)n);
  gsl_vector *bv = gsl_vector_alloc((size_t)n), *x = gsl_vector_alloc((size_t)n);
  gsl_permutation *perm = gsl_permutation_alloc((size_t)n);
  int rc = 1, sg;
  if (M && bv && x && perm) {
    for (int i = 0; i < n; i++) {
      for (int j = 0; j < n; j++) gsl_matrix_set(M, (size_t)i, (size_t)j, A[i * n + j]);
      gsl_vector_set(bv, (size_t)i, b[i]);
    }
    if (!gsl_linalg_LU_decomp(M, perm, &sg) && fabs(gsl_linalg_LU_det(M, sg)) > 0 &&
        !gsl_linalg_LU_solve(M, perm, bv, x)) {
      for (int i = 0; i < n; i++) d[i] = gsl_vector_get(x, (size_t)i);
      rc = 0;
    }
  }
  gsl_matrix_free(M);
  gsl_vector_free(bv);
  gsl_vector_free(x);
  gsl_permutation_free(perm);
  return rc;
}

/* Solves (A - I) d = -r for the n free coordinates (A n x n); 0 on success. */
static int newton_step(const double *A, const double *r, int n, double *d) {
  double M[NRM * NRM], b[NRM];
  for (int i = 0; i < n; i++) {
    for (int j = 0; j < n; j++) M[i * n + j] = A[i * n + j] - (i == j);
    b[i] = -r[i];
  }
  return solve_n(M, b, n, d);
}

static void add_stats(ss_stats *a, const ss_stats *b) {
  a->steps += b->steps, a->rhs_evals += b->rhs_evals, a->jac_evals += b->jac_evals;
  a->lin_setups += b->lin_setups, a->newton_iters += b->newton_iters;
  a->newton_fails += b->newton_fails, a->err_fails += b->err_fails;
  a->root_evals += b->root_evals, a->events += b->events, a->switches += b->switches;
  a->restarts += b->restarts;
}

/* The scaled residual of the free coordinates and the scales used. */
static double scaled_residual(const osys *os, const double *x0, const double *x1,
                              const tracker *tr, const int *idx, int n, double tol, double *r) {
  double worst = 0;
  for (int a = 0; a < n; a++) {
    int i = idx[a];
    double floor = i < os->nang ? SCALE_ANGLE : SCALE_RATE;
    double range = tr->range_hi[i] - tr->range_lo[i];
    /* relative to the oscillation of the coordinate, not to its offset: a
     * decaying spiral around a steady state must not pass for a cycle */
    double scale = fmax(isfinite(range) ? range : 0, floor);
    r[a] = x1[i] - x0[i];
    worst = fmax(worst, fabs(r[a]) / (tol * scale));
  }
  return worst * tol; /* the largest residual relative to its scale */
}

/* The series statistics of the converged pass into orb (takes ownership). */
static void finish_series(ss_orbit *orb, tracker *tr, double period) {
  orb->nseries = tr->ns;
  orb->series = tr->s;
  for (size_t i = 0; i < tr->ns; i++) orb->series[i].mean /= period;
}

/* The orbit's amplitude: w1's range (the paper's drive), else the largest
 * range of a coordinate's rate on the pass. */
static double orbit_amplitude(const osys *os, const ss_orbit *out, const tracker *tr) {
  if (os->paper) {
    const ss_orbit_series *w1 = ss_orbit_series_find(out, "w1");
    return w1 ? w1->max - w1->min : INFINITY;
  }
  double a = 0;
  for (int i = os->nang; i < os->nr; i++) a = fmax(a, tr->range_hi[i] - tr->range_lo[i]);
  return a;
}

/* The orbit of a converged pass from s0 (ps, and tr with its series, which
 * out takes over): events, stick fractions, series, multipliers, verdict. */
static int orbit_finish(const osys *os, const ss_sys_state *s0p, pass *psp, tracker *trp,
                        const ss_orbit_opts *op, ss_orbit *out, ss_error *err) {
  const ss_sys_state s0 = *s0p;
  const pass *ps = psp;
  tracker tr = *trp;
  const ss_orbit_opts o = *op;
  const int nx = os->nx;
  out->converged = 1;
  out->verdict = SS_ORBIT_CYCLE;
  out->sys_x0 = s0;
  if (os->paper) to_paper(&s0, &out->x0);
  else memset(&out->x0, 0, sizeof out->x0);
  out->nx = nx, out->nred = os->nr, out->nc = os->nc;
  out->period = ps->period;
  out->freq = 1 / ps->period;
  memcpy(out->monodromy, ps->monodromy, sizeof(double) * (size_t)(nx * nx));
  memcpy(out->poincare, ps->poincare, sizeof(double) * (size_t)(nx * nx));
  out->ev = tr.ev;
  out->nev = tr.nev;
  for (int w = 0; w < os->nc; w++) {
    out->nstick[w] = tr.nstick[w];
    double acc = 0, t = 0;
    int mode = s0.mode[w];
    for (size_t i = 0; i <= out->nev; i++) {
      double tn = ps->period;
      int next = mode;
      if (i < out->nev) {
        if (out->ev[i].wheel != w || out->ev[i].from == out->ev[i].to) continue;
        tn = out->ev[i].t;
        next = out->ev[i].to;
      }
      if (mode == SS_STUCK) acc += tn - t;
      t = tn;
      mode = next;
    }
    out->stick_frac[w] = acc / ps->period;
  }
  finish_series(out, &tr, ps->period);
  for (int i = 0; i < os->nr; i++) out->xrange[i] = tr.range_hi[i] - tr.range_lo[i];
  multipliers(os, out, &o, err);
  if (!(orbit_amplitude(os, out, &tr) >= o.amp_min)) {
    out->verdict = SS_ORBIT_STEADY;
    return SS_OK;
  }
  /* an autonomous periodic orbit has the multiplier 1 along the flow */
  double flow_dev = INFINITY;
  for (int i = 0; i < out->nmult; i++)
    if (out->mult_kind[i] == SS_MULT_FLOW) flow_dev = hypot(out->mult_re[i] - 1, out->mult_im[i]);
  if (!(flow_dev <= FLOW_TOL)) {
    out->converged = 0;
    return ss_error_set(err, SS_ENOTFOUND,
                        "shooting converged on a point without the trivial multiplier 1 (nearest "
                        "%.3g away): not a periodic orbit", flow_dev);
  }
  return SS_OK;
}

static int shoot(const osys *os, const ss_sys_state *guess, const ss_section *sec, int k,
                 const ss_orbit_opts *opt, const volatile sig_atomic_t *stop, ss_orbit *out,
                 ss_error *err, int track_first);
enum { SHOOT_TRACK = 1, SHOOT_PREDICTED = 2 };

/* Shooting on the paper's drive of p from its state guess, with shoot's
 * flags (SHOOT_PREDICTED: a guess a continuation predicts). */
static int shoot_paper(const ss_params *p, const ss_sim_state *guess, const ss_section *sec,
                       int k, const ss_orbit_opts *opt, const volatile sig_atomic_t *stop,
                       ss_orbit *out, ss_error *err, int flags) {
  osys os;
  orbit_clear(out);
  int rc = osys_paper(&os, p, err);
  if (rc) return rc;
  ss_sys_state g;
  from_paper(guess, &g);
  rc = shoot(&os, &g, sec, k, opt, stop, out, err, flags);
  osys_free(&os);
  return rc;
}

int ss_orbit_shoot(const ss_params *p, const ss_sim_state *guess, const ss_section *sec, int k,
                   const ss_orbit_opts *opt, const volatile sig_atomic_t *stop, ss_orbit *out,
                   ss_error *err) {
  return shoot_paper(p, guess, sec, k, opt, stop, out, err, 0);
}

/* A description's system as an orbit's (the quantities of o). */
static int osys_desc(osys *os, const ss_system *sys, const ss_params *p, const ss_orbit_opts *o,
                     ss_error *err) {
  memset(os, 0, sizeof *os);
  if (sys->paper) { /* the paper's drive of p: its own reduction and series */
    osys_setup(os, sys, p);
    return SS_OK;
  }
  if (sys->n < 1 || sys->n > SS_SYS_MAX || sys->nc < 1)
    return ss_error_set(err, SS_EINVAL, "periodic orbits need a drive with a contact");
  if (o && (o->nqty < 0 || o->nqty > SS_ORBIT_QTY_MAX || (o->nqty && !o->qty)))
    return ss_error_set(err, SS_EINVAL, "orbit: %d series: accepted 0 .. %d", o ? o->nqty : 0,
                        SS_ORBIT_QTY_MAX);
  osys_setup(os, sys, p);
  if (o) os->qty = o->qty, os->nq = o->nqty;
  return SS_OK;
}

int ss_sys_orbit_shoot(const ss_system *sys, const ss_params *p, const ss_sys_state *guess,
                       const ss_section *sec, int k, const ss_orbit_opts *opt,
                       const volatile sig_atomic_t *stop, ss_orbit *out, ss_error *err) {
  osys os;
  orbit_clear(out);
  int rc = osys_desc(&os, sys, p, opt, err);
  if (rc) return rc;
  return shoot(&os, guess, sec, k, opt, stop, out, err, 0);
}

/* The shooting iteration's state from one pass to the next. */
typedef struct shooter {
  ss_sys_state s0;          /* the start on the section */
  double x0[NRM];           /* its reduced coordinates */
  double x_prev[NRM];       /* the start before the last Newton step */
  double last_d_step[NRM];  /* the last Newton step (full length) */
  double lambda, prev_res;  /* the step's damping; the residual before it */
  double best_res;          /* the smallest residual, at iteration best_it */
  int best_it, force_track; /* force_track: follow the series on the next pass */
  int newton;               /* s0 is a Newton iterate (not a given start or a return) */
} shooter;

/* what shoot_update leaves to the iteration */
enum { SH_NEXT, SH_DONE, SH_AGAIN, SH_FAIL };

/* Frees the turning points of the ns series. */
static void free_turns(ss_orbit_series *ser, size_t ns) {
  for (size_t i = 0; i < ns; i++) {
    free(ser[i].turn_t);
    free(ser[i].turn_v);
    ser[i].turn_t = ser[i].turn_v = NULL;
  }
}

/* Moves the start back along the last Newton step to the fraction lambda of it. */
static void back_off(const osys *os, shooter *sh) {
  for (int i = 0; i < os->nr; i++) sh->x0[i] = sh->x_prev[i] + sh->lambda * sh->last_d_step[i];
  lift(os, sh->x0, sh->s0.y);
}

/* Restarts the iteration from the return end (reduced x1) in the modes it arrives in. */
static void adopt_modes(const osys *os, shooter *sh, const ss_sys_state *end, const double *x1) {
  for (int w = 0; w < os->nc; w++) {
    sh->s0.mode[w] = end->mode[w];
    sh->s0.armed[w] = end->armed[w];
  }
  memcpy(sh->x0, x1, sizeof(double) * (size_t)os->nr);
  for (int w = 0; w < os->nc; w++)
    if (sh->s0.mode[w] == SS_STUCK)
      sh->x0[os->nang + os->sys->contact[w].dof] = stuck_rate(os, w);
  lift(os, sh->x0, sh->s0.y);
  sh->lambda = 1;
  sh->prev_res = INFINITY;
  sh->newton = 0;
}

/* Issue 25: a start that is given (the guess, a transient's end) or a
 * return the iteration adopts never holds a contact stuck beyond its static
 * bound r Q tau(0+) (with tau0 = 0 a wheel stuck so carried any torque for a
 * whole pass, the integrator's break-away root starting beyond its zero):
 * such a contact slides in the direction of the torque it needs, as a
 * transient's would, unless it is the section's own: then 1 (no admissible
 * start on this section).  A Newton iterate may lie beyond the bound: the
 * pass from it continues the stuck phase (the section map's smooth
 * extension), which Newton needs (the paper's M0 16000 goes there in its
 * first step and comes back to the orbit; shortened or projected back into
 * the bound, Newton failed there and found other orbits in the paper's
 * attractor analyses); the orbit it converges on must hold (shoot). */
static int keep_bounds(const osys *os, const ss_section *sec, shooter *sh) {
  int c;
  if (sh->newton) return 0;
  while ((c = beyond_bound(os, &sh->s0)) >= 0) {
    if (sec->kind == SS_SEC_STICK && c == sec->wheel) return 1;
    double Mn = ss_system_needed(os->sys, c, sh->s0.y, NULL);
    sh->s0.mode[c] = Mn < 0 ? SS_BACKWARD : SS_FORWARD;
    sh->s0.armed[c] = 0;
  }
  return 0;
}

/* Takes the full Newton step on the n free coordinates idx for the residual r
 * (residual res); nonzero when the Newton matrix is singular. */
static int newton_update(const osys *os, shooter *sh, const pass *ps, const int *idx, int n,
                         const double *r, double res) {
  double DPr[NRM * NRM], A[NRM * NRM], d[NRM];
  const int nr = os->nr;
  reduce_map(os, ps->poincare, DPr);
  for (int a = 0; a < n; a++)
    for (int b = 0; b < n; b++) A[a * n + b] = DPr[idx[a] * nr + idx[b]];
  if (newton_step(A, r, n, d)) return 1;
  sh->prev_res = res;
  sh->lambda = 1;
  memcpy(sh->x_prev, sh->x0, sizeof sh->x0);
  memset(sh->last_d_step, 0, sizeof sh->last_d_step);
  for (int a = 0; a < n; a++) sh->last_d_step[idx[a]] = d[a];
  for (int i = 0; i < nr; i++) sh->x0[i] += sh->last_d_step[i];
  lift(os, sh->x0, sh->s0.y);
  sh->newton = 1;
  return 0;
}

/* After pass it_n returned to the section: the residual, the tests for
 * convergence and stalling, and the next start; an SH_* value (SH_FAIL with
 * *rc the error). */
static int shoot_update(const osys *os, const ss_section *sec, shooter *sh, const tracker *tr,
                        const pass *ps, const ss_orbit_opts *op, int track, int it_n,
                        ss_orbit *out, int *rc, ss_error *err) {
  const ss_orbit_opts o = *op;
  int idx[NRM];
  int n = free_coords(os, sec, &sh->s0, idx);
  double x1[NRM], r[NRM];
  reduce(os, ps->end.y, x1);
  double res = scaled_residual(os, sh->x0, x1, tr, idx, n, o.tol, r);
  int same = 1;
  for (int w = 0; w < os->nc; w++)
    if (ps->end.mode[w] != sh->s0.mode[w]) same = 0;
  out->residual = res;
  out->iterations = it_n;
  if (res < 0.5 * sh->best_res) sh->best_res = res, sh->best_it = it_n;
  if (it_n - sh->best_it >= STALL) { /* no progress: no orbit here */
    *rc = ss_error_set(err, SS_ENOTFOUND,
                       "shooting stalled: the residual has not halved in %d iterations "
                       "(best %.3g at iteration %d, tolerance %g)", STALL, sh->best_res,
                       sh->best_it, o.tol);
    return SH_FAIL;
  }
  if (same && res <= o.tol && track) return SH_DONE;
  if (same && res <= o.tol) { /* converged: once more from here, following the series */
    sh->force_track = 1;
    return SH_AGAIN;
  }
  if (!same) { /* adopt the modes the return arrives in */
    adopt_modes(os, sh, &ps->end, x1);
    return SH_NEXT;
  }
  if (res > sh->prev_res && sh->lambda > 1.0 / 64) { /* damped: back off along the last step */
    sh->lambda /= 2;
    back_off(os, sh);
    return SH_NEXT;
  }
  if (newton_update(os, sh, ps, idx, n, r, res)) {
    *rc = ss_error_set(err, SS_ENOTFOUND, "shooting: singular Newton matrix at iteration %d "
                       "(a multiplier at 1: a fold of cycles?)", it_n);
    return SH_FAIL;
  }
  return SH_NEXT;
}

/* track_first: SHOOT_TRACK to follow the series from the first pass (the
 * guess is known to be converged already), SHOOT_PREDICTED for a guess that
 * a continuation predicts (treated as a Newton iterate: keep_bounds) */
static int shoot(const osys *os, const ss_sys_state *guess, const ss_section *sec, int k,
                 const ss_orbit_opts *opt, const volatile sig_atomic_t *stop, ss_orbit *out,
                 ss_error *err, int track_first) {
  ss_orbit_opts o;
  if (opt) o = *opt; else ss_orbit_opts_default(&o);
  orbit_clear(out);
  int rc = check_opts(&o, err);
  if (!rc) rc = check_section(os, sec, guess, err);
  if (!rc && (k < 1 || k > 8)) rc = ss_error_set(err, SS_EINVAL, "returns per period %d: 1 .. 8", k);
  if (rc) return rc;
  out->section = *sec;
  out->k = k;
  out->tol = o.tol;
  out->nx = os->nx, out->nred = os->nr, out->nc = os->nc;
  size_t ns = series_count(os);
  ss_orbit_series *ser = calloc(ns + 1, sizeof *ser);
  size_t *cap = calloc(ns + 1, sizeof *cap);
  double *last_d = calloc(2 * ns + 1, sizeof *last_d);
  ss_series_info *qinfo = quantity_infos(os);
  pass *psa = malloc(sizeof *psa);
  if (!ser || !cap || !last_d || !psa || (!os->paper && os->nq > 0 && !qinfo)) {
    free(ser), free(cap), free(last_d), free(qinfo), free(psa);
    return ss_error_set(err, SS_ENOMEM, "orbit: out of memory");
  }
  pass *ps = psa;
  shooter sh = {.s0 = *guess, .lambda = 1, .prev_res = INFINITY, .best_res = INFINITY,
                .force_track = track_first & SHOOT_TRACK, .newton = !!(track_first & SHOOT_PREDICTED)};
  sh.s0.t = 0;
  for (int i = os->nx; i < os->dim; i++) sh.s0.y[i] = 0;
  reduce(os, sh.s0.y, sh.x0);
  lift(os, sh.x0, sh.s0.y);
  memcpy(sh.x_prev, sh.x0, sizeof sh.x0);
  int it_n = 0, converged = 0;
  tracker tr;
  for (it_n = 1; it_n <= o.max_iter; it_n++) {
    if (o.progress) /* after the first guess (80%), period k's share of the rest */
      o.progress(o.user,
                 (size_t)((0.8 + 0.2 * ((k - 1) + (double)(it_n - 1) / o.max_iter) / o.max_k) *
                          SS_RUN_PARTS),
                 SS_RUN_PARTS);
    free_turns(ser, ns);
    if (keep_bounds(os, sec, &sh)) {
      rc = ss_error_set(err, SS_ENOTFOUND,
                        "shooting: the section's %s %d cannot stick there (the torque it needs "
                        "exceeds its static bound r Q tau(0+) = %.6g Nm; iteration %d)",
                        os->paper ? "wheel" : "contact", sec->wheel + 1,
                        ss_system_bound(os->sys, sec->wheel), it_n);
      break;
    }
    /* the series are followed only where this pass may be the last one */
    int track = sh.force_track || sh.prev_res <= sqrt(o.tol) || it_n == o.max_iter;
    tracker_init(&tr, os, track, cap, last_d, ser, qinfo);
    rc = one_pass(os, &sh.s0, sec, k, 1, sh.newton, &tr, &o, stop, ps, err);
    add_stats(&out->st, &ps->st);
    if (rc) { /* interrupted or failed: the pass's events are nobody's */
      free(tr.ev);
      break;
    }
    if (!ps->returned) {
      free(tr.ev);
      if (sh.lambda > 1.0 / 64 && it_n > 1) { /* the step went too far: shorten it */
        sh.lambda /= 4;
        back_off(os, &sh);
        continue;
      }
      rc = ss_error_set(err, SS_ENOTFOUND,
                        "no return to the section within %g s (iteration %d): no orbit of %d "
                        "return%s here",
                        o.t_return_max * k, it_n, k, k == 1 ? "" : "s");
      break;
    }
    int next = shoot_update(os, sec, &sh, &tr, ps, &o, track, it_n, out, &rc, err);
    if (next == SH_DONE) {
      converged = 1;
      break;
    }
    free(tr.ev);
    if (next == SH_FAIL) break;
    if (next == SH_AGAIN) it_n--;
  }
  free(cap);
  free(last_d);
  if (!converged) {
    free_turns(ser, ns);
    free(ser);
    free(qinfo);
    free(psa);
    if (rc) return rc;
    return ss_error_set(err, SS_ENOTFOUND,
                        "shooting did not converge in %d iterations (residual %.3g, tolerance %g)",
                        o.max_iter, out->residual, o.tol);
  }
  out->qinfo = qinfo;
  int c = beyond_bound(os, &sh.s0);
  if (c >= 0) { /* not an orbit of the drive: it would break away at once */
    free_turns(ser, ns);
    free(ser);
    free(tr.ev);
    free(psa);
    out->qinfo = NULL;
    free(qinfo);
    return ss_error_set(err, SS_ENOTFOUND, "shooting converged on a state with %s %d stuck "
                        "beyond its static bound (%.6g Nm needed, bound %.6g Nm): not an orbit",
                        os->paper ? "wheel" : "contact", c + 1,
                        ss_system_needed(os->sys, c, sh.s0.y, NULL),
                        ss_system_bound(os->sys, c));
  }
  rc = orbit_finish(os, &sh.s0, ps, &tr, &o, out, err);
  free(psa);
  return rc;
}

/* ---- the orbit a transient reaches ------------------------------------------------- */

typedef struct sticks {
  ss_sys_state last[NCM]; /* the state after the last stick entry of each contact */
  int n[NCM];
  int dim, nc;
} sticks;

static int stick_event(void *ud, const ss_event *ev, const double *yb, const double *ya,
                       const int *mb, const int *ma) {
  (void)yb, (void)mb;
  sticks *s = ud;
  if (ev->kind != SS_EV_STICK) return SS_OK;
  int w = ev->wheel;
  s->n[w]++;
  memset(&s->last[w], 0, sizeof s->last[w]);
  s->last[w].t = ev->t;
  memcpy(s->last[w].y, ya, sizeof(double) * (size_t)s->dim);
  for (int i = 0; i < s->nc; i++) {
    s->last[w].mode[i] = ma[i];
    s->last[w].armed[i] = 0;
  }
  return SS_OK;
}

typedef struct zrange {
  double lo, hi, t_from; /* rad/s, the range of z of coordinate zi (z1) from t_from on */
  int zi;                /* its index in the state */
} zrange;

static int zrange_step(void *ud, const ss_integrator *it, double t0, double t1) {
  (void)t0;
  zrange *z = ud;
  if (t1 < z->t_from) return SS_OK;
  const double *y = ss_integrator_sys_state(it)->y;
  z->lo = fmin(z->lo, y[z->zi]);
  z->hi = fmax(z->hi, y[z->zi]);
  return SS_OK;
}

/* Returns of the transient to the section from s: the spread of successive
 * return points, the amplitude trend, the largest Lyapunov exponent from the
 * section maps' derivatives renormalised at each return. */
static int judge_returns(const osys *os, const ss_sys_state *s, const ss_section *sec,
                         const ss_orbit_opts *o, const volatile sig_atomic_t *stop, ss_orbit *out,
                         ss_error *err) {
  const int nr = os->nr;
  ss_sys_state cur = *s;
  double v[NRM], lsum = 0, tsum = 0;
  for (int i = 0; i < nr; i++) v[i] = 1;
  double xprev[NRM], amp_first = NAN, amp_last = NAN, spread = 0;
  int idx[NRM];
  reduce(os, cur.y, xprev);
  int falling = 0, n = 0;
  double amp_prev = NAN;
  pass *ps = malloc(sizeof *ps);
  double *DPr = malloc(sizeof(double) * NRM * NRM);
  if (!ps || !DPr) {
    free(ps), free(DPr);
    return ss_error_set(err, SS_ENOMEM, "orbit: out of memory");
  }
  for (n = 0; n < o->lyap_returns; n++) {
    tracker tr;
    tracker_init(&tr, os, 0, NULL, NULL, NULL, NULL);
    int rc = one_pass(os, &cur, sec, 1, 1, 0, &tr, o, stop, ps, err);
    add_stats(&out->st, &ps->st);
    free(tr.ev);
    if (rc) {
      free(ps), free(DPr);
      return rc;
    }
    if (!ps->returned) break;
    double x1[NRM], w[NRM], nw = 0;
    reduce(os, ps->end.y, x1);
    int nf = free_coords(os, sec, &cur, idx);
    double d = 0;
    for (int a = 0; a < nf; a++) {
      int i = idx[a];
      double range = tr.range_hi[i] - tr.range_lo[i];
      double scale = fmax(range, idx[a] < os->nang ? SCALE_ANGLE : SCALE_RATE);
      d = fmax(d, fabs(x1[i] - xprev[i]) / scale);
    }
    if (n >= o->lyap_returns / 2) spread = fmax(spread, d);
    double amp = 0;
    for (int c = 0; c < os->nc; c++) {
      int i = os->nang + os->sys->contact[c].dof;
      amp += tr.range_hi[i] - tr.range_lo[i];
    }
    if (n == 0) amp_first = amp;
    if (!isnan(amp_prev)) {
      if (amp < amp_prev) falling++;
    }
    amp_prev = amp_last = amp;
    reduce_map(os, ps->poincare, DPr);
    for (int i = 0; i < nr; i++) {
      w[i] = 0;
      for (int j = 0; j < nr; j++) w[i] += DPr[i * nr + j] * v[j];
      nw += w[i] * w[i];
    }
    nw = sqrt(nw);
    /* Benettin: the first half of the returns only aligns the vector */
    int count = n >= o->lyap_returns / 2;
    if (nw > 0) {
      if (count) lsum += log(nw);
      for (int i = 0; i < nr; i++) v[i] = w[i] / nw;
    }
    if (count) tsum += ps->period;
    out->t_searched += ps->period;
    memcpy(xprev, x1, sizeof x1);
    cur = ps->end;
    cur.t = 0;
  }
  free(ps), free(DPr);
  out->nreturns = n;
  out->spread = spread;
  out->lyapunov = tsum > 0 && n >= 4 ? lsum / tsum : NAN;
  if (n < o->lyap_returns) {
    out->verdict = SS_ORBIT_STEADY; /* the returns stopped: the motion died out */
    out->decay = NAN;
  } else if (falling >= n - 2 && amp_last < amp_first) { /* decays, however slowly */
    out->verdict = SS_ORBIT_STEADY;
    out->decay = pow(amp_last / amp_first, 1.0 / (n - 1));
  } else {
    out->verdict = SS_ORBIT_IRREGULAR;
  }
  return SS_OK;
}

typedef struct scout {
  sticks sk;
  zrange zr;
  int early; /* stop at the second stick entry of wheel 1 */
  const ss_orbit_opts *o; /* its progress */
  double t_start, span, t_next;
  unsigned steps;
} scout;

static int scout_step(void *ud, const ss_integrator *it, double t0, double t1) {
  scout *sc = ud;
  if (sc->o->progress && (t1 >= sc->t_next || ++sc->steps >= 256)) {
    double f = fmin(1, (t1 - sc->t_start) / sc->span);
    sc->o->progress(sc->o->user, (size_t)(0.8 * f * SS_RUN_PARTS), SS_RUN_PARTS);
    sc->t_next = t1 + 1e-3 * sc->span;
    sc->steps = 0;
  }
  return zrange_step(&sc->zr, it, t0, t1);
}

/* The scout stops once the first contact (wheel 1) has stuck twice (or
 * another six times): the last stick entry is then a good enough first
 * guess for Newton. */
#define SCOUT_DONE 100

static int scout_event(void *ud, const ss_event *ev, const double *yb, const double *ya,
                       const int *mb, const int *ma) {
  scout *sc = ud;
  stick_event(&sc->sk, ev, yb, ya, mb, ma);
  if (sc->early && ev->kind == SS_EV_STICK &&
      (sc->sk.n[0] >= 2 || (ev->wheel > 0 && sc->sk.n[ev->wheel] >= 6)))
    return SCOUT_DONE;
  return SS_OK;
}

/* The coordinate whose range the scout follows: a rate section's own, a
 * description's section contact's, else the first contact's (the paper's z1). */
static int scout_dof(const osys *os, const ss_orbit_opts *o) {
  if (o->section == SS_SEC_RATE && o->wheel >= 0 && o->wheel < os->n) return o->wheel;
  if (!os->paper && o->wheel >= 0 && o->wheel < os->nc) return os->sys->contact[o->wheel].dof;
  return os->sys->contact[0].dof;
}

/* The transient from s0: where it sticks, how far z1 ranges in its second
 * half; then the section and a first guess on it. */
static int scout_transient(const osys *os, const ss_sys_state *s0, const ss_orbit_opts *o,
                           const volatile sig_atomic_t *stop, ss_section *sec,
                           ss_sys_state *guess, double *amp, ss_orbit *out, ss_error *err) {
  ss_integrator *it = NULL;
  int rc = ss_sys_integrator_new(os->sys, os->p, s0, 0, &it, err);
  if (rc) return rc;
  scout *scp = calloc(1, sizeof *scp);
  if (!scp) {
    ss_integrator_free(it);
    return ss_error_set(err, SS_ENOMEM, "orbit: out of memory");
  }
  scout *sc = scp;
  sc->sk.dim = os->dim, sc->sk.nc = os->nc;
  double T = o->t_transient > 0 ? o->t_transient : 1e-3;
  sc->zr = (zrange){INFINITY, -INFINITY, s0->t + 0.5 * T, os->n + scout_dof(os, o)};
  sc->early = o->section != SS_SEC_LEVEL && o->section != SS_SEC_RATE;
  sc->o = o, sc->t_start = s0->t, sc->span = T, sc->t_next = s0->t;
  ss_integrator_set_observer(it, scout_step, scout_event, sc);
  int why;
  rc = ss_integrator_advance(it, s0->t + T, NULL, stop, &why, err);
  if (rc == SCOUT_DONE) rc = SS_OK;
  out->t_searched = ss_integrator_sys_state(it)->t - s0->t;
  *amp = sc->zr.hi - sc->zr.lo; /* rad/s of w1 */
  memset(sec, 0, sizeof *sec);
  const char *what = os->paper ? "wheel" : "contact";
  if (!rc) {
    int given = o->wheel >= 0 ? o->wheel : 0; /* the wheel of a given section */
    int w = -1;
    if (o->section == SS_SEC_STICK) w = given;
    else if (o->wheel >= 0) w = o->wheel;
    else
      for (int c = 0; c < os->nc && w < 0; c++)
        if (sc->sk.n[c] >= 2) w = c;
    if (o->section == SS_SEC_LEVEL || o->section == SS_SEC_RATE) w = -1;
    if (sc->zr.lo <= sc->zr.hi) out->z_lo = sc->zr.lo, out->z_hi = sc->zr.hi;
    if (w >= 0 && w < os->nc && sc->sk.n[w] >= 1) {
      sec->kind = SS_SEC_STICK;
      sec->wheel = w;
      *guess = sc->sk.last[w];
    } else if (o->section == SS_SEC_STICK) {
      rc = ss_error_set(err, SS_ENOTFOUND, "%s %d does not stick on the first %g s: no stick "
                        "section (try the level section)", what, given + 1, T);
    } else {
      int rate = o->section == SS_SEC_RATE;
      sec->kind = rate ? SS_SEC_RATE : SS_SEC_LEVEL;
      sec->wheel = o->wheel >= 0 ? o->wheel : 0;
      if (!rate && !os->paper && sec->wheel >= os->nc) sec->wheel = 0;
      sec->level = isnan(o->level) ? 0.5 * (sc->zr.lo + sc->zr.hi) : o->level;
      if (*amp >= o->amp_min || !isnan(o->level)) {
        double t_lim = ss_integrator_sys_state(it)->t + o->t_return_max;
        rc = ss_integrator_advance(it, t_lim, sec, stop, &why, err);
        if (!rc && why != SS_ADV_SECTION) { /* never came back to the level */
          if (*amp >= o->amp_min && !isnan(o->level)) out->level_missed = 1;
          *amp = 0;
        }
        out->t_searched = ss_integrator_sys_state(it)->t - s0->t;
      }
      *guess = *ss_integrator_sys_state(it);
    }
  }
  add_stats(&out->st, ss_integrator_stats(it));
  ss_integrator_free(it);
  free(scp);
  return rc;
}

static int orbit_find(const osys *os, const ss_sys_state *s0p, const ss_orbit_opts *op,
                      const volatile sig_atomic_t *stop, ss_orbit *out, ss_error *err) {
  const ss_orbit_opts o = *op;
  /* a start with a contact stuck beyond its bound (a state from elsewhere)
   * slides from the start, as a transient's would (issue 25) */
  ss_sys_state s0v = *s0p;
  const ss_sys_state *s0 = &s0v;
  for (int c; (c = beyond_bound(os, &s0v)) >= 0;) {
    s0v.mode[c] = ss_system_needed(os->sys, c, s0v.y, NULL) < 0 ? SS_BACKWARD : SS_FORWARD;
    s0v.armed[c] = 0;
  }
  ss_section sec;
  ss_sys_state *gp = malloc(sizeof *gp);
  if (!gp) return ss_error_set(err, SS_ENOMEM, "orbit: out of memory");
  ss_sys_state *guess = gp;
  double amp = 0;
  ss_stats st = {0};
  int rc = scout_transient(os, s0, &o, stop, &sec, guess, &amp, out, err);
  if (rc) {
    free(gp);
    return rc;
  }
  st = out->st;
  double t_searched = out->t_searched, z_lo = out->z_lo, z_hi = out->z_hi;
  if (sec.kind != SS_SEC_STICK && !(amp >= o.amp_min)) {
    out->verdict = SS_ORBIT_STEADY;
    out->section = sec;
    out->sys_x0 = *guess;
    if (os->paper) to_paper(guess, &out->x0);
    out->nreturns = 0;
    free(gp);
    return SS_OK;
  }
  ss_error e2;
  for (int k = 1; k <= o.max_k; k++) {
    if (o.progress)
      o.progress(o.user, (size_t)((0.8 + 0.2 * (k - 1) / o.max_k) * SS_RUN_PARTS), SS_RUN_PARTS);
    ss_orbit_free(out);
    rc = shoot(os, guess, &sec, k, &o, stop, out, &e2, 0);
    add_stats(&st, &out->st);
    out->st = st;
    out->t_searched = t_searched;
    out->z_lo = z_lo, out->z_hi = z_hi;
    if (rc == SS_OK) {
      free(gp);
      return SS_OK;
    }
    if (rc != SS_ENOTFOUND) {
      if (err) *err = e2;
      free(gp);
      return rc;
    }
  }
  /* no periodic orbit near the transient: judge its returns */
  int iters = out->iterations;
  double res = out->residual;
  ss_orbit_free(out);
  orbit_clear(out);
  out->z_lo = z_lo, out->z_hi = z_hi;
  out->section = sec;
  out->sys_x0 = *guess;
  if (os->paper) to_paper(guess, &out->x0);
  out->nx = os->nx, out->nred = os->nr, out->nc = os->nc;
  out->st = st;
  out->t_searched = t_searched;
  out->iterations = iters;
  out->residual = res;
  out->tol = o.tol;
  rc = judge_returns(os, guess, &sec, &o, stop, out, err);
  free(gp);
  return rc;
}

int ss_orbit_find(const ss_params *p, const ss_sim_state *start, const ss_orbit_opts *opt,
                  const volatile sig_atomic_t *stop, ss_orbit *out, ss_error *err) {
  ss_orbit_opts o;
  if (opt) o = *opt; else ss_orbit_opts_default(&o);
  orbit_clear(out);
  int rc = check_opts(&o, err);
  if (!rc) rc = ss_params_need_plain(p, "limit cycles", err);
  if (rc) return rc;
  osys os;
  rc = osys_paper(&os, p, err);
  if (rc) return rc;
  ss_sim_state s0;
  if (start) s0 = *start; else ss_sim_state_initial(p, &s0);
  ss_sys_state g;
  from_paper(&s0, &g);
  rc = orbit_find(&os, &g, &o, stop, out, err);
  osys_free(&os);
  return rc;
}

int ss_sys_orbit_find(const ss_system *sys, const ss_params *p, const ss_sys_state *start,
                      const ss_orbit_opts *opt, const volatile sig_atomic_t *stop, ss_orbit *out,
                      ss_error *err) {
  ss_orbit_opts o;
  if (opt) o = *opt; else ss_orbit_opts_default(&o);
  orbit_clear(out);
  int rc = check_opts(&o, err);
  if (rc) return rc;
  if (sys->paper && (rc = ss_params_need_plain(p, "limit cycles", err))) return rc;
  osys os;
  rc = osys_desc(&os, sys, p, &o, err);
  if (rc) return rc;
  ss_sys_state g;
  if (start) g = *start; else ss_sys_initial_state(sys, &g);
  return orbit_find(&os, &g, &o, stop, out, err);
}

/* ---- fatigue on the exact turning points ---------------------------------------------- */

int ss_orbit_fatigue(const ss_orbit *orb, const char *series, const ss_sn_curve *sn,
                     ss_rainflow *rf, ss_damage *out, ss_error *err) {
  if (!orb || !orb->converged || orb->verdict != SS_ORBIT_CYCLE)
    return ss_error_set(err, SS_EINVAL, "fatigue: the orbit is not a converged cycle");
  const ss_orbit_series *s = ss_orbit_series_find(orb, series);
  if (!s) return ss_error_set(err, SS_EINVAL, "fatigue: no series '%s' on the orbit", series);
  size_t n = s->nturn;
  /* the periodic load: turning points plus the extremes, from the largest */
  double *x = malloc(sizeof(double) * (n + 2));
  if (!x) return ss_error_set(err, SS_ENOMEM, "fatigue: out of memory");
  size_t big = 0;
  for (size_t i = 1; i < n; i++)
    if (s->turn_v[i] > s->turn_v[big]) big = i;
  size_t m = 0;
  if (n < 2) {
    x[m++] = s->max, x[m++] = s->min, x[m++] = s->max;
  } else {
    for (size_t k = 0; k <= n; k++) x[m++] = s->turn_v[(big + k) % n];
  }
  ss_rainflow r;
  int rc = ss_rainflow_count(x, m, 0, &r, err);
  free(x);
  if (rc) return rc;
  rc = ss_miner_damage(&r, sn, orb->period, out, err);
  if (rf && !rc)
    *rf = r;
  else
    ss_rainflow_free(&r);
  return rc;
}

/* ---- branches of cycles: pseudo-arclength continuation --------------------------- */

void ss_cycle_branch_opts_default(ss_cycle_branch_opts *o) {
  o->ds = 0.02;
  o->ds_min = 1e-4;
  o->ds_max = 0.1;
  o->max_points = 400;
  o->tol = 1e-5;
  o->max_iter = 6;
  o->progress = NULL;
  o->user = NULL;
  o->dir = 0;
  o->stop_after = 0;
}

void ss_cycle_branch_free(ss_cycle_branch *b) {
  if (!b) return;
  free(b->pt);
  b->pt = NULL;
  b->n = 0;
}

#define NA (NRM + 1) /* free coordinates and the parameter, at most */

/* The continuation's fixed data: the section, the discrete state on it, the
 * free coordinates and the scales in which the arclength is measured.  The
 * paper's drive (d NULL): the parameter table's entry pi; a description d:
 * its parameter pname, the system rebuilt at every value, the series qty. */
typedef struct cont {
  const ss_params *p;
  const ss_param_info *pi;
  const ss_drive *d;
  const char *pname;
  const ss_quantity *qty;
  int nq, q_w, q_m;  /* the quantities that give a description's w1, Mshaft columns */
  int nr, nang;      /* the reduced coordinates, the angles among them */
  ss_section sec;
  int k;
  ss_sys_state s0;
  int idx[NRM], n;
  double sx[NRM], sl; /* scales of the free coordinates and of the parameter */
  double xfix[NRM];   /* the full reduced state (the fixed coordinates' values) */
  double range[NRM];  /* the reduced coordinates' ranges on the last point_data cycle */
  double D[NRM * NRM]; /* the reduced section map's derivative of the last variational pass */
  int have_D;
  /* a return whose wheels' modes differ from the section state's: the
   * arriving state and the parameter (for switching to the other side) */
  int mode_changed;
  ss_sys_state mc_end;
  double mc_lam;
  ss_orbit_opts oo;
  const volatile sig_atomic_t *stop;
  ss_stats st;
} cont;

/* A point in scaled coordinates: v[0..n-1] = x_F / sx, v[n] = lambda / sl. */
static void point_state(const cont *c, const double *v, double *x, double *lam) {
  memcpy(x, c->xfix, sizeof(double) * (size_t)c->nr);
  for (int a = 0; a < c->n; a++) x[c->idx[a]] = v[a] * c->sx[a];
  *lam = v[c->n] * c->sl;
}

static int params_at(const cont *c, double lam, ss_params *q, ss_error *err) {
  *q = *c->p;
  return c->d ? SS_OK : ss_param_set(q, c->pi, lam, err);
}

/* The system at the parameter's value lam: the paper's drive of the table
 * with pi at lam (q holds those parameters; os reads them), or the
 * description with pname at lam (q the solver's settings). */
static int cont_osys(const cont *c, double lam, osys *os, ss_params *q, ss_error *err) {
  int rc = params_at(c, lam, q, err);
  if (rc) return rc;
  if (!c->d) return osys_paper(os, q, err);
  memset(os, 0, sizeof *os);
  ss_drive *dd = malloc(sizeof *dd);
  os->own = malloc(sizeof *os->own);
  if (!dd || !os->own) {
    free(dd), free(os->own);
    os->own = NULL;
    return ss_error_set(err, SS_ENOMEM, "orbit: out of memory");
  }
  *dd = *c->d;
  rc = ss_drive_set(dd, c->pname, lam, err);
  if (!rc) rc = ss_system_build_ctl(dd, (int)q->friction, q->eps, q, os->own, err);
  free(dd);
  if (rc) {
    free(os->own);
    os->own = NULL;
    return rc;
  }
  osys_setup(os, os->own, q);
  os->qty = c->qty, os->nq = c->nq;
  return SS_OK;
}

/* One section return from (x, lam): the end state and the section map's
 * derivative (reduced).  With orb (not NULL) the pass follows the series and
 * orb receives the orbit through (x, lam) as if it had converged there (the
 * caller judges the residual); otherwise orb is untouched.  st receives the
 * integrator's statistics. */
static int cont_pass(const cont *c, const double *x, double lam, int variational, double *x1,
                     double *DPr, double *range, ss_orbit *orb, ss_stats *st, cont *mc,
                     ss_error *err) {
  ss_params q;
  osys os;
  int rc = cont_osys(c, lam, &os, &q, err);
  if (rc) return rc;
  ss_sys_state s = c->s0;
  s.t = 0;
  lift(&os, x, s.y);
  size_t ns = orb ? series_count(&os) : 0;
  ss_orbit_series *ser = NULL;
  size_t *cap = NULL;
  double *last_d = NULL;
  ss_series_info *qinfo = NULL;
  if (orb) {
    ser = calloc(ns + 1, sizeof *ser);
    cap = calloc(ns + 1, sizeof *cap);
    last_d = calloc(2 * ns + 1, sizeof *last_d);
    qinfo = quantity_infos(&os);
    if (!ser || !cap || !last_d || (!os.paper && os.nq > 0 && !qinfo)) {
      free(ser), free(cap), free(last_d), free(qinfo);
      osys_free(&os);
      return ss_error_set(err, SS_ENOMEM, "orbit: out of memory");
    }
  }
  pass *psa = malloc(sizeof *psa);
  if (!psa) {
    free(ser), free(cap), free(last_d), free(qinfo);
    osys_free(&os);
    return ss_error_set(err, SS_ENOMEM, "orbit: out of memory");
  }
  pass *ps = psa;
  tracker tr;
  tracker_init(&tr, &os, orb != NULL, cap, last_d, ser, qinfo);
  rc = one_pass(&os, &s, &c->sec, c->k, variational, 1, &tr, &c->oo, c->stop, ps, err);
  add_stats(st, &ps->st);
  if (!rc && !ps->returned)
    rc = ss_error_set(err, SS_ENOTFOUND, "no return to the section at %s = %g", c->pname, lam);
  for (int w = 0; w < os.nc && !rc; w++)
    if (ps->end.mode[w] != s.mode[w]) {
      rc = ss_error_set(err, SS_ENOTFOUND, "the %s' modes on the section change at %s = %g",
                        c->d ? "contacts" : "wheels", c->pname, lam);
      if (mc) {
        mc->mode_changed = 1;
        mc->mc_end = ps->end;
        mc->mc_lam = lam;
      }
    }
  if (!rc) {
    reduce(&os, ps->end.y, x1);
    if (DPr) reduce_map(&os, ps->poincare, DPr);
    if (range)
      for (int i = 0; i < os.nr; i++) range[i] = tr.range_hi[i] - tr.range_lo[i];
  }
  if (!rc && orb) {
    orbit_clear(orb);
    orb->section = c->sec;
    orb->k = c->k;
    orb->tol = c->oo.tol;
    orb->iterations = 1;
    orb->st = ps->st;
    orb->qinfo = qinfo;
    rc = orbit_finish(&os, &s, ps, &tr, &c->oo, orb, err); /* takes ser and tr.ev */
    if (rc) ss_orbit_free(orb);
  } else {
    for (size_t i = 0; i < ns; i++) free(ser[i].turn_t), free(ser[i].turn_v);
    free(ser);
    free(tr.ev);
    free(qinfo);
  }
  free(cap);
  free(last_d);
  free(psa);
  osys_free(&os);
  return rc;
}

/* The parameter column's pass, run beside the main pass on a second thread. */
typedef struct fd_job {
  const cont *c;
  const double *x;
  double lam;
  double x2[NRM];
  ss_stats st;
  ss_error err;
  int rc;
} fd_job;

static void *fd_thread(void *arg) {
  fd_job *j = arg;
  j->rc = cont_pass(j->c, j->x, j->lam, 0, j->x2, NULL, NULL, NULL, &j->st, NULL, &j->err);
  return NULL;
}

/* G(v) (scaled residual, n) and its Jacobian (n x (n+1), scaled); the
 * parameter column by a forward difference when new_column is set (the
 * difference's pass runs on a second thread beside the variational one),
 * else J's last column is kept from before (a chord in the parameter).  orb:
 * as in cont_pass. */
static int cont_eval(cont *c, const double *v, int new_column, double *G, double *J,
                     ss_orbit *orb, ss_error *err) {
  double x[NRM], lam, x1[NRM], DPr[NRM * NRM];
  point_state(c, v, x, &lam);
  /* the predictor's pass: the state columns from the last variational pass
   * (a chord: a pass without the variational equations costs half) */
  int chord = new_column && c->have_D && !orb;
  fd_job job;
  memset(&job, 0, sizeof job);
  job.c = c, job.x = x, job.lam = lam + 1e-4 * c->sl;
  pthread_t th;
  int threaded = new_column && pthread_create(&th, NULL, fd_thread, &job) == 0;
  int rc = cont_pass(c, x, lam, !chord, x1, chord ? NULL : DPr, NULL, orb, &c->st, c, err);
  if (threaded) pthread_join(th, NULL);
  const size_t dbytes = sizeof(double) * (size_t)(c->nr * c->nr);
  if (!rc && chord) memcpy(DPr, c->D, dbytes);
  else if (!rc) memcpy(c->D, DPr, dbytes), c->have_D = 1;
  else if (new_column && !rc) fd_thread(&job);
  add_stats(&c->st, &job.st);
  if (!rc && new_column && job.rc) {
    rc = job.rc;
    if (err) *err = job.err;
    if (orb) ss_orbit_free(orb);
  }
  if (rc) return rc;
  int n = c->n;
  for (int a = 0; a < n; a++) {
    int i = c->idx[a];
    G[a] = (x1[i] - x[i]) / c->sx[a];
    for (int b = 0; b < n; b++)
      J[a * (n + 1) + b] = (DPr[i * c->nr + c->idx[b]] - (a == b)) * c->sx[b] / c->sx[a];
  }
  if (new_column) {
    double h = job.lam - lam;
    for (int a = 0; a < n; a++) {
      int i = c->idx[a];
      J[a * (n + 1) + n] = (job.x2[i] - x1[i]) / h * c->sl / c->sx[a];
    }
  }
  return SS_OK;
}

/* The unit tangent of the branch at a point with Jacobian J, oriented along
 * the previous tangent t (or along +lambda when t is NULL). */
static int tangent(const cont *c, const double *J, const double *t, double *tn) {
  int n = c->n, m = n + 1;
  double A[NA * NA] = {0}, b[NA] = {0};
  for (int a = 0; a < n; a++) {
    for (int j = 0; j < m; j++) A[a * m + j] = J[a * m + j];
    b[a] = 0;
  }
  for (int j = 0; j < m; j++) A[n * m + j] = t ? t[j] : (j == n);
  b[n] = 1;
  if (solve_n(A, b, m, tn)) return 1;
  double nn = 0, dot = 0;
  for (int j = 0; j < m; j++) nn += tn[j] * tn[j];
  nn = sqrt(nn);
  for (int j = 0; j < m; j++) tn[j] /= nn, dot += tn[j] * (t ? t[j] : (j == n));
  if (dot < 0)
    for (int j = 0; j < m; j++) tn[j] = -tn[j];
  return 0;
}

/* Newton on G(v) = 0 with the arclength condition t . (v - vp) = 0 from the
 * prediction vp.  On success v holds the point and J its Jacobian. */
static int correct(cont *c, const double *vp, const double *t, int max_iter, double tol,
                   double *v, double *J, int *iters, ss_orbit *orb, ss_error *err) {
  int n = c->n, m = n + 1;
  memcpy(v, vp, sizeof(double) * m);
  double G[NRM], A[NA * NA], b[NA], d[NA];
  orbit_clear(orb);
  for (int it = 0; it < max_iter; it++) {
    /* from the first correction on, the pass is the point's orbit if it converges */
    ss_orbit_free(orb);
    int rc = cont_eval(c, v, it == 0, G, J, it > 0 ? orb : NULL, err);
    if (rc) return rc;
    double worst = 0;
    for (int a = 0; a < n; a++) worst = fmax(worst, fabs(G[a]));
    double arc = 0;
    for (int j = 0; j < m; j++) arc += t[j] * (v[j] - vp[j]);
    if (worst <= tol && it > 0) {
      *iters = it;
      return SS_OK;
    }
    for (int a = 0; a < n; a++) {
      for (int j = 0; j < m; j++) A[a * m + j] = J[a * m + j];
      b[a] = -G[a];
    }
    for (int j = 0; j < m; j++) A[n * m + j] = t[j];
    b[n] = -arc;
    if (solve_n(A, b, m, d)) {
      ss_orbit_free(orb);
      return ss_error_set(err, SS_ENOTFOUND, "singular corrector matrix");
    }
    for (int j = 0; j < m; j++) v[j] += d[j];
  }
  ss_orbit_free(orb);
  return ss_error_set(err, SS_ENOTFOUND, "the corrector did not converge in %d iterations",
                      max_iter);
}

static void point_from_orbit(cont *c, double lam, const ss_params *qp, const ss_sys_state *s,
                             const ss_orbit *op, ss_cycle_point *pt);

/* The full cycle at a corrected point (one tracked pass). */
static int point_data(cont *c, const double *v, ss_cycle_point *pt, ss_error *err) {
  double x[NRM], lam;
  point_state(c, v, x, &lam);
  ss_params q;
  if (params_at(c, lam, &q, err)) return SS_EINVAL;
  osys os;
  int rc = cont_osys(c, lam, &os, &q, err);
  if (rc) return rc;
  ss_sys_state s = c->s0;
  s.t = 0;
  lift(&os, x, s.y);
  ss_orbit *o = malloc(sizeof *o);
  if (!o) {
    osys_free(&os);
    return ss_error_set(err, SS_ENOMEM, "orbit: out of memory");
  }
  ss_orbit_opts oo = c->oo;
  oo.tol = fmax(oo.tol, 1e-5);
  rc = shoot(&os, &s, &c->sec, c->k, &oo, c->stop, o, err, SHOOT_TRACK | SHOOT_PREDICTED);
  add_stats(&c->st, &o->st);
  osys_free(&os);
  if (rc) {
    ss_orbit_free(o);
    free(o);
    return rc;
  }
  point_from_orbit(c, lam, &q, &s, o, pt);
  ss_orbit_free(o);
  free(o);
  return SS_OK;
}

/* The branch point of the orbit o through s at lam (parameters q); the
 * coordinates' ranges on it become the continuation's next scales. */
static void point_from_orbit(cont *c, double lam, const ss_params *qp, const ss_sys_state *s,
                             const ss_orbit *op, ss_cycle_point *pt) {
  const ss_orbit *const o_ = op;
#define o (*o_)
  const ss_params q = *qp;
  memset(pt, 0, sizeof *pt);
  pt->lambda = lam;
  pt->period = o.period;
  if (c->d) {
    const ss_orbit_series *w1 = c->q_w >= 0 && (size_t)c->q_w < o.nseries ? &o.series[c->q_w] : NULL;
    const ss_orbit_series *ms = c->q_m >= 0 && (size_t)c->q_m < o.nseries ? &o.series[c->q_m] : NULL;
    pt->w1_min = w1 ? w1->min : NAN, pt->w1_max = w1 ? w1->max : NAN;
    pt->Mshaft_min = ms ? ms->min : NAN, pt->Mshaft_max = ms ? ms->max : NAN;
  } else {
    const ss_orbit_series *w1 = ss_orbit_series_find(&o, "w1"), *ms = ss_orbit_series_find(&o, "Mshaft");
    pt->w1_min = w1->min, pt->w1_max = w1->max;
    pt->Mshaft_min = ms->min, pt->Mshaft_max = ms->max;
  }
  pt->mu_max = o.mu_max;
  pt->stability = o.stability;
  memcpy(pt->mult_re, o.mult_re, sizeof pt->mult_re);
  memcpy(pt->mult_im, o.mult_im, sizeof pt->mult_im);
  memcpy(pt->mult_kind, o.mult_kind, sizeof pt->mult_kind);
  pt->nstick[0] = o.nstick[0], pt->nstick[1] = o.nstick[1];
  pt->stick_frac[0] = o.stick_frac[0], pt->stick_frac[1] = o.stick_frac[1];
  for (size_t i = 0; i < o.nev; i++) pt->nevents += o.ev[i].kind != SS_EV_ARM;
  pt->sys_x0 = *s;
  if (c->d) { /* the pass's own ranges of the reduced coordinates */
    for (int i = 0; i < c->nr; i++) c->range[i] = o.xrange[i];
    return;
  }
  to_paper(s, &pt->x0);
  /* the reduced coordinates' ranges, from the series that are linear in them */
  const char *nm[NR] = {"Mshaft", "Mcoupling", "w1", "w2", "wr"};
  double per[NR] = {q.k1, q.kr, 1, 1, 1};
  for (int i = 0; i < NR; i++) {
    const ss_orbit_series *r = ss_orbit_series_find(&o, nm[i]);
    c->range[i] = r ? (r->max - r->min) / per[i] : NAN;
  }
#undef o
}

/* The point of a corrected orbit (from correct) at v; frees orb. */
static void point_of(cont *c, const double *v, ss_orbit *orb, ss_cycle_point *pt) {
  double x[NRM], lam;
  point_state(c, v, x, &lam);
  ss_params q = *c->p;
  ss_error e;
  ss_sys_state s = c->s0;
  s.t = 0;
  if (c->d) {
    /* the lift writes the mechanical state only: the section state's own
     * reduction (the description's does not depend on the parameter) */
    s = orb->sys_x0;
  } else {
    ss_param_set(&q, c->pi, lam, &e);
    osys os;
    osys_paper_reduction(&os, &q);
    lift(&os, x, s.y);
  }
  point_from_orbit(c, lam, &q, &s, orb, pt);
  ss_orbit_free(orb);
}

/* New scales for the free coordinates from the last point's ranges; the
 * point v and the tangent t are carried over into them (t renormalised). */
static void rescale(cont *c, double *v, double *t, double *tp) {
  int n = c->n;
  double nn = 0, np = 0;
  for (int a = 0; a < n; a++) {
    double r = c->range[c->idx[a]];
    double sx = fmax(isfinite(r) ? r : c->sx[a], c->idx[a] < c->nang ? SCALE_ANGLE : SCALE_RATE);
    v[a] *= c->sx[a] / sx;
    t[a] *= c->sx[a] / sx;
    tp[a] *= c->sx[a] / sx;
    c->sx[a] = sx;
  }
  for (int j = 0; j <= n; j++) nn += t[j] * t[j], np += tp[j] * tp[j];
  nn = sqrt(nn), np = sqrt(np);
  for (int j = 0; j <= n; j++) t[j] /= nn, tp[j] /= np > 0 ? np : 1;
}

/* The free multiplier nearest the unit circle. */
static int critical_mult(const ss_cycle_point *pt) {
  int best = -1;
  for (int i = 0; i < NR; i++)
    if (pt->mult_kind[i] == SS_MULT_FREE &&
        (best < 0 || fabs(hypot(pt->mult_re[i], pt->mult_im[i]) - 1) <
                         fabs(hypot(pt->mult_re[best], pt->mult_im[best]) - 1)))
      best = i;
  return best;
}

static void add_special(ss_cycle_branch *b, int kind, double lam, double period, double re,
                        double im, const char *what) {
  if (b->nspecial >= SS_BRANCH_MAX_SPECIAL) return;
  ss_cycle_special *sp = &b->special[b->nspecial++];
  sp->kind = kind, sp->lambda = lam, sp->period = period, sp->mu_re = re, sp->mu_im = im;
  sp->point = b->n - 1;
  snprintf(sp->what, sizeof sp->what, "%s", what);
}

/* Locates a sign change of f between a (s = 0) and the next point (s = ds)
 * along a's tangent by the secant rule on corrected points; f is the
 * point's mu_max - 1 (which = 0), the event-sequence test (which = 1, by
 * bisection) or the parameter component of the branch's tangent (which = 2:
 * a fold). */
static int locate(cont *c, const double *va, const double *ta, double ds, double fa, double fb,
                  int which, const ss_cycle_point *ref, const ss_cycle_branch_opts *o,
                  ss_cycle_point *out, ss_error *err) {
  int m = c->n + 1;
  double lo = 0, hi = ds, flo = fa, fhi = fb;
  int found = 0;
  for (int it = 0; it < 6; it++) {
    double sm = which != 1 && fhi != flo ? lo + (hi - lo) * flo / (flo - fhi) : 0.5 * (lo + hi);
    if (!(sm > lo && sm < hi)) sm = 0.5 * (lo + hi);
    double vp[NA], v[NA], J[NRM * NA];
    for (int j = 0; j < m; j++) vp[j] = va[j] + sm * ta[j];
    int iters;
    ss_orbit orb;
    if (correct(c, vp, ta, o->max_iter, o->tol, v, J, &iters, &orb, err)) break;
    ss_cycle_point pt;
    point_of(c, v, &orb, &pt);
    double tn[NA];
    if (which == 2 && tangent(c, J, ta, tn)) break;
    double f = which == 0   ? pt.mu_max - 1
               : which == 2 ? tn[c->n]
               : (pt.nstick[0] == ref->nstick[0] && pt.nstick[1] == ref->nstick[1] &&
                  pt.nevents == ref->nevents)
                   ? -1
                   : 1;
    *out = pt;
    found = 1;
    if ((f > 0) == (flo > 0)) lo = sm, flo = f;
    else hi = sm, fhi = f;
  }
  return found ? SS_OK : SS_ENOTFOUND;
}

static int push_point(ss_cycle_branch *b, size_t *cap, const ss_cycle_point *pt) {
  if (b->n == *cap) {
    size_t nc = *cap ? 2 * *cap : 64;
    ss_cycle_point *np = realloc(b->pt, nc * sizeof *np);
    if (!np) return SS_ENOMEM;
    b->pt = np;
    *cap = nc;
  }
  b->pt[b->n++] = *pt;
  return SS_OK;
}

static int events_differ(const ss_cycle_point *A, const ss_cycle_point *B) {
  return A->nstick[0] != B->nstick[0] || A->nstick[1] != B->nstick[1] ||
         A->nevents != B->nevents;
}

/* "the event sequence changes WHERE: ..." from cycle A to cycle B. */
static void events_what(const ss_cycle_point *A, const ss_cycle_point *B, const char *where,
                        char *what, size_t size) {
  /* a wheel whose stick phase vanishes or appears: grazing of zero slip */
  char gz[48] = "";
  for (int w = 0; w < 2 && !*gz; w++)
    if ((A->nstick[w] > 0) != (B->nstick[w] > 0))
      snprintf(gz, sizeof gz, "; wheel %d %s sticking", w + 1, A->nstick[w] ? "stops" : "starts");
  snprintf(what, size, "the event sequence changes %s: stick entries a period %d/%d -> %d/%d "
           "(wheel 1/2), %d -> %d events%s", where, A->nstick[0], A->nstick[1], B->nstick[0],
           B->nstick[1], A->nevents, B->nevents, gz);
}

/* The special points between the last two points of the branch. */
static void specials(cont *c, ss_cycle_branch *b, const double *va, const double *ta, double ds,
                     double tl_prev, double tl_new, const ss_cycle_branch_opts *o) {
  const ss_cycle_point *A = &b->pt[b->n - 2], *B = &b->pt[b->n - 1];
  char what[160];
  ss_error e;
  if (tl_prev * tl_new < 0 && b->n >= 3) {
    /* the vertex of the parabola through the last three points in lambda */
    const ss_cycle_point *Z = &b->pt[b->n - 3];
    double l0 = Z->lambda, l1 = A->lambda, l2 = B->lambda;
    double lf = l1;
    double den = l0 - 2 * l1 + l2;
    if (fabs(den) > 0) lf = l1 - (l2 - l0) * (l2 - l0) / (8 * den);
    lf = fmax(fmin(lf, fmax(l0, fmax(l1, l2)) + fabs(l2 - l0)), fmin(l0, fmin(l1, l2)) - fabs(l2 - l0));
    double Tf = A->period;
    /* located: where the tangent's parameter component vanishes along the step */
    ss_cycle_point at;
    if (locate(c, va, ta, ds, tl_prev, tl_new, 2, A, o, &at, &e) == SS_OK)
      lf = at.lambda, Tf = at.period;
    snprintf(what, sizeof what, "fold of cycles: the branch turns back at %s = %.6g (period %.6g "
             "s); a multiplier passes +1", c->pname, lf, Tf);
    add_special(b, SS_CP_FOLD, lf, Tf, 1, 0, what);
  }
  if ((A->mu_max - 1) * (B->mu_max - 1) < 0) {
    ss_cycle_point at = *B;
    locate(c, va, ta, ds, A->mu_max - 1, B->mu_max - 1, 0, A, o, &at, &e);
    int cm = critical_mult(&at);
    double re = cm >= 0 ? at.mult_re[cm] : NAN, im = cm >= 0 ? at.mult_im[cm] : 0;
    int kind = fabs(im) > 1e-6 ? SS_CP_NS : re < 0 ? SS_CP_PD : SS_CP_STAB_REAL;
    int fold_here = b->nspecial > 0 && b->special[b->nspecial - 1].kind == SS_CP_FOLD &&
                    fabs(b->special[b->nspecial - 1].lambda - at.lambda) <= fabs(B->lambda - A->lambda);
    if (!(kind == SS_CP_STAB_REAL && fold_here)) {
      snprintf(what, sizeof what, "%s at %s = %.6g: the cycle %s (multiplier %.4g%+.4gi)",
               kind == SS_CP_NS   ? "Neimark-Sacker (a complex pair on the unit circle)"
               : kind == SS_CP_PD ? "period doubling (a multiplier at -1)"
                                  : "a real multiplier at +1 (branch point)",
               c->pname, at.lambda, B->mu_max > 1 ? "loses stability" : "becomes stable", re, im);
      add_special(b, kind, at.lambda, at.period, re, im, what);
    }
  }
  if (events_differ(A, B)) {
    ss_cycle_point at = *B;
    locate(c, va, ta, ds, -1, 1, 1, A, o, &at, &e);
    char where[64];
    snprintf(where, sizeof where, "near %s = %.6g", c->pname, at.lambda);
    events_what(A, B, where, what, sizeof what);
    add_special(b, SS_CP_EVENTS, at.lambda, at.period, NAN, NAN, what);
  }
}

static const char *mode_name(int m) {
  return m == SS_STUCK ? "stuck" : m == SS_FORWARD ? "sliding forward" : "sliding backward";
}

/* Shooting at lam from the guess g as a continuation predicts it
 * (the paper's drive: as ss_orbit_shoot, the guess a Newton iterate). */
static int cont_shoot(const cont *c, double lam, const ss_sys_state *g, ss_orbit *on,
                      ss_error *err) {
  orbit_clear(on);
  ss_params q;
  osys os;
  int rc = cont_osys(c, lam, &os, &q, err);
  if (rc) return rc;
  rc = shoot(&os, g, &c->sec, c->k, &c->oo, c->stop, on, err, SHOOT_PREDICTED);
  osys_free(&os);
  return rc;
}

/* The free coordinates of the section state s (idx) and its reduced state
 * (x) at lam; returns their number, -1 when the system cannot be built. */
static int cont_coords(const cont *c, double lam, const ss_sys_state *s, int *idx, double *x) {
  ss_params q;
  osys os;
  ss_error e;
  if (!c->d) {
    if (params_at(c, lam, &q, &e)) q = *c->p;
    osys_paper_reduction(&os, &q);
    ss_sim_state sp;
    to_paper(s, &sp);
    ss_sys_state g;
    from_paper(&sp, &g);
    reduce(&os, g.y, x);
    return free_coords(&os, &c->sec, &g, idx);
  }
  if (cont_osys(c, lam, &os, &q, &e)) return -1;
  reduce(&os, s->y, x);
  int n = free_coords(&os, &c->sec, s, idx);
  osys_free(&os);
  return n;
}

/* Where a return arrives on the section in other modes (c->mc_end at
 * c->mc_lam): shooting from there with the new modes; when that gives the
 * same cycle (its period within 5% of the last point's), the continuation's
 * section state, free coordinates, scales, point v and tangent t (oriented
 * as before in the parameter) are renewed from it, the point is added and
 * the change is an EVENTS special point.  SS_ENOTFOUND otherwise (nothing
 * changed). */
static int switch_modes(cont *c, ss_cycle_branch *b, size_t *cap, double *v, double *t) {
  double lam = c->mc_lam;
  ss_params q;
  ss_error e;
  if (params_at(c, lam, &q, &e)) return SS_EINVAL;
  ss_sys_state g = c->mc_end;
  g.t = 0;
  if (c->d) {
    ss_params qq;
    osys os;
    if (cont_osys(c, lam, &os, &qq, &e)) return SS_EINVAL;
    for (int w = 0; w < os.nc; w++)
      if (g.mode[w] == SS_STUCK) g.y[os.n + dof_of(&os, w)] = stuck_rate(&os, w);
    osys_free(&os);
  } else {
    for (int w = 0; w < 2; w++)
      if (g.mode[w] == SS_STUCK) g.y[SS_Z1 + w] = 0;
  }
  ss_orbit on;
  int rc = cont_shoot(c, lam, &g, &on, &e);
  add_stats(&c->st, &on.st);
  /* the last point (push_point below may move the points) */
  const ss_cycle_point L = b->pt[b->n - 1];
  const double L_lambda = L.lambda, L_period = L.period;
  if (rc || on.verdict != SS_ORBIT_CYCLE || fabs(on.period - L_period) > 0.05 * L_period) {
    ss_orbit_free(&on);
    return SS_ENOTFOUND;
  }
  cont *save = malloc(sizeof *save);
  if (!save) {
    ss_orbit_free(&on);
    return SS_ENOTFOUND;
  }
  *save = *c;
  int om[SS_SYS_NC_MAX];
  for (int w = 0; w < SS_SYS_NC_MAX; w++) om[w] = c->s0.mode[w];
  double tl_old = t[c->n];
  c->s0 = on.sys_x0;
  int nf = cont_coords(c, lam, &c->s0, c->idx, c->xfix);
  if (nf < 0) {
    *c = *save;
    free(save);
    ss_orbit_free(&on);
    return SS_ENOTFOUND;
  }
  c->n = nf;
  ss_cycle_point pt;
  point_from_orbit(c, lam, &q, &on.sys_x0, &on, &pt);
  ss_orbit_free(&on);
  for (int a = 0; a < c->n; a++) {
    double r = c->range[c->idx[a]];
    c->sx[a] = fmax(isfinite(r) ? r : 0, c->idx[a] < c->nang ? SCALE_ANGLE : SCALE_RATE);
  }
  double vn[NA], tn[NA], G[NRM], J[NRM * NA];
  for (int a = 0; a < c->n; a++) vn[a] = c->xfix[c->idx[a]] / c->sx[a];
  vn[c->n] = lam / c->sl;
  c->have_D = 0;
  if (cont_eval(c, vn, 1, G, J, NULL, &e) || tangent(c, J, NULL, tn) || push_point(b, cap, &pt)) {
    *c = *save;
    free(save);
    return SS_ENOTFOUND;
  }
  free(save);
  if (tn[c->n] * tl_old < 0)
    for (int j = 0; j <= c->n; j++) tn[j] = -tn[j];
  memcpy(v, vn, sizeof vn);
  memcpy(t, tn, sizeof tn);
  char what[160];
  int w = om[0] != c->s0.mode[0] ? 0 : 1;
  for (int u = 0; c->d && u < SS_SYS_NC_MAX; u++)
    if (om[u] != c->s0.mode[u]) {
      w = u;
      break;
    }
  snprintf(what, sizeof what, "the modes on the section change between %s = %.6g and %.6g: "
           "%s %d %.16s -> %.16s there (continued)", c->pname,
           L_lambda, lam, c->d ? "contact" : "wheel", w + 1, mode_name(om[w]), mode_name(c->s0.mode[w]));
  add_special(b, SS_CP_EVENTS, 0.5 * (L_lambda + lam), pt.period, NAN, NAN, what);
  /* the same step may cross a change of the event sequence as well */
  if (events_differ(&L, &pt)) {
    char where[96];
    snprintf(where, sizeof where, "between %s = %.6g and %.6g", c->pname, L_lambda, lam);
    events_what(&L, &pt, where, what, sizeof what);
    add_special(b, SS_CP_EVENTS, 0.5 * (L_lambda + lam), pt.period, NAN, NAN, what);
  }
  return SS_OK;
}

/* Checks the continuation's parameter, start, target and options o. */
static int cycle_continue_check(const ss_params *p, const ss_param_info *param, double to,
                                const ss_orbit *start, const ss_cycle_branch_opts *op,
                                ss_error *err) {
  const ss_cycle_branch_opts o = *op;
  if (!param || (param->flags & (SS_PF_INT | SS_PF_ENUM)))
    return ss_error_set(err, SS_EINVAL, "continuation needs a real-valued parameter");
  if (!start || start->verdict != SS_ORBIT_CYCLE || !start->converged)
    return ss_error_set(err, SS_EINVAL, "continuation starts from a converged cycle");
  double lam0 = ss_param_get(p, param);
  if (!isfinite(to) || to == lam0)
    return ss_error_set(err, SS_EINVAL, "continuation to %s = %g: expected a value other than "
                        "the start's %g", param->name, to, lam0);
  if (!(o.ds > 0 && o.ds_min > 0 && o.ds_max >= o.ds && o.ds >= o.ds_min) || o.max_points < 2 ||
      o.max_iter < 2 || !(o.tol > 0) || o.dir < -1 || o.dir > 1)
    return ss_error_set(err, SS_EINVAL, "continuation options out of range");
  ss_error e2;
  ss_params test = *p;
  if (ss_param_set(&test, param, to, &e2))
    return ss_error_set(err, SS_EINVAL, "%s", e2.msg);
  return SS_OK;
}

/* Sets up the continuation c from the cycle start (parameter value lam0):
 * the scales, the first point of out (cap its capacity), the scaled point v
 * and its tangent t, pointing towards to (or the way o asks). */
/* c's fields set by the caller: p, pi or d, pname, qty, nq, q_w, q_m, nr,
 * nang, s0, oo (the orbit options but tol). */
static int cycle_continue_start(cont *c, double to, double lam0, const ss_orbit *start,
                                const ss_cycle_branch_opts *o, const volatile sig_atomic_t *stop,
                                ss_cycle_branch *out, size_t *cap, double *v, double *t,
                                ss_error *err) {
  c->sec = start->section;
  c->k = start->k;
  c->stop = stop;
  c->oo.tol = o->tol;
  c->n = cont_coords(c, lam0, &c->s0, c->idx, c->xfix);
  if (c->n < 0) return ss_error_set(err, SS_EINVAL, "continuation: the drive at %s = %g cannot "
                                    "be built", c->pname, lam0);
  c->sl = fabs(to - lam0);
  out->param = c->pi;
  snprintf(out->pname, sizeof out->pname, "%s", c->pname);
  out->section = c->sec;
  out->k = c->k;
  /* scales: the coordinates' ranges on the start cycle */
  double x1[NRM], range[NRM];
  int rc = cont_pass(c, c->xfix, lam0, 0, x1, NULL, range, NULL, &c->st, NULL, err);
  if (rc) return rc;
  for (int a = 0; a < c->n; a++)
    c->sx[a] = fmax(range[c->idx[a]], c->idx[a] < c->nang ? SCALE_ANGLE : SCALE_RATE);
  int m = c->n + 1;
  double J[NRM * NA], G[NRM];
  for (int a = 0; a < c->n; a++) v[a] = c->xfix[c->idx[a]] / c->sx[a];
  v[c->n] = lam0 / c->sl;
  rc = cont_eval(c, v, 1, G, J, NULL, err);
  if (rc) return rc;
  if (tangent(c, J, NULL, t)) return ss_error_set(err, SS_ENOTFOUND, "no tangent at the start");
  if ((o->dir ? o->dir : to - lam0) * t[c->n] < 0)
    for (int j = 0; j < m; j++) t[j] = -t[j];
  ss_cycle_point pt;
  rc = point_data(c, v, &pt, err);
  if (!rc) rc = push_point(out, cap, &pt);
  return rc;
}

/* One predictor-corrector step of size ds (c->n + 1 unknowns) from v along its
 * tangent t, the tangent before being tp and the step from there ds_prev:
 * the new point vn, its tangent tn and its cycle pt; iters the corrector's
 * iterations, ce why it failed. */
static int cycle_step(cont *c, const ss_cycle_branch_opts *o, const double *v,
                      const double *t, const double *tp, double ds, double ds_prev, double *vn,
                      double *tn, int *iters, ss_cycle_point *pt, ss_error *ce) {
  double vp[NA], Jn[NRM * NA];
  /* c->n + 1 unknowns: a change of the modes on the section changes n */
  for (int j = 0; j <= c->n; j++)
    vp[j] = v[j] + ds * t[j] + (ds_prev > 0 ? 0.5 * ds * ds * (t[j] - tp[j]) / ds_prev : 0);
  ss_orbit orb;
  int rc = correct(c, vp, t, o->max_iter, o->tol, vn, Jn, iters, &orb, ce);
  if (rc == SS_OK) {
    rc = tangent(c, Jn, t, tn) ? ss_error_set(ce, SS_ENOTFOUND, "no tangent") : SS_OK;
    if (rc == SS_OK) point_of(c, vn, &orb, pt);
    else ss_orbit_free(&orb);
  }
  return rc;
}

/* Moves on to the accepted point vn (tangent tn) after a step ds: the special
 * points on the way, then v, t and the tangent before, tp, rescaled to the
 * cycle's ranges range_new. */
static void cycle_advance(cont *c, ss_cycle_branch *out, const ss_cycle_branch_opts *o,
                          double *v, double *t, double *tp, const double *vn, const double *tn,
                          const double *range_new, double ds, double tl_prev) {
  specials(c, out, v, t, ds, tl_prev, tn[c->n], o);
  memcpy(v, vn, sizeof(double) * NA);
  memcpy(tp, t, sizeof(double) * NA);
  memcpy(t, tn, sizeof(double) * NA);
  /* the arclength follows the cycle's own size: a branch from a Hopf point
   * grows by decades */
  memcpy(c->range, range_new, sizeof c->range); /* locate() may have changed it */
  rescale(c, v, t, tp);
}

/* Whether special point sp (located past the target) still lies between
 * the point before the last, A, and the new last point B: its test differs
 * between them (a special whose location failed sits at the overshooting
 * point's value).  Folds beyond the target are not on the way to it. */
static int special_still_between(const ss_cycle_special *sp, const ss_cycle_point *A,
                                 const ss_cycle_point *B) {
  if (sp->kind == SS_CP_EVENTS) return events_differ(A, B);
  if (sp->kind == SS_CP_FOLD) return 0;
  return (A->mu_max - 1) * (B->mu_max - 1) < 0;
}

/* The point shot on the target itself replaces the last one only if its
 * period is within this (relative) of the last point's: else it is another
 * cycle. */
#define TARGET_PERIOD 0.05

/* The branch's last point stepped past the target `to`: it is replaced by
 * the cycle shot at the target itself from it, so that the branch ends on
 * its target as the steady branch does; special points located past the
 * target go unless the change they name happens before it as well.
 * Nothing changes when the shooting fails or gives another cycle (its
 * period more than 5% off).  SS_EINTR when stopped meanwhile. */
static int end_on_target(cont *c, ss_cycle_branch *b, double to) {
  ss_cycle_point *last = &b->pt[b->n - 1];
  ss_params q;
  ss_error e;
  if (last->lambda == to || b->n < 2 || params_at(c, to, &q, &e)) return SS_OK;
  ss_sys_state g = last->sys_x0;
  g.t = 0;
  ss_orbit on;
  int rc = cont_shoot(c, to, &g, &on, &e);
  add_stats(&c->st, &on.st);
  if (rc || on.verdict != SS_ORBIT_CYCLE || fabs(on.period - last->period) > TARGET_PERIOD * last->period) {
    ss_orbit_free(&on);
    return rc == SS_EINTR ? SS_EINTR : SS_OK;
  }
  ss_cycle_point pt;
  point_from_orbit(c, to, &q, &on.sys_x0, &on, &pt);
  ss_orbit_free(&on);
  *last = pt;
  const ss_cycle_point *A = &b->pt[b->n - 2];
  double from = b->pt[0].lambda;
  int n = 0;
  for (int i = 0; i < b->nspecial; i++)
    if ((b->special[i].lambda - to) * (from - to) >= 0 ||
        special_still_between(&b->special[i], A, last))
      b->special[n++] = b->special[i];
  b->nspecial = n;
  return SS_OK;
}

/* Step control of the cycles' continuation (the values it was written
 * with, not tuned by measurement): the step grows by DS_GROW after a
 * corrector of at most FAST_ITERS iterations (with the secant predictor it
 * usually converges in one), shrinks by DS_SHRINK after SLOW_ITERS or more,
 * and is halved (DS_FAIL) when the corrector fails; STALL_STEPS accepted
 * steps in a row within SMALL_DS ds_min end the branch as stalled (the
 * cycle changes faster than the steps can follow). */
#define DS_GROW 1.5
#define DS_SHRINK 0.6
#define DS_FAIL 0.5
#define FAST_ITERS 2
#define SLOW_ITERS 4
#define STALL_STEPS 5
#define SMALL_DS 2
/* A branch stopped (Ctrl-C): the points so far, and why it ends there. */
static int branch_stopped(ss_cycle_branch *out, const cont *c, ss_error *err) {
  out->st = c->st;
  out->stopped = 1;
  snprintf(out->end, sizeof out->end, "interrupted at %s = %g; the branch is partial",
           c->pname, out->pt[out->n - 1].lambda);
  return ss_error_set(err, SS_EINTR, "%s", out->end);
}

/* The continuation of c (set up as cycle_continue_start needs) from the
 * cycle start at lam0 towards to. */
static int cycle_continue_run(cont *cp, double to, double lam0, const ss_orbit *start,
                              const ss_cycle_branch_opts *opt, const volatile sig_atomic_t *stop,
                              ss_cycle_branch *out, ss_error *err) {
#define c (*cp)
  ss_cycle_branch_opts o = *opt;
  size_t cap = 0;
  double v[NA], t[NA];
  int rc = cycle_continue_start(&c, to, lam0, start, &o, stop, out, &cap, v, t, err);
  if (rc) return rc;
  ss_cycle_point pt;
  double ds = o.ds, tl_prev = t[c.n];
  /* the tangent at the point before and the step from there: the predictor
   * adds the curvature they give (a secant of the tangents), so that the
   * corrector usually converges in one step */
  double tp[NA], ds_prev = 0;
  memcpy(tp, t, sizeof tp);
  int small = 0; /* accepted steps in a row at the smallest size */
  snprintf(out->end, sizeof out->end, "the point limit (%d) was reached", o.max_points);
  while ((int)out->n < o.max_points) {
    if ((stop && *stop) || (o.stop_after && out->n >= o.stop_after))
      return branch_stopped(out, &c, err);
    double vn[NA], tn[NA];
    int iters = 0;
    ss_error ce;
    rc = cycle_step(&c, &o, v, t, tp, ds, ds_prev, vn, tn, &iters, &pt, &ce);
    double range_new[NRM];
    memcpy(range_new, c.range, sizeof range_new);
    if (rc == SS_EINTR) continue;
    if (rc == SS_ENOMEM) {
      out->st = c.st;
      return ss_error_set(err, SS_ENOMEM, "out of memory");
    }
    if (rc && rc != SS_EINTR && c.mode_changed) {
      /* the section state's modes change: the same cycle with the new modes
       * on the section, the continuation started afresh from it */
      c.mode_changed = 0;
      if (switch_modes(&c, out, &cap, v, t) == SS_OK) {
        ds = o.ds;
        ds_prev = 0;
        memcpy(tp, t, sizeof tp);
        tl_prev = t[c.n];
        continue;
      }
    }
    if (rc) {
      ds *= DS_FAIL;
      if (ds < o.ds_min) {
        snprintf(out->end, sizeof out->end, "lost at %s = %.6g: %s (smallest step)", c.pname,
                 out->pt[out->n - 1].lambda, ce.msg);
        break;
      }
      continue;
    }
    if (push_point(out, &cap, &pt)) {
      out->st = c.st;
      return ss_error_set(err, SS_ENOMEM, "out of memory");
    }
    cycle_advance(&c, out, &o, v, t, tp, vn, tn, range_new, ds, tl_prev);
    ds_prev = ds;
    tl_prev = t[c.n];
    if (o.progress) {
      double f = (pt.lambda - lam0) / (to - lam0);
      o.progress(o.user, f <= 0 ? 0 : f >= 1 ? SS_RUN_PARTS : (size_t)(f * SS_RUN_PARTS),
                 SS_RUN_PARTS);
    }
    if ((pt.lambda - to) * (lam0 - to) <= 0) {
      /* a stop while it ends on the target (stop_after: where that one was) */
      if ((o.stop_after && out->n >= o.stop_after) || end_on_target(&c, out, to) == SS_EINTR)
        return branch_stopped(out, &c, err);
      out->reached = 1;
      snprintf(out->end, sizeof out->end, "reached %s = %g", c.pname, to);
      break;
    }
    small = ds <= SMALL_DS * o.ds_min ? small + 1 : 0;
    if (small >= STALL_STEPS) {
      snprintf(out->end, sizeof out->end, "stalled at %s = %.6g: five steps at the smallest size "
               "(the cycle changes faster than the steps can follow)", c.pname, pt.lambda);
      break;
    }
    if (iters <= FAST_ITERS) ds = fmin(ds * DS_GROW, o.ds_max);
    else if (iters >= SLOW_ITERS) ds = fmax(ds * DS_SHRINK, o.ds_min);
  }
  out->st = c.st;
  return SS_OK;
#undef c
}

int ss_cycle_continue(const ss_params *p, const ss_param_info *param, double to,
                      const ss_orbit *start, const ss_cycle_branch_opts *opt,
                      const volatile sig_atomic_t *stop, ss_cycle_branch *out, ss_error *err) {
  ss_cycle_branch_opts o;
  if (opt) o = *opt; else ss_cycle_branch_opts_default(&o);
  memset(out, 0, sizeof *out);
  int rc = cycle_continue_check(p, param, to, start, &o, err);
  if (rc) return rc;
  double lam0 = ss_param_get(p, param);
  cont *c = calloc(1, sizeof *c);
  if (!c) return ss_error_set(err, SS_ENOMEM, "continuation: out of memory");
  c->p = p;
  c->pi = param;
  c->pname = param->name;
  c->nr = NR, c->nang = 2;
  from_paper(&start->x0, &c->s0);
  ss_orbit_opts_default(&c->oo);
  snprintf(out->punit, sizeof out->punit, "%s", param->unit);
  rc = cycle_continue_run(c, to, lam0, start, &o, stop, out, err);
  free(c);
  return rc;
}

int ss_sys_cycle_continue(const ss_drive *d, const char *param, const ss_params *p, double to,
                          const ss_orbit *start, const ss_orbit_opts *oo,
                          const ss_cycle_branch_opts *opt, const volatile sig_atomic_t *stop,
                          ss_cycle_branch *out, ss_error *err) {
  ss_cycle_branch_opts o;
  if (opt) o = *opt; else ss_cycle_branch_opts_default(&o);
  memset(out, 0, sizeof *out);
  if (!d || !param || !p) return ss_error_set(err, SS_EINVAL, "continuation: no drive or parameter");
  if (!start || start->verdict != SS_ORBIT_CYCLE || !start->converged)
    return ss_error_set(err, SS_EINVAL, "continuation starts from a converged cycle");
  ss_drive_ref ref;
  int rc = ss_drive_find(d, param, &ref, err);
  if (rc) return rc;
  double lam0 = ss_drive_get(d, param, err);
  if (!isfinite(to) || to == lam0)
    return ss_error_set(err, SS_EINVAL, "continuation to %s = %g: expected a value other than "
                        "the start's %g", param, to, lam0);
  if (!(o.ds > 0 && o.ds_min > 0 && o.ds_max >= o.ds && o.ds >= o.ds_min) || o.max_points < 2 ||
      o.max_iter < 2 || !(o.tol > 0) || o.dir < -1 || o.dir > 1)
    return ss_error_set(err, SS_EINVAL, "continuation options out of range");
  cont *c = calloc(1, sizeof *c);
  ss_drive *dd = malloc(sizeof *dd);
  if (!c || !dd) {
    free(c), free(dd);
    return ss_error_set(err, SS_ENOMEM, "continuation: out of memory");
  }
  *dd = *d;
  rc = ss_drive_set(dd, param, to, err);
  ss_params q = *p;
  osys os;
  memset(&os, 0, sizeof os);
  c->p = p;
  c->d = d;
  c->pname = param;
  if (!rc) rc = cont_osys(c, lam0, &os, &q, err);
  if (!rc) rc = ss_system_need_constant(os.sys, "branches of cycles", err);
  if (!rc && (start->nred != os.nr || start->nc != os.nc))
    rc = ss_error_set(err, SS_EINVAL, "continuation: the start cycle is not one of drive %s",
                      d->name);
  if (rc) {
    osys_free(&os);
    free(c), free(dd);
    return rc;
  }
  if (oo) c->oo = *oo;
  else ss_orbit_opts_default(&c->oo);
  c->oo.progress = NULL, c->oo.on_pass = NULL;
  c->qty = c->oo.qty, c->nq = c->oo.nqty;
  c->nr = os.nr, c->nang = os.nang;
  c->q_w = c->q_m = -1;
  for (int i = 0; i < c->nq; i++) {
    const ss_quantity *qq = &c->qty[i];
    if (c->q_w < 0 && qq->kind == SS_QTY_RATE && qq->idx == os.sys->contact[0].dof) c->q_w = i;
    if (c->q_m < 0 && qq->kind == SS_QTY_TORQUE) c->q_m = i;
  }
  if (c->q_w >= 0) snprintf(out->col_w, sizeof out->col_w, "%s", c->qty[c->q_w].name);
  if (c->q_m >= 0) snprintf(out->col_m, sizeof out->col_m, "%s", c->qty[c->q_m].name);
  osys_free(&os);
  free(dd);
  c->s0 = start->sys_x0;
  const ss_drive_key *k = ss_drive_ref_key(d, &ref);
  snprintf(out->punit, sizeof out->punit, "%s", k && k->unit ? k->unit : "");
  rc = cycle_continue_run(c, to, lam0, start, &o, stop, out, err);
  free(c);
  return rc;
}

/* ---- the small cycle at a Hopf point ------------------------------------------------ */

/* The equilibrium of q whose complex pair is nearest Re = 0, with that
 * eigenvalue's index; -1 when there is none. */
static int hopf_state(const ss_params *q, ss_equilibria *E, int *ci, ss_error *err) {
  if (ss_equilibria_find(q, NULL, E, err)) return -1;
  int best = -1;
  for (int k = 0; k < E->n; k++) {
    const ss_equilibrium *eq = &E->eq[k];
    if (eq->kind == SS_EQ_STUCK) continue;
    for (int i = 0; i < eq->neig; i++)
      if (eq->eig[i].im > 0 &&
          (best < 0 || fabs(eq->eig[i].re) < fabs(E->eq[best].eig[*ci].re)))
        best = k, *ci = i;
  }
  return best;
}

int ss_orbit_from_hopf(const ss_params *p, const ss_param_info *param, double lambda_H,
                       double offset, const volatile sig_atomic_t *stop, ss_orbit *out,
                       double *lambda, int *subcritical, ss_error *err) {
  orbit_clear(out);
  if (!param || !(offset != 0) || !isfinite(offset))
    return ss_error_set(err, SS_EINVAL, "Hopf start: a parameter and a non-zero offset needed");
  static const double eps[] = {1e-2, 3e-3, 3e-2};
  for (int side = 0; side < 2; side++) {
    double lam = lambda_H + (side ? -offset : offset);
    ss_params q = *p;
    if (ss_param_set(&q, param, lam, err)) continue;
    ss_equilibria E;
    int ci = 0, k = hopf_state(&q, &E, &ci, err);
    if (k < 0) continue;
    const ss_equilibrium *eq = &E.eq[k];
    const ss_eigen *ev = &eq->eig[ci];
    double xe[NR] = {eq->twist, eq->rtwist, eq->s / q.r, eq->s / q.r, q.u * eq->s / q.r};
    /* the phase where z1 crosses its equilibrium value upwards */
    double phi = atan2(ev->vec_im[2], ev->vec_re[2]), th = -M_PI / 2 - phi;
    double c = cos(th), sn = sin(th), vz = hypot(ev->vec_re[2], ev->vec_im[2]);
    if (!(vz > 0)) continue;
    ss_section sec = {SS_SEC_LEVEL, 0, xe[2]};
    for (size_t j = 0; j < sizeof eps / sizeof eps[0]; j++) {
      double x[NR];
      for (int i = 0; i < NR; i++)
        x[i] = xe[i] + eps[j] / vz * (ev->vec_re[i] * c - ev->vec_im[i] * sn);
      ss_sim_state st;
      memset(&st, 0, sizeof st);
      osys os;
      osys_paper_reduction(&os, &q);
      lift(&os, x, st.y);
      for (int w = 0; w < 2; w++) {
        st.mode[w] = eq->s >= 0 ? SS_FORWARD : SS_BACKWARD;
        st.armed[w] = fabs(eq->s) >= q.b;
      }
      ss_orbit o;
      ss_error e2;
      int rc = ss_orbit_shoot(&q, &st, &sec, 1, NULL, stop, &o, &e2);
      if (rc == SS_EINTR) {
        ss_orbit_free(&o);
        return ss_error_set(err, SS_EINTR, "interrupted");
      }
      if (rc == SS_OK && o.verdict == SS_ORBIT_CYCLE) {
        *out = o;
        *lambda = lam;
        *subcritical = ev->re < 0; /* the steady state is stable where the cycle is */
        return SS_OK;
      }
      ss_orbit_free(&o);
    }
  }
  return ss_error_set(err, SS_ENOTFOUND, "no small cycle near the Hopf point %s = %g on either "
                      "side (offset %g)", param->name, lambda_H, offset);
}

/* ---- the small cycle at a description's Hopf point ------------------------------------ */

/* The eigenvector (re, im) of the n x n matrix A whose eigenvalue with
 * Im > 0 is nearest lam_re + i lam_im. */
static int pair_vector(const double *A, int n, double lam_re, double lam_im, double *vr,
                       double *vi, double *ere, ss_error *err) {
  gsl_matrix *M = gsl_matrix_alloc((size_t)n, (size_t)n);
  gsl_vector_complex *ev = gsl_vector_complex_alloc((size_t)n);
  gsl_matrix_complex *V = gsl_matrix_complex_alloc((size_t)n, (size_t)n);
  gsl_eigen_nonsymmv_workspace *w = gsl_eigen_nonsymmv_alloc((size_t)n);
  int rc = SS_OK;
  if (!M || !ev || !V || !w) {
    rc = ss_error_set(err, SS_ENOMEM, "out of memory for a %d x %d eigenproblem", n, n);
  } else {
    for (int i = 0; i < n; i++)
      for (int j = 0; j < n; j++) gsl_matrix_set(M, (size_t)i, (size_t)j, A[i * n + j]);
    if (gsl_eigen_nonsymmv(M, ev, V, w)) {
      rc = ss_error_set(err, SS_ESOLVER, "gsl_eigen_nonsymmv did not converge");
    } else {
      int best = -1;
      double bd = INFINITY;
      for (int k = 0; k < n; k++) {
        gsl_complex l = gsl_vector_complex_get(ev, (size_t)k);
        double dd = hypot(GSL_REAL(l) - lam_re, GSL_IMAG(l) - lam_im);
        if (GSL_IMAG(l) > 0 && dd < bd) bd = dd, best = k;
      }
      if (best < 0) rc = ss_error_set(err, SS_ENOTFOUND, "no complex pair at the steady state");
      else {
        *ere = GSL_REAL(gsl_vector_complex_get(ev, (size_t)best));
        for (int i = 0; i < n; i++) {
          gsl_complex c = gsl_matrix_complex_get(V, (size_t)i, (size_t)best);
          vr[i] = GSL_REAL(c), vi[i] = GSL_IMAG(c);
        }
      }
    }
  }
  gsl_eigen_nonsymmv_free(w);
  gsl_matrix_complex_free(V);
  gsl_vector_complex_free(ev);
  gsl_matrix_free(M);
  return rc;
}

int ss_sys_orbit_from_hopf(const ss_drive *d, const char *param, const ss_params *p,
                           double lambda_H, double offset, const ss_orbit_opts *oo,
                           const volatile sig_atomic_t *stop, ss_orbit *out, double *lambda,
                           int *subcritical, ss_error *err) {
  orbit_clear(out);
  if (!d || !param || !(offset != 0) || !isfinite(offset))
    return ss_error_set(err, SS_EINVAL, "Hopf start: a parameter and a non-zero offset needed");
  static const double eps[] = {1e-2, 3e-3, 3e-2};
  ss_drive *dd = malloc(sizeof *dd);
  ss_system *sys = malloc(sizeof *sys);
  ss_sys_steadies *E = malloc(sizeof *E);
  double *J = malloc(sizeof(double) * SS_SYS_NY_MAX * SS_SYS_NY_MAX);
  double *Jm = malloc(sizeof(double) * NXM * NXM);
  if (!dd || !sys || !E || !J || !Jm) {
    free(dd), free(sys), free(E), free(J), free(Jm);
    return ss_error_set(err, SS_ENOMEM, "Hopf start: out of memory");
  }
  int rc = SS_ENOTFOUND;
  for (int side = 0; side < 2 && rc != SS_OK && rc != SS_EINTR; side++) {
    double lam = lambda_H + (side ? -offset : offset);
    *dd = *d;
    ss_error e2;
    if (ss_drive_set(dd, param, lam, &e2) ||
        ss_system_build_ctl(dd, (int)p->friction, p->eps, p, sys, &e2) ||
        ss_system_steady(sys, E, &e2))
      continue;
    /* the sliding state whose complex pair is nearest Re = 0 */
    int best = -1, bk = 0;
    for (int i = 0; i < E->n; i++)
      for (int k = 0; k < E->st[i].neig; k++)
        if (E->st[i].eig[k][1] > 0 &&
            (best < 0 || fabs(E->st[i].eig[k][0]) < fabs(E->st[best].eig[bk][0])))
          best = i, bk = k;
    if (best < 0) continue;
    const ss_sys_steady *q = &E->st[best];
    osys os;
    osys_setup(&os, sys, p);
    int mode[SS_SYS_NC_MAX];
    for (int c = 0; c < sys->nc; c++) mode[c] = q->mode[c];
    ss_system_jac(sys, mode, q->y, J);
    int nx = os.nx, nr = os.nr;
    for (int i = 0; i < nx; i++)
      for (int j = 0; j < nx; j++) Jm[i * nx + j] = J[i * sys->dim + j];
    double Ar[NRM * NRM], vr[NRM], vi[NRM], xe[NRM], ere = NAN;
    reduce_map(&os, Jm, Ar);
    if (pair_vector(Ar, nr, q->eig[bk][0], q->eig[bk][1], vr, vi, &ere, &e2)) continue;
    reduce(&os, q->y, xe);
    int c0 = 0, i0 = os.nang + dof_of(&os, c0);
    double phi = atan2(vi[i0], vr[i0]), th = -M_PI / 2 - phi;
    double cs = cos(th), sn = sin(th), vz = hypot(vr[i0], vi[i0]);
    if (!(vz > 0)) continue;
    ss_section sec = {SS_SEC_LEVEL, c0, xe[i0]};
    for (size_t j = 0; j < sizeof eps / sizeof eps[0]; j++) {
      double x[NRM];
      for (int i = 0; i < nr; i++) x[i] = xe[i] + eps[j] / vz * (vr[i] * cs - vi[i] * sn);
      ss_sys_state st;
      memset(&st, 0, sizeof st);
      lift(&os, x, st.y);
      for (int c = 0; c < sys->nc; c++) {
        st.mode[c] = q->mode[c];
        st.armed[c] = fabs(q->slip[c]) >= ss_system_flat(sys, c);
      }
      ss_orbit o;
      ss_error e3;
      int r2 = ss_sys_orbit_shoot(sys, p, &st, &sec, 1, oo, stop, &o, &e3);
      if (r2 == SS_EINTR) {
        ss_orbit_free(&o);
        rc = ss_error_set(err, SS_EINTR, "interrupted");
        break;
      }
      if (r2 == SS_OK && o.verdict == SS_ORBIT_CYCLE) {
        *out = o;
        *lambda = lam;
        *subcritical = ere < 0;
        rc = SS_OK;
        break;
      }
      ss_orbit_free(&o);
    }
  }
  free(dd), free(sys), free(E), free(J), free(Jm);
  if (rc == SS_ENOTFOUND)
    return ss_error_set(err, SS_ENOTFOUND, "no small cycle near the Hopf point %s = %g on either "
                        "side (offset %g)", param, lambda_H, offset);
  return rc;
}
