/* twm_sunops: what the model's CVODE solvers share: optimised twins of the
 * serial vector operations CVODE calls on every step, a silent error
 * handler, and the integrator core both build on; not part of the model's
 * API. */
#ifndef TWM_SUNOPS_H
#define TWM_SUNOPS_H

#include <cvode/cvode.h>
#include <sundials/sundials_nvector.h>
#include <sundials/sundials_nonlinearsolver.h>

/* Points the hot operations of serial vector v (linear sum, scale, const,
 * abs, inv, weighted RMS norm and its local sum of squares; linear
 * combination, scale-add-multi and scale of a vector array, composed of
 * those as SUNDIALS composes them without them) at functions
 * compiled with the project's flags that compute the same bits as SUNDIALS
 * 6.4.1's own; vectors cloned from v afterwards (CVODE's, from the one given
 * to CVodeInit) share them. Leaves v as it is under another SUNDIALS major
 * version or for a vector that is not serial. */
void twm__sunops_vector(N_Vector v);

/* CVodeSetErrHandlerFn's handler that prints nothing: a solver's failure
 * reaches the caller as its TWB_ESOLVER, said once there. */
void twm__cv_silent(int code, const char *module, const char *function, char *msg, void *data);

/* The core of both model solvers: a SUNDIALS context, the state vector y
 * (with the twins above) and its absolute tolerances, and CVODE's
 * Adams-Moulton with fixed-point iteration: both systems are non-stiff,
 * and the iteration needs no Jacobian and no linear solve. */
typedef struct twm__cv {
  SUNContext ctx;
  N_Vector y, abstol;
  SUNNonlinearSolver nls;
  void *mem;
  int initialised; /* CVodeInit done: later starts use CVodeReInit */
} twm__cv;

/* Fills c for n states. Returns 0, or TWB_ESOLVER with c emptied. */
int twm__cv_create(twm__cv *c, int n);

/* Frees what c holds; an emptied c is fine. */
void twm__cv_destroy(twm__cv *c);

/* (Re)starts the integration at time t from c->y: the first time
 * CVodeInit with rhs, the fixed-point iteration, the silent handler,
 * nroots roots (no warning for one inactive at the start) and at most
 * max_steps steps; later CVodeReInit. user reaches rhs and roots. Returns
 * 0 or TWB_ESOLVER. */
int twm__cv_start(twm__cv *c, CVRhsFn rhs, CVRootFn roots, int nroots, long max_steps, void *user, double t);

#endif
