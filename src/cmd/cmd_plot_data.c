/* plot data FILE.csv X Y... [| Y...] [over time|phase|characteristic|friction]:
 * columns of an external CSV (measurements, another tool's output; read by
 * the io layer's ss_csv_parse: a header of NAME [UNIT], rows of numbers,
 * every error FILE:LINE:) drawn alone, or over the model's figure of that
 * kind, as black open circles (cmd_plot.h). */
#include <stdlib.h>
#include <string.h>

#include "cmd_args.h"
#include "cmd_plot.h"
#include "stickslip/io.h"

/* text as pango markup: & < > escaped (malloc'd; NULL when out of memory) */
static char *markup(const char *t) {
  ss_sbuf sb = SS_SBUF_INIT;
  for (; *t; t++) {
    if (*t == '&') ss_sb_printf(&sb, "&amp;");
    else if (*t == '<') ss_sb_printf(&sb, "&lt;");
    else if (*t == '>') ss_sb_printf(&sb, "&gt;");
    else ss_sb_printf(&sb, "%c", *t);
  }
  char *c = strdup(ss_sb_str(&sb));
  ss_sb_free(&sb);
  return c;
}

const char *const plot_data_over[] = {"time", "phase", "characteristic", "friction", NULL};

/* The words before `to`: the file, X, the Y columns in panels, `over KIND`. */
int plot_data_args(cmd_session *s, int argc, char **argv, plot_opts *o) {
  plot_data *d = &o->data;
  if (argc < 3 || strcmp(argv[2], "to") == 0)
    return -cmd_fail(s, -1, "missing FILE.csv X Y: a CSV and two of its columns, e.g. plot data "
                            "meas.csv t w1 to meas.png");
  d->file = argv[2];
  d->file_arg = 2;
  int i = 3, last_sep = 1;
  d->np = 1;
  d->over = -1;
  for (; i < argc && strcmp(argv[i], "to") != 0; i++) {
    const char *w = argv[i];
    if (strcmp(w, "over") == 0) {
      if (opt_choice(s, argc, argv, i, "a figure kind", plot_data_over, ", ", " or ", &d->over))
        return -1;
      i += 2;
      break;
    }
    if (!d->x) {
      d->x = w, d->x_arg = i;
      continue;
    }
    if (strcmp(w, SEP) == 0) {
      if (last_sep) return -cmd_fail(s, i, "`%s` must stand between columns: an empty panel", SEP);
      if (d->np == PLOT_MAX_PANELS) return -cmd_fail(s, i, "at most %d panels", PLOT_MAX_PANELS);
      d->np++;
      last_sep = 1;
      continue;
    }
    if (d->ny == PLOT_MAX_SERIES) return -cmd_fail(s, i, "at most %d columns", PLOT_MAX_SERIES);
    d->y[d->ny] = w, d->y_arg[d->ny] = i, d->panel_of[d->ny++] = d->np - 1;
    last_sep = 0;
  }
  if (!d->x || d->ny == 0)
    return -cmd_fail(s, i < argc ? i : -1, "missing the columns X Y: e.g. plot data meas.csv t "
                                           "w1 to meas.png");
  if (last_sep) return -cmd_fail(s, i - 1, "`%s` must stand between columns: an empty panel", SEP);
  if (i < argc && strcmp(argv[i], "to") != 0)
    return -cmd_fail(s, i, "unexpected '%s' after over %s: then `to FILE`", argv[i],
                     plot_data_over[d->over]);
  /* over the model's time histories or phase portrait: columns named as series */
  if (d->over == 0 || d->over == 1) {
    if (d->over == 1) {
      if (d->ny != 1 || d->np != 1)
        return -cmd_fail(s, d->y_arg[d->ny - 1], "over phase takes two columns X Y");
      if (cmd_arg_series(s, argv, d->x_arg, &o->si[0]) || cmd_arg_series(s, argv, d->y_arg[0], &o->si[1]))
        return -1;
      o->ns = 2;
    } else {
      for (int k = 0; k < d->ny; k++) {
        if (cmd_arg_series(s, argv, d->y_arg[k], &o->si[k])) return -1;
        if (!o->si[k]->eval) return -cmd_fail(s, d->y_arg[k], "t is the time axis: name a series");
        o->panel_of[k] = d->panel_of[k];
      }
      o->ns = d->ny, o->np = d->np;
    }
  } else if (d->over >= 2 && d->np != 1) {
    return -cmd_fail(s, -1, "over %s draws one panel: no `%s`", plot_data_over[d->over], SEP);
  }
  return i;
}

/* The line of the CSV's header (the first line neither blank nor a comment). */
static int header_line(const char *text) {
  int line = 1;
  for (const char *p = text; *p; line++) {
    while (*p == ' ' || *p == '\t' || *p == '\r') p++;
    if (*p && *p != '\n' && *p != '#') return line;
    p = strchr(p, '\n');
    if (!p) break;
    p++;
  }
  return 1;
}

static int column(cmd_session *s, const ss_csv *t, const char *file, int hline, const char *name,
                  int argi) {
  int c = ss_csv_column(t, name);
  if (c >= 0) return c;
  ss_sbuf sb = SS_SBUF_INIT;
  for (int i = 0; i < t->ncols; i++) ss_sb_printf(&sb, "%s%s", i ? ", " : "", t->name[i]);
  cmd_fail(s, argi, "%s:%d: no column '%s': the header names %s", file, hline, name,
           ss_sb_str(&sb));
  ss_sb_free(&sb);
  return -1;
}

ss_figure *plot_data_draw(cmd_session *s, const plot_opts *o, plot_job *j) {
  const plot_data *d = &o->data;
  ss_error e = {0, ""};
  size_t len;
  char *text = ss_read_file(d->file, &len, &e);
  if (!text) return PLOT_FAIL(s, d->file_arg, "%s: %s", d->file, e.msg);
  ss_csv t;
  int rc = ss_csv_parse(&t, text, d->file, &e);
  int hline = header_line(text);
  free(text);
  if (rc != SS_OK) return PLOT_FAIL(s, d->file_arg, "%s", e.msg);
  int cx = column(s, &t, d->file, hline, d->x, d->x_arg), cy[PLOT_MAX_SERIES];
  for (int k = 0; cx >= 0 && k < d->ny; k++)
    if ((cy[k] = column(s, &t, d->file, hline, d->y[k], d->y_arg[k])) < 0) cx = -1;
  if (cx < 0 || t.nrows == 0) {
    if (cx >= 0) cmd_fail(s, d->file_arg, "%s: no rows of numbers under the header", d->file);
    ss_csv_free(&t);
    return NULL;
  }
  /* the model's figure, or an empty one of the panels asked for */
  ss_figure *fig = NULL;
  if (d->over == 0) fig = plot_time(s, o, j);
  else if (d->over == 1) fig = plot_phase(s, o, j);
  else if (d->over == 2) fig = plot_characteristic(s, o, j);
  else if (d->over == 3) fig = plot_friction(s, o, j);
  else if (!(fig = ss_figure_new(d->np, &j->e))) j->cap = NULL;
  if (!fig) {
    ss_csv_free(&t);
    return NULL;
  }
  double *x = malloc(sizeof(double) * t.nrows), *y = malloc(sizeof(double) * t.nrows);
  if (!x || !y) {
    free(x), free(y);
    ss_csv_free(&t);
    ss_figure_free(fig);
    j->e = (ss_error){SS_ENOMEM, "out of memory"};
    return NULL;
  }
  for (size_t r = 0; r < t.nrows; r++) x[r] = t.v[r * (size_t)t.ncols + (size_t)cx];
  ss_sbuf cb = SS_SBUF_INIT;
  ss_sb_printf(&cb, "%s%s%s: ", j->cap ? j->cap : "", j->cap ? "; over it, the data of " : "Data of ",
               d->file);
  for (int k = 0; k < d->ny; k++) {
    for (size_t r = 0; r < t.nrows; r++) y[r] = t.v[r * (size_t)t.ncols + (size_t)cy[k]];
    ss_panel *pa = ss_figure_panel(fig, d->over == 1 ? 0 : d->panel_of[k]);
    ss_style st = {.color = d->over >= 0 ? SS_COLOR_BLACK : SS_COLOR_AUTO, .width = 1.1};
    if (d->over >= 0) st.marker = SS_MARKER_CIRCLE, st.marker_open = 1, st.marker_size = 4,
                      st.no_line = 1;
    ss_sbuf lb = SS_SBUF_INIT;
    ss_sb_printf(&lb, "%s: %s", d->file, t.name[cy[k]]);
    char *lab = markup(ss_sb_str(&lb));
    ss_panel_add_series(pa, x, y, t.nrows, &st, lab);
    free(lab);
    ss_sb_free(&lb);
    ss_sb_printf(&cb, "%s%s%s%s%s", k ? ", " : "", t.name[cy[k]], t.unit[cy[k]][0] ? " (" : "",
                 t.unit[cy[k]], t.unit[cy[k]][0] ? ")" : "");
    if (d->over < 0) { /* alone: the axes named from the header */
      ss_sbuf ab = SS_SBUF_INIT;
      for (int m = 0; m < d->ny; m++)
        if (d->panel_of[m] == d->panel_of[k])
          ss_sb_printf(&ab, "%s%s", ab.len ? ", " : "", t.name[cy[m]]);
      if (t.unit[cy[k]][0]) ss_sb_printf(&ab, " (%s)", t.unit[cy[k]]);
      char *al = markup(ss_sb_str(&ab));
      ss_panel_set_ylabel(pa, al);
      ss_panel_set_legend(pa, SS_LEGEND_OUTSIDE);
      free(al);
      ss_sb_free(&ab);
    }
  }
  ss_sb_printf(&cb, " against %s%s%s%s, %zu rows", t.name[cx], t.unit[cx][0] ? " (" : "",
               t.unit[cx], t.unit[cx][0] ? ")" : "", t.nrows);
  if (d->over < 0) {
    ss_sbuf ab = SS_SBUF_INIT;
    ss_sb_printf(&ab, "%s%s%s%s", t.name[cx], t.unit[cx][0] ? " (" : "", t.unit[cx],
                 t.unit[cx][0] ? ")" : "");
    char *al = markup(ss_sb_str(&ab));
    ss_panel_set_xlabel(ss_figure_panel(fig, d->np - 1), al);
    free(al);
    ss_sb_free(&ab);
    char *tl = markup(d->file);
    if (!o->have_title) ss_figure_set_title(fig, tl);
    else if (o->title[0]) ss_figure_set_title(fig, o->title);
    free(tl);
  }
  free(x), free(y);
  ss_csv_free(&t);
  free(j->cap);
  j->cap = strdup(ss_sb_str(&cb));
  ss_sb_free(&cb);
  return fig;
}
