/* A parallel for: the items 0 .. n-1 on a pool of pthreads that take the next
 * index from a shared counter.  Each item writes only its own output slot, so
 * what the items compute does not depend on the thread count or the order in
 * which the threads take them; only the progress calls do. */
#include <pthread.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

#include "ana_internal.h"

typedef struct pool {
  const ssi_pool_spec *s;
  pthread_mutex_t mu;
  pthread_cond_t cv;
  size_t next, finished, done;
} pool;

static int stopped(const ssi_pool_spec *s) { return s->stop && *s->stop; }

static void *worker(void *arg) {
  pool *P = arg;
  const ssi_pool_spec *s = P->s;
  for (;;) {
    pthread_mutex_lock(&P->mu);
    if (stopped(s) || P->next >= s->n) {
      pthread_cond_signal(&P->cv);
      pthread_mutex_unlock(&P->mu);
      break;
    }
    size_t i = P->next++;
    pthread_mutex_unlock(&P->mu);
    int ok = s->task(s->ctx, i);
    pthread_mutex_lock(&P->mu);
    P->finished++;
    if (ok) P->done++;
    pthread_cond_signal(&P->cv);
    pthread_mutex_unlock(&P->mu);
  }
  return NULL;
}

static int pool_threads(int threads, size_t n) {
  int nt = threads;
  if (nt <= 0) {
    long c = sysconf(_SC_NPROCESSORS_ONLN);
    nt = c > 0 ? (int)c : 1;
  }
  if ((size_t)nt > n) nt = n ? (int)n : 1;
  return nt;
}

/* The calling thread's part: reports each new count of items done, and the
 * same count again every half second while items are slow (so that a
 * progress line can show the time go by), until all items are finished or,
 * once stopped, the ones taken are. */
static void watch(pool *P) {
  const ssi_pool_spec *s = P->s;
  size_t reported = (size_t)-1;
  int waits = 0; /* 50 ms waits since the last report */
  pthread_mutex_lock(&P->mu);
  for (;;) {
    int all = P->finished >= s->n || (stopped(s) && P->finished >= P->next);
    size_t d = P->done;
    if (s->progress && (d != reported || (waits >= 10 && !all))) {
      reported = d;
      waits = 0;
      pthread_mutex_unlock(&P->mu);
      s->progress(s->user, d, s->n);
      pthread_mutex_lock(&P->mu);
      continue;
    }
    if (all) break;
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    ts.tv_nsec += 50 * 1000 * 1000;
    if (ts.tv_nsec >= 1000000000L) ts.tv_sec++, ts.tv_nsec -= 1000000000L;
    if (pthread_cond_timedwait(&P->cv, &P->mu, &ts)) waits++;
  }
  pthread_mutex_unlock(&P->mu);
}

size_t ssi_parallel_for(const ssi_pool_spec *s) {
  pool P = {.s = s};
  pthread_mutex_init(&P.mu, NULL);
  pthread_cond_init(&P.cv, NULL);
  int nt = pool_threads(s->threads, s->n);
  pthread_t *th = malloc(sizeof(pthread_t) * (size_t)nt);
  int started = 0;
  if (th)
    for (; started < nt; started++)
      if (pthread_create(&th[started], NULL, worker, &P)) break;
  if (started == 0) {
    worker(&P); /* no thread could start: do it here */
    if (s->progress) s->progress(s->user, P.done, s->n);
  } else {
    watch(&P);
    for (int i = 0; i < started; i++) pthread_join(th[i], NULL);
  }
  free(th);
  pthread_cond_destroy(&P.cv);
  pthread_mutex_destroy(&P.mu);
  return P.done;
}

int ssi_pool_finish(const unsigned char *only, size_t count, size_t done, int *partial,
                    const char *what, ss_error *err) {
  size_t asked = count;
  if (only) {
    asked = 0;
    for (size_t i = 0; i < count; i++) asked += only[i] != 0;
  }
  if (done < count) *partial = 1;
  if (done < asked)
    return ss_error_set(err, SS_EINTR, "%s stopped: %zu of %zu points done", what, done, count);
  return SS_OK;
}
