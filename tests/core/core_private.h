/*
 * core_private.h — the core's private headers for the test helpers (scene.c, interval_digest.c)
 * and the core benchmark. Those are also built by targets that see only the core's public
 * include dir (the benchmark, the Cortex-M image and its host digest), so the headers are named
 * by their place beside the core's sources.
 */
#ifndef EXPLORE_TESTS_CORE_PRIVATE_H
#define EXPLORE_TESTS_CORE_PRIVATE_H

#include "../../firmware/core/src/explorer_internal.h"
#include "../../firmware/core/src/interval.h"
#include "../../firmware/core/src/trig.h"

#endif /* EXPLORE_TESTS_CORE_PRIVATE_H */
