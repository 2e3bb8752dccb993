/* libFuzzer target for the command parser and the script runner.
 *
 * Each input is a script.  Every line is first split and quoted back, and the
 * quoted words must split to the same words again (the tokenizer's exact
 * inverse, which save and history rely on).  Then the whole input runs as a
 * script in a fresh session, in a private temporary directory, with the stop
 * flag permanently raised: a transient or a sweep stops after its first step,
 * so every command is exercised and none takes long.  Inputs containing '/'
 * are skipped, so that no file outside the temporary directory is written.
 * Build: meson setup build-fuzz -Dfuzz=true (clang); see tests/fuzz/README.md. */
#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cmd.h"

static volatile sig_atomic_t always_stop = 1;

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc, (void)argv;
  gsl_set_error_handler_off(); /* as the program does (src/cli/cli_main.c) */
  /* Under $TMPDIR, which scripts/test points into a directory it removes. */
  const char *tmp = getenv("TMPDIR");
  char dir[4096];
  int len = snprintf(dir, sizeof dir, "%s/stickslip-fuzz-XXXXXX", tmp && *tmp ? tmp : "/tmp");
  if (len < 0 || (size_t)len >= sizeof dir || !mkdtemp(dir) || chdir(dir) != 0) abort();
  return 0;
}

static void check_inverse(const char *line) {
  int start = 0;
  while (start >= 0 && line[start]) {
    cmd_words a, b;
    char msg[256];
    int off;
    if (cmd_split(line, start, &a, msg, sizeof msg, &off) != 0) return;
    char *q = cmd_quote_args(a.argc, a.argv);
    if (q) {
      if (cmd_split(q, 0, &b, msg, sizeof msg, &off) != 0) abort(); /* quoted text must parse */
      if (b.argc != a.argc) abort();
      for (int i = 0; i < a.argc; i++)
        if (strcmp(a.argv[i], b.argv[i]) != 0) abort();
      cmd_words_free(&b);
      free(q);
    }
    start = a.next;
    cmd_words_free(&a);
  }
}

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size) {
  if (size > 8192 || memchr(data, '/', size)) return 0;
  char *text = malloc(size + 1);
  memcpy(text, data, size);
  text[size] = 0;
  /* The inverse property on each NUL-free, byte-clean line. */
  for (char *line = text, *nl; line; line = nl ? nl + 1 : NULL) {
    nl = strchr(line, '\n');
    if (nl) *nl = 0;
    char msg[128];
    int off;
    if (strlen(line) < CMD_LINE_MAX && cmd_check_bytes(line, strlen(line), msg, sizeof msg, &off) == 0)
      check_inverse(line);
    if (nl) *nl = '\n';
  }
  free(text);

  cmd_session s;
  cmd_session_init(&s);
  FILE *null = fopen("/dev/null", "w");
  s.out = s.err = null;
  s.quiet = 1;
  s.keep_going = 1;
  s.stop = &always_stop;
  FILE *in = fmemopen((void *)data, size ? size : 1, "r");
  if (in) {
    cmd_run_stream(&s, in, "fuzz");
    fclose(in);
  }
  cmd_session_free(&s);
  fclose(null);
  return 0;
}
