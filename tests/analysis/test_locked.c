/* Issue 25 item 6: a multiplier is locked (an exact zero: a stuck phase
 * erases its wheel's rate, doc/model.md section 6) only when the cycle has a
 * stuck phase, at most one per wheel that sticks on it; a small multiplier of
 * a cycle without one is free, with its value.  The regularised paper case
 * (no stuck mode: its two multipliers of about 1e-14 were listed as "2 x 0
 * (locked)") and the paper case at tau0 = 0 (no stuck mode: one) against the
 * paper case (both wheels stick: its two exact zeros stay locked) and M0 =
 * 17000 (both wheels stick one after the other: one zero, locked). */
#include "check.h"
#include "stickslip/analysis.h"

static void one(const char *what, ss_params p, int want_locked, int want_small_free) {
  ss_orbit o;
  ss_error e = {0};
  int rc = ss_orbit_find(&p, NULL, NULL, NULL, &o, &e);
  CHECK(rc == SS_OK && o.verdict == SS_ORBIT_CYCLE && o.converged, "%s: %s", what, e.msg);
  int locked = 0, small_free = 0, kinds_locked = 0;
  for (int i = 0; i < o.nmult; i++) {
    if (o.mult_kind[i] == SS_MULT_LOCKED) kinds_locked++;
    if (o.mult_kind[i] == SS_MULT_FREE && o.mult_abs[i] < 1e-9) small_free++;
    if (o.mult_kind[i] == SS_MULT_LOCKED) CHECK(o.mult_abs[i] < 1e-9, "%s: locked |mu| %g", what, o.mult_abs[i]);
  }
  locked = o.n_locked;
  int sticking = (o.nstick[0] > 0) + (o.nstick[1] > 0);
  printf("%s: period %.7g s, stick entries %d and %d, locked %d, small free %d; multipliers", what,
         o.period, o.nstick[0], o.nstick[1], locked, small_free);
  for (int i = 0; i < o.nmult; i++) printf(" %.3g%+.3gi", o.mult_re[i], o.mult_im[i]);
  printf("\n");
  CHECK(locked == kinds_locked, "%s: n_locked %d, %d tagged", what, locked, kinds_locked);
  CHECK(locked <= sticking, "%s: %d locked with %d wheels sticking", what, locked, sticking);
  CHECK(locked == want_locked, "%s: %d locked, want %d", what, locked, want_locked);
  CHECK(small_free == want_small_free, "%s: %d small free multipliers, want %d", what, small_free,
        want_small_free);
  ss_orbit_free(&o);
}

int main(void) {
  ss_params p;
  ss_params_default(&p);
  one("paper case", p, 2, 0);
  ss_params q = p;
  q.M0 = 17000;
  one("M0 17000", q, 1, 0);
  q = p;
  q.friction = SS_FRICTION_REGULARISED;
  one("regularised", q, 0, 2);
  q = p;
  q.tau0 = 0;
  one("tau0 0", q, 0, 1);
  return check_result("locked");
}
