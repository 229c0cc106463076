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

/*
 * The sequence and time rule (docs/DESIGN.md, "Sequence and time"). explorer_step compares every
 * frame with the last one it stepped (seq s0, utime t0) and with nothing else:
 *
 *   - seq is a 32-bit serial number, compared modulo 2^32 (RFC 1982 style): d = seq - s0 mod 2^32.
 *     After 2^32 - 1 comes 0 (on the wire seq is an int64 within 0..2^32 - 1, so the sender wraps
 *     it); a wrap is an ordinary step forward.
 *   - 1 <= d <= EXPLORE_SEQ_MAX_STEP: ahead. d = 1 is the next frame; d > 1 is a gap, d - 1 frames
 *     lost (on the bus, or refused before they were stepped). The frame is stepped; the gap is
 *     counted (seq_gaps, frames_missed) and, before the frame's own odometry, every pose box is
 *     widened for the motion the robot may have made unseen: EXPLORE_LOST_MOTION_MARGIN_PCT over
 *     the largest speed and turn rate the core commands (max(cruise_mm_s, 100) mm/s, 10430 BAM/s),
 *     for the missing time max((d - 1) · period_us, utime - t0 - period_us). A frame's odometry
 *     is the motion since the frame before it, however long that took, so a jump of utime alone
 *     loses nothing.
 *   - ahead, but utime < t0 (time going backwards): refused, counted (frames_time_backwards).
 *     utime = t0 is accepted (time standing still).
 *   - d = 0, or d >= 2^32 - EXPLORE_SEQ_MAX_STEP (behind by at most the window): a duplicate, a
 *     replay or a late packet: refused, counted (frames_repeated).
 *   - any other d (farther than the window either way): another sequence, e.g. a restarted
 *     sender or a forged frame: refused, counted (frames_out_of_sequence).
 *   - No single frame can wedge the core: a refused frame changes neither s0 nor t0. When
 *     EXPLORE_SEQ_RESYNC_FRAMES frames in a row are refused by the three rules above and agree
 *     among themselves (each one ahead of the one before by 1..EXPLORE_SEQ_MAX_STEP, utime not
 *     going back), the last of them is stepped as the start of a new sequence (seq_resyncs): the
 *     motion since s0 is unknown, so every pose box is dropped (the point estimates stay) and a
 *     travel, approach or circuit under way goes back to selection. A frame stepped in between
 *     ends the run of refusals.
 *   - The very first frame after explorer_init is stepped whatever its seq and utime.
 *
 * The bound on unseen motion holds when the robot moves on no command but the core's (each one
 * within those two rates, which explorer_step enforces), stops or holds the last one when frames
 * are lost, and moves at most EXPLORE_LOST_MOTION_MARGIN_PCT faster than commanded (the
 * simulator's control noise is below 100 % of the command: its world loader refuses a fraction
 * of 1 or more).
 */

/**
 * \brief Largest step forward of seq taken as the same sequence, frames.
 * \par Description: a frame up to this far ahead of the last one stepped is stepped (the frames in
 *      between are lost, counted, and their motion widens the pose boxes); one farther ahead, or
 *      behind by more than this, belongs to another sequence and is refused. 4096 frames are
 *      6.8 minutes at 10 Hz, 4.1 s at 1 kHz; beyond a few hundred frames every pose box is as
 *      good as dropped anyway.
 * \par Limits: 1 to 2^30.
 */
#ifndef EXPLORE_SEQ_MAX_STEP
#define EXPLORE_SEQ_MAX_STEP 4096u
#endif

/**
 * \brief Frames refused in a row that, agreeing as one new sequence, start it.
 * \par Description: a restarted sender (its seq and utime start again) is followed after this
 *      many frames; a single forged or stray frame is only refused.
 * \par Limits: 2 to 255.
 */
#ifndef EXPLORE_SEQ_RESYNC_FRAMES
#define EXPLORE_SEQ_RESYNC_FRAMES 3u
#endif

/**
 * \brief How much faster than commanded the robot may move while frames are lost, %.
 * \par Description: the pose boxes are widened for lost frames by the core's largest speed and
 *      turn rate times (100 + this) / 100 times the missing time. 100 covers any control error
 *      below the command itself (the simulator's control_v_frac and control_omega_frac < 1).
 * \par Limits: 0 to 1000.
 */
#ifndef EXPLORE_LOST_MOTION_MARGIN_PCT
#define EXPLORE_LOST_MOTION_MARGIN_PCT 100
#endif

#if EXPLORE_SEQ_MAX_STEP < 1 || EXPLORE_SEQ_MAX_STEP > (1u << 30)
#error "EXPLORE_SEQ_MAX_STEP must be 1 to 2^30"
#endif
#if EXPLORE_SEQ_RESYNC_FRAMES < 2 || EXPLORE_SEQ_RESYNC_FRAMES > 255
#error "EXPLORE_SEQ_RESYNC_FRAMES must be 2 to 255"
#endif
#if EXPLORE_LOST_MOTION_MARGIN_PCT < 0 || EXPLORE_LOST_MOTION_MARGIN_PCT > 1000
#error "EXPLORE_LOST_MOTION_MARGIN_PCT must be 0 to 1000"
#endif

/// One sensor frame: everything the robot sensed over one control period.
typedef struct sensor_frame {
    uint32_t seq;                ///< frame sequence number, a serial number modulo 2^32 (the rule above); the command echoes it
    int64_t utime;               ///< time stamp of the period's end, microseconds; never earlier than the last stepped frame's
    int32_t odom_dx_mm;          ///< odometry increment, forward, in the robot frame at the period's start, mm
    int32_t odom_dy_mm;          ///< odometry increment, to the left, mm
    int16_t odom_dtheta_bam;     ///< odometry heading increment, counter-clockwise, BAM
    uint8_t range_count;         ///< beams used in range_mm, evenly spaced, beam 0 straight ahead
    uint16_t range_max_mm;       ///< the ring's maximum range; a beam reading this saw nothing, mm
    uint16_t range_mm[EXPLORE_MAX_RANGE_BEAMS]; ///< range per beam, counter-clockwise, mm
    bool bumper;                 ///< the bumper is pressed
    uint8_t obs_count;           ///< landmark observations used in obs
    landmark_obs_t obs[EXPLORE_MAX_OBSERVATIONS]; ///< recognised landmarks, each id at most once (an id reported twice is dropped, every report of it)
} sensor_frame_t;

/// True when observation `i` of `f` (i < f->obs_count) shares its landmark id with another of
/// f's observations. The core drops every observation of such an id, counted (obs_repeated): it
/// cannot tell which report to believe, and one landmark is recognised once per frame (a search
/// target is confirmed by sightings in several frames). Work: at most obs_count comparisons.
static inline bool sensor_frame_obs_repeated(const sensor_frame_t *f, uint32_t i)
{
    for (uint32_t j = 0; j < f->obs_count && j < (uint32_t)EXPLORE_MAX_OBSERVATIONS; ++j) {
        if (j != i && f->obs[j].id == f->obs[i].id) {
            return true;
        }
    }
    return false;
}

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
