/*
 * fuzz_support.h — what the fuzz targets share: a checked invariant that stops the run with a
 * message (a finding, whatever NDEBUG says), and a reader that takes fixed-width fields off the
 * fuzzer's input, reading zeros once it runs out (so every input is a valid one).
 *
 * Header only (static inline), for the C and the C++ targets.
 */
#ifndef EXPLORE_FUZZ_SUPPORT_H
#define EXPLORE_FUZZ_SUPPORT_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/// Stop the run (a finding) when `cond` does not hold: the invariant and where it was checked
/// go to stderr, then abort(), which libFuzzer reports as a crash and keeps the input of.
#define FUZZ_CHECK(cond)                                                                        \
    do {                                                                                        \
        if (!(cond)) {                                                                          \
            fuzz_fail(__FILE__, __LINE__, #cond);                                               \
        }                                                                                       \
    } while (0)

static inline void fuzz_fail(const char *file, int line, const char *what)
{
    fprintf(stderr, "fuzz: invariant broken at %s:%d: %s\n", file, line, what);
    fflush(stderr);
    abort();
}

/// The fuzzer's input, read front to back.
typedef struct fuzz_reader {
    const uint8_t *p;            ///< next byte
    size_t n;                    ///< bytes left
} fuzz_reader_t;

static inline fuzz_reader_t fuzz_reader_init(const uint8_t *data, size_t size)
{
    fuzz_reader_t r;
    r.p = data;
    r.n = size;
    return r;
}

/// Bytes left.
static inline size_t fuzz_left(const fuzz_reader_t *r)
{
    return r->n;
}

/// The next `n` bytes into out (little-endian fields are read from them); zeros past the end.
static inline void fuzz_take(fuzz_reader_t *r, void *out, size_t n)
{
    size_t k = n < r->n ? n : r->n;
    memcpy(out, r->p, k);
    memset((uint8_t *)out + k, 0, n - k);
    r->p += k;
    r->n -= k;
}

static inline uint8_t fuzz_u8(fuzz_reader_t *r)
{
    uint8_t b[1];
    fuzz_take(r, b, 1);
    return b[0];
}

static inline uint16_t fuzz_u16(fuzz_reader_t *r)
{
    uint8_t b[2];
    fuzz_take(r, b, 2);
    return (uint16_t)(b[0] | (uint16_t)(b[1] << 8));
}

static inline uint32_t fuzz_u32(fuzz_reader_t *r)
{
    uint8_t b[4];
    fuzz_take(r, b, 4);
    return (uint32_t)b[0] | ((uint32_t)b[1] << 8) | ((uint32_t)b[2] << 16) | ((uint32_t)b[3] << 24);
}

static inline uint64_t fuzz_u64(fuzz_reader_t *r)
{
    uint64_t lo = fuzz_u32(r);
    uint64_t hi = fuzz_u32(r);
    return lo | (hi << 32);
}

/* Two's complement reinterpretations, without implementation-defined conversions. */
static inline int16_t fuzz_i16(fuzz_reader_t *r)
{
    uint16_t u = fuzz_u16(r);
    int16_t v;
    memcpy(&v, &u, sizeof v);
    return v;
}

static inline int32_t fuzz_i32(fuzz_reader_t *r)
{
    uint32_t u = fuzz_u32(r);
    int32_t v;
    memcpy(&v, &u, sizeof v);
    return v;
}

static inline int64_t fuzz_i64(fuzz_reader_t *r)
{
    uint64_t u = fuzz_u64(r);
    int64_t v;
    memcpy(&v, &u, sizeof v);
    return v;
}

#endif /* EXPLORE_FUZZ_SUPPORT_H */
