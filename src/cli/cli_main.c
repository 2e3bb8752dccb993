/* stickslip: argv, signals, and the choice between the prompt and scripts.
 *
 *   stickslip                 the readline prompt when stdin is a terminal,
 *                             otherwise commands from stdin without a prompt
 *   stickslip FILE...         run the scripts in order and exit
 *   stickslip -e 'CMD; CMD'   run commands given on the command line
 *   stickslip -               read commands from stdin
 */
#include <errno.h>
#include <signal.h>
#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

volatile sig_atomic_t cli_interrupted = 0;
/* 1 while scripts run without a prompt: a second Ctrl-C, when the first was
 * not acted on yet (a command that does not poll), ends the program. */
static volatile sig_atomic_t sigint_second_kills = 0;

/* Async-signal-safe: sets the flag (the simulator polls it between steps,
 * the executor between commands, the prompt while waiting for keys); in
 * scripts a second one takes the default action. */
static void on_sigint(int sig) {
  if (cli_interrupted && sigint_second_kills) {
    signal(sig, SIG_DFL);
    raise(sig);
    return;
  }
  cli_interrupted = 1;
}

enum { EXIT_OK = 0, EXIT_ERROR = 1, EXIT_USAGE = 2, EXIT_INTR = 130 };

/* The program's options: --help and the manual page (cmd_reference_write)
 * are written from this table. */
static const cmd_prog_opt prog_opts[] = {
    {"FILE", NULL, "run the commands of a script file"},
    {"-e", "COMMANDS", "run COMMANDS (several separated by ;)"},
    {"-", NULL, "run commands read from stdin, without a prompt"},
    {"-q, --quiet", NULL, "no banner, no summaries beyond the results"},
    {"-k, --keep-going", NULL, "continue after an error (the exit status is still 1)"},
    {"-h, --help", NULL, "the usage and these options"},
    {"-V, --version", NULL, "the version"},
    {NULL, NULL, NULL}};

static void usage(FILE *f) {
  fputs("usage: stickslip [OPTIONS] [FILE | -e COMMANDS | -]...\n"
        "Stick-slip oscillations of a railway traction wheelset drive: a command\n"
        "workbench.  Without FILE or -e it reads commands at a prompt (when stdin is a\n"
        "terminal) or from stdin.  Scripts and -e run in the order given.\n"
        "\n",
        f);
  for (const cmd_prog_opt *o = prog_opts; o->flags; o++) {
    char head[64];
    snprintf(head, sizeof head, "%s%s%s", o->flags, o->arg ? " " : "", o->arg ? o->arg : "");
    fprintf(f, "  %-17s  %s\n", head, o->help);
  }
  fputs("\n"
        "Inside, `help` lists the commands and `help CMD` explains one; `man stickslip`\n"
        "is the manual.\n"
        "Errors in scripts are reported as FILE:LINE: message (-e:LINE:, <stdin>:LINE:).\n"
        "\n"
        "Exit status:\n"
        "  0    success (also after quit or Ctrl-D at the prompt)\n"
        "  1    a command or script failed (the first error stops it unless -k)\n"
        "  2    usage error: unknown option, missing argument, unreadable FILE\n"
        "  130  interrupted by Ctrl-C while running a script\n",
        f);
}

/* Hidden options for the build and the tests:
 *   --print-reference md|man|json   the command reference from the table
 *   --complete WORD...              the completion candidates after the words
 *                                   (one a line; <files> for a file name) */
static void print_candidate(void *ctx, const char *w) {
  (void)ctx;
  printf("%s\n", w);
}

static int hidden_option(int argc, char **argv, int i, int *status) {
  if (strcmp(argv[i], "--print-reference") == 0) {
    if (i + 1 >= argc || cmd_reference_write(stdout, argv[i + 1], prog_opts) != 0) {
      fprintf(stderr, "stickslip: --print-reference needs md, man or json\n");
      *status = EXIT_USAGE;
    } else {
      *status = fflush(stdout) == 0 ? EXIT_OK : EXIT_ERROR;
    }
    return 1;
  }
  if (strcmp(argv[i], "--complete") == 0) {
    if (cmd_complete(argc - i - 1, argv + i + 1, print_candidate, NULL)) printf("<files>\n");
    *status = EXIT_OK;
    return 1;
  }
  return 0;
}

/* One thing to run, in command-line order. */
typedef struct action {
  int kind; /* 'f' file, 'e' commands, '-' stdin */
  const char *arg;
} action;

static int run_action(cmd_session *s, const action *a) {
  if (a->kind == '-') return cmd_run_stream(s, stdin, "<stdin>");
  if (a->kind == 'e') {
    FILE *f = fmemopen((void *)a->arg, strlen(a->arg), "r");
    if (!f) {
      fprintf(stderr, "stickslip: out of memory\n");
      return CMD_ERR;
    }
    int rc = cmd_run_stream(s, f, "-e");
    fclose(f);
    return rc;
  }
  int rc = cmd_run_file(s, a->arg);
  if (rc == CMD_ERR && s->fail_msg[0]) {
    /* The file itself could not be opened: nothing ran. */
    fprintf(stderr, "stickslip: %s\n", s->fail_msg);
    s->fail_msg[0] = '\0';
    s->errors++;
  }
  return rc;
}

int main(int argc, char **argv) {
  /* Output piped into head: the default action ends the program quietly. */
  signal(SIGPIPE, SIG_DFL);
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0; /* no SA_RESTART: a blocking read returns EINTR */
  sigaction(SIGINT, &sa, NULL);

  action *acts = calloc((size_t)argc + 1, sizeof *acts);
  if (!acts) return EXIT_ERROR;
  int nact = 0, quiet = 0, keep = 0, opts = 1, hidden_status;
  if (argc > 1 && hidden_option(argc, argv, 1, &hidden_status)) {
    free(acts);
    return hidden_status;
  }
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (opts && strcmp(a, "--") == 0) {
      opts = 0;
    } else if (opts && (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0)) {
      usage(stdout);
      free(acts);
      return EXIT_OK;
    } else if (opts && (strcmp(a, "-V") == 0 || strcmp(a, "--version") == 0)) {
      cmd_version_print(stdout, NULL);
      free(acts);
      return EXIT_OK;
    } else if (opts && (strcmp(a, "-q") == 0 || strcmp(a, "--quiet") == 0)) {
      quiet = 1;
    } else if (opts && (strcmp(a, "-k") == 0 || strcmp(a, "--keep-going") == 0)) {
      keep = 1;
    } else if (opts && strcmp(a, "-e") == 0) {
      if (i + 1 >= argc) {
        fprintf(stderr, "stickslip: -e needs commands, e.g. -e 'run 1; stats'\n"
                        "(stickslip --help lists the options)\n");
        free(acts);
        return EXIT_USAGE;
      }
      acts[nact].kind = 'e';
      acts[nact++].arg = argv[++i];
    } else if (opts && strcmp(a, "-") == 0) {
      acts[nact].kind = '-';
      acts[nact++].arg = "-";
    } else if (opts && a[0] == '-') {
      fprintf(stderr, "stickslip: unknown option '%s' (stickslip --help lists them)\n", a);
      free(acts);
      return EXIT_USAGE;
    } else {
      acts[nact].kind = 'f';
      acts[nact++].arg = a;
    }
  }
  /* Unreadable script files are usage errors, found before anything runs. */
  for (int i = 0; i < nact; i++) {
    struct stat st;
    if (acts[i].kind != 'f') continue;
    if (access(acts[i].arg, R_OK) != 0 || stat(acts[i].arg, &st) != 0) {
      fprintf(stderr, "stickslip: cannot open '%s': %s\n", acts[i].arg, strerror(errno));
      free(acts);
      return EXIT_USAGE;
    }
    if (S_ISDIR(st.st_mode)) {
      fprintf(stderr, "stickslip: '%s' is a directory, not a script\n", acts[i].arg);
      free(acts);
      return EXIT_USAGE;
    }
  }

  cmd_session s;
  /* GSL's default error handler aborts the process; the analysis layer
   * checks every status GSL returns, so errors are reported, not fatal. */
  gsl_set_error_handler_off();
  cmd_session_init(&s);
  s.quiet = quiet;
  s.keep_going = keep;
  s.stop = &cli_interrupted;

  int status = EXIT_OK;
  if (nact == 0 && isatty(STDIN_FILENO)) {
    s.interactive = 1;
    status = cli_repl(&s);
  } else {
    if (nact == 0) acts[nact].kind = '-', acts[nact++].arg = "-";
    sigint_second_kills = 1;
    for (int i = 0; i < nact; i++) {
      int rc = run_action(&s, &acts[i]);
      if (rc == CMD_QUIT) break;
      if (rc == CMD_INTR) {
        fflush(stdout);
        fprintf(stderr, "stickslip: interrupted\n");
        status = EXIT_INTR;
        break;
      }
      if (rc == CMD_ERR && !keep) break;
    }
    if (status == EXIT_OK && s.errors) status = EXIT_ERROR;
  }
  if (fflush(stdout) != 0 && errno != EPIPE && status == EXIT_OK) status = EXIT_ERROR;
  cmd_session_free(&s);
  free(acts);
  return status;
}
