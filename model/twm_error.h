/* twm_error: names of the model library's error codes. */
#ifndef TWM_ERROR_H
#define TWM_ERROR_H

#include "twm_types.h"

/* A short static description of a TWM_* code ("bad argument", ...). */
const char *twm_strerror(int code);

#endif
