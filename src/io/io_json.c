/* A small JSON reader (io.h): what the writers of this program produce (merge
 * reads the JSON of sweep shards with it), and reading a regular file whole. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "stickslip/io.h"

typedef struct jparser {
  const char *p, *end, *start;
  char msg[160];
  int depth;
} jparser;

void ss_json_free(ss_json *v) {
  if (!v) return;
  free(v->str);
  for (size_t i = 0; i < v->n; i++) {
    ss_json_free(&v->items[i]);
    if (v->keys) free(v->keys[i]);
  }
  free(v->items);
  free(v->keys);
  memset(v, 0, sizeof *v);
}

static int jfail(jparser *J, const char *what) {
  if (!J->msg[0]) {
    long line = 1;
    for (const char *c = J->start; c < J->p && c < J->end; c++) line += *c == '\n';
    snprintf(J->msg, sizeof J->msg, "line %ld: %s", line, what);
  }
  return -1;
}

static void jws(jparser *J) {
  while (J->p < J->end && (*J->p == ' ' || *J->p == '\n' || *J->p == '\t' || *J->p == '\r')) J->p++;
}

static int jstring(jparser *J, char **out) {
  J->p++; /* the opening quote */
  size_t cap = 16, n = 0;
  char *b = malloc(cap);
  if (!b) return jfail(J, "out of memory");
  for (;;) {
    if (J->p >= J->end) return free(b), jfail(J, "unterminated string");
    unsigned char c = (unsigned char)*J->p++;
    if (c == '"') break;
    if (c == '\\') {
      if (J->p >= J->end) return free(b), jfail(J, "unterminated string");
      char e = *J->p++;
      switch (e) {
      case '"': case '\\': case '/': c = (unsigned char)e; break;
      case 'n': c = '\n'; break;
      case 't': c = '\t'; break;
      case 'r': c = '\r'; break;
      case 'b': c = '\b'; break;
      case 'f': c = '\f'; break;
      case 'u': {
        unsigned u = 0;
        for (int k = 0; k < 4; k++) {
          char h = J->p < J->end ? *J->p++ : 0;
          u = u * 16 + (unsigned)(h >= '0' && h <= '9' ? h - '0' : h >= 'a' && h <= 'f' ? h - 'a' + 10
                                  : h >= 'A' && h <= 'F' ? h - 'A' + 10 : 99);
        }
        if (u > 0x7f || u == 0) return free(b), jfail(J, "\\u escape other than ASCII");
        c = (unsigned char)u;
        break;
      }
      default: return free(b), jfail(J, "bad escape in a string");
      }
    } else if (c < 0x20) {
      return free(b), jfail(J, "control character in a string");
    }
    if (n + 2 > cap) {
      char *nb = realloc(b, cap *= 2);
      if (!nb) return free(b), jfail(J, "out of memory");
      b = nb;
    }
    b[n++] = (char)c;
  }
  b[n] = '\0';
  *out = b;
  return 0;
}

static int jvalue(jparser *J, ss_json *v);

static int jpush(jparser *J, ss_json *v, size_t *cap, char *key) {
  if (v->n == *cap) {
    size_t nc = *cap ? *cap * 2 : 8;
    ss_json *ni = realloc(v->items, nc * sizeof *ni);
    if (!ni) return free(key), jfail(J, "out of memory");
    v->items = ni;
    if (v->t == SS_JSON_OBJ) {
      char **nk = realloc(v->keys, nc * sizeof *nk);
      if (!nk) return free(key), jfail(J, "out of memory");
      v->keys = nk;
    }
    *cap = nc;
  }
  memset(&v->items[v->n], 0, sizeof v->items[0]);
  if (v->t == SS_JSON_OBJ) v->keys[v->n] = key;
  v->n++;
  return jvalue(J, &v->items[v->n - 1]);
}

static int jvalue(jparser *J, ss_json *v) {
  memset(v, 0, sizeof *v);
  jws(J);
  if (J->p >= J->end) return jfail(J, "unexpected end of the file");
  if (++J->depth > 32) return jfail(J, "nested too deeply");
  char c = *J->p;
  int rc = 0;
  if (c == '{' || c == '[') {
    v->t = c == '{' ? SS_JSON_OBJ : SS_JSON_ARR;
    char close = c == '{' ? '}' : ']';
    size_t cap = 0;
    J->p++;
    jws(J);
    if (J->p < J->end && *J->p == close) {
      J->p++;
    } else {
      for (;;) {
        char *key = NULL;
        if (v->t == SS_JSON_OBJ) {
          jws(J);
          if (J->p >= J->end || *J->p != '"') return jfail(J, "expected a key");
          if (jstring(J, &key)) return -1;
          jws(J);
          if (J->p >= J->end || *J->p != ':') return free(key), jfail(J, "expected ':'");
          J->p++;
        }
        if (jpush(J, v, &cap, key)) return -1;
        jws(J);
        if (J->p < J->end && *J->p == ',') { J->p++; continue; }
        if (J->p < J->end && *J->p == close) { J->p++; break; }
        return jfail(J, v->t == SS_JSON_OBJ ? "expected ',' or '}'" : "expected ',' or ']'");
      }
    }
  } else if (c == '"') {
    v->t = SS_JSON_STR;
    rc = jstring(J, &v->str);
  } else if (strncmp(J->p, "null", 4) == 0 && J->end - J->p >= 4) {
    v->t = SS_JSON_NULL, J->p += 4;
  } else if (strncmp(J->p, "true", 4) == 0 && J->end - J->p >= 4) {
    v->t = SS_JSON_BOOL, v->num = 1, J->p += 4;
  } else if (strncmp(J->p, "false", 5) == 0 && J->end - J->p >= 5) {
    v->t = SS_JSON_BOOL, v->num = 0, J->p += 5;
  } else if (c == '-' || (c >= '0' && c <= '9')) {
    char *e;
    errno = 0;
    v->t = SS_JSON_NUM;
    v->num = strtod(J->p, &e); /* the file ends in '\0' (read_all) */
    if (e == J->p || (errno == ERANGE && isinf(v->num))) /* a subnormal is a number */
      return jfail(J, "bad number");
    J->p = e;
  } else {
    return jfail(J, "expected a value");
  }
  J->depth--;
  return rc;
}

const ss_json *ss_json_get(const ss_json *o, const char *key) {
  if (!o || o->t != SS_JSON_OBJ) return NULL;
  for (size_t i = 0; i < o->n; i++)
    if (strcmp(o->keys[i], key) == 0) return &o->items[i];
  return NULL;
}

/* Deep equality (numbers bit for bit, NaN = null stays null). */
int ss_json_equal(const ss_json *a, const ss_json *b) {
  if (!a || !b) return a == b;
  if (a->t != b->t) return 0;
  switch (a->t) {
  case SS_JSON_NULL: return 1;
  case SS_JSON_BOOL:
  case SS_JSON_NUM: return memcmp(&a->num, &b->num, sizeof a->num) == 0;
  case SS_JSON_STR: return strcmp(a->str, b->str) == 0;
  default:
    if (a->n != b->n) return 0;
    for (size_t i = 0; i < a->n; i++) {
      if (a->t == SS_JSON_OBJ && strcmp(a->keys[i], b->keys[i]) != 0) return 0;
      if (!ss_json_equal(&a->items[i], &b->items[i])) return 0;
    }
    return 1;
  }
}

/* The JSON text of a small value, for messages. */
void ss_json_text(const ss_json *v, char *buf, size_t size) {
  if (!v) snprintf(buf, size, "(none)");
  else if (v->t == SS_JSON_NULL) snprintf(buf, size, "null");
  else if (v->t == SS_JSON_BOOL) snprintf(buf, size, "%s", v->num ? "true" : "false");
  else if (v->t == SS_JSON_NUM) ss_format_double(v->num, buf, size);
  else if (v->t == SS_JSON_STR) snprintf(buf, size, "'%s'", v->str);
  else snprintf(buf, size, "%s", v->t == SS_JSON_ARR ? "[...]" : "{...}");
}

int ss_json_parse(const char *text, size_t len, ss_json *out, ss_error *err) {
  jparser J = {text, text + len, text, "", 0};
  int rc = jvalue(&J, out);
  if (!rc) {
    jws(&J);
    if (J.p != J.end) rc = jfail(&J, "text after the JSON value");
  }
  if (rc) {
    ss_json_free(out);
    return ss_error_set(err, SS_EINVAL, "%s", J.msg);
  }
  return SS_OK;
}

int ss_json_num_of(const ss_json *o, const char *key, double *x) {
  const ss_json *v = ss_json_get(o, key);
  if (!v || (v->t != SS_JSON_NUM && v->t != SS_JSON_NULL && v->t != SS_JSON_BOOL)) return -1;
  *x = v->t == SS_JSON_NULL ? NAN : v->num;
  return 0;
}

int ss_json_bool(const ss_json *o, const char *key) {
  const ss_json *v = ss_json_get(o, key);
  return v && v->t == SS_JSON_BOOL && v->num != 0;
}

double ss_json_num(const ss_json *o, const char *key) {
  double x = NAN;
  ss_json_num_of(o, key, &x);
  return x;
}


/* The whole of a regular file (a FIFO, a device or a directory is refused
 * before anything is read: /dev/zero would never end). */
char *ss_read_file(const char *path, size_t *len, ss_error *err) {
  int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  struct stat st;
  if (fd < 0 || fstat(fd, &st) != 0) {
    ss_error_set(err, SS_EIO, "%s", strerror(errno));
    if (fd >= 0) close(fd);
    return NULL;
  }
  if (!S_ISREG(st.st_mode)) {
    ss_error_set(err, SS_EIO, "%s",
                 S_ISDIR(st.st_mode) ? "it is a directory" : "not a regular file");
    close(fd);
    return NULL;
  }
  FILE *f = fdopen(fd, "rb");
  if (!f) {
    ss_error_set(err, SS_EIO, "%s", strerror(errno));
    close(fd);
    return NULL;
  }
  size_t cap = 1 << 16, n = 0;
  char *b = malloc(cap);
  while (b) {
    if (n + 1 >= cap) {
      char *nb = realloc(b, cap *= 2);
      if (!nb) {
        free(b), b = NULL;
        break;
      }
      b = nb;
    }
    size_t got = fread(b + n, 1, cap - n - 1, f);
    n += got;
    if (got == 0) break;
  }
  int bad = ferror(f);
  fclose(f);
  if (!b || bad) {
    int code = b ? SS_EIO : SS_ENOMEM;
    free(b);
    ss_error_set(err, code, "%s", code == SS_EIO ? "read error" : "out of memory");
    return NULL;
  }
  b[n] = '\0';
  *len = n;
  return b;
}
