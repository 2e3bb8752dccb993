/* Helpers shared by the continuation and attractor commands (cmd_args.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <time.h>
#include <unistd.h>

#include "cmd_args.h"
#include "cmd_results.h"
#include "stickslip/analysis.h"

double cmd_now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int cmd_arg_whole(cmd_session *s, char **argv, int i, const char *what, long lo, long hi, long *v) {
  double x;
  if (cmd_arg_double(s, argv, i, what, &x)) return CMD_ERR;
  if (x != floor(x) || x < (double)lo || x > (double)hi)
    return cmd_fail(s, i, "%s = %s: expected a whole number from %ld to %ld", what, argv[i], lo,
                    hi);
  *v = (long)x;
  return CMD_OK;
}

int cmd_need_value(cmd_session *s, int argc, int i, const char *what) {
  if (i + 1 >= argc) return cmd_fail(s, i, "%s needs a value", what);
  return CMD_OK;
}

int cmd_opt_transient(cmd_session *s, int argc, char **argv, int i, double *t) {
  if (cmd_need_value(s, argc, i, "transient")) return CMD_ERR;
  double x;
  if (cmd_arg_double(s, argv, i + 1, "transient T", &x)) return CMD_ERR;
  if (!(x > 0) || x > 1e4)
    return cmd_fail(s, i + 1, "transient T = %s s: expected 0 < T <= 1e4", argv[i + 1]);
  *t = x;
  return CMD_OK;
}

int cmd_opt_threads(cmd_session *s, int argc, char **argv, int i, long hi, long *k) {
  if (cmd_need_value(s, argc, i, "threads")) return CMD_ERR;
  return cmd_arg_whole(s, argv, i + 1, "threads K", 1, hi, k);
}

int cmd_arg_shard(cmd_session *s, char **argv, int i, int *k, int *n) {
  const char *t = argv[i];
  char *end;
  long shard_k = strtol(t, &end, 10), shard_n = 1;
  int ok = end != t && *end == '/' && t[0] >= '0' && t[0] <= '9';
  if (ok) {
    const char *t2 = end + 1;
    shard_n = strtol(t2, &end, 10);
    ok = end != t2 && *end == '\0' && t2[0] >= '0' && t2[0] <= '9';
  }
  if (!ok || shard_n < 1 || shard_n > 100000 || shard_k < 1 || shard_k > shard_n)
    return cmd_fail(s, i, "shard '%s': expected K/N with 1 <= K <= N (part K of N, e.g. 1/4)", t);
  *k = (int)shard_k - 1, *n = (int)shard_n;
  return CMD_OK;
}

int cmd_missing_word(cmd_session *s, int argc, int first, const char *const *names, int n,
                     const char *usage, const char *tail) {
  int k = argc - first;
  if (k < 0) k = 0;
  if (k > n - 1) k = n - 1;
  return cmd_fail(s, argc - 1, "missing %s; usage: %s%s", names[k], usage, tail);
}

int cmd_opt_in_to(cmd_session *s, int argc, char **argv, int i, const char *usage, double *from1,
                  double *to1, out_file *of) {
  for (; i < argc; i++) {
    if (strcmp(argv[i], "to") == 0) {
      int n = cmd_take_to(s, argc, argv, i, of);
      if (n < 0) return CMD_ERR;
      i += n - 1;
    } else if (strcmp(argv[i], "in") == 0) {
      if (i + 2 >= argc) return cmd_fail(s, i, "missing FROM1 TO1 after 'in'; usage: %s", usage);
      if (cmd_arg_double(s, argv, i + 1, "FROM1", from1) ||
          cmd_arg_double(s, argv, i + 2, "TO1", to1))
        return CMD_ERR;
      if (!(*from1 < *to1))
        return cmd_fail(s, i + 2, "in %s %s: expected FROM1 < TO1", argv[i + 1], argv[i + 2]);
      i += 2;
    } else {
      return cmd_fail(s, i, "unexpected '%s'; usage: %s", argv[i], usage);
    }
  }
  return CMD_OK;
}

int cmd_progress_on(const cmd_session *s) { return s->err && isatty(fileno(s->err)); }

void cmd_progress_start(cmd_progress *pc, cmd_session *s, const char *what, const char *unit,
                        double scale) {
  *pc = (cmd_progress){.s = s, .what = what, .unit = unit, .scale = scale, .t0 = cmd_now_s()};
}

/* "12 s", "4 min 05 s", "2 h 10 min" */
static void span_text(double t, char *b, size_t n) {
  if (t < 60) snprintf(b, n, "%.0f s", t);
  else if (t < 3600) snprintf(b, n, "%.0f min %02.0f s", floor(t / 60), fmod(floor(t), 60));
  else snprintf(b, n, "%.0f h %02.0f min", floor(t / 3600), fmod(floor(t / 60), 60));
}

void cmd_progress_show(void *user, size_t done, size_t total) {
  cmd_progress *pc = user;
  if (!cmd_progress_on(pc->s)) return;
  double now = cmd_now_s();
  if (pc->t0 == 0) pc->t0 = now;
  double el = now - pc->t0;
  if (done >= total && !pc->shown) return; /* done before anything was drawn */
  if (el < 0.5 || (pc->shown && now - pc->t_last < 0.1 && done < total)) return;
  pc->t_last = now;
  if (!pc->cols) {
    struct winsize ws;
    pc->cols = ioctl(fileno(pc->s->err), TIOCGWINSZ, &ws) == 0 && ws.ws_col > 20 ? ws.ws_col : 80;
  }
  double f = total ? (double)done / (double)total : 1;
  char how[64], left[64], line[512];
  if (pc->unit && !*pc->unit) {
    snprintf(how, sizeof how, "%.1f%% done", 100 * f);
  } else if (pc->unit) {
    double k = pc->scale > 0 ? pc->scale : 1;
    snprintf(how, sizeof how, "%.4g of %.4g %s", k * (double)done, k * (double)total, pc->unit);
  } else {
    snprintf(how, sizeof how, "%zu of %zu points", done, total);
  }
  char els[32], rem[32];
  span_text(el, els, sizeof els);
  if (pc->t_moved == 0) pc->t_moved = pc->t0;
  if (done > pc->moved && (double)(done - pc->moved) >= 1e-3 * (double)total)
    pc->moved = done, pc->t_moved = now;
  if (done < total && now - pc->t_moved >= 3) { /* crawling: an estimate would mislead */
    span_text(now - pc->t_moved, rem, sizeof rem);
    snprintf(left, sizeof left, ", no headway for %s", rem);
  } else if (f > 0.005) { /* enough done to extrapolate (el >= 0.5 s here) */
    double r = el * (1 - f) / f;
    span_text(r, rem, sizeof rem);
    snprintf(left, sizeof left, r < 1 ? ", under a second left" : ", about %s left", rem);
  } else {
    snprintf(left, sizeof left, ", time left not known yet");
  }
  char pct[16] = "";
  if (!pc->unit || *pc->unit) snprintf(pct, sizeof pct, " (%.0f%%)", 100 * f);
  int n = snprintf(line, sizeof line, "%s: %s%s, %s so far%s; Ctrl-C stops", pc->what, how, pct,
                   els, left);
  if (n < 0) return;
  int w = pc->cols - 1;
  if (n > w) n = w;
  fprintf(pc->s->err, "\r%.*s\033[K", n, line);
  fflush(pc->s->err);
  pc->shown = 1;
}

void cmd_progress_end(cmd_progress *pc) {
  if (pc->shown) fprintf(pc->s->err, "\r\033[K"), fflush(pc->s->err);
  pc->shown = 0;
}

int cmd_run_progress(cmd_session *s, const char *what, void (**progress)(void *, size_t, size_t),
                     void **user, const volatile sig_atomic_t **stop,
                     int (*run)(const void *spec, void *result, ss_error *e), const void *spec,
                     void *result, ss_error *e, double *wall) {
  cmd_progress pc;
  cmd_progress_start(&pc, s, what, NULL, 0);
  if (cmd_progress_on(s)) *progress = cmd_progress_show, *user = &pc;
  *stop = s->stop;
  double t0 = cmd_now_s();
  int rc = run(spec, result, e);
  *wall = cmd_now_s() - t0;
  cmd_progress_end(&pc);
  *progress = NULL, *user = NULL;
  return rc;
}

int cmd_run_output(cmd_session *s, int rc, double wall, const out_file *of,
                   int (*csv)(FILE *f, void *ctx), int (*json)(FILE *f, void *ctx), void *ctx) {
  if (!s->quiet) fprintf(s->out, "(%.2f s)\n", wall);
  int out_rc = rc == SS_EINTR ? CMD_INTR : CMD_OK;
  if (cmd_write_out(s, of, csv, json, ctx)) out_rc = CMD_ERR;
  return out_rc;
}

int cmd_run_end(cmd_session *s, int rc, int out_rc, const ss_error *e, const cmd_result *r,
                int argc, char **argv) {
  if (rc == SS_EINTR) {
    cmd_fail(s, -1, "%s", e->msg);
    /* what was computed, or marked as not replayable */
    if (r) cmd_result_remember_stopped(s, r, argc, argv, NULL);
  } else if (out_rc == CMD_OK) {
    cmd_result_remember(s, r, argc, argv, NULL);
  }
  return out_rc;
}

void cmd_table_done(cmd_session *s, cmd_table *t, const char *note) {
  cmd_table_show(s, t, 2);
  cmd_table_free(t);
  fputs(note, s->out);
}

char *cmd_cell_g(double x, int sig, char *buf, size_t size) {
  if (isnan(x)) return snprintf(buf, size, "-"), buf;
  snprintf(buf, size, "%.*g", sig, x == 0 ? 0.0 : x);
  return buf;
}

char *cmd_cell_f(double x, int dec, char *buf, size_t size) {
  if (isnan(x)) return snprintf(buf, size, "-"), buf;
  snprintf(buf, size, "%.*f", dec, x);
  if (strspn(buf, "-0.") == strlen(buf) && buf[0] == '-') memmove(buf, buf + 1, strlen(buf));
  return buf;
}

int cmd_arg_range(cmd_session *s, char **argv, int i, const ss_param_info **pi, double *from,
                  double *to) {
  if (cmd_arg_param(s, argv, i, pi)) return CMD_ERR;
  if (cmd_arg_double(s, argv, i + 1, "FROM", from) || cmd_arg_double(s, argv, i + 2, "TO", to))
    return CMD_ERR;
  if (!(*from < *to))
    return cmd_fail(s, i + 2, "%s from %s to %s: expected FROM < TO", (*pi)->name, argv[i + 1],
                    argv[i + 2]);
  return CMD_OK;
}

int cmd_branch_param_ok(cmd_session *s, int argi, const ss_param_info *pi) {
  ss_params q;
  ss_params_default(&q);
  ss_branches B;
  ss_error e = {0, ""};
  /* the library's own acceptance (group, kind), on a trivial range */
  double x = ss_param_get(&q, pi);
  int rc = ss_branch_steady(&q, pi, x, x, NULL, &B, &e);
  ss_branches_free(&B);
  if (rc && strstr(e.msg, "cannot be continued")) return cmd_fail(s, argi, "%s", e.msg);
  return CMD_OK;
}
