/* Continuation of steady states: the Hopf points and the fold of the
 * stability map's boundary against independently computed reference values,
 * fold and Hopf detection both ways (none where there is none; a fold is not
 * reported as a Hopf point), each located point checked again with
 * ss_equilibria_find (the eigenvalues there, the number of states on either
 * side of a fold), the backward branch's mirror image, the stuck state's
 * interval, the two-parameter curves, and bad input. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip/analysis.h"

static ss_params paper(double Km) {
  ss_params p;
  ss_params_default(&p);
  p.Km = Km;
  return p;
}

static int run(const ss_params *p, const char *param, double from, double to, ss_branches *B) {
  ss_error e = {0, ""};
  int rc = ss_branch_steady(p, ss_param_find(param), from, to, NULL, B, &e);
  CHECK(rc == SS_OK, "%s %g .. %g: %s", param, from, to, e.msg);
  return rc;
}

static int count(const ss_branches *B, int kind) {
  int n = 0;
  for (int i = 0; i < B->nsp; i++) n += B->sp[i].kind == kind;
  return n;
}

/* The k-th special point of a kind (in order of the parameter), or NULL. */
static const ss_branch_special *nth(const ss_branches *B, int kind, int k) {
  for (int i = 0; i < B->nsp; i++)
    if (B->sp[i].kind == kind && k-- == 0) return &B->sp[i];
  return NULL;
}

/* The first Hopf point of the pair near f Hz (in order of the parameter). */
static const ss_branch_special *hopf_of(const ss_branches *B, double f) {
  for (int i = 0; i < B->nsp; i++)
    if (B->sp[i].kind == SS_SP_HOPF && fabs(B->sp[i].freq - f) < 0.5) return &B->sp[i];
  return NULL;
}

/* The state nearest slip s at M0 = x, from the equilibrium search itself. */
static const ss_equilibrium *state_near(const ss_params *p0, double x, double s, ss_equilibria *E) {
  ss_params p = *p0;
  p.M0 = x;
  ss_error e = {0, ""};
  if (ss_equilibria_find(&p, NULL, E, &e)) return NULL;
  const ss_equilibrium *best = NULL;
  for (int i = 0; i < E->n; i++)
    if (E->eq[i].kind != SS_EQ_STUCK && (!best || fabs(E->eq[i].s - s) < fabs(best->s - s)))
      best = &E->eq[i];
  return best;
}

/* A located Hopf point: a pair of the independently found state at that M0
 * has Re ~ 0 at the reported frequency. */
static void check_hopf_independently(const ss_params *p, const ss_branch_special *h) {
  ss_equilibria E;
  const ss_equilibrium *q = state_near(p, h->x, h->s, &E);
  CHECK(q != NULL, "a state at M0 = %.6f", h->x);
  if (!q) return;
  CHECK(fabs(q->s - h->s) <= 1e-9 * fabs(h->s), "slip %.12g vs %.12g", q->s, h->s);
  int found = 0;
  for (int k = 0; k < q->neig; k++)
    if (q->eig[k].im > 0 && fabs(q->eig[k].freq - h->freq) < 1e-6 * h->freq)
    {
      found = 1;
      CHECK(fabs(q->eig[k].re) < 1e-6, "Re %.3g of the pair at the Hopf point", q->eig[k].re);
    }
  CHECK(found, "a pair at %.6f Hz at M0 = %.6f", h->freq, h->x);
  /* the critical eigenvector: A v = i omega v */
  double A[SS_EQ_NDOF * SS_EQ_NDOF], w = h->eig.im;
  ss_params pp = *p;
  pp.M0 = h->x;
  ss_linearise(&pp, h->s, A);
  double res = 0;
  for (int i = 0; i < SS_EQ_NDOF; i++) {
    double re = 0, im = 0;
    for (int j = 0; j < SS_EQ_NDOF; j++)
      re += A[i * SS_EQ_NDOF + j] * h->eig.vec_re[j], im += A[i * SS_EQ_NDOF + j] * h->eig.vec_im[j];
    re -= -w * h->eig.vec_im[i], im -= w * h->eig.vec_re[i];
    res = fmax(res, hypot(re, im));
  }
  CHECK(res < 1e-6 * w, "|A v - i w v| = %.3g", res);
}

int main(void) {
  ss_branches B;

  /* ---- paper case Km = -10000: the Hopf point 15138.61 Nm at 47.71 Hz ---- */
  ss_params p = paper(-10000);
  if (run(&p, "M0", 10000, 20000, &B) == SS_OK) {
    CHECK(B.nb == 1, "one branch, got %d", B.nb);
    CHECK(count(&B, SS_SP_FOLD) == 0, "no fold on [10000, 20000], got %d", count(&B, SS_SP_FOLD));
    const ss_branch_special *h = nth(&B, SS_SP_HOPF, 0);
    CHECK(h != NULL, "a Hopf point");
    if (h) {
      CHECK_NEAR(h->x, 15138.61, 0.01);
      CHECK_NEAR(h->freq, 47.71, 0.005);
      CHECK(h->stable_before && !h->stable_after && h->destabilising, "the state loses stability there");
      check_hopf_independently(&p, h);
    }
    /* the branch's own points: stable below, unstable above */
    const ss_branch *b = &B.b[0];
    CHECK(b->pt[0].x == 10000 && b->pt[b->n - 1].x == 20000, "ends %g %g", b->pt[0].x, b->pt[b->n - 1].x);
    CHECK(b->pt[0].stable && !b->pt[b->n - 1].stable, "stable at 10000, unstable at 20000");
    CHECK(b->n >= 20, "%zu points", b->n);
    CHECK(B.n_stuck == 0, "no stuck state above 2808 Nm");
  }
  ss_branches_free(&B);

  /* the second Hopf point of the same pair: restabilisation at 69106.697 Nm */
  if (run(&p, "M0", 10000, 100000, &B) == SS_OK) {
    const ss_branch_special *h = NULL;
    for (int i = 0; i < B.nsp; i++)
      if (B.sp[i].kind == SS_SP_HOPF && B.sp[i].x > 60000) h = &B.sp[i];
    CHECK(h != NULL, "a Hopf point beyond 60000 Nm");
    if (h) {
      CHECK_NEAR(h->x, 69106.697, 0.001);
      CHECK_NEAR(h->freq, 47.71, 0.005);
      CHECK(!h->destabilising && h->stable_after, "the state regains stability there");
      check_hopf_independently(&p, h);
    }
  }
  ss_branches_free(&B);

  /* no Hopf point, no fold below the boundary */
  if (run(&p, "M0", 10000, 14000, &B) == SS_OK) {
    CHECK(B.nsp == 0, "no special point on [10000, 14000], got %d", B.nsp);
    for (size_t j = 0; B.nb == 1 && j < B.b[0].n; j++)
      CHECK(B.b[0].pt[j].stable, "stable at M0 = %g", B.b[0].pt[j].x);
  }
  ss_branches_free(&B);

  /* ---- Km = -20000 and -5000 ---- */
  p = paper(-20000);
  if (run(&p, "M0", 10000, 20000, &B) == SS_OK) {
    const ss_branch_special *h = nth(&B, SS_SP_HOPF, 0);
    CHECK(h != NULL, "a Hopf point at Km = -20000");
    if (h) {
      CHECK_NEAR(h->x, 16452.55, 0.01);
      check_hopf_independently(&p, h);
    }
  }
  ss_branches_free(&B);

  p = paper(-5000);
  if (run(&p, "M0", 13000, 15000, &B) == SS_OK) {
    const ss_branch_special *h = hopf_of(&B, 47.7), *f = nth(&B, SS_SP_FOLD, 0);
    CHECK(h != NULL && f != NULL, "a Hopf point and a fold at Km = -5000");
    if (h) {
      CHECK_NEAR(h->x, 14481.15, 0.01);
      check_hopf_independently(&p, h);
    }
    if (f) {
      CHECK_NEAR(f->x, 13459.96, 0.01);
      CHECK(fabs(f->test) < 1e-6, "dF/ds = %g at the fold", f->test);
      CHECK(fabs(f->eig.re) < 1e-6 && f->eig.im == 0, "a real eigenvalue %g at the fold", f->eig.re);
      /* a fold, not a Hopf point: no crossing of the 47.8 or 17.8 Hz pairs near
       * it; the one Hopf point within 1 Nm is a distinct point (0.0059 Nm
       * beyond, on the unstable states) where the slow real pair that meets
       * the fold's zero eigenvalue has turned complex (0.63 Hz) and crosses */
      int near = 0;
      for (int i = 0; i < B.nsp; i++) {
        const ss_branch_special *q = &B.sp[i];
        if (q->kind != SS_SP_HOPF || fabs(q->x - f->x) > 100) continue;
        CHECK(q->freq < 1, "only a slow pair crosses near the fold: %g Hz at %g", q->freq, q->x);
        if (fabs(q->x - f->x) < 1) {
          near++;
          CHECK_NEAR(q->freq, 0.6308, 0.001);
          CHECK(fabs(q->x - f->x) > 1e-3, "distinct from the fold: %.9g vs %.9g", q->x, f->x);
          CHECK(!q->stable_before && !q->stable_after, "on unstable states");
          check_hopf_independently(&p, q);
        }
      }
      CHECK(near == 1, "%d Hopf points within 1 Nm of the fold", near);
      /* independently: two states more just above it than just below */
      ss_equilibria lo, hi;
      ss_params q = p;
      q.M0 = f->x - 0.01;
      CHECK(ss_equilibria_find(&q, NULL, &lo, NULL) == SS_OK, "below the fold");
      q.M0 = f->x + 0.01;
      CHECK(ss_equilibria_find(&q, NULL, &hi, NULL) == SS_OK, "above the fold");
      CHECK(hi.n == lo.n + 2, "states %d below, %d above the fold", lo.n, hi.n);
    }
  }
  ss_branches_free(&B);
  /* a fold and no Hopf point: Km = -6000, the fold at 14360.04 Nm alone */
  p = paper(-6000);
  if (run(&p, "M0", 13000, 14500, &B) == SS_OK) {
    CHECK(count(&B, SS_SP_FOLD) == 1 && count(&B, SS_SP_HOPF) == 0, "%d folds, %d Hopf points",
          count(&B, SS_SP_FOLD), count(&B, SS_SP_HOPF));
    const ss_branch_special *f = nth(&B, SS_SP_FOLD, 0);
    if (f) {
      CHECK(f->x > 14359 && f->x < 14361, "fold at %.9g", f->x);
      /* the branch turns back there: its parameter is not monotone */
      const ss_branch *b = &B.b[f->branch];
      int turns = 0;
      for (size_t j = 1; j + 1 < b->n; j++) {
        double d0 = b->pt[j].x - b->pt[j - 1].x, d1 = b->pt[j + 1].x - b->pt[j].x;
        turns += d0 != 0 && d1 != 0 && (d0 > 0) != (d1 > 0);
      }
      CHECK(turns == 1, "the branch turns back %d times", turns);
      ss_equilibria lo, hi;
      ss_params q = p;
      q.M0 = f->x - 0.01;
      CHECK(ss_equilibria_find(&q, NULL, &lo, NULL) == SS_OK, "below the fold");
      q.M0 = f->x + 0.01;
      CHECK(ss_equilibria_find(&q, NULL, &hi, NULL) == SS_OK, "above the fold");
      CHECK(hi.n == lo.n + 2, "states %d below, %d above the fold", lo.n, hi.n);
    }
  }
  ss_branches_free(&B);

  /* ---- backward slip: the mirror image (odd law, M0 -> -M0, s -> -s) ---- */
  p = paper(-10000);
  if (run(&p, "M0", -20000, -10000, &B) == SS_OK) {
    const ss_branch_special *h = nth(&B, SS_SP_HOPF, 0);
    CHECK(B.nb == 1 && B.b[0].dir == -1, "one backward branch");
    int nh = count(&B, SS_SP_HOPF);
    CHECK(nh == 2, "two Hopf points, got %d", nh);
    const ss_branch_special *h2 = nth(&B, SS_SP_HOPF, nh - 1);
    CHECK(h != NULL && h2 != NULL, "Hopf points");
    if (h2) {
      CHECK_NEAR(h2->x, -15138.61, 0.01);
      CHECK(h2->s < 0, "backward slip %g", h2->s);
    }
  }
  ss_branches_free(&B);

  /* ---- the stuck state: |M0| <= 2 r Q tau0 / u, stable with Km < 0 ---- */
  if (run(&p, "M0", -5000, 5000, &B) == SS_OK) {
    double lim = 2 * p.r * p.Q * p.tau0 / p.u;
    CHECK(B.n_stuck == 1, "one interval, got %d", B.n_stuck);
    if (B.n_stuck == 1) {
      CHECK_NEAR(B.stuck[0].lo, -lim, 1e-6);
      CHECK_NEAR(B.stuck[0].hi, lim, 1e-6);
      CHECK(B.stuck[0].stable, "stable");
    }
    CHECK(B.nb == 2, "a backward and a forward branch, got %d", B.nb);
    for (int i = 0; i < B.nb; i++) {
      const ss_branch *b = &B.b[i];
      /* each ends at the flat zone near |M0| = lim, on its side */
      int e = b->dir > 0 ? b->end[0] : b->end[1];
      const ss_branch_point *q = b->dir > 0 ? &b->pt[0] : &b->pt[b->n - 1];
      CHECK(e == SS_BEND_FLAT, "branch %d ends at the flat zone (%d)", i, e);
      CHECK(fabs(fabs(q->x) - lim) < 1, "it ends at M0 = %g", q->x);
    }
  }
  ss_branches_free(&B);

  /* ---- the whole table range of M0: one branch per slip direction, the
   * four crossings on each side mirrored (a branch that stopped short of the
   * table's end used to be seeded again from there, twice over) ---- */
  p = paper(-10000);
  if (run(&p, "M0", -1e7, 1e7, &B) == SS_OK) {
    CHECK(B.nb == 2, "two branches, got %d", B.nb);
    for (int i = 0; i < B.nb; i++) {
      const ss_branch *b = &B.b[i];
      double xe = b->dir > 0 ? b->pt[b->n - 1].x : b->pt[0].x;
      CHECK(xe == (b->dir > 0 ? 1e7 : -1e7), "branch %d reaches the table's end (%g)", i, xe);
      CHECK(b->end[b->dir > 0 ? 1 : 0] == SS_BEND_LIMIT, "branch %d ends at the range", i);
    }
    CHECK(count(&B, SS_SP_HOPF) == 8, "8 Hopf points, got %d", count(&B, SS_SP_HOPF));
    for (int i = 0; i < B.nsp / 2; i++)
      CHECK(fabs(B.sp[i].x + B.sp[B.nsp - 1 - i].x) < 1e-5 &&
                fabs(B.sp[i].s + B.sp[B.nsp - 1 - i].s) < 1e-8 * fabs(B.sp[i].s),
            "mirror %d: %.12g vs %.12g, s %.12g vs %.12g", i, B.sp[i].x, B.sp[B.nsp - 1 - i].x,
            B.sp[i].s, B.sp[B.nsp - 1 - i].s);
  }
  ss_branches_free(&B);
  /* a parameter whose range is its whole table range, on a vertical branch */
  if (run(&p, "delta", 0, 1e-3, &B) == SS_OK) {
    CHECK(B.nb == 1 && B.b[0].pt[0].x == 0 && B.b[0].pt[B.b[0].n - 1].x == 1e-3,
          "one branch over delta's whole range, %d", B.nb);
  }
  ss_branches_free(&B);

  /* ---- another parameter: the Hopf point in Km at the Hopf point's M0 ---- */
  p = paper(-10000);
  double m0h = NAN;
  if (run(&p, "M0", 15000, 15300, &B) == SS_OK && nth(&B, SS_SP_HOPF, 0))
    m0h = nth(&B, SS_SP_HOPF, 0)->x;
  ss_branches_free(&B);
  p.M0 = m0h;
  if (isfinite(m0h) && run(&p, "Km", -12000, -8000, &B) == SS_OK) {
    const ss_branch_special *h = NULL;
    for (int i = 0; i < B.nsp; i++)
      if (B.sp[i].kind == SS_SP_HOPF && fabs(B.sp[i].freq - 47.71) < 0.05) h = &B.sp[i];
    CHECK(h != NULL, "the 47.7 Hz Hopf point in Km");
    if (h) CHECK_NEAR(h->x, -10000, 1e-4);
  }
  ss_branches_free(&B);

  /* ---- two parameters: the Hopf curve through the reference points ---- */
  p = paper(-10000);
  ss_bif2 C;
  ss_error e = {0, ""};
  int rc = ss_branch_bif2(&p, ss_param_find("M0"), 153, 153000, ss_param_find("Km"), -20000, -5000, 4,
                          NULL, &C, &e);
  CHECK(rc == SS_OK, "bif2: %s", e.msg);
  double want_h[4] = {16452.55, NAN, 15138.61, 14481.15};
  int seen[4] = {0}, seen_fold = 0, seen_second = 0;
  for (size_t i = 0; rc == SS_OK && i < C.n; i++) {
    const ss_bif2_point *q = &C.pt[i];
    if (q->kind == SS_SP_HOPF && q->mode == 0 && q->crossing == 0 && q->dir > 0) {
      seen[q->row]++;
      CHECK_NEAR(q->freq, 47.7, 0.1);
      if (isfinite(want_h[q->row])) CHECK_NEAR(q->x1, want_h[q->row], 0.01);
    }
    if (q->kind == SS_SP_HOPF && q->row == 2 && q->mode == 0 && q->crossing == 1) {
      seen_second++;
      CHECK_NEAR(q->x1, 69106.697, 0.001);
    }
    if (q->kind == SS_SP_FOLD && q->row == 3 && q->crossing == 0) {
      seen_fold++;
      CHECK_NEAR(q->x1, 13459.96, 0.01);
    }
    if (q->kind == SS_SP_FOLD) CHECK(q->row == 3, "folds only at Km = -5000 (row %d)", q->row);
  }
  for (int j = 0; j < 4; j++) CHECK(seen[j] == 1, "row %d: %d first Hopf points", j, seen[j]);
  CHECK(seen_second == 1 && seen_fold == 1, "second Hopf %d, fold %d", seen_second, seen_fold);
  /* the continued curves: one Hopf curve through the first points of all
   * rows, agreeing with the rows' own location */
  if (rc == SS_OK) {
    int c0 = -2, same = 1, nfold = 0, bt = 0;
    for (size_t i = 0; i < C.n; i++) {
      const ss_bif2_point *q = &C.pt[i];
      CHECK(q->curve >= 0, "row %d point at %g on a curve", q->row, q->x1);
      if (q->kind == SS_SP_HOPF && q->mode == 0 && q->crossing == 0) {
        if (c0 == -2) c0 = q->curve;
        same &= q->curve == c0;
      }
    }
    CHECK(same && c0 >= 0, "one curve through the first Hopf points");
    CHECK(C.max_dev < 1e-6, "rows and curves agree to %.3g Nm", C.max_dev);
    for (int k = 0; k < C.ncurves; k++) {
      const ss_curve2 *cv = &C.curves[k];
      if (cv->kind == SS_SP_HOPF && (cv->end[0] == SS_CEND_REAL || cv->end[1] == SS_CEND_REAL)) {
        /* the slow pair's curve ends where it turns real: a Bogdanov-Takens
         * point a few Nms/rad below Km = -5000 */
        const ss_curve2_point *e = cv->end[0] == SS_CEND_REAL ? &cv->pt[0] : &cv->pt[cv->n - 1];
        bt++;
        CHECK(e->freq < 0.05 && e->x2 < -5000 && e->x2 > -5010, "BT end at Km %g, %g Hz", e->x2, e->freq);
      }
      if (cv->kind != SS_SP_FOLD) continue;
      nfold++;
      /* the fold curve through both folds of Km = -5000 turns at the cusp,
       * where the motor line is the tangent at the inflection point I of the
       * characteristic: Km = 2 slope / u^2, M0 = 2 m_R / u (exact construction) */
      ss_characteristic ch;
      CHECK(ss_characteristic_compute(&p, SS_CHAR_EXACT, NULL, &ch, &e) == SS_OK, "%s", e.msg);
      double Kc = 2 * ch.slope / (p.u * p.u), Mc = 2 * ch.m_R / p.u;
      size_t m = 0;
      for (size_t j = 0; j < cv->n; j++)
        if (cv->pt[j].x2 < cv->pt[m].x2) m = j;
      CHECK(m > 0 && m + 1 < cv->n, "the fold curve turns inside (%zu of %zu)", m, cv->n);
      if (m > 0 && m + 1 < cv->n) {
        /* parabolas in ln(s - b) through the three points around the turn */
        double xs[3], k2[3], m1[3];
        for (int j = 0; j < 3; j++)
          xs[j] = log(cv->pt[m - 1 + j].s - p.b), k2[j] = cv->pt[m - 1 + j].x2, m1[j] = cv->pt[m - 1 + j].x1;
        double d01 = (k2[1] - k2[0]) / (xs[1] - xs[0]), d12 = (k2[2] - k2[1]) / (xs[2] - xs[1]);
        double a2 = (d12 - d01) / (xs[2] - xs[0]);
        double xv = 0.5 * (xs[0] + xs[1]) - d01 / (2 * a2);
        double Kv = k2[0] + d01 * (xv - xs[0]) + a2 * (xv - xs[0]) * (xv - xs[1]);
        double e01 = (m1[1] - m1[0]) / (xs[1] - xs[0]), e12 = (m1[2] - m1[1]) / (xs[2] - xs[1]);
        double b2 = (e12 - e01) / (xs[2] - xs[0]);
        double Mv = m1[0] + e01 * (xv - xs[0]) + b2 * (xv - xs[0]) * (xv - xs[1]);
        CHECK(fabs(Kv - Kc) < 1, "cusp Km %.6f vs the tangent at I %.6f", Kv, Kc);
        CHECK(fabs(Mv - Mc) < 0.5, "cusp M0 %.6f vs the tangent at I %.6f", Mv, Mc);
        CHECK(fabs(exp(xv) + p.b - ch.s_I) < 2e-3, "cusp slip %.6g vs s_I %.6g", exp(xv) + p.b, ch.s_I);
      }
    }
    CHECK(nfold == 1, "one fold curve, got %d", nfold);
    CHECK(bt == 2, "two slow Hopf curves ending at Bogdanov-Takens points, got %d", bt);
  }
  /* along the curve M0 rises as Km falls (the boundary of the paper's map) */
  ss_bif2_free(&C);

  /* ---- the onset chart's Hopf curve: at least SS_ONSET_CHART_HOPF_POINTS of its own points
   * over Km -14000 .. -4000 (the default steps give 39), each on the curve (its point solved
   * at that Km agrees with the default curve's to 1e-6 Nm), the ends the same ---- */
  {
    ss_branch_opts o;
    ss_branch_opts_default(&o);
    ss_bif2 D, F;
    const ss_param_info *M0 = ss_param_find("M0"), *Km = ss_param_find("Km");
    int r0 = ss_branch_bif2(&p, M0, 7500, 30000, Km, -14000, -4000, 2, &o, &D, &e);
    o.min_points2 = SS_ONSET_CHART_HOPF_POINTS;
    int r1 = ss_branch_bif2(&p, M0, 7500, 30000, Km, -14000, -4000, 2, &o, &F, &e);
    CHECK(r0 == SS_OK && r1 == SS_OK, "bif2 -14000 .. -4000: %s", e.msg);
    const ss_curve2 *hd = NULL, *hf = NULL;
    for (int k = 0; r0 == SS_OK && k < D.ncurves; k++)
      if (D.curves[k].kind == SS_SP_HOPF && (!hd || D.curves[k].n > hd->n)) hd = &D.curves[k];
    for (int k = 0; r1 == SS_OK && k < F.ncurves; k++)
      if (F.curves[k].kind == SS_SP_HOPF && (!hf || F.curves[k].n > hf->n)) hf = &F.curves[k];
    CHECK(hd && hf, "the Hopf curves");
    if (hd && hf) {
      printf("Hopf curve over Km -14000 .. -4000: %zu points (default steps %zu)\n", hf->n, hd->n);
      CHECK(hd->n < SS_ONSET_CHART_HOPF_POINTS, "the default steps: %zu points", hd->n);
      CHECK(hf->n >= SS_ONSET_CHART_HOPF_POINTS && hf->n < 2 * SS_ONSET_CHART_HOPF_POINTS,
            "min_points2: %zu points", hf->n);
      CHECK(hf->end[0] == SS_CEND_LIMIT2 && hf->end[1] == SS_CEND_LIMIT2 &&
                hf->pt[0].x2 == -14000 && hf->pt[hf->n - 1].x2 == -4000,
            "across the whole range: %g .. %g", hf->pt[0].x2, hf->pt[hf->n - 1].x2);
      CHECK_NEAR(hf->pt[0].x1, hd->pt[0].x1, 1e-6);
      CHECK_NEAR(hf->pt[hf->n - 1].x1, hd->pt[hd->n - 1].x1, 1e-6);
      /* each interior point against the default curve's segment around it: on the
       * curve the chords are within 7e-4 Nm of the finer points */
      double dmax = 0, gmax = 0;
      for (size_t i = 1; i + 1 < hf->n; i++) {
        const ss_curve2_point *q = &hf->pt[i];
        gmax = fmax(gmax, fabs(q->x2 - hf->pt[i - 1].x2));
        for (size_t j = 0; j + 1 < hd->n; j++) {
          const ss_curve2_point *a = &hd->pt[j], *b = &hd->pt[j + 1];
          if ((a->x2 - q->x2) * (b->x2 - q->x2) > 0) continue;
          double f = (q->x2 - a->x2) / (b->x2 - a->x2);
          dmax = fmax(dmax, fabs(a->x1 + f * (b->x1 - a->x1) - q->x1));
        }
      }
      printf("  the finer points off the default curve's chords by at most %.3g Nm; largest "
             "step %.1f Nms/rad\n", dmax, gmax);
      CHECK(dmax < 0.01, "the finer curve's points on the default's: %.3g Nm", dmax);
      CHECK(gmax <= 10000.0 / (SS_ONSET_CHART_HOPF_POINTS - 1) + 1e-6, "step in Km %.3f", gmax);
    }
    if (r0 == SS_OK) ss_bif2_free(&D);
    if (r1 == SS_OK) ss_bif2_free(&F);
  }

  /* ---- a stop flag set: SS_EINTR, nothing invented ---- */
  {
    volatile sig_atomic_t stop = 1;
    ss_branch_opts o;
    ss_branch_opts_default(&o);
    o.stop = &stop;
    rc = ss_branch_steady(&p, ss_param_find("M0"), 10000, 20000, &o, &B, &e);
    CHECK(rc == SS_EINTR, "stopped: %d %s", rc, e.msg);
    ss_branches_free(&B);
    rc = ss_branch_bif2(&p, ss_param_find("M0"), 153, 153000, ss_param_find("Km"), -20000, -5000, 4,
                        &o, &C, &e);
    CHECK(rc == SS_EINTR && C.n == 0 && C.ncurves == 0, "bif2 stopped: %d", rc);
    ss_bif2_free(&C);
  }

  /* ---- bad input ---- */
  e.code = 0;
  rc = ss_branch_steady(&p, ss_param_find("rtol"), 1e-9, 1e-8, NULL, &B, &e);
  CHECK(rc == SS_EINVAL && strstr(e.msg, "rtol"), "rtol refused: %s", e.msg);
  ss_branches_free(&B);
  rc = ss_branch_steady(&p, ss_param_find("friction"), 0, 1, NULL, &B, &e);
  CHECK(rc == SS_EINVAL, "friction refused: %s", e.msg);
  ss_branches_free(&B);
  rc = ss_branch_steady(&p, ss_param_find("M0"), 2, 1, NULL, &B, &e);
  CHECK(rc == SS_EINVAL && strstr(e.msg, "FROM < TO"), "reversed range: %s", e.msg);
  ss_branches_free(&B);
  rc = ss_branch_steady(&p, ss_param_find("M0"), 0, 2e7, NULL, &B, &e);
  CHECK(rc == SS_EINVAL && strstr(e.msg, "M0"), "beyond the table: %s", e.msg);
  ss_branches_free(&B);
  rc = ss_branch_bif2(&p, ss_param_find("M0"), 1, 2, ss_param_find("M0"), 1, 2, 2, NULL, &C, &e);
  CHECK(rc == SS_EINVAL, "the same parameter twice: %s", e.msg);
  ss_bif2_free(&C);
  return check_result("test_branch");
}
