/*
 * explorer.h — the one entry point of the exploration core.
 *
 *     static explorer_t ex;
 *     explorer_def_t def = explorer_default_def();
 *     explorer_init(&ex, &def);
 *     for (;;) { read frame; explorer_step(&ex, &frame, &cmd); send cmd; }
 *
 * The core is pure: no I/O, no heap, no clock. Everything it remembers lives in explorer_t,
 * which the caller owns (usually one static object).
 */
#ifndef EXPLORE_EXPLORER_H
#define EXPLORE_EXPLORER_H

#include <stdint.h>

#include "explore/frame.h"
#include "explore/maps.h"
#include "explore/status.h"

/// Exploration mode.
typedef enum explorer_mode {
    EXPLORER_MODE_EXPLORE = 0,   ///< visit every reachable landmark
    EXPLORER_MODE_SEARCH = 1,    ///< stop when search_target is found, or report it absent
    EXPLORER_MODE_HOLD = 2,      ///< answer every frame with a stop (bring-up, tests)
} explorer_mode_t;

/// Settings of an explorer; start from explorer_default_def().
typedef struct explorer_def {
    explorer_mode_t mode;        ///< what to do
    uint16_t search_target;      ///< landmark id searched for in EXPLORER_MODE_SEARCH
    maps_def_t maps;             ///< layout of the local maps
} explorer_def_t;

/// Counters of everything the core rejected or ran out of; never reset by explorer_step.
typedef struct explorer_counters {
    uint32_t frames;             ///< frames stepped
    uint32_t frames_rejected;    ///< frames refused whole (bad sequence, bad counts)
    uint32_t obs_rejected;       ///< landmark observations dropped (bad id, bad bounds)
    uint32_t beams_rejected;     ///< range beams dropped (beyond range_max_mm)
} explorer_counters_t;

/// The whole state of one explorer. Treat as opaque; read it through the functions below.
typedef struct explorer {
    explorer_def_t def;
    explorer_state_t state;
    explorer_counters_t counters;
    uint32_t last_seq;
    uint8_t have_frame;
    explore_maps_t maps;         ///< the world model: landmarks, local maps, places, relations
} explorer_t;

/// Defaults: explore mode, no search target.
explorer_def_t explorer_default_def(void);

/// Fill `ex` from `def`. EXPLORE_ERR_ARG on NULL or a bad definition; `ex` is then unusable.
explore_status_t explorer_init(explorer_t *ex, const explorer_def_t *def);

/// Run one control step: take `frame`, write the answer to `out` (always, also on error:
/// then a stop for frame->seq). EXPLORE_ERR_BAD_INPUT when the frame was refused (counted).
explore_status_t explorer_step(explorer_t *ex, const sensor_frame_t *frame, motion_cmd_t *out);

/// The counters of `ex`.
const explorer_counters_t *explorer_counters(const explorer_t *ex);

#endif /* EXPLORE_EXPLORER_H */
