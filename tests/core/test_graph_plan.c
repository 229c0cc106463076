/*
 * test_graph_plan.c — the global planner's Dijkstra (graph_plan.h) against brute force.
 *
 * Random graphs (seeded splitmix64; set EXPLORE_TEST_SEED to replay another seed) with random
 * costs — small ones, so that ties are common, and huge ones, so that totals pass 2^32 — random
 * unusable edges and nodes, parallel edges and self-loops. The reference is Floyd-Warshall over
 * (cost, edges) pairs compared lexicographically, which gives both the least cost and the fewest
 * edges among least-cost paths; every returned path is checked edge by edge.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#define TEST_RNG_DEFAULT_SEED UINT64_C(0x5EED1993)
#include "test_rng.h"

#include "graph_plan.h"

#define SMALL_GRAPHS 4000L /* n <= 12 */
#define LARGE_GRAPHS 300L  /* n = EXPLORE_MAX_PLACES, e = EXPLORE_MAX_EDGES */
#define MAXN 64
#define INF_COST UINT64_MAX

/* ---- generator -------------------------------------------------------------------------- */


/* ---- a random graph --------------------------------------------------------------------- */

typedef struct test_graph {
    graph_plan_edge_t edges[EXPLORE_MAX_EDGES];
    uint32_t edge_mask[GRAPH_PLAN_EDGE_WORDS];
    uint32_t node_mask[GRAPH_PLAN_NODE_WORDS];
    graph_plan_graph_t g;
} test_graph_t;

static void set_bit(uint32_t *w, uint32_t i, int on)
{
    if (on) {
        w[i >> 5] |= UINT32_C(1) << (i & 31u);
    } else {
        w[i >> 5] &= ~(UINT32_C(1) << (i & 31u));
    }
}

static int get_bit(const uint32_t *w, uint32_t i)
{
    return (int)((w[i >> 5] >> (i & 31u)) & 1u);
}

static uint32_t rnd_cost(void)
{
    switch (rnd_below(4)) {
    case 0: return rnd_below(3);               /* ties */
    case 1: return rnd_below(20);
    case 2: return rnd_below(100000);
    default: return rnd_below(8) == 0 ? UINT32_MAX - rnd_below(3) : (uint32_t)rnd();
    }
}

static void make_graph(test_graph_t *t, uint32_t n, uint32_t m)
{
    memset(t, 0, sizeof *t);
    for (uint32_t e = 0; e < m; ++e) {
        t->edges[e].from = (uint8_t)rnd_below(n);
        t->edges[e].to = (uint8_t)rnd_below(n);
        t->edges[e].cost = rnd_cost();
        set_bit(t->edge_mask, e, rnd_below(5) != 0);
    }
    for (uint32_t v = 0; v < n; ++v) {
        set_bit(t->node_mask, v, rnd_below(10) != 0);
    }
    t->g.edges = t->edges;
    t->g.node_count = (uint16_t)n;
    t->g.edge_count = (uint16_t)m;
    t->g.edge_usable = rnd_below(4) == 0 ? NULL : t->edge_mask;
    t->g.node_usable = rnd_below(3) == 0 ? NULL : t->node_mask;
}

static int edge_ok(const test_graph_t *t, uint32_t e)
{
    return t->g.edge_usable == NULL || get_bit(t->g.edge_usable, e);
}

static int node_ok(const test_graph_t *t, uint32_t v)
{
    return t->g.node_usable == NULL || get_bit(t->g.node_usable, v);
}

/* ---- the reference: Floyd-Warshall on (cost, edges) ------------------------------------- */

static uint64_t ref_cost[MAXN][MAXN];
static uint32_t ref_hops[MAXN][MAXN];

static int pair_less(uint64_t c1, uint32_t h1, uint64_t c2, uint32_t h2)
{
    return c1 < c2 || (c1 == c2 && h1 < h2);
}

static void floyd_warshall(const test_graph_t *t)
{
    uint32_t n = t->g.node_count;
    for (uint32_t a = 0; a < n; ++a) {
        for (uint32_t b = 0; b < n; ++b) {
            ref_cost[a][b] = a == b ? 0u : INF_COST;
            ref_hops[a][b] = 0u;
        }
    }
    for (uint32_t e = 0; e < t->g.edge_count; ++e) {
        const graph_plan_edge_t *ed = &t->edges[e];
        if (!edge_ok(t, e) || !node_ok(t, ed->to) || ed->from == ed->to) {
            continue; /* an unusable node is never entered */
        }
        if (pair_less(ed->cost, 1u, ref_cost[ed->from][ed->to], ref_hops[ed->from][ed->to])) {
            ref_cost[ed->from][ed->to] = ed->cost;
            ref_hops[ed->from][ed->to] = 1u;
        }
    }
    for (uint32_t k = 0; k < n; ++k) {
        for (uint32_t a = 0; a < n; ++a) {
            for (uint32_t b = 0; b < n; ++b) {
                if (ref_cost[a][k] == INF_COST || ref_cost[k][b] == INF_COST) {
                    continue;
                }
                uint64_t c = ref_cost[a][k] + ref_cost[k][b];
                uint32_t h = ref_hops[a][k] + ref_hops[k][b];
                if (pair_less(c, h, ref_cost[a][b], ref_hops[a][b])) {
                    ref_cost[a][b] = c;
                    ref_hops[a][b] = h;
                }
            }
        }
    }
}

/* Bellman-Ford from one start, for the large graphs (costs only). */
static void bellman_ford(const test_graph_t *t, uint32_t s, uint64_t *d)
{
    uint32_t n = t->g.node_count;
    for (uint32_t v = 0; v < n; ++v) {
        d[v] = INF_COST;
    }
    d[s] = 0;
    for (uint32_t round = 0; round + 1u < n; ++round) {
        int changed = 0;
        for (uint32_t e = 0; e < t->g.edge_count; ++e) {
            const graph_plan_edge_t *ed = &t->edges[e];
            if (!edge_ok(t, e) || !node_ok(t, ed->to) || d[ed->from] == INF_COST) {
                continue;
            }
            if (d[ed->from] + ed->cost < d[ed->to]) {
                d[ed->to] = d[ed->from] + ed->cost;
                changed = 1;
            }
        }
        if (!changed) {
            break;
        }
    }
}

/* A returned path is a real walk over usable edges into usable nodes whose costs sum to it. */
static void check_path(const test_graph_t *t, uint32_t s, uint32_t goal,
                       const graph_plan_path_t *p)
{
    assert_true(p->count >= 1 && p->count <= EXPLORE_MAX_PLAN_STEPS);
    assert_int_equal(p->node[0], s);
    assert_int_equal(p->node[p->count - 1], goal);
    uint64_t sum = 0;
    for (uint32_t k = 0; k + 1u < p->count; ++k) {
        uint32_t e = p->edge[k];
        assert_true(e < t->g.edge_count);
        assert_true(edge_ok(t, e));
        assert_int_equal(t->edges[e].from, p->node[k]);
        assert_int_equal(t->edges[e].to, p->node[k + 1]);
        assert_true(node_ok(t, p->node[k + 1]));
        sum += t->edges[e].cost;
    }
    assert_true(sum == p->cost);
}

/* ---- tests ------------------------------------------------------------------------------ */

static void test_random_small_graphs_match_floyd_warshall(void **state)
{
    (void)state;
    rng_start("small_graphs");
    static test_graph_t t;
    static graph_plan_scratch_t scratch;
    static graph_plan_scratch_t other; /* a shortest() would end the tree in `scratch` */
    long paths = 0, unreachable = 0, ties = 0;
    for (long trial = 0; trial < SMALL_GRAPHS; ++trial) {
        uint32_t n = 1u + rnd_below(12);
        uint32_t m = rnd_below(4u * n + 1u);
        make_graph(&t, n, m);
        floyd_warshall(&t);
        for (uint32_t s = 0; s < n; ++s) {
            uint64_t costs[EXPLORE_MAX_PLACES];
            assert_int_equal(graph_plan_all_costs(&scratch, &t.g, (uint8_t)s, costs), EXPLORE_OK);
            for (uint32_t goal = 0; goal < n; ++goal) {
                assert_true(costs[goal] == ref_cost[s][goal]);
                graph_plan_path_t p;
                memset(&p, 0xA5, sizeof p);
                graph_plan_path_t before = p;
                explore_status_t st = graph_plan_shortest(&scratch, &t.g, (uint8_t)s,
                                                          (uint8_t)goal, &p);
                if (ref_cost[s][goal] == INF_COST) {
                    assert_int_equal(st, EXPLORE_ERR_EMPTY);
                    assert_memory_equal(&p, &before, sizeof p); /* untouched */
                    ++unreachable;
                    continue;
                }
                assert_int_equal(st, EXPLORE_OK);
                check_path(&t, s, goal, &p);
                assert_true(p.cost == ref_cost[s][goal]);
                assert_int_equal(p.count - 1u, ref_hops[s][goal]); /* fewest edges on a tie */
                ++paths;
                if (ref_cost[s][goal] < 3u && p.count > 2u) {
                    ++ties;
                }
            }
        }
        /* graph_plan_path_to reads the tree that graph_plan_all_costs leaves. */
        uint32_t s = rnd_below(n);
        assert_int_equal(graph_plan_all_costs(&scratch, &t.g, (uint8_t)s, NULL), EXPLORE_OK);
        for (uint32_t goal = 0; goal < n; ++goal) {
            graph_plan_path_t p;
            explore_status_t st = graph_plan_path_to(&scratch, (uint8_t)goal, &p);
            if (ref_cost[s][goal] == INF_COST) {
                assert_int_equal(st, EXPLORE_ERR_EMPTY);
            } else {
                assert_int_equal(st, EXPLORE_OK);
                check_path(&t, s, goal, &p);
                assert_true(p.cost == ref_cost[s][goal]);
                graph_plan_path_t q;
                assert_int_equal(graph_plan_shortest(&other, &t.g, (uint8_t)s, (uint8_t)goal,
                                                     &q), EXPLORE_OK);
                assert_int_equal(q.count, p.count); /* same tie rule both ways */
                assert_memory_equal(q.node, p.node, p.count);
            }
        }
    }
    printf("  %ld graphs: %ld paths checked, %ld unreachable pairs, %ld cheap multi-edge paths\n",
           SMALL_GRAPHS, paths, unreachable, ties);
}

static void test_random_full_size_graphs_match_bellman_ford(void **state)
{
    (void)state;
    rng_start("large_graphs");
    static test_graph_t t;
    static graph_plan_scratch_t scratch;
    long paths = 0, unreachable = 0, full = 0;
    for (long trial = 0; trial < LARGE_GRAPHS; ++trial) {
        make_graph(&t, EXPLORE_MAX_PLACES, EXPLORE_MAX_EDGES);
        if (trial % 2 == 1) {
            /* Every other graph threads a cheap line through all nodes, so that many
             * cheapest paths are longer than the step cap. */
            for (uint32_t v = 0; v + 1u < EXPLORE_MAX_PLACES; ++v) {
                t.edges[v].from = (uint8_t)v;
                t.edges[v].to = (uint8_t)(v + 1u);
                t.edges[v].cost = rnd_below(3);
                set_bit(t.edge_mask, v, rnd_below(64) != 0);
                set_bit(t.node_mask, v + 1u, rnd_below(64) != 0);
            }
        }
        uint32_t s = rnd_below(EXPLORE_MAX_PLACES);
        uint64_t ref[MAXN];
        bellman_ford(&t, s, ref);
        floyd_warshall(&t);
        uint64_t costs[EXPLORE_MAX_PLACES];
        assert_int_equal(graph_plan_all_costs(&scratch, &t.g, (uint8_t)s, costs), EXPLORE_OK);
        for (uint32_t goal = 0; goal < EXPLORE_MAX_PLACES; ++goal) {
            assert_true(costs[goal] == ref[goal]);
            assert_true(ref_cost[s][goal] == ref[goal]);
            graph_plan_path_t p;
            explore_status_t st = graph_plan_shortest(&scratch, &t.g, (uint8_t)s,
                                                      (uint8_t)goal, &p);
            if (ref[goal] == INF_COST) {
                assert_int_equal(st, EXPLORE_ERR_EMPTY);
                ++unreachable;
            } else if (ref_hops[s][goal] + 1u > EXPLORE_MAX_PLAN_STEPS) {
                assert_int_equal(st, EXPLORE_ERR_FULL); /* even the fewest-edge one is too long */
                ++full;
            } else {
                assert_int_equal(st, EXPLORE_OK);
                check_path(&t, s, goal, &p);
                assert_true(p.cost == ref[goal]);
                assert_int_equal(p.count - 1u, ref_hops[s][goal]);
                ++paths;
            }
        }
    }
    printf("  %ld graphs of %d nodes, %d edges: %ld paths, %ld unreachable, %ld over the cap\n",
           LARGE_GRAPHS, EXPLORE_MAX_PLACES, EXPLORE_MAX_EDGES, paths, unreachable, full);
}

/* A line 0→1→…→n-1: the plan to the end has n nodes. */
static void make_line(test_graph_t *t, uint32_t n)
{
    memset(t, 0, sizeof *t);
    for (uint32_t v = 0; v + 1u < n; ++v) {
        t->edges[v].from = (uint8_t)v;
        t->edges[v].to = (uint8_t)(v + 1u);
        t->edges[v].cost = 10u;
    }
    t->g.edges = t->edges;
    t->g.node_count = (uint16_t)n;
    t->g.edge_count = (uint16_t)(n - 1u);
}

static void test_step_cap(void **state)
{
    (void)state;
    static test_graph_t t;
    static graph_plan_scratch_t scratch;
    graph_plan_path_t p;
    make_line(&t, EXPLORE_MAX_PLAN_STEPS + 1);
    assert_int_equal(graph_plan_shortest(&scratch, &t.g, 0, EXPLORE_MAX_PLAN_STEPS - 1, &p),
                     EXPLORE_OK);
    assert_int_equal(p.count, EXPLORE_MAX_PLAN_STEPS);
    assert_true(p.cost == 10u * (EXPLORE_MAX_PLAN_STEPS - 1u));
    memset(&p, 0, sizeof p);
    assert_int_equal(graph_plan_shortest(&scratch, &t.g, 0, EXPLORE_MAX_PLAN_STEPS, &p),
                     EXPLORE_ERR_FULL);
    assert_int_equal(p.count, 0); /* nothing written */
    /* The cost is still known to all_costs, and path_to reports the same cap. */
    uint64_t costs[EXPLORE_MAX_PLACES];
    assert_int_equal(graph_plan_all_costs(&scratch, &t.g, 0, costs), EXPLORE_OK);
    assert_true(costs[EXPLORE_MAX_PLAN_STEPS] == 10u * EXPLORE_MAX_PLAN_STEPS);
    assert_int_equal(graph_plan_path_to(&scratch, EXPLORE_MAX_PLAN_STEPS, &p), EXPLORE_ERR_FULL);
}

static void test_ties_are_deterministic(void **state)
{
    (void)state;
    static graph_plan_scratch_t scratch;
    /* Diamond 0→{1,2}→3 of equal cost, a direct 0→3 of the same total, and parallel edges. */
    graph_plan_edge_t e[] = {
        {5u, 0, 2}, {5u, 0, 1}, {5u, 2, 3}, {5u, 1, 3}, /* two 2-edge paths of cost 10 */
        {5u, 4, 5}, {5u, 4, 5}, {4u, 4, 5},             /* parallel: the cheapest, index 6 */
        {5u, 6, 7}, {5u, 6, 7},                         /* parallel equal: the lower, index 7 */
        {10u, 0, 8}, {5u, 0, 9}, {5u, 9, 8},           /* equal cost: the direct one wins */
    };
    graph_plan_graph_t g = {e, NULL, NULL, 10, (uint16_t)(sizeof e / sizeof e[0])};
    graph_plan_path_t p;
    assert_int_equal(graph_plan_shortest(&scratch, &g, 0, 3, &p), EXPLORE_OK);
    assert_int_equal(p.count, 3);
    assert_int_equal(p.node[1], 1); /* node 1 is settled before node 2 */
    assert_int_equal(p.edge[0], 1);
    assert_int_equal(p.edge[1], 3);
    assert_true(p.cost == 10u);
    assert_int_equal(graph_plan_shortest(&scratch, &g, 4, 5, &p), EXPLORE_OK);
    assert_int_equal(p.edge[0], 6);
    assert_int_equal(graph_plan_shortest(&scratch, &g, 6, 7, &p), EXPLORE_OK);
    assert_int_equal(p.edge[0], 7);
    assert_int_equal(graph_plan_shortest(&scratch, &g, 0, 8, &p), EXPLORE_OK);
    assert_int_equal(p.count, 2);
    assert_int_equal(p.edge[0], 9);
    assert_int_equal(graph_plan_shortest(&scratch, &g, 3, 3, &p), EXPLORE_OK);
    assert_int_equal(p.count, 1);
    assert_true(p.cost == 0u);
}

static void test_unusable_edges_and_nodes(void **state)
{
    (void)state;
    static graph_plan_scratch_t scratch;
    graph_plan_edge_t e[] = {{1u, 0, 1}, {1u, 1, 2}, {5u, 0, 2}, {1u, 2, 0}};
    uint32_t edges_on = 0xFu & ~(UINT32_C(1) << 1); /* 1→2 closed */
    uint32_t nodes_on = 0x7u;
    graph_plan_graph_t g = {e, &edges_on, &nodes_on, 3, 4};
    graph_plan_path_t p;
    assert_int_equal(graph_plan_shortest(&scratch, &g, 0, 2, &p), EXPLORE_OK);
    assert_int_equal(p.count, 2);
    assert_true(p.cost == 5u);
    edges_on = 0xFu;
    nodes_on = 0x5u; /* node 1 unusable: the detour is closed again */
    assert_int_equal(graph_plan_shortest(&scratch, &g, 0, 2, &p), EXPLORE_OK);
    assert_true(p.cost == 5u);
    assert_int_equal(graph_plan_shortest(&scratch, &g, 0, 1, &p), EXPLORE_ERR_EMPTY);
    /* The start may be unusable (the robot is there): it can still be left. */
    nodes_on = 0x6u;
    assert_int_equal(graph_plan_shortest(&scratch, &g, 0, 2, &p), EXPLORE_OK);
    assert_true(p.cost == 2u);
    assert_int_equal(graph_plan_shortest(&scratch, &g, 0, 0, &p), EXPLORE_OK);
    assert_int_equal(graph_plan_shortest(&scratch, &g, 1, 0, &p), EXPLORE_ERR_EMPTY);
    uint64_t costs[3];
    assert_int_equal(graph_plan_all_costs(&scratch, &g, 1, costs), EXPLORE_OK);
    assert_true(costs[0] == GRAPH_PLAN_UNREACHABLE);
    assert_true(costs[1] == 0u);
    assert_true(costs[2] == 1u);
}

static void test_bad_arguments(void **state)
{
    (void)state;
    static graph_plan_scratch_t scratch;
    graph_plan_edge_t e[] = {{1u, 0, 1}, {1u, 1, 2}};
    graph_plan_graph_t g = {e, NULL, NULL, 3, 2};
    graph_plan_path_t p;
    uint64_t costs[3] = {7, 7, 7};
    assert_int_equal(graph_plan_shortest(NULL, &g, 0, 1, &p), EXPLORE_ERR_ARG);
    assert_int_equal(graph_plan_shortest(&scratch, NULL, 0, 1, &p), EXPLORE_ERR_ARG);
    assert_int_equal(graph_plan_shortest(&scratch, &g, 0, 1, NULL), EXPLORE_ERR_ARG);
    assert_int_equal(graph_plan_shortest(&scratch, &g, 3, 1, &p), EXPLORE_ERR_ARG);
    assert_int_equal(graph_plan_shortest(&scratch, &g, 0, 3, &p), EXPLORE_ERR_ARG);
    assert_int_equal(graph_plan_all_costs(&scratch, &g, 3, costs), EXPLORE_ERR_ARG);
    assert_int_equal(graph_plan_all_costs(NULL, &g, 0, costs), EXPLORE_ERR_ARG);
    assert_true(costs[0] == 7u && costs[1] == 7u && costs[2] == 7u);
    /* path_to needs a complete tree: not after a shortest (which stops at its goal). */
    assert_int_equal(graph_plan_shortest(&scratch, &g, 0, 1, &p), EXPLORE_OK);
    assert_int_equal(graph_plan_path_to(&scratch, 1, &p), EXPLORE_ERR_ARG);
    assert_int_equal(graph_plan_all_costs(&scratch, &g, 0, NULL), EXPLORE_OK);
    assert_int_equal(graph_plan_path_to(&scratch, 3, &p), EXPLORE_ERR_ARG);
    assert_int_equal(graph_plan_path_to(NULL, 1, &p), EXPLORE_ERR_ARG);
    assert_int_equal(graph_plan_path_to(&scratch, 1, NULL), EXPLORE_ERR_ARG);
    /* Bad graphs. */
    graph_plan_graph_t bad = g;
    bad.node_count = 0;
    assert_int_equal(graph_plan_shortest(&scratch, &bad, 0, 0, &p), EXPLORE_ERR_ARG);
    bad = g;
    bad.node_count = EXPLORE_MAX_PLACES + 1;
    assert_int_equal(graph_plan_all_costs(&scratch, &bad, 0, NULL), EXPLORE_ERR_ARG);
    bad = g;
    bad.edge_count = EXPLORE_MAX_EDGES + 1;
    assert_int_equal(graph_plan_all_costs(&scratch, &bad, 0, NULL), EXPLORE_ERR_ARG);
    bad = g;
    bad.edges = NULL;
    assert_int_equal(graph_plan_all_costs(&scratch, &bad, 0, NULL), EXPLORE_ERR_ARG);
    bad.edge_count = 0; /* no edges: NULL is fine */
    assert_int_equal(graph_plan_shortest(&scratch, &bad, 0, 2, &p), EXPLORE_ERR_EMPTY);
    graph_plan_edge_t e_bad[] = {{1u, 0, 1}, {1u, 1, 3}};
    bad = g;
    bad.edges = e_bad;
    assert_int_equal(graph_plan_shortest(&scratch, &bad, 0, 1, &p), EXPLORE_ERR_ARG);
}

int main(void)
{
    rng_seed_from_env();
    printf("test_graph_plan: seed 0x%llx\n", (unsigned long long)g_seed);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_small_graphs_match_floyd_warshall),
        cmocka_unit_test(test_random_full_size_graphs_match_bellman_ford),
        cmocka_unit_test(test_step_cap),
        cmocka_unit_test(test_ties_are_deterministic),
        cmocka_unit_test(test_unusable_edges_and_nodes),
        cmocka_unit_test(test_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
