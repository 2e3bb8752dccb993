/* The turning points of a transient's series, taken from the integrator's
 * dense output while it runs (issue 25): a series' rate is evaluated at
 * every step's ends, a sign change inside a step is bisected on the dense
 * output for the stationary point, and the values on either side of every
 * event (where a series may jump or kink) are kept.  The points are reduced
 * on the fly to the series' reversals: between two kept points the series is
 * monotone, so the extremes and the rainflow count of any window follow from
 * them and the window's end values, independent of the output step. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim_turns.h"

enum { BISECT = 60 };

static int tracked(const ss_series_info *si) {
  static const char *const names[] = {"w1", "w2", "wr", "s1", "s2", "twist", "Mshaft", "rtwist", "Mcoupling"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
    if (strcmp(si->name, names[i]) == 0) return 1;
  return 0;
}

/* The series integrated over time (ss_turns.ci): what ss_run_drive_measure
 * averages. */
static int integrated(const ss_series_info *si) {
  static const char *const names[] = {"tau1", "tau2", "s1", "s2"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
    if (strcmp(si->name, names[i]) == 0) return 1;
  return 0;
}

int ssi_turns_init(ssi_turns *tr, const ss_params *p, const double *y0, ss_error *err) {
  memset(tr, 0, sizeof *tr);
  tr->p = p;
  tr->y0 = y0;
  tr->ns = ss_series_count();
  tr->turns = calloc(tr->ns, sizeof *tr->turns);
  tr->last_d = calloc(2 * tr->ns, sizeof *tr->last_d);
  if (!tr->turns || !tr->last_d) {
    ssi_turns_free(tr);
    return ss_error_set(err, SS_ENOMEM, "out of memory for the turning points");
  }
  tr->last_v = tr->last_d + tr->ns;
  for (size_t i = 0; i < tr->ns && tr->nidx < SSI_TURNS_MAX; i++)
    if (tracked(ss_series_at(i))) tr->idx[tr->nidx++] = i;
  for (size_t i = 0; i < tr->ns && tr->niidx < SSI_INT_MAX; i++)
    if (integrated(ss_series_at(i))) tr->iidx[tr->niidx++] = (int)i;
  return SS_OK;
}

void ss_turns_free_all(ss_turns *t, size_t ns) {
  if (!t) return;
  for (size_t i = 0; i < ns; i++) free(t[i].t), free(t[i].v), free(t[i].ci);
  free(t);
}

void ssi_turns_free(ssi_turns *tr) {
  ss_turns_free_all(tr->turns, tr->ns);
  free(tr->last_d);
  memset(tr, 0, sizeof *tr);
}

ss_turns *ssi_turns_take(ssi_turns *tr) {
  for (int j = 0; tr->turns && j < tr->niidx; j++) {
    ss_turns *u = &tr->turns[tr->iidx[j]];
    u->ci_tend = tr->c_t, u->ci_end = tr->c_v[j];
  }
  ss_turns *t = tr->turns;
  tr->turns = NULL;
  free(tr->last_d);
  tr->last_d = NULL;
  return t;
}

/* Appends (tt, vv) to the points t, v (n of them, room for cap), keeping
 * only reversals: a value equal to the last one, or one that goes on in the
 * last point's direction, replaces nothing or the last point.  -1: out of
 * memory. */
int ssi_push_reversal(double **t, double **v, size_t *n, size_t *cap, double tt, double vv) {
  if (*n > 0 && vv == (*v)[*n - 1]) return 0;
  if (*n >= 2 && ((*v)[*n - 1] - (*v)[*n - 2]) * (vv - (*v)[*n - 1]) > 0) {
    (*t)[*n - 1] = tt, (*v)[*n - 1] = vv;
    return 0;
  }
  if (*n == *cap) {
    size_t nc = *cap ? 2 * *cap : 16;
    double *a = realloc(*t, nc * sizeof *a);
    if (!a) return -1;
    *t = a;
    double *b = realloc(*v, nc * sizeof *b);
    if (!b) return -1;
    *v = b;
    *cap = nc;
  }
  (*t)[*n] = tt, (*v)[*n] = vv;
  (*n)++;
  return 0;
}

/* The same for series i's record (a non-finite value is not kept). */
static void add_point(ssi_turns *tr, size_t i, double t, double v) {
  ss_turns *s = &tr->turns[i];
  if (isfinite(v) && ssi_push_reversal(&s->t, &s->v, &s->n, &s->cap, t, v)) tr->nomem = 1;
}

static double value(const ssi_turns *tr, const ss_series_info *si, double t, const double *y,
                    const int *mode) {
  signed char m[2] = {(signed char)mode[0], (signed char)mode[1]};
  return si->eval(tr->p, t, y, m, tr->y0);
}

/* The states a central difference along y' takes a series' rate between
 * (the series are smooth functions of the state within a mode). */
typedef struct probe {
  double h, ya[SS_NY], yb[SS_NY];
} probe;

/* The state y at time t of the current step (its dense output) and the
 * probe about it; SS_ESOLVER when the integrator cannot give them. */
static int probe_at(probe *pr, const ss_integrator *it, double t, double *y) {
  double yd[SS_NY];
  if (ss_integrator_dky(it, t, 0, y) || ss_integrator_dky(it, t, 1, yd)) return SS_ESOLVER;
  double n = 0, nd = 0;
  for (int i = 0; i < SS_NX; i++) n += y[i] * y[i], nd += yd[i] * yd[i];
  pr->h = 1e-6 * (sqrt(n) + 1e-3) / (sqrt(nd) + 1e-300);
  for (int i = 0; i < SS_NY; i++) pr->ya[i] = y[i] + pr->h * yd[i], pr->yb[i] = y[i] - pr->h * yd[i];
  return SS_OK;
}

static double rate(const ssi_turns *tr, const ss_series_info *si, double t, const probe *pr,
                   const int *mode) {
  return (value(tr, si, t + pr->h, pr->ya, mode) - value(tr, si, t - pr->h, pr->yb, mode)) /
         (2 * pr->h);
}

/* Where a rate that is da at ta and of the other sign at tb vanishes:
 * bisected on rate(ctx, t, &d) (SS_ESOLVER when it cannot be evaluated). */
typedef int (*rate_fn)(void *ctx, double t, double *d);
static int bisect_rate(rate_fn rate, void *ctx, double ta, double da, double tb, double *tm) {
  for (int k = 0; k < BISECT && tb - ta > 1e-15 * fabs(tb) + 1e-300; k++) {
    double m = 0.5 * (ta + tb), dm;
    if (rate(ctx, m, &dm)) return SS_ESOLVER;
    if (dm == 0) {
      ta = tb = m;
      break;
    }
    if ((dm > 0) == (da > 0))
      ta = m, da = dm;
    else
      tb = m;
  }
  *tm = 0.5 * (ta + tb);
  return SS_OK;
}

/* A registry series' rate on the current step (bisect_rate's ctx). */
typedef struct series_rate {
  const ssi_turns *tr;
  const ss_integrator *it;
  const ss_series_info *si;
  const int *mode;
} series_rate;

static int series_rate_at(void *ctx, double t, double *d) {
  const series_rate *c = ctx;
  double y[SS_NY];
  probe pr;
  if (probe_at(&pr, c->it, t, y)) return SS_ESOLVER;
  *d = rate(c->tr, c->si, t, &pr, c->mode);
  return SS_OK;
}

/* The stationary point between ta (rate da) and tb on the current step. */
static int stationary(ssi_turns *tr, const ss_integrator *it, size_t i, double ta, double da,
                      double tb, const int *mode) {
  series_rate c = {tr, it, ss_series_at(i), mode};
  double y[SS_NY], tm;
  if (bisect_rate(series_rate_at, &c, ta, da, tb, &tm)) return SS_ESOLVER;
  if (ss_integrator_dky(it, tm, 0, y)) return SS_ESOLVER;
  add_point(tr, i, tm, value(tr, c.si, tm, y, mode));
  return SS_OK;
}

/* ---- integrals ---------------------------------------------------------------- */

/* The integrated series at time t of the current step (state y). */
static void int_values(const ssi_turns *tr, double t, const double *y, const int *mode, double *f) {
  for (int j = 0; j < tr->niidx; j++) f[j] = value(tr, ss_series_at((size_t)tr->iidx[j]), t, y, mode);
}

/* Adds to v the integrals over [a, b] of the current step by Simpson's rule
 * on the dense output (exact for cubics; the step's ends are evaluated
 * once, shared with the next step: one more state per step, a twentieth of
 * a run's time): fa, fb the series at a and b. */
static int integrate(const ssi_turns *tr, const ss_integrator *it, double a, double b,
                     const double *fa, const double *fb, const int *mode, double *v) {
  if (!(b > a)) return SS_OK;
  double m = 0.5 * (a + b), y[SS_NY], fm[SSI_INT_MAX];
  if (ss_integrator_dky(it, m, 0, y)) return SS_ESOLVER;
  int_values(tr, m, y, mode, fm);
  for (int j = 0; j < tr->niidx; j++) v[j] += (b - a) / 6 * (fa[j] + 4 * fm[j] + fb[j]);
  return SS_OK;
}

/* Appends the integrals v as grid point ci_n's. */
static void keep_integrals(ssi_turns *tr, const double *v) {
  for (int j = 0; j < tr->niidx; j++) {
    ss_turns *u = &tr->turns[tr->iidx[j]];
    if (u->ci_n == u->ci_cap) {
      size_t nc = u->ci_cap ? 2 * u->ci_cap : 1024;
      double *a = realloc(u->ci, nc * sizeof *a);
      if (!a) { tr->nomem = 1; return; }
      u->ci = a, u->ci_cap = nc;
    }
    u->ci[u->ci_n++] = v[j];
  }
}

/* The integrals over the step [t0, t1] (y1 the state at t1), and up to
 * every grid time in it: each from the step's start, so that the step's own
 * integral (and the sum of them) does not depend on where the grid cuts it. */
static int integrals_step(ssi_turns *tr, const ss_integrator *it, double t0, double t1,
                          const double *y1, const int *mode) {
  if (tr->niidx == 0) return SS_OK;
  ss_turns *u = &tr->turns[tr->iidx[0]];
  if (!tr->int_on) { /* the run's start: grid point 0 */
    tr->int_on = 1;
    tr->c_t = t0;
    for (int j = 0; j < tr->niidx; j++) {
      ss_turns *w = &tr->turns[tr->iidx[j]];
      w->ci_t0 = t0, w->ci_dt = tr->p->dt;
    }
    keep_integrals(tr, tr->c_v);
  }
  double a = fmax(tr->c_t, t0), y[SS_NY], fa[SSI_INT_MAX], fb[SSI_INT_MAX];
  if (tr->have_end && a == tr->c_t) {
    memcpy(fa, tr->f_end, sizeof fa);
  } else { /* after an event: the values in the step's own mode */
    if (ss_integrator_dky(it, a, 0, y)) return SS_ESOLVER;
    int_values(tr, a, y, mode, fa);
  }
  for (;;) {
    double tk = u->ci_t0 + (double)u->ci_n * u->ci_dt, v[SSI_INT_MAX], fk[SSI_INT_MAX];
    if (!(tk <= t1)) break;
    if (ss_integrator_dky(it, tk, 0, y)) return SS_ESOLVER;
    int_values(tr, tk, y, mode, fk);
    memcpy(v, tr->c_v, sizeof v);
    int rc = integrate(tr, it, a, tk, fa, fk, mode, v);
    if (rc) return rc;
    keep_integrals(tr, v);
    if (tr->nomem) return SS_ENOMEM;
  }
  int_values(tr, t1, y1, mode, fb);
  int rc = integrate(tr, it, a, t1, fa, fb, mode, tr->c_v);
  if (t1 >= tr->c_t) {
    tr->c_t = t1;
    memcpy(tr->f_end, fb, sizeof fb);
    tr->have_end = 1;
  }
  return rc;
}

int ssi_turns_step(ssi_turns *tr, const ss_integrator *it, double t0, double t1, const int *mode) {
  double y[SS_NY];
  if (!tr->have_last) {
    probe pr;
    if (probe_at(&pr, it, t0, y)) return SS_ESOLVER;
    for (int j = 0; j < tr->nidx; j++) {
      size_t i = (size_t)tr->idx[j];
      const ss_series_info *si = ss_series_at(i);
      double v = value(tr, si, t0, y, mode);
      add_point(tr, i, t0, v);
      tr->last_v[i] = v;
      tr->last_d[i] = rate(tr, si, t0, &pr, mode);
    }
    tr->have_last = 1;
  }
  probe pr;
  if (probe_at(&pr, it, t1, y)) return SS_ESOLVER;
  for (int j = 0; j < tr->nidx; j++) {
    size_t i = (size_t)tr->idx[j];
    const ss_series_info *si = ss_series_at(i);
    double v = value(tr, si, t1, y, mode), d = rate(tr, si, t1, &pr, mode);
    double dl = tr->last_d[i];
    if (d != 0 && dl != 0 && (d > 0) != (dl > 0)) {
      int rc = stationary(tr, it, i, t0, dl, t1, mode);
      if (rc) return rc;
    }
    tr->last_v[i] = v;
    tr->last_d[i] = d;
    /* the step's end: kept until a later point shows it is no reversal */
    add_point(tr, i, t1, v);
  }
  int rc = integrals_step(tr, it, t0, t1, y, mode); /* y: the state at t1 */
  if (rc) return rc;
  return tr->nomem ? SS_ENOMEM : SS_OK;
}

int ssi_turns_event(ssi_turns *tr, double t, const double *yb, const double *ya, const int *mb,
                    const int *ma) {
  for (int j = 0; j < tr->nidx; j++) {
    size_t i = (size_t)tr->idx[j];
    const ss_series_info *si = ss_series_at(i);
    add_point(tr, i, t, value(tr, si, t, yb, mb));
    add_point(tr, i, t, value(tr, si, t, ya, ma));
  }
  tr->have_last = 0;
  tr->have_end = 0; /* the series may jump: the next step evaluates its start */
  return tr->nomem ? SS_ENOMEM : SS_OK;
}

/* ---- one affine series of a description's run ----------------------------------- */

double ssi_lin_value(const ss_lin_series *ls, const double *y) {
  double v = ls->c0;
  for (int j = 0; j < ls->n; j++) v += ls->c[j] * y[ls->idx[j]];
  return v;
}

/* Its rate at t on the current step lr->it: the dense output's derivative. */
static int lin_rate_at(void *ctx, double t, double *d) {
  const ssi_lin *lr = ctx;
  double yd[SS_SYS_NY_MAX];
  if (ss_integrator_dky(lr->it, t, 1, yd)) return SS_ESOLVER;
  *d = ssi_lin_value(lr->ls, yd) - lr->ls->c0;
  return SS_OK;
}

/* Keeps (t, v).  The state is continuous across an event but for the stuck
 * wheel's projection onto zero slip (a change in the last digits): a value
 * at the time of the last point and within SAME_REL of it is that point, not
 * a reversal of 1e-11 Nm that would count as a cycle. */
#define SAME_REL 1e-9
static void lin_add(ssi_lin *lr, double t, double v) {
  if (!isfinite(v)) return;
  if (lr->n > 0 && lr->t[lr->n - 1] == t &&
      fabs(v - lr->v[lr->n - 1]) <= SAME_REL * (fabs(v) + fabs(lr->v[lr->n - 1])))
    return;
  if (ssi_push_reversal(&lr->t, &lr->v, &lr->n, &lr->cap, t, v)) lr->nomem = 1;
}

/* The value at t of the current step. */
static int lin_at(ssi_lin *lr, const ss_integrator *it, double t) {
  double y[SS_SYS_NY_MAX];
  if (ss_integrator_dky(it, t, 0, y)) return SS_ESOLVER;
  lin_add(lr, t, ssi_lin_value(lr->ls, y));
  return SS_OK;
}

int ssi_lin_step(ssi_lin *lr, const ss_integrator *it, double t0, double t1) {
  int rc;
  lr->it = it;
  if (!lr->have_last) {
    if ((rc = lin_at(lr, it, t0)) || (rc = lin_rate_at(lr, t0, &lr->last_d))) return rc;
    lr->have_last = 1;
  }
  double d, da = lr->last_d, tm;
  if ((rc = lin_rate_at(lr, t1, &d))) return rc;
  if (d != 0 && da != 0 && (d > 0) != (da > 0)) { /* a stationary point inside */
    if ((rc = bisect_rate(lin_rate_at, lr, t0, da, t1, &tm)) || (rc = lin_at(lr, it, tm)))
      return rc;
  }
  lr->last_d = d;
  if ((rc = lin_at(lr, it, t1))) return rc; /* kept until a later point shows it is no reversal */
  return lr->nomem ? SS_ENOMEM : SS_OK;
}

int ssi_lin_event(ssi_lin *lr, double t, const double *yb, const double *ya) {
  lin_add(lr, t, ssi_lin_value(lr->ls, yb));
  lin_add(lr, t, ssi_lin_value(lr->ls, ya));
  lr->have_last = 0;
  return lr->nomem ? SS_ENOMEM : SS_OK;
}

/* ---- queries ------------------------------------------------------------------ */

/* The output points inside [ta, tb] (clamped to the run): the first and last. */
static int window(const ss_run *run, double ta, double tb, size_t *ka, size_t *kb) {
  if (run->n == 0) return 0;
  size_t a = ss_run_index(run, ta), b = ss_run_index(run, tb);
  if (a < run->n - 1 && run->t[a] < ta) a++;
  if (b > 0 && run->t[b] > tb) b--;
  if (b < a) return 0;
  *ka = a, *kb = b;
  return 1;
}

int ss_run_reversals(const ss_run *run, const ss_series_info *si, double ta, double tb, double **t,
                     double **v, size_t *n, ss_error *err) {
  *t = *v = NULL;
  *n = 0;
  size_t ka, kb, cap = 0;
  if (!run || !si) return ss_error_set(err, SS_EINVAL, "reversals: no run or series");
  if (!window(run, ta, tb, &ka, &kb)) return SS_OK;
  int bad = 0;
  const ss_turns *all = ss_run_turns(run), *tu = all ? &all[si - ss_series_at(0)] : NULL;
  if (!tu || (tu->n == 0 && !tracked(si))) { /* no record: the output points */
    for (size_t k = ka; k <= kb && !bad; k++)
      bad = ssi_push_reversal(t, v, n, &cap, run->t[k], ss_series_value(run, si, k));
  } else {
    double t0 = run->t[ka], t1 = run->t[kb];
    bad = ssi_push_reversal(t, v, n, &cap, t0, ss_series_value(run, si, ka));
    /* the first recorded point after t0 (binary search) */
    size_t lo = 0, hi = tu->n;
    while (lo < hi) {
      size_t mid = lo + (hi - lo) / 2;
      if (tu->t[mid] <= t0) lo = mid + 1;
      else hi = mid;
    }
    for (size_t j = lo; j < tu->n && tu->t[j] < t1 && !bad; j++)
      bad = ssi_push_reversal(t, v, n, &cap, tu->t[j], tu->v[j]);
    if (!bad && kb > ka) bad = ssi_push_reversal(t, v, n, &cap, t1, ss_series_value(run, si, kb));
  }
  if (bad) {
    free(*t), free(*v);
    *t = *v = NULL;
    *n = 0;
    return ss_error_set(err, SS_ENOMEM, "out of memory for the turning points of %s", si->name);
  }
  return SS_OK;
}

int ss_run_extremes(const ss_run *run, const ss_series_info *si, double ta, double tb, double *lo,
                    double *hi) {
  *lo = NAN, *hi = NAN;
  double *t, *v;
  size_t n;
  if (ss_run_reversals(run, si, ta, tb, &t, &v, &n, NULL) || n == 0) return 0;
  double a = INFINITY, b = -INFINITY;
  for (size_t k = 0; k < n; k++) a = fmin(a, v[k]), b = fmax(b, v[k]);
  free(t), free(v);
  *lo = a, *hi = b;
  return 1;
}

/* The integral of the record u up to output time t, NaN when it holds none
 * there. */
static double integral_at(const ss_turns *u, double t) {
  if (!u || !u->ci || !(u->ci_dt > 0)) return NAN;
  double k = floor((t - u->ci_t0) / u->ci_dt + 0.5);
  if (k >= 0 && k < (double)u->ci_n && fabs(u->ci_t0 + k * u->ci_dt - t) <= 1e-9 * u->ci_dt)
    return u->ci[(size_t)k];
  if (fabs(t - u->ci_tend) <= 1e-9 * u->ci_dt) return u->ci_end;
  return NAN;
}

double ss_run_mean(const ss_run *run, const ss_series_info *si, double ta, double tb) {
  if (!run || !si || run->n == 0) return NAN;
  size_t ka = ss_run_index(run, ta), kb = ss_run_index(run, tb);
  if (kb < ka) { size_t k = ka; ka = kb; kb = k; }
  if (kb == ka) return ss_series_value(run, si, ka); /* the limit of a short window */
  double span = run->t[kb] - run->t[ka];
  const ss_turns *all = ss_run_turns(run), *u = all ? &all[si - ss_series_at(0)] : NULL;
  double ia = integral_at(u, run->t[ka]), ib = integral_at(u, run->t[kb]);
  if (isfinite(ia) && isfinite(ib)) return (ib - ia) / span;
  double sum = 0; /* no record: the trapezoidal rule on the output points */
  for (size_t k = ka; k < kb; k++)
    sum += 0.5 * (run->t[k + 1] - run->t[k]) *
           (ss_series_value(run, si, k) + ss_series_value(run, si, k + 1));
  return sum / span;
}

int ss_run_linear_reversals(const ss_run *run, const ss_lin_series *ls, double ta, double tb,
                            double **t, double **v, size_t *n, ss_error *err) {
  *t = *v = NULL;
  *n = 0;
  if (!run || !run->sys || !ls || ls->n < 0 || ls->n > SS_LIN_TERMS)
    return ss_error_set(err, SS_EINVAL, "reversals: not a description's run or no series");
  size_t stride = ss_run_stride(run);
  for (int j = 0; j < ls->n; j++)
    if (ls->idx[j] < 0 || (size_t)ls->idx[j] >= stride)
      return ss_error_set(err, SS_EINVAL, "reversals: state index %d outside the run's %zu",
                          ls->idx[j], stride);
  size_t ka, kb, cap = 0;
  if (!window(run, ta, tb, &ka, &kb)) return SS_OK;
  ssi_lin lr = {.ls = ls};
  int rc = ssi_run_again_lin(run, &lr, err);
  int bad = 0;
  if (!rc) {
    double t0 = run->t[ka], t1 = run->t[kb];
    bad = ssi_push_reversal(t, v, n, &cap, t0, ssi_lin_value(ls, run->y + ka * stride));
    size_t j = 0;
    while (j < lr.n && lr.t[j] <= t0) j++;
    for (; j < lr.n && lr.t[j] < t1 && !bad; j++)
      bad = ssi_push_reversal(t, v, n, &cap, lr.t[j], lr.v[j]);
    if (!bad && kb > ka)
      bad = ssi_push_reversal(t, v, n, &cap, t1, ssi_lin_value(ls, run->y + kb * stride));
    if (bad) rc = ss_error_set(err, SS_ENOMEM, "out of memory for the turning points");
  }
  free(lr.t), free(lr.v);
  if (rc) {
    free(*t), free(*v);
    *t = *v = NULL;
    *n = 0;
  }
  return rc;
}
