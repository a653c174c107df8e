/* sys_jlines: the JSON-lines files of a system test run (plant log, monitor
 * alerts, sys_rec recordings, the twin's counters) read into memory. */
#include "sys_check.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void jl_free(jlines *j)
{
  for (size_t i = 0; i < j->n; i++)
    cJSON_Delete(j->v[i]);
  free(j->v);
  j->v = NULL;
  j->n = j->cap = 0;
}

static int jl_push(jlines *j, cJSON *o)
{
  if (j->n == j->cap) {
    size_t cap = j->cap ? 2 * j->cap : 256;
    cJSON **v = realloc(j->v, cap * sizeof *v);
    if (v == NULL)
      return -1;
    j->v = v;
    j->cap = cap;
  }
  j->v[j->n++] = o;
  return 0;
}

int jl_read(const char *path, jlines *j)
{
  FILE *f = fopen(path, "r");
  char *line = NULL;
  size_t cap = 0;
  int rc = 0;
  memset(j, 0, sizeof *j);
  if (f == NULL) {
    fprintf(stderr, "sys_check: %s: cannot open: %s\n", path, strerror(errno));
    return -1;
  }
  while (rc == 0 && getline(&line, &cap, f) >= 0) {
    if (line[0] != '{')
      continue;
    cJSON *o = cJSON_Parse(line);
    if (cJSON_IsObject(o))
      rc = jl_push(j, o);
    else
      cJSON_Delete(o);
  }
  free(line);
  fclose(f);
  if (rc != 0) {
    fprintf(stderr, "sys_check: %s: out of memory\n", path);
    jl_free(j);
  }
  return rc;
}

double jl_num(const cJSON *o, const char *key)
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, key);
  return cJSON_IsNumber(it) ? it->valuedouble : NAN; /* cJSON writes NaN as null */
}

const char *jl_str(const cJSON *o, const char *key)
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, key);
  return cJSON_IsString(it) ? it->valuestring : "";
}

/* n numbers of array `key` into v; missing or null entries become NaN. */
void jl_vec(const cJSON *o, const char *key, double *v, int n)
{
  const cJSON *a = cJSON_GetObjectItemCaseSensitive(o, key);
  for (int i = 0; i < n; i++) {
    const cJSON *e = cJSON_IsArray(a) ? cJSON_GetArrayItem(a, i) : NULL;
    v[i] = cJSON_IsNumber(e) ? e->valuedouble : NAN;
  }
}
