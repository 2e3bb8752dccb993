/* Radau IIA, three stages, order 5 (sim_radau.h).  Hairer and Wanner, Solving
 * Ordinary Differential Equations II, section IV.8, for the method, its
 * error estimate and its step control. */
#include "sim_radau.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim_lu.h"

#define S6 2.44948974278317809819728407470589139
static const double C[3] = {(4 - S6) / 10, (4 + S6) / 10, 1};
static const double A[3][3] = {{(88 - 7 * S6) / 360, (296 - 169 * S6) / 1800, (-2 + 3 * S6) / 225},
                               {(296 + 169 * S6) / 1800, (88 + 7 * S6) / 360, (-2 - 3 * S6) / 225},
                               {(16 - S6) / 36, (16 + S6) / 36, 1.0 / 9}};
/* The embedded estimate's weights e_i / gamma0, and 1 / gamma0 (the real
 * eigenvalue of A^-1: 30 / (6 + 81^(1/3) - 9^(1/3))). */
static const double DD[3] = {-(13 + 7 * S6) / 3, (-13 + 7 * S6) / 3, -1.0 / 3};
#define U1 3.63783425274449573220841851357777579
/* Newton: most iterations; a contraction this close to 1 diverges. */
#define MAX_ITERS 7
#define DIVERGING 0.99
/* Step control: the change of a step's size is within [1/8, 5] of it. */
#define QUOT_MIN 0.125
#define SAFE 0.9 /* the controller's safety factor */
#define QUOT_MAX 5.0
/* Newton's contraction above which the smooth field's Jacobian is renewed. */
#define JAC_KEEP 0.01
/* After Newton failed, the steps may grow by this factor a step until the
 * controller's own choice is reached again (without the cap the controller
 * grows the step back into the failure: at M0 17000, 28% of the attempts
 * failed in Newton, 15% with it). */
#define HCAP_RELAX 1.6
/* Newton's tolerance: this times sqrt(rtol), at most 0.03 (RADAU5's default
 * is 1 times; 10 takes 8% less time at M0 17000, same accuracy: doc/benchmarks.md section 6). */
#define FNEWT_FACTOR 10
/* RADAU5's Newton tolerance is kept within [FNEWT_EPS uround / rtol,
 * FNEWT_MAX] (RADAU5's values). */
#define FNEWT_EPS 10
#define FNEWT_MAX 0.03
/* RADAU5: at each Newton solve the last contraction factor is taken to this
 * power (faccon = max(faccon, uround)^0.8) for the first iteration's test. */
#define FACCON_EXP 0.8
/* RADAU5: after a diverging Newton (its "unexpected step rejection") the
 * step is halved; after one that would not converge in time the step is
 * cut by NEWT_SAFE qnewt^(-1 / (NEWT_EXP_BASE + iterations left)), qnewt the
 * predicted last change over the tolerance clamped to [QNEWT_MIN, QNEWT_MAX]
 * (RADAU5's values). */
#define NEWT_HALVE 0.5
#define NEWT_SAFE 0.8
#define NEWT_EXP_BASE 4
#define QNEWT_MIN 1e-4
#define QNEWT_MAX 20
/* RADAU5's step control: the error is floored at ERR_MIN, enters as
 * err^ERR_EXP (1 / (3 + 1), the embedded estimate being of order 3), a
 * rejected first step is cut to 1 / FIRST_CUT, and Gustafsson's controller
 * takes the last accepted error floored at ERRACC_MIN (RADAU5's values). */
#define ERR_MIN 1e-10
#define ERR_EXP 0.25
#define FIRST_CUT 10
#define ERRACC_MIN 1e-2
/* RADAU5: a step that ends within 1e-4 of itself before the stop time is
 * stretched to it. */
#define TSTOP_STRETCH 1.0001
/* The time's resolution, TIME_RES eps (|t| + |h|) (CVODE's), and the
 * smallest step, H_MIN_EPS eps max(1, |t|) (ours: a step this short moves t
 * by a few units in its last place only; RADAU5 stops at 10 eps |t|). */
#define TIME_RES 100
#define H_MIN_EPS 16
/* A root function's slope near its root: a difference over this fraction
 * of the step (at least the time's resolution). */
#define SLOPE_DT 1e-6
/* A secant correction moves the root's time back by at most this fraction
 * of the way to the step's start (the re-step stays a step of the same
 * polynomial's range). */
#define SECANT_BACK 0.5
/* The work arrays start on their own cache lines (bytes). */
#define ALIGN 64
/* The first step tried (s); later ones come from the controller. */
#define H_START 1e-6
/* Secant iterations of a root's re-step, and the root time's tolerance in
 * units of the time's resolution (100 eps (|t| + |h|), CVODE's). */
#define ROOT_RESTEPS 5
#define ROOT_TOL 10
/* A re-step whose secant correction is below this fraction of the step is
 * close enough to be the event's state when the iterations run out. */
#define ROOT_KEEP 1e-6

/* Lagrange basis of the collocation polynomial on 0, c1, c2, 1 that
 * vanishes at 0, and its derivative (per unit of theta). */
static void basis(double x, double L[3], double dL[3]) {
  for (int a = 0; a < 3; a++) {
    double p = C[(a + 1) % 3], q = C[(a + 2) % 3], d = C[a] * (C[a] - p) * (C[a] - q);
    L[a] = x * (x - p) * (x - q) / d;
    if (dL) dL[a] = ((x - p) * (x - q) + x * (x - q) + x * (x - p)) / d;
  }
}

/* A = V diag(l0, l1, conj l1) V^-1: one real eigenvalue (1 / U1) and a
 * complex pair, from the trace and the determinant; the eigenvectors as
 * cross products of two rows of A - l I. */
static void eigen(double complex lam[2], double complex V[3][3], double complex Vi[3][3]) {
  double tr = A[0][0] + A[1][1] + A[2][2];
  double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
               A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
               A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
  double l0 = 1 / U1, re = 0.5 * (tr - l0);
  lam[0] = l0;
  lam[1] = re + _Complex_I * sqrt(det / l0 - re * re);
  double complex l[3] = {lam[0], lam[1], conj(lam[1])};
  for (int j = 0; j < 3; j++) {
    double complex a[2][3];
    for (int i = 0; i < 2; i++)
      for (int k = 0; k < 3; k++) a[i][k] = A[i][k] - (i == k ? l[j] : 0);
    V[0][j] = a[0][1] * a[1][2] - a[0][2] * a[1][1];
    V[1][j] = a[0][2] * a[1][0] - a[0][0] * a[1][2];
    V[2][j] = a[0][0] * a[1][1] - a[0][1] * a[1][0];
  }
  double complex d = V[0][0] * (V[1][1] * V[2][2] - V[1][2] * V[2][1]) -
                     V[0][1] * (V[1][0] * V[2][2] - V[1][2] * V[2][0]) +
                     V[0][2] * (V[1][0] * V[2][1] - V[1][1] * V[2][0]);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
      Vi[i][j] = (V[i1][j1] * V[i2][j2] - V[i1][j2] * V[i2][j1]) / d;
    }
}

static double ttol(const radau *r, double h) {
  return TIME_RES * DBL_EPSILON * (fabs(r->t) + fabs(h));
}

/* Newton's matrix with one Jacobian J for all stages, I - h A x J, in A's
 * eigenvectors: a real system (mu0 I - J) and a complex one (mu1 I - J),
 * mu = 1 / (h lam), each reduced to the unknowns (the positions' rows
 * th' = z eliminated as in shifted_solve); the complex one factored as its
 * real 2 nu x 2 nu form. */
typedef struct split_lu {
  double *mr, *mc; /* nu x nu, 2 nu x 2 nu */
  int *pr, *pc;
  double *x0, *xc; /* split_solve's right-hand sides (nu, 2 nu) */
  double mu0;
  double _Complex mu1;
} split_lu;

/* Newton's matrix, factored: split (one Jacobian for all stages) or the
 * stages' (3 nu x 3 nu). */
typedef struct newton_lu {
  int split;
  split_lu L;
  double *M;
  int *piv;
} newton_lu;

/* The scratch arrays, sized by the shape (radau_init): 3 x dim for the
 * stages, dim x dim for a Jacobian.  The entries of state arrays from ny on
 * are never written, so they stay 0 as the callbacks expect. */
struct radau_work {
  double *sc, *w, *Z, *F, *J; /* radau_step: scales, weights, increments, field, Jacobians */
  double *Y, *R;              /* newton: the stages, the residual (3 nu) */
  newton_lu N;
  double *f0, *v, *dz, *yy, *fy; /* estimate */
  double *sm, *sx;               /* shifted_solve: the reduced matrix, its right-hand side */
  int *spiv;
  double *ly, *lg;                  /* locate: the dense output's state, the roots there */
  double *ry0, *rZ, *yd, *g, *g1;   /* roots */
  double *rF, *rJ, *yt;             /* restep */
  double *by, *bZ, *bg;             /* roots: the re-step kept */
};

/* Carves n items of size bytes at *off from base (NULL: only counts). */
static void *take(char *base, size_t *off, size_t n, size_t size) {
  void *p = base ? base + *off : NULL;
  *off += (n * size + ALIGN - 1) & ~(size_t)(ALIGN - 1);
  return p;
}

/* The arrays of r and its scratch in one block at base (NULL: the size). */
static size_t layout(radau *r, char *base) {
  struct radau_work dummy;
  size_t off = 0;
  struct radau_work *w = take(base, &off, 1, sizeof *w);
  if (!w) w = &dummy;
  const size_t ny = (size_t)r->ny, dim = (size_t)r->dim, nu = (size_t)r->nu,
               nr = (size_t)r->maxroot, dd = dim * dim;
#define DBL(n) take(base, &off, (n), sizeof(double))
#define INT(n) take(base, &off, (n), sizeof(int))
  r->wk = w;
  r->u = INT(ny), r->p = INT(ny), r->q = INT(ny);
  r->live = INT(ny);
  r->atol = DBL(ny), r->y = DBL(dim), r->y0 = DBL(dim), r->Z = DBL(3 * dim), r->J0 = DBL(dd);
  r->dir = INT(nr), r->found = INT(nr), r->g0 = DBL(nr), r->resid = DBL(nr);
  w->sc = DBL(dim), w->w = DBL(dim), w->Z = DBL(3 * dim), w->F = DBL(3 * dim),
  w->J = DBL(3 * dd);
  w->Y = DBL(3 * dim), w->R = DBL(3 * nu);
  w->N.L.mr = DBL(nu * nu), w->N.L.mc = DBL((2 * nu) * (2 * nu)), w->N.L.pr = INT(nu),
  w->N.L.pc = INT(2 * nu), w->N.L.x0 = DBL(nu), w->N.L.xc = DBL(2 * nu);
  w->N.M = DBL((3 * nu) * (3 * nu)), w->N.piv = INT(3 * nu);
  w->f0 = DBL(dim), w->v = DBL(dim), w->dz = DBL(dim), w->yy = DBL(dim), w->fy = DBL(dim);
  w->sm = DBL(nu * nu), w->sx = DBL(nu), w->spiv = INT(nu);
  w->ly = DBL(dim), w->lg = DBL(nr);
  w->ry0 = DBL(dim), w->rZ = DBL(3 * dim), w->yd = DBL(dim), w->g = DBL(nr), w->g1 = DBL(nr);
  w->rF = DBL(3 * dim), w->rJ = DBL(3 * dd), w->yt = DBL(dim);
  w->by = DBL(dim), w->bZ = DBL(3 * dim), w->bg = DBL(nr);
#undef DBL
#undef INT
  return off;
}

/* Every state exactly once among the unknowns, positions and quadratures. */
static int shape_ok(const radau_shape *s) {
  if (s->ny < 1 || s->dim < s->ny || s->nu < 1 || s->np < 0 || s->np > s->nu || s->nq < 0 ||
      s->np + s->nu + s->nq != s->ny || s->maxroot < 0 || !s->u || (s->np && !s->p) ||
      (s->nq && !s->q))
    return 0;
  char *seen = calloc((size_t)s->ny, 1);
  if (!seen) return 0;
  const int *maps[3] = {s->u, s->p, s->q}, counts[3] = {s->nu, s->np, s->nq};
  int ok = 1;
  for (int m = 0; m < 3 && ok; m++)
    for (int k = 0; k < counts[m] && ok; k++) {
      int i = maps[m][k];
      ok = i >= 0 && i < s->ny && !seen[i];
      if (ok) seen[i] = 1;
    }
  free(seen);
  return ok;
}

int radau_init(radau *r, const radau_sys *sys, const radau_shape *shape, double rtol,
               const double *atol, double hmax, double t0, const double *y0) {
  memset(r, 0, sizeof *r);
  if (!shape_ok(shape)) return RADAU_ESHAPE;
  r->ny = shape->ny, r->dim = shape->dim, r->nu = shape->nu, r->np = shape->np,
  r->nq = shape->nq, r->maxroot = shape->maxroot;
  char *base = calloc(1, layout(r, NULL));
  if (!base) {
    memset(r, 0, sizeof *r);
    return RADAU_ENOMEM;
  }
  layout(r, base);
  r->mem = base;
  memcpy(r->u, shape->u, sizeof(int) * (size_t)r->nu);
  if (r->np) memcpy(r->p, shape->p, sizeof(int) * (size_t)r->np);
  if (r->nq) memcpy(r->q, shape->q, sizeof(int) * (size_t)r->nq);
  for (int i = 0, k = 0; i < r->ny; i++) { /* the states not quadratures, in order */
    int quad = 0;
    for (int m = 0; m < r->nq; m++) quad |= r->q[m] == i;
    if (!quad) r->live[k++] = i;
  }
  r->sys = *sys;
  r->rtol = rtol;
  memcpy(r->atol, atol, sizeof(double) * (size_t)r->ny);
  r->hmax = hmax;
  r->h = H_START;
  r->tstop = NAN;
  r->root_t = NAN;
  for (int k = 0; k < r->maxroot; k++) r->resid[k] = -1;
  eigen(r->lam, r->V, r->Vi);
  radau_restart(r, t0, y0);
  return 0;
}

void radau_free(radau *r) {
  free(r->mem);
  memset(r, 0, sizeof *r);
}

void radau_restart(radau *r, double t, const double *y) {
  r->t = t;
  if (y != r->y) memcpy(r->y, y, sizeof(double) * (size_t)r->ny);
  r->fresh = 1;
  r->have_step = 0;
  r->faccon = 1;
  if (t != r->root_t) r->root_t = NAN; /* a restart elsewhere: no root here */
  r->jac_ok = 0;
  r->hcap = INFINITY;
}

int radau_set_roots(radau *r, int nroot, const int *dir) {
  if (nroot < 0 || nroot > r->maxroot) return RADAU_ESHAPE;
  int at_root = r->t == r->root_t;
  r->nroot = nroot;
  if (nroot) memcpy(r->dir, dir, sizeof(int) * (size_t)nroot);
  if (r->maxroot) memset(r->found, 0, sizeof(int) * (size_t)r->maxroot);
  if (nroot) {
    r->sys.g(r->sys.ud, r->y, r->g0);
    r->st.gevals++;
  }
  /* right after a root: one found there (the same function, unless the set
   * changed) whose value is still its residual is at its zero */
  for (int k = 0; k < nroot && at_root; k++)
    if (r->resid[k] >= 0 && fabs(r->g0[k]) <= 2 * r->resid[k]) r->g0[k] = 0;
  return 0;
}

void radau_dky(const radau *r, double t, int k, double *y) {
  const int ny = r->ny, dim = r->dim;
  if (!r->have_step) {
    for (int i = 0; i < ny; i++) y[i] = k ? 0 : r->y[i];
    return;
  }
  double L[3], dL[3];
  basis((t - r->t0) / r->hl, L, dL);
  const double *Z0 = r->Z, *Z1 = r->Z + dim, *Z2 = r->Z + 2 * dim;
  const double c0 = k ? dL[0] / r->hl : L[0], c1 = k ? dL[1] / r->hl : L[1],
               c2 = k ? dL[2] / r->hl : L[2];
  for (int i = 0; i < ny; i++) {
    double v = 0;
    v += c0 * Z0[i];
    v += c1 * Z1[i];
    v += c2 * Z2[i];
    y[i] = k ? v : r->y0[i] + v;
  }
}

/* The stages from the unknowns' increments in Z: the positions' by th' = z
 * (their increments written into Z too), the quadratures left at y's (they
 * enter no field). */
static void stages(const radau *r, const double *y, double h, double *Z, double *Y) {
  const int dim = r->dim, np = r->np, nu = r->nu, *u = r->u, *p = r->p;
  const double *Z0 = Z, *Z1 = Z + dim, *Z2 = Z + 2 * dim;
  for (int a = 0; a < 3; a++) {
    double *Ya = Y + a * dim, *Za = Z + a * dim;
    const double a0 = A[a][0], a1 = A[a][1], a2 = A[a][2];
    memcpy(Ya, y, sizeof(double) * (size_t)r->ny);
    for (int m = 0; m < np; m++) {
      int i = p[m], j = u[m];
      double acc = 0;
      acc += a0 * (y[j] + Z0[j]);
      acc += a1 * (y[j] + Z1[j]);
      acc += a2 * (y[j] + Z2[j]);
      Za[i] = h * acc;
      Ya[i] += Za[i];
    }
    for (int k = 0; k < nu; k++) Ya[u[k]] += Za[u[k]];
  }
}

static double wrms_unknowns(const radau *r, const double *dz, const double *w) {
  const int nu = r->nu, *u = r->u;
  double s = 0;
  for (int a = 0; a < 3; a++)
    for (int k = 0; k < nu; k++) {
      double q = dz[a * nu + k] * w[u[k]];
      s += q * q;
    }
  return sqrt(s / (3 * nu));
}

/* The unknowns' block of fac I - J with the positions' rows th' = z
 * eliminated: fac I - J_uu - J_u,th / fac (nu x nu, row-major). */
static void reduced_matrix(const radau *r, const double *J, double fac, double *M) {
  const int nu = r->nu, np = r->np, dim = r->dim, *u = r->u, *p = r->p;
  for (int k = 0; k < nu; k++) {
    const double *Ji = J + u[k] * dim;
    for (int l = 0; l < nu; l++)
      M[k * nu + l] = (k == l ? fac : 0) - Ji[u[l]] - (l < np ? Ji[p[l]] / fac : 0);
  }
}

static int split_setup(const radau *r, const double *J, double h, split_lu *L) {
  const int nu = r->nu, n2 = 2 * nu, np = r->np, dim = r->dim, *u = r->u, *p = r->p;
  L->mu0 = 1 / (h * creal(r->lam[0]));
  L->mu1 = 1 / (h * r->lam[1]);
  reduced_matrix(r, J, L->mu0, L->mr);
  double *mc = L->mc;
  for (int k = 0; k < nu; k++) {
    const double *Ji = J + u[k] * dim;
    for (int l = 0; l < nu; l++) {
      double jj = Ji[u[l]], jt = l < np ? Ji[p[l]] : 0;
      double complex m = (k == l ? L->mu1 : 0) - jj - jt / L->mu1;
      mc[k * n2 + l] = creal(m), mc[k * n2 + nu + l] = -cimag(m);
      mc[(nu + k) * n2 + l] = cimag(m), mc[(nu + k) * n2 + nu + l] = creal(m);
    }
  }
  return ss_lu_factor(L->mr, nu, L->pr) || ss_lu_factor(L->mc, n2, L->pc);
}

/* The Newton step of the residuals R (3 nu, stage by stage), in place. */
static void split_solve(const radau *r, const split_lu *L, double *R) {
  const int nu = r->nu;
  double *x0 = L->x0, *xc = L->xc;
  for (int k = 0; k < nu; k++) {
    double complex b0 = 0, b1 = 0;
    for (int a = 0; a < 3; a++) b0 += r->Vi[0][a] * R[a * nu + k], b1 += r->Vi[1][a] * R[a * nu + k];
    x0[k] = L->mu0 * creal(b0);
    b1 *= L->mu1;
    xc[k] = creal(b1), xc[nu + k] = cimag(b1);
  }
  ss_lu_solve(L->mr, nu, L->pr, x0);
  ss_lu_solve(L->mc, 2 * nu, L->pc, xc);
  for (int a = 0; a < 3; a++)
    for (int k = 0; k < nu; k++)
      R[a * nu + k] = creal(r->V[a][0]) * x0[k] + 2 * creal(r->V[a][1] * (xc[k] + _Complex_I * xc[nu + k]));
}

/* Newton's matrix (3 nu x 3 nu, row-major) with each stage's own Jacobian
 * (J + c dim^2): d/dZ_c of Z_a - h sum_b A_ab f(Y_b), the positions moving
 * with the rates (dY_th,b / dZ_z,c = h A_bc). */
static void stage_matrix(const radau *r, double h, const double *J, double *M) {
  const int nu = r->nu, n = 3 * nu, np = r->np, dim = r->dim, dd = dim * dim, *u = r->u,
            *p = r->p;
  for (int a = 0; a < 3; a++)
    for (int k = 0; k < nu; k++) {
      int i = u[k];
      for (int c = 0; c < 3; c++)
        for (int l = 0; l < nu; l++) {
          int j = u[l];
          double m = (a == c && k == l ? 1 : 0) - h * A[a][c] * J[c * dd + i * dim + j];
          if (l < np)
            for (int b = 0; b < 3; b++) m -= h * h * A[a][b] * A[b][c] * J[b * dd + i * dim + p[l]];
          M[(a * nu + k) * n + c * nu + l] = m;
        }
    }
}

/* sum_b A_ab F_b of entry i, the fields F_b of the three stages dim apart
 * (the residual's and the quadratures' sum, in this order). */
static inline double stage_sum(const double *F, int dim, int a, int i) {
  double acc = 0;
  acc += A[a][0] * F[i];
  acc += A[a][1] * F[dim + i];
  acc += A[a][2] * F[2 * dim + i];
  return acc;
}

/* The stage equations' residual in the unknowns, h sum_b A_ab F_b - Z_a. */
static void residual(const radau *r, double h, const double *Z, const double *F, double *R) {
  const int nu = r->nu, dim = r->dim, *u = r->u;
  for (int a = 0; a < 3; a++)
    for (int k = 0; k < nu; k++) R[a * nu + k] = h * stage_sum(F, dim, a, u[k]) - Z[a * dim + u[k]];
}

static int newton_setup(const radau *r, double h, const double *J, newton_lu *N) {
  if (N->split) return split_setup(r, J, h, &N->L);
  stage_matrix(r, h, J, N->M);
  return ss_lu_factor(N->M, 3 * r->nu, N->piv);
}

/* The residual R (3 nu) becomes Newton's correction, in place. */
static void newton_solve(const radau *r, const newton_lu *N, double *R) {
  if (N->split)
    split_solve(r, &N->L, R);
  else
    ss_lu_solve(N->M, 3 * r->nu, N->piv, R);
}

int radau_newton_correction(radau *r, const double *y, double h, double *Z, const double *J,
                            int split, double *dz) {
  const int dim = r->dim;
  double *Y = r->wk->Y, *F = r->wk->F;
  newton_lu *N = &r->wk->N;
  N->split = split;
  stages(r, y, h, Z, Y);
  for (int a = 0; a < 3; a++)
    if (r->sys.f(r->sys.ud, Y + a * dim, F + a * dim)) return RADAU_EREFUSED;
  residual(r, h, Z, F, dz);
  if (newton_setup(r, h, J, N)) return 1;
  newton_solve(r, N, dz);
  return 0;
}

/* Newton's Jacobians: the stages' own at the first iteration, or at every
 * iteration, or the one in J for all stages (not evaluated). */
enum { JAC_STAGES, JAC_EVERY, JAC_GIVEN };

/* Newton on the stage equations Z_a = h sum_b A_ab f(Y_b) in the unknowns,
 * from the Z given (3 x dim); F (3 x dim) receives the field at the last
 * stages evaluated, J (3 x dim x dim) the stages' Jacobians (JAC_GIVEN: J is
 * the one for all stages, read only).  0: converged; 1: not (diverging or too
 * slow); RADAU_EREFUSED. */
static int newton(radau *r, const double *y, double h, const double *w, double *Z, double *F,
                  double *J, int jmode, int *iters) {
  const int nu = r->nu, dim = r->dim, dd = dim * dim, *u = r->u;
  const double fnewt =
      fmax(FNEWT_EPS * DBL_EPSILON / r->rtol, fmin(FNEWT_MAX, FNEWT_FACTOR * sqrt(r->rtol)));
  r->faccon = pow(fmax(r->faccon, DBL_EPSILON), FACCON_EXP);
  double *Y = r->wk->Y, *R = r->wk->R, prev = 0, theta = 0, thqold = 0;
  r->theta = 0;
  r->newt_fac = NEWT_HALVE;
  newton_lu *N = &r->wk->N;
  N->split = jmode == JAC_GIVEN;
  for (int it = 0; it < MAX_ITERS; it++) {
    *iters = it + 1;
    stages(r, y, h, Z, Y);
    int setup = it == 0 || jmode == JAC_EVERY, eval = setup && jmode != JAC_GIVEN;
    for (int a = 0; a < 3; a++) {
      if (r->sys.f(r->sys.ud, Y + a * dim, F + a * dim)) return RADAU_EREFUSED;
      if (eval) r->sys.jac(r->sys.ud, Y + a * dim, J + a * dd);
    }
    r->st.rhs += 3, r->st.iters++;
    if (eval) r->st.jac += 3;
    if (setup) r->st.setups++;
    if (setup && newton_setup(r, h, J, N)) return 1;
    residual(r, h, Z, F, R);
    newton_solve(r, N, R);
    for (int a = 0; a < 3; a++) {
      double *Za = Z + a * dim;
      const double *Ra = R + a * nu;
      for (int k = 0; k < nu; k++) Za[u[k]] += Ra[k];
    }
    double nd = wrms_unknowns(r, R, w);
    if (!isfinite(nd)) return 1;
    if (it >= 1 && it < MAX_ITERS - 1) { /* RADAU5's iteration newt = it + 1 */
      double thq = nd / prev;
      theta = it == 1 ? thq : sqrt(thq * thqold);
      thqold = thq;
      r->theta = theta;
      if (theta >= DIVERGING) return 1;
      r->faccon = theta / (1 - theta);
      /* give up early when the iterations left would not converge at this
       * contraction, with a step that they would */
      int left = MAX_ITERS - 2 - it;
      double dyth = r->faccon * nd * pow(theta, left) / fnewt;
      if (dyth >= 1) {
        r->newt_fac =
            NEWT_SAFE * pow(fmax(QNEWT_MIN, fmin(QNEWT_MAX, dyth)), -1.0 / (NEWT_EXP_BASE + left));
        return 1;
      }
    }
    prev = fmax(nd, DBL_EPSILON);
    /* RADAU5's test: the contraction of the last iterations (at the first,
     * the last step's) times the last change */
    if (r->faccon * nd <= fnewt) {
      stages(r, y, h, Z, Y); /* the positions' increments of the final rates */
      return 0;
    }
  }
  return 1;
}

/* The quadratures' increments: the method's quadrature of the last field. */
static void quadratures(const radau *r, double h, double *Z, const double *F) {
  const int dim = r->dim, nq = r->nq, *q = r->q;
  for (int a = 0; a < 3; a++)
    for (int k = 0; k < nq; k++) Z[a * dim + q[k]] = h * stage_sum(F, dim, a, q[k]);
}

/* The predictor: the last step's collocation polynomial, extrapolated. */
static void predict(const radau *r, double h, double *Z) {
  const int dim = r->dim, nu = r->nu, *u = r->u;
  memset(Z, 0, sizeof(double) * 3 * (size_t)dim);
  if (r->fresh || !r->have_step) return;
  for (int a = 0; a < 3; a++) {
    double L[3];
    basis((r->t + C[a] * h - r->t0) / r->hl, L, NULL);
    for (int k = 0; k < nu; k++) {
      int i = u[k];
      double v = r->y0[i] - r->y[i];
      for (int b = 0; b < 3; b++) v += L[b] * r->Z[b * dim + i];
      Z[a * dim + i] = v;
    }
  }
}

/* Solves (fac I - J) x = b in place by the system's shape: the positions'
 * rows are th' = z, the quadratures feed back into nothing, so only the
 * unknowns' block (nu x nu) is factored.  1 if it is singular. */
static int shifted_solve(const radau *r, const double *J, double fac, double *b) {
  const int nu = r->nu, np = r->np, nl = np + nu, dim = r->dim, *u = r->u, *p = r->p,
            *live = r->live;
  double *M = r->wk->sm, *x = r->wk->sx;
  int *piv = r->wk->spiv;
  for (int k = 0; k < nu; k++) {
    const double *Ji = J + u[k] * dim;
    double acc = b[u[k]];
    for (int m = 0; m < np; m++) acc += Ji[p[m]] * b[p[m]] / fac;
    x[k] = acc;
  }
  reduced_matrix(r, J, fac, M);
  if (ss_lu_factor(M, nu, piv)) return 1;
  ss_lu_solve(M, nu, piv, x);
  for (int k = 0; k < nu; k++) b[u[k]] = x[k];
  for (int m = 0; m < np; m++) b[p[m]] = (b[p[m]] + b[u[m]]) / fac;
  for (int k = 0; k < r->nq; k++) {
    int i = r->q[k];
    const double *Ji = J + i * dim;
    double acc = b[i];
    for (int l = 0; l < nl; l++) acc += Ji[live[l]] * b[live[l]];
    b[i] = acc / fac;
  }
  return 0;
}

static double wrms(const double *v, const double *w, int n) {
  double s = 0;
  for (int i = 0; i < n; i++) s += (v[i] * w[i]) * (v[i] * w[i]);
  return sqrt(s / n);
}

/* RADAU5's error estimate (I - h gamma0 J)^-1 (h gamma0 f0 + sum e_a Z_a),
 * refined through f at the estimate (stiff components) when asked; J is the
 * Jacobian at the first stage of the last Newton set-up (RADAU5 too takes
 * whatever Jacobian its Newton iteration holds). */
static int estimate(radau *r, double h, const double *Z, const double *J, const double *w,
                    int refine, double *err) {
  const int ny = r->ny, dim = r->dim;
  double *f0 = r->wk->f0, *v = r->wk->v, *dz = r->wk->dz;
  if (r->sys.f(r->sys.ud, r->y, f0)) return RADAU_EREFUSED;
  r->st.rhs++;
  for (int i = 0; i < ny; i++) {
    dz[i] = (DD[0] * Z[i] + DD[1] * Z[dim + i] + DD[2] * Z[2 * dim + i]) / h;
    v[i] = f0[i] + dz[i];
  }
  if (shifted_solve(r, J, U1 / h, v)) {
    *err = INFINITY;
    return 0;
  }
  *err = wrms(v, w, ny);
  if (*err >= 1 && refine) {
    double *yy = r->wk->yy, *fy = r->wk->fy;
    for (int i = 0; i < ny; i++) yy[i] = r->y[i] + v[i];
    if (r->sys.f(r->sys.ud, yy, fy)) return RADAU_EREFUSED;
    r->st.rhs++;
    for (int i = 0; i < ny; i++) v[i] = fy[i] + dz[i];
    if (shifted_solve(r, J, U1 / h, v)) {
      *err = INFINITY;
      return 0;
    }
    *err = wrms(v, w, ny);
  }
  return 0;
}

static int crossed(double g0, double g, int dir) {
  if (dir > 0) return g0 < 0 && g >= 0;
  if (dir < 0) return g0 > 0 && g <= 0;
  return (g0 < 0 && g >= 0) || (g0 > 0 && g <= 0);
}

/* Root k's first crossing in (a, b] on the dense output (Illinois). */
static double locate(const radau *r, int k, double a, double b, double gb) {
  double ga = r->g0[k], *y = r->wk->ly, *g = r->wk->lg;
  int side = 0;
  while (b - a > ttol(r, r->hl)) {
    double tm = b - gb * (b - a) / (gb - ga);
    if (!(tm > a && tm < b)) tm = 0.5 * (a + b);
    radau_dky(r, tm, 0, y);
    r->sys.g(r->sys.ud, y, g);
    if (crossed(r->g0[k], g[k], r->dir[k])) {
      b = tm, gb = g[k];
      if (side == -1) ga *= 0.5;
      side = -1;
    } else {
      a = tm, ga = g[k];
      if (side == 1) gb *= 0.5;
      side = 1;
    }
  }
  return b;
}

/* One step from (t0, y0) of size h, Newton from the current dense output:
 * the state at the root time.  0, 1 (Newton failed) or RADAU_EREFUSED. */
static int restep(radau *r, const double *y0, double h, const double *w, double *Z) {
  const int ny = r->ny, dim = r->dim;
  double *F = r->wk->rF, *J = r->wk->rJ, *yt = r->wk->yt;
  int iters;
  for (int a = 0; a < 3; a++) {
    radau_dky(r, r->t0 + C[a] * h, 0, yt);
    for (int i = 0; i < ny; i++) Z[a * dim + i] = yt[i] - y0[i];
  }
  int rc = newton(r, y0, h, w, Z, F, J, JAC_STAGES, &iters);
  if (rc == 1) rc = newton(r, y0, h, w, Z, F, J, JAC_EVERY, &iters);
  if (rc) return rc;
  quadratures(r, h, Z, F);
  r->st.root_steps++;
  return 0;
}

/* After an accepted step: the first root crossed in it, if any.  The step is
 * then taken again from its start to the root (secant iterations on the
 * re-stepped root function), and the last re-step Newton solved becomes the
 * last step; if Newton solved none, the dense output's state at its own
 * crossing.  The roots found keep their residuals at the state returned:
 * radau_set_roots takes a root function that small there as zero (inactive
 * until it moves away, as CVODE does), so that a re-step that lands a hair
 * before the crossing does not find the same crossing again. */
static int roots(radau *r, const double *w) {
  const int ny = r->ny, dim = r->dim, nroot = r->nroot;
  const size_t zsize = sizeof(double) * 3 * (size_t)dim, gsize = sizeof(double) * (size_t)nroot;
  struct radau_work *wk = r->wk;
  double *g1 = wk->g1, tr = INFINITY;
  int first = -1;
  r->sys.g(r->sys.ud, r->y, g1);
  r->st.gevals++;
  for (int k = 0; k < nroot; k++)
    if (crossed(r->g0[k], g1[k], r->dir[k])) {
      double tk = locate(r, k, r->t0, r->t, g1[k]);
      if (tk < tr) tr = tk, first = k;
    }
  if (first < 0) {
    memcpy(r->g0, g1, gsize);
    return 0;
  }
  double *y0 = wk->ry0, *Z = wk->rZ, *yd = wk->yd, *g = wk->g;
  memcpy(y0, r->y0, sizeof(double) * (size_t)dim);
  /* the root function's slope along the dense output near the root */
  double dt = fmax(ttol(r, r->hl), SLOPE_DT * r->hl), gp, gm;
  radau_dky(r, fmin(tr + dt, r->t), 0, yd);
  r->sys.g(r->sys.ud, yd, g), gp = g[first];
  radau_dky(r, fmax(tr - dt, r->t0), 0, yd);
  r->sys.g(r->sys.ud, yd, g), gm = g[first];
  double slope = (gp - gm) / (fmin(tr + dt, r->t) - fmax(tr - dt, r->t0));
  int have = 0; /* a re-step kept: at best_t, its state wk->by, increments bZ, roots bg */
  double best_t = 0;
  const double tol = ROOT_TOL * ttol(r, r->hl);
  double t = tr;
  for (int it = 0; it < ROOT_RESTEPS && isfinite(slope) && slope != 0; it++) {
    int rc = restep(r, y0, t - r->t0, w, Z);
    if (rc == RADAU_EREFUSED) return rc;
    if (rc) break;
    for (int i = 0; i < ny; i++) yd[i] = y0[i] + Z[2 * dim + i];
    r->sys.g(r->sys.ud, yd, g);
    r->st.gevals++;
    double tn = fmin(fmax(t - g[first] / slope, r->t0 + SECANT_BACK * (t - r->t0)), r->t);
    /* a re-step this close to the root is kept (even if the secant goes on) */
    have = fabs(tn - t) <= ROOT_KEEP * r->hl;
    if (have) {
      best_t = t;
      memcpy(wk->by, yd, sizeof(double) * (size_t)dim);
      memcpy(wk->bZ, Z, zsize);
      memcpy(wk->bg, g, gsize);
    }
    if (fabs(tn - t) <= tol) break;
    t = tn;
    tr = tn; /* the latest estimate, for the dense output's state */
  }
  if (have) {
    tr = best_t;
    r->hl = tr - r->t0;
    memcpy(r->Z, wk->bZ, zsize);
    memcpy(r->y, wk->by, sizeof(double) * (size_t)ny);
    memcpy(g, wk->bg, gsize);
  } else {
    radau_dky(r, tr, 0, r->y);
    r->sys.g(r->sys.ud, r->y, g);
    r->st.gevals++;
  }
  r->t = tr;
  for (int k = 0; k < nroot; k++) {
    r->found[k] = k == first || crossed(r->g0[k], g[k], r->dir[k]);
    r->resid[k] = r->found[k] ? fabs(g[k]) : -1;
  }
  r->root_t = tr;
  return 1;
}

int radau_step(radau *r) {
  const int ny = r->ny;
  struct radau_work *wk = r->wk;
  double *sc = wk->sc, *w = wk->w, *Z = wk->Z, *F = wk->F;
  int rejected = 0;
  for (;;) {
    double h = r->h;
    if (r->hmax > 0) h = fmin(h, r->hmax);
    int last = 0;
    if (!isnan(r->tstop)) {
      if (r->tstop - r->t <= ttol(r, h)) { /* there already, within the time's resolution */
        r->t = r->tstop;
        return RADAU_TSTOP;
      }
      if (r->t + TSTOP_STRETCH * h >= r->tstop) { /* a step that nearly gets there does */
        h = r->tstop - r->t;
        last = 1;
      }
    }
    if (!(h > H_MIN_EPS * DBL_EPSILON * fmax(1, fabs(r->t)))) return RADAU_EFAIL;
    r->sys.scale(r->sys.ud, r->y, sc);
    for (int i = 0; i < ny; i++) w[i] = 1 / (r->rtol * sc[i] + r->atol[i]);
    predict(r, h, Z);
    /* Where the field is smooth one Jacobian, kept while Newton contracts
     * fast; where it is rough the stages' own */
    int smooth = !r->sys.creeps(r->sys.ud, r->y), iters = 0, rc;
    double *J = smooth ? r->J0 : wk->J; /* the one the estimate takes: J's first */
    if (smooth) {
      if (!r->jac_ok || r->theta > JAC_KEEP) {
        r->sys.jac(r->sys.ud, r->y, r->J0);
        r->st.jac++;
        r->jac_ok = 1;
      }
      rc = newton(r, r->y, h, w, Z, F, J, JAC_GIVEN, &iters);
      if (rc == 1) r->jac_ok = 0;
    } else {
      rc = newton(r, r->y, h, w, Z, F, J, JAC_STAGES, &iters);
    }
    if (rc == RADAU_EREFUSED) return rc;
    if (rc) {
      r->st.newton_fails++;
      r->jac_ok = 0;
      r->h = r->newt_fac * h;
      r->hcap = r->h; /* Newton's limit, relaxed step by step */
      rejected = 1;
      continue;
    }
    quadratures(r, h, Z, F);
    double err;
    if ((rc = estimate(r, h, Z, J, w, r->fresh || rejected, &err))) return rc;
    err = fmax(err, ERR_MIN);
    double safe = fmin(SAFE, SAFE * (1 + 2 * MAX_ITERS) / (iters + 2 * MAX_ITERS));
    double quot = fmax(QUOT_MIN, fmin(QUOT_MAX, pow(err, ERR_EXP) / safe));
    if (!(err <= 1)) { /* RADAU5: a tenth on the first step, else the controller's */
      r->st.err_fails++;
      r->h = h / (r->fresh ? FIRST_CUT : quot);
      rejected = 1;
      continue;
    }
    if (!r->fresh) { /* Gustafsson's predictive control */
      double g = r->hacc / h * pow(err * err / r->erracc, ERR_EXP) / SAFE;
      quot = fmax(quot, fmax(QUOT_MIN, fmin(QUOT_MAX, g)));
    }
    r->hacc = h, r->erracc = fmax(ERRACC_MIN, err);
    r->t0 = r->t, r->hl = h;
    memcpy(r->y0, r->y, sizeof(double) * (size_t)ny);
    memcpy(r->Z, Z, sizeof(double) * 3 * (size_t)r->dim);
    for (int i = 0; i < ny; i++) r->y[i] += Z[2 * r->dim + i];
    r->t = last ? r->tstop : r->t + h;
    r->have_step = 1, r->fresh = 0;
    r->st.steps++;
    double hnext = fmin(h / quot, r->hcap);
    if (rejected) hnext = fmin(hnext, h); /* RADAU5: no growth right after a rejection */
    r->hcap *= HCAP_RELAX;
    r->h = last ? fmax(hnext, r->h) : hnext;
    if (r->nroot) {
      rc = roots(r, w);
      if (rc < 0) return rc;
      if (rc) return RADAU_ROOT;
    }
    return last ? RADAU_TSTOP : RADAU_STEP;
  }
}
