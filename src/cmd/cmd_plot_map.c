/* plot map and plot basin: the last two-parameter sweep as a stability map
 * or a growth-rate heatmap, and the last basin of attraction (cmd_plot.h). */
#include <string.h>

#include "cmd_plot.h"

/* a and b are the same case but for the parameters x and y */
static int same_case2(const ss_params *a, const ss_params *b, const ss_param_info *x,
                      const ss_param_info *y) {
  ss_params q = *a;
  ss_param_set(&q, x, ss_param_get(b, x), NULL);
  ss_param_set(&q, y, ss_param_get(b, y), NULL);
  return memcmp(&q, b, sizeof q) == 0;
}

/* The curves continued in the map's two parameters for the same other
 * parameters: the last branch hopf, the last branch onset (NULL: none). */
static void map_results(const cmd_session *s, const ss_sweep_spec *sp, const ss_bif2 **H,
                        const ss_onset **O) {
  const cmd_res_branch_hopf *bh = cmd_result_value(s, &cmd_kind_branch_hopf);
  const cmd_res_branch_onset *bo = cmd_result_value(s, &cmd_kind_branch_onset);
  const ss_param_info *mx = sp->p1, *my = sp->p2;
#define SAME_CASE(P, A, B)                                                                \
  ((((A) == mx && (B) == my) || ((A) == my && (B) == mx)) && same_case2(P, &sp->base, mx, my))
  *H = bh && SAME_CASE(&bh->p, bh->b.p1, bh->b.p2) ? &bh->b : NULL;
  *O = bo && SAME_CASE(&bo->p, bo->o.p1, bo->o.p2) ? &bo->o : NULL;
#undef SAME_CASE
}

/* The map res with the curves kept for its case into in (cc: room for 8). */
static void map_in(const cmd_session *s, const cmd_res_sweep *res, const ss_c2c_curve **cc,
                   ss_compose_map_in *in) {
  const ss_sweep_spec *sp = &res->spec;
  const ss_bif2 *H;
  const ss_onset *O;
  map_results(s, sp, &H, &O);
  /* the curves of cycle bifurcations in the map's two parameters for the same other
   * parameters (branch lpc|ns|pd), and those of branch onset ... curves */
  int ncc = 0;
  for (const cmd_result *r = NULL; ncc < 6 && (r = cmd_result_next(s, &cmd_kind_branch_c2c, r));) {
    const cmd_res_branch_c2c *v = r->value;
    const ss_param_info *a = v->c.p1, *b = v->c.p2;
    if (((a == sp->p1 && b == sp->p2) || (a == sp->p2 && b == sp->p1)) &&
        same_case2(&v->p, &sp->base, sp->p1, sp->p2))
      cc[ncc++] = &v->c;
  }
  const cmd_res_branch_onset *bo = cmd_result_value(s, &cmd_kind_branch_onset);
  if (O && bo && bo->chart) {
    if (bo->chart->have_ns) cc[ncc++] = &bo->chart->ns;
    if (bo->chart->have_lpc) cc[ncc++] = &bo->chart->lpc;
  }
  *in = (ss_compose_map_in){sp, &res->r, H, O, cc, ncc, NULL, NULL};
}

/* Fails unless the map of result i (name, argument a) is a whole map. */
static int map_whole(cmd_session *s, const cmd_res_sweep *res, const char *name, int a) {
  if (!res->spec.p2)
    return cmd_fail(s, a, "'%s' is a sweep of one parameter (%s): plot sweep of %s draws it",
                    name, res->spec.p1->name, name);
  const ss_sweep_result *sw = &res->r;
  if (sw->first != 0 || sw->count != sw->total)
    return cmd_fail(s, a, "%s holds part %zu..%zu of %zu points: a map needs all",
                    name[0] ? name : "the last sweep", sw->first, sw->first + sw->count, sw->total);
  return CMD_OK;
}

/* plot map of A B: the named maps over the same two parameters, stacked. */
static ss_figure *plot_maps(cmd_session *s, const plot_opts *o, plot_job *j) {
  ss_compose_map_in in[SS_COMPOSE_MAX_GRIDS] = {{0}};
  const ss_c2c_curve *cc[SS_COMPOSE_MAX_GRIDS][8];
  const ss_params *ps[SS_COMPOSE_MAX_GRIDS] = {0};
  ss_sbuf lab[SS_COMPOSE_MAX_GRIDS];
  int n = o->nof;
  if (n > SS_COMPOSE_MAX_GRIDS)
    return PLOT_FAIL(s, o->of_arg + SS_COMPOSE_MAX_GRIDS, "plot map draws at most %d maps in "
                     "one figure (a panel each)", SS_COMPOSE_MAX_GRIDS);
  for (int i = 0; i < n; i++) {
    const cmd_res_sweep *res = cmd_result_find(s, o->of[i])->value;
    if (map_whole(s, res, o->of[i], o->of_arg + i)) return NULL;
    const ss_sweep_spec *sp = &res->spec, *sp0 = in[0].sp;
    if (i && (sp->p1 != sp0->p1 || sp->p2 != sp0->p2))
      return PLOT_FAIL(s, o->of_arg + i, "'%s' is a map over %s and %s, '%s' over %s and %s: "
                       "maps side by side share their two parameters", o->of[i], sp->p1->name,
                       sp->p2->name, o->of[0], sp0->p1->name, sp0->p2->name);
    map_in(s, res, cc[i], &in[i]);
    in[i].name = o->of[i];
    ps[i] = &sp->base;
  }
  const ss_param_info *axes[2] = {in[0].sp->p1, in[0].sp->p2};
  plot_of_labels(o, ps, axes, 2, NULL, lab, &in[0].label, sizeof in[0]);
  ss_figure *fig = ss_compose_maps(in, n, &j->co, &j->cap, &j->e);
  plot_of_labels_free(o, lab);
  return fig;
}

ss_figure *plot_map(cmd_session *s, const plot_opts *o, plot_job *j) {
  if (o->nof > 1) return plot_maps(s, o, j);
  if (!o->nof && plot_need_sweep(s, 1)) return NULL;
  const cmd_res_sweep *res = o->nof ? cmd_result_find(s, o->of[0])->value
                                    : cmd_result_value(s, &cmd_kind_sweep);
  if (map_whole(s, res, o->nof ? o->of[0] : "", o->nof ? o->of_arg : -1)) return NULL;
  const ss_c2c_curve *cc[8];
  ss_compose_map_in in;
  map_in(s, res, cc, &in);
  return ss_compose_map_curves(in.sp, in.sw, in.bif2, in.onset, in.cc, in.ncc, &j->co, &j->cap,
                               &j->e);
}

/* ---- plot basin ------------------------------------------------------------------ */

/* plot basin of A B: the named basins over the same two coordinates, stacked. */
static ss_figure *plot_basins(cmd_session *s, const plot_opts *o, plot_job *j) {
  ss_compose_basin_in in[SS_COMPOSE_MAX_GRIDS] = {{0}};
  const ss_params *ps[SS_COMPOSE_MAX_GRIDS] = {0};
  ss_sbuf lab[SS_COMPOSE_MAX_GRIDS];
  int n = o->nof;
  if (n > SS_COMPOSE_MAX_GRIDS)
    return PLOT_FAIL(s, o->of_arg + SS_COMPOSE_MAX_GRIDS, "plot basin draws at most %d basins "
                     "in one figure (a panel each)", SS_COMPOSE_MAX_GRIDS);
  for (int i = 0; i < n; i++) {
    const cmd_res_basin *res = cmd_result_find(s, o->of[i])->value;
    const ss_basin_spec *sp = &res->spec, *sp0 = in[0].sp;
    const ss_basin_result *r = &res->r;
    if (r->first != 0 || r->count != r->total)
      return PLOT_FAIL(s, o->of_arg + i, "%s holds part %zu..%zu of %zu points: the figure "
                       "needs all", o->of[i], r->first, r->first + r->count, r->total);
    if (r->ncat > 16)
      return PLOT_FAIL(s, o->of_arg + i, "%s has %d categories: the figure shows at most 16",
                       o->of[i], r->ncat);
    if (i && (strcmp(ss_basin_spec_name(sp, 1), ss_basin_spec_name(sp0, 1)) != 0 ||
              strcmp(ss_basin_spec_name(sp, 2), ss_basin_spec_name(sp0, 2)) != 0))
      return PLOT_FAIL(s, o->of_arg + i, "'%s' is a basin over %s and %s, '%s' over %s and %s: "
                       "basins side by side share their two coordinates", o->of[i],
                       ss_basin_spec_name(sp, 1), ss_basin_spec_name(sp, 2), o->of[0],
                       ss_basin_spec_name(sp0, 1), ss_basin_spec_name(sp0, 2));
    in[i] = (ss_compose_basin_in){sp, r, o->of[i], NULL};
    ps[i] = &sp->base;
  }
  plot_of_labels(o, ps, NULL, 0, NULL, lab, &in[0].label, sizeof in[0]);
  ss_figure *fig = ss_compose_basins(in, n, &j->co, &j->cap, &j->e);
  plot_of_labels_free(o, lab);
  return fig;
}

ss_figure *plot_basin(cmd_session *s, const plot_opts *o, plot_job *j) {
  if (o->nof > 1) return plot_basins(s, o, j);
  const cmd_res_basin *res = o->nof ? cmd_result_find(s, o->of[0])->value
                                    : cmd_result_value(s, &cmd_kind_basin);
  if (!res) return PLOT_FAIL(s, -1, "no basin yet: use basin first (help basin)");
  const ss_basin_spec *sp = &res->spec;
  const ss_basin_result *r = &res->r;
  if (r->first != 0 || r->count != r->total)
    return PLOT_FAIL(s, -1, "the last basin holds part %zu..%zu of %zu points: the figure needs all",
                    r->first, r->first + r->count, r->total);
  if (r->ncat > 16)
    return PLOT_FAIL(s, -1, "the basin has %d categories: the figure shows at most 16", r->ncat);
  return ss_compose_basin(sp, r, &j->co, &j->cap, &j->e);
}
