/* fuzz_campaign: libFuzzer target for campaign specs (twc_spec_parse), taken
 * as a file in config/campaigns/ so that the shipped specs' scenario paths
 * resolve: no input may crash, leak or trip a sanitizer; a refused spec gets
 * a message; an accepted one stays within its tables, and its mode check
 * answers. */
#include "fuzz.h"

#include "twb_error.h"
#include "twc_spec.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  static twc_spec s; /* large: off the stack */
  char err[768];
  err[0] = '\0';
  int rc = twc_spec_parse((const char *)data, size, TILTWIN_SOURCE_CONFIG "/campaigns/fuzz.json", &s, err, sizeof err);
  FUZZ_CHECK(rc == TWB_OK || rc == TWB_EPARSE || rc == TWB_EPHYS || rc == TWB_EIO || rc == TWB_ENOMEM, "code %d", rc);
  FUZZ_CHECK(rc == TWB_OK || err[0] != '\0', "refused (%s) without a message", twb_strerror(rc));
  if (rc != TWB_OK)
    return 0;
  FUZZ_CHECK(s.n_scen >= 1 && s.n_scen <= TWC_MAX_SCEN, "%d scenarios", s.n_scen);
  FUZZ_CHECK(s.n_fault >= 1 && s.n_fault <= TWC_MAX_FAULTS, "%d faults", s.n_fault);
  FUZZ_CHECK(s.n_host >= 0 && s.n_host <= TWC_MAX_HOSTS, "%d hosts", s.n_host);
  FUZZ_CHECK(s.n_dist >= 0 && s.n_dist <= TWC_MAX_DIST, "%d network and process faults", s.n_dist);
  for (int i = 0; i < s.n_dist; i++)
    FUZZ_CHECK(s.dist[i].kind != TWC_DIST_NET || (s.dist[i].host >= 0 && s.dist[i].host < s.n_host &&
                                                   s.dist[i].loss >= 0 && s.dist[i].loss <= 100),
               "network fault %d: host %d, loss %g", i, s.dist[i].host, s.dist[i].loss);
  FUZZ_CHECK(twc_spec_check_mode(&s, 1, err, sizeof err) == 0, "dds mode refused an accepted spec: %s", err);
  FUZZ_CHECK((twc_spec_check_mode(&s, 0, err, sizeof err) == 0) == !s.dds_only, "inproc mode check");
  return 0;
}
