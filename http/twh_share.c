/* twh_share: counted snapshots handed from the state's owner to the HTTP threads. */
#include "twh_share.h"

#include <pthread.h>
#include <stdbool.h>
#include <stdlib.h>
#include <time.h>

#include "twb_error.h"

struct twh_ref {
  void *obj;
  unsigned refs; /* under the exchange's mutex */
};

struct twh_share {
  pthread_mutex_t lock;
  pthread_cond_t changed;
  twh_free_fn *free_fn;
  twh_ref *cur; /* the exchange holds one reference to it */
  uint64_t version;
  bool closed;
};

int twh_share_create(twh_free_fn *free_fn, twh_share **out)
{
  pthread_condattr_t ca;
  twh_share *s = calloc(1, sizeof *s);
  if (s == NULL)
    return TWB_ENOMEM;
  s->free_fn = free_fn;
  if (pthread_mutex_init(&s->lock, NULL) != 0)
    goto free_share;
  if (pthread_condattr_init(&ca) != 0)
    goto destroy_lock;
  /* timed waits on the monotonic clock: a wall clock step does not stall a stream */
  int rc = pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);
  if (rc == 0)
    rc = pthread_cond_init(&s->changed, &ca);
  pthread_condattr_destroy(&ca);
  if (rc != 0)
    goto destroy_lock;
  *out = s;
  return 0;
destroy_lock:
  pthread_mutex_destroy(&s->lock);
free_share:
  free(s);
  return TWB_ENOMEM;
}

/* Drops one reference (the lock held); returns the object to free outside it, or NULL. */
static void *unref(twh_ref *r)
{
  if (r == NULL || --r->refs > 0)
    return NULL;
  void *obj = r->obj;
  free(r);
  return obj;
}

static void free_obj(twh_share *s, void *obj)
{
  if (obj != NULL && s->free_fn != NULL)
    s->free_fn(obj);
}

void twh_share_destroy(twh_share *s)
{
  if (s == NULL)
    return;
  free_obj(s, unref(s->cur));
  pthread_cond_destroy(&s->changed);
  pthread_mutex_destroy(&s->lock);
  free(s);
}

/* Makes r current (the lock held); returns the old object to free outside it, or NULL. */
static void *swap_in(twh_share *s, twh_ref *r)
{
  void *old = unref(s->cur);
  s->cur = r;
  s->version++;
  pthread_cond_broadcast(&s->changed);
  return old;
}

static twh_ref *ref_new(void *obj)
{
  twh_ref *r = malloc(sizeof *r);
  if (r != NULL) {
    r->obj = obj;
    r->refs = 1;
  }
  return r;
}

int twh_share_try_publish(twh_share *s, void *obj)
{
  if (pthread_mutex_trylock(&s->lock) != 0)
    return TWB_EBUSY;
  twh_ref *r = ref_new(obj);
  if (r == NULL) {
    pthread_mutex_unlock(&s->lock);
    free_obj(s, obj);
    return TWB_ENOMEM;
  }
  void *old = swap_in(s, r);
  pthread_mutex_unlock(&s->lock);
  free_obj(s, old);
  return 0;
}

int twh_share_publish(twh_share *s, void *obj)
{
  twh_ref *r = ref_new(obj);
  if (r == NULL) {
    free_obj(s, obj);
    return TWB_ENOMEM;
  }
  pthread_mutex_lock(&s->lock);
  void *old = swap_in(s, r);
  pthread_mutex_unlock(&s->lock);
  free_obj(s, old);
  return 0;
}

twh_ref *twh_share_acquire(twh_share *s, uint64_t *version)
{
  pthread_mutex_lock(&s->lock);
  twh_ref *r = s->cur;
  if (r != NULL)
    r->refs++;
  if (version != NULL)
    *version = s->version;
  pthread_mutex_unlock(&s->lock);
  return r;
}

const void *twh_ref_get(const twh_ref *r)
{
  return r != NULL ? r->obj : NULL;
}

void twh_share_release(twh_share *s, twh_ref *r)
{
  if (r == NULL)
    return;
  pthread_mutex_lock(&s->lock);
  void *obj = unref(r);
  pthread_mutex_unlock(&s->lock);
  free_obj(s, obj);
}

uint64_t twh_share_wait(twh_share *s, uint64_t seen, int timeout_ms)
{
  struct timespec until;
  clock_gettime(CLOCK_MONOTONIC, &until);
  until.tv_sec += timeout_ms / 1000;
  until.tv_nsec += (long)(timeout_ms % 1000) * 1000000L;
  if (until.tv_nsec >= 1000000000L) {
    until.tv_sec++;
    until.tv_nsec -= 1000000000L;
  }
  pthread_mutex_lock(&s->lock);
  while (!s->closed && s->version <= seen)
    if (pthread_cond_timedwait(&s->changed, &s->lock, &until) != 0)
      break; /* timed out */
  uint64_t v = s->closed ? 0 : s->version;
  pthread_mutex_unlock(&s->lock);
  return v;
}

void twh_share_close(twh_share *s)
{
  pthread_mutex_lock(&s->lock);
  s->closed = true;
  pthread_cond_broadcast(&s->changed);
  pthread_mutex_unlock(&s->lock);
}
