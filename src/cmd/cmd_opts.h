/* A small option parser for the commands: keyword options with a value,
 * keyword choices (`track largest|least|most`) and the checkoption-style
 * message for an unknown word.  The options are the command's cmd_opt table
 * (cmd.h), the same table completion reads, so a new option is one entry. */
#ifndef STICKSLIP_CMD_OPTS_H
#define STICKSLIP_CMD_OPTS_H

#include <stddef.h>

#include "cmd.h"

/* The option of the table named w, or NULL; opt_lookup: its index, or -1
 * (a command switches on it, its table written with designated initializers
 * of an enum, so that the two stay in step). */
const cmd_opt *opt_find(const cmd_opt *opts, const char *w);
int opt_lookup(const cmd_opt *opts, const char *w);
/* The index of w in the NULL-terminated choices, or -1. */
int opt_index(const char *const *choices, const char *w);
/* The names of an option table, "a, b, to FILE" (an option taking a file
 * is shown with it; skip: a name left out, or NULL), into buf. */
char *opt_names(const cmd_opt *opts, const char *skip, char *buf, size_t size);
/* The choices as "a, b, c" (sep ", ", last ", ") or "a or b" (last " or "). */
char *opt_choice_list(const char *const *choices, const char *sep, const char *last, char *buf,
                      size_t size);

/* Requires a value word after keyword word i ("missing WHAT after 'KW';
 * usage: ..."). */
int opt_need_value(cmd_session *s, int argc, int i, const char *kw, const char *what);
/* A whole number in [lo, hi] from word argi. */
int opt_whole(cmd_session *s, char **argv, int argi, const char *what, double lo, double hi,
              long *n);
/* A positive number from word argi (the unit in the message). */
int opt_positive(cmd_session *s, char **argv, int argi, const char *what, const char *unit,
                 double *x);
/* The keyword choice after word i (argv[i] the keyword): needs a value
 * (`need` names it), sets *out to its index in choices; else "KW 'x':
 * accepted a, b, c" (sep and last as opt_choice_list).  Returns CMD_OK or
 * CMD_ERR. */
int opt_choice(cmd_session *s, int argc, char **argv, int i, const char *need,
               const char *const *choices, const char *sep, const char *last, int *out);
/* The checkoption message for an unknown word: "unexpected 'x': accepted
 * a, b, c; usage: ..." with the table's names (skip one, or NULL); returns
 * CMD_ERR. */
int opt_unknown(cmd_session *s, char **argv, int i, const cmd_opt *opts, const char *skip);

#endif
