/* A drive description as a network (stickslip/drive.h, doc/model.md section
 * 7): its structural checks, the elimination of the rigid gear stages, the
 * matrices M, C, K of the coordinates left, and the linear modes.
 *
 * A rigid gear stage a -- b of ratio n ties th_a = n th_b: the two inertias
 * become one coordinate q, each turning as th_i = g_i q, so that an inertia J
 * reflected onto it counts J g^2 and an elastic link's twist
 * th_a - n th_b = (g_a e_A - n g_b e_B) . q. */
#include "stickslip/drive.h"

#include <gsl/gsl_complex_math.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NI SS_DRIVE_INERTIAS_MAX
/* Roots of the state matrix below this fraction of the largest are the
 * rigid-body modes' zeros (see ss_drive_modes_compute). */
#define RIGID_ROOT 1e-6

/* Coordinates of the inertias through the rigid gears: dof[i], g[i]. */
static int rigid_groups(const ss_drive *d, int *dof, double *g, int *ndof, ss_error *err) {
  for (int i = 0; i < d->n_inertias; i++) dof[i] = -1;
  int n = 0;
  for (int root = 0; root < d->n_inertias; root++) {
    if (dof[root] >= 0) continue;
    dof[root] = n;
    g[root] = 1;
    /* spread through rigid gears until nothing changes (32 inertias: cheap) */
    for (int changed = 1; changed;) {
      changed = 0;
      for (int k = 0; k < d->n_links; k++) {
        const ss_drive_link *l = &d->link[k];
        if (!l->rigid) continue;
        int ina = dof[l->a] == n, inb = dof[l->b] == n;
        if (ina && !inb && dof[l->b] < 0) {
          dof[l->b] = n, g[l->b] = g[l->a] / l->ratio, changed = 1;
        } else if (inb && !ina && dof[l->a] < 0) {
          dof[l->a] = n, g[l->a] = l->ratio * g[l->b], changed = 1;
        }
      }
    }
    n++;
  }
  /* a rigid gear whose ends were reached by another path closes a loop */
  for (int i = 0; i < n; i++) {
    int nodes = 0, gears = 0;
    for (int j = 0; j < d->n_inertias; j++) nodes += dof[j] == i;
    for (int k = 0; k < d->n_links; k++)
      gears += d->link[k].rigid && dof[d->link[k].a] == i;
    if (gears >= nodes) {
      char names[400] = "";
      for (int k = 0; k < d->n_links; k++)
        if (d->link[k].rigid && dof[d->link[k].a] == i) {
          size_t len = strlen(names);
          snprintf(names + len, sizeof names - len, "%s%s", len ? ", " : "", d->link[k].name);
        }
      return ss_error_set(err, SS_EINVAL, "the rigid gears %s close a loop: a loop of gear "
                          "stages must have one elastic stage (give it k = .. Nm/rad)", names);
    }
  }
  *ndof = n;
  return SS_OK;
}

/* The twist of an elastic link as a row w over the coordinates. */
static int link_row(const ss_drive_link *l, const int *dof, const double *g, double *w, int n) {
  for (int j = 0; j < n; j++) w[j] = 0;
  w[dof[l->a]] += g[l->a];
  if (l->b != SS_DRIVE_FRAME) w[dof[l->b]] -= l->ratio * g[l->b];
  for (int j = 0; j < n; j++)
    if (fabs(w[j]) > 1e-12 * (fabs(g[l->a]) + 1)) return 1;
  return 0; /* ties two inertias the rigid gears already tie the same way */
}

static void names_of(const ss_drive *d, const int *dof, const int *comp, int c, char *buf,
                     size_t size) {
  buf[0] = 0;
  for (int i = 0; i < d->n_inertias; i++)
    if (comp[dof[i]] == c) {
      size_t len = strlen(buf);
      snprintf(buf + len, size - len, "%s%s", len ? ", " : "", d->inertia[i].name);
    }
}

int ss_drive_network(const ss_drive *d, ss_drive_net *net, ss_error *err) {
  memset(net, 0, sizeof *net);
  if (d->n_inertias == 0) return ss_error_set(err, SS_EINVAL, "no inertia in drive %s", d->name);
  for (int i = 0; i < d->n_inertias; i++)
    if (!(d->inertia[i].J > 0))
      return ss_error_set(err, SS_EINVAL, "inertia %s: J = %g kg m^2: accepted above 0",
                          d->inertia[i].name, d->inertia[i].J);
  int n = 0;
  int rc = rigid_groups(d, net->dof, net->g, &n, err);
  if (rc) return rc;
  net->n = n;
  for (int i = 0; i < d->n_inertias; i++)
    net->M[net->dof[i]] += d->inertia[i].J * net->g[i] * net->g[i];
  double w[NI];
  for (int k = 0; k < d->n_links; k++) {
    const ss_drive_link *l = &d->link[k];
    if (l->rigid) continue;
    if (!link_row(l, net->dof, net->g, w, n))
      return ss_error_set(err, SS_EINVAL, "%s %s joins %s and %s, which rigid gears already "
                          "tie together at its ratio: it never twists",
                          l->kind == SS_DE_GEAR ? "gear" : "shaft", l->name,
                          d->inertia[l->a].name,
                          l->b == SS_DRIVE_FRAME ? "frame" : d->inertia[l->b].name);
    for (int i = 0; i < n; i++)
      for (int j = 0; j < n; j++) {
        net->K[i * NI + j] += l->k * w[i] * w[j];
        net->C[i * NI + j] += l->c * w[i] * w[j];
      }
  }
  /* parts joined by elastic links between inertias */
  for (int i = 0; i < n; i++) net->comp[i] = i;
  for (int changed = 1; changed;) {
    changed = 0;
    for (int k = 0; k < d->n_links; k++) {
      const ss_drive_link *l = &d->link[k];
      if (l->b == SS_DRIVE_FRAME) continue;
      int *ca = &net->comp[net->dof[l->a]], *cb = &net->comp[net->dof[l->b]];
      if (*ca != *cb) {
        int m = *ca < *cb ? *ca : *cb;
        *ca = *cb = m;
        changed = 1;
      }
    }
  }
  /* renumber the parts 0..ncomp-1 */
  int map[NI];
  for (int i = 0; i < n; i++) map[i] = -1;
  for (int i = 0; i < n; i++) {
    if (map[net->comp[i]] < 0) map[net->comp[i]] = net->ncomp++;
    net->comp[i] = map[net->comp[i]];
  }
  return SS_OK;
}

int ss_drive_check(const ss_drive *d, ss_error *err) {
  ss_drive_net *net = malloc(sizeof *net);
  if (!net) return ss_error_set(err, SS_ENOMEM, "out of memory");
  int rc = ss_drive_network(d, net, err);
  if (rc) goto done;
  if (d->n_contacts == 0) {
    rc = ss_error_set(err, SS_EINVAL, "drive %s has no contact: at least one wheel must "
                      "stand on the rail (contact NAME on WHEEL ...)", d->name);
    goto done;
  }
  if (d->vehicle.moving && !(d->vehicle.mass > 0)) {
    rc = ss_error_set(err, SS_EINVAL, "drive %s: a moving vehicle needs its mass (set "
                      "vehicle.mass, in kg)", d->name);
    goto done;
  }
  for (int i = 0; i < d->n_contacts; i++) {
    const ss_drive_contact *ct = &d->contact[i];
    if (ct->law == SS_DLAW_COULOMB && !(ct->par[1] <= ct->par[0])) {
      rc = ss_error_set(err, SS_EINVAL, "contact %s: mu_k = %g is above mu_s = %g: Coulomb's "
                        "kinetic coefficient is at most the static one", ct->name, ct->par[1],
                        ct->par[0]);
      goto done;
    }
  }
  int has_contact[NI] = {0}, has_motor[NI] = {0}, has_frame[NI] = {0};
  for (int i = 0; i < d->n_contacts; i++) has_contact[net->comp[net->dof[d->contact[i].node]]] = 1;
  for (int i = 0; i < d->n_motors; i++) has_motor[net->comp[net->dof[d->motor[i].node]]] = 1;
  for (int k = 0; k < d->n_links; k++)
    if (d->link[k].b == SS_DRIVE_FRAME) has_frame[net->comp[net->dof[d->link[k].a]]] = 1;
  char names[600];
  for (int c = 0; c < net->ncomp; c++) {
    names_of(d, net->dof, net->comp, c, names, sizeof names);
    if (!has_contact[c] && !has_motor[c]) {
      rc = ss_error_set(err, SS_EINVAL, "%s: no path to a contact or motor (join %s to the "
                        "drive with a shaft or gear, or remove %s)", names,
                        strchr(names, ',') ? "them" : "it", strchr(names, ',') ? "them" : "it");
      goto done;
    }
    if (!has_contact[c] && !has_frame[c]) {
      rc = ss_error_set(err, SS_EINVAL, "%s: a motor drives %s, but no wheel on the rail and "
                        "no spring to the frame holds %s: it would run away", names,
                        strchr(names, ',') ? "them" : "it", strchr(names, ',') ? "them" : "it");
      goto done;
    }
  }
  /* parts coupled by a shared converter or by the vehicle's motion */
  int grp[NI];
  for (int c = 0; c < net->ncomp; c++) grp[c] = c;
  for (int changed = 1; changed;) {
    changed = 0;
    for (int a = 0; a < d->n_motors; a++)
      for (int b = 0; b < d->n_motors; b++) {
        if (d->motor[a].converter < 0 || d->motor[a].converter != d->motor[b].converter)
          continue;
        int *ga = &grp[net->comp[net->dof[d->motor[a].node]]];
        int *gb = &grp[net->comp[net->dof[d->motor[b].node]]];
        if (*ga != *gb) {
          int m = *ga < *gb ? *ga : *gb;
          *ga = *gb = m;
          changed = 1;
        }
      }
  }
  if (!d->vehicle.moving) {
    for (int c = 1; c < net->ncomp; c++) {
      if (grp[c] != grp[0]) {
        char other[600];
        names_of(d, net->dof, net->comp, 0, other, sizeof other);
        names_of(d, net->dof, net->comp, c, names, sizeof names);
        rc = ss_error_set(err, SS_EINVAL, "the network is in pieces: {%s} and {%s} are joined "
                          "by no shaft, gear or shared converter, and the vehicle's speed is "
                          "constant (describe them as two drives, share a converter, or set "
                          "vehicle motion = moving)", other, names);
        goto done;
      }
    }
  }
done:
  free(net);
  return rc;
}

/* ---- Modes --------------------------------------------------------------------- */

static int cmp_mode(const void *a, const void *b) {
  const ss_drive_mode *x = a, *y = b;
  return (x->fn > y->fn) - (x->fn < y->fn);
}

int ss_drive_modes_compute(const ss_drive *d, int stuck, ss_drive_modes *out, ss_error *err) {
  memset(out, 0, sizeof *out);
  ss_drive_net *net = malloc(sizeof *net);
  if (!net) return ss_error_set(err, SS_ENOMEM, "out of memory");
  int rc = ss_drive_network(d, net, err);
  if (rc) {
    free(net);
    return rc;
  }
  /* the coordinates left: all, or those without a stuck contact */
  int keep[NI], m = 0;
  for (int j = 0; j < net->n; j++) {
    int held = 0;
    for (int i = 0; stuck && i < d->n_contacts; i++) held |= net->dof[d->contact[i].node] == j;
    if (!held) keep[m++] = j;
  }
  if (m == 0) {
    free(net);
    return SS_OK;
  }
  /* undamped: the symmetric M^-1/2 K M^-1/2, for the rigid-body modes */
  gsl_matrix *S = gsl_matrix_alloc((size_t)m, (size_t)m);
  gsl_matrix *A = gsl_matrix_calloc((size_t)(2 * m), (size_t)(2 * m));
  gsl_vector *ev = gsl_vector_alloc((size_t)m);
  gsl_vector_complex *lam = gsl_vector_complex_alloc((size_t)(2 * m));
  gsl_eigen_symm_workspace *ws = gsl_eigen_symm_alloc((size_t)m);
  gsl_eigen_nonsymm_workspace *wn = gsl_eigen_nonsymm_alloc((size_t)(2 * m));
  if (!S || !A || !ev || !lam || !ws || !wn) {
    rc = ss_error_set(err, SS_ENOMEM, "out of memory");
    goto done;
  }
  double kmax = 0;
  for (int a = 0; a < m; a++)
    for (int b = 0; b < m; b++) {
      int i = keep[a], j = keep[b];
      double k = net->K[i * NI + j], c = net->C[i * NI + j];
      gsl_matrix_set(S, (size_t)a, (size_t)b, k / sqrt(net->M[i] * net->M[j]));
      gsl_matrix_set(A, (size_t)(m + a), (size_t)b, -k / net->M[i]);
      gsl_matrix_set(A, (size_t)(m + a), (size_t)(m + b), -c / net->M[i]);
      if (fabs(k / net->M[i]) > kmax) kmax = fabs(k / net->M[i]);
    }
  for (int a = 0; a < m; a++) gsl_matrix_set(A, (size_t)a, (size_t)(m + a), 1);
  gsl_error_handler_t *old = gsl_set_error_handler_off();
  int g1 = gsl_eigen_symm(S, ev, ws);
  int g2 = gsl_eigen_nonsymm(A, lam, wn);
  gsl_set_error_handler(old);
  if (g1 || g2) {
    rc = ss_error_set(err, SS_ESOLVER, "the eigenvalues of drive %s did not converge", d->name);
    goto done;
  }
  double scale = kmax > 0 ? kmax : 1;
  for (int a = 0; a < m; a++)
    if (fabs(gsl_vector_get(ev, (size_t)a)) <= 1e-10 * scale) out->rigid++;
  for (int r = 0; r < out->rigid; r++) out->m[out->n++] = (ss_drive_mode){0, 0, 0};
  /* damped: the state matrix [0 I; -M^-1 K -M^-1 C]; a complex pair is one
   * mode, a real root an overdamped decay (zeta 1, fd 0); the zero roots are
   * the rigid-body modes counted above */
  double lmax = 0;
  for (int a = 0; a < 2 * m; a++) {
    double l = gsl_complex_abs(gsl_vector_complex_get(lam, (size_t)a));
    if (l > lmax) lmax = l;
  }
  ss_drive_mode tmp[2 * NI];
  int nt = 0;
  for (int a = 0; a < 2 * m; a++) {
    gsl_complex z = gsl_vector_complex_get(lam, (size_t)a);
    double re = GSL_REAL(z), im = GSL_IMAG(z), ab = gsl_complex_abs(z);
    /* a rigid-body mode's double zero root comes out of the QR iteration
     * as a pair of size sqrt(machine epsilon) times the largest: 1e-6 of the
     * largest root is far below any mode of a drive (1e-4 rad/s for the
     * paper's) and far above that noise */
    if (ab <= RIGID_ROOT * (lmax > 0 ? lmax : 1)) continue;
    if (im < -1e-12 * ab) continue; /* the conjugate of one listed */
    tmp[nt++] = (ss_drive_mode){ab / (2 * M_PI), fabs(im) / (2 * M_PI),
                                im > 1e-12 * ab ? -re / ab : 1};
  }
  qsort(tmp, (size_t)nt, sizeof tmp[0], cmp_mode);
  for (int a = 0; a < nt && out->n < SS_DRIVE_MODES_MAX; a++) out->m[out->n++] = tmp[a];
done:
  gsl_eigen_nonsymm_free(wn);
  gsl_eigen_symm_free(ws);
  gsl_vector_complex_free(lam);
  gsl_vector_free(ev);
  gsl_matrix_free(A);
  gsl_matrix_free(S);
  free(net);
  return rc;
}
