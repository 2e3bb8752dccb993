/* Files: the three formats, their structure, determinism, sizes without
 * clipping, and clean failures (no partial files). */
#include <cairo.h>
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include "check.h"
#include "figures.h"

static char dir[4096];

static const char *env_or(const char *name, const char *def) {
  const char *v = getenv(name);
  return v && *v ? v : def;
}

static char *slurp(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = malloc((size_t)n + 1);
  if (b && fread(b, 1, (size_t)n, f) != (size_t)n) {
    free(b);
    b = NULL;
  }
  if (b) b[n] = 0;
  fclose(f);
  *len = (size_t)n;
  return b;
}

static size_t count_sub(const char *buf, size_t len, const char *pat) {
  size_t n = 0, pl = strlen(pat);
  for (size_t i = 0; i + pl <= len; i++)
    if (memcmp(buf + i, pat, pl) == 0) n++;
  return n;
}

static const char *find(const char *hay, size_t n, const char *pat) {
  size_t pl = strlen(pat);
  for (size_t i = 0; i + pl <= n; i++)
    if (memcmp(hay + i, pat, pl) == 0) return hay + i;
  return NULL;
}

/* The PDF followed by its inflated object streams (NUL-terminated; *len set):
 * cairo 1.18 (Debian 13) keeps the page and info dictionaries in /ObjStm
 * streams, 1.16 (Debian 12) writes them as plain objects. */
static char *pdf_plain(const char *b, size_t *len) {
  size_t n = *len, cap = n + 1;
  char *out = malloc(cap);
  if (!out) return NULL;
  memcpy(out, b, n);
  for (size_t i = 0; i + 7 <= *len; i++) {
    if (memcmp(b + i, "/ObjStm", 7) != 0) continue;
    const char *st = find(b + i, *len - i, "stream");
    if (!st) break;
    st += 6;
    if (*st == '\r') st++;
    if (*st == '\n') st++;
    const char *en = find(st, (size_t)(b + *len - st), "endstream");
    if (!en) break;
    z_stream z = {0};
    if (inflateInit(&z) != Z_OK) break;
    z.next_in = (unsigned char *)(uintptr_t)st;
    z.avail_in = (unsigned)(en - st);
    int zr = Z_OK;
    while (zr == Z_OK) {
      if (cap - n < 65536) {
        char *g = realloc(out, cap *= 2);
        if (!g) break;
        out = g;
      }
      z.next_out = (unsigned char *)out + n;
      z.avail_out = (unsigned)(cap - n - 1);
      zr = inflate(&z, Z_NO_FLUSH);
      n = (size_t)((char *)z.next_out - out);
    }
    inflateEnd(&z);
    i = (size_t)(en - b);
  }
  out[n] = 0;
  *len = n;
  return out;
}

static int exists(const char *p) {
  struct stat st;
  return stat(p, &st) == 0;
}

/* Number of entries in dir whose name starts with prefix. */
static int count_prefixed(const char *d, const char *prefix) {
  DIR *dd = opendir(d);
  if (!dd) return -1;
  int n = 0;
  struct dirent *e;
  while ((e = readdir(dd)))
    if (strncmp(e->d_name, prefix, strlen(prefix)) == 0) n++;
  closedir(dd);
  return n;
}

/* A figure whose drawing is known exactly: see test_svg_structure. */
static ss_figure *simple_figure(void) {
  ss_error e = {0};
  ss_figure *f = ss_figure_new(1, &e);
  ss_panel *p = ss_figure_panel(f, 0);
  double x[3] = {0, 5, 10}, y[3] = {0, 1, 0.5};
  ss_panel_add_series(p, x, y, 3, NULL, "data");
  ss_panel_set_xlabel(p, "t");
  ss_panel_set_ylabel(p, "y");
  ss_panel_set_xrange(p, 0, 10);
  ss_panel_set_yrange(p, 0, 1);
  return f;
}

static void test_svg_structure(void) {
  char path[4200], cmd[9000];
  ss_error e = {0};
  ss_figure *f = simple_figure();
  snprintf(path, sizeof path, "%s/simple.svg", dir);
  CHECK(ss_figure_save(f, path, 640, 480, 96, &e) == SS_OK, "%s", e.msg);
  ss_figure_free(f);
  /* Drawing paths: grid, series, frame with ticks, legend fill, legend
   * outline, legend sample = 6.  Glyphs: x ticks 0 2 4 6 8 10 (7), y ticks
   * 0.0 .. 1.0 (6 x 3 = 18), "t", "y", "data" (4) = 31. */
  snprintf(cmd, sizeof cmd, "python3 '%s/tests/plot/check_svg.py' '%s' --paths 6 --glyphs 31 --images 0",
           env_or("SS_SOURCE_ROOT", "../.."), path);
  CHECK(system(cmd) == 0, "SVG structure check failed: %s", cmd);

  /* Every golden figure gives well-formed SVG; the heatmaps embed one image. */
  for (int k = 0; k < n_golden_cases; k++) {
    const golden_case *gc = &golden_cases[k];
    f = gc->build(&e);
    snprintf(path, sizeof path, "%s/%s.svg", dir, gc->name);
    CHECK(ss_figure_save(f, path, gc->width, gc->height, gc->dpi, &e) == SS_OK, "%s: %s",
          gc->name, e.msg);
    ss_figure_free(f);
    int img = strncmp(gc->name, "map", 3) == 0;
    snprintf(cmd, sizeof cmd, "python3 '%s/tests/plot/check_svg.py' '%s' --images %d",
             env_or("SS_SOURCE_ROOT", "../.."), path, img);
    CHECK(system(cmd) == 0, "SVG check failed: %s", cmd);
  }
}

static void test_pdf_png(void) {
  char path[4200];
  ss_error e = {0};
  ss_figure *f = fig_characteristic(&e);
  snprintf(path, sizeof path, "%s/char.pdf", dir);
  CHECK(ss_figure_save(f, path, 800, 600, 96, &e) == SS_OK, "%s", e.msg);
  size_t len = 0;
  char *raw = slurp(path, &len);
  CHECK(raw != NULL, "cannot read %s", path);
  if (raw) {
    CHECK(len > 1000 && memcmp(raw, "%PDF-", 5) == 0, "not a PDF: %zu bytes", len);
    CHECK(count_sub(raw, len, "%%EOF") == 1, "PDF is not complete (no %%%%EOF)");
    char *b = pdf_plain(raw, &len); /* freed below */
    free(raw);
    CHECK(b != NULL, "out of memory");
    if (b) {
      size_t pages = count_sub(b, len, "/Type /Page") - count_sub(b, len, "/Type /Pages");
      CHECK(pages == 1, "PDF has %zu pages, want 1", pages);
      CHECK(count_sub(b, len, "/CreationDate (20000101000000Z)") == 1,
            "PDF creation date is not the fixed one");
      CHECK(count_sub(b, len, "/MediaBox [ 0 0 600 450 ]") == 1,
            "PDF page is not 600 x 450 pt (800 x 600 px at 96 dpi)");
      free(b);
    }
  }
  snprintf(path, sizeof path, "%s/char.png", dir);
  CHECK(ss_figure_save(f, path, 1234, 567, 150, &e) == SS_OK, "%s", e.msg);
  cairo_surface_t *s = cairo_image_surface_create_from_png(path);
  CHECK(cairo_surface_status(s) == CAIRO_STATUS_SUCCESS, "PNG unreadable");
  CHECK(cairo_image_surface_get_width(s) == 1234 && cairo_image_surface_get_height(s) == 567,
        "PNG is %dx%d, want 1234x567", cairo_image_surface_get_width(s),
        cairo_image_surface_get_height(s));
  cairo_surface_destroy(s);
  char *b = slurp(path, &len);
  if (b) {
    /* No time or text chunks (software tags, dates). */
    CHECK(count_sub(b, len, "tIME") == 0 && count_sub(b, len, "tEXt") == 0 &&
              count_sub(b, len, "iTXt") == 0,
          "PNG carries a time or text chunk");
    free(b);
  }
  ss_figure_free(f);
}

/* Runs this test program again, as `test_plot_formats ARGS...`, in a fresh
 * process: fork, then exec at once.  A forked copy that renders can hang:
 * pango 1.56 (Debian 13) sets fontconfig up in a thread of the parent, which
 * the copy does not have.  Returns the exit status, or -1. */
static int run_child(char *const args[]) {
  pid_t pid = fork();
  if (pid == 0) {
    execv("/proc/self/exe", args);
    _exit(127);
  }
  int st = 0;
  if (pid < 0 || waitpid(pid, &st, 0) < 0) return -1;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static const char *ext3[3] = {"png", "svg", "pdf"};

/* Child of test_deterministic: renders run's three files. */
static int det_child(const char *run) {
  ss_error e = {0};
  int bad = 0;
  for (int k = 0; k < 3; k++) {
    char path[4200];
    ss_figure *f = fig_time(&e);
    snprintf(path, sizeof path, "%s/det%s.%s", dir, run, ext3[k]);
    bad |= ss_figure_save(f, path, 900, 600, 96, &e);
    ss_figure_free(f);
  }
  return bad ? 1 : 0;
}

/* Two fresh processes render the same figures: the files are identical. */
static void test_deterministic(void) {
  static const char *ext[3] = {"png", "svg", "pdf"};
  for (int run = 0; run < 2; run++) {
    char *args[] = {"test_plot_formats", "--det-child", run ? "1" : "0", NULL};
    int rc = run_child(args);
    CHECK(rc == 0, "render child %d failed (status %d)", run, rc);
  }
  for (int k = 0; k < 3; k++) {
    char a[4200], b[4200];
    snprintf(a, sizeof a, "%s/det0.%s", dir, ext[k]);
    snprintf(b, sizeof b, "%s/det1.%s", dir, ext[k]);
    size_t la = 0, lb = 0;
    char *ba = slurp(a, &la), *bb = slurp(b, &lb);
    CHECK(ba && bb && la == lb && la > 0 && memcmp(ba, bb, la) == 0,
          "%s output differs between two runs (%zu vs %zu bytes)", ext[k], la, lb);
    free(ba);
    free(bb);
  }
}

/* At every size the outermost pixels stay background (nothing runs off the
 * edge) and the middle holds a drawing. */
static void test_sizes(void) {
  static const int sz[][2] = {{640, 480}, {800, 600}, {1024, 768}, {1920, 1080}, {3000, 2000}};
  static const double dpis[] = {96, 150};
  for (int k = 0; k < n_golden_cases; k++)
    for (size_t s = 0; s < sizeof sz / sizeof sz[0]; s++)
      for (size_t d = 0; d < 2; d++) {
        if (dpis[d] == 150 && sz[s][0] < 1024) continue;
        ss_error e = {0};
        ss_figure *f = golden_cases[k].build(&e);
        int w = sz[s][0], h = sz[s][1];
        cairo_surface_t *img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
        int rc = ss_figure_render_image(f, img, dpis[d], &e);
        CHECK(rc == SS_OK, "%s at %dx%d: %s", golden_cases[k].name, w, h, e.msg);
        ss_figure_free(f);
        unsigned char *data = cairo_image_surface_get_data(img);
        int stride = cairo_image_surface_get_stride(img);
        long edge = 0, ink = 0;
        int border = 2;
        for (int y = 0; y < h; y++)
          for (int x = 0; x < w; x++) {
            uint32_t p = ((uint32_t *)(void *)(data + (size_t)y * stride))[x] & 0xffffff;
            int onedge = x < border || y < border || x >= w - border || y >= h - border;
            if (onedge && p != 0xffffff) edge++;
            if (!onedge && p != 0xffffff) ink++;
          }
        CHECK(edge == 0, "%s at %dx%d, %g dpi: %ld non-background pixels on the border",
              golden_cases[k].name, w, h, dpis[d], edge);
        CHECK(ink > (long)w * h / 200, "%s at %dx%d: almost blank (%ld pixels drawn)",
              golden_cases[k].name, w, h, ink);
        cairo_surface_destroy(img);
      }
}

/* The same figure at 96 dpi and at 288 dpi with three times the pixels is
 * the same picture: box-filter the large one down and compare.  Catches
 * anything that does not scale with the dpi (fonts, sub/superscripts, line
 * widths, margins). */
static void test_dpi_invariance(void) {
  static const char *names[] = {"characteristic", "time", "map"};
  for (int k = 0; k < n_golden_cases; k++) {
    const golden_case *gc = &golden_cases[k];
    int pick = 0;
    for (int j = 0; j < 3; j++) pick |= strcmp(gc->name, names[j]) == 0;
    if (!pick) continue;
    ss_error e = {0};
    ss_figure *f = gc->build(&e);
    int w = 640, h = 480;
    cairo_surface_t *a = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
    cairo_surface_t *b = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 3 * w, 3 * h);
    CHECK(ss_figure_render_image(f, a, 96, &e) == SS_OK, "%s", e.msg);
    CHECK(ss_figure_render_image(f, b, 288, &e) == SS_OK, "%s", e.msg);
    ss_figure_free(f);
    unsigned char *da = cairo_image_surface_get_data(a), *db = cairo_image_surface_get_data(b);
    int sa = cairo_image_surface_get_stride(a), sb = cairo_image_surface_get_stride(b);
    long bad = 0;
    for (int y = 0; y < h; y++)
      for (int x = 0; x < w; x++) {
        uint32_t pa = ((uint32_t *)(void *)(da + (size_t)y * sa))[x];
        for (int c = 0; c < 3; c++) {
          int sum = 0;
          for (int v = 0; v < 3; v++)
            for (int u = 0; u < 3; u++)
              sum += (((uint32_t *)(void *)(db + (size_t)(3 * y + v) * sb))[3 * x + u] >> (8 * c)) &
                     0xff;
          int d = abs(sum / 9 - (int)((pa >> (8 * c)) & 0xff));
          if (d > 96) {
            bad++;
            break;
          }
        }
      }
    /* Antialiasing at two resolutions differs along every edge a little;
     * a font or a margin that does not scale moves whole labels. */
    CHECK(bad < (long)w * h / 100, "%s: %ld of %d pixels differ between 96 and 288 dpi",
          gc->name, bad, w * h);
    printf("%s: 96 vs 288 dpi: %ld pixels differ by more than 96\n", gc->name, bad);
    cairo_surface_destroy(a);
    cairo_surface_destroy(b);
  }
}

/* Renders f twice, with its legend at pos and with none, and returns the
 * bounding box of the pixels that differ (the legend) in bb[4]. */
static void legend_bbox(ss_figure *f, ss_legend_pos pos, int w, int h, int bb[4], int *right_ink) {
  cairo_surface_t *a = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_surface_t *b = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  ss_error e = {0};
  ss_panel_set_legend(ss_figure_panel(f, 0), pos);
  CHECK(ss_figure_render_image(f, a, 96, &e) == SS_OK, "%s", e.msg);
  ss_panel_set_legend(ss_figure_panel(f, 0), SS_LEGEND_NONE);
  CHECK(ss_figure_render_image(f, b, 96, &e) == SS_OK, "%s", e.msg);
  unsigned char *da = cairo_image_surface_get_data(a), *db = cairo_image_surface_get_data(b);
  int st = cairo_image_surface_get_stride(a);
  bb[0] = w, bb[1] = h, bb[2] = -1, bb[3] = -1;
  *right_ink = 0;
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      uint32_t pa = ((uint32_t *)(void *)(da + (size_t)y * st))[x] & 0xffffff;
      uint32_t pb = ((uint32_t *)(void *)(db + (size_t)y * st))[x] & 0xffffff;
      if (x > w * 85 / 100 && pa != 0xffffff) *right_ink = 1;
      if (pa == pb) continue;
      if (x < bb[0]) bb[0] = x;
      if (y < bb[1]) bb[1] = y;
      if (x > bb[2]) bb[2] = x;
      if (y > bb[3]) bb[3] = y;
    }
  cairo_surface_destroy(a);
  cairo_surface_destroy(b);
}

/* The automatic legend goes to the inside corner with no data, or outside
 * the axes when every corner has data. */
static void test_legend_placement(void) {
  ss_error e = {0};
  int w = 640, h = 480, bb[4], ink;
  /* Data in three corners (NE, NW, SE) and the middle; SW is empty. */
  ss_figure *f = ss_figure_new(1, &e);
  ss_panel *p = ss_figure_panel(f, 0);
  double x[5] = {0.3, 9.7, 9.7, 5, 0.3}, y[5] = {9.7, 9.7, 0.3, 5, 9.7};
  ss_panel_add_series(p, x, y, 5, NULL, "a long legend label");
  ss_panel_set_xrange(p, 0, 10);
  ss_panel_set_yrange(p, 0, 10);
  legend_bbox(f, SS_LEGEND_AUTO, w, h, bb, &ink);
  CHECK(bb[2] >= 0 && bb[2] < w / 2 && bb[1] > h / 2, "legend not in the lower left: box %d,%d-%d,%d",
        bb[0], bb[1], bb[2], bb[3]);
  legend_bbox(f, SS_LEGEND_NE, w, h, bb, &ink);
  CHECK(bb[0] > w / 2 && bb[3] < h / 2, "SS_LEGEND_NE not upper right: box %d,%d-%d,%d", bb[0],
        bb[1], bb[2], bb[3]);
  ss_figure_free(f);

  /* Data everywhere: the legend moves outside, right of the axes. */
  f = ss_figure_new(1, &e);
  p = ss_figure_panel(f, 0);
  double sx[400], sy[400];
  for (int i = 0; i < 400; i++) sx[i] = i / 399.0, sy[i] = (i % 2) ? 1 : 0;
  ss_panel_add_series(p, sx, sy, 400, NULL, "zigzag");
  ss_panel_set_xrange(p, 0, 1);
  ss_panel_set_yrange(p, 0, 1);
  /* The frame's right edge on the middle row, scanning from the right. */
  int frame[2];
  for (int k = 0; k < 2; k++) {
    ss_panel_set_legend(p, k ? SS_LEGEND_NONE : SS_LEGEND_AUTO);
    cairo_surface_t *a = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
    CHECK(ss_figure_render_image(f, a, 96, &e) == SS_OK, "%s", e.msg);
    unsigned char *da = cairo_image_surface_get_data(a);
    int st = cairo_image_surface_get_stride(a);
    const uint32_t *row = (const uint32_t *)(const void *)(da + (size_t)(h / 2) * st);
    frame[k] = -1;
    for (int x = w - 1; x >= 0 && frame[k] < 0; x--)
      if (((row[x] >> 8) & 0xff) < 100) frame[k] = x;
    cairo_surface_destroy(a);
  }
  CHECK(frame[1] > w * 95 / 100, "without a legend the axes reach the right: frame at %d", frame[1]);
  CHECK(frame[0] > 0 && frame[0] < w * 85 / 100,
        "with data in every corner the legend goes outside: frame at %d of %d", frame[0], w);
  legend_bbox(f, SS_LEGEND_OUTSIDE, w, h, bb, &ink);
  CHECK(ink, "an outside legend draws right of the axes");
  ss_figure_free(f);
}

static void test_errors(void) {
  ss_error e = {0};
  char path[4200];
  ss_figure *f = simple_figure();

  snprintf(path, sizeof path, "%s/fig.jpg", dir);
  CHECK(ss_figure_save(f, path, 640, 480, 96, &e) == SS_EINVAL, "jpg accepted");
  CHECK(strstr(e.msg, "'.jpg'") && strstr(e.msg, ".png, .svg or .pdf"), "message: %s", e.msg);
  CHECK(!exists(path), "a .jpg file was written");
  snprintf(path, sizeof path, "%s/noext", dir);
  CHECK(ss_figure_save(f, path, 640, 480, 96, &e) == SS_EINVAL, "no extension accepted");
  CHECK(strstr(e.msg, "no extension") != NULL, "message: %s", e.msg);
  snprintf(path, sizeof path, "%s/ok.PNG", dir);
  CHECK(ss_figure_save(f, path, 640, 480, 96, &e) == SS_OK, "upper-case .PNG: %s", e.msg);
  CHECK(ss_figure_save(f, path, 10, 480, 96, &e) == SS_EINVAL, "10 px wide accepted");
  CHECK(strstr(e.msg, "10 x 480") != NULL, "message: %s", e.msg);
  CHECK(ss_figure_save(f, path, 640, 480, 5000, &e) == SS_EINVAL, "dpi 5000 accepted");

  /* A missing directory: an error naming the path, no file. */
  snprintf(path, sizeof path, "%s/no/such/dir/fig.png", dir);
  CHECK(ss_figure_save(f, path, 640, 480, 96, &e) == SS_EIO, "missing directory: %d", e.code);
  CHECK(strstr(e.msg, path) && strstr(e.msg, "No such file"), "message: %s", e.msg);
  CHECK(!exists(path), "file exists");

  /* /dev/full itself has no extension; reach it through a symlink that has
   * one: the device is written directly and ENOSPC is reported. */
  int rc = ss_figure_save(f, "/dev/full", 640, 480, 96, &e);
  CHECK(rc == SS_EINVAL, "/dev/full has no extension: %d %s", rc, e.msg);
  char link[4200];
  snprintf(link, sizeof link, "%s/full.png", dir);
  unlink(link);
  if (symlink("/dev/full", link) == 0) {
    rc = ss_figure_save(f, link, 640, 480, 96, &e);
    CHECK(rc == SS_EIO, "writing to /dev/full: rc %d", rc);
    CHECK(strstr(e.msg, "No space left") != NULL, "message: %s", e.msg);
    struct stat st;
    CHECK(stat("/dev/full", &st) == 0 && S_ISCHR(st.st_mode), "/dev/full was replaced!");
    unlink(link);
  }

  /* A write failing half-way (file size limit): error, no file, no
   * temporary left behind.  In a child, so the limit does not leak. */
  char sub[4200];
  snprintf(sub, sizeof sub, "%s/limited", dir);
  mkdir(sub, 0755);
  char keep[4300];
  snprintf(keep, sizeof keep, "%s/keep.png", sub);
  CHECK(ss_figure_save(f, keep, 640, 480, 96, &e) == SS_OK, "%s", e.msg);
  size_t klen0 = 0, klen1 = 0;
  char *k0 = slurp(keep, &klen0);
  char *args[] = {"test_plot_formats", "--limited-child", sub, keep, NULL};
  CHECK(run_child(args) == 0, "size-limited writes did not fail cleanly");
  /* the figures and their temporaries (".big.png.XXXXXX", src/base/base_atomic.c) */
  CHECK(count_prefixed(sub, "big") + count_prefixed(sub, ".big") == 0,
        "%d files or temporaries left in %s", count_prefixed(sub, "big") + count_prefixed(sub, ".big"),
        sub);

  /* The existing file survived the failed overwrite unchanged. */
  char *k1 = slurp(keep, &klen1);
  CHECK(k0 && k1 && klen0 == klen1 && memcmp(k0, k1, klen0) == 0,
        "a failed overwrite damaged %s", keep);
  CHECK(count_prefixed(sub, ".keep.png.") == 0, "temporary of keep.png left behind");
  free(k0);
  free(k1);

  /* A symlink to a regular file: the file is replaced, the link kept. */
  char target[4200];
  snprintf(target, sizeof target, "%s/target.svg", dir);
  snprintf(link, sizeof link, "%s/link.svg", dir);
  unlink(link);
  FILE *tf = fopen(target, "w");
  if (tf) fclose(tf);
  if (symlink(target, link) == 0) {
    CHECK(ss_figure_save(f, link, 640, 480, 96, &e) == SS_OK, "%s", e.msg);
    struct stat ls, ts;
    CHECK(lstat(link, &ls) == 0 && S_ISLNK(ls.st_mode), "the symlink was replaced");
    CHECK(stat(target, &ts) == 0 && ts.st_size > 1000, "the link's target was not written");
  }

  ss_figure_free(f);

  /* Build errors travel to the save. */
  f = ss_figure_new(1, &e);
  ss_panel *p = ss_figure_panel(f, 0);
  CHECK(ss_panel_set_xlabel(p, "M<sub>0 (Nm)") == SS_EINVAL, "bad markup accepted");
  CHECK(ss_panel_set_yrange(p, 2, 1) == SS_EINVAL, "inverted range accepted");
  snprintf(path, sizeof path, "%s/bad.png", dir);
  CHECK(ss_figure_save(f, path, 640, 480, 96, &e) == SS_EINVAL, "save after a bad label");
  CHECK(strstr(e.msg, "M<sub>0 (Nm)") != NULL, "first error kept: %s", e.msg);
  CHECK(!exists(path), "file written despite the error");
  ss_figure_free(f);
  CHECK(ss_figure_new(0, &e) == NULL && e.code == SS_EINVAL, "0 panels accepted");
  CHECK(ss_figure_new(9, &e) == NULL && strstr(e.msg, "not 9"), "9 panels: %s", e.msg);

  /* Too small to lay out: an error, not a garbled picture. */
  f = fig_time(&e);
  snprintf(path, sizeof path, "%s/tiny.png", dir);
  rc = ss_figure_save(f, path, 60, 40, 96, &e);
  CHECK(rc == SS_EINVAL && strstr(e.msg, "too small"), "tiny figure: %d %s", rc, e.msg);
  CHECK(!exists(path), "tiny figure written");
  ss_figure_free(f);
}

/* Empty figures, all-NaN series and single points still draw. */
static void test_degenerate(void) {
  ss_error e = {0};
  char path[4200];
  ss_figure *f = ss_figure_new(3, &e);
  double nanv[4] = {NAN, NAN, NAN, NAN}, one = 2.5;
  ss_panel_add_series(ss_figure_panel(f, 0), nanv, nanv, 4, NULL, "all NaN");
  ss_panel_add_series(ss_figure_panel(f, 1), &one, &one, 1, NULL, "one point");
  snprintf(path, sizeof path, "%s/degenerate.png", dir);
  CHECK(ss_figure_save(f, path, 640, 480, 96, &e) == SS_OK, "%s", e.msg);
  CHECK(exists(path), "not written");
  ss_figure_free(f);
}

/* Child of test_errors: with a 4 kB file-size limit every save fails
 * cleanly (SS_EIO, "File too large"), also an overwrite of keep. */
static int limited_child(const char *sub, const char *keep) {
  signal(SIGXFSZ, SIG_IGN);
  struct rlimit rl = {4096, 4096};
  setrlimit(RLIMIT_FSIZE, &rl);
  int bad = 0;
  for (int k = 0; k < 3; k++) {
    char p[4300];
    ss_error ce = {0};
    ss_figure *cf = fig_time(&ce);
    snprintf(p, sizeof p, "%s/big.%s", sub, ext3[k]);
    int r = ss_figure_save(cf, p, 900, 600, 96, &ce);
    if (r != SS_EIO || !strstr(ce.msg, "File too large")) {
      fprintf(stderr, "limited %s: rc %d, %s\n", ext3[k], r, ce.msg);
      bad = 1;
    }
    ss_figure_free(cf);
  }
  ss_error ce = {0};
  ss_figure *cf = fig_time(&ce);
  if (ss_figure_save(cf, keep, 900, 600, 96, &ce) != SS_EIO) bad = 1;
  ss_figure_free(cf);
  return bad;
}

int main(int argc, char **argv) {
  snprintf(dir, sizeof dir, "%s/tests/plot/formats-out", env_or("SS_BUILD_ROOT", "."));
  if (argc == 3 && strcmp(argv[1], "--det-child") == 0) return det_child(argv[2]);
  if (argc == 4 && strcmp(argv[1], "--limited-child") == 0) return limited_child(argv[2], argv[3]);
  char tmp[4200];
  snprintf(tmp, sizeof tmp, "%s/tests", env_or("SS_BUILD_ROOT", "."));
  mkdir(tmp, 0755);
  snprintf(tmp, sizeof tmp, "%s/tests/plot", env_or("SS_BUILD_ROOT", "."));
  mkdir(tmp, 0755);
  mkdir(dir, 0755);
  test_svg_structure();
  test_pdf_png();
  test_deterministic();
  test_errors();
  test_degenerate();
  test_sizes();
  test_dpi_invariance();
  test_legend_placement();
  return check_result("plot_formats");
}
