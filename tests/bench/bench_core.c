/*
 * bench_core.c — one call of each costly core operation on the scene of tests/core/scene.c, for
 * instruction counting: `valgrind --tool=callgrind --toggle-collect=bench_measure bench_core OP`
 * counts exactly that call, after the scene was built (python -m explore_tools.benchcore). Ops:
 *   beam      polar_grid_update_beam, one 4 m beam
 *   places    places_recompute of landmark A's grid
 *   overlap   place_graph_overlap of A's largest place into B's largest
 *   pair      place_graph_update_pair(A, B): every overlap both ways
 *   relation  relmap_observe_pair, one joint sighting fused
 *   dijkstra  graph_plan_shortest on a random 64-place, 160-edge graph
 *   gridplan  grid_plan_shortest across A's grid to the far side
 *   step      explorer_step on one frame
 *   all       every op once (a smoke run; exits non-zero if any fails)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "explore/explorer.h"
#include "core_private.h"
#include "scene.h"

static explorer_t ex;
static graph_plan_edge_t edges[EXPLORE_MAX_EDGES];
static grid_plan_path_t lpath;

void explore_assert_fail(const char *file, int line, const char *expr)
{
    fprintf(stderr, "core assertion failed: %s at %s:%d\n", expr, file, line);
    abort();
}

static const place_t *largest_place(uint8_t slot)
{
    const place_t *best = NULL;
    for (uint32_t k = 0; k < EXPLORE_MAX_PLACES; ++k) {
        const place_t *p = &explorer_impl(&ex)->maps.places.place[k];
        if (p->landmark == slot && (best == NULL || p->cell_count > best->cell_count)) {
            best = p;
        }
    }
    return best;
}

static int op_overlap(void)
{
    ipose_t b_from_a;
    place_overlap_t ov;
    static uint8_t region[PLACES_CELL_BYTES];
    const place_t *p = largest_place(0), *q = largest_place(1);
    if (p == NULL || q == NULL || relmap_find(&explorer_impl(&ex)->maps.relmap, 1, 0, &b_from_a) != EXPLORE_OK) {
        return 1;
    }
    return place_graph_overlap(&explorer_impl(&ex)->maps.geom, p, q, &b_from_a, region, &ov) != EXPLORE_OK;
}

static int op_relation(void)
{
    ipose_t in_a, in_b;
    if (relmap_robot_in_landmark(2000, 40, 0, 182, 0, 182, &in_a) != EXPLORE_OK ||
        relmap_robot_in_landmark(3000, 90, -32768, 273, -32768, 273, &in_b) != EXPLORE_OK) {
        return 1;
    }
    explore_status_t st = relmap_observe_pair(&explorer_impl(&ex)->maps.relmap, 0, &in_a, 1, &in_b);
    return st != EXPLORE_OK && st != EXPLORE_ERR_EMPTY;
}

static int op_dijkstra(void)
{
    uint64_t s = 12345;
    for (uint32_t k = 0; k < EXPLORE_MAX_EDGES; ++k) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        edges[k].from = (uint8_t)((k < EXPLORE_MAX_PLACES) ? k : (s >> 33) % EXPLORE_MAX_PLACES);
        edges[k].to = (uint8_t)((k < EXPLORE_MAX_PLACES) ? (k + 1) % EXPLORE_MAX_PLACES
                                                         : (s >> 45) % EXPLORE_MAX_PLACES);
        edges[k].cost = (uint32_t)(500 + (s >> 50) % 4000);
    }
    graph_plan_graph_t g = {edges, NULL, NULL, EXPLORE_MAX_PLACES, EXPLORE_MAX_EDGES};
    graph_plan_path_t path;
    explore_status_t st = graph_plan_shortest(&explorer_impl(&ex)->maps.scratch.global, &g, 0, EXPLORE_MAX_PLACES / 2, &path);
    return st != EXPLORE_OK && st != EXPLORE_ERR_FULL;
}

static int op_gridplan(void)
{
    static uint8_t target[PLACES_CELL_BYTES];
    geom_point_t from = {800, 0}, to = {4500, 2000};
    uint16_t start, goal;
    if (polar_point_to_cell(&explorer_impl(&ex)->maps.geom, from, &start) != EXPLORE_OK ||
        polar_point_to_cell(&explorer_impl(&ex)->maps.geom, to, &goal) != EXPLORE_OK) {
        return 1;
    }
    memset(target, 0, sizeof target);
    target[goal / 8] = (uint8_t)(1u << (goal % 8));
    grid_plan_def_t def = grid_plan_default_def();
    explore_status_t st = grid_plan_shortest(&explorer_impl(&ex)->maps.scratch.local, &def, &explorer_impl(&ex)->maps.geom,
                                             &explorer_impl(&ex)->maps.grid[0], start, target, 0, &lpath);
    return st != EXPLORE_OK && st != EXPLORE_ERR_FULL;
}

static int op_step(void)
{
    static sensor_frame_t f;
    motion_cmd_t cmd;
    memset(&f, 0, sizeof f);
    f.seq = 1;
    f.range_count = 16;
    f.range_max_mm = 3000;
    return explorer_step(&ex, &f, &cmd) != EXPLORE_OK;
}

int bench_measure(const char *op);

/* The one call that callgrind counts (--toggle-collect=bench_measure): the scene is built
 * before, outside it. */
__attribute__((noinline)) int bench_measure(const char *op)
{
    if (strcmp(op, "beam") == 0) return scene_one_beam(&ex) != EXPLORE_OK;
    if (strcmp(op, "places") == 0)
        return places_recompute(&explorer_impl(&ex)->maps.places, 0, &explorer_impl(&ex)->maps.grid[0], &explorer_impl(&ex)->maps.geom) != EXPLORE_OK;
    if (strcmp(op, "overlap") == 0) return op_overlap();
    if (strcmp(op, "pair") == 0)
        return place_graph_update_pair(&explorer_impl(&ex)->maps.graph, &explorer_impl(&ex)->maps.places, &explorer_impl(&ex)->maps.geom,
                                       &explorer_impl(&ex)->maps.relmap, 0, 1) != EXPLORE_OK;
    if (strcmp(op, "relation") == 0) return op_relation();
    if (strcmp(op, "dijkstra") == 0) return op_dijkstra();
    if (strcmp(op, "gridplan") == 0) return op_gridplan();
    if (strcmp(op, "step") == 0) return op_step();
    fprintf(stderr, "bench_core: unknown op '%s'\n", op);
    return 2;
}

int main(int argc, char **argv)
{
    if (argc != 2 || strcmp(argv[1], "--help") == 0) {
        fprintf(stderr, "usage: bench_core beam|places|overlap|pair|relation|dijkstra|gridplan|step|all\n");
        return argc == 2 ? 0 : 2;
    }
    explorer_def_t def = explorer_default_def();
    if (explorer_init(&ex, &def) != EXPLORE_OK || scene_build(&ex) != EXPLORE_OK) {
        fprintf(stderr, "bench_core: the scene did not build\n");
        return 1;
    }
    if (strcmp(argv[1], "all") != 0) {
        return bench_measure(argv[1]);
    }
    static const char *const ops[] = {"beam", "places", "overlap", "pair", "relation",
                                      "dijkstra", "gridplan", "step"};
    int bad = 0;
    for (size_t k = 0; k < sizeof ops / sizeof ops[0]; ++k) {
        int rc = bench_measure(ops[k]);
        printf("%-9s %s\n", ops[k], rc == 0 ? "ok" : "FAILED");
        bad |= rc;
    }
    return bad;
}
