/* The command layer's part of the emitter (cmd_emit.h): the terminal table of
 * a field table (cmd_table) and writing a result to a `to FILE`; the field
 * tables, CSV and JSON are in the library (src/io/io_emit.c). */
#include "cmd_emit.h"

#include <string.h>

_Static_assert((int)OUT_CSV == (int)SS_FMT_CSV && (int)OUT_JSON == (int)SS_FMT_JSON,
               "a `to FILE` format is the library's result-file format");

void emit_table_init(emit_table *et, const ss_emit_field *F, size_t n) {
  et->F = F, et->n = n, et->ncols = 0;
  for (size_t i = 0; i < n && et->ncols < 48; i++) {
    if (!ss_emit_in(&F[i], SS_EMIT_TERM)) continue;
    et->head[et->ncols] = F[i].label ? F[i].label : F[i].name;
    et->unit[et->ncols] = F[i].unit ? F[i].unit : "";
    int right = F[i].kind == SS_EMIT_NUM || F[i].kind == SS_EMIT_INT || F[i].fmt == 'r';
    et->align[et->ncols++] = right ? 'r' : 'l';
  }
  et->align[et->ncols] = '\0';
  cmd_table_init(&et->t, et->ncols, et->head, et->unit, et->align);
}

int emit_table_row(emit_table *et, const void *rec, const void *ctx) {
  char cell[48][192];
  const char *row[48];
  int c = 0;
  for (size_t i = 0; i < et->n && c < et->ncols; i++)
    if (ss_emit_in(&et->F[i], SS_EMIT_TERM)) {
      row[c] = ss_emit_cell(&et->F[i], rec, ctx, cell[c], sizeof cell[c]);
      c++;
    }
  return cmd_table_row(&et->t, row);
}

void emit_table_free(emit_table *et) { cmd_table_free(&et->t); }
