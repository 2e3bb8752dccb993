/* Coexisting attractors of the paper's drive (Km = -10000 Nms/rad): the
 * steady state loses stability at the Hopf point M0 = 15138.6 Nm (subcritical),
 * the 40 Hz stick-slip cycle is stable from its Neimark-Sacker point near
 * 14919 Nm upwards.  A sweep that follows the attractor up from rolling stays
 * on rolling past 14919 up to the Hopf point; one that follows it down from
 * the 40 Hz cycle stays on the cycle below the Hopf point down to 14919; a
 * basin at M0 = 15000 holds both, at 14500 only rolling.  The values are
 * those of shooting (test_orbit.c: 0.025602 s at 15000). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip/attractor.h"

static ss_params paper(double M0) {
  ss_params p;
  ss_params_default(&p);
  p.M0 = M0;
  p.Km = -10000;
  return p;
}

static const ss_follow_point *at(const ss_follow_result *r, int dir, double x) {
  for (size_t i = 0; i < r->n; i++)
    if (r->pt[i].dir == dir && fabs(r->pt[i].x - x) < 1e-6) return &r->pt[i];
  return NULL;
}

/* Up and down across the hysteresis band, 100 Nm apart. */
static void test_follow(void) {
  ss_follow_spec f;
  ss_follow_spec_default(&f);
  f.base = paper(15300);
  f.param = ss_param_find("M0");
  f.from = 14850, f.to = 15650, f.n = 9;
  f.dirs = SS_FOLLOW_BOTH;
  f.att.t_transient = 3;
  ss_follow_result r;
  ss_error e = {0, ""};
  int rc = ss_follow_run(&f, &r, &e);
  CHECK(rc == SS_OK && r.n == 18 && r.done == 18, "follow: %s (%zu of %zu)", e.msg, r.done, r.n);
  if (rc) return;
  /* rows: up in increasing M0, then down in decreasing M0 */
  CHECK(r.pt[0].dir == SS_FOLLOW_UP && r.pt[0].x == 14850 && r.pt[8].x == 15650, "up rows");
  CHECK(r.pt[9].dir == SS_FOLLOW_DOWN && r.pt[9].x == 15650 && r.pt[17].x == 14850, "down rows");
  for (size_t i = 0; i < r.n; i++) {
    const ss_follow_point *q = &r.pt[i];
    printf("%-4s M0 %.0f: kind %d period %.7g w1 %.4f..%.4f mu %.4f\n",
           q->dir == SS_FOLLOW_UP ? "up" : "down", q->x, q->a.kind, q->a.period, q->a.w1_min,
           q->a.w1_max, q->a.mu_max);
  }
  /* up: rolling (the steady state's slip) up to 15050, below the Hopf point,
   * and including 14950, where the 40 Hz cycle is stable as well */
  const double steady_x[] = {14850, 14950, 15050};
  for (int k = 0; k < 3; k++) {
    const ss_follow_point *q = at(&r, SS_FOLLOW_UP, steady_x[k]);
    CHECK(q && q->a.kind == SS_ATT_STEADY, "up at %g: steady (kind %d)", steady_x[k],
          q ? q->a.kind : -1);
    if (!q) continue;
    ss_params p = paper(steady_x[k]);
    ss_equilibria eqs;
    CHECK(ss_equilibria_find(&p, NULL, &eqs, &e) == SS_OK && eqs.n == 1, "one steady state");
    CHECK_REL(q->a.slip, eqs.eq[0].s, 1e-12);
  }
  /* past the Hopf point (15150) the up sweep leaves rolling: stick-slip with
   * wheel speeds far above v/r = 3.2 rad/s */
  const ss_follow_point *u = at(&r, SS_FOLLOW_UP, 15150);
  CHECK(u && u->a.kind != SS_ATT_STEADY && u->a.w1_max > 4.0, "up at 15150: not steady (%d), peak %g",
        u ? u->a.kind : -1, u ? u->a.w1_max : NAN);
  /* down: on the 40 Hz cycle from 15650 to 14950, below the Hopf point, with
   * its period growing as M0 falls; off it (rolling) at 14850, below the
   * Neimark-Sacker point */
  double prev = 0;
  for (double x = 15650; x >= 14949; x -= 100) {
    const ss_follow_point *q = at(&r, SS_FOLLOW_DOWN, x);
    CHECK(q && q->a.kind == SS_ATT_CYCLE, "down at %g: cycle (kind %d)", x, q ? q->a.kind : -1);
    if (!q || q->a.kind != SS_ATT_CYCLE) continue;
    CHECK(q->a.period > 0.0250 && q->a.period < 0.0258 && q->a.period > prev,
          "down at %g: 40 Hz period %g (previous %g)", x, q->a.period, prev);
    CHECK(q->a.nstick[0] == 1 && q->a.nstick[1] == 1, "both wheels stick once a period");
    CHECK(q->a.mu_max < 1, "stable: |mu| %g", q->a.mu_max);
    prev = q->a.period;
  }
  const ss_follow_point *d = at(&r, SS_FOLLOW_DOWN, 15050);
  if (d && d->a.kind == SS_ATT_CYCLE) {
    CHECK_REL(d->a.period, 0.0255633, 2e-5);
    CHECK_NEAR(d->a.w1_max, 3.8120, 2e-3);
    CHECK_NEAR(d->a.w1_min, 3.2000, 1e-3);
  }
  d = at(&r, SS_FOLLOW_DOWN, 14850);
  CHECK(d && d->a.kind == SS_ATT_STEADY, "down at 14850: rolling (kind %d)", d ? d->a.kind : -1);
  /* the same M0, two attractors: 14950 and 15050 */
  for (double x = 14950; x <= 15051; x += 100) {
    const ss_follow_point *a = at(&r, SS_FOLLOW_UP, x), *b = at(&r, SS_FOLLOW_DOWN, x);
    CHECK(a && b && !ss_attractor_same(&a->a, &b->a, NULL), "at %g up and down differ", x);
  }
  /* one direction on one thread gives the same numbers */
  const ss_follow_point *d15550 = NULL;
  ss_follow_result r2;
  f.dirs = SS_FOLLOW_DOWN;
  f.from = 15550, f.n = 2;
  f.threads = 1;
  rc = ss_follow_run(&f, &r2, &e);
  CHECK(rc == SS_OK && r2.n == 2, "down only: %s", e.msg);
  d15550 = at(&r, SS_FOLLOW_DOWN, 15550);
  if (rc == SS_OK && d15550) {
    CHECK(r2.pt[0].x == 15650 && r2.pt[1].x == 15550, "down only rows %g, %g", r2.pt[0].x, r2.pt[1].x);
    CHECK(r2.pt[1].a.kind == SS_ATT_CYCLE && r2.pt[1].a.period == d15550->a.period,
          "down only: the same cycle %.9g, %.9g", r2.pt[1].a.period, d15550->a.period);
  }
  ss_follow_result_free(&r2);
  ss_follow_result_free(&r);
  /* bad input */
  f.from = 15000, f.to = 14000;
  CHECK(ss_follow_run(&f, &r, &e) == SS_EINVAL && strstr(e.msg, "FROM < TO"), "%s", e.msg);
  f.from = 14000, f.to = 15000, f.n = 1;
  CHECK(ss_follow_run(&f, &r, &e) == SS_EINVAL && strstr(e.msg, "1 points"), "%s", e.msg);
}

/* The 40 Hz cycle's section state at M0 = 15650 (from eq 19). */
static int cycle_state(double y[SS_NY]) {
  ss_params p = paper(15650);
  ss_orbit o;
  ss_error e = {0, ""};
  int ok = ss_orbit_find(&p, NULL, NULL, NULL, &o, &e) == SS_OK && o.verdict == SS_ORBIT_CYCLE &&
           o.period < 0.026;
  CHECK(ok, "the 40 Hz cycle at 15650: %s (period %g)", e.msg, o.period);
  memcpy(y, o.x0.y, sizeof(double) * SS_NY);
  ss_orbit_free(&o);
  return ok;
}

static void test_basin(void) {
  double y[SS_NY];
  if (!cycle_state(y)) return;
  ss_basin_spec b;
  ss_basin_spec_default(&b);
  b.base = paper(15000);
  b.base_state = SS_BASE_GIVEN;
  memcpy(b.given, y, sizeof y);
  b.c1 = SS_BC_TWIST, b.from1 = -0.003, b.to1 = 0.005, b.n1 = 5; /* -0.003 .. 0.005 by 0.002 */
  b.c2 = SS_BC_W1, b.from2 = 2.6, b.to2 = 3.8, b.n2 = 3;         /* 2.6, 3.2, 3.8 */
  b.threads = 2;
  ss_basin_result r;
  ss_error e = {0, ""};
  int rc = ss_basin_run(&b, &r, &e);
  CHECK(rc == SS_OK && r.count == 15 && r.done == 15, "basin: %s", e.msg);
  if (rc) return;
  for (int j = 2; j >= 0; j--) {
    for (int i = 0; i < 5; i++) printf("%d", r.cat[j * 5 + i]);
    printf("   w1 = %g\n", ss_basin_value(&b, 2, j));
  }
  for (int k = 0; k < r.ncat; k++) printf("category %d: %s, %zu points\n", k, r.cats[k].label, r.cats[k].count);
  CHECK(r.ncat == 2, "two attractors: %d", r.ncat);
  if (r.ncat == 2) {
    /* ids: the steady state first, then the cycle */
    CHECK(r.cats[0].a.kind == SS_ATT_STEADY && r.cats[1].a.kind == SS_ATT_CYCLE, "order");
    ss_params p = paper(15000);
    ss_equilibria eqs;
    CHECK(ss_equilibria_find(&p, NULL, &eqs, &e) == SS_OK && eqs.n == 1, "one steady state");
    CHECK_REL(r.cats[0].a.slip, eqs.eq[0].s, 1e-12);
    CHECK_REL(r.cats[1].a.period, 0.025602, 1e-4);
    CHECK(r.cats[1].a.mu_max > 0.95 && r.cats[1].a.mu_max < 1, "stable, |mu| %g", r.cats[1].a.mu_max);
    CHECK(r.cats[0].count + r.cats[1].count == 15, "every point counted");
    CHECK(strstr(r.cats[1].label, "cycle 0.0256") != NULL, "label '%s'", r.cats[1].label);
  }
  /* the start states near the cycle's own state (twist -0.00065 rad, w1 3.2)
   * reach the cycle; those far from it in the axle's twist (the edges
   * -0.003 and 0.005 rad) settle to rolling */
  CHECK(r.cat[1 * 5 + 1] == 1, "twist -0.001, w1 3.2: the cycle (%d)", r.cat[6]);
  for (int j = 0; j < 3; j++) {
    CHECK(r.cat[j * 5 + 0] == 0, "twist -0.003, row %d: rolling (%d)", j, r.cat[j * 5]);
    CHECK(r.cat[j * 5 + 4] == 0, "twist 0.005, row %d: rolling (%d)", j, r.cat[j * 5 + 4]);
  }
  /* the same on one thread, and two shards put together */
  ss_basin_result r1;
  b.threads = 1;
  CHECK(ss_basin_run(&b, &r1, &e) == SS_OK, "%s", e.msg);
  CHECK(r1.count == 15 && memcmp(r1.cat, r.cat, sizeof(int) * 15) == 0, "thread count changes nothing");
  ss_basin_result_free(&r1);
  b.shard_k = 1, b.shard_n = 2;
  CHECK(ss_basin_run(&b, &r1, &e) == SS_OK, "%s", e.msg);
  CHECK(r1.first == 7 && r1.count == 8, "shard 2/2: %zu + %zu", r1.first, r1.count);
  for (size_t i = 0; i < r1.count && i < 8; i++)
    CHECK(ss_attractor_same(&r1.pt[i], &r.pt[7 + i], NULL), "shard point %zu", i);
  ss_basin_result_free(&r1);
  ss_basin_result_free(&r);
  /* only rolling is stable at M0 = 14500 (below the Neimark-Sacker point):
   * the same grid gives one category */
  b.base = paper(14500);
  b.shard_k = 0, b.shard_n = 1;
  b.threads = 2;
  CHECK(ss_basin_run(&b, &r, &e) == SS_OK, "%s", e.msg);
  CHECK(r.ncat == 1 && r.cats[0].a.kind == SS_ATT_STEADY && r.cats[0].count == 15,
        "M0 14500: one category, rolling (%d: %s)", r.ncat, r.ncat ? r.cats[0].label : "");
  ss_basin_result_free(&r);
  /* around the steady state */
  b.base = paper(15000);
  b.base_state = SS_BASE_STEADY;
  b.c1 = SS_BC_W1, b.from1 = 3.1, b.to1 = 3.3, b.n1 = 2;
  b.c2 = SS_BC_W2, b.from2 = 3.1, b.to2 = 3.3, b.n2 = 2;
  CHECK(ss_basin_run(&b, &r, &e) == SS_OK, "%s", e.msg);
  CHECK(r.ncat == 1 && r.cats[0].a.kind == SS_ATT_STEADY, "near the steady state: rolling");
  CHECK_NEAR(r.x0[SS_Z1] * b.base.r, r.cats[0].a.slip, 1e-12);
  ss_basin_result_free(&r);
  /* bad input */
  b.c2 = SS_BC_W1;
  CHECK(ss_basin_run(&b, &r, &e) == SS_EINVAL && strstr(e.msg, "w1 given twice"), "%s", e.msg);
  b.c2 = SS_BC_W2, b.shard_k = 2, b.shard_n = 2;
  CHECK(ss_basin_run(&b, &r, &e) == SS_EINVAL && strstr(e.msg, "shard"), "%s", e.msg);
  b.shard_k = 0, b.shard_n = 1, b.from1 = 2e4;
  CHECK(ss_basin_run(&b, &r, &e) == SS_EINVAL, "%s", e.msg);
  b.from1 = 3.1;
  b.base = paper(16000); /* the steady state is unstable here */
  CHECK(ss_basin_run(&b, &r, &e) == SS_ENOTFOUND && strstr(e.msg, "no stable"), "%s", e.msg);
}

/* Just above the Hopf point (M0 = 15200): from eq 19 the irregular attractor
 * that peaks near 4.35 rad/s and dips below v/r = 3.2 rad/s, with a positive
 * Lyapunov exponent or an unstable cycle inside; from the 40 Hz cycle's state
 * the 40 Hz cycle, stable beside it. */
static void test_band(void) {
  ss_params p = paper(15200);
  ss_attractor a;
  ss_error e = {0, ""};
  CHECK(ss_attractor_find(&p, NULL, NULL, NULL, &a, &e) == SS_OK, "%s", e.msg);
  printf("M0 15200 from eq 19: kind %d, w1 %.4f..%.4f, Lyapunov %g, unstable cycle %g s\n", a.kind,
         a.w1_min, a.w1_max, a.lyapunov, a.unstable_period);
  CHECK(a.kind == SS_ATT_IRREGULAR, "irregular (kind %d)", a.kind);
  CHECK(a.w1_max > 4.30 && a.w1_max < 4.40 && a.w1_min < 3.2 && a.w1_min > 3.15,
        "w1 %g..%g: peaks near 4.35, dips below 3.2", a.w1_min, a.w1_max);
  CHECK(a.lyapunov > 0 || (a.unstable_period > 0.3 && a.unstable_mu > 1),
        "chaotic (%g 1/s) or near an unstable cycle (%g s, |mu| %g)", a.lyapunov,
        a.unstable_period, a.unstable_mu);
  double y[SS_NY];
  if (!cycle_state(y)) return;
  ss_sim_state st;
  ss_sim_state_from_y(&p, 0, y, &st);
  CHECK(ss_attractor_find(&p, &st, NULL, NULL, &a, &e) == SS_OK, "%s", e.msg);
  CHECK(a.kind == SS_ATT_CYCLE, "from the 40 Hz cycle's state: a cycle (kind %d)", a.kind);
  if (a.kind == SS_ATT_CYCLE) {
    CHECK_REL(a.period, 0.0254521, 2e-5);
    CHECK(a.mu_max > 0.95 && a.mu_max < 0.97, "|mu| %g", a.mu_max);
    CHECK_NEAR(a.w1_max, 3.8267, 2e-3);
  }
}

static void test_coords(void) {
  for (int c = 0; c < SS_BC_COUNT; c++) {
    CHECK(ss_basin_coord_find(ss_basin_coord_name(c)) == c, "name %d", c);
    CHECK(ss_basin_coord_unit(c) && ss_basin_coord_label(c), "unit, label %d", c);
  }
  CHECK(ss_basin_coord_find("w3") == -1 && ss_basin_coord_name(SS_BC_COUNT) == NULL, "unknown");
  /* start states: both twists set whatever their order, rates relative to
   * rolling, the other coordinates from the base */
  ss_basin_spec b;
  ss_basin_spec_default(&b);
  b.base = paper(15000);
  const double u = b.base.u, w = b.base.v / b.base.r;
  double x0[SS_NY] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0, 0, 0};
  for (int swap = 0; swap < 2; swap++) {
    b.c1 = swap ? SS_BC_RTWIST : SS_BC_TWIST, b.from1 = 0, b.to1 = swap ? 0.01 : 0.002, b.n1 = 2;
    b.c2 = swap ? SS_BC_TWIST : SS_BC_RTWIST, b.from2 = 0, b.to2 = swap ? 0.002 : 0.01, b.n2 = 3;
    ss_sim_state st;
    ss_basin_start(&b, x0, 1, 2, &st);
    CHECK_NEAR(st.y[SS_TH2] - st.y[SS_TH1], 0.002, 1e-15);
    CHECK_NEAR(st.y[SS_THR] - u * st.y[SS_TH2], 0.01, 1e-15);
    CHECK(st.y[SS_Z1] == 0.4 && st.y[SS_Z2] == 0.5 && st.y[SS_ZR] == 0.6, "rates kept");
  }
  b.c1 = SS_BC_W1, b.from1 = 2, b.to1 = 4, b.n1 = 3;
  b.c2 = SS_BC_WR, b.from2 = 10, b.to2 = 12, b.n2 = 2;
  ss_sim_state st;
  ss_basin_start(&b, x0, 2, 0, &st);
  CHECK_NEAR(st.y[SS_Z1], 4 - w, 1e-15);
  CHECK_NEAR(st.y[SS_ZR], 10 - u * w, 1e-14);
  CHECK(st.y[SS_Z2] == 0.5 && st.y[SS_TH2] == 0.2, "the others kept");
  CHECK(st.mode[0] == SS_FORWARD, "wheel 1 sliding forward: mode %d", st.mode[0]);
  /* the axle's twist alone keeps the motor shaft's */
  b.c1 = SS_BC_TWIST, b.from1 = -0.001, b.to1 = 0.001, b.n1 = 2;
  ss_basin_start(&b, x0, 1, 0, &st);
  CHECK_NEAR(st.y[SS_TH2] - st.y[SS_TH1], 0.001, 1e-15);
  CHECK_NEAR(st.y[SS_THR] - u * st.y[SS_TH2], 0.3 - u * 0.2, 1e-14);
}

int main(void) {
  test_coords();
  test_basin();
  test_band();
  test_follow();
  return check_result("analysis_attractor");
}
