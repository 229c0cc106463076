/*
 * frame.h — the core's input (one sensor frame) and output (one motion command).
 *
 * Integer units throughout (docs/DESIGN.md, Units and numbers): millimetres, binary angle units
 * (65536 = one turn), microseconds. The platform layer converts the wire format into these structs
 * and checks it (see firmware/platform/host/frame_codec.h); the core checks them again and counts
 * what it rejects, so a bad frame never corrupts its state.
 */
#ifndef EXPLORE_FRAME_H
#define EXPLORE_FRAME_H

#include <stdbool.h>
#include <stdint.h>

#include "explore/config.h"

/// One recognised landmark: the robot's pose in that landmark's frame, with error bounds.
typedef struct landmark_obs {
    uint16_t id;                 ///< landmark id, 0..EXPLORE_MAX_LANDMARK_ID
    int32_t range_mm;            ///< distance landmark→robot, mm, >= 0
    int32_t range_bound_mm;      ///< |error| of range_mm is at most this, mm, >= 0
    int16_t bearing_bam;         ///< direction landmark→robot in the landmark frame, BAM
    uint16_t bearing_bound_bam;  ///< |error| of bearing_bam is at most this, BAM
    int16_t heading_bam;         ///< robot heading in the landmark frame, BAM
    uint16_t heading_bound_bam;  ///< |error| of heading_bam is at most this, BAM
} landmark_obs_t;

/// One sensor frame: everything the robot sensed over one control period.
typedef struct sensor_frame {
    uint32_t seq;                ///< frame sequence number; the command echoes it
    int64_t utime;               ///< time stamp, microseconds
    int32_t odom_dx_mm;          ///< odometry increment, forward, in the robot frame at the period's start, mm
    int32_t odom_dy_mm;          ///< odometry increment, to the left, mm
    int16_t odom_dtheta_bam;     ///< odometry heading increment, counter-clockwise, BAM
    uint8_t range_count;         ///< beams used in range_mm, evenly spaced, beam 0 straight ahead
    uint16_t range_max_mm;       ///< the ring's maximum range; a beam reading this saw nothing, mm
    uint16_t range_mm[EXPLORE_MAX_RANGE_BEAMS]; ///< range per beam, counter-clockwise, mm
    bool bumper;                 ///< the bumper is pressed
    uint8_t obs_count;           ///< landmark observations used in obs
    landmark_obs_t obs[EXPLORE_MAX_OBSERVATIONS]; ///< recognised landmarks
} sensor_frame_t;

/// The explorer's published state (also on the wire in motion_cmd_t.state).
typedef enum explorer_state {
    EXPLORER_STATE_IDLE = 0,     ///< initialised, no frame yet
    EXPLORER_STATE_STOPPED = 1,  ///< holding still (safe stop)
    EXPLORER_STATE_SELECT = 2,   ///< choosing the next unvisited landmark
    EXPLORER_STATE_TRAVEL = 3,   ///< travelling towards a landmark's obstacle
    EXPLORER_STATE_APPROACH = 4, ///< closing in on the obstacle's boundary
    EXPLORER_STATE_CIRCUMNAVIGATE = 5, ///< following the boundary around the obstacle
    EXPLORER_STATE_DONE = 6,     ///< nothing left to explore (or search target decided)
    EXPLORER_STATE_FAULT = 7,    ///< stopped on an internal fault
} explorer_state_t;

/// One motion command, the answer to one sensor frame.
typedef struct motion_cmd {
    uint32_t seq;                ///< sequence number of the frame this answers
    int32_t v_mm_s;              ///< forward speed, mm/s
    int32_t omega_bam_s;         ///< turn rate, counter-clockwise, BAM/s
    uint8_t state;               ///< explorer_state_t at the end of the step
} motion_cmd_t;

#endif /* EXPLORE_FRAME_H */
