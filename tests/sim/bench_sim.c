/* Benchmark of the paper's 10 s transient (not a test: it prints figures).
 * For each rtol: the median wall time over N runs, steps, RHS evaluations,
 * events, and the error of max/min w1 over [5, 10] s and of the period
 * against a reference run at rtol 1e-11.  With --json the same as one JSON
 * object per line (read by scripts/bench to compare with SciPy).
 *   --compare [REPS [RTOL]]  M0 = 15300 and 17000 Nm under the integrator's
 *                            policy before issue 15 and today's, interleaved
 *                            (CPU time, counters, errors, event sequence)
 *   --profile [RTOL]         where the steps go, by phase (see scripts/bench)
 *   --policy [legacy,]k=v,...  before either: today's policy changed (or the
 *                            old one), to try one measure at a time */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "stickslip/sim.h"

typedef struct result {
  double ms, wmin, wmax, period;
  long steps, rhs, jac, events;
} result;

static double now_ms(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

/* CPU time of this process: on a shared machine less noisy than the wall. */
static double cpu_ms(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Mean spacing of wheel 1's stick entries in [5, 10] s. */
static double period_of(const ss_run *r) {
  double first = -1, last = -1;
  int n = 0;
  for (size_t i = 0; i < r->nev; i++) {
    if (r->ev[i].wheel != 0 || r->ev[i].kind != SS_EV_STICK || r->ev[i].t < 5) continue;
    if (first < 0) first = r->ev[i].t;
    last = r->ev[i].t;
    n++;
  }
  return n > 1 ? (last - first) / (n - 1) : NAN;
}

static int measure(double rtol, double atol, int reps, result *out) {
  ss_params p;
  ss_params_default(&p);
  p.rtol = rtol;
  p.atol = atol;
  double *times = calloc((size_t)reps, sizeof *times);
  for (int k = 0; k < reps; k++) {
    ss_run *r;
    ss_error e;
    double t0 = now_ms();
    int rc = ss_simulate(&p, 10, NULL, &r, &e);
    times[k] = now_ms() - t0;
    if (rc) {
      fprintf(stderr, "rtol %g: %s\n", rtol, e.msg);
      ss_run_free(r);
      free(times);
      return 1;
    }
    if (k == 0) {
      out->wmin = INFINITY;
      out->wmax = -INFINITY;
      for (size_t i = 0; i < r->n; i++) {
        if (r->t[i] < 5) continue;
        double w = ss_abs_rate(&p, 0, r->y + i * SS_NY);
        out->wmin = fmin(out->wmin, w);
        out->wmax = fmax(out->wmax, w);
      }
      out->period = period_of(r);
      out->steps = r->st.steps;
      out->rhs = r->st.rhs_evals;
      out->jac = r->st.jac_evals;
      out->events = (long)r->nev;
    }
    ss_run_free(r);
  }
  qsort(times, (size_t)reps, sizeof *times, cmp);
  out->ms = times[reps / 2];
  free(times);
  return 0;
}

/* ---- Side by side (--compare): the policy before issue 15 and today's ---- */

typedef struct seq {
  size_t n;
  ss_event *ev;
  double wmax, period;
} seq;

typedef struct cmp_result {
  double ms, wmax, period, dt_ev; /* dt_ev: largest event time difference to the reference */
  ss_stats st;
  int same; /* the reference's event sequence (wheels and kinds) */
} cmp_result;

static void wmax_period(const ss_params *p, const ss_run *r, double *wmax, double *period) {
  *wmax = -INFINITY;
  for (size_t i = 0; i < r->n; i++)
    if (r->t[i] >= 5) *wmax = fmax(*wmax, ss_abs_rate(p, 0, r->y + i * SS_NY));
  *period = period_of(r);
}

/* One case under a policy: median time of reps runs, the first run's figures. */
/* The transients' integrator of the runs under today's policy (--policy
 * method=bdf|radau); those under the policy before issue 15 take BDF. */
static double mine_method = SS_METHOD_RADAU;

static int run_policy(double M0, double rtol, double atol, const ss_sim_policy *pol,
                      double method, int reps, const seq *ref, seq *keep, cmp_result *out) {
  ss_params p;
  ss_params_default(&p);
  p.M0 = M0;
  p.method = method;
  p.rtol = rtol;
  p.atol = atol;
  ss_error e;
  if (ss_sim_set_policy(pol, &e)) {
    fprintf(stderr, "%s\n", e.msg);
    return 1;
  }
  double times[15];
  if (reps > 15) reps = 15;
  for (int k = 0; k < reps; k++) {
    ss_run *r;
    double t0 = cpu_ms();
    int rc = ss_simulate(&p, 10, NULL, &r, &e);
    times[k] = cpu_ms() - t0;
    if (rc) {
      fprintf(stderr, "M0 %g rtol %g: %s\n", M0, rtol, e.msg);
      ss_run_free(r);
      return 1;
    }
    if (k == 0) {
      wmax_period(&p, r, &out->wmax, &out->period);
      out->st = r->st;
      out->same = 1;
      out->dt_ev = 0;
      if (ref) {
        out->same = ref->n == r->nev;
        for (size_t i = 0; i < ref->n && i < r->nev; i++) {
          if (ref->ev[i].wheel != r->ev[i].wheel || ref->ev[i].kind != r->ev[i].kind) out->same = 0;
          out->dt_ev = fmax(out->dt_ev, fabs(ref->ev[i].t - r->ev[i].t));
        }
      }
      if (keep) {
        keep->n = r->nev;
        keep->ev = r->ev;
        r->ev = NULL;
        r->nev = 0;
        keep->wmax = out->wmax;
        keep->period = out->period;
      }
    }
    ss_run_free(r);
  }
  qsort(times, (size_t)reps, sizeof *times, cmp);
  out->ms = times[reps / 2];
  return 0;
}

/* key=value,... over a policy (for trying one measure at a time). */
static int parse_policy(const char *text, ss_sim_policy *pol) {
  char buf[256];
  snprintf(buf, sizeof buf, "%s", text);
  for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
    if (!strcmp(tok, "legacy")) {
      ss_sim_policy_legacy(pol);
      continue;
    }
    char *eq = strchr(tok, '=');
    if (!eq) return 1;
    *eq = 0;
    if (!strcmp(tok, "method")) { /* the parameter, not a field of the policy */
      if (strcmp(eq + 1, "bdf") && strcmp(eq + 1, "radau")) return 1;
      mine_method = strcmp(eq + 1, "bdf") ? SS_METHOD_RADAU : SS_METHOD_BDF;
      continue;
    }
    double v = atof(eq + 1);
    if (!strcmp(tok, "arm_restart")) pol->arm_restart = (int)v;
    else if (!strcmp(tok, "init_step")) pol->init_step = v;
    else if (!strcmp(tok, "max_order")) pol->max_order = (int)v;
    else if (!strcmp(tok, "lsetup_every")) pol->lsetup_every = (int)v;
    else if (!strcmp(tok, "jac_every")) pol->jac_every = (int)v;
    else if (!strcmp(tok, "stab_lim")) pol->stab_lim = (int)v;
    else if (!strcmp(tok, "tol_twist")) pol->tol_twist = (int)v;
    else if (!strcmp(tok, "nonlin_conv")) pol->nonlin_conv = v;
    else if (!strcmp(tok, "lin_struct")) pol->lin_struct = (int)v;
    else if (!strcmp(tok, "eta_fixed_max")) pol->eta_fixed_max = v;
    else if (!strcmp(tok, "creep_every")) pol->creep_every = (int)v;
    else return 1;
  }
  return 0;
}

static void print_cmp(const char *name, double M0, double rtol, const cmp_result *r,
                      const seq *ref, const cmp_result *base) {
  printf("%-7s %6.0f %-6g %8.1f %8ld %8ld %7ld %7ld %6ld %11.2e %11.2e %4s %8.1e",
         name, M0, rtol, r->ms, r->st.steps, r->st.rhs_evals, r->st.jac_evals,
         r->st.lin_setups, r->st.restarts, r->wmax - ref->wmax, r->period - ref->period,
         r->same ? "same" : "DIFF", r->dt_ev);
  if (base)
    printf("  steps %.2fx, time %.2fx", (double)r->st.steps / (double)base->st.steps,
           r->ms / base->ms);
  printf("\n");
}

static int run_compare(const ss_sim_policy *mine, int reps, double only_rtol) {
  ss_sim_policy legacy, def;
  ss_sim_policy_legacy(&legacy);
  ss_sim_policy_default(&def);
  printf("10 s transients, the integrator's policy before issue 15 (legacy) and today's (new),\n"
         "median CPU time of %d runs alternating; errors and the event sequence against "
         "today's policy at rtol 1e-11 (atol 1e-12)\n",
         reps);
  printf("%-7s %6s %-6s %8s %8s %8s %7s %7s %6s %11s %11s %4s %8s\n", "policy", "M0", "rtol",
         "cpu ms", "steps", "rhs", "jac", "setups", "rst", "err max w1", "err period", "evts",
         "max dt");
  double M0s[2] = {15300, 17000}, rtols[2] = {1e-6, 1e-8};
  int rc = 0, nk = 2;
  if (only_rtol > 0) rtols[0] = only_rtol, nk = 1;
  for (int m = 0; m < 2 && !rc; m++) {
    seq ref = {0};
    cmp_result rr;
    rc = run_policy(M0s[m], 1e-11, 1e-12, mine, mine_method, 1, NULL, &ref, &rr);
    if (rc) break;
    printf("reference M0 %.0f: max w1 %.9f rad/s, period %.9f s, %zu events, %ld steps\n",
           M0s[m], ref.wmax, ref.period, ref.n, rr.st.steps);
    for (int k = 0; k < nk && !rc; k++) {
      cmp_result a, b;
      /* interleaved, so that a change of the machine's speed hits both */
      rc = run_policy(M0s[m], rtols[k], 1e-10, &legacy, SS_METHOD_BDF, 1, &ref, NULL, &a) ||
           run_policy(M0s[m], rtols[k], 1e-10, mine, mine_method, 1, &ref, NULL, &b);
      double ta[15], tb[15];
      for (int i = 0; i < reps && !rc; i++) {
        cmp_result x;
        rc = run_policy(M0s[m], rtols[k], 1e-10, &legacy, SS_METHOD_BDF, 1, NULL, NULL, &x);
        ta[i] = x.ms;
        if (!rc) rc = run_policy(M0s[m], rtols[k], 1e-10, mine, mine_method, 1, NULL, NULL, &x);
        tb[i] = x.ms;
      }
      if (rc) break;
      qsort(ta, (size_t)reps, sizeof *ta, cmp);
      qsort(tb, (size_t)reps, sizeof *tb, cmp);
      a.ms = ta[reps / 2];
      b.ms = tb[reps / 2];
      print_cmp("legacy", M0s[m], rtols[k], &a, &ref, NULL);
      print_cmp("new", M0s[m], rtols[k], &b, &ref, &a);
    }
    free(ref.ev);
  }
  ss_sim_set_policy(NULL, NULL); /* the built-in choice */
  return rc;
}

/* ---- Step profile (--profile): where the steps and the time go ---------- */

/* Phases of a step, by its modes and the smallest slip of a sliding wheel at
 * the step's end. */
enum { PH_STUCK, PH_FLAT, PH_CREEP, PH_D2, PH_D3, PH_SLIP, NPH };
static const char *const ph_name[NPH] = {
    "both wheels stuck", "s < b (flat zone, waiting)", "b .. 10 b (creep)",
    "10 b .. 100 b", "100 b .. 1000 b", ">= 1000 b (slip)"};

#define AFTER_RESTART 50

typedef struct profile {
  const ss_params *p;
  long steps[NPH], after[NPH], rhs[NPH], jac[NPH], setups[NPH], order_sum[NPH];
  double ms[NPH];
  ss_step_info last;
  double t_last; /* wall clock at the end of the previous observer call */
} profile;

static int phase_of(const ss_params *p, const int mode[2], const double *y) {
  double q = INFINITY;
  for (int w = 0; w < 2; w++)
    if (mode[w] != SS_STUCK) q = fmin(q, fabs(p->r * y[SS_Z1 + w]));
  if (isinf(q)) return PH_STUCK;
  if (q < p->b) return PH_FLAT;
  if (q < 10 * p->b) return PH_CREEP;
  if (q < 100 * p->b) return PH_D2;
  if (q < 1000 * p->b) return PH_D3;
  return PH_SLIP;
}

static int profile_step(void *ud, const ss_integrator *it, double t0, double t1) {
  (void)t0;
  profile *pr = ud;
  double now = cpu_ms();
  ss_step_info si;
  ss_integrator_step_info(it, &si);
  double y[SS_NY];
  if (ss_integrator_dky(it, t1, 0, y)) return SS_ESOLVER;
  int ph = phase_of(pr->p, ss_integrator_state(it)->mode, y);
  long new_steps = si.st.steps - pr->last.st.steps;
  pr->steps[ph] += new_steps;
  if (new_steps > 0 && si.steps_since_restart <= AFTER_RESTART) pr->after[ph] += new_steps;
  pr->order_sum[ph] += new_steps * si.order;
  pr->rhs[ph] += si.st.rhs_evals - pr->last.st.rhs_evals;
  pr->jac[ph] += si.st.jac_evals - pr->last.st.jac_evals;
  pr->setups[ph] += si.st.lin_setups - pr->last.st.lin_setups;
  pr->ms[ph] += now - pr->t_last;
  pr->last = si;
  pr->t_last = cpu_ms();
  return SS_OK;
}

static int run_profile(double M0, double rtol) {
  ss_params p;
  ss_params_default(&p);
  p.M0 = M0;
  p.rtol = rtol;
  p.method = mine_method;
  profile pr = {.p = &p};
  ss_sim_state s0;
  ss_sim_state_initial(&p, &s0);
  ss_integrator *it;
  ss_error e;
  int why, rc = ss_integrator_new_transient(&p, &s0, 0, &it, &e);
  if (rc) {
    fprintf(stderr, "%s\n", e.msg);
    return 1;
  }
  ss_integrator_set_observer(it, profile_step, NULL, &pr);
  double t0 = cpu_ms();
  pr.t_last = t0;
  rc = ss_integrator_advance(it, 10, NULL, NULL, &why, &e);
  double total = cpu_ms() - t0;
  if (rc) {
    fprintf(stderr, "M0 %g: %s\n", M0, e.msg);
    ss_integrator_free(it);
    return 1;
  }
  const ss_stats *st = ss_integrator_stats(it);
  printf("step profile, 10 s transient, M0 = %g Nm, rtol %g: %ld steps, %ld restarts, %ld events, "
         "%.1f ms CPU (with the profile's own cost)\n",
         M0, rtol, st->steps, st->restarts, st->events, total);
  printf("%-28s %8s %6s %9s %8s %7s %7s %9s %6s\n", "phase (smallest sliding slip)", "steps", "%",
         "<=50 rst", "rhs", "jac", "setups", "cpu ms", "order");
  long sum[6] = {0};
  double ms = 0;
  for (int k = 0; k < NPH; k++) {
    printf("%-28s %8ld %6.1f %9ld %8ld %7ld %7ld %9.1f %6.2f\n", ph_name[k], pr.steps[k],
           100.0 * (double)pr.steps[k] / (double)st->steps, pr.after[k], pr.rhs[k], pr.jac[k],
           pr.setups[k], pr.ms[k], pr.steps[k] ? (double)pr.order_sum[k] / (double)pr.steps[k] : 0);
    sum[0] += pr.steps[k], sum[1] += pr.after[k], sum[2] += pr.rhs[k], sum[3] += pr.jac[k];
    sum[4] += pr.setups[k];
    ms += pr.ms[k];
  }
  printf("%-28s %8ld %6.1f %9ld %8ld %7ld %7ld %9.1f\n", "total", sum[0], 100.0, sum[1], sum[2],
         sum[3], sum[4], ms);
  ss_integrator_free(it);
  return 0;
}

int main(int argc, char **argv) {
  /* --policy k=v,... changes today's policy for this run (experiments) */
  ss_sim_policy mine;
  ss_sim_policy_default(&mine);
  if (argc > 2 && strcmp(argv[1], "--policy") == 0) {
    ss_error e;
    if (parse_policy(argv[2], &mine) || ss_sim_set_policy(&mine, &e)) {
      fprintf(stderr, "--policy %s: expected [legacy,]key=value,... of method (bdf, radau), arm_restart, init_step, "
              "max_order, lsetup_every, jac_every, stab_lim, tol_twist, lin_struct, nonlin_conv, "
              "eta_fixed_max, creep_every in range\n", argv[2]);
      return 2;
    }
    argc -= 2;
    argv += 2;
  }
  if (argc > 1 && strcmp(argv[1], "--compare") == 0)
    return run_compare(&mine, argc > 2 && atoi(argv[2]) > 0 ? atoi(argv[2]) : 5,
                       argc > 3 ? atof(argv[3]) : 0);
  if (argc > 1 && strcmp(argv[1], "--profile") == 0) {
    ss_sim_set_policy(&mine, NULL); /* ss_integrator_new's own is the shooting policy */
    double rtol = argc > 2 ? atof(argv[2]) : 1e-8;
    if (!(rtol > 0)) {
      fprintf(stderr, "rtol %s: expected a positive number\n", argv[2]);
      return 2;
    }
    int rc = run_profile(15300, rtol);
    printf("\n");
    return rc || run_profile(17000, rtol);
  }
  int json = argc > 1 && strcmp(argv[1], "--json") == 0;
  int reps = 7;
  result ref, r;
  if (measure(1e-11, 1e-12, 1, &ref)) return 1;
  double rtols[] = {1e-6, 1e-8};
  if (!json) {
    printf("paper case, 10 s transient (M0 = 15300 Nm, Km = -10000 Nms/rad), median of %d runs\n",
           reps);
    printf("reference rtol 1e-11: w1 over [5,10] s in [%.9f, %.9f] rad/s, period %.9f s, %ld "
           "events\n",
           ref.wmin, ref.wmax, ref.period, ref.events);
    printf("%-8s %10s %8s %8s %7s %7s %11s %11s %11s\n", "rtol", "time ms", "steps", "rhs",
           "jac", "events", "err max w1", "err min w1", "err period");
  }
  for (size_t i = 0; i < sizeof rtols / sizeof rtols[0]; i++) {
    if (measure(rtols[i], 1e-10, reps, &r)) return 1;
    if (json)
      printf("{\"tool\": \"stickslip\", \"method\": \"Radau IIA + events\", \"rtol\": %g, "
             "\"ms\": %.3f, \"steps\": %ld, \"rhs\": %ld, \"events\": %ld, \"wmax\": %.12g, "
             "\"wmin\": %.12g, \"period\": %.12g, \"ref_wmax\": %.12g, \"ref_wmin\": %.12g, "
             "\"ref_period\": %.12g}\n",
             rtols[i], r.ms, r.steps, r.rhs, r.events, r.wmax, r.wmin, r.period, ref.wmax,
             ref.wmin, ref.period);
    else
      printf("%-8g %10.2f %8ld %8ld %7ld %7ld %11.2e %11.2e %11.2e\n", rtols[i], r.ms, r.steps,
             r.rhs, r.jac, r.events, r.wmax - ref.wmax, r.wmin - ref.wmin, r.period - ref.period);
  }
  return 0;
}
