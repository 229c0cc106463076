/*
 * digest_main.c — the host side of the host/target determinism check: prints the interval
 * digest line in exactly the format of the Cortex-M self-test image (firmware/platform/cortex_m).
 */
#include <stdio.h>
#include <stdlib.h>

#include "explore/explorer.h"
#include "digest_params.h"
#include "interval_digest.h"
#include "scene.h"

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
    static explorer_t explorer;
    explorer_def_t def = explorer_default_def();
    if (explorer_init(&explorer, &def) != EXPLORE_OK || scene_build(&explorer) != EXPLORE_OK) {
        fprintf(stderr, "scene_build failed\n");
        return 1;
    }
    printf("scene_digest digest=%08x\n", (unsigned)scene_digest(&explorer));
    return 0;
}
