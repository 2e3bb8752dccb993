/* Optimised serial vector operations for CVODE (sim_nvfast.c). */
#ifndef SS_NVFAST_H
#define SS_NVFAST_H

#include <sundials/sundials_nvector.h>

/* Replaces v's linear sum, constant, scale and weighted RMS norm by this
 * project's (same arithmetic); clones of v share them. */
void ss_nv_fast(N_Vector v);

#endif
