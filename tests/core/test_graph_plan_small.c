/*
 * test_graph_plan_small.c — the planner at its capacities, in the small test configuration
 * (tests/core/test_config.h: EXPLORE_MAX_PLACES 5, EXPLORE_MAX_EDGES 6, EXPLORE_MAX_PLAN_STEPS 4),
 * where every limit is cheap to reach: the step cap, a full node and edge set, one node or edge
 * too many. Every graph of the full size is also checked against an exhaustive search of all
 * simple paths.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "graph_plan.h"

#if EXPLORE_MAX_PLACES != 5 || EXPLORE_MAX_EDGES != 6 || EXPLORE_MAX_PLAN_STEPS != 4
#error "test_graph_plan_small.c expects tests/core/test_config.h"
#endif

#define GRAPHS 20000L

static uint64_t g_rng = UINT64_C(0x5EED1993);

static uint64_t rnd(void)
{
    uint64_t z = (g_rng += UINT64_C(0x9E3779B97F4A7C15));
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

static uint32_t rnd_below(uint32_t n)
{
    return (uint32_t)(rnd() % n);
}

static void test_line_beyond_the_step_cap(void **state)
{
    (void)state;
    static graph_plan_scratch_t scratch;
    graph_plan_edge_t e[] = {{1u, 0, 1}, {1u, 1, 2}, {1u, 2, 3}, {1u, 3, 4}, {9u, 0, 4}};
    uint32_t edges_on = 0xFu; /* the shortcut 0→4 closed */
    graph_plan_graph_t g = {e, &edges_on, NULL, 5, 5};
    graph_plan_path_t p;
    memset(&p, 0, sizeof p);
    assert_int_equal(graph_plan_shortest(&scratch, &g, 0, 3, &p), EXPLORE_OK);
    assert_int_equal(p.count, EXPLORE_MAX_PLAN_STEPS);
    memset(&p, 0, sizeof p);
    assert_int_equal(graph_plan_shortest(&scratch, &g, 0, 4, &p), EXPLORE_ERR_FULL);
    assert_int_equal(p.count, 0);
    /* With the shortcut open the cheapest path is still the long one: the cap is reported, not
     * silently traded for a dearer plan. */
    edges_on = 0x1Fu;
    assert_int_equal(graph_plan_shortest(&scratch, &g, 0, 4, &p), EXPLORE_ERR_FULL);
    e[4].cost = 4u; /* now as cheap as the line: fewer steps win the tie */
    assert_int_equal(graph_plan_shortest(&scratch, &g, 0, 4, &p), EXPLORE_OK);
    assert_int_equal(p.count, 2);
    assert_true(p.cost == 4u);
    uint64_t costs[EXPLORE_MAX_PLACES];
    e[4].cost = 9u;
    assert_int_equal(graph_plan_all_costs(&scratch, &g, 0, costs), EXPLORE_OK);
    assert_true(costs[4] == 4u);
    assert_int_equal(graph_plan_path_to(&scratch, 4, &p), EXPLORE_ERR_FULL);
    assert_int_equal(graph_plan_path_to(&scratch, 2, &p), EXPLORE_OK);
    assert_int_equal(p.count, 3);
}

static void test_capacities(void **state)
{
    (void)state;
    static graph_plan_scratch_t scratch;
    graph_plan_edge_t e[EXPLORE_MAX_EDGES + 1];
    for (uint32_t k = 0; k < EXPLORE_MAX_EDGES + 1u; ++k) {
        e[k].from = (uint8_t)(k % EXPLORE_MAX_PLACES);
        e[k].to = (uint8_t)((k + 1u) % EXPLORE_MAX_PLACES);
        e[k].cost = 1u;
    }
    graph_plan_graph_t g = {e, NULL, NULL, EXPLORE_MAX_PLACES, EXPLORE_MAX_EDGES};
    graph_plan_path_t p;
    assert_int_equal(graph_plan_shortest(&scratch, &g, 0, EXPLORE_MAX_PLACES - 1, &p),
                     EXPLORE_ERR_FULL); /* a ring 0→1→2→3→4: five nodes */
    assert_int_equal(graph_plan_shortest(&scratch, &g, 1, 4, &p), EXPLORE_OK);
    g.edge_count = EXPLORE_MAX_EDGES + 1;
    assert_int_equal(graph_plan_shortest(&scratch, &g, 0, 1, &p), EXPLORE_ERR_ARG);
    g.edge_count = EXPLORE_MAX_EDGES;
    g.node_count = EXPLORE_MAX_PLACES + 1;
    assert_int_equal(graph_plan_shortest(&scratch, &g, 0, 1, &p), EXPLORE_ERR_ARG);
    assert_int_equal(graph_plan_all_costs(&scratch, &g, 0, NULL), EXPLORE_ERR_ARG);
}

/* Exhaustive reference: the least cost over every simple path, and the fewest edges among the
 * least-cost ones. */
static const graph_plan_edge_t *x_edges;
static uint32_t x_edges_on, x_nodes_on, x_m;
static uint64_t x_best;
static uint32_t x_best_hops;

static void explore_paths(uint32_t v, uint32_t goal, uint32_t visited, uint64_t cost,
                          uint32_t hops)
{
    if (v == goal) {
        if (cost < x_best || (cost == x_best && hops < x_best_hops)) {
            x_best = cost;
            x_best_hops = hops;
        }
        return;
    }
    for (uint32_t e = 0; e < x_m; ++e) {
        uint32_t to = x_edges[e].to;
        if (x_edges[e].from != v || ((x_edges_on >> e) & 1u) == 0u ||
            ((x_nodes_on >> to) & 1u) == 0u || ((visited >> to) & 1u) != 0u) {
            continue;
        }
        explore_paths(to, goal, visited | (1u << to), cost + x_edges[e].cost, hops + 1u);
    }
}

static void test_random_full_graphs_match_exhaustive_search(void **state)
{
    (void)state;
    static graph_plan_scratch_t scratch;
    long ok = 0, full = 0, empty = 0;
    for (long trial = 0; trial < GRAPHS; ++trial) {
        graph_plan_edge_t e[EXPLORE_MAX_EDGES];
        for (uint32_t k = 0; k < EXPLORE_MAX_EDGES; ++k) {
            e[k].from = (uint8_t)rnd_below(EXPLORE_MAX_PLACES);
            e[k].to = (uint8_t)rnd_below(EXPLORE_MAX_PLACES);
            e[k].cost = rnd_below(2) ? rnd_below(4) : UINT32_MAX - rnd_below(2);
        }
        uint32_t edges_on = (uint32_t)rnd() | (uint32_t)rnd(); /* mostly usable */
        uint32_t nodes_on = (uint32_t)rnd() | (uint32_t)rnd() | (uint32_t)rnd();
        graph_plan_graph_t g = {e, &edges_on, &nodes_on, EXPLORE_MAX_PLACES, EXPLORE_MAX_EDGES};
        uint32_t s = rnd_below(EXPLORE_MAX_PLACES);
        uint32_t goal = rnd_below(EXPLORE_MAX_PLACES);
        x_edges = e;
        x_edges_on = edges_on;
        x_nodes_on = nodes_on;
        x_m = EXPLORE_MAX_EDGES;
        x_best = UINT64_MAX;
        x_best_hops = 0;
        if (s == goal || ((nodes_on >> goal) & 1u) != 0u) {
            explore_paths(s, goal, 1u << s, 0u, 0u);
        }
        graph_plan_path_t p;
        explore_status_t st = graph_plan_shortest(&scratch, &g, (uint8_t)s, (uint8_t)goal, &p);
        if (x_best == UINT64_MAX) {
            assert_int_equal(st, EXPLORE_ERR_EMPTY);
            ++empty;
        } else if (x_best_hops + 1u > EXPLORE_MAX_PLAN_STEPS) {
            assert_int_equal(st, EXPLORE_ERR_FULL);
            ++full;
        } else {
            assert_int_equal(st, EXPLORE_OK);
            assert_true(p.cost == x_best);
            assert_int_equal(p.count, x_best_hops + 1u);
            uint64_t sum = 0;
            for (uint32_t k = 0; k + 1u < p.count; ++k) {
                assert_int_equal(e[p.edge[k]].from, p.node[k]);
                assert_int_equal(e[p.edge[k]].to, p.node[k + 1]);
                assert_true(((edges_on >> p.edge[k]) & 1u) != 0u);
                sum += e[p.edge[k]].cost;
            }
            assert_true(sum == p.cost);
            ++ok;
        }
    }
    printf("  %ld full-size graphs: %ld paths, %ld over the step cap, %ld unreachable\n", GRAPHS,
           ok, full, empty);
    assert_true(full > 0 && ok > 0 && empty > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_line_beyond_the_step_cap),
        cmocka_unit_test(test_capacities),
        cmocka_unit_test(test_random_full_graphs_match_exhaustive_search),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
