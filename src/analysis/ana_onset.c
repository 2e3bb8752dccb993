/* The onset of stick-slip as a curve over a second parameter: for each value
 * of p2, the Hopf point of the steady state in p1, the branch of cycles born
 * there followed by continuation until it is back above the Hopf point, and
 * from its located special points the lowest p1 of a stable cycle, the
 * lowest fold of cycles and the hysteresis band (stickslip/analysis.h,
 * section 3d). */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ana_internal.h"
#include "stickslip/attractor.h"

/* The probes of what the drive does where its last stable state below
 * stick-slip ends (ss_onset_point.onset): at most PROBES values PROBE_STEP
 * (relative) apart above it. */
#define PROBES 8
#define PROBE_STEP 2e-3

void ss_onset_opts_default(ss_onset_opts *o) {
  memset(o, 0, sizeof *o);
  o->from1 = o->to1 = NAN;
  o->margin = 0.05;
  o->margin_max = 0.3;
  ss_cycle_branch_opts_default(&o->branch);
  o->branch.ds_max = 0.2;
  o->branch.max_points = 600;
  o->threads = 0;
  o->probes = PROBES;
  o->stop = NULL;
}

void ss_onset_free(ss_onset *o) {
  if (!o) return;
  free(o->pt);
  o->pt = NULL;
  o->n = 0;
}

static void row_clear(ss_onset_point *r, double x2) {
  memset(r, 0, sizeof *r);
  r->x2 = x2;
  r->hopf = r->hopf_freq = r->stable_min = r->stable_period = r->fold = r->fold_period = NAN;
  r->band = r->stick_min = r->stick_period = r->slide_lo = r->slide_hi = NAN;
  r->onset_at = r->probe_at = r->probe_w1_min = r->probe_w1_max = NAN;
  r->periodic_from = r->periodic_period = r->probe_to = NAN;
  r->probe_n = 0;
  r->onset = SS_ONSET_UNKNOWN;
  r->subcritical = -1;
  r->stable_kind = r->stick_kind = r->slide_kind = -1;
}

/* The lowest point where a forward-slip branch of the steady states loses
 * stability to a complex pair as p1 increases. */
static int find_hopf(const ss_params *p, const ss_param_info *p1, double from1, double to1,
                     const volatile sig_atomic_t *stop, double *x, double *freq, ss_error *err) {
  ss_branch_opts bo;
  ss_branch_opts_default(&bo);
  bo.stop = stop;
  ss_branches B;
  int rc = ss_branch_steady(p, p1, from1, to1, &bo, &B, err);
  *x = NAN;
  for (int i = 0; !rc && i < B.nsp; i++) {
    const ss_branch_special *q = &B.sp[i];
    if (q->kind != SS_SP_HOPF || !q->destabilising || B.b[q->branch].dir < 0) continue;
    if (isnan(*x) || q->x < *x) *x = q->x, *freq = q->freq;
  }
  ss_branches_free(&B);
  if (!rc && isnan(*x))
    rc = ss_error_set(err, SS_ENOTFOUND, "no Hopf point of the steady state for %s in %g .. %g",
                      p1->name, from1, to1);
  return rc;
}

static int stable_pt(const ss_cycle_point *q) { return q->stability == SS_STAB_STABLE; }
static int sticks_pt(const ss_cycle_point *q) { return q->nstick[0] || q->nstick[1]; }

/* The special point located between points i-1 and i of b that changes the
 * cycles' stability (events = 0: any kind but an event change) or their
 * sticking (events = 1); NULL when none was located there. */
static const ss_cycle_special *between(const ss_cycle_branch *b, size_t i, int events) {
  for (int k = 0; k < b->nspecial; k++) {
    const ss_cycle_special *sp = &b->special[k];
    if (sp->point == i && (sp->kind == SS_CP_EVENTS) == events) return sp;
  }
  return NULL;
}

/* The lowest fold, the lowest stable cycle, the lowest stable stick-slip
 * cycle and the lowest interval of stable cycles without stick of branch b,
 * where lower than what out holds.  from_hopf: b starts at the Hopf point
 * lamH (a stable first point: the Hopf point bounds it).  *slide_last (may
 * be NULL) receives the index of the highest point of the interval without
 * stick that out holds, when b gave it. */
static void scan(const ss_cycle_branch *bp, int from_hopf, double lamH, ss_onset_point *out,
                 int *slide_last) {
  const ss_cycle_branch b = *bp;
  /* the lowest fold; the lowest end of a stable part of the branch */
  for (int i = 0; i < b.nspecial; i++) {
    const ss_cycle_special *sp = &b.special[i];
    if (sp->kind == SS_CP_FOLD && (isnan(out->fold) || sp->lambda < out->fold))
      out->fold = sp->lambda, out->fold_period = sp->period;
  }
  double best = isnan(out->stable_min) ? INFINITY : out->stable_min;
  int kind = -1;
  double per = NAN;
  const ss_cycle_point *at = NULL;
  if (from_hopf && b.n && b.pt[0].stability == SS_STAB_STABLE) /* a stable small cycle */
    best = lamH, kind = 0, per = b.pt[0].period, at = &b.pt[0];
  for (int i = 0; i < b.nspecial; i++) {
    const ss_cycle_special *sp = &b.special[i];
    if (sp->kind == SS_CP_EVENTS || sp->point < 1 || sp->point >= b.n) continue;
    const ss_cycle_point *A = &b.pt[sp->point - 1], *B = &b.pt[sp->point];
    int sa = A->stability == SS_STAB_STABLE, sb = B->stability == SS_STAB_STABLE;
    if (sa == sb || sp->lambda >= best) continue;
    best = sp->lambda, kind = sp->kind, per = sp->period, at = sa ? A : B;
  }
  /* a stable point below every located change (none located there) */
  for (size_t i = 0; i < b.n; i++)
    if (b.pt[i].stability == SS_STAB_STABLE && b.pt[i].lambda < best)
      best = b.pt[i].lambda, kind = -1, per = b.pt[i].period, at = &b.pt[i];
  /* the lowest stable cycle that sticks: a stable sticking point, a
   * stability change with a sticking stable side, or on a stable part the
   * event change where sticking starts */
  double sbest = isnan(out->stick_min) ? INFINITY : out->stick_min;
  for (size_t i = 0; i < b.n; i++)
    if (stable_pt(&b.pt[i]) && sticks_pt(&b.pt[i]) && b.pt[i].lambda < sbest)
      sbest = b.pt[i].lambda, out->stick_kind = -1, out->stick_period = b.pt[i].period;
  for (int i = 0; i < b.nspecial; i++) {
    const ss_cycle_special *sp = &b.special[i];
    if (sp->point < 1 || sp->point >= b.n) continue;
    const ss_cycle_point *A = &b.pt[sp->point - 1], *B = &b.pt[sp->point];
    int sa = stable_pt(A), sb = stable_pt(B), ka = sticks_pt(A), kb = sticks_pt(B);
    int hit = sp->kind == SS_CP_EVENTS ? sa && sb && ka != kb : sa != sb && (sa ? ka : kb);
    if (hit && sp->lambda < sbest)
      sbest = sp->lambda, out->stick_kind = sp->kind, out->stick_period = sp->period;
  }
  if (isfinite(sbest)) out->stick_min = sbest;
  /* the stable cycles without stick: each run of such points, its ends the
   * located changes on either side (the Hopf point for the first point of a
   * branch from it); the run with the lowest end */
  for (size_t i = 0; i < b.n;) {
    if (!stable_pt(&b.pt[i]) || sticks_pt(&b.pt[i])) {
      i++;
      continue;
    }
    size_t j = i;
    while (j + 1 < b.n && stable_pt(&b.pt[j + 1]) && !sticks_pt(&b.pt[j + 1])) j++;
    double lo, hi;
    int hk = -1;
    if (i == 0) {
      lo = from_hopf ? lamH : b.pt[0].lambda;
    } else {
      const ss_cycle_special *sp = between(&b, i, stable_pt(&b.pt[i - 1]));
      lo = sp ? sp->lambda : b.pt[i].lambda;
    }
    if (j + 1 >= b.n) {
      hi = b.pt[j].lambda;
    } else {
      const ss_cycle_special *sp = between(&b, j + 1, stable_pt(&b.pt[j + 1]));
      hi = sp ? sp->lambda : b.pt[j].lambda;
      hk = sp ? sp->kind : -1;
    }
    if (isnan(out->slide_lo) || fmin(lo, hi) < out->slide_lo) {
      out->slide_lo = fmin(lo, hi), out->slide_hi = fmax(lo, hi), out->slide_kind = hk;
      if (slide_last) *slide_last = (int)j;
    }
    i = j + 1;
  }
  if (isfinite(best) && at) {
    out->stable_min = best;
    out->stable_kind = kind;
    out->stable_period = per;
    out->stable_sticks[0] = at->nstick[0], out->stable_sticks[1] = at->nstick[1];
  }
}

/* How stick-slip begins where the drive's last stable state below it ends
 * (onset_at): SS_ONSET_CYCLE when the branch has a stable stick-slip cycle
 * there; else the attractors at onset_at + k * PROBE_STEP |onset_at| (k = 1,
 * 2, ...), each from the previous one's end (the first from `from`, NULL:
 * eq 19), until two in a row are stable stick-slip cycles of one family
 * (periods within PERIOD_SAME): periodic stick-slip from the first of them.
 * Below that the motion is irregular when a probe is irregular or when the
 * probes reach stable cycles that do not continue from one value to the next
 * (long stick phases, periods jumping: the windows of an irregular motion);
 * else the onset is what the first probe reached.  probe_w1_* span w1 over
 * the probes below periodic stick-slip. */
#define PERIOD_SAME 0.1
/* Returns the probes done; `halt` (>= 0) stops it after that many, as a stop
 * at the next one would. */
static int probe_onset(const ss_params *p, const ss_param_info *p1, const ss_sim_state *from,
                       int probes, int halt, const volatile sig_atomic_t *stop,
                       ss_onset_point *out) {
  double x = out->onset_at;
  if (isfinite(out->stick_min) && out->stick_min <= x + 1e-9 * fabs(x)) {
    out->onset = SS_ONSET_CYCLE;
    return 0;
  }
  int done = 0;
  ss_attractor_opts ao;
  ss_attractor_opts_default(&ao);
  double dx = PROBE_STEP * fmax(fabs(x), 1), prev_T = NAN, prev_x = NAN;
  double w_lo = INFINITY, w_hi = -INFINITY, pw_lo = NAN, pw_hi = NAN;
  int irregular = 0, first = SS_ONSET_UNKNOWN, n = 0;
  ss_sim_state s;
  for (int k = 1; k <= probes; k++) {
    ss_params q = *p;
    double xk = x + k * dx;
    if (halt >= 0 && k > halt) break;
    if (ss_param_set(&q, p1, xk, NULL)) break;
    ss_attractor a;
    ss_error e;
    if (ss_attractor_find(&q, from, &ao, stop, &a, &e) != SS_OK || a.kind == SS_ATT_FAILED ||
        a.kind == SS_ATT_NONE)
      break;
    done = k;
    out->probe_to = xk;
    n++;
    int sticks = a.nstick[0] || a.nstick[1], cyc = a.kind == SS_ATT_CYCLE && sticks;
    if (k == 1) {
      out->probe_at = xk;
      first = a.kind == SS_ATT_IRREGULAR   ? SS_ONSET_IRREGULAR
              : a.kind == SS_ATT_STEADY    ? SS_ONSET_STEADY
              : a.kind == SS_ATT_UNSETTLED ? SS_ONSET_UNSETTLED
              : sticks                     ? SS_ONSET_OTHER
                                           : SS_ONSET_SLIDING;
    }
    irregular |= a.kind == SS_ATT_IRREGULAR;
    if (cyc && fabs(a.period - prev_T) <= PERIOD_SAME * prev_T) {
      out->periodic_from = prev_x, out->periodic_period = prev_T;
      n -= 2; /* the two of the family */
      break;
    }
    /* w1 over the probes so far, but for the last (it may start the family) */
    w_lo = fmin(w_lo, pw_lo), w_hi = fmax(w_hi, pw_hi);
    pw_lo = a.w1_min, pw_hi = a.w1_max;
    prev_T = cyc ? a.period : NAN, prev_x = xk;
    if (a.kind == SS_ATT_STEADY) break;
    s = a.end;
    s.t = 0;
    from = &s;
  }
  if (isnan(out->periodic_from)) w_lo = fmin(w_lo, pw_lo), w_hi = fmax(w_hi, pw_hi);
  if (n > 0) out->probe_w1_min = w_lo, out->probe_w1_max = w_hi;
  out->probe_n = n;
  /* cycles that do not continue into each other below the periodic stick-slip */
  out->onset = irregular || (first == SS_ONSET_OTHER && n >= 2) ? SS_ONSET_IRREGULAR : first;
  return done;
}

static int onset_at(const ss_params *p, const ss_param_info *p1, const ss_onset_opts *opt,
                    ss_onset_point *out, ss_cycle_branch *branch, ss_error *err);

void ss_onset_halt_format(const ss_onset_halt *h, char *buf, size_t size) {
  switch (h->stage) {
  case SS_OH_NONE: snprintf(buf, size, "none"); break;
  case SS_OH_BRANCH: snprintf(buf, size, "%zu", h->cycles); break;
  case SS_OH_MORE: snprintf(buf, size, "%zu+%zu", h->cycles, h->more); break;
  case SS_OH_PROBES:
    if (h->more) snprintf(buf, size, "%zu+%zup%d", h->cycles, h->more, h->probes);
    else snprintf(buf, size, "%zup%d", h->cycles, h->probes);
    break;
  default: snprintf(buf, size, "all");
  }
}

int ss_onset_halt_parse(const char *t, ss_onset_halt *h) {
  memset(h, 0, sizeof *h);
  if (strcmp(t, "all") == 0) return h->stage = SS_OH_ALL, 0;
  if (strcmp(t, "none") == 0) return h->stage = SS_OH_NONE, 0;
  char *e;
  if (!(*t >= '0' && *t <= '9')) return -1;
  unsigned long long a = strtoull(t, &e, 10), b = 0, k = 0;
  h->stage = SS_OH_BRANCH;
  if (*e == '+') {
    if (!(e[1] >= '0' && e[1] <= '9')) return -1;
    b = strtoull(e + 1, &e, 10);
    h->stage = SS_OH_MORE;
  }
  if (*e == 'p') {
    if (!(e[1] >= '0' && e[1] <= '9')) return -1;
    k = strtoull(e + 1, &e, 10);
    if (k > 1000) return -1;
    h->stage = SS_OH_PROBES;
  }
  if (*e || a > 100000 || b > 100000) return -1;
  h->cycles = (size_t)a, h->more = (size_t)b, h->probes = (int)k;
  return 0;
}

int ss_onset_at(const ss_params *p, const ss_param_info *p1, const ss_onset_opts *opt,
                ss_onset_point *out, ss_cycle_branch *branch, ss_error *err) {
  ss_error e = {0, ""};
  int rc = onset_at(p, p1, opt, out, branch, &e);
  out->x2 = NAN;
  if (rc) {
    out->status = rc;
    snprintf(out->msg, sizeof out->msg, "%s", e.msg);
    if (err) *err = e;
  }
  return rc;
}

/* A row stopped after its Hopf point, before the first cycle of its branch. */
static int at_hopf_stopped(ss_onset_point *out, const ss_param_info *p1, ss_error *err) {
  out->subcritical = -1;
  out->halt = (ss_onset_halt){SS_OH_BRANCH, 0, 0, 0};
  return ss_error_set(err, SS_EINTR, "stopped at the Hopf point %s = %.6g, before the first cycle "
                      "of its branch", p1->name, out->hopf);
}

static int onset_at(const ss_params *p, const ss_param_info *p1, const ss_onset_opts *opt,
                    ss_onset_point *out, ss_cycle_branch *branch, ss_error *err) {
  ss_onset_opts o;
  if (opt) o = *opt; else ss_onset_opts_default(&o);
  row_clear(out, NAN);
  if (branch) memset(branch, 0, sizeof *branch);
  int rc0 = ss_params_need_plain(p, "the onset of stick-slip", err);
  if (rc0) return rc0;
  double x1 = ss_param_get(p, p1);
  double from1 = isnan(o.from1) ? (x1 > 0 ? 0.5 * x1 : 2 * x1) : o.from1;
  double to1 = isnan(o.to1) ? (x1 > 0 ? 2 * x1 : 0.5 * x1) : o.to1;
  if (from1 < p1->min) from1 = p1->min;
  if (to1 > p1->max) to1 = p1->max;
  if (!(from1 < to1) || !(o.margin > 0))
    return ss_error_set(err, SS_EINVAL, "onset: %s range %g .. %g, margin %g: expected FROM < TO "
                        "and a positive margin", p1->name, from1, to1, o.margin);
  const ss_onset_halt *h = o.halt;
  if (h && h->stage == SS_OH_NONE) { /* a replay: stopped before anything */
    out->halt.stage = SS_OH_NONE;
    return ss_error_set(err, SS_EINTR, "not computed (stopped)");
  }
  int rc = find_hopf(p, p1, from1, to1, o.stop, &out->hopf, &out->hopf_freq, err);
  if (rc == SS_EINTR) {
    out->hopf = out->hopf_freq = NAN;
    out->halt.stage = SS_OH_NONE;
    return ss_error_set(err, SS_EINTR, "not computed (stopped)");
  }
  if (rc) return rc;
  double lamH = out->hopf, lam_small = NAN;
  ss_orbit small;
  int sub = -1;
  /* farther from the Hopf point when no small cycle is found close to it (a
   * nearly degenerate Hopf point, whose cycle grows like the fourth root) */
  double off = -1.3e-4 * fmax(fabs(lamH), 1);
  for (int k = 0; k < 3; k++, off *= 5) {
    rc = ss_orbit_from_hopf(p, p1, lamH, off, o.stop, &small, &lam_small, &sub, err);
    if (rc != SS_ENOTFOUND) break;
    if (k < 2) ss_orbit_free(&small);
  }
  ss_params q = *p;
  ss_cycle_branch_opts bo = o.branch;
  double to = lamH + o.margin * fabs(lamH);
  if (to > p1->max) to = p1->max;
  if (rc == SS_ENOTFOUND) {
    /* no small cycle found (shooting stalls beside a nearly degenerate Hopf
     * point): the cycle the transient reaches above the Hopf point instead,
     * followed down (through its stability changes and folds) until lost */
    ss_orbit_free(&small);
    ss_param_set(&q, p1, to, NULL);
    rc = ss_orbit_find(&q, NULL, NULL, o.stop, &small, err);
    if (rc == SS_EINTR) {
      ss_orbit_free(&small);
      return at_hopf_stopped(out, p1, err);
    }
    if (!rc && small.verdict != SS_ORBIT_CYCLE)
      rc = ss_error_set(err, SS_ENOTFOUND, "no small cycle near the Hopf point %s = %g, and the "
                        "transient at %g settles to no cycle", p1->name, lamH, to);
    if (rc) {
      ss_orbit_free(&small);
      return rc;
    }
    bo.dir = -1;
    to = fmax(p1->min, lamH - 0.5 * fabs(lamH));
    sub = -1;
  } else if (rc) {
    ss_orbit_free(&small);
    return rc == SS_EINTR ? at_hopf_stopped(out, p1, err) : rc;
  } else {
    ss_param_set(&q, p1, lam_small, NULL);
    bo.dir = lam_small < lamH ? -1 : 1;
  }
  if (h && h->stage == SS_OH_BRANCH && h->cycles == 0) { /* a replay: stopped here */
    ss_orbit_free(&small);
    return at_hopf_stopped(out, p1, err);
  }
  out->subcritical = sub;
  ss_cycle_branch b;
  bo.stop_after = h && h->stage == SS_OH_BRANCH ? h->cycles : 0;
  rc = ss_cycle_continue(&q, p1, to, &small, &bo, o.stop, &b, err);
  int k_per = small.k;
  ss_orbit_free(&small);
  if (rc == SS_EINTR && b.n == 0) {
    ss_cycle_branch_free(&b);
    return at_hopf_stopped(out, p1, err);
  }
  if (rc && !(rc == SS_EINTR && b.n > 0)) {
    ss_cycle_branch_free(&b);
    return rc;
  }
  /* stopped (Ctrl-C): the points computed so far make the row, a partial one */
  if (rc) out->halt = (ss_onset_halt){SS_OH_BRANCH, b.n, 0, 0};
  out->st = b.st;
  out->npoints = b.n;
  out->reached = rc ? 0 : b.reached;
  snprintf(out->end, sizeof out->end, "%s", b.end);
  int slide_last = -1;
  scan(&b, sub >= 0, lamH, out, &slide_last);
  if (rc) {
    if (isfinite(out->stick_min)) out->band = lamH - out->stick_min;
    if (branch) *branch = b;
    else ss_cycle_branch_free(&b);
    return rc;
  }
  /* no stable stick-slip cycle up to the margin: the branch followed on, up
   * to margin_max above the Hopf point */
  if (isnan(out->stick_min) && b.reached && b.n && o.margin_max > o.margin) {
    const ss_cycle_point *L = &b.pt[b.n - 1];
    ss_params q2 = *p;
    ss_param_set(&q2, p1, L->lambda, NULL);
    ss_orbit o2;
    ss_error e2;
    int halt_more = h && h->stage == SS_OH_MORE, called = !(halt_more && h->more == 0);
    int shot = called ? ss_orbit_shoot(&q2, &L->x0, &b.section, k_per, NULL, o.stop, &o2, &e2)
                      : SS_EINTR;
    if (shot == SS_EINTR || (o.stop && *o.stop)) { /* stopped before its first cycle */
      if (called) ss_orbit_free(&o2);
      if (isfinite(out->stick_min)) out->band = lamH - out->stick_min;
      out->halt = (ss_onset_halt){SS_OH_MORE, b.n, 0, 0};
      if (branch) *branch = b;
      else ss_cycle_branch_free(&b);
      return ss_error_set(err, SS_EINTR, "stopped after its branch of %zu cycles, before it was "
                          "followed on", out->npoints);
    }
    if (shot == SS_OK && o2.verdict == SS_ORBIT_CYCLE) {
      ss_cycle_branch b2;
      ss_cycle_branch_opts bo2 = o.branch;
      bo2.dir = 1;
      bo2.stop_after = halt_more ? h->more : 0;
      double to2 = fmin(p1->max, lamH + o.margin_max * fabs(lamH));
      int rc2 = ss_cycle_continue(&q2, p1, to2, &o2, &bo2, o.stop, &b2, &e2);
      if (rc2 == SS_EINTR && b2.n == 0) {
        ss_cycle_branch_free(&b2);
        ss_orbit_free(&o2);
        if (isfinite(out->stick_min)) out->band = lamH - out->stick_min;
        out->halt = (ss_onset_halt){SS_OH_MORE, b.n, 0, 0};
        if (branch) *branch = b;
        else ss_cycle_branch_free(&b);
        return ss_error_set(err, SS_EINTR, "stopped after its branch of %zu cycles, before it "
                            "was followed on", out->npoints);
      }
      if (rc2 == SS_EINTR) out->halt = (ss_onset_halt){SS_OH_MORE, b.n, b2.n, 0};
      if (rc2 == SS_OK || rc2 == SS_EINTR) { /* stopped: the points so far, partial */
        int lo_before = isnan(out->slide_lo) ? 0 : 1;
        double slo = out->slide_lo;
        scan(&b2, 0, lamH, out, NULL);
        if (!lo_before ? !isnan(out->slide_lo) : out->slide_lo != slo) slide_last = -1;
        out->npoints += b2.n;
        out->reached = rc2 ? 0 : b2.reached;
        snprintf(out->end, sizeof out->end, "%s", b2.end);
        out->st.steps += b2.st.steps, out->st.rhs_evals += b2.st.rhs_evals;
      }
      ss_cycle_branch_free(&b2);
      if (rc2 == SS_EINTR) {
        if (isfinite(out->stick_min)) out->band = lamH - out->stick_min;
        ss_orbit_free(&o2);
        if (err) *err = e2;
        if (branch) *branch = b;
        else ss_cycle_branch_free(&b);
        return SS_EINTR;
      }
    }
    ss_orbit_free(&o2);
  }
  if (isfinite(out->stick_min)) out->band = lamH - out->stick_min;
  /* where the last stable state below stick-slip ends: the stable
   * oscillation without stick that is there at the Hopf point (unless it
   * turns into stick-slip itself), else rolling at the Hopf point */
  ss_sim_state from;
  const ss_sim_state *fp = NULL;
  out->onset_at = lamH;
  if (isfinite(out->slide_lo) && out->slide_lo <= lamH + 1e-9 * fabs(lamH) &&
      out->slide_hi > lamH && out->slide_kind != SS_CP_EVENTS) {
    out->onset_at = out->slide_hi;
    if (slide_last >= 0) {
      from = b.pt[slide_last].x0;
      from.t = 0;
      fp = &from;
    }
  }
  int probed = probe_onset(p, p1, fp, o.probes, h && h->stage == SS_OH_PROBES ? h->probes : -1,
                           o.stop, out);
  if ((o.stop && *o.stop) || (h && h->stage == SS_OH_PROBES)) { /* stopped while probing */
    out->halt = (ss_onset_halt){SS_OH_PROBES, b.n, out->npoints - b.n, probed};
    if (branch) *branch = b;
    else ss_cycle_branch_free(&b);
    return ss_error_set(err, SS_EINTR, "stopped while probing above %s = %.6g, after %d of %d "
                        "probes", p1->name, out->onset_at, probed, o.probes);
  }
  out->status = SS_OK;
  if (branch) *branch = b;
  else ss_cycle_branch_free(&b);
  return SS_OK;
}

/* ---- the rows on a pool of threads ------------------------------------------------ */

typedef struct onset_job {
  const ss_params *p;
  const ss_param_info *p1, *p2;
  double from2, to2;
  int n2;
  const ss_onset_opts *o;
  ss_onset *out;
} onset_job;

static int onset_task(void *ctx, size_t i) {
  const onset_job *J = ctx;
  double x2 = J->n2 == 1 ? J->from2 : J->from2 + (J->to2 - J->from2) * (int)i / (J->n2 - 1);
  ss_params q = *J->p;
  ss_onset_point *r = &J->out->pt[i];
  ss_error e = {0, ""};
  if (ss_param_set(&q, J->p2, x2, &e)) {
    row_clear(r, x2);
    r->status = SS_EINVAL;
    snprintf(r->msg, sizeof r->msg, "%s", e.msg);
    return 0;
  }
  ss_onset_opts o = *J->o;
  if (o.halt) o.halt = &J->o->halt[i];
  ss_onset_at(&q, J->p1, &o, r, NULL, &e);
  r->x2 = x2;
  return 1;
}

int ss_onset_curve(const ss_params *p, const ss_param_info *p1, const ss_param_info *p2,
                   double from2, double to2, int n2, const ss_onset_opts *opt, ss_onset *out,
                   ss_error *err) {
  ss_onset_opts o;
  if (opt) o = *opt; else ss_onset_opts_default(&o);
  memset(out, 0, sizeof *out);
  int rc0 = ss_params_need_plain(p, "the onset of stick-slip", err);
  if (rc0) return rc0;
  if (!p1 || !p2 || p1 == p2 || (p1->flags & (SS_PF_INT | SS_PF_ENUM)) ||
      (p2->flags & (SS_PF_INT | SS_PF_ENUM)))
    return ss_error_set(err, SS_EINVAL, "onset: two different real-valued parameters needed");
  if (n2 < 1 || n2 > 10000 || !isfinite(from2) || !isfinite(to2) || (n2 > 1 && !(from2 < to2)))
    return ss_error_set(err, SS_EINVAL, "onset: %s from %g to %g in %d values: expected FROM < TO "
                        "and 1 .. 10000 values", p2->name, from2, to2, n2);
  ss_params t = *p;
  if (ss_param_set(&t, p2, from2, err) || ss_param_set(&t, p2, to2, err)) return SS_EINVAL;
  out->p1 = p1, out->p2 = p2;
  out->pt = calloc((size_t)n2, sizeof *out->pt);
  if (!out->pt) return ss_error_set(err, SS_ENOMEM, "onset: out of memory");
  out->n = n2;
  for (int i = 0; i < n2; i++) {
    row_clear(&out->pt[i], n2 == 1 ? from2 : from2 + (to2 - from2) * i / (n2 - 1));
    out->pt[i].status = SS_EINTR;
    out->pt[i].halt.stage = SS_OH_NONE;
    snprintf(out->pt[i].msg, sizeof out->pt[i].msg, "not computed (stopped)");
  }
  onset_job job = {p, p1, p2, from2, to2, n2, &o, out};
  ssi_pool_spec ps = {.n = (size_t)n2, .threads = o.threads, .task = onset_task, .ctx = &job,
                      .stop = o.stop, .progress = o.progress, .user = o.user};
  ssi_parallel_for(&ps);
  for (int i = 0; i < n2; i++) {
    const ss_stats *a = &out->pt[i].st;
    out->st.steps += a->steps, out->st.rhs_evals += a->rhs_evals, out->st.events += a->events;
    out->st.jac_evals += a->jac_evals, out->st.restarts += a->restarts;
  }
  if (o.stop && *o.stop) return ss_error_set(err, SS_EINTR, "onset: stopped; the rows done are kept");
  return SS_OK;
}

/* The continued Hopf curve closest to the rows' Hopf points (analysis.h). */
int ss_onset_hopf_curve(const ss_onset *O, const ss_bif2 *H) {
  int best = -1;
  double bd = INFINITY;
  for (int k = 0; k < H->ncurves; k++) {
    const ss_curve2 *c = &H->curves[k];
    if (c->kind != SS_SP_HOPF || c->n < 2) continue;
    double d = 0;
    int m = 0;
    for (int i = 0; i < O->n; i++) {
      if (isnan(O->pt[i].hopf)) continue;
      double near = INFINITY;
      for (size_t j = 0; j < c->n; j++)
        near = fmin(near, fabs(c->pt[j].x1 - O->pt[i].hopf) +
                              fabs(c->pt[j].x2 - O->pt[i].x2) * 1e-9);
      d += near, m++;
    }
    if (m && d / m < bd) bd = d / m, best = k;
  }
  return best;
}

/* ---- the row in words --------------------------------------------------------------- */

const char *ss_onset_kind_name(int k) {
  switch (k) {
  case SS_ONSET_CYCLE: return "stick-slip cycle";
  case SS_ONSET_IRREGULAR: return "irregular";
  case SS_ONSET_OTHER: return "cycle off the branch";
  case SS_ONSET_SLIDING: return "cycle without stick";
  case SS_ONSET_STEADY: return "steady";
  case SS_ONSET_UNSETTLED: return "unsettled";
  default: return "unknown";
  }
}

/* What bounds a stable part: a located special point's kind, 0 the Hopf
 * point, -1 the branch's last point. */
static const char *bound_words(int k) {
  switch (k) {
  case 0: return "the Hopf point";
  case SS_CP_FOLD: return "a fold of cycles";
  case SS_CP_STAB_REAL: return "a branch point";
  case SS_CP_PD: return "a period doubling";
  case SS_CP_NS: return "a Neimark-Sacker point";
  case SS_CP_EVENTS: return "where it starts sticking";
  default: return "the last cycle computed";
  }
}

void ss_onset_describe(const ss_onset_point *r, const ss_param_info *p1, char *buf, size_t size) {
  ss_sbuf b = SS_SBUF_INIT;
  const char *n = p1->name, *u = p1->unit, *sp = *u ? " " : "";
  if (r->status != SS_OK) {
    ss_sb_printf(&b, "no result: %s", r->msg);
  } else {
    if (isfinite(r->slide_lo)) {
      if (r->slide_lo == r->hopf)
        ss_sb_printf(&b, "the cycle born at the Hopf point never sticks there: an oscillation of "
                         "the sliding drive, stable from %s = %.2f to %.2f%s%s (%s); ",
                     n, r->slide_lo, r->slide_hi, sp, u, bound_words(r->slide_kind));
      else
        ss_sb_printf(&b, "a cycle without stick (an oscillation of the sliding drive) is stable "
                         "from %s = %.2f to %.2f%s%s; ", n, r->slide_lo, r->slide_hi, sp, u);
    }
    double X = r->onset_at;
    switch (r->onset) {
    case SS_ONSET_CYCLE:
      ss_sb_printf(&b, "stick-slip begins as a stable cycle: stable stick-slip cycles from %s = "
                       "%.2f%s%s (%s), ", n, r->stick_min, sp, u, bound_words(r->stick_kind));
      if (r->band > 0)
        ss_sb_printf(&b, "below the Hopf point: stable rolling and stable stick-slip coexist over "
                         "a band of %.1f%s%s", r->band, sp, u);
      else
        ss_sb_printf(&b, "not below the Hopf point: no hysteresis band");
      break;
    case SS_ONSET_IRREGULAR:
      ss_sb_printf(&b, "above %s = %.2f%s%s the drive sticks and slips irregularly (probed from "
                       "%.2f%s%s: w1 %.4f .. %.4f rad/s, no cycle that lasts from one value to "
                       "the next)", n, X, sp, u, r->probe_at, sp, u, r->probe_w1_min,
                   r->probe_w1_max);
      break;
    case SS_ONSET_OTHER:
      ss_sb_printf(&b, "above %s = %.2f%s%s the drive reaches a stable stick-slip cycle of "
                       "another branch (at %.2f%s%s)", n, X, sp, u, r->probe_at, sp, u);
      break;
    case SS_ONSET_SLIDING:
      ss_sb_printf(&b, "above %s = %.2f%s%s the drive reaches a stable cycle without stick of "
                       "another branch (at %.2f%s%s)", n, X, sp, u, r->probe_at, sp, u);
      break;
    case SS_ONSET_STEADY:
      ss_sb_printf(&b, "above %s = %.2f%s%s the motion settles to a steady state (at %.2f%s%s)",
                   n, X, sp, u, r->probe_at, sp, u);
      break;
    case SS_ONSET_UNSETTLED:
      ss_sb_printf(&b, "above %s = %.2f%s%s a small motion still drifts after the transients "
                       "(at %.2f%s%s)", n, X, sp, u, r->probe_at, sp, u);
      break;
    default:
      ss_sb_printf(&b, "what the drive does above %s = %.2f%s%s was not determined", n, X, sp, u);
      break;
    }
    if (r->onset != SS_ONSET_CYCLE && r->onset != SS_ONSET_UNKNOWN) {
      if (isfinite(r->periodic_from))
        ss_sb_printf(&b, "; periodic stick-slip from about %.2f%s%s (a stable cycle of %.4g s)",
                     r->periodic_from, sp, u, r->periodic_period);
      else
        ss_sb_printf(&b, "; no periodic stick-slip up to %.2f%s%s", r->probe_to, sp, u);
      if (isfinite(r->stick_min))
        ss_sb_printf(&b, "; the branch's own stick-slip cycles are stable from %.2f%s%s (band "
                         "%.1f%s%s)", r->stick_min, sp, u, r->band, sp, u);
      else
        ss_sb_printf(&b, "; the branch has no stable stick-slip cycle, so no hysteresis band");
    }
  }
  snprintf(buf, size, "%s", ss_sb_str(&b) ? ss_sb_str(&b) : "");
  ss_sb_free(&b);
}

/* ---- the onset from the curves (bif2.h, section 3g) ------------------------------------ */

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void ss_onset_chart_free(ss_onset_chart *c) {
  if (!c) return;
  ss_onset_free(&c->rows);
  if (c->have_lpc) ss_c2c_free(&c->lpc);
  if (c->have_ns) ss_c2c_free(&c->ns);
  c->have_lpc = c->have_ns = 0;
}

typedef struct chart_curve_job {
  const ss_params *p;
  const ss_param_info *p1, *p2;
  int kind;
  const ss_cycle_branch *b;
  const ss_cycle_special *sp;
  ss_c2c_opts co;
  ss_c2c_curve *out;
  int rc;
  ss_error err;
} chart_curve_job;

static void *chart_curve(void *arg) {
  chart_curve_job *j = arg;
  const ss_cycle_point *A = &j->b->pt[j->sp->point - 1], *B = &j->b->pt[j->sp->point];
  const ss_cycle_point *c = fabs(A->lambda - j->sp->lambda) < fabs(B->lambda - j->sp->lambda) ? A : B;
  ss_params q = *j->p;
  ss_param_set(&q, j->p1, c->lambda, NULL);
  j->rc = ss_c2c_continue(&q, j->p1, j->p2, j->kind, &c->x0, &j->b->section, 1, j->sp->lambda,
                          &j->co, j->out, &j->err);
  return NULL;
}

typedef struct chart_row_job {
  const ss_params *p;
  const ss_param_info *p1, *p2;
  const ss_onset_opts *o;
  const ss_c2c_opts *co;
  ss_onset_chart *out;
  double from2, to2;
  int n2;
} chart_row_job;

/* A row of the chart not computed (not started, or stopped in its Hopf search). */
static void row_not_computed(ss_onset_point *r, double x2) {
  row_clear(r, x2);
  r->status = SS_EINTR;
  r->halt.stage = SS_OH_NONE;
  snprintf(r->msg, sizeof r->msg, "not computed (stopped)");
}

/* The Hopf point of row q and its criticality (as onset_at: the small cycle beside it). */
static int chart_hopf(const ss_params *q, const ss_param_info *p1, const ss_onset_opts *o,
                      ss_onset_point *r, ss_error *err) {
  double x1 = ss_param_get(q, p1);
  double from1 = isnan(o->from1) ? (x1 > 0 ? 0.5 * x1 : 2 * x1) : o->from1;
  double to1 = isnan(o->to1) ? (x1 > 0 ? 2 * x1 : 0.5 * x1) : o->to1;
  from1 = fmax(from1, p1->min), to1 = fmin(to1, p1->max);
  int rc = find_hopf(q, p1, from1, to1, o->stop, &r->hopf, &r->hopf_freq, err);
  if (rc) return rc;
  double off = -1.3e-4 * fmax(fabs(r->hopf), 1), lam;
  ss_orbit small;
  int sub = -1;
  for (int k = 0; k < 3; k++, off *= 5) {
    ss_error e;
    rc = ss_orbit_from_hopf(q, p1, r->hopf, off, o->stop, &small, &lam, &sub, &e);
    ss_orbit_free(&small);
    if (rc != SS_ENOTFOUND) break;
  }
  r->subcritical = rc == SS_OK ? sub : -1;
  return rc == SS_EINTR ? ss_error_set(err, SS_EINTR, "stopped") : SS_OK;
}

static int chart_row(void *ctx, size_t i) {
  const chart_row_job *J = ctx;
  ss_onset_chart *C = J->out;
  ss_onset_point *r = &C->rows.pt[i];
  double x2 = J->n2 == 1 ? J->from2 : J->from2 + (J->to2 - J->from2) * (int)i / (J->n2 - 1);
  const ss_onset_halt *h = J->o->halt ? &J->o->halt[i] : NULL;
  if (h && h->stage == SS_OH_NONE) return 0; /* a replay: not computed then */
  row_clear(r, x2);
  ss_params q = *J->p;
  ss_error e = {0, ""};
  int rc = ss_param_set(&q, J->p2, x2, &e);
  if (!rc) rc = chart_hopf(&q, J->p1, J->o, r, &e);
  if (rc == SS_EINTR) { /* stopped in its Hopf search: nothing of it kept */
    row_not_computed(r, x2);
    return 0;
  }
  if (rc) {
    r->status = rc;
    snprintf(r->msg, sizeof r->msg, "%s", e.msg);
    return 1;
  }
  ss_c2c_opts co = *J->co;
  co.threads = 1;
  co.stop = J->o->stop;
  ss_c2c_point at;
  double v;
  if (C->have_lpc && ss_c2c_at(J->p, &C->lpc, x2, r->hopf, &co, &v, &at, &e) == SS_OK)
    r->fold = v, r->fold_period = at.period, r->npoints += C->lpc.n;
  int ns_here = 0;
  if (C->have_ns && ss_c2c_at(J->p, &C->ns, x2, r->hopf, &co, &v, &at, &e) == SS_OK) {
    r->stick_min = v, r->stick_kind = SS_CP_NS, r->stick_period = at.period;
    r->stable_sticks[0] = at.nstick[0], r->stable_sticks[1] = at.nstick[1];
    r->npoints += C->ns.n;
    ns_here = 1;
  }
  if (!ns_here && !isnan(C->r1_x2) && (x2 - C->r1_x2) * C->r1_side > 0 && isfinite(r->fold)) {
    r->stick_min = r->fold, r->stick_kind = SS_CP_FOLD, r->stick_period = r->fold_period;
    r->stable_sticks[0] = r->stable_sticks[1] = 1;
  }
  if (r->subcritical == 0) {
    r->stable_min = r->hopf, r->stable_kind = 0;
  } else if (isfinite(r->stick_min)) {
    r->stable_min = r->stick_min, r->stable_kind = r->stick_kind;
    r->stable_period = r->stick_period;
  }
  if (isfinite(r->stick_min)) r->band = r->hopf - r->stick_min;
  r->reached = 1;
  snprintf(r->end, sizeof r->end, "the values solved on the continued curves at %s = %g",
           J->p2->name, x2);
  r->onset_at = r->hopf;
  int probed = probe_onset(&q, J->p1, NULL, J->o->probes,
                           h && h->stage == SS_OH_PROBES ? h->probes : -1, J->o->stop, r);
  if (r->onset != SS_ONSET_CYCLE &&
      ((J->o->stop && *J->o->stop) || (h && h->stage == SS_OH_PROBES))) {
    r->status = SS_EINTR;
    r->halt = (ss_onset_halt){SS_OH_PROBES, 0, 0, probed};
    snprintf(r->msg, sizeof r->msg, "stopped while probing above %s = %.6g, after %d of %d probes",
             J->p1->name, r->onset_at, probed, J->o->probes);
    return 1;
  }
  r->status = SS_OK;
  return 1;
}

int ss_onset_chart_compute(const ss_params *p, const ss_param_info *p1, const ss_param_info *p2,
                           double from2, double to2, int n2, const ss_onset_opts *opt,
                           const ss_c2c_opts *copt, ss_onset_chart *out, ss_error *err) {
  ss_onset_opts o;
  if (opt) o = *opt; else ss_onset_opts_default(&o);
  ss_c2c_opts co;
  if (copt) co = *copt; else ss_c2c_opts_default(&co);
  memset(out, 0, sizeof *out);
  out->r1_x2 = NAN;
  int rc = ss_params_need_plain(p, "the onset of stick-slip", err);
  if (rc) return rc;
  if (!p1 || !p2 || p1 == p2 || (p1->flags & (SS_PF_INT | SS_PF_ENUM)) ||
      (p2->flags & (SS_PF_INT | SS_PF_ENUM)))
    return ss_error_set(err, SS_EINVAL, "onset: two different real-valued parameters needed");
  if (n2 < 1 || n2 > 10000 || !isfinite(from2) || !isfinite(to2) || !(from2 < to2))
    return ss_error_set(err, SS_EINVAL, "onset: %s from %g to %g in %d values: expected FROM < TO "
                        "and 1 .. 10000 values", p2->name, from2, to2, n2);
  ss_params t = *p;
  if (ss_param_set(&t, p2, from2, err) || ss_param_set(&t, p2, to2, err)) return SS_EINVAL;
  /* the rows, each not computed until it is (a stop keeps them so) */
  out->rows.p1 = p1, out->rows.p2 = p2;
  out->rows.pt = calloc((size_t)n2, sizeof *out->rows.pt);
  if (!out->rows.pt) return ss_error_set(err, SS_ENOMEM, "onset: out of memory");
  out->rows.n = n2;
  for (int i = 0; i < n2; i++)
    row_not_computed(&out->rows.pt[i], n2 == 1 ? from2 : from2 + (to2 - from2) * i / (n2 - 1));
  /* the start branch at p's p2, clamped into the range */
  double x2 = fmin(fmax(ss_param_get(p, p2), from2), to2);
  ss_param_set(&t, p2, x2, NULL);
  out->start2 = x2;
  double t0 = now_s();
  const ss_onset_chart_halt *ch = o.chart_halt;
  ss_onset_opts ob = o;
  ob.probes = 0;
  ob.halt = NULL; /* the rows' */
  ss_onset_point r0;
  ss_cycle_branch b;
  rc = ch && ch->stage == SS_OCH_NONE ? SS_EINTR : ss_onset_at(&t, p1, &ob, &r0, &b, err);
  if (rc == SS_EINTR) { /* stopped before the curves (or its replay): nothing kept */
    if (!(ch && ch->stage == SS_OCH_NONE)) ss_cycle_branch_free(&b);
    out->halt.stage = SS_OCH_NONE;
    snprintf(out->why_lpc, sizeof out->why_lpc, "not computed (stopped)");
    snprintf(out->why_ns, sizeof out->why_ns, "not computed (stopped)");
    out->wall_curves = now_s() - t0;
    return o.stop && *o.stop ? ss_error_set(err, SS_EINTR, "onset: stopped") : SS_OK;
  }
  if (rc) {
    ss_cycle_branch_free(&b);
    return rc;
  }
  const ss_cycle_special *fold = NULL, *ns = NULL;
  for (int i = 0; i < b.nspecial; i++) {
    const ss_cycle_special *sp = &b.special[i];
    if (sp->kind == SS_CP_FOLD && sp->point >= 1 && sp->point < b.n &&
        (!fold || sp->lambda < fold->lambda))
      fold = sp;
    if (sp->kind == SS_CP_NS && r0.stick_kind == SS_CP_NS && sp->lambda == r0.stick_min &&
        sp->point >= 1 && sp->point < b.n)
      ns = sp;
  }
  co.from2 = from2, co.to2 = to2;
  co.stop = o.stop;
  /* from the start branch's parameters (p2 = start2, not p's own when that is outside) */
  chart_curve_job jobs[2] = {{&t, p1, p2, SS_C2C_LPC, &b, fold, co, &out->lpc, 0, {0, ""}},
                             {&t, p1, p2, SS_C2C_NS, &b, ns, co, &out->ns, 0, {0, ""}}};
  jobs[1].co.progress = NULL; /* the calling thread's curve counts */
  for (int j = 0; j < 2 && ch && ch->stage == SS_OCH_CURVES; j++)
    for (int w = 0; w < 2; w++) jobs[j].co.stop_after[w] = ch->walked[j][w];
  pthread_t th;
  int threaded = 0;
  if (fold && ns) {
    for (int j = 0; j < 2; j++) jobs[j].co.threads = 1;
    threaded = pthread_create(&th, NULL, chart_curve, &jobs[1]) == 0;
  }
  if (fold) chart_curve(&jobs[0]);
  if (ns && threaded) pthread_join(th, NULL);
  else if (ns) chart_curve(&jobs[1]);
  /* a curve stopped (Ctrl-C) is kept as far as it came */
  out->have_lpc = fold && (jobs[0].rc == SS_OK || (jobs[0].rc == SS_EINTR && out->lpc.n > 0));
  out->have_ns = ns && (jobs[1].rc == SS_OK || (jobs[1].rc == SS_EINTR && out->ns.n > 0));
  for (int j = 0; j < 2; j++) {
    const ss_c2c_curve *c = j ? &out->ns : &out->lpc;
    int have = j ? out->have_ns : out->have_lpc;
    for (int w = 0; w < 2; w++) {
      out->halt.walked[j][w] = have && c->walk_end[w] == SS_C2E_STOP ? (int)c->walked[w] : -1;
      if (out->halt.walked[j][w] >= 0) out->halt.stage = SS_OCH_CURVES;
    }
  }
  if (fold && !out->have_lpc) ss_c2c_free(&out->lpc);
  if (ns && !out->have_ns) ss_c2c_free(&out->ns);
  snprintf(out->why_lpc, sizeof out->why_lpc, "%s", !fold ? "the branch has no fold of cycles"
                                                    : jobs[0].rc ? jobs[0].err.msg : "");
  snprintf(out->why_ns, sizeof out->why_ns, "%s",
           !ns ? "no Neimark-Sacker point bounds the branch's stable stick-slip cycles"
               : jobs[1].rc ? jobs[1].err.msg : "");
  ss_cycle_branch_free(&b);
  if (out->have_ns)
    for (int e = 0; e < 2; e++)
      for (int k = 0; k < out->ns.nspecial; k++)
        if (out->ns.special[k].kind == SS_C2S_R1 &&
            out->ns.special[k].point == (e ? out->ns.n - 1 : 0))
          out->r1_x2 = out->ns.special[k].x2, out->r1_side = e ? 1 : -1;
  out->wall_curves = now_s() - t0;
  if (out->have_lpc) out->st = out->lpc.st;
  if (out->have_ns) {
    out->st.steps += out->ns.st.steps, out->st.rhs_evals += out->ns.st.rhs_evals;
  }
  out->rows.st = out->st;
  if (o.stop && *o.stop) return ss_error_set(err, SS_EINTR, "onset: stopped");
  if (out->halt.stage == SS_OCH_CURVES) return SS_OK; /* a replay: the rows not computed then */
  /* the rows */
  t0 = now_s();
  chart_row_job rj = {p, p1, p2, &o, &co, out, from2, to2, n2};
  ssi_pool_spec ps = {.n = (size_t)n2, .threads = o.threads, .task = chart_row, .ctx = &rj,
                      .stop = o.stop, .progress = o.progress, .user = o.user};
  ssi_parallel_for(&ps);
  out->wall_rows = now_s() - t0;
  if (o.stop && *o.stop) return ss_error_set(err, SS_EINTR, "onset: stopped; the rows done are kept");
  return SS_OK;
}

/* ---- a description's row ----------------------------------------------------------- */

int ss_sys_onset_at(const ss_drive *d, const char *p1, const ss_params *p,
                    const ss_orbit_opts *oo, const ss_onset_opts *opt, double from1, double to1,
                    ss_onset_point *out, ss_cycle_branch *branch, ss_error *err) {
  ss_onset_opts o;
  if (opt) o = *opt; else ss_onset_opts_default(&o);
  row_clear(out, NAN);
  out->status = SS_EINVAL;
  if (branch) memset(branch, 0, sizeof *branch);
  if (!d || !p1 || !p) return ss_error_set(err, SS_EINVAL, "onset: no drive or parameter");
  if (!(from1 < to1) || !(o.margin > 0))
    return ss_error_set(err, SS_EINVAL, "onset: %s range %g .. %g, margin %g: expected FROM < TO "
                        "and a positive margin", p1, from1, to1, o.margin);
  ss_sys_hopfs *H = malloc(sizeof *H);
  if (!H) return ss_error_set(err, SS_ENOMEM, "onset: out of memory");
  int rc = ss_system_hopf(d, p1, from1, to1, 101, H, err);
  double lamH = NAN;
  for (int i = 0; !rc && i < H->n; i++)
    if (!H->h[i].real && H->h[i].gains > 0 && (isnan(lamH) || H->h[i].x < lamH))
      lamH = H->h[i].x, out->hopf_freq = H->h[i].freq;
  free(H);
  if (rc) return out->status = rc;
  if (isnan(lamH))
    return out->status = ss_error_set(err, SS_ENOTFOUND, "no Hopf point of the steady state "
                                      "for %s in %g .. %g", p1, from1, to1);
  out->hopf = lamH;
  ss_orbit small;
  double lam_small = NAN;
  int sub = -1;
  double off = -1.3e-4 * fmax(fabs(lamH), 1);
  for (int k = 0; k < 3; k++, off *= 5) {
    rc = ss_sys_orbit_from_hopf(d, p1, p, lamH, off, oo, o.stop, &small, &lam_small, &sub, err);
    if (rc != SS_ENOTFOUND) break;
    if (k < 2) ss_orbit_free(&small);
  }
  if (rc) {
    ss_orbit_free(&small);
    return out->status = rc;
  }
  out->subcritical = sub;
  ss_drive *dd = malloc(sizeof *dd);
  if (!dd) {
    ss_orbit_free(&small);
    return out->status = ss_error_set(err, SS_ENOMEM, "onset: out of memory");
  }
  *dd = *d;
  ss_drive_set(dd, p1, lam_small, NULL);
  ss_cycle_branch_opts bo = o.branch;
  bo.dir = lam_small < lamH ? -1 : 1;
  double to = lamH + o.margin * fabs(lamH);
  ss_cycle_branch b;
  rc = ss_sys_cycle_continue(dd, p1, p, to, &small, oo, &bo, o.stop, &b, err);
  ss_orbit_free(&small);
  free(dd);
  if (rc && !(rc == SS_EINTR && b.n > 0)) {
    ss_cycle_branch_free(&b);
    return out->status = rc;
  }
  out->st = b.st;
  out->npoints = b.n;
  out->reached = rc ? 0 : b.reached;
  snprintf(out->end, sizeof out->end, "%s", b.end);
  scan(&b, 1, lamH, out, NULL);
  if (isfinite(out->stick_min)) out->band = lamH - out->stick_min;
  out->onset_at = lamH;
  if (isfinite(out->stick_min) && out->stick_min <= lamH + 1e-9 * fabs(lamH))
    out->onset = SS_ONSET_CYCLE;
  out->status = rc;
  if (branch) *branch = b;
  else ss_cycle_branch_free(&b);
  return rc;
}
