/* The Radau IIA method of src/sim/sim_radau.c on plain ODEs with known
 * solutions, each given to it by its shape (radau_shape: which states Newton
 * solves, which follow by th' = z, which by quadrature):
 *   three undamped oscillators x_i'' = -w_i^2 x_i (x_i = cos w_i t) and the
 *   quadrature E' = v_1^2 (E = w^2 (t/2 - sin(2wt)/(4w))), in two layouts of
 *   the same states; the pendulum x'' = -w^2 sin x; a stiff rate
 *   (z' = -1e6 z, th' = z) and a stiff first-order unknown without a position
 *   (s' = L (s - x), L = -1e6) beside an oscillator.
 * Checked: the end state's error against the tolerance at rtol 1e-5 .. 1e-9
 * and that it shrinks; the same result whatever the layout (to roundoff),
 * and exactly the same with the callbacks' arrays longer than the states
 * (dim > ny, the entries past the states 0 for f, never read back); the dense
 * output between steps; the first zero of cos 3t found to 1e-9 s at rtol
 * 1e-6 by re-stepping onto it, and every zero in (0, 30] once; the stiff
 * components not limiting the steps; the single-Jacobian Newton (creeps = 0)
 * and the stages' own (creeps = 1) agreeing, and Newton's corrections
 * (linear: one; the split system the same as the stages'; the pendulum:
 * quadratic); a refused state reported; shapes that are not a partition of
 * the states refused. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "sim_radau.h"

enum { MAXN = 16 };
enum { OSC, PEND, STIFF };
static const double W[3] = {3.0, 7.0, 11.0};
static const double LAM = -1e6; /* the stiff rate's and the stiff unknown's eigenvalue */

/* A problem and where its states are: X the positions, V their rates, S an
 * unknown without a position (STIFF), E the quadrature (OSC). */
typedef struct prob {
  int kind, ny, dim, creep, refuse_after;
  int X[3], V[3], S, E;
  long calls;
  int padding_seen; /* an entry from ny on was not 0 */
} prob;

static int npos(const prob *pb) {
  return pb->kind == OSC ? 3 : pb->kind == PEND ? 1 : 2;
}

/* layout 0: x1 x2 x3 v1 v2 v3 E; 1: E x3 v3 x2 v2 x1 v1 (OSC).  PEND: x v.
 * STIFF: x th v z s (x' = v, th' = z). */
static prob make(int kind, int layout, int pad) {
  prob pb = {.kind = kind, .S = -1, .E = -1};
  if (kind == OSC) {
    for (int i = 0; i < 3; i++) {
      pb.X[i] = layout ? 5 - 2 * i : i;
      pb.V[i] = layout ? 6 - 2 * i : 3 + i;
    }
    pb.E = layout ? 0 : 6;
    pb.ny = 7;
  } else if (kind == PEND) {
    pb.X[0] = 0, pb.V[0] = 1, pb.ny = 2;
  } else {
    pb.X[0] = 0, pb.X[1] = 1, pb.V[0] = 2, pb.V[1] = 3, pb.S = 4, pb.ny = 5;
  }
  pb.dim = pb.ny + pad;
  return pb;
}

static int f(void *ud, const double *y, double *yd) {
  prob *pb = ud;
  for (int i = pb->ny; i < pb->dim; i++) {
    pb->padding_seen |= y[i] != 0;
    yd[i] = NAN; /* a system may write its arrays' whole length */
  }
  const int *X = pb->X, *V = pb->V;
  for (int i = 0; i < npos(pb); i++) yd[X[i]] = y[V[i]];
  if (pb->kind == OSC) {
    for (int i = 0; i < 3; i++) yd[V[i]] = -W[i] * W[i] * y[X[i]];
    yd[pb->E] = y[V[0]] * y[V[0]];
  } else if (pb->kind == PEND) {
    yd[V[0]] = -W[0] * W[0] * sin(y[X[0]]);
  } else {
    yd[V[0]] = -W[0] * W[0] * y[X[0]];
    yd[V[1]] = LAM * y[V[1]];
    yd[pb->S] = LAM * (y[pb->S] - y[X[0]]);
  }
  return pb->refuse_after > 0 && ++pb->calls > pb->refuse_after;
}

static void jac(void *ud, const double *y, double *J) {
  prob *pb = ud;
  const int d = pb->dim, *X = pb->X, *V = pb->V;
  for (int i = 0; i < d * d; i++) J[i] = 0;
  for (int i = pb->ny; i < d; i++) J[i * d + i] = NAN; /* outside the states: never read */
  for (int i = 0; i < npos(pb); i++) J[X[i] * d + V[i]] = 1;
  if (pb->kind == OSC) {
    for (int i = 0; i < 3; i++) J[V[i] * d + X[i]] = -W[i] * W[i];
    J[pb->E * d + V[0]] = 2 * y[V[0]];
  } else if (pb->kind == PEND) {
    J[V[0] * d + X[0]] = -W[0] * W[0] * cos(y[X[0]]);
  } else {
    J[V[0] * d + X[0]] = -W[0] * W[0];
    J[V[1] * d + V[1]] = LAM;
    J[pb->S * d + pb->S] = LAM;
    J[pb->S * d + X[0]] = -LAM;
  }
}

static void g(void *ud, const double *y, double *out) {
  out[0] = y[((prob *)ud)->X[0]];
}
static void scale(void *ud, const double *y, double *sc) {
  for (int i = 0; i < ((prob *)ud)->ny; i++) sc[i] = fabs(y[i]);
}
static int creeps(void *ud, const double *y) {
  (void)y;
  return ((prob *)ud)->creep;
}

/* The exact solution at t. */
static void exact(const prob *pb, double t, double *y) {
  memset(y, 0, sizeof(double) * MAXN);
  const int *X = pb->X, *V = pb->V;
  int n = pb->kind == OSC ? 3 : 1;
  for (int i = 0; i < n; i++) {
    y[X[i]] = cos(W[i] * t);
    y[V[i]] = -W[i] * sin(W[i] * t);
  }
  if (pb->kind == OSC) y[pb->E] = W[0] * W[0] * (t / 2 - sin(2 * W[0] * t) / (4 * W[0]));
  if (pb->kind == STIFF) {
    double z = exp(LAM * t), w = W[0], L = LAM, D = w * w + L * L;
    double A = L * L / D, B = -L * w / D; /* s's forced part A cos wt + B sin wt */
    y[V[1]] = z;
    y[X[1]] = 1 + (z - 1) / LAM;
    y[pb->S] = A * cos(w * t) + B * sin(w * t) - A * exp(L * t); /* s(0) = 0 */
  }
}

static double max_err(const prob *pb, const double *y, const double *ref) {
  double e = 0;
  for (int i = 0; i < pb->ny; i++) e = fmax(e, fabs(y[i] - ref[i]) / (1 + fabs(ref[i])));
  return e;
}

static radau_shape shape_of(const prob *pb, int *u, int *p, int *q) {
  int np = npos(pb), nu = 0, nq = 0;
  for (int i = 0; i < np; i++) p[i] = pb->X[i], u[nu++] = pb->V[i];
  if (pb->kind == OSC) q[nq++] = pb->E;
  if (pb->kind == STIFF) u[nu++] = pb->S;
  return (radau_shape){.ny = pb->ny, .dim = pb->dim, .nu = nu, .u = u, .np = np, .p = p,
                       .nq = nq, .q = q, .maxroot = 1};
}

static void start(radau *r, prob *pb, double rtol) {
  radau_sys rs = {.ud = pb, .f = f, .jac = jac, .g = g, .scale = scale, .creeps = creeps};
  double y0[MAXN], at[MAXN];
  int u[MAXN], p[MAXN], q[MAXN];
  exact(pb, 0, y0);
  for (int i = 0; i < MAXN; i++) at[i] = 1e-3 * rtol;
  radau_shape sh = shape_of(pb, u, p, q);
  int rc = radau_init(r, &rs, &sh, rtol, at, 0, 0, y0);
  CHECK(rc == 0, "radau_init: %d", rc);
  if (rc) exit(1);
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
  for (int kind = OSC; kind <= PEND; kind++) {
    prob pb = make(kind, 0, 0);
    radau r;
    start(&r, &pb, 1e-8);
    const int d = pb.dim, nu = r.nu;
    double y[MAXN], h = 0.05, Z[3 * MAXN] = {0}, J[3 * MAXN * MAXN], dz[2][3 * MAXN];
    exact(&pb, 0.3, y);
    y[pb.X[0]] = 1.2; /* far into the pendulum's nonlinearity */
    double prev = INFINITY;
    for (int it = 0; it < 4; it++) {
      double Y[MAXN];
      for (int split = 0; split < 2; split++) {
        for (int a = 0; a < 3; a++) {
          for (int i = 0; i < d; i++) Y[i] = y[i] + Z[a * d + i];
          jac(&pb, split ? y : Y, J + a * d * d); /* split: one Jacobian, the step's start */
        }
        double Zc[3 * MAXN];
        memcpy(Zc, Z, sizeof Z);
        CHECK(radau_newton_correction(&r, y, h, Zc, J, split, dz[split]) == 0, "correction");
      }
      double n0 = norm(dz[0], 3 * nu), dd = 0;
      for (int i = 0; i < 3 * nu; i++) dd = fmax(dd, fabs(dz[0][i] - dz[1][i]));
      printf("%s, correction %d: |dz| %.3e, split against the stages' matrix %.2e\n",
             kind == PEND ? "pendulum" : "oscillators", it + 1, n0, dd);
      if (kind == OSC) CHECK(dd <= 1e-12 * fmax(n0, 1e-300) || n0 < 1e-15, "split %.3g against %.3g", dd, n0);
      if (it == 1) {
        if (kind == OSC) CHECK(n0 < 1e-13, "linear: a second correction of %.3g", n0);
        if (kind == PEND) CHECK(n0 < 0.05 * prev, "pendulum: %.3g after %.3g", n0, prev);
      }
      if (it == 2 && kind == PEND)
        CHECK(n0 < 10 * prev * prev + 1e-14, "not quadratic: %.3g after %.3g", n0, prev);
      for (int a = 0; a < 3; a++)
        for (int k = 0; k < nu; k++) Z[a * d + r.u[k]] += dz[0][a * nu + k];
      prev = n0;
    }
    radau_free(&r);
  }
}

/* The shape is data: the oscillators in two layouts, and with the callbacks'
 * arrays 3 entries longer than the states, take the same steps to the same
 * end state; the entries past the states stay 0. */
static void test_layouts(void) {
  prob pa = make(OSC, 0, 0), pbb = make(OSC, 1, 0), pc = make(OSC, 0, 3);
  radau ra, rb, rc;
  start(&ra, &pa, 1e-8);
  start(&rb, &pbb, 1e-8);
  start(&rc, &pc, 1e-8);
  int dir = 0;
  radau_set_roots(&ra, 1, &dir);
  radau_set_roots(&rb, 1, &dir);
  radau_set_roots(&rc, 1, &dir);
  int roots[3] = {0, 0, 0};
  radau *rs[3] = {&ra, &rb, &rc};
  for (int k = 0; k < 3; k++) {
    rs[k]->tstop = 2;
    int rcode;
    while ((rcode = radau_step(rs[k])) == RADAU_STEP || rcode == RADAU_ROOT)
      if (rcode == RADAU_ROOT) {
        roots[k]++;
        radau_set_roots(rs[k], 1, &dir);
      }
    CHECK(rcode == RADAU_TSTOP, "layout %d: the run ended with %d", k, rcode);
  }
  double d = 0, dc = 0;
  for (int i = 0; i < 3; i++) {
    d = fmax(d, fabs(ra.y[pa.X[i]] - rb.y[pbb.X[i]]) + fabs(ra.y[pa.V[i]] - rb.y[pbb.V[i]]));
    dc = fmax(dc, fabs(ra.y[pa.X[i]] - rc.y[pc.X[i]]) + fabs(ra.y[pa.V[i]] - rc.y[pc.V[i]]));
  }
  d = fmax(d, fabs(ra.y[pa.E] - rb.y[pbb.E]));
  dc = fmax(dc, fabs(ra.y[pa.E] - rc.y[pc.E]));
  printf("layouts: %ld / %ld / %ld steps, %d / %d / %d roots; end states differ by %.2e "
         "(interleaved), %.2e (padded)\n",
         ra.st.steps, rb.st.steps, rc.st.steps, roots[0], roots[1], roots[2], d, dc);
  /* interleaved, the sums over the states run in another order: the same
   * solution to below its error (6e-10 here), within 1% of the steps */
  CHECK(labs(ra.st.steps - rb.st.steps) <= ra.st.steps / 100 && roots[0] == roots[1] &&
            roots[0] > 0,
        "the interleaved layout: %ld steps, %d roots against %ld, %d", rb.st.steps, roots[1],
        ra.st.steps, roots[0]);
  CHECK(d < 3e-10, "the interleaved layout's end state differs by %.3g", d);
  CHECK(ra.st.steps == rc.st.steps && roots[0] == roots[2] && dc == 0,
        "padded arrays: %ld steps, %d roots, end state off by %.3g", rc.st.steps, roots[2], dc);
  CHECK(!pc.padding_seen, "an entry past the states reached f not 0");
  radau_free(&ra);
  radau_free(&rb);
  radau_free(&rc);
}

/* Shapes that do not partition the states, and too many roots, refused. */
static void test_bad_shapes(void) {
  prob pb = make(OSC, 0, 0);
  radau_sys rs = {.ud = &pb, .f = f, .jac = jac, .g = g, .scale = scale, .creeps = creeps};
  double y0[MAXN] = {0}, at[MAXN];
  for (int i = 0; i < MAXN; i++) at[i] = 1e-9;
  int u[] = {3, 4, 5}, p[] = {0, 1, 2}, q[] = {6}, twice[] = {3, 4, 4}, out[] = {3, 4, 7};
  struct {
    const char *what;
    radau_shape s;
  } bad[] = {
      {"a state twice", {.ny = 7, .dim = 7, .nu = 3, .u = twice, .np = 3, .p = p, .nq = 1, .q = q}},
      {"an index past ny", {.ny = 7, .dim = 7, .nu = 3, .u = out, .np = 3, .p = p, .nq = 1, .q = q}},
      {"a state missing", {.ny = 7, .dim = 7, .nu = 3, .u = u, .np = 3, .p = p, .nq = 0, .q = q}},
      {"more positions than rates", {.ny = 7, .dim = 7, .nu = 2, .u = u, .np = 3, .p = p, .nq = 1, .q = q}},
      {"dim below ny", {.ny = 7, .dim = 6, .nu = 3, .u = u, .np = 3, .p = p, .nq = 1, .q = q}},
  };
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    radau r;
    int rc = radau_init(&r, &rs, &bad[k].s, 1e-8, at, 0, 0, y0);
    CHECK(rc == RADAU_ESHAPE, "%s: radau_init gave %d", bad[k].what, rc);
    if (!rc) radau_free(&r);
  }
  radau_shape good = {.ny = 7, .dim = 7, .nu = 3, .u = u, .np = 3, .p = p, .nq = 1, .q = q,
                      .maxroot = 1};
  radau r;
  CHECK(radau_init(&r, &rs, &good, 1e-8, at, 0, 0, y0) == 0, "the good shape refused");
  int dir[2] = {0, 0};
  CHECK(radau_set_roots(&r, 2, dir) == RADAU_ESHAPE, "two roots beyond maxroot 1 taken");
  CHECK(radau_set_roots(&r, 1, dir) == 0, "one root refused");
  radau_free(&r);
}

int main(void) {
  test_newton();
  test_layouts();
  test_bad_shapes();
  /* accuracy against the tolerance, for both Newton matrices */
  for (int creep = 0; creep < 2; creep++) {
    double last = INFINITY;
    for (double rt = 1e-5; rt >= 0.99e-9; rt /= 10) {
      prob pb = make(OSC, 0, 0);
      pb.creep = creep;
      radau r;
      start(&r, &pb, rt);
      long n = run_to(&r, 2.0);
      double ref[MAXN];
      exact(&pb, 2.0, ref);
      double e = max_err(&pb, r.y, ref);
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
      radau_free(&r);
    }
  }
  /* both Newton matrices give the same solution (to the tolerance) */
  {
    prob a = make(OSC, 0, 0), b = make(OSC, 0, 0);
    b.creep = 1;
    radau ra, rb;
    start(&ra, &a, 1e-8);
    start(&rb, &b, 1e-8);
    CHECK(run_to(&ra, 1.3) > 0 && run_to(&rb, 1.3) > 0, "runs to 1.3 s");
    double d = max_err(&a, ra.y, rb.y);
    printf("single Jacobian against the stages' own: %.2e\n", d);
    CHECK(d < 1e-7, "the two Newton matrices differ by %.3g", d);
    radau_free(&ra);
    radau_free(&rb);
  }
  /* the dense output inside the last step */
  {
    prob pb = make(OSC, 0, 0);
    radau r;
    start(&r, &pb, 1e-8);
    double worst = 0;
    const int x = pb.X[0];
    for (int k = 0; k < 40; k++) {
      CHECK(radau_step(&r) == RADAU_STEP, "step %d", k);
      for (int j = 1; j < 4; j++) {
        double t = r.t0 + r.hl * j / 4, y[MAXN], ref[MAXN], d1[MAXN], d2[MAXN];
        radau_dky(&r, t, 0, y);
        exact(&pb, t, ref);
        worst = fmax(worst, max_err(&pb, y, ref));
        /* the derivative: against a central difference of the polynomial */
        radau_dky(&r, t + 1e-3 * r.hl, 0, d1);
        radau_dky(&r, t - 1e-3 * r.hl, 0, d2);
        radau_dky(&r, t, 1, y);
        double fd = (d1[x] - d2[x]) / (2e-3 * r.hl);
        CHECK(fabs(y[x] - fd) < 1e-5 * (1 + fabs(fd)), "dense derivative %.9g, difference %.9g",
              y[x], fd);
      }
    }
    printf("dense output, 40 steps at rtol 1e-8: worst error %.2e\n", worst);
    CHECK(worst < 1e-6, "dense output error %.3g", worst);
    CHECK(worst > 0, "the dense output is exact: the test is not testing");
    radau_free(&r);
  }
  /* the first zero of x1 = cos(3 t), downwards: t = pi / 6 */
  {
    prob pb = make(OSC, 1, 0);
    radau r;
    start(&r, &pb, 1e-6);
    int dir = -1;
    radau_set_roots(&r, 1, &dir);
    r.tstop = 2;
    int rc, guard = 0;
    while ((rc = radau_step(&r)) == RADAU_STEP && guard++ < 100000) {
    }
    double want = M_PI / 6, ref[MAXN];
    exact(&pb, r.t, ref);
    const int x = pb.X[0];
    printf("root: t = %.15f (exact %.15f), x1 there %.2e, state error %.2e, %ld re-steps\n", r.t,
           want, r.y[x], max_err(&pb, r.y, ref), r.st.root_steps);
    CHECK(rc == RADAU_ROOT && r.found[0] == 1, "no root returned (%d)", rc);
    CHECK(fabs(r.t - want) < 1e-9, "root at %.15g, exact %.15g", r.t, want);
    CHECK(fabs(r.y[x]) < 1e-12, "x1 = %.3g at the root", r.y[x]);
    CHECK(r.st.root_steps >= 1, "the root's state came from the dense output");
    /* the dense output alone is less accurate than the re-step: a test of
     * something only if the step was long enough for that to show */
    CHECK(max_err(&pb, r.y, ref) < 1e-6, "state at the root off by %.3g", max_err(&pb, r.y, ref));
    /* on after the root: the next one (x1 rising through zero) is not in
     * this direction; the run reaches its end */
    radau_set_roots(&r, 1, &dir);
    r.tstop = 3;
    while ((rc = radau_step(&r)) == RADAU_STEP) {
    }
    CHECK(rc == RADAU_ROOT && fabs(r.t - 5 * M_PI / 6) < 1e-8,
          "second downward zero at %.12g (expected 5 pi / 6)", r.t);
    radau_free(&r);
  }
  /* a stiff rate and a stiff unknown without a position do not limit the
   * step (an explicit method would need h < 2e-6, 1e6 steps for 2 s) */
  for (int creep = 0; creep < 2; creep++) {
    prob pb = make(STIFF, 0, 0);
    pb.creep = creep;
    radau r;
    start(&r, &pb, 1e-6);
    long n = run_to(&r, 2.0);
    double ref[MAXN];
    exact(&pb, 2.0, ref);
    const int th = pb.X[1], z = pb.V[1], s = pb.S;
    printf("stiff (lambda -1e6), creep %d: %ld steps for 2 s, th %.12f (exact %.12f), z %.2e, "
           "s %.12f (exact %.12f)\n",
           creep, n, r.y[th], ref[th], r.y[z], r.y[s], ref[s]);
    CHECK(n > 0 && n < 2000, "%ld steps", n);
    CHECK(fabs(r.y[th] - ref[th]) < 1e-9, "th %.12g, exact %.12g", r.y[th], ref[th]);
    CHECK(fabs(r.y[z]) < 1e-9, "z %.3g, exact 0 (exp(-2e6))", r.y[z]);
    CHECK(fabs(r.y[s] - ref[s]) < 1e-5, "s %.12g, exact %.12g", r.y[s], ref[s]);
    CHECK(max_err(&pb, r.y, ref) < 1e-5, "the state: %.3g", max_err(&pb, r.y, ref));
    radau_free(&r);
  }
  /* every zero of x1 = cos(3 t) in (0, 30] in both directions, each once:
   * a re-step that lands a hair before its zero must not find it again */
  {
    prob pb = make(OSC, 0, 0);
    radau r;
    start(&r, &pb, 1e-7);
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
    printf("zeros of x1 in (0, 30]: %d found (%d exist), %d twice, worst time error %.2e\n", n,
           want, twice, worst);
    CHECK(rc == RADAU_TSTOP, "the run ended with %d", rc);
    CHECK(n == want && twice == 0, "%d zeros found, %d of them twice; %d exist", n, twice, want);
    CHECK(worst < 1e-9, "a zero %.3g s off", worst);
    radau_free(&r);
  }
  /* a stop time within the time's resolution of the current time is
   * reached, not a failure */
  {
    prob pb = make(PEND, 0, 0);
    radau r;
    start(&r, &pb, 1e-8);
    r.tstop = 1e-3;
    CHECK(run_to(&r, 1e-3) > 0, "run to 1e-3 s");
    r.tstop = 1e-3 + 2e-18;
    CHECK(radau_step(&r) == RADAU_TSTOP && r.t == r.tstop, "a stop time 2e-18 s ahead: t %.17g",
          r.t);
    r.tstop = 1e-3 + 1e-6;
    CHECK(run_to(&r, r.tstop) > 0 && r.t == r.tstop, "then on by 1e-6 s: t %.17g", r.t);
    radau_free(&r);
  }
  /* a refused state ends the step with RADAU_EREFUSED */
  {
    prob pb = make(PEND, 0, 0);
    pb.refuse_after = 50;
    radau r;
    start(&r, &pb, 1e-8);
    r.tstop = 2;
    int rc;
    while ((rc = radau_step(&r)) == RADAU_STEP) {
    }
    CHECK(rc == RADAU_EREFUSED, "a refused state gave %d", rc);
    radau_free(&r);
  }
  return check_result("radau");
}
