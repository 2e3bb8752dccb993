/* report FILE: the session's report as Markdown (figures linked beside it)
 * and HTML (figures embedded).  The report itself is the library's
 * (stickslip/report.h, src/report): this file parses the file name, hands
 * the library what the session computed (cmd_results.h) and its figures, runs
 * the claims' fresh transients through it, and writes both files
 * atomically. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cmd.h"
#include "cmd_args.h"
#include "cmd_results.h"
#include "cmd_drive.h"
#include "stickslip/report.h"

/* Storage for what the input points to: the figures in the library's type,
 * and the parts the kinds of result fill (cmd_results.h). */
typedef struct report_store {
  ss_report_figure figs[CMD_RES_FIGS];
  cmd_report_parts parts;
} report_store;

/* The report's input from the session s and its results res (may be NULL):
 * each result hands its part (its kind's report), in the order kept. */
static void report_input(cmd_session *s, const cmd_results *res, const ss_claim_runs *claims,
                         const char *base, report_store *st, ss_report_input *in) {
  *in = (ss_report_input){.p = &s->p, .stop = s->stop, .claims = claims, .base = base};
  if (!res) return;
  st->parts.in = in;
  in->cycles = st->parts.cycles;
  for (int i = 0; i < res->n; i++)
    if (res->r[i].kind->report) res->r[i].kind->report(&res->r[i], &st->parts);
  for (int i = 0; i < res->nfig; i++)
    st->figs[i] = (ss_report_figure){res->figs[i].path, res->figs[i].caption,
                                     res->figs[i].preview, res->figs[i].preview_len};
  in->figs = st->figs, in->nfig = res->nfig;
}

/* Both files of a report written by d, or neither: d's error, or a
 * failed commit of either, leaves none (CMD_ERR, said). */
static int finish_pair(cmd_session *s, const ss_doc *d, cmd_atomic *am, cmd_atomic *ah,
                       const char *md) {
  if (d->err.code) {
    cmd_atomic_abort(am);
    cmd_atomic_abort(ah);
    return cmd_fail(s, 1, "%s", d->err.msg);
  }
  if (cmd_atomic_commit(s, 1, am)) {
    cmd_atomic_abort(ah);
    return CMD_ERR;
  }
  if (cmd_atomic_commit(s, 1, ah)) {
    unlink(md);
    return CMD_ERR;
  }
  return CMD_OK;
}

/* The report on a drive description (ss_report_drive_write): no claim runs. */
static int drive_report(cmd_session *s, int argc, char **argv, const char *base, const char *md,
                        const char *html) {
  cmd_atomic am, ah;
  int rc = cmd_atomic_open(s, 1, md, &am);
  if (!rc && (rc = cmd_atomic_open(s, 1, html, &ah))) cmd_atomic_abort(&am);
  if (rc) return CMD_ERR;
  const cmd_results *res = cmd_results_get(s);
  ss_report_figure *figs = calloc(CMD_RES_FIGS, sizeof *figs);
  if (!figs) {
    cmd_atomic_abort(&am);
    cmd_atomic_abort(&ah);
    return cmd_fail(s, -1, "out of memory");
  }
  int nfig = res ? res->nfig : 0;
  for (int i = 0; i < nfig; i++)
    figs[i] = (ss_report_figure){res->figs[i].path, res->figs[i].caption, res->figs[i].preview,
                                 res->figs[i].preview_len};
  ss_sbuf ch = SS_SBUF_INIT;
  cmd_drive_changed(s, &ch);
  ss_report_drive_input in = {cmd_drive_desc(s), cmd_drive_source(s), ss_sb_str(&ch), &s->p,
                              cmd_drive_last_run(s), figs, nfig, base, NULL};
  ss_report_ctl ctl;
  if (cmd_control_drive_report(s, cmd_drive_desc(s)->name, &ctl)) in.control = &ctl;
  ss_doc d;
  ss_doc_init(&d, am.f, ah.f, md);
  ss_report_drive_write(&d, &in);
  ss_sb_free(&ch);
  free(figs);
  if (finish_pair(s, &d, &am, &ah, md)) return CMD_ERR;
  (void)argc, (void)argv;
  if (!s->quiet) fprintf(s->out, "wrote %s and %s (drive %s)\n", md, html, cmd_drive_desc(s)->name);
  return CMD_OK;
}

static int report_cmd(cmd_session *s, int argc, char **argv) {
  if (cmd_check_argc(s, argc, argv, 1, 1, "report file name")) return CMD_ERR;
  char base[4000], md[4096], html[4096];
  snprintf(base, sizeof base, "%s", argv[1]);
  size_t L = strlen(base);
  if (L > 3 && !strcmp(base + L - 3, ".md")) base[L - 3] = 0;
  else if (L > 5 && !strcmp(base + L - 5, ".html")) base[L - 5] = 0;
  if (!*base || base[strlen(base) - 1] == '/')
    return cmd_fail(s, 1, "'%s' is not a file name: expected e.g. report.md", argv[1]);
  snprintf(md, sizeof md, "%s.md", base);
  snprintf(html, sizeof html, "%s.html", base);
  if (s->drv) return drive_report(s, argc, argv, base, md, html);

  ss_claim_runs c; /* M0 = 15300, 17000, 15300 regularised */
  ss_error e;
  cmd_progress pc;
  cmd_progress_start(&pc, s, "report: the claims' three 10 s runs", "", 0);
  int crc = ss_claim_runs_compute_progress(
      &s->p, s->stop, cmd_progress_on(s) ? cmd_progress_show : NULL, &pc, &c, &e);
  cmd_progress_end(&pc);
  if (crc) return cmd_fail(s, -1, "%s", e.msg);
  cmd_atomic am, ah;
  int rc = cmd_atomic_open(s, 1, md, &am);
  if (!rc && (rc = cmd_atomic_open(s, 1, html, &ah))) cmd_atomic_abort(&am);
  if (rc) {
    ss_claim_runs_free(&c);
    return CMD_ERR;
  }
  report_store st;
  ss_report_input in;
  report_input(s, cmd_results_get(s), &c, base, &st, &in);
  ss_doc d;
  ss_doc_init(&d, am.f, ah.f, md);
  cmd_progress_start(&pc, s, "report: writing", "sections", 0);
  if (cmd_progress_on(s)) in.progress = cmd_progress_show, in.user = &pc;
  ss_report_write(&d, &in);
  cmd_progress_end(&pc);
  ss_claim_runs_free(&c);
  if (finish_pair(s, &d, &am, &ah, md)) return CMD_ERR;
  cmd_remember(s, "report", argc, argv);
  if (!s->quiet) fprintf(s->out, "wrote %s and %s\n", md, html);
  return CMD_OK;
}

static const cmd_def cmds[] = {
    {"report", "report FILE[.md|.html]", "write the session's report as Markdown and HTML",
     "report FILE writes FILE.md (figures linked beside it) and FILE.html (figures\n"
     "embedded) from what the session computed: the parameters; every number the\n"
     "paper prints beside the exact and the paper-rounded value, with the reason\n"
     "for each difference; the paper's claims of section 3 checked one by one on\n"
     "fresh 10 s transients (M0 = 15300 and 17000 Nm, the other parameters as set);\n"
     "the steady states and their stability (computed now when `equilibria` was\n"
     "not run); the limit cycles, stability boundaries and fatigue estimate of the\n"
     "session; and every figure written with `plot`, with its caption.\n"
     "Both files are written completely or not at all.\n"
     "Example:\n"
     "  report paper\n",
     report_cmd, NULL, CMD_ARG_FILE, cmd_syntax_file},
    {NULL, NULL, NULL, NULL, NULL, NULL, 0, NULL}};

const cmd_family cmd_family_report = {"report", "Reports", cmds};
