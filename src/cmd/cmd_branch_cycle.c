/* branch cycle PARAM TO: the branch of the last limit cycle in one parameter
 * (ss_cycle_continue), printed as a table with its special points and
 * optionally written to FILE.csv or FILE.json. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cmd_args.h"
#include "cmd_attcells.h"
#include "cmd.h"
#include "cmd_journal.h"
#include "cmd_results.h"

FMT_WRITERS(write_cb, ss_fmt_write_cycle_branch, ss_cycle_branch)

/* The last limit cycle for the current parameters, or the one with label. */
static const cmd_result *find_cycle(cmd_session *s, const char *label) {
  const cmd_result *found = NULL; /* the last in the order kept */
  for (const cmd_result *r = NULL; (r = cmd_result_next(s, &cmd_kind_cycle, r));) {
    const cmd_res_cycle *c = r->value;
    if (c->orb.verdict != SS_ORBIT_CYCLE) continue;
    if (label ? strcmp(r->name, label) == 0 : memcmp(&c->p, &s->p, sizeof s->p) == 0) found = r;
  }
  return found;
}

/* save: the branch is made from its start cycle k, which the replay finds
 * again before it. */
static void remember_branch(cmd_session *s, int argc, char **argv, const cmd_result *kept,
                            const cmd_result *k, int stopped) {
  char slot[96];
  cmd_result_slot(k, slot, sizeof slot);
  const char *const from[] = {slot, NULL};
  if (stopped) cmd_result_remember_stopped(s, kept, argc, argv, from);
  else cmd_result_remember(s, kept, argc, argv, from);
}

/* from hopf: the small cycle beside the lowest Hopf point of the steady
 * state in pi (half to twice its value) where a forward branch loses
 * stability; *q its parameters, *dir the side the cycle lies on (the branch
 * runs away from the Hopf point first). */
static int hopf_start(cmd_session *s, const ss_param_info *pi, ss_params *q, ss_orbit *orb,
                      int *dir, char *label, size_t size, ss_error *e) {
  double x = ss_param_get(&s->p, pi);
  double lo = x > 0 ? 0.5 * x : 2 * x, hi = x > 0 ? 2 * x : 0.5 * x;
  lo = fmax(lo, pi->min), hi = fmin(hi, pi->max);
  ss_branch_opts bo;
  ss_branch_opts_default(&bo);
  bo.stop = s->stop;
  ss_branches B;
  int rc = ss_branch_steady(&s->p, pi, lo, hi, &bo, &B, e);
  double h = NAN;
  for (int i = 0; !rc && i < B.nsp; i++)
    if (B.sp[i].kind == SS_SP_HOPF && B.sp[i].destabilising && B.b[B.sp[i].branch].dir > 0 &&
        (isnan(h) || B.sp[i].x < h))
      h = B.sp[i].x;
  ss_branches_free(&B);
  if (rc) return rc;
  if (isnan(h))
    return ss_error_set(e, SS_ENOTFOUND, "no Hopf point of the steady state for %s in %g .. %g",
                        pi->name, lo, hi);
  double lam = NAN, off = -1.3e-4 * fmax(fabs(h), 1);
  int sub;
  for (int k = 0; k < 3; k++, off *= 5) {
    ss_orbit_free(orb);
    rc = ss_orbit_from_hopf(&s->p, pi, h, off, s->stop, orb, &lam, &sub, e);
    if (rc != SS_ENOTFOUND) break;
  }
  if (rc) return rc;
  *q = s->p;
  ss_param_set(q, pi, lam, e);
  *dir = lam < h ? -1 : 1;
  snprintf(label, size, "H (%s = %.2f)", pi->name, h);
  return SS_OK;
}

/* PARAM TO [from LABEL|hopf] [switch LABEL [of NAME]] [points N] [to FILE] from word first. */
static int parse_cycle(cmd_session *s, int argc, char **argv, int first, const ss_param_info **pi,
                       double *to, const char **label, ss_cycle_branch_opts *o, out_file *of,
                       const char **name, const char **sw, const char **of_name, int *names) {
  if (argc < first + 2)
    return cmd_fail(s, -1, "missing PARAM TO: e.g. branch cycle M0 14500 (from the last limit "
                           "cycle)");
  if (cmd_arg_param(s, argv, first, pi)) return CMD_ERR;
  if ((*pi)->flags & (SS_PF_INT | SS_PF_ENUM))
    return cmd_fail(s, first, "%s is not a real-valued parameter: it cannot be continued",
                    (*pi)->name);
  if (cmd_arg_double(s, argv, first + 1, "TO", to)) return CMD_ERR;
  for (int i = first + 2; i < argc; i++) {
    if (strcmp(argv[i], "from") == 0) {
      if (cmd_need_value(s, argc, argv, i, "a cycle's LABEL or hopf")) return CMD_ERR;
      *label = argv[++i];
    } else if (strcmp(argv[i], "switch") == 0) {
      if (cmd_need_value(s, argc, argv, i, "a special point's LABEL (PD1, BP1)")) return CMD_ERR;
      *sw = argv[++i];
    } else if (strcmp(argv[i], "nonsmooth") == 0) {
      if (cmd_need_value(s, argc, argv, i, "on or off")) return CMD_ERR;
      if (strcmp(argv[i + 1], "on") && strcmp(argv[i + 1], "off"))
        return cmd_fail(s, i + 1, "nonsmooth '%s': expected on or off", argv[i + 1]);
      *names = strcmp(argv[++i], "on") == 0;
    } else if (strcmp(argv[i], "of") == 0) {
      if (cmd_need_value(s, argc, argv, i, "the NAME of a branch kept with as NAME")) return CMD_ERR;
      *of_name = argv[++i];
    } else if (strcmp(argv[i], "points") == 0) {
      long n;
      if (cmd_need_value(s, argc, argv, i, "a number of points N") ||
          cmd_arg_whole(s, argv, i + 1, "points", 2, 10000, &n))
        return CMD_ERR;
      o->max_points = (int)n;
      i++;
    } else if (strcmp(argv[i], "to") == 0) {
      int n = cmd_take_to(s, argc, argv, i, of);
      if (n < 0) return CMD_ERR;
      i += n - 1;
    } else if (strcmp(argv[i], "as") == 0) {
      if (cmd_take_as(s, argc, argv, i, &cmd_kind_branch_cycle, name) < 0) return CMD_ERR;
      i++;
    } else {
      char u[160];
      return cmd_fail(s, i, "unexpected '%s'; usage: %s", argv[i], cmd_sub_usage(s, "cycle", u, sizeof u));
    }
  }
  return CMD_OK;
}

void cmd_cycle_cells(const ss_cycle_point *q, const char *lambda_fmt, char v[7][48]) {
  snprintf(v[0], 48, lambda_fmt, q->lambda);
  snprintf(v[1], 48, "%.6f", q->period);
  snprintf(v[2], 48, "%.4f..%.4f", q->w1_min, q->w1_max);
  snprintf(v[3], 48, "%.0f", q->Mshaft_max - q->Mshaft_min);
  snprintf(v[4], 48, "%.4f", q->mu_max);
  snprintf(v[5], 48, "%s", ss_fmt_stab_name(q->stability));
  snprintf(v[6], 48, "%d/%d", q->nstick[0], q->nstick[1]);
}

/* The branch's points, notes and special points. */
static void print_cycle_branch(cmd_session *s, const ss_cycle_branch *b) {
  const ss_param_info *pi = b->param;
  const char *head[] = {pi->name, "period", "w1", "dMshaft", "|mu|", "verdict", "sticks"};
  const char *unit[] = {pi->unit, "s", "rad/s", "Nm", "", "", ""};
  cmd_table t;
  cmd_table_init(&t, 7, head, unit, "rrrrrll");
  for (size_t i = 0; i < b->n; i++) {
    const ss_cycle_point *q = &b->pt[i];
    char v[7][48];
    cmd_cycle_cells(q, "%.2f", v);
    const char *row[] = {v[0], v[1], v[2], v[3], v[4], v[5], v[6]};
    cmd_table_row(&t, row);
  }
  cmd_table_done(s, &t, "  (w1: its range; dMshaft: the axle torque's range on the cycle; |mu|: the\n"
                    "  largest free Floquet multiplier; sticks: stick entries of wheels 1/2 a "
                    "period)\n");
  if (b->nspecial) fprintf(s->out, "Special points:\n");
  for (int i = 0; i < b->nspecial; i++) {
    char lab[16];
    ss_cycle_special_label(b, i, lab, sizeof lab);
    fprintf(s->out, "  %-5s %s\n", lab, b->special[i].what);
    if (b->special[i].kind == SS_CP_EVENTS && b->special[i].nsb_what[0])
      fprintf(s->out, "        %s\n", b->special[i].nsb_what);
  }
}

/* switch LABEL [of NAME]: the start of the branch that bifurcates at the
 * special point LABEL of the kept branch of cycles (the last, or NAME's):
 * its parameters *q, cycle *orb, first direction *dir; *src the branch. */
static int switch_start(cmd_session *s, const ss_param_info *pi, const char *sw,
                        const char *of_name, ss_params *q, ss_orbit *orb, int *dir,
                        const cmd_result **src, char *label, size_t size) {
  const cmd_result *r = of_name ? cmd_result_named(s, &cmd_kind_branch_cycle, of_name)
                                : cmd_result_last(s, &cmd_kind_branch_cycle);
  if (!r)
    return of_name ? cmd_fail(s, -1, "switch: no branch of cycles named '%s' (branch cycle ... "
                                     "as NAME keeps one)", of_name)
                   : cmd_fail(s, -1, "switch %s: no branch of cycles yet: use branch cycle "
                                     "first", sw);
  const cmd_res_branch_cycle *cb = r->value;
  if (cb->b.param != pi)
    return cmd_fail(s, -1, "switch %s: the branch is in %s, not %s: branch cycle %s TO switch %s",
                    sw, cb->b.param->name, pi->name, cb->b.param->name, sw);
  int i = ss_cycle_special_find(&cb->b, sw);
  if (i < 0) {
    ss_sbuf sb = {0};
    for (int j = 0; j < cb->b.nspecial; j++) {
      char l[16];
      ss_cycle_special_label(&cb->b, j, l, sizeof l);
      ss_sb_printf(&sb, "%s%s", j ? ", " : "", l);
    }
    int bp = strncasecmp(sw, "BP", 2) == 0 && sw[2] >= '1' && sw[2] <= '9', nbp = 0;
    for (int j = 0; j < cb->b.nspecial; j++) nbp += cb->b.special[j].kind == SS_CP_STAB_REAL;
    if (bp && !nbp)
      cmd_fail(s, -1, "switch %s: the branch has no branch point (BP: a real multiplier passing "
               "+1 that is not a fold of cycles) among its %zu cycles, so no other branch "
               "crosses it there (its special points: %s)", sw, cb->b.n,
               cb->b.nspecial ? ss_sb_str(&sb) : "none");
    else
      cmd_fail(s, -1, "switch: the branch has no special point '%s' (it has %s)", sw,
               cb->b.nspecial ? ss_sb_str(&sb) : "none");
    ss_sb_free(&sb);
    return CMD_ERR;
  }
  ss_error e = {0, ""};
  double primary = NAN;
  int rc = ss_cycle_switch_start(&cb->p, &cb->b, i, NULL, s->stop, q, orb, dir, &primary, &e);
  if (rc) return cmd_fail(s, -1, "switch %s: %s", sw, e.msg);
  const ss_cycle_special *sp = &cb->b.special[i];
  char l[16];
  ss_cycle_special_label(&cb->b, i, l, sizeof l);
  snprintf(label, size, "%s (%s = %.2f)", l, pi->name, sp->lambda);
  fprintf(s->out, "Switching at %s, %s = %.8g %s: %s (the branch's cycle there: period %.7g s, "
                  "%d return%s a period); started at %s = %.8g: %d returns a period, period "
                  "%.7g s, largest free |mu| %.4g\n",
          l, pi->name, sp->lambda, pi->unit,
          sp->kind == SS_CP_PD ? "the period-doubled cycle" : "the other branch's cycle",
          primary, cb->b.k, cb->b.k == 1 ? "" : "s", pi->name, ss_param_get(q, pi), orb->k,
          orb->period, orb->mu_max);
  *src = r;
  return CMD_OK;
}

int cmd_branch_cycle(cmd_session *s, int argc, char **argv, int first) {
  const ss_param_info *pi = NULL;
  double to = NAN;
  const char *label = NULL, *name = NULL, *sw = NULL, *of_name = NULL;
  out_file of = {0};
  ss_cycle_branch_opts o;
  ss_cycle_branch_opts_default(&o);
  int names = 1;
  if (parse_cycle(s, argc, argv, first, &pi, &to, &label, &o, &of, &name, &sw, &of_name, &names))
    return CMD_ERR;
  if (sw && label)
    return cmd_fail(s, -1, "from %s and switch %s: give one start (a cycle, or a special point "
                           "of a branch)", label, sw);
  if (of_name && !sw) return cmd_fail(s, -1, "of %s: names the branch of switch LABEL", of_name);
  const cmd_result *k = sw ? NULL : find_cycle(s, label);
  const cmd_res_cycle *kc = k ? k->value : NULL;
  int hopf = !k && label && strcmp(label, "hopf") == 0;
  if (!k && !hopf && !sw)
    return cmd_fail(s, -1, label ? "no limit cycle labelled '%s' (limitcycle LABEL makes one; "
                                   "from hopf starts at the Hopf point)"
                                 : "no limit cycle for the current parameters: use limitcycle "
                                   "first, or start at the Hopf point with from hopf%s",
                    label ? label : "");
  if (!cmd_results_get(s)) return cmd_fail(s, -1, "out of memory");
  ss_error e = {0, ""};
  double t0 = cmd_now_s();
  ss_params hp = s->p;
  ss_orbit hs;
  memset(&hs, 0, sizeof hs);
  char hlabel[64] = "";
  if (hopf && hopf_start(s, pi, &hp, &hs, &o.dir, hlabel, sizeof hlabel, &e)) {
    ss_orbit_free(&hs);
    return cmd_fail(s, -1, "from hopf: %s", e.msg);
  }
  const cmd_result *src = NULL;
  char src_slot[96] = "";
  if (sw) {
    if (switch_start(s, pi, sw, of_name, &hp, &hs, &o.dir, &src, hlabel, sizeof hlabel)) {
      ss_orbit_free(&hs);
      return CMD_ERR;
    }
    cmd_result_slot(src, src_slot, sizeof src_slot);
    hopf = 1; /* the start is hp, hs as from hopf's */
  }
  const ss_params *p = hopf ? &hp : &kc->p;
  const ss_orbit *start = hopf ? &hs : &kc->orb;
  const char *slabel = hopf ? hlabel : k->name;
  double from = ss_param_get(p, pi);
  ss_cycle_branch b;
  char what[96], ta[40];
  snprintf(what, sizeof what, "branch cycle, %s towards %s", pi->name, cmd_fmt(to, ta, sizeof ta));
  cmd_progress pc;
  cmd_progress_start(&pc, s, what, "", 0);
  if (cmd_progress_on(s)) o.progress = cmd_progress_show, o.user = &pc;
  int rc = ss_cycle_continue(p, pi, to, start, &o, s->stop, &b, &e);
  if (rc == SS_OK && names) {
    /* the changes of the event sequence named (cycles shot on both sides);
     * not on a stopped branch */
    ss_error e2;
    if (ss_cycle_branch_classify(p, &b, 0, s->stop, &e2) == SS_EINTR) rc = SS_EINTR, e = e2;
  }
  cmd_progress_end(&pc);
  o.progress = NULL, o.user = NULL;
  double wall = cmd_now_s() - t0;
  ss_params pkeep = *p;
  ss_orbit_free(&hs);
  p = &pkeep;
  if (rc && rc != SS_EINTR) {
    ss_cycle_branch_free(&b);
    return cmd_fail(s, -1, "%s", e.msg);
  }
  char a[40], c[40];
  fprintf(s->out, "Branch of cycles in %s from %s to %s %s\n  from the %s %s: %zu "
                  "points; %s\n",
          pi->name, hopf ? (snprintf(a, sizeof a, "%.7g", from), a) : cmd_fmt(from, a, sizeof a),
          cmd_fmt(to, c, sizeof c), pi->unit, sw ? "special point" : "limit cycle", slabel, b.n,
          b.end);
  print_cycle_branch(s, &b);
  if (!s->quiet) fprintf(s->out, "(%.2f s; %ld integrator steps)\n", wall, b.st.steps);
  int out_rc = rc == SS_EINTR ? CMD_INTR : CMD_OK;
  if (cmd_write_out(s, &of, write_cb_csv, write_cb_json, &b)) out_rc = CMD_ERR;
  /* kept for plot branch (replacing the last one) */
  cmd_res_branch_cycle v = {.p = *p, .b = b};
  snprintf(v.label, sizeof v.label, "%s", slabel);
  const cmd_result *kept = name ? cmd_result_keep_named(s, &cmd_kind_branch_cycle, name, &v)
                                : cmd_result_keep(s, &cmd_kind_branch_cycle, NULL, &v);
  if (!kept) return cmd_fail(s, -1, "out of memory");
  if (sw) {
    const char *const from[] = {src_slot, NULL};
    if (rc == SS_OK) cmd_result_remember(s, kept, argc, argv, from);
    else cmd_result_remember_stopped(s, kept, argc, argv, from);
  } else if (hopf && rc == SS_OK) cmd_result_remember(s, kept, argc, argv, NULL);
  else if (hopf) cmd_result_remember_stopped(s, kept, argc, argv, NULL);
  else remember_branch(s, argc, argv, kept, k, rc == SS_EINTR);
  if (rc == SS_EINTR) cmd_fail(s, -1, "%s", e.msg);
  return out_rc;
}

/* ---- The result it keeps (cmd_results.h) -------------------------------------- */

static void cbranch_free(void *value) {
  ss_cycle_branch_free(&((cmd_res_branch_cycle *)value)->b);
}

/* save: a stopped branch as the points it computed (points N: the
 * continuation ends after them as it ended at Ctrl-C) */
static int cbranch_save(const void *value, char *words, size_t size) {
  const ss_cycle_branch *b = &((const cmd_res_branch_cycle *)value)->b;
  if (!b->stopped && b->named >= 0) return 0;
  if (b->n < 2) return -1; /* the start cycle alone: points takes 2 or more */
  /* stopped, or while its changes were being named: none is named */
  snprintf(words, size, "nonsmooth off points %zu", b->n);
  return 1;
}

static const ss_params *cbranch_params(const void *value) {
  return &((const cmd_res_branch_cycle *)value)->p;
}

static size_t cbranch_bytes(const void *value) {
  const cmd_res_branch_cycle *v = value;
  return sizeof *v + v->b.n * sizeof v->b.pt[0];
}

static void cbranch_describe(const void *value, ss_sbuf *sb) {
  const cmd_res_branch_cycle *v = value;
  ss_sb_printf(sb, "cycles in %s from %s, %zu points", v->b.param->name, v->label, v->b.n);
}

static const char *const cbranch_plots[] = {"branch", NULL};
const cmd_result_kind cmd_kind_branch_cycle = {
    .name = "branch-cycle", .size = sizeof(cmd_res_branch_cycle), .max = 1, .free = cbranch_free,
    .params = cbranch_params, .bytes = cbranch_bytes, .describe = cbranch_describe,
    .plots = cbranch_plots, .save = cbranch_save};
