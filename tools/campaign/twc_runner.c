/* twc_runner: fork()ed workers fed run numbers through pipes, one result line back per run. */
#define _POSIX_C_SOURCE 200809L
#include "twc_runner.h"

#include <errno.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "twb_error.h"
#include "twc_score.h"

typedef struct slot {
  pid_t pid;      /* 0: no worker */
  int cmd;        /* write end of its run numbers, -1 closed */
  int res;        /* read end of its result lines, -1 closed */
  long long cur;  /* the run it is on, -1 none */
  size_t len;     /* bytes in buf */
  char buf[2 * TWC_LINE_MAX];
} slot;

typedef struct rctx {
  const twc_runner_opts *o;
  slot *s;
  int ns;
  size_t next;    /* next run to hand out */
  int stopping, killed;
  twc_runner_stats *st;
  double t0, shown; /* s, monotonic: start, last progress line */
} rctx;

static double mono(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int write_all(int fd, const char *p, size_t n)
{
  while (n > 0) {
    ssize_t w = write(fd, p, n);
    if (w < 0 && errno == EINTR)
      continue;
    if (w <= 0)
      return -1;
    p += w;
    n -= (size_t)w;
  }
  return 0;
}

/* ------------------------------------------------------------ worker */

static void worker(const twc_runner_opts *o, int in, int out)
{
  FILE *f = fdopen(in, "r");
  char num[32], line[TWC_LINE_MAX + 1];
  while (f != NULL && fgets(num, sizeof num, f) != NULL) {
    size_t run = (size_t)strtoull(num, NULL, 10), n;
    o->work(o->user, run, line, TWC_LINE_MAX);
    n = strlen(line);
    line[n++] = '\n';
    if (write_all(out, line, n) != 0)
      break;
  }
  _exit(0);
}

static void close_fd(int *fd)
{
  if (*fd >= 0)
    close(*fd);
  *fd = -1;
}

/* Starts the worker of slot i. Returns 0 or TWB_EIO. */
static int spawn(rctx *c, int i)
{
  int cp[2], rp[2];
  pid_t pid;
  if (pipe(cp) != 0)
    return TWB_EIO;
  if (pipe(rp) != 0) {
    close(cp[0]);
    close(cp[1]);
    return TWB_EIO;
  }
  if ((pid = fork()) < 0) {
    close(cp[0]), close(cp[1]), close(rp[0]), close(rp[1]);
    return TWB_EIO;
  }
  if (pid == 0) {
    /* Ctrl-C reaches the whole process group: the parent decides, the run finishes */
    signal(SIGINT, SIG_IGN);
    signal(SIGTERM, SIG_DFL);
    for (int j = 0; j < c->ns; j++) { /* others' pipes would hide their EOF */
      close_fd(&c->s[j].cmd);
      close_fd(&c->s[j].res);
    }
    close(cp[1]);
    close(rp[0]);
    worker(c->o, cp[0], rp[1]);
  }
  close(cp[0]);
  close(rp[1]);
  c->s[i] = (slot){.pid = pid, .cmd = cp[1], .res = rp[0], .cur = -1};
  return 0;
}

/* The next run to slot i, or its end of input when there is none. */
static void dispatch(rctx *c, int i)
{
  slot *s = &c->s[i];
  char num[32];
  int n;
  if (c->stopping || c->next >= c->o->n) {
    close_fd(&s->cmd);
    return;
  }
  n = snprintf(num, sizeof num, "%zu\n", c->next);
  if (s->cmd < 0 || write_all(s->cmd, num, (size_t)n) != 0) {
    close_fd(&s->cmd); /* it died: its EOF comes on the result pipe */
    return;
  }
  s->cur = (long long)c->next++;
}

static void finished(rctx *c, slot *s, const char *line)
{
  c->st->done++;
  c->st->failed += (size_t)(c->o->done(c->o->user, (size_t)s->cur, line) != 0);
  s->cur = -1;
}

static void lines(rctx *c, int i)
{
  slot *s = &c->s[i];
  char *nl;
  while ((nl = memchr(s->buf, '\n', s->len)) != NULL) {
    size_t n = (size_t)(nl - s->buf) + 1;
    *nl = '\0';
    if (s->cur >= 0)
      finished(c, s, s->buf);
    memmove(s->buf, s->buf + n, s->len - n);
    s->len -= n;
    dispatch(c, i);
  }
  if (s->len == sizeof s->buf) /* a line longer than any result: garbage */
    s->len = 0;
}

/* The worker of slot i ended (EOF): a run it was on is lost; a new worker takes over. */
static void ended(rctx *c, int i)
{
  slot *s = &c->s[i];
  int status;
  if (s->cur >= 0)
    finished(c, s, NULL);
  close_fd(&s->res);
  close_fd(&s->cmd);
  while (waitpid(s->pid, &status, 0) < 0 && errno == EINTR)
    ;
  s->pid = 0;
  if (!c->stopping && c->next < c->o->n && spawn(c, i) == 0)
    dispatch(c, i);
}

static void readable(rctx *c, int i)
{
  slot *s = &c->s[i];
  ssize_t r = read(s->res, s->buf + s->len, sizeof s->buf - s->len);
  if (r < 0 && errno == EINTR)
    return;
  if (r <= 0) {
    ended(c, i);
    return;
  }
  s->len += (size_t)r;
  lines(c, i);
}

/* ------------------------------------------------------------ progress */

static void progress(rctx *c, int last)
{
  double now = mono(), el = now - c->t0;
  size_t d = c->st->done, n = c->o->n;
  if (!last && now - c->shown < (c->o->tty ? 0.2 : c->o->every))
    return;
  c->shown = now;
  fprintf(stderr, "%s%zu/%zu runs, %zu failed, %.0f s elapsed", c->o->tty ? "\r\033[K" : "", d, n,
          c->st->failed, el);
  if (d > 0 && d < n)
    fprintf(stderr, ", about %.0f s left", el / (double)d * (double)(n - d));
  if (c->stopping)
    fputs(", stopping", stderr);
  fputs(c->o->tty && !last ? "" : "\n", stderr);
}

static void stop_check(rctx *c)
{
  if (*c->o->stop && !c->stopping) {
    c->stopping = 1;
    c->st->stopped = c->next < c->o->n;
    for (int i = 0; i < c->ns; i++)
      close_fd(&c->s[i].cmd);
  }
  if (*c->o->stop >= 2 && !c->killed) {
    c->killed = 1;
    for (int i = 0; i < c->ns; i++)
      if (c->s[i].pid > 0)
        kill(c->s[i].pid, SIGKILL);
  }
}

static int loop(rctx *c)
{
  struct pollfd pf[TWC_MAX_JOBS];
  for (;;) {
    int n = 0, at[TWC_MAX_JOBS];
    stop_check(c);
    for (int i = 0; i < c->ns; i++)
      if (c->s[i].res >= 0) {
        pf[n] = (struct pollfd){.fd = c->s[i].res, .events = POLLIN};
        at[n++] = i;
      }
    if (n == 0)
      return 0;
    if (poll(pf, (nfds_t)n, 200) < 0 && errno != EINTR)
      return TWB_EIO;
    for (int k = 0; k < n; k++)
      if (pf[k].revents & (POLLIN | POLLHUP | POLLERR))
        readable(c, at[k]);
    progress(c, 0);
  }
}

int twc_runner_go(const twc_runner_opts *o, twc_runner_stats *st, char *err, size_t errlen)
{
  rctx c = {.o = o, .st = st, .t0 = mono()};
  int rc = 0;
  memset(st, 0, sizeof *st);
  c.ns = o->jobs < 1 ? 1 : o->jobs > TWC_MAX_JOBS ? TWC_MAX_JOBS : o->jobs;
  if ((size_t)c.ns > o->n)
    c.ns = o->n > 0 ? (int)o->n : 1;
  if ((c.s = calloc((size_t)c.ns, sizeof *c.s)) == NULL) {
    snprintf(err, errlen, "out of memory");
    return TWB_ENOMEM;
  }
  for (int i = 0; i < c.ns; i++)
    c.s[i].cmd = c.s[i].res = -1;
  signal(SIGPIPE, SIG_IGN); /* a dead worker's pipe is an error return, not a signal */
  for (int i = 0; i < c.ns && o->n > 0 && rc == 0; i++)
    if ((rc = spawn(&c, i)) == 0)
      dispatch(&c, i);
  if (rc != 0)
    snprintf(err, errlen, "starting a worker failed: %s", strerror(errno));
  if (rc == 0 && (rc = loop(&c)) != 0)
    snprintf(err, errlen, "poll failed: %s", strerror(errno));
  for (int i = 0; i < c.ns; i++) { /* on an error: the workers end with their input */
    close_fd(&c.s[i].cmd);
    close_fd(&c.s[i].res);
    if (c.s[i].pid > 0)
      waitpid(c.s[i].pid, NULL, 0);
  }
  st->wall = mono() - c.t0;
  progress(&c, 1);
  free(c.s);
  return rc;
}
