/* test_http_share: the snapshot exchange: nothing before the first publish;
 * a reader's reference keeps its snapshot alive across later publishes and
 * frees it on release (exactly once); a waiter returns on a publish, after
 * its timeout without one (bounded both sides), and at once after close. */
#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <time.h>

#include <cmocka.h>

#include "twh_share.h"

typedef struct obj {
  int value;
  int *freed; /* counts the frees of this object */
} obj;

static void obj_free(void *p)
{
  obj *o = p;
  (*o->freed)++;
  free(o);
}

static obj *obj_new(int value, int *freed)
{
  obj *o = malloc(sizeof *o);
  assert_non_null(o);
  o->value = value;
  o->freed = freed;
  return o;
}

static double now_s(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void test_references(void **state)
{
  (void)state;
  twh_share *s;
  int freed1 = 0, freed2 = 0;
  uint64_t v = 99;
  assert_int_equal(twh_share_create(obj_free, &s), 0);
  assert_null(twh_share_acquire(s, &v));
  assert_int_equal(v, 0);
  assert_int_equal(twh_share_publish(s, obj_new(1, &freed1)), 0);
  twh_ref *r = twh_share_acquire(s, &v);
  assert_int_equal(v, 1);
  assert_int_equal(((const obj *)twh_ref_get(r))->value, 1);
  assert_int_equal(twh_share_publish(s, obj_new(2, &freed2)), 0);
  assert_int_equal(freed1, 0); /* still referenced */
  assert_int_equal(((const obj *)twh_ref_get(r))->value, 1);
  twh_share_release(s, r);
  assert_int_equal(freed1, 1);
  twh_ref *r2 = twh_share_acquire(s, &v);
  assert_int_equal(v, 2);
  assert_int_equal(((const obj *)twh_ref_get(r2))->value, 2);
  twh_share_release(s, r2);
  assert_int_equal(freed2, 0); /* the exchange's own reference */
  twh_share_destroy(s);
  assert_int_equal(freed1, 1);
  assert_int_equal(freed2, 1);
}

typedef struct waiter {
  twh_share *s;
  uint64_t got;
} waiter;

static void *wait_thread(void *arg)
{
  waiter *w = arg;
  w->got = twh_share_wait(w->s, 0, 5000);
  return NULL;
}

static void test_wait(void **state)
{
  (void)state;
  twh_share *s;
  int freed = 0;
  pthread_t t;
  assert_int_equal(twh_share_create(obj_free, &s), 0);
  double t0 = now_s();
  assert_int_equal(twh_share_wait(s, 0, 100), 0); /* timeout, nothing published */
  double dt = now_s() - t0;
  assert_true(dt >= 0.099 && dt < 1.0);
  waiter w = {s, 99};
  assert_int_equal(pthread_create(&t, NULL, wait_thread, &w), 0);
  assert_int_equal(twh_share_publish(s, obj_new(1, &freed)), 0);
  pthread_join(t, NULL);
  assert_int_equal(w.got, 1);
  twh_share_close(s);
  t0 = now_s();
  assert_int_equal(twh_share_wait(s, 1, 5000), 0); /* closed: at once */
  assert_true(now_s() - t0 < 1.0);
  twh_share_destroy(s);
  assert_int_equal(freed, 1);
}

int main(void)
{
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_references), cmocka_unit_test(test_wait)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
