/*
 * app.c — the controller's application loop (app.h): the link session of explore/link.h around
 * the explorer, on the platform hooks of explore/port.h.
 *
 * Lockstep: every FRAME packet that arrives whole is answered by exactly one CMD — the core's
 * command when the explorer took the frame, a stop otherwise (LINK_STEP_REFUSED: the explorer
 * refused it, or no CONFIG has been accepted yet; LINK_STEP_BAD_FRAME: the payload did not
 * decode, seq 0) — so the computer never waits for an answer to a frame the controller
 * understood. A packet damaged on the line (COBS, CRC, length, version) is refused and counted by
 * the receiver (link_rx_stats_t, in every STATUS); its seq cannot be trusted, so it is not
 * answered.
 *
 * Telemetry before the command: a STATUS every status_every_frames frames stepped and whenever
 * the step changed the explorer's state, sent before the CMD of the frame that triggered it, so
 * the last word before DONE always reaches the computer with the command that ends the run
 * (docs/LINK.md; explore-firmware on the host sends its periodic telemetry after the command
 * instead, off its loop's critical path, which the link's one byte stream does not need).
 *
 * Cost: step_ticks measures explorer_step alone (port_clock_ticks just before and after), so the
 * instruction report counts the core, not the link.
 */
#include "explore/app.h"

#include <string.h>

#include "explore/port.h"
#include "explore/status.h"

/// Bytes fed to the receiver in one app_poll at most, so the HELLO and the watchdog are served
/// even while a stream of bytes keeps coming.
#define APP_POLL_MAX_BYTES (2u * LINK_MAX_WIRE)

app_def_t app_default_def(void)
{
    app_def_t d;
    memset(&d, 0, sizeof d);
    d.watchdog_ms = 2000u;
    d.status_every_frames = 10u;
    d.cpu = LINK_CPU_HOST;
    d.snapshot_every_frames = 300u;
    return d;
}

/* ---- sending ----------------------------------------------------------------------------- */

static void app_send(app_t *a, uint8_t type, size_t length)
{
    EXPLORE_ASSERT(length <= LINK_MAX_PAYLOAD);
    const size_t n =
        link_packet_encode(type, a->tx_seq, a->payload, (uint16_t)length, a->wire, sizeof a->wire);
    EXPLORE_ASSERT(n > 0u); /* LINK_MAX_WIRE always suffices */
    a->tx_seq++;
    if (port_link_write(a->wire, n) != 0) {
        port_fault(PORT_FAULT_NONE, "link closed");
    }
}

/* A TEXT: the concatenation of up to three pieces (NULL: none), no terminating NUL or newline. */
static void app_send_text(app_t *a, const char *s1, const char *s2, const char *s3)
{
    const char *parts[3] = {s1, s2, s3};
    size_t n = 0;
    for (size_t p = 0; p < 3u; ++p) {
        for (const char *c = parts[p]; c != NULL && *c != '\0' && n < LINK_MAX_PAYLOAD; ++c) {
            a->payload[n++] = (uint8_t)*c;
        }
    }
    a->stats.texts++;
    app_send(a, LINK_TYPE_TEXT, n);
}

/* `value` in decimal into `buf` (at least 11 bytes); returns buf. */
static const char *app_decimal(uint32_t value, char *buf)
{
    char tmp[11];
    size_t n = 0;
    do {
        tmp[n++] = (char)('0' + (value % 10u));
        value /= 10u;
    } while (value != 0u && n < sizeof tmp);
    for (size_t k = 0; k < n; ++k) {
        buf[k] = tmp[n - 1u - k];
    }
    buf[n] = '\0';
    return buf;
}

static void app_send_hello(app_t *a)
{
    link_hello_t h;
    memset(&h, 0, sizeof h);
    h.version = (uint8_t)LINK_VERSION;
    h.cpu = a->def.cpu;
    h.clock_hz = port_clock_hz();
    h.state_bytes = (uint32_t)sizeof(explorer_t);
    h.watchdog_ms = a->def.watchdog_ms;
    const size_t n = link_hello_put(&h, a->payload, sizeof a->payload);
    EXPLORE_ASSERT(n > 0u);
    a->stats.hellos++;
    app_send(a, LINK_TYPE_HELLO, n);
}

static void app_send_status(app_t *a)
{
    EXPLORE_ASSERT(a->configured);
    link_status_t *st = &a->status;
    memset(st, 0, sizeof *st);
    link_status_from_explorer(&a->explorer, st);
    st->utime = a->stepped_utime;
    st->seq = a->stepped_seq;
    st->mode = (uint8_t)a->explorer_def.mode;
    st->search_target = a->explorer_def.mode == EXPLORER_MODE_SEARCH
                            ? (int32_t)a->explorer_def.search_target
                            : -1;
    st->controller = a->link;
    st->controller.rx = a->rx.stats;
    const size_t n = link_status_put(st, a->payload, sizeof a->payload);
    EXPLORE_ASSERT(n > 0u); /* a status of the core's capacities fits LINK_MAX_PAYLOAD */
    a->frames_since_status = 0;
    a->stats.statuses++;
    app_send(a, LINK_TYPE_STATUS, n);
}

static void app_send_cmd(app_t *a, const motion_cmd_t *m, int64_t utime, link_step_result_t result,
                         uint32_t step_ticks, uint32_t work)
{
    link_cmd_t c;
    memset(&c, 0, sizeof c);
    c.cmd = *m;
    c.utime = utime;
    c.result = (uint8_t)result;
    c.step_ticks = step_ticks;
    c.work = work;
    const size_t n = link_cmd_put(&c, a->payload, sizeof a->payload);
    EXPLORE_ASSERT(n > 0u);
    a->link.commands_out++;
    app_send(a, LINK_TYPE_CMD, n);
}

static uint8_t app_state(const app_t *a)
{
    return (uint8_t)(a->configured ? explorer_state(&a->explorer) : EXPLORER_STATE_IDLE);
}

/* A stop (v = ω = 0) for frame `seq`, in the explorer's present state. */
static void app_send_stop(app_t *a, uint32_t seq, int64_t utime, link_step_result_t result)
{
    motion_cmd_t stop;
    memset(&stop, 0, sizeof stop);
    stop.seq = seq;
    stop.state = app_state(a);
    app_send_cmd(a, &stop, utime, result, 0u, 0u);
}

/* ---- receiving --------------------------------------------------------------------------- */

static void app_resume(app_t *a, const explorer_def_t *d);

static void app_on_config(app_t *a)
{
    explorer_def_t d;
    char num[11];
    if (link_config_get(a->packet.payload, a->packet.length, &d) != LINK_OK) {
        a->stats.configs_refused++;
        app_send_text(a, "CONFIG refused: a payload of ", app_decimal(a->packet.length, num),
                      " bytes is not an explorer_def_t; waiting for another CONFIG");
        return;
    }
    /* explorer_init leaves the explorer unusable when it refuses: a refused CONFIG ends the
     * session that ran before it, and the controller waits for another (HELLO again). */
    const bool was_configured = a->configured;
    const explore_status_t st = explorer_init(&a->explorer, &d);
    if (st != EXPLORE_OK) {
        a->configured = false;
        a->have_frame = false;
        a->stats.configs_refused++;
        if (was_configured) {
            a->hello_due = port_clock_ticks();
        }
        app_send_text(a, "CONFIG refused: explorer_init answered ", explore_status_name(st),
                      " (a field outside its range, see explorer.h); waiting for another CONFIG");
        return;
    }
    a->configured = true;
    a->explorer_def = d;
    a->have_frame = false;
    a->stepped_seq = -1;
    a->stepped_utime = 0;
    a->frames_since_snapshot = 0;
    a->stats.configs_accepted++;
    app_resume(a, &d);
    app_send_status(a);
}

/* ---- the snapshot store ------------------------------------------------------------------ */

/* The explorer into the platform's store, in the layout of explorer_snapshot_save: header, state,
 * CRC-32 of both (written in that order: a reset part way leaves a CRC that does not match, and
 * the snapshot is then refused whole at the next CONFIG). */
static void app_store_snapshot(app_t *a)
{
    uint32_t cap = 0;
    if (port_snapshot_area(&cap) == NULL || cap < EXPLORER_SNAPSHOT_BYTES) {
        return; /* the platform keeps none */
    }
    uint8_t head[EXPLORER_SNAPSHOT_HEADER_BYTES];
    explorer_snapshot_header(&a->explorer, head);
    const uint8_t *state = (const uint8_t *)&a->explorer;
    const uint32_t crc = explorer_crc32(explorer_crc32(0u, head, sizeof head), state, (uint32_t)sizeof a->explorer);
    const uint8_t tail[4] = {(uint8_t)crc, (uint8_t)(crc >> 8), (uint8_t)(crc >> 16), (uint8_t)(crc >> 24)};
    if (port_snapshot_write(0u, head, sizeof head) != 0 ||
        port_snapshot_write(sizeof head, state, (uint32_t)sizeof a->explorer) != 0 ||
        port_snapshot_write(sizeof head + (uint32_t)sizeof a->explorer, tail, sizeof tail) != 0) {
        a->stats.snapshot_failures++;
        return;
    }
    a->stats.snapshots++;
    char num[24];
    app_send_text(a, "snapshot at frame ", app_decimal(explorer_counters(&a->explorer)->frames, num), "");
}

/* At a CONFIG: go on from the stored snapshot when there is one, checked whole first (another
 * version, layout or settings, a corrupt or cut-off one is refused and said so, and the explorer
 * starts afresh). */
static void app_resume(app_t *a, const explorer_def_t *d)
{
    uint32_t cap = 0;
    const uint8_t *area = port_snapshot_area(&cap);
    if (area == NULL || cap < EXPLORER_SNAPSHOT_BYTES || area[0] != 'E' || area[1] != 'X' || area[2] != 'S' ||
        area[3] != 'N') {
        return; /* nothing stored */
    }
    explorer_snapshot_error_t why = EXPLORER_SNAPSHOT_OK;
    if (explorer_snapshot_load(&a->explorer, d, area, EXPLORER_SNAPSHOT_BYTES, &why) != EXPLORE_OK) {
        app_send_text(a, "the stored snapshot was refused (", explorer_snapshot_error_name(why),
                      "): starting afresh");
        return;
    }
    a->stats.resumes++;
    char num[24];
    app_send_text(a, "resumed from the stored snapshot of frame ",
                  app_decimal(explorer_counters(&a->explorer)->frames, num), "");
}

static void app_arm_watchdog(app_t *a, uint32_t seq, int64_t utime)
{
    a->have_frame = true;
    a->last_frame_seq = seq;
    a->last_frame_utime = utime;
    a->watchdog_due = port_clock_ticks() + a->watchdog_ticks;
}

static void app_on_frame(app_t *a)
{
    if (link_frame_get(a->packet.payload, a->packet.length, &a->frame) != LINK_OK) {
        a->link.bad_frames++;
        app_send_stop(a, 0u, 0, LINK_STEP_BAD_FRAME);
        return;
    }
    a->link.frames_in++;
    const sensor_frame_t *f = &a->frame;
    if (!a->configured) {
        a->stats.frames_unconfigured++;
        app_send_stop(a, f->seq, f->utime, LINK_STEP_REFUSED);
        return;
    }

    motion_cmd_t out;
    const explorer_state_t before = explorer_state(&a->explorer);
    const uint64_t t0 = port_clock_ticks();
    const explore_status_t st = explorer_step(&a->explorer, f, &out);
    const uint64_t t1 = port_clock_ticks();
    EXPLORE_ASSERT(st == EXPLORE_OK || st == EXPLORE_ERR_BAD_INPUT);
    const uint64_t spent = t1 - t0;
    const uint32_t ticks = spent > (uint64_t)UINT32_MAX ? UINT32_MAX : (uint32_t)spent;

    link_step_result_t result = LINK_STEP_REFUSED;
    if (st == EXPLORE_OK) {
        result = LINK_STEP_OK;
        a->stepped_seq = (int64_t)f->seq;
        a->stepped_utime = f->utime;
        a->frames_since_status++;
    }
    if ((a->def.status_every_frames != 0u &&
         a->frames_since_status >= a->def.status_every_frames) ||
        explorer_state(&a->explorer) != before) {
        app_send_status(a);
    }
    app_send_cmd(a, &out, f->utime, result, ticks, explorer_step_work(&a->explorer));
    app_arm_watchdog(a, f->seq, f->utime);
    if (st == EXPLORE_OK && a->def.snapshot_every_frames != 0u &&
        ++a->frames_since_snapshot >= a->def.snapshot_every_frames) {
        a->frames_since_snapshot = 0;
        app_store_snapshot(a);
    }
}

/* An operator's command: to the core, answered by a STATUS at once. */
static void app_on_control(app_t *a)
{
    link_control_t c;
    if (link_control_get(a->packet.payload, a->packet.length, &c) != LINK_OK) {
        a->stats.controls_refused++;
        app_send_text(a, "refused a ", "CONTROL", " packet: its payload is not 9 bytes of seq, cmd and arg");
        return;
    }
    if (!a->configured) {
        a->stats.controls_refused++;
        app_send_text(a, "refused a ", "CONTROL", " packet: no CONFIG accepted yet");
        return;
    }
    explorer_control_result_t r = EXPLORER_CTL_NONE;
    (void)explorer_control(&a->explorer, c.seq, c.cmd, c.arg, &r);
    a->stats.controls++;
    app_send_status(a);
}

static const char *app_type_name(uint8_t type)
{
    switch (type) {
    case LINK_TYPE_CMD: return "CMD";
    case LINK_TYPE_STATUS: return "STATUS";
    case LINK_TYPE_HELLO: return "HELLO";
    case LINK_TYPE_TEXT: return "TEXT";
    default: return "unknown";
    }
}

static void app_on_packet(app_t *a)
{
    switch (a->packet.type) {
    case LINK_TYPE_FRAME:
        app_on_frame(a);
        break;
    case LINK_TYPE_CONFIG:
        app_on_config(a);
        break;
    case LINK_TYPE_CONTROL:
        app_on_control(a);
        break;
    default:
        a->stats.unexpected++;
        app_send_text(a, "refused a ", app_type_name(a->packet.type),
                      " packet: the controller takes FRAME, CONFIG and CONTROL only");
        break;
    }
}

/* ---- the loop ---------------------------------------------------------------------------- */

/* The application app_init started last: where app_fault_notice sends. */
static app_t *app_active;

void app_fault_notice(const char *line)
{
    static bool reporting;
    app_t *a = app_active;
    if (a == NULL || reporting) {
        return;
    }
    reporting = true;
    size_t n = 0;
    for (const char *c = line; c != NULL && *c != '\0' && n < LINK_MAX_PAYLOAD; ++c) {
        a->payload[n++] = (uint8_t)*c;
    }
    const size_t w = link_packet_encode((uint8_t)LINK_TYPE_TEXT, a->tx_seq, a->payload,
                                        (uint16_t)n, a->wire, sizeof a->wire);
    a->tx_seq++;
    a->stats.texts++;
    const uint8_t boundary = 0x00;
    (void)port_link_write(&boundary, 1u);
    if (w > 0u) {
        (void)port_link_write(a->wire, w);
    }
}

void app_init(app_t *a, const app_def_t *d)
{
    EXPLORE_ASSERT(a != NULL && d != NULL);
    EXPLORE_ASSERT(d == NULL || d->cpu == LINK_CPU_HOST || d->cpu == LINK_CPU_CORTEX_M4F ||
                   d->cpu == LINK_CPU_CORTEX_M3);
    EXPLORE_ASSERT(d == NULL || d->watchdog_ms <= APP_WATCHDOG_MS_MAX);
    if (a == NULL || d == NULL) {
        return; /* without assertions: nothing to start */
    }
    memset(a, 0, sizeof *a);
    a->def = *d;
    link_rx_init(&a->rx);
    a->hz = port_clock_hz();
    EXPLORE_ASSERT(a->hz > 0u);
    a->watchdog_ticks = (uint64_t)d->watchdog_ms * a->hz / 1000u;
    if (d->watchdog_ms != 0u && a->watchdog_ticks == 0u) {
        a->watchdog_ticks = 1u;
    }
    a->stepped_seq = -1;
    app_active = a;
    app_send_hello(a);
    a->hello_due = port_clock_ticks() + a->hz * APP_HELLO_EVERY_MS / 1000u;
}

void app_poll(app_t *a)
{
    uint32_t fed = 0;
    while (fed < APP_POLL_MAX_BYTES) {
        const int n = port_link_read(a->chunk, sizeof a->chunk);
        if (n < 0) {
            port_fault(PORT_FAULT_NONE, "link closed");
        }
        if (n == 0) {
            break;
        }
        for (int k = 0; k < n; ++k) {
            if (link_rx_byte(&a->rx, a->chunk[k], &a->packet) == (int)LINK_OK) {
                app_on_packet(a);
            }
        }
        fed += (uint32_t)n;
    }

    const uint64_t now = port_clock_ticks();
    if (!a->configured && now >= a->hello_due) {
        app_send_hello(a);
        a->hello_due = now + a->hz * APP_HELLO_EVERY_MS / 1000u;
    }
    if (a->configured && a->have_frame && a->watchdog_ticks != 0u && now >= a->watchdog_due) {
        a->link.watchdog_stops++;
        app_send_stop(a, a->last_frame_seq, a->last_frame_utime, LINK_STEP_WATCHDOG);
        /* One stop per period; after a stall longer than a period, the next one period on. */
        a->watchdog_due += a->watchdog_ticks;
        if (a->watchdog_due <= now) {
            a->watchdog_due = now + a->watchdog_ticks;
        }
    }
}

void app_run(const app_def_t *d)
{
    static app_t app; /* the one application, the explorer inside: static, never allocated */
    if (port_init() != 0) {
        port_fault(PORT_FAULT_PLATFORM, "port_init failed: the platform could not be set up");
    }
    app_init(&app, d);
    for (;;) {
        app_poll(&app);
    }
}
