/* `control`: the drive with and without the adhesion controller (set control
 * slip; the model's model_eom.c) at one or more motor torques M0 -- stick events
 * after the controller has settled, the adhesion used, the axle torque's
 * range and the axle's fatigue life -- as a table, CSV/JSON, a figure of both
 * time histories over each other, and a section of the report. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cmd_args.h"
#include "cmd.h"
#include "cmd_emit.h"
#include "cmd_results.h"
#include "stickslip/plot.h"

typedef struct ctl_opts {
  double M0[CMD_RES_CTL];
  int n;
  double T, settle, w0, w1; /* s: run length, settling time, figure window */
  out_file of;
  const char *fig;
  int fig_arg;
  int given; /* M0 values were given */
} ctl_opts;

/* control's options: the parser below, completion, help and the reference. */
enum { CT_T, CT_SETTLE, CT_WINDOW, CT_TO, CT_PLOT, CT_N };
static const cmd_opt control_opts[CT_N + 1] = {
    [CT_T] = {"T", "num", NULL, "S", "the length of each run (default 10 s)", "s",
              0, 1e4, CMD_R_LO | CMD_R_HI | CMD_R_LO_OPEN},
    [CT_SETTLE] = {"settle", "num", NULL, "S",
                   "what is measured starts after S s, once the controller has settled "
                   "(default 3 s, or T/2 when T <= 3 s; below T)", "s", 0, 0, CMD_R_LO},
    [CT_WINDOW] = {"window", "num num", NULL, "T0 T1",
                   "the figure's time window (default 0 to 2 s, or to T when T < 2 s; "
                   "0 <= T0 < T1 <= T)", NULL, 0, 0, 0},
    [CT_TO] = CMD_OPT_TO("also writes the table"),
    [CT_PLOT] = {"plot", "file", NULL, "FILE",
                 "writes wheel 1's speed and the axle torque of both runs over each other for "
                 "the window (.png, .svg or .pdf)", NULL, 0, 0, 0},
    [CT_N] = CMD_OPT_END};

static int parse(cmd_session *s, int argc, char **argv, ctl_opts *o) {
  *o = (ctl_opts){.T = 10, .settle = NAN, .w0 = 0, .w1 = NAN};
  for (int i = 1; i < argc; i++) {
    const char *k = argv[i];
    if (strcmp(k, "to") == 0) {
      int used = cmd_take_to(s, argc, argv, i, &o->of);
      if (used < 0) return CMD_ERR;
      i += used - 1;
      continue;
    }
    if (strcmp(k, "plot") == 0) {
      if (cmd_need_value(s, argc, argv, i, "a file name FILE.png|svg|pdf")) return CMD_ERR;
      o->fig = argv[++i];
      o->fig_arg = i;
      continue;
    }
    int opt = opt_lookup(control_opts, k);
    if (opt == CT_T || opt == CT_SETTLE) {
      if (opt_value(s, argc, argv, i, &control_opts[opt], opt == CT_T ? &o->T : &o->settle))
        return CMD_ERR;
      i++;
      continue;
    }
    if (strcmp(k, "window") == 0) {
      if (i + 2 >= argc) return cmd_need_value(s, i + 1, argv, i, "two times T0 T1 (s)");
      if (cmd_arg_double(s, argv, i + 1, "window start", &o->w0) ||
          cmd_arg_double(s, argv, i + 2, "window end", &o->w1))
        return CMD_ERR;
      i += 2;
      continue;
    }
    double m;
    ss_error e;
    if (ss_parse_double(k, &m, &e)) {
      char list[256];
      return cmd_fail(s, i, "'%s' is neither a motor torque M0 (Nm) nor an option: accepted M0 "
                            "values, %s", k, opt_names(control_opts, NULL, list, sizeof list));
    }
    if (o->n == CMD_RES_CTL) return cmd_fail(s, i, "at most %d values of M0", CMD_RES_CTL);
    o->M0[o->n++] = m;
  }
  o->given = o->n > 0;
  if (o->n == 0) o->M0[0] = 15300, o->M0[1] = 17000, o->n = 2;
  /* the defaults adapt to a short run (the help says how) */
  if (isnan(o->settle)) o->settle = o->T > 3 ? 3 : o->T / 2;
  if (isnan(o->w1)) o->w1 = fmin(2, o->T);
  if (!(o->settle >= 0 && o->settle < o->T))
    return cmd_fail(s, -1, "settle = %g s: accepted [0, T) with T = %g s", o->settle, o->T);
  if (!(o->w1 > o->w0 && o->w0 >= 0 && o->w1 <= o->T))
    return cmd_fail(s, -1, "window %g .. %g s: accepted 0 <= T0 < T1 <= T = %g s", o->w0, o->w1,
                    o->T);
  return CMD_OK;
}

/* The comparison in r as rows of its file (2 r->n rows: without and
 * with the controller at each M0). */
static ss_fmt_control control_rows(const cmd_res_control *r, ss_fmt_control_row *rows) {
  for (int c = 0; c < r->n; c++)
    for (int k = 0; k < 2; k++)
      rows[2 * c + k] = (ss_fmt_control_row){r->c[c].M0, k, r->c[c].m[k]};
  return (ss_fmt_control){&r->p, r->T, r->settle, 2 * r->n, rows, NULL, NULL};
}
FMT_WRITERS(write_ctl, ss_fmt_write_control, ss_fmt_control)

/* What the figure draws: the paper's w1 and Mshaft, or a description's
 * first contact's wheel rate and the link torque measured (nq 1 without). */
typedef struct ctl_fig {
  cmd_session *s;
  const void *ser[2];  /* a description's series (cmd_drive_series_find) */
  const char *ylabel[2];
  int nq;
  const ss_drive *d;   /* NULL on the paper's drive */
  const char *with;
} ctl_fig;

static double fig_value(const ctl_fig *f, const ss_run *r, int q, size_t j) {
  if (f->d) return cmd_drive_series_value(f->s, f->ser[q], r, j);
  return ss_series_value(r, ss_series_find(q ? "Mshaft" : "w1"), j);
}

/* The rate and the torque of both runs of each M0, over the window. */
static int figure(cmd_session *s, const ctl_opts *o, ss_run *const *runs, const ctl_fig *f,
                  const ss_params *p) {
  ss_error e = {0, ""};
  const char *path = o->fig;
  int argi = o->fig_arg, nq = f->nq;
  ss_figure *fig = ss_figure_new(nq * o->n, &e);
  if (!fig) return cmd_fail(s, argi, "%s", e.msg);
  for (int c = 0; c < o->n; c++)
    for (int q = 0; q < nq; q++) {
      ss_panel *pa = ss_figure_panel(fig, nq * c + q);
      for (int k = 0; k < 2; k++) {
        const ss_run *r = runs[2 * c + k];
        size_t a = ss_run_index(r, o->w0), b = ss_run_index(r, o->w1), n = b - a + 1;
        double *x = malloc(sizeof(double) * n), *y = malloc(sizeof(double) * n);
        if (!x || !y) {
          free(x), free(y);
          ss_figure_free(fig);
          return cmd_fail(s, argi, "out of memory for the figure");
        }
        for (size_t j = 0; j < n; j++) x[j] = r->t[a + j], y[j] = fig_value(f, r, q, a + j);
        ss_style st = {.color = k ? SS_COLOR_VERMILLION : SS_COLOR_BLUE, .width = k ? 1.6 : 1.0};
        char lab[96];
        if (isfinite(o->M0[c]))
          snprintf(lab, sizeof lab, "%s, M<sub>0</sub> = %g Nm", k ? "controlled" : "no control",
                   o->M0[c]);
        else
          snprintf(lab, sizeof lab, "%s, M<sub>0</sub> as set", k ? "controlled" : "no control");
        ss_panel_add_series(pa, x, y, n, &st, lab);
        free(x), free(y);
      }
      ss_panel_set_ylabel(pa, f->ylabel[q]);
      ss_panel_set_xrange(pa, o->w0, o->w1);
      ss_panel_set_legend(pa, SS_LEGEND_OUTSIDE);
      if (c == o->n - 1 && q == nq - 1) ss_panel_set_xlabel(pa, "t (s)");
    }
  char title[128];
  if (f->d) snprintf(title, sizeof title, "Drive %s with and without the slip controller",
                     f->d->name);
  else snprintf(title, sizeof title, "Stick-slip with and without the adhesion controller");
  ss_figure_set_title(fig, title);
  int h = 300 * nq * o->n;
  int rc = ss_figure_save(fig, path, 1200, h > 4000 ? 4000 : h, 96, &e);
  ss_figure_free(fig);
  if (rc) return cmd_fail(s, argi, "%s", e.msg);
  char cap[768], m0s[160] = "";
  for (int c = 0; c < o->n; c++) {
    char one[40];
    snprintf(one, sizeof one, "%s%g", c ? (c + 1 == o->n ? " and " : ", ") : "", o->M0[c]);
    strncat(m0s, one, sizeof m0s - strlen(m0s) - 1);
  }
  if (f->d)
    snprintf(cap, sizeof cap,
             "%s%s%s from %g to %g s of drive %s without the controller (blue) and with the slip "
             "controller on %s (vermillion; sref = %g m/s, kp = %g Ns, ki = %g N, actuator lag "
             "%g s), M0 = %s%s from the top", f->ylabel[0], nq > 1 ? " and " : "",
             nq > 1 ? f->ylabel[1] : "", o->w0, o->w1, f->d->name, f->with, p->ctl_sref,
             p->ctl_kp, p->ctl_ki, p->ctl_T, isfinite(o->M0[0]) ? m0s : "as set",
             isfinite(o->M0[0]) ? " Nm" : "");
  else
    snprintf(cap, sizeof cap,
             "Wheel 1 speed and axle torque from %g to %g s without the controller (blue) and "
             "with the slip controller (vermillion; sref = %g m/s, kp = %g Ns, ki = %g N, "
             "actuator lag %g s), M0 = %s Nm from the top, Km = %g Nms/rad, %s friction law",
             o->w0, o->w1, p->ctl_sref, p->ctl_kp, p->ctl_ki, p->ctl_T, m0s, p->Km,
             ss_law_get(p)->name);
  cmd_results_add_figure(s, path, "control", cap);
  if (!s->quiet) fprintf(s->out, "wrote %s (1200 x %d px)\n", path, h > 4000 ? 4000 : h);
  return CMD_OK;
}

static void print(cmd_session *s, const cmd_res_control *r) {
  const char *head[] = {"M0", "control", "sticks", "mean tau", "mean slip", "Mshaft min",
                        "Mshaft max", "range", "life"};
  const char *unit[] = {"Nm", "", "after settle", "", "m/s", "Nm", "Nm", "Nm", "h"};
  cmd_table t;
  cmd_table_init(&t, 9, head, unit, "rlrrrrrrr");
  ss_fmt_control_row rows[2 * CMD_RES_CTL];
  ss_fmt_control x = control_rows(r, rows);
  for (int i = 0; i < x.n; i++) {
    const ss_drive_measure *m = &rows[i].m;
    char b[9][48];
    snprintf(b[0], 48, "%.0f", rows[i].M0);
    snprintf(b[1], 48, "%s", rows[i].control ? "slip" : "none");
    snprintf(b[2], 48, "%.0f", (double)m->sticks);
    snprintf(b[3], 48, "%.5f", m->tau);
    snprintf(b[4], 48, "%.5f", m->slip);
    snprintf(b[5], 48, "%.1f", m->msh_min);
    snprintf(b[6], 48, "%.1f", m->msh_max);
    snprintf(b[7], 48, "%.1f", m->msh_max - m->msh_min);
    if (isfinite(m->life_h))
      snprintf(b[8], 48, "%.4g", m->life_h);
    else
      snprintf(b[8], 48, "no cycles");
    const char *row[9];
    for (int j = 0; j < 9; j++) row[j] = b[j];
    cmd_table_row(&t, row);
  }
  cmd_say(s, 0,
          "The drive without and with the adhesion controller (sref = %g m/s, kp = %g Ns, ki = "
          "%g N, lag %g s), %g s from eq 19, measured after %g s:",
          r->p.ctl_sref, r->p.ctl_kp, r->p.ctl_ki, r->p.ctl_T, r->T, r->settle);
  cmd_table_show(s, &t, 2);
  cmd_table_free(&t);
  cmd_say(s, 0, "(sticks: stick entries of either wheel; mean tau: the adhesion used, the time "
                "average of both wheels'; life: Miner life of the axle under that load, "
                "fatigue's S-N curve)");
}

/* The runs' progress as one line: run k's simulated time after the k before. */
typedef struct run_progress {
  cmd_progress pc;
  size_t base, total;
} run_progress;

static void one_run(void *user, size_t done, size_t total) {
  (void)total;
  run_progress *rp = user;
  cmd_progress_show(&rp->pc, rp->base + done, rp->total);
}

/* ---- control on a drive description ---------------------------------------------- */

/* The torque measured: the first elastic shaft's (a gear stage's when there
 * is no shaft), -1 when there is no elastic link; *name its series. */
static int drive_link(const ss_drive *d, char *name, size_t size) {
  int pick = -1, pick_d = -1;
  for (int pass = 0; pass < 2 && pick < 0; pass++)
    for (int l = 0, k = 0; k < d->n_links && pick < 0; k++) {
      if (d->link[k].rigid) continue;
      if (pass == 1 || d->link[k].kind == SS_DE_SHAFT) pick = l, pick_d = k;
      l++;
    }
  if (pick >= 0) snprintf(name, size, "%s.M", d->link[pick_d].name);
  else snprintf(name, size, "-");
  return pick;
}

static void print_drive(cmd_session *s, const ss_drive *d, const char *torque,
                        const cmd_res_control *r, const char *with) {
  char h5[96], h6[96];
  snprintf(h5, sizeof h5, "%s min", torque), snprintf(h6, sizeof h6, "%s max", torque);
  const char *head[] = {"M0", "control", "sticks", "mean tau", "mean slip", h5, h6, "range",
                        "life"};
  const char *unit[] = {"Nm", "", "after settle", "", "m/s", "Nm", "Nm", "Nm", "h"};
  cmd_table t;
  cmd_table_init(&t, 9, head, unit, "rlrrrrrrr");
  for (int c = 0; c < r->n; c++)
    for (int k = 0; k < 2; k++) {
      const ss_drive_measure *m = &r->c[c].m[k];
      char b[9][48];
      if (isfinite(r->c[c].M0)) snprintf(b[0], 48, "%.0f", r->c[c].M0);
      else snprintf(b[0], 48, "as set");
      snprintf(b[1], 48, "%s", k ? "slip" : "none");
      snprintf(b[2], 48, "%d", m->sticks);
      snprintf(b[3], 48, "%.5f", m->tau);
      snprintf(b[4], 48, "%.5f", m->slip);
      snprintf(b[5], 48, "%.1f", m->msh_min);
      snprintf(b[6], 48, "%.1f", m->msh_max);
      snprintf(b[7], 48, "%.1f", m->msh_max - m->msh_min);
      if (isnan(m->life_h)) snprintf(b[8], 48, "-");
      else if (isfinite(m->life_h)) snprintf(b[8], 48, "%.4g", m->life_h);
      else snprintf(b[8], 48, "no cycles");
      const char *row[9];
      for (int j = 0; j < 9; j++) row[j] = b[j];
      cmd_table_row(&t, row);
    }
  cmd_say(s, 0,
          "Drive %s without and with the slip controller on %s (sref = %g m/s, kp = %g Ns, ki "
          "= %g N, lag %g s), %g s from the rolling state, measured after %g s:",
          d->name, with, r->p.ctl_sref, r->p.ctl_kp, r->p.ctl_ki, r->p.ctl_T, r->T, r->settle);
  cmd_table_show(s, &t, 2);
  cmd_table_free(&t);
  cmd_say(s, 0, "(sticks: stick entries of every contact; mean tau, mean slip: the time "
                "averages over all contacts, integrated on the integrator's dense output; %s: "
                "its extremes and turning points on the dense output, life: its Miner life, "
                "fatigue's S-N curve)", torque);
}

static int control_drive(cmd_session *s, int argc, char **argv, const ctl_opts *o0) {
  ctl_opts o = *o0;
  const ss_drive *d0 = cmd_drive_desc(s);
  int given = o.given;
  ss_error e = {0, ""};
  ss_run *runs[2 * CMD_RES_CTL] = {0};
  ss_drive *d = malloc(sizeof *d);
  ss_system *sys = malloc(sizeof *sys);
  int rc = CMD_OK;
  if (!d || !sys) {
    rc = cmd_fail(s, -1, "out of memory");
    goto done;
  }
  if (!given) {
    o.n = 1;
    ss_drive_ref ref;
    o.M0[0] = ss_drive_find(d0, "M0", &ref, &e) == SS_OK ? ss_drive_get(d0, "M0", &e) : NAN;
  } else if (ss_drive_find(d0, "M0", &(ss_drive_ref){0}, &e) != SS_OK) {
    rc = cmd_fail(s, 1, "drive %s has no parameter M0 (an alias over its motors' M0): give no "
                  "M0 to compare the drive as set, or set MOTOR.M0 first", d0->name);
    goto done;
  }
  /* with: the converters the description gives control = slip, or every
   * one (and every motor of its own) when none does or control slip is set */
  int described = 0;
  for (int k = 0; k < d0->n_converters; k++) described += d0->converter[k].control == 1;
  ss_params with = s->p, none = s->p;
  none.control = SS_CONTROL_NONE;
  if (!described) with.control = SS_CONTROL_SLIP;
  char where[160];
  if (described && (int)s->p.control == SS_CONTROL_NONE)
    snprintf(where, sizeof where, "the converter%s its description gives control = slip",
             described == 1 ? "" : "s");
  else
    snprintf(where, sizeof where, "every converter and motor of its own");
  char torque[80];
  cmd_res_control v;
  memset(&v, 0, sizeof v);
  v.p = with, v.T = o.T, v.settle = o.settle, v.n = o.n;
  int link = drive_link(d0, torque, sizeof torque);
  snprintf(v.drive, sizeof v.drive, "%s", d0->name);
  snprintf(v.torque, sizeof v.torque, "%s", link >= 0 ? torque : "");
  snprintf(v.with, sizeof v.with, "%s", where);
  cmd_warn_slow(s, NULL, 2 * o.n * o.T);
  cmd_progress pc;
  cmd_progress_start(&pc, s, "control", "runs", 1);
  for (int c = 0; c < o.n && rc == CMD_OK; c++) {
    *d = *d0;
    v.c[c].M0 = o.M0[c];
    if (given && ss_drive_set(d, "M0", o.M0[c], &e)) {
      rc = cmd_fail(s, -1, "M0 = %g Nm: %s", o.M0[c], e.msg);
      break;
    }
    for (int k = 0; k < 2 && rc == CMD_OK; k++) {
      ss_drive dk = *d;
      if (!k)
        for (int q = 0; q < dk.n_converters; q++) dk.converter[q].control = 0;
      const ss_params *pk = k ? &with : &none;
      if (ss_system_build_ctl(&dk, (int)s->p.friction, s->p.eps, pk, sys, &e)) {
        rc = cmd_fail(s, -1, "%s", e.msg);
        break;
      }
      if (k && sys->nctl == 0) {
        rc = cmd_fail(s, -1, "drive %s has no motor a slip controller can act on", d0->name);
        break;
      }
      int r = ss_sys_run_measure(sys, &s->p, NULL, o.T, o.settle, link, s->stop, &v.c[c].m[k],
                                 &e);
      if (cmd_progress_on(s)) cmd_progress_show(&pc, (size_t)(2 * c + k + 1), (size_t)(2 * o.n));
      /* the figure's window recorded at the output step (the measures
       * above are the dense output's) */
      if (!r && o.fig)
        r = ss_sys_simulate(sys, &s->p, NULL, o.w1, s->stop, NULL, NULL, &runs[2 * c + k], &e);
      if (r == SS_EINTR) {
        cmd_fail(s, -1, "interrupted: no comparison was kept");
        rc = CMD_INTR;
      } else if (r) {
        rc = cmd_fail(s, -1, "M0 = %g Nm, control %s: %s", o.M0[c], k ? "slip" : "none", e.msg);
      }
    }
  }
  cmd_progress_end(&pc);
  const cmd_result *kept = NULL;
  if (rc == CMD_OK && !(kept = cmd_result_keep(s, &cmd_kind_control, NULL, &v)))
    rc = cmd_fail(s, -1, "out of memory");
  if (kept) {
    print_drive(s, d0, torque, &v, where);
    ss_fmt_control_row rows[2 * CMD_RES_CTL];
    ss_fmt_control x = control_rows(&v, rows);
    x.drive = d0->name;
    x.torque = link >= 0 ? torque : NULL;
    rc = cmd_write_out(s, &o.of, write_ctl_csv, write_ctl_json, &x);
    if (rc == CMD_OK && o.fig) {
      ctl_fig f = {.s = s, .nq = link >= 0 ? 2 : 1, .d = d0, .with = where};
      char lab[2][112];
      const char *names[2] = {NULL, torque}, *unit = NULL;
      char wname[80];
      snprintf(wname, sizeof wname, "w.%s",
               d0->n_contacts ? d0->inertia[d0->contact[0].node].name : d0->inertia[0].name);
      names[0] = wname;
      for (int q = 0; q < f.nq; q++) {
        f.ser[q] = cmd_drive_series_find(s, names[q], &unit);
        snprintf(lab[q], sizeof lab[q], "%s (%s)", names[q], unit ? unit : "");
        f.ylabel[q] = lab[q];
      }
      rc = f.ser[0] && (f.nq < 2 || f.ser[1])
               ? figure(s, &o, runs, &f, &with)
               : cmd_fail(s, o.fig_arg, "drive %s has no series %s for the figure", d0->name,
                          f.ser[0] ? torque : wname);
    }
  }
  (void)argc, (void)argv; /* save on a description replays its parameters and run only */
done:
  for (int i = 0; i < 2 * o.n; i++) ss_run_free(runs[i]);
  free(d);
  free(sys);
  return rc;
}

static int cmd_control(cmd_session *s, int argc, char **argv) {
  ctl_opts o;
  if (parse(s, argc, argv, &o)) return CMD_ERR;
  if (s->drv) return control_drive(s, argc, argv, &o);
  if (!cmd_results_get(s)) return cmd_fail(s, -1, "out of memory");
  ss_run *runs[2 * CMD_RES_CTL] = {0};
  ss_params pc = s->p;
  if ((int)pc.control == SS_CONTROL_NONE) pc.control = SS_CONTROL_SLIP;
  int rc = CMD_OK;
  cmd_warn_slow(s, NULL, 2 * o.n * o.T);
  run_progress rp = {.total = (size_t)(2 * o.n) * SS_RUN_PARTS};
  cmd_progress_start(&rp.pc, s, "control", "s simulated", o.T / SS_RUN_PARTS);
  for (int c = 0; c < o.n && rc == CMD_OK; c++)
    for (int k = 0; k < 2 && rc == CMD_OK; k++) {
      ss_params q = pc;
      q.M0 = o.M0[c];
      if (!k) q.control = SS_CONTROL_NONE;
      ss_error e;
      ss_sim_state st;
      ss_sim_state_initial(&q, &st);
      rp.base = (size_t)(2 * c + k) * SS_RUN_PARTS;
      int r = ss_simulate_recorded(&q, &st, o.T, s->stop, cmd_progress_on(s) ? one_run : NULL,
                                   &rp, &runs[2 * c + k], &e);
      if (r) cmd_progress_end(&rp.pc);
      if (r == SS_EINTR) {
        rc = cmd_fail(s, -1, "interrupted: no comparison was kept");
        rc = CMD_INTR;
      } else if (r) {
        rc = cmd_fail(s, -1, "M0 = %g Nm, control %s: %s", q.M0, k ? "slip" : "none", e.msg);
      }
    }
  cmd_progress_end(&rp.pc);
  const cmd_result *kept = NULL;
  if (rc == CMD_OK) {
    cmd_res_control v;
    memset(&v, 0, sizeof v);
    v.p = pc, v.T = o.T, v.settle = o.settle, v.n = o.n;
    for (int c = 0; c < o.n; c++) {
      v.c[c].M0 = o.M0[c];
      for (int k = 0; k < 2; k++) ss_run_drive_measure(runs[2 * c + k], o.settle, &v.c[c].m[k]);
    }
    kept = cmd_result_keep(s, &cmd_kind_control, NULL, &v);
    if (!kept) rc = cmd_fail(s, -1, "out of memory");
  }
  if (kept) {
    const cmd_res_control *cv = kept->value;
    print(s, cv);
    ss_fmt_control_row rows[2 * CMD_RES_CTL];
    ss_fmt_control x = control_rows(cv, rows);
    rc = cmd_write_out(s, &o.of, write_ctl_csv, write_ctl_json, &x);
    ctl_fig f = {.s = s, .nq = 2,
                 .ylabel = {"\u03c6\u0307<sub>1</sub> (rad/s)", "M<sub>shaft</sub> (Nm)"}};
    if (rc == CMD_OK && o.fig) rc = figure(s, &o, runs, &f, &runs[1]->p);
    if (rc == CMD_OK) cmd_result_remember(s, kept, argc, argv, NULL);
  }
  for (int i = 0; i < 2 * o.n; i++) ss_run_free(runs[i]);
  return rc;
}

static const cmd_syntax control_syntax[] = {{NULL, "[ num...", NULL, control_opts},
                                            {NULL, NULL, NULL, NULL}};

static const cmd_def cmds[] = {
    {"control", "control [M0...] [T S] [settle S] [window T0 T1] [to FILE.csv|FILE.json] [plot FILE]",
     "the drive with and without the adhesion controller",
     "Runs the drive from eq 19 for T seconds (default 10) at each motor torque M0\n"
     "given (default 15300 and 17000 Nm; at most 8), once without the controller and once\n"
     "with it (the session's control scheme, slip if none is set, and its gains\n"
     "ctl_sref, ctl_kp, ctl_ki, ctl_T), and measures after `settle` seconds:\n"
     "the stick entries of either wheel, the mean adhesion used\n"
     "(tau of both wheels), the mean slip, the axle torque's range, and the\n"
     "axle's Miner life under that load (the S-N curve of `fatigue`).\n"
     "The controller (set control slip): the slip measured at the rotor,\n"
     "s_m = r (wr - u v/r)/u, is held at ctl_sref, left of the characteristic's\n"
     "maximum, by cutting the motor line's torque by max(0, kp (s_m - sref) +\n"
     "ki integral); the motor follows the command with the lag ctl_T.\n"
     "report adds a section.  Steady states, cycles and branches do\n"
     "not take the controller's states and refuse it (set control none).\n"
     "On a drive description (drive load) the runs start from its rolling state;\n"
     "M0 sets its parameter M0 (an alias over its motors; none given: the drive as\n"
     "set, one case); with the controller means on the converters its description\n"
     "gives control = slip, or on every converter and motor of its own when none\n"
     "does or control slip is set.  The table's sticks count every contact, the\n"
     "means average all contacts, and the torque is the first shaft's (LINK.M), its\n"
     "extremes, turning points and life from the integrator's dense output; plot\n"
     "draws the first contact's wheel rate (w.WHEEL) and that torque, and report\n"
     "adds a section on the description too.\n"
     "Example:\n"
     "  control 15300 17000 plot control.png to control.json\n"
     "  drive load paper-damped; control 15300 17000 T 4 settle 2 to ctl.csv\n",
     cmd_control, NULL, CMD_ARG_NONE, control_syntax},
    {NULL, NULL, NULL, NULL, NULL, NULL, 0, NULL}};

const cmd_family cmd_family_control = {"control", "Adhesion control", cmds};

/* ---- The result it keeps (cmd_results.h) -------------------------------------- */

static void control_report(const cmd_result *r, cmd_report_parts *rp) {
  const cmd_res_control *v = r->value;
  if (v->drive[0]) return; /* a description's: its report's (cmd_control_drive_report) */
  rp->control = (ss_report_ctl){&v->p, v->T, v->settle, v->n, v->c, NULL, NULL};
  rp->in->control = &rp->control;
}

int cmd_control_drive_report(const cmd_session *s, const char *drive, ss_report_ctl *out) {
  const cmd_results *res = s->res;
  const cmd_res_control *v = NULL;
  for (int i = 0; res && i < res->n; i++)
    if (res->r[i].kind == &cmd_kind_control &&
        strcmp(((const cmd_res_control *)res->r[i].value)->drive, drive) == 0)
      v = res->r[i].value;
  if (!v) return 0;
  *out = (ss_report_ctl){&v->p, v->T, v->settle, v->n, v->c, v->torque[0] ? v->torque : NULL,
                         v->with};
  return 1;
}

const cmd_result_kind cmd_kind_control = {
    .name = "control", .size = sizeof(cmd_res_control), .max = 1, .report = control_report};
