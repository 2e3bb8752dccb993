/* Min/max decimation of polylines per pixel column. */
#include <math.h>

#include "plot_internal.h"

/* Column of x: floor((x - x0) / w), saturated so that far-away points do not
 * overflow; columns beyond the ends still separate runs. */
static long column(double x, double x0, double inv_w) {
  double c = floor((x - x0) * inv_w);
  if (c < -1e15) c = -1e15;
  if (c > 1e15) c = 1e15;
  return (long)c;
}

/* Emits the first, min, max and last of a run [a, b] in index order. */
static size_t flush(const double *y, size_t a, size_t b, size_t imin, size_t imax, size_t *idx,
                    size_t m) {
  size_t cand[4] = {a, imin < imax ? imin : imax, imin < imax ? imax : imin, b};
  for (int k = 0; k < 4; k++) {
    if (m > 0 && idx[m - 1] >= cand[k]) continue;
    idx[m++] = cand[k];
  }
  (void)y;
  return m;
}

size_t ss_decimate(const double *x, const double *y, size_t n, double x0, double x1,
                   size_t ncols, size_t *idx) {
  if (n == 0) return 0;
  if (ncols < 1) ncols = 1;
  double span = x1 - x0;
  double inv_w = (isfinite(span) && span != 0) ? (double)ncols / span : 0.0;
  size_t m = 0;
  int inrun = 0;
  size_t a = 0, imin = 0, imax = 0;
  long col = 0;
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(x[i]) || !isfinite(y[i])) {
      if (inrun) m = flush(y, a, i - 1, imin, imax, idx, m), inrun = 0;
      /* One break per gap: skip a break right after a break (or at the start). */
      if (m > 0 && (isfinite(x[idx[m - 1]]) && isfinite(y[idx[m - 1]]))) idx[m++] = i;
      else if (m == 0 && i == 0) idx[m++] = i;
      continue;
    }
    long c = column(x[i], x0, inv_w);
    if (inrun && c == col) {
      if (y[i] < y[imin]) imin = i;
      if (y[i] > y[imax]) imax = i;
      continue;
    }
    if (inrun) m = flush(y, a, i - 1, imin, imax, idx, m);
    inrun = 1;
    a = imin = imax = i;
    col = c;
  }
  if (inrun) m = flush(y, a, n - 1, imin, imax, idx, m);
  /* Keep the last point even if it is a gap. */
  if (idx[m - 1] != n - 1) idx[m++] = n - 1;
  return m;
}
