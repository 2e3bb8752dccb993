/* The `to FILE.csv|FILE.json` clause of the analysis commands (`to -`: the
 * CSV on standard output, `to -.json` the JSON), shared by every command
 * that writes one. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "cmd.h"
#include "stickslip/io.h"

int cmd_take_to(cmd_session *s, int argc, char **argv, int i, out_file *of) {
  if (i + 1 >= argc)
    return cmd_fail(s, i, "missing file name after 'to' (FILE.csv or FILE.json)"), -1;
  if (of->path)
    return cmd_fail(s, i, "'to FILE' given twice (first '%s')", of->path), -1;
  const char *path = argv[i + 1];
  if (strcmp(path, "-") == 0 || strcasecmp(path, "-.csv") == 0 || strcasecmp(path, "-.json") == 0) {
    of->fmt = strcasecmp(path, "-.json") == 0 ? OUT_JSON : OUT_CSV;
    of->path = "-";
    of->argi = i + 1;
    cmd_data_to_stdout(s);
    return 2;
  }
  const char *slash = strrchr(path, '/');
  const char *base = slash ? slash + 1 : path;
  const char *dot = strrchr(base, '.');
  if (dot && dot != base && strcasecmp(dot, ".csv") == 0)
    of->fmt = OUT_CSV;
  else if (dot && dot != base && strcasecmp(dot, ".json") == 0)
    of->fmt = OUT_JSON;
  else if (dot && dot != base && dot[1])
    return cmd_fail(s, i + 1, "to '%s': unknown extension '%s'; accepted .csv and .json", path,
                    dot),
           -1;
  else
    return cmd_fail(s, i + 1, "to '%s': no extension; accepted .csv and .json", path), -1;
  of->path = path;
  of->argi = i + 1;
  return 2;
}

int cmd_is_stdout(const char *path) { return path && strcmp(path, "-") == 0; }

void cmd_data_to_stdout(cmd_session *s) {
  if (s->out == s->err) return;
  fflush(s->out);
  s->out = s->err;
}

/* The library's writers (src/io/io_emit.c) under the command layer's names. */
