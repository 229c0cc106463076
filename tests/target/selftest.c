/*
 * selftest.c — the core on the emulated controller: a smoke run of the explorer and the
 * interval-arithmetic digest, whose value must equal the host's bit for bit (docs/DESIGN.md, Units
 * and numbers: integer arithmetic so that x86-64 and Cortex-M agree exactly).
 *
 * Prints, through semihosting:
 *   explorer_t: <bytes> bytes
 *   explorer: <n> frames answered
 *   interval_digest seed=<s> cases=<n> digest=<hex>
 *   scene_digest digest=<hex>
 * and exits 0, or non-zero with a FAIL line.
 */
#include <stdint.h>
#include <string.h>

#include "explore/explorer.h"
#include "digest_params.h"
#include "interval_digest.h"
#include "scene.h"
#include "semihost.h"

#define SELFTEST_FRAMES 200u

static explorer_t explorer; /* the caller owns the core's memory: one static object */
static sensor_frame_t frame;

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

static int run_explorer(void)
{
    explorer_def_t def = explorer_default_def();
    if (explorer_init(&explorer, &def) != EXPLORE_OK) {
        semihost_write("FAIL: explorer_init\n");
        return 1;
    }
    memset(&frame, 0, sizeof frame);
    frame.range_count = 16;
    frame.range_max_mm = 4000;
    for (uint32_t k = 1; k <= SELFTEST_FRAMES; ++k) {
        motion_cmd_t cmd;
        frame.seq = k;
        frame.utime = (int64_t)k * 100000;
        if (explorer_step(&explorer, &frame, &cmd) != EXPLORE_OK || cmd.seq != k) {
            semihost_write("FAIL: explorer_step did not answer frame ");
            semihost_write_u32(k);
            semihost_write("\n");
            return 1;
        }
    }
    semihost_write("explorer: ");
    semihost_write_u32(explorer_counters(&explorer)->frames);
    semihost_write(" frames answered\n");
    return 0;
}

int main(void)
{
    semihost_write("explorer_t: ");
    semihost_write_u32((uint32_t)sizeof(explorer_t));
    semihost_write(" bytes\n");
    if (run_explorer() != 0) {
        return 1;
    }
    semihost_write("interval_digest seed=");
    semihost_write_u32(INTERVAL_DIGEST_SEED);
    semihost_write(" cases=");
    semihost_write_u32(INTERVAL_DIGEST_CASES);
    semihost_write(" digest=");
    semihost_write_hex(interval_digest(INTERVAL_DIGEST_SEED, INTERVAL_DIGEST_CASES));
    semihost_write("\n");
    /* The maps: grids, places, relation, place graph and both planners on the scene. */
    explorer_def_t def = explorer_default_def();
    if (explorer_init(&explorer, &def) != EXPLORE_OK || scene_build(&explorer) != EXPLORE_OK) {
        semihost_write("FAIL: scene_build\n");
        return 1;
    }
    semihost_write("scene_digest digest=");
    semihost_write_hex(scene_digest(&explorer));
    semihost_write("\n");
    return 0;
}
