/*
 * step_cost_target.c — explorer_step frame by frame on the emulated controller, timed in
 * instructions: the target side of tests/bench/step_cost.py --target.
 *
 * Reads a frame file of step_cost --frames-out (step_frames.h) through semihosting, steps one
 * explorer made from the definition in its header, checks every answer against the host build's
 * (v, ω, state: the core is integer arithmetic, the same bit for bit on both), and writes one line
 * per step to the output file: "seq instructions work". Run under QEMU with -icount shift=0, where
 * one instruction is 1 ns of virtual time: the platform's clock (SysTick at port_clock_hz(), 25 MHz
 * on the MPS2 boards) then counts 40 instructions a tick, so a step's instructions are its ticks ×
 * 10^9 / port_clock_hz(), to within one tick, less the clock reads themselves (measured first).
 *
 *     qemu-system-arm -M mps2-an386 -cpu cortex-m4 -icount shift=0 ... -kernel step_cost_target.elf
 *         -append "FRAMES OUT"
 *
 * Prints a summary line and exits 0; 1 on a differing answer, 2 on a bad file or argument.
 */
#include <stdbool.h>
#include <stdint.h>
#include <string.h>

#include "explore/explorer.h"
#include "explore/port.h"
#include "semihost.h"
#include "step_frames.h"

void explore_assert_fail(const char *file, int line, const char *expr)
{
    semihost_write("FAIL: core assertion ");
    semihost_write(expr);
    semihost_write(" at ");
    semihost_write(file);
    semihost_write(":");
    semihost_write_u32((uint32_t)line);
    semihost_write("\n");
    semihost_exit(4);
}

static explorer_t explorer;
static uint8_t record[STEP_FRAMES_RECORD_WORDS * 4u];
static char line[2048];
static uint32_t line_len;

static int32_t word(const uint8_t *b, uint32_t k)
{
    const uint8_t *p = b + 4u * k;
    return (int32_t)((uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24));
}

static void append(const char *s)
{
    const size_t n = strlen(s);
    memcpy(&line[line_len], s, n);
    line_len += (uint32_t)n;
}

static void append_u32(uint32_t v)
{
    char buf[11];
    int i = 10;
    buf[i] = '\0';
    do {
        buf[--i] = (char)('0' + (int)(v % 10u));
        v /= 10u;
    } while (v != 0u && i > 0);
    append(&buf[i]);
}

/* The frame of a record. */
static void frame_of(const uint8_t *r, sensor_frame_t *f)
{
    memset(f, 0, sizeof *f);
    f->seq = (uint32_t)word(r, 0);
    f->utime = (int64_t)(((uint64_t)(uint32_t)word(r, 2) << 32) | (uint32_t)word(r, 1));
    f->odom_dx_mm = word(r, 3);
    f->odom_dy_mm = word(r, 4);
    f->odom_dtheta_bam = (int16_t)word(r, 5);
    f->range_count = (uint8_t)word(r, 6);
    f->range_max_mm = (uint16_t)word(r, 7);
    f->bumper = word(r, 8) != 0;
    f->obs_count = (uint8_t)word(r, 9);
    for (uint32_t k = 0; k < EXPLORE_MAX_RANGE_BEAMS; ++k) {
        f->range_mm[k] = (uint16_t)word(r, 10u + k);
    }
    for (uint32_t k = 0; k < EXPLORE_MAX_OBSERVATIONS; ++k) {
        const uint32_t b = 10u + EXPLORE_MAX_RANGE_BEAMS + 7u * k;
        landmark_obs_t *o = &f->obs[k];
        o->id = (uint16_t)word(r, b);
        o->range_mm = word(r, b + 1u);
        o->range_bound_mm = word(r, b + 2u);
        o->bearing_bam = (int16_t)word(r, b + 3u);
        o->bearing_bound_bam = (uint16_t)word(r, b + 4u);
        o->heading_bam = (int16_t)word(r, b + 5u);
        o->heading_bound_bam = (uint16_t)word(r, b + 6u);
    }
}

int main(void)
{
    if (port_init() != 0) {
        semihost_write("FAIL: port_init\n");
        return 2;
    }
    /* -append "FRAMES OUT": the command line is the image's name, then those two */
    char cmdline[256];
    if (semihost_cmdline(cmdline, sizeof cmdline) < 0) {
        semihost_write("FAIL: no command line (-append \"FRAMES OUT\")\n");
        return 2;
    }
    char *names[3] = {NULL, NULL, NULL};
    uint32_t n = 0;
    for (char *p = cmdline; *p != '\0' && n < 3u;) {
        while (*p == ' ') {
            *p++ = '\0';
        }
        if (*p != '\0') {
            names[n++] = p;
        }
        while (*p != '\0' && *p != ' ') {
            ++p;
        }
    }
    if (n < 3u) {
        semihost_write("FAIL: -append \"FRAMES OUT\"\n");
        return 2;
    }
    const int32_t in = semihost_open(names[1], SEMIHOST_OPEN_RB);
    const int32_t out = semihost_open(names[2], SEMIHOST_OPEN_WB);
    uint8_t header[STEP_FRAMES_HEADER_WORDS * 4u];
    if (in < 0 || out < 0 || !semihost_read(in, header, sizeof header) || word(header, 0) != STEP_FRAMES_MAGIC ||
        word(header, 1) != STEP_FRAMES_VERSION || word(header, 10) != EXPLORE_MAX_RANGE_BEAMS ||
        word(header, 11) != EXPLORE_MAX_OBSERVATIONS) {
        semihost_write("FAIL: not a frame file of this configuration\n");
        return 2;
    }
    explorer_def_t def = explorer_default_def();
    def.mode = (explorer_mode_t)word(header, 3);
    def.search_target = (uint16_t)word(header, 4);
    def.odom.trans_permille = word(header, 5);
    def.odom.trans_mm = word(header, 6);
    def.odom.rot_permille = word(header, 7);
    def.odom.rot_bam_per_m = word(header, 8);
    def.odom.rot_bam = word(header, 9);
    if (explorer_init(&explorer, &def) != EXPLORE_OK) {
        semihost_write("FAIL: explorer_init refused the definition\n");
        return 2;
    }
    const uint32_t frames = (uint32_t)word(header, 2);
    const uint64_t ns_per_tick = 1000000000u / port_clock_hz();
    /* the clock reads themselves, in ticks: the least of a few empty intervals */
    uint64_t empty = UINT64_MAX;
    for (uint32_t k = 0; k < 16u; ++k) {
        const uint64_t t0 = port_clock_ticks();
        const uint64_t t1 = port_clock_ticks();
        empty = t1 - t0 < empty ? t1 - t0 : empty;
    }
    uint32_t differ = 0;
    uint64_t max_instr = 0;
    for (uint32_t k = 0; k < frames; ++k) {
        if (!semihost_read(in, record, sizeof record)) {
            semihost_write("FAIL: the frame file ends early\n");
            return 2;
        }
        sensor_frame_t frame;
        frame_of(record, &frame);
        motion_cmd_t cmd;
        const uint64_t t0 = port_clock_ticks();
        (void)explorer_step(&explorer, &frame, &cmd);
        const uint64_t t1 = port_clock_ticks();
        const uint32_t b = 10u + EXPLORE_MAX_RANGE_BEAMS + 7u * EXPLORE_MAX_OBSERVATIONS;
        if (cmd.v_mm_s != word(record, b) || cmd.omega_bam_s != word(record, b + 1u) ||
            (int32_t)cmd.state != word(record, b + 2u)) {
            differ++;
        }
        const uint64_t ticks = t1 - t0 > empty ? t1 - t0 - empty : 0u;
        const uint64_t instr = ticks * ns_per_tick;
        max_instr = instr > max_instr ? instr : max_instr;
        append_u32(frame.seq);
        append(" ");
        append_u32((uint32_t)instr);
        append(" ");
        append_u32(explorer_step_work(&explorer));
        append("\n");
        if (line_len > sizeof line - 64u) {
            (void)semihost_write_file(out, line, line_len);
            line_len = 0;
        }
    }
    (void)semihost_write_file(out, line, line_len);
    semihost_close(out);
    semihost_close(in);
    semihost_write("step_cost_target: ");
    semihost_write_u32(frames);
    semihost_write(" steps, largest ");
    semihost_write_u32((uint32_t)max_instr);
    semihost_write(" instructions, answers differing: ");
    semihost_write_u32(differ);
    semihost_write("\n");
    return differ == 0u ? 0 : 1;
}
