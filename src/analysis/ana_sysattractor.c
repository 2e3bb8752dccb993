/* Which attractor a start state of a drive description reaches
 * (ss_sys_attractor_find, stickslip/attractor.h): the paper's procedure of
 * ana_attractor.c on any system (transient, shooting from its end, a stable
 * cycle the motion is on, the nearest steady state of the description's
 * list, retries), and the start states of a description's basin. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ana_internal.h"
#include "stickslip/attractor.h"

/* The range of q over the run's output points from time ta on. */
static void grid_range(const ss_system *S, const ss_run *r, const ss_quantity *q, double ta,
                       double *lo, double *hi) {
  *lo = INFINITY, *hi = -INFINITY;
  size_t st = ss_run_stride(r), nc = ss_run_contacts(r);
  int mode[SS_SYS_NC_MAX] = {0};
  for (size_t k = 0; k < r->n; k++) {
    if (r->t[k] < ta) continue;
    for (size_t c = 0; c < nc && c < SS_SYS_NC_MAX; c++) mode[c] = r->mode[k * nc + c];
    double v = ss_quantity_value(S, q, r->y + k * st, mode);
    if (v < *lo) *lo = v;
    if (v > *hi) *hi = v;
  }
  if (*lo > *hi) *lo = *hi = NAN;
}

/* The quantities standing for w1 and Mshaft (qm NULL: none). */
typedef struct att_q {
  const ss_quantity *w, *m;
} att_q;

/* A steady state's kind and its values of the quantities (y, mode its
 * state), from its slip a->slip. */
static void take_steady(const ss_system *S, const ss_sys_steady *t, const double *y,
                        const int *mode, att_q q, ss_attractor *a) {
  a->eq_kind = t->nstuck ? SS_EQ_STUCK : a->slip < 0 ? SS_EQ_BACKWARD : SS_EQ_FORWARD;
  a->w1_min = a->w1_max = ss_quantity_value(S, q.w, y, mode);
  if (q.m) a->Mshaft_min = a->Mshaft_max = ss_quantity_value(S, q.m, y, mode);
}

/* The steady states nearest to where the motion settled: for each part of
 * the network not yet covered, the state of eq covering it whose contacts'
 * slips are nearest to end's (the largest difference).  Returns 0 when one
 * of them is unstable (the motion only passes slowly near it). */
static int match_parts(const ss_system *S, const ss_sys_steadies *eq, const ss_sys_state *end,
                       att_q q, ss_attractor *a) {
  double s_end[SS_SYS_NC_MAX];
  for (int c = 0; c < S->nc; c++) s_end[c] = ss_system_slip(S, c, end->y);
  a->slip = S->nc ? s_end[0] : NAN;
  if (eq->n == 0) return 1;
  int covered[SS_SYS_MAX] = {0}, stable = 1, first = -1;
  double y[SS_SYS_NY_MAX] = {0};
  int mode[SS_SYS_NC_MAX] = {0};
  for (int part = 0; part < S->nparts; part++) {
    if (covered[part]) continue;
    int best = -1;
    double bd = INFINITY;
    for (int i = 0; i < eq->n; i++) {
      const ss_sys_steady *t = &eq->st[i];
      if (t->part != part && t->other != part) continue;
      double d = 0;
      for (int c = 0; c < S->nc; c++)
        if (!isnan(t->slip[c])) d = fmax(d, fabs(t->slip[c] - s_end[c]));
      if (best < 0 || d < bd) best = i, bd = d;
    }
    if (best < 0) continue;
    const ss_sys_steady *t = &eq->st[best];
    covered[t->part] = 1;
    if (t->other >= 0) covered[t->other] = 1;
    if (best < 32) a->eq_set |= 1u << best;
    stable = stable && t->stable;
    if (first < 0) first = best;
    for (int j = 0; j < S->n; j++)
      if (S->part[j] == t->part || S->part[j] == t->other) y[j] = t->y[j], y[S->n + j] = t->y[S->n + j];
    for (int c = 0; c < S->nc; c++)
      if (!isnan(t->slip[c])) mode[c] = t->mode[c];
  }
  if (first < 0) return 1;
  const ss_sys_steady *t0 = &eq->st[first];
  for (int c = 0; c < S->nc; c++)
    if (!isnan(t0->slip[c])) {
      a->slip = t0->slip[c];
      break;
    }
  take_steady(S, t0, y, mode, q, a);
  return stable;
}

/* The steady state of eq nearest to where the motion settled by contact 1's
 * slip; returns 0 when it is unstable. */
static int match_slip1(const ss_system *S, const ss_sys_steadies *eq, const ss_sys_state *end,
                       att_q q, ss_attractor *a) {
  double s_end = ss_system_slip(S, 0, end->y);
  int best = -1;
  for (int i = 0; i < eq->n; i++)
    if (best < 0 || fabs(eq->st[i].slip[0] - s_end) < fabs(eq->st[best].slip[0] - s_end))
      best = i;
  a->slip = best >= 0 ? eq->st[best].slip[0] : s_end;
  if (best < 0) return 1;
  const ss_sys_steady *t = &eq->st[best];
  int mode[SS_SYS_NC_MAX];
  for (int c = 0; c < S->nc; c++) mode[c] = t->mode[c];
  take_steady(S, t, t->y, mode, q, a);
  return t->stable;
}

/* The reduced coordinates of a state (every link's twist, every rate). */
static int reduced(const ss_system *S, const double *y, double *r) {
  int m = 0;
  for (int l = 0; l < S->nl; l++) {
    const struct ss_sys_link *L = &S->link[l];
    r[m++] = L->ga * y[L->a] - (L->b >= 0 ? L->gb * y[L->b] : 0);
  }
  for (int j = 0; j < S->n; j++) r[m++] = y[S->n + j];
  return m;
}

/* How many times the cycle orb of k returns repeats a shorter one (as
 * ana_attractor.c's repeats: the largest n dividing k whose k/n returns come
 * back to the section state, every reduced coordinate within 1e-4 of its
 * scale: a twist's the largest twist, a rate's the range of w, orb's
 * series). */
static int repeats(const ss_system *S, const ss_params *p, const ss_orbit *orb,
                   const ss_orbit_series *w, const volatile sig_atomic_t *stop) {
  double r0[SS_DRIVE_LINKS_MAX + SS_SYS_MAX], r1[SS_DRIVE_LINKS_MAX + SS_SYS_MAX];
  int m = reduced(S, orb->sys_x0.y, r0);
  double emax = 1e-6, zrange = fmax(1e-4, w->max - w->min);
  for (int l = 0; l < S->nl; l++) emax = fmax(emax, fabs(r0[l]));
  for (int n = orb->k; n > 1; n--) {
    if (orb->k % n) continue;
    int mm = orb->k / n;
    ss_integrator *it = NULL;
    ss_error e;
    if (ss_sys_integrator_new(S, p, &orb->sys_x0, 0, &it, &e)) return 1;
    int why = SS_ADV_END, rc = SS_OK;
    for (int j = 0; j < mm && rc == SS_OK; j++)
      rc = ss_integrator_advance(it, orb->sys_x0.t + orb->period, &orb->section, stop, &why, &e);
    int same = rc == SS_OK && why == SS_ADV_SECTION;
    if (same) {
      reduced(S, ss_integrator_sys_state(it)->y, r1);
      for (int i = 0; i < m; i++)
        same = same && fabs(r1[i] - r0[i]) <= 1e-4 * (i < S->nl ? emax : zrange);
    }
    ss_integrator_free(it);
    if (same) return n;
  }
  return 1;
}

/* Whether the motion from s stays on the cycle: q's extremes over
 * max(3 periods, 0.3 s) within tol of the cycle's (lo, hi). */
static int on_cycle(const ss_system *S, const ss_params *p, const ss_sys_state *s,
                    const ss_quantity *q, double period, double lo, double hi, double tol,
                    const volatile sig_atomic_t *stop, int *on) {
  *on = 0;
  ss_run *run = NULL;
  ss_error e;
  int rc = ss_sys_simulate(S, p, s, fmax(3 * period, 0.3), stop, NULL, NULL, &run, &e);
  if (rc == SS_OK && run && run->n > 1) {
    double a, b;
    grid_range(S, run, q, run->t[0], &a, &b);
    *on = fabs(b - hi) <= tol && fabs(a - lo) <= tol;
  }
  ss_run_free(run);
  return rc == SS_EINTR ? SS_EINTR : SS_OK;
}

/* The answer from the stable cycle orb the motion is on (w, ms its series of
 * the two quantities; ms may be NULL), reduced to the cycle it repeats when
 * reduce is set. */
static void take_cycle(const ss_system *S, const ss_params *p, const ss_orbit *orb,
                       const ss_orbit_series *w, const ss_orbit_series *ms, int reduce,
                       const volatile sig_atomic_t *stop, ss_attractor *out) {
  out->kind = SS_ATT_CYCLE;
  out->unstable_period = out->unstable_mu = out->lyapunov = NAN;
  int n = reduce && orb->k > 1 ? repeats(S, p, orb, w, stop) : 1;
  out->period = orb->period / n;
  out->freq = orb->freq * n;
  out->k = orb->k / n;
  out->mu_max = pow(orb->mu_max, 1.0 / n);
  for (int c = 0; c < S->nc; c++) out->nstick_c[c] = orb->nstick[c] / n;
  out->nstick[0] = S->nc > 0 ? out->nstick_c[0] : 0;
  out->nstick[1] = S->nc > 1 ? out->nstick_c[1] : 0;
  out->w1_min = w->min, out->w1_max = w->max;
  if (ms) out->Mshaft_min = ms->min, out->Mshaft_max = ms->max;
  out->sys_end = orb->sys_x0;
  out->sys_end.t = 0;
}

/* The transients and searches from s (ss_sys_attractor_find's loop); *E
 * receives the steady states computed when way gives none. */
static int settle(const ss_system *S, const ss_params *p, ss_sys_state s,
                  const ss_attractor_opts *o, const ss_sys_attractor_way *way, att_q q,
                  ss_sys_steadies **E, const volatile sig_atomic_t *stop, ss_attractor *out,
                  ss_error *err) {
  ss_orbit_opts oo = o->orbit;
  oo.progress = NULL, oo.user = NULL, oo.on_pass = NULL;
  ss_error e = {0, ""};
  int nfail = 0;
  out->sys_end = s;
  for (int attempt = 0; attempt <= o->retries; attempt++) {
    ss_run *run = NULL;
    int rc = ss_sys_simulate(S, p, &s, o->t_transient, stop, NULL, NULL, &run, &e);
    if (ssi_att_transient_failed(rc, run, &e, o->t_transient, out, err, &rc)) return rc;
    double t_half = 0.5 * (run->t[0] + run->t[run->n - 1]);
    grid_range(S, run, q.w, t_half, &out->w1_min, &out->w1_max);
    if (q.m) grid_range(S, run, q.m, t_half, &out->Mshaft_min, &out->Mshaft_max);
    s = run->sys_end;
    s.t = 0;
    ss_run_free(run);
    out->sys_end = s;
    ss_orbit orb;
    rc = ss_sys_orbit_find(S, p, &s, &oo, stop, &orb, &e);
    if (ssi_att_search_failed(rc, &orb, &e, out, err, &nfail)) {
      if (rc == SS_EINTR) return SS_EINTR;
      continue;
    }
    if (orb.verdict == SS_ORBIT_STEADY) {
      ss_attractor keep = *out;
      ss_orbit_free(&orb);
      const ss_sys_steadies *eq = way->eq ? way->eq : *E;
      if (!eq) {
        if (!(*E = malloc(sizeof **E))) return ss_error_set(err, SS_ENOMEM, "out of memory");
        if (ss_system_steady_all(S, *E, &e) != SS_OK) (*E)->n = 0;
        eq = *E;
      }
      int stable = way->match == SS_ATT_MATCH_SLIP1 ? match_slip1(S, eq, &s, q, out)
                                                    : match_parts(S, eq, &s, q, out);
      if (stable) {
        out->kind = SS_ATT_STEADY;
        out->unstable_period = out->unstable_mu = out->lyapunov = NAN;
        return SS_OK;
      }
      *out = keep; /* near an unstable steady state: it grows away slowly */
      continue;
    }
    const ss_orbit_series *w = (size_t)way->q_w < orb.nseries ? &orb.series[way->q_w] : NULL;
    if (orb.verdict == SS_ORBIT_CYCLE && orb.stability == SS_STAB_STABLE && w) {
      int on = 0;
      int rs = on_cycle(S, p, &s, q.w, orb.period, w->min, w->max, o->tol_on, stop, &on);
      out->t_sim += fmax(3 * orb.period, 0.3);
      if (rs == SS_EINTR) {
        ss_orbit_free(&orb);
        return ssi_att_stopped(out, err);
      }
      if (on) {
        const ss_orbit_series *ms =
            q.m && (size_t)way->q_m < orb.nseries ? &orb.series[way->q_m] : NULL;
        take_cycle(S, p, &orb, w, ms, way->reduce, stop, out);
        ss_orbit_free(&orb);
        return SS_OK;
      }
    } else if (ssi_att_judge_other(&orb, o, out)) {
      ss_orbit_free(&orb);
      return SS_OK;
    }
    ss_orbit_free(&orb);
  }
  return ssi_att_give_up(nfail, o, out);
}

int ss_sys_attractor_find(const ss_system *S, const ss_params *p, const ss_sys_state *start,
                          const ss_attractor_opts *opt, const ss_sys_attractor_way *way,
                          const volatile sig_atomic_t *stop, ss_attractor *out, ss_error *err) {
  ss_attractor_opts o;
  int rc = ssi_att_begin(opt, &o, out, err);
  if (rc) return rc;
  out->nc = S->nc;
  if ((rc = ss_system_need_constant(S, "attractors", err))) return rc;
  const ss_quantity *qty = o.orbit.qty;
  if (way->q_w < 0 || way->q_w >= o.orbit.nqty || way->q_m >= o.orbit.nqty)
    return ss_error_set(err, SS_EINVAL, "attractor: quantities %d and %d of %d", way->q_w,
                        way->q_m, o.orbit.nqty);
  att_q q = {&qty[way->q_w], way->q_m >= 0 ? &qty[way->q_m] : NULL};
  if (!q.w->name || (q.m && !q.m->name))
    return ss_error_set(err, SS_EINVAL, "attractor: the quantities need names");
  ss_sys_state s;
  if (start) s = *start;
  else ss_sys_initial_state(S, &s);
  s.t = 0;
  ss_sys_steadies *E = NULL;
  rc = settle(S, p, s, &o, way, q, &E, stop, out, err);
  free(E);
  return rc;
}

/* ---- a description's start states ------------------------------------------------ */

int ss_basin_start_sys(const ss_basin_spec *sp, const double *x0, int i1, int i2,
                       ss_sys_state *st, ss_error *err) {
  const ss_system *S = sp->sys;
  double y[SS_SYS_NY_MAX] = {0};
  memcpy(y, x0, sizeof(double) * (size_t)S->dim);
  double v[2] = {ss_basin_value(sp, 1, i1), ss_basin_value(sp, 2, i2)};
  int nl = S->nl, n = S->n, twists = 0;
  double target[SS_DRIVE_LINKS_MAX], cur[SS_DRIVE_LINKS_MAX];
  for (int l = 0; l < nl; l++) {
    const struct ss_sys_link *L = &S->link[l];
    cur[l] = target[l] = L->ga * y[L->a] - (L->b >= 0 ? L->gb * y[L->b] : 0);
  }
  for (int k = 0; k < 2; k++) {
    const ss_basin_sysc *c = &sp->sc[k];
    if (c->kind == SS_BSC_RATE) y[n + c->idx] = v[k] / c->g - S->rho[c->idx];
    else target[c->idx] = v[k], twists = 1;
  }
  if (twists) {
    /* the least change d of the angles with L d = target - cur (L: the links'
     * rows ga at a, -gb at b): d = L^T (L L^T)^-1 (target - cur) */
    static const int M = SS_DRIVE_LINKS_MAX;
    double *A = malloc(sizeof(double) * (size_t)(M * M));
    if (!A) return ss_error_set(err, SS_ENOMEM, "basin: out of memory");
    double rhs[SS_DRIVE_LINKS_MAX];
    for (int a = 0; a < nl; a++) {
      rhs[a] = target[a] - cur[a];
      const struct ss_sys_link *La = &S->link[a];
      for (int b = 0; b < nl; b++) {
        const struct ss_sys_link *Lb = &S->link[b];
        double s = 0;
        for (int j = 0; j < n; j++) {
          double ra = (La->a == j ? La->ga : 0) - (La->b == j ? La->gb : 0);
          double rb = (Lb->a == j ? Lb->ga : 0) - (Lb->b == j ? Lb->gb : 0);
          s += ra * rb;
        }
        A[a * nl + b] = s;
      }
    }
    int ok = ssi_solve(A, rhs, nl, 1e-12, rhs) == 0;
    free(A);
    if (!ok)
      return ss_error_set(err, SS_EINVAL, "basin: the twists of drive %s's links are not "
                          "independent (a loop of links): a twist cannot be set alone",
                          sp->drive);
    for (int a = 0; a < nl; a++) {
      const struct ss_sys_link *L = &S->link[a];
      y[L->a] += L->ga * rhs[a];
      if (L->b >= 0) y[L->b] -= L->gb * rhs[a];
    }
  }
  ss_sys_state_from_y(S, 0, y, st);
  return SS_OK;
}
