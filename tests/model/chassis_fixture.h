/* chassis_fixture: the cmocka fixture of the tests that run the chassis
 * model: the shipped chassis file and a tilt solver. Include after cmocka.h. */
#ifndef CHASSIS_FIXTURE_H
#define CHASSIS_FIXTURE_H

#include <stdio.h>
#include <stdlib.h>

#include "twm_chassis.h"
#include "twm_tilt.h"

typedef struct fixture {
  twm_chassis c;
  twm_tilt_solver *sol;
} fixture;

static int setup(void **state)
{
  fixture *f = calloc(1, sizeof *f);
  char err[256];
  if (!f)
    return -1;
  if (twm_chassis_load(TILTWIN_SOURCE_DIR "/config/chassis/ecolog570d.json", &f->c, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    free(f);
    return -1;
  }
  if (twm_tilt_create(&f->sol) != TWB_OK) {
    free(f);
    return -1;
  }
  *state = f;
  return 0;
}

static int teardown(void **state)
{
  fixture *f = *state;
  twm_tilt_destroy(f->sol);
  free(f);
  return 0;
}

#endif
