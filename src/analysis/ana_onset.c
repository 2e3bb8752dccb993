/* The onset of stick-slip as a curve over a second parameter: for each value
 * of p2, the Hopf point of the steady state in p1, the branch of cycles born
 * there followed by continuation until it is back above the Hopf point, and
 * from its located special points the lowest p1 of a stable cycle, the
 * lowest fold of cycles and the hysteresis band (stickslip/analysis.h,
 * section 3d). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ana_internal.h"

void ss_onset_opts_default(ss_onset_opts *o) {
  memset(o, 0, sizeof *o);
  o->from1 = o->to1 = NAN;
  o->margin = 0.05;
  o->margin_max = 0.3;
  ss_cycle_branch_opts_default(&o->branch);
  o->branch.ds_max = 0.2;
  o->branch.max_points = 600;
  o->threads = 0;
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
  r->band = r->stick_min = NAN;
  r->subcritical = -1;
  r->stable_kind = -1;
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

/* The lowest fold, the lowest stable cycle and the lowest sticking stable
 * cycle of branch b, where lower than what out holds.  from_hopf: b starts
 * at the Hopf point lamH (a stable first point: the Hopf point bounds it). */
static void scan(const ss_cycle_branch *bp, int from_hopf, double lamH, ss_onset_point *out) {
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
    if (b.pt[i].stability == SS_STAB_STABLE && (b.pt[i].nstick[0] || b.pt[i].nstick[1]))
      sbest = fmin(sbest, b.pt[i].lambda);
  for (int i = 0; i < b.nspecial; i++) {
    const ss_cycle_special *sp = &b.special[i];
    if (sp->point < 1 || sp->point >= b.n) continue;
    const ss_cycle_point *A = &b.pt[sp->point - 1], *B = &b.pt[sp->point];
    int sa = A->stability == SS_STAB_STABLE, sb = B->stability == SS_STAB_STABLE;
    int ka = A->nstick[0] || A->nstick[1], kb = B->nstick[0] || B->nstick[1];
    int hit = sp->kind == SS_CP_EVENTS ? sa && sb && ka != kb : sa != sb && (sa ? ka : kb);
    if (hit) sbest = fmin(sbest, sp->lambda);
  }
  if (isfinite(sbest)) out->stick_min = sbest;
  if (isfinite(best) && at) {
    out->stable_min = best;
    out->stable_kind = kind;
    out->stable_period = per;
    out->stable_sticks[0] = at->nstick[0], out->stable_sticks[1] = at->nstick[1];
    out->band = lamH - best;
  }
}

static int onset_at(const ss_params *p, const ss_param_info *p1, const ss_onset_opts *opt,
                    ss_onset_point *out, ss_cycle_branch *branch, ss_error *err);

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
  int rc = find_hopf(p, p1, from1, to1, o.stop, &out->hopf, &out->hopf_freq, err);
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
    return rc;
  } else {
    ss_param_set(&q, p1, lam_small, NULL);
    bo.dir = lam_small < lamH ? -1 : 1;
  }
  out->subcritical = sub;
  ss_cycle_branch b;
  rc = ss_cycle_continue(&q, p1, to, &small, &bo, o.stop, &b, err);
  int k_per = small.k;
  ss_orbit_free(&small);
  if (rc && !(rc == SS_EINTR && b.n > 0)) {
    ss_cycle_branch_free(&b);
    return rc;
  }
  /* stopped (Ctrl-C): the points computed so far make the row, a partial one */
  out->st = b.st;
  out->npoints = b.n;
  out->reached = rc ? 0 : b.reached;
  snprintf(out->end, sizeof out->end, "%s", b.end);
  scan(&b, sub >= 0, lamH, out);
  if (rc) {
    if (branch) *branch = b;
    else ss_cycle_branch_free(&b);
    return rc;
  }
  /* no stable cycle up to the margin: the branch followed on, up to
   * margin_max above the Hopf point */
  if (isnan(out->stable_min) && b.reached && b.n && o.margin_max > o.margin) {
    const ss_cycle_point *L = &b.pt[b.n - 1];
    ss_params q2 = *p;
    ss_param_set(&q2, p1, L->lambda, NULL);
    ss_orbit o2;
    ss_error e2;
    if (ss_orbit_shoot(&q2, &L->x0, &b.section, k_per, NULL, o.stop, &o2, &e2) == SS_OK &&
        o2.verdict == SS_ORBIT_CYCLE) {
      ss_cycle_branch b2;
      ss_cycle_branch_opts bo2 = o.branch;
      bo2.dir = 1;
      double to2 = fmin(p1->max, lamH + o.margin_max * fabs(lamH));
      int rc2 = ss_cycle_continue(&q2, p1, to2, &o2, &bo2, o.stop, &b2, &e2);
      if (rc2 == SS_OK || rc2 == SS_EINTR) { /* stopped: the points so far, partial */
        scan(&b2, 0, lamH, out);
        out->npoints += b2.n;
        out->reached = rc2 ? 0 : b2.reached;
        snprintf(out->end, sizeof out->end, "%s", b2.end);
        out->st.steps += b2.st.steps, out->st.rhs_evals += b2.st.rhs_evals;
      }
      ss_cycle_branch_free(&b2);
      if (rc2 == SS_EINTR) {
        ss_orbit_free(&o2);
        if (err) *err = e2;
        if (branch) *branch = b;
        else ss_cycle_branch_free(&b);
        return SS_EINTR;
      }
    }
    ss_orbit_free(&o2);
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
  ss_onset_at(&q, J->p1, J->o, r, NULL, &e);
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
