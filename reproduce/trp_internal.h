/* trp_internal: what the parts of tiltwin-reproduce share (not a public
 * API): the paper's nine situations, the options, each row's plant, model
 * and twin engine results, and the trp__ functions of each part. Functions
 * that can fail say why on stderr and return an exit status: 0, 1 (a run or
 * a write failed) or 2 (bad input). Degrees are rad / TWB_RAD_PER_DEG. */
#ifndef TRP_INTERNAL_H
#define TRP_INTERNAL_H

#include <stddef.h>
#include <stdio.h>

#include "tiltwin.h"
#include "twb_math.h"
#include "trp_excursion.h"
#include "twm_tilt.h"
#include "twm_types.h"
#include "twp_scenario.h"

#define TRP_PROG "tiltwin-reproduce"

#define TRP_NSIT 9
#define TRP_NSERIES 3
#define TRP_NMETHOD 2          /* the side model's methods: CVODE, the fixed 0.1 s step */
#define TRP_TWIN TRP_NMETHOD   /* a row's model[] index of the twin engine */
#define TRP_TYRES (TRP_TWIN + 1) /* a row's model[] index of the free body on its tyres (twm_bounce) */
#define TRP_NMODEL (TRP_TYRES + 1)
#define TRP_NCHANGE (1 + TRP_NMODEL) /* change rates of a row: the plant's, then each model[]'s */

/* Onset of the obstacle strike: the outward tilt rate first above 1 deg/s.
 * Rolling on level ground the plant's tilt rate stays below 1e-5 deg/s;
 * the strike drives it to tens of deg/s within 0.1 s, so any threshold in
 * between finds the same excursion; 1 deg/s is far from both. */
#define TRP_ONSET_RATE (1.0 * TWB_RAD_PER_DEG) /* rad/s */

/* Model trajectory: the most samples the engine keeps (64), spaced a
 * quarter of the paper's 0.1 s step so that the fixed-step method's step
 * ends are samples; the horizon this gives (1.575 s) is five times the
 * plant's time from the start of the free tilt to its peak (about 0.3 s). */
#define TRP_MODEL_NOUT 64
#define TRP_MODEL_SPACING 0.025 /* s */
#define TRP_MODEL_HORIZON (TRP_MODEL_SPACING * (TRP_MODEL_NOUT - 1)) /* s */

#define TRP_RUNS_DIR "runs" /* the CSV runs' folder in the output directory */

/* One situation of the paper and the paper's numbers for it (its "Result
 * comparison" section and Table 1). NAN: the paper gives no number. */
/* A number the paper prints, with its text as printed (digits kept: 133.72,
 * 122.5, 8.0), so the table quotes it and does not round it. */
typedef struct trp_quoted {
  double v;
  const char *text; /* NULL: the paper has no such number */
} trp_quoted;
#define TRP_QUOTE(x) {x, #x}
#define TRP_UNQUOTED {NAN, NULL}

typedef struct trp_situation {
  const char *name;     /* our label */
  const char *file;     /* scenario file in the scenarios directory */
  int series;           /* 1..TRP_NSERIES */
  const char *wording;  /* the paper's wording */
  trp_quoted adams_accel;  /* deg/s^2, paper's ADAMS average angular acceleration */
  trp_quoted adams_peak;   /* deg, paper's ADAMS maximum tilting angle */
  trp_quoted calc_accel;   /* deg/s^2, paper's calculated (dynamic analysis) */
  trp_quoted calc_peak;    /* deg, paper's calculated */
  trp_quoted adams_change; /* %, paper's Table 1 change rate, signed (unquoted for the base) */
  trp_quoted calc_change;  /* %, same, calculation */
} trp_situation;

/* The paper's situations in the table's order (trp_paper.c). */
extern const trp_situation trp__situation[TRP_NSIT];
/* The paper's "average error of the change rate between simulation and
 * calculation" per series, %. */
extern const trp_quoted trp__paper_series_error[TRP_NSERIES];
/* The model methods (TWM_TILT_*) by model[] index, and the JSON and file
 * name keys of model[0..TRP_NMODEL-1]. */
extern const int trp__method[TRP_NMETHOD];
extern const char *const trp__method_key[TRP_NMODEL];

typedef struct trp_options {
  const char *out;       /* output directory or NULL */
  const char *dir;       /* scenarios directory */
  int quick;             /* 1: the first 2 s of each situation */
  int plots;             /* 1: draw the figures with gnuplot (when out is set) */
  int adams;             /* 1: each situation's paper_*_adams.json (the paper's ADAMS tyre) */
  double hump_height;    /* m, the obstacle's height replacing the scenarios' (NaN: theirs) */
  int calibrate;         /* 1: fit hump_height on the no-adjustment run (trp_calibrate.c) */
  char tmp[TWP_PATH_MAX];/* the folder of the scenarios written for hump_height ("" until made) */
  double fitted_peak;    /* deg, the plant's no-adjustment peak at the fitted height (calibrate) */
} trp_options;

/* What one plant run gave. */
typedef struct trp_plant_result {
  twp_scenario sc;               /* the scenario as loaded */
  twm_chassis chassis;           /* its chassis */
  double duration;               /* s, simulated per situation */
  int tipped;                    /* the plant tipped over */
  trp_excursion x;               /* the first excursion (outward positive) */
  double t_contact;              /* s, obstacle contact (onset) */
  double run_peak;               /* rad, largest outward tilt of the whole run (later excursions too) */
  double t_vehicle;              /* s, vehicle time of the free-tilt start (schedule clock) */
  tiltwin_ChassisState start;    /* the sensor state at the free-tilt start */
  double start_com[3];           /* m, the machine's CoM then (PlantTruth, ground frame) */
  int start_contact[4];          /* wheels touching the ground then (PlantTruth) */
  tiltwin_ChassisState *pub;     /* the states published (the scenario's rate) up to the peak, owned */
  double *pub_tv;                /* s, vehicle time of each */
  int pub_n;
  int scan_n;                    /* published samples from contact to peak fed to the twin engine */
  int scan_tracking;             /* ... from which it predicted this excursion */
  int scan_stance;               /* ... which it took for a stance */
  trp_sample *trace;             /* every sample of the run (outward positive), owned */
  int trace_n;
} trp_plant_result;

/* What one model run gave, outward positive about its critical edge. */
typedef struct trp_model_result {
  int edge[2];          /* wheels of the critical edge (from, to) */
  int roll_sign;        /* +1: outward over that edge is a positive roll (to the right), -1: to the left */
  double tilt0;         /* rad, tilt about the edge at the start */
  double rate0;         /* rad/s, tilt rate about the edge at the start */
  double peak;          /* rad, predicted peak tilt, absolute (like tilt0) */
  double stance_peak;   /* rad, the engine's peak_tilt field: relative to the stance through its
                           contacts (NAN for the side model) */
  int tracks;           /* 1: the prediction is about an edge on the tilting side and the tilt rises */
  double t_peak;        /* s after the start */
  double avg_accel;     /* rad/s^2, rate0 / t_peak */
  int tips;             /* predicted to tip over within the horizon */
  int stance;           /* twin engine: it took the state for a stance (no tilt to predict) */
  int in_contact[4];    /* twin engine: wheels it estimated loaded */
  double leg_acc[4];    /* rad/s^2, prescribed leg accelerations given to the model */
  double steer_acc;     /* rad/s^2, prescribed steering acceleration */
  int trace_n;          /* side model: trajectory for the figures */
  twm_tilt_sample trace[TWM_TILT_MAXOUT];
} trp_model_result;

/* Results of a row: model[0..TRP_NMETHOD-1] the model about the tilting
 * side's edge by method, model[TRP_TWIN] the twin engine as it runs (its
 * own edge), model[TRP_TYRES] the free body on its tyres (tyres that slide
 * only: otherwise it does not track). */
typedef struct trp_row {
  const trp_situation *sit;
  trp_plant_result *plant;      /* shared between rows of the same scenario */
  trp_model_result model[TRP_NMODEL];
} trp_row;

/* ---- running (trp_rows.c, trp_plant_run.c, trp_side_run.c, trp_engine_run.c, trp_command.c) */

/* Runs every row: its plant (once per scenario file, into store[0..TRP_NSIT-1],
 * whose traces the caller frees with trp__free_plants), the side model by
 * method and the twin engine. rows zeroed by the caller. Returns 0, 1 or 2. */
int trp__run_rows(trp_row rows[TRP_NSIT], trp_plant_result *store, const trp_options *o);
void trp__free_plants(trp_plant_result *store);

/* Runs the plant of the scenario at path without DDS as fast as it goes,
 * finds its first excursion and, when scan is 1, scans the twin engine over it. Returns 0,
 * 1 (simulation failed) or 2 (bad input). */
int trp__run_plant(const char *path, int quick, int scan, trp_plant_result *p);
/* Frees what trp__run_plant allocated in p (its trace and published states). */
void trp__free_plant(trp_plant_result *p);

/* ---- the tyre mode and the one calibration (trp_calibrate.c) */

/* Situation sit's scenario under o: its shipped file (paper_X_adams.json
 * with o->adams) or, with a hump_height, the file written for it into
 * o->tmp. Returns 0 or 2 (path too long; said on stderr). */
int trp__scenario_path(const trp_options *o, const trp_situation *sit, char *buf, size_t len);
/* Writes one scenario per situation into o->tmp (made on first use):
 * extends the shipped file, every hump at o->hump_height. Returns 0, 1 or 2. */
int trp__write_variants(trp_options *o);
/* Removes what trp__write_variants wrote. */
void trp__remove_variants(trp_options *o);
/* Fits the hump's height on the no-adjustment run alone: the height (m, in
 * *fitted, to 0.5 mm) at which the plant's first excursion peaks at the
 * paper's ADAMS peak tilt (-13.57 deg); *peak the plant's peak there (deg).
 * Leaves o->hump_height at the fit and its variants written. Returns 0, 1
 * (the paper's peak is not reached between 0.05 and 0.6 m: said) or 2. */
int trp__calibrate(trp_options *o, double *fitted, double *peak);
/* One line (NUL-terminated in buf) saying the tyres and the hump of the run o describes. */
void trp__setup_line(const trp_options *o, char *buf, size_t len);

/* The model about the tilting side's edge by method (TWM_TILT_*) from the
 * plant's free-tilt start, and its trajectory for the figures. Returns 0 or 1. */
int trp__run_side_model(const trp_plant_result *p, twm_tilt_solver *sol, int method, trp_model_result *m);

/* The machine as a free multibody on its tyres (twm_bounce) from the
 * plant's free-tilt start and its CoM, its first excursion; with tyres
 * that make lateral force (which it has none of) no run, m->tracks 0.
 * Returns 0 or 1. */
int trp__run_bounce_model(const trp_plant_result *p, trp_model_result *m);

/* The twin engine as it runs: fed the published states before the
 * free-tilt start and then the start state, with the scenario's prescribed
 * accelerations; m from its last estimate (a stance or an unusable state is
 * a result, no prediction, not a failure). Returns 0 or 1. */
int trp__run_engine_at(const trp_plant_result *p, trp_model_result *m);

/* The twin engine fed every published state up to the peak: of those from
 * the contact on, how many predicted this excursion or were a stance
 * (p->scan_*). Returns 0 or 1. */
int trp__scan_engine(trp_plant_result *p);

/* The scenario's prescribed accelerations in force at vehicle time t (s) as
 * the ActuatorCommand of vehicle id (joints without an acceleration hold),
 * and into m->leg_acc and m->steer_acc (rad/s^2). */
void trp__command_at(const twp_scenario *sc, double t, uint32_t id, tiltwin_ActuatorCommand *cmd,
                     trp_model_result *m);

/* ---- derived numbers (trp_analysis.c); degrees, the paper's sign; NAN: no number */

/* The paper's finding for an adjustment against its series' base. */
typedef enum { TRP_NA, TRP_HELPS, TRP_HURTS, TRP_MIXED } trp_verdict;
extern const char *const trp__verdict_name[]; /* by trp_verdict */

/* Verdicts of a row: 0 paper ADAMS, 1 paper calc, 2 plant, 3.. the side
 * model by method, last the free body on its tyres. */
#define TRP_NVERDICT (4 + TRP_NMETHOD)
extern const char *const trp__verdict_key[TRP_NVERDICT];

double trp__plant_accel(const trp_row *r);       /* deg/s^2 */
double trp__plant_peak_signed(const trp_row *r); /* deg */
/* m: 0..TRP_NMETHOD-1 the side model, TRP_TWIN the engine, TRP_TYRES the
 * free body (NAN when it did not track the excursion). */
double trp__model_accel(const trp_row *r, int m);       /* deg/s^2 */
double trp__model_peak_signed(const trp_row *r, int m); /* deg */
/* Change rates of the row's average acceleration against its series' base,
 * %: plant, then model[0..TRP_NMODEL-1]. */
void trp__row_changes(const trp_row *rows, const trp_row *r, double ch[TRP_NCHANGE]);
/* Mean |model change - plant change| over the series' adjusted rows, %. */
double trp__series_error(const trp_row *rows, int series, int m);
void trp__row_verdicts(const trp_row *rows, const trp_row *r, trp_verdict v[TRP_NVERDICT]);
/* The row named name (its first occurrence), or NULL. */
const trp_row *trp__row_named(const trp_row *rows, const char *name);
/* Lifting the tilting side beats shortening the other side by verdict
 * source k: 1, 0, or -1 when a number is missing. */
int trp__lift_beats_shorten(const trp_row *rows, int k);
/* "yes" (b > 0), "no" (0) or "n/a" (b < 0). */
const char *trp__yes_no(int b);

/* ---- output (trp_table.c, trp_markdown.c, trp_json.c, trp_runs.c, trp_figures.c, trp_output.c) */

/* v as "%.Pf" (with a sign when with_sign), or "n/a" when it is not finite. */
#define TRP_CELL 24
void trp__fmt(char c[TRP_CELL], double v, int prec, int with_sign);

/* The table, the series errors and the findings on stdout. */
void trp__print_table(const trp_row *rows, const trp_options *o);
/* The table as Markdown rows (header, alignment, the nine rows) into f. */
void trp__md_table(FILE *f, const trp_row *rows);

int trp__write_markdown(const trp_row *rows, const trp_options *o, const char *path); /* 0 or 1 */
int trp__write_json(const trp_row *rows, const trp_options *o, const char *path);     /* 0 or 1 */
int trp__write_runs(const trp_row *rows, const trp_options *o);                       /* 0 or 1 */
int trp__write_figures(const trp_row *rows, const trp_options *o);                    /* 0 or 1 */

/* runs/NAME_SOURCE.csv (relative to the output directory); source 0 the
 * plant, 1 + m the side model by method. */
void trp__run_csv_name(char *buf, size_t len, const trp_row *r, int source);

/* o->out and its runs folder, made before anything runs. Returns 0 or 2. */
int trp__make_out_dirs(const trp_options *o);
/* Everything into o->out. Returns 0 or 1. */
int trp__write_outputs(const trp_row *rows, const trp_options *o);

/* fopen for writing (NULL, said), fclose that reports a failed write (0 or
 * 1), and DIR/rel into buf (0, or 1 when it does not fit). */
FILE *trp__open_out(const char *path);
int trp__close_out(FILE *f, const char *path);
int trp__out_path(char *buf, size_t len, const char *dir, const char *rel);

#endif
