/* plot time ... of A B and plot phase X Y of A B: several named results in
 * one figure (cmd_plot.h).  A name is a run (run T as NAME) or a limit cycle
 * (limitcycle as NAME: one period of it); the legend names each by its name
 * and the parameters in which the results drawn differ; each keeps its
 * colour (ss_compose_run_color: its place in the list). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_drive.h"
#include "cmd_plot.h"

/* The run a result draws (a run, or a cycle's period), or NULL. */
static const ss_run *result_run(const cmd_result *r) {
  if (r->kind == &cmd_kind_run) return ((const cmd_res_run *)r->value)->run;
  if (r->kind == &cmd_kind_cycle) return ((const cmd_res_cycle *)r->value)->path;
  if (r->kind == &cmd_kind_drun) return ((const cmd_res_drun *)r->value)->run;
  if (r->kind == &cmd_kind_dcycle) return ((const cmd_res_dcycle *)r->value)->path;
  return NULL;
}

/* `of NAME...` of results of kind k1 or k2 (k1 NULL: runs and limit cycles). */
static int of_args(cmd_session *s, int argc, char **argv, int i, plot_opts *o,
                   const cmd_result_kind *k1, const cmd_result_kind *k2) {
  int first = i + 1;
  o->of_arg = first;
  o->nof = 0;
  for (i = first; i < argc && strcmp(argv[i], "to") != 0; i++) {
    if (o->nof == SS_COMPOSE_MAX_RUNS)
      return -cmd_fail(s, i, "at most %d results in one figure", SS_COMPOSE_MAX_RUNS);
    const cmd_result *r = cmd_result_find(s, argv[i]);
    if (k2 && r && r->kind != k1 && r->kind != k2)
      return -cmd_fail(s, i, "'%s' is a %s: plot %s draws a %s or a %s", argv[i], r->kind->name,
                       argv[1], k1->name, k2->name);
    if (!k2 || !r) r = cmd_arg_result(s, argv, i, k1);
    if (!r) return -1;
    const cmd_result_kind *k = k1;
    if (!k && !result_run(r) && !(r->kind == &cmd_kind_dcycle || r->kind == &cmd_kind_cycle))
      return -cmd_fail(s, i, "'%s' is a %s: plot %s draws runs (run T as NAME) and limit cycles "
                             "(limitcycle as NAME)", argv[i], r->kind->name, argv[1]);
    /* the series named are the session's drive's: the paper's or a description's */
    if (!k && s->drv && !r->kind->drive)
      return -cmd_fail(s, i, "'%s' is a %s of the paper's drive: its series are the paper's "
                       "(w1, twist, ...); drive load paper to draw it", argv[i], r->kind->name);
    if (!k && !s->drv && r->kind->drive)
      return -cmd_fail(s, i, "'%s' is a %s of drive %s: its series are the description's; "
                       "drive load %s to draw it", argv[i], r->kind->name,
                       cmd_result_drive_name(r), cmd_result_drive_name(r));
    for (int k = 0; k < o->nof; k++)
      if (strcmp(o->of[k], argv[i]) == 0)
        return -cmd_fail(s, i, "'%s' is named twice", argv[i]);
    o->of[o->nof++] = argv[i];
  }
  if (o->nof == 0)
    return -cmd_fail(s, first < argc ? first : -1,
                     "missing the NAMEs of results after 'of' (show results lists them)");
  return i;
}

void plot_of_labels(const plot_opts *o, const ss_params *const *ps,
                    const ss_param_info *const *skip, int nskip, const char *const *suffix,
                    ss_sbuf *lab, const char **out, size_t stride) {
  const ss_param_info *d[8], *dd[6];
  int nd = cmd_params_differ(ps, o->nof, d, 8), m = 0;
  for (int k = 0; k < nd && m < 6; k++) {
    int skipped = 0;
    for (int q = 0; q < nskip; q++) skipped |= d[k] == skip[q];
    if (!skipped) dd[m++] = d[k];
  }
  for (int i = 0; i < o->nof; i++) {
    lab[i] = (ss_sbuf)SS_SBUF_INIT;
    ss_sb_printf(&lab[i], "%s%s", o->of[i], suffix && suffix[i] ? suffix[i] : "");
    if (m) ss_sb_printf(&lab[i], ": "), cmd_params_text(ps[i], dd, m, &lab[i]);
    if (out) *(const char **)(void *)((char *)out + (size_t)i * stride) = ss_sb_str(&lab[i]);
  }
}

void plot_of_labels_free(const plot_opts *o, ss_sbuf *lab) {
  for (int i = 0; i < o->nof; i++) ss_sb_free(&lab[i]);
}

int plot_of_args(cmd_session *s, int argc, char **argv, int i, plot_opts *o) {
  return of_args(s, argc, argv, i, o, NULL, NULL);
}

int plot_sweep_args(cmd_session *s, int argc, char **argv, plot_opts *o) {
  if (argc > 2 && strcmp(argv[2], "of") == 0)
    return of_args(s, argc, argv, 2, o, &cmd_kind_sweep, &cmd_kind_follow);
  if (argc > 2 && strcmp(argv[2], "to") != 0)
    return -cmd_fail(s, 2, "usage: plot sweep [of NAME...] to FILE [series NAME]");
  return 2;
}

ss_figure *plot_of_sweeps(cmd_session *s, const plot_opts *o, plot_job *j) {
  ss_compose_sweep_in in[SS_COMPOSE_MAX_RUNS];
  const ss_params *ps[SS_COMPOSE_MAX_RUNS] = {0};
  ss_sbuf lab[SS_COMPOSE_MAX_RUNS];
  int n = o->nof;
  const ss_series_info *si = o->series ? ss_series_find(o->series) : NULL;
  for (int i = 0; i < n; i++) {
    const cmd_result *r = cmd_result_find(s, o->of[i]);
    const cmd_res_sweep *v = r->value;
    if (v->spec.p2)
      return PLOT_FAIL(s, o->of_arg + i, "'%s' is a map over %s and %s: plot map draws one",
                       o->of[i], v->spec.p1->name, v->spec.p2->name);
    if (i && v->spec.p1 != in[0].sp->p1)
      return PLOT_FAIL(s, o->of_arg + i, "'%s' sweeps %s, '%s' %s: side by side they sweep one "
                       "parameter", o->of[i], v->spec.p1->name, o->of[0], in[0].sp->p1->name);
    int kept = -1;
    for (int k = 0; v->spec.transient && k < v->spec.nseries; k++)
      if (si ? v->spec.series[k] == si : k == 0) kept = k;
    if (si && kept < 0 && v->spec.transient)
      return PLOT_FAIL(s, o->series_arg, "'%s' kept no attractor of %s", o->of[i], o->series);
    if (kept >= 0 && i && in[0].kept >= 0 &&
        v->spec.series[kept] != in[0].sp->series[in[0].kept])
      return PLOT_FAIL(s, o->of_arg + i, "'%s' kept the attractor of %s first, '%s' of %s: name "
                       "one with series NAME", o->of[i], v->spec.series[kept]->name, o->of[0],
                       in[0].sp->series[in[0].kept]->name);
    in[i] = (ss_compose_sweep_in){&v->spec, &v->r, v->bound, v->nbound, o->of[i], NULL, kept};
    ps[i] = &v->spec.base;
  }
  plot_of_labels(o, ps, NULL, 0, NULL, lab, &in[0].label, sizeof in[0]);
  ss_figure *fig = ss_compose_sweeps(in, n, &j->co, &j->cap, &j->e);
  plot_of_labels_free(o, lab);
  return fig;
}

/* `[of NAME...]` of a figure that draws the last result of kind k1 (or k2)
 * or several named ones. */
static int some_of(cmd_session *s, int argc, char **argv, plot_opts *o, const cmd_result_kind *k1,
                   const cmd_result_kind *k2) {
  if (argc > 2 && strcmp(argv[2], "of") == 0) return of_args(s, argc, argv, 2, o, k1, k2);
  if (argc > 2 && strcmp(argv[2], "to") != 0)
    return -cmd_fail(s, 2, "usage: plot %s [of NAME...] to FILE", argv[1]);
  return 2;
}

int plot_map_args(cmd_session *s, int argc, char **argv, plot_opts *o) {
  return some_of(s, argc, argv, o, &cmd_kind_sweep, NULL);
}
int plot_basin_args(cmd_session *s, int argc, char **argv, plot_opts *o) {
  return some_of(s, argc, argv, o, &cmd_kind_basin, NULL);
}
int plot_onset_args(cmd_session *s, int argc, char **argv, plot_opts *o) {
  return some_of(s, argc, argv, o, &cmd_kind_branch_onset, NULL);
}
int plot_multipliers_args(cmd_session *s, int argc, char **argv, plot_opts *o) {
  return some_of(s, argc, argv, o, &cmd_kind_cycle, &cmd_kind_branch_cycle);
}

int plot_branch_args(cmd_session *s, int argc, char **argv, plot_opts *o) {
  if (argc > 2 && strcmp(argv[2], "of") == 0)
    return of_args(s, argc, argv, 2, o, &cmd_kind_branch_cycle, &cmd_kind_branch_steady);
  if (argc > 2 && strcmp(argv[2], "to") != 0)
    return -cmd_fail(s, 2, "usage: plot branch [of NAME...] to FILE");
  return 2;
}

ss_figure *plot_of_branches(cmd_session *s, const plot_opts *o, plot_job *j) {
  const ss_cycle_branch *b[SS_COMPOSE_MAX_RUNS] = {0};
  const ss_params *ps[SS_COMPOSE_MAX_RUNS] = {0};
  const char *name[SS_COMPOSE_MAX_RUNS], *label[SS_COMPOSE_MAX_RUNS];
  ss_sbuf lab[SS_COMPOSE_MAX_RUNS];
  int n = o->nof;
  for (int i = 0; i < n; i++) {
    const cmd_res_branch_cycle *v = cmd_result_find(s, o->of[i])->value;
    if (v->b.n < 2)
      return PLOT_FAIL(s, o->of_arg + i, "'%s' has fewer than 2 points to draw", o->of[i]);
    if (i && v->b.param != b[0]->param)
      return PLOT_FAIL(s, o->of_arg + i, "'%s' is a branch in %s, '%s' in %s: side by side "
                       "they share one parameter", o->of[i], v->b.param->name, o->of[0],
                       b[0]->param->name);
    b[i] = &v->b, ps[i] = &v->p, name[i] = o->of[i];
  }
  /* the differing parameters, the continued one left out (its start differs) */
  plot_of_labels(o, ps, &b[0]->param, 1, NULL, lab, &label[0], sizeof label[0]);
  ss_figure *fig = ss_compose_branches(b, name, label, n, &j->co, &j->cap, &j->e);
  plot_of_labels_free(o, lab);
  return fig;
}

int plot_of_slots(cmd_session *s, const plot_opts *o, char slot[][96], int max) {
  int n = 0;
  for (int i = 0; i < o->nof && n < max; i++) {
    const cmd_result *r = cmd_result_find(s, o->of[i]);
    if (r) cmd_result_slot(r, slot[n++], 96);
  }
  return n;
}

/* The window of run r from the options' from/until (its own times), clamped;
 * fails when fewer than 2 points are in it. */
static int window(cmd_session *s, const plot_opts *o, const char *name, const ss_run *r,
                  size_t *k0, size_t *k1) {
  double t_end = r->t[r->n - 1];
  double a = o->have_from ? o->t0 : r->t[0], b = o->have_until ? o->t1 : t_end;
  if (b > t_end) b = t_end;
  *k0 = ss_run_index(r, a);
  if (r->t[*k0] < a && *k0 + 1 < r->n) ++*k0;
  *k1 = ss_run_index(r, b);
  if (r->t[*k1] > b && *k1 > 0) --*k1;
  if (*k1 <= *k0 || a >= t_end)
    return cmd_fail(s, -1, "%s: the window %g to %g s holds fewer than 2 of its points (it runs "
                           "from %g to %g s)", name, a, b, r->t[0], t_end);
  return CMD_OK;
}

ss_figure *plot_of(cmd_session *s, const plot_opts *o, plot_job *j, int phase) {
  ss_compose_run runs[SS_COMPOSE_MAX_RUNS];
  const ss_params *ps[SS_COMPOSE_MAX_RUNS] = {0};
  ss_sbuf lab[SS_COMPOSE_MAX_RUNS];
  int n = o->nof;
  for (int i = 0; i < n; i++) {
    const cmd_result *r = cmd_result_find(s, o->of[i]);
    const ss_run *run = r ? result_run(r) : NULL;
    if (!run || run->n < 2)
      return PLOT_FAIL(s, o->of_arg + i, "'%s' has no run of 2 points or more to draw", o->of[i]);
    runs[i] = (ss_compose_run){.run = run, .name = o->of[i]};
    if (window(s, o, o->of[i], run, &runs[i].k0, &runs[i].k1)) return NULL;
    ps[i] = &run->p;
  }
  /* the legend: NAME (the parameters in which they differ) */
  const char *suffix[SS_COMPOSE_MAX_RUNS] = {0};
  for (int i = 0; i < n; i++)
    suffix[i] = cmd_result_find(s, o->of[i])->kind == &cmd_kind_cycle ? " (cycle)" : "";
  plot_of_labels(o, ps, NULL, 0, suffix, lab, &runs[0].label, sizeof runs[0]);
  for (int i = 0; i < n; i++) runs[i].caption = runs[i].label;
  ss_figure *fig = phase ? ss_compose_phase_runs(runs, n, &j->co, &j->cap, &j->e)
                         : ss_compose_time_runs(runs, n, &j->co, &j->cap, &j->e);
  plot_of_labels_free(o, lab);
  return fig;
}

/* ---- On drive descriptions ---------------------------------------------------- */

ss_figure *plot_of_drive(cmd_session *s, const plot_opts *o, plot_job *j, int phase) {
  ss_compose_run runs[SS_COMPOSE_MAX_RUNS];
  const cmd_result *rs[SS_COMPOSE_MAX_RUNS] = {0};
  ss_sbuf lab[SS_COMPOSE_MAX_RUNS], cap[SS_COMPOSE_MAX_RUNS];
  int n = o->nof, ns = phase ? 2 : o->ns;
  ss_series_info si[PLOT_MAX_SERIES];
  const ss_series_info *sip[PLOT_MAX_SERIES];
  const double *vals[SS_COMPOSE_MAX_RUNS][PLOT_MAX_SERIES];
  double *buf[SS_COMPOSE_MAX_RUNS] = {0};
  ss_figure *fig = NULL;
  for (int i = 0; i < n; i++) {
    const cmd_result *r = rs[i] = cmd_result_find(s, o->of[i]);
    const ss_run *run = result_run(r);
    const struct cmd_drive *dv = r->kind->drive(r->value);
    if (!run || run->n < 2) {
      cmd_fail(s, o->of_arg + i, "'%s' has no run of 2 points or more to draw", o->of[i]);
      goto done;
    }
    runs[i] = (ss_compose_run){.run = run, .name = o->of[i]};
    if (window(s, o, o->of[i], run, &runs[i].k0, &runs[i].k1)) goto done;
    buf[i] = malloc(sizeof(double) * run->n * (size_t)ns);
    if (!buf[i]) {
      cmd_fail(s, -1, "out of memory");
      goto done;
    }
    for (int k = 0; k < ns; k++) {
      cmd_dser ds;
      if (!cmd_dv_dser_find(dv, o->dname[k], &ds)) {
        cmd_fail(s, o->dname_arg[k], "'%s' is not a series of drive %s (of %s): show lists a "
                  "drive's series once it is loaded", o->dname[k], cmd_dv_desc(dv)->name,
                  o->of[i]);
        goto done;
      }
      if (i == 0) {
        /* the first result's series name the axes (the same name in each) */
        static char desc[PLOT_MAX_SERIES][128];
        snprintf(desc[k], sizeof desc[k], "%s", ds.desc);
        si[k] = (ss_series_info){o->dname[k], ds.unit, o->dname[k], desc[k], NULL, NULL};
        sip[k] = &si[k];
      } else if (strcmp(ds.unit, si[k].unit) != 0) {
        cmd_fail(s, o->dname_arg[k], "'%s' is in %s in %s but in %s in %s: one axis takes one "
                  "unit", o->dname[k], si[k].unit, o->of[0], ds.unit, o->of[i]);
        goto done;
      }
      double *v = buf[i] + run->n * (size_t)k;
      cmd_dv_series_fill(dv, run, o->dname[k], v);
      vals[i][k] = v;
    }
    runs[i].values = vals[i];
  }
  cmd_diff dd;
  cmd_results_differ(rs, n, &dd);
  for (int i = 0; i < n; i++) {
    lab[i] = (ss_sbuf)SS_SBUF_INIT;
    cap[i] = (ss_sbuf)SS_SBUF_INIT;
    int cyc = rs[i]->kind == &cmd_kind_dcycle;
    ss_sb_printf(&lab[i], "%s%s", o->of[i], cyc ? " (cycle)" : "");
    ss_sb_printf(&cap[i], "%s (%s of drive %s)", o->of[i], cyc ? "one period of a limit cycle"
                 : "run", cmd_result_drive_name(rs[i]));
    if (dd.n) {
      ss_sb_printf(&lab[i], ": "), cmd_diff_text(&dd, rs[i], &lab[i]);
      ss_sb_printf(&cap[i], ": "), cmd_diff_text(&dd, rs[i], &cap[i]);
    }
    runs[i].label = ss_sb_str(&lab[i]);
    runs[i].caption = ss_sb_str(&cap[i]);
  }
  ss_compose_opts co = j->co;
  ss_sbuf tb = SS_SBUF_INIT; /* the title names the drive (or each one's) */
  if (!co.title) {
    ss_sb_printf(&tb, "%s of ", phase ? "Phase portraits" : "Time histories");
    for (int i = 0; i < n; i++)
      ss_sb_printf(&tb, "%s%s%s%s%s", i ? ", " : "", o->of[i], dd.drives ? " (" : "",
                   dd.drives ? cmd_result_drive_name(rs[i]) : "", dd.drives ? ")" : "");
    if (!dd.drives) ss_sb_printf(&tb, " on drive %s", cmd_result_drive_name(rs[0]));
    co.title = ss_sb_str(&tb);
  }
  co.nseries = ns;
  for (int k = 0; k < ns; k++) co.series[k] = sip[k], co.panel_of[k] = phase ? 0 : o->panel_of[k];
  co.npanels = phase ? 1 : o->np;
  fig = phase ? ss_compose_phase_runs(runs, n, &co, &j->cap, &j->e)
              : ss_compose_time_runs(runs, n, &co, &j->cap, &j->e);
  for (int i = 0; i < n; i++) ss_sb_free(&lab[i]), ss_sb_free(&cap[i]);
  ss_sb_free(&tb);
done:
  for (int i = 0; i < n; i++) free(buf[i]);
  return fig;
}
