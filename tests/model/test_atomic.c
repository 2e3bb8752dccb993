/* Files written atomically (ss_atomic_open, src/base/base_atomic.c): the target
 * is complete or untouched, the temporary file is hidden beside it and never
 * left behind, a new file's mode is 0666 less the umask, a replaced file
 * keeps its mode, owner, group and hard links, a file the user may not write
 * is refused as the shell's `>` refuses it (checked as an unprivileged user:
 * the test drops to nobody when it runs as root), a symbolic link is kept and
 * its target replaced, a device is written directly, "-" is standard output,
 * and the messages name the file and the system's reason. */
#include <dirent.h>
#include <grp.h>
#include <sys/wait.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "stickslip/base.h"

static char dir[4096];

static int entries(void) {
  DIR *d = opendir(dir);
  int n = 0;
  struct dirent *e;
  while (d && (e = readdir(d)))
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
  if (d) closedir(d);
  return n;
}

static char *slurp(const char *path) {
  static char buf[256];
  FILE *f = fopen(path, "r");
  if (!f) return NULL;
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  buf[n] = '\0';
  fclose(f);
  return buf;
}

static int write_all(const char *path, const char *text, ss_error *e) {
  ss_atomic a;
  int rc = ss_atomic_open(&a, path, e);
  if (rc) return rc;
  if (write(a.fd, text, strlen(text)) != (ssize_t)strlen(text)) {
    ss_atomic_abort(&a);
    return SS_EIO;
  }
  return ss_atomic_commit(&a, e);
}

int main(void) {
  const char *t = getenv("TMPDIR");
  snprintf(dir, sizeof dir, "%s/ss-atomic-XXXXXX", t && *t ? t : "/tmp");
  CHECK(mkdtemp(dir) != NULL, "mkdtemp: %s", strerror(errno));
  char path[4200], lnk[4200];
  ss_error e = {0, ""};

  /* A new file, then a second version over it: the content is whole. */
  snprintf(path, sizeof path, "%s/a.csv", dir);
  mode_t old = umask(027);
  CHECK(write_all(path, "one\n", &e) == SS_OK, "%s", e.msg);
  CHECK(slurp(path) && strcmp(slurp(path), "one\n") == 0, "content %s", slurp(path));
  struct stat st;
  CHECK(stat(path, &st) == 0 && (st.st_mode & 0777) == 0640, "mode %o under umask 027",
        (unsigned)(st.st_mode & 0777));
  umask(022);
  CHECK(write_all(path, "two\n", &e) == SS_OK, "%s", e.msg);
  CHECK(strcmp(slurp(path), "two\n") == 0, "replaced: %s", slurp(path));
  CHECK(stat(path, &st) == 0 && (st.st_mode & 0777) == 0640,
        "mode %o: a replaced file keeps its mode (0640), the umask 022 is for new files",
        (unsigned)(st.st_mode & 0777));
  umask(old);
  CHECK(entries() == 1, "%d entries: a temporary left behind", entries());

  /* Open: the temporary is hidden beside the target; abort leaves the old file. */
  ss_atomic a;
  CHECK(ss_atomic_open(&a, path, &e) == SS_OK, "%s", e.msg);
  CHECK(strncmp(a.tmp, dir, strlen(dir)) == 0 && strstr(a.tmp, "/.a.csv.") != NULL,
        "temporary %s", a.tmp);
  CHECK(entries() == 2, "the temporary exists while writing");
  CHECK(write(a.fd, "half", 4) == 4, "write");
  ss_atomic_abort(&a);
  ss_atomic_abort(&a); /* twice is harmless */
  CHECK(strcmp(slurp(path), "two\n") == 0 && entries() == 1, "abort kept the old file");

  /* A symbolic link: the target is replaced, the link kept; a dangling link's
   * target is created. */
  snprintf(lnk, sizeof lnk, "%s/link.csv", dir);
  CHECK(symlink("a.csv", lnk) == 0, "symlink");
  CHECK(write_all(lnk, "three\n", &e) == SS_OK, "%s", e.msg);
  CHECK(lstat(lnk, &st) == 0 && S_ISLNK(st.st_mode), "the link was replaced");
  CHECK(strcmp(slurp(path), "three\n") == 0, "through the link: %s", slurp(path));
  snprintf(lnk, sizeof lnk, "%s/dangling.csv", dir);
  CHECK(symlink("new.csv", lnk) == 0, "symlink");
  CHECK(write_all(lnk, "four\n", &e) == SS_OK, "%s", e.msg);
  snprintf(path, sizeof path, "%s/new.csv", dir);
  CHECK(slurp(path) && strcmp(slurp(path), "four\n") == 0, "dangling link's target created");
  CHECK(lstat(lnk, &st) == 0 && S_ISLNK(st.st_mode), "the dangling link was replaced");

  /* A device is written directly: /dev/null takes it, /dev/full reports. */
  CHECK(write_all("/dev/null", "x", &e) == SS_OK, "/dev/null: %s", e.msg);
  CHECK(stat("/dev/null", &st) == 0 && S_ISCHR(st.st_mode), "/dev/null replaced!");
  CHECK(ss_atomic_open(&a, "/dev/full", &e) == SS_OK && a.tmp[0] == '\0', "/dev/full: %s", e.msg);
  ssize_t w = write(a.fd, "x", 1);
  CHECK(w < 0 && errno == ENOSPC, "/dev/full took a byte");
  ss_atomic_abort(&a);

  /* Refusals: a message naming the file and the reason; nothing created. */
  int n0 = entries();
  CHECK(ss_atomic_open(&a, dir, &e) == SS_EIO && strstr(e.msg, "it is a directory"), "dir: %s",
        e.msg);
  snprintf(path, sizeof path, "%s/no/such/x.csv", dir);
  CHECK(ss_atomic_open(&a, path, &e) == SS_EIO && a.err_no == ENOENT, "missing dir: %d", e.code);
  CHECK(strstr(e.msg, path) && strstr(e.msg, "No such file"), "message: %s", e.msg);
  CHECK(ss_atomic_open(&a, "", &e) == SS_EINVAL && strcmp(e.msg, "empty file name") == 0, "%s",
        e.msg);
  CHECK(entries() == n0, "a refusal created a file");

  /* A rename that fails (the target became a non-empty directory): SS_EIO,
   * the temporary removed. */
  snprintf(path, sizeof path, "%s/d.csv", dir);
  CHECK(ss_atomic_open(&a, path, &e) == SS_OK, "%s", e.msg);
  char inner[4300];
  mkdir(path, 0755);
  snprintf(inner, sizeof inner, "%s/f", path);
  fclose(fopen(inner, "w"));
  CHECK(ss_atomic_commit(&a, &e) == SS_EIO && strstr(e.msg, "cannot write") && a.err_no != 0,
        "rename over a directory: %s", e.msg);
  CHECK(entries() == n0 + 1, "the temporary was left behind");
  unlink(inner);
  rmdir(path);

  /* A replaced file keeps its mode: 600 stays 600 (never world-readable),
   * 444 stays 444 when its owner may write it (root, as with `>`). */
  snprintf(path, sizeof path, "%s/a.csv", dir);
  CHECK(chmod(path, 0600) == 0, "chmod");
  CHECK(write_all(path, "private\n", &e) == SS_OK, "%s", e.msg);
  CHECK(stat(path, &st) == 0 && (st.st_mode & 07777) == 0600, "mode-600 file came back %o",
        (unsigned)(st.st_mode & 07777));
  if (geteuid() == 0) {
    CHECK(chmod(path, 0444) == 0, "chmod");
    CHECK(write_all(path, "root\n", &e) == SS_OK, "root writes a 444 file as > does: %s", e.msg);
    CHECK(strcmp(slurp(path), "root\n") == 0 && stat(path, &st) == 0 &&
              (st.st_mode & 07777) == 0444,
          "root's 444 file: %s, mode %o", slurp(path), (unsigned)(st.st_mode & 07777));
    CHECK(chmod(path, 0644) == 0, "chmod");
  }

  /* Hard links are kept: both names show the new content, the same inode. */
  char hard[4200];
  snprintf(hard, sizeof hard, "%s/hard.csv", dir);
  CHECK(link(path, hard) == 0, "link: %s", strerror(errno));
  struct stat before;
  stat(path, &before);
  n0 = entries();
  CHECK(write_all(hard, "linked\n", &e) == SS_OK, "%s", e.msg);
  CHECK(strcmp(slurp(path), "linked\n") == 0, "the other name: %s", slurp(path));
  CHECK(stat(hard, &st) == 0 && st.st_ino == before.st_ino && st.st_nlink == 2,
        "the link was broken: inode %lu (was %lu), %lu links", (unsigned long)st.st_ino,
        (unsigned long)before.st_ino, (unsigned long)st.st_nlink);
  CHECK(write_all(hard, "a longer content than before\n", &e) == SS_OK, "%s", e.msg);
  CHECK(write_all(hard, "short\n", &e) == SS_OK, "%s", e.msg);
  CHECK(strcmp(slurp(path), "short\n") == 0, "in place, cut to the new length: %s", slurp(path));
  CHECK(entries() == n0, "the in-place write left its temporary behind");
  /* an abort leaves both names untouched */
  CHECK(ss_atomic_open(&a, hard, &e) == SS_OK && write(a.fd, "half", 4) == 4, "%s", e.msg);
  ss_atomic_abort(&a);
  CHECK(strcmp(slurp(path), "short\n") == 0 && entries() == n0, "abort of an in-place write");
  unlink(hard);

  /* "-" is standard output, written directly. */
  char outp[4200];
  snprintf(outp, sizeof outp, "%s/stdout.txt", dir);
  fflush(stdout);
  int saved = dup(STDOUT_FILENO);
  FILE *cap = fopen(outp, "w");
  dup2(fileno(cap), STDOUT_FILENO);
  printf("before\n"); /* buffered by stdio: flushed first */
  int rc_dash = write_all("-", "data\n", &e);
  fflush(stdout);
  dup2(saved, STDOUT_FILENO);
  close(saved);
  fclose(cap);
  CHECK(rc_dash == SS_OK, "-: %s", e.msg);
  CHECK(slurp(outp) && strcmp(slurp(outp), "before\ndata\n") == 0, "standard output got %s",
        slurp(outp));
  unlink(outp);

  /* As an unprivileged user (nobody, when the test runs as root): a 444
   * file is refused by name ("Permission denied") and stays as it was; a
   * writable file of another owner in a directory the user may not write is
   * written in place, its owner kept.  In a directory every user can reach. */
  char udir[] = "/tmp/ss-atomic-user-XXXXXX";
  CHECK(mkdtemp(udir) != NULL && chmod(udir, 0755) == 0, "mkdtemp %s", udir);
  char ro[4300], other[4200], own[4200];
  snprintf(own, sizeof own, "%s/own", udir); /* the user's directory: ro.csv could be renamed over */
  CHECK(mkdir(own, 0755) == 0, "mkdir");
  snprintf(ro, sizeof ro, "%s/ro.csv", own);
  snprintf(other, sizeof other, "%s/other.csv", udir);
  FILE *f = fopen(ro, "w");
  fputs("keep\n", f);
  fclose(f);
  f = fopen(other, "w");
  fputs("old\n", f);
  fclose(f);
  uid_t user = geteuid() == 0 ? 65534 : geteuid();
  int skipped = 0;
  if (geteuid() == 0) {
    CHECK(chown(ro, user, 65534) == 0 && chown(own, user, 65534) == 0, "chown");
    CHECK(chmod(other, 0666) == 0, "chmod"); /* root's, in root's directory */
  } else {
    CHECK(chmod(udir, 0555) == 0, "chmod"); /* the user's directory, read-only */
  }
  CHECK(chmod(ro, 0444) == 0, "chmod");
  fflush(NULL);
  pid_t pid = fork();
  if (pid == 0) {
    if (geteuid() == 0 && (setgroups(0, NULL) != 0 || setgid(65534) != 0 || setuid(user) != 0))
      _exit(77);
    int bad = 0;
    ss_error ue = {0, ""};
    ss_atomic ua;
    if (ss_atomic_open(&ua, ro, &ue) != SS_EIO || ua.err_no != EACCES ||
        !strstr(ue.msg, "Permission denied") || !strstr(ue.msg, ro)) {
      fprintf(stderr, "444 file as uid %u: %d %s\n", (unsigned)getuid(), ue.code, ue.msg);
      bad |= 1;
    }
    if (geteuid() != 0 && getuid() != 0) {
      /* the directory is not writable: the file is, and is written in place */
      if (chmod(other, 0666) != 0 && errno != EPERM) bad |= 2;
      if (write_all(other, "new\n", &ue) != SS_OK) {
        fprintf(stderr, "writable file in a read-only directory: %s\n", ue.msg);
        bad |= 4;
      }
    }
    _exit(bad);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 77) {
    skipped = 1;
    fprintf(stderr, "test_atomic: SKIPPED the unprivileged part: cannot become uid %u here\n",
            (unsigned)user);
  } else {
    CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0, "unprivileged checks failed: status %x",
          (unsigned)status);
    CHECK(strcmp(slurp(ro), "keep\n") == 0 && stat(ro, &st) == 0 && (st.st_mode & 07777) == 0444,
          "the refused file changed: %s, mode %o", slurp(ro), (unsigned)(st.st_mode & 07777));
    CHECK(strcmp(slurp(other), "new\n") == 0 && stat(other, &st) == 0 &&
              st.st_uid == (geteuid() == 0 ? 0 : geteuid()),
          "the file in the read-only directory: %s, owner %u", slurp(other), (unsigned)st.st_uid);
  }
  (void)skipped;
  chmod(udir, 0755);
  unlink(ro);
  unlink(other);
  rmdir(own);
  rmdir(udir);

  /* clean up */
  const char *names[] = {"a.csv", "link.csv", "dangling.csv", "new.csv"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
    snprintf(path, sizeof path, "%s/%s", dir, names[i]);
    unlink(path);
  }
  rmdir(dir);
  return check_result("test_atomic");
}
