/* A run's turning points and integrals recorded on demand (ss_run_turns):
 * a transient of ss_simulate* records none while it integrates (the record
 * cost a fifth of a Radau run's time and two fifths of a BDF run's); the
 * first query integrates the run again and keeps the record, which is bit
 * for bit the one ss_simulate_recorded makes during the run: for a whole
 * run by either method, a run resumed from another's end (its duration not
 * t_req - t0 in floating point), a run halted by ss_simulate_until, and a
 * run the stop flag ended at an arbitrary step. */
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip/sim.h"

/* The two records agree to the bit, series by series. */
static int same_record(const ss_turns *a, const ss_turns *b) {
  for (size_t i = 0; i < ss_series_count(); i++) {
    const ss_turns *x = &a[i], *y = &b[i];
    if (x->n != y->n || x->ci_n != y->ci_n) return 0;
    if (x->n && (memcmp(x->t, y->t, x->n * sizeof *x->t) || memcmp(x->v, y->v, x->n * sizeof *x->v)))
      return 0;
    if (x->ci_n && memcmp(x->ci, y->ci, x->ci_n * sizeof *x->ci)) return 0;
    if (memcmp(&x->ci_end, &y->ci_end, sizeof x->ci_end) ||
        memcmp(&x->ci_tend, &y->ci_tend, sizeof x->ci_tend))
      return 0;
  }
  return 1;
}

/* run (no record yet) against rec (recorded while it ran): the lazy record,
 * the extremes and means read from it. */
static void compare(const char *what, ss_run *run, ss_run *rec) {
  CHECK(run && rec, "%s: both runs", what);
  if (!run || !rec) return;
  CHECK(run->turns == NULL, "%s: no record made while it ran", what);
  CHECK(rec->turns != NULL, "%s: ss_simulate_recorded records", what);
  CHECK(run->st.steps == rec->st.steps && run->nev == rec->nev, "%s: %ld / %ld steps", what,
        run->st.steps, rec->st.steps);
  const ss_turns *t = ss_run_turns(run);
  CHECK(t != NULL && t == run->turns, "%s: ss_run_turns records it", what);
  CHECK(ss_run_turns(run) == t, "%s: and keeps it", what);
  if (t && rec->turns) CHECK(same_record(t, rec->turns), "%s: the record bit for bit", what);
  const ss_series_info *w1 = ss_series_find("w1"), *ms = ss_series_find("Mshaft");
  const ss_series_info *tau1 = ss_series_find("tau1");
  double ta = run->t[0], tb = run->t[run->n - 1];
  double a0 = NAN, a1 = NAN, b0 = NAN, b1 = NAN;
  CHECK(ss_run_extremes(run, w1, ta, tb, &a0, &a1) && ss_run_extremes(rec, w1, ta, tb, &b0, &b1),
        "%s: extremes of w1", what);
  CHECK(a0 == b0 && a1 == b1, "%s: w1 %.17g .. %.17g against %.17g .. %.17g", what, a0, a1, b0, b1);
  ss_run_extremes(run, ms, ta, tb, &a0, &a1);
  ss_run_extremes(rec, ms, ta, tb, &b0, &b1);
  CHECK(a0 == b0 && a1 == b1, "%s: Mshaft's extremes", what);
  double m1 = ss_run_mean(run, tau1, ta, tb), m2 = ss_run_mean(rec, tau1, ta, tb);
  CHECK(m1 == m2 && isfinite(m1), "%s: mean of tau1 %.17g against %.17g", what, m1, m2);
}

typedef struct stopper {
  volatile sig_atomic_t *flag;
  size_t at;
} stopper;

/* Raises the stop flag once the run has done `at` parts of its span. */
static void raise_at(void *user, size_t done, size_t total) {
  (void)total;
  stopper *s = user;
  if (done >= s->at) *s->flag = 1;
}

int main(void) {
  ss_params p;
  ss_params_default(&p);
  ss_error e = {0, ""};
  for (int m = 0; m < 2; m++) {
    p.method = m ? SS_METHOD_BDF : SS_METHOD_RADAU;
    const char *name = m ? "bdf" : "radau";
    char what[64];
    ss_run *run = NULL, *rec = NULL;
    /* a whole run of 2 s */
    CHECK(ss_simulate(&p, 2, NULL, &run, &e) == SS_OK, "%s", e.msg);
    CHECK(ss_simulate_recorded(&p, NULL, 2, NULL, NULL, NULL, &rec, &e) == SS_OK, "%s", e.msg);
    snprintf(what, sizeof what, "%s, 2 s", name);
    compare(what, run, rec);
    /* resumed from its end for 0.7 s: 2 + 0.7 - 2 is not 0.7 */
    ss_run *run2 = NULL, *rec2 = NULL;
    CHECK(ss_simulate_from(&p, &run->end, 0.7, NULL, &run2, &e) == SS_OK, "%s", e.msg);
    CHECK(ss_simulate_recorded(&p, &rec->end, 0.7, NULL, NULL, NULL, &rec2, &e) == SS_OK, "%s",
          e.msg);
    CHECK(run2->t_req - run2->start.t != 0.7, "the resumed duration is not t_req - t0");
    snprintf(what, sizeof what, "%s, resumed", name);
    compare(what, run2, rec2);
    ss_run_free(run), ss_run_free(rec), ss_run_free(run2), ss_run_free(rec2);
    /* halted after the step that reaches 1.234 s (what save replays) */
    run = rec = NULL;
    CHECK(ss_simulate_until(&p, 3, 1.234, NULL, &run, &e) == SS_OK && run->partial, "%s", e.msg);
    ss_run *whole = NULL;
    CHECK(ss_simulate_recorded(&p, NULL, 3, NULL, NULL, NULL, &whole, &e) == SS_OK, "%s", e.msg);
    const ss_turns *t = ss_run_turns(run);
    CHECK(t != NULL, "%s: the halted run's record", name);
    /* its record is the whole run's up to where it halted: the same first
     * reversals of w1 */
    size_t iw = (size_t)(ss_series_find("w1") - ss_series_at(0));
    if (t) {
      size_t n = t[iw].n;
      CHECK(n > 10 && n <= whole->turns[iw].n, "%s: %zu reversals of w1", name, n);
      CHECK(memcmp(t[iw].v, whole->turns[iw].v, (n - 1) * sizeof(double)) == 0,
            "%s: the halted run's reversals are the whole run's", name);
    }
    ss_run_free(run);
    /* ended by the stop flag at about 40% of its span, at whatever step */
    volatile sig_atomic_t flag = 0;
    stopper st = {&flag, SS_RUN_PARTS * 2 / 5};
    ss_sim_state s0;
    ss_sim_state_initial(&p, &s0);
    run = NULL;
    CHECK(ss_simulate_progress(&p, &s0, 3, &flag, raise_at, &st, &run, &e) == SS_EINTR && run &&
              run->partial,
          "%s: stopped", name);
    if (run) {
      CHECK(run->t_reached > 1 && run->t_reached < 2, "%s: stopped at %g s", name, run->t_reached);
      /* the same run recorded: halted where the flag stopped the first */
      rec = NULL;
      CHECK(ss_simulate_until(&p, 3, run->t_reached, NULL, &rec, &e) == SS_OK, "%s", e.msg);
      CHECK(rec->t_reached == run->t_reached && rec->st.steps == run->st.steps,
            "%s: until replays the stopped run", name);
      t = ss_run_turns(run);
      const ss_turns *u = ss_run_turns(rec);
      CHECK(t && u && same_record(t, u), "%s: the stopped run's record", name);
      if (t) {
        size_t n = t[iw].n;
        CHECK(n > 10 && n <= whole->turns[iw].n &&
                  memcmp(t[iw].v, whole->turns[iw].v, (n - 1) * sizeof(double)) == 0 &&
                  memcmp(t[iw].t, whole->turns[iw].t, (n - 1) * sizeof(double)) == 0,
              "%s: the stopped run's reversals are the whole run's", name);
      }
      ss_run_free(rec);
    }
    ss_run_free(run), ss_run_free(whole);
  }
  /* a run built by hand has no record and gets none */
  ss_run *h = calloc(1, sizeof *h);
  CHECK(h && ss_run_turns(h) == NULL, "a hand-built run: no record");
  free(h);
  return check_result("turns_lazy");
}
