/* Equations of motion in the consistent form of doc/model.md section 3 (the gear
 * term kr*u*(u*phi2 - phir), derived from the elastic energy), written in the
 * relative coordinates of model.h, per wheel mode, with the analytic
 * Jacobian. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "stickslip/model.h"

static double rolling_rate(const ss_params *p, int body) {
  return body == 2 ? p->u * p->v / p->r : p->v / p->r;
}

double ss_abs_angle(const ss_params *p, int body, double t, const double y[SS_NY]) {
  return y[SS_TH1 + body] + rolling_rate(p, body) * t;
}

double ss_abs_rate(const ss_params *p, int body, const double y[SS_NY]) {
  return y[SS_Z1 + body] + rolling_rate(p, body);
}

double ss_motor_torque(const ss_params *p, double zr) { return p->M0 + p->Km * zr; }

static int controlled(const ss_params *p) { return (int)p->control != SS_CONTROL_NONE; }

double ss_motor_torque_state(const ss_params *p, const double y[SS_NY]) {
  return controlled(p) ? y[SS_MA] : ss_motor_torque(p, y[SS_ZR]);
}

/* ---- the adhesion controller (control = slip) ---------------------------------
 * A re-adhesion controller of the kind the paper's conclusion asks for: the
 * slip measured on the rotor, s_m = r z_r / u, is held at the set point sref
 * left of the characteristic's maximum by cutting the driver's demand (the
 * motor line) by R = max(0, kp (s_m - sref) + ki xi), xi the integral of
 * s_m - sref, which runs only while the cut acts or the slip is above the set
 * point (conditional anti-windup: below it the demand passes unchanged).  The
 * motor follows the command with a first-order lag T:
 *   T Ma' = Md - R - Ma,   xi' = s_m - sref (when active). */

double ss_control_slip(const ss_params *p, const double y[SS_NY]) {
  return p->r * y[SS_ZR] / p->u;
}

static double reduction(const ss_params *p, const double y[SS_NY], double *e) {
  *e = ss_control_slip(p, y) - p->ctl_sref;
  return p->ctl_kp * *e + p->ctl_ki * y[SS_XI];
}

double ss_control_command(const ss_params *p, const double y[SS_NY], int *active) {
  double e, R = reduction(p, y, &e);
  if (active) *active = R > 0 || e > 0;
  return ss_motor_torque(p, y[SS_ZR]) - (R > 0 ? R : 0);
}

/* The dampers' torques (doc/model.md section 3): the axle's c1 (z1 - z2) and
 * the motor shaft's cr (u z2 - zr), as k1 d and kr e with rates for angles;
 * exactly 0 (no rounding of a sum with 0) when there is no damper. */
static double axle_damper(const ss_params *p, const double y[SS_NY]) {
  return p->c1 ? p->c1 * (y[SS_Z1] - y[SS_Z2]) : 0;
}

static double shaft_damper(const ss_params *p, const double y[SS_NY]) {
  return p->cr ? p->cr * (p->u * y[SS_Z2] - y[SS_ZR]) : 0;
}

double ss_damper_power(const ss_params *p, const double y[SS_NY]) {
  double dz = y[SS_Z1] - y[SS_Z2], ez = p->u * y[SS_Z2] - y[SS_ZR];
  return p->c1 * dz * dz + p->cr * ez * ez;
}

/* The torques on wheel 1, wheel 2 and the rotor from the two shafts. */
static double shaft_torque(const ss_params *p, int body, const double y[SS_NY]) {
  double d = y[SS_TH1] - y[SS_TH2], e = p->u * y[SS_TH2] - y[SS_THR];
  double ta = p->k1 * d, ts = p->kr * e, ca = axle_damper(p, y), cs = shaft_damper(p, y);
  if (body == 0) return p->c1 ? -ta - ca : -ta;
  if (body == 2) return p->cr ? ts + cs : ts;
  if (!p->c1 && !p->cr) return ta - p->kr * p->u * e; /* the paper's, to the last bit */
  return ta + ca - p->u * (ts + cs);
}

double ss_needed_torque(const ss_params *p, int wheel, const double y[SS_NY]) {
  double d = y[SS_TH1] - y[SS_TH2];
  if (!p->c1 && !p->cr) { /* the paper's expressions, to the last bit */
    if (wheel == 0) return -p->k1 * d;
    return p->k1 * d - p->kr * p->u * (p->u * y[SS_TH2] - y[SS_THR]);
  }
  return shaft_torque(p, wheel, y);
}

void ss_needed_torque_grad(const ss_params *p, int wheel, double *g) {
  if (wheel == 0) {
    g[SS_TH1] = -p->k1;
    g[SS_TH2] = p->k1;
    if (p->c1 || p->cr) g[SS_Z1] = -p->c1, g[SS_Z2] = p->c1;
  } else {
    g[SS_TH1] = p->k1;
    g[SS_TH2] = -p->k1 - p->kr * p->u * p->u;
    g[SS_THR] = p->kr * p->u;
    if (p->c1 || p->cr) {
      g[SS_Z1] = p->c1;
      g[SS_Z2] = -p->c1 - p->cr * p->u * p->u;
      g[SS_ZR] = p->cr * p->u;
    }
  }
}

static int stuck(const ss_params *p, int mode) {
  return mode == SS_STUCK && ss_friction_modes(p);
}

double ss_friction_torque(const ss_params *p, int wheel, int mode, const double y[SS_NY]) {
  if (stuck(p, mode)) return ss_needed_torque(p, wheel, y);
  return ss_friction_sliding(p, mode, y[SS_Z1 + wheel], NULL);
}

/* Reads y[SS_MA] and y[SS_XI] only with a controller: without one, y may be
 * the solver's shorter state (ss_state_size entries). */
void ss_rhs(const ss_params *p, const int mode[2], const double y[SS_NY], double ydot[SS_NY]) {
  double Mt1 = ss_friction_torque(p, 0, mode[0], y);
  double Mt2 = ss_friction_torque(p, 1, mode[1], y);
  double Mm = ss_motor_torque_state(p, y);
  ydot[SS_TH1] = y[SS_Z1];
  ydot[SS_TH2] = y[SS_Z2];
  ydot[SS_THR] = y[SS_ZR];
  ydot[SS_Z1] = stuck(p, mode[0]) ? 0 : (shaft_torque(p, 0, y) - Mt1) / p->I;
  ydot[SS_Z2] = stuck(p, mode[1]) ? 0 : (shaft_torque(p, 1, y) - Mt2) / p->Ip;
  ydot[SS_ZR] = (shaft_torque(p, 2, y) + Mm) / p->Ir;
  ydot[SS_WM] = Mm * ss_abs_rate(p, 2, y);
  ydot[SS_WF] = Mt1 * ss_abs_rate(p, 0, y) + Mt2 * ss_abs_rate(p, 1, y);
  ydot[SS_DS] = Mt1 * y[SS_Z1] + Mt2 * y[SS_Z2]; /* (Mt s / r) with s = r z */
  if (p->c1 || p->cr) { /* the dampers' dissipation, in both (model.h) */
    double Pd = ss_damper_power(p, y);
    ydot[SS_WF] += Pd;
    ydot[SS_DS] += Pd;
  }
  ydot[SS_MA] = ydot[SS_XI] = 0;
  if (controlled(p)) {
    int active;
    double cmd = ss_control_command(p, y, &active);
    ydot[SS_MA] = (cmd - y[SS_MA]) / p->ctl_T;
    ydot[SS_XI] = active ? ss_control_slip(p, y) - p->ctl_sref : 0;
  }
}

/* Wheel i's friction torque (as ss_friction_torque) and its gradient with
 * respect to the state: one evaluation of the law for both. */
static double torque_grad(const ss_params *p, int wheel, int mode, const double y[SS_NY],
                          double g[SS_NY]) {
  memset(g, 0, sizeof(double) * SS_NY);
  if (stuck(p, mode)) {
    ss_needed_torque_grad(p, wheel, g);
    return ss_needed_torque(p, wheel, y);
  }
  return ss_friction_sliding(p, mode, y[SS_Z1 + wheel], &g[SS_Z1 + wheel]);
}

/* As ss_rhs, reads the controller's entries of y only with a controller. */
void ss_jac(const ss_params *p, const int mode[2], const double y[SS_NY],
            double J[SS_NY * SS_NY]) {
  double g1[SS_NY], g2[SS_NY];
  double Mt1 = torque_grad(p, 0, mode[0], y, g1);
  double Mt2 = torque_grad(p, 1, mode[1], y, g2);
  double Mm = ss_motor_torque_state(p, y);
  double w1 = ss_abs_rate(p, 0, y), w2 = ss_abs_rate(p, 1, y);
  double k1 = p->k1, kr = p->kr, u = p->u;
  memset(J, 0, sizeof(double) * SS_NY * SS_NY);
#define A(i, j) J[(i) * SS_NY + (j)]
  A(SS_TH1, SS_Z1) = 1;
  A(SS_TH2, SS_Z2) = 1;
  A(SS_THR, SS_ZR) = 1;
  if (!stuck(p, mode[0])) {
    A(SS_Z1, SS_TH1) = -k1 / p->I;
    A(SS_Z1, SS_TH2) = k1 / p->I;
    for (int j = 0; j < SS_NY; j++) A(SS_Z1, j) -= g1[j] / p->I;
  }
  if (!stuck(p, mode[1])) {
    A(SS_Z2, SS_TH1) = k1 / p->Ip;
    A(SS_Z2, SS_TH2) = (-k1 - kr * u * u) / p->Ip;
    A(SS_Z2, SS_THR) = kr * u / p->Ip;
    for (int j = 0; j < SS_NY; j++) A(SS_Z2, j) -= g2[j] / p->Ip;
  }
  A(SS_ZR, SS_TH2) = kr * u / p->Ir;
  A(SS_ZR, SS_THR) = -kr / p->Ir;
  if (controlled(p)) { /* the rotor is driven by the actuator's torque */
    double e, R = reduction(p, y, &e), k = p->r / p->u;
    int cut = R > 0, active = cut || e > 0;
    A(SS_ZR, SS_MA) = 1 / p->Ir;
    A(SS_WM, SS_ZR) = Mm;
    A(SS_WM, SS_MA) = ss_abs_rate(p, 2, y);
    A(SS_MA, SS_ZR) = (p->Km - (cut ? p->ctl_kp * k : 0)) / p->ctl_T;
    A(SS_MA, SS_XI) = -(cut ? p->ctl_ki : 0) / p->ctl_T;
    A(SS_MA, SS_MA) = -1 / p->ctl_T;
    A(SS_XI, SS_ZR) = active ? k : 0;
  } else {
    A(SS_ZR, SS_ZR) = p->Km / p->Ir;
    A(SS_WM, SS_ZR) = p->Km * ss_abs_rate(p, 2, y) + Mm;
  }
  for (int j = 0; j < SS_NY; j++) {
    A(SS_WF, j) = g1[j] * w1 + g2[j] * w2;
    A(SS_DS, j) = g1[j] * y[SS_Z1] + g2[j] * y[SS_Z2];
  }
  A(SS_WF, SS_Z1) += Mt1;
  A(SS_WF, SS_Z2) += Mt2;
  A(SS_DS, SS_Z1) += Mt1;
  A(SS_DS, SS_Z2) += Mt2;
  if (p->c1 || p->cr) { /* the dampers' rows: as the springs', in the rates */
    double c1 = p->c1, cr = p->cr, dz = y[SS_Z1] - y[SS_Z2], ez = u * y[SS_Z2] - y[SS_ZR];
    if (!stuck(p, mode[0])) {
      A(SS_Z1, SS_Z1) -= c1 / p->I;
      A(SS_Z1, SS_Z2) += c1 / p->I;
    }
    if (!stuck(p, mode[1])) {
      A(SS_Z2, SS_Z1) += c1 / p->Ip;
      A(SS_Z2, SS_Z2) -= (c1 + cr * u * u) / p->Ip;
      A(SS_Z2, SS_ZR) += cr * u / p->Ip;
    }
    A(SS_ZR, SS_Z2) += cr * u / p->Ir;
    A(SS_ZR, SS_ZR) -= cr / p->Ir;
    double dP[3] = {2 * c1 * dz, -2 * c1 * dz + 2 * cr * u * ez, -2 * cr * ez};
    for (int k = 0; k < 3; k++) {
      A(SS_WF, SS_Z1 + k) += dP[k];
      A(SS_DS, SS_Z1 + k) += dP[k];
    }
  }
#undef A
}

double ss_kinetic_energy(const ss_params *p, const double y[SS_NY]) {
  double w1 = ss_abs_rate(p, 0, y), w2 = ss_abs_rate(p, 1, y), wr = ss_abs_rate(p, 2, y);
  return 0.5 * (p->I * w1 * w1 + p->Ip * w2 * w2 + p->Ir * wr * wr);
}

double ss_elastic_energy(const ss_params *p, const double y[SS_NY]) {
  double d = y[SS_TH1] - y[SS_TH2], e = y[SS_THR] - p->u * y[SS_TH2];
  return 0.5 * (p->k1 * d * d + p->kr * e * e);
}

/* ---- Derivatives in the parameters (forward sensitivities, sim.h) -------------
 * d f / d p of the mechanical states (th1 th2 thr z1 z2 zr) for the
 * parameters the equations hold explicitly; the functions above are not
 * touched (their numbers stay the paper's, bit for bit). */

enum { PD_M0, PD_KM, PD_K1, PD_KR, PD_C1, PD_CR, PD_I, PD_IP, PD_IR, PD_Q, PD_LAW };

static const char *const pd_names[] = {"M0", "Km", "k1", "kr", "c1", "cr", "I", "Ip", "Ir", "Q"};

/* The index of name in the law's parameter list (ss_law.params), -1 if none. */
int ss_law_par_index(const ss_params *p, const char *name) {
  const ss_law *law = ss_law_get(p);
  if (!law->tau_par || !name || !*name) return -1;
  const char *s = law->params;
  size_t len = strlen(name);
  for (int i = 0; *s; i++) {
    while (*s == ' ') s++;
    size_t w = strcspn(s, " ");
    if (w == len && strncmp(s, name, len) == 0) return i;
    s += w;
  }
  return -1;
}

/* PD_* or PD_LAW + the law's index of pi; -1: no analytic derivative. */
static int pd_id(const ss_params *p, const ss_param_info *pi) {
  if (!pi) return -1;
  for (int i = 0; i < PD_LAW; i++)
    if (strcmp(pi->name, pd_names[i]) == 0) return i;
  int j = ss_law_par_index(p, pi->name);
  return j >= 0 ? PD_LAW + j : -1;
}

int ss_rhs_par_known(const ss_params *p, const ss_param_info *pi) { return pd_id(p, pi) >= 0; }

/* The law's derivative in its parameter j at s >= 0 (ss_law.tau_par). */
static double tau_par_at(const ss_params *p, double s, int j) {
  double g[16] = {0};
  ss_law_get(p)->tau_par(p, s, g);
  return g[j];
}

static int set_valued_law(const ss_params *p) {
  return ss_law_flat(p) > 0 || ss_tau_static(p) > 0;
}

double ss_friction_sliding_par(const ss_params *p, int mode, double z, int which) {
  double s = p->r * z, rQ = p->r * p->Q;
  if (which < 0) return ss_friction_sliding(p, mode, z, NULL) / p->Q;
  if (!ss_law_get(p)->tau_par) return 0;
  double d;
  if ((int)p->friction == SS_FRICTION_REGULARISED)
    d = s == 0 ? 0 : tanh(s / p->eps) * tau_par_at(p, fabs(s), which);
  else if (!set_valued_law(p))
    d = s >= 0 ? tau_par_at(p, s, which) : -tau_par_at(p, -s, which);
  else if (mode == SS_BACKWARD)
    d = -tau_par_at(p, -s, which);
  else
    d = tau_par_at(p, s, which);
  return rQ * d;
}

double ss_bound_par(const ss_params *p, int which) {
  if (which < 0) return p->r * ss_tau_static(p);
  if (!ss_law_get(p)->tau_par) return 0;
  return p->r * p->Q * tau_par_at(p, 0, which);
}

double ss_flat_par(const ss_params *p, int which) {
  if (which < 0 || !ss_law_get(p)->tau_par) return 0;
  /* the flat zone's width is a plain function of the law's parameters (the
   * paper's: b itself): a central difference is exact to rounding */
  char names[256];
  snprintf(names, sizeof names, "%s", ss_law_get(p)->params);
  int i = 0;
  for (char *save = NULL, *w = strtok_r(names, " ", &save); w; w = strtok_r(NULL, " ", &save), i++) {
    if (i != which) continue;
    const ss_param_info *pi = ss_param_find(w);
    if (!pi) return 0;
    ss_params q = *p;
    double *x = (double *)((char *)&q + pi->offset), x0 = *x, h = 1e-6 * (fabs(x0) > 0 ? fabs(x0) : 1);
    *x = x0 + h;
    double up = ss_law_flat(&q);
    *x = x0 - h;
    double dn = ss_law_flat(&q);
    return (up - dn) / (2 * h);
  }
  return 0;
}

double ss_needed_torque_par(const ss_params *p, int wheel, const double y[SS_NY],
                            const ss_param_info *pi) {
  double d = y[SS_TH1] - y[SS_TH2], dz = y[SS_Z1] - y[SS_Z2];
  double e = p->u * y[SS_TH2] - y[SS_THR], ez = p->u * y[SS_Z2] - y[SS_ZR];
  switch (pd_id(p, pi)) {
  case PD_K1: return wheel == 0 ? -d : d;
  case PD_C1: return wheel == 0 ? -dz : dz;
  case PD_KR: return wheel == 0 ? 0 : -p->u * e;
  case PD_CR: return wheel == 0 ? 0 : -p->u * ez;
  default: return 0;
  }
}

double ss_static_bound_par(const ss_params *p, const ss_param_info *pi) {
  int id = pd_id(p, pi);
  if (id == PD_Q) return ss_bound_par(p, -1);
  return id >= PD_LAW ? ss_bound_par(p, id - PD_LAW) : 0;
}

double ss_law_flat_par(const ss_params *p, const ss_param_info *pi) {
  int id = pd_id(p, pi);
  return id >= PD_LAW ? ss_flat_par(p, id - PD_LAW) : 0;
}

int ss_rhs_par(const ss_params *p, const int mode[2], const double y[SS_NY],
               const ss_param_info *pi, double df[6]) {
  int id = pd_id(p, pi);
  for (int i = 0; i < 6; i++) df[i] = 0;
  if (id < 0) return SS_EINVAL;
  double d = y[SS_TH1] - y[SS_TH2], dz = y[SS_Z1] - y[SS_Z2];
  double e = p->u * y[SS_TH2] - y[SS_THR], ez = p->u * y[SS_Z2] - y[SS_ZR];
  /* the generalised forces' derivatives on wheel 1, wheel 2 and the rotor */
  double F[3] = {0, 0, 0};
  switch (id) {
  case PD_M0: F[2] = 1; break;
  case PD_KM: F[2] = y[SS_ZR]; break;
  case PD_K1: F[0] = -d, F[1] = d; break;
  case PD_C1: F[0] = -dz, F[1] = dz; break;
  case PD_KR: F[1] = -p->u * e, F[2] = e; break;
  case PD_CR: F[1] = -p->u * ez, F[2] = ez; break;
  case PD_I: case PD_IP: case PD_IR: { /* z' = F / J: d/dJ = -z' / J */
    double f[SS_NY];
    ss_rhs(p, mode, y, f);
    int b = id - PD_I;
    const double J[3] = {p->I, p->Ip, p->Ir};
    df[SS_Z1 + b] = -f[SS_Z1 + b] / J[b];
    return SS_OK;
  }
  default: /* Q and the law's: the sliding wheels' friction */
    for (int w = 0; w < 2; w++)
      if (!stuck(p, mode[w]))
        F[w] = -ss_friction_sliding_par(p, mode[w], y[SS_Z1 + w], id == PD_Q ? -1 : id - PD_LAW);
    break;
  }
  if (!stuck(p, mode[0])) df[SS_Z1] = F[0] / p->I;
  if (!stuck(p, mode[1])) df[SS_Z2] = F[1] / p->Ip;
  df[SS_ZR] = F[2] / p->Ir;
  return SS_OK;
}
