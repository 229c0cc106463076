/*
 * explorer_script.h — scripted sensor frames for the explorer's unit tests: a ring of range
 * beams, walls in chosen directions, vision sightings of landmarks at chosen poses, odometry.
 */
#ifndef EXPLORE_TEST_EXPLORER_SCRIPT_H
#define EXPLORE_TEST_EXPLORER_SCRIPT_H

#include <stdint.h>

#include "explore/explorer.h"

/// Degrees to BAM, as the core rounds them.
#define SCRIPT_DEG(d) ((int32_t)((d) * 65536 / 360))

/// Beams of every scripted frame (beam k points at k·360°/16 from the heading).
#define SCRIPT_BEAMS 16

/// Largest range of every scripted frame's ring, mm.
#define SCRIPT_RANGE_MAX_MM 4000

/// A frame `seq` with every beam reading `range_mm`, no sighting, no odometry, no bump.
sensor_frame_t script_frame(uint32_t seq, int32_t range_mm);

/// Every beam of `f` pointing within [from_bam, to_bam] (relative to the heading) reads range_mm.
void script_wall(sensor_frame_t *f, int32_t from_bam, int32_t to_bam, int32_t range_mm);

/// A sighting of landmark `id` with the robot at (x_mm, y_mm) heading `heading_bam` in its
/// frame, with small bounds (20 mm, 100 BAM).
void script_see(sensor_frame_t *f, uint16_t id, int32_t x_mm, int32_t y_mm, int32_t heading_bam);

/// Odometry of one period: forward dx_mm, left dy_mm, turn dtheta_bam.
void script_odom(sensor_frame_t *f, int32_t dx_mm, int32_t dy_mm, int32_t dtheta_bam);

/// Step `ex` with `f`, asserting EXPLORE_OK; returns the command.
motion_cmd_t script_step(explorer_t *ex, const sensor_frame_t *f);

#endif /* EXPLORE_TEST_EXPLORER_SCRIPT_H */
