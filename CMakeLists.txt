# Landmark explorer — Taylor & Kriegman, "Exploration Strategies for Mobile Robots" (ICRA 1993).
#
# Targets
#   explore_core        firmware/core: the fixed-memory C99 exploration core (host and Cortex-M)
#   explore_lcmtypes_c  C bindings of lcm_types/ (host only); also C++ (explore_lcmtypes_cpp),
#                       Python (build/<preset>/lcm_types/python) and the Java jar for lcm-spy
#                       (explore_lcmtypes_jar → build/<preset>/lcm_types/explore_types.jar)
#   explore-firmware    firmware/platform/host: the core as an LCM process
#   explore_m_image     firmware/platform/cortex_m: the core's self-test image for QEMU (cross builds)
#   explore-sizes       prints sizeof(explorer_t) part by part after every host build
#   hostsim             the Box2D simulator (host only); its library hostsim_lib
#   test_*              cmocka tests under tests/, registered with CTest
#
# Options (all EXPLORE_*)
#   EXPLORE_WERROR      treat warnings as errors (on in CI)                 default OFF
#   EXPLORE_SANITIZE    AddressSanitizer + UndefinedBehaviorSanitizer        default OFF
#   EXPLORE_BUILD_TESTS build and register the tests                         default ON
#   EXPLORE_PYTHON      the Python interpreter of the project's venv         default .venv/bin/python
#
# Presets (CMakePresets.json): host, host-asan, host-release, cortex-m4f, cortex-m3.
#   cmake --preset host && cmake --build --preset host && ctest --preset host
cmake_minimum_required(VERSION 3.25)
project(explore VERSION 0.1.0 LANGUAGES C)

option(EXPLORE_WERROR "Treat warnings as errors" OFF)
option(EXPLORE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EXPLORE_BUILD_TESTS "Build and register the tests" ON)
set(EXPLORE_PYTHON "${CMAKE_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH "Python of the project venv")

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Warnings for everything the project compiles (not for generated bindings; see lcm_types/).
add_library(explore_warnings INTERFACE)
target_compile_options(explore_warnings INTERFACE
  -Wall -Wextra -Wshadow -Wconversion -Wsign-conversion -Wundef -Wcast-align
  $<$<COMPILE_LANGUAGE:C>:-Wstrict-prototypes -Wmissing-prototypes>
  $<$<BOOL:${EXPLORE_WERROR}>:-Werror>)

if(EXPLORE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(EXPLORE_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(firmware/core)

if(CMAKE_CROSSCOMPILING)
  # Cortex-M: the core and its self-test image only.
  add_subdirectory(firmware/platform/cortex_m)
else()
  enable_language(CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)

  # LCM comes from the lcm wheel in the project's venv (tools/bootstrap installs it).
  if(NOT lcm_DIR)
    file(GLOB _lcm_dirs "${CMAKE_SOURCE_DIR}/.venv/lib/python3*/site-packages/lib/lcm/cmake")
    list(GET _lcm_dirs 0 _lcm_dir)
    set(lcm_DIR "${_lcm_dir}" CACHE PATH "The lcm wheel's CMake package")
  endif()
  find_package(lcm 1.5 REQUIRED CONFIG)
  include(${LCM_USE_FILE})
  find_package(Java 11 COMPONENTS Development)

  if(EXPLORE_BUILD_TESTS)
    find_package(PkgConfig REQUIRED)
    pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka>=1.1)
  endif()

  add_subdirectory(lcm_types)
  add_subdirectory(firmware/platform/host)
  add_subdirectory(hostsim)
  if(EXPLORE_BUILD_TESTS)
    add_subdirectory(tests)
  endif()
endif()
