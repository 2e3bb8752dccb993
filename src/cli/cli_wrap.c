/* Output at the prompt fitted to the terminal: a stdio stream (fopencookie)
 * in front of stdout that breaks lines wider than the terminal at a blank,
 * continuing them indented two more than the line.  Tables are narrowed by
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

/* Writes one line (without its newline) broken to width. */
static void emit(wrap *w, const char *p, size_t n, int width) {
  if (width < 20 || cols(p, n) <= width) {
    fwrite(p, 1, n, w->dest);
    fputc('\n', w->dest);
    return;
  }
  size_t lead = 0;
  while (lead < n && p[lead] == ' ') lead++;
  /* Continue under the text of a "name   text" line (a label column), else
   * two more than the line's indent. */
  int indent = (int)lead + 2;
  for (size_t k = lead; k + 2 < n && (int)k < width / 2; k++)
    if (p[k] == ' ' && p[k + 1] == ' ') {
      size_t t = k;
      while (t < n && p[t] == ' ') t++;
      if ((int)t < width / 2 && cols(p, t) == (int)t) indent = (int)t;
      break;
    }
  if (indent > width / 2) indent = width / 2;
  int first = 1;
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
    else if (cut == 0 || cut <= (first ? lead : 0)) cut = i; /* no blank: break the word */
    if (!first) fprintf(w->dest, "%*s", indent, "");
    fwrite(p, 1, cut, w->dest);
    fputc('\n', w->dest);
    while (cut < n && p[cut] == ' ') cut++;
    p += cut;
    n -= cut;
    first = 0;
  }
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

static int wrap_close(void *cookie) {
  wrap *w = cookie;
  if (w->len) fwrite(w->line, 1, w->len, w->dest);
  fflush(w->dest);
  free(w->line);
  free(w);
  return 0;
}

FILE *cli_wrap_open(FILE *dest, cmd_session *s) {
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
  setvbuf(f, NULL, _IOLBF, 0);
  return f;
}
