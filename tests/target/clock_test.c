/*
 * clock_test.c — the controller's clock (firmware/platform/cortex_m/clock.c), one check per run,
 * chosen by -append:
 *
 *   icount   under -icount shift=0 (one instruction = 1 ns of virtual time): a loop of a known
 *            number of instructions, timed with port_clock_ticks at two lengths; the difference
 *            in ticks × (10^9 / port_clock_hz()) must be the difference in instructions, to
 *            within two ticks plus the tick interrupts that fell inside (resolution: one tick,
 *            10^9 / hz instructions). The clock must also never go backwards.
 *   rate     without -icount (virtual time follows the host's clock): the ticks in each of three
 *            whole seconds of the host's clock (semihosting SYS_TIME); their median must be
 *            port_clock_hz() to within 5 %.
 *
 * Prints its figures and exits 0, or 1 with a FAIL line.
 */
#include <stdint.h>
#include <string.h>

#include "explore/port.h"
#include "semihost.h"

/* 2 × n instructions: "subs" and "bne" n times (the last bne falls through). */
static void spin(uint32_t n)
{
    __asm volatile("1:\n\t"
                   "subs %0, %0, #1\n\t"
                   "bne 1b"
                   : "+r"(n)::"cc");
}

static uint64_t timed_spin(uint32_t n)
{
    const uint64_t t0 = port_clock_ticks();
    spin(n);
    const uint64_t t1 = port_clock_ticks();
    return t1 - t0;
}

static void put_u64(uint64_t v)
{
    if (v > 0xFFFFFFFFull) {
        semihost_write_u32((uint32_t)(v / 1000000000ull));
        v %= 1000000000ull;
        char buf[10];
        for (int i = 8; i >= 0; --i) {
            buf[i] = (char)('0' + (int)(v % 10u));
            v /= 10u;
        }
        buf[9] = '\0';
        semihost_write(buf);
        return;
    }
    semihost_write_u32((uint32_t)v);
}

static int check_icount(void)
{
    const uint32_t hz = port_clock_hz();
    if (hz == 0u || 1000000000u % hz != 0u) {
        semihost_write("FAIL: the check needs 10^9 / hz whole\n");
        return 1;
    }
    const uint64_t per_tick = 1000000000u / hz; /* instructions a tick under -icount shift=0 */
    const uint32_t n_short = 100000u;
    const uint32_t n_long = 5100000u;
    (void)timed_spin(1000u); /* the code in the cache of translated blocks */
    const uint64_t t_short = timed_spin(n_short);
    const uint64_t t_long = timed_spin(n_long);
    const uint64_t instructions = 2u * (uint64_t)(n_long - n_short);
    const uint64_t measured = (t_long - t_short) * per_tick;
    /* The tick interrupts inside the long loop (every hz / 100 ticks, some 40 instructions
     * each) and the reading's resolution (one tick at either end of either run). */
    const uint64_t interrupts = instructions / (per_tick * (hz / 100u)) + 1u;
    const uint64_t tolerance = 4u * per_tick + interrupts * 64u;
    const uint64_t error = measured > instructions ? measured - instructions : instructions - measured;
    semihost_write("clock: hz=");
    semihost_write_u32(hz);
    semihost_write(" instructions_per_tick=");
    put_u64(per_tick);
    semihost_write("\nclock: loop of ");
    put_u64(instructions);
    semihost_write(" instructions measured as ");
    put_u64(t_long - t_short);
    semihost_write(" ticks = ");
    put_u64(measured);
    semihost_write(" instructions (error ");
    put_u64(error);
    semihost_write(", tolerance ");
    put_u64(tolerance);
    semihost_write(")\n");
    if (error > tolerance) {
        semihost_write("FAIL: ticks x (10^9 / hz) is not the instruction count\n");
        return 1;
    }
    /* Monotonic, across many tick interrupts. */
    uint64_t last = port_clock_ticks();
    for (uint32_t k = 0; k < 200000u; ++k) {
        const uint64_t now = port_clock_ticks();
        if (now < last) {
            semihost_write("FAIL: the clock went backwards\n");
            return 1;
        }
        last = now;
    }
    semihost_write("clock: monotonic over 200000 readings\n");
    return 0;
}

/* The host's seconds, looked at every 100000 instructions or so: a guest that calls the host
 * without a pause keeps QEMU's main loop from running the timers' callbacks on time. */
static uint32_t host_seconds(void)
{
    spin(50000u);
    return semihost_time_s();
}

/* The ticks of each of RATE_SECONDS whole host seconds; the median must be port_clock_hz() to
 * within 5 %. The median, because a loaded host can deschedule QEMU around a second's boundary,
 * which shifts the ticks between two neighbouring seconds. */
#define RATE_SECONDS 3u

static int check_rate(void)
{
    const uint32_t hz = port_clock_hz();
    uint64_t per_second[RATE_SECONDS];
    uint32_t s = host_seconds();
    while (host_seconds() == s) { /* the start of a host second */
    }
    s = host_seconds();
    uint64_t t0 = port_clock_ticks();
    for (uint32_t k = 0; k < RATE_SECONDS; ++k) {
        while (host_seconds() == s) {
        }
        s = host_seconds();
        const uint64_t t1 = port_clock_ticks();
        per_second[k] = t1 - t0;
        t0 = t1;
        semihost_write("clock: ");
        put_u64(per_second[k]);
        semihost_write(" ticks in a second of the host's clock\n");
    }
    for (uint32_t i = 1; i < RATE_SECONDS; ++i) { /* sort: insertion */
        for (uint32_t j = i; j > 0u && per_second[j - 1u] > per_second[j]; --j) {
            const uint64_t t = per_second[j];
            per_second[j] = per_second[j - 1u];
            per_second[j - 1u] = t;
        }
    }
    const uint64_t median = per_second[RATE_SECONDS / 2u];
    const uint64_t error = median > hz ? median - hz : hz - median;
    semihost_write("clock: median ");
    put_u64(median);
    semihost_write(" ticks a second; port_clock_hz() = ");
    semihost_write_u32(hz);
    semihost_write("\n");
    if (error * 20u > hz) {
        semihost_write("FAIL: the clock's rate is more than 5 % off port_clock_hz()\n");
        return 1;
    }
    return 0;
}

static char cmdline[128];

int main(void)
{
    if (port_init() != 0) {
        semihost_write("FAIL: port_init\n");
        return 1;
    }
    const int n = semihost_cmdline(cmdline, sizeof cmdline);
    const char *arg = "";
    for (int k = 0; k < n; ++k) {
        if (cmdline[k] == ' ') {
            arg = &cmdline[k + 1];
        }
    }
    if (strcmp(arg, "icount") == 0) {
        return check_icount();
    }
    if (strcmp(arg, "rate") == 0) {
        return check_rate();
    }
    semihost_write("FAIL: -append icount or -append rate\n");
    return 1;
}
