/*
 * test_config.h — small capacities for the core's tests, so that every pool is cheap to fill.
 * Read by config.h through EXPLORE_CONFIG_FILE (see tests/core/CMakeLists.txt).
 */
#ifndef EXPLORE_TEST_CONFIG_H
#define EXPLORE_TEST_CONFIG_H
#define EXPLORE_MAX_LANDMARKS 4
#define EXPLORE_MAX_LANDMARK_ID 99
#define EXPLORE_MAX_OBSERVATIONS 4
#define EXPLORE_MAX_RANGE_BEAMS 8
#define EXPLORE_GRID_RINGS 6
#define EXPLORE_GRID_SECTORS 16
#define EXPLORE_MAX_PLACES_PER_LANDMARK 2
#define EXPLORE_MAX_PLACES 5
#define EXPLORE_MAX_EDGES 6
#define EXPLORE_MAX_RELATIONS 4
#define EXPLORE_MAX_PLAN_STEPS 4
#define EXPLORE_MAX_WAYPOINTS 8
#endif
