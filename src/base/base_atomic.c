/* Files written as the shell's `>` would write them, but never half-written
 * (stickslip/base.h): the new content goes to a temporary file beside the
 * target and replaces it only when it is complete.  The one writer of the
 * library (figures, the report) and of the command layer (save, export, the
 * `to FILE` of every analysis, merge).
 *
 * Like `>`: a file the user may not write is refused ("Permission denied",
 * found by opening it for writing, so root writes what root may write, as
 * `>` does), and a file replaced keeps its mode, owner and group and its
 * other names (hard links).  Unlike `>`: a failure leaves the old content.
 *
 * How, and what is guaranteed:
 *  - A new file, or an existing one with one name whose owner and group the
 *    temporary can be given: the temporary (mode 0666 less the umask for a
 *    new file, the old file's mode for an existing one) is synced and renamed
 *    over the target.  A reader sees the old file or the new one, whole; a
 *    crash leaves one of them.
 *  - An existing file with several names (st_nlink > 1), or one whose owner
 *    or group the temporary cannot be given (another user's file the user
 *    may write), or in a directory the user may not write: a rename would
 *    break the links or change the owner, so the file is rewritten in place
 *    as `>` does, but only once the whole new content is in the temporary:
 *    its blocks are reserved first (so a full disk refuses before the file
 *    is touched), then the new content is copied over the old from the
 *    start, the file cut to its length and synced.  A reader that reads
 *    during that copy, or a crash during it, can see a mix of old and new
 *    content; a failure of the copy is reported, and the complete new
 *    content is then kept in the temporary, named in the message. */
#define _GNU_SOURCE
#include "stickslip/base.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

enum { AT_DIRECT = 0, AT_RENAME = 1, AT_INPLACE = 2 };

static int fail(ss_atomic *a, int e, ss_error *err, const char *path) {
  a->err_no = e;
  return ss_error_set(err, SS_EIO, "cannot write '%s': %s", path, strerror(e));
}

/* The target of a symbolic link (a dangling one's relative to the link's
 * directory) into a->path; a->path unchanged when path is no link. */
static void follow_link(ss_atomic *a, const char *path) {
  struct stat lst;
  char real[PATH_MAX];
  if (lstat(path, &lst) != 0 || !S_ISLNK(lst.st_mode)) return;
  ssize_t n;
  if (realpath(path, real)) {
    n = (ssize_t)strlen(real);
  } else if ((n = readlink(path, real, sizeof real - 1)) > 0) {
    real[n] = '\0';
    const char *ls = strrchr(path, '/');
    if (real[0] != '/' && ls) {
      char joined[PATH_MAX];
      int jl = snprintf(joined, sizeof joined, "%.*s%s", (int)(ls - path + 1), path, real);
      if (jl > 0 && (size_t)jl < sizeof real) memcpy(real, joined, (size_t)jl + 1), n = jl;
      else n = -1;
    }
  }
  if (n > 0 && (size_t)n + 16 < sizeof a->tmp) snprintf(a->path, sizeof a->path, "%s", real);
}

/* Creates ".NAME.XXXXXX" beside a->path with mode 0666 (the umask applies,
 * as to any new file: mkstemp would make it 0600), open for reading too (an
 * in-place commit copies from it). */
static int create_tmp(ss_atomic *a) {
  static unsigned long counter;
  const char *slash = strrchr(a->path, '/');
  size_t dl = slash ? (size_t)(slash - a->path + 1) : 0;
  if (strlen(a->path) + 9 >= sizeof a->tmp) {
    errno = ENAMETOOLONG;
    return -1;
  }
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  unsigned long x = (unsigned long)ts.tv_nsec ^ ((unsigned long)getpid() << 16);
  for (int tries = 0; tries < 100; tries++) {
    x = x * 6364136223846793005UL + 1442695040888963407UL + ++counter;
    char sfx[7];
    for (int i = 0; i < 6; i++)
      sfx[i] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"[(x >> (6 * i + 8)) % 62];
    sfx[6] = '\0';
    /* the directory, ".", the name, ".", the suffix (open checked the length) */
    const char *base = a->path + dl;
    size_t bl = strlen(base);
    memcpy(a->tmp, a->path, dl);
    a->tmp[dl] = '.';
    memcpy(a->tmp + dl + 1, base, bl);
    a->tmp[dl + 1 + bl] = '.';
    memcpy(a->tmp + dl + 2 + bl, sfx, sizeof sfx);
    int fd = open(a->tmp, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  errno = EEXIST;
  return -1;
}

/* A temporary file without a name in $TMPDIR (or /tmp), for a file whose
 * directory the user may not write: only an in-place commit uses it. */
static int anonymous_tmp(void) {
  const char *dirs[] = {getenv("TMPDIR"), "/tmp"};
  int fd = -1, e = EACCES;
  for (int i = 0; i < 2 && fd < 0; i++) {
    const char *d = dirs[i];
    if (!d || !*d) continue;
    fd = open(d, O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
    if (fd >= 0) break;
    char t[4096];
    if (snprintf(t, sizeof t, "%s/.stickslip-XXXXXX", d) >= (int)sizeof t) continue;
    fd = mkostemp(t, O_CLOEXEC);
    if (fd >= 0) unlink(t);
    else e = errno;
  }
  if (fd < 0) errno = e;
  return fd;
}

/* The temporary's mode, owner and group those of the file it replaces:
 * 0 when done, -1 when the owner or group cannot be given (then only an
 * in-place commit keeps them). */
static int keep_attributes(ss_atomic *a) {
  struct stat ts;
  if (fstat(a->fd, &ts) != 0) return -1;
  if ((ts.st_uid != a->uid || ts.st_gid != a->gid) && fchown(a->fd, a->uid, a->gid) != 0)
    return -1;
  /* after fchown, which may clear the set-id bits */
  if ((ts.st_mode & 07777) != a->mode || (a->mode & 06000)) return fchmod(a->fd, a->mode) ? -1 : 0;
  return 0;
}

int ss_atomic_open(ss_atomic *a, const char *path, ss_error *err) {
  memset(a, 0, sizeof *a);
  a->fd = -1;
  a->dest_fd = -1;
  if (!path || !*path) return ss_error_set(err, SS_EINVAL, "empty file name");
  if (strlen(path) + 16 >= sizeof a->tmp) return ss_error_set(err, SS_EINVAL, "file name too long");
  snprintf(a->path, sizeof a->path, "%s", path);
  if (strcmp(path, "-") == 0) {
    /* standard output: what was printed before comes first */
    fflush(NULL);
    a->fd = dup(STDOUT_FILENO);
    if (a->fd < 0) return fail(a, errno, err, "standard output");
    snprintf(a->path, sizeof a->path, "standard output");
    a->to_stdout = 1;
    return SS_OK;
  }
  struct stat st;
  if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
    return ss_error_set(err, SS_EIO, "cannot write '%s': it is a directory", path);
  follow_link(a, path);
  int exists = stat(a->path, &st) == 0;
  if (exists && !S_ISREG(st.st_mode)) {
    a->fd = open(a->path, O_WRONLY | O_TRUNC | O_CLOEXEC);
    return a->fd < 0 ? fail(a, errno, err, a->path) : SS_OK;
  }
  if (exists) {
    /* `>` opens it for writing: what that refuses is refused (a read-only
     * file, another user's; root may write them, as with `>`).  Opened
     * without O_TRUNC: nothing changes until commit. */
    a->dest_fd = open(a->path, O_WRONLY | O_CLOEXEC | O_NOCTTY);
    if (a->dest_fd < 0) return fail(a, errno, err, a->path);
    a->exists = 1;
    a->mode = st.st_mode & 07777;
    a->uid = st.st_uid;
    a->gid = st.st_gid;
    a->how = st.st_nlink > 1 ? AT_INPLACE : AT_RENAME;
  } else {
    a->how = AT_RENAME;
  }
  a->fd = create_tmp(a);
  if (a->fd < 0 && exists && (errno == EACCES || errno == EPERM)) {
    /* the directory is not the user's to write, the file is */
    a->tmp[0] = '\0';
    a->fd = anonymous_tmp();
    a->how = AT_INPLACE;
  }
  if (a->fd < 0) {
    int e = errno;
    a->tmp[0] = '\0';
    if (a->dest_fd >= 0) close(a->dest_fd);
    a->dest_fd = -1;
    return fail(a, e, err, a->path);
  }
  /* The temporary has the replaced file's mode, owner and group from the
   * start (a mode-600 file's new content is never readable by others); when
   * they cannot be given, the file is rewritten in place at commit. */
  if (exists && keep_attributes(a) != 0) {
    a->how = AT_INPLACE;
    if (fchmod(a->fd, a->mode & 0700)) { /* the temporary stays private */
    }
  }
  return SS_OK;
}

void ss_atomic_abort(ss_atomic *a) {
  if (a->fd >= 0) close(a->fd);
  a->fd = -1;
  if (a->dest_fd >= 0) close(a->dest_fd);
  a->dest_fd = -1;
  if (a->tmp[0]) unlink(a->tmp);
  a->tmp[0] = '\0';
}

/* Copies the complete temporary over the file, in place, from the start;
 * 0 or an errno; *touched set once the file was changed. */
static int copy_in_place(ss_atomic *a, int *touched) {
  *touched = 0;
  struct stat ts;
  if (fstat(a->fd, &ts) != 0) return errno;
  off_t len = ts.st_size;
  /* reserve the blocks first: a full disk refuses before the file changes */
  if (len > 0 && fallocate(a->dest_fd, FALLOC_FL_KEEP_SIZE, 0, len) != 0 && errno != EOPNOTSUPP &&
      errno != ENOSYS && errno != EINVAL)
    return errno;
  char buf[1 << 16];
  for (off_t off = 0; off < len;) {
    ssize_t k = pread(a->fd, buf, sizeof buf, off);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return k < 0 ? errno : EIO;
    for (ssize_t w = 0; w < k;) {
      ssize_t m = pwrite(a->dest_fd, buf + w, (size_t)(k - w), off + w);
      if (m < 0 && errno == EINTR) continue;
      if (m <= 0) return m < 0 ? errno : EIO;
      *touched = 1;
      w += m;
    }
    off += k;
  }
  *touched = 1;
  if (ftruncate(a->dest_fd, len) != 0) return errno;
  if (fsync(a->dest_fd) != 0 && errno != EINVAL && errno != EROFS) return errno;
  return 0;
}

int ss_atomic_commit(ss_atomic *a, ss_error *err) {
  int e = 0;
  if (a->fd < 0 && !a->tmp[0]) return SS_OK; /* already committed or aborted */
  if (a->to_stdout || (!a->tmp[0] && a->how == AT_DIRECT)) {
    /* standard output or a device: written directly */
    if (a->fd >= 0 && close(a->fd) != 0) e = errno;
    a->fd = -1;
    return e && e != EINVAL ? fail(a, e, err, a->path) : SS_OK;
  }
  if (a->how == AT_INPLACE) {
    int touched = 0;
    e = copy_in_place(a, &touched);
    if (e && touched) {
      /* the file is incomplete: say so, and keep the whole new content */
      a->err_no = e;
      if (a->tmp[0])
        ss_error_set(err, SS_EIO, "cannot write '%s': %s; it may be incomplete, its new content "
                     "is in '%s'", a->path, strerror(e), a->tmp);
      else
        ss_error_set(err, SS_EIO, "cannot write '%s': %s; it may be incomplete", a->path,
                     strerror(e));
      close(a->fd), close(a->dest_fd);
      a->fd = a->dest_fd = -1;
      a->tmp[0] = '\0';
      return SS_EIO;
    }
    if (!e && close(a->dest_fd) != 0) e = errno;
    a->dest_fd = -1;
    if (e) {
      ss_atomic_abort(a);
      return fail(a, e, err, a->path);
    }
    ss_atomic_abort(a); /* the temporary is no longer needed */
    return SS_OK;
  }
  /* on disk before the rename: a crash leaves the old file or the new one */
  if (fsync(a->fd) != 0 && errno != EINVAL && errno != EROFS) e = errno;
  if (close(a->fd) != 0 && !e) e = errno;
  a->fd = -1;
  if (!e && rename(a->tmp, a->path) != 0) e = errno;
  if (e) {
    ss_atomic_abort(a);
    return fail(a, e, err, a->path);
  }
  a->tmp[0] = '\0';
  if (a->dest_fd >= 0) close(a->dest_fd);
  a->dest_fd = -1;
  return SS_OK;
}
