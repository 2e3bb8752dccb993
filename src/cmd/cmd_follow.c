/* sweep PARAM FROM TO N follow: a sweep in which each point starts from the
 * previous point's attractor (stickslip/attractor.h), up and down, so that
 * hysteresis shows.  Output as in the analysis family: a table with units,
 * `to FILE.csv` or `to FILE.json` written atomically, remembered for `save`,
 * kept for `plot sweep` and the report. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_attcells.h"
#include "cmd_args.h"
#include "cmd.h"
#include "cmd_emit.h"
#include "cmd_results.h"

static int run_follow(const void *sp, void *r, ss_error *e) { return ss_follow_run(sp, r, e); }

FMT_WRITERS(write_follow, ss_fmt_write_follow, ss_fmt_follow)

/* `first K` (one direction) or `first KUP,KDOWN` (both) at word i. */
static int opt_first(cmd_session *s, int argc, char **argv, int i, ss_follow_spec *sp) {
  int ndir = sp->dirs == SS_FOLLOW_BOTH ? 2 : 1;
  if (cmd_need_value(s, argc, argv, i, ndir == 2 ? "KUP,KDOWN" : "K")) return CMD_ERR;
  const char *p = argv[i + 1];
  for (int k = 0; k < ndir; k++) {
    char *end;
    long v = strtol(p, &end, 10);
    int sep = k + 1 < ndir ? ',' : '\0';
    if (end == p || *p == '-' || *p == '+' || *end != sep || v < 1 || v > sp->n)
      return cmd_fail(s, i + 1, "first '%s': expected %s with 1 <= K <= N = %d (the points each "
                                "direction computes, in its order)", argv[i + 1],
                      ndir == 2 ? "KUP,KDOWN" : "K", sp->n);
    sp->first[k] = (int)v;
    p = end + (*end ? 1 : 0);
  }
  return CMD_OK;
}

int cmd_follow_range(cmd_session *s, char **argv, double *from, double *to, long *n) {
  if (cmd_arg_double(s, argv, 2, "FROM", from) || cmd_arg_double(s, argv, 3, "TO", to) ||
      cmd_arg_whole(s, argv, 4, "N (points)", 2, 10000, n))
    return CMD_ERR;
  if (!(*from < *to))
    return cmd_fail(s, 3, "FROM = %s, TO = %s: a following sweep needs FROM < TO (follow up, "
                          "down or both says where it starts)", argv[2], argv[3]);
  return CMD_OK;
}

/* PARAM FROM TO N follow [up|down|both] [transient T] [threads K] [first K] [to FILE]. */
static int parse_follow(cmd_session *s, int argc, char **argv, ss_follow_spec *sp, out_file *of) {
  const ss_param_info *pi;
  if (cmd_arg_param(s, argv, 1, &pi)) return CMD_ERR;
  if (pi->flags & (SS_PF_ENUM | SS_PF_INT))
    return cmd_fail(s, 1, "%s is not a real-valued parameter: it cannot be followed", pi->name);
  double from, to;
  long n = 0, threads = 0;
  if (cmd_follow_range(s, argv, &from, &to, &n)) return CMD_ERR;
  ss_error e = {0, ""};
  ss_params q = s->p;
  if (ss_param_set(&q, pi, from, &e)) return cmd_fail(s, 2, "%s", e.msg);
  if (ss_param_set(&q, pi, to, &e)) return cmd_fail(s, 3, "%s", e.msg);
  sp->param = pi, sp->from = from, sp->to = to, sp->n = (int)n;
  int i = 5;
  if (strcmp(argv[i], "follow") != 0)
    return cmd_fail(s, i, "expected 'follow' here; usage: sweep PARAM FROM TO N follow "
                          "[up|down|both] [transient T] [threads K] [to FILE]");
  if (i + 1 < argc) {
    const char *d = argv[i + 1];
    if (strcmp(d, "up") == 0) sp->dirs = SS_FOLLOW_UP, i++;
    else if (strcmp(d, "down") == 0) sp->dirs = SS_FOLLOW_DOWN, i++;
    else if (strcmp(d, "both") == 0) sp->dirs = SS_FOLLOW_BOTH, i++;
  }
  for (i++; i < argc; i++) {
    const char *w = argv[i];
    if (strcmp(w, "transient") == 0) {
      if (cmd_opt_transient(s, argc, argv, i++, &sp->att.t_transient)) return CMD_ERR;
    } else if (strcmp(w, "threads") == 0) {
      if (cmd_opt_threads(s, argc, argv, i++, 2, &threads)) return CMD_ERR;
    } else if (strcmp(w, "first") == 0) {
      if (opt_first(s, argc, argv, i++, sp)) return CMD_ERR;
    } else if (strcmp(w, "to") == 0) {
      int k = cmd_take_to(s, argc, argv, i, of);
      if (k < 0) return CMD_ERR;
      i += k - 1;
    } else {
      return cmd_fail(s, i,
                      "unexpected '%s': a following sweep accepts up, down or both, transient "
                      "T, threads K (1 or 2: a direction is sequential), first K, to FILE", w);
    }
  }
  sp->threads = (int)threads;
  return CMD_OK;
}

void cmd_follow_rows(cmd_session *s, const ss_follow_result *r, const char *pname,
                     const char *punit, const char *hw, const char *hm) {
  const char *head[] = {"dir", pname, "attractor", "period", hw, hm, "|mu|", "note"};
  const char *unit[] = {"", punit, "", "s", "rad/s", "Nm", "", ""};
  cmd_table t;
  cmd_table_init(&t, 8, head, unit, "lrlrrrrl");
  for (size_t k = 0; k < r->n; k++) {
    const ss_follow_point *p = &r->pt[k];
    if (!p->done) continue;
    char v[6][64], x[40];
    cmd_att_cells(&p->a, v);
    snprintf(x, sizeof x, "%.6g", p->x);
    const char *row[] = {ss_fmt_follow_dir_name(p->dir), x, v[0], v[1], v[2], v[3], v[4], v[5]};
    cmd_table_row(&t, row);
  }
  cmd_table_show(s, &t, 2);
  cmd_table_free(&t);
  for (size_t k = 1; k < r->n; k++) {
    const ss_follow_point *p0 = &r->pt[k - 1], *p1 = &r->pt[k];
    if (p0->dir != p1->dir || !p0->done || !p1->done || !ss_follow_jump(&p0->a, &p1->a))
      continue;
    char c0[6][64], c1[6][64];
    cmd_att_cells(&p0->a, c0);
    cmd_att_cells(&p1->a, c1);
    fprintf(s->out, "  %s: %s%s%s at %s = %.6g, %s%s%s at %.6g %s\n",
            ss_fmt_follow_dir_name(p1->dir), c0[0], p0->a.kind == SS_ATT_CYCLE ? " " : "",
            p0->a.kind == SS_ATT_CYCLE ? c0[1] : "", pname, p0->x, c1[0],
            p1->a.kind == SS_ATT_CYCLE ? " " : "", p1->a.kind == SS_ATT_CYCLE ? c1[1] : "",
            p1->x, punit);
  }
}

/* The table of the points done and where each direction leaves its attractor. */
static void print_follow(cmd_session *s, const ss_follow_spec *sp, const ss_follow_result *r) {
  const ss_param_info *pi = sp->param;
  char a[40], b[40];
  cmd_say(s, 0, "Sweep of %s from %s to %s %s following the attractor (%s; each point starts "
                "where the previous one's attractor is; a %g s transient, then shooting)",
          pi->name, cmd_fmt(sp->from, a, sizeof a), cmd_fmt(sp->to, b, sizeof b), pi->unit,
          sp->dirs == SS_FOLLOW_BOTH ? "up, then down" : sp->dirs == SS_FOLLOW_UP ? "up" : "down",
          sp->att.t_transient);
  cmd_follow_rows(s, r, pi->name, pi->unit, "w1", "dMshaft");
  cmd_say(s, 2, "(period of a stable cycle found by shooting from the transient's end; w1: "
                "its range; dMshaft: the axle torque's range; |mu|: the largest free Floquet "
                "multiplier)");
}

int cmd_sweep_follow(cmd_session *s, int argc, char **argv) {
  if (argc < 6) return cmd_check_argc(s, argc, argv, 5, -1, "PARAM FROM TO N follow");
  ss_follow_spec sp;
  ss_follow_spec_default(&sp);
  sp.base = s->p;
  out_file of = {0};
  char *av[CMD_ARGS_MAX + 1];
  const char *name;
  int ac = cmd_strip_as(s, argc, argv, 6, &cmd_kind_follow, &name, av);
  if (ac < 0 || parse_follow(s, ac, av, &sp, &of)) return CMD_ERR;
  cmd_results *res = cmd_results_get(s);
  if (!res) return cmd_fail(s, -1, "out of memory");
  ss_follow_result r;
  ss_error e = {0, ""};
  double wall;
  int rc = cmd_run_progress(s, "sweep follow", &sp.progress, &sp.user, &sp.stop, run_follow, &sp,
                            &r, &e, &wall);
  if (rc && rc != SS_EINTR) {
    ss_follow_result_free(&r);
    return cmd_fail(s, -1, "%s", e.msg);
  }
  print_follow(s, &sp, &r);
  ss_fmt_follow fx = {&sp, &r};
  int out_rc = cmd_run_output(s, rc, wall, &of, write_follow_csv, write_follow_json, &fx);
  cmd_res_follow v = {sp, r};
  v.spec.progress = NULL, v.spec.user = NULL, v.spec.stop = NULL;
  return cmd_run_end_as(s, rc, out_rc, &e, &cmd_kind_follow, &v, argc, argv, name);
}

/* ---- The result it keeps (cmd_results.h) -------------------------------------- */

static void follow_free(void *value) { ss_follow_result_free(&((cmd_res_follow *)value)->r); }

static void follow_report(const cmd_result *r, cmd_report_parts *rp) {
  const cmd_res_follow *v = r->value;
  rp->in->follow_spec = &v->spec, rp->in->follow = &v->r;
}

/* save: a partial follow as the points each direction computed (first K) */
static int follow_save(const void *value, char *words, size_t size) {
  const cmd_res_follow *v = value;
  if (!v->r.partial) return 0;
  int ndir = v->spec.dirs == SS_FOLLOW_BOTH ? 2 : 1;
  size_t k[2] = {0, 0};
  for (size_t j = 0; j < v->r.n; j++) k[j / (size_t)v->spec.n] += v->r.pt[j].done != 0;
  if (k[0] == 0 || (ndir == 2 && k[1] == 0)) return -1; /* a direction computed nothing */
  if (ndir == 2) snprintf(words, size, "first %zu,%zu", k[0], k[1]);
  else snprintf(words, size, "first %zu", k[0]);
  return 1;
}

static const char *const follow_plots[] = {"sweep", NULL};
static const ss_params *follow_params(const void *value) {
  return &((const cmd_res_follow *)value)->spec.base;
}

static void follow_describe(const void *value, ss_sbuf *sb) {
  const cmd_res_follow *v = value;
  ss_sb_printf(sb, "follow of %s, %zu points%s", v->spec.param->name, v->r.n,
               v->r.partial ? " (partial)" : "");
}

static int follow_write(FILE *f, const cmd_result *r) {
  const cmd_res_follow *v = r->value;
  ss_fmt_follow x = {&v->spec, &v->r};
  return ss_fmt_write_follow(f, SS_FMT_CSV, &x);
}

const cmd_result_kind cmd_kind_follow = {
    .name = "follow", .size = sizeof(cmd_res_follow), .max = 1, .free = follow_free,
    .plots = follow_plots, .report = follow_report, .params = follow_params,
    .describe = follow_describe, .write = follow_write,
    .save = follow_save};
