/* tw_threadstop: hangs one thread of a running process for a while, the
 * others (the DDS library's included) running on: the fault of a worker
 * thread that stops while its process lives, made from outside, without a
 * hook in the program (tests/system/test_fleet_hang.sh).
 *   tw_threadstop PID TID SECONDS
 * PTRACE_SEIZEs thread TID of process PID and stops it with PTRACE_INTERRUPT
 * where it waits: blocked in a futex (a condition or lock wait), as a thread
 * that waits for something that never comes hangs. Caught elsewhere (the
 * interrupt finds it running) it is let go and tried again a few ms later:
 * stopped in the middle of a library call it could hold a lock the process's
 * other threads need, which hangs them too (another fault, and one whose
 * effect would depend on where the stop fell). Holds it SECONDS s, then
 * PTRACE_DETACHes (the thread resumes; killed meanwhile, this program's
 * exit detaches it too). Prints "stopped TID at NS" and "resumed TID at NS"
 * (CLOCK_REALTIME ns, the recordings' clock) on stdout.
 * Exit status: 0; 1 when the thread could not be stopped at a wait or went
 * away; 2 on a bad argument; 77 when ptrace is not permitted here. */
#include <errno.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ptrace.h>
#include <sys/syscall.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "twb_cli.h"

#define PROG "tw_threadstop"
#define EXIT_NO_PTRACE 77 /* ctest's and automake's "skipped" */
#define MAX_TRIES 500     /* interrupts until it is caught waiting (~2 s at the back-off below) */

static long long realtime_ns(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (long long)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

static void sleep_ns(long long ns)
{
  struct timespec ts = {(time_t)(ns / 1000000000LL), (long)(ns % 1000000000LL)};
  while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {
  }
}

/* True when the (stopped) thread tid is inside a futex call: the kernel's
 * /proc/TID/syscall starts with the number of the call it is in, or -1
 * when it was caught in user space. */
static bool in_futex(pid_t tid)
{
  char path[64];
  long nr = -1;
  FILE *f;
  snprintf(path, sizeof path, "/proc/%d/syscall", (int)tid);
  if ((f = fopen(path, "r")) == NULL)
    return false;
  if (fscanf(f, "%ld", &nr) != 1)
    nr = -1;
  fclose(f);
#ifdef SYS_futex_time64
  if (nr == SYS_futex_time64)
    return true;
#endif
  return nr == SYS_futex;
}

/* Waits until tid is in the stop PTRACE_INTERRUPT asked for; a signal that
 * arrives first is passed on to it. 0, or -1 (said) when it went away. */
static int wait_interrupt_stop(pid_t tid)
{
  int st;
  for (;;) {
    if (waitpid(tid, &st, __WALL) != tid) {
      fprintf(stderr, PROG ": waiting for thread %d: %s\n", (int)tid, strerror(errno));
      return -1;
    }
    if (!WIFSTOPPED(st)) {
      fprintf(stderr, PROG ": thread %d ended\n", (int)tid);
      return -1;
    }
    if (st >> 16 == PTRACE_EVENT_STOP)
      return 0;
    /* a signal-delivery stop: deliver it, the interrupt is still pending */
    if (ptrace(PTRACE_CONT, tid, NULL, (void *)(long)WSTOPSIG(st)) != 0) {
      fprintf(stderr, PROG ": passing signal %d on to thread %d: %s\n", WSTOPSIG(st), (int)tid, strerror(errno));
      return -1;
    }
  }
}

/* Stops the seized thread tid where it waits in a futex. 0 (stopped), or -1 (said). */
static int stop_at_wait(pid_t tid)
{
  for (int i = 0; i < MAX_TRIES; i++) {
    if (ptrace(PTRACE_INTERRUPT, tid, NULL, NULL) != 0) {
      fprintf(stderr, PROG ": PTRACE_INTERRUPT of thread %d: %s\n", (int)tid, strerror(errno));
      return -1;
    }
    if (wait_interrupt_stop(tid) != 0)
      return -1;
    if (in_futex(tid))
      return 0;
    if (ptrace(PTRACE_CONT, tid, NULL, NULL) != 0) {
      fprintf(stderr, PROG ": resuming thread %d: %s\n", (int)tid, strerror(errno));
      return -1;
    }
    sleep_ns(1000000LL * (1 + i % 7)); /* 1-7 ms: never in step with the thread's own period */
  }
  fprintf(stderr, PROG ": thread %d was not waiting in a futex at any of %d interrupts\n", (int)tid, MAX_TRIES);
  return -1;
}

/* PTRACE_SEIZE of tid; 0, or the exit status (said). */
static int seize(pid_t pid, pid_t tid)
{
  if (ptrace(PTRACE_SEIZE, tid, NULL, NULL) == 0)
    return 0;
  if (errno == EPERM) {
    fprintf(stderr, PROG ": ptrace not permitted here: %s (kernel.yama.ptrace_scope, no CAP_SYS_PTRACE, or a seccomp "
                    "filter)\n", strerror(errno));
    return EXIT_NO_PTRACE;
  }
  fprintf(stderr, PROG ": PTRACE_SEIZE of thread %d of process %d: %s\n", (int)tid, (int)pid, strerror(errno));
  return errno == ESRCH ? 2 : 1;
}

int main(int argc, char **argv)
{
  long long pid, tid;
  double secs;
  char task[64];
  int rc;
  if (argc != 4) {
    fprintf(stderr, "usage: " PROG " PID TID SECONDS (stops thread TID of process PID for 0.01..60 s)\n");
    return 2;
  }
  if (twb_cli_whole(PROG, "PID", argv[1], 1, 4194304, &pid) != 0 ||
      twb_cli_whole(PROG, "TID", argv[2], 1, 4194304, &tid) != 0 ||
      twb_cli_number(PROG, "SECONDS", argv[3], 0.01, 60.0, &secs) != 0)
    return 2; /* said by twb_cli */
  snprintf(task, sizeof task, "/proc/%lld/task/%lld", pid, tid);
  if (access(task, F_OK) != 0) {
    fprintf(stderr, PROG ": process %lld has no thread %lld (%s: %s)\n", pid, tid, task, strerror(errno));
    return 2;
  }
  if ((rc = seize((pid_t)pid, (pid_t)tid)) != 0)
    return rc;
  if (stop_at_wait((pid_t)tid) != 0)
    return 1; /* our exit detaches the thread */
  printf("stopped %lld at %lld\n", tid, realtime_ns());
  fflush(stdout);
  sleep_ns((long long)(secs * 1e9));
  if (ptrace(PTRACE_DETACH, (pid_t)tid, NULL, NULL) != 0) {
    fprintf(stderr, PROG ": PTRACE_DETACH of thread %lld: %s\n", tid, strerror(errno));
    return 1;
  }
  printf("resumed %lld at %lld\n", tid, realtime_ns());
  return 0;
}
