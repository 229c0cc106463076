/*
 * lcm_rtt — the raw LCM round trip between two processes, the ceiling of any lockstep loop over
 * LCM: a message the size of an encoded sensor frame (explore_sensor_frame_t) goes out on
 * EXPLORE_BENCH_PING and comes back from the other process on EXPLORE_BENCH_PONG, one at a time.
 *
 *   lcm_rtt pong --lcm-url URL                        echo every ping until stopped (SIGTERM)
 *   lcm_rtt ping --lcm-url URL [--count N] [--bytes B] [--warmup W]
 *
 * ping prints one line: "lcm_rtt: bytes=B count=N p50_us=.. p99_us=.. p999_us=.. max_us=..
 * lost=L" (a ping unanswered within 1 s is counted lost and sent again with the next number).
 * Exit status 0, 1 when LCM fails or every ping was lost, 2 on bad usage.
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime under -std=c99 */
#include <lcm/lcm.h>

#include <errno.h>
#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "explore_sensor_frame_t.h"

#define PING "EXPLORE_BENCH_PING"
#define PONG "EXPLORE_BENCH_PONG"

static uint64_t now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

typedef struct {
    lcm_t *lcm;
    long remaining; /* pong: pings left to echo, < 0: for ever */
    uint64_t want;  /* ping: the number awaited */
    int got;
} state_t;

static void on_ping(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    (void)channel;
    state_t *s = user;
    lcm_publish(s->lcm, PONG, rbuf->data, rbuf->data_size);
    if (s->remaining > 0) {
        s->remaining--;
    }
}

static void on_pong(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    (void)channel;
    state_t *s = user;
    uint64_t n;
    if (rbuf->data_size >= sizeof n) {
        memcpy(&n, rbuf->data, sizeof n);
        if (n == s->want) {
            s->got = 1;
        }
    }
}

static int cmp_u64(const void *a, const void *b)
{
    const uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

static long parse_long(const char *name, const char *v, long lo, long hi)
{
    char *end = NULL;
    errno = 0;
    const long x = strtol(v, &end, 10);
    if (errno != 0 || end == v || *end != '\0' || x < lo || x > hi) {
        fprintf(stderr, "lcm_rtt: %s wants a whole number in %ld..%ld, not '%s'\n", name, lo, hi, v);
        exit(2);
    }
    return x;
}

static int usage(void)
{
    fprintf(stderr, "usage: lcm_rtt ping|pong --lcm-url URL [--count N] [--bytes B] [--warmup W]\n");
    return 2;
}

int main(int argc, char **argv)
{
    if (argc < 2 || (strcmp(argv[1], "ping") != 0 && strcmp(argv[1], "pong") != 0)) {
        return usage();
    }
    const int is_ping = strcmp(argv[1], "ping") == 0;
    const char *url = NULL;
    long count = 10000, warmup = 200;
    explore_sensor_frame_t frame;
    memset(&frame, 0, sizeof frame);
    long bytes = explore_sensor_frame_t_encoded_size(&frame);
    for (int i = 2; i < argc; i++) {
        if (i + 1 >= argc) {
            return usage();
        }
        if (strcmp(argv[i], "--lcm-url") == 0) {
            url = argv[++i];
        } else if (strcmp(argv[i], "--count") == 0) {
            count = parse_long("--count", argv[++i], 1, 100000000);
        } else if (strcmp(argv[i], "--bytes") == 0) {
            bytes = parse_long("--bytes", argv[++i], 8, 60000);
        } else if (strcmp(argv[i], "--warmup") == 0) {
            warmup = parse_long("--warmup", argv[++i], 0, 1000000);
        } else {
            return usage();
        }
    }
    state_t s = {lcm_create(url), -1, 0, 0};
    if (s.lcm == NULL) {
        fprintf(stderr, "lcm_rtt: cannot join LCM at '%s'\n", url ? url : "(default)");
        return 1;
    }
    if (!is_ping) {
        lcm_subscribe(s.lcm, PING, on_ping, &s);
        printf("lcm_rtt: pong ready\n");
        fflush(stdout);
        while (s.remaining != 0) {
            if (lcm_handle_timeout(s.lcm, 10000) < 0) {
                break;
            }
        }
        lcm_destroy(s.lcm);
        return 0;
    }
    lcm_subscribe(s.lcm, PONG, on_pong, &s);
    uint8_t *buf = calloc((size_t)bytes, 1);
    uint64_t *rtt = calloc((size_t)count, sizeof *rtt);
    if (buf == NULL || rtt == NULL) {
        fprintf(stderr, "lcm_rtt: out of memory\n");
        return 1;
    }
    long lost = 0, done = 0;
    uint64_t n = 0;
    while (done < count) {
        s.want = ++n;
        s.got = 0;
        memcpy(buf, &n, sizeof n);
        const uint64_t t0 = now_ns();
        lcm_publish(s.lcm, PING, buf, (unsigned)bytes);
        while (!s.got) {
            const int64_t left_ms = 1000 - (int64_t)((now_ns() - t0) / 1000000u);
            if (left_ms <= 0 || lcm_handle_timeout(s.lcm, (int)left_ms) <= 0) {
                break;
            }
        }
        if (!s.got) {
            lost++;
            if (lost > count) {
                break;
            }
            continue;
        }
        const uint64_t dt = now_ns() - t0;
        if ((long)n > warmup) {
            rtt[done++] = dt;
        }
    }
    if (done == 0) {
        fprintf(stderr, "lcm_rtt: no ping answered (is 'lcm_rtt pong' running on the same URL?)\n");
        return 1;
    }
    qsort(rtt, (size_t)done, sizeof *rtt, cmp_u64);
#define PCT(q) ((double)rtt[(size_t)((double)(done - 1) * (q))] / 1000.0)
    printf("lcm_rtt: bytes=%ld count=%ld p50_us=%.1f p99_us=%.1f p999_us=%.1f max_us=%.1f lost=%ld\n", bytes, done,
           PCT(0.5), PCT(0.99), PCT(0.999), (double)rtt[done - 1] / 1000.0, lost);
    free(buf);
    free(rtt);
    lcm_destroy(s.lcm);
    return 0;
}
