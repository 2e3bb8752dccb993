/* Private to the command layer: what the commands other than drive's own
 * (plot, save, fatigue, report) read of the session's drive description
 * (cmd_drive.c; s->drv, NULL for the paper's drive of the parameter table). */
#ifndef STICKSLIP_CMD_DRIVE_H
#define STICKSLIP_CMD_DRIVE_H

#include "cmd.h"

struct cmd_result;
#include "stickslip/drive.h"
#include "stickslip/plot.h"
#include "stickslip/system.h"
#include "stickslip/orbit.h"

/* A series of a description's run: its name, unit, a line for captions,
 * its colour (a contact's, and its wheel's; the motor side green, shafts
 * purple, motors orange) and, for a shaft or gear's torque, the link. */
typedef struct cmd_dser {
  const char *name, *unit;
  char desc[128];
  int color;
  int link;     /* the description's link index of LINK.M and LINK.twist, else -1 */
  int torque;   /* 1: LINK.M (a shaft torque, for fatigue) */
} cmd_dser;

/* The description, as it is now and as it was loaded (drive load NAME|FILE:
 * source), and its last run (NULL before one). */
const ss_drive *cmd_drive_desc(const cmd_session *s);
/* x valid for d's parameter name (set on a copy); else said, at word argi. */
int cmd_drive_value_ok(cmd_session *s, const ss_drive *d, const char *name, double x, int argi);
const ss_drive *cmd_drive_loaded(const cmd_session *s);
const char *cmd_drive_source(const cmd_session *s);
const ss_run *cmd_drive_last_run(const cmd_session *s);
/* The series of that name (1), or 0. */
/* Series NAME of the description's run r as an affine function of its
 * state (rates, twists, elastic torques: their turning points come from the
 * dense output); 0 for a series that is not one. */
int cmd_drive_series_linear(const cmd_session *s, const ss_run *r, const char *name,
                            ss_lin_series *out);
int cmd_drive_dser_find(const cmd_session *s, const char *name, cmd_dser *out);
/* The i-th series (registry order; 0 is t), 0 past the end. */
int cmd_drive_series_at(const cmd_session *s, int i, cmd_dser *out);
/* Its values at the run's output points (r: the last run). */
void cmd_drive_series_fill(const cmd_session *s, const ss_run *r, const char *name, double *out);
/* The parameters set since the description was loaded, "axle.c = 550, v = 3"
 * (the elements' names; "" when none). */
void cmd_drive_changed(const cmd_session *s, ss_sbuf *sb);
/* The parameters of `to` that differ from `from` (the same description),
 * NAME EQ VALUE separated by sep, values round-trip. */
void cmd_drive_diff(const ss_drive *from, const ss_drive *to, ss_sbuf *sb, const char *sep,
                    const char *eq);
/* The description the last run ran on (NULL before a run), and what save
 * loads (the shipped NAME, or the file's absolute path). */
const ss_drive *cmd_drive_run_desc(const cmd_session *s);
const char *cmd_drive_replay(const cmd_session *s);
/* What a figure of its run says of the drive (changed: cmd_drive_changed's
 * text, kept by the caller). */
void cmd_drive_compose(const cmd_session *s, const ss_run *r, const char *changed,
                       ss_compose_drive *cd);
/* fit PARAM... to FILE.csv T SERIES... on the description (cmd_fit_drive.c). */
int cmd_fit_drive(cmd_session *s, int argc, char **argv);
/* fit's `from T0 to T1` at word i (argv[i] "from") into *t0 < *t1 (cmd_fit.c);
 * CMD_ERR told. */
int cmd_fit_window(cmd_session *s, int argc, char **argv, int i, double *t0, double *t1);
/* A contact's palette colour (and its wheel's rate's). */
int cmd_drive_contact_color(int c);

/* The description replaced by d, its equations rebuilt (SS_OK; else the
 * session's drive unchanged); whether a table entry is one of the solver's
 * settings a description uses too; the wall time of its last run. */
int cmd_drive_replace(cmd_session *s, const ss_drive *d, ss_error *e);
int cmd_drive_solver_setting(const ss_param_info *pi);
double cmd_drive_run_wall(const cmd_session *s);

/* The commands of the paper's drive on a description (cmd_drive_cmds.c):
 * reset, friction, stats, characteristic, plot friction / characteristic /
 * multipliers, and limitcycle's `to FILE`. */
int cmd_drive_reset(cmd_session *s, int argc, char **argv);
int cmd_drive_friction(cmd_session *s, int argc, char **argv);
int cmd_drive_characteristic(cmd_session *s, int argc, char **argv);
/* Every contact's construction and limiting motor line (*out: owned, free
 * it; the figure of plot characteristic reads it through the accessors
 * below). */
/* A cycle limitcycle found on a description: its multipliers kept for plot
 * multipliers, and with `to FILE` its series (.csv) or everything (.json,
 * its contacts and coordinates by name) written. */
int cmd_drive_cycle_done(cmd_session *s, const out_file *of, const char *label,
                         const ss_orbit *o);
/* plot friction, characteristic and multipliers on a description. */
struct plot_opts;
struct plot_job;
ss_figure *cmd_drive_plot_friction(cmd_session *s, const struct plot_opts *o, struct plot_job *j);
ss_figure *cmd_drive_plot_characteristic(cmd_session *s, const struct plot_opts *o,
                                         struct plot_job *j);
ss_figure *cmd_drive_plot_multipliers(cmd_session *s, const struct plot_opts *o,
                                      struct plot_job *j);
int cmd_drive_chars(cmd_session *s, const ss_system **sys, const ss_drive **d, void **out);

/* ---- Copies of the session's drive, for named results (cmd_drive_named.c) ----
 * A copy holds the description as the session's drive is now (with run the
 * description's last run: as that run ran), its series and what save loads;
 * run is the result's run (not freed with the copy, which is free()d).  The
 * cmd_dv_* functions read a copy (or the session's, cmd_drive_session). */
struct cmd_drive *cmd_drive_copy(const cmd_session *s, const ss_run *run);
size_t cmd_drive_copy_bytes(void);
const struct cmd_drive *cmd_drive_session(const cmd_session *s);
const ss_drive *cmd_dv_desc(const struct cmd_drive *dv);
const ss_drive *cmd_dv_loaded(const struct cmd_drive *dv);
const char *cmd_dv_replay(const struct cmd_drive *dv);
const char *cmd_dv_source(const struct cmd_drive *dv);
int cmd_dv_dser_find(const struct cmd_drive *dv, const char *name, cmd_dser *out);
int cmd_dv_series_at(const struct cmd_drive *dv, int i, cmd_dser *out);
void cmd_dv_series_fill(const struct cmd_drive *dv, const ss_run *r, const char *name,
                        double *out);
/* The copy's run as CSV: the n series named (t first; n = 0: every series). */
int cmd_dv_write_csv(FILE *f, const struct cmd_drive *dv, const char *const *names, int n);
/* 1 when run r is held by a named result of a description (then the
 * session's drive does not free it). */
int cmd_drive_held(const cmd_session *s, const ss_run *r);
/* run T as NAME (after cmd_drive_run): the description's last run kept as
 * NAME; limitcycle ... as NAME: the orbit (taken over, *orb cleared) found
 * on sys, from the last run's end when from_run.  CMD_OK or cmd_fail. */
int cmd_drive_keep_run(cmd_session *s, const char *name, int argc, char **argv);
int cmd_drive_keep_cycle(cmd_session *s, const char *name, const ss_system *sys, ss_orbit *orb,
                         int from_run, int argc, char **argv);
/* The number of series of a copy (t included). */
int cmd_dv_nseries(const struct cmd_drive *dv);
/* The lines save writes for a named result of a description (drive load,
 * settings, the command), or NULL for another result; the count of named
 * results of descriptions. */
const char *cmd_drive_result_replay(const struct cmd_result *r);
int cmd_drive_results_named(const cmd_session *s);
/* Every parameter of d (ELEMENT.KEY, in the order of the file) with its key. */
void cmd_drive_each_param(const ss_drive *d,
                          void (*f)(void *ctx, const char *name, const ss_drive_key *key, double x),
                          void *ctx);
/* export FILE [SERIES...] of NAME on a description (word i is `of`). */
int cmd_drive_export_result(cmd_session *s, int argc, char **argv, int i,
                            const struct cmd_result *r);

#endif
