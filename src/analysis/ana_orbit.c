/* Periodic orbits of the switched drive by shooting (doc/model.md section 6):
 * Newton on the map from a Poincare section back to it, its derivative from
 * the variational equations and the saltation matrix of every event; the
 * Floquet multipliers of the reduced monodromy matrix; exact extremes and
 * turning points of every series on CVODE's dense output; and, for an orbit
 * that does not close, the spread of the returns and the largest Lyapunov
 * exponent from the same matrices (Benettin). */
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ana_internal.h"

#define NPHI (SS_NX * SS_NX)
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

/* ---- reduced coordinates ----------------------------------------------------- */

/* x = (th1 - th2 ... ) : d = th2 - th1, e = thr - u th2, z1, z2, zr, the
 * coordinates of ss_linearise (the rigid-body rotation removed). */
static void reduce(const ss_params *p, const double *y, double x[NR]) {
  x[0] = y[SS_TH2] - y[SS_TH1];
  x[1] = y[SS_THR] - p->u * y[SS_TH2];
  x[2] = y[SS_Z1];
  x[3] = y[SS_Z2];
  x[4] = y[SS_ZR];
}

/* The state with th2 = 0 and zero energies that reduces to x. */
static void lift(const ss_params *p, const double x[NR], double y[SS_NY]) {
  (void)p;
  memset(y, 0, sizeof(double) * SS_NY);
  y[SS_TH1] = -x[0];
  y[SS_TH2] = 0;
  y[SS_THR] = x[1];
  y[SS_Z1] = x[2];
  y[SS_Z2] = x[3];
  y[SS_ZR] = x[4];
}

/* R (NR x SS_NX) with x = R y, and L (SS_NX x NR) with y = L x. */
static void reduce_matrix(const ss_params *p, double R[NR * SS_NX]) {
  memset(R, 0, sizeof(double) * NR * SS_NX);
  R[0 * SS_NX + SS_TH2] = 1, R[0 * SS_NX + SS_TH1] = -1;
  R[1 * SS_NX + SS_THR] = 1, R[1 * SS_NX + SS_TH2] = -p->u;
  R[2 * SS_NX + SS_Z1] = 1;
  R[3 * SS_NX + SS_Z2] = 1;
  R[4 * SS_NX + SS_ZR] = 1;
}

static void lift_matrix(double L[SS_NX * NR]) {
  memset(L, 0, sizeof(double) * SS_NX * NR);
  L[SS_TH1 * NR + 0] = -1;
  L[SS_THR * NR + 1] = 1;
  L[SS_Z1 * NR + 2] = 1;
  L[SS_Z2 * NR + 3] = 1;
  L[SS_ZR * NR + 4] = 1;
}

/* Mr = R M L (NR x NR) of a SS_NX x SS_NX matrix M. */
static void reduce_map(const ss_params *p, const double *M, double *Mr) {
  double R[NR * SS_NX], L[SS_NX * NR], ML[SS_NX * NR];
  reduce_matrix(p, R);
  lift_matrix(L);
  for (int i = 0; i < SS_NX; i++)
    for (int j = 0; j < NR; j++) {
      double a = 0;
      for (int k = 0; k < SS_NX; k++) a += M[i * SS_NX + k] * L[k * NR + j];
      ML[i * NR + j] = a;
    }
  for (int i = 0; i < NR; i++)
    for (int j = 0; j < NR; j++) {
      double a = 0;
      for (int k = 0; k < SS_NX; k++) a += R[i * SS_NX + k] * ML[k * NR + j];
      Mr[i * NR + j] = a;
    }
}

/* The free coordinates of a section state: all but the section wheel's
 * rate (zero at a stick entry, the level at a crossing) and the rates of
 * wheels stuck at the section.  Returns their number. */
static int free_coords(const ss_section *sec, const ss_sim_state *s, int idx[NR]) {
  int n = 0;
  for (int i = 0; i < NR; i++) {
    if (i == 2 || i == 3) {
      int w = i - 2;
      if (w == sec->wheel || s->mode[w] == SS_STUCK) continue;
    }
    idx[n++] = i;
  }
  return n;
}

/* ---- one pass over k returns: end state, matrices, series ---------------------- */

typedef struct tracker {
  const ss_params *p;
  int on;            /* collect series statistics */
  size_t ns;
  ss_orbit_series *s;
  size_t *cap;       /* turning point capacity per series */
  double *last_d;    /* last time derivative per series (NaN: none) */
  double *last_v;    /* last value per series */
  int have_last;     /* last_v, last_d belong to the current step's start */
  double t_start;
  double range_lo[NR], range_hi[NR];
  int nomem;
  /* the events of the pass */
  ss_event *ev;       /* the pass's events (owned), times from its start */
  size_t nev;
  int nstick[2];
} tracker;

static double series_at(const ss_params *p, const ss_series_info *si, double t, const double *y,
                        const int *mode, const double *y0) {
  if (!si->eval) return t;
  signed char m[2] = {(signed char)mode[0], (signed char)mode[1]};
  return si->eval(p, t, y, m, y0);
}

/* d/dt of a series along the motion: a central difference along y' (the
 * series are smooth functions of the state within a mode). */
static double series_rate(const ss_params *p, const ss_series_info *si, double t, const double *y,
                          const double *yd, const int *mode, const double *y0) {
  if (!si->eval) return 1;
  double n = 0, nd = 0;
  for (int i = 0; i < SS_NX; i++) n += y[i] * y[i], nd += yd[i] * yd[i];
  double h = 1e-6 * (sqrt(n) + 1e-3) / (sqrt(nd) + 1e-300);
  double ya[SS_NY], yb[SS_NY];
  for (int i = 0; i < SS_NY; i++) ya[i] = y[i] + h * yd[i], yb[i] = y[i] - h * yd[i];
  return (series_at(p, si, t + h, ya, mode, y0) - series_at(p, si, t - h, yb, mode, y0)) / (2 * h);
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
  const ss_params *p = tr->p;
  const ss_series_info *si = tr->s[i].si;
  double y[SS_NY], yd[SS_NY];
  for (int k = 0; k < BISECT && tb - ta > 1e-15 * fabs(tb); k++) {
    double tm = 0.5 * (ta + tb);
    if (ss_integrator_dky(it, tm, 0, y) || ss_integrator_dky(it, tm, 1, yd)) break;
    double dm = series_rate(p, si, tm, y, yd, mode, y0);
    if ((dm > 0) == (da > 0)) ta = tm, da = dm;
    else tb = tm;
  }
  double tm = 0.5 * (ta + tb);
  if (ss_integrator_dky(it, tm, 0, y)) return;
  double v = series_at(p, si, tm, y, mode, y0);
  see_value(tr, i, tm, v);
  add_turn(tr, i, tm, v);
}

typedef struct pass_ud {
  tracker *tr;
  const double *y0;
} pass_ud;

static int on_step(void *ud, const ss_integrator *it, double t0, double t1) {
  pass_ud *pu = ud;
  tracker *tr = pu->tr;
  const ss_params *p = tr->p;
  const ss_sim_state *st = ss_integrator_state(it);
  const int *mode = st->mode; /* the step's modes (events come after it) */
  double y[SS_NY], yd[SS_NY];
  if (ss_integrator_dky(it, t1, 0, y)) return SS_ESOLVER;
  double x[NR];
  reduce(p, y, x);
  for (int i = 0; i < NR; i++) {
    tr->range_lo[i] = fmin(tr->range_lo[i], x[i]);
    tr->range_hi[i] = fmax(tr->range_hi[i], x[i]);
  }
  if (!tr->on) return SS_OK;
  /* values and rates at the step's start (after an event, or the first
   * step), then at its end; a rate that changes sign in between is a
   * stationary point inside the step */
  size_t ns = tr->ns;
  if (!tr->have_last) {
    double ya[SS_NY];
    if (ss_integrator_dky(it, t0, 0, ya) || ss_integrator_dky(it, t0, 1, yd)) return SS_ESOLVER;
    for (size_t i = 0; i < ns; i++) {
      double v = series_at(p, tr->s[i].si, t0, ya, mode, pu->y0);
      double d = series_rate(p, tr->s[i].si, t0, ya, yd, mode, pu->y0);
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
    double v = series_at(p, s->si, t1, y, mode, pu->y0);
    double d = series_rate(p, s->si, t1, y, yd, mode, pu->y0);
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
    see_value(tr, i, ev->t, series_at(tr->p, tr->s[i].si, ev->t, yb, mb, pu->y0));
    see_value(tr, i, ev->t, series_at(tr->p, tr->s[i].si, ev->t, ya, ma, pu->y0));
  }
  tr->have_last = 0;
  return SS_OK;
}

typedef struct pass {
  ss_sim_state end;
  double poincare[NPHI], monodromy[NPHI];
  double period;
  int returned; /* all k returns happened */
  ss_stats st;
  int grazing;
} pass;

/* Integrates k returns from s0 on sec; variational when M is wanted. */
static int one_pass(const ss_params *p, const ss_sim_state *s0, const ss_section *sec, int k,
                    int variational, tracker *tr, const ss_orbit_opts *o,
                    const volatile sig_atomic_t *stop, pass *out, ss_error *err) {
  ss_integrator *it = NULL;
  memset(out, 0, sizeof *out);
  int rc = ss_integrator_new(p, s0, variational, &it, err);
  if (rc) return rc;
  pass_ud pu = {tr, s0->y};
  tr->t_start = s0->t;
  for (int i = 0; i < NR; i++) tr->range_lo[i] = INFINITY, tr->range_hi[i] = -INFINITY;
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
  out->end = *ss_integrator_state(it);
  out->period = out->end.t - s0->t;
  out->st = *ss_integrator_stats(it);
  if (variational && !rc) ss_integrator_fundamental(it, out->monodromy, out->poincare);
  ss_integrator_free(it);
  return rc;
}

static void tracker_init(tracker *tr, const ss_params *p, int on, size_t *cap, double *last_d,
                         ss_orbit_series *s) {
  memset(tr, 0, sizeof *tr);
  tr->p = p;
  tr->on = on;
  if (!on) return;
  tr->ns = ss_series_count();
  tr->s = s;
  tr->cap = cap;
  tr->last_d = last_d;
  tr->last_v = last_d + tr->ns;
  for (size_t i = 0; i < tr->ns; i++) {
    memset(&s[i], 0, sizeof s[i]);
    s[i].si = ss_series_at(i);
    s[i].min = INFINITY, s[i].max = -INFINITY;
    cap[i] = 0;
    last_d[i] = NAN;
  }
}

/* ---- multipliers ------------------------------------------------------------------ */

static void multipliers(const ss_params *p, ss_orbit *orb, const ss_orbit_opts *o,
                        ss_error *err) {
  double Mr[NR * NR];
  reduce_map(p, orb->monodromy, Mr);
  /* the rigid-body direction (1, 1, u, 0, 0, 0) */
  double v[SS_NX] = {1, 1, p->u, 0, 0, 0}, Mv = 0, vv = 0;
  for (int i = 0; i < SS_NX; i++) {
    double a = 0;
    for (int j = 0; j < SS_NX; j++) a += orb->monodromy[i * SS_NX + j] * v[j];
    Mv += a * v[i];
    vv += v[i] * v[i];
  }
  orb->rigid = Mv / vv;
  ss_eigen e[NR];
  orb->nmult = 0;
  if (ss_eigen_solve(Mr, NR, e, err)) return;
  /* the field at the section state, reduced: the flow multiplier's vector */
  double f[SS_NY], fr[NR];
  ss_rhs(p, orb->x0.mode, orb->x0.y, f);
  double rr[NR * SS_NX];
  reduce_matrix(p, rr);
  double fn = 0;
  for (int i = 0; i < NR; i++) {
    fr[i] = 0;
    for (int j = 0; j < SS_NX; j++) fr[i] += rr[i * SS_NX + j] * f[j];
    fn += fr[i] * fr[i];
  }
  fn = sqrt(fn);
  int flow = -1;
  double best = -1;
  for (int i = 0; i < NR; i++) {
    if (fabs(e[i].im) > 1e-9) continue;
    double dot = 0, n2 = 0;
    for (int j = 0; j < NR; j++) dot += e[i].vec_re[j] * fr[j], n2 += e[i].vec_re[j] * e[i].vec_re[j];
    double c = fabs(dot) / (sqrt(n2) * fn + 1e-300) - fabs(e[i].re - 1);
    if (c > best) best = c, flow = i;
  }
  /* sort by modulus, descending */
  int ord[NR];
  for (int i = 0; i < NR; i++) ord[i] = i;
  for (int i = 0; i < NR; i++)
    for (int j = i + 1; j < NR; j++)
      if (hypot(e[ord[j]].re, e[ord[j]].im) > hypot(e[ord[i]].re, e[ord[i]].im)) {
        int t = ord[i];
        ord[i] = ord[j];
        ord[j] = t;
      }
  /* Exact zeros come from stuck phases alone (a stuck phase erases its
   * wheel's rate, doc/model.md section 6): the smallest multipliers below
   * LOCKED_ABS are locked, at most one for each wheel that is stuck on the
   * cycle; any other small multiplier (a regularised or creeping wheel's
   * strong damping) is a free one with its value. */
  int can_lock = 0;
  for (int w = 0; w < 2; w++) can_lock += orb->nstick[w] > 0 || orb->x0.mode[w] == SS_STUCK;
  orb->nmult = NR;
  orb->n_locked = 0;
  orb->mu_max = 0;
  for (int r = 0; r < NR; r++) {
    int i = ord[r];
    orb->mult_re[r] = e[i].re;
    orb->mult_im[r] = e[i].im;
    orb->mult_abs[r] = hypot(e[i].re, e[i].im);
    orb->mult_kind[r] = i == flow ? SS_MULT_FLOW : SS_MULT_FREE;
  }
  for (int r = NR - 1; r >= 0 && orb->n_locked < can_lock; r--)
    if (orb->mult_kind[r] == SS_MULT_FREE && orb->mult_abs[r] < LOCKED_ABS) {
      orb->mult_kind[r] = SS_MULT_LOCKED;
      orb->n_locked++;
    }
  for (int r = 0; r < NR; r++)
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

static int check_section(const ss_section *sec, const ss_sim_state *g, ss_error *err) {
  if (!sec || (sec->kind != SS_SEC_STICK && sec->kind != SS_SEC_LEVEL) || sec->wheel < 0 ||
      sec->wheel > 1)
    return ss_error_set(err, SS_EINVAL, "shooting needs a stick or level section of wheel 1 or 2");
  if (sec->kind == SS_SEC_STICK && g->mode[sec->wheel] != SS_STUCK)
    return ss_error_set(err, SS_EINVAL,
                        "shooting on the stick entries of wheel %d needs a start with that wheel "
                        "stuck", sec->wheel + 1);
  if (sec->kind == SS_SEC_LEVEL && !isfinite(sec->level))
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
  double M[NR * NR], b[NR];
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
static double scaled_residual(const double *x0, const double *x1, const tracker *tr,
                              const int *idx, int n, double tol, double *r) {
  double worst = 0;
  for (int a = 0; a < n; a++) {
    int i = idx[a];
    double floor = i < 2 ? SCALE_ANGLE : SCALE_RATE;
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

/* The orbit of a converged pass from s0 (ps, and tr with its series, which
 * out takes over): events, stick fractions, series, multipliers, verdict. */
static int orbit_finish(const ss_params *p, const ss_sim_state *s0p, pass *psp, tracker *trp,
                        const ss_orbit_opts *op, ss_orbit *out, ss_error *err) {
  const ss_sim_state s0 = *s0p;
  const pass ps = *psp;
  tracker tr = *trp;
  const ss_orbit_opts o = *op;
  out->converged = 1;
  out->verdict = SS_ORBIT_CYCLE;
  out->x0 = s0;
  out->period = ps.period;
  out->freq = 1 / ps.period;
  memcpy(out->monodromy, ps.monodromy, sizeof ps.monodromy);
  memcpy(out->poincare, ps.poincare, sizeof ps.poincare);
  out->ev = tr.ev;
  out->nev = tr.nev;
  for (int w = 0; w < 2; w++) {
    out->nstick[w] = tr.nstick[w];
    double acc = 0, t = 0;
    int mode = s0.mode[w];
    for (size_t i = 0; i <= out->nev; i++) {
      double tn = ps.period;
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
    out->stick_frac[w] = acc / ps.period;
  }
  finish_series(out, &tr, ps.period);
  multipliers(p, out, &o, err);
  const ss_orbit_series *w1 = ss_orbit_series_find(out, "w1");
  if (w1 && !(w1->max - w1->min >= o.amp_min)) {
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

static int shoot(const ss_params *p, const ss_sim_state *guess, const ss_section *sec, int k,
                 const ss_orbit_opts *opt, const volatile sig_atomic_t *stop, ss_orbit *out,
                 ss_error *err, int track_first);

int ss_orbit_shoot(const ss_params *p, const ss_sim_state *guess, const ss_section *sec, int k,
                   const ss_orbit_opts *opt, const volatile sig_atomic_t *stop, ss_orbit *out,
                   ss_error *err) {
  return shoot(p, guess, sec, k, opt, stop, out, err, 0);
}

/* The shooting iteration's state from one pass to the next. */
typedef struct shooter {
  ss_sim_state s0;          /* the start on the section */
  double x0[NR];            /* its reduced coordinates */
  double x_prev[NR];        /* the start before the last Newton step */
  double last_d_step[NR];   /* the last Newton step (full length) */
  double lambda, prev_res;  /* the step's damping; the residual before it */
  double best_res;          /* the smallest residual, at iteration best_it */
  int best_it, force_track; /* force_track: follow the series on the next pass */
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
static void back_off(const ss_params *p, shooter *sh) {
  for (int i = 0; i < NR; i++) sh->x0[i] = sh->x_prev[i] + sh->lambda * sh->last_d_step[i];
  lift(p, sh->x0, sh->s0.y);
}

/* Restarts the iteration from the return end (reduced x1) in the modes it arrives in. */
static void adopt_modes(const ss_params *p, shooter *sh, const ss_sim_state *end,
                        const double *x1) {
  for (int w = 0; w < 2; w++) {
    sh->s0.mode[w] = end->mode[w];
    sh->s0.armed[w] = end->armed[w];
  }
  memcpy(sh->x0, x1, sizeof sh->x0);
  for (int w = 0; w < 2; w++)
    if (sh->s0.mode[w] == SS_STUCK) sh->x0[2 + w] = 0;
  lift(p, sh->x0, sh->s0.y);
  sh->lambda = 1;
  sh->prev_res = INFINITY;
}

/* Takes the full Newton step on the n free coordinates idx for the residual r
 * (residual res); nonzero when the Newton matrix is singular. */
static int newton_update(const ss_params *p, shooter *sh, const pass *ps, const int *idx, int n,
                         const double *r, double res) {
  double DPr[NR * NR], A[NR * NR], d[NR];
  reduce_map(p, ps->poincare, DPr);
  for (int a = 0; a < n; a++)
    for (int b = 0; b < n; b++) A[a * n + b] = DPr[idx[a] * NR + idx[b]];
  if (newton_step(A, r, n, d)) return 1;
  sh->prev_res = res;
  sh->lambda = 1;
  memcpy(sh->x_prev, sh->x0, sizeof sh->x0);
  memset(sh->last_d_step, 0, sizeof sh->last_d_step);
  for (int a = 0; a < n; a++) sh->last_d_step[idx[a]] = d[a];
  for (int i = 0; i < NR; i++) sh->x0[i] += sh->last_d_step[i];
  lift(p, sh->x0, sh->s0.y);
  return 0;
}

/* After pass it_n returned to the section: the residual, the tests for
 * convergence and stalling, and the next start; an SH_* value (SH_FAIL with
 * *rc the error). */
static int shoot_update(const ss_params *p, const ss_section *sec, shooter *sh, const tracker *tr,
                        const pass *ps, const ss_orbit_opts *op, int track, int it_n,
                        ss_orbit *out, int *rc, ss_error *err) {
  const ss_orbit_opts o = *op;
  int idx[NR];
  int n = free_coords(sec, &sh->s0, idx);
  double x1[NR], r[NR];
  reduce(p, ps->end.y, x1);
  double res = scaled_residual(sh->x0, x1, tr, idx, n, o.tol, r);
  int same = 1;
  for (int w = 0; w < 2; w++)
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
    adopt_modes(p, sh, &ps->end, x1);
    return SH_NEXT;
  }
  if (res > sh->prev_res && sh->lambda > 1.0 / 64) { /* damped: back off along the last step */
    sh->lambda /= 2;
    back_off(p, sh);
    return SH_NEXT;
  }
  if (newton_update(p, sh, ps, idx, n, r, res)) {
    *rc = ss_error_set(err, SS_ENOTFOUND, "shooting: singular Newton matrix at iteration %d "
                       "(a multiplier at 1: a fold of cycles?)", it_n);
    return SH_FAIL;
  }
  return SH_NEXT;
}

/* track_first: follow the series from the first pass (the guess is known to
 * be converged already) */
static int shoot(const ss_params *p, const ss_sim_state *guess, const ss_section *sec, int k,
                 const ss_orbit_opts *opt, const volatile sig_atomic_t *stop, ss_orbit *out,
                 ss_error *err, int track_first) {
  ss_orbit_opts o;
  if (opt) o = *opt; else ss_orbit_opts_default(&o);
  orbit_clear(out);
  int rc = check_opts(&o, err);
  if (!rc) rc = check_section(sec, guess, err);
  if (!rc && (k < 1 || k > 8)) rc = ss_error_set(err, SS_EINVAL, "returns per period %d: 1 .. 8", k);
  if (rc) return rc;
  out->section = *sec;
  out->k = k;
  out->tol = o.tol;
  size_t ns = ss_series_count();
  ss_orbit_series *ser = calloc(ns, sizeof *ser);
  size_t *cap = calloc(ns, sizeof *cap);
  double *last_d = calloc(2 * ns, sizeof *last_d);
  if (!ser || !cap || !last_d) {
    free(ser), free(cap), free(last_d);
    return ss_error_set(err, SS_ENOMEM, "orbit: out of memory");
  }
  shooter sh = {.s0 = *guess, .lambda = 1, .prev_res = INFINITY, .best_res = INFINITY,
                .force_track = track_first};
  sh.s0.t = 0;
  for (int i = SS_WM; i < SS_NY; i++) sh.s0.y[i] = 0;
  reduce(p, sh.s0.y, sh.x0);
  lift(p, sh.x0, sh.s0.y);
  memcpy(sh.x_prev, sh.x0, sizeof sh.x0);
  int it_n = 0, converged = 0;
  tracker tr;
  pass ps;
  for (it_n = 1; it_n <= o.max_iter; it_n++) {
    if (o.progress) /* after the first guess (80%), period k's share of the rest */
      o.progress(o.user,
                 (size_t)((0.8 + 0.2 * ((k - 1) + (double)(it_n - 1) / o.max_iter) / o.max_k) *
                          SS_RUN_PARTS),
                 SS_RUN_PARTS);
    free_turns(ser, ns);
    /* the series are followed only where this pass may be the last one */
    int track = sh.force_track || sh.prev_res <= sqrt(o.tol) || it_n == o.max_iter;
    tracker_init(&tr, p, track, cap, last_d, ser);
    rc = one_pass(p, &sh.s0, sec, k, 1, &tr, &o, stop, &ps, err);
    add_stats(&out->st, &ps.st);
    if (rc) break;
    if (!ps.returned) {
      free(tr.ev);
      if (sh.lambda > 1.0 / 64 && it_n > 1) { /* the step went too far: shorten it */
        sh.lambda /= 4;
        back_off(p, &sh);
        continue;
      }
      rc = ss_error_set(err, SS_ENOTFOUND,
                        "no return to the section within %g s (iteration %d): no orbit of %d "
                        "return%s here",
                        o.t_return_max * k, it_n, k, k == 1 ? "" : "s");
      break;
    }
    int next = shoot_update(p, sec, &sh, &tr, &ps, &o, track, it_n, out, &rc, err);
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
    if (rc) return rc;
    return ss_error_set(err, SS_ENOTFOUND,
                        "shooting did not converge in %d iterations (residual %.3g, tolerance %g)",
                        o.max_iter, out->residual, o.tol);
  }
  return orbit_finish(p, &sh.s0, &ps, &tr, &o, out, err);
}

/* ---- the orbit a transient reaches ------------------------------------------------- */

typedef struct sticks {
  ss_sim_state last[2]; /* the state after the last stick entry of each wheel */
  int n[2];
} sticks;

static int stick_event(void *ud, const ss_event *ev, const double *yb, const double *ya,
                       const int *mb, const int *ma) {
  (void)yb, (void)mb;
  sticks *s = ud;
  if (ev->kind != SS_EV_STICK) return SS_OK;
  int w = ev->wheel;
  s->n[w]++;
  s->last[w].t = ev->t;
  memcpy(s->last[w].y, ya, sizeof s->last[w].y);
  for (int i = 0; i < 2; i++) {
    s->last[w].mode[i] = ma[i];
    s->last[w].armed[i] = 0;
  }
  return SS_OK;
}

typedef struct zrange {
  double lo, hi, t_from; /* rad/s, the range of z1 (= of w1) from t_from on */
} zrange;

static int zrange_step(void *ud, const ss_integrator *it, double t0, double t1) {
  (void)t0;
  zrange *z = ud;
  if (t1 < z->t_from) return SS_OK;
  const ss_sim_state *st = ss_integrator_state(it);
  z->lo = fmin(z->lo, st->y[SS_Z1]);
  z->hi = fmax(z->hi, st->y[SS_Z1]);
  return SS_OK;
}

/* Returns of the transient to the section from s: the spread of successive
 * return points, the amplitude trend, the largest Lyapunov exponent from the
 * section maps' derivatives renormalised at each return. */
static int judge_returns(const ss_params *p, const ss_sim_state *s, const ss_section *sec,
                         const ss_orbit_opts *o, const volatile sig_atomic_t *stop, ss_orbit *out,
                         ss_error *err) {
  ss_sim_state cur = *s;
  double v[NR] = {1, 1, 1, 1, 1}, lsum = 0, tsum = 0;
  double xprev[NR], amp_first = NAN, amp_last = NAN, spread = 0;
  int idx[NR];
  reduce(p, cur.y, xprev);
  int falling = 0, n = 0;
  double amp_prev = NAN;
  for (n = 0; n < o->lyap_returns; n++) {
    tracker tr;
    tracker_init(&tr, p, 0, NULL, NULL, NULL);
    pass ps;
    int rc = one_pass(p, &cur, sec, 1, 1, &tr, o, stop, &ps, err);
    add_stats(&out->st, &ps.st);
    free(tr.ev);
    if (rc) return rc;
    if (!ps.returned) break;
    double x1[NR], DPr[NR * NR], w[NR], nw = 0;
    reduce(p, ps.end.y, x1);
    int nf = free_coords(sec, &cur, idx);
    double d = 0;
    for (int a = 0; a < nf; a++) {
      int i = idx[a];
      double range = tr.range_hi[i] - tr.range_lo[i];
      double scale = fmax(range, idx[a] < 2 ? SCALE_ANGLE : SCALE_RATE);
      d = fmax(d, fabs(x1[i] - xprev[i]) / scale);
    }
    if (n >= o->lyap_returns / 2) spread = fmax(spread, d);
    double amp = tr.range_hi[2] - tr.range_lo[2] + tr.range_hi[3] - tr.range_lo[3];
    if (n == 0) amp_first = amp;
    if (!isnan(amp_prev)) {
      if (amp < amp_prev) falling++;
    }
    amp_prev = amp_last = amp;
    reduce_map(p, ps.poincare, DPr);
    for (int i = 0; i < NR; i++) {
      w[i] = 0;
      for (int j = 0; j < NR; j++) w[i] += DPr[i * NR + j] * v[j];
      nw += w[i] * w[i];
    }
    nw = sqrt(nw);
    /* Benettin: the first half of the returns only aligns the vector */
    int count = n >= o->lyap_returns / 2;
    if (nw > 0) {
      if (count) lsum += log(nw);
      for (int i = 0; i < NR; i++) v[i] = w[i] / nw;
    }
    if (count) tsum += ps.period;
    out->t_searched += ps.period;
    memcpy(xprev, x1, sizeof x1);
    cur = ps.end;
    cur.t = 0;
  }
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

/* The scout stops once wheel 1 has stuck twice (or wheel 2 six times): the
 * last stick entry is then a good enough first guess for Newton. */
#define SCOUT_DONE 100

static int scout_event(void *ud, const ss_event *ev, const double *yb, const double *ya,
                       const int *mb, const int *ma) {
  scout *sc = ud;
  stick_event(&sc->sk, ev, yb, ya, mb, ma);
  if (sc->early && ev->kind == SS_EV_STICK && (sc->sk.n[0] >= 2 || sc->sk.n[1] >= 6))
    return SCOUT_DONE;
  return SS_OK;
}

/* The transient from s0: where it sticks, how far z1 ranges in its second
 * half; then the section and a first guess on it. */
static int scout_transient(const ss_params *p, const ss_sim_state *s0, const ss_orbit_opts *o,
                           const volatile sig_atomic_t *stop, ss_section *sec,
                           ss_sim_state *guess, double *amp, ss_orbit *out, ss_error *err) {
  ss_integrator *it = NULL;
  int rc = ss_integrator_new(p, s0, 0, &it, err);
  if (rc) return rc;
  scout sc;
  memset(&sc, 0, sizeof sc);
  double T = o->t_transient > 0 ? o->t_transient : 1e-3;
  sc.zr = (zrange){INFINITY, -INFINITY, s0->t + 0.5 * T};
  sc.early = o->section != SS_SEC_LEVEL;
  sc.o = o, sc.t_start = s0->t, sc.span = T, sc.t_next = s0->t;
  ss_integrator_set_observer(it, scout_step, scout_event, &sc);
  int why;
  rc = ss_integrator_advance(it, s0->t + T, NULL, stop, &why, err);
  if (rc == SCOUT_DONE) rc = SS_OK;
  out->t_searched = ss_integrator_state(it)->t - s0->t;
  *amp = sc.zr.hi - sc.zr.lo; /* rad/s of w1 */
  memset(sec, 0, sizeof *sec);
  if (!rc) {
    int given = o->wheel >= 0 ? o->wheel : 0; /* the wheel of a given section */
    int w = o->section == SS_SEC_STICK ? given
            : o->wheel >= 0             ? o->wheel
            : sc.sk.n[0] >= 2           ? 0
            : sc.sk.n[1] >= 2           ? 1
                                        : -1;
    if (o->section == SS_SEC_LEVEL) w = -1;
    if (sc.zr.lo <= sc.zr.hi) out->z_lo = sc.zr.lo, out->z_hi = sc.zr.hi;
    if (w >= 0 && sc.sk.n[w] >= 1) {
      sec->kind = SS_SEC_STICK;
      sec->wheel = w;
      *guess = sc.sk.last[w];
    } else if (o->section == SS_SEC_STICK) {
      rc = ss_error_set(err, SS_ENOTFOUND, "wheel %d does not stick on the first %g s: no stick "
                        "section (try the level section)", given + 1, T);
    } else {
      sec->kind = SS_SEC_LEVEL;
      sec->wheel = o->wheel >= 0 ? o->wheel : 0;
      sec->level = isnan(o->level) ? 0.5 * (sc.zr.lo + sc.zr.hi) : o->level;
      if (*amp >= o->amp_min || !isnan(o->level)) {
        double t_lim = ss_integrator_state(it)->t + o->t_return_max;
        rc = ss_integrator_advance(it, t_lim, sec, stop, &why, err);
        if (!rc && why != SS_ADV_SECTION) { /* never came back to the level */
          if (*amp >= o->amp_min && !isnan(o->level)) out->level_missed = 1;
          *amp = 0;
        }
        out->t_searched = ss_integrator_state(it)->t - s0->t;
      }
      *guess = *ss_integrator_state(it);
    }
  }
  add_stats(&out->st, ss_integrator_stats(it));
  ss_integrator_free(it);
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
  ss_sim_state s0;
  if (start) s0 = *start; else ss_sim_state_initial(p, &s0);
  ss_section sec;
  ss_sim_state guess;
  double amp = 0;
  ss_stats st = {0};
  rc = scout_transient(p, &s0, &o, stop, &sec, &guess, &amp, out, err);
  if (rc) return rc;
  st = out->st;
  double t_searched = out->t_searched, z_lo = out->z_lo, z_hi = out->z_hi;
  if (sec.kind == SS_SEC_LEVEL && !(amp >= o.amp_min)) {
    out->verdict = SS_ORBIT_STEADY;
    out->section = sec;
    out->x0 = guess;
    out->nreturns = 0;
    return SS_OK;
  }
  ss_error e2;
  for (int k = 1; k <= o.max_k; k++) {
    if (o.progress)
      o.progress(o.user, (size_t)((0.8 + 0.2 * (k - 1) / o.max_k) * SS_RUN_PARTS), SS_RUN_PARTS);
    ss_orbit_free(out);
    rc = ss_orbit_shoot(p, &guess, &sec, k, &o, stop, out, &e2);
    add_stats(&st, &out->st);
    out->st = st;
    out->t_searched = t_searched;
    out->z_lo = z_lo, out->z_hi = z_hi;
    if (rc == SS_OK) return SS_OK;
    if (rc != SS_ENOTFOUND) {
      if (err) *err = e2;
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
  out->x0 = guess;
  out->st = st;
  out->t_searched = t_searched;
  out->iterations = iters;
  out->residual = res;
  out->tol = o.tol;
  rc = judge_returns(p, &guess, &sec, &o, stop, out, err);
  return rc;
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
}

void ss_cycle_branch_free(ss_cycle_branch *b) {
  if (!b) return;
  free(b->pt);
  b->pt = NULL;
  b->n = 0;
}

#define NA (NR + 1) /* free coordinates and the parameter, at most */

/* The continuation's fixed data: the section, the discrete state on it, the
 * free coordinates and the scales in which the arclength is measured. */
typedef struct cont {
  const ss_params *p;
  const ss_param_info *pi;
  ss_section sec;
  int k;
  ss_sim_state s0;
  int idx[NR], n;
  double sx[NR], sl; /* scales of the free coordinates and of the parameter */
  double xfix[NR];   /* the full reduced state (the fixed coordinates' values) */
  double range[NR];  /* the reduced coordinates' ranges on the last point_data cycle */
  double D[NR * NR]; /* the reduced section map's derivative of the last variational pass */
  int have_D;
  /* a return whose wheels' modes differ from the section state's: the
   * arriving state and the parameter (for switching to the other side) */
  int mode_changed;
  ss_sim_state mc_end;
  double mc_lam;
  ss_orbit_opts oo;
  const volatile sig_atomic_t *stop;
  ss_stats st;
} cont;

/* A point in scaled coordinates: v[0..n-1] = x_F / sx, v[n] = lambda / sl. */
static void point_state(const cont *c, const double *v, double *x, double *lam) {
  memcpy(x, c->xfix, sizeof(double) * NR);
  for (int a = 0; a < c->n; a++) x[c->idx[a]] = v[a] * c->sx[a];
  *lam = v[c->n] * c->sl;
}

static int params_at(const cont *c, double lam, ss_params *q, ss_error *err) {
  *q = *c->p;
  return ss_param_set(q, c->pi, lam, err);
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
  int rc = params_at(c, lam, &q, err);
  if (rc) return rc;
  ss_sim_state s = c->s0;
  s.t = 0;
  lift(&q, x, s.y);
  size_t ns = orb ? ss_series_count() : 0;
  ss_orbit_series *ser = NULL;
  size_t *cap = NULL;
  double *last_d = NULL;
  if (orb) {
    ser = calloc(ns, sizeof *ser);
    cap = calloc(ns, sizeof *cap);
    last_d = calloc(2 * ns, sizeof *last_d);
    if (!ser || !cap || !last_d) {
      free(ser), free(cap), free(last_d);
      return ss_error_set(err, SS_ENOMEM, "orbit: out of memory");
    }
  }
  tracker tr;
  tracker_init(&tr, &q, orb != NULL, cap, last_d, ser);
  pass ps;
  rc = one_pass(&q, &s, &c->sec, c->k, variational, &tr, &c->oo, c->stop, &ps, err);
  add_stats(st, &ps.st);
  if (!rc && !ps.returned)
    rc = ss_error_set(err, SS_ENOTFOUND, "no return to the section at %s = %g", c->pi->name, lam);
  for (int w = 0; w < 2 && !rc; w++)
    if (ps.end.mode[w] != s.mode[w]) {
      rc = ss_error_set(err, SS_ENOTFOUND, "the wheels' modes on the section change at %s = %g",
                        c->pi->name, lam);
      if (mc) {
        mc->mode_changed = 1;
        mc->mc_end = ps.end;
        mc->mc_lam = lam;
      }
    }
  if (!rc) {
    reduce(&q, ps.end.y, x1);
    if (DPr) reduce_map(&q, ps.poincare, DPr);
    if (range)
      for (int i = 0; i < NR; i++) range[i] = tr.range_hi[i] - tr.range_lo[i];
  }
  if (!rc && orb) {
    orbit_clear(orb);
    orb->section = c->sec;
    orb->k = c->k;
    orb->tol = c->oo.tol;
    orb->iterations = 1;
    orb->st = ps.st;
    rc = orbit_finish(&q, &s, &ps, &tr, &c->oo, orb, err); /* takes ser and tr.ev */
    if (rc) ss_orbit_free(orb);
  } else {
    for (size_t i = 0; i < ns; i++) free(ser[i].turn_t), free(ser[i].turn_v);
    free(ser);
    free(tr.ev);
  }
  free(cap);
  free(last_d);
  return rc;
}

/* The parameter column's pass, run beside the main pass on a second thread. */
typedef struct fd_job {
  const cont *c;
  const double *x;
  double lam;
  double x2[NR];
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
  double x[NR], lam, x1[NR], DPr[NR * NR];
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
  if (!rc && chord) memcpy(DPr, c->D, sizeof DPr);
  else if (!rc) memcpy(c->D, DPr, sizeof DPr), c->have_D = 1;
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
      J[a * (n + 1) + b] = (DPr[i * NR + c->idx[b]] - (a == b)) * c->sx[b] / c->sx[a];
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
  double G[NR], A[NA * NA], b[NA], d[NA];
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

static void point_from_orbit(cont *c, double lam, const ss_params *qp, const ss_sim_state *s,
                             const ss_orbit *op, ss_cycle_point *pt);

/* The full cycle at a corrected point (one tracked pass). */
static int point_data(cont *c, const double *v, ss_cycle_point *pt, ss_error *err) {
  double x[NR], lam;
  point_state(c, v, x, &lam);
  ss_params q;
  if (params_at(c, lam, &q, err)) return SS_EINVAL;
  ss_sim_state s = c->s0;
  s.t = 0;
  lift(&q, x, s.y);
  ss_orbit o;
  ss_orbit_opts oo = c->oo;
  oo.tol = fmax(oo.tol, 1e-5);
  int rc = shoot(&q, &s, &c->sec, c->k, &oo, c->stop, &o, err, 1);
  add_stats(&c->st, &o.st);
  if (rc) {
    ss_orbit_free(&o);
    return rc;
  }
  point_from_orbit(c, lam, &q, &s, &o, pt);
  ss_orbit_free(&o);
  return SS_OK;
}

/* The branch point of the orbit o through s at lam (parameters q); the
 * coordinates' ranges on it become the continuation's next scales. */
static void point_from_orbit(cont *c, double lam, const ss_params *qp, const ss_sim_state *s,
                             const ss_orbit *op, ss_cycle_point *pt) {
  const ss_orbit o = *op;
  const ss_params q = *qp;
  memset(pt, 0, sizeof *pt);
  pt->lambda = lam;
  pt->period = o.period;
  const ss_orbit_series *w1 = ss_orbit_series_find(&o, "w1"), *ms = ss_orbit_series_find(&o, "Mshaft");
  pt->w1_min = w1->min, pt->w1_max = w1->max;
  pt->Mshaft_min = ms->min, pt->Mshaft_max = ms->max;
  pt->mu_max = o.mu_max;
  pt->stability = o.stability;
  memcpy(pt->mult_re, o.mult_re, sizeof pt->mult_re);
  memcpy(pt->mult_im, o.mult_im, sizeof pt->mult_im);
  memcpy(pt->mult_kind, o.mult_kind, sizeof pt->mult_kind);
  pt->nstick[0] = o.nstick[0], pt->nstick[1] = o.nstick[1];
  pt->stick_frac[0] = o.stick_frac[0], pt->stick_frac[1] = o.stick_frac[1];
  for (size_t i = 0; i < o.nev; i++) pt->nevents += o.ev[i].kind != SS_EV_ARM;
  pt->x0 = *s;
  /* the reduced coordinates' ranges, from the series that are linear in them */
  const char *nm[NR] = {"Mshaft", "Mcoupling", "w1", "w2", "wr"};
  double per[NR] = {q.k1, q.kr, 1, 1, 1};
  for (int i = 0; i < NR; i++) {
    const ss_orbit_series *r = ss_orbit_series_find(&o, nm[i]);
    c->range[i] = r ? (r->max - r->min) / per[i] : NAN;
  }
}

/* The point of a corrected orbit (from correct) at v; frees orb. */
static void point_of(cont *c, const double *v, ss_orbit *orb, ss_cycle_point *pt) {
  double x[NR], lam;
  point_state(c, v, x, &lam);
  ss_params q = *c->p;
  ss_error e;
  ss_param_set(&q, c->pi, lam, &e);
  ss_sim_state s = c->s0;
  s.t = 0;
  lift(&q, x, s.y);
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
    double sx = fmax(isfinite(r) ? r : c->sx[a], c->idx[a] < 2 ? SCALE_ANGLE : SCALE_RATE);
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
    double vp[NA], v[NA], J[NR * NA];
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
             "s); a multiplier passes +1", c->pi->name, lf, Tf);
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
               c->pi->name, at.lambda, B->mu_max > 1 ? "loses stability" : "becomes stable", re, im);
      add_special(b, kind, at.lambda, at.period, re, im, what);
    }
  }
  if (events_differ(A, B)) {
    ss_cycle_point at = *B;
    locate(c, va, ta, ds, -1, 1, 1, A, o, &at, &e);
    char where[64];
    snprintf(where, sizeof where, "near %s = %.6g", c->pi->name, at.lambda);
    events_what(A, B, where, what, sizeof what);
    add_special(b, SS_CP_EVENTS, at.lambda, at.period, NAN, NAN, what);
  }
}

static const char *mode_name(int m) {
  return m == SS_STUCK ? "stuck" : m == SS_FORWARD ? "sliding forward" : "sliding backward";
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
  ss_sim_state g = c->mc_end;
  g.t = 0;
  for (int w = 0; w < 2; w++)
    if (g.mode[w] == SS_STUCK) g.y[SS_Z1 + w] = 0;
  ss_orbit on;
  int rc = shoot(&q, &g, &c->sec, c->k, &c->oo, c->stop, &on, &e, 0);
  add_stats(&c->st, &on.st);
  /* the last point (push_point below may move the points) */
  const ss_cycle_point L = b->pt[b->n - 1];
  const double L_lambda = L.lambda, L_period = L.period;
  if (rc || on.verdict != SS_ORBIT_CYCLE || fabs(on.period - L_period) > 0.05 * L_period) {
    ss_orbit_free(&on);
    return SS_ENOTFOUND;
  }
  cont save = *c;
  int om[2] = {c->s0.mode[0], c->s0.mode[1]};
  double tl_old = t[c->n];
  c->s0 = on.x0;
  c->n = free_coords(&c->sec, &c->s0, c->idx);
  reduce(&q, on.x0.y, c->xfix);
  ss_cycle_point pt;
  point_from_orbit(c, lam, &q, &on.x0, &on, &pt);
  ss_orbit_free(&on);
  for (int a = 0; a < c->n; a++) {
    double r = c->range[c->idx[a]];
    c->sx[a] = fmax(isfinite(r) ? r : 0, c->idx[a] < 2 ? SCALE_ANGLE : SCALE_RATE);
  }
  double vn[NA], tn[NA], G[NR], J[NR * NA];
  for (int a = 0; a < c->n; a++) vn[a] = c->xfix[c->idx[a]] / c->sx[a];
  vn[c->n] = lam / c->sl;
  c->have_D = 0;
  if (cont_eval(c, vn, 1, G, J, NULL, &e) || tangent(c, J, NULL, tn) || push_point(b, cap, &pt)) {
    *c = save;
    return SS_ENOTFOUND;
  }
  if (tn[c->n] * tl_old < 0)
    for (int j = 0; j <= c->n; j++) tn[j] = -tn[j];
  memcpy(v, vn, sizeof vn);
  memcpy(t, tn, sizeof tn);
  char what[160];
  int w = om[0] != c->s0.mode[0] ? 0 : 1;
  snprintf(what, sizeof what, "the modes on the section change between %s = %.6g and %.6g: "
           "wheel %d %.16s -> %.16s there (continued)", c->pi->name,
           L_lambda, lam, w + 1, mode_name(om[w]), mode_name(c->s0.mode[w]));
  add_special(b, SS_CP_EVENTS, 0.5 * (L_lambda + lam), pt.period, NAN, NAN, what);
  /* the same step may cross a change of the event sequence as well */
  if (events_differ(&L, &pt)) {
    char where[96];
    snprintf(where, sizeof where, "between %s = %.6g and %.6g", c->pi->name, L_lambda, lam);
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
static int cycle_continue_start(cont *c, const ss_params *p, const ss_param_info *param,
                                double to, double lam0, const ss_orbit *start,
                                const ss_cycle_branch_opts *o, const volatile sig_atomic_t *stop,
                                ss_cycle_branch *out, size_t *cap, double *v, double *t,
                                ss_error *err) {
  memset(c, 0, sizeof *c);
  c->p = p;
  c->pi = param;
  c->sec = start->section;
  c->k = start->k;
  c->s0 = start->x0;
  c->stop = stop;
  ss_orbit_opts_default(&c->oo);
  c->oo.tol = o->tol;
  c->n = free_coords(&c->sec, &c->s0, c->idx);
  reduce(p, start->x0.y, c->xfix);
  c->sl = fabs(to - lam0);
  out->param = param;
  out->section = c->sec;
  out->k = c->k;
  /* scales: the coordinates' ranges on the start cycle */
  double x1[NR], range[NR];
  int rc = cont_pass(c, c->xfix, lam0, 0, x1, NULL, range, NULL, &c->st, NULL, err);
  if (rc) return rc;
  for (int a = 0; a < c->n; a++)
    c->sx[a] = fmax(range[c->idx[a]], c->idx[a] < 2 ? SCALE_ANGLE : SCALE_RATE);
  int m = c->n + 1;
  double J[NR * NA], G[NR];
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
  double vp[NA], Jn[NR * NA];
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
  ss_sim_state g = last->x0;
  g.t = 0;
  ss_orbit on;
  int rc = shoot(&q, &g, &c->sec, c->k, &c->oo, c->stop, &on, &e, 0);
  add_stats(&c->st, &on.st);
  if (rc || on.verdict != SS_ORBIT_CYCLE || fabs(on.period - last->period) > TARGET_PERIOD * last->period) {
    ss_orbit_free(&on);
    return rc == SS_EINTR ? SS_EINTR : SS_OK;
  }
  ss_cycle_point pt;
  point_from_orbit(c, to, &q, &on.x0, &on, &pt);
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
static int branch_stopped(ss_cycle_branch *out, const cont *c, const ss_param_info *param,
                          ss_error *err) {
  out->st = c->st;
  out->stopped = 1;
  snprintf(out->end, sizeof out->end, "interrupted at %s = %g; the branch is partial",
           param->name, out->pt[out->n - 1].lambda);
  return ss_error_set(err, SS_EINTR, "%s", out->end);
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
  cont c;
  size_t cap = 0;
  double v[NA], t[NA];
  rc = cycle_continue_start(&c, p, param, to, lam0, start, &o, stop, out, &cap, v, t, err);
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
    if (stop && *stop) return branch_stopped(out, &c, param, err);
    double vn[NA], tn[NA];
    int iters = 0;
    ss_error ce;
    rc = cycle_step(&c, &o, v, t, tp, ds, ds_prev, vn, tn, &iters, &pt, &ce);
    double range_new[NR];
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
        snprintf(out->end, sizeof out->end, "lost at %s = %.6g: %s (smallest step)", param->name,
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
      if (end_on_target(&c, out, to) == SS_EINTR) return branch_stopped(out, &c, param, err);
      out->reached = 1;
      snprintf(out->end, sizeof out->end, "reached %s = %g", param->name, to);
      break;
    }
    small = ds <= SMALL_DS * o.ds_min ? small + 1 : 0;
    if (small >= STALL_STEPS) {
      snprintf(out->end, sizeof out->end, "stalled at %s = %.6g: five steps at the smallest size "
               "(the cycle changes faster than the steps can follow)", param->name, pt.lambda);
      break;
    }
    if (iters <= FAST_ITERS) ds = fmin(ds * DS_GROW, o.ds_max);
    else if (iters >= SLOW_ITERS) ds = fmax(ds * DS_SHRINK, o.ds_min);
  }
  out->st = c.st;
  return SS_OK;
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
      lift(&q, x, st.y);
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
