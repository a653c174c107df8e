/* trp_paper: the source paper's nine situations and its published numbers,
 * and the model methods tiltwin-reproduce compares with them. */
#include <math.h>

#include "trp_internal.h"

const trp_situation trp__situation[TRP_NSIT] = {
  {"none", "paper_obstacle.json", 1, "tilting without adjustment", 133.72, -13.57, 126.44, -10.19, NAN, NAN},
  {"tilt_lift", "paper_tilt_lift.json", 1, "lifting the tilting-side legs at 60 deg/s^2", 146.41, -12.63, 136.10,
   -9.12, 9.49, 7.64},
  {"tilt_shorten", "paper_tilt_shorten.json", 1, "shortening the tilting-side legs at 60 deg/s^2", 122.5, -14.84,
   112.10, -11.55, -8.39, -11.34},
  {"none", "paper_obstacle.json", 2, "tilting without adjustment", 133.72, -13.57, 126.44, -10.19, NAN, NAN},
  {"other_lift", "paper_other_lift.json", 2, "lifting the other-side legs at 60 deg/s^2", 128.97, -13.77, 121.35,
   -10.32, -3.55, -4.03},
  {"other_shorten", "paper_other_shorten.json", 2, "shortening the other-side legs at 60 deg/s^2", 136.81, -13.38,
   130.45, -10.13, 2.31, 3.17},
  {"none", "paper_obstacle.json", 3, "tilting without adjustment", 133.72, -13.57, 126.44, -10.19, NAN, NAN},
  {"steer_toward", "paper_steer_toward.json", 3, "turning to the tilting side at 30 deg/s^2", 139.03, -13.32,
   136.55, -9.44, 3.91, 8.0},
  {"steer_away", "paper_steer_away.json", 3, "turning off the tilting side at 30 deg/s^2", 124.08, -14.69, 115.48,
   -10.93, -7.21, -8.67},
};

const double trp__paper_series_error[TRP_NSERIES] = {2.4, 0.67, 2.75};

const int trp__method[TRP_NMETHOD] = {TWM_TILT_CVODE, TWM_TILT_FIXED};
const char *const trp__method_key[TRP_NMETHOD + 1] = {"model_cvode", "model_fixed", "twin_engine"};
