/* Branch switching and the nonsmooth points of a branch of cycles named
 * (ana_switch.c, ana_nonsmooth.c):
 *   labels: LPC1, PD1, GS2 counted by kind along the branch, found again;
 *   period doubling: the paper's drive at M0 = 15220 Nm (Km -10000) has a
 *     stable 0.3294 s cycle of the irregular region; followed down it loses
 *     stability at a period doubling near 15218.97; the switch starts the
 *     doubled cycle there: twice the returns, twice the period (to the
 *     offset's slope), twice the stick entries, stable (a supercritical PD:
 *     it lies where the primary cycle is unstable, with a multiplier near
 *     +1 where the primary's is near -1), and its section state is not the
 *     primary's; the doubled branch is continued;
 *   a start at a point that is no PD or BP is refused, naming the kinds;
 *   the nonsmooth points of the paper's 6 Hz branch named from direct
 *     shooting on both sides: a grazing-sliding near 15288.09 (wheel 2's
 *     second stick phase) and two crossing-slidings near 15260.26 and
 *     15258.39, each checked here again by cycles found from transients
 *     (ss_orbit_find) just outside the bracket: their event sequences and
 *     largest multipliers. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "stickslip/analysis.h"

static ss_params paper(double M0) {
  ss_params p;
  ss_params_default(&p);
  p.M0 = M0;
  return p;
}

static int count(const ss_orbit *o, int w, int kind) {
  int n = 0;
  for (size_t i = 0; i < o->nev; i++) n += o->ev[i].wheel == w && o->ev[i].kind == kind;
  return n;
}

static void test_labels(void) {
  ss_cycle_branch b;
  memset(&b, 0, sizeof b);
  int kinds[] = {SS_CP_EVENTS, SS_CP_FOLD, SS_CP_PD, SS_CP_EVENTS, SS_CP_PD, SS_CP_EVENTS};
  int nsb[] = {SS_NSB_GRAZING_SLIDING, 0, 0, SS_NSB_GRAZING_SLIDING, 0, SS_NSB_NONE};
  b.nspecial = 6;
  for (int i = 0; i < 6; i++) b.special[i].kind = kinds[i], b.special[i].nsb = nsb[i];
  const char *want[] = {"GS1", "LPC1", "PD1", "GS2", "PD2", "EV1"};
  for (int i = 0; i < 6; i++) {
    char l[16];
    ss_cycle_special_label(&b, i, l, sizeof l);
    CHECK(strcmp(l, want[i]) == 0, "label %d: %s, want %s", i, l, want[i]);
    CHECK(ss_cycle_special_find(&b, want[i]) == i, "find %s", want[i]);
  }
  CHECK(ss_cycle_special_find(&b, "pd2") == 4, "labels are found case-insensitively");
  CHECK(ss_cycle_special_find(&b, "PD3") == -1 && ss_cycle_special_find(&b, "NS1") == -1,
        "no PD3, no NS1");
}

static void test_period_doubling(void) {
  ss_params p = paper(15220);
  ss_error e;
  ss_run *run = NULL;
  CHECK(ss_simulate(&p, 10, NULL, &run, &e) == SS_OK, "%s", e.msg);
  if (!run) return;
  ss_orbit o;
  int rc = ss_orbit_find(&p, &run->end, NULL, NULL, &o, &e);
  ss_run_free(run);
  CHECK(rc == SS_OK && o.verdict == SS_ORBIT_CYCLE && o.converged && o.k == 1, "%s", e.msg);
  CHECK_NEAR(o.period, 0.3293865, 2e-6);
  CHECK(o.stability == SS_STAB_STABLE, "the 0.33 s cycle at 15220 is stable: |mu| %g", o.mu_max);
  const ss_param_info *M0 = ss_param_find("M0");
  ss_cycle_branch_opts bo;
  ss_cycle_branch_opts_default(&bo);
  bo.max_points = 14;
  ss_cycle_branch b;
  rc = ss_cycle_continue(&p, M0, 15205, &o, &bo, NULL, &b, &e);
  ss_orbit_free(&o);
  CHECK(rc == SS_OK, "%s", e.msg);
  CHECK(b.k == 1, "the primary branch has one return a period: %d", b.k);
  int pd = -1, cs = -1;
  for (int i = 0; i < b.nspecial; i++) {
    if (b.special[i].kind == SS_CP_PD && pd < 0) pd = i;
    if (b.special[i].kind == SS_CP_EVENTS && cs < 0) cs = i;
  }
  CHECK(pd >= 0, "a period doubling on the way down from 15220 (%s)", b.end);
  if (pd < 0) {
    ss_cycle_branch_free(&b);
    return;
  }
  const ss_cycle_special *sp = &b.special[pd];
  CHECK_NEAR(sp->lambda, 15218.97, 0.05);
  CHECK(sp->mu_re < -0.95 && sp->mu_re > -1.05, "the multiplier there is near -1: %g", sp->mu_re);
  char lab[16];
  ss_cycle_special_label(&b, pd, lab, sizeof lab);
  CHECK(strcmp(lab, "PD1") == 0, "its label: %s", lab);
  ss_params q;
  ss_orbit d;
  int dir = 0;
  double T1 = NAN;
  rc = ss_cycle_switch_start(&p, &b, pd, NULL, NULL, &q, &d, &dir, &T1, &e);
  CHECK(rc == SS_OK, "switch at PD1: %s", e.msg);
  if (rc == SS_OK) {
    double lam = ss_param_get(&q, M0);
    printf("PD1 at M0 = %.4f: primary period %.7f s; doubled at %.4f: %.7f s, |mu| %.4f\n",
           sp->lambda, T1, lam, d.period, d.mu_max);
    CHECK(d.k == 2 && d.verdict == SS_ORBIT_CYCLE && d.converged, "doubled: k %d", d.k);
    CHECK_NEAR(T1, 0.32900, 2e-5); /* the primary at the PD point */
    /* twice the primary's period, to the period's slope times the offset
     * (the doubled period is 2 T + O(lambda - lambda_PD)) */
    CHECK(fabs(d.period - 2 * T1) < 1e-4 * 2 * T1, "doubled period %.8f, 2 x primary %.8f "
          "(offset %g Nm)", d.period, 2 * T1, lam - sp->lambda);
    CHECK(fabs(lam - sp->lambda) > 0 && fabs(lam - sp->lambda) < 1, "offset %g", lam - sp->lambda);
    CHECK(dir == -1 && lam < sp->lambda, "supercritical: on the primary's unstable side, below");
    CHECK(count(&d, 0, SS_EV_STICK) == 2 && count(&d, 1, SS_EV_STICK) == 2,
          "two stick entries of each wheel a doubled period: %d/%d", count(&d, 0, SS_EV_STICK),
          count(&d, 1, SS_EV_STICK));
    CHECK(d.stability == SS_STAB_STABLE, "the doubled cycle is stable: |mu| %g", d.mu_max);
    /* its critical multiplier is the square of the primary's -1: near +1, real */
    int crit = -1;
    for (int i = 0; i < d.nmult; i++)
      if (d.mult_kind[i] == SS_MULT_FREE && (crit < 0 || d.mult_abs[i] > d.mult_abs[crit])) crit = i;
    CHECK(crit >= 0 && fabs(d.mult_im[crit]) < 1e-9 && d.mult_re[crit] > 0.5 && d.mult_re[crit] < 1,
          "the doubled cycle's largest multiplier is real, in (0.5, 1): %g%+gi",
          crit >= 0 ? d.mult_re[crit] : NAN, crit >= 0 ? d.mult_im[crit] : NAN);
    /* the primary cycle at the same parameter is unstable, with a multiplier below -1 */
    ss_orbit pr;
    ss_sim_state g = b.pt[b.n - 1].x0;
    rc = ss_orbit_shoot(&q, &g, &b.section, 1, NULL, NULL, &pr, &e);
    CHECK(rc == SS_OK && pr.stability == SS_STAB_UNSTABLE && pr.mult_re[0] < -1,
          "the primary there: %s |mu| %g, mu %g", e.msg, pr.mu_max, pr.mult_re[0]);
    /* and the doubled cycle's section state is not the primary's */
    CHECK(fabs(pr.x0.y[SS_Z2] - d.x0.y[SS_Z2]) > 1e-4 || fabs(pr.x0.y[SS_ZR] - d.x0.y[SS_ZR]) > 1e-4,
          "the doubled cycle is not the primary's: z2 %g / %g", pr.x0.y[SS_Z2], d.x0.y[SS_Z2]);
    ss_orbit_free(&pr);
    /* the doubled branch continues from it (the cascade's next doubling lies
     * 0.3 Nm lower) */
    ss_cycle_branch b2;
    bo.max_points = 6;
    rc = ss_cycle_continue(&q, M0, 15205, &d, &bo, NULL, &b2, &e);
    CHECK(rc == SS_OK && b2.n >= 4 && b2.k == 2, "the doubled branch: %zu points, k %d: %s", b2.n,
          b2.k, rc ? e.msg : b2.end);
    for (size_t i = 0; i < b2.n; i++)
      CHECK(fabs(b2.pt[i].period - 2 * T1) < 2e-3 * T1, "doubled period at %g: %g", b2.pt[i].lambda,
            b2.pt[i].period);
    /* extrapolated along the doubled branch to the PD point: 2 T there */
    if (b2.n >= 2) {
      const ss_cycle_point *P0 = &b2.pt[0], *P1 = &b2.pt[1];
      double Tx = P0->period + (P1->period - P0->period) / (P1->lambda - P0->lambda) *
                                   (sp->lambda - P0->lambda);
      printf("doubled branch extrapolated to the PD point: %.8f s, 2 x primary %.8f s\n", Tx,
             2 * T1);
      CHECK(fabs(Tx - 2 * T1) < 1e-5 * 2 * T1, "extrapolated %.8f, 2 T %.8f", Tx, 2 * T1);
    }
    ss_cycle_branch_free(&b2);
    ss_orbit_free(&d);
  }
  /* not a point to switch at */
  if (cs >= 0) {
    e.msg[0] = 0;
    rc = ss_cycle_switch_start(&p, &b, cs, NULL, NULL, &q, &d, &dir, &T1, &e);
    CHECK(rc == SS_EINVAL && strstr(e.msg, "accepted a period doubling (PD) or a branch point (BP)"),
          "a change of the event sequence is refused: %d %s", rc, e.msg);
  }
  CHECK(ss_cycle_switch_start(&p, &b, b.nspecial, NULL, NULL, &q, &d, &dir, &T1, &e) == SS_EINVAL,
        "an index beyond the special points is refused");
  ss_cycle_branch_free(&b);
}

/* A cycle from a transient at M0 (direct computation, independent of the
 * branch): its wheel-2 stick entries, passages through zero and |mu|. */
static int direct(double M0, int *st2, int *th2, double *mu) {
  ss_params p = paper(M0);
  ss_orbit o;
  ss_error e;
  int rc = ss_orbit_find(&p, NULL, NULL, NULL, &o, &e);
  int ok = rc == SS_OK && o.verdict == SS_ORBIT_CYCLE && o.converged && o.k == 1;
  *st2 = count(&o, 1, SS_EV_STICK), *th2 = count(&o, 1, SS_EV_THROUGH), *mu = o.mu_max;
  ss_orbit_free(&o);
  CHECK(ok, "the cycle at %g: %s", M0, e.msg);
  return ok;
}

static void test_nonsmooth(void) {
  ss_params p = paper(15300);
  ss_error e;
  ss_orbit o;
  CHECK(ss_orbit_find(&p, NULL, NULL, NULL, &o, &e) == SS_OK && o.converged, "%s", e.msg);
  ss_cycle_branch b;
  int rc = ss_cycle_continue(&p, ss_param_find("M0"), 15250, &o, NULL, NULL, &b, &e);
  ss_orbit_free(&o);
  CHECK(rc == SS_OK && b.reached, "the 6 Hz branch down to 15250: %s", rc ? e.msg : b.end);
  CHECK(ss_cycle_branch_classify(&p, &b, 0, NULL, &e) == SS_OK, "%s", e.msg);
  /* the three changes on the way, in order */
  const int want[3] = {SS_NSB_GRAZING_SLIDING, SS_NSB_CROSSING, SS_NSB_CROSSING};
  const double at[3] = {15288.088, 15260.256, 15258.394};
  int n = 0;
  for (int i = 0; i < b.nspecial && n < 3; i++) {
    const ss_cycle_special *sp = &b.special[i];
    if (sp->kind != SS_CP_EVENTS) continue;
    printf("%s\n", sp->nsb_what);
    CHECK(sp->nsb == want[n], "change %d: %s, want %s", n, ss_nsb_name(sp->nsb), ss_nsb_name(want[n]));
    CHECK(sp->nsb_wheel == 1, "change %d is wheel 2's: %d", n, sp->nsb_wheel + 1);
    CHECK(fabs(sp->lo - sp->hi) < 2e-3 && fabs(0.5 * (sp->lo + sp->hi) - at[n]) < 0.02,
          "change %d bracketed at %.5f .. %.5f, want %.3f", n, sp->lo, sp->hi, at[n]);
    CHECK(sp->stab_lo == SS_STAB_STABLE && sp->stab_hi == SS_STAB_STABLE,
          "stable on both sides of change %d", n);
    /* the direct computation on both sides, 0.05 Nm out: the branch runs down,
     * so lo is the upper side */
    int s_up, t_up, s_dn, t_dn;
    double mu_up, mu_dn;
    if (direct(sp->lo + 0.05, &s_up, &t_up, &mu_up) && direct(sp->hi - 0.05, &s_dn, &t_dn, &mu_dn)) {
      if (n == 0)
        CHECK(s_up == 2 && s_dn == 1 && t_up == 0 && t_dn == 0,
              "grazing-sliding: wheel 2 sticks twice above, once below: %d, %d", s_up, s_dn);
      else if (n == 1)
        CHECK(s_up == 1 && s_dn == 1 && t_up == 0 && t_dn == 1,
              "crossing-sliding: a passage through zero appears below: %d, %d", t_up, t_dn);
      else
        CHECK(s_up == 1 && s_dn == 1 && t_up == 1 && t_dn == 0,
              "crossing-sliding: the passage vanishes below: %d, %d", t_up, t_dn);
      /* the multipliers of the bracket against the transients' cycles, to the
       * slope of |mu| (below 0.05 per Nm here) over the 0.05 Nm */
      CHECK(fabs(mu_up - sp->mu_lo) < 3e-3 && fabs(mu_dn - sp->mu_hi) < 3e-3,
            "|mu| above %.5f (bracket %.5f), below %.5f (bracket %.5f)", mu_up, sp->mu_lo, mu_dn,
            sp->mu_hi);
    }
    n++;
  }
  CHECK(n == 3, "three named changes of the event sequence: %d", n);
  /* the crossing-slidings leave the multipliers continuous, the grazing-sliding
   * makes them jump (di Bernardo et al. 2008: only grazing-sliding's normal
   * form map has a jump in its derivative) */
  for (int i = 0, m = 0; i < b.nspecial; i++)
    if (b.special[i].kind == SS_CP_EVENTS && m < 3) {
      CHECK(b.special[i].mu_jump == (m == 0), "change %d: jump %d", m, b.special[i].mu_jump);
      m++;
    }
  char lab[16];
  int g = ss_cycle_special_find(&b, "GS1"), c2 = ss_cycle_special_find(&b, "CS2");
  CHECK(g >= 0 && c2 > g, "GS1 and CS2 labelled: %d %d", g, c2);
  ss_cycle_special_label(&b, c2, lab, sizeof lab);
  CHECK(strcmp(lab, "CS2") == 0, "%s", lab);
  ss_cycle_branch_free(&b);
}

int main(void) {
  test_labels();
  test_nonsmooth();
  test_period_doubling();
  return check_result("test_switch");
}
