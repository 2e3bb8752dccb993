/* The report's sections on the session's state and results: the parameters
 * (section 1), the steady states (4), the limit cycles, stability boundaries
 * and fatigue (5), the figures (6) and the model (7). */
#include <math.h>
#include <string.h>

#include "report_internal.h"

#define num ssi_report_num

/* Whether name is one of the space-separated words of list. */
static int word_in(const char *list, const char *name) {
  size_t n = strlen(name);
  for (const char *w = list; w && *w;) {
    size_t k = strcspn(w, " ");
    if (k == n && !strncmp(w, name, n)) return 1;
    w += k + strspn(w + k, " ");
  }
  return 0;
}

/* Whether the parameter table lists pi: every entry but the parameters of a
 * friction law not in use and the controller's gains without a controller. */
static int param_listed(const ss_params *p, const ss_param_info *pi) {
  const ss_law *law = ss_law_get(p);
  if (!strcmp(pi->group, "control") && strcmp(pi->name, "control") &&
      (int)p->control == SS_CONTROL_NONE)
    return 0;
  /* the dampers, not in the paper, when the drive has them */
  if ((!strcmp(pi->name, "c1") || !strcmp(pi->name, "cr")) && !p->c1 && !p->cr) return 0;
  if (word_in(law->params, pi->name)) return 1;
  for (unsigned long i = 0; ss_law_at(i); i++)
    if (word_in(ss_law_at(i)->params, pi->name)) return 0;
  return 1;
}

void ss_report_parameters(ss_doc *d, const ss_report_input *in) {
  const ss_params *sp = in->p;
  ss_doc_h(d, 2, "1. Parameters");
  ss_doc_p(d, "Values used for everything computed in this session (SI units). Values that differ "
           "from the paper's (eqs 11, 16, 18, 19) are marked with *. The initial rates 'rolling' "
           "are v/r for the wheels and u v/r for the rotor (paper eq 19: 3.2 and 11.68 rad/s). "
           "Listed are the parameters of the friction law in use (%s)%s.",
        ss_law_get(sp)->name,
        (int)sp->control == SS_CONTROL_NONE ? ", not the controller's gains (control none)"
                                             : " and the controller's gains");
  ss_doc_rowv(d, 1, 5, "name", "value", "unit", "paper / default", "meaning");
  ss_params def;
  ss_params_default(&def);
  for (size_t i = 0; i < ss_param_count(); i++) {
    const ss_param_info *pi = ss_param_at(i);
    if (!param_listed(sp, pi)) continue;
    char v[48], dv[40], name[48];
    double x = ss_param_get(sp, pi), dx = ss_param_get(&def, pi);
    int changed = !(x == dx || (isnan(x) && isnan(dx)));
    ss_param_format(pi, x, v, sizeof v);
    ss_param_format(pi, dx, dv, sizeof dv);
    snprintf(name, sizeof name, "%s%s", pi->name, changed ? " *" : "");
    ss_doc_rowv(d, 0, 5, name, v, pi->unit, dv, pi->desc);
  }
  ss_doc_table_end(d);
}

/* One table of states and one of their eigenvalues, for parameters p. */
static void equilibria_tables(ss_doc *d, const ss_params *p, const ss_equilibria *eq) {
  char a[32], b[32], c[32], f[32], g[32];
  ss_doc_p(d, "M0 = %s Nm, Km = %s Nms/rad: %d steady state%s.", num(p->M0, -1, a, sizeof a),
        num(p->Km, -1, b, sizeof b), eq->n, eq->n == 1 ? "" : "s");
  if (eq->n == 0) return;
  static const char *kinds[] = {"?", "sliding forward", "sliding backward", "stuck (pure rolling)"};
  static const char *branches[] = {"-", "flat zone", "ascending", "descending"};
  ss_doc_rowv(d, 1, 7, "state", "kind, branch", "slip s [m/s]", "wheel rate [rad/s]",
           "friction torque [Nm]", "largest real part [1/s]", "verdict");
  for (int i = 0; i < eq->n; i++) {
    const ss_equilibrium *q = &eq->eq[i];
    char kind[64], idx[16];
    snprintf(idx, sizeof idx, "%d", i + 1);
    snprintf(kind, sizeof kind, "%s, %s", kinds[q->kind & 3], branches[q->branch & 3]);
    ss_doc_rowv(d, 0, 7, idx, kind, num(q->s, 6, a, sizeof a), num(q->w, 5, b, sizeof b),
             num(q->Mt, 0, c, sizeof c), num(q->max_re, 3, f, sizeof f),
             q->stable ? "stable" : "unstable");
  }
  ss_doc_table_end(d);
  ss_doc_rowv(d, 1, 5, "state", "mode", "eigenvalue [1/s]", "frequency [Hz]", "damping ratio");
  for (int i = 0; i < eq->n; i++)
    for (int k = 0; k < eq->eq[i].neig; k++) {
      const ss_eigen *ev = &eq->eq[i].eig[k];
      char st[16], md[16], z[48];
      snprintf(st, sizeof st, "%d", i + 1);
      snprintf(md, sizeof md, "%d", k + 1);
      snprintf(z, sizeof z, "%.4g %+.4g i", ev->re, ev->im);
      ss_doc_rowv(d, 0, 5, st, md, z, num(ev->freq, 2, g, sizeof g), num(ev->zeta, 4, f, sizeof f));
    }
  ss_doc_table_end(d);
}

void ss_report_equilibria(ss_doc *d, const ss_report_input *in) {
  ss_doc_h(d, 2, "4. Steady rolling states and their stability");
  ss_doc_p(d, "Both wheels at the same slip, where the motor line (u/2)(M0 + Km u (w - v/r)) meets "
           "the friction torque. Stability from the eigenvalues of the drive linearised in "
           "relative coordinates (two twists, three rates); a negative damping ratio is a mode "
           "that grows.");
  double cases[3] = {15300, 17000, NAN};
  if (in->eq_p && in->eq_p->M0 != 15300 && in->eq_p->M0 != 17000) cases[2] = in->eq_p->M0;
  for (int c = 0; c < 3; c++) {
    if (isnan(cases[c])) continue;
    ss_params p = *in->p;
    p.M0 = cases[c];
    ss_equilibria eq;
    ss_error e;
    if (c == 2) p = *in->eq_p;
    if (ss_equilibria_find(&p, NULL, &eq, &e) != SS_OK) {
      ss_doc_p(d, "M0 = %g Nm: the steady states could not be computed: %s", p.M0, e.msg);
      continue;
    }
    equilibria_tables(d, &p, &eq);
  }
}

static void orbit_row(ss_doc *d, const char *lab, const ss_orbit *y) {
  char a[32], b[32], c[32], e[32], f[32], m[32];
  const ss_orbit_series *ms = ss_orbit_series_find(y, "Mshaft");
  snprintf(e, sizeof e, "%.1f%%", 100 * y->stick_frac[0]);
  snprintf(f, sizeof f, "%.1f%%", 100 * y->stick_frac[1]);
  snprintf(m, sizeof m, "%.4g", y->mu_max);
  ss_doc_rowv(d, 0, 8, lab, num(y->period, 6, a, sizeof a), num(y->freq, 3, b, sizeof b),
           y->stability == SS_STAB_STABLE ? "stable" : y->stability == SS_STAB_UNSTABLE ? "UNSTABLE"
                                                                                   : "not hyperbolic",
           m, e, f, ms ? num(ms->max - ms->min, 0, c, sizeof c) : "-");
}

/* The axle's fatigue on each claim run's limit cycle. */
static void cycles_fatigue(ss_doc *d, const ss_claim_case *const cc[2]) {
  ss_sn_curve sn;
  ss_sn_curve_default(&sn);
  double d_axle = cbrt(16 / (M_PI * sn.stress_per_unit));
  ss_doc_p(d, "Fatigue of the axle in sustained stick-slip, from the exact turning points of one "
           "period of each limit cycle (rainflow per ASTM E1049, Miner's rule; shear stress 16 M/(pi d^3) in a solid axle "
           "of d = %.2f m; S-N curve N = %.0e (%.0f MPa / S)^%.0f, the IIW shear curve, without "
           "an endurance limit: a placeholder for a real axle's data):",
        d_axle, sn.N_ref, sn.S_ref / 1e6, sn.k);
  ss_doc_rowv(d, 1, 5, "case", "axle torque range [Nm]", "largest stress range [MPa]",
           "damage per second", "life in sustained stick-slip [h]");
  for (int i = 0; i < 2; i++) {
    char lab[32], x[32], y[32], z[32], w[32];
    snprintf(lab, sizeof lab, "M0 = %.0f Nm", cc[i]->M0);
    const ss_orbit_series *ms = cc[i]->orb_ok ? ss_orbit_series_find(&cc[i]->orb, "Mshaft") : NULL;
    if (!cc[i]->dmg_ok || !ms) {
      ss_doc_rowv(d, 0, 5, lab, "-", "-", "-", "-");
      continue;
    }
    snprintf(z, sizeof z, "%.3g", cc[i]->dmg.per_second);
    ss_doc_rowv(d, 0, 5, lab, num(ms->max - ms->min, 0, x, sizeof x),
             num(cc[i]->dmg.S_max / 1e6, 1, y, sizeof y), z, num(cc[i]->dmg.life_h, 0, w, sizeof w));
  }
  ss_doc_table_end(d);
}

void ss_report_cycles(ss_doc *d, const ss_report_input *in) {
  ss_doc_h(d, 2, "5. Limit cycles, stability boundary and shaft fatigue");
  char a[32], b[32], c[32];
  ss_doc_p(d, "Periodic orbits computed by Newton shooting on a Poincare section (a stick entry of "
           "wheel 1, where the state is exactly known), started from the end of each 10 s run. "
           "Their stability comes from the Floquet multipliers: the eigenvalues of the monodromy "
           "matrix, built from the variational equations along each smooth segment and a "
           "saltation matrix at every event (stick, break-away, arming restart, reversal), in the "
           "coordinates with the rigid-body rotation removed. One multiplier is the trivial 1 "
           "along the orbit; each stuck phase contributes exact zeros (the stuck wheel's rate is "
           "forgotten); the cycle is stable when the others lie inside the unit circle. Extremes "
           "and the axle torque range are located on the integrator's dense output, independent "
           "of the output step.");
  ss_doc_rowv(d, 1, 8, "case", "period [s]", "frequency [Hz]", "stability", "largest free |mu|",
           "wheel 1 stuck", "wheel 2 stuck", "axle torque range [Nm]");
  const ss_claim_case *cc[2] = {&in->claims->p15, &in->claims->p17};
  for (int i = 0; i < 2; i++) {
    char lab[64];
    snprintf(lab, sizeof lab, "M0 = %.0f Nm", cc[i]->M0);
    if (!cc[i]->orb_ok) {
      ss_doc_rowv(d, 0, 8, lab, "-", "-", "no cycle", "-", "-", "-", "-");
      continue;
    }
    orbit_row(d, lab, &cc[i]->orb);
  }
  for (int i = 0; i < in->ncycles; i++) {
    const ss_orbit *y = in->cycles[i].orb;
    double m0 = in->cycles[i].p->M0;
    int same = memcmp(&in->cycles[i].p->Km, &in->p->Km, sizeof in->p->Km) == 0 &&
               (m0 == 15300 || m0 == 17000);
    if (y->verdict != SS_ORBIT_CYCLE || same) continue; /* the fresh runs above show these */
    char lab[96];
    snprintf(lab, sizeof lab, "%s (session)", in->cycles[i].label);
    orbit_row(d, lab, y);
  }
  ss_doc_table_end(d);
  if (in->nbound > 0) {
    ss_doc_p(d, "Stability boundaries found by the session's sweep (where the largest real part of "
             "a steady state's eigenvalues crosses zero while the number of states stays the "
             "same, by bisection; a change in the number of states is a fold, not listed here):");
    ss_doc_rowv(d, 1, 6, "parameter", "unit", "value", "tolerance", "mode frequency [Hz]", "as it increases");
    for (int i = 0; i < in->nbound; i++) {
      const ss_boundary *bd = &in->bound[i];
      snprintf(a, sizeof a, "%.2f", bd->x);
      snprintf(b, sizeof b, "%.2g", bd->tol);
      ss_doc_rowv(d, 0, 6, bd->param ? bd->param->name : "?", bd->param ? bd->param->unit : "", a, b,
               num(bd->freq, 2, c, sizeof c),
               bd->destabilising ? "loses stability" : "becomes stable");
    }
    ss_doc_table_end(d);
  } else {
    ss_doc_p(d, "No stability boundary was computed in this session (command sweep).");
  }
  cycles_fatigue(d, cc);
  const ss_report_fatigue *fat = in->fatigue;
  if (fat) {
    const ss_damage *dm = &fat->damage;
    char t0[32], t1[32], nref[32], sref[32], k[32], per[32], life[32], smax[32], ncyc[32];
    snprintf(per, sizeof per, "%.3g", dm->per_second);
    ss_doc_p(d,
          "The session's own estimate (command fatigue): rainflow counting of %s over t = %s .. %s s%s, "
          "Miner's rule with the S-N curve N = %s (%s MPa / S)^%s (a placeholder for a real "
          "axle's data). Damage %s per second of operation: the axle would reach Miner sum 1 "
          "after %s hours of sustained stick-slip; largest stress range %s MPa, %s cycles counted.",
          fat->series, num(fat->t0, 3, t0, sizeof t0), num(fat->t1, 3, t1, sizeof t1),
          fat->periodic ? " (one period of the limit cycle)" : "",
          num(fat->sn.N_ref, -1, nref, sizeof nref),
          num(fat->sn.S_ref / 1e6, -1, sref, sizeof sref), num(fat->sn.k, -1, k, sizeof k),
          per, num(dm->life_h, 0, life, sizeof life), num(dm->S_max / 1e6, 1, smax, sizeof smax),
          num(dm->cycles, 1, ncyc, sizeof ncyc));
  } else {
    ss_doc_p(d, "The session computed no fatigue estimate of its own (command fatigue).");
  }
}

void ss_report_figures(ss_doc *d, const ss_report_input *in) {
  ss_doc_h(d, 2, "6. Figures");
  if (in->nfig <= 0) {
    ss_doc_p(d, "No figure was written in this session (command plot).");
    return;
  }
  for (int i = 0; i < in->nfig; i++)
    ss_doc_figure(d, i + 1, in->figs[i].path, in->figs[i].caption, in->figs[i].preview,
                  in->figs[i].preview_len, in->base);
}

/* The integrators that ran, from the session's method: the transients' (the
 * regularised treatment's always CVODE's BDF), and CVODE's BDF for what needs
 * the variational equations. */
static const char *method_words(const ss_params *p) {
  if ((int)p->method == SS_METHOD_RADAU)
    return "the transients by the Radau IIA method (3 stages, order 5), restarted at every "
           "switch, those of the regularised treatment by SUNDIALS CVODE's BDF; the periodic "
           "orbits, their multipliers and the branches by CVODE's BDF with the variational "
           "equations";
  return "the transients by SUNDIALS CVODE's BDF, restarted at every switch; the periodic "
         "orbits, their multipliers and the branches by CVODE's BDF with the variational "
         "equations";
}

void ss_report_model(ss_doc *d, const ss_report_input *in) {
  const ss_params *sp = in->p;
  ss_doc_h(d, 2, "7. The model and where it departs from the paper");
  ss_characteristic ch;
  ss_error e;
  double tau_max = ss_characteristic_compute(sp, SS_CHAR_EXACT, NULL, &ch, &e) == SS_OK
                       ? ch.tau_M
                       : NAN;
  if (ss_law_get(sp) != ss_law_at(SS_LAW_PAPER)) { /* another law of friction.h */
    char law[400];
    ss_law_get(sp)->describe(sp, law, sizeof law);
    ss_doc_p(d, "Friction law: not the paper's eq 10 but %s (%s); treatment at zero slip: %s%s. The "
             "paper's claims above are checked with it, so they test that law, not the paper.",
          ss_law_get(sp)->title, law, ss_friction_label(sp),
          ss_friction_modes(sp) ? " (a stuck mode per wheel)"
                                   : " (the law passes through zero slip: no wheel sticks)");
  } else {
  ss_doc_p(d, "Friction law (eq 10, 11): tau(s) = tau0 + a (s - b)^alpha exp(-c s^beta) for slip "
           "s = r w - v >= b, tau = tau0 below b (the paper leaves 0 <= s < b undefined), odd "
           "below zero. At zero slip the law is set-valued: a wheel sticks while the torque that "
           "holds it stays inside +/- r Q tau(0+) and breaks away when it leaves that band; this "
           "is simulated exactly with a stuck mode per wheel (%s). The infinite slope of "
           "(s - b)^alpha at b is removed by a C1 blend over [b, b + delta], delta = %g m/s%s",
        method_words(sp), sp->delta,
        ss_characteristic_is_paper_case(sp)
            ? ", without visible effect (in the paper's case the peak wheel speed changes by 3e-7 "
              "relative between delta = 3e-9 and 1e-6 m/s)."
            : ".");
  ss_doc_p(d, "What a stuck wheel can hold: the static bound is tau(0+) r Q = %.0f Nm (tau0 = %g; "
           "the paper's eq 10 has 0.1), only %.0f%% of the adhesion maximum. While a wheel is stuck it carries at most "
           "that torque; the rest of the cycle's traction comes from the creep on the ascending "
           "branch, where the friction rises to the maximum within a few hundredths of a m/s of "
           "slip. This follows from the paper's law, not from the simulation.",
        sp->r * sp->Q * ss_tau_static(sp), ss_tau_static(sp),
        100 * ss_tau_static(sp) / tau_max);
  }
  ss_doc_p(d, "Equations of motion (eq 15): the paper prints the gear term of the second equation as "
           "kr u (phi2 - phir), which is dimensionally inconsistent with the third and makes the "
           "solution blow up; the model uses kr u (u phi2 - phir), derived from the elastic energy "
           "k1 (phi1 - phi2)^2/2 + kr (phir - u phi2)^2/2. Energy is conserved to the solver's "
           "accuracy through every stick phase (motor work minus friction work equals the change "
           "of kinetic plus elastic energy to 1e-9 relative at rtol 1e-10).");
  if (ss_law_get(sp) != ss_law_at(SS_LAW_PAPER))
    ss_doc_p(d, "Integrators: %s.", method_words(sp));
  ss_doc_p(d, "Solver: rtol %g, atol %g, output step %g s; friction treatment %s.", sp->rtol,
        sp->atol, sp->dt, ss_friction_label(sp));
}
