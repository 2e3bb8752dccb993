/* The drive commands: `drive list` (the shipped descriptions) and `drive
 * show [NAME|FILE]` (a description's elements, its size and the modes of its
 * linear network with the contacts sliding and stuck).  The descriptions and
 * the network are the model layer's (stickslip/drive.h); until the
 * simulation runs on descriptions, the session's drive is the paper's, built
 * from the parameter table. */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cmd.h"
#include "cmd_args.h"
#include "cmd_paths.h"
#include "stickslip/drive.h"
#include "stickslip/io.h"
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
    static const char *const laws[] = {"paper", "polach", "table"};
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
                           q->stable ? "stable" : "unstable"};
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

static int run_drive_show(cmd_session *s, int argc, char **argv) {
  if (cmd_check_argc(s, argc, argv, 0, 1, "drive show [NAME|FILE]")) return CMD_ERR;
  ss_drive *d = malloc(sizeof *d);
  if (!d) return cmd_fail(s, -1, "out of memory");
  if (argc == 2) {
    if (load_drive(s, 1, argv[1], d) != CMD_OK) {
      free(d);
      return CMD_ERR;
    }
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
          argc == 2 ? "" : " (the session's drive: the parameter table)");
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

static const char *const drive_subs[] = {"list", "show", NULL};

static int run_drive(cmd_session *s, int argc, char **argv) {
  if (argc < 2) return cmd_fail(s, -1, "drive needs list or show: drive list, drive show [NAME|FILE]");
  if (strcmp(argv[1], "list") == 0) return run_drive_list(s, argc - 1, argv + 1);
  if (strcmp(argv[1], "show") == 0) return run_drive_show(s, argc - 1, argv + 1);
  return cmd_fail(s, 1, "'%s' is not a drive command: accepted list, show", argv[1]);
}

static const cmd_def cmds[] = {
    {"drive", "drive list | drive show [NAME|FILE]",
     "drive descriptions: the shipped ones, and a description's network and modes",
     "A drive is described as a torsional network in a text file, *.drive\n"
     "(share/drives/paper.drive shows the format): inertias, shafts and gear\n"
     "stages between them, wheel-rail contacts with their own friction law,\n"
     "motors, converters and the vehicle, every value with its unit.\n"
     "  drive list            the shipped descriptions, one line each\n"
     "  drive show            the session's drive (the paper's, from the\n"
     "                        parameters k1, kr, u, I, Ip, Ir, Q, r, v, M0, Km)\n"
     "  drive show NAME|FILE  a shipped description or a file: its elements,\n"
     "                        its size, and the natural frequencies and\n"
     "                        damping ratios of its linear network with the\n"
     "                        contacts sliding (no friction slope) and stuck\n"
     "                        (each contact's wheel held at rolling speed), and\n"
     "                        its sliding steady states at constant speed with\n"
     "                        their stability (one-part drives)\n"
     "A file is checked as it is read: units, ranges, names, and the structure\n"
     "(a rigid gear loop, an inertia with no path to a contact or motor, a\n"
     "network in pieces); errors name FILE:LINE:COL.  The transients and\n"
     "analyses still run on the paper's drive of the parameter table.\n"
     "Example:\n"
     "  drive show quill\n",
     run_drive, drive_subs, CMD_ARG_FILE, NULL},
    {NULL, NULL, NULL, NULL, NULL, NULL, 0, NULL}};

const cmd_family cmd_family_drive = {"drive", "Drive descriptions", cmds};
