/*
 * clock_test.c — the controller's clock (firmware/platform/cortex_m/clock.c), one check per run,
 * chosen by -append:
 *
 *   icount   under -icount shift=0 (one instruction = 1 ns of virtual time): a loop of a known
 *            number of instructions, timed with port_clock_ticks at two lengths; the difference
 *            in ticks × (10^9 / port_clock_hz()) must be the difference in instructions, to
 *            within two ticks plus the tick interrupts that fell inside (resolution: one tick,
 *            10^9 / hz instructions). The clock must also never go backwards.
 *   rate     without -icount (virtual time follows the host's clock): the ticks over two whole
 *            seconds of the host's clock (semihosting SYS_TIME) must be 2 × port_clock_hz()
 *            to within 2 %.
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

static int check_rate(void)
{
    const uint32_t hz = port_clock_hz();
    uint32_t s0 = semihost_time_s();
    uint32_t s;
    while ((s = semihost_time_s()) == s0) { /* the start of a host second */
    }
    const uint64_t t0 = port_clock_ticks();
    while (semihost_time_s() < s + 2u) {
    }
    const uint64_t t1 = port_clock_ticks();
    const uint64_t ticks = t1 - t0;
    const uint64_t want = 2u * (uint64_t)hz;
    const uint64_t error = ticks > want ? ticks - want : want - ticks;
    semihost_write("clock: ");
    put_u64(ticks);
    semihost_write(" ticks in 2 s of the host's clock; port_clock_hz() = ");
    semihost_write_u32(hz);
    semihost_write("\n");
    if (error * 50u > want) {
        semihost_write("FAIL: the clock's rate is more than 2 % off port_clock_hz()\n");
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
