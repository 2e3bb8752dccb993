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

#endif
