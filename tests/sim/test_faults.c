/* Failures are errors with the time and the cause, never silent truncated
 * results: the chattering guard, the step limit, the output-point limit, an
 * exploding system, the caller's stop flag.  And the regularised treatment
 * approaches the exact one as eps shrinks. */
#include <string.h>

#include "simtest.h"

static int attempt(ss_params *p, double tend, const volatile sig_atomic_t *stop, ss_run **r,
                   ss_error *e) {
  *r = NULL;
  e->msg[0] = 0;
  return ss_simulate(p, tend, stop, r, e);
}

#define HAS(msg, part) CHECK(strstr((msg), (part)) != NULL, "message '%s' lacks '%s'", (msg), (part))

int main(void) {
  ss_params p;
  ss_run *r;
  ss_error e;

  /* Chattering guard: 5 events of one wheel within 1 s stop the run. */
  ss_params_default(&p);
  p.chat_n = 5;
  p.chat_window = 1;
  CHECK(attempt(&p, 10, NULL, &r, &e) == SS_ECHATTER, "chattering not caught");
  HAS(e.msg, "chattering: wheel ");
  HAS(e.msg, "5 mode events within 1 s up to t = ");
  CHECK(r && r->partial && r->t_reached < 1, "partial result expected");
  ss_run_free(r);

  /* Step limit. */
  ss_params_default(&p);
  p.maxsteps = 100;
  CHECK(attempt(&p, 1, NULL, &r, &e) == SS_ELIMIT, "step limit not enforced");
  HAS(e.msg, "maxsteps = 100 steps and reached only t = ");
  CHECK(r && r->partial && r->st.steps <= 101, "steps %ld", r ? r->st.steps : -1);
  ss_run_free(r);

  /* Output-point limit: refused before any work, nothing allocated. */
  ss_params_default(&p);
  p.dt = 1e-7;
  CHECK(attempt(&p, 10, NULL, &r, &e) == SS_ELIMIT && r == NULL, "point limit");
  HAS(e.msg, "needs 100000001 output points; the limit is maxpoints = 2000000");

  /* A motor line rising with speed makes the drive run away: the method
   * fails, and the error says when and why (the Radau method of transients;
   * CVODE's BDF with CVODE's reason too). */
  ss_params_default(&p);
  p.Km = 1e6;
  CHECK(attempt(&p, 10, NULL, &r, &e) == SS_ESOLVER, "explosion not reported");
  HAS(e.msg, "the Radau method failed at t = ");
  HAS(e.msg, "the drive runs away");
  CHECK(r && r->partial, "partial result expected");
  ss_run_free(r);
  p.method = SS_METHOD_BDF;
  CHECK(attempt(&p, 10, NULL, &r, &e) == SS_ESOLVER, "explosion not reported (BDF)");
  HAS(e.msg, "CVODE failed at t = ");
  HAS(e.msg, "CV_");
  HAS(e.msg, "the drive runs away");
  CHECK(r && r->partial, "partial result expected");
  ss_run_free(r);

  /* Bad end time. */
  ss_params_default(&p);
  CHECK(attempt(&p, -1, NULL, &r, &e) == SS_EINVAL && r == NULL, "negative end time");
  HAS(e.msg, "end time -1 s");

  /* The stop flag: set before the start, the run stops after one step with
   * a partial result. */
  volatile sig_atomic_t stop = 1;
  ss_params_default(&p);
  CHECK(attempt(&p, 10, &stop, &r, &e) == SS_EINTR, "stop flag ignored");
  CHECK(r && r->partial && r->n >= 1 && r->t_reached < 1, "partial result expected");
  HAS(e.msg, "interrupted at t = ");
  ss_run_free(r);

  /* Regularised law: no events, and the attractor approaches the exact
   * one as eps shrinks. */
  ss_params_default(&p);
  ss_run *ex = run_case(&p, 10);
  double emn, emx;
  extremes(ex, "w1", 5, 10, &emn, &emx);
  double prev = INFINITY;
  double eps[3] = {1e-3, 1e-4, 1e-5};
  for (int i = 0; i < 3; i++) {
    ss_params q = p;
    q.friction = SS_FRICTION_REGULARISED;
    q.eps = eps[i];
    ss_run *rr = run_case(&q, 10);
    double mn, mx;
    extremes(rr, "w1", 5, 10, &mn, &mx);
    double d = fabs(mx - emx);
    printf("regularised eps %g: w1 in [%.6f, %.6f], exact [%.6f, %.6f], %zu events\n", eps[i], mn,
           mx, emn, emx, rr->nev);
    CHECK(rr->nev == 0, "regularised run logged events");
    CHECK(d < prev, "eps %g no closer to the exact peak: %.3g", eps[i], d);
    CHECK(mn < emn, "regularised wheel must creep below v/r: %.9f", mn);
    prev = d;
    ss_run_free(rr);
  }
  CHECK(prev < 2e-4, "eps 1e-5 peak differs by %.3g", prev);
  ss_run_free(ex);
  return check_result("faults");
}
