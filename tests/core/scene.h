/*
 * scene.h — a deterministic two-landmark room, built through the core's own API in integer
 * arithmetic only, so that the same scene runs on the host (benchmarks, tests) and on the
 * Cortex-M image (the host/target digest).
 *
 * Landmark A (slot 0) at the origin facing +x; landmark B (slot 1) at (5000, 0) mm in A's frame,
 * facing -x. The room spans x in [-1000, 6000], y in [-3500, 3500] mm in A's frame. The robot
 * visits a lattice of poses; from each, 16 range beams to the walls update both grids, vision of
 * both landmarks updates visibility and the relation.
 */
#ifndef EXPLORE_TEST_SCENE_H
#define EXPLORE_TEST_SCENE_H

#include <stdint.h>

#include "explore/explorer.h"

/// Build the scene into ex->maps (ex initialised with explorer_init first). Returns EXPLORE_OK.
explore_status_t scene_build(explorer_t *ex);

/// One beam update of the scene (A's grid, a 4 m beam from (1500, 0)), for benchmarks.
explore_status_t scene_one_beam(explorer_t *ex);

/// FNV-1a over everything the scene left in ex->maps, plus a local and a global plan.
uint32_t scene_digest(explorer_t *ex);

#endif /* EXPLORE_TEST_SCENE_H */
