/* Benchmark of the onset chart (not a test: it prints figures), the paper's drive over Km from
 * -14000 to -4000 Nms/rad:
 *   1. the chart from the curves (ss_onset_chart_compute): the fold and Neimark-Sacker curves
 *      continued from the branch at Km = -10000 (each with at least 50 points), the Hopf
 *      curve (ss_branch_bif2 with min_points2 = SS_ONSET_CHART_HOPF_POINTS, as branch onset
 *      ... curves), and the rows solved on them; wall and CPU time (the goal: under 20 s on
 *      2 cores);
 *   2. today's scan (ss_onset_curve: one branch of cycles per row) over the same rows, side by
 *      side, row by row;
 *   3. both again without the probes (ss_onset_opts.probes = 0): the transients that say what
 *      the drive does where stick-slip begins above the Hopf point are the same in both
 *      methods, so this pair compares what the curves replace (a branch per row).
 * Usage: bench_onset [ROWS] (default 6: Km = -14000, -12000, ..., -4000). */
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

static int pair(int rows, int probes);

int main(int argc, char **argv) {
  int rows = argc > 1 ? atoi(argv[1]) : 6;
  if (rows < 2 || rows > 200) rows = 6;
  printf("== with the probes (as branch onset computes it) ==\n");
  if (pair(rows, -1)) return 1;
  printf("== without the probes (probes 0: the curves against a branch per row) ==\n");
  return pair(rows, 0);
}

/* The chart and the scan side by side; probes >= 0 sets ss_onset_opts.probes. */
static int pair(int rows, int probes) {
  ss_params p;
  ss_params_default(&p);
  const ss_param_info *M0 = ss_param_find("M0"), *Km = ss_param_find("Km");
  ss_error e = {0, ""};
  ss_onset_opts o;
  ss_onset_opts_default(&o);
  o.threads = 2;
  if (probes >= 0) o.probes = probes;
  ss_c2c_opts co;
  ss_c2c_opts_default(&co);
  double w0 = now(CLOCK_MONOTONIC), c0 = now(CLOCK_PROCESS_CPUTIME_ID);
  ss_onset_chart C;
  int rc = ss_onset_chart_compute(&p, M0, Km, -14000, -4000, rows, &o, &co, &C, &e);
  ss_bif2 H;
  ss_branch_opts bo;
  ss_branch_opts_default(&bo);
  bo.min_points2 = SS_ONSET_CHART_HOPF_POINTS; /* as branch onset ... curves */
  int rh = ss_branch_bif2(&p, M0, 7500, 30000, Km, -14000, -4000, 2, &bo, &H, &e);
  double w1 = now(CLOCK_MONOTONIC), c1 = now(CLOCK_PROCESS_CPUTIME_ID);
  if (rc) {
    printf("chart failed: %s\n", e.msg);
    return 1;
  }
  int hc = -1;
  for (int k = 0; rh == SS_OK && k < H.ncurves; k++)
    if (H.curves[k].kind == SS_SP_HOPF && (hc < 0 || H.curves[k].n > H.curves[hc].n)) hc = k;
  printf("chart from the curves, Km -14000 .. -4000, %d rows: %.2f s wall, %.2f s CPU "
         "(curves %.2f s wall, rows %.2f s wall)\n", rows, w1 - w0, c1 - c0, C.wall_curves,
         C.wall_rows);
  printf("  LPC curve: %zu points (%d section-map passes); NS curve: %zu points (%d passes); "
         "Hopf curve: %zu points\n", C.have_lpc ? C.lpc.n : 0, C.have_lpc ? C.lpc.passes : 0,
         C.have_ns ? C.ns.n : 0, C.have_ns ? C.ns.passes : 0, hc >= 0 ? H.curves[hc].n : 0);
  if (!isnan(C.r1_x2)) printf("  the NS curve ends on the LPC curve (R1) at Km = %.2f\n", C.r1_x2);
  double w2 = now(CLOCK_MONOTONIC), c2 = now(CLOCK_PROCESS_CPUTIME_ID);
  ss_onset O;
  int ro = ss_onset_curve(&p, M0, Km, -14000, -4000, rows, &o, &O, &e);
  double w3 = now(CLOCK_MONOTONIC), c3 = now(CLOCK_PROCESS_CPUTIME_ID);
  printf("today's scan (a branch per row), %d rows: %.2f s wall, %.2f s CPU%s%s\n", rows, w3 - w2,
         c3 - c2, ro ? ": " : "", ro ? e.msg : "");
  printf("%10s | %10s %10s | %10s %10s %-6s | %10s %10s %-6s | %8s %8s\n", "Km", "Hopf", "(scan)",
         "fold", "(scan)", "", "stick from", "(scan)", "bound", "band", "(scan)");
  for (int i = 0; i < rows && !ro; i++) {
    const ss_onset_point *a = &C.rows.pt[i], *b = &O.pt[i];
    printf("%10.1f | %10.2f %10.2f | %10.2f %10.2f %6.2f | %10.2f %10.2f %-6s | %8.1f %8.1f\n",
           a->x2, a->hopf, b->hopf, a->fold, b->fold, a->fold - b->fold, a->stick_min,
           b->stick_min, a->stick_kind == SS_CP_NS ? "NS" : a->stick_kind == SS_CP_FOLD ? "fold" : "-",
           a->band, b->band);
  }
  if (!ro) ss_onset_free(&O);
  ss_onset_chart_free(&C);
  if (rh == SS_OK) ss_bif2_free(&H);
  return 0;
}
