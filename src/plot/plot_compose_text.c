/* The text of the figures of results (plot_compose_text.h): the
 * labels, colours and caption phrases from the registries, the title and the
 * end of every composer. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_compose_text.h"
#include "plot_internal.h"

/* ---- Labels and captions ------------------------------------------------------- */

/* A number for a label: %.*g with U+2212 for the minus sign. */
const char *ssi_plot_num(double x, int prec, char *buf, size_t size) {
  char t[32];
  snprintf(t, sizeof t, "%.*g", prec, x);
  /* -0 (and what rounds to it) is 0 */
  if (t[0] == '-' && strspn(t + 1, "0.") == strlen(t + 1)) memmove(t, t + 1, strlen(t));
  if (t[0] == '-') snprintf(buf, size, SSI_MINUS "%s", t + 1);
  else snprintf(buf, size, "%s", t);
  return buf;
}

/* The palette colour of a registry quantity, the same in every figure. */
int ssi_series_color(const ss_series_info *si) {
  static const struct { const char *name; int color; } fixed[] = {
      {"phir", SS_COLOR_GREEN},     {"wr", SS_COLOR_GREEN},         {"rtwist", SS_COLOR_GREEN},
      {"Mcoupling", SS_COLOR_GREEN}, {"Mm", SS_COLOR_ORANGE},       {"twist", SS_COLOR_PURPLE},
      {"Mshaft", SS_COLOR_PURPLE},  {"Wm", SS_COLOR_ORANGE},        {"Wf", SS_COLOR_SKYBLUE},
      {"Dslip", SS_COLOR_VERMILLION}, {"Wtrac", SS_COLOR_GREEN},    {"Ekin", SS_COLOR_BLUE},
      {"Epot", SS_COLOR_PURPLE},    {"Ebal", SS_COLOR_BLACK},       {"t", SS_COLOR_BLACK},
  };
  for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++)
    if (strcmp(fixed[i].name, si->name) == 0) return fixed[i].color;
  size_t l = strlen(si->name);
  if (l && si->name[l - 1] == '1') return SS_COLOR_BLUE;
  if (l && si->name[l - 1] == '2') return SS_COLOR_VERMILLION;
  return SS_COLOR_BLACK;
}

int ssi_wheel_color(int w) { return w == 0 ? SS_COLOR_BLUE : SS_COLOR_VERMILLION; }

/* "label (unit)" of a series, markup. */
void ssi_axis_label(ss_sbuf *sb, const ss_series_info *si) {
  ss_sb_printf(sb, "%s", si->label);
  if (si->unit[0]) ss_sb_printf(sb, " (%s)", si->unit);
}

/* The motor-line parameters and every other physical parameter that differs
 * from the paper's, for captions: "M0 = 15300 Nm, Km = -10000 Nms/rad". */
void ssi_caption_params_x(ss_sbuf *sb, const ss_params *p, const ss_param_info *x1,
                           const ss_param_info *x2) {
  ss_params def;
  ss_params_default(&def);
  char v[64];
  size_t len0 = sb->len;
  for (size_t i = 0; i < ss_param_count(); i++) {
    const ss_param_info *pi = ss_param_at(i);
    if (strcmp(pi->group, "solver") == 0 || pi == x1 || pi == x2) continue;
    double x = ss_param_get(p, pi), d = ss_param_get(&def, pi);
    int motor = strcmp(pi->name, "M0") == 0 || strcmp(pi->name, "Km") == 0;
    int same = (isnan(x) && isnan(d)) || x == d;
    if (!motor && same) continue;
    ss_param_format(pi, x, v, sizeof v);
    ss_sb_printf(sb, "%s%s = %s%s%s", sb->len && sb->b[sb->len - 1] != ' ' ? ", " : "", pi->name,
              v, pi->unit[0] ? " " : "", pi->unit);
  }
  if (sb->len == len0) ss_sb_printf(sb, "as in the paper");
}

void ssi_caption_spec_params(ss_sbuf *sb, const ss_sweep_spec *sp) {
  if (sp->drive_name[0]) {
    ss_sb_printf(sb, "; drive %s (its other parameters as set)", sp->drive_name);
    return;
  }
  ss_sb_printf(sb, "; other parameters: ");
  ssi_caption_params_x(sb, &sp->base, sp->p1, sp->p2);
}

void ssi_caption_params(ss_sbuf *sb, const ss_params *p) { ssi_caption_params_x(sb, p, NULL, NULL); }

/* The same as markup for a figure title: M<sub>0</sub> = 15300 Nm, ... */
void ssi_title_params(ss_sbuf *sb, const ss_params *p) {
  char a[48], b[48];
  ss_sb_printf(sb, "M<sub>0</sub> = %s Nm, K<sub>m</sub> = %s Nms/rad", ssi_plot_num(p->M0, 6, a, sizeof a),
            ssi_plot_num(p->Km, 6, b, sizeof b));
  ss_params def;
  ss_params_default(&def);
  int n = 0;
  for (size_t i = 0; i < ss_param_count(); i++) {
    const ss_param_info *pi = ss_param_at(i);
    if (strcmp(pi->group, "solver") == 0 || strcmp(pi->name, "M0") == 0 ||
        strcmp(pi->name, "Km") == 0)
      continue;
    double x = ss_param_get(p, pi), d = ss_param_get(&def, pi);
    if ((isnan(x) && isnan(d)) || x == d) continue;
    if (++n > 3) {
      ss_sb_printf(sb, ", \u2026");
      break;
    }
    char v[64];
    if (pi->flags & SS_PF_ENUM || isnan(x)) ss_param_format(pi, x, v, sizeof v);
    else ssi_plot_num(x, 6, v, sizeof v);
    ss_sb_printf(sb, ", ");
    if (pi->symbol && pi->symbol[0]) ss_sb_printf(sb, "%s", pi->symbol);
    else ss_sb_escape(sb, pi->name);
    ss_sb_printf(sb, "\u00a0=\u00a0%s", v); /* no break inside "v = 2.5 m/s" */
    if (pi->unit[0]) ss_sb_printf(sb, "\u00a0%s", pi->unit);
  }
}

void ssi_param_axis(ss_sbuf *sb, const ss_param_info *pi) {
  ss_sb_printf(sb, "%s", pi->symbol);
  if (pi->unit[0]) ss_sb_printf(sb, " (%s)", pi->unit);
}

/* The panel's axis labels xb and yb (freed) and its legend's place. */
static void axes_labels(ss_panel *pa, ss_sbuf *xb, ss_sbuf *yb, int legend) {
  ss_panel_set_xlabel(pa, ss_sb_str(xb));
  ss_panel_set_ylabel(pa, ss_sb_str(yb));
  ss_panel_set_legend(pa, legend);
  ss_sb_free(xb), ss_sb_free(yb);
}

void ssi_onset_frame(ss_panel *pa, const ss_param_info *p1, const ss_param_info *p2,
                     double tangent_M0) {
  if (isfinite(tangent_M0) && strcmp(p1->name, "M0") == 0) {
    ss_style ts = {.color = SS_COLOR_GREY, .width = 1.2, .dash = SS_DASH_DASHDOT};
    char ann[64], nb[32];
    snprintf(ann, sizeof ann, "2 m<sub>R</sub>/u = %s Nm", ssi_plot_num(tangent_M0, 6, nb, sizeof nb));
    ss_panel_add_hline(pa, tangent_M0, &ts, ann, "tangent construction's M<sub>0</sub>");
  }
  ss_sbuf xb = SS_SBUF_INIT, yb = SS_SBUF_INIT;
  ssi_param_axis(&xb, p2);
  ssi_param_axis(&yb, p1);
  axes_labels(pa, &xb, &yb, SS_LEGEND_AUTO);
}

/* Widens an automatic axis range to multiples of the finest tick step the
 * plotting layer may choose for it (at most 12 ticks), so that the axis ends
 * on a labelled tick.  A range the user gives is kept as given. */
void ssi_nice_range(double *lo, double *hi) {
  ss_ticks t;
  ss_ticks_compute(*lo, *hi, 12, &t);
  if (!(t.step > 0)) return;
  double a = floor(*lo / t.step + 1e-9) * t.step, b = ceil(*hi / t.step - 1e-9) * t.step;
  if (a < b) *lo = a, *hi = b;
}


/* ---- Title, figure, the end of a composer --------------------------------------- */

/* Sets the title: the user's (empty = none; as text when it is not valid
 * markup) or the default markup. */
void ssi_set_title(ss_figure *fig, const char *title, const char *def) {
  if (title) {
    if (!title[0]) return;
    if (ssi_markup_ok(title)) {
      ss_figure_set_title(fig, title);
      return;
    }
    ss_sbuf sb = SS_SBUF_INIT;
    ss_sb_escape(&sb, title);
    ss_figure_set_title(fig, ss_sb_str(&sb));
    ss_sb_free(&sb);
  } else if (def) {
    ss_figure_set_title(fig, def);
  }
}

ss_figure *ssi_new_figure(int npanels, const volatile sig_atomic_t *stop, ss_error *err) {
  ss_figure *fig = ss_figure_new(npanels, err);
  if (fig && stop) ss_figure_set_stop(fig, stop); /* Ctrl-C stops a long render */
  return fig;
}

ss_figure *ssi_new_figure_cols(int npanels, const volatile sig_atomic_t *stop, int ncols,
                               size_t n, double **cols, ss_error *err) {
  *cols = malloc(sizeof(double) * n * (size_t)ncols);
  if (!*cols) return ssi_no_memory(err);
  ss_figure *fig = ssi_new_figure(npanels, stop, err);
  if (!fig) free(*cols), *cols = NULL;
  return fig;
}

ss_figure *ssi_no_memory(ss_error *err) {
  ss_error_set(err, SS_ENOMEM, "out of memory");
  return NULL;
}

ss_figure *ssi_compose_done(ss_figure *fig, ss_sbuf *tb, ss_sbuf *cb, char **caption,
                            ss_error *err) {
  ss_sb_free(tb);
  if (!caption) {
    ss_sb_free(cb);
    return fig;
  }
  *caption = ss_sb_take(cb);
  if (!*caption) {
    ss_figure_free(fig);
    return ssi_no_memory(err);
  }
  return fig;
}

void ssi_phase_axes(ss_panel *pa, const ss_series_info *sx, const ss_series_info *sy) {
  ss_sbuf xb = SS_SBUF_INIT, yb = SS_SBUF_INIT;
  ssi_axis_label(&xb, sx);
  ssi_axis_label(&yb, sy);
  axes_labels(pa, &xb, &yb, SS_LEGEND_OUTSIDE);
}

void ssi_legend_heading(ss_panel *pa, const char *markup) {
  ss_style st = {.color = SS_COLOR_BLACK, .no_line = 1, .marker = SS_MARKER_NONE};
  ss_panel_add_series(pa, NULL, NULL, 0, &st, markup);
}

const char *ssi_panel_place(int i, int n) {
  static const char *const mid[] = {"second", "third"};
  return i == 0 ? "top" : i + 1 == n ? "bottom" : mid[(i - 1) % 2];
}
