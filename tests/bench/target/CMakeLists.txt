# step_cost_target: explorer_step over recorded frames on the emulated controller, timed in
# instructions (tests/bench/step_cost.py --target). A project of its own that builds this
# repository as a subproject with the Cortex-M toolchain, so that the image links the platform's
# startup, clock and semihosting (firmware/platform/cortex_m) and the core as the firmware does:
#
#   cmake -S tests/bench/target -B build/step-cost-m4f -G Ninja \
#         --toolchain firmware/cmake/cortex-m4f.cmake -DCMAKE_BUILD_TYPE=MinSizeRel
#   cmake --build build/step-cost-m4f
cmake_minimum_required(VERSION 3.25)
project(explore_step_cost_target C)
get_filename_component(_repo ${CMAKE_CURRENT_SOURCE_DIR}/../../.. ABSOLUTE)
add_subdirectory(${_repo} explore)
if(NOT COMMAND explore_cortex_m_image)
  message(FATAL_ERROR "step_cost_target is a Cortex-M image: configure with a firmware/cmake toolchain file")
endif()
add_executable(step_cost_target ${_repo}/tests/bench/step_cost_target.c)
target_include_directories(step_cost_target PRIVATE ${_repo}/tests/bench)
target_link_libraries(step_cost_target PRIVATE explore::core explore::warnings)
explore_cortex_m_image(step_cost_target)
