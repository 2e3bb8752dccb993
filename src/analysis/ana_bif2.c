/* Bifurcations of the stick-slip cycles continued in two parameters (stickslip/bif2.h): the
 * section map of the shooting with its variational derivative, the defining systems of folds
 * of cycles (LPC), period doublings (PD) and Neimark-Sacker points (NS) on it, Newton with a
 * pseudo-arclength condition in (x, p1, p2), and the codimension-two points along the
 * curves. */
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ana_internal.h"
#include "stickslip/bif2.h"
#include "stickslip/drive.h"
#include "stickslip/sweep.h"
#include "stickslip/system.h"

#define NR SS_ORBIT_NRED
#define NM (NR + 2)  /* unknowns at most: the free coordinates, p1, p2 */
/* the smallest coordinate scales: rad, rad/s (as the shooting's) */
#define SCALE_ANGLE 1e-6
#define SCALE_RATE 1e-4
/* differences: the x columns of the multiplier condition by a forward step of X_FD times the
 * coordinate's scale; the parameter columns by central steps of P_FD max(|p|, its scale), or,
 * when the start does not converge with those and both parameters have the sim layer's
 * sensitivities (the seam then gives dA/dp alone), of PA_FD: 1e-4 of M0 is 1.5 Nm, wider than
 * the period-1 window of the irregular region at Km -10000, where the PD curve starts 0.07 Nm
 * from a crossing-sliding, and the differences of A across it made that start fail */
#define X_FD 1e-4
#define P_FD 1e-4
#define PA_FD 1e-6
/* step control along a curve: grow by DS_GROW after at most FAST_ITERS corrector iterations,
 * halve after a failure; a tangent that turns by more than MAX_TURN rad halves the step */
#define DS_GROW 1.5
#define FAST_ITERS 2
#define MAX_TURN 0.35
/* the corrector's chord Jacobian is kept for up to REUSE points in a row */
#define REUSE 2
/* the start: the critical multiplier must lie within START_MU of +1, -1 or the unit circle */
#define START_MU 1e-3
/* NS: the pair counts as real (the curve ends at R1 / R2) when its angle is within REAL_ANGLE
 * of 0 or pi */
#define REAL_ANGLE 0.02
/* a walk moves onto a new level section at most this often (where the modes on it change) */
#define MAX_RESECT 8

void ss_c2c_opts_default(ss_c2c_opts *o) {
  memset(o, 0, sizeof *o);
  o->from1 = o->to1 = NAN;
  o->from2 = o->to2 = NAN;
  o->ds = 0.02;
  o->ds_min = 1e-4;
  o->ds_max = 0.04;
  o->max_points = 200;
  o->tol = 1e-6;
  o->gtol = 1e-6;
  o->max_iter = 6;
  o->start_shift = 1e-3;
  o->amp_min = 1e-4;
  o->threads = 2;
  o->stop_after[0] = o->stop_after[1] = -1;
}

void ss_c2c_free(ss_c2c_curve *c) {
  if (!c) return;
  free(c->pt);
  c->pt = NULL;
  c->n = 0;
}

const char *ss_c2c_kind_name(int kind) {
  return kind == SS_C2C_LPC ? "LPC" : kind == SS_C2C_NS ? "NS" : kind == SS_C2C_PD ? "PD" : "?";
}

const char *ss_c2c_special_name(int kind) {
  static const char *const n[] = {"?", "R1", "R2", "R3", "R4", "LPNS", "LPPD", "CP", "NSNS",
                                  "GH", "EV"};
  return kind >= 1 && kind <= SS_C2S_EVENTS ? n[kind] : "?";
}

const char *ss_c2c_end_name(int end) {
  switch (end) {
  case SS_C2E_LIMIT2: return "range of p2";
  case SS_C2E_LIMIT1: return "range of p1";
  case SS_C2E_STEP: return "lost (smallest step)";
  case SS_C2E_POINTS: return "point limit";
  case SS_C2E_MODES: return "section modes change";
  case SS_C2E_REAL: return "pair turns real";
  case SS_C2E_SMALL: return "cycle shrinks";
  case SS_C2E_STOP: return "stopped";
  default: return "?";
  }
}

int ss_c2c_branch_kind(int kind) {
  return kind == SS_C2C_LPC ? SS_CP_FOLD : kind == SS_C2C_NS ? SS_CP_NS : kind == SS_C2C_PD ? SS_CP_PD : -1;
}

/* ---- reduced coordinates (as the shooting's, orbit.h: the rigid-body rotation removed) ---- */

static void reduce(const ss_params *p, const double *y, double x[NR]) {
  x[0] = y[SS_TH2] - y[SS_TH1];
  x[1] = y[SS_THR] - p->u * y[SS_TH2];
  x[2] = y[SS_Z1];
  x[3] = y[SS_Z2];
  x[4] = y[SS_ZR];
}

static void lift(const double x[NR], double y[SS_NY]) {
  memset(y, 0, sizeof(double) * SS_NY);
  y[SS_TH1] = -x[0];
  y[SS_THR] = x[1];
  y[SS_Z1] = x[2];
  y[SS_Z2] = x[3];
  y[SS_ZR] = x[4];
}

/* The free coordinates: all but the section wheel's rate and the rates of wheels stuck on
 * the section. */
static int free_coords(const ss_section *sec, const ss_sim_state *s, int idx[NR]) {
  int n = 0;
  for (int i = 0; i < NR; i++) {
    if ((i == 2 || i == 3) && (i - 2 == sec->wheel || s->mode[i - 2] == SS_STUCK)) continue;
    idx[n++] = i;
  }
  return n;
}

/* ---- one pass of the section map ------------------------------------------------------------ */

/* A drive description's curve (ss_sys_c2c_continue; NULL: the paper's drive of a table): the
 * drive at the start, its two parameters by name, its equations there (their reduction: the
 * parameters continued do not change it) and the reduced coordinates' sizes. */
typedef struct c2sys {
  ss_drive d;
  const char *name[2];
  ss_system sys;
  int nr, nang, iz1;
  int npar;             /* 2: both parameters have the sim layer's sensitivities (par) */
  ss_sys_par par[2];
} c2sys;

/* The equations' parameter (system.h) that the description's parameter `name` is: an elastic
 * link's k or c, a motor's M0 or Km, a contact's load (an alias over several elements, a
 * rigid link, a ratio, an inertia, a law's own parameter: none, 0). */
static int sys_par_of(const ss_drive *d, const char *name, ss_sys_par *q) {
  ss_drive_ref r;
  ss_error e;
  if (ss_drive_find(d, name, &r, &e)) return 0;
  for (int i = 0; i < d->n_aliases; i++)
    if (strcmp(d->alias[i].name, name) == 0 && d->alias[i].n != 1) return 0;
  memset(q, 0, sizeof *q);
  if (r.kind == SS_DE_SHAFT || r.kind == SS_DE_GEAR) {
    if (d->link[r.index].rigid || r.key > 1) return 0;
    int li = 0;
    for (int k = 0; k < r.index; k++) li += !d->link[k].rigid;
    q->kind = r.key == 0 ? SS_SP_LINK_K : SS_SP_LINK_C, q->index = li;
    return 1;
  }
  if (r.kind == SS_DE_MOTOR) {
    q->kind = r.key == 0 ? SS_SP_MOTOR_M0 : SS_SP_MOTOR_KM, q->index = r.index;
    return 1;
  }
  if (r.kind == SS_DE_CONTACT && r.key == 1) {
    q->kind = SS_SP_LOAD, q->index = r.index;
    return 1;
  }
  return 0;
}

typedef struct pass_in {
  const ss_params *base;
  const c2sys *ds;           /* a description's (NULL: the paper's drive of base) */
  const ss_sys_state *g0;    /* its section state's discrete part */
  const ss_param_info *pi[2];
  double pv[2];              /* the two parameters' values (pi NULL: not set) */
  const ss_sim_state *s0;    /* the section state's discrete part */
  const ss_section *sec;
  int k;
  double x[NR];              /* the full reduced state */
  int variational;
  int sens;                  /* with variational: the forward parameter sensitivities of
                                pi[0], pi[1] (the sim layer's), dP/dp of the section map */
} pass_in;

typedef struct pass_out {
  int rc;
  ss_error err;
  double x1[NR];
  double D[NR * NR];         /* the reduced section map's derivative */
  double period;
  double lo[NR], hi[NR];     /* the reduced coordinates' ranges (at the steps' ends) */
  int nstick[2], nevents, same_modes;
  int have_sens;             /* dPs holds the sensitivities' dP/dp (reduced) */
  double dPs[2][NR];
  ss_stats st;
} pass_out;

typedef struct range_ud {
  const ss_params *p;
  const ss_system *sys; /* a description's (NULL: the paper's drive of p) */
  double *lo, *hi;
} range_ud;

static int range_step(void *ud, const ss_integrator *it, double t0, double t1) {
  (void)t0;
  range_ud *r = ud;
  double y[SS_SYS_NY_MAX], x[NR] = {0};
  if (ss_integrator_dky(it, t1, 0, y)) return SS_OK;
  if (r->sys) ssi_sys_reduce(r->sys, y, x);
  else reduce(r->p, y, x);
  for (int i = 0; i < NR; i++) r->lo[i] = fmin(r->lo[i], x[i]), r->hi[i] = fmax(r->hi[i], x[i]);
  return SS_OK;
}

static void run_pass_sys(const pass_in *in, pass_out *out);

/* The pass's k returns to the section, the coordinates' ranges observed on the way. */
static void advance_returns(ss_integrator *it, const pass_in *in, range_ud *ru, pass_out *out) {
  ss_integrator_set_observer(it, range_step, NULL, ru);
  ss_orbit_opts oo;
  ss_orbit_opts_default(&oo);
  int why = SS_ADV_END, n = 0;
  while (n < in->k) {
    out->rc = ss_integrator_advance(it, oo.t_return_max * in->k, in->sec, NULL, &why, &out->err);
    if (out->rc || why != SS_ADV_SECTION) break;
    n++;
  }
  if (!out->rc && n < in->k)
    out->rc = ss_error_set(&out->err, SS_ENOTFOUND, "no return to the section within %g s",
                           oo.t_return_max * in->k);
}

static void run_pass(const pass_in *in, pass_out *out) {
  if (in->ds) {
    run_pass_sys(in, out);
    return;
  }
  memset(out, 0, sizeof *out);
  ss_params q = *in->base;
  for (int j = 0; j < 2; j++)
    if (in->pi[j] && (out->rc = ss_param_set(&q, in->pi[j], in->pv[j], &out->err))) return;
  ss_sim_state s = *in->s0;
  s.t = 0;
  lift(in->x, s.y);
  ss_integrator *it = NULL;
  if ((out->rc = ss_integrator_new(&q, &s, in->variational, &it, &out->err))) return;
  int sens = 0;
  if (in->sens && in->variational && in->pi[0] && in->pi[1]) {
    ss_sys_par par[2] = {{.kind = SS_SP_TABLE, .index = -1, .pi = in->pi[0]},
                         {.kind = SS_SP_TABLE, .index = -1, .pi = in->pi[1]}};
    ss_error e2;
    /* a parameter without an analytic derivative: the differences of the seam instead */
    sens = ss_integrator_set_param_sens(it, 2, par, NULL, &e2) == SS_OK;
  }
  for (int i = 0; i < NR; i++) out->lo[i] = INFINITY, out->hi[i] = -INFINITY;
  range_ud ru = {&q, NULL, out->lo, out->hi};
  advance_returns(it, in, &ru, out);
  if (!out->rc) {
    const ss_sim_state *end = ss_integrator_state(it);
    out->period = end->t;
    reduce(&q, end->y, out->x1);
    out->same_modes = end->mode[0] == s.mode[0] && end->mode[1] == s.mode[1];
    size_t nev;
    const ss_event *ev = ss_integrator_events(it, &nev);
    for (size_t i = 0; i < nev; i++) {
      if (ev[i].kind == SS_EV_STICK) out->nstick[ev[i].wheel]++;
      out->nevents += ev[i].kind != SS_EV_ARM;
    }
    if (in->variational) {
      double Phi[SS_NX * SS_NX], Pc[SS_NX * SS_NX];
      ss_integrator_fundamental(it, Phi, Pc);
      ssi_paper_reduce_map(&q, Pc, out->D); /* as the shooting */
      double Sx[SS_NX * 2], Sp[SS_NX * 2];
      if (sens && ss_integrator_param_sens(it, Sx, Sp) == SS_OK) {
        for (int j = 0; j < 2; j++) {
          double col[SS_NY] = {0};
          for (int i = 0; i < SS_NX; i++) col[i] = Sp[i * 2 + j];
          reduce(&q, col, out->dPs[j]);
        }
        out->have_sens = 1;
      }
    }
  }
  out->st = *ss_integrator_stats(it);
  ss_integrator_free(it);
}

/* One pass on a description: its equations at the pass's values, the reduction the
 * shooting's; dP/dp by the seam's differences (no sensitivities). */
static void run_pass_sys(const pass_in *in, pass_out *out) {
  memset(out, 0, sizeof *out);
  const c2sys *ds = in->ds;
  ss_drive *d = malloc(sizeof *d);
  ss_system *sys = malloc(sizeof *sys);
  int nx = 2 * ds->sys.n, nr = ds->nr;
  double *Phi = malloc(sizeof(double) * (size_t)(2 * nx * nx + nr * nr));
  ss_integrator *it = NULL;
  if (!d || !sys || !Phi) {
    out->rc = ss_error_set(&out->err, SS_ENOMEM, "out of memory");
    goto done;
  }
  *d = ds->d;
  for (int j = 0; j < 2; j++)
    if (in->pi[j] && (out->rc = ss_drive_set(d, ds->name[j], in->pv[j], &out->err))) goto done;
  if ((out->rc = ss_system_build_ctl(d, (int)in->base->friction, in->base->eps, in->base, sys,
                                     &out->err)))
    goto done;
  if (ssi_sys_reduction(sys, NULL, NULL) != nr) {
    out->rc = ss_error_set(&out->err, SS_EINVAL, "the reduced coordinates change with %s",
                           ds->name[0]);
    goto done;
  }
  ss_sys_state s = *in->g0;
  s.t = 0;
  ssi_sys_lift(sys, in->x, s.y);
  if ((out->rc = ss_sys_integrator_new(sys, in->base, &s, in->variational, &it, &out->err)))
    goto done;
  ss_error e2;
  int sens = in->sens && in->variational && in->pi[0] && in->pi[1] && ds->npar == 2 &&
             ss_integrator_set_param_sens(it, 2, ds->par, NULL, &e2) == SS_OK;
  for (int i = 0; i < NR; i++) out->lo[i] = i < nr ? INFINITY : 0, out->hi[i] = i < nr ? -INFINITY : 0;
  range_ud ru = {in->base, sys, out->lo, out->hi};
  advance_returns(it, in, &ru, out);
  if (!out->rc) {
    const ss_sys_state *end = ss_integrator_sys_state(it);
    out->period = end->t;
    ssi_sys_reduce(sys, end->y, out->x1);
    out->same_modes = 1;
    for (int c = 0; c < sys->nc; c++) out->same_modes &= end->mode[c] == s.mode[c];
    size_t nev;
    const ss_event *ev = ss_integrator_events(it, &nev);
    for (size_t i = 0; i < nev; i++) {
      if (ev[i].kind == SS_EV_STICK && ev[i].wheel < 2) out->nstick[ev[i].wheel]++;
      out->nevents += ev[i].kind != SS_EV_ARM;
    }
    if (in->variational) {
      double *Pc = Phi + nx * nx, *Dr = Pc + nx * nx;
      ss_integrator_fundamental(it, Phi, Pc);
      ssi_sys_reduce_map(sys, Pc, Dr);
      for (int i = 0; i < nr; i++)
        for (int j = 0; j < nr; j++) out->D[i * NR + j] = Dr[i * nr + j];
      /* the sensitivities' dP/dp: Phi's storage, nx x 2 */
      if (sens && ss_integrator_param_sens(it, Phi, Pc) == SS_OK) {
        for (int j = 0; j < 2; j++) {
          double col[SS_SYS_NY_MAX] = {0};
          for (int i = 0; i < nx; i++) col[i] = Pc[i * 2 + j];
          ssi_sys_reduce(sys, col, out->dPs[j]);
        }
        out->have_sens = 1;
      }
    }
  }
done:
  if (it) {
    out->st = *ss_integrator_stats(it);
    ss_integrator_free(it);
  }
  free(d), free(sys), free(Phi);
}

/* Runs n passes on up to `threads` threads. */
typedef struct pool {
  const pass_in *in;
  pass_out *out;
  int n, next;
  pthread_mutex_t mu;
} pool;

static void *pool_worker(void *arg) {
  pool *P = arg;
  for (;;) {
    pthread_mutex_lock(&P->mu);
    int i = P->next++;
    pthread_mutex_unlock(&P->mu);
    if (i >= P->n) return NULL;
    run_pass(&P->in[i], &P->out[i]);
  }
}

static void run_passes(const pass_in *in, pass_out *out, int n, int threads) {
  pool P = {in, out, n, 0, PTHREAD_MUTEX_INITIALIZER};
  pthread_t th[8];
  int nt = 0;
  for (int t = 1; t < threads && t < n && nt < 8; t++)
    if (pthread_create(&th[nt], NULL, pool_worker, &P) == 0) nt++;
  pool_worker(&P);
  for (int t = 0; t < nt; t++) pthread_join(th[t], NULL);
  pthread_mutex_destroy(&P.mu);
}

/* ---- the curve's context ------------------------------------------------------------------ */

typedef struct c2c {
  const ss_params *p;
  const ss_param_info *pi[2];
  int kind;
  ss_sim_state s0;      /* the section state's modes and arming */
  const c2sys *ds;      /* a description's curve (NULL: the paper's drive) */
  ss_sys_state g0;      /* its section state */
  int nang, iz1;        /* the reduced angles, the index of wheel 1's rate */
  ss_section sec;
  int k;
  int n, idx[NR];
  double xfix[NR];      /* the fixed coordinates' values */
  double sx[NR], sp[2]; /* scales */
  double lim[2][2];     /* the parameters' ranges */
  /* the multiplier condition: LPC/PD borders; NS the pair followed */
  double bb[NR], cc[NR];
  double mu_re, mu_im;
  int threads;
  const ss_c2c_opts *o;
  int iters, passes, mode_fail, range_fail;
  double pfd;           /* the parameter seam's relative step: P_FD or PA_FD */
  int sens_ok;          /* both parameters have the sensitivities */
  ss_stats st;
} c2c;

static double sigma_of(int kind) { return kind == SS_C2C_PD ? -1 : 1; }

static void add_stats(ss_stats *a, const ss_stats *b) {
  a->steps += b->steps, a->rhs_evals += b->rhs_evals, a->jac_evals += b->jac_evals;
  a->lin_setups += b->lin_setups, a->newton_iters += b->newton_iters;
  a->newton_fails += b->newton_fails, a->err_fails += b->err_fails;
  a->root_evals += b->root_evals, a->events += b->events, a->switches += b->switches;
  a->restarts += b->restarts;
}

/* The free block of a reduced map derivative. */
static void free_block(const c2c *c, const double *D, double *A) {
  for (int a = 0; a < c->n; a++)
    for (int b = 0; b < c->n; b++) A[a * c->n + b] = D[c->idx[a] * NR + c->idx[b]];
}

/* The bordered system [[A - sI, b], [c^T, 0]] [v; g] = [0; 1] (transposed: w); returns g,
 * NaN when singular.  v, w (may be NULL) receive the vectors. */
static double bordered(const c2c *c, const double *A, double *v, double *w) {
  int n = c->n, m = n + 1;
  double s = sigma_of(c->kind), g = NAN;
  for (int tr = 0; tr < 2; tr++) {
    if (tr && !w) break;
    double M[(NR + 1) * (NR + 1)], r[NR + 1] = {0}, z[NR + 1];
    for (int i = 0; i < n; i++) {
      for (int j = 0; j < n; j++) M[i * m + j] = (tr ? A[j * n + i] : A[i * n + j]) - s * (i == j);
      M[i * m + n] = tr ? c->cc[i] : c->bb[i];
      M[n * m + i] = tr ? c->bb[i] : c->cc[i];
    }
    M[n * m + n] = 0;
    r[n] = 1;
    if (ssi_solve(M, r, m, 0, z)) return NAN;
    if (!tr) g = z[n];
    double *out = tr ? w : v;
    if (out) memcpy(out, z, sizeof(double) * n);
  }
  return g;
}

/* The eigenvalues of the n x n matrix A sorted by modulus, descending. */
static int mults(int n, const double *A, double *re, double *im) {
  ss_eigen e[NR];
  if (ss_eigen_solve(A, n, e, NULL)) return -1;
  int ord[NR];
  for (int i = 0; i < n; i++) ord[i] = i;
  for (int i = 0; i < n; i++)
    for (int j = i + 1; j < n; j++)
      if (hypot(e[ord[j]].re, e[ord[j]].im) > hypot(e[ord[i]].re, e[ord[i]].im)) {
        int t = ord[i];
        ord[i] = ord[j], ord[j] = t;
      }
  for (int i = 0; i < n; i++) re[i] = e[ord[i]].re, im[i] = e[ord[i]].im;
  return 0;
}

/* NS: the eigenvalue with Im > 0 nearest the pair followed; -1 when A has no complex pair. */
static int ns_pair(const c2c *c, int n, const double *re, const double *im) {
  int best = -1;
  for (int i = 0; i < n; i++)
    if (im[i] > 1e-12 &&
        (best < 0 || hypot(re[i] - c->mu_re, im[i] - c->mu_im) <
                         hypot(re[best] - c->mu_re, im[best] - c->mu_im)))
      best = i;
  return best;
}

/* The multiplier condition at A; NaN when it cannot be evaluated. */
static double gfun(const c2c *c, const double *A) {
  if (c->kind != SS_C2C_NS) return bordered(c, A, NULL, NULL);
  double re[NR], im[NR];
  if (mults(c->n, A, re, im)) return NAN;
  int i = ns_pair(c, c->n, re, im);
  if (i < 0) return NAN;
  return re[i] * re[i] + im[i] * im[i] - 1;
}

/* ---- evaluation of the defining system ----------------------------------------------------- */

static void unscale(const c2c *c, const double *v, double x[NR], double pv[2]) {
  memcpy(x, c->xfix, sizeof(double) * NR);
  for (int a = 0; a < c->n; a++) x[c->idx[a]] = v[a] * c->sx[a];
  pv[0] = v[c->n] * c->sp[0];
  pv[1] = v[c->n + 1] * c->sp[1];
}

static void pin(const c2c *c, const double x[NR], const double pv[2], int var, pass_in *in) {
  memset(in, 0, sizeof *in);
  in->base = c->p;
  in->pi[0] = c->pi[0], in->pi[1] = c->pi[1];
  in->pv[0] = pv[0], in->pv[1] = pv[1];
  in->s0 = &c->s0;
  in->ds = c->ds;
  in->g0 = &c->g0;
  in->sec = &c->sec;
  in->k = c->k;
  memcpy(in->x, x, sizeof in->x);
  in->variational = var;
}

/* The parameter seam: the jobs that give dP/dp_j (and dA/dp_j) at (x, pv), two central
 * passes each (in[0..3]: p1 + h, p1 - h, p2 + h, p2 - h), and their step sizes. */
static void dparam_jobs(const c2c *c, const double x[NR], const double pv[2], pass_in *in,
                        double h[2]) {
  for (int j = 0; j < 2; j++) {
    h[j] = c->pfd * fmax(fabs(pv[j]), c->sp[j] * 1e-3);
    for (int sg = 0; sg < 2; sg++) {
      double q[2] = {pv[0], pv[1]};
      q[j] += sg ? -h[j] : h[j];
      pin(c, x, q, 1, &in[2 * j + sg]);
    }
  }
}

/* dP/dp_j (reduced, NR) and dA/dp_j (free block) from the seam's passes. */
static void dparam_finish(const c2c *c, const pass_out *out, const double h[2],
                          double dP[2][NR], double dA[2][NR * NR]) {
  for (int j = 0; j < 2; j++) {
    const pass_out *a = &out[2 * j], *b = &out[2 * j + 1];
    for (int i = 0; i < NR; i++) dP[j][i] = (a->x1[i] - b->x1[i]) / (2 * h[j]);
    double Aa[NR * NR], Ab[NR * NR];
    free_block(c, a->D, Aa);
    free_block(c, b->D, Ab);
    for (int i = 0; i < c->n * c->n; i++) dA[j][i] = (Aa[i] - Ab[i]) / (2 * h[j]);
  }
}

/* One point's evaluation: E (n + 1 scaled residuals), A (free block), the pass (end etc.),
 * and with J (not NULL) the Jacobian (n + 1) x (n + 2) in the scaled unknowns. */
static int evaluate(c2c *c, const double *v, double *E, double *A, pass_out *base, double *J,
                    ss_error *err) {
  int n = c->n, m = n + 2;
  double x[NR], pv[2];
  unscale(c, v, x, pv);
  for (int j = 0; j < 2; j++)
    if (pv[j] < c->lim[j][0] - 1e-12 * fabs(c->lim[j][0]) ||
        pv[j] > c->lim[j][1] + 1e-12 * fabs(c->lim[j][1]))
      return c->range_fail = 1 << j, ss_error_set(err, SS_ENOTFOUND, "%s = %g leaves its range", c->pi[j]->name, pv[j]);
  pass_in in[1 + NR + 4];
  pass_out *out = malloc(sizeof(pass_out) * (1 + NR + 4));
  if (!out) return ss_error_set(err, SS_ENOMEM, "out of memory");
  int nj = 1;
  pin(c, x, pv, 1, &in[0]);
  in[0].sens = J != NULL;
  double hx[NR], hp[2];
  if (J) {
    for (int b = 0; b < n; b++) {
      double xp[NR];
      memcpy(xp, x, sizeof xp);
      hx[b] = X_FD * c->sx[b];
      xp[c->idx[b]] += hx[b];
      pin(c, xp, pv, 1, &in[nj++]);
    }
    dparam_jobs(c, x, pv, &in[nj], hp);
    nj += 4;
  }
  run_passes(in, out, nj, J ? c->threads : 1);
  c->passes += nj;
  int rc = SS_OK;
  for (int i = 0; i < nj; i++) {
    add_stats(&c->st, &out[i].st);
    if (!rc && out[i].rc) rc = out[i].rc, *err = out[i].err;
    if (!rc && !out[i].same_modes) {
      c->mode_fail = 1;
      rc = ss_error_set(err, SS_ENOTFOUND, "the wheels' modes on the section change at %s = %g, "
                        "%s = %g", c->pi[0]->name, pv[0], c->pi[1]->name, pv[1]);
    }
  }
  if (rc) {
    free(out);
    return rc;
  }
  *base = out[0];
  free_block(c, out[0].D, A);
  for (int a = 0; a < n; a++) E[a] = (out[0].x1[c->idx[a]] - x[c->idx[a]]) / c->sx[a];
  double g0 = gfun(c, A);
  E[n] = g0;
  if (!isfinite(g0)) {
    free(out);
    return ss_error_set(err, SS_ENOTFOUND, "the multiplier condition cannot be evaluated at %s = "
                        "%g, %s = %g (%s)", c->pi[0]->name, pv[0], c->pi[1]->name, pv[1],
                        c->kind == SS_C2C_NS ? "no complex pair" : "singular bordered system");
  }
  if (J) {
    for (int a = 0; a < n; a++)
      for (int b = 0; b < n; b++) J[a * m + b] = (A[a * n + b] - (a == b)) * c->sx[b] / c->sx[a];
    for (int b = 0; b < n; b++) {
      double Ab[NR * NR];
      free_block(c, out[1 + b].D, Ab);
      double gb = gfun(c, Ab);
      J[n * m + b] = (gb - g0) / hx[b] * c->sx[b];
    }
    double dP[2][NR], dA[2][NR * NR];
    dparam_finish(c, &out[1 + n], hp, dP, dA);
    if (out[0].have_sens) memcpy(dP, out[0].dPs, sizeof dP);
    for (int j = 0; j < 2; j++) {
      for (int a = 0; a < n; a++) J[a * m + n + j] = dP[j][c->idx[a]] * c->sp[j] / c->sx[a];
      /* dg/dp_j = g(A + h dA) - g(A - h dA) over 2h: g of the matrices at p +- h */
      double Aa[NR * NR], Ab[NR * NR];
      free_block(c, out[1 + n + 2 * j].D, Aa);
      free_block(c, out[1 + n + 2 * j + 1].D, Ab);
      J[n * m + n + j] = (gfun(c, Aa) - gfun(c, Ab)) / (2 * hp[j]) * c->sp[j];
    }
    for (int i = 0; i < (n + 1) * m; i++)
      if (!isfinite(J[i])) {
        free(out);
        return ss_error_set(err, SS_ENOTFOUND, "the Jacobian is not finite");
      }
  }
  free(out);
  return SS_OK;
}

/* Newton on E = 0 with the last row: t . (v - vp) = 0 (fix < 0) or v[fix] held.  From vp;
 * on success v, its A and pass, and J (the chord Jacobian, at the first iterate; reuse: J
 * holds one from before, kept). */
static int correct(c2c *c, const double *vp, const double *t, int fix, double *v, double *A,
                   pass_out *ps, double *J, int reuse, int *iters, ss_error *err) {
  int n = c->n, m = n + 2;
  memcpy(v, vp, sizeof(double) * m);
  double E[NR + 1];
  for (int it = 0; it < c->o->max_iter; it++) {
    int rc = evaluate(c, v, E, A, ps, it == 0 && !reuse ? J : NULL, err);
    if (rc) return rc;
    c->iters++;
    double worst = 0;
    for (int a = 0; a < n; a++) worst = fmax(worst, fabs(E[a]));
    if (it > 0 && worst <= c->o->tol && fabs(E[n]) <= c->o->gtol) {
      *iters = it;
      return SS_OK;
    }
    double M[NM * NM], r[NM], d[NM];
    for (int a = 0; a <= n; a++) {
      for (int j = 0; j < m; j++) M[a * m + j] = J[a * m + j];
      r[a] = -E[a];
    }
    for (int j = 0; j < m; j++) M[(n + 1) * m + j] = fix < 0 ? t[j] : (j == fix);
    double arc = 0;
    if (fix < 0)
      for (int j = 0; j < m; j++) arc += t[j] * (v[j] - vp[j]);
    r[n + 1] = -arc;
    if (ssi_solve(M, r, m, 0, d)) return ss_error_set(err, SS_ENOTFOUND, "singular corrector matrix");
    double big = 0;
    for (int j = 0; j < m; j++) v[j] += d[j], big = fmax(big, fabs(d[j]));
    if (!(big < 1)) return ss_error_set(err, SS_ENOTFOUND, "the corrector diverges");
  }
  return ss_error_set(err, SS_ENOTFOUND, "the corrector did not converge in %d iterations "
                      "(residual %.3g, condition %.3g)", c->o->max_iter, fabs(E[0]), E[n]);
}

/* The unit tangent of the curve at the Jacobian J, oriented along prev (NULL: +p2). */
static int tangent(const c2c *c, const double *J, const double *prev, double *t) {
  int n = c->n, m = n + 2;
  double M[NM * NM], r[NM] = {0};
  memcpy(M, J, sizeof(double) * (n + 1) * m);
  for (int j = 0; j < m; j++) M[(n + 1) * m + j] = prev ? prev[j] : (j == n + 1);
  r[n + 1] = 1;
  if (ssi_solve(M, r, m, 0, t)) return -1;
  double nn = 0, dot = 0;
  for (int j = 0; j < m; j++) nn += t[j] * t[j];
  nn = sqrt(nn);
  for (int j = 0; j < m; j++) t[j] /= nn, dot += t[j] * (prev ? prev[j] : (j == n + 1));
  if (dot < 0)
    for (int j = 0; j < m; j++) t[j] = -t[j];
  return 0;
}

/* New borders (LPC, PD) or the pair followed (NS) from the accepted point's A. */
static void renew(c2c *c, const double *A) {
  if (c->kind == SS_C2C_NS) {
    double re[NR], im[NR];
    if (mults(c->n, A, re, im) == 0) {
      int i = ns_pair(c, c->n, re, im);
      if (i >= 0) c->mu_re = re[i], c->mu_im = im[i];
    }
    return;
  }
  double v[NR], w[NR];
  if (!isfinite(bordered(c, A, v, w))) return;
  double nv = 0, nw = 0;
  for (int i = 0; i < c->n; i++) nv += v[i] * v[i], nw += w[i] * w[i];
  nv = sqrt(nv), nw = sqrt(nw);
  if (!(nv > 0 && nw > 0)) return;
  for (int i = 0; i < c->n; i++) c->cc[i] = v[i] / nv, c->bb[i] = w[i] / nw;
}

/* First borders: the singular vectors of A - sI of the smallest singular value. */
static void borders_init(c2c *c, const double *A) {
  int n = c->n;
  gsl_matrix *U = gsl_matrix_alloc((size_t)n, (size_t)n), *V = gsl_matrix_alloc((size_t)n, (size_t)n);
  gsl_vector *S = gsl_vector_alloc((size_t)n), *wk = gsl_vector_alloc((size_t)n);
  double s = sigma_of(c->kind);
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) gsl_matrix_set(U, (size_t)i, (size_t)j, A[i * n + j] - s * (i == j));
  if (!gsl_linalg_SV_decomp(U, V, S, wk))
    for (int i = 0; i < n; i++) {
      c->bb[i] = gsl_matrix_get(U, (size_t)i, (size_t)(n - 1));
      c->cc[i] = gsl_matrix_get(V, (size_t)i, (size_t)(n - 1));
    }
  gsl_matrix_free(U), gsl_matrix_free(V), gsl_vector_free(S), gsl_vector_free(wk);
}

/* The point at v (its pass ps and A). */
static void fill_point(const c2c *c, const double *v, const double *A, const pass_out *ps,
                       ss_c2c_point *q) {
  memset(q, 0, sizeof *q);
  double x[NR], pv[2];
  unscale(c, v, x, pv);
  q->x1 = pv[0], q->x2 = pv[1];
  q->period = ps->period;
  q->z1_lo = ps->lo[c->iz1], q->z1_hi = ps->hi[c->iz1];
  q->nstick[0] = ps->nstick[0], q->nstick[1] = ps->nstick[1], q->nevents = ps->nevents;
  if (c->ds) {
    q->sys_x0 = c->g0;
    q->sys_x0.t = 0;
    ssi_sys_lift(&c->ds->sys, x, q->sys_x0.y);
  } else {
    q->x0 = c->s0;
    q->x0.t = 0;
    lift(x, q->x0.y);
  }
  q->section = c->sec, q->k = c->k;
  q->nmult = c->n;
  q->g = gfun(c, A);
  if (mults(c->n, A, q->mult_re, q->mult_im)) q->nmult = 0;
  /* the critical multiplier(s) and the others outside the unit circle */
  int crit = -1, crit2 = -1;
  double s = sigma_of(c->kind);
  if (c->kind == SS_C2C_NS) {
    crit = ns_pair(c, q->nmult, q->mult_re, q->mult_im);
    for (int i = 0; i < q->nmult && crit >= 0; i++)
      if (i != crit && fabs(q->mult_re[i] - q->mult_re[crit]) < 1e-12 &&
          fabs(q->mult_im[i] + q->mult_im[crit]) < 1e-12)
        crit2 = i;
  } else {
    for (int i = 0; i < q->nmult; i++)
      if (fabs(q->mult_im[i]) < 1e-12 &&
          (crit < 0 || fabs(q->mult_re[i] - s) < fabs(q->mult_re[crit] - s)))
        crit = i;
  }
  if (crit >= 0) {
    q->mu_re = q->mult_re[crit], q->mu_im = fabs(q->mult_im[crit]);
    q->theta = atan2(q->mu_im, q->mu_re);
  } else {
    q->mu_re = q->mu_im = q->theta = NAN;
  }
  for (int i = 0; i < q->nmult; i++)
    if (i != crit && i != crit2 && hypot(q->mult_re[i], q->mult_im[i]) > 1) q->n_out++;
}

/* A start on a stick section moved onto a level section of wheel 1's rate z1 through the middle
 * of its range on the cycle: the same cycle, shot again from its upward crossing of that level.
 * A stick section exists only where its wheel sticks, and its own event takes part in the
 * crossing-slidings along the curve: on the paper's drive the fold curve from the cycle of M0 =
 * 17000 was lost at Km -10177 where wheel 1 stops sticking (no return to the section) and at
 * -4999, the Neimark-Sacker curve at -8717 (the crossing-sliding of wheel 1's stick entry: the
 * multiplier condition jumps there and the corrector did not converge); on the level section
 * both cross those changes of the event sequence as the curves from the Hopf point's branch do.
 * k1 returns of the level section make the cycle's period (k returns of the stick section, to
 * PERIOD_NEAR: p is the located point's, s0 the cycle's of the branch point beside it, 0.4% apart
 * in period on the paper's branch of 80 points); the first of the levels tried (the middle first)
 * where both wheels slip forward, not within 15% of z1's range of `avoid` (NaN: none; the level
 * where the modes changed); -1 (the stick section kept) when none does. */
#define PERIOD_NEAR 0.05
static int level_start(const ss_params *p, const ss_sim_state *s0, const ss_section *sec, int k,
                       double avoid, ss_sim_state *s1, ss_section *sec1, int *k1) {
  pass_in in;
  pass_out out;
  memset(&in, 0, sizeof in);
  in.base = p, in.s0 = s0, in.sec = sec, in.k = k;
  reduce(p, s0->y, in.x);
  run_pass(&in, &out);
  if (out.rc || !(out.hi[2] > out.lo[2])) return -1;
  double T = out.period, lo = out.lo[2], hi = out.hi[2];
  static const double frac[] = {0.5, 0.3, 0.7, 0.2, 0.8, 0.1, 0.9};
  for (size_t f = 0; f < sizeof frac / sizeof frac[0]; f++) {
    ss_section L = {SS_SEC_LEVEL, 0, lo + frac[f] * (hi - lo)};
    if (fabs(L.level - avoid) < 0.15 * (hi - lo)) continue; /* where the modes changed */
    ss_sim_state g = *s0;
    g.t = 0;
    ss_integrator *it = NULL;
    ss_error e;
    if (ss_integrator_new(p, &g, 0, &it, &e)) return -1;
    int why = SS_ADV_END;
    int rc = ss_integrator_advance(it, 2 * T, &L, NULL, &why, &e);
    ss_sim_state c = *ss_integrator_state(it);
    ss_integrator_free(it);
    /* both wheels slipping forward on the section: no mode there to change along the curve */
    if (rc || why != SS_ADV_SECTION || c.mode[0] != SS_FORWARD || c.mode[1] != SS_FORWARD) continue;
    c.t = 0;
    double xc[NR];
    reduce(p, c.y, xc);
    for (int n = 1; n <= 8; n++) {
      memset(&in, 0, sizeof in);
      in.base = p, in.s0 = &c, in.sec = &L, in.k = n;
      memcpy(in.x, xc, sizeof xc);
      run_pass(&in, &out);
      if (out.rc || out.period > T * (1 + PERIOD_NEAR)) break;
      if (fabs(out.period - T) <= PERIOD_NEAR * T && out.same_modes) {
        *s1 = c, *sec1 = L, *k1 = n;
        return 0;
      }
    }
  }
  return -1;
}

/* Where the wheels' modes on the section change along the curve (a wheel sticks or turns at
 * the moment the cycle crosses it), as a branch of cycles does: the cycle of the last point v
 * moved onto a new level section (level_start: both wheels slipping forward there) and solved
 * again on it at fixed p2; v, t (oriented as before) and A renewed, 0; -1 (c unchanged) when
 * there is no such level or it does not converge. */
static int correct(c2c *c, const double *vp, const double *t, int fix, double *v, double *A,
                   pass_out *ps, double *J, int reuse, int *iters, ss_error *err);
static int evaluate(c2c *c, const double *v, double *E, double *A, pass_out *base, double *J,
                    ss_error *err);
static void borders_init(c2c *c, const double *A);
static void renew(c2c *c, const double *A);
static int tangent(const c2c *c, const double *J, const double *prev, double *t);

static int resection(c2c *c, double *v, double *t, double *A) {
  int n = c->n;
  double x[NR], pv[2];
  unscale(c, v, x, pv);
  ss_params q = *c->p;
  if (ss_param_set(&q, c->pi[0], pv[0], NULL) || ss_param_set(&q, c->pi[1], pv[1], NULL))
    return -1;
  ss_sim_state g = c->s0, s1;
  g.t = 0;
  lift(x, g.y);
  ss_section sec1;
  int k1, idx[NR];
  if (level_start(&q, &g, &c->sec, c->k, c->sec.level, &s1, &sec1, &k1) ||
      free_coords(&sec1, &s1, idx) != n || memcmp(idx, c->idx, sizeof(int) * (size_t)n))
    return -1;
  c2c keep = *c;
  c->s0 = s1, c->sec = sec1, c->k = k1;
  reduce(&q, s1.y, c->xfix);
  double v1[NM], vn[NM], An[NR * NR], E[NR + 1], J[(NR + 1) * NM], tn[NM], prev[NM] = {0};
  for (int a = 0; a < n; a++) v1[a] = c->xfix[c->idx[a]] / c->sx[a];
  v1[n] = v[n], v1[n + 1] = v[n + 1];
  pass_out ps;
  ss_error e;
  int iters, rc = SS_OK;
  if (c->kind != SS_C2C_NS) { /* the borders of the map on the new section */
    c->bb[0] = 1, c->cc[0] = 1;
    evaluate(c, v1, E, An, &ps, NULL, &e); /* A alone (g may be singular with old borders) */
    borders_init(c, An);
  }
  rc = correct(c, v1, NULL, n + 1, vn, An, &ps, J, 0, &iters, &e);
  prev[n] = t[n], prev[n + 1] = t[n + 1];
  if (rc || tangent(c, J, prev, tn)) {
    int it = c->iters, pa = c->passes;
    ss_stats st = c->st;
    *c = keep;
    c->iters = it, c->passes = pa, c->st = st;
    return -1;
  }
  memcpy(v, vn, sizeof(double) * (size_t)(n + 2));
  memcpy(t, tn, sizeof(double) * (size_t)(n + 2));
  memcpy(A, An, sizeof(double) * (size_t)(n * n));
  renew(c, A);
  return 0;
}

/* ---- walking a curve ---------------------------------------------------------------------- */

typedef struct pvec {
  ss_c2c_point *v;
  size_t n, cap;
} pvec;

static int push(pvec *a, const ss_c2c_point *q) {
  if (a->n == a->cap) {
    size_t cap = a->cap ? 2 * a->cap : 64;
    ss_c2c_point *nv = realloc(a->v, cap * sizeof *nv);
    if (!nv) return -1;
    a->v = nv, a->cap = cap;
  }
  a->v[a->n++] = *q;
  return 0;
}

typedef struct walk_end {
  int end;
  char what[200];
} walk_end;

/* Continues from (v0, t0) (a converged point, its A), appending the points after it. */
static int walk(c2c *c, const double *v0, const double *t0, const double *A0, int budget,
                int stop_at, pvec *out, walk_end *we, ss_error *err) {
  const ss_c2c_opts *o = c->o;
  int n = c->n, m = n + 2;
  double v[NM], t[NM], A[NR * NR];
  memcpy(v, v0, sizeof v), memcpy(t, t0, sizeof t), memcpy(A, A0, sizeof A);
  renew(c, A);
  double ds = o->ds;
  we->end = SS_C2E_POINTS;
  snprintf(we->what, sizeof we->what, "the point limit (%d)", o->max_points);
  int lost_mode = 0, lost_range = 0, have_J = 0, nreuse = 0, nresect = 0;
  double J[(NR + 1) * NM];
  ss_error ce = {0, ""};
  while (budget-- > 0) {
    if ((o->stop && *o->stop) || (stop_at >= 0 && (int)out->n >= stop_at)) {
      we->end = SS_C2E_STOP;
      snprintf(we->what, sizeof we->what, "stopped");
      return SS_OK;
    }
    double vp[NM], vn[NM], An[NR * NR], tn[NM];
    for (int j = 0; j < m; j++) vp[j] = v[j] + ds * t[j];
    /* crossing the end of p2's range: the point on the end itself */
    int fix = -1;
    double lv = NAN;
    for (int j = 1; j >= 0 && fix < 0; j--) {
      double pv = vp[n + j] * c->sp[j];
      if (pv > c->lim[j][1]) fix = n + j, lv = c->lim[j][1];
      else if (pv < c->lim[j][0]) fix = n + j, lv = c->lim[j][0];
    }
    if (fix == n) fix = -1; /* p1's range: the corrector refuses to leave it */
    if (fix >= 0 && t[fix] != 0) {
      double hl = (lv / c->sp[fix - n] - v[fix]) / t[fix];
      for (int j = 0; j < m; j++) vp[j] = v[j] + hl * t[j];
      vp[fix] = lv / c->sp[fix - n];
    }
    pass_out ps;
    int iters = 0;
    c->mode_fail = c->range_fail = 0;
    /* the chord Jacobian of the point before for up to REUSE points (the tangent then the
     * secant), a fresh one when that fails */
    int reuse = have_J && nreuse < REUSE && fix < 0;
    int rc = correct(c, vp, t, fix >= 0 ? fix : -1, vn, An, &ps, J, reuse, &iters, &ce);
    if (rc && rc != SS_ENOMEM && reuse) {
      reuse = 0;
      rc = correct(c, vp, t, fix >= 0 ? fix : -1, vn, An, &ps, J, 0, &iters, &ce);
    }
    if (rc == SS_ENOMEM) return ss_error_set(err, rc, "%s", ce.msg);
    if (rc == SS_OK && !reuse && tangent(c, J, t, tn)) rc = SS_ENOTFOUND;
    if (rc == SS_OK && reuse) {
      double nn = 0;
      for (int j = 0; j < m; j++) tn[j] = vn[j] - v[j], nn += tn[j] * tn[j];
      nn = sqrt(nn);
      if (!(nn > 0)) rc = SS_ENOTFOUND;
      for (int j = 0; j < m && rc == SS_OK; j++) tn[j] /= nn;
    }
    if (rc == SS_OK) have_J = 1, nreuse = reuse ? nreuse + 1 : 0;
    if (rc == SS_OK && fix < 0) {
      double dot = 0;
      for (int j = 0; j < m; j++) dot += tn[j] * t[j];
      if (dot < cos(MAX_TURN) && ds > o->ds_min) rc = SS_ENOTFOUND;
    }
    if (rc && o->stop && *o->stop) { /* stopped in the corrector: not a lost curve */
      budget++;
      continue;
    }
    if (rc && c->mode_fail && !c->ds && nresect < MAX_RESECT && resection(c, v, t, A) == 0) {
      nresect++; /* the same cycle on a new level: go on from there */
      have_J = 0, nreuse = 0;
      continue;
    }
    if (rc) {
      lost_mode |= c->mode_fail;
      lost_range |= c->range_fail;
      ds *= 0.5;
      if (ds < o->ds_min) {
        /* lost_range: bit 0 p1's range, bit 1 p2's (the corrector beyond its end) */
        we->end = lost_mode    ? SS_C2E_MODES
                  : lost_range ? (lost_range & 2 ? SS_C2E_LIMIT2 : SS_C2E_LIMIT1)
                               : SS_C2E_STEP;
        if (c->kind == SS_C2C_NS && out->n) {
          double th = out->v[out->n - 1].theta;
          if (th < 10 * REAL_ANGLE || th > M_PI - 10 * REAL_ANGLE) we->end = SS_C2E_REAL;
        }
        snprintf(we->what, sizeof we->what, "%s", ce.msg);
        return SS_OK;
      }
      continue;
    }
    ss_c2c_point q;
    fill_point(c, vn, An, &ps, &q);
    if (push(out, &q)) return ss_error_set(err, SS_ENOMEM, "out of memory for a curve");
    if (o->progress) o->progress(o->user, out->n, (size_t)o->max_points);
    if (fix >= 0) {
      we->end = fix == n + 1 ? SS_C2E_LIMIT2 : SS_C2E_LIMIT1;
      snprintf(we->what, sizeof we->what, "%s reached %g", c->pi[fix - n]->name, lv);
      return SS_OK;
    }
    if (q.z1_hi - q.z1_lo < o->amp_min) {
      we->end = SS_C2E_SMALL;
      snprintf(we->what, sizeof we->what, "the cycle shrinks to the steady state (z1 range %.3g "
               "rad/s)", q.z1_hi - q.z1_lo);
      return SS_OK;
    }
    if (c->kind == SS_C2C_NS && (q.theta < REAL_ANGLE || q.theta > M_PI - REAL_ANGLE)) {
      we->end = SS_C2E_REAL;
      snprintf(we->what, sizeof we->what, "the pair's angle reaches %.4g rad", q.theta);
      return SS_OK;
    }
    memcpy(v, vn, sizeof v), memcpy(t, tn, sizeof t);
    renew(c, An);
    if (iters <= FAST_ITERS) ds = fmin(ds * DS_GROW, o->ds_max);
  }
  return SS_OK;
}

/* ---- special points between consecutive points --------------------------------------------- */

static void add_sp(ss_c2c_curve *cv, int kind, size_t i, double f, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));

static void add_sp(ss_c2c_curve *cv, int kind, size_t i, double f, const char *fmt, ...) {
  if (cv->nspecial >= SS_C2C_MAX_SPECIAL) return;
  ss_c2c_special *s = &cv->special[cv->nspecial++];
  const ss_c2c_point *a = &cv->pt[i - 1], *b = &cv->pt[i];
  if (!(f >= 0 && f <= 1)) f = 0.5;
  s->kind = kind, s->point = i;
  s->x1 = a->x1 + f * (b->x1 - a->x1), s->x2 = a->x2 + f * (b->x2 - a->x2);
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(s->what, sizeof s->what, fmt, ap);
  va_end(ap);
}

/* The non-critical multiplier nearest the unit circle at q. */
static int near_circle(const ss_c2c_point *q, int kind) {
  int best = -1;
  for (int i = 0; i < q->nmult; i++) {
    int crit = kind == SS_C2C_NS ? fabs(q->mult_re[i] - q->mu_re) < 1e-12 &&
                                       fabs(fabs(q->mult_im[i]) - q->mu_im) < 1e-12
                                 : fabs(q->mult_re[i] - q->mu_re) < 1e-12 && q->mult_im[i] == 0;
    if (crit) continue;
    double d = fabs(hypot(q->mult_re[i], q->mult_im[i]) - 1);
    if (best < 0 || d < fabs(hypot(q->mult_re[best], q->mult_im[best]) - 1)) best = i;
  }
  return best;
}

static void specials(ss_c2c_curve *cv) {
  const char *n1 = cv->p1->name, *n2 = cv->p2->name;
  for (size_t i = 1; i < cv->n; i++) {
    const ss_c2c_point *a = &cv->pt[i - 1], *b = &cv->pt[i];
    if (a->n_out != b->n_out) {
      int j = near_circle(b, cv->kind);
      int ja = near_circle(a, cv->kind);
      double ra = ja >= 0 ? hypot(a->mult_re[ja], a->mult_im[ja]) - 1 : NAN;
      double rb = j >= 0 ? hypot(b->mult_re[j], b->mult_im[j]) - 1 : NAN;
      double f = ra / (ra - rb);
      int cplx = j >= 0 && fabs(b->mult_im[j]) > 1e-9, neg = j >= 0 && b->mult_re[j] < 0;
      /* on an LPC curve a second multiplier at +1 is a 1:1 resonance (a Jordan block at +1:
       * where an NS curve ends on it) */
      int kind = cv->kind == SS_C2C_LPC  ? (cplx ? SS_C2S_LPNS : neg ? SS_C2S_LPPD : SS_C2S_R1)
                 : cv->kind == SS_C2C_NS ? (cplx ? SS_C2S_NSNS : neg ? SS_C2S_R2 : SS_C2S_LPNS)
                                         : (cplx ? SS_C2S_NSNS : neg ? SS_C2S_CUSP : SS_C2S_LPPD);
      const char *w = cplx ? "a complex pair" : neg ? "a real multiplier at -1" : "a real multiplier at +1";
      add_sp(cv, kind, i, f, "%s: besides the curve's own, %s crosses the unit circle between %s = "
             "%.6g and %.6g (%s = %.6g .. %.6g)", ss_c2c_special_name(kind), w, n2, a->x2, b->x2,
             n1, a->x1, b->x1);
    }
    if (cv->kind == SS_C2C_NS) {
      double ca = cos(a->theta), cb = cos(b->theta);
      if ((ca + 0.5) * (cb + 0.5) < 0)
        add_sp(cv, SS_C2S_R3, i, (ca + 0.5) / (ca - cb), "R3: 1:3 resonance, the pair's angle "
               "passes 2 pi/3 between %s = %.6g and %.6g", n2, a->x2, b->x2);
      if (ca * cb < 0)
        add_sp(cv, SS_C2S_R4, i, ca / (ca - cb), "R4: 1:4 resonance, the pair's angle passes pi/2 "
               "between %s = %.6g and %.6g", n2, a->x2, b->x2);
    }
    if (a->nstick[0] != b->nstick[0] || a->nstick[1] != b->nstick[1] || a->nevents != b->nevents) {
      char gz[64] = "";
      for (int w = 0; w < 2 && !*gz; w++)
        if ((a->nstick[w] > 0) != (b->nstick[w] > 0))
          snprintf(gz, sizeof gz, "; wheel %d %s sticking", w + 1,
                   (a->x2 < b->x2) == (a->nstick[w] > 0) ? "stops" : "starts");
      add_sp(cv, SS_C2S_EVENTS, i, 0.5, "EV: the event sequence changes between %s = %.6g and "
             "%.6g: stick entries %d/%d -> %d/%d, %d -> %d events (as p2 increases)%s; the curve "
             "goes on", n2, a->x2, b->x2, a->nstick[0], a->nstick[1], b->nstick[0], b->nstick[1],
             a->nevents, b->nevents, gz);
    }
  }
}

/* ---- the start and the curve -------------------------------------------------------------- */

/* The section state's reduction (c->ds, s0 or g0 set): the free coordinates, the fixed ones'
 * values, the sizes. */
static void c2c_coords(c2c *c) {
  if (c->ds) {
    c->n = ssi_sys_free_coords(&c->ds->sys, &c->sec, &c->g0, c->idx);
    ssi_sys_reduce(&c->ds->sys, c->g0.y, c->xfix);
    c->nang = c->ds->nang, c->iz1 = c->ds->iz1;
  } else {
    c->n = free_coords(&c->sec, &c->s0, c->idx);
    reduce(c->p, c->s0.y, c->xfix);
    c->nang = 2, c->iz1 = 2;
  }
}

/* Parameter j's value at the start (the table's, or the description's). */
static double pval(const c2c *c, int j) {
  if (!c->ds) return ss_param_get(c->p, c->pi[j]);
  ss_error e;
  return ss_drive_get(&c->ds->d, c->ds->name[j], &e);
}

static int c2c_init(c2c *c, const ss_params *p, const ss_param_info *p1, const ss_param_info *p2,
                    int kind, const ss_sim_state *s0, const c2sys *ds, const ss_sys_state *g0,
                    const ss_section *sec, int k, const ss_c2c_opts *o, ss_error *err) {
  memset(c, 0, sizeof *c);
  c->p = p, c->pi[0] = p1, c->pi[1] = p2, c->kind = kind;
  if (s0) c->s0 = *s0;
  c->ds = ds;
  if (g0) c->g0 = *g0;
  c->sec = *sec, c->k = k, c->o = o;
  c->threads = o->threads < 1 ? 1 : o->threads > 8 ? 8 : o->threads;
  c2c_coords(c);
  double x1 = pval(c, 0), x2 = pval(c, 1);
  /* a description's parameters: their ranges are checked as each pass sets them */
  double lo1 = ds ? -INFINITY : p1->min, hi1 = ds ? INFINITY : p1->max;
  double lo2 = ds ? -INFINITY : p2->min, hi2 = ds ? INFINITY : p2->max;
  c->lim[0][0] = isnan(o->from1) ? lo1 : o->from1;
  c->lim[0][1] = isnan(o->to1) ? hi1 : o->to1;
  c->lim[1][0] = isnan(o->from2) ? lo2 : o->from2;
  c->lim[1][1] = isnan(o->to2) ? hi2 : o->to2;
  c->sp[0] = fmax(fabs(x1), 1);
  c->sp[1] = isfinite(o->from2) && isfinite(o->to2) && o->to2 > o->from2 ? o->to2 - o->from2
                                                                         : fmax(fabs(x2), 1);
  /* the coordinates' scales: their ranges on the start cycle */
  pass_in in;
  pass_out out;
  double pv[2] = {x1, x2};
  pin(c, c->xfix, pv, 0, &in);
  run_pass(&in, &out);
  add_stats(&c->st, &out.st);
  if (out.rc) {
    *err = out.err;
    return out.rc;
  }
  c->pfd = P_FD;
  for (int a = 0; a < c->n; a++) {
    double r = out.hi[c->idx[a]] - out.lo[c->idx[a]];
    c->sx[a] = fmax(isfinite(r) ? r : 0, c->idx[a] < c->nang ? SCALE_ANGLE : SCALE_RATE);
  }
  return SS_OK;
}

/* The start: Newton at fixed p2 from (s0, x1), checked. */
static int c2c_start(c2c *c, double x1, double *v, double *A, pass_out *ps, double *J,
                     ss_error *err) {
  int n = c->n;
  double x2 = pval(c, 1);
  double v0[NM];
  for (int a = 0; a < n; a++) v0[a] = c->xfix[c->idx[a]] / c->sx[a];
  v0[n] = x1 / c->sp[0], v0[n + 1] = x2 / c->sp[1];
  double A0[NR * NR];
  c->mu_re = 1, c->mu_im = 0;
  ss_error e = {0, ""};
  int rc;
  /* the pass at the guess gives A for the borders / the pair */
  {
    pass_in in;
    pass_out out;
    double x[NR], pv[2];
    unscale(c, v0, x, pv);
    pin(c, x, pv, 1, &in);
    in.sens = 1; /* whether both parameters have the sensitivities (c2c_start2) */
    run_pass(&in, &out);
    add_stats(&c->st, &out.st);
    if (out.rc) {
      *err = out.err;
      return out.rc;
    }
    c->sens_ok = out.have_sens;
    free_block(c, out.D, A0);
  }
  const char *what = c->kind == SS_C2C_LPC ? "a fold of cycles (LPC)"
                     : c->kind == SS_C2C_PD ? "a period doubling (PD)"
                                            : "a Neimark-Sacker point (NS)";
  if (c->kind == SS_C2C_NS) {
    double re[NR], im[NR];
    int best = -1;
    if (mults(n, A0, re, im) == 0)
      for (int i = 0; i < n; i++)
        if (im[i] > 1e-9 && (best < 0 || fabs(hypot(re[i], im[i]) - 1) < fabs(hypot(re[best], im[best]) - 1)))
          best = i;
    if (best < 0)
      return ss_error_set(err, SS_ENOTFOUND, "not %s: the cycle at %s = %g has no complex pair of "
                          "multipliers", what, c->pi[0]->name, x1);
    c->mu_re = re[best], c->mu_im = im[best];
  } else {
    borders_init(c, A0);
  }
  int iters;
  rc = correct(c, v0, NULL, n + 1, v, A, ps, J, 0, &iters, &e);
  if (rc == SS_ENOMEM || rc == SS_EINTR) return ss_error_set(err, rc, "%s", e.msg);
  if (rc)
    return ss_error_set(err, SS_ENOTFOUND, "not %s: the defining system at %s = %g from %s = %g "
                        "does not converge (%s)", what, c->pi[1]->name, x2, c->pi[0]->name, x1,
                        e.msg);
  double xs = v[n] * c->sp[0];
  if (fabs(xs - x1) > c->o->start_shift * fmax(fabs(x1), 1))
    return ss_error_set(err, SS_ENOTFOUND, "not %s at %s = %g: the nearest one at %s = %g is %.3g "
                        "%s away (more than %g of it)", what, c->pi[0]->name, x1, c->pi[1]->name,
                        x2, fabs(xs - x1), c->pi[0]->unit, c->o->start_shift);
  double re[NR], im[NR];
  if (mults(n, A, re, im))
    return ss_error_set(err, SS_ESOLVER, "the multipliers at the start cannot be computed");
  int ok = 0;
  for (int i = 0; i < n; i++) {
    if (c->kind == SS_C2C_NS) ok |= im[i] > 1e-9 && fabs(hypot(re[i], im[i]) - 1) < START_MU;
    else ok |= fabs(im[i]) < 1e-12 && fabs(re[i] - sigma_of(c->kind)) < START_MU;
  }
  if (!ok)
    return ss_error_set(err, SS_ENOTFOUND, "not %s at %s = %g: no multiplier %s there",
                        what, c->pi[0]->name, xs,
                        c->kind == SS_C2C_NS ? "pair on the unit circle" : c->kind == SS_C2C_LPC ? "at +1" : "at -1");
  return SS_OK;
}

/* The start, again with the finer parameter seam when the first does not converge. */
static int c2c_start2(c2c *c, double x1, double *v, double *A, pass_out *ps, double *J,
                      ss_error *err) {
  int rc = c2c_start(c, x1, v, A, ps, J, err);
  if (rc == SS_ENOTFOUND && c->sens_ok && c->pfd != PA_FD) {
    ss_error e2 = {0, ""};
    c->pfd = PA_FD;
    int r2 = c2c_start(c, x1, v, A, ps, J, &e2);
    if (r2 == SS_OK) return SS_OK;
    c->pfd = P_FD;
  }
  return rc;
}

static int c2c_curve(c2c *c, double x1, const ss_c2c_opts *o, ss_c2c_curve *out,
                     ss_error *err);

int ss_c2c_continue(const ss_params *p, const ss_param_info *p1, const ss_param_info *p2,
                    int kind, const ss_sim_state *s0, const ss_section *sec, int k, double x1,
                    const ss_c2c_opts *opt, ss_c2c_curve *out, ss_error *err) {
  ss_c2c_opts o;
  if (opt) o = *opt; else ss_c2c_opts_default(&o);
  memset(out, 0, sizeof *out);
  out->kind = kind, out->p1 = p1, out->p2 = p2, out->k = k;
  int rc = ss_params_need_plain(p, "curves of cycle bifurcations", err);
  if (rc) return rc;
  if (kind < SS_C2C_LPC || kind > SS_C2C_PD)
    return ss_error_set(err, SS_EINVAL, "curve kind %d: expected LPC, NS or PD", kind);
  if (!p1 || !p2 || p1 == p2 || (p1->flags & (SS_PF_INT | SS_PF_ENUM)) ||
      (p2->flags & (SS_PF_INT | SS_PF_ENUM)))
    return ss_error_set(err, SS_EINVAL, "two different real-valued parameters needed");
  if (!sec || (sec->kind != SS_SEC_STICK && sec->kind != SS_SEC_LEVEL) || k < 1 || k > 8)
    return ss_error_set(err, SS_EINVAL, "a stick or level section and 1 .. 8 returns needed");
  if (!(o.ds > 0 && o.ds_min > 0 && o.ds_max >= o.ds && o.ds >= o.ds_min) || o.max_points < 2 ||
      o.max_iter < 2 || !(o.tol > 0) || !(o.gtol > 0))
    return ss_error_set(err, SS_EINVAL, "curve options out of range");
  ss_params q = *p;
  if ((rc = ss_param_set(&q, p1, x1, err))) return rc;
  ss_sim_state sl;
  ss_section secl;
  int kl;
  if (sec->kind == SS_SEC_STICK && level_start(&q, s0, sec, k, NAN, &sl, &secl, &kl) == 0)
    s0 = &sl, sec = &secl, k = kl, out->k = kl;
  out->section = *sec;
  c2c c;
  if ((rc = c2c_init(&c, &q, p1, p2, kind, s0, NULL, NULL, sec, k, &o, err))) return rc;
  c.p = p; /* the base parameters: p1 and p2 are set for every pass */
  return c2c_curve(&c, x1, &o, out, err);
}

/* The curve from the initialised context c: the start at x1, both walks, the points named. */
static int c2c_curve(c2c *cp, double x1, const ss_c2c_opts *op, ss_c2c_curve *out,
                     ss_error *err) {
#define c (*cp)
#define o (*op)
  const ss_param_info *p1 = c.pi[0], *p2 = c.pi[1];
  int rc;
  double v[NM], A[NR * NR], J[(NR + 1) * NM], t[NM];
  pass_out ps;
  rc = c2c_start2(&c, x1, v, A, &ps, J, err);
  if (!rc && tangent(&c, J, NULL, t)) rc = ss_error_set(err, SS_ENOTFOUND, "no tangent at the start");
  if (rc) {
    out->st = c.st;
    return rc;
  }
  ss_c2c_point q0;
  fill_point(&c, v, A, &ps, &q0);
  c2c c0 = c; /* the start's section, borders and pair, for the second walk */
  pvec fw = {0}, bw = {0};
  walk_end ef, eb;
  int budget = (o.max_points - 1) / 2;
  rc = walk(&c, v, t, A, budget, o.stop_after[0], &fw, &ef, err);
  double tb[NM];
  for (int j = 0; j < c.n + 2; j++) tb[j] = -t[j];
  {
    int it = c.iters, pa = c.passes;
    ss_stats st = c.st;
    c = c0;
    c.iters = it, c.passes = pa, c.st = st;
  }
  if (!rc) rc = walk(&c, v, tb, A, o.max_points - 1 - (int)fw.n, o.stop_after[1], &bw, &eb, err);
  out->n = fw.n + bw.n + 1;
  out->walked[0] = fw.n, out->walked[1] = bw.n;
  out->walk_end[0] = ef.end, out->walk_end[1] = rc ? SS_C2E_STOP : eb.end;
  out->stopped = !rc && (ef.end == SS_C2E_STOP || eb.end == SS_C2E_STOP);
  out->pt = rc ? NULL : malloc(out->n * sizeof *out->pt);
  if (!out->pt) {
    free(fw.v), free(bw.v);
    out->n = 0;
    out->st = c.st;
    return rc ? rc : ss_error_set(err, SS_ENOMEM, "out of memory for a curve");
  }
  size_t m = 0;
  for (size_t j = bw.n; j-- > 0;) out->pt[m++] = bw.v[j];
  out->start = (int)m;
  out->pt[m++] = q0;
  for (size_t j = 0; j < fw.n; j++) out->pt[m++] = fw.v[j];
  free(fw.v), free(bw.v);
  out->end[0] = eb.end, out->end[1] = ef.end;
  snprintf(out->end_what[0], sizeof out->end_what[0], "%s", eb.what);
  snprintf(out->end_what[1], sizeof out->end_what[1], "%s", ef.what);
  if (out->n > 1 && out->pt[out->n - 1].x2 < out->pt[0].x2) {
    for (size_t j = 0; j < out->n / 2; j++) {
      ss_c2c_point tp = out->pt[j];
      out->pt[j] = out->pt[out->n - 1 - j], out->pt[out->n - 1 - j] = tp;
    }
    out->start = (int)out->n - 1 - out->start;
    int te = out->end[0];
    out->end[0] = out->end[1], out->end[1] = te;
    char tw[200];
    memcpy(tw, out->end_what[0], sizeof tw);
    memcpy(out->end_what[0], out->end_what[1], sizeof tw);
    memcpy(out->end_what[1], tw, sizeof tw);
  }
  specials(out);
  /* the ends that are codimension-two points themselves */
  for (int e = 0; e < 2; e++) {
    const ss_c2c_point *q = &out->pt[e ? out->n - 1 : 0];
    int kd = 0;
    if (out->end[e] == SS_C2E_REAL) kd = q->theta < M_PI / 2 ? SS_C2S_R1 : SS_C2S_R2;
    if (out->end[e] == SS_C2E_SMALL) kd = SS_C2S_HOPF;
    if (kd && out->nspecial < SS_C2C_MAX_SPECIAL) {
      ss_c2c_special *s = &out->special[out->nspecial++];
      s->kind = kd, s->point = e ? out->n - 1 : 0, s->x1 = q->x1, s->x2 = q->x2;
      snprintf(s->what, sizeof s->what, "%s: the curve ends at %s = %.6g, %s = %.6g: %s",
               ss_c2c_special_name(kd), p2->name, q->x2, p1->name, q->x1,
               kd == SS_C2S_R1   ? "the NS pair meets at +1 (1:1 resonance: the NS curve ends on an LPC curve)"
               : kd == SS_C2S_R2 ? "the NS pair meets at -1 (1:2 resonance: the NS curve ends on a PD curve)"
                                 : "the cycle shrinks to the steady state (the curve meets the Hopf curve)");
    }
  }
  out->newton_iters = c.iters, out->passes = c.passes;
  out->st = c.st;
  if (o.stop && *o.stop) return ss_error_set(err, SS_EINTR, "stopped; the curve so far is kept");
  return SS_OK;
#undef c
#undef o
}

/* The description's context: d, the two parameters, the equations at d's values. */
static int c2sys_init(c2sys *ds, const ss_drive *d, const char *p1, const char *p2,
                      const ss_params *p, ss_error *err) {
  ds->d = *d;
  ds->name[0] = p1, ds->name[1] = p2;
  ds->npar = sys_par_of(d, p1, &ds->par[0]) + sys_par_of(d, p2, &ds->par[1]);
  int rc = ss_system_build_ctl(&ds->d, (int)p->friction, p->eps, p, &ds->sys, err);
  if (!rc) rc = ss_system_need_constant(&ds->sys, "curves of cycle bifurcations", err);
  if (rc) return rc;
  ds->nr = ssi_sys_reduction(&ds->sys, &ds->nang, &ds->iz1);
  if (ds->nr > NR)
    return ss_error_set(err, SS_EINVAL, "curves of cycle bifurcations on drive %s: its cycles "
                        "have %d reduced coordinates, the curves at most %d so far (a drive of "
                        "three inertias, as the paper's)", d->name, ds->nr, NR);
  return SS_OK;
}

int ss_sys_c2c_continue(const ss_drive *d, const char *p1, const char *p2, const ss_params *p,
                        int kind, const ss_sys_state *s0, const ss_section *sec, int k,
                        double x1, const ss_c2c_opts *opt, ss_c2c_curve *out, ss_error *err) {
  ss_c2c_opts o;
  if (opt) o = *opt; else ss_c2c_opts_default(&o);
  memset(out, 0, sizeof *out);
  out->kind = kind, out->k = k;
  if (!d || !p1 || !p2 || !p || !s0)
    return ss_error_set(err, SS_EINVAL, "curves on a description: no drive, parameter or state");
  if (strcmp(p1, p2) == 0) return ss_error_set(err, SS_EINVAL, "two different parameters needed");
  if (kind < SS_C2C_LPC || kind > SS_C2C_PD)
    return ss_error_set(err, SS_EINVAL, "curve kind %d: expected LPC, NS or PD", kind);
  if (!sec || (sec->kind != SS_SEC_STICK && sec->kind != SS_SEC_LEVEL) || k < 1 || k > 8)
    return ss_error_set(err, SS_EINVAL, "a stick or level section and 1 .. 8 returns needed");
  if (!(o.ds > 0 && o.ds_min > 0 && o.ds_max >= o.ds && o.ds >= o.ds_min) || o.max_points < 2 ||
      o.max_iter < 2 || !(o.tol > 0) || !(o.gtol > 0))
    return ss_error_set(err, SS_EINVAL, "curve options out of range");
  ss_drive_ref r1, r2;
  int rc = ss_drive_find(d, p1, &r1, err);
  if (!rc) rc = ss_drive_find(d, p2, &r2, err);
  if (rc) return rc;
  const ss_drive_key *k1 = ss_drive_ref_key(d, &r1), *k2 = ss_drive_ref_key(d, &r2);
  out->p1 = ss_sweep_drive_param(p1, k1 && k1->unit ? k1->unit : "");
  out->p2 = ss_sweep_drive_param(p2, k2 && k2->unit ? k2->unit : "");
  if (!out->p1 || !out->p2) return ss_error_set(err, SS_ENOMEM, "too many parameters named");
  out->section = *sec;
  c2sys *ds = malloc(sizeof *ds);
  c2c *c = malloc(sizeof *c);
  if (!ds || !c) {
    free(ds), free(c);
    return ss_error_set(err, SS_ENOMEM, "out of memory");
  }
  rc = c2sys_init(ds, d, p1, p2, p, err);
  if (!rc) rc = ss_drive_set(&ds->d, p1, x1, err);
  if (!rc) rc = c2c_init(c, p, out->p1, out->p2, kind, NULL, ds, s0, sec, k, &o, err);
  if (!rc) rc = c2c_curve(c, x1, &o, out, err);
  free(ds), free(c);
  return rc;
}

/* ---- a curve's point at a given p2 ----------------------------------------------------------- */

int ss_c2c_at(const ss_params *p, const ss_c2c_curve *cv, double x2, double near1,
              const ss_c2c_opts *opt, double *x1, ss_c2c_point *at, ss_error *err) {
  ss_c2c_opts o;
  if (opt) o = *opt; else ss_c2c_opts_default(&o);
  o.from2 = o.to2 = NAN;
  int found = 0;
  double best = NAN;
  ss_error last = {0, "no segment brackets it"};
  for (size_t i = 0; i + 1 < cv->n; i++) {
    const ss_c2c_point *a = &cv->pt[i], *b = &cv->pt[i + 1];
    double tol = 1e-9 * fmax(fabs(x2), 1);
    if (((a->x2 - x2) * (b->x2 - x2) > 0 && fabs(a->x2 - x2) > tol && fabs(b->x2 - x2) > tol) ||
        a->x2 == b->x2)
      continue;
    double f = fmin(fmax((x2 - a->x2) / (b->x2 - a->x2), 0), 1);
    ss_sim_state s = a->x0;
    /* the two points on one section: between their states; else (the curve moved onto a new
     * level between them) from the first's */
    int same = a->k == b->k && a->section.kind == b->section.kind &&
               a->section.wheel == b->section.wheel && a->section.level == b->section.level;
    for (int j = 0; j < SS_NY && same; j++) s.y[j] = a->x0.y[j] + f * (b->x0.y[j] - a->x0.y[j]);
    ss_params q = *p;
    double g1 = a->x1 + f * (b->x1 - a->x1);
    if (ss_param_set(&q, cv->p1, g1, NULL) || ss_param_set(&q, cv->p2, x2, NULL)) continue;
    c2c c;
    ss_error e;
    if (c2c_init(&c, &q, cv->p1, cv->p2, cv->kind, &s, NULL, NULL, &a->section, a->k, &o, &e))
      continue;
    double v[NM], A[NR * NR], J[(NR + 1) * NM];
    pass_out ps;
    o.start_shift = fmax(1e-2, fabs(b->x1 - a->x1) / fmax(fabs(g1), 1));
    if (c2c_start2(&c, g1, v, A, &ps, J, &e)) {
      last = e;
      continue;
    }
    double xv = v[c.n] * c.sp[0];
    if (!found || fabs(xv - near1) < fabs(best - near1)) {
      best = xv, found = 1;
      if (at) fill_point(&c, v, A, &ps, at);
    }
  }
  if (!found)
    return ss_error_set(err, SS_ENOTFOUND, "the %s curve has no point at %s = %g (%s)",
                        ss_c2c_kind_name(cv->kind), cv->p2->name, x2, last.msg);
  *x1 = best;
  return SS_OK;
}

/* ---- the section map, public (for checks) --------------------------------------------------- */

static int cmap_run(c2c *c, const double pv[2], const double *x, int dparam, ss_cmap *out,
                    ss_error *err);

int ss_cmap_eval(const ss_params *p, const ss_param_info *p1, const ss_param_info *p2,
                 const ss_sim_state *s0, const ss_section *sec, int k, const double *x,
                 int dparam, ss_cmap *out, ss_error *err) {
  memset(out, 0, sizeof *out);
  if (!sec || (sec->kind != SS_SEC_STICK && sec->kind != SS_SEC_LEVEL) || k < 1 || k > 8)
    return ss_error_set(err, SS_EINVAL, "a stick or level section and 1 .. 8 returns needed");
  if (dparam && (!p1 || !p2))
    return ss_error_set(err, SS_EINVAL, "parameter derivatives need both parameters");
  c2c c;
  memset(&c, 0, sizeof c);
  c.p = p, c.pi[0] = p1, c.pi[1] = p2, c.s0 = *s0, c.sec = *sec, c.k = k;
  c2c_coords(&c);
  double pv[2] = {p1 ? ss_param_get(p, p1) : 0, p2 ? ss_param_get(p, p2) : 0};
  return cmap_run(&c, pv, x, dparam, out, err);
}

/* The map of the context c (its section state, sizes and parameters set) at x. */
static int cmap_run(c2c *cp, const double pv[2], const double *x, int dparam, ss_cmap *out,
                    ss_error *err) {
#define c (*cp)
  c.sp[0] = c.sp[1] = 1;
  c.pfd = P_FD;
  out->n = c.n;
  memcpy(out->idx, c.idx, sizeof out->idx);
  double xf[NR];
  memcpy(xf, c.xfix, sizeof xf);
  if (x)
    for (int a = 0; a < c.n; a++) xf[c.idx[a]] = x[a];
  pass_in in[5];
  pass_out *po = malloc(5 * sizeof *po);
  if (!po) return ss_error_set(err, SS_ENOMEM, "out of memory");
  pin(&c, xf, pv, 1, &in[0]);
  in[0].sens = dparam;
  double h[2] = {0, 0};
  int nj = 1;
  if (dparam) {
    dparam_jobs(&c, xf, pv, &in[1], h);
    nj = 5;
  }
  run_passes(in, po, nj, 2);
  int rc = SS_OK;
  for (int i = 0; i < nj && !rc; i++)
    if (po[i].rc) rc = po[i].rc, *err = po[i].err;
  if (!rc) {
    for (int a = 0; a < c.n; a++) out->x1[a] = po[0].x1[c.idx[a]];
    free_block(&c, po[0].D, out->A);
    out->period = po[0].period;
    out->nstick[0] = po[0].nstick[0], out->nstick[1] = po[0].nstick[1];
    out->nevents = po[0].nevents;
    out->z1_lo = po[0].lo[c.iz1], out->z1_hi = po[0].hi[c.iz1];
    out->same_modes = po[0].same_modes;
    if (dparam) {
      double dP[2][NR], dA[2][NR * NR];
      dparam_finish(&c, &po[1], h, dP, dA);
      out->sens = po[0].have_sens;
      for (int j = 0; j < 2; j++)
        for (int a = 0; a < c.n; a++) {
          out->dP_fd[j][a] = dP[j][c.idx[a]];
          out->dP[j][a] = po[0].have_sens ? po[0].dPs[j][c.idx[a]] : dP[j][c.idx[a]];
        }
    }
  }
  free(po);
  return rc;
#undef c
}

int ss_sys_cmap_eval(const ss_drive *d, const char *p1, const char *p2, const ss_params *p,
                     const ss_sys_state *s0, const ss_section *sec, int k, const double *x,
                     int dparam, ss_cmap *out, ss_error *err) {
  memset(out, 0, sizeof *out);
  if (!d || !p1 || !p2 || !p || !s0 || !sec || (sec->kind != SS_SEC_STICK && sec->kind != SS_SEC_LEVEL) ||
      k < 1 || k > 8)
    return ss_error_set(err, SS_EINVAL, "a drive, two parameters, a state on a stick or level "
                        "section and 1 .. 8 returns needed");
  c2sys *ds = malloc(sizeof *ds);
  c2c *c = calloc(1, sizeof *c);
  int rc = !ds || !c ? ss_error_set(err, SS_ENOMEM, "out of memory")
                     : c2sys_init(ds, d, p1, p2, p, err);
  if (!rc) {
    c->p = p, c->ds = ds, c->g0 = *s0, c->sec = *sec, c->k = k;
    c->pi[0] = ss_sweep_drive_param(p1, ""), c->pi[1] = ss_sweep_drive_param(p2, "");
    c2c_coords(c);
    double pv[2] = {pval(c, 0), pval(c, 1)};
    rc = cmap_run(c, pv, x, dparam, out, err);
  }
  free(ds), free(c);
  return rc;
}

