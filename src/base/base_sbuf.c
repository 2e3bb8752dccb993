/* A growing string (stickslip/base.h: ss_sbuf). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip/base.h"

void ss_sb_printf(ss_sbuf *sb, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  char one;
  int n = vsnprintf(&one, 1, fmt, ap);
  va_end(ap);
  if (n < 0) return;
  size_t need = sb->len + (size_t)n + 1;
  if (need > sb->cap) {
    size_t cap = sb->cap ? sb->cap : 128;
    while (cap < need) cap *= 2;
    char *b = realloc(sb->b, cap);
    if (!b) return;
    sb->b = b, sb->cap = cap;
  }
  va_start(ap, fmt);
  vsnprintf(sb->b + sb->len, sb->cap - sb->len, fmt, ap);
  va_end(ap);
  sb->len += (size_t)n;
}

void ss_sb_escape(ss_sbuf *sb, const char *t) {
  for (; *t; t++) {
    if (*t == '&') ss_sb_printf(sb, "&amp;");
    else if (*t == '<') ss_sb_printf(sb, "&lt;");
    else if (*t == '>') ss_sb_printf(sb, "&gt;");
    else ss_sb_printf(sb, "%c", *t);
  }
}

const char *ss_sb_str(const ss_sbuf *sb) { return sb->b ? sb->b : ""; }

void ss_sb_clear(ss_sbuf *sb) {
  sb->len = 0;
  if (sb->b) sb->b[0] = '\0';
}

void ss_sb_free(ss_sbuf *sb) {
  free(sb->b);
  sb->b = NULL;
  sb->len = sb->cap = 0;
}

char *ss_sb_take(ss_sbuf *sb) {
  char *s = strdup(ss_sb_str(sb));
  ss_sb_free(sb);
  return s;
}
