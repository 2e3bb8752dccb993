/* stickslip simulation layer: transients with CVODE (BDF, Newton, analytic
 * Jacobian, linear systems reduced to the rates) or Radau IIA, exact
 * stick/slip switching per contact, output on a uniform grid from the dense
 * output, an event log, and the registry of derived series.  Nothing here
 * prints.
 *
 * One simulator for every drive: the integrator integrates an ss_system
 * (system.h), sizes as data (the coordinates n, the states ny, the contacts
 * nc).  The paper's drive is the ss_system of its parameter table
 * (ss_system_from_params, built once per integrator and run), in the layout
 * of model.h; the functions below that take an ss_params run that system and
 * keep the paper's types (ss_sim_state with two wheels, SS_NX = 6, runs of
 * SS_NY states per point); the ss_sys_* ones take any system. */
#ifndef STICKSLIP_SIM_H
#define STICKSLIP_SIM_H

#include <signal.h>

#include "stickslip/model.h"
#include "stickslip/system.h"

/* Kinds of logged events. */
enum {
  SS_EV_STICK = 1,     /* sliding -> stuck: slip reached zero, torque inside the bound */
  SS_EV_BREAK = 2,     /* stuck -> sliding: needed torque left the bound */
  SS_EV_THROUGH = 3,   /* sliding -> sliding of the other sign through zero slip */
  SS_EV_ARM = 4,       /* slip left the flat zone [0, b): restart, stick root armed */
  SS_EV_OVERSHOOT = 5  /* stick root fired while the torque was above the bound */
};

/* One entry of the event log.  from/to are SS_BACKWARD, SS_STUCK, SS_FORWARD. */
typedef struct ss_event {
  double t;
  int wheel; /* 0 or 1 */
  int kind;  /* SS_EV_* */
  int from, to;
} ss_event;

/* Integrator statistics of one run, summed over all restarts. */
typedef struct ss_stats {
  long steps, rhs_evals, jac_evals, lin_setups;
  long newton_iters, newton_fails, err_fails, root_evals;
  long events;   /* entries of the event log */
  long switches; /* events that changed a wheel's mode */
  long restarts; /* CVodeReInit calls */
  long lin_reduced; /* BDF: the set-ups that factored the reduced system (the rates and the
                     * states the field depends on: policy lin_struct), of lin_setups */
} ss_stats;

/* The simulator's whole state at one instant: the time, the continuous state
 * (relative coordinates, model.h), each wheel's mode and whether its stick
 * root is armed (a sliding wheel is armed once its slip has left the flat
 * zone [0, b) of its episode).  A run can be resumed from any such state. */
typedef struct ss_sim_state {
  double t;
  double y[SS_NY];
  int mode[2];  /* SS_BACKWARD, SS_STUCK, SS_FORWARD */
  int armed[2];
} ss_sim_state;

/* The simulator's state on any drive: as ss_sim_state, with the system's
 * ny states (the entries from ny on are 0) and its nc contacts' modes. */
typedef struct ss_sys_state {
  double t;
  double y[SS_SYS_NY_MAX];
  int mode[SS_SYS_NC_MAX];
  int armed[SS_SYS_NC_MAX];
} ss_sys_state;

/* The reversals of one series of a run (ss_run.turns): times and values of
 * the points where it turns, in time order, the series monotone between two
 * of them; taken from the integrator's dense output (stationary points
 * bisected on it, the values either side of every event), so independent of
 * the output step. */
typedef struct ss_turns {
  size_t n, cap;
  double *t, *v;
  /* The series' integral from the run's start, for the series whose means a
   * run's measures take (tau1 tau2 s1 s2; ci NULL for the others): ci[k] at
   * time ci_t0 + k ci_dt (the output grid's times, k < ci_n), ci_end at
   * ci_tend (the last step's end); by Gauss-Legendre quadrature on the
   * integrator's dense output, each step and each grid time apart, so
   * independent of the output step. */
  double *ci;
  size_t ci_n, ci_cap;
  double ci_t0, ci_dt, ci_tend, ci_end;
} ss_turns;

/* The result of a transient.  Owned by the caller; free with ss_run_free.
 * Output point k is at time t[k] = t0 + k*dt (the last one is the end time);
 * its state is y[k*S ...] and its contacts' modes mode[C k ...], S and C
 * ss_run_stride and ss_run_contacts: for the paper's drive (sys NULL) SS_NY
 * and its two wheels, for a description its system's dim and nc. */
typedef struct ss_run {
  ss_params p;       /* the parameters the run used */
  double y0[SS_NY];  /* initial state, relative coordinates (model.h) */
  size_t n;          /* number of output points */
  double *t;
  double *y;
  signed char *mode;
  size_t nev;
  ss_event *ev;
  ss_stats st;
  double t_req;      /* end time asked for */
  double t_reached;  /* end time reached (less than t_req when partial) */
  int partial;       /* 1 when stopped early by the caller's stop flag */
  int mode_final[2];
  double y_final[SS_NY];
  ss_sim_state start; /* the state the run started from (modes, arming) */
  ss_sim_state end;   /* the state it ended in: ss_simulate_from resumes from it */
  ss_turns *turns;    /* per registry series (ss_series_at order), or NULL: not
                       * recorded (yet), or a run built by hand.  Read it through
                       * ss_run_turns, which records it on demand.  Recorded for
                       * the rates and the twists and shaft torques (w1 w2 wr s1
                       * s2 twist Mshaft rtwist Mcoupling); the others are
                       * empty, their extremes read off the output points */
  /* How ss_run_turns integrates the run again: its duration, where it halted
   * (INFINITY when it ran to its end; the t_halt of ss_simulate_until; the
   * t_reached of a run the stop flag ended), replay 1 for a run of the
   * paper's drive that ss_simulate* made, turns_tried 1 once ss_run_turns
   * has recorded (or failed to) */
  double span, halt;
  int replay, turns_tried;
  ss_system *sys;     /* a description's run: its system (owned); NULL: the paper's
                       * drive of p, in model.h's layout (y0, start, end, y_final,
                       * mode_final and turns are then set; on a description they
                       * are not, and sys_* hold the same) */
  double sys_y0[SS_SYS_NY_MAX];
  ss_sys_state sys_start, sys_end;
} ss_run;

size_t ss_run_stride(const ss_run *run);
size_t ss_run_contacts(const ss_run *run);

/* Integrates from the parameters' initial state (t = 0) to tend.
 * stop (may be NULL) is polled between steps; when it becomes non-zero the
 * run stops, *out holds the partial result (partial = 1) and SS_EINTR is
 * returned.  On SS_OK *out holds the full result.  When the integration
 * itself fails (SS_ESOLVER, SS_ECHATTER, SS_ELIMIT after the start) *out holds
 * what was computed up to the failure, marked partial, and err says when and
 * why (CVODE's flag name, the chattering wheel...); the caller frees it.  On
 * invalid input or lack of memory *out is NULL. */
int ss_simulate(const ss_params *p, double tend, const volatile sig_atomic_t *stop,
                ss_run **out, ss_error *err);
/* ss_simulate to tend, stopped as Ctrl-C stops it, after the first step that
 * reaches t_halt (0 < t_halt < tend): the run an interrupted ss_simulate
 * computed, step for step and bit for bit, when t_halt is the t_reached it
 * stopped at (what save replays).  The run is partial (t_reached >= t_halt);
 * returns SS_OK when it got there, else as ss_simulate (SS_EINTR when stop
 * was set before). */
int ss_simulate_until(const ss_params *p, double tend, double t_halt,
                      const volatile sig_atomic_t *stop, ss_run **out, ss_error *err);
void ss_run_free(ss_run *run);

/* The run's turning points and integrals (ss_run.turns): recorded on the
 * integrator's dense output, during the run (ss_simulate_recorded) or, for
 * a run of the other ss_simulate* functions, here on the first call, by
 * integrating the run again from its start with the same parameters, step
 * for step the same (the steps, events and end are checked; the record is
 * the one the run would have made).  Recording costs a fifth to two fifths
 * of a run's time, so a run that nobody asks about does not pay it.  NULL
 * for a run built by hand or of a description, or when the record cannot be
 * made (out of memory): the readers then use the output points.  A run
 * shared between threads is to be asked here first, by one of them. */
const ss_turns *ss_run_turns(const ss_run *run);

/* A series of a description's run that is affine in its state,
 * v = c0 + sum_j c[j] y[idx[j]] (the rate of an inertia, the twist of a
 * shaft, a shaft's or gear's torque with its damper): its turning points
 * follow from the rate sum_j c[j] y'[idx[j]] on the integrator's dense
 * output, no difference quotient needed. */
enum { SS_LIN_TERMS = 6 };
typedef struct ss_lin_series {
  double c0;
  int n;
  int idx[SS_LIN_TERMS];
  double c[SS_LIN_TERMS];
} ss_lin_series;

/* The reversals of ls over [ta, tb] of a description's run (run->sys set),
 * as ss_run_reversals gives them for the paper's drive: the window's end
 * values at its first and last output point, between them the turning
 * points on the dense output and the values on both sides of every event,
 * independent of the output step.  The run is integrated again from its
 * start for it, step for step the same (checked: steps, events, end); *t
 * and *v are the caller's to free.  SS_EINVAL for a run of the paper's
 * drive or an index outside the state, SS_ESOLVER when the run cannot be
 * repeated, SS_ENOMEM. */
int ss_run_linear_reversals(const ss_run *run, const ss_lin_series *ls, double ta, double tb,
                            double **t, double **v, size_t *n, ss_error *err);

/* Index of the output point nearest to time t (clamped to the run). */
size_t ss_run_index(const ss_run *run, double t);

/* ---- Resumable integration: segments, sections, variational equations ----- */


/* The state ss_simulate starts from: the parameters' initial state at t = 0
 * with the modes it implies (a wheel at zero slip is stuck when the torque it
 * needs is strictly inside the static bound r Q tau(0+), else it slides in
 * that torque's direction, not yet armed: with tau(0+) = 0 a wheel is never
 * stuck). */
void ss_sim_state_initial(const ss_params *p, ss_sim_state *st);
/* The same mode rules for a given time and state (y is copied; a slip within
 * roundoff of zero is set to exactly zero). */
void ss_sim_state_from_y(const ss_params *p, double t, const double y[SS_NY], ss_sim_state *st);
/* The same for any system (y: sys->dim entries). */
void ss_sys_state_from_y(const ss_system *sys, double t, const double *y, ss_sys_state *st);
/* The system's rolling state at t = 0 (the paper's: its eq 19). */
void ss_sys_initial_state(const ss_system *sys, ss_sys_state *st);

/* Poincare sections at which an integration can stop. */
enum {
  SS_SEC_NONE = 0,
  SS_SEC_STICK = 1, /* stick entry of `wheel` (the state is exactly known there: z = 0) */
  SS_SEC_LEVEL = 2, /* upward crossing of the wheel's relative rate z through `level` */
  SS_SEC_RATE = 3   /* upward crossing of coordinate `wheel`'s rate z through `level`
                       (any coordinate of a system: an inertia without a contact too) */
};

typedef struct ss_section {
  int kind;     /* SS_SEC_* */
  int wheel;    /* the contact (0 or 1 on the paper's drive); SS_SEC_RATE: the coordinate */
  double level; /* rad/s, relative rate z = phi' - v/r (SS_SEC_LEVEL, SS_SEC_RATE) */
} ss_section;

/* The mechanical part of the state (th1 th2 thr z1 z2 zr) that the
 * variational equations carry; the energy integrals do not feed back. */
#define SS_NX 6

/* An integrator that is advanced segment by segment (opaque).  It owns the
 * CVODE memory, the event log since its creation and, when created with
 * variational = 1, the fundamental matrix of the mechanical state. */
typedef struct ss_integrator ss_integrator;

/* Called after every accepted step, on [t0, t1] (the modes are those of the
 * step); ss_integrator_dky evaluates the dense output inside it.  A non-zero
 * return stops the integration with that status. */
typedef int (*ss_step_fn)(void *ud, const ss_integrator *it, double t0, double t1);
/* Called at every event: the state just before and just after it (after
 * the reset), the modes before and after. */
typedef int (*ss_event_fn)(void *ud, const ss_event *ev, const double y_before[SS_NY],
                           const double y_after[SS_NY], const int mode_before[2],
                           const int mode_after[2]);

/* Creates an integrator at `start` (validated: rates of stuck wheels must
 * be zero).  variational = 1 also integrates the fundamental matrix
 * Phi' = J Phi of the mechanical state (identity at the start) and applies
 * the saltation matrix S = G + (f+ - G f-) grad(h)^T / (grad(h)^T f-) at
 * every event (doc/model.md section 6). */
int ss_integrator_new(const ss_params *p, const ss_sim_state *start, int variational,
                      ss_integrator **out, ss_error *err);
/* The integrator a transient (ss_simulate_from) runs on: the method of
 * p->method, under the transients' policy (for step profiles).  A wheel given
 * stuck whose needed torque is not strictly inside its static bound starts
 * sliding in that torque's direction, not armed.  variational 1: with the
 * variational equations (the fundamental matrix, and the parameter
 * sensitivities once set): the sensitivities of exactly the run a transient
 * computes, step for step (a fit's residuals and Jacobian of one run). */
int ss_integrator_new_transient(const ss_params *p, const ss_sim_state *start, int variational,
                                ss_integrator **out, ss_error *err);
/* The same on any system (copied): sections and modes by contact index. */
int ss_sys_integrator_new(const ss_system *sys, const ss_params *p, const ss_sys_state *start,
                          int variational, ss_integrator **out, ss_error *err);
int ss_sys_integrator_new_transient(const ss_system *sys, const ss_params *p,
                                    const ss_sys_state *start, ss_integrator **out,
                                    ss_error *err);
/* The same with the variational equations (ss_integrator_new_transient_var's
 * on any system): the sensitivities of exactly the transient's run. */
int ss_sys_integrator_new_transient_var(const ss_system *sys, const ss_params *p,
                                        const ss_sys_state *start, ss_integrator **out,
                                        ss_error *err);
void ss_integrator_free(ss_integrator *it);
void ss_integrator_set_observer(ss_integrator *it, ss_step_fn step, ss_event_fn event, void *ud);

/* Why ss_integrator_advance returned SS_OK. */
enum { SS_ADV_END = 0, SS_ADV_SECTION = 1 };

/* Integrates to t_end, or until the section sec (may be NULL) is reached
 * (*why = SS_ADV_SECTION; the integrator then sits on the section, after the
 * event's reset).  A section is not taken at the start point itself.  stop
 * (may be NULL) is polled between steps (SS_EINTR).  The step limit is the
 * parameters' maxsteps, counted over the integrator's life; the chattering
 * guard is the run's.  On failure the integrator holds the last good state. */
int ss_integrator_advance(ss_integrator *it, double t_end, const ss_section *sec,
                          const volatile sig_atomic_t *stop, int *why, ss_error *err);

/* The state in the paper's layout (its drive only) and on any system; the
 * system integrated; the contacts' current modes (from a step observer:
 * those of the step). */
const ss_sim_state *ss_integrator_state(const ss_integrator *it);
const ss_sys_state *ss_integrator_sys_state(const ss_integrator *it);
const ss_system *ss_integrator_system(const ss_integrator *it);
const int *ss_integrator_modes(const ss_integrator *it);
/* Dense output (k = 0 the state, 1 its derivative) at t inside the last step;
 * only valid from a step observer or right after advance returned.  y has
 * the system's dim entries (SS_NY for the paper's drive). */
int ss_integrator_dky(const ss_integrator *it, double t, int k, double *y);
/* The event log since creation. */
const ss_event *ss_integrator_events(const ss_integrator *it, size_t *n);
const ss_stats *ss_integrator_stats(const ss_integrator *it);

/* Live counters for step profiles (a step observer may call it): the
 * statistics up to the last step (ss_integrator_stats is refreshed only when
 * advance returns) and the state of the BDF method at that step. */
typedef struct ss_step_info {
  ss_stats st;              /* summed over all restarts, up to the last step */
  long steps_since_restart; /* steps since the last CVodeReInit (or the start) */
  int order;                /* BDF order of the last step (0 before the first) */
  double h;                 /* size of the last step, s (0 before the first) */
} ss_step_info;
void ss_integrator_step_info(const ss_integrator *it, ss_step_info *out);

/* Fundamental matrix (nx x nx, row-major; nx = 2 n, SS_NX for the paper's
 * drive) of the fixed-time flow since
 * creation, saltation matrices included.  When the last
 * advance stopped on a section, *poincare (may be NULL) receives the
 * derivative of the section-to-section map instead: the last segment is
 * projected along the field onto the section, G (I - f- grad(h)^T /
 * (grad(h)^T f-)) Phi, so that it has no trivial multiplier 1.  Returns
 * SS_EINVAL when the integrator is not variational. */
int ss_integrator_fundamental(const ss_integrator *it, double *Phi, double *poincare);

/* ---- Forward parameter sensitivities ----------------------------------------
 *
 * On a variational integrator, np columns s_k = d x / d p_k of the
 * mechanical state (nx = 2 n entries each) beside the fundamental matrix:
 *   Phi' = J Phi,   S' = J S + d f / d p   (f the mode's field),
 * integrated with the state on the same Radau IIA stages as Phi (so on
 * CVODE's dense output, with Phi's step splitting), and through every event
 * h(x, p) = 0 (stick, break-away, arming, reversal) by
 *   s+ = S s- + (f+ - G f-) (d h / d p) / (grad(h)^T f-)
 * with S the event's saltation matrix (above), G its reset's Jacobian; the
 * reset itself does not depend on the parameters (doc/numerics.md, "Forward
 * parameter sensitivities", derives it and says which terms vanish).  The
 * parameters: ss_sys_par (system.h), on the paper's drive its table's M0 Km
 * k1 kr c1 cr I Ip Ir Q and the law's own (tau0 a b c alpha beta delta, or
 * Polach's); on a description its links' k and c, its motors' M0 and Km,
 * its contacts' loads and law parameters.  Checked against central
 * differences of whole runs in tests/sim/test_param_sens.c. */
#define SS_SENS_MAX 16

/* Starts the np columns for the parameters par at the integrator's current
 * time with the values S0 (nx x np, row-major; NULL: zero, a start state
 * that does not depend on p); np = 0 removes them.  SS_EINVAL (nothing
 * changed) when the integrator is not variational or a parameter has no
 * analytic derivative (ss_system_par_check names it). */
int ss_integrator_set_param_sens(ss_integrator *it, int np, const ss_sys_par *par,
                                 const double *S0, ss_error *err);
/* The columns now (nx x np, row-major: S[i np + k] = d x_i / d p_k), just
 * after the last event's jump; when the last advance stopped on a section,
 * *poincare (may be NULL) receives the derivative of the section state in
 * the parameters instead, P s - G f- (d h / d p) / (grad(h)^T f-) (the
 * section's time moves with p): with ss_integrator_fundamental's poincare
 * the derivatives of the Poincare map in the state and in p.  SS_EINVAL
 * without sensitivities. */
int ss_integrator_param_sens(const ss_integrator *it, double *S, double *poincare);
/* The columns at t inside the last step (from a step observer, as
 * ss_integrator_dky; an event at the step's end is not yet applied there):
 * integrated from the step's start to t on the same dense output, so of the
 * same order as at the steps' ends. */
int ss_integrator_param_sens_at(const ss_integrator *it, double t, double *S);

/* Transients take the integrator of parameter method: radau (src/sim/sim_radau.c,
 * Radau IIA of order 5, the default since issue 15: 0.41x BDF's steps of the
 * paper case at rtol 1e-8, and more accurate) or bdf (CVODE's BDF under the
 * policy below).  Integrators made by ss_integrator_new (periodic orbits,
 * continuation, with or without the variational equations) take BDF.
 *
 * BDF's step-saving measures (issue 15), for benchmarks that set
 * them one by one against the policy before them.  Every integrator takes
 * the process-wide policy when it is created; ss_sim_set_policy changes it
 * for the integrators created afterwards and must not be called while
 * another thread integrates (benchmarks do, nothing else should).  Until it
 * is called, transients (ss_simulate, ss_simulate_from) use
 * ss_sim_policy_default and integrators made by ss_integrator_new (periodic
 * orbits, continuation) ss_sim_policy_shooting: the same with the restart
 * where a slip leaves the flat zone, which starts the steps of a creep at
 * the event and so keeps the section map smooth enough for Newton (without
 * it a period-2 search at M0 15200 stalled at a residual of 1e-4, the
 * tolerance being 1e-5).  Transients with the regularised law keep
 * ss_sim_policy_legacy: at a tiny eps (1e-12) the old dense LU's roundoff
 * made Newton fail at once, which the command tests expect, where the
 * reduced solve creeps on to maxsteps. */
typedef struct ss_sim_policy {
  int arm_restart;  /* 1: CVodeReInit when a slip leaves the flat zone; 0: only the roots change */
  double init_step; /* > 0: after a restart the first step tried is this times the last one */
  int max_order;    /* largest BDF order, 1 to 5 */
  int lsetup_every; /* most steps between linear-solver set-ups (0: CVODE's default) */
  int jac_every;    /* most steps between Jacobian evaluations (0: CVODE's default) */
  int stab_lim;     /* 1: CVODE's BDF stability limit detection */
  int tol_twist;    /* 1: error weights of angles and rates on the twists and twist rates */
  int lin_struct;   /* 1: Newton's linear systems reduced to the three rates (0: dense LU of 9) */
  double nonlin_conv;   /* Newton's convergence coefficient (0: CVODE's 0.1) */
  double eta_fixed_max; /* a step size change below this factor is not made (0: CVODE's 1.5) */
  int creep_every;  /* > 0: Jacobian and set-up at most this many steps apart while a sliding
                     * wheel's slip is below 10 b (the flat zone and the creep decade) */
} ss_sim_policy;

/* The transients' policy, the shooting one (above), and the one before
 * issue 15 (for side-by-side benchmarks). */
void ss_sim_policy_default(ss_sim_policy *pol);
void ss_sim_policy_shooting(ss_sim_policy *pol);
void ss_sim_policy_legacy(ss_sim_policy *pol);
/* SS_EINVAL (and nothing changed) for a policy out of range; NULL restores
 * the choice above (transients default, ss_integrator_new shooting). */
int ss_sim_set_policy(const ss_sim_policy *pol, ss_error *err);
void ss_sim_get_policy(ss_sim_policy *pol);
/* The scale of each state's error (policy tol_twist; the first ny states of
 * y): an angle's the twists it enters, a rate's the smaller of itself and the
 * largest twist rate, the others' their own magnitude.  The error weight of
 * state i is 1 / (rtol scale[i] + its absolute tolerance). */
void ss_sim_error_scale(const ss_params *p, const double *y, int ny, double *scale);

/* A transient from any simulator state: as ss_simulate, but from `start`
 * (its time is the run's t[0]) to start->t + duration, output every dt from
 * the start. */
int ss_simulate_from(const ss_params *p, const ss_sim_state *start, double duration,
                     const volatile sig_atomic_t *stop, ss_run **out, ss_error *err);

/* Progress of a long computation, the callback sweeps and basins take too:
 * done of total, from the calling thread. */
typedef void (*ss_progress_fn)(void *user, size_t done, size_t total);
/* A run's progress counts simulated time in parts of its span. */
#define SS_RUN_PARTS 1000000u
/* ss_simulate_from with progress (may be NULL): called with the simulated
 * time done in SS_RUN_PARTS-ths of duration (total SS_RUN_PARTS), after the
 * steps that advance it by a thousandth of the span and at least every 256
 * steps (so that a run that crawls is seen crawling), and once at the end. */
int ss_simulate_progress(const ss_params *p, const ss_sim_state *start, double duration,
                         const volatile sig_atomic_t *stop, ss_progress_fn progress,
                         void *user, ss_run **out, ss_error *err);
/* As ss_simulate_progress (start NULL: the parameters' initial state, as
 * ss_simulate), and the run records its turning points and integrals
 * (ss_run.turns) while it integrates: for callers that read its extremes,
 * reversals or means (ss_run_extremes, ss_run_reversals, ss_run_mean,
 * ss_cycle_analyse) in any case, which a run of the other functions records
 * only when first asked, by integrating it again. */
int ss_simulate_recorded(const ss_params *p, const ss_sim_state *start, double duration,
                         const volatile sig_atomic_t *stop, ss_progress_fn progress,
                         void *user, ss_run **out, ss_error *err);
/* A transient of any system from start (NULL: its initial state, the
 * rolling drive with its contacts' modes by the rules of
 * ss_sim_state_initial) over duration, with p's solver settings (method,
 * tolerances, dt, limits); progress as ss_simulate_progress (may be NULL).
 * The run keeps a copy of sys.  Results as ss_simulate. */
int ss_sys_simulate(const ss_system *sys, const ss_params *p, const ss_sys_state *start,
                    double duration, const volatile sig_atomic_t *stop, ss_progress_fn progress,
                    void *user, ss_run **out, ss_error *err);

/* ---- Derived series registry ---------------------------------------------- */

/* Value of a series from the state y (relative coordinates, model.h) at time
 * t, the wheel modes, and the initial state y0. */
typedef double (*ss_series_fn)(const ss_params *p, double t, const double *y,
                               const signed char *mode, const double *y0);

/* One derived series: what `plot`, `export`, completion and labels use. */
typedef struct ss_series_info {
  const char *name;  /* "w1", "Mshaft" */
  const char *unit;  /* "rad/s" */
  const char *label; /* pango markup, without the unit: "\u03c6\u0307<sub>1</sub>" */
  const char *desc;  /* one line */
  ss_series_fn eval; /* NULL for "t" */
  const char *note;  /* what help and show add to desc, or NULL */
} ss_series_info;

size_t ss_series_count(void);
const ss_series_info *ss_series_at(size_t i);
const ss_series_info *ss_series_find(const char *name);
/* Value of the series at output point k. */
double ss_series_value(const ss_run *run, const ss_series_info *si, size_t k);
/* Fills out[0..n-1] with the series over the whole run. */
void ss_series_fill(const ss_run *run, const ss_series_info *si, double *out);

/* The reversals of a registry series over the output points inside [ta, tb]:
 * the first of them, the run's turning points between (ss_run.turns, exact
 * on the dense output), the last one; without a record (a hand-built run,
 * or t and the modes) the output points themselves, reduced to reversals.
 * *t and *v are malloc'ed (NULL and *n = 0 when the window holds no output
 * point); the caller frees them.  Extremes and rainflow counts of a run
 * come from here, so that they do not depend on dt. */
int ss_run_reversals(const ss_run *run, const ss_series_info *si, double ta, double tb, double **t,
                     double **v, size_t *n, ss_error *err);
/* The smallest and largest value of the series on that window (the same
 * points); 0 and NaN when the window holds no output point. */
int ss_run_extremes(const ss_run *run, const ss_series_info *si, double ta, double tb, double *lo,
                    double *hi);
/* The series' mean over time between the output points nearest ta and tb
 * (ss_run_index): its integral there (ss_turns.ci, exact on the dense
 * output) over the time between; without a record the trapezoidal rule on
 * the output points.  The value there when the two points are the same. */
double ss_run_mean(const ss_run *run, const ss_series_info *si, double ta, double tb);

#endif
