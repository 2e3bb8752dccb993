/* Equilibria: residuals, counts in constructed cases (zero to three roots,
 * near a tangency, backward and stuck states), branches, and eigenvalues
 * against those of a finite-difference Jacobian. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip/analysis.h"

static ss_equilibria find(const ss_params *p) {
  ss_equilibria e;
  ss_error err = {0};
  int rc = ss_equilibria_find(p, NULL, &e, &err);
  CHECK(rc == SS_OK, "M0 %g Km %g: %s", p->M0, p->Km, err.msg);
  if (rc) e.n = 0;
  return e;
}

static int count_kind(const ss_equilibria *e, int kind) {
  int n = 0;
  for (int i = 0; i < e->n; i++) n += e->eq[i].kind == kind;
  return n;
}

/* Residual (u/2)Mm - Mt relative to r Q: the root tolerance xtol = 1e-13 in
 * slip times the slope gives far less than 1e-9 of r Q. */
static void check_residuals(const ss_params *p, const ss_equilibria *e) {
  for (int i = 0; i < e->n; i++) {
    const ss_equilibrium *q = &e->eq[i];
    double Mt = q->kind == SS_EQ_STUCK ? q->Mt
                : q->s > 0             ? p->r * p->Q * ss_tau_pos(p, q->s, NULL, NULL)
                                       : -p->r * p->Q * ss_tau_pos(p, -q->s, NULL, NULL);
    double res = 0.5 * p->u * (p->M0 + p->Km * p->u * q->s / p->r) - Mt;
    double tol = q->tangent ? 1e-6 * p->r * p->Q : 1e-9 * p->r * p->Q;
    CHECK(fabs(res) <= tol, "eq %d (s = %g): residual %g Nm", i, q->s, res);
  }
}

/* Eigenvalues of the linearisation by central differences of ss_rhs in the
 * relative coordinates x = (th2-th1, thr-u th2, z1, z2, zr). */
static void fd_matrix(const ss_params *p, double s, double A[25]) {
  int mode[2] = {s < 0 ? SS_BACKWARD : SS_FORWARD, s < 0 ? SS_BACKWARD : SS_FORWARD};
  double z = s / p->r;
  double x0[5] = {0, 0, z, z, p->u * z};
  for (int j = 0; j < 5; j++) {
    double col[2][5];
    double h = 1e-7 * (fabs(x0[j]) > 1e-3 ? fabs(x0[j]) : 1e-3);
    for (int sgn = 0; sgn < 2; sgn++) {
      double x[5];
      memcpy(x, x0, sizeof x);
      x[j] += sgn ? h : -h;
      double y[SS_NY] = {0}, yd[SS_NY];
      y[SS_TH1] = 0;
      y[SS_TH2] = x[0];
      y[SS_THR] = x[1] + p->u * x[0];
      y[SS_Z1] = x[2], y[SS_Z2] = x[3], y[SS_ZR] = x[4];
      ss_rhs(p, mode, y, yd);
      col[sgn][0] = yd[SS_TH2] - yd[SS_TH1];
      col[sgn][1] = yd[SS_THR] - p->u * yd[SS_TH2];
      col[sgn][2] = yd[SS_Z1], col[sgn][3] = yd[SS_Z2], col[sgn][4] = yd[SS_ZR];
    }
    for (int i = 0; i < 5; i++) A[i * 5 + j] = (col[1][i] - col[0][i]) / (2 * h);
  }
}

static void check_eigen_fd(const ss_params *p, const ss_equilibrium *q) {
  double A[25], B[25];
  fd_matrix(p, q->s, A);
  ss_linearise(p, q->s, B);
  double big = 0;
  for (int i = 0; i < 25; i++) big = fmax(big, fabs(B[i]));
  for (int i = 0; i < 25; i++)
    CHECK(fabs(A[i] - B[i]) <= 1e-6 * big, "s = %g: A[%d] fd %g analytic %g", q->s, i, A[i], B[i]);
  ss_eigen ev[5];
  ss_error err;
  CHECK(ss_eigen_solve(A, 5, ev, &err) == SS_OK, "%s", err.msg);
  double scale = 0;
  for (int k = 0; k < 5; k++) scale = fmax(scale, hypot(ev[k].re, ev[k].im));
  /* eigenvalues agree to 1e-5 of the spectral radius (FD error ~1e-7) */
  for (int k = 0; k < 5; k++) {
    double best = INFINITY;
    for (int l = 0; l < 5; l++)
      best = fmin(best, hypot(ev[k].re - q->eig[l].re, ev[k].im - q->eig[l].im));
    CHECK(best <= 1e-5 * scale, "s = %g: fd eigenvalue %g%+gi has no match (%g)", q->s, ev[k].re,
          ev[k].im, best);
  }
  /* eigenvectors: A v = lambda v */
  for (int k = 0; k < q->neig; k++) {
    const ss_eigen *e = &q->eig[k];
    double r = 0;
    for (int i = 0; i < 5; i++) {
      double re = -(e->re * e->vec_re[i] - e->im * e->vec_im[i]);
      double im = -(e->re * e->vec_im[i] + e->im * e->vec_re[i]);
      for (int j = 0; j < 5; j++) re += B[i * 5 + j] * e->vec_re[j], im += B[i * 5 + j] * e->vec_im[j];
      r = fmax(r, hypot(re, im));
    }
    CHECK(r <= 1e-9 * scale, "eigenvector %d residual %g", k, r);
  }
}

int main(void) {
  ss_params p;
  ss_params_default(&p);
  ss_characteristic ch;
  ss_error err;
  CHECK(ss_characteristic_compute(&p, SS_CHAR_EXACT, NULL, &ch, &err) == SS_OK, "%s", err.msg);

  /* paper case M0 = 15300, Km = -10000: one state, descending, unstable */
  ss_equilibria e = find(&p);
  CHECK(e.n == 1, "paper case: %d equilibria", e.n);
  if (e.n == 1) {
    const ss_equilibrium *q = &e.eq[0];
    CHECK(q->kind == SS_EQ_FORWARD && q->branch == SS_BRANCH_DESCENDING, "kind %d branch %d",
          q->kind, q->branch);
    CHECK(!q->stable && q->max_re > 0, "paper case unstable: max_re %g", q->max_re);
    CHECK(q->s > ch.s_M && q->s < ch.s_I, "between M and I: s = %g", q->s);
    CHECK_NEAR(q->w, 3.2409, 1e-4);
    CHECK(q->neig == 5, "5 eigenvalues");
    CHECK(q->eig[0].im != 0 && q->eig[0].freq > 1, "oscillatory instability: f = %g Hz",
          q->eig[0].freq);
    CHECK_NEAR(q->eig[0].zeta, -q->eig[0].re / hypot(q->eig[0].re, q->eig[0].im), 1e-15);
    CHECK_NEAR(q->Mshaft, q->Mt, 0);
    CHECK_NEAR(q->twist * p.k1, q->Mt, 1e-9);
    check_eigen_fd(&p, q);
  }
  check_residuals(&p, &e);

  /* M0 = 17000: also one descending, unstable state */
  ss_params q = p;
  q.M0 = 17000;
  e = find(&q);
  CHECK(e.n == 1 && e.eq[0].branch == SS_BRANCH_DESCENDING && !e.eq[0].stable, "M0 = 17000");
  check_residuals(&q, &e);
  if (e.n) check_eigen_fd(&q, &e.eq[0]);

  /* three forward roots: a shallow falling line cuts the rise, the
   * descending branch and the tail */
  q = p;
  q.M0 = 8000;
  q.Km = -1000;
  e = find(&q);
  CHECK(e.n == 3 && count_kind(&e, SS_EQ_FORWARD) == 3, "three roots: %d", e.n);
  if (e.n == 3) {
    CHECK(e.eq[0].branch == SS_BRANCH_ASCENDING && e.eq[1].branch == SS_BRANCH_DESCENDING &&
              e.eq[2].branch == SS_BRANCH_DESCENDING,
          "branches %d %d %d", e.eq[0].branch, e.eq[1].branch, e.eq[2].branch);
    CHECK(e.eq[0].s < e.eq[1].s && e.eq[1].s < e.eq[2].s, "sorted by slip");
    CHECK(e.eq[0].stable, "the ascending state is stable");
    for (int i = 0; i < 3; i++) check_eigen_fd(&q, &e.eq[i]);
  }
  check_residuals(&q, &e);

  /* two roots: a horizontal line below the maximum */
  q = p;
  q.Km = 0;
  q.M0 = 10000;
  e = find(&q);
  CHECK(e.n == 2 && e.eq[0].branch == SS_BRANCH_ASCENDING &&
            e.eq[1].branch == SS_BRANCH_DESCENDING,
        "two roots: %d", e.n);
  check_residuals(&q, &e);

  /* zero: a horizontal line above the maximum */
  q.M0 = 20000;
  e = find(&q);
  CHECK(e.n == 0, "no root: %d", e.n);

  /* near the tangency with the maximum: 1e-8 below gives two roots close to
   * M on either side, 1e-8 above none (the grid spacing there is ~5e-4 m/s,
   * the two roots ~1e-5 m/s apart: only the minimum search finds them) */
  double Mtan = 2 * ch.m_M / p.u;
  q.M0 = Mtan * (1 - 1e-8);
  e = find(&q);
  CHECK(e.n == 2, "just below the tangency: %d roots", e.n);
  if (e.n == 2) {
    CHECK(e.eq[0].s < ch.s_M && e.eq[1].s > ch.s_M, "on either side of M: %.12g %.12g (M %.12g)",
          e.eq[0].s, e.eq[1].s, ch.s_M);
    CHECK(e.eq[1].s - e.eq[0].s < 1e-3, "close pair");
    CHECK(e.eq[0].branch == SS_BRANCH_ASCENDING && e.eq[1].branch == SS_BRANCH_DESCENDING,
          "branches");
  }
  check_residuals(&q, &e);
  q.M0 = Mtan * (1 + 1e-8);
  e = find(&q);
  CHECK(e.n == 0, "just above the tangency: %d roots", e.n);
  /* at the tangency itself: one tangent root (or a pair closer than 1e-4) */
  q.M0 = Mtan;
  e = find(&q);
  CHECK((e.n == 1 && e.eq[0].tangent) ||
            (e.n == 2 && fabs(e.eq[1].s - e.eq[0].s) < 1e-4),
        "at the tangency: %d roots", e.n);
  if (e.n >= 1) CHECK_NEAR(e.eq[0].s, ch.s_M, 1e-4);

  /* a second tangency, on the convex tail beyond I: the falling line
   * (Km = -1000) touches the convex curve from below where their slopes
   * agree; 1e-8 higher the line cuts it twice next to the touching point
   * (three roots in all), 1e-8 lower only the ascending root is left */
  {
    q = p;
    q.Km = -1000;
    double k = 0.5 * q.u * q.u * q.Km, lo = ch.w_I, hi = 10, d1;
    for (int it = 0; it < 200; it++) { /* dMt/dw = k on the tail (increasing) */
      double mid = 0.5 * (lo + hi);
      ss_tau_pos(&q, q.r * mid - q.v, &d1, NULL);
      if (q.r * q.Q * q.r * d1 < k) lo = mid; else hi = mid;
    }
    double wt = 0.5 * (lo + hi);
    double mt = q.r * q.Q * ss_tau_pos(&q, q.r * wt - q.v, NULL, NULL);
    double M0t = 2 * mt / q.u - q.Km * q.u * (wt - q.v / q.r);
    q.M0 = M0t * (1 + 1e-8);
    e = find(&q);
    CHECK(e.n == 3, "above the tail tangency: %d roots", e.n);
    if (e.n == 3) {
      double st = q.r * wt - q.v;
      CHECK(e.eq[1].s < st && e.eq[2].s > st, "pair around the tangency %g: %g %g", st, e.eq[1].s,
            e.eq[2].s);
      CHECK(e.eq[1].branch == SS_BRANCH_DESCENDING && e.eq[2].branch == SS_BRANCH_DESCENDING,
            "both descending");
    }
    check_residuals(&q, &e);
    q.M0 = M0t * (1 - 1e-8);
    e = find(&q);
    CHECK(e.n == 1 && e.eq[0].branch == SS_BRANCH_ASCENDING, "below the tail tangency: %d", e.n);
  }

  /* backward: a braking torque, mirrored pair */
  q = p;
  q.Km = 0;
  q.M0 = -10000;
  e = find(&q);
  CHECK(e.n == 2 && count_kind(&e, SS_EQ_BACKWARD) == 2, "backward pair: %d", e.n);
  if (e.n == 2) {
    CHECK(e.eq[0].s < e.eq[1].s && e.eq[1].s < 0, "backward sorted %g %g", e.eq[0].s, e.eq[1].s);
    CHECK(e.eq[1].branch == SS_BRANCH_ASCENDING && e.eq[0].branch == SS_BRANCH_DESCENDING,
          "branches of |s|");
    CHECK_NEAR(e.eq[0].Mt, 0.5 * q.u * q.M0, 1e-6);
    check_eigen_fd(&q, &e.eq[0]);
  }
  check_residuals(&q, &e);

  /* stuck: (u/2) M0 inside the static bound, rotor damped by Km < 0 */
  q = p;
  q.M0 = 2000;
  q.Km = -1000;
  e = find(&q);
  CHECK(e.n == 1 && e.eq[0].kind == SS_EQ_STUCK && e.eq[0].stable, "stuck state");
  if (e.n == 1) {
    CHECK_NEAR(e.eq[0].bound_margin, q.r * q.Q * q.tau0 - 0.5 * q.u * q.M0, 1e-9);
    CHECK(e.eq[0].neig == 2, "rotor modes");
    /* lambda^2 - (Km/Ir) lambda + kr/Ir = 0 */
    CHECK_NEAR(2 * e.eq[0].eig[0].re, q.Km / q.Ir, 1e-9);
    CHECK_REL(e.eq[0].eig[0].re * e.eq[0].eig[0].re + e.eq[0].eig[0].im * e.eq[0].eig[0].im,
              q.kr / q.Ir, 1e-12);
  }
  /* with the regularised law no stuck state is listed */
  q.friction = SS_FRICTION_REGULARISED;
  e = find(&q);
  CHECK(count_kind(&e, SS_EQ_STUCK) == 0, "regularised: no stuck state");
  /* ... but a sliding state on the tanh rise, (u/2) M0 = r Q tanh(s/eps) tau0 */
  CHECK(e.n == 1 && e.eq[0].kind == SS_EQ_FORWARD && e.eq[0].branch == SS_BRANCH_ASCENDING,
        "regularised: %d states", e.n);
  if (e.n == 1) {
    double res = 0.5 * q.u * (q.M0 + q.Km * q.u * e.eq[0].s / q.r) -
                 q.r * q.Q * ss_tau_reg(&q, e.eq[0].s, NULL, NULL);
    CHECK(fabs(res) < 1e-9 * q.r * q.Q, "regularised residual %g", res);
    CHECK(e.eq[0].s > 0 && e.eq[0].s < 3 * q.eps, "s = %g", e.eq[0].s);
    CHECK(e.eq[0].stable, "stable creep state");
  }

  /* tracking */
  q = p;
  q.M0 = 8000;
  q.Km = -1000;
  e = find(&q);
  CHECK(ss_equilibria_track(&e, SS_TRACK_LARGEST_SLIP) == 2, "largest slip");
  CHECK(ss_equilibria_track(&e, SS_TRACK_MOST_STABLE) == 0, "most stable");
  /* issue 11 item 2: every root is searched for, however far out.  The
   * motor line (u/2)(M0 + Km u s/r) meets the plateau r Q tau0 at
   * s = (M0 - 2 r Q tau0/u) r / (|Km| u) = 14.719 m/s for M0 20000, Km -200,
   * beyond the default grid's 10 m/s; with Km = +200 the backward root lies
   * at -19.53 m/s. */
  q = p;
  q.M0 = 20000;
  q.Km = -200;
  e = find(&q);
  double s_plateau = (q.M0 - 2 * q.r * q.Q * q.tau0 / q.u) * q.r / (200 * q.u);
  CHECK(e.n == 1 && e.complete, "M0 20000 Km -200: %d states, complete %d", e.n, e.complete);
  if (e.n == 1) {
    CHECK(e.eq[0].kind == SS_EQ_FORWARD && e.eq[0].branch == SS_BRANCH_DESCENDING,
          "kind %d branch %d", e.eq[0].kind, e.eq[0].branch);
    CHECK_REL(e.eq[0].s, s_plateau, 1e-6);
    CHECK(e.grid_s_max >= e.eq[0].s, "searched %g", e.grid_s_max);
  }
  check_residuals(&q, &e);
  q.Km = 200;
  e = find(&q);
  CHECK(e.n == 1 && e.complete && e.eq[0].kind == SS_EQ_BACKWARD, "M0 20000 Km 200: %d states",
        e.n);
  if (e.n == 1) CHECK_NEAR(e.eq[0].s, -(q.M0 + 2 * q.r * q.Q * q.tau0 / q.u) * q.r / (200 * q.u), 1e-6);
  check_residuals(&q, &e);
  /* c = 0: the law rises for ever; with Km = 0 the one root lies where
   * a (s-b)^alpha = (u/2) M0 / (r Q) - tau0, at 188 m/s for M0 = 1e5 */
  q = p;
  q.c = 0, q.Km = 0, q.M0 = 1e5;
  e = find(&q);
  CHECK(e.n == 1 && e.complete, "c 0 Km 0: %d states, complete %d", e.n, e.complete);
  if (e.n == 1)
    CHECK_REL(e.eq[0].s, q.b + pow((0.5 * q.u * q.M0 / (q.r * q.Q) - q.tau0) / q.a, 1 / q.alpha),
              1e-9);
  /* ... and with a rising motor line nothing bounds the slip of a root:
   * the range searched is said not to be complete */
  q.Km = 200;
  e = find(&q);
  CHECK(e.n == 0 && !e.complete && e.grid_s_max == 10, "c 0 Km 200: %d states, complete %d",
        e.n, e.complete);
  /* the paper's case is complete within the default 10 m/s */
  e = find(&p);
  CHECK(e.complete && e.grid_s_max == 10, "paper case: complete %d, s_max %g", e.complete,
        e.grid_s_max);

  /* issue 11 item 6: a root search that runs out of iterations is not
   * pushed as a root: with one Brent iteration either the search fails with
   * SS_ESOLVER or every root it gives meets the residual tolerance */
  {
    ss_analysis_opts o1;
    ss_analysis_opts_default(&o1);
    o1.max_iter = 1;
    int rc1 = ss_equilibria_find(&p, &o1, &e, &err);
    CHECK(rc1 == SS_ESOLVER || rc1 == SS_OK, "max_iter 1: rc %d", rc1);
    if (rc1 == SS_OK) check_residuals(&p, &e);
    else CHECK(strstr(err.msg, "did not converge") != NULL, "message: %s", err.msg);
  }

  /* invalid options */
  ss_analysis_opts o;
  ss_analysis_opts_default(&o);
  o.n_grid = 1;
  CHECK(ss_equilibria_find(&p, &o, &e, &err) == SS_EINVAL, "bad grid");
  return check_result("analysis equilibria");
}
