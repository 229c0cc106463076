/*
 * make_corpus.c — fuzz_make_corpus: the seed corpus of the fuzz targets from a recorded run.
 *
 *     fuzz_make_corpus RUN/log.lcm OUT_DIR
 *
 * reads the run's log (lcm eventlog) and writes, under OUT_DIR, one directory per target with a
 * few dozen small files each:
 *   lcm_sensor_frame/  EXPLORE_SENSOR packets after their fingerprint, spread over the run, and
 *                      those with the most observations
 *   lcm_messages/      EXPLORE_CMD and EXPLORE_STATUS packets, each behind its decoder's byte
 *   explorer_step/     windows of the run's frames in the core's units (frame_stream.h), most in
 *                      explore mode, some in search mode (for a landmark the window sees), in
 *                      hold mode and with the twin check
 *   link_payload/      link payloads behind their type byte: FRAMEs of the run's frames, CMDs
 *                      and STATUSes of an explorer stepped through them, HELLO, CONFIG, TEXT
 *   link_rx/           link byte streams (fuzz_link_rx's chunks): a CONFIG and a run of FRAMEs,
 *                      with CMDs and STATUSes, noise between packets, a seq gap
 * The same log gives the same files. tools/fuzz --make-corpus runs it (and adds the worlds).
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <lcm/eventlog.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "explore/explorer.h"
#include "explore/link.h"
#include "explore_channels.h"
#include "explore_sensor_frame_t.h"
#include "frame_codec.h"
#include "frame_stream.h"

void explore_assert_fail(const char *file, int line, const char *expr)
{
    fprintf(stderr, "fuzz_make_corpus: core assertion failed at %s:%d: %s\n", file, line, expr);
    abort();
}

/* One recorded packet. */
typedef struct packet {
    uint8_t *data;
    size_t size;
} packet_t;

typedef struct packets {
    packet_t *p;
    size_t n, cap;
} packets_t;

static void push(packets_t *l, const void *data, size_t size)
{
    if (l->n == l->cap) {
        l->cap = l->cap != 0u ? 2u * l->cap : 1024u;
        l->p = realloc(l->p, l->cap * sizeof *l->p);
        if (l->p == NULL) {
            fprintf(stderr, "fuzz_make_corpus: out of memory\n");
            exit(1);
        }
    }
    packet_t *q = &l->p[l->n++];
    q->data = malloc(size != 0u ? size : 1u);
    if (q->data == NULL) {
        fprintf(stderr, "fuzz_make_corpus: out of memory\n");
        exit(1);
    }
    memcpy(q->data, data, size);
    q->size = size;
}

static const char *g_out;

static void make_dir(const char *path)
{
    if (mkdir(path, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "fuzz_make_corpus: cannot create %s: %s\n", path, strerror(errno));
        exit(1);
    }
}

/* Write OUT_DIR/target/name from `n` bytes, or two pieces (a prefix byte and the rest). */
static void write_file(const char *target, const char *name, const uint8_t *prefix, size_t np,
                       const uint8_t *data, size_t n)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", g_out, target);
    make_dir(path);
    snprintf(path, sizeof path, "%s/%s/%s", g_out, target, name);
    FILE *f = fopen(path, "wb");
    if (f == NULL || (np > 0u && fwrite(prefix, 1, np, f) != np) || (n > 0u && fwrite(data, 1, n, f) != n) ||
        fclose(f) != 0) {
        fprintf(stderr, "fuzz_make_corpus: cannot write %s\n", path);
        exit(1);
    }
}

/* ---- the run's frames in core units ------------------------------------------------------- */

static sensor_frame_t *g_frames;
static size_t g_frame_count;

static void convert_frames(const packets_t *sensor)
{
    g_frames = calloc(sensor->n != 0u ? sensor->n : 1u, sizeof *g_frames);
    if (g_frames == NULL) {
        fprintf(stderr, "fuzz_make_corpus: out of memory\n");
        exit(1);
    }
    for (size_t i = 0; i < sensor->n; ++i) {
        explore_sensor_frame_t w;
        if (explore_sensor_frame_t_decode(sensor->p[i].data, 0, (int)sensor->p[i].size, &w) < 0) {
            continue;
        }
        if (frame_codec_to_core(&w, &g_frames[g_frame_count]) == FRAME_CODEC_OK) {
            g_frame_count++;
        }
    }
}

/* ---- per target ---------------------------------------------------------------------------- */

static void sensor_corpus(const packets_t *sensor)
{
    char name[64];
    const size_t spread = 24;
    for (size_t k = 0; k < spread && sensor->n > 0u; ++k) {
        const packet_t *p = &sensor->p[k * sensor->n / spread];
        snprintf(name, sizeof name, "run-%02zu", k);
        write_file("lcm_sensor_frame", name, NULL, 0, p->data + 8, p->size - 8u);
    }
    /* the frames with the most observations */
    size_t best[4] = {0, 0, 0, 0};
    for (size_t i = 0; i < g_frame_count && i < sensor->n; ++i) {
        for (size_t k = 0; k < 4; ++k) {
            if (g_frames[i].obs_count > g_frames[best[k]].obs_count) {
                memmove(&best[k + 1], &best[k], (3 - k) * sizeof best[0]);
                best[k] = i;
                break;
            }
        }
    }
    for (size_t k = 0; k < 4; ++k) {
        const packet_t *p = &sensor->p[best[k]];
        snprintf(name, sizeof name, "many-obs-%zu", k);
        write_file("lcm_sensor_frame", name, NULL, 0, p->data + 8, p->size - 8u);
    }
}

static void messages_corpus(const packets_t *cmd, const packets_t *status)
{
    char name[64];
    for (size_t k = 0; k < 8 && cmd->n > 0u; ++k) {
        const packet_t *p = &cmd->p[k * cmd->n / 8u];
        const uint8_t which = (uint8_t)(k % 2u); /* C, C++ */
        snprintf(name, sizeof name, "cmd-%zu", k);
        write_file("lcm_messages", name, &which, 1, p->data + 8, p->size - 8u);
    }
    for (size_t k = 0; k < 8 && status->n > 0u; ++k) {
        const packet_t *p = &status->p[k * status->n / 8u];
        const uint8_t which = (uint8_t)(2u + k % 2u); /* C++, C */
        snprintf(name, sizeof name, "status-%zu", k);
        write_file("lcm_messages", name, &which, 1, p->data + 8, p->size - 8u);
    }
}

static uint8_t g_buf[1u << 20];

static void step_corpus(void)
{
    const size_t windows = 16, frames = 60;
    char name[64];
    for (size_t k = 0; k < windows && g_frame_count > frames; ++k) {
        const size_t start = k == 0u ? 0u : k * (g_frame_count - frames) / (windows - 1u);
        frame_stream_header_t h;
        memset(&h, 0, sizeof h);
        h.mode = (uint8_t)EXPLORER_MODE_EXPLORE;
        if (k == 5u || k == 11u) {
            /* search for a landmark the window sees */
            h.mode = (uint8_t)EXPLORER_MODE_SEARCH;
            for (size_t i = start; i < start + frames; ++i) {
                if (g_frames[i].obs_count > 0u) {
                    h.search_target = g_frames[i].obs[0].id;
                    break;
                }
            }
        } else if (k == 8u) {
            h.mode = (uint8_t)EXPLORER_MODE_HOLD;
        }
        if (k % 5u == 2u) {
            h.options = FRAME_STREAM_OPT_TWIN;
        }
        if (k % 2u == 1u) {
            h.options |= FRAME_STREAM_OPT_WIRE; /* the run's frames are within it anyway */
        }
        size_t n = frame_stream_put_header(&h, g_buf);
        const explorer_def_t def = frame_stream_def(&h);
        frame_stream_t s = frame_stream_start(&def);
        for (size_t i = start; i < start + frames; ++i) {
            n += frame_stream_put_frame(&s, &g_frames[i], g_buf + n);
        }
        snprintf(name, sizeof name, "window-%02zu", k);
        write_file("explorer_step", name, NULL, 0, g_buf, n);
    }
}

static void put_payload(const char *name, uint8_t type, const uint8_t *p, size_t n)
{
    write_file("link_payload", name, &type, 1, p, n);
}

/* One packet of a link_rx stream: op 1, its length, type | seq | payload. */
static size_t rx_packet(uint8_t *out, uint8_t type, uint32_t seq, const uint8_t *payload, size_t n)
{
    const size_t len = 5u + n;
    out[0] = 1u;
    out[1] = (uint8_t)len;
    out[2] = (uint8_t)(len >> 8);
    out[3] = type;
    for (int k = 0; k < 4; ++k) {
        out[4 + k] = (uint8_t)(seq >> (8 * k));
    }
    memcpy(out + 8, payload, n);
    return 3u + len;
}

static explorer_t g_ex;

static void link_corpus(void)
{
    static uint8_t p[LINK_MAX_PAYLOAD];
    char name[64];
    size_t n;

    /* CONFIG, HELLO, TEXT */
    explorer_def_t def = explorer_default_def();
    n = link_config_put(&def, p, sizeof p);
    put_payload("config-default", LINK_TYPE_CONFIG, p, n);
    def.mode = EXPLORER_MODE_SEARCH;
    def.search_target = 7;
    n = link_config_put(&def, p, sizeof p);
    put_payload("config-search", LINK_TYPE_CONFIG, p, n);
    def = explorer_default_def();
    def.mode = EXPLORER_MODE_HOLD;
    def.cruise_mm_s = 50;
    n = link_config_put(&def, p, sizeof p);
    put_payload("config-hold-slow", LINK_TYPE_CONFIG, p, n);
    const link_hello_t hellos[2] = {{LINK_VERSION, LINK_CPU_HOST, 1000000000u, (uint32_t)sizeof(explorer_t), 2000u},
                                    {LINK_VERSION, LINK_CPU_CORTEX_M4F, 25000000u, (uint32_t)sizeof(explorer_t), 0u}};
    for (size_t k = 0; k < 2; ++k) {
        n = link_hello_put(&hellos[k], p, sizeof p);
        snprintf(name, sizeof name, "hello-%zu", k);
        put_payload(name, LINK_TYPE_HELLO, p, n);
    }
    static const char text[] = "explore-controller: CONFIG refused: explorer_init: EXPLORE_ERR_ARG";
    put_payload("text", LINK_TYPE_TEXT, (const uint8_t *)text, sizeof text - 1u);

    /* FRAMEs of the run; CMDs and STATUSes of an explorer stepped through it */
    const explorer_def_t d = explorer_default_def();
    if (explorer_init(&g_ex, &d) != EXPLORE_OK) {
        fprintf(stderr, "fuzz_make_corpus: explorer_init refused the default definition\n");
        exit(1);
    }
    const size_t picks = 8;
    size_t next_pick = 0;
    link_status_t st;
    for (size_t i = 0; i < g_frame_count && next_pick < picks; ++i) {
        link_cmd_t c;
        memset(&c, 0, sizeof c);
        const explore_status_t rc = explorer_step(&g_ex, &g_frames[i], &c.cmd);
        if (i != next_pick * g_frame_count / picks) {
            continue;
        }
        n = link_frame_put(&g_frames[i], p, sizeof p);
        snprintf(name, sizeof name, "frame-%zu", next_pick);
        put_payload(name, LINK_TYPE_FRAME, p, n);
        c.utime = g_frames[i].utime;
        c.result = rc == EXPLORE_OK ? LINK_STEP_OK : LINK_STEP_REFUSED;
        c.step_ticks = 4000u + (uint32_t)i;
        c.work = explorer_step_work(&g_ex);
        n = link_cmd_put(&c, p, sizeof p);
        snprintf(name, sizeof name, "cmd-%zu", next_pick);
        put_payload(name, LINK_TYPE_CMD, p, n);
        memset(&st, 0, sizeof st);
        link_status_from_explorer(&g_ex, &st);
        st.utime = g_frames[i].utime;
        st.seq = g_frames[i].seq;
        st.mode = (uint8_t)d.mode;
        st.search_target = -1;
        st.controller.frames_in = (uint32_t)i + 1u;
        st.controller.commands_out = (uint32_t)i + 1u;
        st.controller.rx.packets = (uint32_t)i + 2u;
        n = link_status_put(&st, p, sizeof p);
        snprintf(name, sizeof name, "status-%zu", next_pick);
        put_payload(name, LINK_TYPE_STATUS, p, n);
        next_pick++;
    }

    /* byte streams for the receiver: a session's start, from several points of the run */
    for (size_t k = 0; k < 8 && g_frame_count > 16u; ++k) {
        size_t len = 0;
        uint32_t down = 0, up = 0; /* seq of each direction */
        n = link_config_put(&d, p, sizeof p);
        len += rx_packet(g_buf + len, LINK_TYPE_CONFIG, down++, p, n);
        n = link_hello_put(&hellos[0], p, sizeof p);
        len += rx_packet(g_buf + len, LINK_TYPE_HELLO, up++, p, n);
        const size_t start = k * (g_frame_count - 16u) / 8u;
        for (size_t i = start; i < start + 6u; ++i) {
            n = link_frame_put(&g_frames[i], p, sizeof p);
            len += rx_packet(g_buf + len, LINK_TYPE_FRAME, down++, p, n);
            if (k % 2u == 1u) {
                link_cmd_t c;
                memset(&c, 0, sizeof c);
                c.cmd.seq = g_frames[i].seq;
                c.utime = g_frames[i].utime;
                n = link_cmd_put(&c, p, sizeof p);
                len += rx_packet(g_buf + len, LINK_TYPE_CMD, up++, p, n);
            }
            if (k == 2u && i == start + 2u) {
                /* noise between packets: a raw chunk ending in a zero */
                static const uint8_t noise[] = {0x55, 0x13, 0x37, 0xFF, 0x02, 0x00};
                g_buf[len++] = 0u; /* op 0: raw bytes */
                g_buf[len++] = (uint8_t)sizeof noise;
                g_buf[len++] = 0u;
                memcpy(g_buf + len, noise, sizeof noise);
                len += sizeof noise;
            }
            if (k == 4u && i == start + 3u) {
                down += 5u; /* a gap of five lost packets */
            }
        }
        if (k % 4u == 3u) {
            n = link_status_put(&st, p, sizeof p);
            len += rx_packet(g_buf + len, LINK_TYPE_STATUS, up++, p, n);
        }
        snprintf(name, sizeof name, "session-%zu", k);
        write_file("link_rx", name, NULL, 0, g_buf, len);
    }
}

int main(int argc, char **argv)
{
    if (argc != 3 || strcmp(argv[1], "--help") == 0) {
        fprintf(stderr, "usage: fuzz_make_corpus RUN/log.lcm OUT_DIR\n"
                        "writes the seed corpus of every fuzz target from a recorded run\n");
        return argc == 2 ? 0 : 2;
    }
    lcm_eventlog_t *log = lcm_eventlog_create(argv[1], "r");
    if (log == NULL) {
        fprintf(stderr, "fuzz_make_corpus: cannot read %s\n", argv[1]);
        return 1;
    }
    g_out = argv[2];
    make_dir(g_out);
    packets_t sensor = {0}, cmd = {0}, status = {0};
    for (lcm_eventlog_event_t *ev; (ev = lcm_eventlog_read_next_event(log)) != NULL; lcm_eventlog_free_event(ev)) {
        if (ev->datalen < 8) {
            continue;
        }
        packets_t *l = strcmp(ev->channel, EXPLORE_CHANNEL_SENSOR) == 0   ? &sensor
                       : strcmp(ev->channel, EXPLORE_CHANNEL_CMD) == 0    ? &cmd
                       : strcmp(ev->channel, EXPLORE_CHANNEL_STATUS) == 0 ? &status
                                                                           : NULL;
        if (l != NULL) {
            push(l, ev->data, (size_t)ev->datalen);
        }
    }
    lcm_eventlog_destroy(log);
    if (sensor.n == 0u || cmd.n == 0u || status.n == 0u) {
        fprintf(stderr, "fuzz_make_corpus: %s holds no sensor frames, commands or statuses\n", argv[1]);
        return 1;
    }
    const size_t sensor_n = sensor.n, cmd_n = cmd.n, status_n = status.n;
    convert_frames(&sensor);
    sensor_corpus(&sensor);
    messages_corpus(&cmd, &status);
    step_corpus();
    link_corpus();
    packets_t *lists[3] = {&sensor, &cmd, &status};
    for (size_t k = 0; k < 3; ++k) {
        for (size_t i = 0; i < lists[k]->n; ++i) {
            free(lists[k]->p[i].data);
        }
        free(lists[k]->p);
    }
    free(g_frames);
    printf("fuzz_make_corpus: %zu frames, %zu commands, %zu statuses read; corpus in %s\n", sensor_n, cmd_n,
           status_n, g_out);
    return 0;
}
