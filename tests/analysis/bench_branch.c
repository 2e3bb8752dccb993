/* Benchmark of continuation (not a test: it prints figures), the paper case:
 *   1. the steady-state branch in M0 from 10000 to 30000 Nm with its special
 *      points (median of 7);
 *   2. the branch of cycles from the Hopf point (15138.6 Nm, the small cycle
 *      from the critical eigenvector) down round its fold and up to M0 =
 *      30000 Nm (at least 100 points), median of 3: wall and CPU time (the
 *      parameter derivative's pass runs on a second thread), points,
 *      integrator steps, the fold and the Neimark-Sacker point;
 *   3. both together (the goal: under 5 s on 2 cores). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "stickslip/analysis.h"

static double now(clockid_t id) {
  struct timespec ts;
  clock_gettime(id, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double median(double *v, int n) {
  qsort(v, (size_t)n, sizeof *v, cmp);
  return v[n / 2];
}

int main(void) {
  ss_params p;
  ss_params_default(&p);
  const ss_param_info *M0 = ss_param_find("M0");
  ss_error e;
  double t[7], c[7], lamH = NAN;
  int nsp = 0;
  for (int i = 0; i < 7; i++) {
    double t0 = now(CLOCK_MONOTONIC);
    ss_branches B;
    if (ss_branch_steady(&p, M0, 10000, 30000, NULL, &B, &e) != SS_OK) {
      printf("steady branch: %s\n", e.msg);
      return 1;
    }
    t[i] = now(CLOCK_MONOTONIC) - t0;
    nsp = B.nsp;
    lamH = NAN;
    for (int k = 0; k < B.nsp; k++)
      if (B.sp[k].kind == SS_SP_HOPF && isnan(lamH)) lamH = B.sp[k].x;
    ss_branches_free(&B);
  }
  double t_steady = median(t, 7);
  printf("%-58s %9s %9s %7s %9s\n", "case", "wall s", "CPU s", "points", "steps");
  printf("%-58s %9.4f %9s %7s %9s   %d special points, Hopf %.2f Nm\n",
         "steady branch, M0 10000 .. 30000", t_steady, "-", "-", "-", nsp, lamH);
  size_t npts = 0;
  long steps = 0;
  double fold = NAN, ns = NAN;
  for (int i = 0; i < 3; i++) {
    double t0 = now(CLOCK_MONOTONIC), c0 = now(CLOCK_PROCESS_CPUTIME_ID);
    ss_orbit small;
    double lam;
    int sub;
    if (ss_orbit_from_hopf(&p, M0, lamH, -2, NULL, &small, &lam, &sub, &e) != SS_OK) {
      printf("Hopf start: %s\n", e.msg);
      return 1;
    }
    ss_params q = p;
    q.M0 = lam;
    ss_cycle_branch_opts bo;
    ss_cycle_branch_opts_default(&bo);
    bo.dir = -1;
    ss_cycle_branch b;
    if (ss_cycle_continue(&q, M0, 30000, &small, &bo, NULL, &b, &e) != SS_OK || !b.reached) {
      printf("cycle branch: %s %s\n", e.msg, b.end);
      return 1;
    }
    t[i] = now(CLOCK_MONOTONIC) - t0;
    c[i] = now(CLOCK_PROCESS_CPUTIME_ID) - c0;
    npts = b.n;
    steps = b.st.steps;
    for (int k = 0; k < b.nspecial; k++) {
      if (b.special[k].kind == SS_CP_FOLD) fold = b.special[k].lambda;
      if (b.special[k].kind == SS_CP_NS) ns = b.special[k].lambda;
    }
    ss_cycle_branch_free(&b);
    ss_orbit_free(&small);
  }
  double t_cyc = median(t, 3), c_cyc = median(c, 3);
  printf("%-58s %9.3f %9.3f %7zu %9ld   fold %.2f, NS %.2f Nm\n",
         "cycles from the Hopf point round the fold to M0 = 30000", t_cyc, c_cyc, npts, steps,
         fold, ns);
  printf("%-58s %9.3f   (goal: under 5 s on 2 cores)\n", "both", t_steady + t_cyc);
  return 0;
}
