/* Figures of grids (plot.h, figures of results): the stability map or the
 * growth-rate heatmap of a two-parameter sweep with the curves continued over
 * it, and the basins of attraction. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_compose_text.h"

/* The extent of an n1 x n2 grid of cells centred on the points from..to in
 * each direction (a single point, which is computed at from, gets a cell of
 * 1 % of its value, at least 1e-3, around it: basin w1 3 4 1 drew a cell over
 * 3 .. 4 for the one start at 3), ascending. */
static void grid_extent(int n1, int n2, double from1, double to1, double from2, double to2,
                        double *x0, double *x1, double *y0, double *y1) {
  if (n1 <= 1) to1 = from1;
  if (n2 <= 1) to2 = from2;
  double dx = n1 > 1 ? (to1 - from1) / (n1 - 1) : fmax(fabs(from1) * 0.01, 1e-3);
  double dy = n2 > 1 ? (to2 - from2) / (n2 - 1) : fmax(fabs(from2) * 0.01, 1e-3);
  *x0 = from1 - dx / 2, *x1 = to1 + dx / 2, *y0 = from2 - dy / 2, *y1 = to2 + dy / 2;
  if (*x0 > *x1) { double t = *x0; *x0 = *x1; *x1 = t; }
  if (*y0 > *y1) { double t = *y0; *y0 = *y1; *y1 = t; }
}

/* Adds to the map's panel the curves continued in the map's two parameters:
 * the Hopf and fold curves of H, the onset curves of O (each may be NULL).
 * Returns how many. */
static int c2c_series(ss_panel *pa, const ss_c2c_curve *c, int swap, const char *label);

static int map_curves(ss_panel *pa, const ss_bif2 *H, const ss_onset *O, const ss_sweep_spec *sp,
                      const ss_c2c_curve *const *cc, int ncc) {
  int nc = 0;
  const ss_param_info *mx = sp->p1;
  for (int k = 0; k < ncc; k++)
    nc += c2c_series(pa, cc[k], cc[k]->p1 != mx, NULL);
  if (H) {
    int swap = H->p1 != mx, shown[2] = {0, 0};
    for (int k = 0; k < H->ncurves; k++) {
      const ss_curve2 *c = &H->curves[k];
      double *x = malloc(sizeof(double) * (c->n ? c->n : 1)), *y = malloc(sizeof(double) * (c->n ? c->n : 1));
      if (x && y) {
        for (size_t j = 0; j < c->n; j++)
          x[j] = swap ? c->pt[j].x2 : c->pt[j].x1, y[j] = swap ? c->pt[j].x1 : c->pt[j].x2;
        int hopf = c->kind == SS_SP_HOPF;
        ss_style st = {.color = SS_COLOR_BLACK, .width = hopf ? 1.8 : 1.4,
                       .dash = hopf ? SS_DASH_SOLID : SS_DASH_DASHED};
        ss_panel_add_series(pa, x, y, c->n, &st,
                            shown[hopf]++ ? NULL
                            : hopf        ? "Hopf curve (continued)"
                                          : "fold of steady states (continued)");
        nc++;
      }
      free(x), free(y);
    }
  }
  if (O) {
    int swap = O->p1 != mx, n = O->n;
    double *x = malloc(sizeof(double) * n), *y = malloc(sizeof(double) * n),
           *x2 = malloc(sizeof(double) * n), *y2 = malloc(sizeof(double) * n);
    if (x && y && x2 && y2) {
      for (int i = 0; i < n; i++) {
        double a = O->pt[i].stick_min, f = O->pt[i].fold, b = O->pt[i].x2;
        x[i] = swap ? b : a, y[i] = swap ? a : b;
        x2[i] = swap ? b : f, y2[i] = swap ? f : b;
      }
      ss_style st = {.color = SS_COLOR_BLUE, .width = 1.8, .marker = SS_MARKER_DIAMOND,
                     .marker_size = 6};
      ss_style fs = {.color = SS_COLOR_VERMILLION, .width = 1.4, .dash = SS_DASH_DASHED,
                     .marker = SS_MARKER_TRIANGLE, .marker_size = 5};
      ss_panel_add_series(pa, x, y, (size_t)n, &st, "lowest stable stick-slip cycle (branch onset)");
      ss_panel_add_series(pa, x2, y2, (size_t)n, &fs, "fold of cycles (branch onset)");
      nc += 2;
    }
    free(x), free(y), free(x2), free(y2);
  }
  return nc;
}

/* The growth rate sigma of each point as a diverging heatmap (white at 0,
 * stable blue, unstable red, symmetric about 0: -zmax..zmax, NaN the
 * largest |sigma| of the map), and where sigma changes
 * sign along each row (linear interpolation) as markers. */
static void map_sigma(ss_panel *pa, const ss_sweep_result *sw, const double *z,
                      const double ext[4], double zmax) {
  int nx = sw->n1, ny = sw->n2;
  size_t n = (size_t)nx * (size_t)ny;
  if (isnan(zmax)) { /* the map's own scale */
    zmax = 0;
    for (size_t i = 0; i < n; i++)
      if (isfinite(z[i]) && fabs(z[i]) > zmax) zmax = fabs(z[i]);
    if (!(zmax > 0)) zmax = 1;
  }
  ss_panel_add_heatmap(pa, (size_t)nx, (size_t)ny, ext[0], ext[1], ext[2], ext[3], z, -zmax,
                       zmax, SS_CMAP_DIVERGING, "\u03c3 = max Re \u03bb (1/s)");
  double *bx = malloc(sizeof(double) * n), *by = malloc(sizeof(double) * n);
  size_t nb = 0;
  if (bx && by)
    for (int j = 0; j < ny; j++)
      for (int i = 0; i + 1 < nx; i++) {
        double a = z[j * nx + i], b = z[j * nx + i + 1];
        if (isfinite(a) && isfinite(b) && (a < 0) != (b < 0)) {
          const ss_sweep_point *pa_ = &sw->pts[j * nx + i], *pb_ = &sw->pts[j * nx + i + 1];
          bx[nb] = pa_->x1 + (pb_->x1 - pa_->x1) * a / (a - b);
          by[nb] = pa_->x2;
          nb++;
        }
      }
  if (nb) {
    ss_style bs = {.color = SS_COLOR_BLACK, .marker = SS_MARKER_DIAMOND,
                   .marker_size = 5, .no_line = 1}; /* black: seen on red, white and blue */
    ss_panel_add_series(pa, bx, by, nb, &bs, NULL); /* named in the title: a legend
                                                       would go outside the colour bar */
  }
  free(bx), free(by);
}

/* sigma (z) and the category (cat: 0 stable, 1 unstable, 2 no equilibrium,
 * -1 not computed) of each point; counts of each category. */
static void map_cells(const ss_sweep_result *sw, size_t n, double *z, int *cat, int counts[3],
                      int *has_none) {
  for (size_t i = 0; i < n; i++) {
    const ss_sweep_point *pt = &sw->pts[i];
    z[i] = pt->done ? pt->sigma : NAN;
    if (!pt->done) cat[i] = -1;
    else if (pt->tracked < 0) cat[i] = 2, *has_none = 1;
    else { /* stable when any state there is (issue 11): not only the tracked one */
      cat[i] = 1;
      for (int k = 0; k < pt->n_eq; k++)
        if (pt->eq[k].stable) cat[i] = 0;
    }
    if (cat[i] >= 0) counts[cat[i]]++;
  }
}

static void map_caption(ss_sbuf *cb, const ss_compose_opts *o, const ss_sweep_spec *sp,
                        const ss_sweep_result *sw, const int counts[3], int has_none,
                        int ncurves) {
  ss_sb_printf(cb, "Stability map over %s = %g..%g %s (%d points) and %s = %g..%g %s (%d points): ",
            sp->p1->name, sp->from1, sp->to1, sp->p1->unit, sw->n1, sp->p2->name, sp->from2,
            sp->to2, sp->p2->unit, sw->n2);
  if (o->sigma)
    ss_sb_printf(cb, "the largest real part sigma of the tracked equilibrium's eigenvalues "
                  "(1/s), sigma = 0 marked");
  else
    ss_sb_printf(cb, "stable %d, unstable %d%s points", counts[0], counts[1],
              has_none ? ", no equilibrium" : "");
  if (has_none && o->sigma) ss_sb_printf(cb, "; blank where no equilibrium was found");
  if (ncurves)
    ss_sb_printf(cb, "; over it %d continued curve%s (branch hopf, branch onset, branch "
                  "lpc|ns|pd)", ncurves,
              ncurves == 1 ? "" : "s");
  ssi_caption_spec_params(cb, sp);
}

ss_figure *ss_compose_map(const ss_sweep_spec *sp, const ss_sweep_result *sw, const ss_bif2 *bif2,
                          const ss_onset *onset, const ss_compose_opts *o, char **caption,
                          ss_error *err) {
  return ss_compose_map_curves(sp, sw, bif2, onset, NULL, 0, o, caption, err);
}

/* Draws map in (its grid, the curves over it) into pa, its axes labelled, the
 * panel's name (heading: markup, NULL none) atop its legend, sigma as a heatmap scaled to +-zmax (NaN: its own
 * largest |sigma|) or the categories (3 of them, no equilibrium among them,
 * when all3 or the map has such points); its caption into cb.  Returns 0 or
 * SS_ENOMEM. */
static int map_panel(ss_panel *pa, const ss_compose_map_in *in, const ss_compose_opts *o,
                     double zmax, int all3, const char *heading, ss_sbuf *cb) {
  const ss_sweep_spec *sp = in->sp;
  const ss_sweep_result *sw = in->sw;
  int nx = sw->n1, ny = sw->n2;
  size_t n = (size_t)nx * (size_t)ny;
  double *z = malloc(sizeof(double) * n);
  int *cat = malloc(sizeof(int) * n);
  if (!z || !cat) {
    free(z), free(cat);
    return SS_ENOMEM;
  }
  int has_none = 0, counts[3] = {0, 0, 0};
  map_cells(sw, n, z, cat, counts, &has_none);
  double e[4];
  grid_extent(nx, ny, sp->from1, sp->to1, sp->from2, sp->to2, &e[0], &e[1], &e[2], &e[3]);
  if (heading) ssi_legend_heading(pa, heading);
  if (o->sigma) {
    map_sigma(pa, sw, z, e, zmax);
  } else {
    const char *names[3] = {"stable equilibrium", "unstable equilibrium (self-excited)",
                            "no equilibrium found"};
    int colors[3] = {SS_COLOR_SKYBLUE, SS_COLOR_VERMILLION, SS_COLOR_GREY};
    ss_panel_add_categories(pa, (size_t)nx, (size_t)ny, e[0], e[1], e[2], e[3], cat,
                            has_none || all3 ? 3 : 2, colors, names);
  }
  free(z), free(cat);
  int ncurves = map_curves(pa, in->bif2, in->onset, sp, in->cc, in->ncc);
  if (ncurves) { /* the curves are clipped to the grid */
    ss_panel_set_xrange(pa, e[0], e[1]);
    ss_panel_set_yrange(pa, e[2], e[3]);
  }
  ss_sbuf xb = SS_SBUF_INIT, yb = SS_SBUF_INIT;
  ssi_param_axis(&xb, sp->p1);
  ssi_param_axis(&yb, sp->p2);
  ss_panel_set_xlabel(pa, ss_sb_str(&xb));
  ss_panel_set_ylabel(pa, ss_sb_str(&yb));
  ss_panel_set_grid(pa, 0);
  map_caption(cb, o, sp, sw, counts, has_none, ncurves);
  ss_sb_free(&xb), ss_sb_free(&yb);
  return 0;
}

/* The title of a map (tb): what it shows over the parameters. */
static void map_title(ss_sbuf *tb, const ss_sweep_spec *sp, const ss_compose_opts *o) {
  ss_sb_printf(tb, "%s over %s and %s%s",
            o->sigma ? "Growth rate \u03c3 of the tracked equilibrium"
                     : "Stability of the steady states (stable where any is)",
            sp->p1->symbol, sp->p2->symbol,
            o->sigma ? "; <span foreground=\"#000000\">\u25c6</span> \u03c3 = 0" : "");
}

static int whole_map(const ss_sweep_spec *sp, const ss_sweep_result *sw, ss_error *err) {
  if (sp->p2 && sw->first == 0 && sw->count == sw->total) return 1;
  ss_error_set(err, SS_EINVAL, "a map needs the whole grid of a sweep of two parameters");
  return 0;
}

ss_figure *ss_compose_map_curves(const ss_sweep_spec *sp, const ss_sweep_result *sw,
                                 const ss_bif2 *bif2, const ss_onset *onset,
                                 const ss_c2c_curve *const *cc, int ncc,
                                 const ss_compose_opts *o, char **caption, ss_error *err) {
  if (!whole_map(sp, sw, err)) return NULL;
  ss_figure *fig = ssi_new_figure(1, o->stop, err);
  if (!fig) return NULL;
  ss_compose_map_in in = {sp, sw, bif2, onset, cc, ncc, NULL, NULL};
  ss_sbuf tb = SS_SBUF_INIT, cb = SS_SBUF_INIT;
  if (map_panel(ss_figure_panel(fig, 0), &in, o, NAN, 0, NULL, &cb)) {
    ss_figure_free(fig), ss_sb_free(&cb);
    return ssi_no_memory(err);
  }
  map_title(&tb, sp, o);
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  return ssi_compose_done(fig, &tb, &cb, caption, err);
}

/* The union of the x extents of n grids (ext[i][0..1]) on every panel. */
static void shared_x(ss_figure *fig, int n, double ext[][4]) {
  double lo = ext[0][0], hi = ext[0][1];
  for (int i = 1; i < n; i++) lo = fmin(lo, ext[i][0]), hi = fmax(hi, ext[i][1]);
  for (int i = 0; i < n; i++) ss_panel_set_xrange(ss_figure_panel(fig, i), lo, hi);
}

ss_figure *ss_compose_maps(const ss_compose_map_in *in, int n, const ss_compose_opts *o,
                           char **caption, ss_error *err) {
  int ok = in && n >= 1 && n <= SS_COMPOSE_MAX_GRIDS;
  for (int i = 0; ok && i < n; i++)
    ok = in[i].label && whole_map(in[i].sp, in[i].sw, err) && in[i].sp->p1 == in[0].sp->p1 &&
         in[i].sp->p2 == in[0].sp->p2;
  if (!ok) {
    ss_error_set(err, SS_EINVAL, "maps side by side need 1 to %d whole maps over the same two "
                 "parameters, each with a label", SS_COMPOSE_MAX_GRIDS);
    return NULL;
  }
  /* one colour scale, one set of categories */
  double zmax = 0, ext[SS_COMPOSE_MAX_GRIDS][4];
  int all3 = 0;
  for (int i = 0; i < n; i++) {
    const ss_sweep_result *sw = in[i].sw;
    for (size_t k = 0; k < sw->count; k++) {
      const ss_sweep_point *pt = &sw->pts[k];
      if (pt->done && isfinite(pt->sigma)) zmax = fmax(zmax, fabs(pt->sigma));
      all3 |= pt->done && pt->tracked < 0;
    }
    const ss_sweep_spec *sp = in[i].sp;
    grid_extent(sw->n1, sw->n2, sp->from1, sp->to1, sp->from2, sp->to2, &ext[i][0], &ext[i][1],
                &ext[i][2], &ext[i][3]);
  }
  ss_figure *fig = ssi_new_figure(n, o->stop, err);
  if (!fig) return NULL;
  ss_sbuf tb = SS_SBUF_INIT, cb = SS_SBUF_INIT;
  for (int i = 0; i < n; i++) {
    ss_sb_printf(&cb, "%s%s %s: ", i ? "; " : "", ssi_panel_place(i, n), in[i].label);
    if (map_panel(ss_figure_panel(fig, i), &in[i], o, zmax > 0 ? zmax : 1, all3, in[i].label,
                  &cb)) {
      ss_figure_free(fig), ss_sb_free(&cb);
      return ssi_no_memory(err);
    }
  }
  shared_x(fig, n, ext);
  map_title(&tb, in[0].sp, o);
  for (int i = 0; i < n; i++) ss_sb_printf(&tb, "%s", i ? ", " : ": "), ss_sb_escape(&tb, in[i].name);
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  return ssi_compose_done(fig, &tb, &cb, caption, err);
}

/* ---- Basins ------------------------------------------------------------------------ */

/* The basin r of sp into pa: the category of each start state, one colour
 * each, and the base state marked when it lies on the grid; the panel's name
 * (heading: markup, NULL none) atop its legend; its extent into ext. */
static void basin_panel(ss_panel *pa, const ss_basin_spec *sp, const ss_basin_result *r,
                        const char *heading, double ext[4]) {
  int nx = sp->n1, ny = sp->n2;
  double x0, x1, y0, y1;
  grid_extent(nx, ny, sp->from1, sp->to1, sp->from2, sp->to2, &x0, &x1, &y0, &y1);
  ext[0] = x0, ext[1] = x1, ext[2] = y0, ext[3] = y1;
  /* colours: steady states light blue (then green), cycles vermillion, orange,
   * purple, blue; irregular black; unsettled grey; failed yellow */
  static const int steady_col[] = {SS_COLOR_SKYBLUE, SS_COLOR_GREEN};
  static const int cycle_col[] = {SS_COLOR_VERMILLION, SS_COLOR_ORANGE, SS_COLOR_PURPLE,
                                  SS_COLOR_BLUE};
  int colors[16], ns = 0, nc = 0;
  ss_sbuf names[16];
  const char *np[16];
  for (int k = 0; k < r->ncat; k++) {
    const ss_basin_cat *c = &r->cats[k];
    int kind = c->a.kind;
    colors[k] = kind == SS_ATT_STEADY      ? steady_col[ns++ % 2]
                : kind == SS_ATT_CYCLE     ? cycle_col[nc++ % 4]
                : kind == SS_ATT_IRREGULAR ? SS_COLOR_BLACK
                : kind == SS_ATT_UNSETTLED ? SS_COLOR_GREY
                                           : SS_COLOR_YELLOW;
    names[k] = (ss_sbuf)SS_SBUF_INIT;
    ss_sb_escape(&names[k], c->label);
    ss_sb_printf(&names[k], " (%zu)", c->count);
    np[k] = ss_sb_str(&names[k]);
  }
  if (heading) ssi_legend_heading(pa, heading);
  ss_panel_add_categories(pa, (size_t)nx, (size_t)ny, x0, x1, y0, y1, r->cat, r->ncat, colors, np);
  for (int k = 0; k < r->ncat; k++) ss_sb_free(&names[k]);
  /* the base state's own coordinates */
  double bx = ss_basin_base_value(sp, r, 1), by = ss_basin_base_value(sp, r, 2);
  if (bx >= x0 && bx <= x1 && by >= y0 && by <= y1) {
    ss_style ms = {.color = SS_COLOR_BLACK, .marker = SS_MARKER_PLUS, .marker_size = 9,
                   .width = 1.6};
    ss_panel_add_point(pa, bx, by, &ms, NULL, SS_ANCHOR_NE,
                       sp->base_state == SS_BASE_STEADY  ? "the steady state"
                       : sp->base_state == SS_BASE_GIVEN ? "the cycle's section state"
                       : sp->sys                         ? "the rolling state"
                                                         : "the initial state");
  }
  char xl[160], yl[160];
  snprintf(xl, sizeof xl, "%s (%s)", ss_basin_spec_label(sp, 1), ss_basin_spec_unit(sp, 1));
  snprintf(yl, sizeof yl, "%s (%s)", ss_basin_spec_label(sp, 2), ss_basin_spec_unit(sp, 2));
  ss_panel_set_xlabel(pa, xl);
  ss_panel_set_ylabel(pa, yl);
  ss_panel_set_grid(pa, 0);
}

/* The title of a basin figure (the first basin's drive or M0). */
static void basin_title(ss_sbuf *tb, const ss_basin_spec *sp) {
  char a1[48];
  if (sp->sys) {
    ss_sb_printf(tb, "Basins of attraction on drive ");
    ss_sb_escape(tb, sp->drive);
  } else {
    ss_sb_printf(tb, "Basins of attraction at M<sub>0</sub> = %s Nm",
                 ssi_plot_num(sp->base.M0, 6, a1, sizeof a1));
  }
}

static void basin_caption(ss_sbuf *cb, const ss_basin_spec *sp, const ss_basin_result *r) {
  ss_sb_printf(cb, "Basins over %s = %g..%g %s and %s = %g..%g %s (%d x %d start states, the "
                 "other coordinates from %s): the attractor each reaches after a %g s transient "
                 "and shooting:",
            ss_basin_spec_name(sp, 1), sp->from1, sp->to1, ss_basin_spec_unit(sp, 1),
            ss_basin_spec_name(sp, 2), sp->from2, sp->to2, ss_basin_spec_unit(sp, 2), sp->n1,
            sp->n2,
            sp->base_state == SS_BASE_STEADY  ? "the steady state"
            : sp->base_state == SS_BASE_GIVEN ? "a cycle's section state"
            : sp->sys                         ? "the rolling state"
                                              : "the initial state",
            sp->att.t_transient);
  for (int k = 0; k < r->ncat; k++)
    ss_sb_printf(cb, "%s %s (%zu)", k ? ";" : "", r->cats[k].label, r->cats[k].count);
  if (sp->sys) {
    ss_sb_printf(cb, "; drive %s, steady states numbered as equilibria lists them", sp->drive);
  } else {
    ss_sb_printf(cb, "; parameters: ");
    ssi_caption_params(cb, &sp->base);
  }
}

static int whole_basin(const ss_basin_result *r, ss_error *err) {
  if (r->first == 0 && r->count == r->total && r->ncat <= 16) return 1;
  ss_error_set(err, SS_EINVAL, "a basin figure needs the whole grid and at most 16 categories");
  return 0;
}

ss_figure *ss_compose_basin(const ss_basin_spec *sp, const ss_basin_result *r,
                            const ss_compose_opts *o, char **caption, ss_error *err) {
  if (!whole_basin(r, err)) return NULL;
  ss_figure *fig = ssi_new_figure(1, o->stop, err);
  if (!fig) return NULL;
  double ext[4];
  basin_panel(ss_figure_panel(fig, 0), sp, r, NULL, ext);
  ss_sbuf tb = SS_SBUF_INIT, cb = SS_SBUF_INIT;
  basin_title(&tb, sp);
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  basin_caption(&cb, sp, r);
  return ssi_compose_done(fig, &tb, &cb, caption, err);
}

ss_figure *ss_compose_basins(const ss_compose_basin_in *in, int n, const ss_compose_opts *o,
                             char **caption, ss_error *err) {
  int ok = in && n >= 1 && n <= SS_COMPOSE_MAX_GRIDS;
  for (int i = 0; ok && i < n; i++)
    ok = in[i].label && whole_basin(in[i].r, err) &&
         strcmp(ss_basin_spec_name(in[i].sp, 1), ss_basin_spec_name(in[0].sp, 1)) == 0 &&
         strcmp(ss_basin_spec_name(in[i].sp, 2), ss_basin_spec_name(in[0].sp, 2)) == 0;
  if (!ok) {
    ss_error_set(err, SS_EINVAL, "basins side by side need 1 to %d whole basins over the same "
                 "two coordinates, each with a label", SS_COMPOSE_MAX_GRIDS);
    return NULL;
  }
  ss_figure *fig = ssi_new_figure(n, o->stop, err);
  if (!fig) return NULL;
  double ext[SS_COMPOSE_MAX_GRIDS][4];
  ss_sbuf tb = SS_SBUF_INIT, cb = SS_SBUF_INIT;
  for (int i = 0; i < n; i++) {
    basin_panel(ss_figure_panel(fig, i), in[i].sp, in[i].r, in[i].label, ext[i]);
    ss_sb_printf(&cb, "%s%s %s: ", i ? ". " : "", ssi_panel_place(i, n), in[i].label);
    basin_caption(&cb, in[i].sp, in[i].r);
  }
  shared_x(fig, n, ext);
  ss_sb_printf(&tb, "Basins of attraction: ");
  for (int i = 0; i < n; i++) ss_sb_printf(&tb, "%s", i ? ", " : ""), ss_sb_escape(&tb, in[i].name);
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  return ssi_compose_done(fig, &tb, &cb, caption, err);
}

/* ---- curves of cycle bifurcations and the onset chart --------------------------------- */

/* A curve of cycle bifurcations as a series (x = p1, y = p2; swapped with swap); its R1 and GH
 * ends marked.  label NULL: its kind's.  Returns 1 when drawn. */
static int c2c_series(ss_panel *pa, const ss_c2c_curve *c, int swap, const char *label) {
  if (c->n < 1) return 0;
  double *x = malloc(sizeof(double) * c->n), *y = malloc(sizeof(double) * c->n);
  if (!x || !y) {
    free(x), free(y);
    return 0;
  }
  for (size_t j = 0; j < c->n; j++)
    x[j] = swap ? c->pt[j].x2 : c->pt[j].x1, y[j] = swap ? c->pt[j].x1 : c->pt[j].x2;
  int ns = c->kind == SS_C2C_NS, lpc = c->kind == SS_C2C_LPC;
  ss_style st = {.color = ns ? SS_COLOR_BLUE : lpc ? SS_COLOR_VERMILLION : SS_COLOR_GREEN,
                 .width = 1.8, .dash = ns ? SS_DASH_SOLID : SS_DASH_DASHED};
  ss_panel_add_series(pa, x, y, c->n, &st,
                      label ? label
                      : ns  ? "Neimark-Sacker curve of the cycles (continued)"
                      : lpc ? "fold of cycles (continued)"
                            : "period doubling of the cycles (continued)");
  free(x), free(y);
  for (int i = 0; i < c->nspecial; i++) {
    const ss_c2c_special *sp = &c->special[i];
    if (sp->kind == SS_C2S_EVENTS) continue;
    ss_style ms = {.color = SS_COLOR_BLACK, .marker = SS_MARKER_SQUARE, .marker_size = 7,
                   .no_line = 1};
    ss_panel_add_point(pa, swap ? sp->x2 : sp->x1, swap ? sp->x1 : sp->x2, &ms,
                       ss_c2c_special_name(sp->kind), SS_ANCHOR_NE, NULL);
  }
  return 1;
}

/* y of the polyline (xs, ys) at x (xs in any order: the nearest bracketing segment); NaN
 * when none brackets it. */
static double poly_at(const double *xs, const double *ys, size_t n, double x) {
  for (size_t i = 0; i + 1 < n; i++)
    if ((xs[i] - x) * (xs[i + 1] - x) <= 0 && xs[i] != xs[i + 1])
      return ys[i] + (x - xs[i]) / (xs[i + 1] - xs[i]) * (ys[i + 1] - ys[i]);
  return NAN;
}

ss_figure *ss_compose_chart(const ss_onset_chart *C, const ss_onset *O, const ss_params *p,
                            const ss_curve2 *hopf, double tangent_M0, const ss_compose_opts *o,
                            char **caption, ss_error *err) {
  if (O->n < 1) {
    ss_error_set(err, SS_EINVAL, "an onset chart needs one row or more");
    return NULL;
  }
  ss_figure *fig = ssi_new_figure(1, o->stop, err);
  if (!fig) return NULL;
  ss_panel *pa = ss_figure_panel(fig, 0);
  /* the band: between the stable stick-slip onset (the NS curve, beyond R1 the fold curve)
   * and the Hopf curve, where the first lies below, sampled on the curves' own points */
  size_t nb = (C->have_ns ? C->ns.n : 0) + (C->have_lpc ? C->lpc.n : 0);
  double *bx = nb ? malloc(sizeof(double) * nb) : NULL, *blo = nb ? malloc(sizeof(double) * nb) : NULL,
         *bhi = nb ? malloc(sizeof(double) * nb) : NULL;
  double *hx = hopf ? malloc(sizeof(double) * hopf->n) : NULL,
         *hy = hopf ? malloc(sizeof(double) * hopf->n) : NULL;
  size_t m = 0;
  int nband = 0;
  if (bx && blo && bhi && (!hopf || (hx && hy))) {
    for (size_t j = 0; hopf && j < hopf->n; j++) hx[j] = hopf->pt[j].x2, hy[j] = hopf->pt[j].x1;
    for (int k = 0; k < 2; k++) {
      const ss_c2c_curve *c = k ? &C->lpc : &C->ns;
      if (!(k ? C->have_lpc : C->have_ns)) continue;
      for (size_t j = 0; j < c->n; j++) {
        double x2 = c->pt[j].x2;
        if (k && !(!isnan(C->r1_x2) && (x2 - C->r1_x2) * C->r1_side >= 0)) continue;
        double h = hopf ? poly_at(hx, hy, hopf->n, x2) : NAN;
        bx[m] = x2, blo[m] = c->pt[j].x1 < h ? c->pt[j].x1 : NAN, bhi[m] = h;
        nband += !isnan(blo[m]);
        m++;
      }
    }
    /* in order of p2 */
    for (size_t i = 1; i < m; i++)
      for (size_t j = i; j > 0 && bx[j - 1] > bx[j]; j--) {
        double t;
        t = bx[j], bx[j] = bx[j - 1], bx[j - 1] = t;
        t = blo[j], blo[j] = blo[j - 1], blo[j - 1] = t;
        t = bhi[j], bhi[j] = bhi[j - 1], bhi[j - 1] = t;
      }
    if (nband)
      ss_panel_add_band(pa, bx, blo, bhi, m, SS_COLOR_ORANGE, 0.3,
                        "coexistence: stable rolling and stable stick-slip");
  }
  free(bx), free(blo), free(bhi);
  if (hopf && hx && hy) {
    ss_style hs = {.color = SS_COLOR_BLACK, .width = 1.8};
    ss_panel_add_series(pa, hx, hy, hopf->n, &hs, "Hopf curve of the steady state (continued)");
  }
  free(hx), free(hy);
  if (C->have_ns) c2c_series(pa, &C->ns, 1, "stable stick-slip from: Neimark-Sacker curve");
  if (C->have_lpc) c2c_series(pa, &C->lpc, 1, "fold of cycles (continued)");
  /* the rows: points of the curves */
  int n = O->n;
  double *x = malloc(sizeof(double) * n), *ys = malloc(sizeof(double) * n),
         *yh = malloc(sizeof(double) * n);
  if (x && ys && yh) {
    for (int i = 0; i < n; i++)
      x[i] = O->pt[i].x2, ys[i] = O->pt[i].stick_min, yh[i] = O->pt[i].hopf;
    ss_style rs = {.color = SS_COLOR_BLUE, .marker = SS_MARKER_DIAMOND, .marker_size = 7,
                   .no_line = 1};
    ss_panel_add_series(pa, x, ys, (size_t)n, &rs, "rows: lowest stable stick-slip cycle");
    ss_style hm = {.color = SS_COLOR_BLACK, .marker = SS_MARKER_CIRCLE, .marker_size = 5,
                   .no_line = 1};
    ss_panel_add_series(pa, x, yh, (size_t)n, &hm, NULL);
  }
  free(x), free(ys), free(yh);
  ssi_onset_frame(pa, O->p1, O->p2, tangent_M0);
  ss_sbuf tb = SS_SBUF_INIT, cb = SS_SBUF_INIT;
  ss_sb_printf(&tb, "Onset of stick-slip: %s over %s (continued curves)", O->p1->symbol,
               O->p2->symbol);
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  ss_sb_printf(&cb, "Onset of stick-slip in %s over %s as continued curves: the Hopf curve of "
                    "the steady state, the Neimark-Sacker curve of the stick-slip cycles (%zu "
                    "points) where they become stable, the fold of cycles (%zu points)",
               O->p1->name, O->p2->name, C->have_ns ? C->ns.n : 0, C->have_lpc ? C->lpc.n : 0);
  if (!isnan(C->r1_x2))
    ss_sb_printf(&cb, "; the Neimark-Sacker curve ends on the fold curve at %s = %.0f (R1), "
                      "beyond it the stable stick-slip cycles begin at the fold",
                 O->p2->name, C->r1_x2);
  ss_sb_printf(&cb, "; shaded where stable rolling and stable stick-slip coexist; %d rows of "
                    "branch onset marked%s; other parameters: ",
               n, isfinite(tangent_M0) ? "; the tangent construction's M0" : "");
  ssi_caption_params_x(&cb, p, O->p1, O->p2);
  return ssi_compose_done(fig, &tb, &cb, caption, err);
}
