/* `fit [history] PARAM... to FILE.csv T SERIES...` on a drive description
 * (drive load): the description's element parameters (axle.c, left.load,
 * an alias as M0) fitted to a measured time history of its series
 * (w.INERTIA, LINK.twist, LINK.M, CONTACT.s ...) by ss_sys_fit_history;
 * parses, reads the file, prints the fit and, with apply, sets the values. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "cmd_args.h"
#include "cmd_drive.h"
#include "stickslip/fit.h"
#include "stickslip/io.h"

typedef struct dfit_args {
  int np;
  const char *par[SS_FIT_PARAMS_MAX];
  const char *file;
  int file_argi, tcol_argi;
  int nser;
  int ser_argi[SS_FIT_SERIES_MAX];
  ss_quantity q[SS_FIT_SERIES_MAX];
  int apply, sens_fd;
  double t_from, t_to; /* the window (-INFINITY, INFINITY: the whole record) */
} dfit_args;

/* The quantity of that series name (1), or 0. */
static int find_quantity(cmd_session *s, const char *name, ss_quantity *out) {
  ss_quantity *q = calloc(SS_ORBIT_QTY_MAX, sizeof *q);
  if (!q) return 0;
  int n = cmd_drive_quantities(s, q, SS_ORBIT_QTY_MAX), found = 0;
  for (int k = 0; k < n && !found; k++)
    if (strcmp(q[k].name, name) == 0) *out = q[k], found = 1;
  free(q);
  return found;
}

static int parse(cmd_session *s, int argc, char **argv, int i, dfit_args *a) {
  const ss_drive *d = cmd_drive_desc(s);
  memset(a, 0, sizeof *a);
  a->t_from = -INFINITY, a->t_to = INFINITY;
  int has_to = 0;
  for (int k = i; k < argc; k++) has_to |= strcmp(argv[k], "to") == 0;
  if (!has_to)
    return cmd_fail(s, -1, "fit on drive %s needs the parameters and the measurements: fit "
                    "PARAM... to FILE.csv T SERIES... (or fit law paper|polach to FILE.csv "
                    "contact NAME)", d->name);
  for (; i < argc && strcmp(argv[i], "to") != 0; i++) {
    if (a->np == SS_FIT_PARAMS_MAX)
      return cmd_fail(s, i, "at most %d parameters are fitted at once", SS_FIT_PARAMS_MAX);
    ss_drive_ref ref;
    ss_error e = {0};
    if (ss_drive_find(d, argv[i], &ref, &e))
      return cmd_fail(s, i, "%s (show lists drive %s's parameters)", e.msg, d->name);
    for (int k = 0; k < a->np; k++)
      if (strcmp(a->par[k], argv[i]) == 0) return cmd_fail(s, i, "%s is named twice", argv[i]);
    a->par[a->np++] = argv[i];
  }
  if (a->np == 0)
    return cmd_fail(s, i < argc ? i : -1, "fit needs the parameters to fit: fit PARAM... to "
                    "FILE.csv T SERIES... (drive %s's, as show lists them: axle.c, M0 ...)",
                    d->name);
  if (i + 1 >= argc)
    return cmd_fail(s, i < argc ? i : -1, "fit needs the measurements: to FILE.csv T SERIES...");
  a->file = argv[i + 1];
  a->file_argi = i + 1;
  if (cmd_arg_file_in(s, argv, i + 1)) return CMD_ERR;
  i += 2;
  if (i >= argc)
    return cmd_fail(s, -1, "after the file: the time column's name and the series measured "
                    "(t w.wheel1 axle.M ...)");
  a->tcol_argi = i++;
  for (; i < argc && strcmp(argv[i], "sens") && strcmp(argv[i], "apply") &&
         strcmp(argv[i], "from");
       i++) {
    if (a->nser == SS_FIT_SERIES_MAX)
      return cmd_fail(s, i, "at most %d series are fitted at once", SS_FIT_SERIES_MAX);
    if (!find_quantity(s, argv[i], &a->q[a->nser]))
      return cmd_fail(s, i, "'%s' is not a series of drive %s that a fit can compare: the "
                      "inertias' rates (w.NAME), the links' twists and torques, the contacts' "
                      "slips, adhesion and torques, the motors' torques (show lists them)",
                      argv[i], d->name);
    for (int k = 0; k < a->nser; k++)
      if (strcmp(argv[a->ser_argi[k]], argv[i]) == 0)
        return cmd_fail(s, i, "%s is named twice", argv[i]);
    a->ser_argi[a->nser++] = i;
  }
  if (a->nser == 0)
    return cmd_fail(s, i < argc ? i : -1, "the series measured are missing after the time "
                    "column: to %s t w.%s ...", a->file, d->inertia[0].name);
  for (; i < argc; i++) {
    if (strcmp(argv[i], "apply") == 0) {
      a->apply = 1;
    } else if (strcmp(argv[i], "from") == 0) {
      if (cmd_fit_window(s, argc, argv, i, &a->t_from, &a->t_to)) return CMD_ERR;
      i += 3;
    } else if (strcmp(argv[i], "sens") == 0) {
      if (i + 1 >= argc) return cmd_fail(s, i, "sens needs var or fd");
      if (strcmp(argv[i + 1], "var") != 0 && strcmp(argv[i + 1], "fd") != 0)
        return cmd_fail(s, i + 1, "sens '%s': accepted var or fd", argv[i + 1]);
      a->sens_fd = strcmp(argv[i + 1], "fd") == 0;
      i++;
    } else {
      return cmd_fail(s, i, "'%s': on a description fit takes from T0 to T1, sens var|fd "
                      "and apply after the series (start, stages and sigma are the paper's "
                      "drive's so far)", argv[i]);
    }
  }
  return CMD_OK;
}

typedef struct dfit_data {
  ss_csv t;
  double *tv, *yv;
  size_t n;
} dfit_data;

static int read_data(cmd_session *s, const dfit_args *a, char **argv, dfit_data *x) {
  memset(x, 0, sizeof *x);
  if (cmd_read_csv(s, a->file, a->file_argi, &x->t)) return CMD_ERR;
  const ss_csv *t = &x->t;
  int col[SS_FIT_SERIES_MAX + 1];
  for (int j = 0; j <= a->nser; j++) {
    int argi = j ? a->ser_argi[j - 1] : a->tcol_argi;
    col[j] = ss_csv_column(t, argv[argi]);
    if (col[j] < 0)
      return cmd_fail(s, argi, "%s has no column '%s'", a->file, argv[argi]);
    const char *u = t->unit[col[j]], *want = j ? a->q[j - 1].unit : "s";
    if (*u && strcmp(u, want) != 0)
      return cmd_fail(s, argi, "%s: the column %s is in [%s]; the series is in [%s]: convert "
                      "it, or leave the unit out", a->file, argv[argi], u, want);
  }
  size_t n = 0, ns = (size_t)a->nser;
  for (size_t i = 0; i < t->nrows; i++) {
    double ti = t->v[i * (size_t)t->ncols + (size_t)col[0]];
    n += ti >= a->t_from && ti <= a->t_to;
  }
  if (n < 2)
    return cmd_fail(s, a->file_argi, "%s: %zu measurement time%s within the window %g .. %g s",
                    a->file, n, n == 1 ? "" : "s", a->t_from, a->t_to);
  x->tv = malloc((n + 1) * sizeof *x->tv);
  x->yv = malloc((n * ns + 1) * sizeof *x->yv);
  if (!x->tv || !x->yv) return cmd_fail(s, -1, "out of memory");
  size_t k = 0;
  for (size_t i = 0; i < t->nrows; i++) {
    const double *row = &t->v[i * (size_t)t->ncols];
    double ti = row[col[0]];
    if (!isfinite(ti) || (i && !(ti > t->v[(i - 1) * (size_t)t->ncols + (size_t)col[0]])))
      return cmd_fail(s, a->file_argi, "%s:%d: time %.9g s: the times must be finite and "
                      "increase", a->file, t->line[i], ti);
    if (!(ti >= a->t_from && ti <= a->t_to)) continue;
    x->tv[k] = ti;
    for (size_t j = 0; j < ns; j++) {
      double y = row[col[j + 1]];
      if (!isfinite(y))
        return cmd_fail(s, a->file_argi, "%s:%d: %s %g is not finite", a->file, t->line[i],
                        argv[a->ser_argi[j]], y);
      x->yv[k * ns + j] = y;
    }
    k++;
  }
  x->n = n;
  return CMD_OK;
}

static void print_fit(cmd_session *s, const ss_drive *d, const dfit_args *a, const dfit_data *x,
                      const ss_sys_fit_result *r, double wall) {
  char names[256] = "";
  for (int k = 0; k < a->np; k++) {
    size_t l = strlen(names);
    snprintf(names + l, sizeof names - l, "%s%s", k ? " " : "", a->par[k]);
  }
  fprintf(s->out, "fit of %s on drive %s to the time history %s:\n", names, d->name, a->file);
  fprintf(s->out, "  %zu times (t %.6g .. %.6g s) x %d series, %d parameter%s, %d iterations%s\n",
          x->n, x->tv[0], x->tv[x->n - 1], a->nser, a->np, a->np == 1 ? "" : "s",
          r->iterations,
          r->flags & SS_FIT_NOT_CONVERGED ? " (NOT converged: the iteration limit came first)" : "");
  cmd_say(s, 2, "each trial runs from the drive's rolling state at t = %.6g s (the record "
          "starts where the drive rolled); %s; %ld simulations (%ld steps), %.2f s", x->tv[0],
          a->sens_fd ? "sens fd: the Jacobian by central differences of whole runs, step 1e-4 "
                       "in the unknowns (a positive parameter's logarithm), 2 runs per "
                       "parameter and iteration"
                     : "sens var: the Jacobian from the variational equations through every "
                       "stick event (one run per iteration; inertias, radii, ratios and the "
                       "vehicle's parameters by central differences of runs)",
          r->cost.sims, r->cost.steps, wall);
  const char *head[] = {"parameter", "start", "fitted", "std error", "unit"};
  cmd_table t;
  cmd_table_init(&t, 5, head, NULL, "lrrrl");
  for (int k = 0; k < a->np; k++) {
    char b[3][48];
    ss_drive_ref ref;
    ss_error e = {0};
    const ss_drive_key *key = ss_drive_find(d, a->par[k], &ref, &e) == SS_OK
                                  ? ss_drive_ref_key(d, &ref) : NULL;
    snprintf(b[0], 48, "%.6g", r->start[k]);
    snprintf(b[1], 48, "%.6g", r->value[k]);
    snprintf(b[2], 48, "%.3g", r->se[k]);
    const char *row[] = {a->par[k], b[0], b[1], b[2], key && *key->unit ? key->unit : "-"};
    cmd_table_row(&t, row);
  }
  cmd_table_show(s, &t, 2);
  cmd_table_free(&t);
  for (int i = 0; i < a->np; i++)
    for (int j = i + 1; j < a->np; j++)
      fprintf(s->out, "  correlation %s, %s: %+.3f%s\n", a->par[i], a->par[j],
              r->corr[i * a->np + j],
              fabs(r->corr[i * a->np + j]) > 0.99 ? " (NOT told apart by this record)" : "");
  const char *h2[] = {"series", "residual RMS", "scale", "unit"};
  cmd_table_init(&t, 4, h2, NULL, "lrrl");
  for (int j = 0; j < a->nser; j++) {
    char b[2][48];
    snprintf(b[0], 48, "%.4g", r->rms_series[j]);
    snprintf(b[1], 48, "%.4g", r->scale[j]);
    const char *row[] = {a->q[j].name, b[0], b[1], *a->q[j].unit ? a->q[j].unit : "-"};
    cmd_table_row(&t, row);
  }
  cmd_table_show(s, &t, 2);
  cmd_table_free(&t);
  fprintf(s->out, "  residual deviation %.4g (weighted by each series' scale), %d degrees of "
                  "freedom\n", r->s_resid, r->dof);
}

int cmd_fit_drive(cmd_session *s, int argc, char **argv) {
  int i = 1;
  if (argc >= 2 && strcmp(argv[1], "cycle") == 0)
    return cmd_fail(s, 1, "fit cycle works on the paper's drive only so far (drive load paper); "
                    "on a description: fit PARAM... to FILE.csv T SERIES..., fit law ... "
                    "contact NAME");
  if (argc >= 2 && strcmp(argv[1], "history") == 0) i = 2;
  dfit_args a;
  if (parse(s, argc, argv, i, &a)) return CMD_ERR;
  const ss_drive *d = cmd_drive_desc(s);
  dfit_data x;
  int rc = read_data(s, &a, argv, &x);
  ss_sys_fit_result r = {0};
  if (rc == CMD_OK) {
    ss_sys_fit_spec sp = {.d = d, .friction = (int)s->p.friction, .eps = s->p.eps, .ctl = &s->p,
                          .p = &s->p, .np = a.np, .n = x.n, .t = x.tv, .nser = a.nser,
                          .y = x.yv, .sens_fd = a.sens_fd, .stop = s->stop};
    for (int k = 0; k < a.np; k++) sp.par[k] = a.par[k];
    for (int j = 0; j < a.nser; j++) sp.q[j] = a.q[j];
    ss_error e = {0, ""};
    double t0 = cmd_now_s();
    int fr = ss_sys_fit_history(&sp, NULL, &r, &e);
    double wall = cmd_now_s() - t0;
    if (fr == SS_EINTR) {
      cmd_fail(s, -1, "%s", e.msg);
      rc = CMD_INTR;
    } else if (fr) {
      rc = cmd_fail(s, -1, "%s", e.msg);
    } else {
      print_fit(s, d, &a, &x, &r, wall);
      if (a.apply) {
        for (int k = 0; k < a.np && rc == CMD_OK; k++) {
          char v[40];
          snprintf(v, sizeof v, "%.17g", r.value[k]);
          char *w[] = {"set", (char *)a.par[k], v};
          int handled = 0;
          rc = cmd_drive_set(s, 3, w, &handled);
        }
        if (rc == CMD_OK && !s->quiet) fprintf(s->out, "the fitted values are set (apply)\n");
      }
    }
  }
  ss_sys_fit_result_free(&r);
  free(x.tv), free(x.yv);
  ss_csv_free(&x.t);
  return rc;
}
