/* Parameter commands: set, show, reset.  All of them read the one parameter
 * table of the model layer (model.h); nothing is listed here twice. */
#include <math.h>
#include <string.h>

#include "cmd.h"
#include "cmd_args.h"
#include "cmd_drive.h"
#include "cmd_results.h"

/* 1 when x differs from the entry's default (NaN equals NaN: "rolling"). */
static int changed(const ss_param_info *pi, double x) {
  if (isnan(x) || isnan(pi->def)) return isnan(x) != isnan(pi->def);
  return x != pi->def;
}

/* The accepted values of an entry as text: "[-1e+07, 1e+07]", "(0, 10]",
 * "exact | regularised", "... or rolling". */
static char *range_text(const ss_param_info *pi, char *buf, size_t size) {
  if (pi->flags & SS_PF_ENUM) {
    *buf = '\0';
    for (size_t i = 0; pi->choices[i]; i++) {
      if (i) strncat(buf, " | ", size - strlen(buf) - 1);
      strncat(buf, pi->choices[i], size - strlen(buf) - 1);
    }
    return buf;
  }
  char lo[32], hi[32];
  snprintf(buf, size, "%s%c%s, %s%c%s", (pi->flags & SS_PF_INT) ? "integer " : "",
           (pi->flags & SS_PF_MIN_OPEN) ? '(' : '[', ss_format_double(pi->min, lo, sizeof lo),
           ss_format_double(pi->max, hi, sizeof hi), (pi->flags & SS_PF_MAX_OPEN) ? ')' : ']',
           (pi->flags & SS_PF_ROLLING) ? " or rolling" : "");
  return buf;
}

static int cmd_set(cmd_session *s, int argc, char **argv) {
  if (argc < 2) return cmd_check_argc(s, argc, argv, 2, -1, "NAME VALUE");
  int handled, rc = cmd_drive_set(s, argc, argv, &handled); /* a description's parameters */
  if (rc != CMD_OK || handled) return rc;
  /* Everything is checked on a copy: a bad pair leaves the session as it was. */
  ss_params p = s->p;
  cmd_settings set = s->set;
  for (int i = 1; i < argc; i += 2) {
    if (cmd_setting_find(argv[i])) { /* display, pager, maxresults: the session's, not the model's */
      if (i + 1 >= argc)
        return cmd_fail(s, i, "missing value for %s; usage: %s", argv[i], s->cur_cmd->usage);
      if (cmd_setting_parse(s, argv, i, &set)) return CMD_ERR;
      continue;
    }
    const ss_param_info *pi;
    if (cmd_arg_param(s, argv, i, &pi)) return CMD_ERR;
    if (i + 1 >= argc)
      return cmd_fail(s, i, "missing value for %s; usage: %s", pi->name, s->cur_cmd->usage);
    if (strcmp(pi->name, "friction") == 0 && cmd_friction_is_law(argv[i + 1])) {
      int used = cmd_set_friction(s, &p, argc, argv, i); /* cmd_friction.c: a law, its preset */
      if (used < 0) return CMD_ERR;
      i += used - 2;
      continue;
    }
    double x;
    ss_error e;
    if (ss_param_parse(pi, argv[i + 1], &x, &e)) {
      /* a parameter that also takes the word rolling names it ("roll", "Rolling") */
      const char *w = argv[i + 1];
      if ((pi->flags & SS_PF_ROLLING) && *w &&
          (strncasecmp(w, "rolling", strlen(w)) == 0 || cmd_edit_distance(w, "rolling") <= 2))
        return cmd_fail(s, i + 1, "%s: '%s' is neither a number nor rolling: did you mean "
                                  "rolling (the rolling speed)?", pi->name, w);
      if (pi->flags & SS_PF_ROLLING)
        return cmd_fail(s, i + 1, "%s; or rolling (the rolling speed)", e.msg);
      return cmd_fail(s, i + 1, "%s", e.msg);
    }
    if (ss_param_set(&p, pi, x, &e)) return cmd_fail(s, i + 1, "%s", e.msg);
  }
  ss_error e;
  if (ss_params_check(&p, &e)) return cmd_fail(s, -1, "%s (nothing was changed)", e.msg);
  ss_params before = s->p;
  s->p = p;
  s->set = set;
  cmd_warn_slow(s, &before, 0);
  return CMD_OK;
}

static void show_setting(cmd_session *s, const cmd_setting *st) {
  char v[24];
  fprintf(s->out, "%s = %s\n  %s\n", st->name, cmd_setting_value(st, &s->set, v, sizeof v),
          st->help);
}

static void show_param(cmd_session *s, const ss_param_info *pi) {
  char v[64], d[64], r[128];
  double x = ss_param_get(&s->p, pi);
  ss_param_format(pi, x, v, sizeof v);
  ss_param_format(pi, pi->def, d, sizeof d);
  int word = (pi->flags & SS_PF_ENUM) || isnan(x); /* "exact", "rolling": no unit */
  fprintf(s->out, "%s = %s%s%s\n", pi->name, v, *pi->unit && !word ? " " : "",
          word ? "" : pi->unit);
  fprintf(s->out, "  %s\n", pi->desc);
  fprintf(s->out, "  group %s; default %s; accepted %s%s\n", pi->group, d,
          range_text(pi, r, sizeof r), changed(pi, x) ? "; changed" : "");
}

static void show_series_one(cmd_session *s, const ss_series_info *si) {
  fprintf(s->out, "%s [%s]: %s%s%s (a series: export and plot take it)\n", si->name,
          *si->unit ? si->unit : "-", si->desc, si->note ? "; " : "", si->note ? si->note : "");
}

static void show_params(cmd_session *s, const char *group) {
  const char *head[] = {"", "name", "value", "unit", "default", "accepted"};
  cmd_table t;
  cmd_table_init(&t, 6, head, NULL, "llrlrl");
  const char *last = NULL;
  int nchanged = 0;
  for (size_t i = 0; i < ss_param_count(); i++) {
    const ss_param_info *pi = ss_param_at(i);
    if (group && strcmp(group, pi->group) != 0) continue;
    if (!last || strcmp(last, pi->group) != 0) {
      char g[64];
      snprintf(g, sizeof g, "%s:", pi->group);
      cmd_table_heading(&t, g);
      last = pi->group;
    }
    char v[64], d[64], r[128];
    double x = ss_param_get(&s->p, pi);
    int ch = changed(pi, x);
    nchanged += ch;
    const char *row[] = {ch ? "*" : "", pi->name, ss_param_format(pi, x, v, sizeof v), pi->unit,
                         ss_param_format(pi, pi->def, d, sizeof d), range_text(pi, r, sizeof r)};
    cmd_table_row(&t, row);
  }
  cmd_table_show(s, &t, 2);
  cmd_table_free(&t);
  fprintf(s->out, "%d changed (marked *); show NAME describes one\n", nchanged);
}

static int cmd_show_series(cmd_session *s) {
  const char *head[] = {"name", "unit", "description"};
  cmd_table t;
  cmd_table_init(&t, 3, head, NULL, "lll");
  for (size_t i = 0; i < ss_series_count(); i++) {
    const ss_series_info *si = ss_series_at(i);
    const char *row[] = {si->name, *si->unit ? si->unit : "-", si->desc};
    cmd_table_row(&t, row);
  }
  cmd_table_show(s, &t, 2);
  cmd_table_free(&t);
  return CMD_OK;
}

static int is_group(const char *g) {
  for (size_t i = 0; i < ss_param_count(); i++)
    if (strcmp(ss_param_at(i)->group, g) == 0) return 1;
  return 0;
}

/* The parameter table's groups in table order, ", " between them. */
static void group_list(char *buf, size_t size) {
  size_t len = 0;
  buf[0] = 0;
  for (size_t i = 0; i < ss_param_count(); i++) {
    const char *g = ss_param_at(i)->group;
    int seen = 0;
    for (size_t j = 0; j < i && !seen; j++) seen = strcmp(ss_param_at(j)->group, g) == 0;
    if (seen || len >= size) continue;
    int n = snprintf(buf + len, size - len, "%s%s", len ? ", " : "", g);
    if (n > 0) len += (size_t)n;
  }
}

static const char *const show_subs[] = {"params", "series", "run", "settings", "results", NULL};

static int cmd_show(cmd_session *s, int argc, char **argv) {
  if (argc < 2 && s->drv) { /* a description: its parameters, the solver's settings */
    cmd_drive_show(s);
    show_params(s, "solver");
    return CMD_OK;
  }
  if (argc < 2) { /* show alone: every parameter */
    show_params(s, NULL);
    return CMD_OK;
  }
  if (s->drv && strcmp(argv[1], "series") == 0 && argc == 2) { /* the description's */
    cmd_dser ds;
    fprintf(s->out, "The series of a run on drive %s (export, plot, fatigue and sweep take "
            "them):\n", cmd_drive_name(s));
    for (int i = 0; cmd_drive_series_at(s, i, &ds); i++)
      fprintf(s->out, "  %-20s %-7s %s\n", ds.name, ds.unit, ds.desc);
    return CMD_OK;
  }
  if (s->drv && strcmp(argv[1], "settings") != 0 && strcmp(argv[1], "results") != 0) {
    /* a description: its parameters by name, the solver's and the settings
     * (show series NAME...: its series by name) */
    int first = strcmp(argv[1], "series") == 0 ? 2 : 1;
    for (int i = first; i < argc; i++) {
      const ss_param_info *pi = ss_param_find(argv[i]);
      cmd_dser ds;
      if (first == 2 ? cmd_drive_dser_find(s, argv[i], &ds)
                     : cmd_drive_knows(s, argv[i]) || cmd_setting_find(argv[i]) ||
                           (pi && strcmp(pi->group, "solver") == 0))
        continue;
      if (first == 2)
        return cmd_fail(s, i, "'%s' is not a series of drive %s: show series lists them",
                        argv[i], cmd_drive_name(s));
      return cmd_fail(s, i, "'%s' is not a parameter of drive %s: show lists them (ELEMENT.KEY, "
                      "its aliases, the solver's settings)", argv[i], cmd_drive_name(s));
    }
    for (int i = first; i < argc; i++) {
      const cmd_setting *st = cmd_setting_find(argv[i]);
      cmd_dser ds;
      if (first == 2 && cmd_drive_dser_find(s, argv[i], &ds)) {
        fprintf(s->out, "%s [%s]: %s\n", ds.name, ds.unit[0] ? ds.unit : "-", ds.desc);
        continue;
      }
      if (cmd_drive_show_param(s, argv[i])) continue;
      if (st) show_setting(s, st);
      else show_param(s, ss_param_find(argv[i]));
    }
    return CMD_OK;
  }
  if (strcmp(argv[1], "params") == 0) {
    if (cmd_check_argc(s, argc, argv, 1, 2, NULL)) return CMD_ERR;
    if (argc == 3 && !is_group(argv[2])) {
      char groups[256];
      group_list(groups, sizeof groups);
      return cmd_fail(s, 2, "unknown group '%s': accepted %s", argv[2], groups);
    }
    show_params(s, argc == 3 ? argv[2] : NULL);
    return CMD_OK;
  }
  if (strcmp(argv[1], "series") == 0) {
    if (argc == 2) return cmd_show_series(s);
    for (int i = 2; i < argc; i++) {
      const ss_series_info *si;
      if (cmd_arg_series(s, argv, i, &si)) return CMD_ERR;
    }
    for (int i = 2; i < argc; i++) show_series_one(s, ss_series_find(argv[i]));
    return CMD_OK;
  }
  if (strcmp(argv[1], "settings") == 0) {
    if (cmd_check_argc(s, argc, argv, 1, 1, NULL)) return CMD_ERR;
    cmd_settings_show(s);
    return CMD_OK;
  }
  if (strcmp(argv[1], "results") == 0) return cmd_show_results(s, argc, argv);
  if (strcmp(argv[1], "run") == 0) {
    if (cmd_check_argc(s, argc, argv, 1, 1, NULL) || cmd_need_run(s)) return CMD_ERR;
    cmd_print_run_summary(s);
    return CMD_OK;
  }
  /* Names: check them all before printing any. */
  for (int i = 1; i < argc; i++) {
    if (ss_param_find(argv[i]) || ss_series_find(argv[i]) || cmd_setting_find(argv[i])) continue;
    const ss_param_info *pi;
    return cmd_arg_param(s, argv, i, &pi);
  }
  for (int i = 1; i < argc; i++) {
    const ss_param_info *pi = ss_param_find(argv[i]);
    const cmd_setting *st = cmd_setting_find(argv[i]);
    if (st) show_setting(s, st);
    else if (pi) show_param(s, pi);
    else show_series_one(s, ss_series_find(argv[i]));
  }
  return CMD_OK;
}

static int cmd_reset(cmd_session *s, int argc, char **argv) {
  if (cmd_drive_desc(s)) return cmd_drive_reset(s, argc, argv); /* its values as loaded */
  for (int i = 1; i < argc; i++) {
    const ss_param_info *pi;
    if (cmd_arg_param(s, argv, i, &pi)) return CMD_ERR;
  }
  /* Says what it did: how many values changed, or each value restored. */
  if (argc == 1) {
    ss_params d;
    ss_params_default(&d);
    int changed = 0;
    for (size_t i = 0; i < ss_param_count(); i++) {
      const ss_param_info *pi = ss_param_at(i);
      double a = ss_param_get(&s->p, pi), b = ss_param_get(&d, pi);
      if (a != b && !(isnan(a) && isnan(b))) changed++; /* NaN: "rolling" */
    }
    s->p = d;
    if (!s->quiet)
      fprintf(s->out, "reset: every parameter at its default (%d value%s changed)\n", changed,
              changed == 1 ? "" : "s");
    return CMD_OK;
  }
  for (int i = 1; i < argc; i++) {
    const ss_param_info *pi = ss_param_find(argv[i]);
    ss_error e;
    char v[64];
    ss_param_set(&s->p, pi, pi->def, &e);
    if (!s->quiet)
      fprintf(s->out, "reset: %s = %s%s%s\n", pi->name, ss_param_format(pi, pi->def, v, sizeof v),
              *pi->unit ? " " : "", pi->unit);
  }
  return CMD_OK;
}

static const cmd_def cmds[] = {
    {"set", "set NAME VALUE [NAME VALUE...]", "set parameters (several pairs at once)",
     "Sets model and solver parameters, in the units of the table (show params).\n"
     "All pairs are checked first: if one is wrong nothing changes.\n"
     "VALUE is a decimal number (15300, -1e4, 0.5; no commas, hex, nan or inf),\n"
     "a choice name for `friction` (exact, regularised), or `rolling` for the\n"
     "initial rates w1_0, w2_0, wr_0.  `set friction LAW` chooses the friction law\n"
     "(paper, polach [dry|wet], table FILE.csv: help friction).\n"
     "Two settings of the session, not of the model (show settings):\n"
     "  set display auto|kitty|iterm|sixel|none   how plot without `to FILE` shows a\n"
     "      figure: auto asks the terminal (a graphics query, its device attributes,\n"
     "      its environment), none never shows one\n"
     "  set pager on|off   long output at the prompt through $PAGER (less -FRX)\n"
     "set maxresults N bounds the results kept under names (run T as NAME ...; 1 to\n"
     "1000, default 16): a new name beyond it is refused (drop NAME frees one).\n"
     "Example:\n"
     "  set M0 17000 Km -9000     # Nm, Nms/rad\n"
     "  set friction regularised eps 1e-4\n"
     "  set dt 1e-4 rtol 1e-10\n"
     "  set display sixel pager off\n",
     cmd_set, NULL, CMD_ARG_PARAM_VALUE, NULL},
    {"show", "show [params [GROUP] | series [NAME...] | run | settings | results | NAME...]",
     "show parameters, series, the last run",
     "show                the same as show params\n"
     "show params         every parameter: value, unit, default and accepted range,\n"
     "                    grouped (vehicle, motor, friction, control, initial,\n"
     "                    solver);\n"
     "                    changed values are marked *\n"
     "show params GROUP   one group only, e.g. show params solver\n"
     "show series         the series that export (and plot) accept, with units\n"
     "show run            the summary of the last run again\n"
     "show settings       the settings of the session (display, pager)\n"
     "show results        the results kept (named ones: run T as NAME ...), what each\n"
     "                    is, the memory it holds and the parameters in which they\n"
     "                    differ; how many may be named (set maxresults N)\n"
     "show NAME...        one parameter (value, description, default, range) or series\n"
     "Example:\n"
     "  show M0 Km\n",
     cmd_show, show_subs, CMD_ARG_PARAM, NULL},
    {"reset", "reset [NAME...]", "restore defaults (all, or the named parameters)",
     "reset          sets every parameter back to its default (the paper's values)\n"
     "reset NAME...  only the named ones\n"
     "On a drive description (drive load): its parameters as they were loaded from\n"
     "its file (reset NAME: that parameter, an alias each of its targets) and the\n"
     "solver's settings at the table's defaults.\n"
     "The last run is kept.\n"
     "Example:\n"
     "  reset M0 Km\n",
     cmd_reset, NULL, CMD_ARG_PARAM, NULL},
    {NULL, NULL, NULL, NULL, NULL, NULL, 0, NULL}};

const cmd_family cmd_family_params = {"params", "Parameters", cmds};
