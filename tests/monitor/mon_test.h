/* mon_test: the monitor's cmocka tests use the project's double-precision assert. */
#ifndef MON_TEST_H
#define MON_TEST_H

#include "tw_test.h"

#endif
