/* fuzz_calc: libFuzzer target for tiltwin-calc's JSON input: the margins and
 * predict subcommands on the input as stdin text. tools/calc/main.c is a
 * program without a library, so it is compiled in here with its main()
 * renamed. No input may crash, leak, hang or trip a sanitizer; every input
 * ends with exit status 0 (done), 1 (a computation failed) or 2 (bad input).
 * Run with -close_fd_mask=3: the subcommands print their JSON and errors. */
#include "fuzz.h"

#define main calc__main
int calc__main(int argc, char **argv);
#include "main.c"
#undef main

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  char *text = fuzz_text(data, size);
  int rc = cmd_margins(text);
  FUZZ_CHECK(rc == 0 || rc == CALC_FAIL || rc == TWB_CLI_BAD, "margins: exit status %d", rc);
  rc = cmd_predict(text);
  FUZZ_CHECK(rc == 0 || rc == CALC_FAIL || rc == TWB_CLI_BAD, "predict: exit status %d", rc);
  free(text);
  return 0;
}
