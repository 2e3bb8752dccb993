/* Sweeps: bitwise identical on one and two threads, shards that concatenate
 * to the whole grid, the stability boundary bracketing the sign change, the
 * stop flag and the progress callback. */
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip/analysis.h"

static int same(const ss_sweep_result *a, const ss_sweep_result *b) {
  return a->count == b->count && a->done == b->done &&
         memcmp(a->pts, b->pts, a->count * sizeof *a->pts) == 0;
}

typedef struct {
  size_t calls, last_done, last_total;
} prog;

/* The sweep's sigma at p: max_re of the tracked equilibrium (NaN: none). */
static double tracked_sigma(const ss_params *p, int track) {
  ss_equilibria e;
  ss_error err;
  if (ss_equilibria_find(p, NULL, &e, &err)) return NAN;
  int i = ss_equilibria_track(&e, track);
  return i >= 0 ? e.eq[i].max_re : NAN;
}

static void on_progress(void *user, size_t done, size_t total) {
  prog *p = user;
  p->calls++;
  p->last_done = done;
  p->last_total = total;
}

/* sets the stop flag once two points are done */
typedef struct {
  volatile sig_atomic_t *stop;
} stopper;

static void stop_after_two(void *user, size_t done, size_t total) {
  (void)total;
  stopper *st = user;
  if (done >= 2) *st->stop = 1;
}

int main(void) {
  ss_error err = {0};
  ss_sweep_spec s;
  ss_sweep_spec_default(&s);
  s.p1 = ss_param_find("M0");
  s.from1 = 14000;
  s.to1 = 20000;
  s.n1 = 25;

  /* which points count as failed: the equilibrium search always, the
   * transient only when the sweep runs one */
  {
    ss_sweep_point pt = {0};
    ss_sweep_spec q = s;
    q.transient = 0;
    pt.eq_status = SS_OK, pt.sim_status = SS_OK;
    CHECK(!ss_sweep_point_failed(&q, &pt), "a computed point failed");
    pt.sim_status = SS_ESOLVER;
    CHECK(!ss_sweep_point_failed(&q, &pt), "a transient that was not asked for failed the point");
    q.transient = 1;
    CHECK(ss_sweep_point_failed(&q, &pt), "a failed transient did not fail the point");
    pt.sim_status = SS_OK, pt.eq_status = SS_ENOTFOUND;
    CHECK(ss_sweep_point_failed(&q, &pt), "a failed equilibrium search did not fail the point");
  }

  /* equilibria only: 1 and 2 threads */
  ss_sweep_result r1, r2;
  s.threads = 1;
  CHECK(ss_sweep_run(&s, &r1, &err) == SS_OK, "%s", err.msg);
  s.threads = 2;
  prog pg = {0};
  s.progress = on_progress;
  s.user = &pg;
  CHECK(ss_sweep_run(&s, &r2, &err) == SS_OK, "%s", err.msg);
  CHECK(same(&r1, &r2), "1 and 2 threads differ");
  CHECK(pg.calls >= 1 && pg.last_done == 25 && pg.last_total == 25, "progress %zu/%zu",
        pg.last_done, pg.last_total);
  s.progress = NULL;
  CHECK(r1.count == 25 && r1.total == 25 && r1.done == 25 && !r1.partial, "counts");
  CHECK_NEAR(r1.pts[0].x1, 14000, 0);
  CHECK_NEAR(r1.pts[24].x1, 20000, 0);
  CHECK_NEAR(r1.pts[5].x1, 15250, 1e-9);
  /* paper case lies in the grid at 15250 .. 15500: unstable; 14000 stable */
  CHECK(r1.pts[0].sigma < 0 && r1.pts[6].sigma > 0, "sigma %g %g", r1.pts[0].sigma,
        r1.pts[6].sigma);

  /* shards 0/3, 1/3, 2/3 concatenate to the whole */
  ss_sweep_result sh[3];
  size_t at = 0;
  int ok = 1;
  for (int k = 0; k < 3; k++) {
    s.shard_k = k;
    s.shard_n = 3;
    CHECK(ss_sweep_run(&s, &sh[k], &err) == SS_OK, "%s", err.msg);
    CHECK(sh[k].first == at, "shard %d starts at %zu", k, sh[k].first);
    ok = ok && memcmp(sh[k].pts, r1.pts + at, sh[k].count * sizeof *r1.pts) == 0;
    at += sh[k].count;
    ss_sweep_result_free(&sh[k]);
  }
  CHECK(ok && at == 25, "shards do not concatenate to the whole");
  s.shard_k = 0;
  s.shard_n = 1;

  /* the stability boundary: bisection between the grid points where sigma
   * changes sign, to 1e-3 Nm */
  ss_boundary b[4];
  int nb = 0;
  double tol = 1e-3;
  CHECK(ss_sweep_transitions(&s, &r1, tol, b, 4, &nb, NULL, 0, NULL, &err) == SS_OK, "%s", err.msg);
  CHECK(nb == 1, "%d boundaries", nb);
  if (nb >= 1) {
    CHECK(b[0].hi - b[0].lo <= tol && b[0].lo <= b[0].x && b[0].x <= b[0].hi, "bracket %g %g",
          b[0].lo, b[0].hi);
    CHECK(b[0].sigma_lo < 0 && b[0].sigma_hi > 0 && b[0].destabilising, "signs %g %g",
          b[0].sigma_lo, b[0].sigma_hi);
    ss_params q = s.base;
    q.M0 = b[0].lo;
    double slo = tracked_sigma(&q, s.track);
    q.M0 = b[0].hi;
    double shi = tracked_sigma(&q, s.track);
    CHECK(slo < 0 && shi > 0, "recomputed sigma %g %g", slo, shi);
    /* inside the grid interval where the sign changed */
    int j = -1;
    for (int i = 0; i + 1 < 25; i++)
      if ((r1.pts[i].sigma < 0) != (r1.pts[i + 1].sigma < 0)) j = i;
    CHECK(j >= 0 && b[0].lo >= r1.pts[j].x1 && b[0].hi <= r1.pts[j + 1].x1, "in grid interval");
    CHECK(b[0].freq > 1, "mode frequency %g Hz", b[0].freq);
    CHECK(b[0].x > 15000 && b[0].x < 15300, "boundary M0 = %g", b[0].x);
  }
  ss_boundary bb;
  CHECK(ss_stability_boundary(&s.base, s.p1, 16000, 17000, 1, 0, NULL, &bb, &err) == SS_EINVAL,
        "no sign change in 16000 .. 17000");

  /* with short transients: identical on 1 and 2 threads */
  ss_sweep_result t1, t2;
  s.from1 = 15300;
  s.to1 = 17000;
  s.n1 = 6;
  s.transient = 1;
  s.t_end = 0.4;
  s.t_settle = 0.2;
  s.threads = 1;
  CHECK(ss_sweep_run(&s, &t1, &err) == SS_OK, "%s", err.msg);
  s.threads = 2;
  CHECK(ss_sweep_run(&s, &t2, &err) == SS_OK, "%s", err.msg);
  CHECK(same(&t1, &t2), "transient sweep: 1 and 2 threads differ");
  for (size_t i = 0; i < t1.count; i++) {
    const ss_sweep_point *pt = &t1.pts[i];
    CHECK(pt->sim_status == SS_OK && pt->smax[0] > pt->smin[0], "point %zu: w1 %g .. %g", i,
          pt->smin[0], pt->smax[0]);
    CHECK(pt->stick_frac[0] >= 0 && pt->stick_frac[0] <= 1, "stick fraction");
  }
  ss_sweep_result_free(&t2);

  /* stopped from the progress callback: what was done is kept, identical */
  {
    volatile sig_atomic_t stop2 = 0;
    stopper st2 = {&stop2};
    ss_sweep_result ps;
    s.stop = &stop2;
    s.progress = stop_after_two;
    s.user = &st2;
    s.threads = 1;
    int rc = ss_sweep_run(&s, &ps, &err);
    CHECK(rc == SS_EINTR && ps.partial && ps.done >= 2 && ps.done < ps.count,
          "stopped sweep: rc %d done %zu of %zu", rc, ps.done, ps.count);
    for (size_t i = 0; i < ps.count; i++)
      if (ps.pts[i].done)
        CHECK(memcmp(&ps.pts[i], &t1.pts[i], sizeof ps.pts[i]) == 0, "kept point %zu differs", i);
    ss_sweep_result_free(&ps);
    s.stop = NULL;
    s.progress = NULL;
  }
  ss_sweep_result_free(&t1);
  s.transient = 0;

  /* a 2-D map M0 x Km, 2 threads, two shards */
  ss_sweep_result m, m0, m1;
  s.from1 = 14000;
  s.to1 = 20000;
  s.n1 = 5;
  s.p2 = ss_param_find("Km");
  s.from2 = -20000;
  s.to2 = -5000;
  s.n2 = 4;
  CHECK(ss_sweep_run(&s, &m, &err) == SS_OK, "%s", err.msg);
  CHECK(m.total == 20 && m.pts[7].i1 == 2 && m.pts[7].i2 == 1, "map layout");
  CHECK_NEAR(m.pts[7].x2, -15000, 1e-9);
  s.shard_n = 2;
  s.shard_k = 0;
  ss_sweep_run(&s, &m0, &err);
  s.shard_k = 1;
  ss_sweep_run(&s, &m1, &err);
  CHECK(m0.count + m1.count == 20 &&
            memcmp(m0.pts, m.pts, m0.count * sizeof *m.pts) == 0 &&
            memcmp(m1.pts, m.pts + m0.count, m1.count * sizeof *m.pts) == 0,
        "map shards");
  ss_sweep_result_free(&m);
  ss_sweep_result_free(&m0);
  ss_sweep_result_free(&m1);
  s.p2 = NULL;
  s.shard_k = 0;
  s.shard_n = 1;

  /* stop flag set before the start: nothing done, partial, EINTR */
  volatile sig_atomic_t stop = 1;
  s.stop = &stop;
  ss_sweep_result st;
  CHECK(ss_sweep_run(&s, &st, &err) == SS_EINTR && st.partial && st.done == 0, "stop");
  ss_sweep_result_free(&st);
  s.stop = NULL;

  /* bad specs */
  s.shard_k = 3;
  s.shard_n = 2;
  CHECK(ss_sweep_run(&s, &st, &err) == SS_EINVAL, "bad shard");
  ss_sweep_result_free(&st);
  s.shard_k = 0;
  s.shard_n = 1;
  s.p1 = NULL;
  CHECK(ss_sweep_run(&s, &st, &err) == SS_EINVAL, "no parameter");
  ss_sweep_result_free(&st);

  ss_sweep_result_free(&r1);
  ss_sweep_result_free(&r2);
  /* issue 11 item 1: folds are no stability boundaries.  Reference numbers
   * (independent): at Km -10000 the Hopf points M0 15138.611 and 69106.697 Nm
   * at 47.71 Hz; at Km -5000 a fold of equilibria at M0 13459.96 and the
   * Hopf point of the low-slip state at 14481.15 Nm; at Km -2000 a pair of
   * unstable states appears at M0 9154.5 while the ascending state stays
   * stable (sigma of the tracked state jumps there: no boundary). */
  {
    ss_sweep_spec f;
    ss_sweep_spec_default(&f);
    f.p1 = ss_param_find("M0");
    f.threads = 2;
    ss_sweep_result fr;
    ss_boundary fb[8];
    ss_fold ff[8];
    int fnb = -1, fnf = -1;

    f.base.Km = -2000, f.from1 = 8000, f.to1 = 10000, f.n1 = 9;
    CHECK(ss_sweep_run(&f, &fr, &err) == SS_OK, "%s", err.msg);
    CHECK(ss_sweep_transitions(&f, &fr, 1e-4, fb, 8, &fnb, NULL, 0, NULL, &err) == SS_OK && fnb == 0,
          "Km -2000: %d stability boundaries, want 0 (a fold is none)", fnb);
    CHECK(ss_sweep_transitions(&f, &fr, 1e-4, fb, 8, &fnb, ff, 8, &fnf, &err) == SS_OK, "%s",
          err.msg);
    CHECK(fnb == 0 && fnf == 1, "Km -2000: %d boundaries, %d folds", fnb, fnf);
    if (fnf == 1) {
      CHECK_NEAR(ff[0].x, 9154.515, 1e-3);
      CHECK(ff[0].n_lo == 1 && ff[0].n_hi == 3 && ff[0].appear && ff[0].npair == 2,
            "%d -> %d states, pair %d", ff[0].n_lo, ff[0].n_hi, ff[0].npair);
      for (int k2 = 0; k2 < ff[0].npair; k2++)
        CHECK(ff[0].pair[k2].kind == SS_EQ_FORWARD && ff[0].pair[k2].branch == SS_BRANCH_DESCENDING &&
                  !ff[0].pair[k2].stable && fabs(ff[0].pair[k2].s - 0.3445) < 1e-3,
              "pair state %d: kind %d branch %d stable %d s %g", k2, ff[0].pair[k2].kind,
              ff[0].pair[k2].branch, ff[0].pair[k2].stable, ff[0].pair[k2].s);
    }
    /* the bisection of one bracket says that there is nothing to find */
    ss_boundary one;
    CHECK(ss_stability_boundary(&f.base, f.p1, 9000, 9250, 1e-4, SS_TRACK_LARGEST_SLIP, NULL, &one,
                                &err) == SS_ENOTFOUND,
          "9000 .. 9250 at Km -2000: a fold, not a boundary (got x = %g)", one.x);
    ss_sweep_result_free(&fr);

    f.base.Km = -5000, f.from1 = 12000, f.to1 = 16000, f.n1 = 9;
    CHECK(ss_sweep_run(&f, &fr, &err) == SS_OK, "%s", err.msg);
    CHECK(ss_sweep_transitions(&f, &fr, 1e-4, fb, 8, &fnb, ff, 8, &fnf, &err) == SS_OK, "%s",
          err.msg);
    CHECK(fnb == 1 && fnf == 2, "Km -5000: %d boundaries, %d folds", fnb, fnf);
    if (fnf == 2) {
      CHECK_NEAR(ff[0].x, 13459.96, 0.01);
      CHECK(ff[0].appear && ff[0].n_lo == 1 && ff[0].n_hi == 3, "first fold: pair appears");
      CHECK(!ff[1].appear && ff[1].n_lo == 3 && ff[1].n_hi == 1, "second fold: pair vanishes");
      CHECK(ff[1].x > 14481.15 && ff[1].x < 15000, "second fold at %g", ff[1].x);
    }
    if (fnb == 1) {
      CHECK_NEAR(fb[0].x, 14481.15, 0.01);
      CHECK(fb[0].destabilising && fb[0].state_index == 0 && !fb[0].tracked &&
                fb[0].other_stable == -1,
            "the low-slip state loses stability: state %d tracked %d other %d", fb[0].state_index,
            fb[0].tracked, fb[0].other_stable);
      CHECK(fb[0].sigma_lo < 0 && fb[0].sigma_hi > 0 && fabs(fb[0].sigma_lo) < 1e-2 &&
                fabs(fb[0].sigma_hi) < 1e-2,
            "continuous crossing: %g .. %g 1/s", fb[0].sigma_lo, fb[0].sigma_hi);
    }
    ss_sweep_result_free(&fr);

    f.base.Km = -10000, f.from1 = 10000, f.to1 = 80000, f.n1 = 8;
    CHECK(ss_sweep_run(&f, &fr, &err) == SS_OK, "%s", err.msg);
    CHECK(ss_sweep_transitions(&f, &fr, 1e-4, fb, 8, &fnb, ff, 8, &fnf, &err) == SS_OK, "%s",
          err.msg);
    CHECK(fnb == 2 && fnf == 0, "Km -10000: %d boundaries, %d folds", fnb, fnf);
    if (fnb == 2) {
      CHECK_NEAR(fb[0].x, 15138.611, 0.002);
      CHECK_NEAR(fb[1].x, 69106.697, 0.002);
      CHECK(fb[0].destabilising && !fb[1].destabilising && fb[0].tracked && fb[1].tracked,
            "loses then regains stability");
      CHECK_NEAR(fb[0].freq, 47.71, 0.01);
      CHECK_NEAR(fb[1].freq, 47.71, 0.01);
    }
    ss_sweep_result_free(&fr);
  }

  return check_result("analysis sweep");
}
