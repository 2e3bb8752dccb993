/* The command reference (doc/commands.md), the manual page (doc/stickslip.1)
 * and the table as JSON (for the tests), all written from the command table:
 * the cmd_defs' usage, summary and help and their option tables (cmd.h).
 * `stickslip --print-reference md|man|json` calls it (src/cli/cli_main.c);
 * the meson test `reference` compares the files in doc/ with its output. */
#include <string.h>

#include "cmd.h"
#include "stickslip/base.h"

/* ---- JSON ------------------------------------------------------------------------- */

static void json_str(FILE *f, const char *t) {
  fputc('"', f);
  for (const unsigned char *p = (const unsigned char *)(t ? t : ""); *p; p++) {
    if (*p == '"' || *p == '\\') fprintf(f, "\\%c", *p);
    else if (*p == '\n') fputs("\\n", f);
    else if (*p < 0x20) fprintf(f, "\\u%04x", *p);
    else fputc(*p, f);
  }
  fputc('"', f);
}

static void json_opts(FILE *f, const cmd_opt *opts) {
  fputc('[', f);
  for (const cmd_opt *o = opts; o && o->name; o++) {
    char mb[128], acc[256];
    fprintf(f, "%s{\"name\": ", o == opts ? "" : ", ");
    json_str(f, o->name);
    fputs(", \"args\": ", f), json_str(f, o->args);
    fputs(", \"meta\": ", f), json_str(f, cmd_opt_meta(o, mb, sizeof mb));
    fputs(", \"help\": ", f), json_str(f, o->help);
    fputs(", \"accepted\": ", f), json_str(f, cmd_opt_accepted(o, acc, sizeof acc));
    fputs(", \"choices\": [", f);
    for (const char *const *c = o->choices; c && *c; c++) {
      if (c != o->choices) fputs(", ", f);
      json_str(f, *c);
    }
    fputs("]}", f);
  }
  fputc(']', f);
}

static void write_json(FILE *f) {
  fputs("{\"commands\": [\n", f);
  const cmd_def *c;
  for (size_t i = 0; (c = cmd_at(i)); i++) {
    fprintf(f, "%s  {\"name\": ", i ? ",\n" : "");
    json_str(f, c->name);
    fputs(", \"usage\": ", f), json_str(f, c->usage);
    fputs(", \"summary\": ", f), json_str(f, c->summary);
    ss_sbuf h = SS_SBUF_INIT;
    cmd_help_text(c, 80, &h);
    fputs(", \"help\": ", f), json_str(f, ss_sb_str(&h));
    ss_sb_free(&h);
    fputs(", \"table\": ", f);
    fputs(c->syntax ? "true" : "false", f);
    fputs(", \"syntax\": [", f);
    for (const cmd_syntax *sy = c->syntax; sy && sy->pos; sy++) {
      fprintf(f, "%s{\"sub\": ", sy == c->syntax ? "" : ", ");
      if (sy->sub) json_str(f, sy->sub);
      else fputs("null", f);
      fputs(", \"pos\": ", f), json_str(f, sy->pos);
      fputs(", \"options\": ", f), json_opts(f, sy->opts);
      fputc('}', f);
    }
    fputs("]}", f);
  }
  fputs("\n]}\n", f);
}

/* ---- Shared: a help text in its parts ---------------------------------------------- */

/* The prose of a help text (before "Example") and its examples. */
static void split_help(const char *help, size_t *prose, const char **ex) {
  const char *e = strstr(help, "Example");
  while (e && e != help && e[-1] != '\n') e = strstr(e + 1, "Example");
  *prose = e ? (size_t)(e - help) : strlen(help);
  *ex = e ? strchr(e, '\n') : NULL;
  if (*ex) (*ex)++;
}

/* A format's way of writing the options of a command or sub-command: the
 * heading "Options[ of NAME SUB]:" (what comes before it, around NAME SUB
 * and after it), what opens and closes the list, and one option (m: its
 * values' name, "" when it takes none; acc: what it accepts). */
typedef struct opt_format {
  const char *before, *name_on, *name_off, *after, *open, *close;
  void (*opt)(FILE *f, const cmd_opt *o, const char *m, const char *acc);
} opt_format;

static void write_opts(FILE *f, const cmd_def *c, const cmd_syntax *sy, const opt_format *w) {
  char mb[128], acc[256];
  fprintf(f, "%sOptions", w->before);
  if (sy->sub) fprintf(f, " of %s%s %s%s", w->name_on, c->name, sy->sub, w->name_off);
  fprintf(f, "%s%s", w->after, w->open);
  for (const cmd_opt *o = sy->opts; o->name; o++)
    w->opt(f, o, cmd_opt_meta(o, mb, sizeof mb), cmd_opt_accepted(o, acc, sizeof acc));
  fputs(w->close, f);
}

/* ---- Markdown ------------------------------------------------------------------------ */

static void md_cell(FILE *f, const char *t) {
  for (; t && *t; t++) {
    if (*t == '|') fputs("\\|", f);
    else fputc(*t, f);
  }
}

static void md_opt(FILE *f, const cmd_opt *o, const char *m, const char *acc) {
  fprintf(f, "| `%s%s", o->name, *m ? " " : "");
  md_cell(f, m);
  fputs("` | ", f);
  md_cell(f, o->help);
  fputs(" | ", f);
  md_cell(f, acc);
  fputs(" |\n", f);
}

static const opt_format md_opts = {"\n", "`", "`", ":\n\n",
                                   "| option | meaning | accepted |\n|---|---|---|\n", "", md_opt};

static void write_md(FILE *f) {
  fputs("# stickslip command reference\n\n"
        "<!-- Generated from the command table (src/cmd) by `stickslip --print-reference md`;\n"
        "     do not edit: `meson compile -C build reference` writes it again. -->\n\n"
        "Every command of the stickslip prompt and scripts: its usage, what it does, its\n"
        "options.  `help CMD` at the prompt prints the same text; `man stickslip` has it too.\n"
        "A command may be given by an unambiguous prefix (not reset, quit, exit).\n",
        f);
  for (const cmd_family *const *fam = cmd_families(); *fam; fam++) {
    fprintf(f, "\n## %s\n", (*fam)->title);
    for (const cmd_def *c = (*fam)->cmds; c->name; c++) {
      size_t n;
      const char *ex;
      split_help(c->help, &n, &ex);
      fprintf(f, "\n### %s\n\n```\n%s\n```\n\n%s.\n\n```text\n%.*s```\n", c->name, c->usage,
              c->summary, (int)n, c->help);
      for (const cmd_syntax *sy = c->syntax; sy && sy->pos; sy++) {
        if (sy->opts && sy->opts[0].name) write_opts(f, c, sy, &md_opts);
        if (!sy->sub) break;
      }
      if (ex && *ex) fprintf(f, "\nExamples:\n\n```\n%s```\n", ex);
    }
  }
}

/* ---- The manual page (roff, man macros) --------------------------------------------- */

/* Text for roff: backslashes and hyphens escaped, a leading . or ' guarded. */
static void roff(FILE *f, const char *t, size_t n) {
  int bol = 1;
  for (size_t i = 0; i < n && t[i]; i++) {
    char c = t[i];
    if (bol && (c == '.' || c == '\'')) fputs("\\&", f);
    if (c == '\\') fputs("\\e", f);
    else if (c == '-') fputs("\\-", f);
    else if (c == '|') fputs("|\\:", f); /* a line may break after it (a long a|b|c|... word) */
    else fputc(c, f);
    bol = c == '\n';
  }
}

static void roff_s(FILE *f, const char *t) { roff(f, t, strlen(t)); }

/* A usage line: as roff_s, a line allowed to break after each | (\:), so
 * that a long list of choices (plot's figure kinds) fits the page. */
static void roff_usage(FILE *f, const char *t) {
  for (const char *p = t;;) {
    const char *bar = strchr(p, '|');
    if (!bar) {
      roff_s(f, p); /* a piece after | starts with a word, never a . */
      return;
    }
    roff(f, p, (size_t)(bar - p) + 1);
    fputs("\\:", f);
    p = bar + 1;
  }
}

/* Whether the n bytes at p hold three blanks in a row (columns of a table). */
static int has_gap(const char *p, size_t n) {
  for (size_t i = 0; i + 2 < n; i++)
    if (p[i] == ' ' && p[i + 1] == ' ' && p[i + 2] == ' ') return 1;
  return 0;
}

/* A help text: unindented runs as filled paragraphs, indented lines (lists,
 * examples) as they are. */
static void roff_help(FILE *f, const char *t, size_t n) {
  const char *p = t, *end = t + n;
  int nofill = 0;
  while (p < end && *p) {
    const char *e = memchr(p, '\n', (size_t)(end - p));
    size_t len = e ? (size_t)(e - p) : (size_t)(end - p);
    /* a list or a table: indented, or columns set apart by three blanks */
    int indented = len > 0 && (p[0] == ' ' || has_gap(p, len));
    if (len == 0) {
      if (nofill) fputs(".fi\n", f), nofill = 0;
      fputs(".PP\n", f);
    } else if (indented != nofill) {
      fputs(indented ? ".nf\n" : ".fi\n", f);
      nofill = indented;
    }
    if (len) {
      roff(f, p, len);
      fputc('\n', f);
    }
    p += len + (e ? 1 : 0);
  }
  if (nofill) fputs(".fi\n", f);
}

static void man_opt(FILE *f, const cmd_opt *o, const char *m, const char *acc) {
  fputs(".TP\n\\fB", f);
  roff_s(f, o->name);
  fputs("\\fR", f);
  if (*m) fputs(" \\fI", f), roff_s(f, m), fputs("\\fR", f);
  fputc('\n', f);
  roff_s(f, o->help ? o->help : "");
  if (*acc && !(o->args && !strcmp(o->args, "choice") && !o->meta))
    fputs("; accepted ", f), roff_s(f, acc);
  fputc('\n', f);
}

static const opt_format man_opts = {".PP\n", "\\fB", "\\fR", ":\n", ".RS 4\n", ".RE\n", man_opt};

static void write_man(FILE *f, const cmd_prog_opt *popts) {
  fprintf(f, ".\\\" Generated from the command table by `stickslip --print-reference man`;\n"
             ".\\\" do not edit: `meson compile -C build reference` writes it again.\n"
             ".TH STICKSLIP 1 \"\" \"stickslip %s\" \"User Commands\"\n"
             ".\\\" usages and option names are not hyphenated or spread\n"
             ".nh\n.ad l\n", SS_VERSION);
  fputs(".SH NAME\nstickslip \\- stick\\-slip oscillations of a railway traction wheelset drive: "
        "a command workbench\n"
        ".SH SYNOPSIS\n.B stickslip\n[\\fIOPTIONS\\fR] [\\fIFILE\\fR | \\fB\\-e\\fR "
        "\\fICOMMANDS\\fR | \\fB\\-\\fR]...\n"
        ".SH DESCRIPTION\n"
        "\\fBstickslip\\fR simulates and analyses the stick\\-slip oscillations of a railway "
        "wheelset drive (two wheels on an elastic axle, a motor through a gear and a shaft): "
        "transients with exact stick and slip phases, the friction characteristic's tangent "
        "construction, steady states and their stability, limit cycles by shooting, "
        "continuation of steady states and cycles, sweeps, basins of attraction, the axle's "
        "fatigue, figures (PNG, SVG, PDF) and a report.\n"
        ".PP\n"
        "Without \\fIFILE\\fR or \\fB\\-e\\fR it reads commands at a prompt (GNU readline, with "
        "history and Tab completion) when standard input is a terminal, otherwise from "
        "standard input without a prompt.  Scripts and \\fB\\-e\\fR run in the order given; "
        "the first error in a script stops it with \\fIFILE\\fB:\\fILINE\\fB:\\fR message and "
        "a non\\-zero exit status.  Inside, \\fBhelp\\fR lists the commands and \\fBhelp\\fR "
        "\\fICMD\\fR explains one; \\fBhelp syntax\\fR describes quoting, comments, \\fB;\\fR "
        "and line continuation.\n"
        ".SH OPTIONS\n",
        f);
  for (const cmd_prog_opt *o = popts; o && o->flags; o++) {
    fputs(".TP\n\\fB", f);
    roff_s(f, o->flags);
    fputs("\\fR", f);
    if (o->arg) fputs(" \\fI", f), roff_s(f, o->arg), fputs("\\fR", f);
    fputc('\n', f);
    roff_s(f, o->help);
    fputc('\n', f);
  }
  fputs(".SH COMMANDS\n"
        "A command may be given by an unambiguous prefix (except reset, quit and exit).  "
        "Several commands on one line are separated by \\fB;\\fR, \\fB#\\fR starts a "
        "comment.\n",
        f);
  for (const cmd_family *const *fam = cmd_families(); *fam; fam++) {
    fputs(".SS ", f);
    roff_s(f, (*fam)->title);
    fputc('\n', f);
    for (const cmd_def *c = (*fam)->cmds; c->name; c++) {
      size_t n;
      const char *ex;
      split_help(c->help, &n, &ex);
      fputs(".TP\n.B ", f);
      roff_usage(f, c->usage);
      fputc('\n', f);
      roff_s(f, c->summary);
      fputs(".\n.RS\n", f);
      roff_help(f, c->help, n);
      for (const cmd_syntax *sy = c->syntax; sy && sy->pos; sy++) {
        if (sy->opts && sy->opts[0].name) write_opts(f, c, sy, &man_opts);
        if (!sy->sub) break;
      }
      if (ex && *ex) {
        fputs(".PP\nExamples:\n.RS 4\n.nf\n", f);
        const char *p = ex;
        while (*p == ' ') p++;
        /* the examples without their two-blank indent */
        for (const char *q = ex; *q;) {
          const char *e = strchr(q, '\n');
          size_t len = e ? (size_t)(e - q) : strlen(q);
          size_t k = 0;
          while (k < len && k < 2 && q[k] == ' ') k++;
          roff(f, q + k, len - k);
          fputc('\n', f);
          q += len + (e ? 1 : 0);
        }
        (void)p;
        fputs(".fi\n.RE\n", f);
      }
      fputs(".RE\n", f);
    }
  }
  fputs(".SH FILES\n"
        ".TP\n.I $XDG_STATE_HOME/stickslip/history\n"
        "The prompt's command history (\\fI~/.local/state/stickslip/history\\fR when "
        "\\fBXDG_STATE_HOME\\fR is not set), kept across sessions.\n"
        ".TP\n.I *.ss\n"
        "Scripts: the commands as typed at the prompt; \\fBsave\\fR \\fIFILE\\fR writes one "
        "that rebuilds the session, \\fBload\\fR \\fIFILE\\fR or \\fBstickslip\\fR "
        "\\fIFILE\\fR runs one.\n"
        ".SH EXIT STATUS\n"
        ".TP\n.B 0\nSuccess (also after quit or Ctrl\\-D at the prompt).\n"
        ".TP\n.B 1\nA command or script failed (the first error stops it unless \\fB\\-k\\fR).\n"
        ".TP\n.B 2\nUsage error: unknown option, missing argument, unreadable \\fIFILE\\fR.\n"
        ".TP\n.B 130\nInterrupted by Ctrl\\-C while running a script.\n"
        ".SH EXAMPLES\n"
        "The paper's case: a transient, its figure, the limit cycle and the report:\n"
        ".PP\n.RS 4\n.nf\n"
        "stickslip \\-e 'run 3; plot time w1 w2 | Mshaft to fig6.png; limitcycle'\n"
        "stickslip \\-q \\-e 'sweep M0 15000 16000 5 to sweep.csv'\n"
        "stickslip \\-e 'set M0 17000; run 5; report out/report'\n"
        "stickslip study.ss        # a script\n"
        ".fi\n.RE\n"
        ".SH SEE ALSO\n"
        "The command reference \\fIdoc/commands.md\\fR and the user guide in \\fIdoc/\\fR "
        "of the source tree.\n",
        f);
}

int cmd_reference_write(FILE *f, const char *format, const cmd_prog_opt *popts) {
  if (!strcmp(format, "json")) return write_json(f), 0;
  if (!strcmp(format, "md")) return write_md(f), 0;
  if (!strcmp(format, "man")) return write_man(f, popts), 0;
  return -1;
}
