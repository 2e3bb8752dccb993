/* The one parameter table: name, symbol, unit, default, range, description.
 * set, show, completion, help, validation, save and the report all read it. */
#include "stickslip/model.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define F(field) offsetof(ss_params, field)
#define ROLLING NAN

static const char *const friction_choices[] = {"exact", "regularised", NULL};
static const char *const law_choices[] = {"paper", "polach", "table", NULL};
static const char *const control_choices[] = {"none", "slip", NULL};
static const char *const method_choices[] = {"radau", "bdf", NULL};

/* Ranges are wide enough for any real drive and narrow enough that the model
 * stays meaningful (positive masses, stiffnesses, loads). */
static const ss_param_info table[] = {
    {"Q", "Q", "N", "vehicle", 82e3, 0, 1e8, SS_PF_MIN_OPEN, NULL, F(Q), "vertical wheel load"},
    {"r", "r", "m", "vehicle", 0.625, 0, 10, SS_PF_MIN_OPEN, NULL, F(r), "wheel radius"},
    {"v", "v", "m/s", "vehicle", 2, 0, 200, SS_PF_MIN_OPEN, NULL, F(v), "forward speed of the vehicle"},
    {"u", "u", "", "vehicle", 3.65, 0, 100, SS_PF_MIN_OPEN, NULL, F(u), "gear transmission ratio"},
    {"k1", "k<sub>1</sub>", "Nm/rad", "vehicle", 763e4, 0, 1e12, SS_PF_MIN_OPEN, NULL, F(k1),
     "torsional stiffness of the wheelset axle"},
    {"kr", "k<sub>r</sub>", "Nm/rad", "vehicle", 34e4, 0, 1e12, SS_PF_MIN_OPEN, NULL, F(kr),
     "torsional stiffness of the motor shaft"},
    {"c1", "c<sub>1</sub>", "Nms/rad", "vehicle", 0, 0, 1e9, 0, NULL, F(c1),
     "viscous damper parallel to the axle k1: torque c1 (w1 - w2) (not in the paper: 0)"},
    {"cr", "c<sub>r</sub>", "Nms/rad", "vehicle", 0, 0, 1e9, 0, NULL, F(cr),
     "viscous damper parallel to the motor shaft kr: torque cr (wr - u w2) (not in the paper: 0)"},
    {"I", "I", "kg m^2", "vehicle", 185, 0, 1e6, SS_PF_MIN_OPEN, NULL, F(I),
     "moment of inertia of wheel 1"},
    {"Ip", "I\u2032", "kg m^2", "vehicle", 210, 0, 1e6, SS_PF_MIN_OPEN, NULL, F(Ip),
     "moment of inertia of wheel 2 with the gear (the paper's I')"},
    {"Ir", "I<sub>r</sub>", "kg m^2", "vehicle", 55, 0, 1e6, SS_PF_MIN_OPEN, NULL, F(Ir),
     "moment of inertia of the motor rotor"},
    {"M0", "M<sub>0</sub>", "Nm", "motor", 15300, -1e7, 1e7, 0, NULL, F(M0),
     "motor torque at the rolling rotor speed u v/r"},
    {"Km", "K<sub>m</sub>", "Nms/rad", "motor", -10000, -1e8, 1e8, 0, NULL, F(Km),
     "slope of the motor torque against rotor speed"},
    {"tau0", "\u03c4<sub>0</sub>", "", "friction", 0.1, 0, 10, 0, NULL, F(tau0),
     "friction coefficient at zero slip (the 0.1 of eq 10)"},
    {"a", "a", "(m/s)^-alpha", "friction", 1.14, 0, 1e3, 0, NULL, F(a), "amplitude of the slip term"},
    {"b", "b", "m/s", "friction", 1e-5, 0, 1, SS_PF_MIN_OPEN, NULL, F(b),
     "slip velocity where the slip term starts"},
    {"c", "c", "(m/s)^-beta", "friction", 5.69, 0, 1e4, 0, NULL, F(c), "decay rate of the slip term"},
    {"alpha", "\u03b1", "", "friction", 0.212, 0, 10, SS_PF_MIN_OPEN, NULL, F(alpha),
     "exponent of (s-b)"},
    {"beta", "\u03b2", "", "friction", 0.811, 0, 10, SS_PF_MIN_OPEN, NULL, F(beta),
     "exponent of s in the decay"},
    {"law", "", "", "friction", SS_LAW_PAPER, 0, 2, SS_PF_ENUM, law_choices, F(law),
     "friction law: paper (eq 10), polach (Wear 258, 2005) or table (set friction table FILE)"},
    {"friction", "", "", "friction", SS_FRICTION_EXACT, 0, 1, SS_PF_ENUM, friction_choices,
     F(friction), "treatment at zero slip: exact (stick/slip modes) or regularised (tanh)"},
    {"delta", "\u03b4", "m/s", "friction", 1e-7, 0, 1e-3, 0, NULL, F(delta),
     "width of the C1 blend of (s-b)^alpha above b (0 = none)"},
    {"eps", "\u03b5", "m/s", "friction", 1e-4, 0, 1, SS_PF_MIN_OPEN, NULL, F(eps),
     "width of tanh(s/eps) in the regularised law"},
    {"pol_mu0", "\u03bc<sub>0</sub>", "", "friction", 0.55, 0, 2, SS_PF_MIN_OPEN, NULL, F(pol_mu0),
     "Polach: friction coefficient at zero slip velocity (Polach 2005: dry 0.55, wet 0.30)"},
    {"pol_A", "A", "", "friction", 0.40, 0, 1, 0, NULL, F(pol_A),
     "Polach: ratio mu(infinite slip)/mu0 (Polach 2005: dry 0.40, wet 0.40)"},
    {"pol_B", "B", "s/m", "friction", 0.60, 0, 100, 0, NULL, F(pol_B),
     "Polach: decay of mu with the slip velocity (Polach 2005: dry 0.60, wet 0.20)"},
    {"pol_kA", "k<sub>A</sub>", "", "friction", 1.00, 0, 1, SS_PF_MIN_OPEN, NULL, F(pol_kA),
     "Polach: reduction factor in the area of adhesion (Polach 2005: dry 1.00, wet 0.30)"},
    {"pol_kS", "k<sub>S</sub>", "", "friction", 0.40, 0, 1, SS_PF_MIN_OPEN, NULL, F(pol_kS),
     "Polach: reduction factor in the area of slip, Polach has kS <= kA (2005: dry 0.40, wet 0.10)"},
    {"pol_C", "C", "N/m^3", "friction", 2.06e13, 0, 1e15, SS_PF_MIN_OPEN, NULL, F(pol_C),
     "Polach: contact stiffness C of the stress gradient; default 3 G c11/(8 a), Kalker G = 80 "
     "GPa, c11 = 4.12 (circular contact): assumed, not in Polach 2005"},
    {"pol_a", "a<sub>c</sub>", "m", "friction", 0.006, 0, 0.1, SS_PF_MIN_OPEN, NULL, F(pol_a),
     "Polach: longitudinal semi-axis of the contact ellipse (assumed 6 mm)"},
    {"pol_b", "b<sub>c</sub>", "m", "friction", 0.006, 0, 0.1, SS_PF_MIN_OPEN, NULL, F(pol_b),
     "Polach: lateral semi-axis of the contact ellipse (assumed 6 mm)"},
    {"control", "", "", "control", SS_CONTROL_NONE, 0, 1, SS_PF_ENUM, control_choices, F(control),
     "adhesion controller: none (eq 16 drives the rotor) or slip (PI on the slip, torque cut)"},
    {"ctl_sref", "s<sub>ref</sub>", "m/s", "control", 0.012, 0, 10, SS_PF_MIN_OPEN, NULL,
     F(ctl_sref), "slip set point, left of the characteristic's maximum (eq 10: s_M = 0.0224)"},
    {"ctl_kp", "k<sub>p</sub>", "Ns", "control", 2e5, 0, 1e9, 0, NULL, F(ctl_kp),
     "proportional gain: Nm of motor torque cut per m/s of slip above the set point"},
    {"ctl_ki", "k<sub>i</sub>", "N", "control", 4e6, 0, 1e11, 0, NULL, F(ctl_ki),
     "integral gain: Nm of torque cut per m of integrated slip error"},
    {"ctl_T", "T<sub>a</sub>", "s", "control", 0.01, 0, 10, SS_PF_MIN_OPEN, NULL, F(ctl_T),
     "time constant of the first-order lag of the motor torque (inverter, 10 ms)"},
    {"phi1_0", "\u03c6<sub>1</sub>(0)", "rad", "initial", 0, -1e6, 1e6, 0, NULL, F(phi1_0),
     "initial angle of wheel 1"},
    {"phi2_0", "\u03c6<sub>2</sub>(0)", "rad", "initial", 0, -1e6, 1e6, 0, NULL, F(phi2_0),
     "initial angle of wheel 2"},
    {"phir_0", "\u03c6<sub>r</sub>(0)", "rad", "initial", 0, -1e6, 1e6, 0, NULL, F(phir_0),
     "initial angle of the rotor"},
    {"w1_0", "\u03c6\u0307<sub>1</sub>(0)", "rad/s", "initial", ROLLING, -1e4, 1e4, SS_PF_ROLLING,
     NULL, F(w1_0), "initial rate of wheel 1 (rolling = v/r)"},
    {"w2_0", "\u03c6\u0307<sub>2</sub>(0)", "rad/s", "initial", ROLLING, -1e4, 1e4, SS_PF_ROLLING,
     NULL, F(w2_0), "initial rate of wheel 2 (rolling = v/r)"},
    {"wr_0", "\u03c6\u0307<sub>r</sub>(0)", "rad/s", "initial", ROLLING, -1e5, 1e5, SS_PF_ROLLING,
     NULL, F(wr_0), "initial rate of the rotor (rolling = u v/r)"},
    {"method", "", "", "solver", SS_METHOD_RADAU, 0, 1, SS_PF_ENUM, method_choices, F(method),
     "integrator of transients: radau (Radau IIA, order 5) or bdf (CVODE); cycles, branches and "
     "the regularised treatment take bdf"},
    {"rtol", "rtol", "", "solver", 1e-8, 1e-14, 1e-2, 0, NULL, F(rtol),
     "relative tolerance of the integrator"},
    {"atol", "atol", "", "solver", 1e-10, 1e-16, 1, 0, NULL, F(atol),
     "absolute tolerance of the integrator on angles and rates (energies: atol*1e3)"},
    {"hmax", "h<sub>max</sub>", "s", "solver", 0, 0, 1e3, 0, NULL, F(hmax),
     "largest step the integrator may take (0 = no limit)"},
    {"dt", "\u0394t", "s", "solver", 1e-3, 1e-7, 1e3, 0, NULL, F(dt),
     "output step of the uniform time grid"},
    {"maxsteps", "", "", "solver", 1e7, 1, 1e12, SS_PF_INT, NULL, F(maxsteps),
     "largest number of integrator steps in one run"},
    {"maxpoints", "", "", "solver", 2e6, 2, 1e7, SS_PF_INT, NULL, F(maxpoints),
     "largest number of output points of one run (t/dt + 1)"},
    {"chat_n", "", "", "solver", 200, 2, 1e6, SS_PF_INT, NULL, F(chat_n),
     "chattering guard: this many switches of one wheel ..."},
    {"chat_window", "", "s", "solver", 1e-3, 0, 1e3, SS_PF_MIN_OPEN, NULL, F(chat_window),
     "... within this time stop the run"},
};

size_t ss_param_count(void) { return sizeof table / sizeof table[0]; }

const ss_param_info *ss_param_at(size_t i) { return i < ss_param_count() ? &table[i] : NULL; }

const ss_param_info *ss_param_find(const char *name) {
  if (!name) return NULL;
  for (size_t i = 0; i < ss_param_count(); i++)
    if (strcmp(table[i].name, name) == 0) return &table[i];
  return NULL;
}

static double *slot(ss_params *p, const ss_param_info *pi) {
  return (double *)((char *)p + pi->offset);
}

double ss_param_get(const ss_params *p, const ss_param_info *pi) {
  return *(const double *)((const char *)p + pi->offset);
}

void ss_params_default(ss_params *p) {
  memset(p, 0, sizeof *p);
  for (size_t i = 0; i < ss_param_count(); i++) *slot(p, &table[i]) = table[i].def;
}

static int check_value(const ss_param_info *pi, double x, ss_error *err) {
  char v[32], lo[32], hi[32];
  if (isnan(x) && (pi->flags & SS_PF_ROLLING)) return SS_OK;
  if (!isfinite(x))
    return ss_error_set(err, SS_EINVAL, "%s = %s is not a finite number", pi->name,
                        ss_format_double(x, v, sizeof v));
  if (pi->flags & SS_PF_ENUM) {
    size_t n = 0;
    while (pi->choices[n]) n++;
    if (x != floor(x) || x < 0 || x >= (double)n)
      return ss_error_set(err, SS_EINVAL, "%s: choice index %s is not valid", pi->name,
                          ss_format_double(x, v, sizeof v));
    return SS_OK;
  }
  int below = (pi->flags & SS_PF_MIN_OPEN) ? x <= pi->min : x < pi->min;
  int above = (pi->flags & SS_PF_MAX_OPEN) ? x >= pi->max : x > pi->max;
  if (below || above)
    return ss_error_set(err, SS_EINVAL, "%s = %s%s%s is out of range: accepted %c%s, %s%c", pi->name,
                        ss_format_double(x, v, sizeof v), *pi->unit ? " " : "", pi->unit,
                        (pi->flags & SS_PF_MIN_OPEN) ? '(' : '[',
                        ss_format_double(pi->min, lo, sizeof lo),
                        ss_format_double(pi->max, hi, sizeof hi),
                        (pi->flags & SS_PF_MAX_OPEN) ? ')' : ']');
  if ((pi->flags & SS_PF_INT) && x != floor(x))
    return ss_error_set(err, SS_EINVAL, "%s = %s: an integer is expected", pi->name,
                        ss_format_double(x, v, sizeof v));
  return SS_OK;
}

int ss_param_set(ss_params *p, const ss_param_info *pi, double x, ss_error *err) {
  int rc = check_value(pi, x, err);
  if (rc) return rc;
  *slot(p, pi) = x;
  return SS_OK;
}

int ss_param_parse(const ss_param_info *pi, const char *text, double *x, ss_error *err) {
  if (pi->flags & SS_PF_ENUM) {
    /* The exact name, else a unique prefix (as commands take them). */
    char list[128] = "";
    size_t len = strlen(text), hit = 0, nhit = 0;
    for (size_t i = 0; pi->choices[i]; i++) {
      if (strcmp(text, pi->choices[i]) == 0) {
        *x = (double)i;
        return SS_OK;
      }
      if (len && strncmp(text, pi->choices[i], len) == 0) hit = i, nhit++;
      if (i) strncat(list, ", ", sizeof list - strlen(list) - 1);
      strncat(list, pi->choices[i], sizeof list - strlen(list) - 1);
    }
    if (nhit == 1) {
      *x = (double)hit;
      return SS_OK;
    }
    return ss_error_set(err, SS_EINVAL, "%s: '%s' is %s: accepted %s", pi->name, text,
                        nhit ? "ambiguous" : "not a choice", list);
  }
  if ((pi->flags & SS_PF_ROLLING) && strcmp(text, "rolling") == 0) {
    *x = NAN;
    return SS_OK;
  }
  ss_error e;
  if (ss_parse_double(text, x, &e))
    return ss_error_set(err, SS_EINVAL, "%s: %s", pi->name, e.msg);
  return check_value(pi, *x, err);
}

char *ss_param_format(const ss_param_info *pi, double x, char *buf, size_t size) {
  if (pi->flags & SS_PF_ENUM) {
    size_t i = (size_t)x;
    snprintf(buf, size, "%s", pi->choices[i]);
  } else if ((pi->flags & SS_PF_ROLLING) && isnan(x)) {
    snprintf(buf, size, "rolling");
  } else {
    ss_format_double(x, buf, size);
  }
  return buf;
}

int ss_params_check(const ss_params *p, ss_error *err) {
  for (size_t i = 0; i < ss_param_count(); i++) {
    int rc = check_value(&table[i], ss_param_get(p, &table[i]), err);
    if (rc) return rc;
  }
  if ((int)p->law == SS_LAW_TABLE && !(p->table.n >= SS_TABLE_MIN) && !p->table.jump)
    return ss_error_set(err, SS_EINVAL,
                        "law = table but no characteristic is loaded: use set friction table "
                        "FILE.csv");
  return SS_OK;
}

void ss_initial_state(const ss_params *p, double y[SS_NY]) {
  double roll = p->v / p->r;
  y[SS_TH1] = p->phi1_0;
  y[SS_TH2] = p->phi2_0;
  y[SS_THR] = p->phir_0;
  y[SS_Z1] = isnan(p->w1_0) ? 0 : p->w1_0 - roll;
  y[SS_Z2] = isnan(p->w2_0) ? 0 : p->w2_0 - roll;
  y[SS_ZR] = isnan(p->wr_0) ? 0 : p->wr_0 - p->u * roll;
  y[SS_WM] = y[SS_WF] = y[SS_DS] = 0;
  y[SS_MA] = y[SS_XI] = 0;
  if ((int)p->control != SS_CONTROL_NONE) y[SS_MA] = ss_motor_torque(p, y[SS_ZR]);
}

int ss_params_need_plain(const ss_params *p, const char *what, ss_error *err) {
  if (ss_state_size(p) == SS_NY_PLAIN) return SS_OK;
  return ss_error_set(err, SS_EINVAL,
                      "%s: not with the adhesion controller on (control slip): its states (the "
                      "actuator's torque Ma, the slip integral xi) are in no steady state, cycle "
                      "or variational equation of these analyses; set control none, or study the "
                      "controlled drive with run and control",
                      what);
}

/* Computing per integrator step (the Radau method on the paper's case:
 * 200 130 steps in 1.07 s with hmax = 1e-6 s), and the widths below which
 * the integrator crawls or stalls at the default tolerances (0.2 s runs of
 * the paper's case: delta = 0 takes 445 167 steps and 4.9 s, 1e-11 m/s 1568
 * steps, 1e-12 m/s did not finish in 20 s; the regularised law with eps =
 * 1e-12 m/s 5113 steps, 5e-13 m/s 70 353 steps, 2e-13 m/s none in 10 s). */
#define SLOW_STEP_S 5e-6
#define SLOW_DELTA0_STEPS 2.2e6 /* steps per simulated second of stick-slip with delta = 0 */
#define SLOW_DELTA0_S 20        /* and seconds of computing (4.9 s for 0.2 s, 16 s for 1 s) */
#define SLOW_DELTA_MIN 1e-11    /* m/s */
#define SLOW_EPS_MIN 1e-12      /* m/s */

double ss_params_slow(const ss_params *p, char *why, size_t size) {
  char b[32];
  double cost = 0;
  size_t n = 0;
  if (size) why[0] = 0;
#define SLOW_SAY(...)                                                                    \
  do {                                                                                   \
    if (n < size) n += (size_t)snprintf(why + n, size - n, "%s", n ? "; " : "");         \
    if (n < size) n += (size_t)snprintf(why + n, size - n, __VA_ARGS__);                 \
  } while (0)
  int paper = (int)p->law == SS_LAW_PAPER;
  int reg = (int)p->friction == SS_FRICTION_REGULARISED;
  if (paper && p->delta == 0) {
    cost = fmax(cost, SLOW_DELTA0_S);
    SLOW_SAY("delta = 0 leaves the law's corner at s = b unsmoothed and the integrator crawls "
             "over it: about %.0f million steps, %.0f s of computing, per simulated second of "
             "stick-slip (with the default 1e-07 m/s some thousands)",
             SLOW_DELTA0_STEPS / 1e6, (double)SLOW_DELTA0_S);
  } else if (paper && p->delta < SLOW_DELTA_MIN) {
    cost = INFINITY;
    SLOW_SAY("delta = %s m/s is narrower than the integrator resolves at these tolerances: it "
             "may stall at the first stick-slip (below %g m/s; 0 is slow but finishes)",
             ss_format_double(p->delta, b, sizeof b), SLOW_DELTA_MIN);
  }
  if (reg && p->eps < SLOW_EPS_MIN) {
    cost = INFINITY;
    SLOW_SAY("eps = %s m/s: the regularised law's tanh(s/eps) is narrower than the integrator "
             "resolves at these tolerances and it may stall near zero slip (below %g m/s)",
             ss_format_double(p->eps, b, sizeof b), SLOW_EPS_MIN);
  }
  if (p->hmax > 0 && 1 / p->hmax * SLOW_STEP_S > 1) {
    double c = 1 / p->hmax * SLOW_STEP_S;
    cost = fmax(cost, c);
    SLOW_SAY("hmax = %s s: at least 1/hmax = %.3g steps per simulated second, about %.3g %s "
             "of computing",
             ss_format_double(p->hmax, b, sizeof b), 1 / p->hmax, c < 3600 ? c : c / 3600,
             c < 3600 ? "s" : "h");
  }
#undef SLOW_SAY
  return cost;
}

int ss_state_size(const ss_params *p) {
  return (int)p->control == SS_CONTROL_NONE ? SS_NY_PLAIN : SS_NY;
}
