/* consumer — the exploration core from its installed package: one static explorer, set up. */
#include <stdio.h>
#include <stdlib.h>

#include "explore/explorer.h"

static explorer_t ex;

/* The platform's half of EXPLORE_ASSERT (explore/status.h). */
void explore_assert_fail(const char *file, int line, const char *expr)
{
    fprintf(stderr, "consumer: assertion failed: %s:%d: %s\n", file, line, expr);
    abort();
}

int main(void)
{
    explorer_def_t def = explorer_default_def();
    explore_status_t st = explorer_init(&ex, &def);
    if (st != EXPLORE_OK) {
        fprintf(stderr, "consumer: explorer_init failed (%d)\n", (int)st);
        return 1;
    }
    printf("consumer: explorer_init ok (explorer_t is %lu bytes)\n", (unsigned long)sizeof ex);
    return 0;
}
