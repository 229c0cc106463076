/*
 * lcm_bridge.c — the host platform layer: LCM packets in, core steps, LCM commands out
 * (docs/DESIGN.md, Parts and Data flow of one frame; outside data is checked before it reaches
 * the core, and the robot stops when its inputs fail).
 *
 * Lockstep contract: every packet on the sensor channel whose seq can be read is answered with
 * exactly one motion_cmd_t carrying that seq — the core's command when the frame was good, a
 * stop otherwise — so the simulator never waits for a frame the firmware refused. A packet
 * whose seq cannot be read (not a sensor_frame_t at all) is counted and dropped.
 *
 * Telemetry: explorer_status_t and relation_set_t (filled by telemetry.c) every
 * status_every_frames frames and on every change of state, always BEFORE the command of the
 * frame that triggered them: a lockstep simulator steps on the command, so everything the core
 * said about frame k has reached it by then and its log is the same on every run. With every
 * map_every-th of those publications go one local_map_t and the place_graph_t. One local map a
 * publication, the landmark slots taken round-robin, keeps the cost per publication at one
 * grid (~3 KB at 1024 cells) however many landmarks there are: a run with 32 landmarks sends
 * each map every 32nd time. The schedule (map_every, the round-robin cursor) moves only with
 * what frames trigger and with maps actually sent — before the first frame no landmark is
 * known and no map goes out — so the wall-clock publications of start-up and idle do not shift
 * it, and a lockstep log stays the same on every run.
 *
 * Memory: the bridge is one caller-owned struct; decoding uses the fixed-size generated
 * struct on the stack (sensor_frame_t has no variable-length arrays), encoding a static buffer;
 * the variable-length arrays of relation_set_t, local_map_t and place_graph_t point into the
 * bridge's own storage (relations[], map_storage, graph_storage). Nothing is allocated per
 * packet.
 */
#define _POSIX_C_SOURCE 200809L

#include "lcm_bridge.h"

#include <inttypes.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "explore_control_t.h"
#include "explore_explorer_status_t.h"
#include "explore_local_map_t.h"
#include "explore_place_graph_t.h"
#include "explore_relation_set_t.h"
#include "telemetry.h"

/* Encoded sizes are bounded (8 bytes of fingerprint each):
 *   motion_cmd_t       47 bytes;
 *   explorer_status_t  < 1 KiB (fixed arrays);
 *   relation_set_t     8 + 8 (utime) + 4 (count) + 64 per relation (2 int32, 6 double, 2 int32):
 *                      15380 bytes at EXPLORE_MAX_RELATIONS = 240;
 *   local_map_t        8 + 8 (utime) + 4 (id) + 3·2 (rings, sectors, edge count) + 4 per edge
 *                      + 4 (cell count) + 4 (scale) + 3 per cell + 1 (place count):
 *                      3175 bytes at 16 rings × 64 sectors;
 *   place_graph_t      8 + 8 (utime) + 3·2 (counts) + 13 per node (int32, int8, 2 float)
 *                      + 12 per edge (2 int16, float, int32) + 2 per plan step:
 *                      2838 bytes at 64 places, 160 edges, 32 plan steps.
 * A configuration that outgrows the buffer does not compile: grow TX_BUFFER_BYTES then. */
#define TX_BUFFER_BYTES 20480
#define RELATION_WIRE_BYTES 64
#define RELATION_SET_HEADER_BYTES 20
#define LOCAL_MAP_WIRE_BYTES (35 + 4 * (EXPLORE_GRID_RINGS + 1) + 3 * EXPLORE_GRID_CELLS)
#define PLACE_GRAPH_WIRE_BYTES \
    (22 + 13 * EXPLORE_MAX_PLACES + 12 * EXPLORE_MAX_EDGES + 2 * EXPLORE_MAX_PLAN_STEPS)
typedef char lcm_bridge_check_tx[(RELATION_SET_HEADER_BYTES +
                                  RELATION_WIRE_BYTES * EXPLORE_MAX_RELATIONS <= TX_BUFFER_BYTES)
                                     ? 1 : -1];
typedef char lcm_bridge_check_tx_map[(LOCAL_MAP_WIRE_BYTES <= TX_BUFFER_BYTES) ? 1 : -1];
typedef char lcm_bridge_check_tx_graph[(PLACE_GRAPH_WIRE_BYTES <= TX_BUFFER_BYTES) ? 1 : -1];
static uint8_t tx_buffer[TX_BUFFER_BYTES];

/* Packets waiting in LCM's queue for us before it drops them; lockstep keeps one in flight,
 * this covers bursts of a free-running simulator. */
#define SENSOR_QUEUE_CAPACITY 256

lcm_bridge_def_t lcm_bridge_default_def(void)
{
    lcm_bridge_def_t def;
    memset(&def, 0, sizeof def);
    def.lcm_url = NULL;
    def.sensor_channel = EXPLORE_CHANNEL_SENSOR;
    def.cmd_channel = EXPLORE_CHANNEL_CMD;
    def.status_channel = EXPLORE_CHANNEL_STATUS;
    def.control_channel = EXPLORE_CHANNEL_CONTROL;
    def.control_source = "explore-ctl";
    def.relations_channel = EXPLORE_CHANNEL_RELATIONS;
    def.map_channel = EXPLORE_CHANNEL_MAP;
    def.graph_channel = EXPLORE_CHANNEL_GRAPH;
    def.status_every_frames = 10;
    def.map_every = 1;
    def.reject_log_limit = 20;
    def.explorer = explorer_default_def();
    return def;
}

/* Encode and send a command; 0 when sent, -1 (counted) when LCM refused it. */
static int send_cmd(lcm_bridge_t *b, explore_motion_cmd_t *cmd)
{
    cmd->packets_rejected = intake_packets_rejected(&b->intake);
    int n = explore_motion_cmd_t_encode(tx_buffer, 0, TX_BUFFER_BYTES, cmd);
    EXPLORE_ASSERT(n > 0); /* a fixed 47-byte message always fits */
    if (lcm_publish(b->lcm, b->def.cmd_channel, tx_buffer, (unsigned int)n) != 0) {
        b->stats.publish_errors++;
        return -1;
    }
    return 0;
}

/* The answer to a packet. */
static void publish_cmd(lcm_bridge_t *b, explore_motion_cmd_t *cmd)
{
    if (send_cmd(b, cmd) == 0) {
        b->stats.commands++;
    }
}

static int publish_telemetry(lcm_bridge_t *b, bool by_frame);

static uint8_t current_state(const lcm_bridge_t *b)
{
    return (uint8_t)explorer_state(&b->explorer);
}

/* The monotonic clock, ns: what the costs of a step are measured with (they are reported,
 * never used for anything the core does). */
static uint64_t now_ns(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

static void handle_sensor_packet(lcm_bridge_t *b, const lcm_recv_buf_t *rbuf);

/* The rest of the step explorer_step_command began, timed on its own. */
static void finish_step(lcm_bridge_t *b)
{
    const uint64_t t0 = now_ns();
    explorer_step_finish(&b->explorer);
    b->stats.finish_ns += now_ns() - t0;
}

static void on_sensor_packet(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    lcm_bridge_t *b = (lcm_bridge_t *)user;
    (void)channel;
    const uint64_t t0 = now_ns();
    handle_sensor_packet(b, rbuf);
    b->stats.handler_ns += now_ns() - t0;
}

static void handle_sensor_packet(lcm_bridge_t *b, const lcm_recv_buf_t *rbuf)
{

    sensor_frame_t frame;
    explore_motion_cmd_t cmd;
    switch (intake_packet(&b->intake, rbuf->data, rbuf->data_size, current_state(b), &frame,
                          &cmd)) {
    case INTAKE_FRAME:
        break;
    case INTAKE_STOP:
        publish_cmd(b, &cmd); /* refused, its seq readable: a stop */
        return;
    case INTAKE_DROP:
        return;
    }

    motion_cmd_t out;
    const explorer_state_t before = explorer_state(&b->explorer);
    const uint64_t t0 = now_ns();
    explore_status_t st = explorer_step_command(&b->explorer, &frame, &out);
    b->stats.step_ns += now_ns() - t0;
    EXPLORE_ASSERT(st == EXPLORE_OK || st == EXPLORE_ERR_BAD_INPUT);

    frame_codec_cmd_to_wire(&out, frame.utime, &cmd);
    if (st == EXPLORE_OK) {
        b->stats.frames++;
        b->last_seq = (int64_t)frame.seq;
        b->last_utime = frame.utime;
        b->frames_since_status++;
    } else {
        b->stats.core_rejected++;
        cmd.frame_status = EXPLORE_MOTION_CMD_T_FRAME_REJECTED_CORE;
    }
    /* On a change of the explorer's state, and while it is DONE, the telemetry goes before the
     * command: a lockstep simulator steps on the command, so the last word before DONE (the
     * final landmark report, an operator's stop) has reached it with the command that ends the
     * run. The telemetry due by the schedule (status_every_frames) goes after it, while the
     * simulator steps its physics: it is off the loop's critical path, and a simulator that
     * reads one socket in order still handles it before the command of the next frame
     * (deterministic logs). */
    const explorer_state_t now = explorer_state(&b->explorer);
    const bool first = now != before || now == EXPLORER_STATE_DONE; /* a change, or the last word */
    const bool due = b->def.status_every_frames != 0 && b->frames_since_status >= b->def.status_every_frames;
    /* The rest of the step (explorer_step_finish) goes before the telemetry, which reports the
     * whole step: after the command, while the simulator steps, unless the telemetry goes first. */
    if (first) {
        finish_step(b);
        (void)publish_telemetry(b, true);
        publish_cmd(b, &cmd);
        return;
    }
    publish_cmd(b, &cmd);
    finish_step(b);
    if (due) {
        (void)publish_telemetry(b, true);
    }
}

static int publish_status(lcm_bridge_t *b);

/* An operator's command: taken only from the configured source, passed to the core, answered
 * in a status published at once (the answer comes before any later command's or frame's). */
static void on_control_packet(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    lcm_bridge_t *b = (lcm_bridge_t *)user;
    (void)channel;
    explore_control_t c;
    const char *why = frame_codec_control(rbuf->data, rbuf->data_size, &c);
    if (why != NULL) {
        b->stats.control_malformed++;
        fprintf(stderr, "explore-firmware: control packet refused: %s\n", why);
        (void)publish_status(b);
        return;
    }
    if (!frame_codec_control_from(&c, b->def.control_source)) {
        b->stats.control_foreign++;
        fprintf(stderr, "explore-firmware: control from '%s' refused (taken only from '%s')\n",
                c.source != NULL ? c.source : "", b->def.control_source != NULL ? b->def.control_source : "");
        explore_control_t_decode_cleanup(&c);
        (void)publish_status(b);
        return;
    }
    explorer_control_result_t r = EXPLORER_CTL_NONE;
    (void)explorer_control(&b->explorer, (uint32_t)c.seq, (uint32_t)(uint8_t)c.cmd, c.arg, &r);
    explore_control_t_decode_cleanup(&c);
    (void)publish_status(b);
}

int lcm_bridge_init(lcm_bridge_t *b, const lcm_bridge_def_t *def)
{
    memset(b, 0, sizeof *b);
    b->def = *def;
    b->last_seq = -1;
    intake_init(&b->intake, "explore-firmware", b->def.sensor_channel, def->reject_log_limit);
    if (explorer_init(&b->explorer, &def->explorer) != EXPLORE_OK) {
        fprintf(stderr, "explore-firmware: the core refused its settings (mode %d, search "
                        "target %u, robot radius %" PRId32 " mm, standoff %" PRId32
                        " mm, cruise %" PRId32 " mm/s, period %" PRIu32 " us)\n",
                (int)def->explorer.mode, (unsigned)def->explorer.search_target,
                def->explorer.robot_radius_mm, def->explorer.standoff_mm,
                def->explorer.cruise_mm_s, def->explorer.period_us);
        return -2;
    }
    b->lcm = lcm_create(def->lcm_url);
    if (b->lcm == NULL) {
        fprintf(stderr, "explore-firmware: cannot join LCM at '%s' (for udpm on loopback: "
                        "ip route add 224.0.0.0/4 dev lo)\n",
                def->lcm_url != NULL ? def->lcm_url : "(LCM default)");
        return -1;
    }
    b->sub = lcm_subscribe(b->lcm, def->sensor_channel, on_sensor_packet, b);
    if (b->sub == NULL) {
        fprintf(stderr, "explore-firmware: cannot subscribe to %s\n", def->sensor_channel);
        lcm_bridge_close(b);
        return -1;
    }
    (void)lcm_subscription_set_queue_capacity(b->sub, SENSOR_QUEUE_CAPACITY);
    if (def->control_channel != NULL) {
        b->ctl_sub = lcm_subscribe(b->lcm, def->control_channel, on_control_packet, b);
        if (b->ctl_sub == NULL) {
            fprintf(stderr, "explore-firmware: cannot subscribe to %s\n", def->control_channel);
            lcm_bridge_close(b);
            return -1;
        }
        (void)lcm_subscription_set_queue_capacity(b->ctl_sub, SENSOR_QUEUE_CAPACITY);
    }
    return 0;
}

int lcm_bridge_handle(lcm_bridge_t *b, int timeout_ms)
{
    return lcm_handle_timeout(b->lcm, timeout_ms);
}

static int publish_status(lcm_bridge_t *b)
{
    telemetry_host_t host;
    memset(&host, 0, sizeof host);
    host.utime = b->last_utime;
    host.seq = b->last_seq;
    /* the mode and target now: a control command may have changed them */
    const explorer_def_t *now = explorer_definition(&b->explorer);
    host.mode = now->mode;
    host.search_target = now->mode == EXPLORER_MODE_SEARCH ? (int32_t)now->search_target : -1;
    host.commands = b->stats.commands;
    intake_fill_host(&b->intake, &host);

    explore_explorer_status_t s;
    telemetry_fill_status(&b->explorer, &host, &s);
    /* the core's control status came with the rest (telemetry_fill_status); the bridge's own refusals: */
    s.control_malformed = (int64_t)b->stats.control_malformed;
    s.control_foreign = (int64_t)b->stats.control_foreign;
    int n = explore_explorer_status_t_encode(tx_buffer, 0, TX_BUFFER_BYTES, &s);
    EXPLORE_ASSERT(n > 0); /* fixed arrays only: < 1 KiB */
    if (lcm_publish(b->lcm, b->def.status_channel, tx_buffer, (unsigned int)n) != 0) {
        b->stats.publish_errors++;
        return -1;
    }
    return 0;
}

static int publish_relations(lcm_bridge_t *b)
{
    explore_relation_set_t rs;
    telemetry_fill_relations(&b->explorer, b->last_utime, b->relations, EXPLORE_MAX_RELATIONS,
                             &rs);
    int n = explore_relation_set_t_encode(tx_buffer, 0, TX_BUFFER_BYTES, &rs);
    EXPLORE_ASSERT(n > 0); /* at most EXPLORE_MAX_RELATIONS entries: fits (checked above) */
    if (lcm_publish(b->lcm, b->def.relations_channel, tx_buffer, (unsigned int)n) != 0) {
        b->stats.publish_errors++;
        return -1;
    }
    return 0;
}

/* The local map of the next slot in round-robin order; 0 also when no landmark is known yet
 * (nothing to send, the cursor stays). */
static int publish_local_map(lcm_bridge_t *b)
{
    const uint32_t count = explorer_map_count(&b->explorer);
    if (count == 0u) {
        return 0;
    }
    if (b->map_cursor >= count) {
        b->map_cursor = 0;
    }
    const uint8_t slot = b->map_cursor;
    b->map_cursor = (uint8_t)(slot + 1u); /* slot < count <= EXPLORE_MAX_LANDMARKS <= 255 */
    explore_local_map_t m;
    explore_status_t st =
        telemetry_fill_local_map(&b->explorer, slot, b->last_utime, &b->map_storage, &m);
    EXPLORE_ASSERT(st == EXPLORE_OK); /* slot < landmark_count: in use */
    if (st != EXPLORE_OK) {
        return -1;
    }
    int n = explore_local_map_t_encode(tx_buffer, 0, TX_BUFFER_BYTES, &m);
    EXPLORE_ASSERT(n > 0); /* LOCAL_MAP_WIRE_BYTES fits (checked above) */
    if (lcm_publish(b->lcm, b->def.map_channel, tx_buffer, (unsigned int)n) != 0) {
        b->stats.publish_errors++;
        return -1;
    }
    return 0;
}

static int publish_place_graph(lcm_bridge_t *b)
{
    explore_place_graph_t g;
    explore_status_t st =
        telemetry_fill_place_graph(&b->explorer, b->last_utime, &b->graph_storage, &g);
    EXPLORE_ASSERT(st == EXPLORE_OK);
    if (st != EXPLORE_OK) {
        return -1;
    }
    int n = explore_place_graph_t_encode(tx_buffer, 0, TX_BUFFER_BYTES, &g);
    EXPLORE_ASSERT(n > 0); /* PLACE_GRAPH_WIRE_BYTES fits (checked above) */
    if (lcm_publish(b->lcm, b->def.graph_channel, tx_buffer, (unsigned int)n) != 0) {
        b->stats.publish_errors++;
        return -1;
    }
    return 0;
}

/* One telemetry publication. `by_frame`: triggered by a frame (the map_every schedule
 * applies); otherwise asked for by the caller (everything goes). */
static int publish_telemetry(lcm_bridge_t *b, bool by_frame)
{
    b->frames_since_status = 0;
    int rs = publish_status(b);
    int rr = publish_relations(b);
    bool maps = !by_frame;
    if (by_frame && b->def.map_every != 0) {
        b->publications_since_map++;
        maps = b->publications_since_map >= b->def.map_every;
    }
    int rm = 0;
    int rg = 0;
    if (maps) {
        if (by_frame) {
            b->publications_since_map = 0;
        }
        rm = publish_local_map(b);
        rg = publish_place_graph(b);
    }
    return (rs == 0 && rr == 0 && rm == 0 && rg == 0) ? 0 : -1;
}

int lcm_bridge_publish_telemetry(lcm_bridge_t *b)
{
    return publish_telemetry(b, false);
}

int lcm_bridge_publish_watchdog_stop(lcm_bridge_t *b)
{
    if (b->last_seq < 0) {
        return -1; /* no frame stepped: the robot was never told to move */
    }
    explore_motion_cmd_t cmd;
    frame_codec_stop(b->last_seq, b->last_utime, current_state(b), EXPLORE_MOTION_CMD_T_FRAME_OK,
                     &cmd);
    if (send_cmd(b, &cmd) != 0) {
        return -1;
    }
    b->stats.watchdog_stops++;
    return 0;
}

void lcm_bridge_format_stats(const lcm_bridge_t *b, char *buf, size_t size)
{
    const lcm_bridge_stats_t *st = &b->stats;
    (void)snprintf(buf, size,
                   "packets=%" PRIu64 " frames=%" PRIu64 " commands=%" PRIu64
                   " watchdog=%" PRIu64 " rejected=%" PRIu64 " core_rejected=%" PRIu64
                   " publish_errors=%" PRIu64,
                   b->intake.stats.packets, st->frames, st->commands, st->watchdog_stops,
                   b->intake.stats.rejected, st->core_rejected, st->publish_errors);
    intake_format_reasons(&b->intake, buf, size);
    /* what the core's frame rule saw (frame.h): refusals by kind, gaps, new sequences */
    const explorer_counters_t *c = explorer_counters(&b->explorer);
    const size_t used = strlen(buf);
    if (used < size) {
        (void)snprintf(buf + used, size - used,
                       " core_repeated=%" PRIu32 " core_out_of_sequence=%" PRIu32
                       " core_time_backwards=%" PRIu32 " seq_gaps=%" PRIu32 " frames_missed=%" PRIu32
                       " seq_resyncs=%" PRIu32 " obs_rejected=%" PRIu32 " obs_repeated=%" PRIu32,
                       c->frames_repeated, c->frames_out_of_sequence, c->frames_time_backwards,
                       c->seq_gaps, c->frames_missed, c->seq_resyncs, c->obs_rejected, c->obs_repeated);
    }
    /* what the steps cost in wall time: the core up to the command and after it, and all of a
     * sensor packet's handling */
    const size_t used2 = strlen(buf);
    if (used2 < size) {
        (void)snprintf(buf + used2, size - used2, " step_ns=%" PRIu64 " finish_ns=%" PRIu64 " handler_ns=%" PRIu64,
                       st->step_ns, st->finish_ns, st->handler_ns);
    }
}

void lcm_bridge_close(lcm_bridge_t *b)
{
    if (b->lcm != NULL) {
        if (b->ctl_sub != NULL) {
            (void)lcm_unsubscribe(b->lcm, b->ctl_sub);
            b->ctl_sub = NULL;
        }
        if (b->sub != NULL) {
            (void)lcm_unsubscribe(b->lcm, b->sub);
            b->sub = NULL;
        }
        lcm_destroy(b->lcm);
        b->lcm = NULL;
    }
}
