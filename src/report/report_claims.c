/* The report's claim runs (two fresh 10 s transients of the paper's cases
 * and one with the regularised law, measured by the analysis'
 * ss_run_claims_measure), section 2 (the tangent construction beside every
 * number the paper prints) and section 3 (the paper's claims checked one by
 * one).  What the paper printed and why it differs is in report_paperdata.c. */
#include <math.h>
#include <string.h>

#include "report_internal.h"

#define num ssi_report_num

/* Output step of the claim runs: fine enough that extremes read off the grid
 * are within 1e-5 rad/s of the dense solution's. */
#define CLAIM_DT 1e-4

/* The periodic orbit by shooting from the run's end: its exact extremes and
 * turning points replace what the grid shows. */
static void claim_orbit(const ss_params *p, const volatile sig_atomic_t *stop, ss_claim_case *c) {
  ss_error oe;
  c->orb_ok = ss_orbit_find(p, &c->run->end, NULL, stop, &c->orb, &oe) == SS_OK &&
              c->orb.verdict == SS_ORBIT_CYCLE;
  if (!c->orb_ok) return;
  const ss_orbit_series *w1 = ss_orbit_series_find(&c->orb, "w1");
  if (w1) c->wmax_cycle = w1->max;
  ss_sn_curve sn;
  ss_sn_curve_default(&sn);
  ss_error fe;
  c->dmg_ok = ss_orbit_fatigue(&c->orb, "Mshaft", &sn, NULL, &c->dmg, &fe) == SS_OK;
}

static void claim_free(ss_claim_case *c) {
  ss_run_free(c->run);
  c->run = NULL;
  ss_cycle_free(&c->cyc);
  ss_orbit_free(&c->orb);
}

/* One run: p0 with M0 replaced (and the regularised law when regularised). */
/* A claim run's progress, as the i-th third of the three's. */
typedef struct claim_progress {
  ss_progress_fn fn;
  void *user;
  int i;
} claim_progress;

static void claim_progress_cb(void *user, size_t done, size_t total) {
  const claim_progress *cp = user;
  double f = ((double)cp->i + (double)done / (double)(total ? total : 1)) / 3;
  cp->fn(cp->user, (size_t)(f * SS_RUN_PARTS), SS_RUN_PARTS);
}

static int claim_run(const ss_params *p0, const volatile sig_atomic_t *stop, double M0,
                     int regularised, claim_progress *cp, ss_claim_case *c, ss_error *e) {
  memset(c, 0, sizeof *c);
  c->M0 = M0;
  ss_params p = *p0;
  p.M0 = M0;
  p.dt = fmin(p.dt, CLAIM_DT);
  if (p.maxpoints < 10 / p.dt + 2) p.maxpoints = ceil(10 / p.dt + 2);
  if (regularised) p.friction = SS_FRICTION_REGULARISED, p.eps = fmin(p.eps, 1e-4);
  ss_characteristic ch;
  c->w_M = ss_characteristic_compute(&p, SS_CHAR_EXACT, NULL, &ch, e) == SS_OK ? ch.w_M : NAN;
  ss_sim_state st;
  ss_sim_state_initial(&p, &st);
  int rc = ss_simulate_recorded(&p, &st, 10, stop, cp->fn ? claim_progress_cb : NULL, cp,
                                &c->run, e);
  if (rc) {
    ss_run_free(c->run);
    c->run = NULL;
    return rc;
  }
  /* the limit cycle after 5 s, and what the claims measure on the run */
  ss_cycle_opts o;
  ss_cycle_opts_default(&o);
  o.t_settle = 5;
  ss_error ce;
  c->cyc_ok = ss_cycle_analyse(c->run, &o, &c->cyc, &ce) == SS_OK && c->cyc.found;
  if ((rc = ss_run_claims_measure(c->run, c->w_M, c->cyc_ok ? &c->cyc : NULL, NULL, &c->m, e))) {
    claim_free(c);
    return rc;
  }
  c->wmax_cycle = c->m.wmax_cycle;
  claim_orbit(&p, stop, c);
  return SS_OK;
}

int ss_claim_runs_compute(const ss_params *p, const volatile sig_atomic_t *stop,
                          ss_claim_runs *out, ss_error *err) {
  return ss_claim_runs_compute_progress(p, stop, NULL, NULL, out, err);
}

int ss_claim_runs_compute_progress(const ss_params *p, const volatile sig_atomic_t *stop,
                                   ss_progress_fn progress, void *user, ss_claim_runs *out,
                                   ss_error *err) {
  static const struct {
    double M0;
    int regularised;
    const char *what;
  } runs[3] = {{15300, 0, "M0 = 15300 Nm run"},
               {17000, 0, "M0 = 17000 Nm run"},
               {15300, 1, "M0 = 15300 Nm regularised run"}};
  ss_claim_case *c[3] = {&out->p15, &out->p17, &out->preg};
  for (int i = 0; i < 3; i++) {
    ss_error e;
    claim_progress cp = {progress, user, i};
    int rc = claim_run(p, stop, runs[i].M0, runs[i].regularised, &cp, c[i], &e);
    if (rc) {
      for (int j = 0; j < i; j++) claim_free(c[j]);
      return ss_error_set(err, rc, "%s: %s", runs[i].what, e.msg);
    }
  }
  out->p15.wmax_cycle_reg = out->preg.wmax_cycle;
  return SS_OK;
}

void ss_claim_runs_free(ss_claim_runs *c) {
  claim_free(&c->p15);
  claim_free(&c->p17);
  claim_free(&c->preg);
}

/* ---- 2. The tangent construction ---------------------------------------------- */

/* The rows of the construction beside the paper's numbers (report_paperdata.c). */
static void construction_rows(ss_doc *d, const ss_characteristic *ex, const ss_characteristic *pr,
                              int paper_case) {
  ss_char_row rows[SS_CHAR_ROWS];
  size_t n = ss_characteristic_compare(ex, pr ? pr : ex, paper_case, rows);
  for (size_t i = 0; i < n; i++) {
    char a[40], b[40], c[40], why[400];
    int dec = strcmp(rows[i].unit, "rad/s") == 0 ? 4 : strcmp(rows[i].unit, "m/s") == 0 ? 6 : 0;
    if (!strcmp(rows[i].name, "M0") || !strcmp(rows[i].name, "Km")) dec = 1;
    /* The paper's reasons are about the paper's own numbers: outside its
     * case the column says what these parameters give. */
    const char *reason = rows[i].reason ? rows[i].reason : "";
    if (!paper_case) {
      reason = why;
      ss_char_reason(&rows[i], ex, pr, why, sizeof why);
    }
    ss_doc_rowv(d, 0, 6, rows[i].name, rows[i].unit, num(rows[i].exact, dec, a, sizeof a),
             pr ? num(rows[i].paper_rounded, dec, b, sizeof b) : "-",
             num(rows[i].paper, dec == 1 ? 0 : dec, c, sizeof c), reason);
  }
}

/* The numbers of the paper's section 3 the simulation gives. */
static void simulated_rows(ss_doc *d, const ss_params *sp, const ss_claim_case *paper,
                           const ss_characteristic *ex, int paper_case) {
  char a[40], b[40], why[400];
  double roll = sp->v / sp->r;
  snprintf(why, sizeof why, "v/r = %g / %g; every stick entry of the simulation happens there%s",
           sp->v, sp->r,
           fabs(roll - 3.2) < 5e-3 ? "" : " (these parameters are not the paper's: it differs)");
  ss_doc_rowv(d, 0, 6, "w at zero slip", "rad/s", num(roll, 4, a, sizeof a), "-", "3.2", why);
  snprintf(why, sizeof why,
           "simulated, M0 = 15300 Nm: mean wheel rate at which the friction torque peaks in a "
           "slip episode%s (the paper calls the creep before it \"stick\")",
           fabs(paper->m.w_at_peak_friction - ex->w_M) < 0.01
               ? ", i.e. the curve's maximum w_M"
               : "; the curve's maximum w_M lies elsewhere");
  ss_doc_rowv(d, 0, 6, "w where the creep ends (slip runs away)", "rad/s",
           num(paper->m.w_at_peak_friction, 4, a, sizeof a), "-", "3.24", why);
  double rel = 100 * (paper->wmax_cycle - 4.4) / 4.4;
  if (isnan(rel))
    snprintf(why, sizeof why,
             "no cycle: the simulation at M0 = 15300 Nm reaches no limit cycle, so it has no peak "
             "to compare with the paper's 4.4 (the regularised law: %s)",
             isnan(paper->wmax_cycle_reg) ? "no cycle either"
                                          : num(paper->wmax_cycle_reg, 4, b, sizeof b));
  else if (paper_case)
    snprintf(why, sizeof why,
             "simulated, %+.1f%% from 4.4; the regularised law (no stuck mode) gives %.4f, so "
             "the difference is not the stuck mode: most likely the paper's solver, and a "
             "reading off its figure (claim 4 below)",
             rel, paper->wmax_cycle_reg);
  else
    snprintf(why, sizeof why,
             "simulated with this session's parameters (not the paper's), %+.1f%% from the "
             "paper's 4.4; the regularised law gives %.4f",
             rel, paper->wmax_cycle_reg);
  ss_doc_rowv(d, 0, 6, "peak wheel rate, M0 = 15300 Nm", "rad/s",
           num(paper->wmax_cycle, 4, b, sizeof b), "-", "about 4.4", why);
}

/* The model's gear term, and the motor line of the session's Km through M:
 * the steady state then sits at the maximum, where the descending branch
 * begins. */
static void model_rows(ss_doc *d, const ss_params *sp, const ss_characteristic *ex,
                       const ss_characteristic *pr, int paper_case) {
  ss_doc_rowv(d, 0, 6, "gear term of eq 15, second equation", "Nm", "kr u (u phi2 - phir)", "-",
           "kr u (phi2 - phir)",
           "the printed form is dimensionally inconsistent with the third equation and makes "
           "the solution blow up; the form used is derived from the elastic energy "
           "kr (phir - u phi2)^2 / 2 (section 7), so every simulated number rests on it");
  char a[40], b[40], why[400];
  double km = sp->Km, roll = sp->v / sp->r;
  double m0x = 2 * ex->m_M / sp->u - km * sp->u * (ex->w_M - roll);
  double m0r = pr ? 2 * pr->m_M / sp->u - km * sp->u * (pr->w_M - roll) : NAN;
  if (paper_case)
    snprintf(why, sizeof why,
             "the steady state sits at M, where the falling branch begins; the eigenvalues put "
             "the loss of stability a few Nm higher (section 5: the axle mode is slightly "
             "damped). The paper's 15275 is the line RM (Km = -9931) through its rounded M: "
             "the 0.004 rad/s rounding of w_M moves it by about 150 Nm");
  else
    snprintf(why, sizeof why,
             "the steady state sits at M, where the falling branch begins; the rounding of w_M "
             "(%.4f -> %.2f rad/s) moves this M0 by %+.1f Nm",
             ex->w_M, pr ? pr->w_M : NAN, m0r - m0x);
  char label[96];
  snprintf(label, sizeof label, "M0 of the motor line through M, Km = %.0f", km);
  ss_doc_rowv(d, 0, 6, label, "Nm", num(m0x, 1, a, sizeof a), num(m0r, 1, b, sizeof b), "-", why);
}

void ss_report_construction(ss_doc *d, const ss_report_input *in) {
  ss_doc_h(d, 2, "2. The tangent construction and every number the paper prints");
  const ss_params *sp = in->p;
  const ss_claim_case *paper = in->claims ? &in->claims->p15 : NULL;
  ss_characteristic ex, pr;
  int have_pr = 0, paper_case = ss_characteristic_is_paper_case(sp);
  ss_error e;
  if (in->chr_exact) {
    ex = *in->chr_exact;
    have_pr = in->chr_paper != NULL;
    if (have_pr) pr = *in->chr_paper;
  } else if (ss_characteristic_compute(sp, SS_CHAR_EXACT, NULL, &ex, &e) == SS_OK) {
    have_pr = ss_characteristic_compute(sp, SS_CHAR_PAPER, NULL, &pr, &e) == SS_OK;
  } else {
    ss_doc_p(d, "The construction could not be made for these parameters: %s", e.msg);
    return;
  }
  ss_doc_p(d, "On the friction torque M_t(w) = r Q tau(r w - v) of one wheel: M is the maximum "
           "(adhesion limit), I the inflection point of the descending branch, R the point of "
           "the tangent at I on the vertical w = v/r; the line RM is the steepest motor "
           "characteristic that still meets the curve once, and gives the limiting M0 and Km "
           "(paper eqs 1-9, Fig. 2bis). 'exact' is computed at full precision; 'paper-rounded' "
           "repeats the paper's own rounding (abscissas of M and I to 0.01 rad/s); 'paper' is "
           "the printed value.");
  ss_doc_rowv(d, 1, 6, "quantity", "unit", "exact", "paper-rounded", "paper", "why they differ");
  construction_rows(d, &ex, have_pr ? &pr : NULL, paper_case);
  if (paper) simulated_rows(d, sp, paper, &ex, paper_case);
  model_rows(d, sp, &ex, have_pr ? &pr : NULL, paper_case);
  ss_doc_table_end(d);
  if (paper_case)
    ss_doc_p(d, "The intercept printed in eq 2 (188223 Nm) is a typo: -49483 x 3.2 + 188223 = 29877, "
             "while eq 3 uses m_R = 27877, which the point-slope form through I gives "
             "(intercept 186223). k_0 is a slope over a 0.04 rad/s interval, so the paper's "
             "rounding of the abscissas of M and I moves it by about 10%%: exact %.0f, paper "
             "%.0f Nms/rad.",
             ex.k0, ss_characteristic_paper()->k0);
}

/* ---- 3. The paper's claims ------------------------------------------------------ */

/* Whether a run goes below v/r: a passage through zero slip (an event of
 * the stuck mode, or with a law smooth at zero slip the lowest rate itself). */
static int goes_below(const ss_run_claims *m, const ss_params *p) {
  double tol = fmax(ss_law_flat(p), 1e-9 * p->v) / p->r; /* below the flat zone */
  return m->n_through > 0 || m->wmin_all < p->v / p->r - tol;
}

/* Claims 1 and 2: zero slip at 3.2 rad/s, and the motion below it.  Every
 * sentence from the two runs' counts and the law in use: a law with no stuck
 * mode (tau(0+) = 0, or regularised) has no stick entries to count. */
static void claim_zero_slip(ss_doc *d, const ss_params *sp, const ss_claim_case *p15,
                            const ss_claim_case *p17) {
  char t[1024], a[32], b[32], v1[300], v2[400];
  double roll = sp->v / sp->r;
  int modes = ss_friction_modes(sp);
  int sticks = p15->m.n_stick + p17->m.n_stick;
  double werr = fmax(p15->m.stick_w_err, p17->m.stick_w_err);
  int zero15 = p15->m.n_stick > 0 || goes_below(&p15->m, sp),
      zero17 = p17->m.n_stick > 0 || goes_below(&p17->m, sp);
  if (!modes)
    snprintf(t, sizeof t,
             "the %s law has no stuck mode (%s): no wheel sticks; zero slip, w = v/r, is %s",
             ss_law_get(sp)->name,
             ss_friction_label(sp)[0] == 'r' ? "the regularised treatment"
                                             : "tau(0+) = 0, it passes through zero slip",
             zero15 && zero17 ? "crossed in both runs"
             : zero15         ? "crossed at M0 = 15300 only"
             : zero17         ? "crossed at M0 = 17000 only"
                              : "never reached in either run (the wheels stay at or above v/r)");
  else if (sticks == 0)
    snprintf(t, sizeof t, "no wheel sticks in either run (0 stick entries at M0 = 15300 and "
                          "17000): zero slip, w = v/r, is %s",
             zero15 || zero17 ? "only passed through" : "never reached");
  else if (werr == 0)
    snprintf(t, sizeof t,
             "every one of the %d (M0 = 15300) and %d (M0 = 17000) stick entries happens at "
             "w = v/r, and a stuck wheel stays exactly at v/r",
             p15->m.n_stick, p17->m.n_stick);
  else
    snprintf(t, sizeof t,
             "every one of the %d (M0 = 15300) and %d (M0 = 17000) stick entries happens at "
             "w = v/r: |w - v/r| <= %.1e rad/s while stuck",
             p15->m.n_stick, p17->m.n_stick, werr);
  if (fabs(roll - 3.2) >= 5e-3)
    snprintf(v1, sizeof v1, "differs: with v = %g m/s and r = %g m zero slip is at w = v/r = "
                            "%.4g rad/s, not 3.2 (these parameters are not the paper's)",
             sp->v, sp->r, roll);
  else if (!zero15 && !zero17)
    snprintf(v1, sizeof v1, "not checked: zero slip is w = v/r = %.4g rad/s by construction, but "
                            "neither run reaches it", roll);
  else if (sticks > 0)
    snprintf(v1, sizeof v1, "confirmed, by construction: zero slip is w = v/r = %.4g rad/s, and "
                            "the stuck mode holds it", roll);
  else
    snprintf(v1, sizeof v1, "confirmed, by construction: zero slip is w = v/r = %.4g rad/s "
                            "(no wheel sticks there%s)", roll,
             modes ? "" : ": the law has no stuck mode");
  ss_doc_rowv(d, 0, 4, "1", "the relative wheel-rail speed becomes zero at 3.2 rad/s", t, v1);
  /* what holds a wheel at v/r in a run that does not go below it */
  const char *held15 = p15->m.n_stick > 0 ? "the stuck wheel is held at v/r"
                       : modes            ? "no wheel sticks, and none goes below v/r"
                                          : "the wheels stay at or above v/r";
  snprintf(t, sizeof t,
           "M0 = 15300: lowest wheel rate %s rad/s (%d passages through zero slip)%s%s; "
           "M0 = 17000: lowest %s rad/s, %d passages through zero into backward slip",
           num(p15->m.wmin_all, 6, a, sizeof a), p15->m.n_through,
           goes_below(&p15->m, sp) ? "" : ": ", goes_below(&p15->m, sp) ? "" : held15,
           num(p17->m.wmin_all, 4, b, sizeof b), p17->m.n_through);
  int b15 = goes_below(&p15->m, sp), b17 = goes_below(&p17->m, sp);
  const char *why15 = p15->m.n_stick > 0 ? "a wheel that sticks stays at v/r"
                      : modes            ? "no wheel goes below v/r"
                                         : "the wheels stay at or above v/r";
  if (b15 && b17)
    snprintf(v2, sizeof v2, "confirmed");
  else if (b17)
    snprintf(v2, sizeof v2, "not for M0 = 15300 (%s); yes for M0 = 17000", why15);
  else if (b15)
    snprintf(v2, sizeof v2, "yes for M0 = 15300; not for M0 = 17000 (lowest %s rad/s)",
             num(p17->m.wmin_all, 4, b, sizeof b));
  else
    snprintf(v2, sizeof v2, "not confirmed: neither run goes below v/r (lowest %s and %s rad/s)",
             num(p15->m.wmin_all, 4, a, sizeof a), num(p17->m.wmin_all, 4, b, sizeof b));
  ss_doc_rowv(d, 0, 4, "2", "the motion continues below 3.2 rad/s due to the inertia", t, v2);
}

/* Claim 3: the creep up to the characteristic's maximum. */
static void claim_creep(ss_doc *d, const ss_claim_case *p15) {
  char t[1024], a[32], b[32], c[32], v3[300];
  const ss_run_claims *m = &p15->m;
  if (!ss_friction_modes(&p15->run->p)) {
    snprintf(t, sizeof t, "the %s law has no stuck mode (%s): no wheel sticks or breaks away; "
                          "the curve's maximum is at w_M = %s rad/s",
             ss_law_get(&p15->run->p)->name,
             ss_friction_label(&p15->run->p)[0] == 'r' ? "the regularised treatment"
                                                       : "tau(0+) = 0",
             num(p15->w_M, 4, b, sizeof b));
    ss_doc_rowv(d, 0, 4, "3", "stick maintains itself up to 3.24 rad/s", t,
                "does not apply: there is no stick with this law");
    return;
  }
  if (m->episodes > 0)
    snprintf(t, sizeof t,
             "after each break-away the wheel creeps on the ascending branch, its slip tiny, for "
             "%s s on average (M0 = 15300, t > 5 s), until it passes the curve's maximum at "
             "w_M = %s rad/s; then the slip runs away (the friction torque peaks at w = %s rad/s)",
             num(m->creep_time, 3, a, sizeof a), num(p15->w_M, 4, b, sizeof b),
             num(m->w_at_peak_friction, 4, c, sizeof c));
  else
    snprintf(t, sizeof t,
             "no cycle: wheel 1 has no slip episode after a break-away (M0 = 15300, t > 5 s); "
             "the curve's maximum is at w_M = %s rad/s",
             num(p15->w_M, 4, b, sizeof b));
  if (m->episodes > 0 && m->creep_time > 0.01 && fabs(p15->w_M - 3.24) < 0.01)
    snprintf(v3, sizeof v3, "confirmed: a creep, not a stick, up to the maximum of the characteristic");
  else if (m->episodes > 0 && m->creep_time > 0.01)
    snprintf(v3, sizeof v3, "differs: a creep up to the maximum of the characteristic, which lies "
                            "at %.4g rad/s, not 3.24", p15->w_M);
  else if (m->episodes > 0 && m->creep_time > 0)
    snprintf(v3, sizeof v3, "partly: a creep of only %.3g s on average up to the maximum of the "
                            "characteristic at %.4g rad/s", m->creep_time, p15->w_M);
  else
    snprintf(v3, sizeof v3, "differs: no creep after the break-aways (%d slip episodes)",
             m->episodes);
  ss_doc_rowv(d, 0, 4, "3", "stick maintains itself up to 3.24 rad/s", t, v3);
}

/* Claim 4: the peak wheel rate of about 4.4 rad/s. */
static void claim_peak(ss_doc *d, int paper_case, const ss_claim_case *p15, const ss_claim_case *p17,
                       const ss_claim_case *preg) {
  char t[1024], a[32], b[32], rg[32], cmp[64], reg[200], v4[600];
  double rel = (p15->wmax_cycle - 4.4) / 4.4;
  if (isnan(rel)) snprintf(cmp, sizeof cmp, "no cycle at M0 = 15300 to compare with 4.4");
  else snprintf(cmp, sizeof cmp, "%+.1f%% from 4.4", 100 * rel);
  if (isnan(preg->wmax_cycle))
    snprintf(reg, sizeof reg, "The regularised law tanh(s/eps) tau, which has no stuck mode, "
                              "reaches no limit cycle (eps = 1e-4 m/s)");
  else
    snprintf(reg, sizeof reg, "The regularised law tanh(s/eps) tau, which has no stuck mode, "
                              "peaks at %s rad/s (eps = 1e-4 m/s) as well",
             num(preg->wmax_cycle, 4, rg, sizeof rg));
  snprintf(t, sizeof t, "peak of w1 on the limit cycle: %s rad/s (M0 = 15300), %s rad/s (M0 = 17000); %s. %s",
           num(p15->wmax_cycle, 4, a, sizeof a), num(p17->wmax_cycle, 4, b, sizeof b), cmp, reg);
  int reg_agrees = fabs(preg->wmax_cycle - p15->wmax_cycle) <= 0.01 * fabs(p15->wmax_cycle);
  if (isnan(rel))
    snprintf(v4, sizeof v4, "not checked: no limit cycle at M0 = 15300");
  else if (fabs(rel) < 0.03)
    snprintf(v4, sizeof v4, "confirmed (%+.1f%%)", 100 * rel);
  else if (paper_case && reg_agrees)
    snprintf(v4, sizeof v4,
             "differs by %.0f%%: not the stuck mode (the regularised law agrees); most likely the "
             "paper's coarse solver (a generic solver at loose tolerance passes through zero slip "
             "and peaks at 4.37 on a wrong cycle, see doc/studies.md, section 2), and 4.4 is read off "
             "a figure",
             100 * fabs(rel));
  else
    snprintf(v4, sizeof v4, "differs by %.0f%%%s%s", 100 * fabs(rel),
             reg_agrees ? ": not the stuck mode (the regularised law agrees)"
                        : "; the regularised law differs too",
             paper_case ? "" : "; these parameters are not the paper's");
  ss_doc_rowv(d, 0, 4, "4", "the wheel speed reaches a maximum of about 4.4 rad/s", t, v4);
}

/* Claims 5-7: the growth to a limit cycle, its convergence, the harmonic rotor. */
static void claim_cycle(ss_doc *d, const ss_claim_case *p15, const ss_claim_case *p17) {
  char t[1024], a[32], b[32], c[32], orb[160];
  if (p15->orb_ok)
    snprintf(orb, sizeof orb, "%s (period %s s, largest free multiplier %.3g)",
             p15->orb.stability == SS_STAB_STABLE ? "a stable periodic orbit"
                                                  : "an unstable periodic orbit",
             num(p15->orb.period, 6, c, sizeof c), p15->orb.mu_max);
  else
    snprintf(orb, sizeof orb, "no periodic orbit (no cycle)");
  if (p15->m.n_ranges > 0)
    snprintf(t, sizeof t,
             "range of w1 over the first cycle %s rad/s, over the last %s rad/s (M0 = 15300); "
             "shooting finds %s",
             num(p15->m.amp_first, 4, a, sizeof a), num(p15->m.amp_last, 4, b, sizeof b), orb);
  else
    snprintf(t, sizeof t, "no cycle: wheel 1 sticks fewer than three times (M0 = 15300); "
                          "shooting finds %s", orb);
  int converged = p15->orb_ok && p15->orb.stability == SS_STAB_STABLE;
  const char *v5 = !converged ? "not confirmed: no converged cycle"
                   : p15->m.amp_first < 0.95 * p15->m.amp_last
                       ? "confirmed"
                       : "partly: the cycle is reached within its first period, without a visible growth";
  ss_doc_rowv(d, 0, 4, "5", "the amplitudes increase and reach a limit cycle (Figs 9, 10)", t, v5);
  int conv = !isnan(p15->m.t_conv) && !isnan(p17->m.t_conv);
  if (conv)
    snprintf(t, sizeof t,
             "every later cycle's w1 range within 1%% of the final one from t = %s s (M0 = 15300) "
             "and from t = %s s (M0 = 17000)",
             num(p15->m.t_conv, 2, a, sizeof a), num(p17->m.t_conv, 2, b, sizeof b));
  else
    snprintf(t, sizeof t, "no cycle: wheel 1 sticks fewer than three times at M0 = %s, so the "
                          "convergence is not measured",
             isnan(p15->m.t_conv) && isnan(p17->m.t_conv) ? "15300 and 17000 Nm"
             : isnan(p15->m.t_conv)                       ? "15300 Nm"
                                                          : "17000 Nm");
  ss_doc_rowv(d, 0, 4, "6", "with a larger M0 the motion stabilises faster", t,
           !conv ? "not checked: no cycle"
           : p17->m.t_conv < p15->m.t_conv ? "confirmed" : "not confirmed");
  double share = p15->m.wr.share;
  if (isnan(share))
    snprintf(t, sizeof t, "no cycle at M0 = 15300: the harmonic content of the rotor rate was "
                          "not measured");
  else
    snprintf(t, sizeof t, "%.0f%% of the variance of the rotor rate on the limit cycle is in its fundamental",
             100 * share);
  ss_doc_rowv(d, 0, 4, "7", "the motor shaft motion is approximately harmonic (Fig. 8)", t,
           isnan(share) ? "not checked: no limit cycle at M0 = 15300"
           : share > 0.9 ? "confirmed" : "partly");
}

/* Claim 8, along the session's sweep: where the steady state loses (and
 * regains) stability, and above which value no attractor sticks any more. */
static void claim_sweep(ss_doc *d, const ss_report_input *in) {
  char t[1024];
  if (in->nbound <= 0) {
    ss_doc_rowv(d, 0, 4, "8", "for larger M0 stick-slip may not take place (self-vibrations)",
             "not checked: this session ran no sweep with a stability boundary", "-");
    return;
  }
  const ss_boundary *lose = NULL, *regain = NULL;
  for (int i = 0; i < in->nbound; i++) {
    /* the loss of the last stable state: not a state that loses stability
     * while another stays stable beside it */
    if (in->bound[i].destabilising && in->bound[i].other_stable < 0 && !lose)
      lose = &in->bound[i];
    if (!in->bound[i].destabilising && lose && !regain) regain = &in->bound[i];
  }
  double no_stick_from = NAN, xmax = -INFINITY;
  int above = 0;
  if (in->sweep && lose)
    for (size_t i = 0; i < in->sweep->count; i++) {
      const ss_sweep_point *pt = &in->sweep->pts[i];
      if (!pt->done || pt->sim_status != SS_OK || pt->x1 <= lose->x) continue;
      above++;
      xmax = fmax(xmax, pt->x1);
      int sticks = pt->stick_frac[0] + pt->stick_frac[1] > SSI_STICK_NEGLIGIBLE;
      if (sticks) no_stick_from = NAN;
      else if (isnan(no_stick_from)) no_stick_from = pt->x1;
    }
  const char *name = lose ? lose->param->name : in->bound[0].param->name;
  char r2[160] = "";
  if (regain) snprintf(r2, sizeof r2, "; it is stable again above %s = %.1f", name, regain->x);
  if (!lose) {
    snprintf(t, sizeof t, "the sweep found no loss of stability");
  } else if (above == 0) {
    snprintf(t, sizeof t, "the steady state loses stability at %s = %.1f (%.1f Hz mode)%s; the sweep ran no transients above it",
             name, lose->x, lose->freq, r2);
  } else if (!isnan(no_stick_from)) {
    snprintf(t, sizeof t,
             "the steady state loses stability at %s = %.1f (%.1f Hz mode); above it the "
             "attractors of the sweep stick-slip, from %s = %.0f on they oscillate without "
             "sticking (less than 0.1%% of the time stuck)%s",
             name, lose->x, lose->freq, name, no_stick_from, r2);
  } else {
    snprintf(t, sizeof t,
             "the steady state loses stability at %s = %.1f (%.1f Hz mode); every attractor of "
             "the sweep above it, up to %.0f, still sticks%s",
             name, lose->x, lose->freq, xmax, r2);
  }
  ss_doc_rowv(d, 0, 4, "8", "for larger M0 stick-slip may not take place (self-vibrations)", t,
           !lose || above == 0 ? "not checked above the boundary"
           : !isnan(no_stick_from) ? "confirmed: self-vibrations without stick at large M0"
                                   : "not confirmed in the range swept");
}

void ss_report_claims(ss_doc *d, const ss_report_input *in) {
  const ss_params *sp = in->p;
  const ss_claim_case *p15 = &in->claims->p15, *p17 = &in->claims->p17, *preg = &in->claims->preg;
  ss_doc_h(d, 2, "3. The paper's claims (section 3) checked against the simulation");
  ss_doc_p(d, "Each claim of the paper's section 3 is checked on fresh 10 s transients from the "
           "paper's start (eq 19) with M0 = 15300 Nm (Figs 6-10) and M0 = 17000 Nm (Fig. 11), "
           "every other parameter as in section 1, exact stick/slip.");
  ss_doc_rowv(d, 1, 4, "#", "the paper says", "the simulation gives", "verdict");
  claim_zero_slip(d, sp, p15, p17);
  claim_creep(d, p15);
  claim_peak(d, ss_characteristic_is_paper_case(sp), p15, p17, preg);
  claim_cycle(d, p15, p17);
  claim_sweep(d, in);
  ss_doc_table_end(d);
}
