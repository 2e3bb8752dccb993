/* stickslip: the files of a sweep or stability map (part of the io library,
 * src/io/sweepfile*.c): the CSV and JSON that `sweep ... to FILE` and `merge`
 * write, the shard read back from that JSON, and the shards of one grid
 * joined into the whole grid.
 *
 * The JSON carries everything a merge needs to check that shards belong
 * together and to rebuild the grid (the command, the build, every parameter,
 * the grid, the tracking, the boundary search, the shard K/N and the points);
 * ss_sweep_shard_point reads back every field ss_sweep_write_json writes of a
 * point, so that the whole grid merged from its shards writes the same files
 * byte for byte as the unsharded sweep.  A change of a writer here is a
 * change of the file format.
 *
 * Nothing here prints: errors come back in an ss_error whose message names
 * the file and the value that is wrong.  Files are written to a FILE the
 * caller opened (and commits atomically); the writers return SS_OK, or SS_EIO
 * when the stream has its error flag set (errno says why). */
#ifndef STICKSLIP_SWEEPFILE_H
#define STICKSLIP_SWEEPFILE_H

#include <stddef.h>
#include <stdio.h>

#include "stickslip/analysis.h"
#include "stickslip/attractor.h"
#include "stickslip/io.h"

/* ---- Names in the files (src/io/io_sweepfile.c) ------------------------------------ */

/* SS_EQ_*: "forward", "backward", "stuck"; "?" for another value. */
const char *ss_eq_kind_name(int kind);
/* SS_BRANCH_*: "stuck", "flat", "ascending", "descending"; "?" for another value. */
const char *ss_eq_branch_name(int branch);
/* The inverses: the SS_EQ_* / SS_BRANCH_* of a name, -1 for an unknown one. */
int ss_eq_kind_of(const char *name);
int ss_eq_branch_of(const char *name);
/* SS_TRACK_*: "largest", "least", "most" (the words of sweep's track). */
extern const char *const ss_sweep_track_names[4]; /* NULL-terminated */

/* A point's verdict: "not computed", "failed" (its equilibrium search),
 * "no state", or "stable" when any of its states is stable (the drive can
 * rest there, whichever state is tracked), else "centre" when one is a
 * centre (ss_sweep_eq_centre), else "unstable". */
const char *ss_sweep_verdict(const ss_sweep_point *pt);
/* A state of a sweep on the imaginary axis: not stable, its largest real
 * part zero within SS_CENTRE_REL (steady.h) of that eigenvalue's modulus
 * and its frequency not zero (an undamped oscillation, ss_verdict_of's
 * centre, judged on the one eigenvalue a sweep keeps). */
int ss_sweep_eq_centre(const ss_sweep_eq *q);

/* ---- The rows of a sweep (src/io/io_sweepfile.c) ----------------------------------
 * One field table (stickslip/io.h) gives the CSV columns and the terminal
 * table's: names and units from the spec, the transient's columns when it has
 * one.  Its records are ss_sweep_row. */

/* Point i of a result seen as a row: its grid values are known even when it
 * was not computed (the library leaves such points zeroed).  Borrows sp and
 * the point. */
typedef struct ss_sweep_row {
  const ss_sweep_spec *sp;
  const ss_sweep_point *pt;
  size_t gi;             /* global grid index, r->first + i */
  int i1, i2;            /* grid indices */
  double x1, x2;         /* parameter values (x2 = 0 for a 1-D sweep) */
  const ss_sweep_eq *q;  /* the tracked state, NULL when none or not computed */
} ss_sweep_row;

/* Row i (0 .. r->count-1) of r computed with sp. */
ss_sweep_row ss_sweep_row_at(const ss_sweep_spec *sp, const ss_sweep_result *r, size_t i);

typedef struct ss_sweep_table {
  ss_emit_field F[64];
  size_t n;
  char names[3 * SS_SWEEP_MAX_SERIES][48]; /* the series' column names F points into */
  char peaks_name[48], peaks_label[48];    /* the peaks' (an orbit diagram's) */
} ss_sweep_table;

/* The fields of a sweep's rows for sp: SS_EMIT_CSV ones are the CSV columns,
 * SS_EMIT_TERM ones the terminal table's (T holds names F points to: keep T
 * in place while F is used; sp's parameter and series infos must outlive it). */
void ss_sweep_table_init(ss_sweep_table *T, const ss_sweep_spec *sp);

/* ---- Writing (src/io/io_sweepfile.c, io_sweepfile_json.c) ----------------------------- */

/* What a sweep's file holds beyond the spec and the result.  Borrowed. */
typedef struct ss_sweep_file {
  const ss_sweep_spec *sp;
  const ss_sweep_result *r;
  const char *command;   /* the command without shard, threads and to (NULL: "") */
  const char *build;     /* the build's identity that merge compares (NULL: "") */
  int boundaries_done;   /* 0: "boundaries" and "folds" are null, bound_tol NaN */
  double bound_tol;      /* the boundary search's tolerance, in p1's unit */
  const ss_boundary *b;  /* nb boundaries, in grid order */
  int nb;
  const ss_fold *f;      /* nf folds, in grid order */
  int nf;
} ss_sweep_file;

/* The CSV: a header with units ("M0 [Nm]") for shard 1 (sp->shard_k == 0)
 * only, so that the CSV parts of shards join with cat; then a row a point of
 * r (points not computed keep their grid values, done 0).  An orbit
 * diagram's maxima (sp->peaks) in peaks_returns columns S_peak1 .. after the
 * table's, empty beyond a point's own. */
int ss_sweep_write_csv(FILE *f, const ss_sweep_file *x);
/* The JSON: the metadata merge checks (command, build, params, track,
 * boundary_tol, param1, param2, total, first, count, done, partial, shard,
 * transient), the points with their states (and transient), the boundaries
 * and the folds. */
int ss_sweep_write_json(FILE *f, const ss_sweep_file *x);

/* Every parameter of base as the JSON member "params" (after a ",\n  "): an
 * enum's by its choice's name.  The sweep's and the basin's files. */
void ss_sweep_json_params(FILE *f, const ss_params *base);
/* "NAME = X against Y": the first parameter of "params" a that differs in b. */
void ss_sweep_params_diff(const ss_json *a, const ss_json *b, char *buf, size_t size);

/* ---- A shard read back (src/io/io_sweepfile_shard.c) ------------------------------ */

typedef struct ss_sweep_shard {
  const char *path;    /* borrowed: the name given */
  ss_json doc;         /* the whole file (owned; ss_sweep_shard_free) */
  const char *command; /* doc's "command", "build" (owned by doc) */
  const char *build;
  int k, n;            /* 1-based part K of N */
  size_t total, first, count;
} ss_sweep_shard;

/* Reads the JSON of a shard (sh cleared, sh->path = path, sh->doc parsed;
 * nothing else filled in): SS_EINVAL for a CSV file (csv_note follows the
 * advice) or text that is not JSON (expected the JSON of a `what`), the
 * read's error for a file that cannot be read. */
int ss_sweep_shard_read(const char *path, const char *what, const char *csv_note,
                        ss_sweep_shard *sh, ss_error *err);
/* Reads path as the JSON of a sweep (sweep ... to FILE.json) and checks that
 * its shard K/N fits its grid.  SS_OK; SS_EIO when it cannot be read;
 * SS_EINVAL for a CSV file, a file that is no JSON, or not a sweep's, or of
 * an older version (no command, build or parameters), or a shard that does
 * not fit the grid; nothing to free then. */
int ss_sweep_shard_load(const char *path, ss_sweep_shard *sh, ss_error *err);
void ss_sweep_shard_free(ss_sweep_shard *sh);
/* Shard b against a in what every kind of shard records (the sweep's and the
 * basin's): the command, the build and "params"; SS_OK, or SS_EINVAL naming
 * what differs. */
int ss_sweep_shard_same_origin(const ss_sweep_shard *a, const ss_sweep_shard *b, ss_error *err);
/* Shard b against a (the first one): the same command, build, parameters
 * (the message names the first that differs), grid, transient, track,
 * boundary tolerance and number of shards.  SS_OK or SS_EINVAL. */
int ss_sweep_shard_same(const ss_sweep_shard *a, const ss_sweep_shard *b, ss_error *err);
/* The spec of the whole grid from a shard's metadata (threads, shard and the
 * callbacks as ss_sweep_spec_default leaves them).  SS_OK or SS_EINVAL (an
 * unknown parameter or series, a grid that is not readable or has another
 * number of points than total). */
int ss_sweep_shard_spec(const ss_sweep_shard *sh, ss_sweep_spec *sp, ss_error *err);
/* Point gi of the grid of sp from its JSON o, into *pt zeroed and filled as
 * the sweep fills it (a message longer than pt->msg shortened the same way,
 * the whole in pt->msg_full, malloc'd).  SS_OK, SS_EINVAL (o is not point gi,
 * or a member is missing or unknown), SS_ENOMEM. */
int ss_sweep_shard_point(const ss_sweep_shard *sh, const ss_sweep_spec *sp, const ss_json *o,
                         size_t gi, ss_sweep_point *pt, ss_error *err);
/* 1 when the shard was interrupted (partial, or fewer points done than it has). */
int ss_sweep_shard_incomplete(const ss_sweep_shard *sh);
/* Every parameter of sh's "params" set into p (the others left as they
 * are); SS_EINVAL naming the file and an unknown parameter (note follows
 * its name) or a value out of range. */
int ss_sweep_shard_params(const ss_sweep_shard *sh, ss_params *p, const char *note,
                          ss_error *err);
/* A parameter's value in a shard's "params" (a number, or an enum's choice
 * name); NaN when it is neither. */
double ss_sweep_param_value(const ss_param_info *pi, const ss_json *v);
/* The name shard j's file would have beside sh's: the number K (sh->k) in the
 * base name replaced by j ("parts/p-2.json" -> "parts/p-4.json", the last K
 * standing alone); NULL when K is not in the name or memory ran out (else
 * malloc'd). */
char *ss_sweep_shard_sibling(const ss_sweep_shard *sh, int j);

/* ---- The shards joined into the whole grid (src/io/io_sweepfile_merge.c) ---------- */

typedef struct ss_sweep_merge {
  ss_sweep_shard *sh;    /* the shards added, nsh of cap (owned) */
  int nsh, cap;
  ss_sweep_shard **by_k; /* N entries: shard K at K-1, NULL when not added (owned) */
  int N;                 /* the number of shards of the grid (the first's) */
  ss_sweep_spec sp;      /* the whole grid's (the first's metadata) */
  ss_sweep_result r;     /* the whole grid, filled from the complete shards (owned) */
  int named;             /* after an error of ss_sweep_merge_add: 1 when it is of
                            the file itself (readable, a sweep, fits the others),
                            0 when of the data inside or of memory */
} ss_sweep_merge;

/* Ready for up to cap shards.  SS_OK or SS_ENOMEM (m is freed). */
int ss_sweep_merge_init(ss_sweep_merge *m, int cap, ss_error *err);
/* Reads the shard at path (borrowed until ss_sweep_merge_free), checks it
 * against the first one added and, when it is complete, fills its points
 * into the grid (their JSON freed then: one shard's points are held at a
 * time).  SS_OK; SS_EINVAL for a shard that does not belong (message naming
 * the file and the value), a shard given twice, too many shards; SS_EIO,
 * SS_ENOMEM. */
int ss_sweep_merge_add(ss_sweep_merge *m, const char *path, ss_error *err);
/* Shard k (0-based) of the grid: 0 present and complete, 1 missing, 2
 * incomplete (interrupted). */
int ss_sweep_merge_lacks(const ss_sweep_merge *m, int k);
/* The boundaries and folds over the whole grid as the unsharded sweep
 * searches them (when the shards' boundary_tol is a tolerance: *tol it, else
 * NaN and nothing searched), into t (ss_sweep_found_free).  Call when a shard
 * was added and none is lacking.  The status of ss_sweep_find_transitions. */
int ss_sweep_merge_transitions(const ss_sweep_merge *m, double *tol, ss_sweep_found *t,
                               ss_error *err);
void ss_sweep_merge_free(ss_sweep_merge *m);

/* ---- The shards of a basin joined (src/io/io_basinfile.c) ---------------------------
 * basin ... shard K/N to FILE.json writes, besides the grid and its points'
 * attractors, the command (without shard, threads, points and to), the build
 * and every parameter (ss_fmt_write_basin with command and build).  The merge
 * checks each shard against the first (the same command, build, parameters,
 * grid, base state and number of shards: the message names what differs),
 * fills each point's attractor into the whole grid and leaves the categories
 * to ss_basin_categorise (the analysis library), so that the merged grid
 * writes the same files as the unsharded basin. */
typedef struct ss_basin_merge {
  ss_sweep_shard *sh; /* the shards read, in the order given (owned) */
  int nsh, cap;
  int N;              /* the number of shards of the grid (the first's) */
  int *by_k;          /* by_k[k]: index in sh of shard k+1, -1 none (owned) */
  int *partial;       /* per sh: 1 when it was interrupted (owned) */
  ss_basin_spec sp;   /* the whole grid's (shard 1 of 1; att's transient) */
  ss_basin_result r;  /* the whole grid: the points of the shards read (owned) */
  int named;          /* 1 when the last error is of the file being added */
} ss_basin_merge;

/* 1 when path holds a JSON object whose "kind" is "basin" (a basin's file). */
int ss_basin_file_is(const char *path);
int ss_basin_merge_init(ss_basin_merge *m, int cap, ss_error *err);
/* Reads path as a basin's shard, checks it against the first, fills its
 * points.  SS_OK; SS_EIO, SS_EINVAL (named: the file and what is wrong). */
int ss_basin_merge_add(ss_basin_merge *m, const char *path, ss_error *err);
/* 0 when shard k (0-based) is there and complete, 1 missing, 2 interrupted. */
int ss_basin_merge_lacks(const ss_basin_merge *m, int k);
void ss_basin_merge_free(ss_basin_merge *m);

#endif
