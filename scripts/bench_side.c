/* The side-by-side benchmark of scripts/bench --against: one case of the
 * paper's drive, timed by CPU time (the process's: on a shared machine less
 * noisy than the wall), as one line "CASE cpu_ms steps".  The same source is
 * compiled against each tree's libraries (only the API both have:
 * ss_simulate, ss_orbit_find, ss_orbit_from_hopf, ss_cycle_continue), so
 * that the two trees run the same code on top of their own.
 *   bench_side transient radau|bdf M0 REPS   the 10 s transient from eq 19
 *   bench_side cycle M0 REPS                 limitcycle from the initial state
 *   bench_side branch REPS                   the cycles from the Hopf point
 *                                            round the fold to 30000 Nm
 * Each prints the median of REPS runs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "stickslip/analysis.h"

static double cpu_ms(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double median(double *v, int n) {
  qsort(v, (size_t)n, sizeof *v, cmp);
  return v[n / 2];
}

static int transient(const char *method, double M0, int reps, double *ms, long *steps) {
  ss_params p;
  ss_params_default(&p);
  p.M0 = M0;
  p.method = strcmp(method, "bdf") == 0 ? SS_METHOD_BDF : SS_METHOD_RADAU;
  for (int i = 0; i < reps; i++) {
    ss_run *r;
    ss_error e;
    double t0 = cpu_ms();
    if (ss_simulate(&p, 10, NULL, &r, &e) != SS_OK) {
      fprintf(stderr, "transient: %s\n", e.msg);
      return 1;
    }
    ms[i] = cpu_ms() - t0;
    *steps = r->st.steps;
    ss_run_free(r);
  }
  return 0;
}

static int cycle(double M0, int reps, double *ms, long *steps) {
  ss_params p;
  ss_params_default(&p);
  p.M0 = M0;
  for (int i = 0; i < reps; i++) {
    ss_orbit o;
    ss_error e;
    double t0 = cpu_ms();
    if (ss_orbit_find(&p, NULL, NULL, NULL, &o, &e) != SS_OK || !o.converged) {
      fprintf(stderr, "cycle: %s\n", e.msg);
      return 1;
    }
    ms[i] = cpu_ms() - t0;
    *steps = o.st.steps;
    ss_orbit_free(&o);
  }
  return 0;
}

static int branch(int reps, double *ms, long *steps) {
  ss_params p;
  ss_params_default(&p);
  const ss_param_info *M0 = ss_param_find("M0");
  ss_error e;
  ss_branches B;
  if (ss_branch_steady(&p, M0, 10000, 30000, NULL, &B, &e) != SS_OK) {
    fprintf(stderr, "steady branch: %s\n", e.msg);
    return 1;
  }
  double lamH = NAN;
  for (int k = 0; k < B.nsp && isnan(lamH); k++)
    if (B.sp[k].kind == SS_SP_HOPF) lamH = B.sp[k].x;
  ss_branches_free(&B);
  for (int i = 0; i < reps; i++) {
    double t0 = cpu_ms();
    ss_orbit small;
    double lam;
    int sub;
    if (ss_orbit_from_hopf(&p, M0, lamH, -2, NULL, &small, &lam, &sub, &e) != SS_OK) {
      fprintf(stderr, "Hopf start: %s\n", e.msg);
      return 1;
    }
    ss_params q = p;
    q.M0 = lam;
    ss_cycle_branch_opts bo;
    ss_cycle_branch_opts_default(&bo);
    bo.dir = -1;
    ss_cycle_branch b;
    if (ss_cycle_continue(&q, M0, 30000, &small, &bo, NULL, &b, &e) != SS_OK || !b.reached) {
      fprintf(stderr, "cycle branch: %s\n", e.msg);
      return 1;
    }
    ms[i] = cpu_ms() - t0;
    *steps = b.st.steps;
    if (i == 0) fprintf(stderr, "branch: %zu cycles\n", b.n);
    ss_cycle_branch_free(&b);
    ss_orbit_free(&small);
  }
  return 0;
}

int main(int argc, char **argv) {
  const char *usage = "usage: bench_side transient radau|bdf M0 REPS | cycle M0 REPS | branch REPS\n";
  if (argc < 3) {
    fputs(usage, stderr);
    return 2;
  }
  int reps = atoi(argv[argc - 1]);
  if (reps < 1 || reps > 99) {
    fputs(usage, stderr);
    return 2;
  }
  double ms[99];
  long steps = 0;
  int rc;
  if (strcmp(argv[1], "transient") == 0 && argc == 5)
    rc = transient(argv[2], atof(argv[3]), reps, ms, &steps);
  else if (strcmp(argv[1], "cycle") == 0 && argc == 4)
    rc = cycle(atof(argv[2]), reps, ms, &steps);
  else if (strcmp(argv[1], "branch") == 0 && argc == 3)
    rc = branch(reps, ms, &steps);
  else {
    fputs(usage, stderr);
    return 2;
  }
  if (rc) return 1;
  printf("%.2f %ld\n", median(ms, reps), steps);
  return 0;
}
