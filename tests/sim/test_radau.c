/* The Radau IIA method of src/sim/sim_radau.c on systems with known solutions,
 * laid out as the drive's state (angles th_i' = z_i, rates, energies):
 *   three undamped oscillators th_i'' = -w_i^2 th_i (th_i = cos w_i t), the
 *   energy entry W' = z_1^2 (a quadrature: W = w^2 (t/2 - sin(2wt)/(4w)));
 * checked: the end state's error against the tolerance at rtol 1e-5 .. 1e-9
 * and that it shrinks; the dense output between steps; the first zero of
 * th_1 found to 1e-9 s at rtol 1e-6 by re-stepping onto it; a stiff
 * rate (lambda = -1e6) not limiting the steps; the single-Jacobian Newton
 * (creeps = 0) and the stages' own (creeps = 1) agreeing; a refused state
 * reported. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "sim_radau.h"

static const double W[3] = {3.0, 7.0, 11.0};

typedef struct sys {
  int creep, stiff, refuse_after, pendulum; /* pendulum: th1'' = -w^2 sin th1 */
  double lam;
  long calls;
} sys;

static int f(void *ud, const double *y, double *yd) {
  sys *s = ud;
  memset(yd, 0, sizeof(double) * SS_NY);
  for (int i = 0; i < 3; i++) {
    yd[SS_TH1 + i] = y[SS_Z1 + i];
    yd[SS_Z1 + i] = -W[i] * W[i] * y[SS_TH1 + i];
  }
  if (s->pendulum) yd[SS_Z1] = -W[0] * W[0] * sin(y[SS_TH1]);
  if (s->stiff) yd[SS_ZR] = s->lam * y[SS_ZR]; /* z3 = exp(lam t), th3 = 1 + (z3 - 1) / lam */
  yd[SS_WM] = y[SS_Z1] * y[SS_Z1];
  return s->refuse_after > 0 && ++s->calls > s->refuse_after;
}
static void jac(void *ud, const double *y, double *J) {
  sys *s = ud;
  memset(J, 0, sizeof(double) * SS_NY * SS_NY);
  for (int i = 0; i < 3; i++) {
    J[(SS_TH1 + i) * SS_NY + SS_Z1 + i] = 1;
    J[(SS_Z1 + i) * SS_NY + SS_TH1 + i] = -W[i] * W[i];
  }
  if (s->pendulum) J[SS_Z1 * SS_NY + SS_TH1] = -W[0] * W[0] * cos(y[SS_TH1]);
  if (s->stiff) {
    J[SS_ZR * SS_NY + SS_THR] = 0;
    J[SS_ZR * SS_NY + SS_ZR] = s->lam;
  }
  J[SS_WM * SS_NY + SS_Z1] = 2 * y[SS_Z1];
}
static void g(void *ud, const double *y, double *out) {
  (void)ud;
  out[0] = y[SS_TH1];
}
static void scale(void *ud, const double *y, double *sc) {
  (void)ud;
  for (int i = 0; i < SS_NY_PLAIN; i++) sc[i] = fabs(y[i]);
}
static int creeps(void *ud, const double *y) {
  (void)y;
  return ((sys *)ud)->creep;
}

static void exact(double t, double *y) {
  memset(y, 0, sizeof(double) * SS_NY);
  for (int i = 0; i < 3; i++) {
    y[SS_TH1 + i] = cos(W[i] * t);
    y[SS_Z1 + i] = -W[i] * sin(W[i] * t);
  }
  y[SS_WM] = W[0] * W[0] * (t / 2 - sin(2 * W[0] * t) / (4 * W[0]));
}

static double max_err(const double *y, const double *ref, int n) {
  double e = 0;
  for (int i = 0; i < n; i++) e = fmax(e, fabs(y[i] - ref[i]) / (1 + fabs(ref[i])));
  return e;
}

static void start(radau *r, sys *s, double rtol) {
  radau_sys rs = {.ud = s, .f = f, .jac = jac, .g = g, .scale = scale, .creeps = creeps};
  double y0[SS_NY], at[SS_NY];
  exact(0, y0);
  if (s->stiff) y0[SS_ZR] = 1;
  for (int i = 0; i < SS_NY; i++) at[i] = 1e-3 * rtol;
  radau_init(r, &rs, SS_NY_PLAIN, rtol, at, 0, 0, y0);
}

/* To T; the number of steps, -1 on a failure. */
static long run_to(radau *r, double T) {
  r->tstop = T;
  int rc;
  while ((rc = radau_step(r)) == RADAU_STEP) {
  }
  return rc == RADAU_TSTOP ? r->st.steps : -1;
}

static double norm(const double *v, int n) {
  double s = 0;
  for (int i = 0; i < n; i++) s = fmax(s, fabs(v[i]));
  return s;
}

/* Newton's matrices, directly: on the linear oscillators one correction
 * solves the stage equations (the next correction is roundoff), the split
 * and the 3 nu systems give the same correction; on the pendulum the
 * corrections with the stages' Jacobians at the current stages shrink
 * quadratically. */
static void test_newton(void) {
  for (int pend = 0; pend < 2; pend++) {
    sys s = {.pendulum = pend};
    radau r;
    start(&r, &s, 1e-8);
    double y[SS_NY], h = 0.05, Z[3][SS_NY] = {{0}}, J[3][SS_NY * SS_NY], dz[2][3 * SS_NY];
    exact(0.3, y);
    y[SS_TH1] = 1.2; /* far into the pendulum's nonlinearity */
    double prev = INFINITY;
    for (int it = 0; it < 4; it++) {
      double Y[3][SS_NY];
      for (int split = 0; split < 2; split++) {
        for (int a = 0; a < 3; a++) {
          memcpy(Y[a], y, sizeof y);
          for (int i = 0; i < SS_NY_PLAIN; i++) Y[a][i] += Z[a][i];
          jac(&s, split ? y : Y[a], J[a]); /* split: one Jacobian, the step's start */
        }
        double Zc[3][SS_NY];
        memcpy(Zc, Z, sizeof Z);
        CHECK(radau_newton_correction(&r, y, h, Zc, J, split, dz[split]) == 0, "correction");
      }
      double n0 = norm(dz[0], 9), d = 0;
      for (int i = 0; i < 9; i++) d = fmax(d, fabs(dz[0][i] - dz[1][i]));
      printf("%s, correction %d: |dz| %.3e, split against the stages' matrix %.2e\n",
             pend ? "pendulum" : "oscillators", it + 1, n0, d);
      if (!pend) CHECK(d <= 1e-12 * fmax(n0, 1e-300) || n0 < 1e-15, "split %.3g against %.3g", d, n0);
      if (it == 1) {
        if (!pend) CHECK(n0 < 1e-13, "linear: a second correction of %.3g", n0);
        if (pend) CHECK(n0 < 0.05 * prev, "pendulum: %.3g after %.3g", n0, prev);
      }
      if (it == 2 && pend) CHECK(n0 < 10 * prev * prev + 1e-14, "not quadratic: %.3g after %.3g", n0, prev);
      for (int a = 0; a < 3; a++)
        for (int k = 0; k < 3; k++) Z[a][SS_Z1 + k] += dz[0][a * 3 + k];
      prev = n0;
    }
  }
}

int main(void) {
  test_newton();
  /* accuracy against the tolerance, for both Newton matrices */
  for (int creep = 0; creep < 2; creep++) {
    double last = INFINITY;
    for (double rt = 1e-5; rt >= 0.99e-9; rt /= 10) {
      sys s = {.creep = creep};
      radau r;
      start(&r, &s, rt);
      long n = run_to(&r, 2.0);
      double ref[SS_NY];
      exact(2.0, ref);
      double e = max_err(r.y, ref, SS_NY_PLAIN);
      long tries = n + r.st.err_fails + r.st.newton_fails;
      printf("creep %d rtol %.0e: %ld steps, %ld rejected, end error %.2e, %.3f Newton "
             "iterations a step\n",
             creep, rt, n, r.st.err_fails + r.st.newton_fails, e, (double)r.st.iters / tries);
      CHECK(n > 0, "rtol %g: the run failed", rt);
      /* RADAU5's estimate is of the embedded order 3: the global error of
       * the order-5 result stays below the tolerance itself */
      CHECK(e < rt, "rtol %g, creep %d: end error %.3g", rt, creep, e);
      /* the field is linear and its Jacobian exact: with the right Newton
       * matrix (9 x 9 of the stages' Jacobians, or the split real and
       * complex 3 x 3) the first correction solves the stage equations, the
       * second only confirms it; a wrong matrix takes more */
      CHECK(r.st.newton_fails == 0, "rtol %g, creep %d: %ld Newton failures", rt, creep,
            r.st.newton_fails);
      CHECK((double)r.st.iters <= 2.05 * tries, "rtol %g, creep %d: %ld iterations in %ld steps",
            rt, creep, r.st.iters, tries);
      CHECK(e < last, "rtol %g: the error %.3g did not shrink (%.3g before)", rt, e, last);
      last = e;
    }
  }
  /* both Newton matrices give the same solution (to the tolerance) */
  {
    sys a = {.creep = 0}, b = {.creep = 1};
    radau ra, rb;
    start(&ra, &a, 1e-8);
    start(&rb, &b, 1e-8);
    CHECK(run_to(&ra, 1.3) > 0 && run_to(&rb, 1.3) > 0, "runs to 1.3 s");
    double d = max_err(ra.y, rb.y, SS_NY_PLAIN);
    printf("single Jacobian against the stages' own: %.2e\n", d);
    CHECK(d < 1e-7, "the two Newton matrices differ by %.3g", d);
  }
  /* the dense output inside the last step */
  {
    sys s = {0};
    radau r;
    start(&r, &s, 1e-8);
    double worst = 0;
    for (int k = 0; k < 40; k++) {
      CHECK(radau_step(&r) == RADAU_STEP, "step %d", k);
      for (int j = 1; j < 4; j++) {
        double t = r.t0 + r.hl * j / 4, y[SS_NY], ref[SS_NY], d1[SS_NY], d2[SS_NY];
        radau_dky(&r, t, 0, y);
        exact(t, ref);
        worst = fmax(worst, max_err(y, ref, SS_NY_PLAIN));
        /* the derivative: against a central difference of the polynomial */
        radau_dky(&r, t + 1e-3 * r.hl, 0, d1);
        radau_dky(&r, t - 1e-3 * r.hl, 0, d2);
        radau_dky(&r, t, 1, y);
        double fd = (d1[SS_TH1] - d2[SS_TH1]) / (2e-3 * r.hl);
        CHECK(fabs(y[SS_TH1] - fd) < 1e-5 * (1 + fabs(fd)), "dense derivative %.9g, difference %.9g",
              y[SS_TH1], fd);
      }
    }
    printf("dense output, 40 steps at rtol 1e-8: worst error %.2e\n", worst);
    CHECK(worst < 1e-6, "dense output error %.3g", worst);
    CHECK(worst > 0, "the dense output is exact: the test is not testing");
  }
  /* the first zero of th_1 = cos(3 t), downwards: t = pi / 6 */
  {
    sys s = {0};
    radau r;
    start(&r, &s, 1e-6);
    int dir = -1;
    radau_set_roots(&r, 1, &dir);
    r.tstop = 2;
    int rc, guard = 0;
    while ((rc = radau_step(&r)) == RADAU_STEP && guard++ < 100000) {
    }
    double want = M_PI / 6, ref[SS_NY];
    exact(r.t, ref);
    printf("root: t = %.15f (exact %.15f), th1 there %.2e, state error %.2e, %ld re-steps\n", r.t,
           want, r.y[SS_TH1], max_err(r.y, ref, SS_NY_PLAIN), r.st.root_steps);
    CHECK(rc == RADAU_ROOT && r.found[0] == 1, "no root returned (%d)", rc);
    CHECK(fabs(r.t - want) < 1e-9, "root at %.15g, exact %.15g", r.t, want);
    CHECK(fabs(r.y[SS_TH1]) < 1e-12, "th1 = %.3g at the root", r.y[SS_TH1]);
    CHECK(r.st.root_steps >= 1, "the root's state came from the dense output");
    /* the dense output alone is less accurate than the re-step: a test of
     * something only if the step was long enough for that to show */
    CHECK(max_err(r.y, ref, SS_NY_PLAIN) < 1e-6, "state at the root off by %.3g",
          max_err(r.y, ref, SS_NY_PLAIN));
    /* on after the root: the next one (th1 rising through zero) is not in
     * this direction; the run reaches its end */
    radau_set_roots(&r, 1, &dir);
    r.tstop = 3;
    while ((rc = radau_step(&r)) == RADAU_STEP) {
    }
    CHECK(rc == RADAU_ROOT && fabs(r.t - 5 * M_PI / 6) < 1e-8,
          "second downward zero at %.12g (expected 5 pi / 6)", r.t);
  }
  /* a stiff rate does not limit the step (an explicit method would need
   * h < 2e-6, 1e6 steps for 2 s) */
  for (int creep = 0; creep < 2; creep++) {
    sys s = {.stiff = 1, .lam = -1e6, .creep = creep};
    radau r;
    start(&r, &s, 1e-6);
    long n = run_to(&r, 2.0);
    double th3 = 1 - 1 / s.lam, ref[SS_NY];
    exact(2.0, ref);
    printf("stiff rate (lambda -1e6), creep %d: %ld steps for 2 s, th3 %.12f (exact %.12f), z3 "
           "%.2e\n",
           creep, n, r.y[SS_THR], th3, r.y[SS_ZR]);
    CHECK(n > 0 && n < 2000, "%ld steps", n);
    CHECK(fabs(r.y[SS_THR] - th3) < 1e-9, "th3 %.12g, exact %.12g", r.y[SS_THR], th3);
    CHECK(fabs(r.y[SS_ZR]) < 1e-9, "z3 %.3g, exact 0 (exp(-2e6))", r.y[SS_ZR]);
    CHECK(max_err(r.y, ref, 2) < 1e-5, "the oscillators beside it: %.3g", max_err(r.y, ref, 2));
  }
  /* every zero of th1 = cos(3 t) in (0, 30] in both directions, each once:
   * a re-step that lands a hair before its zero must not find it again */
  {
    sys s = {0};
    radau r;
    start(&r, &s, 1e-7);
    int dir = 0, n = 0, twice = 0, rc;
    double last = -1, worst = 0;
    radau_set_roots(&r, 1, &dir);
    r.tstop = 30;
    while ((rc = radau_step(&r)) != RADAU_TSTOP && rc >= 0) {
      if (rc != RADAU_ROOT) continue;
      double k = round((3 * r.t - M_PI / 2) / M_PI); /* zeros at (pi/2 + k pi) / 3 */
      worst = fmax(worst, fabs(r.t - (M_PI / 2 + k * M_PI) / 3));
      if (r.t - last < 1e-6) twice++;
      last = r.t;
      n++;
      radau_set_roots(&r, 1, &dir);
    }
    int want = (int)floor((90 - M_PI / 2) / M_PI) + 1;
    printf("zeros of th1 in (0, 30]: %d found (%d exist), %d twice, worst time error %.2e\n", n,
           want, twice, worst);
    CHECK(rc == RADAU_TSTOP, "the run ended with %d", rc);
    CHECK(n == want && twice == 0, "%d zeros found, %d of them twice; %d exist", n, twice, want);
    CHECK(worst < 1e-9, "a zero %.3g s off", worst);
  }
  /* a stop time within the time's resolution of the current time is
   * reached, not a failure */
  {
    sys s = {0};
    radau r;
    start(&r, &s, 1e-8);
    r.tstop = 1e-3;
    CHECK(run_to(&r, 1e-3) > 0, "run to 1e-3 s");
    r.tstop = 1e-3 + 2e-18;
    CHECK(radau_step(&r) == RADAU_TSTOP && r.t == r.tstop, "a stop time 2e-18 s ahead: t %.17g",
          r.t);
    r.tstop = 1e-3 + 1e-6;
    CHECK(run_to(&r, r.tstop) > 0 && r.t == r.tstop, "then on by 1e-6 s: t %.17g", r.t);
  }
  /* a refused state ends the step with RADAU_EREFUSED */
  {
    sys s = {.refuse_after = 50};
    radau r;
    start(&r, &s, 1e-8);
    r.tstop = 2;
    int rc;
    while ((rc = radau_step(&r)) == RADAU_STEP) {
    }
    CHECK(rc == RADAU_EREFUSED, "a refused state gave %d", rc);
  }
  return check_result("radau");
}
