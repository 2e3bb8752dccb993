/* branch lpc|ns|pd PARAM1 PARAM2 FROM2 TO2: a fold of cycles, a Neimark-Sacker point or a period
 * doubling of the last branch of cycles (branch cycle PARAM1 ...) continued in (PARAM1, PARAM2)
 * as a curve (ss_c2c_continue), printed as a table with its codimension-two points, written to
 * FILE.csv or FILE.json, kept for plot map and plot onset and remembered for save. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_args.h"
#include "cmd.h"
#include "cmd_emit.h"
#include "cmd_results.h"

FMT_WRITERS(write_c2c, ss_fmt_write_c2c, ss_c2c_curve)

static const char *sub_of(int kind) {
  return kind == SS_C2C_LPC ? "lpc" : kind == SS_C2C_NS ? "ns" : "pd";
}

static const char *long_name(int kind) {
  return kind == SS_C2C_LPC ? "fold of cycles" : kind == SS_C2C_NS ? "Neimark-Sacker point"
                                                                   : "period doubling";
}

typedef struct c2c_args {
  const ss_param_info *p1, *p2;
  cmd_c2c_opts w;
} c2c_args;

int cmd_c2c_options(cmd_session *s, int argc, char **argv, int i0, const char *usage,
                    cmd_c2c_opts *A) {
  ss_c2c_opts_default(&A->o);
  A->o.stop = s->stop;
  A->from1 = A->to1 = NAN;
  for (int i = i0; i < argc; i++) {
    if (strcmp(argv[i], "from") == 0) {
      if (cmd_need_value(s, argc, argv, i, "the NAME of a kept branch of cycles")) return CMD_ERR;
      A->from = argv[++i];
    } else if (strcmp(argv[i], "at") == 0) {
      if (cmd_need_value(s, argc, argv, i, "the number K of a special point") ||
          cmd_arg_whole(s, argv, i + 1, "at", 1, SS_BRANCH_MAX_SPECIAL, &A->at))
        return CMD_ERR;
      i++;
    } else if (strcmp(argv[i], "point") == 0) {
      if (cmd_need_value(s, argc, argv, i, "the number N of a point of the branch") ||
          cmd_arg_whole(s, argv, i + 1, "point", 1, 100000, &A->point))
        return CMD_ERR;
      i++;
    } else if (strcmp(argv[i], "points") == 0) {
      long n;
      if (cmd_need_value(s, argc, argv, i, "a number of points N") ||
          cmd_arg_whole(s, argv, i + 1, "points", 3, 10000, &n))
        return CMD_ERR;
      A->o.max_points = (int)n;
      i++;
    } else if (strcmp(argv[i], "step") == 0) {
      double d;
      if (cmd_need_value(s, argc, argv, i, "a largest step DS") ||
          cmd_arg_double(s, argv, i + 1, "step", &d))
        return CMD_ERR;
      if (!(d >= 1e-3 && d <= 0.5))
        return cmd_fail(s, i + 1, "step %s: expected 0.001 .. 0.5 (a fraction of TO2 - FROM2)",
                        argv[i + 1]);
      A->o.ds_max = d;
      A->o.ds = fmin(A->o.ds, d);
      i++;
    } else if (strcmp(argv[i], "in") == 0) {
      if (cmd_need_value(s, argc, argv, i, "FROM1 TO1") || i + 2 >= argc)
        return cmd_fail(s, -1, "in: expected FROM1 TO1; usage: %s", usage);
      if (cmd_arg_double(s, argv, i + 1, "FROM1", &A->from1) ||
          cmd_arg_double(s, argv, i + 2, "TO1", &A->to1))
        return CMD_ERR;
      if (!(A->from1 < A->to1))
        return cmd_fail(s, i + 2, "in %s %s: expected FROM1 < TO1", argv[i + 1], argv[i + 2]);
      i += 2;
    } else if (strcmp(argv[i], "stop") == 0) { /* save's words for an interrupted curve */
      if (cmd_need_value(s, argc, argv, i, "F,B: the points each walk had when it stopped"))
        return CMD_ERR;
      /* F and B each a count, or - for a walk that ran to its end */
      const char *t = argv[i + 1];
      long fb[2] = {-1, -1};
      int bad = 0;
      for (int w = 0; w < 2 && !bad; w++) {
        char *e = (char *)t;
        if (*t == '-') e++;
        else if (*t >= '0' && *t <= '9') fb[w] = strtol(t, &e, 10);
        else bad = 1;
        bad = bad || fb[w] > 10000 || *e != (w ? '\0' : ',');
        t = e + 1;
      }
      if (bad)
        return cmd_fail(s, i + 1, "stop '%s': expected F,B, the points of the first and the "
                        "second walk where an interrupted curve stopped, - for one that ran to "
                        "its end (as save writes them)", argv[i + 1]);
      A->o.stop_after[0] = (int)fb[0], A->o.stop_after[1] = (int)fb[1];
      i++;
    } else if (strcmp(argv[i], "as") == 0) {
      if (cmd_take_as(s, argc, argv, i, A->kind ? A->kind : &cmd_kind_branch_c2c, &A->name) < 0)
        return CMD_ERR;
      i++;
    } else if (strcmp(argv[i], "to") == 0) {
      int n = cmd_take_to(s, argc, argv, i, &A->of);
      if (n < 0) return CMD_ERR;
      i += n - 1;
    } else {
      return cmd_fail(s, i, "unexpected '%s'; usage: %s", argv[i], usage);
    }
  }
  if (A->at && A->point)
    return cmd_fail(s, -1, "at and point both given: the start is one special point (at K) or "
                           "one point of the branch (point N)");
  A->o.from2 = A->from2, A->o.to2 = A->to2, A->o.from1 = A->from1, A->o.to1 = A->to1;
  return CMD_OK;
}

static int parse(cmd_session *s, int argc, char **argv, int first, int kind, c2c_args *A) {
  char usage[200];
  cmd_sub_usage(s, sub_of(kind), usage, sizeof usage);
  static const char *const words[] = {"PARAM1", "PARAM2", "FROM2", "TO2"};
  if (argc < first + 4)
    return cmd_missing_word(s, argc, first, words, 4, usage, " (e.g. branch ns M0 Km -14000 -4000)");
  cmd_c2c_opts *W = &A->w;
  if (cmd_arg_param(s, argv, first, &A->p1) || cmd_branch_param_ok(s, first, A->p1)) return CMD_ERR;
  if (cmd_arg_range(s, argv, first + 1, &A->p2, &W->from2, &W->to2) ||
      cmd_branch_param_ok(s, first + 1, A->p2))
    return CMD_ERR;
  if (A->p1 == A->p2)
    return cmd_fail(s, first + 1, "%s twice: PARAM2 must differ from PARAM1", A->p2->name);
  if (cmd_c2c_options(s, argc, argv, first + 4, usage, W)) return CMD_ERR;
  ss_params tp = s->p;
  ss_error e = {0, ""};
  if (ss_param_set(&tp, A->p2, W->from2, &e) || ss_param_set(&tp, A->p2, W->to2, &e) ||
      (!isnan(W->from1) && (ss_param_set(&tp, A->p1, W->from1, &e) ||
                            ss_param_set(&tp, A->p1, W->to1, &e))))
    return cmd_fail(s, -1, "%s", e.msg);
  return CMD_OK;
}

/* The branch to start from and its point: the state, the located value and what it is. */
static int pick_start(cmd_session *s, const c2c_args *A, int kind, const cmd_result **rp,
                      const cmd_res_branch_cycle **bp, const ss_cycle_point **cp, double *x1,
                      char *from, size_t size) {
  const cmd_result *r = A->w.from ? cmd_result_named(s, &cmd_kind_branch_cycle, A->w.from)
                                : cmd_result_last(s, &cmd_kind_branch_cycle);
  if (!r)
    return A->w.from ? cmd_fail(s, -1, "no branch of cycles named '%s' (branch cycle ... as NAME "
                                       "keeps one)", A->w.from)
                   : cmd_fail(s, -1, "no branch of cycles: branch cycle %s ... first (its special "
                                     "points start the curves)", A->p1->name);
  const cmd_res_branch_cycle *v = r->value;
  const ss_cycle_branch *b = &v->b;
  if (b->param != A->p1)
    return cmd_fail(s, -1, "the branch of cycles is in %s, not %s: continue it in %s first",
                    b->param->name, A->p1->name, A->p1->name);
  if (cmd_c2c_pick_point(s, b, &A->w, kind, A->p1->name, cp, x1, from, size)) return CMD_ERR;
  *bp = v;
  *rp = r;
  return CMD_OK;
}

int cmd_c2c_pick_point(cmd_session *s, const ss_cycle_branch *b, const cmd_c2c_opts *A, int kind,
                       const char *p1, const ss_cycle_point **cp, double *x1, char *from,
                       size_t size) {
  if (b->n < 2) return cmd_fail(s, -1, "the branch of cycles has fewer than 2 points");
  int want = ss_c2c_branch_kind(kind);
  if (A->point) {
    if ((size_t)A->point > b->n)
      return cmd_fail(s, -1, "point %ld: the branch has %zu points", A->point, b->n);
    *cp = &b->pt[A->point - 1];
    *x1 = (*cp)->lambda;
    snprintf(from, size, "point %ld of the branch (%s = %.2f)", A->point, p1, *x1);
  } else {
    const ss_cycle_special *sp = NULL;
    if (A->at) {
      if (A->at > b->nspecial)
        return cmd_fail(s, -1, "at %ld: the branch has %d special point%s", A->at, b->nspecial,
                        b->nspecial == 1 ? "" : "s");
      sp = &b->special[A->at - 1];
      if (sp->kind != want)
        return cmd_fail(s, -1, "special point %ld of the branch is not a %s: %s", A->at,
                        long_name(kind), sp->what);
    } else {
      for (int i = 0; i < b->nspecial && !sp; i++)
        if (b->special[i].kind == want) sp = &b->special[i];
      if (!sp)
        return cmd_fail(s, -1, "the branch of cycles has no %s (branch cycle lists its special "
                               "points; point N starts from one of its points)", long_name(kind));
    }
    if (sp->point < 1 || sp->point >= b->n)
      return cmd_fail(s, -1, "the special point lies outside the branch's points");
    const ss_cycle_point *P = &b->pt[sp->point - 1], *Q = &b->pt[sp->point];
    *cp = fabs(P->lambda - sp->lambda) < fabs(Q->lambda - sp->lambda) ? P : Q;
    *x1 = sp->lambda;
    snprintf(from, size, "%s at %s = %.2f", ss_c2c_kind_name(kind), p1, *x1);
  }
  return CMD_OK;
}

/* "stop F,B": the points of each walk of a stopped curve, - for a walk that ran to its end. */
static void stop_words(const ss_c2c_curve *c, char *buf, size_t size) {
  char w[2][24];
  for (int k = 0; k < 2; k++)
    if (c->walk_end[k] == SS_C2E_STOP) snprintf(w[k], sizeof w[k], "%zu", c->walked[k]);
    else snprintf(w[k], sizeof w[k], "-");
  snprintf(buf, size, "stop %s,%s", w[0], w[1]);
}

void cmd_c2c_print(cmd_session *s, const ss_c2c_curve *c) {
  const ss_param_info *p1 = c->p1, *p2 = c->p2;
  const char *head[] = {p2->name, p1->name, "period", "multiplier", "angle", "sticks", "events",
                        "unstable"};
  const char *unit[] = {p2->unit, p1->unit, "s", "", "rad", "", "", ""};
  cmd_table t;
  cmd_table_init(&t, 8, head, unit, "rrrrrlrr");
  for (size_t i = 0; i < c->n; i++) {
    const ss_c2c_point *q = &c->pt[i];
    char v[8][48];
    snprintf(v[0], 48, "%.2f%s", q->x2, (int)i == c->start ? "*" : "");
    snprintf(v[1], 48, "%.3f", q->x1);
    snprintf(v[2], 48, "%.6f", q->period);
    snprintf(v[3], 48, "%.5f%+.5fi", q->mu_re, q->mu_im);
    snprintf(v[4], 48, "%.4f", q->theta);
    snprintf(v[5], 48, "%d/%d", q->nstick[0], q->nstick[1]);
    snprintf(v[6], 48, "%d", q->nevents);
    snprintf(v[7], 48, "%d", q->n_out);
    const char *row[] = {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]};
    cmd_table_row(&t, row);
  }
  cmd_table_done(s, &t, "  (*: the start; multiplier: the critical one, +1 on a fold, -1 on a period\n"
                    "  doubling, e^(i angle) on a Neimark-Sacker curve; sticks: stick entries of\n"
                    "  wheels 1/2 a period; unstable: the other multipliers outside the unit circle)\n");
  fprintf(s->out, "Ends: %s = %.2f: %s (%s); %s = %.2f: %s (%s)\n", p2->name, c->pt[0].x2,
          ss_c2c_end_name(c->end[0]), c->end_what[0], p2->name, c->pt[c->n - 1].x2,
          ss_c2c_end_name(c->end[1]), c->end_what[1]);
  if (c->nspecial) fprintf(s->out, "Points named along the curve:\n");
  for (int i = 0; i < c->nspecial; i++) {
    fputs("  ", s->out);
    cmd_print_wrapped(s->out, c->special[i].what, 2, 4, 80);
  }
}

int cmd_branch_c2c(cmd_session *s, int argc, char **argv, int first, int kind) {
  c2c_args A = {0};
  if (parse(s, argc, argv, first, kind, &A)) return CMD_ERR;
  const cmd_res_branch_cycle *bv = NULL;
  const cmd_result *br = NULL;
  const ss_cycle_point *cp = NULL;
  double x1 = NAN;
  char from[96];
  if (pick_start(s, &A, kind, &br, &bv, &cp, &x1, from, sizeof from)) return CMD_ERR;
  if (!cmd_results_get(s)) return cmd_fail(s, -1, "out of memory");
  ss_params q = bv->p;
  ss_error e = {0, ""};
  if (ss_param_set(&q, A.p1, cp->lambda, &e)) return cmd_fail(s, -1, "%s", e.msg);
  double x2 = ss_param_get(&q, A.p2);
  if (x2 < A.w.from2 || x2 > A.w.to2)
    return cmd_fail(s, -1, "the branch's %s = %g lies outside %g .. %g: the curve starts there",
                    A.p2->name, x2, A.w.from2, A.w.to2);
  double t0 = cmd_now_s();
  char what[96];
  snprintf(what, sizeof what, "branch %s", sub_of(kind));
  cmd_progress pc;
  cmd_progress_start(&pc, s, what, "points", 0);
  if (cmd_progress_on(s)) A.w.o.progress = cmd_progress_show, A.w.o.user = &pc;
  ss_c2c_curve c;
  int rc = ss_c2c_continue(&bv->p, A.p1, A.p2, kind, &cp->x0, &bv->b.section, 1, x1, &A.w.o, &c, &e);
  cmd_progress_end(&pc);
  A.w.o.progress = NULL, A.w.o.user = NULL;
  if (rc && !(rc == SS_EINTR && c.n > 0)) {
    ss_c2c_free(&c);
    return cmd_fail(s, -1, "%s", e.msg);
  }
  double wall = cmd_now_s() - t0;
  fprintf(s->out, "The %s continued in (%s, %s) from the branch's %s, %s from %g to %g %s: %zu "
                  "points\n", long_name(kind), A.p1->name, A.p2->name, from, A.p2->name, A.w.from2,
          A.w.to2, A.p2->unit, c.n);
  cmd_c2c_print(s, &c);
  if (!s->quiet)
    fprintf(s->out, "(%.1f s; %d corrector iterations, %d section-map passes, %ld integrator "
                    "steps)\n", wall, c.newton_iters, c.passes, c.st.steps);
  if (rc == SS_OK && c.stopped) {
    char w[64];
    stop_words(&c, w, sizeof w);
    fprintf(s->out, "(the curve as far as the interrupted one came: %s)\n", w);
  }
  int out_rc = rc == SS_EINTR ? CMD_INTR : CMD_OK;
  if (cmd_write_out(s, &A.w.of, write_c2c_csv, write_c2c_json, &c)) out_rc = CMD_ERR;
  cmd_res_branch_c2c v = {.p = bv->p, .c = c};
  snprintf(v.from, sizeof v.from, "%s", from);
  const cmd_result *kept = A.w.name ? cmd_result_keep_named(s, &cmd_kind_branch_c2c, A.w.name, &v)
                                  : cmd_result_keep(s, &cmd_kind_branch_c2c, ss_c2c_kind_name(kind), &v);
  if (!kept) return cmd_fail(s, -1, "out of memory");
  /* save: the curve is made from its branch, which the replay makes again before it */
  char slot[96];
  cmd_result_slot(br, slot, sizeof slot);
  const char *const fromslot[] = {slot, NULL};
  if (rc == SS_OK && !c.stopped) cmd_result_remember(s, kept, argc, argv, fromslot);
  else cmd_result_remember_stopped(s, kept, argc, argv, fromslot);
  if (rc == SS_EINTR) cmd_fail(s, -1, "%s", e.msg);
  return out_rc;
}

/* ---- The result it keeps (cmd_results.h) -------------------------------------- */

static void c2c_free(void *value) { ss_c2c_free(&((cmd_res_branch_c2c *)value)->c); }

static const ss_params *c2c_params(const void *value) {
  return &((const cmd_res_branch_c2c *)value)->p;
}

static size_t c2c_bytes(const void *value) {
  const cmd_res_branch_c2c *v = value;
  return sizeof *v + v->c.n * sizeof v->c.pt[0];
}

static void c2c_describe(const void *value, ss_sbuf *sb) {
  const cmd_res_branch_c2c *v = value;
  ss_sb_printf(sb, "%s curve in (%s, %s) from %s, %zu points", ss_c2c_kind_name(v->c.kind),
               v->c.p1->name, v->c.p2->name, v->from, v->c.n);
}

/* save: an interrupted curve as the points each walk had (stop F,B: they stop there again) */
static int c2c_save(const void *value, char *words, size_t size) {
  const ss_c2c_curve *c = &((const cmd_res_branch_c2c *)value)->c;
  if (!c->stopped) return 0;
  stop_words(c, words, size);
  return 1;
}

static const char *const c2c_plots[] = {"map", NULL};
const cmd_result_kind cmd_kind_branch_c2c = {
    .name = "branch-curve", .size = sizeof(cmd_res_branch_c2c), .max = 3, .free = c2c_free,
    .params = c2c_params, .bytes = c2c_bytes, .describe = c2c_describe, .plots = c2c_plots,
    .save = c2c_save};
