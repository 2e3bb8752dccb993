/* The session's settings (display, pager), the figure in the terminal and the
 * session's last figure (plot save), and which commands page.
 *
 * The commands only ask: the terminal (s->term, set by src/cli at the prompt
 * on a terminal, NULL everywhere else) says what it can show and writes the
 * escape sequences; the plot layer renders and encodes (stickslip/termimg.h).
 * Where there is no terminal, or it shows no images, a figure without
 * `to FILE` is kept and a one-line note says how to see it: no escape
 * sequence ever reaches a pipe, a file or a script's output. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_args.h"
#include "cmd_plot.h"
#include "cmd_results.h"
#include "stickslip/termimg.h"

/* ---- Settings -------------------------------------------------------------------- */

static const char *const display_choices[] = {"auto", "kitty", "iterm", "sixel", "none", NULL};
static const char *const pager_choices[] = {"off", "on", NULL};

static const cmd_setting settings[] = {
    {"display", display_choices,
     "how plot without `to FILE` shows a figure: auto (what the terminal answers and its "
     "environment say), kitty, iterm or sixel (that protocol), none (never: a note only)",
     0, 0, 0, NULL},
    {"pager", pager_choices,
     "long output at the prompt (help, show, history, events, equilibria, drive, branch, "
     "plot list) through $PAGER (default less -FRX): on or off",
     0, 0, 0, NULL},
    {"maxresults", NULL,
     "how many results may be kept under names (run T as NAME, limitcycle as NAME ..., until "
     "drop NAME): a new name beyond it is refused before anything is computed",
     1, CMD_RES_NAMED_LIMIT, CMD_RES_NAMED_DEFAULT, cmd_maxresults_check},
};
#define NSETTINGS (sizeof settings / sizeof settings[0])

static int *slot(cmd_settings *set, const cmd_setting *st) {
  return st == &settings[0] ? &set->display : st == &settings[1] ? &set->pager : &set->maxresults;
}

const cmd_setting *cmd_setting_at(size_t i) { return i < NSETTINGS ? &settings[i] : NULL; }

const cmd_setting *cmd_setting_find(const char *name) {
  for (size_t i = 0; name && i < NSETTINGS; i++)
    if (strcmp(settings[i].name, name) == 0) return &settings[i];
  return NULL;
}

void cmd_settings_default(cmd_settings *set) {
  *set = (cmd_settings){.display = CMD_DISPLAY_AUTO, .pager = 1,
                        .maxresults = CMD_RES_NAMED_DEFAULT};
}

const char *cmd_setting_value(const cmd_setting *st, const cmd_settings *set, char *buf, size_t n) {
  int v = *slot((cmd_settings *)set, st);
  if (st->choices) return st->choices[v];
  snprintf(buf, n, "%d", v);
  return buf;
}

/* What a setting accepts: "auto | kitty | ...", "1 .. 1000". */
static void accepted(const cmd_setting *st, char *acc, size_t n) {
  acc[0] = 0;
  if (!st->choices) {
    snprintf(acc, n, "%d .. %d", st->lo, st->hi);
    return;
  }
  for (int k = 0; st->choices[k]; k++) {
    if (k) strncat(acc, " | ", n - strlen(acc) - 1);
    strncat(acc, st->choices[k], n - strlen(acc) - 1);
  }
}

int cmd_setting_parse(cmd_session *s, char **argv, int i, cmd_settings *set) {
  const cmd_setting *st = cmd_setting_find(argv[i]);
  const char *w = argv[i + 1];
  if (!st->choices) { /* a whole number in its range, which the session may narrow */
    long n;
    if (cmd_arg_whole(s, argv, i + 1, st->name, st->lo, st->hi, &n)) return CMD_ERR;
    if (st->check && st->check(s, i + 1, n)) return CMD_ERR;
    *slot(set, st) = (int)n;
    return CMD_OK;
  }
  int hit = -1, nhit = 0;
  size_t l = strlen(w);
  for (int k = 0; st->choices[k]; k++) {
    if (strcmp(st->choices[k], w) == 0) {
      hit = k, nhit = 1;
      break;
    }
    if (l && strncmp(st->choices[k], w, l) == 0) hit = k, nhit++;
  }
  if (nhit != 1) {
    char list[128] = "";
    for (int k = 0; st->choices[k]; k++) {
      if (k) strncat(list, st->choices[k + 1] ? ", " : " or ", sizeof list - strlen(list) - 1);
      strncat(list, st->choices[k], sizeof list - strlen(list) - 1);
    }
    return cmd_fail(s, i + 1, "%s '%s': %s; accepted %s", st->name, w,
                    nhit ? "ambiguous" : "unknown", list);
  }
  *slot(set, st) = hit;
  return CMD_OK;
}

void cmd_settings_show(cmd_session *s) {
  const char *head[] = {"name", "value", "default", "accepted"};
  cmd_table t;
  cmd_table_init(&t, 4, head, NULL, "llll");
  cmd_settings def;
  cmd_settings_default(&def);
  for (size_t i = 0; i < NSETTINGS; i++) {
    char acc[128], v[24], d[24];
    accepted(&settings[i], acc, sizeof acc);
    const char *row[] = {settings[i].name, cmd_setting_value(&settings[i], &s->set, v, sizeof v),
                         cmd_setting_value(&settings[i], &def, d, sizeof d), acc};
    cmd_table_row(&t, row);
  }
  cmd_table_show(s, &t, 2);
  cmd_table_free(&t);
  for (size_t i = 0; i < NSETTINGS; i++)
    fprintf(s->out, "  %s: %s\n", settings[i].name, settings[i].help);
}

/* ---- Which commands page ------------------------------------------------------------ */

/* Those whose output can run to pages: references and listings (help, show,
 * history, drive, plot list) and tables (events, equilibria, branch).  Not
 * the computations that print as they go (run, sweep, cycle) nor anything
 * that writes data to standard output. */
int cmd_pages(const cmd_def *c, int argc, char **argv) {
  static const char *const paged[] = {"help", "show", "history", "events", "equilibria",
                                      "drive", "branch", NULL};
  for (int i = 0; paged[i]; i++)
    if (strcmp(c->name, paged[i]) == 0) {
      for (int j = 1; j < argc; j++)
        if (strcmp(argv[j], "to") == 0) return 0; /* a file (or `to -`) instead */
      return 1;
    }
  return strcmp(c->name, "plot") == 0 && argc == 2 && strcmp(argv[1], "list") == 0;
}

/* ---- The last figure ---------------------------------------------------------------- */

struct cmd_shown {
  ss_figure *fig;
  int w, h;    /* as drawn: pixels ... */
  double dpi;  /* ... and resolution */
  char kind[32];
  char *caption;
  int argc;    /* the words that draw it again, without `to FILE`, display: */
  char **argv;
  int own;     /* its own words (the kind, the series), then its options */
};

void cmd_shown_free(struct cmd_shown *sh) {
  if (!sh) return;
  ss_figure_free(sh->fig);
  free(sh->caption);
  for (int i = 0; i < sh->argc; i++) free(sh->argv[i]);
  free(sh->argv);
  free(sh);
}

/* Keeps fig (owned from here) as the session's last figure. */
static void keep(cmd_session *s, ss_figure *fig, const plot_opts *o, int w, int h, double dpi,
                 const char *kind, const char *caption, int argc, char **argv) {
  struct cmd_shown *sh = calloc(1, sizeof *sh);
  char **v = calloc((size_t)argc + 1, sizeof *v);
  if (!sh || !v) {
    free(sh), free(v), ss_figure_free(fig);
    return;
  }
  sh->fig = fig, sh->w = w, sh->h = h, sh->dpi = dpi, sh->argv = v, sh->own = o->to;
  snprintf(sh->kind, sizeof sh->kind, "%s", kind);
  sh->caption = caption ? strdup(caption) : NULL;
  /* the figure's own words, then its options after the file (or after its
   * own words) but display */
  int skip_from = o->to, skip_to = o->to_term ? o->to : o->path_arg + 1;
  for (int i = 0; i < argc; i++) {
    if (i >= skip_from && i < skip_to) continue;
    if (i >= skip_to && strcmp(argv[i], "display") == 0 && strcmp(argv[i - 1], "title") != 0)
      continue;
    if (!(v[sh->argc] = strdup(argv[i]))) break;
    sh->argc++;
  }
  cmd_shown_free(s->shown);
  s->shown = sh;
}

/* ---- The figure in the terminal ----------------------------------------------------- */

/* The figure's size for the terminal: its text area's width (less a cell),
 * 3:2 but no higher than its rows less three (the prompt and a note stay in
 * sight), within what it takes; the resolution that draws it as the files'
 * default 1200 x 800 at 150 dpi shrunk (or grown) to it. */
static void term_size(const cmd_term_caps *c, int *w, int *h, double *dpi, int *cols,
                      int *rows) {
  int known = c->width_px > 0 && c->height_px > 0 && c->cols > 0 && c->rows > 0;
  int cw = known ? c->width_px / c->cols : 8, ch = known ? c->height_px / c->rows : 16;
  int tw = known ? c->width_px : (c->cols > 0 ? c->cols : 80) * cw;
  int trows = c->rows > 0 ? c->rows : 24;
  int W = tw - cw, H = (int)lround(W * 2.0 / 3.0);
  if (W > 2400) W = 2400, H = 1600;
  int hmax = (trows - 3) * ch;
  if (hmax >= 120 && H > hmax) H = hmax;
  if (c->max_w > 0 && W > c->max_w) W = c->max_w;
  if (c->max_h > 0 && H > c->max_h) H = c->max_h;
  if (W < 160) W = 160;
  if (H < 120) H = 120;
  double k = fmin((double)W / PLOT_W, (double)H / PLOT_H);
  *dpi = fmax(40, fmin(300, round(PLOT_DPI * k * 10) / 10));
  *w = W, *h = H;
  /* kitty scales to cells: its own pixels when the cells' size is known */
  *cols = known ? 0 : (W + cw - 1) / cw;
  *rows = known ? 0 : (H + ch - 1) / ch;
}

/* Shows fig; *shown 1 when it was, else the note was printed (unless quiet).
 * The size it was shown at in *w, *h, *dpi. */
static int show(cmd_session *s, ss_figure *fig, const plot_opts *o, int *shown, int *w, int *h,
                double *dpi) {
  cmd_term_caps c;
  memset(&c, 0, sizeof c);
  c.proto = SS_TERMIMG_NONE;
  *shown = 0;
  if (!s->term)
    snprintf(c.why, sizeof c.why, "the output is not a terminal");
  else if (s->set.display == CMD_DISPLAY_NONE)
    snprintf(c.why, sizeof c.why, "set display none");
  else
    s->term->images(s->term->ctx, s->set.display, &c);
  if (c.proto == SS_TERMIMG_NONE) {
    if (!s->quiet && o->to_term)
      fprintf(s->out, "(figure not shown: %s; plot save FILE writes it)\n", c.why);
    else if (!s->quiet && s->term) /* to FILE display: the file is written */
      fprintf(s->out, "(written, not shown: %s)\n", c.why);
    return CMD_OK;
  }
  int cols, rows;
  term_size(&c, w, h, dpi, &cols, &rows);
  if (o->to_term && o->have_size) {
    if (!o->have_dpi) *dpi = fmax(10, round(PLOT_DPI * fmin((double)o->w / PLOT_W,
                                                             (double)o->h / PLOT_H) * 10) / 10);
    *w = o->w, *h = o->h, cols = rows = 0;
  }
  if (o->to_term && o->have_dpi) *dpi = o->dpi;
  ss_sbuf b = SS_SBUF_INIT;
  ss_error e = {SS_OK, ""};
  int rc = ss_figure_termimg(fig, c.proto, *w, *h, *dpi, cols, rows, c.colors, &b, &e);
  if (rc == SS_EINTR) {
    ss_sb_free(&b);
    cmd_fail(s, -1, "interrupted: the figure was not shown");
    return CMD_INTR;
  }
  if (rc != SS_OK) {
    ss_sb_free(&b);
    return cmd_fail(s, -1, "%s", e.msg);
  }
  ss_sb_printf(&b, "\n");
  fflush(s->out);
  if (s->term->write(s->term->ctx, ss_sb_str(&b), b.len) != 0) {
    ss_sb_free(&b);
    return cmd_fail(s, -1, "cannot write the figure to the terminal");
  }
  ss_sb_free(&b);
  *shown = 1;
  return CMD_OK;
}

int plot_show_keep(cmd_session *s, ss_figure *fig, const plot_opts *o, const char *kind,
                   const char *caption, int argc, char **argv) {
  int w = o->w, h = o->h, shown = 0;
  double dpi = o->dpi;
  if (o->to_term || o->display) {
    int sw = w, sh = h;
    double sdpi = dpi;
    int rc = show(s, fig, o, &shown, &sw, &sh, &sdpi);
    if (rc != CMD_OK) {
      ss_figure_free(fig);
      return rc;
    }
    if (o->to_term && shown) w = sw, h = sh, dpi = sdpi;
  }
  keep(s, fig, o, w, h, dpi, kind, caption, argc, argv);
  return CMD_OK;
}

/* ---- plot save ---------------------------------------------------------------------- */

int plot_save(cmd_session *s, const plot_opts *o, int argc, char **argv) {
  (void)argc;
  const struct cmd_shown *sh = s->shown;
  if (!sh)
    return cmd_fail(s, -1, "no figure yet: draw one first (e.g. plot time w1), then plot save "
                           "FILE writes it");
  plot_opts f = *o;
  if (!o->have_size) f.w = sh->w, f.h = sh->h;
  if (!o->have_dpi) f.dpi = sh->dpi;
  if (!o->to_stdout && !strcasecmp(strrchr(f.path, '.'), ".png") &&
      (long)f.w * f.h > SS_PNG_MAX_PIXELS)
    return cmd_fail(s, -1, "a %d x %d px PNG is over the limit of %ld million pixels", f.w, f.h,
                    SS_PNG_MAX_PIXELS / 1000000);
  /* save replays it as the plot that drew it, `to FILE` at its size */
  char size[48], dpi[32];
  snprintf(size, sizeof size, "%dx%d", f.w, f.h);
  cmd_fmt(f.dpi, dpi, sizeof dpi);
  int n = sh->argc;
  char **v = calloc((size_t)n + 7, sizeof *v);
  if (!v) return cmd_fail(s, -1, "out of memory");
  int k = 0, own = sh->own < n ? sh->own : n;
  for (int i = 0; i < own; i++) v[k++] = sh->argv[i];
  v[k++] = "to", v[k++] = argv[2];
  for (int i = own; i < n; i++) v[k++] = sh->argv[i];
  v[k++] = "size", v[k++] = size, v[k++] = "dpi", v[k++] = dpi;
  f.path_arg = 2;
  int rc = plot_write_file(s, sh->fig, &f, sh->kind, sh->caption, k, v);
  free(v);
  return rc;
}
