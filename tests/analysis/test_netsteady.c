/* The steady states of a described drive (ss_system_steady) against the
 * paper's own equilibria (ss_equilibria_find, written for the three masses)
 * on the paper's drive: the same sliding states, slips and eigenvalues, at
 * the paper's M0 and Km, at 17000 Nm, at Km -5000 (a fold) and on the
 * Polach law; and the damped drive's states: the same slips (dampers do no
 * work on a steady state) with every eigenvalue's real part moved left. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip/analysis.h"

static void compare(const ss_params *p, const char *what) {
  ss_equilibria E;
  ss_error e = {0};
  CHECK(ss_equilibria_find(p, NULL, &E, &e) == SS_OK, "%s", e.msg);
  ss_drive d;
  ss_drive_from_params(p, &d);
  ss_system s;
  CHECK(ss_system_build(&d, (int)p->friction, p->eps, &s, &e) == SS_OK, "%s", e.msg);
  ss_sys_steadies S;
  CHECK(ss_system_steady(&s, &S, &e) == SS_OK, "%s", e.msg);
  int k = 0, sliding = 0;
  for (int i = 0; i < E.n; i++) {
    const ss_equilibrium *q = &E.eq[i];
    if (q->kind == SS_EQ_STUCK) continue;
    sliding++;
    CHECK(k < S.n, "%s: the paper's state at s = %.9g is missing", what, q->s);
    if (k >= S.n) break;
    const ss_sys_steady *t = &S.st[k++];
    CHECK_REL(t->sigma, q->s, 1e-9);
    CHECK_REL(t->slip[0], q->s, 1e-9);
    CHECK_REL(t->torque[1], q->Mt, 1e-9);
    /* twists: th2 - th1 = Mt / k1 (the paper's twist) */
    CHECK_REL(t->y[1] - t->y[0], q->twist, 1e-7);
    CHECK(t->neig == q->neig, "%s: %d eigenvalues against %d", what, t->neig, q->neig);
    for (int j = 0; j < t->neig && j < q->neig; j++) {
      double scale = hypot(q->eig[j].re, q->eig[j].im) + 1;
      CHECK(fabs(t->eig[j][0] - q->eig[j].re) <= 1e-7 * scale &&
                fabs(t->eig[j][1] - q->eig[j].im) <= 1e-7 * scale,
            "%s at s = %.6g: eigenvalue %d %.9g%+.9gi against the paper's %.9g%+.9gi", what, q->s,
            j, t->eig[j][0], t->eig[j][1], q->eig[j].re, q->eig[j].im);
    }
    CHECK(t->stable == q->stable, "%s at s = %.6g: stable %d against %d", what, q->s, t->stable,
          q->stable);
  }
  CHECK(S.n == sliding, "%s: %d sliding states against the paper's %d", what, S.n, sliding);
  printf("%s: %d sliding states as the paper's solver finds them\n", what, S.n);
}

int main(void) {
  ss_params p;
  ss_params_default(&p);
  compare(&p, "M0 15300");
  p.M0 = 17000;
  compare(&p, "M0 17000");
  ss_params_default(&p);
  p.Km = -5000;
  p.M0 = 13460;
  compare(&p, "Km -5000, M0 13460 (near the fold)");
  p.M0 = 14000;
  compare(&p, "Km -5000, M0 14000");
  ss_params_default(&p);
  p.law = SS_LAW_POLACH;
  p.M0 = 9000;
  p.Km = 0;
  compare(&p, "polach, M0 9000");

  /* the damped drive: same slips, every mode damped more */
  ss_params_default(&p);
  ss_drive d;
  ss_drive_from_params(&p, &d);
  ss_system s0, s1;
  ss_error e = {0};
  ss_system_build(&d, 0, 1e-4, &s0, &e);
  d.link[0].c = 325, d.link[1].c = 63;
  CHECK(ss_system_build(&d, 0, 1e-4, &s1, &e) == SS_OK, "%s", e.msg);
  ss_sys_steadies A, B;
  CHECK(ss_system_steady(&s0, &A, &e) == SS_OK && ss_system_steady(&s1, &B, &e) == SS_OK, "%s",
        e.msg);
  CHECK(A.n == B.n, "damping changed the number of states: %d, %d", A.n, B.n);
  for (int i = 0; i < A.n && i < B.n; i++) {
    CHECK_REL(B.st[i].sigma, A.st[i].sigma, 1e-12);
    /* the oscillatory pairs (im > 0) move left */
    for (int j = 0; j < A.st[i].neig; j++)
      if (A.st[i].eig[j][1] > 1)
        for (int k = 0; k < B.st[i].neig; k++)
          if (fabs(B.st[i].eig[k][1] - A.st[i].eig[j][1]) < 0.05 * A.st[i].eig[j][1])
            CHECK(B.st[i].eig[k][0] < A.st[i].eig[j][0], "state %d: %g + %gi not damped (%g)", i,
                  A.st[i].eig[j][0], A.st[i].eig[j][1], B.st[i].eig[k][0]);
  }
  printf("damped: max Re of the forward state %.4f -> %.4f 1/s\n", A.st[A.n - 1].max_re,
         B.st[B.n - 1].max_re);
  return check_result("netsteady");
}
