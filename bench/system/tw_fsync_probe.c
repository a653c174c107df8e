/* tw_fsync_probe: what one fsync'ed append costs in a directory when the
 * disk has been idle as long as between two alerts: the monitor's alert log
 * appends a record and fsyncs it once per commit, and on this VM an isolated
 * fsync costs three to four times a back-to-back one (virtio idles: 170 us
 * back to back, 650 us after 0.5 s). Appends N records of 280 bytes (an
 * alert's size) to a scratch file in DIR, GAP_MS apart, times each write +
 * fsync and prints one JSON line: {"n":N,"gap_ms":G,"p50_us":..,"max_us":..}.
 *   tw_fsync_probe DIR N GAP_MS */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "lg_stats.h"
#include "twb_cli.h"

#define PROG "tw_fsync_probe"
#define RECORD 280 /* bytes, about one alert's JSON line */
#define MAX_N 1000

static double mono_s(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static void usage(FILE *f)
{
  fprintf(f, "usage: " PROG " DIR N GAP_MS\n"
             "Times N fsync'ed %d-byte appends in DIR, GAP_MS apart; one JSON line on stdout.\n",
          RECORD);
}

/* Times n appends of rec to fd, gap_ms apart, into us[]. 0, or -1 (reported). */
static int probe(int fd, const char *path, long long n, long long gap_ms, double *us)
{
  char rec[RECORD];
  memset(rec, 'x', sizeof rec);
  rec[RECORD - 1] = '\n';
  for (long long i = 0; i < n; i++) {
    struct timespec gap = {(time_t)(gap_ms / 1000), (long)(gap_ms % 1000) * 1000000L};
    while (nanosleep(&gap, &gap) != 0 && errno == EINTR) {
    }
    double t0 = mono_s();
    if (write(fd, rec, sizeof rec) != (ssize_t)sizeof rec || fsync(fd) != 0) {
      fprintf(stderr, PROG ": %s: cannot append and fsync: %s\n", path, strerror(errno));
      return -1;
    }
    us[i] = (mono_s() - t0) * 1e6;
  }
  return 0;
}

int main(int argc, char **argv)
{
  static double us[MAX_N];
  char path[4096];
  long long n, gap_ms;
  int fd, rc;
  if (argc == 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
    usage(stdout);
    return 0;
  }
  if (argc != 4) {
    usage(stderr);
    return TWB_CLI_BAD;
  }
  if (twb_cli_whole(PROG, "N", argv[2], 1, MAX_N, &n) != 0 || twb_cli_whole(PROG, "GAP_MS", argv[3], 0, 60000, &gap_ms) != 0)
    return TWB_CLI_BAD;
  snprintf(path, sizeof path, "%s/tw-fsync-probe-%ld", argv[1], (long)getpid());
  if ((fd = open(path, O_WRONLY | O_CREAT | O_EXCL | O_APPEND, 0600)) < 0) {
    fprintf(stderr, PROG ": %s: cannot create: %s\n", path, strerror(errno));
    return TWB_CLI_BAD;
  }
  rc = probe(fd, path, n, gap_ms, us);
  close(fd);
  unlink(path);
  if (rc != 0)
    return 1;
  printf("{\"n\":%lld,\"gap_ms\":%lld,\"p50_us\":%.1f,\"max_us\":%.1f}\n", n, gap_ms, lg_quantile(us, (size_t)n, 0.5),
         lg_quantile(us, (size_t)n, 1.0));
  return 0;
}
