/* Coexisting attractors (stickslip/attractor.h): `basin`, which maps the
 * attractors that a grid of start states over two coordinates reaches, and
 * the attractor's cells, CSV and JSON that `sweep ... follow` (cmd_follow.c)
 * shares.  Output as in the analysis family: tables with units, `to
 * FILE.csv` or `to FILE.json` written atomically, remembered for `save`, kept
 * for `plot basin` and the report. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_analysis.h"
#include "cmd_attcells.h"
#include "cmd_args.h"
#include "cmd.h"
#include "cmd_emit.h"
#include "cmd_results.h"

/* One attractor as table cells: kind, period, w1 range, Mshaft range, |mu|, note. */
void cmd_att_cells(const ss_attractor *a, char v[6][64]) {
  snprintf(v[0], 64, "%s", ss_fmt_attractor_kind_name(a->kind));
  if (a->kind == SS_ATT_CYCLE) snprintf(v[1], 64, "%.6g", a->period);
  else snprintf(v[1], 64, "-");
  if (isfinite(a->w1_min)) snprintf(v[2], 64, "%.4f..%.4f", a->w1_min, a->w1_max);
  else snprintf(v[2], 64, "-");
  if (isfinite(a->Mshaft_min)) snprintf(v[3], 64, "%.0f", a->Mshaft_max - a->Mshaft_min);
  else snprintf(v[3], 64, "-");
  if (a->kind == SS_ATT_CYCLE) snprintf(v[4], 64, "%.4f", a->mu_max);
  else snprintf(v[4], 64, "-");
  if (a->kind == SS_ATT_STEADY)
    snprintf(v[5], 64, a->eq_kind == SS_EQ_STUCK ? "stuck" : "slip %.4g m/s", a->slip);
  else if (a->kind == SS_ATT_CYCLE)
    snprintf(v[5], 64, "%.2f Hz, sticks %d/%d", a->freq, a->nstick[0], a->nstick[1]);
  else if (a->kind == SS_ATT_IRREGULAR && isfinite(a->lyapunov))
    snprintf(v[5], 64, "Lyapunov %+.2f 1/s", a->lyapunov);
  else if (a->kind == SS_ATT_IRREGULAR && isfinite(a->unstable_period))
    snprintf(v[5], 64, "near an unstable %.4g s cycle", a->unstable_period);
  else if (a->kind == SS_ATT_FAILED)
    snprintf(v[5], 64, "%.60s", a->msg);
  else
    v[5][0] = 0;
}

/* ---- basin ------------------------------------------------------------------------ */

static int run_basin(const void *sp, void *r, ss_error *e) { return ss_basin_run(sp, r, e); }

FMT_WRITERS(write_basin, ss_fmt_write_basin, ss_fmt_basin)

static const char *const coord_choices[] = {"w1", "w2", "wr", "twist", "rtwist", NULL};
static const char *const around_choices[] = {"initial", "steady", "cycle", NULL};

static int arg_coord(cmd_session *s, char **argv, int i, int *c) {
  *c = ss_basin_coord_find(argv[i]);
  if (*c < 0)
    return cmd_fail(s, i, "unknown coordinate '%s': accepted w1, w2, wr (rad/s), twist (axle, "
                          "phi2 - phi1, rad), rtwist (motor shaft, phir - u phi2, rad)", argv[i]);
  return CMD_OK;
}

/* The map's character for category k. */
static char cat_char(int k) {
  static const char ch[] = "0123456789abcdefghijklmnopqrstuvwxyz";
  return k < 0 ? '.' : k < (int)sizeof ch - 1 ? ch[k] : '+';
}

/* A description's coordinate at word i: an inertia's rate w.NAME or an
 * elastic link's twist LINK.twist (the series' names). */
static int arg_coord_drive(cmd_session *s, char **argv, int i, ss_basin_sysc *c) {
  ss_quantity *q = calloc(SS_ORBIT_QTY_MAX, sizeof *q);
  if (!q) return cmd_fail(s, -1, "out of memory");
  int n = cmd_drive_quantities(s, q, SS_ORBIT_QTY_MAX), found = 0;
  ss_sbuf names = SS_SBUF_INIT;
  for (int k = 0; k < n; k++) {
    if (q[k].kind != SS_QTY_RATE && q[k].kind != SS_QTY_TWIST) continue;
    ss_sb_printf(&names, "%s%s", names.len ? ", " : "", q[k].name);
    if (found || strcmp(q[k].name, argv[i]) != 0) continue;
    found = 1;
    c->kind = q[k].kind == SS_QTY_RATE ? SS_BSC_RATE : SS_BSC_TWIST;
    c->idx = q[k].idx;
    c->g = q[k].g;
    snprintf(c->name, sizeof c->name, "%s", q[k].name);
  }
  int rc = CMD_OK;
  if (!found)
    rc = cmd_fail(s, i, "unknown coordinate '%s' of drive %s: accepted the inertias' rates and "
                  "the shafts' and gear stages' twists, %s", argv[i], cmd_drive_desc(s)->name,
                  ss_sb_str(&names));
  ss_sb_free(&names);
  free(q);
  return rc;
}

/* The quantities a description's attractors report: the rate of the first
 * contact's inertia and the torque of the first elastic link. */
static void drive_quantities(cmd_session *s, ss_basin_spec *sp) {
  const ss_drive *d = cmd_drive_desc(s);
  ss_quantity *q = calloc(SS_ORBIT_QTY_MAX, sizeof *q);
  sp->qty[0].kind = sp->qty[1].kind = -1;
  if (!q) return;
  int n = cmd_drive_quantities(s, q, SS_ORBIT_QTY_MAX);
  char want[80];
  snprintf(want, sizeof want, "w.%s", d->n_contacts ? d->inertia[d->contact[0].node].name : "");
  for (int k = 0; k < n; k++) {
    int slot = q[k].kind == SS_QTY_RATE && strcmp(q[k].name, want) == 0 ? 0
               : q[k].kind == SS_QTY_TORQUE ? 1 : -1;
    if (slot < 0 || sp->qty[slot].kind >= 0) continue;
    sp->qty[slot] = q[k];
    snprintf(sp->qname[slot], sizeof sp->qname[slot], "%s", q[k].name);
    snprintf(sp->qunit[slot], sizeof sp->qunit[slot], "%s", q[k].unit);
  }
  free(q);
  for (int k = 0; k < 2; k++) sp->qty[k].name = sp->qname[k], sp->qty[k].unit = sp->qunit[k];
}

/* `around initial|steady|cycle` at words i, i + 1; *label: the cycle's. */
static int opt_around(cmd_session *s, int argc, char **argv, int i, ss_basin_spec *sp,
                      const char **label) {
  if (cmd_need_value(s, argc, argv, i, "initial, steady or cycle")) return CMD_ERR;
  if (strcmp(argv[i + 1], "initial") == 0) sp->base_state = SS_BASE_INITIAL;
  else if (strcmp(argv[i + 1], "steady") == 0) sp->base_state = SS_BASE_STEADY;
  else if (strcmp(argv[i + 1], "cycle") == 0 && sp->sys) {
    return cmd_fail(s, i + 1, "around cycle: on drive %s limitcycle keeps no cycle yet; "
                    "accepted initial (the rolling state) or steady (the stable steady state)",
                    sp->drive);
  } else if (strcmp(argv[i + 1], "cycle") == 0) {
    const cmd_result *cr = cmd_result_last(s, &cmd_kind_cycle);
    const cmd_res_cycle *c = cr ? cr->value : NULL;
    if (!c || c->orb.verdict != SS_ORBIT_CYCLE)
      return cmd_fail(s, i + 1, "around cycle needs a limit cycle: use limitcycle first");
    sp->base_state = SS_BASE_GIVEN;
    memcpy(sp->given, c->orb.x0.y, sizeof sp->given);
    *label = cr->name;
  } else
    return cmd_fail(s, i + 1, "around '%s': accepted initial (eq 19 and the initial-state "
                              "parameters), steady (the stable steady state) or cycle (the "
                              "last limit cycle's section state)", argv[i + 1]);
  return CMD_OK;
}

/* `shard K/N` at words i, i + 1: the 0-based part and the count. */
static int opt_shard(cmd_session *s, int argc, char **argv, int i, ss_basin_spec *sp) {
  if (cmd_need_value(s, argc, argv, i, "K/N")) return CMD_ERR;
  return cmd_arg_shard(s, argv, i + 1, &sp->shard_k, &sp->shard_n);
}

/* The grid C1 FROM1 TO1 N1 C2 FROM2 TO2 N2 at words 1 .. 8. */
static int parse_grid(cmd_session *s, char **argv, ss_basin_spec *sp) {
  long n1 = 0, n2 = 0;
  if (sp->sys) {
    if (arg_coord_drive(s, argv, 1, &sp->sc[0]) || arg_coord_drive(s, argv, 5, &sp->sc[1]))
      return CMD_ERR;
    if (strcmp(argv[1], argv[5]) == 0)
      return cmd_fail(s, 5, "%s is already the first coordinate", argv[5]);
    if (sp->sc[0].kind == sp->sc[1].kind && sp->sc[0].idx == sp->sc[1].idx)
      return cmd_fail(s, 5, "%s turns with %s (a rigid gear joins them: one coordinate); name "
                      "another inertia's rate or a twist", argv[5], argv[1]);
  }
  if ((!sp->sys && arg_coord(s, argv, 1, &sp->c1)) || cmd_arg_double(s, argv, 2, "FROM1", &sp->from1) ||
      cmd_arg_double(s, argv, 3, "TO1", &sp->to1) ||
      cmd_arg_whole(s, argv, 4, "N1 (points)", 1, 10000, &n1) ||
      (!sp->sys && arg_coord(s, argv, 5, &sp->c2)) ||
      cmd_arg_double(s, argv, 6, "FROM2", &sp->from2) ||
      cmd_arg_double(s, argv, 7, "TO2", &sp->to2) ||
      cmd_arg_whole(s, argv, 8, "N2 (points)", 1, 10000, &n2))
    return CMD_ERR;
  if (!sp->sys && sp->c1 == sp->c2)
    return cmd_fail(s, 5, "%s is already the first coordinate", argv[5]);
  if (n1 * n2 > 100000)
    return cmd_fail(s, 8, "%ld x %ld points: at most 100000 in one basin; split it with shard K/N",
                    n1, n2);
  sp->n1 = (int)n1, sp->n2 = (int)n2;
  return CMD_OK;
}

/* basin's options: the parser below, completion, help and the reference. */
static const cmd_opt basin_opts[] = {
    {"as", "text", NULL, "NAME", "keeps the basin under NAME until drop NAME (show results; plot "
     "basin of NAME)", NULL, 0, 0, 0},
    {"around", "choice", around_choices, NULL,
     "where the coordinates not on the grid come from: the initial state (eq 19 and the "
     "initial-state parameters; the default), the stable steady state, or the section state "
     "of the last limit cycle (limitcycle first)", NULL, 0, 0, 0},
    CMD_OPT_TRANSIENT("the transient each point runs before its orbit is searched (default 5 s)"),
    CMD_OPT_THREADS,
    CMD_OPT_SHARD("only part K of N of the grid points (grid order, C1 fastest); categories "
                  "are those of the part"),
    {"points", "text", NULL, "LIST",
     "only the grid points of LIST (indices, C1 fastest, and ranges: 0-57,59): the others are "
     "left as Ctrl-C leaves them; save writes an interrupted basin so, to replay the points it "
     "computed", NULL, 0, 0, 0},
    CMD_OPT_TO(".csv: one row per point (index, i1, i2, C1, C2, category, label, attractor, "
               "period [s], freq [Hz], w1 and Mshaft min/max, mu_max, sticks, slip, lyapunov, "
               "unstable_period, message); .json: the grid, the base state (th1 th2 thr z1 z2 "
               "zr: angles and rates relative to rolling, model.h), the categories and every "
               "point.  On a description the columns take its series' names (w.INERTIA_min, "
               "LINK.M_max), steady gives the steady states' numbers (1+3) and sticks each "
               "contact's stick entries (1/1); the JSON names the drive, and its base state "
               "is the coordinates' angles, then their rates relative to rolling"),
    CMD_OPT_END};

/* `points LIST` at word i (cmd_arg_points) for the basin's shard. */
static int opt_points(cmd_session *s, char **argv, int i, const ss_basin_spec *sp,
                      unsigned char **mask) {
  size_t total = (size_t)sp->n1 * (size_t)sp->n2, first, count;
  ss_sweep_shard_range(total, sp->shard_k, sp->shard_n, &first, &count);
  return cmd_arg_points(s, argv, i, first, count, sp->shard_n > 1 ? "shard" : "grid", mask);
}

/* The grid and the options after it. */
static int parse_basin(cmd_session *s, int argc, char **argv, ss_basin_spec *sp, out_file *of,
                       const char **around_label, unsigned char **mask) {
  if (parse_grid(s, argv, sp)) return CMD_ERR;
  long threads = 0;
  int points_i = 0;
  for (int i = 9; i < argc; i++) {
    const char *w = argv[i];
    int rc = CMD_OK;
    if (strcmp(w, "around") == 0) {
      rc = opt_around(s, argc, argv, i++, sp, around_label);
    } else if (strcmp(w, "transient") == 0) {
      rc = cmd_opt_transient(s, argc, argv, i++, &sp->att.t_transient);
    } else if (strcmp(w, "threads") == 0) {
      rc = cmd_opt_threads(s, argc, argv, i++, 1024, &threads);
    } else if (strcmp(w, "shard") == 0) {
      rc = opt_shard(s, argc, argv, i++, sp);
    } else if (strcmp(w, "points") == 0) {
      rc = cmd_need_value(s, argc, argv, i, "the grid points LIST");
      points_i = i++;
    } else if (strcmp(w, "to") == 0) {
      int k = cmd_take_to(s, argc, argv, i, of);
      if (k < 0) return CMD_ERR;
      i += k - 1;
    } else {
      return opt_unknown(s, argv, i, basin_opts, NULL);
    }
    if (rc) return rc;
  }
  sp->threads = (int)threads;
  if (points_i && opt_points(s, argv, points_i, sp, mask)) return CMD_ERR;
  sp->only = *mask;
  return CMD_OK;
}

/* The categories and (one part, N1 <= 200) the character map. */
/* A description's attractor as table cells (cmd_att_cells' columns): the
 * steady states by equilibria's numbers, a cycle's stick entries per
 * contact. */
static void att_cells_drive(const ss_attractor *a, char v[6][64]) {
  cmd_att_cells(a, v);
  if (a->kind == SS_ATT_STEADY) {
    char set[48] = "";
    for (int i = 0; i < 32; i++)
      if (a->eq_set & (1u << i)) {
        size_t l = strlen(set);
        snprintf(set + l, sizeof set - l, "%s#%d", l ? "+" : "", i + 1);
      }
    snprintf(v[5], 64, "%s%s", set, a->eq_kind == SS_EQ_STUCK ? ", stuck" : "");
  } else if (a->kind == SS_ATT_CYCLE) {
    int l = snprintf(v[5], 64, "%.2f Hz, sticks ", a->freq);
    for (int c = 0; c < a->nc && l < 60; c++)
      l += snprintf(v[5] + l, (size_t)(64 - l), "%s%d", c ? "/" : "", a->nstick_c[c]);
  }
}

void cmd_basin_print(cmd_session *s, const ss_basin_spec *sp, const ss_basin_result *r,
                     const char *around_label) {
  const char *n1s = ss_basin_spec_name(sp, 1), *n2s = ss_basin_spec_name(sp, 2);
  char a[40];
  char from_what[128];
  if (sp->base_state == SS_BASE_GIVEN)
    snprintf(from_what, sizeof from_what, "the section state of the limit cycle %s", around_label);
  else
    snprintf(from_what, sizeof from_what, "%s",
             sp->base_state == SS_BASE_STEADY ? "the stable steady state" : "the initial state");
  if (sp->sys)
    cmd_say(s, 0, "Basins on drive %s over %s = %g .. %g %s (%d) and %s = %g .. %g %s (%d); the "
                  "other coordinates from %s; steady states numbered as equilibria lists them",
            sp->drive, n1s, sp->from1, sp->to1, ss_basin_spec_unit(sp, 1), sp->n1, n2s,
            sp->from2, sp->to2, ss_basin_spec_unit(sp, 2), sp->n2,
            sp->base_state == SS_BASE_STEADY ? "the stable steady state" : "the rolling state");
  else
    cmd_say(s, 0, "Basins over %s = %g .. %g %s (%d) and %s = %g .. %g %s (%d); the other "
                  "coordinates from %s; M0 = %s Nm",
            n1s, sp->from1, sp->to1, ss_basin_coord_unit(sp->c1), sp->n1, n2s, sp->from2,
            sp->to2, ss_basin_coord_unit(sp->c2), sp->n2, from_what,
            cmd_fmt(sp->base.M0, a, sizeof a));
  if (sp->shard_n > 1)
    fprintf(s->out, "  part %d of %d: points %zu .. %zu of %zu\n", sp->shard_k + 1, sp->shard_n,
            r->first, r->first + r->count - 1, r->total);
  char qh[2][72];
  snprintf(qh[0], sizeof qh[0], "%s", sp->sys ? sp->qname[0] : "w1");
  snprintf(qh[1], sizeof qh[1], "d%s", sp->sys ? sp->qname[1] : "Mshaft");
  const char *head[] = {"id", "attractor", "period", qh[0], qh[1], "|mu|", "points", "note"};
  const char *unit[] = {"", "", "s", "rad/s", "Nm", "", "", ""};
  cmd_table t;
  cmd_table_init(&t, 8, head, unit, "rlrrrrrl");
  for (int k = 0; k < r->ncat; k++) {
    char v[6][64], id[8], cnt[40];
    if (sp->sys) att_cells_drive(&r->cats[k].a, v);
    else cmd_att_cells(&r->cats[k].a, v);
    snprintf(id, sizeof id, "%c", cat_char(k));
    snprintf(cnt, sizeof cnt, "%zu (%.0f%%)", r->cats[k].count,
             r->done ? 100.0 * (double)r->cats[k].count / (double)r->done : 0.0);
    const char *row[] = {id, v[0], v[1], v[2], v[3], v[4], cnt, v[5]};
    cmd_table_row(&t, row);
  }
  cmd_table_show(s, &t, 2);
  cmd_table_free(&t);
  /* the character map: rows of C2 from the top (largest) down */
  if (sp->shard_n == 1 && sp->n1 <= 200) {
    fprintf(s->out, "  %s (rows, top = %g %s) against %s (columns, %g .. %g %s):\n", n2s,
            sp->to2, ss_basin_spec_unit(sp, 2), n1s, sp->from1, sp->to1,
            ss_basin_spec_unit(sp, 1));
    for (int j = sp->n2 - 1; j >= 0; j--) {
      fprintf(s->out, "  %10.5g  ", ss_basin_value(sp, 2, j));
      for (int i = 0; i < sp->n1; i++) fputc(cat_char(r->cat[(size_t)j * sp->n1 + i]), s->out);
      fputc('\n', s->out);
    }
  }
}

static int cmd_basin(cmd_session *s, int argc, char **argv) {
  if (argc < 9)
    return cmd_check_argc(s, argc, argv, 8, -1, "C1 FROM1 TO1 N1 C2 FROM2 TO2 N2");
  ss_basin_spec sp;
  ss_basin_spec_default(&sp);
  sp.base = s->p;
  if (s->drv) {
    const ss_drive *d;
    ss_error e0 = {0, ""};
    if (cmd_drive_system(s, &sp.sys, &d, &e0)) return cmd_fail(s, -1, "%s", e0.msg);
    if (ss_system_need_constant(sp.sys, "basin", &e0)) return cmd_fail(s, -1, "%s", e0.msg);
    snprintf(sp.drive, sizeof sp.drive, "%s", d->name);
    drive_quantities(s, &sp);
  }
  out_file of = {0};
  const char *around_label = NULL;
  unsigned char *mask = NULL;
  char *av[CMD_ARGS_MAX + 1];
  const char *name;
  int ac = cmd_strip_as(s, argc, argv, 1, &cmd_kind_basin, &name, av);
  if (ac < 0) return CMD_ERR;
  if (parse_basin(s, ac, av, &sp, &of, &around_label, &mask)) {
    free(mask);
    return CMD_ERR;
  }
  cmd_results *res = cmd_results_get(s);
  if (!res) {
    free(mask);
    return cmd_fail(s, -1, "out of memory");
  }
  ss_basin_result r;
  ss_error e = {0, ""};
  double wall;
  int rc = cmd_run_progress(s, "basin", &sp.progress, &sp.user, &sp.stop, run_basin, &sp, &r, &e,
                            &wall);
  free(mask);
  sp.only = NULL; /* the result says which points were computed */
  if (rc && rc != SS_EINTR) {
    ss_basin_result_free(&r);
    return cmd_fail(s, -1, "%s", e.msg);
  }
  cmd_basin_print(s, &sp, &r, around_label);
  char *command = cmd_shard_command(argc, argv, 9); /* what merge checks */
  ss_fmt_basin fx = {&sp, &r, command, cmd_build_id()};
  int out_rc = cmd_run_output(s, rc, wall, &of, write_basin_csv, write_basin_json, &fx);
  free(command);
  cmd_res_basin v = {sp, r};
  v.spec.progress = NULL, v.spec.user = NULL, v.spec.stop = NULL;
  v.spec.sys = r.sys; /* the result's own copy: the session's changes with set */
  for (int k = 0; k < 2; k++) /* they pointed into sp; the kept spec has qname, qunit */
    v.spec.qty[k].name = v.spec.qty[k].unit = NULL;
  return cmd_run_end_as(s, rc, out_rc, &e, &cmd_kind_basin, &v, argc, argv, name);
}

static const cmd_syntax basin_syntax[] = {
    {NULL, "coord num num num coord num num num", coord_choices, basin_opts},
    {NULL, NULL, NULL, NULL}};

static const cmd_def cmds[] = {
    {"basin",
     "basin C1 FROM1 TO1 N1 C2 FROM2 TO2 N2 [around initial|steady|cycle] [transient T] [threads K] "
     "[shard K/N] [points LIST] [as NAME] [to FILE.csv|FILE.json]",
     "which start states reach which attractor (basins of attraction)",
     "Maps the attractors that start states on an N1 x N2 grid of two coordinates\n"
     "reach, at the current parameters.  Coordinates: w1, w2, wr (the wheels' and the\n"
     "rotor's rates, rad/s), twist (the axle's, phi2 - phi1, rad), rtwist (the motor\n"
     "shaft's, phir - u phi2, rad).  The others come from the state `around` names.\n"
     "Each point runs a transient, then searches a periodic orbit by shooting from its end: a stable\n"
     "cycle is the attractor, named by its period and w1 range; a decaying motion is\n"
     "the steady state it settles to; an unstable cycle, a stable one the motion is\n"
     "not on (w1's extremes over 3 periods off the cycle's by more than 0.05 rad/s)\n"
     "or a motion without a positive Lyapunov exponent lets the transient go on\n"
     "(twice more) before the motion is called irregular (unsettled when w1 varies\n"
     "by less than 0.05 rad/s, e.g. just past a Hopf point).  Attractors that agree (period to 1e-3, w1's\n"
     "extremes to 0.02 rad/s; steady states by slip) are one category; categories are\n"
     "numbered steady states first (by slip), then cycles by period, irregular,\n"
     "unsettled, failed.  Prints the categories with their share of the grid and a character map\n"
     "(rows C2, top the largest; columns C1; each character a category's id).\n"
     "plot basin to FILE draws the map with a legend of the categories.  Ctrl-C stops\n"
     "and keeps the points done.\n"
     "On a drive description (drive load) the coordinates are its series' names:\n"
     "w.INERTIA, an inertia's rate (rad/s; two inertias a rigid gear joins are one\n"
     "coordinate), and LINK.twist, a shaft's or gear stage's twist (rad; two twists are\n"
     "set together by the least change of the angles, every other link's twist kept).\n"
     "around initial is the rolling state, around steady the stable sliding steady\n"
     "state (each part's of largest slip).  Steady states are named by their number\n"
     "in equilibria's list (#1; #1+#3 for parts that nothing couples), cycles by\n"
     "period and the range of the first contact's inertia's rate; the table's\n"
     "torque column is the first shaft's.  The slip controller (control slip, or a\n"
     "converter's control = slip) and a moving vehicle are refused by name: their\n"
     "states are in no steady state or cycle these analyses find.\n"
     "Example:\n"
     "  set M0 15000; basin twist -3e-3 5e-3 3 w1 2.8 3.4 2 around steady transient 1\n"
     "  limitcycle; basin twist -3e-3 5e-3 5 w1 2.6 3.8 3 around cycle to basin.csv\n"
     "  drive load paper-damped; basin w.wheel1 0 3 2 axle.twist 0 4e-3 2 transient 1\n",
     cmd_basin, NULL, CMD_ARG_NONE, basin_syntax},
    {NULL, NULL, NULL, NULL, NULL, NULL, 0, NULL}};

const cmd_family cmd_family_basin = {"basin", "Attractors", cmds};

/* ---- The result it keeps (cmd_results.h) -------------------------------------- */

static void basin_free(void *value) { ss_basin_result_free(&((cmd_res_basin *)value)->r); }

/* save: a partial basin as the points it computed (points LIST) */
static int basin_save(const void *value, char *words, size_t size) {
  const ss_basin_result *r = &((const cmd_res_basin *)value)->r;
  if (!r->partial) return 0;
  unsigned char *done = malloc(r->count ? r->count : 1);
  if (!done) return -1;
  for (size_t i = 0; i < r->count; i++) done[i] = r->cat[i] >= 0;
  int rc = cmd_points_words(done, r->first, r->count, words, size);
  free(done);
  return rc;
}

static const char *const basin_plots[] = {"basin", NULL};
static const ss_params *basin_params(const void *value) {
  return &((const cmd_res_basin *)value)->spec.base;
}

static void basin_describe(const void *value, ss_sbuf *sb) {
  const cmd_res_basin *v = value;
  ss_sb_printf(sb, "basin, %zu points%s", v->r.count, v->r.partial ? " (partial)" : "");
}

static int basin_write(FILE *f, const cmd_result *r) {
  const cmd_res_basin *v = r->value;
  ss_fmt_basin x = {&v->spec, &v->r, NULL, NULL};
  return ss_fmt_write_basin(f, SS_FMT_CSV, &x);
}

const cmd_result_kind cmd_kind_basin = {
    .name = "basin", .size = sizeof(cmd_res_basin), .max = 1, .free = basin_free,
    .plots = basin_plots, .save = basin_save, .params = basin_params, .describe = basin_describe,
    .write = basin_write};
