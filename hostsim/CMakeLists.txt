# hostsim — the Box2D host simulator, C++17: loads a world, simulates the robot and its sensors,
# feeds explore-firmware in lockstep over LCM, records the log and the summary.
#
#   hostsim_lib  explore::hostsim_lib: world loading, physics, sensors, lockstep, recorder
#   hostsim      explore::hostsim: the simulator process (src/main.cpp); installed with the
#                world suite (share/explore/worlds)
find_package(box2d 2.4 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)

add_library(hostsim_lib STATIC
  src/faults.cpp src/faults.hpp
  src/rng.cpp src/rng.hpp
  src/run.cpp src/run.hpp
  src/sim.cpp src/sim.hpp
  src/world.cpp src/world.hpp)
add_library(explore::hostsim_lib ALIAS hostsim_lib)
target_include_directories(hostsim_lib PUBLIC src)
target_link_libraries(hostsim_lib
  PUBLIC explore::lcmtypes_cpp box2d::box2d nlohmann_json::nlohmann_json lcm
  PRIVATE explore::warnings)

add_executable(hostsim src/main.cpp)
add_executable(explore::hostsim ALIAS hostsim)
target_link_libraries(hostsim PRIVATE explore::hostsim_lib explore::warnings)

install(TARGETS hostsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY worlds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/explore/worlds
  FILES_MATCHING PATTERN "*.json")
