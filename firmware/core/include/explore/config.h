/*
 * config.h — every capacity of the exploration core, in one place.
 *
 * Each capacity is a compile-time constant with a description and its limits, in the manner of
 * NASA cFS' *_internal_cfg.h. A project (or a test) overrides any of them by defining it before
 * this header is read, most simply with a config file named by EXPLORE_CONFIG_FILE:
 *
 *     cc -DEXPLORE_CONFIG_FILE='"test_config.h"' ...
 *
 * config_verify.h checks every limit at compile time. Running out of a capacity at run time is
 * a status (EXPLORE_ERR_FULL), never a write past the end of an array.
 */
#ifndef EXPLORE_CONFIG_H
#define EXPLORE_CONFIG_H

#ifdef EXPLORE_CONFIG_FILE
#include EXPLORE_CONFIG_FILE
#endif

/**
 * \brief Landmarks the core can remember.
 * \par Description: one local map, one landmark record and one row of the relational map each.
 *      Landmark ids arriving from vision are mapped onto these slots; an id seen when all slots are
 *      taken is counted and ignored.
 * \par Limits: 2 to 255 (a slot index fits in a uint8_t).
 */
#ifndef EXPLORE_MAX_LANDMARKS
#define EXPLORE_MAX_LANDMARKS 32
#endif

/**
 * \brief Largest landmark id vision may report.
 * \par Description: ids above this are bad input: counted and the observation dropped.
 * \par Limits: 1 to 65535.
 */
#ifndef EXPLORE_MAX_LANDMARK_ID
#define EXPLORE_MAX_LANDMARK_ID 65535
#endif

/**
 * \brief Landmark observations in one sensor frame.
 * \par Description: the recognition system's output for one frame; more is bad input.
 * \par Limits: 1 to 64, and not more than EXPLORE_MAX_LANDMARKS.
 */
#ifndef EXPLORE_MAX_OBSERVATIONS
#define EXPLORE_MAX_OBSERVATIONS 16
#endif

/**
 * \brief Beams of the range ring (sonar / IR) in one sensor frame.
 * \par Description: beams are evenly spaced around the robot, beam 0 along its heading.
 * \par Limits: 4 to 64.
 */
#ifndef EXPLORE_MAX_RANGE_BEAMS
#define EXPLORE_MAX_RANGE_BEAMS 32
#endif

/**
 * \brief Rings of a landmark's polar grid.
 * \par Description: ring spacing grows with range, since vision error grows with the square
 *      of the distance (paper §4); see polar_grid.h.
 * \par Limits: 4 to 64.
 */
#ifndef EXPLORE_GRID_RINGS
#define EXPLORE_GRID_RINGS 16
#endif

/**
 * \brief Sectors of a landmark's polar grid.
 * \par Description: equal angular sectors about the landmark; sector index wraps around.
 * \par Limits: 8 to 256, a power of two (sector lookup is a shift of the bearing).
 */
#ifndef EXPLORE_GRID_SECTORS
#define EXPLORE_GRID_SECTORS 64
#endif

/**
 * \brief Places (connected free-and-visible regions) kept per landmark.
 * \par Description: smaller regions beyond this count are dropped and counted.
 * \par Limits: 1 to 32.
 */
#ifndef EXPLORE_MAX_PLACES_PER_LANDMARK
#define EXPLORE_MAX_PLACES_PER_LANDMARK 4
#endif

/**
 * \brief Places kept over all landmarks (the place pool).
 * \par Description: each place holds a bitset of its landmark's cells (EXPLORE_GRID_CELLS / 8
 *      bytes); a place that finds the pool full is dropped and counted.
 * \par Limits: 1 to 255, and not more than EXPLORE_MAX_LANDMARKS * EXPLORE_MAX_PLACES_PER_LANDMARK.
 */
#ifndef EXPLORE_MAX_PLACES
#define EXPLORE_MAX_PLACES 64
#endif

/**
 * \brief Edges of the place graph.
 * \par Description: a directed edge between two places of different landmarks that overlap.
 * \par Limits: 1 to 4096. Each edge holds a bitset of its source landmark's cells.
 */
#ifndef EXPLORE_MAX_EDGES
#define EXPLORE_MAX_EDGES 160
#endif

/**
 * \brief Landmark pairs in the relational map.
 * \par Description: one interval transform per pair of landmarks ever seen together.
 * \par Limits: 1 to EXPLORE_MAX_LANDMARKS * (EXPLORE_MAX_LANDMARKS - 1) / 2.
 */
#ifndef EXPLORE_MAX_RELATIONS
#define EXPLORE_MAX_RELATIONS 240
#endif

/**
 * \brief Steps of one global plan (places along a place-graph path).
 * \par Description: a longer shortest path is reported as EXPLORE_ERR_FULL.
 * \par Limits: 2 to 255.
 */
#ifndef EXPLORE_MAX_PLAN_STEPS
#define EXPLORE_MAX_PLAN_STEPS 32
#endif

/**
 * \brief Waypoints of one local plan (cell centres through one landmark's grid).
 * \par Description: a longer path is reported as EXPLORE_ERR_FULL.
 * \par Limits: 2 to 1024.
 */
#ifndef EXPLORE_MAX_WAYPOINTS
#define EXPLORE_MAX_WAYPOINTS 96
#endif

/**
 * \brief Goals of frontier trips remembered as tried.
 * \par Description: once no landmark is left to visit, the explorer makes trips to the edge of
 *      its known map to find more; the goals of trips that found nothing are not tried again.
 *      When full, the oldest is forgotten.
 * \par Limits: 1 to 255.
 */
#ifndef EXPLORE_MAX_FRONTIER_TRIED
#define EXPLORE_MAX_FRONTIER_TRIED 16
#endif

/**
 * \brief Flood-fill steps of one place recomputation at most.
 * \par Description: the places of a landmark are the connected free-and-visible regions of its
 *      grid, found by a walk that tries each cell's four neighbours and steps back once, after
 *      one scan of all cells: 6 steps a cell fill every region of any grid. A smaller budget
 *      stops the walk early and keeps fewer places.
 * \par Limits: 6 * EXPLORE_GRID_CELLS to 2^31.
 */
#ifndef PLACES_RECOMPUTE_BUDGET
#define PLACES_RECOMPUTE_BUDGET (6 * EXPLORE_GRID_CELLS)
#endif

/**
 * \brief Cell tests of the place graph's pair job in one explorer_step at most.
 * \par Description: the edges of a pair of landmarks are rebuilt by a job that tests one cell
 *      of a place of either landmark at a time against the other landmark's places (about
 *      1 000 to 3 000 instructions a test), at most 2 * EXPLORE_GRID_CELLS tests a pair; a step
 *      makes at most this many, and the job's new edges replace the old ones when it is done.
 *      A smaller budget spreads a rebuild over more steps.
 * \par Limits: 1 to 2 * EXPLORE_GRID_CELLS.
 */
#ifndef PLACE_GRAPH_PAIR_STEP_CELLS
#define PLACE_GRAPH_PAIR_STEP_CELLS 128
#endif

/**
 * \brief Compositions of pose carries through the relational map in one explorer_step at most.
 * \par Description: a landmark whose pose box was dropped gets one carried from another's,
 *      composed along the relations between them (one composition per relation and one for the
 *      pose, about 2 000 to 3 000 instructions each; the search of the chains from it counts as
 *      RELMAP_MAX_CHAIN_LINKS). A carry that needs more goes on at the next step; a selection
 *      that has more to carry takes more steps, the robot stopped.
 * \par Limits: RELMAP_MAX_CHAIN_LINKS * 2 + 1 to 65535 (a whole chain and its search fit).
 */
#ifndef EXPLORE_CARRY_WORK_PER_STEP
#define EXPLORE_CARRY_WORK_PER_STEP 64
#endif

/**
 * \brief Samples one range beam takes at most when it is traced through a local map.
 * \par Description: the sampling step of the grid's geometry is chosen so that a chord of the
 *      whole grid (twice the outer radius) takes fewer samples than this; the bound keeps one
 *      beam's work fixed whatever the grid's size.
 * \par Limits: 16 to 65535 (the sample count of one update is a uint16_t).
 */
#ifndef POLAR_BEAM_MAX_SAMPLES
#define POLAR_BEAM_MAX_SAMPLES 1024
#endif

/**
 * \brief Longest chain of relations the relational map composes, links.
 * \par Description: the pose of one landmark's frame in another's is found along a chain of
 *      pairwise relations; a composition widens with every link, so long chains are rarely
 *      useful, and the bound keeps the search O(RELMAP_MAX_CHAIN_LINKS * EXPLORE_MAX_RELATIONS).
 * \par Limits: 1 to 254; a chain never has more than EXPLORE_MAX_LANDMARKS - 1 links anyway.
 */
#ifndef RELMAP_MAX_CHAIN_LINKS
#define RELMAP_MAX_CHAIN_LINKS 8
#endif

/**
 * \brief Size of one explorer_t, bytes.
 * \par Description: the RAM a Labmate-class controller gives the exploration core. explorer_t
 *      is storage of this size (rounded up to whole 8-byte words); a configuration whose state
 *      does not fit it does not compile (explorer_impl.h). explore-sizes prints how much of it
 *      the state uses.
 * \par Limits: any; the default capacities need about 110 KiB.
 */
#ifndef EXPLORE_STATE_BUDGET_BYTES
#define EXPLORE_STATE_BUDGET_BYTES 131072
#endif

/// Cells of one polar grid (derived, not configurable).
#define EXPLORE_GRID_CELLS (EXPLORE_GRID_RINGS * EXPLORE_GRID_SECTORS)

#include "explore/config_verify.h"

#endif /* EXPLORE_CONFIG_H */
