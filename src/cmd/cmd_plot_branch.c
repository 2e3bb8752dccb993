/* plot branch and plot onset: the bifurcation diagram and the onset of
 * stick-slip over a second parameter (cmd_plot.h). */
#include <string.h>

#include "cmd_plot.h"
#include "cmd_drive.h"

/* The steady branch kept by branch steady belongs to the diagram of a branch
 * of cycles in the same parameter with the same other parameters. */
static int same_case(const ss_params *a, const ss_params *b, const ss_param_info *x) {
  ss_params q = *a;
  ss_param_set(&q, x, ss_param_get(b, x), NULL);
  return memcmp(&q, b, sizeof q) == 0;
}


ss_figure *plot_branch(cmd_session *s, const plot_opts *o, plot_job *j) {
  const cmd_res_branch_cycle *cb = cmd_result_value(s, &cmd_kind_branch_cycle);
  const cmd_res_branch_steady *sb = cmd_result_value(s, &cmd_kind_branch_steady);
  int nsteady = 0, ncycle = 0;
  for (int i = 0; i < o->nof; i++) {
    const cmd_result *r = cmd_result_find(s, o->of[i]);
    if (r->kind == &cmd_kind_branch_steady) sb = r->value, nsteady++;
    else cb = r->value, ncycle++;
  }
  /* of named branches: cycles side by side, or one steady branch with at most one of
   * cycles (the diagram as without names) */
  if (o->nof && !nsteady) return plot_of_branches(s, o, j);
  if (nsteady > 1 || (nsteady && ncycle > 1))
    return PLOT_FAIL(s, o->of_arg, "plot branch of NAMEs draws branches of cycles side by side, "
                     "or one steady branch (branch steady ... as NAME) with at most one branch "
                     "of cycles: %d steady and %d of cycles named", nsteady, ncycle);
  if (nsteady && !ncycle) cb = NULL;
  if (nsteady && ncycle && sb->b.nb > 0 &&
      (sb->b.param != cb->b.param || !same_case(&sb->p, &cb->p, cb->b.param)))
    return PLOT_FAIL(s, o->of_arg, "the steady branch and the branch of cycles named are of "
                     "different parameters or cases: one diagram holds one case");
  int hc = cb && cb->b.n >= 2;
  int hs = sb && sb->b.nb > 0 &&
           (!hc || (sb->b.param == cb->b.param && same_case(&sb->p, &cb->p, cb->b.param)));
  if (!hc && !hs)
    return PLOT_FAIL(s, -1, "no branch of cycles or steady states yet: use branch cycle or branch "
                           "steady first (help branch)");
  return ss_compose_branch(hc ? &cb->b : NULL, cb ? cb->label : "", hs ? &sb->b : NULL,
                           hc ? &cb->p : &sb->p, &j->co, &j->cap, &j->e);
}

/* ---- plot multipliers: the Floquet figure ---------------------------------------------- */

/* The last limit cycle's multipliers, or the last branch of cycles' when it
 * was kept after that cycle. */
/* plot multipliers of A B: the named cycles and branches of cycles on one plane. */
static ss_figure *plot_multipliers_of(cmd_session *s, const plot_opts *o, plot_job *j) {
  ss_compose_mult_in in[SS_COMPOSE_MAX_RUNS] = {{0}};
  const ss_params *ps[SS_COMPOSE_MAX_RUNS] = {0};
  ss_sbuf lab[SS_COMPOSE_MAX_RUNS];
  const char *suffix[SS_COMPOSE_MAX_RUNS] = {0};
  int n = o->nof;
  const ss_param_info *along = NULL; /* the branches' parameter (differs along them) */
  for (int i = 0; i < n; i++) {
    const cmd_result *r = cmd_result_find(s, o->of[i]);
    if (r->kind == &cmd_kind_cycle) {
      const cmd_res_cycle *c = r->value;
      in[i] = (ss_compose_mult_in){&c->orb, NULL, &c->p, o->of[i], NULL};
    } else {
      const cmd_res_branch_cycle *cb = r->value;
      if (cb->b.n < 1) return PLOT_FAIL(s, o->of_arg + i, "'%s' has no cycle to draw", o->of[i]);
      in[i] = (ss_compose_mult_in){NULL, &cb->b, &cb->p, o->of[i], NULL};
      suffix[i] = " (branch)";
      along = cb->b.param;
    }
    ps[i] = in[i].p;
  }
  plot_of_labels(o, ps, &along, along != NULL, suffix, lab, &in[0].label, sizeof in[0]);
  ss_figure *fig = ss_compose_multipliers_of(in, n, &j->co, &j->cap, &j->e);
  plot_of_labels_free(o, lab);
  return fig;
}

ss_figure *plot_multipliers(cmd_session *s, const plot_opts *o, plot_job *j) {
  if (o->nof > 1) return plot_multipliers_of(s, o, j);
  if (cmd_drive_desc(s) && !o->nof) return cmd_drive_plot_multipliers(s, o, j); /* its last cycle */
  const cmd_result *named = o->nof ? cmd_result_find(s, o->of[0]) : NULL;
  const cmd_result *cr = named ? (named->kind == &cmd_kind_cycle ? named : NULL)
                               : cmd_result_last(s, &cmd_kind_cycle);
  const cmd_result *br = named ? (named->kind == &cmd_kind_branch_cycle ? named : NULL)
                               : cmd_result_last(s, &cmd_kind_branch_cycle);
  const cmd_res_branch_cycle *cb = br ? br->value : NULL;
  if (cb && cb->b.n >= 1 && (!cr || br->serial > cr->serial))
    return ss_compose_multipliers(NULL, &cb->b, cb->label, &cb->p, &j->co, &j->cap, &j->e);
  if (!cr)
    return PLOT_FAIL(s, -1, "no cycle yet: use limitcycle (or branch cycle) first (help "
                            "limitcycle)");
  const cmd_res_cycle *c = cr->value;
  return ss_compose_multipliers(&c->orb, NULL, cr->name, &c->p, &j->co, &j->cap, &j->e);
}

/* ---- plot onset: the onset of stick-slip over a second parameter ------------------- */

/* plot onset of A B: the named onsets in the same two parameters, each in its colour. */
static ss_figure *plot_onsets(cmd_session *s, const plot_opts *o, plot_job *j) {
  ss_compose_onset_in in[SS_COMPOSE_MAX_RUNS] = {{0}};
  const ss_params *ps[SS_COMPOSE_MAX_RUNS] = {0};
  ss_sbuf lab[SS_COMPOSE_MAX_RUNS];
  int n = o->nof;
  for (int i = 0; i < n; i++) {
    const cmd_res_branch_onset *on = cmd_result_find(s, o->of[i])->value;
    if (on->o.n < 1)
      return PLOT_FAIL(s, o->of_arg + i, "'%s' has no row to draw", o->of[i]);
    if (i && (on->o.p1 != in[0].O->p1 || on->o.p2 != in[0].O->p2))
      return PLOT_FAIL(s, o->of_arg + i, "'%s' is an onset in %s over %s, '%s' in %s over %s: "
                       "one figure has one pair of axes", o->of[i], on->o.p1->name,
                       on->o.p2->name, o->of[0], in[0].O->p1->name, in[0].O->p2->name);
    int hc = ss_onset_hopf_curve(&on->o, &on->hopf);
    in[i] = (ss_compose_onset_in){&on->o, on->chart, &on->p, hc >= 0 ? &on->hopf.curves[hc] : NULL,
                                  on->tangent_M0, o->of[i], NULL};
    ps[i] = &on->p;
  }
  const ss_param_info *axes[2] = {in[0].O->p1, in[0].O->p2};
  plot_of_labels(o, ps, axes, 2, NULL, lab, &in[0].label, sizeof in[0]);
  ss_figure *fig = ss_compose_onsets(in, n, &j->co, &j->cap, &j->e);
  plot_of_labels_free(o, lab);
  return fig;
}

ss_figure *plot_onset(cmd_session *s, const plot_opts *o, plot_job *j) {
  if (o->nof > 1) return plot_onsets(s, o, j);
  const cmd_res_branch_onset *on = o->nof ? cmd_result_find(s, o->of[0])->value
                                          : cmd_result_value(s, &cmd_kind_branch_onset);
  if (!on || on->o.n < 1)
    return PLOT_FAIL(s, -1, "no onset curve yet: use branch onset first (help branch)");
  int hc = ss_onset_hopf_curve(&on->o, &on->hopf);
  if (on->chart) /* branch onset ... curves: the chart of the continued curves */
    return ss_compose_chart(on->chart, &on->o, &on->p, hc >= 0 ? &on->hopf.curves[hc] : NULL,
                            on->tangent_M0, &j->co, &j->cap, &j->e);
  return ss_compose_onset(&on->o, &on->p, hc >= 0 ? &on->hopf.curves[hc] : NULL, on->tangent_M0,
                          &j->co, &j->cap, &j->e);
}
