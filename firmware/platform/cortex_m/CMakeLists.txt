# firmware/platform/cortex_m — the controller firmware on a bare-metal Cortex-M (QEMU's MPS2
# boards: mps2-an386 for the Cortex-M4F, mps2-an385 for the Cortex-M3).
#
#   explore_cortex_m_port   the platform (OBJECT library): startup and fault handlers, SysTick
#                           clock, CMSDK UART, semihosting, the port.h hooks; linked by the
#                           firmware and by the target test images (tests/target)
#   explore_controller      explore-controller.elf: explore::app on the port (main.c)
#   controller.ld           the reference part's memory (1 MiB flash, 192 KiB RAM), 4 KiB stack,
#                           no heap
#
# Every build prints arm-none-eabi-size of the image (its memory budgets: the top-level
# CMakeLists.txt, explore_budget and <cpu>_budget).
string(REPLACE "-" "_" _cpu_macro "EXPLORE_CPU_${EXPLORE_CPU}")
string(TOUPPER "${_cpu_macro}" _cpu_macro)

add_library(explore_cortex_m_port OBJECT startup.c clock.c uart.c semihost.c port_cortex_m.c)
target_include_directories(explore_cortex_m_port PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# port.h only (the app's headers), without linking the app itself.
target_include_directories(explore_cortex_m_port PUBLIC ${PROJECT_SOURCE_DIR}/firmware/app/include)
target_link_libraries(explore_cortex_m_port PRIVATE explore::warnings)
target_compile_options(explore_cortex_m_port PRIVATE -ffreestanding -Wdouble-promotion -Wfloat-equal)

# The link options of every image on this platform: the controller's memory map, no start files
# (startup.c is the start), newlib's stubs for the system calls nothing makes, and a map file.
set(EXPLORE_CONTROLLER_LD ${CMAKE_CURRENT_SOURCE_DIR}/controller.ld CACHE INTERNAL "")
function(explore_cortex_m_image target)
  set_target_properties(${target} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${EXPLORE_CONTROLLER_LD})
  target_link_libraries(${target} PRIVATE explore_cortex_m_port)
  target_link_options(${target} PRIVATE
    -T${EXPLORE_CONTROLLER_LD} -nostartfiles --specs=nosys.specs
    -Wl,-Map=$<TARGET_FILE_DIR:${target}>/$<TARGET_FILE_BASE_NAME:${target}>.map)
endfunction()

add_executable(explore_controller main.c)
set_target_properties(explore_controller PROPERTIES OUTPUT_NAME explore-controller)
target_compile_definitions(explore_controller PRIVATE ${_cpu_macro})
target_link_libraries(explore_controller PRIVATE explore::app explore::warnings)
explore_cortex_m_image(explore_controller)

add_custom_command(TARGET explore_controller POST_BUILD
  COMMAND ${CMAKE_SIZE} $<TARGET_FILE:explore_controller>
  COMMENT "arm-none-eabi-size of the controller firmware (${EXPLORE_CPU}):" VERBATIM)

if(EXPLORE_BUILD_TESTS)
  add_test(NAME ${EXPLORE_CPU}_core_no_soft_float
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM}
      "-DFILES=$<TARGET_FILE:explore_core>$<SEMICOLON>$<TARGET_FILE:explore_link>$<SEMICOLON>$<TARGET_FILE:explore_app>$<SEMICOLON>$<TARGET_FILE:explore_controller>"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_soft_float.cmake)
  # The target tests: the core's self-test, the fault handlers, the clock, and the firmware's
  # link session, each under QEMU (tests/target).
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/target ${CMAKE_BINARY_DIR}/tests/target)
endif()
