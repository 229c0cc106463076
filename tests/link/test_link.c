/*
 * test_link.c — the serial link library (firmware/link, docs/LINK.md), layer by layer:
 *   CRC-32: the check value, the empty input, incremental = one-shot, every table entry against
 *           the bitwise algorithm;
 *   COBS:   the standard examples (with the 254-byte block rule made explicit), runs around the
 *           254 boundary, random round trips (encoded output never holds 0x00), malformed input;
 *   packets and the receiver: the example of docs/LINK.md byte for byte, every type
 *           round-trips byte by byte, every refusal reason is produced and counted,
 *           resynchronisation after garbage and after an overrun, seq gaps and the wrap of seq;
 *   payloads: FRAME empty and full field for field, counts above capacity, truncated and
 *           over-long payloads, CMD, HELLO, STATUS from a real explorer, CONFIG accepted by
 *           explorer_init after the round trip.
 * Random data comes from a fixed-seed generator, so every run tests the same bytes.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <string.h>

#include "explore/explorer.h"
#include "explore/explorer_views.h"
#include "explore/link.h"

void explore_assert_fail(const char *file, int line, const char *expr)
{
    mock_assert(0, expr, file, line);
}

/* ---- helpers ------------------------------------------------------------------------------ */

/* xorshift32: a fixed sequence of test data. */
static uint32_t rng_state = 0x12345678u;

static void rng_seed(uint32_t s)
{
    rng_state = s != 0 ? s : 1u;
}

static uint32_t rng_next(void)
{
    uint32_t x = rng_state;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    rng_state = x;
    return x;
}

static uint32_t rng_below(uint32_t n)
{
    return rng_next() % n;
}

static uint8_t rng_byte(void)
{
    return (uint8_t)(rng_next() >> 24);
}

/* Random bytes; zero_pct of them 0x00 (0: none, 100: all). */
static void rng_fill(uint8_t *p, size_t n, uint32_t zero_pct)
{
    for (size_t i = 0; i < n; ++i) {
        if (rng_below(100) < zero_pct) {
            p[i] = 0;
        } else {
            uint8_t b = rng_byte();
            p[i] = b != 0 ? b : 0x5Au;
        }
    }
}

/* The CRC bit by bit, as ISO-HDLC defines it. */
static uint32_t ref_crc32(const uint8_t *p, size_t n)
{
    uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < n; ++i) {
        c ^= p[i];
        for (int k = 0; k < 8; ++k) {
            c = (c & 1u) ? (c >> 1) ^ 0xEDB88320u : c >> 1;
        }
    }
    return c ^ 0xFFFFFFFFu;
}

static void le32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

/* A packet built by hand, header fields as given (so that they can be wrong): version, type,
 * seq, the length field, `n` payload bytes, the CRC (xor crc_flip: 0 for a right one); COBS
 * and the 0x00. `flip_at` >= 0 flips that byte of the packet after the CRC was computed (a
 * damaged byte). Returns the wire length. */
static size_t raw_packet(uint8_t version, uint8_t type, uint32_t seq, uint16_t length_field,
                         const uint8_t *payload, size_t n, uint32_t crc_flip, long flip_at,
                         uint8_t *wire, size_t cap)
{
    static uint8_t body[LINK_MAX_PACKET + 64];
    assert_true(LINK_HEADER_BYTES + n + LINK_CRC_BYTES <= sizeof body);
    body[0] = version;
    body[1] = type;
    le32(&body[2], seq);
    body[6] = (uint8_t)length_field;
    body[7] = (uint8_t)(length_field >> 8);
    if (n > 0) {
        memcpy(&body[LINK_HEADER_BYTES], payload, n);
    }
    const size_t len = LINK_HEADER_BYTES + n;
    le32(&body[len], link_crc32(0, body, len) ^ crc_flip);
    const size_t total = len + LINK_CRC_BYTES;
    if (flip_at >= 0) {
        assert_true((size_t)flip_at < total);
        body[flip_at] ^= 0x20u;
    }
    const size_t enc = link_cobs_encode(body, total, wire, cap);
    assert_true(enc > 0 && enc < cap);
    wire[enc] = 0;
    return enc + 1;
}

/* What feeding bytes gave: every return other than -1, in order, and the last packet. */
typedef struct feed_result {
    int codes[512];
    size_t count;
    size_t last_code_at;         /* index of the byte that gave the last code */
} feed_result_t;

static feed_result_t feed(link_rx_t *rx, const uint8_t *p, size_t n, link_packet_t *pkt)
{
    feed_result_t r;
    memset(&r, 0, sizeof r);
    for (size_t i = 0; i < n; ++i) {
        const int c = link_rx_byte(rx, p[i], pkt);
        if (c != -1) {
            assert_true(r.count < sizeof r.codes / sizeof r.codes[0]);
            r.codes[r.count++] = c;
            r.last_code_at = i;
        }
    }
    return r;
}

/* Feed one packet's wire bytes; assert it is the only event, at its last byte, and is `want`. */
static void feed_one(link_rx_t *rx, const uint8_t *wire, size_t n, link_packet_t *pkt, int want)
{
    const feed_result_t r = feed(rx, wire, n, pkt);
    assert_int_equal(r.count, 1);
    assert_int_equal(r.codes[0], want);
    assert_int_equal(r.last_code_at, n - 1);
}

static bool all_zero(const void *p, size_t n)
{
    const uint8_t *b = p;
    for (size_t i = 0; i < n; ++i) {
        if (b[i] != 0) {
            return false;
        }
    }
    return true;
}

/* ---- CRC-32 ------------------------------------------------------------------------------- */

static void test_crc_check_value(void **state)
{
    (void)state;
    const uint8_t check[] = "123456789";
    assert_int_equal(link_crc32(0, check, 9), 0xCBF43926u);
    const uint8_t fox[] = "The quick brown fox jumps over the lazy dog";
    assert_int_equal(link_crc32(0, fox, sizeof fox - 1), 0x414FA339u);
    assert_int_equal(link_crc32(0, NULL, 0), 0u);
    assert_int_equal(link_crc32(0, check, 0), 0u);
    /* nothing more changes nothing */
    assert_int_equal(link_crc32(0xCBF43926u, check, 0), 0xCBF43926u);
    const uint8_t zero = 0;
    assert_int_equal(link_crc32(0, &zero, 1), 0xD202EF8Du);
}

static void test_crc_incremental(void **state)
{
    (void)state;
    rng_seed(11);
    uint8_t buf[1500];
    rng_fill(buf, sizeof buf, 10);
    const uint32_t whole = link_crc32(0, buf, sizeof buf);
    assert_int_equal(whole, ref_crc32(buf, sizeof buf));
    for (size_t cut = 0; cut <= sizeof buf; cut += 7) {
        const uint32_t a = link_crc32(0, buf, cut);
        assert_int_equal(link_crc32(a, buf + cut, sizeof buf - cut), whole);
    }
    /* three pieces, byte by byte */
    uint32_t c = 0;
    for (size_t i = 0; i < sizeof buf; ++i) {
        c = link_crc32(c, &buf[i], 1);
    }
    assert_int_equal(c, whole);
}

/* Every table entry: the CRC of one byte b exercises entry b ^ 0xFF alone. */
static void test_crc_table_matches_bitwise(void **state)
{
    (void)state;
    for (uint32_t b = 0; b < 256; ++b) {
        const uint8_t byte = (uint8_t)b;
        assert_int_equal(link_crc32(0, &byte, 1), ref_crc32(&byte, 1));
    }
    rng_seed(12);
    uint8_t buf[300];
    for (int t = 0; t < 200; ++t) {
        const size_t n = rng_below(sizeof buf + 1);
        rng_fill(buf, n, 5);
        assert_int_equal(link_crc32(0, buf, n), ref_crc32(buf, n));
    }
}

/* ---- COBS --------------------------------------------------------------------------------- */

static void check_cobs(const uint8_t *in, size_t n, const uint8_t *want, size_t want_n)
{
    uint8_t enc[600];
    uint8_t dec[600];
    assert_int_equal(link_cobs_encode(in, n, enc, sizeof enc), want_n);
    assert_memory_equal(enc, want, want_n);
    assert_int_equal(link_cobs_decode(enc, want_n, dec, sizeof dec), (long)n);
    if (n > 0) {
        assert_memory_equal(dec, in, n);
    }
}

static void test_cobs_standard_examples(void **state)
{
    (void)state;
    check_cobs(NULL, 0, (const uint8_t[]){0x01}, 1);
    check_cobs((const uint8_t[]){0x00}, 1, (const uint8_t[]){0x01, 0x01}, 2);
    check_cobs((const uint8_t[]){0x00, 0x00}, 2, (const uint8_t[]){0x01, 0x01, 0x01}, 3);
    check_cobs((const uint8_t[]){0x00, 0x11, 0x00}, 3, (const uint8_t[]){0x01, 0x02, 0x11, 0x01}, 4);
    check_cobs((const uint8_t[]){0x11, 0x22, 0x00, 0x33}, 4,
               (const uint8_t[]){0x03, 0x11, 0x22, 0x02, 0x33}, 5);
    check_cobs((const uint8_t[]){0x11, 0x22, 0x33, 0x44}, 4,
               (const uint8_t[]){0x05, 0x11, 0x22, 0x33, 0x44}, 5);
    check_cobs((const uint8_t[]){0x11, 0x00, 0x00, 0x00}, 4,
               (const uint8_t[]){0x02, 0x11, 0x01, 0x01, 0x01}, 5);

    uint8_t in[260];
    uint8_t want[264];
    /* 254 non-zero bytes 01..FE: one full block, FF + the 254 bytes, and nothing after it (a
     * full block stands for no zero, and the data ends there): 255 bytes, no trailing 01. */
    for (int i = 0; i < 254; ++i) {
        in[i] = (uint8_t)(i + 1);
    }
    want[0] = 0xFF;
    memcpy(&want[1], in, 254);
    check_cobs(in, 254, want, 255);

    /* 00 01 .. FE (255 bytes) → 01 FF 01 .. FE */
    in[0] = 0;
    for (int i = 1; i < 255; ++i) {
        in[i] = (uint8_t)i;
    }
    want[0] = 0x01;
    want[1] = 0xFF;
    memcpy(&want[2], &in[1], 254);
    check_cobs(in, 255, want, 256);

    /* 01 .. FF (255 bytes) → FF 01 .. FE 02 FF */
    for (int i = 0; i < 255; ++i) {
        in[i] = (uint8_t)(i + 1);
    }
    want[0] = 0xFF;
    memcpy(&want[1], in, 254);
    want[255] = 0x02;
    want[256] = 0xFF;
    check_cobs(in, 255, want, 257);

    /* 02 .. FF 00 (255 bytes) → FF 02 .. FF 01 01 */
    for (int i = 0; i < 254; ++i) {
        in[i] = (uint8_t)(i + 2);
    }
    in[254] = 0;
    want[0] = 0xFF;
    memcpy(&want[1], in, 254);
    want[255] = 0x01;
    want[256] = 0x01;
    check_cobs(in, 255, want, 257);

    /* 03 .. FF 00 01 (255 bytes) → FE 03 .. FF 02 01 */
    for (int i = 0; i < 253; ++i) {
        in[i] = (uint8_t)(i + 3);
    }
    in[253] = 0;
    in[254] = 1;
    want[0] = 0xFE;
    memcpy(&want[1], in, 253);
    want[254] = 0x02;
    want[255] = 0x01;
    check_cobs(in, 255, want, 256);
}

/* The equivalent form of a final full block with an empty block after it decodes the same. */
static void test_cobs_full_block_then_empty_block(void **state)
{
    (void)state;
    uint8_t enc[256];
    uint8_t dec[300];
    enc[0] = 0xFF;
    memset(&enc[1], 0x11, 254);
    enc[255] = 0x01;
    assert_int_equal(link_cobs_decode(enc, 256, dec, sizeof dec), 254);
    assert_int_equal(link_cobs_decode(enc, 255, dec, sizeof dec), 254);
    for (int i = 0; i < 254; ++i) {
        assert_int_equal(dec[i], 0x11);
    }
}

/* Runs of non-zero bytes from 1 to 3 blocks long, with and without a zero at either end. */
static void test_cobs_runs_around_254(void **state)
{
    (void)state;
    static uint8_t in[800];
    static uint8_t enc[820];
    static uint8_t dec[820];
    for (size_t run = 1; run <= 764; ++run) {
        for (int shape = 0; shape < 4; ++shape) {
            size_t n = 0;
            if (shape & 1) {
                in[n++] = 0;
            }
            for (size_t k = 0; k < run; ++k) {
                in[n++] = (uint8_t)(1u + k % 255u);
            }
            if (shape & 2) {
                in[n++] = 0;
            }
            const size_t e = link_cobs_encode(in, n, enc, sizeof enc);
            assert_true(e > 0 && e <= n + n / 254u + 1u);
            if (shape == 0) {
                /* all non-zero: one code byte for each started 254 bytes */
                assert_int_equal(e, run + (run + 253u) / 254u);
            }
            assert_null(memchr(enc, 0, e));
            assert_int_equal(link_cobs_decode(enc, e, dec, sizeof dec), (long)n);
            assert_memory_equal(dec, in, n);
        }
    }
}

static void test_cobs_random_round_trips(void **state)
{
    (void)state;
    rng_seed(13);
    static uint8_t in[1200];
    static uint8_t enc[1300];
    static uint8_t dec[1300];
    for (int t = 0; t < 3000; ++t) {
        const size_t n = rng_below(sizeof in + 1);
        uint32_t zero_pct = rng_below(20);
        if (t % 5 < 3) {
            zero_pct = t % 5 == 0 ? 0u : t % 5 == 1 ? 50u : 100u;
        }
        rng_fill(in, n, zero_pct);
        const size_t e = link_cobs_encode(in, n, enc, sizeof enc);
        assert_true(e >= n + 1u || n == 0);
        assert_true(e > 0 && e <= n + n / 254u + 1u);
        assert_null(memchr(enc, 0, e));
        assert_int_equal(link_cobs_decode(enc, e, dec, sizeof dec), (long)n);
        if (n > 0) {
            assert_memory_equal(dec, in, n);
        }
        /* in place, as the receiver decodes */
        assert_int_equal(link_cobs_decode(enc, e, enc, sizeof enc), (long)n);
        if (n > 0) {
            assert_memory_equal(enc, in, n);
        }
    }
}

static void test_cobs_malformed_refused(void **state)
{
    (void)state;
    uint8_t out[64];
    /* a zero inside: as a code byte, as a data byte */
    assert_int_equal(link_cobs_decode((const uint8_t[]){0x03, 0x11, 0x22, 0x00, 0x33}, 5, out, sizeof out), -1);
    assert_int_equal(link_cobs_decode((const uint8_t[]){0x03, 0x11, 0x00, 0x02, 0x33}, 5, out, sizeof out), -1);
    assert_int_equal(link_cobs_decode((const uint8_t[]){0x00}, 1, out, sizeof out), -1);
    /* a code past the end */
    assert_int_equal(link_cobs_decode((const uint8_t[]){0x05, 0x11, 0x22}, 3, out, sizeof out), -1);
    assert_int_equal(link_cobs_decode((const uint8_t[]){0x02, 0x11, 0x03, 0x22}, 4, out, sizeof out), -1);
    assert_int_equal(link_cobs_decode((const uint8_t[]){0xFF}, 1, out, sizeof out), -1);
    /* nothing is no encoding */
    assert_int_equal(link_cobs_decode((const uint8_t[]){0x01}, 0, out, sizeof out), -1);
    assert_int_equal(link_cobs_decode(NULL, 3, out, sizeof out), -1);
    /* the result does not fit */
    const uint8_t ok[] = {0x03, 0x11, 0x22, 0x02, 0x33};
    assert_int_equal(link_cobs_decode(ok, 5, out, 4), 4);
    assert_int_equal(link_cobs_decode(ok, 5, out, 3), -1);
    assert_int_equal(link_cobs_decode(ok, 5, out, 0), -1);
}

static void test_cobs_encode_room(void **state)
{
    (void)state;
    rng_seed(14);
    uint8_t in[600];
    uint8_t enc[620];
    rng_fill(in, sizeof in, 3);
    const size_t e = link_cobs_encode(in, sizeof in, enc, sizeof enc);
    assert_true(e > sizeof in);
    for (size_t cap = 0; cap < e; ++cap) {
        assert_int_equal(link_cobs_encode(in, sizeof in, enc, cap), 0);
    }
    assert_int_equal(link_cobs_encode(in, sizeof in, enc, e), e);
    assert_int_equal(link_cobs_encode(NULL, 0, enc, 0), 0);
    assert_int_equal(link_cobs_encode(NULL, 0, enc, 1), 1);
    assert_int_equal(link_cobs_encode(NULL, 5, enc, sizeof enc), 0);
}

/* ---- packets and the receiver ------------------------------------------------------------- */

static link_rx_t rx;
static link_packet_t pkt;
static uint8_t wire[LINK_MAX_WIRE + 64];

static void test_packet_every_type_round_trip(void **state)
{
    (void)state;
    link_rx_init(&rx);
    rng_seed(21);
    size_t bytes = 0;
    for (uint8_t type = LINK_TYPE_FRAME; type <= LINK_TYPE_CONFIG; ++type) {
        uint8_t payload[300];
        const uint16_t n = (uint16_t)(type * 40u);
        rng_fill(payload, n, 20);
        const uint32_t seq = 1000u + type;
        const size_t w = link_packet_encode(type, seq, payload, n, wire, sizeof wire);
        assert_true(w > 0);
        assert_int_equal(wire[w - 1], 0);
        assert_null(memchr(wire, 0, w - 1));
        memset(&pkt, 0xAA, sizeof pkt);
        feed_one(&rx, wire, w, &pkt, LINK_OK);
        assert_int_equal(pkt.type, type);
        assert_int_equal(pkt.seq, seq);
        assert_int_equal(pkt.length, n);
        assert_memory_equal(pkt.payload, payload, n);
        bytes += w;
    }
    assert_int_equal(rx.stats.packets, 6);
    assert_int_equal(rx.stats.refused, 0);
    assert_int_equal(rx.stats.bytes, bytes);
    assert_int_equal(rx.stats.gaps, 0);
    assert_int_equal(rx.stats.lost, 0);
}

static void test_packet_sizes(void **state)
{
    (void)state;
    static uint8_t payload[LINK_MAX_PAYLOAD + 1];
    /* the largest payload, no zero in it (the longest encoding) */
    memset(payload, 0xEE, sizeof payload);
    const size_t w = link_packet_encode(LINK_TYPE_STATUS, 0x01010101u, payload, LINK_MAX_PAYLOAD, wire,
                                        LINK_MAX_WIRE);
    assert_true(w > LINK_MAX_PACKET && w <= LINK_MAX_WIRE);
    link_rx_init(&rx);
    feed_one(&rx, wire, w, &pkt, LINK_OK);
    assert_int_equal(pkt.length, LINK_MAX_PAYLOAD);
    assert_memory_equal(pkt.payload, payload, LINK_MAX_PAYLOAD);
    /* too long, no room */
    assert_int_equal(link_packet_encode(LINK_TYPE_STATUS, 0, payload, LINK_MAX_PAYLOAD + 1, wire, sizeof wire), 0);
    assert_int_equal(link_packet_encode(LINK_TYPE_STATUS, 0x01010101u, payload, LINK_MAX_PAYLOAD, wire, w - 1), 0);
    assert_int_equal(link_packet_encode(LINK_TYPE_STATUS, 0x01010101u, payload, LINK_MAX_PAYLOAD, wire, w), w);
    assert_int_equal(link_packet_encode(LINK_TYPE_STATUS, 0, NULL, 3, wire, sizeof wire), 0);
    /* the empty payload: header and CRC alone */
    const size_t e = link_packet_encode(LINK_TYPE_HELLO, 7, NULL, 0, wire, sizeof wire);
    assert_true(e >= LINK_HEADER_BYTES + LINK_CRC_BYTES + 2u);
    feed_one(&rx, wire, e, &pkt, LINK_OK);
    assert_int_equal(pkt.length, 0);
    assert_int_equal(pkt.type, LINK_TYPE_HELLO);
}

/* The example of docs/LINK.md (Packets, Example), byte for byte. */
static void test_packet_spec_example(void **state)
{
    (void)state;
    const link_hello_t h = {LINK_VERSION, LINK_CPU_CORTEX_M4F, 168000000u, 131072u, 2000u};
    uint8_t payload[32];
    const size_t n = link_hello_put(&h, payload, sizeof payload);
    assert_int_equal(n, 14);
    /* version 3 (LINK_VERSION): a version of its own would give other bytes */
    assert_int_equal(LINK_VERSION, 3);
    const uint8_t want[] = {0x03, 0x03, 0x04, 0x01, 0x01, 0x01, 0x02, 0x0E, 0x03, 0x03, 0x01, 0x04,
                            0x7A, 0x03, 0x0A, 0x01, 0x02, 0x02, 0x03, 0xD0, 0x07, 0x01, 0x05, 0x13,
                            0x27, 0x9A, 0x0E, 0x00};
    const size_t w = link_packet_encode(LINK_TYPE_HELLO, 0, payload, (uint16_t)n, wire, sizeof wire);
    assert_int_equal(w, sizeof want);
    assert_memory_equal(wire, want, sizeof want);
    const uint8_t body[] = {0x03, 0x04, 0x00, 0x00, 0x00, 0x00, 0x0E, 0x00, 0x03, 0x01, 0x00,
                            0x7A, 0x03, 0x0A, 0x00, 0x00, 0x02, 0x00, 0xD0, 0x07, 0x00, 0x00};
    assert_int_equal(link_crc32(0, body, sizeof body), 0x0E9A2713u);
}

static void expect_refusal(const uint8_t *w, size_t n, link_error_t why)
{
    const link_rx_stats_t before = rx.stats;
    feed_one(&rx, w, n, &pkt, (int)why);
    assert_int_equal(rx.stats.refused, before.refused + 1u);
    assert_int_equal(rx.stats.refused_by[why], before.refused_by[why] + 1u);
    assert_int_equal(rx.stats.packets, before.packets);
    for (int k = 0; k < LINK_ERR_COUNT; ++k) {
        if (k != (int)why) {
            assert_int_equal(rx.stats.refused_by[k], before.refused_by[k]);
        }
    }
}

static void test_rx_every_refusal(void **state)
{
    (void)state;
    link_rx_init(&rx);
    uint8_t payload[40];
    rng_seed(22);
    rng_fill(payload, sizeof payload, 10);
    size_t n;

    /* crc: a wrong CRC; and every single byte of a packet damaged in turn (the CRC is checked
     * before anything in the header is believed, so a damaged version or type is a CRC error) */
    n = raw_packet(LINK_VERSION, LINK_TYPE_FRAME, 1, sizeof payload, payload, sizeof payload, 1u, -1, wire,
                   sizeof wire);
    expect_refusal(wire, n, LINK_ERR_CRC);
    for (long at = 0; at < (long)(LINK_HEADER_BYTES + sizeof payload + LINK_CRC_BYTES); ++at) {
        n = raw_packet(LINK_VERSION, LINK_TYPE_FRAME, 1, sizeof payload, payload, sizeof payload, 0, at,
                       wire, sizeof wire);
        expect_refusal(wire, n, LINK_ERR_CRC);
    }

    /* version */
    n = raw_packet(LINK_VERSION + 1u, LINK_TYPE_FRAME, 2, sizeof payload, payload, sizeof payload, 0, -1,
                   wire, sizeof wire);
    expect_refusal(wire, n, LINK_ERR_VERSION);
    n = raw_packet(0, LINK_TYPE_FRAME, 2, sizeof payload, payload, sizeof payload, 0, -1, wire, sizeof wire);
    expect_refusal(wire, n, LINK_ERR_VERSION);

    /* type */
    const uint8_t bad_types[] = {0, 8, 0x80, 0xFF};
    for (size_t k = 0; k < sizeof bad_types; ++k) {
        n = raw_packet(LINK_VERSION, bad_types[k], 3, sizeof payload, payload, sizeof payload, 0, -1, wire,
                       sizeof wire);
        expect_refusal(wire, n, LINK_ERR_TYPE);
    }

    /* length: one more, one less, zero, and beyond LINK_MAX_PAYLOAD with a payload that big */
    const uint16_t bad_lengths[] = {sizeof payload + 1, sizeof payload - 1, 0, 0xFFFF};
    for (size_t k = 0; k < sizeof bad_lengths / sizeof bad_lengths[0]; ++k) {
        n = raw_packet(LINK_VERSION, LINK_TYPE_CMD, 4, bad_lengths[k], payload, sizeof payload, 0, -1, wire,
                       sizeof wire);
        expect_refusal(wire, n, LINK_ERR_LENGTH);
    }
    static uint8_t big[LINK_MAX_PAYLOAD + 1];
    memset(big, 0x33, sizeof big);
    for (size_t i = 0; i < sizeof big; i += 100) {
        big[i] = 0; /* zeros keep the encoding within the wire limit */
    }
    n = raw_packet(LINK_VERSION, LINK_TYPE_STATUS, 5, LINK_MAX_PAYLOAD + 1, big, sizeof big, 0, -1, wire,
                   sizeof wire);
    assert_true(n <= LINK_MAX_WIRE);
    expect_refusal(wire, n, LINK_ERR_LENGTH);

    /* short: fewer bytes than a header and a CRC (a right CRC over what there is) */
    for (size_t len = 1; len < LINK_HEADER_BYTES + LINK_CRC_BYTES; ++len) {
        uint8_t body[LINK_HEADER_BYTES + LINK_CRC_BYTES] = {LINK_VERSION, LINK_TYPE_FRAME, 0, 0, 0, 0, 0, 0};
        if (len > LINK_CRC_BYTES) {
            le32(&body[len - LINK_CRC_BYTES], link_crc32(0, body, len - LINK_CRC_BYTES));
        }
        const size_t e = link_cobs_encode(body, len, wire, sizeof wire);
        wire[e] = 0;
        expect_refusal(wire, e + 1, LINK_ERR_SHORT);
    }
    /* "01 00": the encoding of no byte at all */
    expect_refusal((const uint8_t[]){0x01, 0x00}, 2, LINK_ERR_SHORT);

    /* cobs: a block that runs past the 0x00 */
    expect_refusal((const uint8_t[]){0x05, 0x11, 0x22, 0x00}, 4, LINK_ERR_COBS);
    n = link_packet_encode(LINK_TYPE_FRAME, 9, payload, sizeof payload, wire, sizeof wire);
    assert_true(n < 254u);
    wire[0] = 0xFF; /* the first block now claims 254 bytes, more than there are */
    expect_refusal(wire, n, LINK_ERR_COBS);

    /* every reason counted once at least, and the total is their sum */
    uint32_t sum = 0;
    for (int k = 1; k < LINK_ERR_COUNT; ++k) {
        sum += rx.stats.refused_by[k];
    }
    assert_int_equal(rx.stats.refused, sum);
    assert_int_equal(rx.stats.refused_by[0], 0);
    assert_int_equal(rx.stats.packets, 0);

    /* and the receiver still takes a good packet */
    n = link_packet_encode(LINK_TYPE_FRAME, 10, payload, sizeof payload, wire, sizeof wire);
    feed_one(&rx, wire, n, &pkt, LINK_OK);
    assert_int_equal(pkt.seq, 10);
}

static void test_rx_overrun_then_resync(void **state)
{
    (void)state;
    link_rx_init(&rx);
    static uint8_t junk[3 * LINK_MAX_WIRE];
    memset(junk, 0x42, sizeof junk);
    /* LINK_MAX_WIRE - 1 non-zero bytes may still be a packet: no overrun (a bad one, though) */
    feed_result_t r = feed(&rx, junk, LINK_MAX_WIRE - 1u, &pkt);
    assert_int_equal(r.count, 0);
    r = feed(&rx, (const uint8_t[]){0x00}, 1, &pkt);
    assert_int_equal(r.count, 1);
    assert_int_not_equal(r.codes[0], LINK_ERR_OVERRUN);
    assert_int_equal(rx.stats.refused_by[LINK_ERR_OVERRUN], 0);

    /* the LINK_MAX_WIRE-th byte without a 0x00 overruns, once, however long it goes on */
    r = feed(&rx, junk, sizeof junk, &pkt);
    assert_int_equal(r.count, 1);
    assert_int_equal(r.codes[0], LINK_ERR_OVERRUN);
    assert_int_equal(r.last_code_at, LINK_MAX_WIRE - 1u);
    assert_int_equal(rx.stats.refused_by[LINK_ERR_OVERRUN], 1);
    /* a packet sent meanwhile is swallowed, up to its 0x00 ... */
    uint8_t payload[20];
    memset(payload, 0x10, sizeof payload);
    size_t n = link_packet_encode(LINK_TYPE_CMD, 1, payload, sizeof payload, wire, sizeof wire);
    r = feed(&rx, wire, n, &pkt);
    assert_int_equal(r.count, 0);
    /* ... and the next one is received */
    n = link_packet_encode(LINK_TYPE_CMD, 2, payload, sizeof payload, wire, sizeof wire);
    feed_one(&rx, wire, n, &pkt, LINK_OK);
    assert_int_equal(pkt.seq, 2);
    assert_int_equal(rx.stats.packets, 1);
    assert_int_equal(rx.stats.refused_by[LINK_ERR_OVERRUN], 1);
}

static void test_rx_garbage_resync(void **state)
{
    (void)state;
    link_rx_init(&rx);
    rng_seed(23);
    uint8_t payload[64];
    rng_fill(payload, sizeof payload, 10);
    uint8_t stream[4096];
    size_t n = 0;
    /* started mid-packet: the tail of one, its 0x00, then good packets */
    uint8_t garbage[300];
    rng_fill(garbage, sizeof garbage, 0);
    memcpy(&stream[n], garbage, sizeof garbage);
    n += sizeof garbage;
    stream[n++] = 0;
    for (uint32_t seq = 0; seq < 3; ++seq) {
        n += link_packet_encode(LINK_TYPE_FRAME, seq, payload, sizeof payload, &stream[n], sizeof stream - n);
    }
    /* garbage holding zeros between packets */
    rng_fill(garbage, sizeof garbage, 30);
    memcpy(&stream[n], garbage, sizeof garbage);
    n += sizeof garbage;
    stream[n++] = 0;
    n += link_packet_encode(LINK_TYPE_FRAME, 3, payload, sizeof payload, &stream[n], sizeof stream - n);

    const feed_result_t r = feed(&rx, stream, n, &pkt);
    assert_int_equal(rx.stats.packets, 4);
    assert_int_equal(pkt.seq, 3);
    assert_memory_equal(pkt.payload, payload, sizeof payload);
    assert_true(rx.stats.refused >= 1);
    assert_int_equal(r.count, rx.stats.packets + rx.stats.refused);
    assert_int_equal(rx.stats.gaps, 0);
    assert_int_equal(rx.stats.bytes, n);
}

static void test_rx_empty_packets_not_counted(void **state)
{
    (void)state;
    link_rx_init(&rx);
    feed_result_t r = feed(&rx, (const uint8_t[]){0, 0, 0, 0}, 4, &pkt);
    assert_int_equal(r.count, 0);
    assert_int_equal(rx.stats.refused, 0);
    assert_int_equal(rx.stats.bytes, 4);
    /* a 0x00 ahead of a packet marks a boundary and changes nothing */
    wire[0] = 0;
    const size_t n = link_packet_encode(LINK_TYPE_TEXT, 5, (const uint8_t *)"hi", 2, &wire[1], sizeof wire - 1);
    r = feed(&rx, wire, n + 1, &pkt);
    assert_int_equal(r.count, 1);
    assert_int_equal(r.codes[0], LINK_OK);
    assert_memory_equal(pkt.payload, "hi", 2);
}

static void send_seq(uint32_t seq)
{
    const uint8_t payload[3] = {1, 2, 3};
    const size_t n = link_packet_encode(LINK_TYPE_CMD, seq, payload, sizeof payload, wire, sizeof wire);
    feed_one(&rx, wire, n, &pkt, LINK_OK);
    assert_int_equal(pkt.seq, seq);
}

static void test_rx_seq_gaps(void **state)
{
    (void)state;
    link_rx_init(&rx);
    send_seq(0);
    send_seq(1);
    assert_int_equal(rx.stats.gaps, 0);
    send_seq(5);
    assert_int_equal(rx.stats.gaps, 1);
    assert_int_equal(rx.stats.lost, 3);
    send_seq(6);
    assert_int_equal(rx.stats.gaps, 1);
    /* a jump back (the sender started again, or a repeat): a gap, nothing lost */
    send_seq(0);
    assert_int_equal(rx.stats.gaps, 2);
    assert_int_equal(rx.stats.lost, 3);
    send_seq(0);
    assert_int_equal(rx.stats.gaps, 3);
    assert_int_equal(rx.stats.lost, 3);
    send_seq(1);
    assert_int_equal(rx.stats.gaps, 3);
    assert_int_equal(rx.stats.packets, 7);

    /* the first packet a receiver sees sets the count, whatever its seq */
    link_rx_init(&rx);
    send_seq(123456);
    assert_int_equal(rx.stats.gaps, 0);
    assert_int_equal(rx.stats.lost, 0);

    /* a refused packet is lost like a missing one */
    link_rx_init(&rx);
    send_seq(10);
    uint8_t payload[3] = {1, 2, 3};
    const size_t n = raw_packet(LINK_VERSION, LINK_TYPE_CMD, 11, 3, payload, 3, 0, 9, wire, sizeof wire);
    feed_one(&rx, wire, n, &pkt, LINK_ERR_CRC);
    send_seq(12);
    assert_int_equal(rx.stats.gaps, 1);
    assert_int_equal(rx.stats.lost, 1);
}

static void test_rx_seq_wrap(void **state)
{
    (void)state;
    link_rx_init(&rx);
    send_seq(0xFFFFFFFEu);
    send_seq(0xFFFFFFFFu);
    send_seq(0);
    send_seq(1);
    assert_int_equal(rx.stats.gaps, 0);
    assert_int_equal(rx.stats.lost, 0);
    /* a forward jump across the wrap */
    send_seq(0xFFFFFFFDu);
    send_seq(2);
    assert_int_equal(rx.stats.gaps, 2); /* back to ...FD (nothing lost), then forward over 4 */
    assert_int_equal(rx.stats.lost, 4); /* ...FE, ...FF, 0, 1 */
}

static void test_rx_null_arguments(void **state)
{
    (void)state;
    assert_int_equal(link_rx_byte(NULL, 0, &pkt), -1);
    link_rx_init(NULL);
    /* a good packet without a place to put it is still counted */
    link_rx_init(&rx);
    const size_t n = link_packet_encode(LINK_TYPE_CMD, 1, NULL, 0, wire, sizeof wire);
    const feed_result_t r = feed(&rx, wire, n, NULL);
    assert_int_equal(r.count, 1);
    assert_int_equal(r.codes[0], LINK_OK);
    assert_int_equal(rx.stats.packets, 1);
}

static void test_error_names(void **state)
{
    (void)state;
    const char *names[LINK_ERR_COUNT];
    for (int k = 0; k < LINK_ERR_COUNT; ++k) {
        names[k] = link_error_name((link_error_t)k);
        assert_non_null(names[k]);
        assert_string_not_equal(names[k], "unknown");
        for (int j = 0; j < k; ++j) {
            assert_string_not_equal(names[j], names[k]);
        }
    }
    assert_string_equal(link_error_name(LINK_ERR_CRC), "crc");
    assert_string_equal(link_error_name(LINK_ERR_COUNT), "unknown");
}

/* ---- payloads: FRAME ---------------------------------------------------------------------- */

static void assert_frame_equal(const sensor_frame_t *a, const sensor_frame_t *b)
{
    assert_int_equal(a->seq, b->seq);
    assert_true(a->utime == b->utime);
    assert_int_equal(a->odom_dx_mm, b->odom_dx_mm);
    assert_int_equal(a->odom_dy_mm, b->odom_dy_mm);
    assert_int_equal(a->odom_dtheta_bam, b->odom_dtheta_bam);
    assert_int_equal(a->range_count, b->range_count);
    assert_int_equal(a->range_max_mm, b->range_max_mm);
    assert_int_equal(a->bumper, b->bumper);
    assert_int_equal(a->obs_count, b->obs_count);
    for (int k = 0; k < EXPLORE_MAX_RANGE_BEAMS; ++k) {
        assert_int_equal(a->range_mm[k], b->range_mm[k]);
    }
    for (int k = 0; k < EXPLORE_MAX_OBSERVATIONS; ++k) {
        assert_int_equal(a->obs[k].id, b->obs[k].id);
        assert_int_equal(a->obs[k].range_mm, b->obs[k].range_mm);
        assert_int_equal(a->obs[k].range_bound_mm, b->obs[k].range_bound_mm);
        assert_int_equal(a->obs[k].bearing_bam, b->obs[k].bearing_bam);
        assert_int_equal(a->obs[k].bearing_bound_bam, b->obs[k].bearing_bound_bam);
        assert_int_equal(a->obs[k].heading_bam, b->obs[k].heading_bam);
        assert_int_equal(a->obs[k].heading_bound_bam, b->obs[k].heading_bound_bam);
    }
}

/* A frame whose every field is random, extremes included, `beams` and `obs` used. */
static sensor_frame_t random_frame(uint32_t beams, uint32_t obs)
{
    sensor_frame_t f;
    memset(&f, 0, sizeof f);
    f.seq = rng_next();
    f.utime = (int64_t)(((uint64_t)rng_next() << 32) | rng_next());
    f.odom_dx_mm = (int32_t)rng_next();
    f.odom_dy_mm = INT32_MIN;
    f.odom_dtheta_bam = (int16_t)(rng_next() >> 16);
    f.range_count = (uint8_t)beams;
    f.range_max_mm = 0xFFFFu;
    f.bumper = true;
    f.obs_count = (uint8_t)obs;
    for (uint32_t k = 0; k < beams; ++k) {
        f.range_mm[k] = (uint16_t)rng_next();
    }
    for (uint32_t k = 0; k < obs; ++k) {
        landmark_obs_t *o = &f.obs[k];
        o->id = (uint16_t)rng_next();
        o->range_mm = (int32_t)rng_next();
        o->range_bound_mm = k == 0 ? INT32_MAX : (int32_t)rng_next();
        o->bearing_bam = k == 0 ? INT16_MIN : (int16_t)rng_next();
        o->bearing_bound_bam = (uint16_t)rng_next();
        o->heading_bam = (int16_t)rng_next();
        o->heading_bound_bam = 0xFFFFu;
    }
    return f;
}

static void test_frame_empty_round_trip(void **state)
{
    (void)state;
    sensor_frame_t f;
    memset(&f, 0, sizeof f);
    f.seq = 42;
    f.utime = -1;
    f.odom_dx_mm = -5;
    f.odom_dtheta_bam = -300;
    f.range_max_mm = 4000;
    uint8_t buf[LINK_MAX_PAYLOAD];
    const size_t n = link_frame_put(&f, buf, sizeof buf);
    assert_int_equal(n, 27);
    sensor_frame_t g;
    memset(&g, 0x55, sizeof g);
    assert_int_equal(link_frame_get(buf, n, &g), LINK_OK);
    assert_frame_equal(&f, &g);
    /* the layout's first bytes, as docs/LINK.md gives them */
    assert_int_equal(buf[0], 42);
    assert_int_equal(buf[4], 0xFF);   /* utime −1, little-endian */
    assert_int_equal(buf[11], 0xFF);
    assert_int_equal(buf[12], 0xFB);  /* dx −5 */
    assert_int_equal(buf[22], 0);     /* bumper */
    assert_int_equal(buf[23], 4000 & 0xFF);
    assert_int_equal(buf[24], 4000 >> 8);
    assert_int_equal(buf[25], 0);     /* range_count */
    assert_int_equal(buf[26], 0);     /* obs_count */
}

static void test_frame_full_round_trip(void **state)
{
    (void)state;
    rng_seed(31);
    uint8_t buf[LINK_MAX_PAYLOAD];
    for (int t = 0; t < 50; ++t) {
        const uint32_t beams = t == 0 ? EXPLORE_MAX_RANGE_BEAMS : rng_below(EXPLORE_MAX_RANGE_BEAMS + 1);
        const uint32_t obs = t == 0 ? EXPLORE_MAX_OBSERVATIONS : rng_below(EXPLORE_MAX_OBSERVATIONS + 1);
        const sensor_frame_t f = random_frame(beams, obs);
        const size_t n = link_frame_put(&f, buf, sizeof buf);
        assert_int_equal(n, 27u + 2u * beams + 18u * obs);
        sensor_frame_t g;
        memset(&g, 0x55, sizeof g);
        assert_int_equal(link_frame_get(buf, n, &g), LINK_OK);
        assert_frame_equal(&f, &g); /* entries beyond the counts: zero in both */
        /* and through a packet */
        const size_t w = link_packet_encode(LINK_TYPE_FRAME, f.seq, buf, (uint16_t)n, wire, sizeof wire);
        link_rx_init(&rx);
        feed_one(&rx, wire, w, &pkt, LINK_OK);
        memset(&g, 0x55, sizeof g);
        assert_int_equal(link_frame_get(pkt.payload, pkt.length, &g), LINK_OK);
        assert_frame_equal(&f, &g);
    }
    const size_t max = 27u + 2u * EXPLORE_MAX_RANGE_BEAMS + 18u * EXPLORE_MAX_OBSERVATIONS;
    assert_true(max <= LINK_MAX_PAYLOAD);
    /* no room */
    const sensor_frame_t f = random_frame(EXPLORE_MAX_RANGE_BEAMS, EXPLORE_MAX_OBSERVATIONS);
    assert_int_equal(link_frame_put(&f, buf, max - 1), 0);
    assert_int_equal(link_frame_put(&f, buf, max), max);
    assert_int_equal(link_frame_put(NULL, buf, sizeof buf), 0);
}

static void test_frame_bad_payloads_refused(void **state)
{
    (void)state;
    rng_seed(32);
    uint8_t buf[LINK_MAX_PAYLOAD];
    sensor_frame_t g;

    /* counts above capacity: the encoder will not, the decoder refuses a payload that says so */
    sensor_frame_t f = random_frame(3, 2);
    f.range_count = EXPLORE_MAX_RANGE_BEAMS + 1;
    assert_int_equal(link_frame_put(&f, buf, sizeof buf), 0);
    f = random_frame(3, 2);
    f.obs_count = EXPLORE_MAX_OBSERVATIONS + 1;
    assert_int_equal(link_frame_put(&f, buf, sizeof buf), 0);

    f = random_frame(EXPLORE_MAX_RANGE_BEAMS, 0);
    size_t n = link_frame_put(&f, buf, sizeof buf);
    buf[25] = EXPLORE_MAX_RANGE_BEAMS + 1; /* one beam more than there may be, */
    buf[n] = 0x01;                           /* and its two bytes there */
    buf[n + 1] = 0x02;
    memset(&g, 0x55, sizeof g);
    assert_int_equal(link_frame_get(buf, n + 2, &g), LINK_ERR_PAYLOAD);
    assert_true(all_zero(&g, sizeof g));

    f = random_frame(0, EXPLORE_MAX_OBSERVATIONS);
    n = link_frame_put(&f, buf, sizeof buf);
    buf[26] = EXPLORE_MAX_OBSERVATIONS + 1;
    memset(&buf[n], 0x11, 18);
    memset(&g, 0x55, sizeof g);
    assert_int_equal(link_frame_get(buf, n + 18, &g), LINK_ERR_PAYLOAD);
    assert_true(all_zero(&g, sizeof g));
    buf[26] = 0xFF;
    assert_int_equal(link_frame_get(buf, n + 18, &g), LINK_ERR_PAYLOAD);

    /* every size but the right one */
    f = random_frame(5, 3);
    n = link_frame_put(&f, buf, sizeof buf);
    for (size_t m = 0; m <= n + 40; ++m) {
        if (m == n) {
            continue;
        }
        memset(&g, 0x55, sizeof g);
        assert_int_equal(link_frame_get(buf, m, &g), LINK_ERR_PAYLOAD);
        assert_true(all_zero(&g, sizeof g));
    }
    assert_int_equal(link_frame_get(buf, n, &g), LINK_OK);

    /* a bumper byte that is no bool */
    buf[22] = 2;
    memset(&g, 0x55, sizeof g);
    assert_int_equal(link_frame_get(buf, n, &g), LINK_ERR_PAYLOAD);
    assert_true(all_zero(&g, sizeof g));
    assert_int_equal(link_frame_get(NULL, n, &g), LINK_ERR_PAYLOAD);
    assert_int_equal(link_frame_get(buf, n, NULL), LINK_ERR_PAYLOAD);
}

/* ---- payloads: CMD, HELLO ----------------------------------------------------------------- */

static void test_cmd_round_trip_and_refusals(void **state)
{
    (void)state;
    link_cmd_t c;
    memset(&c, 0, sizeof c);
    c.cmd.seq = 0xDEADBEEFu;
    c.cmd.v_mm_s = -350;
    c.cmd.omega_bam_s = INT32_MIN;
    c.cmd.state = EXPLORER_STATE_CIRCUMNAVIGATE;
    c.utime = INT64_MIN;
    c.result = LINK_STEP_WATCHDOG;
    c.step_ticks = 123456789u;
    c.work = EXPLORER_WORK_GRID | EXPLORER_WORK_FRONTIER;
    uint8_t buf[64];
    const size_t n = link_cmd_put(&c, buf, sizeof buf);
    assert_int_equal(n, 30);
    link_cmd_t d;
    memset(&d, 0x55, sizeof d);
    assert_int_equal(link_cmd_get(buf, n, &d), LINK_OK);
    assert_int_equal(d.cmd.seq, c.cmd.seq);
    assert_int_equal(d.cmd.v_mm_s, c.cmd.v_mm_s);
    assert_int_equal(d.cmd.omega_bam_s, c.cmd.omega_bam_s);
    assert_int_equal(d.cmd.state, c.cmd.state);
    assert_true(d.utime == c.utime);
    assert_int_equal(d.result, c.result);
    assert_int_equal(d.step_ticks, c.step_ticks);
    assert_int_equal(d.work, c.work);
    assert_int_equal(buf[12], EXPLORER_STATE_CIRCUMNAVIGATE);
    assert_int_equal(buf[13], LINK_STEP_WATCHDOG);

    assert_int_equal(link_cmd_put(&c, buf, n - 1), 0);
    assert_int_equal(link_cmd_get(buf, n - 1, &d), LINK_ERR_PAYLOAD);
    assert_true(all_zero(&d, sizeof d));
    assert_int_equal(link_cmd_get(buf, n + 1, &d), LINK_ERR_PAYLOAD);
    assert_int_equal(link_cmd_get(buf, 0, &d), LINK_ERR_PAYLOAD);
    buf[12] = EXPLORER_STATE_FAULT + 1;
    memset(&d, 0x55, sizeof d);
    assert_int_equal(link_cmd_get(buf, n, &d), LINK_ERR_PAYLOAD);
    assert_true(all_zero(&d, sizeof d));
    buf[12] = EXPLORER_STATE_FAULT;
    buf[13] = LINK_STEP_BAD_FRAME + 1;
    assert_int_equal(link_cmd_get(buf, n, &d), LINK_ERR_PAYLOAD);
    buf[13] = LINK_STEP_BAD_FRAME;
    assert_int_equal(link_cmd_get(buf, n, &d), LINK_OK);
}

static void test_hello_round_trip_and_refusals(void **state)
{
    (void)state;
    const link_hello_t h = {LINK_VERSION, LINK_CPU_CORTEX_M4F, 168000000u, (uint32_t)sizeof(explorer_t), 500};
    uint8_t buf[32];
    const size_t n = link_hello_put(&h, buf, sizeof buf);
    assert_int_equal(n, 14);
    link_hello_t g;
    memset(&g, 0x55, sizeof g);
    assert_int_equal(link_hello_get(buf, n, &g), LINK_OK);
    assert_int_equal(g.version, h.version);
    assert_int_equal(g.cpu, h.cpu);
    assert_int_equal(g.clock_hz, h.clock_hz);
    assert_int_equal(g.state_bytes, h.state_bytes);
    assert_int_equal(g.watchdog_ms, h.watchdog_ms);
    assert_int_equal(buf[0], LINK_VERSION);
    assert_int_equal(buf[1], LINK_CPU_CORTEX_M4F);
    assert_int_equal(buf[2], 168000000u & 0xFF);

    assert_int_equal(link_hello_put(&h, buf, n - 1), 0);
    assert_int_equal(link_hello_get(buf, n - 1, &g), LINK_ERR_PAYLOAD);
    assert_true(all_zero(&g, sizeof g));
    assert_int_equal(link_hello_get(buf, n + 1, &g), LINK_ERR_PAYLOAD);
    buf[1] = LINK_CPU_CORTEX_M3 + 1;
    assert_int_equal(link_hello_get(buf, n, &g), LINK_ERR_PAYLOAD);
    assert_true(all_zero(&g, sizeof g));
}

/* ---- payloads: STATUS --------------------------------------------------------------------- */

static explorer_t ex;

/* A frame in which the robot, turning slowly on the spot, sees landmarks 42, 7 and 300 at
 * fixed poses (the robot's pose in each landmark's frame), with open space all round. */
static sensor_frame_t seeing_frame(uint32_t seq)
{
    sensor_frame_t f;
    memset(&f, 0, sizeof f);
    f.seq = seq;
    f.utime = (int64_t)seq * 100000;
    f.odom_dtheta_bam = 20;
    f.range_count = 16;
    f.range_max_mm = 4000;
    for (int k = 0; k < 16; ++k) {
        f.range_mm[k] = (uint16_t)(k == 4 ? 900 : 3000);
    }
    const uint16_t ids[3] = {42, 7, 300};
    for (int k = 0; k < 3; ++k) {
        landmark_obs_t *o = &f.obs[k];
        o->id = ids[k];
        o->range_mm = 1500 + 300 * k;
        o->range_bound_mm = 40;
        o->bearing_bam = (int16_t)(4000 * k - 3000);
        o->bearing_bound_bam = 150;
        o->heading_bam = (int16_t)(-8000 + 6000 * k + (int32_t)seq * 20);
        o->heading_bound_bam = 150;
    }
    f.obs_count = 3;
    return f;
}

static void assert_status_equal(const link_status_t *a, const link_status_t *b)
{
    assert_true(a->utime == b->utime);
    assert_true(a->seq == b->seq);
    assert_int_equal(a->state, b->state);
    assert_int_equal(a->mode, b->mode);
    assert_int_equal(a->search_target, b->search_target);
    assert_int_equal(a->search_result, b->search_result);
    assert_int_equal(a->counters.frames, b->counters.frames);
    assert_int_equal(a->counters.frames_rejected, b->counters.frames_rejected);
    assert_int_equal(a->counters.obs_rejected, b->counters.obs_rejected);
    assert_int_equal(a->counters.beams_rejected, b->counters.beams_rejected);
    assert_int_equal(a->inconsistencies, b->inconsistencies);
    assert_int_equal(a->pool_full, b->pool_full);
    assert_int_equal(a->landmark_count, b->landmark_count);
    for (int k = 0; k < EXPLORE_MAX_LANDMARKS; ++k) {
        const explorer_landmark_report_t *x = &a->landmarks[k];
        const explorer_landmark_report_t *y = &b->landmarks[k];
        assert_int_equal(x->id, y->id);
        assert_int_equal(x->state, y->state);
        assert_int_equal(x->reason, y->reason);
        assert_int_equal(x->inside_of, y->inside_of);
        assert_int_equal(x->closest_mm, y->closest_mm);
        assert_int_equal(x->travels, y->travels);
        assert_int_equal(x->looks, y->looks);
        assert_int_equal(x->circuits, y->circuits);
        assert_int_equal(x->travel_frames, y->travel_frames);
    }
    assert_int_equal(a->travel.mode, b->travel.mode);
    assert_int_equal(a->travel.stage, b->travel.stage);
    assert_int_equal(a->travel.stage_count, b->travel.stage_count);
    for (int k = 0; k < EXPLORE_MAX_PLAN_STEPS; ++k) {
        assert_int_equal(a->travel.landmark_id[k], b->travel.landmark_id[k]);
    }
    assert_int_equal(a->travel.waypoint, b->travel.waypoint);
    assert_int_equal(a->travel.waypoint_count, b->travel.waypoint_count);
    assert_int_equal(a->travel.target_id, b->travel.target_id);
    assert_int_equal(a->travel.plan_cost_mm, b->travel.plan_cost_mm);
    const explorer_travel_counters_t *s = &a->travel_counters;
    const explorer_travel_counters_t *t = &b->travel_counters;
    assert_int_equal(s->selections, t->selections);
    assert_int_equal(s->selected_by_graph, t->selected_by_graph);
    assert_int_equal(s->global_plans, t->global_plans);
    assert_int_equal(s->global_replans, t->global_replans);
    assert_int_equal(s->local_plans, t->local_plans);
    assert_int_equal(s->local_replans, t->local_replans);
    assert_int_equal(s->stages_done, t->stages_done);
    assert_int_equal(s->reactive_fallbacks, t->reactive_fallbacks);
    assert_int_equal(s->out_of_view, t->out_of_view);
    assert_int_equal(s->out_of_view_planned, t->out_of_view_planned);
    assert_int_equal(s->blind_travels, t->blind_travels);
    assert_int_equal(s->frontier_trips, t->frontier_trips);
    const link_controller_stats_t *p = &a->controller;
    const link_controller_stats_t *q = &b->controller;
    assert_int_equal(p->frames_in, q->frames_in);
    assert_int_equal(p->commands_out, q->commands_out);
    assert_int_equal(p->watchdog_stops, q->watchdog_stops);
    assert_int_equal(p->bad_frames, q->bad_frames);
    assert_int_equal(p->rx.packets, q->rx.packets);
    assert_int_equal(p->rx.bytes, q->rx.bytes);
    assert_int_equal(p->rx.refused, q->rx.refused);
    for (int k = 1; k < LINK_ERR_COUNT; ++k) {
        assert_int_equal(p->rx.refused_by[k], q->rx.refused_by[k]);
    }
    assert_int_equal(p->rx.gaps, q->rx.gaps);
    assert_int_equal(p->rx.lost, q->rx.lost);
}

static void test_status_from_real_explorer_round_trip(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    assert_int_equal(explorer_init(&ex, &def), EXPLORE_OK);
    motion_cmd_t cmd;
    for (uint32_t seq = 1; seq <= 12; ++seq) {
        const sensor_frame_t f = seeing_frame(seq);
        assert_int_equal(explorer_step(&ex, &f, &cmd), EXPLORE_OK);
    }
    /* and one refused frame (seq not increasing), to see a counter that is not zero */
    const sensor_frame_t old = seeing_frame(3);
    assert_int_equal(explorer_step(&ex, &old, &cmd), EXPLORE_ERR_BAD_INPUT);

    link_status_t st;
    memset(&st, 0x55, sizeof st);
    st.utime = 1200000;
    st.seq = 12;
    st.mode = (uint8_t)EXPLORER_MODE_EXPLORE;
    st.search_target = -1;
    memset(&st.controller, 0, sizeof st.controller);
    st.controller.frames_in = 13;
    st.controller.commands_out = 13;
    st.controller.rx.packets = 14;
    st.controller.rx.bytes = 5000;
    st.controller.rx.refused = 2;
    st.controller.rx.refused_by[LINK_ERR_CRC] = 1;
    st.controller.rx.refused_by[LINK_ERR_PAYLOAD] = 1;
    st.controller.rx.gaps = 1;
    st.controller.rx.lost = 1;
    link_status_from_explorer(&ex, &st);

    /* the core's part, as its public API says */
    assert_int_equal(st.state, explorer_state(&ex));
    assert_int_equal(st.search_result, explorer_search_result(&ex));
    assert_int_equal(st.counters.frames, 12);
    assert_int_equal(st.counters.frames_rejected, 1);
    assert_int_equal(st.landmark_count, explorer_landmark_count(&ex));
    assert_int_equal(st.landmark_count, 3);
    for (uint32_t k = 0; k < st.landmark_count; ++k) {
        explorer_landmark_report_t r;
        assert_int_equal(explorer_landmark(&ex, k, &r), EXPLORE_OK);
        assert_int_equal(st.landmarks[k].id, r.id);
        assert_int_equal(st.landmarks[k].state, r.state);
        assert_int_equal(st.landmarks[k].closest_mm, r.closest_mm);
    }
    assert_true(all_zero(&st.landmarks[st.landmark_count],
                         sizeof st.landmarks[0] * (EXPLORE_MAX_LANDMARKS - st.landmark_count)));
    explorer_map_counters_t mc;
    assert_int_equal(explorer_map_counters(&ex, &mc), EXPLORE_OK);
    assert_int_equal(st.inconsistencies, mc.inconsistencies);
    assert_int_equal(st.pool_full, mc.relations_full + mc.landmarks_refused + mc.places_dropped_full +
                                       mc.edges_dropped_full);
    assert_int_equal(st.travel_counters.selections, explorer_travel_counters(&ex)->selections);
    /* what the caller set is left alone */
    assert_true(st.utime == 1200000);
    assert_int_equal(st.search_target, -1);
    assert_int_equal(st.controller.rx.packets, 14);

    uint8_t buf[LINK_MAX_PAYLOAD];
    const size_t n = link_status_put(&st, buf, sizeof buf);
    assert_int_equal(n, 233u + 2u * st.travel.stage_count + 19u * st.landmark_count);
    link_status_t back;
    memset(&back, 0x55, sizeof back);
    assert_int_equal(link_status_get(buf, n, &back), LINK_OK);
    assert_status_equal(&st, &back);
    assert_int_equal(back.controller.rx.refused_by[0], 0);

    /* a search target never seen is in the list too (unseen) */
    def.mode = EXPLORER_MODE_SEARCH;
    def.search_target = 999;
    assert_int_equal(explorer_init(&ex, &def), EXPLORE_OK);
    const sensor_frame_t f = seeing_frame(1);
    assert_int_equal(explorer_step(&ex, &f, &cmd), EXPLORE_OK);
    memset(&st, 0, sizeof st);
    link_status_from_explorer(&ex, &st);
    assert_int_equal(st.landmark_count, 4);
    bool unseen = false;
    for (uint32_t k = 0; k < st.landmark_count; ++k) {
        unseen = unseen || (st.landmarks[k].id == 999 && st.landmarks[k].state == EXPLORER_LANDMARK_UNSEEN);
    }
    assert_true(unseen);

    /* a fresh explorer: no landmark, no travel */
    def = explorer_default_def();
    assert_int_equal(explorer_init(&ex, &def), EXPLORE_OK);
    memset(&st, 0x55, sizeof st);
    link_status_from_explorer(&ex, &st);
    assert_int_equal(st.landmark_count, 0);
    assert_int_equal(st.state, EXPLORER_STATE_IDLE);
    assert_int_equal(st.travel.stage_count, 0);
    assert_int_equal(st.travel.target_id, -1);
    assert_int_equal(st.counters.frames, 0);
    link_status_from_explorer(NULL, &st); /* nothing to do, nothing done */
    link_status_from_explorer(&ex, NULL);
}

/* More landmarks than the core has slots: the refused sightings are in pool_full, and the
 * whole list (EXPLORE_MAX_LANDMARKS entries) fits a STATUS. */
static void test_status_full_landmark_pool(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    assert_int_equal(explorer_init(&ex, &def), EXPLORE_OK);
    motion_cmd_t cmd;
    const uint32_t frames = (EXPLORE_MAX_LANDMARKS + EXPLORE_MAX_OBSERVATIONS - 1) / EXPLORE_MAX_OBSERVATIONS + 2;
    for (uint32_t seq = 1; seq <= frames; ++seq) {
        sensor_frame_t f = seeing_frame(seq);
        for (uint32_t k = 0; k < EXPLORE_MAX_OBSERVATIONS; ++k) {
            f.obs[k] = f.obs[k % 3];
            f.obs[k].id = (uint16_t)(1000u + (seq - 1u) * EXPLORE_MAX_OBSERVATIONS + k); /* all new */
            f.obs[k].heading_bam = (int16_t)(1000 * (int32_t)k);
        }
        f.obs_count = EXPLORE_MAX_OBSERVATIONS;
        assert_int_equal(explorer_step(&ex, &f, &cmd), EXPLORE_OK);
    }
    explorer_map_counters_t mc;
    assert_int_equal(explorer_map_counters(&ex, &mc), EXPLORE_OK);
    assert_int_equal(mc.landmarks_refused, frames * EXPLORE_MAX_OBSERVATIONS - EXPLORE_MAX_LANDMARKS);

    link_status_t st;
    memset(&st, 0, sizeof st);
    link_status_from_explorer(&ex, &st);
    assert_int_equal(st.landmark_count, EXPLORE_MAX_LANDMARKS);
    assert_int_equal(st.pool_full, mc.relations_full + mc.landmarks_refused + mc.places_dropped_full +
                                       mc.edges_dropped_full);
    assert_true(st.pool_full >= mc.landmarks_refused);
    assert_int_equal(st.inconsistencies, mc.inconsistencies);
    uint8_t buf[LINK_MAX_PAYLOAD];
    const size_t n = link_status_put(&st, buf, sizeof buf);
    assert_int_equal(n, 233u + 2u * st.travel.stage_count + 19u * EXPLORE_MAX_LANDMARKS);
    link_status_t back;
    assert_int_equal(link_status_get(buf, n, &back), LINK_OK);
    assert_status_equal(&st, &back);
}

/* The largest status: every landmark, every plan stage, counters at their extremes. */
static link_status_t full_status(void)
{
    link_status_t s;
    memset(&s, 0, sizeof s);
    rng_seed(41);
    s.utime = INT64_MAX;
    s.seq = -1;
    s.state = EXPLORER_STATE_FAULT;
    s.mode = EXPLORER_MODE_HOLD;
    s.search_target = 65535;
    s.search_result = EXPLORER_SEARCH_ABSENT;
    s.counters.frames = UINT32_MAX;
    s.counters.frames_rejected = rng_next();
    s.counters.obs_rejected = rng_next();
    s.counters.beams_rejected = rng_next();
    s.inconsistencies = rng_next();
    s.pool_full = UINT32_MAX;
    s.landmark_count = EXPLORE_MAX_LANDMARKS;
    for (int k = 0; k < EXPLORE_MAX_LANDMARKS; ++k) {
        explorer_landmark_report_t *l = &s.landmarks[k];
        l->id = (uint16_t)rng_next();
        l->state = (uint8_t)rng_below(EXPLORER_LANDMARK_LOST + 1);
        l->reason = (uint8_t)rng_below(EXPLORER_REASON_GAVE_UP + 1);
        l->inside_of = k == 0 ? -1 : (int32_t)rng_next();
        l->closest_mm = k == 0 ? INT32_MIN : (int32_t)rng_next();
        l->travels = (uint8_t)rng_next();
        l->looks = (uint8_t)rng_next();
        l->circuits = 255;
        l->travel_frames = rng_next();
    }
    s.travel.mode = EXPLORER_TRAVEL_FRONTIER;
    s.travel.stage = 31;
    s.travel.stage_count = EXPLORE_MAX_PLAN_STEPS;
    for (int k = 0; k < EXPLORE_MAX_PLAN_STEPS; ++k) {
        s.travel.landmark_id[k] = (uint16_t)rng_next();
    }
    s.travel.waypoint = 0xFFFF;
    s.travel.waypoint_count = (uint16_t)rng_next();
    s.travel.target_id = INT32_MIN;
    s.travel.plan_cost_mm = rng_next();
    s.travel_counters.selections = rng_next();
    s.travel_counters.selected_by_graph = rng_next();
    s.travel_counters.global_plans = rng_next();
    s.travel_counters.global_replans = rng_next();
    s.travel_counters.local_plans = rng_next();
    s.travel_counters.local_replans = rng_next();
    s.travel_counters.stages_done = rng_next();
    s.travel_counters.reactive_fallbacks = rng_next();
    s.travel_counters.out_of_view = rng_next();
    s.travel_counters.out_of_view_planned = rng_next();
    s.travel_counters.blind_travels = rng_next();
    s.travel_counters.frontier_trips = rng_next();
    s.controller.frames_in = rng_next();
    s.controller.commands_out = rng_next();
    s.controller.watchdog_stops = rng_next();
    s.controller.bad_frames = rng_next();
    s.controller.rx.packets = rng_next();
    s.controller.rx.bytes = rng_next();
    s.controller.rx.refused = rng_next();
    for (int k = 1; k < LINK_ERR_COUNT; ++k) {
        s.controller.rx.refused_by[k] = rng_next();
    }
    s.controller.rx.gaps = rng_next();
    s.controller.rx.lost = rng_next();
    return s;
}

static void test_status_largest_and_refusals(void **state)
{
    (void)state;
    link_status_t s = full_status();
    uint8_t buf[LINK_MAX_PAYLOAD + 64];
    const size_t max = 233u + 2u * EXPLORE_MAX_PLAN_STEPS + 19u * EXPLORE_MAX_LANDMARKS;
    assert_true(max <= LINK_MAX_PAYLOAD);
    const size_t n = link_status_put(&s, buf, sizeof buf);
    assert_int_equal(n, max);
    link_status_t g;
    memset(&g, 0x55, sizeof g);
    assert_int_equal(link_status_get(buf, n, &g), LINK_OK);
    assert_status_equal(&s, &g);
    /* through a packet */
    const size_t w = link_packet_encode(LINK_TYPE_STATUS, 77, buf, (uint16_t)n, wire, sizeof wire);
    assert_true(w > 0 && w <= LINK_MAX_WIRE);
    link_rx_init(&rx);
    feed_one(&rx, wire, w, &pkt, LINK_OK);
    memset(&g, 0x55, sizeof g);
    assert_int_equal(link_status_get(pkt.payload, pkt.length, &g), LINK_OK);
    assert_status_equal(&s, &g);

    assert_int_equal(link_status_put(&s, buf, n - 1), 0);
    /* every size but the right one */
    for (size_t m = 0; m <= n + 25; ++m) {
        if (m != n) {
            memset(&g, 0x55, sizeof g);
            assert_int_equal(link_status_get(buf, m, &g), LINK_ERR_PAYLOAD);
            assert_true(all_zero(&g, sizeof g));
        }
    }
    /* counts above capacity */
    s.landmark_count = EXPLORE_MAX_LANDMARKS + 1;
    assert_int_equal(link_status_put(&s, buf, sizeof buf), 0);
    s = full_status();
    s.travel.stage_count = EXPLORE_MAX_PLAN_STEPS + 1;
    assert_int_equal(link_status_put(&s, buf, sizeof buf), 0);
    s = full_status();
    assert_int_equal(link_status_put(&s, buf, sizeof buf), n);
    buf[19] = EXPLORE_MAX_LANDMARKS + 1; /* one more landmark than there may be, and its bytes */
    memset(&buf[n], 0x01, 19);
    assert_int_equal(link_status_get(buf, n + 19, &g), LINK_ERR_PAYLOAD);
    assert_true(all_zero(&g, sizeof g));
    buf[19] = EXPLORE_MAX_LANDMARKS;
    buf[166] = EXPLORE_MAX_PLAN_STEPS + 1;
    assert_int_equal(link_status_get(buf, n + 2, &g), LINK_ERR_PAYLOAD);
    buf[166] = EXPLORE_MAX_PLAN_STEPS;
    assert_int_equal(link_status_get(buf, n, &g), LINK_OK);
    /* codes outside their enums */
    const size_t code_at[] = {16, 17, 18, 164, 211, 212, 213, 214, 233u + 2u * EXPLORE_MAX_PLAN_STEPS + 2u,
                              233u + 2u * EXPLORE_MAX_PLAN_STEPS + 3u};
    const uint8_t bad[] = {EXPLORER_STATE_FAULT + 1, EXPLORER_MODE_HOLD + 1, EXPLORER_SEARCH_ABSENT + 1,
                           EXPLORER_TRAVEL_HOME + 1, EXPLORER_CTL_RESET + 1, EXPLORER_CTL_REFUSED_NO_HOME + 1,
                           0x10 /* a fifth control flag */, EXPLORER_HOME_FAILED + 1, EXPLORER_LANDMARK_LOST + 1,
                           EXPLORER_REASON_STOPPED + 1};
    for (size_t k = 0; k < sizeof bad; ++k) {
        const uint8_t keep = buf[code_at[k]];
        buf[code_at[k]] = bad[k];
        memset(&g, 0x55, sizeof g);
        assert_int_equal(link_status_get(buf, n, &g), LINK_ERR_PAYLOAD);
        assert_true(all_zero(&g, sizeof g));
        buf[code_at[k]] = keep;
        assert_int_equal(link_status_get(buf, n, &g), LINK_OK);
    }
}

/* ---- payloads: CONFIG --------------------------------------------------------------------- */

static void test_config_round_trip_then_init(void **state)
{
    (void)state;
    explorer_def_t d = explorer_default_def();
    d.mode = EXPLORER_MODE_SEARCH;
    d.search_target = 65000;
    d.maps.geometry.outer_radius_mm = 9000;
    d.robot_radius_mm = 250;
    d.cruise_mm_s = 500;
    d.period_us = 50000;
    d.odom.trans_permille = 50;
    d.odom.rot_bam = 40;
    d.tuning.places_every_frames = 33;     /* the first tunable */
    d.tuning.circuit_wall_from_bam = -20000; /* a negative one */
    d.tuning.search_confirm = 5;           /* the last */
    uint8_t buf[LINK_MAX_PAYLOAD];
    const size_t n = link_config_put(&d, buf, sizeof buf);
    assert_int_equal(n, 4u * (13u + 51u));
    explorer_def_t g;
    memset(&g, 0x55, sizeof g);
    assert_int_equal(link_config_get(buf, n, &g), LINK_OK);
    assert_int_equal(g.mode, d.mode);
    assert_int_equal(g.search_target, d.search_target);
    assert_int_equal(g.maps.geometry.outer_radius_mm, 9000);
    assert_int_equal(g.maps.geometry.first_ring_mm, d.maps.geometry.first_ring_mm);
    assert_int_equal(g.robot_radius_mm, 250);
    assert_int_equal(g.standoff_mm, d.standoff_mm);
    assert_int_equal(g.cruise_mm_s, 500);
    assert_int_equal(g.period_us, 50000);
    assert_int_equal(g.odom.trans_permille, 50);
    assert_int_equal(g.odom.trans_mm, d.odom.trans_mm);
    assert_int_equal(g.odom.rot_permille, d.odom.rot_permille);
    assert_int_equal(g.odom.rot_bam_per_m, d.odom.rot_bam_per_m);
    assert_int_equal(g.odom.rot_bam, 40);
    assert_int_equal(g.tuning.places_every_frames, 33);
    assert_int_equal(g.tuning.circuit_wall_from_bam, -20000);
    assert_int_equal(g.tuning.search_confirm, 5);
    /* every field: the decoded definition encodes to the same bytes */
    uint8_t again[LINK_MAX_PAYLOAD];
    assert_int_equal(link_config_put(&g, again, sizeof again), n);
    assert_memory_equal(again, buf, n);
    /* the layout's ends, as docs/LINK.md gives them */
    assert_int_equal(buf[0], EXPLORER_MODE_SEARCH);
    assert_int_equal(buf[4], 65000 & 0xFF);
    assert_int_equal(buf[5], 65000 >> 8);
    assert_int_equal(buf[52], 33);            /* the first tunable at 52 */
    assert_int_equal(buf[n - 4], 5);          /* search_confirm last */

    /* the explorer takes it */
    assert_int_equal(explorer_init(&ex, &g), EXPLORE_OK);
    assert_int_equal(explorer_definition(&ex)->tuning.search_confirm, 5);

    /* a value outside explorer_init's ranges crosses, and explorer_init refuses it */
    d.robot_radius_mm = 10;
    assert_int_equal(link_config_put(&d, buf, sizeof buf), n);
    assert_int_equal(link_config_get(buf, n, &g), LINK_OK);
    assert_int_equal(explorer_init(&ex, &g), EXPLORE_ERR_ARG);

    /* sizes, and values the struct cannot hold */
    d = explorer_default_def();
    assert_int_equal(link_config_put(&d, buf, n - 1), 0);
    assert_int_equal(link_config_put(&d, buf, sizeof buf), n);
    assert_int_equal(link_config_get(buf, n - 1, &g), LINK_ERR_PAYLOAD);
    assert_true(all_zero(&g, sizeof g));
    assert_int_equal(link_config_get(buf, n + 1, &g), LINK_ERR_PAYLOAD);
    buf[0] = 3; /* no such mode */
    assert_int_equal(link_config_get(buf, n, &g), LINK_ERR_PAYLOAD);
    assert_true(all_zero(&g, sizeof g));
    buf[0] = 0xFF; buf[1] = 0xFF; buf[2] = 0xFF; buf[3] = 0xFF; /* −1 */
    assert_int_equal(link_config_get(buf, n, &g), LINK_ERR_PAYLOAD);
    buf[0] = EXPLORER_MODE_HOLD; buf[1] = 0; buf[2] = 0; buf[3] = 0;
    buf[6] = 1; /* search_target 65536 + ... */
    assert_int_equal(link_config_get(buf, n, &g), LINK_ERR_PAYLOAD);
    buf[6] = 0;
    buf[7] = 0x80; /* negative */
    assert_int_equal(link_config_get(buf, n, &g), LINK_ERR_PAYLOAD);
    buf[7] = 0;
    assert_int_equal(link_config_get(buf, n, &g), LINK_OK);
    assert_int_equal(g.mode, EXPLORER_MODE_HOLD);
    assert_int_equal(explorer_init(&ex, &g), EXPLORE_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc_check_value),
        cmocka_unit_test(test_crc_incremental),
        cmocka_unit_test(test_crc_table_matches_bitwise),
        cmocka_unit_test(test_cobs_standard_examples),
        cmocka_unit_test(test_cobs_full_block_then_empty_block),
        cmocka_unit_test(test_cobs_runs_around_254),
        cmocka_unit_test(test_cobs_random_round_trips),
        cmocka_unit_test(test_cobs_malformed_refused),
        cmocka_unit_test(test_cobs_encode_room),
        cmocka_unit_test(test_packet_every_type_round_trip),
        cmocka_unit_test(test_packet_sizes),
        cmocka_unit_test(test_packet_spec_example),
        cmocka_unit_test(test_rx_every_refusal),
        cmocka_unit_test(test_rx_overrun_then_resync),
        cmocka_unit_test(test_rx_garbage_resync),
        cmocka_unit_test(test_rx_empty_packets_not_counted),
        cmocka_unit_test(test_rx_seq_gaps),
        cmocka_unit_test(test_rx_seq_wrap),
        cmocka_unit_test(test_rx_null_arguments),
        cmocka_unit_test(test_error_names),
        cmocka_unit_test(test_frame_empty_round_trip),
        cmocka_unit_test(test_frame_full_round_trip),
        cmocka_unit_test(test_frame_bad_payloads_refused),
        cmocka_unit_test(test_cmd_round_trip_and_refusals),
        cmocka_unit_test(test_hello_round_trip_and_refusals),
        cmocka_unit_test(test_status_from_real_explorer_round_trip),
        cmocka_unit_test(test_status_full_landmark_pool),
        cmocka_unit_test(test_status_largest_and_refusals),
        cmocka_unit_test(test_config_round_trip_then_init),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
