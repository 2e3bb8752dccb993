/* The writer of Markdown and HTML at once (src/io/io_doc.c): a heading, a
 * paragraph with &, <, > and sub/sup tags, a table, an embedded 1x1 PNG, a
 * PDF shown through its PNG preview (written beside the document), a missing
 * figure; the Markdown and HTML text compared with the expected. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "stickslip/io.h"

static const unsigned char png[] = {
    0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44,
    0x52, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x06, 0x00, 0x00, 0x00, 0x1f,
    0x15, 0xc4, 0x89, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x44, 0x41, 0x54, 0x78, 0x9c, 0x63, 0xf8,
    0xcf, 0xc0, 0xf0, 0x1f, 0x00, 0x05, 0x00, 0x01, 0xff, 0x89, 0x99, 0x3d, 0x1d, 0x00, 0x00,
    0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
static const char png_b64[] = "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR4nGP4z8DwHwAFAAH/iZk9HQAAAABJRU5ErkJggg==";

static char *slurp(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  char *b = calloc(1, 1 << 16);
  *len = fread(b, 1, (1 << 16) - 1, f);
  fclose(f);
  return b;
}

static void put(const char *path, const unsigned char *p, size_t n) {
  FILE *f = fopen(path, "wb");
  fwrite(p, 1, n, f);
  fclose(f);
}

int main(void) {
  char dir[] = "/tmp/ss-test-doc-XXXXXX";
  CHECK(mkdtemp(dir) != NULL, "mkdtemp");
  char real[4096], md_path[4200], fig[4200], pdf[4200], base[4200], prev[4300], miss[4200];
  CHECK(realpath(dir, real) != NULL, "realpath");
  snprintf(md_path, sizeof md_path, "%s/doc.md", real);
  snprintf(base, sizeof base, "%s/doc", real);
  snprintf(fig, sizeof fig, "%s/fig.png", real);
  snprintf(pdf, sizeof pdf, "%s/fig.pdf", real);
  snprintf(miss, sizeof miss, "%s/none.png", real);
  snprintf(prev, sizeof prev, "%s-figure2.png", base);
  put(fig, png, sizeof png);
  put(pdf, (const unsigned char *)"%PDF-1.4\n", 9);

  char *md = NULL, *html = NULL;
  size_t mdn = 0, htmln = 0;
  FILE *fm = open_memstream(&md, &mdn), *fh = open_memstream(&html, &htmln);
  ss_doc d;
  ss_doc_init(&d, fm, fh, md_path);
  CHECK(strcmp(d.dir, real) == 0, "dir '%s'", d.dir);
  ss_doc_h(&d, 2, "M<sub>0</sub> & more");
  ss_doc_p(&d, "a %s b <c> | d", "&");
  ss_doc_rowv(&d, 1, 2, "x", "y [m<sup>2</sup>]");
  ss_doc_rowv(&d, 0, 2, "1 < 2", NULL);
  ss_doc_table_end(&d);
  ss_doc_figure(&d, 1, fig, "One pixel & a caption", NULL, 0, base);
  ss_doc_figure(&d, 2, pdf, "A PDF", png, sizeof png, base);
  ss_doc_figure(&d, 3, miss, "Gone", NULL, 0, base);
  fclose(fm);
  fclose(fh);
  CHECK(d.err.code == SS_OK, "%s", d.err.msg);

  char want_md[16384], want_html[16384];
  snprintf(want_md, sizeof want_md,
           "\n## M0 & more\n\n"
           "a & b <c> \\| d\n\n"
           "| x | y [m2] |\n| --- | --- |\n| 1 < 2 |  |\n\n"
           "![Figure 1](fig.png)\n\n*Figure 1.* One pixel & a caption (`fig.png`)\n\n"
           "[![Figure 2](doc-figure2.png)](fig.pdf)\n\n*Figure 2.* A PDF (`fig.pdf`, shown "
           "through `doc-figure2.png`, a PNG of the same drawing)\n\n"
           "Figure 3 (%s) is missing: No such file or directory.\n\n",
           miss);
  CHECK(strcmp(md, want_md) == 0, "Markdown:\n%s", md);
  snprintf(want_html, sizeof want_html,
           "<h2>M<sub>0</sub> &amp; more</h2>\n"
           "<p>a &amp; b &lt;c&gt; | d</p>\n"
           "<table>\n<tr><th>x</th><th>y [m<sup>2</sup>]</th></tr>\n"
           "<tr><td>1 &lt; 2</td><td></td></tr>\n</table>\n"
           "<figure>\n<img alt=\"Figure 1\" src=\"data:image/png;base64,%s\">\n"
           "<figcaption><b>Figure 1.</b> One pixel &amp; a caption</figcaption>\n</figure>\n"
           "<figure>\n<img alt=\"Figure 2\" src=\"data:image/png;base64,%s\">\n"
           "<figcaption><b>Figure 2.</b> A PDF (<a href=\"fig.pdf\">fig.pdf</a>, shown here as "
           "a PNG of the same drawing)</figcaption>\n</figure>\n"
           "<p>Figure 3 (%s) is missing: No such file or directory.</p>\n",
           png_b64, png_b64, miss);
  CHECK(strcmp(html, want_html) == 0, "HTML:\n%s", html);

  size_t n = 0;
  char *p = slurp(prev, &n);
  CHECK(p && n == sizeof png && memcmp(p, png, n) == 0, "the preview beside the document: %zu bytes", n);
  free(p);

  /* A preview that cannot be written is an error of the document. */
  char bad_base[4300];
  snprintf(bad_base, sizeof bad_base, "%s/no/such/dir/doc", real);
  free(md);
  free(html);
  md = html = NULL;
  fm = open_memstream(&md, &mdn), fh = open_memstream(&html, &htmln);
  ss_doc_init(&d, fm, fh, md_path);
  ss_doc_figure(&d, 4, pdf, "A PDF", png, sizeof png, bad_base);
  fclose(fm);
  fclose(fh);
  CHECK(d.err.code == SS_EIO && strstr(d.err.msg, "cannot write the PNG of figure 4") &&
            strstr(d.err.msg, "No such file or directory"), "%s", d.err.msg);
  free(md);
  free(html);
  remove(fig), remove(pdf), remove(prev), rmdir(dir);
  return check_result("io_doc");
}
