/* trp_output: the output directory: made before anything runs, its paths,
 * files opened and closed with their errors said, and every file written
 * into it. */
#include <errno.h>
#include <string.h>

#include <sys/stat.h>

#include "trp_internal.h"

FILE *trp__open_out(const char *path)
{
  FILE *f = fopen(path, "w");
  if (f == NULL)
    fprintf(stderr, TRP_PROG ": %s: %s\n", path, strerror(errno));
  return f;
}

int trp__close_out(FILE *f, const char *path)
{
  int bad = ferror(f);
  if (fclose(f) != 0)
    bad = 1;
  if (bad)
    fprintf(stderr, TRP_PROG ": %s: write failed\n", path);
  return bad ? 1 : 0;
}

int trp__out_path(char *buf, size_t len, const char *dir, const char *rel)
{
  if (snprintf(buf, len, "%s/%s", dir, rel) < (int)len)
    return 0;
  fprintf(stderr, TRP_PROG ": --out %s: path too long\n", dir);
  return 1;
}

/* mkdir that accepts an existing directory. Returns 0 or 2 (not a
 * directory and cannot be made one: a bad --out; said on stderr). */
static int make_dir(const char *path)
{
  struct stat st;
  if (mkdir(path, 0777) == 0)
    return 0;
  if (errno == EEXIST && stat(path, &st) == 0 && S_ISDIR(st.st_mode))
    return 0;
  fprintf(stderr, TRP_PROG ": --out: %s: %s\n", path, errno == EEXIST ? "not a directory" : strerror(errno));
  return 2;
}

int trp__make_out_dirs(const trp_options *o)
{
  char runs[TWP_PATH_MAX + 64];
  if (trp__out_path(runs, sizeof runs, o->out, TRP_RUNS_DIR) != 0 || make_dir(o->out) != 0 || make_dir(runs) != 0)
    return 2;
  return 0;
}

int trp__write_outputs(const trp_row *rows, const trp_options *o)
{
  char json[TWP_PATH_MAX + 64], md[TWP_PATH_MAX + 64];
  if (trp__out_path(json, sizeof json, o->out, "reproduce.json") != 0 ||
      trp__out_path(md, sizeof md, o->out, "table.md") != 0)
    return 1;
  if (trp__write_json(rows, o, json) != 0 || trp__write_markdown(rows, o, md) != 0 || trp__write_runs(rows, o) != 0)
    return 1;
  return trp__write_figures(rows, o);
}
