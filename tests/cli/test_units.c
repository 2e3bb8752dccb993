/* Unit tests of the command layer: the tokenizer and its exact inverse, the
 * fast round-trip formatter, suggestions, and the command table itself. */
#include <stdlib.h>
#include <string.h>

#include "../../src/cmd/cmd.h"
#include "check.h"

static unsigned long long rng = 88172645463325252ull;
static unsigned long long next(void) {
  rng ^= rng << 13;
  rng ^= rng >> 7;
  rng ^= rng << 17;
  return rng;
}

/* split(quote(w)) == w for random byte strings without NUL. */
static void test_quote_inverse(void) {
  char msg[256];
  int off;
  const char alphabet[] = "ab #;'\"\\\t\n\r$x\x01\x7f\xc3\xa9\xff.-=";
  for (int k = 0; k < 20000; k++) {
    int nw = 1 + (int)(next() % 4);
    char *words[4];
    for (int i = 0; i < nw; i++) {
      int len = (int)(next() % 12);
      words[i] = malloc((size_t)len + 1);
      for (int j = 0; j < len; j++) {
        words[i][j] = (k % 3 == 0) ? (char)(1 + next() % 255)
                                   : alphabet[next() % (sizeof alphabet - 1)];
      }
      words[i][len] = '\0';
    }
    char *line = cmd_quote_args(nw, words);
    CHECK(line != NULL, "quote_args failed");
    cmd_words w;
    int rc = cmd_split(line, 0, &w, msg, sizeof msg, &off);
    CHECK(rc == 0, "split of %s failed: %s", line, msg);
    if (rc == 0) {
      CHECK(w.argc == nw, "%d words back from %s, want %d", w.argc, line, nw);
      for (int i = 0; i < nw && i < w.argc; i++)
        CHECK(strcmp(w.argv[i], words[i]) == 0, "word %d of %s changed", i, line);
      CHECK(w.next == -1 && !w.continued, "quoted line %s splits further", line);
      /* The quoted line is valid input: printable UTF-8 or tabs only. */
      CHECK(cmd_check_bytes(line, strlen(line), msg, sizeof msg, &off) == 0,
            "quoted line %s is refused as input: %s", line, msg);
      cmd_words_free(&w);
    }
    free(line);
    for (int i = 0; i < nw; i++) free(words[i]);
  }
}

static void test_split(void) {
  char msg[256];
  int off;
  cmd_words w;
  CHECK(cmd_split("set M0 1 ; run 2 # c", 0, &w, msg, sizeof msg, &off) == 0, "%s", msg);
  CHECK(w.argc == 3 && strcmp(w.argv[2], "1") == 0 && w.next == 10, "argc %d next %d", w.argc,
        w.next);
  CHECK(w.off[0] == 0 && w.off[1] == 4 && w.off[2] == 7, "offsets %d %d %d", w.off[0], w.off[1],
        w.off[2]);
  cmd_words_free(&w);
  CHECK(cmd_split("set M0 1 ; run 2 # c", 10, &w, msg, sizeof msg, &off) == 0, "%s", msg);
  CHECK(w.argc == 2 && strcmp(w.argv[0], "run") == 0 && w.next == -1, "second command");
  cmd_words_free(&w);
  CHECK(cmd_split("export \"my run.csv\" 'w1' \"\\x41\\t\"", 0, &w, msg, sizeof msg, &off) == 0,
        "%s", msg);
  CHECK(w.argc == 4 && strcmp(w.argv[1], "my run.csv") == 0 && strcmp(w.argv[3], "A\t") == 0,
        "quoted words");
  cmd_words_free(&w);
  CHECK(cmd_split("set M0 1 \\", 0, &w, msg, sizeof msg, &off) == 0 && w.continued == 1,
        "continuation");
  cmd_words_free(&w);
  CHECK(cmd_split("echo a # not continued \\", 0, &w, msg, sizeof msg, &off) == 0 &&
            w.continued == 0 && w.argc == 2,
        "a backslash in a comment does not continue");
  cmd_words_free(&w);
  CHECK(cmd_split("echo \"abc", 0, &w, msg, sizeof msg, &off) == -1 && off == 5,
        "unterminated quote at 5, got %d", off);
  CHECK(cmd_line_continues("a \\") && !cmd_line_continues("a '\\'") && !cmd_line_continues("a # \\"),
        "cmd_line_continues");
}

/* cmd_fmt gives exactly ss_format_double's text. */
static void test_fmt(void) {
  char a[40], b[40];
  for (int k = 0; k < 100000; k++) {
    double x;
    unsigned long long bits = next();
    memcpy(&x, &bits, sizeof x);
    if (k % 2) x = (double)(next() % 100000) / 1000.0;
    if (!isfinite(x)) continue;
    cmd_fmt(x, a, sizeof a);
    ss_format_double(x, b, sizeof b);
    if (strcmp(a, b) != 0) {
      CHECK(0, "cmd_fmt %s vs ss_format_double %s", a, b);
      break;
    }
    /* every value round-trips, not one in 1000 */
    CHECK(strtod(a, NULL) == x, "round trip of %s (from %.17g)", a, x);
    if (strtod(a, NULL) != x) break;
  }
}

static const char *names[] = {"M0", "Km", "k1", "kr", "rtol", "atol", "friction"};
static const char *name_at(size_t i) { return names[i]; }

static void test_suggest(void) {
  const size_t n = sizeof names / sizeof names[0];
  CHECK(cmd_edit_distance("kitten", "sitting") == 3, "levenshtein");
  CHECK(cmd_edit_distance("M0", "0M") == 1, "transposition counts once");
  const char *s = cmd_suggest("m0", n, name_at);
  CHECK(s && strcmp(s, "M0") == 0, "m0 -> %s", s ? s : "(none)");
  s = cmd_suggest("M1", n, name_at);
  CHECK(s && strcmp(s, "M0") == 0, "M1 -> %s", s ? s : "(none)");
  s = cmd_suggest("frcition", n, name_at);
  CHECK(s && strcmp(s, "friction") == 0, "frcition -> %s", s ? s : "(none)");
  s = cmd_suggest("fric", n, name_at);
  CHECK(s && strcmp(s, "friction") == 0, "prefix fric -> %s", s ? s : "(none)");
  CHECK(cmd_suggest("zzzzzz", n, name_at) == NULL, "nothing near zzzzzz");
}

/* Every command has usage (starting with its name), summary and help with an
 * example; names are unique; prefixes resolve. */
static void test_table(void) {
  const cmd_def *c;
  size_t n = 0;
  for (size_t i = 0; (c = cmd_at(i)); i++, n++) {
    CHECK(c->usage && strncmp(c->usage, c->name, strlen(c->name)) == 0, "usage of %s", c->name);
    CHECK(c->summary && *c->summary, "summary of %s", c->name);
    CHECK(c->help && strstr(c->help, "Example:"), "help of %s has an example", c->name);
    CHECK(c->run != NULL, "run of %s", c->name);
    for (size_t j = 0; j < i; j++) CHECK(strcmp(cmd_at(j)->name, c->name) != 0, "dup %s", c->name);
  }
  CHECK(n >= 15, "%zu commands", n);
  int amb;
  char list[256];
  c = cmd_lookup("sh", &amb, list, sizeof list);
  CHECK(c && strcmp(c->name, "show") == 0, "sh -> show");
  c = cmd_lookup("s", &amb, list, sizeof list);
  CHECK(!c && amb && strcmp(list, "save, set, show, stats, sweep") == 0, "s ambiguous: %s", list);
  c = cmd_lookup("exit", &amb, list, sizeof list);
  CHECK(c && strcmp(c->name, "exit") == 0, "exact exit");
  c = cmd_lookup("swe", &amb, list, sizeof list);
  CHECK(c && strcmp(c->name, "sweep") == 0, "swe -> sweep");
  c = cmd_lookup("plo", &amb, list, sizeof list);
  CHECK(c && strcmp(c->name, "plot") == 0, "plo -> plot");
}

static void test_table_print(void) {
  const char *head[] = {"name", "value"};
  const char *unit[] = {"", "Nm"};
  cmd_table t;
  cmd_table_init(&t, 2, head, unit, "lr");
  const char *r1[] = {"M0", "15300"}, *r2[] = {"Km", "-1"};
  cmd_table_row(&t, r1);
  cmd_table_heading(&t, "group:");
  cmd_table_row(&t, r2);
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  cmd_table_print(&t, f, 0);
  fclose(f);
  CHECK(strcmp(buf, "name  value [Nm]\nM0         15300\ngroup:\nKm            -1\n") == 0,
        "table:\n%s", buf);
  free(buf);
  cmd_table_free(&t);
}

int main(void) {
  test_quote_inverse();
  test_split();
  test_fmt();
  test_suggest();
  test_table();
  test_table_print();
  return check_result("test_units");
}
