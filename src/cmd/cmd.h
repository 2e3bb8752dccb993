/* stickslip command layer: the session, the command table and the helpers
 * every command family uses.
 *
 * Layers: src/cli (readline, argv, signals) feeds lines to cmd_exec_line /
 * cmd_run_stream here; they split a line into commands, look each one up in
 * the registry and call its `run`.  Commands are thin: parse arguments, call
 * the library, print the result.  The library never prints; commands print
 * results to s->out and report errors only through cmd_fail (which the
 * executor prints with the script location and a caret under the bad token).
 *
 * Ownership: the session owns everything it points to (the last run, the
 * history, the results journal); a command that replaces s->run frees the
 * old one through cmd_set_run.  Strings passed to commands (argv) belong to
 * the executor and live until the command returns.
 *
 * ---- Adding a command family (e.g. analysis, plot) ---------------------------
 *  1. Write src/cmd/NAME.c with `#include "cmd.h"`, the `run` functions and
 *        const cmd_family cmd_family_NAME = {"NAME", "Title for help", cmds};
 *     where `cmds` is a cmd_def array ended by an entry with name == NULL.
 *     Every command needs usage, summary and help (tests/cli check it).
 *  2. Add `cmd_src += files('NAME.c')` to src/cmd/meson.build.
 *  3. Add one line `X(cmd_family_NAME)` to CMD_FAMILIES in src/cmd/cmd_registry.c.
 * A command that computes something `save` should be able to recompute calls
 * cmd_remember(s, "slot", argc, argv) after it succeeded, or, when it used
 * another command's result (the last run, a limit cycle), cmd_journal_record
 * (cmd_journal.h) with the slots of what it used.
 *
 * ---- Adding a kind of result (what plot, report, save, show results use) ----
 *  1. Its value's struct in cmd_results.h and, in the file of the command
 *     that makes it, its description with designated initializers:
 *     const cmd_result_kind cmd_kind_NAME = {.name = "NAME", .size = sizeof
 *     value, .max = kept side by side, .free, .plots (the figures drawn from
 *     it), .report (its part of the report), .save (the words that replay a
 *     partial one), .params, .bytes, .describe (show results), .write
 *     (export ... of NAME), .headline (compare)}; NULL: not done.
 *  2. One entry X(cmd_kind_NAME) in CMD_RESULT_KINDS (cmd_results.h).
 *  3. The command: cmd_result_keep(s, &cmd_kind_NAME, name, &value) (after
 *     `as NAME`, cmd_take_as and cmd_result_keep_named), then
 *     cmd_result_remember(s, kept, argc, argv, from) for save; readers use
 *     cmd_result_value(s, &cmd_kind_NAME) or cmd_arg_result (by name).
 * save's slot, the figures' order in a saved script, the report, freeing,
 * show results, drop, compare, export ... of NAME and maxresults follow from
 * the description (doc/guide.md section 15).
 *
 * ---- Conventions for a command's run(s, argc, argv) ------------------------------
 *  - Check arguments first (cmd_check_argc, cmd_arg_double, cmd_arg_param,
 *    cmd_arg_series, cmd_arg_file_in; cmd_args.h for whole and positive
 *    numbers, a keyword's value and the options of the command's cmd_opt
 *    table): on any error return cmd_fail(...) with the session untouched.
 *    Messages name the value and what is accepted.
 *  - Keyword options: one cmd_opt table per command (or sub-command), named
 *    in its cmd_syntax, with every option's values, help line and range; the
 *    parser looks words up in it (opt_lookup, opt_value), completion, help
 *    CMD, doc/commands.md and doc/stickslip.1 are written from it, and
 *    tests/cli/test_options.py checks that they agree.  After a change,
 *    `meson compile -C build reference` writes doc/ again.
 *  - Results go to s->out (tables with cmd_table_*, numbers with cmd_fmt or
 *    ss_format_double); informational lines ("wrote x.png") only when
 *    !s->quiet.  Never print to stderr: cmd_fail does that for you.
 *  - Long computations pass s->stop to the library; when it reports SS_EINTR
 *    keep what is useful, cmd_fail(...) a note, and return CMD_INTR.
 *  - Files are written with cmd_write_atomic or cmd_atomic_open/commit.
 *  - The last transient is s->run (may be NULL: cmd_need_run), s->run_partial
 *    tells whether it stopped early.
 *  - help text: what it does, units, and an "Example:" line (tests/cli run
 *    `help` for every command and check there is one).
 */
#ifndef STICKSLIP_CMD_H
#define STICKSLIP_CMD_H

#include <signal.h>
#include <stdarg.h>
#include <stdio.h>

#include "stickslip/sim.h"
#include "stickslip/report.h" /* the paper's printed construction (characteristic, report) */

/* ---- Limits ---------------------------------------------------------------- */

#define CMD_LINE_MAX 4096  /* bytes in one (logical) input line */
#define CMD_ARGS_MAX 256   /* words in one command */
#define CMD_LOAD_DEPTH 16  /* nesting of load */
#define CMD_HISTORY_MAX 1000

/* ---- Status returned by a command's run and by the executor ---------------- */

enum {
  CMD_OK = 0,
  CMD_ERR = 1,  /* the command failed; the message was given to cmd_fail */
  CMD_INTR = 2, /* interrupted by Ctrl-C; the session is intact */
  CMD_QUIT = 3  /* quit/exit: stop reading input */
};

/* Argument kinds, for completion (src/cli) and for nothing else. */
enum {
  CMD_ARG_NONE = 0,
  CMD_ARG_PARAM,         /* every argument is a parameter name */
  CMD_ARG_PARAM_VALUE,   /* NAME VALUE pairs; VALUE completes choices/"rolling" */
  CMD_ARG_SERIES,        /* every argument is a series name */
  CMD_ARG_FILE,          /* every argument is a file name */
  CMD_ARG_FILE_SERIES,   /* a file, then series names */
  CMD_ARG_SERIES_TO_FILE,/* series names, then `to FILE` */
  CMD_ARG_COMMAND        /* command names (help) */
};

typedef struct cmd_session cmd_session;

/* What a command accepts, word by word: the one description of its keyword
 * options that the parser (cmd_args.h: opt_find, opt_value), completion
 * (cmd_complete), `help CMD` (cmd_help_text), the command reference and the
 * manual page (cmd_reference_write) all read, so that they cannot drift.
 * Kinds of words, space separated in `pos` and in an option's `args`:
 *   param, num, whole (a whole number), series, torque (a series in Nm),
 *   file, text, choice (one of the entry's or option's `choices`), coord (a
 *   basin's start coordinate: a description's rates and twists, else the
 *   `choices`), =WORD
 *   (that literal word);
 *   a kind ending in "..." repeats (one or more, until an option word);
 *   "[" in pos: the positionals after it are optional and the options may
 *   come from there on (without it they come after all positionals). */
typedef struct cmd_opt {
  const char *name;               /* the option word: "transient" */
  const char *args;               /* its values: "num", "" for none, "num =to num" */
  const char *const *choices;     /* for a "choice" value, NULL-terminated */
  const char *meta;               /* its values as help shows them: "T", "T0 T1";
                                     NULL: FILE for a file, a|b|c for a choice */
  const char *help;               /* one line for help, the reference and the
                                     manual (wrapped there); every option has one */
  const char *unit;               /* of a num value ("s", "rad/s"), or NULL */
  double lo, hi;                  /* accepted range of a num or whole value ... */
  int range;                      /* ... CMD_R_* bits: which bounds hold, open or not */
} cmd_opt;

enum { CMD_R_LO = 1, CMD_R_HI = 2, CMD_R_LO_OPEN = 4, CMD_R_HI_OPEN = 8 };
/* The usual ranges, for the tables: lo < x, lo < x < hi, lo <= x <= hi. */
#define CMD_GT(lo) (lo), 0, CMD_R_LO | CMD_R_LO_OPEN
#define CMD_OPEN(lo, hi) (lo), (hi), CMD_R_LO | CMD_R_HI | CMD_R_LO_OPEN | CMD_R_HI_OPEN
#define CMD_IN(lo, hi) (lo), (hi), CMD_R_LO | CMD_R_HI
#define CMD_OPT_END {NULL, NULL, NULL, NULL, NULL, NULL, 0, 0, 0}

typedef struct cmd_syntax {
  const char *sub;                /* the sub-command (first word) it applies to, or NULL */
  const char *pos;                /* positional words (after the sub-command) */
  const char *const *choices;     /* for a "choice" positional */
  const cmd_opt *opts;            /* options in any order, ended by {NULL}; or NULL */
} cmd_syntax;

/* One command.  Everything but `run` and `subcommands` is text for help. */
typedef struct cmd_def {
  const char *name;    /* what the user types (unambiguous prefixes accepted) */
  const char *usage;   /* "set NAME VALUE [NAME VALUE...]" */
  const char *summary; /* one line for `help` */
  const char *help;    /* syntax, meaning, units, an example; lines end in \n */
  /* argv[0] is the command's full name; returns a CMD_* status. */
  int (*run)(cmd_session *s, int argc, char **argv);
  const char *const *subcommands; /* NULL-terminated, completed first; or NULL */
  int arg_kind;                   /* CMD_ARG_*, for completion of the rest */
  /* When set, completion follows it instead of arg_kind: one entry, or one
   * per sub-command, ended by an entry with pos == NULL. */
  const cmd_syntax *syntax;
} cmd_def;

/* A family: one source file's commands, listed together in `help`. */
typedef struct cmd_family {
  const char *name;    /* "session", "run", "analysis" */
  const char *title;   /* heading in `help` */
  const cmd_def *cmds; /* ended by {NULL} */
} cmd_family;

/* ---- The terminal and the session's settings ------------------------------------ */

/* What the terminal the session's output shows on can do, as src/cli finds
 * out (its environment, its answers to queries, its window size). */
typedef struct cmd_term_caps {
  int proto;               /* SS_TERMIMG_* (stickslip/termimg.h); NONE: no images */
  int cols, rows;          /* its size in cells */
  int width_px, height_px; /* its text area in pixels; 0 when unknown */
  int max_w, max_h;        /* the largest image it takes (sixel); 0 when unknown */
  int colors;              /* sixel colour registers; 0 when unknown */
  char why[200];           /* when proto is NONE: why, for the note */
} cmd_term_caps;

/* The terminal, when the session's output is one (src/cli sets s->term at
 * the prompt on a terminal; NULL in scripts, -e, pipes and files, where
 * nothing but text is ever written).  The commands only ask; the terminal's
 * I/O is src/cli's. */
typedef struct cmd_term {
  void *ctx;
  /* Fills caps for the display setting mode (CMD_DISPLAY_*): the protocol
   * (forced or detected, once, with a time-out) and the sizes (each time). */
  void (*images)(void *ctx, int mode, cmd_term_caps *caps);
  /* Writes escape sequences to the terminal; 0, or -1 (errno set). */
  int (*write)(void *ctx, const char *data, size_t len);
  /* The pager: a stream the command prints into (NULL: print directly), and
   * its end, which shows what it holds on dest or through $PAGER. */
  FILE *(*page_open)(void *ctx);
  void (*page_close)(void *ctx, FILE *buf, FILE *dest);
} cmd_term;

/* The settings of the session (not parameters of the model: they change
 * what is shown, never a result; `set NAME VALUE` and `show settings`,
 * cmd_display.c). */
enum { CMD_DISPLAY_AUTO, CMD_DISPLAY_KITTY, CMD_DISPLAY_ITERM, CMD_DISPLAY_SIXEL,
       CMD_DISPLAY_NONE };
typedef struct cmd_settings {
  int display;    /* CMD_DISPLAY_*: how figures without `to FILE` are shown */
  int pager;      /* 1: long output at the prompt through $PAGER */
  int maxresults; /* results kept under names at most (cmd_named.c) */
} cmd_settings;

/* ---- The session ------------------------------------------------------------- */


/* All state of one stickslip session.  No other global mutable state exists
 * except the SIGINT flag that `stop` points to. */
struct cmd_session {
  ss_params p;          /* current parameters (set/reset change them) */
  ss_run *run;          /* last run, owned; NULL before the first `run` */
  int run_partial;      /* 1 when the last run stopped early (Ctrl-C or failure) */
  double run_wall;      /* wall time of the last run, s */
  const volatile sig_atomic_t *stop; /* set by the SIGINT handler; may be NULL */

  FILE *out;            /* results (stdout) */
  FILE *err;            /* messages (stderr) */
  int quiet;            /* -q: no banner, no summaries beyond the results */
  int interactive;      /* 1 at the readline prompt (errors without FILE:LINE:) */
  int keep_going;       /* --keep-going: scripts continue after an error */
  int errors;           /* number of failed commands so far */
  const char *version_extra; /* e.g. "readline 8.2", set by src/cli; may be NULL */

  /* Where the executor is: for FILE:LINE: prefixes and carets. */
  const char *where_file; /* "quick.ss", "-e", "<stdin>"; NULL at the prompt */
  long where_line;        /* line (1-based) where the current command started */
  const char *cur_line;   /* the logical line being executed */
  const int *cur_off;     /* byte offset in cur_line of each word of the command */
  int cur_argc;           /* number of words */
  const cmd_def *cur_cmd; /* the command running (for usage in messages) */

  /* The failure reported by the running command (cmd_fail). */
  char fail_msg[1024];  /* empty when none */
  int fail_arg;         /* word index the message points at, -1 for none */
  int fail_silent;      /* 1: already reported (a nested script's error) */

  /* Nesting of load: identity of each file being read. */
  int depth;
  struct { unsigned long long dev, ino; char name[256]; } loading[CMD_LOAD_DEPTH];

  /* History of top-level commands, quoted back (exact inverse of parsing). */
  char *hist[CMD_HISTORY_MAX]; /* ring buffer of owned strings */
  long nhist;                  /* total entries ever added */

  /* The results journal: what `save` replays (cmd_journal.h); owned, NULL
   * until the first command that makes a result. */
  struct cmd_journal *journal;

  int width;           /* columns of the terminal s->out shows on, 0 = no limit
                          (set at the prompt; tables are narrowed to it) */

  /* Results of the analysis and figure commands, for plot and report
   * (cmd_results.h); owned, NULL until the first use of cmd_results_get. */
  struct cmd_results *res;

  const cmd_term *term; /* NULL unless the output is a terminal (src/cli) */
  cmd_settings set;     /* display, pager */
  struct cmd_shown *shown; /* the last figure (plot save), owned; may be NULL */

  /* The session's drive when a description is loaded (drive load; cmd_drive.c),
   * owned; NULL: the paper's drive of the parameter table. */
  struct cmd_drive *drv;
};

/* The description commands behind run, events, export, set and show
 * (cmd_drive.c) when a description is the session's drive. */
int cmd_drive_run(cmd_session *s, double T);
int cmd_drive_events(cmd_session *s, long nmax);
int cmd_drive_export(cmd_session *s, int argc, char **argv);
/* set: *handled 1 when NAME is the drive's (an element's ELEMENT.KEY or an
 * alias), 0 for a solver setting of the parameter table. */
int cmd_drive_set(cmd_session *s, int argc, char **argv, int *handled);
void cmd_drive_show(cmd_session *s);
/* show NAME on a description: one line for its parameter NAME (ELEMENT.KEY
 * or an alias) with unit, range and meaning; 0 when NAME is none of them. */
int cmd_drive_show_param(cmd_session *s, const char *name);
/* help NAME for a parameter or series of the loaded description: 1 when it
 * printed, 0 when NAME is none of them (or no description is loaded). */
int cmd_drive_help(cmd_session *s, const char *topic);
/* Whether NAME is a parameter of the loaded description; its name ("paper"
 * when none is loaded). */
int cmd_drive_knows(const cmd_session *s, const char *name);
const char *cmd_drive_name(const cmd_session *s);
/* add(ctx, NAME) for every parameter of the loaded description and its
 * aliases; 0 (and nothing added) when none is loaded. */
int cmd_drive_param_names(const cmd_session *s, void (*add)(void *ctx, const char *word),
                          void *ctx);
/* add(ctx, NAME) for every series of a run on the loaded description (only
 * the torques: torque_only); 0 when none is loaded. */
int cmd_drive_series_names(const cmd_session *s, int torque_only,
                           void (*add)(void *ctx, const char *word), void *ctx);
/* The session completion works for (cli_repl sets it): the loaded
 * description's parameters are completed instead of the paper's table. */
void cmd_complete_session(const cmd_session *s);
/* The commands that work on a description; the others refuse by name. */
int cmd_drive_allows(const cmd_session *s, const char *command);
/* The session's description (NULL: the paper's drive of the table) and
 * where it was loaded from (its NAME or FILE). */
const ss_drive *cmd_drive_desc(const cmd_session *s);
const char *cmd_drive_source(const cmd_session *s);
/* A series of the description by name (its unit in *unit), NULL when it has
 * none so named; its value at output point k of a run on the description
 * (pure: a sweep's threads call it). */
const void *cmd_drive_series_find(const cmd_session *s, const char *name, const char **unit);
double cmd_drive_series_value(const cmd_session *s, const void *series, const ss_run *r,
                              size_t k);
/* The analyses on a description (src/cmd/cmd_drive_ana.c): equilibria,
 * branch steady, branch hopf and sweep when a description is loaded. */
int cmd_drive_equilibria(cmd_session *s, int argc, char **argv);
int cmd_drive_branch_steady(cmd_session *s, int argc, char **argv);
int cmd_drive_branch_hopf(cmd_session *s, int argc, char **argv);
int cmd_drive_branch_cycle(cmd_session *s, int argc, char **argv);
int cmd_drive_branch_onset(cmd_session *s, int argc, char **argv);
int cmd_drive_sweep_follow(cmd_session *s, int argc, char **argv);
int cmd_drive_sweep(cmd_session *s, int argc, char **argv);
/* 1 when command needs a constant vehicle speed and the drive moves (said so). */
int cmd_drive_refuses(cmd_session *s, const char *command);
/* The loaded description for the analyses: its system rebuilt with the
 * session's friction treatment and the description (SS_EINVAL without one);
 * its series as quantities of the state (up to max; returns how many); the
 * coordinate and gear factor of inertia NAME (returns its index, -1 for no
 * such inertia); the last run on it (NULL before one). */
int cmd_drive_system(cmd_session *s, const ss_system **sys, const ss_drive **d, ss_error *e);
int cmd_drive_quantities(const cmd_session *s, ss_quantity *q, int max);
int cmd_drive_inertia(const cmd_session *s, const char *name, int *dof, double *g);
const ss_run *cmd_drive_last_run(const cmd_session *s);
void cmd_drive_free(cmd_session *s);

/* Initialises s with default parameters, stdout/stderr and no run. */
void cmd_session_init(cmd_session *s);
/* Frees everything the session owns (s itself is the caller's). */
void cmd_session_free(cmd_session *s);

/* ---- Registry ---------------------------------------------------------------- */

/* The families in registration order, ended by NULL. */
const cmd_family *const *cmd_families(void);
/* Exact name, then a unique prefix.  NULL if none; *ambiguous set to 1 when
 * the prefix matched several (then `list` gets them, comma separated). */
const cmd_def *cmd_lookup(const char *name, int *ambiguous, char *list, size_t size);
/* Exact name only (no prefixes). */
const cmd_def *cmd_find_exact(const char *name);
/* Iterates over every defined command: i = 0, 1, ... until NULL. */
const cmd_def *cmd_at(size_t i);

/* The help text of a command: its cmd_def help with, before the "Example:"
 * line, the options of its table ("Options:", one entry each with its
 * values, help, range or choices), wrapped to width columns. */
struct ss_sbuf;
void cmd_help_text(const cmd_def *c, int width, struct ss_sbuf *out);
/* The options' section of that text alone (empty when it has none). */
void cmd_options_text(const cmd_def *c, int width, struct ss_sbuf *out);
/* The accepted values of option o as text: "a whole number from 1 to 2",
 * "TOL > 0 and < 0.1", "stick or level"; "" when anything goes. */
char *cmd_opt_accepted(const cmd_opt *o, char *buf, size_t size);
/* The values of option o as usage shows them: "TMAX", "stick|level", "FILE". */
const char *cmd_opt_meta(const cmd_opt *o, char *buf, size_t size);

/* The program's own options (src/cli/cli_main.c), for the manual page. */
typedef struct cmd_prog_opt {
  const char *flags; /* "-q, --quiet" */
  const char *arg;   /* "COMMANDS", or NULL */
  const char *help;  /* one line */
} cmd_prog_opt;
/* Writes the command reference from the command table: format "md"
 * (doc/commands.md), "man" (doc/stickslip.1, with the program's options
 * popts ended by {NULL}) or "json" (the table, for the tests).  0, or -1 for
 * an unknown format. */
int cmd_reference_write(FILE *f, const char *format, const cmd_prog_opt *popts);

/* Completion of the word after the argc words of argv (argc = 0: a command
 * name): calls add(ctx, candidate) for every word that can stand there
 * (the caller filters by what is typed).  Returns 1 when the word is a file
 * name (complete from the file system instead), else 0. */
int cmd_complete(int argc, char **argv, void (*add)(void *ctx, const char *word), void *ctx);

/* The settings' table (cmd_display.c): the setting named name, or NULL;
 * name and choices of the i-th (NULL past the last). */
typedef struct cmd_setting {
  const char *name;
  const char *const *choices; /* NULL-terminated; the value is the index; NULL: a whole number */
  const char *help;
  int lo, hi, def; /* a whole number's range and default (choices NULL) */
  /* refuses the whole number n (word i) for the session as it is: CMD_OK, or
   * CMD_ERR after cmd_fail; NULL: every n in range */
  int (*check)(cmd_session *s, int i, long n);
} cmd_setting;
const cmd_setting *cmd_setting_find(const char *name);
const cmd_setting *cmd_setting_at(size_t i);
/* Sets word argv[i+1] as the value of setting argv[i] into *set (a copy:
 * `set` applies it with the parameters); CMD_OK or CMD_ERR after cmd_fail. */
int cmd_setting_parse(cmd_session *s, char **argv, int i, cmd_settings *set);
/* The value of setting st in set, as its choice's name or its number
 * (written into buf of n bytes). */
const char *cmd_setting_value(const cmd_setting *st, const cmd_settings *set, char *buf, size_t n);
/* The settings of a new session (and show settings' defaults). */
void cmd_settings_default(cmd_settings *set);
/* `show settings`: the table of settings with their values. */
void cmd_settings_show(cmd_session *s);
/* 1 when the command's output can be long (help, show, ...): at the prompt
 * it goes through the pager (cmd_exec.c asks). */
int cmd_pages(const cmd_def *c, int argc, char **argv);
/* Frees the session's last figure (cmd_session_free). */
void cmd_shown_free(struct cmd_shown *sh);

/* ---- Executing input ------------------------------------------------------------ */

/* Executes one logical line (several commands separated by `;`).  Returns
 * CMD_OK, CMD_ERR (reported), CMD_INTR or CMD_QUIT.  With keep_going the
 * commands after a failed one on the same line still run. */
int cmd_exec_line(cmd_session *s, const char *line);
/* Reads a script from f (name for messages), line by line with `\`
 * continuation, and executes it.  Stops at the first error unless
 * keep_going.  Returns like cmd_exec_line (CMD_ERR if any command failed). */
int cmd_run_stream(cmd_session *s, FILE *f, const char *name);
/* 1 when the line ends with an unquoted, uncommented `\`: the prompt should
 * read another line and append it (without the backslash). */
int cmd_line_continues(const char *line);
/* Opens and runs a script file with the nesting checks of `load`. */
int cmd_run_file(cmd_session *s, const char *path);
/* Prints the failure recorded by cmd_fail with location and caret, and
 * clears it.  Used by the executor; exported for src/cli. */
void cmd_report_failure(cmd_session *s);
/* Prints a message with the current location prefix (for errors found
 * before a command runs: overlong lines, bad bytes, bad quotes). */
void cmd_report(cmd_session *s, int off, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* ---- Tokenizer and its exact inverse ----------------------------------------- */

/* Result of splitting a line. */
typedef struct cmd_words {
  int argc;
  char *argv[CMD_ARGS_MAX + 1]; /* owned by the struct (cmd_words_free) */
  int off[CMD_ARGS_MAX + 1];    /* byte offset where each word starts */
  int next;       /* offset after a `;` where the next command starts, -1: none */
  int continued;  /* 1: the line ends with an unquoted `\` (continuation) */
} cmd_words;

/* Splits one command from line+start up to an unquoted `;`, a `#` comment or
 * the end.  Words: runs of non-blank bytes, or '...' (no escapes except \' and
 * \\) or "..." (\" \\ \n \t \r \xHH).  Returns 0, or -1 with msg (and *erroff,
 * the offset of the fault) filled. */
int cmd_split(const char *line, int start, cmd_words *w, char *msg, size_t size, int *erroff);
void cmd_words_free(cmd_words *w);
/* Appends word to buf quoted so that cmd_split gives it back unchanged;
 * returns 0, or -1 if it does not fit. */
int cmd_quote(const char *word, char *buf, size_t size);
/* Joins argv quoted back into one line (malloc'd, caller frees). */
char *cmd_quote_args(int argc, char **argv);
/* Checks raw input: NUL bytes (len > strlen), invalid UTF-8, control
 * characters other than tab.  Returns -1 and fills msg/erroff on a fault. */
int cmd_check_bytes(const char *line, size_t len, char *msg, size_t size, int *erroff);

/* ---- Helpers for commands ---------------------------------------------------- */

/* Records a failure message (printf style) pointing at word argi (-1: none)
 * and returns CMD_ERR.  The message is prefixed with the command's name. */
int cmd_fail(cmd_session *s, int argi, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Checks min <= argc-1 <= max (max < 0: no limit); on failure records the
 * standard message ("missing ...", "too many arguments") with the usage. */
int cmd_check_argc(cmd_session *s, int argc, char **argv, int min, int max, const char *what);
/* Parses word argi as a finite number; `what` names it ("end time T").  The
 * message is ss_parse_double's. */
int cmd_arg_double(cmd_session *s, char **argv, int argi, const char *what, double *x);
/* Looks up a parameter / series by exact name; on failure the message names
 * it and suggests the nearest ("did you mean M0?"). */
int cmd_arg_param(cmd_session *s, char **argv, int argi, const ss_param_info **pi);
int cmd_arg_series(cmd_session *s, char **argv, int argi, const ss_series_info **si);
/* Checks that word argi names a readable regular file. */
int cmd_arg_file_in(cmd_session *s, char **argv, int argi);
/* `set friction LAW ...` (cmd_friction.c): whether the word names a law, and
 * the setting of law, preset or table into p from argv[i] = "friction";
 * returns the words used, or -1 after cmd_fail. */
int cmd_friction_is_law(const char *word);
int cmd_set_friction(cmd_session *s, ss_params *p, int argc, char **argv, int i);
/* save: the line that sets the table t again from any directory, `set
 * friction table ABSOLUTE_PATH hash HEX` (HEX a hash of its points: a file
 * that no longer holds them is refused when the replay reads it). */
void cmd_friction_table_line(const ss_law_table *t, char *line, size_t size);
/* Seconds on the monotonic clock (src/cmd/cmd_args.c). */
double cmd_now_s(void);
/* Requires a last run; otherwise "no run yet: use run T first". */
int cmd_need_run(cmd_session *s);
/* Replaces the session's last run (frees the old one); run may be NULL. */
void cmd_set_run(cmd_session *s, ss_run *run);
/* Writes the series si[0..n-1] of run as CSV, a header with units then a row
 * per output point (export; cmd_run.c).  0, or -1 on a write error. */
int cmd_run_write_csv(FILE *f, const ss_run *run, const ss_series_info *const *si, int n);
/* Prints the summary of the last run that `run` prints (cmd_run.c; `show run`). */
void cmd_print_run_summary(cmd_session *s);
/* A warning on s->err when the session's parameters make transients very
 * slow (ss_params_slow): for a run of T simulated seconds when T > 0 and
 * it will take more than a few seconds; when T <= 0 (after set), per
 * simulated second, and only when the reason differs from `before`'s (may
 * be NULL).  cmd_run.c. */
void cmd_warn_slow(cmd_session *s, const ss_params *before, double T);
/* The nearest of `n` candidates (names(i)) to word within edit distance 2,
 * or a case-insensitive / prefix match; NULL if none. */
const char *cmd_suggest(const char *word, size_t n, const char *(*name)(size_t i));
/* Levenshtein distance (bytes), capped at 100. */
int cmd_edit_distance(const char *a, const char *b);
/* Records a command for `save` as holding the result `slot` (replacing the
 * slot's last holder) and the file of its `to FILE` clause, made from no
 * other result (cmd_journal.h records one made from others). */
void cmd_remember(cmd_session *s, const char *slot, int argc, char **argv);
/* Appends a top-level command to the history. */
void cmd_history_add(cmd_session *s, const char *line);
/* Formats a number for output: the shortest %.{6..17}g that reads back
 * exactly (the same text as ss_format_double, faster). */
char *cmd_fmt(double x, char *buf, size_t size);
/* The file of a `to FILE` clause (src/cmd/cmd_outfile.c). */
enum { OUT_NONE = 0, OUT_CSV = 1, OUT_JSON = 2 };
typedef struct out_file {
  const char *path;
  int argi; /* word index of the file name, for messages */
  int fmt;  /* OUT_* */
} out_file;
/* Parses `to FILE` at word i (argv[i] is "to"); returns the words used (2)
 * or -1 after cmd_fail.  `to -` (CSV) and `to -.json` are standard output
 * (cmd_data_to_stdout). */
int cmd_take_to(cmd_session *s, int argc, char **argv, int i, out_file *of);
/* 1 when path is "-", standard output. */
int cmd_is_stdout(const char *path);
/* A command that writes its data to standard output sends everything else it
 * prints (its table, notes) to s->err until it returns (the executor puts
 * s->out back), so that only the data goes down a pipe; no "wrote" line. */
void cmd_data_to_stdout(cmd_session *s);
/* Writes a sweep's CSV or JSON (fmt OUT_*) atomically, as `sweep ... to FILE`
 * does; command is the sweep without shard, threads and to (src/cmd/cmd_sweep_out.c;
 * merge writes the whole grid of its shards with it). */
struct ss_sweep_spec;
struct ss_sweep_result;
struct ss_boundary;
struct ss_fold;
int cmd_sweep_write(cmd_session *s, int argi, const char *path, int fmt,
                    const struct ss_sweep_spec *sp, const struct ss_sweep_result *r,
                    const char *command, const struct ss_boundary *b, int nb,
                    int boundaries_done, double bound_tol, const struct ss_fold *f, int nf);
/* The build's identity, "stickslip 0.1.0 (git ..., gcc ..., SUNDIALS ...)",
 * written into the files of sharded computations (src/cmd/cmd_merge.c). */
const char *cmd_build_id(void);
/* A sweep's or basin's words without shard K/N, threads K, points LIST and
 * to FILE (options from word `first` on): what every shard of one grid has in
 * common, the command merge checks (cmd_sweep.c; malloc'd, NULL when out of
 * memory). */
char *cmd_shard_command(int argc, char **argv, int first);
/* `version` and --version: the version, the commit, the compiler, SUNDIALS,
 * extra (the line editor; may be NULL) and the build id (src/cmd/cmd_merge.c). */
void cmd_version_print(FILE *f, const char *extra);
/* branch cycle PARAM TO ...: argv[first] is PARAM (src/cmd/cmd_branch_cycle.c). */
int cmd_branch_cycle(cmd_session *s, int argc, char **argv, int first);
/* branch lpc|ns|pd PARAM1 PARAM2 FROM2 TO2 ...: argv[first] is PARAM1, kind SS_C2C_*
 * (src/cmd/cmd_branch_bif2.c). */
int cmd_branch_c2c(cmd_session *s, int argc, char **argv, int first, int kind);
/* What branch lpc|ns|pd takes after PARAM1 PARAM2 FROM2 TO2, on the paper's drive and on a
 * description (cmd_drive_cycle.c): the options from word i0 on (cmd_c2c_options; kind the
 * result kind `as NAME` keeps, NULL: the paper's curve), the start point on the branch b
 * (cmd_c2c_pick_point: at K, point N, else its first special point of the kind; *from says
 * which), and the curve's table with its ends and named points (cmd_c2c_print). */
typedef struct cmd_c2c_opts {
  double from2, to2, from1, to1;
  const char *from;   /* the branch kept under this name (NULL: the last) */
  long at, point;     /* special point / branch point, 1-based (0: not given) */
  ss_c2c_opts o;
  const struct cmd_result_kind *kind;
  const char *name;
  out_file of;
} cmd_c2c_opts;
int cmd_c2c_options(cmd_session *s, int argc, char **argv, int i0, const char *usage,
                    cmd_c2c_opts *A);
int cmd_c2c_pick_point(cmd_session *s, const ss_cycle_branch *b, const cmd_c2c_opts *A, int kind,
                       const char *p1, const ss_cycle_point **cp, double *x1, char *from,
                       size_t size);
void cmd_c2c_print(cmd_session *s, const ss_c2c_curve *c);
int cmd_drive_branch_c2c(cmd_session *s, int argc, char **argv, int kind);
/* branch onset PARAM1 PARAM2 FROM2 TO2 N2 ... (src/cmd/cmd_branch_onset.c). */
int cmd_branch_onset(cmd_session *s, int argc, char **argv, int first);
/* sweep PARAM FROM TO N follow ... (src/cmd/cmd_basin.c). */
int cmd_sweep_follow(cmd_session *s, int argc, char **argv);

/* The width text and tables keep to when the output is not a terminal. */
#define CMD_TEXT_WIDTH 80

/* A table printed with aligned columns; units go in the header as "[unit]". */
typedef struct cmd_table {
  int ncols;
  const char **head;   /* column headings */
  const char **unit;   /* units or NULL/"" */
  const char *align;   /* one 'l' or 'r' per column */
  char **cells;        /* rows * ncols owned strings */
  int nrows, cap;
} cmd_table;

void cmd_table_init(cmd_table *t, int ncols, const char **head, const char **unit,
                    const char *align);
/* Adds a row of ncols cells (copied). */
int cmd_table_row(cmd_table *t, const char *const *cells);
/* Adds a separator/heading line spanning the table (e.g. a group name). */
int cmd_table_heading(cmd_table *t, const char *text);
void cmd_table_print(const cmd_table *t, FILE *f, int indent);
/* Prints to s->out; wider than s->width (when set), the columns are shown in
 * blocks that fit, each repeating the first column; without a width (not a
 * terminal) one row per line, and a line after a table wider than
 * CMD_TEXT_WIDTH columns that says why. */
void cmd_table_show(cmd_session *s, const cmd_table *t, int indent);
void cmd_table_free(cmd_table *t);

/* Writing a file atomically (ss_atomic_open: a temporary file in the same
 * directory, synced and renamed over the target on commit; removed on
 * abort), through a FILE*. */
typedef struct cmd_atomic {
  ss_atomic file; /* the target, its temporary name (stickslip/base.h) */
  FILE *f;        /* open for writing, or NULL */
} cmd_atomic;

/* Opens the temporary file; on failure records the message (naming the
 * file and the system's reason) and returns CMD_ERR. */
int cmd_atomic_open(cmd_session *s, int argi, const char *path, cmd_atomic *a);
/* Flushes, closes and renames; on any failure removes the temporary file,
 * records the message and returns CMD_ERR. */
int cmd_atomic_commit(cmd_session *s, int argi, cmd_atomic *a);
/* Closes and removes the temporary file. */
void cmd_atomic_abort(cmd_atomic *a);
/* The whole thing with a writer callback returning 0 on success. */
int cmd_write_atomic(cmd_session *s, int argi, const char *path,
                     int (*writer)(FILE *f, void *ctx), void *ctx);
/* The file of a `to FILE` clause written with csv or json by its format
 * (atomically), then "wrote FILE" unless quiet; nothing when no file was
 * asked for.  CMD_OK, or CMD_ERR (the message recorded). */
int cmd_write_out(cmd_session *s, const out_file *of, int (*csv)(FILE *f, void *ctx),
                  int (*json)(FILE *f, void *ctx), void *ctx);

#endif
