/* What the analysis and figure commands computed in this session, kept so
 * that later commands can use it: `plot characteristic` marks the equilibria
 * found by `equilibria`, `plot sweep` draws the last sweep, and `report`
 * writes everything with the figures and their captions.
 *
 * Ownership: the session owns one cmd_results (s->res, created on first use
 * by cmd_results_get and freed by cmd_session_free).  Each slot is replaced
 * as a whole by the command that fills it; pointers inside (cycle series,
 * sweep points, rainflow cycles) are owned by the slot and freed when it is
 * replaced. */
#ifndef STICKSLIP_CMD_RESULTS_H
#define STICKSLIP_CMD_RESULTS_H

#include "stickslip/analysis.h"
#include "stickslip/attractor.h"
#include "stickslip/report.h"

#define CMD_RES_CYCLES 8
#define CMD_RES_BOUNDS 8
#define CMD_RES_FIGS 64
#define CMD_RES_CTL 8

typedef struct cmd_results {
  /* characteristic: the exact and the paper-rounded construction */
  int have_char;
  ss_params char_p;              /* parameters it was computed for */
  ss_characteristic chr_exact, chr_paper;
  int chr_paper_ok;              /* 0 when the paper variant failed (see msg) */
  int chr_paper_case;            /* the paper's column applies */

  /* equilibria of the parameters in char_p / eq_p */
  int have_eq;
  ss_params eq_p;
  ss_equilibria eq;

  /* limit cycles, one per label ("M0=15300"), latest replacing same label */
  int ncycles;
  struct {
    char label[64];
    ss_params p;
    double t_offset;             /* s, 0 (kept for the figure captions) */
    ss_orbit orb;                /* the periodic orbit (limitcycle), owned */
    ss_run *path;                /* one period of it on a fine grid, owned (may be NULL) */
  } cycles[CMD_RES_CYCLES];

  /* the last sweep (1-D or map) and the stability boundaries found in it */
  int have_sweep;
  ss_sweep_spec sweep_spec;      /* callbacks and stop cleared */
  ss_sweep_result sweep;         /* owned (ss_sweep_result_free) */
  int nbound;
  ss_boundary bound[CMD_RES_BOUNDS];

  /* the last branch of cycles (branch cycle) */
  int have_cbranch;
  ss_params cbranch_p;           /* the parameters of its start cycle */
  char cbranch_label[64];        /* the start cycle's label */
  ss_cycle_branch cbranch;       /* owned (ss_cycle_branch_free) */

  /* the last fatigue estimate */
  int have_fatigue;
  ss_params fat_p;
  char fat_series[32];           /* "Mshaft" */
  double fat_t0, fat_t1;         /* s, window counted */
  int fat_periodic;
  ss_sn_curve fat_sn;
  ss_damage fat_damage;
  ss_rainflow fat_rf;            /* owned (ss_rainflow_free) */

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

  /* the most recent limit cycle: 0 for none, else 1 + its index in cycles[] */
  int last_cycle;
  /* boundaries the last sweep found in all (bound[] keeps the first
   * CMD_RES_BOUNDS of them) */
  int nbound_found;

  /* the last adhesion-controller comparison (cmd_control.c): per M0, the drive
   * without [0] and with [1] the controller, measured over [settle, T] */
  int have_control;
  ss_params ctl_p;               /* the controller's parameters */
  double ctl_T, ctl_settle;      /* s */
  int ctl_n;
  ss_report_ctl_case ctl[CMD_RES_CTL]; /* stickslip/report.h */
  /* the last steady branch (branch steady), the last Hopf/fold curves in two
   * parameters (branch hopf) and the last onset curve (branch onset), for
   * plot branch, plot map and plot onset */
  int have_sbranch;
  ss_params sbranch_p;
  ss_branches sbranch;           /* owned (ss_branches_free) */
  int have_bif2;
  ss_params bif2_p;
  ss_bif2 bif2;                  /* owned (ss_bif2_free) */
  int have_onset;
  ss_params onset_p;
  ss_onset onset;                /* owned (ss_onset_free) */
  ss_bif2 onset_hopf;            /* the Hopf curve over the same range (owned) */
  double onset_tangent_M0;       /* Nm, 2 m_R/u of the exact construction (NaN none) */
  /* the last following sweep (sweep ... follow) and basin (src/cmd/cmd_basin.c);
   * follow_latest: the following sweep is newer than the last plain sweep
   * (plot sweep draws the newer) */
  int have_follow, follow_latest;
  ss_follow_spec follow_spec;    /* callbacks and stop cleared */
  ss_follow_result follow;       /* owned (ss_follow_result_free) */
  int have_basin;
  ss_basin_spec basin_spec;      /* callbacks and stop cleared */
  ss_basin_result basin;         /* owned (ss_basin_result_free) */
} cmd_results;

struct cmd_session;
/* The session's results, created (zeroed) on first use; NULL when out of memory. */
cmd_results *cmd_results_get(struct cmd_session *s);
/* Frees what the slots own and the struct. */
void cmd_results_free(cmd_results *r);
/* Records a figure for the report (the oldest is dropped beyond CMD_RES_FIGS;
 * a figure written again to the same path replaces its entry). */
void cmd_results_add_figure(struct cmd_session *s, const char *path, const char *kind,
                            const char *caption);
/* The same, with a PNG preview (taken over: freed by the results, also when
 * the figure cannot be recorded). */
void cmd_results_add_figure_preview(struct cmd_session *s, const char *path, const char *kind,
                                    const char *caption, unsigned char *png, size_t len);

#endif
