/* The registry of derived series: one entry per quantity a user can plot or
 * export, each computed from a stored state and its wheel modes. */
#include <string.h>

#include "stickslip/sim.h"

typedef const ss_params P;
typedef const signed char M;
#define ARGS P *p, double t, const double *y, M *m, const double *y0
#define UNUSED (void)p, (void)t, (void)y, (void)m, (void)y0

static double f_phi1(ARGS) { UNUSED; return ss_abs_angle(p, 0, t, y); }
static double f_phi2(ARGS) { UNUSED; return ss_abs_angle(p, 1, t, y); }
static double f_phir(ARGS) { UNUSED; return ss_abs_angle(p, 2, t, y); }
static double f_w1(ARGS) { UNUSED; return ss_abs_rate(p, 0, y); }
static double f_w2(ARGS) { UNUSED; return ss_abs_rate(p, 1, y); }
static double f_wr(ARGS) { UNUSED; return ss_abs_rate(p, 2, y); }
static double f_s1(ARGS) { UNUSED; return p->r * y[SS_Z1]; }
static double f_s2(ARGS) { UNUSED; return p->r * y[SS_Z2]; }
static double f_Mt1(ARGS) { UNUSED; return ss_friction_torque(p, 0, m[0], y); }
static double f_Mt2(ARGS) { UNUSED; return ss_friction_torque(p, 1, m[1], y); }
static double f_tau1(ARGS) { UNUSED; return ss_friction_torque(p, 0, m[0], y) / (p->r * p->Q); }
static double f_tau2(ARGS) { UNUSED; return ss_friction_torque(p, 1, m[1], y) / (p->r * p->Q); }
static double f_twist(ARGS) { UNUSED; return y[SS_TH2] - y[SS_TH1]; }
static double f_Mshaft(ARGS) { /* with its damper's torque, when it has one */
  UNUSED;
  double T = p->k1 * (y[SS_TH2] - y[SS_TH1]);
  return p->c1 ? T + p->c1 * (y[SS_Z2] - y[SS_Z1]) : T;
}
static double f_rtwist(ARGS) { UNUSED; return y[SS_THR] - p->u * y[SS_TH2]; }
static double f_Mcoup(ARGS) {
  UNUSED;
  double T = p->kr * (y[SS_THR] - p->u * y[SS_TH2]);
  return p->cr ? T + p->cr * (y[SS_ZR] - p->u * y[SS_Z2]) : T;
}
static double f_Mm(ARGS) { UNUSED; return ss_motor_torque_state(p, y); }
static double f_mode1(ARGS) { UNUSED; return m[0]; }
static double f_mode2(ARGS) { UNUSED; return m[1]; }
static double f_Wm(ARGS) { UNUSED; return y[SS_WM]; }
static double f_Wf(ARGS) { UNUSED; return y[SS_WF]; }
static double f_Ds(ARGS) { UNUSED; return y[SS_DS]; }
static double f_Wt(ARGS) { UNUSED; return y[SS_WF] - y[SS_DS]; }
static double f_Ek(ARGS) { UNUSED; return ss_kinetic_energy(p, y); }
static double f_Ep(ARGS) { UNUSED; return ss_elastic_energy(p, y); }
static double f_Ebal(ARGS) {
  UNUSED;
  double dE = ss_kinetic_energy(p, y) + ss_elastic_energy(p, y) - ss_kinetic_energy(p, y0) -
              ss_elastic_energy(p, y0);
  return y[SS_WM] - y[SS_WF] - dE;
}

#define PHID "\u03c6\u0307"
static const ss_series_info reg[] = {
    {"t", "s", "t", "time", NULL, NULL},
    {"phi1", "rad", "\u03c6<sub>1</sub>", "angle of wheel 1", f_phi1, NULL},
    {"phi2", "rad", "\u03c6<sub>2</sub>", "angle of wheel 2", f_phi2, NULL},
    {"phir", "rad", "\u03c6<sub>r</sub>", "angle of the motor rotor", f_phir, NULL},
    {"w1", "rad/s", PHID "<sub>1</sub>", "angular velocity of wheel 1", f_w1, NULL},
    {"w2", "rad/s", PHID "<sub>2</sub>", "angular velocity of wheel 2", f_w2, NULL},
    {"wr", "rad/s", PHID "<sub>r</sub>", "angular velocity of the motor rotor", f_wr, NULL},
    {"s1", "m/s", "s<sub>1</sub>", "slip velocity of wheel 1, r w1 - v", f_s1, NULL},
    {"s2", "m/s", "s<sub>2</sub>", "slip velocity of wheel 2, r w2 - v", f_s2, NULL},
    {"tau1", "", "\u03c4<sub>1</sub>", "friction coefficient of wheel 1, Mt1/(r Q)", f_tau1, NULL},
    {"tau2", "", "\u03c4<sub>2</sub>", "friction coefficient of wheel 2, Mt2/(r Q)", f_tau2, NULL},
    {"Mt1", "Nm", "M<sub>t1</sub>", "friction torque on wheel 1", f_Mt1, NULL},
    {"Mt2", "Nm", "M<sub>t2</sub>", "friction torque on wheel 2", f_Mt2, NULL},
    {"twist", "rad", "\u03c6<sub>2</sub> \u2212 \u03c6<sub>1</sub>", "twist of the wheelset axle", f_twist, NULL},
    {"Mshaft", "Nm", "k<sub>1</sub>(\u03c6<sub>2</sub> \u2212 \u03c6<sub>1</sub>)", "torque in the wheelset axle", f_Mshaft,
     "k1 (phi2 - phi1) + c1 (w2 - w1): the spring's torque and, when c1 > 0, the damper's"},
    {"rtwist", "rad", "\u03c6<sub>r</sub> \u2212 u\u03c6<sub>2</sub>", "twist of the motor shaft", f_rtwist, NULL},
    {"Mcoupling", "Nm", "k<sub>r</sub>(\u03c6<sub>r</sub> \u2212 u\u03c6<sub>2</sub>)", "torque in the motor shaft", f_Mcoup,
     "kr (phir - u phi2) + cr (wr - u w2): the spring's torque and, when cr > 0, the damper's"},
    {"Mm", "Nm", "M<sub>m</sub>", "motor torque", f_Mm, NULL},
    {"mode1", "", "mode<sub>1</sub>", "mode of wheel 1: -1 backward, 0 stuck, 1 forward", f_mode1, NULL},
    {"mode2", "", "mode<sub>2</sub>", "mode of wheel 2: -1 backward, 0 stuck, 1 forward", f_mode2, NULL},
    {"Wm", "J", "W<sub>m</sub>", "work done by the motor since t = 0", f_Wm, NULL},
    {"Wf", "J", "W<sub>f</sub>", "work of the friction torques, integral of Mt1 w1 + Mt2 w2", f_Wf,
     "with dampers (c1, cr > 0) it also holds their dissipation, integral of c1 (w1 - w2)^2 + "
     "cr (wr - u w2)^2, so that Ebal closes and Wtrac = Wf - Dslip stays the traction work"},
    {"Dslip", "J", "D<sub>slip</sub>", "energy dissipated by slip, integral of (Mt1 s1 + Mt2 s2)/r", f_Ds,
     "with dampers (c1, cr > 0) it also holds their dissipation, integral of c1 (w1 - w2)^2 + "
     "cr (wr - u w2)^2 (as Wf does)"},
    {"Wtrac", "J", "W<sub>trac</sub>", "traction work delivered to the vehicle, Wf - Dslip", f_Wt, NULL},
    {"Ekin", "J", "E<sub>kin</sub>", "kinetic energy of the drive", f_Ek, NULL},
    {"Epot", "J", "E<sub>el</sub>", "elastic energy of the two shafts", f_Ep, NULL},
    {"Ebal", "J", "\u0394E", "energy balance Wm - Wf - (E - E(0)): zero up to solver error", f_Ebal, NULL},
};

size_t ss_series_count(void) { return sizeof reg / sizeof reg[0]; }

const ss_series_info *ss_series_at(size_t i) { return i < ss_series_count() ? &reg[i] : NULL; }

const ss_series_info *ss_series_find(const char *name) {
  if (!name) return NULL;
  for (size_t i = 0; i < ss_series_count(); i++)
    if (strcmp(reg[i].name, name) == 0) return &reg[i];
  return NULL;
}

double ss_series_value(const ss_run *run, const ss_series_info *si, size_t k) {
  if (!si->eval) return run->t[k];
  return si->eval(&run->p, run->t[k], run->y + k * SS_NY, run->mode + 2 * k, run->y0);
}

void ss_series_fill(const ss_run *run, const ss_series_info *si, double *out) {
  for (size_t k = 0; k < run->n; k++) out[k] = ss_series_value(run, si, k);
}
