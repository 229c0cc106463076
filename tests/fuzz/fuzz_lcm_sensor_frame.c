/*
 * fuzz_lcm_sensor_frame.c — a packet on EXPLORE_SENSOR through the host intake that
 * explore-firmware and explore-link share (intake_packet: LCM decode of explore.sensor_frame_t,
 * frame_codec_to_core, frame_codec_peek_seq for what does not decode), with the contracts of
 * intake.h and frame_codec.h checked on every packet.
 *
 * Structure: the input is the packet after its 8-byte fingerprint, which the target puts in
 * front, so every mutation lands in the fields. The custom mutator decodes the packet, sets one
 * to three fields to values at the edges of the checks (NaN, infinities, ±π and the next double
 * beyond, 1000 m, 65.535 m, counts at and past capacity, seq and utime at their limits, ...) and
 * encodes it again; the rest of the time it leaves the bytes to libFuzzer. Each input also goes
 * in as it is, fingerprint and all, to reach the paths of a wrong or missing fingerprint.
 *
 * Checked, per packet:
 *   - the verdict: a frame exactly when LCM decodes the packet, no byte follows it and
 *     frame_codec_to_core says OK; refused as trailing when bytes follow a whole frame; a stop
 *     exactly when it is refused and its seq readable (decoded, or fingerprint + seq + utime
 *     present); the counters grow by one packet, one refusal of the right reason;
 *   - a stop: v = ω = 0, FRAME_REJECTED_BRIDGE, the reason, the wire's seq and utime, the
 *     state given, packets_rejected as counted;
 *   - a refused conversion leaves only the seq's low 32 bits in the core frame;
 *   - an accepted frame: counts within capacity, entries beyond them zero, beams within
 *     range_max_mm (a beam of exactly range_max_m reading range_max_mm, any other at most one
 *     less), values rounded to nearest, and every error bound rounded outward so that the core's
 *     integer interval holds the wire's real one (frame_codec.h, "Rounding").
 */
#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "explore_channels.h"
#include "explore_sensor_frame_t.h"
#include "frame_codec.h"
#include "fuzz_support.h"
#include "intake.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
size_t LLVMFuzzerCustomMutator(uint8_t *data, size_t size, size_t max_size, unsigned int seed);
size_t LLVMFuzzerMutate(uint8_t *data, size_t size, size_t max_size);

void explore_assert_fail(const char *file, int line, const char *expr)
{
    fprintf(stderr, "fuzz: core assertion failed at %s:%d: %s\n", file, line, expr);
    fflush(stderr);
    abort();
}

#define PI_RAD 3.14159265358979323846
#define MM_PER_M 1000.0L
#define BAM_PER_RAD (32768.0L / 3.14159265358979323846264338327950288L)
/* Slack of the containment checks, in units: the products are exact in long double to far
 * better than this, and the codec's own epsilon is 1e-6. */
#define SLACK_UNITS 1e-7L

#define FINGERPRINT_BYTES 8u
#define MAX_PACKET 4096u

/* The fingerprint as it leads every encoded packet (big-endian int64). */
static void put_fingerprint(uint8_t *out)
{
    const uint64_t h = (uint64_t)__explore_sensor_frame_t_get_hash();
    for (unsigned i = 0; i < FINGERPRINT_BYTES; ++i) {
        out[i] = (uint8_t)(h >> (56u - 8u * i));
    }
}

/* ---- the contract --------------------------------------------------------------------------- */

/* [units - bound_units, units + bound_units] holds [value - bound, value + bound]·scale. */
static void check_outward(double value, double bound, long double scale, int64_t units, int64_t bound_units)
{
    FUZZ_CHECK(bound_units >= 0);
    const long double lo = ((long double)value - (long double)bound) * scale;
    const long double hi = ((long double)value + (long double)bound) * scale;
    FUZZ_CHECK((long double)(units - bound_units) <= lo + SLACK_UNITS);
    FUZZ_CHECK((long double)(units + bound_units) >= hi - SLACK_UNITS);
    /* and no more than the exact outward rounding plus one unit (frame_codec.h) */
    FUZZ_CHECK((long double)bound_units <= (long double)bound * scale +
                                               fabsl((long double)value * scale - (long double)units) + 2.0L);
}

/* A value rounded to nearest in double arithmetic (frame_codec.h): within half a unit of the
 * exact product, give or take the product's own rounding. */
static bool nearest(long double units, double value, long double scale)
{
    return fabsl(units - (long double)value * scale) <= 0.5L + SLACK_UNITS;
}

/* An angle in BAM (int16; +π may read -32768, the same angle): the unwrapped units it stands
 * for, checked to be the angle rounded to nearest. */
static int64_t check_angle(double rad, int16_t bam)
{
    FUZZ_CHECK(fabs(rad) <= PI_RAD);
    const int64_t unwrapped = (bam == INT16_MIN && rad > 0.0) ? 32768 : (int64_t)bam;
    FUZZ_CHECK(nearest((long double)unwrapped, rad, BAM_PER_RAD));
    return unwrapped;
}

static void check_accepted(const explore_sensor_frame_t *w, const sensor_frame_t *f)
{
    FUZZ_CHECK(w->seq >= 0 && w->seq <= (int64_t)UINT32_MAX && f->seq == (uint32_t)w->seq);
    FUZZ_CHECK(w->utime >= 0 && f->utime == w->utime);
    FUZZ_CHECK(isfinite(w->dx_m) && isfinite(w->dy_m) && isfinite(w->dtheta_rad));
    FUZZ_CHECK(nearest((long double)f->odom_dx_mm, w->dx_m, MM_PER_M));
    FUZZ_CHECK(nearest((long double)f->odom_dy_mm, w->dy_m, MM_PER_M));
    (void)check_angle(w->dtheta_rad, f->odom_dtheta_bam);
    FUZZ_CHECK(f->bumper == (w->bumper != 0));

    /* the range ring */
    FUZZ_CHECK(w->range_count >= 0 && w->range_count <= EXPLORE_MAX_RANGE_BEAMS);
    FUZZ_CHECK(f->range_count == (uint8_t)w->range_count);
    if (f->range_count == 0u) {
        FUZZ_CHECK(f->range_max_mm == 0u);
    } else {
        FUZZ_CHECK(isfinite(w->range_max_m) && w->range_max_m > 0.0);
        FUZZ_CHECK(f->range_max_mm >= 1u);
        FUZZ_CHECK(nearest((long double)f->range_max_mm, w->range_max_m, MM_PER_M));
    }
    for (uint32_t i = 0; i < EXPLORE_MAX_RANGE_BEAMS; ++i) {
        if (i >= f->range_count) {
            FUZZ_CHECK(f->range_mm[i] == 0u);
            continue;
        }
        const double r = w->range_m[i];
        FUZZ_CHECK(isfinite(r) && r >= 0.0 && r <= w->range_max_m);
        if (r == w->range_max_m) {
            FUZZ_CHECK(f->range_mm[i] == f->range_max_mm);
        } else {
            /* a hit stays a hit: rounded to nearest, at most range_max_mm - 1 */
            FUZZ_CHECK(f->range_mm[i] < f->range_max_mm);
            FUZZ_CHECK(nearest((long double)f->range_mm[i], r, MM_PER_M) ||
                       (f->range_mm[i] == f->range_max_mm - 1u &&
                        (long double)r * MM_PER_M >= (long double)f->range_mm[i] - 0.5L - SLACK_UNITS));
        }
    }

    /* the observations */
    FUZZ_CHECK(w->obs_count >= 0 && w->obs_count <= EXPLORE_MAX_OBSERVATIONS);
    FUZZ_CHECK(f->obs_count == (uint8_t)w->obs_count);
    static const landmark_obs_t zero;
    for (uint32_t i = 0; i < EXPLORE_MAX_OBSERVATIONS; ++i) {
        const landmark_obs_t *o = &f->obs[i];
        if (i >= f->obs_count) {
            FUZZ_CHECK(memcmp(o, &zero, sizeof zero) == 0);
            continue;
        }
        const explore_landmark_observation_t *wo = &w->obs[i];
        FUZZ_CHECK(wo->id >= 0 && wo->id <= EXPLORE_MAX_LANDMARK_ID && o->id == (uint16_t)wo->id);
        FUZZ_CHECK(o->range_mm >= 0);
        FUZZ_CHECK(nearest((long double)o->range_mm, wo->range_m, MM_PER_M));
        check_outward(wo->range_m, wo->range_bound_m, MM_PER_M, o->range_mm, o->range_bound_mm);
        const int64_t b = check_angle(wo->bearing_rad, o->bearing_bam);
        check_outward(wo->bearing_rad, wo->bearing_bound_rad, BAM_PER_RAD, b, o->bearing_bound_bam);
        const int64_t h = check_angle(wo->heading_rad, o->heading_bam);
        check_outward(wo->heading_rad, wo->heading_bound_rad, BAM_PER_RAD, h, o->heading_bound_bam);
    }
}

/* One packet through a fresh intake, everything checked. */
static void check_packet(const uint8_t *packet, size_t size)
{
    static intake_t in;
    intake_init(&in, "fuzz", EXPLORE_CHANNEL_SENSOR, 0);
    const uint8_t state = (uint8_t)(size % 8u);
    sensor_frame_t frame;
    explore_motion_cmd_t stop;
    memset(&stop, 0x5A, sizeof stop);
    const intake_verdict_t v = intake_packet(&in, packet, size, state, &frame, &stop);

    /* what it should have been */
    explore_sensor_frame_t wire;
    memset(&wire, 0, sizeof wire);
    const int used = explore_sensor_frame_t_decode(packet, 0, (int)size, &wire);
    const bool decoded = used >= 0;
    sensor_frame_t mine;
    memset(&mine, 0, sizeof mine);
    frame_codec_result_t reason = FRAME_CODEC_DECODE;
    bool readable;
    int64_t seq = -1, utime = 0;
    if (decoded && (size_t)used < size) {
        reason = FRAME_CODEC_TRAILING; /* bytes after a whole frame: refused, its seq readable */
        readable = true;
        seq = wire.seq;
        utime = wire.utime;
    } else if (decoded) {
        reason = frame_codec_to_core(&wire, &mine);
        readable = true;
        seq = wire.seq;
        utime = wire.utime;
        if (reason != FRAME_CODEC_OK) {
            sensor_frame_t expect;
            memset(&expect, 0, sizeof expect);
            expect.seq = (uint32_t)((uint64_t)wire.seq & 0xffffffffu);
            FUZZ_CHECK(memcmp(&mine, &expect, sizeof expect) == 0);
        }
    } else {
        readable = frame_codec_peek_seq(packet, size, &seq, &utime);
        uint8_t fp[FINGERPRINT_BYTES];
        put_fingerprint(fp);
        FUZZ_CHECK(readable == (size >= 24u && memcmp(packet, fp, FINGERPRINT_BYTES) == 0));
    }
    FUZZ_CHECK((int)reason > (int)FRAME_CODEC_OK || decoded);
    FUZZ_CHECK((int)reason < (int)FRAME_CODEC_RESULT_COUNT);

    FUZZ_CHECK(in.stats.packets == 1u);
    if (reason == FRAME_CODEC_OK) {
        FUZZ_CHECK(v == INTAKE_FRAME);
        FUZZ_CHECK(in.stats.rejected == 0u);
        FUZZ_CHECK(memcmp(&frame, &mine, sizeof frame) == 0);
        check_accepted(&wire, &frame);
        return;
    }
    FUZZ_CHECK(in.stats.rejected == 1u && in.stats.rejected_by_reason[reason] == 1u);
    FUZZ_CHECK(intake_packets_rejected(&in) == 1);
    FUZZ_CHECK(v == (readable ? INTAKE_STOP : INTAKE_DROP));
    if (v == INTAKE_STOP) {
        FUZZ_CHECK(stop.seq == seq && stop.utime == utime);
        FUZZ_CHECK(stop.v_m_s == 0.0 && stop.omega_rad_s == 0.0);
        FUZZ_CHECK(stop.state == (int8_t)state);
        FUZZ_CHECK(stop.frame_status == EXPLORE_MOTION_CMD_T_FRAME_REJECTED_BRIDGE);
        FUZZ_CHECK(stop.reject_reason == (int8_t)reason);
        FUZZ_CHECK(stop.packets_rejected == 1);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static uint8_t packet[FINGERPRINT_BYTES + MAX_PACKET];
    if (size > MAX_PACKET) {
        return -1;
    }
    put_fingerprint(packet);
    if (size > 0u) {
        memcpy(packet + FINGERPRINT_BYTES, data, size);
    }
    check_packet(packet, FINGERPRINT_BYTES + size);
    check_packet(data, size); /* as it is: a wrong, short or missing fingerprint */
    return 0;
}

/* ---- the mutator ---------------------------------------------------------------------------- */

static uint32_t rng_next(uint32_t *s)
{
    uint32_t x = *s != 0u ? *s : 0x9E3779B9u;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    *s = x;
    return x;
}

/* A double at an edge of the codec's checks, or next to the old value. */
static double edge_double(uint32_t *rng, double old)
{
    static const double edges[] = {
        0.0, -0.0, 1e-300, -1e-300, 4.9e-324, 1e308, -1e308, 1.7976931348623157e308,
        PI_RAD, -PI_RAD, 3.1415926535897936, -3.1415926535897936, 3.14159265358979,
        1000.0, -1000.0, 1000.0000000000001, -1000.0000000000001, 999.9995, 1e6,
        65.535, 65.5355, 65.53549999999999, 65.536, 0.001, 0.0005, 0.0004999999999999999, 0.0015,
        1e-3, 3.0, 6.0, 0.25, 0.5, -0.5, 1.0, -1.0,
    };
    const uint32_t pick = rng_next(rng) % 12u;
    switch (pick) {
    case 0: return NAN;
    case 1: return INFINITY;
    case 2: return -INFINITY;
    case 3: return nextafter(old, INFINITY);
    case 4: return nextafter(old, -INFINITY);
    case 5: return -old;
    case 6: return old * 1000.0;
    case 7: return old + (double)(int32_t)(rng_next(rng) % 2001u - 1000u) * 1e-4;
    default: return edges[rng_next(rng) % (sizeof edges / sizeof edges[0])];
    }
}

/* An integer at an edge of the checks. */
static int64_t edge_int(uint32_t *rng, int64_t old)
{
    static const int64_t edges[] = {
        0, 1, -1, 15, 16, 17, 31, 32, 33, 127, -128, 255, 32767, -32768, 65535, 65536,
        (int64_t)UINT32_MAX - 1, (int64_t)UINT32_MAX, (int64_t)UINT32_MAX + 1, INT64_MAX, INT64_MIN,
        (int64_t)INT32_MAX, (int64_t)INT32_MIN,
    };
    const uint32_t pick = rng_next(rng) % 6u;
    if (pick < 2u) {
        /* one up or down, wrapping (in unsigned arithmetic: no overflow) */
        const uint64_t u = (uint64_t)old + (pick == 0u ? 1u : UINT64_MAX);
        int64_t v;
        memcpy(&v, &u, sizeof v);
        return v;
    }
    return edges[rng_next(rng) % (sizeof edges / sizeof edges[0])];
}

/* Fields of sensor_frame_t by number: 0 seq, 1 utime, 2 dx, 3 dy, 4 dtheta, 5 range_count,
 * 6 range_max, 7..38 the beams, 39 bumper, 40 obs_count, 41 + 7·k + j the observations
 * (j = 0 id, 1 range, 2 range bound, 3 bearing, 4 its bound, 5 heading, 6 its bound). */
#define FIELD_COUNT (41u + 7u * 16u)

static int16_t clamp16(int64_t v)
{
    return (int16_t)(v < INT16_MIN ? INT16_MIN : v > INT16_MAX ? INT16_MAX : v);
}

static int32_t clamp32(int64_t v)
{
    return (int32_t)(v < INT32_MIN ? INT32_MIN : v > INT32_MAX ? INT32_MAX : v);
}

static void mutate_field(explore_sensor_frame_t *w, uint32_t field, uint32_t *rng)
{
    if (field >= 41u) {
        explore_landmark_observation_t *o = &w->obs[(field - 41u) / 7u];
        double *d[6] = {&o->range_m, &o->range_bound_m, &o->bearing_rad, &o->bearing_bound_rad,
                        &o->heading_rad, &o->heading_bound_rad};
        const uint32_t j = (field - 41u) % 7u;
        if (j == 0u) {
            o->id = clamp32(edge_int(rng, o->id));
        } else {
            *d[j - 1u] = edge_double(rng, *d[j - 1u]);
        }
        return;
    }
    if (field >= 7u && field < 39u) {
        w->range_m[field - 7u] = edge_double(rng, w->range_m[field - 7u]);
        return;
    }
    switch (field) {
    case 0: w->seq = edge_int(rng, w->seq); break;
    case 1: w->utime = edge_int(rng, w->utime); break;
    case 2: w->dx_m = edge_double(rng, w->dx_m); break;
    case 3: w->dy_m = edge_double(rng, w->dy_m); break;
    case 4: w->dtheta_rad = edge_double(rng, w->dtheta_rad); break;
    case 5: w->range_count = clamp16(edge_int(rng, w->range_count)); break;
    case 6: w->range_max_m = edge_double(rng, w->range_max_m); break;
    case 39: w->bumper = (int8_t)(rng_next(rng) & 0xFFu); break;
    default: w->obs_count = clamp16(edge_int(rng, w->obs_count)); break;
    }
}

size_t LLVMFuzzerCustomMutator(uint8_t *data, size_t size, size_t max_size, unsigned int seed)
{
    uint32_t rng = seed;
    static uint8_t packet[FINGERPRINT_BYTES + MAX_PACKET];
    explore_sensor_frame_t w;
    if (rng_next(&rng) % 3u == 0u || size > MAX_PACKET) {
        return LLVMFuzzerMutate(data, size, max_size);
    }
    put_fingerprint(packet);
    memcpy(packet + FINGERPRINT_BYTES, data, size);
    if (explore_sensor_frame_t_decode(packet, 0, (int)(FINGERPRINT_BYTES + size), &w) < 0) {
        return LLVMFuzzerMutate(data, size, max_size);
    }
    const uint32_t n = 1u + rng_next(&rng) % 3u;
    for (uint32_t k = 0; k < n; ++k) {
        /* the fields in use more often than the ones beyond the counts */
        uint32_t field = rng_next(&rng) % FIELD_COUNT;
        if (rng_next(&rng) % 2u == 0u) {
            const uint32_t obs = w.obs_count > 0 && w.obs_count <= 16 ? (uint32_t)w.obs_count : 0u;
            const uint32_t beams = w.range_count > 0 && w.range_count <= 32 ? (uint32_t)w.range_count : 0u;
            if (field >= 41u && obs > 0u) {
                const uint32_t which = rng_next(&rng) % obs;
                field = 41u + 7u * which + (field - 41u) % 7u;
            } else if (field >= 7u && field < 39u && beams > 0u) {
                field = 7u + rng_next(&rng) % beams;
            }
        }
        mutate_field(&w, field, &rng);
    }
    const int len = explore_sensor_frame_t_encode(packet, 0, (int)sizeof packet, &w);
    if (len < (int)FINGERPRINT_BYTES || (size_t)len - FINGERPRINT_BYTES > max_size) {
        return LLVMFuzzerMutate(data, size, max_size);
    }
    size_t out = (size_t)len - FINGERPRINT_BYTES;
    memcpy(data, packet + FINGERPRINT_BYTES, out);
    /* now and then a packet cut short, or with bytes after its end */
    const uint32_t tail = rng_next(&rng) % 16u;
    if (tail == 0u && out > 0u) {
        out = rng_next(&rng) % out;
    } else if (tail == 1u && out < max_size) {
        const size_t extra = 1u + rng_next(&rng) % (max_size - out < 16u ? max_size - out : 16u);
        for (size_t i = 0; i < extra; ++i) {
            data[out + i] = (uint8_t)rng_next(&rng);
        }
        out += extra;
    }
    return out;
}
