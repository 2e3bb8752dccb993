/* Figures of a fit (plot.h, figures of results): a law fitted to a measured
 * characteristic (the points, the fitted law, the starting one, the
 * residuals in a panel below) and the drive fitted to a time history (each
 * series measured and fitted in a panel of its own, the start's simulation
 * dashed, the residuals of all of them, each over its scale, below) or to a
 * measured limit cycle (the record with the fitted cycle laid over it, the
 * features' residuals below). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_compose_text.h"

/* The fitted parameters as "a = 1.05 ± 0.01, c = ..." for a caption (text)
 * or a legend (markup: the same but &amp;-free, no markup needed). */
static void fitted_values(ss_sbuf *sb, const ss_fit_result *r) {
  for (int k = 0; k < r->np; k++) {
    char v[48], e[48];
    if (r->at_bound[k])
      ss_sb_printf(sb, "%s%s = %s (at its bound)", k ? ", " : "", r->par[k]->name,
                   ssi_plot_num(r->value[k], 6, v, sizeof v));
    else
      ss_sb_printf(sb, "%s%s = %s \u00b1 %s", k ? ", " : "", r->par[k]->name,
                   ssi_plot_num(r->value[k], 6, v, sizeof v),
                   ssi_plot_num(r->se[k], 2, e, sizeof e));
  }
}

/* A panel's measured points (y; NULL: none), the start's simulation (y0,
 * dashed; NULL: none) and the fitted one (y1, colour c), the legend's
 * entries on the first panel only. */
static void measured_fitted(ss_panel *pa, const double *t, const double *y, const double *y0,
                            const double *y1, size_t rows, int c, int first,
                            const char *start_label, const char *fit_label) {
  if (y) {
    ss_style ms = {.color = SS_COLOR_GREY, .marker = SS_MARKER_CIRCLE, .marker_size = 1.6,
                   .no_line = 1};
    ss_panel_add_series(pa, t, y, rows, &ms, first ? "measured" : NULL);
  }
  if (y0) {
    ss_style s0 = {.color = SS_COLOR_BLACK, .width = 0.8, .dash = SS_DASH_DASHED};
    ss_panel_add_series(pa, t, y0, rows, &s0, first ? start_label : NULL);
  }
  ss_style fs = {.color = c, .width = 1.4};
  ss_panel_add_series(pa, t, y1, rows, &fs, first ? fit_label : NULL);
}

/* ---- A law fitted to a characteristic --------------------------------------------- */

ss_figure *ss_compose_fit_law(const ss_params *start, const ss_params *fitted, const double *s,
                              const double *tau, size_t n, double s_from, double s_to,
                              const ss_fit_result *r, const char *file,
                              const ss_compose_opts *o, char **caption, ss_error *err) {
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < n; i++)
    if (s[i] > 0) lo = fmin(lo, s[i]), hi = fmax(hi, s[i]);
  if (!(hi > 0) || !(lo < hi))
    return ss_error_set(err, SS_EINVAL, "the fit has no two positive slips to draw"), NULL;
  /* the slips on a log axis: log10 of s in m/s */
  double xlo = o->have_range && o->r0 > 0 ? log10(o->r0) : log10(lo) - 0.1;
  double xhi = o->have_range && o->r1 > 0 ? log10(o->r1) : log10(hi) + 0.1;
  ss_figure *fig = ssi_new_figure(2, o->stop, err);
  if (!fig) return NULL;
  ss_panel *pa = ss_figure_panel(fig, 0), *pr = ss_figure_panel(fig, 1);
  ss_panel_set_height(pa, 2.6);
  enum { NC = 400 };
  double *x = malloc(sizeof(double) * (n + 2 * NC)), *y = malloc(sizeof(double) * (n + 2 * NC));
  if (!x || !y) {
    free(x), free(y);
    ss_figure_free(fig);
    return ssi_no_memory(err);
  }
  double *xc = x + n, *yc = y + n, *y0 = y + n + NC;
  for (int i = 0; i < NC; i++) {
    xc[i] = xlo + (xhi - xlo) * i / (NC - 1.0);
    double sv = pow(10, xc[i]);
    yc[i] = ss_tau_pos(fitted, sv, NULL, NULL);
    y0[i] = ss_tau_pos(start, sv, NULL, NULL);
  }
  ss_style st0 = {.color = SS_COLOR_GREY, .width = 1.0, .dash = SS_DASH_DASHED};
  ss_panel_add_series(pa, xc, y0, NC, &st0, "the law at the start");
  /* the points: fitted ones filled, those outside the slip range open grey */
  ss_style in = {.color = SS_COLOR_BLACK, .marker = SS_MARKER_CIRCLE, .marker_size = 4.5,
                 .no_line = 1};
  ss_style out = {.color = SS_COLOR_GREY, .marker = SS_MARKER_CIRCLE, .marker_size = 4.5,
                  .marker_open = 1, .no_line = 1};
  size_t m = 0, nout = 0;
  for (size_t i = 0; i < n; i++)
    if (s[i] > 0 && s[i] >= s_from && s[i] <= s_to) x[m] = log10(s[i]), y[m] = tau[i], m++;
  ss_panel_add_series(pa, x, y, m, &in, "measured");
  for (size_t i = 0; i < n; i++)
    if (s[i] > 0 && !(s[i] >= s_from && s[i] <= s_to))
      x[nout] = log10(s[i]), y[nout] = tau[i], nout++;
  if (nout) ss_panel_add_series(pa, x, y, nout, &out, "measured, outside the range fitted");
  ss_sbuf lab = SS_SBUF_INIT;
  ss_sb_printf(&lab, "fitted: ");
  fitted_values(&lab, r);
  ss_style fs = {.color = SS_COLOR_BLUE, .width = 1.8};
  ss_panel_add_series(pa, xc, yc, NC, &fs, ss_sb_str(&lab));
  ss_sb_free(&lab);
  ss_panel_set_ylabel(pa, "adhesion coefficient \u03c4");
  ss_panel_set_legend(pa, SS_LEGEND_SW);
  /* residuals */
  m = 0;
  for (size_t i = 0; i < n; i++)
    if (s[i] > 0 && s[i] >= s_from && s[i] <= s_to)
      x[m] = log10(s[i]), y[m] = tau[i] - ss_tau_pos(fitted, s[i], NULL, NULL), m++;
  ss_style rs = {.color = SS_COLOR_BLUE, .marker = SS_MARKER_CIRCLE, .marker_size = 4,
                 .no_line = 1};
  ss_panel_add_series(pr, x, y, m, &rs, NULL);
  ss_style zl = {.color = SS_COLOR_GREY, .width = 0.8};
  ss_panel_add_hline(pr, 0, &zl, NULL, NULL);
  ss_panel_set_ylabel(pr, "residual");
  ss_panel_set_xlabel(pr, "log<sub>10</sub> of the slip velocity s (m/s)");
  ss_panel_set_xrange(pa, xlo, xhi);
  free(x), free(y);

  ss_sbuf tb = SS_SBUF_INIT, cb = SS_SBUF_INIT;
  ss_sb_printf(&tb, "The %s law fitted to the measured characteristic", ss_law_get(fitted)->name);
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  ss_sb_printf(&cb, "The %s law fitted to %zu points of %s (slip %g to %g m/s, log scale): ",
               ss_law_get(fitted)->name, r->n, file, lo, hi);
  fitted_values(&cb, r);
  ss_sb_printf(&cb, "; residual RMS %.3g, sqrt(chi^2/dof) %.3g; the law at the start dashed; "
               "residuals (measured - fitted) below", r->rms, r->s_resid);
  return ssi_compose_done(fig, &tb, &cb, caption, err);
}

/* ---- The drive fitted to a time history ------------------------------------------- */

ss_figure *ss_compose_fit_history(const double *t, const double *y, const double *yhat,
                                  const double *yhat0, size_t rows, int nser,
                                  const ss_series_info *const *si, const ss_fit_result *r,
                                  const char *file, const ss_compose_opts *o, char **caption,
                                  ss_error *err) {
  if (nser < 1 || nser > 7 || rows < 2)
    return ss_error_set(err, SS_EINVAL, "a history fit of 1 to 7 series and 2 times or more is "
                        "drawn (%d series, %zu times)", nser, rows), NULL;
  ss_figure *fig = ssi_new_figure(nser + 1, o->stop, err);
  if (!fig) return NULL;
  double *col = malloc(sizeof(double) * rows * 3);
  if (!col) {
    ss_figure_free(fig);
    return ssi_no_memory(err);
  }
  double *c1 = col + rows, *c2 = col + 2 * rows;
  ss_panel *pres = ss_figure_panel(fig, nser);
  ss_sbuf sb = SS_SBUF_INIT;
  for (int j = 0; j < nser; j++) {
    ss_panel *pa = ss_figure_panel(fig, j);
    ss_panel_set_height(pa, 1.6);
    double sum = 0, sq = 0;
    for (size_t i = 0; i < rows; i++) {
      col[i] = y[i * (size_t)nser + (size_t)j];
      c1[i] = yhat[i * (size_t)nser + (size_t)j];
      c2[i] = yhat0 ? yhat0[i * (size_t)nser + (size_t)j] : NAN;
      sum += col[i], sq += col[i] * col[i];
    }
    int cj = ssi_series_color(si[j]);
    measured_fitted(pa, t, col, yhat0 ? c2 : NULL, c1, rows, cj, j == 0,
                    "simulated at the start", "simulated, fitted");
    ss_sb_clear(&sb); /* the name, short enough for a stack of panels */
    ss_sb_printf(&sb, "%s (%s)", si[j]->name, *si[j]->unit ? si[j]->unit : "–");
    ss_panel_set_ylabel(pa, ss_sb_str(&sb));
    ss_panel_set_legend(pa, j == 0 ? SS_LEGEND_AUTO : SS_LEGEND_NONE);
    /* the residual over the series' scale (its standard deviation) */
    double mean = sum / (double)rows, sc = sqrt(fmax(sq / (double)rows - mean * mean, 0));
    if (!(sc > 0)) sc = fabs(mean) > 0 ? fabs(mean) : 1;
    for (size_t i = 0; i < rows; i++) col[i] = (col[i] - c1[i]) / sc;
    ss_style rs = {.color = cj, .width = 0.8};
    ss_sb_clear(&sb);
    ss_sb_printf(&sb, "%s", si[j]->name);
    ss_panel_add_series(pres, t, col, rows, &rs, ss_sb_str(&sb));
  }
  free(col);
  ss_sb_free(&sb);
  ss_style zl = {.color = SS_COLOR_GREY, .width = 0.8};
  ss_panel_add_hline(pres, 0, &zl, NULL, NULL);
  ss_panel_set_height(pres, 1.6);
  ss_panel_set_ylabel(pres, "residual/\u03c3");
  ss_panel_set_legend(pres, SS_LEGEND_OUTSIDE);
  ss_panel_set_xlabel(pres, "t (s)");

  ss_sbuf tb = SS_SBUF_INIT, cb = SS_SBUF_INIT;
  ss_sb_printf(&tb, "The drive fitted to the measured time history");
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  ss_sb_printf(&cb, "The drive fitted to %s (%zu times from %g to %g s): ", file, rows, t[0],
               t[rows - 1]);
  fitted_values(&cb, r);
  ss_sb_printf(&cb, "; measured (grey points), simulated with the fitted values (coloured) and "
               "at the start (dashed); below, each series' residual (measured - fitted) over "
               "its standard deviation");
  return ssi_compose_done(fig, &tb, &cb, caption, err);
}

/* ---- The drive fitted to a measured limit cycle ----------------------------------- */

ss_figure *ss_compose_fit_cycle(const double *t, const double *y, const double *yhat,
                                const double *yhat0, size_t rows, int nser,
                                const ss_fit_cycle_data *d, const double *model,
                                const ss_fit_result *r, const char *file,
                                const ss_compose_opts *o, char **caption, ss_error *err) {
  if (nser < 1 || nser > 2 || rows < 2)
    return ss_error_set(err, SS_EINVAL, "a cycle fit of w1 (and w2) at 2 times or more is "
                        "drawn (%d series, %zu times)", nser, rows), NULL;
  double *col;
  ss_figure *fig = ssi_new_figure_cols(nser + 1, o->stop, 3, rows, &col, err);
  if (!fig) return NULL;
  double *c1 = col + rows, *c2 = col + 2 * rows;
  static const char *const names[2] = {"w1", "w2"};
  for (int j = 0; j < nser; j++) {
    ss_panel *pa = ss_figure_panel(fig, j);
    ss_panel_set_height(pa, 1.8);
    for (size_t i = 0; i < rows; i++) {
      size_t m = i * (size_t)nser + (size_t)j;
      col[i] = y ? y[m] : NAN, c1[i] = yhat[m], c2[i] = yhat0 ? yhat0[m] : NAN;
    }
    const ss_series_info *si = ss_series_find(names[j]);
    measured_fitted(pa, t, y ? col : NULL, yhat0 ? c2 : NULL, c1, rows, ssi_series_color(si),
                    j == 0, "cycle at the start", "cycle, fitted");
    for (int k = SS_FIT_CYC_W1MAX; j == 0 && k <= SS_FIT_CYC_W1MIN; k++)
      if (d->have[k]) {
        ss_style hs = {.color = SS_COLOR_GREY, .width = 0.8, .dash = SS_DASH_DOTTED};
        double tb[2] = {t[0], t[rows - 1]}, lo[2], hi[2];
        lo[0] = lo[1] = d->value[k] - d->sigma[k], hi[0] = hi[1] = d->value[k] + d->sigma[k];
        ss_panel_add_band(pa, tb, lo, hi, 2, SS_COLOR_GREY, 0.3, NULL);
        ss_panel_add_hline(pa, d->value[k], &hs, k == SS_FIT_CYC_W1MAX ? "w1max" : "w1min",
                           k == SS_FIT_CYC_W1MAX ? "extremes measured" : NULL);
      }
    ss_sbuf lab = SS_SBUF_INIT;
    ssi_axis_label(&lab, si);
    ss_panel_set_ylabel(pa, ss_sb_str(&lab));
    ss_sb_free(&lab);
    ss_panel_set_legend(pa, j == 0 ? SS_LEGEND_OUTSIDE : SS_LEGEND_NONE);
  }
  free(col);
  /* the features: (measured - fitted) / sigma, the measurement's +-1 about it,
   * each named, spread in their order over the time axis the stack shares */
  ss_panel *pf = ss_figure_panel(fig, nser);
  ss_panel_set_height(pf, 1.4);
  ss_style ps = {.color = SS_COLOR_BLUE, .marker = SS_MARKER_CIRCLE, .marker_size = 5,
                 .no_line = 1};
  ss_style bs = {.color = SS_COLOR_BLUE, .width = 1.0};
  int nf = 0, nfit = 0;
  double big = 1;
  for (int k = 0; k < SS_FIT_CYC_N; k++) nfit += d->have[k] != 0;
  ss_sbuf cb = SS_SBUF_INIT, tb = SS_SBUF_INIT;
  for (int k = 0; k < SS_FIT_CYC_N; k++) {
    if (!d->have[k]) continue;
    const char *unit, *nm = ss_fit_cycle_feature(k, &unit);
    double res = (d->value[k] - model[k]) / d->sigma[k];
    double x = t[0] + (t[rows - 1] - t[0]) * (nf + 0.4) / nfit;
    nf++;
    big = fmax(big, fabs(res) + 1);
    ss_panel_add_line(pf, x, res - 1, x, res + 1, 0, &bs, NULL);
    ss_panel_add_point(pf, x, res, &ps, nm, SS_ANCHOR_E, NULL);
    char v[3][48];
    ss_sb_printf(&cb, "%s%s %s \u00b1 %s measured, %s fitted%s%s", nf > 1 ? "; " : "", nm,
                 ssi_plot_num(d->value[k], 6, v[0], 48), ssi_plot_num(d->sigma[k], 2, v[1], 48),
                 ssi_plot_num(model[k], 6, v[2], 48), *unit ? " " : "", unit);
  }
  ss_style zl = {.color = SS_COLOR_GREY, .width = 0.8};
  ss_panel_add_hline(pf, 0, &zl, NULL, NULL);
  ss_panel_set_xrange(pf, t[0], t[rows - 1]);
  ss_panel_set_yrange(pf, -ceil(big), ceil(big));
  ss_panel_set_ylabel(pf, "feature residual/\u03c3");
  ss_panel_set_xlabel(pf, "t (s)");
  ss_panel_set_legend(pf, SS_LEGEND_NONE);
  ss_sbuf fv = SS_SBUF_INIT;
  fitted_values(&fv, r);
  ss_sb_printf(&tb, "The drive fitted to the measured limit cycle");
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  ss_sbuf all = SS_SBUF_INIT;
  if (y)
    ss_sb_printf(&all, "The limit cycle fitted to %s (%d cycles; %zu times from %g to %g s "
                 "drawn): ", file, d->ncycles, rows, t[0], t[rows - 1]);
  else
    ss_sb_printf(&all, "The limit cycle fitted to the features given: ");
  ss_sb_printf(&all, "%s; %s; %sthe fitted cycle (coloured)%s%s; below, each feature's "
               "residual over its standard error (w1's extremes measured dotted, their standard error shaded), in the order "
               "fitted", ss_sb_str(&fv), ss_sb_str(&cb),
               y ? "measured (grey points) and " : "", yhat0 ? " and the start's (dashed)" : "",
               y ? " laid over the record by w1's upward crossing of its middle" : "");
  ss_sb_free(&fv), ss_sb_free(&cb);
  return ssi_compose_done(fig, &tb, &all, caption, err);
}
