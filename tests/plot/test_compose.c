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
  CHECK(c1 + c2 == ns, "caption counts %zu + %zu spans, the panel has %zu", c1, c2, ns);
  CHECK(n1 == c1 && n2 == c2 && c1 > 0 && c2 > 0, "spans labelled %zu %zu", n1, n2);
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
    CHECK(count_items(pb, IT_SERIES) == 1, "sigma");
    for (size_t i = 0; i < pb->nitems; i++)
      if (pb->items[i].kind == IT_SERIES)
        CHECK(pb->items[i].n == 7 && pb->items[i].y[3] == sw.pts[3].sigma, "sigma drawn");
    CHECK(has(cap, "Sweep of M0 from 14000 to 17000 Nm (7 points): w1 of the tracked"), "%s", cap);
    CHECK(nb == 1 && has(cap, "; 1 stability boundaries marked"), "%d: %s", nb, cap);
    CHECK(!has(cap, "attractor"), "no transient: %s", cap);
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
  }
  ss_run_free(r);
  test_characteristic(&p);
  test_friction(&p);
  test_sweep();
  test_map();
  return check_result("plot_compose");
}
