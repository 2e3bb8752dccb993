/* The continuation command: `branch steady` follows the steady states in one
 * parameter with their folds and Hopf points, `branch hopf` those points over
 * a second parameter (stickslip/analysis.h, section 6).  Output as in the
 * analysis family: tables with units, `to FILE.csv` or `to FILE.json`
 * written atomically, remembered for `save`. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cmd_args.h"
#include "cmd.h"
#include "cmd_results.h"
#include "stickslip/analysis.h"

static const char *unit_of(const ss_param_info *pi) { return pi->unit; }

/* ---- branch steady --------------------------------------------------------------- */

FMT_WRITERS(write_steady, ss_fmt_write_steady, ss_branches)

/* A compact table: about 16 evenly spread points, every special point and both ends. */
static void print_branch_table(cmd_session *s, const ss_branches *B, const ss_branch *b) {
  char h0[64];
  ss_fmt_name_unit(B->param, h0, sizeof h0);
  const char *head[] = {B->param->name, "slip", "w", "max Re", "f", "verdict", "point"};
  const char *unit[] = {unit_of(B->param), "m/s", "rad/s", "1/s", "Hz", "", ""};
  cmd_table t;
  cmd_table_init(&t, 7, head, unit, "rrrrrll");
  size_t stride = b->n > 16 ? (b->n + 15) / 16 : 1;
  for (size_t j = 0; j < b->n; j++) {
    const ss_branch_point *q = &b->pt[j];
    if (!(j % stride == 0 || j + 1 == b->n || q->special >= 0)) continue;
    char c[5][48];
    const char *row[] = {cmd_cell_g(q->x, 10, c[0], 48), cmd_cell_g(q->s, 7, c[1], 48),
                         cmd_cell_f(q->w, 6, c[2], 48), cmd_cell_f(q->max_re, 4, c[3], 48),
                         cmd_cell_f(q->freq, 3, c[4], 48),
                         q->special >= 0 && fabs(q->max_re) < 1e-8 ? "critical"
                         : q->stable                                ? "stable"
                                                                    : "unstable",
                         q->special >= 0 ? ss_fmt_sp_name(B->sp[q->special].kind) : ""};
    cmd_table_row(&t, row);
  }
  cmd_table_show(s, &t, 4);
  cmd_table_free(&t);
}

static void print_steady(cmd_session *s, const ss_branches *B, const ss_params *p) {
  char a[40], b2[40], m0[40], km[40];
  const char *u = unit_of(B->param);
  cmd_say(s, 0, "Steady states continued in %s from %s to %s%s%s (M0 = %s, Km = %s, %s friction):",
          B->param->name, cmd_fmt(B->from, a, sizeof a), cmd_fmt(B->to, b2, sizeof b2), *u ? " " : "", u,
          strcmp(B->param->name, "M0") == 0 ? "varied" : strcat(cmd_fmt(p->M0, m0, 24), " Nm"),
          strcmp(B->param->name, "Km") == 0 ? "varied" : strcat(cmd_fmt(p->Km, km, 24), " Nms/rad"),
          ss_friction_label(p));
  size_t npts = 0;
  for (int i = 0; i < B->nb; i++) npts += B->b[i].n;
  fprintf(s->out, "  %d sliding branch%s, %zu points, %d corrector steps\n", B->nb,
          B->nb == 1 ? "" : "es", npts, B->n_steps);
  int nh = 0, nf = 0;
  for (int i = 0; i < B->nsp; i++) nh += B->sp[i].kind == SS_SP_HOPF, nf += B->sp[i].kind == SS_SP_FOLD;
  if (B->nsp == 0) {
    fprintf(s->out, "Special points: none (no fold, no Hopf point in this range)\n");
  } else {
    fprintf(s->out, "Special points: %d fold%s, %d Hopf point%s\n", nf, nf == 1 ? "" : "s", nh,
            nh == 1 ? "" : "s");
    const char *head[] = {"#", "kind", B->param->name, "slip", "w", "f", "test", "branch", "stability"};
    const char *unit[] = {"", "", u, "m/s", "rad/s", "Hz", "", "", ""};
    cmd_table t;
    cmd_table_init(&t, 9, head, unit, "rlrrrrrrl");
    for (int i = 0; i < B->nsp; i++) {
      const ss_branch_special *q = &B->sp[i];
      char c[8][64];
      snprintf(c[0], 64, "%d", i + 1);
      snprintf(c[6], 64, "%d", q->branch + 1);
      snprintf(c[7], 64, "%s -> %s", q->stable_before ? "stable" : "unstable",
               q->stable_after ? "stable" : "unstable");
      const char *row[] = {c[0], ss_fmt_sp_name(q->kind), cmd_cell_g(q->x, 11, c[1], 64), cmd_cell_g(q->s, 8, c[2], 64),
                           cmd_cell_f(q->w, 6, c[3], 64),
                           q->kind == SS_SP_HOPF ? cmd_cell_f(q->freq, 4, c[4], 64) : "-",
                           cmd_cell_g(q->test, 2, c[5], 64), c[6], c[7]};
      cmd_table_row(&t, row);
    }
    cmd_table_done(s, &t, "  (fold: dF/ds = 0, the branch turns back and a real eigenvalue crosses zero;\n"
                      "  Hopf: a complex pair crosses Re = 0 at frequency f; test: the located test\n"
                      "  function, dF/ds in Nm s/m or Re in 1/s; stability along the branch's points)\n");
    for (int i = 0; i < B->nsp; i++) {
      const ss_branch_special *q = &B->sp[i];
      if (q->kind != SS_SP_HOPF) continue;
      cmd_say(s, 2, "Hopf %d: eigenvalue %.6g +- %.6gi 1/s, critical eigenvector (th2-th1, "
                    "thr-u th2, z1, z2, zr):",
              i + 1, q->eig.re, q->eig.im);
      char vec[400];
      int len = 0;
      for (int k = 0; k < SS_EQ_NDOF && len < (int)sizeof vec; k++)
        len += snprintf(vec + len, sizeof vec - (size_t)len, "%s%.5g%+.5gi", k ? ", " : "",
                        q->eig.vec_re[k], q->eig.vec_im[k]);
      cmd_say(s, 4, "%s", vec);
    }
  }
  for (int i = 0; i < B->nb; i++) {
    const ss_branch *b = &B->b[i];
    fprintf(s->out, "Branch %d (%s slip, %zu points; first point: %s, last: %s):\n", i + 1,
            b->dir > 0 ? "forward" : "backward", b->n, ss_fmt_bend_name(b->end[0]), ss_fmt_bend_name(b->end[1]));
    print_branch_table(s, B, b);
  }
  if (B->nb == 0)
    fprintf(s->out, "No sliding steady state anywhere in the range (none at the seed points).\n");
  if (!ss_friction_modes(p)) {
    fprintf(s->out, "Stuck state: none with the %s law.\n", ss_friction_label(p));
  } else if (B->n_stuck == 0) {
    /* the bound's value, unless the branch varies it */
    const char *nm = B->param->name;
    int varies = !strcmp(nm, "r") || !strcmp(nm, "Q") || !strcmp(nm, "tau0");
    double bd = p->r * p->Q * ss_tau_static(p);
    char bb[64] = "";
    if (!varies) snprintf(bb, sizeof bb, " = %.1f Nm", bd);
    cmd_say(s, 0, "Stuck state (s = 0): nowhere in this range (it needs (u/2)|M0| < r Q tau(0+)%s%s)",
            bb, !varies && !(bd > 0) ? ": with tau(0+) = 0 no wheel can stick" : "");
  } else {
    for (int i = 0; i < B->n_stuck; i++) {
      const ss_stuck_interval *q = &B->stuck[i];
      fprintf(s->out, "Stuck state (s = 0): exists for %s from %s to %s%s%s, %s (rotor eigenvalues Re %.4g 1/s)\n",
              B->param->name, cmd_fmt(q->lo, a, sizeof a), cmd_fmt(q->hi, b2, sizeof b2), *u ? " " : "",
              u, q->stable ? "stable" : "unstable", q->max_re);
    }
  }
}

static int run_steady(cmd_session *s, int argc, char **argv) {
  char steady_usage[160];
  cmd_sub_usage(s, "steady", steady_usage, sizeof steady_usage);
  if (argc < 5)
    return cmd_fail(s, argc - 1, "missing %s; usage: %s", argc < 3 ? "PARAM" : argc < 4 ? "FROM" : "TO",
                    steady_usage);
  const ss_param_info *pi;
  double from, to;
  if (cmd_arg_range(s, argv, 2, &pi, &from, &to)) return CMD_ERR;
  if (cmd_branch_param_ok(s, 2, pi)) return CMD_ERR;
  out_file of = {0};
  char *av[CMD_ARGS_MAX + 1];
  const char *name;
  int ac = cmd_strip_as(s, argc, argv, 5, &cmd_kind_branch_steady, &name, av);
  if (ac < 0 || cmd_opt_to(s, ac, av, 5, steady_usage, &of)) return CMD_ERR;
  ss_params tp = s->p;
  ss_error e = {0, ""};
  if (ss_param_set(&tp, pi, from, &e) || ss_param_set(&tp, pi, to, &e))
    return cmd_fail(s, 3, "%s", e.msg);
  ss_branches B;
  ss_branch_opts bo;
  ss_branch_opts_default(&bo);
  bo.stop = s->stop;
  int rc = ss_branch_steady(&s->p, pi, from, to, &bo, &B, &e);
  if (rc) {
    ss_branches_free(&B);
    if (rc == SS_EINTR) return cmd_fail(s, -1, "stopped: nothing printed"), CMD_INTR;
    return cmd_fail(s, -1, "%s", e.msg);
  }
  print_steady(s, &B, &s->p);
  /* kept for plot branch (replacing the last one) */
  cmd_res_branch_steady v = {s->p, B};
  const cmd_result *kept = name ? cmd_result_keep_named(s, &cmd_kind_branch_steady, name, &v)
                                : cmd_result_keep(s, &cmd_kind_branch_steady, NULL, &v);
  if (!kept) return cmd_fail(s, -1, "out of memory");
  cmd_result_remember(s, kept, argc, argv, NULL);
  return cmd_write_out(s, &of, write_steady_csv, write_steady_json, &B);
}

static int cmd_branch(cmd_session *s, int argc, char **argv) {
  if (argc < 2)
    return cmd_fail(s, -1, "missing sub-command; accepted steady, hopf, cycle, lpc, ns, pd, onset; "
                           "usage: %s",
                    s->cur_cmd->usage);
  if (cmd_drive_desc(s)) { /* a description: cmd_drive_ana.c, cmd_drive_cycle.c */
    if (strcmp(argv[1], "steady") == 0) return cmd_drive_branch_steady(s, argc, argv);
    if (strcmp(argv[1], "hopf") == 0) return cmd_drive_branch_hopf(s, argc, argv);
    if (strcmp(argv[1], "cycle") == 0) return cmd_drive_branch_cycle(s, argc, argv);
    if (strcmp(argv[1], "onset") == 0) return cmd_drive_branch_onset(s, argc, argv);
    if (strcmp(argv[1], "lpc") == 0) return cmd_drive_branch_c2c(s, argc, argv, SS_C2C_LPC);
    if (strcmp(argv[1], "ns") == 0) return cmd_drive_branch_c2c(s, argc, argv, SS_C2C_NS);
    if (strcmp(argv[1], "pd") == 0) return cmd_drive_branch_c2c(s, argc, argv, SS_C2C_PD);
  }
  ss_error e;
  if (ss_params_need_plain(&s->p, "branches", &e)) return cmd_fail(s, -1, "%s", e.msg);
  if (strcmp(argv[1], "steady") == 0) return run_steady(s, argc, argv);
  if (strcmp(argv[1], "hopf") == 0) return cmd_branch_hopf(s, argc, argv);
  if (strcmp(argv[1], "cycle") == 0) return cmd_branch_cycle(s, argc, argv, 2);
  if (strcmp(argv[1], "onset") == 0) return cmd_branch_onset(s, argc, argv, 2);
  if (strcmp(argv[1], "lpc") == 0) return cmd_branch_c2c(s, argc, argv, 2, SS_C2C_LPC);
  if (strcmp(argv[1], "ns") == 0) return cmd_branch_c2c(s, argc, argv, 2, SS_C2C_NS);
  if (strcmp(argv[1], "pd") == 0) return cmd_branch_c2c(s, argc, argv, 2, SS_C2C_PD);
  return cmd_fail(s, 1, "unknown sub-command '%s'; accepted steady, hopf, cycle, lpc, ns, pd, onset",
                  argv[1]);
}

static const char *const branch_subs[] = {"steady", "hopf", "cycle", "lpc", "ns", "pd", "onset", NULL};
/* The sub-commands' options: their parsers (cmd_branch_*.c), completion,
 * help and the reference. */
static const cmd_opt steady_opts[] = {
    {"as", "text", NULL, "NAME", "keeps the result under NAME until drop NAME (show results; plot "
     "... of NAME)", NULL, 0, 0, 0},
    CMD_OPT_TO(".csv: every point of the branches; .json: everything, with the eigenvectors"),
    CMD_OPT_END};
static const cmd_opt hopf_opts[] = {
    {"as", "text", NULL, "NAME", "keeps the result under NAME until drop NAME (show results; plot "
     "... of NAME)", NULL, 0, 0, 0},
    CMD_OPT_IN("PARAM1's range (FROM1 < TO1; default: a hundredth to ten times its current "
               "value)"),
    CMD_OPT_TO(".csv: every special point of the rows; .json: everything, with the points of "
               "the continued curves"),
    CMD_OPT_END};
static const char *const onoff_choices[] = {"on", "off", NULL};
static const cmd_opt cycle_opts[] = {
    {"from", "text", NULL, "LABEL|hopf",
     "the cycle to continue: the one kept under LABEL (limitcycle LABEL), or hopf, the small "
     "cycle born at the Hopf point of the steady state in PARAM (default: the last limit cycle "
     "computed for the current parameters)", NULL, 0, 0, 0},
    {"switch", "text", NULL, "LABEL",
     "branch switching: start at the special point LABEL of the last branch of cycles (PD1: "
     "the period-doubled cycle; BP1: the other branch at a branch point), as its table labels "
     "them", NULL, 0, 0, 0},
    {"of", "text", NULL, "NAME", "with switch: the branch kept as NAME instead of the last", NULL,
     0, 0, 0},
    {"nonsmooth", "choice", onoff_choices, NULL,
     "name each change of the event sequence from cycles shot on both sides of it (default on; "
     "off saves that shooting, a few seconds a change)", NULL, 0, 0, 0},
    {"points", "whole", NULL, "N", "the most points of the branch (default 400)", NULL,
     CMD_IN(2, 10000)},
    {"as", "text", NULL, "NAME",
     "keeps the branch under NAME until drop NAME (show results; plot branch of NAME...)", NULL,
     0, 0, 0},
    CMD_OPT_TO(".csv: every point of the branch; .json: everything, with the special points"),
    CMD_OPT_END};
static const cmd_opt onset_opts[] = {
    {"as", "text", NULL, "NAME", "keeps the result under NAME until drop NAME (show results; plot "
     "... of NAME)", NULL, 0, 0, 0},
    CMD_OPT_IN("PARAM1's range for the Hopf point (FROM1 < TO1; default: half to twice its "
               "value)"),
    {"stop", "text", NULL, "R1,R2,...",
     "each row stopped where an interrupted onset stopped it, one word a row: all (to its "
     "end), none, N (its Hopf point and N cycles of its branch), N+M (and M of the branch "
     "followed on), NpK or N+MpK (and K probes); with curves first the fold curve's and the "
     "Neimark-Sacker curve's word (all, none, or F/B: the points of its two walks, - for one "
     "that ran to its end), then a row's (all, none, 0pK); save writes an interrupted onset so, "
     "to replay the rows it computed", NULL, 0, 0, 0},
    CMD_OPT_TO(".csv: every row; .json: everything, with the points of the continued curves"),
    CMD_OPT_END};
static const cmd_opt c2c_opts[] = {
    {"from", "text", NULL, "NAME",
     "the branch of cycles to start on: the one kept under NAME (branch cycle ... as NAME; "
     "default: the last one)", NULL, 0, 0, 0},
    {"at", "whole", NULL, "K", "start at the branch's special point K, as branch cycle lists them "
     "(default: its first of the curve's kind)", NULL, CMD_IN(1, SS_BRANCH_MAX_SPECIAL)},
    {"point", "whole", NULL, "N", "start at point N of the branch (1 the first): refused unless "
     "it is next to such a bifurcation", NULL, CMD_IN(1, 100000)},
    CMD_OPT_IN("PARAM1's range (default: its table's range)"),
    {"points", "whole", NULL, "N", "the most points of the curve, both ways together (default "
     "200)", NULL, CMD_IN(3, 10000)},
    {"step", "number", NULL, "DS", "the largest step, in the scaled arclength (PARAM2 by TO2 - "
     "FROM2; default 0.04)", NULL, 0, 0, 0},
    {"stop", "text", NULL, "F,B", "each walk from the start stopped after F and B points (-: "
     "run to its end), where an interrupted curve stopped: save writes an interrupted curve so, "
     "to replay the points it computed", NULL, 0, 0, 0},
    {"as", "text", NULL, "NAME", "keeps the curve under NAME until drop NAME", NULL, 0, 0, 0},
    CMD_OPT_TO(".csv: every point of the curve; .json: everything, with the multipliers and the "
               "points named along it"),
    CMD_OPT_END};
static const cmd_syntax branch_syntax[] = {{"steady", "bparam num num", NULL, steady_opts},
                                           {"hopf", "bparam bparam num num num", NULL, hopf_opts},
                                           {"cycle", "param num", NULL, cycle_opts},
                                           {"lpc", "bparam bparam num num", NULL, c2c_opts},
                                           {"ns", "bparam bparam num num", NULL, c2c_opts},
                                           {"pd", "bparam bparam num num", NULL, c2c_opts},
                                           {"onset", "bparam bparam num num num", NULL, onset_opts},
                                           {NULL, NULL, NULL, NULL}};

static const cmd_def cmds[] = {
    {"branch",
     "branch steady PARAM FROM TO [as NAME] [to FILE] | branch hopf PARAM1 PARAM2 FROM2 TO2 N2 "
     "[in FROM1 TO1] [as NAME] [to FILE] | branch cycle PARAM TO [from LABEL|hopf] [switch LABEL [of NAME]] "
     "[points N] [nonsmooth on|off] [as NAME] "
     "[to FILE] | "
     "branch lpc PARAM1 PARAM2 FROM2 TO2 [from NAME] [at K|point N] [in FROM1 TO1] "
     "[points N] [step DS] [stop F,B] [as NAME] [to FILE] | branch ns PARAM1 PARAM2 FROM2 TO2 [from NAME] "
     "[at K|point N] [in FROM1 TO1] [points N] [step DS] [stop F,B] [as NAME] [to FILE] | branch pd PARAM1 "
     "PARAM2 FROM2 TO2 [from NAME] [at K|point N] [in FROM1 TO1] [points N] [step DS] [stop F,B] [as NAME] "
     "[to FILE] | "
     "branch onset PARAM1 PARAM2 FROM2 TO2 N2 [in FROM1 TO1] [stop R1,R2,...] [as NAME] "
     "[to FILE]  (FILE: .csv or .json)",
     "continuation: steady states (folds, Hopf points) in one or two parameters, cycles, "
     "the onset of stick-slip",
     "branch steady PARAM FROM TO follows every sliding steady state (both wheels at\n"
     "the same slip s, m/s) as PARAM goes from FROM to TO (its unit), by pseudo-arclength\n"
     "continuation with step control in the log of the slip above b and the scaled\n"
     "parameter, so that a branch is followed round its turning points.  It prints the\n"
     "special points, located along the branch to about 1e-9 of the range: folds\n"
     "(saddle-nodes: dF/ds of the balance F = (u/2)(M0 + Km u s/r) - r Q tau(s)\n"
     "vanishes, the branch turns back and a real eigenvalue crosses zero) and Hopf\n"
     "points (a complex pair of eigenvalues crosses Re = 0: its frequency in Hz and the\n"
     "critical eigenvector); then each branch as a compact table (PARAM, slip, wheel\n"
     "rate w in rad/s, the largest real part in 1/s, the frequency of that mode in Hz,\n"
     "the verdict), and where the stuck state (s = 0, exact law, while (u/2)|M0| <= r Q\n"
     "tau0) exists in the range.  Branches end where the slip reaches b (the flat zone\n"
     "and the stuck state are not followed).  PARAM: a vehicle, motor or friction\n"
     "parameter (not the choice friction).\n"
     "\n"
     "branch hopf PARAM1 PARAM2 FROM2 TO2 N2 continues the steady states in PARAM1 on\n"
     "N2 evenly spaced values of PARAM2 and prints every Hopf point and fold there;\n"
     "then (N2 > 1) the Hopf and fold conditions are themselves continued in (PARAM1,\n"
     "PARAM2) from those points, so the stability boundary is a computed curve, not a\n"
     "staircase: each curve's range, frequencies and ends (the range, or a\n"
     "Bogdanov-Takens point where a Hopf pair turns real), and the largest difference\n"
     "between a row's point and its curve.  Ctrl-C stops either.\n"
     "branch cycle PARAM TO continues a limit cycle (`from`; from the Hopf point the\n"
     "branch runs away from it first) towards TO, by\n"
     "pseudo-arclength continuation of its Poincare map with step control.  Each point\n"
     "is a periodic orbit: period (s), range of w1 (rad/s), axle torque range (Nm), the\n"
     "largest free Floquet multiplier and the verdict, the stick entries of each wheel\n"
     "a period.  Located between points: folds of cycles (the branch turns back), a\n"
     "real multiplier at +1 or -1 (period doubling), a complex pair on the unit circle\n"
     "(Neimark-Sacker), and changes of the event sequence (a stick phase appears or\n"
     "vanishes; where the wheels' modes on the section change, the same cycle is\n"
     "shot with the new modes and the branch goes on).  The branch ends at TO, after\n"
     "`points`, or where it is lost (said why); plot branch draws it with the\n"
     "last steady branch in the same parameter.  Ctrl-C stops it, keeping what is\n"
     "done.  The special points are labelled as AUTO and MatCont do (LPC1, PD1, NS1,\n"
     "BP1); each change of the event sequence is named from cycles shot directly\n"
     "on both sides of it: GR grazing of zero slip, CS crossing-, GS grazing-, SW\n"
     "switching-, AS adding-sliding (sliding: a stuck wheel), EV other, with the\n"
     "largest multiplier on both sides, whether it jumps and the stability.\n"
     "switch LABEL starts at a special point of the last branch of cycles instead:\n"
     "at PD1 the period-doubled cycle (twice the returns, shot off the point along\n"
     "the eigenvector of the multiplier -1), at BP1 the other branch's cycle.\n"
     "\n"
     "branch lpc|ns|pd PARAM1 PARAM2 FROM2 TO2 continues a fold of cycles (lpc), a\n"
     "Neimark-Sacker point (ns) or a period doubling (pd) of the last branch of cycles\n"
     "(in PARAM1) in the two parameters, over PARAM2 from FROM2 to TO2, as a curve:\n"
     "Newton with pseudo-arclength on the section map, the fixed point and the\n"
     "multiplier condition (+1 or -1 of a bordered system, a complex pair on the unit\n"
     "circle with its angle).  Each point: PARAM2, PARAM1, the period, the critical\n"
     "multiplier, the stick entries.  Named along it: a 1:1 resonance where a\n"
     "Neimark-Sacker curve ends on a fold curve (R1), 1:2 (R2), 1:3, 1:4, a fold with\n"
     "another multiplier on the unit circle (LPNS, LPPD), where the cycle shrinks onto\n"
     "the steady state's Hopf curve (GH), and where the event sequence changes (EV: the\n"
     "curve goes on).  A start that is no such bifurcation is refused.  plot map draws\n"
     "the curves.\n"
     "\n"
     "branch onset PARAM1 PARAM2 FROM2 TO2 N2 gives the onset of stick-slip in PARAM1\n"
     "(M0) as curves over N2 values of PARAM2 (Km): on each, the Hopf point of the\n"
     "steady state and its criticality, and the branch of cycles born there,\n"
     "continued (as branch cycle) until it is back 5% above the Hopf point; on it the\n"
     "lowest PARAM1 of a stable cycle (a Neimark-Sacker point, a fold, or the Hopf\n"
     "point itself when the small cycle is stable), the lowest stable cycle that\n"
     "sticks, the lowest fold of cycles, and the hysteresis band Hopf - stable onset,\n"
     "where stable rolling and stable stick-slip coexist.  Each value is located on\n"
     "its own branch, not read off a grid; the rows run on both cores; the Hopf curve\n"
     "is continued in (PARAM1, PARAM2) besides.  plot onset draws the\n"
     "curves with the tangent construction's M0; plot map draws them over a map.\n"
     "\n"
     "On a drive description (drive load) PARAM is one of its parameters (axle.c, M0)\n"
     "and the steady states are equilibria's at N values (points N, default 101):\n"
     "branch steady PARAM FROM TO [points N] prints the states at each value, the\n"
     "changes of stability (a state followed by its parts and nearest slips, the\n"
     "crossing bisected to 1e-10 relative: a Hopf point with its frequency, or a real\n"
     "eigenvalue) and where the number of states changes (a fold, the stuck state's\n"
     "bound); branch hopf PARAM1 PARAM2 FROM2 TO2 N2 [in FROM1 TO1] [points N] those\n"
     "changes in PARAM1 on each value of PARAM2 (FROM2 = TO2 with N2 = 1: one value).\n"
     "branch cycle PARAM [FROM] TO [from hopf] [points N] [to FILE] continues the\n"
     "description's cycle (the one limitcycle finds from the rolling state at the\n"
     "current values, or at PARAM = FROM; from hopf: the small cycle at the lowest\n"
     "Hopf point in half to twice PARAM's value) by the same continuation as the\n"
     "paper's, the system rebuilt at each value: multipliers with the saltation\n"
     "matrices, stability, folds (LPC), period doubling, Neimark-Sacker and the\n"
     "changes of the event sequence, each named (GR, CS, GS, SW, AS) from cycles\n"
     "shot on both sides; as NAME keeps it.  branch lpc|ns|pd PARAM1 PARAM2 FROM2 TO2\n"
     "continues its fold, Neimark-Sacker point or period doubling in two of the\n"
     "description's parameters as on the paper's drive (a drive of three inertias\n"
     "so far; no switch, no stop F,B replay).\n"
     "branch onset PARAM1 PARAM2 FROM2 TO2 N2 [in FROM1 TO1] [margin F] gives the\n"
     "onset table on the description: each row's Hopf point, the branch from it,\n"
     "the lowest stable stick-slip cycle, the fold and the band (no probes by\n"
     "transients, no curves, no file yet).\n"
     "Example:\n"
     "  branch steady M0 10000 20000\n"
     "  branch hopf M0 Km -20000 -5000 4\n"
     "  set Km -5000; branch steady M0 13000 15000 to branch.csv\n"
     "  set M0 17000; limitcycle; branch cycle M0 14500\n"
     "  set M0 15100; branch cycle M0 16000 from hopf; branch ns M0 Km -14000 -4000\n"
     "  branch onset M0 Km -10000 -9500 2 to onset.csv\n"
     "  drive load paper-damped; branch hopf M0 c1 325 325 1 in 14000 16500\n"
     "  drive load paper-damped; branch cycle M0 15300 15600\n"
     "  drive load paper-damped; branch cycle axle.c 325 0 points 12\n"
     "  drive load paper-damped; branch onset M0 axle.c 0 650 2 in 14000 17000\n",
     cmd_branch, branch_subs, CMD_ARG_NONE, branch_syntax},
    {NULL, NULL, NULL, NULL, NULL, NULL, 0, NULL}};

const cmd_family cmd_family_branch = {"branch", "Continuation", cmds};

/* ---- The result it keeps (cmd_results.h) -------------------------------------- */

static void steady_free(void *value) { ss_branches_free(&((cmd_res_branch_steady *)value)->b); }

static const char *const steady_plots[] = {"branch", NULL};
static const ss_params *steady_params(const void *value) {
  return &((const cmd_res_branch_steady *)value)->p;
}

static void steady_describe(const void *value, ss_sbuf *sb) {
  const ss_branches *B = &((const cmd_res_branch_steady *)value)->b;
  size_t n = 0;
  for (int i = 0; i < B->nb; i++) n += B->b[i].n;
  ss_sb_printf(sb, "steady states in %s, %d branch%s, %zu points, %d special", B->param->name,
               B->nb, B->nb == 1 ? "" : "es", n, B->nsp);
}

static size_t steady_bytes(const void *value) {
  const ss_branches *B = &((const cmd_res_branch_steady *)value)->b;
  size_t b = sizeof(cmd_res_branch_steady);
  for (int i = 0; i < B->nb; i++) b += B->b[i].n * sizeof(ss_branch_point);
  return b;
}

/* export FILE.csv of NAME: what `to FILE.csv` writes */
static int steady_write(FILE *f, const cmd_result *r) {
  return ss_fmt_write_steady(f, SS_FMT_CSV, &((const cmd_res_branch_steady *)r->value)->b);
}

const cmd_result_kind cmd_kind_branch_steady = {
    .name = "branch-steady", .size = sizeof(cmd_res_branch_steady), .max = 1, .free = steady_free,
    .plots = steady_plots, .params = steady_params, .describe = steady_describe,
    .bytes = steady_bytes, .write = steady_write};
