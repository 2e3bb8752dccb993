/* Several branches of cycles in one figure (plot.h, ss_compose_branches:
 * plot branch of A B): above, the max and min of w1 on each cycle against the
 * parameter, solid where the cycle is stable and dashed where not; below, the
 * largest free Floquet multiplier's modulus with |mu| = 1; each branch in its
 * colour (ss_compose_run_color). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_compose_text.h"

/* The points of b with value v(pt), split into a stable and an unstable
 * curve (NaN where the other holds; a change joined at its point). */
static void split_add(ss_panel *pa, const ss_cycle_branch *b, int which, int color,
                      const char *label, double *x, double *ys, double *yu) {
  for (size_t k = 0; k < b->n; k++) {
    const ss_cycle_point *pt = &b->pt[k];
    double v = which == 0 ? pt->w1_max : which == 1 ? pt->w1_min : pt->mu_max;
    int st = pt->stability == SS_STAB_STABLE;
    int st_prev = k > 0 && b->pt[k - 1].stability == SS_STAB_STABLE;
    int st_next = k + 1 < b->n && b->pt[k + 1].stability == SS_STAB_STABLE;
    x[k] = pt->lambda;
    ys[k] = st || st_prev || st_next ? v : NAN;
    yu[k] = !st || !st_prev || !st_next ? v : NAN;
    if (st && (k == 0 || st_prev) && (k + 1 == b->n || st_next)) yu[k] = NAN;
    if (!st && (k == 0 || !st_prev) && (k + 1 == b->n || !st_next)) ys[k] = NAN;
  }
  ss_style s1 = {.color = color, .width = 1.4};
  ss_style s2 = {.color = color, .width = 1.4, .dash = SS_DASH_DASHED};
  ss_panel_add_series(pa, x, ys, b->n, &s1, label);
  ss_panel_add_series(pa, x, yu, b->n, &s2, NULL);
}

ss_figure *ss_compose_branches(const ss_cycle_branch *const *b, const char *const *name,
                               const char *const *label, int n, const ss_compose_opts *o,
                               char **caption, ss_error *err) {
  int ok = b && n >= 1 && n <= SS_COMPOSE_MAX_RUNS;
  for (int i = 0; ok && i < n; i++) ok = b[i] && b[i]->n >= 2 && b[i]->param == b[0]->param && label[i];
  if (!ok) {
    ss_error_set(err, SS_EINVAL, "branches side by side need 1 to %d branches of 2 points or "
                 "more in the same parameter, each with a label", SS_COMPOSE_MAX_RUNS);
    return NULL;
  }
  ss_figure *fig = ssi_new_figure(2, o->stop, err);
  if (!fig) return NULL;
  ss_panel *pa = ss_figure_panel(fig, 0), *pm = ss_figure_panel(fig, 1);
  ss_panel_set_height(pm, 0.45);
  size_t nmax = 0;
  for (int i = 0; i < n; i++) nmax = b[i]->n > nmax ? b[i]->n : nmax;
  double *x = malloc(sizeof(double) * nmax), *ys = malloc(sizeof(double) * nmax),
         *yu = malloc(sizeof(double) * nmax);
  if (!x || !ys || !yu) {
    free(x), free(ys), free(yu);
    ss_figure_free(fig);
    return ssi_no_memory(err);
  }
  for (int i = 0; i < n; i++) {
    int c = ss_compose_run_color(i);
    split_add(pa, b[i], 0, c, label[i], x, ys, yu);
    split_add(pa, b[i], 1, c, NULL, x, ys, yu);
    split_add(pm, b[i], 2, c, NULL, x, ys, yu);
  }
  free(x), free(ys), free(yu);
  ss_style one = {.color = SS_COLOR_GREY, .width = 0.8};
  ss_panel_add_hline(pm, 1, &one, NULL, NULL);
  ss_panel_set_ylabel(pa, SSI_PHID "<sub>1</sub> max, min (rad/s)");
  ss_panel_set_ylabel(pm, "|\u03bc|<sub>max</sub>");
  ss_sbuf xb = SS_SBUF_INIT;
  ssi_param_axis(&xb, b[0]->param);
  ss_panel_set_xlabel(pm, ss_sb_str(&xb));
  ss_sb_free(&xb);
  ss_panel_set_legend(pa, SS_LEGEND_OUTSIDE);
  ss_panel_set_legend(pm, SS_LEGEND_NONE);
  ss_sbuf tb = SS_SBUF_INIT, cb = SS_SBUF_INIT;
  ss_sb_printf(&tb, "Branches of cycles in %s: ", b[0]->param->name);
  for (int i = 0; i < n; i++) ss_sb_printf(&tb, "%s%s", i ? ", " : "", name[i]);
  static const char *const color_names[] = {"blue", "vermillion", "green", "orange", "purple",
                                            "sky blue", "black", "grey"};
  ss_sb_printf(&cb, "%d branches of cycles in %s: the max and min of w1 on each cycle, solid "
                    "where it is stable, dashed where not; below, the largest free Floquet "
                    "multiplier's modulus with |mu| = 1; each branch in its colour:", n,
               b[0]->param->name);
  for (int i = 0; i < n; i++)
    ss_sb_printf(&cb, "%s %s %s (%zu points)", i ? ";" : "", color_names[i], label[i], b[i]->n);
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  return ssi_compose_done(fig, &tb, &cb, caption, err);
}
