/* branch onset PARAM1 PARAM2 FROM2 TO2 N2: the onset of stick-slip in PARAM1
 * (the Hopf point, the lowest stable cycle, the fold of cycles, the
 * hysteresis band) as a curve over PARAM2 (ss_onset_curve), printed as a
 * table, written to FILE.csv or FILE.json, kept for plot onset and plot map
 * and remembered for save. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_args.h"
#include "cmd.h"
#include "cmd_emit.h"
#include "cmd_results.h"

FMT_WRITERS(write_onset, ss_fmt_write_onset, ss_fmt_onset)

static char *fmtv(double x, const char *f, char *buf, size_t size) {
  if (isnan(x)) snprintf(buf, size, "-");
  else snprintf(buf, size, f, x);
  return buf;
}

/* The arguments of branch onset, checked, and the options (in, to). */
typedef struct onset_args {
  const ss_param_info *p1, *p2;
  double from2, to2;
  int n2;
  int curves;         /* `curves`: the rows from the continued curves (ss_onset_chart_compute) */
  ss_onset_halt *halt; /* `stop R1,R2,...`: each row stopped where it stopped (owned) */
  ss_onset_chart_halt chalt; /* with curves, `stop C1,C2,R1,...`: where the curves stopped */
  ss_onset_opts oo;
  out_file of;
  const char *name;   /* as NAME */
} onset_args;

/* A curve of the chart where it stopped: "all" (it ran to its end), "none" (stopped before
 * the curves), "F/B" (the points its first and second walk had, "-" for a walk that ran to its
 * end).  0, or -1 when the word is none of these. */
static int chart_curve_parse(const char *t, ss_onset_chart_halt *h, int j) {
  if (strcmp(t, "all") == 0) return h->walked[j][0] = h->walked[j][1] = -1, 0;
  if (strcmp(t, "none") == 0) return h->stage = SS_OCH_NONE, 0;
  for (int w = 0; w < 2; w++) {
    char *e = (char *)t;
    if (*t == '-') e++, h->walked[j][w] = -1;
    else if (*t >= '0' && *t <= '9') {
      unsigned long v = strtoul(t, &e, 10);
      if (v > 10000) return -1;
      h->walked[j][w] = (int)v;
      if (h->stage != SS_OCH_NONE) h->stage = SS_OCH_CURVES;
    } else return -1;
    if (w == 0 && *e != '/') return -1;
    if (w == 1 && *e) return -1;
    t = e + 1;
  }
  return 0;
}

static void chart_curve_format(const ss_onset_chart_halt *h, int j, char *buf, size_t size) {
  if (h->stage == SS_OCH_NONE) snprintf(buf, size, "none");
  else if (h->walked[j][0] < 0 && h->walked[j][1] < 0) snprintf(buf, size, "all");
  else {
    char a[16] = "-", b[16] = "-";
    if (h->walked[j][0] >= 0) snprintf(a, sizeof a, "%d", h->walked[j][0]);
    if (h->walked[j][1] >= 0) snprintf(b, sizeof b, "%d", h->walked[j][1]);
    snprintf(buf, size, "%s/%s", a, b);
  }
}

/* stop R1,R2,...: one word a row (ss_onset_halt_format), as save writes them
 * for an interrupted onset; with curves first the fold curve's and the
 * Neimark-Sacker curve's (chart_curve_format). */
static int parse_halts(cmd_session *s, int i, const char *text, onset_args *A) {
  A->halt = calloc((size_t)A->n2, sizeof *A->halt);
  if (!A->halt) return cmd_fail(s, -1, "out of memory");
  char buf[CMD_LINE_MAX];
  snprintf(buf, sizeof buf, "%s", text);
  int nc = A->curves ? 2 : 0, nw = nc + A->n2;
  int n = 0, nnone = 0, bad = strchr(",", text[0]) || text[strlen(text) - 1] == ',' ||
                              strstr(text, ",,");
  char *save = NULL;
  memset(&A->chalt, 0, sizeof A->chalt);
  for (char *t = strtok_r(buf, ",", &save); t && !bad; t = strtok_r(NULL, ",", &save), n++) {
    if (n < nc) nnone += strcmp(t, "none") == 0;
    bad = n >= nw || (n < nc ? chart_curve_parse(t, &A->chalt, n)
                             : ss_onset_halt_parse(t, &A->halt[n - nc]));
  }
  bad |= nnone == 1; /* stopped before the curves: both none */
  for (int r = 0; nc && !bad && r < A->n2 && r < n - nc; r++) /* a chart's row has no branch */
    bad = A->halt[r].stage == SS_OH_BRANCH || A->halt[r].stage == SS_OH_MORE ||
          (A->halt[r].stage == SS_OH_PROBES && (A->halt[r].cycles || A->halt[r].more));
  if (bad || n != nw) {
    if (nc)
      return cmd_fail(s, i, "stop '%s': expected %d words, the fold curve's and the "
                      "Neimark-Sacker curve's (all, none or F/B) and one a row (all, none or 0pK): "
                      "where each stopped, as save writes them", text, nw);
    return cmd_fail(s, i, "stop '%s': expected %d words, one a row (all, none, N, N+M, NpK or "
                    "N+MpK: where each row stopped, as save writes them)", text, A->n2);
  }
  return CMD_OK;
}

static int parse_onset(cmd_session *s, int argc, char **argv, int first, onset_args *A) {
  char usage[160];
  cmd_sub_usage(s, "onset", usage, sizeof usage);
  static const char *const words[] = {"PARAM1", "PARAM2", "FROM2", "TO2", "N2"};
  if (argc < first + 5)
    return cmd_missing_word(s, argc, first, words, 5, usage,
                            " (e.g. branch onset M0 Km -30000 -2000 8)");
  if (cmd_arg_param(s, argv, first, &A->p1) || cmd_arg_param(s, argv, first + 1, &A->p2))
    return CMD_ERR;
  for (int k = 0; k < 2; k++) {
    const ss_param_info *pi = k ? A->p2 : A->p1;
    if ((pi->flags & (SS_PF_INT | SS_PF_ENUM)) || strcmp(pi->group, "solver") == 0 ||
        strcmp(pi->group, "initial") == 0)
      return cmd_fail(s, first + k, "%s cannot be continued: expected a vehicle, motor or "
                      "friction parameter with real values", pi->name);
  }
  if (A->p1 == A->p2)
    return cmd_fail(s, first + 1, "%s twice: PARAM2 must differ from PARAM1", A->p2->name);
  double n2d;
  long n2;
  if (cmd_arg_double(s, argv, first + 2, "FROM2", &A->from2) ||
      cmd_arg_double(s, argv, first + 3, "TO2", &A->to2) ||
      cmd_arg_double(s, argv, first + 4, "N2", &n2d))
    return CMD_ERR;
  if (!(A->from2 < A->to2))
    return cmd_fail(s, first + 3, "%s from %s to %s: expected FROM2 < TO2", A->p2->name,
                    argv[first + 2], argv[first + 3]);
  if (cmd_arg_whole(s, argv, first + 4, "N2", 2, 200, &n2)) return CMD_ERR;
  A->n2 = (int)n2;
  ss_onset_opts_default(&A->oo);
  A->oo.stop = s->stop;
  /* `curves` and `stop R1,...` anywhere among the options; the others as before */
  char *rest[64];
  int nr = 0, stop_at = -1;
  for (int i = first + 5; i < argc && nr < 64; i++) {
    if (strcmp(argv[i], "curves") == 0) A->curves = 1;
    else if (strcmp(argv[i], "stop") == 0) {
      if (i + 1 >= argc)
        return cmd_fail(s, i, "missing R1,R2,... after 'stop'; usage: %s", usage);
      stop_at = ++i; /* read once curves is known */
    } else if (strcmp(argv[i], "as") == 0) {
      if (A->name) return cmd_fail(s, i, "the result is already named '%s'", A->name);
      if (cmd_take_as(s, argc, argv, i, &cmd_kind_branch_onset, &A->name) < 0) return CMD_ERR;
      i++;
    } else rest[nr++] = argv[i];
  }
  if (stop_at >= 0 && parse_halts(s, stop_at, argv[stop_at], A)) return CMD_ERR;
  if (cmd_opt_in_to(s, nr, rest, 0, usage, &A->oo.from1, &A->oo.to1, &A->of)) return CMD_ERR;
  ss_params tp = s->p;
  ss_error e = {0, ""};
  if (ss_param_set(&tp, A->p2, A->from2, &e) || ss_param_set(&tp, A->p2, A->to2, &e))
    return cmd_fail(s, first + 2, "%s", e.msg);
  if (!isnan(A->oo.from1) &&
      (ss_param_set(&tp, A->p1, A->oo.from1, &e) || ss_param_set(&tp, A->p1, A->oo.to1, &e)))
    return cmd_fail(s, -1, "%s", e.msg);
  return CMD_OK;
}

/* The Hopf curve continued in (p1, p2) over the rows' range (H zeroed when
 * it fails); on the chart (`curves`) with at least SS_ONSET_CHART_HOPF_POINTS points. */
static void hopf_curve(cmd_session *s, const onset_args *A, ss_bif2 *H) {
  double x1 = ss_param_get(&s->p, A->p1);
  double from1 = isnan(A->oo.from1) ? (x1 > 0 ? 0.5 * x1 : 2 * x1) : A->oo.from1;
  double to1 = isnan(A->oo.to1) ? (x1 > 0 ? 2 * x1 : 0.5 * x1) : A->oo.to1;
  from1 = fmax(from1, A->p1->min), to1 = fmin(to1, A->p1->max);
  memset(H, 0, sizeof *H);
  ss_branch_opts bo;
  ss_branch_opts_default(&bo);
  bo.stop = s->stop;
  if (A->curves) bo.min_points2 = SS_ONSET_CHART_HOPF_POINTS;
  ss_error e = {0, ""};
  if (ss_branch_bif2(&s->p, A->p1, from1, to1, A->p2, A->from2, A->to2, 2, &bo, H, &e) != SS_OK)
    memset(H, 0, sizeof *H);
}

static int onset_run(cmd_session *s, int argc, char **argv, onset_args *A);

/* The table of the rows. */
static void print_rows(cmd_session *s, const onset_args *A, const ss_onset *O) {
  const ss_param_info *p1 = A->p1, *p2 = A->p2;
  char a[40], b[40];
  fprintf(s->out, "Onset of stick-slip in %s over %s from %s to %s%s%s, %d rows (each row: the Hopf\n"
                  "point of the steady state, the branch of cycles born there continued until it is\n"
                  "back %.0f%% above it):\n",
          p1->name, p2->name, cmd_fmt(A->from2, a, sizeof a), cmd_fmt(A->to2, b, sizeof b),
          *p2->unit ? " " : "", p2->unit, O->n, 100 * A->oo.margin);
  const char *head[] = {p2->name, "Hopf", "f", "Hopf is", "stable stick-slip from", "bounded by",
                        "stable without stick", "fold", "band", "stick-slip begins", "cycles"};
  const char *unit[] = {p2->unit, p1->unit, "Hz", "", p1->unit, "", p1->unit, p1->unit, p1->unit, "", ""};
  cmd_table t;
  cmd_table_init(&t, 11, head, unit, "rrrlrlrrrlr");
  for (int i = 0; i < O->n; i++) {
    const ss_onset_point *r = &O->pt[i];
    char c[11][48];
    snprintf(c[0], 48, "%.6g", r->x2);
    const char *bn = isnan(r->stick_min) ? "-" : ss_fmt_onset_bound_name(r->stick_kind);
    if (isnan(r->slide_lo)) snprintf(c[6], 48, "-");
    else snprintf(c[6], 48, "%.2f..%.2f", r->slide_lo, r->slide_hi);
    snprintf(c[10], 48, "%zu", r->npoints);
    const char *row[] = {c[0], fmtv(r->hopf, "%.2f", c[1], 48), fmtv(r->hopf_freq, "%.2f", c[2], 48),
                         r->status == SS_OK || r->subcritical >= 0
                             ? ss_fmt_hopf_kind_name(r->subcritical)
                             : "-",
                         fmtv(r->stick_min, "%.2f", c[4], 48), bn, c[6],
                         fmtv(r->fold, "%.2f", c[7], 48), fmtv(r->band, "%.1f", c[8], 48),
                         r->status == SS_OK ? ss_onset_kind_name(r->onset) : "-", c[10]};
    cmd_table_row(&t, row);
  }
  cmd_table_show(s, &t, 2);
  cmd_table_free(&t);
}

/* What the columns mean, each row in words (ss_onset_describe), the rows that
 * ended early, the tangent construction's M0 and the Hopf curve. */
static void print_notes(cmd_session *s, const onset_args *A, const ss_onset *O, const ss_bif2 *H,
                        int hc, double tM0) {
  const ss_param_info *p1 = A->p1, *p2 = A->p2;
  fprintf(s->out, "  (Hopf: the steady state loses stability; stable stick-slip from: the lowest %s\n"
                  "  of a stable cycle with a stick phase on that branch, and what bounds it; stable\n"
                  "  without stick: where a cycle without stick, an oscillation of the sliding\n"
                  "  drive, is stable; fold: the lowest fold of cycles, where the unstable cycles\n"
                  "  end; band = Hopf - stable stick-slip from: stable rolling and stable\n"
                  "  stick-slip coexist there; stick-slip begins: as a stable cycle, or what\n"
                  "  transients just above the last stable state show)\n",
          p1->name);
  for (int i = 0; i < O->n; i++) {
    const ss_onset_point *r = &O->pt[i];
    char lead[64], text[1400];
    int n = snprintf(lead, sizeof lead, "  %s = %.6g:", p2->name, r->x2);
    ss_onset_describe(r, p1, text, sizeof text);
    fputs(lead, s->out);
    cmd_print_wrapped(s->out, text, n, 4, 80);
    if (r->status == SS_OK && !r->reached)
      fprintf(s->out, "    (the branch ended early: %s; its values are bounds)\n", r->end);
  }
  if (!isnan(tM0))
    fprintf(s->out, "The tangent construction's limit M0 = 2 m_R/u = %.1f Nm does not depend on Km.\n", tM0);
  if (hc >= 0)
    fprintf(s->out, "The Hopf curve continued in (%s, %s): %zu points.\n", p1->name, p2->name,
            H->curves[hc].n);
}

/* The curves the rows were solved on (branch onset ... curves). */
static void print_chart(cmd_session *s, const onset_args *A, const ss_onset_chart *C) {
  const ss_param_info *p1 = A->p1, *p2 = A->p2;
  fprintf(s->out, "The rows are points of curves continued in (%s, %s) from the branch of cycles at "
                  "%s = %g:\n", p1->name, p2->name, p2->name, C->start2);
  for (int k = 0; k < 2; k++) {
    const ss_c2c_curve *c = k ? &C->ns : &C->lpc;
    if (!(k ? C->have_ns : C->have_lpc)) {
      fprintf(s->out, "  %s: none (%s)\n", k ? "Neimark-Sacker curve" : "fold curve",
              k ? C->why_ns : C->why_lpc);
      continue;
    }
    fprintf(s->out, "  %s: %zu points, %s %.2f .. %.2f (ends: %s / %s)\n",
            k ? "Neimark-Sacker curve" : "fold curve", c->n, p2->name, c->pt[0].x2,
            c->pt[c->n - 1].x2, ss_c2c_end_name(c->end[0]), ss_c2c_end_name(c->end[1]));
    for (int i = 0; i < c->nspecial; i++)
      if (c->special[i].kind != SS_C2S_EVENTS) {
        fputs("    ", s->out);
        cmd_print_wrapped(s->out, c->special[i].what, 4, 6, 80);
      }
  }
  if (!isnan(C->r1_x2))
    fprintf(s->out, "  Beyond %s = %.2f (where the Neimark-Sacker curve ends on the fold curve) the\n"
                    "  stable stick-slip cycles begin at the fold.\n", p2->name, C->r1_x2);
  if (!s->quiet)
    fprintf(s->out, "  (curves %.1f s, rows %.1f s)\n", C->wall_curves, C->wall_rows);
}

/* 1 when a row stopped before its end (Ctrl-C, or stop R1,... of a replay). */
static int onset_partial(const ss_onset *O, const ss_onset_chart *C) {
  if (C && C->halt.stage != SS_OCH_ALL) return 1;
  for (int i = 0; i < O->n; i++)
    if (O->pt[i].halt.stage != SS_OH_ALL) return 1;
  return 0;
}

int cmd_branch_onset(cmd_session *s, int argc, char **argv, int first) {
  onset_args A = {0};
  int prc = parse_onset(s, argc, argv, first, &A);
  A.oo.halt = A.halt;
  if (A.halt && A.curves) A.oo.chart_halt = &A.chalt;
  if (prc) {
    free(A.halt);
    return CMD_ERR;
  }
  int rc = onset_run(s, argc, argv, &A);
  free(A.halt);
  return rc;
}

static int onset_run(cmd_session *s, int argc, char **argv, onset_args *Ap) {
  onset_args A = *Ap;
  double t0 = cmd_now_s();
  ss_onset O;
  ss_error e = {0, ""};
  cmd_progress pc;
  cmd_progress_start(&pc, s, "branch onset", "rows", 0);
  if (cmd_progress_on(s)) A.oo.progress = cmd_progress_show, A.oo.user = &pc;
  ss_onset_chart *chart = NULL;
  int rc;
  if (A.curves) {
    chart = calloc(1, sizeof *chart);
    if (!chart) return cmd_fail(s, -1, "out of memory");
    ss_c2c_opts co;
    ss_c2c_opts_default(&co);
    co.threads = A.oo.threads ? A.oo.threads : 2;
    /* the fold curve's points first (the Neimark-Sacker curve beside it), then the rows */
    cmd_progress pcc;
    cmd_progress_start(&pcc, s, "onset curves", NULL, 0);
    if (cmd_progress_on(s))
      co.progress = cmd_progress_show, co.user = &pcc;
    rc = ss_onset_chart_compute(&s->p, A.p1, A.p2, A.from2, A.to2, A.n2, &A.oo, &co, chart, &e);
    cmd_progress_end(&pcc);
    O = chart->rows;
    memset(&chart->rows, 0, sizeof chart->rows);
    if (rc && rc != SS_EINTR) {
      ss_onset_chart_free(chart);
      free(chart);
      chart = NULL;
    }
  } else {
    rc = ss_onset_curve(&s->p, A.p1, A.p2, A.from2, A.to2, A.n2, &A.oo, &O, &e);
  }
  cmd_progress_end(&pc);
  A.oo.progress = NULL, A.oo.user = NULL;
  if (rc && rc != SS_EINTR) {
    ss_onset_free(&O);
    return cmd_fail(s, -1, "%s", e.msg);
  }
  /* stopped, or the replay of a stopped onset: as far as the rows came, and
   * no Hopf curve (it is continued after the rows) */
  int partial = rc == SS_EINTR || onset_partial(&O, chart);
  ss_bif2 H;
  memset(&H, 0, sizeof H);
  if (!partial) hopf_curve(s, &A, &H);
  int hc = ss_onset_hopf_curve(&O, &H);
  ss_characteristic ch;
  ss_error ec = {0, ""};
  double tM0 = ss_characteristic_compute(&s->p, SS_CHAR_EXACT, NULL, &ch, &ec) == SS_OK ? ch.M0 : NAN;
  double wall = cmd_now_s() - t0;
  print_rows(s, &A, &O);
  print_notes(s, &A, &O, &H, hc, tM0);
  if (chart) print_chart(s, &A, chart);
  if (partial && rc == SS_OK)
    fprintf(s->out, "(each row as far as the interrupted onset computed it: stop ...)\n");
  if (!s->quiet) fprintf(s->out, "(%.1f s; %ld integrator steps)\n", wall, O.st.steps);
  int out_rc = rc == SS_EINTR ? CMD_INTR : CMD_OK;
  ss_fmt_onset x = {&O, &H, hc, tM0};
  if (cmd_write_out(s, &A.of, write_onset_csv, write_onset_json, &x)) out_rc = CMD_ERR;
  cmd_res_branch_onset v = {s->p, O, H, tM0, chart};
  const cmd_result *kept = A.name ? cmd_result_keep_named(s, &cmd_kind_branch_onset, A.name, &v)
                                  : cmd_result_keep(s, &cmd_kind_branch_onset, NULL, &v);
  if (!kept) return cmd_fail(s, -1, "out of memory");
  if (!partial) cmd_result_remember(s, kept, argc, argv, NULL);
  else cmd_result_remember_stopped(s, kept, argc, argv, NULL);
  if (rc == SS_EINTR) cmd_fail(s, -1, "%s", e.msg);
  return out_rc;
}

/* ---- The result it keeps (cmd_results.h) -------------------------------------- */

static void onset_free(void *value) {
  cmd_res_branch_onset *v = value;
  ss_onset_free(&v->o);
  ss_bif2_free(&v->hopf);
  if (v->chart) ss_onset_chart_free(v->chart);
  free(v->chart);
}

static void onset_report(const cmd_result *r, cmd_report_parts *rp) {
  const cmd_res_branch_onset *v = r->value;
  rp->in->onset = &v->o, rp->in->onset_p = &v->p, rp->in->onset_chart = v->chart;
}

/* save: an interrupted onset as each row's stop (stop R1,R2,...: every row
 * stops where it stopped, so that the replay computes the same rows) */
static int onset_save(const void *value, char *words, size_t size) {
  const cmd_res_branch_onset *v = value;
  if (!onset_partial(&v->o, v->chart)) return 0;
  size_t n = (size_t)snprintf(words, size, "stop ");
  for (int j = 0; v->chart && j < 2 && n < size; j++) { /* the curves first */
    char t[48];
    chart_curve_format(&v->chart->halt, j, t, sizeof t);
    n += (size_t)snprintf(words + n, size - n, "%s,", t);
  }
  for (int i = 0; i < v->o.n && n < size; i++) {
    char t[64];
    ss_onset_halt_format(&v->o.pt[i].halt, t, sizeof t);
    n += (size_t)snprintf(words + n, size - n, "%s%s", i ? "," : "", t);
  }
  return n < size ? 1 : -1;
}

static const char *const onset_plots[] = {"onset", "map", NULL};
static const ss_params *onset_params(const void *value) {
  return &((const cmd_res_branch_onset *)value)->p;
}

static int onset_write(FILE *f, const cmd_result *r) {
  const cmd_res_branch_onset *v = r->value;
  ss_fmt_onset x = {&v->o, &v->hopf, ss_onset_hopf_curve(&v->o, &v->hopf), v->tangent_M0};
  return ss_fmt_write_onset(f, SS_FMT_CSV, &x);
}

const cmd_result_kind cmd_kind_branch_onset = {
    .name = "branch-onset", .size = sizeof(cmd_res_branch_onset), .max = 1, .free = onset_free,
    .plots = onset_plots, .report = onset_report, .save = onset_save, .params = onset_params,
    .write = onset_write};
