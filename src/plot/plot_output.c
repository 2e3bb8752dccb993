/* Writing figures: PNG, SVG or PDF by extension, to a temporary file that is
 * renamed into place (ss_atomic_open, src/base/base_atomic.c), so a file is
 * complete or absent. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cairo-pdf.h>
#include <cairo-svg.h>

#include "plot_impl.h"

/* A fixed date for the PDF Info dictionary: cairo would otherwise stamp the
 * current time, and identical figures must give identical files. */
#define FIXED_PDF_DATE "2000-01-01T00:00:00Z"

typedef struct sink {
  int fd;     /* -1: into the memory buffer below */
  int err_no; /* first write errno, 0 = none */
  unsigned char *buf;
  size_t len, cap;
} sink;

static cairo_status_t write_cb(void *closure, const unsigned char *data, unsigned int len) {
  sink *s = closure;
  if (s->err_no) return CAIRO_STATUS_WRITE_ERROR;
  if (s->fd < 0) {
    if (s->len + len > s->cap) {
      size_t cap = s->cap ? s->cap : 65536;
      while (cap < s->len + len) cap *= 2;
      unsigned char *nb = realloc(s->buf, cap);
      if (!nb) {
        s->err_no = ENOMEM;
        return CAIRO_STATUS_WRITE_ERROR;
      }
      s->buf = nb;
      s->cap = cap;
    }
    memcpy(s->buf + s->len, data, len);
    s->len += len;
    return CAIRO_STATUS_SUCCESS;
  }
  while (len > 0) {
    ssize_t w = write(s->fd, data, len);
    if (w < 0) {
      if (errno == EINTR) continue;
      s->err_no = errno;
      return CAIRO_STATUS_WRITE_ERROR;
    }
    data += w;
    len -= (unsigned)w;
  }
  return CAIRO_STATUS_SUCCESS;
}

enum { FMT_PNG, FMT_SVG, FMT_PDF };

/* The pixel cap of a PNG (plot.h). */
static int png_size_ok(int fmt, int w, int h, ss_error *err) {
  if (fmt != FMT_PNG || (long)w * h <= SS_PNG_MAX_PIXELS) return SS_OK;
  return ss_error_set(err, SS_EINVAL,
                      "a %d x %d px PNG is %.0f million pixels: the limit is %ld million (e.g. "
                      "8000x5000); use a smaller size, or .svg or .pdf for a large page",
                      w, h, (double)w * h / 1e6, SS_PNG_MAX_PIXELS / 1000000);
}

static int format_of(const char *path, int *fmt, ss_error *err) {
  const char *slash = strrchr(path, '/');
  const char *base = slash ? slash + 1 : path;
  const char *dot = strrchr(base, '.');
  if (dot && strcasecmp(dot, ".png") == 0) *fmt = FMT_PNG;
  else if (dot && strcasecmp(dot, ".svg") == 0) *fmt = FMT_SVG;
  else if (dot && strcasecmp(dot, ".pdf") == 0) *fmt = FMT_PDF;
  else if (dot && dot != base)
    return ss_error_set(err, SS_EINVAL,
                        "'%s': unknown figure format '%s'; use .png, .svg or .pdf", path, dot);
  else
    return ss_error_set(err, SS_EINVAL,
                        "'%s' has no extension; name the format with .png, .svg or .pdf", path);
  return SS_OK;
}

/* Renders fig in format fmt to the sink (a descriptor or memory). */
static int render_to_sink(ss_figure *fig, int fmt, sink *sk, int wpx, int hpx, double dpi,
                          ss_error *err) {
  sink s = *sk;
  double ppt = dpi / 72.0;
  double wpt = wpx / ppt, hpt = hpx / ppt;
  cairo_surface_t *surf;
  if (fmt == FMT_PNG) {
    surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, wpx, hpx);
  } else if (fmt == FMT_SVG) {
    surf = cairo_svg_surface_create_for_stream(write_cb, &s, wpt, hpt);
    if (cairo_surface_status(surf) == CAIRO_STATUS_SUCCESS)
      cairo_svg_surface_set_document_unit(surf, CAIRO_SVG_UNIT_PT);
  } else {
    surf = cairo_pdf_surface_create_for_stream(write_cb, &s, wpt, hpt);
    if (cairo_surface_status(surf) == CAIRO_STATUS_SUCCESS) {
      cairo_pdf_surface_set_metadata(surf, CAIRO_PDF_METADATA_CREATE_DATE, FIXED_PDF_DATE);
      cairo_pdf_surface_set_metadata(surf, CAIRO_PDF_METADATA_MOD_DATE, FIXED_PDF_DATE);
      cairo_pdf_surface_set_metadata(surf, CAIRO_PDF_METADATA_CREATOR, "stickslip");
    }
  }
  if (cairo_surface_status(surf) != CAIRO_STATUS_SUCCESS) {
    int rc = ss_error_set(err, SS_ENOMEM, "cannot create a %d x %d drawing surface: %s", wpx, hpx,
                          cairo_status_to_string(cairo_surface_status(surf)));
    cairo_surface_destroy(surf);
    return rc;
  }
  cairo_t *cr = cairo_create(surf);
  if (fmt == FMT_PNG) cairo_scale(cr, ppt, ppt);
  int rc = ssi_render(fig, cr, wpt, hpt, ppt, err);
  cairo_destroy(cr);
  if (!rc && ssi_stopped(fig))
    rc = ss_error_set(err, SS_EINTR, "interrupted: the figure was not written");
  if (!rc && fmt == FMT_PNG) {
    cairo_status_t st = ssi_png_write(surf, dpi, write_cb, &s);
    if (st != CAIRO_STATUS_SUCCESS && !s.err_no)
      rc = ss_error_set(err, SS_EIO, "PNG encoding failed: %s", cairo_status_to_string(st));
  }
  cairo_surface_finish(surf);
  /* a Ctrl-C while the file was being encoded: the figure is not kept (the
   * caller's atomic write drops the temporary file) */
  if (!rc && ssi_stopped(fig))
    rc = ss_error_set(err, SS_EINTR, "interrupted: the figure was not written");
  if (!rc && cairo_surface_status(surf) != CAIRO_STATUS_SUCCESS && !s.err_no)
    rc = ss_error_set(err, SS_EIO, "writing the figure failed: %s",
                      cairo_status_to_string(cairo_surface_status(surf)));
  cairo_surface_destroy(surf);
  if (!rc && s.err_no)
    rc = s.err_no == ENOMEM && s.fd < 0
             ? ss_error_set(err, SS_ENOMEM, "out of memory encoding the figure")
             : ss_error_set(err, SS_EIO, "write error: %s", strerror(s.err_no));
  *sk = s;
  return rc;
}

static int render_to_fd(ss_figure *fig, int fmt, int fd, int wpx, int hpx, double dpi,
                        ss_error *err) {
  sink s = {.fd = fd};
  return render_to_sink(fig, fmt, &s, wpx, hpx, dpi, err);
}

/* The checks of a render shared by save and encode: the size, the dpi (0:
 * 96, set in *dpi), the figure's first drawing error, the PNG's pixel cap. */
static int render_args_ok(const ss_figure *fig, int fmt, int width_px, int height_px, double *dpi,
                          ss_error *err) {
  if (width_px < 16 || width_px > 20000 || height_px < 16 || height_px > 20000)
    return ss_error_set(err, SS_EINVAL, "figure size %d x %d px is out of range: use 16 to 20000",
                        width_px, height_px);
  if (*dpi == 0) *dpi = 96;
  if (!(*dpi >= 10 && *dpi <= 2400))
    return ss_error_set(err, SS_EINVAL, "dpi %g is out of range: use 10 to 2400 (0 = 96)", *dpi);
  if (fig->first_err.code) {
    if (err) *err = fig->first_err;
    return fig->first_err.code;
  }
  return png_size_ok(fmt, width_px, height_px, err);
}

int ss_figure_save(ss_figure *fig, const char *path, int width_px, int height_px, double dpi,
                   ss_error *err) {
  if (!fig) return ss_error_set(err, SS_EINVAL, "no figure to save");
  if (!path || !*path) return ss_error_set(err, SS_EINVAL, "empty file name for the figure");
  int fmt = FMT_PNG;
  int rc = format_of(path, &fmt, err);
  if (rc) return rc;
  if ((rc = render_args_ok(fig, fmt, width_px, height_px, &dpi, err))) return rc;

  ss_atomic a;
  if ((rc = ss_atomic_open(&a, path, err))) {
    struct stat st; /* the system refused the file: a device to open, or a new file */
    int exists = stat(a.path, &st) == 0, dev = exists && !S_ISREG(st.st_mode);
    if (a.err_no)
      ss_error_set(err, SS_EIO, "cannot %s '%s': %s", dev ? "open" : exists ? "write" : "create",
                   a.path, strerror(a.err_no));
    return rc;
  }
  rc = render_to_fd(fig, fmt, a.fd, width_px, height_px, dpi, err);
  if (rc) {
    ss_atomic_abort(&a);
    if (rc == SS_EIO && strncmp(err ? err->msg : "", "cannot", 6) != 0) {
      char m[sizeof err->msg];
      snprintf(m, sizeof m, "%s", err->msg);
      ss_error_set(err, SS_EIO, "cannot write '%s': %s", a.path, m);
    }
    return rc;
  }
  return ss_atomic_commit(&a, err);
}

int ss_figure_encode(ss_figure *fig, const char *format, int width_px, int height_px,
                     double dpi, unsigned char **data, size_t *len, ss_error *err) {
  if (data) *data = NULL;
  if (len) *len = 0;
  if (!fig || !format || !data || !len)
    return ss_error_set(err, SS_EINVAL, "encode needs a figure, a format and an output");
  int fmt;
  if (strcasecmp(format, "png") == 0) fmt = FMT_PNG;
  else if (strcasecmp(format, "svg") == 0) fmt = FMT_SVG;
  else if (strcasecmp(format, "pdf") == 0) fmt = FMT_PDF;
  else
    return ss_error_set(err, SS_EINVAL, "unknown figure format '%s'; use png, svg or pdf", format);
  int rc = render_args_ok(fig, fmt, width_px, height_px, &dpi, err);
  if (rc) return rc;
  sink s = {.fd = -1};
  rc = render_to_sink(fig, fmt, &s, width_px, height_px, dpi, err);
  if (rc) {
    free(s.buf);
    return rc;
  }
  *data = s.buf;
  *len = s.len;
  return SS_OK;
}

int ss_figure_render_image(ss_figure *fig, void *surface, double dpi, ss_error *err) {
  cairo_surface_t *s = surface;
  if (!fig || !s || cairo_surface_get_type(s) != CAIRO_SURFACE_TYPE_IMAGE)
    return ss_error_set(err, SS_EINVAL, "render_image needs a figure and a cairo image surface");
  if (dpi == 0) dpi = 96;
  if (!(dpi >= 10 && dpi <= 2400))
    return ss_error_set(err, SS_EINVAL, "dpi %g is out of range: use 10 to 2400 (0 = 96)", dpi);
  double ppt = dpi / 72.0;
  int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  cairo_t *cr = cairo_create(s);
  cairo_scale(cr, ppt, ppt);
  int rc = ssi_render(fig, cr, w / ppt, h / ppt, ppt, err);
  cairo_destroy(cr);
  cairo_surface_flush(s);
  return rc;
}

int ssi_render_pixels(ss_figure *fig, int w, int h, double dpi, cairo_surface_t **out,
                      ss_error *err) {
  *out = NULL;
  if (!fig) return ss_error_set(err, SS_EINVAL, "no figure to render");
  int rc = render_args_ok(fig, FMT_PNG, w, h, &dpi, err);
  if (rc) return rc;
  cairo_surface_t *surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  if (cairo_surface_status(surf) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surf);
    return ss_error_set(err, SS_ENOMEM, "cannot create a %d x %d drawing surface", w, h);
  }
  double ppt = dpi / 72.0;
  cairo_t *cr = cairo_create(surf);
  cairo_scale(cr, ppt, ppt);
  rc = ssi_render(fig, cr, w / ppt, h / ppt, ppt, err);
  cairo_destroy(cr);
  cairo_surface_flush(surf);
  if (!rc && ssi_stopped(fig)) rc = ss_error_set(err, SS_EINTR, "interrupted: the figure was not drawn");
  if (rc) {
    cairo_surface_destroy(surf);
    return rc;
  }
  *out = surf;
  return SS_OK;
}
