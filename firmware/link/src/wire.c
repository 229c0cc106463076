/*
 * wire.c — little-endian fields for the payloads (docs/LINK.md, Payloads). Signed values cross
 * as their two's-complement bits; reading them back converts without relying on the
 * implementation-defined conversion of an out-of-range unsigned value to a signed type.
 */
#include "link_wire.h"

void link_writer_init(link_writer_t *w, uint8_t *out, size_t cap)
{
    w->out = out;
    w->cap = out != NULL ? cap : 0;
    w->len = 0;
    w->ok = true;
}

static void put_le(link_writer_t *w, uint64_t v, size_t bytes)
{
    if (!w->ok || w->cap - w->len < bytes) {
        w->ok = false;
        return;
    }
    for (size_t i = 0; i < bytes; ++i) {
        w->out[w->len++] = (uint8_t)(v >> (8u * i));
    }
}

void link_put_u8(link_writer_t *w, uint8_t v) { put_le(w, v, 1); }
void link_put_u16(link_writer_t *w, uint16_t v) { put_le(w, v, 2); }
void link_put_u32(link_writer_t *w, uint32_t v) { put_le(w, v, 4); }
void link_put_u64(link_writer_t *w, uint64_t v) { put_le(w, v, 8); }
void link_put_i16(link_writer_t *w, int16_t v) { put_le(w, (uint16_t)v, 2); }
void link_put_i32(link_writer_t *w, int32_t v) { put_le(w, (uint32_t)v, 4); }
void link_put_i64(link_writer_t *w, int64_t v) { put_le(w, (uint64_t)v, 8); }

size_t link_writer_done(const link_writer_t *w)
{
    return w->ok ? w->len : 0;
}

void link_reader_init(link_reader_t *r, const uint8_t *in, size_t n)
{
    r->in = in;
    r->n = in != NULL ? n : 0;
    r->pos = 0;
    r->ok = true;
}

static uint64_t get_le(link_reader_t *r, size_t bytes)
{
    if (!r->ok || r->n - r->pos < bytes) {
        r->ok = false;
        return 0;
    }
    uint64_t v = 0;
    for (size_t i = 0; i < bytes; ++i) {
        v |= (uint64_t)r->in[r->pos++] << (8u * i);
    }
    return v;
}

uint8_t link_get_u8(link_reader_t *r) { return (uint8_t)get_le(r, 1); }
uint16_t link_get_u16(link_reader_t *r) { return (uint16_t)get_le(r, 2); }
uint32_t link_get_u32(link_reader_t *r) { return (uint32_t)get_le(r, 4); }
uint64_t link_get_u64(link_reader_t *r) { return get_le(r, 8); }

int16_t link_get_i16(link_reader_t *r)
{
    const uint16_t u = link_get_u16(r);
    return u <= (uint16_t)INT16_MAX ? (int16_t)u : (int16_t)((int32_t)u - 65536);
}

int32_t link_get_i32(link_reader_t *r)
{
    const uint32_t u = link_get_u32(r);
    return u <= (uint32_t)INT32_MAX ? (int32_t)u : (int32_t)(u - 0x80000000u) - INT32_MAX - 1;
}

int64_t link_get_i64(link_reader_t *r)
{
    const uint64_t u = link_get_u64(r);
    return u <= (uint64_t)INT64_MAX ? (int64_t)u
                                    : (int64_t)(u - UINT64_C(0x8000000000000000)) - INT64_MAX - 1;
}

bool link_reader_done(const link_reader_t *r)
{
    return r->ok && r->pos == r->n;
}

uint16_t link_peek_u16(const uint8_t *p)
{
    return (uint16_t)(p[0] | (uint16_t)(p[1] << 8));
}

uint32_t link_peek_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}
