/* Helpers of the plotting layer that are not its API: used by its files
 * (plot_render.c) and tested by tests/plot, which includes this header. */
#ifndef STICKSLIP_PLOT_INTERNAL_H
#define STICKSLIP_PLOT_INTERNAL_H

#include <stddef.h>

#include "stickslip/plot.h"

/* Min/max decimation of a polyline for drawing.  The x range [x0, x1) is cut
 * into ncols equal columns (points outside fall in columns beyond the ends).
 * Each run of consecutive finite points in one column is reduced to its
 * first, minimum-y, maximum-y and last point, in their original order, with
 * duplicates removed.  A non-finite point ends the run and is kept once (a
 * line break).  Writes the kept indices, ascending, to idx (room for n) and
 * returns their count.  So the first and last points and every run's
 * extremes, hence the global min and max, are kept exactly. */
size_t ss_decimate(const double *x, const double *y, size_t n, double x0, double x1,
                   size_t ncols, size_t *idx);

/* Whether pango parses markup (the check every label of a figure gets). */
int ssi_markup_ok(const char *markup);

/* Widens [*lo, *hi] outward to the nearest multiples of step (for autoscale). */
void ss_ticks_widen(double *lo, double *hi, int max_ticks);

#endif
