/*
 * test_rng.h — the seeded generator of the core's property tests: splitmix64, restarted per
 * property from the run's seed and the property's name (so one property can be replayed alone),
 * the seed taken from EXPLORE_TEST_SEED when set. A test file defines TEST_RNG_DEFAULT_SEED
 * before including it to pick its own default.
 */
#ifndef EXPLORE_TEST_RNG_H
#define EXPLORE_TEST_RNG_H

#include <stdint.h>
#include <stdlib.h>

#ifndef TEST_RNG_DEFAULT_SEED
#define TEST_RNG_DEFAULT_SEED UINT64_C(0x5EED1993)
#endif

static uint64_t g_seed = TEST_RNG_DEFAULT_SEED; /* the run's seed */
static uint64_t g_rng;                          /* the generator's state */

/// Next 64 random bits (splitmix64).
static inline uint64_t rnd(void)
{
    uint64_t z = (g_rng += UINT64_C(0x9E3779B97F4A7C15));
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

/// Uniform in [0, n), n > 0.
static inline uint32_t rnd_below(uint32_t n)
{
    return (uint32_t)(rnd() % n);
}

/// Uniform in [0, 1).
static inline long double rnd_unit(void)
{
    return (long double)(rnd() >> 11) / 9007199254740992.0L;
}

/// Restart the generator for the property `name`.
static inline void rng_start(const char *name)
{
    uint64_t h = UINT64_C(1469598103934665603);
    for (const char *p = name; *p != '\0'; ++p) {
        h = (h ^ (uint64_t)(unsigned char)*p) * UINT64_C(1099511628211);
    }
    g_rng = g_seed ^ h;
}

/// Take the run's seed from EXPLORE_TEST_SEED when it is set.
static inline void rng_seed_from_env(void)
{
    const char *seed = getenv("EXPLORE_TEST_SEED");
    if (seed != NULL && *seed != '\0') {
        g_seed = strtoull(seed, NULL, 0);
    }
}

#endif /* EXPLORE_TEST_RNG_H */
