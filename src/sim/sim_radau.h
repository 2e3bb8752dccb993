/* Radau IIA with three stages (order 5) for a second-order system with
 * quadratures (sim_radau.c): the transients' integrator (parameter method =
 * radau, issue 15).  It knows nothing of what it integrates but its shape
 * (radau_shape), which the caller gives as data:
 *
 *   - Newton's unknowns, the rates (and any other state some field depends
 *     on): the stage equations are solved for their stage increments;
 *   - the positions, whose field is exactly one of the rates (th' = z): their
 *     stages follow from the rates' by the method's own quadrature;
 *   - the quadratures (energies), on which no field depends: their
 *     increments are the method's quadrature of the field at the last stages
 *     Newton evaluated (before its last, converged correction).
 *
 * Where the field is rough (sys.creeps: its Jacobian changes by decades
 * within a step), Newton takes each stage's Jacobian at its first iteration
 * and keeps them (with the Jacobian of the step's start only, it failed in a
 * quarter of the attempts at M0 17000 on the paper's drive: the friction
 * law's slope changes by decades within a step); elsewhere one Jacobian for
 * all stages, kept across steps while Newton contracts fast, and the system
 * split by A's eigenvectors.  The error estimate, the step control and
 * Newton's early end are Hairer and Wanner's RADAU5's (the embedded order-3
 * estimate filtered by (I - h gamma0 J)^-1, Gustafsson's predictive
 * controller).
 *
 * Roots are found on the step's collocation polynomial and then the step is
 * taken again, exactly to the root (secant iterations on the re-stepped
 * root function), so that an event's state has the method's order, not the
 * dense output's.  After RADAU_ROOT the caller sets the roots again
 * (radau_set_roots: their values there start the next step's).
 *
 * The work arrays are sized by the shape at radau_init (radau_free frees
 * them): any number of states. */
#ifndef SS_RADAU_H
#define SS_RADAU_H

/* The system's shape.  Every state y[0 .. ny - 1] is exactly one of an
 * unknown, a position or a quadrature (np + nu + nq = ny). */
typedef struct radau_shape {
  int ny;  /* the states integrated */
  int dim; /* the length (>= ny) of every state array the callbacks see (the
            * entries from ny on are 0 and stay so) and the row stride of
            * their Jacobians (dim x dim, row-major) */
  int nu;  /* Newton's unknowns y[u[k]], k < nu */
  const int *u;
  int np;  /* positions y[p[k]] with y[p[k]]' = y[u[k]] (k < np <= nu: the
            * first np unknowns are their rates) */
  const int *p;
  int nq;  /* quadratures y[q[k]]: their columns of the Jacobian are 0 */
  const int *q;
  int maxroot; /* the most root functions radau_set_roots is given */
} radau_shape;

/* What the method integrates.  f returns nonzero to refuse a state (the
 * system runs away); arrays as the shape says (dim long, J dim x dim). */
typedef struct radau_sys {
  void *ud;
  int (*f)(void *ud, const double *y, double *ydot);
  void (*jac)(void *ud, const double *y, double *J);
  void (*g)(void *ud, const double *y, double *g); /* the nroot root functions */
  void (*scale)(void *ud, const double *y, double *sc); /* error scales: rtol sc + atol */
  int (*creeps)(void *ud, const double *y); /* the field is rough here (see above) */
} radau_sys;

typedef struct radau_stats {
  long steps, rhs, jac, setups, iters, newton_fails, err_fails, gevals, root_steps;
} radau_stats;

enum {
  RADAU_STEP = 0, RADAU_ROOT = 1, RADAU_TSTOP = 2,
  RADAU_EFAIL = -1, RADAU_EREFUSED = -2, RADAU_ESHAPE = -3, RADAU_ENOMEM = -4
};

struct radau_work; /* sim_radau.c's scratch arrays */

typedef struct radau {
  radau_sys sys;
  int ny, dim, nu, np, nq, maxroot;
  int *u, *p, *q; /* the shape's maps (copies) */
  int *live;      /* the np + nu states not quadratures, in increasing order */
  double rtol, *atol, hmax;
  double t, *y, h; /* the current point and the next step to try */
  double tstop;    /* NaN: none */
  /* the last step, for the dense output and the next predictor */
  double t0, hl, *y0, *Z; /* Z: the stages' increments, 3 x dim */
  int have_step, fresh;   /* fresh: no step since the (re)start */
  double hacc, erracc;
  double faccon; /* Newton's last contraction factor theta / (1 - theta) */
  double theta;  /* and its last contraction */
  double newt_fac; /* the step's factor after Newton failed */
  double hcap;     /* the step Newton last managed, relaxed after each step */
  double *J0;      /* the smooth field's Jacobian (jac_ok: still in use) */
  /* A = V diag(lam0, lam1, conj lam1) V^-1: with one Jacobian for all
   * stages Newton's system splits into a real and a complex one */
  double _Complex lam[2], V[3][3], Vi[3][3];
  int jac_ok;
  int nroot, *dir, *found;
  double *g0;
  double *resid, root_t; /* the last roots' |g| there (-1: not found) */
  radau_stats st;
  struct radau_work *wk;
  void *mem; /* everything above that radau_init allocated */
} radau;

/* At t0, y0 (ny entries); rtol and the absolute tolerances atol[ny]; hmax 0:
 * none.  0, RADAU_ESHAPE (the shape is not a partition of the states as
 * above) or RADAU_ENOMEM (then nothing is left to free). */
int radau_init(radau *r, const radau_sys *sys, const radau_shape *shape, double rtol,
               const double *atol, double hmax, double t0, const double *y0);
void radau_free(radau *r);
/* Starts again at (t, y) after an event (the step size is kept). */
void radau_restart(radau *r, double t, const double *y);
/* The root functions now in force (their values at the current point are
 * taken as the start of the next step's).  0, or RADAU_ESHAPE for nroot
 * beyond the shape's maxroot. */
int radau_set_roots(radau *r, int nroot, const int *dir);
/* One step towards tstop: RADAU_STEP, RADAU_ROOT (r->found[k] = 1 for the
 * roots at r->t) or RADAU_TSTOP; RADAU_EFAIL when the step size falls below
 * the time's resolution, RADAU_EREFUSED when f refused a stage. */
int radau_step(radau *r);
/* Dense output (k = 0 the state, 1 its derivative) at t in the last step
 * (ny entries of y). */
void radau_dky(const radau *r, double t, int k, double *y);
/* One Newton correction dz (3 nu: stage by stage, the unknowns r->u) of the
 * stage equations of a step of size h from y, at the increments Z (3 x dim:
 * the unknowns' entries read; the positions' written), with each stage's
 * Jacobian J + a dim^2 (split = 0: the 3 nu system) or J for all (split = 1:
 * the real and complex systems of A's eigenvectors): what Newton does, for
 * the tests.  0, 1 (a singular matrix) or RADAU_EREFUSED. */
int radau_newton_correction(radau *r, const double *y, double h, double *Z, const double *J,
                            int split, double *dz);

#endif
