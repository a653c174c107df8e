/* fuzz.h: what every libFuzzer target here shares: the entry points libFuzzer
 * calls, and the input as a NUL-terminated copy. */
#ifndef TILTWIN_FUZZ_H
#define TILTWIN_FUZZ_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Called by libFuzzer once per input; returns 0. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
/* Called by libFuzzer once before the first input (where a target needs it). */
int LLVMFuzzerInitialize(int *argc, char ***argv);

/* The size bytes at data with a NUL after them, malloc'd (caller frees);
 * aborts when out of memory. */
static inline char *fuzz_text(const uint8_t *data, size_t size)
{
  char *t = malloc(size + 1);
  if (t == NULL)
    abort();
  memcpy(t, data, size);
  t[size] = '\0';
  return t;
}

/* A broken invariant: says which on stderr and aborts, so libFuzzer keeps the input. */
#define FUZZ_CHECK(cond, ...)                                      \
  do {                                                             \
    if (!(cond)) {                                                 \
      fprintf(stderr, "fuzz check failed: %s: ", #cond);           \
      fprintf(stderr, __VA_ARGS__);                                \
      fputc('\n', stderr);                                         \
      abort();                                                     \
    }                                                              \
  } while (0)

#endif
