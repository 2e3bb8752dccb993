/* The onset of stick-slip over Km (ss_onset_curve): at the paper's Km =
 * -10000 the Hopf point, the Neimark-Sacker point that bounds the stable
 * stick-slip cycles and the fold of cycles as the branch continuation
 * found them; at Km = -8000 the same values against an independent
 * continuation that follows the stick-slip cycle of M0 = 17000 down (a
 * different start, direction and step size); and the branch from the Hopf
 * point to M0 = 30000 (the benchmark's case): born with zero amplitude at
 * the Hopf frequency, round its fold, through the cycle of M0 = 17000. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "stickslip/analysis.h"

static const ss_cycle_special *find_special(const ss_cycle_branch *b, int kind) {
  for (int i = 0; i < b->nspecial; i++)
    if (b->special[i].kind == kind) return &b->special[i];
  return NULL;
}

static void test_curve(void) {
  ss_params p;
  ss_params_default(&p);
  ss_onset_opts o;
  ss_onset_opts_default(&o);
  o.threads = 2;
  ss_onset on;
  ss_error e = {0, ""};
  const ss_param_info *M0 = ss_param_find("M0"), *Km = ss_param_find("Km");
  int rc = ss_onset_curve(&p, M0, Km, -10000, -8000, 2, &o, &on, &e);
  CHECK(rc == SS_OK && on.n == 2, "onset: %s", e.msg);
  if (on.n != 2) {
    ss_onset_free(&on);
    return;
  }
  const ss_onset_point *a = &on.pt[0], *b = &on.pt[1];
  CHECK(a->status == SS_OK && b->status == SS_OK, "rows: %s / %s", a->msg, b->msg);
  CHECK_NEAR(a->x2, -10000, 0);
  CHECK_NEAR(b->x2, -8000, 0);
  /* Km = -10000: the values of the report and of test_orbit's branch */
  CHECK_NEAR(a->hopf, 15138.61, 0.01);
  CHECK_NEAR(a->hopf_freq, 47.706, 0.01);
  CHECK(a->subcritical == 1, "the Hopf point at Km -10000 is subcritical: %d", a->subcritical);
  CHECK(a->stable_kind == SS_CP_NS, "stability bounded by a Neimark-Sacker point: %d",
        a->stable_kind);
  CHECK(a->stable_min > 14912 && a->stable_min < 14925, "stable cycles from %g", a->stable_min);
  CHECK_NEAR(a->fold, 13506, 1.5);
  CHECK_NEAR(a->band, a->hopf - a->stable_min, 1e-9);
  CHECK(a->band > 210 && a->band < 227, "hysteresis band %g", a->band);
  /* the paper's row: its stable cycle from the NS point is stick-slip, so
   * stick-slip begins there as a cycle, and no cycle without stick is stable */
  CHECK(a->stick_kind == SS_CP_NS && a->band == a->hopf - a->stick_min, "stick-slip bound %d",
        a->stick_kind);
  CHECK(isnan(a->slide_lo) && a->onset == SS_ONSET_CYCLE && a->onset_at == a->hopf &&
            isnan(a->probe_at),
        "no oscillation without stick (%g), onset %d at %g, probe %g", a->slide_lo, a->onset,
        a->onset_at, a->probe_at);
  CHECK(a->stick_min == a->stable_min && a->stable_sticks[0] == 1 && a->stable_sticks[1] == 1,
        "the stable cycle there sticks (wheels %d/%d) from %g", a->stable_sticks[0],
        a->stable_sticks[1], a->stick_min);
  CHECK(a->reached, "the branch came back above the Hopf point: %s", a->end);
  printf("Km -10000: Hopf %.3f, stable cycles from %.3f (NS), fold %.3f, band %.1f Nm\n",
         a->hopf, a->stable_min, a->fold, a->band);
  /* Km = -8000 against the cycle of M0 = 17000 followed down */
  ss_params q = p;
  q.Km = -8000;
  q.M0 = 17000;
  ss_orbit orb;
  CHECK(ss_orbit_find(&q, NULL, NULL, NULL, &orb, &e) == SS_OK && orb.verdict == SS_ORBIT_CYCLE,
        "cycle at Km -8000, M0 17000: %s", e.msg);
  CHECK(orb.mu_max < 1 && orb.nstick[0] == 1, "it is a stable stick-slip cycle");
  ss_cycle_branch br;
  ss_cycle_branch_opts bo;
  ss_cycle_branch_opts_default(&bo);
  bo.max_points = 80;
  rc = ss_cycle_continue(&q, M0, 12000, &orb, &bo, NULL, &br, &e);
  CHECK(rc == SS_OK, "%s", e.msg);
  const ss_cycle_special *ns = find_special(&br, SS_CP_NS), *fold = find_special(&br, SS_CP_FOLD);
  CHECK(ns && fold, "the branch from 17000 down finds the NS point and the fold");
  if (ns && fold) {
    CHECK(b->stable_kind == SS_CP_NS, "Km -8000 bounded by NS: %d", b->stable_kind);
    CHECK_NEAR(b->stable_min, ns->lambda, 0.5);
    CHECK_NEAR(b->fold, fold->lambda, 0.5);
    printf("Km -8000: stable from %.3f (from 17000 down: %.3f), fold %.3f (%.3f), band %.1f\n",
           b->stable_min, ns->lambda, b->fold, fold->lambda, b->band);
  }
  /* the Hopf point of Km -8000 against the steady continuation */
  ss_branches B;
  q.M0 = 15000;
  CHECK(ss_branch_steady(&q, M0, 10000, 20000, NULL, &B, &e) == SS_OK, "%s", e.msg);
  double h = NAN;
  for (int i = 0; i < B.nsp; i++)
    if (B.sp[i].kind == SS_SP_HOPF && (isnan(h) || B.sp[i].x < h)) h = B.sp[i].x;
  CHECK_NEAR(b->hopf, h, 1e-6);
  CHECK(b->band > 1000, "a band of %g Nm at Km -8000", b->band);
  ss_branches_free(&B);
  ss_cycle_branch_free(&br);
  ss_orbit_free(&orb);
  ss_onset_free(&on);
  /* bad input */
  CHECK(ss_onset_curve(&p, M0, M0, -10000, -8000, 2, &o, &on, &e) == SS_EINVAL, "p1 == p2");
  ss_onset_free(&on);
  CHECK(ss_onset_curve(&p, M0, Km, -8000, -10000, 2, &o, &on, &e) == SS_EINVAL, "from > to");
  ss_onset_free(&on);
  CHECK(ss_onset_curve(&p, M0, ss_param_find("friction"), 0, 1, 2, &o, &on, &e) == SS_EINVAL,
        "a choice");
  ss_onset_free(&on);
}

/* Issue 25 item 6a: at Km = -14000 the Hopf point (15664.51) is supercritical
 * and the small cycle born there never sticks: it is an oscillation of the
 * sliding drive, stable up to its Neimark-Sacker point near 15671 (a fold
 * follows at 15672.1), and above it the drive sticks and slips irregularly
 * (w1 3.19 .. 4.32 rad/s at 15700).  The row used to give "stable cycle from
 * 15664.51, bounded by Hopf point, band 0": the band counted the cycle
 * without stick as stick-slip. */
static void test_sliding_onset(void) {
  ss_params p;
  ss_params_default(&p);
  p.Km = -14000;
  ss_onset_point r;
  ss_error e = {0, ""};
  const ss_param_info *M0 = ss_param_find("M0");
  int rc = ss_onset_at(&p, M0, NULL, &r, NULL, &e);
  CHECK(rc == SS_OK, "onset at Km -14000: %s", e.msg);
  printf("Km -14000: Hopf %.3f (%s), stable cycle from %.3f (kind %d), without stick stable "
         "%.3f .. %.3f (end kind %d), stable stick-slip from %.3f (kind %d), band %.1f, fold %.2f; "
         "onset at %.3f: kind %d, probe at %.2f w1 %.4f .. %.4f, periodic from %.2f (T %.5f s), "
         "probed to %.2f\n",
         r.hopf, r.subcritical ? "subcritical" : "supercritical", r.stable_min, r.stable_kind,
         r.slide_lo, r.slide_hi, r.slide_kind, r.stick_min, r.stick_kind, r.band, r.fold,
         r.onset_at, r.onset, r.probe_at, r.probe_w1_min, r.probe_w1_max, r.periodic_from,
         r.periodic_period, r.probe_to);
  CHECK_NEAR(r.hopf, 15664.51, 0.01);
  CHECK(r.subcritical == 0, "supercritical: %d", r.subcritical);
  /* the oscillation without stick, stable from the Hopf point to its NS point */
  CHECK(r.slide_lo == r.hopf, "without stick stable from %g", r.slide_lo);
  CHECK(r.slide_hi > 15670.5 && r.slide_hi < 15671.5 && r.slide_kind == SS_CP_NS,
        "without stick stable up to %g (kind %d)", r.slide_hi, r.slide_kind);
  /* it is not stick-slip: no band at the Hopf point */
  CHECK(!(r.stick_min <= r.slide_hi), "stable stick-slip from %g", r.stick_min);
  CHECK(isnan(r.band) || r.band < 0, "band %g", r.band);
  CHECK(isnan(r.stick_min) ? isnan(r.band) : r.band == r.hopf - r.stick_min, "band %g", r.band);
  /* above it the drive sticks and slips irregularly */
  CHECK(r.onset_at == r.slide_hi && r.onset == SS_ONSET_IRREGULAR, "onset at %g: kind %d",
        r.onset_at, r.onset);
  CHECK(r.probe_at > r.slide_hi && r.probe_at < r.slide_hi + 40, "probed at %g", r.probe_at);
  CHECK(r.probe_w1_min < 3.2 && r.probe_w1_max > 4.2, "irregular w1 %g .. %g", r.probe_w1_min,
        r.probe_w1_max);
  CHECK(isnan(r.periodic_from) || (r.periodic_from > r.probe_at && r.periodic_from < 16000),
        "periodic from %g", r.periodic_from);
}

/* The branch from the Hopf point of the paper case to M0 = 30000. */
static void test_hopf_branch(void) {
  ss_params p;
  ss_params_default(&p);
  const ss_param_info *M0 = ss_param_find("M0");
  ss_orbit small;
  double lam;
  int sub;
  ss_error e = {0, ""};
  CHECK(ss_orbit_from_hopf(&p, M0, 15138.611, -2, NULL, &small, &lam, &sub, &e) == SS_OK, "%s",
        e.msg);
  ss_params q = p;
  q.M0 = lam;
  ss_cycle_branch_opts bo;
  ss_cycle_branch_opts_default(&bo);
  bo.dir = -1;
  ss_cycle_branch b;
  int rc = ss_cycle_continue(&q, M0, 30000, &small, &bo, NULL, &b, &e);
  CHECK(rc == SS_OK && b.reached, "%s %s", e.msg, b.end);
  CHECK(b.n >= 100, "%zu points", b.n);
  if (b.n < 2) goto done;
  CHECK_REL(b.pt[0].period, 1 / 47.706, 5e-3);
  CHECK(b.pt[0].w1_max - b.pt[0].w1_min < 0.02, "small at the start: %g",
        b.pt[0].w1_max - b.pt[0].w1_min);
  CHECK(b.pt[1].lambda < b.pt[0].lambda, "the first step runs down");
  const ss_cycle_special *f = find_special(&b, SS_CP_FOLD), *ns = find_special(&b, SS_CP_NS);
  CHECK(f && fabs(f->lambda - 13506) < 1.5, "fold %g", f ? f->lambda : NAN);
  CHECK(ns && ns->lambda > 14912 && ns->lambda < 14925, "NS %g", ns ? ns->lambda : NAN);
  /* the cycle of M0 = 17000 lies on it: period 0.0244571 s */
  int hit = 0;
  for (size_t i = 1; i < b.n; i++) {
    const ss_cycle_point *A = &b.pt[i - 1], *B = &b.pt[i];
    if ((A->lambda - 17000) * (B->lambda - 17000) > 0) continue;
    double T = A->period + (B->period - A->period) * (17000 - A->lambda) / (B->lambda - A->lambda);
    CHECK_REL(T, 0.0244571, 2e-3);
    hit = 1;
  }
  CHECK(hit, "the branch passes M0 = 17000");
  printf("branch from the Hopf point to 30000: %zu points, fold %.2f, NS %.2f\n", b.n,
         f ? f->lambda : NAN, ns ? ns->lambda : NAN);
done:
  ss_cycle_branch_free(&b);
  ss_orbit_free(&small);
}

int main(int argc, char **argv) {
  const char *only = argc > 1 ? argv[1] : "";
  if (!*only || !strcmp(only, "curve")) test_curve();
  if (!*only || !strcmp(only, "hopf")) test_hopf_branch();
  if (!*only || !strcmp(only, "sliding")) test_sliding_onset();
  return check_result("test_onset");
}
