/* fatigue: the rainflow count and Miner damage of a torque series over the
 * last limit cycle, the last run or a window of it (the analysis library's
 * ana_fatigue.c), printed per range bin and written with `to FILE.csv|.json`
 * from the field table below. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_args.h"
#include "cmd_analysis.h"
#include "cmd_journal.h"
#include "cmd_drive.h"

FMT_WRITERS(write_fat, ss_fmt_write_fatigue, ss_fmt_fatigue)

/* fatigue's options (parsing and completion). */
enum { FO_CYCLE, FO_RUN, FO_FROM, FO_K, FO_SREF, FO_NREF, FO_D, FO_BINS, FO_AS, FO_TO, FO_N };
const cmd_opt ana_fatigue_opts[FO_N + 1] = {
    [FO_CYCLE] = {"cycle", "", NULL, NULL,
                  "the window: the last limit cycle, one period counted as periodic, so damage "
                  "per second is that of steady operation (the default when limitcycle was run "
                  "on the last run)", NULL, 0, 0, 0},
    [FO_RUN] = {"run", "", NULL, NULL,
                "the window: the whole last run (the default otherwise); residue as half cycles",
                NULL, 0, 0, 0},
    [FO_FROM] = {"from", "num =to num", NULL, "T0 to T1",
                 "the window: T0 to T1 s of the last run (0 <= T0 < T1)", NULL, 0, 0, 0},
    [FO_K] = {"k", "num", NULL, "K", "the S-N curve's slope exponent (default 5)", NULL,
              CMD_GT(0)},
    [FO_SREF] = {"Sref", "num", NULL, "MPA",
                 "the S-N curve's reference stress range (default 100 MPa)", "MPa", CMD_GT(0)},
    [FO_NREF] = {"Nref", "num", NULL, "N", "cycles at Sref (default 2e6)", NULL, CMD_GT(0)},
    [FO_D] = {"d", "num", NULL, "METRES", "the solid round axle's diameter in metres (default 0.16 m, 160 mm)",
              "m", CMD_OPEN(0, 2)},
    [FO_BINS] = {"bins", "whole", NULL, "N", "range bins of the table (default 10)", NULL,
                 CMD_IN(1, 1000)},
    [FO_AS] = {"as", "text", NULL, "NAME",
               "keeps the count under NAME until drop NAME (show results; compare A B puts two "
               "lives side by side)", NULL, 0, 0, 0},
    [FO_TO] = CMD_OPT_TO("also writes the bins (.csv) or everything with every cycle (.json)"),
    [FO_N] = CMD_OPT_END};

typedef struct fat_args {
  const ss_series_info *si;
  int window; /* 0 default, 1 cycle, 2 run, 3 from..to */
  int window_i, series_i;
  double t0, t1;
  long nbins;
  ss_sn_curve sn;
  double d_axle;
  out_file of;
  const char *name; /* as NAME */
} fat_args;

#define TWICE "the window is given twice; accepted one of cycle, run, from T0 to T1"

/* The window at word i (FO_CYCLE, FO_RUN, FO_FROM T0 to T1); returns the
 * words used or -1. */
static int fat_window(cmd_session *s, int argc, char **argv, int i, int opt, fat_args *a) {
  if (a->window) return cmd_fail(s, i, TWICE), -1;
  if (opt != FO_FROM) {
    a->window = opt == FO_CYCLE ? 1 : 2, a->window_i = i;
    return 1;
  }
  if (i + 3 >= argc || strcmp(argv[i + 2], "to") != 0)
    return cmd_fail(s, i, "expected 'from T0 to T1' (times in s); usage: %s", s->cur_cmd->usage), -1;
  if (cmd_arg_double(s, argv, i + 1, "T0", &a->t0) || cmd_arg_double(s, argv, i + 3, "T1", &a->t1))
    return -1;
  if (!(a->t0 >= 0) || !(a->t1 > a->t0))
    return cmd_fail(s, i + 3, "from %s to %s s: expected 0 <= T0 < T1", argv[i + 1], argv[i + 3]), -1;
  a->window = 3, a->window_i = i;
  return 4;
}

/* An S-N option, bins or to at word i (FO_*); returns the words used or -1. */
static int fat_option(cmd_session *s, int argc, char **argv, int i, int opt, fat_args *a) {
  const char *w = argv[i];
  ss_sn_curve *sn = &a->sn;
  if (opt == FO_TO) return cmd_take_to(s, argc, argv, i, &a->of);
  if (opt == FO_AS) return cmd_take_as(s, argc, argv, i, &cmd_kind_fatigue, &a->name);
  double x;
  if (opt_value(s, argc, argv, i, &ana_fatigue_opts[opt], &x)) return -1;
  if (opt == FO_BINS) return a->nbins = (long)x, 2;
  /* FO_K, FO_SREF, FO_NREF, FO_D: a number in the table's range */
  double *dst = opt == FO_K      ? &sn->k
                : opt == FO_SREF ? &sn->S_ref
                : opt == FO_NREF ? &sn->N_ref
                : opt == FO_D    ? &a->d_axle
                                 : NULL;
  if (!dst) return cmd_fail(s, i, "fatigue: option '%s' is not a number option", w), -1;
  *dst = x;
  if (opt == FO_SREF) sn->S_ref *= 1e6;
  return 2;
}

static int fat_parse(cmd_session *s, int argc, char **argv, fat_args *a) {
  for (int i = 1; i < argc; i++) {
    const char *w = argv[i];
    int opt = opt_lookup(ana_fatigue_opts, w), n;
    if (opt >= 0) {
      int win = opt == FO_CYCLE || opt == FO_RUN || opt == FO_FROM;
      n = win ? fat_window(s, argc, argv, i, opt, a) : fat_option(s, argc, argv, i, opt, a);
      if (n < 0) return CMD_ERR;
      i += n - 1;
    } else if (s->drv && i == 1 && a->series_i == 1) {
      continue; /* a description's series: cmd_fatigue took it */
    } else if (a->series_i < 0 && i == 1) {
      if (cmd_arg_series(s, argv, i, &a->si)) return CMD_ERR;
      if (strcmp(a->si->unit, "Nm") != 0)
        return cmd_fail(s, i, "%s is in %s, not a torque: fatigue counts a torque in Nm (Mshaft, "
                              "Mcoupling, Mt1, Mt2, Mm)",
                        a->si->name, *a->si->unit ? a->si->unit : "no unit");
      a->series_i = i;
    } else {
      return cmd_fail(s, i, "unexpected '%s'; usage: %s", w, s->cur_cmd->usage);
    }
  }
  if (a->d_axle > 0) a->sn.stress_per_unit = ss_shaft_stress_per_torque(a->d_axle);
  return CMD_OK;
}

/* Index of the last limit cycle when it was computed for the session's
 * current parameters, or -1. */
static const cmd_result *cycle_current(cmd_session *s) {
  const cmd_result *r = cmd_result_last(s, &cmd_kind_cycle);
  const cmd_res_cycle *c = r ? r->value : NULL;
  return c && memcmp(&c->p, &s->p, sizeof s->p) == 0 && c->orb.verdict == SS_ORBIT_CYCLE ? r
                                                                                     : NULL;
}

/* The window counted: the cycle ci (window 1), the run (2) or t0 .. t1 of
 * it (3), described in wdesc; sets t0, t1 and *periodic. */
static int fat_resolve(cmd_session *s, char **argv, fat_args *a, const cmd_result **cip,
                       int *periodic, char *wdesc, size_t size) {
  const cmd_result *ci = cycle_current(s);
  const cmd_res_cycle *cyc = ci ? ci->value : NULL;
  *cip = ci, *periodic = 0;
  if (a->window == 1 && !ci)
    return cmd_fail(s, a->window_i, "no limit cycle for the current parameters: use limitcycle "
                                    "first");
  if (a->window == 0) a->window = ci ? 1 : 2;
  if (a->window == 1 && cyc->orb.stability != SS_STAB_STABLE)
    return cmd_fail(s, a->window_i, "the limit cycle %s is unstable (largest multiplier %.4g): the "
                                    "drive does not stay on it; count a run instead (fatigue run)",
                    ci->name, cyc->orb.mu_max);
  if (a->window != 1 && cmd_need_run(s)) return CMD_ERR;
  const ss_run *run = s->run;
  if (a->window != 1 && run->n < 3)
    return cmd_fail(s, -1, "the last run has %zu output points: too short", run->n);
  if (a->window == 1) {
    const ss_orbit *c = &cyc->orb;
    a->t0 = 0, a->t1 = c->period, *periodic = 1;
    snprintf(wdesc, size, "the limit cycle %s: one period of %.6f s, from its %zu exact "
                          "turning points (independent of dt), counted as periodic",
             ci->name, c->period, ss_orbit_series_find(c, a->si->name)->nturn);
  } else if (a->window == 2) {
    a->t0 = run->t[0], a->t1 = run->t[run->n - 1];
    snprintf(wdesc, size, "the whole last run: t = %.4f .. %.4f s, residue as half cycles", a->t0,
             a->t1);
  } else {
    if (a->t1 > run->t[run->n - 1] * (1 + 1e-12))
      return cmd_fail(s, a->window_i + 3, "T1 = %s s is beyond the end of the last run (%g s)",
                      argv[a->window_i + 3], run->t[run->n - 1]);
    snprintf(wdesc, size, "t = %.4f .. %.4f s of the last run, residue as half cycles", a->t0,
             a->t1);
  }
  return CMD_OK;
}

/* The count, the damage and the histogram with its damage per bin (the
 * arrays are the caller's to free, also on failure). */
typedef struct fat_out {
  ss_rainflow rf;
  ss_damage d;
  double *edges, *counts, *bdam;
} fat_out;

/* The histogram of o's count and its damage per bin (rc: the count's
 * status; the count is freed on failure). */
static int fat_bins(cmd_session *s, const fat_args *a, int rc, const ss_error *ce, fat_out *o) {
  ss_error e = {0, ""};
  if (rc) {
    ss_rainflow_free(&o->rf);
    return cmd_fail(s, -1, "%s", ce->msg);
  }
  o->edges = calloc((size_t)a->nbins + 1, sizeof *o->edges);
  o->counts = calloc((size_t)a->nbins, sizeof *o->counts);
  o->bdam = calloc((size_t)a->nbins, sizeof *o->bdam);
  if (!o->edges || !o->counts || !o->bdam) {
    ss_rainflow_free(&o->rf);
    return cmd_fail(s, -1, "out of memory");
  }
  if (o->rf.n > 0 && ss_rainflow_histogram(&o->rf, (int)a->nbins, 0, o->edges, o->counts, &e)) {
    ss_rainflow_free(&o->rf);
    return cmd_fail(s, -1, "%s", e.msg);
  }
  ss_miner_bins(&o->rf, &a->sn, (int)a->nbins, o->edges, o->bdam);
  return CMD_OK;
}

static int fat_compute(cmd_session *s, const fat_args *a, const cmd_result *ci, int periodic,
                       fat_out *o) {
  ss_error e = {0, ""};
  memset(&o->rf, 0, sizeof o->rf);
  int rc = a->window == 1
               ? ss_orbit_fatigue(&((const cmd_res_cycle *)ci->value)->orb, a->si->name, &a->sn,
                                  &o->rf, &o->d, &e)
               : ss_run_fatigue(s->run, a->si, a->t0, a->t1, 0, periodic, &a->sn, &o->rf, &o->d,
                                &e);
  return fat_bins(s, a, rc, &e, o);
}

static void print_fatigue(cmd_session *s, const fat_args *a, const ss_fmt_fatigue *x, const char *wdesc) {
  const ss_sn_curve *sn = &a->sn;
  const ss_damage *d = x->d;
  const ss_rainflow *rf = x->rf;
  fprintf(s->out, "Rainflow count (ASTM E1049) of %s [%s]\n", a->si->name, a->si->unit);
  cmd_say(s, 2, "over %s", wdesc);
  cmd_say(s, 0,
          "S-N curve: N = %g (%g MPa / S)^%g cycles, no endurance limit%s; stress range S = 16 "
          "M/(pi d^3) in a solid round axle of d = %.4g m (%.1f Pa per Nm).",
          sn->N_ref, sn->S_ref / 1e6, sn->k, sn->S_cut > 0 ? " (cut-off set)" : "",
          ss_shaft_diameter(sn->stress_per_unit), sn->stress_per_unit);
  ss_sn_curve sn0;
  ss_sn_curve_default(&sn0);
  int is_def = memcmp(&sn0, sn, sizeof *sn) == 0;
  cmd_say(s, 0, "%s: k = 5, 100 MPa at 2e6 cycles (the IIW shear curve FAT 100), d = 0.16 m, "
                "are placeholders: a real axle's assessment uses its own material and detail "
                "data (EN 13103/13104, notch factors at the wheel seats).",
          is_def ? "These defaults" : "Changed from the defaults, which");
  emit_table et;
  emit_table_init(&et, ss_fmt_bin_fields, ss_fmt_bin_nfields);
  double csum = 0;
  for (int i = 0; i < (rf->n ? x->nbins : 0); i++) {
    emit_table_row(&et, &i, x);
    csum += x->counts[i];
  }
  char c3[64], c4[64];
  const char *row[] = {"all", "", "", ss_emit_dec(csum, 1, c3, sizeof c3),
                       ss_emit_sig(d->damage, 4, c4, sizeof c4), rf->n ? "100" : "-"};
  cmd_table_row(&et.t, row);
  cmd_table_show(s, &et.t, 2);
  emit_table_free(&et);
  cmd_say(s, 2, "cycles: %g (%g full and %g half cycles) from %zu reversals; largest stress "
                "range %.2f MPa",
          d->cycles, rf->full, rf->half, rf->n_reversals, d->S_max / 1e6);
  fprintf(s->out, "  damage: %.4g over %.5g s = %.4g per second\n", d->damage, d->duration,
          d->per_second);
  if (isfinite(d->life_h))
    fprintf(s->out, "  life:   %.4g h (%.4g s) of operation in this state until damage 1\n",
            d->life_h, d->life_s);
  else
    fprintf(s->out, "  life:   unlimited (no damaging cycle)\n");
}

/* fatigue on a drive description: a shaft's or gear's torque LINK.M (the
 * first elastic link's by default) over its last run or a window of it,
 * reversals from the dense output for a series affine in the state (the
 * link torques; ss_lin_fatigue), else off the output points.  Not kept as
 * a result. */
static int drive_fatigue(cmd_session *s, int argc, char **argv) {
  fat_args a;
  memset(&a, 0, sizeof a);
  a.window_i = a.series_i = -1;
  a.nbins = 10;
  ss_sn_curve_default(&a.sn);
  cmd_dser ds = {0};
  int found = 0;
  if (argc > 1 && opt_lookup(ana_fatigue_opts, argv[1]) < 0) {
    if (!cmd_drive_dser_find(s, argv[1], &ds))
      return cmd_fail(s, 1, "'%s' is not a series of drive %s: show lists them (LINK.M, the "
                      "torque of a shaft or gear stage)", argv[1], cmd_drive_desc(s)->name);
    if (strcmp(ds.unit, "Nm") != 0)
      return cmd_fail(s, 1, "%s is in %s, not a torque: fatigue counts a torque in Nm (LINK.M, "
                      "CONTACT.Mt, MOTOR.M)", argv[1], *ds.unit ? ds.unit : "no unit");
    a.series_i = 1, found = 1;
  }
  for (int i = 1; !found && cmd_drive_series_at(s, i, &ds); i++) found = ds.torque;
  if (!found)
    return cmd_fail(s, -1, "drive %s has no elastic shaft or gear: name a torque (CONTACT.Mt, "
                    "MOTOR.M)", cmd_drive_desc(s)->name);
  ss_series_info si = {ds.name, ds.unit, ds.name, ds.desc, NULL, NULL};
  a.si = &si;
  if (fat_parse(s, argc, argv, &a)) return CMD_ERR;
  if (a.window == 1)
    return cmd_fail(s, a.window_i, "fatigue cycle is not counted on a description yet (its "
                    "limit cycle keeps no turning points): fatigue run, or from T0 to T1, counts "
                    "a run on the dense output");
  if (a.name) return cmd_fail(s, -1, "fatigue ... as NAME is not kept on a description yet");
  const ss_run *run = cmd_drive_last_run(s);
  if (!run) return cmd_fail(s, -1, "no run on drive %s yet: run T first", cmd_drive_desc(s)->name);
  if (run->n < 3) return cmd_fail(s, -1, "the last run has %zu output points: too short", run->n);
  ss_lin_series ls;
  int lin = cmd_drive_series_linear(s, run, ds.name, &ls);
  char how[96], wdesc[240];
  if (lin)
    snprintf(how, sizeof how, "turning points on the integrator's dense output (independent of dt)");
  else
    snprintf(how, sizeof how, "reversals at the output points (dt = %g s)", run->p.dt);
  if (a.window != 3) {
    a.t0 = run->t[0], a.t1 = run->t[run->n - 1];
    snprintf(wdesc, sizeof wdesc, "the whole last run on drive %s: t = %.4f .. %.4f s, residue "
             "as half cycles, %s", cmd_drive_desc(s)->name, a.t0, a.t1, how);
  } else {
    if (a.t1 > run->t[run->n - 1] * (1 + 1e-12))
      return cmd_fail(s, a.window_i + 3, "T1 = %s s is beyond the end of the last run (%g s)",
                      argv[a.window_i + 3], run->t[run->n - 1]);
    snprintf(wdesc, sizeof wdesc, "t = %.4f .. %.4f s of the last run on drive %s, residue as "
             "half cycles, %s", a.t0, a.t1, cmd_drive_desc(s)->name, how);
  }
  fat_out o = {0};
  ss_error e = {0, ""};
  int rc;
  if (lin) {
    rc = ss_lin_fatigue(run, &ls, a.t0, a.t1, 0, 0, &a.sn, &o.rf, &o.d, &e);
  } else {
    double *v = malloc(sizeof *v * run->n);
    if (!v) return cmd_fail(s, -1, "out of memory");
    cmd_drive_series_fill(s, run, ds.name, v);
    rc = ss_values_fatigue(run, v, a.t0, a.t1, 0, 0, &a.sn, &o.rf, &o.d, &e);
    free(v);
  }
  rc = fat_bins(s, &a, rc, &e, &o);
  if (rc == CMD_OK) {
    ss_fmt_fatigue x = {ds.name, ds.unit, a.window == 3 ? "window" : "run", a.t0, a.t1, 0, &a.sn,
                        &o.d, &o.rf, (int)a.nbins, o.edges, o.counts, o.bdam};
    print_fatigue(s, &a, &x, wdesc);
    rc = cmd_write_out(s, &a.of, write_fat_csv, write_fat_json, &x);
  }
  ss_rainflow_free(&o.rf);
  free(o.edges), free(o.counts), free(o.bdam);
  return rc;
}

int cmd_fatigue(cmd_session *s, int argc, char **argv) {
  if (s->drv) return drive_fatigue(s, argc, argv);
  fat_args a;
  memset(&a, 0, sizeof a);
  a.si = ss_series_find("Mshaft");
  a.window_i = a.series_i = -1;
  a.nbins = 10;
  ss_sn_curve_default(&a.sn);
  if (fat_parse(s, argc, argv, &a)) return CMD_ERR;
  if (!cmd_results_get(s)) return cmd_fail(s, -1, "out of memory");
  const cmd_result *ci;
  int periodic;
  char wdesc[200];
  if (fat_resolve(s, argv, &a, &ci, &periodic, wdesc, sizeof wdesc)) return CMD_ERR;
  fat_out o = {0};
  if (fat_compute(s, &a, ci, periodic, &o)) {
    free(o.edges), free(o.counts), free(o.bdam);
    return CMD_ERR;
  }
  int window = a.window;
  const ss_run *run = s->run;
  const ss_series_info *si = a.si;

  /* store (the rainflow count owned by the store from now on) */
  cmd_res_fatigue v = {.p = window == 1 ? s->p : run->p, .t0 = a.t0, .t1 = a.t1,
                       .periodic = periodic, .sn = a.sn, .damage = o.d, .rf = o.rf};
  snprintf(v.series, sizeof v.series, "%s", si->name);
  char slot[96] = "run";
  if (window == 1) cmd_result_slot(ci, slot, sizeof slot);
  const cmd_result *kept = a.name ? cmd_result_keep_named(s, &cmd_kind_fatigue, a.name, &v)
                                  : cmd_result_keep(s, &cmd_kind_fatigue, NULL, &v);
  if (!kept) {
    free(o.edges), free(o.counts), free(o.bdam);
    return cmd_fail(s, -1, "out of memory");
  }
  const cmd_res_fatigue *fv = kept->value;

  ss_fmt_fatigue x = {si->name, si->unit, window == 1 ? "cycle" : window == 2 ? "run" : "window", a.t0,
               a.t1, periodic, &a.sn, &o.d, &fv->rf, (int)a.nbins, o.edges, o.counts, o.bdam};
  print_fatigue(s, &a, &x, wdesc);
  { /* save: counted on the limit cycle or on the last run */
    const char *const from[] = {slot, NULL};
    cmd_result_remember(s, kept, argc, argv, from);
  }
  int rcw = cmd_write_out(s, &a.of, write_fat_csv, write_fat_json, &x);
  free(o.edges), free(o.counts), free(o.bdam);
  return rcw;
}

/* ---- The result it keeps (cmd_results.h) -------------------------------------- */

static void fatigue_free(void *value) { ss_rainflow_free(&((cmd_res_fatigue *)value)->rf); }

static void fatigue_report(const cmd_result *r, cmd_report_parts *rp) {
  const cmd_res_fatigue *v = r->value;
  rp->fatigue = (ss_report_fatigue){v->series, v->t0, v->t1, v->periodic, v->sn, v->damage};
  rp->in->fatigue = &rp->fatigue;
}

static const ss_params *fatigue_params(const void *value) {
  return &((const cmd_res_fatigue *)value)->p;
}

static size_t fatigue_bytes(const void *value) {
  const cmd_res_fatigue *v = value;
  return sizeof *v + v->rf.n * sizeof v->rf.c[0];
}

static void fatigue_describe(const void *value, ss_sbuf *sb) {
  const cmd_res_fatigue *v = value;
  ss_sb_printf(sb, "fatigue of %s, %s %g..%g s", v->series, v->periodic ? "cycle" : "run", v->t0,
               v->t1);
}

/* The life, the damage rate, the cycles counted and the largest range. */
static void fatigue_headline(const void *value, cmd_headline *h) {
  const cmd_res_fatigue *v = value;
  cmd_headline_add(h, "fatigue life", "h", v->damage.life_h);
  cmd_headline_add(h, "damage per second", "1/s", v->damage.per_second);
  cmd_headline_add(h, "cycles counted", "", v->damage.cycles);
  cmd_headline_add(h, "largest stress range", "MPa", v->damage.S_max / 1e6);
  cmd_headline_add(h, "window counted", "s", v->damage.duration);
}

const cmd_result_kind cmd_kind_fatigue = {
    .name = "fatigue", .size = sizeof(cmd_res_fatigue), .max = 1, .free = fatigue_free,
    .report = fatigue_report, .params = fatigue_params, .bytes = fatigue_bytes,
    .describe = fatigue_describe, .headline = fatigue_headline};
