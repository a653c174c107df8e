/* twb_error: descriptions of the project's error codes. */
#include "twb_error.h"

const char *twb_strerror(int code)
{
  switch (code) {
  case TWB_OK: return "success";
  case TWB_EINVAL: return "bad argument";
  case TWB_EPARSE: return "malformed input";
  case TWB_EPHYS: return "physically impossible value";
  case TWB_ENOMEM: return "out of memory";
  case TWB_ESOLVER: return "ODE solver failure";
  case TWB_EGEOM: return "degenerate geometry";
  case TWB_EIO: return "input/output error";
  case TWB_EODE: return "the multibody simulation failed";
  case TWB_EBUSY: return "locked by another process";
  case TWB_ENOONSET: return "no tilt: the outward tilt rate never exceeds the onset threshold";
  case TWB_ENOPEAK: return "no tilt peak before the end of the run";
  case TWB_EDATA: return "non-finite sample or time not increasing";
  case TWB_EDDS: return "DDS failure";
  case TWB_EREJECTED: return "sample rejected by the validator";
  default: return "unknown error";
  }
}
