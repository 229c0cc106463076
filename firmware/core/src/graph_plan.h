/*
 * graph_plan.h — global planning: bounded Dijkstra over an abstract directed graph (paper §4.3).
 *
 * "At the global level, Dijkstra's algorithm is used to compute a path between the place that the
 * robot is currently in and the place it wants to get to." This module knows nothing of places:
 * the caller (the place graph) describes its graph as arrays — nodes 0..node_count-1, edges
 * (from, to, cost) — with optional usable-bitmasks for edges and nodes, and gets back the node
 * sequence (which doubles as the sensor plan: each place belongs to one landmark) and the edge
 * indices (whose intersection regions the local planner aims for).
 *
 * Rules:
 *   - costs are uint32_t in the caller's unit (e.g. mm); totals are uint64_t, so they never wrap;
 *   - an unusable edge is never taken; an unusable node is never entered (the start node is
 *     where the robot already is, so it may always be left; an unusable goal is unreachable);
 *   - ties are broken deterministically, so the result is the same on every platform: among
 *     paths of equal cost the one with fewer edges wins; then each node keeps the predecessor
 *     that reached it first, nodes being settled in (cost, edges, lowest index) order and a
 *     node's edges tried in increasing edge index;
 *   - work is bounded: O(n² + e) per call (array-scan Dijkstra, n <= EXPLORE_MAX_PLACES,
 *     e <= EXPLORE_MAX_EDGES; the scan covers only the reached, unsettled nodes, so sparse
 *     graphs cost far less), with the outgoing edges bucketed once per call (counting sort,
 *     O(n + e)); no recursion; all memory in the caller's graph_plan_scratch_t.
 */
#ifndef EXPLORE_GRAPH_PLAN_H
#define EXPLORE_GRAPH_PLAN_H

#include <stdint.h>

#include "explore/config.h"
#include "explore/status.h"

/// Words of a usable-bitmask over EXPLORE_MAX_EDGES edges (bit e of word e / 32).
#define GRAPH_PLAN_EDGE_WORDS ((EXPLORE_MAX_EDGES + 31) / 32)

/// Words of a usable-bitmask over EXPLORE_MAX_PLACES nodes (bit n of word n / 32).
#define GRAPH_PLAN_NODE_WORDS ((EXPLORE_MAX_PLACES + 31) / 32)

/// Cost of a node that cannot be reached, in graph_plan_all_costs' output.
#define GRAPH_PLAN_UNREACHABLE UINT64_MAX

/// One directed edge.
typedef struct graph_plan_edge {
    uint32_t cost;               ///< cost of taking the edge, caller's unit (e.g. mm)
    uint8_t from;                ///< source node, < node_count
    uint8_t to;                  ///< target node, < node_count
} graph_plan_edge_t;

/// A graph, as the caller's arrays (read only, never kept after the call).
typedef struct graph_plan_graph {
    const graph_plan_edge_t *edges;  ///< edge_count edges (may be NULL when edge_count = 0)
    const uint32_t *edge_usable;     ///< bit e set = edge e usable; NULL = every edge usable
    const uint32_t *node_usable;     ///< bit n set = node n usable; NULL = every node usable
    uint16_t node_count;             ///< nodes 0..node_count-1; 1 to EXPLORE_MAX_PLACES
    uint16_t edge_count;             ///< edges used; 0 to EXPLORE_MAX_EDGES
} graph_plan_graph_t;

/// A path: nodes node[0] = start ... node[count-1] = goal, joined by edges edge[0..count-2].
typedef struct graph_plan_path {
    uint64_t cost;                             ///< sum of the edge costs, caller's unit
    uint16_t edge[EXPLORE_MAX_PLAN_STEPS - 1]; ///< edge index taken from node[k] to node[k+1]
    uint8_t node[EXPLORE_MAX_PLAN_STEPS];      ///< the nodes (places) in order
    uint8_t count;                             ///< nodes in the path, 1..EXPLORE_MAX_PLAN_STEPS
} graph_plan_path_t;

/// Working memory of one search, owned by the caller (it may live on the stack or in a static
/// explorer_t). After graph_plan_all_costs it also holds the shortest-path tree that
/// graph_plan_path_to reads. Treat as opaque.
typedef struct graph_plan_scratch {
    uint64_t dist[EXPLORE_MAX_PLACES];           ///< best cost found so far, caller's unit
    uint16_t out_first[EXPLORE_MAX_PLACES + 1];  ///< node n's edges: out_edge[out_first[n]..]
    uint16_t out_edge[EXPLORE_MAX_EDGES];        ///< usable edge indices bucketed by source node
    uint16_t pred_edge[EXPLORE_MAX_PLACES];      ///< edge into the node on its best path
    uint8_t pred_node[EXPLORE_MAX_PLACES];       ///< the node before it on its best path
    uint8_t hops[EXPLORE_MAX_PLACES];            ///< edges on the node's best path (saturating)
    uint8_t settled[EXPLORE_MAX_PLACES];         ///< 1 once the node's cost is final
    uint8_t open[EXPLORE_MAX_PLACES];            ///< reached, unsettled nodes (any order)
    uint16_t open_count;                         ///< entries used in open
    uint16_t node_count;                         ///< nodes of the graph of the tree
    uint8_t start;                               ///< root of the tree
    uint8_t tree_valid;                          ///< 1 after a complete graph_plan_all_costs
} graph_plan_scratch_t;

/// The cheapest path from `start` to `goal` into *out (node sequence, edges, total cost).
/// start == goal gives the one-node path of cost 0. EXPLORE_ERR_EMPTY when the goal cannot be
/// reached; EXPLORE_ERR_FULL when the cheapest path has more than EXPLORE_MAX_PLAN_STEPS nodes;
/// EXPLORE_ERR_ARG on NULL, a bad count, start or goal >= node_count, or an edge whose end is
/// >= node_count. *out is written only on EXPLORE_OK. Work: O(n² + e).
explore_status_t graph_plan_shortest(graph_plan_scratch_t *scratch, const graph_plan_graph_t *g,
                                     uint8_t start, uint8_t goal, graph_plan_path_t *out);

/// The cheapest cost from `start` to every node into costs[0..node_count-1] (caller's unit;
/// GRAPH_PLAN_UNREACHABLE when a node cannot be reached; `costs` may be NULL to only build the
/// tree), and the shortest-path tree in *scratch for graph_plan_path_to. EXPLORE_ERR_ARG as for
/// graph_plan_shortest (nothing written). Work: O(n² + e).
explore_status_t graph_plan_all_costs(graph_plan_scratch_t *scratch, const graph_plan_graph_t *g,
                                      uint8_t start, uint64_t *costs);

/// The path from the tree's start to `goal`, from the tree the last graph_plan_all_costs left
/// in *scratch (the graph must not have changed since). Same results as graph_plan_shortest;
/// EXPLORE_ERR_ARG also when the scratch holds no complete tree. Work: O(path length).
explore_status_t graph_plan_path_to(const graph_plan_scratch_t *scratch, uint8_t goal,
                                    graph_plan_path_t *out);

#endif /* EXPLORE_GRAPH_PLAN_H */
