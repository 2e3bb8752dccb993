/* Private to the plot command (cmd_plot.c and cmd_plot_*.c): the figure table's row,
 * the options after `to FILE`, a growing string for labels and captions, and
 * the helpers every figure uses.  Not part of the library. */
#ifndef STICKSLIP_CMD_PLOTCMD_H
#define STICKSLIP_CMD_PLOTCMD_H

#include <stddef.h>

#include "cmd.h"
#include "cmd_results.h"
#include "stickslip/analysis.h"
#include "stickslip/plot.h"

#define PLOT_W 1200
#define PLOT_H 800
#define PLOT_DPI 150.0
#define PLOT_MAX_SERIES 16
#define SEP "|"


/* ---- Options after `to FILE` ------------------------------------------------- */

/* Bits of the options a figure accepts: the order of plot_opt_names. */
enum { OPT_SIZE = 1, OPT_DPI = 2, OPT_FROM = 4, OPT_UNTIL = 8, OPT_TITLE = 16,
       OPT_SERIES = 32, OPT_RANGE = 64, OPT_SIGMA = 128, OPT_DISPLAY = 256 };

/* The axes options every figure takes (cmd_plot_axes.c): in each kind's
 * option table (parsing, completion, help and the reference read it). */
extern const char *const plot_onoff[];
extern const char *const plot_legend_pos[];
extern const char *const plot_log_axes[];
#define PLOT_AXES_OPTS                                                                        \
  {"xrange", "num num", NULL, "LO HI",                                                        \
   "the x axis from LO to HI (LO < HI, in the axis' unit; every panel's)", NULL, 0, 0, 0},    \
  {"yrange", "num num", NULL, "LO HI",                                                        \
   "the y axis of the top panel from LO to HI; given again, of the next panel down", NULL,    \
   0, 0, 0},                                                                                  \
  {"log", "choice", plot_log_axes, NULL,                                                      \
   "a log10 axis, x or y (every panel's; given twice, both): values <= 0 are left out", NULL, \
   0, 0, 0},                                                                                  \
  {"grid", "choice", plot_onoff, NULL, "grid lines at the major ticks (default on)", NULL,    \
   0, 0, 0},                                                                                  \
  {"xlabel", "text", NULL, "TEXT", "the x axis label (pango markup; '' for none)", NULL, 0,   \
   0, 0},                                                                                     \
  {"ylabel", "text", NULL, "TEXT",                                                            \
   "the top panel's y label (pango markup; '' for none); given again, the next panel's",      \
   NULL, 0, 0, 0},                                                                            \
  {"legend", "choice", plot_legend_pos, NULL,                                                 \
   "where each panel's legend goes: auto (a free inside corner), outside (right), ne, nw, "   \
   "se, sw, or none (default: the figure's own)", NULL, 0, 0, 0}

#define PLOT_MAX_PANELS 8
/* What the axes options said (nothing given: the figure as composed). */
typedef struct plot_axes {
  int have_x;
  double x0, x1;
  int ny;                           /* yrange given for the top ny panels */
  double y0[PLOT_MAX_PANELS], y1[PLOT_MAX_PANELS];
  int grid;                         /* -1: as composed, 0 off, 1 on */
  int logx, logy;
  int have_xlabel;
  const char *xlabel;
  int nyl;                          /* ylabel given for the top nyl panels */
  const char *ylabel[PLOT_MAX_PANELS];
  int legend;                       /* -1: as composed, else an ss_legend_pos */
} plot_axes;

/* plot data FILE.csv X Y... [| Y...] [over KIND] (cmd_plot_data.c) */
typedef struct plot_data {
  const char *file;
  int file_arg;
  const char *x;
  int x_arg;
  const char *y[PLOT_MAX_SERIES];
  int y_arg[PLOT_MAX_SERIES], panel_of[PLOT_MAX_SERIES], ny, np;
  int over;                         /* -1 alone, else the index in plot_data_over */
} plot_data;
extern const char *const plot_data_over[];

/* What the words of a figure command said: its own words before `to`
 * (series of plot time and plot phase), the file and the options. */
typedef struct plot_opts {
  int to;             /* index of the word `to` */
  const char *path;
  int path_arg;
  int to_stdout; /* `to -` (PNG) or `to -.svg`: the figure on standard output */
  int to_term;   /* no `to FILE`: the figure in the terminal (o->to: its first option) */
  int display;   /* the option display: a written file shown in the terminal too */
  int have_size, have_dpi;
  int w, h;
  double dpi;
  int have_from, have_until;
  double t0, t1;
  int have_title;
  const char *title;
  const char *series;
  int series_arg;
  int have_range;
  double r0, r1;
  int sigma;
  plot_axes ax;
  plot_data data;
  /* `of NAME...`: the named results drawn instead of the last run (plot
   * time, plot phase; cmd_plot_of.c), the word index of the first name */
  const char *of[8];
  int nof, of_arg;
  /* plot time: the series and the panel of each; plot phase: si[0], si[1] */
  const ss_series_info *si[PLOT_MAX_SERIES];
  int panel_of[PLOT_MAX_SERIES], ns, np;
  /* the same on a drive description (s->drv): the series' names (si NULL) */
  const char *dname[PLOT_MAX_SERIES];
  int dname_arg[PLOT_MAX_SERIES];   /* their word indices */
} plot_opts;

/* ---- The table of figure kinds (cmd_plot.c) ------------------------------------- */

/* One figure kind.  The dispatcher reads the words before `to` with args
 * (or, when args is NULL, accepts none and fails with noargs), then the file
 * and the options (opts; NULL: no file, as plot list), then calls draw. */
/* What the command gives a figure kind's function and gets back besides the
 * figure: the composer's options, the caption (malloc'd), the library's error. */
typedef struct plot_job {
  ss_compose_opts co;
  char *cap;
  ss_error e;
} plot_job;

/* cmd_fail's message, and NULL for a figure kind's function. */
#define PLOT_FAIL(...) (cmd_fail(__VA_ARGS__), (ss_figure *)NULL)

typedef struct plot_kind {
  const char *name;
  const char *usage;     /* "plot map to FILE [sigma] ..." for messages */
  const cmd_opt *opts;   /* accepted after FILE: parsing and completion */
  const char *noargs;    /* the message when a word stands before `to` */
  /* may be NULL; returns where to look for `to` (the word after its own),
   * or -1 after cmd_fail (written -cmd_fail(...), cmd_fail being CMD_ERR = 1) */
  int (*args)(cmd_session *s, int argc, char **argv, plot_opts *o);
  /* NULL for plot list (no figure); else composes the figure with the
   * options j->co (filled from o by the command), its caption into j->cap;
   * NULL with j->e set when the library fails, or NULL after cmd_fail
   * (PLOT_FAIL) with j->e.code SS_OK. */
  ss_figure *(*draw)(cmd_session *s, const plot_opts *o, struct plot_job *j);
} plot_kind;

/* The figure functions (draw of each row) and the words of time and phase. */
int plot_time_args(cmd_session *s, int argc, char **argv, plot_opts *o);
ss_figure *plot_time(cmd_session *s, const plot_opts *o, plot_job *j);
int plot_phase_args(cmd_session *s, int argc, char **argv, plot_opts *o);
ss_figure *plot_phase(cmd_session *s, const plot_opts *o, plot_job *j);
ss_figure *plot_characteristic(cmd_session *s, const plot_opts *o, plot_job *j);
ss_figure *plot_friction(cmd_session *s, const plot_opts *o, plot_job *j);
ss_figure *plot_sweep(cmd_session *s, const plot_opts *o, plot_job *j);
ss_figure *plot_map(cmd_session *s, const plot_opts *o, plot_job *j);
ss_figure *plot_basin(cmd_session *s, const plot_opts *o, plot_job *j);
ss_figure *plot_branch(cmd_session *s, const plot_opts *o, plot_job *j);
ss_figure *plot_onset(cmd_session *s, const plot_opts *o, plot_job *j);
ss_figure *plot_multipliers(cmd_session *s, const plot_opts *o, plot_job *j);
ss_figure *plot_fit(cmd_session *s, const plot_opts *o, plot_job *j); /* cmd_fit.c */

/* `of NAME...` at word i (argv[i] is "of") up to `to`: o->of, o->nof; returns
 * the index of `to` (or argc), or -1 after cmd_fail (cmd_plot_of.c). */
/* plot time|phase ... of A B on a drive description: the named results of
 * descriptions (runs, cycles), each series looked up in each one's drive. */
ss_figure *plot_of_drive(cmd_session *s, const plot_opts *o, plot_job *j, int phase);
/* `[of NAME...]` of plot map, basin, onset, multipliers: the named results
 * (o->of) drawn in one figure instead of the last one. */
int plot_map_args(cmd_session *s, int argc, char **argv, plot_opts *o);
int plot_basin_args(cmd_session *s, int argc, char **argv, plot_opts *o);
int plot_onset_args(cmd_session *s, int argc, char **argv, plot_opts *o);
int plot_multipliers_args(cmd_session *s, int argc, char **argv, plot_opts *o);
int plot_of_args(cmd_session *s, int argc, char **argv, int i, plot_opts *o);
/* The legend labels of the named results o->of, ps their parameters:
 * "NAME[suffix[i]]: the parameters in which they differ" (at most 6, those
 * in skip[0..nskip-1] left out: the axes'), into lab[0..nof-1], which the
 * caller frees with plot_of_labels_free (cmd_plot_of.c; the one legend of
 * every plot ... of A B); when out is not NULL, label i's text also into the
 * const char * at out + i * stride bytes (a field of an array of structs). */
void plot_of_labels(const plot_opts *o, const ss_params *const *ps,
                    const ss_param_info *const *skip, int nskip, const char *const *suffix,
                    ss_sbuf *lab, const char **out, size_t stride);
void plot_of_labels_free(const plot_opts *o, ss_sbuf *lab);
/* plot sweep's words: [of NAME...] (named sweeps); and its figure of them. */
int plot_sweep_args(cmd_session *s, int argc, char **argv, plot_opts *o);
ss_figure *plot_of_sweeps(cmd_session *s, const plot_opts *o, plot_job *j);
/* plot branch's words: [of NAME...] (named branches of cycles); their figure. */
int plot_branch_args(cmd_session *s, int argc, char **argv, plot_opts *o);
ss_figure *plot_of_branches(cmd_session *s, const plot_opts *o, plot_job *j);
/* plot time / plot phase (phase 1) of the named results o->of (cmd_plot_of.c). */
ss_figure *plot_of(cmd_session *s, const plot_opts *o, plot_job *j, int phase);
/* The journal's slots of the results o->of ("run:base"), for save: n of them
 * into slot[] (cmd_plot_of.c). */
int plot_of_slots(cmd_session *s, const plot_opts *o, char slot[][96], int max);

/* plot data: its words before `to`, and the figure (cmd_plot_data.c). */
int plot_data_args(cmd_session *s, int argc, char **argv, plot_opts *o);
ss_figure *plot_data_draw(cmd_session *s, const plot_opts *o, plot_job *j);

/* An axes option at word i: 1 with *used its values' count, 0 when argv[i]
 * is none, -1 after cmd_fail (cmd_plot_axes.c). */
int plot_axes_option(cmd_session *s, int argc, char **argv, int i, plot_axes *a, int *used);
/* Applies them to the figure fig (before it is drawn): CMD_OK, or CMD_ERR
 * after cmd_fail (a yrange or ylabel for a panel the figure has not). */
int plot_axes_apply(cmd_session *s, ss_figure *fig, const plot_axes *a);

/* Fails unless the last sweep is there and of one (two_d 0) or two
 * parameters (cmd_plot_sweep.c). */
int plot_need_sweep(cmd_session *s, int two_d);

/* ---- Helpers (cmd_plot_util.c) --------------------------------------------------- */

/* The simulated time at which the last run starts (limitcycle ... until). */
double plot_run_offset(cmd_session *s);
/* The window [k0, k1] of the last run from from/until (times plus off). */
int plot_run_window(cmd_session *s, const plot_opts *o, double off, size_t *k0, size_t *k1);
/* The figure of kind k drawn with options o: the composer's options from o
 * (title, range, series, the stop flag), k's function, then plot_finish;
 * the failure reported when there is no figure. */
int plot_draw(cmd_session *s, const plot_kind *k, const plot_opts *o, int argc, char **argv);

/* Writes the figure to o->path, records it for the report and save, says
 * "wrote"; the figure stays the caller's. */
int plot_write_file(cmd_session *s, ss_figure *fig, const plot_opts *o, const char *kind,
                    const char *caption, int argc, char **argv);

/* ---- The terminal and the last figure (cmd_display.c) ---------------------------- */

/* Shows fig in the terminal when o->to_term or o->display (sized to it
 * unless o->have_size), or says in one line how to see it; then keeps it as
 * the session's last figure (the words argv that drew it, its size), owning
 * it.  CMD_OK, or CMD_ERR / CMD_INTR after cmd_fail. */
int plot_show_keep(cmd_session *s, ss_figure *fig, const plot_opts *o, const char *kind,
                   const char *caption, int argc, char **argv);
/* plot save FILE [size WxH] [dpi D] (o: the file and the options parsed):
 * the last figure written as plot_write_file writes one. */
int plot_save(cmd_session *s, const plot_opts *o, int argc, char **argv);

#endif
