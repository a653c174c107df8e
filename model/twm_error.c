/* twm_error: descriptions of the model library's error codes. */
#include "twm_error.h"

const char *twm_strerror(int code)
{
  switch (code) {
  case TWM_OK: return "success";
  case TWM_EINVAL: return "bad argument";
  case TWM_EPARSE: return "malformed input";
  case TWM_EPHYS: return "physically impossible value";
  case TWM_ENOMEM: return "out of memory";
  case TWM_ESOLVER: return "ODE solver failure";
  case TWM_EGEOM: return "degenerate geometry";
  case TWM_EIO: return "cannot read file";
  default: return "unknown error";
  }
}
