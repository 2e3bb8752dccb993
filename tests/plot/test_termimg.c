/* The terminal image encoders (stickslip/termimg.h, src/plot/plot_termimg.c)
 * decoded back: the kitty and iTerm2 streams carry the PNG byte for byte
 * (their escapes parsed, base64 decoded here independently), and the sixel
 * stream, decoded by a sixel reader written here from the DEC format, gives
 * back the rendered figure's pixels to within the palette's quantisation. */
#include <cairo.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "figures.h"
#include "stickslip/termimg.h"

static int b64val(int c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

/* Decodes base64 text (no white space) into out; returns the bytes. */
static size_t unbase64(const char *t, size_t n, unsigned char *out) {
  size_t o = 0;
  uint32_t acc = 0;
  int bits = 0;
  for (size_t i = 0; i < n && t[i] != '='; i++) {
    int v = b64val(t[i]);
    if (v < 0) {
      CHECK(0, "bad base64 character %d", t[i]);
      return o;
    }
    acc = (acc << 6) | (uint32_t)v;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out[o++] = (unsigned char)(acc >> bits);
    }
  }
  return o;
}

static void test_base64(void) {
  const char *in[] = {"", "f", "fo", "foo", "foob", "fooba", "foobar"};
  const char *want[] = {"", "Zg==", "Zm8=", "Zm9v", "Zm9vYg==", "Zm9vYmE=", "Zm9vYmFy"};
  for (int i = 0; i < 7; i++) { /* RFC 4648's test vectors */
    ss_sbuf b = SS_SBUF_INIT;
    ss_base64((const unsigned char *)in[i], strlen(in[i]), &b);
    CHECK(strcmp(ss_sb_str(&b), want[i]) == 0, "base64(%s) = %s", in[i], ss_sb_str(&b));
    ss_sb_free(&b);
  }
}

/* kitty: every chunk an APC "ESC _ G keys ; payload ESC \", m=1 but the
 * last, payloads of at most 4096 bytes, the keys on the first only. */
static void test_kitty(const unsigned char *png, size_t len) {
  ss_sbuf b = SS_SBUF_INIT;
  ss_termimg_kitty(png, len, 80, 24, &b);
  const char *p = ss_sb_str(&b);
  char *payload = malloc(b.len + 1);
  size_t pl = 0;
  int chunks = 0, last_more = 1;
  while (*p) {
    CHECK(strncmp(p, "\033_G", 3) == 0, "chunk %d does not start with ESC _ G", chunks);
    const char *semi = strchr(p, ';'), *end = strstr(p, "\033\\");
    CHECK(semi && end && semi < end, "chunk %d malformed", chunks);
    if (!semi || !end) break;
    char keys[128];
    snprintf(keys, sizeof keys, "%.*s", (int)(semi - p - 3), p + 3);
    if (chunks == 0)
      CHECK(strstr(keys, "a=T") && strstr(keys, "f=100") && strstr(keys, "c=80") &&
                strstr(keys, "r=24") && strstr(keys, "q=2"), "first keys %s", keys);
    else
      CHECK(strncmp(keys, "m=", 2) == 0 && strlen(keys) == 3, "continuation keys %s", keys);
    last_more = strstr(keys, "m=1") != NULL;
    size_t n = (size_t)(end - semi - 1);
    CHECK(n <= 4096, "chunk of %zu bytes", n);
    memcpy(payload + pl, semi + 1, n);
    pl += n;
    chunks++;
    p = end + 2;
    if (!last_more) CHECK(*p == 0, "data after the last chunk");
  }
  CHECK(!last_more, "the last chunk has m=1");
  unsigned char *dec = malloc(pl);
  size_t dn = unbase64(payload, pl, dec);
  CHECK(dn == len && memcmp(dec, png, len) == 0, "kitty carries %zu bytes, the PNG %zu", dn, len);
  printf("kitty: %d chunks, %zu bytes of base64\n", chunks, pl);
  free(dec);
  free(payload);
  ss_sb_free(&b);
}

static void test_iterm(const unsigned char *png, size_t len) {
  ss_sbuf b = SS_SBUF_INIT;
  ss_termimg_iterm(png, len, 640, 400, &b);
  const char *p = ss_sb_str(&b);
  char head[128];
  snprintf(head, sizeof head, "\033]1337;File=inline=1;size=%zu;width=640px;height=400px;", len);
  CHECK(strncmp(p, head, strlen(head)) == 0, "iTerm2 header %.60s", p + 1);
  const char *colon = strchr(p, ':');
  CHECK(colon && p[b.len - 1] == '\a', "iTerm2 ends with BEL");
  if (colon) {
    unsigned char *dec = malloc(b.len);
    size_t dn = unbase64(colon + 1, (size_t)(p + b.len - 1 - colon - 1), dec);
    CHECK(dn == len && memcmp(dec, png, len) == 0, "iTerm2 carries %zu bytes, the PNG %zu", dn,
          len);
    free(dec);
  }
  ss_sb_free(&b);
}

/* A sixel reader: DCS P1;P2;P3 q, raster attributes, colour definitions
 * #i;2;r;g;b (percent), #i selects, '?'..'~' sixels, !n repeat, $ back to
 * the band's start, - next band, ST ends.  Pixels painted as 0x00RRGGBB. */
static int sixel_decode(const char *p, int w, int h, uint32_t *img) {
  if (strncmp(p, "\033P", 2) != 0) return -1;
  p += 2;
  while (*p && *p != 'q') p++;
  if (*p++ != 'q') return -1;
  uint32_t pal[256] = {0};
  int cur = 0, x = 0, y = 0;
  for (int i = 0; i < w * h; i++) img[i] = 0xdeadbeu; /* never painted */
  while (*p && !(p[0] == '\033' && p[1] == '\\')) {
    if (*p == '"') { /* raster: "Pan;Pad;Ph;Pv */
      int a, b2, pw, ph;
      if (sscanf(p + 1, "%d;%d;%d;%d", &a, &b2, &pw, &ph) != 4 || pw != w || ph != h) return -2;
      p++;
      while (*p == ';' || (*p >= '0' && *p <= '9')) p++;
    } else if (*p == '#') {
      int n[5], k = 0;
      p++;
      while (k < 5) {
        n[k] = 0;
        while (*p >= '0' && *p <= '9') n[k] = 10 * n[k] + (*p++ - '0');
        k++;
        if (*p != ';') break;
        p++;
      }
      if (k == 5 && n[1] == 2) {
        int r = (n[2] * 255 + 50) / 100, g = (n[3] * 255 + 50) / 100, b3 = (n[4] * 255 + 50) / 100;
        pal[n[0] & 255] = (uint32_t)(r << 16 | g << 8 | b3);
      } else if (k == 1) {
        cur = n[0] & 255;
      } else {
        return -3;
      }
    } else if (*p == '$') {
      x = 0, p++;
    } else if (*p == '-') {
      x = 0, y += 6, p++;
    } else if (*p == '!' || (*p >= '?' && *p <= '~')) {
      int rep = 1;
      if (*p == '!') {
        rep = 0;
        p++;
        while (*p >= '0' && *p <= '9') rep = 10 * rep + (*p++ - '0');
      }
      int bits = *p++ - '?';
      for (int r = 0; r < rep; r++, x++)
        for (int dy = 0; dy < 6; dy++)
          if ((bits >> dy & 1) && x < w && y + dy < h) img[(y + dy) * w + x] = pal[cur];
    } else {
      return -4;
    }
  }
  return *p ? 0 : -5;
}

static void test_sixel(const golden_case *gc) {
  ss_error e = {0};
  ss_figure *fig = gc->build(&e);
  CHECK(fig != NULL, "%s: %s", gc->name, e.msg);
  if (!fig) return;
  int w = gc->width, h = gc->height;
  cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  CHECK(ss_figure_render_image(fig, s, gc->dpi, &e) == SS_OK, "%s", e.msg);
  cairo_surface_flush(s);
  const unsigned char *px = cairo_image_surface_get_data(s);
  int stride = cairo_image_surface_get_stride(s);
  ss_sbuf b = SS_SBUF_INIT;
  CHECK(ss_termimg_sixel(px, w, h, stride, 256, &b, &e) == SS_OK, "%s", e.msg);
  uint32_t *img = malloc(sizeof *img * (size_t)w * (size_t)h);
  int rc = sixel_decode(ss_sb_str(&b), w, h, img);
  CHECK(rc == 0, "%s: sixel stream malformed (%d)", gc->name, rc);
  double sum = 0;
  int worst = 0;
  long unpainted = 0, off = 0;
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      uint32_t v;
      memcpy(&v, px + (size_t)y * (size_t)stride + 4 * (size_t)x, 4);
      uint32_t d = img[y * w + x];
      if (d == 0xdeadbeu) {
        unpainted++;
        continue;
      }
      for (int c = 0; c < 3; c++) {
        int a = (int)(v >> (8 * c) & 255), q = (int)(d >> (8 * c) & 255);
        int err = abs(a - q);
        sum += err;
        if (err > worst) worst = err;
        off += err > 24;
      }
    }
  double mean = sum / (3.0 * w * h);
  printf("sixel %s: %zu bytes for %d x %d, mean channel error %.3f, max %d, %ld channels "
         "off by more than 24\n", gc->name, b.len, w, h, mean, worst, off);
  CHECK(unpainted == 0, "%s: %ld pixels not painted", gc->name, unpainted);
  CHECK(mean < 1.0, "%s: mean channel error %.3f", gc->name, mean);
  CHECK(off < 0.002 * 3 * w * h, "%s: %ld channels off by more than 24", gc->name, off);
  /* and not the trivial stream: the figure's line colours are there */
  CHECK(b.len > (size_t)(w * h) / 50, "%s: a sixel stream of %zu bytes", gc->name, b.len);
  free(img);
  ss_sb_free(&b);
  cairo_surface_destroy(s);
  ss_figure_free(fig);
}

/* ss_figure_termimg: the same streams as the encoders of the figure's PNG
 * (kitty, iTerm2) and of its rendered pixels (sixel), byte for byte; a bad
 * protocol or size appends nothing. */
static void test_figure_termimg(const golden_case *gc) {
  ss_error e = {0};
  ss_figure *fig = gc->build(&e);
  if (!fig) return;
  int w = gc->width, h = gc->height;
  unsigned char *png = NULL;
  size_t len = 0;
  CHECK(ss_figure_encode(fig, "png", w, h, gc->dpi, &png, &len, &e) == SS_OK, "%s", e.msg);
  ss_sbuf want = SS_SBUF_INIT, got = SS_SBUF_INIT;
  ss_termimg_kitty(png, len, 0, 0, &want);
  CHECK(ss_figure_termimg(fig, SS_TERMIMG_KITTY, w, h, gc->dpi, 0, 0, 0, &got, &e) == SS_OK &&
            strcmp(ss_sb_str(&got), ss_sb_str(&want)) == 0,
        "%s: kitty of the figure is kitty of its PNG", gc->name);
  ss_sb_free(&want), ss_sb_free(&got);
  ss_termimg_iterm(png, len, w, h, &want);
  CHECK(ss_figure_termimg(fig, SS_TERMIMG_ITERM, w, h, gc->dpi, 0, 0, 0, &got, &e) == SS_OK &&
            strcmp(ss_sb_str(&got), ss_sb_str(&want)) == 0,
        "%s: iTerm2 of the figure is iTerm2 of its PNG", gc->name);
  ss_sb_free(&want), ss_sb_free(&got);
  cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  CHECK(ss_figure_render_image(fig, s, gc->dpi, &e) == SS_OK, "%s", e.msg);
  cairo_surface_flush(s);
  CHECK(ss_termimg_sixel(cairo_image_surface_get_data(s), w, h, cairo_image_surface_get_stride(s),
                         64, &want, &e) == SS_OK, "%s", e.msg);
  CHECK(ss_figure_termimg(fig, SS_TERMIMG_SIXEL, w, h, gc->dpi, 0, 0, 64, &got, &e) == SS_OK &&
            strcmp(ss_sb_str(&got), ss_sb_str(&want)) == 0,
        "%s: sixel of the figure is sixel of its pixels (64 colours)", gc->name);
  ss_sb_free(&want), ss_sb_free(&got);
  CHECK(ss_figure_termimg(fig, 7, w, h, gc->dpi, 0, 0, 0, &got, &e) == SS_EINVAL && got.len == 0,
        "an unknown protocol: SS_EINVAL, nothing");
  CHECK(ss_figure_termimg(fig, SS_TERMIMG_SIXEL, 8, h, gc->dpi, 0, 0, 0, &got, &e) == SS_EINVAL &&
            got.len == 0 && strstr(e.msg, "out of range"),
        "a width of 8 px: SS_EINVAL (%s), nothing", e.msg);
  ss_sb_free(&got);
  cairo_surface_destroy(s);
  free(png);
  ss_figure_free(fig);
}

int main(void) {
  test_base64();
  ss_error e = {0};
  for (int i = 0; i < n_golden_cases; i++) {
    const golden_case *gc = &golden_cases[i];
    if (strcmp(gc->name, "time") != 0 && strcmp(gc->name, "map") != 0 &&
        strcmp(gc->name, "characteristic") != 0)
      continue;
    ss_figure *fig = gc->build(&e);
    unsigned char *png = NULL;
    size_t len = 0;
    CHECK(fig && ss_figure_encode(fig, "png", gc->width, gc->height, gc->dpi, &png, &len, &e) ==
                     SS_OK, "%s", e.msg);
    if (png) {
      test_kitty(png, len);
      test_iterm(png, len);
    }
    free(png);
    ss_figure_free(fig);
    test_sixel(gc);
    test_figure_termimg(gc);
  }
  return check_result("termimg");
}
