/*
 * fuzz_link_rx.c — the link's streaming receiver (link_rx_byte, docs/LINK.md "Receiving") on a
 * byte stream, against a reference receiver written here from the document alone.
 *
 * Structure: the input is a list of chunks, each `op u8 | len u16 | bytes[len]` (len modulo
 * 2048), and the stream is built from them so that most of it gets past the framing:
 *   op % 4 = 0  the bytes as they are (noise, cut packets, stray zeros, long runs);
 *   op % 4 = 1  a well-formed packet: bytes = type u8 | seq u32 | payload, encoded with
 *               link_packet_encode (CRC, COBS, 0x00);
 *   op % 4 = 2  bytes = a whole packet before its CRC (version, type, seq, length, payload,
 *               any of them wrong): the CRC is appended, then COBS and the 0x00;
 *   op % 4 = 3  bytes = a packet with its CRC as given: COBS and the 0x00 only.
 * Checked, byte by byte: link_rx_byte answers what the reference does (-1, LINK_OK or the
 * refusal's reason), a delivered packet is the reference's (type, seq, length, payload), and the
 * statistics agree (packets, bytes, refusals by reason, gaps, lost); refused_by sums to refused.
 * A well-formed packet fed at a packet boundary is delivered whole. Every delivered payload goes
 * through its decoder (link_check_payload).
 */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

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

/* ---- the reference receiver, from docs/LINK.md ------------------------------------------- */

static uint32_t ref_crc32(const uint8_t *p, size_t n)
{
    uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < n; ++i) {
        c ^= p[i];
        for (int k = 0; k < 8; ++k) {
            c = (c & 1u) != 0u ? (c >> 1) ^ 0xEDB88320u : c >> 1;
        }
    }
    return c ^ 0xFFFFFFFFu;
}

/* COBS decoding as "Framing" describes it; -1 when the bytes are no encoding. */
static long ref_cobs_decode(const uint8_t *in, size_t n, uint8_t *out)
{
    if (n == 0u) {
        return -1;
    }
    size_t i = 0, o = 0;
    while (i < n) {
        const uint8_t code = in[i++];
        if (code == 0u || i + (size_t)(code - 1u) > n) {
            return -1;
        }
        for (uint8_t k = 1; k < code; ++k) {
            if (in[i] == 0u) {
                return -1;
            }
            out[o++] = in[i++];
        }
        if (code != 0xFFu && i < n) {
            out[o++] = 0u;
        }
    }
    return (long)o;
}

static uint32_t le32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

typedef struct ref_rx {
    uint8_t buf[LINK_MAX_WIRE];
    size_t len;
    bool discarding;
    bool have_seq;
    uint32_t next_seq;
    link_rx_stats_t stats;
    link_packet_t pkt;           /* the last packet delivered */
} ref_rx_t;

static int ref_refuse(ref_rx_t *r, link_error_t why)
{
    r->stats.refused++;
    r->stats.refused_by[why]++;
    return (int)why;
}

static int ref_packet(ref_rx_t *r)
{
    static uint8_t dec[LINK_MAX_WIRE];
    const long m = ref_cobs_decode(r->buf, r->len, dec);
    if (m < 0) {
        return ref_refuse(r, LINK_ERR_COBS);
    }
    const size_t n = (size_t)m;
    if (n < 12u) {
        return ref_refuse(r, LINK_ERR_SHORT);
    }
    if (ref_crc32(dec, n - 4u) != le32(&dec[n - 4u])) {
        return ref_refuse(r, LINK_ERR_CRC);
    }
    if (dec[0] != (uint8_t)LINK_VERSION) { /* the protocol version of the build */
        return ref_refuse(r, LINK_ERR_VERSION);
    }
    if (dec[1] < 1u || dec[1] > 7u) { /* FRAME .. CONTROL */
        return ref_refuse(r, LINK_ERR_TYPE);
    }
    const uint32_t length = (uint32_t)dec[6] | ((uint32_t)dec[7] << 8);
    if (length > 1024u || length != n - 12u) {
        return ref_refuse(r, LINK_ERR_LENGTH);
    }
    const uint32_t seq = le32(&dec[2]);
    if (r->have_seq && seq != r->next_seq) {
        r->stats.gaps++;
        const uint32_t ahead = seq - r->next_seq;
        const uint32_t add = ahead < 0x80000000u ? ahead : 0u;
        /* the counters stop at 2^32 - 1 instead of wrapping ("Receiving"): two jumps of nearly
         * 2^31 each can reach it */
        r->stats.lost = UINT32_MAX - r->stats.lost < add ? UINT32_MAX : r->stats.lost + add;
    }
    r->have_seq = true;
    r->next_seq = seq + 1u;
    r->stats.packets++;
    r->pkt.type = dec[1];
    r->pkt.seq = seq;
    r->pkt.length = (uint16_t)length;
    memcpy(r->pkt.payload, &dec[8], length);
    return (int)LINK_OK;
}

static int ref_byte(ref_rx_t *r, uint8_t b)
{
    r->stats.bytes++;
    if (b != 0u) {
        if (r->discarding) {
            return -1;
        }
        if (r->len + 1u >= LINK_MAX_WIRE) { /* with its 0x00 it would be longer than LINK_MAX_WIRE */
            r->discarding = true;
            r->len = 0;
            return ref_refuse(r, LINK_ERR_OVERRUN);
        }
        r->buf[r->len++] = b;
        return -1;
    }
    if (r->discarding) {
        r->discarding = false;
        return -1;
    }
    if (r->len == 0u) {
        return -1;
    }
    const int result = ref_packet(r);
    r->len = 0;
    return result;
}

/* ---- the target --------------------------------------------------------------------------- */

static link_rx_t g_rx;
static ref_rx_t g_ref;
static link_packet_t g_pkt;

static void check_stats(void)
{
    const link_rx_stats_t *a = &g_rx.stats, *b = &g_ref.stats;
    FUZZ_CHECK(a->packets == b->packets && a->bytes == b->bytes && a->refused == b->refused);
    FUZZ_CHECK(memcmp(a->refused_by, b->refused_by, sizeof a->refused_by) == 0);
    FUZZ_CHECK(a->gaps == b->gaps && a->lost == b->lost);
    uint32_t sum = 0;
    for (int k = 0; k < LINK_ERR_COUNT; ++k) {
        sum += a->refused_by[k];
    }
    FUZZ_CHECK(a->refused_by[LINK_OK] == 0u && sum == a->refused);
}

/* Feed n bytes to both receivers; returns how many packets were delivered. */
static uint32_t feed(const uint8_t *p, size_t n, link_packet_t *last)
{
    uint32_t delivered = 0;
    for (size_t i = 0; i < n; ++i) {
        const int got = link_rx_byte(&g_rx, p[i], &g_pkt);
        const int want = ref_byte(&g_ref, p[i]);
        FUZZ_CHECK(got == want);
        if (got == (int)LINK_OK) {
            FUZZ_CHECK(g_pkt.type == g_ref.pkt.type && g_pkt.seq == g_ref.pkt.seq);
            FUZZ_CHECK(g_pkt.length == g_ref.pkt.length && g_pkt.length <= LINK_MAX_PAYLOAD);
            FUZZ_CHECK(memcmp(g_pkt.payload, g_ref.pkt.payload, g_pkt.length) == 0);
            link_check_payload(g_pkt.type, g_pkt.payload, g_pkt.length, NULL);
            if (last != NULL) {
                *last = g_pkt;
            }
            delivered++;
        }
    }
    check_stats();
    return delivered;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static uint8_t body[LINK_MAX_WIRE + 2048u];
    static uint8_t wire[2u * (LINK_MAX_WIRE + 2048u)];
    static link_packet_t got;
    fuzz_reader_t r = fuzz_reader_init(data, size);
    link_rx_init(&g_rx);
    memset(&g_ref, 0, sizeof g_ref);
    while (fuzz_left(&r) > 0u) {
        const uint8_t op = fuzz_u8(&r);
        size_t len = fuzz_u16(&r) % 2048u;
        len = len < fuzz_left(&r) ? len : fuzz_left(&r);
        fuzz_take(&r, body, len);
        switch (op % 4u) {
        case 0:
            (void)feed(body, len, NULL);
            break;
        case 1: {
            /* a good packet: type, seq, payload; delivered whole when fed at a boundary */
            uint8_t hdr[5] = {0};
            memcpy(hdr, body, len < 5u ? len : 5u);
            const size_t payload = len > 5u ? len - 5u : 0u;
            if (payload > LINK_MAX_PAYLOAD) {
                break;
            }
            const uint32_t seq = le32(&hdr[1]);
            const size_t n = link_packet_encode(hdr[0], seq, body + 5, (uint16_t)payload, wire, sizeof wire);
            FUZZ_CHECK(n > 0u && n <= LINK_MAX_WIRE);
            FUZZ_CHECK(wire[n - 1u] == 0u && memchr(wire, 0, n - 1u) == NULL);
            const bool boundary = g_rx.len == 0u && !g_rx.overrun;
            const uint32_t before = g_rx.stats.packets;
            const uint32_t delivered = feed(wire, n, &got);
            if (boundary && hdr[0] >= LINK_TYPE_FRAME && hdr[0] <= LINK_TYPE_CONTROL) {
                FUZZ_CHECK(delivered == 1u && g_rx.stats.packets == before + 1u);
                FUZZ_CHECK(got.type == hdr[0] && got.seq == seq && got.length == payload);
                FUZZ_CHECK(payload == 0u || memcmp(got.payload, body + 5, payload) == 0);
            }
            break;
        }
        case 2:
        case 3: {
            size_t n = len;
            if (op % 4u == 2u) {
                const uint32_t crc = ref_crc32(body, n);
                for (int k = 0; k < 4; ++k) {
                    body[n++] = (uint8_t)(crc >> (8 * k));
                }
            }
            const size_t m = link_cobs_encode(body, n, wire, sizeof wire - 1u);
            FUZZ_CHECK(m > 0u && m <= n + n / 254u + 1u);
            FUZZ_CHECK(memchr(wire, 0, m) == NULL);
            /* the encoding decodes back to the bytes */
            static uint8_t back[sizeof wire];
            FUZZ_CHECK(link_cobs_decode(wire, m, back, sizeof back) == (long)n);
            FUZZ_CHECK(n == 0u || memcmp(back, body, n) == 0);
            wire[m] = 0u;
            (void)feed(wire, m + 1u, NULL);
            break;
        }
        default:
            break;
        }
    }
    return 0;
}
