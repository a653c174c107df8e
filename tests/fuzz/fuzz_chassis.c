/* fuzz_chassis: libFuzzer target for chassis parameter files
 * (twm_chassis_parse): no input may crash, leak or trip a sanitizer; a
 * refused file gets a message, an accepted one passes the physical checks. */
#include "fuzz.h"

#include "twb_error.h"
#include "twm_chassis.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  twm_chassis c;
  char err[256];
  int rc = twm_chassis_parse((const char *)data, size, "fuzz.json", &c, err, sizeof err);
  if (rc == TWB_ENOMEM)
    return 0;
  FUZZ_CHECK(rc == TWB_OK || rc == TWB_EPARSE || rc == TWB_EPHYS, "code %d", rc);
  FUZZ_CHECK(rc == TWB_OK || err[0] != '\0', "refused (%s) without a message", twb_strerror(rc));
  FUZZ_CHECK(rc != TWB_OK || twm_chassis_validate(&c, NULL, 0) == TWB_OK, "accepted but invalid");
  return 0;
}
