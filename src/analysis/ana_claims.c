/* What the paper's claims of section 3 need from one transient (analysis.h,
 * "Claims"): the lowest wheel rate, the stick entries and passages through
 * zero slip, the slip episodes and where the friction torque peaks in them,
 * the creep time up to the characteristic's maximum, the convergence of the
 * cycle ranges, and the harmonic content of the rotor rate on the limit
 * cycle.  Nothing here prints; the report words the verdicts. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ana_internal.h"

int ss_harmonic_fundamental(const double *x, size_t n, double dt, ss_harmonic *out,
                            ss_error *err) {
  if (n < 9)
    return ss_error_set(err, SS_EINVAL, "%zu samples: a period needs at least 9", n);
  if (!(dt > 0)) return ss_error_set(err, SS_EINVAL, "dt = %g s: expected a positive step", dt);
  double mean = 0, var = 0, a = 0, b = 0;
  for (size_t k = 0; k < n; k++) mean += x[k];
  mean /= (double)n;
  for (size_t k = 0; k < n; k++) var += (x[k] - mean) * (x[k] - mean);
  /* cos/sin of 2 pi k/n are orthogonal over the n samples of one period */
  for (size_t k = 0; k < n; k++) {
    double ph = 2 * M_PI * (double)k / (double)n;
    a += (x[k] - mean) * cos(ph);
    b += (x[k] - mean) * sin(ph);
  }
  double p1 = 2 * (a * a + b * b) / (double)n;
  out->n = n;
  out->mean = mean;
  out->amplitude = 2 * sqrt(a * a + b * b) / (double)n;
  out->freq = 1 / ((double)n * dt);
  out->share = var > 0 ? p1 / var : NAN;
  return SS_OK;
}

void ss_run_claims_opts_default(ss_run_claims_opts *o) {
  o->wheel = 0;
  o->t_from = 5;
  o->conv_tol = 0.01;
}

/* The times of the wheel's stick entries, in order (*t owned by the caller;
 * NULL when there are none).  The one walk of the event log for them here:
 * a library function of ana_cycle.c can replace it.  -1 when out of memory. */
static long stick_entries(const ss_run *r, int wheel, double **t) {
  size_t n = 0;
  *t = NULL;
  for (size_t i = 0; i < r->nev; i++) n += r->ev[i].wheel == wheel && r->ev[i].kind == SS_EV_STICK;
  if (n == 0) return 0;
  if (!(*t = malloc(n * sizeof **t))) return -1;
  n = 0;
  for (size_t i = 0; i < r->nev; i++)
    if (r->ev[i].wheel == wheel && r->ev[i].kind == SS_EV_STICK) (*t)[n++] = r->ev[i].t;
  return (long)n;
}

/* The end of the slip episode that event i (a break-away) begins: the
 * wheel's next stick entry or passage through zero slip, or the run's end. */
static double episode_end(const ss_run *r, size_t i) {
  int w = r->ev[i].wheel;
  for (size_t j = i + 1; j < r->nev; j++)
    if (r->ev[j].wheel == w && (r->ev[j].kind == SS_EV_STICK || r->ev[j].kind == SS_EV_THROUGH))
      return r->ev[j].t;
  return r->t[r->n - 1];
}

/* The whole run: lowest rate, event counts, the stuck wheels' rates. */
static void whole_run(const ss_run *r, ss_run_claims *c) {
  const ss_series_info *sw1 = ss_series_find("w1"), *sw2 = ss_series_find("w2");
  /* the lowest rates on the dense output (issue 25: not the grid's) */
  double lo1 = INFINITY, lo2 = INFINITY, hi;
  if (r->n > 0) {
    ss_run_extremes(r, sw1, r->t[0], r->t[r->n - 1], &lo1, &hi);
    ss_run_extremes(r, sw2, r->t[0], r->t[r->n - 1], &lo2, &hi);
  }
  c->wmin_all = fmin(lo1, lo2);
  for (size_t i = 0; i < r->nev; i++) {
    c->n_through += r->ev[i].kind == SS_EV_THROUGH;
    c->n_stick += r->ev[i].kind == SS_EV_STICK;
  }
  /* the stored state right after a stick is the stuck state: w = v/r */
  double roll = r->p.v / r->p.r;
  for (size_t k = 0; k < r->n; k++)
    for (int w = 0; w < 2; w++)
      if (r->mode[2 * k + w] == SS_STUCK)
        c->stick_w_err = fmax(c->stick_w_err, fabs(ss_abs_rate(&r->p, w, r->y + k * SS_NY) - roll));
}

/* The slip episodes after t_from: where the friction torque peaks, and the
 * creep from the break-away until the rate passes w_M. */
static void episodes(const ss_run *r, const ss_run_claims_opts *o, double w_M,
                     const ss_series_info *sw, const ss_series_info *smt, ss_run_claims *c) {
  double sum = 0, csum = 0;
  for (size_t i = 0; i < r->nev; i++) {
    const ss_event *ev = &r->ev[i];
    if (ev->wheel != o->wheel || ev->kind != SS_EV_BREAK || ev->t < o->t_from) continue;
    size_t k0 = ss_run_index(r, ev->t), k1 = ss_run_index(r, episode_end(r, i)), kbest = k0;
    double best = -INFINITY;
    for (size_t k = k0; k <= k1 && k < r->n; k++) {
      double m = ss_series_value(r, smt, k);
      if (m > best) best = m, kbest = k;
    }
    if (k1 > k0 + 1) {
      sum += ss_series_value(r, sw, kbest);
      c->episodes++;
    }
    for (size_t k = k0; k < r->n && !isnan(w_M); k++)
      if (ss_series_value(r, sw, k) > w_M) {
        csum += r->t[k] - ev->t;
        c->n_creep++;
        break;
      }
  }
  c->w_at_peak_friction = c->episodes ? sum / c->episodes : NAN;
  c->creep_time = c->n_creep ? csum / c->n_creep : NAN;
}

/* The rate's range between successive stick entries, and from which entry on
 * every range is within conv_tol of the last.  -1 when out of memory. */
static int ranges(const ss_run *r, const ss_run_claims_opts *o, const ss_series_info *sw,
                  ss_run_claims *c) {
  double *ts;
  long ns = stick_entries(r, o->wheel, &ts);
  if (ns < 0) return -1;
  double *amps = ns >= 3 ? malloc((size_t)(ns - 1) * sizeof *amps) : NULL;
  if (ns >= 3 && !amps) {
    free(ts);
    return -1;
  }
  for (long i = 0; ns >= 3 && i + 1 < ns; i++) {
    size_t k0 = ss_run_index(r, ts[i]), k1 = ss_run_index(r, ts[i + 1]);
    double lo, hi;
    ss_run_extremes(r, sw, r->t[k0], r->t[k1], &lo, &hi);
    amps[c->n_ranges++] = hi - lo;
  }
  if (c->n_ranges > 0) {
    int i = c->n_ranges - 1;
    c->amp_first = amps[0];
    c->amp_last = amps[i];
    while (i > 0 && fabs(amps[i - 1] - c->amp_last) <= o->conv_tol * c->amp_last) i--;
    c->t_conv = ts[i];
  }
  free(amps);
  free(ts);
  return 0;
}

/* The peak rate and the rotor rate's fundamental on the cycle [t_start,
 * t_end).  -1 when out of memory. */
static int on_cycle(const ss_run *r, const ss_cycle *cyc, const ss_series_info *sw,
                    ss_run_claims *c) {
  const ss_series_info *swr = ss_series_find("wr");
  size_t k0 = ss_run_index(r, cyc->t_start), k1 = ss_run_index(r, cyc->t_end);
  size_t n = k1 > k0 ? k1 - k0 : 0;
  double hi = -INFINITY;
  double *x = n ? malloc(n * sizeof *x) : NULL;
  if (n && !x) return -1;
  for (size_t k = k0; k < k1; k++) {
    hi = fmax(hi, ss_series_value(r, sw, k));
    x[k - k0] = ss_series_value(r, swr, k);
  }
  /* the peak on the dense output */
  double lo, hd;
  if (k1 > k0 && ss_run_extremes(r, sw, r->t[k0], r->t[k1 - 1], &lo, &hd)) hi = fmax(hi, hd);
  c->wmax_cycle = hi;
  ss_error e;
  if (ss_harmonic_fundamental(x, n, r->p.dt, &c->wr, &e) != SS_OK) c->wr.share = NAN;
  free(x);
  return 0;
}

int ss_run_claims_measure(const ss_run *r, double w_M, const ss_cycle *cyc,
                          const ss_run_claims_opts *opt, ss_run_claims *out, ss_error *err) {
  ss_run_claims_opts o;
  if (opt) o = *opt;
  else ss_run_claims_opts_default(&o);
  if (!r || r->n == 0) return ss_error_set(err, SS_EINVAL, "an empty run has nothing to measure");
  if (o.wheel != 0 && o.wheel != 1)
    return ss_error_set(err, SS_EINVAL, "wheel %d: accepted 0 or 1", o.wheel);
  const ss_series_info *sw = ss_series_find(o.wheel ? "w2" : "w1"),
                       *smt = ss_series_find(o.wheel ? "Mt2" : "Mt1");
  ss_run_claims c;
  memset(&c, 0, sizeof c);
  c.amp_first = c.amp_last = c.t_conv = c.wmax_cycle = NAN;
  c.wr.mean = c.wr.amplitude = c.wr.freq = c.wr.share = NAN;
  whole_run(r, &c);
  episodes(r, &o, w_M, sw, smt, &c);
  if (ranges(r, &o, sw, &c) || (cyc && cyc->found && on_cycle(r, cyc, sw, &c)))
    return ss_error_set(err, SS_ENOMEM, "out of memory measuring a run of %zu points", r->n);
  *out = c;
  return SS_OK;
}
