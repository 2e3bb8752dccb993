/* The integrator's policy (issue 15): the Jacobian and set-up every step
 * while a wheel creeps (creep_every, in today's default) takes fewer steps
 * than without it and leaves the answer where it was: the same event
 * sequence, max w1 and the events' times within the integration's error;
 * a policy out of range is refused and changes nothing; the periodic-orbit
 * code's integrators restart at arming (the shooting policy). */
#include <string.h>

#include "simtest.h"

static ss_run *run_with(const ss_params *p, const ss_sim_policy *pol) {
  ss_error e;
  if (ss_sim_set_policy(pol, &e)) {
    fprintf(stderr, "%s\n", e.msg);
    exit(1);
  }
  return run_case(p, 10);
}

int main(void) {
  ss_params p;
  ss_params_default(&p);
  ss_sim_policy def, off, bad, now;
  ss_sim_policy_default(&def);
  CHECK(def.creep_every == 1, "default creep_every %d", def.creep_every);
  off = def;
  off.creep_every = 0;
  bad = def;
  bad.creep_every = -1;
  ss_error e;
  CHECK(ss_sim_set_policy(&bad, &e) == SS_EINVAL, "creep_every -1 accepted");
  ss_sim_get_policy(&now);
  CHECK(memcmp(&now, &def, sizeof now) == 0, "a refused policy changed the policy");

  ss_run *a = run_with(&p, &off), *b = run_with(&p, &def);
  /* 93 458 and 83 852 steps when this test was written */
  CHECK(b->st.steps < 0.93 * a->st.steps, "steps %ld with creep_every 1, %ld without",
        b->st.steps, a->st.steps);
  CHECK(b->st.jac_evals > a->st.jac_evals, "Jacobians %ld, %ld", b->st.jac_evals,
        a->st.jac_evals);
  CHECK(a->nev == b->nev, "events %zu and %zu", a->nev, b->nev);
  double dt = 0;
  for (size_t i = 0; i < a->nev && i < b->nev; i++) {
    CHECK(a->ev[i].wheel == b->ev[i].wheel && a->ev[i].kind == b->ev[i].kind,
          "event %zu: wheel %d kind %d, wheel %d kind %d", i, a->ev[i].wheel, a->ev[i].kind,
          b->ev[i].wheel, b->ev[i].kind);
    dt = fmax(dt, fabs(a->ev[i].t - b->ev[i].t));
  }
  CHECK(dt < 2e-5, "event times differ by up to %g s", dt);
  double mn[2], mx[2];
  extremes(a, "w1", 5, 10, &mn[0], &mx[0]);
  extremes(b, "w1", 5, 10, &mn[1], &mx[1]);
  CHECK_NEAR(mx[1], 4.119133, 5e-6);
  CHECK_NEAR(mx[1], mx[0], 5e-6);
  CHECK_NEAR(mn[1], mn[0], 5e-6);
  ss_run_free(a);
  ss_run_free(b);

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
  ss_run *c = run_case(&p, 1);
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
