# A project outside the explorer that uses its installed package (tests/install: install_consumer).
#   consumer        a static explorer_t set up with explorer_default_def + explorer_init
#   consumer_types  a sensor frame encoded and decoded with the generated C LCM bindings
cmake_minimum_required(VERSION 3.25)
project(explore_consumer LANGUAGES C)

find_package(explore 0.1 CONFIG REQUIRED COMPONENTS core lcmtypes)

# The package must be the installed one, of the version just built.
if(DEFINED EXPECT_PREFIX)
  cmake_path(IS_PREFIX EXPECT_PREFIX "${explore_DIR}" NORMALIZE _inside)
  if(NOT _inside)
    message(FATAL_ERROR "explore found at ${explore_DIR}, not under ${EXPECT_PREFIX}")
  endif()
endif()
if(DEFINED EXPECT_VERSION AND NOT explore_VERSION VERSION_EQUAL EXPECT_VERSION)
  message(FATAL_ERROR "explore ${explore_VERSION} found, ${EXPECT_VERSION} expected")
endif()

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)

add_executable(consumer main.c)
target_link_libraries(consumer PRIVATE explore::core)

add_executable(consumer_types types.c)
target_link_libraries(consumer_types PRIVATE explore::lcmtypes_c)
