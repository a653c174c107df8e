/* twp_ode: ODE library start-up and its error/message handlers. ODE's handler
 * type carries no user-data pointer, so the handlers report into the
 * diagnostics record bound to the calling thread (twp_ode_bind). */
#ifndef TWP_ODE_H
#define TWP_ODE_H

#include <stdint.h>

typedef struct twp_ode_diag {
  uint32_t vehicle_id;  /* who is stepping, for the message */
  double t;             /* s, simulated time of the step */
  long messages;        /* ODE messages (non-fatal warnings) seen so far */
  char last[160];       /* the latest message text */
} twp_ode_diag;

/* Initialises ODE for this thread and installs the handlers. Returns 0 or TWB_EODE. */
int twp_ode_init(void);

/* Closes ODE (after every world is destroyed). */
void twp_ode_close(void);

/* Makes d the record the handlers of this thread report into (NULL: none;
 * messages then go to stderr only). Returns the previous one. */
twp_ode_diag *twp_ode_bind(twp_ode_diag *d);

#endif
