/* Forward parameter sensitivities (sim.h, ss_integrator_set_param_sens):
 * the columns d x / d p integrated with the state and carried through every
 * stick/slip event, against central differences of whole runs at the same
 * tolerances -- the paper's drive through stick-slip (stick entries, break-
 * aways, arming), the paper's drive sliding without a stick phase, and a
 * description with dampers (share/drives/paper-damped.drive) through its
 * events, with its links', motor's and contacts' parameters; inside the
 * steps through the dense output (ss_integrator_param_sens_at) as at their
 * ends; and the section map's parameter derivative at a Poincare section
 * against differences of the section state. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip/sim.h"

#define NXS (2 * SS_SYS_MAX)
#define NOUT 4

/* Agreement asked of a column: its largest difference from the central
 * difference over the output times, relative to its largest entry there.
 * What limits it is the difference's own error, its truncation (h^2) and
 * the runs' tolerance over the step: at rtol 1e-12 and a step of 1e-5 of
 * each value the columns agree to 1e-7 .. 1e-5, except the dampers': at 1%
 * of critical damping they move the state so little that the runs' error
 * over the step is 1e-3 of their column, so their step is 1e-3 (2e-5 ..
 * 6e-5 then; at 1e-2 the truncation error grows).  At rtol 1e-10 the same
 * comparison is off by up to 3e-4 (the differences' noise). */
#define SENS_TOL 1e-4
static double FD_STEP = 1e-5;
#define FD_STEP_DAMPER 1e-3

static double fd_step(const char *name) {
  int damper = strcmp(name, "c1") == 0 || strcmp(name, "cr") == 0 ||
               (strlen(name) > 2 && strcmp(name + strlen(name) - 2, ".c") == 0);
  return damper ? FD_STEP_DAMPER : FD_STEP;
}

typedef struct obs {
  double tq[NOUT];
  int next, np, nx;
  double S[NOUT][NXS * SS_SENS_MAX];
  double y[NOUT][NXS];
} obs;

static int on_step(void *ud, const ss_integrator *it, double t0, double t1) {
  obs *o = ud;
  (void)t0;
  while (o->next < NOUT && o->tq[o->next] <= t1) {
    double y[SS_SYS_NY_MAX];
    if (ss_integrator_dky(it, o->tq[o->next], 0, y)) return SS_ESOLVER;
    memcpy(o->y[o->next], y, sizeof(double) * (size_t)o->nx);
    if (o->np && ss_integrator_param_sens_at(it, o->tq[o->next], o->S[o->next])) return SS_ESOLVER;
    o->next++;
  }
  return SS_OK;
}

/* 1: the paper's drive on the transients' integrator (Radau IIA by
 * default), its variational equations on the Radau method's dense output
 * (ss_integrator_new_transient, variational); 0: ss_sys_integrator_new's BDF. */
static int transient;

/* A run of sys from start to T, the mechanical state at the output times
 * (and the sensitivities when np > 0). */
static int run(const ss_system *sys, const ss_params *p, const ss_sys_state *start, double T,
               int np, const ss_sys_par *par, obs *o, size_t *nev, double *Send) {
  ss_integrator *it = NULL;
  ss_error e = {0};
  o->next = 0, o->np = np, o->nx = 2 * sys->n;
  for (int k = 0; k < NOUT; k++) o->tq[k] = start->t + T * (k + 1) / NOUT;
  o->tq[NOUT - 1] = start->t + T * 0.999; /* inside a step, not at the end */
  int rc;
  if (transient) {
    ss_sim_state st = {start->t, {0}, {start->mode[0], start->mode[1]},
                       {start->armed[0], start->armed[1]}};
    memcpy(st.y, start->y, sizeof st.y);
    rc = ss_integrator_new_transient(p, &st, np != 0, &it, &e);
  } else {
    rc = ss_sys_integrator_new(sys, p, start, np > 0, &it, &e);
  }
  if (!rc && np) rc = ss_integrator_set_param_sens(it, np, par, NULL, &e);
  ss_integrator_set_observer(it, on_step, NULL, o);
  int why;
  if (!rc) rc = ss_integrator_advance(it, start->t + T, NULL, NULL, &why, &e);
  CHECK(rc == SS_OK, "%s", e.msg);
  if (nev) ss_integrator_events(it, nev);
  if (!rc && Send) ss_integrator_param_sens(it, Send, NULL);
  ss_integrator_free(it);
  return rc;
}

typedef int (*setter)(void *ctx, int k, double x, ss_system *sys, ss_params *p);

/* Every column against central differences; returns the worst relative error. */
static double compare(const char *what, const ss_system *sys, const ss_params *p,
                      const ss_sys_state *start, double T, int np, const ss_sys_par *par,
                      const char *const *names, const double *x0, setter set, void *ctx,
                      size_t *nev) {
  static obs base, up, dn;
  run(sys, p, start, T, np, par, &base, nev, NULL);
  int nx = 2 * sys->n;
  double worst = 0;
  for (int k = 0; k < np; k++) {
    double h = fd_step(names[k]) * (fabs(x0[k]) > 0 ? fabs(x0[k]) : 1);
    ss_system sp, sm;
    ss_params pp = *p, pm = *p;
    if (set(ctx, k, x0[k] + h, &sp, &pp) || set(ctx, k, x0[k] - h, &sm, &pm)) return INFINITY;
    size_t ne1, ne2;
    run(&sp, &pp, start, T, 0, NULL, &up, &ne1, NULL);
    run(&sm, &pm, start, T, 0, NULL, &dn, &ne2, NULL);
    CHECK(ne1 == *nev && ne2 == *nev, "%s %s: the differences' runs have %zu and %zu events, "
          "the run %zu", what, names[k], ne1, ne2, *nev);
    double big = 0, diff = 0;
    for (int q = 0; q < NOUT; q++)
      for (int i = 0; i < nx; i++) {
        double fd = (up.y[q][i] - dn.y[q][i]) / (2 * h), v = base.S[q][i * np + k];
        big = fmax(big, fabs(fd));
        diff = fmax(diff, fabs(v - fd));
      }
    double rel = big > 0 ? diff / big : diff;
    printf("  %s d/d%-6s  max |dx/dp| %.4g  rel. error %.2e\n", what, names[k], big, rel);
    CHECK(rel <= SENS_TOL, "%s: d x / d %s off the central differences by %.3g of its size",
          what, names[k], rel);
    CHECK(big > 0, "%s: d x / d %s is zero", what, names[k]);
    worst = fmax(worst, rel);
  }
  return worst;
}

/* ---- the paper's drive, by its parameter table ------------------------------ */

typedef struct table_ctx {
  const ss_param_info *pi[SS_SENS_MAX];
} table_ctx;

static int set_table(void *ud, int k, double x, ss_system *sys, ss_params *p) {
  table_ctx *c = ud;
  *(double *)((char *)p + c->pi[k]->offset) = x;
  ss_error e = {0};
  int rc = ss_system_from_params(p, sys, &e);
  CHECK(rc == SS_OK, "%s", e.msg);
  return rc;
}

static void paper_case(const char *what, ss_params *p, const ss_sys_state *start, double T,
                       const char *const *names, int np, int want_events) {
  table_ctx c;
  ss_sys_par par[SS_SENS_MAX];
  double x0[SS_SENS_MAX];
  for (int k = 0; k < np; k++) {
    c.pi[k] = ss_param_find(names[k]);
    par[k] = (ss_sys_par){.kind = SS_SP_TABLE, .pi = c.pi[k]};
    x0[k] = ss_param_get(p, c.pi[k]);
  }
  ss_system sys;
  ss_error e = {0};
  CHECK(ss_system_from_params(p, &sys, &e) == SS_OK, "%s", e.msg);
  size_t nev = 0;
  compare(what, &sys, p, start, T, np, par, names, x0, set_table, &c, &nev);
  printf("  %s: %zu events\n", what, nev);
  if (want_events) CHECK(nev >= 4, "%s: %zu events, a stick-slip run wanted", what, nev);
  else CHECK(nev == 0, "%s: %zu events, a run without any wanted", what, nev);
}

/* ---- a description, by its elements ----------------------------------------- */

typedef struct drive_ctx {
  ss_drive d;
  const char *name[SS_SENS_MAX]; /* ELEMENT.KEY or alias */
} drive_ctx;

static int set_drive(void *ud, int k, double x, ss_system *sys, ss_params *p) {
  (void)p;
  drive_ctx *c = ud;
  ss_drive d = c->d;
  ss_error e = {0};
  int rc = ss_drive_set(&d, c->name[k], x, &e);
  if (!rc) rc = ss_system_build(&d, SS_FRICTION_EXACT, 1e-4, sys, &e);
  CHECK(rc == SS_OK, "%s", e.msg);
  return rc;
}

static void damped_case(const char *dir, const ss_params *p) {
  char path[512];
  snprintf(path, sizeof path, "%s/paper-damped.drive", dir);
  char *text = check_slurp(path);
  CHECK(text != NULL, "cannot read %s", path);
  if (!text) return;
  static drive_ctx c;
  ss_error e = {0};
  int rc = ss_drive_parse(&c.d, text, "paper-damped.drive", &e);
  free(text);
  CHECK(rc == SS_OK, "%s", e.msg);
  if (rc) return;
  ss_system sys;
  CHECK(ss_system_build(&c.d, SS_FRICTION_EXACT, 1e-4, &sys, &e) == SS_OK, "%s", e.msg);
  /* the axle (link 0) and the motor shaft (link 1), the motor, every contact's law */
  int ia = ss_law_par_index(&sys.contact[0].p, "a");
  int it0 = ss_law_par_index(&sys.contact[0].p, "tau0");
  const ss_sys_par par[] = {{SS_SP_LINK_K, 0, 0, NULL}, {SS_SP_LINK_C, 0, 0, NULL},
                            {SS_SP_LINK_C, 1, 0, NULL}, {SS_SP_MOTOR_M0, 0, 0, NULL},
                            {SS_SP_MOTOR_KM, 0, 0, NULL}, {SS_SP_LAW, -1, ia, NULL},
                            {SS_SP_LAW, -1, it0, NULL}, {SS_SP_LOAD, 1, 0, NULL}};
  const char *const names[] = {"axle.k", "axle.c", "motorshaft.c", "motor.M0", "motor.Km",
                               "a", "tau0", "wheel2c.load"};
  int np = (int)(sizeof par / sizeof par[0]);
  double x0[SS_SENS_MAX];
  for (int k = 0; k < np; k++) {
    c.name[k] = names[k];
    x0[k] = ss_drive_get(&c.d, names[k], &e);
  }
  ss_sys_state start;
  ss_sys_initial_state(&sys, &start);
  size_t nev = 0;
  compare("damped drive", &sys, p, &start, 0.3, np, par, names, x0, set_drive, &c, &nev);
  printf("  damped drive: %zu events\n", nev);
  CHECK(nev >= 4, "damped drive: %zu events, a stick-slip run wanted", nev);
  /* a parameter the equations cannot differentiate in is refused by name */
  ss_system ps;
  ss_params q;
  ss_params_default(&q);
  ss_system_from_params(&q, &ps, &e);
  ss_sys_par bad = {SS_SP_TABLE, 0, 0, ss_param_find("v")};
  CHECK(ss_system_par_check(&ps, &bad, &e) == SS_EINVAL && strstr(e.msg, "v:"), "%s", e.msg);
  ss_sys_par bad2 = {SS_SP_LINK_K, 7, 0, NULL};
  CHECK(ss_system_par_check(&sys, &bad2, &e) == SS_EINVAL, "link 7 accepted");
}

/* ---- the section map's derivative in p --------------------------------------- */

/* From a stuck state of the paper's cycle to the next stick entry of wheel 1:
 * d x_section / d p against differences of the section state (the section's
 * time moves with p; the projection takes that out). */
static void section_case(const ss_params *p0, ss_section sec, const char *what) {
  ss_params p = *p0;
  ss_sim_state st;
  ss_sim_state_initial(&p, &st);
  ss_integrator *it = NULL;
  ss_error e = {0};
  int why;
  ss_section stick = {SS_SEC_STICK, 0, 0};
  /* the first stick entry after 0.5 s, then the section: a state on it */
  CHECK(ss_integrator_new(&p, &st, 0, &it, &e) == SS_OK, "%s", e.msg);
  CHECK(ss_integrator_advance(it, 0.5, NULL, NULL, &why, &e) == SS_OK, "%s", e.msg);
  CHECK(ss_integrator_advance(it, 5, &stick, NULL, &why, &e) == SS_OK && why == SS_ADV_SECTION,
        "%s", e.msg);
  if (sec.kind != SS_SEC_STICK)
    CHECK(ss_integrator_advance(it, 5, &sec, NULL, &why, &e) == SS_OK && why == SS_ADV_SECTION,
          "%s", e.msg);
  ss_sim_state x0 = *ss_integrator_state(it);
  ss_integrator_free(it);
  const char *const names[] = {"M0", "k1", "tau0"};
  ss_sys_par par[3];
  for (int k = 0; k < 3; k++) par[k] = (ss_sys_par){SS_SP_TABLE, 0, 0, ss_param_find(names[k])};
  double S[SS_NX * 3], P[SS_NX * 3];
  CHECK(ss_integrator_new(&p, &x0, 1, &it, &e) == SS_OK, "%s", e.msg);
  CHECK(ss_integrator_set_param_sens(it, 3, par, NULL, &e) == SS_OK, "%s", e.msg);
  CHECK(ss_integrator_advance(it, x0.t + 5, &sec, NULL, &why, &e) == SS_OK &&
        why == SS_ADV_SECTION, "%s", e.msg);
  double tsec = ss_integrator_state(it)->t;
  ss_integrator_param_sens(it, S, P);
  ss_integrator_free(it);
  for (int k = 0; k < 3; k++) {
    double xk = ss_param_get(&p, par[k].pi), h = FD_STEP * fabs(xk), ys[2][SS_NY];
    for (int sgn = 0; sgn < 2; sgn++) {
      ss_params q = p;
      *(double *)((char *)&q + par[k].pi->offset) = xk + (sgn ? -h : h);
      CHECK(ss_integrator_new(&q, &x0, 0, &it, &e) == SS_OK, "%s", e.msg);
      CHECK(ss_integrator_advance(it, x0.t + 5, &sec, NULL, &why, &e) == SS_OK, "%s", e.msg);
      memcpy(ys[sgn], ss_integrator_state(it)->y, sizeof ys[sgn]);
      ss_integrator_free(it);
    }
    double big = 0, diff = 0, bigS = 0;
    for (int i = 0; i < SS_NX; i++) {
      double fd = (ys[0][i] - ys[1][i]) / (2 * h);
      big = fmax(big, fabs(fd));
      bigS = fmax(bigS, fabs(S[i * 3 + k] - fd));
      diff = fmax(diff, fabs(P[i * 3 + k] - fd));
    }
    printf("  %s at %.6f s d/d%-5s max %.4g  rel. error %.2e (unprojected %.2e)\n", what, tsec,
           names[k], big, diff / big, bigS / big);
    CHECK(diff <= SENS_TOL * big, "%s: d x / d %s off by %.3g of its size", what, names[k],
          diff / big);
    /* the unprojected columns differ: the section's time moves with p */
    CHECK(bigS > 10 * diff, "%s: the projection changed nothing for %s", what, names[k]);
  }
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : "share/drives";
  if (getenv("FDSTEP")) FD_STEP = atof(getenv("FDSTEP"));
  ss_params p;
  ss_params_default(&p);
  p.rtol = getenv("RTOL") ? atof(getenv("RTOL")) : 1e-12;
  p.atol = 1e-2 * p.rtol;
  p.maxsteps = 1e7;
  ss_system sys;
  ss_error e = {0};
  /* 1: the paper case from eq 19 through its first stick-slip cycles (the
   * wheels start stuck, break away, stick again) */
  {
    const char *const names[] = {"M0", "Km", "k1", "kr", "tau0", "a", "alpha", "Ip"};
    ss_sys_state g;
    CHECK(ss_system_from_params(&p, &sys, &e) == SS_OK, "%s", e.msg);
    ss_sys_initial_state(&sys, &g);
    paper_case("paper stick-slip", &p, &g, 0.3, names, 8, 1);
    /* the same on the transients' Radau method, over 0.5 s */
    transient = 1;
    paper_case("paper stick-slip, Radau", &p, &g, 0.5, names, 8, 1);
    transient = 0;
  }
  /* 2: the paper's drive with dampers at M0 = 14000 Nm (below the Hopf
   * point: its steady sliding state is stable), started 0.002 rad/s off it:
   * a ring-down without any event in 0.2 s */
  {
    ss_params q = p;
    q.M0 = 14000;
    q.c1 = 325, q.cr = 63; /* the dampers' columns */
    /* the steady slip: r Q tau(s) = (u / 2) (M0 + Km u s / r), by bisection
     * on the rising branch below the maximum (0.0245 m/s) */
    double lo = 1e-4, hi = 0.024;
    for (int it = 0; it < 200; it++) {
      double mid = 0.5 * (lo + hi), z = mid / q.r;
      double g = ss_friction_sliding(&q, SS_FORWARD, z, NULL) - 0.5 * q.u * (q.M0 + q.Km * q.u * z);
      if (g > 0) hi = mid;
      else lo = mid;
    }
    CHECK(lo > 1e-3 && hi < 0.0239, "steady slip %g: not inside the bracket", lo);
    double z = lo / q.r, Mt = ss_friction_sliding(&q, SS_FORWARD, z, NULL);
    double y[SS_NY] = {0};
    y[SS_TH2] = Mt / q.k1;              /* th1 - th2 = -Mt / k1 */
    double ee = -2 * Mt / (q.kr * q.u); /* u th2 - thr */
    y[SS_THR] = q.u * y[SS_TH2] - ee;
    y[SS_Z1] = z + 0.002;
    y[SS_Z2] = z;
    y[SS_ZR] = q.u * z;
    CHECK(ss_system_from_params(&q, &sys, &e) == SS_OK, "%s", e.msg);
    ss_sys_state g;
    ss_sys_state_from_y(&sys, 0, y, &g);
    /* (not c1: the axle's damper moves this ring-down by 2e-11 rad, below
     * what the differences resolve; the damped drive below has its column) */
    const char *const names[] = {"M0", "Km", "k1", "cr", "a", "c", "beta", "Q", "I"};
    paper_case("paper sliding", &q, &g, 0.2, names, 9, 0);
  }
  /* 3: a description with dampers, by its elements */
  damped_case(dir, &p);
  /* 4: the Poincare section's derivative in p */
  section_case(&p, (ss_section){SS_SEC_STICK, 0, 0}, "stick section");
  /* and a level section: wheel 1's rate rising through 0.5 rad/s above rolling */
  section_case(&p, (ss_section){SS_SEC_LEVEL, 0, 0.5}, "level section");
  return check_result("test_param_sens");
}
