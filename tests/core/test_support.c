/*
 * test_support.c — the platform hooks of the core, for the cmocka tests: a broken core
 * assertion becomes a test failure (or an expected one, with expect_assert_failure()).
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "explore/status.h"

void explore_assert_fail(const char *file, int line, const char *expr)
{
    mock_assert(0, expr, file, line);
}
