/* Test 6: the paper case (M0 = 15300 Nm, Km = -10000 Nms/rad, eq 19 start)
 * settles into a sustained stick-slip oscillation: every cycle wheel 1's
 * speed comes down to v/r and sticks there, then slips up to a peak (the
 * paper reads about 4.4 rad/s off its Simulink run; this model gives about
 * 4.12, see doc/studies.md section 2); the cycle repeats with a steady period; the
 * stick/slip event count grows in proportion to the simulated time. */
#include "simtest.h"

int main(void) {
  ss_params p;
  ss_params_default(&p);
  ss_run *r5 = run_case(&p, 5), *r10 = run_case(&p, 10);
  double mn, mx;
  extremes(r10, "w1", 5, 10, &mn, &mx);
  printf("w1 over [5, 10] s: %.9f .. %.9f rad/s\n", mn, mx);
  CHECK_NEAR(mn, p.v / p.r, 1e-9);
  CHECK(mx > 4.0 && mx < 4.5, "peak of w1 %.6f", mx);
  /* Stick entries of wheel 1 in [5, 10]: one per cycle, evenly spaced. */
  double t[200] = {0};
  int n = 0;
  for (size_t i = 0; i < r10->nev && n < 200; i++)
    if (r10->ev[i].wheel == 0 && r10->ev[i].kind == SS_EV_STICK && r10->ev[i].t >= 5)
      t[n++] = r10->ev[i].t;
  CHECK(n >= 25, "only %d stick phases of wheel 1 in [5, 10] s", n);
  if (n >= 2) { /* the spacing needs two entries (and t[n - 1] one) */
    double mean = (t[n - 1] - t[0]) / (n - 1), dev = 0;
    for (int i = 1; i < n; i++) dev = fmax(dev, fabs(t[i] - t[i - 1] - mean));
    printf("wheel 1 sticks %d times in [5, 10] s, period %.6f s (max deviation %.2g s)\n", n,
           mean, dev);
    CHECK(dev < 0.01 * mean, "stick spacing varies by %.3g s of %.4g s", dev, mean);
  }
  /* Each stick phase holds w1 at exactly v/r: the output point nearest the
   * middle of each phase (from its stick entry to wheel 1's next break-away)
   * must be a stuck one, with w1 = v/r.  Every phase is checked: one whose
   * middle is not stuck, or that never ends, fails. */
  int sampled = 0;
  for (int i = 0; i < n; i++) {
    double tb = NAN;
    for (size_t j = 0; j < r10->nev; j++)
      if (r10->ev[j].wheel == 0 && r10->ev[j].kind == SS_EV_BREAK && r10->ev[j].t > t[i]) {
        tb = r10->ev[j].t;
        break;
      }
    if (isnan(tb) && i == n - 1) continue; /* still stuck at the end of the run */
    CHECK(!isnan(tb) && tb - t[i] > 2 * p.dt, "stick phase %d at %.6f s lasts %.3g s", i, t[i],
          tb - t[i]);
    if (isnan(tb)) continue;
    size_t k = ss_run_index(r10, 0.5 * (t[i] + tb));
    CHECK(r10->mode[2 * k] == SS_STUCK, "wheel 1 not stuck at t = %.6f s, inside the phase %.6f .. %.6f s",
          r10->t[k], t[i], tb);
    CHECK_NEAR(ss_abs_rate(&p, 0, r10->y + k * SS_NY), p.v / p.r, 1e-12);
    sampled++;
  }
  CHECK(sampled >= n - 1 && sampled >= 24, "stick phases sampled: %d of %d", sampled, n);
  /* The event count grows with the simulated time; the 5 s run is the start
   * of the 10 s run (same events up to 5 s). */
  size_t e5 = r5->nev, e10 = r10->nev;
  printf("events: %zu in 5 s, %zu in 10 s\n", e5, e10);
  CHECK(e10 > e5 * 17 / 10 && e10 < e5 * 23 / 10, "events %zu (5 s) vs %zu (10 s)", e5, e10);
  int same = 1;
  for (size_t i = 0; i < e5 && i < e10; i++)
    if (fabs(r5->ev[i].t - r10->ev[i].t) > 1e-6 || r5->ev[i].kind != r10->ev[i].kind) same = 0;
  CHECK(same, "the 5 s run is not a prefix of the 10 s run");
  ss_run_free(r5);
  ss_run_free(r10);
  return check_result("paper");
}
