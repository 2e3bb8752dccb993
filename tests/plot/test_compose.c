/* The composers of figures of results (plot.h, src/plot/plot_compose_*.c) on real
 * results: a short run of the paper's parameters, its tangent construction
 * and equilibria.  The figure's panels and items are read through the
 * private structures (plot_impl.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "plot_impl.h"
#include "stickslip/plot.h"

static size_t count_items(const ss_panel *pa, item_kind kind) {
  size_t n = 0;
  for (size_t i = 0; i < pa->nitems; i++) n += pa->items[i].kind == kind;
  return n;
}

static size_t count_labels(const ss_panel *pa, const char *label) {
  size_t n = 0;
  for (size_t i = 0; i < pa->nitems; i++)
    n += pa->items[i].label && strcmp(pa->items[i].label, label) == 0;
  return n;
}

static int has(const char *s, const char *part) { return s && strstr(s, part) != NULL; }

static void add_len(double a, double b, void *v) { *(double *)v += b - a; }

static void test_time(const ss_run *r) {
  ss_compose_opts o = {.nseries = 3, .npanels = 2, .t_offset = 5.0};
  o.series[0] = ss_series_find("w1"), o.series[1] = ss_series_find("w2");
  o.series[2] = ss_series_find("Mshaft"), o.panel_of[2] = 1;
  ss_error e;
  char *cap = NULL;
  ss_figure *fig = ss_compose_time(r, &o, &cap, &e);
  CHECK(fig != NULL, "%s", e.msg);
  if (!fig) return;
  CHECK(ss_figure_npanels(fig) == 2, "%d panels", ss_figure_npanels(fig));
  const ss_panel *p0 = ss_figure_panel(fig, 0), *p1 = ss_figure_panel(fig, 1);
  CHECK(count_items(p0, IT_SERIES) == 2, "%zu curves in panel 1", count_items(p0, IT_SERIES));
  CHECK(count_items(p1, IT_SERIES) == 1, "%zu curves in panel 2", count_items(p1, IT_SERIES));
  CHECK(has(p0->ylabel, "(rad/s)"), "ylabel %s", p0->ylabel);
  CHECK(has(p1->ylabel, "(Nm)"), "ylabel %s", p1->ylabel);
  CHECK(p0->xlabel == NULL && p1->xlabel && strcmp(p1->xlabel, "t (s)") == 0, "xlabel %s",
        p1->xlabel ? p1->xlabel : "(none)");
  /* the whole run, shifted by the offset */
  CHECK(p0->fixed_x, "x range not set");
  CHECK_NEAR(p0->xlo, r->t[0] + 5.0, 1e-12);
  CHECK_NEAR(p1->xhi, r->t[r->n - 1] + 5.0, 1e-12);
  CHECK(has(fig->title, "M<sub>0</sub> = 15300 Nm"), "title %s", fig->title);
  char want[96];
  snprintf(want, sizeof want, "t = %g to %g s: panel 1: ", r->t[0] + 5, r->t[r->n - 1] + 5);
  CHECK(has(cap, want), "caption %s", cap);
  CHECK(has(cap, "(w1, rad/s)") && has(cap, "panel 2: ") && has(cap, "(Mshaft, Nm)"),
        "caption %s", cap);
  /* the stick spans drawn are the ones the caption counts */
  size_t n1 = count_labels(p0, "wheel 1 stuck"), n2 = count_labels(p0, "wheel 2 stuck");
  size_t ns = count_items(p0, IT_XSPAN);
  CHECK(ns == count_items(p1, IT_XSPAN), "%zu spans and %zu", ns, count_items(p1, IT_XSPAN));
  snprintf(want, sizeof want, "stick phases shaded (wheel 1 blue: ");
  CHECK(has(cap, want), "caption %s", cap);
  size_t c1 = 0, c2 = 0;
  const char *q = strstr(cap, want);
  CHECK(q && sscanf(q + strlen(want), "%zu, wheel 2 vermillion: %zu", &c1, &c2) == 2, "%s", cap);
  /* each wheel's phases (the caption's counts) are shaded whole: alone in its
   * colour, together with the other's in grey */
  size_t cw[2] = {0, 0};
  double tw[2] = {0, 0};
  for (int w = 0; w < 2; w++) cw[w] = ss_run_stick_spans(r, w, r->t[0], r->t[r->n - 1], add_len, &tw[w]);
  CHECK(cw[0] == c1 && cw[1] == c2 && c1 > 0 && c2 > 0, "caption counts %zu + %zu phases, the run %zu + %zu",
        c1, c2, cw[0], cw[1]);
  double alone[2] = {0, 0}, both = 0;
  for (size_t i = 0; i < p0->nitems; i++) {
    const item *it = &p0->items[i];
    if (it->kind != IT_XSPAN) continue;
    double d = it->x1 - it->x0;
    if (it->style.color == SS_COLOR_GREY) both += d;
    else alone[it->style.color == SS_COLOR_BLUE ? 0 : 1] += d;
  }
  for (int w = 0; w < 2; w++)
    CHECK(fabs(alone[w] + both - tw[w]) < 1e-9, "wheel %d: shaded %.9g s alone + %.9g s with the other, "
          "stuck %.9g s", w + 1, alone[w], both, tw[w]);
  CHECK(n1 > 0 && n2 > 0 && ns >= n1 + n2, "spans labelled %zu %zu of %zu", n1, n2, ns);
  CHECK(count_labels(p1, "wheel 1 stuck") == 0, "the legend names the spans once");
  free(cap);
  ss_figure_free(fig);

  /* a window and the user's title; no caption asked for */
  o.k0 = 10, o.k1 = 40, o.title = "a < b";
  fig = ss_compose_time(r, &o, NULL, &e);
  CHECK(fig != NULL, "%s", e.msg);
  if (fig) {
    CHECK_NEAR(ss_figure_panel(fig, 0)->xlo, r->t[10] + 5, 1e-12);
    CHECK_NEAR(ss_figure_panel(fig, 0)->xhi, r->t[40] + 5, 1e-12);
    CHECK(fig->title && strcmp(fig->title, "a &lt; b") == 0, "title %s", fig->title);
    ss_figure_free(fig);
  }
  o.title = "";
  fig = ss_compose_time(r, &o, NULL, &e);
  CHECK(fig && fig->title == NULL, "an empty title is none");
  ss_figure_free(fig);
  o.nseries = 0;
  CHECK(ss_compose_time(r, &o, NULL, &e) == NULL && e.code == SS_EINVAL, "no series");
}

static void test_phase(const ss_run *r) {
  ss_compose_opts o = {.nseries = 2};
  o.series[0] = ss_series_find("w1"), o.series[1] = ss_series_find("twist");
  ss_error e;
  char *cap = NULL;
  ss_figure *fig = ss_compose_phase(r, NULL, NULL, &o, &cap, &e);
  CHECK(fig != NULL, "%s", e.msg);
  if (!fig) return;
  const ss_panel *pa = ss_figure_panel(fig, 0);
  CHECK(has(pa->xlabel, "(rad/s)") && has(pa->ylabel, "(rad)"), "%s / %s", pa->xlabel,
        pa->ylabel);
  char want[64];
  snprintf(want, sizeof want, "start, t = %.4g s", r->t[0]);
  CHECK(count_labels(pa, want) == 1, "no point %s", want);
  double tc = r->t[0] + 0.8 * (r->t[r->n - 1] - r->t[0]);
  snprintf(want, sizeof want, "(t >= %.4g s) emphasised", tc);
  CHECK(has(cap, "Phase portrait (w1, twist)") && has(cap, want), "caption %s", cap);
  free(cap);
  ss_figure_free(fig);
  ss_orbit orb;
  memset(&orb, 0, sizeof orb);
  CHECK(ss_compose_phase(r, &orb, NULL, &o, NULL, &e) == NULL && e.code == SS_EINVAL,
        "a cycle without its path");
}

static void test_characteristic(const ss_params *p) {
  ss_characteristic c;
  ss_equilibria eq;
  ss_error e;
  CHECK(ss_characteristic_compute(p, SS_CHAR_EXACT, NULL, &c, &e) == SS_OK, "%s", e.msg);
  CHECK(ss_equilibria_find(p, NULL, &eq, &e) == SS_OK, "%s", e.msg);
  ss_compose_opts o = {0};
  char *cap = NULL;
  ss_figure *fig = ss_compose_characteristic(p, &c, &eq, &o, &cap, &e);
  CHECK(fig != NULL, "%s", e.msg);
  if (!fig) return;
  const ss_panel *pa = ss_figure_panel(fig, 0);
  CHECK(count_items(pa, IT_SERIES) == 1 && count_items(pa, IT_SLOPE) == 2, "curve, tangent, motor line");
  CHECK(strcmp(pa->xlabel, "\u03c6\u0307 (rad/s)") == 0, "xlabel %s", pa->xlabel);
  CHECK(strcmp(pa->ylabel, "M<sub>t</sub> (Nm)") == 0, "ylabel %s", pa->ylabel);
  /* the automatic range holds the construction and ends on ticks */
  CHECK(pa->xlo <= c.w_roll && pa->xhi >= c.w_I + 2.6 * (c.w_I - c.w_roll), "%g..%g", pa->xlo,
        pa->xhi);
  CHECK_NEAR(pa->yhi, 1.36 * fmax(c.m_M, c.m_R), 1e-9);
  int inside = 0;
  for (int i = 0; i < eq.n; i++) inside += eq.eq[i].w >= pa->xlo && eq.eq[i].w <= pa->xhi;
  size_t drawn = count_labels(pa, "stable equilibrium") + count_labels(pa, "unstable equilibrium");
  CHECK((int)drawn == inside, "%zu equilibria drawn, %d inside", drawn, inside);
  char want[160];
  snprintf(want, sizeof want, "maximum M (%.4f rad/s, %.0f Nm)", c.w_M, c.m_M);
  CHECK(has(cap, want), "caption %s lacks %s", cap, want);
  snprintf(want, sizeof want, "the motor line and %d equilibri%s", inside, inside == 1 ? "um" : "a");
  CHECK(has(cap, want) && has(cap, "M0 = 15300 Nm"), "caption %s", cap);
  free(cap);
  ss_figure_free(fig);
  /* the user's range, no equilibria */
  o.have_range = 1, o.r0 = c.w_roll, o.r1 = c.w_roll + 1;
  fig = ss_compose_characteristic(p, &c, NULL, &o, &cap, &e);
  CHECK(fig && ss_figure_panel(fig, 0)->xlo == c.w_roll && has(cap, "and 0 equilibria"),
        "range %s", cap ? cap : "");
  free(cap);
  ss_figure_free(fig);
}

static void test_friction(const ss_params *p) {
  ss_compose_opts o = {.have_range = 1, .r0 = -1, .r1 = 1.5};
  ss_error e;
  char *cap = NULL;
  ss_figure *fig = ss_compose_friction(p, &o, &cap, &e);
  CHECK(fig != NULL, "%s", e.msg);
  if (!fig) return;
  const ss_panel *pa = ss_figure_panel(fig, 0);
  CHECK(pa->xlo == -1 && pa->xhi == 1.5, "%g..%g", pa->xlo, pa->xhi);
  CHECK(count_items(pa, IT_SERIES) == 1 && count_items(pa, IT_HLINE) == 1, "curve and zero");
  CHECK(has(pa->xlabel, "(m/s)") && has(pa->ylabel, "friction coefficient"), "%s / %s",
        pa->xlabel, pa->ylabel);
  CHECK(has(cap, "from -1 to 1.5 m/s"), "caption %s", cap);
  /* the curve samples the range */
  for (size_t i = 0; i < pa->nitems; i++)
    if (pa->items[i].kind == IT_SERIES) {
      const item *it = &pa->items[i];
      CHECK(it->n > 100 && it->x[0] == -1 && it->x[it->n - 1] == 1.5, "%zu points", it->n);
    }
  if (ss_friction_modes(p)) {
    CHECK(has(cap, "set-valued at s = 0"), "caption %s", cap);
    CHECK(count_items(pa, IT_POINT) >= 2, "the stuck interval");
  }
  free(cap);
  ss_figure_free(fig);
}

static void test_sweep(void) {
  ss_sweep_spec sp;
  ss_sweep_spec_default(&sp);
  sp.p1 = ss_param_find("M0");
  sp.from1 = 14000, sp.to1 = 17000, sp.n1 = 7, sp.threads = 1;
  ss_sweep_result sw;
  ss_error e;
  CHECK(sp.p1 && ss_sweep_run(&sp, &sw, &e) == SS_OK, "%s", e.msg);
  if (!sp.p1) return;
  ss_boundary b[8];
  int nb = 0;
  CHECK(ss_sweep_transitions(&sp, &sw, 1e-3, b, 8, &nb, NULL, 0, NULL, &e) == SS_OK, "%s", e.msg);
  ss_compose_opts o = {0};
  char *cap = NULL;
  ss_figure *fig = ss_compose_sweep(&sp, &sw, b, nb, NULL, -1, &o, &cap, &e);
  CHECK(fig != NULL, "%s", e.msg);
  if (fig) {
    CHECK(ss_figure_npanels(fig) == 2, "%d panels", ss_figure_npanels(fig));
    const ss_panel *pa = ss_figure_panel(fig, 0), *pb = ss_figure_panel(fig, 1);
    CHECK(pa->xlo == 14000 && pa->xhi == 17000, "%g..%g", pa->xlo, pa->xhi);
    CHECK(has(pa->ylabel, "(rad/s)") && has(pb->xlabel, "(Nm)"), "%s / %s", pa->ylabel,
          pb->xlabel);
    CHECK(count_items(pa, IT_VLINE) == (size_t)nb && count_items(pb, IT_VLINE) == (size_t)nb,
          "%d boundaries", nb);
    CHECK(count_items(pb, IT_SERIES) == 2, "sigma: its line and its points");
    for (size_t i = 0; i < pb->nitems; i++) {
      const item *it = &pb->items[i];
      if (it->kind != IT_SERIES) continue;
      if (it->style.marker != SS_MARKER_NONE) {
        CHECK(it->n == 7 && it->y[3] == sw.pts[3].sigma, "sigma's points drawn");
        continue;
      }
      /* issue 25 item 14: the line crosses zero only at a computed boundary
       * (it crossed near 14750 with the boundary at 15138.6) */
      for (size_t k = 1; k < it->n; k++) {
        double y0 = it->y[k - 1], y1 = it->y[k];
        if (!isfinite(y0) || !isfinite(y1) || (y0 < 0) == (y1 < 0)) continue;
        double xz = y1 == 0 ? it->x[k] : y0 == 0 ? it->x[k - 1] : NAN;
        int at_bound = 0;
        for (int j = 0; j < nb; j++) at_bound |= xz == b[j].x;
        CHECK(at_bound, "sigma's line crosses 0 between %g and %g, not at a boundary",
              it->x[k - 1], it->x[k]);
      }
    }
    CHECK(has(cap, "Sweep of M0 from 14000 to 17000 Nm (7 points): w1 of the tracked"), "%s", cap);
    CHECK(nb == 1 && has(cap, "; 1 stability boundaries marked"), "%d: %s", nb, cap);
    CHECK(has(cap, "no attractor: the sweep ran no transient"), "no transient: %s", cap);
  }
  free(cap);
  ss_figure_free(fig);
  /* issue 25 item 3: the spec lists Mshaft among its series but ran no
   * transient: the figure draws the equilibrium's Mshaft and no attractor
   * (it drew open and filled triangles at 0 with a legend entry) */
  CHECK(sp.nseries >= 2 && sp.series[1] == ss_series_find("Mshaft") && !sp.transient,
        "the default spec keeps Mshaft, without a transient");
  cap = NULL;
  fig = ss_compose_sweep(&sp, &sw, b, nb, ss_series_find("Mshaft"), 1, &o, &cap, &e);
  CHECK(fig != NULL, "%s", e.msg);
  if (fig) {
    const ss_panel *pa = ss_figure_panel(fig, 0);
    for (size_t i = 0; i < pa->nitems; i++) {
      const item *it = &pa->items[i];
      CHECK(!has(it->label, "attractor"), "legend entry %s", it->label);
      if (it->kind != IT_SERIES) continue;
      CHECK(it->style.marker != SS_MARKER_TRIANGLE, "an attractor's markers drawn");
      for (size_t k = 0; k < it->n; k++)
        CHECK(!isfinite(it->y[k]) || it->y[k] > 15000, "Mshaft %g Nm drawn at M0 %g", it->y[k],
              it->x[k]);
    }
    CHECK(has(cap, "no attractor"), "%s", cap);
  }
  free(cap);
  ss_figure_free(fig);
  ss_sweep_result_free(&sw);
}

static void test_map(void) {
  ss_sweep_spec sp;
  ss_sweep_spec_default(&sp);
  sp.p1 = ss_param_find("M0"), sp.p2 = ss_param_find("Km");
  sp.from1 = 14000, sp.to1 = 17000, sp.n1 = 4;
  sp.from2 = -12000, sp.to2 = -8000, sp.n2 = 3, sp.threads = 1;
  ss_sweep_result sw;
  ss_error e;
  CHECK(sp.p1 && sp.p2 && ss_sweep_run(&sp, &sw, &e) == SS_OK, "%s", e.msg);
  if (!sp.p1 || !sp.p2) return;
  ss_compose_opts o = {0};
  char *cap = NULL;
  ss_figure *fig = ss_compose_map(&sp, &sw, NULL, NULL, &o, &cap, &e);
  CHECK(fig != NULL, "%s", e.msg);
  if (fig) {
    const ss_panel *pa = ss_figure_panel(fig, 0);
    CHECK(count_items(pa, IT_CATEGORIES) == 1, "one grid of categories");
    for (size_t i = 0; i < pa->nitems; i++)
      if (pa->items[i].kind == IT_CATEGORIES)
        CHECK(pa->items[i].nx == 4 && pa->items[i].ny == 3, "%zu x %zu", pa->items[i].nx,
              pa->items[i].ny);
    CHECK(has(pa->xlabel, "(Nm)") && has(pa->ylabel, "(Nms/rad)"), "%s / %s", pa->xlabel,
          pa->ylabel);
    const char *want = "Stability map over M0 = 14000..17000 Nm (4 points) and Km = "
                       "-12000..-8000 Nms/rad (3 points): stable ";
    int st = -1, un = -1;
    CHECK(has(cap, want) && sscanf(strstr(cap, want) + strlen(want), "%d, unstable %d", &st,
                                   &un) == 2, "caption %s", cap);
    int cst = 0, cun = 0;
    for (size_t i = 0; i < sw.count; i++) {
      int any = 0;
      for (int k = 0; k < sw.pts[i].n_eq; k++) any |= sw.pts[i].eq[k].stable;
      if (sw.pts[i].tracked >= 0) cst += any, cun += !any;
    }
    CHECK(st == cst && un == cun, "caption %d/%d, sweep %d/%d", st, un, cst, cun);
    CHECK(!has(cap, "continued curve"), "no curves: %s", cap);
  }
  free(cap);
  ss_figure_free(fig);
  o.sigma = 1;
  fig = ss_compose_map(&sp, &sw, NULL, NULL, &o, &cap, &e);
  CHECK(fig && count_items(ss_figure_panel(fig, 0), IT_HEATMAP) == 1 &&
            has(cap, "sigma = 0 marked"), "sigma map %s", cap ? cap : "");
  free(cap);
  ss_figure_free(fig);
  ss_sweep_result_free(&sw);
  /* a row of one point is computed at FROM2 only: its cells lie around it,
   * not over FROM2 .. TO2 */
  sp.n1 = 2, sp.n2 = 1;
  CHECK(ss_sweep_run(&sp, &sw, &e) == SS_OK, "%s", e.msg);
  fig = ss_compose_map(&sp, &sw, NULL, NULL, &o, NULL, &e);
  CHECK(fig != NULL, "%s", e.msg);
  for (size_t i = 0; fig && i < ss_figure_panel(fig, 0)->nitems; i++) {
    const item *it = &ss_figure_panel(fig, 0)->items[i];
    if (it->kind == IT_HEATMAP || it->kind == IT_CATEGORIES)
      CHECK(it->y0 < -12000 && it->y1 > -12000 && it->y1 - it->y0 < 500,
            "one row at Km = -12000: cells over %g .. %g", it->y0, it->y1);
  }
  ss_figure_free(fig);
  ss_sweep_result_free(&sw);
}

/* Issue 25 item 14: an axis spans at least 1e-5 of its values (a period
 * that two shootings give 4e-8 s apart was drawn over the whole height);
 * a wide range is left as it is. */
static void test_axis_span(void) {
  ss_error e;
  ss_figure *fig = ss_figure_new(1, &e);
  ss_panel *pa = ss_figure_panel(fig, 0);
  double x[2] = {15300, 15300}, y[2] = {0.16582300, 0.16582304};
  ss_style st = {.marker = SS_MARKER_CIRCLE, .no_line = 1};
  ss_panel_add_series(pa, x, y, 2, &st, NULL);
  double lo, hi;
  ssi_auto_yrange(pa, 8, &lo, &hi);
  CHECK(hi - lo >= 1e-5 * 0.16582304 && lo <= y[0] && hi >= y[1], "y axis %.10g .. %.10g", lo, hi);
  CHECK((y[1] - y[0]) / (hi - lo) < 0.05, "the noise takes %.0f%% of the axis",
        100 * (y[1] - y[0]) / (hi - lo));
  ss_figure_free(fig);
  fig = ss_figure_new(1, &e);
  pa = ss_figure_panel(fig, 0);
  double w[2] = {3.2, 4.1191334};
  ss_panel_add_series(pa, x, w, 2, &st, NULL);
  ssi_auto_yrange(pa, 8, &lo, &hi);
  CHECK(lo <= 3.2 && lo >= 3.0 && hi >= 4.1191334 && hi <= 4.2 + 1e-12, "w1 axis %g .. %g", lo, hi);
  ss_figure_free(fig);
}

/* Issue 25 item 14: a long run's stick phases (two wheels, denser than the
 * figure resolves) are shaded in a half of the panel each, not over each
 * other (where they blended into a brown the legend does not have); a short
 * run's over the whole height. */
static void test_dense_spans(const ss_run *shortrun) {
  ss_params p;
  ss_params_default(&p);
  ss_run *r = NULL;
  ss_error e;
  CHECK(ss_simulate(&p, 40.0, NULL, &r, &e) == SS_OK && r, "%s", e.msg);
  const ss_run *runs[2] = {shortrun, r};
  for (int k = 0; k < 2 && r; k++) {
    ss_compose_opts o = {.nseries = 1, .npanels = 1};
    o.series[0] = ss_series_find("w1");
    ss_figure *fig = ss_compose_time(runs[k], &o, NULL, &e);
    CHECK(fig != NULL, "%s", e.msg);
    if (!fig) continue;
    const ss_panel *pa = ss_figure_panel(fig, 0);
    size_t n[2] = {0, 0};
    for (size_t i = 0; i < pa->nitems; i++) {
      const item *it = &pa->items[i];
      if (it->kind != IT_XSPAN) continue;
      int w = it->style.color == SS_COLOR_BLUE ? 0 : 1;
      n[w]++;
      double top = k == 0 ? 0 : w ? 0.5 : 0, bottom = k == 0 ? 1 : w ? 1 : 0.5;
      CHECK(it->y0 == top && it->y1 == bottom, "run %d, wheel %d: span over %g .. %g of the height",
            k, w + 1, it->y0, it->y1);
    }
    CHECK(n[0] > 0 && n[1] > 0 && (k == 0 || n[0] + n[1] > 200), "spans %zu, %zu", n[0], n[1]);
    if (k == 1) CHECK(count_labels(pa, "wheel 1 stuck (upper half)") >= 1 &&
                      count_labels(pa, "wheel 2 stuck (lower half)") >= 1 &&
                      count_labels(pa, "wheel 1 stuck") == 0, "the legend says which half");
    ss_figure_free(fig);
  }
  ss_run_free(r);
}

/* Stick shadings that overlap would blend into a colour the legend does not
 * have: where both wheels stick, one grey span named so, and no two spans of
 * different colours cover the same time (the paper's 1 s, whose phases
 * overlap a little, and a run at M0 = 0 stuck throughout). */
static void test_span_blend(const ss_run *shortrun) {
  ss_params p;
  ss_params_default(&p);
  p.M0 = 0;
  ss_run *r = NULL;
  ss_error e;
  CHECK(ss_simulate(&p, 0.5, NULL, &r, &e) == SS_OK && r, "%s", e.msg);
  const ss_run *runs[2] = {shortrun, r};
  for (int k = 0; k < 2 && r; k++) {
    ss_compose_opts o = {.nseries = 1, .npanels = 1};
    o.series[0] = ss_series_find("w1");
    char *cap = NULL;
    ss_figure *fig = ss_compose_time(runs[k], &o, &cap, &e);
    CHECK(fig != NULL, "%s", e.msg);
    if (!fig) continue;
    const ss_panel *pa = ss_figure_panel(fig, 0);
    size_t nb = count_labels(pa, "both wheels stuck");
    CHECK(nb >= 1, "run %d: where both wheels stick it says so (%zu spans)", k, nb);
    if (k == 1)
      CHECK(count_labels(pa, "wheel 1 stuck") == 0 && count_labels(pa, "wheel 2 stuck") == 0 && nb == 1,
            "stuck throughout: one grey span only");
    size_t overlaps = 0;
    for (size_t i = 0; i < pa->nitems; i++)
      for (size_t j = i + 1; j < pa->nitems; j++) {
        const item *a = &pa->items[i], *b = &pa->items[j];
        if (a->kind != IT_XSPAN || b->kind != IT_XSPAN || a->style.color == b->style.color) continue;
        overlaps += fmin(a->x1, b->x1) - fmax(a->x0, b->x0) > 1e-12;
      }
    CHECK(overlaps == 0, "run %d: %zu pairs of differently coloured spans overlap", k, overlaps);
    CHECK(has(cap, "grey where both wheels stick"), "the caption: %s", cap);
    free(cap);
    ss_figure_free(fig);
  }
  ss_run_free(r);
}

/* Issue 25 item 14: a branch of 177 cycles whose multiplier grows to 30:
 * the |mu| axis is cut at 3 (the stable part below 1 was one line) and
 * drawn without a marker per cycle (a thick blob); 7 cycles keep theirs. */
static void test_branch_many(const ss_params *p) {
  for (int k = 0; k < 2; k++) {
    size_t n = k ? 177 : 7;
    ss_cycle_branch b;
    memset(&b, 0, sizeof b);
    b.param = ss_param_find("M0");
    b.n = n;
    b.pt = calloc(n, sizeof *b.pt);
    for (size_t i = 0; i < n; i++) {
      double f = (double)i / (double)(n - 1);
      b.pt[i] = (ss_cycle_point){.lambda = 14500 + 2500 * f, .w1_min = 3.2, .w1_max = 3.8 + 0.2 * f,
                                 .mu_max = 0.5 + 29.5 * f * f, .stability = f < 0.13 ? SS_STAB_STABLE : SS_STAB_UNSTABLE};
    }
    ss_compose_opts o = {0};
    ss_error e;
    ss_figure *fig = ss_compose_branch(&b, "M0=17000", NULL, p, &o, NULL, &e);
    CHECK(fig != NULL, "%s", e.msg);
    if (fig) {
      const ss_panel *pb = ss_figure_panel(fig, 1);
      CHECK(pb->fixed_y && pb->ylo == 0 && pb->yhi == 3, "|mu| axis %g .. %g (fixed %d)", pb->ylo,
            pb->yhi, pb->fixed_y);
      CHECK(has(pb->ylabel, "cut at 3"), "%s", pb->ylabel);
      for (size_t i = 0; i < pb->nitems; i++)
        if (pb->items[i].kind == IT_SERIES)
          CHECK((pb->items[i].style.marker == SS_MARKER_NONE) == (k == 1), "%zu cycles: marker %d", n,
                pb->items[i].style.marker);
    }
    ss_figure_free(fig);
    free(b.pt);
  }
}

/* A branch whose cycles are all stable: the |mu| axis starts at 0 (a
 * modulus; the automatic range went to -0.5) and shows the unit line. */
static void test_branch_mu_axis(const ss_params *p) {
  ss_cycle_branch b;
  memset(&b, 0, sizeof b);
  b.param = ss_param_find("M0");
  b.n = 7;
  b.pt = calloc(b.n, sizeof *b.pt);
  for (size_t i = 0; i < b.n; i++)
    b.pt[i] = (ss_cycle_point){.lambda = 15240 + 10.0 * (double)i, .w1_min = 3.2, .w1_max = 4.1,
                               .mu_max = 0.02 + 0.09 * (double)i, .stability = SS_STAB_STABLE};
  ss_compose_opts o = {0};
  ss_error e;
  ss_figure *fig = ss_compose_branch(&b, "M0=15300", NULL, p, &o, NULL, &e);
  CHECK(fig != NULL, "%s", e.msg);
  if (fig) {
    const ss_panel *pb = ss_figure_panel(fig, 1);
    CHECK(pb->fixed_y && pb->ylo == 0 && pb->yhi >= 1 && pb->yhi <= 1.5,
          "|mu| axis of stable cycles %g .. %g (fixed %d): from 0, the unit line inside", pb->ylo,
          pb->yhi, pb->fixed_y);
  }
  ss_figure_free(fig);
  free(b.pt);
}

/* The series item labelled label, or NULL. */
static const item *labelled(const ss_panel *pa, const char *part) {
  for (size_t i = 0; i < pa->nitems; i++)
    if (pa->items[i].label && strstr(pa->items[i].label, part)) return &pa->items[i];
  return NULL;
}

/* plot multipliers of a cycle: the unit circle, the free ones by where they
 * lie, the locked zeros and the trivial 1 named as such, one unit of Re as
 * long as one of Im, every multiplier inside the plane. */
static void test_multipliers_orbit(const ss_params *p) {
  for (int k = 0; k < 2; k++) {
    ss_orbit orb;
    memset(&orb, 0, sizeof orb);
    orb.period = 0.16582, orb.nmult = 5, orb.n_locked = 2;
    double re[5] = {1.00003, k ? -2.5 : 0.548, -0.000384, 0, 0};
    int kind[5] = {SS_MULT_FLOW, SS_MULT_FREE, SS_MULT_FREE, SS_MULT_LOCKED, SS_MULT_LOCKED};
    for (int i = 0; i < 5; i++) orb.mult_re[i] = re[i], orb.mult_kind[i] = kind[i];
    orb.mu_max = fabs(re[1]);
    orb.stability = k ? SS_STAB_UNSTABLE : SS_STAB_STABLE;
    ss_compose_opts o = {0};
    ss_error e;
    char *cap = NULL;
    ss_figure *fig = ss_compose_multipliers(&orb, NULL, "M0=15300", p, &o, &cap, &e);
    CHECK(fig != NULL, "%s", e.msg);
    if (!fig) continue;
    const ss_panel *pa = ss_figure_panel(fig, 0);
    CHECK(pa->equal && pa->fixed_x && pa->fixed_y && pa->xlo == -pa->xhi && pa->ylo == pa->xlo &&
              pa->yhi == pa->xhi,
          "a square plane: %g..%g x %g..%g, equal %d", pa->xlo, pa->xhi, pa->ylo, pa->yhi, pa->equal);
    CHECK(pa->xhi > fabs(re[1]) && pa->xhi >= 1.2, "the plane (R = %g) holds |mu| = %g and the circle",
          pa->xhi, fabs(re[1]));
    const item *uc = labelled(pa, "unit circle"), *lk = labelled(pa, "locked: 2");
    const item *tr = labelled(pa, "trivial"), *fi = labelled(pa, k ? "grows" : "decays");
    CHECK(uc && uc->n > 100, "the unit circle is drawn");
    CHECK(lk && lk->n == 1 && lk->x[0] == 0 && lk->y[0] == 0, "the locked zeros marked at 0, named");
    CHECK(tr && tr->x[0] == re[0], "the trivial multiplier at its value");
    CHECK(fi != NULL, "the free multiplier %s named by where it lies", k ? "outside" : "inside");
    if (k == 0) CHECK(fi && fi->n == 2, "both free multipliers inside: %zu", fi ? fi->n : 0);
    CHECK((labelled(pa, k ? "decays" : "grows") != NULL) == (k == 1),
          "the other legend entry only when a multiplier lies there");
    /* the free ones drawn after the locked mark: one near 0 stays seen */
    CHECK(fi && lk && fi > lk, "free multipliers drawn over the locked mark");
    CHECK(has(cap, "2 free") && has(cap, "2 locked") && has(cap, k ? "unstable" : "stable"),
          "caption: %s", cap);
    free(cap);
    ss_figure_free(fig);
  }
}

/* plot multipliers of a branch: stable and unstable cycles told apart, the
 * plane cut at 3 with the caption naming what lies beyond. */
static void test_multipliers_branch(const ss_params *p) {
  ss_cycle_branch b;
  memset(&b, 0, sizeof b);
  b.param = ss_param_find("M0");
  b.n = 40;
  b.pt = calloc(b.n, sizeof *b.pt);
  for (size_t i = 0; i < b.n; i++) {
    double a = 0.3 + 0.12 * (double)i, th = 0.9; /* a complex pair leaving the circle */
    ss_cycle_point *q = &b.pt[i];
    q->lambda = 15000 + 50.0 * (double)i;
    q->stability = a < 1 ? SS_STAB_STABLE : SS_STAB_UNSTABLE;
    q->mult_kind[0] = SS_MULT_FLOW, q->mult_re[0] = 1;
    q->mult_kind[1] = q->mult_kind[2] = SS_MULT_FREE;
    q->mult_re[1] = q->mult_re[2] = a * cos(th);
    q->mult_im[1] = a * sin(th), q->mult_im[2] = -a * sin(th);
    q->mult_kind[3] = q->mult_kind[4] = SS_MULT_LOCKED;
  }
  ss_compose_opts o = {0};
  ss_error e;
  char *cap = NULL;
  ss_figure *fig = ss_compose_multipliers(NULL, &b, "M0=15000", p, &o, &cap, &e);
  CHECK(fig != NULL, "%s", e.msg);
  if (fig) {
    const ss_panel *pa = ss_figure_panel(fig, 0);
    CHECK(pa->xhi == 3 && pa->yhi == 3 && pa->equal, "plane cut at 3: %g", pa->xhi);
    const item *st = labelled(pa, "of a stable cycle"), *un = labelled(pa, "of an unstable cycle");
    CHECK(st && un && st->n + un->n == 80, "80 free multipliers: %zu + %zu", st ? st->n : 0,
          un ? un->n : 0);
    size_t beyond = 0;
    for (size_t i = 0; i < b.n; i++) beyond += 2 * (0.3 + 0.12 * (double)i > 3);
    char want[64];
    snprintf(want, sizeof want, "%zu multipliers beyond it", beyond);
    CHECK(beyond > 0 && has(cap, want), "caption names the %zu beyond 3: %s", beyond, cap);
  }
  free(cap);
  ss_figure_free(fig);
  free(b.pt);
}

/* A coarse output grid (11 points over 1 s): the points computed are marked
 * and the caption says the lines only join them; a fine one is a plain line. */
static void test_few_points(const ss_run *fine) {
  ss_params p;
  ss_params_default(&p);
  p.dt = 0.1;
  ss_run *r = NULL;
  ss_error e;
  CHECK(ss_simulate(&p, 1.0, NULL, &r, &e) == SS_OK && r && r->n == 11, "%s", e.msg);
  const ss_run *runs[2] = {r, fine};
  for (int k = 0; k < 2 && r; k++) {
    ss_compose_opts o = {.nseries = 1, .npanels = 1};
    o.series[0] = ss_series_find("w1");
    char *cap = NULL;
    ss_figure *fig = ss_compose_time(runs[k], &o, &cap, &e);
    CHECK(fig != NULL, "%s", e.msg);
    if (!fig) continue;
    const item *c = labelled(ss_figure_panel(fig, 0), "\u03c6\u0307");
    CHECK(c && (c->style.marker != SS_MARKER_NONE) == (k == 0), "%zu points: marker %d", runs[k]->n,
          c ? (int)c->style.marker : -1);
    CHECK(has(cap, "only 11 output points in the window (dt = 0.1 s)") == (k == 0), "caption: %s", cap);
    free(cap);
    ss_figure_free(fig);
  }
  ss_run_free(r);
}

/* A sweep of 10 000 points (built as a sweep fills them): sigma is one line
 * without a marker per point (they made a thick blob), 7 points keep theirs. */
static void test_sweep_many(void) {
  for (int k = 0; k < 2; k++) {
    size_t n = k ? 10000 : 7;
    ss_sweep_spec sp;
    ss_sweep_spec_default(&sp);
    sp.p1 = ss_param_find("M0"), sp.from1 = 14000, sp.to1 = 17000, sp.n1 = (int)n;
    ss_sweep_result r;
    memset(&r, 0, sizeof r);
    r.total = r.count = r.done = n, r.n1 = (int)n, r.n2 = 1;
    r.pts = calloc(n, sizeof *r.pts);
    for (size_t i = 0; i < n; i++) {
      ss_sweep_point *pt = &r.pts[i];
      pt->index = i, pt->i1 = (int)i, pt->done = 1, pt->n_eq = 1, pt->tracked = 0;
      pt->x1 = ss_sweep_grid_value(14000, 17000, (int)n, (int)i);
      pt->sigma = (pt->x1 - 15138.6) / 10;
      pt->eq[0] = (ss_sweep_eq){SS_EQ_FORWARD, SS_BRANCH_DESCENDING, pt->sigma < 0, 0.022,
                                pt->sigma, 47.7};
      pt->period = NAN;
    }
    ss_compose_opts o = {0};
    ss_error e;
    ss_figure *fig = ss_compose_sweep(&sp, &r, NULL, 0, NULL, -1, &o, NULL, &e);
    CHECK(fig != NULL, "%s", e.msg);
    if (fig) {
      const ss_panel *pb = ss_figure_panel(fig, 1);
      size_t marked = 0, lines = 0;
      for (size_t i = 0; i < pb->nitems; i++) {
        const item *it = &pb->items[i];
        if (it->kind != IT_SERIES) continue;
        if (it->style.marker != SS_MARKER_NONE) marked += it->n;
        if (!it->style.no_line) lines++;
      }
      CHECK(lines == 1, "%zu points: sigma as one line (%zu)", n, lines);
      CHECK(marked == (k ? 0 : n), "%zu points: %zu markers on sigma", n, marked);
    }
    ss_figure_free(fig);
    free(r.pts);
  }
}

/* A run that stays at one point (M0 = 0: both wheels stuck throughout): the
 * phase portrait marks the point, named so, instead of lines of no length
 * under legend entries for a transient and a last fifth. */
static void test_phase_still(void) {
  ss_params p;
  ss_params_default(&p);
  p.M0 = 0;
  ss_run *r = NULL;
  ss_error e;
  CHECK(ss_simulate(&p, 0.3, NULL, &r, &e) == SS_OK && r, "%s", e.msg);
  if (!r) return;
  ss_compose_opts o = {.nseries = 2};
  o.series[0] = ss_series_find("w1"), o.series[1] = ss_series_find("twist");
  ss_figure *fig = ss_compose_phase(r, NULL, NULL, &o, NULL, &e);
  CHECK(fig != NULL, "%s", e.msg);
  if (fig) {
    const ss_panel *pa = ss_figure_panel(fig, 0);
    const item *pt = labelled(pa, "the whole window at one point");
    CHECK(pt && pt->n == 1 && pt->style.marker != SS_MARKER_NONE, "the point is marked and named");
    CHECK(!labelled(pa, "transient") && !labelled(pa, "last fifth"), "no entries for lines of no length");
  }
  ss_figure_free(fig);
  ss_run_free(r);
}

/* A following sweep says the directions it computed: follow up is "up",
 * not "up and down". */
static void test_follow_dirs(void) {
  for (int k = 0; k < 2; k++) {
    ss_follow_spec sp;
    ss_follow_spec_default(&sp);
    sp.param = ss_param_find("M0"), sp.from = 15300, sp.to = 15400, sp.n = 2;
    sp.dirs = k ? SS_FOLLOW_BOTH : SS_FOLLOW_UP;
    ss_follow_point pt[4];
    memset(pt, 0, sizeof pt);
    size_t n = k ? 4 : 2;
    for (size_t i = 0; i < n; i++) {
      pt[i].dir = i < 2 ? SS_FOLLOW_UP : SS_FOLLOW_DOWN;
      pt[i].x = i % 2 ? 15400 : 15300, pt[i].done = 1;
      pt[i].a.kind = SS_ATT_CYCLE, pt[i].a.w1_min = 3.2, pt[i].a.w1_max = 4.1, pt[i].a.period = 0.166;
    }
    ss_follow_result r = {n, pt, n, 0};
    ss_compose_opts o = {0};
    ss_error e;
    char *cap = NULL;
    ss_figure *fig = ss_compose_follow(&sp, &r, &o, &cap, &e);
    CHECK(fig != NULL, "%s", e.msg);
    if (fig) {
      CHECK(has(fig->title, k ? ": up and down" : ": up") && (k || !has(fig->title, "down")),
            "title %s", fig->title);
      CHECK(has(cap, k ? "(2 points) up and down," : "(2 points) up,"), "caption %s", cap);
    }
    free(cap);
    ss_figure_free(fig);
  }
}


/* plot map of A B (issue 26): a panel per map on one axis of M0, one colour
 * scale for sigma (the larger |sigma| of both), one set of categories; each
 * panel's legend headed by its label; maps over other parameters refused. */
static void test_maps(void) {
  ss_sweep_spec sp[2];
  ss_sweep_result sw[2];
  ss_error e;
  for (int k = 0; k < 2; k++) {
    ss_sweep_spec_default(&sp[k]);
    sp[k].p1 = ss_param_find("M0"), sp[k].p2 = ss_param_find("Km");
    sp[k].from1 = 14000, sp[k].to1 = k ? 15000 : 17000, sp[k].n1 = 3;
    sp[k].from2 = -12000, sp[k].to2 = -8000, sp[k].n2 = 2, sp[k].threads = 1;
    CHECK(ss_sweep_run(&sp[k], &sw[k], &e) == SS_OK, "%s", e.msg);
  }
  ss_compose_map_in in[2] = {{&sp[0], &sw[0], NULL, NULL, NULL, 0, "A", "A: one"},
                             {&sp[1], &sw[1], NULL, NULL, NULL, 0, "B", "B: two"}};
  ss_compose_opts o = {.sigma = 1};
  char *cap = NULL;
  ss_figure *fig = ss_compose_maps(in, 2, &o, &cap, &e);
  CHECK(fig && ss_figure_npanels(fig) == 2, "two panels: %s", fig ? "" : e.msg);
  double zmax = 0;
  for (int k = 0; k < 2; k++)
    for (size_t i = 0; i < sw[k].count; i++)
      if (isfinite(sw[k].pts[i].sigma)) zmax = fmax(zmax, fabs(sw[k].pts[i].sigma));
  for (int k = 0; fig && k < 2; k++) {
    const ss_panel *pa = ss_figure_panel(fig, k);
    CHECK(pa->nitems && pa->items[0].label && strcmp(pa->items[0].label, k ? "B: two" : "A: one") == 0 &&
              pa->items[0].n == 0 && pa->items[0].style.no_line && !pa->items[0].style.marker,
          "panel %d: its legend headed by its label alone", k);
    for (size_t i = 0; i < pa->nitems; i++)
      if (pa->items[i].kind == IT_HEATMAP)
        CHECK(pa->items[i].zmax == zmax && pa->items[i].zmin == -zmax,
              "panel %d: the shared scale +-%g (has %g..%g)", k, zmax, pa->items[i].zmin,
              pa->items[i].zmax);
    /* one axis of M0: the union of both grids' cells (A's: 13250 .. 17750) */
    CHECK(pa->fixed_x && pa->xlo == 13250 && pa->xhi == 17750, "panel %d: x %g..%g", k, pa->xlo,
          pa->xhi);
  }
  CHECK(has(cap, "top A: one: Stability map over M0 = 14000..17000") &&
            has(cap, "; bottom B: two: Stability map over M0 = 14000..15000"),
        "caption: %s", cap);
  free(cap);
  ss_figure_free(fig);
  sp[1].p2 = ss_param_find("c");
  fig = ss_compose_maps(in, 2, &o, NULL, &e);
  CHECK(!fig && e.code == SS_EINVAL && has(e.msg, "same two parameters"), "other parameters: %s",
        e.msg);
  for (int k = 0; k < 2; k++) ss_sweep_result_free(&sw[k]);
}

/* plot onset of A B (issue 26): each onset's curves in its colour, a black
 * key of the curves' styles, the bands in each one's colour; onsets in other
 * parameters refused. */
static void test_onsets(const ss_params *p) {
  ss_onset_point pt[2][3];
  memset(pt, 0, sizeof pt);
  ss_onset O[2];
  memset(O, 0, sizeof O);
  for (int k = 0; k < 2; k++) {
    for (int i = 0; i < 3; i++) {
      ss_onset_point *r = &pt[k][i];
      r->x2 = -12000 + 1000 * i, r->hopf = 15000 + 100 * i + 500 * k;
      r->stick_min = r->hopf - 400, r->band = 400, r->fold = r->hopf - 900;
      r->slide_lo = r->slide_hi = NAN;
    }
    O[k].p1 = ss_param_find("M0"), O[k].p2 = ss_param_find("Km"), O[k].n = 3, O[k].pt = pt[k];
  }
  ss_compose_onset_in in[2] = {{&O[0], NULL, p, NULL, NAN, "A", "A: Kv = 1"},
                               {&O[1], NULL, p, NULL, NAN, "B", "B: Kv = 2"}};
  ss_compose_opts o = {0};
  ss_error e;
  char *cap = NULL;
  ss_figure *fig = ss_compose_onsets(in, 2, &o, &cap, &e);
  CHECK(fig != NULL, "%s", e.msg);
  if (!fig) return;
  const ss_panel *pa = ss_figure_panel(fig, 0);
  const item *ka = labelled(pa, "solid: Hopf"), *ks = labelled(pa, "dashed: lowest stable"),
             *kf = labelled(pa, "dotted: fold"), *kb = labelled(pa, "shaded: hysteresis");
  CHECK(ka && ks && kf && kb && ka->n == 0 && ks->n == 0 && kf->n == 0 &&
            ka->style.color == SS_COLOR_BLACK && ks->style.dash == SS_DASH_DASHED &&
            kf->style.dash == SS_DASH_DOTTED,
        "the key: the curves' styles in black, no data");
  for (int k = 0; k < 2; k++) {
    const item *h = labelled(pa, k ? "B: Kv = 2" : "A: Kv = 1");
    int c = ss_compose_run_color(k), nser = 0, nband = 0;
    CHECK(h && h->n == 3 && h->style.color == c && h->y[2] == pt[k][2].hopf,
          "onset %d: its Hopf points in its colour, named by its label", k);
    for (size_t i = 0; i < pa->nitems; i++) {
      const item *it = &pa->items[i];
      if (it->style.color != c || it->n != 3) continue;
      nser += it->kind == IT_SERIES, nband += it->kind == IT_BAND;
      if (it->kind == IT_SERIES && it->style.dash == SS_DASH_DASHED)
        CHECK(it->y[0] == pt[k][0].stick_min, "onset %d: the stable stick-slip dashed", k);
      if (it->kind == IT_SERIES && it->style.dash == SS_DASH_DOTTED)
        CHECK(it->y[1] == pt[k][1].fold, "onset %d: the fold dotted", k);
    }
    CHECK(nser == 3 && nband == 1, "onset %d: 3 curves and its band in its colour (%d, %d)", k,
          nser, nband);
  }
  CHECK(has(cap, "blue A: Kv = 1 (3 rows)") && has(cap, "vermillion B: Kv = 2 (3 rows)"),
        "caption: %s", cap);
  free(cap);
  ss_figure_free(fig);
  O[1].p2 = ss_param_find("c");
  fig = ss_compose_onsets(in, 2, &o, NULL, &e);
  CHECK(!fig && e.code == SS_EINVAL, "onsets over other parameters refused");
}

int main(void) {
  ss_params p;
  ss_params_default(&p);
  ss_run *r = NULL;
  ss_error e;
  CHECK(ss_simulate(&p, 1.0, NULL, &r, &e) == SS_OK && r && r->n > 50, "%s", e.msg);
  if (r) {
    test_time(r);
    test_phase(r);
    test_dense_spans(r);
    test_span_blend(r);
    test_few_points(r);
  }
  ss_run_free(r);
  test_characteristic(&p);
  test_friction(&p);
  test_sweep();
  test_map();
  test_axis_span();
  test_branch_many(&p);
  test_sweep_many();
  test_phase_still();
  test_follow_dirs();
  test_branch_mu_axis(&p);
  test_multipliers_orbit(&p);
  test_multipliers_branch(&p);
  test_maps();
  test_onsets(&p);
  return check_result("plot_compose");
}
