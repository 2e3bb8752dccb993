/* The emitter of field tables (src/io/io_emit.c): a small table written as CSV
 * and JSON, compared with the expected text; the number writers and the
 * terminal formats. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip/io.h"

typedef struct rec {
  double t, w;
  int n, ok;
  const char *name;
} rec;

static ss_emit_val twice(const void *r, const void *ctx, int arg) {
  (void)ctx;
  return ss_emit_num(arg * ((const rec *)r)->w);
}

static ss_emit_val label(const void *r, const void *ctx, int arg) {
  (void)arg;
  return ss_emit_text("%s-%d", (const char *)ctx, ((const rec *)r)->n);
}

static const ss_emit_field F[] = {
    SS_EMIT_F("t", "s", rec, t),
    {"w", "rad/s", SS_EMIT_NUM, offsetof(rec, w), NULL, 0, 0, NULL, 'f', 3},
    {"n", "", SS_EMIT_INT, offsetof(rec, n), NULL, 0, 0, NULL, 0, 0},
    {"ok", NULL, SS_EMIT_BOOL, offsetof(rec, ok), NULL, 0, SS_EMIT_JSON | SS_EMIT_CSV, NULL, 0, 0},
    {"name", NULL, SS_EMIT_STR, offsetof(rec, name), NULL, 0, 0, NULL, 0, 0},
    SS_EMIT_G("w2", "rad/s", SS_EMIT_NUM, twice, 2, SS_EMIT_JSON),
    SS_EMIT_G("label", NULL, SS_EMIT_STR, label, 0, SS_EMIT_CSV | SS_EMIT_TERM),
};
#define NF (sizeof F / sizeof F[0])

/* What fn writes, as a string (the caller frees it). */
static char *written(void (*fn)(FILE *, const rec *), const rec *r) {
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  fn(f, r);
  fclose(f);
  return buf;
}

static void csv(FILE *f, const rec *r) {
  ss_emit_csv_header(f, F, NF, 1);
  fputc('\n', f);
  for (int i = 0; i < 2; i++, fputc('\n', f)) ss_emit_csv_row(f, F, NF, &r[i], "run", 1);
}

static void json(FILE *f, const rec *r) {
  fputc('[', f);
  for (int i = 0; i < 2; i++) fputs(i ? ",\n" : "", f), ss_emit_json_obj(f, F, NF, &r[i], "run");
  fputs("]\n", f);
}

static void test_table(void) {
  rec r[2] = {{0.1, 12.5, 3, 1, "plain"}, {1e-7, NAN, -4, 0, "a, \"b\"\n"}};
  char *c = written(csv, r);
  const char *want_csv = "t [s],w [rad/s],n,ok,name,label\n"
                         "0.1,12.5,3,1,plain,run-3\n"
                         "1e-07,NaN,-4,0,\"a, \"\"b\"\"\n\",run--4\n";
  CHECK(strcmp(c, want_csv) == 0, "CSV:\n%s", c);
  free(c);
  char *j = written(json, r);
  const char *want_json = "[{\"t\": 0.1, \"w\": 12.5, \"n\": 3, \"ok\": true, \"name\": \"plain\", "
                          "\"w2\": 25},\n"
                          "{\"t\": 1e-07, \"w\": null, \"n\": -4, \"ok\": false, "
                          "\"name\": \"a, \\\"b\\\"\\u000a\", \"w2\": null}]\n";
  CHECK(strcmp(j, want_json) == 0, "JSON:\n%s", j);
  free(j);

  char buf[64];
  CHECK(strcmp(ss_emit_cell(&F[1], &r[0], "run", buf, sizeof buf), "12.500") == 0, "%s", buf);
  CHECK(strcmp(ss_emit_cell(&F[1], &r[1], "run", buf, sizeof buf), "-") == 0, "%s", buf);
  CHECK(strcmp(ss_emit_cell(&F[2], &r[1], "run", buf, sizeof buf), "-4") == 0, "%s", buf);
  CHECK(strcmp(ss_emit_cell(&F[6], &r[0], "run", buf, sizeof buf), "run-3") == 0, "%s", buf);
  CHECK(ss_emit_in(&F[0], SS_EMIT_CSV) && !ss_emit_in(&F[0], SS_EMIT_TERM), "F only in files");
  CHECK(ss_emit_in(&F[2], SS_EMIT_TERM) && !ss_emit_in(&F[5], SS_EMIT_CSV), "where");
}

static void test_numbers(void) {
  char buf[64];
  CHECK(strcmp(ss_emit_dec(2.500, 3, buf, sizeof buf), "2.5") == 0, "%s", buf);
  CHECK(strcmp(ss_emit_dec(-0.0001, 2, buf, sizeof buf), "0") == 0, "%s", buf);
  CHECK(strcmp(ss_emit_fix(-0.0001, 3, buf, sizeof buf), "0.000") == 0, "%s", buf);
  CHECK(strcmp(ss_emit_sig(123456.7, 3, buf, sizeof buf), "1.23e+05") == 0, "%s", buf);
  CHECK(strcmp(ss_emit_unit(15300.04, "Nm", buf, sizeof buf), "15300.0") == 0, "%s", buf);
  CHECK(strcmp(ss_emit_unit(NAN, "s", buf, sizeof buf), "-") == 0, "%s", buf);
  char *out = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&out, &len);
  ss_json_write_num(f, 0.1 + 0.2), fputc(' ', f), ss_json_write_num(f, -0.0), fputc(' ', f);
  ss_json_write_num(f, INFINITY), fputc(' ', f), ss_csv_write_num(f, -INFINITY), fputc(' ', f);
  ss_csv_write_str(f, "x"), fputc(' ', f), ss_json_write_str(f, "t\\\x01");
  fclose(f);
  CHECK(strcmp(out, "0.30000000000000004 0 null -Inf x \"t\\\\\\u0001\"") == 0, "%s", out);
  free(out);
}

int main(void) {
  test_table();
  test_numbers();
  return check_result("io_emit");
}
