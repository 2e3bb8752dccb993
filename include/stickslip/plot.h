/* stickslip plotting layer: figures of data it is given, drawn with cairo and
 * pangocairo to PNG, SVG or PDF.  Only its last section (figures of results)
 * knows the model.
 *
 * Ownership: an ss_figure owns its panels and everything added to them; every
 * ss_panel_add_* call COPIES the data and strings it is given, so the caller
 * may free its arrays at once.  Panel pointers stay valid until
 * ss_figure_free.  Nothing here prints; errors travel as ss_error values.
 *
 * Errors while building a figure (bad markup, out of memory, bad sizes) are
 * returned by the call AND remembered by the figure: the first one is
 * reported again by ss_figure_save, so a caller may build a whole figure and
 * check only the save.
 *
 * Units: lengths given in styles (line widths, marker sizes, font sizes) are
 * points (1/72 inch).  A PNG of width_px at dpi has pt*dpi/72 pixels per
 * point; SVG and PDF pages are width_px*72/dpi points wide, so all three
 * formats show the same picture.
 *
 * Text: every label is pango markup ("&#966;&#775;<sub>1</sub> (rad/s)",
 * "M<sub>t</sub> (Nm)"), set in "DejaVu Sans". */
#ifndef STICKSLIP_PLOT_H
#define STICKSLIP_PLOT_H

#include <signal.h>
#include <stddef.h>

#include "stickslip/base.h"

/* ---- Colours ----------------------------------------------------------- */

/* Palette indices (Okabe-Ito, colour-blind safe), in the order series use
 * them.  Indices wrap modulo SS_NCOLORS; SS_COLOR_AUTO in a style means "the
 * next series colour of this panel".  For colours that stay with a quantity
 * across figures (wheel 1 always blue), pass the index explicitly. */
enum {
  SS_COLOR_BLUE = 0,      /* #0072B2 */
  SS_COLOR_VERMILLION,    /* #D55E00 */
  SS_COLOR_GREEN,         /* #009E73 bluish green */
  SS_COLOR_ORANGE,        /* #E69F00 */
  SS_COLOR_PURPLE,        /* #CC79A7 reddish purple */
  SS_COLOR_SKYBLUE,       /* #56B4E9 */
  SS_COLOR_YELLOW,        /* #F0E442 */
  SS_COLOR_BLACK,         /* #000000 */
  SS_COLOR_GREY,          /* #7F7F7F (not Okabe-Ito; for references) */
  SS_NCOLORS,
  SS_COLOR_AUTO = -1
};

/* The sRGB components (0..1) of palette colour idx (wrapped). */
void ss_palette_rgb(int idx, double rgb[3]);

/* ---- Styles ------------------------------------------------------------ */

typedef enum ss_dash {
  SS_DASH_SOLID = 0,
  SS_DASH_DASHED,
  SS_DASH_DOTTED,
  SS_DASH_DASHDOT
} ss_dash;

typedef enum ss_marker {
  SS_MARKER_NONE = 0,
  SS_MARKER_CIRCLE,
  SS_MARKER_SQUARE,
  SS_MARKER_TRIANGLE,
  SS_MARKER_DIAMOND,
  SS_MARKER_CROSS, /* x */
  SS_MARKER_PLUS
} ss_marker;

/* How a series, point or line is drawn.  A zero-initialised style is valid:
 * colour 0 (blue), default width, solid, no marker, opaque. */
typedef struct ss_style {
  int color;          /* palette index or SS_COLOR_AUTO */
  double width;       /* line width in pt; 0 = 1.25 */
  ss_dash dash;
  ss_marker marker;   /* drawn at every (decimated) point of a series */
  double marker_size; /* diameter in pt; 0 = 5 */
  int marker_open;    /* 1 = outline only (white inside), 0 = filled */
  double opacity;     /* 0 = 1 (opaque); otherwise 0 < opacity <= 1 */
  int no_line;        /* 1 = markers only, no connecting line */
} ss_style;

/* Where a text goes relative to its anchor point. */
typedef enum ss_anchor {
  SS_ANCHOR_NE = 0, /* above right (default) */
  SS_ANCHOR_NW,
  SS_ANCHOR_SE,
  SS_ANCHOR_SW,
  SS_ANCHOR_N,
  SS_ANCHOR_S,
  SS_ANCHOR_E,
  SS_ANCHOR_W
} ss_anchor;

/* Legend placement of a panel. */
typedef enum ss_legend_pos {
  SS_LEGEND_AUTO = 0, /* an inside corner free of data (NE, NW, SE, SW in that
                         order of preference), else outside right */
  SS_LEGEND_NONE,
  SS_LEGEND_OUTSIDE,  /* right of the axes box */
  SS_LEGEND_NE,
  SS_LEGEND_NW,
  SS_LEGEND_SE,
  SS_LEGEND_SW
} ss_legend_pos;

/* Colour maps of a heatmap. */
typedef enum ss_colormap {
  SS_CMAP_VIRIDIS = 0, /* perceptually uniform, colour-blind safe */
  SS_CMAP_GREY,        /* white to black */
  SS_CMAP_DIVERGING    /* blue - white - red (ColorBrewer RdBu reversed), for a
                          signed quantity: give zmin = -zmax to centre white on 0 */
} ss_colormap;

/* ---- Figures and panels ------------------------------------------------ */

typedef struct ss_figure ss_figure;
typedef struct ss_panel ss_panel;

/* Creates a figure of npanels (1..8) axes boxes stacked top to bottom.  With
 * more than one panel the x axis is shared: one x range, x tick labels and x
 * label only under the bottom panel.  Returns NULL (and fills err) on a bad
 * count or out of memory.  The caller owns the figure. */
ss_figure *ss_figure_new(int npanels, ss_error *err);

/* Releases the figure and everything it owns.  NULL is allowed. */
void ss_figure_free(ss_figure *fig);

/* Panel i (0 = top) or NULL if i is out of range.  Owned by the figure. */
ss_panel *ss_figure_panel(ss_figure *fig, int i);
int ss_figure_npanels(const ss_figure *fig);

/* A flag (the SIGINT flag of the program) that, once set, stops rendering
 * between drawing steps: ss_figure_save and ss_figure_encode then return
 * SS_EINTR and write nothing.  NULL (the default) for none. */
void ss_figure_set_stop(ss_figure *fig, const volatile sig_atomic_t *stop);

/* Largest PNG in pixels (width x height): 40 million, e.g. 8000 x 5000, about
 * 160 MB while drawing.  SVG and PDF pages have no such limit. */
#define SS_PNG_MAX_PIXELS 40000000L

/* Figure title (markup) above the top panel; NULL removes it. */
int ss_figure_set_title(ss_figure *fig, const char *markup);

/* Relative height of a panel in a stack (default 1, valid 0.05..20). */
int ss_panel_set_height(ss_panel *p, double weight);

/* Axis labels (markup); NULL for none. */
int ss_panel_set_xlabel(ss_panel *p, const char *markup);
int ss_panel_set_ylabel(ss_panel *p, const char *markup);

/* Fixed axis ranges (lo < hi, finite).  Without them a range is the data's,
 * widened to the enclosing ticks.  In a stack, the x range of any panel
 * sets the shared one. */
int ss_panel_set_xrange(ss_panel *p, double lo, double hi);
int ss_panel_set_yrange(ss_panel *p, double lo, double hi);

/* A log10 axis (axis 0: x, 1: y), called after the items are added: their
 * coordinates on it become their logs (a value <= 0 breaks a line; a point,
 * reference line or span wholly <= 0 goes), a range fixed before or after
 * is given in the data's units (0 < lo < hi), ticks at whole decades.
 * SS_EINVAL (in err when not NULL, and remembered by the figure) for a panel with slope lines,
 * extended lines or grids, or without a positive value.  In a stack, the x
 * axis is log when the top panel's is (set it on every panel). */
int ss_panel_set_log(ss_panel *p, int axis, ss_error *err);

/* Grid lines at the major ticks (default on). */
void ss_panel_set_grid(ss_panel *p, int on);
/* One unit of x drawn as long as one of y (a circle stays round: the complex
 * plane).  For a figure of one panel: its box is narrowed (at the left of
 * the room the layout gave it, the legend beside it) or lowered (centred in
 * its height).  Default off. */
void ss_panel_set_equal_aspect(ss_panel *p, int on);
void ss_panel_set_legend(ss_panel *p, ss_legend_pos pos);

/* ---- Items (all copied; drawn in the order they were added, spans and
 * heatmaps first) ----------------------------------------------------------- */

/* A line series of n points (x[i], y[i]).  Non-finite points break the line.
 * label (markup) makes a legend entry; NULL for none.  style NULL = default
 * with SS_COLOR_AUTO.  Large series are decimated per pixel column when
 * drawn (see ss_decimate), so peaks survive. */
int ss_panel_add_series(ss_panel *p, const double *x, const double *y, size_t n,
                        const ss_style *style, const char *label);

/* A phase portrait of (x[i], y[i]): points [0, cycle_start) as the transient
 * (thin, light), [cycle_start, n) emphasised (thick, full colour), and the
 * start point marked with an open circle.  cycle_start >= n means no cycle
 * part; cycle_start = 0 means all of it is cycle.  Legend entries (NULL for
 * none) for the transient and the cycle. */
int ss_panel_add_phase(ss_panel *p, const double *x, const double *y, size_t n,
                       size_t cycle_start, int color, const char *transient_label,
                       const char *cycle_label);

/* A shaded span x0..x1 over the whole panel height, colour idx at opacity
 * (0 = 0.25).  Spans with the same label share one legend entry. */
int ss_panel_add_xspan(ss_panel *p, double x0, double x1, int color, double opacity,
                       const char *label);
/* The same over a part of the height only: from top to bottom, fractions of
 * the axes box from its top (0 <= top < bottom <= 1), so that two kinds of
 * span can be told apart where they are too dense to resolve. */
int ss_panel_add_xspan_part(ss_panel *p, double x0, double x1, double top, double bottom,
                            int color, double opacity, const char *label);

/* One marker at (x, y) with an optional annotation (markup, small text at
 * anchor) and an optional legend label.  Points with the same legend label
 * share one legend entry. */
/* A band filled between ylo[i] and yhi[i] over x[i] (n points; a non-finite
 * value breaks it), colour idx at opacity (0: 0.25), under the data; label:
 * its legend entry (a filled swatch) or NULL. */
int ss_panel_add_band(ss_panel *p, const double *x, const double *ylo, const double *yhi,
                      size_t n, int color, double opacity, const char *label);
int ss_panel_add_point(ss_panel *p, double x, double y, const ss_style *style,
                       const char *annotation, ss_anchor anchor, const char *legend);

/* A segment from (x0,y0) to (x1,y1); with extend = 1 the whole straight line
 * through the two points, clipped to the axes box (and not widening the
 * autoscaled range). */
int ss_panel_add_line(ss_panel *p, double x0, double y0, double x1, double y1, int extend,
                      const ss_style *style, const char *label);

/* The straight line y = slope*x + intercept across the whole axes box. */
int ss_panel_add_slope_line(ss_panel *p, double slope, double intercept,
                            const ss_style *style, const char *label);

/* A vertical (horizontal) reference line across the axes box with an
 * optional annotation (markup) at its top (right) end, and legend label. */
int ss_panel_add_vline(ss_panel *p, double x, const ss_style *style, const char *annotation,
                       const char *label);
int ss_panel_add_hline(ss_panel *p, double y, const ss_style *style, const char *annotation,
                       const char *label);

/* A grid of nx*ny values as coloured cells covering x0..x1, y0..y1; value
 * [j*nx + i] is the cell of column i (x) and row j (y, from y0 upwards).
 * zmin/zmax set the colour scale (both NaN = the data's range).  Non-finite
 * cells are left blank.  A colour bar with ticks and zlabel (markup) is drawn
 * right of the axes; other legend entries of the panel go outside.  One grid
 * (heatmap or categories) per panel; its extent is the panel's default
 * range, without widening. */
int ss_panel_add_heatmap(ss_panel *p, size_t nx, size_t ny, double x0, double x1, double y0,
                         double y1, const double *values, double zmin, double zmax,
                         ss_colormap cmap, const char *zlabel);

/* A categorical grid: cats[j*nx + i] in 0..ncat-1 (or negative for blank),
 * category k drawn in palette colour colors[k] (NULL = palette order) and
 * named names[k] (markup) in the legend, placed outside.  ncat 1..16. */
int ss_panel_add_categories(ss_panel *p, size_t nx, size_t ny, double x0, double x1,
                            double y0, double y1, const int *cats, int ncat,
                            const int *colors, const char *const *names);

/* ---- Output ------------------------------------------------------------ */

/* Renders the figure to path, the format chosen by the extension (.png,
 * .svg, .pdf, case-insensitive).  width_px x height_px (16..20000) at dpi
 * (10..2400; 0 = 96).  The file is written to a temporary name in the same
 * directory and renamed, so it is either complete or absent; an existing
 * non-regular target (a device, a FIFO) is written directly.  Output is
 * deterministic: no dates, no varying tags.  Returns SS_OK, SS_EINVAL (bad
 * extension or size, or an error recorded while building), SS_EIO, SS_ENOMEM. */
int ss_figure_save(ss_figure *fig, const char *path, int width_px, int height_px, double dpi,
                   ss_error *err);

/* Renders the figure as ss_figure_save would, format "png", "svg" or "pdf",
 * into memory: *data (malloc'd, the caller frees) of *len bytes.  Returns
 * SS_OK, SS_EINVAL, SS_ENOMEM; on failure *data is NULL. */
int ss_figure_encode(ss_figure *fig, const char *format, int width_px, int height_px,
                     double dpi, unsigned char **data, size_t *len, ss_error *err);

/* Renders into a caller-owned cairo image surface (CAIRO_FORMAT_ARGB32 or
 * RGB24) of its full size at dpi; the pointer is a cairo_surface_t *, kept
 * void here so this header does not need cairo.h.  For tests and embedding. */
int ss_figure_render_image(ss_figure *fig, void *cairo_image_surface, double dpi,
                           ss_error *err);

/* ---- Axis ticks (the command layer rounds automatic ranges with them) ---- */

/* Ticks of an axis. */
#define SS_MAX_TICKS 32
typedef struct ss_ticks {
  int n;                       /* number of ticks */
  double value[SS_MAX_TICKS];  /* tick positions, ascending, inside [lo, hi] */
  char label[SS_MAX_TICKS][32];/* UTF-8 labels, U+2212 minus, scaled by 10^-exp3 */
  int exp3;                    /* common factor 10^exp3 (multiple of 3) or 0 */
  char factor[32];             /* "×10³" or "" when exp3 == 0 */
  double step;                 /* 1, 2 or 5 times a power of ten */
} ss_ticks;

/* Chooses ticks at 1-2-5 steps for [lo, hi] with at most max_ticks (2..
 * SS_MAX_TICKS) ticks, the step the smallest that fits.  Labels carry just
 * enough decimals for the step; when the largest |tick| is >= 1e4 or below
 * 1e-2, a common factor 10^exp3 ("×10³") is taken out.  lo == hi or
 * non-finite input gives a sane range around the value. */
void ss_ticks_compute(double lo, double hi, int max_ticks, ss_ticks *t);

/* ---- Figures of results ---------------------------------------------------- */

/* Figures composed from the library's results (src/plot/compose_*.c): the
 * plot command picks the results, a composer builds the figure and its
 * caption, the command saves it.  Unlike the rest of this header these know
 * the model, the simulator and the analysis (their headers below); nothing
 * prints.  Each returns a new figure (the caller frees it) and, when caption
 * is not NULL, the caption in plain text in *caption (the caller frees it);
 * NULL with err set on failure (SS_ENOMEM "out of memory", or the error of
 * ss_figure_new). */
#include "stickslip/analysis.h"
#include "stickslip/attractor.h"
#include "stickslip/fit.h"

#define SS_COMPOSE_MAX_SERIES 16

/* The options of every composer; a zero-initialised struct is valid (the
 * default title, automatic ranges, the whole run from time 0). */
typedef struct ss_compose_opts {
  const char *title;    /* NULL: the default title; "": none; markup, or text
                         * when it is not valid markup */
  int have_range;       /* x range r0..r1 (characteristic, friction) */
  double r0, r1;
  /* A run's window: points k0..k1 (k1 = 0: to the end), its times shifted by
   * t_offset (the simulated time at which the run starts); partial: the run
   * was cut short (said in the caption of the time histories). */
  size_t k0, k1;
  double t_offset;
  int partial;
  /* Time histories: series[j] drawn in panel panel_of[j] (0..npanels-1);
   * a phase portrait: series[0] against series[1]. */
  const ss_series_info *series[SS_COMPOSE_MAX_SERIES];
  int panel_of[SS_COMPOSE_MAX_SERIES];
  int nseries, npanels;
  int sigma;            /* map: the growth rate as a heatmap (0: the stability) */
  const volatile sig_atomic_t *stop; /* stops a long render (may be NULL) */
} ss_compose_opts;

/* Time histories of a run (plot time): a panel each, the stick phases of both
 * wheels shaded, t on the last panel's x axis.  Needs a run of 2 points or
 * more, 1..SS_COMPOSE_MAX_SERIES series in 1..8 panels. */
ss_figure *ss_compose_time(const ss_run *run, const ss_compose_opts *o, char **caption,
                           ss_error *err);
/* A phase portrait of a run (plot phase): series[0] against series[1] over
 * the window, the start marked; with orb (a cycle, its path drawn from path)
 * the periodic orbit in black over the transient, without it the last fifth
 * of the window emphasised.  orb and path are both NULL or both given. */
ss_figure *ss_compose_phase(const ss_run *run, const ss_orbit *orb, const ss_run *path,
                            const ss_compose_opts *o, char **caption, ss_error *err);
/* The friction torque of a wheel against its angular velocity with the
 * tangent construction c of p and, when eq is not NULL, the equilibria
 * inside the x range (plot characteristic). */
ss_figure *ss_compose_characteristic(const ss_params *p, const ss_characteristic *c,
                                     const ss_equilibria *eq, const ss_compose_opts *o,
                                     char **caption, ss_error *err);
/* The friction coefficient of p's law against the slip velocity, its maximum
 * and, for a set-valued law, the stuck interval at s = 0 (plot friction). */
ss_figure *ss_compose_friction(const ss_params *p, const ss_compose_opts *o, char **caption,
                               ss_error *err);
/* A description's contacts: the distinct friction laws p[0..n-1], each
 * named label[i] (its contacts and law, plain text), in one panel (plot
 * friction); and the
 * tangent construction of each distinct contact in a panel of its own
 * (plot characteristic), c[i] with c[i].M0 and .Km the limiting line as the
 * motor of its part sees it, ml[i] that motor's present line reduced to the
 * wheel (have 0: none, why says so).  about: "drive NAME" and what was set. */
typedef struct ss_compose_motor {
  int have;
  double slope, intercept; /* Nms/rad, Nm: the line at the wheel */
  double M0, Km;           /* the motor's own line */
  const char *motor, *why;
} ss_compose_motor;
ss_figure *ss_compose_friction_laws(int n, const ss_params *p, const char *const *label,
                                    const char *about, const ss_compose_opts *o, char **caption,
                                    ss_error *err);
ss_figure *ss_compose_characteristic_contacts(int n, const ss_params *p,
                                              const ss_characteristic *c,
                                              const ss_compose_motor *ml,
                                              const char *const *label, const char *about,
                                              const ss_compose_opts *o, char **caption,
                                              ss_error *err);
/* Figures of a run on a drive description (plot time and plot phase after
 * drive load; src/plot/plot_compose_rundrive.c).  The description's series
 * are not the registry's: the command computes them (values at the run's
 * output points) and names them; the composer draws them, shades each
 * contact's stick phases from the run's event log (one contact: the full
 * height; two: each alone in its colour, both together grey; three or more:
 * each contact in its own strip of the panel, top to bottom in the
 * description's order, so that none hides another), the legend naming each
 * contact, and says in the title and caption which drive it is. */
typedef struct ss_compose_dseries {
  const char *name;  /* "w.wheel1": the legend and the axis label */
  const char *unit;  /* "rad/s", "" for a pure number */
  const char *desc;  /* one line for the caption: "rate of inertia wheel1" */
  const double *v;   /* its value at each of the run's points */
  int color;         /* palette index */
  int panel;         /* time histories: the panel it is drawn in */
} ss_compose_dseries;
typedef struct ss_compose_drive {
  const ss_run *run;       /* a description's run (run->sys set) */
  const char *drive;       /* the description's name */
  const char *title;       /* its title, may be "" */
  const char *changed;     /* the parameters set since it was loaded ("" none): captions */
  int ncontacts;
  const char *contact[SS_DRIVE_CONTACTS_MAX]; /* names, in the run's contact order */
  int contact_color[SS_DRIVE_CONTACTS_MAX];   /* palette index of each */
} ss_compose_drive;
/* Time histories: n series in npanels panels (o: the window k0..k1, title,
 * stop; its series fields unused). */
ss_figure *ss_compose_drive_time(const ss_compose_drive *d, const ss_compose_dseries *ser, int n,
                                 int npanels, const ss_compose_opts *o, char **caption,
                                 ss_error *err);
/* A phase portrait of ser[1] against ser[0] over the window, the start
 * marked, its last fifth emphasised. */
ss_figure *ss_compose_drive_phase(const ss_compose_drive *d, const ss_compose_dseries ser[2],
                                  const ss_compose_opts *o, char **caption, ss_error *err);

/* Several runs in one figure (plot time|phase ... of A B): each run, its
 * window k0..k1 (k1 = 0: to its end) with its times shifted by t_offset, its
 * name (the title), its legend entry (markup) and the same in plain text for
 * the caption (NULL: the label). */
#define SS_COMPOSE_MAX_RUNS 8
typedef struct ss_compose_run {
  const ss_run *run;
  size_t k0, k1;
  double t_offset;
  const char *name;
  const char *label;
  const char *caption;
  /* NULL: the series of o from the registry (ss_series_fill); else values[j]
   * holds o->series[j] at each of the run's points (a description's series,
   * whose ss_series_info then names it and has no eval) */
  const double *const *values;
} ss_compose_run;
/* The colour of the i-th of several runs (blue, vermillion, green, orange,
 * purple, sky blue, black, grey): the same run the same colour in every
 * figure that draws the same list. */
int ss_compose_run_color(int i);
/* Time histories of 1..SS_COMPOSE_MAX_RUNS runs: the series and panels of o
 * (its window fields unused), each run in its colour, the series of a panel
 * in the dashes solid, dashed, dotted, dash-dot; no stick phases shaded. */
ss_figure *ss_compose_time_runs(const ss_compose_run *runs, int nruns, const ss_compose_opts *o,
                                char **caption, ss_error *err);
/* Phase portraits of the runs: o->series[0] against o->series[1], each run's
 * window thin, its last fifth thick, in its colour, its start marked. */
ss_figure *ss_compose_phase_runs(const ss_compose_run *runs, int nruns, const ss_compose_opts *o,
                                 char **caption, ss_error *err);
/* Several one-parameter sweeps over the same parameter (plot sweep of A B):
 * each its spec, result, boundaries, name, legend label (plain text, valid
 * markup) and the index kept of the series drawn above among the series it
 * kept (-1: none, no attractor drawn for it). */
typedef struct ss_compose_sweep_in {
  const ss_sweep_spec *sp;
  const ss_sweep_result *r;
  const ss_boundary *bound;
  int nbound;
  const char *name, *label;
  int kept;
} ss_compose_sweep_in;
ss_figure *ss_compose_sweeps(const ss_compose_sweep_in *in, int n, const ss_compose_opts *o,
                             char **caption, ss_error *err);
/* A one-parameter sweep sp/sw (plot sweep): above, series si (NULL: w1) at
 * the tracked equilibrium, solid where stable, dashed where not, split where
 * the stability changes (at a boundary of bound[0..nbound-1] over sp->p1
 * there, else where sigma interpolates to 0) and, when kept >= 0 (si's index
 * among the series the sweep kept), the attractor's min and max; below,
 * sigma; the boundaries over sp->p1 as vertical lines in both. */
ss_figure *ss_compose_sweep(const ss_sweep_spec *sp, const ss_sweep_result *sw,
                            const ss_boundary *bound, int nbound, const ss_series_info *si,
                            int kept, const ss_compose_opts *o, char **caption, ss_error *err);
/* A following sweep (sweep ... follow): w1's max and min on the attractor
 * each point reached, up and down in their own colours and markers; below,
 * the period of the cycle. */
ss_figure *ss_compose_follow(const ss_follow_spec *sp, const ss_follow_result *r,
                             const ss_compose_opts *o, char **caption, ss_error *err);
/* The whole grid of a two-parameter sweep (plot map): stable/unstable/no
 * equilibrium per cell or (o->sigma) sigma as a diverging heatmap with its
 * sign changes marked; over it the Hopf and fold curves of bif2 and the onset
 * curves of onset (each NULL or continued in the map's two parameters). */
ss_figure *ss_compose_map(const ss_sweep_spec *sp, const ss_sweep_result *sw, const ss_bif2 *bif2,
                          const ss_onset *onset, const ss_compose_opts *o, char **caption,
                          ss_error *err);
/* The same with the ncc curves of cycle bifurcations cc (branch lpc|ns|pd) over it. */
ss_figure *ss_compose_map_curves(const ss_sweep_spec *sp, const ss_sweep_result *sw,
                                 const ss_bif2 *bif2, const ss_onset *onset,
                                 const ss_c2c_curve *const *cc, int ncc,
                                 const ss_compose_opts *o, char **caption, ss_error *err);
/* Several maps over the same two parameters (plot map of A B), stacked
 * panels on one shared axis of the first parameter (at most
 * SS_COMPOSE_MAX_GRIDS): each its spec, whole grid, the curves over it (as
 * ss_compose_map_curves; may be NULL, 0), name (the title) and label (plain
 * text, valid markup: the panel's name, the first line of its y label);
 * o->sigma: one colour scale for all, else one set of categories. */
#define SS_COMPOSE_MAX_GRIDS 4
typedef struct ss_compose_map_in {
  const ss_sweep_spec *sp;
  const ss_sweep_result *sw;
  const ss_bif2 *bif2;
  const ss_onset *onset;
  const ss_c2c_curve *const *cc;
  int ncc;
  const char *name, *label;
} ss_compose_map_in;
ss_figure *ss_compose_maps(const ss_compose_map_in *in, int n, const ss_compose_opts *o,
                           char **caption, ss_error *err);
/* The onset chart (plot onset after branch onset ... curves; rows O, the chart's curves C):
 * the Hopf curve, the Neimark-Sacker and fold curves of the cycles with their named points,
 * the coexistence region between the stable stick-slip onset and the Hopf curve shaded, the
 * rows marked, the tangent construction's M0. */
ss_figure *ss_compose_chart(const ss_onset_chart *C, const ss_onset *O, const ss_params *p,
                            const ss_curve2 *hopf, double tangent_M0, const ss_compose_opts *o,
                            char **caption, ss_error *err);
/* The whole grid of a basin of attraction (plot basin), at most 16
 * categories: the attractor each start state reaches, the base state marked. */
ss_figure *ss_compose_basin(const ss_basin_spec *sp, const ss_basin_result *r,
                            const ss_compose_opts *o, char **caption, ss_error *err);
/* Several basins over the same two coordinates (plot basin of A B), stacked
 * panels on one shared axis of the first coordinate (at most
 * SS_COMPOSE_MAX_GRIDS): each its spec, whole result, name (the title) and
 * label (plain text, valid markup: the panel's name atop its legend); the
 * categories coloured by kind as in one basin (steady states light blue then
 * green, cycles vermillion, orange, purple, blue, ...), each panel's legend
 * naming its own. */
typedef struct ss_compose_basin_in {
  const ss_basin_spec *sp;
  const ss_basin_result *r;
  const char *name, *label;
} ss_compose_basin_in;
ss_figure *ss_compose_basins(const ss_compose_basin_in *in, int n, const ss_compose_opts *o,
                             char **caption, ss_error *err);
/* A bifurcation diagram (plot branch) in the parameter of b (or B): the
 * steady branches B (may be NULL) in grey with their Hopf points and folds,
 * the branch of cycles b (may be NULL; started from the cycle named
 * cycle_label) as max and min of w1 with its special points and, in a panel
 * below, its largest free multiplier; p: the parameters the caption gives. */
ss_figure *ss_compose_branch(const ss_cycle_branch *b, const char *cycle_label,
                             const ss_branches *B, const ss_params *p, const ss_compose_opts *o,
                             char **caption, ss_error *err);
/* The Floquet figure (plot multipliers): the multipliers in the complex plane
 * with the unit circle, of the cycle orb (named label; the free ones filled,
 * the locked zeros and the trivial 1 marked as such) or, when b is not NULL,
 * of every cycle of the branch b (stable cycles' filled, unstable ones' open,
 * the special points' crossing multipliers; the plane cut at |mu| = 3 and
 * the caption says how many lie beyond); p: the parameters the caption gives. */
ss_figure *ss_compose_multipliers(const ss_orbit *orb, const ss_cycle_branch *b, const char *label,
                                  const ss_params *p, const ss_compose_opts *o, char **caption,
                                  ss_error *err);
/* Several cycles' or branches' multipliers on one plane (plot multipliers of
 * A B): each a cycle orb or a branch b (the other NULL), its parameters p,
 * name (the title) and legend label (plain text, valid markup); each in its
 * colour (ss_compose_run_color) and marker (circle, square, triangle,
 * diamond), a branch's filled where its cycle is stable and open where not;
 * the locked zeros and the trivial 1 once in black; the plane cut at
 * |mu| = 3 when a branch is drawn. */
typedef struct ss_compose_mult_in {
  const ss_orbit *orb;
  const ss_cycle_branch *b;
  const ss_params *p;
  const char *name, *label;
} ss_compose_mult_in;
ss_figure *ss_compose_multipliers_of(const ss_compose_mult_in *in, int n, const ss_compose_opts *o,
                                     char **caption, ss_error *err);
/* The multipliers of a cycle on a description (about: "drive NAME" and what
 * was set, in the caption instead of the paper's parameters). */
ss_figure *ss_compose_multipliers_drive(const ss_orbit *orb, const char *label, const char *about,
                                        const ss_compose_opts *o, char **caption, ss_error *err);
/* Several branches of cycles in the same parameter (plot branch of A B): the
 * max and min of w1 on each cycle, solid stable, dashed not, and below the
 * largest free multiplier's modulus; branch i in ss_compose_run_color(i),
 * named name[i] in the title and label[i] (plain text, valid markup) in the
 * legend. */
ss_figure *ss_compose_branches(const ss_cycle_branch *const *b, const char *const *name,
                               const char *const *label, int n, const ss_compose_opts *o,
                               char **caption, ss_error *err);
/* The onset of stick-slip O (plot onset; parameters p): the Hopf point (as
 * the continued curve hopf when not NULL), the lowest stable cycle, the
 * lowest sticking one, the fold of cycles, the hysteresis band and, when
 * finite and O's first parameter is M0, the tangent construction's M0. */
ss_figure *ss_compose_onset(const ss_onset *O, const ss_params *p, const ss_curve2 *hopf,
                            double tangent_M0, const ss_compose_opts *o, char **caption,
                            ss_error *err);
/* Several onsets in the same two parameters in one figure (plot onset of A
 * B): each its rows O, chart (NULL: the scan's rows only), parameters p,
 * continued Hopf curve (may be NULL), tangent construction's M0, name (the
 * title) and legend label (plain text, valid markup); each in its colour
 * (ss_compose_run_color), the curves told apart by a black key: the Hopf
 * point solid, the lowest stable stick-slip cycle dashed, the fold of cycles
 * dotted, each one's hysteresis band shaded in its colour. */
typedef struct ss_compose_onset_in {
  const ss_onset *O;
  const ss_onset_chart *chart;
  const ss_params *p;
  const ss_curve2 *hopf;
  double tangent_M0;
  const char *name, *label;
} ss_compose_onset_in;
ss_figure *ss_compose_onsets(const ss_compose_onset_in *in, int n, const ss_compose_opts *o,
                             char **caption, ss_error *err);


/* A law fitted to a characteristic (plot fit after fit law): the points
 * s, tau (n; those outside [s_from, s_to] open grey) against log10 s, the
 * fitted law and the starting one (dashed), the residuals in a panel below;
 * the fitted values of r in the legend and caption; file names the data. */
ss_figure *ss_compose_fit_law(const ss_params *start, const ss_params *fitted, const double *s,
                              const double *tau, size_t n, double s_from, double s_to,
                              const ss_fit_result *r, const char *file,
                              const ss_compose_opts *o, char **caption, ss_error *err);
/* The drive fitted to a time history (plot fit after fit PARAM...): a panel
 * per series (1 to 7) with the measured values y (rows x nser) as points, the
 * fitted simulation yhat and the start's yhat0 (dashed; may be NULL); below,
 * each series' residual over its standard deviation. */
ss_figure *ss_compose_fit_history(const double *t, const double *y, const double *yhat,
                                  const double *yhat0, size_t rows, int nser,
                                  const ss_series_info *const *si, const ss_fit_result *r,
                                  const char *file, const ss_compose_opts *o, char **caption,
                                  ss_error *err);
/* The drive fitted to a measured limit cycle (plot fit after fit cycle): a
 * panel per wheel rate measured (nser 1 or 2: w1, w2) with the record y
 * (rows x nser; NULL when the features were given directly) as points, the
 * fitted cycle yhat and the start's yhat0 (dashed; may be NULL) laid over it
 * (ss_fit_cycle_trace), w1's measured extremes as lines; below, each
 * feature's residual (measured - fitted) over its standard error, with the
 * measurement's own +-1.  d the features measured, model the fitted cycle's. */
ss_figure *ss_compose_fit_cycle(const double *t, const double *y, const double *yhat,
                                const double *yhat0, size_t rows, int nser,
                                const ss_fit_cycle_data *d, const double *model,
                                const ss_fit_result *r, const char *file,
                                const ss_compose_opts *o, char **caption, ss_error *err);

#endif
