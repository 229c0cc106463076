/*
 * graph_plan.c — bounded Dijkstra for the global plan (Taylor & Kriegman 1993, §4.3).
 *
 * The place graph is small (n <= EXPLORE_MAX_PLACES <= 255 nodes, e <= EXPLORE_MAX_EDGES edges),
 * so the plain array form of Dijkstra's algorithm is the right one: picking the next node is a
 * scan of the open list (reached but unsettled nodes, at most n), n times, and each edge is
 * relaxed at most once — O(n² + e), with no heap structure to get wrong and a worst case that a
 * per-step instruction budget can count on. The outgoing edges are bucketed by source node once per
 * call with a stable counting sort (O(n + e)), so relaxing a node touches only its own edges, in
 * increasing edge index.
 *
 * Labels are (cost, edges) compared lexicographically: still a valid Dijkstra order (both parts
 * add up along a path and never decrease), and it makes the cheapest path also the shortest in
 * steps among equally cheap ones, which keeps plans under EXPLORE_MAX_PLAN_STEPS when it can.
 * Costs are uint32_t per edge and uint64_t in sum: a simple path has fewer than 255 edges, so a
 * total stays below 2^40 and never wraps.
 */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "graph_plan.h"

/* pred_edge of a node with no predecessor (the start, or not reached). */
#define NO_EDGE UINT16_MAX

/* goal of a search that settles every reachable node. */
#define NO_GOAL UINT32_MAX

static bool bit_set(const uint32_t *words, uint32_t i)
{
    return ((words[i >> 5] >> (i & 31u)) & 1u) != 0u;
}

static bool edge_usable(const graph_plan_graph_t *g, uint32_t e)
{
    return g->edge_usable == NULL || bit_set(g->edge_usable, e);
}

static bool node_usable(const graph_plan_graph_t *g, uint32_t n)
{
    return g->node_usable == NULL || bit_set(g->node_usable, n);
}

/* Check the graph and the start, bucket its usable edges by source node, and reset the labels.
 * On EXPLORE_ERR_ARG the scratch holds no tree (and nothing else of use). */
static explore_status_t prepare(graph_plan_scratch_t *s, const graph_plan_graph_t *g,
                                uint32_t start)
{
    if (s == NULL || g == NULL) {
        return EXPLORE_ERR_ARG;
    }
    s->tree_valid = 0u;
    uint32_t n = g->node_count;
    uint32_t m = g->edge_count;
    if (n == 0u || n > (uint32_t)EXPLORE_MAX_PLACES || m > (uint32_t)EXPLORE_MAX_EDGES ||
        (m > 0u && g->edges == NULL) || start >= n) {
        return EXPLORE_ERR_ARG;
    }
    s->node_count = (uint16_t)n;
    s->start = (uint8_t)start;

    /* Counting sort of the edges worth relaxing: usable, into a usable node, not a self-loop
     * (which can never improve a label). The first pass checks every edge, marks the ones to
     * keep and counts them per source node in out_first[v + 1]; prefix sums turn the counts into
     * bucket starts; the second pass places the marked edges, pred_edge serving as the cursor. */
    uint32_t keep[GRAPH_PLAN_EDGE_WORDS];
    memset(keep, 0, sizeof keep);
    memset(s->out_first, 0, sizeof s->out_first);
    for (uint32_t e = 0u; e < m; ++e) {
        const graph_plan_edge_t *ed = &g->edges[e];
        if (ed->from >= n || ed->to >= n) {
            return EXPLORE_ERR_ARG;
        }
        if (edge_usable(g, e) && node_usable(g, ed->to) && ed->from != ed->to) {
            keep[e >> 5] |= UINT32_C(1) << (e & 31u);
            s->out_first[ed->from + 1u] = (uint16_t)(s->out_first[ed->from + 1u] + 1u);
        }
    }
    for (uint32_t v = 0u; v < n; ++v) {
        s->out_first[v + 1u] = (uint16_t)(s->out_first[v + 1u] + s->out_first[v]);
        s->pred_edge[v] = s->out_first[v];
    }
    for (uint32_t e = 0u; e < m; ++e) {
        if (bit_set(keep, e)) {
            uint32_t from = g->edges[e].from;
            uint16_t at = s->pred_edge[from];
            EXPLORE_ASSERT(at < s->out_first[from + 1u]);
            s->out_edge[at] = (uint16_t)e;
            s->pred_edge[from] = (uint16_t)(at + 1u);
        }
    }

    for (uint32_t v = 0u; v < n; ++v) {
        s->dist[v] = GRAPH_PLAN_UNREACHABLE;
        s->hops[v] = 0u;
        s->settled[v] = 0u;
        s->pred_edge[v] = NO_EDGE;
        s->pred_node[v] = 0u;
    }
    s->dist[start] = 0u;
    s->open[0] = (uint8_t)start;
    s->open_count = 1u;
    return EXPLORE_OK;
}

/* True when label (d1, h1) of node v1 comes before (d2, h2) of node v2. */
static bool label_before(uint64_t d1, uint32_t h1, uint32_t v1, uint64_t d2, uint32_t h2,
                         uint32_t v2)
{
    if (d1 != d2) {
        return d1 < d2;
    }
    if (h1 != h2) {
        return h1 < h2;
    }
    return v1 < v2;
}

/* Dijkstra from the prepared start until `goal` is settled (or every reachable node is, for
 * NO_GOAL). At most n rounds; each scans the open list (reached, unsettled nodes: at most n)
 * and relaxes the settled node's own edges. */
static void run(graph_plan_scratch_t *s, const graph_plan_graph_t *g, uint32_t goal)
{
    uint32_t n = s->node_count;
    for (uint32_t round = 0u; round < n && s->open_count > 0u; ++round) {
        /* The open node with the least (cost, edges, index). */
        uint32_t best = 0u;
        for (uint32_t k = 1u; k < s->open_count; ++k) {
            uint32_t v = s->open[k];
            uint32_t b = s->open[best];
            if (label_before(s->dist[v], s->hops[v], v, s->dist[b], s->hops[b], b)) {
                best = k;
            }
        }
        uint32_t u = s->open[best];
        s->open_count = (uint16_t)(s->open_count - 1u);
        s->open[best] = s->open[s->open_count];
        /* cppcheck-suppress arrayIndexOutOfBoundsCond ; u is an open node (< n), never NO_GOAL */
        s->settled[u] = 1u;
        if (u == goal) {
            return;
        }
        uint32_t hops = s->hops[u] < UINT8_MAX ? s->hops[u] + 1u : UINT8_MAX;
        for (uint32_t k = s->out_first[u]; k < s->out_first[u + 1u]; ++k) {
            uint32_t e = s->out_edge[k];
            const graph_plan_edge_t *ed = &g->edges[e];
            uint32_t v = ed->to;
            if (s->settled[v] != 0u) {
                continue;
            }
            uint64_t d = s->dist[u] + ed->cost;
            if (d < s->dist[v] || (d == s->dist[v] && hops < s->hops[v])) {
                if (s->dist[v] == GRAPH_PLAN_UNREACHABLE) {
                    EXPLORE_ASSERT(s->open_count < n);
                    s->open[s->open_count] = (uint8_t)v;
                    s->open_count = (uint16_t)(s->open_count + 1u);
                }
                s->dist[v] = d;
                s->hops[v] = (uint8_t)hops;
                s->pred_edge[v] = (uint16_t)e;
                s->pred_node[v] = (uint8_t)u;
            }
        }
    }
}

/* The path to a settled `goal` from the labels in *s. */
static explore_status_t extract(const graph_plan_scratch_t *s, uint32_t goal,
                                graph_plan_path_t *out)
{
    if (s->settled[goal] == 0u) {
        return EXPLORE_ERR_EMPTY;
    }
    uint32_t count = (uint32_t)s->hops[goal] + 1u;
    if (count > (uint32_t)EXPLORE_MAX_PLAN_STEPS) {
        return EXPLORE_ERR_FULL;
    }
    out->cost = s->dist[goal];
    out->count = (uint8_t)count;
    uint32_t v = goal;
    out->node[count - 1u] = (uint8_t)v;
    for (uint32_t k = count - 1u; k >= 1u; --k) {
        EXPLORE_ASSERT(s->pred_edge[v] != NO_EDGE);
        out->edge[k - 1u] = s->pred_edge[v];
        v = s->pred_node[v];
        out->node[k - 1u] = (uint8_t)v;
    }
    EXPLORE_ASSERT(v == s->start);
    return EXPLORE_OK;
}

explore_status_t graph_plan_shortest(graph_plan_scratch_t *scratch, const graph_plan_graph_t *g,
                                     uint8_t start, uint8_t goal, graph_plan_path_t *out)
{
    if (out == NULL || g == NULL || goal >= g->node_count) {
        return EXPLORE_ERR_ARG;
    }
    explore_status_t st = prepare(scratch, g, start);
    if (st != EXPLORE_OK) {
        return st;
    }
    if (!node_usable(g, goal) && goal != start) {
        return EXPLORE_ERR_EMPTY;
    }
    run(scratch, g, goal);
    return extract(scratch, goal, out);
}

explore_status_t graph_plan_all_costs(graph_plan_scratch_t *scratch, const graph_plan_graph_t *g,
                                      uint8_t start, uint64_t *costs)
{
    explore_status_t st = prepare(scratch, g, start);
    if (st != EXPLORE_OK) {
        return st;
    }
    run(scratch, g, NO_GOAL);
    scratch->tree_valid = 1u;
    if (costs != NULL) {
        for (uint32_t v = 0u; v < scratch->node_count; ++v) {
            costs[v] = scratch->dist[v];
        }
    }
    return EXPLORE_OK;
}

explore_status_t graph_plan_path_to(const graph_plan_scratch_t *scratch, uint8_t goal,
                                    graph_plan_path_t *out)
{
    if (scratch == NULL || out == NULL || scratch->tree_valid == 0u ||
        goal >= scratch->node_count) {
        return EXPLORE_ERR_ARG;
    }
    return extract(scratch, goal, out);
}
