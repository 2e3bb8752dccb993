/* stickslip analysis layer: the tangent construction on the friction
 * characteristic (paper eqs 1-9), the steady rolling states of the drive and
 * their linear stability, limit cycles of transients, parameter sweeps and
 * stability maps (threaded), and a rainflow / Miner fatigue estimate of the
 * axle torque.  This umbrella includes the layer's headers by topic:
 * steady.h, orbit.h, branch.h, sweep.h, fatigue.h, claims.h, fit.h, bif2.h (and
 * attractor.h, basins and attractors, is included on its own).
 *
 * Units are SI throughout (N, m, s, rad, Nm, Hz).  Nothing here prints: every
 * function returns an SS_* status and fills an ss_error; result structs are
 * plain data, complete enough for a command layer to print tables, CSV or
 * JSON without recomputing anything.  No global mutable state: every function
 * is safe to call from several threads at once on different outputs. */
#ifndef STICKSLIP_ANALYSIS_H
#define STICKSLIP_ANALYSIS_H

#include "stickslip/steady.h"
#include "stickslip/orbit.h"
#include "stickslip/branch.h"
#include "stickslip/sweep.h"
#include "stickslip/fatigue.h"
#include "stickslip/claims.h"
#include "stickslip/fit.h"
#include "stickslip/bif2.h"

#endif
