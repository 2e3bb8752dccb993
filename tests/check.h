/* Minimal assertion helpers shared by the C tests.  Each CHECK prints the
 * failing expression with its values; a test's main returns check_result(). */
#ifndef STICKSLIP_TEST_CHECK_H
#define STICKSLIP_TEST_CHECK_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int check_failures = 0;
static int check_count = 0;

#define CHECK(cond, ...)                                                   \
  do {                                                                     \
    check_count++;                                                         \
    if (!(cond)) {                                                         \
      check_failures++;                                                    \
      fprintf(stderr, "%s:%d: check failed: %s: ", __FILE__, __LINE__, #cond); \
      fprintf(stderr, __VA_ARGS__);                                        \
      fputc('\n', stderr);                                                 \
    }                                                                      \
  } while (0)

/* |got - want| <= tol (absolute). */
#define CHECK_NEAR(got, want, tol)                                          \
  CHECK(fabs((double)(got) - (double)(want)) <= (tol), "got %.12g, want %.12g, tol %.3g", \
        (double)(got), (double)(want), (double)(tol))

/* |got - want| <= rel * |want| (relative). */
#define CHECK_REL(got, want, rel)                                           \
  CHECK(fabs((double)(got) - (double)(want)) <= (rel) * fabs((double)(want)), \
        "got %.12g, want %.12g, rel tol %.3g", (double)(got), (double)(want), (double)(rel))

/* The whole of a file, NUL-terminated (the caller frees it); NULL when it
 * cannot be read. */
static inline char *check_slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = n >= 0 ? (char *)malloc((size_t)n + 1) : NULL;
  if (b && fread(b, 1, (size_t)n, f) != (size_t)n) n = 0;
  if (b) b[n] = 0;
  fclose(f);
  return b;
}

static inline int check_result(const char *name) {
  printf("%s: %d checks, %d failed\n", name, check_count, check_failures);
  return check_failures ? 1 : 0;
}

#endif
