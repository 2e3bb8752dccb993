/* A run's extremes and fatigue from the integrator's dense output (issue 25
 * item 2): the same at every output step dt, and equal to the exact cycle's
 * where the run has reached the cycle.  Before, both were read off the
 * output grid: the life of `run 5` was 12 710, 8795 and 8728 h at dt 0.01,
 * 0.001 and 0.0001 s. */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "stickslip/analysis.h"

static ss_run *run_at(double dt, double T) {
  ss_params p;
  ss_params_default(&p);
  p.dt = dt;
  ss_run *r = NULL;
  ss_error e = {0, ""};
  CHECK(ss_simulate(&p, T, NULL, &r, &e) == SS_OK, "run %g s at dt %g: %s", T, dt, e.msg);
  return r;
}

static double run_life(const ss_run *r, double t0, double t1) {
  ss_sn_curve sn;
  ss_sn_curve_default(&sn);
  ss_damage d;
  ss_error e = {0, ""};
  const ss_series_info *ms = ss_series_find("Mshaft");
  CHECK(ss_run_fatigue(r, ms, t0, t1, 0, 0, &sn, NULL, &d, &e) == SS_OK, "%s", e.msg);
  return d.life_h;
}

int main(void) {
  ss_params p;
  ss_params_default(&p);
  ss_error e = {0, ""};
  ss_orbit o;
  ss_orbit_opts oo;
  ss_orbit_opts_default(&oo);
  CHECK(ss_orbit_find(&p, NULL, &oo, NULL, &o, &e) == SS_OK, "%s", e.msg);
  ss_sn_curve sn;
  ss_sn_curve_default(&sn);
  ss_damage dc;
  CHECK(ss_orbit_fatigue(&o, "Mshaft", &sn, NULL, &dc, &e) == SS_OK, "%s", e.msg);
  const ss_orbit_series *ow1 = ss_orbit_series_find(&o, "w1");
  const ss_orbit_series *oms = ss_orbit_series_find(&o, "Mshaft");
  CHECK(ow1 && oms, "the cycle's series");
  /* the paper cycle's w1 peaks at 4.1191334 rad/s (independent integrators agree to 1e-6) */
  CHECK_NEAR(ow1->max, 4.1191334, 1e-6);

  /* `run 5; fatigue run` at three output steps: within 0.5 % */
  double dts[3] = {0.01, 0.001, 0.0001}, life[3], ctl[3];
  for (int i = 0; i < 3; i++) {
    ss_run *r = run_at(dts[i], 5);
    if (!r) return check_result("fatigue_dense");
    life[i] = run_life(r, 0, 5);
    ss_drive_measure m;
    ss_run_drive_measure(r, 3, &m);
    printf("dt %g: fatigue run %.1f h, control's table %.1f h, Mshaft %.3f .. %.3f Nm\n", dts[i],
           life[i], m.life_h, m.msh_min, m.msh_max);
    /* control's table: after 3 s the run is on the cycle: its exact extremes
     * (to 1e-5 of the range: two integrators and 3 s of approach) */
    CHECK_NEAR(m.msh_max, oms->max, 1e-5 * (oms->max - oms->min));
    CHECK_NEAR(m.msh_min, oms->min, 1e-5 * (oms->max - oms->min));
    ctl[i] = m.life_h;
    ss_run_free(r);
  }
  for (int i = 1; i < 3; i++)
    CHECK(fabs(life[i] - life[0]) <= 0.005 * life[0], "life %g h at dt %g against %g h at dt %g",
          life[i], dts[i], life[0], dts[0]);
  for (int i = 1; i < 3; i++)
    CHECK(fabs(ctl[i] - ctl[0]) <= 0.005 * ctl[0], "control's life %g h at dt %g, %g h at dt %g",
          ctl[i], dts[i], ctl[0], dts[0]);

  /* control's mean adhesion and slip (issue 25): the time averages from the
   * integrals on the dense output, the same at every dt and for both methods
   * (they were means of the grid's samples: 0.34645, 0.34632, 0.34634 and
   * 0.09440, 0.09471, 0.09475 m/s at dt 0.01, 0.001, 0.0001).  Independently:
   * the trapezoidal rule on a grid of 1e-5 s (error O(dt^2)). */
  for (int method = 0; method < 2; method++) {
    double tau[3], slip[3];
    for (int i = 0; i < 3; i++) {
      ss_params q;
      ss_params_default(&q);
      q.dt = dts[i];
      q.method = method ? SS_METHOD_BDF : SS_METHOD_RADAU;
      ss_run *rr = NULL;
      CHECK(ss_simulate(&q, 5, NULL, &rr, &e) == SS_OK, "%s", e.msg);
      if (!rr) return check_result("fatigue_dense");
      ss_drive_measure m;
      ss_run_drive_measure(rr, 3, &m);
      tau[i] = m.tau, slip[i] = m.slip;
      printf("%s dt %g: mean tau %.10f, mean slip %.10f m/s\n", method ? "bdf" : "radau", dts[i],
             m.tau, m.slip);
      ss_run_free(rr);
    }
    for (int i = 1; i < 3; i++) {
      CHECK(fabs(tau[i] - tau[0]) <= 1e-10 * tau[0], "mean tau %.12g at dt %g, %.12g at dt %g",
            tau[i], dts[i], tau[0], dts[0]);
      CHECK(fabs(slip[i] - slip[0]) <= 1e-10 * slip[0], "mean slip %.12g at dt %g, %.12g at dt %g",
            slip[i], dts[i], slip[0], dts[0]);
    }
    ss_params q;
    ss_params_default(&q);
    q.dt = 1e-5;
    q.method = method ? SS_METHOD_BDF : SS_METHOD_RADAU;
    ss_run *rr = NULL;
    CHECK(ss_simulate(&q, 5, NULL, &rr, &e) == SS_OK, "%s", e.msg);
    if (!rr) return check_result("fatigue_dense");
    const char *nm[4] = {"tau1", "tau2", "s1", "s2"};
    double tr[4];
    for (int k = 0; k < 4; k++) {
      const ss_series_info *si = ss_series_find(nm[k]);
      size_t a = ss_run_index(rr, 3);
      double sum = 0;
      for (size_t j = a; j + 1 < rr->n; j++)
        sum += 0.5 * (rr->t[j + 1] - rr->t[j]) *
               (ss_series_value(rr, si, j) + ss_series_value(rr, si, j + 1));
      tr[k] = sum / (rr->t[rr->n - 1] - rr->t[a]);
    }
    ss_run_free(rr);
    printf("trapezoid at 1e-5 s: mean tau %.10f, mean slip %.10f m/s\n", 0.5 * (tr[0] + tr[1]),
           0.5 * (tr[2] + tr[3]));
    CHECK_NEAR(tau[0], 0.5 * (tr[0] + tr[1]), 1e-6);
    CHECK_NEAR(slip[0], 0.5 * (tr[2] + tr[3]), 1e-6);
  }

  /* a coarse run (dt 0.01 s, 60 output points a cycle... fewer than the
   * cycle's turning points) on the cycle: its extremes and its life are the
   * cycle's */
  ss_run *r = run_at(0.01, 60);
  if (!r) return check_result("fatigue_dense");
  const ss_series_info *w1 = ss_series_find("w1");
  double lo, hi;
  CHECK(ss_run_extremes(r, w1, 10, 60, &lo, &hi), "extremes of w1");
  CHECK_NEAR(hi, 4.1191334, 1e-6);
  CHECK_NEAR(lo, ow1->min, 1e-6);
  double lr = run_life(r, 10, 60);
  printf("cycle %.1f h, run 10 .. 60 s at dt 0.01 s %.1f h\n", dc.life_h, lr);
  CHECK(fabs(lr - dc.life_h) <= 0.005 * dc.life_h, "life %g h of the run on the cycle, %g h the cycle's",
        lr, dc.life_h);
  /* a series without a record (Mt1) is read off the output points, and a
   * window between output points holds none */
  const ss_series_info *mt = ss_series_find("Mt1");
  CHECK(ss_run_extremes(r, mt, 10, 60, &lo, &hi) && hi > lo, "Mt1 %g .. %g", lo, hi);
  CHECK(!ss_run_extremes(r, w1, 10.001, 10.002, &lo, &hi) && isnan(lo), "an empty window");
  ss_run_free(r);
  ss_orbit_free(&o);
  return check_result("fatigue_dense");
}
