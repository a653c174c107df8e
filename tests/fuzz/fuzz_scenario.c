/* fuzz_scenario: libFuzzer target for scenario files (twp_scenario_parse),
 * taken as a file in config/scenarios/ so that an "extends" of a shipped
 * scenario reads it: no input may crash, leak or trip a sanitizer; a refused
 * file gets a message. */
#include "fuzz.h"

#include "twb_error.h"
#include "twp_scenario.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  static twp_scenario s; /* 40 kB: off the stack */
  char err[512];
  err[0] = '\0';
  int rc = twp_scenario_parse((const char *)data, size, TILTWIN_SOURCE_CONFIG "/scenarios/fuzz.json", NULL, &s,
                              err, sizeof err);
  FUZZ_CHECK(rc == TWB_OK || rc == TWB_EPARSE || rc == TWB_EPHYS || rc == TWB_EIO, "code %d", rc);
  FUZZ_CHECK(rc == TWB_OK || err[0] != '\0', "refused (%s) without a message", twb_strerror(rc));
  FUZZ_CHECK(rc != TWB_OK || (s.n_actions >= 0 && s.n_actions <= TWP_MAX_ACTIONS), "%d actions", s.n_actions);
  FUZZ_CHECK(rc != TWB_OK || (s.ground.shape.n_obstacles >= 0 && s.ground.shape.n_obstacles <= TWM_GROUND_MAX_OBSTACLES),
             "%d obstacles", s.ground.shape.n_obstacles);
  FUZZ_CHECK(rc != TWB_OK || (s.n_faults >= 0 && s.n_faults <= TWP_MAX_FAULTS), "%d faults", s.n_faults);
  return 0;
}
