/* Layout regression: a fixed x range whose last tick label overhangs the
 * right end by a little more each time the box is narrowed once took more
 * than the three layout tries the renderer allowed, and the figure came out
 * empty with a success status.  Every such figure must now have its axes
 * drawn: dark pixels on the frame's left edge and along its bottom. */
#include <cairo.h>
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "stickslip/plot.h"

static int dark(cairo_surface_t *img, int x, int y) {
  const unsigned char *d = cairo_image_surface_get_data(img);
  int stride = cairo_image_surface_get_stride(img);
  unsigned px = *(const unsigned *)(const void *)(d + (size_t)y * stride + 4 * (size_t)x);
  return ((px >> 16) & 255) < 128 && ((px >> 8) & 255) < 128 && (px & 255) < 128;
}

/* Counts columns of the middle row and rows of the middle column that hold a
 * dark pixel: the frame crosses both. */
static int frame_crossings(cairo_surface_t *img) {
  int w = cairo_image_surface_get_width(img), h = cairo_image_surface_get_height(img), n = 0;
  for (int x = 0; x < w; x++) n += dark(img, x, h / 2);
  for (int y = 0; y < h; y++) n += dark(img, w / 2, y);
  return n;
}

/* Rows of the image holding a pixel of palette blue (#0072B2). */
static int blue_rows(cairo_surface_t *img) {
  const unsigned char *d = cairo_image_surface_get_data(img);
  int stride = cairo_image_surface_get_stride(img), n = 0;
  int w = cairo_image_surface_get_width(img), h = cairo_image_surface_get_height(img);
  for (int y = 0; y < h; y++) {
    int hit = 0;
    for (int x = 0; x < w && !hit; x++) {
      unsigned px = *(const unsigned *)(const void *)(d + (size_t)y * stride + 4 * (size_t)x);
      int r = (px >> 16) & 255, g = (px >> 8) & 255, b = px & 255;
      hit = r < 40 && abs(g - 0x72) < 30 && abs(b - 0xB2) < 30;
    }
    n += hit;
  }
  return n;
}

/* A scatter (markers, no line) with many points in one pixel column, as an
 * orbit diagram's maxima at one parameter value: every point is drawn (the
 * column decimation of lines kept only the first, lowest, highest and last
 * of each column: two blobs at the ends of 10 000 points). */
static void scatter_whole(void) {
  ss_error e;
  ss_figure *fig = ss_figure_new(1, &e);
  ss_panel *p = ss_figure_panel(fig, 0);
  enum { NX = 50, NY = 200 };
  static double x[NX * NY], y[NX * NY];
  for (int i = 0; i < NX; i++)
    for (int k = 0; k < NY; k++) /* in time order: not sorted in y */
      x[i * NY + k] = i, y[i * NY + k] = (double)((k * 37) % NY);
  ss_style st = {.color = SS_COLOR_BLUE, .marker = SS_MARKER_CIRCLE, .marker_size = 1.5, .no_line = 1};
  ss_panel_add_series(p, x, y, NX * NY, &st, NULL);
  ss_panel_set_legend(p, SS_LEGEND_NONE);
  cairo_surface_t *img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 900, 600);
  CHECK(ss_figure_render_image(fig, img, 96, &e) == SS_OK, "scatter: %s", e.msg);
  int n = blue_rows(img);
  /* the box is about 500 px high: the 200 values of each column cover it */
  CHECK(n > 350, "a scatter of %d x %d points covers %d pixel rows", NX, NY, n);
  cairo_surface_destroy(img);
  ss_figure_free(fig);
}

/* The bounding box of the palette-blue pixels. */
static void blue_bbox(cairo_surface_t *img, int *x0, int *x1, int *y0, int *y1) {
  const unsigned char *d = cairo_image_surface_get_data(img);
  int stride = cairo_image_surface_get_stride(img);
  int w = cairo_image_surface_get_width(img), h = cairo_image_surface_get_height(img);
  *x0 = w, *x1 = -1, *y0 = h, *y1 = -1;
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      unsigned px = *(const unsigned *)(const void *)(d + (size_t)y * stride + 4 * (size_t)x);
      int r = (px >> 16) & 255, g = (px >> 8) & 255, b = px & 255;
      if (r < 40 && abs(g - 0x72) < 30 && abs(b - 0xB2) < 30) {
        if (x < *x0) *x0 = x;
        if (x > *x1) *x1 = x;
        if (y < *y0) *y0 = y;
        if (y > *y1) *y1 = y;
      }
    }
}

/* An equal-aspect panel (the complex plane of plot multipliers): the unit
 * circle comes out round on a wide page and on a tall one. */
static void equal_aspect(void) {
  int sizes[2][2] = {{1200, 700}, {600, 1000}};
  for (int k = 0; k < 2; k++) {
    ss_error e;
    ss_figure *fig = ss_figure_new(1, &e);
    ss_panel *p = ss_figure_panel(fig, 0);
    double cx[361], cy[361];
    for (int i = 0; i < 361; i++) cx[i] = cos(i * M_PI / 180), cy[i] = sin(i * M_PI / 180);
    ss_style st = {.color = SS_COLOR_BLUE, .width = 1.5};
    ss_panel_add_series(p, cx, cy, 361, &st, "unit circle");
    ss_panel_set_xrange(p, -1.5, 1.5);
    ss_panel_set_yrange(p, -1.5, 1.5);
    ss_panel_set_equal_aspect(p, 1);
    ss_panel_set_legend(p, SS_LEGEND_OUTSIDE);
    ss_panel_set_xlabel(p, "Re");
    ss_panel_set_ylabel(p, "Im");
    cairo_surface_t *img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, sizes[k][0], sizes[k][1]);
    CHECK(ss_figure_render_image(fig, img, 96, &e) == SS_OK, "equal aspect: %s", e.msg);
    int x0, x1, y0, y1;
    blue_bbox(img, &x0, &x1, &y0, &y1);
    /* the legend's sample line is blue too: only the circle is taller than a line */
    int w = x1 - x0, h = y1 - y0;
    CHECK(h > 100, "%d x %d: the circle is drawn (%d px high)", sizes[k][0], sizes[k][1], h);
    cairo_surface_destroy(img);
    ss_panel_set_legend(p, SS_LEGEND_NONE);
    img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, sizes[k][0], sizes[k][1]);
    CHECK(ss_figure_render_image(fig, img, 96, &e) == SS_OK, "equal aspect: %s", e.msg);
    blue_bbox(img, &x0, &x1, &y0, &y1);
    w = x1 - x0, h = y1 - y0;
    CHECK(abs(w - h) <= 2, "%d x %d page: the unit circle is %d x %d px", sizes[k][0], sizes[k][1], w, h);
    cairo_surface_destroy(img);
    ss_figure_free(fig);
  }
}

int main(void) {
  scatter_whole();
  equal_aspect();
  double lo[] = {9.58, 9.61, 3.15, 0.0, 123.4};
  double hi[] = {10.06, 10.04, 3.65, 1.03, 127.9};
  for (size_t k = 0; k < sizeof lo / sizeof lo[0]; k++) {
    ss_error e;
    ss_figure *fig = ss_figure_new(1, &e);
    ss_panel *p = ss_figure_panel(fig, 0);
    double x[50], y[50];
    for (int i = 0; i < 50; i++) x[i] = lo[k] + (hi[k] - lo[k]) * i / 49.0, y[i] = sin(i / 7.0);
    ss_style st = {0};
    ss_panel_add_series(p, x, y, 50, &st, NULL);
    ss_panel_set_xrange(p, lo[k], hi[k]);
    ss_panel_set_legend(p, SS_LEGEND_NONE);
    ss_panel_set_xlabel(p, "x (rad/s)");
    ss_panel_set_ylabel(p, "y");
    cairo_surface_t *img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1200, 800);
    int rc = ss_figure_render_image(fig, img, 150, &e);
    CHECK(rc == SS_OK, "range %g..%g: %s", lo[k], hi[k], e.msg);
    int n = frame_crossings(img);
    CHECK(n >= 4, "range %g..%g: the figure is empty (%d dark crossings)", lo[k], hi[k], n);
    cairo_surface_destroy(img);
    ss_figure_free(fig);
  }
  return check_result("layout");
}
