/* twb_data: the shipped data's folder, found from the program's own path. */
#include "twb_data.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "twb_error.h"

#ifndef TILTWIN_BUILD_DIR
#error "TILTWIN_BUILD_DIR must be defined (base/CMakeLists.txt)"
#endif
#ifndef TILTWIN_SOURCE_CONFIG
#error "TILTWIN_SOURCE_CONFIG must be defined (CMakeLists.txt)"
#endif

/* True when path (resolved) lies inside folder (resolved here: the build
 * folder may be reached through a symbolic link, or be gone). */
static int inside(const char *path, const char *folder)
{
  char *real = realpath(folder, NULL);
  size_t n = real != NULL ? strlen(real) : 0;
  int in = real != NULL && strncmp(path, real, n) == 0 && path[n] == '/';
  free(real);
  return in;
}

int twb_data_dir(char dir[TWB_DATA_PATH_MAX], char *err, size_t errlen)
{
  const char *env = getenv("TILTWIN_DATA_DIR");
  char exe[TWB_DATA_PATH_MAX], *slash;
  ssize_t n;
  if (env != NULL && env[0] != '\0') {
    snprintf(dir, TWB_DATA_PATH_MAX, "%s", env);
    return 0;
  }
  if ((n = readlink("/proc/self/exe", exe, sizeof exe - 1)) < 0) {
    snprintf(err, errlen, "cannot read /proc/self/exe to find the data folder: %s (set TILTWIN_DATA_DIR)",
             strerror(errno));
    return TWB_EIO;
  }
  exe[n] = '\0';
  if (inside(exe, TILTWIN_BUILD_DIR)) { /* not installed: the build's own source tree */
    snprintf(dir, TWB_DATA_PATH_MAX, "%s", TILTWIN_SOURCE_CONFIG);
    return 0;
  }
  if ((slash = strrchr(exe, '/')) != NULL)
    *slash = '\0'; /* PREFIX/bin */
  if ((size_t)snprintf(dir, TWB_DATA_PATH_MAX, "%.*s/../share/tiltwin", TWB_DATA_PATH_MAX - 32, exe) >=
      TWB_DATA_PATH_MAX) {
    snprintf(err, errlen, "the program's path is too long to find its data folder (set TILTWIN_DATA_DIR)");
    return TWB_EIO;
  }
  return 0;
}

int twb_data_find(const char *rel, char *out, size_t outlen, char *err, size_t errlen)
{
  char dir[TWB_DATA_PATH_MAX];
  int rc = twb_data_dir(dir, err, errlen);
  if (rc != 0)
    return rc;
  if ((size_t)snprintf(out, outlen, "%s/%s", dir, rel) >= outlen) {
    snprintf(err, errlen, "cannot find '%s': the path in %s is too long", rel, dir);
    return TWB_EIO;
  }
  if (access(out, R_OK) != 0) {
    snprintf(err, errlen, "cannot find '%s': no readable %s (%s; the installation's share/tiltwin, or set TILTWIN_DATA_DIR)",
             rel, out, strerror(errno));
    return TWB_EIO;
  }
  return 0;
}

int twb_data_program(const char *name, const char *built_path, char *out, size_t outlen, char *err,
                     size_t errlen)
{
  char exe[TWB_DATA_PATH_MAX], *slash;
  ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n < 0) {
    snprintf(err, errlen, "cannot read /proc/self/exe to find the program '%s': %s", name, strerror(errno));
    return TWB_EIO;
  }
  exe[n] = '\0';
  if ((slash = strrchr(exe, '/')) != NULL)
    *slash = '\0';
  if (inside(exe, TILTWIN_BUILD_DIR)) {
    if ((size_t)snprintf(out, outlen, "%s", built_path) >= outlen)
      goto too_long;
  } else if ((size_t)snprintf(out, outlen, "%s/%s", exe, name) >= outlen) {
    goto too_long;
  }
  if (access(out, X_OK) != 0) {
    snprintf(err, errlen, "cannot find the program '%s': no executable %s (%s)", name, out, strerror(errno));
    return TWB_EIO;
  }
  return 0;
too_long:
  snprintf(err, errlen, "cannot find the program '%s': its path is too long", name);
  return TWB_EIO;
}
