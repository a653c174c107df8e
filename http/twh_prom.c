/* twh_prom: the Prometheus text exposition format and fixed-bucket histograms. */
#include "twh_prom.h"

#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "twb_error.h"

/* s with backslash and newline escaped, and the double quote too in a label
 * value; most values need none and go in one piece. */
static void put_escaped(twh_buf *b, const char *s, int quote)
{
  size_t plain = strcspn(s, quote ? "\\\n\"" : "\\\n");
  twh_buf_put(b, s, plain);
  for (s += plain; *s != '\0'; s++) {
    if (*s == '\\')
      twh_buf_put(b, "\\\\", 2);
    else if (*s == '\n')
      twh_buf_put(b, "\\n", 2);
    else if (*s == '"' && quote)
      twh_buf_put(b, "\\\"", 2);
    else
      twh_buf_put(b, s, 1);
  }
}

void twh_prom_family(twh_buf *b, const char *name, const char *type, const char *help)
{
  twh_buf_printf(b, "# HELP %s ", name);
  put_escaped(b, help, 0);
  twh_buf_printf(b, "\n# TYPE %s %s\n", name, type);
}

static void put_name(twh_buf *b, const char *name, const twh_label *labels, size_t nlabels)
{
  twh_buf_puts(b, name);
  if (nlabels == 0)
    return;
  twh_buf_put(b, "{", 1);
  for (size_t i = 0; i < nlabels; i++) {
    if (i > 0)
      twh_buf_put(b, ",", 1);
    twh_buf_puts(b, labels[i].name);
    twh_buf_put(b, "=\"", 2);
    put_escaped(b, labels[i].value, 1);
    twh_buf_put(b, "\"", 1);
  }
  twh_buf_put(b, "}", 1);
}

static void put_value(twh_buf *b, double v)
{
  if (isnan(v))
    twh_buf_puts(b, " NaN\n");
  else if (isinf(v))
    twh_buf_puts(b, v > 0 ? " +Inf\n" : " -Inf\n");
  else
    twh_buf_printf(b, " %.9g\n", v);
}

void twh_prom_sample(twh_buf *b, const char *name, const twh_label *labels, size_t nlabels, double value)
{
  put_name(b, name, labels, nlabels);
  put_value(b, value);
}

void twh_prom_count(twh_buf *b, const char *name, const twh_label *labels, size_t nlabels, uint64_t value)
{
  char digits[24], *p = digits + sizeof digits;
  put_name(b, name, labels, nlabels);
  *--p = '\n'; /* by hand: the /metrics of a large fleet is mostly these (printf was most of its cost) */
  do
    *--p = (char)('0' + value % 10);
  while ((value /= 10) > 0);
  *--p = ' ';
  twh_buf_put(b, p, (size_t)(digits + sizeof digits - p));
}

void twh_prom_counter(twh_buf *b, const char *name, const char *help, uint64_t value)
{
  twh_prom_family(b, name, "counter", help);
  twh_prom_count(b, name, NULL, 0, value);
}

void twh_prom_gauge(twh_buf *b, const char *name, const char *help, double value)
{
  twh_prom_family(b, name, "gauge", help);
  twh_prom_sample(b, name, NULL, 0, value);
}

int twh_hist_init(twh_hist *h, const double *le, size_t n)
{
  memset(h, 0, sizeof *h);
  if (n == 0 || n > TWH_HIST_MAX)
    return TWB_EINVAL;
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(le[i]) || (i > 0 && le[i] <= le[i - 1]))
      return TWB_EINVAL;
    h->le[i] = le[i];
  }
  h->n = n;
  return 0;
}

void twh_hist_observe(twh_hist *h, double x)
{
  size_t i = 0;
  if (isnan(x))
    return;
  while (i < h->n && x > h->le[i])
    i++;
  h->in[i]++;
  h->count++;
  h->sum += x;
}

void twh_hist_add(twh_hist *sum, const twh_hist *h)
{
  for (size_t i = 0; i <= h->n && i <= TWH_HIST_MAX; i++)
    sum->in[i] += h->in[i];
  sum->count += h->count;
  sum->sum += h->sum;
}

void twh_prom_histogram(twh_buf *b, const char *name, const char *help, const twh_hist *h)
{
  char bucket[128], le[32];
  uint64_t cum = 0;
  snprintf(bucket, sizeof bucket, "%s_bucket", name);
  twh_prom_family(b, name, "histogram", help);
  for (size_t i = 0; i < h->n; i++) {
    cum += h->in[i];
    snprintf(le, sizeof le, "%.9g", h->le[i]);
    twh_prom_count(b, bucket, &(twh_label){"le", le}, 1, cum);
  }
  twh_prom_count(b, bucket, &(twh_label){"le", "+Inf"}, 1, h->count);
  twh_buf_printf(b, "%s_sum", name);
  put_value(b, h->sum);
  twh_buf_printf(b, "%s_count %" PRIu64 "\n", name, h->count);
}
