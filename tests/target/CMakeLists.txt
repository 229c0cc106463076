# tests/target — tests on the emulated controller (cross builds only; added by
# firmware/platform/cortex_m/CMakeLists.txt). Every image links the platform
# (explore_cortex_m_port) and runs under QEMU, bounded by `timeout`:
#
#   <cpu>_selftest_qemu      the core on the target: a smoke run of the explorer, and the interval
#                            and scene digests, equal to the host's bit for bit (selftest.c)
#   <cpu>_fault_<kind>       each fault handler's report and exit status (fault_test.c)
#   <cpu>_clock_icount       ticks × (10^9 / hz) = instructions under -icount shift=0 (clock_test.c)
#   <cpu>_clock_rate         port_clock_hz() against the host's clock, without -icount
#   <cpu>_link_session       explore-controller.elf over its UART: HELLO, CONFIG, FRAME → STATUS
#                            and CMD, damaged packets counted and refused, the stack's use
#                            (link_session.c; under -icount shift=0)
#   <cpu>_link_watchdog      ... a silent link gets one watchdog stop per period (real time)
#   <cpu>_fault_assert_notice  the assertion hook's TEXT on the link before the fault's exit
#
# Programs for the host (the host digest, the session driver) are built with the host compiler
# in custom commands: a cross build has no host target.
find_program(EXPLORE_QEMU qemu-system-arm REQUIRED)
find_program(EXPLORE_HOST_CC NAMES cc gcc REQUIRED)
set(_tests_core ${PROJECT_SOURCE_DIR}/tests/core)
set(_qemu_args -DQEMU=${EXPLORE_QEMU} -DMACHINE=${EXPLORE_QEMU_MACHINE} -DCPU=${EXPLORE_QEMU_CPU})

# The core's own source list (relative names made absolute), for the host programs.
get_target_property(_core_dir explore_core SOURCE_DIR)
get_target_property(_core_c explore_core SOURCES)
list(FILTER _core_c INCLUDE REGEX "\\.c$")
list(TRANSFORM _core_c PREPEND "${_core_dir}/" REGEX "^[^/]")

# ---- the core's self-test -----------------------------------------------------------------
add_executable(explore_selftest selftest.c ${_tests_core}/interval_digest.c ${_tests_core}/scene.c)
target_include_directories(explore_selftest PRIVATE ${_tests_core})
target_link_libraries(explore_selftest PRIVATE explore::core explore::warnings)
explore_cortex_m_image(explore_selftest)

# The same digest code built for the host, with the host compiler, to compare bit for bit.
set(_digest_host ${CMAKE_CURRENT_BINARY_DIR}/host_interval_digest)
set(_digest_srcs ${_core_c} ${_tests_core}/interval_digest.c ${_tests_core}/scene.c
    ${_tests_core}/digest_main.c)
add_custom_command(OUTPUT ${_digest_host}
  COMMAND ${EXPLORE_HOST_CC} -std=c99 -O2
          "-I$<JOIN:$<TARGET_PROPERTY:explore_core,INCLUDE_DIRECTORIES>,;-I>"
          -I${_tests_core} ${_digest_srcs} -o ${_digest_host}
  DEPENDS ${_digest_srcs}
  COMMENT "Building the host interval digest (host compiler)" VERBATIM COMMAND_EXPAND_LISTS)
add_custom_target(explore_host_digest ALL DEPENDS ${_digest_host})

add_test(NAME ${EXPLORE_CPU}_selftest_qemu
  COMMAND ${CMAKE_COMMAND} ${_qemu_args}
    -DIMAGE=$<TARGET_FILE:explore_selftest> -DHOST_DIGEST=${_digest_host}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_qemu_selftest.cmake)

# ---- the fault handlers ---------------------------------------------------------------------
add_executable(explore_fault_test fault_test.c)
target_link_libraries(explore_fault_test PRIVATE explore::app explore::warnings)
explore_cortex_m_image(explore_fault_test)
# case, exit status, the report's pattern, CFSR bits that must be set, HFSR bits that must be set
set(_fault_cases
  "usage_udf|13|FAULT 13 usage: UsageFault pc=|0x00010000|0"
  "usage_div0|13|FAULT 13 usage: UsageFault pc=|0x02000000|0"
  "bus|12|FAULT 12 bus: BusFault pc=|0x00008200|0"
  "memmanage|11|FAULT 11 memmanage: MemManage pc=|0x00000001|0"
  "hard|10|FAULT 10 hard: HardFault pc=|0|0x40000000"
  "nmi|14|FAULT 14 nmi: NMI pc=|0|0"
  "irq|10|FAULT 10 hard: exception 21 .no handler. pc=|0|0"
  "stack_guard|18|FAULT 18 stack: stack guard overwritten|0|0"
  "stack_overflow|18|FAULT 18 stack: MemManage with the stack pointer outside the stack|0x00000010|0"
  "assert|15|FAULT 15 assert: fault_test.c:[0-9]+: one == 2|0|0")
foreach(_case IN LISTS _fault_cases)
  string(REPLACE "|" ";" _f "${_case}")
  list(GET _f 0 _name)
  list(GET _f 1 _code)
  list(GET _f 2 _pattern)
  list(GET _f 3 _cfsr)
  list(GET _f 4 _hfsr)
  add_test(NAME ${EXPLORE_CPU}_fault_${_name}
    COMMAND ${CMAKE_COMMAND} ${_qemu_args} -DIMAGE=$<TARGET_FILE:explore_fault_test>
      -DCASE=${_name} -DCODE=${_code} "-DPATTERN=${_pattern}" -DCFSR=${_cfsr} -DHFSR=${_hfsr}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fault_test.cmake)
endforeach()

# ---- the clock ------------------------------------------------------------------------------
add_executable(explore_clock_test clock_test.c)
target_link_libraries(explore_clock_test PRIVATE explore::app explore::warnings)
explore_cortex_m_image(explore_clock_test)
add_test(NAME ${EXPLORE_CPU}_clock_icount
  COMMAND ${CMAKE_COMMAND} ${_qemu_args} -DIMAGE=$<TARGET_FILE:explore_clock_test> -DARG=icount
    "-DEXTRA=-icount;shift=0" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_qemu_image.cmake)
add_test(NAME ${EXPLORE_CPU}_clock_rate
  COMMAND ${CMAKE_COMMAND} ${_qemu_args} -DIMAGE=$<TARGET_FILE:explore_clock_test> -DARG=rate
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_qemu_image.cmake)

# ---- the firmware over its UART -------------------------------------------------------------
# link_session: the host side of the session, from the link library's and the core's sources
# (the firmware's own), built with the host compiler.
get_target_property(_link_c explore_link SOURCES)
list(FILTER _link_c INCLUDE REGEX "\\.c$")
get_target_property(_link_dir explore_link SOURCE_DIR)
list(TRANSFORM _link_c PREPEND "${_link_dir}/" REGEX "^[^/]")
set(_link_session ${CMAKE_CURRENT_BINARY_DIR}/link_session)
set(_session_srcs ${CMAKE_CURRENT_SOURCE_DIR}/link_session.c ${_link_c} ${_core_c})
set(_host_warnings -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes)
if(EXPLORE_WERROR)
  list(APPEND _host_warnings -Werror)
endif()
add_custom_command(OUTPUT ${_link_session}
  COMMAND ${EXPLORE_HOST_CC} -std=c99 -O2 ${_host_warnings}
          "-I$<JOIN:$<TARGET_PROPERTY:explore_link,INCLUDE_DIRECTORIES>,;-I>"
          "-I$<JOIN:$<TARGET_PROPERTY:explore_core,INCLUDE_DIRECTORIES>,;-I>"
          ${_session_srcs} -o ${_link_session}
  DEPENDS ${_session_srcs}
  COMMENT "Building the link session driver (host compiler)" VERBATIM COMMAND_EXPAND_LISTS)
add_custom_target(explore_link_session ALL DEPENDS ${_link_session})

if(EXPLORE_CPU STREQUAL "cortex-m4f")
  set(_link_cpu 1) # LINK_CPU_CORTEX_M4F
else()
  set(_link_cpu 2) # LINK_CPU_CORTEX_M3
endif()
set(_session_args --qemu ${EXPLORE_QEMU} --machine ${EXPLORE_QEMU_MACHINE} --cpu ${EXPLORE_QEMU_CPU}
    --expect-cpu ${_link_cpu} --expect-hz 25000000)
add_test(NAME ${EXPLORE_CPU}_link_session
  COMMAND ${_link_session} ${_session_args} --image $<TARGET_FILE:explore_controller> --scenario session
    --icount)
add_test(NAME ${EXPLORE_CPU}_link_watchdog
  COMMAND ${_link_session} ${_session_args} --image $<TARGET_FILE:explore_controller> --scenario watchdog)
# The assertion hook's TEXT on the link, from the fault test image with the application started.
add_test(NAME ${EXPLORE_CPU}_fault_assert_notice
  COMMAND ${_link_session} ${_session_args} --expect-cpu 0 --image $<TARGET_FILE:explore_fault_test>
    --append assert_notice --scenario assert)
set_tests_properties(${EXPLORE_CPU}_link_session ${EXPLORE_CPU}_link_watchdog
  ${EXPLORE_CPU}_fault_assert_notice PROPERTIES TIMEOUT 180)
