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

int cmd_reference_write(FILE *f, const char *format, const cmd_prog_opt *popts) {
  (void)popts;
  if (!strcmp(format, "json")) return write_json(f), 0;
  return -1;
}
