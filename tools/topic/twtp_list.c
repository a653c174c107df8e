/* twtp_list: "list": the tiltwin topics present on the domain (from the
 * DDS built-in topics), their types, and their writers and readers with the
 * hosts they run on (each participant's "__Hostname" property). */
#include <stdlib.h>
#include <string.h>

#include "twb_cli.h"
#include "twb_error.h"
#include "twtp.h"

#define CMD TWTP_PROG " list"
#define MAX_READ 1024
#define HOSTS_LEN 256

typedef struct list_opts {
  tw_dds_opts dds;
  double wait; /* s of discovery before the list is taken */
} list_opts;

typedef struct topic_row {
  char type[128];
  int writers, readers;
  char hosts[HOSTS_LEN]; /* distinct hosts, comma-separated */
} topic_row;

static int list_option(void *user, int c)
{
  list_opts *o = user;
  if (c == 'w')
    return twb_cli_number(CMD, "--wait", optarg, 0.0, 3600.0, &o->wait);
  return tw_dds_cli_option(CMD, &o->dds, c, optarg);
}

/* The host of the participant with key (from the DCPSParticipant reader pr). */
static void host_of(dds_entity_t pr, const dds_guid_t *key, char *host, size_t len)
{
  void *s[MAX_READ] = {NULL};
  dds_sample_info_t si[MAX_READ];
  int32_t n = dds_read(pr, s, si, MAX_READ, MAX_READ);
  snprintf(host, len, "?");
  for (int32_t i = 0; i < n; i++) {
    const dds_builtintopic_participant_t *p = s[i];
    char *h = NULL;
    if (si[i].valid_data && memcmp(&p->key, key, sizeof *key) == 0 &&
        dds_qget_prop(p->qos, "__Hostname", &h)) {
      snprintf(host, len, "%s", h);
      dds_free(h);
    }
  }
  if (n > 0)
    (void)dds_return_loan(pr, s, n);
}

static void add_host(topic_row *t, const char *host)
{
  size_t len = strlen(host), used = strlen(t->hosts);
  for (const char *p = t->hosts; (p = strstr(p, host)) != NULL; p += len)
    if ((p == t->hosts || p[-1] == ',') && (p[len] == ',' || p[len] == '\0'))
      return;
  if (used + len + 2 < sizeof t->hosts)
    snprintf(t->hosts + used, sizeof t->hosts - used, "%s%s", used > 0 ? "," : "", host);
}

/* Counts the endpoints a built-in reader (publications or subscriptions) knows. */
static int count_endpoints(dds_entity_t rd, dds_entity_t pr, topic_row rows[], bool writers)
{
  void *s[MAX_READ] = {NULL};
  dds_sample_info_t si[MAX_READ];
  int32_t n = dds_read(rd, s, si, MAX_READ, MAX_READ);
  if (n < 0)
    return TWB_EDDS;
  for (int32_t i = 0; i < n; i++) {
    const dds_builtintopic_endpoint_t *e = s[i];
    tw_topic_id id;
    char host[128];
    if (!si[i].valid_data || si[i].instance_state != DDS_IST_ALIVE || twtp_topic_parse(e->topic_name, &id) != 0)
      continue;
    snprintf(rows[id].type, sizeof rows[id].type, "%s", e->type_name);
    *(writers ? &rows[id].writers : &rows[id].readers) += 1;
    host_of(pr, &e->participant_key, host, sizeof host);
    add_host(&rows[id], host);
  }
  (void)dds_return_loan(rd, s, n);
  return 0;
}

static int list(const list_opts *o)
{
  topic_row rows[TW_TOPIC_COUNT];
  dds_entity_t pp, pub, sub, par;
  int rc = 1, shown = 0;
  memset(rows, 0, sizeof rows);
  if ((pp = twtp_participant(CMD, &o->dds)) < 0)
    return pp == DDS_RETCODE_BAD_PARAMETER ? TWB_CLI_BAD : 1;
  if ((pub = dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, NULL, NULL)) < 0 ||
      (sub = dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, NULL, NULL)) < 0 ||
      (par = dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, NULL, NULL)) < 0) {
    fprintf(stderr, CMD ": cannot read the built-in topics\n");
    goto delete_pp;
  }
  for (int64_t end = twtp_mono_ns() + (int64_t)(o->wait * 1e9); twtp_mono_ns() < end && !twtp_stopping();)
    dds_sleepfor(DDS_MSECS(20));
  if (count_endpoints(pub, par, rows, true) != 0 || count_endpoints(sub, par, rows, false) != 0) {
    fprintf(stderr, CMD ": reading the built-in topics failed\n");
    goto delete_pp;
  }
  printf("%-24s %-26s %7s %7s  %s\n", "topic", "type", "writers", "readers", "hosts");
  for (int i = 0; i < TW_TOPIC_COUNT; i++) {
    if (rows[i].writers + rows[i].readers == 0)
      continue;
    printf("%-24s %-26s %7d %7d  %s\n", tw_topic_name((tw_topic_id)i), rows[i].type, rows[i].writers,
           rows[i].readers, rows[i].hosts);
    shown++;
  }
  if (shown == 0)
    printf("(no tiltwin topic on this domain)\n");
  rc = 0;
delete_pp:
  tw_dds_participant_delete(pp);
  return rc;
}

int twtp_cmd_list(int argc, char **argv)
{
  static const struct option opts[] = {{"wait", required_argument, NULL, 'w'}, TW_DDS_LONG_OPTIONS,
                                       TWB_CLI_LONG_OPTIONS, {NULL, 0, NULL, 0}};
  list_opts o = {.wait = 1.5};
  int rc;
  tw_dds_opts_default(&o.dds);
  if ((rc = twb_cli_parse(CMD, argc, argv, opts, twtp_usage, list_option, &o, NULL)) != 0)
    return rc == 1 ? 0 : rc;
  return list(&o);
}
