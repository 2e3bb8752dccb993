/* What the analysis and figure commands computed in this session, kept so
 * that later commands can use it: `plot characteristic` marks the equilibria
 * found by `equilibria`, `plot sweep` draws the last sweep, `report` writes
 * everything with the figures and their captions, `save` replays it.
 *
 * Every kind of result is described once, by a cmd_result_kind: its name,
 * how to free a value, the figures drawn from it, its part of the report and
 * the words that make its command replay to a partial value (save).  The
 * session keeps a list of results (cmd_result), each a value of one kind
 * under a name ("" for the one result of most kinds; a limit cycle's label),
 * replaced as a whole when its command runs again with the same name.
 *
 * Ownership: the session owns one cmd_results (s->res, created on first use
 * by cmd_results_get and freed by cmd_session_free); each result owns its
 * value and what the value points to (cycle series, sweep points, rainflow
 * cycles), freed by the kind's free when it is replaced.
 *
 * Adding a kind of result: see cmd.h ("Adding a kind of result"). */
#ifndef STICKSLIP_CMD_RESULTS_H
#define STICKSLIP_CMD_RESULTS_H

#include <stdio.h>

#include "stickslip/analysis.h"
#include "stickslip/attractor.h"
#include "stickslip/fit.h"
#include "stickslip/base.h"
#include "stickslip/report.h"

#define CMD_RES_CYCLES 8
#define CMD_RES_BOUNDS 8
#define CMD_RES_FIGS 64
#define CMD_RES_CTL 8

struct cmd_session;
struct cmd_drive;
struct cmd_result;

/* What the report is handed (cmd_report.c): the input and the storage the
 * kinds' report functions fill it from. */
typedef struct cmd_report_parts {
  ss_report_input *in;
  ss_report_cycle cycles[CMD_RES_CYCLES];
  ss_report_fatigue fatigue;
  ss_report_ctl control;
} cmd_report_parts;

/* The headline numbers of a result, for compare (name, unit, value; NaN
 * when the result has none). */
#define CMD_HEADLINE_MAX 96
typedef struct cmd_headline {
  int n;
  struct {
    char name[48];    /* "period", "w1 max", "stick fraction wheel 1" */
    char unit[16];    /* "s", "rad/s", "" */
    double v;
  } row[CMD_HEADLINE_MAX];
} cmd_headline;
/* Appends a row (nothing beyond CMD_HEADLINE_MAX). */
void cmd_headline_add(cmd_headline *h, const char *name, const char *unit, double v);
/* Appends "NAME max" (hi) and "NAME min" (lo). */
void cmd_headline_range(cmd_headline *h, const char *name, const char *unit, double lo,
                        double hi);
/* Appends a cycle's largest free multiplier's modulus and those of its first
 * four free multipliers (neither locked nor the flow's). */
void cmd_headline_multipliers(cmd_headline *h, const ss_orbit *o);

/* One kind of result: everything the session does with a value of it.  A
 * NULL entry means the kind does not do that (no figure, no report part...). */
typedef struct cmd_result_kind {
  const char *name;   /* "sweep": in messages and the journal's slot (with the
                         result's name after it: "cycle M0=15300") */
  size_t size;        /* bytes of a value */
  int max;            /* results of the kind kept side by side under different
                         names; beyond it the oldest goes (a result the user
                         named with `as NAME` never goes: maxresults bounds those) */
  void (*free)(void *value);      /* frees what the value owns; NULL: nothing */
  const char *const *plots;       /* the figures (plot KIND) drawn from it, ended
                                     by NULL: save replays them after it; or NULL */
  /* its part of the report (NULL: the report does not show it); called for
   * each result of the kind in the order they were first kept */
  void (*report)(const struct cmd_result *r, cmd_report_parts *rp);
  /* save: for a value its command does not compute again as it was given (a
   * partial result), the words that, appended to the command, make it
   * compute this value; returns 1 with them in words, 0 when the command
   * replays as it is, -1 when the words do not fit (not replayable) */
  int (*save)(const void *value, char *words, size_t size);
  /* the parameters it was computed with (show results and the legends name
   * the ones in which results differ; compare prints them) */
  const ss_params *(*params)(const void *value);
  /* the bytes it holds, itself and what it owns (show results, maxresults) */
  size_t (*bytes)(const void *value);
  /* one line on what it is, for show results ("10 s, 10001 points") */
  void (*describe)(const void *value, ss_sbuf *sb);
  /* its data as CSV (export FILE.csv of NAME): 0, or -1 on a write error */
  int (*write)(FILE *f, const struct cmd_result *r);
  /* its headline numbers (compare) */
  void (*headline)(const void *value, cmd_headline *h);
  /* a result of a drive description (drive load): the description it was
   * computed on, as the session's drive was then (cmd_drive.h); NULL for
   * the paper's drive of the parameter table */
  const struct cmd_drive *(*drive)(const void *value);
} cmd_result_kind;

/* A result: a value of a kind, under a name. */
typedef struct cmd_result {
  const cmd_result_kind *kind;
  char name[64];      /* "" or, for kinds kept side by side, the label */
  int named;          /* 1: named by the user (`as NAME`): kept until dropped */
  long serial;        /* when it was last kept: larger is more recent */
  void *value;        /* kind->size bytes, owned */
} cmd_result;

#define CMD_RESULT_KINDS(X)                                                            \
  X(cmd_kind_run) X(cmd_kind_char) X(cmd_kind_eq) X(cmd_kind_cycle) X(cmd_kind_sweep)                  \
  X(cmd_kind_follow) X(cmd_kind_basin) X(cmd_kind_fatigue) X(cmd_kind_control)         \
  X(cmd_kind_branch_cycle) X(cmd_kind_branch_steady) X(cmd_kind_branch_hopf)           \
  X(cmd_kind_branch_onset) X(cmd_kind_branch_c2c) X(cmd_kind_fit)                     \
  X(cmd_kind_drun) X(cmd_kind_dcycle)
#define CMD_RESULT_DECLARE(k) extern const cmd_result_kind k;
CMD_RESULT_KINDS(CMD_RESULT_DECLARE)
#undef CMD_RESULT_DECLARE

/* ---- The values of the kinds -------------------------------------------------- */

/* run ... as NAME: a transient kept under a name (cmd_named.c) */
typedef struct cmd_res_run {
  ss_run *run;                   /* owned; the session's last run (s->run) may be
                                    the same run: cmd_set_run then leaves it */
  int partial;                   /* stopped early or failed */
  double wall;                   /* s, wall time it took */
} cmd_res_run;

/* run T as NAME and limitcycle ... as NAME on a drive description
 * (cmd_drive_named.c): the run or cycle, the description as the session's
 * drive was when it was computed (a copy, owned: its series, its parameters,
 * what save loads), and the commands that replay it (save) */
typedef struct cmd_res_drun {
  ss_run *run;                   /* owned; the description's last run may be the same
                                    run: the drive then leaves it to the result */
  struct cmd_drive *drv;         /* owned copy (its run field: this run) */
  double wall;                   /* s */
  char *replay;                  /* owned: the lines after `drive load` that make it */
} cmd_res_drun;

typedef struct cmd_res_dcycle {
  ss_params p;                   /* the solver settings it was found with */
  ss_orbit orb;                  /* owned; its series named from the description */
  ss_run *path;                  /* one period on a fine grid, owned (may be NULL) */
  struct cmd_drive *drv;         /* owned copy (its run field: path) */
  char *replay;                  /* owned, as a run's */
} cmd_res_dcycle;

/* characteristic: the exact and the paper-rounded construction */
typedef struct cmd_res_char {
  ss_params p;                   /* parameters it was computed for */
  ss_characteristic exact, paper;
  int paper_ok;                  /* 0 when the paper variant failed */
  int paper_case;                /* the paper's column applies */
} cmd_res_char;

/* equilibria */
typedef struct cmd_res_eq {
  ss_params p;
  ss_equilibria eq;
} cmd_res_eq;

/* limitcycle: one per label ("M0=15300") */
typedef struct cmd_res_cycle {
  ss_params p;
  double t_offset;               /* s, 0 (kept for the figure captions) */
  ss_orbit orb;                  /* the periodic orbit, owned */
  ss_run *path;                  /* one period of it on a fine grid, owned (may be NULL) */
} cmd_res_cycle;

/* sweep (1-D or map) and the stability boundaries found in it */
typedef struct cmd_res_sweep {
  ss_sweep_spec spec;            /* callbacks and stop cleared */
  ss_sweep_result r;             /* owned */
  int nbound;                    /* bound[] keeps the first CMD_RES_BOUNDS */
  ss_boundary bound[CMD_RES_BOUNDS];
  int nbound_found;              /* found in all */
} cmd_res_sweep;

/* sweep ... follow */
typedef struct cmd_res_follow {
  ss_follow_spec spec;           /* callbacks and stop cleared */
  ss_follow_result r;            /* owned */
} cmd_res_follow;

/* basin */
typedef struct cmd_res_basin {
  ss_basin_spec spec;            /* callbacks and stop cleared */
  ss_basin_result r;             /* owned */
} cmd_res_basin;

/* fatigue */
typedef struct cmd_res_fatigue {
  ss_params p;
  char series[32];               /* "Mshaft" */
  double t0, t1;                 /* s, window counted */
  int periodic;
  ss_sn_curve sn;
  ss_damage damage;
  ss_rainflow rf;                /* owned */
} cmd_res_fatigue;

/* control: per M0, the drive without [0] and with [1] the controller,
 * measured over [settle, T] */
typedef struct cmd_res_control {
  ss_params p;                   /* the controller's parameters */
  double T, settle;              /* s */
  int n;
  ss_report_ctl_case c[CMD_RES_CTL];
  /* on a description: its name, the link torque measured (LINK.M, "" when
   * it has no elastic link) and where the controller acted; "" on the paper's */
  char drive[SS_DRIVE_NAME_MAX], torque[80], with[160];
} cmd_res_control;

/* branch steady, branch cycle, branch hopf, branch onset */
typedef struct cmd_res_branch_steady {
  ss_params p;
  ss_branches b;                 /* owned */
} cmd_res_branch_steady;

typedef struct cmd_res_branch_cycle {
  ss_params p;                   /* the parameters of its start cycle */
  char label[64];                /* the start cycle's label */
  ss_cycle_branch b;             /* owned */
} cmd_res_branch_cycle;

typedef struct cmd_res_branch_hopf {
  ss_params p;
  ss_bif2 b;                     /* owned */
} cmd_res_branch_hopf;

/* branch lpc|ns|pd (cmd_branch_bif2.c): a curve of cycle bifurcations in two
 * parameters, kept side by side under its kind's name (LPC, NS, PD) */
typedef struct cmd_res_branch_c2c {
  ss_params p;                   /* the parameters of the branch it started on */
  char from[96];                 /* the branch and its point: "NS at M0 = 14918.97" */
  ss_c2c_curve c;                /* owned */
} cmd_res_branch_c2c;

typedef struct cmd_res_branch_onset {
  ss_params p;
  ss_onset o;                    /* owned */
  ss_bif2 hopf;                  /* the Hopf curve over the same range (owned) */
  double tangent_M0;             /* Nm, 2 m_R/u of the exact construction (NaN none) */
  ss_onset_chart *chart;         /* branch onset ... curves: the curves the rows were
                                    solved on (owned, its rows moved to o); NULL: the scan */
} cmd_res_branch_onset;


/* fit (cmd_fit.c): a law's fit to a characteristic, or the drive's to a time
 * history (history 1) or to a cycle (cycle 1), for plot fit */
typedef struct cmd_res_fit {
  int history, cycle;
  ss_params start, fitted;
  char file[256];
  ss_fit_result r;               /* values, errors, correlations, warnings */
  /* a law's: every point of the file and the slips fitted */
  size_t n;
  double *s, *tau;               /* owned */
  double s_from, s_to;
  /* a history's: the rows fitted, measured, fitted and at the start */
  size_t rows;
  int nser;
  const ss_series_info *si[SS_FIT_SERIES_MAX];
  double *t, *y, *yhat, *yhat0;  /* owned; y, yhat, yhat0 rows x nser */
  double rms_series[SS_FIT_SERIES_MAX];
  /* a cycle's (t, y, yhat, yhat0 as a history's: the record's window and the
   * cycles laid over it; y NULL when the features were given directly):
   * the features measured and the fitted cycle's */
  ss_fit_cycle_data cyc;
  double model[SS_FIT_CYC_N];
} cmd_res_fit;

/* ---- The session's results ------------------------------------------------------ */

typedef struct cmd_results {
  cmd_result *r;                 /* in the order first kept */
  int n, cap;
  long serial;                   /* of the last kept */

  /* figures written, in order, for the report */
  int nfig;
  struct {
    char path[512];              /* as the user gave it (relative to the cwd) */
    char kind[24];               /* "time", "phase", "characteristic", ... */
    char *caption;               /* owned: what it shows, with the parameters
                                    (never NULL for a recorded figure) */
    unsigned char *preview;      /* owned: a PNG of the same drawing for a PDF
                                    figure (browsers and Markdown viewers do
                                    not show PDF inline), else NULL */
    size_t preview_len;
  } figs[CMD_RES_FIGS];
} cmd_results;

/* The session's last control comparison on description `drive` as the
 * report's part (borrowed from the result): 1, or 0 when there is none. */
int cmd_control_drive_report(const struct cmd_session *s, const char *drive, ss_report_ctl *out);
/* The session's results, created (zeroed) on first use; NULL when out of memory. */
cmd_results *cmd_results_get(struct cmd_session *s);
/* Frees every result and the struct. */
void cmd_results_free(cmd_results *r);

/* Keeps *value (kind->size bytes, copied; what it points to is taken over)
 * as the result of kind k under name (NULL or "": the kind's one result),
 * replacing the one of the same name in place, else appended (beyond k->max
 * of the kind, the first kept of them goes).  Returns the result, or NULL
 * when out of memory (then the value was freed with the kind's free). */
cmd_result *cmd_result_keep(struct cmd_session *s, const cmd_result_kind *k, const char *name,
                            void *value);
/* The most recently kept result of kind k, or NULL. */
const cmd_result *cmd_result_last(const struct cmd_session *s, const cmd_result_kind *k);
/* Its value, or NULL. */
void *cmd_result_value(const struct cmd_session *s, const cmd_result_kind *k);
/* The result of kind k named name, or NULL. */
const cmd_result *cmd_result_named(const struct cmd_session *s, const cmd_result_kind *k,
                                   const char *name);
/* The results of kind k in the order first kept: after prev (NULL: the first);
 * NULL after the last. */
const cmd_result *cmd_result_next(const struct cmd_session *s, const cmd_result_kind *k,
                                  const cmd_result *prev);
/* The table of kinds: i = 0, 1, ... until NULL. */
const cmd_result_kind *cmd_result_kind_at(size_t i);
/* The journal slot of a result: "sweep", "cycle M0=15300", "run:base" (named). */
void cmd_result_slot(const cmd_result *r, char *buf, size_t size);
/* Records the command argv as the maker of result r for save (cmd_journal.h),
 * made from the slots `from` (NULL: none), with the words of the kind's save
 * for a partial value.  Returns the journal entry's id, 0 when none. */
long cmd_result_remember(struct cmd_session *s, const cmd_result *r, int argc, char **argv,
                         const char *const *from);
/* The same for a result its command left partial when it was stopped
 * (Ctrl-C): with the kind's save words, or, for a kind without them,
 * recorded as not replayable (save writes it commented out with the reason,
 * and every command made from it), so that no earlier result of the kind
 * is replayed in its place. */
long cmd_result_remember_stopped(struct cmd_session *s, const cmd_result *r, int argc,
                                 char **argv, const char *const *from);

/* ---- Results named by the user (cmd_named.c) -------------------------------------
 * `run T as NAME`, `limitcycle ... as NAME`, `sweep ... as NAME`, `branch ...
 * as NAME` keep the result under NAME until `drop NAME`: at most maxresults
 * of them (CMD_RES_NAMED_DEFAULT; `set maxresults N`), a new name refused
 * beyond it (before anything is computed).  A name names one result: the
 * same name of the same kind is replaced, of another kind refused. */
#define CMD_RES_NAMED_DEFAULT 16
#define CMD_RES_NAMED_LIMIT 1000

/* The same as cmd_result_keep, the result marked named. */
cmd_result *cmd_result_keep_named(struct cmd_session *s, const cmd_result_kind *k,
                                  const char *name, void *value);
/* Removes result r (freed with its kind's free). */
void cmd_result_drop(struct cmd_session *s, const cmd_result *r);
/* `as NAME` at words i, i + 1 for a result of kind k: the name checked
 * (letters, digits, _ . - ; not a keyword) and room for it (maxresults);
 * returns 2 with *name set, or -1 after cmd_fail. */
int cmd_take_as(struct cmd_session *s, int argc, char **argv, int i, const cmd_result_kind *k,
                const char **name);
/* `as NAME` at or after word `from` (anywhere among the options): checked as
 * cmd_take_as does, *name set (NULL when there is none), and argv copied to
 * out (CMD_ARGS_MAX + 1 entries) without those two words.  Returns the words
 * in out, or -1 after cmd_fail. */
int cmd_strip_as(struct cmd_session *s, int argc, char **argv, int from, const cmd_result_kind *k,
                 const char **name, char **out);
/* The named result called name (any kind), or NULL. */
const cmd_result *cmd_result_find(const struct cmd_session *s, const char *name);
/* Word i as the name of a named result (of kind k, or any kind when k is
 * NULL); NULL after cmd_fail naming what there is. */
const cmd_result *cmd_arg_result(struct cmd_session *s, char **argv, int i,
                                 const cmd_result_kind *k);
/* The parameters in which the n parameter sets p[] differ (table order),
 * at most max of them into out; returns the count. */
int cmd_params_differ(const ss_params *const *p, int n, const ss_param_info **out, int max);
/* "Km = -8000 Nms/rad, M0 = 15300 Nm" for the nd parameters d of p. */
void cmd_params_text(const ss_params *p, const ss_param_info *const *d, int nd, ss_sbuf *sb);
/* The parameters in which results of drive descriptions differ (and the
 * paper's among them): a column "drive" when they are of different drives
 * (a description by what drive load loaded, the paper's as "paper"), then
 * the description's parameters (ELEMENT.KEY) in which results of one drive
 * differ, then the solver settings and the friction treatment. */
#define CMD_DIFF_MAX 16
typedef struct cmd_diff {
  int n;
  int drives;                    /* 1: of different drives (column 0: "drive") */
  struct {
    char name[96];               /* "drive", "axle.c", "rtol" */
    char unit[16];
    const ss_param_info *pi;     /* a setting of the parameter table, else NULL */
  } col[CMD_DIFF_MAX];
} cmd_diff;
/* 1 with d filled when one of the n results is of a description; 0 when all
 * are of the paper's drive (then cmd_params_differ says it). */
int cmd_results_differ(const cmd_result *const *r, int n, cmd_diff *d);
/* Result r's value in column j ("-" where it has none), and every column as
 * "drive = quill, axle.c = 550 Nms/rad". */
void cmd_diff_cell(const cmd_diff *d, int j, const cmd_result *r, char *buf, size_t size);
void cmd_diff_text(const cmd_diff *d, const cmd_result *r, ss_sbuf *sb);
/* The drive a result was computed on: a description's name, or "paper". */
const char *cmd_result_drive_name(const cmd_result *r);
/* The maximum of named results (maxresults). */
int cmd_results_max(const struct cmd_session *s);
/* 1 when run r is held by a named run (then it is not the session's to free). */
int cmd_results_hold_run(const struct cmd_session *s, const ss_run *r);
/* show results: the named results with the parameters in which they differ. */
int cmd_show_results(struct cmd_session *s, int argc, char **argv);
/* The settings' check of set maxresults N (cmd_display.c's row): refuses
 * fewer than the results named now (word i). */
int cmd_maxresults_check(struct cmd_session *s, int i, long n);

/* Records a figure for the report (the oldest is dropped beyond CMD_RES_FIGS;
 * a figure written again to the same path replaces its entry). */
void cmd_results_add_figure(struct cmd_session *s, const char *path, const char *kind,
                            const char *caption);
/* The same, with a PNG preview (taken over: freed by the results, also when
 * the figure cannot be recorded). */
void cmd_results_add_figure_preview(struct cmd_session *s, const char *path, const char *kind,
                                    const char *caption, unsigned char *png, size_t len);

#endif
