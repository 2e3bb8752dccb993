/* The steady states with stuck contacts of a described drive
 * (ss_system_steady_all), against references written out here:
 *  - the paper's drive through the description: the stuck state of
 *    ss_equilibria_find (each wheel (u/2) M0, the static margin, the two
 *    eigenvalues of the rotor on the motor shaft), and where it exists: up
 *    to M0 = 2 r Q tau0 / u, not above;
 *  - paper-damped: the rotor held at both wheels, Ir l^2 + (cr - Km) l + kr
 *    = 0, its two roots by the quadratic formula;
 *  - the bogie stuck: the rotors on one converter, the mean of their lines:
 *    together as one paper rotor, against each other undamped at
 *    sqrt(kr / Ir) (Re = 0: not stable);
 *  - the bogie with wheelset 1 on dry rail (tau0 0.3), wheelset 2 the
 *    paper's: wheelset 1 stuck while wheelset 2 slides, at the slip where
 *    r Q tau(s) = (u/2)(M0 + Km u s / (2 r)) (the converter's mean of the
 *    held rotor's line and the sliding one's), found here by bisection on
 *    eq 10; its stuck torques (u/2) T each side, and the state listed once. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip/analysis.h"

static int load(const char *dir, const char *file, ss_drive *d) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, file);
  char *text = check_slurp(path);
  ss_error e = {0};
  int rc = text ? ss_drive_parse(d, text, file, &e) : SS_EIO;
  CHECK(rc == SS_OK, "%s: %s", path, text ? e.msg : "cannot read");
  free(text);
  return rc;
}

static int steady(const ss_drive *d, ss_system *s, ss_sys_steadies *S) {
  ss_error e = {0};
  int rc = ss_system_build(d, SS_FRICTION_EXACT, 1e-4, s, &e);
  if (rc == SS_OK) rc = ss_system_steady_all(s, S, &e);
  CHECK(rc == SS_OK, "%s", e.msg);
  return rc;
}

/* The first state with stuck contacts, or NULL. */
static const ss_sys_steady *stuck_state(const ss_sys_steadies *S) {
  for (int i = 0; i < S->n; i++)
    if (S->st[i].nstuck) return &S->st[i];
  return NULL;
}

static void paper(void) {
  ss_params p;
  ss_params_default(&p);
  p.M0 = 1000;
  p.Km = -1000;
  ss_equilibria E;
  ss_error e = {0};
  CHECK(ss_equilibria_find(&p, NULL, &E, &e) == SS_OK, "%s", e.msg);
  const ss_equilibrium *q = NULL;
  for (int i = 0; i < E.n; i++)
    if (E.eq[i].kind == SS_EQ_STUCK) q = &E.eq[i];
  CHECK(q != NULL, "the paper's solver has no stuck state at M0 1000");
  ss_drive d;
  ss_drive_from_params(&p, &d);
  ss_system s;
  ss_sys_steadies *S = malloc(sizeof *S);
  if (!q || steady(&d, &s, S)) {
    free(S);
    return;
  }
  const ss_sys_steady *t = stuck_state(S);
  CHECK(t != NULL, "no stuck state through the description");
  if (t) {
    CHECK(t->nstuck == 2 && t->sigma == 0, "2 contacts held at zero slip: %d, %g", t->nstuck,
          t->sigma);
    CHECK_REL(t->torque[0], 0.5 * p.u * p.M0, 1e-12);
    CHECK_REL(t->torque[1], 0.5 * p.u * p.M0, 1e-12);
    CHECK_REL(t->margin, q->bound_margin, 1e-12);
    CHECK_REL(t->y[1] - t->y[0], q->twist, 1e-9);
    CHECK(t->neig == 2 && q->neig == 2, "%d and %d eigenvalues", t->neig, q->neig);
    for (int k = 0; k < 2 && t->neig == 2; k++) {
      CHECK_NEAR(t->eig[k][0], q->eig[k].re, 1e-9 * fabs(q->eig[k].re) + 1e-12);
      CHECK_NEAR(t->eig[k][1], q->eig[k].im, 1e-9 * fabs(q->eig[k].im) + 1e-12);
    }
    CHECK(t->stable == q->stable && t->stable, "stable %d against %d", t->stable, q->stable);
    printf("paper M0 1000: stuck, each wheel %.1f Nm, margin %.1f Nm, %.4f%+.4fi /s as the "
           "paper's solver\n", t->torque[0], t->margin, t->eig[0][0], t->eig[0][1]);
  }
  /* the bound: M0* = 2 r Q tau0 / u */
  double Mstar = 2 * p.r * p.Q * p.tau0 / p.u;
  for (int side = -1; side <= 1; side += 2) {
    ss_drive_from_params(&p, &d);
    d.motor[0].M0 = Mstar * (1 + side * 1e-9);
    if (steady(&d, &s, S)) break;
    CHECK((stuck_state(S) != NULL) == (side < 0), "M0 = M0* %s: stuck state %s", side < 0 ? "-" : "+",
          stuck_state(S) ? "found" : "missing");
  }
  printf("paper: stuck up to M0* = 2 r Q tau0 / u = %.6f Nm, not above\n", Mstar);
  free(S);
}

static void damped(const char *dir) {
  ss_drive d;
  if (load(dir, "paper-damped.drive", &d)) return;
  ss_error e = {0};
  CHECK(ss_drive_set(&d, "M0", 2000, &e) == SS_OK, "%s", e.msg);
  ss_system s;
  ss_sys_steadies *S = malloc(sizeof *S);
  if (steady(&d, &s, S)) {
    free(S);
    return;
  }
  const ss_sys_steady *t = stuck_state(S);
  CHECK(t != NULL && S->n == 1, "paper-damped M0 2000: %d states, stuck %s", S->n,
        t ? "found" : "missing");
  if (!t) {
    free(S);
    return;
  }
  double Ir = 55, kr = 3.4e5, cr = 63, Km = -10000, bq = (cr - Km) / Ir, cq = kr / Ir;
  double disc = bq * bq - 4 * cq; /* overdamped: two real roots */
  CHECK(disc > 0, "overdamped");
  double l1 = (-bq + sqrt(disc)) / 2, l2 = (-bq - sqrt(disc)) / 2;
  CHECK(t->neig == 2, "%d eigenvalues", t->neig);
  CHECK_REL(t->eig[0][0], l1, 1e-9);
  CHECK_REL(t->eig[1][0], l2, 1e-9);
  CHECK(t->eig[0][1] == 0 && t->eig[1][1] == 0 && t->stable, "real, stable");
  printf("paper-damped M0 2000: stuck, rotor %.6f and %.6f /s (quadratic: %.6f, %.6f)\n",
         t->eig[0][0], t->eig[1][0], l1, l2);
  free(S);
}

/* eq 10, the paper's law, at slip s >= b + delta (beyond the flat zone's blend). */
static double tau10(double tau0, double s) {
  return tau0 + 1.14 * pow(s - 1e-5, 0.212) * exp(-5.69 * pow(s, 0.811));
}

static void bogie(const char *dir) {
  ss_drive d;
  if (load(dir, "bogie.drive", &d)) return;
  ss_error e = {0};
  CHECK(ss_drive_set(&d, "M0", 2000, &e) == SS_OK, "%s", e.msg);
  ss_system s;
  ss_sys_steadies *S = malloc(sizeof *S);
  if (steady(&d, &s, S)) {
    free(S);
    return;
  }
  const ss_sys_steady *t = stuck_state(S);
  CHECK(t != NULL && t->nstuck == 4 && t->other == 1, "bogie M0 2000: both wheelsets stuck");
  if (t) {
    double w = sqrt(3.4e5 / 55), bq = 10000.0 / 55, cq = 3.4e5 / 55;
    double re_sym = (-bq + sqrt(bq * bq - 4 * cq)) / 2;
    int anti = 0, sym = 0;
    for (int k = 0; k < t->neig; k++) {
      if (fabs(t->eig[k][0]) < 1e-9 * w && fabs(fabs(t->eig[k][1]) - w) < 1e-9 * w) anti++;
      if (fabs(t->eig[k][0] - re_sym) < 1e-9 * fabs(re_sym) && t->eig[k][1] == 0) sym++;
    }
    CHECK(t->neig == 4 && anti == 2 && sym == 1, "bogie stuck: %d eigenvalues, %d of the "
          "rotors against each other (+-%.4fi), %d together (%.4f)", t->neig, anti, w, sym, re_sym);
    CHECK(!t->stable, "an undamped pair on Re = 0 is not called stable");
    printf("bogie M0 2000: stuck; rotors against each other +-%.4fi /s, together %.4f /s\n", w,
           re_sym);
  }
  /* wheelset 1 on dry rail: it sticks while wheelset 2 slides */
  if (load(dir, "bogie.drive", &d)) {
    free(S);
    return;
  }
  const double M0 = 5000, Km = -10000, u = 3.65, r = 0.625, rQ = 0.625 * 82000;
  CHECK(ss_drive_set(&d, "M0", M0, &e) == SS_OK && ss_drive_set(&d, "ws1_c1.tau0", 0.3, &e) == SS_OK &&
            ss_drive_set(&d, "ws1_c2.tau0", 0.3, &e) == SS_OK,
        "%s", e.msg);
  if (steady(&d, &s, S)) {
    free(S);
    return;
  }
  /* the reference slip: rQ tau(s) = (u/2) T, T = M0 + Km u s / (2 r) */
  double lo = 1e-5 + 1e-7, hi = 0.02; /* from b + delta, where the blend ends */
  for (int k = 0; k < 200; k++) {
    double m = 0.5 * (lo + hi), f = rQ * tau10(0.1, m) - 0.5 * u * (M0 + Km * u * m / (2 * r));
    if (f < 0) lo = m;
    else hi = m;
  }
  double sref = 0.5 * (lo + hi), T = M0 + Km * u * sref / (2 * r);
  int found = 0;
  for (int i = 0; i < S->n; i++) {
    const ss_sys_steady *q = &S->st[i];
    if (q->part != 0 || q->other != 1 || q->sigma != 0 || !(q->sigma_other > 0)) continue;
    found++;
    CHECK_REL(q->sigma_other, sref, 1e-8);
    CHECK(q->nstuck == 2 && q->mode[0] == SS_STUCK && q->mode[1] == SS_STUCK &&
              q->mode[2] == SS_FORWARD && q->mode[3] == SS_FORWARD,
          "modes %d %d %d %d", q->mode[0], q->mode[1], q->mode[2], q->mode[3]);
    CHECK_REL(q->torque[0], 0.5 * u * T, 1e-8);
    CHECK_REL(q->torque[2], 0.5 * u * T, 1e-8);
    CHECK_REL(q->margin, rQ * 0.3 - 0.5 * u * T, 1e-7);
    printf("bogie, wheelset 1 dry, M0 %g: wheelset 1 stuck (%.2f Nm a wheel, margin %.2f Nm), "
           "wheelset 2 sliding at %.9g m/s (written out: %.9g)\n", M0, q->torque[0], q->margin,
           q->sigma_other, sref);
  }
  CHECK(found == 1, "the state with wheelset 1 stuck and 2 sliding: %d found", found);
  free(S);
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : "share/drives";
  paper();
  damped(dir);
  bogie(dir);
  return check_result("netstuck");
}
