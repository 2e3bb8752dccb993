/* Benchmark of periodic orbits by shooting (not a test: it prints figures).
 *   1. a converged cycle with its multipliers from the paper's initial state
 *      (the scout transient plus Newton), median of 7;
 *   2. from the neighbouring parameter's cycle (M0 + 10 Nm, Newton from the
 *      previous section state), median of 7;
 *   3. today's other route for comparison: a 10 s transient (no multipliers)
 *      by BDF under the policy (the transients' default, Radau, is bench_sim's).
 * For M0 = 15300 and 17000 Nm, under the integrator's policy before issue 15
 * and today's. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "stickslip/analysis.h"

#define N 7

/* CPU time (single-threaded work): on a shared machine less noisy than the wall. */
static double now_ms(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double median(double *v) {
  qsort(v, N, sizeof *v, cmp);
  return v[N / 2];
}

static int table(void) {
  printf("%-8s %-34s %9s %8s %6s %12s %8s\n", "M0 [Nm]", "route", "cpu ms", "steps", "iter",
         "period [s]", "|mu|max");
  double M0s[] = {15300, 17000};
  for (int m = 0; m < 2; m++) {
    ss_params p;
    ss_params_default(&p);
    p.M0 = M0s[m];
    ss_error e;
    double t[N];
    ss_orbit o;
    for (int i = 0; i < N; i++) {
      double t0 = now_ms();
      if (ss_orbit_find(&p, NULL, NULL, NULL, &o, &e) != SS_OK || !o.converged) {
        printf("M0 %g: %s\n", p.M0, e.msg);
        return 1;
      }
      t[i] = now_ms() - t0;
      if (i < N - 1) ss_orbit_free(&o);
    }
    printf("%-8.0f %-34s %9.1f %8ld %6d %12.9f %8.4f\n", p.M0, "from the initial state", median(t),
           o.st.steps, o.iterations, o.period, o.mu_max);
    /* the neighbour: M0 + 10 Nm from this cycle's section state */
    ss_params q = p;
    q.M0 += 10;
    ss_orbit o2;
    for (int i = 0; i < N; i++) {
      double t0 = now_ms();
      if (ss_orbit_shoot(&q, &o.x0, &o.section, o.k, NULL, NULL, &o2, &e) != SS_OK) {
        printf("M0 %g: %s\n", q.M0, e.msg);
        return 1;
      }
      t[i] = now_ms() - t0;
      if (i < N - 1) ss_orbit_free(&o2);
    }
    printf("%-8.0f %-34s %9.1f %8ld %6d %12.9f %8.4f\n", q.M0, "from the cycle at M0 - 10 Nm",
           median(t), o2.st.steps, o2.iterations, o2.period, o2.mu_max);
    ss_orbit_free(&o2);
    ss_orbit_free(&o);
    /* the transient under this policy is BDF's (the policy is BDF's) */
    ss_params pb = p;
    pb.method = SS_METHOD_BDF;
    for (int i = 0; i < N; i++) {
      ss_run *r = NULL;
      double t0 = now_ms();
      if (ss_simulate(&pb, 10, NULL, &r, &e) != SS_OK) return 1;
      t[i] = now_ms() - t0;
      if (i == N - 1) {
        printf("%-8.0f %-34s %9.1f %8ld %6s %12s %8s\n", p.M0,
               "10 s transient, BDF (no multipliers)", median(t), r->st.steps, "-", "-", "-");
      }
      ss_run_free(r);
    }
  }
  return 0;
}

/* The table under the integrator's policy before issue 15, under the
 * shooting one (the periodic-orbit code's default) and under the
 * transients' (sim.h). */
int main(void) {
  ss_sim_policy pol[3];
  ss_sim_policy_legacy(&pol[0]);
  ss_sim_policy_shooting(&pol[1]);
  ss_sim_policy_default(&pol[2]);
  const char *name[3] = {"before issue 15", "shooting (the periodic-orbit code's default)",
                         "transients'"};
  for (int k = 0; k < 3; k++) {
    ss_error e;
    if (ss_sim_set_policy(&pol[k], &e)) return 1;
    printf("%sintegrator policy %s\n", k ? "\n" : "", name[k]);
    if (table()) return 1;
  }
  return 0;
}
