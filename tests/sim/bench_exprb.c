/* Experiment for issue 15 (not a test; README, benchmark section): an
 * exponential Rosenbrock method of order 4 (exprb43, Hochbruck, Ostermann
 * and Schweitzer 2009, embedded order 3; the phi functions from the
 * exponential of the augmented matrix) on the drive's sliding phases,
 * against CVODE's BDF, at equal end-state error:
 *   bench_exprb smooth [T]          alpha = 1: the smooth 47.7 Hz sliding
 *                                   self-oscillation, T s after 0.5 s
 *   bench_exprb stretches M0 TOL    the stretches of [5, 10] s where both
 *                                   wheels slide (output points between
 *                                   which no event occurs), exprb43 at TOL
 * The error of a state is the largest over the six mechanical states of
 * |y - y_ref| / (|y_ref| + 1e-3), y_ref from CVODE at rtol 1e-12. */
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip/sim.h"

enum { N = 6 };
static ss_params P;
static int MODE[2];

static void F(const double *u, double *f) {
  double y[SS_NY] = {0}, yd[SS_NY];
  memcpy(y, u, sizeof(double) * N);
  ss_rhs(&P, MODE, y, yd);
  memcpy(f, yd, sizeof(double) * N);
}
static void JAC(const double *u, double *J) {
  double y[SS_NY] = {0}, Jf[SS_NY * SS_NY];
  memcpy(y, u, sizeof(double) * N);
  ss_jac(&P, MODE, y, Jf);
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) J[i * N + j] = Jf[i * SS_NY + j];
}
/* phi_k(X), k = 1..4, of X (N x N) through the exponential of the augmented matrix */
static void phis(const double *X, double ph[5][N * N]) {
  enum { M = 5 * N };
  gsl_matrix *A = gsl_matrix_calloc(M, M), *E = gsl_matrix_alloc(M, M);
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) gsl_matrix_set(A, i, j, X[i * N + j]);
  for (int b = 0; b < 4; b++)
    for (int i = 0; i < N; i++) gsl_matrix_set(A, b * N + i, (b + 1) * N + i, 1);
  gsl_linalg_exponential_ss(A, E, GSL_PREC_DOUBLE);
  for (int k = 0; k < 5; k++)
    for (int i = 0; i < N; i++)
      for (int j = 0; j < N; j++) ph[k][i * N + j] = gsl_matrix_get(E, i, k * N + j);
  gsl_matrix_free(A), gsl_matrix_free(E);
}
static void mv(const double *A, const double *v, double *o) {
  for (int i = 0; i < N; i++) {
    o[i] = 0;
    for (int j = 0; j < N; j++) o[i] += A[i * N + j] * v[j];
  }
}
/* g_n(U) = F(U) - F(u) - J (U - u) */
static void gfun(const double *U, const double *u, const double *Fu, const double *J, double *g) {
  double FU[N], d[N], Jd[N];
  F(U, FU);
  for (int i = 0; i < N; i++) d[i] = U[i] - u[i];
  mv(J, d, Jd);
  for (int i = 0; i < N; i++) g[i] = FU[i] - Fu[i] - Jd[i];
}

/* u from t0 to t1 with the error of each step below 1 in the RMS norm of
 * weights rtol |u| + atol; the accepted steps, *rej the rejected ones. */
static long exprb43(double *u, double t0, double t1, double rtol, double atol, long *rej) {
  double t = t0, h = 1e-4;
  long steps = 0;
  *rej = 0;
  while (t < t1) {
    if (t + h > t1) h = t1 - t;
    double J[N * N], Fu[N], X[N * N], Xh[N * N], ph[5][N * N], phh[5][N * N];
    JAC(u, J);
    F(u, Fu);
    for (int i = 0; i < N * N; i++) X[i] = h * J[i], Xh[i] = 0.5 * h * J[i];
    phis(X, ph);
    phis(Xh, phh);
    double a[N], U2[N], U3[N], D2[N], D3[N], p1F[N], p1D2[N];
    mv(phh[1], Fu, a);
    for (int i = 0; i < N; i++) U2[i] = u[i] + 0.5 * h * a[i];
    gfun(U2, u, Fu, J, D2);
    mv(ph[1], Fu, p1F);
    mv(ph[1], D2, p1D2);
    for (int i = 0; i < N; i++) U3[i] = u[i] + h * (p1F[i] + p1D2[i]);
    gfun(U3, u, Fu, J, D3);
    double p3D2[N], p4D2[N], p3D3[N], p4D3[N], un[N], err = 0;
    mv(ph[3], D2, p3D2), mv(ph[4], D2, p4D2), mv(ph[3], D3, p3D3), mv(ph[4], D3, p4D3);
    for (int i = 0; i < N; i++) {
      un[i] = u[i] + h * (p1F[i] + 16 * p3D2[i] - 48 * p4D2[i] - 2 * p3D3[i] + 12 * p4D3[i]);
      double e = h * (-48 * p4D2[i] + 12 * p4D3[i]);
      double w = rtol * fmax(fabs(u[i]), fabs(un[i])) + atol;
      err += (e / w) * (e / w);
    }
    err = sqrt(err / N);
    double fac = err > 0 ? 0.9 * pow(err, -0.25) : 5;
    fac = fmin(5, fmax(0.2, fac));
    if (err <= 1) {
      memcpy(u, un, sizeof un);
      t += h;
      steps++;
    } else {
      ++*rej;
    }
    h *= fac;
  }
  return steps;
}

static double errnorm(const double *a, const double *ref) {
  double e = 0;
  for (int i = 0; i < N; i++) e = fmax(e, fabs(a[i] - ref[i]) / (fabs(ref[i]) + 1e-3));
  return e;
}

static int smooth(double T) {
  ss_params_default(&P);
  P.alpha = 1;
  double T0 = 0.5;
  ss_error e;
  ss_run *r0 = NULL;
  if (ss_simulate(&P, T0, NULL, &r0, &e)) { fprintf(stderr, "%s\n", e.msg); return 1; }
  ss_sim_state s = r0->end;
  ss_run_free(r0);
  printf("alpha = 1 from t = %g s (modes %d %d), %g s:\n", s.t, s.mode[0], s.mode[1], T);
  MODE[0] = s.mode[0], MODE[1] = s.mode[1];
  double ref[N];
  {
    ss_params q = P; q.rtol = 1e-12; q.atol = 1e-14;
    ss_run *r = NULL;
    if (ss_simulate_from(&q, &s, T, NULL, &r, &e)) { fprintf(stderr, "%s\n", e.msg); return 1; }
    memcpy(ref, r->y_final, sizeof ref);
    printf("reference rtol 1e-12: %ld steps, %zu events in the segment\n", (long)r->st.steps, r->nev);
    ss_run_free(r);
  }
  for (double rt = 1e-6; rt >= 1e-10; rt /= 10) {
    ss_params q = P; q.rtol = rt;
    ss_run *r = NULL;
    if (ss_simulate_from(&q, &s, T, NULL, &r, &e)) { fprintf(stderr, "%s\n", e.msg); return 1; }
    printf("CVODE BDF rtol %g: %7ld steps, %7ld rhs, end error %.2e\n", rt, (long)r->st.steps, (long)r->st.rhs_evals, errnorm(r->y_final, ref));
    ss_run_free(r);
  }
  for (double rt = 1e-6; rt >= 1e-11; rt /= 10) {
    double u[N];
    memcpy(u, s.y, sizeof u);
    long rej;
    long n = exprb43(u, 0, T, rt, rt * 1e-3, &rej);
    printf("exprb43   tol %g: %7ld steps (%ld rejected), end error %.2e\n", rt, n, rej, errnorm(u, ref));
  }
  return 0;
}

static int stretches(double M0, double rt_ex) {
  ss_params_default(&P);
  P.M0 = M0;
  ss_error e;
  ss_run *r = NULL;
  if (ss_simulate(&P, 10, NULL, &r, &e)) { fprintf(stderr, "%s\n", e.msg); return 1; }
  long sb = 0, sx = 0, rejx = 0, nseg = 0;
  double dur = 0, eb = 0, ex = 0, eb6 = 0;
  long sb6 = 0;
  size_t k = 5000;
  while (k + 1 < r->n) {
    if (!(r->mode[2 * k] == 1 && r->mode[2 * k + 1] == 1)) { k++; continue; }
    size_t k2 = k;
    while (k2 + 1 < r->n && r->mode[2 * (k2 + 1)] == 1 && r->mode[2 * (k2 + 1) + 1] == 1) k2++;
    if (k2 - k >= 3) {
      /* from grid point k to k2 */
      ss_sim_state s;
      ss_sim_state_from_y(&P, r->t[k], r->y + k * SS_NY, &s);
      s.armed[0] = s.armed[1] = 1;
      double T = r->t[k2] - r->t[k];
      ss_params q = P; q.rtol = 1e-12; q.atol = 1e-14;
      ss_run *a = NULL, *b = NULL, *c = NULL;
      int ok = !ss_simulate_from(&q, &s, T, NULL, &a, &e) && a->nev == 0;
      ok = ok && !ss_simulate_from(&P, &s, T, NULL, &b, &e) && b->nev == 0;
      q = P; q.rtol = 1e-6;
      ok = ok && !ss_simulate_from(&q, &s, T, NULL, &c, &e) && c->nev == 0;
      if (ok) {
        MODE[0] = MODE[1] = 1;
        double u[N];
        memcpy(u, s.y, sizeof u);
        long rej;
        long n = exprb43(u, 0, T, rt_ex, rt_ex * 1e-3, &rej);
        sb += b->st.steps, sb6 += c->st.steps, sx += n, rejx += rej, nseg++, dur += T;
        eb = fmax(eb, errnorm(b->y_final, a->y_final));
        eb6 = fmax(eb6, errnorm(c->y_final, a->y_final));
        ex = fmax(ex, errnorm(u, a->y_final));
      }
      ss_run_free(a), ss_run_free(b), ss_run_free(c);
    }
    k = k2 + 1;
  }
  ss_run_free(r);
  printf("M0 %g: %ld sliding stretches over [5, 10] s, %.3f s in all\n", P.M0, nseg, dur);
  printf("  BDF rtol 1e-8: %ld steps, worst end error %.2e\n", sb, eb);
  printf("  BDF rtol 1e-6: %ld steps, worst end error %.2e\n", sb6, eb6);
  printf("  exprb43 tol %g: %ld steps (%ld rejected), worst end error %.2e\n", rt_ex, sx, rejx, ex);
  return 0;
}

int main(int argc, char **argv) {
  if (argc >= 2 && !strcmp(argv[1], "smooth")) return smooth(argc > 2 ? atof(argv[2]) : 10);
  if (argc == 4 && !strcmp(argv[1], "stretches")) return stretches(atof(argv[2]), atof(argv[3]));
  fprintf(stderr, "usage: bench_exprb smooth [T] | stretches M0 TOL\n");
  return 2;
}
