/* Periodic orbits by shooting: the monodromy matrix from saltation matrices
 * against finite differences, the known periods, analytic facts of the
 * multipliers, the multiplier against a transient's approach, extremes and
 * fatigue independent of the output step, and the verdicts that must be "no"
 * (a decaying transient, an irregular attractor) as well as those that must
 * be "yes", and an unstable cycle that a transient leaves. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_complex_math.h>
#include <gsl/gsl_eigen.h>

#include "check.h"
#include "stickslip/analysis.h"

#define NR SS_ORBIT_NRED

static ss_params paper(double M0) {
  ss_params p;
  ss_params_default(&p);
  p.M0 = M0;
  return p;
}

/* Reduced coordinates (th2-th1, thr-u th2, z1, z2, zr), written out here
 * independently of the library's. */
static void reduce(const ss_params *p, const double *y, double *x) {
  x[0] = y[SS_TH2] - y[SS_TH1];
  x[1] = y[SS_THR] - p->u * y[SS_TH2];
  x[2] = y[SS_Z1];
  x[3] = y[SS_Z2];
  x[4] = y[SS_ZR];
}

static void lift(const double *x, double *y) {
  memset(y, 0, sizeof(double) * SS_NY);
  y[SS_TH1] = -x[0];
  y[SS_THR] = x[1];
  y[SS_Z1] = x[2];
  y[SS_Z2] = x[3];
  y[SS_ZR] = x[4];
}

/* One return to the section from s (plain integration); the event kinds and
 * wheels of the return in seq (n of them). */
static int section_return(const ss_params *p, const ss_sim_state *s, const ss_section *sec,
                          double *x1, int *seq, size_t *nseq) {
  ss_integrator *it = NULL;
  ss_error e;
  if (ss_integrator_new(p, s, 0, &it, &e)) return 1;
  int why;
  int rc = ss_integrator_advance(it, s->t + 5, sec, NULL, &why, &e);
  if (!rc && why == SS_ADV_SECTION) {
    reduce(p, ss_integrator_state(it)->y, x1);
    size_t n;
    const ss_event *ev = ss_integrator_events(it, &n);
    *nseq = n < 64 ? n : 64;
    for (size_t i = 0; i < *nseq; i++) seq[i] = ev[i].kind * 10 + ev[i].wheel;
  } else {
    rc = 1;
  }
  ss_integrator_free(it);
  return rc;
}

/* The reduced section-map derivative of the orbit (free coordinates). */
static void reduced_poincare(const ss_params *p, const ss_orbit *o, double DP[NR][NR]) {
  double R[NR][SS_NX] = {{-1, 1, 0, 0, 0, 0}, {0, -p->u, 1, 0, 0, 0}, {0, 0, 0, 1, 0, 0},
                         {0, 0, 0, 0, 1, 0}, {0, 0, 0, 0, 0, 1}};
  double L[SS_NX][NR] = {{-1, 0, 0, 0, 0}, {0, 0, 0, 0, 0}, {0, 1, 0, 0, 0},
                         {0, 0, 1, 0, 0}, {0, 0, 0, 1, 0}, {0, 0, 0, 0, 1}};
  for (int i = 0; i < NR; i++)
    for (int j = 0; j < NR; j++) {
      double a = 0;
      for (int k = 0; k < SS_NX; k++)
        for (int l = 0; l < SS_NX; l++) a += R[i][k] * o->poincare[k * SS_NX + l] * L[l][j];
      DP[i][j] = a;
    }
}

/* The monodromy from the variational equations and saltation matrices
 * against central differences of the section map, at rtol 1e-12. */
static void test_fd_monodromy_c(double M0, double c1, double cr, int locked_want) {
  ss_params p = paper(M0);
  p.c1 = c1, p.cr = cr; /* the dampers (not in the paper): in J, the stuck torque and h */
  p.rtol = 1e-12;
  p.atol = 1e-14;
  ss_orbit_opts oo;
  ss_orbit_opts_default(&oo);
  oo.tol = 1e-8;
  ss_orbit o;
  ss_error e = {0};
  int rc = ss_orbit_find(&p, NULL, &oo, NULL, &o, &e);
  CHECK(rc == SS_OK && o.verdict == SS_ORBIT_CYCLE && o.converged, "M0 %g: %s", M0, e.msg);
  if (rc || !o.converged) {
    ss_orbit_free(&o);
    return;
  }
  double DP[NR][NR], x0[NR];
  reduced_poincare(&p, &o, DP);
  reduce(&p, o.x0.y, x0);
  int seq0[64];
  size_t n0 = 0;
  double xr[NR];
  CHECK(section_return(&p, &o.x0, &o.section, xr, seq0, &n0) == 0, "M0 %g: no return", M0);
  int fr[NR], nf = 0;
  for (int i = 0; i < NR; i++) {
    if ((i == 2 || i == 3) && (i - 2 == o.section.wheel || o.x0.mode[i - 2] == SS_STUCK)) continue;
    fr[nf++] = i;
  }
  double diff = 0, big = 0;
  int same_seq = 1;
  for (int b = 0; b < nf; b++) {
    int j = fr[b];
    double h = j < 2 ? 1e-6 : 1e-4, xp[NR], xm[NR], yp[NR], ym[NR];
    memcpy(xp, x0, sizeof xp);
    memcpy(xm, x0, sizeof xm);
    xp[j] += h;
    xm[j] -= h;
    ss_sim_state sp = o.x0, sm = o.x0;
    lift(xp, sp.y);
    lift(xm, sm.y);
    int sq[64];
    size_t nq = 0;
    CHECK(section_return(&p, &sp, &o.section, yp, sq, &nq) == 0, "perturbed return");
    same_seq &= nq == n0 && memcmp(sq, seq0, nq * sizeof *sq) == 0;
    CHECK(section_return(&p, &sm, &o.section, ym, sq, &nq) == 0, "perturbed return");
    same_seq &= nq == n0 && memcmp(sq, seq0, nq * sizeof *sq) == 0;
    for (int a = 0; a < nf; a++) {
      int i = fr[a];
      double fd = (yp[i] - ym[i]) / (2 * h);
      diff = fmax(diff, fabs(fd - DP[i][j]));
      big = fmax(big, fabs(fd));
    }
  }
  printf("M0 %g: |DP - DP_fd| / |DP| = %.3g over %d free coordinates, %zu events a period\n", M0,
         diff / big, nf, n0);
  CHECK(same_seq, "M0 %g: a perturbed return took another event sequence", M0);
  CHECK(diff <= 1e-5 * big, "M0 %g: monodromy against finite differences: %.3g relative", M0,
        diff / big);
  /* analytic facts: the rigid-body and flow multipliers are 1, a stuck
   * phase gives exact zeros */
  CHECK_NEAR(o.rigid, 1, 1e-9);
  int flow = 0, locked = 0;
  for (int i = 0; i < o.nmult; i++) {
    if (o.mult_kind[i] == SS_MULT_FLOW) {
      flow++;
      CHECK(fabs(o.mult_re[i] - 1) < 1e-5 && o.mult_im[i] == 0, "flow multiplier %.9g%+.3gi",
            o.mult_re[i], o.mult_im[i]);
    }
    if (o.mult_kind[i] == SS_MULT_LOCKED) {
      locked++;
      CHECK(o.mult_abs[i] < 1e-9, "locked multiplier %.3g", o.mult_abs[i]);
    }
  }
  CHECK(flow == 1, "M0 %g: %d flow multipliers", M0, flow);
  CHECK(locked == locked_want, "M0 %g: %d locked multipliers, want %d", M0, locked, locked_want);
  ss_orbit_free(&o);
}

static void test_fd_monodromy(double M0, int locked_want) {
  test_fd_monodromy_c(M0, 0, 0, locked_want);
}

/* The cycles the issue names, with independently computed periods. */
static void test_periods(void) {
  struct {
    double M0, period, w1_max;
  } c[] = {{15300, 0.1658229, 4.1191334}, {17000, 0.0244571, NAN}, {20000, 0.0234633, NAN}};
  for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
    ss_params p = paper(c[i].M0);
    ss_orbit o;
    ss_error e = {0};
    int rc = ss_orbit_find(&p, NULL, NULL, NULL, &o, &e);
    CHECK(rc == SS_OK && o.verdict == SS_ORBIT_CYCLE && o.converged, "M0 %g: %s", c[i].M0, e.msg);
    CHECK(o.residual <= o.tol, "residual %.3g above tolerance %g", o.residual, o.tol);
    CHECK(o.iterations >= 1 && o.iterations <= 8, "M0 %g: %d iterations", c[i].M0, o.iterations);
    CHECK_REL(o.period, c[i].period, 2e-6);
    CHECK(o.stability == SS_STAB_STABLE && o.mu_max < 1, "M0 %g: mu_max %g", c[i].M0, o.mu_max);
    const ss_orbit_series *w1 = ss_orbit_series_find(&o, "w1");
    CHECK(w1 != NULL, "w1 on the orbit");
    if (w1 && !isnan(c[i].w1_max)) {
      CHECK_NEAR(w1->max, c[i].w1_max, 3e-6);
      CHECK_NEAR(w1->min, p.v / p.r, 1e-12); /* stuck: exactly rolling */
    }
    if (c[i].M0 == 15300) {
      CHECK(o.section.kind == SS_SEC_STICK && o.section.wheel == 0, "section of the paper case");
      CHECK(o.nstick[0] == 1 && o.nstick[1] == 2, "stick entries a period %d, %d", o.nstick[0],
            o.nstick[1]);
      CHECK(o.stick_frac[0] > 0.15 && o.stick_frac[0] < 0.17, "stick fraction %g",
            o.stick_frac[0]);
    }
    printf("M0 %g: period %.9g s in %d iterations, mu_max %.6f\n", c[i].M0, o.period,
           o.iterations, o.mu_max);
    ss_orbit_free(&o);
  }
}

/* The largest free multiplier predicts how a transient approaches the
 * cycle: successive deviations of w1's peak from its limit shrink by it. */
static void test_approach(void) {
  ss_params p = paper(15300);
  ss_orbit o;
  ss_error e = {0};
  CHECK(ss_orbit_find(&p, NULL, NULL, NULL, &o, &e) == SS_OK && o.converged, "%s", e.msg);
  const ss_orbit_series *w1 = ss_orbit_series_find(&o, "w1");
  double lim = w1 ? w1->max : NAN, mu = o.mu_max;
  p.dt = 1e-5;
  p.maxpoints = 1e7;
  ss_run *r = NULL;
  CHECK(ss_simulate(&p, 2.0, NULL, &r, &e) == SS_OK, "%s", e.msg);
  double pk[32];
  int n = 0;
  double tprev = -1;
  size_t k = 0;
  for (size_t i = 0; r && i < r->nev && n < 32; i++) {
    if (r->ev[i].wheel != 0 || r->ev[i].kind != SS_EV_STICK) continue;
    double t = r->ev[i].t, m = -INFINITY;
    for (; k < r->n && r->t[k] < t; k++)
      if (tprev >= 0) m = fmax(m, ss_abs_rate(&p, 0, r->y + k * SS_NY));
    if (tprev >= 0) pk[n++] = m;
    tprev = t;
  }
  /* peaks 2..8: deviations from 5e-3 down to 1e-4, far above the grid's error */
  double acc = 0;
  int m = 0;
  for (int i = 2; i <= 8 && i < n; i++, m++) acc += (pk[i] - lim) / (pk[i - 1] - lim);
  double ratio = m ? acc / m : NAN;
  printf("approach: mean ratio of successive peak deviations %.4f, mu_max %.4f\n", ratio, mu);
  CHECK(m >= 6, "only %d peaks", m);
  CHECK(fabs(ratio - mu) <= 0.1 * mu, "ratio %.4f against mu %.4f", ratio, mu);
  ss_run_free(r);
  ss_orbit_free(&o);
}

/* Extremes and fatigue do not depend on dt, and agree with a fine grid. */
static void test_extremes(double M0) {
  double peak[3], life[3], dts[3] = {1e-4, 1e-3, 1e-2};
  ss_sn_curve sn;
  ss_sn_curve_default(&sn);
  ss_orbit o;
  ss_error e = {0};
  for (int i = 0; i < 3; i++) {
    ss_params p = paper(M0);
    p.dt = dts[i];
    CHECK(ss_orbit_find(&p, NULL, NULL, NULL, &o, &e) == SS_OK && o.converged, "%s", e.msg);
    const ss_orbit_series *ms = ss_orbit_series_find(&o, "Mshaft");
    peak[i] = ms ? fmax(fabs(ms->min), fabs(ms->max)) : NAN;
    ss_damage d;
    CHECK(ss_orbit_fatigue(&o, "Mshaft", &sn, NULL, &d, &e) == SS_OK, "%s", e.msg);
    life[i] = d.life_h;
    if (i < 2) ss_orbit_free(&o);
  }
  for (int i = 1; i < 3; i++) {
    CHECK_REL(peak[i], peak[0], 1e-6);
    CHECK_REL(life[i], life[0], 1e-3);
  }
  /* an independent reading: the grid of a transient started on the orbit,
   * at dt = 1e-6, over one period, at rtol 1e-10 (the Radau method of
   * transients; a reference for the orbit's own BDF steps) */
  ss_params p = paper(M0);
  p.dt = 1e-6;
  p.maxpoints = 2e6;
  p.rtol = 1e-10;
  ss_run *r = NULL;
  CHECK(ss_simulate_from(&p, &o.x0, o.period, NULL, &r, &e) == SS_OK, "%s", e.msg);
  const ss_series_info *si = ss_series_find("Mshaft");
  double lo = INFINITY, hi = -INFINITY;
  for (size_t k = 0; r && k < r->n; k++) {
    double v = ss_series_value(r, si, k);
    lo = fmin(lo, v), hi = fmax(hi, v);
  }
  const ss_orbit_series *ms = ss_orbit_series_find(&o, "Mshaft");
  /* to 2e-6 of the peak: the orbit's BDF at rtol 1e-8 is that far off at
   * M0 15300's minimum (-5708.872 against -5708.904 Nm at rtol 1e-11, BDF
   * and Radau alike; a BDF transient at rtol 1e-8 gives -5708.866, the
   * Radau one -5708.902) */
  double scale = fmax(fabs(hi), fabs(lo));
  CHECK_NEAR(ms->max, hi, 2e-6 * scale);
  CHECK_NEAR(ms->min, lo, 2e-6 * scale);
  ss_damage dg, dor;
  CHECK(ss_run_fatigue(r, si, r->t[0], r->t[r->n - 1], 0, 1, &sn, NULL, &dg, &e) == SS_OK, "%s",
        e.msg);
  CHECK(ss_orbit_fatigue(&o, "Mshaft", &sn, NULL, &dor, &e) == SS_OK, "%s", e.msg);
  CHECK_REL(dor.life_h, dg.life_h, 1e-3);
  printf("M0 %g: peak |Mshaft| %.9g Nm (dt-free), grid at 1e-6 s: [%.9g, %.9g]; life %.6g h "
         "(grid %.6g h)\n", M0, peak[0], lo, hi, dor.life_h, dg.life_h);
  ss_run_free(r);
  ss_orbit_free(&o);
}

/* Verdicts that must be "no". */
static void test_false_cycles(void) {
  ss_orbit o;
  ss_error e = {0};
  /* a = 0: the only steady state is stable; the oscillation decays */
  ss_params p = paper(15300);
  p.a = 0;
  CHECK(ss_orbit_find(&p, NULL, NULL, NULL, &o, &e) == SS_OK, "%s", e.msg);
  CHECK(o.verdict == SS_ORBIT_STEADY, "a = 0: verdict %d, want steady", o.verdict);
  ss_orbit_free(&o);
  /* M0 = 75000 from a state near a cycle that dies out over 40 s */
  p = paper(75000);
  p.w1_0 = 5.23, p.w2_0 = 5.176788, p.wr_0 = 18.89528, p.phi2_0 = 6.81e-4, p.phir_0 = 0.010860;
  CHECK(ss_orbit_find(&p, NULL, NULL, NULL, &o, &e) == SS_OK, "%s", e.msg);
  CHECK(o.verdict != SS_ORBIT_CYCLE, "M0 75000: verdict cycle");
  if (o.verdict == SS_ORBIT_STEADY) CHECK(o.decay < 1, "decay %g", o.decay);
  ss_orbit_free(&o);
  /* M0 = 15150: an irregular attractor.  Whether Newton from the
   * transient's stick entry lands on one of the unstable cycles within it
   * is chance (rtol 0.9e-8 .. 2e-8 under either integrator policy gives
   * both): either answer must say that the drive does not settle */
  p = paper(15150);
  CHECK(ss_orbit_find(&p, NULL, NULL, NULL, &o, &e) == SS_OK, "%s", e.msg);
  if (o.verdict == SS_ORBIT_CYCLE) {
    CHECK(o.converged && o.stability == SS_STAB_UNSTABLE && o.mu_max > 1.5,
          "M0 15150: a cycle within the irregular band must be unstable: mu_max %g", o.mu_max);
  } else {
    CHECK(o.verdict == SS_ORBIT_IRREGULAR, "M0 15150: verdict %d, want irregular", o.verdict);
    CHECK(o.spread > 1e-2, "spread of the returns %g", o.spread);
    CHECK(o.lyapunov > 0, "largest Lyapunov exponent %g", o.lyapunov);
  }
  ss_orbit_free(&o);
  /* M0 = 15100: stable rolling, the transient decays */
  p = paper(15100);
  CHECK(ss_orbit_find(&p, NULL, NULL, NULL, &o, &e) == SS_OK, "%s", e.msg);
  CHECK(o.verdict == SS_ORBIT_STEADY, "M0 15100: verdict %d, want steady", o.verdict);
  ss_orbit_free(&o);
}

static int unstable_cycle(const ss_orbit *o) {
  return o->verdict == SS_ORBIT_CYCLE && o->converged && o->stability == SS_STAB_UNSTABLE &&
         o->mu_max > 1.5;
}

/* Newton (periods 1 and 2) from the first 12 stick entries of wheel 1 of the
 * transient from the initial state, until one converges on an unstable
 * cycle (in *o; else *o is zeroed, verdict irregular). */
static void unstable_from_entries(const ss_params *p, ss_orbit *o, int *tries) {
  ss_error e;
  ss_section sec = {.kind = SS_SEC_STICK, .wheel = 0};
  ss_sim_state s;
  ss_sim_state_initial(p, &s);
  for (int n = 0; n < 12; n++) {
    ss_integrator *it = NULL;
    if (ss_integrator_new(p, &s, 0, &it, &e)) break;
    int why, rc = ss_integrator_advance(it, s.t + 5, &sec, NULL, &why, &e);
    s = *ss_integrator_state(it);
    ss_integrator_free(it);
    if (rc || why != SS_ADV_SECTION) break;
    for (int k = 1; k <= 2; k++) {
      ++*tries;
      int rc2 = ss_orbit_shoot(p, &s, &sec, k, NULL, NULL, o, &e);
      if (rc2 == SS_OK && unstable_cycle(o)) return;
      ss_orbit_free(o);
    }
  }
  memset(o, 0, sizeof *o);
  o->verdict = SS_ORBIT_IRREGULAR;
}

/* The state after k returns of s to the section sec; nonzero when it does
 * not return. */
static int k_returns(const ss_params *p, ss_sim_state *s, const ss_section *sec, int k) {
  for (int j = 0; j < k; j++) {
    ss_integrator *it = NULL;
    ss_error e;
    if (ss_integrator_new(p, s, 0, &it, &e)) return 1;
    int why, rc = ss_integrator_advance(it, s->t + 5, sec, NULL, &why, &e);
    *s = *ss_integrator_state(it);
    ss_integrator_free(it);
    if (rc || why != SS_ADV_SECTION) return 1;
  }
  return 0;
}

/* At M0 = 15200 the transient's attractor holds an unstable cycle: Newton
 * converges on it, its multiplier lies outside the unit circle, and a
 * transient started on it leaves it.  (The 40 Hz cycle of M0 = 17000 is
 * still stable here, see test_coexistence: Newton may land on it too.) */
static void test_unstable(void) {
  ss_params p = paper(15200);
  ss_orbit o;
  ss_error e = {0};
  CHECK(ss_orbit_find(&p, NULL, NULL, NULL, &o, &e) == SS_OK, "%s", e.msg);
  int tries = 1;
  if (!unstable_cycle(&o)) {
    /* Newton from the transient's first stick entry missed it (chance in
     * this band, see above): from the transient's stick entries, periods 1
     * and 2 */
    ss_orbit_free(&o);
    unstable_from_entries(&p, &o, &tries);
  }
  printf("M0 15200: %d start%s of Newton\n", tries, tries == 1 ? "" : "s");
  CHECK(o.verdict == SS_ORBIT_CYCLE && o.converged, "M0 15200: verdict %d", o.verdict);
  CHECK(o.stability == SS_STAB_UNSTABLE && o.mu_max > 1.5, "mu_max %g", o.mu_max);
  printf("M0 15200: unstable cycle of %d return%s, period %.7g s, mu_max %.4f\n", o.k,
         o.k == 1 ? "" : "s", o.period, o.mu_max);
  /* the returns of a transient started on it move away from it (every
   * k-th return: a period) */
  double x0[NR], dev[12];
  reduce(&p, o.x0.y, x0);
  ss_sim_state s = o.x0;
  int n = 0, k = o.k > 0 ? o.k : 1;
  for (n = 0; n < 12; n++) {
    double x1[NR];
    if (k_returns(&p, &s, &o.section, k)) break;
    reduce(&p, s.y, x1);
    dev[n] = 0;
    for (int i = 0; i < NR; i++) dev[n] = fmax(dev[n], fabs(x1[i] - x0[i]) / (fabs(x0[i]) + 1e-3));
  }
  CHECK(n >= 4, "returns %d", n);
  CHECK(n >= 4 && dev[n - 1] > 100 * dev[0], "deviation grew from %.3g to %.3g", dev[0],
        n ? dev[n - 1] : NAN);
  ss_orbit_free(&o);
}

/* Coexisting attractors below the Hopf point (15138.6 Nm): at M0 = 15000 the
 * transient from eq 19 settles to steady rolling (no cycle), while the 40 Hz
 * stick-slip cycle of M0 = 17000, followed down in M0 by shooting from each
 * previous section state, is still a stable cycle there, and a transient
 * started on it stays on it. */
static void test_coexistence(void) {
  ss_params p = paper(17000);
  ss_orbit o;
  ss_error e = {0};
  CHECK(ss_orbit_find(&p, NULL, NULL, NULL, &o, &e) == SS_OK && o.converged, "%s", e.msg);
  ss_sim_state x = o.x0;
  ss_section sec = o.section;
  ss_orbit_free(&o);
  int ok = 1;
  for (double m = 16750; m >= 15000 && ok; m -= 250) {
    p.M0 = m;
    ok = ss_orbit_shoot(&p, &x, &sec, 1, NULL, NULL, &o, &e) == SS_OK;
    CHECK(ok, "M0 %g: %s", m, e.msg);
    if (ok) x = o.x0;
    if (ok && m > 15000) ss_orbit_free(&o);
  }
  if (!ok) return;
  CHECK(o.stability == SS_STAB_STABLE && o.mu_max > 0.95 && o.mu_max < 1, "mu_max %g", o.mu_max);
  CHECK_REL(o.period, 0.025602, 1e-4);
  CHECK(o.nstick[0] == 1 && o.nstick[1] == 1, "both wheels stick once a period");
  /* a 5 s transient from the cycle's section state keeps its amplitude */
  p.dt = 1e-4;
  ss_run *r = NULL;
  CHECK(ss_simulate_from(&p, &o.x0, 5, NULL, &r, &e) == SS_OK, "%s", e.msg);
  double lo = INFINITY, hi = -INFINITY;
  for (size_t k = 0; r && k < r->n; k++)
    if (r->t[k] > 4) {
      double w = ss_abs_rate(&p, 0, r->y + k * SS_NY);
      lo = fmin(lo, w), hi = fmax(hi, w);
    }
  const ss_orbit_series *w1 = ss_orbit_series_find(&o, "w1");
  CHECK_NEAR(hi, w1->max, 1e-3);
  CHECK_NEAR(lo, w1->min, 1e-3);
  ss_run_free(r);
  ss_orbit_free(&o);
  /* the same parameters from the initial state: no cycle */
  p = paper(15000);
  CHECK(ss_orbit_find(&p, NULL, NULL, NULL, &o, &e) == SS_OK, "%s", e.msg);
  CHECK(o.verdict == SS_ORBIT_STEADY, "M0 15000 from eq 19: verdict %d, want steady", o.verdict);
  ss_orbit_free(&o);
  printf("M0 15000: a stable 0.0256 s stick-slip cycle beside stable steady rolling\n");
}

static int cmp_desc(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x < y) - (x > y);
}

/* The multipliers a branch point carries against the eigenvalues of the
 * section map's derivative by central differences about its section state,
 * integrated independently at rtol 1e-12: the free multipliers are its
 * eigenvalues but one, and that one is 0 (the section map collapses the flow
 * direction, where the monodromy has the flow multiplier 1; the locked zeros
 * of stuck coordinates are not among the free coordinates). */
static void check_point_fd(const ss_cycle_branch *b, size_t k) {
  const ss_cycle_point *q = &b->pt[k];
  ss_params p = paper(q->lambda);
  p.rtol = 1e-12;
  p.atol = 1e-14;
  double x0[NR], DP[NR * NR];
  reduce(&p, q->x0.y, x0);
  int fr[NR], nf = 0;
  for (int i = 0; i < NR; i++) {
    if ((i == 2 || i == 3) && (i - 2 == b->section.wheel || q->x0.mode[i - 2] == SS_STUCK)) continue;
    fr[nf++] = i;
  }
  for (int c = 0; c < nf; c++) {
    int j = fr[c];
    double h = j < 2 ? 1e-6 : 1e-4, xp[NR], xm[NR], yp[NR], ym[NR];
    memcpy(xp, x0, sizeof xp);
    memcpy(xm, x0, sizeof xm);
    xp[j] += h;
    xm[j] -= h;
    ss_sim_state sp = q->x0, sm = q->x0;
    lift(xp, sp.y);
    lift(xm, sm.y);
    int sq[64];
    size_t nq;
    CHECK(section_return(&p, &sp, &b->section, yp, sq, &nq) == 0 &&
              section_return(&p, &sm, &b->section, ym, sq, &nq) == 0,
          "M0 %g: perturbed returns", q->lambda);
    for (int a = 0; a < nf; a++) DP[a * nf + c] = (yp[fr[a]] - ym[fr[a]]) / (2 * h);
  }
  gsl_matrix_view A = gsl_matrix_view_array(DP, (size_t)nf, (size_t)nf);
  gsl_vector_complex *ev = gsl_vector_complex_alloc((size_t)nf);
  gsl_eigen_nonsymm_workspace *ws = gsl_eigen_nonsymm_alloc((size_t)nf);
  CHECK(ev && ws && gsl_eigen_nonsymm(&A.matrix, ev, ws) == 0, "eigenvalues of the FD map");
  double fd[NR], br[NR];
  int nb = 0;
  for (int i = 0; i < nf; i++) fd[i] = gsl_complex_abs(gsl_vector_complex_get(ev, (size_t)i));
  for (int i = 0; i < SS_ORBIT_NRED; i++)
    if (q->mult_kind[i] == SS_MULT_FREE && nb < NR) br[nb++] = hypot(q->mult_re[i], q->mult_im[i]);
  gsl_eigen_nonsymm_free(ws);
  gsl_vector_complex_free(ev);
  qsort(fd, (size_t)nf, sizeof *fd, cmp_desc);
  qsort(br, (size_t)nb, sizeof *br, cmp_desc);
  CHECK(nb == nf - 1, "M0 %g: %d free multipliers on the branch, %d free coordinates",
        q->lambda, nb, nf);
  CHECK(fabs(q->mu_max - br[0]) < 1e-12, "M0 %g: mu_max %g is the largest free %g", q->lambda,
        q->mu_max, br[0]);
  double worst = 0;
  for (int i = 0; i < nf && i < nb; i++) worst = fmax(worst, fabs(fd[i] - br[i]));
  CHECK(fd[nf - 1] < 1e-4, "M0 %g: the section map's flow eigenvalue %.3g, want 0", q->lambda,
        fd[nf - 1]);
  printf("branch point M0 = %.2f: |mu| %.5f %.5f ... against finite differences %.5f %.5f ...: "
         "worst difference %.2g\n", q->lambda, br[0], nb > 1 ? br[1] : NAN, fd[0],
         nf > 1 ? fd[1] : NAN, worst);
  CHECK(worst < 2e-4, "M0 %g: branch multipliers against finite differences: %.3g", q->lambda,
        worst);
}

/* The 40 Hz stick-slip cycle of M0 = 17000 followed down in M0 by
 * pseudo-arclength: it stays stable below the Hopf point of the steady
 * state (15138.6 Nm) and loses stability at a Neimark-Sacker point near
 * M0 = 14919 Nm (natural continuation by shooting brackets it between 14920,
 * |mu| = 0.9998, and 14900, |mu| = 1.0031); the branch's points are cycles
 * (the period of a point equals the one shooting gives there). */
static void test_branch(void) {
  ss_params p = paper(17000);
  ss_orbit o;
  ss_error e = {0};
  CHECK(ss_orbit_find(&p, NULL, NULL, NULL, &o, &e) == SS_OK && o.converged, "%s", e.msg);
  ss_cycle_branch b;
  int rc = ss_cycle_continue(&p, ss_param_find("M0"), 14500, &o, NULL, NULL, &b, &e);
  CHECK(rc == SS_OK && b.reached, "branch: %s %s", e.msg, b.end);
  CHECK(b.n >= 8, "points %zu", b.n);
  /* it ends on its target (as a steady branch does), not a step past it */
  CHECK(b.n > 0 && b.pt[b.n - 1].lambda == 14500, "the last point at M0 = %.9g",
        b.n ? b.pt[b.n - 1].lambda : NAN);
  int ns = -1;
  for (int i = 0; i < b.nspecial; i++)
    if (b.special[i].kind == SS_CP_NS) ns = i;
  CHECK(ns >= 0, "a Neimark-Sacker point on the branch");
  if (ns >= 0) {
    CHECK(b.special[ns].lambda > 14912 && b.special[ns].lambda < 14925, "NS at %g",
          b.special[ns].lambda);
    CHECK(fabs(hypot(b.special[ns].mu_re, b.special[ns].mu_im) - 1) < 2e-3 &&
              fabs(b.special[ns].mu_im) > 0.5,
          "the crossing pair %g%+gi", b.special[ns].mu_re, b.special[ns].mu_im);
    printf("branch from M0 17000: Neimark-Sacker at M0 = %.2f Nm, multiplier %.4f%+.4fi\n",
           b.special[ns].lambda, b.special[ns].mu_re, b.special[ns].mu_im);
  }
  for (int i = 0; i < b.nspecial; i++)
    CHECK(b.special[i].kind != SS_CP_FOLD, "no fold on this branch: %s", b.special[i].what);
  for (size_t i = 1; i < b.n; i++) {
    CHECK(b.pt[i].lambda < b.pt[i - 1].lambda, "the branch runs down in M0");
    CHECK(b.pt[i].period > b.pt[i - 1].period, "and its period grows");
    CHECK((b.pt[i].stability == SS_STAB_STABLE) == (b.pt[i].lambda > 14919), "stability at %g",
          b.pt[i].lambda);
  }
  /* an interior point against shooting at its parameter value */
  size_t mid = b.n / 2;
  ss_params q = paper(b.pt[mid].lambda);
  ss_orbit om;
  CHECK(ss_orbit_shoot(&q, &b.pt[mid].x0, &o.section, 1, NULL, NULL, &om, &e) == SS_OK, "%s",
        e.msg);
  CHECK_REL(om.period, b.pt[mid].period, 1e-6);
  ss_orbit_free(&om);
  /* the multipliers at three points (the start, the middle, the last stable
   * point above the Neimark-Sacker point) against finite differences */
  size_t last_stable = 0;
  for (size_t i = 0; i < b.n; i++)
    if (b.pt[i].stability == SS_STAB_STABLE) last_stable = i;
  check_point_fd(&b, 1);
  check_point_fd(&b, mid);
  check_point_fd(&b, last_stable);
  ss_cycle_branch_free(&b);
  /* the paper's 6 Hz cycle followed down: the event sequence changes; where
   * wheel 2's mode at wheel 1's stick entry changes (15245.8) the branch
   * carries on with the new section state, and ends near 15239.0, where it
   * turns sharply with small multipliers (no cycle of that event sequence
   * beyond: no return to the section) */
  ss_orbit_free(&o);
  p = paper(15300);
  CHECK(ss_orbit_find(&p, NULL, NULL, NULL, &o, &e) == SS_OK && o.converged, "%s", e.msg);
  rc = ss_cycle_continue(&p, ss_param_find("M0"), 15000, &o, NULL, NULL, &b, &e);
  CHECK(rc == SS_OK && !b.reached, "the 6 Hz branch does not reach 15000: %s", b.end);
  int nev = 0;
  for (int i = 0; i < b.nspecial; i++) nev += b.special[i].kind == SS_CP_EVENTS;
  CHECK(nev >= 3, "event sequence changes on the 6 Hz branch: %d", nev);
  int modes = -1;
  for (int i = 0; i < b.nspecial; i++)
    if (strstr(b.special[i].what, "modes on the section change")) modes = i;
  CHECK(modes >= 0 && fabs(b.special[modes].lambda - 15245.8) < 2,
        "the modes on the section change near 15245.8 and the branch goes on: %g",
        modes >= 0 ? b.special[modes].lambda : NAN);
  if (modes >= 0) {
    size_t k = b.special[modes].point;
    CHECK(k >= 1 && k < b.n && b.pt[k].x0.mode[1] != b.pt[k - 1].x0.mode[1] &&
              fabs(b.pt[k].period - b.pt[k - 1].period) < 1e-2 * b.pt[k].period,
          "wheel 2's mode on the section differs across it, the period is continuous");
  }
  CHECK(b.n >= 2 && b.pt[b.n - 1].lambda > 15236 && b.pt[b.n - 1].lambda < 15243,
        "the 6 Hz branch ends near 15239: %g", b.n ? b.pt[b.n - 1].lambda : NAN);
  printf("branch from M0 15300: %zu points down to M0 = %.2f (%s)\n", b.n,
         b.pt[b.n - 1].lambda, b.end);
  ss_cycle_branch_free(&b);
  ss_orbit_free(&o);
  /* bad input */
  CHECK(ss_cycle_continue(&p, ss_param_find("friction"), 1, &o, NULL, NULL, &b, &e) == SS_EINVAL,
        "a choice cannot be continued");
}

/* A run resumed from another's end state continues it. */
static void test_resume(void) {
  ss_params p = paper(15300);
  ss_run *a = NULL, *b = NULL, *c = NULL;
  ss_error e;
  CHECK(ss_simulate(&p, 2.0, NULL, &a, &e) == SS_OK, "%s", e.msg);
  CHECK(ss_simulate(&p, 1.0, NULL, &b, &e) == SS_OK, "%s", e.msg);
  CHECK(ss_simulate_from(&p, &b->end, 1.0, NULL, &c, &e) == SS_OK, "%s", e.msg);
  if (a && c) {
    CHECK_NEAR(c->t[0], 1.0, 0);
    CHECK_NEAR(c->t[c->n - 1], 2.0, 1e-15);
    CHECK(c->n == 1001, "points %zu", c->n);
    double wa = ss_abs_rate(&p, 0, a->y_final), wc = ss_abs_rate(&p, 0, c->y_final);
    CHECK_NEAR(wc, wa, 1e-5);
    CHECK(c->start.mode[0] == b->end.mode[0] && c->start.armed[1] == b->end.armed[1], "modes");
  }
  /* a stuck start with a non-zero slip is refused */
  ss_sim_state bad;
  ss_sim_state_initial(&p, &bad);
  bad.mode[0] = SS_STUCK;
  bad.y[SS_Z1] = 0.1;
  ss_run *d = NULL;
  CHECK(ss_simulate_from(&p, &bad, 1.0, NULL, &d, &e) == SS_EINVAL && d == NULL, "stuck start");
  ss_run_free(a);
  ss_run_free(b);
  ss_run_free(c);
}

int main(int argc, char **argv) {
  const char *only = argc > 1 ? argv[1] : "";
  if (!*only || !strcmp(only, "fd")) {
    test_fd_monodromy(15300, 2);
    test_fd_monodromy(17000, 1);
    /* with the dampers of paper-damped.drive and three times those: the
     * variational equations and the saltation matrices see them (their
     * torques are in J, in the stuck wheel's torque and in the break-away's
     * h; at ten times, 3 events a period, the central differences of the
     * section map lose their own accuracy: the difference grows as h
     * shrinks) */
    printf("with the dampers c1, cr:\n");
    test_fd_monodromy_c(15300, 325, 63, 2);
    test_fd_monodromy_c(17000, 325, 63, 1);
    test_fd_monodromy_c(17000, 1000, 200, 1);
    /* the monodromy must not depend on the steps CVODE takes for the state:
     * under the transients' policy the steps differ (no restart where a
     * slip leaves the flat zone), and the variational Radau steps over them
     * missed by 7e-5 before they were split where the Jacobian is rough */
    ss_sim_policy def;
    ss_sim_policy_default(&def);
    ss_sim_set_policy(&def, NULL);
    printf("under the transients' integrator policy:\n");
    test_fd_monodromy(15300, 2);
    test_fd_monodromy(17000, 1);
    ss_sim_set_policy(NULL, NULL);
  }
  if (!*only || !strcmp(only, "periods")) test_periods();
  if (!*only || !strcmp(only, "approach")) test_approach();
  if (!*only || !strcmp(only, "extremes")) {
    test_extremes(15300);
    test_extremes(17000);
  }
  if (!*only || !strcmp(only, "false")) test_false_cycles();
  if (!*only || !strcmp(only, "unstable")) test_unstable();
  if (!*only || !strcmp(only, "resume")) test_resume();
  if (!*only || !strcmp(only, "coexistence")) test_coexistence();
  if (!*only || !strcmp(only, "branch")) test_branch();
  return check_result("test_orbit");
}
