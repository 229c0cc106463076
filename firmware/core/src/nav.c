/*
 * nav.c — motion primitives and pose tracks (see nav.h).
 *
 * Boundary following is the classic right-hand wall follower on a ring of range beams: the
 * closest return on the right side is held at follow_mm by a proportional turn; a wall ahead
 * turns the robot left (concave corners); a right side that opens up curves it right (convex
 * corners and the ends of thin obstacles); a bump backs it off. It works the same for
 * transparent obstacles, which the range ring sees like any other (paper §2).
 */
#include "explore/nav.h"
#include "explore/geom.h"
#include "explore/trig.h"

#define DEG(d) ((int32_t)((d) * 65536 / 360))

static int32_t clamp32(int32_t v, int32_t lo, int32_t hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

/* The beam's direction relative to the heading, wrapped into [-32768, 32768). */
static int32_t beam_angle(uint32_t k, uint32_t n)
{
    return trig_wrap_bam((int32_t)((k * 65536u) / n));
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

nav_cmd_t nav_follow_right(const nav_def_t *def, const sensor_frame_t *f)
{
    nav_cmd_t c;
    const int32_t want = def->follow_mm;
    const int32_t front = nav_min_range(f, -DEG(25), DEG(25));
    const int32_t front_right = nav_min_range(f, -DEG(70), -DEG(25));
    const int32_t right = nav_min_range(f, -DEG(115), -DEG(65));
    if (f->bumper) {
        c.v_mm_s = -100;
        c.omega_bam_s = NAV_BAM_PER_RAD * 8 / 10;
    } else if (front < want + 150) {          /* wall ahead: turn left on the spot */
        c.v_mm_s = 0;
        c.omega_bam_s = NAV_BAM_PER_RAD;
    } else if (front_right < want * 8 / 10) { /* closing in on the front right: veer left */
        c.v_mm_s = def->cruise_mm_s / 2;
        c.omega_bam_s = NAV_BAM_PER_RAD / 2;
    } else if (right > 2 * want && front_right > 2 * want) { /* wall lost: curve right round it */
        c.v_mm_s = def->cruise_mm_s * 6 / 10;
        c.omega_bam_s = -(NAV_BAM_PER_RAD * 9 / 10);
    } else {                                  /* hold the wall at `want` */
        const int32_t err = right - want;     /* > 0: too far, turn right */
        c.omega_bam_s = clamp32(-(err * NAV_BAM_PER_RAD) / 1000, -NAV_BAM_PER_RAD, NAV_BAM_PER_RAD); /* 1 rad/s per m */
        c.v_mm_s = def->cruise_mm_s * 8 / 10;
    }
    return c;
}

nav_cmd_t nav_go_to(const nav_def_t *def, int32_t dx_mm, int32_t dy_mm)
{
    nav_cmd_t c;
    const int32_t b = geom_atan2_bam(dy_mm, dx_mm);
    const int32_t ab = b < 0 ? -b : b;
    c.omega_bam_s = clamp32(b * 2, -NAV_BAM_PER_RAD, NAV_BAM_PER_RAD); /* 2 rad/s per rad */
    if (ab > DEG(60)) {
        c.v_mm_s = 0;
    } else {
        const uint32_t d = geom_isqrt64((uint64_t)((int64_t)dx_mm * dx_mm + (int64_t)dy_mm * dy_mm));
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
    return nav_go_to(def, (int32_t)interval_shr_floor(c * dist_mm, TRIG_SHIFT),
                     (int32_t)interval_shr_floor(s * dist_mm, TRIG_SHIFT));
}

/* Odometry bounds: 3 % of the translation + 5 mm; 3 % of the rotation + 0.01 rad per metre
 * travelled + 20 BAM. */
/* The point estimate composed with one increment, exactly (rounded down): it has no bound. */
static void estimate_odometry(nav_estimate_t *e, int32_t dx_mm, int32_t dy_mm, int32_t dtheta_bam)
{
    const int64_t c = trig_cos(e->theta_bam), s = trig_sin(e->theta_bam);
    e->x_mm += (int32_t)interval_shr_floor(c * dx_mm - s * dy_mm, TRIG_SHIFT);
    e->y_mm += (int32_t)interval_shr_floor(s * dx_mm + c * dy_mm, TRIG_SHIFT);
    e->theta_bam = trig_wrap_bam(e->theta_bam + dtheta_bam);
}

void nav_track_odometry(nav_track_t *t, int32_t dx_mm, int32_t dy_mm, int32_t dtheta_bam)
{
    if (t->est.valid) {
        estimate_odometry(&t->est, dx_mm, dy_mm, dtheta_bam);
    }
    if (!t->valid) {
        return;
    }
    const uint32_t d = geom_isqrt64((uint64_t)((int64_t)dx_mm * dx_mm + (int64_t)dy_mm * dy_mm));
    const uint32_t e_t = d * 3u / 100u + 5u;
    const uint32_t adt = (uint32_t)(dtheta_bam < 0 ? -dtheta_bam : dtheta_bam);
    const uint32_t e_r = adt * 3u / 100u + d / 10u + 20u;
    const ipose_t step = ipose_make(interval_around(dx_mm, e_t), interval_around(dy_mm, e_t),
                                    interval_angle_around(dtheta_bam, e_r));
    t->pose = ipose_compose(t->pose, step);
    if (interval_width(t->pose.x) > NAV_TRACK_MAX_WIDTH_MM ||
        interval_width(t->pose.y) > NAV_TRACK_MAX_WIDTH_MM || interval_angle_is_full(t->pose.theta)) {
        t->valid = 0;
    }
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
    t->est.valid = 1;
}

bool nav_track_estimate_landmark(const nav_track_t *t, int32_t *dist_mm, int32_t *bearing_bam)
{
    if (!t->est.valid) {
        return false;
    }
    const int32_t x = t->est.x_mm, y = t->est.y_mm;
    *dist_mm = (int32_t)geom_isqrt64((uint64_t)((int64_t)x * x + (int64_t)y * y));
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
    *dx_mm = (int32_t)interval_shr_floor(c * vx + s * vy, TRIG_SHIFT);
    *dy_mm = (int32_t)interval_shr_floor(c * vy - s * vx, TRIG_SHIFT);
    return true;
}

void nav_track_landmark(const nav_track_t *t, int32_t *dist_mm, int32_t *bearing_bam)
{
    const int32_t x = interval_mid(t->pose.x);
    const int32_t y = interval_mid(t->pose.y);
    const int32_t th = interval_mid(t->pose.theta);
    *dist_mm = (int32_t)geom_isqrt64((uint64_t)((int64_t)x * x + (int64_t)y * y));
    *bearing_bam = trig_wrap_bam(geom_atan2_bam(-y, -x) - th);
}
