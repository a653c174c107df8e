/* twc_proc: fork/exec, bounded waits and stops by pid for a dds run's programs. */
#define _GNU_SOURCE
#include "twc_proc.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "twb_error.h"

double twc_proc_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void twc_proc_sleep(double s)
{
  struct timespec ts, rem;
  if (!(s > 0))
    return;
  ts.tv_sec = (time_t)s;
  ts.tv_nsec = (long)((s - (double)ts.tv_sec) * 1e9);
  while (nanosleep(&ts, &rem) != 0 && errno == EINTR)
    ts = rem;
}

/* In the child: fd `to` from path (appended; NULL: /dev/null), or exit 127. */
static void redirect(int to, const char *path, int flags)
{
  int fd = open(path != NULL ? path : "/dev/null", flags, 0666);
  if (fd < 0 || dup2(fd, to) < 0)
    _exit(127);
  if (fd != to)
    close(fd);
}

pid_t twc_proc_start(char *const argv[], const char *out_path, const char *err_path, const char *env)
{
  pid_t parent = getpid(), pid = fork();
  if (pid != 0)
    return pid < 0 ? -1 : pid;
  /* the child: dies with the worker; its own group; the signals a worker ignores back to default */
  if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent)
    _exit(127);
  setpgid(0, 0);
  signal(SIGINT, SIG_DFL);
  signal(SIGPIPE, SIG_DFL);
  redirect(STDIN_FILENO, NULL, O_RDONLY);
  redirect(STDOUT_FILENO, out_path, O_WRONLY | O_CREAT | O_APPEND);
  redirect(STDERR_FILENO, err_path, O_WRONLY | O_CREAT | O_APPEND);
  for (int fd = 3; fd < 1024; fd++) /* the runner's pipes stay with the worker */
    close(fd);
  if (env != NULL && putenv((char *)env) != 0)
    _exit(127);
  execvp(argv[0], argv);
  fprintf(stderr, "cannot run %s: %s\n", argv[0], strerror(errno));
  _exit(127);
}

int twc_proc_ended(pid_t pid, int *status)
{
  pid_t r;
  while ((r = waitpid(pid, status, WNOHANG)) < 0 && errno == EINTR)
    ;
  return r == pid || (r < 0 && errno == ECHILD);
}

/* Waits up to timeout s for pid to end. Returns 1 (ended, *status set) or 0. */
static int wait_for(pid_t pid, double timeout, int *status)
{
  double end = twc_proc_now() + timeout;
  for (;;) {
    if (twc_proc_ended(pid, status))
      return 1;
    if (twc_proc_now() >= end)
      return 0;
    twc_proc_sleep(0.005);
  }
}

void twc_proc_kill(pid_t pid)
{
  int st;
  if (pid <= 0)
    return;
  kill(pid, SIGKILL);
  while (waitpid(pid, &st, 0) < 0 && errno == EINTR)
    ;
}

int twc_proc_stop(pid_t pid, double grace)
{
  int st = -1;
  if (pid <= 0)
    return -1;
  kill(pid, SIGCONT);
  kill(pid, SIGTERM);
  if (wait_for(pid, grace, &st))
    return st;
  twc_proc_kill(pid);
  return -1;
}

const char *twc_proc_first_line(const char *path, char *buf, size_t len)
{
  FILE *f = fopen(path, "r");
  buf[0] = '\0';
  if (f != NULL && fgets(buf, (int)len, f) != NULL)
    buf[strcspn(buf, "\n")] = '\0';
  if (f != NULL)
    fclose(f);
  return buf[0] ? buf : "(nothing on stderr)";
}

int twc_proc_run(char *const argv[], const char *err_path, double timeout, char *err, size_t errlen)
{
  char line[256];
  int st = 0;
  pid_t pid;
  FILE *f = fopen(err_path, "w"); /* this command's lines only: the message shows the first */
  if (f != NULL)
    fclose(f);
  if ((pid = twc_proc_start(argv, NULL, err_path, NULL)) < 0) {
    snprintf(err, errlen, "%s: fork failed: %s", argv[0], strerror(errno));
    return TWB_EIO;
  }
  if (!wait_for(pid, timeout, &st)) {
    twc_proc_kill(pid);
    snprintf(err, errlen, "%s %s: no end within %.0f s", argv[0], argv[1] ? argv[1] : "", timeout);
    return TWB_EIO;
  }
  if (WIFEXITED(st) && WEXITSTATUS(st) == 0)
    return 0;
  twc_proc_first_line(err_path, line, sizeof line);
  snprintf(err, errlen, "%s %s %s: status %d: %s", argv[0], argv[1] ? argv[1] : "", argv[1] && argv[2] ? argv[2] : "",
           WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st), line);
  return TWB_EIO;
}

int twc_proc_wait_text(const char *path, const char *needle, double timeout)
{
  double end = twc_proc_now() + timeout;
  char buf[4096];
  do {
    FILE *f = fopen(path, "r");
    int found = 0;
    while (f != NULL && !found && fgets(buf, sizeof buf, f) != NULL)
      found = strstr(buf, needle) != NULL;
    if (f != NULL)
      fclose(f);
    if (found)
      return 1;
    twc_proc_sleep(0.02);
  } while (twc_proc_now() < end);
  return 0;
}

int twc_proc_notify_socket(const char *path)
{
  struct sockaddr_un a;
  int fd;
  if (strlen(path) >= sizeof a.sun_path)
    return -1;
  memset(&a, 0, sizeof a);
  a.sun_family = AF_UNIX;
  memcpy(a.sun_path, path, strlen(path));
  unlink(path);
  if ((fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0)) < 0)
    return -1;
  if (bind(fd, (struct sockaddr *)&a, sizeof a) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

int twc_proc_wait_ready(int fd, double timeout, double *at)
{
  double end = twc_proc_now() + timeout;
  char buf[512];
  for (;;) {
    struct pollfd pf = {.fd = fd, .events = POLLIN};
    double left = end - twc_proc_now();
    ssize_t n;
    if (left <= 0)
      return 0;
    if (poll(&pf, 1, (int)(left * 1000) + 1) <= 0)
      continue; /* EINTR or the time is up: the loop decides */
    if ((n = recv(fd, buf, sizeof buf - 1, 0)) <= 0)
      continue;
    buf[n] = '\0';
    if (strstr(buf, "READY=1") != NULL) {
      *at = twc_proc_now();
      return 1;
    }
  }
}
