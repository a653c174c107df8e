/* twh_buf: a growable text buffer the HTTP handlers write responses into
 * (exposition, JSON, SSE events); a failed allocation is sticky, so a
 * writer checks once at the end instead of after every piece. */
#ifndef TWH_BUF_H
#define TWH_BUF_H

#include <stdbool.h>
#include <stddef.h>

typedef struct twh_buf {
  char *p;     /* NUL-terminated text (NULL while empty) */
  size_t len;  /* bytes, without the NUL */
  size_t cap;  /* bytes allocated */
  bool failed; /* an allocation failed: the text is cut short */
} twh_buf;

/* An empty buffer (no allocation yet). */
twh_buf twh_buf_init(void);

/* Appends n bytes of s; appends printf-formatted text. On out of memory the
 * buffer keeps what it had and sets failed. */
void twh_buf_put(twh_buf *b, const char *s, size_t n);
void twh_buf_puts(twh_buf *b, const char *s);
void twh_buf_printf(twh_buf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Appends s as a JSON string (quotes and escapes included). */
void twh_buf_json_str(twh_buf *b, const char *s);

/* Appends x as a JSON number (9 significant digits; twh_buf_json_short: 5,
 * for displays), or null when it is not finite (JSON has no NaN). */
void twh_buf_json_num(twh_buf *b, double x);
void twh_buf_json_short(twh_buf *b, double x);

/* Empties the buffer, keeping its memory (and clearing failed). */
void twh_buf_reset(twh_buf *b);

/* Hands the text over (the caller frees it; NULL when empty) and empties b. */
char *twh_buf_take(twh_buf *b);

void twh_buf_free(twh_buf *b);

#endif
