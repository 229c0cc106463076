/*
 * link_check.c — the payload checks of link_check.h.
 */
#include "link_check.h"

#include <string.h>

#include "explore/link.h"
#include "fuzz_support.h"

/* out was filled with this before each decode, so "all zero" is the decoder's doing. */
#define FILL 0xA5

static bool all_zero(const void *p, size_t n)
{
    const uint8_t *b = (const uint8_t *)p;
    for (size_t i = 0; i < n; ++i) {
        if (b[i] != 0u) {
            return false;
        }
    }
    return true;
}

/* The encoding of a decoded message is the payload it came from. */
static void check_again(const uint8_t *payload, size_t n, const uint8_t *again, size_t m)
{
    FUZZ_CHECK(m == n);
    FUZZ_CHECK(n == 0u || memcmp(payload, again, n) == 0);
}

static void check_frame(const uint8_t *p, size_t n, explorer_t *core)
{
    static sensor_frame_t f;
    static uint8_t again[LINK_MAX_PAYLOAD];
    memset(&f, FILL, sizeof f);
    const link_error_t e = link_frame_get(p, n, &f);
    if (e != LINK_OK) {
        FUZZ_CHECK(e == LINK_ERR_PAYLOAD && all_zero(&f, sizeof f));
        return;
    }
    FUZZ_CHECK(f.range_count <= EXPLORE_MAX_RANGE_BEAMS && f.obs_count <= EXPLORE_MAX_OBSERVATIONS);
    for (uint32_t i = f.range_count; i < EXPLORE_MAX_RANGE_BEAMS; ++i) {
        FUZZ_CHECK(f.range_mm[i] == 0u);
    }
    for (uint32_t i = f.obs_count; i < EXPLORE_MAX_OBSERVATIONS; ++i) {
        FUZZ_CHECK(all_zero(&f.obs[i], sizeof f.obs[i]));
    }
    check_again(p, n, again, link_frame_put(&f, again, sizeof again));
    if (core != NULL) {
        const explorer_def_t def = explorer_default_def();
        FUZZ_CHECK(explorer_init(core, &def) == EXPLORE_OK);
        motion_cmd_t cmd;
        const explore_status_t rc = explorer_step(core, &f, &cmd);
        FUZZ_CHECK(rc == EXPLORE_OK || rc == EXPLORE_ERR_BAD_INPUT);
        FUZZ_CHECK(cmd.seq == f.seq && cmd.state <= (uint8_t)EXPLORER_STATE_FAULT);
    }
}

static void check_cmd(const uint8_t *p, size_t n)
{
    link_cmd_t c;
    uint8_t again[LINK_MAX_PAYLOAD];
    memset(&c, FILL, sizeof c);
    const link_error_t e = link_cmd_get(p, n, &c);
    if (e != LINK_OK) {
        FUZZ_CHECK(e == LINK_ERR_PAYLOAD && all_zero(&c, sizeof c));
        return;
    }
    FUZZ_CHECK(c.cmd.state <= (uint8_t)EXPLORER_STATE_FAULT);
    FUZZ_CHECK(c.result <= (uint8_t)LINK_STEP_BAD_FRAME);
    check_again(p, n, again, link_cmd_put(&c, again, sizeof again));
}

static void check_status(const uint8_t *p, size_t n)
{
    static link_status_t s;
    static uint8_t again[LINK_MAX_PAYLOAD];
    memset(&s, FILL, sizeof s);
    const link_error_t e = link_status_get(p, n, &s);
    if (e != LINK_OK) {
        FUZZ_CHECK(e == LINK_ERR_PAYLOAD && all_zero(&s, sizeof s));
        return;
    }
    FUZZ_CHECK(s.state <= (uint8_t)EXPLORER_STATE_FAULT);
    FUZZ_CHECK(s.mode <= (uint8_t)EXPLORER_MODE_HOLD);
    FUZZ_CHECK(s.search_result <= (uint8_t)EXPLORER_SEARCH_ABSENT);
    FUZZ_CHECK(s.landmark_count <= EXPLORE_MAX_LANDMARKS);
    FUZZ_CHECK(s.travel.mode <= (uint8_t)EXPLORER_TRAVEL_HOME);
    FUZZ_CHECK(s.control.last_cmd <= (uint8_t)EXPLORER_CTL_RESET);
    FUZZ_CHECK(s.control.last_result <= (uint8_t)EXPLORER_CTL_REFUSED_NO_HOME);
    FUZZ_CHECK(s.control.home <= (uint8_t)EXPLORER_HOME_FAILED);
    FUZZ_CHECK(s.control.paused <= 1u && s.control.estop <= 1u && s.control.stopped <= 1u &&
               s.control.home_known <= 1u);
    FUZZ_CHECK(s.travel.stage_count <= EXPLORE_MAX_PLAN_STEPS);
    FUZZ_CHECK(s.controller.rx.refused_by[0] == 0u);
    for (uint32_t k = 0; k < EXPLORE_MAX_LANDMARKS; ++k) {
        const explorer_landmark_report_t *l = &s.landmarks[k];
        if (k >= s.landmark_count) {
            FUZZ_CHECK(all_zero(l, sizeof *l));
            continue;
        }
        FUZZ_CHECK(l->state <= (uint8_t)EXPLORER_LANDMARK_LOST);
        FUZZ_CHECK(l->reason <= (uint8_t)EXPLORER_REASON_STOPPED);
    }
    for (uint32_t k = s.travel.stage_count; k < EXPLORE_MAX_PLAN_STEPS; ++k) {
        FUZZ_CHECK(s.travel.landmark_id[k] == 0u);
    }
    check_again(p, n, again, link_status_put(&s, again, sizeof again));
}

static void check_hello(const uint8_t *p, size_t n)
{
    link_hello_t h;
    uint8_t again[LINK_MAX_PAYLOAD];
    memset(&h, FILL, sizeof h);
    const link_error_t e = link_hello_get(p, n, &h);
    if (e != LINK_OK) {
        FUZZ_CHECK(e == LINK_ERR_PAYLOAD && all_zero(&h, sizeof h));
        return;
    }
    FUZZ_CHECK(h.cpu <= LINK_CPU_CORTEX_M3);
    check_again(p, n, again, link_hello_put(&h, again, sizeof again));
}

/* CONTROL: decoded exactly, and then to a real explorer as explorer_control takes it: answered,
 * whatever the command, and the answer one of its codes. */
static void check_control(const uint8_t *p, size_t n, explorer_t *core)
{
    link_control_t c;
    uint8_t again[LINK_MAX_PAYLOAD];
    memset(&c, FILL, sizeof c);
    const link_error_t e = link_control_get(p, n, &c);
    if (e != LINK_OK) {
        FUZZ_CHECK(e == LINK_ERR_PAYLOAD && all_zero(&c, sizeof c));
        return;
    }
    check_again(p, n, again, link_control_put(&c, again, sizeof again));
    if (core == NULL) {
        return; /* the receiver's target decodes only */
    }
    const explorer_def_t d = explorer_default_def();
    FUZZ_CHECK(explorer_init(core, &d) == EXPLORE_OK);
    explorer_control_result_t r = EXPLORER_CTL_NONE;
    FUZZ_CHECK(explorer_control(core, c.seq, c.cmd, c.arg, &r) == EXPLORE_OK);
    FUZZ_CHECK(r >= EXPLORER_CTL_ACCEPTED && r <= EXPLORER_CTL_REFUSED_NO_HOME);
    const explorer_control_status_t *s = explorer_control_status(core);
    FUZZ_CHECK(s->accepted + s->refused == 1u && s->last_seq == c.seq);
}

static void check_config(const uint8_t *p, size_t n, explorer_t *core)
{
    explorer_def_t d;
    uint8_t again[LINK_MAX_PAYLOAD];
    memset(&d, FILL, sizeof d);
    const link_error_t e = link_config_get(p, n, &d);
    if (e != LINK_OK) {
        FUZZ_CHECK(e == LINK_ERR_PAYLOAD && all_zero(&d, sizeof d));
        return;
    }
    FUZZ_CHECK((uint32_t)d.mode <= (uint32_t)EXPLORER_MODE_HOLD);
    check_again(p, n, again, link_config_put(&d, again, sizeof again));
    if (core == NULL) {
        return;
    }
    /* explorer_init judges the values: accepted or EXPLORE_ERR_ARG, and an accepted definition
     * takes frames (one with a ring and an observation, as the controller's first would be) */
    const explore_status_t st = explorer_init(core, &d);
    FUZZ_CHECK(st == EXPLORE_OK || st == EXPLORE_ERR_ARG);
    if (st != EXPLORE_OK) {
        return;
    }
    sensor_frame_t f;
    memset(&f, 0, sizeof f);
    f.seq = 1;
    f.utime = (int64_t)d.period_us;
    f.range_count = 16;
    f.range_max_mm = 3000;
    for (uint32_t i = 0; i < f.range_count; ++i) {
        f.range_mm[i] = (uint16_t)(500u + 100u * i);
    }
    f.obs_count = 1;
    f.obs[0].id = 1;
    f.obs[0].range_mm = 2000;
    f.obs[0].range_bound_mm = 40;
    f.obs[0].bearing_bound_bam = 800;
    f.obs[0].heading_bound_bam = 800;
    for (uint32_t k = 0; k < 3u; ++k) {
        motion_cmd_t cmd;
        FUZZ_CHECK(explorer_step(core, &f, &cmd) == EXPLORE_OK);
        FUZZ_CHECK(cmd.seq == f.seq && cmd.state <= (uint8_t)EXPLORER_STATE_DONE);
        FUZZ_CHECK(cmd.v_mm_s >= -d.cruise_mm_s && cmd.v_mm_s <= d.cruise_mm_s);
        f.seq++;
        f.utime += (int64_t)d.period_us;
    }
}

void link_check_payload(uint8_t type, const uint8_t *payload, size_t n, explorer_t *core)
{
    switch (type) {
    case LINK_TYPE_FRAME: check_frame(payload, n, core); break;
    case LINK_TYPE_CMD: check_cmd(payload, n); break;
    case LINK_TYPE_STATUS: check_status(payload, n); break;
    case LINK_TYPE_HELLO: check_hello(payload, n); break;
    case LINK_TYPE_CONFIG: check_config(payload, n, core); break;
    case LINK_TYPE_CONTROL: check_control(payload, n, core); break;
    default: break; /* TEXT: any bytes; other types have no payload decoder */
    }
}
