/* Large speeds (issue 15): with Km = 0 the motor torque does not fall as the
 * drive speeds up, both wheels slip away and spin up to about 400 rad/s in
 * 10 s while the axle keeps oscillating.  The twist is a small difference of
 * two large angles, so error weights rtol |angle| let it drift (at the
 * default rtol 1e-8 its late amplitude came out 6% low); the tolerances act
 * on the twists and the twist rates, and the default is accurate there:
 * the late axle twist within 0.1% of a run at rtol 1e-11. */
#include "simtest.h"

static void late_twist(double rtol, double atol, double *mn, double *mx, double *end, double *w) {
  ss_params p;
  ss_params_default(&p);
  p.Km = 0;
  if (rtol > 0) {
    p.rtol = rtol;
    p.atol = atol;
  }
  ss_run *r = run_case(&p, 10);
  extremes(r, "twist", 9, 10, mn, mx);
  const ss_series_info *tw = ss_series_find("twist");
  *end = ss_series_value(r, tw, r->n - 1);
  *w = ss_abs_rate(&p, 0, r->y + (r->n - 1) * SS_NY);
  printf("rtol %-6g: twist over [9, 10] s in [%.9e, %.9e] rad, at 10 s %.9e rad, w1 %.3f rad/s, "
         "%ld steps\n",
         p.rtol, *mn, *mx, *end, *w, r->st.steps);
  ss_run_free(r);
}

int main(void) {
  double rmn, rmx, rend, rw, mn, mx, end, w;
  late_twist(1e-11, 1e-12, &rmn, &rmx, &rend, &rw);
  late_twist(0, 0, &mn, &mx, &end, &w); /* the defaults */
  CHECK(rw > 400 && w > 400, "the wheels must spin up: w1 %.3f, %.3f rad/s", rw, w);
  double amp = rmx - rmn;
  CHECK(amp > 1e-2, "the axle must keep oscillating: amplitude %.3g rad", amp);
  double da = (mx - mn) / amp - 1;
  printf("late amplitude %+.3g relative, extremes %+.3g %+.3g of the amplitude\n", da,
         (mn - rmn) / amp, (mx - rmx) / amp);
  CHECK(fabs(da) < 1e-3, "late twist amplitude off by %.3g", da);
  CHECK(fabs(mn - rmn) < 1e-3 * amp && fabs(mx - rmx) < 1e-3 * amp,
        "late twist extremes [%.9e, %.9e], reference [%.9e, %.9e]", mn, mx, rmn, rmx);
  CHECK(fabs(end - rend) < 2e-3 * amp, "twist at 10 s %.9e, reference %.9e", end, rend);
  return check_result("spinup");
}
