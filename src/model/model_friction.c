/* The friction-law seam (friction.h): the registry of laws and what every
 * caller asks of the law in use -- the positive branch, the static bound, the
 * flat zone, whether stick/slip modes are needed -- and the extensions common
 * to all laws: the odd extension below zero, the tanh regularisation and the
 * sliding friction torque. */
#include <math.h>
#include <string.h>

#include "model_laws.h"

/* In the order of the `law` choice (SS_LAW_*). */
static const ss_law *const laws[] = {&ssm_law_paper, &ssm_law_polach, &ssm_law_table};

const ss_law *ss_law_at(unsigned long i) {
  return i < sizeof laws / sizeof laws[0] ? laws[i] : NULL;
}

const ss_law *ss_law_get(const ss_params *p) {
  const ss_law *l = ss_law_at((unsigned long)p->law);
  return l ? l : laws[0];
}

const ss_law *ss_law_find(const char *name) {
  for (unsigned long i = 0; ss_law_at(i); i++)
    if (strcmp(ss_law_at(i)->name, name) == 0) return ss_law_at(i);
  return NULL;
}

const ss_law_preset *ss_law_preset_find(const ss_law *law, const char *name) {
  for (const ss_law_preset *q = law->presets; q && q->name; q++)
    if (strcmp(q->name, name) == 0) return q;
  return NULL;
}

double ss_tau_pos(const ss_params *p, double s, double *d1, double *d2) {
  return ss_law_get(p)->tau(p, s, d1, d2);
}

double ss_tau_static(const ss_params *p) {
  const ss_law *l = ss_law_get(p);
  return l->static_bound ? l->static_bound(p) : l->tau(p, 0, NULL, NULL);
}

double ss_law_flat(const ss_params *p) { return ss_law_get(p)->flat(p); }

/* Set-valued at zero slip: a jump of the odd extension or a flat zone. */
static int set_valued(const ss_params *p) { return ss_law_flat(p) > 0 || ss_tau_static(p) > 0; }

static int regularised(const ss_params *p) {
  return (int)p->friction == SS_FRICTION_REGULARISED;
}

int ss_friction_modes(const ss_params *p) { return !regularised(p) && set_valued(p); }

const char *ss_friction_label(const ss_params *p) {
  if (regularised(p)) return "regularised";
  return set_valued(p) ? "exact" : "smooth";
}

/* Odd extension of a positive branch f: sign(s) f(|s|). */
static double odd(double (*f)(const ss_params *, double, double *, double *), const ss_params *p,
                  double s, double *d1, double *d2) {
  double f1 = 0, f2 = 0, v = 0;
  if (s > 0) {
    v = f(p, s, &f1, &f2);
  } else if (s < 0) {
    v = -f(p, -s, &f1, &f2);
    f2 = -f2;
  }
  if (d1) *d1 = f1;
  if (d2) *d2 = f2;
  return v;
}

double ss_tau_odd(const ss_params *p, double s, double *d1, double *d2) {
  return odd(ss_tau_pos, p, s, d1, d2);
}

static double reg_pos(const ss_params *p, double s, double *d1, double *d2) {
  double f1, f2, f = ss_tau_pos(p, s, &f1, &f2);
  double T = tanh(s / p->eps), sech2 = 1 - T * T;
  double T1 = sech2 / p->eps, T2 = -2 * T * sech2 / (p->eps * p->eps);
  *d1 = T1 * f + T * f1;
  *d2 = T2 * f + 2 * T1 * f1 + T * f2;
  return T * f;
}

double ss_tau_reg(const ss_params *p, double s, double *d1, double *d2) {
  if (s == 0) { /* odd() gives 0 and 0, but the slope at 0 is tau0/eps */
    if (d1) *d1 = ss_tau_static(p) / p->eps;
    if (d2) *d2 = 0;
    return 0;
  }
  return odd(reg_pos, p, s, d1, d2);
}

double ss_tau_use(const ss_params *p, double sigma, double *d1) {
  if (regularised(p)) return ss_tau_reg(p, sigma, d1, NULL);
  return ss_tau_pos(p, sigma, d1, NULL);
}

/* A law smooth at zero (tau(0) = 0, no flat zone): the odd law with the
 * slope of the positive branch at 0 (its second derivative jumps there). */
static double smooth_odd(const ss_params *p, double s, double *d1, double *d2) {
  double f1, f2, v = s >= 0 ? ss_tau_pos(p, s, &f1, &f2) : -ss_tau_pos(p, -s, &f1, &f2);
  if (d1) *d1 = f1;
  if (d2) *d2 = s >= 0 ? f2 : -f2;
  return v;
}

double ss_tau_law(const ss_params *p, double s, double *d1, double *d2) {
  if (regularised(p)) return ss_tau_reg(p, s, d1, d2);
  if (set_valued(p)) return ss_tau_odd(p, s, d1, d2);
  return smooth_odd(p, s, d1, d2);
}

double ss_friction_sliding(const ss_params *p, int mode, double z, double *dM) {
  double s = p->r * z, d1, tau;
  if (regularised(p))
    tau = ss_tau_reg(p, s, &d1, NULL);
  else if (!set_valued(p))
    tau = smooth_odd(p, s, &d1, NULL);
  else if (mode == SS_BACKWARD)
    tau = -ss_tau_pos(p, -s, &d1, NULL);
  else
    tau = ss_tau_pos(p, s, &d1, NULL);
  double rQ = p->r * p->Q;
  if (dM) *dM = rQ * d1 * p->r;
  return rQ * tau;
}
