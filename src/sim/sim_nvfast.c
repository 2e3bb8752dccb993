/* Vector operations for CVODE's state vectors, compiled with this project's
 * optimisation.  Debian's SUNDIALS packages (6.4 in bookworm, 7.1 in trixie)
 * are built without it: N_VLinearSum_Serial moves every operand through the
 * stack, 218 instructions a call for the drive's 9 states, and the vector
 * operations took half of a transient's instructions (callgrind, doc/benchmarks.md section 6).
 * The arithmetic is the serial vector's, case for case (z = x + y, x - y,
 * c (x + y), y += a x, ...), so results are bit for bit those of the
 * library's own operations; ss_nv_fast installs them on a vector, and the
 * vectors CVODE clones from it inherit them. */
#include <math.h>
#include <nvector/nvector_serial.h>

#include "sim_nvfast.h"

/* GCC's -O2 does not vectorise loops whose operands may overlap; these
 * elementwise loops are correct either way (an operand is another vector or
 * the same one, never a shifted part of it). */
#if defined(__GNUC__) && !defined(__clang__)
#define VEC_OPT __attribute__((optimize("tree-vectorize", "vect-cost-model=dynamic")))
#else
#define VEC_OPT
#endif

VEC_OPT static void linear_sum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  long n = (long)NV_LENGTH_S(x);
  const double *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
  double *zd = NV_DATA_S(z);
  int into_y = b == 1 && z == y;
  if (into_y || (a == 1 && z == x)) { /* y += a x, or x += b y */
    double c = into_y ? a : b;
    const double *v = into_y ? xd : yd;
    if (c == 1)
      for (long i = 0; i < n; i++) zd[i] += v[i];
    else if (c == -1)
      for (long i = 0; i < n; i++) zd[i] -= v[i];
    else
      for (long i = 0; i < n; i++) zd[i] += c * v[i];
  } else if (a == 1 && b == 1) {
    for (long i = 0; i < n; i++) zd[i] = xd[i] + yd[i];
  } else if (a == 1 && b == -1) {
    for (long i = 0; i < n; i++) zd[i] = xd[i] - yd[i];
  } else if (a == -1 && b == 1) {
    for (long i = 0; i < n; i++) zd[i] = yd[i] - xd[i];
  } else if (a == 1 || b == 1) { /* c v + w, the other one unscaled */
    double c = a == 1 ? b : a;
    const double *v = a == 1 ? yd : xd, *w = a == 1 ? xd : yd;
    for (long i = 0; i < n; i++) zd[i] = c * v[i] + w[i];
  } else if (a == -1 || b == -1) { /* c v - w */
    double c = a == -1 ? b : a;
    const double *v = a == -1 ? yd : xd, *w = a == -1 ? xd : yd;
    for (long i = 0; i < n; i++) zd[i] = c * v[i] - w[i];
  } else if (a == b) {
    for (long i = 0; i < n; i++) zd[i] = a * (xd[i] + yd[i]);
  } else if (a == -b) {
    for (long i = 0; i < n; i++) zd[i] = a * (xd[i] - yd[i]);
  } else {
    for (long i = 0; i < n; i++) zd[i] = a * xd[i] + b * yd[i];
  }
}

static void vconst(double c, N_Vector z) {
  long n = (long)NV_LENGTH_S(z);
  double *zd = NV_DATA_S(z);
  for (long i = 0; i < n; i++) zd[i] = c;
}

VEC_OPT static void scale(double c, N_Vector x, N_Vector z) {
  long n = (long)NV_LENGTH_S(x);
  const double *xd = NV_DATA_S(x);
  double *zd = NV_DATA_S(z);
  if (z == x)
    for (long i = 0; i < n; i++) zd[i] *= c;
  else if (c == 1)
    for (long i = 0; i < n; i++) zd[i] = xd[i];
  else if (c == -1)
    for (long i = 0; i < n; i++) zd[i] = -xd[i];
  else
    for (long i = 0; i < n; i++) zd[i] = c * xd[i];
}

static double wsqrsum(N_Vector x, N_Vector w) {
  long n = (long)NV_LENGTH_S(x);
  const double *xd = NV_DATA_S(x), *wd = NV_DATA_S(w);
  double sum = 0;
  for (long i = 0; i < n; i++) {
    double p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

static double wrmsnorm(N_Vector x, N_Vector w) {
  return sqrt(wsqrsum(x, w) / (double)NV_LENGTH_S(x));
}

void ss_nv_fast(N_Vector v) {
  v->ops->nvlinearsum = linear_sum;
  v->ops->nvconst = vconst;
  v->ops->nvscale = scale;
  v->ops->nvwsqrsumlocal = wsqrsum;
  v->ops->nvwrmsnorm = wrmsnorm;
}
