/* Transients with CVODE and exact stick/slip switching per wheel.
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
 * fraction of b.  Arming at q = b is the one restart per slip episode at the
 * point where the law's slope is infinite; a wheel that has just broken away
 * (q = 0) cannot be caught again at once, because its stick root is not armed
 * until it has left the flat zone.  At every event CVODE is re-initialised
 * (CVodeReInit) in the new mode.  Output comes from CVODE's dense output
 * (CVodeGetDky) on the uniform grid; the step size is never capped for it. */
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
#include "sundials_compat.h"

/* The re-stick root of a waiting wheel sits this fraction of b below zero
 * slip, so that it is never zero at the restart that begins the wait. */
#define RESTICK_FRACTION 1e-3
/* Steps between Jacobian evaluations and linear-solver set-ups. */
#define LSETUP_EVERY 5
/* Horizon passed to CVode as tout (s): it bounds the first step after a
 * restart and nothing else (the stop time ends the run). */
#define STEP_HORIZON 1.0
/* A slip this small (relative to v) counts as exactly zero at the start. */
#define ZERO_SLIP_ULPS 64

enum { R_BREAK_FWD, R_BREAK_BWD, R_ARM, R_RESTICK, R_STICK };

typedef struct ctx {
  const ss_params *p;
  int mode[2];
  int armed[2];
  double bound; /* r Q tau(0+) */
  int nroot;
  int root_wheel[4], root_kind[4], root_dir[4];
  char cvmsg[256]; /* last message of CVODE's error handler */
} ctx;

static double slip(const ss_params *p, const double *y, int wheel) {
  return p->r * y[SS_Z1 + wheel];
}

static int exact(const ss_params *p) { return (int)p->friction == SS_FRICTION_EXACT; }

static int rhs_cb(sunrealtype t, N_Vector y, N_Vector ydot, void *ud) {
  (void)t;
  ctx *c = ud;
  ss_rhs(c->p, c->mode, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  return 0;
}

static int jac_cb(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *ud, N_Vector t1,
                  N_Vector t2, N_Vector t3) {
  (void)t, (void)fy, (void)t1, (void)t2, (void)t3;
  ctx *c = ud;
  double a[SS_NY * SS_NY];
  ss_jac(c->p, c->mode, N_VGetArrayPointer(y), a);
  for (int i = 0; i < SS_NY; i++)
    for (int j = 0; j < SS_NY; j++) SM_ELEMENT_D(J, i, j) = a[i * SS_NY + j];
  return 0;
}

static int root_cb(sunrealtype t, N_Vector yv, sunrealtype *g, void *ud) {
  (void)t;
  ctx *c = ud;
  const ss_params *p = c->p;
  const double *y = N_VGetArrayPointer(yv);
  for (int k = 0; k < c->nroot; k++) {
    int w = c->root_wheel[k];
    double q = c->mode[w] * slip(p, y, w);
    switch (c->root_kind[k]) {
    case R_BREAK_FWD: g[k] = ss_needed_torque(p, w, y) - c->bound; break;
    case R_BREAK_BWD: g[k] = ss_needed_torque(p, w, y) + c->bound; break;
    case R_ARM: g[k] = q - p->b; break;
    case R_RESTICK: g[k] = q + RESTICK_FRACTION * p->b; break;
    default: g[k] = q; break;
    }
  }
  return 0;
}

static void add_root(ctx *c, int wheel, int kind, int dir) {
  c->root_wheel[c->nroot] = wheel;
  c->root_kind[c->nroot] = kind;
  c->root_dir[c->nroot] = dir;
  c->nroot++;
}

/* Builds the root set of the current modes. */
static void build_roots(ctx *c) {
  c->nroot = 0;
  if (!exact(c->p)) return;
  for (int w = 0; w < 2; w++) {
    if (c->mode[w] == SS_STUCK) {
      add_root(c, w, R_BREAK_FWD, 1);
      add_root(c, w, R_BREAK_BWD, -1);
    } else if (!c->armed[w]) {
      add_root(c, w, R_ARM, 1);
      add_root(c, w, R_RESTICK, -1);
    } else {
      add_root(c, w, R_STICK, -1);
    }
  }
}

SS_SUN_ERR_HANDLER(err_cb, function, msg, ud) {
  ctx *c = ud;
  snprintf(c->cvmsg, sizeof c->cvmsg, "%s: %s", function, msg);
}

/* Everything one run owns while it integrates. */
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

static int solver_init(solver *s, ctx *c, const double *y0, ss_error *err) {
  const ss_params *p = c->p;
  memset(s, 0, sizeof *s);
  if (ss_sun_context_create(&s->sun)) goto nomem;
  s->y = N_VNew_Serial(SS_NY, s->sun);
  s->tmp = N_VNew_Serial(SS_NY, s->sun);
  s->atol = N_VNew_Serial(SS_NY, s->sun);
  if (!s->y || !s->tmp || !s->atol) goto nomem;
  memcpy(N_VGetArrayPointer(s->y), y0, sizeof(double) * SS_NY);
  double *at = N_VGetArrayPointer(s->atol);
  for (int i = 0; i < SS_NY; i++) at[i] = i >= SS_WM ? p->atol * 1e3 : p->atol;
  s->mem = CVodeCreate(CV_BDF, s->sun);
  if (!s->mem) goto nomem;
  if (ss_sun_set_err_handler(s->sun, s->mem, err_cb, c)) {
    snprintf(c->cvmsg, sizeof c->cvmsg, "could not install the error handler");
    goto fail;
  }
  if (CVodeInit(s->mem, rhs_cb, 0.0, s->y) != CV_SUCCESS) goto fail;
  if (CVodeSVtolerances(s->mem, p->rtol, s->atol) != CV_SUCCESS) goto fail;
  if (CVodeSetUserData(s->mem, c) != CV_SUCCESS) goto fail;
  s->A = SUNDenseMatrix(SS_NY, SS_NY, s->sun);
  s->LS = s->A ? SUNLinSol_Dense(s->y, s->A, s->sun) : NULL;
  if (!s->LS) goto nomem;
  if (CVodeSetLinearSolver(s->mem, s->LS, s->A) != CV_SUCCESS) goto fail;
  if (CVodeSetJacFn(s->mem, jac_cb) != CV_SUCCESS) goto fail;
  /* our own limit, maxsteps, applies */
  if (CVodeSetMaxNumSteps(s->mem, -1) != CV_SUCCESS) goto fail;
  if (p->hmax > 0 && CVodeSetMaxStep(s->mem, p->hmax) != CV_SUCCESS) goto fail;
  if (CVodeSetNoInactiveRootWarn(s->mem) != CV_SUCCESS) goto fail;
  /* The slope of the law changes by decades while a wheel creeps: a fresh
   * Jacobian every few steps costs less than the Newton failures of a stale
   * one (paper case, rtol 1e-8: 94k steps instead of 115k, 12% less time). */
  if (CVodeSetLSetupFrequency(s->mem, LSETUP_EVERY) != CV_SUCCESS) goto fail;
  if (CVodeSetJacEvalFrequency(s->mem, LSETUP_EVERY) != CV_SUCCESS) goto fail;
  return SS_OK;
nomem:
  solver_free(s);
  return ss_error_set(err, SS_ENOMEM, "out of memory while setting up CVODE");
fail:
  solver_free(s);
  return ss_error_set(err, SS_ESOLVER, "CVODE set-up failed: %s", c->cvmsg);
}

static int set_roots(solver *s, ctx *c, ss_error *err) {
  build_roots(c);
  if (CVodeRootInit(s->mem, c->nroot, c->nroot ? root_cb : NULL) != CV_SUCCESS ||
      (c->nroot && CVodeSetRootDirection(s->mem, c->root_dir) != CV_SUCCESS))
    return ss_error_set(err, SS_ESOLVER, "CVODE root set-up failed: %s", c->cvmsg);
  return SS_OK;
}

/* Growable event log. */
static int log_event(ss_run *run, size_t *cap, double t, int wheel, int kind, int from, int to) {
  if (run->nev == *cap) {
    size_t nc = *cap ? 2 * *cap : 64;
    ss_event *ne = realloc(run->ev, nc * sizeof *ne);
    if (!ne) return SS_ENOMEM;
    run->ev = ne;
    *cap = nc;
  }
  run->ev[run->nev++] = (ss_event){t, wheel, kind, from, to};
  run->st.events++;
  if (from != to) run->st.switches++;
  return SS_OK;
}

/* Chattering guard: the times of each wheel's last chat_n events. */
typedef struct guard {
  double *t[2];
  size_t n, head[2], count[2];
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

/* Initial modes: a wheel at zero slip is stuck when the torque it needs is
 * inside the bound, else it starts to slide (waiting) in that torque's
 * direction; a sliding wheel is armed once it is outside the flat zone. */
static void initial_modes(ctx *c, double *y) {
  const ss_params *p = c->p;
  for (int w = 0; w < 2; w++) {
    double s = slip(p, y, w);
    c->armed[w] = 0;
    if (!exact(p)) {
      c->mode[w] = s >= 0 ? SS_FORWARD : SS_BACKWARD;
    } else if (fabs(s) <= ZERO_SLIP_ULPS * DBL_EPSILON * p->v) { /* roundoff of w - v/r */
      double Mn = ss_needed_torque(p, w, y);
      c->mode[w] = Mn > c->bound ? SS_FORWARD : Mn < -c->bound ? SS_BACKWARD : SS_STUCK;
      y[SS_Z1 + w] = 0;
    } else {
      c->mode[w] = s > 0 ? SS_FORWARD : SS_BACKWARD;
      c->armed[w] = fabs(s) >= p->b;
    }
  }
}

/* Handles the roots found at t for wheel w.  Adjusts y (a wheel that sticks
 * or starts a new episode at zero slip gets exactly v/r) and logs. */
static int handle_root(ctx *c, ss_run *run, size_t *cap, int w, int kind, double t, double *y) {
  const ss_params *p = c->p;
  int from = c->mode[w];
  int ev;
  if (kind == R_BREAK_FWD || kind == R_BREAK_BWD) {
    c->mode[w] = kind == R_BREAK_FWD ? SS_FORWARD : SS_BACKWARD;
    c->armed[w] = 0;
    ev = SS_EV_BREAK;
  } else if (kind == R_ARM) {
    c->armed[w] = 1;
    ev = SS_EV_ARM;
  } else {
    double Mn = ss_needed_torque(p, w, y);
    if (fabs(Mn) <= c->bound) {
      c->mode[w] = SS_STUCK;
      ev = SS_EV_STICK;
    } else if (from * Mn > 0) {
      ev = SS_EV_OVERSHOOT; /* the torque still drives the slip: not a stick */
    } else {
      c->mode[w] = -from;
      ev = SS_EV_THROUGH;
    }
    c->armed[w] = 0;
    y[SS_Z1 + w] = 0;
  }
  return log_event(run, cap, t, w, ev, from, c->mode[w]);
}

void ss_run_free(ss_run *run) {
  if (!run) return;
  free(run->t);
  free(run->y);
  free(run->mode);
  free(run->ev);
  free(run);
}

size_t ss_run_index(const ss_run *run, double t) {
  if (run->n == 0) return 0;
  double k = floor(t / run->p.dt + 0.5);
  if (k < 0) k = 0;
  if (k > (double)(run->n - 1)) k = (double)(run->n - 1);
  return (size_t)k;
}

static void store_point(ss_run *run, double t, const double *y, const int *mode) {
  size_t k = run->n++;
  run->t[k] = t;
  memcpy(run->y + k * SS_NY, y, sizeof(double) * SS_NY);
  run->mode[2 * k] = (signed char)mode[0];
  run->mode[2 * k + 1] = (signed char)mode[1];
}

int ss_simulate(const ss_params *p, double tend, const volatile sig_atomic_t *stop,
                ss_run **out, ss_error *err) {
  *out = NULL;
  int rc = ss_params_check(p, err);
  if (rc) return rc;
  char b1[32], b2[32];
  if (!(tend > 0) || !isfinite(tend))
    return ss_error_set(err, SS_EINVAL, "end time %s s: expected a positive number of seconds",
                        ss_format_double(tend, b1, sizeof b1));
  double kmax = floor(tend / p->dt * (1 + 1e-12));
  int extra = tend - kmax * p->dt > 1e-9 * p->dt;
  double npts = kmax + 1 + extra;
  if (npts > p->maxpoints)
    return ss_error_set(err, SS_ELIMIT,
                        "a run to %s s with dt = %s s needs %.0f output points; the limit is "
                        "maxpoints = %.0f (raise it with set maxpoints, or a larger dt)",
                        ss_format_double(tend, b1, sizeof b1), ss_format_double(p->dt, b2, sizeof b2),
                        npts, p->maxpoints);

  ss_run *run = calloc(1, sizeof *run);
  guard g = {{NULL, NULL}, (size_t)p->chat_n, {0, 0}, {0, 0}};
  if (!run) return ss_error_set(err, SS_ENOMEM, "out of memory");
  run->p = *p;
  run->t_req = tend;
  run->t = malloc(sizeof(double) * (size_t)npts);
  run->y = malloc(sizeof(double) * SS_NY * (size_t)npts);
  run->mode = malloc(2 * (size_t)npts);
  g.t[0] = calloc(g.n, sizeof(double));
  g.t[1] = calloc(g.n, sizeof(double));
  if (!run->t || !run->y || !run->mode || !g.t[0] || !g.t[1]) {
    rc = ss_error_set(err, SS_ENOMEM, "out of memory for %.0f output points", npts);
    goto done;
  }

  ctx c = {.p = p, .bound = p->r * p->Q * ss_tau_static(p)};
  double y[SS_NY];
  ss_initial_state(p, y);
  initial_modes(&c, y);
  memcpy(run->y0, y, sizeof y);
  store_point(run, 0.0, y, c.mode);
  size_t evcap = 0;

  solver s;
  rc = solver_init(&s, &c, y, err);
  if (rc) goto done;
  if (CVodeSetStopTime(s.mem, tend) != CV_SUCCESS)
    rc = ss_error_set(err, SS_ESOLVER, "CVODE set-up failed: %s", c.cvmsg);
  else
    rc = set_roots(&s, &c, err);
  double t = 0;
  size_t next = 1; /* next grid index to emit */
  while (!rc) {
    /* In one-step mode tout only sizes CVODE's first step: a fixed horizon
     * keeps the steps, and so the result on [0, T], independent of T. */
    int flag = CVode(s.mem, t + STEP_HORIZON, s.y, &t, CV_ONE_STEP);
    if (flag < 0) {
      char *name = CVodeGetReturnFlagName(flag); /* malloc'ed by CVODE */
      rc = ss_error_set(err, SS_ESOLVER, "CVODE failed at t = %.9g s: %s (%s)", t,
                        name ? name : "?", c.cvmsg);
      free(name);
      break;
    }
    /* Emit the grid points this step covers. */
    while (next < (size_t)npts) {
      double tk = next == (size_t)kmax + 1 ? tend : (double)next * p->dt;
      if (tk > t) break;
      if (CVodeGetDky(s.mem, tk, 0, s.tmp) != CV_SUCCESS) {
        rc = ss_error_set(err, SS_ESOLVER, "CVODE dense output failed at t = %.9g s", tk);
        break;
      }
      store_point(run, tk, N_VGetArrayPointer(s.tmp), c.mode);
      next++;
    }
    if (rc) break;
    if (flag == CV_ROOT_RETURN) {
      int found[4];
      if (CVodeGetRootInfo(s.mem, found) != CV_SUCCESS) {
        rc = ss_error_set(err, SS_ESOLVER, "CVODE root information failed at t = %.9g s: %s", t,
                          c.cvmsg);
        break;
      }
      double *yv = N_VGetArrayPointer(s.y);
      int seen[2] = {0, 0};
      for (int k = 0; k < c.nroot && !rc; k++) {
        int w = c.root_wheel[k];
        if (!found[k] || seen[w]) continue;
        seen[w] = 1;
        if (handle_root(&c, run, &evcap, w, c.root_kind[k], t, yv)) {
          rc = ss_error_set(err, SS_ENOMEM, "out of memory for the event log");
        } else if (guard_hit(&g, w, t, p->chat_window)) {
          rc = ss_error_set(err, SS_ECHATTER,
                            "chattering: wheel %d had %zu mode events within %s s up to t = "
                            "%.9g s; stopped (limits: chat_n, chat_window)",
                            w + 1, g.n, ss_format_double(p->chat_window, b1, sizeof b1), t);
        }
      }
      if (rc) break;
      add_stats(s.mem, &run->st);
      run->st.restarts++;
      if (CVodeReInit(s.mem, t, s.y) != CV_SUCCESS) {
        rc = ss_error_set(err, SS_ESOLVER, "CVodeReInit failed at t = %.9g s: %s", t, c.cvmsg);
        break;
      }
      rc = set_roots(&s, &c, err);
      if (rc) break;
    }
    if (flag == CV_TSTOP_RETURN || t >= tend) break;
    long nst = 0;
    if (CVodeGetNumSteps(s.mem, &nst) != CV_SUCCESS) {
      rc = ss_error_set(err, SS_ESOLVER, "CVODE step count failed at t = %.9g s: %s", t, c.cvmsg);
      break;
    }
    if ((double)(run->st.steps + nst) >= p->maxsteps) {
      rc = ss_error_set(err, SS_ELIMIT,
                        "the run took maxsteps = %.0f steps and reached only t = %.9g s "
                        "(raise it with set maxsteps)",
                        p->maxsteps, t);
      break;
    }
    if (stop && *stop) {
      rc = SS_EINTR;
      ss_error_set(err, SS_EINTR, "interrupted at t = %.6g s; the result is partial", t);
      run->partial = 1;
      break;
    }
  }
  if (s.mem) add_stats(s.mem, &run->st);
  run->t_reached = t;
  memcpy(run->y_final, N_VGetArrayPointer(s.y), sizeof run->y_final);
  run->mode_final[0] = c.mode[0];
  run->mode_final[1] = c.mode[1];
  solver_free(&s);
done:
  free(g.t[0]);
  free(g.t[1]);
  if (rc != SS_OK && run->n > 0 && rc != SS_ENOMEM) run->partial = 1;
  if (run->partial) {
    *out = run;
  } else if (rc == SS_OK) {
    *out = run;
  } else {
    ss_run_free(run);
  }
  return rc;
}
