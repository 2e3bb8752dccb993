/* The paper's drive as a description (stickslip/drive.h): the three masses,
 * the axle and the geared motor shaft, the two contacts and the motor of the
 * parameter table (model.h), named as share/drives/paper.drive names them,
 * with the same aliases.  Until the simulation runs on descriptions, this is
 * how `drive show` sees the session's drive. */
#include <stdio.h>
#include <string.h>

#include "stickslip/drive.h"
#include "stickslip/model.h"

static void name(char *dst, const char *src) { snprintf(dst, SS_DRIVE_NAME_MAX, "%s", src); }

static void alias(ss_drive *d, const char *nm, int kind, int idx0, int idx1, int key) {
  ss_drive_alias *a = &d->alias[d->n_aliases++];
  name(a->name, nm);
  a->n = idx1 < 0 ? 1 : 2;
  a->ref[0] = (ss_drive_ref){kind, idx0, key};
  a->ref[1] = (ss_drive_ref){kind, idx1 < 0 ? 0 : idx1, key};
}

void ss_drive_from_params(const ss_params *p, ss_drive *d) {
  memset(d, 0, sizeof *d);
  name(d->name, "paper");
  snprintf(d->title, sizeof d->title, "The paper's drive: two wheels, axle, geared motor");
  const char *in[] = {"wheel1", "wheel2", "rotor"};
  const double J[] = {p->I, p->Ip, p->Ir};
  for (int i = 0; i < 3; i++) {
    name(d->inertia[i].name, in[i]);
    d->inertia[i].J = J[i];
  }
  d->n_inertias = 3;
  d->link[0] = (ss_drive_link){.kind = SS_DE_SHAFT, .a = 0, .b = 1, .ratio = 1, .k = p->k1, .c = p->c1};
  name(d->link[0].name, "axle");
  d->link[1] = (ss_drive_link){.kind = SS_DE_GEAR, .a = 2, .b = 1, .ratio = p->u, .k = p->kr, .c = p->cr};
  name(d->link[1].name, "motorshaft");
  d->n_links = 2;
  for (int w = 0; w < 2; w++) {
    ss_drive_contact *c = &d->contact[w];
    name(c->name, w ? "wheel2c" : "wheel1c");
    c->node = w;
    c->r = p->r;
    c->load = p->Q;
    c->law = (int)p->law;
    if (c->law == SS_DLAW_PAPER) {
      const double v[] = {p->tau0, p->a, p->b, p->c, p->alpha, p->beta, p->delta};
      memcpy(c->par, v, sizeof v);
    } else if (c->law == SS_DLAW_POLACH) {
      const double v[] = {p->pol_mu0, p->pol_A, p->pol_B, p->pol_kA,
                          p->pol_kS,  p->pol_C, p->pol_a, p->pol_b};
      memcpy(c->par, v, sizeof v);
    } else {
      snprintf(c->table, sizeof c->table, "%s", p->table.file);
    }
  }
  d->n_contacts = 2;
  d->motor[0] = (ss_drive_motor){.node = 2, .M0 = p->M0, .Km = p->Km, .converter = -1};
  name(d->motor[0].name, "motor");
  d->n_motors = 1;
  d->vehicle = (ss_drive_vehicle){.v = p->v};
  alias(d, "I", SS_DE_INERTIA, 0, -1, 0);
  alias(d, "Ip", SS_DE_INERTIA, 1, -1, 0);
  alias(d, "Ir", SS_DE_INERTIA, 2, -1, 0);
  alias(d, "k1", SS_DE_SHAFT, 0, -1, 0);
  alias(d, "c1", SS_DE_SHAFT, 0, -1, 1);
  alias(d, "kr", SS_DE_GEAR, 1, -1, 0);
  alias(d, "cr", SS_DE_GEAR, 1, -1, 1);
  alias(d, "u", SS_DE_GEAR, 1, -1, 2);
  alias(d, "M0", SS_DE_MOTOR, 0, -1, 0);
  alias(d, "Km", SS_DE_MOTOR, 0, -1, 1);
  alias(d, "Q", SS_DE_CONTACT, 0, 1, 1);
  alias(d, "r", SS_DE_CONTACT, 0, 1, 0);
  alias(d, "v", SS_DE_VEHICLE, 0, -1, 0);
}
