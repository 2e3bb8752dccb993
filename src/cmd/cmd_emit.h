/* One emitter for the results of the analysis commands: a result is a table
 * of fields (the library's, stickslip/io.h: name, unit, how the value is
 * written, where it is found), and the same table writes the CSV header and
 * rows, the JSON members and, where it fits, the columns of the terminal
 * table (cmd_table, here).  A new output field is one entry in the table. */
#ifndef STICKSLIP_CMD_EMIT_H
#define STICKSLIP_CMD_EMIT_H

#include <stddef.h>
#include <stdio.h>

#include "cmd.h"
#include "stickslip/io.h"
#include "stickslip/resultfile.h"

/* Terminal: a table whose columns are the SS_EMIT_TERM fields; align 'r' for
 * numbers (and strings of fmt 'r'), 'l' for the others.  cmd_table keeps pointers to the heads and
 * units: F must outlive it. */
typedef struct emit_table {
  cmd_table t;
  const ss_emit_field *F;
  size_t n;
  int ncols;
  const char *head[48], *unit[48];
  char align[49];
} emit_table;
void emit_table_init(emit_table *et, const ss_emit_field *F, size_t n);
/* Adds a record's row. */
int emit_table_row(emit_table *et, const void *rec, const void *ctx);
void emit_table_free(emit_table *et);

/* The writer callbacks name_csv, name_json of cmd_write_atomic for a result
 * file of the library (stickslip/resultfile.h): fn(f, SS_FMT_*, (const T *)ctx). */
#define FMT_WRITERS(name, fn, T)                                                          \
  static int name##_csv(FILE *f, void *c) { return fn(f, SS_FMT_CSV, (const T *)c); }   \
  static int name##_json(FILE *f, void *c) { return fn(f, SS_FMT_JSON, (const T *)c); }


#endif
