/* sweep: the equilibria and their stability over a grid of one or two
 * parameters (the analysis library's ana_sweep.c), optionally with a transient
 * per point, the folds and stability boundaries between neighbours, shards
 * of a large grid; the tables are in cmd_sweep_out.c, the files in the io library
 * (stickslip/sweepfile.h).  `sweep ...
 * follow` is cmd_basin.c's. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_analysis.h"
#include "cmd_args.h"
#include "cmd_drive.h"
#include "stickslip/sweepfile.h"

/* Grid points one sweep command computes (shard K/N splits larger grids). */
#define SWEEP_MAX_POINTS 1000000
/* Folds and boundaries one sweep keeps. */
#define SWEEP_MAX_TRANSITIONS 256

static const char *const follow_choices[] = {"up", "down", "both", NULL}; /* src/cmd/cmd_basin.c */
/* sweep's options (the parser below, its messages and completion). */
enum { SO_TRANSIENT, SO_SETTLE, SO_SERIES, SO_PEAKS, SO_RETURNS, SO_THREADS, SO_SHARD,
       SO_BOUNDARY, SO_TRACK, SO_AS, SO_TO, SO_FOLLOW, SO_POINTS, SO_N };
const cmd_opt ana_sweep_opts[SO_N + 1] = {
    [SO_TRANSIENT] = {"transient", "num", NULL, "T",
                      "also runs a T s transient per point (follow: the transient of each "
                      "point, default 5 s)", "s", CMD_GT(0)},
    [SO_SETTLE] = {"settle", "num", NULL, "TS",
                   "with transient: the series' min/max, both wheels' stuck fractions (%) and "
                   "the cycle's period are taken after TS s (default T/2)", "s", 0, 0,
                   CMD_R_LO},
    [SO_SERIES] = {"series", "series...", NULL, "S...",
                   "with transient: the series whose min/max are kept (at most 8; default w1 "
                   "Mshaft)", NULL, 0, 0, 0},
    [SO_PEAKS] = {"peaks", "series", NULL, "S",
                  "an orbit diagram: after the transient (default 10 s) the run goes on and "
                  "records the maxima of S on the attractor, exact on the integrator's dense "
                  "output, until K of them (returns) or 10 T s more (a state at rest has "
                  "none); plot sweep draws them as points", NULL, 0, 0, 0},
    [SO_RETURNS] = {"returns", "whole", NULL, "K",
                    "with peaks: the maxima recorded at each point (default 64)", NULL,
                    CMD_IN(1, SS_SWEEP_MAX_PEAKS)},
    [SO_THREADS] = CMD_OPT_THREADS,
    [SO_SHARD] = CMD_OPT_SHARD(
        "computes only part K of N (1 <= K <= N) of the grid points, in grid order: run the N "
        "parts anywhere, then `merge` the JSON parts, or cat part1.csv part2.csv ... > all.csv "
        "(only part 1 writes the header row); boundaries are searched within a part"),
    [SO_BOUNDARY] = {"boundary", "num", NULL, "TOL",
                     "between neighbours, bisects to TOL (PARAM's unit) every change in the "
                     "number of states (a fold) and every sign change of a state's largest real "
                     "part while that number stays (a stability boundary); a 1-D sweep does it "
                     "by default (TOL = 1e-7 of the range), a map only when asked (along PARAM, "
                     "per row)", NULL, CMD_GT(0)},
    [SO_TRACK] = {"track", "choice", ss_sweep_track_names, NULL,
                  "the state each point reports: the sliding state of largest slip (the "
                  "default), the least or the most stable", NULL, 0, 0, 0},
    [SO_AS] = {"as", "text", NULL, "NAME",
               "keeps the sweep under NAME until drop NAME (show results; plot sweep of NAME...)",
               NULL, 0, 0, 0},
    [SO_TO] = CMD_OPT_TO(
        ".csv: one row per point (index, values, done, n_eq, n_stable, kind, branch, s [m/s], "
        "sigma [1/s], freq [Hz], verdict, series min/max, stick1, stick2, period [s], "
        "message); .json: everything"),
    [SO_FOLLOW] = {"follow", "choice", follow_choices, NULL,
                   "right after the range: follows the attractor instead, up from FROM, down "
                   "from TO, or both (the default; see above)", NULL, 0, 0, 0},
    [SO_POINTS] = {"points", "text", NULL, "LIST",
                   "only the grid points of LIST (indices, PARAM fastest, and ranges: "
                   "0-57,59): the others are left as Ctrl-C leaves them; save writes an "
                   "interrupted sweep so, to replay the points it computed", NULL, 0, 0, 0},
    [SO_N] = CMD_OPT_END};

static int is_sweep_kw(const char *w) { return opt_find(ana_sweep_opts, w) != NULL; }



char *cmd_shard_command(int argc, char **argv, int first) {
  char **w = malloc(sizeof *w * (size_t)(argc + 1));
  if (!w) return NULL;
  int n = 0;
  for (int i = 0; i < argc; i++) {
    if (i >= first && i + 1 < argc &&
        (strcmp(argv[i], "shard") == 0 || strcmp(argv[i], "threads") == 0 ||
         strcmp(argv[i], "to") == 0 || strcmp(argv[i], "points") == 0)) {
      i++;
      continue;
    }
    w[n++] = argv[i];
  }
  char *line = cmd_quote_args(n, w);
  free(w);
  return line;
}

/* Decimals that show a value to the given tolerance. */
static int tol_decimals(double tol) {
  int d = (int)ceil(-log10(tol));
  return d < 0 ? 0 : d > 12 ? 12 : d;
}

/* " at Km = -8000 Nm" for a map's row x2, "" for a 1-D sweep. */
static char *row_text(const ss_sweep_spec *sp, double x2, char *row2, size_t size) {
  char a[48];
  row2[0] = '\0';
  if (sp->p2)
    snprintf(row2, size, " at %s = %s %s", sp->p2->name, ss_emit_unit(x2, sp->p2->unit, a, sizeof a),
             sp->p2->unit);
  return row2;
}

static void print_fold(cmd_session *s, const ss_sweep_spec *sp, const ss_fold *fd, int dec) {
  char row2[80];
  row_text(sp, fd->x2, row2, sizeof row2);
  cmd_say(s, 0,
          "Fold of steady states%s: %s = %.*f %s (bracket %.*f .. %.*f, tolerance %g %s): %d "
          "-> %d states as %s increases",
          row2, sp->p1->name, dec, fd->x, sp->p1->unit, dec + 1, fd->lo, dec + 1, fd->hi, fd->tol,
          sp->p1->unit, fd->n_lo, fd->n_hi, sp->p1->name);
  if (fd->npair > 0) {
    fprintf(s->out, "  %s: ", fd->npair == 2 ? (fd->appear ? "the pair that appears" : "the pair that vanishes")
                                           : (fd->appear ? "the state that appears" : "the state that vanishes"));
    for (int k = 0; k < fd->npair; k++) {
      const ss_sweep_eq *q = &fd->pair[k];
      fprintf(s->out, "%s%s %s, s = %.6g m/s, %s", k ? "; " : "", ss_eq_kind_name(q->kind),
              q->kind == SS_EQ_STUCK ? "" : ss_eq_branch_name(q->branch), q->s,
              q->stable ? "stable" : "unstable");
    }
    fputc('\n', s->out);
  }
  fprintf(s->out, "  no state changes stability at a fold; sigma of the tracked state may jump "
                  "there because it becomes another state\n");
}

static void print_bound(cmd_session *s, const ss_sweep_spec *sp, const ss_boundary *bd, int dec) {
  char row2[80];
  row_text(sp, bd->x2, row2, sizeof row2);
  const ss_sweep_eq *q = &bd->state;
  cmd_say(s, 0, "Stability boundary%s: %s = %.*f %s (bracket %.*f .. %.*f, tolerance %g %s, %d "
                "bisections)",
          row2, sp->p1->name, dec, bd->x, sp->p1->unit, dec + 1, bd->lo, dec + 1, bd->hi, bd->tol,
          sp->p1->unit, bd->iterations);
  cmd_say(s, 2, "state %d (%s %s, s = %.6g m/s%s) %s stability as %s increases: "
          "a mode at %.3f Hz crosses Re = 0 (max Re %.3g .. %.3g 1/s across the bracket)",
          bd->state_index + 1, ss_eq_kind_name(q->kind),
          q->kind == SS_EQ_STUCK ? "" : ss_eq_branch_name(q->branch), q->s,
          bd->tracked ? ", the tracked state" : "",
          bd->destabilising ? "loses" : "gains", sp->p1->name, bd->freq, bd->sigma_lo,
          bd->sigma_hi);
  if (bd->other_stable >= 0)
    fprintf(s->out, "  state %d stays stable on both sides: the drive keeps a stable steady "
                    "state there\n",
            bd->other_stable + 1);
}

/* What the words of a sweep ask beyond the spec. */
typedef struct sweep_args {
  int argi_p[2];
  out_file of;
  int have_transient, have_settle, have_series, have_boundary;
  double bound_tol;
  long threads, shard_k, shard_n;
  int have_peaks, have_returns; /* the words' indices, 0: not given */
  int points_i;          /* the word of points LIST, 0 none */
  const char *name; /* as NAME */
} sweep_args;

/* A description's parameter at word i as a table entry (its unit from its
 * key); x1, x2 checked on a copy of the drive. */
static int drive_range_param(cmd_session *s, char **argv, int i, const ss_param_info **pi) {
  const ss_drive *d = cmd_drive_desc(s);
  ss_drive_ref r;
  ss_error e = {0};
  if (ss_drive_find(d, argv[i], &r, &e) != SS_OK)
    return cmd_fail(s, i, "%s is not a parameter of drive %s: %s; show lists them", argv[i],
                    d->name, e.msg);
  const ss_drive_key *k = ss_drive_ref_key(d, &r);
  *pi = ss_sweep_drive_param(argv[i], k ? k->unit : "");
  return *pi ? CMD_OK : cmd_fail(s, i, "too many parameter names swept in this session");
}

/* PARAM FROM TO N at word i into the spec (pass 0 the first, 1 the second). */
static int sweep_range(cmd_session *s, int argc, char **argv, int pass, int i, ss_sweep_spec *sp) {
  const ss_param_info *pi;
  if (cmd_drive_desc(s) ? drive_range_param(s, argv, i, &pi) : cmd_arg_param(s, argv, i, &pi))
    return CMD_ERR;
  if (pi->flags & SS_PF_ENUM)
    return cmd_fail(s, i, "%s is a choice, not a number: it cannot be swept", pi->name);
  if (pass == 1 && pi == sp->p1) return cmd_fail(s, i, "%s is already the first parameter", pi->name);
  if (i + 3 >= argc)
    return cmd_fail(s, -1, "missing FROM TO N after %s; usage: %s", pi->name, s->cur_cmd->usage);
  double from, to;
  long n = 0; /* cmd_arg_whole sets it; gcc -O3 cannot see that cmd_fail returns non-zero */
  char what[64];
  snprintf(what, sizeof what, "FROM%s", pass ? "2" : "");
  if (cmd_arg_double(s, argv, i + 1, what, &from)) return CMD_ERR;
  snprintf(what, sizeof what, "TO%s", pass ? "2" : "");
  if (cmd_arg_double(s, argv, i + 2, what, &to)) return CMD_ERR;
  snprintf(what, sizeof what, "N%s (points)", pass ? "2" : "");
  if (cmd_arg_whole(s, argv, i + 3, what, 1, 100000, &n)) return CMD_ERR;
  if (from == to && n > 1)
    return cmd_fail(s, i + 2, "FROM = TO = %s with %ld points would compute one point %ld times: "
                              "give N = 1 or a range",
                    argv[i + 1], n, n);
  ss_params q = s->p;
  ss_error e;
  if (cmd_drive_desc(s)) {
    const ss_drive *d = cmd_drive_desc(s);
    if (cmd_drive_value_ok(s, d, pi->name, from, i + 1) ||
        cmd_drive_value_ok(s, d, pi->name, to, i + 2))
      return CMD_ERR;
  } else {
    if (ss_param_set(&q, pi, from, &e)) return cmd_fail(s, i + 1, "%s", e.msg);
    if (ss_param_set(&q, pi, to, &e)) return cmd_fail(s, i + 2, "%s", e.msg);
  }
  if (pass == 0) sp->p1 = pi, sp->from1 = from, sp->to1 = to, sp->n1 = (int)n;
  else sp->p2 = pi, sp->from2 = from, sp->to2 = to, sp->n2 = (int)n;
  return CMD_OK;
}

/* shard K/N at word i (the value; cmd_arg_shard's rule and message). */
static int sweep_shard(cmd_session *s, char **argv, int i, sweep_args *a) {
  int k, n;
  if (cmd_arg_shard(s, argv, i, &k, &n)) return CMD_ERR;
  a->shard_k = k + 1, a->shard_n = n;
  return CMD_OK;
}

/* series S... after word i: returns the last word used, or -1. */
static int sweep_series(cmd_session *s, int argc, char **argv, int i, ss_sweep_spec *sp) {
  int n = 0;
  while (i + 1 < argc && !is_sweep_kw(argv[i + 1])) {
    const ss_series_info *si;
    if (cmd_drive_desc(s)) {
      const char *unit;
      if (!cmd_drive_series_find(s, argv[i + 1], &unit))
        return cmd_fail(s, i + 1, "%s is not a series of drive %s (show lists them)", argv[i + 1],
                        cmd_drive_desc(s)->name), -1;
      if (strcmp(argv[i + 1], "t") == 0)
        return cmd_fail(s, i + 1, "t is the time: give a series of the state"), -1;
      si = ss_sweep_drive_series(argv[i + 1], unit);
      if (!si) return cmd_fail(s, i + 1, "too many series names swept in this session"), -1;
    } else if (cmd_arg_series(s, argv, i + 1, &si)) return -1;
    if (n == SS_SWEEP_MAX_SERIES) return cmd_fail(s, i + 1, "at most %d series", SS_SWEEP_MAX_SERIES), -1;
    sp->series[n++] = si;
    i++;
  }
  if (n == 0) return cmd_need_value(s, i + 1 < argc ? i : argc, argv, i, "series names"), -1;
  sp->nseries = n;
  return i;
}

/* peaks S on a description: S one of its series of the state (an inertia's
 * rate, a link's twist or torque, a contact's slip, adhesion or torque, a
 * motor's torque), its maxima taken on the dense output (ss_sys_run_peaks). */
static int drive_peaks(cmd_session *s, char **argv, int i, ss_sweep_spec *sp) {
  ss_quantity *q = calloc(SS_ORBIT_QTY_MAX, sizeof *q);
  if (!q) return cmd_fail(s, -1, "out of memory");
  int n = cmd_drive_quantities(s, q, SS_ORBIT_QTY_MAX), k = 0;
  while (k < n && strcmp(q[k].name, argv[i]) != 0) k++;
  int rc = CMD_OK;
  if (k == n) {
    ss_sbuf names = SS_SBUF_INIT;
    for (int j = 0; j < n; j++) ss_sb_printf(&names, "%s%s", j ? ", " : "", q[j].name);
    rc = cmd_fail(s, i, "peaks %s: not a series of the state of drive %s; accepted %s", argv[i],
                  cmd_drive_desc(s)->name, ss_sb_str(&names));
    ss_sb_free(&names);
  } else {
    sp->peaks_qty = q[k];
    sp->peaks = ss_sweep_drive_series(q[k].name, q[k].unit);
    if (!sp->peaks) rc = cmd_fail(s, i, "too many series names swept in this session");
    else sp->peaks_qty.name = sp->peaks->name, sp->peaks_qty.unit = sp->peaks->unit;
  }
  free(q);
  return rc;
}

/* The option at word i (SO_*); returns the index of its last word, or -1. */
static int sweep_option(cmd_session *s, int argc, char **argv, int i, int opt, ss_sweep_spec *sp,
                        sweep_args *a) {
  int k;
  if (opt == SO_SERIES) {
    int last = sweep_series(s, argc, argv, i, sp);
    if (last >= 0) a->have_series = last;
    return last;
  }
  if (opt == SO_TO) {
    int n = cmd_take_to(s, argc, argv, i, &a->of);
    return n < 0 ? -1 : i + n - 1;
  }
  if (opt == SO_AS) return cmd_take_as(s, argc, argv, i, &cmd_kind_sweep, &a->name) < 0 ? -1 : i + 1;
  if (opt == SO_TRACK) {
    if (opt_choice(s, argc, argv, i, "largest, least or most", ss_sweep_track_names, ", ", ", ", &k))
      return -1;
    sp->track = k == 0 ? SS_TRACK_LARGEST_SLIP : k == 1 ? SS_TRACK_LEAST_STABLE : SS_TRACK_MOST_STABLE;
    return i + 1;
  }
  if (opt == SO_SHARD) {
    if (cmd_need_value(s, argc, argv, i, "K/N") || sweep_shard(s, argv, i + 1, a)) return -1;
    return i + 1;
  }
  if (opt == SO_PEAKS && cmd_drive_desc(s)) {
    if (cmd_need_value(s, argc, argv, i, "S") || drive_peaks(s, argv, i + 1, sp)) return -1;
    a->have_peaks = i;
    return i + 1;
  }
  if (opt == SO_PEAKS) {
    if (cmd_need_value(s, argc, argv, i, "S") || cmd_arg_series(s, argv, i + 1, &sp->peaks))
      return -1;
    if (!sp->peaks->eval)
      return cmd_fail(s, i + 1, "peaks %s: time has no maxima; give a series of the state "
                                "(w1, Mshaft, ...)", sp->peaks->name), -1;
    a->have_peaks = i;
    return i + 1;
  }
  if (opt == SO_POINTS) { /* read once the grid and the shard are known (sweep_check) */
    if (cmd_need_value(s, argc, argv, i, "the grid points LIST")) return -1;
    a->points_i = i;
    return i + 1;
  }
  /* transient, settle, threads, boundary: a number in the table's range */
  double x;
  if (opt_value(s, argc, argv, i, &ana_sweep_opts[opt], &x)) return -1;
  if (opt == SO_TRANSIENT) sp->t_end = x, a->have_transient = 1;
  else if (opt == SO_SETTLE) sp->t_settle = x, a->have_settle = i;
  else if (opt == SO_THREADS) a->threads = (long)x;
  else if (opt == SO_RETURNS) sp->peaks_returns = (int)x, a->have_returns = i;
  else a->bound_tol = x, a->have_boundary = 1; /* SO_BOUNDARY */
  return i + 1;
}

/* The words of the sweep into the spec and a; CMD_OK or CMD_ERR. */
static int sweep_parse(cmd_session *s, int argc, char **argv, ss_sweep_spec *sp, sweep_args *a) {
  for (int pass = 0; pass < 2; pass++) {
    int i = pass == 0 ? 1 : 5;
    if (pass == 1 && (argc <= 5 || is_sweep_kw(argv[5]))) break;
    if (sweep_range(s, argc, argv, pass, i, sp)) return CMD_ERR;
    a->argi_p[pass] = i;
  }
  for (int i = sp->p2 ? 9 : 5; i < argc; i++) {
    int opt = opt_lookup(ana_sweep_opts, argv[i]);
    if (opt >= 0 && opt != SO_FOLLOW) { /* follow only stands right after the range */
      if ((i = sweep_option(s, argc, argv, i, opt, sp, a)) < 0) return CMD_ERR;
    } else if (i == 5 && !sp->p2) {
      const ss_param_info *pi;
      return cmd_arg_param(s, argv, i, &pi); /* a misspelt second parameter */
    } else {
      return opt_unknown(s, argv, i, ana_sweep_opts, "follow");
    }
  }
  return CMD_OK;
}

/* The options together: settle and series need a transient, the grid's size;
 * *mask: the flags of points LIST (malloc'd, NULL without it). */
static int sweep_check(cmd_session *s, char **argv, ss_sweep_spec *sp, sweep_args *a,
                       unsigned char **mask) {
  if (a->have_settle && !a->have_transient)
    return cmd_fail(s, a->have_settle, "settle needs transient T (the settling time of each transient)");
  if (a->have_series && !a->have_transient)
    return cmd_fail(s, a->have_series, "series needs transient T (the series are of each transient)");
  if (a->have_returns && !a->have_peaks)
    return cmd_fail(s, a->have_returns, "returns needs peaks S (the maxima of S it counts)");
  if (a->have_peaks && !a->have_transient) a->have_transient = 1; /* sp->t_end's default, 10 s */
  if (a->have_transient) {
    sp->transient = 1;
    if (!a->have_settle) sp->t_settle = sp->t_end / 2;
    if (sp->t_settle >= sp->t_end)
      return cmd_fail(s, a->have_settle, "settle TS = %g s: must be less than transient T = %g s",
                      sp->t_settle, sp->t_end);
  }
  sp->threads = (int)a->threads;
  sp->shard_k = (int)a->shard_k - 1;
  sp->shard_n = (int)a->shard_n;
  /* At most SWEEP_MAX_POINTS points are computed (and held, 880 bytes each)
   * in one command: a larger grid is split into shards. */
  double total = (double)sp->n1 * (sp->p2 ? sp->n2 : 1);
  if (ceil(total / (double)a->shard_n) > SWEEP_MAX_POINTS)
    return cmd_fail(s, sp->p2 ? a->argi_p[1] + 3 : 4,
                    "%d x %d points: at most %d in one sweep; split the grid with shard K/N "
                    "(e.g. shard 1/%d)",
                    sp->n1, sp->p2 ? sp->n2 : 1, SWEEP_MAX_POINTS,
                    (int)ceil(total / SWEEP_MAX_POINTS));
  if (a->points_i) {
    size_t first, count;
    ss_sweep_shard_range((size_t)total, sp->shard_k, sp->shard_n, &first, &count);
    if (cmd_arg_points(s, argv, a->points_i, first, count, sp->shard_n > 1 ? "shard" : "grid",
                       mask))
      return CMD_ERR;
    sp->only = *mask;
  }
  return CMD_OK;
}

/* The folds and boundaries found (in grid order); bnote: why the search
 * stopped, or "". */
static void print_transitions(cmd_session *s, const ss_sweep_spec *sp, const ss_sweep_found *T,
                              const char *bnote, double bound_tol) {
  if (T->nb == 0 && !bnote[0]) {
    fprintf(s->out, "No stability boundary in the range: no state's largest real part crosses "
                    "zero\n");
  }
  int dec = tol_decimals(bound_tol);
  for (int i = 0, j = 0; i < T->nf || j < T->nb;) /* folds and boundaries in grid order */
    if (j >= T->nb || (i < T->nf && ss_fold_before(&T->f[i], &T->b[j])))
      print_fold(s, sp, &T->f[i++], dec);
    else
      print_bound(s, sp, &T->b[j++], dec);
  if (T->nb > CMD_RES_BOUNDS)
    fprintf(s->out, "(%d boundaries; the first %d are kept for plot and report)\n", T->nb,
            CMD_RES_BOUNDS);
  if (bnote[0]) fprintf(s->out, "Boundary search stopped: %s\n", bnote);
  if (sp->shard_n > 1)
    fprintf(s->out, "(boundaries are searched inside this shard only)\n");
}

static const char *point_msg(const ss_sweep_point *pt) { return pt->msg_full ? pt->msg_full : pt->msg; }

/* Failed points: each distinct message once, whole.  Returns the points
 * computed; *nfail, those of them that failed. */
static size_t print_failed(cmd_session *s, const ss_sweep_spec *sp, const ss_sweep_result *r,
                           size_t *nfail) {
  size_t ndone = 0;
  *nfail = 0;
  for (size_t i = 0; i < r->count; i++) {
    const ss_sweep_point *pt = &r->pts[i];
    if (!pt->done) continue;
    ndone++;
    if (!ss_sweep_point_failed(sp, pt)) continue;
    (*nfail)++;
    const char *m = point_msg(pt);
    int seen = 0;
    for (size_t k = 0; k < i && !seen; k++) {
      const ss_sweep_point *pk = &r->pts[k];
      seen = pk->done && ss_sweep_point_failed(sp, pk) && strcmp(point_msg(pk), m) == 0;
    }
    if (seen) continue;
    size_t same = 0;
    for (size_t k = i; k < r->count; k++) {
      const ss_sweep_point *pk = &r->pts[k];
      same += pk->done && ss_sweep_point_failed(sp, pk) && strcmp(point_msg(pk), m) == 0;
    }
    fprintf(s->out, "%zu point%s failed: %s\n", same, same == 1 ? "" : "s", m);
  }
  return ndone;
}

const cmd_result *ana_keep_sweep(cmd_session *s, const ss_sweep_spec *sp,
                                ss_sweep_result *r, const ss_sweep_found *T, const char *name) {
  cmd_res_sweep v;
  memset(&v, 0, sizeof v);
  v.spec = *sp;
  v.spec.progress = NULL;
  v.spec.user = NULL;
  v.spec.stop = NULL;
  v.spec.drive = NULL; /* the session's drive may change: the copy keeps its name */
  v.spec.drive_text = NULL;
  v.spec.drive_series = NULL;
  v.spec.drive_ctx = NULL;
  v.r = *r;
  v.nbound = T->nb < CMD_RES_BOUNDS ? T->nb : CMD_RES_BOUNDS;
  if (v.nbound) memcpy(v.bound, T->b, sizeof T->b[0] * (size_t)v.nbound);
  v.nbound_found = T->nb;
  return name ? cmd_result_keep_named(s, &cmd_kind_sweep, name, &v)
              : cmd_result_keep(s, &cmd_kind_sweep, NULL, &v);
}

static void print_sweep_title(cmd_session *s, const ss_sweep_spec *sp, const ss_sweep_result *r) {
  char a[48], b[48], t[640];
  int n = sp->drive_name[0] ? snprintf(t, sizeof t, "Drive %s: ", sp->drive_name) : 0;
  n += snprintf(t + n, sizeof t - (size_t)n, "Sweep of %s from %s to %s %s (%d points)", sp->p1->name,
                   ss_emit_unit(sp->from1, sp->p1->unit, a, sizeof a),
                   ss_emit_unit(sp->to1, sp->p1->unit, b, sizeof b), sp->p1->unit, sp->n1);
  if (sp->p2)
    n += snprintf(t + n, sizeof t - (size_t)n, " x %s from %s to %s %s (%d)", sp->p2->name,
                  ss_emit_unit(sp->from2, sp->p2->unit, a, sizeof a),
                  ss_emit_unit(sp->to2, sp->p2->unit, b, sizeof b), sp->p2->unit, sp->n2);
  if (sp->shard_n > 1)
    n += snprintf(t + n, sizeof t - (size_t)n, ", shard %d of %d: points %zu .. %zu of %zu",
                  sp->shard_k + 1, sp->shard_n, r->first, r->first + r->count - (r->count ? 1 : 0),
                  r->total);
  cmd_say(s, 0, "%s; tracked state: %s", t,
          sp->track == SS_TRACK_LARGEST_SLIP  ? "the sliding state of largest slip"
          : sp->track == SS_TRACK_LEAST_STABLE ? "the least stable"
                                              : "the most stable");
}

/* Runs the sweep with a progress line at the terminal; CMD_OK with rc
 * SS_OK or SS_EINTR in *rc, else CMD_ERR (r freed). */
static int sweep_compute(cmd_session *s, ss_sweep_spec *sp, ss_sweep_result *r, int *rcp) {
  char what[80];
  snprintf(what, sizeof what, "sweep %s%s%s", sp->p1->name, sp->p2 ? " x " : "",
           sp->p2 ? sp->p2->name : "");
  cmd_progress pc;
  cmd_progress_start(&pc, s, what, NULL, 0);
  if (cmd_progress_on(s)) sp->progress = cmd_progress_show, sp->user = &pc;
  sp->stop = s->stop;
  ss_error e = {0, ""};
  int rc = ss_sweep_run(sp, r, &e);
  sp->progress = NULL, sp->user = NULL; /* they point into this call */
  cmd_progress_end(&pc);
  if (rc != SS_OK && rc != SS_EINTR) {
    ss_sweep_result_free(r);
    return cmd_fail(s, -1, "%s", e.msg);
  }
  *rcp = rc;
  return CMD_OK;
}

/* What a sweep computed, printed, remembered and written (to FILE). */
static int sweep_report(cmd_session *s, int argc, char **argv, const ss_sweep_spec *sp,
                        const ss_sweep_result *r, const sweep_args *a, int do_bound,
                        double bound_tol, const ss_sweep_found *T, const char *bnote,
                        int stopped) {
  int partial = r->partial;
  print_sweep_title(s, sp, r);
  ana_print_sweep(s, sp, r);
  if (partial)
    fprintf(s->out, "PARTIAL: %zu of %zu points were computed %s\n", r->done, r->count,
            stopped ? "before Ctrl-C" : "(points LIST)");
  if (do_bound && !partial) print_transitions(s, sp, T, bnote, bound_tol);
  size_t nfail, ndone = print_failed(s, sp, r, &nfail);
  int all_failed = !partial && ndone > 0 && nfail == ndone;
  if (!stopped && !all_failed)
    cmd_result_remember(s, cmd_result_last(s, &cmd_kind_sweep), argc, argv, NULL);
  else if (stopped) /* the sweep kept is this one: not an earlier one in its place */
    cmd_result_remember_stopped(s, cmd_result_last(s, &cmd_kind_sweep), argc, argv, NULL);
  if (a->of.path) {
    char *command = cmd_shard_command(argc, argv, 5);
    int wrc = cmd_sweep_write(s, a->of.argi, a->of.path, a->of.fmt, sp, r, command, T->b, T->nb,
                              do_bound && !partial, bound_tol, T->f, T->nf);
    free(command);
    if (wrc) return CMD_ERR;
    if (!s->quiet && !cmd_is_stdout(a->of.path))
      fprintf(s->out, "wrote %s%s\n", a->of.path, partial ? " (partial: rows with done = 0 were not computed)" : "");
  }
  if (stopped) {
    cmd_fail(s, -1, "interrupted: %zu of %zu points kept, marked partial", r->done, r->count);
    return CMD_INTR;
  }
  if (all_failed)
    return cmd_fail(s, -1, "every one of the %zu points failed (the first: %s)", ndone,
                    point_msg(&r->pts[0]));
  return CMD_OK;
}

static int cmd_sweep_run_spec(cmd_session *s, int argc, char **argv, ss_sweep_spec *spp,
                              sweep_args *ap, unsigned char *mask);

/* A description's series for the library's threads: the j-th of the sweep's. */
typedef struct drive_series_ctx {
  const cmd_session *s;
  const void *ser[SS_SWEEP_MAX_SERIES];
} drive_series_ctx;

static double drive_series_at(const void *ctx, int j, const ss_run *run, size_t k) {
  const drive_series_ctx *c = ctx;
  return cmd_drive_series_value(c->s, c->ser[j], run, k);
}

/* The spec's description: the drive, its text for the files, the default
 * series (the first inertia's rate and the first elastic link's torque)
 * and the series' evaluation. */
static int drive_spec(cmd_session *s, ss_sweep_spec *sp, drive_series_ctx *dc, ss_sbuf *text) {
  const ss_drive *d = cmd_drive_desc(s);
  sp->drive = d;
  snprintf(sp->drive_name, sizeof sp->drive_name, "%s", d->name);
  ss_drive_write(d, text);
  if (!text->b) return cmd_fail(s, -1, "out of memory");
  sp->drive_text = text->b;
  sp->nseries = 0;
  char nm[96];
  const char *unit;
  snprintf(nm, sizeof nm, "w.%s", d->inertia[0].name);
  if (cmd_drive_series_find(s, nm, &unit)) sp->series[sp->nseries++] = ss_sweep_drive_series(nm, unit);
  for (int k = 0; k < d->n_links; k++)
    if (!d->link[k].rigid) {
      snprintf(nm, sizeof nm, "%s.M", d->link[k].name);
      if (cmd_drive_series_find(s, nm, &unit))
        sp->series[sp->nseries++] = ss_sweep_drive_series(nm, unit);
      break;
    }
  for (int j = 0; j < sp->nseries; j++)
    if (!sp->series[j]) return cmd_fail(s, -1, "too many series names swept in this session");
  dc->s = s;
  sp->drive_series = drive_series_at;
  sp->drive_ctx = dc;
  return CMD_OK;
}

/* After parsing: the series' evaluation for the names the spec holds. */
static void drive_series_bind(cmd_session *s, const ss_sweep_spec *sp, drive_series_ctx *dc) {
  for (int j = 0; j < sp->nseries; j++) dc->ser[j] = cmd_drive_series_find(s, sp->series[j]->name, NULL);
}

int cmd_sweep(cmd_session *s, int argc, char **argv) {
  if (argc > 5 && strcmp(argv[5], "follow") == 0) {
    if (cmd_drive_desc(s)) return cmd_drive_sweep_follow(s, argc, argv);
    return cmd_sweep_follow(s, argc, argv);
  }
  if (argc < 5)
    return cmd_check_argc(s, argc, argv, 4, -1, "PARAM FROM TO N");
  ss_sweep_spec sp;
  ss_sweep_spec_default(&sp);
  sp.base = s->p;
  sweep_args a = {{1, -1}, {0}, 0, 0, 0, 0, 0, 0, 1, 1, 0, 0, 0, NULL};
  unsigned char *mask = NULL;
  drive_series_ctx dc = {0};
  ss_sbuf dtext = {0};
  if (cmd_drive_desc(s) && drive_spec(s, &sp, &dc, &dtext)) {
    ss_sb_free(&dtext);
    return CMD_ERR;
  }
  if (sweep_parse(s, argc, argv, &sp, &a) || sweep_check(s, argv, &sp, &a, &mask)) {
    free(mask);
    ss_sb_free(&dtext);
    return CMD_ERR;
  }
  if (sp.drive && a.have_boundary) {
    ss_sb_free(&dtext);
    free(mask);
    return cmd_fail(s, -1, "boundary: on a description the stability boundaries are branch "
                    "steady's (bisected); a sweep does not search them");
  }
  if (sp.drive) drive_series_bind(s, &sp, &dc);
  int rcd = cmd_sweep_run_spec(s, argc, argv, &sp, &a, mask);
  ss_sb_free(&dtext);
  return rcd;
}

static int cmd_sweep_run_spec(cmd_session *s, int argc, char **argv, ss_sweep_spec *spp,
                              sweep_args *ap, unsigned char *mask) {
  ss_sweep_spec sp = *spp;
  sweep_args a = *ap;
  int do_bound = !sp.drive && (a.have_boundary || !sp.p2);
  double bound_tol = a.bound_tol;
  if (!a.have_boundary) bound_tol = fabs(sp.to1 - sp.from1) * 1e-7;
  if (!(bound_tol > 0)) do_bound = 0;
  cmd_results *res = cmd_results_get(s);
  ss_sweep_result r;
  int rc = SS_OK;
  if (!res || sweep_compute(s, &sp, &r, &rc)) {
    free(mask);
    return res ? CMD_ERR : cmd_fail(s, -1, "out of memory");
  }
  free(mask);
  sp.only = NULL; /* the result says which points were computed */
  ss_sweep_found T = {0};
  char bnote[sizeof ((ss_error *)0)->msg] = "";
  if (do_bound && !r.partial) {
    ss_error eb = {0, ""};
    if (ss_sweep_find_transitions(&sp, &r, bound_tol, SWEEP_MAX_TRANSITIONS, &T, &eb))
      snprintf(bnote, sizeof bnote, "%s", eb.msg);
  }
  ss_sweep_fill_pending(&sp, &r); /* points not computed (Ctrl-C) */
  sp.stop = NULL;
  if (!ana_keep_sweep(s, &sp, &r, &T, a.name)) {
    ss_sweep_found_free(&T);
    return cmd_fail(s, -1, "out of memory");
  }
  rc = sweep_report(s, argc, argv, &sp, &r, &a, do_bound, bound_tol, &T, bnote, rc == SS_EINTR);
  ss_sweep_found_free(&T);
  return rc;
}

/* ---- The result it keeps (cmd_results.h) -------------------------------------- */

static void sweep_free(void *value) { ss_sweep_result_free(&((cmd_res_sweep *)value)->r); }

static const ss_params *sweep_params(const void *value) {
  return &((const cmd_res_sweep *)value)->spec.base;
}

static size_t sweep_bytes(const void *value) {
  const cmd_res_sweep *v = value;
  size_t b = sizeof *v + v->r.count * sizeof v->r.pts[0];
  for (size_t i = 0; i < v->r.count; i++)
    if (v->r.pts[i].msg_full) b += strlen(v->r.pts[i].msg_full) + 1;
  return b;
}

static void sweep_describe(const void *value, ss_sbuf *sb) {
  const cmd_res_sweep *v = value;
  const ss_sweep_spec *sp = &v->spec;
  ss_sb_printf(sb, "sweep of %s %g..%g (%d)", sp->p1->name, sp->from1, sp->to1, sp->n1);
  if (sp->p2) ss_sb_printf(sb, " x %s %g..%g (%d)", sp->p2->name, sp->from2, sp->to2, sp->n2);
  if (sp->drive_name[0]) ss_sb_printf(sb, " on drive %s", sp->drive_name);
  if (v->r.partial) ss_sb_printf(sb, ", partial");
}

/* The boundaries found, the range of sigma, the transients' extremes. */
static void sweep_headline(const void *value, cmd_headline *h) {
  const cmd_res_sweep *v = value;
  const ss_sweep_spec *sp = &v->spec;
  cmd_headline_add(h, "points computed", "", (double)v->r.done);
  cmd_headline_add(h, "stability boundaries", "", v->nbound_found);
  for (int i = 0; i < v->nbound && i < 4; i++) {
    char nm[48];
    snprintf(nm, sizeof nm, "boundary %d %s", i + 1, sp->p1->name);
    cmd_headline_add(h, nm, sp->p1->unit, v->bound[i].x);
  }
  double lo = NAN, hi = NAN;
  for (size_t i = 0; i < v->r.count; i++) {
    double x = v->r.pts[i].sigma;
    if (!v->r.pts[i].done || x != x) continue;
    if (!(x >= lo)) lo = x;
    if (!(x <= hi)) hi = x;
  }
  cmd_headline_add(h, "sigma min", "1/s", lo);
  cmd_headline_add(h, "sigma max", "1/s", hi);
}

static void sweep_report_part(const cmd_result *r, cmd_report_parts *rp) {
  const cmd_res_sweep *v = r->value;
  rp->in->bound = v->bound, rp->in->nbound = v->nbound;
  rp->in->sweep = v->spec.transient ? &v->r : NULL;
}

/* save: a partial sweep as the points it computed (points LIST) */
static int sweep_save(const void *value, char *words, size_t size) {
  const ss_sweep_result *r = &((const cmd_res_sweep *)value)->r;
  if (!r->partial) return 0;
  unsigned char *done = malloc(r->count ? r->count : 1);
  if (!done) return -1;
  for (size_t i = 0; i < r->count; i++) done[i] = r->pts[i].done != 0;
  int rc = cmd_points_words(done, r->first, r->count, words, size);
  free(done);
  return rc;
}

static const char *const sweep_plots[] = {"sweep", "map", NULL};
const cmd_result_kind cmd_kind_sweep = {
    .name = "sweep", .size = sizeof(cmd_res_sweep), .max = 1, .free = sweep_free,
    .plots = sweep_plots, .report = sweep_report_part, .save = sweep_save,
    .params = sweep_params, .bytes = sweep_bytes, .describe = sweep_describe,
    .headline = sweep_headline};
