/* The equations of any drive description (stickslip/system.h) held against
 * the paper's own system (ss_rhs, ss_jac, ss_needed_torque of model_eom.c,
 * written independently) for the paper's drive at random states, parameters
 * and modes; the analytic Jacobian against central finite differences on
 * every shipped drive; and the power balance d(E_kin + E_el)/dt = P_motors -
 * P_friction - P_dampers as an identity of the right-hand side. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip/system.h"

static unsigned long long rs = 0x9e3779b97f4a7c15ull;
static double urand(double lo, double hi) {
  rs ^= rs << 13, rs ^= rs >> 7, rs ^= rs << 17;
  return lo + (hi - lo) * ((double)(rs >> 11) / 9007199254740992.0);
}

/* The paper's system and the description's agree to rounding; with the
 * dampers c1, cr (damped) the description has the dampers' energy WD of its
 * own, the paper's state carries it in both WF and DS (model.h). */
static void test_paper(int damped) {
  for (int trial = 0; trial < 200; trial++) {
    ss_params p;
    ss_params_default(&p);
    if (damped) p.c1 = trial ? urand(0, 5e3) : 325, p.cr = trial ? urand(0, 1e3) : 63;
    if (damped && trial % 7 == 3) p.c1 = 0; /* one damper alone */
    if (damped && trial % 7 == 5) p.cr = 0;
    if (trial) {
      p.k1 = urand(1e6, 2e7), p.kr = urand(1e5, 1e6), p.u = urand(2, 6);
      p.I = urand(100, 300), p.Ip = urand(100, 300), p.Ir = urand(20, 100);
      p.M0 = urand(5000, 30000), p.Km = urand(-20000, 0), p.Q = urand(5e4, 1.2e5);
      p.r = urand(0.4, 0.7), p.v = urand(0.5, 30);
      p.law = trial % 3 == 0 ? SS_LAW_POLACH : SS_LAW_PAPER;
      p.friction = trial % 5 == 0 ? SS_FRICTION_REGULARISED : SS_FRICTION_EXACT;
    }
    ss_drive d;
    ss_drive_from_params(&p, &d);
    ss_system s;
    ss_error e = {0};
    int rc = ss_system_build(&d, (int)p.friction, p.eps, &s, &e);
    CHECK(rc == SS_OK, "%s", e.msg);
    if (rc) return;
    int wd = s.i_wd;
    CHECK(s.ny == SS_NY_PLAIN + (p.c1 > 0 || p.cr > 0), "paper layout: %d states", s.ny);
    CHECK(wd == (p.c1 > 0 || p.cr > 0 ? SS_NY_PLAIN : -1), "WD at %d", wd);
    double y[SS_NY] = {0}, f1[SS_NY], f2[SS_NY], J1[SS_NY * SS_NY], J2[SS_NY * SS_NY];
    for (int i = 0; i < 3; i++) y[SS_TH1 + i] = urand(-1e-2, 1e-2);
    for (int i = 0; i < 3; i++) y[SS_Z1 + i] = urand(-1, 1);
    int mode[2];
    for (int m = 0; m < 9; m++) {
      mode[0] = m % 3 - 1, mode[1] = m / 3 - 1;
      /* a stuck wheel has zero slip */
      for (int w = 0; w < 2; w++)
        if (mode[w] == SS_STUCK) y[SS_Z1 + w] = 0;
        else if (y[SS_Z1 + w] == 0) y[SS_Z1 + w] = mode[w] * 0.3;
      ss_rhs(&p, mode, y, f1);
      ss_system_rhs(&s, mode, y, f2);
      if (wd >= 0) { /* the dampers' power, as the paper's state holds it */
        CHECK(f2[wd] >= 0, "damper power %g", f2[wd]);
        double zz = 0;
        for (int i = 0; i < 3; i++) zz += y[SS_Z1 + i] * y[SS_Z1 + i];
        CHECK_NEAR(f2[wd], ss_damper_power(&p, y), 1e-13 * (p.c1 + p.cr * p.u * p.u) * zz);
        f2[SS_WF] += f2[wd], f2[SS_DS] += f2[wd];
      }
      for (int i = 0; i < SS_NY_PLAIN; i++)
        CHECK(fabs(f1[i] - f2[i]) <= 1e-12 * (fabs(f1[i]) + 1e-3), "trial %d modes %d %d: "
              "ydot[%d] %.15g against the paper's %.15g", trial, mode[0], mode[1], i, f2[i], f1[i]);
      ss_jac(&p, mode, y, J1);
      ss_system_jac(&s, mode, y, J2);
      for (int i = 0; i < SS_NY_PLAIN; i++)
        for (int j = 0; j < SS_NY_PLAIN; j++) {
          double a = J1[i * SS_NY + j], b = J2[i * s.ny + j];
          if (wd >= 0 && (i == SS_WF || i == SS_DS)) b += J2[wd * s.ny + j];
          CHECK(fabs(a - b) <= 1e-11 * (fabs(a) + 1), "trial %d modes %d %d: J[%d][%d] %.15g "
                "against the paper's %.15g", trial, mode[0], mode[1], i, j, b, a);
        }
      for (int w = 0; w < 2; w++)
        if (mode[w] == SS_STUCK && ss_friction_modes(&p))
          CHECK_REL(ss_system_friction(&s, w, SS_STUCK, y, NULL), ss_needed_torque(&p, w, y),
                    1e-12);
    }
  }
}

/* The Jacobian against central differences, and the power balance. */
static void test_text(const char *name, const char *text) {
  ss_drive d;
  ss_error e = {0};
  int rc = ss_drive_parse(&d, text, name, &e);
  CHECK(rc == SS_OK, "%s", e.msg);
  ss_system s;
  rc = rc ? rc : ss_system_build(&d, SS_FRICTION_EXACT, 1e-4, &s, &e);
  CHECK(rc == SS_OK, "%s: %s", name, e.msg);
  if (rc) return;
  int ny = s.ny;
  double worst = 0, worst_p = 0;
  for (int trial = 0; trial < 50; trial++) {
    double y[SS_SYS_NY_MAX] = {0}, f[SS_SYS_NY_MAX], fp[SS_SYS_NY_MAX], fm[SS_SYS_NY_MAX];
    double *J = malloc(sizeof *J * (size_t)(ny * ny));
    int mode[SS_DRIVE_CONTACTS_MAX];
    for (int j = 0; j < s.n; j++) y[j] = urand(-1e-2, 1e-2), y[s.n + j] = urand(-1, 1);
    for (int c = 0; c < s.nc; c++) {
      mode[c] = (trial + c) % 3 - 1;
      int j = s.contact[c].dof;
      if (mode[c] == SS_STUCK) y[s.n + j] = -s.contact[c].s0 / (s.contact[c].p.r * s.contact[c].g);
      else y[s.n + j] = mode[c] * urand(0.05, 1) / (s.contact[c].p.r * s.contact[c].g);
    }
    ss_system_rhs(&s, mode, y, f);
    ss_system_jac(&s, mode, y, J);
    for (int k = 0; k < ny; k++) {
      double h = 1e-6 * (fabs(y[k]) + 1e-3), x = y[k];
      y[k] = x + h;
      ss_system_rhs(&s, mode, y, fp);
      y[k] = x - h;
      ss_system_rhs(&s, mode, y, fm);
      y[k] = x;
      for (int i = 0; i < ny; i++) {
        double fd = (fp[i] - fm[i]) / (2 * h), a = J[i * ny + k];
        /* the difference's own rounding: about eps |f| / h */
        double noise = 1e-13 * (fabs(fp[i]) + fabs(fm[i])) / h + 1e-12;
        double err = fabs(a - fd) / (fabs(fd) + noise);
        if (err > worst) worst = err;
        CHECK(fabs(a - fd) <= 1e-6 * fabs(fd) + noise, "%s: J[%d][%d] = %.10g, difference "
              "%.10g (modes %d %d)", name, i, k, a, fd, mode[0], s.nc > 1 ? mode[1] : 0);
      }
    }
    /* d(Ekin + Eel)/dt from the rates' derivatives against the powers */
    double dE = 0;
    for (int j = 0; j < s.n; j++) dE += s.M[j] * (s.rho[j] + y[s.n + j]) * f[s.n + j];
    for (int j = 0; j < s.n; j++)
      for (int k = 0; k < s.n; k++) dE += y[j] * s.K[j * SS_SYS_MAX + k] * y[s.n + k];
    double P = f[s.i_wm] - f[s.i_wf] - (s.i_wd >= 0 ? f[s.i_wd] : 0);
    double scale = fabs(f[s.i_wm]) + fabs(f[s.i_wf]) + 1;
    /* a stuck coordinate does not accelerate though its contact's torque
     * does work at the rolling rate: the balance holds all the same */
    double bal = fabs(dE - P) / scale;
    if (bal > worst_p) worst_p = bal;
    CHECK(bal < 1e-10, "%s: power balance %.12g against %.12g", name, dE, P);
    free(J);
  }
  printf("%s: %d states, worst Jacobian error %.2e, worst power balance %.2e\n", name, ny, worst,
         worst_p);
}

static void test_drive(const char *dir, const char *name) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  char *text = check_slurp(path);
  CHECK(text != NULL, "cannot read %s", path);
  if (text) test_text(name, text);
  free(text);
}

/* A wheel behind a rigid gear (its gear factor 1/2), a damped elastic mesh
 * to the rotor, a spring to the frame on a second part held by it: the
 * factors and the rolling rates that the shipped drives leave at 1. */
static const char *geared =
    "inertia gearw J = 5 kg m^2\n"
    "inertia wheel J = 100 kg m^2\n"
    "inertia rotor J = 10 kg m^2\n"
    "gear g1 gearw -- wheel ratio = 2 rigid\n"
    "gear mesh rotor -- gearw ratio = 1.5 k = 1 MNm/rad c = 30 Nms/rad\n"
    "motor m on rotor M0 = 2000 Nm Km = -500 Nms/rad\n"
    "contact c on wheel r = 0.5 m load = 80 kN law = polach wet\n"
    "vehicle motion = constant v = 3 m/s\n";
/* ... and with a second wheel on a spring to the frame: the part does not
 * roll (rho = 0) and both contacts slip at -v when it stands still */
static const char *framed_extra =
    "inertia osc J = 40 kg m^2\n"
    "shaft spring osc -- frame k = 2e5 Nm/rad c = 10 Nms/rad\n"
    "shaft link osc -- wheel k = 5e5 Nm/rad c = 20 Nms/rad\n"
    "contact c2 on osc r = 0.4 m load = 20 kN law = paper\n";

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : "share/drives";
  test_paper(0);
  test_paper(1);
  const char *names[] = {"paper.drive", "paper-damped.drive", "split-adhesion.drive",
                         "quill.drive", "bogie.drive"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) test_drive(dir, names[i]);
  test_text("geared", geared);
  char framed[2048];
  snprintf(framed, sizeof framed, "%s%s", geared, framed_extra);
  test_text("framed", framed);
  /* the vehicle's motion builds (tests/model/test_motion.c checks it): the
   * speed and the resistance's work after the energies */
  ss_drive d;
  ss_error e = {0};
  const char *moving = "inertia w J = 100 kg m^2\ncontact c on w r = 0.5 m load = 1 kN law = "
                       "paper\nvehicle motion = moving v = 1 m/s mass = 10 t\n";
  ss_system s;
  CHECK(ss_drive_parse(&d, moving, "m", &e) == SS_OK, "%s", e.msg);
  CHECK(ss_system_build(&d, 0, 1e-4, &s, &e) == SS_OK && s.moving && s.ny == 7 && s.i_v == 6,
        "%s: %d states", e.msg, s.ny);
  return check_result("system");
}
