/* twh_server: a small read-only HTTP server over libmicrohttpd, in its own
 * threads (one per connection, so a slow client stalls only itself). It
 * answers GET and HEAD through one handler; anything else gets 405, a
 * request with a body 413, a request line and headers above max_request
 * 413 (libmicrohttpd's own answer), a malformed request 400 (likewise). */
#ifndef TWH_SERVER_H
#define TWH_SERVER_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include <netinet/in.h>

#include "twh_buf.h"
#include "twh_share.h"

/* One request as the handler sees it. */
typedef struct twh_request {
  const char *path; /* the URL's path, without the query */
  bool head;        /* HEAD: the body is computed and then not sent */
  void *conn__;     /* private: the libmicrohttpd connection */
} twh_request;

/* A query argument of req (decoded), or NULL when absent. */
const char *twh_request_arg(const twh_request *req, const char *name);

/* Fills out with the next piece of an endless response (server-sent
 * events), blocking a bounded time (it runs in the connection's thread).
 * Returns 1 to go on (out may stay empty: called again), 0 to end it. */
typedef int twh_stream_fn(void *ctx, twh_buf *out);

typedef struct twh_response {
  int status;               /* HTTP status, 200 unless the handler says otherwise */
  const char *content_type; /* static string */
  twh_buf body;             /* the handler writes it; the server frees it */
  twh_stream_fn *stream;    /* non-NULL: the body is this stream instead */
  void *stream_ctx;         /* its context, freed with stream_free when the stream ends */
  twh_free_fn *stream_free;
} twh_response;

/* Answers one GET or HEAD (in a connection thread: it must only read
 * shared state through locks or snapshots). */
typedef void twh_handler_fn(void *ud, const twh_request *req, twh_response *res);

typedef struct twh_config {
  struct sockaddr_in addr;  /* where to listen (IPv4); port 0: the kernel picks one */
  unsigned max_connections; /* at once, beyond which new ones are refused (default 64) */
  unsigned idle_timeout;    /* s, a connection silent this long is closed (default 10) */
  size_t max_request;       /* bytes of request line and headers at most (default 8192) */
  int thread_nice;          /* added to the nice value of the threads that serve requests (default 10):
                               under CPU contention the process's DDS threads run first */
  twh_handler_fn *handler;
  void *ud;
} twh_config;

/* Defaults: 127.0.0.1, port 0, the limits above, no handler. */
twh_config twh_default_config(void);

/* "PORT" (on 127.0.0.1) or "ADDR:PORT" (ADDR dotted IPv4, "localhost", or
 * "*" for every interface) into c->addr. Returns 0, or TWB_EINVAL with a
 * one-line reason in err. */
int twh_parse_addr(const char *s, twh_config *c, char *err, size_t errlen);

typedef struct twh_server twh_server; /* opaque */

/* Starts listening and serving. Returns 0 and *out, or TWB_EIO (cannot
 * listen: reason and address in err) or TWB_ENOMEM. */
int twh_server_start(const twh_config *c, twh_server **out, char *err, size_t errlen);

/* The port it listens on (the kernel's pick for port 0). */
uint16_t twh_server_port(const twh_server *s);

/* "http://ADDR:PORT" of the server into buf (127.0.0.1 for every interface). */
void twh_server_url(const twh_server *s, char *buf, size_t n);

/* Stops accepting, ends every connection and joins its threads (end the
 * handler's streams first, e.g. twh_share_close). NULL is ignored. */
void twh_server_stop(twh_server *s);

#endif
