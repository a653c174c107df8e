/* twh_buf: the growable text buffer of the HTTP responses. */
#include "twh_buf.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

twh_buf twh_buf_init(void)
{
  return (twh_buf){NULL, 0, 0, false};
}

/* Room for `more` bytes and the NUL; false (failed set) when out of memory. */
static bool reserve(twh_buf *b, size_t more)
{
  if (b->failed)
    return false;
  if (b->len + more + 1 <= b->cap)
    return true;
  size_t cap = b->cap ? b->cap : 256;
  while (cap < b->len + more + 1)
    cap *= 2;
  char *p = realloc(b->p, cap);
  if (p == NULL) {
    b->failed = true;
    return false;
  }
  b->p = p;
  b->cap = cap;
  return true;
}

void twh_buf_put(twh_buf *b, const char *s, size_t n)
{
  if (!reserve(b, n))
    return;
  memcpy(b->p + b->len, s, n);
  b->len += n;
  b->p[b->len] = '\0';
}

void twh_buf_puts(twh_buf *b, const char *s)
{
  twh_buf_put(b, s, strlen(s));
}

void twh_buf_printf(twh_buf *b, const char *fmt, ...)
{
  va_list ap;
  char small[256];
  va_start(ap, fmt);
  int n = vsnprintf(small, sizeof small, fmt, ap);
  va_end(ap);
  if (n < 0)
    return;
  if ((size_t)n < sizeof small) {
    twh_buf_put(b, small, (size_t)n);
    return;
  }
  if (!reserve(b, (size_t)n))
    return;
  va_start(ap, fmt);
  vsnprintf(b->p + b->len, (size_t)n + 1, fmt, ap);
  va_end(ap);
  b->len += (size_t)n;
}

void twh_buf_json_str(twh_buf *b, const char *s)
{
  twh_buf_put(b, "\"", 1);
  for (const unsigned char *c = (const unsigned char *)s; *c != '\0'; c++) {
    if (*c == '"' || *c == '\\')
      twh_buf_printf(b, "\\%c", *c);
    else if (*c < 0x20)
      twh_buf_printf(b, "\\u%04x", *c);
    else
      twh_buf_put(b, (const char *)c, 1);
  }
  twh_buf_put(b, "\"", 1);
}

void twh_buf_json_num(twh_buf *b, double x)
{
  if (isfinite(x))
    twh_buf_printf(b, "%.9g", x);
  else
    twh_buf_puts(b, "null");
}

void twh_buf_json_short(twh_buf *b, double x)
{
  if (isfinite(x))
    twh_buf_printf(b, "%.5g", x);
  else
    twh_buf_puts(b, "null");
}

void twh_buf_reset(twh_buf *b)
{
  b->len = 0;
  b->failed = false;
  if (b->p != NULL)
    b->p[0] = '\0';
}

char *twh_buf_take(twh_buf *b)
{
  char *p = b->p;
  *b = twh_buf_init();
  return p;
}

void twh_buf_free(twh_buf *b)
{
  free(b->p);
  *b = twh_buf_init();
}
