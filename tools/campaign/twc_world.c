/* twc_world: a dds run's processes, namespaces and faults on the plants' clock. */
#define _POSIX_C_SOURCE 200809L
#include "twc_world.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "twb_error.h"
#include "twc_proc.h"

#define PATHN 4200
#define MAX_ARGS 40
#define IFACE "tw0"             /* every host's interface on the bridge (names are per namespace) */
#define NET "10.231.0"          /* host k at NET.(k+1)/24: each run has its own bridge, so runs share it */
#define NFT_TABLE "twc_fault"
#define READY_TIMEOUT 10.0      /* s for the monitor and the twin to come up */
#define SETTLE_NETNS 2.0        /* s: unicast discovery across the bridge (tests/system/test_fleet_netns.sh: 2.5) */
#define SETTLE_LOOPBACK 0.3     /* s: the twin's and the monitor's readers matched on loopback */
#define LATE_WAIT 0.5           /* s after the plants' end before the late reader joins */
#define LATE_READ_NETNS 2.5     /* s the late reader reads: discovery, then the transient-local history */
#define LATE_READ_LOOPBACK 1.5
#define END_SLACK 20.0          /* s past the plants' duration before they count as hung */
#define STOP_GRACE 5.0          /* s from SIGTERM to SIGKILL */

typedef struct proc {
  char *argv[MAX_ARGS + 1];
  char store[PATHN * 4];
  size_t used;
  int n;
  pid_t pid;
  char err[PATHN], out[PATHN];
  char env[PATHN];                   /* one NAME=VALUE for it, or "" */
} proc;

typedef struct world {
  const twc_world_opts *o;
  const twc_spec *s;
  int netns;                         /* 1: hosts in namespaces */
  int nh;                            /* hosts (1 on loopback: everything local) */
  char ns[TWC_MAX_HOSTS + 1][96];    /* host k's namespace; [nh] the bridge's */
  int made[TWC_MAX_HOSTS + 1];
  char xml[PATHN];
  proc mon, twin, late, plant[TWC_MAX_HOSTS];
  int host_of_twin, host_of_mon;
  int notify[TWC_MAX_HOSTS];         /* plant k's systemd notifications (READY=1: its clock starts), -1 */
  char notify_path[TWC_MAX_HOSTS][108];
  double ready[TWC_MAX_HOSTS];       /* monotonic s plant k's clock started at */
  double t0;                         /* monotonic s of the plants' start: the reference plant's ready */
  char *err;
  size_t errlen;
  int rc;
} world;

__attribute__((format(printf, 2, 3))) static int fail(world *w, const char *fmt, ...)
{
  va_list ap;
  if (w->rc != 0)
    return w->rc;
  va_start(ap, fmt);
  vsnprintf(w->err, w->errlen, fmt, ap);
  va_end(ap);
  w->rc = TWB_EIO;
  return w->rc;
}

/* ------------------------------------------------------------ command lines */

static void arg(proc *p, const char *a)
{
  size_t n = strlen(a) + 1;
  if (p->n >= MAX_ARGS || p->used + n > sizeof p->store)
    return; /* cannot happen with the lines built here: each is a few paths long */
  memcpy(p->store + p->used, a, n);
  p->argv[p->n++] = p->store + p->used;
  p->argv[p->n] = NULL;
  p->used += n;
}

/* p starts as "ip netns exec NS" on host h (nothing on loopback). */
static void on_host(world *w, proc *p, int h)
{
  memset(p, 0, sizeof *p);
  if (!w->netns)
    return;
  arg(p, "ip"), arg(p, "netns"), arg(p, "exec"), arg(p, w->ns[h]);
}

/* The DDS options every process of the run gets. */
static void dds_args(world *w, proc *p)
{
  arg(p, "--dds-tag"), arg(p, w->o->tag);
  if (w->netns)
    arg(p, "--dds-config"), arg(p, w->xml);
}

static void files(world *w, proc *p, const char *name, int out)
{
  snprintf(p->err, sizeof p->err, "%s/%s.err", w->o->dir, name);
  snprintf(p->out, sizeof p->out, "%s/%s.jsonl", w->o->dir, name);
  if (!out)
    p->out[0] = '\0';
}

/* Appends "WHAT: ARGV..." to the run's commands.txt: how each process of
 * the run was started, for who reruns or reads it. */
static int note_command(world *w, const proc *p, const char *what)
{
  char path[PATHN];
  FILE *f;
  snprintf(path, sizeof path, "%s/commands.txt", w->o->dir);
  if ((f = fopen(path, "a")) == NULL)
    return fail(w, "%s: %s", path, strerror(errno));
  fprintf(f, "%s:", what);
  for (int i = 0; i < p->n; i++)
    fprintf(f, " %s", p->argv[i]);
  fputc('\n', f);
  if (fclose(f) != 0)
    return fail(w, "%s: %s", path, strerror(errno));
  return 0;
}

static int start(world *w, proc *p, const char *what)
{
  if (note_command(w, p, what) != 0)
    return w->rc;
  if ((p->pid = twc_proc_start(p->argv, p->out[0] ? p->out : NULL, p->err, p->env[0] ? p->env : NULL)) < 0)
    return fail(w, "starting the %s failed: %s", what, strerror(errno));
  return 0;
}

static int ready(world *w, proc *p, const char *what, const char *needle)
{
  char line[256];
  int st;
  if (twc_proc_wait_text(p->err, needle, READY_TIMEOUT))
    return 0;
  if (twc_proc_ended(p->pid, &st))
    p->pid = 0;
  return fail(w, "the %s did not start within %.0f s: %s", what, READY_TIMEOUT, twc_proc_first_line(p->err, line, sizeof line));
}

/* ------------------------------------------------------------ namespaces */

static int ip(world *w, const char *a0, ...)
{
  proc p;
  va_list ap;
  char path[PATHN];
  const char *a;
  memset(&p, 0, sizeof p);
  arg(&p, a0);
  va_start(ap, a0);
  while ((a = va_arg(ap, const char *)) != NULL)
    arg(&p, a);
  va_end(ap);
  snprintf(path, sizeof path, "%s/setup.err", w->o->dir);
  return w->rc != 0 ? w->rc : (w->rc = twc_proc_run(p.argv, path, 10.0, w->err, w->errlen));
}

/* The bridge in a namespace of its own, each host on it by a veth pair. */
static int make_hosts(world *w)
{
  const char *sw = w->ns[w->nh];
  char peer[16], addr[32];
  if (ip(w, "ip", "netns", "add", sw, NULL) != 0)
    return w->rc;
  w->made[w->nh] = 1;
  ip(w, "ip", "-n", sw, "link", "add", "br0", "type", "bridge", NULL);
  ip(w, "ip", "-n", sw, "link", "set", "br0", "up", NULL);
  for (int k = 0; k < w->nh && w->rc == 0; k++) {
    snprintf(peer, sizeof peer, "p%d", k);
    snprintf(addr, sizeof addr, NET ".%d/24", k + 1);
    if (ip(w, "ip", "netns", "add", w->ns[k], NULL) != 0)
      break;
    w->made[k] = 1;
    ip(w, "ip", "link", "add", IFACE, "netns", w->ns[k], "type", "veth", "peer", "name", peer, "netns", sw, NULL);
    ip(w, "ip", "-n", sw, "link", "set", peer, "master", "br0", "up", NULL);
    ip(w, "ip", "-n", w->ns[k], "addr", "add", addr, "dev", IFACE, NULL);
    ip(w, "ip", "-n", w->ns[k], "link", "set", IFACE, "up", NULL);
    ip(w, "ip", "-n", w->ns[k], "link", "set", "lo", "up", NULL);
  }
  return w->rc;
}

static void delete_hosts(world *w)
{
  char path[PATHN], msg[256];
  for (int k = 0; k <= w->nh; k++)
    if (w->made[k]) {
      char *argv[] = {"ip", "netns", "del", w->ns[k], NULL};
      snprintf(path, sizeof path, "%s/teardown.err", w->o->dir);
      if (twc_proc_run(argv, path, 10.0, msg, sizeof msg) != 0 && w->rc == 0)
        fail(w, "%s", msg);
      w->made[k] = 0;
    }
}

/* The run's DDS configuration: as config/dds/multihost.xml, with every host as
 * a peer (its own address too: processes on one host find each other). */
static int write_xml(world *w)
{
  FILE *f;
  int bad;
  snprintf(w->xml, sizeof w->xml, "%s/dds.xml", w->o->dir);
  if ((f = fopen(w->xml, "w")) == NULL)
    return fail(w, "%s: %s", w->xml, strerror(errno));
  fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
             "<!-- written by tiltwin-campaign for one dds run: hosts on one bridge (docs/campaigns.md) -->\n"
             "<CycloneDDS xmlns=\"https://cdds.io/config\">\n  <Domain Id=\"any\">\n    <General>\n"
             "      <Interfaces><NetworkInterface name=\"" IFACE "\"/></Interfaces>\n"
             "      <AllowMulticast>false</AllowMulticast>\n    </General>\n    <Discovery>\n"
             "      <ParticipantIndex>auto</ParticipantIndex>\n"
             "      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>\n      <Peers>\n");
  for (int k = 0; k < w->nh; k++)
    fprintf(f, "        <Peer Address=\"" NET ".%d\"/>\n", k + 1);
  fprintf(f, "      </Peers>\n    </Discovery>\n  </Domain>\n</CycloneDDS>\n");
  bad = ferror(f);
  if ((fclose(f) != 0) | bad)
    return fail(w, "%s: write failed", w->xml);
  return 0;
}

/* ------------------------------------------------------------ the processes */

static void monitor_line(world *w)
{
  proc *p = &w->mon;
  char log[PATHN];
  on_host(w, p, w->host_of_mon);
  snprintf(log, sizeof log, "%s/alerts.jsonl", w->o->dir);
  arg(p, w->o->prog[TWC_PROG_MONITOR]), arg(p, "--log"), arg(p, log), arg(p, "--no-view");
  if (w->o->mon_opt != NULL)
    arg(p, w->o->mon_opt), arg(p, w->o->mon_val);
  dds_args(w, p);
  files(w, p, "monitor", 0);
}

static void twin_line(world *w)
{
  on_host(w, &w->twin, w->host_of_twin);
  arg(&w->twin, w->o->prog[TWC_PROG_TWIN]);
  const twc_scen *sc = &w->s->scen[w->o->run->scen];
  if (sc->tyres_slide) { /* as tws_run tells the inproc twin */
    arg(&w->twin, "--tyres-slide");
    if (!isnan(sc->tyre_damping)) {
      char d[32];
      snprintf(d, sizeof d, "%.17g", sc->tyre_damping);
      arg(&w->twin, "--tyre-damping"), arg(&w->twin, d);
    }
  }
  dds_args(w, &w->twin);
  files(w, &w->twin, "twin", 0);
}

/* Plant host k (on loopback: the run's scenario as it is, vehicle 1). */
static int plant_line(world *w, int k)
{
  proc *p = &w->plant[k];
  const char *name = w->netns ? w->s->host[k].name : "local";
  char scen[PATHN], log[PATHN], fname[64], dur[32];
  if (w->netns && twc_gen_host_scenario(w->o->run, &w->s->host[k], scen, sizeof scen, w->err, w->errlen) != 0)
    return w->rc = TWB_EIO;
  if (!w->netns)
    snprintf(scen, sizeof scen, "%s", w->o->run->scenario);
  on_host(w, p, k);
  snprintf(log, sizeof log, "%s/plant-%s.jsonl", w->o->dir, name);
  snprintf(dur, sizeof dur, "%.9g", w->o->duration);
  arg(p, w->o->prog[TWC_PROG_PLANT]), arg(p, "run"), arg(p, scen), arg(p, "--realtime"), arg(p, "--quiet");
  arg(p, "--duration"), arg(p, dur), arg(p, "--log"), arg(p, log);
  dds_args(w, p);
  snprintf(fname, sizeof fname, "plant-%s", name);
  files(w, p, fname, 0);
  return 0;
}

static int is_plant(const world *w, int k)
{
  return !w->netns ? k == 0 : w->s->host[k].role == TWC_ROLE_PLANT;
}

/* The plants, each told to notify its own socket: its READY=1 comes the
 * moment its clock starts (twp_run's main loop), which puts the faults on
 * the plants' clock whatever their start-up took. */
static int start_plants(world *w)
{
  char line[256];
  for (int k = 0; k < w->nh && w->rc == 0; k++) {
    if (!is_plant(w, k) || plant_line(w, k) != 0)
      continue;
    snprintf(w->notify_path[k], sizeof w->notify_path[k], "/tmp/%sp%d.sock", w->o->ns_prefix, k);
    if ((w->notify[k] = twc_proc_notify_socket(w->notify_path[k])) < 0)
      return fail(w, "%s: cannot make a notification socket: %s", w->notify_path[k], strerror(errno));
    snprintf(w->plant[k].env, sizeof w->plant[k].env, "NOTIFY_SOCKET=%s", w->notify_path[k]);
    start(w, &w->plant[k], "plant");
  }
  for (int k = 0; k < w->nh && w->rc == 0; k++)
    if (w->notify[k] >= 0 && !twc_proc_wait_ready(w->notify[k], READY_TIMEOUT, &w->ready[k]))
      return fail(w, "the plant on host %d did not start within %.0f s: %s", k, READY_TIMEOUT,
                  twc_proc_first_line(w->plant[k].err, line, sizeof line));
  return w->rc;
}

static void close_notify(world *w)
{
  for (int k = 0; k < w->nh; k++)
    if (w->notify[k] >= 0) {
      close(w->notify[k]);
      unlink(w->notify_path[k]);
      w->notify[k] = -1;
    }
}

/* The clock a fault's times are on: its plant host's, else the first plant's. */
static void reference_clock(world *w, const twc_dist *d)
{
  int ref = d != NULL && d->kind == TWC_DIST_NET && is_plant(w, d->host) ? d->host : -1;
  for (int k = 0; k < w->nh && ref < 0; k++)
    if (is_plant(w, k))
      ref = k;
  w->t0 = w->ready[ref];
}

/* ------------------------------------------------------------ the fault */

static int nft_script(world *w, const twc_dist *d, char *path, size_t len)
{
  char rule[96];
  FILE *f;
  int bad;
  snprintf(path, len, "%s/fault.nft", w->o->dir);
  if (d->loss >= 100.0)
    snprintf(rule, sizeof rule, "drop");
  else /* per packet, each way: a draw of 1 in 10000 against the share */
    snprintf(rule, sizeof rule, "numgen random mod 10000 < %d drop", (int)lround(d->loss * 100.0));
  if ((f = fopen(path, "w")) == NULL)
    return fail(w, "%s: %s", path, strerror(errno));
  fprintf(f, "table inet " NFT_TABLE " {\n"
             "  chain in { type filter hook input priority 0; policy accept; iifname \"" IFACE "\" %s; }\n"
             "  chain out { type filter hook output priority 0; policy accept; oifname \"" IFACE "\" %s; }\n"
             "}\n",
          rule, rule);
  bad = ferror(f);
  if ((fclose(f) != 0) | bad)
    return fail(w, "%s: write failed", path);
  return 0;
}

static proc *target(world *w, const twc_dist *d)
{
  return d->target == TWC_ROLE_TWIN ? &w->twin : &w->mon;
}

/* The fault on (heal 0) or off (heal 1). */
static int apply(world *w, const twc_dist *d, int heal)
{
  char path[PATHN];
  proc *p;
  switch (d->kind) {
  case TWC_DIST_NET:
    if (heal)
      return ip(w, "ip", "netns", "exec", w->ns[d->host], "nft", "delete", "table", "inet", NFT_TABLE, NULL);
    if (nft_script(w, d, path, sizeof path) != 0)
      return w->rc;
    return ip(w, "ip", "netns", "exec", w->ns[d->host], "nft", "-f", path, NULL);
  case TWC_DIST_KILL:
    p = target(w, d);
    if (!heal) {
      twc_proc_kill(p->pid);
      p->pid = 0;
      return 0;
    }
    return start(w, p, d->target == TWC_ROLE_TWIN ? "twin (again)" : "monitor (again)");
  default:
    p = target(w, d);
    return p->pid > 0 && kill(p->pid, heal ? SIGCONT : SIGSTOP) != 0 ? fail(w, "kill: %s", strerror(errno)) : 0;
  }
}

static int plants_running(world *w, twc_world_result *res)
{
  int n = 0, st;
  for (int k = 0; k < w->nh; k++) {
    proc *p = &w->plant[k];
    if (p->pid <= 0)
      continue;
    if (!twc_proc_ended(p->pid, &st)) {
      n++;
      continue;
    }
    p->pid = 0;
    res->plants_failed += !(WIFEXITED(st) && WEXITSTATUS(st) == 0);
  }
  return n;
}

/* The plants' run, the fault on and off at its times. */
static int timeline(world *w, const twc_dist *d, twc_world_result *res)
{
  int on = 0, off = 0;
  for (;;) {
    double t = twc_proc_now() - w->t0;
    /* the times it took effect: once the nft table is committed (a fork, two
     * execs and a commit: tens of ms), once the signal is sent */
    if (d != NULL && !on && t >= d->at) {
      on = 1;
      if (apply(w, d, 0) != 0)
        return w->rc;
      res->dist_start = twc_proc_now() - w->t0;
    }
    if (d != NULL && on && !off && t >= d->at + d->duration) {
      off = 1;
      if (apply(w, d, 1) != 0)
        return w->rc;
      res->dist_end = twc_proc_now() - w->t0;
    }
    if (plants_running(w, res) == 0)
      break;
    if (t > w->o->duration + END_SLACK)
      return fail(w, "the plants did not end %.0f s after their %.1f s", END_SLACK, w->o->duration);
    twc_proc_sleep(0.005);
  }
  if (d != NULL && on && !off && d->kind == TWC_DIST_NET) /* the late reader needs the network */
    apply(w, d, 1);
  res->monitor_at_end = !(d != NULL && on && !off && d->target == TWC_ROLE_MONITOR);
  return w->rc;
}

static void late_reader(world *w)
{
  proc *p = &w->late;
  twc_proc_sleep(LATE_WAIT);
  on_host(w, p, w->host_of_mon);
  arg(p, w->o->prog[TWC_PROG_TOPIC]), arg(p, "echo"), arg(p, "Alert"), arg(p, "--json");
  dds_args(w, p);
  files(w, p, "late", 1);
  if (start(w, p, "late Alert reader") != 0)
    return;
  twc_proc_sleep(w->netns ? LATE_READ_NETNS : LATE_READ_LOOPBACK);
  twc_proc_stop(p->pid, STOP_GRACE);
  p->pid = 0;
}

/* ------------------------------------------------------------ the run */

static void stop_all(world *w)
{
  for (int k = 0; k < w->nh; k++) {
    twc_proc_stop(w->plant[k].pid, STOP_GRACE);
    w->plant[k].pid = 0;
  }
  twc_proc_stop(w->late.pid, STOP_GRACE);
  twc_proc_stop(w->mon.pid, STOP_GRACE);
  twc_proc_stop(w->twin.pid, STOP_GRACE);
  w->late.pid = w->mon.pid = w->twin.pid = 0;
}

static void layout(world *w)
{
  w->nh = w->netns ? w->s->n_host : 1;
  w->host_of_twin = w->host_of_mon = 0;
  for (int k = 0; k < w->nh; k++) {
    snprintf(w->ns[k], sizeof w->ns[k], "%sh%d", w->o->ns_prefix, k);
    if (w->netns && w->s->host[k].role == TWC_ROLE_TWIN)
      w->host_of_twin = k;
    if (w->netns && w->s->host[k].role == TWC_ROLE_MONITOR)
      w->host_of_mon = k;
  }
  snprintf(w->ns[w->nh], sizeof w->ns[w->nh], "%ss", w->o->ns_prefix);
}

int twc_world_run(const twc_world_opts *o, twc_world_result *res, char *err, size_t errlen)
{
  world *w = calloc(1, sizeof *w);
  const twc_dist *d;
  int rc;
  res->dist_start = res->dist_end = NAN;
  res->monitor_at_end = 0;
  res->plants_failed = 0;
  if (w == NULL) {
    snprintf(err, errlen, "out of memory for a dds run");
    return TWB_ENOMEM;
  }
  w->o = o, w->s = o->spec, w->err = err, w->errlen = errlen;
  w->netns = o->spec->n_host > 0;
  d = o->run->dist >= 0 ? &o->spec->dist[o->run->dist] : NULL;
  layout(w);
  for (int k = 0; k < TWC_MAX_HOSTS; k++)
    w->notify[k] = -1;
  if (mkdir(o->dir, 0777) != 0 && errno != EEXIST) {
    fail(w, "%s: %s", o->dir, strerror(errno));
    goto out;
  }
  if (w->netns && (make_hosts(w) != 0 || write_xml(w) != 0))
    goto hosts;
  monitor_line(w);
  twin_line(w);
  if (start(w, &w->mon, "monitor") != 0 || ready(w, &w->mon, "monitor", "alert ids continue") != 0 ||
      start(w, &w->twin, "twin") != 0 || ready(w, &w->twin, "twin", "estimate writer") != 0)
    goto procs;
  twc_proc_sleep(w->netns ? SETTLE_NETNS : SETTLE_LOOPBACK);
  if (start_plants(w) != 0)
    goto procs;
  reference_clock(w, d);
  if (timeline(w, d, res) != 0)
    goto procs;
  if (res->monitor_at_end)
    late_reader(w);
procs:
  stop_all(w);
  close_notify(w);
hosts:
  delete_hosts(w);
out:
  rc = w->rc;
  free(w);
  return rc;
}

int twc_world_sweep(const char *prefix)
{
  DIR *dir = opendir("/run/netns");
  struct dirent *e;
  char msg[256], path[PATHN];
  int n = 0;
  size_t len = strlen(prefix);
  while (dir != NULL && (e = readdir(dir)) != NULL) {
    char *argv[] = {"ip", "netns", "del", e->d_name, NULL};
    if (strncmp(e->d_name, prefix, len) != 0)
      continue;
    n += twc_proc_run(argv, "/dev/null", 10.0, msg, sizeof msg) == 0;
  }
  if (dir != NULL)
    closedir(dir);
  if ((dir = opendir("/tmp")) == NULL) /* the plants' notification sockets */
    return n;
  while ((e = readdir(dir)) != NULL) {
    size_t l = strlen(e->d_name);
    if (strncmp(e->d_name, prefix, len) != 0 || l < 5 || strcmp(e->d_name + l - 5, ".sock") != 0)
      continue;
    snprintf(path, sizeof path, "/tmp/%s", e->d_name);
    unlink(path);
  }
  closedir(dir);
  return n;
}
