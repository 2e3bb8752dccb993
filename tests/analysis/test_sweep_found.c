/* ss_sweep_find_transitions (src/analysis/ana_found.c): at Km = -5000 Nms/rad a
 * sweep of M0 from 12000 to 16000 Nm (9 points) has two folds of steady
 * states (the first at 13459.96 Nm) and one stability boundary between them;
 * the grown arrays hold what ss_sweep_transitions finds into fixed ones, and
 * a limit below what there is gives SS_ELIMIT with the first ones kept. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "stickslip/analysis.h"

int main(void) {
  ss_error e = {0, ""};
  ss_sweep_spec sp;
  ss_sweep_spec_default(&sp);
  CHECK(ss_param_set(&sp.base, ss_param_find("Km"), -5000, &e) == SS_OK, "%s", e.msg);
  sp.p1 = ss_param_find("M0");
  sp.from1 = 12000, sp.to1 = 16000, sp.n1 = 9;
  sp.threads = 1;
  ss_sweep_result r;
  CHECK(ss_sweep_run(&sp, &r, &e) == SS_OK, "%s", e.msg);
  const double tol = 4000 * 1e-7;

  ss_boundary b[16];
  ss_fold f[16];
  int nb = 0, nf = 0;
  CHECK(ss_sweep_transitions(&sp, &r, tol, b, 16, &nb, f, 16, &nf, &e) == SS_OK, "%s", e.msg);
  ss_sweep_found t;
  CHECK(ss_sweep_find_transitions(&sp, &r, tol, 1 << 20, &t, &e) == SS_OK, "%s", e.msg);
  CHECK(t.nf == 2 && t.nb == 1 && nf == 2 && nb == 1, "folds %d (fixed %d), boundaries %d (%d)",
        t.nf, nf, t.nb, nb);
  if (t.nf == 2 && t.nb == 1) {
    CHECK_NEAR(t.f[0].x, 13459.96, 0.01);
    CHECK(t.f[0].x == f[0].x && t.f[1].x == f[1].x && t.b[0].x == b[0].x,
          "the same transitions: %.17g %.17g %.17g", t.f[0].x, t.f[1].x, t.b[0].x);
    CHECK(t.f[0].x < t.b[0].x && t.b[0].x < t.f[1].x, "the boundary lies between the folds");
    CHECK(t.b[0].destabilising && t.b[0].state_index == 0, "state 1 loses stability");
  }
  ss_sweep_found_free(&t);
  CHECK(t.b == NULL && t.f == NULL && t.nb == 0 && t.nf == 0, "freed and cleared");

  e = (ss_error){0, ""};
  int rc = ss_sweep_find_transitions(&sp, &r, tol, 1, &t, &e);
  CHECK(rc == SS_ELIMIT && e.msg[0], "a limit of 1: rc %d '%s'", rc, e.msg);
  CHECK(t.nf == 1 && t.f && t.f[0].x == f[0].x, "the first fold kept: %d", t.nf);
  ss_sweep_found_free(&t);
  ss_sweep_result_free(&r);
  return check_result("analysis_sweep_found");
}
