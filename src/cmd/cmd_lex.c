/* Splitting input into words, and the exact inverse that quotes a word back
 * (Redis' sdssplitargs / sdscatrepr pair): cmd_split(cmd_quote(w)) == w for
 * every byte string w without NUL.  save and history rely on it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"

static int is_blank(int c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

static int hexval(int c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

void cmd_words_free(cmd_words *w) {
  for (int i = 0; i < w->argc; i++) free(w->argv[i]);
  w->argc = 0;
  w->argv[0] = NULL;
}

#define FAIL(o, ...)                      \
  do {                                    \
    snprintf(msg, size, __VA_ARGS__);     \
    *erroff = (o);                        \
    free(buf);                            \
    cmd_words_free(w);                    \
    return -1;                            \
  } while (0)

int cmd_split(const char *line, int start, cmd_words *w, char *msg, size_t size, int *erroff) {
  w->argc = 0;
  w->argv[0] = NULL;
  w->next = -1;
  w->continued = 0;
  size_t cap = strlen(line + start) + 1;
  char *buf = malloc(cap);
  if (!buf) {
    snprintf(msg, size, "out of memory");
    *erroff = start;
    return -1;
  }
  int i = start;
  for (;;) {
    while (is_blank((unsigned char)line[i])) i++;
    char c = line[i];
    if (c == '\0' || c == '#') break;
    if (c == ';') {
      w->next = i + 1;
      break;
    }
    if (c == '\\' && line[i + 1] == '\0') {
      w->continued = 1;
      break;
    }
    if (w->argc == CMD_ARGS_MAX) FAIL(i, "more than %d words in one command", CMD_ARGS_MAX);
    int wstart = i;
    size_t n = 0;
    if (c == '"' || c == '\'') {
      char q = c;
      i++;
      for (;;) {
        char d = line[i];
        if (d == '\0') FAIL(wstart, "unterminated %s quote", q == '"' ? "double" : "single");
        if (d == q) {
          i++;
          break;
        }
        if (d == '\\' && q == '\'') {
          if (line[i + 1] == '\'' || line[i + 1] == '\\') {
            buf[n++] = line[i + 1];
            i += 2;
          } else {
            buf[n++] = d;
            i++;
          }
          continue;
        }
        if (d == '\\') {
          char e = line[i + 1];
          switch (e) {
          case '"': case '\\': buf[n++] = e; i += 2; break;
          case 'n': buf[n++] = '\n'; i += 2; break;
          case 't': buf[n++] = '\t'; i += 2; break;
          case 'r': buf[n++] = '\r'; i += 2; break;
          case 'x': {
            int h = hexval((unsigned char)line[i + 2]), l = h < 0 ? -1 : hexval((unsigned char)line[i + 3]);
            if (h < 0 || l < 0) FAIL(i, "\\x must be followed by two hex digits");
            if (h == 0 && l == 0) FAIL(i, "\\x00 (a NUL byte) is not allowed");
            buf[n++] = (char)(h * 16 + l);
            i += 4;
            break;
          }
          case '\0': FAIL(wstart, "unterminated double quote");
          default:
            FAIL(i, "unknown escape \\%c in double quotes: accepted \\\" \\\\ \\n \\t \\r \\xHH", e);
          }
          continue;
        }
        buf[n++] = d;
        i++;
      }
      char a = line[i];
      if (a != '\0' && !is_blank((unsigned char)a) && a != ';' && a != '#')
        FAIL(i, "a closing quote must be followed by a space, ';' or the end of the line");
    } else {
      while (line[i] && !is_blank((unsigned char)line[i]) && line[i] != ';') {
        if (line[i] == '"' || line[i] == '\'')
          FAIL(i, "unexpected quote inside a word: quote the whole word, e.g. \"a b\"");
        if (line[i] == '\\' && line[i + 1] == '\0') break; /* continuation */
        buf[n++] = line[i++];
      }
    }
    buf[n] = '\0';
    char *word = malloc(n + 1);
    if (!word) FAIL(wstart, "out of memory");
    memcpy(word, buf, n + 1);
    w->off[w->argc] = wstart;
    w->argv[w->argc++] = word;
    w->argv[w->argc] = NULL;
  }
  free(buf);
  return 0;
}

/* Bytes that may stand unquoted: letters, digits and punctuation that means
 * nothing to the splitter. */
static int is_plain(unsigned char c) {
  if (c >= 'a' && c <= 'z') return 1;
  if (c >= 'A' && c <= 'Z') return 1;
  if (c >= '0' && c <= '9') return 1;
  return c && strchr("_-+./:,=@%^~!?*[]{}()<>|&$", c) != NULL;
}

int cmd_quote(const char *word, char *buf, size_t size) {
  size_t n = strlen(buf);
  int plain = *word != '\0';
  for (const unsigned char *p = (const unsigned char *)word; *p && plain; p++)
    if (!is_plain(*p) && *p < 0x80) plain = 0;
  /* Bytes >= 0x80 stay unquoted only when the word is valid UTF-8. */
  if (plain) {
    char m[8];
    int o;
    if (cmd_check_bytes(word, strlen(word), m, sizeof m, &o)) plain = 0;
  }
  if (plain) {
    size_t l = strlen(word);
    if (n + l + 1 > size) return -1;
    memcpy(buf + n, word, l + 1);
    return 0;
  }
  char tmp[8];
  if (n + 1 >= size) return -1;
  buf[n++] = '"';
  for (const unsigned char *p = (const unsigned char *)word; *p; p++) {
    const char *e = NULL;
    switch (*p) {
    case '"': e = "\\\""; break;
    case '\\': e = "\\\\"; break;
    case '\n': e = "\\n"; break;
    case '\t': e = "\\t"; break;
    case '\r': e = "\\r"; break;
    default:
      if (*p < 0x20 || *p == 0x7f) {
        snprintf(tmp, sizeof tmp, "\\x%02x", *p);
        e = tmp;
      }
    }
    if (*p >= 0x80) {
      /* Keep valid UTF-8 sequences as they are, escape stray bytes. */
      char m[8];
      int o, len = (*p >= 0xf0) ? 4 : (*p >= 0xe0) ? 3 : (*p >= 0xc0) ? 2 : 1;
      if ((int)strnlen((const char *)p, (size_t)len) == len && len > 1 &&
          cmd_check_bytes((const char *)p, (size_t)len, m, sizeof m, &o) == 0) {
        if (n + (size_t)len + 2 > size) return -1;
        memcpy(buf + n, p, (size_t)len);
        n += (size_t)len;
        p += len - 1;
        continue;
      }
      snprintf(tmp, sizeof tmp, "\\x%02x", *p);
      e = tmp;
    }
    if (e) {
      size_t l = strlen(e);
      if (n + l + 2 > size) return -1;
      memcpy(buf + n, e, l);
      n += l;
    } else {
      if (n + 3 > size) return -1;
      buf[n++] = (char)*p;
    }
  }
  buf[n++] = '"';
  buf[n] = '\0';
  return 0;
}

char *cmd_quote_args(int argc, char **argv) {
  size_t size = 16;
  for (int i = 0; i < argc; i++) size += 4 * strlen(argv[i]) + 3;
  char *buf = malloc(size);
  if (!buf) return NULL;
  *buf = '\0';
  for (int i = 0; i < argc; i++) {
    if (i) strcat(buf, " ");
    if (cmd_quote(argv[i], buf, size)) {
      free(buf);
      return NULL;
    }
  }
  return buf;
}

int cmd_check_bytes(const char *line, size_t len, char *msg, size_t size, int *erroff) {
  const unsigned char *p = (const unsigned char *)line;
  for (size_t i = 0; i < len;) {
    unsigned char c = p[i];
    if (c == 0) {
      snprintf(msg, size, "the line contains a NUL byte at column %zu (a binary file?)", i + 1);
      *erroff = (int)i;
      return -1;
    }
    if (c < 0x80) {
      if ((c < 0x20 && c != '\t') || c == 0x7f) {
        snprintf(msg, size, "the line contains the control character 0x%02x at column %zu", c,
                 i + 1);
        *erroff = (int)i;
        return -1;
      }
      i++;
      continue;
    }
    size_t n;
    unsigned cp;
    if (c >= 0xc2 && c <= 0xdf) n = 1, cp = c & 0x1f;
    else if (c >= 0xe0 && c <= 0xef) n = 2, cp = c & 0x0f;
    else if (c >= 0xf0 && c <= 0xf4) n = 3, cp = c & 0x07;
    else n = 0, cp = 0;
    int ok = n > 0;
    for (size_t k = 1; ok && k <= n; k++) {
      if (i + k >= len || (p[i + k] & 0xc0) != 0x80) ok = 0;
      else cp = (cp << 6) | (p[i + k] & 0x3f);
    }
    if (ok && ((n == 2 && cp < 0x800) || (n == 3 && (cp < 0x10000 || cp > 0x10ffff)) ||
               (cp >= 0xd800 && cp <= 0xdfff)))
      ok = 0;
    if (!ok) {
      snprintf(msg, size, "the line is not valid UTF-8 (byte 0x%02x at column %zu)", c, i + 1);
      *erroff = (int)i;
      return -1;
    }
    i += n + 1;
  }
  return 0;
}
