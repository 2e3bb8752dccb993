/* fit law: a friction law fitted to a measured characteristic in a CSV file
 * (the analysis library's ss_fit_law, stickslip/fit.h; the file read by the
 * io layer's ss_csv_parse).  Prints the fitted values with their standard
 * errors and correlations, the residuals, the condition, the warnings where
 * the data do not determine a parameter, and what the fit changes in the
 * tangent construction; `apply` sets the fitted values. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "cmd_drive.h"
#include "cmd_args.h"
#include "cmd_plot.h"
#include "cmd_results.h"
#include "stickslip/fit.h"
#include "stickslip/io.h"

typedef struct fit_args {
  const ss_law *law;
  const ss_law_preset *preset;
  const char *file;
  int file_argi;
  const char *wcol, *scol; /* weights or standard deviations: column names */
  int wcol_argi;
  char hold_names[SS_FIT_PARAMS_MAX][32];
  int nhold, nfree;
  char free_names[SS_FIT_PARAMS_MAX][32];
  int hold_argi[SS_FIT_PARAMS_MAX], free_argi[SS_FIT_PARAMS_MAX];
  double s_from, s_to;
  int apply;
  const char *contact; /* a description's contact whose law is fitted */
  int contact_argi;
} fit_args;

/* The law's parameter index of a name, or -1; also accepts Polach's names
 * without their pol_ prefix (fix kA). */
static int law_index(const ss_law *law, const char *name) {
  char names[256], full[48];
  snprintf(names, sizeof names, "%s", law->params);
  snprintf(full, sizeof full, "pol_%s", name);
  int i = 0;
  for (char *save = NULL, *t = strtok_r(names, " ", &save); t; t = strtok_r(NULL, " ", &save), i++)
    if (strcmp(t, name) == 0 || (strncmp(t, "pol_", 4) == 0 && strcmp(t, full) == 0)) return i;
  return -1;
}

static const char *const fit_laws[] = {"paper", "polach", NULL};
/* fit law's options: the parser below, completion, help and the reference. */
static const cmd_opt fit_opts[] = {
    {"to", "file", NULL, "FILE.csv",
     "the measurements (required): a header, then rows of slip velocity and adhesion", NULL, 0,
     0, 0},
    {"weights", "text", NULL, "COL", "the column of each point's weight", NULL, 0, 0, 0},
    {"sigma", "text", NULL, "COL",
     "the column of each point's standard deviation (weight 1/sigma^2); weights or sigma, once",
     NULL, 0, 0, 0},
    {"fix", "param...", NULL, "NAME...", "holds these parameters of the law at their values",
     NULL, 0, 0, 0},
    {"free", "param...", NULL, "NAME...",
     "fits these too (the paper law's b and delta, Polach's pol_a and pol_b are held unless "
     "freed)", NULL, 0, 0, 0},
    {"from", "num =to num", NULL, "S0 to S1", "fits the slips in that range only (m/s; 0 <= S0 "
     "< S1)", NULL, 0, 0, 0},
    {"apply", "", NULL, NULL, "sets the fitted values and the law (save then replays them)",
     NULL, 0, 0, 0},
    {"contact", "text", NULL, "NAME",
     "on a drive description: the contact whose law is fitted (its law's parameters its "
     "NAME.KEY; needed when it has several contacts)", NULL, 0, 0, 0},
    CMD_OPT_END};

/* `from LO to HI` at word i: the words of its messages, and whether LO >= 0. */
typedef struct range_words {
  const char *what, *lo, *hi, *lo_name, *hi_name, *unit;
  int nonneg;
} range_words;
static const range_words slip_range = {"the slip range", "S0", "S1", "slip S0", "slip S1", "m/s", 1};
static const range_words time_window = {"the window", "T0", "T1", "start T0", "end T1", "s", 0};

/* The range at word i (argv[i] is "from") into *lo < *hi; CMD_ERR told. */
static int range_at(cmd_session *s, int argc, char **argv, int i, const range_words *rw,
                    double *lo, double *hi) {
  if (i + 3 >= argc || strcmp(argv[i + 2], "to") != 0)
    return cmd_fail(s, i, "%s is from %s to %s (%s)", rw->what, rw->lo, rw->hi, rw->unit);
  if (cmd_arg_double(s, argv, i + 1, rw->lo_name, lo) ||
      cmd_arg_double(s, argv, i + 3, rw->hi_name, hi))
    return CMD_ERR;
  if (!((!rw->nonneg || *lo >= 0) && *hi > *lo))
    return cmd_fail(s, i + 1, "%s %g .. %g %s: accepted %s%s < %s", rw->what + 4, *lo, *hi,
                    rw->unit, rw->nonneg ? "0 <= " : "", rw->lo, rw->hi);
  return 0;
}

int cmd_fit_window(cmd_session *s, int argc, char **argv, int i, double *t0, double *t1) {
  return range_at(s, argc, argv, i, &time_window, t0, t1);
}

static int parse(cmd_session *s, int argc, char **argv, fit_args *a) {
  memset(a, 0, sizeof *a);
  a->s_to = INFINITY;
  if (argc < 2 || strcmp(argv[1], "law") != 0)
    return cmd_fail(s, argc > 1 ? 1 : -1, "fit needs law: fit law paper|polach [PRESET] to "
                    "FILE.csv ...");
  if (argc < 3) return cmd_fail(s, -1, "fit law needs the law: paper or polach");
  a->law = ss_law_find(argv[2]);
  if (!a->law || !a->law->tau_par)
    return cmd_fail(s, 2, "'%s' is not a law that can be fitted: accepted paper, polach",
                    argv[2]);
  int i = 3;
  if (i < argc && strcmp(argv[i], "to") != 0) {
    a->preset = ss_law_preset_find(a->law, argv[i]);
    if (!a->preset)
      return cmd_fail(s, i, "'%s' is neither 'to' nor a preset of the %s law", argv[i],
                      a->law->name);
    i++;
  }
  if (i + 1 >= argc || strcmp(argv[i], "to") != 0)
    return cmd_fail(s, i < argc ? i : -1, "fit law %s needs the measurements: to FILE.csv",
                    a->law->name);
  a->file = argv[i + 1];
  a->file_argi = i + 1;
  if (cmd_arg_file_in(s, argv, i + 1)) return CMD_ERR;
  for (i += 2; i < argc; i++) {
    const char *w = argv[i];
    if (strcmp(w, "apply") == 0) {
      a->apply = 1;
    } else if (strcmp(w, "contact") == 0 && s->drv) {
      if (cmd_need_value(s, argc, argv, i, "a contact's name")) return CMD_ERR;
      a->contact = argv[++i];
      a->contact_argi = i;
    } else if (strcmp(w, "weights") == 0 || strcmp(w, "sigma") == 0) {
      if (cmd_need_value(s, argc, argv, i, "a column name COL")) return CMD_ERR;
      if (a->wcol || a->scol) return cmd_fail(s, i, "weights or sigma: one of them, once");
      if (*w == 'w') a->wcol = argv[i + 1];
      else a->scol = argv[i + 1];
      a->wcol_argi = ++i;
    } else if (strcmp(w, "fix") == 0 || strcmp(w, "free") == 0) {
      int j = i + 1, isfix = *w == 'f' && w[1] == 'i';
      for (; j < argc && law_index(a->law, argv[j]) >= 0; j++) {
        int *n = isfix ? &a->nhold : &a->nfree;
        if (*n == SS_FIT_PARAMS_MAX) break;
        snprintf(isfix ? a->hold_names[*n] : a->free_names[*n], 32, "%s", argv[j]);
        (isfix ? a->hold_argi : a->free_argi)[*n] = j;
        (*n)++;
      }
      if (j == i + 1) {
        return cmd_fail(s, i + 1 < argc ? i + 1 : i, "%s needs parameters of the %s law (%s)%s%s%s",
                        w, a->law->name, a->law->params, i + 1 < argc ? ": '" : "",
                        i + 1 < argc ? argv[i + 1] : "", i + 1 < argc ? "' is not one" : "");
      }
      i = j - 1;
    } else if (strcmp(w, "from") == 0) {
      if (range_at(s, argc, argv, i, &slip_range, &a->s_from, &a->s_to)) return CMD_ERR;
      i += 3;
    } else {
      return opt_unknown(s, argv, i, fit_opts, "to");
    }
  }
  return CMD_OK;
}

/* The factor to m/s of a slip column's unit, 0 when unknown. */
static double slip_factor(const char *u) {
  if (!*u || strcmp(u, "m/s") == 0) return 1;
  if (strcmp(u, "mm/s") == 0) return 1e-3;
  if (strcmp(u, "km/h") == 0) return 1 / 3.6;
  return 0;
}
static double tau_factor(const char *u) {
  if (!*u || strcmp(u, "-") == 0 || strcmp(u, "1") == 0) return 1;
  if (strcmp(u, "%") == 0) return 1e-2;
  return 0;
}

/* Reads the points: the first column the slip, the second the adhesion. */
static int read_points(cmd_session *s, const fit_args *a, ss_csv *t, double **sv, double **tv,
                       double **wv) {
  if (cmd_read_csv(s, a->file, a->file_argi, t)) return CMD_ERR;
  if (t->ncols < 2)
    return cmd_fail(s, a->file_argi, "%s: one column; the slip velocity and the adhesion "
                    "coefficient are needed (the first two columns)", a->file);
  double fs = slip_factor(t->unit[0]), ft = tau_factor(t->unit[1]);
  if (!fs)
    return cmd_fail(s, a->file_argi, "%s: the slip column's unit [%s]: accepted m/s, mm/s, "
                    "km/h", a->file, t->unit[0]);
  if (!ft)
    return cmd_fail(s, a->file_argi, "%s: the adhesion column's unit [%s]: accepted -, 1, %%",
                    a->file, t->unit[1]);
  int wc = -1;
  const char *col = a->wcol ? a->wcol : a->scol;
  if (col && (wc = ss_csv_column(t, col)) < 0) {
    char list[256] = "";
    for (int i = 0; i < t->ncols; i++) {
      size_t l = strlen(list);
      snprintf(list + l, sizeof list - l, "%s%s", i ? ", " : "", t->name[i]);
    }
    return cmd_fail(s, a->wcol_argi, "%s has no column '%s': its columns are %s", a->file, col,
                    list);
  }
  *sv = malloc((t->nrows + 1) * sizeof **sv);
  *tv = malloc((t->nrows + 1) * sizeof **tv);
  *wv = wc >= 0 ? malloc((t->nrows + 1) * sizeof **wv) : NULL;
  if (!*sv || !*tv || (wc >= 0 && !*wv)) return cmd_fail(s, -1, "out of memory");
  for (size_t i = 0; i < t->nrows; i++) {
    const double *row = &t->v[i * (size_t)t->ncols];
    (*sv)[i] = row[0] * fs;
    (*tv)[i] = row[1] * ft;
    if (wc >= 0) {
      double x = row[wc];
      if (!(x > 0))
        return cmd_fail(s, a->wcol_argi, "%s:%d: %s %g: accepted above 0", a->file, t->line[i],
                        col, x);
      (*wv)[i] = a->scol ? 1 / (x * x) : x;
    }
  }
  return CMD_OK;
}

/* The fitted parameters: start, fitted, standard error, unit. */
static void print_params(cmd_session *s, const ss_fit_result *r) {
  const char *head[] = {"parameter", "start", "fitted", "std error", "unit"};
  cmd_table t;
  cmd_table_init(&t, 5, head, NULL, "lrrrl");
  for (int k = 0; k < r->np; k++) {
    char c[3][48];
    const char *row[] = {r->par[k]->name, cmd_cell_g(r->start[k], 6, c[0], 48),
                         cmd_cell_g(r->value[k], 7, c[1], 48),
                         r->at_bound[k] ? "at bound" : cmd_cell_g(r->se[k], 3, c[2], 48),
                         r->par[k]->unit};
    cmd_table_row(&t, row);
  }
  cmd_table_show(s, &t, 2);
  cmd_table_free(&t);
}

static void print_correlations(cmd_session *s, const ss_fit_result *r) {
  if (r->np < 2) return;
  fprintf(s->out, "  correlations:\n");
  const char *ch[SS_FIT_PARAMS_MAX + 1];
  ch[0] = "";
  for (int k = 0; k < r->np; k++) ch[k + 1] = r->par[k]->name;
  cmd_table c;
  char align[SS_FIT_PARAMS_MAX + 2];
  memset(align, 'r', sizeof align);
  align[0] = 'l';
  align[r->np + 1] = 0;
  cmd_table_init(&c, r->np + 1, ch, NULL, align);
  for (int i = 0; i < r->np; i++) {
    char cell[SS_FIT_PARAMS_MAX][16];
    const char *row[SS_FIT_PARAMS_MAX + 1];
    row[0] = r->par[i]->name;
    for (int j = 0; j < r->np; j++) {
      if (j > i) snprintf(cell[j], 16, "%s", "");
      else snprintf(cell[j], 16, "%.3f", r->corr[i * SS_FIT_PARAMS_MAX + j]);
      row[j + 1] = cell[j];
    }
    cmd_table_row(&c, row);
  }
  cmd_table_show(s, &c, 4);
  cmd_table_free(&c);
}

static void print_warnings(cmd_session *s, const ss_fit_result *r) {
  if (r->flags & SS_FIT_NEAR_SINGULAR)
    fprintf(s->out, "  warning: not identifiable: the Jacobian is near singular (condition\n"
            "    %.3g): the data do not determine every free parameter; hold some (fix NAME)\n",
            r->cond);
  if (r->flags & SS_FIT_CORRELATED)
    fprintf(s->out, "  warning: not identifiable: %s and %s are correlated %.4f:\n"
            "    the data do not tell them apart\n", r->par[r->worst_i]->name,
            r->par[r->worst_j]->name, r->worst_corr);
  for (int k = 0; k < r->np; k++)
    if (r->at_bound[k])
      fprintf(s->out, "  warning: %s ended at the end of its range [%g, %g]:\n    no standard "
              "error\n",
              r->par[k]->name, r->par[k]->min, r->par[k]->max);
  if (r->flags & SS_FIT_NO_DOF)
    fprintf(s->out, "  warning: as many points as free parameters: no scatter is left to\n"
            "    estimate the errors from\n");
}

static void print_result(cmd_session *s, const fit_args *a, const ss_params *start,
                         const ss_fit_result *r, const double *sv, size_t n) {
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < n; i++)
    if (sv[i] >= a->s_from && sv[i] <= a->s_to) lo = fmin(lo, sv[i]), hi = fmax(hi, sv[i]);
  char b1[32], b2[32];
  fprintf(s->out, "fit of the %s law to %s:\n  %zu points (slip %s .. %s m/s), %d free "
          "parameters, %d iterations%s\n", a->law->name, a->file, r->n,
          cmd_fmt(lo, b1, sizeof b1), cmd_fmt(hi, b2, sizeof b2), r->np, r->iterations,
          r->flags & SS_FIT_NOT_CONVERGED ? " (NOT converged: the iteration limit came first)" : "");
  print_params(s, r);
  /* the law's parameters that were held */
  char names[256], held[400] = "";
  snprintf(names, sizeof names, "%s", a->law->params);
  for (char *save = NULL, *w = strtok_r(names, " ", &save); w; w = strtok_r(NULL, " ", &save)) {
    int fitted = 0;
    for (int k = 0; k < r->np; k++) fitted |= strcmp(r->par[k]->name, w) == 0;
    if (fitted) continue;
    const ss_param_info *pi = ss_param_find(w);
    char v[32];
    size_t l = strlen(held);
    snprintf(held + l, sizeof held - l, "%s%s = %s%s%s", l ? ", " : "", w,
             ss_format_double(ss_param_get(start, pi), v, sizeof v), *pi->unit ? " " : "",
             pi->unit);
  }
  if (*held) fprintf(s->out, "  held: %s\n", held);
  if (a->wcol || a->scol)
    fprintf(s->out, "  residuals: RMS %.4g in tau; weighted, sqrt(chi^2/dof) = %.4g (%d dof)\n",
            r->rms, r->s_resid, r->dof);
  else
    fprintf(s->out, "  residuals: RMS %.4g in tau, standard deviation %.4g (%d dof)\n", r->rms,
            r->s_resid, r->dof);
  fprintf(s->out, "  condition of the Jacobian (columns scaled by the values): %.3g\n", r->cond);
  print_correlations(s, r);
  if (r->have_down) {
    fprintf(s->out, "  the tangent construction (exact), before -> after the fit:\n");
    const char *dh[] = {"", "before", "after", "std error", "unit"};
    cmd_table d;
    cmd_table_init(&d, 5, dh, NULL, "lrrrl");
    const char *nm[] = {"m_R", "k_0", "M_0", "K_m"}, *un[] = {"Nm", "Nms/rad", "Nm", "Nms/rad"};
    for (int j = 0; j < SS_FIT_NDOWN; j++) {
      char c[3][48];
      const char *row[] = {nm[j], cmd_cell_f(r->down_before[j], 1, c[0], 48),
                           cmd_cell_f(r->down_after[j], 1, c[1], 48),
                           cmd_cell_g(r->down_se[j], 3, c[2], 48), un[j]};
      cmd_table_row(&d, row);
    }
    cmd_table_show(s, &d, 4);
    cmd_table_free(&d);
  } else if (!s->drv) {
    fprintf(s->out, "  the tangent construction: none (the law before or after has no maximum "
            "and inflection)\n");
  }
  print_warnings(s, r);
}

/* ---- The result plot fit draws ------------------------------------------------------ */

static void fit_free(void *v) {
  cmd_res_fit *f = v;
  free(f->s);
  free(f->tau);
  free(f->t);
  free(f->y);
  free(f->yhat);
  free(f->yhat0);
}
static const char *const fit_plots[] = {"fit", NULL};
const cmd_result_kind cmd_kind_fit = {
    .name = "fit", .size = sizeof(cmd_res_fit), .max = 1, .free = fit_free, .plots = fit_plots};

/* plot fit (the figure table's row is in cmd_plot.c) */
ss_figure *plot_fit(cmd_session *s, const plot_opts *o, plot_job *j) {
  (void)o;
  const cmd_res_fit *f = cmd_result_value(s, &cmd_kind_fit);
  if (!f) return PLOT_FAIL(s, -1, "no fit yet: fit law ... or fit PARAM... to FILE.csv first");
  if (f->cycle)
    return ss_compose_fit_cycle(f->t, f->y, f->yhat, f->yhat0, f->rows, f->nser, &f->cyc,
                                f->model, &f->r, f->file, &j->co, &j->cap, &j->e);
  if (f->history)
    return ss_compose_fit_history(f->t, f->y, f->yhat, f->yhat0, f->rows, f->nser, f->si, &f->r,
                                  f->file, &j->co, &j->cap, &j->e);
  return ss_compose_fit_law(&f->start, &f->fitted, f->s, f->tau, f->n, f->s_from, f->s_to, &f->r,
                            f->file, &j->co, &j->cap, &j->e);
}

/* Keeps the law's fit (takes sv and tv over) and records it for save. */
static void keep_law(cmd_session *s, const fit_args *a, const ss_params *start,
                     const ss_params *fitted, const ss_fit_result *r, double *sv, double *tv,
                     size_t n, int argc, char **argv) {
  cmd_res_fit v;
  memset(&v, 0, sizeof v);
  v.start = *start, v.fitted = *fitted, v.r = *r;
  snprintf(v.file, sizeof v.file, "%s", a->file);
  v.n = n, v.s = sv, v.tau = tv, v.s_from = a->s_from, v.s_to = a->s_to;
  const cmd_result *kept = cmd_result_keep(s, &cmd_kind_fit, NULL, &v);
  if (kept) cmd_result_remember(s, kept, argc, argv, NULL);
}

/* Sets the fitted values (apply) or says that nothing changed. */
static int apply_fit(cmd_session *s, int apply, const ss_params *fitted, const char *what) {
  ss_error e = {0};
  if (!apply) {
    if (!s->quiet) fprintf(s->out, "(nothing changed: add apply to set the fitted values)\n");
    return CMD_OK;
  }
  if (ss_params_check(fitted, &e) != SS_OK)
    return cmd_fail(s, -1, "the fitted values are not accepted: %s", e.msg);
  s->p = *fitted;
  if (!s->quiet) fprintf(s->out, "applied: %s (show params)\n", what);
  return CMD_OK;
}

/* On a description: the contact whose law is fitted (its law's parameters
 * in *start, its index), or -1 after cmd_fail. */
static int law_contact(cmd_session *s, const fit_args *a, ss_params *start) {
  const ss_system *sys;
  const ss_drive *d;
  ss_error e = {0, ""};
  if (cmd_drive_system(s, &sys, &d, &e)) return cmd_fail(s, -1, "%s", e.msg), -1;
  char names[256] = "";
  int c = -1;
  for (int k = 0; k < d->n_contacts; k++) {
    size_t l = strlen(names);
    snprintf(names + l, sizeof names - l, "%s%s", k ? ", " : "", d->contact[k].name);
    if (a->contact && strcmp(a->contact, d->contact[k].name) == 0) c = k;
  }
  if (!a->contact && d->n_contacts == 1) c = 0;
  if (c < 0) {
    if (a->contact)
      cmd_fail(s, a->contact_argi, "drive %s has no contact '%s': its contacts are %s", d->name,
               a->contact, names);
    else
      cmd_fail(s, -1, "fit law on drive %s: say which contact's law (contact NAME): %s",
               d->name, names);
    return -1;
  }
  *start = sys->contact[c].p;
  int want = a->law == ss_law_find("polach") ? SS_LAW_POLACH : SS_LAW_PAPER;
  if ((int)start->law != want) {
    cmd_fail(s, -1, "contact %s of drive %s has the %s law, not the %s law: fit law %s, or "
             "describe the contact with law = %s", d->contact[c].name, d->name,
             ss_law_get(start)->name, a->law->name, ss_law_get(start)->name, a->law->name);
    return -1;
  }
  return c;
}

/* apply on a description: each fitted law parameter as CONTACT.KEY. */
static int apply_contact(cmd_session *s, int c, const ss_fit_result *r) {
  const ss_drive *d = cmd_drive_desc(s);
  for (int k = 0; k < r->np; k++) {
    const char *u = strchr(r->par[k]->name, '_');
    char name[96], v[40];
    snprintf(name, sizeof name, "%s.%s", d->contact[c].name, u ? u + 1 : r->par[k]->name);
    snprintf(v, sizeof v, "%.17g", r->value[k]);
    char *w[] = {"set", name, v};
    int handled = 0;
    if (cmd_drive_set(s, 3, w, &handled)) return CMD_ERR;
  }
  if (!s->quiet)
    fprintf(s->out, "applied: contact %s's law parameters (show %s.*)\n", d->contact[c].name,
            d->contact[c].name);
  return CMD_OK;
}

static int run_law(cmd_session *s, int argc, char **argv) {
  fit_args a;
  if (parse(s, argc, argv, &a)) return CMD_ERR;
  ss_params start = s->p;
  ss_error e = {0};
  int contact = -1;
  if (s->drv && (contact = law_contact(s, &a, &start)) < 0) return CMD_ERR;
  start.law = (double)(a.law == ss_law_find("polach") ? SS_LAW_POLACH : SS_LAW_PAPER);
  if (a.preset)
    for (int k = 0; k < 8 && a.preset->set[k].param; k++)
      ss_param_set(&start, ss_param_find(a.preset->set[k].param), a.preset->set[k].value, &e);
  ss_fit_law_opts o;
  ss_fit_law_opts_default(&start, &o);
  o.s_from = a.s_from;
  o.s_to = a.s_to;
  for (int k = 0; k < a.nhold; k++) o.hold |= 1u << law_index(a.law, a.hold_names[k]);
  for (int k = 0; k < a.nfree; k++) o.hold &= ~(1u << law_index(a.law, a.free_names[k]));
  ss_csv t;
  double *sv = NULL, *tv = NULL, *wv = NULL;
  int rc = read_points(s, &a, &t, &sv, &tv, &wv);
  if (rc == CMD_OK) {
    ss_fit_points d = {t.nrows, sv, tv, wv};
    ss_params fitted;
    ss_fit_result r;
    if (ss_fit_law(&start, &d, &o, &fitted, &r, &e) != SS_OK) {
      rc = cmd_fail(s, a.file_argi, "%s: %s", a.file, e.msg);
    } else {
      if (contact >= 0) {
        fprintf(s->out, "contact %s of drive %s:\n", cmd_drive_desc(s)->contact[contact].name,
                cmd_drive_desc(s)->name);
        r.have_down = 0; /* the construction is the paper's drive's (characteristic) */
      }
      print_result(s, &a, &start, &r, sv, t.nrows);
      keep_law(s, &a, &start, &fitted, &r, sv, tv, t.nrows, argc, argv);
      sv = tv = NULL;
      if (contact >= 0) {
        rc = a.apply ? apply_contact(s, contact, &r) : CMD_OK;
        if (!a.apply && !s->quiet)
          fprintf(s->out, "(nothing changed: add apply to set the fitted values)\n");
        goto law_done;
      }
      char what[96];
      snprintf(what, sizeof what, "the %s law with the fitted values is the session's law",
               a.law->name);
      rc = apply_fit(s, a.apply, &fitted, what);
    }
  }
law_done:
  free(sv);
  free(tv);
  free(wv);
  ss_csv_free(&t);
  return rc;
}


/* ---- fit PARAM... to FILE.csv T SERIES...: the drive to a time history ------------- */

static const char *const start_choices[] = {"state", "data", NULL};
static const char *const sens_choices[] = {"var", "fd", NULL};
static const cmd_opt hist_opts[] = {
    {"sigma", "text...", NULL, "COL...",
     "columns of the series' standard deviations, one per series in their order (default: "
     "each series weighted by its own standard deviation over the window)", NULL, 0, 0, 0},
    {"from", "num =to num", NULL, "T0 to T1", "fits the measurement times in that window only "
     "(s)", NULL, 0, 0, 0},
    {"start", "choice", start_choices, NULL,
     "the simulation's start at the window's first time: state (default) the parameters' "
     "initial state (phi1_0 .. wr_0), data the measured rates and twists of the first row, the "
     "rest from the drive's steady sliding state", NULL, 0, 0, 0},
    {"sens", "choice", sens_choices, NULL,
     "the sensitivities: var (default) from the variational equations through the stick "
     "events, one run per iteration; fd central differences of whole runs, 2 per parameter "
     "and iteration", NULL, 0, 0, 0},
    {"stages", "whole", NULL, "K",
     "the window grows in K stages (its first 2^-K, then twice as much, ...) before the whole "
     "one, each from the last one's values (default 3; 0: the whole window at once)", NULL,
     CMD_IN(0, 8)},
    {"apply", "", NULL, NULL, "sets the fitted values (save then replays the fit)", NULL, 0, 0,
     0},
    CMD_OPT_END};

typedef struct hist_args {
  int np;
  const ss_param_info *par[SS_FIT_PARAMS_MAX];
  const char *file;
  int file_argi, tcol_argi;
  int nser;
  int ser_argi[SS_FIT_SERIES_MAX];
  const ss_series_info *si[SS_FIT_SERIES_MAX];
  int nsig;
  int sig_argi[SS_FIT_SERIES_MAX];
  double t_from, t_to;
  int start_data, apply, sens_fd;
  long stages;
} hist_args;

static int parse_hist(cmd_session *s, int argc, char **argv, int i, hist_args *a) {
  memset(a, 0, sizeof *a);
  a->t_from = -INFINITY, a->t_to = INFINITY;
  a->stages = 3;
  for (; i < argc && strcmp(argv[i], "to") != 0; i++) {
    if (a->np == SS_FIT_PARAMS_MAX)
      return cmd_fail(s, i, "at most %d parameters are fitted at once", SS_FIT_PARAMS_MAX);
    const ss_param_info *pi;
    if (cmd_arg_param(s, argv, i, &pi)) return CMD_ERR;
    if (pi->flags & (SS_PF_ENUM | SS_PF_INT))
      return cmd_fail(s, i, "'%s' cannot be fitted: accepted parameters that are numbers (not "
                      "a choice or a count)", pi->name);
    for (int k = 0; k < a->np; k++)
      if (a->par[k] == pi) return cmd_fail(s, i, "%s is named twice", pi->name);
    a->par[a->np++] = pi;
  }
  if (a->np == 0) return cmd_fail(s, i < argc ? i : -1, "fit needs the parameters to fit: fit "
                                  "PARAM... to FILE.csv T SERIES...");
  if (i + 1 >= argc)
    return cmd_fail(s, i < argc ? i : -1, "fit needs the measurements: to FILE.csv T "
                    "SERIES...");
  a->file = argv[i + 1];
  a->file_argi = i + 1;
  if (cmd_arg_file_in(s, argv, i + 1)) return CMD_ERR;
  i += 2;
  if (i >= argc)
    return cmd_fail(s, -1, "after the file: the time column's name and the series measured "
                    "(t w1 Mshaft ...)");
  a->tcol_argi = i++;
  for (; i < argc && !opt_find(hist_opts, argv[i]); i++) {
    if (a->nser == SS_FIT_SERIES_MAX)
      return cmd_fail(s, i, "at most %d series are fitted at once", SS_FIT_SERIES_MAX);
    const ss_series_info *si;
    if (cmd_arg_series(s, argv, i, &si)) return CMD_ERR;
    if (!si->eval) return cmd_fail(s, i, "t is the time, not a series to fit");
    for (int k = 0; k < a->nser; k++)
      if (a->si[k] == si) return cmd_fail(s, i, "%s is named twice", si->name);
    a->ser_argi[a->nser] = i;
    a->si[a->nser++] = si;
  }
  if (a->nser == 0)
    return cmd_fail(s, i < argc ? i : -1, "the series measured are missing after the time "
                    "column: %s %s t w1 ...", argv[a->file_argi - 1], a->file);
  for (; i < argc; i++) {
    const char *w = argv[i];
    if (strcmp(w, "apply") == 0) {
      a->apply = 1;
    } else if (strcmp(w, "sigma") == 0) {
      if (a->nsig) return cmd_fail(s, i, "sigma is given once, a column per series");
      int j = i + 1;
      for (; j < argc && !opt_find(hist_opts, argv[j]) && a->nsig < SS_FIT_SERIES_MAX; j++)
        a->sig_argi[a->nsig++] = j;
      if (a->nsig != a->nser)
        return cmd_fail(s, i, "sigma needs one column per series: %d series, %d column%s",
                        a->nser, a->nsig, a->nsig == 1 ? "" : "s");
      i = j - 1;
    } else if (strcmp(w, "from") == 0) {
      if (range_at(s, argc, argv, i, &time_window, &a->t_from, &a->t_to)) return CMD_ERR;
      i += 3;
    } else if (strcmp(w, "stages") == 0) {
      double x;
      if (opt_value(s, argc, argv, i, opt_find(hist_opts, w), &x)) return CMD_ERR;
      a->stages = (long)x;
      i++;
    } else if (strcmp(w, "start") == 0) {
      int k;
      if (opt_choice(s, argc, argv, i, "state or data", start_choices, ", ", " or ", &k)) return CMD_ERR;
      a->start_data = k == 1;
      i++;
    } else if (strcmp(w, "sens") == 0) {
      int k;
      if (opt_choice(s, argc, argv, i, "var or fd", sens_choices, ", ", " or ", &k)) return CMD_ERR;
      a->sens_fd = k == 1;
      i++;
    } else {
      return opt_unknown(s, argv, i, hist_opts, NULL);
    }
  }
  return CMD_OK;
}

static void column_list(const ss_csv *t, char *list, size_t size) {
  *list = 0;
  for (int i = 0; i < t->ncols; i++) {
    size_t l = strlen(list);
    snprintf(list + l, size - l, "%s%s", i ? ", " : "", t->name[i]);
  }
}

/* The column of word argi in t, or -1 after cmd_fail. */
static int need_column(cmd_session *s, const hist_args *a, const ss_csv *t, char **argv,
                       int argi) {
  int c = ss_csv_column(t, argv[argi]);
  if (c >= 0) return c;
  char list[512];
  column_list(t, list, sizeof list);
  cmd_fail(s, argi, "%s has no column '%s': its columns are %s", a->file, argv[argi], list);
  return -1;
}

/* The measurements: times, series and their sigmas, each checked with the
 * file's line. */
typedef struct hist_data {
  ss_csv t;
  double *tv, *yv, *sv;
} hist_data;

static int read_history(cmd_session *s, const hist_args *a, char **argv, hist_data *d) {
  memset(d, 0, sizeof *d);
  if (cmd_read_csv(s, a->file, a->file_argi, &d->t)) return CMD_ERR;
  const ss_csv *t = &d->t;
  int tc = need_column(s, a, t, argv, a->tcol_argi);
  if (tc < 0) return CMD_ERR;
  double tf = !*t->unit[tc] || strcmp(t->unit[tc], "s") == 0 ? 1
              : strcmp(t->unit[tc], "ms") == 0                ? 1e-3
                                                              : 0;
  if (!tf)
    return cmd_fail(s, a->tcol_argi, "%s: the time column's unit [%s]: accepted s, ms", a->file,
                    t->unit[tc]);
  int col[SS_FIT_SERIES_MAX], scol[SS_FIT_SERIES_MAX];
  for (int j = 0; j < a->nser; j++) {
    if ((col[j] = need_column(s, a, t, argv, a->ser_argi[j])) < 0) return CMD_ERR;
    const char *u = t->unit[col[j]];
    if (*u && strcmp(u, a->si[j]->unit) != 0)
      return cmd_fail(s, a->ser_argi[j], "%s: the column %s is in [%s]; the series is in [%s]: "
                      "convert it, or leave the unit out", a->file, a->si[j]->name, u,
                      a->si[j]->unit);
    if (a->nsig && (scol[j] = need_column(s, a, t, argv, a->sig_argi[j])) < 0) return CMD_ERR;
  }
  size_t n = t->nrows, ns = (size_t)a->nser;
  d->tv = malloc((n + 1) * sizeof *d->tv);
  d->yv = malloc((n * ns + 1) * sizeof *d->yv);
  d->sv = a->nsig ? malloc((n * ns + 1) * sizeof *d->sv) : NULL;
  if (!d->tv || !d->yv || (a->nsig && !d->sv)) return cmd_fail(s, -1, "out of memory");
  for (size_t i = 0; i < n; i++) {
    const double *row = &t->v[i * (size_t)t->ncols];
    d->tv[i] = row[tc] * tf;
    if (!isfinite(d->tv[i]))
      return cmd_fail(s, a->file_argi, "%s:%d: the time %g is not finite", a->file, t->line[i],
                      row[tc]);
    if (i && !(d->tv[i] > d->tv[i - 1]))
      return cmd_fail(s, a->file_argi, "%s:%d: time %.9g s after %.9g s: the times must "
                      "increase", a->file, t->line[i], d->tv[i], d->tv[i - 1]);
    for (size_t j = 0; j < ns; j++) {
      double y = row[col[j]];
      if (!isfinite(y))
        return cmd_fail(s, a->file_argi, "%s:%d: %s %g is not finite", a->file, t->line[i],
                        a->si[j]->name, y);
      d->yv[i * ns + j] = y;
      if (d->sv) {
        double sg = row[scol[j]];
        if (!(sg > 0) || !isfinite(sg))
          return cmd_fail(s, a->sig_argi[j], "%s:%d: %s %g: accepted above 0", a->file,
                          t->line[i], t->name[scol[j]], sg);
        d->sv[i * ns + j] = sg;
      }
    }
  }
  return CMD_OK;
}

static void free_history(hist_data *d) {
  free(d->tv);
  free(d->yv);
  free(d->sv);
  ss_csv_free(&d->t);
}

static void print_history(cmd_session *s, const hist_args *a, const hist_data *d,
                          const ss_fit_hist_result *h) {
  const ss_fit_result *r = &h->fit;
  char b1[32], b2[32], names[256] = "";
  for (int k = 0; k < a->np; k++) {
    size_t l = strlen(names);
    snprintf(names + l, sizeof names - l, "%s%s", k ? " " : "", a->par[k]->name);
  }
  fprintf(s->out, "fit of %s to the time history %s:\n", names, a->file);
  fprintf(s->out, "  %zu times (t %s .. %s s) x %d series, %d parameter%s, %d iterations%s\n",
          h->i1 - h->i0, cmd_fmt(d->tv[h->i0], b1, sizeof b1),
          cmd_fmt(d->tv[h->i1 - 1], b2, sizeof b2), a->nser, a->np, a->np == 1 ? "" : "s",
          r->iterations,
          r->flags & SS_FIT_NOT_CONVERGED ? " (NOT converged: the iteration limit came first)" : "");
  fprintf(s->out, "  %ld simulations (%ld steps), %.2f s", h->cost.sims, h->cost.steps, h->wall);
  if (h->stages > 1) fprintf(s->out, "; the window grown in %d stages", h->stages);
  fputc('\n', s->out);
  print_params(s, r);
  const char *head[] = {"series", "residual RMS", a->nsig ? "sigma RMS" : "scale", "unit"};
  cmd_table t;
  cmd_table_init(&t, 4, head, NULL, "lrrl");
  for (int j = 0; j < a->nser; j++) {
    char c[2][48];
    const char *row[] = {a->si[j]->name, cmd_cell_g(h->rms_series[j], 4, c[0], 48),
                         cmd_cell_g(h->scale[j], 4, c[1], 48), a->si[j]->unit};
    cmd_table_row(&t, row);
  }
  cmd_table_show(s, &t, 2);
  cmd_table_free(&t);
  fprintf(s->out, "  residuals weighted by %s: sqrt(chi^2/dof) = %.4g (%d dof)\n",
          a->nsig ? "the given sigma" : "each series' scale", r->s_resid, r->dof);
  fprintf(s->out, "  condition of the Jacobian (columns scaled by the values): %.3g\n", r->cond);
  if (a->sens_fd)
    fprintf(s->out, "  sensitivities: central differences of whole runs (step %g of each value);\n"
            "    at twice the step they differ by %.2g%% (RMS)\n", SS_FIT_FD_STEP,
            100 * h->sens_check);
  else
    fprintf(s->out, "  sensitivities: variational equations through the stick events;\n"
            "    central differences of runs (step 1e-6) differ by %.2g%% (RMS)\n",
            100 * h->sens_check);
  print_correlations(s, r);
  print_warnings(s, r);
  if (!a->nsig)
    fprintf(s->out, "  (the errors assume the residuals are independent noise: weighted by scale,\n"
            "    they are scaled by the residuals' own spread)\n");
}

static int run_history(cmd_session *s, int argc, char **argv, int argi) {
  hist_args a;
  if (parse_hist(s, argc, argv, argi, &a)) return CMD_ERR;
  hist_data d;
  int rc = read_history(s, &a, argv, &d);
  if (rc) {
    free_history(&d);
    return rc;
  }
  ss_fit_record rec = {d.t.nrows, d.tv, a.nser, {NULL}, d.yv, d.sv};
  for (int j = 0; j < a.nser; j++) rec.si[j] = a.si[j];
  ss_fit_hist_opts o;
  ss_fit_hist_opts_default(&o);
  o.np = a.np;
  for (int k = 0; k < a.np; k++) o.par[k] = a.par[k];
  o.t_from = a.t_from, o.t_to = a.t_to;
  o.stop = s->stop;
  o.grow_stages = (int)a.stages;
  o.sens = a.sens_fd ? ss_fit_sens_fd : ss_fit_sens_var;
  ss_fit_start st = {SS_FIT_START_PARAMS, {0}, {0}, 0, 0, 0, 0};
  if (a.start_data) {
    size_t i0 = 0;
    while (i0 < rec.n && rec.t[i0] < a.t_from) i0++;
    ss_fit_start_from_record(&rec, i0 < rec.n ? i0 : 0, &st);
  }
  ss_params fitted;
  ss_fit_hist_result h;
  ss_error e = {0};
  rc = ss_fit_history(&s->p, &st, &rec, &o, &fitted, &h, &e);
  if (rc == SS_EINTR) {
    free_history(&d);
    return cmd_fail(s, -1, "%s: nothing changed", e.msg), CMD_INTR;
  }
  if (rc) {
    free_history(&d);
    return cmd_fail(s, rc == SS_EINVAL ? a.file_argi : -1, "%s: %s", a.file, e.msg);
  }
  print_history(s, &a, &d, &h);
  cmd_res_fit v;
  memset(&v, 0, sizeof v);
  v.history = 1;
  v.start = s->p, v.fitted = fitted, v.r = h.fit;
  snprintf(v.file, sizeof v.file, "%s", a.file);
  v.rows = h.i1 - h.i0, v.nser = a.nser;
  for (int j = 0; j < a.nser; j++) v.si[j] = a.si[j], v.rms_series[j] = h.rms_series[j];
  v.t = malloc(v.rows * sizeof *v.t);
  v.y = malloc(v.rows * (size_t)a.nser * sizeof *v.y);
  if (v.t && v.y) {
    memcpy(v.t, d.tv + h.i0, v.rows * sizeof *v.t);
    memcpy(v.y, d.yv + h.i0 * (size_t)a.nser, v.rows * (size_t)a.nser * sizeof *v.y);
    v.yhat = h.yhat, v.yhat0 = h.yhat0;
    h.yhat = h.yhat0 = NULL;
    const cmd_result *kept = cmd_result_keep(s, &cmd_kind_fit, NULL, &v);
    if (kept) cmd_result_remember(s, kept, argc, argv, NULL);
  } else {
    free(v.t);
    free(v.y);
  }
  ss_fit_hist_free(&h);
  free_history(&d);
  return apply_fit(s, a.apply, &fitted, "the fitted values are the session's");
}

/* ---- fit cycle PARAM...: the drive to a measured limit cycle ----------------------- */

static const cmd_opt cycle_opts[] = {
    {"to", "file text series...", NULL, "FILE.csv T w1 [w2]",
     "the record: the time column and w1 (and w2) measured on the cycle", NULL, 0, 0, 0},
    {"from", "num =to num", NULL, "T0 to T1", "the record's window (s): on the cycle, after the "
     "transient", NULL, 0, 0, 0},
    {"period", "num", NULL, "T", "the period given directly (s; error 0.1%)", "s", CMD_GT(0)},
    {"w1max", "num", NULL, "W", "w1's largest value given directly (rad/s; error 0.1%)", "rad/s",
     0, 0, 0},
    {"w1min", "num", NULL, "W", "w1's smallest value given directly (rad/s; error 0.1%)",
     "rad/s", 0, 0, 0},
    {"stick1", "num", NULL, "F", "wheel 1's stick fraction given directly (error 0.01)", NULL,
     CMD_IN(0, 1)},
    {"stick2", "num", NULL, "F", "wheel 2's stick fraction given directly (error 0.01)", NULL,
     CMD_IN(0, 1)},
    {"sens", "choice", sens_choices, NULL,
     "the sensitivities: var (default) the periodic orbit's own, from its variational "
     "equations through the stick events, two passes per iteration; fd central differences "
     "of converged cycles, 2 shootings per parameter and iteration", NULL, 0, 0, 0},
    {"apply", "", NULL, NULL, "sets the fitted values", NULL, 0, 0, 0},
    CMD_OPT_END};

/* Keeps a cycle's fit for plot fit (takes tw and yw over: the record's
 * first cycles, nrows x nw; NULL when the features were given, then three
 * periods of the computed cycles) and records it for save. */
static void keep_cycle(cmd_session *s, const ss_fit_cycle_data *d, const ss_fit_cycle_result *r,
                       const ss_params *fitted, const char *file, double *tw, double *yw,
                       size_t nrows, int nw, int argc, char **argv) {
  cmd_res_fit v;
  memset(&v, 0, sizeof v);
  v.cycle = 1;
  v.start = s->p, v.fitted = *fitted, v.r = r->fit, v.cyc = *d;
  memcpy(v.model, r->model, sizeof v.model);
  snprintf(v.file, sizeof v.file, "%s", file);
  double level = d->level, t_align = d->t_cross;
  if (!yw) { /* given directly: three periods of both wheels from w1's middle */
    free(tw);
    nrows = 601, nw = 2, t_align = 0;
    level = 0.5 * (r->model[SS_FIT_CYC_W1MAX] + r->model[SS_FIT_CYC_W1MIN]);
    tw = malloc(nrows * sizeof *tw);
    for (size_t i = 0; tw && i < nrows; i++)
      tw[i] = 3 * r->model[SS_FIT_CYC_PERIOD] * (double)i / (double)(nrows - 1);
  }
  v.rows = nrows, v.nser = nw, v.t = tw, v.y = yw;
  v.yhat = malloc((nrows * (size_t)nw + 1) * sizeof *v.yhat);
  v.yhat0 = malloc((nrows * (size_t)nw + 1) * sizeof *v.yhat0);
  double *w[2][2] = {{NULL, NULL}, {NULL, NULL}};
  ss_error e = {0};
  int ok = tw && v.yhat && v.yhat0;
  for (int q = 0; ok && q < 2; q++) {
    double *out = q ? v.yhat0 : v.yhat;
    for (int j = 0; j < 2; j++) w[q][j] = malloc((nrows + 1) * sizeof(double));
    ok = w[q][0] && w[q][1] &&
         ss_fit_cycle_trace(q ? &s->p : fitted, q ? &r->x0_start : &r->x0,
                            q ? r->model0[SS_FIT_CYC_PERIOD] : r->model[SS_FIT_CYC_PERIOD], level,
                            t_align, tw, nrows, w[q][0], w[q][1], &e) == SS_OK;
    for (size_t i = 0; ok && i < nrows; i++)
      for (int j = 0; j < nw; j++) out[i * (size_t)nw + (size_t)j] = w[q][j][i];
  }
  for (int q = 0; q < 2; q++) free(w[q][0]), free(w[q][1]);
  if (!ok) { /* the start's cycle may not cross the fitted one's middle: not drawn */
    free(v.yhat0), v.yhat0 = NULL;
    if (!tw || !v.yhat) {
      free(tw), free(yw), free(v.yhat);
      return;
    }
  }
  const cmd_result *kept = cmd_result_keep(s, &cmd_kind_fit, NULL, &v);
  if (kept) cmd_result_remember(s, kept, argc, argv, NULL);
}

/* A computed cycle whose period is about a whole multiple (or fraction) of
 * the measured one is another cycle than the record's: a period-doubled one
 * (or the record's is); its features cannot be matched by a small change,
 * and a fit from it does not find the record's cycle.  Said, for the start
 * and the fitted parameters. */
static void cycle_multiple(cmd_session *s, const ss_fit_cycle_data *d, const double *model,
                           const char *which) {
  if (!d->have[SS_FIT_CYC_PERIOD]) return;
  double T = d->value[SS_FIT_CYC_PERIOD], q = model[SS_FIT_CYC_PERIOD] / T;
  if (!(T > 0) || !isfinite(q)) return;
  double k = q >= 1 ? round(q) : round(1 / q);
  if (k < 2 || fabs((q >= 1 ? q : 1 / q) - k) > 0.15 * k) return;
  cmd_say(s, 2, "warning: the %s limit cycle's period %.6g s is about %s the measured %.6g s: "
                "it is another cycle than the record's (%s), which a small change of the "
                "parameters does not turn into it; start from values whose limit cycle has the "
                "record's period (limitcycle shows it)",
          which, model[SS_FIT_CYC_PERIOD], q >= 1 ? (k == 2 ? "twice" : "a multiple of")
                                                  : (k == 2 ? "half" : "a fraction of"),
          T, q >= 1 ? "a period-doubled cycle, or one of several returns" : "the record's is a "
                                                                           "period-doubled one");
}

static int run_cycle(cmd_session *s, int argc, char **argv) {
  ss_fit_hist_opts o;
  ss_fit_hist_opts_default(&o);
  o.stop = s->stop;
  int i = 2, apply = 0, file_argi = -1, tcol = -1, scol[2] = {-1, -1}, nw = 0, direct = 0;
  double t_from = -INFINITY, t_to = INFINITY;
  ss_fit_cycle_data d;
  memset(&d, 0, sizeof d);
  for (; i < argc && !opt_find(cycle_opts, argv[i]); i++) {
    const ss_param_info *pi;
    if (o.np == SS_FIT_PARAMS_MAX)
      return cmd_fail(s, i, "at most %d parameters are fitted at once", SS_FIT_PARAMS_MAX);
    if (cmd_arg_param(s, argv, i, &pi)) return CMD_ERR;
    if (pi->flags & (SS_PF_ENUM | SS_PF_INT))
      return cmd_fail(s, i, "'%s' cannot be fitted: accepted parameters that are numbers (not "
                      "a choice or a count)", pi->name);
    o.par[o.np++] = pi;
  }
  if (o.np == 0)
    return cmd_fail(s, i < argc ? i : -1, "fit cycle needs the parameters to fit: fit cycle "
                    "PARAM... to FILE.csv T w1 [w2], or period T ...");
  for (; i < argc; i++) {
    const char *w = argv[i];
    const cmd_opt *op = opt_find(cycle_opts, w);
    if (!op) return opt_unknown(s, argv, i, cycle_opts, NULL);
    if (strcmp(w, "apply") == 0) {
      apply = 1;
    } else if (strcmp(w, "sens") == 0) {
      int k;
      if (opt_choice(s, argc, argv, i, "var or fd", sens_choices, ", ", " or ", &k)) return CMD_ERR;
      o.sens = k == 1 ? ss_fit_sens_fd : NULL;
      i++;
    } else if (strcmp(w, "to") == 0) {
      if (i + 3 >= argc) return cmd_fail(s, i, "to FILE.csv T w1 [w2]: the file, its time "
                                         "column and w1");
      file_argi = i + 1;
      if (cmd_arg_file_in(s, argv, file_argi)) return CMD_ERR;
      tcol = i + 2;
      for (i += 3; i < argc && !opt_find(cycle_opts, argv[i]) && nw < 2; i++) {
        if (strcmp(argv[i], nw ? "w2" : "w1") != 0)
          return cmd_fail(s, i, "'%s': the cycle is measured on %s", argv[i],
                          nw ? "w1 and w2 (in that order)" : "w1 (and w2)");
        scol[nw++] = i;
      }
      i--;
    } else if (strcmp(w, "from") == 0) {
      if (range_at(s, argc, argv, i, &time_window, &t_from, &t_to)) return CMD_ERR;
      i += 3;
    } else {
      double x;
      if (opt_value(s, argc, argv, i, op, &x)) return CMD_ERR;
      int k = 0;
      while (strcmp(ss_fit_cycle_feature(k, NULL), w) != 0) k++;
      d.have[k] = 1, d.value[k] = x;
      d.sigma[k] = k >= SS_FIT_CYC_STICK1 ? 0.01 : 1e-3 * fabs(x);
      direct = 1;
      i++;
    }
  }
  if ((file_argi < 0) == !direct)
    return cmd_fail(s, -1, "fit cycle takes the cycle from a record (to FILE.csv T w1) or "
                    "given directly (period T ...): one of them");
  char b1[32];
  double *tw = NULL, *yw = NULL; /* the record's first cycles, for plot fit */
  size_t nrows = 0;
  if (file_argi >= 0) {
    hist_args a;
    memset(&a, 0, sizeof a);
    a.file = argv[file_argi], a.file_argi = file_argi, a.tcol_argi = tcol, a.nser = nw;
    for (int k = 0; k < nw; k++) a.ser_argi[k] = scol[k], a.si[k] = ss_series_find(argv[scol[k]]);
    hist_data hd;
    int rc = read_history(s, &a, argv, &hd);
    if (rc) {
      free_history(&hd);
      return rc;
    }
    size_t i0 = 0, i1 = hd.t.nrows;
    while (i0 < i1 && hd.tv[i0] < t_from) i0++;
    while (i1 > i0 && hd.tv[i1 - 1] > t_to) i1--;
    double *w1 = malloc((i1 - i0 + 1) * sizeof *w1), *w2 = malloc((i1 - i0 + 1) * sizeof *w2);
    if (!w1 || !w2) rc = cmd_fail(s, -1, "out of memory");
    for (size_t q = i0; !rc && q < i1; q++) {
      w1[q - i0] = hd.yv[q * (size_t)nw];
      if (nw == 2) w2[q - i0] = hd.yv[q * 2 + 1];
    }
    ss_error e = {0};
    if (!rc && ss_fit_cycle_measure(hd.tv + i0, w1, nw == 2 ? w2 : NULL, i1 - i0, s->p.v / s->p.r,
                                    &d, &e) != SS_OK)
      rc = cmd_fail(s, file_argi, "%s: %s", a.file, e.msg);
    if (!rc) { /* a quarter period before the first crossing to three periods after it */
      double T = d.value[SS_FIT_CYC_PERIOD];
      size_t a0 = i0, a1;
      while (a0 < i1 && hd.tv[a0] < d.t_cross - 0.25 * T) a0++;
      for (a1 = a0; a1 < i1 && hd.tv[a1] <= d.t_cross + 3 * T; a1++) {}
      nrows = a1 - a0;
      tw = malloc((nrows + 1) * sizeof *tw);
      yw = malloc((nrows * (size_t)nw + 1) * sizeof *yw);
      if (tw && yw) {
        memcpy(tw, hd.tv + a0, nrows * sizeof *tw);
        memcpy(yw, hd.yv + a0 * (size_t)nw, nrows * (size_t)nw * sizeof *yw);
      }
    }
    free(w1);
    free(w2);
    free_history(&hd);
    if (rc) return rc;
  }
  ss_params fitted;
  ss_fit_cycle_result r;
  ss_error e = {0};
  int rc = ss_fit_cycle(&s->p, &d, &o, &fitted, &r, &e);
  if (rc) {
    free(tw), free(yw);
    if (rc == SS_EINTR) return cmd_fail(s, -1, "%s: nothing changed", e.msg), CMD_INTR;
    return cmd_fail(s, -1, "%s", e.msg);
  }
  char names[256] = "";
  for (int k = 0; k < o.np; k++) {
    size_t l = strlen(names);
    snprintf(names + l, sizeof names - l, "%s%s", k ? " " : "", o.par[k]->name);
  }
  fprintf(s->out, "fit of %s to the limit cycle %s%s:\n", names,
          file_argi >= 0 ? "of " : "given", file_argi >= 0 ? argv[file_argi] : "");
  if (d.ncycles)
    fprintf(s->out, "  %d cycles measured; noise on w1 %s rad/s, stuck within %s rad/s of v/r\n",
            d.ncycles, cmd_cell_g(d.noise[0], 3, b1, sizeof b1),
            cmd_cell_g(d.stuck_band[0], 3, (char[32]){0}, 32));
  if (d.ncycles && d.unsettled_z > SS_FIT_CYC_UNSETTLED) {
    const char *unit, *nm = ss_fit_cycle_feature(d.unsettled_k, &unit);
    char c[2][48];
    cmd_say(s, 2, "warning: the record's first cycle differs from its later ones by %.3g "
                  "standard deviations of a cycle (%s %s against %s %s): it holds a transient, "
                  "or the motion is not periodic; a limit cycle is fitted to a settled record "
                  "(fit a later window: from T0 to T1)",
            d.unsettled_z, nm, cmd_cell_g(d.unsettled_first, 6, c[0], 48),
            cmd_cell_g(d.unsettled_late, 6, c[1], 48), unit);
  }
  fprintf(s->out, "  %d iterations%s, %ld limit cycles computed, %.2f s\n", r.fit.iterations,
          r.fit.flags & SS_FIT_NOT_CONVERGED ? " (NOT converged)" : "", r.orbits, r.wall);
  const char *head[] = {"feature", "measured", "std error", "start", "fitted", "unit"};
  cmd_table t;
  cmd_table_init(&t, 6, head, NULL, "lrrrrl");
  for (int k = 0; k < SS_FIT_CYC_N; k++) {
    if (!d.have[k]) continue;
    char c[4][48];
    const char *unit, *nm = ss_fit_cycle_feature(k, &unit);
    const char *row[] = {nm, cmd_cell_g(d.value[k], 6, c[0], 48), cmd_cell_g(d.sigma[k], 2, c[1], 48),
                         cmd_cell_g(r.model0[k], 6, c[2], 48), cmd_cell_g(r.model[k], 6, c[3], 48),
                         *unit ? unit : "-"};
    cmd_table_row(&t, row);
  }
  cmd_table_show(s, &t, 2);
  cmd_table_free(&t);
  print_params(s, &r.fit);
  if (r.fit.dof > 0)
    fprintf(s->out, "  residuals: sqrt(chi^2/dof) = %.4g (%d dof)\n", r.fit.s_resid, r.fit.dof);
  fprintf(s->out, "  condition of the Jacobian (columns scaled by the values): %.3g\n", r.fit.cond);
  if (r.sens_fd)
    fprintf(s->out, "  sensitivities: central differences of converged cycles (step %g of each\n"
            "    value); at twice the step they differ by %.2g%% (RMS)\n", r.h_rel,
            100 * r.sens_check);
  else
    fprintf(s->out, "  sensitivities: the periodic orbit's own (variational equations, %ld\n"
            "    passes); differences of cycles (step %g) differ by %.2g%% (RMS)\n", r.passes,
            r.h_rel, 100 * r.sens_check);
  print_correlations(s, &r.fit);
  print_warnings(s, &r.fit);
  cycle_multiple(s, &d, r.model0, "start");
  cycle_multiple(s, &d, r.model, "fitted");
  keep_cycle(s, &d, &r, &fitted, file_argi >= 0 ? argv[file_argi] : "", tw, yw, nrows, nw, argc,
             argv);
  return apply_fit(s, apply, &fitted, "the fitted values are the session's");
}

static int run_fit(cmd_session *s, int argc, char **argv) {
  if (s->drv && !(argc >= 2 && strcmp(argv[1], "law") == 0)) return cmd_fit_drive(s, argc, argv);
  if (argc >= 2 && strcmp(argv[1], "law") == 0) return run_law(s, argc, argv);
  if (argc >= 2 && strcmp(argv[1], "history") == 0) return run_history(s, argc, argv, 2);
  if (argc >= 2 && strcmp(argv[1], "cycle") == 0) return run_cycle(s, argc, argv);
  if (argc >= 2 && ss_param_find(argv[1])) return run_history(s, argc, argv, 1);
  return cmd_fail(s, argc > 1 ? 1 : -1, "%s%s%sfit law paper|polach to FILE.csv ..., or fit "
                  "[history] PARAM... to FILE.csv T SERIES...", argc > 1 ? "'" : "",
                  argc > 1 ? argv[1] : "", argc > 1 ? "' is neither law nor a parameter: " : "");
}

static const cmd_syntax fit_syntax[] = {
    {"law", "choice [", fit_laws, fit_opts},
    {"history", "param... =to file text series...", NULL, hist_opts},
    {"cycle", "param... [", NULL, cycle_opts},
    {NULL, NULL, NULL, NULL}};

static const cmd_def cmds[] = {
    {"fit",
     "fit law paper|polach [PRESET] to FILE.csv [weights COL|sigma COL] [fix NAME...] "
     "[free NAME...] [from S0 to S1] [contact NAME] [apply] | fit [history] PARAM... to FILE.csv T SERIES... "
     "[sigma COL...] [from T0 to T1] [start state|data] [sens var|fd] [stages K] [apply] | "
     "fit cycle PARAM... [to FILE.csv T SERIES...] [from T0 to T1] [period T] [w1max W] [w1min W] [stick1 F] "
     "[stick2 F] [sens var|fd] [apply]",
     "fit a friction law to a characteristic, or the drive to a time history",
     "fit law: fits the law's adhesion tau(s) to measured points by least\n"
     "squares (GSL's multifit_nlinear trust region, the law's analytic\n"
     "derivatives in its parameters), starting from the session's values (or\n"
     "the law's PRESET: polach dry|wet), each parameter kept inside its range\n"
     "of the parameter table.  FILE.csv: a header, then rows; the first column\n"
     "is the slip velocity (unit in the header: s [m/s], [mm/s] or [km/h]), the\n"
     "second the adhesion coefficient ([-] or [%]).\n"
     "Held unless freed: the paper law's b (below any measured slip) and delta\n"
     "(numerical), Polach's contact semi-axes pol_a and pol_b (only C a^2 b\n"
     "enters the law).\n"
     "Prints the fitted values with standard errors (from the Jacobian at the\n"
     "solution, scaled by the residual variance) and correlations, the residual\n"
     "RMS, the condition of the problem, warnings where a parameter is not\n"
     "identifiable (near-singular Jacobian, a correlation above 0.99, a value at\n"
     "its range's end), and the tangent construction's m_R, k_0, M_0, K_m before\n"
     "and after with their propagated standard errors.\n"
     "\n"
     "fit [history] PARAM... to FILE.csv T SERIES...: fits parameters of the\n"
     "drive (stiffnesses, inertias, M0, Km, the law's) to a measured time\n"
     "history: T names the file's time column ([s] or [ms]), SERIES... the\n"
     "columns that are series of the drive (plot time's names: w1, wr, Mshaft,\n"
     "...; a unit in the header must be the series').  Each trial simulates\n"
     "from the start (start state: the parameters' initial state; start data:\n"
     "the measured rates and twists of the first row, the rest from the steady\n"
     "sliding state, so that the first row's noise enters the start) and\n"
     "resamples the series onto the measurement times through the integrator's\n"
     "dense output; the residuals are weighted by each series' standard\n"
     "deviation over the window (or by sigma COL...).  Least squares as for the\n"
     "law (positive parameters through their logarithm), the output likewise,\n"
     "with each series' residual RMS.  The sensitivities (sens var, the\n"
     "default) come from the variational equations: one run per iteration\n"
     "carries d(state)/d(parameter) through every stick event by its saltation\n"
     "matrix, for M0 Km k1 kr c1 cr I Ip Ir Q and the law's parameters (the\n"
     "others, v r u and the initial rates, by differences of runs); sens fd\n"
     "takes central differences of whole runs instead (step 1e-5, 2 runs per\n"
     "parameter and iteration).  Either is checked at the solution against\n"
     "central differences.\n"
     "A stick-slip model is nonsmooth, and a fit of it behaves differently from\n"
     "a smooth one where a trial value makes a stick phase appear or vanish (or\n"
     "a wheel graze zero slip): the residuals have a kink or a jump there, and\n"
     "the sensitivities jump with the parameter.  The variational ones are\n"
     "those of the trial run's own events (they do not see a stick that a\n"
     "neighbouring value would have), differences straddle it and average; so\n"
     "near such a value the step the trust region takes can be wrong, it may\n"
     "stop on the near side, and the standard errors there hold only for\n"
     "changes too small to move an event across a measurement time.  Over a\n"
     "long record the phase of the oscillation drifts with the parameters and\n"
     "the residuals have many minima.  So the window grows in stages (stages K,\n"
     "default 3: its first eighth, quarter, half, then the whole); start close\n"
     "(plot fit draws the start's series too).  A record that never sticks\n"
     "says nothing of the static friction: fitted for tau0 with M0 it is\n"
     "reported as not identifiable (correlated, near-singular).\n"
     "\n"
     "fit cycle PARAM...: for a stick-slip record, fits to the measured limit\n"
     "cycle instead of the transient (no unknown start state): its period, w1's\n"
     "extremes and both wheels' stick fractions, found in the record (to\n"
     "FILE.csv T w1 [w2], from T0 to T1 on the cycle: crossings of w1's middle\n"
     "with hysteresis, extremes off a parabola through 11 samples, a wheel stuck\n"
     "while within four noise deviations of v/r, the creep after a break-away\n"
     "included, and so on the computed cycle; errors from the scatter over the\n"
     "cycles) or given directly (period T ...).  Each trial's cycle by Newton\n"
     "shooting from the last.  The sensitivities (sens var, the default) are\n"
     "the periodic orbit's own: the section state's derivative by the implicit\n"
     "function theorem on the shooting system, from the variational equations\n"
     "through the stick events, then the period's, the extremes' and the stuck\n"
     "bands' crossing times' along the orbit (v r u, and the stick fractions of\n"
     "features given directly, by differences); sens fd takes central\n"
     "differences of converged cycles (step 1e-4).  Either is checked at the\n"
     "solution against differences.  A trial value at which a stick phase\n"
     "appears or vanishes changes the cycle's shape: the features have a kink\n"
     "there, and neither sensitivity sees past it.\n"
     "\n"
     "On a drive description (drive load): fit PARAM... to FILE.csv T SERIES...\n"
     "takes its parameters (axle.c, wheel1c.load, an alias as M0) and series\n"
     "(w.INERTIA, LINK.twist, LINK.M, CONTACT.s, CONTACT.tau, CONTACT.Mt, MOTOR.M);\n"
     "each trial runs from the drive's rolling state at the record's first time,\n"
     "resampled through the dense output.  The series are weighted first by their\n"
     "spread, then (several series) by their own residual RMS at that solution, so\n"
     "that the errors are those of each series' noise.  The Jacobian comes from\n"
     "the variational equations through every stick event (sens var, the default:\n"
     "links' k and c, motors' M0 and Km, contacts' loads and law parameters; the\n"
     "others, and every one with sens fd, by central differences of whole runs,\n"
     "step 1e-4 in the unknowns); from T0 to T1 fits that window (the run from its\n"
     "first time); start, stages and sigma are the paper's drive's so far.  fit law\n"
     "... contact NAME fits that contact's law (its own law,\n"
     "paper or polach) and apply sets NAME.KEY; the tangent construction is the\n"
     "paper's drive's and is not printed there.\n"
     "Example:\n"
     "  fit law paper to share/examples/adhesion-measured.csv sigma sigma\n"
     "  fit kr Km to share/examples/stickslip-measured.csv t w1 w2 wr Mshaft\n"
     "  drive load paper-damped; set M0 15e3; run 0.3; export r.csv t w.wheel1 axle.M\n"
     "  drive load paper-damped; set M0 15e3 axle.c 99; fit axle.c to r.csv t w.wheel1\n",
     run_fit, NULL, CMD_ARG_FILE, fit_syntax},
    {NULL, NULL, NULL, NULL, NULL, NULL, 0, NULL}};

const cmd_family cmd_family_fit = {"fit", "Calibration", cmds};
