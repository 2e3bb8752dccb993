/* The axes options of every figure (cmd_plot.h, PLOT_AXES_OPTS): xrange,
 * yrange per panel, log x|y, grid, xlabel, ylabel per panel, legend.  They are read
 * after `to FILE` with the figure's own options and applied to the composed
 * figure before it is drawn; without them the figure is as composed, byte
 * for byte. */
#include <string.h>

#include "cmd_args.h"
#include "cmd_plot.h"

const char *const plot_onoff[] = {"off", "on", NULL};
const char *const plot_log_axes[] = {"x", "y", NULL};
const char *const plot_legend_pos[] = {"auto", "none", "outside", "ne", "nw", "se", "sw", NULL};
/* ss_legend_pos in the order of plot_legend_pos */
static const ss_legend_pos legend_of[] = {SS_LEGEND_AUTO, SS_LEGEND_NONE, SS_LEGEND_OUTSIDE,
                                          SS_LEGEND_NE,   SS_LEGEND_NW,   SS_LEGEND_SE,
                                          SS_LEGEND_SW};

static int range(cmd_session *s, int argc, char **argv, int i, double *lo, double *hi) {
  if (i + 2 >= argc) return cmd_fail(s, i, "option %s needs two numbers LO HI", argv[i]);
  if (cmd_arg_double(s, argv, i + 1, "LO", lo) || cmd_arg_double(s, argv, i + 2, "HI", hi))
    return CMD_ERR;
  if (!(*lo < *hi))
    return cmd_fail(s, i + 2, "%s %s %s: LO must be below HI", argv[i], argv[i + 1], argv[i + 2]);
  return CMD_OK;
}

int plot_axes_option(cmd_session *s, int argc, char **argv, int i, plot_axes *a, int *used) {
  const char *w = argv[i];
  *used = 0;
  if (strcmp(w, "xrange") == 0) {
    if (range(s, argc, argv, i, &a->x0, &a->x1)) return -1;
    a->have_x = 1;
    *used = 2;
  } else if (strcmp(w, "yrange") == 0) {
    if (a->ny == PLOT_MAX_PANELS)
      return -cmd_fail(s, i, "yrange given %d times: a figure has at most %d panels",
                       PLOT_MAX_PANELS + 1, PLOT_MAX_PANELS);
    if (range(s, argc, argv, i, &a->y0[a->ny], &a->y1[a->ny])) return -1;
    a->ny++;
    *used = 2;
  } else if (strcmp(w, "log") == 0) {
    int v;
    if (opt_choice(s, argc, argv, i, "the axis, x or y", plot_log_axes, ", ", " or ", &v))
      return -1;
    if (v) a->logy = 1;
    else a->logx = 1;
    *used = 1;
  } else if (strcmp(w, "grid") == 0 || strcmp(w, "legend") == 0) {
    int g = strcmp(w, "grid") == 0, v;
    if (opt_choice(s, argc, argv, i, g ? "on or off" : "a place", g ? plot_onoff : plot_legend_pos,
                   ", ", " or ", &v))
      return -1;
    if (g) a->grid = v;
    else a->legend = (int)legend_of[v];
    *used = 1;
  } else if (strcmp(w, "xlabel") == 0 || strcmp(w, "ylabel") == 0) {
    if (cmd_need_value(s, argc, argv, i, "a label TEXT (quote it; '' for none)")) return -1;
    if (w[0] == 'x') {
      a->have_xlabel = 1, a->xlabel = argv[i + 1];
    } else {
      if (a->nyl == PLOT_MAX_PANELS)
        return -cmd_fail(s, i, "ylabel given %d times: a figure has at most %d panels",
                         PLOT_MAX_PANELS + 1, PLOT_MAX_PANELS);
      a->ylabel[a->nyl++] = argv[i + 1];
    }
    *used = 1;
  } else {
    return 0;
  }
  return 1;
}

int plot_axes_apply(cmd_session *s, ss_figure *fig, const plot_axes *a) {
  int np = ss_figure_npanels(fig);
  if (a->ny > np || a->nyl > np)
    return cmd_fail(s, -1, "%s given %d times: this figure has %d panel%s",
                    a->ny > np ? "yrange" : "ylabel", a->ny > np ? a->ny : a->nyl, np,
                    np == 1 ? "" : "s");
  for (int p = 0; p < np; p++) { /* log axes first: the ranges are then in the data's units */
    ss_panel *pa = ss_figure_panel(fig, p);
    for (int ax = 0; ax < 2; ax++) {
      ss_error e;
      if (!(ax ? a->logy : a->logx) || ss_panel_set_log(pa, ax, &e) == SS_OK) continue;
      return cmd_fail(s, -1, "log %s: %s", ax ? "y" : "x", e.msg);
    }
  }
  for (int p = 0; p < np; p++) {
    ss_panel *pa = ss_figure_panel(fig, p);
    if (a->have_x) ss_panel_set_xrange(pa, a->x0, a->x1);
    if (p < a->ny) ss_panel_set_yrange(pa, a->y0[p], a->y1[p]);
    if (a->grid >= 0) ss_panel_set_grid(pa, a->grid);
    if (a->legend >= 0) ss_panel_set_legend(pa, (ss_legend_pos)a->legend);
    if (p < a->nyl) ss_panel_set_ylabel(pa, a->ylabel[p][0] ? a->ylabel[p] : NULL);
    if (a->have_xlabel && p == np - 1) ss_panel_set_xlabel(pa, a->xlabel[0] ? a->xlabel : NULL);
  }
  return CMD_OK;
}
