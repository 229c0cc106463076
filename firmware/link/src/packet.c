/*
 * packet.c — packets on the link (docs/LINK.md, Packets): building one, and the streaming
 * receiver that cuts a byte stream into packets at each 0x00, checks them layer by layer and
 * counts every refusal by reason.
 *
 * The receiver's checks, in order, each one trusting what the one before established:
 *   the bytes before the 0x00 fit (else overrun) → they are valid COBS (cobs) → a header and a
 *   CRC are there (short) → the CRC matches (crc: nothing of a damaged packet is believed, not
 *   even its version) → the version is ours (version) → the type is known (type) → the length
 *   field is the payload's size and at most LINK_MAX_PAYLOAD (length).
 * A good packet's seq is then compared with the one expected (gaps and lost packets).
 */
#include <string.h>

#include "explore/link.h"

#include "link_wire.h"

/* The receiver's buffer holds the longest encoding of the largest packet (then decodes it in
 * place), and nothing shorter would. */
typedef char link_check_rx_buf[(LINK_MAX_WIRE - 1u == LINK_MAX_PACKET + LINK_MAX_PACKET / 254u + 1u &&
                                sizeof(((link_rx_t *)0)->buf) >= LINK_MAX_WIRE - 1u) ? 1 : -1];
/* The length field (u16) holds any payload. */
typedef char link_check_length_field[(LINK_MAX_PAYLOAD <= 0xFFFFu) ? 1 : -1];

const char *link_error_name(link_error_t e)
{
    switch (e) {
    case LINK_OK: return "ok";
    case LINK_ERR_COBS: return "cobs";
    case LINK_ERR_SHORT: return "short";
    case LINK_ERR_CRC: return "crc";
    case LINK_ERR_VERSION: return "version";
    case LINK_ERR_TYPE: return "type";
    case LINK_ERR_LENGTH: return "length";
    case LINK_ERR_OVERRUN: return "overrun";
    case LINK_ERR_PAYLOAD: return "payload";
    case LINK_ERR_COUNT: break;
    }
    return "unknown";
}

static void put_le32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

size_t link_packet_encode(uint8_t type, uint32_t seq, const uint8_t *payload, uint16_t length,
                          uint8_t *out, size_t cap)
{
    if (length > LINK_MAX_PAYLOAD || out == NULL || (payload == NULL && length > 0)) {
        return 0;
    }
    uint8_t header[LINK_HEADER_BYTES];
    header[0] = (uint8_t)LINK_VERSION;
    header[1] = type;
    put_le32(&header[2], seq);
    header[6] = (uint8_t)length;
    header[7] = (uint8_t)(length >> 8);
    uint8_t crc[LINK_CRC_BYTES];
    put_le32(crc, link_crc32(link_crc32(0, header, sizeof header), payload, length));

    link_cobs_writer_t w;
    link_cobs_writer_init(&w, out, cap);
    link_cobs_writer_put(&w, header, sizeof header);
    link_cobs_writer_put(&w, payload, length);
    link_cobs_writer_put(&w, crc, sizeof crc);
    const size_t n = link_cobs_writer_finish(&w);
    if (n == 0 || n >= cap) {
        return 0; /* no room for the encoding, or for the 0x00 after it */
    }
    out[n] = 0;
    return n + 1;
}

void link_rx_init(link_rx_t *rx)
{
    if (rx != NULL) {
        memset(rx, 0, sizeof *rx);
    }
}

/* Counters saturate: "never reset" must not become "wrapped to a small number". */
static void count(uint32_t *c)
{
    if (*c != UINT32_MAX) {
        ++*c;
    }
}

static void count_add(uint32_t *c, uint32_t n)
{
    *c = (UINT32_MAX - *c < n) ? UINT32_MAX : *c + n;
}

static int refuse(link_rx_t *rx, link_error_t why)
{
    count(&rx->stats.refused);
    count(&rx->stats.refused_by[why]);
    return (int)why;
}

static bool type_known(uint8_t type)
{
    return type >= (uint8_t)LINK_TYPE_FRAME && type <= (uint8_t)LINK_TYPE_CONTROL;
}

/* A good packet's seq against the one expected. A forward jump (by less than half the seq
 * space) lost the packets in between; a jump back (a repeat, or the sender started again)
 * is a gap that lost nothing. Either way the next one expected follows this one. */
static void account_seq(link_rx_t *rx, uint32_t seq)
{
    if (rx->have_seq && seq != rx->next_seq) {
        const uint32_t ahead = seq - rx->next_seq; /* mod 2^32 */
        count(&rx->stats.gaps);
        if (ahead < 0x80000000u) {
            count_add(&rx->stats.lost, ahead);
        }
    }
    rx->have_seq = true;
    rx->next_seq = seq + 1u;
}

/* The bytes in rx->buf (rx->len, no 0x00) as one packet. */
static int rx_packet(link_rx_t *rx, link_packet_t *pkt)
{
    const long decoded = link_cobs_decode(rx->buf, rx->len, rx->buf, sizeof rx->buf);
    if (decoded < 0) {
        return refuse(rx, LINK_ERR_COBS);
    }
    const size_t n = (size_t)decoded;
    if (n < LINK_HEADER_BYTES + LINK_CRC_BYTES) {
        return refuse(rx, LINK_ERR_SHORT);
    }
    const size_t body = n - LINK_CRC_BYTES;
    if (link_crc32(0, rx->buf, body) != link_peek_u32(&rx->buf[body])) {
        return refuse(rx, LINK_ERR_CRC);
    }
    if (rx->buf[0] != (uint8_t)LINK_VERSION) {
        return refuse(rx, LINK_ERR_VERSION);
    }
    const uint8_t type = rx->buf[1];
    if (!type_known(type)) {
        return refuse(rx, LINK_ERR_TYPE);
    }
    const uint16_t length = link_peek_u16(&rx->buf[6]);
    if (length > LINK_MAX_PAYLOAD || (size_t)length != body - LINK_HEADER_BYTES) {
        return refuse(rx, LINK_ERR_LENGTH);
    }
    const uint32_t seq = link_peek_u32(&rx->buf[2]);
    account_seq(rx, seq);
    count(&rx->stats.packets);
    if (pkt != NULL) {
        pkt->type = type;
        pkt->seq = seq;
        pkt->length = length;
        memcpy(pkt->payload, &rx->buf[LINK_HEADER_BYTES], length);
    }
    return (int)LINK_OK;
}

int link_rx_byte(link_rx_t *rx, uint8_t byte, link_packet_t *pkt)
{
    if (rx == NULL) {
        return -1;
    }
    count(&rx->stats.bytes);
    if (byte != 0) {
        if (rx->overrun) {
            return -1; /* discarding up to the next 0x00 */
        }
        if (rx->len >= LINK_MAX_WIRE - 1u) {
            /* The packet would be longer than LINK_MAX_WIRE with its 0x00: no packet is. */
            rx->overrun = true;
            rx->len = 0;
            return refuse(rx, LINK_ERR_OVERRUN);
        }
        rx->buf[rx->len++] = byte;
        return -1;
    }
    /* 0x00: the end of a packet (or of the discarded bytes of an overrun one). */
    if (rx->overrun) {
        rx->overrun = false;
        return -1; /* counted when it overran */
    }
    if (rx->len == 0) {
        return -1; /* an empty packet: a boundary mark, not counted */
    }
    const int result = rx_packet(rx, pkt);
    rx->len = 0;
    return result;
}
