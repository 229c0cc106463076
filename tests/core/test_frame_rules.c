/*
 * test_frame_rules.c — the sequence and time rule of explorer_step (frame.h): gaps, wrap-around,
 * duplicates and replays, another sequence, time going backwards, a restarted sender, no single
 * frame wedging the core; the motion of lost frames keeping the true pose inside every pose box;
 * a landmark id reported more than once in a frame; the commands within the speed bound that
 * widening assumes.
 *
 * The true pose in the lost-motion tests is worked out in double precision, independently of
 * the core's integer arithmetic.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include "explore/explorer.h"
#include "explorer_internal.h"
#include "explorer_script.h"

#define PI 3.14159265358979323846
#define PERIOD_US 100000

static explorer_t ex_static;

static explorer_t *fresh(explorer_mode_t mode)
{
    explorer_def_t def = explorer_default_def();
    def.mode = mode;
    assert_int_equal(explorer_init(&ex_static, &def), EXPLORE_OK);
    return &ex_static;
}

/* A frame with every beam at 3.5 m, no sighting, no odometry. */
static sensor_frame_t frame_at(uint32_t seq, int64_t utime)
{
    sensor_frame_t f = script_frame(1, 3500);
    f.seq = seq;
    f.utime = utime;
    return f;
}

static explore_status_t step(explorer_t *ex, uint32_t seq, int64_t utime)
{
    const sensor_frame_t f = frame_at(seq, utime);
    motion_cmd_t cmd;
    memset(&cmd, 0xA5, sizeof cmd);
    const explore_status_t st = explorer_step(ex, &f, &cmd);
    assert_int_equal(cmd.seq, seq); /* answered for its own seq, whatever the verdict */
    if (st != EXPLORE_OK) {
        assert_int_equal(cmd.v_mm_s, 0);
        assert_int_equal(cmd.omega_bam_s, 0);
    }
    return st;
}

static const explorer_counters_t *counters(const explorer_t *ex)
{
    return explorer_counters(ex);
}

/* ---- the sequence rule ------------------------------------------------------------------ */

static void test_gap_is_stepped_and_counted(void **state)
{
    (void)state;
    explorer_t *ex = fresh(EXPLORER_MODE_HOLD);
    for (uint32_t s = 1; s <= 3; ++s) {
        assert_int_equal(step(ex, s, (int64_t)s * PERIOD_US), EXPLORE_OK);
    }
    assert_int_equal(counters(ex)->seq_gaps, 0);
    assert_int_equal(step(ex, 7, 7 * PERIOD_US), EXPLORE_OK); /* 4, 5, 6 lost */
    assert_int_equal(step(ex, 8, 8 * PERIOD_US), EXPLORE_OK);
    assert_int_equal(step(ex, 10, 10 * PERIOD_US), EXPLORE_OK); /* 9 lost */
    assert_int_equal(counters(ex)->frames, 6);
    assert_int_equal(counters(ex)->seq_gaps, 2);
    assert_int_equal(counters(ex)->frames_missed, 4);
    assert_int_equal(counters(ex)->frames_rejected, 0);
}

static void test_wrap_is_a_step_forward(void **state)
{
    (void)state;
    explorer_t *ex = fresh(EXPLORER_MODE_HOLD);
    int64_t t = 5000000;
    assert_int_equal(step(ex, UINT32_MAX - 1u, t += PERIOD_US), EXPLORE_OK);
    assert_int_equal(step(ex, UINT32_MAX, t += PERIOD_US), EXPLORE_OK);
    assert_int_equal(step(ex, 0, t += PERIOD_US), EXPLORE_OK);
    assert_int_equal(step(ex, 1, t += PERIOD_US), EXPLORE_OK);
    assert_int_equal(counters(ex)->seq_gaps, 0);
    assert_int_equal(counters(ex)->frames_rejected, 0);
    /* a gap across the wrap: 2^32 - 1 then 1 loses one frame (0) */
    ex = fresh(EXPLORER_MODE_HOLD);
    assert_int_equal(step(ex, UINT32_MAX, 0), EXPLORE_OK);
    assert_int_equal(step(ex, 1, 2 * PERIOD_US), EXPLORE_OK);
    assert_int_equal(counters(ex)->seq_gaps, 1);
    assert_int_equal(counters(ex)->frames_missed, 1);
}

/* The finding: a frame with seq 2^32 - 2 in a run at seq 5 used to be stepped, and every normal
 * frame after it refused as a duplicate. Now it is refused (behind by 7 modulo 2^32) and the run
 * goes on. */
static void test_seq_near_wrap_does_not_wedge(void **state)
{
    (void)state;
    explorer_t *ex = fresh(EXPLORER_MODE_EXPLORE);
    for (uint32_t s = 1; s <= 5; ++s) {
        assert_int_equal(step(ex, s, (int64_t)s * PERIOD_US), EXPLORE_OK);
    }
    assert_int_equal(step(ex, UINT32_MAX - 1u, 6 * PERIOD_US), EXPLORE_ERR_BAD_INPUT);
    for (uint32_t s = 6; s <= 20; ++s) {
        assert_int_equal(step(ex, s, (int64_t)s * PERIOD_US), EXPLORE_OK);
    }
    assert_int_equal(counters(ex)->frames, 20);
    assert_int_equal(counters(ex)->frames_rejected, 1);
    assert_int_equal(counters(ex)->frames_repeated, 1);
    assert_int_equal(counters(ex)->seq_gaps, 0);
    assert_int_equal(counters(ex)->seq_resyncs, 0);
}

static void test_duplicates_and_replays_are_refused(void **state)
{
    (void)state;
    const uint32_t w = EXPLORE_SEQ_MAX_STEP;
    explorer_t *ex = fresh(EXPLORER_MODE_HOLD);
    const uint32_t last = 100000;
    const int64_t t = 10000000;
    assert_int_equal(step(ex, last, t), EXPLORE_OK);
    assert_int_equal(step(ex, last, t), EXPLORE_ERR_BAD_INPUT);     /* a duplicate */
    assert_int_equal(step(ex, last - 1u, t), EXPLORE_ERR_BAD_INPUT); /* late, or replayed */
    assert_int_equal(step(ex, last - w, t), EXPLORE_ERR_BAD_INPUT);  /* the window's far edge */
    assert_int_equal(counters(ex)->frames_repeated, 3);
    assert_int_equal(step(ex, last - w - 1u, t), EXPLORE_ERR_BAD_INPUT); /* beyond: another sequence */
    assert_int_equal(step(ex, last + w + 1u, t), EXPLORE_ERR_BAD_INPUT);
    assert_int_equal(counters(ex)->frames_out_of_sequence, 2);
    assert_int_equal(counters(ex)->frames_rejected, 5);
    assert_int_equal(counters(ex)->frames, 1);
    /* none of them moved the sequence on */
    assert_int_equal(step(ex, last + 1u, t + PERIOD_US), EXPLORE_OK);
    assert_int_equal(counters(ex)->seq_gaps, 0);
    /* the largest step forward is a gap */
    assert_int_equal(step(ex, last + 1u + w, t + 2 * PERIOD_US), EXPLORE_OK);
    assert_int_equal(counters(ex)->seq_gaps, 1);
    assert_int_equal(counters(ex)->frames_missed, w - 1u);
    assert_int_equal(counters(ex)->seq_resyncs, 0);
}

static void test_time_going_backwards_is_refused(void **state)
{
    (void)state;
    explorer_t *ex = fresh(EXPLORER_MODE_HOLD);
    assert_int_equal(step(ex, 1, 100000), EXPLORE_OK);
    assert_int_equal(step(ex, 2, 200000), EXPLORE_OK);
    assert_int_equal(step(ex, 3, 199999), EXPLORE_ERR_BAD_INPUT);
    assert_int_equal(counters(ex)->frames_time_backwards, 1);
    assert_int_equal(step(ex, 3, 200000), EXPLORE_OK); /* time standing still is accepted */
    assert_int_equal(step(ex, 4, 200000), EXPLORE_OK);
    /* a refused frame leaves a gap: 5 is refused, 6 follows 4 */
    assert_int_equal(step(ex, 5, 0), EXPLORE_ERR_BAD_INPUT);
    assert_int_equal(step(ex, 6, 600000), EXPLORE_OK);
    assert_int_equal(counters(ex)->frames_time_backwards, 2);
    assert_int_equal(counters(ex)->frames_rejected, 2);
    assert_int_equal(counters(ex)->seq_gaps, 1);
    assert_int_equal(counters(ex)->frames_missed, 1);
    /* a jump of utime alone is no gap: the frame's odometry covers the time since the last */
    assert_int_equal(step(ex, 7, 90000000), EXPLORE_OK);
    assert_int_equal(counters(ex)->seq_gaps, 1);
}

/* A restarted simulator: its seq and utime start again. The first frames are refused; the
 * third that agree with each other starts the new sequence, with every pose box dropped. */
static void test_restarted_sender_is_followed(void **state)
{
    (void)state;
    explorer_t *ex = fresh(EXPLORER_MODE_EXPLORE);
    for (uint32_t s = 100; s <= 110; ++s) {
        sensor_frame_t f = frame_at(s, (int64_t)s * PERIOD_US);
        script_see(&f, 7, 2000, 0, SCRIPT_DEG(180));
        (void)script_step(ex, &f);
    }
    explorer_landmark_t *l = &explorer_impl(ex)->lm[0];
    assert_int_equal(l->track.valid, 1);
    assert_int_equal(step(ex, 1, 0), EXPLORE_ERR_BAD_INPUT);
    assert_int_equal(step(ex, 1, 0), EXPLORE_ERR_BAD_INPUT); /* a resend of it: the run neither grows nor breaks */
    assert_int_equal(step(ex, 2, PERIOD_US), EXPLORE_ERR_BAD_INPUT);
    assert_int_equal(l->track.valid, 1); /* refused frames changed nothing */
    assert_int_equal(step(ex, 3, 2 * PERIOD_US), EXPLORE_OK);
    assert_int_equal(counters(ex)->seq_resyncs, 1);
    assert_int_equal(counters(ex)->frames_repeated, 3);
    assert_int_equal(l->track.valid, 0);    /* the motion since seq 110 is unknown */
    assert_int_equal(l->track.est.valid, 1); /* the point estimate stays */
    assert_int_equal(l->state, EXPLORER_LANDMARK_SEEN);
    assert_int_equal(step(ex, 4, 3 * PERIOD_US), EXPLORE_OK);
    assert_int_equal(counters(ex)->seq_gaps, 0);
    /* a sender restarted far away (another sequence) is followed in the same way */
    ex = fresh(EXPLORER_MODE_HOLD);
    assert_int_equal(step(ex, 5, 500000), EXPLORE_OK);
    assert_int_equal(step(ex, 3000000000u, 0), EXPLORE_ERR_BAD_INPUT);
    assert_int_equal(step(ex, 3000000001u, PERIOD_US), EXPLORE_ERR_BAD_INPUT);
    assert_int_equal(step(ex, 3000000003u, 3 * PERIOD_US), EXPLORE_OK);
    assert_int_equal(counters(ex)->frames_out_of_sequence, 2);
    assert_int_equal(counters(ex)->seq_resyncs, 1);
    assert_int_equal(counters(ex)->seq_gaps, 0); /* a new sequence has no gap before it */
    assert_int_equal(step(ex, 3000000004u, 4 * PERIOD_US), EXPLORE_OK);
    /* refused frames that do not agree among themselves start nothing */
    ex = fresh(EXPLORER_MODE_HOLD);
    assert_int_equal(step(ex, 50, 5000000), EXPLORE_OK);
    assert_int_equal(step(ex, 10, 1000000), EXPLORE_ERR_BAD_INPUT);
    assert_int_equal(step(ex, 11, 900000), EXPLORE_ERR_BAD_INPUT); /* its time goes back */
    assert_int_equal(step(ex, 9, 1100000), EXPLORE_ERR_BAD_INPUT); /* its seq goes back */
    assert_int_equal(step(ex, 20, 1200000), EXPLORE_ERR_BAD_INPUT);
    assert_int_equal(counters(ex)->seq_resyncs, 0);
    assert_int_equal(step(ex, 21, 1300000), EXPLORE_OK); /* 9, 20, 21 agree */
    assert_int_equal(counters(ex)->seq_resyncs, 1);
}

/* An old sequence replayed while the live one goes on never takes over: every live frame ends
 * the run of refused ones. */
static void test_replay_among_live_frames_never_takes_over(void **state)
{
    (void)state;
    explorer_t *ex = fresh(EXPLORER_MODE_HOLD);
    for (uint32_t k = 0; k < 50; ++k) {
        assert_int_equal(step(ex, 1000u + k, (int64_t)(1000u + k) * PERIOD_US), EXPLORE_OK);
        assert_int_equal(step(ex, 1u + k, (int64_t)(1u + k) * PERIOD_US), EXPLORE_ERR_BAD_INPUT);
        assert_int_equal(step(ex, 2u + k, (int64_t)(2u + k) * PERIOD_US), EXPLORE_ERR_BAD_INPUT);
    }
    assert_int_equal(counters(ex)->frames, 50);
    assert_int_equal(counters(ex)->frames_repeated, 100);
    assert_int_equal(counters(ex)->seq_resyncs, 0);
    assert_int_equal(counters(ex)->seq_gaps, 0);
}

/* Whatever one frame says (any seq, any utime), the normal frames after it are stepped again
 * after at most EXPLORE_SEQ_RESYNC_FRAMES - 1 refusals. */
static void test_no_single_frame_wedges_the_core(void **state)
{
    (void)state;
    const uint32_t w = EXPLORE_SEQ_MAX_STEP;
    const uint32_t last = 10;
    const uint32_t seqs[] = {0u, last - 1u, last, last + 1u, last + w, last + w + 1u, last - w, last - w - 1u,
                             0x80000000u, UINT32_MAX - 1u, UINT32_MAX};
    const int64_t utimes[] = {0, 1050000, 999999, INT64_MAX, INT64_MIN, -1};
    for (size_t a = 0; a < sizeof seqs / sizeof seqs[0]; ++a) {
        for (size_t b = 0; b < sizeof utimes / sizeof utimes[0]; ++b) {
            explorer_t *ex = fresh(EXPLORER_MODE_HOLD);
            for (uint32_t s = 1; s <= last; ++s) {
                assert_int_equal(step(ex, s, (int64_t)s * PERIOD_US), EXPLORE_OK);
            }
            (void)step(ex, seqs[a], utimes[b]);
            uint32_t refused = 0;
            for (uint32_t s = last + 1u; s <= last + 20u; ++s) {
                if (step(ex, s, (int64_t)s * PERIOD_US) != EXPLORE_OK) {
                    refused++;
                    assert_true(s < last + (uint32_t)EXPLORE_SEQ_RESYNC_FRAMES); /* only the first few */
                }
            }
            assert_true(refused <= (uint32_t)EXPLORE_SEQ_RESYNC_FRAMES - 1u);
            assert_true(counters(ex)->frames + counters(ex)->frames_rejected == last + 21u);
        }
    }
}

static void test_bad_counts_are_no_part_of_a_run(void **state)
{
    (void)state;
    explorer_t *ex = fresh(EXPLORER_MODE_HOLD);
    assert_int_equal(step(ex, 100, 100 * PERIOD_US), EXPLORE_OK);
    motion_cmd_t cmd;
    for (uint32_t s = 1; s <= 5; ++s) {
        sensor_frame_t f = frame_at(s, (int64_t)s * PERIOD_US);
        f.obs_count = EXPLORE_MAX_OBSERVATIONS + 1;
        assert_int_equal(explorer_step(ex, &f, &cmd), EXPLORE_ERR_BAD_INPUT);
    }
    assert_int_equal(counters(ex)->frames_rejected, 5);
    assert_int_equal(counters(ex)->frames_repeated + counters(ex)->frames_out_of_sequence +
                         counters(ex)->frames_time_backwards,
                     0);
    assert_int_equal(counters(ex)->seq_resyncs, 0);
}

/* ---- the motion of lost frames ---------------------------------------------------------- */

/* The robot's true pose in the landmark's frame: mm, mm, rad. */
typedef struct truth {
    double x, y, th;
} truth_t;

/* Move the truth for `dt_s` at v mm/s, w rad/s (an arc); the increment in the robot frame at the
 * start into *dx, *dy (mm), *dth (rad). */
static void move(truth_t *t, double v, double w, double dt_s, double *dx, double *dy, double *dth)
{
    double ix, iy;
    if (fabs(w) < 1e-12) {
        ix = v * dt_s;
        iy = 0.0;
    } else {
        ix = v / w * sin(w * dt_s);
        iy = v / w * (1.0 - cos(w * dt_s));
    }
    const double c = cos(t->th), s = sin(t->th);
    t->x += c * ix - s * iy;
    t->y += s * ix + c * iy;
    t->th += w * dt_s;
    *dx = ix;
    *dy = iy;
    *dth = w * dt_s;
}

/* A frame with the truth's increment as odometry (rounded to mm and BAM: well within the
 * default bounds, 5 mm and 20 BAM a frame on top). */
static sensor_frame_t odometry_frame(uint32_t seq, int64_t utime, double dx, double dy, double dth)
{
    sensor_frame_t f = frame_at(seq, utime);
    script_odom(&f, (int32_t)lround(dx), (int32_t)lround(dy), (int32_t)lround(dth * 32768.0 / PI));
    return f;
}

static bool holds(const nav_track_t *tr, const truth_t *t)
{
    double th_bam = fmod(t->th * 32768.0 / PI - (double)tr->pose.theta.lo, 65536.0);
    if (th_bam < 0.0) {
        th_bam += 65536.0;
    }
    return tr->valid && (double)tr->pose.x.lo <= t->x && t->x <= (double)tr->pose.x.hi &&
           (double)tr->pose.y.lo <= t->y && t->y <= (double)tr->pose.y.hi &&
           th_bam <= (double)tr->pose.theta.hi - (double)tr->pose.theta.lo;
}

/* The largest unseen motion the rule allows, at the default cruise speed (350 mm/s) and margin
 * (100 %): 700 mm/s, and twice the largest turn rate commanded (10430 BAM/s, just under 1 rad/s). */
#define LOST_V_MM_S (350.0 * (100 + EXPLORE_LOST_MOTION_MARGIN_PCT) / 100.0)
#define LOST_W_RAD_S ((double)NAV_MAX_TURN_BAM_S * PI / 32768.0 * (100 + EXPLORE_LOST_MOTION_MARGIN_PCT) / 100.0)

/* Seen at frame 1, three frames of odometry, then `lost` frames lost while the truth moves at
 * (v, w) for `lost_s` seconds, then one frame whose utime is `last_utime` and whose odometry is
 * its own period's (forward 30 mm). The truth is inside the box after it; without the widening
 * (the box before the gap carried over that frame's odometry alone) it would not be, nor with a
 * widening for `short_s` seconds when that is not 0. */
static void run_gap(uint32_t lost, double lost_s, int64_t last_utime, double v, double w, double short_s)
{
    explorer_t *ex = fresh(EXPLORER_MODE_EXPLORE);
    truth_t t = {2000.0, 0.0, PI}; /* 2 m in front of the landmark, facing it */
    sensor_frame_t f = frame_at(1, PERIOD_US);
    script_see(&f, 7, 2000, 0, SCRIPT_DEG(180));
    (void)script_step(ex, &f);
    const nav_track_t *tr = &explorer_impl(ex)->lm[0].track;
    assert_true(holds(tr, &t));
    double dx, dy, dth;
    uint32_t seq = 2;
    for (; seq <= 4; ++seq) {
        move(&t, 300.0, 0.5, 0.1, &dx, &dy, &dth);
        f = odometry_frame(seq, (int64_t)seq * PERIOD_US, dx, dy, dth);
        const motion_cmd_t cmd = script_step(ex, &f);
        assert_true(cmd.v_mm_s <= 350 && cmd.v_mm_s >= -350);
        assert_true(cmd.omega_bam_s <= NAV_MAX_TURN_BAM_S && cmd.omega_bam_s >= -NAV_MAX_TURN_BAM_S);
        assert_true(holds(tr, &t));
    }
    /* the gap: the truth moves, no frame arrives */
    move(&t, v, w, lost_s, &dx, &dy, &dth);
    const nav_track_t before = *tr;
    seq += lost;
    move(&t, 300.0, 0.0, 0.1, &dx, &dy, &dth);
    f = odometry_frame(seq, last_utime, dx, dy, dth);
    (void)script_step(ex, &f);
    assert_int_equal(counters(ex)->seq_gaps, 1);
    assert_int_equal(counters(ex)->frames_missed, lost);
    assert_true(holds(tr, &t));
    nav_track_t unwidened = before;
    nav_track_odometry(&unwidened, &explorer_impl(ex)->def.odom, f.odom_dx_mm, f.odom_dy_mm, f.odom_dtheta_bam);
    assert_false(holds(&unwidened, &t));
    if (short_s > 0.0) {
        nav_track_t narrower = before;
        uint32_t d, a;
        nav_unseen_motion(&explorer_impl(ex)->nav, (uint64_t)(short_s * 1e6), EXPLORE_LOST_MOTION_MARGIN_PCT, &d, &a);
        nav_track_unseen_motion(&narrower, d, a);
        nav_track_odometry(&narrower, &explorer_impl(ex)->def.odom, f.odom_dx_mm, f.odom_dy_mm, f.odom_dtheta_bam);
        assert_false(holds(&narrower, &t));
    }
}

static void test_lost_frames_at_full_speed_stay_in_the_box(void **state)
{
    (void)state;
    /* frames 5..14 lost: 1 s straight on at the largest speed */
    run_gap(10, 1.0, 15 * PERIOD_US, LOST_V_MM_S, 0.0, 0.0);
}

static void test_lost_frames_at_full_turn_stay_in_the_box(void **state)
{
    (void)state;
    /* 1 s turning on the spot at the largest turn rate */
    run_gap(10, 1.0, 15 * PERIOD_US, 0.0, LOST_W_RAD_S, 0.0);
    /* and along an arc at both */
    run_gap(10, 1.0, 15 * PERIOD_US, LOST_V_MM_S, -LOST_W_RAD_S, 0.0);
}

static void test_lost_time_is_read_from_utime_too(void **state)
{
    (void)state;
    /* one frame lost by its seq, but its utime says 0.8 s have passed since the last frame: the
     * missing time is 0.7 s (the frame's own period is in its odometry), not the 0.1 s of one
     * period */
    run_gap(1, 0.7, 4 * PERIOD_US + 800000, LOST_V_MM_S, 0.5 * LOST_W_RAD_S, 0.1);
    /* 2.0 s at the largest turn rate may have turned the robot every way: the box is dropped */
    explorer_t *ex = fresh(EXPLORER_MODE_EXPLORE);
    sensor_frame_t f = frame_at(1, PERIOD_US);
    script_see(&f, 7, 2000, 0, SCRIPT_DEG(180));
    (void)script_step(ex, &f);
    f = frame_at(3, PERIOD_US + 2100000);
    (void)script_step(ex, &f);
    assert_int_equal(explorer_impl(ex)->lm[0].track.valid, 0);
}

static void test_unseen_motion_figures(void **state)
{
    (void)state;
    nav_def_t nav = {350, 350};
    uint32_t d, a;
    nav_unseen_motion(&nav, 1000000u, 100u, &d, &a);
    assert_int_equal(d, 700);                    /* 2 · 350 mm/s · 1 s */
    assert_int_equal(a, 2u * NAV_MAX_TURN_BAM_S); /* 2 · 1 rad/s · 1 s */
    nav_unseen_motion(&nav, 100000u, 0u, &d, &a);
    assert_int_equal(d, 35);
    assert_int_equal(a, (NAV_MAX_TURN_BAM_S + 9) / 10);
    nav_unseen_motion(&nav, 0u, 100u, &d, &a);
    assert_int_equal(d, 0);
    assert_int_equal(a, 0);
    nav.cruise_mm_s = 50; /* the bumper's back-off is the faster then */
    assert_int_equal(nav_max_speed_mm_s(&nav), NAV_BACKOFF_MM_S);
    /* any time at all: bounded, and the box is dropped */
    nav_unseen_motion(&nav, UINT64_MAX, 1000u, &d, &a);
    assert_true(d > NAV_TRACK_MAX_WIDTH_MM && d <= (uint32_t)INT32_MAX);
    nav_track_t tr;
    memset(&tr, 0, sizeof tr);
    tr.valid = 1;
    tr.pose = ipose_make(interval_around(1000, 10), interval_around(0, 10), interval_angle_around(0, 50));
    nav_track_unseen_motion(&tr, d, a);
    assert_int_equal(tr.valid, 0);
}

/* A gap as long as the window widens every box past its limit: dropped, the point estimate kept. */
static void test_long_gap_drops_the_boxes(void **state)
{
    (void)state;
    explorer_t *ex = fresh(EXPLORER_MODE_EXPLORE);
    sensor_frame_t f = frame_at(1, PERIOD_US);
    script_see(&f, 7, 2000, 0, SCRIPT_DEG(180));
    (void)script_step(ex, &f);
    const nav_track_t *tr = &explorer_impl(ex)->lm[0].track;
    assert_int_equal(tr->valid, 1);
    f = frame_at(1u + EXPLORE_SEQ_MAX_STEP, (int64_t)(1u + EXPLORE_SEQ_MAX_STEP) * PERIOD_US);
    (void)script_step(ex, &f);
    assert_int_equal(tr->valid, 0);
    assert_int_equal(tr->est.valid, 1);
}

/* ---- one landmark reported more than once ----------------------------------------------- */

static void test_repeated_landmark_id_is_dropped(void **state)
{
    (void)state;
    explorer_t *ex = fresh(EXPLORER_MODE_EXPLORE);
    sensor_frame_t f = frame_at(1, PERIOD_US);
    for (int k = 0; k < EXPLORE_MAX_OBSERVATIONS; ++k) {
        script_see(&f, 3, 2000 + 10 * k, 0, SCRIPT_DEG(180));
    }
    (void)script_step(ex, &f);
    assert_int_equal(counters(ex)->obs_repeated, EXPLORE_MAX_OBSERVATIONS);
    assert_int_equal(counters(ex)->obs_rejected, EXPLORE_MAX_OBSERVATIONS);
    assert_int_equal(explorer_landmark_count(ex), 0); /* none of them believed */
    /* twice 3, once 4: 4 is taken, both of 3 dropped */
    f = frame_at(2, 2 * PERIOD_US);
    script_see(&f, 3, 2000, 0, SCRIPT_DEG(180));
    script_see(&f, 4, 1000, 500, SCRIPT_DEG(90));
    script_see(&f, 3, 2100, 0, SCRIPT_DEG(180));
    (void)script_step(ex, &f);
    assert_int_equal(counters(ex)->obs_repeated, EXPLORE_MAX_OBSERVATIONS + 2);
    assert_int_equal(explorer_landmark_count(ex), 1);
    explorer_landmark_report_t r;
    assert_int_equal(explorer_landmark(ex, 0, &r), EXPLORE_OK);
    assert_int_equal(r.id, 4);
    /* a bad one and a good one of the same id: both go (the bad one counted as bad) */
    f = frame_at(3, 3 * PERIOD_US);
    script_see(&f, 5, 2000, 0, SCRIPT_DEG(180));
    script_see(&f, 5, 2000, 0, SCRIPT_DEG(180));
    f.obs[0].range_mm = -1;
    (void)script_step(ex, &f);
    assert_int_equal(counters(ex)->obs_repeated, EXPLORE_MAX_OBSERVATIONS + 3);
    assert_int_equal(counters(ex)->obs_rejected, EXPLORE_MAX_OBSERVATIONS + 4);
    assert_int_equal(explorer_landmark_count(ex), 1);
    assert_true(sensor_frame_obs_repeated(&f, 0));
    assert_true(sensor_frame_obs_repeated(&f, 1));
}

/* In search mode three sightings confirm the target: three reports of it in one frame do not. */
static void test_repeated_id_does_not_confirm_a_search(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    def.mode = EXPLORER_MODE_SEARCH;
    def.search_target = 9;
    assert_int_equal(explorer_init(&ex_static, &def), EXPLORE_OK);
    explorer_t *ex = &ex_static;
    sensor_frame_t f = frame_at(1, PERIOD_US);
    for (int k = 0; k < 3; ++k) {
        script_see(&f, 9, 2000, 0, SCRIPT_DEG(180));
    }
    (void)script_step(ex, &f);
    f.seq = 2;
    f.utime = 2 * PERIOD_US;
    (void)script_step(ex, &f);
    assert_int_equal(explorer_search_result(ex), EXPLORER_SEARCH_NONE);
    assert_int_not_equal(explorer_state(ex), EXPLORER_STATE_DONE);
    /* one report in each of three frames does */
    for (uint32_t s = 3; s <= 5; ++s) {
        f = frame_at(s, (int64_t)s * PERIOD_US);
        script_see(&f, 9, 2000, 0, SCRIPT_DEG(180));
        (void)script_step(ex, &f);
    }
    assert_int_equal(explorer_search_result(ex), EXPLORER_SEARCH_FOUND);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gap_is_stepped_and_counted),
        cmocka_unit_test(test_wrap_is_a_step_forward),
        cmocka_unit_test(test_seq_near_wrap_does_not_wedge),
        cmocka_unit_test(test_duplicates_and_replays_are_refused),
        cmocka_unit_test(test_time_going_backwards_is_refused),
        cmocka_unit_test(test_restarted_sender_is_followed),
        cmocka_unit_test(test_replay_among_live_frames_never_takes_over),
        cmocka_unit_test(test_no_single_frame_wedges_the_core),
        cmocka_unit_test(test_bad_counts_are_no_part_of_a_run),
        cmocka_unit_test(test_lost_frames_at_full_speed_stay_in_the_box),
        cmocka_unit_test(test_lost_frames_at_full_turn_stay_in_the_box),
        cmocka_unit_test(test_lost_time_is_read_from_utime_too),
        cmocka_unit_test(test_unseen_motion_figures),
        cmocka_unit_test(test_long_gap_drops_the_boxes),
        cmocka_unit_test(test_repeated_landmark_id_is_dropped),
        cmocka_unit_test(test_repeated_id_does_not_confirm_a_search),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
