/* fuzz_topic: libFuzzer target for tiltwin-topic's decoder of recorded
 * samples (tools/topic/twtp_cdr.c), which play and export run on every
 * message of a file someone hands them. The first byte picks the topic, the
 * rest is the message's data. No input may crash, leak or trip a sanitizer;
 * an accepted one serializes (twtp_cdr_encode) to bytes that decode again,
 * to bytes of the same size. */
#include "fuzz.h"

#include <dds/dds.h>

#include "twb_error.h"
#include "twtp.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size < 1)
    return 0;
  tw_topic_id id = (tw_topic_id)(data[0] % TW_TOPIC_COUNT);
  const dds_topic_descriptor_t *desc = tw_topic_descriptor(id);
  void *sample = calloc(1, desc->m_size), *again = calloc(1, desc->m_size);
  FUZZ_CHECK(sample != NULL && again != NULL, "out of memory");
  if (twtp_cdr_decode(id, data + 1, size - 1, sample) == 0) {
    unsigned char *bytes, *bytes2;
    size_t n, n2;
    FUZZ_CHECK(twtp_cdr_encode(id, sample, &bytes, &n) == 0, "an accepted sample does not serialize");
    FUZZ_CHECK(twtp_cdr_decode(id, bytes, n, again) == 0, "a serialized sample does not decode");
    FUZZ_CHECK(twtp_cdr_encode(id, again, &bytes2, &n2) == 0 && n2 == n && memcmp(bytes, bytes2, n) == 0,
               "a sample does not survive a second round trip");
    free(bytes);
    free(bytes2);
    dds_sample_free(again, desc, DDS_FREE_CONTENTS);
    dds_sample_free(sample, desc, DDS_FREE_CONTENTS);
  }
  free(again);
  free(sample);
  return 0;
}
