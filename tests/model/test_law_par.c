/* The friction laws' derivatives in their parameters (ss_law.tau_par, the
 * calibration's Jacobian) against central finite differences of tau itself,
 * for the paper's law above, in and below its C1 blend and for Polach's
 * model, at slips from 1e-7 to 5 m/s and several parameter sets. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "stickslip/model.h"

static double *slot(ss_params *p, const char *name) {
  const ss_param_info *pi = ss_param_find(name);
  return (double *)((char *)p + pi->offset);
}

/* Every parameter of the law at slip s: analytic against a central
 * difference with a relative step, to rel (plus an absolute floor). */
static void check_law(ss_params *p, double s, double rel) {
  const ss_law *law = ss_law_get(p);
  /* a difference across the law's kink at b is no derivative */
  if (p->law == SS_LAW_PAPER && fabs(s - p->b) < 1e-6) return;
  char names[256];
  snprintf(names, sizeof names, "%s", law->params);
  double g[16];
  law->tau_par(p, s, g);
  int i = 0;
  for (char *tok = strtok(names, " "); tok; tok = strtok(NULL, " "), i++) {
    double *x = slot(p, tok), x0 = *x;
    double h = 1e-4 * fabs(x0) + 1e-12;
    *x = x0 + h;
    double up = law->tau(p, s, NULL, NULL);
    *x = x0 - h;
    double dn = law->tau(p, s, NULL, NULL);
    *x = x0;
    double fd = (up - dn) / (2 * h);
    CHECK(fabs(g[i] - fd) <= rel * fabs(fd) + 1e-9, "%s law, d tau/d %s at s = %g: %.10g, "
          "finite difference %.10g", law->name, tok, s, g[i], fd);
  }
}

int main(void) {
  ss_params p;
  ss_params_default(&p);
  const double slips[] = {1e-7, 1e-5 + 3e-8, 1e-5 + 2e-7, 1e-4, 0.003, 0.0224, 0.1, 1, 5};
  for (int k = 0; k < 3; k++) {
    if (k == 1) p.alpha = 0.5, p.beta = 1.2, p.c = 3, p.delta = 5e-7;
    if (k == 2) p.a = 0.8, p.tau0 = 0.05, p.b = 1e-4, p.delta = 0;
    for (size_t i = 0; i < sizeof slips / sizeof slips[0]; i++) check_law(&p, slips[i], 2e-5);
  }
  ss_params_default(&p);
  p.law = SS_LAW_POLACH;
  for (int k = 0; k < 2; k++) {
    if (k == 1) p.pol_mu0 = 0.3, p.pol_B = 0.2, p.pol_kA = 0.3, p.pol_kS = 0.1;
    for (size_t i = 0; i < sizeof slips / sizeof slips[0]; i++) check_law(&p, slips[i], 2e-5);
  }
  return check_result("law_par");
}
