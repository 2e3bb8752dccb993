/* compare A B: two named results' headline numbers (their kind's headline,
 * cmd_results.h) side by side, with the difference. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "cmd_args.h"
#include "cmd_results.h"

const cmd_syntax cmd_compare_syntax[] = {{NULL, "result result", NULL, NULL},
                                         {NULL, NULL, NULL, NULL}};

int cmd_compare(cmd_session *s, int argc, char **argv) {
  if (cmd_check_argc(s, argc, argv, 2, 2, "two results A B (show results lists them)"))
    return CMD_ERR;
  const cmd_result *a = cmd_arg_result(s, argv, 1, NULL);
  if (!a) return CMD_ERR;
  const cmd_result *b = cmd_arg_result(s, argv, 2, NULL);
  if (!b) return CMD_ERR;
  if (a->kind != b->kind && strcmp(a->kind->name, b->kind->name) != 0)
    return cmd_fail(s, 2, "'%s' is a %s and '%s' a %s: compare takes two of one kind", a->name,
                    a->kind->name, b->name, b->kind->name);
  if (!a->kind->headline)
    return cmd_fail(s, 1, "a %s has no headline numbers to compare (runs and limit cycles do)",
                    a->kind->name);
  cmd_headline *ha = calloc(2, sizeof *ha);
  if (!ha) return cmd_fail(s, -1, "out of memory");
  cmd_headline *hb = ha + 1;
  a->kind->headline(a->value, ha);
  b->kind->headline(b->value, hb);

  const ss_params *ps[2] = {a->kind->params ? a->kind->params(a->value) : NULL,
                            b->kind->params ? b->kind->params(b->value) : NULL};
  const cmd_result *ab[2] = {a, b};
  cmd_diff *dd = malloc(sizeof *dd);
  int described = dd && cmd_results_differ(ab, 2, dd);
  if (described && dd->drives) {
    /* of two drives: their parameters are not one table */
    fprintf(s->out, "%s and %s are of different drives: %s of %s, %s of %s; the rows below "
                    "compare the quantities of the same name, not one drive with changed "
                    "parameters\n", a->name, b->name, a->name, cmd_result_drive_name(a), b->name,
            cmd_result_drive_name(b));
  }
  if (described) {
    if (dd->n == 0) {
      fprintf(s->out, "%s and %s: the same parameters\n", a->name, b->name);
    } else if (dd->n > dd->drives) {
      for (int k = 0; k < 2; k++) {
        ss_sbuf sb = SS_SBUF_INIT;
        cmd_diff_text(dd, ab[k], &sb);
        fprintf(s->out, "%s: %s\n", ab[k]->name, ss_sb_str(&sb));
        ss_sb_free(&sb);
      }
    }
  } else if (ps[0] && ps[1]) {
    const ss_param_info *d[32];
    int nd = cmd_params_differ(ps, 2, d, 32);
    if (nd == 0) {
      fprintf(s->out, "%s and %s: the same parameters\n", a->name, b->name);
    } else {
      for (int k = 0; k < 2; k++) {
        ss_sbuf sb = SS_SBUF_INIT;
        cmd_params_text(ps[k], d, nd, &sb);
        fprintf(s->out, "%s: %s\n", k ? b->name : a->name, ss_sb_str(&sb));
        ss_sb_free(&sb);
      }
    }
  }
  const char *head[] = {"quantity", "", a->name, b->name, "B - A", "(B - A)/|A|"};
  head[1] = "unit";
  const char *unit[] = {"", "", "", "", "", "%"};
  cmd_table t;
  cmd_table_init(&t, 6, head, unit, "llrrrr");
  /* A's rows, then B's that A has not (results of two drives) */
  for (int i = 0; i < ha->n + hb->n; i++) {
    int in_b = i >= ha->n;
    const char *name = in_b ? hb->row[i - ha->n].name : ha->row[i].name;
    const char *un = in_b ? hb->row[i - ha->n].unit : ha->row[i].unit;
    double x = NAN, y = NAN;
    int in_a = 0;
    for (int j = 0; j < ha->n; j++)
      if (strcmp(ha->row[j].name, name) == 0) x = ha->row[j].v, in_a = 1;
    if (in_b && in_a) continue;
    for (int j = 0; j < hb->n; j++)
      if (strcmp(hb->row[j].name, name) == 0) y = hb->row[j].v;
    char cx[32], cy[32], cd[32], cr[32];
    double dlt = y - x, rel = x != 0 && isfinite(x) ? 100 * dlt / fabs(x) : NAN;
    const char *row[] = {name, un, cmd_cell_g(x, 6, cx, sizeof cx),
                         cmd_cell_g(y, 6, cy, sizeof cy), cmd_cell_g(dlt, 4, cd, sizeof cd),
                         cmd_cell_g(rel, 3, cr, sizeof cr)};
    cmd_table_row(&t, row);
  }
  cmd_table_show(s, &t, 0);
  cmd_table_free(&t);
  if (a->kind == &cmd_kind_run && b->kind == a->kind)
    fprintf(s->out, "(a run's numbers over its second half; a period from wheel 1's stick "
                    "entries, - when it has fewer than two)\n");
  else if (!strcmp(a->kind->name, "run"))
    fprintf(s->out, "(a run's numbers over its second half; a period from the first "
                    "contact's stick entries, - when it has fewer than two; - where a result "
                    "has no such quantity)\n");
  free(ha);
  free(dd);
  return CMD_OK;
}
