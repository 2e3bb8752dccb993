/* The paper's drive with the dampers c1 (parallel to the axle) and cr
 * (parallel to the motor shaft), share/drives/paper-damped.drive: its modal
 * damping and the shift of its Hopf point, against a linear eigen-analysis
 * written out here (the 3 x 3 second-order system M q'' + C q' + K q = 0 as
 * a state matrix, the eigenvalues by GSL's Francis QR, not the program's
 * solver; the friction slope and the motor line as dampers on their bodies;
 * eq 10 and its derivative written out).
 *
 * 1. c1 = 325, cr = 63 Nms/rad give 0.99 % and 1.00 % of critical damping in
 *    the two elastic modes of the free drive (19.6 and 47.8 Hz): the "about
 *    1 %" of the issue, and drive show's numbers.
 * 2. The Hopf point in M0 of ss_branch_steady (its lowest: where the steady
 *    state loses stability), with and without the dampers, each alone and
 *    ten times them, against the written-out one: the M0 whose steady slip s
 *    makes the largest real part of the 5 x 5 linearisation (twists and
 *    rates) zero, M0 = 2 r Q tau(s) / u - Km u s / r.  With the paper's
 *    dampers the 47.7 Hz axle mode goes first, 16.2 Nm later than without;
 *    with ten times them the 15.8 Hz rotor mode does. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_eigen.h>

#include "check.h"
#include "stickslip/analysis.h"
#include "stickslip/drive.h"

/* eq 10's derivative (the C1 blend is 1e-7 m/s wide at b: far away). */
static double tau(const ss_params *p, double s, double *d1) {
  double x = s - p->b, e = exp(-p->c * pow(s, p->beta));
  double t = p->a * pow(x, p->alpha) * e;
  *d1 = t * (p->alpha / x - p->c * p->beta * pow(s, p->beta - 1));
  return p->tau0 + t;
}

/* Eigenvalues of the n x n row-major matrix A (n <= 6), by GSL. */
static void eig(int n, const double *A, double *re, double *im) {
  double a[36];
  memcpy(a, A, sizeof(double) * (size_t)(n * n));
  gsl_matrix_view m = gsl_matrix_view_array(a, (size_t)n, (size_t)n);
  gsl_vector_complex *ev = gsl_vector_complex_alloc((size_t)n);
  gsl_eigen_nonsymm_workspace *w = gsl_eigen_nonsymm_alloc((size_t)n);
  gsl_eigen_nonsymm(&m.matrix, ev, w);
  for (int i = 0; i < n; i++) {
    re[i] = GSL_REAL(gsl_vector_complex_get(ev, (size_t)i));
    im[i] = GSL_IMAG(gsl_vector_complex_get(ev, (size_t)i));
  }
  gsl_eigen_nonsymm_free(w);
  gsl_vector_complex_free(ev);
}

/* The damping ratios of the two elastic modes of the free drive (no friction
 * slope, no motor line): the 6 x 6 state matrix of M q'' + C q' + K q = 0,
 * q = (phi1, phi2, phir).  zeta[0] the lower mode. */
static void free_modes(const ss_params *p, double fn[2], double zeta[2]) {
  double M[3] = {p->I, p->Ip, p->Ir}, K[9] = {0}, C[9] = {0}, u = p->u;
  /* axle between 1 and 2, gear: torque kr (phir - u phi2) */
  K[0] += p->k1, K[1] -= p->k1, K[3] -= p->k1, K[4] += p->k1;
  K[8] += p->kr, K[7] -= u * p->kr, K[5] -= u * p->kr, K[4] += u * u * p->kr;
  C[0] += p->c1, C[1] -= p->c1, C[3] -= p->c1, C[4] += p->c1;
  C[8] += p->cr, C[7] -= u * p->cr, C[5] -= u * p->cr, C[4] += u * u * p->cr;
  double A[36] = {0}, re[6], im[6];
  for (int i = 0; i < 3; i++) {
    A[i * 6 + 3 + i] = 1;
    for (int j = 0; j < 3; j++) {
      A[(3 + i) * 6 + j] = -K[i * 3 + j] / M[i];
      A[(3 + i) * 6 + 3 + j] = -C[i * 3 + j] / M[i];
    }
  }
  eig(6, A, re, im);
  int k = 0;
  double f[2] = {INFINITY, INFINITY}, z[2] = {0, 0};
  for (int i = 0; i < 6; i++) {
    if (!(im[i] > 1)) continue; /* one of each pair; the rigid body's two zeros */
    double w = hypot(re[i], im[i]);
    f[k] = w / (2 * M_PI), z[k] = -re[i] / w;
    k++;
  }
  CHECK(k == 2, "%d elastic modes", k);
  int lo = f[0] < f[1] ? 0 : 1;
  fn[0] = f[lo], fn[1] = f[1 - lo], zeta[0] = z[lo], zeta[1] = z[1 - lo];
}

/* The largest real part of the linearisation at the steady slip s: x = (e1 =
 * phi2 - phi1, e2 = phir - u phi2, w1, w2, wr) as deviations; the friction
 * torque r Q tau(r w - v) has the slope d = r^2 Q tau'(s) on each wheel, the
 * motor Km on the rotor. */
static double max_re(const ss_params *p, double s, double *freq) {
  double d1, u = p->u;
  tau(p, s, &d1);
  double d = p->r * p->r * p->Q * d1, c1 = p->c1, cr = p->cr;
  double A[25] = {
      0, 0, -1, 1, 0,
      0, 0, 0, -u, 1,
      p->k1 / p->I, 0, (-c1 - d) / p->I, c1 / p->I, 0,
      -p->k1 / p->Ip, u * p->kr / p->Ip, c1 / p->Ip, (-c1 - u * u * cr - d) / p->Ip,
      u * cr / p->Ip,
      0, -p->kr / p->Ir, 0, u * cr / p->Ir, (-cr + p->Km) / p->Ir};
  double re[5], im[5], best = -INFINITY;
  eig(5, A, re, im);
  for (int i = 0; i < 5; i++)
    if (re[i] > best) best = re[i], *freq = fabs(im[i]) / (2 * M_PI);
  return best;
}

/* The Hopf point of the axle mode by bisection on the steady slip, from the
 * characteristic's maximum (tau' = 0: stable) up to where it is unstable. */
static double hopf_M0(const ss_params *p, double *freq) {
  double lo = 0.02, hi = 0.03, f;
  /* the maximum of eq 10: tau' = 0 */
  for (int k = 0; k < 200; k++) {
    double m = 0.5 * (lo + hi), d1;
    tau(p, m, &d1);
    if (d1 > 0) lo = m;
    else hi = m;
  }
  double sM = lo;
  CHECK(max_re(p, sM, &f) < 0, "stable at the maximum");
  lo = sM, hi = sM + 0.005;
  CHECK(max_re(p, hi, &f) > 0, "unstable at s = %g", hi);
  for (int k = 0; k < 200 && hi - lo > 1e-15; k++) {
    double m = 0.5 * (lo + hi);
    if (max_re(p, m, &f) < 0) lo = m;
    else hi = m;
  }
  double s = 0.5 * (lo + hi), d1;
  max_re(p, s, freq);
  return 2 * p->r * p->Q * tau(p, s, &d1) / p->u - p->Km * p->u * s / p->r;
}

/* The program's first Hopf point in M0 (the lowest: where the steady state
 * loses stability), with its frequency. */
static double program_hopf(const ss_params *p, double *freq) {
  ss_branches B;
  ss_error e = {0, ""};
  int rc = ss_branch_steady(p, ss_param_find("M0"), 13000, 18000, NULL, &B, &e);
  CHECK(rc == SS_OK, "branch steady: %s", e.msg);
  if (rc) return NAN;
  double x = INFINITY;
  for (int i = 0; i < B.nsp; i++)
    if (B.sp[i].kind == SS_SP_HOPF && B.sp[i].x < x) x = B.sp[i].x, *freq = B.sp[i].freq;
  ss_branches_free(&B);
  CHECK(isfinite(x), "no Hopf point in 13000 .. 18000 Nm");
  return x;
}

int main(void) {
  ss_params p;
  ss_params_default(&p);
  /* 1. the modal damping of paper-damped.drive */
  p.c1 = 325, p.cr = 63;
  double fn[2], zeta[2];
  free_modes(&p, fn, zeta);
  printf("c1 325, cr 63: free modes %.4f Hz zeta %.5f, %.4f Hz zeta %.5f\n", fn[0], zeta[0], fn[1],
         zeta[1]);
  CHECK(fabs(zeta[0] - 0.01) < 2e-4 && fabs(zeta[1] - 0.01) < 2e-4, "zeta %.5f %.5f, want 1 %%",
        zeta[0], zeta[1]);
  CHECK_NEAR(fn[0], 19.6158, 1e-3);
  CHECK_NEAR(fn[1], 47.7820, 1e-3);
  /* the program's modes of the same drive (drive show) */
  ss_drive d;
  ss_drive_from_params(&p, &d);
  ss_drive_modes m;
  ss_error e = {0, ""};
  CHECK(ss_drive_modes_compute(&d, 0, &m, &e) == SS_OK, "%s", e.msg);
  CHECK(m.n == 3 && m.rigid == 1, "%d modes, %d rigid", m.n, m.rigid);
  for (int i = 0; i < 2 && m.n == 3; i++) {
    CHECK_REL(m.m[1 + i].fn, fn[i], 1e-9);
    CHECK_REL(m.m[1 + i].zeta, zeta[i], 1e-7);
  }
  /* 2. the Hopf point: undamped, paper-damped, ten times paper-damped */
  const double cs[][2] = {{0, 0}, {325, 63}, {3250, 630}, {325, 0}, {0, 63}};
  double h0 = NAN, r0 = NAN;
  for (int k = 0; k < 5; k++) {
    p.c1 = cs[k][0], p.cr = cs[k][1];
    double f_ref = NAN, f_prog = NAN;
    double ref = hopf_M0(&p, &f_ref), prog = program_hopf(&p, &f_prog);
    if (k == 0) h0 = ref, r0 = prog;
    printf("c1 %5g cr %4g: Hopf M0 %.6f Nm (%.4f Hz), written out %.6f Nm (%.4f Hz); shift "
           "%+.4f Nm, written out %+.4f Nm\n", p.c1, p.cr, prog, f_prog, ref, f_ref, prog - r0,
           ref - h0);
    CHECK(fabs(prog - ref) < 1e-3, "c1 %g cr %g: Hopf %.9g against %.9g", p.c1, p.cr, prog, ref);
    CHECK(fabs(f_prog - f_ref) < 1e-4, "frequency %.6f against %.6f", f_prog, f_ref);
    if (k) /* the shift itself, to 1e-4 of it (the axle damper moves it most) */
      CHECK(fabs((prog - r0) - (ref - h0)) <= 1e-4 * fabs(ref - h0) + 2e-4,
            "shift %.6f against %.6f", prog - r0, ref - h0);
  }
  return check_result("damped");
}
