/* Transients with exact stick/slip switching per wheel, as an integrator
 * that is advanced segment by segment: CVODE's BDF, or the Radau method of
 * sim_radau.c (parameter method; transients only).
 *
 * Each wheel is in one of three modes (Modelica's rotational friction):
 * backward, stuck, forward.  Every mode has a smooth right-hand side (model
 * layer) and its own root functions with directions:
 *
 *   stuck:              Mn - B  (rising)  -> break away forward
 *                       Mn + B  (falling) -> break away backward
 *   sliding, waiting:   q - b   (rising)  -> slip left the flat zone: restart, arm
 *                       q + e   (falling) -> slip came back to zero: stick check
 *   sliding, armed:     q       (falling) -> slip reached zero: stick check
 *
 * where Mn is the torque that keeps the wheel stuck, B = r Q tau(0+) the static
 * bound, q = sign(mode) * s the slip in the mode's direction and e a small
 * fraction of b.  Arming at q = b happens once per slip episode; a wheel that
 * has just broken away (q = 0) cannot be caught again at once, because its
 * stick root is not armed until it has left the flat zone.  At every event
 * CVODE is re-initialised (CVodeReInit) in the new mode, except at arming
 * under the default policy (the field does not change there, only the stick
 * root comes in; the policy before issue 15 restarted there too, at the point
 * where the unblended law's slope is infinite).  The Radau method starts
 * again at every event, at arming too, and where an armed wheel's slip comes
 * back into the flat zone (root R_FLAT, no event): a one-step method of order
 * 5 loses its order on a step across the law's kinks.  A Poincare section (stick entry of a wheel,
 * or an upward crossing of a wheel's rate through a level) can end a
 * segment.
 *
 * With variational = 1 the state carries the fundamental matrix Phi of the
 * mechanical state (Phi' = J Phi, J the mode's analytic Jacobian), and every
 * event applies its saltation matrix (doc/model.md section 6).
 *
 * Output of a transient comes from CVODE's dense output (CVodeGetDky) on the
 * uniform grid, through a step observer; the step size is never capped for
 * it. */
#include <cvode/cvode.h>
#include <float.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "stickslip/sim.h"
#include "stickslip/system.h"
#include "sim_lu.h"
#include "sim_radau.h"
#include "sim_nvfast.h"
#include "sim_sundials_compat.h"
#include "sim_turns.h"

/* The re-stick root of a waiting wheel sits this fraction of b below zero
 * slip, so that it is never zero at the restart that begins the wait. */
#define RESTICK_FRACTION 1e-3
/* Steps between Jacobian evaluations and linear-solver set-ups. */
#define LSETUP_EVERY 5
/* Horizon passed to CVode as tout (s): it bounds the first step after a
 * restart and nothing else (the stop time ends the run). */
#define STEP_HORIZON 1.0
/* Angles (rad) and rates (rad/s) beyond this: the drive runs away. */
#define RUNAWAY 1e100
/* A slip this small (relative to v) counts as exactly zero at the start. */
#define ZERO_SLIP_ULPS 64
/* A transversal speed grad(h)^T f- this small (relative to |grad h| |f-|)
 * is a grazing event: its saltation matrix is not defined. */
#define GRAZING_REL 1e-12
/* A sliding wheel creeps while its slip is below this many b (BDF's
 * creep_every; the Radau method counts only the slips from b up, since in
 * the flat zone below b the law is constant: its one-Jacobian path). */
#define CREEP_DECADES 10

/* R_STAND: a moving vehicle's speed falling to 0, where the run stops (its
 * equations hold for v > 0 only: system.h) */
enum { R_BREAK_FWD, R_BREAK_BWD, R_ARM, R_RESTICK, R_STICK, R_FLAT, R_SECTION, R_STAND };
/* two per contact, the section and the standstill */
#define MAX_ROOTS (2 * SS_SYS_NC_MAX + 2)
#define NCMAX SS_SYS_NC_MAX
#define NXMAX (2 * SS_SYS_MAX)

void ss_sim_policy_legacy(ss_sim_policy *pol) {
  *pol = (ss_sim_policy){.arm_restart = 1, .init_step = 0, .max_order = 5,
                         .lsetup_every = LSETUP_EVERY, .jac_every = LSETUP_EVERY, .stab_lim = 0,
                         .tol_twist = 0};
}

/* What each measure gave: doc/benchmarks.md section 6. */
void ss_sim_policy_default(ss_sim_policy *pol) {
  ss_sim_policy_legacy(pol);
  pol->arm_restart = 0;
  pol->tol_twist = 1;
  pol->lin_struct = 1;
  pol->creep_every = 1;
}

void ss_sim_policy_shooting(ss_sim_policy *pol) {
  ss_sim_policy_default(pol);
  pol->arm_restart = 1;
}

static ss_sim_policy policy;
static int policy_set;

int ss_sim_set_policy(const ss_sim_policy *pol, ss_error *err) {
  if (!pol) {
    policy_set = 0;
    return SS_OK;
  }
  if (!(pol->max_order >= 1 && pol->max_order <= 5) || pol->lsetup_every < 0 ||
      pol->jac_every < 0 || !(pol->init_step >= 0 && pol->init_step <= 10) ||
      !(pol->nonlin_conv >= 0 && pol->nonlin_conv < 1) ||
      !(pol->eta_fixed_max == 0 || (pol->eta_fixed_max >= 1 && pol->eta_fixed_max <= 10)) ||
      pol->creep_every < 0)
    return ss_error_set(err, SS_EINVAL,
                        "integrator policy: max_order %d (1 to 5), lsetup_every %d and "
                        "jac_every %d (0 or more), init_step %g (0 to 10), nonlin_conv %g "
                        "(0 to 1), eta_fixed_max %g (0, or 1 to 10), creep_every %d (0 or more)",
                        pol->max_order, pol->lsetup_every, pol->jac_every, pol->init_step,
                        pol->nonlin_conv, pol->eta_fixed_max, pol->creep_every);
  policy = *pol;
  policy_set = 1;
  return SS_OK;
}

void ss_sim_get_policy(ss_sim_policy *pol) {
  if (policy_set)
    *pol = policy;
  else
    ss_sim_policy_default(pol);
}

/* The policy of an integrator that ss_integrator_new creates: until a
 * policy is set, the shooting one (see sim.h). */
static void integrator_policy(ss_sim_policy *pol) {
  if (policy_set)
    *pol = policy;
  else
    ss_sim_policy_shooting(pol);
}

/* The Newton matrix M = I - gamma J of the drive has a structure that a dense
 * LU of all ny unknowns does not see: the angles' rows are th' = z, and
 * the energies feed back into nothing.  Eliminating both leaves the nz
 * rates and the extra states some field depends on (a moving vehicle's
 * speed, the controllers' MA XI: ne of them), the unknowns U:
 *   (I - gamma J_UU - gamma^2 J_Uth E) x_U = b_U + gamma J_Uth b_th
 * (E: a rate's column from its angle's); then x_th = b_th + gamma x_z and
 * the energies by substitution.  Without extras that is the rates' system
 * (I - gamma D - gamma^2 A) x_z = b_z + gamma A b_th (A = dz'/dth, D =
 * dz'/dz), the same operations as before the extras joined it.  A Jacobian
 * without that structure is factored whole (policy lin_struct). */
typedef struct lsdata {
  double *J;  /* the last Jacobian evaluated (dim x dim, row stride dim) */
  double *lu; /* LU of the reduced (n = nz + ne) or the whole (n = ny) matrix */
  int *piv;
  int n;
  int reduced; /* lu is the reduced matrix */
  long nred;   /* factorisations of the reduced matrix since the integrator's creation */
  int ny;     /* states integrated */
  int nz;     /* the rates (coordinates) */
  int dim;    /* row stride of J */
  int ne;     /* the extra unknowns, their states ue[] (after the 2 nz mechanical ones) */
  int ue[SS_SYS_NY_MAX];
  int nq;     /* the energies (quadratures), their states qi[] */
  int qi[SS_SYS_NY_MAX];
  double gamma;
} lsdata;

typedef struct ctx {
  const ss_params *p;    /* the solver's settings (the paper's drive: its model too) */
  const ss_system *sys;  /* the equations integrated */
  ss_sim_policy pol;
  lsdata ls;
  int nc;       /* contacts */
  int n;        /* coordinates: the angles y[0 .. n), the rates y[n .. 2 n) */
  int nx;       /* the mechanical state, 2 n: what the variational equations carry */
  int dim;      /* length of the state arrays the model reads (sys->dim) */
  int exact;    /* stick/slip modes */
  int mode[NCMAX];
  int armed[NCMAX];
  double bound[NCMAX]; /* r Q tau(0+) */
  double flat[NCMAX];  /* width b of the law's flat zone [0, b) */
  int ny;       /* states integrated: ss_state_size (the controller's come last) */
  int var;      /* the fundamental matrix follows the state */
  int flat_roots; /* an armed wheel's slip entering the flat zone is a root (no event): the
                   * Radau method restarts at both ends of the flat zone, where the law's
                   * slope jumps between 0 and infinity */
  const ss_section *sec; /* the section of the current advance, or NULL */
  int nroot;
  int root_wheel[MAX_ROOTS], root_kind[MAX_ROOTS], root_dir[MAX_ROOTS];
  char cvmsg[256]; /* last message of CVODE's error handler */
  int runaway;     /* the RHS refused a state beyond RUNAWAY */
  int standstill;  /* the RHS refused a moving vehicle's speed v <= 0 */
} ctx;

static double slip(const ctx *c, const double *y, int wheel) {
  return ss_system_slip(c->sys, wheel, y);
}

/* The rate of contact w's coordinate (a stuck contact holds it at zero slip). */
static int zi(const ctx *c, int w) { return c->n + c->sys->contact[w].dof; }
/* The rate a level section crosses: its contact's coordinate, or (SS_SEC_RATE) its own. */
static int sec_zi(const ctx *c) {
  return c->sec->kind == SS_SEC_RATE ? c->n + c->sec->wheel : zi(c, c->sec->wheel);
}


/* Whether a wheel at zero slip that needs the torque Mn holds (is, or stays,
 * stuck) under the static bound B = r Q tau(0+): strictly inside it.  A law
 * with tau(0+) = 0 (tau0 = 0 with a flat zone) has then no stuck mode at all,
 * and a wheel exactly at its bound slides: stuck there, its break-away root
 * Mn -+ B would start at zero, where neither CVODE nor the Radau method sees
 * it change sign, and the wheel would stay stuck with any torque. */
static int holds(double Mn, double bound) { return fabs(Mn) < bound; }

/* The sliding mode a wheel at zero slip that does not hold starts in: the
 * direction of the torque it needs (forward for Mn = 0 at a zero bound; if
 * the slip then goes the other way, the re-stick root turns it). */
static int slide_mode(double Mn) { return Mn < 0 ? SS_BACKWARD : SS_FORWARD; }

/* The model's functions read the controller's entries (SS_MA, SS_XI) only
 * when there is one (ss_state_size = SS_NY), so the solver's state goes to
 * them as it is; the field is written to the solver's vector directly when
 * it has all SS_NY entries (ss_rhs writes them all). */
/* A drive that runs away: a state beyond RUNAWAY (or a derivative that is
 * not finite) ends the integration (CV_RHSFUNC_FAIL), instead of CVODE
 * creeping on at the edge of the range of doubles with steps below the
 * time's resolution (whether it failed there depended on its step
 * history). */
static int refuse(ctx *c, const double *y, const double *f) {
  for (int i = 0; i < c->ny; i++)
    if (!isfinite(f[i]) || (i < c->nx && !(fabs(y[i]) < RUNAWAY))) {
      /* a stage beyond a moving vehicle's standstill (Polach's creepage s / v
       * is not finite at v = 0): the root R_STAND is its place, this the
       * fallback when a method's stage got there first */
      if (c->sys->moving && !(y[c->sys->i_v] > 0)) c->standstill = 1;
      else c->runaway = 1;
      return -1;
    }
  return 0;
}

static int rhs_cb(sunrealtype t, N_Vector y, N_Vector ydot, void *ud) {
  (void)t;
  ctx *c = ud;
  const double *yy = N_VGetArrayPointer(y);
  double f[SS_SYS_NY_MAX], *out = N_VGetArrayPointer(ydot), *fd = c->ny == c->dim ? out : f;
  ss_system_rhs(c->sys, c->mode, yy, fd);
  if (fd != out) memcpy(out, fd, sizeof(double) * (size_t)c->ny);
  return refuse(c, yy, fd);
}

static int jac_cb(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *ud, N_Vector t1,
                  N_Vector t2, N_Vector t3) {
  (void)t, (void)fy, (void)t1, (void)t2, (void)t3;
  ctx *c = ud;
  double *a = c->ls.J; /* scratch here: the dense solver keeps its own matrix */
  ss_system_jac(c->sys, c->mode, N_VGetArrayPointer(y), a);
  for (int i = 0; i < c->ny; i++)
    for (int j = 0; j < c->ny; j++) SM_ELEMENT_D(J, i, j) = a[i * c->dim + j];
  return 0;
}

/* Does J have the structure the reduced solve relies on?  The angles' rows
 * exactly th' = z, and nothing depends on an energy. */
static int structured(const lsdata *L, const double *J) {
  const int ny = L->ny, nz = L->nz, dim = L->dim;
  for (int i = 0; i < nz; i++)
    for (int j = 0; j < ny; j++)
      if (J[i * dim + j] != (j == i + nz ? 1 : 0)) return 0;
  for (int i = nz; i < ny; i++)
    for (int k = 0; k < L->nq; k++)
      if (J[i * dim + L->qi[k]] != 0) return 0;
  return 1;
}

/* The reduced unknown a (0 .. nz + ne): its state. */
static int ls_unknown(const lsdata *L, int a) { return a < L->nz ? L->nz + a : L->ue[a - L->nz]; }

/* CVODE's linear-system function: J when it is not fresh enough (jok = 0),
 * then the factorisation of M = I - gamma J (the matrix A is not used). */
static int linsys_cb(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix A, sunbooleantype jok,
                     sunbooleantype *jcur, sunrealtype gamma, void *ud, N_Vector t1,
                     N_Vector t2, N_Vector t3) {
  (void)t, (void)fy, (void)A, (void)t1, (void)t2, (void)t3;
  ctx *c = ud;
  lsdata *L = &c->ls;
  *jcur = !jok;
  const int ny = c->ny, NZ = L->nz, D = L->dim;
  if (!jok) ss_system_jac(c->sys, c->mode, N_VGetArrayPointer(y), L->J);
  L->gamma = gamma;
  L->ny = ny;
  const double *J = L->J;
  if (structured(L, J)) {
    const int NU = NZ + L->ne;
    L->n = NU;
    L->reduced = 1;
    L->nred++;
    for (int a = 0; a < NU; a++) {
      const int i = ls_unknown(L, a);
      for (int b = 0; b < NU; b++) {
        const int j = ls_unknown(L, b);
        L->lu[a * NU + b] = b < NZ ? (a == b ? 1 : 0) - gamma * J[i * D + j] -
                                         gamma * gamma * J[i * D + b]
                                   : (a == b ? 1 : 0) - gamma * J[i * D + j];
      }
    }
  } else {
    L->n = ny;
    L->reduced = 0;
    for (int i = 0; i < ny; i++)
      for (int j = 0; j < ny; j++) L->lu[i * ny + j] = (i == j ? 1 : 0) - gamma * J[i * D + j];
  }
  return ss_lu_factor(L->lu, L->n, L->piv); /* singular: recoverable, CVODE cuts the step */
}

static SUNLinearSolver_Type ls_type(SUNLinearSolver S) {
  (void)S;
  return SUNLINEARSOLVER_DIRECT;
}
static SUNLinearSolver_ID ls_id(SUNLinearSolver S) {
  (void)S;
  return SUNLINEARSOLVER_CUSTOM;
}
static int ls_nothing(SUNLinearSolver S) {
  (void)S;
  return 0;
}
static int ls_setup(SUNLinearSolver S, SUNMatrix A) {
  (void)S, (void)A;
  return 0; /* linsys_cb has factored */
}
static int ls_solve(SUNLinearSolver S, SUNMatrix A, N_Vector xv, N_Vector bv, sunrealtype tol) {
  (void)A, (void)tol;
  const lsdata *L = S->content;
  const double *b = N_VGetArrayPointer(bv), *J = L->J, g = L->gamma;
  const int NZ = L->nz, D = L->dim;
  double *x = N_VGetArrayPointer(xv);
  if (!L->reduced) {
    memcpy(x, b, sizeof(double) * (size_t)L->n);
    ss_lu_solve(L->lu, L->n, L->piv, x);
    return 0;
  }
  const int NU = L->n;
  double xu[SS_SYS_NY_MAX];
  for (int a = 0; a < NU; a++) {
    const int i = ls_unknown(L, a);
    double acc = b[i];
    for (int j = 0; j < NZ; j++) acc += g * J[i * D + j] * b[j];
    xu[a] = acc;
  }
  ss_lu_solve(L->lu, NU, L->piv, xu);
  for (int i = 0; i < NZ; i++) {
    x[i] = b[i] + g * xu[i];
    x[NZ + i] = xu[i];
  }
  for (int e = 0; e < L->ne; e++) x[L->ue[e]] = xu[NZ + e];
  for (int k = 0; k < L->nq; k++) {
    const int i = L->qi[k];
    double acc = 0;
    for (int j = 0; j < 2 * NZ; j++) acc += J[i * D + j] * x[j];
    for (int e = 0; e < L->ne; e++) acc += J[i * D + L->ue[e]] * x[L->ue[e]];
    x[i] = b[i] + g * acc;
  }
  return 0;
}
static int ls_free(SUNLinearSolver S) {
  S->content = NULL;
  SUNLinSolFreeEmpty(S);
  return 0;
}

/* The linear solver of linsys_cb's factorisation. */
static SUNLinearSolver ls_new(SUNContext sun, lsdata *L) {
  SUNLinearSolver S = SUNLinSolNewEmpty(sun);
  if (!S) return NULL;
  S->ops->gettype = ls_type;
  S->ops->getid = ls_id;
  S->ops->initialize = ls_nothing;
  S->ops->setup = ls_setup;
  S->ops->solve = ls_solve;
  S->ops->free = ls_free;
  S->content = L;
  return S;
}

/* Value of root function kind for wheel w at state y. */
static double root_value(const ctx *c, int w, int kind, const double *y) {
  if (kind == R_SECTION) return y[sec_zi(c)] - c->sec->level;
  if (kind == R_STAND) return y[c->sys->i_v];
  double q = c->mode[w] * slip(c, y, w);
  switch (kind) {
  case R_BREAK_FWD: return ss_system_needed_in(c->sys, w, c->mode, y, NULL) - c->bound[w];
  case R_BREAK_BWD: return ss_system_needed_in(c->sys, w, c->mode, y, NULL) + c->bound[w];
  case R_ARM:
  case R_FLAT: return q - c->flat[w];
  case R_RESTICK: return q + RESTICK_FRACTION * c->flat[w];
  default: return q;
  }
}

static int root_cb(sunrealtype t, N_Vector yv, sunrealtype *g, void *ud) {
  (void)t;
  ctx *c = ud;
  const double *y = N_VGetArrayPointer(yv);
  for (int k = 0; k < c->nroot; k++) g[k] = root_value(c, c->root_wheel[k], c->root_kind[k], y);
  return 0;
}

static void add_root(ctx *c, int wheel, int kind, int dir) {
  c->root_wheel[c->nroot] = wheel;
  c->root_kind[c->nroot] = kind;
  c->root_dir[c->nroot] = dir;
  c->nroot++;
}

/* Builds the root set of the current modes and section. */
static void build_roots(ctx *c) {
  c->nroot = 0;
  if (c->exact)
    for (int w = 0; w < c->nc; w++) {
      if (!c->sys->contact[w].modes) continue; /* smooth at zero slip: no modes */
      if (c->mode[w] == SS_STUCK) {
        add_root(c, w, R_BREAK_FWD, 1);
        add_root(c, w, R_BREAK_BWD, -1);
      } else if (!c->armed[w]) {
        add_root(c, w, R_ARM, 1);
        add_root(c, w, R_RESTICK, -1);
      } else {
        add_root(c, w, R_STICK, -1);
        if (c->flat_roots && c->flat[w] > 0) add_root(c, w, R_FLAT, -1);
      }
    }
  if (c->sec && (c->sec->kind == SS_SEC_LEVEL || c->sec->kind == SS_SEC_RATE))
    add_root(c, c->sec->kind == SS_SEC_RATE ? 0 : c->sec->wheel, R_SECTION, 1);
  if (c->sys->moving) add_root(c, 0, R_STAND, -1);
}

/* Error weights on the relative motion (policy tol_twist): the absolute
 * angles and rates carry the neutral rigid-body mode, which grows without
 * bound when the wheels spin up (Km = 0: 400 rad/s), so rtol |y| would let
 * the twists and the twist rates, small differences of them, drift.  Each
 * angle's error is held to rtol times the twists it enters, each rate's to
 * rtol times the smaller of itself and the largest twist rate.  Energies as
 * before. */
void ss_sim_error_scale(const ss_params *p, const double *y, int ny, double *scale) {
  double d = fabs(y[SS_TH1] - y[SS_TH2]), e = fabs(y[SS_THR] - p->u * y[SS_TH2]);
  double R = fmax(fabs(y[SS_Z1] - y[SS_Z2]), fabs(y[SS_ZR] - p->u * y[SS_Z2]) / p->u);
  double sc[SS_NY_PLAIN] = {d, fmax(d, e / p->u), e, fmin(fabs(y[SS_Z1]), R),
                            fmin(fabs(y[SS_Z2]), R), fmin(fabs(y[SS_ZR]), p->u * R),
                            fabs(y[SS_WM]), fabs(y[SS_WF]), fabs(y[SS_DS])};
  for (int i = 0; i < ny; i++) scale[i] = i < SS_NY_PLAIN ? sc[i] : fabs(y[i]); /* the controller's */
}

/* The same for any drive: an angle's error is held to its links' twists
 * (each in that angle's own measure: the twist over its coefficient), a
 * rate's to the smaller of itself and the largest twist rate (a link's
 * twist rate over its larger coefficient, times the rate's own measure);
 * a coordinate without links, the energies and the rest their own
 * magnitude.  For the paper's drive these are ss_sim_error_scale's numbers;
 * its runs take that function itself. */
static void error_scale(const ctx *c, const double *y, double *scale) {
  const ss_system *S = c->sys;
  if (S->paper) {
    ss_sim_error_scale(c->p, y, c->ny, scale);
    return;
  }
  const int n = c->n;
  double R = 0, ang[SS_SYS_MAX] = {0}, unit[SS_SYS_MAX] = {0};
  for (int l = 0; l < S->nl; l++) {
    const struct ss_sys_link *L = &S->link[l];
    double gb = L->b >= 0 ? L->gb : 0, big = fmax(fabs(L->ga), fabs(gb));
    double e = fabs(L->ga * y[L->a] - (L->b >= 0 ? gb * y[L->b] : 0));
    double er = fabs(L->ga * y[n + L->a] - (L->b >= 0 ? gb * y[n + L->b] : 0));
    R = fmax(R, er / big);
    ang[L->a] = fmax(ang[L->a], e / fabs(L->ga));
    unit[L->a] = fmax(unit[L->a], big / fabs(L->ga));
    if (L->b >= 0) {
      ang[L->b] = fmax(ang[L->b], e / fabs(gb));
      unit[L->b] = fmax(unit[L->b], big / fabs(gb));
    }
  }
  for (int j = 0; j < n; j++) {
    int linked = unit[j] > 0;
    scale[j] = linked ? ang[j] : fabs(y[j]);
    scale[n + j] = linked ? fmin(fabs(y[n + j]), unit[j] * R) : fabs(y[n + j]);
  }
  for (int i = 2 * n; i < c->ny; i++) scale[i] = fabs(y[i]);
}

/* Which states take 1e3 atol: the energies (J) and the actuator's torque (Nm). */
static int big_atol(const ctx *c, int i) {
  if (c->sys->paper) return i >= SS_WM && i < SS_XI;
  int k = ss_system_state_kind(c->sys, i);
  return k == SS_SK_ENERGY || k == SS_SK_TORQUE;
}

static int ewt_cb(N_Vector yv, N_Vector wv, void *ud) {
  const ctx *c = ud;
  const ss_params *p = c->p;
  const double *y = N_VGetArrayPointer(yv);
  double *w = N_VGetArrayPointer(wv), scale[SS_SYS_NY_MAX];
  error_scale(c, y, scale);
  for (int i = 0; i < c->ny; i++)
    w[i] = 1 / (p->rtol * scale[i] + (big_atol(c, i) ? p->atol * 1e3 : p->atol));
  return 0;
}

/* The Radau method's view of the drive (parameter method = radau). */
static int radau_f(void *ud, const double *y, double *ydot) {
  ctx *c = ud;
  ss_system_rhs(c->sys, c->mode, y, ydot);
  return refuse(c, y, ydot);
}
static void radau_jac(void *ud, const double *y, double *J) {
  ctx *c = ud;
  ss_system_jac(c->sys, c->mode, y, J);
}
static void radau_g(void *ud, const double *y, double *g) {
  ctx *c = ud;
  for (int k = 0; k < c->nroot; k++) g[k] = root_value(c, c->root_wheel[k], c->root_kind[k], y);
}
static int radau_creeps(void *ud, const double *y) {
  const ctx *c = ud;
  for (int w = 0; w < c->nc; w++) {
    double s = fabs(slip(c, y, w));
    if (c->mode[w] != SS_STUCK && s < CREEP_DECADES * c->flat[w] && s >= c->flat[w]) return 1;
  }
  return 0;
}
static void radau_scale(void *ud, const double *y, double *sc) {
  ctx *c = ud;
  if (c->pol.tol_twist)
    error_scale(c, y, sc);
  else
    for (int i = 0; i < c->ny; i++) sc[i] = fabs(y[i]);
}
/* The drive's shape: Newton solves the rates (and the paper's controller's
 * states, which follow its energies); the angles follow by th' = z, the
 * energies by quadrature.  idx holds the maps (3 x SS_SYS_NY_MAX). */
static radau_shape drive_shape(const ctx *c, int *idx) {
  const ss_system *S = c->sys;
  int n = c->n, *u = idx, *pp = idx + SS_SYS_NY_MAX, *q = idx + 2 * SS_SYS_NY_MAX;
  int nu = 0, nq = 0;
  for (int j = 0; j < n; j++) u[nu++] = n + j, pp[j] = j;
  for (int i = 2 * n; i < c->ny; i++) {
    if (ss_system_state_kind(S, i) == SS_SK_ENERGY) q[nq++] = i;
    else u[nu++] = i;
  }
  return (radau_shape){.ny = c->ny, .dim = c->dim, .nu = nu, .u = u, .np = n, .p = pp,
                       .nq = nq, .q = q, .maxroot = MAX_ROOTS};
}

SS_SUN_ERR_HANDLER(err_cb, function, msg, ud) {
  ctx *c = ud;
  snprintf(c->cvmsg, sizeof c->cvmsg, "%s: %s", function, msg);
}

/* Everything one integrator owns while it integrates. */
typedef struct solver {
  SUNContext sun;
  N_Vector y, tmp, atol;
  SUNMatrix A;
  SUNLinearSolver LS;
  void *mem;
} solver;

static void solver_free(solver *s) {
  if (s->mem) CVodeFree(&s->mem);
  if (s->LS) (void)SUNLinSolFree(s->LS); /* nothing to do if tear-down fails */
  if (s->A) SUNMatDestroy(s->A);
  if (s->y) N_VDestroy(s->y);
  if (s->tmp) N_VDestroy(s->tmp);
  if (s->atol) N_VDestroy(s->atol);
  if (s->sun) (void)SUNContext_Free(&s->sun);
}

static void add_stats(void *mem, ss_stats *st) {
  long v;
  if (CVodeGetNumSteps(mem, &v) == CV_SUCCESS) st->steps += v;
  if (CVodeGetNumRhsEvals(mem, &v) == CV_SUCCESS) st->rhs_evals += v;
  if (CVodeGetNumJacEvals(mem, &v) == CV_SUCCESS) st->jac_evals += v;
  if (CVodeGetNumLinSolvSetups(mem, &v) == CV_SUCCESS) st->lin_setups += v;
  if (CVodeGetNumNonlinSolvIters(mem, &v) == CV_SUCCESS) st->newton_iters += v;
  if (CVodeGetNumNonlinSolvConvFails(mem, &v) == CV_SUCCESS) st->newton_fails += v;
  if (CVodeGetNumErrTestFails(mem, &v) == CV_SUCCESS) st->err_fails += v;
  if (CVodeGetNumGEvals(mem, &v) == CV_SUCCESS) st->root_evals += v;
}

/* The absolute tolerances: atol on angles and rates, 1e3 atol on the
 * energies (J) and the actuator's torque (Nm). */
static void abs_tol(const ctx *c, double *at) {
  for (int i = 0; i < c->ny; i++) at[i] = big_atol(c, i) ? c->p->atol * 1e3 : c->p->atol;
}

static int solver_init(solver *s, ctx *c, double t0, const double *y0, ss_error *err) {
  const int ny = c->ny;
  const ss_params *p = c->p;
  memset(s, 0, sizeof *s);
  if (ss_sun_context_create(&s->sun)) goto nomem;
  s->y = N_VNew_Serial(ny, s->sun);
  s->tmp = N_VNew_Serial(ny, s->sun);
  s->atol = N_VNew_Serial(ny, s->sun);
  if (!s->y || !s->tmp || !s->atol) goto nomem;
  ss_nv_fast(s->y); /* before CVodeInit: CVODE's vectors are clones of it */
  ss_nv_fast(s->tmp); /* CVodeGetDky's output */
  memcpy(N_VGetArrayPointer(s->y), y0, sizeof(double) * (size_t)ny);
  abs_tol(c, N_VGetArrayPointer(s->atol));
  s->mem = CVodeCreate(CV_BDF, s->sun);
  if (!s->mem) goto nomem;
  if (ss_sun_set_err_handler(s->sun, s->mem, err_cb, c)) {
    snprintf(c->cvmsg, sizeof c->cvmsg, "could not install the error handler");
    goto fail;
  }
  if (CVodeInit(s->mem, rhs_cb, t0, s->y) != CV_SUCCESS) goto fail;
  if (c->pol.tol_twist ? CVodeWFtolerances(s->mem, ewt_cb) != CV_SUCCESS
                       : CVodeSVtolerances(s->mem, p->rtol, s->atol) != CV_SUCCESS)
    goto fail;
  if (CVodeSetUserData(s->mem, c) != CV_SUCCESS) goto fail;
  s->A = SUNDenseMatrix(ny, ny, s->sun);
  s->LS = !s->A ? NULL : c->pol.lin_struct ? ls_new(s->sun, &c->ls) : SUNLinSol_Dense(s->y, s->A, s->sun);
  if (!s->LS) goto nomem;
  if (CVodeSetLinearSolver(s->mem, s->LS, s->A) != CV_SUCCESS) goto fail;
  if (c->pol.lin_struct ? CVodeSetLinSysFn(s->mem, linsys_cb) != CV_SUCCESS
                        : CVodeSetJacFn(s->mem, jac_cb) != CV_SUCCESS)
    goto fail;
  /* our own limit, maxsteps, applies */
  if (CVodeSetMaxNumSteps(s->mem, -1) != CV_SUCCESS) goto fail;
  if (p->hmax > 0 && CVodeSetMaxStep(s->mem, p->hmax) != CV_SUCCESS) goto fail;
  if (CVodeSetNoInactiveRootWarn(s->mem) != CV_SUCCESS) goto fail;
  /* The slope of the law changes by decades while a wheel creeps: a fresh
   * Jacobian every few steps costs less than the Newton failures of a stale
   * one (paper case, rtol 1e-8: 94k steps instead of 115k, 12% less time);
   * policy creep_every sets every step while a wheel creeps (creep_policy). */
  if (CVodeSetLSetupFrequency(s->mem, c->pol.lsetup_every) != CV_SUCCESS) goto fail;
  if (CVodeSetJacEvalFrequency(s->mem, c->pol.jac_every) != CV_SUCCESS) goto fail;
  if (CVodeSetMaxOrd(s->mem, c->pol.max_order) != CV_SUCCESS) goto fail;
  if (c->pol.stab_lim && CVodeSetStabLimDet(s->mem, 1) != CV_SUCCESS) goto fail;
  if (c->pol.nonlin_conv > 0 && CVodeSetNonlinConvCoef(s->mem, c->pol.nonlin_conv) != CV_SUCCESS)
    goto fail;
  if (c->pol.eta_fixed_max > 0 &&
      CVodeSetEtaFixedStepBounds(s->mem, 1, c->pol.eta_fixed_max) != CV_SUCCESS)
    goto fail;
  return SS_OK;
nomem:
  solver_free(s);
  return ss_error_set(err, SS_ENOMEM, "out of memory while setting up CVODE");
fail:
  solver_free(s);
  return ss_error_set(err, SS_ESOLVER, "CVODE set-up failed: %s", c->cvmsg);
}

/* Chattering guard: the times of each contact's last chat_n events. */
typedef struct guard {
  double *t[NCMAX];
  size_t n, head[NCMAX], count[NCMAX];
} guard;

static int guard_hit(guard *g, int wheel, double t, double window) {
  double *ring = g->t[wheel];
  size_t h = g->head[wheel];
  int hit = g->count[wheel] >= g->n && t - ring[h] < window;
  ring[h] = t;
  g->head[wheel] = (h + 1) % g->n;
  if (g->count[wheel] < g->n) g->count[wheel]++;
  return hit;
}

struct ss_integrator {
  ss_params p;
  ss_system *sys; /* the equations (owned) */
  ctx c;
  solver s;
  ss_sys_state gs; /* the state, any drive */
  ss_sim_state st; /* the same in the paper's layout (its drive only) */
  double t_stop;   /* the stop time CVODE was given (NaN: none yet) */
  double halt_at;  /* advance stops as when interrupted after the first step
                      reaching it (INFINITY: never; ss_simulate_until) */
  ss_event *ev;
  size_t nev, evcap;
  guard g;
  ss_stats closed; /* statistics of the CVODE segments before the last restart */
  ss_stats total;  /* closed + the current segment, refreshed by advance */
  ss_step_fn on_step;
  ss_event_fn on_event;
  void *ud;
  int have_poincare;
  int creep; /* policy creep_every: the frequencies of the creep are set */
  int radau; /* method radau (transients): the Radau method R integrates, not CVODE */
  radau R;
  long radau_restart_steps; /* R's steps at its last restart */
  double *poincare;  /* nx x nx (variational) */
  double *phi;       /* fundamental matrix of the mechanical state (variational) */
  double *work;      /* the variational step's scratch */
  void *ls_mem;      /* the linear solver's arrays */
  /* Forward parameter sensitivities (ss_integrator_set_param_sens): np
   * columns d x / d p_k beside Phi, one allocation from sens on. */
  int np;
  ss_sys_par spar[SS_SENS_MAX];
  double *sens;          /* nx x np, row-major */
  double *sens_poincare; /* projected on the section (have_poincare) */
  double *sens_prev, *phi_prev; /* at the last variational step's start */
  double *sens_tmp, *phi_tmp;   /* interpolation inside that step */
  double *sens_fp;       /* the stages' d f / d p: 3 x nx x np */
  double *sens_B;        /* the stage system's right-hand sides: 3 nx x (nx + np) */
  double sens_t0, sens_t1; /* the last variational step */
};

static int set_roots(ss_integrator *it, ss_error *err) {
  ctx *c = &it->c;
  solver *s = &it->s;
  build_roots(c);
  if (it->radau) {
    if (radau_set_roots(&it->R, c->nroot, c->root_dir))
      return ss_error_set(err, SS_ESOLVER, "the Radau method's roots: %d, at most %d", c->nroot,
                          MAX_ROOTS);
    return SS_OK;
  }
  if (CVodeRootInit(s->mem, c->nroot, c->nroot ? root_cb : NULL) != CV_SUCCESS ||
      (c->nroot && CVodeSetRootDirection(s->mem, c->root_dir) != CV_SUCCESS))
    return ss_error_set(err, SS_ESOLVER, "CVODE root set-up failed: %s", c->cvmsg);
  return SS_OK;
}

/* The state the method integrates (the event handlers reset it in place). */
static double *state_of(ss_integrator *it) {
  return it->radau ? it->R.y : N_VGetArrayPointer(it->s.y);
}

/* The method's counters since its creation (CVODE's: since the last restart). */
static void add_method_stats(const ss_integrator *it, ss_stats *st) {
  if (!it->radau) {
    add_stats(it->s.mem, st);
    return;
  }
  const radau_stats *r = &it->R.st;
  st->steps += r->steps + r->root_steps;
  st->rhs_evals += r->rhs;
  st->jac_evals += r->jac;
  st->lin_setups += r->setups;
  st->newton_iters += r->iters;
  st->newton_fails += r->newton_fails;
  st->err_fails += r->err_fails;
  st->root_evals += r->gevals;
}

/* Initial modes: a wheel at zero slip is stuck when the torque it needs is
 * strictly inside the bound (holds), else it starts to slide (waiting) in that torque's
 * direction; a sliding wheel is armed once it is outside the flat zone. */
void ss_sys_state_from_y(const ss_system *S, double t, const double *y, ss_sys_state *st) {
  memset(st, 0, sizeof *st);
  st->t = t;
  memcpy(st->y, y, sizeof(double) * (size_t)S->dim);
  for (int w = 0; w < S->nc; w++) {
    const ss_params *p = &S->contact[w].p;
    double s = ss_system_slip(S, w, st->y);
    st->armed[w] = 0;
    if (!S->contact[w].modes) {
      st->mode[w] = s >= 0 ? SS_FORWARD : SS_BACKWARD;
    } else if (fabs(s) <= ZERO_SLIP_ULPS * DBL_EPSILON * p->v) { /* roundoff of w - v/r */
      double Mn = ss_system_needed_in(S, w, st->mode, st->y, NULL);
      st->mode[w] = holds(Mn, ss_system_bound(S, w)) ? SS_STUCK : slide_mode(Mn);
      st->y[S->paper ? SS_Z1 + w : S->n + S->contact[w].dof] = ss_system_zero_slip_rate(S, w);
    } else {
      st->mode[w] = s > 0 ? SS_FORWARD : SS_BACKWARD;
      st->armed[w] = fabs(s) >= ss_system_flat(S, w);
    }
  }
}

static void to_paper_state(const ss_sys_state *g, ss_sim_state *st) {
  st->t = g->t;
  memcpy(st->y, g->y, sizeof st->y);
  for (int w = 0; w < 2; w++) st->mode[w] = g->mode[w], st->armed[w] = g->armed[w];
}

static void from_paper_state(const ss_sim_state *st, ss_sys_state *g) {
  memset(g, 0, sizeof *g);
  g->t = st->t;
  memcpy(g->y, st->y, sizeof st->y);
  for (int w = 0; w < 2; w++) g->mode[w] = st->mode[w], g->armed[w] = st->armed[w];
}

void ss_sim_state_from_y(const ss_params *p, double t, const double y[SS_NY], ss_sim_state *st) {
  /* the paper's system without building it: its contacts are the table's */
  ss_system *S = malloc(sizeof *S);
  ss_sys_state g;
  if (!S || ss_system_from_params(p, S, NULL)) { /* valid parameters cannot fail: memory */
    free(S);
    memset(st, 0, sizeof *st);
    st->t = t;
    memcpy(st->y, y, sizeof st->y);
    return;
  }
  ss_sys_state_from_y(S, t, y, &g);
  free(S);
  to_paper_state(&g, st);
}

void ss_sim_state_initial(const ss_params *p, ss_sim_state *st) {
  double y[SS_NY];
  ss_initial_state(p, y);
  ss_sim_state_from_y(p, 0.0, y, st);
}

void ss_sys_initial_state(const ss_system *S, ss_sys_state *st) {
  double y[SS_SYS_NY_MAX] = {0};
  if (S->paper) ss_initial_state(&S->contact[0].p, y);
  else ss_system_start_extras(S, y);
  ss_sys_state_from_y(S, 0.0, y, st);
}

void ss_integrator_free(ss_integrator *it) {
  if (!it) return;
  solver_free(&it->s);
  radau_free(&it->R);
  free(it->ev);
  for (int w = 0; w < NCMAX; w++) free(it->g.t[w]);
  free(it->ls_mem);
  free(it->phi);
  free(it->sens);
  free(it->sys);
  free(it);
}

static void identity(double *m, int nx) {
  memset(m, 0, sizeof(double) * (size_t)(nx * nx));
  for (int i = 0; i < nx; i++) m[i * nx + i] = 1;
}

static size_t phi_work_size(int nx, int dim);

/* radau: the Radau method integrates (transients of method radau), else
 * CVODE's BDF under pol (the Radau method takes only pol's tol_twist).
 * sys is taken over (freed on failure too). */
static int integrator_new(const ss_params *p, ss_system *sys, const ss_sys_state *start,
                          int variational, int radau, int transient, const ss_sim_policy *pol,
                          ss_integrator **out, ss_error *err) {
  *out = NULL;
  int rc = ss_params_check(p, err);
  if (rc) {
    free(sys);
    return rc;
  }
  const int ny = sys->ny, nc = sys->nc, ex = ss_system_exact(sys);
  for (int i = 0; i < ny; i++)
    if (!isfinite(start->y[i]) || !isfinite(start->t)) {
      free(sys);
      return ss_error_set(err, SS_EINVAL, "start state: entry %d is not finite", i);
    }
  if (variational && sys->paper &&
      (rc = ss_params_need_plain(p, "the variational equations (cycles, multipliers, branches)",
                                 err))) {
    free(sys);
    return rc;
  }
  if (variational &&
      (rc = ss_system_need_constant(sys, "the variational equations (cycles, multipliers, "
                                    "branches)", err))) {
    free(sys);
    return rc;
  }
  const char *what = sys->paper ? "wheel" : "contact";
  for (int w = 0; w < nc; w++) {
    int m = start->mode[w];
    if (m != SS_BACKWARD && m != SS_STUCK && m != SS_FORWARD) {
      free(sys);
      return ss_error_set(err, SS_EINVAL, "start state: %s %d mode %d, expected -1, 0 or 1",
                          what, w + 1, m);
    }
    double sl = ss_system_slip(sys, w, start->y), v = sys->contact[w].p.v;
    /* a framed part's contact is at zero slip to rounding (z = v / (r g)) */
    int slips = sys->paper ? sl != 0 : fabs(sl) > ZERO_SLIP_ULPS * DBL_EPSILON * v;
    int modes = sys->contact[w].modes;
    if (m == SS_STUCK && (!modes || slips)) {
      free(sys);
      return ss_error_set(err, SS_EINVAL, "start state: %s %d is stuck but %s", what, w + 1,
                          modes ? "its slip is not zero"
                          : ex ? "its law has no stuck mode" : "the friction is regularised");
    }
  }
  ss_integrator *it = calloc(1, sizeof *it);
  if (!it) {
    free(sys);
    return ss_error_set(err, SS_ENOMEM, "out of memory");
  }
  it->p = *p;
  it->sys = sys;
  it->gs = *start;
  it->t_stop = NAN;
  it->halt_at = INFINITY;
  const int n = sys->n, nx = 2 * n, dim = sys->dim;
  it->c = (ctx){.p = &it->p, .sys = sys, .nc = nc, .n = n, .nx = nx, .dim = dim, .exact = ex,
                .ny = ny, .var = variational};
  it->c.pol = *pol;
  for (int w = 0; w < nc; w++) {
    it->c.bound[w] = ss_system_bound(sys, w);
    it->c.flat[w] = ss_system_flat(sys, w);
  }
  /* a transient's start stuck beyond its bound (a state from elsewhere: a
   * law or bound changed since) slides from the start.  Not the passes of
   * shooting and continuation (ss_integrator_new): their Newton iterates
   * leave the section's slab |Mn| < B on the way, and the section map they
   * converge with extends beyond it as a stuck wheel (sliding from the start
   * there stalled limitcycle at M0 16000 from eq 19) */
  for (int w = 0; w < nc; w++) {
    if (transient && it->gs.mode[w] == SS_STUCK) {
      double Mn = ss_system_needed_in(sys, w, it->gs.mode, it->gs.y, NULL);
      if (!holds(Mn, it->c.bound[w])) {
        it->gs.mode[w] = slide_mode(Mn);
        it->gs.armed[w] = 0;
      }
    }
    it->c.mode[w] = it->gs.mode[w];
    it->c.armed[w] = it->gs.armed[w];
  }
  if (sys->paper) to_paper_state(&it->gs, &it->st);
  it->g.n = (size_t)p->chat_n;
  int nomem = 0;
  for (int w = 0; w < nc; w++) nomem |= !(it->g.t[w] = calloc(it->g.n, sizeof(double)));
  it->ls_mem = malloc(sizeof(double) * (size_t)(2 * dim * dim) + sizeof(int) * (size_t)dim);
  nomem |= !it->ls_mem;
  if (!nomem) {
    it->c.ls.J = it->ls_mem;
    it->c.ls.lu = it->c.ls.J + dim * dim;
    it->c.ls.piv = (int *)(it->c.ls.lu + dim * dim);
    it->c.ls.nz = n;
    it->c.ls.dim = dim;
    it->c.ls.ne = it->c.ls.nq = 0;
    it->c.ls.nred = 0;
    for (int i = 2 * n; i < it->c.ny; i++) {
      if (ss_system_state_kind(sys, i) == SS_SK_ENERGY) it->c.ls.qi[it->c.ls.nq++] = i;
      else it->c.ls.ue[it->c.ls.ne++] = i;
    }
  }
  if (!nomem && variational) {
    it->phi = malloc(sizeof(double) * (2 * (size_t)(nx * nx) + phi_work_size(nx, dim)));
    nomem |= !it->phi;
    if (it->phi) {
      it->poincare = it->phi + nx * nx;
      it->work = it->poincare + nx * nx;
      identity(it->phi, nx);
    }
  }
  if (nomem) {
    ss_integrator_free(it);
    return ss_error_set(err, SS_ENOMEM, "out of memory");
  }
  double y0[SS_SYS_NY_MAX];
  memcpy(y0, start->y, sizeof(double) * (size_t)dim);
  it->radau = radau; /* variational too: Phi rides on either method's dense output */
  it->c.flat_roots = it->radau;
  if (it->radau) {
    radau_sys rs = {.ud = &it->c, .f = radau_f, .jac = radau_jac, .g = radau_g,
                    .scale = radau_scale, .creeps = radau_creeps};
    double at[SS_SYS_NY_MAX];
    int idx[3 * SS_SYS_NY_MAX];
    abs_tol(&it->c, at);
    /* RADAU5's relative tolerance: its estimate is of the embedded order-3
     * solution, so that the order-5 result is far more accurate than the
     * tolerance; 0.1 rtol^(2/3) makes rtol mean about what it means to BDF
     * (1e-8: 4.6e-7).  The absolute tolerances stay: they hold a creeping
     * wheel's rate, whose error moves the stick times (doc/benchmarks.md
     * section 6) */
    double rt = 0.1 * pow(p->rtol, 2.0 / 3.0);
    radau_shape shape = drive_shape(&it->c, idx);
    int rr = radau_init(&it->R, &rs, &shape, rt, at, p->hmax, start->t, y0);
    if (rr == RADAU_ENOMEM) rc = ss_error_set(err, SS_ENOMEM, "out of memory");
    else if (rr) rc = ss_error_set(err, SS_ESOLVER, "the Radau method refused the drive's shape");
  } else {
    rc = solver_init(&it->s, &it->c, start->t, y0, err);
  }
  if (!rc) rc = set_roots(it, err);
  if (rc) {
    ss_integrator_free(it);
    return rc;
  }
  *out = it;
  return SS_OK;
}

/* The paper's system of p (owned by the caller of integrator_new). */
static int paper_system(const ss_params *p, ss_system **out, ss_error *err) {
  *out = malloc(sizeof **out);
  if (!*out) return ss_error_set(err, SS_ENOMEM, "out of memory");
  int rc = ss_system_from_params(p, *out, err);
  if (rc) {
    free(*out);
    *out = NULL;
  }
  return rc;
}

static int copy_system(const ss_system *sys, ss_system **out, ss_error *err) {
  *out = malloc(sizeof **out);
  if (!*out) return ss_error_set(err, SS_ENOMEM, "out of memory");
  **out = *sys;
  return SS_OK;
}

int ss_integrator_new(const ss_params *p, const ss_sim_state *start, int variational,
                      ss_integrator **out, ss_error *err) {
  ss_sim_policy pol;
  ss_system *sys;
  ss_sys_state g;
  *out = NULL;
  int rc = paper_system(p, &sys, err);
  if (rc) return rc;
  integrator_policy(&pol);
  from_paper_state(start, &g);
  return integrator_new(p, sys, &g, variational, 0, 0, &pol, out, err);
}

int ss_sys_integrator_new(const ss_system *sys, const ss_params *p, const ss_sys_state *start,
                          int variational, ss_integrator **out, ss_error *err) {
  ss_sim_policy pol;
  ss_system *own;
  *out = NULL;
  int rc = copy_system(sys, &own, err);
  if (rc) return rc;
  integrator_policy(&pol);
  return integrator_new(p, own, start, variational, 0, 0, &pol, out, err);
}

/* The transients' integrator of sys (taken over). */
static int transient_new(const ss_params *p, ss_system *sys, const ss_sys_state *start,
                         int variational, ss_integrator **out, ss_error *err) {
  ss_sim_policy pol;
  ss_sim_get_policy(&pol);
  if (!policy_set && !ss_system_exact(sys)) ss_sim_policy_legacy(&pol); /* see sim.h */
  /* the regularised treatment stays on BDF: at a tiny eps CVODE fails at
   * once (what the command tests expect), the Radau method crawls on */
  int radau = (int)p->method == SS_METHOD_RADAU && (int)p->friction != SS_FRICTION_REGULARISED;
  return integrator_new(p, sys, start, variational, radau, 1, &pol, out, err);
}

int ss_integrator_new_transient(const ss_params *p, const ss_sim_state *start, int variational,
                                ss_integrator **out, ss_error *err) {
  ss_system *sys;
  ss_sys_state g;
  *out = NULL;
  int rc = paper_system(p, &sys, err);
  if (rc) return rc;
  from_paper_state(start, &g);
  return transient_new(p, sys, &g, variational, out, err);
}

static int sys_transient(const ss_system *sys, const ss_params *p, const ss_sys_state *start,
                         int variational, ss_integrator **out, ss_error *err) {
  ss_system *own;
  *out = NULL;
  int rc = copy_system(sys, &own, err);
  if (rc) return rc;
  return transient_new(p, own, start, variational, out, err);
}

int ss_sys_integrator_new_transient(const ss_system *sys, const ss_params *p,
                                    const ss_sys_state *start, ss_integrator **out,
                                    ss_error *err) {
  return sys_transient(sys, p, start, 0, out, err);
}

int ss_sys_integrator_new_transient_var(const ss_system *sys, const ss_params *p,
                                        const ss_sys_state *start, ss_integrator **out,
                                        ss_error *err) {
  return sys_transient(sys, p, start, 1, out, err);
}

void ss_integrator_set_observer(ss_integrator *it, ss_step_fn step, ss_event_fn event, void *ud) {
  it->on_step = step;
  it->on_event = event;
  it->ud = ud;
}

const ss_sim_state *ss_integrator_state(const ss_integrator *it) { return &it->st; }
const ss_sys_state *ss_integrator_sys_state(const ss_integrator *it) { return &it->gs; }
const ss_system *ss_integrator_system(const ss_integrator *it) { return it->sys; }
const int *ss_integrator_modes(const ss_integrator *it) { return it->c.mode; }

int ss_integrator_dky(const ss_integrator *it, double t, int k, double *y) {
  memset(y, 0, sizeof(double) * (size_t)it->c.dim);
  if (it->radau) {
    radau_dky(&it->R, t, k, y);
    return SS_OK;
  }
  if (CVodeGetDky(it->s.mem, t, k, it->s.tmp) != CV_SUCCESS) return SS_ESOLVER;
  memcpy(y, N_VGetArrayPointer(it->s.tmp), sizeof(double) * (size_t)it->c.ny);
  return SS_OK;
}

const ss_event *ss_integrator_events(const ss_integrator *it, size_t *n) {
  *n = it->nev;
  return it->ev;
}

const ss_stats *ss_integrator_stats(const ss_integrator *it) { return &it->total; }

void ss_integrator_step_info(const ss_integrator *it, ss_step_info *out) {
  long nst = 0;
  int q = 0;
  double h = 0;
  out->st = it->closed;
  add_method_stats(it, &out->st);
  out->st.lin_reduced = it->c.ls.nred;
  if (it->radau) {
    out->steps_since_restart = it->R.st.steps + it->R.st.root_steps - it->radau_restart_steps;
    out->order = it->R.have_step ? 5 : 0;
    out->h = it->R.have_step ? it->R.hl : 0;
    return;
  }
  if (CVodeGetNumSteps(it->s.mem, &nst) != CV_SUCCESS) nst = 0;
  if (nst == 0 || CVodeGetLastOrder(it->s.mem, &q) != CV_SUCCESS) q = 0;
  if (nst == 0 || CVodeGetLastStep(it->s.mem, &h) != CV_SUCCESS) h = 0;
  out->steps_since_restart = nst;
  out->order = q;
  out->h = h;
}

int ss_integrator_fundamental(const ss_integrator *it, double *Phi, double *poincare) {
  if (!it->c.var) return SS_EINVAL;
  size_t nn = sizeof(double) * (size_t)(it->c.nx * it->c.nx);
  if (Phi) memcpy(Phi, it->phi, nn);
  if (poincare) memcpy(poincare, it->have_poincare ? it->poincare : it->phi, nn);
  return SS_OK;
}

/* Growable event log. */
static int log_event(ss_integrator *it, double t, int wheel, int kind, int from, int to) {
  if (it->nev == it->evcap) {
    size_t nc = it->evcap ? 2 * it->evcap : 64;
    ss_event *ne = realloc(it->ev, nc * sizeof *ne);
    if (!ne) return SS_ENOMEM;
    it->ev = ne;
    it->evcap = nc;
  }
  it->ev[it->nev++] = (ss_event){t, wheel, kind, from, to};
  it->closed.events++;
  if (from != to) it->closed.switches++;
  return SS_OK;
}

/* Gradient of root function kind of wheel w (mechanical state). */
static void root_grad(const ctx *c, int w, int kind, int mode, const double *y, double *g) {
  const ss_sys_contact *sc = &c->sys->contact[w];
  memset(g, 0, sizeof(double) * (size_t)c->nx);
  if (kind == R_BREAK_FWD || kind == R_BREAK_BWD) {
    ss_system_needed(c->sys, w, y, g);
  } else if (kind == R_SECTION) {
    g[sec_zi(c)] = 1;
  } else {
    g[zi(c, w)] = c->sys->paper ? mode * sc->p.r : mode * sc->p.r * sc->g;
  }
}

/* The saltation matrix of an event (doc/model.md section 6):
 *   S = G + (f+ - G f-) grad(h)^T / (grad(h)^T f-)
 * and, for a section, the projection P = G (I - f- grad(h)^T / (grad(h)^T f-)).
 * reset = 1 when the event set the wheel's rate to zero (G zeroes that row).
 * Returns 1 for a grazing event (S = G then). */
static int saltation(const ctx *c, int w, int kind, const int *mode_before,
                     const int *mode_after, const double *yb, const double *ya, int reset,
                     double *S, double *P, double *jump, double *gfd) {
  const int NX = c->nx, zw = zi(c, w);
  double fm[SS_SYS_NY_MAX], fp[SS_SYS_NY_MAX], g[NXMAX], Gfm[NXMAX];
  ss_system_rhs(c->sys, mode_before, yb, fm);
  ss_system_rhs(c->sys, mode_after, ya, fp);
  root_grad(c, w, kind, mode_before[w], yb, g);
  double den = 0, gn = 0, fn = 0;
  for (int i = 0; i < NX; i++) {
    den += g[i] * fm[i];
    gn += g[i] * g[i];
    fn += fm[i] * fm[i];
    Gfm[i] = reset && i == zw ? 0 : fm[i];
  }
  int grazing = !(fabs(den) > GRAZING_REL * sqrt(gn * fn));
  for (int i = 0; i < NX; i++) {
    int keep = !(reset && i == zw); /* row i of G */
    for (int j = 0; j < NX; j++) {
      double I = i == j ? 1 : 0, q = grazing ? 0 : g[j] / den;
      S[i * NX + j] = (keep ? I : 0) + (fp[i] - Gfm[i]) * q;
      if (P) P[i * NX + j] = keep ? I - fm[i] * q : 0;
    }
    /* the parameter columns' terms (doc/numerics.md): (f+ - G f-) / den and
     * G f- / den, which multiply the root's own derivative in p */
    if (jump) jump[i] = grazing ? 0 : (fp[i] - Gfm[i]) / den;
    if (gfd) gfd[i] = grazing ? 0 : Gfm[i] / den;
  }
  return grazing;
}

/* m := a m (nx x nx; r scratch of nx x nx) */
static void left_multiply(const double *a, double *m, double *r, int NX) {
  for (int i = 0; i < NX; i++)
    for (int j = 0; j < NX; j++) {
      double acc = 0;
      for (int k = 0; k < NX; k++) acc += a[i * NX + k] * m[k * NX + j];
      r[i * NX + j] = acc;
    }
  memcpy(m, r, sizeof(double) * (size_t)(NX * NX));
}

/* A Radau step of the variational equation is split in halves (down to
 * 2^-PHI_SPLIT_DEPTH of CVODE's step) while the Jacobian along it is rough:
 * its value at the step's start departs from the quadratic through the three
 * stage values by more than PHI_ROUGH * rtol (weighted by Phi, times h).
 * CVODE's steps are chosen for the state alone; where a wheel's slip has
 * just left the flat zone and its law's slope grows like (s - b)^(alpha - 1)
 * one Radau step per CVODE step is not enough: the legacy policy's steps
 * happened to give the paper case's monodromy to 1.1e-6 against finite
 * differences at rtol 1e-12, any other step sequence missed (the shooting
 * policy 8.7e-5, the transients' 7.1e-5, no arming restart 2.4e-4); split,
 * 1e-6 .. 4e-6 under each of them (test_orbit.c), with 3% of the steps split
 * at rtol 1e-8 and 33% at 1e-12. */
#define PHI_ROUGH 1e3
#define PHI_SPLIT_DEPTH 30

/* h |J(t0) - Q(t0)| |Phi| / |Phi|, Q the quadratic through the stage
 * Jacobians J[i] at the nodes c[i] (fractions of the step). */
static double jac_roughness(const ctx *cx, const double *J0, const double *J, const double c[3],
                            const double *phi, double h) {
  const int NX = cx->nx, D = cx->dim, dd = D * D;
  double L[3], colmax[NXMAX], pm = 0, e = 0;
  for (int i = 0; i < 3; i++) {
    L[i] = 1;
    for (int j = 0; j < 3; j++)
      if (j != i) L[i] *= -c[j] / (c[i] - c[j]);
  }
  for (int k = 0; k < NX; k++) {
    colmax[k] = 0;
    for (int col = 0; col < NX; col++) colmax[k] = fmax(colmax[k], fabs(phi[k * NX + col]));
    pm = fmax(pm, colmax[k]);
  }
  for (int r = 0; r < NX; r++) {
    double acc = 0;
    for (int k = 0; k < NX; k++) {
      double q = 0;
      for (int i = 0; i < 3; i++) q += L[i] * J[i * dd + r * D + k];
      acc += fabs(J0[r * D + k] - q) * colmax[k];
    }
    e = fmax(e, acc);
  }
  return pm > 0 ? h * e / pm : 0;
}

/* The Jacobian on the method's dense output at t and, when fp is not NULL, the
 * field's derivatives in the sensitivities' parameters there (nx x np). */
static int jac_at(ss_integrator *it, double t, double *J, double *fp) {
  double y[SS_SYS_NY_MAX] = {0};
  if (it->radau) radau_dky(&it->R, t, 0, y);
  else if (CVodeGetDky(it->s.mem, t, 0, it->s.tmp) != CV_SUCCESS) return SS_ESOLVER;
  else memcpy(y, N_VGetArrayPointer(it->s.tmp), sizeof(double) * (size_t)it->c.ny);
  ss_system_jac(it->sys, it->c.mode, y, J);
  if (fp) {
    const int NX = it->c.nx, NP = it->np;
    double df[NXMAX];
    for (int k = 0; k < NP; k++) {
      ss_system_rhs_par(it->sys, it->c.mode, y, &it->spar[k], df);
      for (int r = 0; r < NX; r++) fp[r * NP + k] = df[r];
    }
  }
  return SS_OK;
}

/* The variational scratch (phi_work_size): the stage Jacobians, one
 * Jacobian per halving depth, the stage system and its right-hand sides,
 * and three nx x nx matrices for the events. */
enum { PHI_LEVELS = PHI_SPLIT_DEPTH + 2 };
static size_t phi_work_size(int nx, int dim) {
  return (size_t)((3 + PHI_LEVELS) * dim * dim + 9 * nx * nx + 3 * nx * nx + 3 * nx * nx);
}
static double *work_stage_jac(const ss_integrator *it) { return it->work; }
static double *work_level_jac(const ss_integrator *it, int depth) {
  int dd = it->c.dim * it->c.dim;
  return it->work + (3 + depth) * dd;
}
static double *work_system(const ss_integrator *it) {
  return it->work + (3 + PHI_LEVELS) * it->c.dim * it->c.dim;
}
static double *work_event(const ss_integrator *it, int k) { /* k < 3: nx x nx each */
  int nx = it->c.nx;
  return work_system(it) + 9 * nx * nx + 3 * nx * nx + k * nx * nx;
}

/* Radau IIA, 3 stages (order 5, L-stable): the variational equation
 * Phi' = J(y(t)) Phi over [t0, t1] within the step just taken, with y(t)
 * from CVODE's dense output.  The state's own integration is untouched, so a
 * variational run follows the same steps as a plain one; L-stability keeps
 * the stiff creep directions decaying.  phi is advanced in place unless the
 * Jacobian is too rough for one step (*split set, phi unchanged).  J0 holds
 * the Jacobian at t0 when *have_j0 (else it is computed there when needed). */
static const double PHI_S6 = 2.449489742783178098; /* sqrt(6) */
#define PHI_C {(4 - PHI_S6) / 10, (4 + PHI_S6) / 10, 1}

/* The stage system of radau_phi and its solution for nx and dim given:
 * inlined with the paper's constants (nx 6, dim 11) the loops are the
 * compiler's to unroll, as they were before the sizes were data. */
static inline __attribute__((always_inline)) int phi_stages(const double *J, double h,
                                                           double *phi, double *M, double *B,
                                                           const int NX, const int D,
                                                           double *sens, const double *fp,
                                                           const int NP) {
  static const double s6 = PHI_S6;
  const double A[3][3] = {{(88 - 7 * s6) / 360, (296 - 169 * s6) / 1800, (-2 + 3 * s6) / 225},
                          {(296 + 169 * s6) / 1800, (88 + 7 * s6) / 360, (-2 - 3 * s6) / 225},
                          {(16 - s6) / 36, (16 + s6) / 36, 1.0 / 9}};
  const int N = 3 * NX, dd = D * D, NC = NX + NP;
  /* stage values Z_i = Phi + h sum_j A_ij J_j Z_j:  (I - h (A (x) I) diag(J)) Z = 1 (x) Phi;
   * the parameter columns S' = J S + f_p the same with 1 (x) S + h (A (x) I) f_p */
  for (int i = 0; i < 3; i++)
    for (int r = 0; r < NX; r++) {
      for (int j = 0; j < 3; j++)
        for (int k = 0; k < NX; k++)
          M[(i * NX + r) * N + j * NX + k] =
              (i == j && r == k ? 1 : 0) - h * A[i][j] * J[j * dd + r * D + k];
      for (int col = 0; col < NX; col++) B[(i * NX + r) * NC + col] = phi[r * NX + col];
      for (int k = 0; k < NP; k++) {
        double acc = 0;
        for (int j = 0; j < 3; j++) acc += A[i][j] * fp[(j * NX + r) * NP + k];
        B[(i * NX + r) * NC + NX + k] = sens[r * NP + k] + h * acc;
      }
    }
  /* Gaussian elimination with partial pivoting, nx right-hand sides */
  for (int k = 0; k < N; k++) {
    int piv = k;
    for (int i = k + 1; i < N; i++)
      if (fabs(M[i * N + k]) > fabs(M[piv * N + k])) piv = i;
    if (!(fabs(M[piv * N + k]) > 0)) return SS_ESOLVER;
    if (piv != k) {
      for (int j = 0; j < N; j++) {
        double t = M[k * N + j];
        M[k * N + j] = M[piv * N + j];
        M[piv * N + j] = t;
      }
      for (int j = 0; j < NC; j++) {
        double t = B[k * NC + j];
        B[k * NC + j] = B[piv * NC + j];
        B[piv * NC + j] = t;
      }
    }
    for (int i = k + 1; i < N; i++) {
      double f = M[i * N + k] / M[k * N + k];
      if (f == 0) continue;
      for (int j = k; j < N; j++) M[i * N + j] -= f * M[k * N + j];
      for (int j = 0; j < NC; j++) B[i * NC + j] -= f * B[k * NC + j];
    }
  }
  for (int k = N - 1; k >= 0; k--)
    for (int j = 0; j < NC; j++) {
      double acc = B[k * NC + j];
      for (int i = k + 1; i < N; i++) acc -= M[k * N + i] * B[i * NC + j];
      B[k * NC + j] = acc / M[k * N + k];
    }
  /* stiffly accurate: Phi(t1) = Z_3 */
  for (int r = 0; r < NX; r++) {
    for (int col = 0; col < NX; col++) phi[r * NX + col] = B[(2 * NX + r) * NC + col];
    for (int k = 0; k < NP; k++) sens[r * NP + k] = B[(2 * NX + r) * NC + NX + k];
  }
  return SS_OK;
}

static int radau_phi(ss_integrator *it, double t0, double t1, double *phi, double *sens,
                     int *split, double *J0, int *have_j0) {
  const double c[3] = PHI_C;
  const int NX = it->c.nx, N = 3 * NX, D = it->c.dim, dd = D * D, NP = it->np;
  double h = t1 - t0;
  double *J = work_stage_jac(it);
  for (int i = 0; i < 3; i++)
    if (jac_at(it, t0 + c[i] * h, J + i * dd, NP ? it->sens_fp + i * NX * NP : NULL))
      return SS_ESOLVER;
  if (split) {
    if (!*have_j0 && jac_at(it, t0, J0, NULL)) return SS_ESOLVER;
    *have_j0 = 1;
    *split = jac_roughness(&it->c, J0, J, c, phi, h) > PHI_ROUGH * it->p.rtol;
    if (*split) return SS_OK;
  }
  double *M = work_system(it), *B = M + N * N;
  if (NP) return phi_stages(J, h, phi, M, it->sens_B, NX, D, sens, it->sens_fp, NP);
  if (NX == SS_NX && D == SS_NY) return phi_stages(J, h, phi, M, B, SS_NX, SS_NY, NULL, NULL, 0);
  return phi_stages(J, h, phi, M, B, NX, D, NULL, NULL, 0);
}

/* The variational equation over [t0, t1] for phi and the parameter columns
 * sens, halved while rough (above); a left half reuses the Jacobian at t0
 * that its parent computed. */
static int phi_piece(ss_integrator *it, double t0, double t1, int depth, double *J0,
                     int have_j0, double *phi, double *sens) {
  int split = 0;
  int rc = radau_phi(it, t0, t1, phi, sens, depth < PHI_SPLIT_DEPTH ? &split : NULL, J0,
                     &have_j0);
  if (rc || !split) return rc;
  double mid = 0.5 * (t0 + t1), *Jm = work_level_jac(it, depth + 1);
  if ((rc = phi_piece(it, t0, mid, depth + 1, J0, 1, phi, sens))) return rc;
  return phi_piece(it, mid, t1, depth + 1, Jm, 0, phi, sens);
}

static int phi_step(ss_integrator *it, double t0, double t1) {
  if (!(t1 > t0)) return SS_OK;
  if (it->np) { /* the step's start, for the sensitivities inside it */
    const int NX = it->c.nx;
    memcpy(it->phi_prev, it->phi, sizeof(double) * (size_t)(NX * NX));
    memcpy(it->sens_prev, it->sens, sizeof(double) * (size_t)(NX * it->np));
    it->sens_t0 = t0, it->sens_t1 = t1;
  }
  return phi_piece(it, t0, t1, 0, work_level_jac(it, 0), 0, it->phi, it->sens);
}

int ss_integrator_set_param_sens(ss_integrator *it, int np, const ss_sys_par *par,
                                 const double *S0, ss_error *err) {
  if (!it->c.var)
    return ss_error_set(err, SS_EINVAL, "parameter sensitivities need the variational "
                        "equations (an integrator made with variational = 1)");
  if (np < 0 || np > SS_SENS_MAX)
    return ss_error_set(err, SS_EINVAL, "%d sensitivity parameters: accepted 0 to %d", np,
                        SS_SENS_MAX);
  for (int k = 0; k < np; k++) {
    int rc = ss_system_par_check(it->sys, &par[k], err);
    if (rc) return rc;
  }
  const int NX = it->c.nx;
  free(it->sens);
  it->sens = NULL;
  it->np = 0;
  if (!np) return SS_OK;
  size_t cols = (size_t)(NX * np), size = 4 * cols + 2 * (size_t)(NX * NX) + 3 * cols +
                                          3 * (size_t)(NX * (NX + np));
  double *m = calloc(size, sizeof *m);
  if (!m) return ss_error_set(err, SS_ENOMEM, "out of memory");
  it->sens = m;
  it->sens_poincare = m + cols;
  it->sens_prev = m + 2 * cols;
  it->sens_tmp = m + 3 * cols;
  it->phi_prev = m + 4 * cols;
  it->phi_tmp = it->phi_prev + NX * NX;
  it->sens_fp = it->phi_tmp + NX * NX;
  it->sens_B = it->sens_fp + 3 * cols;
  it->np = np;
  memcpy(it->spar, par, sizeof *par * (size_t)np);
  if (S0) memcpy(it->sens, S0, sizeof(double) * cols);
  memcpy(it->sens_prev, it->sens, sizeof(double) * cols);
  memcpy(it->phi_prev, it->phi, sizeof(double) * (size_t)(NX * NX));
  it->sens_t0 = it->sens_t1 = it->gs.t;
  return SS_OK;
}

int ss_integrator_param_sens(const ss_integrator *it, double *S, double *poincare) {
  if (!it->np) return SS_EINVAL;
  size_t nn = sizeof(double) * (size_t)(it->c.nx * it->np);
  if (S) memcpy(S, it->sens, nn);
  if (poincare) memcpy(poincare, it->have_poincare ? it->sens_poincare : it->sens, nn);
  return SS_OK;
}

int ss_integrator_param_sens_at(const ss_integrator *cit, double t, double *S) {
  ss_integrator *it = (ss_integrator *)cit; /* the interpolation's scratch only */
  if (!it->np) return SS_EINVAL;
  const int NX = it->c.nx;
  size_t nn = sizeof(double) * (size_t)(NX * it->np);
  if (!(t < it->sens_t1)) {
    memcpy(S, it->sens, nn);
    return SS_OK;
  }
  if (!(t > it->sens_t0)) {
    memcpy(S, it->sens_prev, nn);
    return SS_OK;
  }
  /* the step's start integrated to t on the same dense output */
  memcpy(it->phi_tmp, it->phi_prev, sizeof(double) * (size_t)(NX * NX));
  memcpy(S, it->sens_prev, nn);
  return phi_piece(it, it->sens_t0, t, 0, work_level_jac(it, 0), 0, it->phi_tmp, S);
}

/* The derivative in parameter q of root function kind of wheel w at y. */
static double root_par(const ctx *c, int w, int kind, const double *y, const ss_sys_par *q) {
  switch (kind) {
  case R_BREAK_FWD:
    return ss_system_needed_par(c->sys, w, y, q) - ss_system_bound_par(c->sys, w, q);
  case R_BREAK_BWD:
    return ss_system_needed_par(c->sys, w, y, q) + ss_system_bound_par(c->sys, w, q);
  case R_ARM:
  case R_FLAT: return -ss_system_flat_par(c->sys, w, q);
  case R_RESTICK: return RESTICK_FRACTION * ss_system_flat_par(c->sys, w, q);
  default: return 0; /* the slip itself, the section's level: no parameter */
  }
}

/* m := a m + u v^T, a nx x nx, m nx x np (r scratch nx x np) */
static void cols_update(const double *a, double *m, double *r, int NX, int NP, const double *u,
                        const double *v) {
  for (int i = 0; i < NX; i++)
    for (int k = 0; k < NP; k++) {
      double acc = 0;
      for (int j = 0; j < NX; j++) acc += a[i * NX + j] * m[j * NP + k];
      r[i * NP + k] = acc + u[i] * v[k];
    }
  memcpy(m, r, sizeof(double) * (size_t)(NX * NP));
}

/* The section's projection of the parameter columns just before the event:
 * d x_section / d p = P s- - G f- h_p / den (the section time moves with p). */
static void sens_project(ss_integrator *it, int w, int kind, const double *yb, const double *Pm,
                         const double *gfd) {
  const ctx *c = &it->c;
  double hp[SS_SENS_MAX], mg[NXMAX];
  for (int k = 0; k < it->np; k++) hp[k] = root_par(c, w, kind, yb, &it->spar[k]);
  for (int i = 0; i < c->nx; i++) mg[i] = -gfd[i];
  memcpy(it->sens_poincare, it->sens, sizeof(double) * (size_t)(c->nx * it->np));
  cols_update(Pm, it->sens_poincare, it->sens_tmp, c->nx, it->np, mg, hp);
}

/* The parameter columns through an event (doc/numerics.md):
 *   s+ = S s- + (f+ - G f-) h_p / den   (the reset does not depend on p). */
static void sens_event(ss_integrator *it, int w, int kind, const double *yb, const double *S,
                       const double *Pm, const double *jump, const double *gfd) {
  const ctx *c = &it->c;
  double hp[SS_SENS_MAX];
  if (Pm) sens_project(it, w, kind, yb, Pm, gfd);
  for (int k = 0; k < it->np; k++) hp[k] = root_par(c, w, kind, yb, &it->spar[k]);
  cols_update(S, it->sens, it->sens_tmp, c->nx, it->np, jump, hp);
}

/* Handles the roots found at t for wheel w.  Adjusts y (a wheel that sticks
 * or starts a new episode at zero slip gets exactly v/r), logs, applies the
 * saltation matrix.  *hit is set when the event is the section. */
static int handle_root(ss_integrator *it, int w, int kind, double t, double *y, int *hit) {
  ctx *c = &it->c;
  int mode_before[NCMAX];
  memcpy(mode_before, c->mode, sizeof(int) * (size_t)c->nc);
  double yb[SS_SYS_NY_MAX], ya[SS_SYS_NY_MAX]; /* full-length copies for the model */
  memset(yb, 0, sizeof(double) * (size_t)c->dim);
  memset(ya, 0, sizeof(double) * (size_t)c->dim);
  memcpy(yb, y, sizeof(double) * (size_t)c->ny);
  int from = c->mode[w], ev, reset = 0;
  if (kind == R_BREAK_FWD || kind == R_BREAK_BWD) {
    c->mode[w] = kind == R_BREAK_FWD ? SS_FORWARD : SS_BACKWARD;
    c->armed[w] = 0;
    ev = SS_EV_BREAK;
  } else if (kind == R_ARM) {
    c->armed[w] = 1;
    ev = SS_EV_ARM;
  } else {
    double Mn = ss_system_needed_in(c->sys, w, c->mode, y, NULL);
    if (holds(Mn, c->bound[w])) {
      c->mode[w] = SS_STUCK;
      ev = SS_EV_STICK;
    } else if (from * Mn > 0) {
      ev = SS_EV_OVERSHOOT; /* the torque still drives the slip: not a stick */
    } else {
      c->mode[w] = -from;
      ev = SS_EV_THROUGH;
    }
    c->armed[w] = 0;
    y[zi(c, w)] = ss_system_zero_slip_rate(c->sys, w);
    reset = 1;
  }
  const ss_section *sec = c->sec;
  int is_sec = sec && sec->kind == SS_SEC_STICK && sec->wheel == w && ev == SS_EV_STICK;
  if (c->var) {
    double *S = work_event(it, 0), *Pm = work_event(it, 1), *r = work_event(it, 2);
    double *phi = it->phi;
    memcpy(ya, y, sizeof(double) * (size_t)c->ny);
    double jump[NXMAX], gfd[NXMAX];
    saltation(c, w, kind, mode_before, c->mode, yb, ya, reset, S, is_sec ? Pm : NULL, jump, gfd);
    if (is_sec) { /* the section map's derivative: P Phi_pre */
      memcpy(it->poincare, phi, sizeof(double) * (size_t)(c->nx * c->nx));
      left_multiply(Pm, it->poincare, r, c->nx);
      it->have_poincare = 1;
    }
    if (it->np) sens_event(it, w, kind, yb, S, is_sec ? Pm : NULL, jump, gfd);
    left_multiply(S, phi, r, c->nx);
  }
  if (is_sec) *hit = 1;
  int rc = log_event(it, t, w, ev, from, c->mode[w]);
  if (!rc && it->on_event) {
    ss_event e = it->ev[it->nev - 1];
    memcpy(ya, y, sizeof(double) * (size_t)c->ny);
    rc = it->on_event(it->ud, &e, yb, ya, mode_before, c->mode);
  }
  return rc;
}

/* The level section fired at t: the projection of the fundamental matrix
 * along the (continuous) field. */
static void level_section(ss_integrator *it, const double *y) {
  ctx *c = &it->c;
  if (!c->var) return;
  double *S = work_event(it, 0), *Pm = work_event(it, 1), *r = work_event(it, 2);
  double yy[SS_SYS_NY_MAX] = {0};
  memcpy(yy, y, sizeof(double) * (size_t)c->ny);
  double jump[NXMAX], gfd[NXMAX];
  saltation(c, c->sec->kind == SS_SEC_RATE ? 0 : c->sec->wheel, R_SECTION, c->mode, c->mode, yy,
            yy, 0, S, Pm, jump, gfd);
  memcpy(it->poincare, it->phi, sizeof(double) * (size_t)(c->nx * c->nx));
  left_multiply(Pm, it->poincare, r, c->nx);
  it->have_poincare = 1;
  if (it->np)
    sens_project(it, c->sec->kind == SS_SEC_RATE ? 0 : c->sec->wheel, R_SECTION, yy, Pm, gfd);
}

static void refresh_stats(ss_integrator *it) {
  it->total = it->closed;
  add_method_stats(it, &it->total);
  it->total.lin_reduced = it->c.ls.nred;
}

static int reinit(ss_integrator *it, double t, ss_error *err) {
  double hu = 0;
  if (it->radau) {
    it->closed.restarts++;
    radau_restart(&it->R, t, it->R.y);
    it->radau_restart_steps = it->R.st.steps + it->R.st.root_steps;
    return set_roots(it, err);
  }
  if (it->c.pol.init_step > 0 && CVodeGetLastStep(it->s.mem, &hu) == CV_SUCCESS && hu > 0 &&
      CVodeSetInitStep(it->s.mem, it->c.pol.init_step * hu) != CV_SUCCESS)
    return ss_error_set(err, SS_ESOLVER, "CVODE set-up failed: %s", it->c.cvmsg);
  add_stats(it->s.mem, &it->closed);
  it->closed.restarts++;
  if (CVodeReInit(it->s.mem, t, it->s.y) != CV_SUCCESS)
    return ss_error_set(err, SS_ESOLVER, "CVodeReInit failed at t = %.9g s: %s", t, it->c.cvmsg);
  return set_roots(it, err);
}

static void sync_state(ss_integrator *it, double t) {
  it->gs.t = t;
  memcpy(it->gs.y, state_of(it), sizeof(double) * (size_t)it->c.ny);
  for (int w = 0; w < it->c.nc; w++) {
    it->gs.mode[w] = it->c.mode[w];
    it->gs.armed[w] = it->c.armed[w];
  }
  if (it->sys->paper) {
    it->st.t = t;
    memcpy(it->st.y, it->gs.y, sizeof(double) * (size_t)it->c.ny);
    for (int w = 0; w < 2; w++) {
      it->st.mode[w] = it->c.mode[w];
      it->st.armed[w] = it->c.armed[w];
    }
  }
}

/* Policy creep_every: the set-up frequencies by phase, from the state just
 * reached (a sliding wheel below 10 b, or not).  In the creep decade the
 * law's slope changes by decades within a few steps; a Jacobian of every step
 * there saves a tenth of all steps, everywhere it costs more than it saves
 * (doc/benchmarks.md section 6). */
static int creep_policy(ss_integrator *it, ss_error *err) {
  const ctx *c = &it->c;
  int creep = 0;
  for (int w = 0; w < c->nc; w++)
    creep |= c->mode[w] != SS_STUCK && fabs(slip(c, it->gs.y, w)) < CREEP_DECADES * c->flat[w];
  if (creep == it->creep) return SS_OK;
  it->creep = creep;
  long every = creep ? c->pol.creep_every : c->pol.lsetup_every;
  long jac = creep ? c->pol.creep_every : c->pol.jac_every;
  if (CVodeSetLSetupFrequency(it->s.mem, every) != CV_SUCCESS ||
      CVodeSetJacEvalFrequency(it->s.mem, jac) != CV_SUCCESS)
    return ss_error_set(err, SS_ESOLVER, "CVODE set-up failed: %s", it->c.cvmsg);
  return SS_OK;
}

/* A moving vehicle's speed reached 0 at t (the root R_STAND, or a stage
 * the right-hand side refused): the run stops there. */
static int standstill(const ss_integrator *it, double t, ss_error *err) {
  char b[32];
  return ss_error_set(err, SS_EINVAL,
                      "the vehicle's speed v fell to 0 m/s at t = %.9g s (from %s m/s at the "
                      "start): a moving vehicle's equations hold for v > 0 only (the slips "
                      "and the running resistance are relative to the speed; the vehicle "
                      "does not reverse); a shorter run, less braking torque, or set "
                      "vehicle.moving 0 for the constant speed", t,
                      ss_format_double(it->sys->v0, b, sizeof b));
}

/* The roots CVODE returned at t: each wheel's mode event once (with the
 * chattering guard), then the section; CVODE restarted where a mode changed
 * or the section was hit, else its roots re-armed.  *hit: the section. */
static int on_roots(ss_integrator *it, double t, int *hit, ss_error *err) {
  const ss_params *p = &it->p;
  char b1[32];
  int found[MAX_ROOTS];
  if (it->radau)
    memcpy(found, it->R.found, sizeof found);
  else if (CVodeGetRootInfo(it->s.mem, found) != CV_SUCCESS)
    return ss_error_set(err, SS_ESOLVER, "CVODE root information failed at t = %.9g s: %s", t,
                        it->c.cvmsg);
  double *yv = state_of(it);
  int seen[NCMAX] = {0}, nroot = it->c.nroot, kinds[MAX_ROOTS], wheels[MAX_ROOTS];
  /* arming alone keeps CVODE's history; the Radau method starts again at
   * either end of the flat zone */
  int restart = it->c.pol.arm_restart || it->radau;
  int rc = SS_OK;
  memcpy(kinds, it->c.root_kind, sizeof kinds);
  memcpy(wheels, it->c.root_wheel, sizeof wheels);
  for (int k = 0; k < nroot; k++)
    if (found[k] && kinds[k] == R_STAND) return standstill(it, t, err);
  for (int k = 0; k < nroot && !rc; k++) {
    if (!found[k] || kinds[k] == R_SECTION) continue;
    if (kinds[k] == R_FLAT) continue; /* no event: the restart only */
    int w = wheels[k];
    if (seen[w]) continue;
    seen[w] = 1;
    if (kinds[k] != R_ARM) restart = 1;
    rc = handle_root(it, w, kinds[k], t, yv, hit);
    if (rc == SS_ENOMEM) {
      ss_error_set(err, SS_ENOMEM, "out of memory for the event log");
    } else if (rc) {
      ss_error_set(err, rc, "stopped by the event observer at t = %.9g s", t);
    } else if (guard_hit(&it->g, w, t, p->chat_window)) {
      rc = ss_error_set(err, SS_ECHATTER,
                        "chattering: %s %d had %zu mode events within %s s up to t = "
                        "%.9g s; stopped (limits: chat_n, chat_window)",
                        it->sys->paper ? "wheel" : "contact", w + 1, it->g.n, ss_format_double(p->chat_window, b1, sizeof b1), t);
    }
  }
  for (int k = 0; k < nroot && !rc; k++)
    if (found[k] && kinds[k] == R_SECTION && !*hit) {
      level_section(it, yv);
      *hit = 1;
    }
  if (rc) return rc;
  return restart || *hit ? reinit(it, t, err) : set_roots(it, err);
}

/* One step of the method: *kind STEP_PLAIN, STEP_ROOT (roots at *t) or
 * STEP_TSTOP. */
enum { STEP_PLAIN, STEP_ROOT, STEP_TSTOP };
static int method_step(ss_integrator *it, double *t, int *kind, ss_error *err) {
  if (it->radau) {
    int flag = radau_step(&it->R);
    *t = it->R.t;
    *kind = flag == RADAU_ROOT ? STEP_ROOT : flag == RADAU_TSTOP ? STEP_TSTOP : STEP_PLAIN;
    if (flag >= 0) return SS_OK;
    if (it->c.standstill) return standstill(it, *t, err);
    if (it->c.runaway)
      return ss_error_set(err, SS_ESOLVER,
                          "the Radau method failed at t = %.9g s (the drive runs away: an "
                          "angle or rate beyond %g)",
                          *t, RUNAWAY);
    return ss_error_set(err, SS_ESOLVER,
                        "the Radau method failed at t = %.9g s: the step size fell below the "
                        "time's resolution", *t);
  }
  /* In one-step mode tout only sizes CVODE's first step: a fixed horizon
   * keeps the steps, and so the result on [0, T], independent of T. */
  int flag = CVode(it->s.mem, *t + STEP_HORIZON, it->s.y, t, CV_ONE_STEP);
  *kind = flag == CV_ROOT_RETURN ? STEP_ROOT : flag == CV_TSTOP_RETURN ? STEP_TSTOP : STEP_PLAIN;
  if (flag >= 0) return SS_OK;
  if (it->c.standstill) return standstill(it, *t, err);
  char *name = CVodeGetReturnFlagName(flag); /* malloc'ed by CVODE */
  int rc;
  if (it->c.runaway)
    rc = ss_error_set(err, SS_ESOLVER,
                      "CVODE failed at t = %.9g s: %s (the drive runs away: an angle or "
                      "rate beyond %g)",
                      *t, name ? name : "?", RUNAWAY);
  else
    rc = ss_error_set(err, SS_ESOLVER, "CVODE failed at t = %.9g s: %s (%s)", *t,
                      name ? name : "?", it->c.cvmsg);
  free(name);
  return rc;
}

int ss_integrator_advance(ss_integrator *it, double t_end, const ss_section *sec,
                          const volatile sig_atomic_t *stop, int *why, ss_error *err) {
  const ss_params *p = &it->p;
  char b1[32];
  *why = SS_ADV_END;
  if (sec && sec->kind != SS_SEC_NONE &&
      ((sec->kind != SS_SEC_STICK && sec->kind != SS_SEC_LEVEL && sec->kind != SS_SEC_RATE) ||
       sec->wheel < 0 || sec->wheel >= (sec->kind == SS_SEC_RATE ? it->c.n : it->c.nc) ||
       (sec->kind != SS_SEC_STICK && !isfinite(sec->level))))
    return ss_error_set(err, SS_EINVAL, "section: kind %d, wheel %d: not a section", sec->kind,
                        sec->wheel + 1);
  if (sec && sec->kind == SS_SEC_NONE) sec = NULL;
  if (!(t_end > it->gs.t) || !isfinite(t_end))
    return ss_error_set(err, SS_EINVAL, "end time %s s: expected a time after %.9g s",
                        ss_format_double(t_end, b1, sizeof b1), it->gs.t);
  const ss_section *old = it->c.sec;
  it->c.sec = sec;
  it->have_poincare = 0;
  int rc = SS_OK;
  if (old != sec) rc = set_roots(it, err); /* the section's root comes or goes */
  if (!rc && !(it->t_stop == t_end)) {
    if (it->radau)
      it->R.tstop = t_end;
    else if (CVodeSetStopTime(it->s.mem, t_end) != CV_SUCCESS)
      rc = ss_error_set(err, SS_ESOLVER, "CVODE set-up failed: %s", it->c.cvmsg);
    it->t_stop = t_end;
  }
  double t = it->gs.t;
  while (!rc) {
    double t0 = t;
    int flag;
    if ((rc = method_step(it, &t, &flag, err))) break;
    if (it->c.var && phi_step(it, t0, t)) {
      rc = ss_error_set(err, SS_ESOLVER, "variational step failed at t = %.9g s", t);
      break;
    }
    if (it->on_step && (rc = it->on_step(it->ud, it, t0, t)) != SS_OK) {
      if (rc != SS_EINTR || !(err && err->code == SS_EINTR))
        ss_error_set(err, rc, "stopped by the observer at t = %.9g s", t);
      break;
    }
    int hit = 0;
    if (flag == STEP_ROOT && (rc = on_roots(it, t, &hit, err))) break;
    sync_state(it, t);
    if (!it->radau && it->c.pol.creep_every > 0 && (rc = creep_policy(it, err))) break;
    if (hit) {
      *why = SS_ADV_SECTION;
      break;
    }
    if (flag == STEP_TSTOP || t >= t_end) break;
    ss_stats now = it->closed;
    add_method_stats(it, &now);
    if ((double)now.steps >= p->maxsteps) {
      rc = ss_error_set(err, SS_ELIMIT,
                        "the run took maxsteps = %.0f steps and reached only t = %.9g s "
                        "(raise it with set maxsteps)",
                        p->maxsteps, t);
      break;
    }
    if ((stop && *stop) || t >= it->halt_at) {
      rc = ss_error_set(err, SS_EINTR, "interrupted at t = %.6g s; the result is partial", t);
      break;
    }
  }
  if (rc) sync_state(it, t);
  refresh_stats(it);
  return rc;
}

/* ---- Transients on the output grid ------------------------------------------ */

void ss_run_free(ss_run *run) {
  if (!run) return;
  free(run->t);
  free(run->y);
  free(run->mode);
  free(run->ev);
  ss_turns_free_all(run->turns, ss_series_count());
  free(run->sys);
  free(run);
}

size_t ss_run_index(const ss_run *run, double t) {
  if (run->n == 0) return 0;
  double k = floor((t - run->t[0]) / run->p.dt + 0.5);
  if (k < 0) k = 0;
  if (k > (double)(run->n - 1)) k = (double)(run->n - 1);
  /* the grid's last point is the run's end, closer than dt to the one
   * before it (run 1 with dt = 1000: points 0 and 1): the nearest point */
  size_t i = (size_t)k;
  while (i + 1 < run->n && fabs(run->t[i + 1] - t) < fabs(run->t[i] - t)) i++;
  while (i > 0 && fabs(run->t[i - 1] - t) < fabs(run->t[i] - t)) i--;
  return i;
}

static void store_point(ss_run *run, double t, const double *y, const int *mode) {
  size_t k = run->n++, ny = ss_run_stride(run), nc = ss_run_contacts(run);
  run->t[k] = t;
  memcpy(run->y + k * ny, y, sizeof(double) * ny);
  for (size_t w = 0; w < nc; w++) run->mode[nc * k + w] = (signed char)mode[w];
}

size_t ss_run_stride(const ss_run *run) { return run->sys ? (size_t)run->sys->dim : SS_NY; }
size_t ss_run_contacts(const ss_run *run) { return run->sys ? (size_t)run->sys->nc : 2; }

/* The output grid of a run of `duration` from t0: points k dt, the last one
 * the end itself (a grid point within 1e-9 dt of the end is the end).  Grid
 * times are the decimal k dt rounded once, so that they read as the user
 * wrote them: dt the decimal m / 10^d (0.3 = 3 / 10), time k m / 10^d
 * (9 / 10 = 0.9, not 3 * 0.3 = 0.8999999999999999; 3 / 10 = 0.3, not
 * 3 * 0.1 = 0.30000000000000004); k dt for a dt that is no short decimal. */
typedef struct grid {
  double t0, dt, duration, num, den; /* dt = num / den exactly, den = 10^d; den 0: none */
  size_t npts, next;
} grid;

static void grid_init(grid *g, double t0, double dt, double duration) {
  double kmax = floor(duration / dt * (1 + 1e-12));
  int extra = duration - kmax * dt > 1e-9 * dt;
  g->t0 = t0;
  g->dt = dt;
  g->duration = duration;
  g->npts = (size_t)kmax + 1 + (size_t)extra;
  g->num = g->den = 0;
  double den = 1;
  for (int d = 0; d <= 15; d++, den *= 10) {
    double m = nearbyint(dt * den);
    if (m >= 1 && m < 0x1p53 && m / den == dt) {
      g->num = m, g->den = den;
      break;
    }
  }
  g->next = 1;
}

static double grid_time(const grid *g, size_t k) {
  if (k + 1 == g->npts) return g->t0 + g->duration;
  double km = (double)k * g->num; /* exact below 2^53 */
  double off = g->den > 0 && km < 0x1p53 ? km / g->den : (double)k * g->dt;
  return g->t0 + off;
}

typedef struct emit_ctx {
  ss_run *run;
  grid g;
  const int *mode; /* the integrator's modes during the step */
  ss_progress_fn progress; /* may be NULL */
  void *user;
  double t_start, span, t_next; /* progress: the run's start and span, the next report's time */
  unsigned steps;               /* steps since the last report */
  int record;      /* the turning points recorded (turns) */
  ssi_turns turns; /* the series' turning points on the dense output */
  ssi_lin *lin;    /* or one affine series of a description's run (may be NULL) */
} emit_ctx;

static size_t run_parts(const emit_ctx *e, double t) {
  double f = (t - e->t_start) / e->span;
  return f <= 0 ? 0 : f >= 1 ? SS_RUN_PARTS : (size_t)(f * SS_RUN_PARTS);
}

static int emit_event(void *ud, const ss_event *ev, const double *yb, const double *ya,
                      const int *mb, const int *ma) {
  emit_ctx *e = ud;
  if (e->lin) return ssi_lin_event(e->lin, ev->t, yb, ya);
  if (!e->record) return SS_OK; /* none asked, or a description's run */
  return ssi_turns_event(&e->turns, ev->t, yb, ya, mb, ma);
}

static int emit_step(void *ud, const ss_integrator *it, double t0, double t1) {
  emit_ctx *e = ud;
  double y[SS_SYS_NY_MAX];
  int rc = e->record ? ssi_turns_step(&e->turns, it, t0, t1, it->c.mode)
           : e->lin  ? ssi_lin_step(e->lin, it, t0, t1)
                     : SS_OK;
  if (rc) return rc;
  while (e->g.next < e->g.npts) {
    double tk = grid_time(&e->g, e->g.next);
    if (tk > t1) break;
    if (ss_integrator_dky(it, tk, 0, y)) return SS_ESOLVER;
    store_point(e->run, tk, y, it->c.mode);
    e->g.next++;
  }
  if (e->progress && (t1 >= e->t_next || ++e->steps >= 256)) {
    e->progress(e->user, run_parts(e, t1), SS_RUN_PARTS);
    e->t_next = t1 + 1e-3 * e->span;
    e->steps = 0;
  }
  return SS_OK;
}

static int simulate_core(const ss_params *p, ss_system *sys, const ss_sys_state *start,
                         double duration, double halt_at, const volatile sig_atomic_t *stop,
                         ss_progress_fn progress, void *user, int record, ssi_lin *lin,
                         ss_run **out, ss_error *err);

/* A paper's transient: its system built once for the run (the turning
 * points recorded while it runs when record is 1). */
static int simulate_from(const ss_params *p, const ss_sim_state *start, double duration,
                         double halt_at, const volatile sig_atomic_t *stop,
                         ss_progress_fn progress, void *user, int record, ss_run **out,
                         ss_error *err) {
  *out = NULL;
  ss_system *sys;
  ss_sys_state g;
  int rc = paper_system(p, &sys, err);
  if (rc) return rc;
  from_paper_state(start, &g);
  return simulate_core(p, sys, &g, duration, halt_at, stop, progress, user, record, NULL, out,
                       err);
}

int ss_simulate_from(const ss_params *p, const ss_sim_state *start, double duration,
                     const volatile sig_atomic_t *stop, ss_run **out, ss_error *err) {
  return simulate_from(p, start, duration, INFINITY, stop, NULL, NULL, 0, out, err);
}

int ss_simulate_progress(const ss_params *p, const ss_sim_state *start, double duration,
                         const volatile sig_atomic_t *stop, ss_progress_fn progress,
                         void *user, ss_run **out, ss_error *err) {
  return simulate_from(p, start, duration, INFINITY, stop, progress, user, 0, out, err);
}

int ss_simulate_recorded(const ss_params *p, const ss_sim_state *start, double duration,
                         const volatile sig_atomic_t *stop, ss_progress_fn progress,
                         void *user, ss_run **out, ss_error *err) {
  *out = NULL;
  ss_sim_state st;
  if (!start) {
    int rc = ss_params_check(p, err);
    if (rc) return rc;
    ss_sim_state_initial(p, &st);
    start = &st;
  }
  return simulate_from(p, start, duration, INFINITY, stop, progress, user, 1, out, err);
}

/* The record of a run made without one: the same run again from its start
 * (parameters, start state, duration and halt as it ran, no stop flag),
 * with the recorder on.  The integration does not depend on the recorder,
 * so the second run takes the same steps; checked by its counters, events
 * and end. */
const ss_turns *ss_run_turns(const ss_run *run) {
  if (!run) return NULL;
  if (run->turns || run->turns_tried || !run->replay || run->sys) return run->turns;
  ss_run *mut = (ss_run *)run; /* the record is a cache: the run's results do not change */
  mut->turns_tried = 1;
  ss_system *sys;
  ss_run *again = NULL;
  ss_error e;
  if (paper_system(&run->p, &sys, &e)) return NULL;
  simulate_core(&run->p, sys, &run->sys_start, run->span, run->halt, NULL, NULL, NULL, 1, NULL,
                &again, &e);
  if (again && again->st.steps == run->st.steps && again->nev == run->nev &&
      again->t_reached == run->t_reached && again->n == run->n &&
      memcmp(again->y_final, run->y_final, sizeof run->y_final) == 0) {
    mut->turns = again->turns;
    again->turns = NULL;
  }
  ss_run_free(again);
  return run->turns;
}

/* A description's run again from its start, with lr recording (sim_turns.h). */
int ssi_run_again_lin(const ss_run *run, ssi_lin *lr, ss_error *err) {
  ss_system *own;
  int rc = copy_system(run->sys, &own, err);
  if (rc) return rc;
  ss_run *again = NULL;
  ss_error e = {0, ""};
  rc = simulate_core(&run->p, own, &run->sys_start, run->span, run->halt, NULL, NULL, NULL, 0, lr,
                     &again, &e);
  int same = again && again->st.steps == run->st.steps && again->nev == run->nev &&
             again->t_reached == run->t_reached && again->n == run->n &&
             memcmp(again->sys_end.y, run->sys_end.y, sizeof run->sys_end.y) == 0;
  ss_run_free(again);
  if (rc == SS_ENOMEM || lr->nomem) return ss_error_set(err, SS_ENOMEM, "out of memory for the turning points");
  if (!same)
    return ss_error_set(err, SS_ESOLVER, "the run could not be repeated step for step for its "
                        "turning points%s%s", *e.msg ? ": " : "", e.msg);
  return SS_OK;
}

/* The transient of sys (taken over: a paper's run keeps the layout of
 * model.h and frees it, a description's run keeps it as run->sys). */
static int simulate_core(const ss_params *p, ss_system *sys, const ss_sys_state *start,
                         double duration, double halt_at, const volatile sig_atomic_t *stop,
                         ss_progress_fn progress, void *user, int record, ssi_lin *lin,
                         ss_run **out, ss_error *err) {
  *out = NULL;
  int rc = ss_params_check(p, err);
  if (rc) {
    free(sys);
    return rc;
  }
  char b1[32], b2[32];
  if (!(duration > 0) || !isfinite(duration)) {
    free(sys);
    return ss_error_set(err, SS_EINVAL, "end time %s s: expected a positive number of seconds",
                        ss_format_double(duration, b1, sizeof b1));
  }
  emit_ctx e = {0};
  e.progress = progress, e.user = user, e.lin = lin;
  e.t_start = start->t, e.span = duration, e.t_next = start->t;
  grid_init(&e.g, start->t, p->dt, duration);
  if ((double)e.g.npts > p->maxpoints) {
    free(sys);
    return ss_error_set(err, SS_ELIMIT,
                        "a run to %s s with dt = %s s needs %zu output points; the limit is "
                        "maxpoints = %.0f (raise it with set maxpoints, or a larger dt)",
                        ss_format_double(duration, b1, sizeof b1),
                        ss_format_double(p->dt, b2, sizeof b2), e.g.npts, p->maxpoints);
  }
  ss_run *run = calloc(1, sizeof *run);
  ss_system *rsys = NULL;
  if (run && !sys->paper && !(rsys = malloc(sizeof *rsys))) {
    free(run);
    run = NULL;
  }
  if (!run) {
    free(sys);
    return ss_error_set(err, SS_ENOMEM, "out of memory");
  }
  if (rsys) *rsys = *sys;
  run->sys = rsys;
  run->p = *p;
  run->t_req = start->t + duration;
  size_t stride = ss_run_stride(run), nc = ss_run_contacts(run);
  run->t = malloc(sizeof(double) * e.g.npts);
  run->y = malloc(sizeof(double) * stride * e.g.npts);
  run->mode = malloc(nc * e.g.npts);
  if (!run->t || !run->y || !run->mode) {
    ss_run_free(run);
    free(sys);
    return ss_error_set(err, SS_ENOMEM, "out of memory for %zu output points", e.g.npts);
  }
  e.record = record && !rsys; /* no turning points on a description yet */
  run->span = duration;
  run->replay = !rsys;
  if (!rsys) memcpy(run->y0, start->y, sizeof run->y0);
  if (e.record) {
    if ((rc = ssi_turns_init(&e.turns, &run->p, run->y0, err))) {
      ss_run_free(run);
      free(sys);
      return rc;
    }
  }
  memcpy(run->sys_y0, start->y, sizeof run->sys_y0);
  ss_integrator *it = NULL;
  rc = transient_new(p, sys, start, 0, &it, err);
  if (rc) {
    if (e.record) ssi_turns_free(&e.turns);
    ss_run_free(run);
    return rc;
  }
  if (!rsys) to_paper_state(start, &run->start);
  run->sys_start = *start;
  store_point(run, start->t, start->y, start->mode);
  e.run = run;
  ss_integrator_set_observer(it, emit_step, emit_event, &e);
  it->halt_at = halt_at;
  int why;
  rc = ss_integrator_advance(it, run->t_req, NULL, stop, &why, err);
  if (progress) progress(user, run_parts(&e, it->gs.t), SS_RUN_PARTS);
  if (e.record) run->turns = ssi_turns_take(&e.turns), run->turns_tried = 1;
  run->st = it->total;
  run->ev = it->ev;
  run->nev = it->nev;
  it->ev = NULL;
  const ss_sys_state *gs = &it->gs;
  run->sys_end = *gs;
  run->t_reached = gs->t;
  if (!rsys) {
    run->end = it->st;
    memcpy(run->y_final, it->st.y, sizeof run->y_final);
    run->mode_final[0] = it->st.mode[0];
    run->mode_final[1] = it->st.mode[1];
  }
  ss_integrator_free(it);
  /* where a replay halts: the step the stop flag ended it after */
  run->halt = rc == SS_EINTR && run->t_reached < halt_at ? run->t_reached : halt_at;
  if (rc == SS_EINTR) run->partial = 1;
  if (rc != SS_OK && rc != SS_ENOMEM && run->n > 0) run->partial = 1;
  if (rc == SS_OK || run->partial) {
    *out = run;
  } else {
    ss_run_free(run);
  }
  return rc;
}

int ss_sys_simulate(const ss_system *sys, const ss_params *p, const ss_sys_state *start,
                    double duration, const volatile sig_atomic_t *stop, ss_progress_fn progress,
                    void *user, ss_run **out, ss_error *err) {
  *out = NULL;
  ss_system *own;
  ss_sys_state st;
  int rc = copy_system(sys, &own, err);
  if (rc) return rc;
  if (!start) {
    ss_sys_initial_state(sys, &st);
    start = &st;
  }
  return simulate_core(p, own, start, duration, INFINITY, stop, progress, user, 0, NULL, out,
                       err);
}

int ss_simulate(const ss_params *p, double tend, const volatile sig_atomic_t *stop,
                ss_run **out, ss_error *err) {
  *out = NULL;
  int rc = ss_params_check(p, err);
  if (rc) return rc;
  ss_sim_state st;
  ss_sim_state_initial(p, &st);
  return ss_simulate_from(p, &st, tend, stop, out, err);
}

int ss_simulate_until(const ss_params *p, double tend, double t_halt,
                      const volatile sig_atomic_t *stop, ss_run **out, ss_error *err) {
  *out = NULL;
  int rc = ss_params_check(p, err);
  if (rc) return rc;
  char b1[32], b2[32];
  if (!(t_halt > 0) || !(t_halt < tend))
    return ss_error_set(err, SS_EINVAL, "stop time %s s: expected a time after 0 and before the "
                        "end %s s", ss_format_double(t_halt, b1, sizeof b1),
                        ss_format_double(tend, b2, sizeof b2));
  ss_sim_state st;
  ss_sim_state_initial(p, &st);
  rc = simulate_from(p, &st, tend, t_halt, stop, NULL, NULL, 0, out, err);
  if (rc == SS_EINTR && !(stop && *stop) && *out && (*out)->t_reached >= t_halt) rc = SS_OK;
  return rc;
}
