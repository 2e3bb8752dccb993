/* Building figures: panels, labels, ranges and the items they hold.  Every
 * add function copies what it is given; the figure owns the copies. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <pango/pango.h>

#include "plot_impl.h"

static const double okabe_ito[SS_NCOLORS][3] = {
    {0x00 / 255.0, 0x72 / 255.0, 0xB2 / 255.0}, /* blue */
    {0xD5 / 255.0, 0x5E / 255.0, 0x00 / 255.0}, /* vermillion */
    {0x00 / 255.0, 0x9E / 255.0, 0x73 / 255.0}, /* bluish green */
    {0xE6 / 255.0, 0x9F / 255.0, 0x00 / 255.0}, /* orange */
    {0xCC / 255.0, 0x79 / 255.0, 0xA7 / 255.0}, /* reddish purple */
    {0x56 / 255.0, 0xB4 / 255.0, 0xE9 / 255.0}, /* sky blue */
    {0xF0 / 255.0, 0xE4 / 255.0, 0x42 / 255.0}, /* yellow */
    {0.0, 0.0, 0.0},                            /* black */
    {0x7F / 255.0, 0x7F / 255.0, 0x7F / 255.0}, /* grey */
};

void ss_palette_rgb(int idx, double rgb[3]) {
  int i = ((idx % SS_NCOLORS) + SS_NCOLORS) % SS_NCOLORS;
  memcpy(rgb, okabe_ito[i], sizeof okabe_ito[i]);
}

/* Viridis at 0, 0.1, ..., 1 (matplotlib's values), linearly interpolated. */
static const unsigned viridis11[11] = {0x440154, 0x482475, 0x414487, 0x355f8d,
                                       0x2a788e, 0x21918c, 0x22a884, 0x44bf70,
                                       0x7ad151, 0xbddf26, 0xfde725};

/* Linear interpolation in 11 colours 0xRRGGBB at t = 0, 0.1, ..., 1. */
static void lerp11(const unsigned tab[11], double t, double rgb[3]) {
  double u = t * 10.0;
  int k = (int)floor(u);
  if (k >= 10) k = 9;
  double f = u - k;
  for (int c = 0; c < 3; c++) {
    double a = (double)((tab[k] >> (16 - 8 * c)) & 0xff) / 255.0;
    double b = (double)((tab[k + 1] >> (16 - 8 * c)) & 0xff) / 255.0;
    rgb[c] = a + (b - a) * f;
  }
}

void ssi_cmap_rgb(ss_colormap cmap, double t, double rgb[3]) {
  if (!(t >= 0)) t = 0;
  if (t > 1) t = 1;
  if (cmap == SS_CMAP_GREY) {
    rgb[0] = rgb[1] = rgb[2] = 1.0 - t;
    return;
  }
  if (cmap == SS_CMAP_DIVERGING) {
    /* ColorBrewer RdBu (11 classes), blue at 0, white in the middle, red at 1 */
    static const unsigned rdbu[11] = {0x053061, 0x2166ac, 0x4393c3, 0x92c5de, 0xd1e5f0, 0xf7f7f7,
                                      0xfddbc7, 0xf4a582, 0xd6604d, 0xb2182b, 0x67001f};
    lerp11(rdbu, t, rgb);
    return;
  }
  lerp11(viridis11, t, rgb);
}

int ssi_fig_fail(ss_figure *fig, ss_error *err) {
  if (fig && fig->first_err.code == 0) fig->first_err = *err;
  return err->code;
}

static int fail(ss_figure *fig, int code, const char *fmt, const char *arg) {
  ss_error e;
  ss_error_set(&e, code, fmt, arg);
  return ssi_fig_fail(fig, &e);
}

/* The same for an argument out of range (SS_EINVAL), with its value. */
static int fail_g(ss_figure *fig, const char *fmt, double v) {
  ss_error e;
  ss_error_set(&e, SS_EINVAL, fmt, v);
  return ssi_fig_fail(fig, &e);
}

int ssi_markup_ok(const char *markup) {
  return pango_parse_markup(markup, -1, 0, NULL, NULL, NULL, NULL) ? 1 : 0;
}

/* Copies markup after checking that pango can parse it; NULL stays NULL. */
static int dup_markup(ss_figure *fig, const char *markup, char **out) {
  *out = NULL;
  if (!markup) return SS_OK;
  GError *gerr = NULL;
  if (!pango_parse_markup(markup, -1, 0, NULL, NULL, NULL, &gerr)) {
    ss_error e;
    ss_error_set(&e, SS_EINVAL, "bad label markup '%s': %s (write &amp; for &, &lt; for <)",
                 markup, gerr ? gerr->message : "parse error");
    if (gerr) g_error_free(gerr);
    return ssi_fig_fail(fig, &e);
  }
  *out = strdup(markup);
  if (!*out) return fail(fig, SS_ENOMEM, "out of memory copying label '%s'", markup);
  return SS_OK;
}

ss_figure *ss_figure_new(int npanels, ss_error *err) {
  if (npanels < 1 || npanels > SS_MAX_PANELS) {
    ss_error_set(err, SS_EINVAL, "a figure has 1 to %d panels, not %d", SS_MAX_PANELS, npanels);
    return NULL;
  }
  ss_figure *fig = calloc(1, sizeof *fig);
  if (!fig) {
    ss_error_set(err, SS_ENOMEM, "out of memory creating a figure of %d panels", npanels);
    return NULL;
  }
  fig->npanels = npanels;
  fig->font_pt = 10.0;
  for (int i = 0; i < npanels; i++) {
    ss_panel *p = &fig->panel[i];
    p->fig = fig;
    p->grid = 1;
    p->weight = 1.0;
    p->legend = SS_LEGEND_AUTO;
  }
  return fig;
}

static void free_item(item *it) {
  free(it->label);
  free(it->annot);
  free(it->x);
  free(it->y);
  free(it->z);
  free(it->cats);
  for (int k = 0; k < 16; k++) free(it->catname[k]);
}

void ss_figure_set_stop(ss_figure *fig, const volatile sig_atomic_t *stop) {
  if (fig) fig->stop = stop;
}

void ss_figure_free(ss_figure *fig) {
  if (!fig) return;
  for (int i = 0; i < fig->npanels; i++) {
    ss_panel *p = &fig->panel[i];
    for (size_t k = 0; k < p->nitems; k++) free_item(&p->items[k]);
    free(p->items);
    free(p->xlabel);
    free(p->ylabel);
  }
  free(fig->title);
  free(fig);
}

ss_panel *ss_figure_panel(ss_figure *fig, int i) {
  if (!fig || i < 0 || i >= fig->npanels) return NULL;
  return &fig->panel[i];
}

int ss_figure_npanels(const ss_figure *fig) { return fig ? fig->npanels : 0; }

int ss_figure_set_title(ss_figure *fig, const char *markup) {
  char *t;
  int rc = dup_markup(fig, markup, &t);
  if (rc) return rc;
  free(fig->title);
  fig->title = t;
  return SS_OK;
}

int ss_panel_set_height(ss_panel *p, double weight) {
  if (!(weight >= 0.05 && weight <= 20))
    return fail_g(p->fig, "panel height weight %g is out of range: use 0.05 to 20", weight);
  p->weight = weight;
  return SS_OK;
}

static int set_label(ss_panel *p, char **slot, const char *markup) {
  char *t;
  int rc = dup_markup(p->fig, markup, &t);
  if (rc) return rc;
  free(*slot);
  *slot = t;
  return SS_OK;
}

int ss_panel_set_xlabel(ss_panel *p, const char *m) { return set_label(p, &p->xlabel, m); }
int ss_panel_set_ylabel(ss_panel *p, const char *m) { return set_label(p, &p->ylabel, m); }

/* Fixes an axis' range to [lo, hi] (finite, lo < hi) in *fixed, *plo, *phi. */
static int set_range(ss_panel *p, const char *axis, double lo, double hi, int *fixed, double *plo,
                     double *phi) {
  if (!(isfinite(lo) && isfinite(hi) && lo < hi)) {
    ss_error e;
    ss_error_set(&e, SS_EINVAL, "%s range [%g, %g] is invalid: need finite lo < hi", axis, lo, hi);
    return ssi_fig_fail(p->fig, &e);
  }
  *fixed = 1;
  *plo = lo;
  *phi = hi;
  return SS_OK;
}

/* A range on a log axis: its logs (lo > 0). */
static int log_range(ss_panel *p, const char *axis, double *lo, double *hi) {
  if (*lo > 0 && *hi > *lo) {
    *lo = log10(*lo), *hi = log10(*hi);
    return SS_OK;
  }
  ss_error e;
  ss_error_set(&e, SS_EINVAL, "%s range [%g, %g] on a log axis: need 0 < lo < hi", axis, *lo, *hi);
  return ssi_fig_fail(p->fig, &e);
}

int ss_panel_set_xrange(ss_panel *p, double lo, double hi) {
  if (p->logx && log_range(p, "x", &lo, &hi)) return SS_EINVAL;
  return set_range(p, "x", lo, hi, &p->fixed_x, &p->xlo, &p->xhi);
}

int ss_panel_set_yrange(ss_panel *p, double lo, double hi) {
  if (p->logy && log_range(p, "y", &lo, &hi)) return SS_EINVAL;
  return set_range(p, "y", lo, hi, &p->fixed_y, &p->ylo, &p->yhi);
}

/* ---- Log axes ------------------------------------------------------------------------ */

static double lg(double v) { return v > 0 ? log10(v) : NAN; }

static void lg_all(double *v, size_t n) {
  for (size_t i = 0; v && i < n; i++) v[i] = lg(v[i]);
}

int ss_panel_set_log(ss_panel *p, int axis, ss_error *err) {
  ss_error e;
  int *flag = axis ? &p->logy : &p->logx;
  if (*flag) return SS_OK;
  for (size_t k = 0; k < p->nitems; k++) {
    item_kind kd = p->items[k].kind;
    if (kd == IT_SLOPE || kd == IT_HEATMAP || kd == IT_CATEGORIES ||
        (kd == IT_LINE && p->items[k].extend)) {
      ss_error_set(&e, SS_EINVAL, "a log %s axis would bend this figure's straight lines or "
                   "grid cells: not available for it", axis ? "y" : "x");
      if (err) *err = e;
      return ssi_fig_fail(p->fig, &e);
    }
  }
  size_t m = 0, positive = 0;
  for (size_t k = 0; k < p->nitems; k++) {
    item *it = &p->items[k];
    int keep = 1;
    switch (it->kind) {
    case IT_SERIES:
      if (axis) lg_all(it->y, it->n);
      else lg_all(it->x, it->n);
      for (size_t i = 0; i < it->n; i++) positive += isfinite(axis ? it->y[i] : it->x[i]);
      break;
    case IT_BAND:
      if (axis) lg_all(it->y, it->n), lg_all(it->z, it->n);
      else lg_all(it->x, it->n);
      break;
    case IT_XSPAN:
      if (!axis) {
        keep = it->x1 > 0;
        /* a span from 0 or below: from far below the axis (clipped) */
        it->x0 = it->x0 > 0 ? log10(it->x0) : lg(it->x1) - 30;
        it->x1 = lg(it->x1);
      }
      break;
    case IT_VLINE:
      if (!axis) it->x0 = lg(it->x0), keep = isfinite(it->x0);
      break;
    case IT_HLINE:
      if (axis) it->y0 = lg(it->y0), keep = isfinite(it->y0);
      break;
    default: /* points and segments: both ends on the axis */
      if (axis) it->y0 = lg(it->y0), it->y1 = lg(it->y1);
      else it->x0 = lg(it->x0), it->x1 = lg(it->x1);
      keep = axis ? isfinite(it->y0) && (it->kind == IT_POINT || isfinite(it->y1))
                  : isfinite(it->x0) && (it->kind == IT_POINT || isfinite(it->x1));
      positive += keep && it->kind == IT_POINT;
      break;
    }
    if (keep) p->items[m++] = *it;
    else free_item(it);
  }
  p->nitems = m;
  if (axis ? p->fixed_y : p->fixed_x) { /* a range fixed before: its logs, or the data's */
    double *lo = axis ? &p->ylo : &p->xlo, *hi = axis ? &p->yhi : &p->xhi;
    if (*lo > 0) *lo = log10(*lo), *hi = log10(*hi);
    else if (axis) p->fixed_y = 0;
    else p->fixed_x = 0;
  }
  *flag = 1;
  if (!positive) {
    ss_error_set(&e, SS_EINVAL, "a log %s axis needs positive values: the figure has none",
                 axis ? "y" : "x");
    if (err) *err = e;
    return ssi_fig_fail(p->fig, &e);
  }
  return SS_OK;
}

/* "10" and the exponent in superscript digits, or the value for |k| <= 3. */
static void decade_label(int k, char *buf, size_t size) {
  static const char *const sup[] = {"\u2070", "\u00b9", "\u00b2", "\u00b3", "\u2074",
                                    "\u2075", "\u2076", "\u2077", "\u2078", "\u2079"};
  if (k >= -3 && k <= 3) {
    snprintf(buf, size, "%.*f", k < 0 ? -k : 0, pow(10, k));
    return;
  }
  char d[16];
  snprintf(d, sizeof d, "%d", k < 0 ? -k : k);
  snprintf(buf, size, "10%s", k < 0 ? "\u207b" : "");
  for (char *c = d; *c; c++) strncat(buf, sup[*c - '0'], size - strlen(buf) - 1);
}

void ssi_log_ticks(double lo, double hi, int maxt, ss_ticks *t) {
  if (maxt < 2) maxt = 2;
  if (maxt > SS_MAX_TICKS) maxt = SS_MAX_TICKS;
  if (hi - lo >= 1) {
    static const int steps[] = {1, 2, 5, 10, 20, 50, 100};
    int step = 100;
    for (size_t i = 0; i < sizeof steps / sizeof steps[0]; i++)
      if (floor(hi / steps[i]) - ceil(lo / steps[i]) + 1 <= maxt) {
        step = steps[i];
        break;
      }
    memset(t, 0, sizeof *t);
    t->step = step;
    for (double v = ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 && t->n < SS_MAX_TICKS;
         v += step) {
      t->value[t->n] = v;
      decade_label((int)lround(v), t->label[t->n], sizeof t->label[t->n]);
      t->n++;
    }
    return;
  }
  /* less than a decade: the linear ticks of the values, at their logs */
  ss_ticks_compute(pow(10, lo), pow(10, hi), maxt, t);
  double step = INFINITY;
  for (int i = 0; i < t->n; i++) {
    t->value[i] = lg(t->value[i]);
    if (i && t->value[i] - t->value[i - 1] < step) step = t->value[i] - t->value[i - 1];
  }
  t->step = isfinite(step) ? step : hi - lo;
}

void ss_panel_set_grid(ss_panel *p, int on) { p->grid = on != 0; }
void ss_panel_set_equal_aspect(ss_panel *p, int on) { p->equal = on != 0; }
void ss_panel_set_legend(ss_panel *p, ss_legend_pos pos) { p->legend = pos; }

/* Appends a zeroed item with a resolved style; NULL on out of memory. */
static item *new_item(ss_panel *p, item_kind kind, const ss_style *style, int auto_color) {
  if (p->nitems == p->cap) {
    size_t cap = p->cap ? 2 * p->cap : 8;
    item *n = realloc(p->items, cap * sizeof *n);
    if (!n) {
      fail(p->fig, SS_ENOMEM, "out of memory adding a plot item%s", "");
      return NULL;
    }
    p->items = n;
    p->cap = cap;
  }
  item *it = &p->items[p->nitems];
  memset(it, 0, sizeof *it);
  it->kind = kind;
  if (style) it->style = *style;
  else it->style.color = auto_color ? SS_COLOR_AUTO : SS_COLOR_BLACK;
  if (it->style.color == SS_COLOR_AUTO) it->style.color = p->next_color++;
  if (!(it->style.width > 0)) it->style.width = 1.25;
  if (!(it->style.marker_size > 0)) it->style.marker_size = 5.0;
  if (!(it->style.opacity > 0) || it->style.opacity > 1) it->style.opacity = 1.0;
  return it;
}

/* Fills label/annotation of the newest item, dropping it on failure. */
static int finish_item(ss_panel *p, item *it, const char *label, const char *annot) {
  int rc = dup_markup(p->fig, label, &it->label);
  if (!rc) rc = dup_markup(p->fig, annot, &it->annot);
  if (rc) {
    free_item(it);
    return rc;
  }
  p->nitems++;
  return SS_OK;
}

int ss_panel_add_series(ss_panel *p, const double *x, const double *y, size_t n,
                        const ss_style *style, const char *label) {
  if (n > 0 && (!x || !y)) return fail(p->fig, SS_EINVAL, "series '%s' has no data arrays",
                                       label ? label : "");
  if (n > SIZE_MAX / (2 * sizeof(double)))
    return fail(p->fig, SS_ELIMIT, "series '%s' is too long", label ? label : "");
  item *it = new_item(p, IT_SERIES, style, 1);
  if (!it) return SS_ENOMEM;
  if (n) {
    it->x = malloc(n * sizeof *it->x);
    it->y = malloc(n * sizeof *it->y);
    if (!it->x || !it->y) {
      free_item(it);
      return fail(p->fig, SS_ENOMEM, "out of memory copying series '%s'", label ? label : "");
    }
    memcpy(it->x, x, n * sizeof *x);
    memcpy(it->y, y, n * sizeof *y);
  }
  it->n = n;
  return finish_item(p, it, label, NULL);
}

int ss_panel_add_phase(ss_panel *p, const double *x, const double *y, size_t n,
                       size_t cycle_start, int color, const char *transient_label,
                       const char *cycle_label) {
  if (color == SS_COLOR_AUTO) color = p->next_color++;
  if (cycle_start > n) cycle_start = n;
  int rc = SS_OK;
  if (cycle_start > 0) {
    ss_style tr = {.color = color, .width = 0.6, .opacity = 0.45};
    /* Overlap by one point so the two parts join. */
    size_t m = cycle_start < n ? cycle_start + 1 : cycle_start;
    rc = ss_panel_add_series(p, x, y, m, &tr, transient_label);
    if (rc) return rc;
  }
  if (cycle_start < n) {
    ss_style cy = {.color = color, .width = 2.0};
    rc = ss_panel_add_series(p, x + cycle_start, y + cycle_start, n - cycle_start, &cy,
                             cycle_label);
    if (rc) return rc;
  }
  if (n > 0) {
    ss_style st = {.color = SS_COLOR_BLACK, .marker = SS_MARKER_CIRCLE, .marker_size = 6,
                   .marker_open = 1, .width = 1.2};
    rc = ss_panel_add_point(p, x[0], y[0], &st, "start", SS_ANCHOR_NE, NULL);
  }
  return rc;
}

int ss_panel_add_xspan(ss_panel *p, double x0, double x1, int color, double opacity,
                       const char *label) {
  return ss_panel_add_xspan_part(p, x0, x1, 0, 1, color, opacity, label);
}

int ss_panel_add_xspan_part(ss_panel *p, double x0, double x1, double top, double bottom,
                            int color, double opacity, const char *label) {
  if (!(top >= 0 && bottom <= 1 && top < bottom))
    return fail_g(p->fig, "shaded span: part from %g of the height, need 0 <= top < bottom <= 1",
                  top);
  if (!isfinite(x0) || !isfinite(x1))
    return fail(p->fig, SS_EINVAL, "shaded span '%s' has a non-finite end", label ? label : "");
  ss_style st = {.color = color == SS_COLOR_AUTO ? SS_COLOR_GREY : color,
                 .opacity = opacity > 0 && opacity <= 1 ? opacity : 0.25};
  item *it = new_item(p, IT_XSPAN, &st, 0);
  if (!it) return SS_ENOMEM;
  it->x0 = fmin(x0, x1);
  it->x1 = fmax(x0, x1);
  it->y0 = top;
  it->y1 = bottom;
  return finish_item(p, it, label, NULL);
}

int ss_panel_add_band(ss_panel *p, const double *x, const double *ylo, const double *yhi,
                      size_t n, int color, double opacity, const char *label) {
  if (n > 0 && (!x || !ylo || !yhi))
    return fail(p->fig, SS_EINVAL, "band '%s' has no data arrays", label ? label : "");
  if (n > SIZE_MAX / (3 * sizeof(double)))
    return fail(p->fig, SS_ELIMIT, "band '%s' is too long", label ? label : "");
  ss_style st = {.color = color == SS_COLOR_AUTO ? SS_COLOR_GREY : color,
                 .opacity = opacity > 0 && opacity <= 1 ? opacity : 0.25};
  item *it = new_item(p, IT_BAND, &st, 0);
  if (!it) return SS_ENOMEM;
  if (n) {
    it->x = malloc(n * sizeof *it->x);
    it->y = malloc(n * sizeof *it->y);
    it->z = malloc(n * sizeof *it->z);
    if (!it->x || !it->y || !it->z) {
      free_item(it);
      return fail(p->fig, SS_ENOMEM, "out of memory copying band '%s'", label ? label : "");
    }
    memcpy(it->x, x, n * sizeof *x);
    memcpy(it->y, ylo, n * sizeof *ylo);
    memcpy(it->z, yhi, n * sizeof *yhi);
  }
  it->n = n;
  return finish_item(p, it, label, NULL);
}

int ss_panel_add_point(ss_panel *p, double x, double y, const ss_style *style,
                       const char *annotation, ss_anchor anchor, const char *legend) {
  ss_style def = {.color = SS_COLOR_BLACK, .marker = SS_MARKER_CIRCLE};
  item *it = new_item(p, IT_POINT, style ? style : &def, 0);
  if (!it) return SS_ENOMEM;
  if (it->style.marker == SS_MARKER_NONE) it->style.marker = SS_MARKER_CIRCLE;
  it->x0 = x;
  it->y0 = y;
  it->anchor = anchor;
  return finish_item(p, it, legend, annotation);
}

int ss_panel_add_line(ss_panel *p, double x0, double y0, double x1, double y1, int extend,
                      const ss_style *style, const char *label) {
  if (!isfinite(x0) || !isfinite(y0) || !isfinite(x1) || !isfinite(y1) ||
      (extend && x0 == x1 && y0 == y1))
    return fail(p->fig, SS_EINVAL, "line '%s' needs two finite, distinct points",
                label ? label : "");
  item *it = new_item(p, IT_LINE, style, 0);
  if (!it) return SS_ENOMEM;
  it->x0 = x0, it->y0 = y0, it->x1 = x1, it->y1 = y1;
  it->extend = extend != 0;
  return finish_item(p, it, label, NULL);
}

int ss_panel_add_slope_line(ss_panel *p, double slope, double intercept, const ss_style *style,
                            const char *label) {
  if (!isfinite(slope) || !isfinite(intercept))
    return fail(p->fig, SS_EINVAL, "line '%s' has a non-finite slope or intercept",
                label ? label : "");
  item *it = new_item(p, IT_SLOPE, style, 0);
  if (!it) return SS_ENOMEM;
  it->x0 = slope;
  it->y0 = intercept;
  return finish_item(p, it, label, NULL);
}

static int add_ref(ss_panel *p, item_kind k, double v, const ss_style *style,
                   const char *annotation, const char *label) {
  if (!isfinite(v))
    return fail(p->fig, SS_EINVAL, "reference line '%s' is at a non-finite position",
                label ? label : annotation ? annotation : "");
  ss_style def = {.color = SS_COLOR_GREY, .width = 1.0, .dash = SS_DASH_DASHED};
  item *it = new_item(p, k, style ? style : &def, 0);
  if (!it) return SS_ENOMEM;
  it->x0 = it->y0 = v;
  return finish_item(p, it, label, annotation);
}

int ss_panel_add_vline(ss_panel *p, double x, const ss_style *style, const char *annotation,
                       const char *label) {
  return add_ref(p, IT_VLINE, x, style, annotation, label);
}

int ss_panel_add_hline(ss_panel *p, double y, const ss_style *style, const char *annotation,
                       const char *label) {
  return add_ref(p, IT_HLINE, y, style, annotation, label);
}

static int check_grid(ss_panel *p, size_t nx, size_t ny, double x0, double x1, double y0,
                      double y1, const void *data) {
  if (!data || nx < 1 || ny < 1 || nx > 100000 || ny > 100000 || nx * ny > 10000000)
    return fail(p->fig, SS_EINVAL, "grid size is invalid: need data and 1..100000 cells per side%s",
                "");
  if (!isfinite(x0) || !isfinite(x1) || !isfinite(y0) || !isfinite(y1) || x0 == x1 || y0 == y1)
    return fail(p->fig, SS_EINVAL, "grid extent is invalid: need finite x0 != x1, y0 != y1%s", "");
  for (size_t k = 0; k < p->nitems; k++)
    if (p->items[k].kind == IT_HEATMAP || p->items[k].kind == IT_CATEGORIES)
      return fail(p->fig, SS_EINVAL, "a panel holds one grid; this one already has one%s", "");
  return SS_OK;
}

/* A new grid item (IT_HEATMAP: doubles, IT_CATEGORIES: ints) holding a copy
 * of data's nx * ny cells over ext = {x0, x1, y0, y1}; NULL with *rc set. */
static item *new_grid(ss_panel *p, item_kind kind, size_t nx, size_t ny, const double ext[4],
                      const void *data, int *rc) {
  *rc = SS_ENOMEM;
  item *it = new_item(p, kind, NULL, 0);
  if (!it) return NULL;
  size_t size = nx * ny * (kind == IT_HEATMAP ? sizeof *it->z : sizeof *it->cats);
  void *copy = malloc(size);
  if (!copy) {
    free_item(it);
    *rc = fail(p->fig, SS_ENOMEM, "out of memory copying %s",
               kind == IT_HEATMAP ? "a heatmap" : "a categorical grid");
    return NULL;
  }
  memcpy(copy, data, size);
  if (kind == IT_HEATMAP) it->z = copy;
  else it->cats = copy;
  it->nx = nx, it->ny = ny;
  it->x0 = ext[0], it->x1 = ext[1], it->y0 = ext[2], it->y1 = ext[3];
  return it;
}

int ss_panel_add_heatmap(ss_panel *p, size_t nx, size_t ny, double x0, double x1, double y0,
                         double y1, const double *values, double zmin, double zmax,
                         ss_colormap cmap, const char *zlabel) {
  int rc = check_grid(p, nx, ny, x0, x1, y0, y1, values);
  if (rc) return rc;
  item *it = new_grid(p, IT_HEATMAP, nx, ny, (const double[4]){x0, x1, y0, y1}, values, &rc);
  if (!it) return rc;
  if (isnan(zmin) && isnan(zmax)) {
    zmin = INFINITY, zmax = -INFINITY;
    for (size_t k = 0; k < nx * ny; k++)
      if (isfinite(values[k])) zmin = fmin(zmin, values[k]), zmax = fmax(zmax, values[k]);
    if (!(zmin <= zmax)) zmin = 0, zmax = 1;
  }
  if (!isfinite(zmin) || !isfinite(zmax) || zmin > zmax) {
    free_item(it);
    ss_error e;
    ss_error_set(&e, SS_EINVAL, "colour scale [%g, %g] is invalid: need finite zmin <= zmax",
                 zmin, zmax);
    return ssi_fig_fail(p->fig, &e);
  }
  if (zmin == zmax) {
    double d = zmin != 0 ? fabs(zmin) * 0.1 : 1.0;
    zmin -= d, zmax += d;
  }
  it->zmin = zmin, it->zmax = zmax;
  it->cmap = cmap;
  p->legend = SS_LEGEND_NONE == p->legend ? SS_LEGEND_NONE : SS_LEGEND_OUTSIDE;
  return finish_item(p, it, zlabel, NULL);
}

int ss_panel_add_categories(ss_panel *p, size_t nx, size_t ny, double x0, double x1, double y0,
                            double y1, const int *cats, int ncat, const int *colors,
                            const char *const *names) {
  int rc = check_grid(p, nx, ny, x0, x1, y0, y1, cats);
  if (rc) return rc;
  if (ncat < 1 || ncat > 16) {
    ss_error e;
    ss_error_set(&e, SS_EINVAL, "a categorical grid has 1 to 16 categories, not %d", ncat);
    return ssi_fig_fail(p->fig, &e);
  }
  for (size_t k = 0; k < nx * ny; k++)
    if (cats[k] >= ncat) {
      ss_error e;
      ss_error_set(&e, SS_EINVAL, "category %d at cell %zu is out of range 0..%d", cats[k], k,
                   ncat - 1);
      return ssi_fig_fail(p->fig, &e);
    }
  item *it = new_grid(p, IT_CATEGORIES, nx, ny, (const double[4]){x0, x1, y0, y1}, cats, &rc);
  if (!it) return rc;
  it->ncat = ncat;
  for (int k = 0; k < ncat; k++) {
    it->catcolor[k] = colors ? colors[k] : k;
    if (names && names[k]) {
      rc = dup_markup(p->fig, names[k], &it->catname[k]);
      if (rc) {
        free_item(it);
        return rc;
      }
    }
  }
  if (p->legend != SS_LEGEND_NONE) p->legend = SS_LEGEND_OUTSIDE;
  return finish_item(p, it, NULL, NULL);
}
