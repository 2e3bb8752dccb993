/* Files written atomically (ss_atomic_open, src/base/base_atomic.c): the target
 * is complete or untouched, the temporary file is hidden beside it and never
 * left behind, the mode is 0666 less the umask, a symbolic link is kept and
 * its target replaced, a device is written directly, and the messages name
 * the file and the system's reason. */
#include <dirent.h>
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
  char path[4200], link[4200];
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
  CHECK(stat(path, &st) == 0 && (st.st_mode & 0777) == 0644, "mode %o under umask 022",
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
  snprintf(link, sizeof link, "%s/link.csv", dir);
  CHECK(symlink("a.csv", link) == 0, "symlink");
  CHECK(write_all(link, "three\n", &e) == SS_OK, "%s", e.msg);
  CHECK(lstat(link, &st) == 0 && S_ISLNK(st.st_mode), "the link was replaced");
  CHECK(strcmp(slurp(path), "three\n") == 0, "through the link: %s", slurp(path));
  snprintf(link, sizeof link, "%s/dangling.csv", dir);
  CHECK(symlink("new.csv", link) == 0, "symlink");
  CHECK(write_all(link, "four\n", &e) == SS_OK, "%s", e.msg);
  snprintf(path, sizeof path, "%s/new.csv", dir);
  CHECK(slurp(path) && strcmp(slurp(path), "four\n") == 0, "dangling link's target created");
  CHECK(lstat(link, &st) == 0 && S_ISLNK(st.st_mode), "the dangling link was replaced");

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

  /* clean up */
  const char *names[] = {"a.csv", "link.csv", "dangling.csv", "new.csv"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
    snprintf(path, sizeof path, "%s/%s", dir, names[i]);
    unlink(path);
  }
  rmdir(dir);
  return check_result("test_atomic");
}
