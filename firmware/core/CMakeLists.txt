# firmware/core — the exploration core: C99, integer only, no heap, no platform headers.
#
#   include/explore/   the public face: explorer.h (the entry points), explorer_views.h (read-only
#                      views of the world model), frame.h, config.h (+ config_verify.h), status.h
#   src/               the sources and their private headers, bottom layer first:
#                      imath → trig, interval → geom → polar_grid → places, relmap → graph_plan,
#                      place_graph, grid_plan → maps, nav → explorer*
#
# explore_add_core(NAME [CONFIG_FILE file.h]) makes one build of the core; the default one is
# explore_core (alias explore::core), and the tests add one with a small configuration
# (tests/core/test_config.h) so that "full" is cheap to reach. explore::core_internal gives a
# test the private headers as well.
set(EXPLORE_CORE_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "")

set(EXPLORE_CORE_SOURCES
  src/explorer.c
  src/explorer_circuit.c
  src/explorer_control.c
  src/explorer_frontier.c
  src/explorer_memory.c
  src/explorer_perceive.c
  src/explorer_reactive.c
  src/explorer_travel.c
  src/explorer_views.c
  src/geom.c
  src/graph_plan.c
  src/imath.c
  src/grid_plan.c
  src/interval.c
  src/maps.c
  src/nav.c
  src/place_graph.c
  src/places.c
  src/polar_grid.c
  src/relmap.c
  src/status.c
  src/trig.c)
list(TRANSFORM EXPLORE_CORE_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set(EXPLORE_CORE_SOURCES ${EXPLORE_CORE_SOURCES} CACHE INTERNAL "the core's sources")

function(explore_add_core name)
  cmake_parse_arguments(arg "" "CONFIG_FILE" "" ${ARGN})
  add_library(${name} STATIC ${EXPLORE_CORE_SOURCES})
  target_include_directories(${name} PUBLIC ${EXPLORE_CORE_DIR}/include PRIVATE ${EXPLORE_CORE_DIR}/src)
  target_link_libraries(${name} PRIVATE explore_warnings)
  # Freestanding code: no builtins that assume a hosted libc beyond <string.h>.
  target_compile_options(${name} PRIVATE -ffreestanding -Wdouble-promotion -Wfloat-equal)
  if(arg_CONFIG_FILE)
    get_filename_component(_dir ${arg_CONFIG_FILE} DIRECTORY)
    get_filename_component(_file ${arg_CONFIG_FILE} NAME)
    target_include_directories(${name} PUBLIC ${_dir})
    target_compile_definitions(${name} PUBLIC "EXPLORE_CONFIG_FILE=\"${_file}\"")
  endif()
endfunction()

explore_add_core(explore_core)
add_library(explore::core ALIAS explore_core)

# The private headers, for tests that look inside (link it beside a core build).
add_library(explore_core_internal INTERFACE)
target_include_directories(explore_core_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
add_library(explore::core_internal ALIAS explore_core_internal)

if(CMAKE_CROSSCOMPILING)
  # Print the core's footprint on every build (text = code + constants, bss = static state).
  add_custom_command(TARGET explore_core POST_BUILD
    COMMAND ${CMAKE_SIZE} -t $<TARGET_FILE:explore_core>
    COMMENT "arm-none-eabi-size of the core (${EXPLORE_CPU}):"
    VERBATIM)
endif()
