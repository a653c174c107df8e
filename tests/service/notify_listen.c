/* notify_listen: systemd's side of sd_notify for the service test: binds a
 * datagram socket at PATH and prints each notification it receives as
 * "MS TEXT" (ms since it started; the message's lines joined by ';') until
 * SIGTERM or S seconds.
 *   notify_listen PATH S      exit 0, or 2 on a bad argument or socket error */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include "twb_cli.h"

static volatile sig_atomic_t stop;

static void on_signal(int sig)
{
  (void)sig;
  stop = 1;
}

static double now_ms(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

/* Binds a datagram socket at path with a 50 ms receive timeout; the fd, or -1 (said). */
static int open_socket(const char *path)
{
  struct sockaddr_un a = {.sun_family = AF_UNIX};
  struct timeval tv = {0, 50000};
  int fd;
  if (strlen(path) >= sizeof a.sun_path) {
    fprintf(stderr, "notify_listen: path too long: %s\n", path);
    return -1;
  }
  strcpy(a.sun_path, path);
  if ((fd = socket(AF_UNIX, SOCK_DGRAM, 0)) < 0 || bind(fd, (struct sockaddr *)&a, sizeof a) != 0 ||
      setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv) != 0) {
    fprintf(stderr, "notify_listen: %s: %s\n", path, strerror(errno));
    if (fd >= 0)
      close(fd);
    return -1;
  }
  return fd;
}

int main(int argc, char **argv)
{
  char buf[4096];
  double t0 = now_ms(), secs;
  struct sigaction sa;
  int fd;
  if (argc != 3 || twb_cli_number("notify_listen", "S", argv[2], 0.1, 3600.0, &secs) != 0) {
    fprintf(stderr, "usage: notify_listen PATH S\n");
    return 2;
  }
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGTERM, &sa, NULL);
  if ((fd = open_socket(argv[1])) < 0)
    return 2;
  printf("0 listening\n");
  fflush(stdout);
  while (!stop && now_ms() - t0 < secs * 1e3) {
    ssize_t n = recv(fd, buf, sizeof buf - 1, 0);
    if (n <= 0)
      continue;
    buf[n] = '\0';
    for (char *p = buf; *p != '\0'; p++)
      if (*p == '\n')
        *p = ';';
    printf("%.0f %s\n", now_ms() - t0, buf);
    fflush(stdout);
  }
  close(fd);
  unlink(argv[1]);
  return 0;
}
