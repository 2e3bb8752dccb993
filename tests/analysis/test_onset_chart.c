/* The onset of stick-slip from the continued curves (ss_onset_chart_compute) against today's
 * scan of one branch per row (ss_onset_curve), kept as the check: at Km = -14000, -10000 and
 * -6000 the Hopf point, the fold of cycles and the lowest stable stick-slip cycle agree within
 * the scan's location tolerances (the fold is located on a branch by the vertex of a parabola
 * through three points, to about 0.2 Nm; the NS point by the secant rule, to about 0.05 Nm);
 * at -14000, where the scan followed its branch up to 30% above the Hopf point without a stable
 * stick-slip cycle, the chart's NS curve lies beyond that. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "stickslip/analysis.h"

int main(void) {
  ss_params p;
  ss_params_default(&p);
  const ss_param_info *M0 = ss_param_find("M0"), *Km = ss_param_find("Km");
  ss_onset_opts o;
  ss_onset_opts_default(&o);
  o.threads = 2;
  o.probes = 0;
  ss_c2c_opts co;
  ss_c2c_opts_default(&co);
  co.ds_max = 0.08;
  ss_error e = {0, ""};
  ss_onset_chart C;
  int rc = ss_onset_chart_compute(&p, M0, Km, -14000, -6000, 3, &o, &co, &C, &e);
  CHECK(rc == SS_OK && C.rows.n == 3, "chart: %s", e.msg);
  ss_onset O;
  int ro = ss_onset_curve(&p, M0, Km, -14000, -6000, 3, &o, &O, &e);
  CHECK(ro == SS_OK && O.n == 3, "scan: %s", e.msg);
  if (rc || ro) return check_result("test_onset_chart");
  CHECK(C.have_lpc && C.have_ns, "both curves: %s / %s", C.why_lpc, C.why_ns);
  CHECK(!isnan(C.r1_x2) && C.r1_x2 > -8000 && C.r1_x2 < -7000,
        "the NS curve ends on the fold curve (R1) between Km -8000 and -7000: %g", C.r1_x2);
  for (int i = 0; i < 3; i++) {
    const ss_onset_point *a = &C.rows.pt[i], *b = &O.pt[i];
    printf("Km %g: Hopf %.3f / %.3f, fold %.3f / %.3f, stick-slip from %.3f (%d) / %.3f (%d)\n",
           a->x2, a->hopf, b->hopf, a->fold, b->fold, a->stick_min, a->stick_kind, b->stick_min,
           b->stick_kind);
    CHECK(a->status == SS_OK && b->status == SS_OK, "rows: %s / %s", a->msg, b->msg);
    CHECK_NEAR(a->x2, b->x2, 0);
    CHECK_NEAR(a->hopf, b->hopf, 1e-6);
    CHECK(a->subcritical == b->subcritical, "criticality %d / %d", a->subcritical, b->subcritical);
    CHECK_NEAR(a->fold, b->fold, 0.3);
    if (isnan(b->stick_min)) {
      /* the scan found none up to hopf (1 + margin_max) */
      CHECK(a->stick_min > b->hopf * (1 + o.margin_max), "beyond the scan's reach: %g",
            a->stick_min);
    } else {
      CHECK(a->stick_kind == b->stick_kind, "bounded by %d / %d", a->stick_kind, b->stick_kind);
      CHECK_NEAR(a->stick_min, b->stick_min, a->stick_kind == SS_CP_NS ? 0.05 : 0.3);
      CHECK_NEAR(a->band, b->band, a->stick_kind == SS_CP_NS ? 0.05 : 0.3);
    }
  }
  ss_onset_free(&O);
  ss_onset_chart_free(&C);
  return check_result("test_onset_chart");
}
