/* twc_runner: runs n jobs on `jobs` forked worker processes. The parent hands
 * each worker the next run number through a pipe and reads back one result
 * line per run; it shows progress, and on a stop request hands out no more
 * runs, lets the running ones finish and returns with what is done. */
#ifndef TWC_RUNNER_H
#define TWC_RUNNER_H

#include <signal.h>
#include <stddef.h>

#define TWC_MAX_JOBS 256

/* In a worker: runs run number `run` and writes its result line (no newline,
 * NUL-terminated) into line. */
typedef void twc_work_fn(void *user, size_t run, char *line, size_t len);

/* In the parent: the result line of `run`, or NULL when its worker died.
 * Returns 1 when the run counts as failed (for the progress line). */
typedef int twc_done_fn(void *user, size_t run, const char *line);

typedef struct twc_runner_opts {
  size_t n;                     /* runs 0 .. n-1 */
  int jobs;                     /* worker processes, 1 .. TWC_MAX_JOBS */
  twc_work_fn *work;
  twc_done_fn *done;
  void *user;                   /* for both (the workers get a copy: fork) */
  volatile sig_atomic_t *stop;  /* non-zero: stop cleanly; 2 or more: kill the workers */
  int tty;                      /* 1: one updating progress line, 0: a line every `every` s */
  double every;                 /* s */
} twc_runner_opts;

typedef struct twc_runner_stats {
  size_t done, failed;          /* runs with a result, of which failed or crashed */
  double wall;                  /* s */
  int stopped;                  /* 1: stopped before all runs were handed out */
} twc_runner_stats;

/* Runs o's jobs. Returns 0, or TWB_EIO / TWB_ENOMEM when the workers could
 * not be started (err says why); stats says what was done either way. */
int twc_runner_go(const twc_runner_opts *o, twc_runner_stats *st, char *err, size_t errlen);

#endif
