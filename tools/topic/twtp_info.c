/* twtp_info: "info" (topics, counts, vehicles, duration of a recording)
 * and "export" (every message as JSON lines or CSV rows, decoded). */
#include <inttypes.h>
#include <stdlib.h>
#include <string.h>

#include "twb_cli.h"
#include "twb_error.h"
#include "twtp.h"

typedef struct info_acc {
  twtp_bag_row rows[TW_TOPIC_COUNT]; /* per topic: totals over its vehicles */
  int64_t vehicles[TW_TOPIC_COUNT];
  int64_t total, recv_first, recv_last, t_first, t_last;
  bool any;
} info_acc;

static void acc_min(int64_t *a, int64_t v, bool first)
{
  if (first || v < *a)
    *a = v;
}

static void acc_max(int64_t *a, int64_t v, bool first)
{
  if (first || v > *a)
    *a = v;
}

/* Per (topic, vehicle) row: printed, and summed per topic and overall. */
static void info_row(void *user, const twtp_bag_row *r)
{
  info_acc *a = user;
  twtp_bag_row *t = &a->rows[r->topic];
  bool first_of_topic = a->vehicles[r->topic] == 0;
  printf("  %-24s vehicle %-6" PRIu32 " %10" PRId64 " samples  t_ns %" PRId64 " .. %" PRId64 "\n",
         tw_topic_name(r->topic), r->vehicle_id, r->count, r->t_first_ns, r->t_last_ns);
  t->count += r->count;
  acc_min(&t->recv_first_ns, r->recv_first_ns, first_of_topic);
  acc_max(&t->recv_last_ns, r->recv_last_ns, first_of_topic);
  a->vehicles[r->topic]++;
  acc_min(&a->recv_first, r->recv_first_ns, !a->any);
  acc_max(&a->recv_last, r->recv_last_ns, !a->any);
  acc_min(&a->t_first, r->t_first_ns, !a->any);
  acc_max(&a->t_last, r->t_last_ns, !a->any);
  a->total += r->count;
  a->any = true;
}

static void info_totals(const info_acc *a, unsigned topics)
{
  printf("topics:\n");
  for (int i = 0; i < TW_TOPIC_COUNT; i++)
    if (topics & 1u << i)
      printf("  %-24s %-26s %10" PRId64 " samples %6" PRId64 " vehicles\n", tw_topic_name((tw_topic_id)i),
             tw_topic_descriptor((tw_topic_id)i)->m_typename, a->rows[i].count, a->vehicles[i]);
  printf("samples: %" PRId64 "\n", a->total);
  printf("duration: %.3f s (arrival, wall clock)\n", a->any ? (double)(a->recv_last - a->recv_first) * 1e-9 : 0.0);
  printf("data time: %.3f .. %.3f s\n", a->any ? (double)a->t_first * 1e-9 : 0.0,
         a->any ? (double)a->t_last * 1e-9 : 0.0);
}

static int info(const char *path)
{
  info_acc a;
  twtp_bag *bag;
  char err[512];
  int rc;
  if (twtp_bag_open(path, &bag, err, sizeof err) != 0) {
    fprintf(stderr, TWTP_PROG " info: %s\n", err);
    return TWB_CLI_BAD;
  }
  memset(&a, 0, sizeof a);
  printf("file: %s (format version %d)\nvehicles:\n", path, TWTP_FORMAT_VERSION);
  if ((rc = twtp_bag_summary(bag, info_row, &a, err, sizeof err)) == 0)
    info_totals(&a, twtp_bag_topics(bag));
  else
    fprintf(stderr, TWTP_PROG " info: %s: %s\n", path, err);
  twtp_bag_close(bag);
  return rc == 0 ? 0 : TWB_CLI_BAD;
}

/* The single FILE operand of info and export, or NULL after saying so. */
static const char *one_file(const char *cmd, int argc, char **argv, int first)
{
  if (argc - first == 1)
    return argv[first];
  fprintf(stderr, TWTP_PROG " %s: needs exactly one FILE (see --help)\n", cmd);
  return NULL;
}

int twtp_cmd_info(int argc, char **argv)
{
  static const struct option opts[] = {TWB_CLI_LONG_OPTIONS, {NULL, 0, NULL, 0}};
  int first, rc;
  const char *path;
  if ((rc = twb_cli_parse(TWTP_PROG " info", argc, argv, opts, twtp_usage, NULL, NULL, &first)) != 0)
    return rc == 1 ? 0 : rc;
  return (path = one_file("info", argc, argv, first)) == NULL ? TWB_CLI_BAD : info(path);
}

/* ------------------------------------------------------------ export */

typedef struct exporter {
  bool csv;
  unsigned mask;
  void *scratch[TW_TOPIC_COUNT];
  int64_t index; /* messages so far */
} exporter;

static int export_msg(void *user, const twtp_msg *m)
{
  exporter *x = user;
  void *s = x->scratch[m->topic];
  x->index++;
  if (x->csv && m->kind != TWTP_SAMPLE)
    return 0; /* a CSV row is a sample; instance events are in --jsonl */
  if (twtp_cdr_decode(m->topic, m->data, m->size, s) != 0)
    return TWB_EPARSE;
  if (x->csv) {
    printf("%" PRId64 ",%" PRId64 ",", m->recv_ns, m->src_ns);
    twtp_print_csv_row(stdout, m->topic, s);
    putchar('\n');
  } else {
    static const char *const kinds[] = {"sample", "dispose", "unregister"};
    printf("{\"topic\": \"%s\", \"kind\": \"%s\", \"vehicle_id\": %" PRIu32 ", \"t_ns\": %" PRId64
           ", \"recv_ns\": %" PRId64 ", \"src_ns\": %" PRId64 ", \"sample\": {", tw_topic_name(m->topic),
           kinds[m->kind], m->vehicle_id, m->t_ns, m->recv_ns, m->src_ns);
    twtp_print_json_members(stdout, m->topic, s);
    fputs("}}\n", stdout);
  }
  dds_sample_free(s, tw_topic_descriptor(m->topic), DDS_FREE_CONTENTS);
  return 0;
}

/* CSV holds one type per file: the one topic selected (and recorded). */
static int csv_topic(unsigned mask, tw_topic_id *id)
{
  int n = 0;
  for (int i = 0; i < TW_TOPIC_COUNT; i++)
    if (mask & 1u << i) {
      *id = (tw_topic_id)i;
      n++;
    }
  if (n == 1)
    return 0;
  fprintf(stderr, TWTP_PROG " export: --csv holds one topic: name it with --topics (the file has %d)\n", n);
  return TWB_EINVAL;
}

static int export_file(exporter *x, const char *path)
{
  twtp_bag *bag;
  char err[512];
  tw_topic_id id = TW_TOPIC_STATE;
  int rc = TWB_CLI_BAD;
  if (twtp_bag_open(path, &bag, err, sizeof err) != 0) {
    fprintf(stderr, TWTP_PROG " export: %s\n", err);
    return TWB_CLI_BAD;
  }
  x->mask &= twtp_bag_topics(bag);
  if (x->csv && csv_topic(x->mask, &id) != 0)
    goto close;
  for (int i = 0; i < TW_TOPIC_COUNT; i++)
    if ((x->scratch[i] = calloc(1, tw_topic_descriptor((tw_topic_id)i)->m_size)) == NULL)
      goto close;
  if (x->csv) {
    printf("recv_ns,src_ns,");
    twtp_print_csv_header(stdout, id);
    putchar('\n');
  }
  err[0] = '\0';
  if ((rc = twtp_bag_each(bag, x->mask, export_msg, x, err, sizeof err)) != 0) {
    fprintf(stderr, TWTP_PROG " export: %s: %s\n", path,
            err[0] != '\0' ? err : "a message is no valid sample of its topic");
    rc = TWB_CLI_BAD;
  } else if (fflush(stdout) != 0 || ferror(stdout)) {
    fprintf(stderr, TWTP_PROG " export: cannot write the output\n");
    rc = 1;
  }
close:
  for (int i = 0; i < TW_TOPIC_COUNT; i++)
    free(x->scratch[i]);
  twtp_bag_close(bag);
  return rc;
}

static int export_option(void *user, int c)
{
  exporter *x = user;
  switch (c) {
  case 'j': x->csv = false; return 0;
  case 'c': x->csv = true; return 0;
  case 't': return twtp_topic_list(optarg, &x->mask) == 0 ? 0 : -1;
  default: return -1;
  }
}

int twtp_cmd_export(int argc, char **argv)
{
  static const struct option opts[] = {{"jsonl", no_argument, NULL, 'j'}, {"csv", no_argument, NULL, 'c'},
                                       {"topics", required_argument, NULL, 't'}, TWB_CLI_LONG_OPTIONS,
                                       {NULL, 0, NULL, 0}};
  exporter x = {0};
  int first, rc;
  const char *path;
  if ((rc = twb_cli_parse(TWTP_PROG " export", argc, argv, opts, twtp_usage, export_option, &x, &first)) != 0)
    return rc == 1 ? 0 : rc;
  if (x.mask == 0)
    x.mask = (1u << TW_TOPIC_COUNT) - 1u;
  return (path = one_file("export", argc, argv, first)) == NULL ? TWB_CLI_BAD : export_file(&x, path);
}
