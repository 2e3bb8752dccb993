/* Private structures of the plotting layer, shared by plot_figure.c (building),
 * plot_render.c (layout and drawing) and plot_output.c (files). */
#ifndef STICKSLIP_PLOT_IMPL_H
#define STICKSLIP_PLOT_IMPL_H

#include <cairo.h>
#include <signal.h>

#include "plot_internal.h"

#define SS_FONT_FAMILY "DejaVu Sans"
#define SS_MAX_PANELS 8

typedef enum item_kind {
  IT_SERIES,
  IT_XSPAN,
  IT_POINT,
  IT_LINE,      /* segment or extended line (extend) */
  IT_SLOPE,     /* y = a x + b */
  IT_VLINE,
  IT_HLINE,
  IT_HEATMAP,
  IT_CATEGORIES,
  IT_BAND       /* filled between y (lower) and z (upper) over x */
} item_kind;

typedef struct item {
  item_kind kind;
  ss_style style;     /* colour already resolved (never AUTO) */
  char *label;        /* legend markup or NULL */
  char *annot;        /* annotation markup or NULL */
  ss_anchor anchor;
  /* series */
  double *x, *y;
  size_t n;
  /* geometry: span x0..x1; point (x0,y0); line (x0,y0)-(x1,y1); slope y=x0*x+y0;
   * vline x0; hline y0; grid x0..x1 y0..y1 */
  double x0, y0, x1, y1;
  int extend;
  /* grids */
  size_t nx, ny;
  double *z;          /* heatmap values */
  int *cats;          /* categories */
  double zmin, zmax;
  ss_colormap cmap;
  int ncat;
  int catcolor[16];
  char *catname[16];
} item;

struct ss_panel {
  ss_figure *fig;
  char *xlabel, *ylabel;
  int fixed_x, fixed_y;
  double xlo, xhi, ylo, yhi;
  int logx, logy;     /* ss_panel_set_log: the items' coordinates are log10 */
  int grid;
  int equal;            /* one x unit as long as one y unit (ss_panel_set_equal_aspect) */
  ss_legend_pos legend;
  double weight;
  int next_color;
  item *items;
  size_t nitems, cap;
};

struct ss_figure {
  int npanels;
  ss_panel panel[SS_MAX_PANELS];
  char *title;
  double font_pt;
  ss_error first_err; /* first error while building (code 0 = none) */
  const volatile sig_atomic_t *stop; /* set: stop drawing (SS_EINTR); may be NULL */
};

/* 1 when the figure's stop flag is set. */
static inline int ssi_stopped(const ss_figure *fig) { return fig->stop && *fig->stop; }

/* Records err into fig's first error (if none yet) and returns err->code. */
int ssi_fig_fail(ss_figure *fig, ss_error *err);

/* The ticks of a log10 axis from lo to hi (exponents): whole decades when
 * it spans one or more, labelled 0.01 .. 1000 or 10^k; else the values
 * 10^v of linear ticks of the exponent (plot_figure.c). */
void ssi_log_ticks(double lo, double hi, int maxt, ss_ticks *t);

/* The y range the renderer gives a panel without a fixed one, for at most
 * maxt ticks (the data's, widened to a smallest span relative to its values,
 * padded and rounded to ticks); returns the ticks to use. */
int ssi_auto_yrange(const ss_panel *p, int maxt, double *lo, double *hi);

/* The figure's pixels as its PNG has them (plot_output.c): a new RGB24
 * image surface of w x h at dpi (*out, the caller destroys it), after the
 * checks of ss_figure_encode; SS_EINTR when the stop flag was set. */
int ssi_render_pixels(ss_figure *fig, int w, int h, double dpi, cairo_surface_t **out,
                      ss_error *err);
/* Renders fig on cr whose user space is in points, w_pt x h_pt, with
 * px_per_pt device pixels per point (for decimation and crisp lines). */
int ssi_render(ss_figure *fig, cairo_t *cr, double w_pt, double h_pt, double px_per_pt,
               ss_error *err);

/* Writes the RGB24 image surface img as PNG (with dpi in pHYs) through wr.
 * Returns a cairo status: CAIRO_STATUS_NO_MEMORY or the writer's error. */
cairo_status_t ssi_png_write(cairo_surface_t *img, double dpi, cairo_write_func_t wr, void *cl);

/* Colour map lookup, t in 0..1. */
void ssi_cmap_rgb(ss_colormap cmap, double t, double rgb[3]);

#endif
