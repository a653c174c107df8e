/* tw_dds: DDS domain configuration and participant creation for tiltwin. */
#include "tw_dds.h"

#include <errno.h>
#include <inttypes.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "twb_error.h"

static const char default_xml[] =
  "<CycloneDDS><Domain Id=\"any\">"
  "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
  "<AllowMulticast>false</AllowMulticast></General>"
  "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
  "<MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>"
  "<Peers><Peer Address=\"127.0.0.1\"/></Peers></Discovery>"
  "</Domain></CycloneDDS>";

const char *tw_dds_default_xml(void)
{
  return default_xml;
}

const char *tw_dds_usage(void)
{
  return "[--domain N] [--dds-config FILE.xml] [--dds-tag TAG] [--dds-trace FILE] [--security DIR/ROLE]";
}

static int parse_domain(const char *s, uint32_t *out)
{
  char *end;
  unsigned long v;
  errno = 0;
  v = strtoul(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || v > 230 || s[0] == '-')
    return -1;
  *out = (uint32_t)v;
  return 0;
}

void tw_dds_opts_default(tw_dds_opts *opts)
{
  const char *d = getenv("TILTWIN_DOMAIN");
  const char *t = getenv("TILTWIN_DDS_TAG");
  const char *tr = getenv("TILTWIN_DDS_TRACE");
  const char *sec = getenv("TILTWIN_SECURITY");
  opts->domain_id = 0;
  opts->config = NULL;
  opts->tag = (t != NULL && t[0] != '\0') ? t : NULL;
  opts->trace = (tr != NULL && tr[0] != '\0') ? tr : NULL;
  opts->security = (sec != NULL && sec[0] != '\0') ? sec : NULL;
  opts->bad_domain_env = NULL;
  opts->rcvbuf_bytes = 0;
  opts->write_batch = false;
  if (d != NULL && d[0] != '\0' && parse_domain(d, &opts->domain_id) != 0)
    opts->bad_domain_env = d;
}

/* A --dds-tag or --dds-trace value: non-empty and free of XML characters,
 * since it goes into the configuration's XML as it is. */
static bool xml_safe(const char *s)
{
  return s[0] != '\0' && strpbrk(s, "<>&\"'") == NULL;
}

int tw_dds_option(tw_dds_opts *opts, int code, const char *arg, char *err, size_t errlen)
{
  switch (code) {
  case TW_DDS_OPT_DOMAIN:
    if (parse_domain(arg, &opts->domain_id) != 0) {
      snprintf(err, errlen, "--domain: '%s' is not a domain id in 0..230", arg);
      return TWB_EINVAL;
    }
    opts->bad_domain_env = NULL; /* the option overrides the environment */
    return 0;
  case TW_DDS_OPT_CONFIG:
    if (access(arg, R_OK) != 0) {
      snprintf(err, errlen, "--dds-config: cannot read '%s': %s", arg, strerror(errno));
      return TWB_EINVAL;
    }
    opts->config = arg;
    return 0;
  case TW_DDS_OPT_TAG:
    if (!xml_safe(arg)) {
      snprintf(err, errlen, "--dds-tag: '%s' must be non-empty and free of XML characters", arg);
      return TWB_EINVAL;
    }
    opts->tag = arg;
    return 0;
  case TW_DDS_OPT_TRACE:
    if (!xml_safe(arg)) {
      snprintf(err, errlen, "--dds-trace: '%s' must be a non-empty file name free of XML characters", arg);
      return TWB_EINVAL;
    }
    opts->trace = arg;
    return 0;
  case TW_DDS_OPT_SECURITY:
    if (tw_dds_security_check(arg, err, errlen) != 0)
      return TWB_EINVAL;
    opts->security = arg;
    return 0;
  default:
    snprintf(err, errlen, "option code %d is no DDS option", code);
    return TWB_EINVAL;
  }
}

int tw_dds_security_check(const char *dir, char *err, size_t errlen)
{
  char files[] = TW_DDS_SECURITY_FILES, path[4096], *save = NULL;
  if (!xml_safe(dir)) {
    snprintf(err, errlen, "--security: '%s' must be a non-empty folder name free of XML characters", dir);
    return TWB_EINVAL;
  }
  for (char *f = strtok_r(files, " ", &save); f != NULL; f = strtok_r(NULL, " ", &save)) {
    snprintf(path, sizeof path, "%s/%s", dir, f);
    if (access(path, R_OK) != 0) {
      snprintf(err, errlen, "--security: cannot read '%s': %s (a folder made by scripts/pki.sh, docs/security.md)",
               path, strerror(errno));
      return TWB_EINVAL;
    }
  }
  return 0;
}

int tw_dds_cli_option(const char *prog, tw_dds_opts *opts, int code, const char *arg)
{
  char err[512];
  if (tw_dds_option(opts, code, arg, err, sizeof err) == 0)
    return 0;
  fprintf(stderr, "%s: %s\n", prog, err);
  return -1;
}

/* The base configuration, malloc'd: "file://" + the --dds-config file's
 * absolute path, else CYCLONEDDS_URI (which replaces the default entirely),
 * else the built-in loopback XML. NULL with errno set on failure. */
static char *base_config(const tw_dds_opts *opts)
{
  const char *env = getenv("CYCLONEDDS_URI");
  char *abs, *out;
  if (opts->config == NULL)
    return strdup(env != NULL && env[0] != '\0' ? env : default_xml);
  if ((abs = realpath(opts->config, NULL)) == NULL)
    return NULL;
  if ((out = malloc(strlen(abs) + sizeof "file://")) != NULL)
    sprintf(out, "file://%s", abs);
  free(abs);
  return out;
}

/* The Security element for the identity folder at absolute path abs: the
 * builtin plugins (Debian's libddsc finds them by their default short names),
 * every file as a file: URI, the CRL when the folder has one. Appended to
 * out (n bytes, used so far); returns the new length. */
static size_t security_fragment(char *out, size_t n, size_t used, const char *abs)
{
  char crl_path[4096], crl[4096 + 32] = "";
  snprintf(crl_path, sizeof crl_path, "%s/crl.pem", abs);
  if (access(crl_path, R_OK) == 0)
    snprintf(crl, sizeof crl, "<CRL>file:%s</CRL>", crl_path);
  return used + (size_t)snprintf(out + used, n - used,
                                 "<Security><Authentication>"
                                 "<IdentityCA>file:%s/identity_ca.pem</IdentityCA>"
                                 "<IdentityCertificate>file:%s/identity.pem</IdentityCertificate>"
                                 "<PrivateKey>file:%s/identity.key</PrivateKey>%s</Authentication>"
                                 "<AccessControl><PermissionsCA>file:%s/permissions_ca.pem</PermissionsCA>"
                                 "<Governance>file:%s/governance.p7s</Governance>"
                                 "<Permissions>file:%s/permissions.p7s</Permissions></AccessControl>"
                                 "<Cryptographic/></Security>",
                                 abs, abs, abs, crl, abs, abs, abs);
}

/* The configuration string for dds_create_domain: base config, then the tag,
 * receive buffer, write batching, trace and security fragments (Cyclone merges comma-separated
 * fragments, later ones adding to earlier ones). The buffer is asked for as
 * SocketReceiveBufferSize's max, which Cyclone requests and accepts less of;
 * a min would make the domain fail where net.core.rmem_max is lower.
 * malloc'd; NULL with errno set on failure (EINVAL: the security folder's
 * real path holds XML characters). */
static char *config_string(const tw_dds_opts *opts)
{
  static const char open_dom[] = ",<CycloneDDS><Domain Id=\"any\">";
  static const char close_dom[] = "</Domain></CycloneDDS>";
  char *base, *out = NULL, *sec = NULL;
  size_t n, used;
  if ((base = base_config(opts)) == NULL)
    return NULL;
  if (opts->security != NULL && (sec = realpath(opts->security, NULL)) == NULL)
    goto free_base;
  if (sec != NULL && !xml_safe(sec)) {
    errno = EINVAL;
    goto free_base;
  }
  n = strlen(base) + (opts->tag ? strlen(opts->tag) : 0) + (opts->trace ? strlen(opts->trace) : 0) +
      (sec ? 12 * strlen(sec) : 0) + 2048; /* the fragments' fixed text: about 1 kB with all of them */
  if ((out = malloc(n)) == NULL)
    goto free_base;
  used = (size_t)snprintf(out, n, "%s", base);
  if (opts->tag != NULL)
    used += (size_t)snprintf(out + used, n - used, "%s<Discovery><Tag>%s</Tag></Discovery>%s", open_dom,
                             opts->tag, close_dom);
  if (opts->rcvbuf_bytes != 0)
    used += (size_t)snprintf(out + used, n - used,
                             "%s<Internal><SocketReceiveBufferSize max=\"%" PRIu32 "B\"/></Internal>%s", open_dom,
                             opts->rcvbuf_bytes, close_dom);
  if (opts->write_batch)
    used += (size_t)snprintf(out + used, n - used, "%s<Internal><WriteBatch>true</WriteBatch></Internal>%s",
                             open_dom, close_dom);
  if (opts->trace != NULL)
    used += (size_t)snprintf(out + used, n - used,
                             "%s<Tracing><Category>config,info,discovery</Category>"
                             "<OutputFile>%s</OutputFile></Tracing>%s",
                             open_dom, opts->trace, close_dom);
  if (sec != NULL) {
    used += (size_t)snprintf(out + used, n - used, "%s", open_dom);
    used = security_fragment(out, n, used, sec);
    (void)snprintf(out + used, n - used, "%s", close_dom);
  }
free_base:
  free(sec);
  free(base);
  return out;
}

dds_entity_t tw_dds_participant_create(const tw_dds_opts *opts, char *err, size_t errlen)
{
  dds_entity_t dom, pp;
  char *cfg;
  if (opts->bad_domain_env != NULL) {
    snprintf(err, errlen, "TILTWIN_DOMAIN: '%s' is not a domain id in 0..230", opts->bad_domain_env);
    return DDS_RETCODE_BAD_PARAMETER;
  }
  if (opts->security != NULL && tw_dds_security_check(opts->security, err, errlen) != 0)
    return DDS_RETCODE_BAD_PARAMETER; /* TILTWIN_SECURITY, checked only now */
  cfg = config_string(opts);
  if (cfg == NULL) {
    snprintf(err, errlen, "cannot build the DDS configuration: %s", strerror(errno));
    return DDS_RETCODE_ERROR;
  }
  dom = dds_create_domain(opts->domain_id, cfg);
  free(cfg);
  if (dom < 0 && dom != DDS_RETCODE_PRECONDITION_NOT_MET) { /* PRECONDITION: domain exists already */
    snprintf(err, errlen, "cannot create DDS domain %u: %s (check the DDS configuration)", opts->domain_id,
             dds_strretcode(dom));
    return dom;
  }
  pp = dds_create_participant(opts->domain_id, NULL, NULL);
  if (pp < 0) {
    snprintf(err, errlen, "cannot create DDS participant in domain %u: %s", opts->domain_id,
             dds_strretcode(pp));
    if (dom > 0)
      dds_delete(dom);
  }
  return pp;
}

dds_return_t tw_dds_participant_delete(dds_entity_t pp)
{
  dds_entity_t dom = dds_get_parent(pp);
  dds_return_t rc = dds_delete(pp);
  if (rc == DDS_RETCODE_OK && dom > 0 && dds_get_children(dom, NULL, 0) == 0)
    (void)dds_delete(dom);
  return rc;
}
