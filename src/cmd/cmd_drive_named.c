/* Results of a drive description kept under a name (cmd_results.h: run T
 * as NAME and limitcycle ... as NAME after drive load): the run or cycle
 * with a copy of the drive it was computed on (cmd_drive.h), so that show
 * results, compare, plot ... of NAME, export ... of NAME and save work on
 * it after the session's drive has changed or another one is loaded.
 *
 * save replays each with the lines kept when it was made: drive load, the
 * friction treatment and solver settings, the description's parameters set
 * since it was loaded, (for a cycle found from the last run: that run), and
 * the command itself. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "cmd_args.h"
#include "cmd_drive.h"
#include "cmd_journal.h"
#include "cmd_results.h"
#include "stickslip/resultfile.h"

/* ---- What a run and a cycle of a description hold ----------------------------- */

static size_t run_mem(const ss_run *u) {
  if (!u) return 0;
  return sizeof *u + (u->sys ? sizeof *u->sys : 0) +
         u->n * (sizeof(double) * (1 + ss_run_stride(u)) + ss_run_contacts(u)) +
         u->nev * sizeof(ss_event);
}

/* Adds a stick phase [a, b] to the total time *ctx. */
static void add_span(double a, double b, void *ctx) { *(double *)ctx += b - a; }

/* The series compare shows of a description: each inertia's rate, each
 * elastic link's twist and torque, each motor's torque. */
static int headline_series(const cmd_dser *x) {
  if (strncmp(x->name, "w.", 2) == 0) return 1;
  if (x->link >= 0) return 1;
  return strcmp(x->unit, "Nm") == 0 && strchr(x->name, '.') && strcmp(x->name + strlen(x->name) - 2, ".M") == 0;
}

/* ---- run T as NAME on a description -------------------------------------------- */

static void drun_free(void *v) {
  cmd_res_drun *r = v;
  ss_run_free(r->run);
  free(r->drv);
  free(r->replay);
  r->run = NULL, r->drv = NULL, r->replay = NULL;
}

static const ss_params *drun_params(const void *v) {
  const cmd_res_drun *r = v;
  return r->run ? &r->run->p : NULL;
}

static size_t drun_bytes(const void *v) {
  const cmd_res_drun *r = v;
  return sizeof *r + cmd_drive_copy_bytes() + run_mem(r->run) +
         (r->replay ? strlen(r->replay) + 1 : 0);
}

static void drun_describe(const void *v, ss_sbuf *sb) {
  const cmd_res_drun *r = v;
  char a[32];
  ss_sb_printf(sb, "run %s s on drive %s, %zu points%s",
               ss_format_double(r->run->t_req, a, sizeof a), cmd_dv_desc(r->drv)->name,
               r->run->n, r->run->partial ? " (partial)" : "");
}

static int drun_write(FILE *f, const cmd_result *res) {
  const cmd_res_drun *r = res->value;
  return cmd_dv_write_csv(f, r->drv, NULL, 0);
}

/* Over the run's second half (the start's transient left out): the
 * extremes of the rates, twists and torques, each contact's stick fraction
 * and stick phases, and the period from the first contact's stick entries. */
static void drun_headline(const void *v, cmd_headline *h) {
  const cmd_res_drun *x = v;
  const ss_run *r = x->run;
  const ss_drive *d = cmd_dv_desc(x->drv);
  double t1 = r->t[r->n - 1], t0 = t1 / 2;
  size_t k0 = ss_run_index(r, t0);
  cmd_headline_add(h, "end time", "s", t1);
  double *buf = malloc(sizeof(double) * r->n);
  cmd_dser ds;
  for (int i = 1; buf && cmd_dv_series_at(x->drv, i, &ds); i++) {
    if (!headline_series(&ds)) continue;
    cmd_dv_series_fill(x->drv, r, ds.name, buf);
    double lo = INFINITY, hi = -INFINITY;
    for (size_t k = k0; k < r->n; k++) {
      if (buf[k] < lo) lo = buf[k];
      if (buf[k] > hi) hi = buf[k];
    }
    cmd_headline_range(h, ds.name, ds.unit, lo, hi);
  }
  free(buf);
  for (int c = 0; c < d->n_contacts; c++) {
    double time = 0;
    size_t count = ss_run_stick_spans(r, c, t0, t1, add_span, &time);
    char nm[48];
    snprintf(nm, sizeof nm, "stick fraction %s", d->contact[c].name);
    cmd_headline_add(h, nm, "", t1 > t0 ? time / (t1 - t0) : NAN);
    snprintf(nm, sizeof nm, "stick phases %s", d->contact[c].name);
    cmd_headline_add(h, nm, "", count);
  }
  double first = NAN, last = NAN;
  int nst = 0;
  for (size_t i = 0; i < r->nev; i++)
    if (r->ev[i].wheel == 0 && r->ev[i].kind == SS_EV_STICK && r->ev[i].t >= t0) {
      if (!nst++) first = r->ev[i].t;
      last = r->ev[i].t;
    }
  char nm[48];
  snprintf(nm, sizeof nm, "period (%s sticks)", d->n_contacts ? d->contact[0].name : "-");
  cmd_headline_add(h, nm, "s", nst >= 2 ? (last - first) / (nst - 1) : NAN);
}

static const struct cmd_drive *drun_drive(const void *v) { return ((const cmd_res_drun *)v)->drv; }

const cmd_result_kind cmd_kind_drun = {
    .name = "run", .size = sizeof(cmd_res_drun), .max = 1, .free = drun_free,
    .params = drun_params, .bytes = drun_bytes, .describe = drun_describe, .write = drun_write,
    .headline = drun_headline, .drive = drun_drive};

/* ---- limitcycle ... as NAME on a description ------------------------------------- */

static void dcycle_free(void *v) {
  cmd_res_dcycle *c = v;
  ss_orbit_free(&c->orb);
  ss_run_free(c->path);
  free(c->drv);
  free(c->replay);
  c->path = NULL, c->drv = NULL, c->replay = NULL;
}

static const ss_params *dcycle_params(const void *v) { return &((const cmd_res_dcycle *)v)->p; }

static size_t dcycle_bytes(const void *v) {
  const cmd_res_dcycle *c = v;
  size_t b = sizeof *c + cmd_drive_copy_bytes() + run_mem(c->path) +
             c->orb.nev * sizeof(ss_event) + c->orb.nseries * (sizeof(ss_orbit_series) +
                                                               sizeof(ss_series_info));
  for (size_t i = 0; i < c->orb.nseries; i++) b += c->orb.series[i].nturn * 2 * sizeof(double);
  return b + (c->replay ? strlen(c->replay) + 1 : 0);
}

static void dcycle_describe(const void *v, ss_sbuf *sb) {
  const cmd_res_dcycle *c = v;
  ss_sb_printf(sb, "cycle of %.6g s on drive %s, %s", c->orb.period, cmd_dv_desc(c->drv)->name,
               ss_fmt_orbit_verdict(&c->orb));
}

/* Its period on the fine grid, every series of the description. */
static int dcycle_write(FILE *f, const cmd_result *r) {
  const cmd_res_dcycle *c = r->value;
  if (!c->path) return -1;
  return cmd_dv_write_csv(f, c->drv, NULL, 0);
}

static void dcycle_headline(const void *v, cmd_headline *h) {
  const cmd_res_dcycle *c = v;
  const ss_orbit *o = &c->orb;
  const ss_drive *d = cmd_dv_desc(c->drv);
  cmd_headline_add(h, "period", "s", o->period);
  cmd_headline_add(h, "frequency", "Hz", o->freq);
  for (size_t i = 0; i < o->nseries; i++) {
    cmd_dser ds;
    if (!cmd_dv_dser_find(c->drv, o->series[i].si->name, &ds) || !headline_series(&ds)) continue;
    cmd_headline_range(h, ds.name, ds.unit, o->series[i].min, o->series[i].max);
  }
  cmd_headline_multipliers(h, o);
  for (int ci = 0; ci < d->n_contacts && ci < SS_SYS_NC_MAX; ci++) {
    char nm[48];
    snprintf(nm, sizeof nm, "stick fraction %s", d->contact[ci].name);
    cmd_headline_add(h, nm, "", o->stick_frac[ci]);
  }
}

static const struct cmd_drive *dcycle_drive(const void *v) {
  return ((const cmd_res_dcycle *)v)->drv;
}

const cmd_result_kind cmd_kind_dcycle = {
    .name = "cycle", .size = sizeof(cmd_res_dcycle), .max = 1, .free = dcycle_free,
    .params = dcycle_params, .bytes = dcycle_bytes, .describe = dcycle_describe,
    .write = dcycle_write, .headline = dcycle_headline, .drive = dcycle_drive};

/* ---- Keeping them ------------------------------------------------------------------ */

int cmd_drive_held(const cmd_session *s, const ss_run *r) {
  if (!r) return 0;
  for (const cmd_result *x = NULL; (x = cmd_result_next(s, &cmd_kind_drun, x));)
    if (((const cmd_res_drun *)x->value)->run == r) return 1;
  return 0;
}

/* The lines that load the drive of copy dv and set p's settings and the
 * parameters of d (the description as it was then), into f. */
static void setup_lines(FILE *f, const struct cmd_drive *dv, const ss_params *p,
                        const ss_drive *d) {
  char q[CMD_LINE_MAX] = "drive load ";
  cmd_quote(cmd_dv_replay(dv), q, sizeof q);
  fprintf(f, "%s\n", q);
  cmd_journal_settings(f, p);
  cmd_journal_drive_sets(f, cmd_dv_loaded(dv), d);
}

/* The replay lines of a result: its setup (and that of the run it started
 * from, run_T > 0), then the command argv. */
static char *replay_text(const struct cmd_drive *dv, const ss_params *p, const ss_drive *d,
                         const char *what, double run_T, const ss_params *run_p,
                         const ss_drive *run_d, int argc, char **argv) {
  char *text = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&text, &len);
  if (!f) return NULL;
  fprintf(f, "# %s on drive %s\n", what, cmd_dv_desc(dv)->name);
  if (run_T > 0) {
    char a[32];
    setup_lines(f, dv, run_p, run_d);
    fprintf(f, "run %s\n", ss_format_double(run_T, a, sizeof a));
    cmd_journal_settings(f, p);
    cmd_journal_drive_sets(f, run_d, d);
  } else {
    setup_lines(f, dv, p, d);
  }
  char *line = cmd_quote_args(argc, argv);
  fprintf(f, "%s\n", line ? line : "");
  free(line);
  if (fclose(f) != 0 || !line) {
    free(text);
    return NULL;
  }
  return text;
}

int cmd_drive_keep_run(cmd_session *s, const char *name, int argc, char **argv) {
  const ss_run *run = cmd_drive_last_run(s);
  if (!run) return CMD_ERR;
  cmd_res_drun v = {(ss_run *)run, cmd_drive_copy(s, run), 0, NULL};
  if (v.drv) {
    char what[96];
    snprintf(what, sizeof what, "run %s", name);
    v.replay = replay_text(v.drv, &run->p, cmd_dv_desc(v.drv), what, 0, NULL, NULL, argc, argv);
  }
  if (!v.drv || !v.replay) {
    free(v.drv), free(v.replay);
    return cmd_fail(s, -1, "out of memory: the run was not kept as %s", name);
  }
  /* the run stays the description's last run too; the result owns it */
  if (!cmd_result_keep_named(s, &cmd_kind_drun, name, &v))
    return cmd_fail(s, -1, "out of memory: the run was not kept as %s", name);
  return CMD_OK;
}

int cmd_drive_keep_cycle(cmd_session *s, const char *name, const ss_system *sys, ss_orbit *orb,
                         int from_run, int argc, char **argv) {
  /* one period on a fine grid, for plot time|phase ... of NAME and export */
  ss_params pp = s->p;
  pp.dt = fmin(s->p.dt, orb->period / 2000);
  pp.maxpoints = 1e6;
  ss_run *path = NULL;
  ss_error e = {0, ""};
  if (ss_sys_simulate(sys, &pp, &orb->sys_x0, orb->period, s->stop, NULL, NULL, &path, &e)) {
    ss_run_free(path);
    path = NULL;
  }
  cmd_res_dcycle v = {s->p, *orb, path, cmd_drive_copy(s, path), NULL};
  if (v.drv) {
    const ss_run *run = cmd_drive_last_run(s);
    char what[96];
    snprintf(what, sizeof what, "limit cycle %s", name);
    v.replay = replay_text(v.drv, &s->p, cmd_drive_desc(s), what, from_run ? run->t_req : 0,
                           from_run ? &run->p : NULL, from_run ? cmd_drive_run_desc(s) : NULL,
                           argc, argv);
  }
  memset(orb, 0, sizeof *orb); /* taken over */
  if (!v.drv || !v.replay) {
    dcycle_free(&v);
    return cmd_fail(s, -1, "out of memory: the cycle was not kept as %s", name);
  }
  if (!cmd_result_keep_named(s, &cmd_kind_dcycle, name, &v))
    return cmd_fail(s, -1, "out of memory: the cycle was not kept as %s", name);
  return CMD_OK;
}

const char *cmd_drive_result_replay(const cmd_result *r) {
  if (r->kind == &cmd_kind_drun) return ((const cmd_res_drun *)r->value)->replay;
  if (r->kind == &cmd_kind_dcycle) return ((const cmd_res_dcycle *)r->value)->replay;
  return NULL;
}

int cmd_drive_results_named(const cmd_session *s) {
  int n = 0;
  for (int i = 0; s->res && i < s->res->n; i++)
    n += s->res->r[i].named && cmd_drive_result_replay(&s->res->r[i]) != NULL;
  return n;
}

/* ---- export FILE [SERIES...] of NAME on a description ---------------------------- */

typedef struct export_ctx {
  const struct cmd_drive *dv;
  const char *const *names;
  int n;
} export_ctx;

static int write_export(FILE *f, void *ctx) {
  const export_ctx *x = ctx;
  return cmd_dv_write_csv(f, x->dv, x->names, x->n);
}

int cmd_drive_export_result(cmd_session *s, int argc, char **argv, int i, const cmd_result *r) {
  (void)argc;
  const struct cmd_drive *dv = r->kind->drive ? r->kind->drive(r->value) : NULL;
  if (!dv) {
    if (!r->kind->write)
      return cmd_fail(s, i + 1, "a %s has no table to export (its command's `to FILE` "
                                "writes it)", r->kind->name);
    return cmd_fail(s, i + 1, "'%s' is a %s of the paper's drive: drive load paper to export "
                    "it (the session's drive is %s)", r->name, r->kind->name,
                    cmd_drive_desc(s)->name);
  }
  const ss_run *run = r->kind == &cmd_kind_drun ? ((const cmd_res_drun *)r->value)->run
                                                 : ((const cmd_res_dcycle *)r->value)->path;
  if (!run) return cmd_fail(s, i + 1, "'%s' has no period on the grid to export", r->name);
  const char *names[CMD_ARGS_MAX];
  int n = 0;
  for (int k = 2; k < i; k++) {
    if (!cmd_dv_dser_find(dv, argv[k], NULL))
      return cmd_fail(s, k, "'%s' is not a series of drive %s (of %s): show lists them",
                      argv[k], cmd_dv_desc(dv)->name, r->name);
    names[n++] = argv[k];
  }
  export_ctx x = {dv, names, n};
  int to_stdout = cmd_is_stdout(argv[1]);
  if (to_stdout) cmd_data_to_stdout(s);
  if (cmd_write_atomic(s, 1, argv[1], write_export, &x)) return CMD_ERR;
  if (!to_stdout && !s->quiet)
    fprintf(s->out, "wrote %s: %zu rows of %d columns (the %s %s, drive %s)\n", argv[1], run->n,
            n ? n + 1 - (strcmp(names[0], "t") == 0) : cmd_dv_nseries(dv), r->kind->name, r->name,
            cmd_dv_desc(dv)->name);
  return CMD_OK;
}
