/* stickslip analysis layer, fatigue of a shaft: rainflow counting, S-N curves and Miner's rule, on a
 * run or a periodic orbit.
 *
 * Units are SI throughout (N, m, s, rad, Nm, Hz).  Nothing here prints: every
 * function returns an SS_* status and fills an ss_error; results are plain
 * data.  stickslip/analysis.h includes this header with the others. */
#ifndef STICKSLIP_FATIGUE_H
#define STICKSLIP_FATIGUE_H

#include <signal.h>
#include <stddef.h>

#include "stickslip/orbit.h"

/* ---- 5. Fatigue: rainflow counting and Miner's rule ------------------------ */

typedef struct ss_rf_cycle {
  double range;  /* max - min of the cycle, in the series' unit */
  double mean;
  double count;  /* 1 for a full cycle, 0.5 for a half cycle (residue) */
  size_t i_start, i_end; /* indices into the input of its two reversals */
} ss_rf_cycle;

typedef struct ss_rainflow {
  size_t n;          /* cycles */
  ss_rf_cycle *c;    /* owned; in the order they were counted */
  size_t n_reversals;/* turning points after removing plateaus and the gate */
  double full, half; /* numbers of full and half cycles */
} ss_rainflow;

/* Rainflow counting per the rainflow practice of ASTM E1049-85 (reapproved
 * 2017), the three-point method: the series is reduced to its reversals (plateaus and
 * non-reversals removed; reversals of less than `gate` between neighbours
 * are filtered, gate = 0 keeps all); a range Y that is not larger than the
 * next range X is counted as one cycle, or as a half cycle when it contains
 * the starting point; the residue at the end is counted as half cycles.
 * The ASTM example -2,1,-3,5,-1,3,-4,4,-2 gives ranges 3 (0.5), 4 (1.5),
 * 6 (0.5), 8 (1), 9 (0.5).  Free with ss_rainflow_free. */
int ss_rainflow_count(const double *x, size_t n, double gate, ss_rainflow *out,
                      ss_error *err);
void ss_rainflow_free(ss_rainflow *r);

/* Counts per range bin: nbins bins of equal width over [0, range_max]
 * (range_max <= 0: the largest range); edges[nbins+1] and counts[nbins] are
 * filled (cycle counts, half cycles as 0.5).  A range equal to range_max goes
 * in the last bin. */
int ss_rainflow_histogram(const ss_rainflow *r, int nbins, double range_max, double *edges,
                          double *counts, ss_error *err);

/* S-N curve N(S) = N_ref (S_ref / S)^k of the stress range S, and the
 * conversion of a torque range to a stress range.  Defaults
 * (ss_sn_curve_default): shear stress in a solid round axle, S = 16 M /
 * (pi d^3) with d = 0.16 m; k = 5, S_ref = 100 MPa at N_ref = 2e6 cycles: the
 * shear-stress S-N curve of the IIW recommendations (Hobbacher, IIW document
 * XIII-2460-13 / 2016, FAT 100 with slope m = 5 for shear in parent metal),
 * the same slope Eurocode 3 (EN 1993-1-9, Fig. 7.2, fatigue strength curves
 * for shear stress ranges, N_C = 2e6) uses.  k = 3 (IIW, welded details in
 * normal stress) would be the choice for a welded attachment in bending;
 * the axle is loaded in torsion, hence k = 5.  No endurance limit (Miner's
 * elementary rule, S_cut = 0), which is conservative.  These are placeholders: a real axle's assessment
 * uses its own material and detail data (EN 13103/13104 for railway axles,
 * with notch factors at the wheel seats), which the caller should supply. */
typedef struct ss_sn_curve {
  double k;          /* slope exponent (5) */
  double S_ref;      /* Pa, reference stress range (100e6) */
  double N_ref;      /* cycles at S_ref (2e6) */
  double S_cut;      /* Pa, ranges below this do no damage (0) */
  double stress_per_unit; /* Pa per unit of the counted series: for torque in
                             Nm, 16/(pi d^3) with d = 0.16 m (1.2434e3 Pa/Nm) */
} ss_sn_curve;

void ss_sn_curve_default(ss_sn_curve *sn);

/* Shear stress per unit torque at the surface of a solid round shaft of
 * diameter d (m): 16/(pi d^3), Pa per Nm (tau = 16 M/(pi d^3)); and its
 * inverse, the diameter of a given stress per unit torque. */
double ss_shaft_stress_per_torque(double d);
double ss_shaft_diameter(double stress_per_torque);

/* Miner's damage of the rainflow cycles per bin of a histogram (edges[0 ..
 * nbins] as ss_rainflow_histogram gives them): the same rule as
 * ss_miner_damage, each cycle in the bin of its range (the last bin holds
 * its upper edge).  damage[0 .. nbins-1] is overwritten. */
void ss_miner_bins(const ss_rainflow *r, const ss_sn_curve *sn, int nbins, const double *edges,
                   double *damage);

typedef struct ss_damage {
  double damage;      /* Miner sum over the counted cycles */
  double duration;    /* s, the time the cycles were counted over */
  double per_second;  /* damage / duration, 1/s */
  double life_s;      /* s of operation until damage 1 (inf when 0) */
  double life_h;      /* h, same */
  double S_max;       /* Pa, largest stress range counted */
  double cycles;      /* total cycles (half cycles as 0.5) */
} ss_damage;

/* Miner sum of the rainflow cycles for the curve; duration > 0. */
int ss_miner_damage(const ss_rainflow *r, const ss_sn_curve *sn, double duration,
                    ss_damage *out, ss_error *err);

/* Rainflow and damage of one registry series of a run on the output points
 * nearest to [t0, t1].  periodic = 1 treats the window as one period of a
 * periodic load (e.g. the cycle's t_start, t_end): the closing point is
 * dropped and the samples are rotated to start and end at the largest
 * value, so that no spurious residue is counted and the damage of the cycle
 * divided by its period is the damage per second of steady operation.
 * periodic = 0 counts the window as it is (residue as half cycles).  The
 * cycles' indices refer to the run's output points.  rf may be NULL;
 * otherwise the caller frees it. */
int ss_run_fatigue(const ss_run *run, const ss_series_info *si, double t0, double t1,
                   double gate, int periodic, const ss_sn_curve *sn, ss_rainflow *rf,
                   ss_damage *out, ss_error *err);

/* The same for a series given by its values v at the run's output points
 * (a drive description's LINK.M): reversals read off the output points, so
 * resolved to the output step dt. */
int ss_values_fatigue(const ss_run *run, const double *v, double t0, double t1, double gate,
                      int periodic, const ss_sn_curve *sn, ss_rainflow *rf, ss_damage *out,
                      ss_error *err);
/* The same for a description's series affine in its state (a shaft's or
 * gear's torque, a twist, a rate): reversals on the integrator's dense
 * output (ss_run_linear_reversals), independent of the output step. */
int ss_lin_fatigue(const ss_run *run, const ss_lin_series *ls, double t0, double t1, double gate,
                   int periodic, const ss_sn_curve *sn, ss_rainflow *rf, ss_damage *out,
                   ss_error *err);

/* The measures of a drive's run from t0 to its end (control compares them
 * with and without the adhesion controller): the stick entries of either
 * wheel after t0, the mean over the output points of the adhesion used
 * (tau1 + tau2)/2 and of the slip (s1 + s2)/2 (m/s; NaN without points),
 * the axle torque's range (Nm) and the axle's Miner life (h) under it with
 * the default S-N curve (ss_sn_curve_default; reversals under 1 Nm gated:
 * the solver's ripple of a steady torque is no load cycle); life_h is NaN
 * when the count fails, inf without cycles. */
typedef struct ss_drive_measure {
  int sticks;
  double tau, slip;        /* -, m/s */
  double msh_min, msh_max; /* Nm */
  double life_h;           /* h */
} ss_drive_measure;
void ss_run_drive_measure(const ss_run *run, double t0, ss_drive_measure *out);
/* The same measures of a drive description's transient of T s from start
 * (NULL: its rolling state), from t0 s after the start on: the stick entries
 * of every contact, the mean adhesion and slip of all contacts, and the
 * torque of elastic link `link` (index into sys->link; -1: none, its
 * entries NaN), its extremes and turning points taken from the integrator's
 * dense output while it runs (not from an output grid), the life as
 * ss_run_drive_measure's.  SS_EINTR when stopped. */
int ss_sys_run_measure(const ss_system *sys, const ss_params *p, const ss_sys_state *start,
                       double T, double t0, int link, const volatile sig_atomic_t *stop,
                       ss_drive_measure *out, ss_error *err);

/* Rainflow count and Miner damage of one series over one period of a
 * converged orbit, from its exact turning points (independent of any output
 * grid); damage per second = damage / period. */
int ss_orbit_fatigue(const ss_orbit *orb, const char *series, const ss_sn_curve *sn,
                     ss_rainflow *rf, ss_damage *out, ss_error *err);

#endif
