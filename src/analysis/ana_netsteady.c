/* Steady states of a described drive at constant speed (stickslip/steady.h,
 * ss_system_steady): part by part of the network, since parts that share no
 * converter are independent at constant speed.
 *
 * In a steady state a part turns as in rolling, scaled: z = (sigma / v) rho,
 * so that every contact rolling with the part slips at sigma; the twists
 * take up the torques.  The rigid motion's balance, rho^T (forces) = 0 (the
 * springs and dampers do no work on it), is one equation in sigma,
 *   h(sigma) = sum_m g rho T_m(sigma) - sum_c g rho Mt_c(s_c(sigma)),
 * whose roots on either side of zero slip are found by sign changes on a
 * log grid refined by bisection (as ss_equilibria_find does for the paper's
 * drive); the twists then solve K th = forces with the first coordinate's
 * angle held.  The stability: the eigenvalues of the Jacobian of angles and
 * rates, less the zero of each part's rigid-body mode.  A part held by a
 * spring to the frame has one steady state, at rest (z = 0). */
#include <gsl/gsl_complex_math.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip/steady.h"

#define N SS_SYS_MAX
/* The slip grid: decades from NET_S_MIN to NET_S_MAX m/s each side of zero,
 * NET_PER_DECADE points a decade; 1e-9 is below any law's flat zone's end
 * (the paper's b = 1e-5), 50 m/s beyond any wheel's. */
#define NET_S_MIN 1e-9
#define NET_S_MAX 50.0
#define NET_PER_DECADE 60
/* Bisection to this relative width in the slip (the roots print to 9 digits). */
#define NET_ROOT_REL 1e-14
/* An eigenvalue this small relative to the largest is a part's rigid-body zero. */
#define NET_ZERO_EIG 1e-9

typedef struct part_ctx {
  const ss_system *s;
  int part;
  double v;
} part_ctx;

/* The state of part P at common slip sigma: rates scaled rolling; modes by
 * each contact's slip. */
static void part_rates(const part_ctx *c, double sigma, double *y, int *mode) {
  const ss_system *s = c->s;
  for (int j = 0; j < s->n; j++)
    if (s->part[j] == c->part) y[s->n + j] = sigma / c->v * s->rho[j];
  for (int k = 0; k < s->nc; k++) {
    if (s->part[s->contact[k].dof] != c->part) continue;
    double sl = ss_system_slip(s, k, y);
    mode[k] = sl > 0 ? SS_FORWARD : sl < 0 ? SS_BACKWARD : SS_STUCK;
  }
}

static double h_of(const part_ctx *c, double sigma, double *y, int *mode) {
  const ss_system *s = c->s;
  part_rates(c, sigma, y, mode);
  double h = 0;
  for (int m = 0; m < s->nm; m++) {
    const ss_sys_motor *mo = &s->motor[m];
    if (s->part[mo->dof] == c->part)
      h += mo->g * s->rho[mo->dof] * ss_system_motor_torque(s, m, y);
  }
  for (int k = 0; k < s->nc; k++) {
    const ss_sys_contact *ct = &s->contact[k];
    if (s->part[ct->dof] == c->part)
      h -= ct->g * s->rho[ct->dof] * ss_system_friction(s, k, mode[k], y, NULL);
  }
  return h;
}

/* The twists of part P (its first coordinate's angle held at 0): K th = f. */
static int part_twists(const ss_system *s, int part, const int *mode, double *y) {
  int idx[N], m = 0, held = -1;
  for (int j = 0; j < s->n; j++)
    if (s->part[j] == part) {
      if (held < 0 && !s->framed[part]) held = j, y[j] = 0;
      else idx[m++] = j;
    }
  if (m == 0) return 0;
  /* f_j: the forces without the springs, at the rates and modes of y */
  gsl_matrix *A = gsl_matrix_alloc((size_t)m, (size_t)m);
  gsl_vector *b = gsl_vector_alloc((size_t)m), *x = gsl_vector_alloc((size_t)m);
  gsl_permutation *pm = gsl_permutation_alloc((size_t)m);
  double ydot[SS_SYS_NY_MAX], save[N];
  for (int a = 0; a < m; a++) save[a] = y[idx[a]], y[idx[a]] = 0;
  if (held >= 0) y[held] = 0;
  ss_system_rhs(s, mode, y, ydot); /* with th = 0: M z' = f */
  for (int a = 0; a < m; a++) {
    gsl_vector_set(b, (size_t)a, ydot[s->n + idx[a]] * s->M[idx[a]]);
    for (int q = 0; q < m; q++) gsl_matrix_set(A, (size_t)a, (size_t)q, s->K[idx[a] * N + idx[q]]);
  }
  int sign, rc = gsl_linalg_LU_decomp(A, pm, &sign);
  if (rc == 0) rc = gsl_linalg_LU_solve(A, pm, b, x);
  for (int a = 0; a < m; a++) y[idx[a]] = rc == 0 ? gsl_vector_get(x, (size_t)a) : save[a];
  gsl_permutation_free(pm);
  gsl_vector_free(x);
  gsl_vector_free(b);
  gsl_matrix_free(A);
  return rc;
}

static int cmp_eig(const void *a, const void *b) {
  const double *x = a, *y = b;
  if (x[0] != y[0]) return x[0] < y[0] ? 1 : -1;
  return (x[1] < y[1]) - (x[1] > y[1]);
}

/* Eigenvalues of the angles-and-rates block at y, less one zero per rolling
 * part; sorted by real part descending, then imaginary part descending. */
static int stability(const ss_system *s, const int *mode, const double *y, ss_sys_steady *st) {
  int n2 = 2 * s->n, ny = s->ny;
  double *J = malloc(sizeof *J * (size_t)(ny * ny));
  gsl_matrix *A = gsl_matrix_alloc((size_t)n2, (size_t)n2);
  gsl_vector_complex *ev = gsl_vector_complex_alloc((size_t)n2);
  gsl_eigen_nonsymm_workspace *w = gsl_eigen_nonsymm_alloc((size_t)n2);
  int rc = -1;
  if (J && A && ev && w) {
    ss_system_jac(s, mode, y, J);
    for (int i = 0; i < n2; i++)
      for (int k = 0; k < n2; k++) gsl_matrix_set(A, (size_t)i, (size_t)k, J[i * ny + k]);
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    rc = gsl_eigen_nonsymm(A, ev, w);
    gsl_set_error_handler(old);
  }
  if (rc == 0) {
    double (*e)[2] = malloc(sizeof *e * (size_t)n2), big = 0;
    for (int i = 0; i < n2; i++) {
      gsl_complex z = gsl_vector_complex_get(ev, (size_t)i);
      e[i][0] = GSL_REAL(z), e[i][1] = GSL_IMAG(z);
      big = fmax(big, gsl_complex_abs(z));
    }
    int drop = 0;
    for (int p = 0; p < s->nparts; p++) drop += !s->framed[p];
    /* drop the `drop` smallest in size, when they are zeros */
    for (int d = 0; d < drop; d++) {
      int best = -1;
      double bm = INFINITY;
      for (int i = 0; i < n2; i++) {
        double mod = hypot(e[i][0], e[i][1]);
        if (!isnan(e[i][0]) && mod < bm) bm = mod, best = i;
      }
      if (best >= 0 && bm <= NET_ZERO_EIG * (big > 0 ? big : 1)) e[best][0] = NAN;
    }
    st->neig = 0;
    for (int i = 0; i < n2; i++)
      if (!isnan(e[i][0]) && st->neig < 2 * SS_SYS_MAX)
        st->eig[st->neig][0] = e[i][0], st->eig[st->neig][1] = e[i][1], st->neig++;
    qsort(st->eig, (size_t)st->neig, sizeof st->eig[0], cmp_eig);
    st->max_re = st->neig ? st->eig[0][0] : -INFINITY;
    st->stable = st->max_re < 0;
    free(e);
  }
  gsl_eigen_nonsymm_free(w);
  gsl_vector_complex_free(ev);
  gsl_matrix_free(A);
  free(J);
  return rc;
}

static int add_state(const ss_system *s, ss_sys_steadies *out, const double *y, const int *mode,
                     int part, double sigma) {
  if (out->n >= SS_SYS_STEADY_MAX) return SS_ELIMIT;
  ss_sys_steady *st = &out->st[out->n];
  memset(st, 0, sizeof *st);
  st->part = part;
  st->sigma = sigma;
  memcpy(st->y, y, sizeof(double) * (size_t)s->ny);
  memcpy(st->mode, mode, sizeof(int) * (size_t)s->nc);
  if (part_twists(s, part, mode, st->y) != 0) return SS_ESOLVER;
  for (int k = 0; k < s->nc; k++) {
    st->slip[k] = ss_system_slip(s, k, st->y);
    st->torque[k] = ss_system_friction(s, k, mode[k], st->y, NULL);
  }
  if (stability(s, mode, st->y, st) != 0) return SS_ESOLVER;
  out->n++;
  return SS_OK;
}

/* A root of h between lo and hi (h(lo) = hlo, a sign change). */
static double bisect(const part_ctx *c, double lo, double hi, double hlo) {
  double y[SS_SYS_NY_MAX] = {0};
  int mode[SS_DRIVE_CONTACTS_MAX];
  while (fabs(hi - lo) > NET_ROOT_REL * fmax(fabs(hi), fabs(lo))) {
    double mid = 0.5 * (lo + hi), hm = h_of(c, mid, y, mode);
    if (hm == 0) return mid;
    if ((hm > 0) == (hlo > 0)) lo = mid, hlo = hm;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

/* The slip in [a, b] where sign * h is least (golden section). */
static double golden(const part_ctx *c, double a, double b, double sign) {
  double y[SS_SYS_NY_MAX] = {0};
  int mode[SS_DRIVE_CONTACTS_MAX];
  const double g = 0.5 * (sqrt(5.0) - 1);
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = sign * h_of(c, x1, y, mode), f2 = sign * h_of(c, x2, y, mode);
  while (fabs(b - a) > NET_ROOT_REL * fmax(fabs(a), fabs(b))) {
    if (f1 < f2) b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = sign * h_of(c, x1, y, mode);
    else a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = sign * h_of(c, x2, y, mode);
  }
  return 0.5 * (a + b);
}

static int add_root(const part_ctx *c, ss_sys_steadies *out, double root, double *y, int *mode) {
  h_of(c, root, y, mode);
  return add_state(c->s, out, y, mode, c->part, root);
}

int ss_system_steady(const ss_system *s, ss_sys_steadies *out, ss_error *err) {
  memset(out, 0, sizeof *out);
  for (int m = 0; m < s->nm; m++)
    for (int k = 0; k < s->nm; k++)
      if (s->motor[m].converter >= 0 && s->motor[m].converter == s->motor[k].converter &&
          s->part[s->motor[m].dof] != s->part[s->motor[k].dof])
        return ss_error_set(err, SS_EINVAL, "the steady states of parts coupled by a shared "
                            "converter are not found yet (a system of one equation a part)");
  if (s->nparts != 1)
    return ss_error_set(err, SS_EINVAL, "the steady states of a drive in %d parts are not "
                        "listed yet (they combine part by part)", s->nparts);
  double y[SS_SYS_NY_MAX] = {0};
  int mode[SS_DRIVE_CONTACTS_MAX] = {0};
  part_ctx c = {s, 0, s->contact[0].p.v};
  if (s->framed[0]) {
    part_rates(&c, 0, y, mode);
    int rc = add_state(s, out, y, mode, 0, 0);
    return rc ? ss_error_set(err, rc, "the steady state at rest could not be solved") : SS_OK;
  }
  /* the grid, backward then forward: every sign change refined, and every
   * local minimum of |h| between two points of one sign searched for the
   * pair of roots a narrow dip below zero hides (near a fold) */
  int per = NET_PER_DECADE, dec = (int)ceil(log10(NET_S_MAX / NET_S_MIN));
  int ng = per * dec + 1;
  double *gs = malloc(sizeof *gs * (size_t)ng), *gh = malloc(sizeof *gh * (size_t)ng);
  if (!gs || !gh) {
    free(gs), free(gh);
    return ss_error_set(err, SS_ENOMEM, "out of memory");
  }
  int rc = SS_OK;
  for (int side = -1; side <= 1 && rc == SS_OK; side += 2) {
    for (int i = 0; i < ng; i++) {
      int ii = side < 0 ? ng - 1 - i : i;
      gs[i] = side * NET_S_MIN * pow(10, (double)ii / per);
      gh[i] = h_of(&c, gs[i], y, mode);
    }
    for (int i = 1; i < ng && rc == SS_OK; i++) {
      if (!isfinite(gh[i - 1]) || !isfinite(gh[i])) continue;
      if (gh[i] == 0 || (gh[i] > 0) != (gh[i - 1] > 0)) {
        rc = add_root(&c, out, bisect(&c, gs[i - 1], gs[i], gh[i - 1]), y, mode);
      } else if (i + 1 < ng && fabs(gh[i]) < fabs(gh[i - 1]) && fabs(gh[i]) < fabs(gh[i + 1]) &&
                 (gh[i + 1] > 0) == (gh[i] > 0)) {
        double sm = golden(&c, gs[i - 1], gs[i + 1], gh[i] > 0 ? 1 : -1);
        double hm = h_of(&c, sm, y, mode);
        if ((hm > 0) != (gh[i] > 0) && hm != 0) { /* the dip crosses zero: two roots */
          rc = add_root(&c, out, bisect(&c, gs[i - 1], sm, gh[i - 1]), y, mode);
          if (rc == SS_OK) rc = add_root(&c, out, bisect(&c, sm, gs[i + 1], hm), y, mode);
        }
      }
    }
  }
  free(gs);
  free(gh);
  if (rc) return ss_error_set(err, rc, "a steady state could not be solved (or more than %d)",
                              SS_SYS_STEADY_MAX);
  return SS_OK;
}
