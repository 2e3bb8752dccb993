/* The adhesion controller (control = slip): its Jacobian against finite
 * differences; the state layout (the plain drive keeps its 9 states, the
 * controller adds two); the energy balance with the actuator's torque; and at
 * the paper's M0 = 15300 and 17000 Nm: no stick event once it has settled,
 * the slip held at the set point, the adhesion used against the uncontrolled
 * drive; the analyses that cannot take its states refuse. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip/analysis.h"
#include "stickslip/sim.h"

static void jacobian(const ss_params *p, const double y0[SS_NY]) {
  int mode[2] = {SS_FORWARD, SS_FORWARD};
  double J[SS_NY * SS_NY], y[SS_NY], fp[SS_NY], fm[SS_NY];
  ss_jac(p, mode, y0, J);
  for (int j = 0; j < SS_NY; j++) {
    double h = 1e-7 * fmax(fabs(y0[j]), 1e-3);
    memcpy(y, y0, sizeof y);
    y[j] = y0[j] + h;
    ss_rhs(p, mode, y, fp);
    y[j] = y0[j] - h;
    ss_rhs(p, mode, y, fm);
    for (int i = 0; i < SS_NY; i++) {
      double num = (fp[i] - fm[i]) / (2 * h), an = J[i * SS_NY + j];
      double scale = fmax(fabs(an), 1e-6 * (fabs(fp[i]) + fabs(fm[i])) / h);
      CHECK(fabs(num - an) <= 1e-5 * scale + 1e-9, "J[%d][%d]: analytic %.10g fd %.10g", i, j, an,
            num);
    }
  }
}

/* Stick entries of either wheel after t0, and the mean friction coefficient,
 * slip and the axle torque's range over [t0, end]. */
typedef struct {
  int sticks;
  double tau, s, Msh_min, Msh_max;
} stats;

static stats measure(const ss_run *r, double t0) {
  stats st = {0, 0, 0, INFINITY, -INFINITY};
  for (size_t i = 0; i < r->nev; i++)
    if (r->ev[i].t >= t0 && r->ev[i].kind == SS_EV_STICK) st.sticks++;
  const ss_series_info *tau1 = ss_series_find("tau1"), *tau2 = ss_series_find("tau2");
  const ss_series_info *ms = ss_series_find("Mshaft"), *s1 = ss_series_find("s1");
  size_t n = 0;
  for (size_t k = ss_run_index(r, t0); k < r->n; k++, n++) {
    st.tau += 0.5 * (ss_series_value(r, tau1, k) + ss_series_value(r, tau2, k));
    st.s += ss_series_value(r, s1, k);
    double m = ss_series_value(r, ms, k);
    st.Msh_min = fmin(st.Msh_min, m), st.Msh_max = fmax(st.Msh_max, m);
  }
  st.tau /= (double)n, st.s /= (double)n;
  return st;
}

int main(void) {
  ss_params p;
  ss_params_default(&p);
  ss_error e;
  CHECK(ss_state_size(&p) == SS_NY_PLAIN && SS_NY_PLAIN == 9, "plain drive: %d states",
        ss_state_size(&p));
  p.control = SS_CONTROL_SLIP;
  CHECK(ss_state_size(&p) == SS_NY, "controlled: %d states", ss_state_size(&p));
  /* the initial actuator torque is the demand */
  double y0[SS_NY];
  p.wr_0 = 12.0;
  ss_initial_state(&p, y0);
  CHECK_NEAR(y0[SS_MA], p.M0 + p.Km * (12.0 - p.u * p.v / p.r), 1e-9);
  p.wr_0 = NAN;
  /* Jacobian in the three regimes: no cut (slip below the set point, no
   * integral), cut acting, slip above the set point */
  double y[SS_NY] = {1e-4, 3e-4, 0.05, 0, 0, 0, 10, 10, 1, 12000, 0};
  double slips[] = {0.005, 0.03, 0.3};
  double xis[] = {0, 1e-3, 1e-4};
  for (int k = 0; k < 3; k++) {
    y[SS_Z1] = y[SS_Z2] = slips[k] / p.r;
    y[SS_ZR] = p.u * slips[k] / p.r;
    y[SS_XI] = xis[k];
    jacobian(&p, y);
  }
  /* variational integrators and steady states refuse the controller */
  ss_sim_state st;
  ss_sim_state_initial(&p, &st);
  ss_integrator *it = NULL;
  int rc = ss_integrator_new(&p, &st, 1, &it, &e);
  CHECK(rc == SS_EINVAL && strstr(e.msg, "set control none"), "variational: %d %s", rc, e.msg);
  ss_integrator_free(it);
  ss_equilibria E;
  rc = ss_equilibria_find(&p, NULL, &E, &e);
  CHECK(rc == SS_EINVAL && strstr(e.msg, "set control none"), "equilibria: %d %s", rc, e.msg);

  double M0s[] = {15300, 17000};
  for (int m = 0; m < 2; m++) {
    ss_params q = p, u = p;
    q.M0 = u.M0 = M0s[m];
    u.control = SS_CONTROL_NONE;
    ss_run *rc_run = NULL, *ru = NULL;
    CHECK(ss_simulate(&q, 10, NULL, &rc_run, &e) == SS_OK, "controlled run: %s", e.msg);
    CHECK(ss_simulate(&u, 10, NULL, &ru, &e) == SS_OK, "plain run: %s", e.msg);
    if (!rc_run || !ru) continue;
    stats c = measure(rc_run, 3), n = measure(ru, 3);
    printf("M0 %.0f: controlled: %d sticks after 3 s, mean tau %.5f, slip %.5f m/s, Mshaft "
           "%.1f .. %.1f Nm; plain: %d sticks, mean tau %.5f, Mshaft %.1f .. %.1f Nm\n",
           M0s[m], c.sticks, c.tau, c.s, c.Msh_min, c.Msh_max, n.sticks, n.tau, n.Msh_min,
           n.Msh_max);
    CHECK(c.sticks == 0, "M0 %g: %d stick events after the controller settled", M0s[m], c.sticks);
    CHECK(n.sticks > 10, "M0 %g: the plain drive sticks (%d)", M0s[m], n.sticks);
    /* the slip at the end is the set point, the torque the curve's there */
    double s_end = p.r * rc_run->y_final[SS_Z1];
    CHECK_NEAR(s_end, p.ctl_sref, 1e-6);
    CHECK_NEAR(ss_control_slip(&q, rc_run->y_final), p.ctl_sref, 1e-6);
    CHECK(c.tau > n.tau, "M0 %g: adhesion used %g not above the plain drive's %g", M0s[m], c.tau,
          n.tau);
    CHECK_REL(c.tau, ss_tau_pos(&p, p.ctl_sref, NULL, NULL), 1e-4);
    CHECK(c.Msh_max - c.Msh_min < 1e-3 * (n.Msh_max - n.Msh_min), "M0 %g: shaft range %g vs %g",
          M0s[m], c.Msh_max - c.Msh_min, n.Msh_max - n.Msh_min);
    /* energy: the actuator's torque does the motor work */
    const double *yf = rc_run->y_final, *yi = rc_run->y0;
    double dE = ss_kinetic_energy(&q, yf) + ss_elastic_energy(&q, yf) - ss_kinetic_energy(&q, yi) -
                ss_elastic_energy(&q, yi);
    CHECK(fabs(yf[SS_WM] - yf[SS_WF] - dE) < 1e-6 * yf[SS_WM], "M0 %g energy: %g", M0s[m],
          yf[SS_WM] - yf[SS_WF] - dE);
    ss_run_free(rc_run);
    ss_run_free(ru);
  }
  return check_result("control");
}
