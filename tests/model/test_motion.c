/* The vehicle's motion, converters shared by several motors and the slip
 * controller per converter on drive descriptions (stickslip/system.h):
 * every Jacobian entry against central finite differences of the
 * right-hand side (moving vehicle, stuck contacts coupled through the
 * acceleration, Polach's law read at the current speed, the controllers'
 * rows); the power balance with the vehicle's kinetic energy and the
 * resistance's work as an identity of the right-hand side; a converter's
 * shared demand; the paper's controller (model_eom.c, written
 * independently) against the description's controller on paper.drive; the
 * refusals and the constant-speed drive; 8 wheelsets and 32 inertias. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip/system.h"

static unsigned long long rs = 0x2545f4914f6cdd1dull;
static double urand(double lo, double hi) {
  rs ^= rs << 13, rs ^= rs >> 7, rs ^= rs << 17;
  return lo + (hi - lo) * ((double)(rs >> 11) / 9007199254740992.0);
}

static int parse_file(const char *dir, const char *name, ss_drive *d) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  char *text = check_slurp(path);
  CHECK(text != NULL, "cannot read %s", path);
  if (!text) return -1;
  ss_error e = {0};
  int rc = ss_drive_parse(d, text, name, &e);
  free(text);
  CHECK(rc == SS_OK, "%s: %s", name, e.msg);
  return rc;
}

/* A random state of s with contact c in mode[c] (stuck: zero slip), the
 * speed in [1, 30] m/s, the controllers' torques and integrals. */
static void random_state(const ss_system *s, int trial, int *mode, double *y) {
  memset(y, 0, sizeof(double) * SS_SYS_NY_MAX);
  for (int j = 0; j < s->n; j++) y[j] = urand(-1e-2, 1e-2), y[s->n + j] = urand(-1, 1);
  for (int c = 0; c < s->nc; c++) {
    mode[c] = (trial + c) % 3 - 1;
    if (!s->contact[c].modes && mode[c] == SS_STUCK) mode[c] = SS_FORWARD;
    int j = s->contact[c].dof;
    if (mode[c] == SS_STUCK) y[s->n + j] = 0;
    else y[s->n + j] = mode[c] * urand(0.05, 1) / (s->contact[c].p.r * s->contact[c].g);
  }
  if (s->moving) y[s->i_v] = urand(1, 30);
  for (int k = 0; k < s->nctl; k++) {
    y[s->ctl[k].i_ma] = urand(5000, 20000);
    y[s->ctl[k].i_xi] = urand(-0.01, 0.01);
  }
}

/* The analytic Jacobian against central differences, and the power
 * balance d(Ekin + Eel)/dt = P_motors - P_slip - P_dampers - P_resistance,
 * at 60 random states and modes. */
static void jac_and_power(const char *name, const ss_system *s) {
  int ny = s->ny;
  double worst = 0, worst_p = 0;
  double *J = malloc(sizeof *J * (size_t)(ny * ny));
  for (int trial = 0; trial < 60; trial++) {
    double y[SS_SYS_NY_MAX], f[SS_SYS_NY_MAX], fp[SS_SYS_NY_MAX], fm[SS_SYS_NY_MAX];
    int mode[SS_DRIVE_CONTACTS_MAX];
    random_state(s, trial, mode, y);
    ss_system_rhs(s, mode, y, f);
    ss_system_jac(s, mode, y, J);
    for (int k = 0; k < ny; k++) {
      double h = 1e-6 * (fabs(y[k]) + 1e-3), x = y[k];
      y[k] = x + h;
      ss_system_rhs(s, mode, y, fp);
      y[k] = x - h;
      ss_system_rhs(s, mode, y, fm);
      y[k] = x;
      for (int i = 0; i < ny; i++) {
        double fd = (fp[i] - fm[i]) / (2 * h), a = J[i * ny + k];
        double noise = 1e-13 * (fabs(fp[i]) + fabs(fm[i])) / h + 1e-12;
        double err = fabs(a - fd) / (fabs(fd) + noise);
        if (err > worst) worst = err;
        CHECK(fabs(a - fd) <= 1e-6 * fabs(fd) + noise, "%s trial %d: J[%d][%d] = %.10g, "
              "difference %.10g", name, trial, i, k, a, fd);
      }
    }
    double v = ss_system_speed(s, y), a = s->moving ? f[s->i_v] : 0, dE = 0;
    for (int j = 0; j < s->n; j++) {
      double w = s->moving ? s->rhat[j] * v + y[s->n + j] : s->rho[j] + y[s->n + j];
      dE += s->M[j] * w * (f[s->n + j] + (s->moving ? s->rhat[j] * a : 0));
    }
    for (int j = 0; j < s->n; j++)
      for (int k = 0; k < s->n; k++) dE += y[j] * s->K[j * SS_SYS_MAX + k] * y[s->n + k];
    if (s->moving) dE += s->mass * v * a;
    double P = f[s->i_wm] - f[s->i_ds] - (s->i_wd >= 0 ? f[s->i_wd] : 0) -
               (s->moving ? f[s->i_wr] : f[s->i_wf] - f[s->i_ds]);
    double scale = fabs(f[s->i_wm]) + fabs(f[s->i_wf]) + 1;
    double bal = fabs(dE - P) / scale;
    if (bal > worst_p) worst_p = bal;
    CHECK(bal < 1e-10, "%s: power balance %.12g against %.12g", name, dE, P);
    /* the torques the evaluation reports are those it integrates */
    double Mt[SS_DRIVE_CONTACTS_MAX], acc;
    ss_system_torques(s, mode, y, Mt, &acc);
    CHECK(!s->moving || fabs(acc - f[s->i_v]) <= 1e-14 * (fabs(acc) + 1), "%s: a %.12g, v' %.12g",
          name, acc, f[s->i_v]);
    for (int c = 0; c < s->nc; c++)
      if (mode[c] == SS_STUCK) {
        CHECK(f[s->n + s->contact[c].dof] == 0, "%s: a stuck contact's rate moves", name);
        double Mn = ss_system_needed_in(s, c, mode, y, NULL);
        CHECK(fabs(Mn - Mt[c]) <= 1e-12 * (fabs(Mt[c]) + 1), "%s: needed %.12g, torque %.12g",
              name, Mn, Mt[c]);
      }
  }
  free(J);
  printf("%s: %d states (%d coordinates, %d controller%s%s), worst Jacobian error %.2e, "
         "worst power balance %.2e\n", name, ny, s->n, s->nctl, s->nctl == 1 ? "" : "s",
         s->moving ? ", moving" : "", worst, worst_p);
}

static void shipped(const char *dir, const char *name, const ss_params *ctl) {
  ss_drive d;
  if (parse_file(dir, name, &d)) return;
  ss_system s;
  ss_error e = {0};
  int rc = ss_system_build_ctl(&d, SS_FRICTION_EXACT, 1e-4, ctl, &s, &e);
  CHECK(rc == SS_OK, "%s: %s", name, e.msg);
  if (!rc) jac_and_power(name, &s);
}

/* A moving vehicle on Polach's law (its creepage s / v read at the current
 * speed), a rigid gear, a damper and a motor of its own under the table's
 * control = slip. */
static const char *polach_moving =
    "drive pm\n"
    "inertia gearw J = 5 kg m^2\n"
    "inertia wheel J = 100 kg m^2\n"
    "inertia wheelb J = 110 kg m^2\n"
    "inertia rotor J = 10 kg m^2\n"
    "gear g1 gearw -- wheel ratio = 2 rigid\n"
    "gear mesh rotor -- gearw ratio = 1.5 k = 1 MNm/rad c = 30 Nms/rad\n"
    "shaft axle wheel -- wheelb k = 5 MNm/rad c = 200 Nms/rad\n"
    "motor m on rotor M0 = 2000 Nm Km = -500 Nms/rad\n"
    "contact c on wheel r = 0.5 m load = 80 kN law = polach wet\n"
    "contact cb on wheelb r = 0.5 m load = 80 kN law = paper\n"
    "vehicle motion = moving v = 3 m/s mass = 16 t A = 1 kN B = 20 Ns/m C = 5 Ns^2/m^2 "
    "grade = -3 permille\n";

static void polach(void) {
  ss_drive d;
  ss_error e = {0};
  CHECK(ss_drive_parse(&d, polach_moving, "pm", &e) == SS_OK, "%s", e.msg);
  ss_params ctl;
  ss_params_default(&ctl);
  ctl.control = SS_CONTROL_SLIP;
  ss_system s;
  int rc = ss_system_build_ctl(&d, SS_FRICTION_EXACT, 1e-4, &ctl, &s, &e);
  CHECK(rc == SS_OK && s.nctl == 1 && s.ctl[0].conv == -1 && s.contact[0].vdep, "%s", e.msg);
  if (!rc) jac_and_power("polach, moving, controlled", &s);
  /* the law at the current speed: at v the contact's torque is the law's
   * with p.v = v (Polach's creepage) */
  double y[SS_SYS_NY_MAX];
  int mode[SS_DRIVE_CONTACTS_MAX];
  random_state(&s, 1, mode, y);
  mode[0] = SS_FORWARD;
  y[s.n + s.contact[0].dof] = 0.02 / (s.contact[0].p.r * s.contact[0].g);
  y[s.i_v] = 12.5;
  double Mt[SS_DRIVE_CONTACTS_MAX];
  ss_system_torques(&s, mode, y, Mt, NULL);
  ss_params q = s.contact[0].p;
  q.v = 12.5;
  CHECK_REL(Mt[0], ss_friction_sliding(&q, SS_FORWARD, 0.02 / q.r, NULL), 1e-15);
}

/* One converter, two motors: each gives the mean of the two lines. */
static void shared(const char *dir) {
  ss_drive d;
  if (parse_file(dir, "bogie.drive", &d)) return;
  ss_system s;
  ss_error e = {0};
  CHECK(ss_system_build(&d, SS_FRICTION_EXACT, 1e-4, &s, &e) == SS_OK, "%s", e.msg);
  CHECK(s.nm == 2 && s.n_in_converter[0] == 2 && s.nctl == 0, "%d motors", s.nm);
  double y[SS_SYS_NY_MAX] = {0};
  y[s.n + s.motor[0].dof] = 0.7, y[s.n + s.motor[1].dof] = -0.3;
  double line0 = 15300 - 10000 * 0.7, line1 = 15300 + 10000 * 0.3;
  CHECK_REL(ss_system_motor_torque(&s, 0, y), (line0 + line1) / 2, 1e-15);
  CHECK_REL(ss_system_motor_torque(&s, 1, y), (line0 + line1) / 2, 1e-15);
  /* with its controller: both give its actuator's torque */
  ss_params ctl;
  ss_params_default(&ctl);
  ctl.control = SS_CONTROL_SLIP;
  CHECK(ss_system_build_ctl(&d, SS_FRICTION_EXACT, 1e-4, &ctl, &s, &e) == SS_OK, "%s", e.msg);
  CHECK(s.nctl == 1 && s.ctl[0].nm == 2 && s.ny == 15 + 2, "%d controllers, %d states", s.nctl,
        s.ny);
  ss_system_start_extras(&s, y);
  CHECK_REL(y[s.ctl[0].i_ma], (line0 + line1) / 2, 1e-15);
  y[s.ctl[0].i_ma] = 9000;
  CHECK(ss_system_motor_torque(&s, 0, y) == 9000 && ss_system_motor_torque(&s, 1, y) == 9000,
        "the controller's torque");
  /* the measured slip: the larger rotor slip z / rhat (rotor 0 here) */
  double f[SS_SYS_NY_MAX];
  int mode[4] = {1, 1, 1, 1};
  y[s.ctl[0].i_xi] = 0;
  ss_system_rhs(&s, mode, y, f);
  double sm = 0.7 / s.rhat[s.motor[0].dof];
  CHECK_REL(f[s.ctl[0].i_xi], sm - ctl.ctl_sref, 1e-14);
  CHECK_REL(sm, 0.7 * 0.625 / 3.65, 1e-14);
}

/* The paper's controller (ss_rhs, ss_jac with control slip) against the
 * description's on paper.drive with the table's control = slip: the same
 * layout (th z WM WF DS MA XI), the same numbers to rounding. */
static void paper_controller(const char *dir) {
  ss_drive d;
  if (parse_file(dir, "paper.drive", &d)) return;
  ss_params p;
  ss_params_default(&p);
  p.control = SS_CONTROL_SLIP;
  ss_system s;
  ss_error e = {0};
  CHECK(ss_system_build_ctl(&d, SS_FRICTION_EXACT, 1e-4, &p, &s, &e) == SS_OK, "%s", e.msg);
  CHECK(s.nctl == 1 && s.ctl[0].i_ma == SS_MA && s.ctl[0].i_xi == SS_XI && s.ny == SS_NY,
        "layout: MA at %d, XI at %d, %d states", s.ctl[0].i_ma, s.ctl[0].i_xi, s.ny);
  double worst = 0;
  for (int trial = 0; trial < 300; trial++) {
    double y[SS_SYS_NY_MAX] = {0}, f1[SS_NY], f2[SS_SYS_NY_MAX], J1[SS_NY * SS_NY],
           J2[SS_NY * SS_NY];
    int mode[2] = {trial % 3 - 1, (trial / 3) % 3 - 1};
    for (int i = 0; i < 3; i++) y[SS_TH1 + i] = urand(-1e-2, 1e-2), y[SS_Z1 + i] = urand(-1, 1);
    for (int w = 0; w < 2; w++)
      if (mode[w] == SS_STUCK) y[SS_Z1 + w] = 0;
    y[SS_MA] = urand(5000, 20000), y[SS_XI] = urand(-0.01, 0.01);
    ss_rhs(&p, mode, y, f1);
    ss_system_rhs(&s, mode, y, f2);
    ss_jac(&p, mode, y, J1);
    ss_system_jac(&s, mode, y, J2);
    for (int i = 0; i < SS_NY; i++) {
      double sc = fabs(f1[i]) + 1e-9;
      worst = fmax(worst, fabs(f1[i] - f2[i]) / sc);
      CHECK(fabs(f1[i] - f2[i]) <= 1e-12 * sc, "trial %d: f[%d] %.15g, paper's %.15g", trial, i,
            f2[i], f1[i]);
      for (int k = 0; k < SS_NY; k++)
        CHECK(fabs(J1[i * SS_NY + k] - J2[i * SS_NY + k]) <= 1e-12 * (fabs(J1[i * SS_NY + k]) + 1e-9),
              "trial %d: J[%d][%d] %.15g, paper's %.15g", trial, i, k, J2[i * SS_NY + k],
              J1[i * SS_NY + k]);
    }
  }
  printf("paper.drive with control slip: the paper's controller to %.2e\n", worst);
}

/* What needs a constant speed says so, and offers it. */
static void refusals(const char *dir) {
  ss_drive d;
  if (parse_file(dir, "bogie-runup.drive", &d)) return;
  ss_system s;
  ss_error e = {0};
  CHECK(ss_system_build(&d, SS_FRICTION_EXACT, 1e-4, &s, &e) == SS_OK, "%s", e.msg);
  CHECK(s.moving && s.i_wr == 15 && s.i_v == 16 && s.ny == 17, "bogie-runup: %d states", s.ny);
  CHECK(ss_system_need_constant(&s, "equilibria", &e) == SS_EINVAL &&
        strstr(e.msg, "equilibria need a constant vehicle speed") &&
        strstr(e.msg, "set vehicle.moving 0"), "%s", e.msg);
  CHECK(ss_drive_set(&d, "vehicle.moving", 0.5, &e) == SS_EINVAL && strstr(e.msg, "accepted 0"),
        "%s", e.msg);
  CHECK(ss_drive_set(&d, "vehicle.moving", 0, &e) == SS_OK, "%s", e.msg);
  CHECK(ss_system_build(&d, SS_FRICTION_EXACT, 1e-4, &s, &e) == SS_OK && !s.moving &&
        s.ny == 15 && ss_system_need_constant(&s, "equilibria", &e) == SS_OK, "%s", e.msg);
  /* written and read back: the vehicle's mass and resistance are kept */
  ss_sbuf b = {0};
  ss_drive_write(&d, &b);
  ss_drive d2;
  CHECK(ss_drive_parse(&d2, b.b, "written", &e) == SS_OK, "%s", e.msg);
  CHECK(d2.vehicle.moving == 0 && d2.vehicle.mass == 33400 && d2.vehicle.C == 6, "mass %g",
        d2.vehicle.mass);
  ss_sb_free(&b);
  if (parse_file(dir, "bogie.drive", &d)) return;
  CHECK(ss_drive_set(&d, "vehicle.moving", 1, &e) == SS_EINVAL && strstr(e.msg, "mass"), "%s",
        e.msg);
  CHECK(ss_drive_set(&d, "vehicle.mass", 33.4e3, &e) == SS_OK, "%s", e.msg);
  CHECK(ss_drive_set(&d, "vehicle.moving", 1, &e) == SS_OK, "%s", e.msg);
  /* the controller's states are in no steady state either */
  ss_params ctl;
  ss_params_default(&ctl);
  ctl.control = SS_CONTROL_SLIP;
  CHECK(ss_drive_set(&d, "vehicle.moving", 0, &e) == SS_OK, "%s", e.msg);
  CHECK(ss_system_build_ctl(&d, SS_FRICTION_EXACT, 1e-4, &ctl, &s, &e) == SS_OK, "%s", e.msg);
  CHECK(ss_system_need_constant(&s, "cycles", &e) == SS_EINVAL && strstr(e.msg, "control"),
        "%s", e.msg);
  /* a contact that does not roll with the vehicle */
  const char *framed = "inertia w J = 100 kg m^2\nshaft s w -- frame k = 1e5 Nm/rad\n"
                       "contact c on w r = 0.5 m load = 10 kN law = paper\n"
                       "vehicle motion = moving v = 1 m/s mass = 1 t\n";
  CHECK(ss_drive_parse(&d, framed, "framed", &e) == SS_OK, "%s", e.msg);
  CHECK(ss_system_build(&d, SS_FRICTION_EXACT, 1e-4, &s, &e) == SS_EINVAL &&
        strstr(e.msg, "does not roll with the vehicle"), "%s", e.msg);
  /* the file's word is motion = moving */
  const char *key = "inertia w J = 100 kg m^2\ncontact c on w r = 0.5 m load = 10 kN law = paper\n"
                    "vehicle moving = 1 v = 1 m/s mass = 1 t\n";
  CHECK(ss_drive_parse(&d, key, "key", &e) == SS_EINVAL && strstr(e.msg, "key:3:9:"), "%s",
        e.msg);
}

/* 8 wheelsets of four inertias (wheels, rotor, a hollow shaft): 32
 * inertias, 16 contacts, 8 motors on 4 converters with slip control, the
 * vehicle moving. */
static void big(void) {
  ss_sbuf b = {0};
  ss_sb_printf(&b, "drive big8\n");
  for (int w = 1; w <= 8; w++) {
    ss_sb_printf(&b, "inertia w%d_a J = 185 kg m^2\ninertia w%d_b J = 210 kg m^2\n"
                 "inertia w%d_h J = 20 kg m^2\ninertia w%d_r J = 55 kg m^2\n", w, w, w, w);
    ss_sb_printf(&b, "shaft w%d_axle w%d_a -- w%d_b k = 7.63e6 Nm/rad c = 300 Nms/rad\n"
                 "shaft w%d_hollow w%d_h -- w%d_b k = 2e6 Nm/rad c = 100 Nms/rad\n"
                 "gear w%d_gear w%d_r -- w%d_h ratio = 3.65 k = 3.4e5 Nm/rad\n", w, w, w, w, w,
                 w, w, w, w);
    ss_sb_printf(&b, "contact w%d_c1 on w%d_a r = 0.625 m load = 82 kN law = paper\n"
                 "contact w%d_c2 on w%d_b r = 0.625 m load = 82 kN law = %s\n", w, w, w, w,
                 w % 2 ? "paper" : "polach wet");
    ss_sb_printf(&b, "motor w%d_m on w%d_r M0 = 15300 Nm Km = -10000 Nms/rad converter = cv%d\n",
                 w, w, (w + 1) / 2);
  }
  for (int k = 1; k <= 4; k++) ss_sb_printf(&b, "converter cv%d control = slip\n", k);
  ss_sb_printf(&b, "vehicle motion = moving v = 5 m/s mass = 134 t A = 5 kN B = 100 Ns/m\n");
  ss_drive *d = malloc(sizeof *d);
  ss_error e = {0};
  int rc = ss_drive_parse(d, b.b, "big8", &e);
  CHECK(rc == SS_OK, "%s", e.msg);
  if (!rc) {
    CHECK(d->n_inertias == 32 && d->n_contacts == 16 && d->n_motors == 8, "%d inertias",
          d->n_inertias);
    ss_system *s = malloc(sizeof *s);
    rc = ss_system_build(d, SS_FRICTION_EXACT, 1e-4, s, &e);
    CHECK(rc == SS_OK, "%s", e.msg);
    /* 64 angles and rates, WM WF DS WD WR v, 4 x (MA XI) */
    CHECK(!rc && s->n == 32 && s->nctl == 4 && s->ny == 64 + 6 + 8, "%d states", s->ny);
    if (!rc) jac_and_power("8 wheelsets, 32 inertias", s);
    free(s);
  }
  /* one more inertia is refused by name */
  ss_sb_printf(&b, "inertia extra J = 1 kg m^2\n");
  CHECK(ss_drive_parse(d, b.b, "big9", &e) == SS_EINVAL && strstr(e.msg, "more than 32 inertias"),
        "%s", e.msg);
  free(d);
  ss_sb_free(&b);
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : "share/drives";
  ss_params ctl;
  ss_params_default(&ctl);
  shipped(dir, "bogie-runup.drive", NULL);
  shipped(dir, "loco4.drive", NULL);
  ctl.control = SS_CONTROL_SLIP;
  shipped(dir, "bogie-runup.drive", &ctl);
  shipped(dir, "paper-damped.drive", &ctl);
  polach();
  shared(dir);
  paper_controller(dir);
  refusals(dir);
  big();
  return check_result("motion");
}
