/* twp_ode: ODE initialisation and handlers that route ODE's messages. */
#include "twp_ode.h"

#include <stdarg.h>
#include <stdio.h>

#include <ode/ode.h>

#include "twb_error.h"

/* The only file-scope state of the library: ODE's handlers take no context
 * argument, so the context is bound per thread around each step. */
static _Thread_local twp_ode_diag *bound;

twp_ode_diag *twp_ode_bind(twp_ode_diag *d)
{
  twp_ode_diag *old = bound;
  bound = d;
  return old;
}

/* msg is ODE's printf format for ap. */
__attribute__((format(printf, 3, 0))) static void report(const char *kind, int num, const char *msg, va_list ap)
{
  char text[160];
  vsnprintf(text, sizeof text, msg, ap);
  if (bound != NULL) {
    bound->messages++;
    snprintf(bound->last, sizeof bound->last, "%s", text);
    fprintf(stderr, "tiltwin-plant: vehicle %u t=%.3f s: ODE %s %d: %s\n", (unsigned)bound->vehicle_id, bound->t,
            kind, num, text);
  } else {
    fprintf(stderr, "tiltwin-plant: ODE %s %d: %s\n", kind, num, text);
  }
}

/* Fatal in ODE (it exits after the handler returns): say who and when. */
__attribute__((format(printf, 2, 0))) static void on_error(int num, const char *msg, va_list ap)
{
  report("error", num, msg, ap);
}

__attribute__((format(printf, 2, 0))) static void on_debug(int num, const char *msg, va_list ap)
{
  report("internal error", num, msg, ap);
}

/* Non-fatal: counted; the vehicle reports them with its step. */
__attribute__((format(printf, 2, 0))) static void on_message(int num, const char *msg, va_list ap)
{
  report("message", num, msg, ap);
}

int twp_ode_init(void)
{
  if (!dInitODE2(0))
    return TWB_EODE;
  if (!dAllocateODEDataForThread(dAllocateMaskAll))
    return TWB_EODE;
  dSetErrorHandler(on_error);
  dSetDebugHandler(on_debug);
  dSetMessageHandler(on_message);
  return 0;
}

void twp_ode_close(void)
{
  dCloseODE();
}
