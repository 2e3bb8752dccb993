/* plot sweep: the last one-parameter sweep (the tracked equilibrium, its
 * stability, the attractor's range) or the last following sweep (cmd_plot.h). */
#include <string.h>

#include "cmd_plot.h"

/* The series to draw: asked, or the first one the sweep kept, or w1; *kept
 * its index among the kept ones (-1: not kept).  NULL after cmd_fail. */
static const ss_series_info *sweep_series(cmd_session *s, const plot_opts *o,
                                          const ss_sweep_spec *sp, int *kept) {
  *kept = -1;
  if (o->series) {
    const ss_series_info *si = ss_series_find(o->series);
    if (sp->drive_name[0]) { /* a description's sweep: the series it kept by name */
      si = sp->peaks && strcmp(sp->peaks->name, o->series) == 0 ? sp->peaks : NULL;
      for (int k = 0; k < sp->nseries && !si; k++)
        if (strcmp(sp->series[k]->name, o->series) == 0) si = sp->series[k];
      if (!si) {
        ss_sbuf lb = SS_SBUF_INIT;
        for (int k = 0; k < sp->nseries; k++)
          ss_sb_printf(&lb, "%s%s", k ? ", " : "", sp->series[k]->name);
        if (sp->peaks) ss_sb_printf(&lb, "%s%s (peaks)", lb.len ? ", " : "", sp->peaks->name);
        cmd_fail(s, o->series_arg, "the sweep of drive %s kept %s, not %s (sweep ... series %s "
                 "keeps it)", sp->drive_name, lb.len ? ss_sb_str(&lb) : "no series",
                 o->series, o->series);
        ss_sb_free(&lb);
        return NULL;
      }
    }
    if (si == sp->peaks) { /* an orbit diagram's series: its maxima are drawn */
      for (int k = 0; k < sp->nseries; k++)
        if (sp->series[k] == si) *kept = k;
      return si;
    }
    /* a sweep without a transient kept no attractor, whatever its series list */
    for (int k = 0; k < sp->nseries && sp->transient; k++)
      if (sp->series[k] == si) *kept = k;
    if (!sp->transient)
      fprintf(s->out, "plot sweep: the equilibrium's %s only; no attractor is drawn: the sweep "
                      "ran no transient (sweep ... transient T computes it)\n", si->name);
    if (sp->transient && *kept < 0) {
      ss_sbuf lb = SS_SBUF_INIT;
      for (int k = 0; k < sp->nseries; k++) ss_sb_printf(&lb, "%s%s", k ? ", " : "", sp->series[k]->name);
      cmd_fail(s, o->series_arg,
               "the sweep kept the attractor of %s only, not of %s (the equilibrium of "
               "%s alone would be drawn without it)",
               ss_sb_str(&lb), o->series, o->series);
      ss_sb_free(&lb);
      return NULL;
    }
    return si;
  }
  if (sp->peaks) { /* an orbit diagram: its maxima */
    for (int k = 0; k < sp->nseries; k++)
      if (sp->series[k] == sp->peaks) *kept = k;
    return sp->peaks;
  }
  if (sp->transient && sp->nseries > 0) {
    *kept = 0;
    return sp->series[0];
  }
  return ss_series_find("w1");
}

int plot_need_sweep(cmd_session *s, int two_d) {
  const cmd_res_sweep *res = cmd_result_value(s, &cmd_kind_sweep);
  if (!res || res->r.count == 0)
    return cmd_fail(s, -1, "no sweep yet: use sweep first (help sweep)");
  int is2 = res->spec.p2 != NULL;
  if (two_d && !is2)
    return cmd_fail(s, -1, "the last sweep is one-dimensional (over %s): plot sweep draws it; "
                           "plot map needs a sweep of two parameters",
                    res->spec.p1->name);
  if (!two_d && is2)
    return cmd_fail(s, -1, "the last sweep is a map over %s and %s: plot map draws it",
                    res->spec.p1->name, res->spec.p2->name);
  return CMD_OK;
}

ss_figure *plot_sweep(cmd_session *s, const plot_opts *o, plot_job *j) {
  const cmd_result *fr = cmd_result_last(s, &cmd_kind_follow);
  const cmd_result *sr = cmd_result_last(s, &cmd_kind_sweep);
  for (int i = 0; i < o->nof; i++) { /* a following sweep by name: alone */
    const cmd_result *r = cmd_result_find(s, o->of[i]);
    if (r->kind != &cmd_kind_follow) continue;
    if (o->nof > 1)
      return PLOT_FAIL(s, o->of_arg + i, "'%s' is a following sweep: plot sweep of %s draws it "
                       "alone (side by side: sweeps, sweep ... as NAME)", o->of[i], o->of[i]);
    fr = r, sr = NULL;
  }
  if (o->nof && sr) return plot_of_sweeps(s, o, j);
  /* a description's following sweep keeps no result: its plain sweep */
  if (fr && (o->nof || !s->drv) && (!sr || fr->serial > sr->serial)) {
    if (o->series) return PLOT_FAIL(s, o->series_arg, "a following sweep keeps w1 only: no series");
    /* the last following sweep: w1's max and min on the attractor, up and down */
    const cmd_res_follow *fv = fr->value;
    return ss_compose_follow(&fv->spec, &fv->r, &j->co, &j->cap, &j->e);
  }
  if (plot_need_sweep(s, 0)) return NULL;
  const cmd_res_sweep *res = sr->value;
  const ss_sweep_spec *sp = &res->spec;
  int kept;
  const ss_series_info *si = sweep_series(s, o, sp, &kept);
  if (!si) return NULL;
  return ss_compose_sweep(sp, &res->r, res->bound, res->nbound, si, kept, &j->co, &j->cap,
                          &j->e);
}
