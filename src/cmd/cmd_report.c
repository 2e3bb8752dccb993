/* report FILE: the session's report as Markdown (figures linked beside it)
 * and HTML (figures embedded).  The report itself is the library's
 * (stickslip/report.h, src/report): this file parses the file name, hands
 * the library what the session computed (cmd_results.h) and its figures, runs
 * the claims' fresh transients through it, and writes both files
 * atomically. */
#include <string.h>
#include <unistd.h>

#include "cmd.h"
#include "cmd_results.h"
#include "stickslip/report.h"

/* Storage for what the input points to: the session's cycles, figures,
 * fatigue estimate and controller comparison in the library's types. */
typedef struct report_store {
  ss_report_cycle cycles[CMD_RES_CYCLES];
  ss_report_figure figs[CMD_RES_FIGS];
  ss_report_fatigue fatigue;
  ss_report_ctl control;
} report_store;

/* The report's input from the session s and its results res (may be NULL). */
static void report_input(cmd_session *s, const cmd_results *res, const ss_claim_runs *claims,
                         const char *base, report_store *st, ss_report_input *in) {
  *in = (ss_report_input){.p = &s->p, .stop = s->stop, .claims = claims, .base = base};
  if (!res) return;
  if (res->have_char) {
    in->chr_exact = &res->chr_exact;
    in->chr_paper = res->chr_paper_ok ? &res->chr_paper : NULL;
  }
  in->eq_p = res->have_eq ? &res->eq_p : NULL;
  for (int i = 0; i < res->ncycles; i++)
    st->cycles[i] = (ss_report_cycle){res->cycles[i].label, &res->cycles[i].p, &res->cycles[i].orb};
  in->cycles = st->cycles, in->ncycles = res->ncycles;
  in->bound = res->bound, in->nbound = res->nbound;
  in->sweep = res->have_sweep && res->sweep_spec.transient ? &res->sweep : NULL;
  if (res->have_fatigue) {
    st->fatigue = (ss_report_fatigue){res->fat_series, res->fat_t0, res->fat_t1, res->fat_periodic,
                                      res->fat_sn, res->fat_damage};
    in->fatigue = &st->fatigue;
  }
  for (int i = 0; i < res->nfig; i++)
    st->figs[i] = (ss_report_figure){res->figs[i].path, res->figs[i].caption,
                                     res->figs[i].preview, res->figs[i].preview_len};
  in->figs = st->figs, in->nfig = res->nfig;
  if (res->have_onset) in->onset = &res->onset, in->onset_p = &res->onset_p;
  if (res->have_control) {
    st->control = (ss_report_ctl){&res->ctl_p, res->ctl_T, res->ctl_settle, res->ctl_n, res->ctl};
    in->control = &st->control;
  }
  if (res->have_follow) in->follow_spec = &res->follow_spec, in->follow = &res->follow;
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

  ss_claim_runs c; /* M0 = 15300, 17000, 15300 regularised */
  ss_error e;
  if (ss_claim_runs_compute(&s->p, s->stop, &c, &e)) return cmd_fail(s, -1, "%s", e.msg);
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
  ss_report_write(&d, &in);
  ss_claim_runs_free(&c);
  if (d.err.code) {
    cmd_atomic_abort(&am);
    cmd_atomic_abort(&ah);
    return cmd_fail(s, 1, "%s", d.err.msg);
  }
  if (cmd_atomic_commit(s, 1, &am)) {
    cmd_atomic_abort(&ah);
    return CMD_ERR;
  }
  if (cmd_atomic_commit(s, 1, &ah)) {
    unlink(md); /* both or neither */
    return CMD_ERR;
  }
  cmd_remember(s, "report", argc, argv);
  if (!s->quiet) fprintf(s->out, "wrote %s and %s\n", md, html);
  return CMD_OK;
}

static const cmd_syntax report_syntax[] = {{NULL, "file", NULL, NULL}, {NULL, NULL, NULL, NULL}};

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
     report_cmd, NULL, CMD_ARG_FILE, report_syntax},
    {NULL, NULL, NULL, NULL, NULL, NULL, 0, NULL}};

const cmd_family cmd_family_report = {"report", "Reports", cmds};
