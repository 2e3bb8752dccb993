/* Which attractor a start state reaches, and sweeps that follow the
 * attractor from point to point (stickslip/attractor.h). */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ana_internal.h"
#include "stickslip/attractor.h"

void ss_attractor_opts_default(ss_attractor_opts *o) {
  memset(o, 0, sizeof *o);
  o->t_transient = 5;
  o->retries = 2;
  o->tol_on = 0.05;
  o->irregular_amp = 0.05;
  ss_orbit_opts_default(&o->orbit);
  o->tol_period = 1e-3;
  o->tol_w = 0.02;
  o->tol_s = 1e-5;
}

int ssi_att_begin(const ss_attractor_opts *opt, ss_attractor_opts *o, ss_attractor *out,
                  ss_error *err) {
  if (opt) *o = *opt;
  else ss_attractor_opts_default(o);
  memset(out, 0, sizeof *out);
  out->period = out->freq = out->mu_max = NAN;
  out->w1_min = out->w1_max = out->Mshaft_min = out->Mshaft_max = NAN;
  out->slip = out->lyapunov = out->unstable_period = out->unstable_mu = NAN;
  if (!(o->t_transient > 0) || o->retries < 0 || o->retries > 100 || !(o->tol_on > 0) ||
      !(o->irregular_amp >= 0))
    return ss_error_set(err, SS_EINVAL,
                        "attractor: transient %g s (need > 0), retries %d (0 .. 100), tol_on %g "
                        "rad/s (> 0), irregular_amp %g rad/s (>= 0)",
                        o->t_transient, o->retries, o->tol_on, o->irregular_amp);
  return SS_OK;
}

int ssi_att_stopped(ss_attractor *out, ss_error *err) {
  out->status = SS_EINTR;
  return ss_error_set(err, SS_EINTR, "attractor: stopped");
}

int ssi_att_transient_failed(int rc, ss_run *run, const ss_error *e, double t, ss_attractor *out,
                             ss_error *err, int *ret) {
  if (rc == SS_EINTR) {
    ss_run_free(run);
    *ret = ssi_att_stopped(out, err);
    return 1;
  }
  if (rc != SS_OK || !run || run->n < 2) {
    ss_run_free(run);
    out->kind = SS_ATT_FAILED;
    out->status = rc ? rc : SS_ESOLVER;
    snprintf(out->msg, sizeof out->msg, "transient: %.148s", e->msg);
    *ret = SS_OK;
    return 1;
  }
  out->t_sim += t;
  return 0;
}

int ssi_att_search_failed(int rc, ss_orbit *orb, const ss_error *e, ss_attractor *out,
                          ss_error *err, int *nfail) {
  if (rc == SS_EINTR) {
    ss_orbit_free(orb);
    ssi_att_stopped(out, err);
    return 1;
  }
  if (rc != SS_OK) {
    /* the search failed here (e.g. the variational equations at a grazing
     * event): the transient goes on and the search is tried again */
    ss_orbit_free(orb);
    (*nfail)++;
    out->status = rc;
    snprintf(out->msg, sizeof out->msg, "orbit search: %.140s", e->msg);
    return 1;
  }
  out->status = SS_OK;
  out->msg[0] = 0;
  return 0;
}

int ssi_att_judge_other(const ss_orbit *orb, const ss_attractor_opts *o, ss_attractor *out) {
  if (orb->verdict == SS_ORBIT_IRREGULAR) {
    out->lyapunov = orb->lyapunov;
    if (orb->lyapunov > 0 && out->w1_max - out->w1_min >= o->irregular_amp) {
      out->kind = SS_ATT_IRREGULAR;
      return 1;
    }
    return 0;
  }
  /* an unstable (or non-hyperbolic) cycle: the motion was near it */
  out->unstable_period = orb->period;
  out->unstable_mu = orb->mu_max;
  return 0;
}

int ssi_att_give_up(int nfail, const ss_attractor_opts *o, ss_attractor *out) {
  if (nfail > o->retries) {
    out->kind = SS_ATT_FAILED; /* every search failed: status and msg say why */
    return SS_OK;
  }
  out->status = SS_OK;
  out->msg[0] = 0;
  out->kind = out->w1_max - out->w1_min >= o->irregular_amp ? SS_ATT_IRREGULAR : SS_ATT_UNSETTLED;
  return SS_OK;
}

/* w1 and Mshaft over the second half of a run (its turning points on the
 * dense output). */
static void run_range(const ss_run *r, ss_attractor *a) {
  const ss_series_info *w1 = ss_series_find("w1"), *ms = ss_series_find("Mshaft");
  double t_half = 0.5 * (r->t[0] + r->t[r->n - 1]), t_end = r->t[r->n - 1];
  ss_run_extremes(r, w1, t_half, t_end, &a->w1_min, &a->w1_max);
  ss_run_extremes(r, ms, t_half, t_end, &a->Mshaft_min, &a->Mshaft_max);
}

/* The steady state nearest to where the motion settled; returns 0 when it is
 * unstable (the motion only passes slowly near it: just past a Hopf point). */
static int match_steady(const ss_params *p, const ss_sim_state *end, ss_attractor *a) {
  double s_end = p->r * 0.5 * (end->y[SS_Z1] + end->y[SS_Z2]);
  ss_equilibria e;
  ss_error err;
  a->slip = s_end;
  a->eq_kind = 0;
  if (ss_equilibria_find(p, NULL, &e, &err) != SS_OK) return 1;
  int best = -1;
  for (int i = 0; i < e.n; i++)
    if (best < 0 || fabs(e.eq[i].s - s_end) < fabs(e.eq[best].s - s_end)) best = i;
  if (best >= 0) {
    a->slip = e.eq[best].s;
    a->eq_kind = e.eq[best].kind;
    a->w1_min = a->w1_max = e.eq[best].w;
    a->Mshaft_min = a->Mshaft_max = e.eq[best].Mshaft;
    return e.eq[best].stable;
  }
  return 1;
}

/* How many times the cycle orb of k returns repeats a shorter one: the
 * largest n > 1 dividing k whose k/n returns from the section state come
 * back to it (every reduced coordinate within 1e-4 of its range on the
 * cycle), else 1. */
static int repeats(const ss_params *p, const ss_orbit *orb, const volatile sig_atomic_t *stop) {
  static const char *const names[5] = {"twist", "rtwist", "w1", "w2", "wr"};
  double tol[5];
  for (int i = 0; i < 5; i++) {
    const ss_orbit_series *se = ss_orbit_series_find(orb, names[i]);
    if (!se) return 1;
    tol[i] = 1e-4 * fmax(se->max - se->min, 1e-6);
  }
  const double *y0 = orb->x0.y;
  const double r0[5] = {y0[SS_TH2] - y0[SS_TH1], y0[SS_THR] - p->u * y0[SS_TH2], y0[SS_Z1],
                        y0[SS_Z2], y0[SS_ZR]};
  for (int n = orb->k; n > 1; n--) {
    if (orb->k % n) continue;
    int m = orb->k / n; /* returns of the shorter cycle */
    ss_integrator *it = NULL;
    ss_error e;
    if (ss_integrator_new(p, &orb->x0, 0, &it, &e)) return 1;
    int why = SS_ADV_END, rc = SS_OK;
    for (int j = 0; j < m && rc == SS_OK; j++)
      rc = ss_integrator_advance(it, orb->x0.t + orb->period, &orb->section, stop, &why, &e);
    int same = rc == SS_OK && why == SS_ADV_SECTION;
    if (same) {
      const double *y = ss_integrator_state(it)->y;
      const double r1[5] = {y[SS_TH2] - y[SS_TH1], y[SS_THR] - p->u * y[SS_TH2], y[SS_Z1],
                            y[SS_Z2], y[SS_ZR]};
      for (int i = 0; i < 5; i++) same = same && fabs(r1[i] - r0[i]) <= tol[i];
    }
    ss_integrator_free(it);
    if (same) return n;
  }
  return 1;
}

/* Whether the motion from s stays on the cycle orb: w1's extremes over
 * max(3 periods, 0.3 s) within tol of the cycle's. */
static int on_cycle(const ss_params *p, const ss_sim_state *s, const ss_orbit *orb,
                    const ss_orbit_series *w1, double tol, const volatile sig_atomic_t *stop,
                    int *on, ss_error *err) {
  *on = 0;
  ss_run *run = NULL;
  int rc = ss_simulate_recorded(p, s, fmax(3 * orb->period, 0.3), stop, NULL, NULL, &run, err);
  if (rc == SS_OK && run && run->n > 1) {
    double lo, hi;
    ss_run_extremes(run, ss_series_find("w1"), run->t[0], run->t[run->n - 1], &lo, &hi);
    *on = fabs(hi - w1->max) <= tol && fabs(lo - w1->min) <= tol;
  }
  ss_run_free(run);
  return rc == SS_EINTR ? SS_EINTR : SS_OK;
}

/* The answer from the stable cycle orb (w1 and Mshaft its series; ms may be
 * NULL) the motion is on, as the cycle it repeats when it is one. */
static void take_cycle(const ss_params *p, const ss_orbit *orb, const ss_orbit_series *w1,
                       const ss_orbit_series *ms, const volatile sig_atomic_t *stop,
                       ss_attractor *out) {
  out->kind = SS_ATT_CYCLE;
  out->unstable_period = out->unstable_mu = out->lyapunov = NAN;
  /* a cycle of k returns may be one of k/n returns run n times */
  int n = orb->k > 1 ? repeats(p, orb, stop) : 1;
  out->period = orb->period / n;
  out->freq = orb->freq * n;
  out->k = orb->k / n;
  out->mu_max = pow(orb->mu_max, 1.0 / n);
  out->nstick[0] = orb->nstick[0] / n, out->nstick[1] = orb->nstick[1] / n;
  out->w1_min = w1->min, out->w1_max = w1->max;
  if (ms) out->Mshaft_min = ms->min, out->Mshaft_max = ms->max;
  out->end = orb->x0;
  out->end.t = 0;
}

/* Judges the orbit orb the search found from s (the state after a
 * transient) and frees it: 1 when out holds the answer (*rc what to return),
 * 0 when the transient goes on. e receives on_cycle's error. */
static int judge_orbit(const ss_params *p, const ss_sim_state *s, ss_orbit *orb,
                       const ss_attractor_opts *o, const volatile sig_atomic_t *stop,
                       ss_attractor *out, ss_error *e, ss_error *err, int *rc) {
  *rc = SS_OK;
  if (orb->verdict == SS_ORBIT_STEADY) {
    ss_attractor keep = *out;
    ss_orbit_free(orb);
    if (match_steady(p, s, out)) {
      out->kind = SS_ATT_STEADY;
      out->unstable_period = out->unstable_mu = out->lyapunov = NAN;
      return 1;
    }
    /* near an unstable steady state: the motion grows away from it slowly */
    *out = keep;
    return 0;
  }
  if (orb->verdict == SS_ORBIT_CYCLE && orb->stability == SS_STAB_STABLE) {
    const ss_orbit_series *w1 = ss_orbit_series_find(orb, "w1"),
                          *ms = ss_orbit_series_find(orb, "Mshaft");
    int on = 0;
    if (w1) {
      int rs = on_cycle(p, s, orb, w1, o->tol_on, stop, &on, e);
      out->t_sim += fmax(3 * orb->period, 0.3);
      if (rs == SS_EINTR) {
        ss_orbit_free(orb);
        *rc = ssi_att_stopped(out, err);
        return 1;
      }
    }
    if (on) {
      take_cycle(p, orb, w1, ms, stop, out);
      ss_orbit_free(orb);
      return 1;
    }
    /* Newton landed on a stable cycle the motion is not on: go on */
  } else if (ssi_att_judge_other(orb, o, out)) {
    ss_orbit_free(orb);
    return 1;
  }
  ss_orbit_free(orb);
  return 0;
}

int ss_attractor_find(const ss_params *p, const ss_sim_state *start, const ss_attractor_opts *opt,
                      const volatile sig_atomic_t *stop, ss_attractor *out, ss_error *err) {
  ss_attractor_opts o;
  int rc = ssi_att_begin(opt, &o, out, err);
  if (rc || (rc = ss_params_need_plain(p, "attractors", err))) return rc;
  ss_sim_state s;
  if (start) s = *start;
  else ss_sim_state_initial(p, &s);
  s.t = 0;
  ss_error e = {0, ""};
  int nfail = 0;
  for (int attempt = 0; attempt <= o.retries; attempt++) {
    ss_run *run = NULL;
    rc = ss_simulate_recorded(p, &s, o.t_transient, stop, NULL, NULL, &run, &e);
    if (ssi_att_transient_failed(rc, run, &e, o.t_transient, out, err, &rc)) return rc;
    run_range(run, out);
    s = run->end;
    s.t = 0;
    ss_run_free(run);
    out->end = s;
    ss_orbit orb;
    rc = ss_orbit_find(p, &s, &o.orbit, stop, &orb, &e);
    if (ssi_att_search_failed(rc, &orb, &e, out, err, &nfail)) {
      if (rc == SS_EINTR) return SS_EINTR;
      continue;
    }
    if (judge_orbit(p, &s, &orb, &o, stop, out, &e, err, &rc)) return rc;
  }
  return ssi_att_give_up(nfail, &o, out);
}

int ss_attractor_same(const ss_attractor *a, const ss_attractor *b, const ss_attractor_opts *opt) {
  ss_attractor_opts o;
  if (opt) o = *opt;
  else ss_attractor_opts_default(&o);
  if (a->kind != b->kind) return 0;
  switch (a->kind) {
  case SS_ATT_STEADY:
    if (a->eq_set || b->eq_set) return a->eq_set == b->eq_set; /* a description's, by index */
    return a->eq_kind == b->eq_kind && fabs(a->slip - b->slip) <= o.tol_s;
  case SS_ATT_CYCLE: {
    /* one orbit found as a cycle of k returns and of k/n: periods n : 1 */
    double big = fmax(a->period, b->period), small = fmin(a->period, b->period);
    double n = round(big / small);
    return n >= 1 && n <= 4 && fabs(big - n * small) <= o.tol_period * big &&
           fabs(a->w1_max - b->w1_max) <= o.tol_w && fabs(a->w1_min - b->w1_min) <= o.tol_w;
  }
  default: return 1;
  }
}

/* ---- following sweeps ----------------------------------------------------------- */

void ss_follow_spec_default(ss_follow_spec *s) {
  memset(s, 0, sizeof *s);
  ss_params_default(&s->base);
  s->n = 2;
  s->dirs = SS_FOLLOW_BOTH;
  ss_attractor_opts_default(&s->att);
}

void ss_follow_result_free(ss_follow_result *r) {
  if (!r) return;
  free(r->pt);
  r->pt = NULL;
  r->n = r->done = 0;
}

typedef struct lane {
  const ss_follow_spec *sp;
  ss_follow_point *pt; /* this direction's rows, in its order */
  size_t n;
  pthread_mutex_t *mu;
  size_t *done;
  int *finished;
  int report; /* 1: runs on the calling thread, which reports progress */
  size_t total;
  size_t first; /* > 0: the points computed (spec.first) */
  int status;
  ss_error err;
} lane;

static void *run_lane(void *arg) {
  lane *L = arg;
  const ss_follow_spec *sp = L->sp;
  ss_sim_state prev;
  ss_sys_state sprev;
  int have_prev = 0;
  ss_drive *dd = sp->drive ? malloc(sizeof *dd) : NULL;
  ss_system *sys = sp->drive ? malloc(sizeof *sys) : NULL;
  if (sp->drive && (!dd || !sys)) {
    L->status = ss_error_set(&L->err, SS_ENOMEM, "follow: out of memory");
    free(dd), free(sys);
    pthread_mutex_lock(L->mu);
    (*L->finished)++;
    pthread_mutex_unlock(L->mu);
    return NULL;
  }
  for (size_t j = 0; j < L->n; j++) {
    if (sp->stop && *sp->stop) break;
    if (L->first > 0 && j >= L->first) break; /* left as a stop leaves it */
    ss_follow_point *q = &L->pt[j];
    ss_params p = sp->base;
    int rc;
    if (sp->drive) { /* a description: its system at this value */
      *dd = *sp->drive;
      rc = ss_drive_set(dd, sp->dparam, q->x, &L->err);
      if (!rc) rc = ss_system_build_ctl(dd, (int)p.friction, p.eps, &p, sys, &L->err);
    } else {
      rc = ss_param_set(&p, sp->param, q->x, &L->err);
    }
    if (rc) {
      L->status = rc;
      break;
    }
    if (sp->drive) {
      /* as the table shows them: contact 1's rate and the first torque;
       * a cycle as shooting finds it; a steady state by contact 1's slip */
      ss_sys_attractor_way way = {.q_w = -1, .q_m = -1, .match = SS_ATT_MATCH_SLIP1};
      for (int i = 0; i < sp->att.orbit.nqty; i++) {
        const ss_quantity *qq = &sp->att.orbit.qty[i];
        if (way.q_w < 0 && qq->kind == SS_QTY_RATE && qq->idx == sys->contact[0].dof) way.q_w = i;
        if (way.q_m < 0 && qq->kind == SS_QTY_TORQUE) way.q_m = i;
      }
      rc = way.q_w < 0 ? ss_error_set(&L->err, SS_EINVAL, "attractor: the series have no rate of "
                                      "contact 1's inertia")
                       : ss_sys_attractor_find(sys, &p, have_prev ? &sprev : NULL, &sp->att,
                                               &way, sp->stop, &q->a, &L->err);
    } else
      rc = ss_attractor_find(&p, have_prev ? &prev : NULL, &sp->att, sp->stop, &q->a, &L->err);
    if (rc == SS_EINTR) break;
    if (rc) {
      L->status = rc;
      break;
    }
    q->done = 1;
    have_prev = q->a.kind != SS_ATT_FAILED;
    if (have_prev) prev = q->a.end, sprev = q->a.sys_end;
    pthread_mutex_lock(L->mu);
    size_t d = ++*L->done;
    pthread_mutex_unlock(L->mu);
    if (L->report && sp->progress) sp->progress(sp->user, d, L->total);
  }
  free(dd), free(sys);
  pthread_mutex_lock(L->mu);
  (*L->finished)++;
  pthread_mutex_unlock(L->mu);
  return NULL;
}

int ss_follow_run(const ss_follow_spec *sp, ss_follow_result *out, ss_error *err) {
  memset(out, 0, sizeof *out);
  int rc0 = sp->drive ? SS_OK : ss_params_need_plain(&sp->base, "followed attractors", err);
  if (rc0) return rc0;
  if (sp->drive ? !sp->dparam : !sp->param)
    return ss_error_set(err, SS_EINVAL, "follow: no parameter to sweep");
  if (sp->n < 2 || sp->n > 100000)
    return ss_error_set(err, SS_EINVAL, "follow: %d points, need 2 .. 100000", sp->n);
  if (!(isfinite(sp->from) && isfinite(sp->to) && sp->from < sp->to))
    return ss_error_set(err, SS_EINVAL, "follow: range %g .. %g, need finite FROM < TO", sp->from,
                        sp->to);
  if (sp->dirs < SS_FOLLOW_UP || sp->dirs > SS_FOLLOW_BOTH)
    return ss_error_set(err, SS_EINVAL, "follow: direction %d, accepted up, down, both", sp->dirs);
  if (sp->threads < 0 || sp->threads > 2)
    return ss_error_set(err, SS_EINVAL,
                        "follow: %d threads, accepted 0 .. 2 (a direction is sequential)",
                        sp->threads);
  ss_params q = sp->base;
  int rc;
  if (sp->drive) {
    ss_drive *dd = malloc(sizeof *dd);
    if (!dd) return ss_error_set(err, SS_ENOMEM, "follow: out of memory");
    *dd = *sp->drive;
    rc = ss_drive_set(dd, sp->dparam, sp->from, err);
    if (!rc) rc = ss_drive_set(dd, sp->dparam, sp->to, err);
    free(dd);
    if (rc) return rc;
  } else if ((rc = ss_param_set(&q, sp->param, sp->from, err)) ||
             (rc = ss_param_set(&q, sp->param, sp->to, err)))
    return rc;
  int ndir = sp->dirs == SS_FOLLOW_BOTH ? 2 : 1;
  out->n = (size_t)sp->n * (size_t)ndir;
  out->pt = calloc(out->n, sizeof *out->pt);
  if (!out->pt) return ss_error_set(err, SS_ENOMEM, "follow: out of memory");
  size_t r = 0;
  for (int d = SS_FOLLOW_UP; d <= SS_FOLLOW_DOWN; d++) {
    if (!(sp->dirs & d)) continue;
    for (int j = 0; j < sp->n; j++) {
      int i = d == SS_FOLLOW_UP ? j : sp->n - 1 - j;
      ss_follow_point *p = &out->pt[r++];
      p->dir = d;
      p->i = i;
      p->x = i == sp->n - 1 ? sp->to : sp->from + (sp->to - sp->from) * (double)i / (sp->n - 1);
      p->a.kind = SS_ATT_NONE;
    }
  }
  pthread_mutex_t mu;
  pthread_mutex_init(&mu, NULL);
  int finished = 0;
  lane L[2];
  for (int k = 0; k < ndir; k++) {
    memset(&L[k], 0, sizeof L[k]);
    L[k] = (lane){.sp = sp, .pt = out->pt + (size_t)k * sp->n, .n = (size_t)sp->n, .mu = &mu,
                  .done = &out->done, .finished = &finished,
                  .total = out->n, .first = sp->first[k] > 0 ? (size_t)sp->first[k] : 0};
  }
  int nt = sp->threads == 0 ? ndir : sp->threads, started = 0;
  pthread_t th[2];
  if (nt >= 2 && ndir == 2)
    for (; started < 2; started++)
      if (pthread_create(&th[started], NULL, run_lane, &L[started])) break;
  if (started < 2) {
    /* one thread: the directions one after the other, here (a lane whose
     * thread did start runs on while this one does the rest) */
    for (int k = started; k < ndir; k++) {
      L[k].report = 1;
      run_lane(&L[k]);
    }
    for (int k = 0; k < started; k++) pthread_join(th[k], NULL);
  } else {
    size_t reported = (size_t)-1;
    for (;;) {
      pthread_mutex_lock(&mu);
      size_t d = out->done;
      int all = finished >= ndir;
      pthread_mutex_unlock(&mu);
      if (sp->progress && d != reported) sp->progress(sp->user, d, out->n), reported = d;
      if (all) break;
      struct timespec ts = {0, 50 * 1000 * 1000};
      nanosleep(&ts, NULL);
    }
    for (int k = 0; k < 2; k++) pthread_join(th[k], NULL);
  }
  pthread_mutex_destroy(&mu);
  for (int k = 0; k < ndir; k++)
    if (L[k].status) {
      if (err) *err = L[k].err;
      return L[k].status;
    }
  size_t asked = 0;
  for (int k = 0; k < ndir; k++) asked += L[k].first > 0 && L[k].first < L[k].n ? L[k].first : L[k].n;
  if (out->done < out->n) out->partial = 1;
  if (out->done < asked) {
    return ss_error_set(err, SS_EINTR, "follow stopped: %zu of %zu points done", out->done,
                        out->n);
  }
  return SS_OK;
}

/* Two neighbouring points of a direction lie on different attractors: a
 * different kind, or cycles whose periods differ by more than a fifth (the
 * 6 Hz and the 40 Hz stick-slip). */
int ss_follow_jump(const ss_attractor *a, const ss_attractor *b) {
  if (a->kind != b->kind) return 1;
  if (a->kind == SS_ATT_CYCLE)
    return fabs(a->period - b->period) > 0.2 * fmin(a->period, b->period);
  return 0;
}
