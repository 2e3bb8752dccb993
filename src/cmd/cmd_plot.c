/* The figure commands: plot time | phase | characteristic | friction | sweep |
 * map | branch | multipliers | onset | basin | list.  Thin: collect the data from the last
 * run, the library and the session's results (cmd_results.h), hand them to the
 * plotting layer (plot.h), record the figure with a caption for the report.
 *
 * This file holds the one table of figure kinds (PLOT_KINDS below: name,
 * function, usage, completion, help) that drives dispatch, the messages
 * listing the kinds, `help plot` and completion, and the prologue every
 * figure shares (`to FILE` and the options after it).  The figures are in
 * cmd_plot_run.c (time, phase), cmd_plot_law.c (characteristic, friction),
 * cmd_plot_sweep.c (sweep), cmd_plot_map.c (map, basin), cmd_plot_branch.c (branch,
 * onset); their helpers in cmd_plot_util.c.  A new figure kind is one row of
 * PLOT_KINDS and its function.
 *
 * Conventions kept in every figure:
 *  - a quantity has one colour everywhere (wheel 1 blue, wheel 2 vermillion,
 *    the motor side green, the axle twist/torque purple), and the stick
 *    phases of a wheel are shaded in that wheel's colour;
 *  - axis labels are the series registry's label and unit;
 *  - the file is written atomically by the library (complete or absent), and
 *    nothing in the session changes when a command fails. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cmd_plot.h"

static int plot_list(cmd_session *s, int argc, char **argv);

/* ---- What each figure accepts after FILE (parsing, usage and completion) -------- */

#define O_SIZE                                                                           \
  {"size", "text", NULL, "WxH", "the size in pixels (default 1200x800; 16 to 20000 each)", \
   NULL, 0, 0, 0}
#define O_DPI                                                                             \
  {"dpi", "num", NULL, "D",                                                               \
   "the resolution (default 150; SVG and PDF pages are W/D by H/D inches)", NULL,        \
   CMD_IN(10, 2400)}
#define O_TITLE                                                                        \
  {"title", "text", NULL, "TEXT", "the title (pango markup; '' for none)", NULL, 0, 0, 0}
#define O_DISPLAY                                                                       \
  {"display", "", NULL, NULL,                                                           \
   "with to FILE: show the figure in the terminal too (set display)", NULL, 0, 0, 0}
static const cmd_opt time_opts[] = {
    O_SIZE, O_DPI,
    {"from", "num", NULL, "T0", "the window's start (s; default the run's start)", "s", 0, 0, 0},
    {"until", "num", NULL, "T1", "the window's end (s; default the run's end)", "s", 0, 0, 0},
    O_TITLE, O_DISPLAY, PLOT_AXES_OPTS, CMD_OPT_END};
static const cmd_opt curve_opts[] = {
    O_SIZE, O_DPI,
    {"range", "num num", NULL, "LO HI",
     "the abscissa's range, LO < HI (rad/s for characteristic, m/s for friction)", NULL, 0, 0, 0},
    O_TITLE, O_DISPLAY, PLOT_AXES_OPTS, CMD_OPT_END};
static const cmd_opt sweep_fig_opts[] = {
    {"series", "series", NULL, "NAME",
     "the series drawn (default the first series the sweep kept, else w1)", NULL, 0, 0, 0},
    O_SIZE, O_DPI, O_TITLE, O_DISPLAY, PLOT_AXES_OPTS, CMD_OPT_END};
static const cmd_opt map_opts[] = {
    {"sigma", "", NULL, NULL, "the growth rate sigma as a heatmap, with sigma = 0 marked", NULL,
     0, 0, 0},
    O_SIZE, O_DPI, O_TITLE, O_DISPLAY, PLOT_AXES_OPTS, CMD_OPT_END};
static const cmd_opt data_opts[] = {
    O_SIZE, O_DPI,
    {"from", "num", NULL, "T0", "over time or phase: the run's window start (s)", "s", 0, 0, 0},
    {"until", "num", NULL, "T1", "over time or phase: the run's window end (s)", "s", 0, 0, 0},
    {"range", "num num", NULL, "LO HI",
     "over characteristic or friction: the abscissa's range, LO < HI", NULL, 0, 0, 0},
    O_TITLE, O_DISPLAY, PLOT_AXES_OPTS, CMD_OPT_END};
static const cmd_opt branch_opts[] = {O_SIZE, O_DPI, O_TITLE, O_DISPLAY, PLOT_AXES_OPTS, CMD_OPT_END};
static const cmd_opt save_opts[] = {
    {"size", "text", NULL, "WxH", "the size in pixels (default the figure's as drawn)", NULL, 0,
     0, 0},
    {"dpi", "num", NULL, "D", "the resolution (default the figure's as drawn)", NULL,
     CMD_IN(10, 2400)},
    CMD_OPT_END};

/* ---- The table of figure kinds ---------------------------------------------------
 * K(name, words before `to` (a function, or NULL and the message when a word
 * stands there), draw, usage, completion's positional words, options, help
 * lines).  LAST is the last row (K, but for the command's usage line). */
#define PLOT_KINDS(K, LAST)                                                                   \
  K("time", plot_time_args, NULL, plot_time,                                                  \
    "plot time SERIES... [| SERIES...] [of NAME...] [to FILE] [size WxH] [dpi D] "   \
    "[from T0] [until T1] [title TEXT]",                                                                 \
    "series... =to file", time_opts,                                                          \
    "  plot time SERIES... [| SERIES...] to FILE   time histories of the last run;\n"          \
    "      `|` starts a new panel below, on the same time axis.  The stick phases of\n"       \
    "      each wheel are shaded (wheel 1 blue, wheel 2 vermillion); a quantity has\n"        \
    "      the same colour in every figure.  Paper Figs 6, 7, 8, 11.  With\n"               \
    "      `of NAME...` the named runs (run T as NAME) or cycles instead, each in its\n"    \
    "      colour.\n")                                                                       \
  K("phase", plot_phase_args, NULL, plot_phase,                                               \
    "plot phase X Y [of NAME...] [to FILE] [size WxH] [dpi D] [from T0] [until T1] "           \
    "[title TEXT]",                                                                            \
    "series series =to file", time_opts,                                                      \
    "  plot phase X Y to FILE    phase portrait of two series of the last run, the\n"         \
    "      start marked; the limit cycle (limitcycle) emphasised, or, when none was\n"        \
    "      analysed for this run, the last fifth of it (the legend says which).\n"            \
    "      Figs 9, 10.  With `of NAME...` the named runs or cycles, each in its\n"          \
    "      colour.\n")                                                                       \
  K("characteristic", NULL,                                                                   \
    "plot characteristic takes no series: `plot characteristic to FILE`",                     \
    plot_characteristic,                                                                      \
    "plot characteristic [to FILE] [size WxH] [dpi D] [range W0 W1] [title TEXT]",              \
    "=to file", curve_opts,                                                                   \
    "  plot characteristic to FILE   friction torque against the wheel rate (rad/s)\n"        \
    "      with M, I, R, the tangent at I, the line RM, v/r, the motor line of the\n"         \
    "      current M0, Km and the equilibria (filled stable, open unstable).\n"              \
    "      Figs 2bis, 5.  On a description a panel per distinct contact, the\n"            \
    "      limiting and present motor lines as the part's motor sees them.\n")                                                                  \
  K("friction", NULL, "plot friction takes no series: `plot friction to FILE`", plot_friction, \
    "plot friction [to FILE] [size WxH] [dpi D] [range S0 S1] [title TEXT]", "=to file",        \
    curve_opts,                                                                               \
    "  plot friction to FILE     the law tau(s), s in m/s, with its odd extension and\n"      \
    "      the jump at s = 0 (default -0.5 to 2 m/s; `range -0.01 0.1` to see the\n"         \
    "      rise).  Fig 4.  On a description a curve per distinct contact law.\n")                                                                 \
  K("sweep", plot_sweep_args, NULL, plot_sweep,                                               \
    "plot sweep [of NAME...] [to FILE] [series NAME] [size WxH] [dpi D] [title TEXT]",          \
    "=to file", sweep_fig_opts,                                                               \
    "  plot sweep to FILE [series NAME]   the last 1-D sweep: NAME (default an orbit\n"      \
    "      diagram's S, else the first series the sweep kept, else w1) at the tracked\n"     \
    "      equilibrium, solid where stable and dashed where not, with the attractor's\n"     \
    "      min/max when the sweep ran transients, or an orbit diagram's maxima as\n"         \
    "      points (sweep ... peaks S); below it sigma, the largest real part;\n"             \
    "      boundaries as lines.\n"                                                           \
    "      plot sweep of A B ... draws the named sweeps (sweep ... as NAME) of one\n"         \
    "      parameter side by side, each in its colour: sigma, and above it the\n"            \
    "      attractor's max and min when they ran transients; of NAME a following\n"          \
    "      sweep (sweep ... follow as NAME) alone.\n")                                       \
  K("map", plot_map_args, NULL, plot_map,                                                     \
    "plot map [of NAME...] [to FILE] [sigma] [size WxH] [dpi D] [title TEXT]", "=to file",      \
    map_opts,                                                                                 \
    "  plot map to FILE [sigma]  the last two-parameter sweep as a stability map, or\n"       \
    "      with `sigma` the growth rate as a heatmap with sigma = 0 marked; of NAME:\n"       \
    "      the map kept as NAME (sweep ... as NAME).  of A B (up to 4): the maps over\n"     \
    "      the same two parameters in panels one above the other on one axis of the\n"     \
    "      first, one set of colours (with sigma: one colour scale), each panel's\n"       \
    "      legend headed by its name and the parameters in which the maps differ.\n")      \
  K("branch", plot_branch_args, NULL, plot_branch,                                            \
    "plot branch [of NAME...] [to FILE] [size WxH] [dpi D] [title TEXT]", "=to file",           \
    branch_opts,                                                                              \
    "  plot branch to FILE       the bifurcation diagram: the last branch of cycles\n"        \
    "      (branch cycle; max and min of w1 on each cycle) with the last steady\n"           \
    "      branch in the same parameter (branch steady; the wheel rate), solid\n"            \
    "      stable, dashed unstable, switching at the located points; H, LP, NS, LPC,\n"      \
    "      PD, BP and the event changes marked; below, the largest free Floquet\n"          \
    "      multiplier.  plot branch of A B ... draws named branches of cycles (branch\n"     \
    "      cycle ... as NAME) in one parameter side by side, each in its colour; of a\n"     \
    "      steady branch (branch steady ... as NAME), alone or with one branch of\n"         \
    "      cycles: the diagram of those two.\n")                                              \
  K("multipliers", plot_multipliers_args, NULL, plot_multipliers,                             \
    "plot multipliers [of NAME...] [to FILE] [size WxH] [dpi D] [title TEXT]", "=to file",      \
    branch_opts,                                                                              \
    "  plot multipliers to FILE  the Floquet multipliers in the complex plane with\n"       \
    "      the unit circle: of the last limit cycle (limitcycle; the free ones\n"           \
    "      filled, the locked zeros and the trivial 1 marked), or of every cycle of\n"       \
    "      the last branch (branch cycle) when that came later (filled: a stable\n"          \
    "      cycle's).  of NAME: the cycle or branch kept as NAME; of A B ...: the\n"         \
    "      named cycles and branches on one plane, each in its colour and marker (a\n"      \
    "      branch's open where its cycle is unstable).  On a description: of the\n"         \
    "      last limitcycle on it.\n")                                                       \
  K("onset", plot_onset_args, NULL, plot_onset,                                               \
    "plot onset [of NAME...] [to FILE] [size WxH] [dpi D] [title TEXT]", "=to file",            \
    branch_opts,                                                                              \
    "  plot onset to FILE        the last onset curves (branch onset): the Hopf\n"           \
    "      curve, the lowest stable cycle, the fold of cycles, the hysteresis band\n"        \
    "      shaded and the tangent construction's M0; of NAME: the one kept as NAME.\n"        \
    "      of A B ...: the named onsets in the same two parameters, each in its\n"          \
    "      colour, a black key telling the curves apart (Hopf solid, stable\n"             \
    "      stick-slip dashed, fold dotted, the band shaded).\n")                             \
  K("basin", plot_basin_args, NULL, plot_basin,                                               \
    "plot basin [of NAME...] [to FILE] [size WxH] [dpi D] [title TEXT]", "=to file",            \
    branch_opts,                                                                              \
    "  plot basin to FILE        the last basin: which attractor each start state\n"          \
    "      reaches, one colour per category, named in the legend (of NAME: the basin\n"        \
    "      kept as NAME; of A B, up to 4: the basins over the same two coordinates\n"        \
    "      in panels one above the other, the categories coloured alike).\n"                 \
    "      plot sweep after sweep ... follow draws the attractor up (blue) and down\n"       \
    "      (vermillion).\n")                                                                  \
  K("fit", NULL, "usage: plot fit to FILE [size WxH] [dpi D] [title TEXT]", plot_fit,        \
    "plot fit [to FILE] [size WxH] [dpi D] [title TEXT]", "=to file", branch_opts,              \
    "  plot fit to FILE          the last fit: a law's points, the fitted law and the\n"      \
    "      starting one over log10 s, the residuals below; a time history's series\n"      \
    "      measured, fitted and at the start, each series' residual below; a cycle's\n"    \
    "      record (its first three periods) with the fitted cycle and the start's\n"       \
    "      laid over it, each feature's residual over its standard error below.\n")        \
  K("data", plot_data_args, NULL, plot_data_draw,                                             \
    "plot data FILE.csv X Y... [| Y...] [over time|phase|characteristic|friction] [to FILE] "    \
    "[size WxH] [dpi D] [title TEXT]",                                                        \
    "file text... =to file", data_opts,                                                       \
    "  plot data FILE.csv X Y... [| Y...] [over KIND] to FILE\n"                          \
    "      columns of a CSV (a header of NAME [UNIT], then rows of numbers;\n"              \
    "      # comments) against its column X, `|` a new panel; alone, or with\n"             \
    "      `over time|phase|characteristic|friction` as black circles over the\n"          \
    "      model's figure of that kind (time, phase: the columns named as series;\n"       \
    "      the options of that figure apply: from, until, range).\n")                       \
  K("save", NULL, NULL, NULL, "plot save FILE [size WxH] [dpi D]", "file", save_opts,        \
    "  plot save FILE            the last figure (shown in the terminal or written)\n"       \
    "      written to FILE (.png, .svg, .pdf) as it was drawn: its size and dpi\n"          \
    "      unless given; the same picture, rendered again in FILE's format.\n")             \
  LAST("list", NULL, NULL, NULL, "plot list", "", NULL,                                  \
       "  plot list                 the figures written so far, with their captions.\n")

#define ROW(name, args, noargs, draw, usage, pos, opts, help) \
  {name, usage, opts, noargs, args, draw},
static const plot_kind kinds[] = {PLOT_KINDS(ROW, ROW)};
#define NKINDS (sizeof kinds / sizeof kinds[0])

/* For the command's definition: completion and help, from the same rows. */
#define NAME(name, args, noargs, draw, usage, pos, opts, help) name,
static const char *const subs[] = {PLOT_KINDS(NAME, NAME) NULL};
#define SYNTAX(name, args, noargs, draw, usage, pos, opts, help) {name, pos, NULL, opts},
static const cmd_syntax plot_syntax[] = {PLOT_KINDS(SYNTAX, SYNTAX){NULL, NULL, NULL, NULL}};
#define BAR(name, args, noargs, draw, usage, pos, opts, help) name "|"
#define BAR_LAST(name, args, noargs, draw, usage, pos, opts, help) name
#define HELP(name, args, noargs, draw, usage, pos, opts, help) help

/* ---- The prologue: `to FILE [options]` ------------------------------------------ */

static const char *const opt_names[] = {"size", "dpi", "from", "until", "title",
                                        "series", "range", "sigma", "display", NULL};

/* The OPT_* bits of a kind's options. */
static unsigned opt_mask(const cmd_opt *opts) {
  unsigned m = 0;
  for (; opts && opts->name; opts++)
    for (int j = 0; opt_names[j]; j++)
      if (strcmp(opt_names[j], opts->name) == 0) m |= 1u << j;
  return m;
}

static void opt_list(ss_sbuf *sb, unsigned allowed) {
  int first = 1;
  for (int i = 0; opt_names[i]; i++)
    if (allowed & (1u << i)) {
      ss_sb_printf(sb, "%s%s", first ? "" : ", ", opt_names[i]);
      first = 0;
    }
}

static int is_figure_ext(const char *path) {
  const char *slash = strrchr(path, '/');
  const char *base = slash ? slash + 1 : path;
  const char *dot = strrchr(base, '.');
  return dot && dot != base &&
         (!strcasecmp(dot, ".png") || !strcasecmp(dot, ".svg") || !strcasecmp(dot, ".pdf"));
}

static int parse_size(cmd_session *s, char **argv, int i, int *w, int *h) {
  const char *t = argv[i];
  char *end;
  long a = strtol(t, &end, 10);
  if (end == t || (*end != 'x' && *end != 'X'))
    return cmd_fail(s, i, "size '%s': expected WIDTHxHEIGHT in pixels, e.g. 1200x800", t);
  const char *u = end + 1;
  long b = strtol(u, &end, 10);
  if (end == u || *end)
    return cmd_fail(s, i, "size '%s': expected WIDTHxHEIGHT in pixels, e.g. 1200x800", t);
  if (a < 16 || a > 20000 || b < 16 || b > 20000)
    return cmd_fail(s, i, "size %ld x %ld px is out of range: use 16 to 20000 each", a, b);
  *w = (int)a;
  *h = (int)b;
  return CMD_OK;
}


/* The index of the word where a figure's own words end: its `to`, else (the
 * figure for the terminal) its first option word at or after 2, else argc. */
static int words_end(const plot_kind *k, int argc, char **argv) {
  for (int i = 2; i < argc; i++)
    if (strcmp(argv[i], "to") == 0) return i;
  for (int i = 2; i < argc; i++)
    for (const cmd_opt *p = k->opts; p && p->name; p++)
      if (strcmp(p->name, argv[i]) == 0) return i;
  return argc;
}

/* The file name at word i, its extension checked. */
static int take_path(cmd_session *s, char **argv, int i, plot_opts *o) {
  o->path_arg = i;
  o->path = argv[i];
  if (strcmp(o->path, "-") == 0 || (strncmp(o->path, "-.", 2) == 0 && is_figure_ext(o->path))) {
    o->to_stdout = 1; /* the figure down a pipe: `to -` a PNG, `to -.svg` an SVG */
    if (strcmp(o->path, "-") == 0) o->path = "-.png";
    return CMD_OK;
  }
  if (!is_figure_ext(o->path)) {
    const char *slash = strrchr(o->path, '/');
    const char *dot = strrchr(slash ? slash + 1 : o->path, '.');
    if (dot && dot != (slash ? slash + 1 : o->path))
      return cmd_fail(s, o->path_arg,
                      "'%s': unknown figure format '%s': the file name must end in .png, .svg "
                      "or .pdf",
                      o->path, dot);
    return cmd_fail(s, o->path_arg,
                    "'%s' has no extension: the file name must end in .png, .svg or .pdf",
                    o->path);
  }
  return CMD_OK;
}

/* `to FILE` at or after first, or none: the figure for the terminal, its
 * options from the first option word on. */
static int parse_file(cmd_session *s, const plot_kind *k, int argc, char **argv, int first,
                      plot_opts *o) {
  o->w = PLOT_W;
  o->h = PLOT_H;
  o->dpi = PLOT_DPI;
  o->to = -1;
  for (int i = first; i < argc; i++)
    if (strcmp(argv[i], "to") == 0) {
      o->to = i;
      break;
    }
  if (o->to < 0) {
    o->to_term = 1;
    o->to = words_end(k, argc, argv);
    o->path_arg = o->to - 1; /* the options follow */
    return CMD_OK;
  }
  if (o->to + 1 >= argc)
    return cmd_fail(s, o->to, "missing the file name after `to` (a .png, .svg or .pdf)");
  if (take_path(s, argv, o->to + 1, o)) return CMD_ERR;
  if (o->to_stdout) cmd_data_to_stdout(s);
  return CMD_OK;
}

/* The option argv[i] (bit) and its values; *used: how many values it took. */
static int parse_option(cmd_session *s, int argc, char **argv, int i, unsigned bit,
                        plot_opts *o, int *used) {
  *used = 0;
  if (bit == OPT_SIGMA || bit == OPT_DISPLAY) {
    if (bit == OPT_SIGMA) o->sigma = 1;
    else o->display = 1;
    return CMD_OK;
  }
  int nval = bit == OPT_RANGE ? 2 : 1;
  if (i + nval >= argc)
    return cmd_fail(s, i, "option %s needs %s", argv[i],
                    bit == OPT_SIZE    ? "WIDTHxHEIGHT (pixels), e.g. size 1200x800"
                    : bit == OPT_DPI   ? "a resolution in dots per inch, e.g. dpi 150"
                    : bit == OPT_TITLE ? "a text (quote it), e.g. title 'Fig. 6' or title ''"
                    : bit == OPT_SERIES ? "a series name, e.g. series w1"
                    : bit == OPT_RANGE ? "two numbers LO HI"
                                       : "a time in seconds");
  switch (bit) {
  case OPT_SIZE:
    if (parse_size(s, argv, i + 1, &o->w, &o->h)) return CMD_ERR;
    o->have_size = 1;
    if ((!o->path || strcasecmp(strrchr(o->path, '.'), ".png") == 0) &&
        (long)o->w * o->h > SS_PNG_MAX_PIXELS)
      return cmd_fail(s, i + 1,
                      "size %s is %.0f million pixels: a PNG is limited to %ld million (e.g. "
                      "8000x5000); use a smaller size, or .svg or .pdf for a large page",
                      argv[i + 1], (double)o->w * o->h / 1e6, SS_PNG_MAX_PIXELS / 1000000);
    break;
  case OPT_DPI:
    if (cmd_arg_double(s, argv, i + 1, "dpi", &o->dpi)) return CMD_ERR;
    if (!(o->dpi >= 10 && o->dpi <= 2400))
      return cmd_fail(s, i + 1, "dpi = %s is out of range: use 10 to 2400", argv[i + 1]);
    o->have_dpi = 1;
    break;
  case OPT_FROM:
    if (cmd_arg_double(s, argv, i + 1, "from T0", &o->t0)) return CMD_ERR;
    o->have_from = 1;
    break;
  case OPT_UNTIL:
    if (cmd_arg_double(s, argv, i + 1, "until T1", &o->t1)) return CMD_ERR;
    o->have_until = 1;
    break;
  case OPT_TITLE:
    o->have_title = 1;
    o->title = argv[i + 1];
    break;
  case OPT_SERIES: {
    const ss_series_info *si; /* a description's: the sweep's own (cmd_plot_sweep.c) */
    if (!s->drv && cmd_arg_series(s, argv, i + 1, &si)) return CMD_ERR;
    o->series = argv[i + 1];
    o->series_arg = i + 1;
    break;
  }
  case OPT_RANGE:
    if (cmd_arg_double(s, argv, i + 1, "range LO", &o->r0) ||
        cmd_arg_double(s, argv, i + 2, "range HI", &o->r1))
      return CMD_ERR;
    if (!(o->r0 < o->r1))
      return cmd_fail(s, i + 2, "range %s %s: LO must be below HI", argv[i + 1], argv[i + 2]);
    o->have_range = 1;
    break;
  }
  *used = nval;
  return CMD_OK;
}

/* Parses `to FILE [options]` (the first word `to` at or after first), the
 * options those of the kind. */
static int parse_options(cmd_session *s, const plot_kind *k, int argc, char **argv,
                         plot_opts *o);
static int parse_tail(cmd_session *s, const plot_kind *k, int argc, char **argv, int first,
                      plot_opts *o) {
  if (parse_file(s, k, argc, argv, first, o)) return CMD_ERR;
  if (parse_options(s, k, argc, argv, o)) return CMD_ERR;
  if (o->to_term && o->display)
    return cmd_fail(s, -1, "display shows a written file too: without `to FILE` the figure is "
                           "shown anyway");
  return CMD_OK;
}

/* plot save FILE [options]: the file at word 2, the options of the row. */
static int parse_save(cmd_session *s, const plot_kind *k, int argc, char **argv, plot_opts *o) {
  o->w = PLOT_W;
  o->h = PLOT_H;
  o->dpi = PLOT_DPI;
  if (argc < 3)
    return cmd_fail(s, -1, "missing FILE (a .png, .svg or .pdf); usage: %s", k->usage);
  if (take_path(s, argv, 2, o)) return CMD_ERR;
  if (o->to_stdout) cmd_data_to_stdout(s);
  return parse_options(s, k, argc, argv, o);
}

/* Whether the kind takes the axes options (its table holds them). */
static int has_axes(const plot_kind *k) {
  for (const cmd_opt *p = k->opts; p && p->name; p++)
    if (strcmp(p->name, "xrange") == 0) return 1;
  return 0;
}

/* The options after the file (or the terminal figure's words). */
static int parse_options(cmd_session *s, const plot_kind *k, int argc, char **argv,
                         plot_opts *o) {
  unsigned allowed = opt_mask(k->opts);
  for (int i = o->path_arg + 1; i < argc; i++) {
    int idx = -1;
    for (int j = 0; opt_names[j]; j++)
      if (strcmp(opt_names[j], argv[i]) == 0) idx = j;
    if (idx < 0 || !(allowed & (1u << idx))) {
      int nval, ax = has_axes(k) ? plot_axes_option(s, argc, argv, i, &o->ax, &nval) : 0;
      if (ax < 0) return CMD_ERR;
      if (ax > 0) {
        i += nval;
        continue;
      }
      ss_sbuf sb = SS_SBUF_INIT;
      opt_list(&sb, allowed);
      cmd_fail(s, i, "unknown option '%s' %s: accepted %s%s", argv[i],
               o->to_term ? "(the figure's own words come first)" : "after the file name",
               allowed ? ss_sb_str(&sb) : "none",
               has_axes(k) ? ", xrange, yrange, log, grid, xlabel, ylabel, legend" : "");
      ss_sb_free(&sb);
      return CMD_ERR;
    }
    int nval;
    if (parse_option(s, argc, argv, i, 1u << idx, o, &nval)) return CMD_ERR;
    i += nval;
  }
  if (o->have_from && o->have_until && !(o->t0 < o->t1))
    return cmd_fail(s, -1, "from %g until %g: the start must be before the end", o->t0, o->t1);
  return CMD_OK;
}

/* ---- plot list ----------------------------------------------------------------- */

static int plot_list(cmd_session *s, int argc, char **argv) {
  if (argc > 2) return cmd_fail(s, 2, "unexpected argument '%s'; usage: plot list", argv[2]);
  const cmd_results *res = s->res;
  if (!res || res->nfig == 0) {
    fprintf(s->out, "no figures written yet\n");
    return CMD_OK;
  }
  for (int i = 0; i < res->nfig; i++)
    fprintf(s->out, "%d. %s [%s]\n   %s\n", i + 1, res->figs[i].path, res->figs[i].kind,
            res->figs[i].caption);
  return CMD_OK;
}

/* ---- The command ------------------------------------------------------------------ */

/* The kinds' names: "time, phase, ..., basin" then last_sep and the last. */
static void kind_names(ss_sbuf *sb, const char *last_sep) {
  for (size_t i = 0; i < NKINDS; i++)
    ss_sb_printf(sb, "%s%s", i == 0 ? "" : i + 1 == NKINDS ? last_sep : ", ", kinds[i].name);
}

/* Fails on a word that names no figure kind, with a suggestion. */
static int unknown_kind(cmd_session *s, char **argv) {
  const char *sug = NULL;
  int best = 3;
  for (size_t i = 0; i < NKINDS; i++) {
    int d = cmd_edit_distance(argv[1], kinds[i].name);
    if (d < best) best = d, sug = kinds[i].name;
  }
  if (ss_series_find(argv[1]))
    return cmd_fail(s, 1, "'%s' is a series: say what kind of figure first, e.g. plot time %s "
                          "to fig.png", argv[1], argv[1]);
  ss_sbuf sb = SS_SBUF_INIT;
  kind_names(&sb, ", ");
  if (sug)
    cmd_fail(s, 1, "unknown figure '%s': did you mean %s? (accepted %s)", argv[1], sug,
             ss_sb_str(&sb));
  else
    cmd_fail(s, 1, "unknown figure '%s': accepted %s", argv[1], ss_sb_str(&sb));
  ss_sb_free(&sb);
  return CMD_ERR;
}

/* The row of argv[1]: its exact name, else a unique prefix; NULL after cmd_fail. */
static const plot_kind *find_kind(cmd_session *s, char **argv) {
  const plot_kind *hit = NULL;
  int nhit = 0;
  size_t l = strlen(argv[1]);
  for (size_t i = 0; i < NKINDS; i++) {
    if (strcmp(kinds[i].name, argv[1]) == 0) return &kinds[i];
    if (l && strncmp(kinds[i].name, argv[1], l) == 0) hit = &kinds[i], nhit++;
  }
  if (nhit == 1) return hit;
  unknown_kind(s, argv);
  return NULL;
}

static int cmd_plot(cmd_session *s, int argc, char **argv) {
  if (argc < 2) {
    ss_sbuf sb = SS_SBUF_INIT;
    kind_names(&sb, " or ");
    cmd_fail(s, -1, "missing what to plot: %s; usage: %s", ss_sb_str(&sb), s->cur_cmd->usage);
    ss_sb_free(&sb);
    return CMD_ERR;
  }
  const plot_kind *k = find_kind(s, argv);
  if (!k) return CMD_ERR;
  static const char *const on_drive[] = {"time", "phase", "friction", "characteristic",
                                         "multipliers", "basin", "sweep", "map", NULL};
  int drive_ok = !s->drv || !k->draw;
  for (int i = 0; on_drive[i] && !drive_ok; i++) drive_ok = strcmp(k->name, on_drive[i]) == 0;
  if (!drive_ok)
    return cmd_fail(s, 1, "plot %s works on the paper's drive only so far (drive load paper); "
                    "on a description: plot time, phase, friction, characteristic, "
                    "multipliers, basin, sweep, map, save, list", k->name);
  if (!k->draw && strcmp(k->name, "save") != 0) return plot_list(s, argc, argv);
  /* The prologue every figure shares: its own words, `to FILE` (or none: the
   * terminal), the options. */
  plot_opts o;
  memset(&o, 0, sizeof o);
  if (!k->draw) /* plot save FILE [options] */
    return parse_save(s, k, argc, argv, &o) ? CMD_ERR : plot_save(s, &o, argc, argv);
  o.ax.grid = o.ax.legend = -1;
  int first = 2, end = words_end(k, argc, argv);
  if (k->args) {
    first = k->args(s, end, argv, &o);
    if (first < 0) return CMD_ERR;
  } else if (end > 2) {
    return cmd_fail(s, 2, "%s", k->noargs);
  }
  if (parse_tail(s, k, argc, argv, first, &o)) return CMD_ERR;
  return plot_draw(s, k, &o, argc, argv);
}

static const cmd_def cmds[] = {
    {"plot", "plot " PLOT_KINDS(BAR, BAR_LAST) " ... [to FILE] [options]",
     "figures of the last run, the friction law, the construction and sweeps",
     "Without `to FILE` the figure is shown in the terminal when it shows images (the\n"
     "kitty graphics protocol, iTerm2 inline images or sixel: set display), sized to\n"
     "it, and kept: plot save FILE writes that figure.  Where it shows none, or the\n"
     "output is not a terminal (a pipe, a file, a script), a one-line note says so.\n"
     "to FILE writes the figure; the format follows the extension: .png, .svg or .pdf.\n"
     "to - writes a PNG to standard output (to -.svg, to -.pdf: those formats).\n"
     PLOT_KINDS(HELP, HELP)
     "The options come after FILE.  The file is written under a temporary name\n"
     "and renamed.  save replays the figures (at most 6, the latest).\n"
     "Example:\n"
     "  plot time w1 w2 | twist; plot save fig6.png\n"
     "  plot time w1 w2 | twist to fig6.png\n"
     "  plot phase w1 twist to fig9.svg\n"
     "  plot characteristic to fig5.pdf\n"
     "  plot friction to fig4.png range -0.05 0.3\n",
     cmd_plot, subs, CMD_ARG_SERIES_TO_FILE, plot_syntax},
    {NULL, NULL, NULL, NULL, NULL, NULL, 0, NULL}};

const cmd_family cmd_family_plot = {"plot", "Figures", cmds};
