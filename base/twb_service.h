/* twb_service: a long-running program's side of systemd's service protocol
 * (sd_notify, units in config/systemd/): READY=1 once it serves, WATCHDOG=1
 * while its loop runs, STOPPING=1 when it begins to stop. Outside systemd
 * (no NOTIFY_SOCKET) every call does nothing. */
#ifndef TWB_SERVICE_H
#define TWB_SERVICE_H

#include <stdint.h>

typedef struct twb_service {
  uint64_t ping_us; /* us between watchdog pings: half of WatchdogSec; 0: no watchdog */
  uint64_t last_us; /* monotonic time of the last ping, us */
} twb_service;

/* Reads the watchdog interval systemd gave (WATCHDOG_USEC, for this pid). */
void twb_service_init(twb_service *s);

/* READY=1 (with the watchdog's first ping). Returns 0 (also outside
 * systemd), or TWB_EIO when the notification socket refused it. */
int twb_service_ready(twb_service *s);

/* WATCHDOG=1 when half the watchdog interval has passed since the last
 * ping; call it from the main loop at least that often. A failed ping is
 * not reported: systemd then restarts the program, which is the point. */
void twb_service_alive(twb_service *s);

/* STOPPING=1: the program has begun to stop (after SIGTERM). */
void twb_service_stopping(twb_service *s);

#endif
