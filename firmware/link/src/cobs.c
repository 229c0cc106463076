/*
 * cobs.c — Consistent Overhead Byte Stuffing (Cheshire and Baker, "Consistent Overhead Byte
 * Stuffing", IEEE/ACM Transactions on Networking, 1999), the framing of docs/LINK.md.
 *
 * The encoding removes every 0x00 from the data, so that a lone 0x00 can end a packet. The data
 * is cut after each zero and after each run of 254 non-zero bytes; each piece becomes a block:
 * a code byte, then the piece's non-zero bytes. A code c < 0xFF stands for c − 1 data bytes
 * followed by a zero, except in the last block, where the zero is the one the encoder imagines
 * after the data and is not decoded. The code 0xFF stands for 254 data bytes with no zero after
 * them. So a run of 254 non-zero bytes at the end of the data needs no block after its 0xFF
 * block ("11 × 254" → FF 11 … 11, 255 bytes); the encoder here writes none, and the decoder
 * accepts the equivalent form with an empty last block (FF 11 … 11 01) as the same data.
 * An encoding is at most n + n / 254 + 1 bytes (one code a started 254 bytes, and the first).
 */
#include "explore/link.h"

#include "link_wire.h"

/* Room a code byte, or a data byte, needs at out[w->len]; false (and the writer spent) if none. */
static bool writer_room(link_cobs_writer_t *w)
{
    if (w->ok && w->len >= w->cap) {
        w->ok = false;
    }
    return w->ok;
}

static void writer_open_block(link_cobs_writer_t *w)
{
    if (!writer_room(w)) {
        return;
    }
    w->code_pos = w->len;
    w->len++;
    w->code = 1;
    w->open = true;
}

static void writer_close_block(link_cobs_writer_t *w)
{
    w->out[w->code_pos] = w->code;
    w->open = false;
}

void link_cobs_writer_init(link_cobs_writer_t *w, uint8_t *out, size_t cap)
{
    w->out = out;
    w->cap = cap;
    w->len = 0;
    w->code_pos = 0;
    w->code = 1;
    w->open = false;
    w->ok = true;
    writer_open_block(w); /* even empty data is one block: "" → 01 */
}

void link_cobs_writer_put(link_cobs_writer_t *w, const uint8_t *data, size_t n)
{
    for (size_t i = 0; i < n && w->ok; ++i) {
        if (!w->open) {
            writer_open_block(w); /* a 254-byte block was closed, and more data follows */
            if (!w->ok) {
                return;
            }
        }
        if (data[i] == 0) {
            writer_close_block(w);
            writer_open_block(w); /* a zero always starts a block, even as the last byte */
        } else {
            if (!writer_room(w)) {
                return;
            }
            w->out[w->len++] = data[i];
            w->code++;
            if (w->code == 0xFFu) {
                writer_close_block(w); /* 254 data bytes: the block is full */
            }
        }
    }
}

size_t link_cobs_writer_finish(link_cobs_writer_t *w)
{
    if (!w->ok) {
        return 0;
    }
    if (w->open) {
        writer_close_block(w);
    }
    return w->len;
}

size_t link_cobs_encode(const uint8_t *in, size_t n, uint8_t *out, size_t cap)
{
    if (out == NULL || (in == NULL && n > 0)) {
        return 0;
    }
    link_cobs_writer_t w;
    link_cobs_writer_init(&w, out, cap);
    link_cobs_writer_put(&w, in, n);
    return link_cobs_writer_finish(&w);
}

/*
 * Decoding may run in place (out == in): every byte is read before the position it goes to is
 * written, since each block's code byte puts the output at least one byte behind the input and
 * a decoded zero only catches up that one byte again. Hence a byte loop, not memcpy.
 */
long link_cobs_decode(const uint8_t *in, size_t n, uint8_t *out, size_t cap)
{
    if (in == NULL || out == NULL || n == 0) {
        return -1; /* no data encodes as nothing: even "" is the one block 01 */
    }
    const size_t long_max = (size_t)(~0ul >> 1);
    if (cap > long_max) {
        cap = long_max; /* the length must fit the return type */
    }
    size_t i = 0;
    size_t o = 0;
    while (i < n) {
        const uint8_t code = in[i++];
        if (code == 0) {
            return -1; /* a zero inside: the encoding has none */
        }
        for (uint8_t k = 1; k < code; ++k) {
            if (i >= n) {
                return -1; /* the block runs past the end */
            }
            const uint8_t b = in[i++];
            if (b == 0 || o >= cap) {
                return -1;
            }
            out[o++] = b;
        }
        if (code != 0xFFu && i < n) {
            if (o >= cap) {
                return -1;
            }
            out[o++] = 0; /* the zero the block stood for (not after the last block) */
        }
    }
    return (long)o;
}
