/* Drive descriptions (stickslip/drive.h, src/model/model_drive.c and
 * model_network.c): the shipped drives read and checked, written back and
 * read again to the same drive, parameters by name and by alias, every
 * structural and value error with its FILE:LINE:COL, and the linear modes
 * against references computed here independently (closed forms, and the
 * roots of det(K - w^2 M) found by bisection). */
#include "stickslip/drive.h"
#include "stickslip/model.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

static const char *drives_dir;

static int load(const char *name, ss_drive *d) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", drives_dir, name);
  char *t = check_slurp(path);
  CHECK(t != NULL, "cannot read %s", path);
  if (!t) return 1;
  ss_error e = {0};
  int rc = ss_drive_parse(d, t, name, &e);
  CHECK(rc == SS_OK, "%s: %s", name, e.msg);
  free(t);
  return rc;
}

/* Expects text to fail with a message that contains want. */
static void expect_error(const char *text, const char *want) {
  ss_drive *d = calloc(1, sizeof *d);
  strcpy(d->name, "untouched");
  ss_error e = {0};
  int rc = ss_drive_parse(d, text, "t.drive", &e);
  CHECK(rc != SS_OK, "accepted: %s", text);
  CHECK(strstr(e.msg, want) != NULL, "message '%s' lacks '%s'", e.msg, want);
  CHECK(strcmp(d->name, "untouched") == 0, "a failed parse changed the drive");
  free(d);
}

/* The determinant of K - w2 M for a 3x3 symmetric K and diagonal M. */
static double det3(const double K[9], const double M[3], double w2) {
  double a[9];
  for (int i = 0; i < 9; i++) a[i] = K[i];
  for (int i = 0; i < 3; i++) a[i * 4] -= w2 * M[i];
  return a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) +
         a[2] * (a[3] * a[7] - a[4] * a[6]);
}

/* The paper's drive written out by hand: th = (th1, th2, thr), twists
 * th1 - th2 (k1) and thr - u th2 (kr). */
static void paper_matrices(double K[9], double M[3]) {
  const double k1 = 7.63e6, kr = 3.4e5, u = 3.65;
  double k[9] = {k1, -k1, 0, -k1, k1 + kr * u * u, -kr * u, 0, -kr * u, kr};
  memcpy(K, k, sizeof k);
  M[0] = 185, M[1] = 210, M[2] = 55;
}

static void test_paper(void) {
  ss_drive d;
  if (load("paper.drive", &d)) return;
  CHECK(d.n_inertias == 3 && d.n_links == 2 && d.n_contacts == 2 && d.n_motors == 1,
        "sizes %d %d %d %d", d.n_inertias, d.n_links, d.n_contacts, d.n_motors);
  ss_error e;
  /* the paper's parameters by their old names, to their values (eq 18) */
  CHECK_NEAR(ss_drive_get(&d, "k1", &e), 763e4, 0);
  CHECK_NEAR(ss_drive_get(&d, "kr", &e), 34e4, 0);
  CHECK_NEAR(ss_drive_get(&d, "Q", &e), 82e3, 0);
  CHECK_NEAR(ss_drive_get(&d, "u", &e), 3.65, 0);
  CHECK_NEAR(ss_drive_get(&d, "Ip", &e), 210, 0);
  CHECK_NEAR(ss_drive_get(&d, "M0", &e), 15300, 0);
  CHECK_NEAR(ss_drive_get(&d, "alpha", &e), 0.212, 0);
  CHECK_NEAR(ss_drive_get(&d, "c1", &e), 0, 0);
  CHECK_NEAR(ss_drive_get(&d, "v", &e), 2, 0);
  /* an alias sets every target; the element's own name reads it back */
  CHECK(ss_drive_set(&d, "Q", 90e3, &e) == SS_OK, "%s", e.msg);
  CHECK_NEAR(ss_drive_get(&d, "wheel1c.load", &e), 90e3, 0);
  CHECK_NEAR(ss_drive_get(&d, "wheel2c.load", &e), 90e3, 0);
  CHECK(ss_drive_set(&d, "axle.c", 550, &e) == SS_OK, "%s", e.msg);
  CHECK_NEAR(ss_drive_get(&d, "c1", &e), 550, 0);
  /* out of range and unknown: refused, nothing changed */
  CHECK(ss_drive_set(&d, "Q", -1, &e) == SS_EINVAL && strstr(e.msg, "accepted above 0"), "%s",
        e.msg);
  CHECK_NEAR(ss_drive_get(&d, "wheel1c.load", &e), 90e3, 0);
  CHECK(ss_drive_set(&d, "axle.q", 1, &e) == SS_ENOTFOUND && strstr(e.msg, "accepted k, c"),
        "%s", e.msg);
  CHECK(ss_drive_set(&d, "nosuch.k", 1, &e) == SS_ENOTFOUND && strstr(e.msg, "no element"),
        "%s", e.msg);
  CHECK(isnan(ss_drive_get(&d, "wheel1c.mu0", &e)) && strstr(e.msg, "tau0"),
        "a paper-law contact has no Polach key: %s", e.msg);

  if (load("paper.drive", &d)) return;
  /* free network: one rigid-body mode and the two roots of det(K - w^2 M) */
  ss_drive_modes m;
  CHECK(ss_drive_modes_compute(&d, 0, &m, &e) == SS_OK, "%s", e.msg);
  CHECK(m.rigid == 1 && m.n == 3, "rigid %d, modes %d", m.rigid, m.n);
  double K[9], M[3];
  paper_matrices(K, M);
  /* the cubic in w^2 has the root 0; bracket the others by a scan */
  double prev = det3(K, M, 1.0), w2 = 1.0;
  int found = 0;
  for (double x = 2.0; x < 1e7 && found < 2; x *= 1.01) {
    double f = det3(K, M, x);
    if ((f > 0) != (prev > 0)) {
      double lo = w2, hi = x;
      for (int it = 0; it < 200; it++) {
        double mid = 0.5 * (lo + hi);
        if ((det3(K, M, mid) > 0) == (det3(K, M, lo) > 0)) lo = mid;
        else hi = mid;
      }
      double f_hz = sqrt(0.5 * (lo + hi)) / (2 * M_PI);
      CHECK_REL(m.m[1 + found].fn, f_hz, 1e-9);
      CHECK_NEAR(m.m[1 + found].zeta, 0, 1e-12);
      found++;
    }
    prev = f, w2 = x;
  }
  CHECK(found == 2, "bracketed %d roots", found);
  printf("paper free: %.6f Hz, %.6f Hz\n", m.m[1].fn, m.m[2].fn);
  /* both wheels stuck: the rotor alone on the motor shaft, sqrt(kr/Ir) */
  CHECK(ss_drive_modes_compute(&d, 1, &m, &e) == SS_OK, "%s", e.msg);
  CHECK(m.rigid == 0 && m.n == 1, "rigid %d, modes %d", m.rigid, m.n);
  CHECK_REL(m.m[0].fn, sqrt(3.4e5 / 55) / (2 * M_PI), 1e-12);
}

/* A light damper: the damping ratio of each mode against the modal formula
 * zeta_j = phi^T C phi / (2 w_j phi^T M phi) with phi the undamped mode
 * shape (exact to first order in C). */
static void test_damped(void) {
  ss_drive d;
  if (load("paper-damped.drive", &d)) return;
  ss_error e;
  ss_drive_modes m;
  CHECK(ss_drive_modes_compute(&d, 0, &m, &e) == SS_OK, "%s", e.msg);
  CHECK(m.n == 3 && m.rigid == 1, "modes %d rigid %d", m.n, m.rigid);
  double K[9], M[3];
  paper_matrices(K, M);
  double c1 = ss_drive_get(&d, "c1", &e), cr = ss_drive_get(&d, "cr", &e), u = 3.65;
  double C[9] = {c1, -c1, 0, -c1, c1 + cr * u * u, -cr * u, 0, -cr * u, cr};
  for (int j = 1; j < 3; j++) {
    double w = 2 * M_PI * m.m[j].fn, w2 = w * w;
    /* the mode shape: the null vector of K - w^2 M (cross product of two rows) */
    double a[9];
    for (int i = 0; i < 9; i++) a[i] = K[i];
    for (int i = 0; i < 3; i++) a[i * 4] -= w2 * M[i];
    double phi[3] = {a[1] * a[5] - a[2] * a[4], a[2] * a[3] - a[0] * a[5],
                     a[0] * a[4] - a[1] * a[3]};
    double pc = 0, pm = 0;
    for (int i = 0; i < 3; i++) {
      pm += M[i] * phi[i] * phi[i];
      for (int k = 0; k < 3; k++) pc += phi[i] * C[i * 3 + k] * phi[k];
    }
    double zeta = pc / (2 * w * pm);
    CHECK_REL(m.m[j].zeta, zeta, 2e-2);
    CHECK(m.m[j].zeta > 0.005 && m.m[j].zeta < 0.02, "mode %d: zeta %.4f is not about 1%%", j,
          m.m[j].zeta);
    printf("paper-damped mode %d: %.4f Hz, zeta %.5f (modal %.5f)\n", j, m.m[j].fn,
           m.m[j].zeta, zeta);
  }
}

static void test_round_trip(const char *name) {
  ss_drive d, d2;
  if (load(name, &d)) return;
  ss_sbuf sb = SS_SBUF_INIT;
  ss_drive_write(&d, &sb);
  ss_error e = {0};
  CHECK(ss_drive_parse(&d2, ss_sb_str(&sb), "written", &e) == SS_OK, "%s: %s\n%s", name, e.msg,
        ss_sb_str(&sb));
  ss_sbuf sb2 = SS_SBUF_INIT;
  ss_drive_write(&d2, &sb2);
  CHECK(strcmp(ss_sb_str(&sb), ss_sb_str(&sb2)) == 0, "%s does not write back the same", name);
  ss_drive_modes m1, m2;
  ss_drive_modes_compute(&d, 0, &m1, &e);
  ss_drive_modes_compute(&d2, 0, &m2, &e);
  CHECK(m1.n == m2.n, "%s: modes %d and %d", name, m1.n, m2.n);
  for (int i = 0; i < m1.n && i < m2.n; i++) CHECK_NEAR(m1.m[i].fn, m2.m[i].fn, 0);
  ss_sb_free(&sb);
  ss_sb_free(&sb2);
}

/* The quill drive's rigid reduction against the network written by hand: a
 * rigid pinion stage reflects the pinion onto the rotor as J n^2. */
static void test_rigid_gear(void) {
  const char *text =
      "drive rig\n"
      "inertia rotor  J = 10 kg m^2\n"
      "inertia pinion J = 2 kg m^2\n"
      "inertia wheel  J = 100 kg m^2\n"
      "gear g1 rotor -- pinion ratio = 2 rigid\n"
      "gear mesh pinion -- wheel ratio = 3 k = 1 MNm/rad\n"
      "motor m on rotor M0 = 100 Nm Km = 0 Nms/rad\n"
      "contact w on wheel r = 0.5 m load = 100 kN law = paper\n"
      "vehicle v = 36 km/h\n";
  ss_drive d;
  ss_error e = {0};
  CHECK(ss_drive_parse(&d, text, "rig", &e) == SS_OK, "%s", e.msg);
  CHECK_NEAR(d.vehicle.v, 10, 1e-12);
  ss_drive_net net;
  CHECK(ss_drive_network(&d, &net, &e) == SS_OK, "%s", e.msg);
  CHECK(net.n == 2, "dofs %d", net.n);
  /* the pinion turns half as fast as the rotor: J_rotor + J_pinion / 4 */
  CHECK_NEAR(net.M[net.dof[0]], 10 + 2 * 0.25, 1e-12);
  CHECK_NEAR(net.g[1] / net.g[0], 0.5, 1e-15);
  /* twist th_p - 3 th_w = 0.5 q_r - 3 q_w: K = k [0.25 -1.5; -1.5 9] */
  int r = net.dof[0], w = net.dof[2];
  CHECK_NEAR(net.K[r * SS_DRIVE_INERTIAS_MAX + r], 1e6 * 0.25, 1e-6);
  CHECK_NEAR(net.K[r * SS_DRIVE_INERTIAS_MAX + w], -1e6 * 1.5, 1e-6);
  CHECK_NEAR(net.K[w * SS_DRIVE_INERTIAS_MAX + w], 1e6 * 9, 1e-6);
  /* stuck wheel: the rotor group alone on k/4: sqrt(0.25 k / 10.5) */
  ss_drive_modes m;
  CHECK(ss_drive_modes_compute(&d, 1, &m, &e) == SS_OK, "%s", e.msg);
  CHECK(m.n == 1, "modes %d", m.n);
  CHECK_REL(m.m[0].fn, sqrt(0.25e6 / 10.5) / (2 * M_PI), 1e-12);
}

static void test_errors(void) {
  const char *base = "inertia w J = 100 kg m^2\ncontact c on w r = 0.5 m load = 1 kN law = paper\n"
                     "vehicle v = 1 m/s\n";
  char t[2048];
  /* values and units */
  expect_error("inertia w J = -1 kg m^2\n", "t.drive:1:15: J = -1 kg m^2 is out of range");
  expect_error("inertia w J = 1\n", "t.drive:1:16: J = 1 needs its unit (kg m^2)");
  expect_error("inertia w J = 1 kg\n", "t.drive:1:17: J in 'kg': accepted kg m^2");
  expect_error("inertia w J = 1,5 kg m^2\n", "t.drive:1:15: J = '1,5' is not a number");
  expect_error("inertia w J = 1 kg m^2 K = 3\n", "t.drive:1:24: unknown key 'K': accepted J");
  expect_error("inertia w J = 1 kg m^2\ninertia w J = 2 kg m^2\n",
               "t.drive:2:9: the name 'w' is taken");
  expect_error("wheel w J = 1 kg m^2\n", "t.drive:1:1: unknown element 'wheel'");
  snprintf(t, sizeof t, "%sshaft s w -- x k = 1 Nm/rad\n", base);
  expect_error(t, "t.drive:4:14: no inertia 'x': the inertias are w (or frame)");
  snprintf(t, sizeof t, "%sshaft s w -- frame k = 1 Nm\n", base);
  expect_error(t, "t.drive:4:26: k in 'Nm': accepted Nm/rad, kNm/rad, MNm/rad");
  snprintf(t, sizeof t, "%scontact d on w r = 0.5 m load = 1 kN law = dry\n", base);
  expect_error(t, "t.drive:4:44: law = 'dry': accepted paper, polach, table");
  snprintf(t, sizeof t, "%scontact d on w r = 0.5 m load = 1 kN law = polach damp\n", base);
  expect_error(t, "t.drive:4:51: law = polach 'damp': accepted dry or wet");
  snprintf(t, sizeof t, "%smotor m on w M0 = 1 Nm Km = 0 Nms/rad converter = cv\n", base);
  expect_error(t, "t.drive:4:51: no converter 'cv'");
  expect_error("inertia w J = 1 kg m^2\ncontact c on w r = 0.5 m load = 1 kN law = paper\n",
               "no vehicle line");
  /* structure */
  expect_error("inertia w J = 1 kg m^2\nvehicle v = 1 m/s\n", "has no contact");
  snprintf(t, sizeof t, "%sinertia lost J = 1 kg m^2\n", base);
  expect_error(t, "lost: no path to a contact or motor");
  snprintf(t, sizeof t, "%sinertia m1 J = 1 kg m^2\ninertia m2 J = 1 kg m^2\n"
           "shaft s m1 -- m2 k = 1 Nm/rad\nmotor m on m1 M0 = 1 Nm Km = 0 Nms/rad\n", base);
  expect_error(t, "m1, m2: a motor drives them, but no wheel on the rail");
  snprintf(t, sizeof t, "%sinertia a J = 1 kg m^2\ninertia b J = 1 kg m^2\n"
           "gear g1 a -- b ratio = 2 rigid\ngear g2 b -- a ratio = 0.5 rigid\n"
           "shaft s a -- w k = 1 Nm/rad\n", base);
  expect_error(t, "the rigid gears g1, g2 close a loop");
  snprintf(t, sizeof t, "%sinertia w2 J = 1 kg m^2\n"
           "contact c2 on w2 r = 0.5 m load = 1 kN law = paper\n", base);
  expect_error(t, "the network is in pieces: {w} and {w2}");
  /* ... which a moving vehicle or a shared converter joins */
  snprintf(t, sizeof t, "inertia w J = 100 kg m^2\ncontact c on w r = 0.5 m load = 1 kN "
           "law = paper\ninertia w2 J = 1 kg m^2\ncontact c2 on w2 r = 0.5 m load = 1 kN "
           "law = paper\nvehicle motion = moving v = 1 m/s mass = 10 t\n");
  ss_drive d;
  ss_error e = {0};
  CHECK(ss_drive_parse(&d, t, "t.drive", &e) == SS_OK, "%s", e.msg);
  CHECK_NEAR(d.vehicle.mass, 1e4, 0);
  snprintf(t, sizeof t, "%sgear g w -- frame ratio = 2 rigid\n", base);
  expect_error(t, "a rigid gear to the frame would lock w");
  snprintf(t, sizeof t, "%sgear g w -- frame ratio = 2\n", base);
  expect_error(t, "gear g needs k = .. Nm/rad or c = .. Nms/rad (or rigid)");
  snprintf(t, sizeof t, "%salias Q = c.load c.mu0\n", base);
  expect_error(t, "t.drive:4:18: c has no key 'mu0': accepted r, load, tau0");
  snprintf(t, sizeof t, "%svehicle v = 2 m/s\n", base);
  expect_error(t, "t.drive:4:1: a second vehicle line (the first is at line 3)");
  snprintf(t, sizeof t, "%scontact d on w r = 0.5 m load = 1 kN law = polach wet mu0 = 3\n",
           base);
  expect_error(t, "t.drive:4:61: mu0 = 3 is out of range: accepted above 0 to 2");
}

static void test_shipped(void) {
  const char *names[] = {"paper.drive", "paper-damped.drive", "split-adhesion.drive",
                         "quill.drive", "bogie.drive"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) test_round_trip(names[i]);
  ss_drive d;
  ss_error e;
  if (!load("split-adhesion.drive", &d)) {
    CHECK(d.contact[0].law == SS_DLAW_POLACH && d.contact[1].law == SS_DLAW_POLACH, "laws");
    CHECK_NEAR(d.contact[0].par[0], 0.30, 0); /* wet mu0 */
    CHECK_NEAR(d.contact[1].par[0], 0.55, 0); /* dry mu0 */
  }
  if (!load("bogie.drive", &d)) {
    CHECK(d.n_contacts == 4 && d.n_motors == 2 && d.n_converters == 1, "bogie sizes");
    CHECK(d.motor[0].converter == 0 && d.motor[1].converter == 0, "one converter");
    ss_drive_modes m;
    CHECK(ss_drive_modes_compute(&d, 0, &m, &e) == SS_OK, "%s", e.msg);
    /* two wheelsets, each its own rigid-body mode; each free mode twice */
    CHECK(m.rigid == 2 && m.n == 6, "rigid %d modes %d", m.rigid, m.n);
    CHECK_REL(m.m[2].fn, m.m[3].fn, 1e-9);
  }
  if (!load("quill.drive", &d)) {
    ss_drive_modes m;
    CHECK(ss_drive_modes_compute(&d, 0, &m, &e) == SS_OK, "%s", e.msg);
    CHECK(m.rigid == 1, "rigid %d", m.rigid);
    for (int i = 1; i < m.n; i++)
      CHECK(m.m[i].zeta > 0 && m.m[i].zeta < 0.2, "quill mode %d zeta %.3f", i, m.m[i].zeta);
    printf("quill free modes:");
    for (int i = 1; i < m.n; i++) printf(" %.2f Hz (%.3f)", m.m[i].fn, m.m[i].zeta);
    printf("\n");
  }
}

/* The parameter table's drive is paper.drive: the same elements and values
 * (the text up to the aliases, which paper.drive has more of). */
static void test_from_params(void) {
  ss_drive f, d;
  if (load("paper.drive", &f)) return;
  ss_params p;
  ss_params_default(&p);
  ss_drive_from_params(&p, &d);
  ss_error e = {0};
  CHECK(ss_drive_check(&d, &e) == SS_OK, "%s", e.msg);
  ss_sbuf a = SS_SBUF_INIT, b = SS_SBUF_INIT;
  ss_drive_write(&f, &a);
  ss_drive_write(&d, &b);
  const char *ea = strstr(ss_sb_str(&a), "\nalias"), *eb = strstr(ss_sb_str(&b), "\nalias");
  CHECK(ea && eb && ea - ss_sb_str(&a) == eb - ss_sb_str(&b) &&
            strncmp(ss_sb_str(&a), ss_sb_str(&b), (size_t)(ea - ss_sb_str(&a))) == 0,
        "paper.drive and the parameter table differ:\n%s\n---\n%s", ss_sb_str(&a),
        ss_sb_str(&b));
  /* the table's names reach the same values through either */
  const char *names[] = {"I", "Ip", "Ir", "k1", "kr", "u", "M0", "Km", "Q", "r", "v"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
    double x = ss_drive_get(&d, names[i], &e);
    CHECK_NEAR(x, ss_param_get(&p, ss_param_find(names[i])), 0);
    CHECK_NEAR(ss_drive_get(&f, names[i], &e), x, 0);
  }
  p.law = SS_LAW_POLACH;
  ss_drive_from_params(&p, &d);
  CHECK(d.contact[1].law == SS_DLAW_POLACH && d.contact[1].par[0] == p.pol_mu0, "polach");
  ss_sb_free(&a);
  ss_sb_free(&b);
}

int main(int argc, char **argv) {
  drives_dir = argc > 1 ? argv[1] : "share/drives";
  test_paper();
  test_damped();
  test_rigid_gear();
  test_errors();
  test_shipped();
  test_from_params();
  return check_result("drive");
}
