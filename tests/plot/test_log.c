/* Log axes (ss_panel_set_log): the ticks at whole decades or, within a
 * decade, at the values' own ticks; the items' coordinates become their logs
 * (a value <= 0 breaks a line, a reference line at 0 goes); refused for a
 * panel a log axis would misdraw; the figure renders. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "plot_impl.h" /* ssi_log_ticks and the panel's items: not the public API */
#include "ticktest.h"

static void labels(double lo, double hi, int maxt, const char *want) {
  ss_ticks t;
  tick_labels(ssi_log_ticks, "log ticks ", lo, hi, maxt, want, &t);
}

int main(void) {
  labels(-2, 3, 8, "0.01 0.1 1 10 100 1000");
  labels(0, 6, 4, "1 100 10\u2074 10\u2076");
  labels(-6, -4, 8, "10\u207b\u2076 10\u207b\u2075 10\u207b\u2074");
  /* within a decade: 14000 .. 20000 at the values' ticks, placed at their logs */
  ss_ticks t;
  ssi_log_ticks(log10(14000), log10(20000), 8, &t);
  CHECK(t.n >= 3 && strcmp(t.factor, "\u00d710\u00b3") == 0, "sub-decade: %d ticks, factor '%s'",
        t.n, t.factor);
  for (int i = 0; i < t.n; i++) {
    double v = pow(10, t.value[i]) / 1000;
    CHECK(fabs(v - round(v)) < 1e-9, "sub-decade tick %g is a whole thousand", v * 1000);
  }

  ss_error e;
  ss_figure *fig = ss_figure_new(1, &e);
  ss_panel *p = ss_figure_panel(fig, 0);
  double x[] = {1, 2, 3, 4}, y[] = {10, -1, 1000, 0.1};
  ss_panel_add_series(p, x, y, 4, NULL, "y");
  ss_style st = {0};
  ss_panel_add_hline(p, 0, &st, NULL, NULL);
  ss_panel_add_hline(p, 100, &st, NULL, NULL);
  CHECK(ss_panel_set_log(p, 1, &e) == SS_OK, "log y: %s", e.msg);
  CHECK(p->nitems == 2, "the hline at 0 goes, the one at 100 stays: %zu items", p->nitems);
  CHECK_NEAR(p->items[0].y[0], 1, 1e-15);
  CHECK(isnan(p->items[0].y[1]), "-1 breaks the line: %g", p->items[0].y[1]);
  CHECK_NEAR(p->items[0].y[3], -1, 1e-15);
  CHECK_NEAR(p->items[1].y0, 2, 1e-15);
  CHECK_NEAR(p->items[0].x[2], 3, 0); /* x untouched */
  CHECK(ss_panel_set_yrange(p, 0.01, 1e4) == SS_OK && fabs(p->ylo + 2) < 1e-12 &&
            fabs(p->yhi - 4) < 1e-12,
        "a range in the data's units: [%g, %g] in logs", p->ylo, p->yhi);
  unsigned char *png = NULL;
  size_t len = 0;
  CHECK(ss_figure_encode(fig, "png", 300, 200, 96, &png, &len, &e) == SS_OK && len > 100,
        "renders: %s", e.msg);
  free(png);
  ss_figure_free(fig);

  fig = ss_figure_new(1, &e);
  p = ss_figure_panel(fig, 0);
  ss_panel_add_series(p, x, y, 4, NULL, NULL);
  ss_panel_add_slope_line(p, 1, 0, NULL, NULL);
  CHECK(ss_panel_set_log(p, 0, &e) == SS_EINVAL && strstr(e.msg, "would bend"),
        "log x refused with a slope line: %s", e.msg);
  ss_figure_free(fig);

  fig = ss_figure_new(1, &e);
  p = ss_figure_panel(fig, 0);
  double neg[] = {-1, -2, 0, -3};
  ss_panel_add_series(p, x, neg, 4, NULL, NULL);
  CHECK(ss_panel_set_log(p, 1, &e) == SS_EINVAL && strstr(e.msg, "positive values"),
        "log y without a positive value refused: %s", e.msg);
  ss_figure_free(fig);
  return check_result("plot_log");
}
