/* Several one-parameter sweeps in one figure (plot.h, ss_compose_sweeps: plot
 * sweep of A B): above, when the sweeps ran transients, the attractor's max
 * (solid) and min (dashed) of a series; below, sigma, the tracked state's
 * largest real part, with sigma = 0 and each sweep's stability boundaries as
 * dotted lines; each sweep in its colour (ss_compose_run_color). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_compose_text.h"

ss_figure *ss_compose_sweeps(const ss_compose_sweep_in *in, int n, const ss_compose_opts *o,
                             char **caption, ss_error *err) {
  int ok = in && n >= 1 && n <= SS_COMPOSE_MAX_RUNS, att = 0;
  for (int i = 0; ok && i < n; i++) {
    ok = in[i].sp && in[i].r && !in[i].sp->p2 && in[i].sp->p1 == in[0].sp->p1 && in[i].label &&
         in[i].r->count > 0;
    att |= ok && in[i].kept >= 0;
  }
  if (!ok) {
    ss_error_set(err, SS_EINVAL, "sweeps side by side need 1 to %d one-parameter sweeps over "
                 "the same parameter, each with a label", SS_COMPOSE_MAX_RUNS);
    return NULL;
  }
  ss_figure *fig = ssi_new_figure(att ? 2 : 1, o->stop, err);
  if (!fig) return NULL;
  ss_panel *pa = att ? ss_figure_panel(fig, 0) : NULL, *ps = ss_figure_panel(fig, att ? 1 : 0);
  size_t nmax = 0;
  for (int i = 0; i < n; i++) nmax = in[i].r->count > nmax ? in[i].r->count : nmax;
  double *x = malloc(sizeof(double) * nmax), *y = malloc(sizeof(double) * nmax),
         *z = malloc(sizeof(double) * nmax);
  if (!x || !y || !z) {
    free(x), free(y), free(z);
    ss_figure_free(fig);
    return ssi_no_memory(err);
  }
  const ss_series_info *si = NULL;
  for (int i = 0; i < n; i++) {
    const ss_sweep_result *r = in[i].r;
    int c = ss_compose_run_color(i);
    for (size_t k = 0; k < r->count; k++) {
      const ss_sweep_point *pt = &r->pts[k];
      x[k] = pt->x1;
      y[k] = pt->done ? pt->sigma : NAN;
      if (in[i].kept >= 0) z[k] = pt->done ? pt->smax[in[i].kept] : NAN; /* above */
    }
    ss_style st = {.color = c, .width = 1.3, .marker = SS_MARKER_CIRCLE, .marker_size = 3.5};
    ss_panel_add_series(ps, x, y, r->count, &st, in[i].label);
    for (int b = 0; b < in[i].nbound; b++) {
      ss_style bs = {.color = c, .width = 0.9, .dash = SS_DASH_DOTTED};
      ss_panel_add_vline(ps, in[i].bound[b].x, &bs, NULL, NULL);
      if (pa) ss_panel_add_vline(pa, in[i].bound[b].x, &bs, NULL, NULL);
    }
    if (in[i].kept >= 0) {
      si = in[i].sp->series[in[i].kept];
      ss_style mx = {.color = c, .width = 1.3};
      ss_sbuf lb = SS_SBUF_INIT;
      ss_sb_printf(&lb, "%s, max", in[i].label);
      ss_panel_add_series(pa, x, z, r->count, &mx, ss_sb_str(&lb));
      for (size_t k = 0; k < r->count; k++)
        z[k] = r->pts[k].done ? r->pts[k].smin[in[i].kept] : NAN;
      ss_style mn = {.color = c, .width = 1.3, .dash = SS_DASH_DASHED};
      ss_sb_clear(&lb);
      ss_sb_printf(&lb, "%s, min", in[i].label);
      ss_panel_add_series(pa, x, z, r->count, &mn, ss_sb_str(&lb));
      ss_sb_free(&lb);
    }
  }
  free(x), free(y), free(z);
  ss_style zs = {.color = SS_COLOR_GREY, .width = 0.8};
  ss_panel_add_hline(ps, 0, &zs, NULL, NULL);
  ss_panel_set_ylabel(ps, "\u03c3, largest Re (1/s)");
  ss_sbuf xb = SS_SBUF_INIT;
  ssi_param_axis(&xb, in[0].sp->p1);
  ss_panel_set_xlabel(ps, ss_sb_str(&xb));
  ss_sb_free(&xb);
  ss_panel_set_legend(ps, SS_LEGEND_OUTSIDE);
  if (pa) {
    ss_sbuf yb = SS_SBUF_INIT;
    ss_sb_printf(&yb, "attractor's ");
    ssi_axis_label(&yb, si);
    ss_panel_set_ylabel(pa, ss_sb_str(&yb));
    ss_sb_free(&yb);
    ss_panel_set_legend(pa, SS_LEGEND_OUTSIDE);
  }
  ss_sbuf tb = SS_SBUF_INIT, cb = SS_SBUF_INIT;
  ss_sb_printf(&tb, "Sweeps of %s: ", in[0].sp->p1->name);
  for (int i = 0; i < n; i++) ss_sb_printf(&tb, "%s%s", i ? ", " : "", in[i].name);
  static const char *const color_names[] = {"blue", "vermillion", "green", "orange", "purple",
                                            "sky blue", "black", "grey"};
  ss_sb_printf(&cb, "%d sweeps of %s: sigma, the tracked state's largest real part%s, each "
                    "sweep's stability boundaries dotted; each sweep in its colour:", n,
               in[0].sp->p1->name,
               att ? "; above, the attractor's max (solid) and min (dashed) of the series kept" : "");
  for (int i = 0; i < n; i++)
    ss_sb_printf(&cb, "%s %s %s%s", i ? ";" : "", color_names[i], in[i].label,
                 in[i].r->partial ? " (partial)" : "");
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  return ssi_compose_done(fig, &tb, &cb, caption, err);
}
