/* The integrator's policy (issue 15): transients take the Radau method
 * (parameter method radau), in fewer than half BDF's steps, to the same event sequence,
 * max w1 and event times within BDF's error; under BDF the Jacobian and
 * set-up every step while a wheel creeps (creep_every) takes fewer steps
 * than without it and leaves the answer where it was; a policy out of
 * range is refused and changes nothing; the periodic-orbit code's
 * integrators take BDF and restart at arming (the shooting policy). */
#include <string.h>

#include "simtest.h"

static ss_run *run_for(const ss_params *p, const ss_sim_policy *pol, double T) {
  ss_error e;
  if (ss_sim_set_policy(pol, &e)) {
    fprintf(stderr, "%s\n", e.msg);
    exit(1);
  }
  return run_case(p, T);
}
static ss_run *run_with(const ss_params *p, const ss_sim_policy *pol) {
  return run_for(p, pol, 10);
}

/* 10 s of p under policy a and of q under b: b in at most `ratio` a's steps, the same
 * events (wheel and kind) at times within 2e-5 s, max and min w1 over
 * [5, 10] s within 5e-6 rad/s, max w1 at the converged 4.119133. */
static void compare(const ss_params *p, const ss_params *q, const ss_sim_policy *pa,
                    const ss_sim_policy *pb, double ratio, const char *what) {
  ss_run *a = run_with(p, pa), *b = run_with(q, pb);
  printf("%s: %ld and %ld steps, %zu and %zu events\n", what, a->st.steps, b->st.steps, a->nev,
         b->nev);
  CHECK(b->st.steps < ratio * a->st.steps, "%s: steps %ld against %ld", what, b->st.steps,
        a->st.steps);
  CHECK(a->nev == b->nev, "%s: events %zu and %zu", what, a->nev, b->nev);
  double dt = 0;
  for (size_t i = 0; i < a->nev && i < b->nev; i++) {
    CHECK(a->ev[i].wheel == b->ev[i].wheel && a->ev[i].kind == b->ev[i].kind,
          "%s, event %zu: wheel %d kind %d, wheel %d kind %d", what, i, a->ev[i].wheel,
          a->ev[i].kind, b->ev[i].wheel, b->ev[i].kind);
    dt = fmax(dt, fabs(a->ev[i].t - b->ev[i].t));
  }
  CHECK(dt < 2e-5, "%s: event times differ by up to %g s", what, dt);
  double mn[2], mx[2];
  extremes(a, "w1", 5, 10, &mn[0], &mx[0]);
  extremes(b, "w1", 5, 10, &mn[1], &mx[1]);
  CHECK_NEAR(mx[1], 4.119133, 5e-6);
  CHECK_NEAR(mx[1], mx[0], 5e-6);
  CHECK_NEAR(mn[1], mn[0], 5e-6);
  ss_run_free(a);
  ss_run_free(b);
}

int main(void) {
  ss_params p;
  ss_params_default(&p);
  ss_sim_policy def, off, bad, now;
  ss_sim_policy_default(&def);
  CHECK(p.method == SS_METHOD_RADAU, "default method %g", p.method);
  CHECK(def.creep_every == 1, "default creep_every %d", def.creep_every);
  off = def;
  off.creep_every = 0;
  ss_params pb = p;
  pb.method = SS_METHOD_BDF;
  bad = def;
  bad.creep_every = -1;
  ss_error e;
  CHECK(ss_sim_set_policy(&bad, &e) == SS_EINVAL, "creep_every -1 accepted");
  ss_sim_get_policy(&now);
  CHECK(memcmp(&now, &def, sizeof now) == 0, "a refused policy changed the policy");

  /* 83 852 and 38 466 steps when this test was written */
  compare(&pb, &p, &def, &def, 0.5, "the Radau method against BDF");
  /* 93 458 and 83 852 steps */
  compare(&pb, &pb, &off, &def, 0.93, "BDF with creep_every 1 against without");
  {
    ss_run *a = run_with(&pb, &off), *b = run_with(&pb, &def);
    CHECK(b->st.jac_evals > a->st.jac_evals, "Jacobians %ld, %ld", b->st.jac_evals,
          a->st.jac_evals);
    ss_run_free(a);
    ss_run_free(b);
  }

  /* the built-in choice (NULL): transients on the default policy, the
   * integrators of the periodic-orbit code on the shooting one, which is
   * the default with a restart where a slip leaves the flat zone */
  ss_sim_policy sh;
  ss_sim_policy_shooting(&sh);
  CHECK(sh.arm_restart == 1, "shooting policy without the arming restart");
  sh.arm_restart = def.arm_restart;
  CHECK(memcmp(&sh, &def, sizeof sh) == 0, "the shooting policy differs from the default in more");
  CHECK(ss_sim_set_policy(NULL, &e) == SS_OK, "%s", e.msg);
  ss_sim_get_policy(&now);
  CHECK(memcmp(&now, &def, sizeof now) == 0, "NULL did not restore the default policy");
  ss_run *c = run_for(&pb, &def, 1); /* a BDF transient: the integrator's method */
  ss_sim_set_policy(NULL, NULL);
  ss_sim_state s0;
  ss_sim_state_initial(&p, &s0);
  ss_integrator *it = NULL;
  int why = 0;
  CHECK(ss_integrator_new(&p, &s0, 0, &it, &e) == SS_OK, "%s", e.msg);
  CHECK(it && ss_integrator_advance(it, 1, NULL, NULL, &why, &e) == SS_OK, "%s", e.msg);
  if (it) {
    const ss_stats *st = ss_integrator_stats(it);
    /* 54 and 36 restarts in 1 s (54 events) when this test was written */
    CHECK(st->restarts > c->st.restarts, "restarts: integrator %ld, transient %ld", st->restarts,
          c->st.restarts);
    CHECK(st->events == c->st.events, "events: integrator %ld, transient %ld", st->events,
          c->st.events);
    ss_integrator_free(it);
  }
  ss_run_free(c);
  return check_result("policy");
}
