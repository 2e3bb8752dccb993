/* stickslip program: the parts of src/cli shared between cli_main.c and cli_repl.c. */
#ifndef STICKSLIP_CLI_H
#define STICKSLIP_CLI_H

#include <signal.h>

#include "cmd.h"

/* Set to 1 by the SIGINT handler (cli_main.c); the only global mutable state of
 * the program besides what the session holds.  Whoever acts on it clears it. */
extern volatile sig_atomic_t cli_interrupted;

/* Runs the interactive readline prompt on the terminal until quit or Ctrl-D.
 * Returns the exit status (0). */
int cli_repl(cmd_session *s);

/* Columns of the terminal on fd (its window size, else $COLUMNS, else 80). */
int cli_terminal_width(int fd);
/* A stream writing to dest with lines wider than s->width (when > 0) broken
 * at blanks (cli_wrap.c); NULL when out of memory.  fclose flushes it. */
FILE *cli_wrap_open(FILE *dest, cmd_session *s, FILE **err, void **handle);
/* Emits what the stream holds back of a paragraph (after each command). */
void cli_wrap_release(void *handle);

/* The terminal's side of figures and the pager (cli_term.c) for a session
 * whose output is the terminal out_fd; NULL when out of memory.  Freed by
 * cli_term_close. */
const cmd_term *cli_term_open(cmd_session *s, int out_fd);
void cli_term_close(const cmd_term *t);

#endif
