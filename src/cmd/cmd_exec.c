/* The executor: logical lines to commands, scripts to lines, errors to
 * FILE:LINE: messages with a caret under the offending word. */
#include <errno.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cmd.h"

/* Prints "FILE:LINE: " at a script location, "error: " at the prompt. */
static void prefix(cmd_session *s) {
  if (s->where_file)
    fprintf(s->err, "%s:%ld: ", s->where_file, s->where_line);
  else
    fputs("error: ", s->err);
}

/* The line again with a caret under byte offset off (UTF-8 aware). */
static void caret(cmd_session *s, const char *line, int off) {
  if (!line || off < 0 || (size_t)off > strlen(line)) return;
  fprintf(s->err, "  %s\n  ", line);
  for (int i = 0; i < off; i++) {
    unsigned char c = (unsigned char)line[i];
    if ((c & 0xc0) == 0x80) continue;
    fputc(c == '\t' ? '\t' : ' ', s->err);
  }
  fputs("^\n", s->err);
}

void cmd_report(cmd_session *s, int off, const char *fmt, ...) {
  fflush(s->out);
  prefix(s);
  va_list ap;
  va_start(ap, fmt);
  vfprintf(s->err, fmt, ap);
  va_end(ap);
  fputc('\n', s->err);
  /* A caret under the first word of the line would only repeat it. */
  if (off > 0) caret(s, s->cur_line, off);
  fflush(s->err);
}

void cmd_report_failure(cmd_session *s) {
  if (!s->fail_silent && s->fail_msg[0]) {
    int off = -1;
    if (s->fail_arg >= 0 && s->fail_arg < s->cur_argc && s->cur_off) off = s->cur_off[s->fail_arg];
    cmd_report(s, off, "%s", s->fail_msg);
  }
  s->fail_msg[0] = '\0';
  s->fail_arg = -1;
  s->fail_silent = 0;
}

static const char *cmd_name_at(size_t i) { return cmd_at(i)->name; }
static size_t cmd_count(void) {
  size_t n = 0;
  while (cmd_at(n)) n++;
  return n;
}

static int interrupted(cmd_session *s) { return s->stop && *s->stop; }

static int exec_one(cmd_session *s, cmd_words *w, const char *line);

/* Runs one split command. */
static int exec_words(cmd_session *s, cmd_words *w, const char *line) {
  /* Commands nest (load): the outer command's context comes back after. */
  const char *o_line = s->cur_line;
  const int *o_off = s->cur_off;
  int o_argc = s->cur_argc;
  const cmd_def *o_cmd = s->cur_cmd;
  int rc = exec_one(s, w, line);
  s->cur_line = o_line;
  s->cur_off = o_off;
  s->cur_argc = o_argc;
  s->cur_cmd = o_cmd;
  return rc;
}

static int exec_one(cmd_session *s, cmd_words *w, const char *line) {
  int amb = 0;
  char list[512];
  s->cur_line = line;
  s->cur_off = w->off;
  s->cur_argc = w->argc;
  s->cur_cmd = NULL;
  const cmd_def *c = cmd_lookup(w->argv[0], &amb, list, sizeof list);
  if (!c) {
    s->errors++;
    if (amb) {
      cmd_report(s, w->off[0], "ambiguous command '%s': it could be %s", w->argv[0], list);
    } else if (ss_param_find(w->argv[0])) {
      /* "M0 = 17000" or "M0 17000", as in MATLAB or XPPAUT. */
      const char *v = w->argc > 2 && strcmp(w->argv[1], "=") == 0 ? w->argv[2]
                      : w->argc > 1 && strcmp(w->argv[1], "=") != 0 ? w->argv[1]
                                                                    : "VALUE";
      cmd_report(s, w->off[0], "'%s' is a parameter, not a command: did you mean set %s %s?",
                 w->argv[0], w->argv[0], v);
    } else {
      const char *sug = cmd_suggest(w->argv[0], cmd_count(), cmd_name_at);
      if (sug)
        cmd_report(s, w->off[0], "unknown command '%s': did you mean %s? (help lists the commands)",
                   w->argv[0], sug);
      else
        cmd_report(s, w->off[0], "unknown command '%s' (help lists the commands)", w->argv[0]);
    }
    return CMD_ERR;
  }
  /* Commands that throw work away are not run from a prefix (`res`, `q`):
   * a slip of the keyboard must not reset every parameter or end the session. */
  static const char *const full_only[] = {"reset", "quit", "exit", NULL};
  for (int i = 0; full_only[i]; i++)
    if (c == cmd_find_exact(full_only[i]) && strcmp(w->argv[0], c->name) != 0) {
      s->errors++;
      cmd_report(s, w->off[0], "'%s' is short for %s, which %s: type %s in full", w->argv[0],
                 c->name,
                 i == 0 ? "restores parameters to their defaults" : "ends the session", c->name);
      return CMD_ERR;
    }
  if (strcmp(w->argv[0], c->name) != 0) {
    char *full = strdup(c->name);
    if (full) {
      free(w->argv[0]);
      w->argv[0] = full;
    }
  }
  if (s->depth == 0) {
    char *q = cmd_quote_args(w->argc, w->argv);
    if (q) cmd_history_add(s, q);
    free(q);
  }
  s->cur_cmd = c;
  s->fail_msg[0] = '\0';
  s->fail_arg = -1;
  s->fail_silent = 0;
  /* Long output at the prompt through the pager (src/cli's), as git does. */
  FILE *page = s->term && s->set.pager && s->depth == 0 && cmd_pages(c, w->argc, w->argv)
                   ? s->term->page_open(s->term->ctx)
                   : NULL;
  FILE *dest = s->out;
  if (page) s->out = page;
  FILE *out0 = s->out; /* a command writing data to stdout prints the rest to s->err */
  int rc = cmd_drive_refuses(s, c->name) ? CMD_ERR
           : !cmd_drive_allows(s, c->name)
               ? cmd_fail(s, 0, "%s works on the paper's drive only so far; drive load paper",
                          c->name)
               : c->run(s, w->argc, w->argv);
  if (s->out != out0) fflush(s->out), s->out = out0;
  if (page) {
    s->out = dest;
    s->term->page_close(s->term->ctx, page, dest);
  }
  /* A nested load may have moved these; the caret needs this command's. */
  s->cur_line = line;
  s->cur_off = w->off;
  s->cur_argc = w->argc;
  s->cur_cmd = c;
  if (rc == CMD_ERR) {
    s->errors++;
    cmd_report_failure(s);
  } else if (rc == CMD_INTR) {
    /* Not an error at the prompt: a note without "error: ". */
    if (!s->where_file && s->fail_msg[0]) {
      fflush(s->out);
      fprintf(s->err, "%s\n", s->fail_msg);
      s->fail_msg[0] = '\0';
    }
    cmd_report_failure(s);
  }
  return rc;
}

int cmd_exec_line(cmd_session *s, const char *line) {
  size_t len = strlen(line);
  char msg[256];
  int off = 0;
  s->cur_line = NULL;
  if (len > CMD_LINE_MAX) {
    s->errors++;
    cmd_report(s, -1, "line too long (%zu bytes; the limit is %d): refused", len, CMD_LINE_MAX);
    return CMD_ERR;
  }
  if (cmd_check_bytes(line, len, msg, sizeof msg, &off)) {
    s->errors++;
    cmd_report(s, -1, "%s: refused", msg);
    return CMD_ERR;
  }
  int start = 0, status = CMD_OK;
  while (start >= 0 && line[start]) {
    if (interrupted(s)) return CMD_INTR;
    cmd_words w;
    s->cur_line = line;
    if (cmd_split(line, start, &w, msg, sizeof msg, &off)) {
      s->errors++;
      cmd_report(s, off, "%s", msg);
      return CMD_ERR;
    }
    int next = w.next;
    if (w.argc > 0) {
      int rc = exec_words(s, &w, line);
      cmd_words_free(&w);
      if (rc == CMD_QUIT || rc == CMD_INTR) return rc;
      if (rc == CMD_ERR) {
        status = CMD_ERR;
        if (!s->keep_going) return CMD_ERR;
      }
    }
    start = next;
  }
  return status;
}

/* 1 when the line ends with an unquoted, uncommented backslash. */
int cmd_line_continues(const char *line) {
  int start = 0;
  char msg[64];
  int off;
  for (;;) {
    cmd_words w;
    if (cmd_split(line, start, &w, msg, sizeof msg, &off)) return 0;
    int next = w.next, cont = w.continued;
    cmd_words_free(&w);
    if (next < 0) return cont;
    start = next;
  }
}

/* Reads one physical line into buf (at most CMD_LINE_MAX bytes kept).
 * Returns its length, -1 at end of input, -2 when interrupted; *full is the
 * line's length in bytes and *nul says that it holds a NUL byte.  The bytes of
 * an overlong line past CMD_LINE_MAX are skipped up to LINE_SKIP_MAX; beyond
 * that reading stops (*full = LINE_SKIP_MAX + 1), so that an endless line such
 * as /dev/zero is refused at once instead of read for ever. */
#define LINE_SKIP_MAX (256 * CMD_LINE_MAX)
static long read_line(cmd_session *s, FILE *f, char *buf, size_t *full, int *nul) {
  size_t n = 0, total = 0;
  int c;
  *nul = 0;
  for (;;) {
    errno = 0;
    c = getc(f);
    if (c == EOF) {
      if (ferror(f) && errno == EINTR) {
        clearerr(f);
        if (interrupted(s)) return -2;
        continue;
      }
      if (total == 0) return -1;
      break;
    }
    if (c == '\n') break;
    if (c == '\0') *nul = 1;
    if (n < CMD_LINE_MAX) buf[n++] = (char)c;
    if (++total > LINE_SKIP_MAX) break; /* no end in sight: the rest is not read */
  }
  if (n > 0 && buf[n - 1] == '\r' && total == n) n--, total--;
  buf[n] = '\0';
  *full = total;
  return (long)n;
}

/* At the end of a script: a read error, or a file that shrank while it was
 * being read (truncated or rewritten by someone else), is an error, so that a
 * script is never taken as complete when it was not read whole. */
static int check_end(cmd_session *s, FILE *f, int status) {
  if (ferror(f)) {
    cmd_report(s, -1, "cannot read the script: %s", strerror(errno ? errno : EIO));
    s->errors++;
    return CMD_ERR;
  }
  struct stat st;
  int fd = fileno(f);
  off_t pos = fd >= 0 ? ftello(f) : -1;
  if (fd >= 0 && pos >= 0 && fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && pos > st.st_size) {
    cmd_report(s, -1, "the script was truncated while being read (%lld bytes read, %lld left in the file)",
               (long long)pos, (long long)st.st_size);
    s->errors++;
    return CMD_ERR;
  }
  return status;
}

/* What became of a line read from a script. */
enum { LINE_OK, LINE_BAD /* refused, reported */, LINE_STOP /* the rest is not read */, LINE_INTR };

/* The checks of physical line `lineno` (n bytes kept of `full` read, nul: it
 * holds a NUL byte) before it is taken for a command; a UTF-8 byte-order mark
 * that editors put at the start of a file is dropped first. */
static int check_line(cmd_session *s, const char *name, char *phys, long *n, size_t *full, int nul,
                      long lineno) {
  if (lineno == 1 && *n >= 3 && !memcmp(phys, "\xef\xbb\xbf", 3)) {
    memmove(phys, phys + 3, (size_t)*n - 2);
    *n -= 3;
    *full -= 3;
  }
  s->where_line = lineno;
  s->cur_line = NULL;
  char msg[256];
  int off;
  if (*full > LINE_SKIP_MAX) {
    /* its end was not read: what follows is no command, so the script
     * stops here even with keep-going */
    cmd_report(s, -1,
               "line longer than %d bytes without an end (the limit is %d)%s: refused, and "
               "the rest of %s is not read",
               LINE_SKIP_MAX, CMD_LINE_MAX, nul ? ", with NUL bytes (a binary file?)" : "", name);
    return LINE_STOP;
  }
  if (*full > CMD_LINE_MAX) {
    cmd_report(s, -1, "line too long (%zu bytes; the limit is %d): refused", *full, CMD_LINE_MAX);
    return LINE_BAD;
  }
  if (nul || cmd_check_bytes(phys, (size_t)*n, msg, sizeof msg, &off)) {
    if (nul) cmd_check_bytes(phys, *full, msg, sizeof msg, &off);
    cmd_report(s, -1, "%s: refused", msg);
    return LINE_BAD;
  }
  return LINE_OK;
}

/* Appends the lines that continue `logical` (ln bytes, ending in an unquoted
 * backslash) to it, counting them in *lineno. */
static int join_lines(cmd_session *s, FILE *f, const char *name, char *phys, char *logical,
                      size_t ln, long *lineno) {
  size_t full;
  int nul;
  while (cmd_line_continues(logical)) {
    logical[--ln] = '\0'; /* drop the backslash */
    long m = read_line(s, f, phys, &full, &nul);
    if (m == -2) return LINE_INTR;
    if (m == -1) break;
    ++*lineno;
    if (full > LINE_SKIP_MAX) {
      s->where_line = *lineno;
      cmd_report(s, -1,
                 "continued line longer than %d bytes without an end (the limit is %d): "
                 "refused, and the rest of %s is not read",
                 LINE_SKIP_MAX, CMD_LINE_MAX, name);
      return LINE_STOP;
    }
    if (nul || full + ln > CMD_LINE_MAX) {
      s->where_line = *lineno;
      if (nul) cmd_report(s, -1, "the line contains a NUL byte (a binary file?): refused");
      else cmd_report(s, -1, "continued line too long (more than %d bytes): refused", CMD_LINE_MAX);
      return LINE_BAD;
    }
    memcpy(logical + ln, phys, (size_t)m + 1);
    ln += (size_t)m;
  }
  return LINE_OK;
}

int cmd_run_stream(cmd_session *s, FILE *f, const char *name) {
  const char *save_file = s->where_file;
  long save_line = s->where_line;
  char *phys = malloc(CMD_LINE_MAX + 1);
  char *logical = malloc(CMD_LINE_MAX + 1);
  if (!phys || !logical) {
    free(phys);
    free(logical);
    cmd_report(s, -1, "out of memory");
    return CMD_ERR;
  }
  long lineno = 0;
  int status = CMD_OK;
  s->where_file = name;
  for (;;) {
    size_t full;
    int nul;
    long n = read_line(s, f, phys, &full, &nul);
    if (n == -1) {
      status = check_end(s, f, status);
      break;
    }
    /* A last line without a newline: make sure the file was not cut short
     * under us before its fragment is taken for a command. */
    if (n >= 0 && feof(f) && check_end(s, f, CMD_OK) == CMD_ERR) {
      status = CMD_ERR;
      break;
    }
    if (n == -2) {
      status = CMD_INTR;
      break;
    }
    long first = ++lineno;
    int line = check_line(s, name, phys, &n, &full, nul, lineno);
    if (line == LINE_OK) {
      memcpy(logical, phys, (size_t)n + 1);
      line = join_lines(s, f, name, phys, logical, (size_t)n, &lineno);
    }
    if (line == LINE_INTR) {
      status = CMD_INTR;
      break;
    }
    if (line == LINE_STOP) {
      s->errors++;
      status = CMD_ERR;
      break;
    }
    if (line == LINE_OK) {
      s->where_line = first;
      int rc = cmd_exec_line(s, logical);
      s->where_file = name;
      if (rc == CMD_QUIT || rc == CMD_INTR) {
        status = rc;
        break;
      }
      if (rc == CMD_ERR) {
        status = CMD_ERR;
        if (!s->keep_going) break;
      }
      continue;
    }
    s->errors++;
    status = CMD_ERR;
    if (!s->keep_going) break;
  }
  if (status != CMD_INTR && interrupted(s)) status = CMD_INTR;
  free(phys);
  free(logical);
  s->where_file = save_file;
  s->where_line = save_line;
  return status;
}

int cmd_run_file(cmd_session *s, const char *path) {
  if (s->depth >= CMD_LOAD_DEPTH)
    return cmd_fail(s, 1, "'%s': scripts nested deeper than %d levels (a loop of loads?)", path,
                    CMD_LOAD_DEPTH);
  FILE *f = fopen(path, "r");
  if (!f) return cmd_fail(s, 1, "cannot open '%s': %s", path, strerror(errno));
  struct stat st;
  if (fstat(fileno(f), &st) != 0 || S_ISDIR(st.st_mode)) {
    fclose(f);
    return cmd_fail(s, 1, "cannot read '%s': it is a directory", path);
  }
  for (int i = 0; i < s->depth; i++)
    if (s->loading[i].dev == (unsigned long long)st.st_dev &&
        s->loading[i].ino == (unsigned long long)st.st_ino) {
      fclose(f);
      return cmd_fail(s, 1,
                      "'%s' is already being loaded: a script cannot load itself, directly or "
                      "through other scripts",
                      path);
    }
  s->loading[s->depth].dev = (unsigned long long)st.st_dev;
  s->loading[s->depth].ino = (unsigned long long)st.st_ino;
  snprintf(s->loading[s->depth].name, sizeof s->loading[s->depth].name, "%s", path);
  s->depth++;
  /* The name must outlive the stream: the stack entry holds it. */
  int rc = cmd_run_stream(s, f, s->loading[s->depth - 1].name);
  s->depth--;
  fclose(f);
  return rc;
}
