/* limitcycle: the periodic orbit by shooting (the analysis library's
 * ana_orbit.c), printed with its multipliers, events and series, kept in the
 * session's store under a label, and written with `to FILE.csv|FILE.json`
 * from the field tables below. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_analysis.h"
#include "cmd_args.h"
#include "cmd_drive.h"
#include "cmd_journal.h"

/* ---- limitcycle ------------------------------------------------------------------ */

FMT_WRITERS(write_cyc, ss_fmt_write_cycle, ss_fmt_cycle)

static void print_multipliers(cmd_session *s, const ss_orbit *o) {
  fprintf(s->out, "  multipliers ");
  int col = 14, nl = 0, shown = 0;
  for (int i = 0; i < o->nmult; i++) {
    char b[96];
    if (o->mult_kind[i] == SS_MULT_LOCKED) {
      nl++;
      continue;
    }
    if (o->mult_im[i] != 0)
      snprintf(b, sizeof b, "%.6g%+.6gi (|%.6g|, %s)", o->mult_re[i], o->mult_im[i],
               o->mult_abs[i], ss_fmt_mult_kind_name(o->mult_kind[i]));
    else
      snprintf(b, sizeof b, "%.6g (%s%s)", o->mult_re[i], ss_fmt_mult_kind_name(o->mult_kind[i]),
               o->mult_kind[i] == SS_MULT_FLOW ? ", trivial" : "");
    int w = (int)strlen(b);
    if (shown++) {
      if (col + 2 + w > 78) fprintf(s->out, ",\n              "), col = 14;
      else fprintf(s->out, ", "), col += 2;
    }
    fputs(b, s->out);
    col += w;
  }
  if (nl) fprintf(s->out, ",%s%d x 0 (locked: a stuck phase erases a wheel's rate)",
                  col + 52 > 78 ? "\n              " : " ", nl);
  fprintf(s->out, "\n              rigid-body rotation %.9g (removed); stability from the free "
                  "ones\n", o->rigid);
}

/* The events of one period, wrapped at 78 columns: "stick2 0.01234" on the
 * paper's drive (d NULL), "stick wheel2c 0.01234" on a description. */
static void print_events(cmd_session *s, const ss_orbit *o, const ss_drive *d) {
  fprintf(s->out, "  events      ");
  int col = 14;
  for (size_t i = 0; i < o->nev; i++) {
    if (o->ev[i].kind == SS_EV_ARM) continue;
    char e[96];
    if (d)
      snprintf(e, sizeof e, "%s %s %.5f", ss_fmt_event_name(o->ev[i].kind),
               d->contact[o->ev[i].wheel].name, o->ev[i].t);
    else
      snprintf(e, sizeof e, "%s%d %.5f", ss_fmt_event_name(o->ev[i].kind), o->ev[i].wheel + 1,
               o->ev[i].t);
    int w = (int)strlen(e);
    if (col > 14 && col + 2 + w > 78) fprintf(s->out, "\n              "), col = 14;
    else if (col > 14) fprintf(s->out, "  "), col += 2;
    fputs(e, s->out);
    col += w;
  }
  if (col == 14)
    fprintf(s->out, "none: no %s sticks or passes through zero slip on the cycle\n",
            d ? "contact" : "wheel");
  else
    fprintf(s->out, "\n              (s after the section; the arming restarts are left out)\n");
}


/* The orbit's series on one period: min, max and mean (with skip_time the
 * registry's time, a series without a value of its own, left out). */
static void series_table(cmd_session *s, const ss_orbit *o, int skip_time) {
  const char *head[] = {"series", "unit", "min", "max", "mean"};
  cmd_table t;
  cmd_table_init(&t, 5, head, NULL, "llrrr");
  for (size_t i = 0; i < o->nseries; i++) {
    const ss_orbit_series *r = &o->series[i];
    if (skip_time && !r->si->eval) continue;
    char c1[48], c2[48], c3[48];
    const char *row[] = {r->si->name, *r->si->unit ? r->si->unit : "-",
                         ss_emit_unit(r->min, r->si->unit, c1, sizeof c1),
                         ss_emit_unit(r->max, r->si->unit, c2, sizeof c2),
                         ss_emit_unit(r->mean, r->si->unit, c3, sizeof c3)};
    cmd_table_row(&t, row);
  }
  cmd_table_show(s, &t, 2);
  cmd_table_free(&t);
}

static void print_cycle(cmd_session *s, const char *label, const ss_orbit *o, const char *from) {
  char sec[96], a[48], b[48];
  ss_fmt_section_text(&o->section, sec, sizeof sec);
  if (o->verdict != SS_ORBIT_CYCLE) return;
  fprintf(s->out, "Limit cycle %s: %s%s\n", label, ss_fmt_orbit_verdict(o),
          o->stability == SS_STAB_UNSTABLE ? ": a transient does not stay on it" : "");
  fprintf(s->out, "  period      %.7g s   (frequency %.5g Hz), %d return%s to the section\n",
          o->period, o->freq, o->k, o->k == 1 ? "" : "s");
  fprintf(s->out, "  shooting    Newton on the %s,\n              %s:\n"
                  "              %d iteration%s, residual %.2g (tolerance %g)\n",
          sec, from, o->iterations, o->iterations == 1 ? "" : "s", o->residual, o->tol);
  print_multipliers(s, o);
  fprintf(s->out, "  largest     free |mu| = %.6g: %s\n", o->mu_max,
          o->stability == SS_STAB_STABLE     ? "inside the unit circle, stable"
          : o->stability == SS_STAB_UNSTABLE ? "outside the unit circle, UNSTABLE"
                                             : "on the unit circle (not hyperbolic)");
  fprintf(s->out, "  stuck       wheel 1 %.1f %%, wheel 2 %.1f %% of the period (%d and %d "
                  "entries)\n",
          100 * o->stick_frac[0], 100 * o->stick_frac[1], o->nstick[0], o->nstick[1]);
  print_events(s, o, NULL);
  const ss_orbit_series *m = ss_orbit_series_find(o, "Mshaft");
  if (m)
    fprintf(s->out, "  Mshaft      peak |Mshaft| %.1f Nm; min %s, max %s,\n"
                    "              range %.1f Nm\n",
            fmax(fabs(m->min), fabs(m->max)), ss_emit_fix(m->min, 1, a, sizeof a),
            ss_emit_fix(m->max, 1, b, sizeof b), m->max - m->min);
  fprintf(s->out, "Every series on one period (extremes located on the integrator's dense "
                  "output;\nshow series describes them):\n");
  series_table(s, o, 1);
}

static const char *const from_choices[] = {"run", "start", NULL};
static const char *const section_choices[] = {"stick", "level", NULL};
/* limitcycle's options: the parser below, completion, help and the reference. */
enum { LO_UNTIL, LO_FROM, LO_SECTION, LO_WHEEL, LO_LEVEL, LO_TOL, LO_AS, LO_TO, LO_N };
const cmd_opt ana_cycle_opts[LO_N + 1] = {
    [LO_UNTIL] = {"until", "num", NULL, "TMAX",
                  "the longest transient from the start state that gives the section and the "
                  "first guess (default 2 s; it ends once wheel 1 has stuck twice)",
                  "s", CMD_GT(0)},
    [LO_FROM] = {"from", "choice", from_choices, NULL,
                 "the start state: run, the last run's end (the default when the last complete "
                 "run has the current parameters), or start, the parameters' initial state",
                 NULL, 0, 0, 0},
    [LO_SECTION] = {"section", "choice", section_choices, NULL,
                    "the Poincare section: stick entries of the wheel, or upward crossings of "
                    "its rate through the level (default: the stick entries of the wheel that "
                    "sticks on the transient, else the level)",
                    NULL, 0, 0, 0},
    [LO_WHEEL] = {"wheel", "whole", NULL, "N",
                  "the wheel of the section, with or without `section` (default: wheel 1, or "
                  "wheel 2 when only it sticks); on a description (drive load) a contact's "
                  "name (or number) for the stick entries, a contact's or any inertia's name "
                  "for the level crossings of its rate (default: the first contact that "
                  "sticks on the transient, else the first contact's level)",
                  NULL, CMD_IN(1, 2)},
    [LO_LEVEL] = {"level", "num", NULL, "Z",
                  "the level of a level section, the wheel's rate relative to v/r in rad/s "
                  "(default: the middle of w1's range on the transient; on a description the "
                  "inertia's rate relative to its rolling rate)",
                  "rad/s", 0, 0, 0},
    [LO_TOL] = {"tol", "num", NULL, "TOL",
                "Newton's tolerance, relative to each coordinate's scale on the orbit "
                "(default 1e-5)",
                NULL, CMD_OPEN(0, 0.1)},
    [LO_AS] = {"as", "text", NULL, "NAME",
               "keep the cycle under NAME until drop NAME (show results, compare, export ... of "
               "NAME); a LABEL alone is kept among the last 8 cycles", NULL, 0, 0, 0},
    [LO_TO] = CMD_OPT_TO("also writes the series table (.csv) or everything (.json)"),
    [LO_N] = CMD_OPT_END};

typedef struct cycle_args {
  const char *label;
  int named; /* the label given with `as NAME` */
  int from; /* 0 automatic, 1 the last run's end, 2 the parameters' start */
  int level_given;
  out_file of;
  ss_orbit_opts o;
} cycle_args;

/* One option at word i (LO_*); returns the words used, or -1 after
 * cmd_fail.  The values are checked against the table (opt_value). */
static int cycle_option(cmd_session *s, int argc, char **argv, int i, int opt, cycle_args *a) {
  if (opt == LO_TO) return cmd_take_to(s, argc, argv, i, &a->of);
  if (opt == LO_AS) {
    if (a->label)
      return -cmd_fail(s, i, "the cycle is already named '%s'; usage: %s", a->label,
                       s->cur_cmd->usage);
    a->named = 1;
    return cmd_take_as(s, argc, argv, i, &cmd_kind_cycle, &a->label);
  }
  double x;
  if (opt_value(s, argc, argv, i, &ana_cycle_opts[opt], &x)) return -1;
  switch (opt) {
  case LO_FROM: a->from = (int)x + 1; break;
  case LO_SECTION: a->o.section = x == 0 ? SS_SEC_STICK : SS_SEC_LEVEL; break;
  case LO_UNTIL: a->o.t_transient = x; break;
  case LO_WHEEL: a->o.wheel = (int)x - 1; break;
  case LO_LEVEL: a->o.level = x, a->level_given = 1; break;
  default: a->o.tol = x; break; /* LO_TOL */
  }
  return 2;
}

static int cycle_parse(cmd_session *s, int argc, char **argv, cycle_args *a) {
  for (int i = 1; i < argc; i++) {
    const char *w = argv[i];
    int opt = opt_lookup(ana_cycle_opts, w);
    if (opt >= 0) {
      int n = cycle_option(s, argc, argv, i, opt, a);
      if (n < 0) return CMD_ERR;
      i += n - 1;
    } else if (strcmp(w, "settle") == 0) {
      /* an option of the old transient-based analysis, in older scripts */
      return cmd_fail(s, i, "settle is no longer an option: limitcycle computes the orbit by "
                            "shooting, from the last run's end state (or `from start`); "
                            "usage: %s", s->cur_cmd->usage);
    } else if (!a->label) {
      if (strlen(w) >= 64 || !w[0])
        return cmd_fail(s, i, "label '%s': expected 1 to 63 characters", w);
      a->label = w;
    } else {
      return cmd_fail(s, i, "unexpected '%s' (the label is already '%s'); usage: %s", w, a->label,
                      s->cur_cmd->usage);
    }
  }
  return CMD_OK;
}

/* A verdict other than a cycle, as the failure it is (frees orb). */
static int no_cycle(cmd_session *s, ss_orbit *orbp, const ss_orbit_opts *op, int use_run,
                    const char *fromtxt) {
  const ss_orbit orb = *orbp;
  const ss_orbit_opts o = *op;
  char sec[96];
  ss_fmt_section_text(&orb.section, sec, sizeof sec);
  if (orb.verdict == SS_ORBIT_STEADY) {
    ss_orbit_opts def;
    ss_orbit_opts_default(&def);
    double range = orb.z_hi - orb.z_lo;
    if (orb.level_missed)
      cmd_fail(s, -1, "no limit cycle found: the motion oscillates (w1 - v/r from %.6g to %.6g "
                      "rad/s on the transient) but never crosses the level w%d - v/r = %g rad/s "
                      "upward within %g s after it: choose a level inside that range, or leave "
                      "level out", orb.z_lo, orb.z_hi, orb.section.wheel + 1, orb.section.level,
               o.t_return_max);
    else if (isfinite(orb.decay))
      cmd_fail(s, -1, "no limit cycle: the oscillation decays by a factor %.4g per return to "
                      "the %s (%d returns): the drive settles to a steady state (equilibria "
                      "lists them)", orb.decay, sec, orb.nreturns);
    else if (orb.converged)
      cmd_fail(s, -1, "no limit cycle: shooting on the %s converges on the steady state itself "
                      "(w1 varies by less than %g rad/s on the orbit): the oscillation decays "
                      "(equilibria lists the states)", sec, o.amp_min);
    else if (!(range >= o.amp_min) && o.t_transient < def.t_transient)
      cmd_fail(s, -1, "no limit cycle found: on the %g s transient %s, w1 varied by less than "
                      "%g rad/s in the second half and no wheel stuck twice: too short to tell "
                      "a cycle from a steady state (until %g, the default, or longer)",
               o.t_transient, use_run ? "from the last run's end" : "from the initial state",
               o.amp_min, def.t_transient);
    else if (!(range >= o.amp_min))
      cmd_fail(s, -1, "no limit cycle: the motion %s is at a steady state (w1 varies by less "
                      "than %g rad/s over the second half of the %g s transient; equilibria "
                      "lists the states)",
               use_run ? "at the end of the last run" : "of the parameters", o.amp_min,
               o.t_transient);
    else
      cmd_fail(s, -1, "no limit cycle: the motion %s settles to a steady state (w1 varies by "
                      "%.3g rad/s over the second half of the %g s transient and does not come "
                      "back to the middle of that range within %g s; equilibria lists the "
                      "states)",
               use_run ? "at the end of the last run" : "of the parameters", range,
               o.t_transient, o.t_return_max);
    ss_orbit_free(orbp);
    return CMD_ERR;
  }
  if (orb.verdict == SS_ORBIT_IRREGULAR) {
    cmd_fail(s, -1, "not periodic: shooting found no orbit of 1 to %d returns to the %s (%s; "
                    "last residual %.2g, tolerance %g); %d returns of the transient stay up to "
                    "%.3g apart (relative to the coordinates' ranges); largest Lyapunov exponent "
                    "%+.3g 1/s%s", o.max_k, sec, fromtxt, orb.residual, o.tol, orb.nreturns,
             orb.spread, orb.lyapunov,
             orb.lyapunov > 0.01 ? ": chaotic" : orb.lyapunov < -0.01 ? ": still converging, try "
                                                                        "until T" : "");
    ss_orbit_free(orbp);
    return CMD_ERR;
  }
  return CMD_OK;
}

static int limitcycle_drive(cmd_session *s, int argc, char **argv);

int cmd_limitcycle(cmd_session *s, int argc, char **argv) {
  if (s->drv) return limitcycle_drive(s, argc, argv);
  cycle_args a = {0};
  ss_orbit_opts_default(&a.o);
  if (cycle_parse(s, argc, argv, &a)) return CMD_ERR;
  const char *label = a.label;
  int from = a.from;
  ss_orbit_opts o = a.o;
  if (from == 1 && cmd_need_run(s)) return CMD_ERR;
  /* the last run's end state when it was made with the current parameters */
  int use_run = from == 1 || (from == 0 && s->run && !s->run_partial &&
                              memcmp(&s->run->p, &s->p, sizeof s->p) == 0);
  if (from == 1 && memcmp(&s->run->p, &s->p, sizeof s->p) != 0)
    return cmd_fail(s, -1, "the last run was made with other parameters: run it again, or use "
                           "limitcycle from start");
  ss_orbit orb;
  ss_error e = {0, ""};
  double t0 = cmd_now_s();
  cmd_progress pc;
  cmd_progress_start(&pc, s, "limitcycle", "", 0);
  if (cmd_progress_on(s)) o.progress = cmd_progress_show, o.user = &pc;
  int rc = ss_orbit_find(&s->p, use_run ? &s->run->end : NULL, &o, s->stop, &orb, &e);
  cmd_progress_end(&pc);
  o.progress = NULL, o.user = NULL;
  double wall = cmd_now_s() - t0;
  if (rc == SS_EINTR) {
    ss_orbit_free(&orb);
    if (s->interactive) fputc('\n', s->out);
    cmd_fail(s, -1, "interrupted; no cycle stored");
    return CMD_INTR;
  }
  if (rc) {
    ss_orbit_free(&orb);
    if (ss_params_need_plain(&s->p, "limit cycles", NULL)) return cmd_fail(s, -1, "%s", e.msg);
    return cmd_fail(s, -1, "no limit cycle: %s", e.msg);
  }
  char fromtxt[96];
  if (use_run)
    snprintf(fromtxt, sizeof fromtxt, "from the last run's end (t = %.6g s)", s->run->end.t);
  else
    snprintf(fromtxt, sizeof fromtxt, "after a %.4g s transient from the initial state",
             orb.t_searched);
  if (orb.verdict == SS_ORBIT_STEADY || orb.verdict == SS_ORBIT_IRREGULAR)
    return no_cycle(s, &orb, &o, use_run, fromtxt);
  /* one period on a fine grid, for plot phase and export */
  ss_params pp = s->p;
  pp.dt = fmin(s->p.dt, orb.period / 2000);
  pp.maxpoints = 1e6;
  ss_run *path = NULL;
  if (ss_simulate_from(&pp, &orb.x0, orb.period, s->stop, &path, &e)) {
    ss_run_free(path);
    path = NULL;
  }
  char deflabel[64];
  if (!label) {
    snprintf(deflabel, sizeof deflabel, "M0=%.8g", s->p.M0);
    label = deflabel;
  }
  /* kept under its label (the same label replaced) */
  cmd_res_cycle v = {s->p, 0, orb, path};
  const cmd_result *kept = a.named ? cmd_result_keep_named(s, &cmd_kind_cycle, label, &v)
                                    : cmd_result_keep(s, &cmd_kind_cycle, label, &v);
  if (!kept) return cmd_fail(s, -1, "out of memory");
  const cmd_res_cycle *c = kept->value;
  print_cycle(s, label, &c->orb, fromtxt);
  if (!s->quiet)
    fprintf(s->out, "(%.0f ms; %ld integrator steps)\n", 1e3 * wall, orb.st.steps);
  { /* save: the cycle, found on the last run or from the initial state */
    static const char *const from_run[] = {"run", NULL};
    cmd_result_remember(s, kept, argc, argv, use_run ? from_run : NULL);
  }
  ss_fmt_cycle x = {label, &c->orb};
  return cmd_write_out(s, &a.of, write_cyc_csv, write_cyc_json, &x);
}

/* ---- The result it keeps (cmd_results.h) -------------------------------------- */

static void cycle_free(void *value) {
  cmd_res_cycle *c = value;
  ss_orbit_free(&c->orb);
  ss_run_free(c->path);
}

static void cycle_report(const cmd_result *r, cmd_report_parts *rp) {
  const cmd_res_cycle *c = r->value;
  if (rp->in->ncycles >= CMD_RES_CYCLES) return; /* named ones beyond: the first kept */
  rp->cycles[rp->in->ncycles] = (ss_report_cycle){r->name, &c->p, &c->orb};
  rp->in->cycles = rp->cycles, rp->in->ncycles++;
}

static const ss_params *cycle_params(const void *value) {
  return &((const cmd_res_cycle *)value)->p;
}

static size_t cycle_bytes(const void *value) {
  const cmd_res_cycle *c = value;
  size_t b = sizeof *c + c->orb.nev * sizeof(ss_event) + c->orb.nseries * sizeof(ss_orbit_series);
  for (size_t i = 0; i < c->orb.nseries; i++) b += c->orb.series[i].nturn * 2 * sizeof(double);
  if (c->path) b += sizeof *c->path + c->path->n * (sizeof(double) * (1 + SS_NY) + 2);
  return b;
}

static void cycle_describe(const void *value, ss_sbuf *sb) {
  const cmd_res_cycle *c = value;
  ss_sb_printf(sb, "cycle of %.6g s, %s", c->orb.period, ss_fmt_orbit_verdict(&c->orb));
}

static int cycle_write(FILE *f, const cmd_result *r) {
  ss_fmt_cycle x = {r->name, &((const cmd_res_cycle *)r->value)->orb};
  return ss_fmt_write_cycle(f, SS_FMT_CSV, &x);
}

/* The period, the extremes on the orbit, the free multipliers' moduli, the
 * stick fractions. */
static void cycle_headline(const void *value, cmd_headline *h) {
  const ss_orbit *o = &((const cmd_res_cycle *)value)->orb;
  cmd_headline_add(h, "period", "s", o->period);
  cmd_headline_add(h, "frequency", "Hz", o->freq);
  static const char *const names[] = {"w1", "w2", "twist", "Mshaft"};
  for (size_t j = 0; j < sizeof names / sizeof names[0]; j++)
    for (size_t i = 0; i < o->nseries; i++)
      if (strcmp(o->series[i].si->name, names[j]) == 0)
        cmd_headline_range(h, names[j], o->series[i].si->unit, o->series[i].min,
                           o->series[i].max);
  cmd_headline_multipliers(h, o);
  for (int w = 0; w < 2; w++) {
    char nm[48];
    snprintf(nm, sizeof nm, "stick fraction wheel %d", w + 1);
    cmd_headline_add(h, nm, "", o->stick_frac[w]);
  }
}

static const char *const cycle_plots[] = {"phase", NULL};
const cmd_result_kind cmd_kind_cycle = {
    .name = "cycle", .size = sizeof(cmd_res_cycle), .max = CMD_RES_CYCLES, .free = cycle_free,
    .plots = cycle_plots, .report = cycle_report, .params = cycle_params, .bytes = cycle_bytes,
    .describe = cycle_describe, .write = cycle_write, .headline = cycle_headline};

/* ---- limitcycle on a description (drive load) ------------------------------------ */

/* What `wheel NAME` named on a description: a contact (its index) or,
 * for a level section, an inertia's coordinate with its gear factor. */
typedef struct drive_section {
  const char *word; /* NULL: not given */
  int argi;
} drive_section;

static const char *contact_name(const ss_drive *d, int c) { return d->contact[c].name; }

/* The section of `section KIND` and `wheel WORD` on the description d: the
 * orbit options' section and wheel (and level, in the coordinate's rate). */
static int drive_section_opts(cmd_session *s, const ss_drive *d, const ss_system *sys,
                              const drive_section *ws, int level_given, ss_orbit_opts *o) {
  if (!ws->word) return CMD_OK; /* the wheel the transient finds */
  const char *w = ws->word;
  int c = -1;
  char *end;
  long k = strtol(w, &end, 10);
  if (end != w && !*end) {
    if (k < 1 || k > sys->nc)
      return cmd_fail(s, ws->argi, "wheel %s: drive %s has %d contact%s (1 .. %d, or a "
                      "contact's or inertia's name)", w, d->name, sys->nc, sys->nc == 1 ? "" : "s",
                      sys->nc);
    c = (int)k - 1;
  }
  for (int i = 0; i < d->n_contacts && c < 0; i++)
    if (strcmp(contact_name(d, i), w) == 0) c = i;
  int dof = -1;
  double g = 1;
  int in = c < 0 ? cmd_drive_inertia(s, w, &dof, &g) : -1;
  if (c < 0 && in >= 0) /* an inertia with a contact is that contact's wheel */
    for (int i = 0; i < d->n_contacts && c < 0; i++)
      if (d->contact[i].node == in) c = i;
  if (c >= 0) {
    o->wheel = c;
    return CMD_OK;
  }
  if (in < 0) {
    char list[512] = "";
    size_t used = 0;
    for (int i = 0; i < d->n_contacts; i++)
      used += (size_t)snprintf(list + used, used < sizeof list ? sizeof list - used : 0, "%s%s",
                               used ? ", " : "", contact_name(d, i));
    return cmd_fail(s, ws->argi, "wheel '%s' is neither a contact nor an inertia of drive %s "
                    "(contacts: %s; drive show lists the inertias)", w, d->name, list);
  }
  if (o->section == SS_SEC_STICK)
    return cmd_fail(s, ws->argi, "inertia %s carries no contact: it cannot stick (a level "
                    "section crosses its rate: section level wheel %s)", w, w);
  if (!(g > 0))
    return cmd_fail(s, ws->argi, "inertia %s turns against its coordinate (gear factor %g): "
                    "name an inertia of the same part that turns with it", w, g);
  o->section = SS_SEC_RATE;
  o->wheel = dof;
  if (level_given) o->level /= g; /* the inertia's rate to its coordinate's */
  return CMD_OK;
}

static void drive_section_text(const ss_drive *d, const ss_system *sys, const ss_section *sec,
                               const char *inertia, char *buf, size_t size) {
  (void)sys;
  if (sec->kind == SS_SEC_STICK)
    snprintf(buf, size, "stick entries of contact %s", contact_name(d, sec->wheel));
  else if (sec->kind == SS_SEC_LEVEL)
    snprintf(buf, size, "upward crossings of contact %s's wheel rate = rolling %+.6g rad/s",
             contact_name(d, sec->wheel), sec->level);
  else
    snprintf(buf, size, "upward crossings of w.%s = rolling %+.6g rad/s", inertia ? inertia : "?",
             sec->level);
}

static void print_drive_cycle(cmd_session *s, const ss_drive *d, const ss_system *sys,
                              const char *label, const ss_orbit *o, const char *sec,
                              const char *from) {
  fprintf(s->out, "Limit cycle %s on drive %s: %s%s\n", label, d->name, ss_fmt_orbit_verdict(o),
          o->stability == SS_STAB_UNSTABLE ? ": a transient does not stay on it" : "");
  fprintf(s->out, "  period      %.7g s   (frequency %.5g Hz), %d return%s to the section\n",
          o->period, o->freq, o->k, o->k == 1 ? "" : "s");
  fprintf(s->out, "  shooting    Newton on the %s,\n              %s:\n"
                  "              %d iteration%s, residual %.2g (tolerance %g);\n"
                  "              %d coordinates, %d reduced (the rigid rotations removed)\n",
          sec, from, o->iterations, o->iterations == 1 ? "" : "s", o->residual, o->tol, sys->n,
          o->nred);
  print_multipliers(s, o);
  fprintf(s->out, "  largest     free |mu| = %.6g: %s\n", o->mu_max,
          o->stability == SS_STAB_STABLE     ? "inside the unit circle, stable"
          : o->stability == SS_STAB_UNSTABLE ? "outside the unit circle, UNSTABLE"
                                             : "on the unit circle (not hyperbolic)");
  for (int c = 0; c < sys->nc; c++)
    fprintf(s->out, "  %-11s %s %.1f %% of the period stuck (%d entr%s)\n", c ? "" : "stuck",
            contact_name(d, c), 100 * o->stick_frac[c], o->nstick[c],
            o->nstick[c] == 1 ? "y" : "ies");
  print_events(s, o, d);
  fprintf(s->out, "Every series on one period (extremes located on the integrator's dense "
                  "output):\n");
  series_table(s, o, 0);
}

static int limitcycle_drive(cmd_session *s, int argc, char **argv) {
  ss_orbit_opts o;
  ss_orbit_opts_default(&o);
  const char *label = NULL, *name = NULL; /* as NAME */
  int from = 0, level_given = 0;
  drive_section ws = {NULL, 0};
  out_file of = {0};
  for (int i = 1; i < argc; i++) {
    int opt = opt_lookup(ana_cycle_opts, argv[i]);
    if (opt == LO_TO) { /* the cycle's file (cmd_drive_cmds.c writes it) */
      int n = cmd_take_to(s, argc, argv, i, &of);
      if (n < 0) return CMD_ERR;
      i += n - 1;
      continue;
    }
    if (opt == LO_AS) {
      if (name)
        return cmd_fail(s, i, "the cycle is already named '%s'; usage: %s", name,
                        s->cur_cmd->usage);
      if (cmd_take_as(s, argc, argv, i, &cmd_kind_dcycle, &name) < 0) return CMD_ERR;
      i++;
      continue;
    }
    if (opt == LO_WHEEL) {
      if (i + 1 >= argc)
        return cmd_fail(s, i, "wheel needs a contact's or inertia's name; usage: %s",
                        s->cur_cmd->usage);
      ws.word = argv[i + 1], ws.argi = i + 1;
      i++;
      continue;
    }
    if (opt >= 0) {
      double x;
      if (opt_value(s, argc, argv, i, &ana_cycle_opts[opt], &x)) return CMD_ERR;
      switch (opt) {
      case LO_FROM: from = (int)x + 1; break;
      case LO_SECTION: o.section = x == 0 ? SS_SEC_STICK : SS_SEC_LEVEL; break;
      case LO_UNTIL: o.t_transient = x; break;
      case LO_LEVEL: o.level = x, level_given = 1; break;
      default: o.tol = x; break; /* LO_TOL */
      }
      i++;
    } else if (!label) {
      if (strlen(argv[i]) >= 64 || !argv[i][0])
        return cmd_fail(s, i, "label '%s': expected 1 to 63 characters", argv[i]);
      label = argv[i];
    } else {
      return cmd_fail(s, i, "unexpected '%s' (the label is already '%s'); usage: %s", argv[i],
                      label, s->cur_cmd->usage);
    }
  }
  const ss_system *sys;
  const ss_drive *d;
  ss_error e = {0, ""};
  if (cmd_drive_system(s, &sys, &d, &e)) return cmd_fail(s, -1, "%s", e.msg);
  if (drive_section_opts(s, d, sys, &ws, level_given, &o)) return CMD_ERR;
  const ss_run *run = cmd_drive_last_run(s);
  if (from == 1 && !run) return cmd_fail(s, -1, "no run on drive %s yet: run T first, or "
                                         "limitcycle from start", d->name);
  if (from == 1 && run->partial)
    return cmd_fail(s, -1, "the last run on drive %s is partial: run it again, or use "
                    "limitcycle from start", d->name);
  ss_quantity *q = calloc(SS_ORBIT_QTY_MAX, sizeof *q);
  ss_orbit *orb = calloc(1, sizeof *orb);
  if (!q || !orb) {
    free(q), free(orb);
    return cmd_fail(s, -1, "out of memory");
  }
  o.qty = q;
  o.nqty = cmd_drive_quantities(s, q, SS_ORBIT_QTY_MAX);
  double t0 = cmd_now_s();
  cmd_progress pc;
  cmd_progress_start(&pc, s, "limitcycle", "", 0);
  if (cmd_progress_on(s)) o.progress = cmd_progress_show, o.user = &pc;
  int rc = ss_sys_orbit_find(sys, &s->p, from == 1 ? &run->sys_end : NULL, &o, s->stop, orb, &e);
  cmd_progress_end(&pc);
  o.progress = NULL, o.user = NULL;
  double wall = cmd_now_s() - t0;
  char fromtxt[96], sec[160];
  if (from == 1)
    snprintf(fromtxt, sizeof fromtxt, "from the last run's end (t = %.6g s)", run->sys_end.t);
  else
    snprintf(fromtxt, sizeof fromtxt, "after a %.4g s transient from the rolling state",
             orb->t_searched);
  const char *inertia = NULL;
  if (ws.word && orb->section.kind == SS_SEC_RATE) inertia = ws.word;
  drive_section_text(d, sys, &orb->section, inertia, sec, sizeof sec);
  if (rc == SS_EINTR) {
    cmd_fail(s, -1, "interrupted; no cycle");
    rc = CMD_INTR;
  } else if (rc) {
    rc = cmd_fail(s, -1, "no limit cycle on drive %s: %s", d->name, e.msg);
  } else if (orb->verdict == SS_ORBIT_STEADY) {
    if (orb->level_missed)
      rc = cmd_fail(s, -1, "no limit cycle found on drive %s: the motion oscillates (%.6g to "
                    "%.6g rad/s on the transient) but never crosses the %s within %g s: "
                    "choose a level inside that range, or leave level out", d->name, orb->z_lo,
                    orb->z_hi, sec, o.t_return_max);
    else if (isfinite(orb->decay))
      rc = cmd_fail(s, -1, "no limit cycle on drive %s: the oscillation decays by a factor "
                    "%.4g per return to the %s (%d returns): the drive settles to a steady "
                    "state", d->name, orb->decay, sec, orb->nreturns);
    else
      rc = cmd_fail(s, -1, "no limit cycle on drive %s: the motion %s is at or settles to a "
                    "steady state (its rate varies by %.3g rad/s over the second half of the "
                    "%g s transient)", d->name, from == 1 ? "at the end of the last run" :
                    "from the rolling state", orb->z_hi - orb->z_lo, o.t_transient);
  } else if (orb->verdict == SS_ORBIT_IRREGULAR) {
    rc = cmd_fail(s, -1, "not periodic on drive %s: shooting found no orbit of 1 to %d returns "
                  "to the %s (%s; last residual %.2g, tolerance %g); %d returns of the "
                  "transient stay up to %.3g apart; largest Lyapunov exponent %+.3g 1/s",
                  d->name, o.max_k, sec, fromtxt, orb->residual, o.tol, orb->nreturns,
                  orb->spread, orb->lyapunov);
  } else {
    char deflabel[64];
    if (!label) {
      snprintf(deflabel, sizeof deflabel, "%s", name ? name : d->name);
      label = deflabel;
    }
    print_drive_cycle(s, d, sys, label, orb, sec, fromtxt);
    if (!s->quiet)
      fprintf(s->out, "(%.0f ms; %ld integrator steps)\n", 1e3 * wall, orb->st.steps);
    rc = cmd_drive_cycle_done(s, &of, label, orb);
    if (rc == CMD_OK && name) rc = cmd_drive_keep_cycle(s, name, sys, orb, from == 1, argc, argv);
  }
  ss_orbit_free(orb);
  free(orb);
  free(q);
  return rc;
}
