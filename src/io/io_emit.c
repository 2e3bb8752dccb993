/* The emitter of result field tables (io.h): CSV, JSON and terminal cells
 * from one table, the number formats of the terminal tables, and numbers and
 * strings as CSV and JSON write them. */
#include "stickslip/io.h"

#include <math.h>
#include <stdarg.h>
#include <string.h>

void ss_json_write_num(FILE *f, double x) {
  char b[40];
  if (isfinite(x)) fputs(ss_format_double(x, b, sizeof b), f);
  else fputs("null", f);
}

void ss_json_write_str(FILE *f, const char *t) {
  fputc('"', f);
  for (const unsigned char *c = (const unsigned char *)t; *c; c++) {
    if (*c == '"' || *c == '\\') fprintf(f, "\\%c", *c);
    else if (*c < 0x20) fprintf(f, "\\u%04x", *c);
    else fputc(*c, f);
  }
  fputc('"', f);
}

void ss_csv_write_num(FILE *f, double x) {
  char b[40];
  if (isfinite(x)) fputs(ss_format_double(x, b, sizeof b), f);
  else fputs(isnan(x) ? "NaN" : x > 0 ? "Inf" : "-Inf", f);
}

void ss_csv_write_str(FILE *f, const char *t) {
  if (!strpbrk(t, ",\"\n")) {
    fputs(t, f);
    return;
  }
  fputc('"', f);
  for (; *t; t++) {
    if (*t == '"') fputc('"', f);
    fputc(*t, f);
  }
  fputc('"', f);
}

char *ss_emit_dec(double x, int dec, char *buf, size_t size) {
  if (isnan(x)) return snprintf(buf, size, "-"), buf;
  if (isinf(x)) return snprintf(buf, size, "%s", x > 0 ? "inf" : "-inf"), buf;
  snprintf(buf, size, "%.*f", dec, x);
  if (strchr(buf, '.')) {
    size_t l = strlen(buf);
    while (l > 0 && buf[l - 1] == '0') buf[--l] = '\0';
    if (l > 0 && buf[l - 1] == '.') buf[--l] = '\0';
  }
  if (strcmp(buf, "-0") == 0) snprintf(buf, size, "0");
  return buf;
}

char *ss_emit_fix(double x, int dec, char *buf, size_t size) {
  if (isnan(x)) return snprintf(buf, size, "-"), buf;
  snprintf(buf, size, "%.*f", dec, x);
  /* no "-0.000" */
  int allzero = 1;
  for (const char *c = buf; *c; c++)
    if (*c >= '1' && *c <= '9') allzero = 0;
  if (allzero && buf[0] == '-') memmove(buf, buf + 1, strlen(buf));
  return buf;
}

char *ss_emit_sig(double x, int sig, char *buf, size_t size) {
  if (isnan(x)) return snprintf(buf, size, "-"), buf;
  snprintf(buf, size, "%.*g", sig, x == 0 ? 0.0 : x);
  return buf;
}

char *ss_emit_unit(double x, const char *unit, char *buf, size_t size) {
  if (strcmp(unit, "J") == 0) return ss_emit_sig(x, 8, buf, size);
  if (strcmp(unit, "Nm") == 0 || strcmp(unit, "N") == 0)
    return ss_emit_fix(x, 1, buf, size);
  if (strcmp(unit, "rad/s") == 0) return ss_emit_fix(x, 5, buf, size);
  if (strcmp(unit, "m/s") == 0) return ss_emit_sig(x, 6, buf, size);
  if (strcmp(unit, "s") == 0) return ss_emit_fix(x, 4, buf, size);
  return ss_emit_sig(x, 6, buf, size);
}

ss_emit_val ss_emit_num(double x) { return (ss_emit_val){SS_EMIT_NUM, x, 0, NULL, ""}; }
ss_emit_val ss_emit_int(long i) { return (ss_emit_val){SS_EMIT_INT, NAN, i, NULL, ""}; }
ss_emit_val ss_emit_bool(int b) { return (ss_emit_val){SS_EMIT_BOOL, NAN, b != 0, NULL, ""}; }
ss_emit_val ss_emit_str(const char *s) {
  return (ss_emit_val){SS_EMIT_STR, NAN, 0, s ? s : "", ""};
}

ss_emit_val ss_emit_text(const char *fmt, ...) {
  ss_emit_val v = {SS_EMIT_STR, NAN, 0, NULL, ""};
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(v.text, sizeof v.text, fmt, ap);
  va_end(ap);
  return v;
}

const char *ss_emit_val_str(const ss_emit_val *v) { return v->str ? v->str : v->text; }

ss_emit_val ss_emit_value(const ss_emit_field *fl, const void *rec, const void *ctx) {
  if (fl->get) return fl->get(rec, ctx, fl->arg);
  const char *at = (const char *)rec + fl->off;
  switch (fl->kind) {
  case SS_EMIT_NUM: return ss_emit_num(*(const double *)(const void *)at);
  case SS_EMIT_INT: return ss_emit_int(*(const int *)(const void *)at);
  case SS_EMIT_BOOL: return ss_emit_bool(*(const int *)(const void *)at);
  default: return ss_emit_str(*(const char *const *)(const void *)at);
  }
}

int ss_emit_in(const ss_emit_field *fl, int where) {
  return (fl->where ? fl->where : SS_EMIT_ALL) & where;
}

void ss_emit_csv_header(FILE *f, const ss_emit_field *F, size_t n, int first) {
  for (size_t i = 0; i < n; i++) {
    if (!ss_emit_in(&F[i], SS_EMIT_CSV)) continue;
    if (!first) fputc(',', f);
    first = 0;
    const char *u = F[i].unit ? F[i].unit : "";
    fprintf(f, "%s%s%s%s", F[i].name, *u ? " [" : "", u, *u ? "]" : "");
  }
}

void ss_emit_csv_row(FILE *f, const ss_emit_field *F, size_t n, const void *rec, const void *ctx,
                  int first) {
  for (size_t i = 0; i < n; i++) {
    if (!ss_emit_in(&F[i], SS_EMIT_CSV)) continue;
    if (!first) fputc(',', f);
    first = 0;
    ss_emit_val v = ss_emit_value(&F[i], rec, ctx);
    if (v.kind == SS_EMIT_NUM) ss_csv_write_num(f, v.num);
    else if (v.kind == SS_EMIT_STR) ss_csv_write_str(f, ss_emit_val_str(&v));
    else fprintf(f, "%ld", v.i);
  }
}

void ss_emit_json(FILE *f, const ss_emit_field *F, size_t n, const void *rec, const void *ctx,
               const char *sep, int first) {
  for (size_t i = 0; i < n; i++) {
    if (!ss_emit_in(&F[i], SS_EMIT_JSON)) continue;
    if (!first) fputs(sep, f);
    first = 0;
    fprintf(f, "\"%s\": ", F[i].name);
    ss_emit_val v = ss_emit_value(&F[i], rec, ctx);
    if (v.kind == SS_EMIT_NUM) ss_json_write_num(f, v.num);
    else if (v.kind == SS_EMIT_STR) ss_json_write_str(f, ss_emit_val_str(&v));
    else if (v.kind == SS_EMIT_BOOL) fputs(v.i ? "true" : "false", f);
    else fprintf(f, "%ld", v.i);
  }
}

void ss_emit_json_obj(FILE *f, const ss_emit_field *F, size_t n, const void *rec, const void *ctx) {
  fputc('{', f);
  ss_emit_json(f, F, n, rec, ctx, ", ", 1);
  fputc('}', f);
}

const char *ss_emit_cell(const ss_emit_field *fl, const void *rec, const void *ctx, char *buf,
                      size_t size) {
  ss_emit_val v = ss_emit_value(fl, rec, ctx);
  if (v.kind == SS_EMIT_STR) return v.str ? v.str : (snprintf(buf, size, "%s", v.text), buf);
  if (v.kind != SS_EMIT_NUM) return snprintf(buf, size, "%ld", v.i), buf;
  switch (fl->fmt) {
  case 'd': return ss_emit_dec(v.num, fl->dec, buf, size);
  case 'f': return ss_emit_fix(v.num, fl->dec, buf, size);
  case 'u': return ss_emit_unit(v.num, fl->unit ? fl->unit : "", buf, size);
  default: return ss_emit_sig(v.num, fl->dec > 0 ? fl->dec : 6, buf, size);
  }
}
