/* CSV tables of numbers read from text (stickslip/io.h): a header of names
 * with optional [units], rows of numbers, comments and blank lines skipped;
 * every error names the file's line and the cell. */
#include <stdlib.h>
#include <string.h>

#include "stickslip/io.h"

#define CSV_COLS_MAX 64

void ss_csv_free(ss_csv *t) {
  for (int i = 0; i < t->ncols; i++) {
    free(t->name ? t->name[i] : NULL);
    free(t->unit ? t->unit[i] : NULL);
  }
  free(t->name);
  free(t->unit);
  free(t->v);
  free(t->line);
  memset(t, 0, sizeof *t);
}

int ss_csv_column(const ss_csv *t, const char *name) {
  for (int i = 0; i < t->ncols; i++)
    if (strcmp(t->name[i], name) == 0) return i;
  return -1;
}

/* Splits one line at commas into trimmed cells (in place). */
static int split(char *s, char **cell, int max) {
  int n = 0;
  for (;;) {
    char *e = strchr(s, ',');
    if (e) *e = 0;
    while (*s == ' ' || *s == '\t') s++;
    char *end = s + strlen(s);
    while (end > s && (end[-1] == ' ' || end[-1] == '\t' || end[-1] == '\r')) *--end = 0;
    if (n == max) return -1;
    cell[n++] = s;
    if (!e) return n;
    s = e + 1;
  }
}

static int header(ss_csv *t, char **cell, int n, const char *file, int line, ss_error *err) {
  t->name = calloc((size_t)n, sizeof *t->name);
  t->unit = calloc((size_t)n, sizeof *t->unit);
  if (!t->name || !t->unit) return ss_error_set(err, SS_ENOMEM, "out of memory reading %s", file);
  t->ncols = n;
  for (int i = 0; i < n; i++) {
    char *c = cell[i], *br = strchr(c, '[');
    const char *unit = "";
    if (br) {
      char *close = strchr(br, ']');
      if (!close || close[1])
        return ss_error_set(err, SS_EINVAL, "%s:%d: the header's '%s' is not NAME [UNIT]", file,
                            line, c);
      *close = 0;
      unit = br + 1;
      *br = 0;
      char *e = br;
      while (e > c && e[-1] == ' ') *--e = 0;
    }
    if (!*c)
      return ss_error_set(err, SS_EINVAL, "%s:%d: column %d of the header has no name", file,
                          line, i + 1);
    t->name[i] = strdup(c);
    t->unit[i] = strdup(unit);
    if (!t->name[i] || !t->unit[i]) return ss_error_set(err, SS_ENOMEM, "out of memory");
    for (int j = 0; j < i; j++)
      if (strcmp(t->name[j], c) == 0)
        return ss_error_set(err, SS_EINVAL, "%s:%d: two columns named '%s'", file, line, c);
  }
  return SS_OK;
}

int ss_csv_parse(ss_csv *t, const char *text, const char *file, ss_error *err) {
  memset(t, 0, sizeof *t);
  size_t cap = 0;
  int line = 0, rc = SS_OK;
  char *buf = NULL;
  for (const char *s = text; *s && rc == SS_OK;) {
    const char *e = strchr(s, '\n');
    size_t len = e ? (size_t)(e - s) : strlen(s);
    line++;
    free(buf);
    buf = malloc(len + 1);
    if (!buf) {
      rc = ss_error_set(err, SS_ENOMEM, "out of memory reading %s", file);
      break;
    }
    memcpy(buf, s, len);
    buf[len] = 0;
    s += len + (e ? 1 : 0);
    char *p = buf;
    while (*p == ' ' || *p == '\t' || *p == '\r') p++;
    if (!*p || *p == '#') continue;
    char *cell[CSV_COLS_MAX];
    int n = split(p, cell, CSV_COLS_MAX);
    if (n < 0) {
      rc = ss_error_set(err, SS_EINVAL, "%s:%d: more than %d columns", file, line, CSV_COLS_MAX);
      break;
    }
    if (!t->ncols) {
      rc = header(t, cell, n, file, line, err);
      continue;
    }
    if (n != t->ncols) {
      rc = ss_error_set(err, SS_EINVAL, "%s:%d: %d cell%s where the header names %d", file,
                        line, n, n == 1 ? "" : "s", t->ncols);
      break;
    }
    if (t->nrows == cap) {
      cap = cap ? 2 * cap : 64;
      double *v = realloc(t->v, cap * (size_t)t->ncols * sizeof *v);
      int *l = realloc(t->line, cap * sizeof *l);
      if (v) t->v = v;
      if (l) t->line = l;
      if (!v || !l) {
        rc = ss_error_set(err, SS_ENOMEM, "out of memory reading %s", file);
        break;
      }
    }
    for (int i = 0; i < n && rc == SS_OK; i++) {
      ss_error e2;
      if (!*cell[i])
        rc = ss_error_set(err, SS_EINVAL, "%s:%d: column %s is empty", file, line, t->name[i]);
      else if (ss_parse_double(cell[i], &t->v[t->nrows * (size_t)t->ncols + (size_t)i], &e2))
        rc = ss_error_set(err, SS_EINVAL, "%s:%d: '%s' in column %s is not a number%s", file,
                          line, cell[i], t->name[i],
                          strchr(cell[i], ';') ? " (cells are separated by commas)" : "");
    }
    t->line[t->nrows++] = line;
  }
  free(buf);
  if (rc == SS_OK && !t->ncols) rc = ss_error_set(err, SS_EINVAL, "%s: no header line", file);
  if (rc != SS_OK) ss_csv_free(t);
  return rc;
}
