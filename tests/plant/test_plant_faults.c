/* test_plant_faults: every fault kind changes the plant's log at its onset and
 * not before: each data/fault_KIND.json (fault_base.json plus one fault at
 * 1 s) against the base run, line by line, fault records aside. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "plant_test.h"

#define MAX_LINE 8192
#define ONSET_NS 1000000000LL

static const char *const kinds[] = {"sensor_bias", "sensor_noise", "sensor_freeze", "leg_stall", "leg_weaken",
                                    "leg_collapse", "tyre_loss", "payload_shift", "drop_samples", "delay_samples"};

static int run_to_log(const char *scenario, const char *log)
{
  twp_run_opts o = plant_test_opts(scenario, NULL, NULL);
  o.log_path = log;
  return plant_test_run(&o, NULL);
}

/* The next non-fault line of f into buf (its type in *type: 's'tate, 't'ruth, 'e'vent, 'f'ault seen). */
static int next_line(FILE *f, char *buf, int *saw_fault_start, const char *kind)
{
  while (fgets(buf, MAX_LINE, f) != NULL) {
    cJSON *o = cJSON_Parse(buf);
    const cJSON *type = cJSON_GetObjectItemCaseSensitive(o, "type");
    int fault = cJSON_IsString(type) && strcmp(type->valuestring, "fault") == 0;
    if (fault && saw_fault_start != NULL) {
      const cJSON *k = cJSON_GetObjectItemCaseSensitive(o, "kind"), *e = cJSON_GetObjectItemCaseSensitive(o, "event"),
                  *t = cJSON_GetObjectItemCaseSensitive(o, "t_ns");
      if (cJSON_IsString(k) && strcmp(k->valuestring, kind) == 0 && cJSON_IsString(e) &&
          strcmp(e->valuestring, "start") == 0 && cJSON_IsNumber(t) && (long long)t->valuedouble == ONSET_NS)
        *saw_fault_start = 1;
    }
    cJSON_Delete(o);
    if (!fault)
      return 1;
  }
  return 0;
}

static long long line_time(const char *line)
{
  cJSON *o = cJSON_Parse(line);
  const cJSON *t = cJSON_GetObjectItemCaseSensitive(o, "t_ns");
  long long ns = cJSON_IsNumber(t) ? (long long)t->valuedouble : -1;
  cJSON_Delete(o);
  return ns;
}

/* 0 when the fault log equals the base log before the onset, differs at or
 * after it, and records the onset. */
static int compare(const char *base, const char *faulty, const char *kind)
{
  FILE *a = fopen(base, "r"), *b = fopen(faulty, "r");
  static char la[MAX_LINE], lb[MAX_LINE];
  int saw = 0, rc = -1;
  long long t_diff = -1;
  if (a == NULL || b == NULL)
    goto out;
  for (;;) {
    int ha = next_line(a, la, NULL, kind), hb = next_line(b, lb, &saw, kind);
    if (!ha && !hb)
      break;
    if (ha && hb && strcmp(la, lb) == 0)
      continue;
    t_diff = line_time(hb ? lb : la);
    break;
  }
  printf("%-14s first difference at t = %.3f s (onset 1.000 s), onset recorded: %s\n", kind, 1e-9 * (double)t_diff,
         saw ? "yes" : "no");
  rc = (t_diff >= ONSET_NS && saw) ? 0 : -1;
out:
  if (a != NULL)
    fclose(a);
  if (b != NULL)
    fclose(b);
  return rc;
}

int main(int argc, char **argv)
{
  char scen[1024], log[1024], base_log[1024];
  int fails = 0;
  if (argc != 3) {
    fprintf(stderr, "usage: %s DATA_DIR TMP_DIR\n", argv[0]);
    return 2;
  }
  snprintf(scen, sizeof scen, "%s/fault_base.json", argv[1]);
  snprintf(base_log, sizeof base_log, "%s/fault_base.jsonl", argv[2]);
  if (run_to_log(scen, base_log) != 0)
    return 1;
  for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++) {
    snprintf(scen, sizeof scen, "%s/fault_%s.json", argv[1], kinds[i]);
    snprintf(log, sizeof log, "%s/fault_%s.jsonl", argv[2], kinds[i]);
    if (run_to_log(scen, log) != 0 || compare(base_log, log, kinds[i]) != 0) {
      printf("%s: FAIL\n", kinds[i]);
      fails++;
    }
  }
  return fails == 0 ? 0 : 1;
}
