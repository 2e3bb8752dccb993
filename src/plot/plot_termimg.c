/* The terminal image protocols' encoders (stickslip/termimg.h): kitty and
 * iTerm2 carry the PNG in base64; sixel carries palette-indexed pixels. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cairo.h>

#include "plot_impl.h"
#include "stickslip/termimg.h"

void ss_base64(const unsigned char *d, size_t n, ss_sbuf *out) {
  static const char tab[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  char quad[5] = {0};
  for (size_t i = 0; i < n; i += 3) {
    uint32_t v = (uint32_t)d[i] << 16;
    if (i + 1 < n) v |= (uint32_t)d[i + 1] << 8;
    if (i + 2 < n) v |= d[i + 2];
    quad[0] = tab[(v >> 18) & 63];
    quad[1] = tab[(v >> 12) & 63];
    quad[2] = i + 1 < n ? tab[(v >> 6) & 63] : '=';
    quad[3] = i + 2 < n ? tab[v & 63] : '=';
    ss_sb_printf(out, "%s", quad);
  }
}

/* kitty: payloads of at most 4096 base64 bytes per escape (the protocol's
 * limit), the keys on the first, m=1 on all but the last. */
#define KITTY_CHUNK 4096

void ss_termimg_kitty(const unsigned char *png, size_t len, int cols, int rows, ss_sbuf *out) {
  ss_sbuf b = SS_SBUF_INIT;
  ss_base64(png, len, &b);
  const char *p = ss_sb_str(&b);
  size_t n = b.len, off = 0;
  int first = 1;
  do {
    size_t k = n - off > KITTY_CHUNK ? KITTY_CHUNK : n - off;
    int more = off + k < n;
    if (first) {
      ss_sb_printf(out, "\033_Ga=T,f=100,q=2");
      if (cols > 0) ss_sb_printf(out, ",c=%d", cols);
      if (rows > 0) ss_sb_printf(out, ",r=%d", rows);
      ss_sb_printf(out, ",m=%d;", more);
    } else {
      ss_sb_printf(out, "\033_Gm=%d;", more);
    }
    ss_sb_printf(out, "%.*s\033\\", (int)k, p + off);
    off += k;
    first = 0;
  } while (off < n);
  ss_sb_free(&b);
}

void ss_termimg_iterm(const unsigned char *png, size_t len, int w, int h, ss_sbuf *out) {
  ss_sb_printf(out, "\033]1337;File=inline=1;size=%zu;width=%dpx;height=%dpx;"
               "preserveAspectRatio=1:", len, w, h);
  ss_base64(png, len, out);
  ss_sb_printf(out, "\a");
}

/* ---- sixel ------------------------------------------------------------------- */

/* Colours are binned to 5 bits a channel for the popularity count and the
 * nearest-colour look-up (32768 bins, each mapped once). */
#define BIN_BITS 5
#define NBINS (1 << (3 * BIN_BITS))

static uint32_t px_at(const unsigned char *pixels, int stride, int x, int y) {
  uint32_t v;
  memcpy(&v, pixels + (size_t)y * (size_t)stride + 4 * (size_t)x, 4);
  return v & 0xffffffu;
}
static int bin_of(uint32_t v) {
  int r = (v >> 16) & 255, g = (v >> 8) & 255, b = v & 255;
  return ((r >> 3) << 10) | ((g >> 3) << 5) | (b >> 3);
}

typedef struct bin_stat {
  long count;
  double r, g, b; /* sums */
} bin_stat;


/* The ncol most frequent bins, each as the mean colour of its pixels. */
static int pick_palette(bin_stat *st, int ncol, double pal[][3]) {
  int n = 0;
  char *taken = calloc(NBINS, 1);
  if (!taken) return -1;
  for (; n < ncol; n++) {
    long best = 0;
    int bi = -1;
    for (int i = 0; i < NBINS; i++)
      if (!taken[i] && st[i].count > best) best = st[i].count, bi = i;
    if (bi < 0) break;
    taken[bi] = 1;
    pal[n][0] = st[bi].r / (double)st[bi].count;
    pal[n][1] = st[bi].g / (double)st[bi].count;
    pal[n][2] = st[bi].b / (double)st[bi].count;
  }
  free(taken);
  return n;
}

static int nearest(double pal[][3], int n, double r, double g, double b) {
  int best = 0;
  double bd = 1e30;
  for (int k = 0; k < n; k++) {
    double dr = pal[k][0] - r, dg = pal[k][1] - g, db = pal[k][2] - b;
    double d = 2 * dr * dr + 4 * dg * dg + 3 * db * db; /* a perceptual weighting */
    if (d < bd) bd = d, best = k;
  }
  return best;
}

/* A run of count sixels of character c: "!count c" when it is shorter. */
static void put_run(ss_sbuf *out, int c, int count) {
  if (count >= 4) ss_sb_printf(out, "!%d%c", count, c);
  else
    for (int i = 0; i < count; i++) ss_sb_printf(out, "%c", c);
}

int ss_termimg_sixel(const unsigned char *pixels, int w, int h, int stride, int colors,
                     ss_sbuf *out, ss_error *err) {
  int ncol = colors >= 2 && colors <= 256 ? colors : 256;
  bin_stat *st = calloc(NBINS, sizeof *st);
  short *map = malloc(NBINS * sizeof *map);
  unsigned char *idx = malloc((size_t)w * (size_t)h);
  double(*pal)[3] = malloc(256 * sizeof *pal);
  if (!st || !map || !idx || !pal) {
    free(st), free(map), free(idx), free(pal);
    return ss_error_set(err, SS_ENOMEM, "out of memory for a %d x %d sixel image", w, h);
  }
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      uint32_t v = px_at(pixels, stride, x, y);
      bin_stat *b = &st[bin_of(v)];
      b->count++;
      b->r += (v >> 16) & 255, b->g += (v >> 8) & 255, b->b += v & 255;
    }
  int n = pick_palette(st, ncol, pal);
  if (n < 1) n = 1, pal[0][0] = pal[0][1] = pal[0][2] = 255;
  for (int i = 0; i < NBINS; i++) map[i] = -1;
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      uint32_t v = px_at(pixels, stride, x, y);
      int bi = bin_of(v);
      if (map[bi] < 0)
        map[bi] = (short)nearest(pal, n, st[bi].r / (double)st[bi].count,
                                 st[bi].g / (double)st[bi].count, st[bi].b / (double)st[bi].count);
      idx[(size_t)y * (size_t)w + (size_t)x] = (unsigned char)map[bi];
    }
  /* DCS q with 1:1 pixels (P2 = 1: pixels not painted keep the background),
   * the raster size, the palette in percent */
  ss_sb_printf(out, "\033P0;1;0q\"1;1;%d;%d", w, h);
  for (int k = 0; k < n; k++)
    ss_sb_printf(out, "#%d;2;%d;%d;%d", k, (int)(pal[k][0] * 100 / 255 + 0.5),
                 (int)(pal[k][1] * 100 / 255 + 0.5), (int)(pal[k][2] * 100 / 255 + 0.5));
  char used[256];
  for (int y0 = 0; y0 < h; y0 += 6) {
    memset(used, 0, sizeof used);
    int rows = h - y0 < 6 ? h - y0 : 6;
    for (int dy = 0; dy < rows; dy++)
      for (int x = 0; x < w; x++) used[idx[(size_t)(y0 + dy) * (size_t)w + (size_t)x]] = 1;
    int first = 1;
    for (int k = 0; k < n; k++) {
      if (!used[k]) continue;
      if (!first) ss_sb_printf(out, "$");
      first = 0;
      ss_sb_printf(out, "#%d", k);
      int run_c = -1, run_n = 0;
      for (int x = 0; x < w; x++) {
        int bits = 0;
        for (int dy = 0; dy < rows; dy++)
          if (idx[(size_t)(y0 + dy) * (size_t)w + (size_t)x] == k) bits |= 1 << dy;
        int c = 63 + bits;
        if (c == run_c) {
          run_n++;
        } else {
          if (run_n) put_run(out, run_c, run_n);
          run_c = c, run_n = 1;
        }
      }
      /* a trailing run of empty sixels ('?') need not be sent */
      if (run_n && run_c != 63) put_run(out, run_c, run_n);
    }
    ss_sb_printf(out, "-");
  }
  ss_sb_printf(out, "\033\\");
  free(st), free(map), free(idx), free(pal);
  return SS_OK;
}

/* ---- A figure in the terminal ------------------------------------------------ */

int ss_figure_termimg(ss_figure *fig, int proto, int w, int h, double dpi, int cols, int rows,
                      int colors, ss_sbuf *out, ss_error *err) {
  if (proto == SS_TERMIMG_KITTY || proto == SS_TERMIMG_ITERM) {
    unsigned char *png = NULL;
    size_t len = 0;
    int rc = ss_figure_encode(fig, "png", w, h, dpi, &png, &len, err);
    if (rc) return rc;
    if (proto == SS_TERMIMG_KITTY) ss_termimg_kitty(png, len, cols, rows, out);
    else ss_termimg_iterm(png, len, w, h, out);
    free(png);
    return SS_OK;
  }
  if (proto != SS_TERMIMG_SIXEL)
    return ss_error_set(err, SS_EINVAL, "unknown terminal image protocol %d", proto);
  cairo_surface_t *s;
  int rc = ssi_render_pixels(fig, w, h, dpi, &s, err);
  if (rc) return rc;
  rc = ss_termimg_sixel(cairo_image_surface_get_data(s), w, h, cairo_image_surface_get_stride(s),
                        colors, out, err);
  cairo_surface_destroy(s);
  return rc;
}
