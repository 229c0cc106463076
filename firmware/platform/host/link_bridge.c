/*
 * link_bridge.c — explore-link's bridge: LCM packets in, FRAMEs over the serial link, CMDs and
 * STATUSes back, LCM commands and statuses out (see link_bridge.h; docs/LINK.md for the
 * session and the payloads).
 *
 * Mirror of lcm_bridge.c. For the same packets, explore-firmware and explore-link publish the
 * same command bytes: both take packets through the intake (same refusals, same stops, same
 * counts in packets_rejected) and make the command of a stepped frame with
 * frame_codec_cmd_to_wire from the core's motion_cmd_t and the frame's utime — here the ones the
 * CMD carries back, which the controller's core computed from the very sensor_frame_t the intake
 * made (the FRAME payload carries it field for field). A frame the core refused is
 * FRAME_REJECTED_CORE in both.
 *
 * Lockstep: one frame is out at a time. The CMD answering it is matched by the frame's seq (the
 * core echoes it); any other CMD that is not a watchdog stop is late: counted, its cost line
 * written, never published (the simulator has been answered for it already, or never asked).
 * The controller's watchdog stops are published as explore-firmware publishes its own: v = ω =
 * 0 for the last frame stepped, FRAME_OK, and only once a frame has been stepped (before that
 * the robot was never told to move).
 */
#define _POSIX_C_SOURCE 200809L

#include "link_bridge.h"

#include <inttypes.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "explore_channels.h"
#include "telemetry.h"

/* Reports go out under this name. */
static const char PROGRAM[] = "explore-link";

link_bridge_def_t link_bridge_default_def(void)
{
    link_bridge_def_t def;
    memset(&def, 0, sizeof def);
    def.sensor_channel = EXPLORE_CHANNEL_SENSOR;
    def.reject_log_limit = 20;
    def.explorer = explorer_default_def();
    return def;
}

void link_bridge_init(link_bridge_t *b, const link_bridge_def_t *def, const link_bridge_io_t *io)
{
    memset(b, 0, sizeof *b);
    b->def = *def;
    b->io = *io;
    b->peer_version = -1;
    b->wait_seq = -1;
    intake_init(&b->intake, PROGRAM, b->def.sensor_channel, def->reject_log_limit);
    link_rx_init(&b->rx);
}

/* One packet onto the link, with the next seq. */
static int send_packet(link_bridge_t *b, uint8_t type, const uint8_t *payload, size_t length)
{
    uint8_t wire[LINK_MAX_WIRE];
    EXPLORE_ASSERT(length <= LINK_MAX_PAYLOAD);
    size_t n = link_packet_encode(type, b->tx_seq, payload, (uint16_t)length, wire, sizeof wire);
    EXPLORE_ASSERT(n > 0); /* LINK_MAX_WIRE always suffices */
    b->tx_seq++;
    if (b->io.write(b->io.user, wire, n) != 0) {
        b->stats.write_errors++;
        return -1;
    }
    return 0;
}

int link_bridge_send_config(link_bridge_t *b)
{
    uint8_t payload[LINK_MAX_PAYLOAD];
    size_t n = link_config_put(&b->def.explorer, payload, sizeof payload);
    EXPLORE_ASSERT(n > 0); /* a fixed-size payload, far below LINK_MAX_PAYLOAD */
    return send_packet(b, LINK_TYPE_CONFIG, payload, n);
}

int link_bridge_send_control(link_bridge_t *b, uint32_t seq, uint8_t cmd, int32_t arg)
{
    uint8_t payload[16];
    const link_control_t c = {seq, cmd, arg};
    const size_t n = link_control_put(&c, payload, sizeof payload);
    EXPLORE_ASSERT(n > 0);
    return send_packet(b, LINK_TYPE_CONTROL, payload, n);
}

/* b->status as an explorer_status_t, published (counted on failure). */
static void publish_status(link_bridge_t *b)
{
    b->status_held = false;
    if (b->io.publish_status == NULL) {
        return;
    }
    telemetry_host_t host;
    memset(&host, 0, sizeof host);
    host.utime = b->status.utime;
    host.seq = b->status.seq;
    host.mode = b->def.explorer.mode;
    host.search_target = b->status.search_target;
    host.commands = b->stats.commands;
    host.period_us = b->def.explorer.period_us;
    intake_fill_host(&b->intake, &host);
    explore_explorer_status_t msg;
    telemetry_status_from_link(&b->status, &host, &msg);
    if (b->io.publish_status(b->io.user, &msg) != 0) {
        b->stats.publish_errors++;
    }
}

/* The answer to a packet of the sensor channel; then the periodic STATUS of its frame, held
 * until now, as explore-firmware publishes it (after the command). */
static void publish_answer(link_bridge_t *b, explore_motion_cmd_t *cmd)
{
    cmd->packets_rejected = intake_packets_rejected(&b->intake);
    if (b->io.publish_cmd(b->io.user, LINK_BRIDGE_CMD_ANSWER, cmd) == 0) {
        b->stats.commands++;
    } else {
        b->stats.publish_errors++;
    }
    if (b->status_held) {
        publish_status(b);
    }
}

bool link_bridge_waiting(const link_bridge_t *b)
{
    return b->waiting;
}

void link_bridge_no_answer(link_bridge_t *b)
{
    if (!b->waiting) {
        return;
    }
    b->waiting = false;
    b->stats.no_answer++;
    explore_motion_cmd_t cmd;
    frame_codec_stop(b->wait_seq, b->wait_utime, b->state, EXPLORE_MOTION_CMD_T_FRAME_LINK_FAILED,
                     &cmd);
    publish_answer(b, &cmd);
}

int link_bridge_sensor_packet(link_bridge_t *b, const void *data, size_t size)
{
    link_bridge_no_answer(b); /* lockstep: the previous frame is answered first, one way or another */
    sensor_frame_t frame;
    explore_motion_cmd_t stop;
    switch (intake_packet(&b->intake, data, size, b->state, &frame, &stop)) {
    case INTAKE_FRAME:
        break;
    case INTAKE_STOP:
        publish_answer(b, &stop); /* refused, its seq readable: a stop, as explore-firmware */
        return 0;
    case INTAKE_DROP:
        return 0;
    }
    uint8_t payload[LINK_MAX_PAYLOAD];
    size_t n = link_frame_put(&frame, payload, sizeof payload);
    EXPLORE_ASSERT(n > 0); /* the intake keeps the counts within the capacities */
    b->waiting = true;
    b->wait_seq = (int64_t)frame.seq;
    b->wait_utime = frame.utime;
    if (send_packet(b, LINK_TYPE_FRAME, payload, n) != 0) {
        link_bridge_no_answer(b);
        return -1;
    }
    b->stats.frames_sent++;
    return 0;
}

/* Report a refused or unusable packet while under the limit (shared with the intake's). */
static void report(link_bridge_t *b, const char *what)
{
    const uint64_t reported = b->rx.stats.refused + b->stats.bad_payloads + b->stats.late +
                              b->stats.unexpected;
    if (reported <= b->def.reject_log_limit) {
        fprintf(stderr, "%s: link: %s\n", PROGRAM, what);
        if (reported == b->def.reject_log_limit) {
            fprintf(stderr, "%s: link: further refused packets are only counted\n", PROGRAM);
        }
    }
}

static link_bridge_event_t bad_payload(link_bridge_t *b, const char *type)
{
    b->stats.bad_payloads++;
    b->refused = LINK_ERR_PAYLOAD;
    char what[96];
    (void)snprintf(what, sizeof what, "a %s packet whose payload does not decode; dropped", type);
    report(b, what);
    return LINK_BRIDGE_REFUSED;
}

static link_bridge_event_t on_cmd(link_bridge_t *b, const link_packet_t *pkt)
{
    link_cmd_t *c = &b->cmd;
    if (link_cmd_get(pkt->payload, pkt->length, c) != LINK_OK) {
        return bad_payload(b, "CMD");
    }
    if (b->io.cmd_cost != NULL) {
        b->io.cmd_cost(b->io.user, c);
    }
    explore_motion_cmd_t cmd;
    if (c->result == LINK_STEP_WATCHDOG) {
        b->state = c->cmd.state;
        if (!b->stepped) {
            return LINK_BRIDGE_LATE; /* no frame stepped: the robot was never told to move */
        }
        frame_codec_cmd_to_wire(&c->cmd, c->utime, &cmd);
        cmd.v_m_s = 0.0; /* a stop, whatever else the packet said */
        cmd.omega_rad_s = 0.0;
        cmd.packets_rejected = intake_packets_rejected(&b->intake);
        if (b->io.publish_cmd(b->io.user, LINK_BRIDGE_CMD_WATCHDOG, &cmd) == 0) {
            b->stats.watchdog_stops++;
        } else {
            b->stats.publish_errors++;
        }
        return LINK_BRIDGE_WATCHDOG;
    }
    if (c->result == LINK_STEP_BAD_FRAME) {
        /* The controller could not read a FRAME (its payload, CRC-good, did not decode): in
         * lockstep that is the frame waiting. */
        b->stats.bad_frames++;
        if (b->waiting) {
            link_bridge_no_answer(b);
            return LINK_BRIDGE_ANSWER;
        }
        b->stats.late++;
        report(b, "the controller could not read a frame, and none was waiting");
        return LINK_BRIDGE_LATE;
    }
    if (!b->waiting || (uint32_t)b->wait_seq != c->cmd.seq) {
        b->stats.late++;
        char what[96];
        (void)snprintf(what, sizeof what, "a CMD for seq %" PRIu32 ", which no frame is waiting "
                       "for; dropped", c->cmd.seq);
        report(b, what);
        return LINK_BRIDGE_LATE;
    }
    b->waiting = false;
    b->state = c->cmd.state;
    frame_codec_cmd_to_wire(&c->cmd, c->utime, &cmd);
    if (c->result == LINK_STEP_OK) {
        b->stats.frames++;
        b->stepped = true;
    } else {
        b->stats.core_rejected++;
        cmd.frame_status = EXPLORE_MOTION_CMD_T_FRAME_REJECTED_CORE;
    }
    publish_answer(b, &cmd);
    return LINK_BRIDGE_ANSWER;
}

static link_bridge_event_t on_status(link_bridge_t *b, const link_packet_t *pkt)
{
    if (b->status_held) {
        publish_status(b); /* another STATUS before the CMD: the one held goes first */
    }
    if (link_status_get(pkt->payload, pkt->length, &b->status) != LINK_OK) {
        return bad_payload(b, "STATUS");
    }
    b->stats.statuses++;
    /* The controller sends a frame's STATUS before its CMD. explore-firmware publishes the
     * STATUS of a step that changed the explorer's state, or of one in DONE, before the
     * command, and a periodic one (the state unchanged) after it, off its loop's critical path;
     * the same order here, so that both give the same bytes in the same order. */
    if (b->waiting && b->wait_seq == b->status.seq && b->status.state == b->state &&
        b->status.state != EXPLORER_STATE_DONE) {
        b->status_held = true;
        return LINK_BRIDGE_STATUS;
    }
    b->state = b->status.state;
    publish_status(b);
    return LINK_BRIDGE_STATUS;
}

static link_bridge_event_t on_text(link_bridge_t *b, const link_packet_t *pkt)
{
    b->stats.texts++;
    size_t n = 0;
    for (size_t k = 0; k < pkt->length; ++k) {
        const uint8_t ch = pkt->payload[k];
        if (ch == '\n' || ch == '\r' || ch == '\0') {
            if (k + 1 == pkt->length) {
                break; /* the line's end */
            }
            b->text[n++] = ' ';
        } else {
            b->text[n++] = (ch < 0x20u || ch == 0x7fu) ? '?' : (char)ch;
        }
    }
    b->text[n] = '\0';
    return LINK_BRIDGE_TEXT;
}

static link_bridge_event_t on_packet(link_bridge_t *b, const link_packet_t *pkt)
{
    switch ((link_type_t)pkt->type) {
    case LINK_TYPE_CMD:
        return on_cmd(b, pkt);
    case LINK_TYPE_STATUS:
        return on_status(b, pkt);
    case LINK_TYPE_HELLO:
        if (link_hello_get(pkt->payload, pkt->length, &b->hello) != LINK_OK) {
            return bad_payload(b, "HELLO");
        }
        b->stats.hellos++;
        return LINK_BRIDGE_HELLO;
    case LINK_TYPE_TEXT:
        return on_text(b, pkt);
    case LINK_TYPE_FRAME:
    case LINK_TYPE_CONFIG:
    case LINK_TYPE_CONTROL:
        break;
    }
    b->stats.unexpected++;
    char what[96];
    (void)snprintf(what, sizeof what, "a packet of type %u, which a controller does not send; "
                   "dropped", (unsigned)pkt->type);
    report(b, what);
    return LINK_BRIDGE_UNEXPECTED;
}

/* The version byte of the packet in b->raw (refused for its version), or -1. */
static int raw_version(const link_bridge_t *b)
{
    uint8_t decoded[LINK_MAX_PACKET];
    long n = link_cobs_decode(b->raw, b->raw_len, decoded, sizeof decoded);
    return n > 0 ? (int)decoded[0] : -1;
}

link_bridge_event_t link_bridge_byte(link_bridge_t *b, uint8_t byte)
{
    link_packet_t *pkt = &b->pkt;
    if (byte != 0u) {
        if (b->raw_len < sizeof b->raw) {
            b->raw[b->raw_len++] = byte;
        }
    }
    int r = link_rx_byte(&b->rx, byte, pkt);
    if (byte == 0u) {
        if (r == (int)LINK_ERR_VERSION) {
            b->peer_version = raw_version(b);
        }
        b->raw_len = 0;
    }
    if (r < 0) {
        return LINK_BRIDGE_NONE;
    }
    if (r != (int)LINK_OK) {
        b->refused = (link_error_t)r;
        char what[96];
        (void)snprintf(what, sizeof what, "refused a packet from the controller: %s",
                       link_error_name((link_error_t)r));
        report(b, what);
        return LINK_BRIDGE_REFUSED;
    }
    return on_packet(b, pkt);
}

const char *link_bridge_cpu_name(uint8_t cpu)
{
    switch (cpu) {
    case LINK_CPU_HOST: return "host";
    case LINK_CPU_CORTEX_M4F: return "cortex-m4f";
    case LINK_CPU_CORTEX_M3: return "cortex-m3";
    default: break;
    }
    return "unknown";
}

/* Append printf-style text to the string in buf (truncated when full). */
__attribute__((format(printf, 3, 4))) static void append(char *buf, size_t size, const char *fmt, ...)
{
    size_t used = strlen(buf);
    if (used + 1 >= size) {
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    (void)vsnprintf(buf + used, size - used, fmt, ap); /* NOLINT(clang-analyzer-valist.Uninitialized): va_start above */
    va_end(ap);
}

void link_bridge_format_stats(const link_bridge_t *b, char *buf, size_t size)
{
    if (size == 0) {
        return;
    }
    const link_bridge_stats_t *st = &b->stats;
    buf[0] = '\0';
    append(buf, size,
           "packets=%" PRIu64 " frames=%" PRIu64 " commands=%" PRIu64 " watchdog=%" PRIu64
           " no_answer=%" PRIu64 " rejected=%" PRIu64 " core_rejected=%" PRIu64
           " publish_errors=%" PRIu64,
           b->intake.stats.packets, st->frames, st->commands, st->watchdog_stops, st->no_answer,
           b->intake.stats.rejected, st->core_rejected, st->publish_errors);
    intake_format_reasons(&b->intake, buf, size);
    const link_rx_stats_t *rx = &b->rx.stats;
    append(buf, size, " link_packets=%" PRIu32 " link_refused=%" PRIu32, rx->packets, rx->refused);
    for (int e = 1; e < (int)LINK_ERR_COUNT; ++e) {
        append(buf, size, " link_refused_%s=%" PRIu32, link_error_name((link_error_t)e),
               rx->refused_by[e]);
    }
    append(buf, size,
           " link_gaps=%" PRIu32 " link_lost=%" PRIu32 " frames_sent=%" PRIu64 " late=%" PRIu64
           " bad_frames=%" PRIu64 " bad_payloads=%" PRIu64 " unexpected=%" PRIu64
           " write_errors=%" PRIu64 " statuses=%" PRIu64 " texts=%" PRIu64,
           rx->gaps, rx->lost, st->frames_sent, st->late, st->bad_frames, st->bad_payloads,
           st->unexpected, st->write_errors, st->statuses, st->texts);
    if (st->statuses > 0) {
        const link_controller_stats_t *c = &b->status.controller;
        append(buf, size,
               " controller_frames_in=%" PRIu32 " controller_commands=%" PRIu32
               " controller_watchdog=%" PRIu32 " controller_bad_frames=%" PRIu32
               " controller_refused=%" PRIu32 " controller_lost=%" PRIu32,
               c->frames_in, c->commands_out, c->watchdog_stops, c->bad_frames, c->rx.refused,
               c->rx.lost);
    }
}
