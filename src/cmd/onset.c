/* branch onset PARAM1 PARAM2 FROM2 TO2 N2: the onset of stick-slip in PARAM1
 * (the Hopf point, the lowest stable cycle, the fold of cycles, the
 * hysteresis band) as a curve over PARAM2 (ss_onset_curve), printed as a
 * table, written to FILE.csv or FILE.json, kept for plot onset and plot map
 * and remembered for save. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cmd.h"
#include "results.h"

static const char *bound_name(int k) {
  switch (k) {
  case 0: return "Hopf point";
  case SS_CP_FOLD: return "fold";
  case SS_CP_STAB_REAL: return "branch point";
  case SS_CP_PD: return "period doubling";
  case SS_CP_NS: return "Neimark-Sacker";
  default: return "branch end";
  }
}

static const char *crit_name(int c) {
  return c == 1 ? "subcritical" : c == 0 ? "supercritical" : "unknown";
}

typedef struct onset_ctx {
  const ss_onset *O;
  const ss_bif2 *H;
  int hopf_curve; /* index into H->curves of the drawn Hopf curve, -1 none */
  double tangent_M0;
} onset_ctx;

static int write_onset(FILE *f, void *vctx, int fmt) {
  const onset_ctx *x = vctx;
  const ss_onset *O = x->O;
  const char *n1 = O->p1->name, *u1 = O->p1->unit, *n2 = O->p2->name, *u2 = O->p2->unit;
  if (fmt == OUT_CSV) {
    fprintf(f, "%s [%s],hopf [%s],hopf_freq [Hz],hopf_kind,stable_from [%s],stable_bound,"
               "sticking_from [%s],fold [%s],band [%s],stable_period [s],fold_period [s],"
               "cycles,reached,status\n",
            n2, u2, u1, u1, u1, u1, u1);
    for (int i = 0; i < O->n; i++) {
      const ss_onset_point *r = &O->pt[i];
      cmd_csv_num(f, r->x2), fputc(',', f);
      cmd_csv_num(f, r->hopf), fputc(',', f);
      cmd_csv_num(f, r->hopf_freq), fputc(',', f);
      fprintf(f, "%s,", crit_name(r->subcritical));
      cmd_csv_num(f, r->stable_min), fputc(',', f);
      cmd_csv_str(f, isnan(r->stable_min) ? "" : bound_name(r->stable_kind)), fputc(',', f);
      const double v[] = {r->stick_min, r->fold, r->band, r->stable_period, r->fold_period};
      for (size_t k = 0; k < sizeof v / sizeof v[0]; k++) cmd_csv_num(f, v[k]), fputc(',', f);
      fprintf(f, "%zu,%d,", r->npoints, r->reached);
      cmd_csv_str(f, r->status == SS_OK ? "ok" : r->msg);
      fputc('\n', f);
    }
    (void)n1;
    return ferror(f) ? -1 : 0;
  }
  fprintf(f, "{\n  \"p1\": \"%s\", \"unit1\": \"%s\", \"p2\": \"%s\", \"unit2\": \"%s\",\n",
          n1, u1, n2, u2);
  fputs("  \"tangent_construction_M0\": ", f);
  cmd_json_num(f, x->tangent_M0);
  fputs(",\n  \"rows\": [", f);
  for (int i = 0; i < O->n; i++) {
    const ss_onset_point *r = &O->pt[i];
    fprintf(f, "%s\n    {\"x2\": ", i ? "," : "");
    cmd_json_num(f, r->x2);
    fputs(", \"hopf\": ", f);
    cmd_json_num(f, r->hopf);
    fputs(", \"hopf_freq\": ", f);
    cmd_json_num(f, r->hopf_freq);
    fprintf(f, ", \"hopf_kind\": \"%s\", \"stable_from\": ", crit_name(r->subcritical));
    cmd_json_num(f, r->stable_min);
    fputs(", \"stable_bound\": ", f);
    cmd_json_str(f, isnan(r->stable_min) ? "" : bound_name(r->stable_kind));
    fputs(", \"sticking_from\": ", f);
    cmd_json_num(f, r->stick_min);
    fputs(", \"fold\": ", f);
    cmd_json_num(f, r->fold);
    fputs(", \"band\": ", f);
    cmd_json_num(f, r->band);
    fputs(", \"stable_period\": ", f);
    cmd_json_num(f, r->stable_period);
    fputs(", \"fold_period\": ", f);
    cmd_json_num(f, r->fold_period);
    fprintf(f, ", \"cycles\": %zu, \"reached\": %s, \"status\": ", r->npoints,
            r->reached ? "true" : "false");
    cmd_json_str(f, r->status == SS_OK ? "ok" : r->msg);
    fputs(", \"end\": ", f);
    cmd_json_str(f, r->end);
    fputc('}', f);
  }
  fputs("\n  ],\n  \"hopf_curve\": [", f);
  if (x->hopf_curve >= 0) {
    const ss_curve2 *c = &x->H->curves[x->hopf_curve];
    for (size_t j = 0; j < c->n; j++) {
      fputs(j ? ", [" : "[", f);
      cmd_json_num(f, c->pt[j].x1), fputs(", ", f);
      cmd_json_num(f, c->pt[j].x2), fputs(", ", f);
      cmd_json_num(f, c->pt[j].freq), fputc(']', f);
    }
  }
  fputs("],\n  \"hopf_curve_columns\": [\"x1\", \"x2\", \"freq\"]\n}\n", f);
  return ferror(f) ? -1 : 0;
}

static int write_onset_csv(FILE *f, void *c) { return write_onset(f, c, OUT_CSV); }
static int write_onset_json(FILE *f, void *c) { return write_onset(f, c, OUT_JSON); }

/* The continued Hopf curve closest to the rows' Hopf points, -1 none. */
int cmd_onset_hopf_curve(const ss_onset *O, const ss_bif2 *H) {
  int best = -1;
  double bd = INFINITY;
  for (int k = 0; k < H->ncurves; k++) {
    const ss_curve2 *c = &H->curves[k];
    if (c->kind != SS_SP_HOPF || c->n < 2) continue;
    double d = 0;
    int m = 0;
    for (int i = 0; i < O->n; i++) {
      if (isnan(O->pt[i].hopf)) continue;
      double near = INFINITY;
      for (size_t j = 0; j < c->n; j++)
        near = fmin(near, fabs(c->pt[j].x1 - O->pt[i].hopf) +
                              fabs(c->pt[j].x2 - O->pt[i].x2) * 1e-9);
      d += near, m++;
    }
    if (m && d / m < bd) bd = d / m, best = k;
  }
  return best;
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static char *fmtv(double x, const char *f, char *buf, size_t size) {
  if (isnan(x)) snprintf(buf, size, "-");
  else snprintf(buf, size, f, x);
  return buf;
}

int cmd_branch_onset(ss_session *s, int argc, char **argv, int first) {
  const char *usage = "branch onset PARAM1 PARAM2 FROM2 TO2 N2 [in FROM1 TO1] [to FILE]";
  if (argc < first + 5)
    return cmd_fail(s, argc - 1, "missing %s; usage: %s (e.g. branch onset M0 Km -30000 -2000 8)",
                    argc < first + 1   ? "PARAM1"
                    : argc < first + 2 ? "PARAM2"
                    : argc < first + 3 ? "FROM2"
                    : argc < first + 4 ? "TO2"
                                       : "N2",
                    usage);
  const ss_param_info *p1, *p2;
  if (cmd_arg_param(s, argv, first, &p1) || cmd_arg_param(s, argv, first + 1, &p2))
    return CMD_ERR;
  for (int k = 0; k < 2; k++) {
    const ss_param_info *pi = k ? p2 : p1;
    if ((pi->flags & (SS_PF_INT | SS_PF_ENUM)) || strcmp(pi->group, "solver") == 0 ||
        strcmp(pi->group, "initial") == 0)
      return cmd_fail(s, first + k, "%s cannot be continued: expected a vehicle, motor or "
                      "friction parameter with real values", pi->name);
  }
  if (p1 == p2) return cmd_fail(s, first + 1, "%s twice: PARAM2 must differ from PARAM1", p2->name);
  double from2, to2, n2d;
  if (cmd_arg_double(s, argv, first + 2, "FROM2", &from2) ||
      cmd_arg_double(s, argv, first + 3, "TO2", &to2) ||
      cmd_arg_double(s, argv, first + 4, "N2", &n2d))
    return CMD_ERR;
  if (!(from2 < to2))
    return cmd_fail(s, first + 3, "%s from %s to %s: expected FROM2 < TO2", p2->name,
                    argv[first + 2], argv[first + 3]);
  if (n2d != floor(n2d) || n2d < 2 || n2d > 200)
    return cmd_fail(s, first + 4, "N2 = %s: expected a whole number from 2 to 200",
                    argv[first + 4]);
  ss_onset_opts oo;
  ss_onset_opts_default(&oo);
  oo.stop = s->stop;
  out_file of = {0};
  for (int i = first + 5; i < argc; i++) {
    if (strcmp(argv[i], "to") == 0) {
      int n = cmd_take_to(s, argc, argv, i, &of);
      if (n < 0) return CMD_ERR;
      i += n - 1;
    } else if (strcmp(argv[i], "in") == 0) {
      if (i + 2 >= argc) return cmd_fail(s, i, "missing FROM1 TO1 after 'in'; usage: %s", usage);
      if (cmd_arg_double(s, argv, i + 1, "FROM1", &oo.from1) ||
          cmd_arg_double(s, argv, i + 2, "TO1", &oo.to1))
        return CMD_ERR;
      if (!(oo.from1 < oo.to1))
        return cmd_fail(s, i + 2, "in %s %s: expected FROM1 < TO1", argv[i + 1], argv[i + 2]);
      i += 2;
    } else {
      return cmd_fail(s, i, "unexpected '%s'; usage: %s", argv[i], usage);
    }
  }
  ss_params tp = s->p;
  ss_error e = {0, ""};
  if (ss_param_set(&tp, p2, from2, &e) || ss_param_set(&tp, p2, to2, &e))
    return cmd_fail(s, first + 2, "%s", e.msg);
  if (!isnan(oo.from1) && (ss_param_set(&tp, p1, oo.from1, &e) || ss_param_set(&tp, p1, oo.to1, &e)))
    return cmd_fail(s, -1, "%s", e.msg);
  double t0 = now_s();
  ss_onset O;
  int rc = ss_onset_curve(&s->p, p1, p2, from2, to2, (int)n2d, &oo, &O, &e);
  if (rc && rc != SS_EINTR) {
    ss_onset_free(&O);
    return cmd_fail(s, -1, "%s", e.msg);
  }
  /* the Hopf curve continued in (p1, p2) over the same range */
  double x1 = ss_param_get(&s->p, p1);
  double from1 = isnan(oo.from1) ? (x1 > 0 ? 0.5 * x1 : 2 * x1) : oo.from1;
  double to1 = isnan(oo.to1) ? (x1 > 0 ? 2 * x1 : 0.5 * x1) : oo.to1;
  from1 = fmax(from1, p1->min), to1 = fmin(to1, p1->max);
  ss_bif2 H;
  memset(&H, 0, sizeof H);
  ss_branch_opts bo;
  ss_branch_opts_default(&bo);
  bo.stop = s->stop;
  if (rc == SS_OK && ss_branch_bif2(&s->p, p1, from1, to1, p2, from2, to2, 2, &bo, &H, &e) != SS_OK)
    memset(&H, 0, sizeof H);
  int hc = cmd_onset_hopf_curve(&O, &H);
  ss_characteristic ch;
  double tM0 = ss_characteristic_compute(&s->p, SS_CHAR_EXACT, NULL, &ch, &e) == SS_OK ? ch.M0 : NAN;
  double wall = now_s() - t0;

  char a[40], b[40];
  fprintf(s->out, "Onset of stick-slip in %s over %s from %s to %s%s%s, %d rows (each row: the Hopf\n"
                  "point of the steady state, the branch of cycles born there continued until it is\n"
                  "back %.0f%% above it):\n",
          p1->name, p2->name, cmd_fmt(from2, a, sizeof a), cmd_fmt(to2, b, sizeof b),
          *p2->unit ? " " : "", p2->unit, O.n, 100 * oo.margin);
  const char *head[] = {p2->name, "Hopf", "f", "Hopf is", "stable cycle from", "bounded by",
                        "sticking from", "fold", "band", "cycles"};
  const char *unit[] = {p2->unit, p1->unit, "Hz", "", p1->unit, "", p1->unit, p1->unit, p1->unit, ""};
  cmd_table t;
  cmd_table_init(&t, 10, head, unit, "rrrlrlrrrr");
  int nfail = 0;
  for (int i = 0; i < O.n; i++) {
    const ss_onset_point *r = &O.pt[i];
    char c[10][48];
    snprintf(c[0], 48, "%.6g", r->x2);
    const char *bn = isnan(r->stable_min) ? "-" : bound_name(r->stable_kind);
    snprintf(c[9], 48, "%zu", r->npoints);
    const char *row[] = {c[0], fmtv(r->hopf, "%.2f", c[1], 48), fmtv(r->hopf_freq, "%.2f", c[2], 48),
                         r->status == SS_OK ? crit_name(r->subcritical) : "-",
                         fmtv(r->stable_min, "%.2f", c[4], 48), bn,
                         fmtv(r->stick_min, "%.2f", c[6], 48), fmtv(r->fold, "%.2f", c[7], 48),
                         fmtv(r->band, "%.1f", c[8], 48), c[9]};
    cmd_table_row(&t, row);
    nfail += r->status != SS_OK || !r->reached;
  }
  cmd_table_show(s, &t, 2);
  cmd_table_free(&t);
  fprintf(s->out, "  (Hopf: the steady state loses stability; stable cycle from: the lowest %s of a\n"
                  "  stable cycle on that branch, and what bounds it; sticking from: the lowest\n"
                  "  stable cycle with a stick phase; fold: the lowest fold of cycles, where the\n"
                  "  unstable cycles end; band = Hopf - stable cycle from: stable rolling and a\n"
                  "  stable cycle coexist there)\n",
          p1->name);
  for (int i = 0; i < O.n; i++) {
    const ss_onset_point *r = &O.pt[i];
    if (r->status != SS_OK)
      fprintf(s->out, "  %s = %.6g: %s\n", p2->name, r->x2, r->msg);
    else if (!r->reached)
      fprintf(s->out, "  %s = %.6g: the branch ended early (%s): its values are bounds\n",
              p2->name, r->x2, r->end);
  }
  if (!isnan(tM0))
    fprintf(s->out, "The tangent construction's limit M0 = 2 m_R/u = %.1f Nm does not depend on Km.\n", tM0);
  if (hc >= 0)
    fprintf(s->out, "The Hopf curve continued in (%s, %s): %zu points.\n", p1->name, p2->name,
            H.curves[hc].n);
  if (!s->quiet) fprintf(s->out, "(%.1f s; %ld integrator steps)\n", wall, O.st.steps);
  (void)nfail;
  int out_rc = rc == SS_EINTR ? CMD_INTR : CMD_OK;
  if (of.path) {
    onset_ctx x = {&O, &H, hc, tM0};
    if (cmd_write_atomic(s, of.argi, of.path, of.fmt == OUT_JSON ? write_onset_json : write_onset_csv, &x))
      out_rc = CMD_ERR;
    else if (!s->quiet) fprintf(s->out, "wrote %s\n", of.path);
  }
  if (rc == SS_OK) cmd_remember(s, "branch-onset", argc, argv);
  cmd_results *res = cmd_results_get(s);
  if (res) {
    if (res->have_onset) ss_onset_free(&res->onset), ss_bif2_free(&res->onset_hopf);
    res->onset = O;
    res->onset_hopf = H;
    res->onset_p = s->p;
    res->onset_tangent_M0 = tM0;
    res->have_onset = 1;
  } else {
    ss_onset_free(&O);
    ss_bif2_free(&H);
  }
  if (rc == SS_EINTR) cmd_fail(s, -1, "%s", e.msg);
  return out_rc;
}
