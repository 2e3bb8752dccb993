/* stickslip model layer: the equations of motion of any drive description
 * (stickslip/drive.h, doc/model.md section 7), written in the coordinates
 * the paper's drive uses (model.h): per coordinate q_j of the network (the
 * rigid gears eliminated) its angle and rate relative to steady rolling,
 * th_j = q_j - rho_j t and z_j = q_j' - rho_j, and the energy integrals.
 *
 *   M z' = -K th - C z + sum of the motors' torques - sum of the contacts'
 *          friction torques (each through its inertia's gear factor g)
 *
 * rho_j, the rate at which coordinate j turns when the drive rolls, follows
 * from the part's first contact (r g rho = v) through the links' ratios; a
 * part held by a spring to the frame does not roll (rho = 0).  The slip of
 * contact c on coordinate j is s_c = r_c g_c z_j + s0_c (s0_c = 0 where the
 * contact rolls with its part).  A stuck contact holds its coordinate at zero
 * slip (z_j' = 0) with the friction torque that the balance needs.
 *
 * For share/drives/paper.drive this is the paper's system: the same state
 * layout as model.h (th1 th2 thr z1 z2 zr WM WF DS) and the same numbers as
 * ss_rhs and ss_jac (tests/model/test_system.c).  At most one contact per
 * coordinate.
 *
 * The vehicle's motion (vehicle motion = moving): its speed v is a state,
 *   m v' = sum_c Mt_c / r_c - (A + B v + C v^2) - m g grade / 1000,
 * and the coordinates move with it: th_j = q_j - rhat_j x, z_j = q_j' -
 * rhat_j v (x the distance run, rhat_j = rho_j / v0 the coordinate's rolling
 * rate per unit speed), so that th' = z stays, a rolling contact's slip is
 * r g z_j as before and a stuck one still holds z_j' = 0; every rate then
 * has -rhat_j v' in its equation, and a stuck wheel's inertia moves with the
 * vehicle (its torque and the acceleration are solved together, one scalar
 * equation: ss_system_torques).  The work against the resistance and the
 * gradient is the energy WR.
 *
 * The slip controllers (control slip on a converter, or the table's
 * control = slip for every converter and every motor of its own): per
 * controller the actuator's torque MA (each of its motors gives MA) and the
 * integral XI, as the paper's (model_eom.c) with the measured slip the
 * largest of its motors' rotor slips z_j / rhat_j (the slip a speed sensor
 * on the rotor indicates, m/s; the paper's r z_r / u) and the demand the
 * mean of its motors' lines:
 *   Ta MA' = Md - max(0, kp e + ki XI) - MA,  XI' = e (when active),
 *   e = max_m z_m / rhat_m - sref.
 * The gains per controller: its converter's own (ss_drive_converter: kp ki
 * T sref on its line or set), else the table's ctl_kp, ctl_ki, ctl_T,
 * ctl_sref.  Nothing here prints. */
#ifndef STICKSLIP_SYSTEM_H
#define STICKSLIP_SYSTEM_H

#include "stickslip/drive.h"
#include "stickslip/model.h"

#define SS_SYS_MAX SS_DRIVE_INERTIAS_MAX
/* controllers: one per converter or motor of its own */
#define SS_SYS_CTL_MAX SS_DRIVE_MOTORS_MAX
/* states: 2 n, the energies WM WF DS WD WR, the speed v, MA XI per controller */
#define SS_SYS_NY_MAX (2 * SS_SYS_MAX + 6 + 2 * SS_SYS_CTL_MAX)
#define SS_SYS_NC_MAX SS_DRIVE_CONTACTS_MAX

typedef struct ss_sys_contact {
  int dof;      /* its coordinate */
  double g;     /* its inertia's gear factor: the wheel turns g q' */
  double s0;    /* m/s, its slip at steady rolling */
  ss_params p;  /* its law, load, radius and the speed, as the law functions read them */
  int modes;    /* ss_friction_modes(&p): it has stick/slip modes */
  int vdep;     /* its law reads the speed (Polach's creepage s / v) */
} ss_sys_contact;

typedef struct ss_sys_motor {
  int dof;
  double g;
  double M0, Km;
  int converter; /* -1: its own */
} ss_sys_motor;

typedef struct ss_system {
  int n;    /* coordinates */
  int ny;   /* states: 2 n angles and rates, WM, WF, DS, and WD when any damper */
  int i_wm, i_wf, i_ds, i_wd; /* the energies' indices (i_wd -1 without dampers) */
  double M[SS_SYS_MAX], rho[SS_SYS_MAX];
  double K[SS_SYS_MAX * SS_SYS_MAX], C[SS_SYS_MAX * SS_SYS_MAX];
  int nc, nm;
  ss_sys_contact contact[SS_DRIVE_CONTACTS_MAX];
  ss_sys_motor motor[SS_DRIVE_MOTORS_MAX];
  int contact_of[SS_SYS_MAX]; /* the contact on each coordinate, -1 none */
  int friction;               /* SS_FRICTION_* of every contact */
  int nparts;                 /* connected parts of the network */
  int part[SS_SYS_MAX];       /* the part of each coordinate */
  int framed[SS_SYS_MAX];     /* part p is held by a spring to the frame (rho = 0) */
  int n_in_converter[SS_DRIVE_CONVERTERS_MAX];
  /* The elastic links (shafts and gear stages not rigid): twist
   * e = ga q_a - gb q_b (b -1: the frame, gb 0), torque k e + c e'. */
  int nl;
  struct ss_sys_link { int a, b; double ga, gb, k, c; } link[SS_DRIVE_LINKS_MAX];
  /* 1 / M, and K and C by their nonzero entries: row j's from nzr[j] to
   * nzr[j + 1], columns nzc, values nzk and nzd (the evaluation's loops) */
  double Minv[SS_SYS_MAX];
  int nzr[SS_SYS_MAX + 1], nzc[SS_SYS_MAX * SS_SYS_MAX];
  double nzk[SS_SYS_MAX * SS_SYS_MAX], nzd[SS_SYS_MAX * SS_SYS_MAX];
  /* The vehicle's motion (moving: the header's comment): the speed's
   * index i_v and the work WR against resistance and gradient i_wr (both -1
   * at constant speed); v0 the constant speed or the start speed; rhat_j =
   * rho_j / v0 (rad/m). */
  int moving, i_v, i_wr;
  double v0, mass, resA, resB, resC, fgrade; /* kg, N, Ns/m, Ns^2/m^2, N */
  double rhat[SS_SYS_MAX];
  /* The slip controllers: each over its motors, its states i_ma, i_xi;
   * ctl_of[m] motor m's controller (-1 none); the gains (table's ctl_*). */
  int nctl;
  struct ss_sys_ctl {
    int conv; /* its converter, -1: a motor of its own */
    int nm, motor[SS_DRIVE_MOTORS_MAX];
    int i_ma, i_xi;
    double kp, ki, Ta, sref; /* its gains: its converter's own, else the table's (below) */
  } ctl[SS_SYS_CTL_MAX];
  int ctl_of[SS_DRIVE_MOTORS_MAX];
  double kp, ki, Ta, sref;
  /* The paper's drive of a parameter table (ss_system_from_params): the
   * evaluation is model_eom.c's (ss_rhs, ss_jac, ss_needed_torque: the same
   * numbers, bit for bit, as every run before descriptions), the layout
   * model.h's, the controller (control slip) its states MA XI, and every
   * contact's parameters the table itself (its law, table included). */
  int paper;
  /* The length of the state arrays the evaluation reads and writes and the
   * row stride of its Jacobians: ny, or SS_NY for the paper's drive (whose
   * functions write the controller's entries too). */
  int dim;
} ss_system;

/* Builds the equations of d with the friction treatment `friction`
 * (SS_FRICTION_EXACT or _REGULARISED) and, for the regularised law, eps.
 * SS_EINVAL naming what is not supported yet (two contacts on one
 * coordinate, a table law on a contact, a contact that does not roll with
 * its part under a moving vehicle, a controller whose motor does not roll)
 * or inconsistent (the ratios around a loop of links that disagree on the
 * rolling rates). */
int ss_system_build(const ss_drive *d, int friction, double eps, ss_system *sys, ss_error *err);
/* As ss_system_build, the controllers' gains from ctl (ctl_kp, ctl_ki,
 * ctl_T, ctl_sref) and, when ctl->control is slip, a controller on every
 * converter and every motor of its own (the session's `set control slip`);
 * ctl NULL: the table's defaults, controllers where the description says. */
int ss_system_build_ctl(const ss_drive *d, int friction, double eps, const ss_params *ctl,
                        ss_system *sys, ss_error *err);
/* SS_OK when the vehicle's speed is constant and no controller acts, else
 * SS_EINVAL saying that `what` (an analysis: "equilibria", "cycles") needs
 * that, and how to get the drive that has it (set vehicle.moving 0, set
 * control none). */
int ss_system_need_constant(const ss_system *s, const char *what, ss_error *err);
/* The start state of the extra states: v = v0, each controller's MA at its
 * demand at y's rates, XI = 0 (the mechanical state and energies are left). */
void ss_system_start_extras(const ss_system *s, double *y);
/* What state i is (the solver's tolerances and the Radau method's shape). */
enum { SS_SK_ANGLE, SS_SK_RATE, SS_SK_ENERGY, SS_SK_SPEED, SS_SK_TORQUE, SS_SK_INTEGRAL };
int ss_system_state_kind(const ss_system *s, int i);

/* The paper's drive of the parameter table p (ss_drive_from_params and
 * ss_system_build), evaluated by model_eom.c (paper = 1 above); its friction
 * treatment p's.  SS_EINVAL as ss_params_check. */
int ss_system_from_params(const ss_params *p, ss_system *sys, ss_error *err);

/* Right-hand side and analytic Jacobian (row-major, row stride dim) with contact c
 * in mode[c] (SS_BACKWARD, SS_STUCK, SS_FORWARD). */
void ss_system_rhs(const ss_system *s, const int *mode, const double *y, double *ydot);
void ss_system_jac(const ss_system *s, const int *mode, const double *y, double *J);
/* The friction torque contact c carries in mode m: r Q tau(s) sliding, the
 * torque that keeps its wheel at zero slip when stuck; *grad (may be NULL,
 * ny entries) its gradient in the state. */
double ss_system_friction(const ss_system *s, int c, int m, const double *y, double *grad);
/* The slip of contact c (m/s). */
double ss_system_slip(const ss_system *s, int c, const double *y);
/* The friction torque that holds contact c at zero slip (its coordinate's
 * balance with zero acceleration), whatever its mode; grad (may be NULL)
 * receives its gradient in the mechanical state (the first 2 n entries;
 * the others are left alone). */
double ss_system_needed(const ss_system *s, int c, const double *y, double *grad);
/* The same with the other contacts in mode (mode[c] is taken as stuck):
 * with the vehicle moving, what holds a wheel depends on the acceleration,
 * which the other contacts' forces make.  At constant speed it is
 * ss_system_needed.  grad only at constant speed (else NULL). */
double ss_system_needed_in(const ss_system *s, int c, const int *mode, const double *y,
                           double *grad);
/* Every contact's friction torque in mode (Nm, Mt may be NULL) and the
 * vehicle's acceleration (m/s^2; 0 at constant speed); returns the traction
 * force sum_c Mt_c / r_c (N). */
double ss_system_torques(const ss_system *s, const int *mode, const double *y, double *Mt,
                         double *accel);
/* The absolute rate (rad/s) of coordinate j at y: its rolling rate at the
 * vehicle's speed plus its relative rate z_j. */
double ss_system_rate(const ss_system *s, int j, const double *y);
/* The vehicle's speed at y (v0 at constant speed). */
double ss_system_speed(const ss_system *s, const double *y);
/* The static bound r Q tau(0+) of contact c, and the width b of its law's
 * flat zone [0, b). */
double ss_system_bound(const ss_system *s, int c);
double ss_system_flat(const ss_system *s, int c);
/* Whether any contact has stick/slip modes (the exact treatment of a law
 * set-valued at zero slip; contact c's own: contact[c].modes). */
int ss_system_exact(const ss_system *s);
/* The rate z at which contact c has zero slip (0 where it rolls with its part). */
double ss_system_zero_slip_rate(const ss_system *s, int c);
/* Kinetic and elastic energy (J) at y; the kinetic energy includes the
 * vehicle's m v^2 / 2 when it moves. */
double ss_system_kinetic(const ss_system *s, const double *y);
double ss_system_elastic(const ss_system *s, const double *y);
/* The torque of motor m at y (its converter's share). */
double ss_system_motor_torque(const ss_system *s, int m, const double *y);


/* ---- Derivatives in the parameters (the forward sensitivities of sim.h) ----
 * A parameter of the equations: on the paper's drive (paper = 1) an entry of
 * its parameter table (kind SS_SP_TABLE, pi; those ss_rhs_par_known takes);
 * on a description an element's value by its index in the system: an
 * elastic link's stiffness or damping (index into link[]), a motor's M0 or
 * Km (index into motor[]), a contact's load or its law's parameter `sub`
 * (ss_law.params order) (index into contact[], or -1: every contact's, as an
 * alias over all of them sets them). */
enum { SS_SP_TABLE = 0, SS_SP_LINK_K, SS_SP_LINK_C, SS_SP_MOTOR_M0, SS_SP_MOTOR_KM,
       SS_SP_LOAD, SS_SP_LAW };
typedef struct ss_sys_par {
  int kind;  /* SS_SP_* */
  int index; /* the link, motor or contact (-1: every contact) */
  int sub;   /* SS_SP_LAW: the law's parameter */
  const ss_param_info *pi; /* SS_SP_TABLE */
} ss_sys_par;

/* The parameters of the equations s (built from d) that d's parameter
 * `name` sets (ss_drive_set: an element's key, or every target of an
 * alias), at most max into q, their count into *n.  SS_EINVAL naming it
 * when one of them has no analytic derivative (an inertia, a radius, a
 * ratio, a rigid stage, the vehicle, a converter's gain), SS_ENOTFOUND when
 * d has no such name. */
int ss_system_par_of(const ss_system *s, const ss_drive *d, const char *name, ss_sys_par *q,
                     int max, int *n, ss_error *err);
/* SS_EINVAL naming the parameter when s gives no analytic derivative in it. */
int ss_system_par_check(const ss_system *s, const ss_sys_par *q, ss_error *err);
/* d ydot / d q of the mechanical states (the first 2 n entries of df) in the
 * contacts' modes; a stuck contact's rate row is 0. */
void ss_system_rhs_par(const ss_system *s, const int *mode, const double *y,
                       const ss_sys_par *q, double *df);
/* d / d q of contact c's needed torque (ss_system_needed), of its static
 * bound and of its law's flat zone width. */
double ss_system_needed_par(const ss_system *s, int c, const double *y, const ss_sys_par *q);
double ss_system_bound_par(const ss_system *s, int c, const ss_sys_par *q);
double ss_system_flat_par(const ss_system *s, int c, const ss_sys_par *q);

#endif
