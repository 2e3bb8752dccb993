/* The steady states of a described drive (ss_system_steady) against the
 * paper's own equilibria (ss_equilibria_find, written for the three masses)
 * on the paper's drive: the same sliding states, slips and eigenvalues, at
 * the paper's M0 and Km, at 17000 Nm, at Km -5000 (a fold) and on the
 * Polach law; and the damped drive's states: the same slips (dampers do no
 * work on a steady state) with every eigenvalue's real part moved left.
 * Every shipped drive at several motor lines against a dense scan written
 * here: the balance of each part's rigid motion straight from
 * ss_system_rhs, its sign changes on a grid sixteen times as fine (one part)
 * or, for the bogie's two wheelsets on one converter, the cells of a 2-D
 * grid over both slips (with the law's kinks b and b + delta on it) where
 * both balances change sign, each refined by Newton's method: the same
 * states, none missed and none extra. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_eigen.h>

#include "check.h"
#include "stickslip/analysis.h"

static void compare(const ss_params *p, const char *what) {
  ss_equilibria E;
  ss_error e = {0};
  CHECK(ss_equilibria_find(p, NULL, &E, &e) == SS_OK, "%s", e.msg);
  ss_drive d;
  ss_drive_from_params(p, &d);
  ss_system s;
  CHECK(ss_system_build(&d, (int)p->friction, p->eps, &s, &e) == SS_OK, "%s", e.msg);
  ss_sys_steadies S;
  CHECK(ss_system_steady(&s, &S, &e) == SS_OK, "%s", e.msg);
  int k = 0, sliding = 0;
  for (int i = 0; i < E.n; i++) {
    const ss_equilibrium *q = &E.eq[i];
    if (q->kind == SS_EQ_STUCK) continue;
    sliding++;
    CHECK(k < S.n, "%s: the paper's state at s = %.9g is missing", what, q->s);
    if (k >= S.n) break;
    const ss_sys_steady *t = &S.st[k++];
    CHECK_REL(t->sigma, q->s, 1e-9);
    CHECK_REL(t->slip[0], q->s, 1e-9);
    CHECK_REL(t->torque[1], q->Mt, 1e-9);
    /* twists: th2 - th1 = Mt / k1 (the paper's twist) */
    CHECK_REL(t->y[1] - t->y[0], q->twist, 1e-7);
    CHECK(t->neig == q->neig, "%s: %d eigenvalues against %d", what, t->neig, q->neig);
    for (int j = 0; j < t->neig && j < q->neig; j++) {
      double scale = hypot(q->eig[j].re, q->eig[j].im) + 1;
      CHECK(fabs(t->eig[j][0] - q->eig[j].re) <= 1e-7 * scale &&
                fabs(t->eig[j][1] - q->eig[j].im) <= 1e-7 * scale,
            "%s at s = %.6g: eigenvalue %d %.9g%+.9gi against the paper's %.9g%+.9gi", what, q->s,
            j, t->eig[j][0], t->eig[j][1], q->eig[j].re, q->eig[j].im);
    }
    CHECK(t->stable == q->stable, "%s at s = %.6g: stable %d against %d", what, q->s, t->stable,
          q->stable);
  }
  CHECK(S.n == sliding, "%s: %d sliding states against the paper's %d", what, S.n, sliding);
  printf("%s: %d sliding states as the paper's solver finds them\n", what, S.n);
}

/* Part P's balance, sum_j rho_j M_j z_j' at zero twists, with each part's
 * rates rolling scaled to its slip sig[part] and each contact's mode the
 * sign of its slip. */
static double balance(const ss_system *s, int P, const double *sig, double v) {
  double y[SS_SYS_NY_MAX] = {0}, f[SS_SYS_NY_MAX], h = 0;
  int mode[SS_DRIVE_CONTACTS_MAX];
  for (int j = 0; j < s->n; j++) y[s->n + j] = sig[s->part[j]] / v * s->rho[j];
  for (int c = 0; c < s->nc; c++) {
    double sl = ss_system_slip(s, c, y);
    mode[c] = sl > 0 ? SS_FORWARD : SS_BACKWARD;
  }
  ss_system_rhs(s, mode, y, f);
  for (int j = 0; j < s->n; j++)
    if (s->part[j] == P) h += s->rho[j] * s->M[j] * f[s->n + j];
  return h;
}

static int load(const char *dir, const char *file, ss_drive *d) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, file);
  char *text = check_slurp(path);
  ss_error e = {0};
  int rc = text ? ss_drive_parse(d, text, file, &e) : SS_EIO;
  CHECK(rc == SS_OK, "%s: %s", path, text ? e.msg : "cannot read");
  free(text);
  return rc;
}

/* One part: sign changes of its balance on 1000 points a decade, 1e-9 ..
 * 50 m/s each side, bisected; against ss_system_steady's list. */
static void scan_one(const ss_system *s, const char *what) {
  double v = s->contact[0].p.v, roots[64];
  int nr = 0;
  for (int side = -1; side <= 1; side += 2) {
    const int per = 1000, ng = per * 11 + 1;
    double sp = 0, hp = 0;
    for (int i = 0; i < ng; i++) {
      double sg[1] = {side * 1e-9 * pow(10, (double)i / per * (log10(50.0) + 9) / 11)};
      double h = balance(s, 0, sg, v);
      if (i && (h > 0) != (hp > 0) && nr < 64) {
        double lo = sp, hi = sg[0], hl = hp;
        for (int k = 0; k < 200 && fabs(hi - lo) > 1e-15 * fabs(hi); k++) {
          double m[1] = {0.5 * (lo + hi)}, hm = balance(s, 0, m, v);
          if ((hm > 0) == (hl > 0)) lo = m[0], hl = hm;
          else hi = m[0];
        }
        roots[nr++] = 0.5 * (lo + hi);
      }
      sp = sg[0], hp = h;
    }
  }
  ss_sys_steadies S;
  ss_error e = {0};
  CHECK(ss_system_steady(s, &S, &e) == SS_OK, "%s: %s", what, e.msg);
  CHECK(S.n == nr, "%s: %d states, the dense scan finds %d", what, S.n, nr);
  for (int i = 0; i < nr && i < S.n; i++)
    CHECK(fabs(S.st[i].sigma - roots[i]) <= 1e-9 * fabs(roots[i]) + 1e-14,
          "%s: state %d at %.12g, the scan's at %.12g", what, i, S.st[i].sigma, roots[i]);
  printf("%s: %d states, as the dense scan:", what, nr);
  for (int i = 0; i < nr; i++) printf(" %.9g", roots[i]);
  printf("\n");
}

/* Two parts on one converter: the cells of a log grid over (sigma1,
 * sigma2), 80 points a decade each side, where both balances change sign,
 * refined by Newton's method (central differences) from the cell's centre;
 * the roots, merged, against ss_system_steady's pairs. */
static void scan_two(const ss_system *s, const char *what) {
  double v = s->contact[0].p.v;
  /* the log grid, and the ends of the paper law's flat zone and blend
   * (b, b + delta), where it rises too steeply for any grid */
  enum { PER = 80, NL = PER * 11 + 1, NS = NL + 2, NG = 2 * NS };
  static double g[NG], h1[NG][NG], h2[NG][NG], a[NS];
  for (int i = 0; i < NL; i++) a[i] = 1e-9 * pow(10, (double)i / PER * (log10(50.0) + 9) / 11);
  a[NL] = 1e-5 * (1 + 1e-9), a[NL + 1] = 1.01e-5 * (1 + 1e-9);
  for (int i = NL; i < NS; i++) /* sorted in */
    for (int k = i; k > 0 && a[k] < a[k - 1]; k--) {
      double t = a[k];
      a[k] = a[k - 1], a[k - 1] = t;
    }
  for (int i = 0; i < NS; i++) g[NS - 1 - i] = -a[i], g[NS + i] = a[i];
  for (int i = 0; i < NG; i++)
    for (int j = 0; j < NG; j++) {
      double sg[2] = {g[i], g[j]};
      h1[i][j] = balance(s, 0, sg, v), h2[i][j] = balance(s, 1, sg, v);
    }
  double found[64][2];
  int nf = 0, cand = 0;
  for (int i = 0; i + 1 < NG; i++)
    for (int j = 0; j + 1 < NG; j++) {
      if (i == NS - 1 || j == NS - 1) continue; /* across zero slip: the law's jump */
      int p1 = 0, n1 = 0, p2 = 0, n2 = 0;
      for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++) {
          p1 += h1[i + a][j + b] > 0, n1 += h1[i + a][j + b] <= 0;
          p2 += h2[i + a][j + b] > 0, n2 += h2[i + a][j + b] <= 0;
        }
      if (!(p1 && n1 && p2 && n2)) continue;
      cand++;
      double x[2] = {0.5 * (g[i] + g[i + 1]), 0.5 * (g[j] + g[j + 1])}, r[2];
      int ok = 0;
      for (int it = 0; it < 200; it++) {
        r[0] = balance(s, 0, x, v), r[1] = balance(s, 1, x, v);
        if (fabs(r[0]) + fabs(r[1]) < 1e-7) {
          ok = 1;
          break;
        }
        double J[2][2];
        for (int k = 0; k < 2; k++) {
          double hk = 1e-7 * fabs(x[k]), xp[2] = {x[0], x[1]}, xm[2] = {x[0], x[1]};
          xp[k] += hk, xm[k] -= hk;
          J[0][k] = (balance(s, 0, xp, v) - balance(s, 0, xm, v)) / (2 * hk);
          J[1][k] = (balance(s, 1, xp, v) - balance(s, 1, xm, v)) / (2 * hk);
        }
        double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
        double d0 = (J[1][1] * r[0] - J[0][1] * r[1]) / det, d1 = (J[0][0] * r[1] - J[1][0] * r[0]) / det;
        /* stay on the cell's side of zero slip, and go down in |r| */
        double t = 1, r0 = fabs(r[0]) + fabs(r[1]), xn[2];
        for (; t > 1e-12; t /= 2) {
          xn[0] = x[0] - t * d0, xn[1] = x[1] - t * d1;
          if (xn[0] * x[0] <= 0 || xn[1] * x[1] <= 0) continue;
          if (fabs(balance(s, 0, xn, v)) + fabs(balance(s, 1, xn, v)) < r0) break;
        }
        if (!(t > 1e-12)) break;
        x[0] = xn[0], x[1] = xn[1];
      }
      if (!ok) continue;
      int dup = 0;
      for (int k = 0; k < nf; k++)
        dup |= fabs(found[k][0] - x[0]) <= 1e-7 * fabs(x[0]) && fabs(found[k][1] - x[1]) <= 1e-7 * fabs(x[1]);
      if (!dup && nf < 64) found[nf][0] = x[0], found[nf][1] = x[1], nf++;
    }
  ss_sys_steadies S;
  ss_error e = {0};
  CHECK(ss_system_steady(s, &S, &e) == SS_OK, "%s: %s", what, e.msg);
  CHECK(S.n == nf, "%s: %d states, the 2-D scan finds %d (of %d cells)", what, S.n, nf, cand);
  for (int k = 0; k < nf; k++) {
    int hit = 0;
    for (int i = 0; i < S.n; i++)
      hit |= S.st[i].part == 0 && S.st[i].other == 1 &&
             fabs(S.st[i].sigma - found[k][0]) <= 1e-6 * fabs(found[k][0]) &&
             fabs(S.st[i].sigma_other - found[k][1]) <= 1e-6 * fabs(found[k][1]);
    CHECK(hit, "%s: the scan's state (%.9g, %.9g) is missing", what, found[k][0], found[k][1]);
  }
  printf("%s: %d states, as the 2-D scan (%d cells):", what, nf, cand);
  for (int k = 0; k < nf; k++) printf(" (%.6g, %.6g)", found[k][0], found[k][1]);
  printf("\n");
}

/* eq 10 and its derivative, written out (the blend is far away). */
static double tau10(const ss_params *p, double s, double *d1) {
  double x = s - p->b, e = exp(-p->c * pow(s, p->beta)), t = p->a * pow(x, p->alpha) * e;
  *d1 = t * (p->alpha / x - p->c * p->beta * pow(s, p->beta - 1));
  return p->tau0 + t;
}

/* The largest real part of the paper's 5 x 5 linearisation (twists, rates)
 * at the steady slip s, the rotor's slope km (Km for the paper's drive and
 * a bogie's motion of both wheelsets together, 0 for the wheelsets against
 * each other: the converter's mean of the two lines does not change). */
static double max_re5(const ss_params *p, double s, double km) {
  double d1, u = p->u;
  tau10(p, s, &d1);
  double d = p->r * p->r * p->Q * d1;
  double A[25] = {0, 0, -1, 1, 0,
                  0, 0, 0, -u, 1,
                  p->k1 / p->I, 0, -d / p->I, 0, 0,
                  -p->k1 / p->Ip, u * p->kr / p->Ip, 0, -d / p->Ip, 0,
                  0, -p->kr / p->Ir, 0, 0, km / p->Ir};
  gsl_matrix_view m = gsl_matrix_view_array(A, 5, 5);
  gsl_vector_complex *ev = gsl_vector_complex_alloc(5);
  gsl_eigen_nonsymm_workspace *w = gsl_eigen_nonsymm_alloc(5);
  gsl_eigen_nonsymm(&m.matrix, ev, w);
  double best = -INFINITY;
  for (int i = 0; i < 5; i++) best = fmax(best, GSL_REAL(gsl_vector_complex_get(ev, (size_t)i)));
  gsl_eigen_nonsymm_free(w);
  gsl_vector_complex_free(ev);
  return best;
}

/* The Hopf point in M0 of the written-out linearisation: bisection on the
 * slip from eq 10's maximum; M0 from the steady state's balance. */
static double hopf5(const ss_params *p, double km) {
  double lo = 0.02, hi = 0.03, d1;
  for (int k = 0; k < 200; k++) {
    double m = 0.5 * (lo + hi);
    tau10(p, m, &d1);
    if (d1 > 0) lo = m;
    else hi = m;
  }
  hi = lo + 0.01;
  for (int k = 0; k < 200; k++) {
    double m = 0.5 * (lo + hi);
    if (max_re5(p, m, km) < 0) lo = m;
    else hi = m;
  }
  return 2 * p->r * p->Q * tau10(p, lo, &d1) / p->u - p->Km * p->u * lo / p->r;
}

/* Hopf points in a parameter of a description: the paper's drive (and
 * damped) against ss_branch_steady; the bogie's state with both wheelsets
 * alike loses stability first in the wheelsets' motion against each other,
 * whose motor slope the converter's mean cancels, a real eigenvalue at eq
 * 10's maximum: against the written-out 5 x 5 with the rotor's slope 0. */
static void test_hopf(const char *dir) {
  ss_params p;
  ss_params_default(&p);
  for (int damped = 0; damped < 2; damped++) {
    ss_drive d;
    if (load(dir, damped ? "paper-damped.drive" : "paper.drive", &d)) return;
    ss_sys_hopfs H;
    ss_error e = {0};
    CHECK(ss_system_hopf(&d, "M0", 14000, 16500, 11, &H, &e) == SS_OK, "%s", e.msg);
    ss_params q = p;
    q.c1 = damped ? 325 : 0, q.cr = damped ? 63 : 0;
    ss_branches B;
    CHECK(ss_branch_steady(&q, ss_param_find("M0"), 14000, 16500, NULL, &B, &e) == SS_OK, "%s",
          e.msg);
    double ref = INFINITY, fref = NAN;
    for (int i = 0; i < B.nsp; i++)
      if (B.sp[i].kind == SS_SP_HOPF && B.sp[i].x < ref) ref = B.sp[i].x, fref = B.sp[i].freq;
    ss_branches_free(&B);
    CHECK(H.n >= 1, "no Hopf point");
    if (H.n < 1) continue;
    printf("%s: Hopf M0 %.6f Nm %.4f Hz (branch steady: %.6f Nm %.4f Hz)\n",
           damped ? "paper-damped" : "paper", H.h[0].x, H.h[0].freq, ref, fref);
    CHECK(fabs(H.h[0].x - ref) < 1e-4, "Hopf %.9g against %.9g", H.h[0].x, ref);
    CHECK(fabs(H.h[0].freq - fref) < 1e-4 && H.h[0].gains == 1 && !H.h[0].real,
          "freq %g against %g", H.h[0].freq, fref);
  }
  ss_drive d;
  if (load(dir, "bogie.drive", &d)) return;
  ss_sys_hopfs H;
  ss_error e = {0};
  CHECK(ss_system_hopf(&d, "M0", 14000, 16500, 11, &H, &e) == SS_OK, "%s", e.msg);
  double sym = hopf5(&p, p.Km), anti = hopf5(&p, 0);
  const ss_sys_hopf *h = NULL;
  for (int i = 0; i < H.n; i++)
    if (H.h[i].other == 1 && fabs(H.h[i].sigma - H.h[i].sigma_other) < 1e-6 && !h) h = &H.h[i];
  CHECK(h != NULL, "bogie: the state with both wheelsets alike never loses stability (%d points)",
        H.n);
  if (!h) return;
  printf("bogie: the alike state loses stability at M0 %.6f Nm (%s, %.4f Hz); written out: "
         "together a Hopf point at %.6f, against each other at %.6f Nm\n", h->x,
         h->real ? "a real eigenvalue" : "a Hopf point", h->freq, sym, anti);
  /* against each other first, at eq 10's maximum: the converter's mean has
   * no slope for that motion and the friction none there, so a real
   * eigenvalue (the wheelsets part) and, without dampers, the axle pair of
   * that motion cross together */
  CHECK(anti < sym, "the wheelsets part (%.9g) before the Hopf point (%.9g)", anti, sym);
  CHECK(h->gains == 1, "bogie: stable below");
  CHECK(fabs(h->x - anti) < 1e-3, "bogie: stability lost at %.9g against %.9g", h->x, anti);
}

static void shipped(const char *dir) {
  const char *files[] = {"paper.drive", "paper-damped.drive", "split-adhesion.drive",
                         "quill.drive", "bogie.drive"};
  /* the default motor line, above the Hopf point, near the fold, Km 0 */
  const double lines[][2] = {{15300, -10000}, {17000, -10000}, {13460, -5000}, {9000, 0},
                             {15134.3, -10000},  /* and where the bogie's wheelsets part */
                             /* on the law's steep rise: a step of one wheelset's slip
                              * carries the other's a thousand times as far */
                             {8000, -10000}, {3000, -10000}};
  for (size_t f = 0; f < sizeof files / sizeof files[0]; f++)
    for (size_t l = 0; l < sizeof lines / sizeof lines[0]; l++) {
      ss_drive d;
      if (load(dir, files[f], &d)) return;
      ss_error e = {0};
      for (int m = 0; m < d.n_motors; m++) d.motor[m].M0 = lines[l][0], d.motor[m].Km = lines[l][1];
      ss_system s;
      CHECK(ss_system_build(&d, SS_FRICTION_EXACT, 1e-4, &s, &e) == SS_OK, "%s", e.msg);
      char what[128];
      snprintf(what, sizeof what, "%s M0 %g Km %g", files[f], lines[l][0], lines[l][1]);
      if (s.nparts == 1) scan_one(&s, what);
      else scan_two(&s, what);
    }
}

int main(int argc, char **argv) {
  ss_params p;
  ss_params_default(&p);
  compare(&p, "M0 15300");
  p.M0 = 17000;
  compare(&p, "M0 17000");
  ss_params_default(&p);
  p.Km = -5000;
  p.M0 = 13460;
  compare(&p, "Km -5000, M0 13460 (near the fold)");
  p.M0 = 14000;
  compare(&p, "Km -5000, M0 14000");
  ss_params_default(&p);
  p.law = SS_LAW_POLACH;
  p.M0 = 9000;
  p.Km = 0;
  compare(&p, "polach, M0 9000");

  /* the damped drive: same slips, every mode damped more */
  ss_params_default(&p);
  ss_drive d;
  ss_drive_from_params(&p, &d);
  ss_system s0, s1;
  ss_error e = {0};
  ss_system_build(&d, 0, 1e-4, &s0, &e);
  d.link[0].c = 325, d.link[1].c = 63;
  CHECK(ss_system_build(&d, 0, 1e-4, &s1, &e) == SS_OK, "%s", e.msg);
  ss_sys_steadies A, B;
  CHECK(ss_system_steady(&s0, &A, &e) == SS_OK && ss_system_steady(&s1, &B, &e) == SS_OK, "%s",
        e.msg);
  CHECK(A.n == B.n, "damping changed the number of states: %d, %d", A.n, B.n);
  for (int i = 0; i < A.n && i < B.n; i++) {
    CHECK_REL(B.st[i].sigma, A.st[i].sigma, 1e-12);
    /* the oscillatory pairs (im > 0) move left */
    for (int j = 0; j < A.st[i].neig; j++)
      if (A.st[i].eig[j][1] > 1)
        for (int k = 0; k < B.st[i].neig; k++)
          if (fabs(B.st[i].eig[k][1] - A.st[i].eig[j][1]) < 0.05 * A.st[i].eig[j][1])
            CHECK(B.st[i].eig[k][0] < A.st[i].eig[j][0], "state %d: %g + %gi not damped (%g)", i,
                  A.st[i].eig[j][0], A.st[i].eig[j][1], B.st[i].eig[k][0]);
  }
  printf("damped: max Re of the forward state %.4f -> %.4f 1/s\n", A.st[A.n - 1].max_re,
         B.st[B.n - 1].max_re);
  shipped(argc > 1 ? argv[1] : "share/drives");
  test_hopf(argc > 1 ? argv[1] : "share/drives");
  return check_result("netsteady");
}
