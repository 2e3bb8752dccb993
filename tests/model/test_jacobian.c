/* Test 2: the analytic Jacobian against central finite differences of the
 * right-hand side at random states, in every combination of wheel modes, for
 * the exact treatment and the regularised one. */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "stickslip/model.h"

static double urand(double lo, double hi) { return lo + (hi - lo) * (rand() / (double)RAND_MAX); }

/* A random state; a sliding wheel gets a slip of its mode's sign, away from
 * the kinks of the law (b and b + delta), on either branch. */
static void random_state(const ss_params *p, const int mode[2], double y[SS_NY]) {
  y[SS_TH1] = urand(-2e-3, 2e-3);
  y[SS_TH2] = urand(-2e-3, 2e-3);
  y[SS_THR] = urand(-0.1, 0.1);
  for (int w = 0; w < 2; w++) {
    double s = pow(10, urand(-4.5, 0)); /* 3e-5 .. 1 m/s */
    y[SS_Z1 + w] = mode[w] == SS_STUCK ? 0 : mode[w] * s / p->r;
  }
  y[SS_ZR] = urand(-2, 2);
  y[SS_WM] = urand(0, 1e6);
  y[SS_WF] = urand(0, 1e6);
  y[SS_DS] = urand(0, 1e5);
  y[SS_MA] = y[SS_XI] = 0; /* the controller's states (control none: unused) */
}

static void check_at(const ss_params *p, const int mode[2], const double y0[SS_NY]) {
  double J[SS_NY * SS_NY], y[SS_NY], fp[SS_NY], fm[SS_NY];
  ss_jac(p, mode, y0, J);
  for (int j = 0; j < SS_NY; j++) {
    double h = 1e-7 * fmax(fabs(y0[j]), j == SS_Z1 || j == SS_Z2 ? 1e-3 : 1e-2);
    for (int i = 0; i < SS_NY; i++) y[i] = y0[i];
    y[j] = y0[j] + h;
    ss_rhs(p, mode, y, fp);
    y[j] = y0[j] - h;
    ss_rhs(p, mode, y, fm);
    for (int i = 0; i < SS_NY; i++) {
      double num = (fp[i] - fm[i]) / (2 * h), an = J[i * SS_NY + j];
      double scale = fmax(fabs(an), 1e-6 * (fabs(fp[i]) + fabs(fm[i])) / h);
      CHECK(fabs(num - an) <= 1e-5 * scale + 1e-9, "mode (%d,%d) J[%d][%d]: analytic %.10g fd %.10g",
            mode[0], mode[1], i, j, an, num);
    }
  }
}

int main(void) {
  ss_params p;
  ss_params_default(&p);
  srand(12345);
  int modes[3] = {SS_BACKWARD, SS_STUCK, SS_FORWARD};
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++)
      for (int k = 0; k < 20; k++) {
        int m[2] = {modes[a], modes[b]};
        double y[SS_NY];
        random_state(&p, m, y);
        check_at(&p, m, y);
      }
  /* Regularised: no modes; slips of both signs and inside the tanh layer. */
  p.friction = SS_FRICTION_REGULARISED;
  for (int k = 0; k < 40; k++) {
    int m[2] = {SS_FORWARD, SS_FORWARD};
    double y[SS_NY];
    random_state(&p, m, y);
    if (k % 2) y[SS_Z1] = -y[SS_Z1];
    if (k % 4 == 0) y[SS_Z2] = urand(-0.5, 0.5) * p.eps / p.r; /* |s| < b: inside the layer */
    check_at(&p, m, y);
  }
  /* The stuck rows really are zero, and the needed torque balances the wheel. */
  {
    int m[2] = {SS_STUCK, SS_STUCK};
    double y[SS_NY], f[SS_NY];
    p.friction = SS_FRICTION_EXACT;
    random_state(&p, m, y);
    ss_rhs(&p, m, y, f);
    CHECK_NEAR(f[SS_Z1], 0, 0);
    CHECK_NEAR(f[SS_Z2], 0, 0);
    CHECK_NEAR(ss_friction_torque(&p, 0, SS_STUCK, y), p.k1 * (y[SS_TH2] - y[SS_TH1]), 1e-9);
  }
  /* The needed torque's gradient: the angle entries against central
   * differences (the torque is linear in the angles), the rest untouched. */
  for (int w = 0; w < 2; w++) {
    int m[2] = {SS_STUCK, SS_STUCK};
    double y[SS_NY], g[SS_NY];
    random_state(&p, m, y);
    for (int i = 0; i < SS_NY; i++) g[i] = 7;
    ss_needed_torque_grad(&p, w, g);
    for (int j = SS_TH1; j <= SS_THR; j++) {
      double yp[SS_NY], ym[SS_NY], h = 1e-4;
      for (int i = 0; i < SS_NY; i++) yp[i] = ym[i] = y[i];
      yp[j] += h, ym[j] -= h;
      double num = (ss_needed_torque(&p, w, yp) - ss_needed_torque(&p, w, ym)) / (2 * h);
      if (w == 0 && j == SS_THR) CHECK_NEAR(g[j], 7, 0); /* wheel 1 does not feel the rotor */
      else CHECK_REL(g[j], num, 1e-6);
    }
    CHECK_NEAR(g[SS_TH2], w == 0 ? p.k1 : -p.k1 - p.kr * p.u * p.u, 1e-9 * p.k1);
    for (int i = SS_THR + 1; i < SS_NY; i++) CHECK_NEAR(g[i], 7, 0);
  }
  /* With the dampers c1, cr (not in the paper): the same checks in every
   * mode, the needed torque's gradient now also in the rates, and the stuck
   * wheel's torque the balance with the dampers' torques. */
  p = (ss_params){0};
  ss_params_default(&p);
  const double cs[][2] = {{325, 63}, {5e3, 0}, {0, 800}, {2e4, 2e3}};
  for (int q = 0; q < 4; q++) {
    p.c1 = cs[q][0], p.cr = cs[q][1];
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++)
        for (int k = 0; k < 10; k++) {
          int m[2] = {modes[a], modes[b]};
          double y[SS_NY];
          random_state(&p, m, y);
          check_at(&p, m, y);
        }
    for (int w = 0; w < 2; w++) {
      int m[2] = {SS_STUCK, SS_STUCK};
      double y[SS_NY], g[SS_NY], f[SS_NY];
      random_state(&p, m, y);
      y[SS_Z1 + w] = 0;
      for (int i = 0; i < SS_NY; i++) g[i] = 7;
      ss_needed_torque_grad(&p, w, g);
      for (int j = SS_TH1; j <= SS_ZR; j++) {
        double yp[SS_NY], ym[SS_NY], h = 1e-4;
        for (int i = 0; i < SS_NY; i++) yp[i] = ym[i] = y[i];
        yp[j] += h, ym[j] -= h;
        double num = (ss_needed_torque(&p, w, yp) - ss_needed_torque(&p, w, ym)) / (2 * h);
        if (w == 0 && (j == SS_THR || j == SS_ZR)) CHECK_NEAR(g[j], 7, 0);
        else CHECK_NEAR(g[j], num, 1e-6 * (fabs(num) + p.c1 + p.cr + 1));
      }
      /* written out: wheel 1 holds -k1 (th1 - th2) - c1 (z1 - z2) */
      double d = y[SS_TH1] - y[SS_TH2], dz = y[SS_Z1] - y[SS_Z2];
      double e = p.u * y[SS_TH2] - y[SS_THR], ez = p.u * y[SS_Z2] - y[SS_ZR];
      double want = w == 0 ? -p.k1 * d - p.c1 * dz
                           : p.k1 * d + p.c1 * dz - p.u * (p.kr * e + p.cr * ez);
      CHECK_NEAR(ss_needed_torque(&p, w, y), want, 1e-9 * (fabs(want) + 1));
      /* stuck, the wheel does not accelerate */
      ss_rhs(&p, m, y, f);
      CHECK_NEAR(f[SS_Z1 + w], 0, 0);
      /* the rotor's acceleration, written out */
      double Mm = p.M0 + p.Km * y[SS_ZR];
      CHECK_NEAR(f[SS_ZR], (p.kr * e + p.cr * ez + Mm) / p.Ir, 1e-9 * (fabs(f[SS_ZR]) + 1));
      CHECK_NEAR(f[SS_WF] - f[SS_DS] - (ss_friction_torque(&p, 0, SS_STUCK, y) * (p.v / p.r) +
                                        ss_friction_torque(&p, 1, SS_STUCK, y) * (p.v / p.r)),
                 0, 1e-6 * (fabs(f[SS_WF]) + 1));
    }
  }
  return check_result("jacobian");
}
