# Whole runs of explore-firmware with hostsim over real LCM in a private namespace.
#   scenario_golden_*   the command stream pinned by its SHA-256 (tests/scenario/golden/)
#   scenario_explore_*  a fast subset of the world suite explored completely and correctly
#   scenario_search_*   search mode finds a present target and reports an absent one
set(_scenario ${PROJECT_SOURCE_DIR}/tools/netns-run -- ${EXPLORE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scenario_test.py)
set(_bins --firmware $<TARGET_FILE:explore-firmware> --hostsim $<TARGET_FILE:hostsim>
          --types-python ${EXPLORE_LCMTYPES_PYTHON_DIR})
set(_worlds ${PROJECT_SOURCE_DIR}/hostsim/worlds)

add_test(NAME scenario_golden_fig5_room_seed1
  COMMAND ${_scenario} golden --world ${_worlds}/fig5_room.json --seed 1 ${_bins})
add_test(NAME scenario_golden_cluttered_seed1
  COMMAND ${_scenario} golden --world ${_worlds}/cluttered.json --seed 1 --planner ${_bins})
foreach(run fig5_room:2 fig3_corridor:1 concave:1)
  string(REPLACE ":" ";" _p ${run})
  list(GET _p 0 _w)
  list(GET _p 1 _s)
  add_test(NAME scenario_explore_${_w}_seed${_s}
    COMMAND ${_scenario} explore --world ${_worlds}/${_w}.json --seed ${_s} ${_bins})
endforeach()
add_test(NAME scenario_search_found
  COMMAND ${_scenario} search --world ${_worlds}/search.json --seed 1 --search 42 --expect found ${_bins})
add_test(NAME scenario_search_absent
  COMMAND ${_scenario} search --world ${_worlds}/search.json --seed 2 --search 99 --expect absent ${_bins})
get_property(_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${_tests} PROPERTIES TIMEOUT 600 LABELS scenario)
