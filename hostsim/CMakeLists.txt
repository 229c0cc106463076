# hostsim — the Box2D host simulator (DESIGN §1, §3, §5–§7), C++17.
#
#   hostsim_lib  world loading, physics, sensors, lockstep, recorder (every src/*.cpp but main)
#   hostsim      the simulator process (src/main.cpp)
find_package(box2d 2.4 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)

file(GLOB _hostsim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER _hostsim_sources EXCLUDE REGEX "/main\\.cpp$")
if(NOT _hostsim_sources)
  return()
endif()
add_library(hostsim_lib STATIC ${_hostsim_sources})
target_include_directories(hostsim_lib PUBLIC src)
target_link_libraries(hostsim_lib
  PUBLIC explore_lcmtypes_cpp box2d::box2d nlohmann_json::nlohmann_json lcm
  PRIVATE explore_warnings)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
  add_executable(hostsim src/main.cpp)
  target_link_libraries(hostsim PRIVATE hostsim_lib explore_warnings)
endif()
