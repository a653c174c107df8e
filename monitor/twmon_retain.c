/* twmon_retain: the kept alerts, a hash of them by id, their records in event
 * order (a doubly linked list) and the window of cleared ones (a queue). */
#include "twmon_retain.h"

#include <stdbool.h>
#include <stdlib.h>

#include "twb_error.h"

#define NSTATES 2 /* tiltwin_ALERT_RAISED, tiltwin_ALERT_CLEARED */

typedef struct rnode {
  tiltwin_Alert a;
  bool used;
  struct rnode *prev, *next; /* event order */
} rnode;

typedef struct entry {
  uint64_t id;
  rnode rec[NSTATES];         /* by tiltwin_AlertState */
  int64_t cleared_ns;         /* ns, when the clear was added */
  struct entry *next_cleared; /* the window, oldest clear first */
} entry;

struct twmon_retain {
  size_t keep;
  int64_t keep_ns;
  entry **slot;           /* open addressing by id, linear probing; NULL: free */
  size_t cap;             /* power of two, or 0 */
  size_t n;               /* alerts kept */
  size_t records, cleared;
  rnode *first, *last;    /* every kept record in event order */
  entry *oldest, *newest; /* the window */
};

twmon_retain *twmon_retain_create(size_t keep, int64_t keep_ns)
{
  twmon_retain *r = calloc(1, sizeof *r);
  if (r == NULL)
    return NULL;
  r->keep = keep;
  r->keep_ns = keep_ns;
  return r;
}

void twmon_retain_destroy(twmon_retain *r)
{
  if (r == NULL)
    return;
  for (size_t i = 0; i < r->cap; i++)
    free(r->slot[i]);
  free(r->slot);
  free(r);
}

/* ------------------------------------------------------------ hash by id */

static size_t home(const twmon_retain *r, uint64_t id)
{
  return (size_t)((id * 0x9E3779B97F4A7C15ULL) >> 32) & (r->cap - 1);
}

/* Index of id's slot, or of the free slot where it would go (cap > 0). */
static size_t find(const twmon_retain *r, uint64_t id)
{
  size_t i = home(r, id);
  while (r->slot[i] != NULL && r->slot[i]->id != id)
    i = (i + 1) & (r->cap - 1);
  return i;
}

static entry *lookup(const twmon_retain *r, uint64_t id)
{
  return r->cap > 0 ? r->slot[find(r, id)] : NULL;
}

/* Room for one more alert at a load of at most 1/2: 0 or TWB_ENOMEM. */
static int reserve(twmon_retain *r)
{
  if (2 * (r->n + 1) <= r->cap)
    return 0;
  size_t old_cap = r->cap, cap = old_cap ? 2 * old_cap : 64;
  entry **old = r->slot, **slot = calloc(cap, sizeof *slot);
  if (slot == NULL)
    return TWB_ENOMEM;
  r->slot = slot;
  r->cap = cap;
  for (size_t i = 0; i < old_cap; i++)
    if (old[i] != NULL)
      r->slot[find(r, old[i]->id)] = old[i];
  free(old);
  return 0;
}

/* Takes the alert at slot i out, shifting back the ones probed past it. */
static void unslot(twmon_retain *r, size_t i)
{
  size_t mask = r->cap - 1;
  for (size_t j = (i + 1) & mask; r->slot[j] != NULL; j = (j + 1) & mask) {
    size_t k = home(r, r->slot[j]->id);
    bool stays = i <= j ? (i < k && k <= j) : (i < k || k <= j); /* k cyclically in (i, j] */
    if (!stays) {
      r->slot[i] = r->slot[j];
      i = j;
    }
  }
  r->slot[i] = NULL;
  r->n--;
}

/* ------------------------------------------------------------ records */

static void link_last(twmon_retain *r, rnode *nd)
{
  nd->prev = r->last;
  nd->next = NULL;
  if (r->last != NULL)
    r->last->next = nd;
  else
    r->first = nd;
  r->last = nd;
}

static void unlink_node(twmon_retain *r, rnode *nd)
{
  if (nd->prev != NULL)
    nd->prev->next = nd->next;
  else
    r->first = nd->next;
  if (nd->next != NULL)
    nd->next->prev = nd->prev;
  else
    r->last = nd->prev;
}

/* The kept alert with a's id, a new empty one when there is none (NULL when out of memory). */
static entry *get_or_add(twmon_retain *r, uint64_t id)
{
  entry *e = lookup(r, id);
  if (e != NULL)
    return e;
  if (reserve(r) != 0 || (e = calloc(1, sizeof *e)) == NULL)
    return NULL;
  e->id = id;
  r->slot[find(r, id)] = e;
  r->n++;
  return e;
}

static void enqueue_cleared(twmon_retain *r, entry *e, int64_t now_ns)
{
  e->cleared_ns = now_ns;
  e->next_cleared = NULL;
  if (r->newest != NULL)
    r->newest->next_cleared = e;
  else
    r->oldest = e;
  r->newest = e;
  r->cleared++;
}

int twmon_retain_add(twmon_retain *r, const tiltwin_Alert *a, int64_t now_ns)
{
  int st = (int)a->state;
  if (st < 0 || st >= NSTATES)
    return TWB_EINVAL;
  entry *e = get_or_add(r, a->alert_id);
  if (e == NULL)
    return TWB_ENOMEM;
  rnode *nd = &e->rec[st];
  nd->a = *a;
  if (nd->used)
    return 0;
  nd->used = true;
  link_last(r, nd);
  r->records++;
  if (a->state == tiltwin_ALERT_CLEARED)
    enqueue_cleared(r, e, now_ns);
  return 0;
}

/* Drops the oldest alert of the window. */
static void drop_oldest(twmon_retain *r)
{
  entry *e = r->oldest;
  r->oldest = e->next_cleared;
  if (r->oldest == NULL)
    r->newest = NULL;
  r->cleared--;
  for (int st = 0; st < NSTATES; st++) {
    if (e->rec[st].used) {
      unlink_node(r, &e->rec[st]);
      r->records--;
    }
  }
  unslot(r, find(r, e->id));
  free(e);
}

size_t twmon_retain_expire(twmon_retain *r, int64_t now_ns, twmon_retain_fn forget, void *ud)
{
  size_t dropped = 0;
  while (r->oldest != NULL && (r->cleared > r->keep || now_ns - r->oldest->cleared_ns >= r->keep_ns)) {
    if (forget != NULL)
      (void)forget(ud, &r->oldest->rec[tiltwin_ALERT_CLEARED].a);
    drop_oldest(r);
    dropped++;
  }
  return dropped;
}

int twmon_retain_each(const twmon_retain *r, twmon_retain_fn fn, void *ud)
{
  for (const rnode *nd = r->first; nd != NULL; nd = nd->next) {
    int rc = fn(ud, &nd->a);
    if (rc != 0)
      return rc;
  }
  return 0;
}

size_t twmon_retain_records(const twmon_retain *r)
{
  return r->records;
}

size_t twmon_retain_active(const twmon_retain *r)
{
  return r->n - r->cleared;
}

size_t twmon_retain_cleared(const twmon_retain *r)
{
  return r->cleared;
}
