/* Parameter sweeps and stability maps: every grid point independent, run on
 * a pool of pthreads that take the next index from a shared counter and write
 * into their own slot, so results do not depend on the thread count. */
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "internal.h"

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
  s->shard_k = 0;
  s->shard_n = 1;
}

static double grid_value(double from, double to, int n, int i) {
  if (n <= 1) return from;
  if (i == n - 1) return to;
  return from + (to - from) * (double)i / (double)(n - 1);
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
  /* every grid value must be valid: check the corners */
  ss_params q = s->base;
  double c1[2] = {s->from1, s->to1}, c2[2] = {s->from2, s->to2};
  for (int i = 0; i < 2; i++) {
    int rc = ss_param_set(&q, s->p1, c1[i], err);
    if (rc) return rc;
    if (s->p2 && (rc = ss_param_set(&q, s->p2, c2[i], err))) return rc;
  }
  return SS_OK;
}

static void compute_point(const ss_sweep_spec *sp, size_t gi, ss_sweep_point *pt) {
  memset(pt, 0, sizeof *pt);
  int n2 = sp->p2 ? sp->n2 : 1;
  (void)n2;
  pt->index = gi;
  pt->i1 = (int)(gi % (size_t)sp->n1);
  pt->i2 = (int)(gi / (size_t)sp->n1);
  pt->x1 = grid_value(sp->from1, sp->to1, sp->n1, pt->i1);
  pt->x2 = sp->p2 ? grid_value(sp->from2, sp->to2, sp->n2, pt->i2) : 0;
  pt->tracked = -1;
  pt->sigma = pt->sigma_freq = pt->period = NAN;
  ss_params q = sp->base;
  ss_error err;
  int rc = ss_param_set(&q, sp->p1, pt->x1, &err);
  if (!rc && sp->p2) rc = ss_param_set(&q, sp->p2, pt->x2, &err);
  if (rc) {
    pt->eq_status = rc;
    snprintf(pt->msg, sizeof pt->msg, "%.150s", err.msg);
    pt->done = 1;
    return;
  }
  ss_equilibria e;
  pt->eq_status = ss_equilibria_find(&q, &sp->eq_opts, &e, &err);
  if (pt->eq_status) snprintf(pt->msg, sizeof pt->msg, "equilibria: %.140s", err.msg);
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
    pt->sim_status = ss_simulate(&q, sp->t_end, sp->stop, &run, &err);
    if (pt->sim_status && !pt->msg[0]) snprintf(pt->msg, sizeof pt->msg, "transient: %.140s", err.msg);
    for (int j = 0; j < sp->nseries; j++) pt->smin[j] = pt->smax[j] = NAN;
    pt->stick_frac[0] = pt->stick_frac[1] = NAN;
    if (pt->sim_status == SS_EINTR) {
      ss_run_free(run);
      return; /* not done */
    }
    if (run && run->n > 0) {
      for (int j = 0; j < sp->nseries; j++) {
        double lo = INFINITY, hi = -INFINITY;
        for (size_t k = 0; k < run->n; k++) {
          if (run->t[k] < sp->t_settle) continue;
          double v = ss_series_value(run, sp->series[j], k);
          lo = fmin(lo, v), hi = fmax(hi, v);
        }
        if (hi >= lo) pt->smin[j] = lo, pt->smax[j] = hi;
      }
      double span = run->t_reached - sp->t_settle;
      if (span > 0)
        for (int w = 0; w < 2; w++)
          pt->stick_frac[w] = ssa_stuck_time(run, w, sp->t_settle, run->t_reached) / span;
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
    ss_run_free(run);
  }
  pt->done = 1;
}

typedef struct pool {
  const ss_sweep_spec *sp;
  ss_sweep_result *r;
  pthread_mutex_t mu;
  pthread_cond_t cv;
  size_t next, finished;
} pool;

static void *worker(void *arg) {
  pool *P = arg;
  for (;;) {
    pthread_mutex_lock(&P->mu);
    int stopped = P->sp->stop && *P->sp->stop;
    if (stopped || P->next >= P->r->count) {
      pthread_mutex_unlock(&P->mu);
      break;
    }
    size_t i = P->next++;
    pthread_mutex_unlock(&P->mu);
    compute_point(P->sp, P->r->first + i, &P->r->pts[i]);
    pthread_mutex_lock(&P->mu);
    P->finished++;
    if (P->r->pts[i].done) P->r->done++;
    pthread_cond_signal(&P->cv);
    pthread_mutex_unlock(&P->mu);
  }
  pthread_mutex_lock(&P->mu);
  pthread_cond_signal(&P->cv);
  pthread_mutex_unlock(&P->mu);
  return NULL;
}

void ss_sweep_result_free(ss_sweep_result *r) {
  if (!r) return;
  free(r->pts);
  r->pts = NULL;
  r->count = r->done = 0;
}

int ss_sweep_run(const ss_sweep_spec *sp, ss_sweep_result *out, ss_error *err) {
  memset(out, 0, sizeof *out);
  int rc = check_spec(sp, err);
  if (rc) return rc;
  out->n1 = sp->n1;
  out->n2 = sp->p2 ? sp->n2 : 1;
  out->total = (size_t)out->n1 * (size_t)out->n2;
  out->first = out->total * (size_t)sp->shard_k / (size_t)sp->shard_n;
  out->count = out->total * (size_t)(sp->shard_k + 1) / (size_t)sp->shard_n - out->first;
  out->pts = calloc(out->count ? out->count : 1, sizeof *out->pts);
  if (!out->pts) return ss_error_set(err, SS_ENOMEM, "sweep: out of memory for %zu points", out->count);
  int nt = sp->threads;
  if (nt == 0) {
    long c = sysconf(_SC_NPROCESSORS_ONLN);
    nt = c > 0 ? (int)c : 1;
  }
  if ((size_t)nt > out->count) nt = out->count ? (int)out->count : 1;
  pool P = {.sp = sp, .r = out};
  pthread_mutex_init(&P.mu, NULL);
  pthread_cond_init(&P.cv, NULL);
  pthread_t *th = malloc(sizeof(pthread_t) * (size_t)nt);
  int started = 0;
  if (th)
    for (; started < nt; started++)
      if (pthread_create(&th[started], NULL, worker, &P)) break;
  if (started == 0) {
    worker(&P); /* no thread could start: do it here */
    if (sp->progress) sp->progress(sp->user, out->done, out->count);
  } else {
    size_t reported = (size_t)-1;
    pthread_mutex_lock(&P.mu);
    for (;;) {
      int all = P.finished >= out->count || ((sp->stop && *sp->stop) && P.finished >= P.next);
      size_t d = out->done;
      if (sp->progress && d != reported) {
        reported = d;
        pthread_mutex_unlock(&P.mu);
        sp->progress(sp->user, d, out->count);
        pthread_mutex_lock(&P.mu);
        continue;
      }
      if (all) break;
      struct timespec ts;
      clock_gettime(CLOCK_REALTIME, &ts);
      ts.tv_nsec += 50 * 1000 * 1000;
      if (ts.tv_nsec >= 1000000000L) ts.tv_sec++, ts.tv_nsec -= 1000000000L;
      pthread_cond_timedwait(&P.cv, &P.mu, &ts);
    }
    pthread_mutex_unlock(&P.mu);
    for (int i = 0; i < started; i++) pthread_join(th[i], NULL);
  }
  free(th);
  pthread_cond_destroy(&P.cv);
  pthread_mutex_destroy(&P.mu);
  if (out->done < out->count) {
    out->partial = 1;
    return ss_error_set(err, SS_EINTR, "sweep stopped: %zu of %zu points done", out->done,
                        out->count);
  }
  return SS_OK;
}

int ss_stability_sigma(const ss_params *p, int track, const ss_analysis_opts *opt, double *sigma,
                       double *freq, ss_error *err) {
  ss_equilibria e;
  int rc = ss_equilibria_find(p, opt, &e, err);
  *sigma = *freq = NAN;
  if (rc) return rc;
  int i = ss_equilibria_track(&e, track);
  if (i >= 0) {
    *sigma = e.eq[i].max_re;
    *freq = e.eq[i].eig[0].freq;
  }
  return SS_OK;
}

int ss_stability_boundary(const ss_params *base, const ss_param_info *param, double lo, double hi,
                          double tol, int track, const ss_analysis_opts *opt, ss_boundary *out,
                          ss_error *err) {
  memset(out, 0, sizeof *out);
  if (!param) return ss_error_set(err, SS_EINVAL, "stability boundary: no parameter");
  if (!(tol > 0)) return ss_error_set(err, SS_EINVAL, "stability boundary: tol %g, need > 0", tol);
  if (lo > hi) {
    double t = lo;
    lo = hi;
    hi = t;
  }
  ss_params q = *base;
  double slo, shi, flo, fhi, s, f;
  int rc = ss_param_set(&q, param, lo, err);
  if (!rc) rc = ss_stability_sigma(&q, track, opt, &slo, &flo, err);
  if (!rc) rc = ss_param_set(&q, param, hi, err);
  if (!rc) rc = ss_stability_sigma(&q, track, opt, &shi, &fhi, err);
  if (rc) return rc;
  if (isnan(slo) || isnan(shi) || (slo < 0) == (shi < 0))
    return ss_error_set(err, SS_EINVAL,
                        "stability boundary: %s = %g .. %g does not bracket a sign change of the "
                        "largest real part (%g, %g 1/s)",
                        param->name, lo, hi, slo, shi);
  out->param = param;
  out->tol = tol;
  while (hi - lo > tol && out->iterations < 200) {
    double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    out->iterations++;
    if ((rc = ss_param_set(&q, param, mid, err))) return rc;
    if ((rc = ss_stability_sigma(&q, track, opt, &s, &f, err))) return rc;
    if (isnan(s))
      return ss_error_set(err, SS_ENOTFOUND,
                          "stability boundary: the tracked equilibrium disappears at %s = %.12g",
                          param->name, mid);
    if ((s < 0) == (slo < 0))
      lo = mid, slo = s, flo = f;
    else
      hi = mid, shi = s, fhi = f;
  }
  out->lo = lo, out->hi = hi;
  out->x = 0.5 * (lo + hi);
  out->sigma_lo = slo, out->sigma_hi = shi;
  out->destabilising = shi >= 0;
  out->freq = out->destabilising ? fhi : flo;
  return SS_OK;
}

int ss_sweep_boundaries(const ss_sweep_spec *sp, const ss_sweep_result *r, double tol,
                        ss_boundary *out, int max, int *n, ss_error *err) {
  *n = 0;
  for (size_t i = 0; i + 1 < r->count; i++) {
    const ss_sweep_point *a = &r->pts[i], *b = &r->pts[i + 1];
    if (a->i2 != b->i2 || !a->done || !b->done || isnan(a->sigma) || isnan(b->sigma)) continue;
    if ((a->sigma < 0) == (b->sigma < 0)) continue;
    if (*n >= max)
      return ss_error_set(err, SS_ELIMIT, "more than %d stability boundaries", max);
    ss_params q = sp->base;
    int rc = SS_OK;
    if (sp->p2) rc = ss_param_set(&q, sp->p2, a->x2, err);
    if (!rc)
      rc = ss_stability_boundary(&q, sp->p1, a->x1, b->x1, tol, sp->track, &sp->eq_opts,
                                 &out[*n], err);
    if (rc) return rc;
    (*n)++;
  }
  return SS_OK;
}
