/* stickslip analysis layer: the nonsmooth bifurcations of a branch of cycles
 * named (branch.h section 3c', ss_cycle_branch_classify).
 *
 * Where the event sequence of a period changes along a branch the cycle
 * meets the switching surface s = 0 of a wheel in a new way.  In the terms of
 * di Bernardo, Budd, Champneys and Kowalczyk (Piecewise-smooth Dynamical
 * Systems, 2008, section 8.5) and Leine and Nijmeijer (2004, ch. 7), with the
 * sliding region of the surface being the stick band (a wheel at zero slip
 * whose needed torque lies inside r Q [-tau(0+), tau(0+)]):
 *   grazing: the slip touches zero outside the stick band, tangentially; on
 *     one side the wheel passes through zero slip twice a period (two
 *     SS_EV_THROUGH), on the other not at all;
 *   crossing-sliding: the orbit reaches s = 0 at the edge of the stick band;
 *     a passage through zero slip (THROUGH) on one side is a short stick
 *     phase (STICK, BREAK) on the other;
 *   grazing-sliding: the slip touches zero tangentially inside the stick
 *     band; a short stick phase appears where the other side has no zero-slip
 *     event of that wheel;
 *   switching-sliding: the stick phase's end moves through the other edge of
 *     the band: the slip after it starts in the other direction;
 *   adding-sliding: the slip leaving a stick phase returns to zero at once
 *     (the exit grazes s = 0): one stick phase splits into two with a short
 *     slip between (STICK BREAK STICK BREAK where the other side has STICK
 *     BREAK).
 * The two sides are cycles shot directly at parameter values bisected down
 * to a narrow bracket, so the names come from the event sequences a user can
 * check by `limitcycle` there, not from the continuation's points. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip/analysis.h"

/* The events that make the sequence (the arming restarts left out). */
static int counts(const ss_event *e) { return e->kind != SS_EV_ARM; }

static int same_sequence(const ss_orbit *a, const ss_orbit *b) {
  size_t i = 0, j = 0;
  for (;;) {
    while (i < a->nev && !counts(&a->ev[i])) i++;
    while (j < b->nev && !counts(&b->ev[j])) j++;
    if (i == a->nev || j == b->nev) return i == a->nev && j == b->nev;
    const ss_event *x = &a->ev[i++], *y = &b->ev[j++];
    if (x->wheel != y->wheel || x->kind != y->kind || x->to != y->to) return 0;
  }
}

/* Wheel w's events (kinds, targets, times) of an orbit; at most cap. */
typedef struct wev {
  int n;
  int kind[64], to[64], used[64];
  double t[64];
} wev;

static void wheel_events(const ss_orbit *o, int w, wev *out) {
  out->n = 0;
  for (size_t i = 0; i < o->nev && out->n < 64; i++)
    if (counts(&o->ev[i]) && o->ev[i].wheel == w) {
      out->kind[out->n] = o->ev[i].kind, out->to[out->n] = o->ev[i].to;
      out->t[out->n] = o->ev[i].t, out->used[out->n] = 0;
      out->n++;
    }
}

static int n_kind(const wev *e, int kind) {
  int n = 0;
  for (int i = 0; i < e->n; i++) n += e->kind[i] == kind;
  return n;
}

static int same_wheel(const wev *a, const wev *b) {
  if (a->n != b->n) return 0;
  for (int i = 0; i < a->n; i++)
    if (a->kind[i] != b->kind[i] || a->to[i] != b->to[i]) return 0;
  return 1;
}

/* Matches the events of wheel w between the side with more (L) and the one
 * with fewer (S) by kind, target and time (within dt): marks used[] of both. */
static void match(wev *L, wev *S, double dt) {
  for (int i = 0; i < L->n; i++) {
    int best = -1;
    for (int j = 0; j < S->n; j++)
      if (!S->used[j] && S->kind[j] == L->kind[i] && S->to[j] == L->to[i] &&
          fabs(S->t[j] - L->t[i]) <= dt && (best < 0 || fabs(S->t[j] - L->t[i]) < fabs(S->t[best] - L->t[i])))
        best = j;
    if (best >= 0) L->used[i] = 1, S->used[best] = 1;
  }
}

/* The kind of the change from the cycle at lo to the cycle at hi; *wheel the
 * wheel, what a phrase for it. */
static int classify(const ss_orbit *lo, const ss_orbit *hi, const char *pn, int rising,
                    int *wheel, char *what, size_t size) {
  wev a[2], b[2];
  int changed[2], nch = 0;
  for (int w = 0; w < 2; w++) {
    wheel_events(lo, w, &a[w]);
    wheel_events(hi, w, &b[w]);
    changed[w] = !same_wheel(&a[w], &b[w]);
    nch += changed[w];
  }
  *wheel = -1;
  if (nch == 0) {
    snprintf(what, size, "the two wheels' events change their order, each wheel's stay the same");
    return SS_NSB_OTHER;
  }
  if (nch == 2) {
    snprintf(what, size, "both wheels' events change at once (%d/%d -> %d/%d events of wheels 1/2)",
             a[0].n, a[1].n, b[0].n, b[1].n);
    return SS_NSB_OTHER;
  }
  int w = changed[0] ? 0 : 1;
  *wheel = w;
  wev *A = &a[w], *B = &b[w];
  int lo_more = A->n > B->n;
  wev *L = lo_more ? A : B, *S = lo_more ? B : A;
  double T = 0.5 * (lo->period + hi->period), dt = 2e-3 * T;
  int dst = n_kind(L, SS_EV_STICK) - n_kind(S, SS_EV_STICK);
  int dth = n_kind(L, SS_EV_THROUGH) - n_kind(S, SS_EV_THROUGH);
  match(L, S, dt);
  /* the side with the new phase: "appears" when it is the upper side */
  char verb[48];
  snprintf(verb, sizeof verb, "%s as %.16s %s", lo_more ? "vanishes" : "appears", pn,
           rising ? "rises" : "falls");
  if (A->n == B->n) {
    int brk = 0, other = 0;
    for (int i = 0; i < A->n; i++)
      if (A->kind[i] != B->kind[i]) other = 1;
      else if (A->to[i] != B->to[i]) brk += A->kind[i] == SS_EV_BREAK, other += A->kind[i] != SS_EV_BREAK;
    if (brk && !other) {
      snprintf(what, size, "wheel %d's stick phase now ends into slip of the other sign", w + 1);
      return SS_NSB_SWITCHING;
    }
    snprintf(what, size, "wheel %d's events change kind (%d events on both sides)", w + 1, A->n);
    return SS_NSB_OTHER;
  }
  if (dst == 0 && dth == 1 && L->n - S->n == 1) {
    /* one passage through zero slip more, beside a stick phase */
    int x = -1;
    for (int i = 0; i < L->n && x < 0; i++)
      if (L->kind[i] == SS_EV_THROUGH && !L->used[i]) x = i;
    if (x >= 0 && x + 1 < L->n && L->kind[x + 1] == SS_EV_STICK && L->t[x + 1] - L->t[x] <= 10 * dt) {
      snprintf(what, size, "wheel %d reaches zero slip at the edge of the stick band: a short "
               "slip of the other sign before its stick phase %s", w + 1, verb);
      return SS_NSB_CROSSING;
    }
    if (x > 0 && L->kind[x - 1] == SS_EV_BREAK && L->t[x] - L->t[x - 1] <= 10 * dt) {
      snprintf(what, size, "wheel %d's stick phase ends at the other edge of the band: right "
               "after its break-away the slip passes through zero (%.47s)", w + 1, verb);
      return SS_NSB_SWITCHING;
    }
  }
  if (dst == 0 && dth == 2 && L->n - S->n == 2) {
    snprintf(what, size, "a passage of wheel %d through zero slip, there and back, %s", w + 1, verb);
    return SS_NSB_GRAZING;
  }
  if (dst == 1) {
    /* the stick entry that has no partner on the other side */
    int ns = -1;
    for (int i = 0; i < L->n && ns < 0; i++)
      if (L->kind[i] == SS_EV_STICK && !L->used[i]) ns = i;
    if (ns < 0) { /* matched by time but not by count: take the shortest stick phase */
      double best = INFINITY;
      for (int i = 0; i + 1 < L->n; i++)
        if (L->kind[i] == SS_EV_STICK && L->kind[i + 1] == SS_EV_BREAK && L->t[i + 1] - L->t[i] < best)
          best = L->t[i + 1] - L->t[i], ns = i;
    }
    int through = 0;
    for (int j = 0; j < S->n && ns >= 0; j++)
      if (S->kind[j] == SS_EV_THROUGH && !S->used[j] && fabs(S->t[j] - L->t[ns]) <= 10 * dt) through = 1;
    if (through && dth == -1) {
      snprintf(what, size, "wheel %d's passage through zero slip becomes a short stick phase "
               "(which %s)", w + 1, verb);
      return SS_NSB_CROSSING;
    }
    if (ns > 0 && L->kind[ns - 1] == SS_EV_BREAK && L->t[ns] - L->t[ns - 1] <= 10 * dt && dth == 0) {
      snprintf(what, size, "wheel %d's stick phase splits in two: just after its break-away the slip "
               "returns to zero (a stick phase %s)", w + 1, verb);
      return SS_NSB_ADDING;
    }
    if (dth == 0) {
      snprintf(what, size, "wheel %d's slip touches zero inside the stick band: a short stick phase %s",
               w + 1, verb);
      return SS_NSB_GRAZING_SLIDING;
    }
  }
  snprintf(what, size, "wheel %d: %d -> %d stick entries, %d -> %d passages through zero slip", w + 1,
           n_kind(A, SS_EV_STICK), n_kind(B, SS_EV_STICK), n_kind(A, SS_EV_THROUGH),
           n_kind(B, SS_EV_THROUGH));
  return SS_NSB_OTHER;
}

/* Where the branch's cycles are shot: the paper's drive of p (d NULL), or the description d
 * (its parameter b->pname, the equations built at each value with p's settings). */
typedef struct nsctx {
  const ss_params *p;
  const ss_drive *d;
} nsctx;

/* The cycle at lam shot from guess g (the paper's layout) or gs (a description's), k returns
 * on b's section. */
static int shoot_at(const nsctx *c, const ss_cycle_branch *b, double lam, const ss_sim_state *g,
                    const ss_sys_state *gs, const volatile sig_atomic_t *stop, ss_orbit *out) {
  ss_params q = *c->p;
  ss_error e;
  memset(out, 0, sizeof *out);
  ss_orbit_opts oo;
  ss_orbit_opts_default(&oo);
  oo.max_iter = 25;
  int rc;
  if (c->d) {
    ss_drive *d = malloc(sizeof *d);
    ss_system *sys = malloc(sizeof *sys);
    rc = !d || !sys ? SS_ENOMEM : SS_OK;
    if (!rc) *d = *c->d;
    if (!rc) rc = ss_drive_set(d, b->pname, lam, &e);
    if (!rc) rc = ss_system_build_ctl(d, (int)q.friction, q.eps, &q, sys, &e);
    ss_sys_state s = *gs;
    s.t = 0;
    if (!rc) rc = ss_sys_orbit_shoot(sys, &q, &s, &b->section, b->k, &oo, stop, out, &e);
    free(d), free(sys);
    if (!rc && out->verdict != SS_ORBIT_CYCLE) rc = SS_ENOTFOUND;
    if (rc) ss_orbit_free(out);
    return rc;
  }
  if (ss_param_set(&q, b->param, lam, &e)) return SS_EINVAL;
  ss_sim_state s = *g;
  s.t = 0;
  rc = ss_orbit_shoot(&q, &s, &b->section, b->k, &oo, stop, out, &e);
  if (!rc && out->verdict != SS_ORBIT_CYCLE) rc = SS_ENOTFOUND;
  if (rc) ss_orbit_free(out);
  return rc;
}

/* and by more than this times max(1, |mu|): the shooting reproduces |mu| to
 * about 1e-4 (at tol 1e-5), so smaller differences are not told from noise;
 * the smooth change over the bracket is its slope times its width, 3 times
 * that is allowed for */
#define MU_JUMP 3e-4

static int classify_one(const nsctx *p, ss_cycle_branch *b, ss_cycle_special *sp,
                        double rel_width, const volatile sig_atomic_t *stop) {
  const char *pn = b->param ? b->param->name : b->pname;
  if (strstr(sp->what, "modes on the section")) {
    snprintf(sp->nsb_what, sizeof sp->nsb_what, "a new mode on the section (the branch was "
             "re-shot there); named at the change of the event sequence beside it, if any");
    return SS_OK;
  }
  if (sp->point < 1 || sp->point >= b->n) {
    snprintf(sp->nsb_what, sizeof sp->nsb_what, "not between two points of the branch");
    return SS_OK;
  }
  const ss_cycle_point *A = &b->pt[sp->point - 1], *B = &b->pt[sp->point];
  double lo = A->lambda, hi = B->lambda;
  ss_orbit Olo, Ohi;
  int rc = shoot_at(p, b, lo, &A->x0, &A->sys_x0, stop, &Olo);
  if (rc == SS_EINTR) return rc;
  if (rc) {
    snprintf(sp->nsb_what, sizeof sp->nsb_what, "the cycle at %s = %.8g did not converge", pn, lo);
    return SS_OK;
  }
  rc = shoot_at(p, b, hi, &B->x0, &B->sys_x0, stop, &Ohi);
  if (rc) {
    ss_orbit_free(&Olo);
    if (rc == SS_EINTR) return rc;
    snprintf(sp->nsb_what, sizeof sp->nsb_what, "the cycle at %s = %.8g did not converge", pn, hi);
    return SS_OK;
  }
  if (same_sequence(&Olo, &Ohi)) {
    ss_orbit_free(&Olo), ss_orbit_free(&Ohi);
    snprintf(sp->nsb_what, sizeof sp->nsb_what, "shot directly, the cycles at %s = %.8g and %.8g "
             "have the same event sequence", pn, lo, hi);
    return SS_OK;
  }
  double width = (rel_width > 0 ? rel_width : 1e-7) * fmax(fabs(lo), 1e-300);
  for (int it = 0; it < 60 && fabs(hi - lo) > width; it++) {
    if (stop && *stop) {
      ss_orbit_free(&Olo), ss_orbit_free(&Ohi);
      return SS_EINTR;
    }
    double mid = 0.5 * (lo + hi);
    ss_orbit M;
    rc = shoot_at(p, b, mid, &Olo.x0, &Olo.sys_x0, stop, &M);
    if (rc == SS_OK && !same_sequence(&M, &Olo) && !same_sequence(&M, &Ohi)) {
      /* from the upper side's state: it may be the cycle of that side */
      ss_orbit M2;
      if (shoot_at(p, b, mid, &Ohi.x0, &Ohi.sys_x0, stop, &M2) == SS_OK) {
        if (same_sequence(&M2, &Ohi)) {
          ss_orbit_free(&M);
          M = M2;
        } else {
          ss_orbit_free(&M2);
        }
      }
    } else if (rc && rc != SS_EINTR) {
      rc = shoot_at(p, b, mid, &Ohi.x0, &Ohi.sys_x0, stop, &M);
    }
    if (rc == SS_EINTR) {
      ss_orbit_free(&Olo), ss_orbit_free(&Ohi);
      return rc;
    }
    if (rc && rc != SS_EINTR) {
      /* neither side's state converges at the middle (Newton near the change
       * may jump between the two sequences): a point off the middle */
      for (int f = 0; f < 2 && rc && rc != SS_EINTR; f++) {
        mid = lo + (f ? 0.7 : 0.3) * (hi - lo);
        rc = shoot_at(p, b, mid, &Olo.x0, &Olo.sys_x0, stop, &M);
        if (rc && rc != SS_EINTR) rc = shoot_at(p, b, mid, &Ohi.x0, &Ohi.sys_x0, stop, &M);
      }
    }
    if (rc == SS_EINTR) {
      ss_orbit_free(&Olo), ss_orbit_free(&Ohi);
      return rc;
    }
    if (rc) break; /* nothing converges inside: the bracket so far */
    if (same_sequence(&M, &Olo)) {
      ss_orbit_free(&Olo);
      Olo = M, lo = mid;
    } else { /* the upper side's sequence, or a third: the first change is below mid */
      ss_orbit_free(&Ohi);
      Ohi = M, hi = mid;
    }
  }
  int w;
  char what[200];
  sp->nsb = classify(&Olo, &Ohi, pn, hi > lo, &w, what, sizeof what);
  sp->nsb_wheel = w;
  sp->lo = lo, sp->hi = hi;
  sp->mu_lo = Olo.mu_max, sp->mu_hi = Ohi.mu_max;
  sp->stab_lo = Olo.stability, sp->stab_hi = Ohi.stability;
  sp->locked_lo = Olo.n_locked, sp->locked_hi = Ohi.n_locked;
  /* the slopes of |mu| on both sides, from cycles 100 (else 10) brackets
   * further out with the same event sequence */
  double wd = hi - lo, slope = 0;
  for (int side = 0; side < 2; side++) {
    const ss_orbit *O = side ? &Ohi : &Olo;
    double sl = INFINITY; /* not known: no jump claimed */
    for (int f = 100; f >= 10 && !isfinite(sl); f /= 10) {
      double at = side ? hi + f * wd : lo - f * wd;
      ss_orbit F;
      int r = shoot_at(p, b, at, &O->x0, &O->sys_x0, stop, &F);
      if (r == SS_EINTR) {
        ss_orbit_free(&Olo), ss_orbit_free(&Ohi);
        return r;
      }
      if (r == SS_OK && same_sequence(&F, O)) sl = fabs(F.mu_max - O->mu_max) / (f * fabs(wd));
      if (r == SS_OK) ss_orbit_free(&F);
    }
    slope = fmax(slope, sl);
  }
  sp->mu_jump = Olo.n_locked != Ohi.n_locked ||
                fabs(Olo.mu_max - Ohi.mu_max) >
                    MU_JUMP * fmax(1, fmax(Olo.mu_max, Ohi.mu_max)) + 3 * slope * fabs(wd);
  static const char *const stab[] = {"stable", "unstable", "non-hyperbolic"};
  const char *sl = stab[Olo.stability < 0 || Olo.stability > 2 ? 2 : Olo.stability];
  const char *sh = stab[Ohi.stability < 0 || Ohi.stability > 2 ? 2 : Ohi.stability];
  /* cut at the buffer's end where a long event list fills it (the return
   * value taken: a cut line is no error) */
  int len = snprintf(sp->nsb_what, sizeof sp->nsb_what,
           "%s at %.40s = %.8g .. %.8g: %.200s; |mu| %.5g -> %.5g, zeros %d -> %d (%s), %s%s%s",
           ss_nsb_name(sp->nsb), pn, lo, hi, what, Olo.mu_max, Ohi.mu_max, Olo.n_locked,
           Ohi.n_locked, sp->mu_jump ? "the multipliers jump" : "no jump", sl,
           Olo.stability == Ohi.stability ? " on both sides" : " -> ",
           Olo.stability == Ohi.stability ? "" : sh);
  if (len < 0) sp->nsb_what[0] = '\0';
  ss_orbit_free(&Olo), ss_orbit_free(&Ohi);
  return SS_OK;
}

static int classify_all(const nsctx *p, ss_cycle_branch *b, double rel_width,
                        const volatile sig_atomic_t *stop, ss_error *err);

int ss_cycle_branch_classify(const ss_params *p, ss_cycle_branch *b, double rel_width,
                             const volatile sig_atomic_t *stop, ss_error *err) {
  if (!p || !b || !b->param)
    return ss_error_set(err, SS_EINVAL, "classifying needs a branch of cycles");
  nsctx c = {p, NULL};
  return classify_all(&c, b, rel_width, stop, err);
}

int ss_sys_cycle_branch_classify(const ss_drive *d, const ss_params *p, ss_cycle_branch *b,
                                 double rel_width, const volatile sig_atomic_t *stop,
                                 ss_error *err) {
  if (!d || !p || !b || !b->pname[0])
    return ss_error_set(err, SS_EINVAL, "classifying needs a drive and a branch of its cycles");
  nsctx c = {p, d};
  return classify_all(&c, b, rel_width, stop, err);
}

static int classify_all(const nsctx *p, ss_cycle_branch *b, double rel_width,
                        const volatile sig_atomic_t *stop, ss_error *err) {
  if (!(rel_width >= 0 && rel_width < 1))
    return ss_error_set(err, SS_EINVAL, "bracket width %g: expected 0 (the default) .. 1",
                        rel_width);
  for (int i = 0; i < b->nspecial; i++) {
    ss_cycle_special *sp = &b->special[i];
    if (sp->kind != SS_CP_EVENTS) continue;
    sp->nsb = SS_NSB_NONE;
    sp->nsb_wheel = -1;
    sp->lo = sp->hi = sp->mu_lo = sp->mu_hi = NAN;
    sp->nsb_what[0] = 0;
    if (classify_one(p, b, sp, rel_width, stop) == SS_EINTR) {
      /* none named rather than some: a replay of the points gives the same */
      for (int j = 0; j < b->nspecial; j++) b->special[j].nsb = SS_NSB_NONE, b->special[j].nsb_what[0] = 0;
      b->named = -1;
      return ss_error_set(err, SS_EINTR, "interrupted while naming the changes of the event "
                          "sequence (none is named)");
    }
  }
  b->named = 1;
  return SS_OK;
}
