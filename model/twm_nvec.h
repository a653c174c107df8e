/* twm_nvec: optimised twins of the serial N_Vector operations CVODE uses
 * (twm_tilt's solver; not part of the model's API). */
#ifndef TWM_NVEC_H
#define TWM_NVEC_H

#include <sundials/sundials_nvector.h>

/* Points the hot operations of serial vector v (linear sum, scale, const,
 * abs, inv, weighted RMS norm and its local sum of squares) at functions
 * compiled with the project's flags that compute the same bits as SUNDIALS
 * 6.4.1's own; vectors cloned from v afterwards (CVODE's, from the one given
 * to CVodeInit) share them. Leaves v as it is under another SUNDIALS major
 * version or for a vector that is not serial. */
void twm__nvec_fast_ops(N_Vector v);

#endif
