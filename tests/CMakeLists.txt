# Tests: cmocka executables per core module, integration tests over real LCM.
add_subdirectory(core)
add_subdirectory(bench)
add_subdirectory(host)
add_subdirectory(integration)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/hostsim/CMakeLists.txt)
  add_subdirectory(hostsim)
endif()
add_subdirectory(scenario)
