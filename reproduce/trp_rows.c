/* trp_rows: runs the nine rows: each situation's plant (once per scenario
 * file), the side model by method and the twin engine on its free-tilt start. */
#include <stdlib.h>
#include <string.h>

#include "trp_internal.h"
#include "twb_error.h"

/* Runs the plant of row i, or shares an earlier row's run of the same file. */
static int plant_for_row(trp_row *rows, int i, trp_plant_result *store, const trp_options *o)
{
  char path[TWP_PATH_MAX];
  for (int j = 0; j < i; j++)
    if (strcmp(trp__situation[j].file, trp__situation[i].file) == 0) {
      rows[i].plant = rows[j].plant;
      return 0;
    }
  if (trp__scenario_path(o, &trp__situation[i], path, sizeof path) != 0)
    return 2;
  rows[i].plant = &store[i];
  return trp__run_plant(path, o->quick, 1, &store[i]);
}

int trp__run_rows(trp_row rows[TRP_NSIT], trp_plant_result *store, const trp_options *o)
{
  twm_tilt_solver *sol;
  int rc = twm_tilt_create(&sol);
  if (rc != TWB_OK) {
    fprintf(stderr, TRP_PROG ": model: %s\n", twb_strerror(rc));
    return 1;
  }
  for (int i = 0; i < TRP_NSIT && rc == 0; i++) {
    trp_plant_result *p;
    rows[i].sit = &trp__situation[i];
    if ((rc = plant_for_row(rows, i, store, o)) != 0)
      break;
    p = rows[i].plant;
    for (int m = 0; m < TRP_NMETHOD && rc == 0; m++)
      rc = trp__run_side_model(p, sol, trp__method[m], &rows[i].model[m]);
    if (rc == 0)
      rc = trp__run_engine_at(p, &rows[i].model[TRP_TWIN]);
    if (rc == 0)
      rc = trp__run_bounce_model(p, &rows[i].model[TRP_TYRES]);
  }
  twm_tilt_destroy(sol);
  return rc;
}

void trp__free_plants(trp_plant_result *store)
{
  for (int i = 0; i < TRP_NSIT; i++)
    trp__free_plant(&store[i]);
}
