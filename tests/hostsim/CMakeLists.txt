# tests/hostsim — cmocka tests of the simulator library (hostsim/src): world loading, sensors,
# noise bounds. Labelled unit (tests/CMakeLists.txt).
#
# hostsim_test(NAME sources...) builds NAME from the sources, linked with hostsim_lib and cmocka,
# and registers it with CTest. Every such test is told where the world suite is through the
# definition EXPLORE_WORLDS_DIR (a string: the absolute path of hostsim/worlds).
set(EXPLORE_WORLDS_DIR ${PROJECT_SOURCE_DIR}/hostsim/worlds)

function(hostsim_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE explore::hostsim_lib PkgConfig::CMOCKA explore::warnings)
  target_compile_definitions(${name} PRIVATE EXPLORE_WORLDS_DIR="${EXPLORE_WORLDS_DIR}")
  add_test(NAME ${name} COMMAND ${name})
endfunction()

hostsim_test(test_world test_world.cpp)
# The loader's landmark limit is the core's capacity: the test compares it with config.h (the
# header only; hostsim itself includes nothing of the firmware).
target_include_directories(test_world PRIVATE ${PROJECT_SOURCE_DIR}/firmware/core/include)
# The validator over the whole suite, by itself, so a broken world file is named in CTest's output
# (`test_world --validate FILE|DIR...` checks any world the same way).
add_test(NAME hostsim_worlds_valid COMMAND test_world --validate ${EXPLORE_WORLDS_DIR})
hostsim_test(test_sensors test_sensors.cpp)
hostsim_test(test_rng test_rng.cpp)
