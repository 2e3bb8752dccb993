/* The parallel for of src/analysis/ana_pool.c: every item once, in its own slot,
 * the same on 1, 2, 3 threads and the online cores; the count of items done;
 * progress from the calling thread, non-decreasing and last the final count;
 * the stop flag. */
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>

#include "ana_internal.h"
#include "check.h"

typedef struct job {
  double *out;
  int *calls;
  int odd_fail; /* 1: odd items do not count as done */
  volatile sig_atomic_t *stop;
  size_t stop_at; /* set *stop when this item runs (with stop) */
} job;

static int task(void *ctx, size_t i) {
  job *J = ctx;
  double x = 0;
  for (int k = 1; k <= 200; k++) x += sin((double)i * k) / k; /* some work */
  J->out[i] = x;
  J->calls[i]++;
  if (J->stop && i == J->stop_at) *J->stop = 1;
  return !(J->odd_fail && (i % 2));
}

typedef struct prog {
  size_t calls, last, total;
  int decreasing;
} prog;

static void on_progress(void *user, size_t done, size_t total) {
  prog *p = user;
  if (p->calls && done < p->last) p->decreasing = 1;
  p->calls++, p->last = done, p->total = total;
}

int main(void) {
  enum { N = 997 };
  static double ref[N], out[N];
  static int calls[N];
  for (size_t i = 0; i < N; i++) {
    double x = 0;
    for (int k = 1; k <= 200; k++) x += sin((double)i * k) / k;
    ref[i] = x;
  }
  const int threads[] = {1, 2, 3, 0};
  for (size_t t = 0; t < sizeof threads / sizeof threads[0]; t++) {
    memset(out, 0, sizeof out), memset(calls, 0, sizeof calls);
    job J = {out, calls, 0, NULL, 0};
    prog pg = {0};
    ssi_pool_spec ps = {.n = N, .threads = threads[t], .task = task, .ctx = &J,
                        .progress = on_progress, .user = &pg};
    size_t done = ssi_parallel_for(&ps);
    CHECK(done == N, "threads %d: %zu done", threads[t], done);
    CHECK(memcmp(out, ref, sizeof ref) == 0, "threads %d: results differ from the serial loop",
          threads[t]);
    int once = 1;
    for (size_t i = 0; i < N; i++) once &= calls[i] == 1;
    CHECK(once, "threads %d: an item ran not exactly once", threads[t]);
    CHECK(pg.calls >= 1 && pg.last == N && pg.total == N && !pg.decreasing,
          "threads %d: progress %zu calls, last %zu of %zu, decreasing %d", threads[t], pg.calls,
          pg.last, pg.total, pg.decreasing);
  }

  /* items that do not count as done */
  {
    memset(calls, 0, sizeof calls);
    job J = {out, calls, 1, NULL, 0};
    ssi_pool_spec ps = {.n = N, .threads = 2, .task = task, .ctx = &J};
    CHECK(ssi_parallel_for(&ps) == (N + 1) / 2, "odd items failing: want %d done", (N + 1) / 2);
  }

  /* stopped before the start: nothing runs; stopped by item 10 on one
   * thread: items 0 .. 10 run, no further one */
  {
    volatile sig_atomic_t stop = 1;
    memset(calls, 0, sizeof calls);
    job J = {out, calls, 0, &stop, N};
    prog pg = {0};
    ssi_pool_spec ps = {.n = N, .threads = 2, .task = task, .ctx = &J, .progress = on_progress,
                        .user = &pg, .stop = &stop};
    CHECK(ssi_parallel_for(&ps) == 0, "stopped before the start");
    CHECK(pg.calls >= 1 && pg.last == 0, "progress when stopped: %zu calls, last %zu", pg.calls,
          pg.last);
    stop = 0;
    J.stop_at = 10;
    ps.threads = 1;
    memset(calls, 0, sizeof calls);
    size_t done = ssi_parallel_for(&ps);
    int ran = 0;
    for (size_t i = 0; i < N; i++) ran += calls[i];
    CHECK(done == 11 && ran == 11 && calls[10] == 1, "stopped at item 10: %zu done, %d ran", done,
          ran);
  }

  /* no items */
  {
    job J = {out, calls, 0, NULL, 0};
    prog pg = {0};
    ssi_pool_spec ps = {.n = 0, .threads = 0, .task = task, .ctx = &J, .progress = on_progress,
                        .user = &pg};
    CHECK(ssi_parallel_for(&ps) == 0 && pg.calls >= 1 && pg.total == 0, "no items");
  }
  return check_result("analysis_pool");
}
