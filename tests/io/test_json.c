/* The JSON reader (src/io/io_json.c): objects, arrays, numbers, strings with
 * escapes, look-ups, equality, and errors with their line. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip/io.h"

static int parse(const char *text, ss_json *v, ss_error *err) {
  return ss_json_parse(text, strlen(text), v, err);
}

static void test_values(void) {
  ss_json v;
  ss_error err = {0, ""};
  const char *t = "{\"a\": [1, -2.5e3, 1e-310, true, null],\n \"s\": \"q\\\"b\\\\n\\n\\t\\u0041/\\/\","
                  " \"o\": {}, \"e\": [], \"f\": false}  \n";
  CHECK(parse(t, &v, &err) == SS_OK, "%s", err.msg);
  CHECK(v.t == SS_JSON_OBJ && v.n == 5, "t %d n %zu", v.t, v.n);
  const ss_json *a = ss_json_get(&v, "a");
  CHECK(a && a->t == SS_JSON_ARR && a->n == 5, "a");
  if (a && a->n == 5) {
    CHECK(a->items[0].t == SS_JSON_NUM && a->items[0].num == 1, "1");
    CHECK(a->items[1].num == -2500, "%g", a->items[1].num);
    CHECK(a->items[2].t == SS_JSON_NUM && a->items[2].num == 1e-310, "a subnormal is a number");
    CHECK(a->items[3].t == SS_JSON_BOOL && a->items[3].num == 1, "true");
    CHECK(a->items[4].t == SS_JSON_NULL, "null");
  }
  const ss_json *s = ss_json_get(&v, "s");
  CHECK(s && s->t == SS_JSON_STR && strcmp(s->str, "q\"b\\n\n\tA//") == 0, "'%s'", s ? s->str : "");
  CHECK(ss_json_get(&v, "o")->t == SS_JSON_OBJ && ss_json_get(&v, "o")->n == 0, "{}");
  CHECK(ss_json_get(&v, "e")->t == SS_JSON_ARR && ss_json_get(&v, "e")->n == 0, "[]");
  CHECK(!ss_json_get(&v, "zz") && !ss_json_get(a, "a"), "absent, or not an object");
  CHECK(ss_json_bool(&v, "f") == 0 && isnan(ss_json_num(&v, "zz")), "f, zz");
  double x = 0;
  CHECK(ss_json_num_of(&v, "s", &x) == -1 && ss_json_num_of(&v, "f", &x) == 0 && x == 0, "num_of");
  char buf[64];
  ss_json_text(s, buf, sizeof buf);
  CHECK(strcmp(buf, "'q\"b\\n\n\tA//'") == 0, "%s", buf);
  ss_json_text(&a->items[1], buf, sizeof buf);
  CHECK(strcmp(buf, "-2500") == 0, "%s", buf);
  ss_json_text(NULL, buf, sizeof buf);
  CHECK(strcmp(buf, "(none)") == 0, "%s", buf);

  ss_json w;
  CHECK(parse("{\"a\":[1,-2500,1e-310,true,null],\"s\":\"q\\\"b\\\\n\\n\\tA//\",\"o\":{},\"e\":[],"
              "\"f\":false}", &w, &err) == SS_OK, "%s", err.msg);
  CHECK(ss_json_equal(&v, &w), "equal");
  w.items[4].num = 1; /* f becomes true */
  CHECK(!ss_json_equal(&v, &w), "not equal");
  ss_json_free(&w);
  ss_json_free(&v);
  CHECK(v.n == 0 && v.items == NULL, "freed");
}

static void test_errors(void) {
  static const struct {
    const char *text, *msg;
  } bad[] = {
      {"{\"a\": 1,\n \"b\" 2}", "line 2: expected ':'"},
      {"[1, 2", "line 1: expected ',' or ']'"},
      {"{\"a\": 1} x", "line 1: text after the JSON value"},
      {"\n\n\"abc", "line 3: unterminated string"},
      {"\"\\q\"", "line 1: bad escape in a string"},
      {"\"\\u00e9\"", "line 1: \\u escape other than ASCII"},
      {"[1e999]", "line 1: bad number"},
      {"{1: 2}", "line 1: expected a key"},
      {"", "line 1: unexpected end of the file"},
      {"[nul]", "line 1: expected a value"},
      {"[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]", "line 1: nested too deeply"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    ss_json v;
    ss_error err = {0, ""};
    int rc = parse(bad[i].text, &v, &err);
    CHECK(rc == SS_EINVAL && err.code == SS_EINVAL, "%zu: rc %d", i, rc);
    CHECK(strcmp(err.msg, bad[i].msg) == 0, "%zu: '%s', want '%s'", i, err.msg, bad[i].msg);
  }
}

static void test_read_file(void) {
  ss_error err = {0, ""};
  size_t len = 0;
  char *t = ss_read_file("/", &len, &err);
  CHECK(!t && err.code == SS_EIO && strcmp(err.msg, "it is a directory") == 0, "%s", err.msg);
  t = ss_read_file("/dev/zero", &len, &err);
  CHECK(!t && strcmp(err.msg, "not a regular file") == 0, "%s", err.msg);
  char path[] = "/tmp/ss-test-json-XXXXXX";
  int fd = mkstemp(path);
  CHECK(fd >= 0, "mkstemp");
  FILE *f = fdopen(fd, "w");
  fputs("{\"k\": 7}\n", f);
  fclose(f);
  t = ss_read_file(path, &len, &err);
  CHECK(t && len == 9 && t[len] == '\0', "len %zu", len);
  ss_json v;
  CHECK(t && ss_json_parse(t, len, &v, &err) == SS_OK && ss_json_num(&v, "k") == 7, "%s", err.msg);
  if (t) ss_json_free(&v);
  free(t);
  remove(path);
}

int main(void) {
  test_values();
  test_errors();
  test_read_file();
  return check_result("io_json");
}
