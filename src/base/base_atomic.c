/* Files written atomically: a temporary file beside the target, renamed over
 * it (stickslip/base.h).  The one writer of the library (figures) and of
 * the command layer (save, export, CSV and JSON results, the report). */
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
 * as to any new file: mkstemp would make it 0600). */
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
    int fd = open(a->tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  errno = EEXIST;
  return -1;
}

int ss_atomic_open(ss_atomic *a, const char *path, ss_error *err) {
  memset(a, 0, sizeof *a);
  a->fd = -1;
  if (!path || !*path) return ss_error_set(err, SS_EINVAL, "empty file name");
  if (strlen(path) + 16 >= sizeof a->tmp) return ss_error_set(err, SS_EINVAL, "file name too long");
  snprintf(a->path, sizeof a->path, "%s", path);
  struct stat st;
  if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
    return ss_error_set(err, SS_EIO, "cannot write '%s': it is a directory", path);
  follow_link(a, path);
  if (stat(a->path, &st) == 0 && !S_ISREG(st.st_mode)) {
    a->fd = open(a->path, O_WRONLY | O_TRUNC | O_CLOEXEC);
    return a->fd < 0 ? fail(a, errno, err, a->path) : SS_OK;
  }
  a->fd = create_tmp(a);
  if (a->fd < 0) {
    int e = errno;
    a->tmp[0] = '\0';
    return fail(a, e, err, a->path);
  }
  return SS_OK;
}

void ss_atomic_abort(ss_atomic *a) {
  if (a->fd >= 0) close(a->fd);
  a->fd = -1;
  if (a->tmp[0]) unlink(a->tmp);
  a->tmp[0] = '\0';
}

int ss_atomic_commit(ss_atomic *a, ss_error *err) {
  int e = 0;
  if (a->fd >= 0) {
    /* on disk before the rename: a crash leaves the old file or the new one */
    if (a->tmp[0] && fsync(a->fd) != 0 && errno != EINVAL && errno != EROFS) e = errno;
    if (close(a->fd) != 0 && !e) e = errno;
    a->fd = -1;
  }
  if (!e && a->tmp[0] && rename(a->tmp, a->path) != 0) e = errno;
  if (e) {
    ss_atomic_abort(a);
    return fail(a, e, err, a->path);
  }
  a->tmp[0] = '\0';
  return SS_OK;
}
