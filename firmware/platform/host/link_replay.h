/*
 * link_replay.h — explore-link --replay: a recorded run's sensor frames, in log order, and the
 * first command recorded for each seq, to compare what a controller answers now with what was
 * answered then, byte for byte (the core is deterministic: the same frames give the same
 * commands, on the host or on a Cortex-M).
 *
 * The log is an LCM event log (lcm_eventlog_*, as hostsim writes log.lcm). Reading it is the
 * host's business and allocates: the recorded commands are held in one array, sorted by seq.
 */
#ifndef EXPLORE_HOST_LINK_REPLAY_H
#define EXPLORE_HOST_LINK_REPLAY_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include <lcm/eventlog.h>

#include "explore_motion_cmd_t.h"

/// Encoded size of an explore.motion_cmd_t (8 bytes of fingerprint, 39 of fields).
#define LINK_REPLAY_CMD_BYTES 47

/// One recorded command.
typedef struct link_replay_cmd {
    int64_t seq;                 ///< its seq
    uint64_t order;              ///< its place among the log's commands (the first recorded wins)
    uint8_t bytes[LINK_REPLAY_CMD_BYTES]; ///< the payload as recorded
} link_replay_cmd_t;

/// A recording: the commands of a log, and the log itself open for its frames.
typedef struct link_replay {
    link_replay_cmd_t *cmds;     ///< the first command recorded for each seq, sorted by seq
    size_t count;                ///< entries in cmds
    uint64_t frames;             ///< events on the sensor channel
    uint64_t undecodable_cmds;   ///< events on the command channel that are no motion_cmd_t (skipped)
    lcm_eventlog_t *log;         ///< open again at its start, for link_replay_next_frame
    const char *sensor_channel;
} link_replay_t;

/// Read the log at `path`: every command on `cmd_channel` (the first for each seq kept) and the
/// number of frames on `sensor_channel`; then open it again for link_replay_next_frame. 0 on
/// success; -1 (reported on stderr, prefixed by `program`) when it cannot be read, is no LCM
/// log, or holds no frame.
int link_replay_open(const char *program, const char *path, const char *sensor_channel,
                     const char *cmd_channel, link_replay_t *r);

/// The next frame in log order: *event (free it with lcm_eventlog_free_event), or NULL at the
/// end of the log.
lcm_eventlog_event_t *link_replay_next_frame(link_replay_t *r);

/// The first command recorded for `seq`, or NULL when none was.
const link_replay_cmd_t *link_replay_find(const link_replay_t *r, int64_t seq);

/// How a replayed command differs from the recorded one.
typedef struct link_replay_diff {
    const char *field;           ///< motion_cmd_t's field ("seq", "v_m_s", ...), "decode" or "bytes"
    char recorded[40];           ///< the recorded value, as text
    char replayed[40];           ///< the replayed value, as text
} link_replay_diff_t;

/// Compare the encoding of `got` with the recorded bytes: true when identical; false with the
/// first field that differs in *d (in the order of the message: seq, utime, v_m_s, omega_rad_s,
/// state, frame_status, reject_reason, packets_rejected; a double differs when its bits do).
bool link_replay_compare(const uint8_t recorded[LINK_REPLAY_CMD_BYTES],
                         const explore_motion_cmd_t *got, link_replay_diff_t *d);

/// Free the commands and close the log.
void link_replay_close(link_replay_t *r);

#endif /* EXPLORE_HOST_LINK_REPLAY_H */
