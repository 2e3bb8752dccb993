/* The helpers shared by every command family: failures with the standard
 * messages, argument parsing, suggestions, number formatting, tables and
 * files written atomically (over ss_atomic_open, src/base/base_atomic.c). */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cmd.h"
#include "cmd_results.h"

int cmd_fail(cmd_session *s, int argi, const char *fmt, ...) {
  char m[sizeof s->fail_msg - 64];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(m, sizeof m, fmt, ap);
  va_end(ap);
  /* A message that already names the command (the library's "basin: ...",
   * "basin stopped ...") is not prefixed twice. */
  size_t n = s->cur_cmd ? strlen(s->cur_cmd->name) : 0;
  int named = n && strncmp(m, s->cur_cmd->name, n) == 0 && (m[n] == ':' || m[n] == ' ');
  if (s->cur_cmd && !named)
    snprintf(s->fail_msg, sizeof s->fail_msg, "%s: %s", s->cur_cmd->name, m);
  else
    snprintf(s->fail_msg, sizeof s->fail_msg, "%s", m);
  s->fail_arg = argi;
  return CMD_ERR;
}

int cmd_check_argc(cmd_session *s, int argc, char **argv, int min, int max, const char *what) {
  int n = argc - 1;
  const char *usage = s->cur_cmd ? s->cur_cmd->usage : "";
  if (n < min)
    return cmd_fail(s, -1, "missing %s; usage: %s", what ? what : "argument", usage);
  if (max >= 0 && n > max)
    return cmd_fail(s, max + 1, "unexpected argument '%s'; usage: %s", argv[max + 1], usage);
  return CMD_OK;
}

int cmd_arg_double(cmd_session *s, char **argv, int argi, const char *what, double *x) {
  ss_error e;
  if (ss_parse_double(argv[argi], x, &e)) return cmd_fail(s, argi, "%s: %s", what, e.msg);
  return CMD_OK;
}

int cmd_edit_distance(const char *a, const char *b) {
  size_t la = strlen(a), lb = strlen(b);
  if (la > 64 || lb > 64) return 100;
  int d[65][65];
  for (size_t i = 0; i <= la; i++) d[i][0] = (int)i;
  for (size_t j = 0; j <= lb; j++) d[0][j] = (int)j;
  for (size_t i = 1; i <= la; i++)
    for (size_t j = 1; j <= lb; j++) {
      int c = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
      if (d[i - 1][j] + 1 < c) c = d[i - 1][j] + 1;
      if (d[i][j - 1] + 1 < c) c = d[i][j - 1] + 1;
      /* a transposition counts as one edit */
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] && d[i - 2][j - 2] + 1 < c)
        c = d[i - 2][j - 2] + 1;
      d[i][j] = c;
    }
  return d[la][lb];
}

const char *cmd_suggest(const char *word, size_t n, const char *(*name)(size_t i)) {
  const char *best = NULL;
  int bestd = 100;
  size_t lw = strlen(word);
  if (lw == 0) return NULL;
  for (size_t i = 0; i < n; i++) {
    const char *c = name(i);
    if (strcasecmp(c, word) == 0) return c;
  }
  for (size_t i = 0; i < n; i++) {
    const char *c = name(i);
    int d = cmd_edit_distance(word, c);
    /* Case-insensitive distance also counts (km for Km is one away). */
    char lc[65], lwd[65];
    size_t k;
    for (k = 0; c[k] && k < 64; k++) lc[k] = (char)((c[k] >= 'A' && c[k] <= 'Z') ? c[k] + 32 : c[k]);
    lc[k] = 0;
    for (k = 0; word[k] && k < 64; k++)
      lwd[k] = (char)((word[k] >= 'A' && word[k] <= 'Z') ? word[k] + 32 : word[k]);
    lwd[k] = 0;
    int dl = cmd_edit_distance(lwd, lc);
    if (dl < d) d = dl;
    /* Ties go to a name with the same first letter (M1: M0 rather than k1). */
    if (d < bestd || (d == bestd && best && best[0] != word[0] && c[0] == word[0])) bestd = d, best = c;
  }
  size_t lim = lw <= 2 ? 1 : 2;
  if (best && (size_t)bestd <= lim && (size_t)bestd < strlen(best)) return best;
  /* A prefix of a longer name. */
  for (size_t i = 0; i < n; i++)
    if (strncmp(name(i), word, lw) == 0) return name(i);
  return NULL;
}

static const char *param_name(size_t i) { return ss_param_at(i)->name; }
static const char *series_name(size_t i) { return ss_series_at(i)->name; }

/* The message for a name that is not a `kind` (show `list` lists them),
 * with the nearest of the n names. */
static int unknown_name(cmd_session *s, char **argv, int argi, const char *kind, const char *list,
                        size_t n, const char *(*name)(size_t i)) {
  const char *sug = cmd_suggest(argv[argi], n, name);
  if (sug)
    return cmd_fail(s, argi, "unknown %s '%s': did you mean %s? (show %s lists them)", kind,
                    argv[argi], sug, list);
  return cmd_fail(s, argi, "unknown %s '%s' (show %s lists them)", kind, argv[argi], list);
}

int cmd_arg_param(cmd_session *s, char **argv, int argi, const ss_param_info **pi) {
  *pi = ss_param_find(argv[argi]);
  if (*pi) return CMD_OK;
  return unknown_name(s, argv, argi, "parameter", "params", ss_param_count(), param_name);
}

int cmd_arg_series(cmd_session *s, char **argv, int argi, const ss_series_info **si) {
  *si = ss_series_find(argv[argi]);
  if (*si) return CMD_OK;
  return unknown_name(s, argv, argi, "series", "series", ss_series_count(), series_name);
}

int cmd_arg_file_in(cmd_session *s, char **argv, int argi) {
  struct stat st;
  if (stat(argv[argi], &st) != 0)
    return cmd_fail(s, argi, "cannot open '%s': %s", argv[argi], strerror(errno));
  if (S_ISDIR(st.st_mode)) return cmd_fail(s, argi, "'%s' is a directory, not a file", argv[argi]);
  if (access(argv[argi], R_OK) != 0)
    return cmd_fail(s, argi, "cannot read '%s': %s", argv[argi], strerror(errno));
  return CMD_OK;
}

int cmd_need_run(cmd_session *s) {
  if (s->run) return CMD_OK;
  return cmd_fail(s, -1, "no run yet: use run T first (e.g. run 10)");
}

char *cmd_fmt(double x, char *buf, size_t size) {
  if (!isfinite(x)) return ss_format_double(x, buf, size);
  if (x == 0) x = 0.0; /* -0 prints as 0 */
  /* Round trip is monotonic in the precision: bisect on [6, 17]. */
  int lo = 6, hi = 17;
  while (lo < hi) {
    int mid = (lo + hi) / 2;
    snprintf(buf, size, "%.*g", mid, x);
    if (strtod(buf, NULL) == x) hi = mid;
    else lo = mid + 1;
  }
  snprintf(buf, size, "%.*g", lo, x);
  return buf;
}

/* ---- Tables ---------------------------------------------------------------- */

void cmd_table_init(cmd_table *t, int ncols, const char **head, const char **unit,
                    const char *align) {
  memset(t, 0, sizeof *t);
  t->ncols = ncols;
  t->head = head;
  t->unit = unit;
  t->align = align;
}

static int table_grow(cmd_table *t) {
  if (t->nrows < t->cap) return 0;
  int cap = t->cap ? 2 * t->cap : 32;
  char **c = realloc(t->cells, sizeof(char *) * (size_t)cap * (size_t)t->ncols);
  if (!c) return -1;
  t->cells = c;
  t->cap = cap;
  return 0;
}

int cmd_table_row(cmd_table *t, const char *const *cells) {
  if (table_grow(t)) return -1;
  for (int j = 0; j < t->ncols; j++) {
    t->cells[t->nrows * t->ncols + j] = strdup(cells[j] ? cells[j] : "");
  }
  t->nrows++;
  return 0;
}

int cmd_table_heading(cmd_table *t, const char *text) {
  if (table_grow(t)) return -1;
  /* A heading row: first cell starts with \1, the rest are NULL. */
  size_t l = strlen(text);
  char *h = malloc(l + 2);
  if (!h) return -1;
  h[0] = '\1';
  memcpy(h + 1, text, l + 1);
  t->cells[t->nrows * t->ncols] = h;
  for (int j = 1; j < t->ncols; j++) t->cells[t->nrows * t->ncols + j] = NULL;
  t->nrows++;
  return 0;
}

/* Display width of UTF-8 text: code points (good enough for units). */
static int width(const char *s) {
  int w = 0;
  for (; *s; s++)
    if (((unsigned char)*s & 0xc0) != 0x80) w++;
  return w;
}

void cmd_table_print(const cmd_table *t, FILE *f, int indent) {
  int wd[64] = {0};
  char head[64][96];
  int nc = t->ncols < 64 ? t->ncols : 64;
  for (int j = 0; j < nc; j++) {
    if (t->unit && t->unit[j] && *t->unit[j])
      snprintf(head[j], sizeof head[j], "%s [%s]", t->head[j], t->unit[j]);
    else
      snprintf(head[j], sizeof head[j], "%s", t->head[j]);
    wd[j] = width(head[j]);
  }
  for (int i = 0; i < t->nrows; i++) {
    char *const *r = t->cells + i * t->ncols;
    if (r[0] && r[0][0] == '\1') continue;
    for (int j = 0; j < nc; j++)
      if (r[j] && width(r[j]) > wd[j]) wd[j] = width(r[j]);
  }
  /* Print one line, without trailing blanks. */
  for (int i = -1; i < t->nrows; i++) {
    char *const *r = i < 0 ? NULL : t->cells + i * t->ncols;
    if (r && r[0] && r[0][0] == '\1') {
      fprintf(f, "%*s%s\n", indent, "", r[0] + 1);
      continue;
    }
    fprintf(f, "%*s", indent, "");
    int last = nc - 1;
    while (last > 0 && r && (!r[last] || !*r[last])) last--;
    for (int j = 0; j <= last; j++) {
      const char *c = r ? (r[j] ? r[j] : "") : head[j];
      int pad = wd[j] - width(c);
      int right = t->align && t->align[j] == 'r';
      if (right) fprintf(f, "%*s%s", pad, "", c);
      else fprintf(f, "%s%*s", c, j == last ? 0 : pad, "");
      if (j < last) fputs("  ", f);
    }
    fputc('\n', f);
  }
}

/* The widest line cmd_table_print writes (column widths wd): a line ends
 * at its last non-empty cell, a right-aligned one at its column's end. */
static int printed_width(const cmd_table *t, const int *wd, int nc, int indent) {
  int widest = 0;
  for (int i = -1; i < t->nrows; i++) {
    char *const *r = i < 0 ? NULL : t->cells + i * t->ncols;
    if (r && r[0] && r[0][0] == '\1') continue;
    int last = nc - 1;
    while (last > 0 && r && (!r[last] || !*r[last])) last--;
    int w = indent;
    for (int j = 0; j < last; j++) w += wd[j] + 2;
    int right = t->align && t->align[last] == 'r';
    if (right) w += wd[last];
    else if (r) w += r[last] ? width(r[last]) : 0;
    else {
      char head[96];
      if (t->unit && t->unit[last] && *t->unit[last])
        snprintf(head, sizeof head, "%s [%s]", t->head[last], t->unit[last]);
      else
        snprintf(head, sizeof head, "%s", t->head[last]);
      w += width(head);
    }
    if (w > widest) widest = w;
  }
  return widest;
}

void cmd_table_show(cmd_session *s, const cmd_table *t, int indent) {
  int nc = t->ncols < 64 ? t->ncols : 64;
  int wd[64] = {0}, total = indent;
  char head[96];
  for (int j = 0; j < nc; j++) {
    if (t->unit && t->unit[j] && *t->unit[j])
      snprintf(head, sizeof head, "%s [%s]", t->head[j], t->unit[j]);
    else
      snprintf(head, sizeof head, "%s", t->head[j]);
    wd[j] = width(head);
    for (int i = 0; i < t->nrows; i++) {
      char *const *r = t->cells + i * t->ncols;
      if (r[0] && r[0][0] == '\1') continue;
      if (r[j] && width(r[j]) > wd[j]) wd[j] = width(r[j]);
    }
    total += wd[j] + (j ? 2 : 0);
  }
  if (s->width <= 0 || total <= s->width || nc < 3) {
    cmd_table_print(t, s->out, indent);
    /* not at a terminal: one row per line however wide (grep, awk), and a
     * table wider than 80 columns says so */
    int widest = s->width <= 0 ? printed_width(t, wd, nc, indent) : 0;
    if (widest > CMD_TEXT_WIDTH)
      fprintf(s->out, "%*s(%d columns wide: a row per line when not at a terminal, for grep and "
                      "awk)\n", indent, "", widest);
    return;
  }
  /* Blocks of columns 0, a..b-1 that fit, one after the other. */
  for (int a = 1; a < nc;) {
    int w = indent + wd[0], b = a;
    while (b < nc && (b == a || w + 2 + wd[b] <= s->width)) w += 2 + wd[b++];
    cmd_table part = *t;
    const char *hd[64], *un[64];
    char al[65];
    int map[64], m = 0;
    map[m++] = 0;
    for (int j = a; j < b; j++) map[m++] = j;
    for (int j = 0; j < m; j++) {
      hd[j] = t->head[map[j]];
      un[j] = t->unit ? t->unit[map[j]] : NULL;
      al[j] = t->align ? t->align[map[j]] : 'l';
    }
    al[m] = 0;
    part.ncols = m;
    part.head = hd;
    part.unit = un;
    part.align = al;
    part.cells = malloc(sizeof *part.cells * (size_t)(t->nrows ? t->nrows : 1) * (size_t)m);
    if (!part.cells) {
      cmd_table_print(t, s->out, indent);
      return;
    }
    for (int i = 0; i < t->nrows; i++)
      for (int j = 0; j < m; j++) {
        char *const *r = t->cells + i * t->ncols;
        part.cells[i * m + j] = r[0] && r[0][0] == '\1' ? (j ? NULL : r[0]) : r[map[j]];
      }
    if (a > 1) fputc('\n', s->out);
    cmd_table_print(&part, s->out, indent);
    free(part.cells);
    a = b;
  }
}

void cmd_table_free(cmd_table *t) {
  for (int i = 0; i < t->nrows * t->ncols; i++) free(t->cells[i]);
  free(t->cells);
  t->cells = NULL;
  t->nrows = t->cap = 0;
}

/* ---- Atomic files ------------------------------------------------------------ */

int cmd_atomic_open(cmd_session *s, int argi, const char *path, cmd_atomic *a) {
  ss_error e;
  a->f = NULL;
  if (ss_atomic_open(&a->file, path, &e)) return cmd_fail(s, argi, "%s", e.msg);
  /* the stream has a descriptor of its own: commit closes it first, then
   * ss_atomic_commit syncs and closes the file's */
  int fd = dup(a->file.fd);
  if (fd < 0 || !(a->f = fdopen(fd, "w"))) {
    int err = errno;
    if (fd >= 0) close(fd);
    ss_atomic_abort(&a->file);
    return cmd_fail(s, argi, "cannot write '%s': %s", a->file.path, strerror(err));
  }
  return CMD_OK;
}

void cmd_atomic_abort(cmd_atomic *a) {
  if (a->f) fclose(a->f);
  a->f = NULL;
  ss_atomic_abort(&a->file);
}

int cmd_atomic_commit(cmd_session *s, int argi, cmd_atomic *a) {
  int err = 0;
  if (a->f) {
    if (ferror(a->f)) err = EIO;
    if (fflush(a->f) != 0 && !err) err = errno;
    if (fclose(a->f) != 0 && !err) err = errno;
    a->f = NULL;
  }
  if (err) {
    ss_atomic_abort(&a->file);
    return cmd_fail(s, argi, "cannot write '%s': %s", a->file.path, strerror(err));
  }
  ss_error e;
  if (ss_atomic_commit(&a->file, &e)) return cmd_fail(s, argi, "%s", e.msg);
  return CMD_OK;
}

int cmd_write_atomic(cmd_session *s, int argi, const char *path,
                     int (*writer)(FILE *f, void *ctx), void *ctx) {
  cmd_atomic a;
  if (cmd_atomic_open(s, argi, path, &a)) return CMD_ERR;
  if (writer(a.f, ctx) != 0) {
    int e = errno;
    cmd_atomic_abort(&a);
    return cmd_fail(s, argi, "cannot write '%s': %s", path, e ? strerror(e) : "write failed");
  }
  return cmd_atomic_commit(s, argi, &a);
}

int cmd_write_out(cmd_session *s, const out_file *of, int (*csv)(FILE *f, void *ctx),
                  int (*json)(FILE *f, void *ctx), void *ctx) {
  if (!of->path) return CMD_OK;
  if (cmd_write_atomic(s, of->argi, of->path, of->fmt == OUT_JSON ? json : csv, ctx))
    return CMD_ERR;
  if (!s->quiet && !cmd_is_stdout(of->path)) fprintf(s->out, "wrote %s\n", of->path);
  return CMD_OK;
}
