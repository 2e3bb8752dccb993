/* Continuation of the sliding steady states in one parameter (pseudo-
 * arclength in xi = ln(|s| - b) and the scaled parameter), with folds and
 * Hopf points located along the branch; the stuck state's intervals; and the
 * special points over a grid of a second parameter (analysis.h, section 6). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ana_internal.h"

/* Newton's corrector on a branch (correct, c2_correct): at most NEWTON_ITERS
 * (C2_ITERS on the two-parameter curves) iterations, converged when the
 * correction is below STEP_TOL relative (C2_STEP_TOL absolute: a few hundred
 * units in the last place) and the residual then within FTOL_SLACK ftol (the
 * corrections have stalled at the doubles' resolution; after the last
 * iteration the residual must be within ftol itself); on the curves the Hopf
 * condition's imaginary part within C2_IM_TOL.  A step whose corrector fails
 * is halved. */
#define NEWTON_ITERS 12
#define C2_ITERS 15
#define STEP_TOL 1e-13
#define C2_STEP_TOL 1e-12
#define FTOL_SLACK 10
#define C2_IM_TOL 1e-9
/* Newton in xi at a fixed parameter (solve_at_x): at most this many
 * iterations, each moving xi = ln(|s| - b) by at most 1 (a factor e in the
 * slip). */
#define SOLVE_ITERS 40
/* Illinois false position (locate): at most LOCATE_ITERS iterations, every
 * BISECT_EVERY-th one a bisection (so that the bracket shrinks even where
 * false position stalls). */
#define LOCATE_ITERS 200
#define BISECT_EVERY 8
/* The parameter's derivative of the balance by central differences: a step
 * of FD_REL |x|, at least FD_FLOOR times the parameter's scale; on the
 * curves of C2_FD_REL |z_k|, |z_k| at least C2_FD_FLOOR (xi's step absolute). */
#define FD_REL 1e-6
#define FD_FLOOR 1e-3
#define C2_FD_REL 1e-7
#define C2_FD_FLOOR 1e-3
/* Step control along a branch: the step doubles (to h_max) after a corrector
 * of at most GROW_ITERS iterations, stays after at most KEEP_ITERS, else is
 * halved; a step whose tangent turns by more than MAX_TURN rad (11.5
 * degrees) is halved (it may have jumped to another branch or across a
 * fold), and so is a step onto the range's end whose state lands more than
 * END_JUMP max_dxi away from the predictor's.  The end on the range's limit
 * is located along the step to LIMIT_TOL in arclength (the scaled
 * coordinates' resolution). */
#define GROW_ITERS 3
#define KEEP_ITERS 6
#define MAX_TURN 0.2
#define END_JUMP 0.5
#define LIMIT_TOL 1e-15
/* A branch ends as running off to infinite slip when |s| - b exceeds this
 * (m/s: no drive slips at 1e6 m/s). */
#define SLIP_END 1e6
/* A seed state is on a branch already found when Newton at its parameter
 * lands within this of it in xi (1e-6 relative in the slip). */
#define COVER_TOL 1e-6
/* Seeds only from states whose slip exceeds b by this many sigma_min (the
 * flat zone and the law's rise out of it are not continued). */
#define SEED_MARGIN 10
/* A step across which the special points are unclear (a pair of
 * eigenvalues turning real, or the unstable count changing with no event
 * found) is halved at most SPLIT_DEPTH times (2^-48 of a step: the doubles'
 * resolution) and not below SPLIT_MIN_H in arclength. */
#define SPLIT_DEPTH 48
#define SPLIT_MIN_H 1e-12
/* A located Hopf point counts when its pair's real part is within this of
 * its imaginary part; otherwise the pair split into two real eigenvalues
 * there. */
#define HOPF_RE_TOL 1e-6
/* A Hopf curve ends where its frequency falls below REAL_END of its start
 * (the pair has become real), or below REAL_FAIL of it when its steps
 * fail. */
#define REAL_END 1e-3
#define REAL_FAIL 0.05
/* Hopf points whose frequencies differ by at most FREQ_SAME (relative) are
 * the same mode; the row's mode counts the distinct modes more than that
 * above it.  A row's point is on a curve when the curve at its p2 lies
 * within ON_CURVE (relative to p1's scale). */
#define FREQ_SAME 0.01
#define ON_CURVE 1e-6
/* The rows of the second parameter at most. */
#define MAX_ROWS 100000
/* The first room of a growing list of points (doubled when full): a
 * branch's or a curve's points, then the special points of the rows. */
#define POINTS_FIRST 64
#define SPECIALS_FIRST 32

void ss_branch_opts_default(ss_branch_opts *o) {
  o->h0 = 0.01;
  o->h_min = 1e-9;
  o->h_max = 0.05;
  o->max_dxi = 0.1;
  o->max_dx = 0.01;
  o->max_points = 20000;
  o->min_points2 = 0;
  o->ftol = 1e-12;
  o->loc_tol = 1e-13;
  o->n_seeds = 8;
  o->sigma_min = 1e-13;
  o->stop = NULL;
}

/* ---- the balance on a branch ----------------------------------------------- */

typedef struct bctx {
  ss_params p;              /* the parameters, the continued one set to x */
  const ss_param_info *pi;
  double X;                 /* scale of the parameter */
  double Fs;                /* Nm, scale of F (r Q of the base parameters) */
  int dir;                  /* +1 forward, -1 backward */
  const ss_branch_opts *o;
  int bad_x;                /* set when an iterate left the table's range */
  int steps;
} bctx;

static int set_x(bctx *c, double x) {
  if (ss_param_set(&c->p, c->pi, x, NULL)) {
    c->bad_x = 1;
    return -1;
  }
  return 0;
}

static double law(const ss_params *p, double sigma, double *d1) { return ss_tau_use(p, sigma, d1); }

static double slip_of(const bctx *c, double xi) { return c->dir * (ss_law_flat(&c->p) + exp(xi)); }

/* F and dF/ds at (xi, current x). */
static double balance(const bctx *c, double xi, double *dFds) {
  const ss_params *p = &c->p;
  double s = slip_of(c, xi), d1;
  double tau = law(p, fabs(s), &d1);
  if (dFds) *dFds = 0.5 * p->u * p->u * p->Km / p->r - p->r * p->Q * d1;
  return 0.5 * p->u * (p->M0 + p->Km * p->u * s / p->r) - c->dir * p->r * p->Q * tau;
}

/* F / Fs and its derivatives in (xi, xs = x / X) at y.  Returns -1 when x is
 * outside the table's range or a value is not finite. */
static int feval(bctx *c, const double y[2], double *F, double *Fxi, double *Fxs) {
  double x = y[1] * c->X;
  if (set_x(c, x)) return -1;
  double dFds, f = balance(c, y[0], &dFds);
  double sigma = exp(y[0]);
  if (Fxi) *Fxi = dFds * c->dir * sigma / c->Fs;
  if (Fxs) {
    double hx = FD_REL * fmax(fabs(x), FD_FLOOR * c->X), xp = x + hx, xm = x - hx, fp = f, fm = f;
    if (ss_param_set(&c->p, c->pi, xp, NULL) == 0) fp = balance(c, y[0], NULL);
    else xp = x;
    if (ss_param_set(&c->p, c->pi, xm, NULL) == 0) fm = balance(c, y[0], NULL);
    else xm = x;
    set_x(c, x);
    *Fxs = xp > xm ? (fp - fm) / (xp - xm) * c->X / c->Fs : NAN;
  }
  *F = f / c->Fs;
  if (!isfinite(*F) || (Fxi && !isfinite(*Fxi)) || (Fxs && !isfinite(*Fxs))) return -1;
  return 0;
}

/* Newton on F = 0, d . (y - y0) = h from the guess y (overwritten).  Returns
 * the iterations used, or -1 when it did not converge. */
static int correct(bctx *c, const double y0[2], const double d[2], double h, double y[2]) {
  for (int it = 1; it <= NEWTON_ITERS; it++) {
    double F, a, b;
    if (feval(c, y, &F, &a, &b)) return -1;
    double g = d[0] * (y[0] - y0[0]) + d[1] * (y[1] - y0[1]) - h;
    double det = a * d[1] - b * d[0];
    if (!(fabs(det) > 0)) return -1;
    double dy0 = (-F * d[1] + b * g) / det, dy1 = (-a * g + d[0] * F) / det;
    y[0] += dy0, y[1] += dy1;
    if (!isfinite(y[0]) || !isfinite(y[1]) || fabs(dy0) > 1 || fabs(dy1) > 1) return -1;
    if (fabs(dy0) < STEP_TOL * (1 + fabs(y[0])) && fabs(dy1) < STEP_TOL * (1 + fabs(y[1]))) {
      if (feval(c, y, &F, NULL, NULL)) return -1;
      if (fabs(F) <= c->o->ftol * FTOL_SLACK) return it;
    }
  }
  double F;
  if (feval(c, y, &F, NULL, NULL)) return -1;
  return fabs(F) <= c->o->ftol ? NEWTON_ITERS : -1;
}

/* The unit tangent at y, oriented along `prev` (or with dx > 0, then dxi > 0). */
static int tangent(bctx *c, const double y[2], const double *prev, double t[2]) {
  double F, a, b;
  if (feval(c, y, &F, &a, &b)) return -1;
  double n = hypot(a, b);
  if (!(n > 0)) return -1;
  t[0] = -b / n, t[1] = a / n;
  double sg = prev ? t[0] * prev[0] + t[1] * prev[1] : (t[1] != 0 ? t[1] : t[0]);
  if (sg < 0) t[0] = -t[0], t[1] = -t[1];
  return 0;
}

/* Fills a point at y (x set) with its eigenvalues. */
static int fill_point(bctx *c, const double y[2], const double t[2], ss_branch_point *q,
                      ss_eigen eig[SS_EQ_NDOF], ss_error *err) {
  memset(q, 0, sizeof *q);
  double x = y[1] * c->X;
  if (set_x(c, x)) return ss_error_set(err, SS_EINVAL, "%s = %g is outside its range", c->pi->name, x);
  q->x = x;
  q->s = slip_of(c, y[0]);
  q->w = (c->p.v + q->s) / c->p.r;
  balance(c, y[0], &q->dFds);
  q->xi = y[0], q->xs = y[1];
  q->t_xi = t[0], q->t_xs = t[1];
  q->special = -1;
  double A[SS_EQ_NDOF * SS_EQ_NDOF];
  ss_linearise(&c->p, q->s, A);
  int rc = ss_eigen_solve(A, SS_EQ_NDOF, eig, err);
  if (rc) return rc;
  q->max_re = eig[0].re;
  q->freq = eig[0].freq;
  q->stable = q->max_re < 0;
  q->pair_re = NAN, q->pair_freq = NAN;
  for (int k = 0; k < SS_EQ_NDOF; k++) {
    q->n_unstable += eig[k].re > 0;
    if (eig[k].im > 0 && isnan(q->pair_re)) q->pair_re = eig[k].re, q->pair_freq = eig[k].freq;
  }
  return SS_OK;
}

/* ---- growing arrays ---------------------------------------------------------- */

typedef struct pvec {
  ss_branch_point *v;
  size_t n, cap;
} pvec;

static int pvec_push(pvec *a, const ss_branch_point *q) {
  if (a->n == a->cap) {
    size_t cap = a->cap ? 2 * a->cap : POINTS_FIRST;
    ss_branch_point *v = realloc(a->v, cap * sizeof *v);
    if (!v) return -1;
    a->v = v, a->cap = cap;
  }
  a->v[a->n++] = *q;
  return 0;
}

/* ---- one-dimensional location (Illinois false position) ----------------------- */

typedef double (*gfn)(double h, void *ctx, int *ok);

static int locate(gfn g, void *ctx, double a, double b, double ga, double gb, double tol,
                  double *root) {
  int side = 0;
  for (int it = 0; it < LOCATE_ITERS; it++) {
    if (fabs(b - a) <= tol) break;
    double m = (a * gb - b * ga) / (gb - ga);
    if (!(m > fmin(a, b) && m < fmax(a, b)) || it % BISECT_EVERY == BISECT_EVERY - 1) m = 0.5 * (a + b);
    int ok = 1;
    double gm = g(m, ctx, &ok);
    if (!ok) return -1;
    if (gm == 0) {
      *root = m;
      return 0;
    }
    if ((gm > 0) == (gb > 0)) {
      b = m, gb = gm;
      if (side == -1) ga *= 0.5;
      side = -1;
    } else {
      a = m, ga = gm;
      if (side == 1) gb *= 0.5;
      side = 1;
    }
  }
  *root = fabs(ga) < fabs(gb) ? a : b;
  return 0;
}

/* A point of the step from pt[i] to pt[i+1], parametrised by the arclength
 * h along pt[i]'s tangent (h = H at pt[i+1]). */
typedef struct segctx {
  bctx *c;
  double y0[2], y1[2], d[2], H;
  int kind;          /* 0: dF/ds, 1: Re of the pair near im_a .. im_b, 2: x - xt */
  double im_a, im_b; /* 1/s */
  double xt;         /* scaled target parameter */
  double y[2];       /* the last corrected point */
  ss_eigen eig[SS_EQ_NDOF];
} segctx;

static int seg_point(segctx *s, double h) {
  double f = s->H != 0 ? h / s->H : 0;
  s->y[0] = s->y0[0] + f * (s->y1[0] - s->y0[0]);
  s->y[1] = s->y0[1] + f * (s->y1[1] - s->y0[1]);
  return correct(s->c, s->y0, s->d, h, s->y) < 0 ? -1 : 0;
}

static int pair_near(const ss_eigen *eig, double im) {
  int best = -1;
  for (int k = 0; k < SS_EQ_NDOF; k++)
    if (eig[k].im > 0 && (best < 0 || fabs(eig[k].im - im) < fabs(eig[best].im - im))) best = k;
  return best;
}

static double seg_test(double h, void *v, int *ok) {
  segctx *s = v;
  if (seg_point(s, h)) return *ok = 0, NAN;
  if (s->kind == 2) return s->y[1] - s->xt;
  double dFds;
  balance(s->c, s->y[0], &dFds);
  if (s->kind == 0) return dFds;
  double A[SS_EQ_NDOF * SS_EQ_NDOF];
  ss_linearise(&s->c->p, slip_of(s->c, s->y[0]), A);
  if (ss_eigen_solve(A, SS_EQ_NDOF, s->eig, NULL)) return *ok = 0, NAN;
  double f = s->H != 0 ? h / s->H : 0;
  int k = pair_near(s->eig, s->im_a + f * (s->im_b - s->im_a));
  if (k < 0) return *ok = 0, NAN;
  return s->eig[k].re;
}

static void seg_init(segctx *s, bctx *c, const ss_branch_point *a, const ss_branch_point *b) {
  memset(s, 0, sizeof *s);
  s->c = c;
  s->y0[0] = a->xi, s->y0[1] = a->xs;
  s->y1[0] = b->xi, s->y1[1] = b->xs;
  s->d[0] = a->t_xi, s->d[1] = a->t_xs;
  s->H = s->d[0] * (s->y1[0] - s->y0[0]) + s->d[1] * (s->y1[1] - s->y0[1]);
}

/* ---- walking a branch ------------------------------------------------------------ */

/* Newton in xi at the fixed scaled parameter xs from *xi; 0 when converged. */
static int solve_at_x(bctx *c, double xs, double *xi) {
  if (set_x(c, xs * c->X)) return -1;
  double z = *xi;
  for (int it = 0; it < SOLVE_ITERS; it++) {
    double dFds, F = balance(c, z, &dFds);
    double Fz = dFds * c->dir * exp(z);
    if (!(Fz != 0) || !isfinite(F)) return -1;
    double dz = -F / Fz;
    if (fabs(dz) > 1) dz = dz > 0 ? 1 : -1;
    z += dz;
    if (fabs(dz) < STEP_TOL * (1 + fabs(z))) {
      *xi = z;
      return fabs(balance(c, z, NULL)) <= FTOL_SLACK * c->o->ftol * c->Fs ? 0 : -1;
    }
  }
  return -1;
}

/* Continues from the point q0 (its tangent oriented the way to go) until an
 * end; appends the points after q0 to *out and returns the end's kind in *end. */
static int walk(bctx *c, const ss_branch_point *q0, double xs_lo, double xs_hi, pvec *out,
                int *end, ss_error *err) {
  const ss_branch_opts *o = c->o;
  ss_branch_point cur = *q0, nq;
  ss_eigen eig[SS_EQ_NDOF];
  double h = o->h0;
  for (;;) {
    if (o->stop && *o->stop) return ss_error_set(err, SS_EINTR, "stopped");
    if ((int)out->n >= o->max_points) return *end = SS_BEND_POINTS, SS_OK;
    double y0[2] = {cur.xi, cur.xs}, d[2] = {cur.t_xi, cur.t_xs};
    double he = h;
    if (fabs(d[0]) * he > o->max_dxi) he = o->max_dxi / fabs(d[0]);
    if (fabs(d[1]) * he > o->max_dx) he = o->max_dx / fabs(d[1]);
    double y[2] = {y0[0] + he * d[0], y0[1] + he * d[1]}, t[2];
    double plim = y[1] > xs_hi ? xs_hi : y[1] < xs_lo ? xs_lo : NAN;
    if (!isnan(plim) && d[1] != 0) {
      /* the step would cross the end of the range: the state on the end
       * itself, by Newton at that parameter from the tangent's guess */
      double hl = (plim - y0[1]) / d[1], z = y0[0] + hl * d[0];
      if (solve_at_x(c, plim, &z) == 0 && fabs(z - (y0[0] + hl * d[0])) < END_JUMP * o->max_dxi) {
        double ye[2] = {z, plim};
        if (tangent(c, ye, d, t) == 0) {
          int rc = fill_point(c, ye, t, &nq, eig, err);
          if (rc) return rc;
          if (pvec_push(out, &nq)) return ss_error_set(err, SS_ENOMEM, "out of memory on a branch");
          return *end = SS_BEND_LIMIT, SS_OK;
        }
      }
      h = he * 0.5;
      if (h < o->h_min) return *end = SS_BEND_STEP, SS_OK;
      continue;
    }
    c->bad_x = 0;
    int it = correct(c, y0, d, he, y);
    c->steps++;
    int ok = it >= 0 && tangent(c, y, d, t) == 0;
    if (ok && t[0] * d[0] + t[1] * d[1] < cos(MAX_TURN) && he > o->h_min) ok = 0;
    if (!ok) {
      if (c->bad_x) return *end = SS_BEND_RANGE, SS_OK;
      h = he * 0.5;
      if (h < o->h_min) return *end = SS_BEND_STEP, SS_OK;
      continue;
    }
    /* leaving [from, to]: the point on the limit, located along this step */
    double lim = y[1] > xs_hi ? xs_hi : y[1] < xs_lo ? xs_lo : NAN;
    if (!isnan(lim)) {
      ss_branch_point tmp = cur;
      tmp.xi = y[0], tmp.xs = y[1];
      segctx sc;
      seg_init(&sc, c, &cur, &tmp);
      sc.kind = 2, sc.xt = lim;
      double hr;
      if (locate(seg_test, &sc, 0, sc.H, y0[1] - lim, y[1] - lim, LIMIT_TOL, &hr) == 0 &&
          seg_point(&sc, hr) == 0 && tangent(c, sc.y, d, t) == 0) {
        sc.y[1] = lim;
        int rc = fill_point(c, sc.y, t, &nq, eig, err);
        if (rc) return rc;
        if (pvec_push(out, &nq)) return ss_error_set(err, SS_ENOMEM, "out of memory on a branch");
      }
      return *end = SS_BEND_LIMIT, SS_OK;
    }
    int rc = fill_point(c, y, t, &nq, eig, err);
    if (rc) return rc;
    if (pvec_push(out, &nq)) return ss_error_set(err, SS_ENOMEM, "out of memory on a branch");
    cur = nq;
    if (exp(y[0]) < o->sigma_min) return *end = SS_BEND_FLAT, SS_OK;
    if (exp(y[0]) > SLIP_END) return *end = SS_BEND_SLIP, SS_OK;
    h = it <= GROW_ITERS ? fmin(2 * he, o->h_max) : it <= KEEP_ITERS ? he : 0.5 * he;
    if (h < o->h_min) h = o->h_min;
  }
}

/* Whether the state (dir, xi) at scaled parameter xs lies on branch br. */
static int covered(bctx *c, const ss_branch *br, double xi, double xs) {
  if (br->dir != c->dir) return 0;
  for (size_t i = 0; i + 1 < br->n; i++) {
    const ss_branch_point *a = &br->pt[i], *b = &br->pt[i + 1];
    if ((a->xs - xs) * (b->xs - xs) > 0) continue;
    double f = b->xs != a->xs ? (xs - a->xs) / (b->xs - a->xs) : 0;
    double z = a->xi + f * (b->xi - a->xi);
    if (solve_at_x(c, xs, &z) == 0 && fabs(z - xi) < COVER_TOL) return 1;
  }
  return 0;
}

static int npairs(const ss_eigen *e) {
  int n = 0;
  for (int k = 0; k < SS_EQ_NDOF; k++) n += e[k].im > 0;
  return n;
}

static int point_eig(bctx *c, const ss_branch_point *q, ss_eigen e[SS_EQ_NDOF], ss_error *err) {
  double A[SS_EQ_NDOF * SS_EQ_NDOF];
  set_x(c, q->x);
  ss_linearise(&c->p, q->s, A);
  return ss_eigen_solve(A, SS_EQ_NDOF, e, err);
}

typedef struct spout {
  pvec np;                 /* the new point list */
  ss_branch_special *sp;   /* found so far */
  int nsp;
  int bi;
} spout;

/* The special points within the step a -> b (a already in o->np; b is
 * pushed by the caller).  A step across which a pair of eigenvalues turns
 * from real to complex (or back), or across which the number of unstable
 * eigenvalues changes with no event found, is halved first (a crossing
 * next to a collision would otherwise go unseen). */
static int step_specials(bctx *c, const ss_branch_point *a, const ss_branch_point *b, int depth,
                         spout *o, ss_error *err) {
  ss_eigen ea[SS_EQ_NDOF], eb[SS_EQ_NDOF];
  int rc;
  if ((rc = point_eig(c, a, ea, err)) || (rc = point_eig(c, b, eb, err))) return rc;
  segctx sc;
  seg_init(&sc, c, a, b);
  int can_split = depth < SPLIT_DEPTH && sc.H > SPLIT_MIN_H;
  int split = can_split && npairs(ea) != npairs(eb);
  ss_branch_special found[SS_EQ_NDOF + 1];
  double at[SS_EQ_NDOF + 1];
  ss_branch_point fp[SS_EQ_NDOF + 1];
  int nf = 0;
  if (!split && a->dFds != 0 && b->dFds != 0 && (a->dFds > 0) != (b->dFds > 0)) {
    sc.kind = 0;
    double hr, t[2];
    if (locate(seg_test, &sc, 0, sc.H, a->dFds, b->dFds, c->o->loc_tol, &hr) == 0 &&
        seg_point(&sc, hr) == 0 && tangent(c, sc.y, sc.d, t) == 0) {
      ss_eigen e[SS_EQ_NDOF];
      if ((rc = fill_point(c, sc.y, t, &fp[nf], e, err))) return rc;
      ss_branch_special *q = &found[nf];
      memset(q, 0, sizeof *q);
      q->kind = SS_SP_FOLD;
      int kz = -1;
      for (int k = 0; k < SS_EQ_NDOF; k++)
        if (e[k].im == 0 && (kz < 0 || fabs(e[k].re) < fabs(e[kz].re))) kz = k;
      if (kz >= 0) q->eig = e[kz];
      q->test = fp[nf].dFds;
      at[nf++] = hr;
    }
  }
  for (int k = 0; k < SS_EQ_NDOF && !split; k++) {
    if (!(ea[k].im > 0)) continue;
    int m = pair_near(eb, ea[k].im);
    if (m < 0 || pair_near(ea, eb[m].im) != k) continue;
    if (ea[k].re == 0 || eb[m].re == 0 || (ea[k].re > 0) == (eb[m].re > 0)) continue;
    sc.kind = 1, sc.im_a = ea[k].im, sc.im_b = eb[m].im;
    double hr, t[2];
    if (locate(seg_test, &sc, 0, sc.H, ea[k].re, eb[m].re, c->o->loc_tol, &hr) ||
        seg_point(&sc, hr) || tangent(c, sc.y, sc.d, t))
      continue;
    ss_eigen e[SS_EQ_NDOF];
    if ((rc = fill_point(c, sc.y, t, &fp[nf], e, err))) return rc;
    double f = sc.H != 0 ? hr / sc.H : 0;
    int kk = pair_near(e, sc.im_a + f * (sc.im_b - sc.im_a));
    if (kk < 0 || !(fabs(e[kk].re) <= HOPF_RE_TOL * e[kk].im)) continue; /* the pair split */
    ss_branch_special *q = &found[nf];
    memset(q, 0, sizeof *q);
    q->kind = SS_SP_HOPF;
    q->eig = e[kk];
    q->freq = e[kk].freq;
    q->test = e[kk].re;
    q->destabilising = (eb[m].re > 0) == (b->x > a->x);
    at[nf++] = hr;
  }
  if (!split && nf == 0 && can_split && a->n_unstable != b->n_unstable) split = 1;
  if (split) {
    double t[2];
    ss_branch_point mid;
    ss_eigen e[SS_EQ_NDOF];
    if (seg_point(&sc, 0.5 * sc.H) || tangent(c, sc.y, sc.d, t)) return SS_OK; /* keep the step */
    if ((rc = fill_point(c, sc.y, t, &mid, e, err))) return rc;
    int before = o->nsp;
    if ((rc = step_specials(c, a, &mid, depth + 1, o, err))) return rc;
    size_t at_mid = o->np.n;
    if (pvec_push(&o->np, &mid)) return ss_error_set(err, SS_ENOMEM, "out of memory on a branch");
    if ((rc = step_specials(c, &mid, b, depth + 1, o, err))) return rc;
    /* a midpoint that brackets nothing is dropped again (compacted below) */
    if (o->nsp == before) o->np.v[at_mid].special = -2;
    return SS_OK;
  }
  /* in arclength order */
  for (int u = 1; u < nf; u++)
    for (int v = u; v > 0 && at[v - 1] > at[v]; v--) {
      double th = at[v];
      at[v] = at[v - 1], at[v - 1] = th;
      ss_branch_special ts = found[v];
      found[v] = found[v - 1], found[v - 1] = ts;
      ss_branch_point tp = fp[v];
      fp[v] = fp[v - 1], fp[v - 1] = tp;
    }
  for (int u = 0; u < nf; u++) {
    ss_branch_special *q = &found[u];
    q->branch = o->bi;
    q->point = o->np.n;
    q->x = fp[u].x, q->s = fp[u].s, q->w = fp[u].w;
    q->stable_before = a->stable, q->stable_after = b->stable;
    ss_branch_special *nv = realloc(o->sp, (size_t)(o->nsp + 1) * sizeof *nv);
    if (!nv) return ss_error_set(err, SS_ENOMEM, "out of memory locating special points");
    o->sp = nv;
    fp[u].special = o->nsp;
    o->sp[o->nsp++] = *q;
    if (pvec_push(&o->np, &fp[u])) return ss_error_set(err, SS_ENOMEM, "out of memory on a branch");
  }
  return SS_OK;
}

/* Folds and Hopf points between neighbouring points of br, located; the
 * located points (and the points of halved steps) inserted into the branch
 * and appended to *sp. */
static int specials(bctx *c, ss_branch *br, int bi, ss_branch_special **sp, int *nsp,
                    ss_error *err) {
  spout o = {{0}, *sp, *nsp, bi};
  int rc = SS_OK;
  for (size_t i = 0; i < br->n && !rc; i++) {
    if (i > 0) rc = step_specials(c, &br->pt[i - 1], &br->pt[i], 0, &o, err);
    if (!rc && pvec_push(&o.np, &br->pt[i]))
      rc = ss_error_set(err, SS_ENOMEM, "out of memory on a branch");
  }
  *sp = o.sp, *nsp = o.nsp;
  if (rc) {
    free(o.np.v);
    return rc;
  }
  size_t m = 0;
  for (size_t i = 0; i < o.np.n; i++)
    if (o.np.v[i].special != -2) {
      o.np.v[m] = o.np.v[i];
      if (o.np.v[m].special >= 0) o.sp[o.np.v[m].special].point = m;
      m++;
    }
  free(br->pt);
  br->pt = o.np.v;
  br->n = m;
  return SS_OK;
}

/* ---- the stuck state ---------------------------------------------------------- */

/* 0: no stuck state at x; 1: it exists, unstable; 2: stable. */
static int stuck_cat(bctx *c, double x, double *max_re) {
  if (set_x(c, x)) return 0;
  const ss_params *p = &c->p;
  double margin = p->r * p->Q * ss_tau_static(p) - 0.5 * p->u * fabs(p->M0);
  if (!(margin > 0)) return 0; /* strictly inside the bound, as the simulator holds a wheel */
  double A[4] = {0, 1, -p->kr / p->Ir, (p->Km - p->cr) / p->Ir}; /* as ana_equilibria's add_stuck */
  ss_eigen e[2];
  if (ss_eigen_solve(A, 2, e, NULL)) return 0;
  if (max_re) *max_re = e[0].re;
  return e[0].re < 0 && margin > 0 ? 2 : 1;
}

static void stuck_intervals(bctx *c, double from, double to, ss_branches *out) {
  if (!ss_friction_modes(&c->p)) return;
  enum { NS = 400 };
  double tol = c->o->loc_tol * (to - from);
  double x0 = from, start = from;
  int cat = stuck_cat(c, from, NULL);
  for (int k = 1; k <= NS; k++) {
    double x1 = k == NS ? to : from + (to - from) * k / NS;
    int c1 = stuck_cat(c, x1, NULL);
    if (c1 != cat) { /* bisect the change: lo keeps cat, hi has another */
      double lo = x0, hi = x1;
      while (hi - lo > tol) {
        double m = 0.5 * (lo + hi);
        if (m <= lo || m >= hi) break;
        if (stuck_cat(c, m, NULL) == cat) lo = m;
        else hi = m;
      }
      if (cat && out->n_stuck < SS_STUCK_MAX) {
        ss_stuck_interval *si = &out->stuck[out->n_stuck++];
        si->lo = start, si->hi = lo, si->stable = cat == 2, si->max_re = NAN;
        stuck_cat(c, 0.5 * (si->lo + si->hi), &si->max_re);
      }
      start = hi;
      cat = stuck_cat(c, hi, NULL);
      if (cat != c1) { /* a narrow category between samples: start again from hi */
        x0 = hi;
        k--;
        continue;
      }
    }
    x0 = x1;
  }
  if (cat && out->n_stuck < SS_STUCK_MAX) {
    ss_stuck_interval *si = &out->stuck[out->n_stuck++];
    si->lo = start, si->hi = to, si->stable = cat == 2, si->max_re = NAN;
    stuck_cat(c, 0.5 * (si->lo + si->hi), &si->max_re);
  }
}

/* ---- the whole continuation ------------------------------------------------------- */

int ss_branch_param_ok(const ss_param_info *pi, ss_error *err) {
  if (!pi) return ss_error_set(err, SS_EINVAL, "no parameter given to continue in");
  if ((pi->flags & SS_PF_ENUM) ||
      !(strcmp(pi->group, "vehicle") == 0 || strcmp(pi->group, "motor") == 0 ||
        strcmp(pi->group, "friction") == 0))
    return ss_error_set(err, SS_EINVAL,
                        "%s: steady states cannot be continued in it; accepted the vehicle, motor "
                        "and friction parameters (Q r v u k1 kr I Ip Ir M0 Km tau0 a b c alpha "
                        "beta delta eps)",
                        pi->name);
  return SS_OK;
}

static int cmp_sp(const void *a, const void *b) {
  const ss_branch_special *x = a, *y = b;
  return x->x < y->x ? -1 : x->x > y->x ? 1 : 0;
}

void ss_branches_free(ss_branches *b) {
  if (!b) return;
  for (int i = 0; i < b->nb; i++) free(b->b[i].pt);
  free(b->b);
  free(b->sp);
  b->b = NULL, b->sp = NULL, b->nb = b->nsp = 0;
}

/* Checks the arguments of ss_branch_steady (o: the settings in effect). */
static int check_steady(const ss_params *p, const ss_param_info *param, double from, double to,
                        const ss_branch_opts *opt, ss_branch_opts *o, ss_error *err) {
  if (opt) *o = *opt;
  else ss_branch_opts_default(o);
  int rc = ss_branch_param_ok(param, err);
  if (!rc) rc = ss_params_need_plain(p, "continued steady states", err);
  if (rc) return rc;
  if (!(isfinite(from) && isfinite(to) && from < to))
    return ss_error_set(err, SS_EINVAL, "%s from %g to %g: expected finite values with FROM < TO",
                        param->name, from, to);
  if ((rc = ss_params_check(p, err))) return rc;
  ss_params q = *p;
  if ((rc = ss_param_set(&q, param, from, err)) || (rc = ss_param_set(&q, param, to, err)))
    return rc;
  if (!(o->h_min > 0 && o->h0 >= o->h_min && o->h_max >= o->h0 && o->max_points >= 2 &&
        o->ftol > 0 && o->loc_tol > 0 && o->n_seeds >= 0 && o->sigma_min > 0 && o->max_dxi > 0 &&
        o->max_dx > 0 && o->min_points2 >= 0))
    return ss_error_set(err, SS_EINVAL, "invalid continuation settings");
  return SS_OK;
}

/* One branch from the walks backward (bw) and forward (fw) of the seed p0,
 * oriented by increasing parameter at its start (br->pt malloc'd; fw and bw
 * freed in every case). */
static int join_branch(int dir, pvec *bw, const ss_branch_point *p0, pvec *fw, int end_b,
                       int end_f, ss_branch *br) {
  *br = (ss_branch){dir, 0, NULL, {end_b, end_f}};
  br->n = fw->n + bw->n + 1;
  br->pt = malloc(br->n * sizeof *br->pt);
  if (!br->pt) {
    free(fw->v), free(bw->v);
    return SS_ENOMEM;
  }
  size_t m = 0;
  for (size_t j = bw->n; j-- > 0;) {
    br->pt[m] = bw->v[j];
    br->pt[m].t_xi = -br->pt[m].t_xi, br->pt[m].t_xs = -br->pt[m].t_xs;
    m++;
  }
  br->pt[m++] = *p0;
  for (size_t j = 0; j < fw->n; j++) br->pt[m++] = fw->v[j];
  free(fw->v), free(bw->v);
  if (br->n > 1 && br->pt[br->n - 1].x < br->pt[0].x) {
    for (size_t j = 0; j < br->n / 2; j++) {
      ss_branch_point tp = br->pt[j];
      br->pt[j] = br->pt[br->n - 1 - j], br->pt[br->n - 1 - j] = tp;
    }
    for (size_t j = 0; j < br->n; j++)
      br->pt[j].t_xi = -br->pt[j].t_xi, br->pt[j].t_xs = -br->pt[j].t_xs;
    int te = br->end[0];
    br->end[0] = br->end[1], br->end[1] = te;
  }
  return SS_OK;
}

int ss_branch_steady(const ss_params *p, const ss_param_info *param, double from, double to,
                     const ss_branch_opts *opt, ss_branches *out, ss_error *err) {
  memset(out, 0, sizeof *out);
  ss_branch_opts o;
  int rc = check_steady(p, param, from, to, opt, &o, err);
  if (rc) return rc;
  out->param = param, out->from = from, out->to = to;
  bctx c = {0};
  c.p = *p, c.pi = param, c.o = &o;
  c.X = fmax(fmax(fabs(from), fabs(to)), to - from);
  c.Fs = p->r * p->Q;
  double xs_lo = from / c.X, xs_hi = to / c.X;
  int nseed = o.n_seeds + 2;
  for (int k = 0; k < nseed; k++) {
    double xk = k == 0 ? from : k == nseed - 1 ? to : from + (to - from) * k / (nseed - 1);
    ss_params pk = *p;
    if (ss_param_set(&pk, param, xk, NULL)) continue;
    ss_equilibria E;
    ss_error e2 = {0, ""};
    if (ss_equilibria_find(&pk, NULL, &E, &e2)) continue; /* no seeds from here */
    for (int i = 0; i < E.n; i++) {
      const ss_equilibrium *qe = &E.eq[i];
      if (qe->kind == SS_EQ_STUCK) continue;
      double sigma = fabs(qe->s) - pk.b;
      if (!(sigma > SEED_MARGIN * o.sigma_min)) continue; /* the flat zone / tanh rise */
      c.dir = qe->s > 0 ? 1 : -1;
      double y[2] = {log(sigma), xk / c.X}, t[2];
      int dup = 0;
      for (int j = 0; j < out->nb && !dup; j++) dup = covered(&c, &out->b[j], y[0], y[1]);
      if (dup) continue;
      /* polish the seed on the branch's own equations */
      double d0[2] = {0, 1};
      double yc[2] = {y[0], y[1]};
      if (correct(&c, y, d0, 0, yc) >= 0) y[0] = yc[0];
      if (tangent(&c, y, NULL, t)) continue;
      ss_branch_point p0;
      ss_eigen eig[SS_EQ_NDOF];
      if ((rc = fill_point(&c, y, t, &p0, eig, err))) goto fail;
      pvec fw = {0}, bw = {0};
      int end_f = SS_BEND_LIMIT, end_b = SS_BEND_LIMIT;
      int at_lo = xk == from, at_hi = xk == to;
      if (!(at_hi && t[1] > 0)) rc = walk(&c, &p0, xs_lo, xs_hi, &fw, &end_f, err);
      ss_branch_point pb = p0;
      pb.t_xi = -t[0], pb.t_xs = -t[1];
      if (!rc && !(at_lo && -t[1] < 0)) rc = walk(&c, &pb, xs_lo, xs_hi, &bw, &end_b, err);
      if (rc) {
        free(fw.v), free(bw.v);
        goto fail;
      }
      ss_branch br;
      ss_branch *nb = join_branch(c.dir, &bw, &p0, &fw, end_b, end_f, &br) == SS_OK
                          ? realloc(out->b, (size_t)(out->nb + 1) * sizeof *nb)
                          : NULL;
      if (!nb) {
        free(br.pt);
        rc = ss_error_set(err, SS_ENOMEM, "out of memory for a branch");
        goto fail;
      }
      out->b = nb;
      out->b[out->nb++] = br;
      if ((rc = specials(&c, &out->b[out->nb - 1], out->nb - 1, &out->sp, &out->nsp, err)))
        goto fail;
    }
  }
  out->n_steps = c.steps;
  /* the special points in order of x; their points refer back */
  if (out->nsp > 1) qsort(out->sp, (size_t)out->nsp, sizeof *out->sp, cmp_sp);
  for (int i = 0; i < out->nsp; i++) out->b[out->sp[i].branch].pt[out->sp[i].point].special = i;
  c.p = *p;
  stuck_intervals(&c, from, to, out);
  return SS_OK;
fail:
  return rc;
}

/* ---- two parameters ---------------------------------------------------------------- */

/* The fold or Hopf condition continued in (p1, p2): z = (xi, x1 / X1, x2 / X2). */
typedef struct c2ctx {
  bctx b;                   /* b.p holds both parameters; b.pi unused */
  const ss_param_info *p1, *p2;
  double X1, X2;
  int kind;
  double om;                /* rad/s, Im of the tracked pair (Hopf) */
  double om0;               /* its value at the start (scale of G) */
  double lim[3][2];         /* scaled limits of z[1], z[2] (z[0]: unused) */
} c2ctx;

static int c2_set(c2ctx *c, const double z[3]) {
  if (ss_param_set(&c->b.p, c->p1, z[1] * c->X1, NULL)) return -1;
  if (ss_param_set(&c->b.p, c->p2, z[2] * c->X2, NULL)) return -1;
  return 0;
}

/* E = (F / Fs, G); *im: Im of the tracked pair.  -1 outside the table or
 * when a Hopf pair is no longer complex. */
static int c2_eval(c2ctx *c, const double z[3], double E[2], double *im) {
  if (c2_set(c, z)) return -1;
  double dFds, F = balance(&c->b, z[0], &dFds), sigma = exp(z[0]);
  E[0] = F / c->b.Fs;
  if (c->kind == SS_SP_FOLD) {
    E[1] = dFds * sigma / c->b.Fs;
    if (im) *im = 0;
  } else {
    double A[SS_EQ_NDOF * SS_EQ_NDOF];
    ss_eigen e[SS_EQ_NDOF];
    ss_linearise(&c->b.p, slip_of(&c->b, z[0]), A);
    if (ss_eigen_solve(A, SS_EQ_NDOF, e, NULL)) return -1;
    int k = pair_near(e, c->om);
    if (k < 0) return -1;
    E[1] = e[k].re / c->om0;
    if (im) *im = e[k].im;
  }
  return isfinite(E[0]) && isfinite(E[1]) ? 0 : -1;
}

/* dE/dz by central differences (one-sided at the table's limits). */
static int c2_jac(c2ctx *c, const double z[3], double J[2][3]) {
  double E0[2];
  if (c2_eval(c, z, E0, NULL)) return -1;
  for (int k = 0; k < 3; k++) {
    double h = C2_FD_REL * (k == 0 ? 1 : fmax(C2_FD_FLOOR, fabs(z[k]))), zp[3], zm[3], Ep[2], Em[2];
    memcpy(zp, z, sizeof zp), memcpy(zm, z, sizeof zm);
    zp[k] += h, zm[k] -= h;
    int okp = c2_eval(c, zp, Ep, NULL) == 0, okm = c2_eval(c, zm, Em, NULL) == 0;
    double w = (okp ? h : 0) + (okm ? h : 0);
    if (!(w > 0)) return -1;
    for (int r = 0; r < 2; r++) J[r][k] = ((okp ? Ep[r] : E0[r]) - (okm ? Em[r] : E0[r])) / w;
  }
  return 0;
}

/* Solves the 3x3 system M x = r (partial pivoting); -1 when singular. */
static int solve3(double M[3][3], double r[3], double x[3]) {
  for (int col = 0; col < 3; col++) {
    int piv = col;
    for (int i = col + 1; i < 3; i++)
      if (fabs(M[i][col]) > fabs(M[piv][col])) piv = i;
    if (!(fabs(M[piv][col]) > 0)) return -1;
    for (int j = 0; j < 3; j++) {
      double tmp = M[col][j];
      M[col][j] = M[piv][j], M[piv][j] = tmp;
    }
    double tr = r[col];
    r[col] = r[piv], r[piv] = tr;
    for (int i = col + 1; i < 3; i++) {
      double f = M[i][col] / M[col][col];
      for (int j = col; j < 3; j++) M[i][j] -= f * M[col][j];
      r[i] -= f * r[col];
    }
  }
  for (int i = 2; i >= 0; i--) {
    double acc = r[i];
    for (int j = i + 1; j < 3; j++) acc -= M[i][j] * x[j];
    x[i] = acc / M[i][i];
  }
  return 0;
}

/* Newton on E = 0 with a third condition: d . (z - z0) = h (fix < 0), or
 * z[fix] held at its value (fix = 1, 2).  Returns iterations or -1. */
static int c2_correct(c2ctx *c, const double z0[3], const double d[3], double h, int fix,
                      double z[3]) {
  for (int it = 1; it <= C2_ITERS; it++) {
    double J[2][3], E[2];
    if (c2_jac(c, z, J) || c2_eval(c, z, E, NULL)) return -1;
    double M[3][3] = {{J[0][0], J[0][1], J[0][2]}, {J[1][0], J[1][1], J[1][2]}, {0, 0, 0}};
    double r[3] = {-E[0], -E[1], 0}, dz[3];
    if (fix < 0) {
      M[2][0] = d[0], M[2][1] = d[1], M[2][2] = d[2];
      r[2] = -(d[0] * (z[0] - z0[0]) + d[1] * (z[1] - z0[1]) + d[2] * (z[2] - z0[2]) - h);
    } else {
      M[2][fix] = 1;
    }
    if (solve3(M, r, dz)) return -1;
    double big = 0;
    for (int k = 0; k < 3; k++) z[k] += dz[k], big = fmax(big, fabs(dz[k]));
    if (!(big < 1) || !isfinite(z[0] + z[1] + z[2])) return -1;
    if (big < C2_STEP_TOL) {
      if (c2_eval(c, z, E, NULL)) return -1;
      if (fabs(E[0]) <= FTOL_SLACK * c->b.o->ftol && fabs(E[1]) <= C2_IM_TOL) return it;
    }
  }
  return -1;
}

static int c2_tangent(c2ctx *c, const double z[3], const double *prev, double t[3]) {
  double J[2][3];
  if (c2_jac(c, z, J)) return -1;
  t[0] = J[0][1] * J[1][2] - J[0][2] * J[1][1];
  t[1] = J[0][2] * J[1][0] - J[0][0] * J[1][2];
  t[2] = J[0][0] * J[1][1] - J[0][1] * J[1][0];
  double n = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  if (!(n > 0)) return -1;
  for (int k = 0; k < 3; k++) t[k] /= n;
  double sg = prev ? t[0] * prev[0] + t[1] * prev[1] + t[2] * prev[2] : t[2] != 0 ? t[2] : t[1];
  if (sg < 0)
    for (int k = 0; k < 3; k++) t[k] = -t[k];
  return 0;
}

typedef struct c2vec {
  ss_curve2_point *v;
  size_t n, cap;
} c2vec;

static int c2_push(c2ctx *c, c2vec *a, const double z[3]) {
  if (a->n == a->cap) {
    size_t cap = a->cap ? 2 * a->cap : POINTS_FIRST;
    ss_curve2_point *v = realloc(a->v, cap * sizeof *v);
    if (!v) return -1;
    a->v = v, a->cap = cap;
  }
  ss_curve2_point *q = &a->v[a->n++];
  q->x1 = z[1] * c->X1, q->x2 = z[2] * c->X2;
  c2_set(c, z);
  q->s = slip_of(&c->b, z[0]);
  q->freq = c->kind == SS_SP_HOPF ? c->om / (2 * M_PI) : 0;
  return 0;
}

/* Follows the curve from zs (tangent ts, oriented the way to go); appends
 * the points after zs.  Returns 0, or -1 when out of memory. */
static int c2_walk(c2ctx *c, const double zs[3], const double ts[3], c2vec *out, int *end) {
  const ss_branch_opts *o = c->b.o;
  double z0[3], d[3], h = o->h0;
  memcpy(z0, zs, sizeof z0), memcpy(d, ts, sizeof d);
  double om_start = c->om;
  for (;;) {
    if (o->stop && *o->stop) return *end = SS_CEND_POINTS, 0;
    if ((int)out->n >= o->max_points) return *end = SS_CEND_POINTS, 0;
    double he = h;
    if (fabs(d[0]) * he > o->max_dxi) he = o->max_dxi / fabs(d[0]);
    for (int k = 1; k < 3; k++) {
      double cap = 2 * o->max_dx;
      if (k == 2 && o->min_points2 > 1)
        cap = fmin(cap, (c->lim[2][1] - c->lim[2][0]) / (o->min_points2 - 1));
      if (fabs(d[k]) * he > cap) he = cap / fabs(d[k]);
    }
    double z[3], t[3];
    for (int k = 0; k < 3; k++) z[k] = z0[k] + he * d[k];
    /* crossing a limit: land on it (that coordinate held there) */
    int lk = -1;
    double lv = 0;
    for (int k = 2; k >= 1 && lk < 0; k--) {
      if (z[k] > c->lim[k][1]) lk = k, lv = c->lim[k][1];
      else if (z[k] < c->lim[k][0]) lk = k, lv = c->lim[k][0];
    }
    if (lk > 0 && d[lk] != 0) {
      double hl = (lv - z0[lk]) / d[lk], om_keep = c->om;
      for (int k = 0; k < 3; k++) z[k] = z0[k] + hl * d[k];
      z[lk] = lv;
      if (c2_correct(c, z0, d, 0, lk, z) >= 0 && fabs(z[0] - z0[0] - hl * d[0]) < END_JUMP * o->max_dxi) {
        double im, E[2];
        if (c->kind == SS_SP_HOPF && c2_eval(c, z, E, &im) == 0) c->om = im;
        if (c2_push(c, out, z)) return -1;
        return *end = lk == 2 ? SS_CEND_LIMIT2 : SS_CEND_LIMIT1, 0;
      }
      c->om = om_keep;
      h = 0.5 * he;
      if (h < o->h_min) return *end = SS_CEND_STEP, 0;
      continue;
    }
    int it = c2_correct(c, z0, d, he, -1, z);
    int ok = it >= 0 && c2_tangent(c, z, d, t) == 0 &&
             (t[0] * d[0] + t[1] * d[1] + t[2] * d[2] >= cos(MAX_TURN) || he <= o->h_min);
    double im = 0, E[2];
    if (ok && c->kind == SS_SP_HOPF) ok = c2_eval(c, z, E, &im) == 0;
    if (!ok) {
      h = 0.5 * he;
      if (h < o->h_min)
        return *end = c->kind == SS_SP_HOPF && c->om < REAL_FAIL * om_start ? SS_CEND_REAL : SS_CEND_STEP, 0;
      continue;
    }
    if (c->kind == SS_SP_HOPF) c->om = im;
    if (c2_push(c, out, z)) return -1;
    if (exp(z[0]) < o->sigma_min) return *end = SS_CEND_FLAT, 0;
    if (c->kind == SS_SP_HOPF && im < REAL_END * om_start) return *end = SS_CEND_REAL, 0;
    memcpy(z0, z, sizeof z0), memcpy(d, t, sizeof d);
    h = it <= GROW_ITERS ? fmin(2 * he, o->h_max) : it <= KEEP_ITERS ? he : 0.5 * he;
    if (h < o->h_min) h = o->h_min;
  }
}

/* The point of curve cv at p2 = x2 nearest x1 (a fixed-p2 Newton from each
 * bracketing segment); 0 when found. */
static int c2_at(c2ctx *c, const ss_curve2 *cv, double x2, double x1, double freq, double *x1c) {
  int found = -1;
  for (size_t i = 0; i + 1 < cv->n; i++) {
    const ss_curve2_point *a = &cv->pt[i], *b = &cv->pt[i + 1];
    if ((a->x2 - x2) * (b->x2 - x2) > 0) continue;
    double f = b->x2 != a->x2 ? (x2 - a->x2) / (b->x2 - a->x2) : 0;
    double sa = fabs(a->s) - ss_law_flat(&c->b.p), sb = fabs(b->s) - ss_law_flat(&c->b.p);
    if (!(sa > 0 && sb > 0)) continue;
    double z[3] = {log(sa) + f * (log(sb) - log(sa)), (a->x1 + f * (b->x1 - a->x1)) / c->X1,
                   x2 / c->X2};
    double zero[3] = {0, 0, 0};
    c->om = 2 * M_PI * (a->freq + f * (b->freq - a->freq));
    if (c2_correct(c, z, zero, 0, 2, z) < 0) continue;
    double xv = z[1] * c->X1, E[2], im = 0;
    if (c->kind == SS_SP_HOPF && (c2_eval(c, z, E, &im) || fabs(im / (2 * M_PI) - freq) > FREQ_SAME * freq))
      continue;
    if (found < 0 || fabs(xv - x1) < fabs(*x1c - x1)) *x1c = xv, found = 0;
  }
  return found;
}

static void curves_free(ss_bif2 *b) {
  for (int i = 0; i < b->ncurves; i++) free(b->curves[i].pt);
  free(b->curves);
  b->curves = NULL, b->ncurves = 0;
}

void ss_bif2_free(ss_bif2 *b) {
  if (!b) return;
  free(b->pt);
  b->pt = NULL, b->n = 0;
  curves_free(b);
}

static void c2_init(c2ctx *c, const ss_params *p, const ss_branch_opts *o, const ss_bif2 *out) {
  memset(c, 0, sizeof *c);
  c->b.p = *p, c->b.o = o, c->b.Fs = p->r * p->Q, c->b.dir = 1;
  c->p1 = out->p1, c->p2 = out->p2;
  c->X1 = fmax(fmax(fabs(out->from1), fabs(out->to1)), out->to1 - out->from1);
  c->X2 = fmax(fmax(fabs(out->from2), fabs(out->to2)), out->to2 - out->from2);
  c->lim[1][0] = out->from1 / c->X1, c->lim[1][1] = out->to1 / c->X1;
  c->lim[2][0] = out->from2 / c->X2, c->lim[2][1] = out->to2 / c->X2;
}

/* Continues the curve through row point r; appends it to out->curves. */
static int c2_from(const ss_params *p, const ss_branch_opts *o, ss_bif2 *out, const ss_bif2_point *r,
                   ss_error *err) {
  c2ctx c;
  c2_init(&c, p, o, out);
  c.b.dir = r->dir, c.kind = r->kind;
  c.om = c.om0 = r->kind == SS_SP_HOPF ? 2 * M_PI * r->freq : 1;
  if (ss_param_set(&c.b.p, c.p2, r->x2, NULL)) return SS_OK;
  double sigma = fabs(r->s) - ss_law_flat(&c.b.p);
  if (!(sigma > 0)) return SS_OK;
  double z[3] = {log(sigma), r->x1 / c.X1, r->x2 / c.X2}, zero[3] = {0, 0, 0}, t[3];
  if (c2_correct(&c, z, zero, 0, 2, z) < 0 || c2_tangent(&c, z, NULL, t)) return SS_OK;
  double om_s = c.om;
  c2vec fw = {0}, bw = {0}, one = {0};
  int ef = SS_CEND_LIMIT2, eb = SS_CEND_LIMIT2;
  int bad = c2_walk(&c, z, t, &fw, &ef);
  double tb[3] = {-t[0], -t[1], -t[2]};
  c.om = om_s;
  if (!bad) bad = c2_walk(&c, z, tb, &bw, &eb);
  c.om = om_s;
  if (!bad) bad = c2_push(&c, &one, z);
  ss_curve2 cv = {r->kind, r->dir, fw.n + bw.n + 1, NULL, {eb, ef}};
  cv.pt = bad ? NULL : malloc(cv.n * sizeof *cv.pt);
  ss_curve2 *nc = cv.pt ? realloc(out->curves, (size_t)(out->ncurves + 1) * sizeof *nc) : NULL;
  if (!nc) {
    free(fw.v), free(bw.v), free(one.v), free(cv.pt);
    return ss_error_set(err, SS_ENOMEM, "out of memory for a two-parameter curve");
  }
  out->curves = nc;
  size_t m = 0;
  for (size_t j = bw.n; j-- > 0;) cv.pt[m++] = bw.v[j];
  cv.pt[m++] = one.v[0];
  for (size_t j = 0; j < fw.n; j++) cv.pt[m++] = fw.v[j];
  free(fw.v), free(bw.v), free(one.v);
  if (cv.n > 1 && cv.pt[cv.n - 1].x2 < cv.pt[0].x2) {
    for (size_t j = 0; j < cv.n / 2; j++) {
      ss_curve2_point tp = cv.pt[j];
      cv.pt[j] = cv.pt[cv.n - 1 - j], cv.pt[cv.n - 1 - j] = tp;
    }
    int te = cv.end[0];
    cv.end[0] = cv.end[1], cv.end[1] = te;
  }
  out->curves[out->ncurves++] = cv;
  return SS_OK;
}

/* Assigns each row point its curve (continuing a new one from a point that
 * none passes through), and the largest deviation between the two. */
static int curves_through(const ss_params *p, const ss_branch_opts *o, ss_bif2 *out, ss_error *err) {
  c2ctx c;
  c2_init(&c, p, o, out);
  out->max_dev = 0;
  for (size_t i = 0; i < out->n; i++) {
    ss_bif2_point *r = &out->pt[i];
    r->curve = -1;
    for (int pass = 0; pass < 2 && r->curve < 0; pass++) {
      for (int k = 0; k < out->ncurves && r->curve < 0; k++) {
        const ss_curve2 *cv = &out->curves[k];
        if (cv->kind != r->kind || cv->dir != r->dir) continue;
        c.kind = cv->kind, c.b.dir = cv->dir;
        c.om0 = cv->kind == SS_SP_HOPF ? 2 * M_PI * r->freq : 1;
        c.b.p = *p;
        double x1c;
        if (c2_at(&c, cv, r->x2, r->x1, r->freq, &x1c) == 0 && fabs(x1c - r->x1) < ON_CURVE * c.X1) {
          r->curve = k;
          out->max_dev = fmax(out->max_dev, fabs(x1c - r->x1));
        }
      }
      if (r->curve < 0 && pass == 0) {
        int rc = c2_from(p, o, out, r, err);
        if (rc) return rc;
      }
    }
  }
  return SS_OK;
}

int ss_branch_bif2(const ss_params *p, const ss_param_info *p1, double from1, double to1,
                   const ss_param_info *p2, double from2, double to2, int n2,
                   const ss_branch_opts *o, ss_bif2 *out, ss_error *err) {
  memset(out, 0, sizeof *out);
  int rc = ss_branch_param_ok(p1, err);
  if (!rc) rc = ss_branch_param_ok(p2, err);
  if (!rc) rc = ss_params_need_plain(p, "fold and Hopf curves", err);
  if (rc) return rc;
  if (p1 == p2)
    return ss_error_set(err, SS_EINVAL, "%s twice: the two parameters must differ", p1->name);
  if (n2 < 1 || n2 > MAX_ROWS)
    return ss_error_set(err, SS_EINVAL, "%d rows of %s: accepted 1 .. %d", n2, p2->name, MAX_ROWS);
  if (!(isfinite(from2) && isfinite(to2)) || (n2 > 1 && !(from2 < to2)))
    return ss_error_set(err, SS_EINVAL, "%s from %g to %g: expected finite values with FROM < TO",
                        p2->name, from2, to2);
  out->p1 = p1, out->p2 = p2;
  out->from1 = from1, out->to1 = to1, out->from2 = from2, out->to2 = to2, out->n2 = n2;
  size_t cap = 0;
  for (int j = 0; j < n2; j++) {
    double x2 = n2 == 1 ? from2 : j == n2 - 1 ? to2 : from2 + (to2 - from2) * j / (n2 - 1);
    ss_params q = *p;
    if ((rc = ss_param_set(&q, p2, x2, err))) goto fail;
    ss_branches B;
    rc = ss_branch_steady(&q, p1, from1, to1, o, &B, err);
    if (rc) {
      ss_branches_free(&B);
      goto fail;
    }
    size_t first = out->n;
    for (int i = 0; i < B.nsp; i++) {
      const ss_branch_special *sp = &B.sp[i];
      if (out->n == cap) {
        cap = cap ? 2 * cap : SPECIALS_FIRST;
        ss_bif2_point *nv = realloc(out->pt, cap * sizeof *nv);
        if (!nv) {
          ss_branches_free(&B);
          rc = ss_error_set(err, SS_ENOMEM, "out of memory for the two-parameter curves");
          goto fail;
        }
        out->pt = nv;
      }
      ss_bif2_point *r = &out->pt[out->n++];
      memset(r, 0, sizeof *r);
      r->kind = sp->kind;
      r->row = j;
      r->dir = B.b[sp->branch].dir;
      r->x1 = sp->x, r->x2 = x2, r->s = sp->s, r->freq = sp->freq;
    }
    /* modes and crossings (the row's points are in order of p1) */
    for (size_t a = first; a < out->n; a++) {
      ss_bif2_point *r = &out->pt[a];
      if (r->kind == SS_SP_HOPF) {
        int higher = 0; /* distinct higher frequencies before this one's group */
        for (size_t b = first; b < out->n; b++) {
          const ss_bif2_point *q = &out->pt[b];
          if (q->kind != SS_SP_HOPF || q->dir != r->dir || !(q->freq > r->freq * (1 + FREQ_SAME))) continue;
          int dupl = 0; /* count each group once: its first member in p1 order */
          for (size_t e = first; e < b && !dupl; e++)
            dupl = out->pt[e].kind == SS_SP_HOPF && out->pt[e].dir == q->dir &&
                   fabs(out->pt[e].freq - q->freq) <= FREQ_SAME * q->freq;
          higher += !dupl;
        }
        r->mode = higher;
      }
      for (size_t b = first; b < a; b++) {
        const ss_bif2_point *q = &out->pt[b];
        if (q->kind == r->kind && q->dir == r->dir &&
            (r->kind == SS_SP_FOLD || fabs(q->freq - r->freq) <= FREQ_SAME * r->freq))
          r->crossing++;
      }
    }
    ss_branches_free(&B);
  }
  for (size_t i = 0; i < out->n; i++) out->pt[i].curve = -1;
  ss_branch_opts od;
  if (!o) ss_branch_opts_default(&od), o = &od;
  if (n2 > 1 && (rc = curves_through(p, o, out, err))) goto fail;
  if (o->stop && *o->stop) {
    rc = ss_error_set(err, SS_EINTR, "stopped");
    goto fail;
  }
  return SS_OK;
fail:
  ss_bif2_free(out);
  return rc;
}
