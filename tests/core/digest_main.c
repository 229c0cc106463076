/*
 * digest_main.c — the host side of the host/target determinism check: prints the interval
 * digest line in exactly the format of the Cortex-M self-test image (firmware/platform/cortex_m).
 */
#include <stdio.h>
#include <stdlib.h>

#include "explore/status.h"
#include "digest_params.h"
#include "interval_digest.h"

void explore_assert_fail(const char *file, int line, const char *expr)
{
    fprintf(stderr, "core assertion failed: %s at %s:%d\n", expr, file, line);
    abort();
}

int main(void)
{
    printf("interval_digest seed=%u cases=%u digest=%08x\n", (unsigned)INTERVAL_DIGEST_SEED,
           (unsigned)INTERVAL_DIGEST_CASES,
           (unsigned)interval_digest(INTERVAL_DIGEST_SEED, INTERVAL_DIGEST_CASES));
    return 0;
}
