/* The report as a whole (stickslip/report.h): its numbers, the HTML head, the
 * title and the introduction, and the sections in their order.  The sections
 * are in report_claims.c, report_results.c and report_onset.c (report_internal.h); the numbers of the
 * claims come from the analysis (ss_run_claims_measure), the paper's printed
 * values from report_paperdata.c. */
#include <math.h>
#include <string.h>

#include "report_internal.h"

const char *ssi_report_num(double x, int decimals, char *buf, size_t size) {
  if (isnan(x)) {
    snprintf(buf, size, "-");
  } else if (decimals < 0) {
    ss_format_double(x, buf, size);
  } else {
    snprintf(buf, size, "%.*f", decimals, x);
    if (!strncmp(buf, "-0", 2) && strspn(buf + 1, "0.") == strlen(buf + 1)) memmove(buf, buf + 1, strlen(buf));
  }
  return buf;
}

void ssi_report_head(ss_doc *d) {
  fputs("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
        "<title>stickslip report</title>\n<style>\n"
        "body{font-family:'DejaVu Sans',sans-serif;max-width:60em;margin:2em auto;padding:0 1em;"
        "line-height:1.45;color:#222}\n"
        "table{border-collapse:collapse;margin:1em 0;font-size:90%}\n"
        "th,td{border:1px solid #bbb;padding:.25em .5em;text-align:left;vertical-align:top}\n"
        "th{background:#eee}\nfigure{margin:1.5em 0}\nfigure img{width:100%;"
        "height:auto}\nfigcaption{font-size:90%;color:#444}\n</style></head><body>\n",
        d->html);
}

void ss_report_begin(ss_doc *d) {
  ssi_report_head(d);
  ss_doc_h(d, 1, "Stick-slip of a traction wheelset drive: report");
  ss_doc_p(d, "Written by stickslip %s from the session that ran the commands. It reproduces the "
           "paper \"On the stick-slip phenomena in traction railway vehicles\": the "
           "drive of one wheelset (two wheels on an elastic axle, a motor on an elastic shaft "
           "through a gear) whose wheels stick and slip on the rail when the motor torque meets "
           "the descending branch of the friction characteristic.",
        SS_VERSION);
}

void ss_report_end(ss_doc *d) { fputs("</body></html>\n", d->html); }

void ss_report_write(ss_doc *d, const ss_report_input *in) {
  void (*const section[SS_REPORT_SECTIONS])(ss_doc *, const ss_report_input *) = {
      ss_report_parameters, ss_report_construction, ss_report_claims, ss_report_equilibria,
      ss_report_cycles,     ss_report_onset,        ss_report_coexist, ss_report_control,
      ss_report_figures,    ss_report_model};
  ss_report_begin(d);
  for (size_t i = 0; i < SS_REPORT_SECTIONS; i++) {
    section[i](d, in);
    if (in->progress) in->progress(in->user, i + 1, SS_REPORT_SECTIONS);
  }
  ss_report_end(d);
}
