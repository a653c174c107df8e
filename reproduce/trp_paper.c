/* trp_paper: the source paper's nine situations and its published numbers,
 * and the model methods tiltwin-reproduce compares with them. */
#include <math.h>

#include "trp_internal.h"

const trp_situation trp__situation[TRP_NSIT] = {
#define Q TRP_QUOTE
#define NONE TRP_UNQUOTED
  {"none", "paper_obstacle.json", 1, "tilting without adjustment", Q(133.72), Q(-13.57), Q(126.44), Q(-10.19), NONE,
   NONE},
  {"tilt_lift", "paper_tilt_lift.json", 1, "lifting the tilting-side legs at 60 deg/s^2", Q(146.41), Q(-12.63),
   Q(136.10), Q(-9.12), Q(9.49), Q(7.64)},
  {"tilt_shorten", "paper_tilt_shorten.json", 1, "shortening the tilting-side legs at 60 deg/s^2", Q(122.5),
   Q(-14.84), Q(112.10), Q(-11.55), Q(-8.39), Q(-11.34)},
  {"none", "paper_obstacle.json", 2, "tilting without adjustment", Q(133.72), Q(-13.57), Q(126.44), Q(-10.19), NONE,
   NONE},
  {"other_lift", "paper_other_lift.json", 2, "lifting the other-side legs at 60 deg/s^2", Q(128.97), Q(-13.77),
   Q(121.35), Q(-10.32), Q(-3.55), Q(-4.03)},
  {"other_shorten", "paper_other_shorten.json", 2, "shortening the other-side legs at 60 deg/s^2", Q(136.81),
   Q(-13.38), Q(130.45), Q(-10.13), Q(2.31), Q(3.17)},
  {"none", "paper_obstacle.json", 3, "tilting without adjustment", Q(133.72), Q(-13.57), Q(126.44), Q(-10.19), NONE,
   NONE},
  {"steer_toward", "paper_steer_toward.json", 3, "turning to the tilting side at 30 deg/s^2", Q(139.03), Q(-13.32),
   Q(136.55), Q(-9.44), Q(3.91), Q(8.0)},
  {"steer_away", "paper_steer_away.json", 3, "turning off the tilting side at 30 deg/s^2", Q(124.08), Q(-14.69),
   Q(115.48), Q(-10.93), Q(-7.21), Q(-8.67)},
};

const trp_quoted trp__paper_series_error[TRP_NSERIES] = {Q(2.4), Q(0.67), Q(2.75)};
#undef Q
#undef NONE

const int trp__method[TRP_NMETHOD] = {TWM_TILT_CVODE, TWM_TILT_FIXED};
const char *const trp__method_key[TRP_NMODEL] = {"model_cvode", "model_fixed", "twin_engine", "model_tyres"};
