/* tw_tempdir: a file in a private temporary directory for the cmocka tests,
 * and its removal. A test removes it as its last step, so a passing run
 * leaves nothing in /tmp and a failing one leaves its files to read.
 * Include after cmocka.h. */
#ifndef TW_TEMPDIR_H
#define TW_TEMPDIR_H

#include <dirent.h>
#include <libgen.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

/* path (n bytes) = /tmp/<prefix>XXXXXX/<name>, the directory made fresh. */
static inline void tw_temp_path(const char *prefix, const char *name, char *path, size_t n)
{
  char dir[128];
  snprintf(dir, sizeof dir, "/tmp/%sXXXXXX", prefix);
  assert_non_null(mkdtemp(dir));
  assert_true((size_t)snprintf(path, n, "%s/%s", dir, name) < n);
}

/* Removes every file in path's directory (the test's own), then the
 * directory. */
static inline void tw_temp_remove(const char *path)
{
  char dir[256], file[512];
  snprintf(dir, sizeof dir, "%s", path);
  char *d = dirname(dir);
  DIR *h = opendir(d);
  assert_non_null(h);
  for (struct dirent *e; (e = readdir(h)) != NULL;) {
    if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
      continue;
    snprintf(file, sizeof file, "%s/%s", d, e->d_name);
    assert_int_equal(unlink(file), 0);
  }
  closedir(h);
  assert_int_equal(rmdir(d), 0);
}

#endif
