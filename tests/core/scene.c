/*
 * scene.c — see scene.h. Integer only: it also runs on the Cortex-M self-test image.
 */
#include <string.h>

#include "core_private.h"
#include "scene.h"

#define ROOM_X_LO (-1000)
#define ROOM_X_HI 6000
#define ROOM_Y_LO (-3500)
#define ROOM_Y_HI 3500
#define B_X_MM 5000
#define BEAMS 16
#define RING_MAX_MM 3000

/* Distance from (px, py) along heading a (BAM) to the room's walls, mm (capped at max). */
static int32_t wall_range(int32_t px, int32_t py, int32_t a, int32_t max_mm)
{
    const int64_t c = trig_cos(a);
    const int64_t s = trig_sin(a);
    int64_t best = max_mm;
    if (c > 0) {
        int64_t t = ((int64_t)(ROOM_X_HI - px) * TRIG_ONE) / c;
        best = t < best ? t : best;
    } else if (c < 0) {
        int64_t t = ((int64_t)(ROOM_X_LO - px) * TRIG_ONE) / c;
        best = t < best ? t : best;
    }
    if (s > 0) {
        int64_t t = ((int64_t)(ROOM_Y_HI - py) * TRIG_ONE) / s;
        best = t < best ? t : best;
    } else if (s < 0) {
        int64_t t = ((int64_t)(ROOM_Y_LO - py) * TRIG_ONE) / s;
        best = t < best ? t : best;
    }
    return (int32_t)best;
}

static ipose_t box_pose(int32_t x, int32_t y, int32_t th)
{
    return ipose_make(interval_around(x, 40), interval_around(y, 40), interval_angle_around(th, 182));
}

static explore_status_t visit(explorer_t *ex, int32_t x, int32_t y, int32_t th)
{
    explore_maps_t *m = &explorer_impl(ex)->maps;
    /* the robot's pose in A's frame, and in B's: x_B = 5000 - x, y_B = -y, th_B = th - 180° */
    const ipose_t in_a = box_pose(x, y, th);
    const ipose_t in_b = box_pose(B_X_MM - x, -y, trig_wrap_bam(th - 32768));
    for (int32_t k = 0; k < BEAMS; ++k) {
        const int32_t rel = (int32_t)(k * (65536 / BEAMS));
        const int32_t r = wall_range(x, y, trig_wrap_bam(th + rel), RING_MAX_MM);
        const bool hit = r < RING_MAX_MM;
        polar_update_result_t res;
        explore_status_t st = polar_grid_update_beam(&m->grid[0], &m->geom, &in_a, rel, r, hit, &res);
        if (st == EXPLORE_OK) {
            st = polar_grid_update_beam(&m->grid[1], &m->geom, &in_b, rel, r, hit, &res);
        }
        if (st != EXPLORE_OK && st != EXPLORE_ERR_EMPTY) {
            return st;
        }
    }
    /* A faces +x, B faces -x; both see within 80° of their facing. */
    polar_update_result_t res;
    (void)polar_grid_mark_visibility(&m->grid[0], &m->geom, &in_a, x > 200, &res);
    (void)polar_grid_mark_visibility(&m->grid[1], &m->geom, &in_b, x < B_X_MM - 200, &res);
    if (x > 200 && x < B_X_MM - 200) {
        explore_status_t st = relmap_observe_pair(&m->relmap, 0, &in_a, 1, &in_b);
        if (st != EXPLORE_OK) {
            return st;
        }
    }
    return EXPLORE_OK;
}

explore_status_t scene_build(explorer_t *ex)
{
    explore_maps_t *m = &explorer_impl(ex)->maps;
    uint8_t slot;
    explore_status_t st = maps_landmark_slot(m, 1, true, &slot);
    if (st == EXPLORE_OK) {
        st = maps_landmark_slot(m, 2, true, &slot);
    }
    for (int32_t x = 500; st == EXPLORE_OK && x <= 4500; x += 250) {
        for (int32_t y = -2500; st == EXPLORE_OK && y <= 2500; y += 250) {
            st = visit(ex, x, y, (x * 7 + y * 3) & 0xFFFF);
        }
    }
    if (st == EXPLORE_OK) {
        st = places_recompute(&m->places, 0, &m->grid[0], &m->geom);
    }
    if (st == EXPLORE_OK) {
        st = places_recompute(&m->places, 1, &m->grid[1], &m->geom);
    }
    if (st == EXPLORE_OK) {
        st = place_graph_update_pair(&m->graph, &m->places, &m->geom, &m->relmap, 0, 1);
    }
    return st;
}

explore_status_t scene_one_beam(explorer_t *ex)
{
    const ipose_t in_a = box_pose(1500, 0, 0);
    polar_update_result_t res;
    return polar_grid_update_beam(&explorer_impl(ex)->maps.grid[0], &explorer_impl(ex)->maps.geom, &in_a, 0, 4000, true, &res);
}

static uint32_t fnv(uint32_t h, const void *data, size_t n)
{
    const uint8_t *p = (const uint8_t *)data;
    for (size_t i = 0; i < n; ++i) {
        h = (h ^ p[i]) * 16777619u;
    }
    return h;
}

uint32_t scene_digest(explorer_t *ex)
{
    explore_maps_t *m = &explorer_impl(ex)->maps;
    uint32_t h = 2166136261u;
    h = fnv(h, m->grid, 2u * sizeof m->grid[0]);
    for (uint32_t k = 0; k < EXPLORE_MAX_PLACES; ++k) {
        const place_t *p = &m->places.place[k];
        h = fnv(h, &p->landmark, 1);
        h = fnv(h, &p->cell_count, sizeof p->cell_count);
        h = fnv(h, &p->centroid, sizeof p->centroid);
        h = fnv(h, p->cells, sizeof p->cells);
    }
    ipose_t rel;
    if (relmap_get(&m->relmap, 0, 1, &rel) == EXPLORE_OK) {
        h = fnv(h, &rel, sizeof rel);
    }
    for (uint32_t k = 0; k < EXPLORE_MAX_EDGES; ++k) {
        const place_edge_t *e = &m->graph.edge[k];
        if (e->used) {
            h = fnv(h, &e->cost_mm, sizeof e->cost_mm);
            h = fnv(h, &e->region_cells, sizeof e->region_cells);
            h = fnv(h, e->region, sizeof e->region);
        }
    }
    /* a local plan from near A to the first edge's region, and the global plan A → B */
    for (uint32_t k = 0; k < EXPLORE_MAX_EDGES; ++k) {
        const place_edge_t *e = &m->graph.edge[k];
        if (!e->used) {
            continue;
        }
        uint16_t start;
        geom_point_t p0 = {800, 0};
        static grid_plan_path_t path;
        grid_plan_def_t def = grid_plan_default_def();
        if (polar_point_to_cell(&m->geom, p0, &start) == EXPLORE_OK &&
            grid_plan_shortest(&m->scratch.local, &def, &m->geom, &m->grid[e->from_landmark], start,
                               e->region, 0, &path) == EXPLORE_OK) {
            h = fnv(h, &path.cost_mm, sizeof path.cost_mm);
            h = fnv(h, path.cells, path.count * sizeof path.cells[0]);
        }
        graph_plan_path_t gp;
        if (place_graph_plan(&m->graph, &m->places, &m->scratch.global, e->from, e->to, &gp, NULL) ==
            EXPLORE_OK) {
            h = fnv(h, &gp.cost, sizeof gp.cost);
            h = fnv(h, gp.node, gp.count);
        }
        break;
    }
    return h;
}
