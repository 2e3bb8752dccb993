/* The report layer's parts (stickslip/report.h): report_document.c the document and
 * its numbers; report_claims.c the claim runs, the construction (section 2) and the
 * claims (3); report_results.c the parameters, steady states, cycles, figures and
 * model (1, 4-7); report_onset.c the onset, coexisting attractors and control;
 * report_paperdata.c the paper's printed construction.  Private to src/report. */
#ifndef STICKSLIP_REPORT_INTERNAL_H
#define STICKSLIP_REPORT_INTERNAL_H

#include <stdio.h>

#include "stickslip/report.h"

/* x with the given decimals ("-" for NaN, no "-0"), or the shortest
 * round-trip text (ss_format_double) for decimals < 0. */
const char *ssi_report_num(double x, int decimals, char *buf, size_t size);
/* The table of a control comparison (report_onset.c), the paper's or a description's. */
void ssi_report_ctl_table(ss_doc *d, const ss_report_ctl *ctl);

/* The HTML head of every report (its style), before the title. */
void ssi_report_head(ss_doc *d);

/* A wheel stuck for less than this fraction of the time does not stick-slip. */
#define SSI_STICK_NEGLIGIBLE 1e-3

#endif
