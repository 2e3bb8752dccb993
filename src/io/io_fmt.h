/* What the result formats (src/io/io_fmt_*.c, stickslip/resultfile.h) share:
 * CSV cells of numbers, the size of a field table. */
#ifndef STICKSLIP_IO_FMT_H
#define STICKSLIP_IO_FMT_H

#include <stdio.h>

#include "stickslip/resultfile.h"

#define SSI_NF(F) (sizeof F / sizeof F[0])

/* n numbers of v as CSV cells, each followed by a comma. */
void ssi_csv_nums(FILE *f, const double *v, size_t n);
/* A CSV table: the header of F, then a row of each of the n records at
 * recs, size bytes apart (ctx passed with each); 0 or -1 as ssi_done. */
int ssi_csv_table(FILE *f, const ss_emit_field *F, size_t nf, const void *recs, size_t size,
                  size_t n, const void *ctx);
/* 0, or -1 when f has an error. */
int ssi_done(FILE *f);

#endif
