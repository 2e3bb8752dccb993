/* The drive commands: `drive list` (the shipped descriptions), `drive
 * show [NAME|FILE]` (a description's elements, its size and the modes of its
 * linear network with the contacts sliding and stuck) and `drive load`
 * (a description as the session's drive: its parameters, runs, events and
 * series; run, events, export, set and show call in here).  The descriptions
 * and the network are the model layer's (stickslip/drive.h), the simulation
 * the sim layer's ss_sys_simulate. */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cmd.h"
#include "cmd_args.h"
#include "cmd_drive.h"
#include "cmd_paths.h"
#include "cmd_results.h"
#include "stickslip/drive.h"
#include "stickslip/io.h"
#include "stickslip/sim.h"
#include "stickslip/steady.h"

/* Where the shipped descriptions are: $STICKSLIP_DRIVES, the installed
 * share/stickslip/drives, or the source tree's share/drives. */
static const char *drives_dir(void) {
  const char *env = getenv("STICKSLIP_DRIVES");
  const char *cand[] = {env, SS_DRIVES_INSTALLED, SS_DRIVES_SOURCE};
  struct stat st;
  for (size_t i = 0; i < sizeof cand / sizeof cand[0]; i++)
    if (cand[i] && *cand[i] && stat(cand[i], &st) == 0 && S_ISDIR(st.st_mode)) return cand[i];
  return NULL;
}

/* Reads NAME (a shipped description, without .drive) or FILE into d. */
static int load_drive(cmd_session *s, int argi, const char *arg, ss_drive *d) {
  char path[4096];
  const char *dir = drives_dir();
  if (!strchr(arg, '/') && !strstr(arg, ".drive")) {
    if (!dir) return cmd_fail(s, argi, "no folder of shipped drives found (set STICKSLIP_DRIVES)");
    snprintf(path, sizeof path, "%s/%s.drive", dir, arg);
    struct stat st;
    if (stat(path, &st) != 0)
      return cmd_fail(s, argi, "no shipped drive '%s': `drive list` lists them, or give a "
                      "FILE.drive", arg);
  } else {
    snprintf(path, sizeof path, "%s", arg);
  }
  ss_error e = {0};
  size_t len;
  char *text = ss_read_file(path, &len, &e);
  if (!text) return cmd_fail(s, argi, "cannot read '%s': %s", path, e.msg);
  int rc = ss_drive_parse(d, text, arg, &e);
  free(text);
  if (rc != SS_OK) return cmd_fail(s, argi, "%s", e.msg);
  return CMD_OK;
}

static int by_name(const void *a, const void *b) {
  return strcmp(*(char *const *)a, *(char *const *)b);
}

static int run_drive_list(cmd_session *s, int argc, char **argv) {
  if (cmd_check_argc(s, argc, argv, 0, 0, "drive list")) return CMD_ERR;
  const char *dir = drives_dir();
  if (!dir) return cmd_fail(s, -1, "no folder of shipped drives found (set STICKSLIP_DRIVES)");
  DIR *dd = opendir(dir);
  if (!dd) return cmd_fail(s, -1, "cannot read the folder '%s'", dir);
  char *names[256];
  int n = 0;
  for (struct dirent *de; (de = readdir(dd)) && n < 256;) {
    size_t len = strlen(de->d_name);
    if (len > 6 && strcmp(de->d_name + len - 6, ".drive") == 0)
      names[n++] = strndup(de->d_name, len - 6);
  }
  closedir(dd);
  qsort(names, (size_t)n, sizeof names[0], by_name);
  fprintf(s->out, "drives in %s (drive show NAME):\n", dir);
  ss_drive *d = malloc(sizeof *d);
  for (int i = 0; i < n && d; i++) {
    char path[4096];
    snprintf(path, sizeof path, "%s/%s.drive", dir, names[i]);
    ss_error e = {0};
    size_t len;
    char *text = ss_read_file(path, &len, &e);
    if (text && ss_drive_parse(d, text, names[i], &e) == SS_OK)
      fprintf(s->out, "  %-16s %d inertia%s, %d contact%s, %d motor%s\n  %-16s %s\n",
              names[i], d->n_inertias, d->n_inertias == 1 ? "" : "s", d->n_contacts,
              d->n_contacts == 1 ? "" : "s", d->n_motors, d->n_motors == 1 ? "" : "s", "",
              d->title);
    else
      fprintf(s->out, "  %-16s not readable: %s\n", names[i], e.msg);
    free(text);
  }
  free(d);
  for (int i = 0; i < n; i++) free(names[i]);
  return CMD_OK;
}

static const char *node_name(const ss_drive *d, int i) {
  return i == SS_DRIVE_FRAME ? "frame" : d->inertia[i].name;
}

/* Each contact's law parameters, a few to a line (the tables stay narrow). */
static void show_laws(cmd_session *s, const ss_drive *d) {
  for (int i = 0; i < d->n_contacts; i++) {
    const ss_drive_contact *ct = &d->contact[i];
    if (ct->law == SS_DLAW_TABLE) {
      fprintf(s->out, "  %s: table law, %s\n", ct->name, ct->table);
      continue;
    }
    int nl;
    const ss_drive_key *lk = ss_drive_law_keys(ct->law, &nl);
    fprintf(s->out, "  %s:", ct->name);
    int col = 3 + (int)strlen(ct->name);
    for (int j = 0; j < nl; j++) {
      char v[32], item[96];
      snprintf(item, sizeof item, " %s = %s%s%s%s", lk[j].key,
               ss_format_double(ct->par[j], v, sizeof v), lk[j].unit[0] ? " " : "",
               lk[j].unit, j + 1 < nl ? "," : "");
      if (col + (int)strlen(item) > 78) {
        fprintf(s->out, "\n   ");
        col = 3;
      }
      fputs(item, s->out);
      col += (int)strlen(item);
    }
    fputc('\n', s->out);
  }
}

static const char *plural(int n) { return n == 1 ? "" : "s"; }

static void show_elements(cmd_session *s, const ss_drive *d) {
  char c[6][48];
  {
    const char *head[] = {"inertia", "J"}, *unit[] = {"", "kg m^2"};
    cmd_table t;
    cmd_table_init(&t, 2, head, unit, "lr");
    for (int i = 0; i < d->n_inertias; i++) {
      const char *row[] = {d->inertia[i].name, cmd_cell_g(d->inertia[i].J, 6, c[0], 48)};
      cmd_table_row(&t, row);
    }
    cmd_table_show(s, &t, 2);
    cmd_table_free(&t);
  }
  if (d->n_links) {
    const char *head[] = {"link", "kind", "from", "to", "ratio", "k", "c"};
    const char *unit[] = {"", "", "", "", "", "Nm/rad", "Nms/rad"};
    cmd_table t;
    cmd_table_init(&t, 7, head, unit, "lllllrr");
    for (int i = 0; i < d->n_links; i++) {
      const ss_drive_link *l = &d->link[i];
      const char *row[] = {l->name,
                           l->kind == SS_DE_GEAR ? (l->rigid ? "gear, rigid" : "gear") : "shaft",
                           node_name(d, l->a), node_name(d, l->b),
                           cmd_cell_g(l->ratio, 6, c[0], 48),
                           l->rigid ? "-" : cmd_cell_g(l->k, 6, c[1], 48),
                           l->rigid ? "-" : cmd_cell_g(l->c, 6, c[2], 48)};
      cmd_table_row(&t, row);
    }
    cmd_table_show(s, &t, 2);
    cmd_table_free(&t);
  }
  {
    static const char *const laws[] = {"paper", "polach", "table", "coulomb"};
    const char *head[] = {"contact", "on", "r", "load", "law"};
    const char *unit[] = {"", "", "m", "N", ""};
    cmd_table t;
    cmd_table_init(&t, 5, head, unit, "llrrl");
    for (int i = 0; i < d->n_contacts; i++) {
      const ss_drive_contact *ct = &d->contact[i];
      const char *row[] = {ct->name, node_name(d, ct->node), cmd_cell_g(ct->r, 6, c[0], 48),
                           cmd_cell_g(ct->load, 6, c[1], 48), laws[ct->law]};
      cmd_table_row(&t, row);
    }
    cmd_table_show(s, &t, 2);
    cmd_table_free(&t);
    show_laws(s, d);
  }
  if (d->n_motors) {
    const char *head[] = {"motor", "on", "M0", "Km", "converter"};
    const char *unit[] = {"", "", "Nm", "Nms/rad", ""};
    cmd_table t;
    cmd_table_init(&t, 5, head, unit, "llrrl");
    for (int i = 0; i < d->n_motors; i++) {
      const ss_drive_motor *m = &d->motor[i];
      const char *row[] = {m->name, node_name(d, m->node), cmd_cell_g(m->M0, 8, c[0], 48),
                           cmd_cell_g(m->Km, 8, c[1], 48),
                           m->converter >= 0 ? d->converter[m->converter].name : "(its own)"};
      cmd_table_row(&t, row);
    }
    cmd_table_show(s, &t, 2);
    cmd_table_free(&t);
  }
}

static int show_modes(cmd_session *s, const ss_drive *d) {
  const char *head[] = {"contacts", "mode", "f_n", "f_d", "zeta"};
  const char *unit[] = {"", "", "Hz", "Hz", ""};
  cmd_table t;
  cmd_table_init(&t, 5, head, unit, "lrrrr");
  for (int stuck = 0; stuck < 2; stuck++) {
    ss_drive_modes m;
    ss_error e = {0};
    if (ss_drive_modes_compute(d, stuck, &m, &e) != SS_OK) {
      cmd_table_free(&t);
      return cmd_fail(s, -1, "%s", e.msg);
    }
    if (m.n == 0) {
      const char *row[] = {stuck ? "stuck" : "sliding", "-", "none", "", ""};
      cmd_table_row(&t, row);
    }
    for (int i = 0; i < m.n; i++) {
      char c[4][48];
      snprintf(c[0], 48, "%d", i + 1);
      int rigid = i < m.rigid;
      const char *row[] = {i == 0 ? (stuck ? "stuck" : "sliding") : "", c[0],
                           rigid ? "0 (rigid body)" : cmd_cell_f(m.m[i].fn, 4, c[1], 48),
                           rigid ? "" : cmd_cell_f(m.m[i].fd, 4, c[2], 48),
                           rigid ? "" : cmd_cell_f(m.m[i].zeta, 5, c[3], 48)};
      cmd_table_row(&t, row);
    }
  }
  fprintf(s->out, "modes of the linear network (no friction slope; stuck: every\n"
          "contact's wheel held at rolling speed):\n");
  cmd_table_show(s, &t, 2);
  cmd_table_free(&t);
  return CMD_OK;
}

/* The sliding steady states at constant speed, or why they are not listed. */
static void show_steady(cmd_session *s, const ss_drive *d) {
  ss_system *sys = malloc(sizeof *sys);
  ss_sys_steadies *st = malloc(sizeof *st);
  ss_error e = {0};
  if (!sys || !st) {
    free(sys), free(st);
    return;
  }
  if (ss_system_build(d, SS_FRICTION_EXACT, 1e-4, sys, &e) != SS_OK ||
      ss_system_steady(sys, st, &e) != SS_OK) {
    fprintf(s->out, "steady states: not listed: %s\n", e.msg);
  } else {
    fprintf(s->out, "sliding steady states at constant speed (the stuck state not listed;\n"
            "zeta and f of the least damped eigenvalue; several parts: each part's, the\n"
            "drive's states their combinations, two parts on one converter together):\n");
    const char *head[] = {"part", "slip", "max Re", "zeta", "f", "verdict"};
    const char *unit[] = {"", "m/s", "1/s", "", "Hz", ""};
    cmd_table t;
    cmd_table_init(&t, 6, head, unit, "lrrrrl");
    for (int i = 0; i < st->n; i++) {
      const ss_sys_steady *q = &st->st[i];
      char c[6][64];
      double re = q->neig ? q->eig[0][0] : 0, im = q->neig ? q->eig[0][1] : 0;
      double mod = hypot(re, im);
      if (q->other >= 0) {
        snprintf(c[3], 64, "%d, %d", q->part + 1, q->other + 1);
        char a[32], b[32];
        snprintf(c[4], 64, "%s, %s", cmd_cell_g(q->sigma, 9, a, 32),
                 cmd_cell_g(q->sigma_other, 9, b, 32));
      } else {
        snprintf(c[3], 64, "%d", q->part + 1);
        cmd_cell_g(q->sigma, 9, c[4], 64);
      }
      const char *row[] = {c[3], c[4], cmd_cell_f(q->max_re, 4, c[1], 64),
                           mod > 0 ? cmd_cell_f(-re / mod, 4, c[5], 64) : "-",
                           cmd_cell_f(fabs(im) / (2 * M_PI), 3, c[2], 64),
                           ss_verdict_name(q->verdict)};
      cmd_table_row(&t, row);
    }
    if (st->n == 0) fprintf(s->out, "  none in |slip| <= 50 m/s\n");
    else cmd_table_show(s, &t, 2);
    cmd_table_free(&t);
    /* the tangent construction per contact (doc/model.md section 2), on
     * its own law, radius, load and speed: the torque m_R at rolling and
     * the slope k0 of the critical line at the wheel */
    fprintf(s->out, "tangent construction per contact (the critical line at the wheel):\n");
    for (int c = 0; c < sys->nc; c++) {
      ss_characteristic ch;
      ss_error ce = {0};
      if (ss_characteristic_compute(&sys->contact[c].p, SS_CHAR_EXACT, NULL, &ch, &ce) != SS_OK)
        fprintf(s->out, "  %s: %s\n", d->contact[c].name, ce.msg);
      else
        fprintf(s->out, "  %s: m_R = %.1f Nm, k0 = %.1f Nms/rad\n    (maximum %.1f Nm at slip "
                "%.6g m/s)\n", d->contact[c].name, ch.m_R, ch.k0, ch.m_M, ch.s_M);
    }
  }
  free(sys);
  free(st);
}

static const ss_drive *session_drive(const cmd_session *s);

static int run_drive_show(cmd_session *s, int argc, char **argv) {
  if (cmd_check_argc(s, argc, argv, 0, 1, "drive show [NAME|FILE]")) return CMD_ERR;
  ss_drive *d = malloc(sizeof *d);
  if (!d) return cmd_fail(s, -1, "out of memory");
  if (argc == 2) {
    if (load_drive(s, 1, argv[1], d) != CMD_OK) {
      free(d);
      return CMD_ERR;
    }
  } else if (session_drive(s)) {
    *d = *session_drive(s);
  } else {
    ss_drive_from_params(&s->p, d);
  }
  ss_drive_net *net = malloc(sizeof *net);
  ss_error e = {0};
  if (!net || ss_drive_network(d, net, &e) != SS_OK) {
    free(net);
    free(d);
    return cmd_fail(s, -1, "%s", net ? e.msg : "out of memory");
  }
  int shafts = 0, gears = 0, rigid = 0;
  for (int i = 0; i < d->n_links; i++) {
    shafts += d->link[i].kind == SS_DE_SHAFT;
    gears += d->link[i].kind == SS_DE_GEAR;
    rigid += d->link[i].rigid;
  }
  char v[32];
  cmd_say(s, 0, "drive %s%s%s%s", d->name, d->title[0] ? ": " : "", d->title,
          argc == 2 ? "" : session_drive(s) ? " (the session's drive)"
                                             : " (the session's drive: the parameter table)");
  fprintf(s->out, "  %d inertia%s, %d shaft%s, %d gear stage%s (%d rigid), %d contact%s,\n"
          "  %d motor%s, %d converter%s; vehicle %s %s m/s\n", d->n_inertias,
          plural(d->n_inertias), shafts, plural(shafts), gears, plural(gears), rigid,
          d->n_contacts, plural(d->n_contacts), d->n_motors, plural(d->n_motors),
          d->n_converters, plural(d->n_converters),
          d->vehicle.moving ? "moving, from" : "at a constant",
          ss_format_double(d->vehicle.v, v, sizeof v));
  fprintf(s->out, "  equations: %d coordinates after the rigid gears, %d connected part%s\n",
          net->n, net->ncomp, net->ncomp == 1 ? "" : "s");
  free(net);
  show_elements(s, d);
  int rc = show_modes(s, d);
  if (rc == CMD_OK) show_steady(s, d);
  free(d);
  return rc;
}

/* ---- The session's drive: a description loaded (drive load) ------------------ */

/* A series of a description's run, named from the description. */
enum { DS_T, DS_W, DS_TWIST, DS_TORQUE, DS_SLIP, DS_TAU, DS_MT, DS_MODE, DS_MOTOR, DS_WM, DS_WF,
       DS_DS, DS_EKIN, DS_EPOT, DS_V, DS_A, DS_F, DS_WR, DS_MA, DS_XI };
typedef struct dseries {
  char name[80];
  const char *unit;
  int kind, idx; /* idx: inertia, elastic link, contact or motor */
} dseries;

#define DS_MAX (SS_DRIVE_INERTIAS_MAX + 2 * SS_DRIVE_LINKS_MAX + 4 * SS_DRIVE_CONTACTS_MAX + \
                SS_DRIVE_MOTORS_MAX + 2 * SS_SYS_CTL_MAX + 10)

struct cmd_drive {
  ss_drive d;
  ss_drive_net net;
  ss_system sys;       /* the equations of d (rebuilt by run and set) */
  char source[1024];   /* what was loaded: NAME or FILE */
  ss_drive loaded;     /* the description as loaded (what save and captions compare with) */
  char replay[4096];   /* what save loads: NAME, or FILE's absolute path */
  ss_drive run_d;      /* the description the last run ran on */
  ss_run *run;         /* the last run on it, owned; NULL before */
  double run_wall;
  int link_of[SS_DRIVE_LINKS_MAX]; /* the description's link of each elastic link */
  dseries ser[DS_MAX];
  int nser;
};

static const ss_drive *session_drive(const cmd_session *s) {
  return s->drv ? &s->drv->d : NULL;
}

void cmd_drive_free(cmd_session *s) {
  if (!s->drv) return;
  if (!cmd_drive_held(s, s->drv->run)) ss_run_free(s->drv->run); /* else a named result's */
  free(s->drv);
  s->drv = NULL;
}

static void add_series(struct cmd_drive *dv, int kind, int idx, const char *unit, const char *fmt,
                       const char *name) {
  if (dv->nser >= DS_MAX) return;
  dseries *x = &dv->ser[dv->nser++];
  snprintf(x->name, sizeof x->name, fmt, name);
  x->unit = unit;
  x->kind = kind;
  x->idx = idx;
}

/* The series of a description: the rate of each inertia, the twist and
 * torque of each elastic shaft or gear, each contact's slip, adhesion,
 * torque and mode, each motor's torque, the energies. */
static void make_series(struct cmd_drive *dv) {
  const ss_drive *d = &dv->d;
  dv->nser = 0;
  add_series(dv, DS_T, 0, "s", "%s", "t");
  for (int i = 0; i < d->n_inertias; i++) add_series(dv, DS_W, i, "rad/s", "w.%s", d->inertia[i].name);
  for (int l = 0, k = 0; k < d->n_links; k++) {
    if (d->link[k].rigid) continue;
    dv->link_of[l] = k;
    add_series(dv, DS_TWIST, l, "rad", "%s.twist", d->link[k].name);
    add_series(dv, DS_TORQUE, l, "Nm", "%s.M", d->link[k].name);
    l++;
  }
  for (int c = 0; c < d->n_contacts; c++) {
    add_series(dv, DS_SLIP, c, "m/s", "%s.s", d->contact[c].name);
    add_series(dv, DS_TAU, c, "", "%s.tau", d->contact[c].name);
    add_series(dv, DS_MT, c, "Nm", "%s.Mt", d->contact[c].name);
    add_series(dv, DS_MODE, c, "", "%s.mode", d->contact[c].name);
  }
  for (int m = 0; m < d->n_motors; m++) add_series(dv, DS_MOTOR, m, "Nm", "%s.M", d->motor[m].name);
  add_series(dv, DS_WM, 0, "J", "%s", "Wm");
  add_series(dv, DS_WF, 0, "J", "%s", "Wf");
  add_series(dv, DS_DS, 0, "J", "%s", "Dslip");
  add_series(dv, DS_EKIN, 0, "J", "%s", "Ekin");
  add_series(dv, DS_EPOT, 0, "J", "%s", "Epot");
  /* the vehicle's motion: its speed, acceleration, traction force and the
   * work against resistance and gradient; each slip controller's states */
  if (dv->sys.moving) {
    add_series(dv, DS_V, 0, "m/s", "%s", "v");
    add_series(dv, DS_A, 0, "m/s^2", "%s", "a");
    add_series(dv, DS_F, 0, "N", "%s", "F");
    add_series(dv, DS_WR, 0, "J", "%s", "Wres");
  }
  for (int k = 0; k < dv->sys.nctl; k++) {
    const struct ss_sys_ctl *K = &dv->sys.ctl[k];
    const char *nm = K->conv >= 0 ? d->converter[K->conv].name : d->motor[K->motor[0]].name;
    add_series(dv, DS_MA, k, "Nm", "%s.Ma", nm);
    add_series(dv, DS_XI, k, "m", "%s.xi", nm);
  }
}

static double series_value(const struct cmd_drive *dv, const ss_run *r, const dseries *x,
                           size_t k) {
  const ss_system *S = r->sys;
  const double *y = r->y + k * ss_run_stride(r);
  const signed char *md = r->mode + k * ss_run_contacts(r);
  int n = S->n;
  switch (x->kind) {
  case DS_T: return r->t[k];
  case DS_W: {
    return dv->net.g[x->idx] * ss_system_rate(S, dv->net.dof[x->idx], y);
  }
  case DS_TWIST:
  case DS_TORQUE: {
    const struct ss_sys_link *L = &S->link[x->idx];
    double e = L->ga * y[L->a] - (L->b >= 0 ? L->gb * y[L->b] : 0);
    double er = L->ga * y[n + L->a] - (L->b >= 0 ? L->gb * y[n + L->b] : 0);
    return x->kind == DS_TWIST ? e : L->k * e + L->c * er;
  }
  case DS_SLIP: return ss_system_slip(S, x->idx, y);
  case DS_MT:
  case DS_TAU: {
    int mode[SS_DRIVE_CONTACTS_MAX];
    double Mts[SS_DRIVE_CONTACTS_MAX];
    for (int c = 0; c < S->nc; c++) mode[c] = md[c];
    ss_system_torques(S, mode, y, Mts, NULL);
    double Mt = Mts[x->idx];
    const ss_params *p = &S->contact[x->idx].p;
    return x->kind == DS_MT ? Mt : Mt / (p->r * p->Q);
  }
  case DS_MODE: return md[x->idx];
  case DS_MOTOR: return ss_system_motor_torque(S, x->idx, y);
  case DS_WM: return y[S->i_wm];
  case DS_WF: return y[S->i_wf];
  case DS_DS: return y[S->i_ds];
  case DS_EKIN: return ss_system_kinetic(S, y);
  case DS_V: return y[S->i_v];
  case DS_WR: return y[S->i_wr];
  case DS_MA: return y[S->ctl[x->idx].i_ma];
  case DS_XI: return y[S->ctl[x->idx].i_xi];
  case DS_A:
  case DS_F: {
    int mode[SS_DRIVE_CONTACTS_MAX];
    for (int c = 0; c < S->nc; c++) mode[c] = md[c];
    double a, F = ss_system_torques(S, mode, y, NULL, &a);
    return x->kind == DS_A ? a : F;
  }
  default: return ss_system_elastic(S, y);
  }
}

static const dseries *find_series(const struct cmd_drive *dv, const char *name) {
  for (int i = 0; i < dv->nser; i++)
    if (strcmp(dv->ser[i].name, name) == 0) return &dv->ser[i];
  return NULL;
}

/* Series x of run r as an affine function of the run's state (the rates,
 * twists and elastic torques; what fatigue counts on the dense output);
 * 0 for the others. */
static int series_linear(const struct cmd_drive *dv, const ss_run *r, const dseries *x,
                         ss_lin_series *ls) {
  const ss_system *S = r->sys;
  int n = S->n;
  memset(ls, 0, sizeof *ls);
  if (x->kind == DS_W) {
    double g = dv->net.g[x->idx];
    int j = dv->net.dof[x->idx];
    ls->idx[ls->n] = n + j, ls->c[ls->n++] = g;
    if (S->moving) ls->idx[ls->n] = S->i_v, ls->c[ls->n++] = g * S->rhat[j];
    else ls->c0 = g * S->rho[j];
    return 1;
  }
  if (x->kind != DS_TWIST && x->kind != DS_TORQUE) return 0;
  const struct ss_sys_link *L = &S->link[x->idx];
  double fk = x->kind == DS_TWIST ? 1 : L->k;
  ls->idx[ls->n] = L->a, ls->c[ls->n++] = fk * L->ga;
  if (L->b >= 0) ls->idx[ls->n] = L->b, ls->c[ls->n++] = -fk * L->gb;
  if (x->kind == DS_TORQUE && L->c != 0) {
    ls->idx[ls->n] = n + L->a, ls->c[ls->n++] = L->c * L->ga;
    if (L->b >= 0) ls->idx[ls->n] = n + L->b, ls->c[ls->n++] = -L->c * L->gb;
  }
  return 1;
}

int cmd_drive_series_linear(const cmd_session *s, const ss_run *r, const char *name,
                            ss_lin_series *out) {
  const dseries *x = s->drv && r && r->sys ? find_series(s->drv, name) : NULL;
  return x && series_linear(s->drv, r, x, out);
}

/* The equations of dv->d with the session's friction treatment. */
static int rebuild(cmd_session *s, struct cmd_drive *dv, ss_error *e) {
  int rc = ss_drive_network(&dv->d, &dv->net, e);
  if (!rc) rc = ss_system_build_ctl(&dv->d, (int)s->p.friction, s->p.eps, &s->p, &dv->sys, e);
  if (!rc) make_series(dv);
  return rc;
}

static int run_drive_load(cmd_session *s, int argc, char **argv) {
  if (cmd_check_argc(s, argc, argv, 1, 1, "drive load NAME|FILE")) return CMD_ERR;
  if (strcmp(argv[1], "paper") == 0) {
    cmd_drive_free(s);
    if (!s->quiet)
      fprintf(s->out, "the session's drive: the paper's, from the parameter table\n");
    return CMD_OK;
  }
  struct cmd_drive *dv = calloc(1, sizeof *dv);
  if (!dv) return cmd_fail(s, -1, "out of memory");
  if (load_drive(s, 1, argv[1], &dv->d) != CMD_OK) {
    free(dv);
    return CMD_ERR;
  }
  ss_error e = {0};
  if (rebuild(s, dv, &e)) {
    free(dv);
    return cmd_fail(s, 1, "%s (the session's drive is unchanged)", e.msg);
  }
  snprintf(dv->source, sizeof dv->source, "%s", argv[1]);
  dv->loaded = dv->d;
  {
    char *abs = strchr(argv[1], '/') || strstr(argv[1], ".drive") ? realpath(argv[1], NULL) : NULL;
    snprintf(dv->replay, sizeof dv->replay, "%s", abs ? abs : argv[1]);
    free(abs);
  }
  cmd_drive_free(s);
  s->drv = dv;
  if (!s->quiet)
    cmd_say(s, 0, "the session's drive: %s%s%s, %d coordinates, %d states, %d contact%s "
            "(show lists its parameters and series; drive load paper returns to the "
            "parameter table)", dv->d.name, dv->d.title[0] ? ": " : "", dv->d.title,
            dv->sys.n, dv->sys.ny, dv->sys.nc, plural(dv->sys.nc));
  return CMD_OK;
}

const ss_drive *cmd_drive_desc(const cmd_session *s) { return s->drv ? &s->drv->d : NULL; }

const void *cmd_drive_series_find(const cmd_session *s, const char *name, const char **unit) {
  const dseries *x = s->drv ? find_series(s->drv, name) : NULL;
  if (x && unit) *unit = x->unit;
  return x;
}

double cmd_drive_series_value(const cmd_session *s, const void *series, const ss_run *r,
                              size_t k) {
  return series_value(s->drv, r, series, k);
}
const char *cmd_drive_source(const cmd_session *s) { return s->drv ? s->drv->source : NULL; }

/* The analyses that need a constant vehicle speed (steady states, cycles,
 * their branches and sweeps, basins of those attractors): on a drive whose
 * vehicle moves they refuse by name and offer the constant-speed drive
 * (1: refused, the message given). */
int cmd_drive_refuses(cmd_session *s, const char *command) {
  static const char *const constant[] = {"equilibria", "limitcycle", "sweep", "branch", "basin",
                                         NULL};
  if (!s->drv || !s->drv->d.vehicle.moving) return 0;
  for (int i = 0; constant[i]; i++)
    if (strcmp(constant[i], command) == 0) {
      /* the constant-speed drive, when there is one (parts that only the
       * vehicle's motion couples are separate drives at constant speed) */
      ss_drive *c = malloc(sizeof *c);
      ss_error e = {0};
      int ok = c != NULL;
      if (ok) {
        *c = s->drv->d;
        c->vehicle.moving = 0;
        ok = ss_drive_check(c, &e) == SS_OK;
      }
      free(c);
      char v[32];
      ss_format_double(s->drv->d.vehicle.v, v, sizeof v);
      if (ok)
        cmd_fail(s, 0, "%s needs a constant vehicle speed: drive %s's vehicle moves (vehicle "
                 "motion = moving); set vehicle.moving 0 for the same drive at the constant "
                 "speed v = %s m/s", command, s->drv->d.name, v);
      else
        cmd_fail(s, 0, "%s needs a constant vehicle speed: drive %s's vehicle moves (vehicle "
                 "motion = moving), and at a constant speed it is no one drive (%s): describe "
                 "one of its parts as a drive of its own to study it at constant speed",
                 command, s->drv->d.name, e.msg);
      return 1;
    }
  return 0;
}

/* The commands that work on a description (the others refuse by name). */
int cmd_drive_allows(const cmd_session *s, const char *command) {
  static const char *const ok[] = {"help", "load", "history", "echo", "version", "quit", "exit",
                                   "set", "show", "drive", "run", "events", "export", "plot",
                                   "save", "fatigue", "report", "equilibria", "branch", "sweep",
                                   "limitcycle", "basin", "control", "fit", "reset", "friction",
                                   "stats", "characteristic", "merge", "drop",
                                   "compare", NULL};
  if (!s->drv) return 1;
  for (int i = 0; ok[i]; i++)
    if (strcmp(ok[i], command) == 0) return 1;
  return 0;
}

/* The table's settings that apply to a description too: the solver's and
 * the friction treatment. */
static int solver_setting(const ss_param_info *pi) {
  return strcmp(pi->group, "solver") == 0 || strcmp(pi->name, "friction") == 0 ||
         strcmp(pi->name, "eps") == 0 || strcmp(pi->group, "control") == 0;
}

int cmd_drive_set(cmd_session *s, int argc, char **argv, int *handled) {
  *handled = 0;
  struct cmd_drive *dv = s->drv;
  if (!dv) return CMD_OK;
  ss_drive *d = malloc(sizeof *d);
  if (!d) return cmd_fail(s, -1, "out of memory");
  *d = dv->d;
  int ndrive = 0, ntable = 0;
  for (int i = 1; i < argc; i += 2) {
    ss_drive_ref r;
    ss_error e = {0};
    if (ss_drive_find(d, argv[i], &r, &e) == SS_OK) {
      ndrive++;
      if (i + 1 >= argc) {
        free(d);
        return cmd_fail(s, i, "missing value for %s; usage: %s", argv[i], s->cur_cmd->usage);
      }
      double x;
      char *end;
      x = strtod(argv[i + 1], &end);
      if (end == argv[i + 1] || *end) {
        const ss_drive_key *k = ss_drive_ref_key(d, &r);
        int u = k && k->unit[0];
        cmd_fail(s, i + 1, "%s: '%s' is not a number (%s%s)", argv[i], argv[i + 1],
                 u ? "in " : "a pure number", u ? k->unit : "");
        free(d);
        return CMD_ERR;
      }
      if (ss_drive_set(d, argv[i], x, &e)) {
        free(d);
        return cmd_fail(s, i + 1, "%s (nothing was changed)", e.msg);
      }
      continue;
    }
    const ss_param_info *pi = ss_param_find(argv[i]);
    if ((pi && solver_setting(pi)) || cmd_setting_find(argv[i])) { /* or display, pager, ... */
      ntable++;
      continue;
    }
    free(d);
    return cmd_fail(s, i, "%s is not a parameter of drive %s: %s; show lists its parameters, "
                    "drive load paper returns to the parameter table", argv[i], dv->d.name,
                    e.msg);
  }
  if (ndrive && ntable) {
    free(d);
    return cmd_fail(s, -1, "set the drive's parameters and the solver's settings in two set "
                    "commands (nothing was changed)");
  }
  if (!ndrive) { /* the solver's settings: the table's set */
    free(d);
    return CMD_OK;
  }
  struct cmd_drive *trial = malloc(sizeof *trial);
  ss_error e = {0};
  if (!trial) {
    free(d);
    return cmd_fail(s, -1, "out of memory");
  }
  memcpy(trial, dv, sizeof *trial);
  trial->d = *d;
  trial->run = NULL;
  free(d);
  if (rebuild(s, trial, &e)) {
    free(trial);
    return cmd_fail(s, -1, "%s (nothing was changed)", e.msg);
  }
  trial->run = dv->run;
  memcpy(dv, trial, sizeof *dv);
  free(trial);
  *handled = 1;
  return CMD_OK;
}

/* The description replaced by d (reset: the loaded values), its equations
 * rebuilt; on failure the session's drive is as it was. */
int cmd_drive_replace(cmd_session *s, const ss_drive *d, ss_error *e) {
  struct cmd_drive *dv = s->drv, *trial = dv ? malloc(sizeof *trial) : NULL;
  if (!trial) return ss_error_set(e, SS_ENOMEM, "out of memory");
  memcpy(trial, dv, sizeof *trial);
  trial->d = *d;
  int rc = rebuild(s, trial, e);
  if (!rc) memcpy(dv, trial, sizeof *dv);
  free(trial);
  return rc;
}

int cmd_drive_solver_setting(const ss_param_info *pi) { return solver_setting(pi); }
double cmd_drive_run_wall(const cmd_session *s) { return s->drv ? s->drv->run_wall : 0; }

static const char *const kind_word[] = {
    [SS_DE_INERTIA] = "inertia", [SS_DE_SHAFT] = "shaft", [SS_DE_GEAR] = "gear stage",
    [SS_DE_CONTACT] = "contact", [SS_DE_MOTOR] = "motor", [SS_DE_CONVERTER] = "converter"};

int cmd_drive_help(cmd_session *s, const char *topic) {
  const struct cmd_drive *dv = s->drv;
  if (!dv) return 0;
  const ss_drive *d = &dv->d;
  for (int i = 0; i < dv->nser; i++)
    if (dv->ser[i].kind != DS_T && strcmp(dv->ser[i].name, topic) == 0) {
      fprintf(s->out, "%s [%s]: a series of a run on drive %s (export and plot take it)\n",
              topic, dv->ser[i].unit[0] ? dv->ser[i].unit : "-", d->name);
      return 1;
    }
  ss_drive_ref r;
  ss_error e = {0};
  if (ss_drive_find(d, topic, &r, &e) != SS_OK) return 0;
  const ss_drive_key *key = ss_drive_ref_key(d, &r);
  const ss_drive_alias *al = NULL;
  for (int i = 0; i < d->n_aliases; i++)
    if (strcmp(d->alias[i].name, topic) == 0) al = &d->alias[i];
  char v[32], lo[32], hi[32];
  double x = ss_drive_get(d, topic, &e);
  ss_sbuf sb = SS_SBUF_INIT;
  ss_sb_printf(&sb, "%s [%s]: %s", topic, key && key->unit[0] ? key->unit : "-",
               key ? key->desc : "");
  if (al) {
    ss_sb_printf(&sb, "; an alias of drive %s for", d->name);
    for (int k = 0; k < al->n; k++)
      ss_sb_printf(&sb, " %s.%s", ss_drive_ref_element(d, &al->ref[k]),
                   ss_drive_ref_key(d, &al->ref[k])->key);
  } else if (r.kind >= 0 && r.kind <= SS_DE_CONVERTER && kind_word[r.kind]) {
    ss_sb_printf(&sb, " of %s %s of drive %s", kind_word[r.kind], ss_drive_ref_element(d, &r),
                 d->name);
  }
  if (!e.code) ss_sb_printf(&sb, " (now %s", ss_format_double(x, v, sizeof v));
  if (key)
    ss_sb_printf(&sb, "%saccepted %c%s, %s]", e.code ? " (" : "; ", key->min_open ? '(' : '[',
                 ss_format_double(key->min, lo, sizeof lo), ss_format_double(key->max, hi, sizeof hi));
  ss_sb_printf(&sb, "%s; set %s VALUE changes it", !e.code || key ? ")" : "", topic);
  cmd_say(s, 0, "%s", ss_sb_str(&sb));
  ss_sb_free(&sb);
  return 1;
}

int cmd_drive_knows(const cmd_session *s, const char *name) {
  ss_drive_ref r;
  ss_error e = {0};
  return session_drive(s) && ss_drive_find(session_drive(s), name, &r, &e) == SS_OK;
}

const char *cmd_drive_name(const cmd_session *s) {
  return session_drive(s) ? session_drive(s)->name : "paper";
}

int cmd_drive_show_param(cmd_session *s, const char *name) {
  const ss_drive *d = session_drive(s);
  ss_drive_ref r;
  ss_error e = {0};
  if (!d || ss_drive_find(d, name, &r, &e) != SS_OK) return 0;
  const ss_drive_key *key = ss_drive_ref_key(d, &r);
  double x = ss_drive_get(d, name, &e);
  char v[32], lo[32], hi[32];
  if (e.code) {
    fprintf(s->out, "%s: %s\n", name, e.msg);
    return 1;
  }
  fprintf(s->out, "%s = %s%s%s\n", name, ss_format_double(x, v, sizeof v),
          key && key->unit[0] ? " " : "", key ? key->unit : "");
  if (key)
    fprintf(s->out, "  %s; accepted %c%s, %s]\n", key->desc, key->min_open ? '(' : '[',
            ss_format_double(key->min, lo, sizeof lo), ss_format_double(key->max, hi, sizeof hi));
  return 1;
}

/* Every parameter of d with its key, in the order of the file: f(ctx, name,
 * key, value) for each that has a value (a rigid gear's k has none). */
static void each_param(const ss_drive *d,
                       void (*f)(void *ctx, const char *name, const ss_drive_key *key, double x),
                       void *ctx) {
  static const int kinds[] = {SS_DE_INERTIA, SS_DE_SHAFT, SS_DE_GEAR, SS_DE_CONTACT, SS_DE_MOTOR,
                              SS_DE_CONVERTER};
  for (int ki = 0; ki < 6; ki++) {
    int kind = kinds[ki], count = kind == SS_DE_INERTIA    ? d->n_inertias
                                 : kind == SS_DE_CONTACT   ? d->n_contacts
                                 : kind == SS_DE_MOTOR     ? d->n_motors
                                 : kind == SS_DE_CONVERTER ? d->n_converters
                                                           : d->n_links;
    for (int i = 0; i < count; i++) {
      if ((kind == SS_DE_SHAFT || kind == SS_DE_GEAR) && d->link[i].kind != kind) continue;
      int nk, nl = 0;
      const ss_drive_key *keys = ss_drive_keys(kind, &nk), *lk = NULL;
      if (kind == SS_DE_CONTACT && d->contact[i].law != SS_DLAW_TABLE)
        lk = ss_drive_law_keys(d->contact[i].law, &nl);
      for (int k = 0; k < nk + nl; k++) {
        const ss_drive_key *key = k < nk ? &keys[k] : &lk[k - nk];
        char name[96];
        snprintf(name, sizeof name, "%s.%s", ss_drive_ref_element(d, &(ss_drive_ref){kind, i, 0}),
                 key->key);
        ss_error e = {0};
        double x = ss_drive_get(d, name, &e);
        if (!e.code) f(ctx, name, key, x);
      }
    }
  }
}

static void param_row(void *ctx, const char *name, const ss_drive_key *key, double x) {
  char v[32], lo[32], hi[32], acc[80];
  snprintf(acc, sizeof acc, "%c%s, %s]", key->min_open ? '(' : '[',
           ss_format_double(key->min, lo, sizeof lo), ss_format_double(key->max, hi, sizeof hi));
  const char *row[] = {name, ss_format_double(x, v, sizeof v), key->unit, acc, key->desc};
  cmd_table_row(ctx, row);
}

struct name_sink {
  void (*add)(void *ctx, const char *word);
  void *ctx;
};

static void param_name(void *ctx, const char *name, const ss_drive_key *key, double x) {
  (void)key, (void)x;
  struct name_sink *k = ctx;
  k->add(k->ctx, name);
}

int cmd_drive_series_names(const cmd_session *s, int torque_only,
                           void (*add)(void *ctx, const char *word), void *ctx) {
  const struct cmd_drive *dv = s->drv;
  if (!dv) return 0;
  for (int i = 0; i < dv->nser; i++)
    if (dv->ser[i].kind != DS_T && (!torque_only || strcmp(dv->ser[i].unit, "Nm") == 0))
      add(ctx, dv->ser[i].name);
  return 1;
}

int cmd_drive_param_names(const cmd_session *s, void (*add)(void *ctx, const char *word),
                          void *ctx) {
  const ss_drive *d = session_drive(s);
  if (!d) return 0;
  struct name_sink k = {add, ctx};
  each_param(d, param_name, &k);
  for (int i = 0; i < d->n_aliases; i++) add(ctx, d->alias[i].name);
  return 1;
}

void cmd_drive_show(cmd_session *s) {
  const struct cmd_drive *dv = s->drv;
  const ss_drive *d = &dv->d;
  fprintf(s->out, "drive %s (drive load %s): its parameters (set ELEMENT.KEY VALUE, SI units)\n",
          d->name, dv->source);
  const char *head[] = {"name", "value", "unit", "accepted", "meaning"};
  cmd_table t;
  cmd_table_init(&t, 5, head, NULL, "lrlll");
  each_param(d, param_row, &t);
  cmd_table_show(s, &t, 2);
  cmd_table_free(&t);
  if (d->n_aliases) {
    fprintf(s->out, "  aliases:");
    for (int i = 0; i < d->n_aliases; i++) fprintf(s->out, " %s", d->alias[i].name);
    fputc('\n', s->out);
  }
  fprintf(s->out, "  vehicle.v = %.10g m/s", d->vehicle.v);
  if (d->vehicle.moving || d->vehicle.mass > 0) {
    const ss_drive_vehicle *v = &d->vehicle;
    fprintf(s->out, "%s, vehicle.moving = %g, .mass = %.10g kg,\n  .A = %.10g N, .B = %.10g "
            "Ns/m, .C = %.10g Ns^2/m^2, .grade = %.10g permille", v->moving ? " (the start)" : "",
            v->moving, v->mass, v->A, v->B, v->C, v->grade);
  }
  for (int k = 0; k < dv->sys.nctl; k++) {
    const struct ss_sys_ctl *K = &dv->sys.ctl[k];
    fprintf(s->out, "%s slip controller on %s", k ? "," : "\n ",
            K->conv >= 0 ? d->converter[K->conv].name : d->motor[K->motor[0]].name);
  }
  if (dv->sys.nctl) fprintf(s->out, " (gains: the table's ctl_*)");
  fprintf(s->out, "\n  series of a run (export FILE.csv SERIES...):");
  for (int i = 0, col = 80; i < dv->nser; i++) {
    int w = (int)strlen(dv->ser[i].name) + 1;
    if (col + w > 78) fprintf(s->out, "\n   "), col = 3;
    fprintf(s->out, " %s", dv->ser[i].name);
    col += w;
  }
  fputc('\n', s->out);
}

static const char *mode_word(int m) {
  return m == SS_STUCK ? "stuck" : m == SS_FORWARD ? "forward" : "backward";
}

int cmd_drive_run(cmd_session *s, double T) {
  struct cmd_drive *dv = s->drv;
  ss_error e = {0};
  if (rebuild(s, dv, &e)) return cmd_fail(s, -1, "%s", e.msg);
  cmd_progress pc;
  cmd_progress_start(&pc, s, "run", "s simulated", T / SS_RUN_PARTS);
  double t0 = cmd_now_s();
  ss_run *run = NULL;
  int rc = ss_sys_simulate(&dv->sys, &s->p, NULL, T, s->stop,
                           cmd_progress_on(s) ? cmd_progress_show : NULL, &pc, &run, &e);
  double wall = cmd_now_s() - t0;
  cmd_progress_end(&pc);
  if (!run) return cmd_fail(s, -1, "%s", e.msg);
  if (!cmd_drive_held(s, dv->run)) ss_run_free(dv->run); /* else a named result's */
  dv->run = run;
  dv->run_wall = wall;
  dv->run_d = dv->d;
  char a[32];
  if (!s->quiet) {
    fprintf(s->out, "run %s s on drive %s: %zu output points%s in %.3g s wall\n",
            ss_format_double(T, a, sizeof a), dv->d.name, run->n,
            run->partial ? ", PARTIAL" : "", wall);
    for (int c = 0; c < dv->sys.nc; c++) {
      long n[6] = {0};
      for (size_t i = 0; i < run->nev; i++)
        if (run->ev[i].wheel == c && run->ev[i].kind >= 1 && run->ev[i].kind <= 5) n[run->ev[i].kind]++;
      fprintf(s->out, "  contact %s: %ld stick, %ld break-away, %ld through zero; final mode %s\n",
              dv->d.contact[c].name, n[SS_EV_STICK], n[SS_EV_BREAK], n[SS_EV_THROUGH],
              mode_word(run->sys_end.mode[c]));
    }
    fprintf(s->out, "  integrator: %ld steps, %ld rhs, %ld Jacobians, %ld restarts\n",
            run->st.steps, run->st.rhs_evals, run->st.jac_evals, run->st.restarts);
  }
  if (rc == SS_EINTR) {
    cmd_fail(s, -1, "%s", e.msg);
    return CMD_INTR;
  }
  if (rc != SS_OK) return cmd_fail(s, -1, "%s", e.msg);
  return CMD_OK;
}

int cmd_drive_events(cmd_session *s, long nmax) {
  const struct cmd_drive *dv = s->drv;
  if (!dv->run) return cmd_fail(s, -1, "no run on drive %s yet: run T first", dv->d.name);
  static const char *const kinds[] = {"?", "stick", "break-away", "through-zero", "arm", "overshoot"};
  const ss_run *r = dv->run;
  const char *head[] = {"t", "contact", "event", "from", "to"};
  const char *unit[] = {"s", "", "", "", ""};
  cmd_table t;
  cmd_table_init(&t, 5, head, unit, "rllll");
  for (size_t i = 0; i < r->nev && (nmax < 0 || (long)i < nmax); i++) {
    char tt[40];
    const ss_event *ev = &r->ev[i];
    const char *row[] = {cmd_fmt(ev->t, tt, sizeof tt), dv->d.contact[ev->wheel].name,
                         kinds[ev->kind >= 1 && ev->kind <= 5 ? ev->kind : 0],
                         mode_word(ev->from), mode_word(ev->to)};
    cmd_table_row(&t, row);
  }
  fprintf(s->out, "%zu events on drive %s\n", r->nev, dv->d.name);
  cmd_table_show(s, &t, 2);
  cmd_table_free(&t);
  return CMD_OK;
}

typedef struct dexport {
  const struct cmd_drive *dv;
  const dseries *ser[DS_MAX];
  int n;
} dexport;

static int write_dcsv(FILE *f, void *ud) {
  const dexport *x = ud;
  const ss_run *r = x->dv->run;
  for (int j = 0; j < x->n; j++)
    fprintf(f, "%s%s%s%s%s", j ? "," : "", x->ser[j]->name, *x->ser[j]->unit ? " [" : "",
            x->ser[j]->unit, *x->ser[j]->unit ? "]" : "");
  fputc('\n', f);
  char buf[40];
  for (size_t k = 0; k < r->n; k++) {
    for (int j = 0; j < x->n; j++) {
      if (j) fputc(',', f);
      fputs(cmd_fmt(series_value(x->dv, r, x->ser[j], k), buf, sizeof buf), f);
    }
    if (fputc('\n', f) == EOF) return -1;
  }
  return ferror(f) ? -1 : 0;
}

int cmd_drive_export(cmd_session *s, int argc, char **argv) {
  const struct cmd_drive *dv = s->drv;
  for (int i = 2; i < argc; i++) /* of NAME: a named result instead of the last run */
    if (strcmp(argv[i], "of") == 0) {
      if (i + 1 >= argc)
        return cmd_fail(s, i, "missing the NAME of a result after 'of' (show results lists "
                              "them); usage: %s", s->cur_cmd->usage);
      if (i + 2 < argc)
        return cmd_fail(s, i + 2, "unexpected '%s': export writes one result; usage: %s",
                        argv[i + 2], s->cur_cmd->usage);
      const cmd_result *r = cmd_arg_result(s, argv, i + 1, NULL);
      if (!r) return CMD_ERR;
      return cmd_drive_export_result(s, argc, argv, i, r);
    }
  dexport *x = calloc(1, sizeof *x);
  if (!x) return cmd_fail(s, -1, "out of memory");
  x->dv = dv;
  if (argc == 2) {
    for (int i = 0; i < dv->nser; i++) x->ser[x->n++] = &dv->ser[i];
  } else {
    int has_t = 0;
    for (int i = 2; i < argc; i++) has_t |= strcmp(argv[i], "t") == 0;
    if (!has_t) x->ser[x->n++] = &dv->ser[0];
    for (int i = 2; i < argc && x->n < DS_MAX; i++) {
      const dseries *d = find_series(dv, argv[i]);
      if (!d) {
        free(x);
        return cmd_fail(s, i, "'%s' is not a series of drive %s: show lists them", argv[i],
                        dv->d.name);
      }
      x->ser[x->n++] = d;
    }
  }
  if (!dv->run) {
    free(x);
    return cmd_fail(s, -1, "no run on drive %s yet: run T first", dv->d.name);
  }
  int to_stdout = cmd_is_stdout(argv[1]);
  if (to_stdout) cmd_data_to_stdout(s);
  int rc = cmd_write_atomic(s, 1, argv[1], write_dcsv, x);
  if (!rc && !to_stdout && !s->quiet)
    fprintf(s->out, "wrote %s: %zu rows of %d columns (drive %s)\n", argv[1], dv->run->n, x->n,
            dv->d.name);
  free(x);
  return rc ? CMD_ERR : CMD_OK;
}

/* ---- What the other commands read (cmd_drive.h) ------------------------------ */

const ss_drive *cmd_drive_loaded(const cmd_session *s) { return s->drv ? &s->drv->loaded : NULL; }
const ss_run *cmd_drive_last_run(const cmd_session *s) { return s->drv ? s->drv->run : NULL; }

int cmd_drive_contact_color(int c) {
  static const int pal[] = {SS_COLOR_BLUE,   SS_COLOR_VERMILLION, SS_COLOR_SKYBLUE,
                            SS_COLOR_ORANGE, SS_COLOR_PURPLE,     SS_COLOR_GREEN,
                            SS_COLOR_BLACK,  SS_COLOR_GREY};
  return pal[c % 8];
}

static void dser_of(const struct cmd_drive *dv, const dseries *x, cmd_dser *out) {
  const ss_drive *d = &dv->d;
  out->name = x->name;
  out->unit = x->unit;
  out->link = -1;
  out->torque = 0;
  out->color = SS_COLOR_BLACK;
  const char *what = "";
  switch (x->kind) {
  case DS_T: what = "time"; break;
  case DS_W:
    snprintf(out->desc, sizeof out->desc, "rate of inertia %s", d->inertia[x->idx].name);
    for (int m = 0; m < d->n_motors; m++)
      if (d->motor[m].node == x->idx) out->color = SS_COLOR_GREEN;
    for (int c = d->n_contacts - 1; c >= 0; c--)
      if (d->contact[c].node == x->idx) out->color = cmd_drive_contact_color(c);
    return;
  case DS_TWIST:
  case DS_TORQUE: {
    const ss_drive_link *l = &d->link[dv->link_of[x->idx]];
    out->link = dv->link_of[x->idx];
    out->torque = x->kind == DS_TORQUE;
    out->color = l->kind == SS_DE_GEAR ? SS_COLOR_GREEN : SS_COLOR_PURPLE;
    snprintf(out->desc, sizeof out->desc, "%s of %s %s", x->kind == DS_TWIST ? "twist" : "torque",
             l->kind == SS_DE_GEAR ? "gear stage" : "shaft", l->name);
    return;
  }
  case DS_SLIP: what = "slip velocity"; break;
  case DS_TAU: what = "adhesion coefficient"; break;
  case DS_MT: what = "friction torque"; break;
  case DS_MODE: what = "mode (-1 backward, 0 stuck, 1 forward)"; break;
  case DS_MOTOR:
    out->color = SS_COLOR_ORANGE;
    snprintf(out->desc, sizeof out->desc, "torque of motor %s", d->motor[x->idx].name);
    return;
  case DS_WM: out->color = SS_COLOR_ORANGE; what = "work of the motors"; break;
  case DS_WF: out->color = SS_COLOR_SKYBLUE; what = "work of the friction torques"; break;
  case DS_DS: out->color = SS_COLOR_VERMILLION; what = "energy dissipated in slip"; break;
  case DS_EKIN: out->color = SS_COLOR_BLUE; what = "kinetic energy"; break;
  default: out->color = SS_COLOR_PURPLE; what = "elastic energy"; break;
  }
  if (x->kind >= DS_SLIP && x->kind <= DS_MODE) {
    out->color = cmd_drive_contact_color(x->idx);
    snprintf(out->desc, sizeof out->desc, "%s of contact %s", what, d->contact[x->idx].name);
  } else {
    snprintf(out->desc, sizeof out->desc, "%s", what);
  }
}

int cmd_drive_dser_find(const cmd_session *s, const char *name, cmd_dser *out) {
  const dseries *x = s->drv ? find_series(s->drv, name) : NULL;
  if (x && out) dser_of(s->drv, x, out);
  return x != NULL;
}

int cmd_drive_series_at(const cmd_session *s, int i, cmd_dser *out) {
  if (!s->drv || i < 0 || i >= s->drv->nser) return 0;
  dser_of(s->drv, &s->drv->ser[i], out);
  return 1;
}

void cmd_drive_series_fill(const cmd_session *s, const ss_run *r, const char *name, double *out) {
  const dseries *x = find_series(s->drv, name);
  for (size_t k = 0; k < r->n; k++) out[k] = x ? series_value(s->drv, r, x, k) : NAN;
}

void cmd_drive_changed(const cmd_session *s, ss_sbuf *sb) {
  if (s->drv) cmd_drive_diff(&s->drv->loaded, &s->drv->d, sb, ", ", " = ");
}

const ss_drive *cmd_drive_run_desc(const cmd_session *s) {
  return s->drv && s->drv->run ? &s->drv->run_d : NULL;
}
const char *cmd_drive_replay(const cmd_session *s) { return s->drv ? s->drv->replay : NULL; }

void cmd_drive_diff(const ss_drive *from, const ss_drive *to, ss_sbuf *sb, const char *sep,
                    const char *eq) {
  static const int kinds[] = {SS_DE_INERTIA, SS_DE_SHAFT, SS_DE_GEAR, SS_DE_CONTACT,
                              SS_DE_MOTOR, SS_DE_VEHICLE, SS_DE_CONVERTER};
  int first = 1;
  for (int ki = 0; ki < 7; ki++) {
    int kind = kinds[ki];
    int count = kind == SS_DE_INERTIA ? to->n_inertias : kind == SS_DE_CONTACT ? to->n_contacts
                : kind == SS_DE_MOTOR ? to->n_motors : kind == SS_DE_VEHICLE ? 1
                : kind == SS_DE_CONVERTER ? to->n_converters : to->n_links;
    for (int i = 0; i < count; i++) {
      if ((kind == SS_DE_SHAFT || kind == SS_DE_GEAR) && to->link[i].kind != kind) continue;
      int nk, nl = 0;
      const ss_drive_key *keys = ss_drive_keys(kind, &nk), *lk = NULL;
      if (kind == SS_DE_CONTACT) lk = ss_drive_law_keys(to->contact[i].law, &nl);
      for (int k = 0; k < nk + nl; k++) {
        const ss_drive_key *key = k < nk ? &keys[k] : &lk[k - nk];
        char name[96], v[32];
        snprintf(name, sizeof name, "%s.%s",
                 ss_drive_ref_element(to, &(ss_drive_ref){kind, i, 0}), key->key);
        ss_error e1 = {0}, e2 = {0};
        double now = ss_drive_get(to, name, &e1), was = ss_drive_get(from, name, &e2);
        if (e1.code || e2.code || now == was) continue;
        ss_sb_printf(sb, "%s%s%s%s", first ? "" : sep, name, eq, ss_format_double(now, v, sizeof v));
        first = 0;
      }
    }
  }
}

void cmd_drive_compose(const cmd_session *s, const ss_run *r, const char *changed,
                       ss_compose_drive *cd) {
  const ss_drive *d = &s->drv->d;
  memset(cd, 0, sizeof *cd);
  cd->run = r;
  cd->drive = d->name;
  cd->title = d->title;
  cd->changed = changed;
  cd->ncontacts = d->n_contacts;
  for (int c = 0; c < d->n_contacts; c++) {
    cd->contact[c] = d->contact[c].name;
    cd->contact_color[c] = cmd_drive_contact_color(c);
  }
}


/* drive save FILE: the session's drive as a description (the paper's from
 * the parameter table when none is loaded), with the values set since. */
static int write_drive(FILE *f, void *ctx) {
  ss_sbuf sb = SS_SBUF_INIT;
  ss_drive_write(ctx, &sb);
  const char *text = ss_sb_str(&sb);
  size_t n = strlen(text);
  int rc = fputs(text, f) < 0 || (n && text[n - 1] != '\n' && fputc('\n', f) == EOF) ? -1 : 0;
  ss_sb_free(&sb);
  return rc;
}

static int run_drive_save(cmd_session *s, int argc, char **argv) {
  if (cmd_check_argc(s, argc, argv, 1, 1, "drive save FILE")) return CMD_ERR;
  ss_drive *d = malloc(sizeof *d);
  if (!d) return cmd_fail(s, -1, "out of memory");
  if (session_drive(s))
    *d = *session_drive(s);
  else
    ss_drive_from_params(&s->p, d);
  int rc = cmd_write_atomic(s, 1, argv[1], write_drive, d);
  if (!rc && !s->quiet)
    fprintf(s->out, "wrote %s: drive %s (drive load %s reads it back)\n", argv[1], d->name,
            argv[1]);
  free(d);
  return rc ? CMD_ERR : CMD_OK;
}

static const char *const drive_subs[] = {"list", "show", "load", "save", NULL};

static int run_drive(cmd_session *s, int argc, char **argv) {
  if (argc < 2)
    return cmd_fail(s, -1, "drive needs list, show, load or save: drive list, drive show "
                    "[NAME|FILE], drive load NAME|FILE|paper, drive save FILE");
  if (strcmp(argv[1], "list") == 0) return run_drive_list(s, argc - 1, argv + 1);
  if (strcmp(argv[1], "show") == 0) return run_drive_show(s, argc - 1, argv + 1);
  if (strcmp(argv[1], "load") == 0) return run_drive_load(s, argc - 1, argv + 1);
  if (strcmp(argv[1], "save") == 0) return run_drive_save(s, argc - 1, argv + 1);
  return cmd_fail(s, 1, "'%s' is not a drive command: accepted list, show, load, save", argv[1]);
}

static const cmd_def cmds[] = {
    {"drive", "drive list | show [NAME|FILE] | load NAME|FILE|paper | save FILE",
     "drive descriptions: list them, show one's network and modes, load, save",
     "A drive is described as a torsional network in a text file, *.drive\n"
     "(share/drives/paper.drive shows the format): inertias, shafts and gear\n"
     "stages between them, wheel-rail contacts with their own friction law,\n"
     "motors, converters and the vehicle, every value with its unit.\n"
     "  drive list            the shipped descriptions, one line each\n"
     "  drive show            the session's drive: the loaded one with the values\n"
     "                        set since, or the paper's from the parameters\n"
     "                        k1, kr, u, I, Ip, Ir, Q, r, v, M0, Km, c1, cr\n"
     "  drive save FILE       writes the session's drive as a description that\n"
     "                        drive load FILE reads back (values set included)\n"
     "  drive show NAME|FILE  a shipped description or a file: its elements,\n"
     "                        its size, and the natural frequencies and\n"
     "                        damping ratios of its linear network with the\n"
     "                        contacts sliding (no friction slope) and stuck\n"
     "                        (each contact's wheel held at rolling speed), and\n"
     "                        its sliding steady states at constant speed with\n"
     "                        their stability (one-part drives)\n"
     "  drive load NAME|FILE  makes the description the session's drive: set\n"
     "                        ELEMENT.KEY VALUE (or one of its aliases) sets its\n"
     "                        parameters in SI units, show lists them with their\n"
     "                        ranges and the series of a run, and run, events\n"
     "                        and export work on it, the series named from the\n"
     "                        description (w.INERTIA, LINK.twist, LINK.M,\n"
     "                        CONTACT.s .tau .Mt .mode, MOTOR.M, Wm Wf Dslip Ekin\n"
     "                        Epot); plot time and plot phase draw them, each\n"
     "                        contact's stick phases shaded; save replays the\n"
     "                        drive, its parameters and its last run; fatigue\n"
     "                        counts LINK.M; report is about the description;\n"
     "                        equilibria, branch steady and hopf, sweep,\n"
     "                        limitcycle (its section by contact or inertia\n"
     "                        name), reset, friction, stats, characteristic\n"
     "                        (per contact), merge and plot friction,\n"
     "                        characteristic, multipliers work on it; run T as\n"
     "                        NAME and limitcycle ... as NAME keep results\n"
     "                        (show results, compare, plot ... of, export ...\n"
     "                        of, drop, save).  The other analyses work on the\n"
     "                        paper's drive only so far and say so.  A file\n"
     "                        that does not load leaves the session's drive as\n"
     "                        it was.\n"     "  drive load paper      the paper's drive of the parameter table again\n"
     "A file is checked as it is read: units, ranges, names, and the structure\n"
     "(a rigid gear loop, an inertia with no path to a contact or motor, a\n"
     "network in pieces); errors name FILE:LINE:COL.\n"
     "Example:\n"
     "  drive show quill\n"
     "  drive load quill; set coupling.c 5000; run 1; export q.csv w.wheel1 coupling.M\n"
     "  drive load quill; run 1; plot time w.wheel1 | coupling.M to quill.png\n",
     run_drive, drive_subs, CMD_ARG_FILE, NULL},
    {NULL, NULL, NULL, NULL, NULL, NULL, 0, NULL}};

const cmd_family cmd_family_drive = {"drive", "Drive descriptions", cmds};

/* ---- The loaded description for the analyses (limitcycle) -------------------- */

int cmd_drive_system(cmd_session *s, const ss_system **sys, const ss_drive **d, ss_error *e) {
  struct cmd_drive *dv = s->drv;
  if (!dv) return ss_error_set(e, SS_EINVAL, "no description is loaded");
  int rc = rebuild(s, dv, e);
  if (rc) return rc;
  *sys = &dv->sys;
  *d = &dv->d;
  return SS_OK;
}

int cmd_drive_quantities(const cmd_session *s, ss_quantity *q, int max) {
  const struct cmd_drive *dv = s->drv;
  int n = 0;
  for (int i = 0; dv && i < dv->nser && n < max; i++) {
    const dseries *x = &dv->ser[i];
    ss_quantity *o = &q[n];
    o->name = x->name, o->unit = x->unit, o->idx = x->idx, o->g = 1;
    switch (x->kind) {
    case DS_W:
      o->kind = SS_QTY_RATE, o->idx = dv->net.dof[x->idx], o->g = dv->net.g[x->idx];
      break;
    case DS_TWIST: o->kind = SS_QTY_TWIST; break;
    case DS_TORQUE: o->kind = SS_QTY_TORQUE; break;
    case DS_SLIP: o->kind = SS_QTY_SLIP; break;
    case DS_TAU: o->kind = SS_QTY_TAU; break;
    case DS_MT: o->kind = SS_QTY_MT; break;
    case DS_MOTOR: o->kind = SS_QTY_MOTOR; break;
    default: continue; /* t, the modes and the energies: not a cycle's series */
    }
    n++;
  }
  return n;
}

int cmd_drive_inertia(const cmd_session *s, const char *name, int *dof, double *g) {
  const struct cmd_drive *dv = s->drv;
  for (int i = 0; dv && i < dv->d.n_inertias; i++)
    if (strcmp(dv->d.inertia[i].name, name) == 0) {
      *dof = dv->net.dof[i];
      *g = dv->net.g[i];
      return i;
    }
  return -1;
}


/* ---- Copies of the drive for named results (cmd_drive_named.c) ---------------- */

struct cmd_drive *cmd_drive_copy(const cmd_session *s, const ss_run *run) {
  struct cmd_drive *c = s->drv ? malloc(sizeof *c) : NULL;
  if (!c) return NULL;
  *c = *s->drv;
  c->run = (ss_run *)run; /* the result's: the copy does not free it */
  if (run && run == s->drv->run) c->d = s->drv->run_d;
  return c;
}

int cmd_dv_nseries(const struct cmd_drive *dv) { return dv->nser; }
size_t cmd_drive_copy_bytes(void) { return sizeof(struct cmd_drive); }
const struct cmd_drive *cmd_drive_session(const cmd_session *s) { return s->drv; }
const ss_drive *cmd_dv_desc(const struct cmd_drive *dv) { return &dv->d; }
const ss_drive *cmd_dv_loaded(const struct cmd_drive *dv) { return &dv->loaded; }
const char *cmd_dv_replay(const struct cmd_drive *dv) { return dv->replay; }
const char *cmd_dv_source(const struct cmd_drive *dv) { return dv->source; }

int cmd_dv_dser_find(const struct cmd_drive *dv, const char *name, cmd_dser *out) {
  const dseries *x = find_series(dv, name);
  if (x && out) dser_of(dv, x, out);
  return x != NULL;
}

int cmd_dv_series_at(const struct cmd_drive *dv, int i, cmd_dser *out) {
  if (i < 0 || i >= dv->nser) return 0;
  dser_of(dv, &dv->ser[i], out);
  return 1;
}

void cmd_dv_series_fill(const struct cmd_drive *dv, const ss_run *r, const char *name,
                        double *out) {
  const dseries *x = find_series(dv, name);
  for (size_t k = 0; k < r->n; k++) out[k] = x ? series_value(dv, r, x, k) : NAN;
}

int cmd_dv_write_csv(FILE *f, const struct cmd_drive *dv, const char *const *names, int n) {
  dexport *x = calloc(1, sizeof *x);
  if (!x) return -1;
  x->dv = dv;
  if (n == 0)
    for (int i = 0; i < dv->nser; i++) x->ser[x->n++] = &dv->ser[i];
  int has_t = 0;
  for (int i = 0; i < n; i++) has_t |= strcmp(names[i], "t") == 0;
  if (n && !has_t) x->ser[x->n++] = &dv->ser[0];
  for (int i = 0; i < n && x->n < DS_MAX; i++) {
    const dseries *d = find_series(dv, names[i]);
    if (d) x->ser[x->n++] = d;
  }
  int rc = write_dcsv(f, x);
  free(x);
  return rc;
}

void cmd_drive_each_param(const ss_drive *d,
                          void (*f)(void *ctx, const char *name, const ss_drive_key *key, double x),
                          void *ctx) {
  each_param(d, f, ctx);
}
