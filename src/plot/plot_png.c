/* A fast PNG writer for RGB24 cairo images.
 *
 * cairo_surface_write_to_png compresses with zlib's default level, which
 * takes longer than drawing a whole figure.  Plots are mostly flat colour,
 * so rows filtered with PNG's Sub or Up filter are mostly zeros, and zlib's
 * run-length strategy at level 1 compresses them nearly as well, several
 * times faster.  Output is deterministic: IHDR, pHYs (the dpi), one IDAT,
 * IEND; no time or text chunks. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#include "plot_impl.h"

static void be32(unsigned char *p, uint32_t v) {
  p[0] = (unsigned char)(v >> 24), p[1] = (unsigned char)(v >> 16);
  p[2] = (unsigned char)(v >> 8), p[3] = (unsigned char)v;
}

static cairo_status_t chunk(cairo_write_func_t wr, void *cl, const char *type,
                            const unsigned char *data, size_t n) {
  unsigned char hdr[8], crc[4];
  be32(hdr, (uint32_t)n);
  memcpy(hdr + 4, type, 4);
  uLong c = crc32(0L, hdr + 4, 4);
  if (n) c = crc32(c, data, (uInt)n);
  be32(crc, (uint32_t)c);
  cairo_status_t st = wr(cl, hdr, 8);
  if (!st && n) st = wr(cl, data, (unsigned)n);
  if (!st) st = wr(cl, crc, 4);
  return st;
}

/* The zlib stream of the filtered rows: level 1, run-length matches only. */
static int compress_rows(const unsigned char *raw, size_t n, unsigned char **out, size_t *outn) {
  z_stream z;
  memset(&z, 0, sizeof z);
  if (deflateInit2(&z, 1, Z_DEFLATED, 15, 8, Z_RLE) != Z_OK) return -1;
  size_t cap = deflateBound(&z, (uLong)n);
  unsigned char *buf = malloc(cap);
  if (!buf) {
    deflateEnd(&z);
    return -1;
  }
  z.next_in = (Bytef *)raw;
  z.avail_in = (uInt)n;
  z.next_out = buf;
  z.avail_out = (uInt)cap;
  int rc = deflate(&z, Z_FINISH);
  *outn = z.total_out;
  deflateEnd(&z);
  if (rc != Z_STREAM_END) {
    free(buf);
    return -1;
  }
  *out = buf;
  return 0;
}

cairo_status_t ssi_png_write(cairo_surface_t *img, double dpi, cairo_write_func_t wr, void *cl) {
  cairo_surface_flush(img);
  int w = cairo_image_surface_get_width(img), h = cairo_image_surface_get_height(img);
  int stride = cairo_image_surface_get_stride(img);
  const unsigned char *data = cairo_image_surface_get_data(img);
  size_t rowlen = 1 + 3 * (size_t)w;
  size_t n = rowlen * (size_t)h;
  unsigned char *raw = malloc(n), *rgb = malloc(2 * 3 * (size_t)w);
  if (!raw || !rgb) {
    free(raw), free(rgb);
    return CAIRO_STATUS_NO_MEMORY;
  }
  /* Unpack rows to RGB and filter them: Up for all rows but the first. */
  unsigned char *cur = rgb, *prev = rgb + 3 * (size_t)w;
  for (int y = 0; y < h; y++) {
    const uint32_t *src = (const uint32_t *)(const void *)(data + (size_t)y * stride);
    for (int x = 0; x < w; x++) {
      uint32_t p = src[x];
      cur[3 * x] = (unsigned char)(p >> 16);
      cur[3 * x + 1] = (unsigned char)(p >> 8);
      cur[3 * x + 2] = (unsigned char)p;
    }
    unsigned char *out = raw + (size_t)y * rowlen;
    size_t m = 3 * (size_t)w;
    if (y == 0) {
      out[0] = 1; /* Sub */
      for (size_t i = 0; i < m; i++) out[1 + i] = (unsigned char)(cur[i] - (i >= 3 ? cur[i - 3] : 0));
    } else {
      out[0] = 2; /* Up: flat areas, horizontal and vertical lines all give runs */
      /* Bytewise cur - prev, eight lanes at a time without borrows. */
      const uint64_t H = 0x8080808080808080ull;
      size_t i = 0;
      for (; i + 8 <= m; i += 8) {
        uint64_t a, b;
        memcpy(&a, cur + i, 8);
        memcpy(&b, prev + i, 8);
        uint64_t d = ((a | H) - (b & ~H)) ^ ((a ^ ~b) & H);
        memcpy(out + 1 + i, &d, 8);
      }
      for (; i < m; i++) out[1 + i] = (unsigned char)(cur[i] - prev[i]);
    }
    unsigned char *t = cur;
    cur = prev;
    prev = t;
  }
  unsigned char *zdata = NULL;
  size_t zn = 0;
  int zrc = compress_rows(raw, n, &zdata, &zn);
  free(raw), free(rgb);
  if (zrc) return CAIRO_STATUS_NO_MEMORY;

  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  unsigned char ihdr[13], phys[9];
  be32(ihdr, (uint32_t)w);
  be32(ihdr + 4, (uint32_t)h);
  ihdr[8] = 8;  /* bit depth */
  ihdr[9] = 2;  /* truecolour RGB */
  ihdr[10] = ihdr[11] = ihdr[12] = 0;
  uint32_t ppm = (uint32_t)(dpi / 0.0254 + 0.5);
  be32(phys, ppm);
  be32(phys + 4, ppm);
  phys[8] = 1; /* metres */
  cairo_status_t st = wr(cl, sig, 8);
  if (!st) st = chunk(wr, cl, "IHDR", ihdr, 13);
  if (!st) st = chunk(wr, cl, "pHYs", phys, 9);
  if (!st) st = chunk(wr, cl, "IDAT", zdata, zn);
  if (!st) st = chunk(wr, cl, "IEND", NULL, 0);
  free(zdata);
  return st;
}
