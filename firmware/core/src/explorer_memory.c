/*
 * explorer_memory.c — explorer_memory (explorer_views.h): sizes only, so that a tool printing
 * them (explore-sizes) links nothing else of the core.
 */
#include <stddef.h>

#include "explore/explorer_views.h"
#include "explorer_impl.h"

explorer_memory_t explorer_memory(void)
{
    const explorer_impl_t *ex = NULL;
    explorer_memory_t m;
    m.grids = sizeof ex->maps.grid;
    m.places = sizeof ex->maps.places;
    m.relmap = sizeof ex->maps.relmap;
    m.graph = sizeof ex->maps.graph;
    m.scratch = sizeof ex->maps.scratch;
    m.state = sizeof(explorer_impl_t);
    m.storage = sizeof(explorer_t);
    return m;
}
