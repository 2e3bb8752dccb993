/* Results the user names (cmd_results.h, "Results named by the user"): the
 * run as a kind of result, `as NAME`, the look-up by name, the parameters in
 * which results differ, show results, drop and maxresults.
 *
 * A named run shares its ss_run with the session's last run when it is that
 * run: the result owns it, and cmd_set_run leaves a run a result holds (and
 * drop leaves the session's last run to the session). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "cmd_args.h"
#include "cmd_drive.h"
#include "cmd_journal.h"
#include "cmd_results.h"

/* ---- The run as a kind of result -------------------------------------------------- */

static void run_free(void *v) {
  cmd_res_run *r = v;
  ss_run_free(r->run);
  r->run = NULL;
}

static const ss_params *run_params(const void *v) {
  const cmd_res_run *r = v;
  return r->run ? &r->run->p : NULL;
}

static size_t run_bytes(const void *v) {
  const cmd_res_run *r = v;
  size_t b = sizeof *r;
  if (r->run) {
    const ss_run *u = r->run;
    b += sizeof *u + u->n * (sizeof(double) * (1 + SS_NY) + 2) + u->nev * sizeof(ss_event);
  }
  return b;
}

static void run_describe(const void *v, ss_sbuf *sb) {
  const cmd_res_run *r = v;
  char a[32];
  ss_sb_printf(sb, "run %s s, %zu points%s", ss_format_double(r->run->t_req, a, sizeof a),
               r->run->n, r->partial ? " (partial)" : "");
}

static int run_write(FILE *f, const cmd_result *res) {
  const cmd_res_run *r = res->value;
  const ss_series_info *si[64];
  int n = 0;
  for (size_t i = 0; i < ss_series_count() && n < 64; i++) si[n++] = ss_series_at(i);
  return cmd_run_write_csv(f, r->run, si, n);
}

static void add_span(double a, double b, void *ctx) {
  double *acc = ctx;
  acc[0] += b - a;
  acc[1] += 1;
}

/* The run's headline numbers over its second half (the start's transient
 * left out): extremes, the stick fraction and phases of each wheel, the
 * period from wheel 1's stick entries. */
static void run_headline(const void *v, cmd_headline *h) {
  const ss_run *r = ((const cmd_res_run *)v)->run;
  double t1 = r->t[r->n - 1], t0 = t1 / 2;
  size_t k0 = ss_run_index(r, t0);
  cmd_headline_add(h, "end time", "s", t1);
  static const char *const names[] = {"w1", "w2", "twist", "Mshaft"};
  for (size_t j = 0; j < sizeof names / sizeof names[0]; j++) {
    const ss_series_info *si = ss_series_find(names[j]);
    if (!si) continue;
    double lo = INFINITY, hi = -INFINITY;
    for (size_t k = k0; k < r->n; k++) {
      double x = ss_series_value(r, si, k);
      if (x < lo) lo = x;
      if (x > hi) hi = x;
    }
    cmd_headline_range(h, names[j], si->unit, lo, hi);
  }
  for (int w = 0; w < 2; w++) {
    double acc[2] = {0, 0};
    ss_run_stick_spans(r, w, t0, t1, add_span, acc);
    char nm[48];
    snprintf(nm, sizeof nm, "stick fraction wheel %d", w + 1);
    cmd_headline_add(h, nm, "", t1 > t0 ? acc[0] / (t1 - t0) : NAN);
    snprintf(nm, sizeof nm, "stick phases wheel %d", w + 1);
    cmd_headline_add(h, nm, "", acc[1]);
  }
  double first = NAN, last = NAN;
  int nst = 0;
  for (size_t i = 0; i < r->nev; i++)
    if (r->ev[i].wheel == 0 && r->ev[i].kind == SS_EV_STICK && r->ev[i].t >= t0) {
      if (!nst++) first = r->ev[i].t;
      last = r->ev[i].t;
    }
  cmd_headline_add(h, "period (wheel 1 sticks)", "s", nst >= 2 ? (last - first) / (nst - 1) : NAN);
}

const cmd_result_kind cmd_kind_run = {
    .name = "run", .size = sizeof(cmd_res_run), .max = 1, .free = run_free,
    .params = run_params, .bytes = run_bytes, .describe = run_describe, .write = run_write,
    .headline = run_headline};

int cmd_results_hold_run(const cmd_session *s, const ss_run *r) {
  if (!r) return 0;
  for (const cmd_result *x = NULL; (x = cmd_result_next(s, &cmd_kind_run, x));)
    if (((const cmd_res_run *)x->value)->run == r) return 1;
  return 0;
}

/* ---- Names -------------------------------------------------------------------------- */

int cmd_results_max(const cmd_session *s) {
  return s->set.maxresults > 0 ? s->set.maxresults : CMD_RES_NAMED_DEFAULT;
}

static int count_named(const cmd_session *s) {
  int n = 0;
  for (int i = 0; s->res && i < s->res->n; i++) n += s->res->r[i].named;
  return n;
}

const cmd_result *cmd_result_find(const cmd_session *s, const char *name) {
  const cmd_result *hit = NULL;
  for (int i = 0; s->res && i < s->res->n; i++) {
    const cmd_result *r = &s->res->r[i];
    if (!r->name[0] || strcmp(r->name, name) != 0) continue;
    if (r->named) return r;
    if (!hit || r->serial > hit->serial) hit = r;
  }
  return hit;
}

/* The named results' names, "base, soft", into sb (or "none"). */
static void name_list(const cmd_session *s, const cmd_result_kind *k, ss_sbuf *sb) {
  int n = 0;
  for (int i = 0; s->res && i < s->res->n; i++) {
    const cmd_result *r = &s->res->r[i];
    if (!r->name[0] || (k && r->kind != k)) continue;
    ss_sb_printf(sb, "%s%s", n++ ? ", " : "", r->name);
  }
  if (!n) ss_sb_printf(sb, "none");
}

const cmd_result *cmd_arg_result(cmd_session *s, char **argv, int i, const cmd_result_kind *k) {
  const cmd_result *r = cmd_result_find(s, argv[i]);
  if (r && (!k || r->kind == k)) return r;
  ss_sbuf sb = SS_SBUF_INIT;
  name_list(s, k, &sb);
  if (r && strcmp(r->kind->name, k->name) == 0) /* a run of the paper's drive, one of a description's */
    cmd_fail(s, i, "'%s' is a %s of drive %s: this takes a %s of %s; %ss kept: %s", argv[i],
             r->kind->name, cmd_result_drive_name(r), k->name,
             k->drive ? "a drive description" : "the paper's drive", k->name, ss_sb_str(&sb));
  else if (r)
    cmd_fail(s, i, "'%s' is a %s, not a %s; %ss kept: %s", argv[i], r->kind->name, k->name,
             k->name, ss_sb_str(&sb));
  else
    cmd_fail(s, i, "no result named '%s' (show results lists them); %s kept: %s", argv[i],
             k ? k->name : "named", ss_sb_str(&sb));
  ss_sb_free(&sb);
  return NULL;
}

/* Words that stand where names stand (plot ... of A B to FILE) or after them. */
static const char *const reserved[] = {"to", "of", "as", "over", "|", NULL};

int cmd_take_as(cmd_session *s, int argc, char **argv, int i, const cmd_result_kind *k,
                const char **name) {
  if (cmd_need_value(s, argc, argv, i, "a NAME for the result")) return -1;
  const char *w = argv[i + 1];
  size_t l = strlen(w);
  int ok = l >= 1 && l <= 31 && (w[0] == '_' || (w[0] >= 'A' && w[0] <= 'Z') ||
                                 (w[0] >= 'a' && w[0] <= 'z'));
  for (size_t j = 1; ok && j < l; j++)
    ok = w[j] == '_' || w[j] == '-' || w[j] == '.' || (w[j] >= '0' && w[j] <= '9') ||
         (w[j] >= 'A' && w[j] <= 'Z') || (w[j] >= 'a' && w[j] <= 'z');
  if (!ok)
    return -cmd_fail(s, i + 1, "name '%s': expected 1 to 31 letters, digits, _ . or -, "
                               "starting with a letter or _", w);
  for (int j = 0; reserved[j]; j++)
    if (strcmp(w, reserved[j]) == 0)
      return -cmd_fail(s, i + 1, "name '%s' is a word of the commands: choose another", w);
  const cmd_result *r = cmd_result_find(s, w);
  if (r && r->kind != k)
    return -cmd_fail(s, i + 1, "'%s' names a %s already: drop %s first, or choose another name",
                     w, r->kind->name, w);
  if ((!r || !r->named) && count_named(s) >= cmd_results_max(s))
    return -cmd_fail(s, i + 1,
                     "%d named results are kept, the most maxresults allows: drop one (show "
                     "results lists them) or set maxresults %d",
                     count_named(s), cmd_results_max(s) * 2 > CMD_RES_NAMED_LIMIT
                                         ? CMD_RES_NAMED_LIMIT
                                         : cmd_results_max(s) * 2);
  *name = w;
  return 2;
}

int cmd_strip_as(cmd_session *s, int argc, char **argv, int from, const cmd_result_kind *k,
                 const char **name, char **out) {
  int n = 0;
  *name = NULL;
  for (int i = 0; i < argc && n < CMD_ARGS_MAX; i++) {
    if (i >= from && strcmp(argv[i], "as") == 0) {
      if (*name) return -cmd_fail(s, i, "the result is already named '%s'", *name);
      if (cmd_take_as(s, argc, argv, i, k, name) < 0) return -1;
      i++;
      continue;
    }
    out[n++] = argv[i];
  }
  out[n] = NULL;
  return n;
}

int cmd_maxresults_check(cmd_session *s, int i, long n) {
  if (n < count_named(s))
    return cmd_fail(s, i, "maxresults %ld: %d named results are kept; drop some first", n,
                    count_named(s));
  return CMD_OK;
}

/* ---- Parameters in which results differ --------------------------------------------- */

static int same_value(const ss_params *a, const ss_params *b, const ss_param_info *pi) {
  double x = ss_param_get(a, pi), y = ss_param_get(b, pi);
  if (isnan(x) || isnan(y)) return isnan(x) && isnan(y);
  if (x != y) return 0;
  if (strcmp(pi->name, "law") == 0 && (int)x == SS_LAW_TABLE)
    return memcmp(&a->table, &b->table, sizeof a->table) == 0;
  return 1;
}

int cmd_params_differ(const ss_params *const *p, int n, const ss_param_info **out, int max) {
  int m = 0;
  for (size_t i = 0; i < ss_param_count() && m < max; i++) {
    const ss_param_info *pi = ss_param_at(i);
    int differ = 0;
    for (int j = 1; j < n && !differ; j++) differ = !same_value(p[0], p[j], pi);
    if (differ) out[m++] = pi;
  }
  return m;
}

void cmd_params_text(const ss_params *p, const ss_param_info *const *d, int nd, ss_sbuf *sb) {
  for (int j = 0; j < nd; j++) {
    char v[64];
    ss_param_format(d[j], ss_param_get(p, d[j]), v, sizeof v);
    ss_sb_printf(sb, "%s%s = %s%s%s", j ? ", " : "", d[j]->name, v, d[j]->unit[0] ? " " : "",
                 d[j]->unit);
  }
}

/* ---- ... of results of drive descriptions ---------------------------------------------- */

static const struct cmd_drive *result_drive(const cmd_result *r) {
  return r->kind->drive ? r->kind->drive(r->value) : NULL;
}

const char *cmd_result_drive_name(const cmd_result *r) {
  const struct cmd_drive *dv = result_drive(r);
  return dv ? cmd_dv_desc(dv)->name : "paper";
}

/* What identifies a result's drive: what drive load loaded, or "paper". */
static const char *drive_key(const cmd_result *r) {
  const struct cmd_drive *dv = result_drive(r);
  return dv ? cmd_dv_replay(dv) : "paper";
}

/* The description a result was computed on (the paper's from its parameters,
 * into *tmp). */
static const ss_drive *result_desc(const cmd_result *r, ss_drive *tmp) {
  const struct cmd_drive *dv = result_drive(r);
  if (dv) return cmd_dv_desc(dv);
  const ss_params *p = r->kind->params ? r->kind->params(r->value) : NULL;
  if (!p) return NULL;
  ss_drive_from_params(p, tmp);
  return tmp;
}

static int add_col(cmd_diff *d, const char *name, const char *unit, const ss_param_info *pi) {
  for (int j = 0; j < d->n; j++)
    if (strcmp(d->col[j].name, name) == 0) return 0;
  if (d->n == CMD_DIFF_MAX) return 0;
  snprintf(d->col[d->n].name, sizeof d->col[d->n].name, "%s", name);
  snprintf(d->col[d->n].unit, sizeof d->col[d->n].unit, "%s", unit ? unit : "");
  d->col[d->n].pi = pi;
  d->n++;
  return 1;
}

/* The solver settings and the friction treatment: what a description's
 * results take from the parameter table. */
static int table_setting(const ss_param_info *pi) {
  return strcmp(pi->group, "solver") == 0 || strcmp(pi->name, "friction") == 0;
}

int cmd_results_differ(const cmd_result *const *r, int n, cmd_diff *d) {
  memset(d, 0, sizeof *d);
  int any = 0;
  for (int i = 0; i < n; i++) any |= result_drive(r[i]) != NULL;
  if (!any) return 0;
  for (int i = 1; i < n && !d->drives; i++) d->drives = strcmp(drive_key(r[0]), drive_key(r[i])) != 0;
  if (d->drives) add_col(d, "drive", "", NULL);
  ss_drive *a = malloc(sizeof *a), *b = malloc(sizeof *b);
  for (int i = 1; a && b && i < n; i++) {
    int g = 0; /* the first of its drive */
    while (g < i && strcmp(drive_key(r[g]), drive_key(r[i])) != 0) g++;
    if (g == i) continue;
    const ss_drive *da = result_desc(r[g], a), *db = result_desc(r[i], b);
    if (!da || !db) continue;
    ss_sbuf sb = SS_SBUF_INIT;
    cmd_drive_diff(da, db, &sb, "\n", "\t");
    for (const char *t = ss_sb_str(&sb); *t;) {
      const char *tab = strchr(t, '\t'), *nl = strchr(t, '\n');
      if (!tab) break;
      char name[96];
      snprintf(name, sizeof name, "%.*s", (int)(tab - t), t);
      ss_drive_ref ref;
      ss_error e = {0};
      const ss_drive_key *key =
          ss_drive_find(db, name, &ref, &e) == SS_OK ? ss_drive_ref_key(db, &ref) : NULL;
      add_col(d, name, key ? key->unit : "", NULL);
      if (!nl) break;
      t = nl + 1;
    }
    ss_sb_free(&sb);
  }
  free(a), free(b);
  for (size_t k = 0; k < ss_param_count(); k++) {
    const ss_param_info *pi = ss_param_at(k);
    if (!table_setting(pi)) continue;
    const ss_params *p0 = r[0]->kind->params ? r[0]->kind->params(r[0]->value) : NULL;
    for (int i = 1; p0 && i < n; i++) {
      const ss_params *pi_ = r[i]->kind->params ? r[i]->kind->params(r[i]->value) : NULL;
      if (pi_ && !same_value(p0, pi_, pi)) {
        add_col(d, pi->name, pi->unit, pi);
        break;
      }
    }
  }
  return 1;
}

void cmd_diff_cell(const cmd_diff *d, int j, const cmd_result *r, char *buf, size_t size) {
  snprintf(buf, size, "-");
  if (j < 0 || j >= d->n) return;
  if (d->col[j].pi) {
    const ss_params *p = r->kind->params ? r->kind->params(r->value) : NULL;
    if (p) ss_param_format(d->col[j].pi, ss_param_get(p, d->col[j].pi), buf, size);
    return;
  }
  if (strcmp(d->col[j].name, "drive") == 0 && j == 0 && d->drives) {
    snprintf(buf, size, "%s", cmd_result_drive_name(r));
    return;
  }
  ss_drive *tmp = malloc(sizeof *tmp);
  const ss_drive *dd = tmp ? result_desc(r, tmp) : NULL;
  ss_error e = {0};
  double x = dd ? ss_drive_get(dd, d->col[j].name, &e) : NAN;
  if (dd && !e.code) ss_format_double(x, buf, size);
  free(tmp);
}

void cmd_diff_text(const cmd_diff *d, const cmd_result *r, ss_sbuf *sb) {
  for (int j = 0; j < d->n; j++) {
    char v[64];
    cmd_diff_cell(d, j, r, v, sizeof v);
    int unit = d->col[j].unit[0] && strcmp(v, "-") != 0;
    ss_sb_printf(sb, "%s%s = %s%s%s", j ? ", " : "", d->col[j].name, v, unit ? " " : "",
                 unit ? d->col[j].unit : "");
  }
}

/* ---- show results ------------------------------------------------------------------- */

static char *fmt_bytes(size_t b, char *buf, size_t size) {
  if (b < 10000) snprintf(buf, size, "%zu B", b);
  else if (b < 1000000) snprintf(buf, size, "%.1f kB", b / 1e3);
  else snprintf(buf, size, "%.2f MB", b / 1e6);
  return buf;
}

static const char *result_label(const cmd_result *r, char *buf, size_t size) {
  if (r->name[0]) return r->name;
  snprintf(buf, size, "(last %s)", r->kind->name);
  return buf;
}

int cmd_show_results(cmd_session *s, int argc, char **argv) {
  if (argc > 2) return cmd_fail(s, 2, "unexpected '%s'; usage: show results", argv[2]);
  const cmd_results *res = s->res;
  int n = res ? res->n : 0;
  int nnamed = count_named(s);
  /* the parameters in which the results differ: one column each */
  const ss_params *ps[256];
  int np = 0;
  size_t total = 0;
  for (int i = 0; i < n; i++) {
    const cmd_result *r = &res->r[i];
    const ss_params *p = r->kind->params ? r->kind->params(r->value) : NULL;
    if (p && np < 256) ps[np++] = p;
    total += r->kind->bytes ? r->kind->bytes(r->value) : r->kind->size;
  }
  if (s->run && !cmd_results_hold_run(s, s->run)) {
    cmd_res_run cur = {s->run, s->run_partial, s->run_wall};
    total += run_bytes(&cur);
  }
  char a[32];
  fprintf(s->out, "%d named result%s (at most %d: set maxresults N), %s held in all%s\n", nnamed,
          nnamed == 1 ? "" : "s", cmd_results_max(s), fmt_bytes(total, a, sizeof a),
          s->run && !cmd_results_hold_run(s, s->run) ? " (with the last run)" : "");
  if (n == 0) return CMD_OK;
  const ss_param_info *d[16];
  int nd = cmd_params_differ(ps, np, d, 16);
  /* results of drive descriptions: the drive and its parameters */
  cmd_diff *dd = malloc(sizeof *dd);
  const cmd_result **rs = malloc(sizeof *rs * (size_t)n);
  int described = 0;
  if (dd && rs) {
    for (int i = 0; i < n; i++) rs[i] = &res->r[i];
    described = cmd_results_differ(rs, n, dd);
    if (described) nd = dd->n;
  }
  free(rs);
  int ncols = 4 + nd;
  const char *head[4 + 16], *unit[4 + 16];
  char align[4 + 16 + 1];
  head[0] = "name", head[1] = "kind", head[2] = "what", head[3] = "memory";
  for (int j = 0; j < 4; j++) unit[j] = "";
  for (int j = 0; j < nd; j++)
    head[4 + j] = described ? dd->col[j].name : d[j]->name,
    unit[4 + j] = described ? dd->col[j].unit : d[j]->unit;
  memset(align, 'r', (size_t)ncols);
  align[0] = align[1] = align[2] = 'l';
  align[ncols] = '\0';
  cmd_table t;
  cmd_table_init(&t, ncols, head, unit, align);
  for (int i = 0; i < n; i++) {
    const cmd_result *r = &res->r[i];
    char nb[80], mb[32], cells[16][64];
    const char *row[4 + 16];
    ss_sbuf sb = SS_SBUF_INIT;
    if (r->kind->describe) r->kind->describe(r->value, &sb);
    row[0] = result_label(r, nb, sizeof nb);
    row[1] = r->kind->name;
    row[2] = ss_sb_str(&sb);
    row[3] = fmt_bytes(r->kind->bytes ? r->kind->bytes(r->value) : r->kind->size, mb, sizeof mb);
    const ss_params *p = r->kind->params ? r->kind->params(r->value) : NULL;
    for (int j = 0; j < nd; j++) {
      if (described) cmd_diff_cell(dd, j, r, cells[j], sizeof cells[j]);
      else if (p) ss_param_format(d[j], ss_param_get(p, d[j]), cells[j], sizeof cells[j]);
      else snprintf(cells[j], sizeof cells[j], "-");
      row[4 + j] = cells[j];
    }
    cmd_table_row(&t, row);
    ss_sb_free(&sb);
  }
  cmd_table_show(s, &t, 2);
  cmd_table_free(&t);
  if (nd == 0 && np > 1) fprintf(s->out, "  (all computed with the same parameters)\n");
  if (described && dd->drives)
    fprintf(s->out, "  (of different drives: a parameter is compared between results of one "
                    "drive, - where a drive has none of that name)\n");
  free(dd);
  return CMD_OK;
}

/* ---- drop NAME... ------------------------------------------------------------------- */

static int cmd_drop(cmd_session *s, int argc, char **argv) {
  if (cmd_check_argc(s, argc, argv, 1, -1, "NAME of a result (show results lists them)"))
    return CMD_ERR;
  for (int i = 1; i < argc; i++) /* all checked before any goes */
    if (!cmd_arg_result(s, argv, i, NULL)) return CMD_ERR;
  for (int i = 1; i < argc; i++) {
    const cmd_result *r = cmd_result_find(s, argv[i]);
    if (!r) continue; /* named twice */
    char slot[96];
    cmd_result_slot(r, slot, sizeof slot);
    if (r->kind == &cmd_kind_run) {
      cmd_res_run *v = r->value;
      if (v->run == s->run) v->run = NULL; /* the session's last run stays */
    }
    if (r->kind == &cmd_kind_drun) { /* the same on a description */
      cmd_res_drun *v = r->value;
      if (v->run == cmd_drive_last_run(s)) v->run = NULL;
    }
    size_t b = r->kind->bytes ? r->kind->bytes(r->value) : r->kind->size;
    char nm[64], mb[32];
    snprintf(nm, sizeof nm, "%s", r->name);
    const char *kind = r->kind->name;
    cmd_result_drop(s, r);
    cmd_journal_release(s, slot);
    if (!s->quiet) fprintf(s->out, "dropped %s %s (%s)\n", kind, nm, fmt_bytes(b, mb, sizeof mb));
  }
  return CMD_OK;
}

static const cmd_syntax drop_syntax[] = {{NULL, "result...", NULL, NULL}, {NULL, NULL, NULL, NULL}};

int cmd_compare(cmd_session *s, int argc, char **argv); /* cmd_compare.c */
extern const cmd_syntax cmd_compare_syntax[];

static const cmd_def cmds[] = {
    {"drop", "drop NAME...", "forget named results (show results lists them)",
     "Forgets the results named NAME (run T as NAME, limitcycle as NAME, sweep ... as\n"
     "NAME, branch cycle ... as NAME, fatigue ... as NAME) and the memory they hold; save no longer replays\n"
     "them unless a figure or file still written from them needs them.  The session's\n"
     "last run stays when it is the run dropped.  show results lists what is kept,\n"
     "with the memory each holds; set maxresults N bounds how many are named.\n"
     "branch steady|hopf|onset, sweep ... follow and basin take as NAME too.  On a\n"
     "drive description (drive load), run T as NAME and limitcycle ... as NAME keep\n"
     "the result with a copy of the drive it was computed on: show results and\n"
     "compare name the description's parameters in which results differ (axle.c),\n"
     "and a drive column when they are of different drives.\n"
     "Example:\n"
     "  run 1 as base; set Km -8000; run 1 as soft; drop base soft\n",
     cmd_drop, NULL, CMD_ARG_NONE, drop_syntax},
    {"compare", "compare A B", "two results' headline numbers side by side",
     "Prints the headline numbers of the named results A and B (runs, limit cycles,\n"
     "sweeps, fatigue counts)\n"
     "side by side with their difference B - A and the relative difference: for a\n"
     "run, over its second half (the start's transient left out), the extremes of\n"
     "w1, w2, twist and Mshaft, each wheel's stick fraction and stick phases, and the\n"
     "period from wheel 1's stick entries; for a cycle the period, the extremes, the\n"
     "free multipliers' moduli and the stick fractions; for a sweep the points\n"
     "computed, its stability boundaries and the range of sigma; for a fatigue count\n"
     "(fatigue ... as NAME) the life, the damage rate, the cycles and the largest\n"
     "stress range.  Above the table the\n"
     "parameters in which A and B differ.  Results of a drive description: the\n"
     "extremes of each inertia's rate, each shaft's twist and torque and each\n"
     "motor's torque, each contact's stick fraction, and the description's\n"
     "parameters (axle.c); results of two different drives are said to be so, and\n"
     "their rows compare the quantities of the same name.\n"
     "Example:\n"
     "  run 2 as base; set Km -8000; run 2 as soft; compare base soft\n",
     cmd_compare, NULL, CMD_ARG_NONE, cmd_compare_syntax},
    {NULL, NULL, NULL, NULL, NULL, NULL, 0, NULL}};

const cmd_family cmd_family_results = {"results", "Named results", cmds};
