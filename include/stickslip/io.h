/* stickslip: input and output of files, a layer of its own (src/io, the
 * library stickslip-io; this header needs the model's ss_error and atomic
 * writer only, the files of results, sweepfile.h and resultfile.h, the analysis).
 * A JSON reader into a tree with look-ups, the emitter of result field
 * tables (CSV and JSON from one table), and a writer of Markdown and HTML at
 * once (the report's document).  Nothing here prints to the terminal: errors
 * come back in an ss_error (base.h). */
#ifndef STICKSLIP_IO_H
#define STICKSLIP_IO_H

#include <limits.h>
#include <stddef.h>
#include <stdio.h>

#include "stickslip/base.h"

/* ---- JSON, read (src/io/io_json.c) ---------------------------------------------- */

enum { SS_JSON_NULL, SS_JSON_BOOL, SS_JSON_NUM, SS_JSON_STR, SS_JSON_ARR, SS_JSON_OBJ };

typedef struct ss_json {
  int t;                /* SS_JSON_* */
  double num;           /* SS_JSON_NUM, SS_JSON_BOOL (0/1) */
  char *str;            /* SS_JSON_STR (owned) */
  size_t n;             /* SS_JSON_ARR, SS_JSON_OBJ: items */
  struct ss_json *items; /* owned */
  char **keys;          /* SS_JSON_OBJ: owned */
} ss_json;

/* Parses text[0 .. len) (text[len] == '\0') as one JSON value with nothing
 * but white space after it: SS_OK, or SS_EINVAL with *out freed and the
 * message "line N: what" (\u escapes: ASCII only; nesting: 32 levels). */
int ss_json_parse(const char *text, size_t len, ss_json *out, ss_error *err);
void ss_json_free(ss_json *v);
/* The member key of object o; NULL when o is no object or has none. */
const ss_json *ss_json_get(const ss_json *o, const char *key);
/* Deep equality (numbers bit for bit, NaN = null stays null); two NULLs are equal. */
int ss_json_equal(const ss_json *a, const ss_json *b);
/* The JSON text of a small value, for messages ("(none)" for NULL). */
void ss_json_text(const ss_json *v, char *buf, size_t size);
/* The number (null: NaN; true/false: 1/0) of member key: 0, or -1 when absent
 * or not a number. */
int ss_json_num_of(const ss_json *o, const char *key, double *x);
/* The number of member key, NaN when absent; whether member key is true. */
double ss_json_num(const ss_json *o, const char *key);
int ss_json_bool(const ss_json *o, const char *key);

/* The whole of a regular file, '\0'-terminated, *len its length; NULL with
 * err (SS_EIO or SS_ENOMEM, the message the reason alone: "it is a
 * directory") set.  A FIFO, a device or a directory is refused before
 * anything is read: /dev/zero would never end. */
char *ss_read_file(const char *path, size_t *len, ss_error *err);

/* ---- CSV tables of numbers, read (src/io/io_csv.c) ----------------------------------
 * A header line of column names, each optionally with its unit in brackets
 * ("s [mm/s], tau [-], sigma"), then rows of numbers separated by commas;
 * blank lines and lines starting with '#' are skipped.  Every cell must be a
 * number: errors name "FILE:LINE:" and the cell ("'0.3x' in column tau is not
 * a number", "3 cells where the header names 2", "column sigma is empty").
 * Measurements for `fit` and `plot data`. */
typedef struct ss_csv {
  int ncols;
  size_t nrows;
  char **name;  /* ncols owned strings */
  char **unit;  /* ncols owned strings, "" where none was given */
  double *v;    /* nrows x ncols, row-major, owned */
  int *line;    /* the file's line of each row, owned */
} ss_csv;

/* Parses text; on failure *t is empty (ss_csv_free-able) and err says why. */
int ss_csv_parse(ss_csv *t, const char *text, const char *file, ss_error *err);
/* The column of that name (exact), or -1. */
int ss_csv_column(const ss_csv *t, const char *name);
void ss_csv_free(ss_csv *t);

/* ---- Numbers and strings in files (src/io/io_emit.c) ------------------------------ */

/* Numbers: round-trip text (ss_format_double), null (JSON) or NaN, Inf, -Inf
 * (CSV) when not finite; strings quoted as each format wants. */
void ss_json_write_num(FILE *f, double x);
void ss_json_write_str(FILE *f, const char *t);
void ss_csv_write_num(FILE *f, double x);
void ss_csv_write_str(FILE *f, const char *t);

/* Numbers for a terminal table.  Fixed decimals with trailing zeros (and a
 * bare point) removed; NaN as "-". */
char *ss_emit_dec(double x, int dec, char *buf, size_t size);
/* Fixed decimals, zeros kept (aligned columns); NaN as "-", no "-0.000". */
char *ss_emit_fix(double x, int dec, char *buf, size_t size);
/* Significant digits; NaN as "-". */
char *ss_emit_sig(double x, int sig, char *buf, size_t size);
/* A value in a unit (J, Nm, N, rad/s, m/s, s, other), with decimals suited to it. */
char *ss_emit_unit(double x, const char *unit, char *buf, size_t size);

/* ---- Field tables (src/io/io_emit.c) ----------------------------------------------
 * A result is a table of fields (name, unit, how the value is written, where
 * it is found); the same table writes the CSV header and rows, the JSON
 * members and the cells of a terminal table.  CSV numbers are
 * ss_csv_write_num, strings ss_csv_write_str, ints and bools %ld; JSON
 * numbers ss_json_write_num, strings ss_json_write_str, ints %ld and bools
 * true/false. */

enum { SS_EMIT_NUM, SS_EMIT_INT, SS_EMIT_BOOL, SS_EMIT_STR }; /* the value's kind */
enum { SS_EMIT_CSV = 1, SS_EMIT_JSON = 2, SS_EMIT_TERM = 4, SS_EMIT_ALL = 7 }; /* where written */

typedef struct ss_emit_val {
  int kind;        /* SS_EMIT_* */
  double num;      /* SS_EMIT_NUM */
  long i;          /* SS_EMIT_INT, SS_EMIT_BOOL */
  const char *str; /* SS_EMIT_STR: the text, or NULL when it is in text */
  char text[192];  /* SS_EMIT_STR made by ss_emit_text */
} ss_emit_val;

ss_emit_val ss_emit_num(double x);
ss_emit_val ss_emit_int(long i);
ss_emit_val ss_emit_bool(int b);
ss_emit_val ss_emit_str(const char *s);
/* A string formatted into the value itself. */
ss_emit_val ss_emit_text(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* The text of an SS_EMIT_STR value. */
const char *ss_emit_val_str(const ss_emit_val *v);

typedef struct ss_emit_field {
  const char *name; /* JSON key and CSV column */
  const char *unit; /* "" or NULL: none; CSV heads it "name [unit]", the terminal "[unit]" */
  int kind;         /* SS_EMIT_NUM: a double, _INT / _BOOL: an int, _STR: const char * */
  size_t off;       /* where the value lies in the record, when get is NULL */
  /* the value of the record (ctx: what the caller passes with it, arg: below) */
  ss_emit_val (*get)(const void *rec, const void *ctx, int arg);
  int arg;
  int where;         /* SS_EMIT_CSV | SS_EMIT_JSON | SS_EMIT_TERM; 0 means SS_EMIT_ALL */
  const char *label; /* the terminal column's heading (NULL: name) */
  char fmt;          /* terminal: 'd' ss_emit_dec, 'f' ss_emit_fix, 'g' ss_emit_sig, 'u'
                        ss_emit_unit, 0: strings and ints as they are ('r': a string,
                        right-aligned) */
  int dec;           /* decimals or significant digits of fmt */
} ss_emit_field;

/* A double member of the record, for the files only (JSON and CSV). */
#define SS_EMIT_F(name, unit, type, member) \
  {name, unit, SS_EMIT_NUM, offsetof(type, member), NULL, 0, SS_EMIT_CSV | SS_EMIT_JSON, NULL, 0, 0}
/* A value computed by get(rec, ctx, arg), written where `where` says. */
#define SS_EMIT_G(name, unit, kind, get, arg, where) \
  {name, unit, kind, 0, get, arg, where, NULL, 0, 0}

/* The value of field fl for record rec. */
ss_emit_val ss_emit_value(const ss_emit_field *fl, const void *rec, const void *ctx);
/* Whether fl is written to `where` (an SS_EMIT_CSV, _JSON or _TERM). */
int ss_emit_in(const ss_emit_field *fl, int where);

/* CSV: the column names of the fields written to CSV, comma separated (the
 * first without a comma when first is 1, else each after a comma). */
void ss_emit_csv_header(FILE *f, const ss_emit_field *F, size_t n, int first);
/* CSV: the values of one record, comma separated as the header. */
void ss_emit_csv_row(FILE *f, const ss_emit_field *F, size_t n, const void *rec,
                     const void *ctx, int first);
/* JSON: "name": value of each field written to JSON, each after sep (the
 * first without it when first is 1). */
void ss_emit_json(FILE *f, const ss_emit_field *F, size_t n, const void *rec, const void *ctx,
                  const char *sep, int first);
/* JSON: {"a": .., "b": ..} with ", " between the members. */
void ss_emit_json_obj(FILE *f, const ss_emit_field *F, size_t n, const void *rec,
                      const void *ctx);
/* The terminal cell of one field, by its fmt and dec (in buf, or the string itself). */
const char *ss_emit_cell(const ss_emit_field *fl, const void *rec, const void *ctx, char *buf,
                         size_t size);

/* ---- A document in Markdown and HTML at once (src/io/io_doc.c) --------------------
 * Text may hold the pango/HTML tags <sub> and <sup>: kept in the HTML
 * (where &, <, > are escaped), dropped in the Markdown (where | is escaped). */

typedef struct ss_doc {
  FILE *md, *html;
  char dir[PATH_MAX]; /* directory of the Markdown file, for relative figure links */
  ss_error err;       /* err.code != SS_OK once a figure could not be read or written */
} ss_doc;

/* Starts a document written to md and html; md_path is the Markdown file's
 * name (its directory resolves the figures' links). */
void ss_doc_init(ss_doc *d, FILE *md, FILE *html, const char *md_path);
/* A heading of level 1..6. */
void ss_doc_h(ss_doc *d, int level, const char *text);
/* A paragraph (at most 4095 bytes after formatting). */
void ss_doc_p(ss_doc *d, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* A table row of n cells (NULL: empty); head starts the table. */
void ss_doc_row(ss_doc *d, int n, const char *const *cells, int head);
/* ss_doc_row with the cells (at most 16) as arguments: ss_doc_rowv(d, head, n, "a", "b", ...). */
void ss_doc_rowv(ss_doc *d, int head, int n, ...);
void ss_doc_table_end(ss_doc *d);
/* Figure num with its caption.  PNG and SVG figures are embedded in the
 * HTML (base64 data URLs) and linked from the Markdown; a PDF figure is shown
 * through preview (a PNG of the same drawing, written beside the document as
 * BASE-figureN.png, atomically) when preview is not NULL, and linked.  A
 * missing figure is a paragraph saying so; a figure that cannot be read or
 * whose preview cannot be written sets d->err. */
void ss_doc_figure(ss_doc *d, int num, const char *path, const char *caption,
                   const unsigned char *preview, size_t preview_len, const char *base);

#endif
