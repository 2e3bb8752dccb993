/* Limit cycle of the paper case: the period against the spacing of the
 * stick events of a run, the two sections against each other, stick
 * fractions against the stored modes. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "stickslip/analysis.h"

int main(void) {
  ss_params p;
  ss_params_default(&p);
  ss_error err = {0};
  ss_run *run = NULL;
  int rc = ss_simulate(&p, 3, NULL, &run, &err);
  CHECK(rc == SS_OK && run, "simulate: %s", err.msg);
  if (!run) return check_result("analysis cycle");

  ss_cycle_opts o;
  ss_cycle_opts_default(&o);
  o.t_settle = 1;
  ss_cycle c;
  rc = ss_cycle_analyse(run, &o, &c, &err);
  CHECK(rc == SS_OK && c.found && c.converged, "cycle: rc %d %s", rc, err.msg);
  CHECK(c.section == SS_SECTION_STICK, "auto picks the stick events");
  CHECK(c.multiplicity == 1, "period-1 cycle: %d", c.multiplicity);

  /* mean spacing of the last 8 stick entries of wheel 1, from the log */
  double ts[4096];
  int n = 0;
  for (size_t i = 0; i < run->nev && n < 4096; i++)
    if (run->ev[i].wheel == 0 && run->ev[i].kind == SS_EV_STICK) ts[n++] = run->ev[i].t;
  CHECK(n >= 10, "%d stick events", n);
  if (n >= 10) {
    double mean = (ts[n - 1] - ts[n - 9]) / 8;
    /* the cycle has converged (successive periods agree to < 1e-3): the last
     * period equals the mean of the last 8 to 1e-4 */
    CHECK_REL(c.period, mean, 1e-4);
    CHECK_NEAR(c.t_end, ts[n - 1], 0);
  }
  CHECK_NEAR(c.freq, 1 / c.period, 1e-12);
  CHECK(c.period > 0.1 && c.period < 0.25, "period %g s", c.period);
  CHECK(c.dperiod <= o.tol_period && c.damp <= o.tol_amp, "convergence measures");

  /* stick fractions against the modes stored on the grid: within 2 dt / T */
  for (int w = 0; w < 2; w++) {
    size_t in = 0, stuck = 0;
    for (size_t k = 0; k < run->n; k++) {
      if (run->t[k] < c.t_start || run->t[k] >= c.t_end) continue;
      in++;
      stuck += run->mode[2 * k + w] == SS_STUCK;
    }
    double frac = (double)stuck / (double)in;
    CHECK(c.stick_frac[w] > 0 && c.stick_frac[w] < 1, "wheel %d stick fraction %g", w,
          c.stick_frac[w]);
    CHECK_NEAR(c.stick_frac[w], frac, 2 * p.dt / c.period);
  }

  /* series ranges: the whole registry, consistent with Mshaft and w1 */
  CHECK(c.nseries == ss_series_count() && c.series, "series");
  for (size_t i = 0; i < c.nseries; i++) {
    const ss_series_range *s = &c.series[i];
    CHECK(s->min <= s->mean + 1e-9 * fabs(s->mean) && s->mean <= s->max + 1e-9 * fabs(s->mean),
          "%s: min %g mean %g max %g", s->si->name, s->min, s->mean, s->max);
    if (strcmp(s->si->name, "w1") == 0) {
      CHECK_NEAR(s->max - s->min, c.amp_w1, 1e-12);
      CHECK_NEAR(s->min, p.v / p.r, 0.05); /* it sticks, dips just below v/r */
      CHECK(s->max > 3.8 && s->max < 4.6, "w1 peak %g (paper ~4.4)", s->max);
    }
  }
  CHECK(c.Mshaft_range > 0 && c.Mshaft_peak >= fabs(c.Mshaft_min) &&
            c.Mshaft_peak >= fabs(c.Mshaft_max),
        "Mshaft");
  CHECK_NEAR(c.Mshaft_range, c.Mshaft_max - c.Mshaft_min, 0);

  /* the w1 section gives the same period (linear interpolation on dt) */
  ss_cycle c2;
  o.section = SS_SECTION_W1;
  rc = ss_cycle_analyse(run, &o, &c2, &err);
  CHECK(rc == SS_OK && c2.found && c2.converged, "w1 section: %s", err.msg);
  CHECK_REL(c2.period, c.period, 1e-4);
  CHECK(c2.level > 3.2 && c2.level < 4.4, "level %g", c2.level);
  ss_cycle_free(&c2);

  /* rainflow of Mshaft over the last cycle: damage per second */
  ss_sn_curve sn;
  ss_sn_curve_default(&sn);
  ss_damage d;
  ss_rainflow rf;
  rc = ss_run_fatigue(run, ss_series_find("Mshaft"), c.t_start, c.t_end, 0, 1, &sn, &rf, &d, &err);
  CHECK(rc == SS_OK, "fatigue: %s", err.msg);
  /* one period, rotated to its maximum: the halves pair up into whole cycles
   * and the largest range is the cycle's Mshaft range (grid resolution) */
  double tot = 0;
  for (size_t i = 0; i < rf.n; i++) tot += rf.c[i].count;
  CHECK_NEAR(tot, floor(tot + 0.25), 1e-12);
  double maxr = 0;
  for (size_t i = 0; i < rf.n; i++) maxr = fmax(maxr, rf.c[i].range);
  CHECK_REL(maxr, c.Mshaft_range, 1e-12);
  CHECK_NEAR(d.duration, c.period, 2 * p.dt);
  CHECK(d.per_second > 0 && isfinite(d.life_h), "damage rate %g", d.per_second);
  ss_rainflow_free(&rf);
  ss_cycle_free(&c);

  /* too short: no cycle */
  o.section = SS_SECTION_AUTO;
  o.t_settle = 2.9;
  rc = ss_cycle_analyse(run, &o, &c, &err);
  CHECK(rc == SS_ENOTFOUND && !c.found, "no cycle in 0.1 s: rc %d", rc);
  ss_cycle_free(&c);
  ss_run_free(run);

  /* a stable equilibrium (M0 = 14000): a steady state, no cycle */
  {
    ss_params q = p;
    q.M0 = 14000;
    ss_run *sr = NULL;
    CHECK(ss_simulate(&q, 3, NULL, &sr, &err) == SS_OK, "%s", err.msg);
    ss_cycle_opts_default(&o);
    o.t_settle = 2;
    rc = ss_cycle_analyse(sr, &o, &c, &err);
    CHECK(rc == SS_ENOTFOUND && !c.found && strstr(err.msg, "steady") != NULL,
          "steady state: rc %d %s", rc, err.msg);
    ss_cycle_free(&c);
    ss_run_free(sr);
  }

  /* A decaying transient is not a cycle: on the exact limiting motor line the
   * steady state is (just) stable; the oscillation crosses the section a few
   * times in the first 0.25 s and never again. */
  {
    ss_params q;
    ss_params_default(&q);
    ss_characteristic ch;
    ss_error ce;
    CHECK(ss_characteristic_compute(&q, SS_CHAR_EXACT, NULL, &ch, &ce) == SS_OK, "%s", ce.msg);
    CHECK(ss_params_set_motor_line(&q, &ch, &ce) == SS_OK, "%s", ce.msg);
    ss_run *dr = NULL;
    CHECK(ss_simulate(&q, 2, NULL, &dr, &ce) == SS_OK, "%s", ce.msg);
    ss_cycle dc;
    int drc = ss_cycle_analyse(dr, NULL, &dc, &ce);
    CHECK(drc == SS_ENOTFOUND && !dc.found, "decaying transient taken for a cycle (rc %d)", drc);
    CHECK(strstr(ce.msg, "the oscillation died out") != NULL, "message: %s", ce.msg);
    ss_cycle_free(&dc);
    ss_run_free(dr);
  }
  /* A coarse output grid (dt = 0.01 s, 17 points a cycle) reads the w1
   * range of each cycle off different samples; that must not make one
   * cycle look like two: the period stays the stick-event spacing. */
  {
    ss_params q;
    ss_params_default(&q);
    q.dt = 0.01;
    ss_run *cr = NULL;
    ss_error ce;
    CHECK(ss_simulate(&q, 10, NULL, &cr, &ce) == SS_OK, "%s", ce.msg);
    ss_cycle cc;
    CHECK(ss_cycle_analyse(cr, NULL, &cc, &ce) == SS_OK, "%s", ce.msg);
    CHECK(cc.multiplicity == 1 && fabs(cc.period - 0.165823) < 1e-5 && cc.converged,
          "coarse grid: period %.6f s, %d crossings per cycle", cc.period, cc.multiplicity);
    ss_cycle_free(&cc);
    ss_run_free(cr);
  }
  return check_result("analysis cycle");
}
