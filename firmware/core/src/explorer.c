/*
 * explorer.c — the core's entry point (DESIGN §1, §4).
 *
 * For now the explorer checks every frame and answers it with a safe stop; the exploration
 * state machine of the paper's §3 builds on this entry point. The checks here are the core's
 * own line of defence: the platform layer validates the wire format, but the core never trusts
 * a frame it did not check itself.
 */
#include <string.h>

#include "explore/explorer.h"

/* The whole state of an explorer must fit the controller's budget (config.h). */
typedef char explorer_fits_state_budget[(sizeof(explorer_t) <= EXPLORE_STATE_BUDGET_BYTES) ? 1 : -1];

/* A landmark id within the configured range. Taken as uint32_t so that the check stays
 * meaningful (and warning-free) whatever EXPLORE_MAX_LANDMARK_ID is. */
static bool landmark_id_ok(uint32_t id)
{
    return id <= (uint32_t)EXPLORE_MAX_LANDMARK_ID;
}

explorer_def_t explorer_default_def(void)
{
    explorer_def_t def;
    memset(&def, 0, sizeof def);
    def.mode = EXPLORER_MODE_EXPLORE;
    def.search_target = 0;
    def.maps = maps_default_def();
    return def;
}

explore_status_t explorer_init(explorer_t *ex, const explorer_def_t *def)
{
    if (ex == NULL || def == NULL) {
        return EXPLORE_ERR_ARG;
    }
    if (def->mode != EXPLORER_MODE_EXPLORE && def->mode != EXPLORER_MODE_SEARCH &&
        def->mode != EXPLORER_MODE_HOLD) {
        return EXPLORE_ERR_ARG;
    }
    if (!landmark_id_ok(def->search_target)) {
        return EXPLORE_ERR_ARG;
    }
    memset(ex, 0, sizeof *ex);
    ex->def = *def;
    ex->state = EXPLORER_STATE_IDLE;
    return maps_init(&ex->maps, &def->maps);
}

/* Check a frame's shape: counts within capacity, time not running backwards. Per-element
 * problems (one bad observation or beam) drop that element only; they are counted. */
static bool frame_is_sane(const explorer_t *ex, const sensor_frame_t *f)
{
    if (f->range_count > EXPLORE_MAX_RANGE_BEAMS || f->obs_count > EXPLORE_MAX_OBSERVATIONS) {
        return false;
    }
    if (ex->have_frame && f->seq <= ex->last_seq) {
        return false; /* repeated or out of order */
    }
    return true;
}

static void count_bad_elements(explorer_t *ex, const sensor_frame_t *f)
{
    for (uint8_t i = 0; i < f->obs_count; ++i) {
        const landmark_obs_t *o = &f->obs[i];
        if (!landmark_id_ok(o->id) || o->range_mm < 0 || o->range_bound_mm < 0) {
            ex->counters.obs_rejected++;
        }
    }
    for (uint8_t i = 0; i < f->range_count; ++i) {
        if (f->range_mm[i] > f->range_max_mm) {
            ex->counters.beams_rejected++;
        }
    }
}

explore_status_t explorer_step(explorer_t *ex, const sensor_frame_t *frame, motion_cmd_t *out)
{
    if (ex == NULL || frame == NULL || out == NULL) {
        return EXPLORE_ERR_ARG;
    }
    out->seq = frame->seq;
    out->v_mm_s = 0;
    out->omega_bam_s = 0;
    if (!frame_is_sane(ex, frame)) {
        ex->counters.frames_rejected++;
        out->state = (uint8_t)ex->state;
        return EXPLORE_ERR_BAD_INPUT;
    }
    ex->counters.frames++;
    ex->last_seq = frame->seq;
    ex->have_frame = 1;
    count_bad_elements(ex, frame);
    ex->state = EXPLORER_STATE_STOPPED;
    out->state = (uint8_t)ex->state;
    return EXPLORE_OK;
}

const explorer_counters_t *explorer_counters(const explorer_t *ex)
{
    return &ex->counters;
}
