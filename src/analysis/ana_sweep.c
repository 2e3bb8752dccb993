/* Parameter sweeps and stability maps: every grid point independent, run on
 * a pool of threads (ssi_parallel_for) that take the next index from a shared
 * counter and write into their own slot, so results do not depend on the
 * thread count. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <pthread.h>

#include "ana_internal.h"

void ss_sweep_spec_default(ss_sweep_spec *s) {
  memset(s, 0, sizeof *s);
  ss_params_default(&s->base);
  s->n1 = s->n2 = 1;
  s->track = SS_TRACK_LARGEST_SLIP;
  ss_analysis_opts_default(&s->eq_opts);
  s->t_end = 10;
  s->t_settle = 5;
  s->nseries = 2;
  s->series[0] = ss_series_find("w1");
  s->series[1] = ss_series_find("Mshaft");
  ss_cycle_opts_default(&s->cycle_opts);
  s->peaks_returns = 64;
  s->shard_k = 0;
  s->shard_n = 1;
}

/* ---- A description's parameters and series as table entries ---------------------
 * Interned in static storage, append-only under a lock: the pointers the
 * sweep's spec, its kept copies and its files' readers hold stay valid for
 * the program's life, and the same name gives the same pointer (the spec
 * compares p1 and p2 so). */
#define DRV_INTERN_MAX 256
static pthread_mutex_t intern_mu = PTHREAD_MUTEX_INITIALIZER;
typedef struct intern_key { char name[80], unit[24]; } intern_key;
static struct drv_param { intern_key k; ss_param_info pi; } drv_params[DRV_INTERN_MAX];
static struct drv_series { intern_key k; ss_series_info si; } drv_series[DRV_INTERN_MAX];
static int n_drv_params, n_drv_series;

/* The entry of name and unit among the *n of table (entries of stride
 * bytes, each starting with its key), added if new and then made by
 * init(entry) under the lock; NULL when the name or the unit is too long
 * or the table full. */
static void *intern(void *table, size_t stride, int *n, const char *name, const char *unit,
                    void (*init)(void *entry)) {
  if (strlen(name) >= sizeof ((intern_key *)0)->name ||
      strlen(unit) >= sizeof ((intern_key *)0)->unit)
    return NULL;
  void *r = NULL;
  pthread_mutex_lock(&intern_mu);
  for (int i = 0; i < *n && !r; i++) {
    intern_key *k = (intern_key *)((char *)table + (size_t)i * stride);
    if (strcmp(k->name, name) == 0 && strcmp(k->unit, unit) == 0) r = k;
  }
  if (!r && *n < DRV_INTERN_MAX) {
    intern_key *k = (intern_key *)((char *)table + (size_t)(*n)++ * stride);
    snprintf(k->name, sizeof k->name, "%s", name);
    snprintf(k->unit, sizeof k->unit, "%s", unit);
    init(k);
    r = k;
  }
  pthread_mutex_unlock(&intern_mu);
  return r;
}

static void param_init(void *entry) {
  intern_key *k = entry;
  ss_param_info *pi = &((struct drv_param *)entry)->pi;
  memset(pi, 0, sizeof *pi);
  pi->name = pi->symbol = k->name;
  pi->unit = k->unit;
  pi->group = "drive";
  pi->def = NAN;
  pi->min = -INFINITY, pi->max = INFINITY;
  pi->desc = "a parameter of the drive description";
}

static void series_init(void *entry) {
  intern_key *k = entry;
  ss_series_info *si = &((struct drv_series *)entry)->si;
  memset(si, 0, sizeof *si);
  si->name = si->label = k->name;
  si->unit = k->unit;
  si->desc = "a series of the drive description";
}

const ss_param_info *ss_sweep_drive_param(const char *name, const char *unit) {
  struct drv_param *e = intern(drv_params, sizeof drv_params[0], &n_drv_params, name,
                               unit ? unit : "", param_init);
  return e ? &e->pi : NULL;
}

const ss_series_info *ss_sweep_drive_series(const char *name, const char *unit) {
  struct drv_series *e = intern(drv_series, sizeof drv_series[0], &n_drv_series, name,
                                unit ? unit : ss_sweep_drive_series_unit(name), series_init);
  return e ? &e->si : NULL;
}

static int ends_with(const char *s, const char *tail) {
  size_t a = strlen(s), b = strlen(tail);
  return a > b && strcmp(s + a - b, tail) == 0;
}

const char *ss_sweep_drive_series_unit(const char *name) {
  if (strcmp(name, "t") == 0) return "s";
  if (strncmp(name, "w.", 2) == 0) return "rad/s";
  if (ends_with(name, ".twist")) return "rad";
  if (ends_with(name, ".M") || ends_with(name, ".Mt")) return "Nm";
  if (ends_with(name, ".s")) return "m/s";
  if (ends_with(name, ".tau") || ends_with(name, ".mode")) return "";
  if (!strcmp(name, "Wm") || !strcmp(name, "Wf") || !strcmp(name, "Dslip") ||
      !strcmp(name, "Ekin") || !strcmp(name, "Epot"))
    return "J";
  return "";
}

double ss_sweep_grid_value(double from, double to, int n, int i) {
  if (n <= 1) return from;
  if (i == n - 1) return to;
  return from + (to - from) * (double)i / (double)(n - 1);
}

void ss_sweep_grid_point(const ss_sweep_spec *sp, size_t gi, int *i1, int *i2, double *x1,
                         double *x2) {
  *i1 = (int)(gi % (size_t)sp->n1);
  *i2 = (int)(gi / (size_t)sp->n1);
  *x1 = ss_sweep_grid_value(sp->from1, sp->to1, sp->n1, *i1);
  *x2 = sp->p2 ? ss_sweep_grid_value(sp->from2, sp->to2, sp->n2, *i2) : 0;
}

void ss_sweep_fill_pending(const ss_sweep_spec *sp, ss_sweep_result *r) {
  for (size_t i = 0; i < r->count; i++) {
    ss_sweep_point *pt = &r->pts[i];
    if (pt->done) continue;
    pt->index = r->first + i;
    ss_sweep_grid_point(sp, pt->index, &pt->i1, &pt->i2, &pt->x1, &pt->x2);
    pt->tracked = -1;
    pt->sigma = pt->sigma_freq = pt->period = NAN;
  }
}

/* A description's sweep: every corner of the grid a valid drive whose
 * equations build (and, with the transient, whose run can start). */
static int check_drive_corners(const ss_sweep_spec *s, ss_error *err) {
  if (s->transient && !s->drive_series && s->nseries)
    return ss_error_set(err, SS_EINVAL, "sweep: a description's series need drive_series");
  ss_drive *d = malloc(sizeof *d);
  ss_system *sys = malloc(sizeof *sys);
  int rc = d && sys ? SS_OK : ss_error_set(err, SS_ENOMEM, "out of memory");
  double c1[2] = {s->from1, s->to1}, c2[2] = {s->from2, s->to2};
  for (int i = 0; i < 2 && rc == SS_OK; i++)
    for (int j = 0; j < (s->p2 ? 2 : 1) && rc == SS_OK; j++) {
      *d = *s->drive;
      rc = ss_drive_set(d, s->p1->name, c1[i], err);
      if (!rc && s->p2) rc = ss_drive_set(d, s->p2->name, c2[j], err);
      if (!rc) rc = ss_system_build(d, (int)s->base.friction, s->base.eps, sys, err);
      if (!rc && s->transient) {
        static const volatile sig_atomic_t raised = 1;
        ss_run *run = NULL;
        ss_error e2 = {0, ""};
        rc = ss_sys_simulate(sys, &s->base, NULL, s->t_end, &raised, NULL, NULL, &run, &e2);
        ss_run_free(run);
        if (rc == SS_EINTR) rc = SS_OK;
        else if (rc) ss_error_set(err, rc, "the transient of %g s cannot run at %s = %g: %s",
                                  s->t_end, s->p1->name, c1[i], e2.msg);
      }
    }
  free(d);
  free(sys);
  return rc;
}

static int check_spec(const ss_sweep_spec *s, ss_error *err) {
  if (!s->p1) return ss_error_set(err, SS_EINVAL, "sweep: no parameter to sweep");
  if (s->n1 < 1 || (s->p2 && s->n2 < 1))
    return ss_error_set(err, SS_EINVAL, "sweep: %d x %d points, need at least 1 each", s->n1,
                        s->p2 ? s->n2 : 1);
  if ((double)s->n1 * (s->p2 ? s->n2 : 1) > 1e8)
    return ss_error_set(err, SS_ELIMIT, "sweep: %d x %d points, at most 1e8", s->n1, s->n2);
  if (!isfinite(s->from1) || !isfinite(s->to1) || (s->p2 && (!isfinite(s->from2) || !isfinite(s->to2))))
    return ss_error_set(err, SS_EINVAL, "sweep: the ranges must be finite");
  if (s->p2 == s->p1) return ss_error_set(err, SS_EINVAL, "sweep: %s given twice", s->p1->name);
  if (s->shard_n < 1 || s->shard_k < 0 || s->shard_k >= s->shard_n)
    return ss_error_set(err, SS_EINVAL, "sweep: shard %d/%d, need 0 <= K < N", s->shard_k,
                        s->shard_n);
  if (s->threads < 0) return ss_error_set(err, SS_EINVAL, "sweep: %d threads", s->threads);
  if (s->transient) {
    if (!(s->t_end > 0) || !(s->t_settle >= 0) || !(s->t_settle < s->t_end))
      return ss_error_set(err, SS_EINVAL,
                          "sweep: transient t_end = %g s, t_settle = %g s: need 0 <= t_settle < "
                          "t_end",
                          s->t_end, s->t_settle);
    if (s->nseries < 0 || s->nseries > SS_SWEEP_MAX_SERIES)
      return ss_error_set(err, SS_EINVAL, "sweep: %d series, accepted 0 .. %d", s->nseries,
                          SS_SWEEP_MAX_SERIES);
    for (int i = 0; i < s->nseries; i++)
      if (!s->series[i]) return ss_error_set(err, SS_EINVAL, "sweep: series %d is not set", i);
  }
  if (s->peaks && !s->transient)
    return ss_error_set(err, SS_EINVAL, "sweep: the peaks of %s need the transient",
                        s->peaks->name);
  if (s->peaks && (s->peaks_returns < 1 || s->peaks_returns > SS_SWEEP_MAX_PEAKS))
    return ss_error_set(err, SS_EINVAL, "sweep: %d returns, accepted 1 .. %d", s->peaks_returns,
                        SS_SWEEP_MAX_PEAKS);
  /* every grid value must be valid: check the corners; and the transient
   * must be able to start there (the simulator's own up-front checks: the
   * parameters together, the output points against maxpoints), found by
   * starting it with the stop flag already raised */
  if (s->drive) return check_drive_corners(s, err);
  ss_params q = s->base;
  double c1[2] = {s->from1, s->to1}, c2[2] = {s->from2, s->to2};
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < (s->p2 ? 2 : 1); j++) {
      int rc = ss_param_set(&q, s->p1, c1[i], err);
      if (rc) return rc;
      if (s->p2 && (rc = ss_param_set(&q, s->p2, c2[j], err))) return rc;
      if (!s->transient) continue;
      static const volatile sig_atomic_t raised = 1;
      ss_run *run = NULL;
      ss_error e2 = {0, ""};
      rc = ss_simulate(&q, s->t_end, &raised, &run, &e2);
      ss_run_free(run);
      if (rc != SS_OK && rc != SS_EINTR) {
        char at[160];
        if (s->p2)
          snprintf(at, sizeof at, "%s = %g, %s = %g", s->p1->name, c1[i], s->p2->name, c2[j]);
        else
          snprintf(at, sizeof at, "%s = %g", s->p1->name, c1[i]);
        return ss_error_set(err, rc, "the transient of %g s cannot run at %s: %s",
                            s->t_end, at, e2.msg);
      }
    }
  return SS_OK;
}

/* The point's message: prefix and text whole in msg when they fit, else a
 * shortened msg (ending in "...") and the whole text in msg_full (heap). */
static void set_msg(ss_sweep_point *pt, const char *prefix, const char *text) {
  int n = snprintf(pt->msg, sizeof pt->msg, "%s%s", prefix, text);
  if (n < (int)sizeof pt->msg) return;
  memcpy(pt->msg + sizeof pt->msg - 4, "...", 4);
  size_t len = strlen(prefix) + strlen(text) + 1;
  pt->msg_full = malloc(len);
  if (pt->msg_full) snprintf(pt->msg_full, len, "%s%s", prefix, text);
}

/* The reversals of si over the whole of run appended to (*v, *n, *cap),
 * without the run's first point when v already holds the previous run's
 * last (the same state).  0, or -1 when out of memory. */
static int append_reversals(const ss_run *run, const ss_series_info *si, double **v, size_t *n,
                            size_t *cap) {
  double *rt = NULL, *rv = NULL;
  size_t m = 0;
  ss_error e;
  if (run->n == 0) return 0;
  if (ss_run_reversals(run, si, run->t[0], run->t[run->n - 1], &rt, &rv, &m, &e)) return -1;
  size_t k0 = *n > 0 && m > 0 ? 1 : 0;
  if (*n + m > *cap) {
    size_t c = 2 * (*n + m) + 16;
    double *nv = realloc(*v, sizeof *nv * c);
    if (!nv) {
      free(rt), free(rv);
      return -1;
    }
    *v = nv, *cap = c;
  }
  for (size_t k = k0; k < m; k++) (*v)[(*n)++] = rv[k];
  free(rt), free(rv);
  return 0;
}

/* The maxima among the reversals v[0..n-1] (its interior points above the
 * one before and not below the one after: a plateau at a maximum counts
 * once), at most max of them into out (may be NULL: only counted). */
static int maxima_of(const double *v, size_t n, double *out, int max) {
  int k = 0;
  for (size_t i = 1; i + 1 < n && k < max; i++)
    if (v[i] > v[i - 1] && v[i] >= v[i + 1]) {
      if (out) out[k] = v[i];
      k++;
    }
  return k;
}

/* The orbit diagram's maxima of one point: the run continues the transient
 * `run` in pieces of t_end until peaks_returns maxima of sp->peaks or
 * SS_SWEEP_PEAKS_SPAN pieces.  SS_OK, SS_EINTR (stopped: not done) or the
 * simulator's status (the maxima found until then kept). */
static int point_peaks(const ss_sweep_spec *sp, const ss_params *q, const ss_run *run,
                       ss_sweep_point *pt, ss_error *err) {
  double *v = NULL;
  size_t n = 0, cap = 0;
  int rc = SS_OK, K = sp->peaks_returns;
  ss_run *prev = NULL;
  const ss_sim_state *from = &run->end;
  for (int piece = 0; piece < SS_SWEEP_PEAKS_SPAN && maxima_of(v, n, NULL, K) < K; piece++) {
    ss_run *nx = NULL;
    rc = ss_simulate_recorded(q, from, sp->t_end, sp->stop, NULL, NULL, &nx, err);
    if (rc == SS_OK && append_reversals(nx, sp->peaks, &v, &n, &cap))
      rc = ss_error_set(err, SS_ENOMEM, "out of memory for the peaks");
    ss_run_free(prev);
    prev = nx;
    if (rc) break;
    from = &nx->end;
  }
  ss_run_free(prev);
  if (rc != SS_EINTR) {
    int k = maxima_of(v, n, NULL, K);
    pt->peaks = k ? malloc(sizeof *pt->peaks * (size_t)k) : NULL;
    if (k && !pt->peaks) rc = ss_error_set(err, SS_ENOMEM, "out of memory for %d peaks", k), k = 0;
    pt->npeaks = maxima_of(v, n, pt->peaks, k);
  }
  free(v);
  return rc;
}

static void set_msg(ss_sweep_point *pt, const char *prefix, const char *text);

/* A point of a description's sweep (ss_sweep_spec.drive). */
static void compute_drive_point(const ss_sweep_spec *sp, ss_sweep_point *pt) {
  ss_drive *d = malloc(sizeof *d);
  ss_system *sys = malloc(sizeof *sys);
  ss_sys_steadies *st = malloc(sizeof *st);
  ss_error err = {0, ""};
  int rc = d && sys && st ? SS_OK : ss_error_set(&err, SS_ENOMEM, "out of memory");
  if (rc == SS_OK) {
    *d = *sp->drive;
    rc = ss_drive_set(d, sp->p1->name, pt->x1, &err);
    if (!rc && sp->p2) rc = ss_drive_set(d, sp->p2->name, pt->x2, &err);
    if (!rc) rc = ss_system_build(d, (int)sp->base.friction, sp->base.eps, sys, &err);
  }
  if (rc) {
    pt->eq_status = rc;
    set_msg(pt, "", err.msg);
    pt->done = 1;
    goto done;
  }
  pt->eq_status = ss_system_steady_all(sys, st, &err);
  if (pt->eq_status) set_msg(pt, "equilibria: ", err.msg);
  if (pt->eq_status == SS_OK) {
    int n = st->n < SS_EQ_MAX ? st->n : SS_EQ_MAX, best = -1;
    double best_a = -1;
    pt->n_eq = n;
    for (int i = 0; i < n; i++) {
      const ss_sys_steady *q = &st->st[i];
      int kind = q->nstuck ? SS_EQ_STUCK : q->sigma < 0 ? SS_EQ_BACKWARD : SS_EQ_FORWARD;
      double f = q->neig ? fabs(q->eig[0][1]) / (2 * M_PI) : NAN;
      /* the branch of the law the state's first sliding contact is on */
      int branch = SS_BRANCH_NONE;
      for (int c = 0; c < sys->nc && !q->nstuck; c++) {
        if (isnan(q->slip[c])) continue;
        const ss_params *cp = &sys->contact[c].p;
        double as = fabs(q->slip[c]), d1 = 0;
        ss_tau_pos(cp, as, &d1, NULL);
        branch = as < ss_law_flat(cp) ? SS_BRANCH_FLAT
                 : d1 > 0             ? SS_BRANCH_ASCENDING
                                      : SS_BRANCH_DESCENDING;
        break;
      }
      pt->eq[i] = (ss_sweep_eq){kind, branch, q->stable,
                                q->sigma, q->neig ? q->max_re : NAN, f};
      double a = fabs(q->sigma) + (q->other >= 0 ? fabs(q->sigma_other) : 0);
      int pick = sp->track == SS_TRACK_LARGEST_SLIP
                     ? !q->nstuck && a > best_a
                     : sp->track == SS_TRACK_LEAST_STABLE
                           ? best < 0 || pt->eq[i].max_re > pt->eq[best].max_re
                           : best < 0 || pt->eq[i].max_re < pt->eq[best].max_re;
      if (pick && q->neig) best = i, best_a = a;
    }
    pt->tracked = best;
    if (best >= 0) pt->sigma = pt->eq[best].max_re, pt->sigma_freq = pt->eq[best].freq;
  }
  if (sp->transient) {
    ss_run *run = NULL;
    for (int j = 0; j < sp->nseries; j++) pt->smin[j] = pt->smax[j] = NAN;
    pt->stick_frac[0] = pt->stick_frac[1] = NAN;
    pt->sim_status = ss_sys_simulate(sys, &sp->base, NULL, sp->t_end, sp->stop, NULL, NULL, &run,
                                     &err);
    if (pt->sim_status && !pt->msg[0] && pt->sim_status != SS_EINTR)
      set_msg(pt, "transient: ", err.msg);
    if (pt->sim_status == SS_EINTR) {
      ss_run_free(run);
      goto done; /* not done */
    }
    if (run && run->n > 0) {
      size_t nc = ss_run_contacts(run), cnt = 0, stuck[2] = {0, 0};
      for (size_t k = 0; k < run->n; k++) {
        if (run->t[k] < sp->t_settle) continue;
        cnt++;
        for (int j = 0; j < sp->nseries; j++) {
          double x = sp->drive_series(sp->drive_ctx, j, run, k);
          if (isnan(pt->smin[j]) || x < pt->smin[j]) pt->smin[j] = x;
          if (isnan(pt->smax[j]) || x > pt->smax[j]) pt->smax[j] = x;
        }
        for (size_t c = 0; c < 2 && c < nc; c++) stuck[c] += run->mode[k * nc + c] == SS_STUCK;
      }
      for (size_t c = 0; c < 2 && c < nc; c++)
        if (cnt) pt->stick_frac[c] = (double)stuck[c] / (double)cnt;
      /* a stick-slip cycle's period: the time between the first contact's
       * stick entries after t_settle (at least three of them), converged
       * when every interval is within 1e-3 of their mean */
      double t0 = NAN, tl = NAN;
      int ne = 0;
      for (size_t k = 0; k < run->nev; k++) {
        const ss_event *ev = &run->ev[k];
        if (ev->kind != SS_EV_STICK || ev->wheel != 0 || ev->t < sp->t_settle) continue;
        if (ne == 0) t0 = ev->t;
        tl = ev->t;
        ne++;
      }
      if (ne >= 3) {
        double mean = (tl - t0) / (ne - 1), prev = NAN, dev = 0;
        for (size_t k = 0; k < run->nev; k++) {
          const ss_event *ev = &run->ev[k];
          if (ev->kind != SS_EV_STICK || ev->wheel != 0 || ev->t < sp->t_settle) continue;
          if (!isnan(prev)) dev = fmax(dev, fabs(ev->t - prev - mean));
          prev = ev->t;
        }
        pt->cycle_found = 1;
        pt->cycle_converged = dev <= 1e-3 * mean;
        pt->period = mean;
      }
    }
    if (sp->peaks && run && pt->sim_status == SS_OK) {
      int prc = ss_sys_run_peaks(sys, &sp->base, &run->sys_end, &sp->peaks_qty, sp->t_end,
                                 SS_SWEEP_PEAKS_SPAN, sp->peaks_returns, sp->stop, &pt->peaks,
                                 &pt->npeaks, &err);
      if (prc == SS_EINTR) {
        ss_run_free(run);
        goto done; /* not done */
      }
      if (prc && !pt->msg[0]) set_msg(pt, "peaks: ", err.msg);
    }
    ss_run_free(run);
  }
  pt->done = 1;
done:
  free(d);
  free(sys);
  free(st);
}

static void compute_point(const ss_sweep_spec *sp, size_t gi, ss_sweep_point *pt) {
  memset(pt, 0, sizeof *pt);
  int n2 = sp->p2 ? sp->n2 : 1;
  (void)n2;
  pt->index = gi;
  pt->i1 = (int)(gi % (size_t)sp->n1);
  pt->i2 = (int)(gi / (size_t)sp->n1);
  pt->x1 = ss_sweep_grid_value(sp->from1, sp->to1, sp->n1, pt->i1);
  pt->x2 = sp->p2 ? ss_sweep_grid_value(sp->from2, sp->to2, sp->n2, pt->i2) : 0;
  pt->tracked = -1;
  pt->sigma = pt->sigma_freq = pt->period = NAN;
  if (sp->drive) {
    compute_drive_point(sp, pt);
    return;
  }
  ss_params q = sp->base;
  ss_error err;
  int rc = ss_param_set(&q, sp->p1, pt->x1, &err);
  if (!rc && sp->p2) rc = ss_param_set(&q, sp->p2, pt->x2, &err);
  if (rc) {
    pt->eq_status = rc;
    set_msg(pt, "", err.msg);
    pt->done = 1;
    return;
  }
  ss_equilibria e;
  pt->eq_status = ss_equilibria_find(&q, &sp->eq_opts, &e, &err);
  if (pt->eq_status) set_msg(pt, "equilibria: ", err.msg);
  if (pt->eq_status == SS_OK) {
    pt->n_eq = e.n;
    for (int i = 0; i < e.n; i++) {
      const ss_equilibrium *q2 = &e.eq[i];
      pt->eq[i] = (ss_sweep_eq){q2->kind, q2->branch, q2->stable, q2->s, q2->max_re,
                                q2->eig[0].freq};
    }
    pt->tracked = ss_equilibria_track(&e, sp->track);
    if (pt->tracked >= 0) {
      pt->sigma = pt->eq[pt->tracked].max_re;
      pt->sigma_freq = pt->eq[pt->tracked].freq;
    }
  }
  if (sp->transient) {
    ss_run *run = NULL;
    pt->sim_status = ss_simulate_recorded(&q, NULL, sp->t_end, sp->stop, NULL, NULL, &run, &err);
    if (pt->sim_status && !pt->msg[0] && pt->sim_status != SS_EINTR) set_msg(pt, "transient: ", err.msg);
    for (int j = 0; j < sp->nseries; j++) pt->smin[j] = pt->smax[j] = NAN;
    pt->stick_frac[0] = pt->stick_frac[1] = NAN;
    if (pt->sim_status == SS_EINTR) {
      ss_run_free(run);
      return; /* not done */
    }
    if (run && run->n > 0) {
      /* the extremes on the dense output after t_settle, not the grid's */
      for (int j = 0; j < sp->nseries; j++) {
        double lo, hi;
        if (ss_run_extremes(run, sp->series[j], sp->t_settle, run->t[run->n - 1], &lo, &hi))
          pt->smin[j] = lo, pt->smax[j] = hi;
      }
      double span = run->t_reached - sp->t_settle;
      if (span > 0)
        for (int w = 0; w < 2; w++)
          pt->stick_frac[w] = ssi_stuck_time(run, w, sp->t_settle, run->t_reached) / span;
      ss_cycle_opts co = sp->cycle_opts;
      co.t_settle = sp->t_settle;
      if (run->n >= 3) { /* ss_cycle_free only after ss_cycle_analyse has set cyc up */
        ss_cycle cyc;
        if (ss_cycle_analyse(run, &co, &cyc, &err) == SS_OK) {
          pt->cycle_found = cyc.found;
          pt->cycle_converged = cyc.converged;
          pt->period = cyc.period;
        }
        ss_cycle_free(&cyc);
      }
    }
    if (sp->peaks && run && pt->sim_status == SS_OK) {
      int prc = point_peaks(sp, &q, run, pt, &err);
      if (prc == SS_EINTR) {
        ss_run_free(run);
        return; /* not done */
      }
      if (prc && !pt->msg[0]) set_msg(pt, "peaks: ", err.msg);
    }
    ss_run_free(run);
  }
  pt->done = 1;
}

typedef struct sweep_job {
  const ss_sweep_spec *sp;
  ss_sweep_result *r;
} sweep_job;

static int sweep_task(void *ctx, size_t i) {
  sweep_job *J = ctx;
  if (J->sp->only && !J->sp->only[i]) return 0; /* left as a stop leaves it */
  compute_point(J->sp, J->r->first + i, &J->r->pts[i]);
  return J->r->pts[i].done;
}

void ss_sweep_result_free(ss_sweep_result *r) {
  if (!r) return;
  for (size_t i = 0; r->pts && i < r->count; i++) free(r->pts[i].msg_full), free(r->pts[i].peaks);
  free(r->pts);
  r->pts = NULL;
  r->count = r->done = 0;
}

int ss_sweep_point_failed(const ss_sweep_spec *sp, const ss_sweep_point *pt) {
  return pt->eq_status != SS_OK || (sp->transient && pt->sim_status != SS_OK);
}

void ss_sweep_shard_range(size_t total, int k, int n, size_t *first, size_t *count) {
  *first = total * (size_t)k / (size_t)n;
  *count = total * (size_t)(k + 1) / (size_t)n - *first;
}

int ss_sweep_run(const ss_sweep_spec *sp, ss_sweep_result *out, ss_error *err) {
  memset(out, 0, sizeof *out);
  int rc = check_spec(sp, err);
  if (!rc) rc = ss_params_need_plain(&sp->base, "sweeps and maps", err);
  if (rc) return rc;
  out->n1 = sp->n1;
  out->n2 = sp->p2 ? sp->n2 : 1;
  out->total = (size_t)out->n1 * (size_t)out->n2;
  ss_sweep_shard_range(out->total, sp->shard_k, sp->shard_n, &out->first, &out->count);
  out->pts = calloc(out->count ? out->count : 1, sizeof *out->pts);
  if (!out->pts) return ss_error_set(err, SS_ENOMEM, "sweep: out of memory for %zu points", out->count);
  sweep_job job = {sp, out};
  ssi_pool_spec ps = {.n = out->count, .threads = sp->threads, .task = sweep_task, .ctx = &job,
                      .progress = sp->progress, .user = sp->user, .stop = sp->stop};
  out->done = ssi_parallel_for(&ps);
  return ssi_pool_finish(sp->only, out->count, out->done, &out->partial, "sweep", err);
}

/* ---- stability boundaries and folds ------------------------------------------
 * Along the swept parameter sigma (max_re of the tracked state) changes sign
 * for two different reasons.  Where the set of states stays the same, the
 * tracked state's eigenvalue crosses zero continuously: a stability boundary.
 * Where the number of states changes, states appear or vanish in pairs (a
 * fold, or saddle-node, of equilibria; or the stuck state appears), and the
 * tracked state may switch to another one with a quite different sigma: that
 * is no loss of stability of any state.  Each grid interval is therefore
 * split at the folds (bisection on the number of states), and sigma is
 * bisected only inside pieces where the number stays the same. */

typedef struct probe {
  int n, tracked;
  double sigma, freq;
  ss_sweep_eq eq[SS_EQ_MAX];
} probe;

typedef struct scan {
  ss_params q;
  const ss_param_info *param;
  int track;
  const ss_analysis_opts *opt;
  double tol;
  ss_boundary *b;
  int maxb, nb;
  ss_fold *f;
  int maxf, nf;
  int all; /* 1: the crossings of every state; 0: of the tracked state's sigma */
  double x2;
  int i2;
  ss_error *err;
} scan;

static int probe_at(scan *S, double x, probe *pr) {
  int rc = ss_param_set(&S->q, S->param, x, S->err);
  if (rc) return rc;
  ss_equilibria e;
  if ((rc = ss_equilibria_find(&S->q, S->opt, &e, S->err))) return rc;
  memset(pr, 0, sizeof *pr);
  pr->n = e.n;
  for (int i = 0; i < e.n; i++)
    pr->eq[i] = (ss_sweep_eq){e.eq[i].kind, e.eq[i].branch, e.eq[i].stable, e.eq[i].s,
                              e.eq[i].max_re, e.eq[i].eig[0].freq};
  pr->tracked = ss_equilibria_track(&e, S->track);
  pr->sigma = pr->tracked >= 0 ? e.eq[pr->tracked].max_re : NAN;
  pr->freq = pr->tracked >= 0 ? e.eq[pr->tracked].eig[0].freq : NAN;
  return SS_OK;
}

static probe probe_of_point(const ss_sweep_point *pt) {
  probe pr;
  memset(&pr, 0, sizeof pr);
  pr.n = pt->n_eq;
  memcpy(pr.eq, pt->eq, sizeof pr.eq);
  pr.tracked = pt->tracked;
  pr.sigma = pt->sigma;
  pr.freq = pt->sigma_freq;
  return pr;
}

/* Cost of matching the states of a (in slip order) to those of b with the
 * states of a marked in skip left out. */
static double match_cost(const probe *a, const int *skip, const probe *b) {
  double c = 0;
  int j = 0;
  for (int i = 0; i < a->n; i++) {
    if (skip[i]) continue;
    if (j >= b->n) return INFINITY;
    c += fabs(a->eq[i].s - b->eq[j].s) + (a->eq[i].kind != b->eq[j].kind ? 1e9 : 0);
    j++;
  }
  return j == b->n ? c : INFINITY;
}

static int add_fold(scan *S, double l, const probe *pl, double h, const probe *ph, int it) {
  if (S->nf >= S->maxf) {
    S->nf++; /* counted; reported as SS_ELIMIT at the end */
    return SS_OK;
  }
  ss_fold *f = &S->f[S->nf++];
  memset(f, 0, sizeof *f);
  f->param = S->param;
  f->lo = l, f->hi = h, f->x = 0.5 * (l + h), f->tol = S->tol;
  f->n_lo = pl->n, f->n_hi = ph->n;
  f->appear = ph->n > pl->n;
  f->x2 = S->x2, f->i2 = S->i2;
  f->iterations = it;
  const probe *M = f->appear ? ph : pl, *K = f->appear ? pl : ph;
  int d = M->n - K->n, skip[SS_EQ_MAX] = {0}, best[2] = {-1, -1};
  double bc = INFINITY;
  if (d == 1 || d == 2)
    for (int i = 0; i < M->n; i++)
      for (int j = d == 2 ? i + 1 : i; j < (d == 2 ? M->n : i + 1); j++) {
        skip[i] = skip[j] = 1;
        double c = match_cost(M, skip, K);
        skip[i] = skip[j] = 0;
        if (c < bc) bc = c, best[0] = i, best[1] = j;
      }
  if (best[0] >= 0) {
    f->npair = d;
    f->pair[0] = M->eq[best[0]];
    if (d == 2) f->pair[1] = M->eq[best[1]];
  }
  return SS_OK;
}

/* The quantity whose sign is stability: the tracked state's sigma
 * (which = -1) or the largest real part of state `which`. */
static double crit(const probe *p, int which) {
  return which < 0 ? p->sigma : p->eq[which].max_re;
}

static int add_boundary(scan *S, int which, double l, const probe *pl, double h, const probe *ph,
                        int it) {
  if (S->nb >= S->maxb) {
    S->nb++;
    return SS_OK;
  }
  ss_boundary *b = &S->b[S->nb++];
  memset(b, 0, sizeof *b);
  b->param = S->param;
  b->tol = S->tol;
  b->iterations = it;
  b->lo = l, b->hi = h, b->x = 0.5 * (l + h);
  b->sigma_lo = crit(pl, which), b->sigma_hi = crit(ph, which);
  b->destabilising = b->sigma_hi >= 0;
  int i = which >= 0 ? which : pl->tracked;
  const probe *un = b->destabilising ? ph : pl; /* the side where it is unstable */
  b->freq = which >= 0 ? un->eq[which].freq : un->freq;
  b->x2 = S->x2, b->i2 = S->i2;
  b->state_index = i;
  if (i >= 0) b->state = pl->eq[i];
  b->tracked = which < 0 || (pl->tracked == which && ph->tracked == which);
  /* another state that stays stable across the boundary */
  b->other_stable = -1;
  for (int j = 0; j < pl->n && pl->n == ph->n; j++)
    if (j != i && pl->eq[j].stable && ph->eq[j].stable) {
      b->other_stable = j;
      break;
    }
  return SS_OK;
}

static int scan_interval(scan *S, double lo, const probe *plo, double hi, const probe *phi,
                         int depth) {
  if (depth > 24) return SS_OK;
  int rc;
  probe pl = *plo, ph = *phi, pm;
  double l = lo, h = hi;
  int it = 0;
  if (plo->n != phi->n) {
    /* a fold: bisect on the number of states, n(l) = n(lo) != n(h) */
    while (h - l > S->tol && it < 200) {
      double mid = 0.5 * (l + h);
      if (mid <= l || mid >= h) break;
      it++;
      if ((rc = probe_at(S, mid, &pm))) return rc;
      if (pm.n == pl.n) l = mid, pl = pm;
      else h = mid, ph = pm;
    }
    probe keep_l = pl, keep_h = ph;
    if ((rc = scan_interval(S, lo, plo, l, &keep_l, depth + 1))) return rc;
    if ((rc = add_fold(S, l, &keep_l, h, &keep_h, it))) return rc;
    return scan_interval(S, h, &keep_h, hi, phi, depth + 1);
  }
  /* the same number of states at both ends: each state (in slip order) is
   * followed by its index; a sign change of its largest real part is a
   * continuous crossing unless the number of states changes inside */
  int nb0 = S->nb;
  for (int which = S->all ? 0 : -1; which < (S->all ? plo->n : 0); which++) {
    double clo = crit(plo, which), chi = crit(phi, which);
    if (isnan(clo) || isnan(chi) || (clo < 0) == (chi < 0)) continue;
    pl = *plo, ph = *phi, l = lo, h = hi, it = 0;
    while (h - l > S->tol && it < 200) {
      double mid = 0.5 * (l + h);
      if (mid <= l || mid >= h) break;
      it++;
      if ((rc = probe_at(S, mid, &pm))) return rc;
      if (pm.n != pl.n) { /* states appear and vanish inside: split there, start again */
        S->nb = nb0;
        probe keep = pm, a = *plo, b = *phi;
        if ((rc = scan_interval(S, lo, &a, mid, &keep, depth + 1))) return rc;
        return scan_interval(S, mid, &keep, hi, &b, depth + 1);
      }
      if ((crit(&pm, which) < 0) == (crit(&pl, which) < 0)) l = mid, pl = pm;
      else h = mid, ph = pm;
    }
    if ((rc = add_boundary(S, which, l, &pl, h, &ph, it))) return rc;
  }
  return SS_OK;
}

static int scan_init(scan *S, const ss_params *base, const ss_param_info *param, double tol,
                     int track, const ss_analysis_opts *opt, ss_error *err) {
  memset(S, 0, sizeof *S);
  if (!param) return ss_error_set(err, SS_EINVAL, "stability boundary: no parameter");
  if (!(tol > 0)) return ss_error_set(err, SS_EINVAL, "stability boundary: tol %g, need > 0", tol);
  S->q = *base;
  S->param = param;
  S->track = track;
  S->opt = opt;
  S->tol = tol;
  S->err = err;
  return SS_OK;
}

int ss_stability_boundary(const ss_params *base, const ss_param_info *param, double lo, double hi,
                          double tol, int track, const ss_analysis_opts *opt, ss_boundary *out,
                          ss_error *err) {
  memset(out, 0, sizeof *out);
  scan S;
  int rc = scan_init(&S, base, param, tol, track, opt, err);
  if (rc) return rc;
  if (lo > hi) {
    double t = lo;
    lo = hi;
    hi = t;
  }
  probe plo, phi;
  if ((rc = probe_at(&S, lo, &plo)) || (rc = probe_at(&S, hi, &phi))) return rc;
  if (isnan(plo.sigma) || isnan(phi.sigma) || (plo.sigma < 0) == (phi.sigma < 0))
    return ss_error_set(err, SS_EINVAL,
                        "stability boundary: %s = %g .. %g does not bracket a sign change of the "
                        "largest real part (%g, %g 1/s)",
                        param->name, lo, hi, plo.sigma, phi.sigma);
  ss_boundary b[8];
  ss_fold f[8];
  S.b = b, S.maxb = 8, S.f = f, S.maxf = 8;
  if ((rc = scan_interval(&S, lo, &plo, hi, &phi, 0))) return rc;
  if (S.nb > 0) {
    *out = b[0];
    return SS_OK;
  }
  if (S.nf > 0)
    return ss_error_set(err, SS_ENOTFOUND,
                        "stability boundary: sigma changes sign between %s = %g and %g only "
                        "because the number of steady states changes (%d to %d at a fold, %s = "
                        "%.10g): no state changes stability there",
                        param->name, lo, hi, f[0].n_lo, f[0].n_hi, param->name, f[0].x);
  return ss_error_set(err, SS_ENOTFOUND,
                      "stability boundary: no continuous crossing of zero found in %s = %g .. %g",
                      param->name, lo, hi);
}

int ss_fold_before(const ss_fold *f, const ss_boundary *b) {
  return f->i2 < b->i2 || (f->i2 == b->i2 && f->x < b->x);
}

static int bound_cmp(const void *va, const void *vb) {
  const ss_boundary *a = va, *b = vb;
  if (a->i2 != b->i2) return a->i2 < b->i2 ? -1 : 1;
  if (a->x != b->x) return a->x < b->x ? -1 : 1;
  return a->state_index - b->state_index;
}

int ss_sweep_transitions(const ss_sweep_spec *sp, const ss_sweep_result *r, double tol,
                         ss_boundary *b, int maxb, int *nb, ss_fold *f, int maxf, int *nf,
                         ss_error *err) {
  *nb = 0;
  if (nf) *nf = 0;
  scan S;
  int rc = scan_init(&S, &sp->base, sp->p1, tol, sp->track, &sp->eq_opts, err);
  if (rc) return rc;
  S.b = b, S.maxb = maxb;
  S.all = 1;
  ss_fold scratch[1];
  S.f = f ? f : scratch, S.maxf = f ? maxf : 0;
  for (size_t i = 0; i + 1 < r->count; i++) {
    const ss_sweep_point *a = &r->pts[i], *c = &r->pts[i + 1];
    if (a->i2 != c->i2 || !a->done || !c->done || a->eq_status || c->eq_status) continue;
    int change = a->n_eq != c->n_eq;
    for (int k = 0; k < a->n_eq && !change; k++)
      change = (a->eq[k].max_re < 0) != (c->eq[k].max_re < 0);
    if (!change) continue;
    S.q = sp->base;
    if (sp->p2 && (rc = ss_param_set(&S.q, sp->p2, a->x2, err))) return rc;
    S.x2 = a->x2, S.i2 = a->i2;
    probe pa = probe_of_point(a), pc = probe_of_point(c);
    if ((rc = scan_interval(&S, a->x1, &pa, c->x1, &pc, 0))) return rc;
  }
  *nb = S.nb < maxb ? S.nb : maxb;
  if (nf) *nf = S.nf < maxf ? S.nf : maxf;
  qsort(b, (size_t)*nb, sizeof *b, bound_cmp); /* the states' crossings of one interval in order */
  if (S.nb > maxb) return ss_error_set(err, SS_ELIMIT, "more than %d stability boundaries", maxb);
  if (f && S.nf > maxf) return ss_error_set(err, SS_ELIMIT, "more than %d folds", maxf);
  return SS_OK;
}

