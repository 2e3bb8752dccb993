/* Private to the plotting library's composers (plot_compose_*.c): the
 * labels, colours and caption phrases every figure of results uses.  Not
 * part of the API. */
#ifndef STICKSLIP_PLOT_COMPOSE_TEXT_H
#define STICKSLIP_PLOT_COMPOSE_TEXT_H

#include <stddef.h>

#include "stickslip/plot.h"

#define SSI_PHID "\u03c6\u0307"
#define SSI_MINUS "\u2212"

/* The growing string is the model layer's (ss_sbuf, stickslip/base.h). */

/* A number for a label: %.*g with U+2212 for the minus sign. */
const char *ssi_plot_num(double x, int prec, char *buf, size_t size);
/* The palette colour of a registry quantity, the same in every figure. */
int ssi_series_color(const ss_series_info *si);
/* The colour of wheel w's stick phases. */
int ssi_wheel_color(int w);
/* "label (unit)" of a series, markup. */
void ssi_axis_label(ss_sbuf *sb, const ss_series_info *si);
/* A phase portrait's axes: x and y labelled by their series, the legend
 * outside. */
void ssi_phase_axes(ss_panel *pa, const ss_series_info *sx, const ss_series_info *sy);
/* Stick phases in time order, grown by ssi_span_add (the callback of
 * ss_run_stick_spans; failed set when out of memory); the caller frees a
 * and b. */
typedef struct ssi_spans {
  size_t n, cap;
  double *a, *b;
  int failed;
} ssi_spans;
void ssi_span_add(double a, double b, void *spans);
/* Two contacts' stick phases shaded so that their translucent colours never
 * blend into one the legend has not: each where it sticks alone (color[w],
 * legend label[w]), both at once in grey (legend both; NULL labels: no
 * legend entry).  Returns the number of overlaps. */
long ssi_shade_apart(ss_panel *pa, const ssi_spans S[2], double off, const char *const label[2],
                     const int color[2], const char *both);
/* "symbol (unit)" of a parameter, markup. */
void ssi_param_axis(ss_sbuf *sb, const ss_param_info *pi);
/* An onset diagram's frame: p1 over p2 on the axes, an automatic legend,
 * and where p1 is M0 the tangent construction's M0 (if finite) as a line. */
void ssi_onset_frame(ss_panel *pa, const ss_param_info *p1, const ss_param_info *p2,
                     double tangent_M0);
/* A legend entry of text alone (markup), no sample: the name of a panel of
 * several stacked ones, added before its other items (it heads the legend). */
void ssi_legend_heading(ss_panel *pa, const char *markup);
/* Where panel i of n stacked ones is, for a caption: "top", "bottom",
 * "second", "third". */
const char *ssi_panel_place(int i, int n);
/* For captions: M0, Km and every other physical parameter that differs from
 * the paper's but x1 and x2 (may be NULL). */
void ssi_caption_params_x(ss_sbuf *sb, const ss_params *p, const ss_param_info *x1,
                          const ss_param_info *x2);
/* "; other parameters: ..." of a sweep's spec, or on a description
 * "; drive NAME (its other parameters as set)": the table's are not its. */
void ssi_caption_spec_params(ss_sbuf *sb, const ss_sweep_spec *sp);
void ssi_caption_params(ss_sbuf *sb, const ss_params *p);
/* The same as markup for a figure title. */
void ssi_title_params(ss_sbuf *sb, const ss_params *p);
/* Widens an automatic axis range to the finest tick step (ends on a tick). */
void ssi_nice_range(double *lo, double *hi);
/* The title: title (NULL: the default markup def; "": none; as text when it
 * is not valid markup). */
void ssi_set_title(ss_figure *fig, const char *title, const char *def);
/* A figure of npanels panels that *stop stops (stop may be NULL); NULL with
 * err set. */
ss_figure *ssi_new_figure(int npanels, const volatile sig_atomic_t *stop, ss_error *err);
/* The same with ncols scratch columns of n doubles each in one block
 * (*cols, freed by the caller with free(*cols)); NULL (nothing left
 * allocated) when either fails. */
ss_figure *ssi_new_figure_cols(int npanels, const volatile sig_atomic_t *stop, int ncols,
                               size_t n, double **cols, ss_error *err);
/* Fails with "out of memory" in err; returns NULL. */
ss_figure *ssi_no_memory(ss_error *err);
/* Hands the title and caption buffers back: the caption into *caption when
 * caption is not NULL (freed otherwise); NULL and "out of memory" when it
 * cannot be copied (the figure freed). */
ss_figure *ssi_compose_done(ss_figure *fig, ss_sbuf *tb, ss_sbuf *cb, char **caption,
                            ss_error *err);

#endif
