/* Limit cycles of a transient: a Poincare section (stick entries of wheel 1
 * from the event log, or upward crossings of w1 through a level on the output
 * grid), the period, convergence of the last two cycles, and statistics of
 * every registry series on the last cycle. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ana_internal.h"

/* Periods of silence after the last section crossing that mean the
 * oscillation has died out. */
#define DIED_OUT 3.0

void ss_cycle_opts_default(ss_cycle_opts *o) {
  o->section = SS_SECTION_AUTO;
  o->level = NAN;
  o->t_settle = 0;
  o->tol_period = 1e-3;
  o->tol_amp = 1e-2;
  o->max_multiplicity = 4;
  o->amp_min = 1e-6;
  o->shaft = ss_series_find("Mshaft");
}

void ss_cycle_free(ss_cycle *c) {
  if (!c) return;
  free(c->series);
  c->series = NULL;
  c->nseries = 0;
}

size_t ss_run_stick_spans(const ss_run *run, int w, double t0, double t1, ss_span_fn fn,
                          void *ctx) {
  /* the law of the run's own drive: a description's contact, else the table's */
  int modes = run->sys ? w < run->sys->nc && run->sys->contact[w].modes
                       : ss_friction_modes(&run->p);
  if (!modes || run->n == 0) return 0;
  size_t n = 0;
  double start = run->mode[w] == SS_STUCK ? run->t[0] : NAN;
  double t_end = fmax(run->t_reached, run->t[run->n - 1]);
  for (size_t i = 0; i <= run->nev; i++) {
    double end = t_end;
    if (i < run->nev) {
      const ss_event *ev = &run->ev[i];
      if (ev->wheel != w || ev->from == ev->to) continue;
      if (ev->to == SS_STUCK) {
        if (isnan(start)) start = ev->t;
        continue;
      }
      if (ev->from != SS_STUCK) continue;
      end = ev->t;
    }
    if (!isnan(start)) {
      double a = fmax(start, t0), b = fmin(end, t1);
      if (b > a) {
        if (fn) fn(a, b, ctx);
        n++;
      }
    }
    start = NAN;
  }
  return n;
}

static void add_span(double a, double b, void *ctx) { *(double *)ctx += b - a; }

/* Time stuck of wheel w within [ta, tb]. */
double ssi_stuck_time(const ss_run *run, int w, double ta, double tb) {
  double acc = 0;
  ss_run_stick_spans(run, w, ta, tb, add_span, &acc);
  return acc;
}

/* Range of w1 over [ta, tb]: its turning points on the dense output
 * between the output points inside the window. */
static double w1_range(const ss_run *run, double ta, double tb) {
  double lo, hi;
  if (!ss_run_extremes(run, ss_series_find("w1"), ta, tb, &lo, &hi)) return NAN;
  return hi - lo;
}

/* The largest change of w1 between neighbouring output points in [ta, tb]:
 * how far an extreme read off the grid can be from the true one. */
static double w1_grid_step(const ss_run *run, double ta, double tb) {
  double d = 0, prev = NAN;
  for (size_t k = 0; k < run->n; k++) {
    if (run->t[k] < ta || run->t[k] > tb) continue;
    double w = ss_abs_rate(&run->p, 0, run->y + k * SS_NY);
    if (!isnan(prev)) d = fmax(d, fabs(w - prev));
    prev = w;
  }
  return d;
}

/* The options checked (NULL: the defaults) and the run long enough and not
 * at a steady state. */
static int check_opts(const ss_run *run, const ss_cycle_opts *opt, ss_cycle_opts *o,
                      ss_error *err) {
  if (opt)
    *o = *opt;
  else
    ss_cycle_opts_default(o);
  if (!run || run->n < 3) return ss_error_set(err, SS_EINVAL, "cycle: the run has fewer than 3 points");
  if (o->max_multiplicity < 1 || o->max_multiplicity > 64)
    return ss_error_set(err, SS_EINVAL, "cycle: max_multiplicity %d, accepted 1 .. 64",
                        o->max_multiplicity);
  if (!(o->tol_period > 0) || !(o->tol_amp > 0))
    return ss_error_set(err, SS_EINVAL, "cycle: tolerances %g, %g must be > 0", o->tol_period,
                        o->tol_amp);
  if (!(o->amp_min >= 0))
    return ss_error_set(err, SS_EINVAL, "cycle: amp_min %g must be >= 0", o->amp_min);
  double wrange = w1_range(run, o->t_settle, INFINITY);
  if (!(wrange >= o->amp_min))
    return ss_error_set(err, SS_ENOTFOUND,
                        "no cycle: w1 varies by %.3g rad/s after t = %g s (less than amp_min = "
                        "%g): a steady state",
                        wrange, o->t_settle, o->amp_min);
  return SS_OK;
}

/* The section crossings after t_settle into c (room for run->nev + run->n):
 * stick entries of wheel 1, or upward crossings of w1 through the level
 * (out->level).  Sets out->section; returns their count. */
static size_t crossings(const ss_run *run, const ss_cycle_opts *o, double *c, ss_cycle *out) {
  size_t nc = 0;
  int section = o->section;
  if (section == SS_SECTION_AUTO || section == SS_SECTION_STICK) {
    for (size_t i = 0; i < run->nev; i++) {
      const ss_event *e = &run->ev[i];
      if (e->wheel == 0 && e->kind == SS_EV_STICK && e->t >= o->t_settle) c[nc++] = e->t;
    }
    if (section == SS_SECTION_AUTO) section = nc >= 3 ? SS_SECTION_STICK : SS_SECTION_W1;
  }
  if (section == SS_SECTION_W1) {
    nc = 0;
    double level = o->level;
    if (isnan(level)) {
      double acc = 0;
      size_t m = 0;
      for (size_t k = 0; k < run->n; k++)
        if (run->t[k] >= o->t_settle) acc += ss_abs_rate(&run->p, 0, run->y + k * SS_NY), m++;
      level = m ? acc / (double)m : NAN;
    }
    out->level = level;
    double wp = NAN;
    for (size_t k = 0; k < run->n; k++) {
      double w = ss_abs_rate(&run->p, 0, run->y + k * SS_NY);
      if (k > 0 && run->t[k - 1] >= o->t_settle && wp < level && w >= level)
        c[nc++] = run->t[k - 1] + (run->t[k] - run->t[k - 1]) * (level - wp) / (w - wp);
      wp = w;
    }
  }
  out->section = section;
  out->n_crossings = (int)nc;
  return nc;
}

/* The last cycle from the nc crossings c: the smallest multiplicity whose
 * last two cycles agree (else 1), its period, amplitude and their changes. */
static void last_cycle(const ss_run *run, const ss_cycle_opts *o, const double *c, size_t nc,
                       ss_cycle *out) {
  int mult = 1, conv = 0;
  for (int m = 1; m <= o->max_multiplicity && 2 * (size_t)m + 1 <= nc; m++) {
    double T = c[nc - 1] - c[nc - 1 - m], Tp = c[nc - 1 - m] - c[nc - 1 - 2 * m];
    double A = w1_range(run, c[nc - 1 - m], c[nc - 1]);
    double Ap = w1_range(run, c[nc - 1 - 2 * m], c[nc - 1 - m]);
    /* Ranges read off the output grid are uncertain by up to one grid step
     * at each extreme: a coarse dt must not make one cycle look like two. */
    double grid = ss_run_turns(run) ? 0 : 2 * w1_grid_step(run, c[nc - 1 - 2 * m], c[nc - 1]);
    if (fabs(T - Tp) <= o->tol_period * T && fabs(A - Ap) <= o->tol_amp * A + grid) {
      mult = m;
      conv = 1;
      break;
    }
  }
  out->found = 1;
  out->converged = conv;
  out->multiplicity = mult;
  out->t_start = c[nc - 1 - mult];
  out->t_end = c[nc - 1];
  out->period = out->t_end - out->t_start;
  out->freq = 1 / out->period;
  out->amp_w1 = w1_range(run, out->t_start, out->t_end);
  if (nc >= 2 * (size_t)mult + 1) {
    out->period_prev = c[nc - 1 - mult] - c[nc - 1 - 2 * mult];
    out->dperiod = fabs(out->period - out->period_prev) / out->period;
    out->amp_w1_prev = w1_range(run, c[nc - 1 - 2 * mult], out->t_start);
    out->damp = fabs(out->amp_w1 - out->amp_w1_prev) / out->amp_w1;
  }
}

/* Min, max and time average of every series on the grid points inside the
 * last cycle (the extremes on the dense output for the series the run
 * recorded turning points of); the shaft series' range also in Mshaft_*. */
static int series_stats(const ss_run *run, const ss_series_info *shaft, ss_cycle *out,
                        ss_error *err) {
  out->nseries = ss_series_count();
  out->series = calloc(out->nseries, sizeof *out->series);
  if (!out->series) {
    out->nseries = 0;
    return ss_error_set(err, SS_ENOMEM, "cycle: out of memory");
  }
  size_t ka = 0, kb = 0;
  while (ka < run->n && run->t[ka] < out->t_start) ka++;
  kb = ka;
  while (kb + 1 < run->n && run->t[kb + 1] <= out->t_end) kb++;
  for (size_t i = 0; i < out->nseries; i++) {
    ss_series_range *s = &out->series[i];
    s->si = ss_series_at(i);
    s->min = INFINITY, s->max = -INFINITY;
    double acc = 0, prev = 0;
    for (size_t k = ka; k <= kb && k < run->n; k++) {
      double v = ss_series_value(run, s->si, k);
      s->min = fmin(s->min, v), s->max = fmax(s->max, v);
      if (k > ka) acc += 0.5 * (v + prev) * (run->t[k] - run->t[k - 1]);
      prev = v;
    }
    /* the extremes on the dense output where the run recorded them */
    double lo, hi;
    if (ka < run->n && ss_run_extremes(run, s->si, run->t[ka], run->t[kb], &lo, &hi))
      s->min = fmin(s->min, lo), s->max = fmax(s->max, hi);
    s->mean = kb > ka ? acc / (run->t[kb] - run->t[ka]) : prev;
    if (s->si == shaft) {
      out->Mshaft_min = s->min;
      out->Mshaft_max = s->max;
      out->Mshaft_range = s->max - s->min;
      out->Mshaft_peak = fmax(fabs(s->min), fabs(s->max));
    }
  }
  return SS_OK;
}

int ss_cycle_analyse(const ss_run *run, const ss_cycle_opts *opt, ss_cycle *out, ss_error *err) {
  memset(out, 0, sizeof *out);
  out->level = NAN;
  out->period = out->freq = out->period_prev = out->dperiod = NAN;
  out->amp_w1 = out->amp_w1_prev = out->damp = NAN;
  ss_cycle_opts o;
  int rc = check_opts(run, opt, &o, err);
  if (rc) return rc;
  size_t cap = run->nev + run->n;
  double *c = malloc(sizeof(double) * (cap ? cap : 1));
  if (!c) return ss_error_set(err, SS_ENOMEM, "cycle: out of memory");
  size_t nc = crossings(run, &o, c, out);
  if (nc < 2) {
    free(c);
    return ss_error_set(err, SS_ENOTFOUND,
                        "no cycle: %zu section crossing%s after t = %g s (%s); run longer", nc,
                        nc == 1 ? "" : "s", o.t_settle,
                        out->section == SS_SECTION_STICK ? "stick entries of wheel 1"
                                                         : "upward crossings of w1");
  }
  /* A decaying transient crosses the section a few times and then never
   * again: no cycle when the run goes on for more than DIED_OUT periods
   * after its last crossing. */
  double t_last = run->t[run->n - 1], T_last = c[nc - 1] - c[nc - 2];
  if (t_last - c[nc - 1] > DIED_OUT * T_last) {
    double tc = c[nc - 1];
    free(c);
    return ss_error_set(err, SS_ENOTFOUND,
                        "no cycle: the oscillation died out (last section crossing at t = %g s, "
                        "the run goes on to %g s)",
                        tc, t_last);
  }
  last_cycle(run, &o, c, nc, out);
  free(c);
  for (int w = 0; w < 2; w++)
    out->stick_frac[w] = ssi_stuck_time(run, w, out->t_start, out->t_end) / out->period;
  return series_stats(run, o.shaft, out, err);
}

