/* Benchmark (not a test): a sweep of 100 values of M0 with a 10 s transient
 * each, on 1 and on 2 threads, and the stability boundary alone (equilibria
 * on the grid, then bisection).  Prints wall-clock and process CPU times (CPU
 * / wall near the thread count shows the threads really ran in parallel; on
 * a loaded machine the wall-clock speed-up is lower).
 * Usage: bench_sweep [T_END [N]]   (defaults 10 s, 100 values) */
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "stickslip/analysis.h"

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv) {
  double t_end = 10;
  int n = 100;
  if (argc > 1 && (sscanf(argv[1], "%lf", &t_end) != 1 || !(t_end > 0))) t_end = 10;
  if (argc > 2 && (sscanf(argv[2], "%d", &n) != 1 || n < 2)) n = 100;
  ss_error err = {0};
  ss_sweep_spec s;
  ss_sweep_spec_default(&s);
  s.p1 = ss_param_find("M0");
  s.from1 = 14000;
  s.to1 = 30000;
  s.n1 = n;
  s.transient = 1;
  s.t_end = t_end;
  s.t_settle = t_end / 2;
  ss_sweep_result r[2];
  double dt[2];
  for (int k = 0; k < 2; k++) {
    s.threads = k + 1;
    double t0 = now();
    clock_t c0 = clock();
    int rc = ss_sweep_run(&s, &r[k], &err);
    dt[k] = now() - t0;
    double cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
    if (rc) {
      fprintf(stderr, "bench_sweep: %s\n", err.msg);
      return 1;
    }
    printf("sweep M0 %g..%g, %d values, %g s transient each, %d thread%s: wall %.3f s "
           "(%.4f s/point), CPU %.3f s (CPU/wall %.2f)\n",
           s.from1, s.to1, n, t_end, k + 1, k ? "s" : "", dt[k], dt[k] / n, cpu, cpu / dt[k]);
  }
  int same = memcmp(r[0].pts, r[1].pts, r[0].count * sizeof *r[0].pts) == 0;
  printf("speed-up 2 threads: %.2f; results identical: %s\n", dt[0] / dt[1], same ? "yes" : "NO");
  ss_sweep_result_free(&r[0]);
  ss_sweep_result_free(&r[1]);

  s.transient = 0;
  s.threads = 1;
  double t0 = now();
  ss_sweep_result e;
  ss_boundary b[8];
  int nb = 0;
  int rc = ss_sweep_run(&s, &e, &err);
  if (!rc) rc = ss_sweep_transitions(&s, &e, 1e-6, b, 8, &nb, NULL, 0, NULL, &err);
  double tb = now() - t0;
  if (rc) {
    fprintf(stderr, "bench_sweep: %s\n", err.msg);
    return 1;
  }
  printf("stability boundary alone (%d-point equilibrium grid + bisection to 1e-6 Nm), 1 thread: "
         "%.3f s\n", n, tb);
  for (int i = 0; i < nb; i++)
    printf("  boundary M0 = %.6f Nm (%d bisections), mode %.3f Hz, %s as M0 increases\n", b[i].x,
           b[i].iterations, b[i].freq, b[i].destabilising ? "destabilising" : "stabilising");
  ss_sweep_result_free(&e);
  return 0;
}
