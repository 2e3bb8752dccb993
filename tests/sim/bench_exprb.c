/* Experiment for issue 15 (not a test; doc/benchmarks.md section 6): an
 * exponential Rosenbrock method of order 4 (exprb43, Hochbruck, Ostermann
 * and Schweitzer 2009, embedded order 3; the phi functions from the
 * exponential of the augmented matrix) and Radau IIA on the drive's sliding
 * phases, against CVODE's BDF, at equal end-state error:
 *   bench_exprb smooth [T]          alpha = 1: the smooth 47.7 Hz sliding
 *                                   self-oscillation, T s after 0.5 s
 *   bench_exprb stretches M0 TOL [exprb43|radau5]
 *                                   the stretches of [5, 10] s where both
 *                                   wheels slide (output points between
 *                                   which no event occurs), the method at TOL
 *   bench_exprb segments M0 TOL [exprb43|radau5]
 *                                   every segment of [5, 10] s between two
 *                                   mode changes, from the state just after
 *                                   the first (the experiment that led to
 *                                   src/sim/sim_radau.c; doc/benchmarks.md section 6)
 * radau5 is Radau IIA of order 5 in its plainest form (the stages by Newton on
 * the whole 3N system; RADAU_FULL=1: each stage's Jacobian at every
 * iteration), weighted with the integrator's error scales.  Environment:
 * ALL_MODES=1 stretches of any constant modes; SPLIT_ARM=1 segments also at
 * each slip's exit from the flat zone; SEG_DEBUG=1 prints the segments where
 * the method is 10x worse than BDF; SEG_ONLY=T the segment starting at T.
 * The error of a state is the largest over the six mechanical states of
 * |y - y_ref| / (|y_ref| + 1e-3), y_ref from CVODE at rtol 1e-12. */
#include <gsl/gsl_linalg.h>
#include <float.h>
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

/* Radau IIA, 3 stages, order 5 (Hairer and Wanner's RADAU5 in its plainest
 * form): the stages by simplified Newton on the full 3N system with the
 * Jacobian of the step's start, the embedded order-3 estimate filtered by
 * (I - h gamma0 J)^-1 (again through f at the estimate on a first or
 * rejected step); same norm and step control as exprb43 with exponent 1/4. */
static long NEWTFAIL, NEWTITS;
static int FULL, SLIDING_ONLY = 1;
static long radau5(double *u, double t0, double t1, double rtol, double atol, long *rej) {
  const double s6 = sqrt(6.0);
  const double A[3][3] = {{(88 - 7 * s6) / 360, (296 - 169 * s6) / 1800, (-2 + 3 * s6) / 225},
                          {(296 + 169 * s6) / 1800, (88 + 7 * s6) / 360, (-2 - 3 * s6) / 225},
                          {(16 - s6) / 36, (16 + s6) / 36, 1.0 / 9}};
  const double c[3] = {(4 - s6) / 10, (4 + s6) / 10, 1};
  const double dd[3] = {-(13 + 7 * s6) / 3, (-13 + 7 * s6) / 3, -1.0 / 3};
  const double u1 = 30 / (6 + cbrt(81.0) - cbrt(9.0));
  const double fnewt = fmax(10 * DBL_EPSILON / rtol, fmin(0.03, sqrt(rtol)));
  enum { M = 3 * N };
  gsl_matrix *E = gsl_matrix_alloc(M, M), *E1 = gsl_matrix_alloc(N, N);
  gsl_permutation *pm = gsl_permutation_alloc(M), *p1 = gsl_permutation_alloc(N);
  gsl_vector *rhs = gsl_vector_alloc(M), *dz = gsl_vector_alloc(M), *r1 = gsl_vector_alloc(N),
             *x1 = gsl_vector_alloc(N);
  double t = t0, h = 1e-4, hacc = 0, erracc = 0, Zp[M] = {0}, hp = 0;
  long steps = 0;
  int first = 1, lastrej = 0;
  *rej = 0;
  while (t < t1) {
    if (t + h > t1) h = t1 - t;
    double J[N * N], f0[N], w[N], Z[M] = {0}, Y[N], FY[3][N];
    JAC(u, J);
    F(u, f0);
    { /* the integrator's own error scales (twists and twist rates) */
      double y[SS_NY] = {0}, sc[SS_NY];
      memcpy(y, u, sizeof(double) * N);
      ss_sim_error_scale(&P, y, N, sc);
      for (int i = 0; i < N; i++) w[i] = rtol * sc[i] + atol;
    }
    if (!first && hp > 0) { /* the last step's collocation polynomial, extrapolated */
      for (int a = 0; a < 3; a++) {
        double x = 1 + c[a] * h / hp, L[3];
        for (int b = 0; b < 3; b++) {
          L[b] = x / c[b];
          for (int q = 0; q < 3; q++)
            if (q != b) L[b] *= (x - c[q]) / (c[b] - c[q]);
        }
        for (int i = 0; i < N; i++) {
          double zz = 0;
          for (int b = 0; b < 3; b++) zz += L[b] * Zp[b * N + i];
          Z[a * N + i] = zz - Zp[2 * N + i];
        }
      }
    }
    int sg, newt = 0;
    int conv = 0;
    double prev = 0, th = 0;
    for (int it = 0; it < 7 && !conv; it++, newt++, NEWTITS++) {
      double JY[3][N * N];
      for (int a = 0; a < 3; a++) {
        for (int i = 0; i < N; i++) Y[i] = u[i] + Z[a * N + i];
        F(Y, FY[a]);
        if (FULL) JAC(Y, JY[a]);
        else memcpy(JY[a], J, sizeof J);
      }
      if (FULL || !it) {
        for (int a = 0; a < 3; a++)
          for (int b = 0; b < 3; b++)
            for (int i = 0; i < N; i++)
              for (int j = 0; j < N; j++)
                gsl_matrix_set(E, a * N + i, b * N + j, (a == b && i == j) - h * A[a][b] * JY[b][i * N + j]);
        gsl_linalg_LU_decomp(E, pm, &sg);
      }
      for (int a = 0; a < 3; a++)
        for (int i = 0; i < N; i++) {
          double g = -Z[a * N + i];
          for (int b = 0; b < 3; b++) g += h * A[a][b] * FY[b][i];
          gsl_vector_set(rhs, a * N + i, g);
        }
      gsl_linalg_LU_solve(E, pm, rhs, dz);
      double nd = 0;
      for (int k = 0; k < M; k++) {
        Z[k] += gsl_vector_get(dz, k);
        double q = gsl_vector_get(dz, k) / w[k % N];
        nd += q * q;
      }
      nd = sqrt(nd / M);
      th = it ? nd / prev : th;
      prev = nd;
      if (it && th >= 0.99) break;
      if (nd <= 1e-3 * fnewt || (it && th / (1 - th) * nd <= fnewt)) conv = 1;
    }
    if (!conv) { h *= 0.5, ++*rej, lastrej = 1, NEWTFAIL++; continue; }
    double fac1 = u1 / h, cont[N], err = 0;
    for (int i = 0; i < N; i++)
      for (int j = 0; j < N; j++) gsl_matrix_set(E1, i, j, (i == j) * fac1 - J[i * N + j]);
    gsl_linalg_LU_decomp(E1, p1, &sg);
    for (int i = 0; i < N; i++)
      gsl_vector_set(r1, i, f0[i] + (dd[0] * Z[i] + dd[1] * Z[N + i] + dd[2] * Z[2 * N + i]) / h);
    gsl_linalg_LU_solve(E1, p1, r1, x1);
    for (int i = 0; i < N; i++) cont[i] = gsl_vector_get(x1, i), err += (cont[i] / w[i]) * (cont[i] / w[i]);
    err = sqrt(err / N);
    if (err >= 1 && (first || lastrej)) {
      double yy[N], fy[N];
      for (int i = 0; i < N; i++) yy[i] = u[i] + cont[i];
      F(yy, fy);
      for (int i = 0; i < N; i++)
        gsl_vector_set(r1, i, fy[i] + (dd[0] * Z[i] + dd[1] * Z[N + i] + dd[2] * Z[2 * N + i]) / h);
      gsl_linalg_LU_solve(E1, p1, r1, x1);
      err = 0;
      for (int i = 0; i < N; i++) err += (gsl_vector_get(x1, i) / w[i]) * (gsl_vector_get(x1, i) / w[i]);
      err = sqrt(err / N);
    }
    err = fmax(err, 1e-10);
    /* RADAU5's controller: a safety factor for the Newton iterations taken,
     * and Gustafsson's predictive step after an accepted step */
    double safe = fmin(0.9, 0.9 * (1 + 2 * 7) / (newt + 2 * 7));
    double quot = fmax(1.0 / 8, fmin(5, pow(err, 0.25) / safe));
    if (err <= 1) {
      if (!first) {
        double g = hacc / h * pow(err * err / erracc, 0.25) / safe;
        quot = fmax(quot, fmax(1.0 / 8, fmin(5, g)));
      }
      hacc = h, erracc = fmax(1e-2, err);
      for (int i = 0; i < N; i++) u[i] += Z[2 * N + i];
      memcpy(Zp, Z, sizeof Zp);
      hp = h;
      t += h;
      steps++;
      first = lastrej = 0;
      h /= quot;
    } else {
      ++*rej;
      h /= lastrej || first ? 10 : quot;
      lastrej = 1;
    }
  }
  gsl_matrix_free(E), gsl_matrix_free(E1), gsl_permutation_free(pm), gsl_permutation_free(p1);
  gsl_vector_free(rhs), gsl_vector_free(dz), gsl_vector_free(r1), gsl_vector_free(x1);
  return steps;
}

static const struct {
  const char *name;
  long (*f)(double *, double, double, double, double, long *);
} METHODS[] = {{"exprb43", exprb43}, {"radau5", radau5}};

static double errnorm(const double *a, const double *ref) {
  double e = 0;
  for (int i = 0; i < N; i++) e = fmax(e, fabs(a[i] - ref[i]) / (fabs(ref[i]) + 1e-3));
  return e;
}

static int smooth(double T) {
  ss_params_default(&P);
  P.method = SS_METHOD_BDF; /* the comparison is with CVODE's BDF */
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
  for (int m = 0; m < 2; m++)
    for (double rt = 1e-6; rt >= 1e-11; rt /= 10) {
      double u[N];
      memcpy(u, s.y, sizeof u);
      long rej;
      long n = METHODS[m].f(u, 0, T, rt, rt * 1e-3, &rej);
      printf("%-9s tol %g: %7ld steps (%ld rejected), end error %.2e\n", METHODS[m].name, rt, n, rej, errnorm(u, ref));
    }
  return 0;
}

/* The paper's drive at M0; the comparison is with CVODE's BDF. */
static void paper_at(double M0) {
  ss_params_default(&P);
  P.method = SS_METHOD_BDF;
  P.M0 = M0;
}

static int stretches(double M0, double rt_ex, int m) {
  paper_at(M0);
  ss_error e;
  ss_run *r = NULL;
  if (ss_simulate(&P, 10, NULL, &r, &e)) { fprintf(stderr, "%s\n", e.msg); return 1; }
  long sb = 0, sx = 0, rejx = 0, nseg = 0;
  double dur = 0, eb = 0, ex = 0, eb6 = 0;
  long sb6 = 0;
  size_t k = 5000;
  while (k + 1 < r->n) {
    int m0 = r->mode[2 * k], m1 = r->mode[2 * k + 1];
    if (SLIDING_ONLY && !(m0 == 1 && m1 == 1)) { k++; continue; }
    size_t k2 = k;
    while (k2 + 1 < r->n && r->mode[2 * (k2 + 1)] == m0 && r->mode[2 * (k2 + 1) + 1] == m1) k2++;
    if (k2 - k >= 3) {
      /* from grid point k to k2 */
      ss_sim_state s;
      ss_sim_state_from_y(&P, r->t[k], r->y + k * SS_NY, &s);
      s.mode[0] = m0, s.mode[1] = m1;
      s.armed[0] = m0 != 0, s.armed[1] = m1 != 0;
      double T = r->t[k2] - r->t[k];
      ss_params q = P; q.rtol = 1e-12; q.atol = 1e-14;
      ss_run *a = NULL, *b = NULL, *c = NULL;
      int ok = !ss_simulate_from(&q, &s, T, NULL, &a, &e) && a->nev == 0;
      ok = ok && !ss_simulate_from(&P, &s, T, NULL, &b, &e) && b->nev == 0;
      q = P; q.rtol = 1e-6;
      ok = ok && !ss_simulate_from(&q, &s, T, NULL, &c, &e) && c->nev == 0;
      if (ok) {
        MODE[0] = m0, MODE[1] = m1;
        double u[N];
        memcpy(u, s.y, sizeof u);
        long rej;
        long n = METHODS[m].f(u, 0, T, rt_ex, rt_ex * 1e-3, &rej);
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
  printf("  %s tol %g: %ld steps (%ld rejected), worst end error %.2e\n", METHODS[m].name, rt_ex, sx, rejx, ex);
  if (m == 1) printf("  radau5: %ld Newton failures, %ld Newton iterations\n", NEWTFAIL, NEWTITS);
  return 0;
}

/* The whole of [5, 10] s event to event: every mode change of a run, the
 * state just after it; each method from there to just before the next. */
typedef struct {
  size_t n, cap;
  double *t, *y;
  int *mode;
} evlog;
static int on_event(void *ud, const ss_event *ev, const double *yb, const double *ya, const int *mb,
                    const int *ma) {
  evlog *L = ud;
  (void)yb;
  if (mb[0] == ma[0] && mb[1] == ma[1] && !(getenv("SPLIT_ARM") && ev->kind == SS_EV_ARM)) return 0;
  if (L->n == L->cap) {
    L->cap = L->cap ? 2 * L->cap : 256;
    L->t = realloc(L->t, L->cap * sizeof *L->t);
    L->y = realloc(L->y, L->cap * SS_NY * sizeof *L->y);
    L->mode = realloc(L->mode, L->cap * 2 * sizeof *L->mode);
  }
  L->t[L->n] = ev->t;
  memcpy(L->y + L->n * SS_NY, ya, SS_NY * sizeof *ya);
  L->mode[2 * L->n] = ma[0], L->mode[2 * L->n + 1] = ma[1];
  L->n++;
  return 0;
}
static int only_arming(const ss_run *r) {
  for (size_t i = 0; i < r->nev; i++)
    if (r->ev[i].kind != SS_EV_ARM) return 0;
  return 1;
}
static int segments(double M0, double rt_ex, int m) {
  paper_at(M0);
  ss_error e;
  ss_sim_state st0;
  ss_sim_state_initial(&P, &st0);
  ss_integrator *it = NULL;
  evlog L = {0};
  int why;
  if (ss_integrator_new(&P, &st0, 0, &it, &e)) { fprintf(stderr, "%s\n", e.msg); return 1; }
  ss_integrator_set_observer(it, NULL, on_event, &L);
  if (ss_integrator_advance(it, 10, NULL, NULL, &why, &e)) { fprintf(stderr, "%s\n", e.msg); return 1; }
  ss_integrator_free(it);
  long sb = 0, sx = 0, rejx = 0, nseg = 0, skipped = 0, sbc[3] = {0}, sxc[3] = {0};
  double dur = 0, eb = 0, ex = 0;
  for (size_t i = 0; i + 1 < L.n; i++) {
    if (L.t[i] < 5) continue;
    if (getenv("SEG_ONLY") && fabs(L.t[i] - atof(getenv("SEG_ONLY"))) > 1e-6) continue;
    double T = L.t[i + 1] - L.t[i] - 1e-6;
    if (T <= 1e-6) { skipped++; continue; }
    ss_sim_state s;
    ss_sim_state_from_y(&P, L.t[i], L.y + i * SS_NY, &s);
    s.mode[0] = L.mode[2 * i], s.mode[1] = L.mode[2 * i + 1];
    for (int w = 0; w < 2; w++) s.y[SS_Z1 + w] = s.mode[w] ? s.y[SS_Z1 + w] : 0;
    ss_params q = P;
    q.rtol = 1e-12, q.atol = 1e-14;
    ss_run *a = NULL, *b = NULL;
    int ok = !ss_simulate_from(&q, &s, T, NULL, &a, &e) && only_arming(a);
    ok = ok && !ss_simulate_from(&P, &s, T, NULL, &b, &e) && only_arming(b);
    if (ok) {
      MODE[0] = s.mode[0], MODE[1] = s.mode[1];
      double u[N];
      memcpy(u, s.y, sizeof u);
      long rej, n = METHODS[m].f(u, 0, T, rt_ex, m ? P.atol : rt_ex * 1e-3, &rej);
      int cls = (s.mode[0] != 0) + (s.mode[1] != 0);
      sb += b->st.steps, sx += n, rejx += rej, nseg++, dur += T;
      sbc[cls] += b->st.steps, sxc[cls] += n + rej;
      eb = fmax(eb, errnorm(b->y_final, a->y_final));
      double exs = errnorm(u, a->y_final);
      if (getenv("SEG_DEBUG") && exs > 10 * errnorm(b->y_final, a->y_final) && exs > 1e-4) {
        printf("  segment at %.6f s, %.3e s, modes %d %d: %s error %.2e (BDF %.2e), %ld steps (BDF %ld)\n",
               L.t[i], T, s.mode[0], s.mode[1], METHODS[m].name, exs, errnorm(b->y_final, a->y_final), n,
               (long)b->st.steps);
        for (int k = 0; k < N; k++) printf("    y[%d] start %.9e ref %.9e %s %.9e\n", k, s.y[k], a->y_final[k], METHODS[m].name, u[k]);
      }
      ex = fmax(ex, exs);
    } else {
      skipped++;
    }
    ss_run_free(a), ss_run_free(b);
  }
  printf("M0 %g: %zu mode changes in 10 s; %ld segments of [5, 10] s, %.4f s in all (%ld skipped)\n",
         P.M0, L.n, nseg, dur, skipped);
  printf("  BDF rtol 1e-8: %ld steps, worst end error %.2e\n", sb, eb);
  printf("  %s tol %g: %ld steps (%ld rejected), worst end error %.2e\n", METHODS[m].name, rt_ex, sx, rejx, ex);
  printf("  by sliding wheels 0 / 1 / 2: BDF %ld / %ld / %ld, %s (with rejected) %ld / %ld / %ld\n", sbc[0],
         sbc[1], sbc[2], METHODS[m].name, sxc[0], sxc[1], sxc[2]);
  free(L.t), free(L.y), free(L.mode);
  return 0;
}

int main(int argc, char **argv) {
  FULL = getenv("RADAU_FULL") != NULL;
  SLIDING_ONLY = getenv("ALL_MODES") == NULL;
  if (argc >= 2 && !strcmp(argv[1], "smooth")) return smooth(argc > 2 ? atof(argv[2]) : 10);
  if ((argc == 4 || argc == 5) && !strcmp(argv[1], "stretches"))
    return stretches(atof(argv[2]), atof(argv[3]), argc == 5 && !strcmp(argv[4], "radau5"));
  if ((argc == 4 || argc == 5) && !strcmp(argv[1], "segments"))
    return segments(atof(argv[2]), atof(argv[3]), argc == 5 && !strcmp(argv[4], "radau5"));
  fprintf(stderr, "usage: bench_exprb smooth [T] | stretches M0 TOL [exprb43|radau5]\n");
  return 2;
}
