/*
 * nav.c — motion primitives and pose tracks (see nav.h).
 *
 * Boundary following is a right-hand wall follower on a ring of range beams that holds the
 * closest point of the boundary on the right abeam at follow_mm: a heading error towards that
 * point (and a lean into it or away from it for the distance error) turns the robot. Along a
 * straight wall the point lies between two beams, on the line through their hits; round a
 * convex corner, a pillar or a slab's end it moves behind abeam and the robot turns right with
 * it, on a circle of about follow_mm, so at a doorway it goes round the slab's end into the gap
 * and on along the far side (the far slab's end, across the gap, is never joined to the near
 * one). A wall ahead turns the robot left on the spot (concave corners); a boundary lost
 * curves it right; a bump moves it away from the nearest return. It works the same for
 * transparent obstacles, which the range ring sees like any other (paper §2).
 */
#include "nav.h"

#include <string.h>
#include "geom.h"
#include "imath.h"
#include "trig.h"

#define DEG(d) ((int32_t)((d) * 65536 / 360))

/* The beam's direction relative to the heading, wrapped into [-32768, 32768). */
static int32_t beam_angle(uint32_t k, uint32_t n)
{
    return trig_wrap_bam((int32_t)((k * 65536u) / n));
}

int32_t nav_max_speed_mm_s(const nav_def_t *def)
{
    return def->cruise_mm_s > NAV_BACKOFF_MM_S ? def->cruise_mm_s : NAV_BACKOFF_MM_S;
}

int32_t nav_min_range(const sensor_frame_t *f, int32_t from_bam, int32_t to_bam)
{
    int32_t best = f->range_max_mm;
    for (uint32_t k = 0; k < f->range_count; ++k) {
        int32_t a = beam_angle(k, f->range_count);
        if (a >= from_bam && a <= to_bam && f->range_mm[k] < best) {
            best = f->range_mm[k];
        }
    }
    return best;
}

int32_t nav_range_toward(const sensor_frame_t *f, int32_t angle_bam)
{
    if (f->range_count == 0u) {
        return f->range_max_mm;
    }
    uint32_t a = (uint32_t)angle_bam & 0xFFFFu;
    uint32_t k = ((a * f->range_count) + 32768u) >> 16;
    return f->range_mm[k % f->range_count];
}

bool nav_blocked_ahead(const sensor_frame_t *f, int32_t clear_mm)
{
    return f->bumper || nav_min_range(f, -DEG(30), DEG(30)) < clear_mm;
}

/* The closest point of the boundary on the robot's right, as a distance and a bearing. The
 * beams from behind the right (-160°) round to just left of ahead (+25°) give hit points; two
 * neighbouring hits closer together than `join_mm` are taken as one stretch of boundary, and the
 * closest point of that segment counts (on a straight wall it is the foot of the perpendicular,
 * between the beams); hits farther apart are separate points, with open space between them: a
 * doorway is never bridged. False when no beam there hit anything. */
static bool closest_on_right(const sensor_frame_t *f, int32_t join_mm, int32_t *dist_mm, int32_t *bearing_bam)
{
    int64_t best = -1;
    int32_t bx = 0, by = 0;
    int32_t px = 0, py = 0;
    bool prev = false;
    const int64_t join2 = (int64_t)join_mm * join_mm;
    for (uint32_t i = 0; i < f->range_count; ++i) {
        /* walk the beams clockwise from +25° round to -160° */
        const uint32_t k = (f->range_count - i + (f->range_count * 25u + 359u) / 360u) % f->range_count;
        const int32_t a = beam_angle(k, f->range_count);
        const int32_t r = f->range_mm[k];
        if (a > DEG(25) || a < -DEG(160)) {
            prev = false;
            continue;
        }
        if (r >= f->range_max_mm) {
            prev = false;
            continue;
        }
        const int32_t x = (int32_t)imath_shr_floor((int64_t)trig_cos(a) * r, TRIG_SHIFT);
        const int32_t y = (int32_t)imath_shr_floor((int64_t)trig_sin(a) * r, TRIG_SHIFT);
        int32_t cx = x, cy = y;
        if (prev) { /* the segment from the previous hit: its point closest to the robot */
            const int64_t ux = (int64_t)x - px, uy = (int64_t)y - py;
            const int64_t den = ux * ux + uy * uy;
            if (den > 0 && den <= join2) {
                int64_t num = -((int64_t)px * ux + (int64_t)py * uy);
                num = num < 0 ? 0 : (num > den ? den : num);
                cx = px + (int32_t)((num * ux) / den);
                cy = py + (int32_t)((num * uy) / den);
            }
        }
        const int64_t d2 = (int64_t)cx * cx + (int64_t)cy * cy;
        if (best < 0 || d2 < best) {
            best = d2;
            bx = cx;
            by = cy;
        }
        px = x;
        py = y;
        prev = true;
    }
    if (best < 0) {
        return false;
    }
    *dist_mm = (int32_t)imath_isqrt64((uint64_t)best);
    *bearing_bam = geom_atan2_bam(by, bx);
    return true;
}

nav_cmd_t nav_follow_right(const nav_def_t *def, const sensor_frame_t *f)
{
    nav_cmd_t c;
    const int32_t want = def->follow_mm;
    const int32_t front = nav_min_range(f, -DEG(25), DEG(25));
    int32_t d, b;
    if (f->bumper) {
        /* away from the nearest return: back off from one ahead, pull forward from one
         * behind, turning the contact away from the side it is on */
        uint32_t kmin = 0;
        for (uint32_t k = 1; k < f->range_count; ++k) {
            if (f->range_mm[k] < f->range_mm[kmin]) {
                kmin = k;
            }
        }
        const int32_t a = f->range_count != 0u ? beam_angle(kmin, f->range_count) : 0;
        c.v_mm_s = (a >= -DEG(90) && a <= DEG(90)) ? -NAV_BACKOFF_MM_S : NAV_BACKOFF_MM_S;
        c.omega_bam_s = a <= DEG(30) && a >= -DEG(150) ? NAV_BAM_PER_RAD * 8 / 10 : -(NAV_BAM_PER_RAD * 8 / 10);
    } else if (front < want + 150) {          /* wall ahead: turn left on the spot */
        c.v_mm_s = 0;
        c.omega_bam_s = NAV_BAM_PER_RAD;
    } else if (!closest_on_right(f, want, &d, &b) || d > 2 * want) { /* boundary lost: curve right round it */
        c.v_mm_s = def->cruise_mm_s * 6 / 10;
        c.omega_bam_s = -(NAV_BAM_PER_RAD * 9 / 10);
    } else {
        /* hold the closest point abeam on the right (-90°) at `want`: too far, aim into it
         * (up to 60°), too near, away from it; 2 rad/s per rad of heading error */
        const int32_t lean = imath_clamp_i32(((d - want) * NAV_BAM_PER_RAD) / 200, -DEG(60), DEG(60)); /* 1 rad per 200 mm */
        const int32_t err = trig_wrap_bam(b + DEG(90) - lean); /* > 0: turn left */
        const int32_t aerr = err < 0 ? -err : err;
        c.omega_bam_s = imath_clamp_i32(2 * err, -NAV_BAM_PER_RAD, NAV_BAM_PER_RAD);
        /* full follow speed while roughly on course, slower the more it has to turn */
        const int32_t top = def->cruise_mm_s * 8 / 10, low = def->cruise_mm_s * 2 / 10;
        c.v_mm_s = aerr <= DEG(20) ? top
                   : (aerr >= DEG(90) ? low : top - ((top - low) * (aerr - DEG(20))) / (DEG(90) - DEG(20)));
    }
    return c;
}

nav_cmd_t nav_follow_left(const nav_def_t *def, const sensor_frame_t *f)
{
    /* the ring mirrored about the heading: beam k of n (at k/n of a turn) is read as beam
     * (n - k) mod n; only what nav_follow_right reads is set */
    sensor_frame_t m;
    memset(&m, 0, sizeof m);
    const uint32_t n = f->range_count <= EXPLORE_MAX_RANGE_BEAMS ? f->range_count : EXPLORE_MAX_RANGE_BEAMS;
    m.range_count = (uint8_t)n;
    m.range_max_mm = f->range_max_mm;
    m.bumper = f->bumper;
    for (uint32_t k = 0; k < n; ++k) {
        m.range_mm[k] = f->range_mm[(n - k) % n];
    }
    nav_cmd_t c = nav_follow_right(def, &m);
    c.omega_bam_s = -c.omega_bam_s;
    return c;
}

int32_t nav_nearest_front_bearing(const sensor_frame_t *f)
{
    int32_t best_a = 0;
    int32_t best_r = INT32_MAX;
    for (uint32_t k = 0; k < f->range_count && k < EXPLORE_MAX_RANGE_BEAMS; ++k) {
        const int32_t a = beam_angle(k, f->range_count);
        if (a >= -DEG(90) && a <= DEG(90) && (int32_t)f->range_mm[k] < best_r) {
            best_r = (int32_t)f->range_mm[k];
            best_a = a;
        }
    }
    return best_a;
}

nav_cmd_t nav_go_to(const nav_def_t *def, int32_t dx_mm, int32_t dy_mm)
{
    nav_cmd_t c;
    const int32_t b = geom_atan2_bam(dy_mm, dx_mm);
    const int32_t ab = b < 0 ? -b : b;
    c.omega_bam_s = imath_clamp_i32(b * 2, -NAV_BAM_PER_RAD, NAV_BAM_PER_RAD); /* 2 rad/s per rad */
    if (ab > DEG(60)) {
        c.v_mm_s = 0;
    } else {
        const uint32_t d = imath_hypot_mm(dx_mm, dy_mm);
        int32_t v = def->cruise_mm_s;
        if (d < 600u) {
            v = v / 2;
        }
        c.v_mm_s = ab > DEG(25) ? v / 3 : v;
    }
    return c;
}

nav_cmd_t nav_go_toward(const nav_def_t *def, int32_t dist_mm, int32_t bearing_bam)
{
    const int64_t c = trig_cos(bearing_bam), s = trig_sin(bearing_bam);
    return nav_go_to(def, (int32_t)imath_shr_floor(c * dist_mm, TRIG_SHIFT),
                     (int32_t)imath_shr_floor(s * dist_mm, TRIG_SHIFT));
}

/* The point estimate composed with one increment, exactly: the rotated increment in Q15 with
 * the parts of a mm carried from the increments before (x_frac, y_frac), so that dead reckoning
 * adds no drift of its own. (Rounded down to the mm at each increment, as a bound would be, it
 * lost half a mm on average along both axes of the landmark's frame: metres after a few thousand
 * frames out of sight, the estimate in the next room.) It has no bound. One that would leave
 * ±NAV_ESTIMATE_LIMIT_MM of its landmark is dropped (valid = 0) rather than wrapped: the landmark
 * is then as unknown as one never seen. */
static void estimate_odometry(nav_estimate_t *e, int32_t dx_mm, int32_t dy_mm, int32_t dtheta_bam)
{
    const int64_t c = trig_cos(e->theta_bam), s = trig_sin(e->theta_bam);
    const int64_t ax = c * dx_mm - s * dy_mm + e->x_frac; /* Q15 */
    const int64_t ay = s * dx_mm + c * dy_mm + e->y_frac;
    const int64_t dx = imath_shr_floor(ax, 15u);
    const int64_t dy = imath_shr_floor(ay, 15u);
    e->x_frac = (int16_t)(ax - dx * 32768); /* 0..32767 */
    e->y_frac = (int16_t)(ay - dy * 32768);
    const int64_t x = (int64_t)e->x_mm + dx, y = (int64_t)e->y_mm + dy;
    if (x > NAV_ESTIMATE_LIMIT_MM || x < -NAV_ESTIMATE_LIMIT_MM || y > NAV_ESTIMATE_LIMIT_MM ||
        y < -NAV_ESTIMATE_LIMIT_MM) {
        e->valid = 0;
        return;
    }
    e->x_mm = (int32_t)x;
    e->y_mm = (int32_t)y;
    e->theta_bam = trig_wrap_bam(e->theta_bam + dtheta_bam);
}

/* The odometry bounds of explorer_odometry_bounds_t, each term rounded down (the defaults, 30 ‰
 * + 5 mm and 30 ‰ + 100 BAM/m + 20 BAM, give 3 % of the translation + 5 mm and 3 % of the
 * rotation + 0.1 BAM per mm travelled + 20 BAM). Worked in 64 bits: no term overflows within
 * the ranges explorer_init accepts. */
/* a · permille / 1000, rounded down, in 32-bit arithmetic when the product fits (always for
 * real odometry: one hardware division on a Cortex-M instead of a 64-bit library one). */
static uint64_t per_mille(uint64_t a, uint32_t permille)
{
    const uint64_t p = a * permille;
    return p <= UINT32_MAX ? (uint64_t)((uint32_t)p / 1000u) : p / 1000u;
}

nav_odometry_t nav_odometry(const explorer_odometry_bounds_t *b, int32_t dx_mm, int32_t dy_mm, int32_t dtheta_bam)
{
    nav_odometry_t o;
    o.dx_mm = dx_mm;
    o.dy_mm = dy_mm;
    o.dtheta_bam = dtheta_bam;
    const uint64_t d = imath_hypot_mm(dx_mm, dy_mm);
    const uint64_t adt = (uint64_t)(dtheta_bam < 0 ? -(int64_t)dtheta_bam : (int64_t)dtheta_bam);
    const uint64_t e_t64 = per_mille(d, (uint32_t)b->trans_permille) + (uint64_t)b->trans_mm;
    const uint64_t e_r64 = per_mille(adt, (uint32_t)b->rot_permille) + per_mille(d, (uint32_t)b->rot_bam_per_m) +
                           (uint64_t)b->rot_bam;
    const uint32_t e_t = e_t64 > UINT32_MAX ? UINT32_MAX : (uint32_t)e_t64;
    const uint32_t e_r = e_r64 > UINT32_MAX ? UINT32_MAX : (uint32_t)e_r64;
    o.step = ipose_make(interval_around(dx_mm, e_t), interval_around(dy_mm, e_t), interval_angle_around(dtheta_bam, e_r));
    return o;
}

/* Carry a valid track over a step box; dropped when it grew too wide to act on. */
static void track_compose(nav_track_t *t, ipose_t step)
{
    t->pose = ipose_compose(t->pose, step);
    if (interval_width(t->pose.x) > NAV_TRACK_MAX_WIDTH_MM ||
        interval_width(t->pose.y) > NAV_TRACK_MAX_WIDTH_MM || interval_angle_is_full(t->pose.theta)) {
        t->valid = 0;
    }
}

void nav_track_odometry_by(nav_track_t *t, const nav_odometry_t *o)
{
    if (t->est.valid) {
        estimate_odometry(&t->est, o->dx_mm, o->dy_mm, o->dtheta_bam);
    }
    if (!t->valid) {
        return;
    }
    track_compose(t, o->step);
}

/* rate · us / 10^6, rounded up, for a rate below 2^17 per second and us <= NAV_UNSEEN_MAX_US
 * (< 2^34): the product stays below 2^51, the result below 2^31. */
static uint32_t per_second_ceil(uint64_t rate, uint64_t us)
{
    const uint64_t q = (rate * us + 999999u) / 1000000u;
    return q > (uint64_t)INT32_MAX ? (uint32_t)INT32_MAX : (uint32_t)q;
}

void nav_unseen_motion(const nav_def_t *def, uint64_t missing_us, uint32_t margin_pct, uint32_t *dist_mm,
                       uint32_t *turn_bam)
{
    const uint64_t us = missing_us > NAV_UNSEEN_MAX_US ? NAV_UNSEEN_MAX_US : missing_us;
    const uint64_t pct = 100u + (uint64_t)(margin_pct > 1000u ? 1000u : margin_pct);
    /* the rates with the margin, rounded up: at most 3000 mm/s and 10430 BAM/s times 11 */
    const uint64_t v = ((uint64_t)nav_max_speed_mm_s(def) * pct + 99u) / 100u;
    const uint64_t w = ((uint64_t)NAV_MAX_TURN_BAM_S * pct + 99u) / 100u;
    *dist_mm = per_second_ceil(v, us);
    *turn_bam = per_second_ceil(w, us);
}

void nav_track_unseen_motion(nav_track_t *t, uint32_t dist_mm, uint32_t turn_bam)
{
    if (!t->valid || (dist_mm == 0u && turn_bam == 0u)) {
        return;
    }
    track_compose(t, ipose_make(interval_around(0, dist_mm), interval_around(0, dist_mm),
                                interval_angle_around(0, turn_bam)));
}

void nav_track_odometry(nav_track_t *t, const explorer_odometry_bounds_t *b, int32_t dx_mm, int32_t dy_mm,
                        int32_t dtheta_bam)
{
    const nav_odometry_t o = nav_odometry(b, dx_mm, dy_mm, dtheta_bam);
    nav_track_odometry_by(t, &o);
}

void nav_track_sighting(nav_track_t *t, const ipose_t *meas, uint32_t frame)
{
    ipose_t both;
    if (t->valid && ipose_intersect(&both, t->pose, *meas) == EXPLORE_OK) {
        t->pose = both;
    } else {
        t->pose = *meas;
    }
    t->valid = 1;
    t->seen_frame = frame;
    nav_track_set_estimate(t, &t->pose);
}

void nav_track_set_estimate(nav_track_t *t, const ipose_t *pose)
{
    t->est.x_mm = interval_mid(pose->x);
    t->est.y_mm = interval_mid(pose->y);
    t->est.theta_bam = interval_mid(pose->theta);
    t->est.x_frac = 16384; /* the middle of the mm */
    t->est.y_frac = 16384;
    t->est.valid = 1;
}

bool nav_track_estimate_landmark(const nav_track_t *t, int32_t *dist_mm, int32_t *bearing_bam)
{
    if (!t->est.valid) {
        return false;
    }
    const int32_t x = t->est.x_mm, y = t->est.y_mm;
    *dist_mm = (int32_t)imath_hypot_mm(x, y);
    *bearing_bam = trig_wrap_bam(geom_atan2_bam(-y, -x) - t->est.theta_bam);
    return true;
}

bool nav_track_estimate_to_robot(const nav_track_t *t, int32_t x_mm, int32_t y_mm, int32_t *dx_mm,
                                 int32_t *dy_mm)
{
    if (!t->est.valid) {
        return false;
    }
    const int64_t vx = (int64_t)x_mm - t->est.x_mm, vy = (int64_t)y_mm - t->est.y_mm;
    const int64_t c = trig_cos(t->est.theta_bam), s = trig_sin(t->est.theta_bam);
    int64_t dx, dy;
    imath_rotate_q15(c, -s, vx, vy, &dx, &dy); /* back by the estimate's heading */
    *dx_mm = (int32_t)dx;
    *dy_mm = (int32_t)dy;
    return true;
}

void nav_track_landmark(const nav_track_t *t, int32_t *dist_mm, int32_t *bearing_bam)
{
    const int32_t x = interval_mid(t->pose.x);
    const int32_t y = interval_mid(t->pose.y);
    const int32_t th = interval_mid(t->pose.theta);
    *dist_mm = (int32_t)imath_hypot_mm(x, y);
    *bearing_bam = trig_wrap_bam(geom_atan2_bam(-y, -x) - th);
}
