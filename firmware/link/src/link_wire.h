/*
 * link_wire.h — the link library's own tools, below the public API (explore/link.h): a COBS
 * encoder fed piece by piece (so that a packet is encoded from its header, payload and CRC
 * without first copying them into one buffer), and little-endian writers and readers for the
 * payloads (docs/LINK.md, Payloads).
 *
 * A writer or reader that runs out of room sets `ok` false and writes or reads nothing more; the
 * caller checks `ok` once at the end instead of after every field.
 */
#ifndef EXPLORE_LINK_WIRE_H
#define EXPLORE_LINK_WIRE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* ---- COBS, piece by piece ---------------------------------------------------------------- */

/// A COBS encoder writing into out[0 .. cap - 1].
typedef struct link_cobs_writer {
    uint8_t *out;                ///< where the encoding goes
    size_t cap;                  ///< bytes of room in out
    size_t len;                  ///< bytes of out used, the open block's code byte included
    size_t code_pos;             ///< where the open block's code byte goes
    uint8_t code;                ///< the open block's code: 1 + its data bytes so far
    bool open;                   ///< a block is open (none right after a full 254-byte block)
    bool ok;                     ///< every byte fitted so far
} link_cobs_writer_t;

/// Start an encoding into `out` (`cap` bytes).
void link_cobs_writer_init(link_cobs_writer_t *w, uint8_t *out, size_t cap);

/// Encode `n` more bytes.
void link_cobs_writer_put(link_cobs_writer_t *w, const uint8_t *data, size_t n);

/// Close the encoding: its length (no trailing 0x00), or 0 when it did not fit.
size_t link_cobs_writer_finish(link_cobs_writer_t *w);

/* ---- little-endian fields ---------------------------------------------------------------- */

/// A payload being written into out[0 .. cap - 1].
typedef struct link_writer {
    uint8_t *out;
    size_t cap;
    size_t len;                  ///< bytes written
    bool ok;                     ///< every field fitted
} link_writer_t;

void link_writer_init(link_writer_t *w, uint8_t *out, size_t cap);
void link_put_u8(link_writer_t *w, uint8_t v);
void link_put_u16(link_writer_t *w, uint16_t v);
void link_put_u32(link_writer_t *w, uint32_t v);
void link_put_u64(link_writer_t *w, uint64_t v);
void link_put_i16(link_writer_t *w, int16_t v);
void link_put_i32(link_writer_t *w, int32_t v);
void link_put_i64(link_writer_t *w, int64_t v);

/// The payload's length, or 0 when a field did not fit.
size_t link_writer_done(const link_writer_t *w);

/// A payload being read from in[0 .. n - 1].
typedef struct link_reader {
    const uint8_t *in;
    size_t n;
    size_t pos;                  ///< bytes read
    bool ok;                     ///< every field was there
} link_reader_t;

void link_reader_init(link_reader_t *r, const uint8_t *in, size_t n);
uint8_t link_get_u8(link_reader_t *r);
uint16_t link_get_u16(link_reader_t *r);
uint32_t link_get_u32(link_reader_t *r);
uint64_t link_get_u64(link_reader_t *r);
int16_t link_get_i16(link_reader_t *r);
int32_t link_get_i32(link_reader_t *r);
int64_t link_get_i64(link_reader_t *r);

/// Every field was there and every byte was read.
bool link_reader_done(const link_reader_t *r);

/// The 16- and 32-bit little-endian value at p (no bounds check: the caller knows the size).
uint16_t link_peek_u16(const uint8_t *p);
uint32_t link_peek_u32(const uint8_t *p);

#endif /* EXPLORE_LINK_WIRE_H */
