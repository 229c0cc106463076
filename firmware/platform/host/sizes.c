/*
 * sizes.c — explore-sizes: print what one explorer_t costs in RAM at this build's capacities,
 * part by part. The build runs it after linking, so every build shows the budget.
 */
#include <stdio.h>

#include "explore/explorer.h"
#include "explore/explorer_views.h"

static void row(const char *what, size_t bytes)
{
    printf("  %-28s %7zu B  %6.1f KiB\n", what, bytes, (double)bytes / 1024.0);
}

int main(void)
{
    const explorer_memory_t m = explorer_memory();
    printf("explorer_t at %d landmarks, %dx%d cells, %d places, %d edges, %d relations:\n",
           EXPLORE_MAX_LANDMARKS, EXPLORE_GRID_RINGS, EXPLORE_GRID_SECTORS, EXPLORE_MAX_PLACES,
           EXPLORE_MAX_EDGES, EXPLORE_MAX_RELATIONS);
    row("local maps (polar_grid_t)", m.grids);
    row("places (places_t)", m.places);
    row("relational map (relmap_t)", m.relmap);
    row("place graph (place_graph_t)", m.graph);
    row("planner scratch", m.scratch);
    row("explorer state", m.state);
    row("explorer_t (its storage)", m.storage);
    printf("  budget %d B: %s\n", EXPLORE_STATE_BUDGET_BYTES,
           m.state <= (size_t)EXPLORE_STATE_BUDGET_BYTES ? "fits" : "EXCEEDED");
    return m.state <= (size_t)EXPLORE_STATE_BUDGET_BYTES ? 0 : 1;
}
