/* The terminal's side of figures and long output (cmd.h's cmd_term): what it
 * can show, found from its environment and by asking it, and the pager.
 *
 * Asking: the controlling terminal (/dev/tty) in raw mode (no echo, no line
 * editing; Ctrl-C still signals), the queries written at once, the answers
 * read until the primary device attributes' (which every terminal gives and
 * gives last) or a time-out:
 *   ESC _ G i=31,s=1,v=1,a=q,t=d,f=24 ; AAAA ESC \   kitty's graphics query:
 *                                         "ESC _ G i=31 ; OK ESC \" where it works
 *   ESC [ 14 t, ESC [ 16 t                XTWINOPS: the text area's and a cell's
 *                                         size in pixels (ESC [ 4 ; H ; W t,
 *                                         ESC [ 6 ; H ; W t)
 *   ESC [ ? 1 ; 1 ; 0 S, ESC [ ? 2 ; 1 ; 0 S   XTSMGRAPHICS: sixel colour
 *                                         registers and the largest image
 *   ESC [ c                               DA1: ESC [ ? 62 ; 4 ; ... c, 4 = sixel
 * The terminal's mode is put back on every way out (the answers, the
 * time-out, Ctrl-C); SIGTERM, SIGHUP, SIGQUIT and SIGTSTP wait until then.
 * The protocol is found once a session; the sizes each time (TIOCGWINSZ,
 * and the queries again where it has no pixels). */
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/wait.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "stickslip/termimg.h"

/* How long the terminal has to answer (ms); SS_TERM_TIMEOUT_MS overrides it
 * (a slow link). */
#define QUERY_TIMEOUT_MS 400

typedef struct answers {
  int kitty_ok, da1, sixel;
  int text_w, text_h, cell_w, cell_h;
  int colors, max_w, max_h;
} answers;

static double now_ms(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

/* The answers in buf[0, n): the sequences above, anything else skipped. */
static void parse_answers(const char *buf, size_t n, answers *a) {
  for (size_t i = 0; i + 1 < n; i++) {
    if (buf[i] != '\033') continue;
    if (buf[i + 1] == '_' && i + 2 < n && buf[i + 2] == 'G') { /* kitty: ESC _ G ... ESC \ */
      size_t j = i + 3;
      while (j + 1 < n && !(buf[j] == '\033' && buf[j + 1] == '\\')) j++;
      const char *semi = memchr(buf + i, ';', j - i);
      if (semi && (size_t)(buf + j - semi) >= 3 && strncmp(semi + 1, "OK", 2) == 0)
        for (const char *k = buf + i + 3; k + 4 <= semi; k++)
          if (strncmp(k, "i=31", 4) == 0) a->kitty_ok = 1;
      i = j;
      continue;
    }
    if (buf[i + 1] != '[') continue;
    size_t j = i + 2;
    int priv = j < n && buf[j] == '?';
    if (priv) j++;
    int v[16], nv = 0, cur = -1;
    for (; j < n; j++) {
      char c = buf[j];
      if (c >= '0' && c <= '9') {
        cur = (cur < 0 ? 0 : cur) * 10 + (c - '0');
        if (cur > 1000000) cur = 1000000;
      } else if (c == ';') {
        if (nv < 16) v[nv++] = cur < 0 ? 0 : cur;
        cur = -1;
      } else {
        break;
      }
    }
    if (j >= n) break;
    if (cur >= 0 && nv < 16) v[nv++] = cur;
    char fin = buf[j];
    if (priv && fin == 'c') { /* DA1 */
      a->da1 = 1;
      for (int k = 1; k < nv; k++)
        if (v[k] == 4) a->sixel = 1;
    } else if (!priv && fin == 't' && nv == 3 && v[0] == 4) {
      a->text_h = v[1], a->text_w = v[2];
    } else if (!priv && fin == 't' && nv == 3 && v[0] == 6) {
      a->cell_h = v[1], a->cell_w = v[2];
    } else if (priv && fin == 'S' && nv >= 3 && v[1] == 0) {
      if (v[0] == 1) a->colors = v[2];
      if (v[0] == 2 && nv >= 4) a->max_w = v[2], a->max_h = v[3];
    }
    i = j;
  }
}

/* Writes the queries q to the terminal fd and reads the answers until DA1's
 * or the time-out; the terminal's mode restored in every case.  0, or -1
 * when the terminal could not be put in raw mode. */
static int ask(int fd, const char *q, answers *a, const volatile sig_atomic_t *stop) {
  struct termios old, raw;
  if (tcgetattr(fd, &old) != 0) return -1;
  sigset_t block, prev;
  sigemptyset(&block);
  sigaddset(&block, SIGTERM);
  sigaddset(&block, SIGHUP);
  sigaddset(&block, SIGQUIT);
  sigaddset(&block, SIGTSTP);
  sigprocmask(SIG_BLOCK, &block, &prev);
  raw = old;
  raw.c_lflag &= ~(tcflag_t)(ICANON | ECHO);
  raw.c_cc[VMIN] = 0;
  raw.c_cc[VTIME] = 0;
  if (tcsetattr(fd, TCSANOW, &raw) != 0) {
    sigprocmask(SIG_SETMASK, &prev, NULL);
    return -1;
  }
  const char *env = getenv("SS_TERM_TIMEOUT_MS");
  double timeout = env && atoi(env) > 0 ? atoi(env) : QUERY_TIMEOUT_MS;
  size_t ql = strlen(q), off = 0;
  while (off < ql) {
    ssize_t w = write(fd, q + off, ql - off);
    if (w < 0 && errno == EINTR && !(stop && *stop)) continue;
    if (w <= 0) break;
    off += (size_t)w;
  }
  char buf[4096];
  size_t n = 0;
  double t0 = now_ms();
  while (n < sizeof buf - 1 && !(stop && *stop)) {
    int left = (int)(timeout - (now_ms() - t0));
    if (left <= 0) break;
    struct pollfd p = {fd, POLLIN, 0};
    int r = poll(&p, 1, left);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    ssize_t got = read(fd, buf + n, sizeof buf - 1 - n);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    n += (size_t)got;
    answers tmp = {0};
    parse_answers(buf, n, &tmp);
    if (tmp.da1) break; /* the last answer */
  }
  parse_answers(buf, n, a);
  tcsetattr(fd, TCSANOW, &old);
  sigprocmask(SIG_SETMASK, &prev, NULL);
  return 0;
}

/* ---- The terminal ------------------------------------------------------------------ */

typedef struct cli_term {
  cmd_session *s;
  int out_fd;   /* where the figures go: standard output, a terminal */
  int probed;   /* the protocol found (auto), once */
  int proto;    /* SS_TERMIMG_* */
  char why[160];
  answers a;    /* the answers of the first probe */
} cli_term;

static int env_is(const char *name, const char *value) {
  const char *v = getenv(name);
  return v && strcmp(v, value) == 0;
}

/* What the environment says (SS_TERMIMG_NONE: nothing, ask the terminal). */
static int from_environment(void) {
  if (getenv("KITTY_WINDOW_ID") || env_is("TERM", "xterm-kitty") ||
      env_is("TERM", "xterm-ghostty") || env_is("TERM_PROGRAM", "ghostty"))
    return SS_TERMIMG_KITTY;
  if (env_is("TERM_PROGRAM", "iTerm.app") || env_is("LC_TERMINAL", "iTerm2") ||
      env_is("TERM_PROGRAM", "WezTerm") || env_is("TERM_PROGRAM", "mintty"))
    return SS_TERMIMG_ITERM;
  return SS_TERMIMG_NONE;
}

#define KITTY_QUERY "\033_Gi=31,s=1,v=1,a=q,t=d,f=24;AAAA\033\\"
#define SIZE_QUERIES "\033[14t\033[16t"
#define SIXEL_QUERIES "\033[?1;1;0S\033[?2;1;0S"
#define DA1 "\033[c"

static void probe(cli_term *t) {
  t->probed = 1;
  t->proto = SS_TERMIMG_NONE;
  const char *term = getenv("TERM");
  if (!term || !*term || strcmp(term, "dumb") == 0) {
    snprintf(t->why, sizeof t->why, "TERM is %s", term && *term ? term : "not set");
    return;
  }
  int fd = open("/dev/tty", O_RDWR | O_NOCTTY | O_CLOEXEC);
  int env = from_environment();
  if (fd >= 0) {
    /* the Linux console knows neither APC nor XTSMGRAPHICS: only DA1 */
    int plain = strcmp(term, "linux") == 0;
    char q[256];
    snprintf(q, sizeof q, "%s%s%s%s", plain ? "" : KITTY_QUERY, plain ? "" : SIZE_QUERIES,
             plain ? "" : SIXEL_QUERIES, DA1);
    ask(fd, q, &t->a, t->s->stop);
    close(fd);
  }
  if (env) t->proto = env;
  else if (t->a.kitty_ok) t->proto = SS_TERMIMG_KITTY;
  else if (t->a.sixel) t->proto = SS_TERMIMG_SIXEL;
  else if (fd < 0)
    snprintf(t->why, sizeof t->why, "no terminal to ask (/dev/tty: %s)", strerror(errno));
  else if (!t->a.da1)
    snprintf(t->why, sizeof t->why, "the terminal (TERM=%.40s) did not answer", term);
  else
    snprintf(t->why, sizeof t->why,
             "the terminal (TERM=%.40s) shows no images", term);
}

static void images(void *ctx, int mode, cmd_term_caps *c) {
  cli_term *t = ctx;
  memset(c, 0, sizeof *c);
  if (mode == CMD_DISPLAY_AUTO && !t->probed) probe(t);
  c->proto = mode == CMD_DISPLAY_KITTY   ? SS_TERMIMG_KITTY
             : mode == CMD_DISPLAY_ITERM ? SS_TERMIMG_ITERM
             : mode == CMD_DISPLAY_SIXEL ? SS_TERMIMG_SIXEL
             : mode == CMD_DISPLAY_AUTO  ? t->proto
                                         : SS_TERMIMG_NONE;
  snprintf(c->why, sizeof c->why, "%s", t->why);
  if (c->proto == SS_TERMIMG_NONE) return;
  struct winsize ws;
  memset(&ws, 0, sizeof ws);
  ioctl(t->out_fd, TIOCGWINSZ, &ws);
  c->cols = ws.ws_col, c->rows = ws.ws_row;
  c->width_px = ws.ws_xpixel, c->height_px = ws.ws_ypixel;
  if (c->width_px <= 0 || c->height_px <= 0) {
    /* no pixels in the window size: the terminal's own answers (asked now
     * when the protocol was forced) */
    if (!t->probed && !t->a.da1) {
      int fd = open("/dev/tty", O_RDWR | O_NOCTTY | O_CLOEXEC);
      if (fd >= 0) {
        ask(fd, SIZE_QUERIES SIXEL_QUERIES DA1, &t->a, t->s->stop);
        close(fd);
      }
    }
    /* a cell's size times the cells now (the window may have been resized
     * since it was asked), else the text area's as it was */
    if (t->a.cell_w > 0 && t->a.cell_h > 0 && c->cols > 0 && c->rows > 0)
      c->width_px = t->a.cell_w * c->cols, c->height_px = t->a.cell_h * c->rows;
    else if (t->a.text_w > 0 && t->a.text_h > 0)
      c->width_px = t->a.text_w, c->height_px = t->a.text_h;
  }
  if (c->proto == SS_TERMIMG_SIXEL) {
    c->colors = t->a.colors > 256 ? 256 : t->a.colors;
    c->max_w = t->a.max_w, c->max_h = t->a.max_h;
  }
}

static int write_all(void *ctx, const char *data, size_t len) {
  cli_term *t = ctx;
  fflush(stdout);
  /* all of it, Ctrl-C or not: half an escape sequence would leave the
   * terminal in it */
  while (len) {
    ssize_t w = write(t->out_fd, data, len);
    if (w < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (w <= 0) return -1;
    data += w, len -= (size_t)w;
  }
  return 0;
}

/* ---- The pager ---------------------------------------------------------------------- */

static FILE *page_open(void *ctx) {
  (void)ctx;
  return tmpfile();
}

/* The lines text takes on a terminal of cols columns (UTF-8 characters
 * counted, escapes not). */
static long screen_lines(const char *p, size_t n, int cols) {
  long lines = 0;
  int col = 0;
  for (size_t i = 0; i < n; i++) {
    unsigned char c = (unsigned char)p[i];
    if (c == '\n') {
      lines++, col = 0;
    } else if ((c & 0xc0) != 0x80) {
      if (cols > 0 && col == cols) lines++, col = 0;
      col++;
    }
  }
  return lines + (col > 0);
}

/* 1 when an executable prog is in one of $PATH's directories. */
static int on_path(const char *prog) {
  const char *path = getenv("PATH");
  char dir[4096];
  while (path && *path) {
    size_t n = strcspn(path, ":");
    if (n && n + strlen(prog) + 2 < sizeof dir) {
      snprintf(dir, sizeof dir, "%.*s/%s", (int)n, path, prog);
      if (access(dir, X_OK) == 0) return 1;
    }
    path += n + (path[n] == ':');
  }
  return 0;
}

static void page_close(void *ctx, FILE *buf, FILE *dest) {
  cli_term *t = ctx;
  fflush(buf);
  long n = ftell(buf);
  char *text = n > 0 ? malloc((size_t)n) : NULL;
  rewind(buf);
  size_t got = text ? fread(text, 1, (size_t)n, buf) : 0;
  fclose(buf);
  if (!text) return;
  struct winsize ws;
  memset(&ws, 0, sizeof ws);
  ioctl(t->out_fd, TIOCGWINSZ, &ws);
  int rows = ws.ws_row > 0 ? ws.ws_row : 24;
  const char *pager = getenv("PAGER");
  if (!pager || !*pager) pager = on_path("less") ? "less" : "cat";
  /* short output, or no pager (PAGER=cat as git takes it; no less without
   * PAGER): as it is */
  if (screen_lines(text, got, ws.ws_col) < rows || strcmp(pager, "cat") == 0) {
    fwrite(text, 1, got, dest);
    free(text);
    return;
  }
  fflush(dest);
  fflush(stdout);
  /* less's options as git sets them for it: quit if one screen, colours,
   * no clearing; the user's LESS wins */
  size_t cl = strlen(pager) + 64;
  char *cmd = malloc(cl);
  if (!cmd) {
    fwrite(text, 1, got, dest);
    free(text);
    return;
  }
  snprintf(cmd, cl, "LESS=\"${LESS-FRX}\"; export LESS; %s", pager);
  void (*old_pipe)(int) = signal(SIGPIPE, SIG_IGN);
  FILE *p = popen(cmd, "w");
  free(cmd);
  int status = -1;
  if (p) {
    fwrite(text, 1, got, p); /* the pager quit early (q): EPIPE, nothing lost but the rest */
    status = pclose(p);
  }
  signal(SIGPIPE, old_pipe);
  if (!p || (WIFEXITED(status) && WEXITSTATUS(status) == 127)) {
    /* the pager could not be started: the output all the same */
    fprintf(t->s->err, "stickslip: cannot run the pager '%s' (set pager off, or PAGER)\n", pager);
    fwrite(text, 1, got, dest);
  }
  free(text);
}

/* ---- Installed at the prompt ------------------------------------------------------- */

/* The terminal and its functions, malloc'd (no static state). */
typedef struct term_box {
  cmd_term ops;
  cli_term t;
} term_box;

const cmd_term *cli_term_open(cmd_session *s, int out_fd) {
  term_box *b = calloc(1, sizeof *b);
  if (!b) return NULL;
  b->t.s = s;
  b->t.out_fd = out_fd;
  b->ops = (cmd_term){&b->t, images, write_all, page_open, page_close};
  return &b->ops;
}

void cli_term_close(const cmd_term *t) { free((void *)t); }
