/* The turning points of a transient's series, recorded during integration
 * (sim_turns.c); private to the sim layer. */
#ifndef SIM_TURNS_H
#define SIM_TURNS_H

#include "stickslip/sim.h"

enum { SSI_TURNS_MAX = 64, SSI_INT_MAX = 8 };

typedef struct ssi_turns {
  int idx[SSI_TURNS_MAX]; /* the series tracked */
  int nidx;
  const ss_params *p;
  const double *y0;
  size_t ns;        /* ss_series_count() */
  ss_turns *turns;  /* per series */
  double *last_d, *last_v;
  int have_last;    /* last_d belongs to the current step's start */
  /* the integrals (ss_turns.ci) */
  int iidx[SSI_INT_MAX]; /* the series integrated */
  int niidx;
  int int_on;       /* the first step has set the lattice's start */
  double c_t;       /* the integrals are up to this time */
  double c_v[SSI_INT_MAX];
  int have_end;     /* f_end holds the series at c_t in the current mode (no event since) */
  double f_end[SSI_INT_MAX];
  int nomem;
} ssi_turns;

int ssi_turns_init(ssi_turns *tr, const ss_params *p, const double *y0, ss_error *err);
void ssi_turns_free(ssi_turns *tr);
/* The record, owned by the caller from now on (free with ss_turns_free_all). */
ss_turns *ssi_turns_take(ssi_turns *tr);
void ss_turns_free_all(ss_turns *t, size_t ns);
/* From the step observer, on [t0, t1] with the step's modes. */
int ssi_turns_step(ssi_turns *tr, const ss_integrator *it, double t0, double t1, const int *mode);
/* From the event observer. */
int ssi_turns_event(ssi_turns *tr, double t, const double *yb, const double *ya, const int *mb,
                    const int *ma);

/* The turning points of one affine series of a description's run
 * (ss_lin_series), recorded as ssi_turns records the paper's series. */
typedef struct ssi_lin {
  const ss_lin_series *ls;
  const ss_integrator *it; /* the step being recorded */
  double *t, *v;
  size_t n, cap;
  double last_d; /* the rate at the last step's end */
  int have_last; /* last_d belongs to the current step's start */
  int nomem;
} ssi_lin;

/* The state's values of ls at y. */
double ssi_lin_value(const ss_lin_series *ls, const double *y);
/* From the step observer, on [t0, t1]; from the event observer. */
int ssi_lin_step(ssi_lin *lr, const ss_integrator *it, double t0, double t1);
int ssi_lin_event(ssi_lin *lr, double t, const double *yb, const double *ya);
/* Integrates the description's run again from its start, step for step
 * the same (checked), with lr recording; sim_integrator.c. */
int ssi_run_again_lin(const ss_run *run, ssi_lin *lr, ss_error *err);
/* Appends (tt, vv) to t, v keeping only reversals (as the records do); -1:
 * out of memory. */
int ssi_push_reversal(double **t, double **v, size_t *n, size_t *cap, double tt, double vv);

#endif
