/* The session: its state (init, free, the last run, the history) and the
 * session commands: help, load, save, history, echo, version, quit, exit. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_args.h"
#include "cmd.h"
#include "cmd_journal.h"
#include "cmd_results.h"

void cmd_session_init(cmd_session *s) {
  memset(s, 0, sizeof *s);
  ss_params_default(&s->p);
  s->out = stdout;
  s->err = stderr;
  s->fail_arg = -1;
  cmd_settings_default(&s->set);
}

void cmd_session_free(cmd_session *s) {
  if (!cmd_results_hold_run(s, s->run)) ss_run_free(s->run); /* else the result frees it */
  s->run = NULL;
  cmd_drive_free(s);
  cmd_results_free(s->res);
  s->res = NULL;
  for (int i = 0; i < CMD_HISTORY_MAX; i++) {
    free(s->hist[i]);
    s->hist[i] = NULL;
  }
  cmd_journal_free(s->journal);
  s->journal = NULL;
  cmd_shown_free(s->shown);
  s->shown = NULL;
}

void cmd_set_run(cmd_session *s, ss_run *run) {
  if (s->run != run && !cmd_results_hold_run(s, s->run)) ss_run_free(s->run);
  s->run = run;
  s->run_partial = run ? run->partial : 0;
}

void cmd_history_add(cmd_session *s, const char *line) {
  char *c = strdup(line);
  if (!c) return;
  long k = s->nhist % CMD_HISTORY_MAX;
  free(s->hist[k]);
  s->hist[k] = c;
  s->nhist++;
}

static const char syntax_help[] =
    "Input is read line by line; each line holds one or more commands:\n"
    "  cmd arg arg ; cmd arg     `;` separates commands\n"
    "  # ...                     a comment, to the end of the line\n"
    "  ... \\                     a backslash at the end continues the line\n"
    "  \"a b\"  'a b'              quotes keep spaces; in \"...\": \\\" \\\\ \\n \\t \\xHH\n"
    "Command names may be shortened to any unambiguous prefix (sh for show).\n"
    "Lines are limited to 4096 bytes and must be UTF-8 text.  Nothing is passed\n"
    "to a shell.  In a script the first error stops it (FILE:LINE: message)\n"
    "unless stickslip runs with --keep-going.\n"
    "A file name - is standard output: export - t w1, save -, ... to - (CSV;\n"
    "to -.json the JSON), plot ... to - (PNG; to -.svg, to -.pdf).  Only the data\n"
    "goes there: the command's other lines go to standard error, no \"wrote\" line.\n"
    "At a terminal, text is filled to its width and a table wider than it is shown\n"
    "in blocks of columns that fit, each repeating the first column; redirected to\n"
    "a file or a pipe, a table keeps one row per line however wide (for grep and\n"
    "awk), and to - gives its rows as CSV.\n"
    "A file written replaces the old one as the shell's > would (refused without\n"
    "permission to write it; its mode, owner and links kept), and only when complete.\n";

/* "usage: USAGE" filled to CMD_TEXT_WIDTH columns, a long one going on
 * under its first word, broken only between the [...] groups and words
 * outside them (an option stays with its value). */
static void print_usage(cmd_session *s, const char *u) {
  fprintf(s->out, "usage: ");
  int col = 7;
  for (const char *p = u; *p;) {
    const char *e = p;
    for (int depth = 0; *e && (depth > 0 || *e != ' '); e++)
      depth += *e == '[' ? 1 : *e == ']' ? -1 : 0;
    int len = (int)(e - p);
    /* a word too long for a line (plot's kinds a|b|c...): up to a | that fits */
    if (len > CMD_TEXT_WIDTH - 7 - (col > 7 ? col + 1 - 7 : 0)) {
      int room = CMD_TEXT_WIDTH - (col > 7 ? col + 1 : col), cut = 0;
      for (int k = 0; k < len && k < room; k++)
        if (p[k] == '|') cut = k + 1;
      if (cut > 0) {
        if (col > 7) fputc(' ', s->out), col++;
        fprintf(s->out, "%.*s\n       ", cut, p);
        col = 7;
        p += cut;
        continue;
      }
    }
    if (col > 7 && col + 1 + len > CMD_TEXT_WIDTH) fprintf(s->out, "\n       "), col = 7;
    else if (col > 7) fputc(' ', s->out), col++;
    fprintf(s->out, "%.*s", len, p);
    col += len;
    p = *e ? e + 1 : e;
  }
  fputc('\n', s->out);
}

static const char *cmd_name_at(size_t i) { return cmd_at(i)->name; }
static size_t ncmds(void) {
  size_t n = 0;
  while (cmd_at(n)) n++;
  return n;
}

/* Whether the n bytes at p hold three blanks in a row (columns of a table). */
static int has_gap(const char *p, size_t n) {
  for (size_t i = 0; i + 2 < n; i++)
    if (p[i] == ' ' && p[i + 1] == ' ' && p[i + 2] == ' ') return 1;
  return 0;
}

/* Prints a help text with its paragraphs (runs of unindented lines, up to
 * a line ending in ':') filled to 80 columns or the terminal's, if
 * narrower; indented lines (lists, examples) as they are. */
static void print_help(cmd_session *s, const char *text) {
  int width = s->width > 0 && s->width < 80 ? s->width : 80;
  const char *p = text;
  int col = 0; /* 0: at the start of a line */
  while (*p) {
    const char *e = strchr(p, '\n');
    size_t n = e ? (size_t)(e - p) : strlen(p);
    /* indented lines, and lines of columns set apart by three blanks, as they are */
    if (n == 0 || p[0] == ' ' || has_gap(p, n)) {
      if (col) fputc('\n', s->out), col = 0;
      fwrite(p, 1, n, s->out);
      fputc('\n', s->out);
    } else {
      if (col && (!strncmp(p, "Example", 7) || !strncmp(p, "Options", 7)))
        fputc('\n', s->out), col = 0;
      for (size_t i = 0; i < n;) {
        while (i < n && p[i] == ' ') i++;
        size_t j = i;
        while (j < n && p[j] != ' ') j++;
        int len = 0;
        for (size_t k = i; k < j; k++) len += ((unsigned char)p[k] & 0xc0) != 0x80;
        if (j == i) break;
        if (col && col + 1 + len > width) fputc('\n', s->out), col = 0;
        else if (col) fputc(' ', s->out), col++;
        /* keep the two blanks after a full stop */
        if (col && i >= 2 && p[i - 1] == ' ' && p[i - 2] == ' ' && col + 1 + len <= width)
          fputc(' ', s->out), col++;
        fwrite(p + i, 1, j - i, s->out);
        col += len;
        i = j;
      }
      if (p[n - 1] == ':' || (e && (e[1] == ' ' || e[1] == '\n' || !e[1]))) {
        fputc('\n', s->out);
        col = 0;
      }
    }
    p += n + (e ? 1 : 0);
  }
  if (col) fputc('\n', s->out);
}

static int cmd_help(cmd_session *s, int argc, char **argv) {
  if (cmd_check_argc(s, argc, argv, 0, 1, NULL)) return CMD_ERR;
  if (argc == 1) {
    const cmd_family *const *f = cmd_families();
    size_t w = 0;
    for (size_t i = 0; cmd_at(i); i++)
      if (strlen(cmd_at(i)->usage) > w) w = strlen(cmd_at(i)->usage);
    if (w > 34) w = 34;
    for (; *f; f++) {
      fprintf(s->out, "%s:\n", (*f)->title);
      for (const cmd_def *c = (*f)->cmds; c->name; c++) {
        const char *u = c->usage;
        if (strlen(u) > w) u = c->name; /* long usages: help NAME shows them */
        /* the summary filled to the terminal (80 columns without one), its
         * lines under its column */
        int lim = s->width > 0 ? s->width : 80, col = (int)w + 4;
        fprintf(s->out, "  %-*s", (int)w, u);
        const char *t = c->summary;
        while (*t) {
          size_t n = strlen(t);
          if (col + (int)n > lim && lim - col >= 20) {
            size_t cut = (size_t)(lim - col);
            while (cut > 0 && t[cut] != ' ') cut--;
            if (cut > 0) n = cut;
          }
          fprintf(s->out, "  %.*s\n", (int)n, t);
          t += n;
          while (*t == ' ') t++;
          if (*t) fprintf(s->out, "  %-*s", (int)w, "");
        }
      }
    }
    fprintf(s->out, "help CMD for details, help syntax for the input language, help NAME for a\n"
                    "parameter or series.\n");
    return CMD_OK;
  }
  const char *topic = argv[1];
  if (strcmp(topic, "syntax") == 0) {
    fputs(syntax_help, s->out);
    return CMD_OK;
  }
  /* An exact name wins: a command, a parameter, a series; only then a
   * command's prefix (help v is the parameter v, not version). */
  int amb = 0;
  char list[512];
  const cmd_def *c = cmd_find_exact(topic);
  if (!c && cmd_drive_help(s, topic)) return CMD_OK; /* a description's parameter or series */
  const cmd_setting *st = cmd_setting_find(topic);
  if (!c && !st && !ss_param_find(topic) && !ss_series_find(topic))
    c = cmd_lookup(topic, &amb, list, sizeof list);
  if (c) {
    print_usage(s, c->usage);
    cmd_print_wrapped(s->out, c->summary, 0, 0, CMD_TEXT_WIDTH);
    ss_sbuf h = SS_SBUF_INIT; /* the help with the options of the command's table */
    cmd_help_text(c, s->width > 0 && s->width < 80 ? s->width : 80, &h);
    print_help(s, ss_sb_str(&h));
    ss_sb_free(&h);
    return CMD_OK;
  }
  if (st) {
    char v[24];
    fprintf(s->out, "%s: %s (a setting of the session, now %s); set %s VALUE changes it\n",
            st->name, st->help, cmd_setting_value(st, &s->set, v, sizeof v), st->name);
    return CMD_OK;
  }
  const ss_param_info *pi = ss_param_find(topic);
  if (pi) {
    char d[64];
    fprintf(s->out, "%s [%s]: %s (group %s, default %s); set %s VALUE changes it\n", pi->name,
            *pi->unit ? pi->unit : "-", pi->desc, pi->group,
            ss_param_format(pi, pi->def, d, sizeof d), pi->name);
    return CMD_OK;
  }
  const ss_series_info *si = ss_series_find(topic);
  if (si) {
    fprintf(s->out, "%s [%s]: %s%s%s (a series: export and plot take it)\n", si->name,
            *si->unit ? si->unit : "-", si->desc, si->note ? "; " : "", si->note ? si->note : "");
    return CMD_OK;
  }
  if (amb) return cmd_fail(s, 1, "ambiguous topic '%s': it could be %s", topic, list);
  const char *sug = cmd_suggest(topic, ncmds(), cmd_name_at);
  if (sug) return cmd_fail(s, 1, "no help on '%s': did you mean %s?", topic, sug);
  return cmd_fail(s, 1, "no help on '%s' (help lists the commands)", topic);
}

static int cmd_quit(cmd_session *s, int argc, char **argv) {
  if (cmd_check_argc(s, argc, argv, 0, 0, NULL)) return CMD_ERR;
  return CMD_QUIT;
}

static int cmd_load(cmd_session *s, int argc, char **argv) {
  if (cmd_check_argc(s, argc, argv, 1, 1, "script FILE")) return CMD_ERR;
  int rc = cmd_run_file(s, argv[1]);
  if (rc == CMD_ERR && !s->fail_msg[0])
    return cmd_fail(s, -1, "'%s' stopped at the error above", argv[1]);
  return rc;
}

static int cmd_save(cmd_session *s, int argc, char **argv) {
  if (cmd_check_argc(s, argc, argv, 1, 1, "file name FILE")) return CMD_ERR;
  if (cmd_is_stdout(argv[1])) cmd_data_to_stdout(s); /* save -: the script down a pipe */
  if (cmd_write_atomic(s, 1, argv[1], s->drv ? cmd_journal_write_drive : cmd_journal_write, s))
    return CMD_ERR;
  if (!s->quiet && !cmd_is_stdout(argv[1])) fprintf(s->out, "wrote %s\n", argv[1]);
  return CMD_OK;
}

static int cmd_history(cmd_session *s, int argc, char **argv) {
  if (cmd_check_argc(s, argc, argv, 0, 1, NULL)) return CMD_ERR;
  long n = s->nhist < CMD_HISTORY_MAX ? s->nhist : CMD_HISTORY_MAX;
  if (argc == 2) {
    double x;
    if (cmd_arg_double(s, argv, 1, "N", &x)) return CMD_ERR;
    if (x < 0 || x != floor(x))
      return cmd_fail(s, 1, "N = %s: expected a whole number >= 0", argv[1]);
    if (x < (double)n) n = (long)x;
  }
  for (long i = s->nhist - n; i < s->nhist; i++)
    fprintf(s->out, "%5ld  %s\n", i + 1, s->hist[i % CMD_HISTORY_MAX]);
  return CMD_OK;
}

/* Length of the valid UTF-8 sequence at p (1..4), or 0 when it is not one. */
static int utf8_len(const unsigned char *p) {
  if (p[0] < 0x80) return 1;
  int n = p[0] >= 0xc2 && p[0] <= 0xdf ? 2 : p[0] >= 0xe0 && p[0] <= 0xef ? 3
          : p[0] >= 0xf0 && p[0] <= 0xf4 ? 4 : 0;
  for (int i = 1; i < n; i++)
    if ((p[i] & 0xc0) != 0x80) return 0;
  if (n == 3 && ((p[0] == 0xe0 && p[1] < 0xa0) || (p[0] == 0xed && p[1] >= 0xa0))) return 0;
  if (n == 4 && ((p[0] == 0xf0 && p[1] < 0x90) || (p[0] == 0xf4 && p[1] >= 0x90))) return 0;
  return n;
}

/* The words as text: tab and newline as they are; other control characters
 * (ESC sequences that would drive the terminal, CR, BEL, DEL, C1) and bytes
 * that are not UTF-8 written as \xHH, so a script cannot garble the screen. */
static int cmd_echo(cmd_session *s, int argc, char **argv) {
  for (int i = 1; i < argc; i++) {
    if (i > 1) fputc(' ', s->out);
    for (const unsigned char *p = (const unsigned char *)argv[i]; *p;) {
      int n = utf8_len(p);
      int c1 = n == 2 && p[0] == 0xc2 && p[1] < 0xa0; /* U+0080..U+009F */
      if (n == 0 || c1 || (n == 1 && ((*p < 0x20 && *p != '\t' && *p != '\n') || *p == 0x7f))) {
        int k = c1 ? 2 : 1;
        for (int j = 0; j < k; j++) fprintf(s->out, "\\x%02x", p[j]);
        p += k;
      } else {
        fwrite(p, 1, (size_t)n, s->out);
        p += n;
      }
    }
  }
  fputc('\n', s->out);
  return CMD_OK;
}

static int cmd_version(cmd_session *s, int argc, char **argv) {
  if (cmd_check_argc(s, argc, argv, 0, 0, NULL)) return CMD_ERR;
  cmd_version_print(s->out, s->version_extra);
  return CMD_OK;
}

static const char *const help_subs[] = {"syntax", NULL};

static const cmd_syntax text_syntax[] = {{NULL, "[ text...", NULL, NULL}, {NULL, NULL, NULL, NULL}};

static const cmd_def cmds[] = {
    {"help", "help [CMD|NAME|syntax]", "list the commands, or explain one",
     "help            lists the commands with one line each\n"
     "help CMD        usage, meaning, units and an example of a command\n"
     "help NAME       a parameter or a series\n"
     "help syntax     quoting, comments, ; and line continuation\n"
     "Example:\n"
     "  help set\n",
     cmd_help, help_subs, CMD_ARG_COMMAND, NULL},
    {"load", "load FILE", "run the commands of a script file",
     "Reads FILE and executes its commands as if typed; the first error stops it with\n"
     "FILE:LINE: message (unless --keep-going).  Scripts may load others, up to 16\n"
     "deep; a script that loads itself is refused.  Relative names are relative to\n"
     "the current directory.\n"
     "Example:\n"
     "  load share/examples/quickstart.ss\n",
     cmd_load, NULL, CMD_ARG_FILE, cmd_syntax_file},
    {"save", "save FILE", "write a script that rebuilds this session",
     "Writes FILE: reset, the friction treatment, the solver settings, every changed\n"
     "parameter, and the commands that recompute the session's results and files,\n"
     "in the order they ran, each with the parameters it ran with and after the run\n"
     "or limit cycle it was made from (results replaced since are left out).\n"
     "Numbers are written exactly, so load FILE gives the same results bit for bit.\n"
     "What Ctrl-C stopped is saved as the part computed: a run as run T stop T1, a\n"
     "basin or a sweep with the points it computed (points LIST), a sweep ... follow\n"
     "with the points of each direction (first KUP,KDOWN), a branch cycle with its\n"
     "points (points N); a stopped branch onset is written commented out with the\n"
     "reason, and so is what was made from it (a stopped branch steady or hopf keeps\n"
     "nothing: the result before it stays, and is saved).\n"
     "A friction table is written as its absolute path with a hash of its points, so\n"
     "the script runs from any directory and refuses a file changed since.\n"
     "The file is written atomically.\n"
     "Example:\n"
     "  save session.ss\n",
     cmd_save, NULL, CMD_ARG_FILE, cmd_syntax_file},
    {"history", "history [N]", "the commands of this session (last N)",
     "Lists the commands typed in this session (or the last N), numbered, each quoted\n"
     "back so that it can be pasted again.  At the prompt, the Up arrow recalls lines\n"
     "and the history is kept across sessions in $XDG_STATE_HOME/stickslip/history.\n"
     "Example:\n"
     "  history 5\n",
     cmd_history, NULL, CMD_ARG_NONE, cmd_syntax_count},
    {"echo", "echo [TEXT...]", "print the words, separated by one space",
     "Prints its arguments separated by single spaces, then a newline; useful to\n"
     "label the output of scripts.  Quote text that holds # or ;.  Control\n"
     "characters other than tab and newline (terminal escapes) and bytes that are\n"
     "not UTF-8 are printed as \\xHH, never raw.\n"
     "Example:\n"
     "  echo \"case 2: M0 = 17000 Nm\"\n",
     cmd_echo, NULL, CMD_ARG_NONE, text_syntax},
    {"version", "version", "the program's version",
     "Prints the version of stickslip, the commit it was built from, the compiler,\n"
     "the SUNDIALS version (and the line editor at the prompt), and the build id\n"
     "that sweep and basin shards carry and merge compares.  stickslip --version\n"
     "prints the same.\n"
     "Example:\n"
     "  version\n",
     cmd_version, NULL, CMD_ARG_NONE, cmd_syntax_none},
    {"quit", "quit", "leave stickslip (Ctrl-D does too)",
     "Ends the session (at the prompt, the history is saved).  In a script it stops\n"
     "every script and exits stickslip.\n"
     "Example:\n"
     "  quit\n",
     cmd_quit, NULL, CMD_ARG_NONE, cmd_syntax_none},
    {"exit", "exit", "the same as quit",
     "Ends the session, like quit.\n"
     "Example:\n"
     "  exit\n",
     cmd_quit, NULL, CMD_ARG_NONE, cmd_syntax_none},
    {NULL, NULL, NULL, NULL, NULL, NULL, 0, NULL}};

const cmd_family cmd_family_session = {"session", "Session", cmds};
