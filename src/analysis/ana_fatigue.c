/* Rainflow counting (ASTM E1049-85, three-point method with the
 * starting-point rule and the residue counted as half cycles) and Miner's
 * damage sum for an S-N curve N = N_ref (S_ref/S)^k. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ana_internal.h"

/* Reduces x to its reversals (indices into idx; returns their count).  The
 * first and last points always count.  gate = 0: plateaus are merged (first
 * point kept) and points that continue the direction are dropped.  gate > 0:
 * a hysteresis filter, a reversal counts only once the signal has moved back
 * from the running extreme by at least gate. */
static size_t reversals(const double *x, size_t n, double gate, size_t *idx) {
  size_t m = 0;
  if (gate <= 0) {
    for (size_t i = 0; i < n; i++) {
      if (m > 0 && x[i] == x[idx[m - 1]]) continue;
      if (m >= 2 && (x[idx[m - 1]] - x[idx[m - 2]]) * (x[i] - x[idx[m - 1]]) > 0) {
        idx[m - 1] = i; /* the last point was not a reversal */
        continue;
      }
      idx[m++] = i;
    }
    return m;
  }
  int dir = 0;
  size_t ext = 0;
  idx[m++] = 0;
  for (size_t i = 1; i < n; i++) {
    if (dir == 0) {
      if (fabs(x[i] - x[0]) >= gate) dir = x[i] > x[0] ? 1 : -1, ext = i;
    } else if (dir * (x[i] - x[ext]) > 0) {
      ext = i;
    } else if (dir * (x[ext] - x[i]) >= gate) {
      idx[m++] = ext;
      dir = -dir;
      ext = i;
    }
  }
  if (dir != 0) idx[m++] = ext;
  return m;
}

int ss_rainflow_count(const double *x, size_t n, double gate, ss_rainflow *out, ss_error *err) {
  memset(out, 0, sizeof *out);
  if (n > 0 && !x) return ss_error_set(err, SS_EINVAL, "rainflow: no data");
  if (!(gate >= 0)) return ss_error_set(err, SS_EINVAL, "rainflow gate %g: need >= 0", gate);
  for (size_t i = 0; i < n; i++)
    if (!isfinite(x[i])) return ss_error_set(err, SS_EINVAL, "rainflow: value %zu is not finite", i);
  if (n < 2) return SS_OK;
  size_t *idx = malloc(sizeof(size_t) * n), *stk = malloc(sizeof(size_t) * n);
  ss_rf_cycle *cyc = malloc(sizeof(ss_rf_cycle) * n);
  if (!idx || !stk || !cyc) {
    free(idx), free(stk), free(cyc);
    return ss_error_set(err, SS_ENOMEM, "rainflow: out of memory for %zu points", n);
  }
  size_t m = reversals(x, n, gate, idx), top = 0, nc = 0;
  out->n_reversals = m;
  /* stk holds the points not yet discarded; stk[0] is the current start S */
  for (size_t i = 0; i < m; i++) {
    stk[top++] = idx[i];
    while (top >= 3) {
      double X = fabs(x[stk[top - 1]] - x[stk[top - 2]]);
      double Y = fabs(x[stk[top - 2]] - x[stk[top - 3]]);
      if (X < Y) break;
      size_t a = stk[top - 3], b = stk[top - 2];
      double lo = fmin(x[a], x[b]), hi = fmax(x[a], x[b]);
      if (top == 3) { /* Y contains the starting point: half cycle, drop S */
        cyc[nc++] = (ss_rf_cycle){Y, 0.5 * (lo + hi), 0.5, a, b};
        stk[0] = stk[1];
        stk[1] = stk[2];
        top = 2;
      } else { /* full cycle, drop both points of Y */
        cyc[nc++] = (ss_rf_cycle){Y, 0.5 * (lo + hi), 1.0, a, b};
        stk[top - 3] = stk[top - 1];
        top -= 2;
      }
    }
  }
  for (size_t i = 0; i + 1 < top; i++) { /* residue: half cycles */
    size_t a = stk[i], b = stk[i + 1];
    double lo = fmin(x[a], x[b]), hi = fmax(x[a], x[b]);
    cyc[nc++] = (ss_rf_cycle){hi - lo, 0.5 * (lo + hi), 0.5, a, b};
  }
  free(idx);
  free(stk);
  out->n = nc;
  out->c = nc ? realloc(cyc, sizeof(ss_rf_cycle) * nc) : (free(cyc), NULL);
  if (nc && !out->c) out->c = cyc;
  for (size_t i = 0; i < nc; i++) {
    if (out->c[i].count == 1)
      out->full += 1;
    else
      out->half += 1;
  }
  return SS_OK;
}

void ss_rainflow_free(ss_rainflow *r) {
  if (!r) return;
  free(r->c);
  r->c = NULL;
  r->n = 0;
}

int ss_rainflow_histogram(const ss_rainflow *r, int nbins, double range_max, double *edges,
                          double *counts, ss_error *err) {
  if (nbins < 1) return ss_error_set(err, SS_EINVAL, "histogram: %d bins, need >= 1", nbins);
  double top = range_max;
  if (!(top > 0)) {
    top = 0;
    for (size_t i = 0; i < r->n; i++) top = fmax(top, r->c[i].range);
    if (top == 0) top = 1;
  }
  for (int b = 0; b <= nbins; b++) edges[b] = top * b / nbins;
  for (int b = 0; b < nbins; b++) counts[b] = 0;
  for (size_t i = 0; i < r->n; i++) {
    double q = r->c[i].range / top * nbins;
    if (q > nbins) continue; /* above range_max: not binned */
    int b = (int)q;
    if (b >= nbins) b = nbins - 1;
    counts[b] += r->c[i].count;
  }
  return SS_OK;
}

double ss_shaft_stress_per_torque(double d) { return 16 / (M_PI * d * d * d); }

double ss_shaft_diameter(double stress_per_torque) { return cbrt(16 / (M_PI * stress_per_torque)); }

void ss_sn_curve_default(ss_sn_curve *sn) {
  sn->k = 5;
  sn->S_ref = 100e6;
  sn->N_ref = 2e6;
  sn->S_cut = 0;
  sn->stress_per_unit = ss_shaft_stress_per_torque(0.16);
}

/* The damage of n cycles of stress range S (none below the cut-off). */
static double cycle_damage(const ss_sn_curve *sn, double S, double n) {
  if (S <= 0 || S < sn->S_cut) return 0;
  return n / (sn->N_ref * pow(sn->S_ref / S, sn->k));
}

void ss_miner_bins(const ss_rainflow *r, const ss_sn_curve *sn, int nbins, const double *edges,
                   double *damage) {
  for (int b = 0; b < nbins; b++) damage[b] = 0;
  for (size_t i = 0; i < r->n; i++) {
    double S = r->c[i].range * sn->stress_per_unit;
    double w = edges[nbins] > 0 ? r->c[i].range / edges[nbins] * (double)nbins : 0;
    long b = (long)w;
    if (b >= nbins) b = nbins - 1;
    if (b < 0) b = 0;
    damage[b] += cycle_damage(sn, S, r->c[i].count);
  }
}

int ss_miner_damage(const ss_rainflow *r, const ss_sn_curve *sn, double duration,
                    ss_damage *out, ss_error *err) {
  if (!(sn->k > 0) || !(sn->S_ref > 0) || !(sn->N_ref > 0) || !(sn->S_cut >= 0) ||
      !(sn->stress_per_unit > 0))
    return ss_error_set(err, SS_EINVAL,
                        "S-N curve k = %g, S_ref = %g Pa, N_ref = %g, S_cut = %g Pa, "
                        "stress per unit = %g: need k, S_ref, N_ref, stress per unit > 0 and "
                        "S_cut >= 0",
                        sn->k, sn->S_ref, sn->N_ref, sn->S_cut, sn->stress_per_unit);
  if (!(duration > 0) || !isfinite(duration))
    return ss_error_set(err, SS_EINVAL, "damage duration %g s: need > 0", duration);
  memset(out, 0, sizeof *out);
  for (size_t i = 0; i < r->n; i++) {
    double S = r->c[i].range * sn->stress_per_unit;
    out->cycles += r->c[i].count;
    out->S_max = fmax(out->S_max, S);
    out->damage += cycle_damage(sn, S, r->c[i].count);
  }
  out->duration = duration;
  out->per_second = out->damage / duration;
  out->life_s = out->damage > 0 ? 1 / out->per_second : INFINITY;
  out->life_h = out->life_s / 3600;
  return SS_OK;
}

/* Rainflow and damage of the reversals tt, y (n of them, malloc'ed: freed
 * here) of a series of run between its output points i0 and i1. */
static int count_reversals(const ss_run *run, size_t i0, size_t i1, double *tt, double *y,
                           size_t n, double gate, int periodic, const ss_sn_curve *sn,
                           ss_rainflow *rf, ss_damage *out, ss_error *err) {
  int rc;
  double *x = malloc(sizeof(double) * (n + 1));
  size_t *map = malloc(sizeof(size_t) * (n + 1));
  if (!x || !map) {
    free(x), free(map), free(tt), free(y);
    return ss_error_set(err, SS_ENOMEM, "fatigue: out of memory for %zu points", n);
  }
  size_t m = n;
  if (periodic && n >= 2) {
    /* one period: drop the closing point, start and end at the largest value */
    size_t p = n - 1, big = 0;
    for (size_t k = 1; k < p; k++)
      if (y[k] > y[big]) big = k;
    for (size_t k = 0; k <= p; k++) {
      size_t j = (big + k) % p;
      x[k] = y[j];
      map[k] = ss_run_index(run, tt[j]);
    }
    m = p + 1;
  } else {
    for (size_t k = 0; k < n; k++) x[k] = y[k], map[k] = ss_run_index(run, tt[k]);
  }
  free(tt), free(y);
  ss_rainflow r;
  rc = ss_rainflow_count(x, m, gate, &r, err);
  free(x);
  if (rc) {
    free(map);
    return rc;
  }
  for (size_t k = 0; k < r.n; k++) r.c[k].i_start = map[r.c[k].i_start], r.c[k].i_end = map[r.c[k].i_end];
  free(map);
  rc = ss_miner_damage(&r, sn, run->t[i1] - run->t[i0], out, err);
  if (rf && !rc)
    *rf = r;
  else
    ss_rainflow_free(&r);
  return rc;
}

/* The turning points of v (run's output points) over i0 .. i1: where the
 * series turns (a run of equal values once), and the window's ends. */
static int value_reversals(const ss_run *run, const double *v, size_t i0, size_t i1, double **ttp,
                           double **yp, size_t *np, ss_error *err) {
  double *tt = malloc(sizeof(double) * (i1 - i0 + 1)), *y = malloc(sizeof(double) * (i1 - i0 + 1));
  if (!tt || !y) {
    free(tt), free(y);
    return ss_error_set(err, SS_ENOMEM, "fatigue: out of memory");
  }
  size_t n = 0;
  for (size_t k = i0; k <= i1; k++) {
    if (n >= 2 && ((y[n - 1] - y[n - 2]) * (v[k] - y[n - 1]) > 0 || v[k] == y[n - 1]))
      n--; /* the last kept point is no reversal: replaced */
    if (n == 1 && v[k] == y[0]) continue;
    tt[n] = run->t[k], y[n++] = v[k];
  }
  *ttp = tt, *yp = y, *np = n;
  return SS_OK;
}

/* The count over run's window [t0, t1] of the series si (its turning points
 * on the dense output between the window's output points, the output
 * points themselves for a series without a record), of a description's
 * affine series ls (its turning points on the dense output) or, both NULL,
 * of the values v at the output points. */
static int fatigue_of(const ss_run *run, const ss_series_info *si, const ss_lin_series *ls,
                      const double *v, double t0, double t1, double gate, int periodic,
                      const ss_sn_curve *sn, ss_rainflow *rf, ss_damage *out, ss_error *err) {
  if (!run || run->n < 2 || !(si || ls || v))
    return ss_error_set(err, SS_EINVAL, "fatigue: need a run with at least 2 points and a series");
  size_t i0 = ss_run_index(run, t0), i1 = ss_run_index(run, t1);
  if (i1 <= i0 + (periodic ? 1 : 0))
    return ss_error_set(err, SS_EINVAL, "fatigue window [%g, %g] s holds too few points", t0, t1);
  double *tt, *y;
  size_t n;
  int rc = si   ? ss_run_reversals(run, si, run->t[i0], run->t[i1], &tt, &y, &n, err)
           : ls ? ss_run_linear_reversals(run, ls, run->t[i0], run->t[i1], &tt, &y, &n, err)
                : value_reversals(run, v, i0, i1, &tt, &y, &n, err);
  if (rc) return rc;
  return count_reversals(run, i0, i1, tt, y, n, gate, periodic, sn, rf, out, err);
}

int ss_run_fatigue(const ss_run *run, const ss_series_info *si, double t0, double t1, double gate,
                   int periodic, const ss_sn_curve *sn, ss_rainflow *rf, ss_damage *out,
                   ss_error *err) {
  return fatigue_of(run, si, NULL, NULL, t0, t1, gate, periodic, sn, rf, out, err);
}

int ss_values_fatigue(const ss_run *run, const double *v, double t0, double t1, double gate,
                      int periodic, const ss_sn_curve *sn, ss_rainflow *rf, ss_damage *out,
                      ss_error *err) {
  return fatigue_of(run, NULL, NULL, v, t0, t1, gate, periodic, sn, rf, out, err);
}

int ss_lin_fatigue(const ss_run *run, const ss_lin_series *ls, double t0, double t1, double gate,
                   int periodic, const ss_sn_curve *sn, ss_rainflow *rf, ss_damage *out,
                   ss_error *err) {
  return fatigue_of(run, NULL, ls, NULL, t0, t1, gate, periodic, sn, rf, out, err);
}

/* The measures of a drive's run from t0 to its end (analysis.h). */
void ss_run_drive_measure(const ss_run *r, double t0, ss_drive_measure *out) {
  const ss_series_info *t1 = ss_series_find("tau1"), *t2 = ss_series_find("tau2");
  const ss_series_info *ms = ss_series_find("Mshaft"), *s1 = ss_series_find("s1"),
                       *s2 = ss_series_find("s2");
  int sticks = 0;
  for (size_t i = 0; i < r->nev; i++)
    if (r->ev[i].t >= t0 && r->ev[i].kind == SS_EV_STICK) sticks++;
  double lo, hi, tend = r->t[r->n - 1];
  /* the means over time from the integrals on the dense output, not the grid */
  double tau = 0.5 * (ss_run_mean(r, t1, t0, tend) + ss_run_mean(r, t2, t0, tend));
  double sl = 0.5 * (ss_run_mean(r, s1, t0, tend) + ss_run_mean(r, s2, t0, tend));
  /* the axle torque's extremes on the dense output, not the grid */
  ss_run_extremes(r, ms, r->t[ss_run_index(r, t0)], r->t[r->n - 1], &lo, &hi);
  ss_sn_curve sn;
  ss_sn_curve_default(&sn);
  ss_damage d;
  ss_error e;
  double life = NAN;
  /* reversals under 1 Nm (the solver's ripple of a steady torque) are not load cycles */
  if (ss_run_fatigue(r, ms, t0, r->t[r->n - 1], 1.0, 0, &sn, NULL, &d, &e) == SS_OK) life = d.life_h;
  out->sticks = sticks;
  out->tau = tau;
  out->slip = sl;
  out->msh_min = lo;
  out->msh_max = hi;
  out->life_h = life;
}
