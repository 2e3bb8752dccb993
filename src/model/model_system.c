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
/* m/s^2, the standard gravity (the gradient's force m g grade / 1000) */
#define GRAVITY 9.80665
#define SS_GRAVITY GRAVITY
/* The relative step of the central difference of a law in the speed
 * (Polach's creepage s / v: its derivative in v, for the Jacobian). */
#define DV_REL 1e-6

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
  } else {
    p->law = ct->law;
    /* the contact's values in the order of the law's parameters (ss_law.params) */
    char names[256];
    snprintf(names, sizeof names, "%s", ss_law_get(p)->params);
    int i = 0;
    for (char *save = NULL, *w = strtok_r(names, " ", &save); w && i < SS_DRIVE_LAW_PARS;
         w = strtok_r(NULL, " ", &save), i++)
      *(double *)((char *)p + ss_param_find(w)->offset) = ct->par[i];
  }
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

/* The slip controllers: one per converter with control slip (every
 * converter, and every motor of its own, when the table says control =
 * slip), over the converter's motors; their states after the others. */
static int controllers(const ss_drive *d, const ss_params *ctl, ss_system *s, ss_error *err) {
  int all = ctl && (int)ctl->control == SS_CONTROL_SLIP;
  for (int m = 0; m < s->nm; m++) s->ctl_of[m] = -1;
  for (int cv = -1; cv < d->n_converters; cv++) {
    for (int m0 = 0; m0 < s->nm; m0++) {
      /* a converter's controller (cv >= 0, once), or motor m0's own (cv -1) */
      if (s->motor[m0].converter != cv) continue;
      if (cv >= 0 ? !(all || d->converter[cv].control) : !all) break;
      struct ss_sys_ctl *k = &s->ctl[s->nctl];
      k->conv = cv;
      k->nm = 0;
      for (int m = m0; m < s->nm; m++)
        if (s->motor[m].converter == cv && (cv >= 0 || m == m0)) {
          if (s->rhat[s->motor[m].dof] == 0)
            return ss_error_set(err, SS_EINVAL, "motor %s: the slip controller of %s measures "
                                "the rotor's slip, but %s's part does not roll (a spring to "
                                "the frame holds it)", d->motor[m].name,
                                cv >= 0 ? d->converter[cv].name : "the motor",
                                d->motor[m].name);
          k->motor[k->nm++] = m;
          s->ctl_of[m] = s->nctl;
        }
      s->nctl++;
      if (cv >= 0) break;
    }
  }
  if (!s->nctl) return SS_OK; /* no gains to read (the paper's system is built per run) */
  ss_params def;
  if (!ctl) ss_params_default(&def), ctl = &def;
  s->kp = ctl->ctl_kp;
  s->ki = ctl->ctl_ki;
  s->Ta = ctl->ctl_T;
  s->sref = ctl->ctl_sref;
  /* each controller's own: its converter's where it has them */
  for (int k = 0; k < s->nctl; k++) {
    struct ss_sys_ctl *K = &s->ctl[k];
    const ss_drive_converter *cv = K->conv >= 0 ? &d->converter[K->conv] : NULL;
    const double table[SS_CONV_GAINS] = {s->kp, s->ki, s->Ta, s->sref};
    double g[SS_CONV_GAINS];
    for (int i = 0; i < SS_CONV_GAINS; i++) g[i] = cv && (cv->own >> i & 1u) ? cv->gain[i] : table[i];
    K->kp = g[SS_CONV_KP], K->ki = g[SS_CONV_KI], K->Ta = g[SS_CONV_T], K->sref = g[SS_CONV_SREF];
  }
  return SS_OK;
}

int ss_system_build(const ss_drive *d, int friction, double eps, ss_system *s, ss_error *err) {
  return ss_system_build_ctl(d, friction, eps, NULL, s, err);
}

int ss_system_build_ctl(const ss_drive *d, int friction, double eps, const ss_params *ctl,
                        ss_system *s, ss_error *err) {
  memset(s, 0, sizeof *s);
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
    sc->vdep = ct->law == SS_DLAW_POLACH;
    sc->s0 = ct->r * sc->g * s->rho[sc->dof] - d->vehicle.v;
    /* a contact that rolls with its part has no slip at rolling, not the
     * rounding of r g v / (r g) - v */
    if (fabs(sc->s0) <= ROLL_TOL * d->vehicle.v) sc->s0 = 0;
    if (d->vehicle.moving && sc->s0 != 0)
      return ss_error_set(err, SS_EINVAL, "contact %s does not roll with the vehicle (%s): with "
                          "the vehicle's motion every contact must roll with its part (set "
                          "vehicle.moving 0 for the constant speed)", ct->name,
                          s->framed[s->part[sc->dof]] ? "its part is held by a spring to the "
                          "frame" : "its radius and ratios disagree with its part's first "
                          "contact");
  }
  s->v0 = d->vehicle.v;
  for (int j = 0; j < s->n; j++) s->rhat[j] = s->rho[j] / s->v0;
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
  s->i_wr = s->i_v = -1;
  if (d->vehicle.moving) {
    const ss_drive_vehicle *v = &d->vehicle;
    s->moving = 1;
    s->mass = v->mass;
    s->resA = v->A;
    s->resB = v->B;
    s->resC = v->C;
    s->fgrade = v->mass * SS_GRAVITY * v->grade / 1000;
    s->i_wr = s->ny++;
    s->i_v = s->ny++;
  }
  if ((rc = controllers(d, ctl, s, err))) return rc;
  for (int k = 0; k < s->nctl; k++) {
    s->ctl[k].i_ma = s->ny++;
    s->ctl[k].i_xi = s->ny++;
  }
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

int ss_system_need_constant(const ss_system *s, const char *what, ss_error *err) {
  if (s->paper || (!s->moving && !s->nctl)) return SS_OK;
  if (s->moving)
    return ss_error_set(err, SS_EINVAL, "%s need a constant vehicle speed, and this drive's "
                        "vehicle moves (vehicle motion = moving: its speed is a state); set "
                        "vehicle.moving 0 for the same drive at the constant speed v = %g m/s",
                        what, s->v0);
  return ss_error_set(err, SS_EINVAL, "%s: not with the slip controller on (its states, the "
                      "actuator's torque and the slip integral, are in no steady state, cycle "
                      "or variational equation of these analyses); set control none and no "
                      "converter with control = slip, or study the controlled drive with run",
                      what);
}

int ss_system_state_kind(const ss_system *s, int i) {
  if (s->paper) {
    if (i < SS_Z1) return SS_SK_ANGLE;
    if (i < SS_WM) return SS_SK_RATE;
    return i == SS_MA ? SS_SK_TORQUE : i == SS_XI ? SS_SK_INTEGRAL : SS_SK_ENERGY;
  }
  if (i < s->n) return SS_SK_ANGLE;
  if (i < 2 * s->n) return SS_SK_RATE;
  if (i == s->i_v) return SS_SK_SPEED;
  for (int k = 0; k < s->nctl; k++) {
    if (i == s->ctl[k].i_ma) return SS_SK_TORQUE;
    if (i == s->ctl[k].i_xi) return SS_SK_INTEGRAL;
  }
  return SS_SK_ENERGY;
}

double ss_system_rate(const ss_system *s, int j, const double *y) {
  if (s->paper) return ss_abs_rate(&s->contact[0].p, j, y);
  return s->moving ? s->rhat[j] * y[s->i_v] + y[s->n + j] : s->rho[j] + y[s->n + j];
}

double ss_system_speed(const ss_system *s, const double *y) {
  return s->moving ? y[s->i_v] : s->paper ? s->contact[0].p.v : s->v0;
}

/* ---- Evaluation ----------------------------------------------------------------- */

static int is_stuck(const ss_system *s, int c, int m) {
  return m == SS_STUCK && s->contact[c].modes;
}

/* The contacts' modes as their slips say (stuck at zero slip where the law
 * has modes): for the functions that are not given the modes. */
static void guess_modes(const ss_system *s, const double *y, int *md) {
  for (int k = 0; k < s->nc; k++) {
    double sl = ss_system_slip(s, k, y);
    md[k] = sl > 0 ? SS_FORWARD : sl < 0 ? SS_BACKWARD : s->contact[k].modes ? SS_STUCK
                                                                              : SS_FORWARD;
  }
}

static double slide_torque(const ss_system *s, int c, int mode, const double *y, double *dz,
                           double *dv);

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
  if (s->nctl && s->ctl_of[m] >= 0) { /* the actuator's torque of its controller */
    int i = s->ctl[s->ctl_of[m]].i_ma;
    if (grad) grad[i] += 1;
    return y[i];
  }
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
  if (s->moving) { /* with the others' modes as their slips say */
    int md[SS_DRIVE_CONTACTS_MAX];
    guess_modes(s, y, md);
    if (grad)
      for (int i = 0; i < 2 * s->n; i++) grad[i] = NAN; /* not at a moving speed: system.h */
    return ss_system_needed_in(s, c, md, y, NULL);
  }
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
  if (s->moving) { /* the others' modes as their slips say (ss_system_torques has them) */
    int md[SS_DRIVE_CONTACTS_MAX];
    guess_modes(s, y, md);
    md[c] = m;
    if (grad) memset(grad, 0, sizeof(double) * (size_t)s->ny);
    if (is_stuck(s, c, m)) return ss_system_needed_in(s, c, md, y, NULL);
    double dz, dv, Mt = slide_torque(s, c, m, y, grad ? &dz : NULL, grad ? &dv : NULL);
    if (grad) grad[s->n + sc->dof] = dz, grad[s->i_v] = dv;
    return Mt;
  }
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
  if (s->nctl)
    for (int m = 0; m < s->nm; m++)
      if (s->ctl_of[m] >= 0) T[m] = y[s->ctl[s->ctl_of[m]].i_ma];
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


/* ---- The vehicle's motion and the controllers (system.h) ----------------------- */

static void motor_grad(const ss_system *s, int m, double scale, double *g);
static void free_grad(const ss_system *s, int j, double scale, double *g);


static int extended(const ss_system *s) { return s->moving || s->nctl; }

/* The running resistance with the gradient's force (N), dR its slope. */
static double resistance(const ss_system *s, double v, double *dR) {
  if (dR) *dR = s->resB + 2 * s->resC * v;
  return s->resA + s->resB * v + s->resC * v * v + s->fgrade;
}

/* The absolute rate of coordinate j (rad/s). */
static double abs_rate(const ss_system *s, int j, const double *y) {
  return s->moving ? s->rhat[j] * y[s->i_v] + y[s->n + j] : s->rho[j] + y[s->n + j];
}

/* Contact c sliding in mode: its torque, its derivative in its coordinate's
 * rate (dz) and in the speed (dv, 0 unless its law reads the speed: then a
 * central difference of the law in v, DV_REL). */
static double slide_torque(const ss_system *s, int c, int mode, const double *y, double *dz,
                           double *dv) {
  const ss_sys_contact *sc = &s->contact[c];
  double zeff = ss_system_slip(s, c, y) / sc->p.r, dM = 0, Mt;
  if (dv) *dv = 0;
  if (!(s->moving && sc->vdep)) {
    Mt = ss_friction_sliding(&sc->p, mode, zeff, dz ? &dM : NULL);
  } else {
    ss_params q = sc->p;
    double v = y[s->i_v];
    q.v = v;
    Mt = ss_friction_sliding(&q, mode, zeff, dz ? &dM : NULL);
    if (dv) {
      double h = DV_REL * v;
      q.v = v + h;
      double Mp = ss_friction_sliding(&q, mode, zeff, NULL);
      q.v = v - h;
      *dv = (Mp - ss_friction_sliding(&q, mode, zeff, NULL)) / (2 * h);
    }
  }
  if (dz) *dz = dM * sc->g;
  return Mt;
}

/* One evaluation: the motors' torques, the free forces, every contact's
 * torque and the vehicle's acceleration.  With the vehicle moving, a stuck
 * contact's wheel accelerates with the vehicle, z' = 0 with q'' = rhat a:
 * its torque Mt = (F - M rhat a) / g, and a = (sum Mt / r - R(v)) / m; the
 * two solved together, a = (sum_stuck F / (g r) + sum_sliding Mt / r - R) /
 * (m + sum_stuck M rhat / (g r)) (the stuck wheels' inertia moves with the
 * vehicle).  derivs: the sliding torques' derivatives too. */
typedef struct ext {
  double Tm[SS_DRIVE_MOTORS_MAX], F[SS_SYS_MAX], Mt[SS_DRIVE_CONTACTS_MAX];
  double dMz[SS_DRIVE_CONTACTS_MAX], dMv[SS_DRIVE_CONTACTS_MAX];
  int stuck[SS_DRIVE_CONTACTS_MAX];
  double a, den, v;
} ext;

static void ext_eval(const ss_system *s, const int *mode, const double *y, ext *e, int derivs) {
  motor_torques(s, y, e->Tm);
  free_forces(s, y, e->Tm, e->F);
  double num = 0, den = s->mass;
  for (int c = 0; c < s->nc; c++) {
    const ss_sys_contact *sc = &s->contact[c];
    int j = sc->dof;
    e->dMz[c] = e->dMv[c] = 0;
    e->stuck[c] = is_stuck(s, c, mode[c]);
    if (e->stuck[c]) {
      if (s->moving) {
        num += e->F[j] / (sc->g * sc->p.r);
        den += s->M[j] * s->rhat[j] / (sc->g * sc->p.r);
      }
    } else {
      e->Mt[c] = slide_torque(s, c, mode[c], y, derivs ? &e->dMz[c] : NULL,
                              derivs ? &e->dMv[c] : NULL);
      if (s->moving) num += e->Mt[c] / sc->p.r;
    }
  }
  e->a = 0;
  e->den = den;
  e->v = s->moving ? y[s->i_v] : s->v0;
  if (s->moving) e->a = (num - resistance(s, e->v, NULL)) / den;
  for (int c = 0; c < s->nc; c++) {
    if (!e->stuck[c]) continue;
    const ss_sys_contact *sc = &s->contact[c];
    int j = sc->dof;
    e->Mt[c] = s->moving ? (e->F[j] - s->M[j] * s->rhat[j] * e->a) / sc->g : e->F[j] / sc->g;
  }
}

/* Controller k's measured slip (the largest of its motors' z / rhat) less
 * the set point, *jarg the coordinate it is measured on. */
static double ctl_error(const ss_system *s, const struct ss_sys_ctl *k, const double *y,
                        int *jarg) {
  double best = -INFINITY;
  for (int i = 0; i < k->nm; i++) {
    int j = s->motor[k->motor[i]].dof;
    double sm = y[s->n + j] / s->rhat[j];
    if (sm > best) best = sm, *jarg = j;
  }
  return best - k->sref;
}

/* Its demand: the mean of its motors' lines M0 + Km g z. */
static double ctl_demand(const ss_system *s, const struct ss_sys_ctl *k, const double *y) {
  double T = 0;
  for (int i = 0; i < k->nm; i++) {
    const ss_sys_motor *mo = &s->motor[k->motor[i]];
    T += mo->M0 + mo->Km * mo->g * y[s->n + mo->dof];
  }
  return T / k->nm;
}

/* The energy integrals' rates at y (the motors' work, the friction's, the
 * slip's, the dampers'), from the motors' torques Tm and the contacts'
 * friction torques Mt. */
static void energy_rates(const ss_system *s, const double *y, const double *Tm,
                         const double *Mt, double *ydot) {
  int n = s->n;
  const double *z = y + n;
  double wm = 0, wf = 0, ds = 0, wd = 0;
  for (int m = 0; m < s->nm; m++) {
    const ss_sys_motor *mo = &s->motor[m];
    wm += Tm[m] * mo->g * abs_rate(s, mo->dof, y);
  }
  for (int c = 0; c < s->nc; c++) {
    const ss_sys_contact *sc = &s->contact[c];
    wf += Mt[c] * sc->g * abs_rate(s, sc->dof, y);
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

static void ext_rhs(const ss_system *s, const int *mode, const double *y, double *ydot) {
  int n = s->n;
  const double *z = y + n;
  ext e;
  ext_eval(s, mode, y, &e, 0);
  for (int j = 0; j < n; j++) {
    ydot[j] = z[j];
    int c = s->contact_of[j];
    if (c >= 0 && e.stuck[c]) {
      ydot[n + j] = 0;
      continue;
    }
    double f = e.F[j];
    if (c >= 0) f -= s->contact[c].g * e.Mt[c];
    ydot[n + j] = f * s->Minv[j] - (s->moving ? s->rhat[j] * e.a : 0);
  }
  energy_rates(s, y, e.Tm, e.Mt, ydot);
  if (s->moving) {
    ydot[s->i_wr] = resistance(s, e.v, NULL) * e.v;
    ydot[s->i_v] = e.a;
  }
  for (int k = 0; k < s->nctl; k++) {
    const struct ss_sys_ctl *K = &s->ctl[k];
    int j = s->motor[K->motor[0]].dof;
    double er = ctl_error(s, K, y, &j), R = K->kp * er + K->ki * y[K->i_xi];
    ydot[K->i_ma] = (ctl_demand(s, K, y) - (R > 0 ? R : 0) - y[K->i_ma]) / K->Ta;
    ydot[K->i_xi] = R > 0 || er > 0 ? er : 0;
  }
}

/* The dampers' work integral's row of the Jacobian: d/dz of sum z D z. */
static void damper_work_jac(const ss_system *s, const double *y, double *J) {
  int n = s->n, ny = s->ny;
  const double *z = y + n;
  if (s->i_wd < 0) return;
  for (int j = 0; j < n; j++)
    for (int q = s->nzr[j]; q < s->nzr[j + 1]; q++) {
      int k = s->nzc[q];
      J[s->i_wd * ny + n + j] += s->nzd[q] * z[k];
      J[s->i_wd * ny + n + k] += z[j] * s->nzd[q];
    }
}

static void ext_jac(const ss_system *s, const int *mode, const double *y, double *J) {
  int n = s->n, ny = s->ny;
  memset(J, 0, sizeof(double) * (size_t)(ny * ny));
  ext e;
  ext_eval(s, mode, y, &e, 1);
  double ga[SS_SYS_NY_MAX] = {0}, dR = 0, R = 0; /* the acceleration's gradient */
  if (s->moving) {
    for (int c = 0; c < s->nc; c++) {
      const ss_sys_contact *sc = &s->contact[c];
      double w = 1 / (sc->p.r * e.den);
      if (e.stuck[c]) free_grad(s, sc->dof, w / sc->g, ga);
      else ga[n + sc->dof] += e.dMz[c] * w, ga[s->i_v] += e.dMv[c] * w;
    }
    R = resistance(s, e.v, &dR);
    ga[s->i_v] -= dR / e.den;
  }
  for (int j = 0; j < n; j++) {
    J[j * ny + n + j] = 1;
    int c = s->contact_of[j];
    if (c >= 0 && e.stuck[c]) continue;
    double *row = &J[(n + j) * ny];
    free_grad(s, j, s->Minv[j], row);
    if (c >= 0) {
      double gc = s->contact[c].g;
      row[n + j] -= gc * e.dMz[c] * s->Minv[j];
      if (s->moving) row[s->i_v] -= gc * e.dMv[c] * s->Minv[j];
    }
    if (s->moving)
      for (int i = 0; i < ny; i++) row[i] -= s->rhat[j] * ga[i];
  }
  double *rwm = &J[s->i_wm * ny], *rwf = &J[s->i_wf * ny], *rds = &J[s->i_ds * ny];
  for (int m = 0; m < s->nm; m++) {
    const ss_sys_motor *mo = &s->motor[m];
    motor_grad(s, m, mo->g * abs_rate(s, mo->dof, y), rwm);
    rwm[n + mo->dof] += e.Tm[m] * mo->g;
    if (s->moving) rwm[s->i_v] += e.Tm[m] * mo->g * s->rhat[mo->dof];
  }
  double g[SS_SYS_NY_MAX];
  for (int c = 0; c < s->nc; c++) {
    const ss_sys_contact *sc = &s->contact[c];
    int j = sc->dof;
    memset(g, 0, sizeof(double) * (size_t)ny);
    if (e.stuck[c]) {
      free_grad(s, j, 1 / sc->g, g);
      if (s->moving)
        for (int i = 0; i < ny; i++) g[i] -= s->M[j] * s->rhat[j] / sc->g * ga[i];
    } else {
      g[n + j] = e.dMz[c];
      if (s->moving) g[s->i_v] = e.dMv[c];
    }
    double w = sc->g * abs_rate(s, j, y), sr = ss_system_slip(s, c, y) / sc->p.r;
    for (int i = 0; i < ny; i++) rwf[i] += g[i] * w, rds[i] += g[i] * sr;
    rwf[n + j] += e.Mt[c] * sc->g;
    if (s->moving) rwf[s->i_v] += e.Mt[c] * sc->g * s->rhat[j];
    rds[n + j] += e.Mt[c] * sc->g;
  }
  damper_work_jac(s, y, J);
  if (s->moving) {
    J[s->i_wr * ny + s->i_v] = dR * e.v + R;
    memcpy(&J[s->i_v * ny], ga, sizeof(double) * (size_t)ny);
  }
  for (int k = 0; k < s->nctl; k++) {
    const struct ss_sys_ctl *K = &s->ctl[k];
    int jm = s->motor[K->motor[0]].dof;
    double er = ctl_error(s, K, y, &jm), Rc = K->kp * er + K->ki * y[K->i_xi];
    int cut = Rc > 0, active = cut || er > 0;
    double *rma = &J[K->i_ma * ny], *rxi = &J[K->i_xi * ny];
    for (int i = 0; i < K->nm; i++) {
      const ss_sys_motor *mo = &s->motor[K->motor[i]];
      rma[n + mo->dof] += mo->Km * mo->g / (K->nm * K->Ta);
    }
    if (cut) {
      rma[n + jm] -= K->kp / s->rhat[jm] / K->Ta;
      rma[K->i_xi] -= K->ki / K->Ta;
    }
    rma[K->i_ma] -= 1 / K->Ta;
    if (active) rxi[n + jm] = 1 / s->rhat[jm];
  }
}

void ss_system_start_extras(const ss_system *s, double *y) {
  if (s->paper) return;
  if (s->moving) y[s->i_v] = s->v0, y[s->i_wr] = 0;
  for (int k = 0; k < s->nctl; k++) {
    y[s->ctl[k].i_ma] = ctl_demand(s, &s->ctl[k], y);
    y[s->ctl[k].i_xi] = 0;
  }
}

double ss_system_needed_in(const ss_system *s, int c, const int *mode, const double *y,
                           double *grad) {
  if (!s->moving) return ss_system_needed(s, c, y, grad);
  if (grad)
    for (int i = 0; i < 2 * s->n; i++) grad[i] = NAN; /* not at a moving speed: system.h */
  int md[SS_DRIVE_CONTACTS_MAX];
  memcpy(md, mode, sizeof(int) * (size_t)s->nc);
  md[c] = SS_STUCK;
  ext e;
  ext_eval(s, md, y, &e, 0);
  return e.Mt[c];
}

double ss_system_torques(const ss_system *s, const int *mode, const double *y, double *Mt,
                         double *accel) {
  double F = 0, t[SS_DRIVE_CONTACTS_MAX], a = 0;
  if (s->paper) {
    for (int c = 0; c < s->nc; c++) t[c] = ss_friction_torque(&s->contact[0].p, c, mode[c], y);
  } else {
    ext e;
    ext_eval(s, mode, y, &e, 0);
    memcpy(t, e.Mt, sizeof(double) * (size_t)s->nc);
    a = e.a;
  }
  for (int c = 0; c < s->nc; c++) {
    F += t[c] / s->contact[c].p.r;
    if (Mt) Mt[c] = t[c];
  }
  if (accel) *accel = a;
  return F;
}

/* The paper's drive and an extended system take their own equations
 * (paper_fn, ext_fn) for out; 0: neither, the general system's follow. */
typedef void (*paper_fn)(const ss_params *p, const int *mode, const double *y, double *out);
typedef void (*ext_fn)(const ss_system *s, const int *mode, const double *y, double *out);
static int special_eqs(const ss_system *s, const int *mode, const double *y, double *out,
                       paper_fn pf, ext_fn ef) {
  if (s->paper) pf(&s->contact[0].p, mode, y, out);
  else if (extended(s)) ef(s, mode, y, out);
  else return 0;
  return 1;
}

void ss_system_rhs(const ss_system *s, const int *mode, const double *y, double *ydot) {
  if (special_eqs(s, mode, y, ydot, ss_rhs, ext_rhs)) return;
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
  energy_rates(s, y, Tm, Mt, ydot);
}

/* The gradient of motor m's torque (the rates' entries of g, 2 n long, added). */
static void motor_grad(const ss_system *s, int m, double scale, double *g) {
  const ss_sys_motor *mo = &s->motor[m];
  if (s->nctl && s->ctl_of[m] >= 0) {
    g[s->ctl[s->ctl_of[m]].i_ma] += scale;
    return;
  }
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
  if (special_eqs(s, mode, y, J, ss_jac, ext_jac)) return;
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
  damper_work_jac(s, y, J);
}

double ss_system_kinetic(const ss_system *s, const double *y) {
  if (s->paper) return ss_kinetic_energy(&s->contact[0].p, y);
  double e = 0;
  for (int j = 0; j < s->n; j++) {
    double w = abs_rate(s, j, y);
    e += 0.5 * s->M[j] * w * w;
  }
  if (s->moving) e += 0.5 * s->mass * y[s->i_v] * y[s->i_v];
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

/* The system's parameter of one reference of d (SS_EINVAL: none). */
static int par_of_ref(const ss_system *s, const ss_drive *d, const ss_drive_ref *r,
                      const char *name, ss_sys_par *q, ss_error *err) {
  const ss_drive_key *k = ss_drive_ref_key(d, r);
  const char *key = k ? k->key : "";
  *q = (ss_sys_par){.kind = -1, .index = r->index};
  if (r->kind == SS_DE_SHAFT || r->kind == SS_DE_GEAR) {
    int nl = 0;
    for (int i = 0; i < r->index; i++) nl += !d->link[i].rigid;
    if (!d->link[r->index].rigid && (strcmp(key, "k") == 0 || strcmp(key, "c") == 0))
      *q = (ss_sys_par){key[0] == 'k' ? SS_SP_LINK_K : SS_SP_LINK_C, nl, 0, NULL};
  } else if (r->kind == SS_DE_MOTOR) {
    q->kind = strcmp(key, "M0") == 0 ? SS_SP_MOTOR_M0 : SS_SP_MOTOR_KM;
  } else if (r->kind == SS_DE_CONTACT && strcmp(key, "load") == 0) {
    q->kind = SS_SP_LOAD;
  } else if (r->kind == SS_DE_CONTACT && strcmp(key, "r") != 0) {
    int nlaw;
    const ss_drive_key *lk = ss_drive_law_keys(d->contact[r->index].law, &nlaw);
    if (lk && k >= lk && k < lk + nlaw) *q = (ss_sys_par){SS_SP_LAW, r->index, (int)(k - lk), NULL};
  }
  if (q->kind < 0)
    return ss_error_set(err, SS_EINVAL, "%s (%s.%s): the equations give no derivative in it "
                        "(accepted: links' k and c, motors' M0 and Km, contacts' loads and law "
                        "parameters)", name, ss_drive_ref_element(d, r), key);
  return ss_system_par_check(s, q, err);
}

int ss_system_par_of(const ss_system *s, const ss_drive *d, const char *name, ss_sys_par *q,
                     int max, int *n, ss_error *err) {
  ss_drive_ref refs[SS_DRIVE_ALIAS_TARGETS];
  int nr = 1, a = -1;
  for (int i = 0; i < d->n_aliases && a < 0; i++)
    if (strcmp(d->alias[i].name, name) == 0) a = i;
  if (a >= 0) {
    nr = d->alias[a].n;
    memcpy(refs, d->alias[a].ref, sizeof refs[0] * (size_t)nr);
  } else {
    int rc = ss_drive_find(d, name, &refs[0], err);
    if (rc) return rc;
  }
  *n = 0;
  if (nr > max)
    return ss_error_set(err, SS_EINVAL, "%s sets %d elements: at most %d derivatives", name, nr,
                        max);
  for (int i = 0; i < nr; i++) {
    int rc = par_of_ref(s, d, &refs[i], name, &q[i], err);
    if (rc) return rc;
  }
  *n = nr;
  return SS_OK;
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
