/*
 * step_frames.h — the frame file of step_cost --frames-out, read by step_cost_target: recorded
 * frames in core units and the answers of the host build, so that the emulated controller steps
 * the same frames and checks that it answers the same. Little-endian 32-bit words: a header of
 * STEP_FRAMES_HEADER_WORDS, then STEP_FRAMES_RECORD_WORDS per frame (the layout is in
 * step_cost.c, put_header and put_frame).
 */
#ifndef EXPLORE_STEP_FRAMES_H
#define EXPLORE_STEP_FRAMES_H

#include "explore/config.h"

/// "EXSF" as a little-endian word.
#define STEP_FRAMES_MAGIC 0x46535845
/// Format version.
#define STEP_FRAMES_VERSION 1
/// Words of the header: magic, version, frames, mode, search target, five odometry bounds, beam
/// and observation capacities.
#define STEP_FRAMES_HEADER_WORDS 12u
/// Words of one frame: ten fixed fields, the beams, seven per observation, the command's three.
#define STEP_FRAMES_RECORD_WORDS (10u + EXPLORE_MAX_RANGE_BEAMS + 7u * EXPLORE_MAX_OBSERVATIONS + 3u)

#endif /* EXPLORE_STEP_FRAMES_H */
