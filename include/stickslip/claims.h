/* stickslip analysis layer, what the paper's section 3 says of a transient, measured on a run.
 *
 * Units are SI throughout (N, m, s, rad, Nm, Hz).  Nothing here prints: every
 * function returns an SS_* status and fills an ss_error; results are plain
 * data.  stickslip/analysis.h includes this header with the others. */
#ifndef STICKSLIP_CLAIMS_H
#define STICKSLIP_CLAIMS_H

#include <signal.h>
#include <stddef.h>

#include "stickslip/orbit.h"

/* ---- Claims: what the paper's section 3 says of a transient, measured ------ */

/* The fundamental of a sampled signal x[0..n-1] (step dt) taken as one
 * period: its projection on cos and sin of 2 pi k/n (orthogonal over a whole
 * period).  For x = m + A sin(2 pi k/n + p): mean m, amplitude A, freq
 * 1/(n dt), share 1. */
typedef struct ss_harmonic {
  size_t n;         /* samples */
  double mean;      /* mean of the samples */
  double amplitude; /* amplitude of the fundamental, units of x */
  double freq;      /* Hz, 1 / (n dt): the fundamental's frequency */
  double share;     /* share of the variance (about the mean) in the
                       fundamental, 0..1; NaN for a constant signal */
} ss_harmonic;

/* SS_EINVAL when n < 9 (too few samples for a period) or dt is not
 * positive; otherwise SS_OK. */
int ss_harmonic_fundamental(const double *x, size_t n, double dt, ss_harmonic *out,
                            ss_error *err);

/* Options of ss_run_claims_measure.  ss_run_claims_opts_default fills the
 * defaults shown. */
typedef struct ss_run_claims_opts {
  int wheel;       /* the wheel measured: 0 (w1, Mt1) or 1 (w2, Mt2) (0) */
  double t_from;   /* s, break-aways from here on count as episodes (5) */
  double conv_tol; /* relative: a cycle's range counts as the final one when
                      within conv_tol of it (0.01) */
} ss_run_claims_opts;

void ss_run_claims_opts_default(ss_run_claims_opts *o);

/* What the paper's claims of section 3 need from one transient.  Counts are
 * complete (no cap); a quantity that cannot be measured is NaN. */
typedef struct ss_run_claims {
  double wmin_all;     /* rad/s, lowest rate of either wheel over the run */
  int n_stick;         /* stick entries of both wheels (SS_EV_STICK) */
  int n_through;       /* passages through zero slip of both wheels */
  double stick_w_err;  /* rad/s, largest |w - v/r| of a stuck wheel at an
                          output point (0: exactly at zero slip) */
  /* slip episodes of the wheel: from a break-away at t >= t_from to its next
   * stick entry or passage through zero slip (or the run's end) */
  int episodes;        /* those spanning more than one output step */
  double w_at_peak_friction; /* rad/s, mean rate where the wheel's friction
                                torque peaks in an episode */
  int n_creep;         /* break-aways after which the rate passes w_M */
  double creep_time;   /* s, mean time from such a break-away until the
                          rate first exceeds w_M (the creep on the
                          ascending branch) */
  /* the wheel's rate range between successive stick entries of it */
  int n_ranges;        /* stick entries of the wheel minus one (0 below 3
                          entries: then the ranges are NaN) */
  double amp_first, amp_last; /* rad/s, the first and the last range */
  double t_conv;       /* s, the stick entry from which every range is
                          within conv_tol of the last */
  /* on the cycle given (NaN without one) */
  double wmax_cycle;   /* rad/s, peak of the wheel rate on the output grid */
  ss_harmonic wr;      /* the rotor rate's fundamental over the cycle
                          (share NaN with fewer than 9 samples) */
} ss_run_claims;

/* Measures a run: r its transient, w_M (rad/s) the abscissa of the
 * characteristic's maximum (NaN: no creep time), cyc its limit cycle (NULL
 * or not found: no cycle quantities), o NULL for the defaults.  SS_EINVAL
 * for an empty run or a bad wheel, SS_ENOMEM; *out is filled on SS_OK. */
int ss_run_claims_measure(const ss_run *r, double w_M, const ss_cycle *cyc,
                          const ss_run_claims_opts *o, ss_run_claims *out, ss_error *err);

#endif
