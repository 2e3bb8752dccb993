/* plot time and plot phase: figures of the last run (cmd_plot.h). */
#include <string.h>

#include "cmd_plot.h"

/* The last run's window [k0, k1] from the options, and the simulated time
 * at which the run starts (off); fails without a run of 2 points or more. */
static int last_run_window(cmd_session *s, const plot_opts *o, double *off, size_t *k0,
                           size_t *k1) {
  if (cmd_need_run(s)) return CMD_ERR;
  if (s->run->n < 2) return cmd_fail(s, -1, "the last run has fewer than 2 output points");
  *off = plot_run_offset(s);
  return plot_run_window(s, o, *off, k0, k1);
}

/* ---- plot time ----------------------------------------------------------------- */

/* Series and separators up to `to`: o->si, o->panel_of, o->ns, o->np. */
int plot_time_args(cmd_session *s, int argc, char **argv, plot_opts *o) {
  int ns = 0, np = 1, last_sep = 1;
  int i = 2;
  for (; i < argc && strcmp(argv[i], "to") != 0; i++) {
    if (strcmp(argv[i], "of") == 0) {
      if (ns == 0) break; /* the message below */
      if (last_sep) return -cmd_fail(s, i - 1, "`%s` must stand between series: an empty panel", SEP);
      o->ns = ns;
      o->np = np;
      return plot_of_args(s, argc, argv, i, o);
    }
    if (strcmp(argv[i], SEP) == 0) {
      if (last_sep)
        return -cmd_fail(s, i, "`%s` must stand between series: an empty panel", SEP);
      if (np == 8) return -cmd_fail(s, i, "at most 8 panels");
      np++;
      last_sep = 1;
      continue;
    }
    if (ns == PLOT_MAX_SERIES) return -cmd_fail(s, i, "at most %d series", PLOT_MAX_SERIES);
    if (cmd_arg_series(s, argv, i, &o->si[ns])) return -1;
    if (!o->si[ns]->eval)
      return -cmd_fail(s, i, "t is the time axis of every time history; name other series");
    o->panel_of[ns++] = np - 1;
    last_sep = 0;
  }
  if (ns == 0)
    return -cmd_fail(s, i < argc ? i : -1, "missing SERIES: name at least one (show series "
                                           "lists them), e.g. plot time w1 w2 to fig6.png");
  if (last_sep) return -cmd_fail(s, i - 1, "`%s` must stand between series: an empty panel", SEP);
  o->ns = ns;
  o->np = np;
  return 2;
}

ss_figure *plot_time(cmd_session *s, const plot_opts *o, plot_job *j) {
  if (o->nof) return plot_of(s, o, j, 0);
  if (last_run_window(s, o, &j->co.t_offset, &j->co.k0, &j->co.k1)) return NULL;
  j->co.partial = s->run_partial;
  return ss_compose_time(s->run, &j->co, &j->cap, &j->e);
}

/* ---- plot phase ---------------------------------------------------------------- */

/* The two series X Y before `to`: o->si[0], o->si[1]. */
int plot_phase_args(cmd_session *s, int argc, char **argv, plot_opts *o) {
  if (argc < 4 || strcmp(argv[2], "to") == 0 || strcmp(argv[3], "to") == 0 ||
      strcmp(argv[2], "of") == 0 || strcmp(argv[3], "of") == 0)
    return -cmd_fail(s, -1, "missing X Y: two series, e.g. plot phase w1 twist to fig9.png");
  if (cmd_arg_series(s, argv, 2, &o->si[0]) || cmd_arg_series(s, argv, 3, &o->si[1])) return -1;
  o->ns = 2;
  if (argc > 4 && strcmp(argv[4], "of") == 0) return plot_of_args(s, argc, argv, 4, o);
  if (argc > 4 && strcmp(argv[4], "to") != 0)
    return -cmd_fail(s, 4, "a phase portrait takes two series X Y, then `to FILE`");
  return 4;
}

ss_figure *plot_phase(cmd_session *s, const plot_opts *o, plot_job *j) {
  if (o->nof) return plot_of(s, o, j, 1);
  if (last_run_window(s, o, &j->co.t_offset, &j->co.k0, &j->co.k1)) return NULL;
  const ss_run *r = s->run;
  /* The periodic orbit computed for the run's parameters (limitcycle), drawn
   * exactly over the transient. */
  const ss_orbit *orb = NULL;
  const ss_run *path = NULL;
  for (const cmd_result *cr = NULL; (cr = cmd_result_next(s, &cmd_kind_cycle, cr));) {
    const cmd_res_cycle *c = cr->value;
    if (c->path && c->orb.verdict == SS_ORBIT_CYCLE && memcmp(&c->p, &r->p, sizeof r->p) == 0)
      orb = &c->orb, path = c->path;
  }
  return ss_compose_phase(r, orb, path, &j->co, &j->cap, &j->e);
}
