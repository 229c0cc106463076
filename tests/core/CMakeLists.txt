# One cmocka executable per core module.
#
# explore_core_test(NAME [SMALL] [INTERNAL] sources...) builds NAME from the sources and
# test_support.c against the default core, or with SMALL against the core built with
# test_config.h (small capacities, so that every pool is cheap to fill). INTERNAL also gives it
# the core's private headers (the explorer's parts are tested through explorer_internal.h).
explore_add_core(explore_core_small CONFIG_FILE ${CMAKE_CURRENT_SOURCE_DIR}/test_config.h)

function(explore_core_test name)
  cmake_parse_arguments(arg "SMALL;INTERNAL" "" "" ${ARGN})
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS} test_support.c)
  if(arg_INTERNAL)
    target_link_libraries(${name} PRIVATE explore::core_internal)
  endif()
  if(arg_SMALL)
    target_link_libraries(${name} PRIVATE explore_core_small)
  else()
    target_link_libraries(${name} PRIVATE explore_core)
  endif()
  target_link_libraries(${name} PRIVATE PkgConfig::CMOCKA explore_warnings)
  add_test(NAME ${name} COMMAND ${name})
endfunction()

explore_core_test(test_interval INTERNAL test_interval.c interval_digest.c ref_trig.c)
explore_core_test(test_trig INTERNAL test_trig.c ref_trig.c)
explore_core_test(test_explorer INTERNAL test_explorer.c explorer_script.c)
explore_core_test(test_explorer_perceive INTERNAL test_explorer_perceive.c explorer_script.c)
explore_core_test(test_explorer_travel INTERNAL test_explorer_travel.c explorer_script.c scene.c)
explore_core_test(test_explorer_circuit INTERNAL test_explorer_circuit.c explorer_script.c)
explore_core_test(test_explorer_reactive INTERNAL test_explorer_reactive.c explorer_script.c)
explore_core_test(test_explorer_frontier INTERNAL test_explorer_frontier.c explorer_script.c)
explore_core_test(test_explorer_blind INTERNAL test_explorer_blind.c explorer_script.c)
explore_core_test(test_explorer_control INTERNAL test_explorer_control.c explorer_script.c)
explore_core_test(test_nav INTERNAL test_nav.c explorer_script.c)
explore_core_test(test_frame_rules INTERNAL test_frame_rules.c explorer_script.c)
target_link_libraries(test_frame_rules PRIVATE m) # the true pose is worked out in double precision
explore_core_test(test_scene INTERNAL test_scene.c scene.c)
explore_core_test(test_geom INTERNAL test_geom.c ref_trig.c)
explore_core_test(test_polar_grid INTERNAL test_polar_grid.c)
explore_core_test(test_places INTERNAL test_places.c)
explore_core_test(test_places_small INTERNAL test_places_small.c SMALL)
explore_core_test(test_relmap INTERNAL test_relmap.c ref_trig.c)
explore_core_test(test_relmap_small INTERNAL test_relmap_small.c SMALL)
explore_core_test(test_graph_plan INTERNAL test_graph_plan.c)
explore_core_test(test_graph_plan_small INTERNAL test_graph_plan_small.c SMALL)
explore_core_test(test_place_graph INTERNAL test_place_graph.c ref_trig.c)
explore_core_test(test_place_graph_small INTERNAL test_place_graph_small.c SMALL)
explore_core_test(test_grid_plan INTERNAL test_grid_plan.c)
explore_core_test(test_maps_small INTERNAL test_maps_small.c SMALL)

# The core's rules, checked on its source text (the Cortex-M builds also check the objects).
add_test(NAME core_rules
  COMMAND ${CMAKE_COMMAND} -DCORE_DIR=${PROJECT_SOURCE_DIR}/firmware/core -P ${CMAKE_CURRENT_SOURCE_DIR}/check_core_rules.cmake)
