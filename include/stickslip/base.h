/* stickslip: common definitions shared by every library layer.
 *
 * Ownership rule for the whole library: a function that returns a pointer
 * documents who owns it; objects created by ss_*_new / ss_simulate are owned
 * by the caller and released with the matching ss_*_free.  Library functions
 * never print: they return a status and fill an ss_error. */
#ifndef STICKSLIP_COMMON_H
#define STICKSLIP_COMMON_H

#include <stddef.h>

#define SS_VERSION "0.1.0"

/* Status codes returned by library functions. */
enum {
  SS_OK = 0,
  SS_EINVAL = 1,   /* a value out of range, malformed or inconsistent */
  SS_ENOMEM = 2,   /* allocation failed */
  SS_ESOLVER = 3,  /* the integrator failed (time and reason in the message) */
  SS_ECHATTER = 4, /* too many mode switches in too short a time */
  SS_EINTR = 5,    /* interrupted by the caller's stop flag; result partial */
  SS_EIO = 6,      /* a file could not be read or written */
  SS_ELIMIT = 7,   /* a size limit would be exceeded */
  SS_ENOTFOUND = 8 /* nothing of the kind exists (no root, no cycle, ...) */
};

/* An error travels as a value: a code and a sentence that names the bad
 * value and what would have been accepted. */
typedef struct ss_error {
  int code;
  char msg[512];
} ss_error;

/* Fills err (if not NULL) with code and a printf-style message; returns code. */
int ss_error_set(ss_error *err, int code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Parses a whole string as a finite double (no trailing junk, no empty
 * string, no hex, no nan/inf, no overflow).  Returns SS_OK or SS_EINVAL with a
 * message naming the text. */
int ss_parse_double(const char *text, double *out, ss_error *err);

/* Formats a double with the shortest %.*g that reads back to the same value
 * (round trip).  buf must hold at least 32 bytes. Returns buf. */
char *ss_format_double(double x, char *buf, size_t size);

/* ---- Files written atomically ----------------------------------------------
 * A file is written as the shell's `>` would write it, but never half-written
 * (src/base/base_atomic.c says exactly what is guaranteed):
 *  - a file the user may not write is refused, as `>` refuses it
 *    ("cannot write 'a.csv': Permission denied"; root writes what root may);
 *  - a new file gets mode 0666 less the umask; a file replaced keeps its mode,
 *    owner and group and its other names (hard links);
 *  - the content goes to a temporary file beside it (".NAME.XXXXXX"), flushed
 *    to disk (fsync), which replaces the target on commit: renamed over it,
 *    or, where a rename would break links or change the owner (st_nlink > 1,
 *    another user's file, a directory the user may not write), copied over it
 *    in place only once complete.  The target is complete or untouched.
 * Through a symbolic link the link's target is replaced (a dangling link's
 * target is created) and the link kept.  A device or a FIFO (/dev/null,
 * /dev/full) cannot be replaced: it is opened and written directly, and a
 * failed write is still reported.  "-" is standard output, written directly
 * (what stdio buffered is flushed first).  Messages name the file and the
 * system's reason ("cannot write 'a.csv': No space left on device"); err_no
 * keeps the errno of the failure (0 for none, or for a failure that has none,
 * such as a directory given as the file). */
typedef struct ss_atomic {
  char path[4096]; /* the file written (a symbolic link's target) */
  char tmp[4096];  /* the temporary file; "" when writing the file directly */
  int fd;          /* open for writing; -1 when closed */
  int err_no;      /* errno of the last failure, 0 for none */
  /* private to base_atomic.c */
  int dest_fd;     /* the file replaced, open for writing (an in-place commit) */
  int how;         /* direct, rename or in place */
  int exists, to_stdout;
  unsigned mode;   /* the replaced file's permission bits, owner and group */
  unsigned uid, gid;
} ss_atomic;

/* Opens the temporary file (or the device) for path; write to a->fd.
 * SS_OK, or SS_EINVAL (an empty or too long name) or SS_EIO (a directory, a
 * failure of the system) with nothing created. */
int ss_atomic_open(ss_atomic *a, const char *path, ss_error *err);
/* Flushes and closes a->fd and renames the temporary file over the target;
 * on any failure removes it and returns SS_EIO. */
int ss_atomic_commit(ss_atomic *a, ss_error *err);
/* Closes a->fd (if open) and removes the temporary file: the target stays as
 * it was.  Safe to call twice, and after a failed open or commit. */
void ss_atomic_abort(ss_atomic *a);

/* A growing string (messages, labels, titles, captions: none is cut). */
typedef struct ss_sbuf {
  char *b; /* NUL-terminated once anything was written; owned */
  size_t len, cap;
} ss_sbuf;

#define SS_SBUF_INIT {NULL, 0, 0}

/* Appends formatted text (on running out of memory the text stays as it was). */
__attribute__((format(printf, 2, 3))) void ss_sb_printf(ss_sbuf *sb, const char *fmt, ...);
/* Appends text with & < > escaped for pango markup. */
void ss_sb_escape(ss_sbuf *sb, const char *t);
/* The text so far ("" when empty). */
const char *ss_sb_str(const ss_sbuf *sb);
/* Empties it (keeps the memory). */
void ss_sb_clear(ss_sbuf *sb);
void ss_sb_free(ss_sbuf *sb);
/* The text as a string of its own (the caller frees it); NULL without memory.
 * Empties sb. */
char *ss_sb_take(ss_sbuf *sb);

#endif
