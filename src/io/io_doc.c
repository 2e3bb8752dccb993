/* A writer of Markdown and HTML at once (io.h): headings, paragraphs,
 * tables and figures (embedded in the HTML), the report's document. */
#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "stickslip/io.h"

void ss_doc_init(ss_doc *d, FILE *md, FILE *html, const char *md_path) {
  memset(d, 0, sizeof *d);
  d->md = md, d->html = html;
  const char *slash = strrchr(md_path, '/');
  if (slash) {
    char dir[4096];
    snprintf(dir, sizeof dir, "%.*s", (int)(slash - md_path), md_path);
    if (!realpath(*dir ? dir : "/", d->dir)) snprintf(d->dir, sizeof d->dir, "%s", dir);
  } else if (!getcwd(d->dir, sizeof d->dir)) {
    snprintf(d->dir, sizeof d->dir, ".");
  }
}

/* Writes text to the HTML file with &, <, > escaped; pango/HTML <sub> and
 * <sup> tags are kept when keep_tags. */
static void html_text(FILE *f, const char *t, int keep_tags) {
  for (; *t; t++) {
    if (keep_tags && (!strncmp(t, "<sub>", 5) || !strncmp(t, "</sub>", 6) ||
                      !strncmp(t, "<sup>", 5) || !strncmp(t, "</sup>", 6))) {
      const char *e = strchr(t, '>');
      fwrite(t, 1, (size_t)(e - t + 1), f);
      t = e;
    } else if (*t == '&') {
      fputs("&amp;", f);
    } else if (*t == '<') {
      fputs("&lt;", f);
    } else if (*t == '>') {
      fputs("&gt;", f);
    } else {
      fputc(*t, f);
    }
  }
}

/* Markdown text: sub/sup tags dropped ("M<sub>0</sub>" -> "M0"), table
 * pipes escaped. */
static void md_text(FILE *f, const char *t) {
  for (; *t; t++) {
    if (!strncmp(t, "<sub>", 5) || !strncmp(t, "</sub>", 6) || !strncmp(t, "<sup>", 5) ||
        !strncmp(t, "</sup>", 6)) {
      t = strchr(t, '>');
    } else if (*t == '|') {
      fputs("\\|", f);
    } else {
      fputc(*t, f);
    }
  }
}

void ss_doc_h(ss_doc *d, int level, const char *text) {
  fprintf(d->md, "\n%.*s ", level, "######");
  md_text(d->md, text);
  fputs("\n\n", d->md);
  fprintf(d->html, "<h%d>", level);
  html_text(d->html, text, 1);
  fprintf(d->html, "</h%d>\n", level);
}

void ss_doc_p(ss_doc *d, const char *fmt, ...) {
  char buf[4096];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  md_text(d->md, buf);
  fputs("\n\n", d->md);
  fputs("<p>", d->html);
  html_text(d->html, buf, 1);
  fputs("</p>\n", d->html);
}

void ss_doc_row(ss_doc *d, int n, const char *const *cells, int head) {
  fputs("|", d->md);
  for (int i = 0; i < n; i++) {
    fputc(' ', d->md);
    md_text(d->md, cells[i] ? cells[i] : "");
    fputs(" |", d->md);
  }
  fputs("\n", d->md);
  if (head) {
    fputs("|", d->md);
    for (int i = 0; i < n; i++) fputs(" --- |", d->md);
    fputs("\n", d->md);
    fputs("<table>\n<tr>", d->html);
  } else {
    fputs("<tr>", d->html);
  }
  for (int i = 0; i < n; i++) {
    fputs(head ? "<th>" : "<td>", d->html);
    html_text(d->html, cells[i] ? cells[i] : "", 1);
    fputs(head ? "</th>" : "</td>", d->html);
  }
  fputs("</tr>\n", d->html);
}

void ss_doc_table_end(ss_doc *d) {
  fputs("\n", d->md);
  fputs("</table>\n", d->html);
}

/* Variadic convenience: ss_doc_rowv(d, head, n, "a", "b", ...). */
void ss_doc_rowv(ss_doc *d, int head, int n, ...) {
  const char *cells[16];
  va_list ap;
  va_start(ap, n);
  for (int i = 0; i < n && i < 16; i++) cells[i] = va_arg(ap, const char *);
  va_end(ap);
  ss_doc_row(d, n, cells, head);
}

static const char b64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

static void base64(FILE *f, const unsigned char *p, size_t n) {
  for (size_t i = 0; i < n; i += 3) {
    unsigned v = (unsigned)p[i] << 16;
    if (i + 1 < n) v |= (unsigned)p[i + 1] << 8;
    if (i + 2 < n) v |= p[i + 2];
    fputc(b64[(v >> 18) & 63], f);
    fputc(b64[(v >> 12) & 63], f);
    fputc(i + 1 < n ? b64[(v >> 6) & 63] : '=', f);
    fputc(i + 2 < n ? b64[v & 63] : '=', f);
  }
}

static unsigned char *slurp(const char *path, size_t *n) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 1 << 16, len = 0;
  unsigned char *buf = malloc(cap);
  while (buf) {
    size_t got = fread(buf + len, 1, cap - len, f);
    len += got;
    if (len < cap) break;
    unsigned char *nb = realloc(buf, cap *= 2);
    if (!nb) {
      free(buf);
      buf = NULL;
    }
    buf = nb;
  }
  fclose(f);
  *n = len;
  return buf;
}

/* Path of target relative to directory dir (both absolute). */
static void relpath(const char *dir, const char *target, char *out, size_t size) {
  size_t common = 0, i = 0;
  while (dir[i] && target[i] && dir[i] == target[i]) {
    if (dir[i] == '/') common = i + 1;
    i++;
  }
  if (!dir[i] && (target[i] == '/' || !target[i])) common = i + (target[i] == '/');
  out[0] = 0;
  for (const char *p = dir + common; *p;) {
    strncat(out, "../", size - strlen(out) - 1);
    const char *s = strchr(p, '/');
    if (!s) break;
    p = s + 1;
  }
  strncat(out, target + common, size - strlen(out) - 1);
}

/* Writes len bytes to path atomically (base.h); SS_OK, or SS_EIO with
 * errno set. */
static int write_file(const char *path, const unsigned char *data, size_t len) {
  ss_atomic a;
  ss_error err;
  if (ss_atomic_open(&a, path, &err)) return errno = a.err_no ? a.err_no : EIO, SS_EIO;
  for (size_t done = 0; done < len;) {
    ssize_t k = write(a.fd, data + done, len - done);
    if (k < 0 && errno == EINTR) continue;
    if (k < 0) {
      int e = errno;
      ss_atomic_abort(&a);
      return errno = e, SS_EIO;
    }
    done += (size_t)k;
  }
  if (ss_atomic_commit(&a, &err)) return errno = a.err_no ? a.err_no : EIO, SS_EIO;
  return SS_OK;
}

/* One figure.  PNG and SVG figures are embedded in the HTML as images (an
 * SVG as its own document, so the ids cairo gives glyphs, surfaces and clip
 * paths in every file cannot collide between figures); a PDF figure is shown
 * through the PNG of the same drawing that `plot` kept (written beside the
 * report as BASE-figureN.png for the Markdown) and linked. */
void ss_doc_figure(ss_doc *d, int num, const char *path, const char *caption,
                const unsigned char *preview, size_t preview_len, const char *base) {
  char abs[PATH_MAX], rel[PATH_MAX * 2];
  const char *ext = strrchr(path, '.');
  int is_pdf = ext && !strcasecmp(ext, ".pdf"), is_svg = ext && !strcasecmp(ext, ".svg");
  if (!realpath(path, abs)) {
    ss_doc_p(d, "Figure %d (%s) is missing: %s.", num, path, strerror(errno));
    return;
  }
  relpath(d->dir, abs, rel, sizeof rel);
  const unsigned char *img = NULL;
  size_t n = 0;
  unsigned char *data = NULL;
  char prev_path[PATH_MAX], prev_rel[PATH_MAX * 2] = "";
  if (is_pdf) {
    if (preview) {
      snprintf(prev_path, sizeof prev_path, "%s-figure%d.png", base, num);
      char pabs[PATH_MAX];
      if (write_file(prev_path, preview, preview_len) != SS_OK) {
        ss_error_set(&d->err, SS_EIO, "cannot write the PNG of figure %d '%s': %s", num,
                     prev_path, strerror(errno));
        return;
      }
      if (realpath(prev_path, pabs)) relpath(d->dir, pabs, prev_rel, sizeof prev_rel);
      else snprintf(prev_rel, sizeof prev_rel, "%s", prev_path);
      img = preview;
      n = preview_len;
    }
  } else {
    data = slurp(path, &n);
    if (!data) {
      ss_error_set(&d->err, SS_EIO, "cannot read figure '%s': %s", path, strerror(errno));
      return;
    }
    img = data;
  }

  if (is_pdf && prev_rel[0])
    fprintf(d->md, "[![Figure %d](%s)](%s)\n\n*Figure %d.* ", num, prev_rel, rel, num);
  else if (is_pdf)
    fprintf(d->md, "[Figure %d (PDF)](%s)\n\n*Figure %d.* ", num, rel, num);
  else
    fprintf(d->md, "![Figure %d](%s)\n\n*Figure %d.* ", num, rel, num);
  md_text(d->md, caption);
  if (is_pdf && prev_rel[0])
    fprintf(d->md, " (`%s`, shown through `%s`, a PNG of the same drawing)\n\n", rel, prev_rel);
  else
    fprintf(d->md, " (`%s`)\n\n", rel);

  fputs("<figure>\n", d->html);
  if (img) {
    fprintf(d->html, "<img alt=\"Figure %d\" src=\"data:image/%s;base64,", num,
            is_svg ? "svg+xml" : "png");
    base64(d->html, img, n);
    fputs("\">\n", d->html);
  } else {
    fputs("<p>[no picture of this PDF figure was kept: open the file]</p>\n", d->html);
  }
  free(data);
  fprintf(d->html, "<figcaption><b>Figure %d.</b> ", num);
  html_text(d->html, caption, 1);
  if (is_pdf) {
    fputs(" (<a href=\"", d->html);
    html_text(d->html, rel, 0);
    fputs("\">", d->html);
    html_text(d->html, rel, 0);
    fputs("</a>", d->html);
    fputs(img ? ", shown here as a PNG of the same drawing)" : ")", d->html);
  }
  fputs("</figcaption>\n</figure>\n", d->html);
}
