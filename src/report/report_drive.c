/* The report on a drive description (stickslip/report.h, ss_report_drive_write):
 * which drive it is, what its linear network and its steady states at
 * constant speed are, what its last run did, the figures.  The paper's
 * comparison (its printed numbers and claims) belongs to the paper's drive
 * (report_document.c) and is not repeated for a description. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report_internal.h"
#include "stickslip/drive.h"
#include "stickslip/steady.h"
#include "stickslip/system.h"

static const char *node(const ss_drive *d, int i) {
  return i == SS_DRIVE_FRAME ? "frame" : d->inertia[i].name;
}

static const char *g6(double x, char *b, size_t n) {
  snprintf(b, n, "%.6g", x);
  return b;
}

static void elements(ss_doc *doc, const ss_drive *d) {
  char a[6][48];
  ss_doc_rowv(doc, 1, 2, "inertia", "J (kg m²)");
  for (int i = 0; i < d->n_inertias; i++)
    ss_doc_rowv(doc, 0, 2, d->inertia[i].name, g6(d->inertia[i].J, a[0], 48));
  ss_doc_table_end(doc);
  if (d->n_links) {
    ss_doc_rowv(doc, 1, 7, "link", "kind", "from", "to", "ratio", "k (Nm/rad)", "c (Nms/rad)");
    for (int i = 0; i < d->n_links; i++) {
      const ss_drive_link *l = &d->link[i];
      ss_doc_rowv(doc, 0, 7, l->name,
                  l->kind == SS_DE_GEAR ? (l->rigid ? "gear, rigid" : "gear") : "shaft",
                  node(d, l->a), node(d, l->b), g6(l->ratio, a[0], 48),
                  l->rigid ? "-" : g6(l->k, a[1], 48), l->rigid ? "-" : g6(l->c, a[2], 48));
    }
    ss_doc_table_end(doc);
  }
  static const char *const laws[] = {"paper (eq 10)", "Polach", "table", "Coulomb"};
  ss_doc_rowv(doc, 1, 5, "contact", "on", "r (m)", "load (N)", "law and its parameters");
  for (int i = 0; i < d->n_contacts; i++) {
    const ss_drive_contact *ct = &d->contact[i];
    char law[400];
    int nl, len = snprintf(law, sizeof law, "%s", laws[ct->law]);
    const ss_drive_key *lk = ss_drive_law_keys(ct->law, &nl);
    for (int j = 0; j < nl && len < (int)sizeof law; j++)
      len += snprintf(law + len, sizeof law - (size_t)len, "%s %s = %.6g%s%s", j ? "," : ":",
                      lk[j].key, ct->par[j], lk[j].unit[0] ? " " : "", lk[j].unit);
    if (ct->law == SS_DLAW_TABLE) snprintf(law + len, sizeof law - (size_t)len, ", %s", ct->table);
    ss_doc_rowv(doc, 0, 5, ct->name, node(d, ct->node), g6(ct->r, a[0], 48),
                g6(ct->load, a[1], 48), law);
  }
  ss_doc_table_end(doc);
  if (d->n_motors) {
    ss_doc_rowv(doc, 1, 5, "motor", "on", "M0 (Nm)", "Km (Nms/rad)", "converter");
    for (int i = 0; i < d->n_motors; i++) {
      const ss_drive_motor *m = &d->motor[i];
      ss_doc_rowv(doc, 0, 5, m->name, node(d, m->node), g6(m->M0, a[0], 48), g6(m->Km, a[1], 48),
                  m->converter >= 0 ? d->converter[m->converter].name : "(its own)");
    }
    ss_doc_table_end(doc);
  }
}

static void modes(ss_doc *doc, const ss_drive *d) {
  ss_doc_h(doc, 2, "2. The linear network: natural frequencies and damping");
  ss_doc_p(doc, "The network alone (no friction slope): with the contacts sliding (free), and "
           "stuck (every contact's wheel held at rolling speed). A rigid-body mode has f = 0.");
  ss_doc_rowv(doc, 1, 5, "contacts", "mode", "f_n (Hz)", "f_d (Hz)", "ζ");
  for (int stuck = 0; stuck < 2; stuck++) {
    ss_drive_modes m;
    ss_error e = {0};
    if (ss_drive_modes_compute(d, stuck, &m, &e) != SS_OK) {
      ss_doc_rowv(doc, 0, 5, stuck ? "stuck" : "sliding", "-", e.msg, "", "");
      continue;
    }
    if (m.n == 0) ss_doc_rowv(doc, 0, 5, stuck ? "stuck" : "sliding", "-", "none", "", "");
    for (int i = 0; i < m.n; i++) {
      char c[4][48];
      snprintf(c[0], 48, "%d", i + 1);
      int rigid = i < m.rigid;
      ss_doc_rowv(doc, 0, 5, i == 0 ? (stuck ? "stuck" : "sliding") : "", c[0],
                  rigid ? "0 (rigid body)" : ssi_report_num(m.m[i].fn, 4, c[1], 48),
                  rigid ? "" : ssi_report_num(m.m[i].fd, 4, c[2], 48),
                  rigid ? "" : ssi_report_num(m.m[i].zeta, 5, c[3], 48));
    }
  }
  ss_doc_table_end(doc);
}

static void steady(ss_doc *doc, const ss_drive *d, const ss_params *p) {
  ss_doc_h(doc, 2, "3. Steady states at constant speed and the tangent construction");
  ss_system *sys = malloc(sizeof *sys);
  ss_sys_steadies *st = malloc(sizeof *st);
  ss_error e = {0};
  if (!sys || !st) {
    free(sys), free(st);
    ss_doc_p(doc, "Not computed: out of memory.");
    return;
  }
  if (ss_system_build(d, SS_FRICTION_EXACT, p->eps, sys, &e) != SS_OK ||
      ss_system_steady(sys, st, &e) != SS_OK) {
    ss_doc_p(doc, "The sliding steady states are not listed: %s.", e.msg);
  } else {
    ss_doc_p(doc, "The sliding steady states (the stuck state not listed), each with the least "
             "damped eigenvalue of its linearisation: %d found on a log grid of the common slip "
             "over 1e-9 to 50 m/s each side, refined by bisection.", st->n);
    if (st->n) {
      ss_doc_rowv(doc, 1, 6, "part", "slip (m/s)", "max Re (1/s)", "ζ", "f (Hz)", "verdict");
      for (int i = 0; i < st->n; i++) {
        const ss_sys_steady *q = &st->st[i];
        char c[6][64];
        double re = q->neig ? q->eig[0][0] : 0, im = q->neig ? q->eig[0][1] : 0, mod = hypot(re, im);
        if (q->other >= 0) {
          snprintf(c[0], 64, "%d, %d", q->part + 1, q->other + 1);
          snprintf(c[1], 64, "%.9g, %.9g", q->sigma, q->sigma_other);
        } else {
          snprintf(c[0], 64, "%d", q->part + 1);
          snprintf(c[1], 64, "%.9g", q->sigma);
        }
        ss_doc_rowv(doc, 0, 6, c[0], c[1], ssi_report_num(q->max_re, 4, c[2], 64),
                    mod > 0 ? ssi_report_num(-re / mod, 4, c[3], 64) : "-",
                    ssi_report_num(fabs(im) / (2 * M_PI), 3, c[4], 64),
                    ss_verdict_name(q->verdict));
      }
      ss_doc_table_end(doc);
    }
    ss_doc_p(doc, "The tangent construction per contact (doc/model.md section 2), on its own "
             "law, radius, load and the vehicle's speed: the torque m_R at rolling and the "
             "slope k0 of the critical line at the wheel.");
    ss_doc_rowv(doc, 1, 5, "contact", "m_R (Nm)", "k0 (Nms/rad)", "maximum (Nm)", "at slip (m/s)");
    for (int c = 0; c < sys->nc; c++) {
      ss_characteristic ch;
      ss_error ce = {0};
      char a[4][64];
      if (ss_characteristic_compute(&sys->contact[c].p, SS_CHAR_EXACT, NULL, &ch, &ce) != SS_OK)
        ss_doc_rowv(doc, 0, 5, d->contact[c].name, "-", "-", "-", ce.msg);
      else
        ss_doc_rowv(doc, 0, 5, d->contact[c].name, ssi_report_num(ch.m_R, 1, a[0], 64),
                    ssi_report_num(ch.k0, 1, a[1], 64), ssi_report_num(ch.m_M, 1, a[2], 64),
                    g6(ch.s_M, a[3], 64));
    }
    ss_doc_table_end(doc);
  }
  free(sys);
  free(st);
}

static const char *mode_word(int m) {
  return m == SS_STUCK ? "stuck" : m == SS_FORWARD ? "forward" : "backward";
}

static void add_span(double a, double b, void *ctx) { *(double *)ctx += b - a; }

static void last_run(ss_doc *doc, const ss_report_drive_input *in) {
  ss_doc_h(doc, 2, "4. The last run");
  const ss_run *r = in->run;
  if (!r) {
    ss_doc_p(doc, "No run on this drive in the session (command run T).");
    return;
  }
  double t0 = r->t[0], t1 = r->n ? r->t[r->n - 1] : t0;
  ss_doc_p(doc, "A transient of %.6g s from the rolling drive%s: %zu output points every %g s; "
           "%ld integrator steps, %ld restarts (%s, rtol %g).", r->t_req,
           r->partial ? " (partial: it stopped early)" : "", r->n, r->p.dt, r->st.steps,
           r->st.restarts, (int)r->p.method == SS_METHOD_RADAU ? "Radau IIA" : "CVODE BDF",
           r->p.rtol);
  ss_doc_rowv(doc, 1, 6, "contact", "stick", "break-away", "through zero", "time stuck",
              "final mode");
  for (int c = 0; c < in->d->n_contacts; c++) {
    long n[6] = {0};
    for (size_t i = 0; i < r->nev; i++)
      if (r->ev[i].wheel == c && r->ev[i].kind >= 1 && r->ev[i].kind <= 5) n[r->ev[i].kind]++;
    double stuck = 0;
    ss_run_stick_spans(r, c, t0, t1, add_span, &stuck);
    char a[4][48];
    snprintf(a[0], 48, "%ld", n[SS_EV_STICK]);
    snprintf(a[1], 48, "%ld", n[SS_EV_BREAK]);
    snprintf(a[2], 48, "%ld", n[SS_EV_THROUGH]);
    snprintf(a[3], 48, "%.1f %%", t1 > t0 ? 100 * stuck / (t1 - t0) : 0.0);
    ss_doc_rowv(doc, 0, 6, in->d->contact[c].name, a[0], a[1], a[2], a[3],
                mode_word(r->sys_end.mode[c]));
  }
  ss_doc_table_end(doc);
  size_t shown = 0;
  for (size_t i = 0; i < r->nev && shown < 12; i++) {
    const ss_event *ev = &r->ev[i];
    if (ev->kind != SS_EV_STICK && ev->kind != SS_EV_BREAK && ev->kind != SS_EV_THROUGH) continue;
    if (!shown) ss_doc_rowv(doc, 1, 4, "t (s)", "contact", "event", "from → to");
    char a[2][64];
    snprintf(a[0], 64, "%.9g", ev->t);
    snprintf(a[1], 64, "%s → %s", mode_word(ev->from), mode_word(ev->to));
    ss_doc_rowv(doc, 0, 4, a[0], in->d->contact[ev->wheel].name,
                ev->kind == SS_EV_STICK ? "stick" : ev->kind == SS_EV_BREAK ? "break-away"
                                                                             : "through zero",
                a[1]);
    shown++;
  }
  if (shown) {
    ss_doc_table_end(doc);
    ss_doc_p(doc, "The first %zu mode changes of the run (events lists all of them).", shown);
  }
}

/* The comparison of `control` on this description (cmd_control.c). */
static void control(ss_doc *doc, const ss_report_drive_input *in) {
  const ss_report_ctl *ctl = in->control;
  char torque[160] = "(no elastic link: no torque measured)";
  if (ctl->torque)
    snprintf(torque, sizeof torque, "the range of the torque %s and its Miner life (fatigue's "
             "S-N curve)", ctl->torque);
  ss_doc_h(doc, 2, "5. The slip controller");
  ss_doc_p(doc, "control ran the drive from its rolling state for %g s at each M0 without and "
           "with the slip controller on %s (s_ref = %g m/s, kp = %g Ns, ki = %g N, actuator lag "
           "%g s: each controlled converter cuts its motors' torque by max(0, kp (s - s_ref) + "
           "ki integral), s the largest rotor slip of its motors; a converter's own gains in the "
           "description replace these), and measured after %g s: the stick entries of every "
           "contact, the adhesion used and the slip, averaged over all contacts, %s.",
           ctl->T, ctl->with, ctl->p->ctl_sref, ctl->p->ctl_kp, ctl->p->ctl_ki, ctl->p->ctl_T,
           ctl->settle, torque);
  ssi_report_ctl_table(doc, ctl);
  int gone = 1;
  for (int c = 0; c < ctl->n; c++) gone = gone && ctl->cases[c].m[1].sticks == 0;
  ss_doc_p(doc, "%s", gone ? "With the controller no contact sticks after the settling time at "
                             "any M0 tried."
                           : "With the controller some contacts still stick after the settling "
                             "time (see the table): the set point or the gains do not hold "
                             "the slip there.");
}

void ss_report_drive_write(ss_doc *doc, const ss_report_drive_input *in) {
  const ss_drive *d = in->d;
  ssi_report_head(doc);
  char h[SS_DRIVE_NAME_MAX + 64];
  snprintf(h, sizeof h, "Stick-slip of drive %s: report", d->name);
  ss_doc_h(doc, 1, h);
  ss_doc_p(doc, "Written by stickslip %s from the session that ran the commands. It is about "
           "the drive description %s%s%s%s, not the paper's drive: the paper's printed numbers "
           "and claims, which the report on the paper's drive checks, are not repeated here "
           "(drive load paper, then report, for them).", SS_VERSION, d->name,
           d->title[0] ? " (" : "", d->title, d->title[0] ? ")" : "");
  ss_doc_h(doc, 2, "1. The drive");
  int shafts = 0, gears = 0;
  for (int i = 0; i < d->n_links; i++) shafts += d->link[i].kind == SS_DE_SHAFT,
                                       gears += d->link[i].kind == SS_DE_GEAR;
#define PL(n) (n), (n) == 1 ? "" : "s"
  ss_doc_p(doc, "drive %s, loaded with drive load %s: %d inertia%s, %d shaft%s, %d gear stage%s, "
           "%d contact%s, %d motor%s, %d converter%s; the vehicle %s %.6g m/s. Parameters set "
           "since it was loaded: %s.", d->name, in->source ? in->source : "?", PL(d->n_inertias),
           PL(shafts), PL(gears), PL(d->n_contacts), PL(d->n_motors), PL(d->n_converters),
           d->vehicle.moving ? "moving, from" : "at a constant", d->vehicle.v,
           in->changed && in->changed[0] ? in->changed : "none");
  elements(doc, d);
  modes(doc, d);
  steady(doc, d, in->p);
  last_run(doc, in);
  int sec = 5;
  if (in->control) control(doc, in), sec++;
  char hd[64];
  snprintf(hd, sizeof hd, "%d. Figures", sec++);
  ss_doc_h(doc, 2, hd);
  if (in->nfig <= 0) ss_doc_p(doc, "No figure was written in this session (command plot).");
  for (int i = 0; i < in->nfig; i++)
    ss_doc_figure(doc, i + 1, in->figs[i].path, in->figs[i].caption, in->figs[i].preview,
                  in->figs[i].preview_len, in->base);
  snprintf(hd, sizeof hd, "%d. What this report does not cover", sec);
  ss_doc_h(doc, 2, hd);
  ss_doc_p(doc, "On a description the report shows so far the drive, its modes, its sliding "
           "steady states and the tangent construction, its last run%s and the figures written. "
           "Limit cycles, branches, sweeps, basins and fits run on a description at the prompt "
           "(their figures appear above when plotted), but their tables do not enter this "
           "report yet; nor does the comparison with the paper, which is about its drive "
           "alone.", in->control ? ", the slip controller's comparison" : "");
  ss_report_end(doc);
}
