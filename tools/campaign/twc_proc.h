/* twc_proc: the programs a dds run starts (the plant, the twin, the
 * monitor, ip, nft): fork/exec, each in its own process group (a Ctrl-C on
 * the terminal reaches the campaign, which decides, not them) and killed by
 * the kernel if the worker that started them dies (PR_SET_PDEATHSIG);
 * stopped by pid. */
#ifndef TWC_PROC_H
#define TWC_PROC_H

#include <stddef.h>
#include <sys/types.h>

/* Starts argv (argv[0] a path) with stdin from /dev/null, stdout appended to
 * out_path and stderr to err_path (NULL: /dev/null), and env ("NAME=VALUE",
 * or NULL) added to its environment. Returns its pid, or -1 (fork failed; an
 * exec failure shows as exit status 127 and a line in err_path). */
pid_t twc_proc_start(char *const argv[], const char *out_path, const char *err_path, const char *env);

/* A datagram socket bound at path (an old file there removed) to hear a
 * program's systemd notifications (NOTIFY_SOCKET=path). Returns its fd or -1. */
int twc_proc_notify_socket(const char *path);

/* Waits up to timeout s for "READY=1" on fd. Returns 1 (the monotonic time
 * it came in *at, s) or 0. */
int twc_proc_wait_ready(int fd, double timeout, double *at);

/* Runs argv to its end, at most timeout s (then SIGKILL), its stderr into
 * err_path. Returns 0 for exit status 0, else TWB_EIO with "CMD: status N:
 * FIRST LINE OF ITS STDERR" in err. */
int twc_proc_run(char *const argv[], const char *err_path, double timeout, char *err, size_t errlen);

/* 1 when pid has ended (reaped; its wait status in *status), 0 while it runs. */
int twc_proc_ended(pid_t pid, int *status);

/* Ends pid: SIGCONT (it may be stopped), SIGTERM, up to grace s for it to
 * exit, then SIGKILL; reaps it. Returns its wait status, -1 when it was not
 * a child of this process. pid <= 0: nothing, -1. */
int twc_proc_stop(pid_t pid, double grace);

/* SIGKILL and reap. */
void twc_proc_kill(pid_t pid);

/* 1 when the file at path holds needle, within timeout s (checked every 20 ms). */
int twc_proc_wait_text(const char *path, const char *needle, double timeout);

/* s, monotonic. */
double twc_proc_now(void);

/* The first line of the file at path (a process's stderr) into buf, for a
 * message; returns buf, or "(nothing on stderr)" when there is none. */
const char *twc_proc_first_line(const char *path, char *buf, size_t len);

/* Sleeps s seconds (EINTR resumed). */
void twc_proc_sleep(double s);

#endif
