/* Small dense LU (the integrators' Newton systems, at most 3 x SS_NY). */
#include <math.h>

#include "sim_lu.h"

/* LU with partial pivoting of the n x n row-major a in place (LINPACK's
 * order: a row swap at step k moves columns k.. only, and ss_lu_solve applies
 * the swaps as it eliminates); 1 if singular. */
int ss_lu_factor(double *a, int n, int *piv) {
  for (int k = 0; k < n; k++) {
    int m = k;
    for (int i = k + 1; i < n; i++)
      if (fabs(a[i * n + k]) > fabs(a[m * n + k])) m = i;
    piv[k] = m;
    if (!(fabs(a[m * n + k]) > 0)) return 1;
    if (m != k)
      for (int j = k; j < n; j++) {
        double t = a[k * n + j];
        a[k * n + j] = a[m * n + j];
        a[m * n + j] = t;
      }
    for (int i = k + 1; i < n; i++) {
      double f = a[i * n + k] /= a[k * n + k];
      for (int j = k + 1; j < n; j++) a[i * n + j] -= f * a[k * n + j];
    }
  }
  return 0;
}

void ss_lu_solve(const double *a, int n, const int *piv, double *x) {
  for (int k = 0; k < n; k++) {
    double t = x[piv[k]];
    x[piv[k]] = x[k];
    x[k] = t;
    for (int i = k + 1; i < n; i++) x[i] -= a[i * n + k] * x[k];
  }
  for (int k = n - 1; k >= 0; k--) {
    for (int j = k + 1; j < n; j++) x[k] -= a[k * n + j] * x[j];
    x[k] /= a[k * n + k];
  }
}

