/* twm_sunops: what the model's CVODE solvers share: optimised twins of the
 * serial vector operations CVODE calls on every step, and a silent error
 * handler; not part of the model's API. */
#ifndef TWM_SUNOPS_H
#define TWM_SUNOPS_H

#include <sundials/sundials_nvector.h>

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

#endif
