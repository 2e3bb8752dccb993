/* Helpers shared by the figures of the plot command (cmd_plot.h): the run's
 * window, the composer's options, and the end of every figure (save, record,
 * report).  The labels and captions are the plotting library's
 * (src/plot/plot_compose_text.c).
 *
 * save: each figure is recorded in the journal (cmd_journal.h) as the file it
 * wrote (a file drawn twice is replayed once, as drawn last) made from the
 * results it drew, so a figure of an earlier run is replayed after that run. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cmd_journal.h"
#include "cmd_plot.h"

/* ---- The run's window, the axis ranges ------------------------------------------ */
double plot_run_offset(cmd_session *s) {
  double off = 0;
  if (s->run)
    for (const cmd_result *r = NULL; (r = cmd_result_next(s, &cmd_kind_cycle, r));) {
      const cmd_res_cycle *c = r->value;
      if (memcmp(&c->p, &s->run->p, sizeof s->run->p) == 0 && isfinite(c->t_offset))
        off = c->t_offset;
    }
  return off;
}

/* The window of the run [k0, k1] from the options (clamped); from/until are
 * simulated times, the run's own times plus off. */
int plot_run_window(cmd_session *s, const plot_opts *o, double off, size_t *k0, size_t *k1) {
  const ss_run *r = s->run;
  double t_end = r->t[r->n - 1];
  double a = o->have_from ? o->t0 - off : 0, b = o->have_until ? o->t1 - off : t_end;
  if (o->have_from && (a >= t_end || a < 0))
    return cmd_fail(s, -1, "from %g s: outside the last run (%g to %g s)", o->t0, off, t_end + off);
  if (o->have_until && (b <= 0 || b <= a))
    return cmd_fail(s, -1, "until %g s: outside the last run (%g to %g s)", o->t1, off,
                    t_end + off);
  if (b > t_end) b = t_end;
  *k0 = ss_run_index(r, a);
  if (r->t[*k0] < a && *k0 + 1 < r->n) ++*k0;
  *k1 = ss_run_index(r, b);
  if (r->t[*k1] > b && *k1 > 0) --*k1;
  if (*k1 <= *k0)
    return cmd_fail(s, -1, "the window %g to %g s holds fewer than 2 points", a + off, b + off);
  return CMD_OK;
}

/* ---- The end of every figure ------------------------------------------------------ */

/* Records the figure for save, made from the run (plot time and phase) and
 * from the results whose kind lists the figure among its plots (every
 * result of a kind kept side by side: "cycle *"). */
static void remember_figure(cmd_session *s, const char *kind, int argc, char **argv,
                            const plot_opts *o) {
  /* a figure of a description's run is not the paper's journal's to replay
   * (its series are the description's): save on a description replays the
   * description and its run (cmd_journal_write_drive) */
  if (s->drv) return;
  const char *path = o->path;
  const char *from[32];
  char names[32][96], of[8][96];
  int n = 0;
  if (o->nof) { /* plot ... of A B: made from those */
    int m = plot_of_slots(s, o, of, 8);
    for (int i = 0; i < m; i++) from[n++] = of[i];
  } else if (strcmp(kind, "time") == 0 || strcmp(kind, "phase") == 0) {
    from[n++] = "run";
  }
  for (size_t i = 0; cmd_result_kind_at(i) && n < 31; i++) {
    const cmd_result_kind *k = cmd_result_kind_at(i);
    for (const char *const *p = k->plots; p && *p; p++)
      if (strcmp(*p, kind) == 0) {
        const cmd_result *last = k->max > 1 ? NULL : cmd_result_last(s, k);
        if (last) cmd_result_slot(last, names[n], sizeof names[n]); /* the one it drew */
        else snprintf(names[n], sizeof names[n], "%s%s", k->name, k->max > 1 ? " *" : "");
        from[n] = names[n];
        n++;
        break;
      }
  }
  from[n] = NULL;
  cmd_journal_record(s, NULL, path, argc, argv, n ? from : NULL);
}

/* Writes the figure to o->path (a file or standard output), records it (for
 * the report and save) and reports it; the figure stays the caller's. */
int plot_write_file(cmd_session *s, ss_figure *fig, const plot_opts *o, const char *kind,
                    const char *caption, int argc, char **argv) {
  ss_error e = {0, ""};
  if (o->to_stdout) {
    unsigned char *data = NULL;
    size_t len = 0;
    int rc = ss_figure_encode(fig, strrchr(o->path, '.') + 1, o->w, o->h, o->dpi, &data, &len, &e);
    if (rc == SS_EINTR) return cmd_fail(s, -1, "interrupted: nothing was written"), CMD_INTR;
    if (rc != SS_OK) return cmd_fail(s, o->path_arg, "%s", e.msg);
    cmd_atomic a;
    rc = cmd_atomic_open(s, o->path_arg, "-", &a);
    if (!rc && fwrite(data, 1, len, a.f) != len) {
      cmd_atomic_abort(&a);
      rc = cmd_fail(s, o->path_arg, "cannot write standard output: %s", strerror(errno));
    } else if (!rc) {
      rc = cmd_atomic_commit(s, o->path_arg, &a);
    }
    free(data);
    return rc ? CMD_ERR : CMD_OK;
  }
  int rc = ss_figure_save(fig, o->path, o->w, o->h, o->dpi, &e);
  unsigned char *png = NULL;
  size_t png_len = 0;
  const char *ext = strrchr(o->path, '.');
  if (rc == SS_OK && ext && strcasecmp(ext, ".pdf") == 0) {
    /* A PNG of the same drawing for the report: no browser shows a PDF
     * inline.  The same picture (page size in pt), at most 1600 px wide or
     * high; without it the report says so. */
    double k = fmax(o->w, o->h) > 1600 ? 1600.0 / fmax(o->w, o->h) : 1.0;
    double dpi = (o->dpi > 0 ? o->dpi : 96) * k;
    int pw = (int)lround(o->w * k), ph = (int)lround(o->h * k);
    ss_error pe;
    if (dpi >= 10 && pw >= 16 && ph >= 16 &&
        ss_figure_encode(fig, "png", pw, ph, dpi, &png, &png_len, &pe) != SS_OK)
      png = NULL;
  }
  if (rc == SS_EINTR) {
    cmd_fail(s, -1, "interrupted: %s was not written", o->path);
    return CMD_INTR;
  }
  if (rc != SS_OK) return cmd_fail(s, o->path_arg, "%s", e.msg);
  cmd_results_add_figure_preview(s, o->path, kind, caption, png, png_len);
  remember_figure(s, kind, argc, argv, o);
  if (!s->quiet) {
    if (ext && (strcasecmp(ext, ".pdf") == 0 || strcasecmp(ext, ".svg") == 0)) {
      /* a page: its size in points (1/72 inch), as a viewer or LaTeX sees it */
      double k = 72.0 / (o->dpi > 0 ? o->dpi : 96);
      char a[32], b[32];
      fprintf(s->out, "wrote %s (%s x %s pt, %d x %d px at %g dpi)\n", o->path,
              cmd_fmt(round(o->w * k * 100) / 100, a, sizeof a),
              cmd_fmt(round(o->h * k * 100) / 100, b, sizeof b), o->w, o->h, o->dpi);
    } else {
      fprintf(s->out, "wrote %s (%d x %d px)\n", o->path, o->w, o->h);
    }
  }
  return CMD_OK;
}

/* Shows the figure in the terminal (without `to FILE`) or writes it (with
 * `display`: and shows it); then keeps it as the session's last figure
 * (plot save), or frees it when nothing was drawn. */
static int plot_finish(cmd_session *s, ss_figure *fig, const plot_opts *o, const char *kind,
                       const char *caption, int argc, char **argv) {
  int rc = CMD_OK;
  if (!o->to_term) {
    rc = plot_write_file(s, fig, o, kind, caption, argc, argv);
    if (rc != CMD_OK || o->to_stdout) {
      ss_figure_free(fig);
      return rc;
    }
  }
  return plot_show_keep(s, fig, o, kind, caption, argc, argv);
}

int plot_draw(cmd_session *s, const plot_kind *k, const plot_opts *o, int argc, char **argv) {
  plot_job j = {.co = {.title = o->have_title ? o->title : NULL,
                       .have_range = o->have_range, .r0 = o->r0, .r1 = o->r1,
                       .nseries = o->ns, .npanels = o->np, .sigma = o->sigma,
                       .stop = s->stop},
                .cap = NULL, .e = {SS_OK, ""}};
  for (int i = 0; i < o->ns && i < SS_COMPOSE_MAX_SERIES; i++)
    j.co.series[i] = o->si[i], j.co.panel_of[i] = o->panel_of[i];
  ss_figure *fig = k->draw(s, o, &j);
  if (!fig) {
    free(j.cap);
    return j.e.code != SS_OK ? cmd_fail(s, -1, "%s", j.e.msg) : CMD_ERR;
  }
  if (plot_axes_apply(s, fig, &o->ax)) {
    ss_figure_free(fig);
    free(j.cap);
    return CMD_ERR;
  }
  if (j.cap && (o->ax.have_x || o->ax.ny || o->ax.logx || o->ax.logy)) { /* what the axes show */
    ss_sbuf cb = SS_SBUF_INIT;
    ss_sb_printf(&cb, "%s", j.cap);
    if (o->ax.logx || o->ax.logy)
      ss_sb_printf(&cb, "; log %s (values <= 0 left out)",
                   o->ax.logx && o->ax.logy ? "x and y axes" : o->ax.logx ? "x axis" : "y axis");
    if (o->ax.have_x || o->ax.ny) ss_sb_printf(&cb, "; shown");
    if (o->ax.have_x) ss_sb_printf(&cb, " x from %g to %g", o->ax.x0, o->ax.x1);
    for (int p = 0; p < o->ax.ny; p++)
      ss_sb_printf(&cb, "%s y%s from %g to %g", o->ax.have_x || p ? "," : "",
                   o->ax.ny > 1 ? (char[]){' ', (char)('1' + p), ':', 0} : "", o->ax.y0[p],
                   o->ax.y1[p]);
    char *c = strdup(ss_sb_str(&cb));
    ss_sb_free(&cb);
    if (c) free(j.cap), j.cap = c;
  }
  int rc = plot_finish(s, fig, o, k->name, j.cap, argc, argv);
  free(j.cap);
  return rc;
}
