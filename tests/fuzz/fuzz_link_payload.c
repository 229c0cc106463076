/*
 * fuzz_link_payload.c — the link's payload decoders (docs/LINK.md, Payloads) straight from the
 * fuzzer: one byte choosing the packet type (modulo 9: the seven types and two unknown ones), then
 * the payload. Each payload is checked by link_check_payload: a decoded one encodes again to the
 * same bytes and holds only allowed values, a refused one leaves its output zero; a decoded
 * CONFIG goes to explorer_init (and, accepted, takes three frames), a decoded FRAME to
 * explorer_step, as the controller would do with them.
 */
#include <stddef.h>
#include <stdint.h>

#include "explore/explorer.h"
#include "explore/link.h"
#include "fuzz_support.h"
#include "link_check.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

void explore_assert_fail(const char *file, int line, const char *expr)
{
    fprintf(stderr, "fuzz: core assertion failed at %s:%d: %s\n", file, line, expr);
    fflush(stderr);
    abort();
}

static explorer_t g_core;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1u || size > 1u + 2u * LINK_MAX_PAYLOAD) {
        return -1;
    }
    link_check_payload((uint8_t)(data[0] % 9u), data + 1, size - 1u, &g_core);
    return 0;
}
