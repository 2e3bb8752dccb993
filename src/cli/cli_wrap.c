/* Output at the prompt fitted to the terminal: a stdio stream (fopencookie)
 * in front of stdout that breaks lines wider than the terminal at a blank,
 * once: a paragraph filled to 80 columns is refilled to the terminal (the
 * piece left over of a too wide line joins the next line of its paragraph,
 * instead of standing alone and breaking that line again), a label's text
 * continues under the label's text column.  A second stream in front of
 * stderr emits that piece before any message, and the prompt releases it
 * after every command.  Tables are narrowed by
 * the command layer itself (cmd_table_show, from s->width); this catches the
 * prose.  Only the prompt uses it: files and redirected output are written
 * as they always were. */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include "cli.h"

typedef struct wrap {
  FILE *dest;
  cmd_session *s;
  char *line;
  size_t len, cap;
  /* The tail of a prose line that was too wide, kept to join the next line
   * when that continues the paragraph (a text filled to 80 columns is
   * refilled, not broken twice); emitted on its own otherwise. */
  char *pend;
  size_t plen, pcap;
  int pindent; /* the columns a continuation line starts at */
  FILE *err;   /* the stream in front of stderr that releases pend first */
  int refs;    /* the streams still open on it */
} wrap;

int cli_terminal_width(int fd) {
  struct winsize ws;
  if (ioctl(fd, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) return ws.ws_col;
  const char *c = getenv("COLUMNS");
  if (c && *c) {
    long v = strtol(c, NULL, 10);
    if (v >= 20 && v <= 10000) return (int)v;
  }
  return 80;
}

/* Display columns of n bytes of UTF-8 (code points). */
static int cols(const char *p, size_t n) {
  int w = 0;
  for (size_t i = 0; i < n; i++)
    if (((unsigned char)p[i] & 0xc0) != 0x80) w++;
  return w;
}

/* The pending tail as a line of its own. */
static void release(wrap *w) {
  if (!w->plen) return;
  fprintf(w->dest, "%*s", w->pindent, "");
  fwrite(w->pend, 1, w->plen, w->dest);
  fputc('\n', w->dest);
  w->plen = 0;
}

/* A gap of two blanks or more that follows no full stop, colon, question or
 * exclamation mark: a table's column gap (prose has them only after a
 * sentence). */
static int has_column_gap(const char *t, size_t m) {
  for (size_t i = 1; i + 1 < m; i++)
    if (t[i] == ' ' && t[i + 1] == ' ' && t[i - 1] != ' ' && !strchr(".:?!", t[i - 1])) return 1;
  return 0;
}

/* Does the line p (n bytes) continue the paragraph whose tail is pending:
 * text at the continuation's column (not deeper), not a heading (ending in
 * ':'), a list item, an example or a table row (three blanks in a row). */
static int continues(const wrap *w, const char *p, size_t n) {
  size_t lead = 0;
  while (lead < n && p[lead] == ' ') lead++;
  /* at the paragraph's column, or two deeper under an unindented line (a
   * hanging indent) */
  if (lead == n || ((int)lead != w->pindent && !(w->pindent == 0 && lead == 2))) return 0;
  const char *t = p + lead;
  size_t m = n - lead;
  int words = 1;
  for (size_t i = 0; i < m; i++) words += t[i] == ' ';
  if (t[m - 1] == ':' && t[0] >= 'A' && t[0] <= 'Z' && words <= 3) return 0; /* "Example:" */
  if ((t[0] == '-' || t[0] == '*') && m > 1 && t[1] == ' ') return 0;       /* a list item */
  if (t[0] == '#' || t[0] == '|') return 0;
  if (m >= 7 && strncmp(t, "Example", 7) == 0) return 0;
  return !has_column_gap(t, m); /* a table's row or header is no prose */
}

static void keep_tail(wrap *w, const char *p, size_t n, int indent) {
  if (n + 1 > w->pcap) {
    char *np = realloc(w->pend, n + 256);
    if (!np) { /* no memory: the tail on its own line */
      fprintf(w->dest, "%*s", indent, "");
      fwrite(p, 1, n, w->dest);
      fputc('\n', w->dest);
      return;
    }
    w->pend = np;
    w->pcap = n + 256;
  }
  memcpy(w->pend, p, n);
  w->plen = n;
  w->pindent = indent;
}

/* Writes one line (without its newline) broken to width, once: a prose
 * line too wide keeps its last piece to join the next line of its paragraph
 * (release or the next line emit it). */
static void emit_line(wrap *w, const char *p, size_t n, int width, int indent, int first,
                      int lead, int joinable) {
  while (n > 0) {
    int room = first ? width : width - indent;
    /* the longest prefix of at most room columns, cut at a blank */
    size_t i = 0, cut = 0;
    int c = 0;
    while (i < n && c < room) {
      i++;
      while (i < n && ((unsigned char)p[i] & 0xc0) == 0x80) i++;
      c++;
      if (i < n && p[i] == ' ') cut = i;
    }
    if (i >= n) cut = n;
    else if (cut == 0 || cut <= (first ? (size_t)lead : 0)) cut = i; /* no blank: break the word */
    if (cut == n && !first && joinable) {
      keep_tail(w, p, n, indent);
      return;
    }
    if (!first) fprintf(w->dest, "%*s", indent, "");
    size_t end = cut;
    while (end > 0 && end < n && p[end - 1] == ' ') end--; /* no blank at the line's end */
    fwrite(p, 1, end, w->dest);
    fputc('\n', w->dest);
    while (cut < n && p[cut] == ' ') cut++;
    p += cut;
    n -= cut;
    first = 0;
  }
}

static void emit(wrap *w, const char *p, size_t n, int width) {
  if (w->plen) {
    if (width >= 20 && continues(w, p, n)) {
      /* the paragraph goes on: the tail, a blank, this line's text */
      size_t lead = 0;
      while (lead < n && p[lead] == ' ') lead++;
      int stop = w->pend[w->plen - 1] == '.'; /* two blanks after a full stop */
      size_t need = lead + w->plen + 1 + (size_t)stop + (n - lead);
      char *j = malloc(need);
      if (j) {
        memset(j, ' ', lead);
        memcpy(j + lead, w->pend, w->plen);
        memset(j + lead + w->plen, ' ', 1 + (size_t)stop);
        memcpy(j + lead + w->plen + 1 + stop, p + lead, n - lead);
        w->plen = 0;
        emit_line(w, j, need, width, (int)lead, 1, (int)lead, 1);
        free(j);
        return;
      }
    }
    release(w);
  }
  if (width < 20 || cols(p, n) <= width) {
    fwrite(p, 1, n, w->dest);
    fputc('\n', w->dest);
    return;
  }
  size_t lead = 0;
  while (lead < n && p[lead] == ' ') lead++;
  /* Continue under the text of an indented "name   text" line (a label
   * column); an unindented paragraph's line at its own column (a paragraph
   * stays one); other indented lines two deeper. */
  int indent = lead ? (int)lead + 2 : 0, label = 0;
  for (size_t k = lead; lead > 0 && k + 2 < n && (int)k < width / 2; k++)
    if (p[k] == ' ' && p[k + 1] == ' ') {
      size_t t = k;
      while (t < n && p[t] == ' ') t++;
      if ((int)t < width / 2 && cols(p, t) == (int)t) indent = (int)t, label = 1;
      break;
    }
  if (!label && lead < n && (p[lead] == '-' || p[lead] == '*') && lead + 1 < n && p[lead + 1] == ' ')
    indent = (int)lead + 2; /* a list item: under its text */
  if (indent > width / 2) indent = width / 2;
  /* a paragraph's line (unindented, no table gaps) or a label's text may go
   * on in the next line */
  int joinable = label || (lead == 0 && indent == 0 && !has_column_gap(p, n));
  emit_line(w, p, n, width, indent, 1, (int)lead, joinable);
}

static ssize_t wrap_write(void *cookie, const char *buf, size_t size) {
  wrap *w = cookie;
  int width = w->s->width;
  for (size_t i = 0; i < size; i++) {
    if (buf[i] == '\n') {
      emit(w, w->line ? w->line : "", w->len, width);
      w->len = 0;
      continue;
    }
    if (w->len + 1 >= w->cap) {
      size_t cap = w->cap ? 2 * w->cap : 256;
      char *nl = realloc(w->line, cap);
      if (!nl) { /* pass it through unwrapped */
        release(w);
        fwrite(w->line, 1, w->len, w->dest);
        w->len = 0;
        fputc(buf[i], w->dest);
        continue;
      }
      w->line = nl;
      w->cap = cap;
    }
    w->line[w->len++] = buf[i];
  }
  return (ssize_t)size;
}

static void unref(wrap *w) {
  if (--w->refs > 0) return;
  free(w->line);
  free(w->pend);
  free(w);
}

static int wrap_close(void *cookie) {
  wrap *w = cookie;
  release(w);
  if (w->len) fwrite(w->line, 1, w->len, w->dest);
  w->len = 0;
  fflush(w->dest);
  unref(w);
  return 0;
}

/* Standard error at the prompt: what it writes (errors, progress) comes
 * after the pending tail of the results, unchanged. */
static ssize_t err_write(void *cookie, const char *buf, size_t size) {
  wrap *w = cookie;
  release(w);
  fflush(w->dest);
  return (ssize_t)fwrite(buf, 1, size, stderr);
}

static int err_close(void *cookie) {
  unref(cookie);
  return 0;
}

FILE *cli_wrap_open(FILE *dest, cmd_session *s, FILE **err, void **handle) {
  wrap *w = calloc(1, sizeof *w);
  if (!w) return NULL;
  w->dest = dest;
  w->s = s;
  cookie_io_functions_t io = {.read = NULL, .write = wrap_write, .seek = NULL,
                              .close = wrap_close};
  FILE *f = fopencookie(w, "w", io);
  if (!f) {
    free(w);
    return NULL;
  }
  w->refs = 1;
  *handle = w;
  setvbuf(f, NULL, _IOLBF, 0);
  *err = NULL;
  cookie_io_functions_t eio = {.read = NULL, .write = err_write, .seek = NULL, .close = err_close};
  FILE *e = fopencookie(w, "w", eio);
  if (e) {
    w->refs++;
    setvbuf(e, NULL, _IONBF, 0);
    w->err = e;
    *err = e;
  }
  return f;
}

void cli_wrap_release(void *handle) {
  if (handle) release(handle), fflush(((wrap *)handle)->dest);
}
