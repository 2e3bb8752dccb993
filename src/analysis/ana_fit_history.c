/* The drive fitted to a measured time history (stickslip/fit.h): the
 * simulated series resampled onto the measurement times through the
 * integrator's dense output (a step observer evaluates every measurement
 * time inside each accepted step, with the wheels' modes of that step),
 * weighted residuals (yhat - y) / sigma, GSL's multifit_nlinear trust region
 * over the parameters in unknowns that keep each inside its range, and the
 * covariance s^2 (J^T J)^-1 of the physical parameters from one SVD of the
 * Jacobian at the solution, as the law's fit (ana_fit.c) has it.
 *
 * The sensitivities come through a seam (ss_fit_sens_fn): ss_fit_sens_var
 * (the default) from the forward sensitivities of the variational equations
 * through the stick events (sim.h), ss_fit_sens_fd from central differences
 * of whole runs (kept for the benchmark and the check at the solution). */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ana_internal.h"
#include "stickslip/fit.h"

/* The solver's stopping tests: relative steps and gradients this small
 * leave the parameters unchanged to their printed digits (the runs'
 * tolerance limits the residuals' smoothness to about rtol). */
#define HIST_XTOL 1e-6
#define HIST_GTOL 1e-10
/* Identifiability of every fit (ssi_fit_covariance): the scaled Jacobian's
 * condition number above which the parameters are not all determined, and
 * the correlation above which two of them are not told apart. */
#define HIST_COND_MAX 1e7
#define HIST_CORR_MAX 0.99
/* A weighted residual where a trial run failed: large enough that the trust
 * region shrinks back towards the last good point. */
#define HIST_FAILED_RES 1e6
/* A log-mapped parameter within this relative distance of an end of its
 * range is reported at the bound. */
#define HIST_AT_BOUND 1e-6
/* The step of the central differences the variational sensitivities are
 * checked against at the solution: at the differences' default (1e-5) their
 * own error over 0.5 s of stick-slip is several percent (a measurement time
 * that an event's time crosses within the step sees the mean of the slopes
 * either side: twice the step differs by 4.7%); at 3e-6 the comparison of
 * test_fit_history's record gave 3.4%, at 1e-6 1.4%, the variational
 * columns agreeing with the smaller step where the two steps disagree. */
#define HIST_VAR_CHECK 1e-6
/* A growing window's stage of fewer rows than this is skipped. */
#define HIST_STAGE_MIN 20

/* ---- One simulation resampled onto the record's times ------------------------- */

typedef struct resample {
  const ss_params *p;
  const ss_fit_record *rec;
  size_t next, i0, i1;
  signed char mode[2];
  double y0[SS_NY];
  double *yhat;
} resample;

static void eval_row(resample *r, size_t i, double t, const double *y) {
  for (int j = 0; j < r->rec->nser; j++) {
    const ss_series_info *si = r->rec->si[j];
    r->yhat[(i - r->i0) * (size_t)r->rec->nser + (size_t)j] =
        si->eval ? si->eval(r->p, t, y, r->mode, r->y0) : t;
  }
}

static int on_step(void *ud, const ss_integrator *it, double t0, double t1) {
  resample *r = ud;
  (void)t0;
  double y[SS_NY];
  while (r->next < r->i1 && r->rec->t[r->next] <= t1) {
    double t = r->rec->t[r->next];
    if (ss_integrator_dky(it, t, 0, y)) return SS_ESOLVER;
    eval_row(r, r->next, t, y);
    r->next++;
  }
  return SS_OK;
}

static int on_event(void *ud, const ss_event *ev, const double *yb, const double *ya,
                    const int *mb, const int *ma) {
  resample *r = ud;
  (void)ev, (void)yb, (void)ya, (void)mb;
  r->mode[0] = (signed char)ma[0], r->mode[1] = (signed char)ma[1];
  return SS_OK;
}

void ss_fit_start_from_record(const ss_fit_record *rec, size_t i0, ss_fit_start *st) {
  memset(st, 0, sizeof *st);
  st->kind = SS_FIT_START_DATA;
  st->w[0] = st->w[1] = st->w[2] = NAN;
  st->twist = st->Mshaft = st->rtwist = st->Mcoupling = NAN;
  static const char *const names[] = {"w1", "w2", "wr", "twist", "Mshaft", "rtwist", "Mcoupling"};
  double *slots[] = {&st->w[0], &st->w[1], &st->w[2], &st->twist, &st->Mshaft, &st->rtwist,
                     &st->Mcoupling};
  for (int j = 0; j < rec->nser; j++)
    for (int k = 0; k < 7; k++)
      if (rec->si[j] && strcmp(rec->si[j]->name, names[k]) == 0)
        *slots[k] = rec->y[i0 * (size_t)rec->nser + (size_t)j];
}

/* The state a run at p starts from (doc: ss_fit_start). */
static int start_state(const ss_params *p, const ss_fit_start *start, double t0,
                       ss_sim_state *st, ss_error *err) {
  if (!start || start->kind == SS_FIT_START_PARAMS) {
    ss_sim_state_initial(p, st);
    st->t = t0;
    return SS_OK;
  }
  if (start->kind == SS_FIT_START_STATE) {
    ss_sim_state_from_y(p, t0, start->y, st);
    return SS_OK;
  }
  double wr = p->v / p->r, y[SS_NY] = {0};
  double z1 = isfinite(start->w[0]) ? start->w[0] - wr : NAN;
  double tw = isfinite(start->twist) ? start->twist
              : isfinite(start->Mshaft) ? start->Mshaft / p->k1 : NAN;
  double rt = isfinite(start->rtwist) ? start->rtwist
              : isfinite(start->Mcoupling) ? start->Mcoupling / p->kr : NAN;
  double zs = NAN;
  if (!isfinite(tw) || !isfinite(rt) || !isfinite(start->w[0]) || !isfinite(start->w[1]) ||
      !isfinite(start->w[2])) {
    ss_equilibria eq;
    int rc = ss_equilibria_find(p, NULL, &eq, err);
    if (rc) return rc;
    const ss_equilibrium *best = NULL;
    double want = isfinite(z1) ? p->r * z1 : 0;
    for (int i = 0; i < eq.n; i++) { /* a stable one first */
      const ss_equilibrium *q = &eq.eq[i];
      if (q->kind == SS_EQ_STUCK || !(q->s > 0)) continue;
      if (!best || (q->stable && !best->stable) ||
          (q->stable == best->stable && fabs(q->s - want) < fabs(best->s - want)))
        best = q;
    }
    if (!best)
      return ss_error_set(err, SS_EINVAL, "start data: the record does not give the whole "
                          "start (the rates w1 w2 wr, twist or Mshaft, rtwist or Mcoupling) and "
                          "the drive has no steady sliding state to take the rest from");
    if (!isfinite(tw)) tw = best->twist;
    if (!isfinite(rt)) rt = best->rtwist;
    zs = best->s / p->r;
  }
  y[SS_TH2] = tw;
  y[SS_THR] = p->u * tw + rt;
  y[SS_Z1] = isfinite(start->w[0]) ? start->w[0] - wr : zs;
  y[SS_Z2] = isfinite(start->w[1]) ? start->w[1] - wr : zs;
  y[SS_ZR] = isfinite(start->w[2]) ? start->w[2] - p->u * wr : p->u * zs;
  ss_sim_state_from_y(p, t0, y, st);
  return SS_OK;
}

/* The series of one run at parameters p, rows i0 .. i1-1. */
static int simulate(const ss_params *p, const ss_fit_start *start, const ss_fit_record *rec,
                    size_t i0, size_t i1, double *yhat, ss_fit_cost *cost, ss_error *err) {
  int rc = ss_params_check(p, err);
  if (rc) return rc;
  ss_sim_state st;
  if ((rc = start_state(p, start, rec->t[i0], &st, err))) return rc;
  resample r = {p, rec, i0 + 1, i0, i1, {(signed char)st.mode[0], (signed char)st.mode[1]},
                {0}, yhat};
  memcpy(r.y0, st.y, sizeof r.y0);
  eval_row(&r, i0, st.t, st.y);
  if (i1 - i0 < 2) return SS_OK;
  ss_integrator *it = NULL;
  if ((rc = ss_integrator_new_transient(p, &st, 0, &it, err))) return rc;
  r.mode[0] = (signed char)ss_integrator_state(it)->mode[0];
  r.mode[1] = (signed char)ss_integrator_state(it)->mode[1];
  ss_integrator_set_observer(it, on_step, on_event, &r);
  int why;
  rc = ss_integrator_advance(it, rec->t[i1 - 1], NULL, NULL, &why, err);
  if (!rc && r.next < i1) { /* the last time, at the end of the last step */
    const ss_sim_state *e = ss_integrator_state(it);
    while (r.next < i1) eval_row(&r, r.next, rec->t[r.next], e->y), r.next++;
  }
  if (cost) {
    cost->sims++;
    cost->steps += ss_integrator_stats(it)->steps;
  }
  ss_integrator_free(it);
  return rc;
}

static double *slot(ss_params *p, const ss_param_info *pi) {
  return (double *)((char *)p + pi->offset);
}

static double fd_scale(double x) { return fabs(x) > 0 ? fabs(x) : 1; }

int ss_fit_sens_fd(const ss_params *p, const ss_fit_start *start, const ss_fit_record *rec,
                   size_t i0, size_t i1, int np, const ss_param_info *const *par, double h_rel,
                   double *yhat, double *S, ss_fit_cost *cost, ss_error *err) {
  int rc = simulate(p, start, rec, i0, i1, yhat, cost, err);
  if (rc || !S) return rc;
  size_t m = (i1 - i0) * (size_t)rec->nser;
  double *up = malloc(2 * m * sizeof *up);
  if (!up) return ss_error_set(err, SS_ENOMEM, "out of memory");
  double *dn = up + m;
  if (!(h_rel > 0)) h_rel = SS_FIT_FD_STEP;
  for (int k = 0; k < np && !rc; k++) {
    ss_params q = *p;
    double *x = slot(&q, par[k]), x0 = *x, h = h_rel * fd_scale(x0);
    /* inside the range: a one-sided pair at an end */
    double xp = fmin(x0 + h, par[k]->max), xm = fmax(x0 - h, par[k]->min);
    if (xp <= x0 || xm >= x0) xp = x0 + h, xm = x0 - h;
    *x = xp;
    if ((rc = simulate(&q, start, rec, i0, i1, up, cost, err))) break;
    *x = xm;
    if ((rc = simulate(&q, start, rec, i0, i1, dn, cost, err))) break;
    for (size_t i = 0; i < m; i++) S[i * (size_t)np + (size_t)k] = (up[i] - dn[i]) / (xp - xm);
  }
  free(up);
  return rc;
}

/* ---- Sensitivities from the variational equations ------------------------------
 *
 * One variational run (ss_integrator_set_param_sens: the forward
 * sensitivities through every stick event) gives d x / d p at each
 * measurement time; a series' sensitivity is then
 *   d yhat / d p = (d eval / d y) (d x / d p) + d eval / d p + (d eval / d y0) (d y0 / d p),
 * the series' own derivatives (they are plain functions of the state and
 * the parameters) by central differences at fixed state, the start's
 * d y0 / d p (the start may depend on p: data converted by k1, a steady
 * state) by central differences of the start itself.  Parameters the
 * equations give no derivative in (v, r, u, the initial rates) take the
 * differences of runs, as do series that read the energy integrals. */

/* Relative step of the series' and the start's own differences (no
 * integration in them: they are smooth to rounding). */
#define VAR_LOCAL_STEP 1e-6

typedef struct var_resample {
  resample r;
  int np;              /* the analytic columns */
  const ss_param_info *par[SS_FIT_PARAMS_MAX];
  int col[SS_FIT_PARAMS_MAX]; /* their columns in S */
  int npall;
  double *S;           /* ((i - i0) nser + j) npall + col */
  double dy0[SS_NX * SS_FIT_PARAMS_MAX]; /* d y0 / d p, the analytic columns */
  int y0_moves;        /* some d y0 / d p is not zero */
} var_resample;

static double eval_at(const ss_fit_record *rec, int j, const ss_params *p, double t,
                      const double *y, const signed char *mode, const double *y0) {
  const ss_series_info *si = rec->si[j];
  return si->eval ? si->eval(p, t, y, mode, y0) : t;
}

static double local_step(double x, double floor) {
  return VAR_LOCAL_STEP * fmax(fabs(x), floor);
}

/* The state entries' scales for the series' differences: rad and rad/s. */
#define VAR_ANGLE_FLOOR 1e-3
#define VAR_RATE_FLOOR 1e-2

static void var_row(var_resample *v, size_t i, double t, const double *y, const double *Sx) {
  resample *r = &v->r;
  const ss_fit_record *rec = r->rec;
  double yy[SS_NY], y0[SS_NY];
  memcpy(yy, y, sizeof yy);
  memcpy(y0, r->y0, sizeof y0);
  for (int j = 0; j < rec->nser; j++) {
    double *out = v->S + ((i - r->i0) * (size_t)rec->nser + (size_t)j) * (size_t)v->npall;
    double dy[SS_NX], dy0[SS_NX];
    for (int q = 0; q < SS_NX; q++) {
      double h = local_step(yy[q], q < 3 ? VAR_ANGLE_FLOOR : VAR_RATE_FLOOR), keep = yy[q];
      yy[q] = keep + h;
      double up = eval_at(rec, j, r->p, t, yy, r->mode, r->y0);
      yy[q] = keep - h;
      double dn = eval_at(rec, j, r->p, t, yy, r->mode, r->y0);
      yy[q] = keep;
      dy[q] = (up - dn) / (2 * h);
      dy0[q] = 0;
      if (v->y0_moves) {
        double k0 = y0[q], h0 = local_step(k0, q < 3 ? VAR_ANGLE_FLOOR : VAR_RATE_FLOOR);
        y0[q] = k0 + h0;
        up = eval_at(rec, j, r->p, t, yy, r->mode, y0);
        y0[q] = k0 - h0;
        dn = eval_at(rec, j, r->p, t, yy, r->mode, y0);
        y0[q] = k0;
        dy0[q] = (up - dn) / (2 * h0);
      }
    }
    for (int k = 0; k < v->np; k++) {
      ss_params q = *r->p;
      double *x = slot(&q, v->par[k]), x0 = *x, h = local_step(x0, 1);
      *x = x0 + h;
      double up = eval_at(rec, j, &q, t, yy, r->mode, r->y0);
      *x = x0 - h;
      double dn = eval_at(rec, j, &q, t, yy, r->mode, r->y0);
      double d = (up - dn) / (2 * h);
      for (int n = 0; n < SS_NX; n++)
        d += dy[n] * Sx[n * v->np + k] + dy0[n] * v->dy0[n * v->np + k];
      out[v->col[k]] = d;
    }
  }
}

static int var_step(void *ud, const ss_integrator *it, double t0, double t1) {
  var_resample *v = ud;
  resample *r = &v->r;
  (void)t0;
  double y[SS_NY], Sx[SS_NX * SS_FIT_PARAMS_MAX];
  while (r->next < r->i1 && r->rec->t[r->next] <= t1) {
    double t = r->rec->t[r->next];
    if (ss_integrator_dky(it, t, 0, y) || ss_integrator_param_sens_at(it, t, Sx))
      return SS_ESOLVER;
    eval_row(r, r->next, t, y);
    var_row(v, r->next, t, y, Sx);
    r->next++;
  }
  return SS_OK;
}

static int var_event(void *ud, const ss_event *ev, const double *yb, const double *ya,
                     const int *mb, const int *ma) {
  var_resample *v = ud;
  return on_event(&v->r, ev, yb, ya, mb, ma);
}

/* Whether series j reads the energy integrals (whose sensitivities the
 * variational equations do not carry). */
static int reads_energies(const ss_fit_record *rec, int j, const ss_params *p, const double *y0,
                          const signed char *mode) {
  double y[SS_NY];
  memcpy(y, y0, sizeof y);
  double base = eval_at(rec, j, p, 0, y, mode, y0);
  for (int q = SS_NX; q < SS_NY; q++) {
    double keep = y[q];
    y[q] = keep + 1;
    double moved = eval_at(rec, j, p, 0, y, mode, y0);
    y[q] = keep;
    if (moved != base) return 1;
  }
  return 0;
}

int ss_fit_sens_var(const ss_params *p, const ss_fit_start *start, const ss_fit_record *rec,
                    size_t i0, size_t i1, int np, const ss_param_info *const *par, double h_rel,
                    double *yhat, double *S, ss_fit_cost *cost, ss_error *err) {
  int rc = ss_params_check(p, err);
  if (rc) return rc;
  if ((rc = ss_params_need_plain(p, "the variational sensitivities (sens fd does)", err)))
    return rc;
  ss_sim_state st;
  if ((rc = start_state(p, start, rec->t[i0], &st, err))) return rc;
  static var_resample zero;
  var_resample *v = malloc(sizeof *v);
  if (!v) return ss_error_set(err, SS_ENOMEM, "out of memory");
  *v = zero;
  v->r = (resample){p, rec, i0 + 1, i0, i1, {(signed char)st.mode[0], (signed char)st.mode[1]},
                    {0}, yhat};
  memcpy(v->r.y0, st.y, sizeof v->r.y0);
  v->npall = S ? np : 0;
  v->S = S;
  /* the analytic columns; the others by differences of runs */
  int nfd = 0, fdcol[SS_FIT_PARAMS_MAX];
  const ss_param_info *fdpar[SS_FIT_PARAMS_MAX];
  for (int k = 0; S && k < np; k++) {
    if (ss_rhs_par_known(p, par[k])) v->col[v->np] = k, v->par[v->np++] = par[k];
    else fdcol[nfd] = k, fdpar[nfd++] = par[k];
  }
  for (int j = 0; S && j < rec->nser; j++)
    if (reads_energies(rec, j, p, st.y, v->r.mode)) { /* every column by differences */
      free(v);
      return ss_fit_sens_fd(p, start, rec, i0, i1, np, par, h_rel, yhat, S, cost, err);
    }
  /* the start's d y0 / d p */
  for (int k = 0; k < v->np; k++) {
    if (!start || start->kind == SS_FIT_START_PARAMS) break; /* eq 19: no parameter of these */
    ss_params q = *p;
    double *x = slot(&q, v->par[k]), x0 = *x, h = local_step(x0, 1);
    ss_sim_state su, sd;
    *x = x0 + h;
    if ((rc = start_state(&q, start, rec->t[i0], &su, err))) break;
    *x = x0 - h;
    if ((rc = start_state(&q, start, rec->t[i0], &sd, err))) break;
    for (int n = 0; n < SS_NX; n++) {
      double d = (su.y[n] - sd.y[n]) / (2 * h);
      v->dy0[n * v->np + k] = d;
      v->y0_moves |= d != 0;
    }
  }
  ss_integrator *it = NULL;
  ss_sys_par sp[SS_FIT_PARAMS_MAX];
  for (int k = 0; k < v->np; k++) sp[k] = (ss_sys_par){.kind = SS_SP_TABLE, .pi = v->par[k]};
  double S0[SS_NX * SS_FIT_PARAMS_MAX];
  memcpy(S0, v->dy0, sizeof S0);
  /* the transients' integrator: the run ss_fit_sens_fd (and a record made
   * by the program) computes, step for step */
  if (!rc) rc = ss_integrator_new_transient(p, &st, v->np != 0, &it, err);
  if (!rc && v->np) rc = ss_integrator_set_param_sens(it, v->np, sp, S0, err);
  eval_row(&v->r, i0, st.t, st.y);
  if (!rc && v->np) var_row(v, i0, st.t, st.y, S0);
  if (!rc && i1 - i0 >= 2) {
    v->r.mode[0] = (signed char)ss_integrator_state(it)->mode[0];
    v->r.mode[1] = (signed char)ss_integrator_state(it)->mode[1];
    if (v->np) ss_integrator_set_observer(it, var_step, var_event, v);
    else ss_integrator_set_observer(it, on_step, on_event, &v->r);
    int why;
    rc = ss_integrator_advance(it, rec->t[i1 - 1], NULL, NULL, &why, err);
    if (!rc && v->r.next < i1) { /* the last time, at the end of the last step */
      const ss_sim_state *e = ss_integrator_state(it);
      double Sx[SS_NX * SS_FIT_PARAMS_MAX];
      if (v->np) ss_integrator_param_sens(it, Sx, NULL);
      while (v->r.next < i1) {
        eval_row(&v->r, v->r.next, rec->t[v->r.next], e->y);
        if (v->np) var_row(v, v->r.next, rec->t[v->r.next], e->y, Sx);
        v->r.next++;
      }
    }
  }
  if (it && cost) {
    cost->sims++;
    cost->steps += ss_integrator_stats(it)->steps;
  }
  ss_integrator_free(it);
  if (!rc && nfd) { /* the columns without an analytic derivative */
    size_t m = (i1 - i0) * (size_t)rec->nser;
    double *Sf = malloc(m * (size_t)nfd * sizeof *Sf), *yf = malloc(m * sizeof *yf);
    if (!Sf || !yf) rc = ss_error_set(err, SS_ENOMEM, "out of memory");
    else rc = ss_fit_sens_fd(p, start, rec, i0, i1, nfd, fdpar, h_rel, yf, Sf, cost, err);
    for (size_t i = 0; !rc && i < m; i++)
      for (int k = 0; k < nfd; k++) S[i * (size_t)np + (size_t)fdcol[k]] = Sf[i * (size_t)nfd + (size_t)k];
    free(Sf);
    free(yf);
  }
  free(v);
  return rc;
}

void ss_fit_hist_opts_default(ss_fit_hist_opts *o) {
  memset(o, 0, sizeof *o);
  o->t_from = -INFINITY;
  o->t_to = INFINITY;
  o->max_iter = 50;
}

void ss_fit_hist_free(ss_fit_hist_result *r) {
  if (!r) return;
  free(r->yhat);
  free(r->yhat0);
  r->yhat = r->yhat0 = NULL;
}

/* ---- The least-squares problem ------------------------------------------------- */

/* How parameter k maps from the solver's unknown u: log (x = x0 e^u) for a
 * parameter whose range starts at 0 and that starts above it, linear
 * (x = x0 + |x0| u) else; clamped to the range. */
typedef struct hist_ctx {
  ss_params p;
  const ss_fit_start *start;
  const ss_fit_record *rec;
  size_t i0, i1, m;
  int np;
  ssi_fit_map map;
  double *w;       /* 1 / sigma of each residual */
  double *yhat, *S;
  ss_fit_sens_fn sens;
  double h_rel;
  ss_fit_cost cost;
  const volatile sig_atomic_t *stop;
  int stopped, failed;
  ss_error ferr;   /* the last trial's failure */
} hist_ctx;

/* The model at u (stopped: GSL_EBADFUNC) and, with S, its sensitivities;
 * *rc the run's code, a failure counted and kept. */
static int hist_at(hist_ctx *c, const gsl_vector *u, double *S, int *rc) {
  if (c->stop && *c->stop) {
    c->stopped = 1;
    return GSL_EBADFUNC;
  }
  ssi_fit_map_set(&c->map, &c->p, u);
  ss_error e = {0};
  *rc = c->sens(&c->p, c->start, c->rec, c->i0, c->i1, c->np, c->map.par, c->h_rel, c->yhat, S,
                &c->cost, &e);
  if (*rc) c->failed++, c->ferr = e;
  return GSL_SUCCESS;
}

static int hist_f(const gsl_vector *u, void *ctx, gsl_vector *f) {
  hist_ctx *c = ctx;
  int rc, st = hist_at(c, u, NULL, &rc);
  if (st != GSL_SUCCESS) return st;
  const double *y = c->rec->y + c->i0 * (size_t)c->rec->nser;
  for (size_t i = 0; i < c->m; i++)
    gsl_vector_set(f, i, rc ? HIST_FAILED_RES : c->w[i] * (c->yhat[i] - y[i]));
  return GSL_SUCCESS;
}

static int hist_df(const gsl_vector *u, void *ctx, gsl_matrix *J) {
  hist_ctx *c = ctx;
  int rc, st = hist_at(c, u, c->S, &rc);
  if (st != GSL_SUCCESS || rc) return GSL_EBADFUNC;
  for (size_t i = 0; i < c->m; i++)
    for (int k = 0; k < c->np; k++)
      gsl_matrix_set(J, i, (size_t)k,
                     c->w[i] * c->S[i * (size_t)c->np + (size_t)k] *
                         ssi_fit_map_dx(&c->map, k, gsl_vector_get(u, (size_t)k)));
  return GSL_SUCCESS;
}

/* The rows inside the window and the weights, checked. */
static int take_record(hist_ctx *c, const ss_fit_record *rec, const ss_fit_hist_opts *o,
                       ss_fit_hist_result *r, ss_error *err) {
  if (rec->nser < 1 || rec->nser > SS_FIT_SERIES_MAX)
    return ss_error_set(err, SS_EINVAL, "%d series: accepted 1 to %d", rec->nser,
                        SS_FIT_SERIES_MAX);
  for (int j = 0; j < rec->nser; j++)
    if (!rec->si[j] || !rec->si[j]->eval)
      return ss_error_set(err, SS_EINVAL, "series %d is not a series of the drive", j + 1);
  for (size_t i = 0; i < rec->n; i++) {
    if (!isfinite(rec->t[i]))
      return ss_error_set(err, SS_EINVAL, "row %zu: time %g is not finite", i + 1, rec->t[i]);
    if (i && !(rec->t[i] > rec->t[i - 1]))
      return ss_error_set(err, SS_EINVAL, "row %zu: time %.9g s after %.9g s: the times must "
                          "increase", i + 1, rec->t[i], rec->t[i - 1]);
    for (int j = 0; j < rec->nser; j++) {
      size_t q = i * (size_t)rec->nser + (size_t)j;
      if (!isfinite(rec->y[q]))
        return ss_error_set(err, SS_EINVAL, "row %zu: %s %g is not finite", i + 1,
                            rec->si[j]->name, rec->y[q]);
      if (rec->sigma && !(rec->sigma[q] > 0 && isfinite(rec->sigma[q])))
        return ss_error_set(err, SS_EINVAL, "row %zu: the standard deviation %g of %s: accepted "
                            "above 0", i + 1, rec->sigma[q], rec->si[j]->name);
    }
  }
  size_t i0 = 0, i1 = rec->n;
  while (i0 < rec->n && rec->t[i0] < o->t_from) i0++;
  while (i1 > i0 && rec->t[i1 - 1] > o->t_to) i1--;
  size_t rows = i1 - i0, m = rows * (size_t)rec->nser;
  if (rows < 2 || m <= (size_t)o->np)
    return ss_error_set(err, SS_EINVAL, "%zu measured value%s in the window (%zu time%s), too "
                        "few for %d parameter%s", m, m == 1 ? "" : "s", rows, rows == 1 ? "" : "s",
                        o->np, o->np == 1 ? "" : "s");
  c->i0 = r->i0 = i0, c->i1 = r->i1 = i1, c->m = m;
  c->w = malloc(m * sizeof *c->w);
  if (!c->w) return ss_error_set(err, SS_ENOMEM, "out of memory");
  r->nser = rec->nser;
  for (int j = 0; j < rec->nser; j++) {
    double sum = 0, sq = 0;
    for (size_t i = i0; i < i1; i++) {
      double v = rec->sigma ? rec->sigma[i * (size_t)rec->nser + (size_t)j]
                            : rec->y[i * (size_t)rec->nser + (size_t)j];
      sum += v, sq += v * v;
    }
    double mean = sum / (double)rows, sc;
    if (rec->sigma) sc = sqrt(sq / (double)rows);
    else {
      sc = sqrt(fmax(sq / (double)rows - mean * mean, 0));
      if (!(sc > 1e-12 * fabs(mean))) sc = fabs(mean) > 0 ? fabs(mean) : 1;
    }
    r->scale[j] = sc;
    for (size_t i = i0; i < i1; i++) {
      size_t q = i * (size_t)rec->nser + (size_t)j;
      c->w[(i - i0) * (size_t)rec->nser + (size_t)j] = 1 / (rec->sigma ? rec->sigma[q] : sc);
    }
  }
  return SS_OK;
}

/* Covariance, correlations and condition at the solution (ana_internal.h). */
void ssi_fit_covariance(const double *J, const double *res, size_t m, double s2_no_dof,
                        double *cov_out, ss_fit_result *r) {
  int np = r->np;
  gsl_matrix *A = gsl_matrix_alloc(m, (size_t)np), *V = gsl_matrix_alloc((size_t)np, (size_t)np);
  gsl_vector *Sv = gsl_vector_alloc((size_t)np), *wk = gsl_vector_alloc((size_t)np);
  if (!A || !V || !Sv || !wk) goto out;
  double scale[SS_FIT_PARAMS_MAX];
  for (int k = 0; k < np; k++) scale[k] = fd_scale(r->value[k]);
  double chi2 = 0;
  for (size_t i = 0; i < m; i++) {
    chi2 += res[i] * res[i];
    for (int k = 0; k < np; k++)
      gsl_matrix_set(A, i, (size_t)k, J[i * (size_t)np + (size_t)k] * scale[k]);
  }
  r->n = m;
  r->dof = (int)m - np;
  r->rms = sqrt(chi2 / (double)m);
  r->s_resid = r->dof > 0 ? sqrt(chi2 / r->dof) : NAN;
  if (r->dof <= 0) r->flags |= SS_FIT_NO_DOF;
  gsl_linalg_SV_decomp(A, V, Sv, wk);
  double smax = gsl_vector_get(Sv, 0), smin = gsl_vector_get(Sv, (size_t)np - 1);
  r->cond = smin > 0 ? smax / smin : INFINITY;
  if (!(r->cond <= HIST_COND_MAX)) r->flags |= SS_FIT_NEAR_SINGULAR;
  double s2 = r->dof > 0 ? r->s_resid * r->s_resid : s2_no_dof;
  double cov[SS_FIT_PARAMS_MAX * SS_FIT_PARAMS_MAX];
  for (int a = 0; a < np; a++)
    for (int b = 0; b < np; b++) {
      double sum = 0;
      for (int k = 0; k < np; k++) {
        double sk = gsl_vector_get(Sv, (size_t)k);
        sum += gsl_matrix_get(V, (size_t)a, (size_t)k) * gsl_matrix_get(V, (size_t)b, (size_t)k) /
               (sk > 0 ? sk * sk : 0.0);
      }
      cov[a * np + b] = s2 * sum * scale[a] * scale[b];
    }
  r->worst_i = r->worst_j = -1;
  r->worst_corr = 0;
  for (int a = 0; a < np; a++) {
    r->se[a] = sqrt(cov[a * np + a]);
    for (int b = 0; b < np; b++) {
      double cr = cov[a * np + b] / sqrt(cov[a * np + a] * cov[b * np + b]);
      r->corr[a * SS_FIT_PARAMS_MAX + b] = a == b ? 1 : cr;
      if (a < b && fabs(cr) > fabs(r->worst_corr)) r->worst_corr = cr, r->worst_i = a, r->worst_j = b;
    }
  }
  if (fabs(r->worst_corr) > HIST_CORR_MAX || (np > 1 && isnan(r->worst_corr)))
    r->flags |= SS_FIT_CORRELATED;
  if (cov_out) memcpy(cov_out, cov, sizeof *cov * (size_t)(np * np));
out:
  gsl_vector_free(wk);
  gsl_vector_free(Sv);
  gsl_matrix_free(V);
  gsl_matrix_free(A);
}

/* The history's covariance: weighted Jacobian and residuals, each series'
 * residual RMS. */
static void uncertainty(hist_ctx *c, ss_fit_hist_result *hr) {
  size_t m = c->m;
  int np = c->np, ns = c->rec->nser;
  double *J = malloc(m * (size_t)np * sizeof *J), *res = malloc(m * sizeof *res);
  const double *y = c->rec->y + c->i0 * (size_t)ns;
  double sq[SS_FIT_SERIES_MAX] = {0};
  if (!J || !res) goto out;
  for (size_t i = 0; i < m; i++) {
    double e = hr->yhat[i] - y[i];
    res[i] = c->w[i] * e;
    sq[i % (size_t)ns] += e * e;
    for (int k = 0; k < np; k++) J[i * (size_t)np + (size_t)k] = c->w[i] * c->S[i * (size_t)np + (size_t)k];
  }
  for (int j = 0; j < ns; j++) hr->rms_series[j] = sqrt(sq[j] / (double)(c->i1 - c->i0));
  /* without scatter left (dof 0) the errors are those of unit weights */
  ssi_fit_covariance(J, res, m, 1, NULL, &hr->fit);
out:
  free(J);
  free(res);
}

/* The fitted parameters (ana_internal.h). */
int ssi_fit_map_init(ssi_fit_map *m, const ss_params *p, const ss_fit_hist_opts *o,
                     ss_fit_result *r, ss_error *err) {
  m->np = o->np;
  for (int k = 0; k < m->np; k++) {
    const ss_param_info *pi = o->par[k];
    if (!pi || (pi->flags & (SS_PF_ENUM | SS_PF_INT)))
      return ss_error_set(err, SS_EINVAL, "'%s' cannot be fitted: accepted parameters that are "
                          "numbers (not a choice or a count)", pi ? pi->name : "?");
    for (int j = 0; j < k; j++)
      if (o->par[j] == pi) return ss_error_set(err, SS_EINVAL, "%s is named twice", pi->name);
    m->par[k] = pi;
    m->x0[k] = ss_param_get(p, pi);
    m->sc[k] = fd_scale(m->x0[k]);
    m->logmap[k] = pi->min >= 0 && m->x0[k] > 0;
    r->par[k] = pi;
    r->start[k] = m->x0[k];
  }
  r->np = m->np;
  return SS_OK;
}

double ssi_fit_map_dx(const ssi_fit_map *m, int k, double u) {
  return m->logmap[k] ? m->x0[k] * exp(u) : m->sc[k];
}

void ssi_fit_map_set(const ssi_fit_map *m, ss_params *p, const gsl_vector *u) {
  for (int k = 0; k < m->np; k++) {
    double uk = gsl_vector_get(u, (size_t)k);
    double x = m->logmap[k] ? m->x0[k] * exp(uk) : m->x0[k] + m->sc[k] * uk;
    *slot(p, m->par[k]) = fmin(fmax(x, m->par[k]->min), m->par[k]->max);
  }
}

void ssi_fit_map_values(const ssi_fit_map *m, const ss_params *p, double tol, ss_fit_result *r) {
  for (int k = 0; k < m->np; k++) {
    double x = ss_param_get(p, m->par[k]), d = tol > 0 ? tol * fmax(fabs(x), 1e-300) : 0;
    r->value[k] = x;
    r->at_bound[k] = x <= m->par[k]->min + d || x >= m->par[k]->max - d;
    if (r->at_bound[k]) r->flags |= SS_FIT_AT_BOUND;
  }
}

/* The fits' least squares (ana_internal.h). */
int ssi_fit_solve(ssi_fit_solve_spec *s, gsl_vector *u, ss_fit_result *r, ss_error *err) {
  gsl_multifit_nlinear_parameters fp = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace *w =
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fp, s->fdf.n, s->fdf.p);
  if (!w) return ss_error_set(err, SS_ENOMEM, "out of memory");
  gsl_error_handler_t *old = gsl_set_error_handler_off();
  int info = 0, rc = SS_OK, st = gsl_multifit_nlinear_init(u, &s->fdf, w);
  if (st == GSL_SUCCESS)
    st = gsl_multifit_nlinear_driver((size_t)s->max_iter, s->xtol, s->gtol, 0.0, NULL, NULL,
                                     &info, w);
  gsl_set_error_handler(old);
  r->iterations = (int)gsl_multifit_nlinear_niter(w);
  int failed = s->failed && *s->failed;
  if (s->stopped && *s->stopped)
    rc = ss_error_set(err, SS_EINTR, "the fit was interrupted after %d iterations",
                      r->iterations);
  else if (st == GSL_EMAXITER) r->flags |= SS_FIT_NOT_CONVERGED;
  else if (st != GSL_SUCCESS && st != GSL_ENOPROG)
    rc = ss_error_set(err, SS_ESOLVER, "the fit failed: %s%s%s", gsl_strerror(st),
                      failed ? s->last : "", failed ? s->ferr->msg : "");
  if (!rc) gsl_vector_memcpy(u, gsl_multifit_nlinear_position(w));
  gsl_multifit_nlinear_free(w);
  return rc;
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* One window's fit; final 0 (a growing window's stage before the last):
 * the values only, without the check of the sensitivities and the errors
 * at the solution (the next stage starts from them). */
static int fit_window(const ss_params *p, const ss_fit_start *start, const ss_fit_record *rec,
                      const ss_fit_hist_opts *o, int final, ss_params *fitted,
                      ss_fit_hist_result *r, ss_error *err) {
  memset(r, 0, sizeof *r);
  double wall0 = now_s();
  if (o->np < 1 || o->np > SS_FIT_PARAMS_MAX)
    return ss_error_set(err, SS_EINVAL, "%d parameters to fit: accepted 1 to %d", o->np,
                        SS_FIT_PARAMS_MAX);
  hist_ctx *c = calloc(1, sizeof *c);
  if (!c) return ss_error_set(err, SS_ENOMEM, "out of memory");
  c->p = *p, c->start = start, c->rec = rec, c->np = o->np, c->stop = o->stop;
  c->sens = o->sens ? o->sens : ss_fit_sens_var;
  c->h_rel = o->h_rel;
  int rc = SS_OK;
  gsl_vector *u0 = NULL;
  double *S2 = NULL;
  if ((rc = ssi_fit_map_init(&c->map, p, o, &r->fit, err))) goto done;
  if ((rc = take_record(c, rec, o, r, err))) goto done;
  c->yhat = malloc(c->m * sizeof *c->yhat);
  c->S = malloc(c->m * (size_t)c->np * sizeof *c->S);
  S2 = malloc(c->m * (size_t)c->np * sizeof *S2);
  r->yhat = malloc(c->m * sizeof *r->yhat);
  r->yhat0 = malloc(c->m * sizeof *r->yhat0);
  u0 = gsl_vector_calloc((size_t)c->np);
  if (!c->yhat || !c->S || !S2 || !r->yhat || !r->yhat0 || !u0) {
    rc = ss_error_set(err, SS_ENOMEM, "out of memory");
    goto done;
  }
  /* the start must simulate: its failure is the user's to see */
  if ((rc = c->sens(p, start, rec, c->i0, c->i1, 0, c->map.par, 0, r->yhat0, NULL, &c->cost, err))) {
    if (rc != SS_ENOMEM && rc != SS_EINVAL) rc = SS_ESOLVER;
    goto done;
  }
  ssi_fit_solve_spec sp = {.fdf = {.f = hist_f, .df = hist_df, .n = c->m, .p = (size_t)c->np,
                                   .params = c},
                           .max_iter = o->max_iter > 0 ? o->max_iter : 50, .xtol = HIST_XTOL,
                           .gtol = HIST_GTOL, .stopped = &c->stopped, .failed = &c->failed,
                           .last = "; the last failed run: ", .ferr = &c->ferr};
  if ((rc = ssi_fit_solve(&sp, u0, &r->fit, err))) goto done;
  ssi_fit_map_set(&c->map, &c->p, u0);
  ssi_fit_map_values(&c->map, &c->p, HIST_AT_BOUND, &r->fit);
  if (!final) {
    *fitted = c->p;
    goto done;
  }
  /* the sensitivities at the solution, and again with twice the step (the
   * variational ones: against central differences of runs, HIST_VAR_CHECK) */
  double h = c->h_rel > 0 ? c->h_rel : SS_FIT_FD_STEP;
  int var = c->sens == ss_fit_sens_var;
  if ((rc = var ? ss_fit_sens_fd(&c->p, start, rec, c->i0, c->i1, c->np, c->map.par,
                                 HIST_VAR_CHECK, r->yhat, S2, &c->cost, err)
                : c->sens(&c->p, start, rec, c->i0, c->i1, c->np, c->map.par, 2 * h, r->yhat, S2,
                          &c->cost, err)) ||
      (rc = c->sens(&c->p, start, rec, c->i0, c->i1, c->np, c->map.par, h, r->yhat, c->S, &c->cost,
                    err))) {
    rc = SS_ESOLVER;
    goto done;
  }
  r->sens_check = 0;
  for (int k = 0; k < c->np; k++) {
    double big = 0, diff = 0;
    for (size_t i = 0; i < c->m; i++) {
      size_t q = i * (size_t)c->np + (size_t)k;
      double a = c->w[i] * c->S[q], d = c->w[i] * (c->S[q] - S2[q]);
      big += a * a, diff += d * d;
    }
    r->sens_check = fmax(r->sens_check, big > 0 ? sqrt(diff / big) : 0);
  }
  uncertainty(c, r);
  *fitted = c->p;
done:
  r->cost = c->cost;
  r->wall = now_s() - wall0;
  gsl_vector_free(u0);
  free(S2);
  free(c->yhat);
  free(c->S);
  free(c->w);
  free(c);
  if (rc) ss_fit_hist_free(r);
  return rc;
}

int ss_fit_history(const ss_params *p, const ss_fit_start *start, const ss_fit_record *rec,
                   const ss_fit_hist_opts *o, ss_params *fitted, ss_fit_hist_result *r,
                   ss_error *err) {
  if (o->grow_stages <= 0) return fit_window(p, start, rec, o, 1, fitted, r, err);
  /* the window grows: its first 2^-k, then twice as much, ... each from the
   * last stage's values (a stage of fewer than HIST_STAGE_MIN rows is skipped) */
  size_t i0 = 0, i1 = rec->n;
  while (i0 < rec->n && rec->t[i0] < o->t_from) i0++;
  while (i1 > i0 && rec->t[i1 - 1] > o->t_to) i1--;
  if (i1 <= i0 + 1) return fit_window(p, start, rec, o, 1, fitted, r, err);
  double t0 = rec->t[i0], len = rec->t[i1 - 1] - t0, wall0 = now_s();
  ss_params cur = *p;
  ss_fit_cost cost = {0};
  int iters = 0;
  ss_fit_hist_opts so = *o;
  so.grow_stages = 0;
  for (int k = o->grow_stages; k >= 1; k--) {
    so.t_to = t0 + len / (double)(1 << k);
    size_t rows = 0;
    for (size_t i = i0; i < i1 && rec->t[i] <= so.t_to; i++) rows++;
    if (rows < HIST_STAGE_MIN) continue;
    ss_params next;
    int rc = fit_window(&cur, start, rec, &so, 0, &next, r, err);
    cost.sims += r->cost.sims, cost.steps += r->cost.steps;
    iters += r->fit.iterations;
    ss_fit_hist_free(r);
    if (rc) return rc;
    cur = next;
  }
  so.t_to = o->t_to;
  int rc = fit_window(&cur, start, rec, &so, 1, fitted, r, err);
  /* the start the user gave, the cost and iterations of every stage */
  for (int k = 0; k < r->fit.np; k++) r->fit.start[k] = ss_param_get(p, o->par[k]);
  if (!rc && r->yhat0) {
    ss_fit_cost c0 = {0};
    ss_error e0;
    ss_fit_sens_fn fn = o->sens ? o->sens : ss_fit_sens_var;
    if (fn(p, start, rec, r->i0, r->i1, 0, o->par, 0, r->yhat0, NULL, &c0, &e0)) {
      free(r->yhat0);
      r->yhat0 = NULL;
    }
  }
  r->cost.sims += cost.sims, r->cost.steps += cost.steps;
  r->fit.iterations += iters;
  r->stages = o->grow_stages + 1;
  r->wall = now_s() - wall0;
  return rc;
}
