/* The option parser of the commands (cmd_opts.h). */
#include "cmd_opts.h"

#include <math.h>
#include <string.h>

const cmd_opt *opt_find(const cmd_opt *opts, const char *w) {
  for (const cmd_opt *o = opts; o && o->name; o++)
    if (strcmp(o->name, w) == 0) return o;
  return NULL;
}

int opt_lookup(const cmd_opt *opts, const char *w) {
  const cmd_opt *o = opt_find(opts, w);
  return o ? (int)(o - opts) : -1;
}

int opt_index(const char *const *choices, const char *w) {
  for (int i = 0; choices && choices[i]; i++)
    if (strcmp(choices[i], w) == 0) return i;
  return -1;
}

static void append(char *buf, size_t size, size_t *len, const char *a, const char *b) {
  int n = snprintf(buf + *len, size - *len, "%s%s", a, b);
  if (n > 0) *len = *len + (size_t)n < size ? *len + (size_t)n : size - 1;
}

char *opt_choice_list(const char *const *choices, const char *sep, const char *last, char *buf,
                      size_t size) {
  size_t len = 0;
  buf[0] = '\0';
  for (int i = 0; choices[i]; i++)
    append(buf, size, &len, i == 0 ? "" : choices[i + 1] ? sep : last, choices[i]);
  return buf;
}

char *opt_names(const cmd_opt *opts, const char *skip, char *buf, size_t size) {
  size_t len = 0;
  buf[0] = '\0';
  for (const cmd_opt *o = opts; o->name; o++)
    if (!skip || strcmp(o->name, skip) != 0) {
      append(buf, size, &len, len ? ", " : "", o->name);
      if (o->args && strcmp(o->args, "file") == 0) append(buf, size, &len, " FILE", "");
    }
  return buf;
}

int opt_need_value(cmd_session *s, int argc, int i, const char *kw, const char *what) {
  if (i + 1 < argc) return CMD_OK;
  return cmd_fail(s, i, "missing %s after '%s'; usage: %s", what, kw, s->cur_cmd->usage);
}

int opt_whole(cmd_session *s, char **argv, int argi, const char *what, double lo, double hi,
              long *n) {
  double x;
  if (cmd_arg_double(s, argv, argi, what, &x)) return CMD_ERR;
  if (x != floor(x) || x < lo || x > hi)
    return cmd_fail(s, argi, "%s = %s: expected a whole number from %.0f to %.0f", what,
                    argv[argi], lo, hi);
  *n = (long)x;
  return CMD_OK;
}

int opt_positive(cmd_session *s, char **argv, int argi, const char *what, const char *unit,
                 double *x) {
  if (cmd_arg_double(s, argv, argi, what, x)) return CMD_ERR;
  if (!(*x > 0))
    return cmd_fail(s, argi, "%s = %s%s%s: expected a positive number", what, argv[argi],
                    *unit ? " " : "", unit);
  return CMD_OK;
}

int opt_choice(cmd_session *s, int argc, char **argv, int i, const char *need,
               const char *const *choices, const char *sep, const char *last, int *out) {
  if (opt_need_value(s, argc, i, argv[i], need)) return CMD_ERR;
  int k = opt_index(choices, argv[i + 1]);
  if (k >= 0) return *out = k, CMD_OK;
  char list[256];
  return cmd_fail(s, i + 1, "%s '%s': accepted %s", argv[i], argv[i + 1],
                  opt_choice_list(choices, sep, last, list, sizeof list));
}

int opt_unknown(cmd_session *s, char **argv, int i, const cmd_opt *opts, const char *skip) {
  char list[512];
  return cmd_fail(s, i, "unexpected '%s': accepted %s; usage: %s", argv[i],
                  opt_names(opts, skip, list, sizeof list), s->cur_cmd->usage);
}
