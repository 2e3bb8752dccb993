/* The vector operations stickslip gives CVODE (src/sim/sim_nvfast.c) against the
 * serial vector's own, bit for bit: every case of the linear sum (the
 * coefficients 1, -1, equal, opposite, others; z apart from, or the same as,
 * x or y), scale (in place, 1, -1, other), constant and the weighted norm,
 * on values that round differently in each form; and a clone of a vector
 * carries the fast operations. */
#include <math.h>
#include <nvector/nvector_serial.h>
#include <string.h>

#include "check.h"
#include "sim_nvfast.h"
#include "sim_sundials_compat.h"

enum { N = 9 };

static void fill(N_Vector v, double seed) {
  double *d = NV_DATA_S(v);
  for (int i = 0; i < N; i++) d[i] = sin(seed + 1.37 * i) * pow(10.0, (i % 5) - 2) / 3;
}

static int same(N_Vector a, N_Vector b) {
  return memcmp(NV_DATA_S(a), NV_DATA_S(b), sizeof(double) * N) == 0;
}

int main(void) {
  SUNContext sun;
  if (ss_sun_context_create(&sun)) return 1;
  N_Vector x = N_VNew_Serial(N, sun), y = N_VNew_Serial(N, sun), z = N_VNew_Serial(N, sun);
  N_Vector fx = N_VNew_Serial(N, sun), fy = N_VNew_Serial(N, sun), fz = N_VNew_Serial(N, sun);
  ss_nv_fast(fx), ss_nv_fast(fy), ss_nv_fast(fz);
  const double c[] = {1, -1, 0.3, -0.7, 1.0 / 3, 0};
  const int nc = sizeof c / sizeof *c;
  int cases = 0;
  for (int i = 0; i < nc; i++)
    for (int j = 0; j < nc; j++)
      for (int alias = 0; alias < 3; alias++) { /* z apart, z = x, z = y */
        double a = c[i], b = c[j];
        fill(x, 1), fill(y, 2), fill(z, 3), fill(fx, 1), fill(fy, 2), fill(fz, 3);
        N_Vector zz = alias == 1 ? x : alias == 2 ? y : z;
        N_Vector fzz = alias == 1 ? fx : alias == 2 ? fy : fz;
        N_VLinearSum_Serial(a, x, b, y, zz);
        N_VLinearSum(a, fx, b, fy, fzz);
        CHECK(same(zz, fzz), "linear sum %g x + %g y, alias %d: differs", a, b, alias);
        cases++;
      }
  /* x and y the same vector (z apart, or the same as both) */
  for (int i = 0; i < nc; i++)
    for (int alias = 0; alias < 2; alias++) {
      fill(x, 1), fill(z, 3), fill(fx, 1), fill(fz, 3);
      N_VLinearSum_Serial(c[i], x, 0.25, x, alias ? x : z);
      N_VLinearSum(c[i], fx, 0.25, fx, alias ? fx : fz);
      CHECK(same(alias ? x : z, alias ? fx : fz), "linear sum %g x + 0.25 x, alias %d: differs",
            c[i], alias);
      fill(x, 1), fill(fx, 1);
      N_VLinearSum_Serial(1, x, -1, x, z); /* signed zeros */
      N_VLinearSum(1, fx, -1, fx, fz);
      CHECK(same(z, fz), "x - x differs");
    }
  /* a == b and a == -b with other coefficients */
  for (int k = 0; k < 2; k++) {
    double a = 0.45, b = k ? -0.45 : 0.45;
    fill(x, 4), fill(y, 5), fill(fx, 4), fill(fy, 5);
    N_VLinearSum_Serial(a, x, b, y, z);
    N_VLinearSum(a, fx, b, fy, fz);
    CHECK(same(z, fz), "linear sum %g x + %g y: differs", a, b);
  }
  for (int i = 0; i < nc; i++)
    for (int inplace = 0; inplace < 2; inplace++) {
      fill(x, 6), fill(z, 7), fill(fx, 6), fill(fz, 7);
      N_VScale_Serial(c[i], x, inplace ? x : z);
      N_VScale(c[i], fx, inplace ? fx : fz);
      CHECK(same(inplace ? x : z, inplace ? fx : fz), "scale %g, in place %d: differs", c[i],
            inplace);
    }
  N_VConst_Serial(0.1, z);
  N_VConst(0.1, fz);
  CHECK(same(z, fz), "constant differs");
  fill(x, 8), fill(y, 9), fill(fx, 8), fill(fy, 9);
  double w0 = N_VWrmsNorm_Serial(x, y), w1 = N_VWrmsNorm(fx, fy);
  CHECK(w0 == w1 && w0 > 0, "weighted RMS norm %.17g, %.17g", w0, w1);
  CHECK(N_VWSqrSumLocal_Serial(x, y) == N_VWSqrSumLocal(fx, fy), "weighted square sum differs");
  /* CVODE's vectors are clones of the one it is given */
  N_Vector cl = N_VClone(fx);
  CHECK(cl && cl->ops->nvlinearsum == fx->ops->nvlinearsum &&
            cl->ops->nvlinearsum != x->ops->nvlinearsum && cl->ops->nvscale != x->ops->nvscale &&
            cl->ops->nvconst != x->ops->nvconst && cl->ops->nvwrmsnorm != x->ops->nvwrmsnorm &&
            cl->ops->nvwsqrsumlocal != x->ops->nvwsqrsumlocal,
        "a clone does not carry the fast operations");
  CHECK(cases == nc * nc * 3, "cases %d", cases);
  N_VDestroy(cl);
  N_VDestroy(x), N_VDestroy(y), N_VDestroy(z), N_VDestroy(fx), N_VDestroy(fy), N_VDestroy(fz);
  SUNContext_Free(&sun);
  return check_result("nvfast");
}
