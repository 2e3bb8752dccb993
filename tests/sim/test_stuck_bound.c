/* Issue 25 item 1: a stuck wheel never carries more than its static bound
 * r Q tau(0+), under any law and parameter set, at the start, at stick entry
 * and at every step.  Random parameter sets (laws paper, polach, table and the
 * regularised paper law; tau0 0, 1e-9 or up to 0.2; loads, M0, Km; start
 * states rolling, sliding, twisted up to twice the bound or exactly at it),
 * each run with both integrators (method radau and bdf): wherever a wheel is
 * stuck -- the start state, every event's state after it, five points of
 * every step's dense output, every output point of ss_simulate -- its needed
 * torque is inside the bound.  Then the paper case at tau0 = 0, which used to
 * start both wheels stuck with a zero bound and stay so (Mt2 = 55 845 Nm at
 * t = 1 s): the wheels slide from the start, never stick, and the run is the
 * run of tau0 = 1e-9 (w1 at t = 1 s the same to 1e-6 rad/s). */
#include <stdint.h>
#include <string.h>

#include "simtest.h"

#define SETS 100
#define T_RUN 0.25

static uint64_t rng = 0x2545f4914f6cdd1dULL;
static double urand(void) {
  rng ^= rng << 13;
  rng ^= rng >> 7;
  rng ^= rng << 17;
  return (double)(rng >> 11) * 0x1.0p-53;
}
static double uniform(double a, double b) { return a + (b - a) * urand(); }

typedef struct watch {
  const ss_params *p;
  double bound, tol;
  double worst;       /* largest |Mn| - bound seen on a stuck wheel */
  long stuck_seen;    /* stuck wheel-points looked at */
  long events_stuck;  /* events that left a wheel stuck */
  const char *where;  /* where the worst was */
} watch;

static void look(watch *w, const double *y, const int *mode, const char *where) {
  for (int k = 0; k < 2; k++) {
    if (mode[k] != SS_STUCK || !ss_friction_modes(w->p)) continue;
    w->stuck_seen++;
    double ex = fabs(ss_needed_torque(w->p, k, y)) - w->bound;
    if (ex > w->worst) {
      w->worst = ex;
      w->where = where;
    }
  }
}

static int on_step(void *ud, const ss_integrator *it, double t0, double t1) {
  watch *w = ud;
  const ss_sim_state *st = ss_integrator_state(it); /* the modes of the step */
  double y[SS_NY];
  for (int j = 0; j <= 4; j++) {
    if (ss_integrator_dky(it, t0 + (t1 - t0) * j / 4, 0, y)) return SS_ESOLVER;
    look(w, y, st->mode, "a step");
  }
  return SS_OK;
}

static int on_event(void *ud, const ss_event *ev, const double *yb, const double *ya,
                    const int *mb, const int *ma) {
  (void)ev, (void)yb, (void)mb;
  watch *w = ud;
  if (ma[0] == SS_STUCK || ma[1] == SS_STUCK) w->events_stuck++;
  look(w, ya, ma, "an event");
  return SS_OK;
}

/* A measured-like table: variant 0 Polach's curve moved right by 1 mm/s (a
 * flat zone [0, 0.001) at tau = 0: a zero bound), 1 eq 10 of p from 2 mm/s
 * (a flat zone with the bound tau(0.002)), 2 Polach's curve from the origin
 * (smooth at zero slip, no stuck mode). */
static int table_of(ss_params *p, int variant, ss_error *e) {
  ss_params pol = *p;
  pol.law = SS_LAW_POLACH;
  char *csv = malloc(16384), *w = csv;
  w += sprintf(w, "slip velocity [m/s], adhesion coefficient [-]\n");
  for (int i = 0; i < 48; i++) {
    double s = 0.002 * pow(500.0, i / 47.0);
    if (variant == 1)
      w += sprintf(w, "%.17g, %.17g\n", s, ss_tau_pos(p, s, NULL, NULL));
    else {
      double x = i ? s : 0;
      w += sprintf(w, "%.17g, %.17g\n", x + (variant ? 0 : 0.001), ss_tau_pos(&pol, x, NULL, NULL));
    }
  }
  int rc = ss_law_table_parse(&p->table, csv, "random.csv", e);
  free(csv);
  if (!rc) p->law = SS_LAW_TABLE;
  return rc;
}

/* One random parameter set; *label names it. */
static int random_set(int i, ss_params *p, char *label, size_t size) {
  ss_params_default(p);
  /* paper half, polach, table and regularised a sixth each; tau0 0 and 1e-9
   * a sixth each, else 0.02 to 0.2 */
  double u = urand();
  int law = u < 0.5 ? 0 : u < 4 / 6.0 ? 1 : u < 5 / 6.0 ? 2 : 3;
  u = urand();
  p->tau0 = u < 1 / 6.0 ? 0 : u < 2 / 6.0 ? 1e-9 : uniform(0.02, 0.2);
  p->Q = uniform(40e3, 120e3);
  p->M0 = uniform(8000, 30000);
  p->Km = uniform(-20000, -2000);
  ss_error e;
  int variant = -1;
  if (law == 1) {
    p->law = SS_LAW_POLACH;
  } else if (law == 2) {
    variant = (int)(3 * urand());
    if (table_of(p, variant, &e)) {
      fprintf(stderr, "set %d: table: %s\n", i, e.msg);
      return -1;
    }
  } else if (law == 3) {
    p->friction = SS_FRICTION_REGULARISED;
  }
  /* the start: rolling, or sliding wheels, and a twist that needs up to twice
   * the bound (or exactly the bound) of wheel 1 */
  double bound = p->r * p->Q * ss_tau_static(p), big = p->r * p->Q * 0.1;
  int st = (int)(4 * urand());
  if (st == 1) p->w1_0 = p->v / p->r + uniform(-0.3, 0.3);
  if (st == 2) p->w2_0 = p->v / p->r + uniform(-0.3, 0.3);
  double tw = st == 3 ? bound : uniform(-2, 2) * (bound > 0 ? bound : big);
  p->phi2_0 = tw / p->k1;
  if (urand() < 0.5) p->phir_0 = p->u * p->phi2_0 + uniform(-1, 1) * big / p->kr;
  snprintf(label, size, "set %d: law %s%s%s, tau0 %g, Q %.0f, M0 %.0f, Km %.0f, start %d", i,
           ss_law_get(p)->name, law == 3 ? " regularised" : "",
           variant == 0 ? " (flat, zero bound)" : variant == 1 ? " (flat)" : variant == 2 ? " (smooth)" : "",
           p->tau0, p->Q, p->M0, p->Km, st);
  return 0;
}

/* Runs p on the integrator of method m with the watch, then ss_simulate's
 * output points; returns 0 when both ran to the end. */
static int run_watched(const ss_params *p0, int m, watch *w, long *stuck_out) {
  ss_params p = *p0;
  p.method = m;
  w->p = &p;
  ss_sim_state s;
  ss_sim_state_initial(&p, &s);
  ss_integrator *it = NULL;
  ss_error e;
  int rc = ss_integrator_new_transient(&p, &s, 0, &it, &e);
  if (rc) {
    fprintf(stderr, "  integrator: %s\n", e.msg);
    return rc;
  }
  look(w, ss_integrator_state(it)->y, ss_integrator_state(it)->mode, "the start");
  ss_integrator_set_observer(it, on_step, on_event, w);
  int why;
  rc = ss_integrator_advance(it, T_RUN, NULL, NULL, &why, &e);
  if (rc) fprintf(stderr, "  advance (method %d): %s\n", m, e.msg);
  ss_integrator_free(it);
  ss_run *r = NULL;
  int rc2 = ss_simulate(&p, T_RUN, NULL, &r, &e);
  if (r) {
    for (size_t k = 0; k < r->n; k++) {
      int mode[2] = {r->mode[2 * k], r->mode[2 * k + 1]};
      look(w, r->y + k * SS_NY, mode, "an output point");
      *stuck_out += (mode[0] == SS_STUCK) + (mode[1] == SS_STUCK);
    }
    ss_run_free(r);
  }
  return rc || rc2;
}

static void random_sets(void) {
  int done = 0, runs = 0, with_stuck = 0, positive = 0, with_sticks = 0;
  for (int i = 0; i < SETS; i++) {
    ss_params p;
    char label[256];
    if (random_set(i, &p, label, sizeof label)) {
      CHECK(0, "set %d could not be made", i);
      continue;
    }
    double bound = p.r * p.Q * ss_tau_static(&p);
    int modes = ss_friction_modes(&p);
    for (int m = 0; m < 2; m++) {
      int method = m ? SS_METHOD_BDF : SS_METHOD_RADAU;
      watch w = {.bound = bound, .tol = 1e-9 * p.r * p.Q, .worst = -INFINITY, .where = "-"};
      long stuck_pts = 0;
      runs++;
      int rc = run_watched(&p, method, &w, &stuck_pts);
      done += rc == 0;
      if (w.stuck_seen > 0) with_stuck++;
      if (w.events_stuck > 0) with_sticks++;
      if (modes && bound > 0) positive++;
      CHECK(w.stuck_seen == 0 || w.worst <= w.tol,
            "%s, method %s: a stuck wheel carries %.6g Nm beyond its bound %.6g Nm at %s", label,
            m ? "bdf" : "radau", w.worst, bound, w.where);
      CHECK(bound > 0 || w.stuck_seen == 0,
            "%s, method %s: %ld stuck wheel-points with a zero bound", label, m ? "bdf" : "radau",
            w.stuck_seen);
      if (i < 8 || w.worst > w.tol)
        printf("%s, %s: %ld stuck points looked at, %ld stuck events, worst excess %.3g Nm\n",
               label, m ? "bdf" : "radau", w.stuck_seen, w.events_stuck,
               w.stuck_seen ? w.worst : 0.0);
    }
  }
  printf("%d runs, %d to the end, %d with a positive bound, %d with stuck phases, %d with stick "
         "entries\n", runs, done, positive, with_stuck, with_sticks);
  /* the sets exercise the stuck mode, and nearly every run completes */
  CHECK(with_stuck >= runs / 5 && with_sticks >= runs / 10,
        "only %d of %d runs had a wheel stuck, %d a stick entry", with_stuck, runs, with_sticks);
  CHECK(done >= runs * 9 / 10, "only %d of %d runs reached the end", done, runs);
}

/* The paper case at tau0 = 0 against tau0 = 1e-9, both methods. */
static void zero_bound(void) {
  for (int m = 0; m < 2; m++) {
    double w1[2];
    for (int z = 0; z < 2; z++) {
      ss_params p;
      ss_params_default(&p);
      p.method = m ? SS_METHOD_BDF : SS_METHOD_RADAU;
      p.tau0 = z ? 1e-9 : 0;
      ss_run *r = run_case(&p, 1);
      long stuck = 0;
      for (size_t k = 0; k < r->n; k++) stuck += (r->mode[2 * k] == 0) + (r->mode[2 * k + 1] == 0);
      int sticks = count_events(r, -1, SS_EV_STICK, 0, 1), breaks = count_events(r, -1, SS_EV_BREAK, 0, 1);
      const ss_series_info *mt2 = ss_series_find("Mt2");
      double mt2_end = ss_series_value(r, mt2, r->n - 1);
      w1[z] = ss_abs_rate(&p, 0, r->y_final);
      printf("%s, tau0 = %g: %ld stuck points, %d stick, %d break-away events, final modes %d %d, "
             "w1(1 s) = %.10f rad/s, Mt2(1 s) = %.1f Nm\n", m ? "bdf" : "radau", p.tau0, stuck,
             sticks, breaks, r->mode_final[0], r->mode_final[1], w1[z], mt2_end);
      if (!z) {
        CHECK(r->mode[0] != SS_STUCK && r->mode[1] != SS_STUCK, "tau0 = 0 starts stuck: %d %d",
              r->mode[0], r->mode[1]);
        CHECK(stuck == 0 && sticks == 0 && breaks == 0,
              "tau0 = 0: %ld stuck points, %d stick, %d break-away events", stuck, sticks, breaks);
        CHECK(r->mode_final[0] != SS_STUCK && r->mode_final[1] != SS_STUCK, "final modes %d %d",
              r->mode_final[0], r->mode_final[1]);
        CHECK(fabs(mt2_end) < 2 * 25231, "Mt2 at 1 s: %.1f Nm", mt2_end);
      } else {
        CHECK(breaks == 2, "tau0 = 1e-9: %d break-away events (both wheels at once)", breaks);
        CHECK(r->nev > 0 && r->ev[0].kind == SS_EV_BREAK && r->ev[0].t < 1e-3, "first event");
      }
      ss_run_free(r);
    }
    CHECK_NEAR(w1[0], w1[1], 1e-6);
    ss_params d;
    ss_params_default(&d);
    CHECK(fabs(w1[0] - d.v / d.r) > 1e-3, "w1 stays at v/r: %.10f", w1[0]);
  }
}

int main(void) {
  zero_bound();
  random_sets();
  return check_result("stuck_bound");
}
