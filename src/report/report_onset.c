/* The report's sections beyond the paper: where stick-slip really starts
 * (the Hopf point, the stick-slip branch, the onset over Km), the coexisting
 * attractors, and the adhesion controller the paper proposes. */
#include <math.h>
#include <string.h>

#include "report_internal.h"

#define num ssi_report_num

/* The onset as curves over Km: the session's branch onset when it was run for
 * these parameters, with the row of the branch above (lamH, ns, fold at the
 * session's Km) in its place when the onset has none there. */
/* The curves of branch onset ... curves: their extents, ends and named points, and the chart
 * (the figure plot onset drew from them, when the session wrote one). */
static void onset_chart_text(ss_doc *d, const ss_report_input *in, const ss_onset_chart *C) {
  for (int k = 0; k < 2; k++) {
    const ss_c2c_curve *c = k ? &C->ns : &C->lpc;
    const char *nm = k ? "The Neimark-Sacker curve (where the stick-slip cycles become stable)"
                       : "The fold curve of the cycles (where the unstable cycles end)";
    if (!(k ? C->have_ns : C->have_lpc)) {
      ss_doc_p(d, "%s was not computed: %s.", nm, k ? C->why_ns : C->why_lpc);
      continue;
    }
    ss_sbuf b = SS_SBUF_INIT;
    ss_sb_printf(&b, "%s: %zu points from Km = %.0f (M0 = %.1f Nm) to Km = %.0f (M0 = %.1f Nm), "
                 "ends: %s, %s", nm, c->n, c->pt[0].x2, c->pt[0].x1, c->pt[c->n - 1].x2,
                 c->pt[c->n - 1].x1, ss_c2c_end_name(c->end[0]), ss_c2c_end_name(c->end[1]));
    int nev = 0;
    for (int i = 0; i < c->nspecial; i++) {
      if (c->special[i].kind == SS_C2S_EVENTS) nev++;
      else ss_sb_printf(&b, "; %s", c->special[i].what);
    }
    if (nev)
      ss_sb_printf(&b, "; the event sequence of its cycles changes %d time%s along it (a stick "
                   "phase or an event appears or vanishes; the curve goes on through)", nev,
                   nev == 1 ? "" : "s");
    ss_doc_p(d, "%s.", ss_sb_str(&b) ? ss_sb_str(&b) : "");
    ss_sb_free(&b);
  }
  if (!isnan(C->r1_x2))
    ss_doc_p(d, "Beyond Km = %.0f Nms/rad, where the Neimark-Sacker curve ends on the fold curve "
             "(a 1:1 resonance), the stable stick-slip cycles begin at the fold itself.", C->r1_x2);
  static const char pre[] = "Onset of stick-slip in M0 over Km as continued curves";
  for (int i = 0; i < in->nfig; i++)
    if (in->figs[i].caption && strncmp(in->figs[i].caption, pre, sizeof pre - 1) == 0) {
      ss_doc_figure(d, i + 1, in->figs[i].path, in->figs[i].caption, in->figs[i].preview,
                    in->figs[i].preview_len, in->base);
      return;
    }
  ss_doc_p(d, "(plot onset draws these curves with the band and the tangent construction's M0.)");
}

static void onset_over_km(ss_doc *d, const ss_report_input *in, double lamH, int sub, double ns,
                          double fold) {
  const ss_param_info *pm = ss_param_find("M0"), *pk = ss_param_find("Km");
  const ss_params *sp = in->p;
  const ss_onset *O = NULL;
  if (in->onset && in->onset_p && in->onset->p1 == pm && in->onset->p2 == pk) {
    ss_params q = *in->onset_p;
    q.M0 = sp->M0, q.Km = sp->Km;
    if (memcmp(&q, sp, sizeof q) == 0) O = in->onset;
  }
  if (!O) {
    ss_doc_p(d, "The same over the motor line's slope Km was not computed in this session "
             "(branch onset M0 Km FROM TO N computes the Hopf point, the lowest stable stick-slip "
             "cycle, the fold of cycles and the band as curves over Km; plot onset draws them).");
    return;
  }
  ss_characteristic ch;
  ss_error e;
  double tM0 = ss_characteristic_compute(sp, SS_CHAR_EXACT, NULL, &ch, &e) == SS_OK ? ch.M0 : NAN;
  const ss_onset_chart *C = in->onset_chart;
  if (C)
    ss_doc_p(d, "The same over the motor line's slope Km, as curves (branch onset ... curves of "
             "this session): the Hopf curve of the steady state, and the fold and Neimark-Sacker "
             "points of the stick-slip cycles continued in (M0, Km) from the branch at Km = %.0f "
             "Nms/rad, each by Newton with pseudo-arclength on the section map (the fixed point "
             "and the multiplier at +1 or the complex pair on the unit circle); each row is the "
             "point of each curve at its Km, not a branch of its own:", C->start2);
  else
    ss_doc_p(d, "The same over the motor line's slope Km (for each Km, the Hopf point and the branch of "
             "cycles born there, continued until it is back above the Hopf point; each value is "
             "located on its own branch; branch onset of this session):");
  ss_doc_rowv(d, 1, 9, "Km [Nms/rad]", "Hopf point [Nm]", "Hopf", "stable stick-slip from [Nm]",
           "fold of cycles [Nm]", "band [Nm]", "tangent construction [Nm]",
           "stable without stick [Nm]", "stick-slip begins");
  /* a row of the onset at the session's Km (the grid's -12000 + 2000 may be
   * -10000 to roundoff) makes the branch's own row a duplicate */
  int row_here = 0, has_km = 0;
  for (int i = 0; i < O->n; i++)
    has_km |= fabs(O->pt[i].x2 - sp->Km) <= 1e-9 * fmax(1, fabs(sp->Km));
  for (int i = 0; i <= O->n; i++) {
    /* the session's Km in its place among the rows (from the branch above) */
    int here = !row_here && !isnan(lamH) && (i == O->n || O->pt[i].x2 > sp->Km) &&
               !has_km;
    char a[32], b[32], c[32], f[32], g[32], t[32];
    if (here) {
      row_here = 1;
      ss_doc_rowv(d, 0, 9, num(sp->Km, 0, a, sizeof a), num(lamH, 2, b, sizeof b),
               sub == 1 ? "subcritical" : sub == 0 ? "supercritical" : "?",
               num(ns, 1, c, sizeof c), num(fold, 1, f, sizeof f),
               num(isnan(ns) ? NAN : lamH - ns, 0, g, sizeof g), num(tM0, 1, t, sizeof t), "-",
               isnan(ns) ? "-" : ss_onset_kind_name(SS_ONSET_CYCLE));
    }
    if (i == O->n) break;
    const ss_onset_point *r = &O->pt[i];
    char w[64];
    if (isnan(r->slide_lo)) snprintf(w, sizeof w, "-");
    else snprintf(w, sizeof w, "%.1f .. %.1f", r->slide_lo, r->slide_hi);
    ss_doc_rowv(d, 0, 9, num(r->x2, 0, a, sizeof a), num(r->hopf, 2, b, sizeof b),
             r->status != SS_OK ? "-" : r->subcritical == 1 ? "subcritical"
                                      : r->subcritical == 0 ? "supercritical"
                                                            : "?",
             num(r->stick_min, 1, c, sizeof c), num(r->fold, 1, f, sizeof f),
             num(r->band, 0, g, sizeof g), num(tM0, 1, t, sizeof t), w,
             r->status != SS_OK ? "-" : ss_onset_kind_name(r->onset));
  }
  ss_doc_table_end(d);
  /* each row in words where stick-slip does not simply begin as the branch's stable cycle */
  for (int i = 0; i < O->n; i++) {
    const ss_onset_point *r = &O->pt[i];
    if (r->status == SS_OK && r->onset == SS_ONSET_CYCLE && isnan(r->slide_lo)) continue;
    char text[1400];
    ss_onset_describe(r, O->p1, text, sizeof text);
    ss_doc_p(d, "At Km = %.0f Nms/rad: %s.", r->x2, text);
  }
  if (C) onset_chart_text(d, in, C);
  ss_doc_p(d, "For a design this means: the tangent construction's M0 = 2 m_R/u does not depend on Km "
           "and the Hopf point moves only slowly with it, but the lowest torque at which a stable "
           "stick-slip cycle exists moves fast: a weaker motor line (Km closer to zero) widens the "
           "hysteresis band to thousands of Nm (stick-slip that has started survives far below "
           "both linear limits), a stiffer one narrows it and can close it (where the band is "
           "negative the stable stick-slip cycles begin only above the Hopf point). A safe limit "
           "of the motor torque is the lower of the Hopf point and the stable-cycle onset at the "
           "drive's own Km, with its margin taken from the band; the linear criteria alone are "
           "safe only where the band is closed (plot onset draws these curves; branch onset "
           "computes them for any range).");
}

/* Where stick-slip really starts along M0: the Hopf point of the steady
 * state and its criticality, the 40 Hz stick-slip branch of M0 = 17000 Nm
 * followed down to where it loses stability and where it ends. */
void ss_report_onset(ss_doc *d, const ss_report_input *in) {
  ss_doc_h(d, 3, "Where stick-slip really starts (along M0)");
  ss_params p = *in->p;
  const ss_param_info *pm = ss_param_find("M0");
  ss_boundary hb;
  ss_error e;
  double lo = fmax(1000, 0.6 * p.M0), hi = 1.4 * p.M0;
  if (ss_params_need_plain(&p, "The onset of stick-slip", &e)) {
    ss_doc_p(d, "Not computed: %s.", e.msg);
    return;
  }
  if (ss_stability_boundary(&p, pm, lo, hi, 1e-3, SS_TRACK_LARGEST_SLIP, NULL, &hb, &e) != SS_OK) {
    ss_doc_p(d, "Not computed for these parameters: no loss of stability of the steady state between "
             "M0 = %.0f and %.0f Nm (%s).", lo, hi, e.msg);
    return;
  }
  double lamH = hb.x;
  ss_orbit small;
  double lam_small = NAN;
  int sub = -1;
  if (ss_orbit_from_hopf(&p, pm, lamH, -2, in->stop, &small, &lam_small, &sub, &e) != SS_OK) sub = -1;
  ss_orbit_free(&small);
  ss_params q = p;
  q.M0 = fmax(17000, lamH + 1500);
  ss_orbit big;
  ss_cycle_branch b;
  memset(&b, 0, sizeof b);
  int have_b = 0;
  if (ss_orbit_find(&q, NULL, NULL, in->stop, &big, &e) == SS_OK && big.verdict == SS_ORBIT_CYCLE) {
    ss_cycle_branch_opts bo;
    ss_cycle_branch_opts_default(&bo);
    bo.max_points = 80;
    have_b = ss_cycle_continue(&q, pm, lamH - 3000, &big, &bo, in->stop, &b, &e) == SS_OK;
  }
  ss_orbit_free(&big);
  double ns = NAN, fold = NAN, fold_T = NAN;
  for (int i = 0; have_b && i < b.nspecial; i++) {
    if (b.special[i].kind == SS_CP_NS && b.special[i].lambda < lamH && isnan(ns))
      ns = b.special[i].lambda;
    if (b.special[i].kind == SS_CP_FOLD && isnan(fold))
      fold = b.special[i].lambda, fold_T = b.special[i].period;
  }
  ss_doc_p(d, "The steady state loses stability at M0 = %.2f Nm (Hopf point, %.2f Hz), below the "
           "tangent construction's %s. %s",
        lamH, hb.freq, "M0 = 2 m_R/u (section 2)",
        sub == 1 ? "The Hopf point is subcritical: just below it an unstable small cycle (found "
                   "by shooting from the critical eigenvector) surrounds the stable steady "
                   "state; it is the edge of the steady state's basin, and it shrinks to zero "
                   "at the Hopf point."
        : sub == 0 ? "The Hopf point is supercritical: a small stable cycle grows beyond it."
                   : "Its criticality was not determined (no small cycle found beside it).");
  if (have_b) {
    char a[64], c[64];
    snprintf(a, sizeof a, "%.1f", ns);
    snprintf(c, sizeof c, "%.1f", fold);
    char st[96];
    if (b.n)
      snprintf(st, sizeof st, "wheel 1 sticks %d, wheel 2 %d time%s a period, %.1f Hz",
               b.pt[0].nstick[0], b.pt[0].nstick[1], b.pt[0].nstick[1] == 1 ? "" : "s",
               1 / b.pt[0].period);
    else
      snprintf(st, sizeof st, "no point");
    ss_doc_p(d, "The stick-slip cycle of M0 = %.0f Nm (%s), followed down in M0 by continuation "
             "(%zu cycles computed, each with its Floquet multipliers): it stays stable down "
             "to %s Nm%s, and unstable stick-slip cycles exist down to %s Nm%s.",
          q.M0, st, b.n, isnan(ns) ? "the end of the branch" : a,
          isnan(ns) ? "" : ", where a complex pair of multipliers leaves the unit circle "
                           "(Neimark-Sacker)",
          isnan(fold) ? "the end of the branch" : c,
          isnan(fold) ? "" : ", a fold where the branch turns back");
    if (!isnan(ns) && ns < lamH)
      ss_doc_p(d, "So between M0 = %.1f and %.2f Nm stable rolling and a stable stick-slip "
               "cycle coexist (a hysteresis band of %.0f Nm): which one the drive shows depends "
               "on its history. Stick-slip that has started need not stop when M0 falls below "
               "the Hopf point, and in the band a large enough disturbance starts it (near the "
               "Hopf point, the unstable small cycle measures how large). The linear criteria "
               "(the tangent construction, the Hopf point) are therefore not a safe limit: a "
               "design margin should be taken from the lower end of the band, %.1f Nm, and "
               "below it from the unstable cycles that reach down to %.1f Nm.",
            ns, lamH, lamH - ns, ns, fold);
    (void)fold_T;
  } else {
    ss_doc_p(d, "The stick-slip branch below the Hopf point was not computed (%s).", e.msg);
  }
  ss_cycle_branch_free(&b);
  onset_over_km(d, in, lamH, sub, ns, fold);
}

/* The table of a control comparison: a row per M0 and with/without; the
 * torque's columns Mshaft's on the paper's drive, ctl->torque's on a
 * description (none there when it has no elastic link). */
void ssi_report_ctl_table(ss_doc *d, const ss_report_ctl *ctl) {
  char h4[96] = "Mshaft min .. max [Nm]", h6[96] = "axle life [h]";
  if (ctl->with) {
    snprintf(h4, sizeof h4, "%s min .. max [Nm]", ctl->torque ? ctl->torque : "torque");
    snprintf(h6, sizeof h6, "%s life [h]", ctl->torque ? ctl->torque : "torque");
  }
  ss_doc_rowv(d, 1, 8, "M0 [Nm]", "control", "stick entries", "mean tau used", "mean slip [m/s]",
           h4, "range [Nm]", h6);
  for (int c = 0; c < ctl->n; c++)
    for (int k = 0; k < 2; k++) {
      char b[7][64];
      const ss_drive_measure *m = &ctl->cases[c].m[k];
      if (isfinite(ctl->cases[c].M0))
        snprintf(b[0], 64, "%.0f", ctl->cases[c].M0);
      else
        snprintf(b[0], 64, "as set");
      snprintf(b[1], 64, "%d", m->sticks);
      snprintf(b[2], 64, "%.4f", m->tau);
      snprintf(b[3], 64, "%.4f", m->slip);
      snprintf(b[4], 64, "%.0f .. %.0f", m->msh_min, m->msh_max);
      snprintf(b[5], 64, "%.0f", m->msh_max - m->msh_min);
      if (ctl->with && !ctl->torque) snprintf(b[4], 64, "-"), snprintf(b[5], 64, "-");
      if (ctl->with && isnan(m->life_h))
        snprintf(b[6], 64, "-");
      else if (isfinite(m->life_h))
        snprintf(b[6], 64, "%.4g", m->life_h);
      else
        snprintf(b[6], 64, "unlimited (no load cycles)");
      ss_doc_rowv(d, 0, 8, b[0], k ? "slip" : "none", b[1], b[2], b[3], b[4], b[5], b[6]);
    }
  ss_doc_table_end(d);
}

/* The comparison of the `control` command (cmd_control.c), when the session ran it. */
void ss_report_control(ss_doc *d, const ss_report_input *in) {
  const ss_report_ctl *ctl = in->control;
  if (!ctl) return;
  const ss_params *p = ctl->p;
  ss_doc_h(d, 3, "Adhesion control: the paper's proposal tried");
  ss_doc_p(d, "The paper ends by proposing traction control at the adhesion limit. The slip "
           "controller (set control slip) holds the slip measured at the rotor at s_ref = %g m/s, "
           "left of the maximum of the %s friction law, by cutting the motor line's torque by "
           "max(0, kp (s - s_ref) + ki integral) with kp = %g Ns, ki = %g N and a first-order "
           "actuator lag of %g s. Each M0 was run from eq 19 for %g s without and with it, and "
           "measured after %g s.",
        p->ctl_sref, ss_law_get(p)->name, p->ctl_kp, p->ctl_ki, p->ctl_T, ctl->T,
        ctl->settle);
  ssi_report_ctl_table(d, ctl);
  int gone = 1;
  for (int c = 0; c < ctl->n; c++) gone = gone && ctl->cases[c].m[1].sticks == 0;
  ss_doc_p(d, "%s The controlled drive uses a steady adhesion of tau(s_ref) (the friction law at the "
           "set point), whatever the demand above it, while the uncontrolled drive's mean "
           "adhesion falls as its stick-slip cycle spends time on the descending branch; the "
           "axle then carries a steady torque instead of the stick-slip cycle's, and its "
           "fatigue damage vanishes. The price: the controller needs about a second to build "
           "the torque up, and it gives away the adhesion between tau(s_ref) and the maximum.",
        gone ? "With the controller no wheel sticks after the settling time at any M0 tried."
             : "With the controller some wheels still stick after the settling time (see the "
               "table): the set point or the gains do not hold the slip there.");
}

/* Coexisting attractors, from sweeps that follow the attractor up from rolling and down from
 * the 40 Hz stick-slip cycle (src/analysis/ana_attractor.c): where each leaves its attractor, and
 * what the drive shows at one M0 depending on its history. */
static const char *att_text(const ss_attractor *a, char *buf, size_t size) {
  switch (a->kind) {
  case SS_ATT_STEADY: snprintf(buf, size, "rolling (slip %.4f m/s)", a->slip); break;
  case SS_ATT_CYCLE:
    snprintf(buf, size, "cycle %.4f s (%.1f Hz), w1 %.3f..%.3f rad/s, |mu| %.3f", a->period,
             a->freq, a->w1_min, a->w1_max, a->mu_max);
    break;
  case SS_ATT_IRREGULAR:
    if (isfinite(a->lyapunov))
      snprintf(buf, size, "irregular, w1 %.2f..%.2f rad/s, Lyapunov %+.1f 1/s", a->w1_min,
               a->w1_max, a->lyapunov);
    else
      snprintf(buf, size, "irregular, w1 %.2f..%.2f rad/s (near an unstable %.3f s cycle)",
               a->w1_min, a->w1_max, a->unstable_period);
    break;
  case SS_ATT_UNSETTLED: snprintf(buf, size, "unsettled (growing slowly)"); break;
  case SS_ATT_FAILED: snprintf(buf, size, "failed: %.100s", a->msg); break;
  default: snprintf(buf, size, "not computed"); break;
  }
  return buf;
}

void ss_report_coexist(ss_doc *d, const ss_report_input *in) {
  ss_doc_h(d, 3, "Coexisting attractors: following the attractor up and down in M0");
  ss_params q = *in->p, def;
  ss_params_default(&def);
  q.M0 = def.M0;
  if (memcmp(&q, &def, sizeof q) != 0) {
    ss_doc_p(d, "Computed for the paper's drive only (every parameter but M0 at its default): "
             "sweep M0 FROM TO N follow both and basin compute it for others.");
    return;
  }
  ss_follow_spec f;
  ss_follow_spec_default(&f);
  f.base = *in->p;
  f.param = ss_param_find("M0");
  f.from = 14900, f.to = 15650, f.n = 16; /* 50 Nm apart */
  f.dirs = SS_FOLLOW_BOTH;
  ss_follow_result r;
  /* the session's own sweep M0 14900 15650 16 follow both, when it has it */
  const ss_follow_spec *fs = in->follow_spec;
  int have = fs && in->follow;
  ss_params fb = have ? fs->base : def;
  fb.M0 = def.M0;
  int mine = have && !in->follow->partial && fs->param == f.param && fs->from == f.from &&
             fs->to == f.to && fs->n == f.n && fs->dirs == f.dirs &&
             memcmp(&fs->att, &f.att, sizeof f.att) == 0 &&
             memcmp(&fb, &def, sizeof fb) == 0;
  if (!mine) {
    /* 32 points of transients and shooting take half a minute: not by default */
    ss_doc_p(d, "Not in this session: sweep M0 14900 15650 16 follow both (at the paper's "
             "parameters) computes it, and the report then shows it here; share/examples/paper.ss "
             "does. Its numbers are in doc/studies.md, section 5.");
    return;
  }
  r = *in->follow;
  ss_doc_p(d, "Each point starts where the previous point's attractor is (its cycle's section "
           "state, or the end of its transient), a 5 s transient, then shooting for a periodic "
           "orbit (a stable cycle counts when the motion stays on it; an unstable cycle or a "
           "motion without a positive Lyapunov exponent lets the transient go on twice more). "
           "Up starts from eq 19 at M0 = %.0f Nm, down from eq 19 at %.0f Nm (where the drive "
           "reaches the 40 Hz cycle of the axle mode).", f.from, f.to);
  ss_doc_rowv(d, 1, 3, "M0 (Nm)", "going up (from rolling)", "going down (from the 40 Hz cycle)");
  size_t n = (size_t)f.n;
  double up_leave = NAN, down_leave = NAN; /* first M0 off the start attractor */
  const ss_attractor *up_to = NULL, *down_to = NULL;
  for (size_t i = 0; i < n; i++) {
    const ss_follow_point *u = &r.pt[i], *w = &r.pt[2 * n - 1 - i];
    char a[160], b[160], x[32];
    snprintf(x, sizeof x, "%.0f", u->x);
    ss_doc_rowv(d, 0, 3, x, att_text(&u->a, a, sizeof a), att_text(&w->a, b, sizeof b));
    if (isnan(up_leave) && u->a.kind != SS_ATT_STEADY) up_leave = u->x, up_to = &u->a;
  }
  for (size_t i = n; i < 2 * n; i++)
    if (isnan(down_leave) && (r.pt[i].a.kind != SS_ATT_CYCLE || r.pt[i].a.period > 0.03))
      down_leave = r.pt[i].x, down_to = &r.pt[i].a;
  ss_doc_table_end(d);
  double step = (f.to - f.from) / (f.n - 1);
  char ta[160];
  if (up_to)
    ss_doc_p(d, "Going up, the drive stays rolling up to M0 = %.0f Nm and has left it at %.0f Nm "
             "(%s): past the Hopf point, not at the lower end of the stable stick-slip cycle.",
          up_leave - step, up_leave, att_text(up_to, ta, sizeof ta));
  if (down_to)
    ss_doc_p(d, "Going down, it stays on the 40 Hz stick-slip cycle down to M0 = %.0f Nm, below "
             "the Hopf point, and is off it at %.0f Nm (%s): the hysteresis band of the "
             "continuation (between its Neimark-Sacker point and the Hopf point), seen in "
             "transients.",
          down_leave + step, down_leave, att_text(down_to, ta, sizeof ta));
  /* the band just above the Hopf point */
  const ss_attractor *irr = NULL;
  double irr_x = NAN;
  for (size_t i = 0; i < n; i++)
    if (r.pt[i].a.kind == SS_ATT_IRREGULAR && r.pt[i].x > 15100 && r.pt[i].x < 15250 &&
        (!irr || r.pt[i].a.w1_max > irr->w1_max))
      irr = &r.pt[i].a, irr_x = r.pt[i].x;
  const ss_follow_point *d40 = NULL;
  for (size_t i = n; i < 2 * n; i++)
    if (fabs(r.pt[i].x - irr_x) < 1e-6) d40 = &r.pt[i];
  if (irr && d40 && d40->a.kind == SS_ATT_CYCLE) {
    char a[160], b[160];
    ss_doc_p(d, "Just above the Hopf point, where the steady state is unstable, two attractors "
             "coexist: at M0 = %.0f Nm the drive coming from rolling moves on an irregular "
             "stick-slip attractor (%s): it peaks near the paper's \"about 4.4 rad/s\" of "
             "Fig. 6 and dips below 3.2 rad/s, while the drive coming down from larger torque "
             "keeps the 40 Hz cycle (%s). Which one a train shows depends on how the torque "
             "got there; between the two the basins decide (basin).",
          irr_x, att_text(irr, a, sizeof a), att_text(&d40->a, b, sizeof b));
  }
}
