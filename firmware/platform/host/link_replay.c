/*
 * link_replay.c — a recorded run for explore-link --replay (see link_replay.h): two passes over
 * the LCM log, one for the commands (kept), one for the frames (streamed, in log order).
 */
#define _POSIX_C_SOURCE 200809L

#include "link_replay.h"

#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef char link_replay_check_size[(LINK_REPLAY_CMD_BYTES ==
                                     8 + 8 + 8 + 8 + 8 + 1 + 1 + 1 + 4) ? 1 : -1];

static bool is_channel(const lcm_eventlog_event_t *ev, const char *channel)
{
    return ev->channellen >= 0 && strlen(channel) == (size_t)ev->channellen &&
           memcmp(ev->channel, channel, (size_t)ev->channellen) == 0;
}

static int by_seq_then_order(const void *a, const void *b)
{
    const link_replay_cmd_t *x = a;
    const link_replay_cmd_t *y = b;
    if (x->seq != y->seq) {
        return x->seq < y->seq ? -1 : 1;
    }
    return x->order < y->order ? -1 : (x->order > y->order ? 1 : 0);
}

int link_replay_open(const char *program, const char *path, const char *sensor_channel,
                     const char *cmd_channel, link_replay_t *r)
{
    memset(r, 0, sizeof *r);
    r->sensor_channel = sensor_channel;
    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    if (log == NULL) {
        fprintf(stderr, "%s: --replay: cannot open the log %s\n", program, path);
        return -1;
    }
    size_t cap = 0;
    uint64_t order = 0;
    lcm_eventlog_event_t *ev;
    while ((ev = lcm_eventlog_read_next_event(log)) != NULL) {
        if (is_channel(ev, sensor_channel)) {
            r->frames++;
        } else if (is_channel(ev, cmd_channel)) {
            explore_motion_cmd_t cmd;
            if (ev->datalen != LINK_REPLAY_CMD_BYTES ||
                explore_motion_cmd_t_decode(ev->data, 0, ev->datalen, &cmd) < 0) {
                r->undecodable_cmds++;
            } else {
                if (r->count == cap) {
                    size_t grown = cap == 0 ? 4096 : cap * 2;
                    link_replay_cmd_t *p = realloc(r->cmds, grown * sizeof *p);
                    if (p == NULL) {
                        fprintf(stderr, "%s: --replay: out of memory reading %s\n", program, path);
                        lcm_eventlog_free_event(ev);
                        lcm_eventlog_destroy(log);
                        link_replay_close(r);
                        return -1;
                    }
                    r->cmds = p;
                    cap = grown;
                }
                link_replay_cmd_t *c = &r->cmds[r->count++];
                c->seq = cmd.seq;
                c->order = order++;
                memcpy(c->bytes, ev->data, LINK_REPLAY_CMD_BYTES);
            }
        }
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    if (r->frames == 0) {
        fprintf(stderr, "%s: --replay: %s holds no frame on %s (an LCM log of a run?)\n", program,
                path, sensor_channel);
        link_replay_close(r);
        return -1;
    }
    /* Sorted by seq, the first recorded first; then one entry per seq. */
    if (r->count > 0) {
        qsort(r->cmds, r->count, sizeof r->cmds[0], by_seq_then_order);
        size_t kept = 1;
        for (size_t k = 1; k < r->count; ++k) {
            if (r->cmds[k].seq != r->cmds[kept - 1].seq) {
                r->cmds[kept++] = r->cmds[k];
            }
        }
        r->count = kept;
    }
    r->log = lcm_eventlog_create(path, "r");
    if (r->log == NULL) {
        fprintf(stderr, "%s: --replay: cannot open the log %s again\n", program, path);
        link_replay_close(r);
        return -1;
    }
    return 0;
}

lcm_eventlog_event_t *link_replay_next_frame(link_replay_t *r)
{
    lcm_eventlog_event_t *ev;
    while (r->log != NULL && (ev = lcm_eventlog_read_next_event(r->log)) != NULL) {
        if (is_channel(ev, r->sensor_channel)) {
            return ev;
        }
        lcm_eventlog_free_event(ev);
    }
    return NULL;
}

const link_replay_cmd_t *link_replay_find(const link_replay_t *r, int64_t seq)
{
    size_t lo = 0;
    size_t hi = r->count;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (r->cmds[mid].seq < seq) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    return (lo < r->count && r->cmds[lo].seq == seq) ? &r->cmds[lo] : NULL;
}

static bool same_double(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0; /* NOLINT(bugprone-suspicious-memory-comparison): bit for bit (-0, NaN) on purpose */
}

bool link_replay_compare(const uint8_t recorded[LINK_REPLAY_CMD_BYTES],
                         const explore_motion_cmd_t *got, link_replay_diff_t *d)
{
    uint8_t bytes[LINK_REPLAY_CMD_BYTES + 8];
    int n = explore_motion_cmd_t_encode(bytes, 0, (int)sizeof bytes, got);
    if (n == LINK_REPLAY_CMD_BYTES && memcmp(bytes, recorded, LINK_REPLAY_CMD_BYTES) == 0) {
        return true;
    }
    memset(d, 0, sizeof *d);
    explore_motion_cmd_t rec;
    if (explore_motion_cmd_t_decode(recorded, 0, LINK_REPLAY_CMD_BYTES, &rec) < 0) {
        d->field = "decode";
        (void)snprintf(d->recorded, sizeof d->recorded, "no motion_cmd_t");
        (void)snprintf(d->replayed, sizeof d->replayed, "%d bytes", n);
        return false;
    }
#define DIFF_INT(name, fmt, cast)                                                   \
    if (rec.name != got->name) {                                                    \
        d->field = #name;                                                           \
        (void)snprintf(d->recorded, sizeof d->recorded, fmt, (cast)rec.name);       \
        (void)snprintf(d->replayed, sizeof d->replayed, fmt, (cast)got->name);      \
        return false;                                                               \
    }
#define DIFF_DOUBLE(name)                                                           \
    if (!same_double(rec.name, got->name)) {                                        \
        d->field = #name;                                                           \
        (void)snprintf(d->recorded, sizeof d->recorded, "%.17g", rec.name);         \
        (void)snprintf(d->replayed, sizeof d->replayed, "%.17g", got->name);        \
        return false;                                                               \
    }
    DIFF_INT(seq, "%" PRId64, int64_t)
    DIFF_INT(utime, "%" PRId64, int64_t)
    DIFF_DOUBLE(v_m_s)
    DIFF_DOUBLE(omega_rad_s)
    DIFF_INT(state, "%d", int)
    DIFF_INT(frame_status, "%d", int)
    DIFF_INT(reject_reason, "%d", int)
    DIFF_INT(packets_rejected, "%" PRId32, int32_t)
#undef DIFF_INT
#undef DIFF_DOUBLE
    d->field = "bytes"; /* equal fields, other bytes: not from this message's encoder */
    (void)snprintf(d->recorded, sizeof d->recorded, "(recorded encoding)");
    (void)snprintf(d->replayed, sizeof d->replayed, "(%d bytes)", n);
    return false;
}

void link_replay_close(link_replay_t *r)
{
    free(r->cmds);
    r->cmds = NULL;
    r->count = 0;
    if (r->log != NULL) {
        lcm_eventlog_destroy(r->log);
        r->log = NULL;
    }
}
