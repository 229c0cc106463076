/*
 * intake.c — the sensor channel's intake (see intake.h): decode, check, count, report and
 * answer refused packets, for both host bridges.
 */
#define _POSIX_C_SOURCE 200809L

#include "intake.h"

#include <inttypes.h>
#include <stdio.h>
#include <string.h>

void intake_init(intake_t *in, const char *program, const char *channel, uint32_t log_limit)
{
    memset(in, 0, sizeof *in);
    in->program = program;
    in->channel = channel;
    in->log_limit = log_limit;
}

int32_t intake_packets_rejected(const intake_t *in)
{
    return in->stats.rejected > (uint64_t)INT32_MAX ? INT32_MAX : (int32_t)in->stats.rejected;
}

/* Count and report one refused packet; fill its stop when the seq is readable. */
static intake_verdict_t refuse(intake_t *in, frame_codec_result_t reason, bool seq_readable,
                               int64_t seq, int64_t utime, size_t size, uint8_t state,
                               explore_motion_cmd_t *stop)
{
    in->stats.rejected++;
    in->stats.rejected_by_reason[reason]++;
    if (in->stats.rejected <= in->log_limit) {
        if (seq_readable) {
            fprintf(stderr, "%s: refused packet on %s: %s (seq %" PRId64 ", %" PRIu32
                            " bytes); answered with a stop\n",
                    in->program, in->channel, frame_codec_result_name(reason), seq,
                    (uint32_t)size);
        } else {
            fprintf(stderr, "%s: refused packet on %s: %s (%" PRIu32
                            " bytes, seq unreadable); dropped\n",
                    in->program, in->channel, frame_codec_result_name(reason), (uint32_t)size);
        }
        if (in->stats.rejected == in->log_limit) {
            fprintf(stderr, "%s: further refused packets are only counted\n", in->program);
        }
    }
    if (!seq_readable) {
        return INTAKE_DROP;
    }
    frame_codec_stop_cmd(seq, utime, state, reason, stop);
    stop->packets_rejected = intake_packets_rejected(in);
    return INTAKE_STOP;
}

intake_verdict_t intake_packet(intake_t *in, const void *data, size_t size, uint8_t state,
                               sensor_frame_t *frame, explore_motion_cmd_t *stop)
{
    in->stats.packets++;
    explore_sensor_frame_t wire;
    frame_codec_result_t r = frame_codec_decode(data, size, &wire);
    if (r == FRAME_CODEC_DECODE) {
        int64_t seq = -1;
        int64_t utime = 0;
        bool readable = frame_codec_peek_seq(data, size, &seq, &utime);
        return refuse(in, FRAME_CODEC_DECODE, readable, seq, utime, size, state, stop);
    }
    if (r == FRAME_CODEC_OK) {
        r = frame_codec_to_core(&wire, frame);
    }
    if (r != FRAME_CODEC_OK) {
        return refuse(in, r, true, wire.seq, wire.utime, size, state, stop);
    }
    return INTAKE_FRAME;
}

void intake_fill_host(const intake_t *in, telemetry_host_t *host)
{
    host->packets = in->stats.packets;
    host->rejected = in->stats.rejected;
    memcpy(host->rejected_by_reason, in->stats.rejected_by_reason,
           sizeof host->rejected_by_reason);
}

void intake_format_reasons(const intake_t *in, char *buf, size_t size)
{
    size_t used = strlen(buf);
    for (int i = 1; i < FRAME_CODEC_RESULT_COUNT && used < size; ++i) {
        int n = snprintf(buf + used, size - used, " rejected_%s=%" PRIu64,
                         frame_codec_result_name((frame_codec_result_t)i),
                         in->stats.rejected_by_reason[i]);
        if (n < 0) {
            break;
        }
        used += (size_t)n;
    }
}
