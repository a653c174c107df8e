/* twb_service: sd_notify for Type=notify units with a watchdog. */
#include "twb_service.h"

#include <time.h>

#include <systemd/sd-daemon.h>

#include "twb_error.h"

static uint64_t now_us(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

void twb_service_init(twb_service *s)
{
  uint64_t usec = 0;
  s->ping_us = sd_watchdog_enabled(0, &usec) > 0 ? usec / 2 : 0;
  s->last_us = 0;
}

int twb_service_ready(twb_service *s)
{
  s->last_us = now_us();
  return sd_notify(0, s->ping_us > 0 ? "READY=1\nWATCHDOG=1" : "READY=1") < 0 ? TWB_EIO : 0;
}

void twb_service_alive(twb_service *s)
{
  uint64_t t;
  if (s->ping_us == 0 || (t = now_us()) - s->last_us < s->ping_us)
    return;
  s->last_us = t;
  (void)sd_notify(0, "WATCHDOG=1");
}

void twb_service_stopping(twb_service *s)
{
  (void)s;
  (void)sd_notify(0, "STOPPING=1");
}
