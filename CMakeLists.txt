# Landmark explorer — Taylor & Kriegman, "Exploration Strategies for Mobile Robots" (ICRA 1993).
#
# Targets (each also under its namespaced alias; link through the alias)
#   explore_core        explore::core          firmware/core: the fixed-memory C99 exploration
#                                              core (host and Cortex-M)
#   explore_lcmtypes_c  explore::lcmtypes_c    C bindings of lcm_types/ (host only); also C++
#                       explore::lcmtypes_cpp  (explore_lcmtypes_cpp), Python
#                                              (build/<preset>/lcm_types/python) and the Java jar
#                                              for lcm-spy (explore_lcmtypes_jar →
#                                              build/<preset>/lcm_types/explore_types.jar)
#   explore-firmware                           firmware/platform/host: the core as an LCM process
#     explore_host_codec, explore_host_telemetry (explore::host_codec, explore::host_telemetry)
#   explore_link        explore::link          firmware/link: the serial link protocol (host and
#                                              Cortex-M; docs/LINK.md)
#   explore_app         explore::app           firmware/app: the controller application on the
#                                              link, over the port hooks of port.h
#   explore-link, explore-controller           firmware/platform/host: the bridge LCM ⇄ serial
#                                              link, and firmware/app on the host's port
#   explore_controller                         firmware/platform/cortex_m: the controller firmware
#                                              explore-controller.elf (cross builds); its target
#                                              tests explore_selftest, explore_fault_test,
#                                              explore_clock_test (tests/target)
#   explore_budget                             the image's memory budgets, printed (cross builds)
#   explore-sizes                              prints sizeof(explorer_t) part by part after every
#                                              host build
#   hostsim             explore::hostsim       the Box2D simulator (host only); its library
#                                              hostsim_lib (explore::hostsim_lib)
#   explore_warnings    explore::warnings      the project's warning flags (INTERFACE)
#   test_*                                     cmocka tests under tests/, registered with CTest
#
# Options (all EXPLORE_*)
#   EXPLORE_WERROR      treat warnings as errors (the ci-* presets)         default OFF
#   EXPLORE_SANITIZE    AddressSanitizer + UndefinedBehaviorSanitizer        default OFF
#   EXPLORE_BUILD_TESTS build and register the tests                         default ON at top level
#   EXPLORE_PYTHON      the Python interpreter of the project's venv         default .venv/bin/python
#   EXPLORE_FUZZ        the libFuzzer targets of tests/fuzz, everything      default OFF
#                       instrumented, ASan + UBSan (clang; tools/fuzz)
#
# LCM (host builds): the lcm CMake package, found through lcm_DIR or CMAKE_PREFIX_PATH, else in
# the lcm wheel of the project's venv (.venv/lib/python3*/site-packages/lib/lcm/cmake).
#
# Install and package: `cmake --install <build> --prefix P` puts the core (libexplore_core.a and
# firmware/core/include), the generated C/C++ LCM type headers and libexplore_lcmtypes_c.a,
# explore-firmware and hostsim under P, and P/lib/cmake/explore/exploreConfig.cmake, so that
# another project does
#   find_package(explore CONFIG REQUIRED)                        # explore::core
#   find_package(explore CONFIG REQUIRED COMPONENTS lcmtypes)   # + explore::lcmtypes_c/_cpp
# (tests/install/consumer is such a project; CTest's install_consumer builds it).
#
# Presets (CMakePresets.json): host, host-asan, host-release, cortex-m4f, cortex-m3, the same with
# warnings as errors as ci-host, ci-host-asan, ci-cortex-m4f, ci-cortex-m3 (tools/test), and the
# test preset unit (host, without the integration and scenario labels).
#   cmake --preset host && cmake --build --preset host && ctest --preset host
cmake_minimum_required(VERSION 3.25)
project(explore VERSION 0.1.0 LANGUAGES C)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(EXPLORE_WERROR "Treat warnings as errors" OFF)
option(EXPLORE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EXPLORE_BUILD_TESTS "Build and register the tests" ${PROJECT_IS_TOP_LEVEL})
set(EXPLORE_PYTHON "${PROJECT_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH "Python of the project venv")
option(EXPLORE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang, ASan + UBSan)" OFF)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Installed programs keep the run path to the libraries they link from outside the build
# (and to the wheel's liblcm: see below).
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)

# Warnings for everything the project compiles (not for generated bindings; see lcm_types/).
add_library(explore_warnings INTERFACE)
add_library(explore::warnings ALIAS explore_warnings)
target_compile_options(explore_warnings INTERFACE
  -Wall -Wextra -Wshadow -Wconversion -Wsign-conversion -Wundef -Wcast-align
  $<$<COMPILE_LANGUAGE:C>:-Wstrict-prototypes -Wmissing-prototypes>
  $<$<BOOL:${EXPLORE_WERROR}>:-Werror>)

if(EXPLORE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(EXPLORE_FUZZ)
  include(tests/fuzz/instrument.cmake)
endif()

if(EXPLORE_BUILD_TESTS)
  enable_testing()
endif()

# Cross builds record each function's stack frame and calls (one .ci file per object) for the
# stack budget below.
if(CMAKE_CROSSCOMPILING)
  add_compile_options(-fcallgraph-info=su)
endif()

set(EXPLORE_CMAKE_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/explore")

add_subdirectory(firmware/core)
if(NOT TARGET explore::core)
  add_library(explore::core ALIAS explore_core)
endif()
# The serial link protocol (docs/LINK.md) and the controller application on it: built for the
# host (explore-link, explore-controller) and for the Cortex-M firmware alike.
add_subdirectory(firmware/link)
add_subdirectory(firmware/app)

# The core's package: the library, its public headers, and explore::core in the export set
# (firmware/core makes the target; its include directories are source paths, which an installed
# package must not carry, so they count for the build tree only).
get_target_property(_core_includes explore_core INTERFACE_INCLUDE_DIRECTORIES)
set(_core_build_includes "")
foreach(_dir IN LISTS _core_includes)
  if(_dir MATCHES "^\\$<")
    list(APPEND _core_build_includes "${_dir}")
  else()
    list(APPEND _core_build_includes "$<BUILD_INTERFACE:${_dir}>")
  endif()
endforeach()
set_target_properties(explore_core PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES "${_core_build_includes}" EXPORT_NAME core)
set_target_properties(explore_warnings PROPERTIES EXPORT_NAME warnings)
install(TARGETS explore_core EXPORT exploreCoreTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# explore_core links explore_warnings privately, so the export names it (it adds nothing to a
# consumer's link line or flags).
install(TARGETS explore_warnings EXPORT exploreCoreTargets)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/firmware/core/include/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(EXPORT exploreCoreTargets NAMESPACE explore:: DESTINATION ${EXPLORE_CMAKE_INSTALL_DIR})

if(CMAKE_CROSSCOMPILING)
  # Cortex-M: the controller firmware (firmware/platform/cortex_m) and its target tests.
  add_subdirectory(firmware/platform/cortex_m)
  # Memory budgets of the firmware image (tools/explore_tools/budget.py): RAM <= 160 KiB of the
  # part's 192, flash <= 256 KiB, worst-case stack over GCC's call graph <= 4 KiB with no
  # recursion, no heap. Printed by every build; the CTest <cpu>_budget fails when one is over.
  if(TARGET explore_controller)
    find_package(Python3 COMPONENTS Interpreter REQUIRED)
    set(_budget ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/explore_tools/budget.py
        --elf $<TARGET_FILE:explore_controller> --ci-dir ${PROJECT_BINARY_DIR}/firmware
        --size ${CMAKE_SIZE} --nm ${CMAKE_NM}
        # the fault handlers report on a reserved stack of their own (startup.c)
        --own-stack cortex_m_fault_report=512)
    if(EXPLORE_CPU STREQUAL "cortex-m4f")
      list(APPEND _budget --fpu)   # exception frames carry the FPU context
    endif()
    add_custom_target(explore_budget ALL
      COMMAND ${_budget} --json ${PROJECT_BINARY_DIR}/budget.json --no-fail
      DEPENDS explore_controller COMMENT "Memory budgets of the controller image (${EXPLORE_CPU})"
      VERBATIM)
    if(EXPLORE_BUILD_TESTS)
      add_test(NAME ${EXPLORE_CPU}_budget COMMAND ${_budget})
    endif()
  endif()
else()
  enable_language(CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)

  # LCM: lcm_DIR or CMAKE_PREFIX_PATH first, then the lcm wheel in the project's venv
  # (tools/bootstrap installs it).
  find_package(lcm 1.5 CONFIG QUIET)
  if(NOT lcm_FOUND)
    file(GLOB _lcm_wheel_dirs "${PROJECT_SOURCE_DIR}/.venv/lib/python3*/site-packages/lib/lcm/cmake")
    find_package(lcm 1.5 CONFIG QUIET HINTS ${_lcm_wheel_dirs})
  endif()
  if(NOT lcm_FOUND)
    message(FATAL_ERROR
      "LCM (>= 1.5, its CMake package lcmConfig.cmake) was not found.\n"
      "Run tools/bootstrap to install the lcm wheel into ${PROJECT_SOURCE_DIR}/.venv, or point "
      "lcm_DIR at a directory holding lcmConfig.cmake (-Dlcm_DIR=...), or put LCM's install "
      "prefix on CMAKE_PREFIX_PATH.")
  endif()
  message(STATUS "LCM ${lcm_VERSION}: ${lcm_DIR}")
  # The wheel's liblcm lives inside the source tree (.venv), which CMake leaves out of the
  # installed run path: name its directory.
  get_target_property(_lcm_so lcm LOCATION)
  get_filename_component(_lcm_libdir "${_lcm_so}" DIRECTORY)
  list(APPEND CMAKE_INSTALL_RPATH "${_lcm_libdir}")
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
  if(EXPLORE_FUZZ)
    add_subdirectory(tests/fuzz)
  endif()
endif()

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/exploreConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/exploreConfig.cmake
  INSTALL_DESTINATION ${EXPLORE_CMAKE_INSTALL_DIR})
# 0.x: a new minor version may break the interface.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/exploreConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/exploreConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/exploreConfigVersion.cmake
  DESTINATION ${EXPLORE_CMAKE_INSTALL_DIR})
