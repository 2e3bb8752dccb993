/* The equations of motion of a drive description (stickslip/system.h):
 * built from the network of stickslip/drive.h, evaluated per contact mode,
 * with the analytic Jacobian.  The paper's three-mass system (model_eom.c)
 * is the special case; tests/model/test_system.c holds the two together. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "stickslip/system.h"

#define N SS_SYS_MAX
/* The rolling rates of a part agree around its links to this fraction of
 * the largest rate (they are products of ratios: exact to rounding). */
#define ROLL_TOL 1e-12

static int contact_params(const ss_drive *d, int c, int friction, double eps, ss_params *p,
                          ss_error *err) {
  const ss_drive_contact *ct = &d->contact[c];
  ss_params_default(p);
  if (ct->law == SS_DLAW_TABLE)
    return ss_error_set(err, SS_EINVAL, "contact %s: the table law on a described contact is "
                        "not supported yet", ct->name);
  if (ct->law == SS_DLAW_COULOMB) { /* the table law's data (model.h) */
    p->law = SS_LAW_TABLE;
    ss_error e = {0};
    int rc = ss_law_table_coulomb(&p->table, ct->par[0], ct->par[1], &e);
    if (rc) return ss_error_set(err, rc, "contact %s: %s", ct->name, e.msg);
    p->r = ct->r;
    p->Q = ct->load;
    p->v = d->vehicle.v;
    p->friction = friction;
    p->eps = eps;
    return ss_params_check(p, err);
  }
  p->law = ct->law;
  /* the contact's values in the order of the law's parameters (ss_law.params) */
  char names[256];
  snprintf(names, sizeof names, "%s", ss_law_get(p)->params);
  int i = 0;
  for (char *save = NULL, *w = strtok_r(names, " ", &save); w && i < SS_DRIVE_LAW_PARS;
       w = strtok_r(NULL, " ", &save), i++)
    *(double *)((char *)p + ss_param_find(w)->offset) = ct->par[i];
  p->r = ct->r;
  p->Q = ct->load;
  p->v = d->vehicle.v;
  p->friction = friction;
  p->eps = eps;
  return ss_params_check(p, err);
}

/* The rolling rates of every coordinate, part by part. */
static int rolling(const ss_drive *d, const ss_drive_net *net, ss_system *s, ss_error *err) {
  int known[N] = {0};
  for (int part = 0; part < net->ncomp; part++) {
    int framed = 0, seed = -1;
    for (int k = 0; k < d->n_links; k++)
      if (d->link[k].b == SS_DRIVE_FRAME && net->comp[net->dof[d->link[k].a]] == part) framed = 1;
    for (int c = 0; c < d->n_contacts && seed < 0; c++)
      if (net->comp[net->dof[d->contact[c].node]] == part) seed = c;
    for (int j = 0; j < net->n; j++)
      if (net->comp[j] == part && (framed || seed < 0)) s->rho[j] = 0, known[j] = 1;
    s->framed[part] = framed || seed < 0;
    if (framed || seed < 0) continue;
    const ss_drive_contact *ct = &d->contact[seed];
    int j0 = net->dof[ct->node];
    s->rho[j0] = d->vehicle.v / (ct->r * net->g[ct->node]);
    known[j0] = 1;
    for (int changed = 1; changed;) {
      changed = 0;
      for (int k = 0; k < d->n_links; k++) {
        const ss_drive_link *l = &d->link[k];
        if (l->rigid || l->b == SS_DRIVE_FRAME) continue;
        int A = net->dof[l->a], B = net->dof[l->b];
        double ga = net->g[l->a], gb = l->ratio * net->g[l->b];
        if (known[A] && !known[B]) s->rho[B] = ga * s->rho[A] / gb, known[B] = changed = 1;
        else if (known[B] && !known[A]) s->rho[A] = gb * s->rho[B] / ga, known[A] = changed = 1;
      }
    }
  }
  double big = 0;
  for (int j = 0; j < net->n; j++) big = fmax(big, fabs(s->rho[j]));
  for (int k = 0; k < d->n_links; k++) {
    const ss_drive_link *l = &d->link[k];
    if (l->rigid || l->b == SS_DRIVE_FRAME) continue;
    double rate = net->g[l->a] * s->rho[net->dof[l->a]] -
                  l->ratio * net->g[l->b] * s->rho[net->dof[l->b]];
    if (fabs(rate) > ROLL_TOL * (big > 0 ? big : 1))
      return ss_error_set(err, SS_EINVAL, "%s %s: the ratios around its loop disagree: at "
                          "rolling it would twist at %g rad/s", l->kind == SS_DE_GEAR ? "gear" :
                          "shaft", l->name, rate);
  }
  return SS_OK;
}

int ss_system_build(const ss_drive *d, int friction, double eps, ss_system *s, ss_error *err) {
  memset(s, 0, sizeof *s);
  if (d->vehicle.moving)
    return ss_error_set(err, SS_EINVAL, "drive %s: the vehicle's motion is not supported yet "
                        "(vehicle motion = constant)", d->name);
  for (int i = 0; i < d->n_converters; i++)
    if (d->converter[i].control)
      return ss_error_set(err, SS_EINVAL, "converter %s: its slip controller is not supported "
                          "on a described drive yet", d->converter[i].name);
  ss_drive_net net;
  int rc = ss_drive_network(d, &net, err);
  if (rc) return rc;
  s->n = net.n;
  s->friction = friction;
  s->nparts = net.ncomp;
  for (int j = 0; j < net.n; j++) s->part[j] = net.comp[j];
  for (int j = 0; j < s->n; j++) {
    s->M[j] = net.M[j];
    s->contact_of[j] = -1;
    for (int k = 0; k < s->n; k++) {
      s->K[j * N + k] = net.K[j * SS_DRIVE_INERTIAS_MAX + k];
      s->C[j * N + k] = net.C[j * SS_DRIVE_INERTIAS_MAX + k];
    }
  }
  if ((rc = rolling(d, &net, s, err))) return rc;
  s->nc = d->n_contacts;
  for (int c = 0; c < s->nc; c++) {
    ss_sys_contact *sc = &s->contact[c];
    const ss_drive_contact *ct = &d->contact[c];
    sc->dof = net.dof[ct->node];
    sc->g = net.g[ct->node];
    if (s->contact_of[sc->dof] >= 0)
      return ss_error_set(err, SS_EINVAL, "contacts %s and %s turn with one coordinate: two "
                          "contacts on one wheel are not supported yet",
                          d->contact[s->contact_of[sc->dof]].name, ct->name);
    s->contact_of[sc->dof] = c;
    if ((rc = contact_params(d, c, friction, eps, &sc->p, err))) return rc;
    sc->modes = ss_friction_modes(&sc->p);
    sc->s0 = ct->r * sc->g * s->rho[sc->dof] - d->vehicle.v;
    /* a contact that rolls with its part has no slip at rolling, not the
     * rounding of r g v / (r g) - v */
    if (fabs(sc->s0) <= ROLL_TOL * d->vehicle.v) sc->s0 = 0;
  }
  s->nm = d->n_motors;
  for (int m = 0; m < s->nm; m++) {
    const ss_drive_motor *dm = &d->motor[m];
    s->motor[m] = (ss_sys_motor){net.dof[dm->node], net.g[dm->node], dm->M0, dm->Km,
                                 dm->converter};
    if (dm->converter >= 0) s->n_in_converter[dm->converter]++;
  }
  int damped = 0;
  for (int k = 0; k < d->n_links; k++) damped |= !d->link[k].rigid && d->link[k].c > 0;
  for (int k = 0; k < d->n_links; k++) {
    const ss_drive_link *l = &d->link[k];
    if (l->rigid) continue;
    int fr = l->b == SS_DRIVE_FRAME;
    s->link[s->nl++] = (struct ss_sys_link){net.dof[l->a], fr ? -1 : net.dof[l->b], net.g[l->a],
                                            fr ? 0 : l->ratio * net.g[l->b], l->k, l->c};
  }
  s->i_wm = 2 * s->n;
  s->i_wf = s->i_wm + 1;
  s->i_ds = s->i_wm + 2;
  s->i_wd = damped ? s->i_wm + 3 : -1;
  s->ny = s->i_wm + 3 + damped;
  s->dim = s->ny;
  int q = 0;
  for (int j = 0; j < s->n; j++) {
    s->Minv[j] = 1 / s->M[j];
    s->nzr[j] = q;
    for (int k = 0; k < s->n; k++)
      if (s->K[j * N + k] != 0 || s->C[j * N + k] != 0) {
        s->nzc[q] = k;
        s->nzk[q] = s->K[j * N + k];
        s->nzd[q] = s->C[j * N + k];
        q++;
      }
  }
  s->nzr[s->n] = q;
  return SS_OK;
}

int ss_system_from_params(const ss_params *p, ss_system *s, ss_error *err) {
  int rc = ss_params_check(p, err);
  if (rc) return rc;
  ss_drive d;
  ss_drive_from_params(p, &d);
  /* the contacts take the table's own parameters below (the table law's
   * curve too, which a description's contact cannot carry yet): built with
   * the paper's law of the table, valid whatever law is chosen */
  const double law[] = {p->tau0, p->a, p->b, p->c, p->alpha, p->beta, p->delta};
  for (int c = 0; c < d.n_contacts; c++) {
    d.contact[c].law = SS_DLAW_PAPER;
    memcpy(d.contact[c].par, law, sizeof law);
  }
  if ((rc = ss_system_build(&d, (int)p->friction, p->eps, s, err))) return rc;
  for (int c = 0; c < s->nc; c++) {
    s->contact[c].p = *p;
    s->contact[c].modes = ss_friction_modes(p);
  }
  s->paper = 1;
  s->ny = ss_state_size(p);
  s->dim = SS_NY;
  s->i_wd = -1;
  return SS_OK;
}

/* ---- Evaluation ----------------------------------------------------------------- */

static int is_stuck(const ss_system *s, int c, int m) {
  return m == SS_STUCK && s->contact[c].modes;
}

double ss_system_slip(const ss_system *s, int c, const double *y) {
  const ss_sys_contact *sc = &s->contact[c];
  if (s->paper) return sc->p.r * y[SS_Z1 + c];
  return sc->p.r * sc->g * y[s->n + sc->dof] + sc->s0;
}

double ss_system_zero_slip_rate(const ss_system *s, int c) {
  const ss_sys_contact *sc = &s->contact[c];
  return sc->s0 == 0 ? 0 : -sc->s0 / (sc->p.r * sc->g);
}

double ss_system_bound(const ss_system *s, int c) {
  const ss_params *p = &s->contact[c].p;
  return p->r * p->Q * ss_tau_static(p);
}

double ss_system_flat(const ss_system *s, int c) { return ss_law_flat(&s->contact[c].p); }

int ss_system_exact(const ss_system *s) {
  for (int c = 0; c < s->nc; c++)
    if (s->contact[c].modes) return 1;
  return 0;
}

/* The motor's torque and its gradient in the rates (ny entries, may be NULL). */
static double motor(const ss_system *s, int m, const double *y, double *grad) {
  const ss_sys_motor *mo = &s->motor[m];
  if (mo->converter < 0) {
    if (grad) grad[s->n + mo->dof] += mo->Km * mo->g;
    return mo->M0 + mo->Km * mo->g * y[s->n + mo->dof];
  }
  /* one converter: the sum of its motors' lines, shared equally */
  double T = 0, share = 1.0 / s->n_in_converter[mo->converter];
  for (int k = 0; k < s->nm; k++) {
    const ss_sys_motor *o = &s->motor[k];
    if (o->converter != mo->converter) continue;
    T += o->M0 + o->Km * o->g * y[s->n + o->dof];
    if (grad) grad[s->n + o->dof] += share * o->Km * o->g;
  }
  return share * T;
}

double ss_system_motor_torque(const ss_system *s, int m, const double *y) {
  if (s->paper) return ss_motor_torque_state(&s->contact[0].p, y);
  return motor(s, m, y, NULL);
}

/* The generalised force on coordinate j without its contact's friction,
 * and its gradient (ny entries, added into grad when not NULL). */
static double free_force(const ss_system *s, int j, const double *y, double *grad) {
  const double *th = y, *z = y + s->n;
  double F = 0;
  for (int k = 0; k < s->n; k++) {
    F -= s->K[j * N + k] * th[k] + s->C[j * N + k] * z[k];
    if (grad) grad[k] -= s->K[j * N + k], grad[s->n + k] -= s->C[j * N + k];
  }
  for (int m = 0; m < s->nm; m++) {
    if (s->motor[m].dof != j) continue;
    double gm[SS_SYS_NY_MAX] = {0};
    F += s->motor[m].g * motor(s, m, y, grad ? gm : NULL);
    if (grad)
      for (int i = 0; i < s->ny; i++) grad[i] += s->motor[m].g * gm[i];
  }
  return F;
}

double ss_system_needed(const ss_system *s, int c, const double *y, double *grad) {
  if (s->paper) {
    if (grad) {
      for (int i = 0; i < 2 * s->n; i++) grad[i] = 0;
      ss_needed_torque_grad(&s->contact[0].p, c, grad);
    }
    return ss_needed_torque(&s->contact[0].p, c, y);
  }
  const ss_sys_contact *sc = &s->contact[c];
  double g[SS_SYS_NY_MAX];
  if (grad) memset(g, 0, sizeof(double) * (size_t)s->ny);
  double F = free_force(s, sc->dof, y, grad ? g : NULL);
  if (grad)
    for (int i = 0; i < 2 * s->n; i++) grad[i] = g[i] / sc->g;
  return F / sc->g;
}

double ss_system_friction(const ss_system *s, int c, int m, const double *y, double *grad) {
  const ss_sys_contact *sc = &s->contact[c];
  if (s->paper && !grad) return ss_friction_torque(&sc->p, c, m, y);
  if (grad) memset(grad, 0, sizeof(double) * (size_t)s->ny);
  if (is_stuck(s, c, m)) { /* the balance F_j - g Mt = 0 */
    double F = free_force(s, sc->dof, y, grad);
    if (grad)
      for (int i = 0; i < s->ny; i++) grad[i] /= sc->g;
    return F / sc->g;
  }
  double dM, zeff = ss_system_slip(s, c, y) / sc->p.r;
  double Mt = ss_friction_sliding(&sc->p, m, zeff, &dM);
  if (grad) grad[s->n + sc->dof] = dM * sc->g;
  return Mt;
}

/* The evaluation below goes through the network's nonzero couplings only
 * (s->nzr: row j's entries from nzr[j] to nzr[j + 1]), each contact's law
 * and each motor's line once per call, and multiplies by 1 / M. */

/* Every motor's torque. */
static void motor_torques(const ss_system *s, const double *y, double *T) {
  double conv[SS_DRIVE_CONVERTERS_MAX] = {0};
  for (int m = 0; m < s->nm; m++) {
    const ss_sys_motor *mo = &s->motor[m];
    T[m] = mo->M0 + mo->Km * mo->g * y[s->n + mo->dof];
    if (mo->converter >= 0) conv[mo->converter] += T[m];
  }
  for (int m = 0; m < s->nm; m++) {
    int cv = s->motor[m].converter;
    if (cv >= 0) T[m] = conv[cv] / s->n_in_converter[cv];
  }
}

/* The generalised forces without friction: -K th - C z + the motors'. */
static void free_forces(const ss_system *s, const double *y, const double *Tm, double *F) {
  const double *z = y + s->n;
  for (int j = 0; j < s->n; j++) {
    double f = 0;
    for (int q = s->nzr[j]; q < s->nzr[j + 1]; q++) {
      int k = s->nzc[q];
      f -= s->nzk[q] * y[k] + s->nzd[q] * z[k];
    }
    F[j] = f;
  }
  for (int m = 0; m < s->nm; m++) F[s->motor[m].dof] += s->motor[m].g * Tm[m];
}

void ss_system_rhs(const ss_system *s, const int *mode, const double *y, double *ydot) {
  if (s->paper) {
    ss_rhs(&s->contact[0].p, mode, y, ydot);
    return;
  }
  int n = s->n;
  const double *z = y + n;
  double Tm[SS_DRIVE_MOTORS_MAX], F[SS_SYS_MAX], Mt[SS_DRIVE_CONTACTS_MAX];
  motor_torques(s, y, Tm);
  free_forces(s, y, Tm, F);
  for (int c = 0; c < s->nc; c++) {
    const ss_sys_contact *sc = &s->contact[c];
    if (is_stuck(s, c, mode[c])) Mt[c] = F[sc->dof] / sc->g;
    else Mt[c] = ss_friction_sliding(&sc->p, mode[c], ss_system_slip(s, c, y) / sc->p.r, NULL);
  }
  for (int j = 0; j < n; j++) {
    ydot[j] = z[j];
    int c = s->contact_of[j];
    if (c >= 0 && is_stuck(s, c, mode[c])) {
      ydot[n + j] = 0;
      continue;
    }
    double f = F[j];
    if (c >= 0) f -= s->contact[c].g * Mt[c];
    ydot[n + j] = f * s->Minv[j];
  }
  double wm = 0, wf = 0, ds = 0, wd = 0;
  for (int m = 0; m < s->nm; m++) {
    const ss_sys_motor *mo = &s->motor[m];
    wm += Tm[m] * mo->g * (s->rho[mo->dof] + z[mo->dof]);
  }
  for (int c = 0; c < s->nc; c++) {
    const ss_sys_contact *sc = &s->contact[c];
    wf += Mt[c] * sc->g * (s->rho[sc->dof] + z[sc->dof]);
    ds += Mt[c] * ss_system_slip(s, c, y) / sc->p.r;
  }
  ydot[s->i_wm] = wm;
  ydot[s->i_wf] = wf;
  ydot[s->i_ds] = ds;
  if (s->i_wd >= 0) {
    for (int j = 0; j < n; j++)
      for (int q = s->nzr[j]; q < s->nzr[j + 1]; q++) wd += z[j] * s->nzd[q] * z[s->nzc[q]];
    ydot[s->i_wd] = wd;
  }
}

/* The gradient of motor m's torque (the rates' entries of g, 2 n long, added). */
static void motor_grad(const ss_system *s, int m, double scale, double *g) {
  const ss_sys_motor *mo = &s->motor[m];
  if (mo->converter < 0) {
    g[s->n + mo->dof] += scale * mo->Km * mo->g;
    return;
  }
  double share = scale / s->n_in_converter[mo->converter];
  for (int k = 0; k < s->nm; k++) {
    const ss_sys_motor *o = &s->motor[k];
    if (o->converter == mo->converter) g[s->n + o->dof] += share * o->Km * o->g;
  }
}

/* The gradient of the free force on coordinate j, times scale, added to g. */
static void free_grad(const ss_system *s, int j, double scale, double *g) {
  for (int q = s->nzr[j]; q < s->nzr[j + 1]; q++) {
    g[s->nzc[q]] -= scale * s->nzk[q];
    g[s->n + s->nzc[q]] -= scale * s->nzd[q];
  }
  for (int m = 0; m < s->nm; m++)
    if (s->motor[m].dof == j) motor_grad(s, m, scale * s->motor[m].g, g);
}

void ss_system_jac(const ss_system *s, const int *mode, const double *y, double *J) {
  if (s->paper) {
    ss_jac(&s->contact[0].p, mode, y, J);
    return;
  }
  int n = s->n, ny = s->ny, nx = 2 * n;
  const double *z = y + n;
  memset(J, 0, sizeof(double) * (size_t)(ny * ny));
  double Tm[SS_DRIVE_MOTORS_MAX], F[SS_SYS_MAX], Mt[SS_DRIVE_CONTACTS_MAX],
      dM[SS_DRIVE_CONTACTS_MAX];
  motor_torques(s, y, Tm);
  free_forces(s, y, Tm, F);
  for (int c = 0; c < s->nc; c++) {
    const ss_sys_contact *sc = &s->contact[c];
    dM[c] = 0;
    if (is_stuck(s, c, mode[c])) Mt[c] = F[sc->dof] / sc->g;
    else Mt[c] = ss_friction_sliding(&sc->p, mode[c], ss_system_slip(s, c, y) / sc->p.r, &dM[c]);
  }
  for (int j = 0; j < n; j++) {
    J[j * ny + n + j] = 1;
    int c = s->contact_of[j];
    if (c >= 0 && is_stuck(s, c, mode[c])) continue;
    double *row = &J[(n + j) * ny];
    free_grad(s, j, s->Minv[j], row);
    if (c >= 0) { /* d(g Mt)/dz_j = g dM/dzeff g */
      double gc = s->contact[c].g;
      row[n + j] -= gc * dM[c] * gc * s->Minv[j];
    }
  }
  double *rwm = &J[s->i_wm * ny], *rwf = &J[s->i_wf * ny], *rds = &J[s->i_ds * ny];
  for (int m = 0; m < s->nm; m++) {
    const ss_sys_motor *mo = &s->motor[m];
    motor_grad(s, m, mo->g * (s->rho[mo->dof] + z[mo->dof]), rwm);
    rwm[n + mo->dof] += Tm[m] * mo->g;
  }
  double g[2 * SS_SYS_MAX];
  for (int c = 0; c < s->nc; c++) {
    const ss_sys_contact *sc = &s->contact[c];
    memset(g, 0, sizeof(double) * (size_t)nx);
    if (is_stuck(s, c, mode[c])) free_grad(s, sc->dof, 1 / sc->g, g);
    else g[n + sc->dof] = dM[c] * sc->g;
    double w = sc->g * (s->rho[sc->dof] + z[sc->dof]), sr = ss_system_slip(s, c, y) / sc->p.r;
    for (int i = 0; i < nx; i++) rwf[i] += g[i] * w, rds[i] += g[i] * sr;
    rwf[n + sc->dof] += Mt[c] * sc->g;
    rds[n + sc->dof] += Mt[c] * sc->g;
  }
  if (s->i_wd >= 0)
    for (int j = 0; j < n; j++)
      for (int q = s->nzr[j]; q < s->nzr[j + 1]; q++) {
        int k = s->nzc[q];
        J[s->i_wd * ny + n + j] += s->nzd[q] * z[k];
        J[s->i_wd * ny + n + k] += z[j] * s->nzd[q];
      }
}

double ss_system_kinetic(const ss_system *s, const double *y) {
  if (s->paper) return ss_kinetic_energy(&s->contact[0].p, y);
  double e = 0;
  for (int j = 0; j < s->n; j++) {
    double w = s->rho[j] + y[s->n + j];
    e += 0.5 * s->M[j] * w * w;
  }
  return e;
}

double ss_system_elastic(const ss_system *s, const double *y) {
  if (s->paper) return ss_elastic_energy(&s->contact[0].p, y);
  double e = 0;
  for (int j = 0; j < s->n; j++)
    for (int k = 0; k < s->n; k++) e += 0.5 * y[j] * s->K[j * N + k] * y[k];
  return e;
}

/* ---- Derivatives in the parameters ------------------------------------------- */

static int par_contact(const ss_sys_par *q, int c) {
  return (q->kind == SS_SP_LOAD || q->kind == SS_SP_LAW) && (q->index < 0 || q->index == c);
}

int ss_system_par_check(const ss_system *s, const ss_sys_par *q, ss_error *err) {
  if (s->paper) {
    if (q->kind != SS_SP_TABLE || !q->pi || !ss_rhs_par_known(&s->contact[0].p, q->pi))
      return ss_error_set(err, SS_EINVAL, "%s: the equations give no derivative in it "
                          "(accepted: M0 Km k1 kr c1 cr I Ip Ir Q and the law's %s)",
                          q->kind == SS_SP_TABLE && q->pi ? q->pi->name : "a description's element",
                          ss_law_get(&s->contact[0].p)->params);
    return SS_OK;
  }
  switch (q->kind) {
  case SS_SP_LINK_K:
  case SS_SP_LINK_C:
    if (q->index >= 0 && q->index < s->nl) return SS_OK;
    return ss_error_set(err, SS_EINVAL, "link %d: the system has %d elastic links", q->index,
                        s->nl);
  case SS_SP_MOTOR_M0:
  case SS_SP_MOTOR_KM:
    if (q->index >= 0 && q->index < s->nm) return SS_OK;
    return ss_error_set(err, SS_EINVAL, "motor %d: the system has %d motors", q->index, s->nm);
  case SS_SP_LOAD:
  case SS_SP_LAW:
    if (q->index < -1 || q->index >= s->nc)
      return ss_error_set(err, SS_EINVAL, "contact %d: the system has %d contacts", q->index,
                          s->nc);
    for (int c = 0; c < s->nc; c++) {
      if (!par_contact(q, c) || q->kind == SS_SP_LOAD) continue;
      const ss_law *law = ss_law_get(&s->contact[c].p);
      int np = 0;
      for (const char *w = law->params; *w; w++) np += *w != ' ' && (w == law->params || w[-1] == ' ');
      if (!law->tau_par || q->sub < 0 || q->sub >= np)
        return ss_error_set(err, SS_EINVAL, "contact %d: law %s has no parameter %d", c + 1,
                            law->name, q->sub);
    }
    return SS_OK;
  default:
    return ss_error_set(err, SS_EINVAL, "parameter kind %d: not a parameter of a description",
                        q->kind);
  }
}

/* The derivative of every generalised force (before 1 / M) in q, into F. */
static void force_par(const ss_system *s, const int *mode, const double *y, const ss_sys_par *q,
                      double *F) {
  int n = s->n;
  const double *z = y + n;
  for (int j = 0; j < n; j++) F[j] = 0;
  switch (q->kind) {
  case SS_SP_LINK_K:
  case SS_SP_LINK_C: {
    const struct ss_sys_link *l = &s->link[q->index];
    const double *x = q->kind == SS_SP_LINK_K ? y : z;
    double e = l->ga * x[l->a] - (l->b >= 0 ? l->gb * x[l->b] : 0);
    F[l->a] -= l->ga * e;
    if (l->b >= 0) F[l->b] += l->gb * e;
    break;
  }
  case SS_SP_MOTOR_M0:
  case SS_SP_MOTOR_KM: {
    const ss_sys_motor *mo = &s->motor[q->index];
    double dT = q->kind == SS_SP_MOTOR_M0 ? 1 : mo->g * z[mo->dof];
    if (mo->converter < 0) {
      F[mo->dof] += mo->g * dT;
      break;
    }
    double share = 1.0 / s->n_in_converter[mo->converter];
    for (int m = 0; m < s->nm; m++)
      if (s->motor[m].converter == mo->converter) F[s->motor[m].dof] += s->motor[m].g * share * dT;
    break;
  }
  default:
    for (int c = 0; c < s->nc; c++) {
      const ss_sys_contact *sc = &s->contact[c];
      if (!par_contact(q, c) || is_stuck(s, c, mode[c])) continue;
      double zeff = ss_system_slip(s, c, y) / sc->p.r;
      F[sc->dof] -= sc->g * ss_friction_sliding_par(&sc->p, mode[c], zeff,
                                                    q->kind == SS_SP_LOAD ? -1 : q->sub);
    }
  }
}

void ss_system_rhs_par(const ss_system *s, const int *mode, const double *y,
                       const ss_sys_par *q, double *df) {
  if (s->paper) {
    ss_rhs_par(&s->contact[0].p, mode, y, q->pi, df);
    return;
  }
  int n = s->n;
  double F[SS_SYS_MAX];
  force_par(s, mode, y, q, F);
  for (int j = 0; j < n; j++) {
    df[j] = 0;
    int c = s->contact_of[j];
    df[n + j] = c >= 0 && is_stuck(s, c, mode[c]) ? 0 : F[j] * s->Minv[j];
  }
}

double ss_system_needed_par(const ss_system *s, int c, const double *y, const ss_sys_par *q) {
  if (s->paper) return ss_needed_torque_par(&s->contact[0].p, c, y, q->pi);
  if (q->kind == SS_SP_LOAD || q->kind == SS_SP_LAW) return 0; /* the friction is not in it */
  const ss_sys_contact *sc = &s->contact[c];
  int mode[SS_SYS_NC_MAX] = {0};
  double F[SS_SYS_MAX];
  force_par(s, mode, y, q, F);
  return F[sc->dof] / sc->g;
}

double ss_system_bound_par(const ss_system *s, int c, const ss_sys_par *q) {
  const ss_params *p = &s->contact[c].p;
  if (s->paper) return ss_static_bound_par(p, q->pi);
  if (!par_contact(q, c)) return 0;
  return ss_bound_par(p, q->kind == SS_SP_LOAD ? -1 : q->sub);
}

double ss_system_flat_par(const ss_system *s, int c, const ss_sys_par *q) {
  const ss_params *p = &s->contact[c].p;
  if (s->paper) return ss_law_flat_par(p, q->pi);
  if (!par_contact(q, c) || q->kind != SS_SP_LAW) return 0;
  return ss_flat_par(p, q->sub);
}
