/* Golden images: every figure kind rendered from fixed data and compared with
 * the PNG stored in tests/plot/golden/.
 *
 * Tolerance: a pixel differs when any of R, G, B differs by more than
 * CHANNEL_TOL (of 255); the test fails when more than PIXEL_FRACTION of the
 * pixels differ (antialiasing noise from another cairo/FreeType stays well
 * below that; a moved label or line does not).  On failure the actual image
 * and a diff image (differing pixels red over a faded golden) are written to
 * $SS_BUILD_ROOT/tests/plot/golden-out/ and their paths printed.
 *
 * Text is laid out by pango, whose glyph positions move by a fraction of a
 * pixel between minor versions (1.50 on Debian 12, 1.56 on Debian 13): more
 * than the tolerance, though nothing moved that a reader would see.  So a
 * pango version may have its own set in golden/pango-MAJOR.MINOR/, used when
 * that directory exists; golden/ itself is the set for every other version.
 *
 * SS_UPDATE_GOLDENS=1 rewrites the stored goldens (of the set in use)
 * instead of comparing. */
#include <cairo.h>
#include <pango/pangocairo.h>
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "figures.h"

#define CHANNEL_TOL 24
#define PIXEL_FRACTION 0.001

static const char *env_or(const char *name, const char *def) {
  const char *v = getenv(name);
  return v && *v ? v : def;
}

static int copy_file(const char *from, const char *to) {
  FILE *a = fopen(from, "rb"), *b = a ? fopen(to, "wb") : NULL;
  if (!a || !b) {
    if (a) fclose(a);
    return -1;
  }
  char buf[65536];
  size_t n;
  int rc = 0;
  while ((n = fread(buf, 1, sizeof buf, a)) > 0)
    if (fwrite(buf, 1, n, b) != n) rc = -1;
  fclose(a);
  if (fclose(b) != 0) rc = -1;
  return rc;
}

static uint32_t px(cairo_surface_t *s, int x, int y) {
  unsigned char *d = cairo_image_surface_get_data(s);
  int stride = cairo_image_surface_get_stride(s);
  return ((uint32_t *)(void *)(d + (size_t)y * stride))[x];
}

/* Compares; returns the number of differing pixels (or -1 on a size
 * mismatch) and writes a diff image to diff_path when any differ. */
static long compare(cairo_surface_t *got, cairo_surface_t *want, const char *diff_path,
                    int *maxdiff) {
  int w = cairo_image_surface_get_width(got), h = cairo_image_surface_get_height(got);
  if (w != cairo_image_surface_get_width(want) || h != cairo_image_surface_get_height(want))
    return -1;
  cairo_surface_flush(got);
  cairo_surface_flush(want);
  cairo_surface_t *diff = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  unsigned char *dd = cairo_image_surface_get_data(diff);
  int ds = cairo_image_surface_get_stride(diff);
  long bad = 0;
  *maxdiff = 0;
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      uint32_t a = px(got, x, y), b = px(want, x, y);
      int m = 0;
      for (int c = 0; c < 3; c++) {
        int d = abs((int)((a >> (8 * c)) & 0xff) - (int)((b >> (8 * c)) & 0xff));
        if (d > m) m = d;
      }
      if (m > *maxdiff) *maxdiff = m;
      uint32_t *o = (uint32_t *)(void *)(dd + (size_t)y * ds) + x;
      if (m > CHANNEL_TOL) {
        bad++;
        *o = 0xffff0000u;
      } else {
        uint32_t g = ((b & 0xff) + ((b >> 8) & 0xff) + ((b >> 16) & 0xff)) / 3;
        g = 180 + g * 75 / 255;
        *o = 0xff000000u | g << 16 | g << 8 | g;
      }
    }
  cairo_surface_mark_dirty(diff);
  if (bad) cairo_surface_write_to_png(diff, diff_path);
  cairo_surface_destroy(diff);
  return bad;
}

/* The goldens are drawn in DejaVu Sans; any fallback font fails them all,
 * so say so plainly first. */
static void check_font(void) {
  PangoFontMap *fm = pango_cairo_font_map_get_default();
  PangoContext *ctx = pango_font_map_create_context(fm);
  PangoFontDescription *d = pango_font_description_from_string("DejaVu Sans 10");
  PangoFont *font = pango_font_map_load_font(fm, ctx, d);
  const char *fam = "(none)";
  PangoFontDescription *got = font ? pango_font_describe(font) : NULL;
  if (got && pango_font_description_get_family(got)) fam = pango_font_description_get_family(got);
  CHECK(strcmp(fam, "DejaVu Sans") == 0,
        "font 'DejaVu Sans' resolves to '%s': install fonts-dejavu-core", fam);
  if (got) pango_font_description_free(got);
  if (font) g_object_unref(font);
  pango_font_description_free(d);
  g_object_unref(ctx);
}

int main(void) {
  check_font();
  const char *src = env_or("SS_SOURCE_ROOT", "../..");
  const char *bld = env_or("SS_BUILD_ROOT", ".");
  int update = strcmp(env_or("SS_UPDATE_GOLDENS", "0"), "1") == 0;
  char outdir[4096];
  snprintf(outdir, sizeof outdir, "%s/tests/plot/golden-out", bld);
  char tmp[4096];
  snprintf(tmp, sizeof tmp, "%s/tests", bld);
  mkdir(tmp, 0755);
  snprintf(tmp, sizeof tmp, "%s/tests/plot", bld);
  mkdir(tmp, 0755);
  mkdir(outdir, 0755);
  char set[4200];
  struct stat st;
  snprintf(set, sizeof set, "%s/tests/plot/golden/pango-%d.%d", src, PANGO_VERSION_MAJOR,
           PANGO_VERSION_MINOR);
  if (stat(set, &st) != 0 || !S_ISDIR(st.st_mode))
    snprintf(set, sizeof set, "%s/tests/plot/golden", src);
  printf("goldens: %s (pango %s)\n", set, pango_version_string());

  for (int k = 0; k < n_golden_cases; k++) {
    const golden_case *gc = &golden_cases[k];
    ss_error err = {0};
    ss_figure *fig = gc->build(&err);
    CHECK(fig != NULL, "%s: build failed: %s", gc->name, err.msg);
    if (!fig) continue;
    char actual[4200], golden[8500], diff[4200];
    snprintf(actual, sizeof actual, "%s/%s-actual.png", outdir, gc->name);
    snprintf(golden, sizeof golden, "%s/%s.png", set, gc->name);
    snprintf(diff, sizeof diff, "%s/%s-diff.png", outdir, gc->name);
    int rc = ss_figure_save(fig, actual, gc->width, gc->height, gc->dpi, &err);
    ss_figure_free(fig);
    CHECK(rc == SS_OK, "%s: save failed: %s", gc->name, err.msg);
    if (rc) continue;
    if (update) {
      int c = copy_file(actual, golden);
      CHECK(c == 0, "%s: cannot write golden %s: %s", gc->name, golden, strerror(errno));
      printf("updated %s\n", golden);
      continue;
    }
    unlink(diff); /* no stale diff from an earlier failing run */
    cairo_surface_t *got = cairo_image_surface_create_from_png(actual);
    cairo_surface_t *want = cairo_image_surface_create_from_png(golden);
    CHECK(cairo_surface_status(want) == CAIRO_STATUS_SUCCESS,
          "%s: no readable golden %s (%s); create it with SS_UPDATE_GOLDENS=1 (see "
          "tests/plot/README.md)",
          gc->name, golden, cairo_status_to_string(cairo_surface_status(want)));
    CHECK(cairo_surface_status(got) == CAIRO_STATUS_SUCCESS, "%s: cannot read back %s",
          gc->name, actual);
    if (cairo_surface_status(want) == CAIRO_STATUS_SUCCESS &&
        cairo_surface_status(got) == CAIRO_STATUS_SUCCESS) {
      int maxd = 0;
      long bad = compare(got, want, diff, &maxd);
      long total = (long)gc->width * gc->height;
      long allowed = (long)(PIXEL_FRACTION * total);
      CHECK(bad >= 0, "%s: size %dx%d differs from the golden's %dx%d", gc->name,
            cairo_image_surface_get_width(got), cairo_image_surface_get_height(got),
            cairo_image_surface_get_width(want), cairo_image_surface_get_height(want));
      CHECK(bad <= allowed,
            "%s: %ld of %ld pixels differ by more than %d per channel (allowed %ld); "
            "actual %s, diff %s",
            gc->name, bad, total, CHANNEL_TOL, allowed, actual, diff);
      printf("%s: %ld pixels over tolerance (allowed %ld), max channel difference %d\n",
             gc->name, bad, allowed, maxd);
    }
    cairo_surface_destroy(got);
    cairo_surface_destroy(want);
  }
  return check_result("plot_golden");
}
