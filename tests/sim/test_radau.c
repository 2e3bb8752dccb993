/* The Radau IIA method of src/sim/radau.c on systems with known solutions,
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
#include "radau.h"

static const double W[3] = {3.0, 7.0, 11.0};

typedef struct sys {
  int creep, stiff, refuse_after;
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

int main(void) {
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
      printf("creep %d rtol %.0e: %ld steps, %ld rejected, end error %.2e\n", creep, rt, n,
             r.st.err_fails + r.st.newton_fails, e);
      CHECK(n > 0, "rtol %g: the run failed", rt);
      /* RADAU5's estimate is of the embedded order 3: the global error of
       * the order-5 result stays below the tolerance itself */
      CHECK(e < 20 * rt, "rtol %g, creep %d: end error %.3g", rt, creep, e);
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
  {
    sys s = {.stiff = 1, .lam = -1e6, .creep = 1};
    radau r;
    start(&r, &s, 1e-6);
    long n = run_to(&r, 2.0);
    double th3 = 1 - 1 / s.lam, ref[SS_NY];
    exact(2.0, ref);
    printf("stiff rate (lambda -1e6): %ld steps for 2 s, th3 %.12f (exact %.12f), z3 %.2e\n", n,
           r.y[SS_THR], th3, r.y[SS_ZR]);
    CHECK(n > 0 && n < 2000, "%ld steps", n);
    CHECK(fabs(r.y[SS_THR] - th3) < 1e-9, "th3 %.12g, exact %.12g", r.y[SS_THR], th3);
    CHECK(fabs(r.y[SS_ZR]) < 1e-9, "z3 %.3g, exact 0 (exp(-2e6))", r.y[SS_ZR]);
    CHECK(max_err(r.y, ref, 2) < 1e-5, "the oscillators beside it: %.3g", max_err(r.y, ref, 2));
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
