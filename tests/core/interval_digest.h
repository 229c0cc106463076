/*
 * interval_digest.h — one 32-bit fingerprint of the interval and trig arithmetic.
 *
 * interval_digest() runs a fixed, seeded sequence of every operation of trig.h and interval.h
 * and folds every output into an FNV-1a hash. The same (seed, cases) must give the same value
 * on every target: the host tests pin it, and the Cortex-M QEMU image compares its own result
 * with the host's to prove the core computes bit-identical results there. Plain C99, integers
 * only, no libc: it builds wherever the core builds.
 */
#ifndef EXPLORE_TESTS_INTERVAL_DIGEST_H
#define EXPLORE_TESTS_INTERVAL_DIGEST_H

#include <stdint.h>

/// FNV-1a (32 bit) of every result of `cases` rounds of all interval/trig operations on inputs
/// drawn from a splitmix64 generator seeded with `seed`. About 40 operations per case.
uint32_t interval_digest(uint32_t seed, uint32_t cases);

#endif /* EXPLORE_TESTS_INTERVAL_DIGEST_H */
