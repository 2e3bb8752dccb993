/* The interactive prompt: GNU readline with completion of commands,
 * sub-commands, parameter names, choice values, series and file names, and a
 * history file kept across sessions.
 *
 * Signals: readline's own handlers are off (rl_catch_signals = 0).  SIGINT
 * only sets cli_interrupted; the blocking read inside readline returns EINTR
 * and readline calls rl_signal_event_hook, where the line is abandoned.
 * During a command the terminal is back in its normal mode, so Ctrl-C stops
 * a run through the same flag (the simulator polls it). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/select.h>
#include <sys/stat.h>
#include <signal.h>
#include <unistd.h>

#include <readline/history.h>
#include <readline/readline.h>

#include "cli.h"

#define PROMPT "stickslip> "
#define PROMPT2 "         > "

/* ---- History file ------------------------------------------------------------ */

/* $XDG_STATE_HOME/stickslip/history, or ~/.local/state/stickslip/history;
 * creates the directories.  Returns 0 and fills path, or -1 with path
 * naming the directory that could not be made and errno set. */
static int history_path(char *path, size_t size) {
  const char *xdg = getenv("XDG_STATE_HOME");
  const char *home = getenv("HOME");
  char dir[4096];
  if (xdg && *xdg)
    snprintf(dir, sizeof dir, "%s/stickslip", xdg);
  else if (home && *home)
    snprintf(dir, sizeof dir, "%s/.local/state/stickslip", home);
  else {
    snprintf(path, size, "(neither XDG_STATE_HOME nor HOME is set)");
    errno = ENOENT;
    return -1;
  }
  /* mkdir -p */
  for (char *p = dir + 1; *p; p++)
    if (*p == '/') {
      *p = '\0';
      mkdir(dir, 0700);
      *p = '/';
    }
  if (mkdir(dir, 0700) != 0 && errno != EEXIST) {
    int e = errno;
    snprintf(path, size, "%s", dir);
    errno = e;
    return -1;
  }
  if ((size_t)snprintf(path, size, "%s/history", dir) >= size) return -1;
  return 0;
}

/* ---- Completion -------------------------------------------------------------- */

/* A growing list of malloc'd candidates. */
typedef struct cands {
  char **v;
  size_t n, cap;
  const char *text;
  size_t len;
} cands;

static void add(cands *c, const char *name) {
  if (strncmp(name, c->text, c->len) != 0) return;
  for (size_t i = 0; i < c->n; i++)
    if (strcmp(c->v[i + 1], name) == 0) return;
  if (c->n + 2 >= c->cap) {
    size_t cap = c->cap ? 2 * c->cap : 32;
    char **v = realloc(c->v, cap * sizeof *v);
    if (!v) return;
    c->v = v;
    c->cap = cap;
  }
  c->v[++c->n] = strdup(name);
  c->v[c->n + 1] = NULL;
}

/* readline's match array: [0] the longest common prefix, then the matches. */
static char **cands_matches(cands *c) {
  if (c->n == 0) {
    free(c->v);
    return NULL;
  }
  size_t l = strlen(c->v[1]);
  for (size_t i = 2; i <= c->n; i++) {
    size_t k = 0;
    while (k < l && c->v[i][k] == c->v[1][k]) k++;
    l = k;
  }
  c->v[0] = strndup(c->v[1], l);
  return c->v;
}

static void add_cb(void *ctx, const char *word) { add(ctx, word); }

/* Words of the current command before the one being completed; the
 * candidates come from the command's own table (cmd_complete). */
static char **complete(const char *text, int start, int end) {
  (void)end;
  rl_attempted_completion_over = 1; /* no file names unless asked for */
  char *head = strndup(rl_line_buffer, (size_t)start);
  if (!head) return NULL;
  cmd_words w;
  char msg[128];
  int off, pos = 0;
  w.argc = 0;
  /* The command being typed is the last one after a `;`. */
  for (;;) {
    if (cmd_split(head, pos, &w, msg, sizeof msg, &off)) {
      free(head);
      rl_attempted_completion_over = 0; /* inside a quote: file names */
      return NULL;
    }
    if (w.next < 0) break;
    pos = w.next;
    cmd_words_free(&w);
  }
  free(head);
  cands c = {NULL, 0, 0, text, strlen(text)};
  if (cmd_complete(w.argc, w.argv, add_cb, &c)) {
    rl_attempted_completion_over = 0; /* a file name */
    cmd_words_free(&w);
    for (size_t i = 1; i <= c.n; i++) free(c.v[i]);
    free(c.v);
    return NULL;
  }
  cmd_words_free(&w);
  return cands_matches(&c);
}

/* ---- Ctrl-C at the prompt ---------------------------------------------------- */

/* readline's character source.  SIGINT abandons the line being edited: it is
 * emptied and accepted, so readline returns "" and the loop prompts again.
 * SIGINT stays blocked except inside pselect, so a Ctrl-C that arrives while
 * readline is busy is seen before the next wait instead of being lost. */
static int getc_interruptible(FILE *f) {
  int fd = fileno(f);
  sigset_t block, old;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigprocmask(SIG_BLOCK, &block, &old);
  int c = EOF;
  for (;;) {
    if (cli_interrupted) {
      /* The flag stays set: the loop sees it and drops the line. */
      rl_replace_line("", 0);
      rl_point = rl_end = rl_mark = 0;
      fputs("^C", rl_outstream ? rl_outstream : stdout);
      c = '\n';
      break;
    }
    fd_set fds;
    FD_ZERO(&fds);
    FD_SET(fd, &fds);
    int r = pselect(fd + 1, &fds, NULL, NULL, NULL, &old);
    if (r < 0) {
      if (errno != EINTR) break;
      rl_check_signals(); /* SIGWINCH and the like, for readline */
      continue;
    }
    unsigned char ch;
    ssize_t n = read(fd, &ch, 1);
    if (n == 1) {
      c = ch;
      break;
    }
    if (n < 0 && errno == EINTR) continue;
    break; /* end of input or an error */
  }
  sigprocmask(SIG_SETMASK, &old, NULL);
  return c;
}

/* ---- The loop ---------------------------------------------------------------- */

/* The history file and whether its trouble has been said. */
typedef struct history_file {
  char path[4096];
  int have, said;
} history_file;

/* Opens the history (said once when it cannot be kept; the session goes on). */
static void history_open(cmd_session *s, history_file *h) {
  h->have = history_path(h->path, sizeof h->path) == 0;
  h->said = 0;
  if (!h->have) {
    fprintf(s->err, "stickslip: the command history will not be saved: cannot create %s: %s\n",
            h->path, strerror(errno));
    h->said = 1;
  }
  using_history();
  stifle_history(CMD_HISTORY_MAX);
  if (h->have) read_history(h->path);
}

/* Adds a line to the history unless it starts with a space or repeats the
 * last one; written at once, so a crash or a second session loses nothing. */
static void history_keep(cmd_session *s, history_file *h, const char *line) {
  HIST_ENTRY *prev = history_length > 0 ? history_get(history_base + history_length - 1) : NULL;
  if (line[0] == ' ' || (prev && strcmp(prev->line, line) == 0)) return;
  add_history(line);
  if (!h->have) return;
  struct stat st;
  int e = stat(h->path, &st) == 0 ? append_history(1, h->path) : write_history(h->path);
  if (e && !h->said) {
    fprintf(s->err, "stickslip: the command history is not saved: cannot write %s: %s\n",
            h->path, strerror(e));
    h->said = 1;
  }
}

/* The next line typed: a trailing backslash continues it at a second prompt.
 * *eof set at Ctrl-D on the first prompt; NULL without *eof: nothing to run
 * (empty, or Ctrl-C or Ctrl-D in a continuation). */
static char *read_line(int *eof) {
  *eof = 0;
  cli_interrupted = 0;
  char *line = readline(PROMPT);
  if (!line) {
    *eof = 1;
    return NULL;
  }
  if (!*line || cli_interrupted) {
    free(line);
    return NULL;
  }
  while (cmd_line_continues(line)) {
    line[strlen(line) - 1] = '\0';
    char *more = readline(PROMPT2);
    if (!more || cli_interrupted) {
      free(more);
      free(line); /* Ctrl-C or Ctrl-D in a continuation: drop the line */
      return NULL;
    }
    size_t a = strlen(line), b = strlen(more);
    char *j = realloc(line, a + b + 1);
    if (!j) {
      free(more);
      break;
    }
    memcpy(j + a, more, b + 1);
    line = j;
    free(more);
  }
  return line;
}

static void readline_setup(void) {
  rl_readline_name = "stickslip";
  rl_catch_signals = 0;
  rl_getc_function = getc_interruptible;
  rl_attempted_completion_function = complete;
  rl_completer_word_break_characters = " \t\n;";
  rl_completer_quote_characters = "\"'";
  rl_filename_quote_characters = " \t\"'#;\\";
  rl_initialize();
}

int cli_repl(cmd_session *s) {
  cmd_complete_session(s);
  char ver[64];
  snprintf(ver, sizeof ver, "(readline %s)", rl_library_version ? rl_library_version : "?");
  s->version_extra = ver;
  readline_setup();
  history_file h;
  history_open(s, &h);

  /* Output fits the terminal: tables narrowed by the commands (s->width),
   * other lines broken by the stream; redirected output stays as it is. */
  FILE *werr = NULL;
  void *wh = NULL;
  FILE *wrapped = isatty(STDOUT_FILENO) ? cli_wrap_open(stdout, s, &werr, &wh) : NULL;
  if (wrapped) s->out = wrapped;
  /* stderr stays the descriptor itself (progress asks isatty of it) */
  if (werr) fclose(werr), werr = NULL;

  s->width = wrapped ? cli_terminal_width(STDOUT_FILENO) : 0;
  /* Figures in the terminal and the pager: only when the output is one. */
  const cmd_term *term = wrapped ? cli_term_open(s, STDOUT_FILENO) : NULL;
  s->term = term;
  if (!s->quiet)
    fprintf(s->out, "stickslip %s: stick-slip of a traction wheelset drive.  help lists the\n"
                    "commands, Tab completes, quit or Ctrl-D leaves.\n",
            SS_VERSION);
  fflush(s->out);
  for (;;) {
    int eof;
    char *line = read_line(&eof);
    if (eof) {
      putchar('\n'); /* Ctrl-D */
      break;
    }
    if (!line) continue;
    history_keep(s, &h, line);
    cli_interrupted = 0;
    s->where_file = NULL;
    s->width = wrapped ? cli_terminal_width(STDOUT_FILENO) : 0;
    int rc = cmd_exec_line(s, line);
    free(line);
    fflush(s->out);
    if (wrapped) cli_wrap_release(wh);
    fflush(stdout);
    if (rc == CMD_QUIT) break;
  }
  if (h.have) history_truncate_file(h.path, CMD_HISTORY_MAX);
  s->term = NULL;
  cli_term_close(term);
  if (werr) {
    fclose(werr);
    s->err = stderr;
  }
  if (wrapped) {
    fclose(wrapped);
    s->out = stdout;
    s->width = 0;
  }
  return 0;
}
