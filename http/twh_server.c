/* twh_server: the read-only HTTP server over libmicrohttpd (thread per connection). */
#include "twh_server.h"

#include <arpa/inet.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <microhttpd.h>

#include "twb_error.h"

#define STREAM_BLOCK 65536 /* bytes handed to libmicrohttpd per stream read: a fleet event of 1000 vehicles in 5 writes */

struct twh_server {
  struct MHD_Daemon *d;
  twh_config cfg;
  uint16_t port;
  int nice_target; /* the serving threads' nice value: the starting thread's plus thread_nice */
};

/* What a stream response keeps between reads. */
typedef struct stream_state {
  twh_stream_fn *fn;
  void *ctx;
  twh_free_fn *ctx_free;
  twh_buf pending; /* produced, not yet handed over */
  size_t off;      /* bytes of pending handed over */
} stream_state;

twh_config twh_default_config(void)
{
  twh_config c;
  memset(&c, 0, sizeof c);
  c.addr.sin_family = AF_INET;
  c.addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  c.max_connections = 64;
  c.idle_timeout = 10;
  c.max_request = 8192;
  c.thread_nice = 10;
  return c;
}

static int parse_port(const char *s, uint16_t *port)
{
  char *end;
  errno = 0;
  long v = strtol(s, &end, 10);
  if (*s == '\0' || *end != '\0' || errno != 0 || v < 0 || v > 65535)
    return TWB_EINVAL;
  *port = (uint16_t)v;
  return 0;
}

int twh_parse_addr(const char *s, twh_config *c, char *err, size_t errlen)
{
  char host[64];
  uint16_t port;
  const char *colon = strrchr(s, ':');
  const char *ps = colon ? colon + 1 : s;
  size_t hl = colon ? (size_t)(colon - s) : 0;
  if (parse_port(ps, &port) != 0) {
    snprintf(err, errlen, "'%s': the port must be a whole number 0..65535 (ADDR:PORT or PORT)", s);
    return TWB_EINVAL;
  }
  struct in_addr a = {htonl(INADDR_LOOPBACK)};
  if (colon != NULL) {
    if (hl == 0 || hl >= sizeof host) {
      snprintf(err, errlen, "'%s': no address before the ':' (ADDR:PORT or PORT)", s);
      return TWB_EINVAL;
    }
    memcpy(host, s, hl);
    host[hl] = '\0';
    if (strcmp(host, "*") == 0)
      a.s_addr = htonl(INADDR_ANY);
    else if (strcmp(host, "localhost") != 0 && inet_pton(AF_INET, host, &a) != 1) {
      snprintf(err, errlen, "'%s': '%s' is no IPv4 address (a.b.c.d, localhost or *)", s, host);
      return TWB_EINVAL;
    }
  }
  c->addr.sin_family = AF_INET;
  c->addr.sin_addr = a;
  c->addr.sin_port = htons(port);
  return 0;
}

const char *twh_request_arg(const twh_request *req, const char *name)
{
  return MHD_lookup_connection_value(req->conn__, MHD_GET_ARGUMENT_KIND, name);
}

/* A short fixed answer (errors). */
static enum MHD_Result answer_text(struct MHD_Connection *conn, unsigned status, const char *text)
{
  struct MHD_Response *r = MHD_create_response_from_buffer(strlen(text), (void *)text, MHD_RESPMEM_PERSISTENT);
  if (r == NULL)
    return MHD_NO;
  (void)MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_TYPE, "text/plain; charset=utf-8");
  if (status == MHD_HTTP_METHOD_NOT_ALLOWED)
    (void)MHD_add_response_header(r, MHD_HTTP_HEADER_ALLOW, "GET, HEAD");
  enum MHD_Result rc = MHD_queue_response(conn, status, r);
  MHD_destroy_response(r);
  return rc;
}

/* libmicrohttpd's content reader: hands over what the stream produced,
 * asking it for more when all is sent. */
static ssize_t stream_read(void *cls, uint64_t pos, char *buf, size_t max)
{
  stream_state *st = cls;
  (void)pos;
  while (st->off >= st->pending.len) {
    twh_buf_reset(&st->pending);
    st->off = 0;
    if (st->fn(st->ctx, &st->pending) == 0 || st->pending.failed)
      return MHD_CONTENT_READER_END_OF_STREAM;
  }
  size_t n = st->pending.len - st->off;
  if (n > max)
    n = max;
  memcpy(buf, st->pending.p + st->off, n);
  st->off += n;
  return (ssize_t)n;
}

static void stream_free(void *cls)
{
  stream_state *st = cls;
  if (st->ctx_free != NULL)
    st->ctx_free(st->ctx);
  twh_buf_free(&st->pending);
  free(st);
}

/* The handler's response as a libmicrohttpd one; NULL when out of memory
 * (the response's memory is freed either way). */
static struct MHD_Response *make_response(twh_response *res)
{
  if (res->stream == NULL) {
    size_t len = res->body.len;
    if (res->body.failed) {
      twh_buf_free(&res->body);
      return NULL;
    }
    char *p = twh_buf_take(&res->body);
    return p == NULL ? MHD_create_response_from_buffer(0, (void *)"", MHD_RESPMEM_PERSISTENT)
                     : MHD_create_response_from_buffer(len, p, MHD_RESPMEM_MUST_FREE);
  }
  twh_buf_free(&res->body);
  stream_state *st = calloc(1, sizeof *st);
  if (st == NULL) {
    if (res->stream_free != NULL)
      res->stream_free(res->stream_ctx);
    return NULL;
  }
  *st = (stream_state){res->stream, res->stream_ctx, res->stream_free, twh_buf_init(), 0};
  struct MHD_Response *r = MHD_create_response_from_callback(MHD_SIZE_UNKNOWN, STREAM_BLOCK, stream_read, st,
                                                             stream_free);
  if (r == NULL)
    stream_free(st);
  return r;
}

static enum MHD_Result serve(twh_server *s, struct MHD_Connection *conn, const char *url, bool head)
{
  twh_request req = {url, head, conn};
  twh_response res = {200, "text/plain; charset=utf-8", twh_buf_init(), NULL, NULL, NULL};
  s->cfg.handler(s->cfg.ud, &req, &res);
  struct MHD_Response *r = make_response(&res);
  if (r == NULL)
    return answer_text(conn, MHD_HTTP_INTERNAL_SERVER_ERROR, "out of memory\n");
  (void)MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_TYPE, res.content_type);
  (void)MHD_add_response_header(r, MHD_HTTP_HEADER_CACHE_CONTROL, "no-store");
  enum MHD_Result rc = MHD_queue_response(conn, (unsigned)res.status, r);
  MHD_destroy_response(r);
  return rc;
}

/* The connection's thread (one per connection: libmicrohttpd's thread-per-
 * connection mode) runs at thread_nice above the process: on Linux a nice
 * value is per thread, so the DDS threads keep their share of a busy CPU.
 * Best effort: a failure leaves the thread where it was. */
static void lower_priority(const twh_server *s)
{
  if (s->cfg.thread_nice <= 0)
    return;
  pid_t tid = (pid_t)syscall(SYS_gettid);
  errno = 0;
  int now = getpriority(PRIO_PROCESS, (id_t)tid);
  if (errno == 0 && now < s->nice_target)
    (void)setpriority(PRIO_PROCESS, (id_t)tid, s->nice_target);
}

/* MHD_KeyValueIterator: adds a header's size to *cls. */
static enum MHD_Result add_size(void *cls, enum MHD_ValueKind kind, const char *key, const char *value)
{
  (void)kind;
  *(size_t *)cls += strlen(key) + (value != NULL ? strlen(value) : 0) + 4; /* ": " and CRLF */
  return MHD_YES;
}

/* 414 or 431 when the request line or the headers pass max_request (the
 * connection's memory holds more, for the stream's block); else 0. */
static unsigned too_large(const twh_server *s, struct MHD_Connection *conn, const char *url)
{
  size_t line = strlen(url), headers = 0;
  (void)MHD_get_connection_values(conn, MHD_GET_ARGUMENT_KIND, add_size, &line); /* the query */
  if (line > s->cfg.max_request)
    return MHD_HTTP_URI_TOO_LONG;
  (void)MHD_get_connection_values(conn, MHD_HEADER_KIND, add_size, &headers);
  return headers > s->cfg.max_request ? MHD_HTTP_REQUEST_HEADER_FIELDS_TOO_LARGE : 0;
}

/* libmicrohttpd's access handler: called with the headers (first call),
 * then with pieces of a body. */
static enum MHD_Result on_request(void *cls, struct MHD_Connection *conn, const char *url, const char *method,
                                  const char *version, const char *upload, size_t *upload_size, void **con_cls)
{
  (void)version;
  (void)upload;
  if (*con_cls != NULL) { /* a body arrives: a read-only server takes none */
    *upload_size = 0;
    return answer_text(conn, MHD_HTTP_CONTENT_TOO_LARGE, "request body not accepted\n");
  }
  *con_cls = cls; /* any non-NULL: the request was seen once */
  lower_priority(cls);
  bool head = strcmp(method, MHD_HTTP_METHOD_HEAD) == 0;
  if (!head && strcmp(method, MHD_HTTP_METHOD_GET) != 0)
    return answer_text(conn, MHD_HTTP_METHOD_NOT_ALLOWED, "read-only: GET and HEAD only\n");
  unsigned big = too_large(cls, conn, url);
  if (big != 0)
    return answer_text(conn, big, big == MHD_HTTP_URI_TOO_LONG ? "request line too long\n" : "headers too large\n");
  const char *len = MHD_lookup_connection_value(conn, MHD_HEADER_KIND, MHD_HTTP_HEADER_CONTENT_LENGTH);
  if ((len != NULL && strcmp(len, "0") != 0) ||
      MHD_lookup_connection_value(conn, MHD_HEADER_KIND, MHD_HTTP_HEADER_TRANSFER_ENCODING) != NULL)
    return answer_text(conn, MHD_HTTP_CONTENT_TOO_LARGE, "request body not accepted\n");
  return serve(cls, conn, url, head);
}

int twh_server_start(const twh_config *c, twh_server **out, char *err, size_t errlen)
{
  char a[INET_ADDRSTRLEN] = "?";
  twh_server *s = calloc(1, sizeof *s);
  if (s == NULL)
    return TWB_ENOMEM;
  s->cfg = *c;
  errno = 0;
  int base = getpriority(PRIO_PROCESS, 0); /* the calling thread's (Linux) */
  s->nice_target = errno != 0 ? 19 : base + c->thread_nice > 19 ? 19 : base + c->thread_nice;
  unsigned flags = MHD_USE_THREAD_PER_CONNECTION | MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_POLL;
  s->d = MHD_start_daemon(flags, ntohs(c->addr.sin_port), NULL, NULL, on_request, s, MHD_OPTION_SOCK_ADDR,
                          (const struct sockaddr *)&s->cfg.addr, MHD_OPTION_CONNECTION_LIMIT,
                          c->max_connections, MHD_OPTION_CONNECTION_TIMEOUT, c->idle_timeout,
                          MHD_OPTION_CONNECTION_MEMORY_LIMIT, c->max_request + STREAM_BLOCK, MHD_OPTION_END);
  if (s->d == NULL) {
    int e = errno;
    inet_ntop(AF_INET, &c->addr.sin_addr, a, sizeof a);
    snprintf(err, errlen, "cannot serve HTTP on %s:%u: %s", a, (unsigned)ntohs(c->addr.sin_port),
             e ? strerror(e) : "libmicrohttpd refused to start");
    free(s);
    return TWB_EIO;
  }
  const union MHD_DaemonInfo *info = MHD_get_daemon_info(s->d, MHD_DAEMON_INFO_BIND_PORT);
  s->port = info != NULL ? info->port : ntohs(c->addr.sin_port);
  *out = s;
  return 0;
}

uint16_t twh_server_port(const twh_server *s)
{
  return s->port;
}

void twh_server_url(const twh_server *s, char *buf, size_t n)
{
  char a[INET_ADDRSTRLEN] = "127.0.0.1";
  if (s->cfg.addr.sin_addr.s_addr != htonl(INADDR_ANY))
    inet_ntop(AF_INET, &s->cfg.addr.sin_addr, a, sizeof a);
  snprintf(buf, n, "http://%s:%u", a, (unsigned)s->port);
}

void twh_server_stop(twh_server *s)
{
  if (s == NULL)
    return;
  MHD_stop_daemon(s->d);
  free(s);
}
