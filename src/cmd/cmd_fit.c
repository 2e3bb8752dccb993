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
#include "cmd_args.h"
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
    CMD_OPT_END};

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
      if (i + 3 >= argc || strcmp(argv[i + 2], "to") != 0)
        return cmd_fail(s, i, "the slip range is from S0 to S1 (m/s)");
      if (cmd_arg_double(s, argv, i + 1, "slip S0", &a->s_from) ||
          cmd_arg_double(s, argv, i + 3, "slip S1", &a->s_to))
        return CMD_ERR;
      if (!(a->s_from >= 0 && a->s_to > a->s_from))
        return cmd_fail(s, i + 1, "slip range %g .. %g m/s: accepted 0 <= S0 < S1", a->s_from,
                        a->s_to);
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
  ss_error e = {0};
  size_t len;
  char *text = ss_read_file(a->file, &len, &e);
  if (!text) return cmd_fail(s, a->file_argi, "cannot read '%s': %s", a->file, e.msg);
  int rc = ss_csv_parse(t, text, a->file, &e);
  free(text);
  if (rc) return cmd_fail(s, a->file_argi, "%s", e.msg);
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
  if (r->np > 1) {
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
  } else {
    fprintf(s->out, "  the tangent construction: none (the law before or after has no maximum "
            "and inflection)\n");
  }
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

static int run_fit(cmd_session *s, int argc, char **argv) {
  fit_args a;
  if (parse(s, argc, argv, &a)) return CMD_ERR;
  ss_params start = s->p;
  ss_error e = {0};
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
      print_result(s, &a, &start, &r, sv, t.nrows);
      if (a.apply) {
        if (ss_params_check(&fitted, &e) != SS_OK) {
          rc = cmd_fail(s, -1, "the fitted values are not accepted: %s", e.msg);
        } else {
          s->p = fitted;
          if (!s->quiet)
            fprintf(s->out, "applied: the %s law with the fitted values is the session's law "
                    "(show friction)\n", a.law->name);
        }
      } else if (!s->quiet) {
        fprintf(s->out, "(nothing changed: add apply to set the fitted values)\n");
      }
    }
  }
  free(sv);
  free(tv);
  free(wv);
  ss_csv_free(&t);
  return rc;
}


static const cmd_syntax fit_syntax[] = {{"law", "choice [", fit_laws, fit_opts},
                                        {NULL, NULL, NULL, NULL}};

static const cmd_def cmds[] = {
    {"fit",
     "fit law paper|polach [PRESET] to FILE.csv [weights COL|sigma COL] [fix NAME...] "
     "[free NAME...] [from S0 to S1] [apply]",
     "fit a friction law to a measured characteristic, with standard errors",
     "Fits the law's adhesion tau(s) to measured points by least squares (GSL's\n"
     "multifit_nlinear trust region, the law's analytic derivatives in its\n"
     "parameters), starting from the session's values (or the law's PRESET:\n"
     "polach dry|wet), each parameter kept inside its range of the parameter\n"
     "table.  FILE.csv: a header, then rows; the first column is the slip\n"
     "velocity (unit in the header: s [m/s], [mm/s] or [km/h]), the second the\n"
     "adhesion coefficient ([-] or [%]).\n"
     "Held unless freed: the paper law's b (below any measured slip) and delta\n"
     "(numerical), Polach's contact semi-axes pol_a and pol_b (only C a^2 b\n"
     "enters the law).\n"
     "Prints the fitted values with standard errors (from the Jacobian at the\n"
     "solution, scaled by the residual variance) and correlations, the residual\n"
     "RMS, the condition of the problem, warnings where a parameter is not\n"
     "identifiable (near-singular Jacobian, a correlation above 0.99, a value at\n"
     "its range's end), and the tangent construction's m_R, k_0, M_0, K_m before\n"
     "and after with their propagated standard errors.\n"
     "Example:\n"
     "  fit law paper to share/examples/adhesion-measured.csv sigma sigma\n",
     run_fit, NULL, CMD_ARG_FILE, fit_syntax},
    {NULL, NULL, NULL, NULL, NULL, NULL, 0, NULL}};

const cmd_family cmd_family_fit = {"fit", "Calibration", cmds};
