/* twmon_report: the running statistics, the console view line and the summary. */
#include "twmon_core.h"

#include <math.h>

#include "twb_math.h"
#include "twmon_internal.h"

void twmon__run_add(twmon_running *r, double x)
{
  r->n++;
  r->sum += x;
  r->sumsq += x * x;
  if (fabs(x) > r->max_abs)
    r->max_abs = fabs(x);
}

/* Active alert kinds of v as "A,B" (or "ok") in buf; returns 1 when any. */
static int state_text(const twmon_vehicle *v, char *buf, size_t n)
{
  size_t used = 0;
  int any = 0;
  buf[0] = '\0';
  for (int k = 0; k < TWMON_NKINDS; k++) {
    if (!v->slot[k].h.active)
      continue;
    int w = snprintf(buf + used, n - used, "%s%s", any ? "," : "", twmon_kind_name(k));
    if (w < 0 || (size_t)w >= n - used)
      break;
    used += (size_t)w;
    any = 1;
  }
  if (!any)
    snprintf(buf, n, "ok");
  return any;
}

int twmon_view_line(const twmon *m, size_t i, char *buf, size_t buflen, int *has_alert)
{
  if (i >= m->n)
    return TWB_EINVAL;
  const twmon_vehicle *v = m->v[i];
  char st[96], tilt[48] = "tilt     --", margin[96] = "margin --";
  int any = state_text(v, st, sizeof st);
  if (has_alert != NULL)
    *has_alert = any;
  if (v->have_tilt)
    snprintf(tilt, sizeof tilt, "tilt %+6.2f deg %+6.2f deg/s", v->tilt * TWB_DEG_PER_RAD,
             v->tilt_rate * TWB_DEG_PER_RAD);
  if (v->est.valid)
    snprintf(margin, sizeof margin, "margin %6.3f m  dem %9.3g J  fa %9.3g N m", v->est.static_margin, v->est.dem,
             v->est.fa);
  snprintf(buf, buflen, "vehicle %6u  %-30s  %-46s  %s", v->id, tilt, margin, st);
  return 0;
}

static void print_running(FILE *f, const char *name, const char *unit, const twmon_running *r)
{
  if (r->n == 0) {
    fprintf(f, "  %s: no samples\n", name);
    return;
  }
  double mean = r->sum / (double)r->n;
  fprintf(f, "  %s: n=%llu mean=%.4g rms=%.4g max|.|=%.4g %s\n", name, (unsigned long long)r->n, mean,
          sqrt(r->sumsq / (double)r->n), r->max_abs, unit);
}

/* " reason=n" for every reason with rejections in by[]. */
static void print_by_reason(FILE *f, const uint64_t by[TW_VAL_COUNT])
{
  for (int r = 0; r < TW_VAL_COUNT; r++)
    if (by[r] > 0)
      fprintf(f, " %s=%llu", tw_val_name((tw_val_result)r), (unsigned long long)by[r]);
}

/* Rejections over all reasons. */
static uint64_t sum_of(const uint64_t by[TW_VAL_COUNT])
{
  uint64_t total = 0;
  for (int r = 0; r < TW_VAL_COUNT; r++)
    total += by[r];
  return total;
}

static void print_rejections(FILE *f, const twmon_stats *s)
{
  fprintf(f, "  states: %llu accepted, %llu rejected", (unsigned long long)s->states,
          (unsigned long long)sum_of(s->states_rejected));
  print_by_reason(f, s->states_rejected);
  fprintf(f, ", %llu plant restarts\n", (unsigned long long)s->plant_restarts);
  fprintf(f, "  estimates: %llu accepted, %llu rejected", (unsigned long long)s->estimates,
          (unsigned long long)sum_of(s->estimates_rejected));
  print_by_reason(f, s->estimates_rejected);
  fprintf(f, ", %llu after their vehicle left, %llu handed to another twin (%llu repeated at a handover)"
             "; truths: %llu\n",
          (unsigned long long)s->estimates_after_leave, (unsigned long long)s->twin_handovers,
          (unsigned long long)s->handover_repeats, (unsigned long long)s->truths);
}

void twmon_summary_print(const twmon *m, FILE *f)
{
  const twmon_stats *s = &m->st;
  fprintf(f, "tiltwin-monitor %u summary: %zu vehicles (%llu evicted after %g s of silence), next alert id %llu\n",
          m->cfg.monitor_id, m->n, (unsigned long long)s->evicted, m->cfg.evict_after,
          (unsigned long long)m->next_id);
  print_rejections(f, s);
  for (int k = 0; k < TWMON_NKINDS; k++)
    fprintf(f, "  alerts %-12s raised=%llu cleared=%llu active=%zu\n", twmon_kind_name(k),
            (unsigned long long)s->raised[k], (unsigned long long)s->cleared[k], twmon_active_count(m, k));
  fprintf(f, "  alert events not recorded (retried): %llu\n", (unsigned long long)s->emit_failures);
  fprintf(f, "  ground impacts (tilt residual restarted): %llu\n", (unsigned long long)s->impacts);
  print_running(f, "tilt residual", "rad", &s->res_angle);
  print_running(f, "tilt-rate residual", "rad/s", &s->res_rate);
  print_running(f, "low-passed tilt residual", "rad", &s->res_angle_lp);
  print_running(f, "low-passed tilt-rate residual", "rad/s", &s->res_rate_lp);
  print_running(f, "low-passed gyro-attitude residual", "rad/s", &s->res_kin_lp);
  if (s->truths > 0) {
    fprintf(f, "  validation: %llu estimates against the truth, the same axis wheels in %llu\n",
            (unsigned long long)s->val_compared, (unsigned long long)s->val_same_axis);
    print_running(f, "validation axis angle (same wheels)", "rad", &s->val_axis_angle);
    print_running(f, "validation axis distance (same wheels)", "m", &s->val_axis_dist);
    print_running(f, "validation static margin error", "m", &s->val_margin);
  }
}
