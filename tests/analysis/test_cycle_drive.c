/* Branches of cycles on drive descriptions (ss_sys_cycle_continue,
 * ss_sys_orbit_from_hopf; issue 24) against references that do not share
 * the description's path:
 *   - share/drives/paper.drive loaded as a description (the general
 *     evaluation, reduction and scales) against the paper's built-in
 *     continuation (ss_cycle_continue on the parameter table): the cycle at
 *     the branch's end (both end on the target itself), its period and
 *     largest free multiplier, and the period-doubling point located on the
 *     way; and the branch from the Hopf point (ss_orbit_from_hopf against
 *     ss_sys_orbit_from_hopf);
 *   - paper-damped.drive: the cycle at a branch's end against a limit cycle
 *     found directly there (ss_sys_orbit_find from the rolling state);
 *   - the stability verdicts against the motion itself: from the branch's
 *     cycle plus a small perturbation, the deviation after a few returns to
 *     the section shrinks where the branch says stable and grows where it
 *     says unstable (a period-doubled instability: with alternating sign). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip/analysis.h"

static const char *stab(int k) { return k == SS_STAB_STABLE ? "stable" : k == SS_STAB_UNSTABLE ? "unstable" : "on the unit circle"; }

static const char *dir = "share/drives";

static int load(const char *name, ss_drive *d) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  char *text = check_slurp(path);
  CHECK(text != NULL, "cannot read %s", path);
  if (!text) return -1;
  ss_error e = {0};
  int rc = ss_drive_parse(d, text, name, &e);
  free(text);
  CHECK(rc == SS_OK, "%s", e.msg);
  return rc;
}

/* Contact 1's inertia's rate and the first link's torque (the branch's
 * w1 and Mshaft columns), then every coordinate's rate. */
static int quantities(const ss_system *s, ss_quantity *q) {
  int n = 0;
  q[n++] = (ss_quantity){"w", "rad/s", SS_QTY_RATE, s->contact[0].dof, s->contact[0].g};
  q[n++] = (ss_quantity){"M", "Nm", SS_QTY_TORQUE, 0, 1};
  for (int j = 0; j < s->n; j++) q[n++] = (ss_quantity){"z", "rad/s", SS_QTY_RATE, j, 1};
  return n;
}

typedef struct described {
  ss_drive d;
  ss_system sys;
  ss_quantity q[SS_SYS_MAX + 2];
  ss_orbit_opts oo;
} described;

static int describe(const char *name, const char *P, double x, described *D) {
  if (load(name, &D->d)) return -1;
  ss_error e = {0};
  int rc = ss_drive_set(&D->d, P, x, &e);
  if (!rc) rc = ss_system_build(&D->d, SS_FRICTION_EXACT, 1e-4, &D->sys, &e);
  CHECK(rc == SS_OK, "%s: %s", name, e.msg);
  ss_orbit_opts_default(&D->oo);
  D->oo.qty = D->q;
  D->oo.nqty = quantities(&D->sys, D->q);
  return rc;
}

static const ss_cycle_special *find_kind(const ss_cycle_branch *b, int kind) {
  for (int i = 0; i < b->nspecial; i++)
    if (b->special[i].kind == kind) return &b->special[i];
  return NULL;
}

/* The paper's drive: the built-in continuation from M0 = 15300 to 15500
 * against paper.drive's. */
static void paper_against_described(void) {
  ss_params p;
  ss_params_default(&p);
  p.M0 = 15300;
  const ss_param_info *M0 = ss_param_find("M0");
  ss_orbit *o1 = calloc(1, sizeof *o1), *o2 = calloc(1, sizeof *o2);
  described *D = calloc(1, sizeof *D);
  ss_error e = {0};
  int rc = ss_orbit_find(&p, NULL, NULL, NULL, o1, &e);
  CHECK(rc == SS_OK && o1->verdict == SS_ORBIT_CYCLE, "paper: %s", e.msg);
  ss_cycle_branch b1, b2;
  memset(&b1, 0, sizeof b1), memset(&b2, 0, sizeof b2);
  ss_cycle_branch_opts bo;
  ss_cycle_branch_opts_default(&bo);
  if (!rc) rc = ss_cycle_continue(&p, M0, 15500, o1, &bo, NULL, &b1, &e);
  CHECK(rc == SS_OK && b1.reached, "paper's branch: %s (%s)", e.msg, b1.end);
  if (describe("paper.drive", "M0", 15300, D) == 0) {
    ss_params q;
    ss_params_default(&q);
    rc = ss_sys_orbit_find(&D->sys, &q, NULL, &D->oo, NULL, o2, &e);
    CHECK(rc == SS_OK && o2->verdict == SS_ORBIT_CYCLE, "paper.drive: %s", e.msg);
    if (!rc) rc = ss_sys_cycle_continue(&D->d, "M0", &q, 15500, o2, &D->oo, &bo, NULL, &b2, &e);
    CHECK(rc == SS_OK && b2.reached, "paper.drive's branch: %s (%s)", e.msg, b2.end);
    CHECK(b2.param == NULL && strcmp(b2.pname, "M0") == 0 && strcmp(b2.punit, "Nm") == 0,
          "the parameter: %s [%s]", b2.pname, b2.punit);
  }
  if (b1.n > 1 && b2.n > 1) {
    const ss_cycle_point *A = &b1.pt[b1.n - 1], *B = &b2.pt[b2.n - 1];
    printf("paper at M0 = %g: period %.10g s, |mu| %.8g, %s; paper.drive at %g: %.10g s, %.8g, "
           "%s (%zu and %zu points)\n", A->lambda, A->period, A->mu_max,
           stab(A->stability), B->lambda, B->period, B->mu_max,
           stab(B->stability), b1.n, b2.n);
    CHECK(A->lambda == 15500 && B->lambda == 15500, "the ends: %g, %g", A->lambda, B->lambda);
    CHECK_REL(B->period, A->period, 1e-6);
    CHECK_REL(B->mu_max, A->mu_max, 1e-4);
    CHECK(A->stability == SS_STAB_UNSTABLE && B->stability == SS_STAB_UNSTABLE,
          "both unstable at 15500 (beyond the period doubling): %d %d", A->stability,
          B->stability);
    CHECK_NEAR(B->w1_max, A->w1_max, 1e-5);
    CHECK_REL(B->Mshaft_max - B->Mshaft_min, A->Mshaft_max - A->Mshaft_min, 1e-5);
    CHECK(B->nstick[0] == A->nstick[0] && B->nstick[1] == A->nstick[1], "sticks %d/%d, %d/%d",
          B->nstick[0], B->nstick[1], A->nstick[0], A->nstick[1]);
    const ss_cycle_special *s1 = find_kind(&b1, SS_CP_PD), *s2 = find_kind(&b2, SS_CP_PD);
    CHECK(s1 && s2, "a period doubling on both branches");
    if (s1 && s2) {
      printf("period doubling: paper M0 = %.9g (period %.9g), paper.drive %.9g (%.9g)\n",
             s1->lambda, s1->period, s2->lambda, s2->period);
      CHECK_REL(s2->lambda, s1->lambda, 1e-6);
      CHECK_REL(s2->period, s1->period, 1e-5);
      CHECK_NEAR(s2->mu_re, -1, 0.05);
    }
  }
  ss_cycle_branch_free(&b1), ss_cycle_branch_free(&b2);
  ss_orbit_free(o1), ss_orbit_free(o2);
  free(o1), free(o2), free(D);
}

/* The small cycle at the paper's Hopf point and its branch down to 15050. */
static void hopf_against_described(double hopf) {
  ss_params p;
  ss_params_default(&p);
  const ss_param_info *M0 = ss_param_find("M0");
  ss_orbit *o1 = calloc(1, sizeof *o1), *o2 = calloc(1, sizeof *o2);
  described *D = calloc(1, sizeof *D);
  ss_error e = {0};
  double off = -1.3e-4 * hopf, l1 = NAN, l2 = NAN;
  int sub1 = -1, sub2 = -1;
  int rc = ss_orbit_from_hopf(&p, M0, hopf, off, NULL, o1, &l1, &sub1, &e);
  CHECK(rc == SS_OK, "paper's Hopf start: %s", e.msg);
  ss_params q;
  ss_params_default(&q);
  int rc2 = describe("paper.drive", "M0", 15300, D);
  if (!rc2) rc2 = ss_sys_orbit_from_hopf(&D->d, "M0", &q, hopf, off, &D->oo, NULL, o2, &l2, &sub2, &e);
  CHECK(rc2 == SS_OK, "paper.drive's Hopf start: %s", e.msg);
  if (rc || rc2) goto done;
  printf("Hopf start: paper M0 = %.9g period %.10g (%s); paper.drive %.9g period %.10g (%s)\n",
         l1, o1->period, sub1 ? "subcritical" : "supercritical", l2, o2->period,
         sub2 ? "subcritical" : "supercritical");
  CHECK(l1 == l2 && sub1 == 1 && sub2 == 1, "the same side, subcritical: %g %g, %d %d", l1, l2,
        sub1, sub2);
  CHECK_REL(o2->period, o1->period, 1e-6);
  CHECK(o1->stability == SS_STAB_UNSTABLE && o2->stability == SS_STAB_UNSTABLE,
        "the small cycle of a subcritical Hopf point is unstable: %d %d", o1->stability,
        o2->stability);
  ss_cycle_branch b1, b2;
  ss_cycle_branch_opts bo;
  ss_cycle_branch_opts_default(&bo);
  bo.dir = -1;
  ss_param_set(&p, M0, l1, &e);
  ss_drive_set(&D->d, "M0", l2, &e);
  rc = ss_cycle_continue(&p, M0, 15050, o1, &bo, NULL, &b1, &e);
  CHECK(rc == SS_OK && b1.reached, "paper's branch from the Hopf point: %s", b1.end);
  rc2 = ss_sys_cycle_continue(&D->d, "M0", &q, 15050, o2, &D->oo, &bo, NULL, &b2, &e);
  CHECK(rc2 == SS_OK && b2.reached, "paper.drive's branch from the Hopf point: %s (%s)", e.msg,
        b2.end);
  if (!rc && !rc2 && b1.n > 1 && b2.n > 1) {
    const ss_cycle_point *A = &b1.pt[b1.n - 1], *B = &b2.pt[b2.n - 1];
    printf("at M0 = 15050 from the Hopf point: period %.10g / %.10g s, |mu| %.8g / %.8g\n",
           A->period, B->period, A->mu_max, B->mu_max);
    CHECK(A->lambda == 15050 && B->lambda == 15050, "ends %g %g", A->lambda, B->lambda);
    CHECK_REL(B->period, A->period, 1e-6);
    CHECK_REL(B->mu_max, A->mu_max, 1e-4);
    CHECK(B->stability == SS_STAB_UNSTABLE && B->mu_max > 2, "unstable, |mu| %g", B->mu_max);
  }
  ss_cycle_branch_free(&b1), ss_cycle_branch_free(&b2);
done:
  ss_orbit_free(o1), ss_orbit_free(o2);
  free(o1), free(o2), free(D);
}

/* Two motions from the cycle's section state, one with the rate of a
 * coordinate without a contact (the rotor: free on every section) moved by
 * d0 = 1e-4 rad/s: the largest difference of their rates at each of
 * `returns` returns to the section (dev[k], relative to d0; the cycle's own
 * shooting error cancels), and the sign changes of the moved coordinate's
 * difference from one return to the next (*flips). */
static int perturbed(const ss_system *s, const ss_params *p, const ss_cycle_point *c,
                     const ss_section *sec, int returns, double *dev, int *flips) {
  int j = -1;
  for (int i = 0; i < s->n && j < 0; i++)
    if (s->contact_of[i] < 0) j = i;
  if (j < 0) return -1;
  const double d0 = 1e-4;
  ss_integrator *it[2] = {NULL, NULL};
  ss_error e = {0};
  for (int m = 0; m < 2; m++) {
    ss_sys_state st = c->sys_x0;
    st.y[s->n + j] += m * d0;
    if (ss_sys_integrator_new(s, p, &st, 0, &it[m], &e)) return -1;
  }
  double sgn = 1;
  int k = 0;
  *flips = 0;
  for (; k < returns; k++) {
    const ss_sys_state *y[2];
    int ok = 1;
    for (int m = 0; m < 2 && ok; m++) {
      int why = SS_ADV_END;
      ok = !ss_integrator_advance(it[m], 5.0 * (k + 1), sec, NULL, &why, &e) &&
           why == SS_ADV_SECTION;
      y[m] = ss_integrator_sys_state(it[m]);
    }
    if (!ok) break;
    double dj = y[1]->y[s->n + j] - y[0]->y[s->n + j];
    dev[k] = 0;
    for (int i = 0; i < s->n; i++) dev[k] = fmax(dev[k], fabs(y[1]->y[s->n + i] - y[0]->y[s->n + i]) / d0);
    if (dj * sgn < 0) (*flips)++;
    sgn = dj >= 0 ? 1 : -1;
  }
  ss_integrator_free(it[0]), ss_integrator_free(it[1]);
  return k == returns ? 0 : -1;
}

/* paper-damped: the branch from the limit cycle at 15300 up to 15400
 * (stable) and to 15700 (unstable past its period doubling), the end
 * cycles against a direct limit cycle and the motion. */
static void damped(void) {
  described *D = calloc(1, sizeof *D);
  ss_orbit *o = calloc(1, sizeof *o), *od = calloc(1, sizeof *od);
  ss_params q;
  ss_params_default(&q);
  ss_error e = {0};
  if (describe("paper-damped.drive", "M0", 15300, D)) goto done;
  int rc = ss_sys_orbit_find(&D->sys, &q, NULL, &D->oo, NULL, o, &e);
  CHECK(rc == SS_OK && o->verdict == SS_ORBIT_CYCLE, "paper-damped at 15300: %s", e.msg);
  if (rc) goto done;
  /* the section map's derivatives in (M0, axle.c) from the sensitivities (issue 28 on a
   * description) against the central differences of whole passes; the cycle is its fixed
   * point and the free block of the map's derivative has the orbit's multipliers */
  ss_cmap *cm = calloc(1, sizeof *cm);
  rc = ss_sys_cmap_eval(&D->d, "M0", "axle.c", &q, &o->sys_x0, &o->section, 1, NULL, 1, cm, &e);
  CHECK(rc == SS_OK && cm->sens == 1 && cm->n == 4, "the map on paper-damped: %s (sens %d, "
        "%d free)", e.msg, cm->sens, cm->n);
  if (rc == SS_OK) {
    CHECK_REL(cm->period, o->period, 1e-6);
    for (int j = 0; j < 2; j++) {
      double big = 0, worst = 0;
      for (int a = 0; a < cm->n; a++) big = fmax(big, fabs(cm->dP_fd[j][a]));
      for (int a = 0; a < cm->n; a++) worst = fmax(worst, fabs(cm->dP[j][a] - cm->dP_fd[j][a]));
      printf("paper-damped dP/d%s: largest %.6g, sensitivities - differences %.3g\n",
             j ? "axle.c" : "M0", big, worst);
      CHECK(big > 0 && worst < 1e-2 * big, "dP/d%s: the sensitivities within 1e-2 of the "
            "differences (%g of %g)", j ? "axle.c" : "M0", worst, big);
    }
    ss_eigen ev[SS_ORBIT_NRED];
    CHECK(ss_eigen_solve(cm->A, cm->n, ev, NULL) == SS_OK, "the map's eigenvalues");
    double mu = 0;
    for (int a = 0; a < cm->n; a++) mu = fmax(mu, hypot(ev[a].re, ev[a].im));
    CHECK_NEAR(mu, o->mu_max, 1e-3);
  }
  free(cm);
  static const double to[2] = {15400, 15700};
  for (int k = 0; k < 2; k++) {
    ss_cycle_branch b;
    ss_cycle_branch_opts bo;
    ss_cycle_branch_opts_default(&bo);
    rc = ss_sys_cycle_continue(&D->d, "M0", &q, to[k], o, &D->oo, &bo, NULL, &b, &e);
    CHECK(rc == SS_OK && b.reached, "paper-damped's branch to %g: %s (%s)", to[k], e.msg, b.end);
    if (rc || b.n < 2) {
      ss_cycle_branch_free(&b);
      continue;
    }
    const ss_cycle_point *L = &b.pt[b.n - 1];
    described *E = calloc(1, sizeof *E);
    if (describe("paper-damped.drive", "M0", to[k], E) == 0) {
      int flips = 0;
      double dev[8] = {0};
      int okp = perturbed(&E->sys, &q, L, &b.section, 6, dev, &flips);
      CHECK(okp == 0, "the perturbed motion returned to the section 6 times");
      printf("paper-damped at M0 = %g: branch period %.10g s, |mu| %.6g, %s; perturbed by "
             "1e-4 rad/s: deviation after 1, 3, 6 returns %.3g, %.3g, %.3g of it, %d sign "
             "changes\n", to[k], L->period, L->mu_max, stab(L->stability), dev[0], dev[2],
             dev[5], flips);
      if (k == 0) {
        CHECK(L->stability == SS_STAB_STABLE && L->mu_max < 0.9, "stable at 15400: |mu| %g",
              L->mu_max);
        CHECK(dev[2] < 0.05 && dev[5] < 0.05, "the perturbation decays on the stable cycle: "
              "%g, %g of it after 3, 6 returns", dev[2], dev[5]);
        /* the cycle found directly there, from the rolling state */
        int r2 = ss_sys_orbit_find(&E->sys, &q, NULL, &E->oo, NULL, od, &e);
        CHECK(r2 == SS_OK && od->verdict == SS_ORBIT_CYCLE, "limit cycle at 15400: %s", e.msg);
        if (r2 == SS_OK) {
          printf("  direct limit cycle there: period %.10g s, |mu| %.6g\n", od->period,
                 od->mu_max);
          CHECK_REL(L->period, od->period, 1e-6);
          CHECK_NEAR(L->mu_max, od->mu_max, 2e-3);
          const ss_orbit_series *w = ss_orbit_series_find(od, "w");
          CHECK(w && fabs(L->w1_max - w->max) < 1e-5, "w max %g, direct %g", L->w1_max,
                w ? w->max : NAN);
        }
        ss_orbit_free(od);
      } else {
        CHECK(L->stability == SS_STAB_UNSTABLE && L->mu_max > 1.1, "unstable at 15700: |mu| %g",
              L->mu_max);
        CHECK(dev[5] > 3 * dev[1] && dev[5] > 1, "the perturbation grows on the unstable "
              "cycle: %g, %g of it after 2, 6 returns", dev[1], dev[5]);
        CHECK(flips >= 4, "a multiplier beyond -1: the deviation alternates (%d sign changes)",
              flips);
        CHECK(find_kind(&b, SS_CP_PD) != NULL, "the period doubling on the way to 15700");
      }
    }
    free(E);
    ss_cycle_branch_free(&b);
  }
done:
  ss_orbit_free(o);
  free(o), free(od), free(D);
}

/* The onset row of the paper's drive (Km = -10000) against paper.drive's:
 * the Hopf point, the lowest stable stick-slip cycle (a Neimark-Sacker
 * point), the lowest fold of cycles and the band. */
static void onset_against_described(void) {
  ss_params p;
  ss_params_default(&p);
  const ss_param_info *M0 = ss_param_find("M0");
  ss_onset_opts o;
  ss_onset_opts_default(&o);
  o.margin = 0.01, o.margin_max = 0.01, o.probes = 0, o.threads = 1;
  ss_onset_point *A = calloc(1, sizeof *A), *B = calloc(1, sizeof *B);
  described *D = calloc(1, sizeof *D);
  ss_error e = {0};
  int rc = ss_onset_at(&p, M0, &o, A, NULL, &e);
  CHECK(rc == SS_OK, "the paper's onset row: %s", e.msg);
  if (describe("paper.drive", "M0", 15300, D) == 0) {
    rc = ss_sys_onset_at(&D->d, "M0", &p, &D->oo, &o, 0.5 * 15300, 2 * 15300, B, NULL, &e);
    CHECK(rc == SS_OK, "paper.drive's onset row: %s", e.msg);
  }
  printf("onset, paper / paper.drive: Hopf %.9g / %.9g (%s / %s), stable stick-slip from "
         "%.9g / %.9g (bounded by kind %d / %d), fold %.9g / %.9g, band %.6g / %.6g\n", A->hopf,
         B->hopf, A->subcritical ? "sub" : "super", B->subcritical ? "sub" : "super",
         A->stick_min, B->stick_min, A->stick_kind, B->stick_kind, A->fold, B->fold, A->band,
         B->band);
  CHECK_REL(B->hopf, A->hopf, 1e-9);
  CHECK(A->subcritical == 1 && B->subcritical == 1, "subcritical: %d %d", A->subcritical,
        B->subcritical);
  CHECK_REL(B->stick_min, A->stick_min, 1e-6);
  CHECK(A->stick_kind == SS_CP_NS && B->stick_kind == SS_CP_NS, "bounded by Neimark-Sacker: "
        "%d %d", A->stick_kind, B->stick_kind);
  CHECK_REL(B->fold, A->fold, 1e-5);
  CHECK_NEAR(B->band, A->band, 0.01);
  CHECK(A->band > 100 && A->band < 400, "the paper's band %g Nm", A->band);
  free(A), free(B), free(D);
}

/* argv[1]: the drives' folder; argv[2]: "branch" (the branches), "onset"
 * (the onset row) or nothing (both). */
int main(int argc, char **argv) {
  if (argc > 1) dir = argv[1];
  const char *part = argc > 2 ? argv[2] : "";
  if (strcmp(part, "onset") != 0) {
    paper_against_described();
    hopf_against_described(15138.6145);
    damped();
  }
  if (strcmp(part, "branch") != 0) onset_against_described();
  return check_result("cycle_drive");
}
