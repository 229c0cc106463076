/*
 * telemetry.c — explorer_status_t and relation_set_t from an explorer (DESIGN §5; paper §3 for
 * the landmark list, §4.2 for the relational map). See telemetry.h for the contract.
 *
 * Outward rounding of a relation's box. The core's box is exact in integers (mm, BAM) and
 * sound; converting it to doubles must not shrink it, or a consumer checking "does the box hold
 * the true transform" (hostsim's relation_containment) could see a sound box fail by one ulp.
 *   - mm → m: q = mm / 1000.0 is the correctly rounded quotient; fma(q, 1000, −mm) is the sign-
 *     exact residual q·1000 − mm (fma rounds once, and rounding keeps the sign), so one
 *     nextafter step fixes q onto the wanted side when it landed on the other.
 *   - BAM → rad: π is not a double. With π_lo = M_PI < π < π_hi = nextafter(M_PI, 4), the
 *     product bam·π_lo (bam ≥ 0) or bam·π_hi (bam < 0) is below the real bam·π; it is rounded
 *     down the same way (fma residual), and the division by 32768 is exact. Upper ends mirror.
 * C99's fma and nextafter are correctly rounded (glibc implements fma exactly in software
 * where the CPU has no fused multiply-add), so the result is the same on every host.
 */
#include "telemetry.h"

#include <math.h>
#include <string.h>

#include "explore/interval.h"
#include "explore/maps.h"
#include "explore/relmap.h"

/* Telemetry capacity: the status message carries the whole landmark list. */
typedef char telemetry_check_landmarks[(EXPLORE_MAX_LANDMARKS <=
                                        EXPLORE_EXPLORER_STATUS_T_MAX_LANDMARKS) ? 1 : -1];
typedef char telemetry_check_landmarks_array[
    (sizeof(((explore_explorer_status_t *)0)->landmarks) / sizeof(explore_landmark_report_t) ==
     EXPLORE_EXPLORER_STATUS_T_MAX_LANDMARKS) ? 1 : -1];
typedef char telemetry_check_reasons[
    (FRAME_CODEC_RESULT_COUNT <= EXPLORE_EXPLORER_STATUS_T_REJECT_REASONS &&
     sizeof(((explore_explorer_status_t *)0)->packets_rejected_by_reason) / sizeof(int64_t) ==
         (size_t)EXPLORE_EXPLORER_STATUS_T_REJECT_REASONS) ? 1 : -1];

/* The core's enums carry the wire's values (explorer.h says so; checked here). */
#define TELEMETRY_CHECK(name, cond) typedef char telemetry_check_##name[(cond) ? 1 : -1]
TELEMETRY_CHECK(mode_explore, EXPLORER_MODE_EXPLORE == EXPLORE_EXPLORER_STATUS_T_MODE_EXPLORE);
TELEMETRY_CHECK(mode_search, EXPLORER_MODE_SEARCH == EXPLORE_EXPLORER_STATUS_T_MODE_SEARCH);
TELEMETRY_CHECK(mode_hold, EXPLORER_MODE_HOLD == EXPLORE_EXPLORER_STATUS_T_MODE_HOLD);
TELEMETRY_CHECK(search_none, EXPLORER_SEARCH_NONE == EXPLORE_EXPLORER_STATUS_T_SEARCH_NONE);
TELEMETRY_CHECK(search_found, EXPLORER_SEARCH_FOUND == EXPLORE_EXPLORER_STATUS_T_SEARCH_FOUND);
TELEMETRY_CHECK(search_absent, EXPLORER_SEARCH_ABSENT == EXPLORE_EXPLORER_STATUS_T_SEARCH_ABSENT);
TELEMETRY_CHECK(lm_unseen, EXPLORER_LANDMARK_UNSEEN == EXPLORE_LANDMARK_REPORT_T_STATE_UNSEEN);
TELEMETRY_CHECK(lm_seen, EXPLORER_LANDMARK_SEEN == EXPLORE_LANDMARK_REPORT_T_STATE_SEEN);
TELEMETRY_CHECK(lm_visited, EXPLORER_LANDMARK_VISITED == EXPLORE_LANDMARK_REPORT_T_STATE_VISITED);
TELEMETRY_CHECK(lm_unreachable,
                EXPLORER_LANDMARK_UNREACHABLE == EXPLORE_LANDMARK_REPORT_T_STATE_UNREACHABLE);
TELEMETRY_CHECK(lm_lost, EXPLORER_LANDMARK_LOST == EXPLORE_LANDMARK_REPORT_T_STATE_LOST);
TELEMETRY_CHECK(reason_none, EXPLORER_REASON_NONE == EXPLORE_LANDMARK_REPORT_T_REASON_NONE);
TELEMETRY_CHECK(reason_no_path, EXPLORER_REASON_NO_PATH == EXPLORE_LANDMARK_REPORT_T_REASON_NO_PATH);
TELEMETRY_CHECK(reason_blocked, EXPLORER_REASON_BLOCKED == EXPLORE_LANDMARK_REPORT_T_REASON_BLOCKED);
TELEMETRY_CHECK(reason_not_reacquired,
                EXPLORER_REASON_NOT_REACQUIRED == EXPLORE_LANDMARK_REPORT_T_REASON_NOT_REACQUIRED);
TELEMETRY_CHECK(reason_capacity, EXPLORER_REASON_CAPACITY == EXPLORE_LANDMARK_REPORT_T_REASON_CAPACITY);
TELEMETRY_CHECK(reason_inconsistent,
                EXPLORER_REASON_INCONSISTENT == EXPLORE_LANDMARK_REPORT_T_REASON_INCONSISTENT);
TELEMETRY_CHECK(reason_gave_up, EXPLORER_REASON_GAVE_UP == EXPLORE_LANDMARK_REPORT_T_REASON_GAVE_UP);

static const double MM_PER_M = 1000.0;
/* M_PI is not C99; this literal rounds to the same double, the one just below π. */
static const double PI_BELOW = 3.14159265358979323846;
static const double BAM_PER_HALF_TURN = 32768.0;

static int64_t saturate_i64(uint64_t v)
{
    return v > (uint64_t)INT64_MAX ? INT64_MAX : (int64_t)v;
}

static int32_t saturate_i32(uint64_t v)
{
    return v > (uint64_t)INT32_MAX ? INT32_MAX : (int32_t)v;
}

double telemetry_mm_to_m_lo(int32_t mm)
{
    if (mm <= -INTERVAL_INF) {
        return -INFINITY;
    }
    double a = (double)mm;
    double q = a / MM_PER_M;
    if (fma(q, MM_PER_M, -a) > 0.0) {
        q = nextafter(q, -INFINITY); /* q·1000 > mm: q is above the real quotient */
    }
    return q;
}

double telemetry_mm_to_m_hi(int32_t mm)
{
    if (mm >= INTERVAL_INF) {
        return INFINITY;
    }
    double a = (double)mm;
    double q = a / MM_PER_M;
    if (fma(q, MM_PER_M, -a) < 0.0) {
        q = nextafter(q, INFINITY);
    }
    return q;
}

/* a·b rounded towards −∞ (sign-exact residual by fma). */
static double mul_down(double a, double b)
{
    double p = a * b;
    if (fma(a, b, -p) < 0.0) {
        p = nextafter(p, -INFINITY); /* the exact product is below p */
    }
    return p;
}

/* a·b rounded towards +∞. */
static double mul_up(double a, double b)
{
    double p = a * b;
    if (fma(a, b, -p) > 0.0) {
        p = nextafter(p, INFINITY);
    }
    return p;
}

double telemetry_bam_to_rad_lo(int32_t bam)
{
    const double pi_above = nextafter(PI_BELOW, 4.0);
    double b = (double)bam;
    return mul_down(b, bam >= 0 ? PI_BELOW : pi_above) / BAM_PER_HALF_TURN;
}

double telemetry_bam_to_rad_hi(int32_t bam)
{
    const double pi_above = nextafter(PI_BELOW, 4.0);
    double b = (double)bam;
    return mul_up(b, bam >= 0 ? pi_above : PI_BELOW) / BAM_PER_HALF_TURN;
}

/* Every "a fixed pool was full" counter of the maps, summed (DESIGN §4: full is a status,
 * counted where it happens). */
static uint64_t pool_full_total(const explore_maps_t *maps)
{
    const relmap_counters_t *rc = relmap_counters(&maps->relmap);
    uint64_t n = 0;
    if (rc != NULL) {
        n += rc->full;
    }
    n += maps->counters.landmarks_refused;
    n += maps->places.dropped_pool_full;
    n += maps->graph.counters.edges_dropped_full;
    return n;
}

void telemetry_fill_status(const explorer_t *ex, const telemetry_host_t *host,
                           explore_explorer_status_t *msg)
{
    memset(msg, 0, sizeof *msg);
    msg->utime = host->utime;
    msg->seq = host->seq;
    msg->state = (int8_t)explorer_state(ex);
    msg->mode = (int8_t)host->mode;
    msg->search_target = host->search_target;
    msg->search_result = (int8_t)explorer_search_result(ex);

    msg->packets = saturate_i64(host->packets);
    msg->commands = saturate_i64(host->commands);
    msg->packets_rejected = saturate_i64(host->rejected);
    for (int i = 0; i < FRAME_CODEC_RESULT_COUNT; ++i) {
        msg->packets_rejected_by_reason[i] = saturate_i64(host->rejected_by_reason[i]);
    }

    const explorer_counters_t *c = explorer_counters(ex);
    msg->frames = (int64_t)c->frames;
    msg->frames_rejected = (int64_t)c->frames_rejected;
    msg->obs_rejected = (int64_t)c->obs_rejected;
    msg->beams_rejected = (int64_t)c->beams_rejected;
    const relmap_counters_t *rc = relmap_counters(&ex->maps.relmap);
    msg->inconsistencies = rc != NULL ? (int64_t)rc->inconsistencies : 0;
    msg->pool_full = saturate_i64(pool_full_total(&ex->maps));

    uint32_t count = explorer_landmark_count(ex);
    if (count > (uint32_t)EXPLORE_EXPLORER_STATUS_T_MAX_LANDMARKS) {
        count = (uint32_t)EXPLORE_EXPLORER_STATUS_T_MAX_LANDMARKS; /* not at these capacities */
    }
    int16_t used = 0;
    for (uint32_t k = 0; k < count; ++k) {
        explorer_landmark_report_t r;
        if (explorer_landmark(ex, k, &r) != EXPLORE_OK) {
            break; /* the list is shorter than its count said: report what there is */
        }
        explore_landmark_report_t *w = &msg->landmarks[used];
        w->id = (int32_t)r.id;
        w->state = (int8_t)r.state;
        w->reason = (int8_t)r.reason;
        w->inside_obstacle_landmark = r.inside_of;
        w->closest_approach_m =
            r.closest_mm >= 0 ? (float)((double)r.closest_mm / MM_PER_M) : -1.0f;
        used++;
    }
    msg->landmark_count = used;
}

void telemetry_fill_relations(const explorer_t *ex, int64_t utime, explore_relation_t *storage,
                              uint32_t capacity, explore_relation_set_t *msg)
{
    const relmap_t *map = &ex->maps.relmap;
    const uint16_t n = relmap_count(map);
    uint32_t used = 0;
    for (uint16_t k = 0; k < n && used < capacity; ++k) {
        const relmap_relation_t *r = relmap_relation_at(map, k);
        if (r == NULL) {
            break;
        }
        const int32_t from_id = maps_landmark_id(&ex->maps, r->slot_lo);
        const int32_t to_id = maps_landmark_id(&ex->maps, r->slot_hi);
        if (from_id < 0 || to_id < 0) {
            continue; /* a relation of a slot without a landmark: nothing to name it by */
        }
        explore_relation_t *w = &storage[used];
        memset(w, 0, sizeof *w);
        /* r->pose is slot_lo←slot_hi: p_lo = R(θ)·p_hi + t, exactly relation_t's from←to. */
        w->from_id = from_id;
        w->to_id = to_id;
        w->tx_lo_m = telemetry_mm_to_m_lo(r->pose.x.lo);
        w->tx_hi_m = telemetry_mm_to_m_hi(r->pose.x.hi);
        w->ty_lo_m = telemetry_mm_to_m_lo(r->pose.y.lo);
        w->ty_hi_m = telemetry_mm_to_m_hi(r->pose.y.hi);
        w->theta_lo_rad = telemetry_bam_to_rad_lo(r->pose.theta.lo);
        w->theta_hi_rad = telemetry_bam_to_rad_hi(r->pose.theta.hi);
        w->fused_count = saturate_i32(r->fused);
        w->inconsistent_count = (int32_t)r->inconsistencies;
        used++;
    }
    msg->utime = utime;
    msg->count = (int32_t)used;
    msg->relations = storage;
}
