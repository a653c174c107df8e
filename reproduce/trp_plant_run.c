/* trp_plant_run: one situation's plant run (the ODE plant without DDS, as
 * fast as it goes), its first excursion, and the twin engine scanned over
 * the published samples of that excursion. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "trp_internal.h"
#include "twb_error.h"
#include "twm_chassis.h"
#include "twp_run.h"

/* --quick simulates the first 2 s of each situation (the excursion of every
 * paper_* scenario peaks before 1 s); the full run is the scenario's. */
#define QUICK_DURATION 2.0 /* s */

/* Collects the plant's samples: tilt outward positive, the sensor state and
 * the vehicle's clock of each. */
typedef struct collector {
  int side;                  /* +1: tilting left (negative roll), -1: right */
  int n, cap, oom;
  trp_sample *s;
  tiltwin_ChassisState *st;
  double *tv;                /* s, vehicle time */
  unsigned char *contact;    /* bit k: wheel k touches (PlantTruth.in_contact) */
  double (*com)[3];          /* m, the CoM (PlantTruth) */
} collector;

/* Doubles the collector's room; 0 or TWB_ENOMEM (what was kept stays). */
static int collector_grow(collector *c)
{
  int cap = c->cap ? 2 * c->cap : 1024;
  trp_sample *s = realloc(c->s, (size_t)cap * sizeof *s);
  if (s == NULL)
    return TWB_ENOMEM;
  c->s = s;
  tiltwin_ChassisState *st = realloc(c->st, (size_t)cap * sizeof *st);
  if (st == NULL)
    return TWB_ENOMEM;
  c->st = st;
  double *tv = realloc(c->tv, (size_t)cap * sizeof *tv);
  if (tv == NULL)
    return TWB_ENOMEM;
  c->tv = tv;
  unsigned char *ct = realloc(c->contact, (size_t)cap * sizeof *ct);
  if (ct == NULL)
    return TWB_ENOMEM;
  c->contact = ct;
  double(*com)[3] = realloc(c->com, (size_t)cap * sizeof *com);
  if (com == NULL)
    return TWB_ENOMEM;
  c->com = com;
  c->cap = cap;
  return 0;
}

static void collector_free(collector *c)
{
  free(c->s);
  free(c->st);
  free(c->tv);
  free(c->contact);
  free(c->com);
}

static void on_sample(void *user, const tiltwin_ChassisState *st, const tiltwin_PlantTruth *tr, const twp_vehicle *v)
{
  collector *c = user;
  if (st == NULL || c->oom)
    return;
  if (c->n == c->cap && collector_grow(c) != 0) {
    c->oom = 1;
    return;
  }
  /* Plant roll is positive with the left side up (tilting right). */
  c->s[c->n].t = (double)tr->t_ns * 1e-9;
  c->s[c->n].tilt = -c->side * tr->tilt_angle;
  c->s[c->n].rate = -c->side * tr->tilt_rate;
  c->st[c->n] = *st;
  c->tv[c->n] = twp_vehicle_time(v);
  memcpy(c->com[c->n], tr->com, sizeof c->com[0]);
  c->contact[c->n] = 0;
  for (int k = 0; k < 4; k++)
    c->contact[c->n] |= (unsigned char)(tr->in_contact[k] ? 1u << k : 0u);
  c->n++;
}

/* Sample rate: every ODE step, at most 1000 Hz (twp_run's limit). */
static double sample_rate(double step)
{
  double k = ceil(1.0 / (1000.0 * step) - 1e-9);
  return 1.0 / ((k < 1.0 ? 1.0 : k) * step);
}

/* Loads the scenario and its chassis. Returns 0 or 2 (bad file, said on stderr). */
static int load_inputs(const char *path, trp_plant_result *p)
{
  char err[600];
  if (twp_scenario_load(path, NULL, &p->sc, err, sizeof err) != 0) {
    fprintf(stderr, TRP_PROG ": %s\n", err);
    return 2;
  }
  if (twm_chassis_load(p->sc.chassis, &p->chassis, err, sizeof err) != 0) {
    fprintf(stderr, TRP_PROG ": %s\n", err);
    return 2;
  }
  return 0;
}

/* Finds the excursion in the collected samples and keeps its start state.
 * Returns 0 or 1 (said on stderr). */
static int analyse_plant(const collector *c, trp_plant_result *p)
{
  int rc = trp_excursion_find(c->s, c->n, TRP_ONSET_RATE, &p->x);
  if (rc != 0) {
    fprintf(stderr, TRP_PROG ": %s: plant: %s\n", p->sc.path, twb_strerror(rc));
    return 1;
  }
  p->t_contact = c->s[p->x.contact].t;
  p->run_peak = c->s[0].tilt;
  for (int i = 1; i < c->n; i++)
    p->run_peak = fmax(p->run_peak, c->s[i].tilt);
  p->t_vehicle = c->tv[p->x.start];
  p->start = c->st[p->x.start];
  memcpy(p->start_com, c->com[p->x.start], sizeof p->start_com);
  for (int k = 0; k < 4; k++)
    p->start_contact[k] = (c->contact[p->x.start] >> k) & 1u;
  return 0;
}

/* The states the plant published (the scenario's rate, from its first
 * sample) up to the first excursion's peak, for the twin engine. Returns 0
 * or 1 (said on stderr). */
static int keep_published(const collector *c, trp_plant_result *p)
{
  int every = (int)lround(1.0 / (p->sc.rate * (c->s[1].t - c->s[0].t))), n = 0;
  every = every > 0 ? every : 1;
  p->pub = malloc((size_t)(c->n / every + 1) * sizeof *p->pub);
  p->pub_tv = malloc((size_t)(c->n / every + 1) * sizeof *p->pub_tv);
  if (p->pub == NULL || p->pub_tv == NULL) {
    fprintf(stderr, TRP_PROG ": %s: out of memory for the published states\n", p->sc.path);
    return 1;
  }
  for (int i = 0; i < c->n && c->s[i].t < p->x.t_peak; i += every, n++) {
    p->pub[n] = c->st[i];
    p->pub_tv[n] = c->tv[i];
  }
  p->pub_n = n;
  return 0;
}

int trp__run_plant(const char *path, int quick, int scan, trp_plant_result *p)
{
  twp_run_opts o;
  twp_run_stats stats;
  collector c = {0};
  char err[600];
  int rc = load_inputs(path, p);
  if (rc != 0)
    return rc;
  c.side = p->sc.tilting_side;
  twp_run_opts_default(&o);
  o.scenario = path;
  o.use_dds = 0;
  o.realtime = 0;
  o.fleet = 1;
  o.rate = sample_rate(p->sc.step);
  o.duration = quick ? fmin(QUICK_DURATION, p->sc.duration) : 0.0;
  p->duration = quick ? o.duration : p->sc.duration;
  o.on_sample = on_sample;
  o.user = &c;
  rc = twp_run(&o, &stats, err, sizeof err);
  if (rc != TWP_RUN_OK) {
    fprintf(stderr, TRP_PROG ": %s: plant: %s\n", path, err);
    goto free_samples;
  }
  if (c.oom) {
    fprintf(stderr, TRP_PROG ": %s: out of memory for the samples\n", path);
    rc = 1;
    goto free_samples;
  }
  p->tipped = stats.tipped > 0;
  rc = analyse_plant(&c, p);
  if (rc == 0)
    rc = keep_published(&c, p);
  if (rc == 0 && scan)
    rc = trp__scan_engine(p);
  p->trace = c.s; /* the run's history is kept for the CSV and the figures */
  p->trace_n = c.n;
  c.s = NULL;
free_samples:
  collector_free(&c);
  return rc;
}

void trp__free_plant(trp_plant_result *p)
{
  free(p->trace);
  free(p->pub);
  free(p->pub_tv);
  p->trace = NULL;
  p->pub = NULL;
  p->pub_tv = NULL;
}
