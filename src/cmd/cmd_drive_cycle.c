/* The branches of cycles on a drive description (drive load NAME|FILE):
 * `branch cycle PARAM [FROM] TO [from hopf] [points N] [to FILE]` continues
 * the description's cycle (the one limitcycle finds at the current values,
 * or at FROM, or the small cycle at the Hopf point) in any of its
 * parameters (ss_sys_cycle_continue, the paper's continuation on the
 * description's system), and `branch onset PARAM1 PARAM2 FROM2 TO2 N2 [in
 * FROM1 TO1]` gives the onset table (Hopf point, stable stick-slip from, the
 * coexistence band) over PARAM2 (ss_sys_onset_at).  The library does the
 * work; this file parses and prints. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "cmd_args.h"
#include "cmd_attcells.h"
#include "cmd_results.h"
#include "stickslip/analysis.h"
#include "stickslip/attractor.h"
#include "stickslip/resultfile.h"
#include "stickslip/drive.h"
#include "stickslip/steady.h"
#include "stickslip/sweep.h"

FMT_WRITERS(write_db, ss_fmt_write_cycle_branch, ss_cycle_branch)
FMT_WRITERS(write_dc, ss_fmt_write_c2c, ss_c2c_curve)

/* ---- The branches and curves of a description kept (show results; branch lpc|ns|pd starts
 * from the last branch, or from one kept `as NAME`) --------------------------------------- */

/* A branch (dbranch) or a curve (dcurve): the solver's settings it was computed with, the
 * drive (a branch's at its start: its parameter at the start cycle's value; a curve's name),
 * where it started, and it (owned). */
typedef struct dbranch {
  ss_params p;
  ss_drive d;
  char label[96];
  ss_cycle_branch b;
} dbranch;

typedef struct dcurve {
  ss_params p;
  char drive[64], from[96];
  ss_c2c_curve c;
} dcurve;

static void dbranch_free(void *v) { ss_cycle_branch_free(&((dbranch *)v)->b); }
static void dcurve_free(void *v) { ss_c2c_free(&((dcurve *)v)->c); }
/* p first in both */
static const ss_params *dres_params(const void *v) { return (const ss_params *)v; }
static size_t dbranch_bytes(const void *v) {
  return sizeof(dbranch) + ((const dbranch *)v)->b.n * sizeof(ss_cycle_point);
}
static size_t dcurve_bytes(const void *v) {
  return sizeof(dcurve) + ((const dcurve *)v)->c.n * sizeof(ss_c2c_point);
}
static void dbranch_describe(const void *v, ss_sbuf *sb) {
  const dbranch *x = v;
  ss_sb_printf(sb, "branch of cycles of drive %s in %s from the %s, %zu points", x->d.name,
               x->b.pname, x->label, x->b.n);
}
static void dcurve_describe(const void *v, ss_sbuf *sb) {
  const dcurve *x = v;
  ss_sb_printf(sb, "%s curve of drive %s in (%s, %s) from %s, %zu points",
               ss_c2c_kind_name(x->c.kind), x->drive, x->c.p1->name, x->c.p2->name, x->from,
               x->c.n);
}
static const cmd_result_kind kind_dbranch = {
    .name = "drive branch", .size = sizeof(dbranch), .max = 1, .free = dbranch_free,
    .params = dres_params, .bytes = dbranch_bytes, .describe = dbranch_describe};
static const cmd_result_kind kind_dcurve = {
    .name = "drive curve", .size = sizeof(dcurve), .max = 3, .free = dcurve_free,
    .params = dres_params, .bytes = dcurve_bytes, .describe = dcurve_describe};

static const char *unit_of(const ss_drive *d, const char *name) {
  ss_drive_ref r;
  ss_error e = {0};
  if (ss_drive_find(d, name, &r, &e) != SS_OK) return "";
  const ss_drive_key *k = ss_drive_ref_key(d, &r);
  return k && k->unit ? k->unit : "";
}

/* x valid for parameter P of d: CMD_OK, else the failure at word argi. */
static int value_ok(cmd_session *s, const ss_drive *d, const char *P, double x, int argi) {
  ss_drive *c = malloc(sizeof *c);
  if (!c) return cmd_fail(s, -1, "out of memory");
  *c = *d;
  ss_error e = {0};
  int rc = ss_drive_set(c, P, x, &e);
  free(c);
  return rc ? cmd_fail(s, argi, "%s", e.msg) : CMD_OK;
}

static int param_ok(cmd_session *s, const ss_drive *d, char **argv, int argi) {
  ss_drive_ref r;
  ss_error e = {0};
  if (ss_drive_find(d, argv[argi], &r, &e) == SS_OK) return CMD_OK;
  return cmd_fail(s, argi, "%s is not a parameter of drive %s: %s; show lists them", argv[argi],
                  d->name, e.msg);
}

/* The lowest Hopf point in [lo, hi] of P where a steady state loses
 * stability as P increases (NaN: none). */
static double lowest_hopf(const ss_drive *d, const char *P, double lo, double hi,
                          double *freq, ss_error *e) {
  ss_sys_hopfs *H = malloc(sizeof *H);
  if (!H) return ss_error_set(e, SS_ENOMEM, "out of memory"), NAN;
  double h = NAN;
  if (ss_system_hopf(d, P, lo, hi, 101, H, e) == SS_OK)
    for (int i = 0; i < H->n; i++)
      if (!H->h[i].real && H->h[i].gains > 0 && (isnan(h) || H->h[i].x < h)) {
        h = H->h[i].x;
        if (freq) *freq = H->h[i].freq;
      }
  free(H);
  return h;
}

/* The small cycle beside the Hopf point h: *lam its value, *dir the side. */
static int small_cycle(cmd_session *s, const ss_drive *d, const char *P, double h,
                       const ss_orbit_opts *oo, ss_orbit *orb, double *lam, int *sub,
                       ss_error *e) {
  double off = -1.3e-4 * fmax(fabs(h), 1);
  int rc = SS_ENOTFOUND;
  for (int k = 0; k < 3; k++, off *= 5) {
    rc = ss_sys_orbit_from_hopf(d, P, &s->p, h, off, oo, s->stop, orb, lam, sub, e);
    if (rc != SS_ENOTFOUND) break;
  }
  return rc;
}

static void print_branch(cmd_session *s, const ss_cycle_branch *b, const char *u) {
  char hw[80], hm[80], uw[16] = "rad/s", um[16] = "Nm";
  snprintf(hw, sizeof hw, "%s", b->col_w[0] ? b->col_w : "-");
  snprintf(hm, sizeof hm, "d%s", b->col_m[0] ? b->col_m : "-");
  const char *head[] = {b->pname, "period", hw, hm, "|mu|", "verdict", "sticks"};
  const char *unit[] = {u, "s", uw, um, "", "", ""};
  cmd_table t;
  cmd_table_init(&t, 7, head, unit, "rrrrrll");
  for (size_t i = 0; i < b->n; i++) {
    const ss_cycle_point *q = &b->pt[i];
    char v[7][48];
    cmd_cycle_cells(q, "%.6g", v);
    const char *row[] = {v[0], v[1], v[2], v[3], v[4], v[5], v[6]};
    cmd_table_row(&t, row);
  }
  char note[400];
  snprintf(note, sizeof note,
           "  (%s: its range; %s: that torque's range on the cycle; |mu|: the largest free\n"
           "  Floquet multiplier, saltation matrices included; sticks: stick entries of\n"
           "  contacts 1/2 a period)\n", hw, hm);
  cmd_table_done(s, &t, note);
  if (b->nspecial) fprintf(s->out, "Special points:\n");
  for (int i = 0; i < b->nspecial; i++) {
    char lab[16];
    ss_cycle_special_label(b, i, lab, sizeof lab);
    fprintf(s->out, "  %-5s %s\n", lab, b->special[i].what);
    if (b->special[i].kind == SS_CP_EVENTS && b->special[i].nsb_what[0])
      fprintf(s->out, "        %s\n", b->special[i].nsb_what);
  }
}

int cmd_drive_branch_cycle(cmd_session *s, int argc, char **argv) {
  const char *usage = "branch cycle PARAM [FROM] TO [from hopf] [points N] [to FILE]";
  const ss_drive *d0 = cmd_drive_desc(s);
  if (argc < 4)
    return cmd_fail(s, argc - 1, "missing %s; usage: %s", argc < 3 ? "PARAM" : "TO", usage);
  if (param_ok(s, d0, argv, 2)) return CMD_ERR;
  const char *P = argv[2], *u = unit_of(d0, P);
  ss_error e = {0, ""};
  double from = ss_drive_get(d0, P, &e), to = NAN;
  int i = 4, from_given = 0;
  if (cmd_arg_double(s, argv, 3, "TO", &to)) return CMD_ERR;
  if (argc > 4) {
    char *end;
    double x = strtod(argv[4], &end);
    if (end != argv[4] && !*end) {
      from = to, to = x, from_given = 1, i = 5;
      if (!isfinite(to)) return cmd_fail(s, 4, "TO '%s': expected a finite number", argv[4]);
    }
  }
  ss_cycle_branch_opts bo;
  ss_cycle_branch_opts_default(&bo);
  int hopf = 0;
  out_file of = {0};
  const char *name = NULL;
  for (; i < argc; i++) {
    if (strcmp(argv[i], "as") == 0) {
      if (cmd_take_as(s, argc, argv, i, &kind_dbranch, &name) < 0) return CMD_ERR;
      i++;
    } else if (strcmp(argv[i], "switch") == 0 || strcmp(argv[i], "names") == 0) {
      return cmd_fail(s, i, "%s: on a description %s is the paper's drive's so far (drive load "
                      "paper); a description's branch names its changes of the event sequence "
                      "always; usage: %s", argv[i], strcmp(argv[i], "switch") == 0 ?
                      "branch switching at PD or BP" : "names on|off", usage);
    } else if (strcmp(argv[i], "from") == 0) {
      if (i + 1 >= argc || strcmp(argv[i + 1], "hopf"))
        return cmd_fail(s, i, "from: on a description accepted from hopf (the start is else "
                        "the cycle limitcycle finds); usage: %s", usage);
      hopf = 1, i++;
    } else if (strcmp(argv[i], "points") == 0) {
      long n;
      if (cmd_need_value(s, argc, argv, i, "a number of points N") ||
          cmd_arg_whole(s, argv, i + 1, "points", 2, 10000, &n))
        return CMD_ERR;
      bo.max_points = (int)n;
      i++;
    } else if (strcmp(argv[i], "to") == 0) {
      int n = cmd_take_to(s, argc, argv, i, &of);
      if (n < 0) return CMD_ERR;
      i += n - 1;
    } else {
      return cmd_fail(s, i, "unexpected '%s': on a description accepted from hopf, points N, "
                      "to FILE, as NAME; usage: %s", argv[i], usage);
    }
  }
  if (hopf && from_given)
    return cmd_fail(s, 3, "FROM and from hopf: give one start (the branch from hopf starts at "
                    "the Hopf point)");
  if (value_ok(s, d0, P, to, from_given ? 4 : 3) || (from_given && value_ok(s, d0, P, from, 3)))
    return CMD_ERR;
  if (d0->vehicle.moving)
    return cmd_fail(s, -1, "drive %s: the vehicle moves: cycles need a constant speed (set "
                    "vehicle.moving 0)", d0->name);
  ss_drive *d = malloc(sizeof *d);
  ss_system *sys = malloc(sizeof *sys);
  ss_quantity *q = calloc(SS_ORBIT_QTY_MAX, sizeof *q);
  ss_orbit *orb = calloc(1, sizeof *orb);
  int rc = CMD_OK;
  if (!d || !sys || !q || !orb) {
    rc = cmd_fail(s, -1, "out of memory");
    goto done;
  }
  *d = *d0;
  ss_orbit_opts oo;
  ss_orbit_opts_default(&oo);
  oo.qty = q;
  oo.nqty = cmd_drive_quantities(s, q, SS_ORBIT_QTY_MAX);
  char slabel[96];
  double t0 = cmd_now_s();
  if (hopf) {
    double x = from, lo = x > 0 ? 0.5 * x : 2 * x, hi = x > 0 ? 2 * x : 0.5 * x;
    if (x == 0) lo = -1, hi = 1;
    double h = lowest_hopf(d, P, lo, hi, NULL, &e), lam = NAN;
    if (isnan(h)) {
      rc = cmd_fail(s, -1, "from hopf: no Hopf point of drive %s's steady state in %s = %g .. "
                    "%g%s%s", d->name, P, lo, hi, e.msg[0] ? ": " : "", e.msg);
      goto done;
    }
    int sub = 0;
    if (small_cycle(s, d, P, h, &oo, orb, &lam, &sub, &e)) {
      rc = cmd_fail(s, -1, "from hopf: %s", e.msg);
      goto done;
    }
    ss_drive_set(d, P, lam, &e);
    bo.dir = lam < h ? -1 : 1;
    snprintf(slabel, sizeof slabel, "small cycle at the Hopf point %s = %.7g %s (%s)", P, h, u,
             sub ? "subcritical" : "supercritical");
  } else {
    if (from_given && ss_drive_set(d, P, from, &e)) {
      rc = cmd_fail(s, 3, "%s", e.msg);
      goto done;
    }
    if (ss_system_build_ctl(d, (int)s->p.friction, s->p.eps, &s->p, sys, &e) ||
        ss_sys_orbit_find(sys, &s->p, NULL, &oo, s->stop, orb, &e)) {
      rc = cmd_fail(s, -1, "no start cycle on drive %s at %s = %g: %s", d->name, P, from, e.msg);
      goto done;
    }
    if (orb->verdict != SS_ORBIT_CYCLE) {
      rc = cmd_fail(s, -1, "no start cycle on drive %s at %s = %g: the motion from the rolling "
                    "state is %s (limitcycle says more; start elsewhere with FROM, or from "
                    "hopf)", d->name, P, from, ss_fmt_orbit_verdict(orb));
      goto done;
    }
    snprintf(slabel, sizeof slabel, "limit cycle at %s = %.7g %s (period %.6g s)", P, from, u,
             orb->period);
  }
  ss_cycle_branch b;
  cmd_progress pc;
  char what[96];
  snprintf(what, sizeof what, "branch cycle, %s towards %g", P, to);
  cmd_progress_start(&pc, s, what, "", 0);
  if (cmd_progress_on(s)) bo.progress = cmd_progress_show, bo.user = &pc;
  int r = ss_sys_cycle_continue(d, P, &s->p, to, orb, &oo, &bo, s->stop, &b, &e);
  if (r == SS_OK) { /* the changes of the event sequence named, as on the paper's drive */
    ss_error e2;
    if (ss_sys_cycle_branch_classify(d, &s->p, &b, 0, s->stop, &e2) == SS_EINTR)
      r = SS_EINTR, e = e2;
  }
  cmd_progress_end(&pc);
  double wall = cmd_now_s() - t0;
  if (r && r != SS_EINTR) {
    ss_cycle_branch_free(&b);
    rc = cmd_fail(s, -1, "%s", e.msg);
    goto done;
  }
  fprintf(s->out, "Branch of cycles of drive %s in %s towards %g %s\n  from the %s: %zu "
          "points; %s\n", d->name, P, to, u, slabel, b.n, b.end);
  print_branch(s, &b, u);
  if (!s->quiet) fprintf(s->out, "(%.2f s; %ld integrator steps)\n", wall, b.st.steps);
  rc = r == SS_EINTR ? CMD_INTR : CMD_OK;
  if (cmd_write_out(s, &of, write_db_csv, write_db_json, &b)) rc = CMD_ERR;
  if (r == SS_EINTR) cmd_fail(s, -1, "%s", e.msg);
  /* kept (the value takes the branch over): branch lpc|ns|pd starts from it */
  dbranch *kb = malloc(sizeof *kb);
  if (!kb) {
    ss_cycle_branch_free(&b);
    rc = cmd_fail(s, -1, "out of memory: the branch was not kept");
    goto done;
  }
  kb->p = s->p, kb->d = *d, kb->b = b;
  snprintf(kb->label, sizeof kb->label, "%s", slabel);
  if (!(name ? cmd_result_keep_named(s, &kind_dbranch, name, kb)
             : cmd_result_keep(s, &kind_dbranch, NULL, kb)))
    rc = cmd_fail(s, -1, "out of memory: the branch was not kept");
  free(kb);
done:
  if (orb) ss_orbit_free(orb);
  free(orb);
  free(q);
  free(sys);
  free(d);
  return rc;
}

/* branch lpc|ns|pd P1 P2 FROM2 TO2 on a description: from the last branch of cycles (or the
 * one kept as NAME, from NAME), as on the paper's drive (cmd_branch_bif2.c's options, start
 * point and table); the curve by ss_sys_c2c_continue. */
int cmd_drive_branch_c2c(cmd_session *s, int argc, char **argv, int kind) {
  const char *sub = kind == SS_C2C_LPC ? "lpc" : kind == SS_C2C_NS ? "ns" : "pd";
  char usage[200];
  cmd_sub_usage(s, sub, usage, sizeof usage);
  const ss_drive *d0 = cmd_drive_desc(s);
  static const char *const words[] = {"PARAM1", "PARAM2", "FROM2", "TO2"};
  if (argc < 6)
    return cmd_missing_word(s, argc, 2, words, 4, usage, " (e.g. branch ns M0 axle.c 0 900)");
  if (param_ok(s, d0, argv, 2) || param_ok(s, d0, argv, 3)) return CMD_ERR;
  const char *P1 = argv[2], *P2 = argv[3];
  if (strcmp(P1, P2) == 0) return cmd_fail(s, 3, "%s twice: PARAM2 must differ from PARAM1", P2);
  cmd_c2c_opts A = {0};
  A.kind = &kind_dcurve;
  if (cmd_arg_double(s, argv, 4, "FROM2", &A.from2) || cmd_arg_double(s, argv, 5, "TO2", &A.to2) ||
      cmd_c2c_options(s, argc, argv, 6, usage, &A))
    return CMD_ERR;
  if (!(A.from2 < A.to2)) return cmd_fail(s, 5, "%s from %g to %g: expected FROM2 < TO2", P2, A.from2, A.to2);
  if (value_ok(s, d0, P2, A.from2, 4) || value_ok(s, d0, P2, A.to2, 5) ||
      (!isnan(A.from1) && (value_ok(s, d0, P1, A.from1, -1) || value_ok(s, d0, P1, A.to1, -1))))
    return CMD_ERR;
  if (A.o.stop_after[0] >= 0)
    return cmd_fail(s, -1, "stop F,B: on a description an interrupted curve is not replayed");
  const cmd_result *r = A.from ? cmd_result_named(s, &kind_dbranch, A.from)
                               : cmd_result_last(s, &kind_dbranch);
  if (!r)
    return A.from ? cmd_fail(s, -1, "no branch of cycles of a description named '%s' (branch "
                                    "cycle ... as NAME keeps one)", A.from)
                  : cmd_fail(s, -1, "no branch of cycles: branch cycle %s ... on drive %s first "
                                    "(its special points start the curves)", P1, d0->name);
  const dbranch *v = r->value;
  if (strcmp(v->b.pname, P1) || strcmp(v->d.name, d0->name))
    return cmd_fail(s, -1, "the branch of cycles is drive %s's in %s, not drive %s's in %s: "
                    "continue it in %s first", v->d.name, v->b.pname, d0->name, P1, P1);
  const ss_cycle_point *cp = NULL;
  double x1 = NAN;
  char from[96];
  if (cmd_c2c_pick_point(s, &v->b, &A, kind, P1, &cp, &x1, from, sizeof from)) return CMD_ERR;
  ss_error e = {0, ""};
  /* the drive at the branch's point: the branch's start drive with P1 there */
  ss_drive *d = malloc(sizeof *d);
  if (!d) return cmd_fail(s, -1, "out of memory");
  *d = v->d;
  int rc = CMD_OK;
  if (ss_drive_set(d, P1, cp->lambda, &e)) {
    rc = cmd_fail(s, -1, "%s", e.msg);
    goto done;
  }
  double x2 = ss_drive_get(d, P2, &e);
  if (x2 < A.from2 || x2 > A.to2) {
    rc = cmd_fail(s, -1, "the branch's %s = %g lies outside %g .. %g: the curve starts there", P2,
                  x2, A.from2, A.to2);
    goto done;
  }
  double t0 = cmd_now_s();
  char what[96];
  snprintf(what, sizeof what, "branch %s", sub);
  cmd_progress pc;
  cmd_progress_start(&pc, s, what, "points", 0);
  if (cmd_progress_on(s)) A.o.progress = cmd_progress_show, A.o.user = &pc;
  ss_c2c_curve c;
  int r2 = ss_sys_c2c_continue(d, P1, P2, &v->p, kind, &cp->sys_x0, &v->b.section, v->b.k,
                               x1, &A.o, &c, &e);
  cmd_progress_end(&pc);
  if (r2 && !(r2 == SS_EINTR && c.n > 0)) {
    ss_c2c_free(&c);
    rc = cmd_fail(s, -1, "%s", e.msg);
    goto done;
  }
  const char *u2 = unit_of(d0, P2);
  fprintf(s->out, "The %s of drive %s continued in (%s, %s) from the branch's %s, %s from %g to "
          "%g%s%s: %zu points\n", kind == SS_C2C_LPC ? "fold of cycles" : kind == SS_C2C_NS ?
          "Neimark-Sacker point" : "period doubling", d0->name, P1, P2, from, P2, A.from2, A.to2,
          *u2 ? " " : "", u2, c.n);
  cmd_c2c_print(s, &c);
  if (!s->quiet)
    fprintf(s->out, "(%.1f s; %d corrector iterations, %d section-map passes, %ld integrator "
                    "steps)\n", cmd_now_s() - t0, c.newton_iters, c.passes, c.st.steps);
  rc = r2 == SS_EINTR ? CMD_INTR : CMD_OK;
  if (cmd_write_out(s, &A.of, write_dc_csv, write_dc_json, &c)) rc = CMD_ERR;
  dcurve kc = {.p = v->p, .c = c};
  snprintf(kc.drive, sizeof kc.drive, "%s", d0->name);
  snprintf(kc.from, sizeof kc.from, "%s", from);
  if (!(A.name ? cmd_result_keep_named(s, &kind_dcurve, A.name, &kc)
               : cmd_result_keep(s, &kind_dcurve, ss_c2c_kind_name(kind), &kc)))
    rc = cmd_fail(s, -1, "out of memory: the curve was not kept");
  if (r2 == SS_EINTR) cmd_fail(s, -1, "%s", e.msg);
done:
  free(d);
  return rc;
}

static char *cell(double x, const char *fmt, char *buf, size_t size) {
  if (isnan(x)) snprintf(buf, size, "-");
  else snprintf(buf, size, fmt, x);
  return buf;
}

int cmd_drive_branch_onset(cmd_session *s, int argc, char **argv) {
  const char *usage = "branch onset PARAM1 PARAM2 FROM2 TO2 N2 [in FROM1 TO1] [margin F]";
  const ss_drive *d0 = cmd_drive_desc(s);
  static const char *const words[] = {"PARAM1", "PARAM2", "FROM2", "TO2", "N2"};
  if (argc < 7)
    return cmd_fail(s, argc - 1, "missing %s; usage: %s", words[argc < 2 ? 0 : argc - 2], usage);
  if (param_ok(s, d0, argv, 2) || param_ok(s, d0, argv, 3)) return CMD_ERR;
  if (strcmp(argv[2], argv[3]) == 0)
    return cmd_fail(s, 3, "%s twice: PARAM2 must differ from PARAM1", argv[3]);
  const char *P1 = argv[2], *P2 = argv[3], *u1 = unit_of(d0, P1), *u2 = unit_of(d0, P2);
  double from2, to2;
  long n2;
  if (cmd_arg_double(s, argv, 4, "FROM2", &from2) || cmd_arg_double(s, argv, 5, "TO2", &to2) ||
      cmd_arg_whole(s, argv, 6, "N2", 1, 1000, &n2))
    return CMD_ERR;
  if (n2 > 1 ? !(from2 < to2) : !(from2 <= to2))
    return cmd_fail(s, 5, "%s from %g to %g: expected FROM2 < TO2 (or equal with N2 = 1)", P2,
                    from2, to2);
  ss_error e = {0, ""};
  double x1 = ss_drive_get(d0, P1, &e);
  double from1 = x1 > 0 ? 0.5 * x1 : x1 < 0 ? 2 * x1 : -1, to1 = x1 > 0 ? 2 * x1 : x1 < 0 ? 0.5 * x1 : 1;
  ss_onset_opts oo;
  ss_onset_opts_default(&oo);
  oo.stop = s->stop;
  for (int i = 7; i < argc; i++) {
    if (strcmp(argv[i], "in") == 0) {
      if (i + 2 >= argc) return cmd_fail(s, i, "in needs FROM1 TO1; usage: %s", usage);
      if (cmd_arg_double(s, argv, i + 1, "FROM1", &from1) ||
          cmd_arg_double(s, argv, i + 2, "TO1", &to1))
        return CMD_ERR;
      if (!(from1 < to1)) return cmd_fail(s, i + 2, "in %g %g: expected FROM1 < TO1", from1, to1);
      i += 2;
    } else if (strcmp(argv[i], "margin") == 0) {
      if (cmd_need_value(s, argc, argv, i, "a fraction F (0.05)") ||
          cmd_arg_double(s, argv, i + 1, "margin", &oo.margin))
        return CMD_ERR;
      if (!(oo.margin > 0 && oo.margin <= 1))
        return cmd_fail(s, i + 1, "margin %g: expected 0 < F <= 1", oo.margin);
      i++;
    } else if (strcmp(argv[i], "curves") == 0) {
      return cmd_fail(s, i, "curves: on a description the onset table is the scan of branches (a "
                      "branch per row) so far; the chart from the curves and the transients' "
                      "probes are the paper's drive's (branch ns and branch lpc continue a "
                      "description's curves one by one); usage: %s", usage);
    } else {
      return cmd_fail(s, i, "unexpected '%s': on a description accepted in FROM1 TO1, margin F; "
                      "usage: %s", argv[i], usage);
    }
  }
  if (value_ok(s, d0, P1, from1, -1) || value_ok(s, d0, P1, to1, -1) ||
      value_ok(s, d0, P2, from2, 4) || value_ok(s, d0, P2, to2, 5))
    return CMD_ERR;
  if (d0->vehicle.moving)
    return cmd_fail(s, -1, "drive %s: the vehicle moves: cycles need a constant speed (set "
                    "vehicle.moving 0)", d0->name);
  ss_drive *d = malloc(sizeof *d);
  ss_quantity *q = calloc(SS_ORBIT_QTY_MAX, sizeof *q);
  ss_onset_point *r = calloc((size_t)n2, sizeof *r);
  if (!d || !q || !r) {
    free(d), free(q), free(r);
    return cmd_fail(s, -1, "out of memory");
  }
  ss_orbit_opts orb_o;
  ss_orbit_opts_default(&orb_o);
  orb_o.qty = q;
  orb_o.nqty = cmd_drive_quantities(s, q, SS_ORBIT_QTY_MAX);
  double t0 = cmd_now_s();
  long steps = 0;
  int rc = CMD_OK, done = 0;
  cmd_progress pc;
  cmd_progress_start(&pc, s, "branch onset", "rows", 0);
  for (int k = 0; k < n2; k++) {
    double x2 = ss_sweep_grid_value(from2, to2, (int)n2, k);
    *d = *d0;
    ss_error er = {0, ""};
    if (ss_drive_set(d, P2, x2, &er) == SS_OK)
      ss_sys_onset_at(d, P1, &s->p, &orb_o, &oo, from1, to1, &r[k], NULL, &er);
    else r[k].status = SS_EINVAL;
    r[k].x2 = x2;
    if (r[k].status) snprintf(r[k].msg, sizeof r[k].msg, "%s", er.msg);
    steps += r[k].st.steps;
    done = k + 1;
    if (cmd_progress_on(s)) cmd_progress_show(&pc, (size_t)done, (size_t)n2);
    if (r[k].status == SS_EINTR) break;
  }
  cmd_progress_end(&pc);
  fprintf(s->out, "Onset of stick-slip on drive %s in %s over %s from %g to %g%s%s, %ld row%s "
          "(each row: the lowest Hopf point of the steady state in %s = %g .. %g, the branch of "
          "cycles born there continued until it is back %.0f%% above it):\n", d0->name, P1, P2,
          from2, to2, *u2 ? " " : "", u2, n2, n2 == 1 ? "" : "s", P1, from1, to1, 100 * oo.margin);
  const char *head[] = {P2, "Hopf", "f", "Hopf is", "stable stick-slip from", "bounded by",
                        "stable without stick", "fold", "band", "cycles"};
  const char *unit[] = {u2, u1, "Hz", "", u1, "", u1, u1, u1, ""};
  cmd_table t;
  cmd_table_init(&t, 10, head, unit, "rrrlrlrrrr");
  for (int k = 0; k < done; k++) {
    const ss_onset_point *x = &r[k];
    char c[10][48];
    snprintf(c[0], 48, "%.6g", x->x2);
    if (isnan(x->slide_lo)) snprintf(c[6], 48, "-");
    else snprintf(c[6], 48, "%.2f..%.2f", x->slide_lo, x->slide_hi);
    snprintf(c[9], 48, "%zu", x->npoints);
    const char *row[] = {c[0], cell(x->hopf, "%.2f", c[1], 48), cell(x->hopf_freq, "%.2f", c[2], 48),
                         x->subcritical >= 0 ? ss_fmt_hopf_kind_name(x->subcritical) : "-",
                         cell(x->stick_min, "%.2f", c[4], 48),
                         isnan(x->stick_min) ? "-" : ss_fmt_onset_bound_name(x->stick_kind), c[6],
                         cell(x->fold, "%.2f", c[7], 48), cell(x->band, "%.1f", c[8], 48), c[9]};
    cmd_table_row(&t, row);
  }
  cmd_table_show(s, &t, 2);
  cmd_table_free(&t);
  fprintf(s->out, "  (Hopf: the steady state loses stability as %s increases; stable stick-slip "
          "from: the lowest %s of a stable cycle with a stick phase on the branch from the Hopf "
          "point, and what bounds it; fold: the lowest fold of cycles; band = Hopf - stable "
          "stick-slip from: stable rolling and stable stick-slip coexist there)\n", P1, P1);
  for (int k = 0; k < done; k++) {
    if (r[k].status && r[k].status != SS_EINTR)
      fprintf(s->out, "  %s = %g: %s\n", P2, r[k].x2, r[k].msg);
    else if (!r[k].reached)
      fprintf(s->out, "  %s = %g: the branch ended early (%s); its values are bounds\n", P2,
              r[k].x2, r[k].end);
  }
  if (!s->quiet)
    fprintf(s->out, "(%.2f s; %ld integrator steps)\n", cmd_now_s() - t0, steps);
  if (done < n2 || (done && r[done - 1].status == SS_EINTR)) {
    cmd_fail(s, -1, "stopped after %d of %ld rows", done, n2);
    rc = CMD_INTR;
  }
  free(d), free(q), free(r);
  return rc;
}

/* ---- sweep ... follow on a description ---------------------------------------------- */

int cmd_drive_sweep_follow(cmd_session *s, int argc, char **argv) {
  const char *usage = "sweep PARAM FROM TO N follow [up|down|both] [transient T] [threads K]";
  const ss_drive *d = cmd_drive_desc(s);
  if (argc < 6) return cmd_fail(s, argc - 1, "missing arguments; usage: %s", usage);
  if (param_ok(s, d, argv, 1)) return CMD_ERR;
  ss_follow_spec sp;
  ss_follow_spec_default(&sp);
  sp.base = s->p;
  double from, to;
  long n = 0, threads = 0;
  if (cmd_follow_range(s, argv, &from, &to, &n)) return CMD_ERR;
  if (value_ok(s, d, argv[1], from, 2) || value_ok(s, d, argv[1], to, 3)) return CMD_ERR;
  if (d->vehicle.moving)
    return cmd_fail(s, -1, "drive %s: the vehicle moves: attractors need a constant speed (set "
                    "vehicle.moving 0)", d->name);
  sp.drive = d, sp.dparam = argv[1], sp.from = from, sp.to = to, sp.n = (int)n;
  int i = 5;
  if (i + 1 < argc) {
    const char *w = argv[i + 1];
    if (strcmp(w, "up") == 0) sp.dirs = SS_FOLLOW_UP, i++;
    else if (strcmp(w, "down") == 0) sp.dirs = SS_FOLLOW_DOWN, i++;
    else if (strcmp(w, "both") == 0) sp.dirs = SS_FOLLOW_BOTH, i++;
  }
  for (i++; i < argc; i++) {
    const char *w = argv[i];
    if (strcmp(w, "transient") == 0) {
      if (cmd_opt_transient(s, argc, argv, i++, &sp.att.t_transient)) return CMD_ERR;
    } else if (strcmp(w, "threads") == 0) {
      if (cmd_opt_threads(s, argc, argv, i++, 2, &threads)) return CMD_ERR;
    } else {
      return cmd_fail(s, i, "unexpected '%s': on a description a following sweep accepts up, "
                      "down or both, transient T, threads K (first and to FILE are the paper's "
                      "drive's so far); usage: %s", w, usage);
    }
  }
  sp.threads = (int)threads;
  ss_quantity *q = calloc(SS_ORBIT_QTY_MAX, sizeof *q);
  if (!q) return cmd_fail(s, -1, "out of memory");
  sp.att.orbit.qty = q;
  sp.att.orbit.nqty = cmd_drive_quantities(s, q, SS_ORBIT_QTY_MAX);
  const ss_system *sys;
  const ss_drive *dd;
  ss_error e = {0, ""};
  if (cmd_drive_system(s, &sys, &dd, &e)) {
    free(q);
    return cmd_fail(s, -1, "%s", e.msg);
  }
  const char *cw = "w", *cm = "M";
  for (int k = sp.att.orbit.nqty - 1; k >= 0; k--) {
    if (q[k].kind == SS_QTY_RATE && q[k].idx == sys->contact[0].dof) cw = q[k].name;
    if (q[k].kind == SS_QTY_TORQUE) cm = q[k].name;
  }
  sp.stop = s->stop;
  cmd_progress pc;
  cmd_progress_start(&pc, s, "sweep follow", "points", 0);
  if (cmd_progress_on(s)) sp.progress = cmd_progress_show, sp.user = &pc;
  double t0 = cmd_now_s();
  ss_follow_result r;
  int rc = ss_follow_run(&sp, &r, &e);
  cmd_progress_end(&pc);
  if (rc && rc != SS_EINTR) {
    ss_follow_result_free(&r);
    free(q);
    return cmd_fail(s, -1, "%s", e.msg);
  }
  const char *P = argv[1], *u = unit_of(d, P);
  cmd_say(s, 0, "Sweep of drive %s's %s from %g to %g %s following the attractor (%s; each point "
          "starts where the previous one's attractor is; a %g s transient, then shooting)",
          d->name, P, from, to, u,
          sp.dirs == SS_FOLLOW_BOTH ? "up, then down" : sp.dirs == SS_FOLLOW_UP ? "up" : "down",
          sp.att.t_transient);
  char hm[80];
  snprintf(hm, sizeof hm, "d%s", cm);
  cmd_follow_rows(s, &r, P, u, cw, hm);
  cmd_say(s, 2, "(period of a stable cycle found by shooting from the transient's end; %s: its "
          "range; %s: that torque's range; |mu|: the largest free Floquet multiplier)", cw, hm);
  if (!s->quiet) fprintf(s->out, "(%.2f s)\n", cmd_now_s() - t0);
  ss_follow_result_free(&r);
  free(q);
  if (rc == SS_EINTR) {
    cmd_fail(s, -1, "%s", e.msg);
    return CMD_INTR;
  }
  return CMD_OK;
}
