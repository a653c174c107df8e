/* sys_check.h: what sys_check's source files share: the JSON-lines files of
 * a system test run (plant log, monitor alerts, sys_rec recordings, the
 * twin's counters) read into memory, their accessors, and the compare
 * command (sys_compare.c). */
#ifndef SYS_CHECK_H
#define SYS_CHECK_H

#include <stddef.h>

#include <cjson/cJSON.h>

/* Every line of a JSON-lines file that parses as an object (others skipped). */
typedef struct jlines {
  cJSON **v;
  size_t n, cap;
} jlines;

/* Reads path into j (j's old contents are not freed). 0, or -1 after a
 * one-line message on stderr ("sys_check: PATH: cannot open: ..."). */
int jl_read(const char *path, jlines *j);

/* Frees what jl_read made; j is empty afterwards. */
void jl_free(jlines *j);

/* The number o.key, NaN when missing or not a number (cJSON writes NaN as null). */
double jl_num(const cJSON *o, const char *key);

/* The string o.key, "" when missing or not a string. */
const char *jl_str(const cJSON *o, const char *key);

/* n numbers of array o.key into v; missing or null entries become NaN. */
void jl_vec(const cJSON *o, const char *key, double *v, int n);

/* compare NAME PLANT_LOG REC_LOG: the recorded estimates against the plant's
 * truth; tolerances tol[0] p95 of |static margin error| (m), tol[1] p95 of
 * the axis angle (rad), tol[2] p95 of the axis offset near the CoM (m),
 * tol[3] least fraction of samples with the same wheels carrying load.
 * Prints the numbers; 0 when all hold, 1 when one does not, 2 on bad input. */
int sys_compare(const char *name, const char *plant_path, const char *rec_path, const double tol[4]);

#endif
