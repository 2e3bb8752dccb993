/* stickslip report layer: the session's report as one document in Markdown
 * and HTML at once (the writer is the io layer's ss_doc), written so that a
 * railway engineer can read it without the program: the parameters, every
 * number the paper prints against the exact and the paper-rounded value with
 * the reason for each difference, the paper's claims of section 3 checked
 * one by one on fresh transients, the steady states, limit cycles, stability
 * boundaries, onset of stick-slip, coexisting attractors, adhesion control
 * and fatigue, the figures with their captions, and the model.
 *
 * It also holds the paper's printed values of the tangent construction
 * (eqs 1-9) and why each differs from the exact and the paper-rounded one:
 * data the report and the `characteristic` command print.
 *
 * What the report shows comes from an ss_report_input: plain pointers to the
 * results a caller has (NULL when absent), library types only.  Sections
 * whose result is absent say so in the report's words ("... was not
 * computed in this session", "No figure was written ..."); a few results
 * are computed here when missing (the characteristic, the steady states of
 * M0 = 15300 and 17000 Nm, the Hopf point and the stick-slip branch below
 * it).  The claim runs (ss_claim_runs_compute) are three fresh 10 s
 * transients of the given parameters, so that the verdicts do not depend on
 * what the caller ran last.
 *
 * Units SI.  Nothing here prints to stdout or stderr: the document goes to
 * the two FILEs of the ss_doc, and errors come back through ss_error (a
 * figure that cannot be read or whose preview cannot be written sets the
 * ss_doc's err). */
#ifndef STICKSLIP_REPORT_H
#define STICKSLIP_REPORT_H

#include <signal.h>
#include <stddef.h>

#include "stickslip/analysis.h"
#include "stickslip/attractor.h"
#include "stickslip/io.h"
#include "stickslip/resultfile.h"

/* ---- The paper's printed construction (src/report/report_paperdata.c) ------------------ */

/* The values printed in the paper (eqs 1-9), with m_R = 27877, the intercept
 * as printed (188223, the typo) and M0 = 15275, Km = -9931.  Fields the paper
 * does not print (slips, tau, checks) are NaN.  Static, read-only. */
const ss_characteristic *ss_characteristic_paper(void);

/* 1 when the parameters that shape the characteristic (the paper's law and
 * Q, r, v, tau0, a, b, c, alpha, beta, u) have the paper's values, so that
 * the paper's column applies. */
int ss_characteristic_is_paper_case(const ss_params *p);

/* One line of the side-by-side comparison: the row the characteristic's file
 * writes (resultfile.h). */
typedef ss_fmt_char_row ss_char_row;

#define SS_CHAR_ROWS 12
/* Fills rows[SS_CHAR_ROWS] (M abscissa and ordinate, I abscissa and ordinate,
 * slope, intercept, m_R, k0, M0, Km, s_M, s_I) from the exact and paper-
 * rounded constructions; the paper column is filled only when paper_case is
 * non-zero.  Returns the number of rows. */
size_t ss_characteristic_compare(const ss_characteristic *exact,
                                 const ss_characteristic *rounded, int paper_case,
                                 ss_char_row rows[SS_CHAR_ROWS]);

/* Why the exact and the paper-rounded columns of row rw differ for
 * parameters outside the paper's case (whose reasons, in rw->reason, quote
 * the paper's numbers), from this construction: ex exact, pr paper-rounded
 * (NULL when the rounding cannot be repeated).  One line in buf. */
void ss_char_reason(const ss_char_row *rw, const ss_characteristic *ex,
                    const ss_characteristic *pr, char *buf, size_t size);

/* ---- The claim runs (src/report/report_claims.c) --------------------------------------- */

/* A fresh 10 s run from the paper's start (eq 19) of the given parameters
 * with M0 replaced, output step at most 1e-4 s, and what the claims need
 * from it. */
typedef struct ss_claim_case {
  double M0;                /* Nm */
  ss_run *run;              /* owned */
  ss_cycle cyc;             /* the limit cycle after 5 s (owned) */
  int cyc_ok;
  ss_run_claims m;          /* the library's measures of the run (analysis.h) */
  double wmax_cycle;        /* rad/s, peak of w1 on the limit cycle (the orbit's exact one) */
  double wmax_cycle_reg;    /* rad/s, the same with the regularised law (set in p15 only) */
  double w_M;               /* rad/s, abscissa of the characteristic's maximum (NaN: none) */
  ss_damage dmg;            /* fatigue of Mshaft over the limit cycle (exact turning points) */
  int dmg_ok;
  ss_orbit orb;             /* the periodic orbit by shooting from the run's end (owned) */
  int orb_ok;               /* orb is a cycle */
} ss_claim_case;

/* The three runs the claims are checked on: M0 = 15300 and 17000 Nm, and
 * 15300 Nm with the regularised law (eps at most 1e-4 m/s). */
typedef struct ss_claim_runs {
  ss_claim_case p15, p17, preg;
} ss_claim_runs;

/* Runs the three cases for parameters p (every parameter but M0, the output
 * step and the friction treatment of the regularised case as in p); stop
 * (may be NULL) interrupts them.  Returns SS_OK, or the failing run's status
 * with err saying which run and why ("M0 = 17000 Nm run: ..."); on failure
 * nothing is kept.  Free with ss_claim_runs_free. */
int ss_claim_runs_compute(const ss_params *p, const volatile sig_atomic_t *stop,
                          ss_claim_runs *out, ss_error *err);
/* The same with progress (may be NULL): the three runs' simulated time in
 * SS_RUN_PARTS-ths of all three (total SS_RUN_PARTS), calling thread. */
int ss_claim_runs_compute_progress(const ss_params *p, const volatile sig_atomic_t *stop,
                                   ss_progress_fn progress, void *user, ss_claim_runs *out,
                                   ss_error *err);
/* Frees what the runs own (the struct itself is the caller's). */
void ss_claim_runs_free(ss_claim_runs *c);

/* ---- What the report shows ----------------------------------------------------- */

/* A limit cycle the caller computed (a row of section 5). */
typedef struct ss_report_cycle {
  const char *label;        /* "M0=15300" */
  const ss_params *p;       /* the parameters it was computed for */
  const ss_orbit *orb;
} ss_report_cycle;

/* A fatigue estimate the caller made (ss_rainflow / ss_fatigue of a series). */
typedef struct ss_report_fatigue {
  const char *series;       /* "Mshaft" */
  double t0, t1;            /* s, the window counted */
  int periodic;             /* the window is one period of the limit cycle */
  ss_sn_curve sn;
  ss_damage damage;
} ss_report_fatigue;

/* A figure written, with its caption. */
typedef struct ss_report_figure {
  const char *path;                /* as the user gave it (relative to the cwd) */
  const char *caption;             /* what it shows (not NULL) */
  const unsigned char *preview;    /* a PNG of a PDF figure, or NULL */
  size_t preview_len;
} ss_report_figure;

/* One M0 of a comparison of the drive without [0] and with [1] the adhesion
 * controller, measured after the settling time. */
typedef struct ss_report_ctl_case {
  double M0;              /* Nm */
  ss_drive_measure m[2];  /* without and with the controller, over [settle, T] */
} ss_report_ctl_case;

/* The comparison: runs of T s from eq 19, measured over [settle, T]. */
typedef struct ss_report_ctl {
  const ss_params *p;              /* the controller's parameters */
  double T, settle;                /* s */
  int n;
  const ss_report_ctl_case *cases;
  /* on a description (ss_report_drive_write): the link torque measured
   * (LINK.M; NULL when it has none) and where the controller acted */
  const char *torque, *with;
} ss_report_ctl;

/* Everything the report reads.  Pointers are borrowed (the caller keeps them
 * alive while the report is written); NULL (or a count of 0) is a result the
 * caller does not have. */
typedef struct ss_report_input {
  const ss_params *p;                   /* the current parameters (required) */
  const volatile sig_atomic_t *stop;    /* interrupts what the report computes; may be NULL */
  const ss_claim_runs *claims;          /* required by ss_report_claims, ss_report_cycles and
                                           ss_report_write; may be NULL for the others */
  /* the characteristic: exact and paper-rounded; when chr_exact is NULL both
   * are computed for p (chr_paper NULL: the paper's rounding failed) */
  const ss_characteristic *chr_exact, *chr_paper;
  const ss_params *eq_p;                /* the parameters of the caller's steady states: a
                                           third case of section 4 unless M0 is 15300/17000 */
  const ss_report_cycle *cycles;        /* section 5 (the paper's M0s of p's Km are not
                                           repeated: the claim runs show them) */
  int ncycles;
  const ss_boundary *bound;             /* the stability boundaries of the last sweep */
  int nbound;
  const ss_sweep_result *sweep;         /* the last sweep when it ran transients, for claim 8 */
  const ss_report_fatigue *fatigue;
  const ss_report_figure *figs;
  int nfig;
  const char *base;                     /* the report's path without .md (figure previews are
                                           written as BASE-figureN.png) */
  const ss_onset *onset;                /* the onset over Km (branch onset) ... */
  const ss_params *onset_p;             /* ... and its parameters (shown when they are p's
                                           but for M0 and Km) */
  const ss_onset_chart *onset_chart;    /* the curves its rows were solved on (branch onset
                                           ... curves), or NULL (a scan of branches) */
  const ss_report_ctl *control;
  const ss_follow_spec *follow_spec;    /* the following sweep up and down in M0 ... */
  const ss_follow_result *follow;       /* ... and its result (both or neither) */
  ss_progress_fn progress;              /* may be NULL: ss_report_write's sections done of
                                           SS_REPORT_SECTIONS, after each one */
  void *user;
} ss_report_input;
#define SS_REPORT_SECTIONS 10

/* ---- The document ------------------------------------------------------------------ */

/* The whole report, in order: ss_report_begin, the sections below, and
 * ss_report_end.  Writes to d's two files; d->err is set when a figure
 * cannot be embedded.  Computes what is missing (see the top), which with
 * the onset's continuation of cycles can take tens of seconds. */
void ss_report_write(ss_doc *d, const ss_report_input *in);

/* The HTML head, the title and the introduction; and the end of the HTML. */
void ss_report_begin(ss_doc *d);
void ss_report_end(ss_doc *d);

/* The sections (headings "1. Parameters" .. "7. The model ...").  Each
 * takes what it needs from in. */
void ss_report_parameters(ss_doc *d, const ss_report_input *in);   /* 1 */
void ss_report_construction(ss_doc *d, const ss_report_input *in); /* 2; claims may be NULL */
void ss_report_claims(ss_doc *d, const ss_report_input *in);       /* 3 */
void ss_report_equilibria(ss_doc *d, const ss_report_input *in);   /* 4 */
void ss_report_cycles(ss_doc *d, const ss_report_input *in);       /* 5 */
void ss_report_onset(ss_doc *d, const ss_report_input *in);        /* 5, its subsections */
void ss_report_coexist(ss_doc *d, const ss_report_input *in);
void ss_report_control(ss_doc *d, const ss_report_input *in);      /* nothing without control */
void ss_report_figures(ss_doc *d, const ss_report_input *in);      /* 6 */
void ss_report_model(ss_doc *d, const ss_report_input *in);        /* 7 */

/* ---- The report on a drive description (src/report/report_drive.c) ------------------ */

/* What the report on a description (drive load) reads; borrowed. */
typedef struct ss_report_drive_input {
  const ss_drive *d;           /* the description as it is now (required) */
  const char *source;          /* what drive load read: NAME or FILE */
  const char *changed;         /* its parameters set since, "NAME = VALUE, ..." or "" */
  const ss_params *p;          /* the friction treatment and the solver's settings */
  const ss_run *run;           /* its last run, or NULL */
  const ss_report_figure *figs; /* the figures written in the session */
  int nfig;
  const char *base;            /* as ss_report_input's */
  const ss_report_ctl *control; /* the session's control comparison on it, or NULL */
} ss_report_drive_input;

/* The whole report on a description: which drive it is (its elements and
 * parameters), the modes of its linear network, its sliding steady states
 * at constant speed and the tangent construction per contact, its last run
 * (each contact's stick phases, the events), the figures, and what the
 * report does not cover (the paper's comparison, about the paper's drive). */
void ss_report_drive_write(ss_doc *d, const ss_report_drive_input *in);

#endif
