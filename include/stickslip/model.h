/* stickslip model layer: the one parameter table, the friction laws and the
 * equations of motion of the traction wheelset drive (doc/model.md sections 1, 3).
 *
 * Units are SI throughout: N, m, s, rad, Nm, kg m^2.  Nothing here prints. */
#ifndef STICKSLIP_MODEL_H
#define STICKSLIP_MODEL_H

#include "stickslip/base.h"
#include "stickslip/friction.h"

/* ---- Parameters -------------------------------------------------------- */

/* Friction treatments. */
enum {
  SS_FRICTION_EXACT = 0,      /* set-valued law at zero slip: stick/slip modes */
  SS_FRICTION_REGULARISED = 1 /* tanh(s/eps) times the odd law, no modes */
};

/* Adhesion controllers (the `control` choice; model_eom.c). */
enum {
  SS_CONTROL_NONE = 0, /* the motor line of eq 16 drives the rotor directly */
  SS_CONTROL_SLIP = 1  /* slip-velocity PI controller reducing the torque, actuator lag */
};

/* Friction laws (friction.h), in the order of the `law` choice. */
enum { SS_LAW_PAPER = 0, SS_LAW_POLACH = 1, SS_LAW_TABLE = 2 };
/* The transients' integrator (parameter method). */
enum { SS_METHOD_RADAU = 0, SS_METHOD_BDF = 1 };

/* A measured characteristic: slip velocity / adhesion pairs and the second
 * derivatives of the natural cubic spline through them (ss_law_table_parse).
 * Kept by value in the parameters, so that a run, a sweep or a saved session
 * carries the curve it used. */
#define SS_TABLE_MAX 256
#define SS_TABLE_MIN 6 /* fewest points a table may have */
typedef struct ss_law_table {
  double n;                /* points in use, 0: none loaded */
  double s[SS_TABLE_MAX];  /* m/s, increasing, s[0] >= 0 */
  double tau[SS_TABLE_MAX];
  double m[SS_TABLE_MAX];  /* d2tau/ds2 at the points (0 at both ends) */
  char file[256];          /* the file it was read from (save, captions) */
  /* 1: not a table but Coulomb's law (a drive description's law = coulomb,
   * ss_law_table_coulomb): tau[0] = mu_s at zero slip (the stuck bound),
   * tau[1] = mu_k at every slip > 0; n = 2, no spline */
  double jump;
} ss_law_table;

/* Every parameter of the model and of the solver, as plain doubles so that one
 * table (below) can describe, validate, show and save all of them.  Enum-valued
 * entries hold the index of their choice; integer entries hold an integer.
 * The initial rates w1_0, w2_0, wr_0 may be NaN, meaning "rolling": v/r for
 * the wheels and u*v/r for the rotor, whatever v, r, u are (ss_initial_state). */
typedef struct ss_params {
  /* vehicle and drive (paper eq 18) */
  double Q, r, v, u, k1, kr, I, Ip, Ir;
  /* viscous dampers parallel to the axle and the motor shaft (not in the
   * paper: 0 there): torques c1 (w1 - w2) and cr (wr - u w2) */
  double c1, cr;
  /* motor line (paper eq 16) */
  double M0, Km;
  /* friction law (paper eqs 10, 11) and its treatment at zero slip */
  double tau0, a, b, c, alpha, beta;
  double law;      /* SS_LAW_*: which friction law */
  double friction; /* SS_FRICTION_* */
  double delta;    /* width of the C1 blend of (s-b)^alpha above b; 0 = none */
  double eps;      /* regularisation width of tanh(s/eps) */
  /* Polach's creep-force model (model_law_polach.c) */
  double pol_mu0, pol_A, pol_B, pol_kA, pol_kS, pol_C, pol_a, pol_b;
  /* adhesion controller (model_eom.c): scheme, set point, gains, actuator lag */
  double control; /* SS_CONTROL_* */
  double ctl_sref, ctl_kp, ctl_ki, ctl_T;
  /* initial state (paper eq 19) */
  double phi1_0, phi2_0, phir_0, w1_0, w2_0, wr_0;
  /* solver */
  double method; /* SS_METHOD_*: the transients' integrator */
  double rtol, atol, hmax, dt, maxsteps, maxpoints, chat_n, chat_window;
  /* the measured characteristic of the table law (not in the table below) */
  ss_law_table table;
} ss_params;

/* Flags of a table entry. */
enum {
  SS_PF_INT = 1u << 0,      /* integer valued */
  SS_PF_ENUM = 1u << 1,     /* one of `choices`, stored as its index */
  SS_PF_ROLLING = 1u << 2,  /* NaN allowed: the rolling value (see above) */
  SS_PF_MIN_OPEN = 1u << 3, /* min itself is excluded */
  SS_PF_MAX_OPEN = 1u << 4  /* max itself is excluded */
};

/* One entry of the parameter table. */
typedef struct ss_param_info {
  const char *name;   /* what the user types: "M0", "Ip", "rtol" */
  const char *symbol; /* pango markup for labels: "M<sub>0</sub>" */
  const char *unit;   /* SI unit, "" for none: "Nm", "Nms/rad" */
  const char *group;  /* "vehicle", "motor", "friction", "initial", "solver" */
  double def;         /* the paper's value (NaN for rolling) */
  double min, max;    /* valid range (see the OPEN flags) */
  unsigned flags;
  const char *const *choices; /* NULL-terminated, for SS_PF_ENUM */
  size_t offset;              /* offsetof(ss_params, field) */
  const char *desc;           /* one line */
} ss_param_info;

/* The table, in display order.  Returned pointers are static. */
size_t ss_param_count(void);
const ss_param_info *ss_param_at(size_t i);
/* Exact, case-sensitive name look-up; NULL if unknown. */
const ss_param_info *ss_param_find(const char *name);

void ss_params_default(ss_params *p);
double ss_param_get(const ss_params *p, const ss_param_info *pi);
/* Checks x against the entry's range and kind; on success stores it.  On
 * failure p is unchanged and err names the value and the accepted range. */
int ss_param_set(ss_params *p, const ss_param_info *pi, double x, ss_error *err);
/* Parses user text for the entry (a number, a choice name, or "rolling"
 * where allowed) without storing it. */
int ss_param_parse(const ss_param_info *pi, const char *text, double *x,
                   ss_error *err);
/* Formats the entry's value ("15300", "exact", "rolling") into buf. */
char *ss_param_format(const ss_param_info *pi, double x, char *buf, size_t size);
/* Validates every entry and the cross-parameter conditions. */
int ss_params_check(const ss_params *p, ss_error *err);
/* Settings known to make a transient very slow (model_params.c): the
 * estimated seconds of computing per simulated second (INFINITY: the
 * integrator may stall and never finish), with the reason in why; 0 (why
 * empty) when nothing is known to be slow.  Estimates measured on the
 * paper's case at the default tolerances, on one core of about 2025. */
double ss_params_slow(const ss_params *p, char *why, size_t size);

/* ---- State ---------------------------------------------------------------- */

/* State vector, in coordinates relative to steady rolling at speed v (the
 * tolerances then act on the deviations that matter: a slip of the order of
 * b = 1e-5 m/s is resolved whatever the rolling speed):
 *   th_i = phi_i - (v/r) t,  th_r = phi_r - u (v/r) t      (rad)
 *   z_i  = phi_i' - v/r,     z_r  = phi_r' - u v/r         (rad/s)
 * so that the slip of wheel i is s_i = r z_i and a stuck wheel has z_i = 0
 * exactly.  Twists are the same in both coordinates.  Three energy integrals
 * are carried along so that the energy balance can be checked to the solver's
 * accuracy. */
enum {
  SS_TH1 = 0, SS_TH2, SS_THR, /* rad, relative angles */
  SS_Z1, SS_Z2, SS_ZR,        /* rad/s, relative rates */
  SS_WM,                      /* motor work, integral of Mm phir' dt, J */
  SS_WF,                      /* work of the friction torques, integral of sum Mt_i phi_i' dt,
                               * and of the dampers' power P_d (below), J */
  SS_DS,                      /* slip dissipation, integral of sum Mt_i s_i / r dt, and of P_d, J */
  SS_NY_PLAIN,                /* the states above: all there are without a controller */
  SS_MA = SS_NY_PLAIN,        /* controller: the motor torque behind the actuator lag, Nm */
  SS_XI,                      /* controller: integral of the slip error, m */
  SS_NY
};

/* The dampers (c1, cr > 0) dissipate P_d = c1 (z1 - z2)^2 + cr (zr - u z2)^2.
 * The state has no slot of its own for that energy (the integrators' layout
 * is fixed): it is carried in both WF and DS, so that the balance
 * WM - WF = E - E(0) closes and WF - DS stays the traction work; with
 * c1 = cr = 0 the two are what their names say.  ss_damper_power gives P_d. */
double ss_damper_power(const ss_params *p, const double y[SS_NY]);

/* The states a run integrates: SS_NY_PLAIN without a controller (the layout
 * and the solver's steps are then those of the plain drive), SS_NY with one;
 * the controller's entries of a state are 0 when it has none. */
int ss_state_size(const ss_params *p);
/* SS_OK without a controller; otherwise SS_EINVAL with "WHAT cover(s) the
 * drive without a controller ...: set control none" (for the analyses whose
 * linearisations and variational equations hold the plain states only). */
int ss_params_need_plain(const ss_params *p, const char *what, ss_error *err);

/* Absolute angle and rate of body i (0, 1 wheels, 2 rotor) at time t. */
double ss_abs_angle(const ss_params *p, int body, double t, const double y[SS_NY]);
double ss_abs_rate(const ss_params *p, int body, const double y[SS_NY]);

/* Modes of a wheel (Modelica's rotational friction: backward, stuck, forward). */
enum { SS_BACKWARD = -1, SS_STUCK = 0, SS_FORWARD = 1 };

/* The initial state of paper eq 19 in relative coordinates (energies zero);
 * "rolling" initial rates give z = 0. */
void ss_initial_state(const ss_params *p, double y[SS_NY]);

/* ---- Friction law --------------------------------------------------------- */

/* The law itself, its static bound and flat zone: friction.h (the seam every
 * law implements; the paper's eq 10 is src/model/model_law_paper.c: tau0 on
 * [0, b), the law above b with the C1 blend over [b, b+delta] when
 * delta > 0). */
/* Reads a measured characteristic from CSV text (model_law_table.c): a header with
 * two columns and their units in brackets (slip velocity in m/s, mm/s or
 * km/h; adhesion coefficient -, 1 or %), then `s, tau` rows; `#` comments and
 * blank lines are skipped.  Checked: at least SS_TABLE_MIN and at most
 * SS_TABLE_MAX points, finite, sorted by slip, tau in [0, 10], zero adhesion
 * at zero slip, a single maximum inside the range, and a cubic spline without
 * other extrema.  On success *t holds the points and the spline; on failure
 * it is unchanged and err names the line or the value.  name labels the
 * messages and is kept as t->file. */
int ss_law_table_parse(ss_law_table *t, const char *text, const char *name, ss_error *err);
/* Coulomb's law as the table law's data (t->jump = 1): the static
 * coefficient mu_s at zero slip, the kinetic mu_k at any slip, 0 <= mu_k <=
 * mu_s, 0 < mu_s <= 10.  SS_EINVAL naming the values otherwise (t unchanged). */
int ss_law_table_coulomb(ss_law_table *t, double mu_s, double mu_k, ss_error *err);
/* The slip (m/s) at which a Coulomb contact's stick check is armed after a
 * break-away (its law's `flat`; the value of tau does not change there). */
#define SS_COULOMB_ARM 1e-6
/* The table law's tau(s) and derivatives for any s (see model_law_table.c). */
double ss_law_table_eval(const ss_law_table *t, double s, double *d1, double *d2);

/* The odd extension: sign(s) tau_pos(|s|); 0 at s == 0 (where the law is
 * set-valued). */
double ss_tau_odd(const ss_params *p, double s, double *d1, double *d2);
/* The regularised law tanh(s/eps) tau_pos(|s|). */
double ss_tau_reg(const ss_params *p, double s, double *d1, double *d2);

/* Friction torque on a wheel with relative rate z (slip s = r z) sliding in
 * `mode` (forward or backward) or, in the regularised treatment or with a law
 * smooth at zero slip, any mode: r Q tau(r z).  dM (may be NULL) receives dMt/dz. */
double ss_friction_sliding(const ss_params *p, int mode, double z, double *dM);

/* ---- Equations of motion (doc/model.md section 3) -------------------------- */

/* Motor torque M0 + Km (phir' - u v / r) = M0 + Km z_r (eq 16): the motor
 * line, which the controller takes as the driver's demand. */
double ss_motor_torque(const ss_params *p, double zr);
/* The motor torque acting in state y: the motor line without a controller,
 * the actuator's output y[SS_MA] with one. */
double ss_motor_torque_state(const ss_params *p, const double y[SS_NY]);
/* The controller (control = slip): the slip it measures, r z_r / u (the
 * rotor's encoder reduced to the wheels), and its torque command: the demand
 * less the reduction max(0, kp (s_m - sref) + ki xi).  *active (may be NULL)
 * is 1 while the reduction acts or the slip is above the set point (the
 * integral runs only then: conditional anti-windup). */
double ss_control_slip(const ss_params *p, const double y[SS_NY]);
double ss_control_command(const ss_params *p, const double y[SS_NY], int *active);
/* The friction torque that keeps wheel i (0 or 1) stuck: the torque balance
 * with zero acceleration.  Depends on the angles only without dampers; with
 * c1, cr > 0 also on the rates (the dampers' torques). */
double ss_needed_torque(const ss_params *p, int wheel, const double y[SS_NY]);
/* Its gradient with respect to the mechanical state (it is linear in it):
 * sets the entries of the angles and, with dampers, of the rates that the
 * torque depends on (wheel 1: SS_TH1, SS_TH2, SS_Z1, SS_Z2; wheel 2 all
 * six), leaves the other entries of g alone. */
void ss_needed_torque_grad(const ss_params *p, int wheel, double *g);
/* The friction torque acting on wheel i in the given mode. */
double ss_friction_torque(const ss_params *p, int wheel, int mode,
                          const double y[SS_NY]);
/* Right-hand side for wheel modes mode[0], mode[1] (ignored when regularised). */
void ss_rhs(const ss_params *p, const int mode[2], const double y[SS_NY],
            double ydot[SS_NY]);
/* Analytic Jacobian d ydot / d y, row-major J[i*SS_NY + j]. */
void ss_jac(const ss_params *p, const int mode[2], const double y[SS_NY],
            double J[SS_NY * SS_NY]);
/* Kinetic and elastic energy of the state, J. */
double ss_kinetic_energy(const ss_params *p, const double y[SS_NY]);
double ss_elastic_energy(const ss_params *p, const double y[SS_NY]);


/* ---- Derivatives in the parameters (the forward sensitivities of sim.h) ----
 * For the parameters the equations hold explicitly: M0 Km k1 kr c1 cr I Ip
 * Ir Q and the law's own (ss_law.params of the law in use, when it has
 * tau_par); the drive without a controller.  The derivatives others need
 * (v, r, u move the coordinates themselves) are not given. */
/* Whether pi is one of them. */
int ss_rhs_par_known(const ss_params *p, const ss_param_info *pi);
/* d ydot / d pi of the mechanical states th1 th2 thr z1 z2 zr into df[0..5]
 * (a stuck wheel's rate row stays 0); SS_EINVAL (df zero) for a parameter
 * without an analytic derivative. */
int ss_rhs_par(const ss_params *p, const int mode[2], const double y[SS_NY],
               const ss_param_info *pi, double df[6]);
/* d / d pi of the torque that keeps wheel i stuck (ss_needed_torque), of
 * the static bound r Q tau(0+) and of the law's flat zone width. */
double ss_needed_torque_par(const ss_params *p, int wheel, const double y[SS_NY],
                            const ss_param_info *pi);
double ss_static_bound_par(const ss_params *p, const ss_param_info *pi);
double ss_law_flat_par(const ss_params *p, const ss_param_info *pi);
/* The same by the law's parameter index (which >= 0, ss_law.params order;
 * -1: the load Q): the sliding friction torque r Q tau(r z) in mode, the
 * bound, the flat zone width. */
int ss_law_par_index(const ss_params *p, const char *name);
double ss_friction_sliding_par(const ss_params *p, int mode, double z, int which);
double ss_bound_par(const ss_params *p, int which);
double ss_flat_par(const ss_params *p, int which);

#endif
