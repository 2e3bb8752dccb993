/* Radau IIA with three stages (order 5) for the drive's states (sim_radau.c):
 * the transients' integrator (parameter method = radau, issue 15).
 *
 * The angles' rows of the field are th' = z exactly, and the energies feed
 * back into nothing, so Newton's unknowns are the stage increments of the
 * rates (and of the controller's states): the angles' stages follow from
 * the rates' by the method's own quadrature, the energies' by quadrature of
 * the field at the last stages Newton evaluated (before its last, converged
 * correction).  Where a wheel creeps, Newton takes each stage's Jacobian at
 * its first iteration and keeps them (with the Jacobian of the step's start
 * only, it failed in a quarter of the attempts at M0 17000: the law's slope
 * changes by decades within a step); elsewhere one Jacobian for all stages,
 * kept across steps while Newton contracts fast, and the system split by
 * A's eigenvectors.  The error estimate, the step control and Newton's
 * early end are Hairer and Wanner's RADAU5's (the embedded order-3 estimate
 * filtered by (I - h gamma0 J)^-1, Gustafsson's predictive controller).
 *
 * Roots are found on the step's collocation polynomial and then the step is
 * taken again, exactly to the root (secant iterations on the re-stepped
 * root function), so that an event's state has the method's order, not the
 * dense output's.  After RADAU_ROOT the caller sets the roots again
 * (radau_set_roots: their values there start the next step's). */
#ifndef SS_RADAU_H
#define SS_RADAU_H

#include "stickslip/model.h"

#define RADAU_MAX_ROOTS 8

/* What the method integrates.  f returns nonzero to refuse a state (the
 * drive runs away); arrays are SS_NY long, J row-major with row stride SS_NY. */
typedef struct radau_sys {
  void *ud;
  int (*f)(void *ud, const double *y, double *ydot);
  void (*jac)(void *ud, const double *y, double *J);
  void (*g)(void *ud, const double *y, double *g); /* the nroot root functions */
  void (*scale)(void *ud, const double *y, double *sc); /* error scales (sim.h) */
  int (*creeps)(void *ud, const double *y); /* a wheel in the law's steep range near b */
} radau_sys;

typedef struct radau_stats {
  long steps, rhs, jac, setups, iters, newton_fails, err_fails, gevals, root_steps;
} radau_stats;

enum { RADAU_STEP = 0, RADAU_ROOT = 1, RADAU_TSTOP = 2, RADAU_EFAIL = -1, RADAU_EREFUSED = -2 };

typedef struct radau {
  radau_sys sys;
  int ny, nu, u[SS_NY]; /* states; Newton's unknowns (indices into y) */
  double rtol, atol[SS_NY], hmax;
  double t, y[SS_NY], h; /* the current point and the next step to try */
  double tstop;          /* NaN: none */
  /* the last step, for the dense output and the next predictor */
  double t0, hl, y0[SS_NY], Z[3][SS_NY];
  int have_step, fresh; /* fresh: no step since the (re)start */
  double hacc, erracc;
  double faccon; /* Newton's last contraction factor theta / (1 - theta) */
  double theta;  /* and its last contraction */
  double newt_fac; /* the step's factor after Newton failed */
  double hcap;     /* the step Newton last managed, relaxed after each step */
  double J0[SS_NY * SS_NY]; /* the smooth field's Jacobian (jac_ok: still in use) */
  /* A = V diag(lam0, lam1, conj lam1) V^-1: with one Jacobian for all
   * stages Newton's system splits into a real and a complex one */
  double _Complex lam[2], V[3][3], Vi[3][3];
  int jac_ok;
  int nroot, dir[RADAU_MAX_ROOTS], found[RADAU_MAX_ROOTS];
  double g0[RADAU_MAX_ROOTS];
  double resid[RADAU_MAX_ROOTS], root_t; /* the last roots' |g| there (-1: not found) */
  radau_stats st;
} radau;

/* At t0, y0; rtol and the absolute tolerances atol[ny]; hmax 0: none. */
void radau_init(radau *r, const radau_sys *sys, int ny, double rtol, const double *atol,
                double hmax, double t0, const double *y0);
/* Starts again at (t, y) after an event (the step size is kept). */
void radau_restart(radau *r, double t, const double *y);
/* The root functions now in force (their values at the current point are
 * taken as the start of the next step's). */
void radau_set_roots(radau *r, int nroot, const int *dir);
/* One step towards tstop: RADAU_STEP, RADAU_ROOT (r->found[k] = 1 for the
 * roots at r->t) or RADAU_TSTOP; RADAU_EFAIL when the step size falls below
 * the time's resolution, RADAU_EREFUSED when f refused a stage. */
int radau_step(radau *r);
/* Dense output (k = 0 the state, 1 its derivative) at t in the last step. */
void radau_dky(const radau *r, double t, int k, double *y);
/* One Newton correction dz (3 nu: stage by stage, the unknowns r->u) of the
 * stage equations of a step of size h from y, at the increments Z (the
 * unknowns' entries read; the angles' written), with each stage's Jacobian
 * J[a] (split = 0: the 3 nu system) or J[0] for all (split = 1: the real and
 * complex systems of A's eigenvectors): what Newton does, for the tests. */
int radau_newton_correction(radau *r, const double *y, double h, double Z[3][SS_NY],
                            double J[3][SS_NY * SS_NY], int split, double *dz);

#endif
