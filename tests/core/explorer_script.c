/*
 * explorer_script.c — see explorer_script.h.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "geom.h"
#include "explorer_script.h"

sensor_frame_t script_frame(uint32_t seq, int32_t range_mm)
{
    sensor_frame_t f;
    memset(&f, 0, sizeof f);
    f.seq = seq;
    f.utime = (int64_t)seq * 100000;
    f.range_count = SCRIPT_BEAMS;
    f.range_max_mm = SCRIPT_RANGE_MAX_MM;
    for (int i = 0; i < SCRIPT_BEAMS; ++i) {
        f.range_mm[i] = (uint16_t)range_mm;
    }
    return f;
}

void script_wall(sensor_frame_t *f, int32_t from_bam, int32_t to_bam, int32_t range_mm)
{
    for (uint32_t k = 0; k < f->range_count; ++k) {
        int32_t a = (int32_t)((k * 65536u) / f->range_count);
        if (a >= 32768) {
            a -= 65536;
        }
        if (a >= from_bam && a <= to_bam) {
            f->range_mm[k] = (uint16_t)range_mm;
        }
    }
}

void script_see(sensor_frame_t *f, uint16_t id, int32_t x_mm, int32_t y_mm, int32_t heading_bam)
{
    assert_true(f->obs_count < EXPLORE_MAX_OBSERVATIONS);
    landmark_obs_t *o = &f->obs[f->obs_count++];
    memset(o, 0, sizeof *o);
    o->id = id;
    o->range_mm = (int32_t)imath_isqrt64((uint64_t)((int64_t)x_mm * x_mm + (int64_t)y_mm * y_mm));
    o->range_bound_mm = 20;
    o->bearing_bam = (int16_t)geom_atan2_bam(y_mm, x_mm);
    o->bearing_bound_bam = 100;
    o->heading_bam = (int16_t)(heading_bam >= 32768 ? heading_bam - 65536 : heading_bam);
    o->heading_bound_bam = 100;
}

void script_odom(sensor_frame_t *f, int32_t dx_mm, int32_t dy_mm, int32_t dtheta_bam)
{
    f->odom_dx_mm = dx_mm;
    f->odom_dy_mm = dy_mm;
    f->odom_dtheta_bam = (int16_t)dtheta_bam;
}

motion_cmd_t script_step(explorer_t *ex, const sensor_frame_t *f)
{
    motion_cmd_t cmd;
    assert_int_equal(explorer_step(ex, f, &cmd), EXPLORE_OK);
    assert_int_equal(cmd.seq, f->seq);
    return cmd;
}
