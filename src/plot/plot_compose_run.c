/* Figures of a run (plot.h, figures of results): time histories with the
 * stick phases shaded, and the phase portrait with the periodic orbit. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_compose_text.h"

/* The last point of the window (k1 = 0: the run's last). */
static size_t window_end(const ss_run *r, const ss_compose_opts *o) {
  return o->k1 ? o->k1 : r->n - 1;
}

/* ---- Time histories --------------------------------------------------------------- */

/* The y label of panel p: the series' labels and their unit, or each with its
 * own unit when they differ; more than three are counted, the legend names
 * them.  *same_unit: whether they share one. */
static void time_ylabel(const ss_compose_opts *o, int p, ss_sbuf *yb, int *same_unit) {
  const char *unit = NULL;
  int same = 1, cnt = 0;
  for (int j = 0; j < o->nseries; j++) {
    if (o->panel_of[j] != p) continue;
    if (!unit) unit = o->series[j]->unit;
    else if (strcmp(unit, o->series[j]->unit) != 0) same = 0;
  }
  for (int j = 0; j < o->nseries; j++) {
    if (o->panel_of[j] != p) continue;
    if (same) ss_sb_printf(yb, "%s%s", cnt ? ", " : "", o->series[j]->label);
    else {
      if (cnt) ss_sb_printf(yb, ", ");
      ssi_axis_label(yb, o->series[j]);
    }
    cnt++;
  }
  if (same && unit && unit[0]) ss_sb_printf(yb, " (%s)", unit);
  if (cnt > 3) {
    ss_sb_clear(yb);
    if (same && unit && unit[0]) ss_sb_printf(yb, "%d series (%s)", cnt, unit);
    else ss_sb_printf(yb, "%d series (units in the legend)", cnt);
  }
  *same_unit = same;
}

/* Windows of at most this many output points mark them. */
enum { FEW_POINTS = 40 };

/* The curves of panel p, each in its quantity's colour; a colour taken again
 * gets the next dash (dashed, dotted, dash-dot); after four, the next free
 * palette colour.  y: room for the run. */
static void time_curves(ss_panel *pa, const ss_compose_opts *o, int p, const ss_run *r,
                        const double *x, double *y, size_t k0, size_t n, int same_unit) {
  static const ss_dash dashes[] = {SS_DASH_SOLID, SS_DASH_DASHED, SS_DASH_DOTTED,
                                   SS_DASH_DASHDOT};
  int used[SS_NCOLORS] = {0};
  for (int j = 0; j < o->nseries; j++) {
    if (o->panel_of[j] != p) continue;
    ss_series_fill(r, o->series[j], y);
    ss_style st = {.color = ssi_series_color(o->series[j]), .width = 1.1};
    if (used[st.color] >= 4)
      for (int c = 0; c < SS_NCOLORS; c++)
        if (c != SS_COLOR_YELLOW && used[c] == 0) {
          st.color = c;
          break;
        }
    st.dash = dashes[used[st.color]++ % 4];
    /* a coarse output grid (dt = 1000 s on a 1 s run: 2 points): the points
     * computed are marked, so that the straight lines between them are not
     * read as the motion (the shaded stick phases come from the events) */
    if (n <= FEW_POINTS) st.marker = SS_MARKER_CIRCLE, st.marker_size = 4;
    ss_sbuf lb = SS_SBUF_INIT;
    if (same_unit) ss_sb_printf(&lb, "%s", o->series[j]->label);
    else ssi_axis_label(&lb, o->series[j]); /* mixed units: each entry says its own */
    ss_panel_add_series(pa, x, y + k0, n, &st, ss_sb_str(&lb));
    ss_sb_free(&lb);
  }
}

/* The stick phases of wheel w inside [t0, t1] as shaded spans. */
typedef struct span_ctx {
  ss_panel *pa;
  double off;
  int color;
  const char *label;
  double top, bottom; /* the part of the height shaded */
} span_ctx;

static void add_xspan(double a, double b, void *v) {
  span_ctx *c = v;
  ss_panel_add_xspan_part(c->pa, a + c->off, b + c->off, c->top, c->bottom, c->color, 0.22,
                          c->label);
}

static void count_span(double a, double b, void *v) {
  (void)a, (void)b;
  ++*(size_t *)v;
}

void ssi_span_add(double a, double b, void *v) {
  ssi_spans *L = v;
  if (L->failed) return;
  if (L->n == L->cap) {
    size_t c = L->cap ? 2 * L->cap : 64;
    double *na = realloc(L->a, sizeof *na * c);
    if (na) L->a = na;
    double *nb = na ? realloc(L->b, sizeof *nb * c) : NULL;
    if (nb) L->b = nb;
    if (!na || !nb) {
      L->failed = 1;
      return;
    }
    L->cap = c;
  }
  L->a[L->n] = a, L->b[L->n++] = b;
}

long ssi_shade_apart(ss_panel *pa, const ssi_spans S[2], double off, const char *const label[2],
                     const int color[2], const char *both) {
  long nboth = 0;
  for (int w = 0; w < 2; w++) { /* w's phases minus the other's */
    const ssi_spans *A = &S[w], *B = &S[1 - w];
    size_t j = 0;
    for (size_t i = 0; i < A->n; i++) {
      double a = A->a[i], b = A->b[i];
      while (j < B->n && B->b[j] <= a) j++;
      for (size_t k = j; k < B->n && B->a[k] < b && a < b; k++) {
        if (B->a[k] > a) ss_panel_add_xspan(pa, a + off, B->a[k] + off, color[w], 0.22, label[w]);
        a = fmax(a, B->b[k]);
      }
      if (a < b) ss_panel_add_xspan(pa, a + off, b + off, color[w], 0.22, label[w]);
    }
  }
  size_t j = 0;
  for (size_t i = 0; i < S[0].n; i++) { /* the intersections */
    while (j < S[1].n && S[1].b[j] <= S[0].a[i]) j++;
    for (size_t k = j; k < S[1].n && S[1].a[k] < S[0].b[i]; k++) {
      double a = fmax(S[0].a[i], S[1].a[k]), b = fmin(S[0].b[i], S[1].b[k]);
      if (a < b) {
        ss_panel_add_xspan(pa, a + off, b + off, SS_COLOR_GREY, 0.35, both);
        nboth++;
      }
    }
  }
  return nboth;
}

/* More stick phases than a figure resolves (more than one in two pixels
 * of a 1000 px box: a 200 s run of the paper's case has 3600): the two
 * wheels' shadings would blend into a colour the legend does not have, so
 * wheel 1 is shaded in the upper half of the panel and wheel 2 in the
 * lower.  The paper's 10 s (180 phases) stays as it was. */
enum { DENSE_SPANS = 500 };

static void time_caption(ss_sbuf *cb, const ss_run *r, const ss_compose_opts *o, double t0,
                         double t1, const size_t nspan[2], long nboth) {
  ss_sb_printf(cb, "Time histories of the last run, t = %g to %g s%s: ", t0, t1,
                o->partial ? " (partial run)" : "");
  for (int p = 0; p < o->npanels; p++) {
    if (o->npanels > 1) ss_sb_printf(cb, "%spanel %d: ", p ? "; " : "", p + 1);
    int first = 1;
    for (int j = 0; j < o->nseries; j++)
      if (o->panel_of[j] == p) {
        const ss_series_info *si = o->series[j];
        ss_sb_printf(cb, "%s%s (%s%s%s)", first ? "" : ", ", si->desc, si->name,
                      si->unit[0] ? ", " : "", si->unit);
        first = 0;
      }
  }
  size_t n = window_end(r, o) - o->k0 + 1;
  if (n <= FEW_POINTS)
    ss_sb_printf(cb, "; only %zu output points in the window (dt = %g s): marked, the lines join "
                     "them", n, r->p.dt);
  ss_sb_printf(cb, "; ");
  ssi_caption_params(cb, &r->p);
  if (!ss_friction_modes(&r->p))
    ss_sb_printf(cb, "; %s friction (no stick phases)", ss_friction_label(&r->p));
  else
    ss_sb_printf(cb, "; stick phases shaded (wheel 1 blue: %zu, wheel 2 vermillion: %zu%s)",
                  nspan[0], nspan[1], nboth > 0 ? "; grey where both wheels stick" : "");
}

/* Panel p of the time histories: the stick spans behind the curves (the
 * legend once), the curves, the labels. */
static void time_panel(ss_panel *pa, const ss_compose_opts *o, int p, const ss_run *r,
                       const double *x, double *y, size_t k0, size_t k1, size_t nspan[2],
                       long *nboth) {
  double off = o->t_offset, t0 = r->t[k0], t1 = r->t[k1];
  size_t all = 0;
  for (int w = 0; w < 2; w++) ss_run_stick_spans(r, w, t0, t1, count_span, &all);
  int halves = all > DENSE_SPANS;
  if (!halves) {
    ssi_spans S[2] = {{0}, {0}};
    for (int w = 0; w < 2; w++) nspan[w] = ss_run_stick_spans(r, w, t0, t1, ssi_span_add, &S[w]);
    if (!S[0].failed && !S[1].failed) {
      /* the legend once, on the first panel */
      const char *lab[2] = {p == 0 ? "wheel 1 stuck" : NULL, p == 0 ? "wheel 2 stuck" : NULL};
      const int col[2] = {ssi_wheel_color(0), ssi_wheel_color(1)};
      long nb = ssi_shade_apart(pa, S, off, lab, col, p == 0 ? "both wheels stuck" : NULL);
      if (p == 0) *nboth = nb;
    }
    for (int w = 0; w < 2; w++) free(S[w].a), free(S[w].b);
  }
  for (int w = 0; w < 2 && halves; w++) {
    char lab[64];
    snprintf(lab, sizeof lab, "wheel %d stuck%s", w + 1,
             halves ? (w ? " (lower half)" : " (upper half)") : "");
    span_ctx c = {pa, off, ssi_wheel_color(w), p == 0 ? lab : NULL, halves && w ? 0.5 : 0,
                  halves && !w ? 0.5 : 1};
    nspan[w] = ss_run_stick_spans(r, w, t0, t1, add_xspan, &c);
  }
  ss_sbuf yb = SS_SBUF_INIT;
  int same_unit;
  time_ylabel(o, p, &yb, &same_unit);
  time_curves(pa, o, p, r, x, y, k0, k1 - k0 + 1, same_unit);
  ss_panel_set_ylabel(pa, ss_sb_str(&yb));
  ss_sb_free(&yb);
  ss_panel_set_xrange(pa, t0 + off, t1 + off);
  ss_panel_set_legend(pa, SS_LEGEND_OUTSIDE);
  if (p == o->npanels - 1) ss_panel_set_xlabel(pa, "t (s)");
}

ss_figure *ss_compose_time(const ss_run *r, const ss_compose_opts *o, char **caption,
                           ss_error *err) {
  if (!r || r->n < 2 || o->nseries < 1 || o->nseries > SS_COMPOSE_MAX_SERIES ||
      o->npanels < 1 || o->npanels > 8 || o->k0 >= window_end(r, o) || window_end(r, o) >= r->n) {
    ss_error_set(err, SS_EINVAL, "time histories need a run of 2 points or more, 1 to %d "
                 "series in 1 to 8 panels and a window inside the run", SS_COMPOSE_MAX_SERIES);
    return NULL;
  }
  size_t k0 = o->k0, k1 = window_end(r, o), n = k1 - k0 + 1;
  double off = o->t_offset;
  ss_figure *fig = ssi_new_figure(o->npanels, o->stop, err);
  if (!fig) return NULL;
  double *x = malloc(sizeof(double) * n), *y = malloc(sizeof(double) * r->n);
  if (!x || !y) {
    free(x), free(y);
    ss_figure_free(fig);
    return ssi_no_memory(err);
  }
  for (size_t k = 0; k < n; k++) x[k] = r->t[k0 + k] + off;
  size_t nspan[2] = {0, 0};
  long nboth = 0;
  for (int p = 0; p < o->npanels; p++)
    time_panel(ss_figure_panel(fig, p), o, p, r, x, y, k0, k1, nspan, &nboth);
  free(x), free(y);

  ss_sbuf tb = SS_SBUF_INIT, cb = SS_SBUF_INIT;
  ssi_title_params(&tb, &r->p);
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  time_caption(&cb, r, o, r->t[k0] + off, r->t[k1] + off, nspan, nboth);
  return ssi_compose_done(fig, &tb, &cb, caption, err);
}

/* ---- Phase portrait ----------------------------------------------------------------- */

/* The curves of the portrait: the window (the transient, then the cycle's
 * part cl from point cstart), its start, the periodic orbit. */
static int phase_curves(ss_panel *pa, const ss_run *r, const ss_orbit *orb, const ss_run *path,
                        const ss_compose_opts *o, size_t cstart, const char *cl) {
  const ss_series_info *sx = o->series[0], *sy = o->series[1];
  size_t k0 = o->k0, n = window_end(r, o) - k0 + 1;
  size_t nmax = r->n > (path ? path->n : 0) ? r->n : path->n;
  double *x = malloc(sizeof(double) * nmax), *y = malloc(sizeof(double) * nmax);
  if (!x || !y) {
    free(x), free(y);
    return SS_ENOMEM;
  }
  char tl[96], sl[64];
  snprintf(tl, sizeof tl, "transient from t = %.4g s", r->t[k0] + o->t_offset);
  ss_series_fill(r, sx, x);
  ss_series_fill(r, sy, y);
  /* a window that stays at one point (both wheels stuck throughout, M0 = 0)
   * would be drawn as lines of no length under legend entries for them:
   * the point itself, named so */
  int still = 1;
  for (size_t k = k0 + 1; k < k0 + n && still; k++) still = x[k] == x[k0] && y[k] == y[k0];
  if (still && !orb) {
    ss_style ps = {.color = ssi_series_color(sx), .marker = SS_MARKER_CIRCLE, .marker_size = 7,
                   .no_line = 1};
    char pl[96];
    snprintf(pl, sizeof pl, "the whole window at one point (t = %.4g to %.4g s)",
             r->t[k0] + o->t_offset, r->t[k0 + n - 1] + o->t_offset);
    ss_panel_add_series(pa, x + k0, y + k0, 1, &ps, pl);
  } else {
    ss_panel_add_phase(pa, x + k0, y + k0, n, cstart, ssi_series_color(sx),
                       cstart > 0 ? tl : NULL, cstart < n ? cl : NULL);
  }
  /* The start of the window as a labelled point. */
  ss_style st = {.color = SS_COLOR_BLACK, .marker = SS_MARKER_CIRCLE, .marker_size = 6,
                 .marker_open = 1, .width = 1.2};
  snprintf(sl, sizeof sl, "start, t = %.4g s", r->t[k0] + o->t_offset);
  if (!(still && !orb)) ss_panel_add_point(pa, x[k0], y[k0], &st, NULL, SS_ANCHOR_NE, sl);
  if (orb) {
    ss_series_fill(path, sx, x);
    ss_series_fill(path, sy, y);
    ss_style cs = {.color = SS_COLOR_BLACK, .width = 2.0,
                   .dash = orb->stability == SS_STAB_STABLE ? SS_DASH_SOLID : SS_DASH_DASHED};
    ss_panel_add_series(pa, x, y, path->n, &cs, cl);
  }
  free(x), free(y);
  return SS_OK;
}

ss_figure *ss_compose_phase(const ss_run *r, const ss_orbit *orb, const ss_run *path,
                            const ss_compose_opts *o, char **caption, ss_error *err) {
  if (!r || r->n < 2 || o->nseries != 2 || !orb != !path || o->k0 >= window_end(r, o) ||
      window_end(r, o) >= r->n) {
    ss_error_set(err, SS_EINVAL, "a phase portrait needs a run of 2 points or more, two "
                 "series, a window inside the run and a cycle with its path or neither");
    return NULL;
  }
  const ss_series_info *sx = o->series[0], *sy = o->series[1];
  size_t k0 = o->k0, k1 = window_end(r, o), n = k1 - k0 + 1;
  double off = o->t_offset, tc;
  char cl[160];
  if (orb) {
    tc = INFINITY;
    snprintf(cl, sizeof cl, "limit cycle, T = %.5g s (%s, |\u03bc| = %.3g)", orb->period,
             orb->stability == SS_STAB_STABLE ? "stable" : "unstable", orb->mu_max);
  } else {
    tc = r->t[k0] + 0.8 * (r->t[k1] - r->t[k0]);
    snprintf(cl, sizeof cl, "last fifth, t \u2265 %.4g s (no cycle computed)", tc + off);
  }
  size_t kc = isfinite(tc) ? ss_run_index(r, tc) : r->n;
  size_t cstart = kc <= k0 ? 0 : kc > k1 ? n : kc - k0;
  ss_figure *fig = ssi_new_figure(1, o->stop, err);
  if (!fig) return NULL;
  ss_panel *pa = ss_figure_panel(fig, 0);
  if (phase_curves(pa, r, orb, path, o, cstart, cl) != SS_OK) {
    ss_figure_free(fig);
    return ssi_no_memory(err);
  }
  ssi_phase_axes(pa, sx, sy);

  ss_sbuf tb = SS_SBUF_INIT, cb = SS_SBUF_INIT;
  ssi_title_params(&tb, &r->p);
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  ss_sb_printf(&cb, "Phase portrait (%s, %s): %s against %s, t = %g to %g s; ", sx->name,
                sy->name, sy->desc, sx->desc, r->t[k0] + off, r->t[k1] + off);
  ssi_caption_params(&cb, &r->p);
  if (orb)
    ss_sb_printf(&cb, "; the periodic orbit computed by limitcycle (shooting, period %.5g s, "
                       "%s) drawn in black over the transient", orb->period,
                  orb->stability == SS_STAB_STABLE ? "stable" : "unstable, dashed");
  else
    ss_sb_printf(&cb, "; the last fifth of the window (t >= %.4g s) emphasised, no limit "
                       "cycle analysed for this run", tc + off);
  return ssi_compose_done(fig, &tb, &cb, caption, err);
}
