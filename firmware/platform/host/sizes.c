/*
 * sizes.c — explore-sizes: print what one explorer_t costs in RAM at this build's capacities,
 * part by part. The build runs it after linking, so every build shows the budget.
 */
#include <stdio.h>

#include "explore/explorer.h"

static void row(const char *what, size_t bytes)
{
    printf("  %-28s %7zu B  %6.1f KiB\n", what, bytes, (double)bytes / 1024.0);
}

int main(void)
{
    const explorer_t *ex = NULL;
    printf("explorer_t at %d landmarks, %dx%d cells, %d places, %d edges, %d relations:\n",
           EXPLORE_MAX_LANDMARKS, EXPLORE_GRID_RINGS, EXPLORE_GRID_SECTORS, EXPLORE_MAX_PLACES,
           EXPLORE_MAX_EDGES, EXPLORE_MAX_RELATIONS);
    row("local maps (polar_grid_t)", sizeof ex->maps.grid);
    row("places (places_t)", sizeof ex->maps.places);
    row("relational map (relmap_t)", sizeof ex->maps.relmap);
    row("place graph (place_graph_t)", sizeof ex->maps.graph);
    row("planner scratch", sizeof ex->maps.scratch);
    row("explorer_t", sizeof(explorer_t));
    printf("  budget %d B: %s\n", EXPLORE_STATE_BUDGET_BYTES,
           sizeof(explorer_t) <= EXPLORE_STATE_BUDGET_BYTES ? "fits" : "EXCEEDED");
    return sizeof(explorer_t) <= EXPLORE_STATE_BUDGET_BYTES ? 0 : 1;
}
