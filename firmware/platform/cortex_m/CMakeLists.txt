# firmware/platform/cortex_m — the core on a bare-metal Cortex-M, run under QEMU (semihosting).
set(_tests_core ${PROJECT_SOURCE_DIR}/tests/core)

add_executable(explore_m_image startup.c semihost.c selftest.c ${_tests_core}/interval_digest.c
  ${_tests_core}/scene.c)
set_target_properties(explore_m_image PROPERTIES SUFFIX ".elf")
target_include_directories(explore_m_image PRIVATE . ${_tests_core})
target_link_libraries(explore_m_image PRIVATE explore::core explore::warnings)
target_link_options(explore_m_image PRIVATE
  -T${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld -nostartfiles --specs=nano.specs --specs=nosys.specs
  -Wl,-Map=$<TARGET_FILE_DIR:explore_m_image>/explore_m_image.map)
set_target_properties(explore_m_image PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld)
add_custom_command(TARGET explore_m_image POST_BUILD
  COMMAND ${CMAKE_SIZE} $<TARGET_FILE:explore_m_image>
  COMMENT "arm-none-eabi-size of the self-test image (${EXPLORE_CPU}):" VERBATIM)

if(EXPLORE_BUILD_TESTS)
  find_program(EXPLORE_QEMU qemu-system-arm REQUIRED)
  find_program(EXPLORE_HOST_CC NAMES cc gcc REQUIRED)

  # The same digest code built for the host, with the host compiler, to compare bit for bit.
  set(_digest_host ${CMAKE_CURRENT_BINARY_DIR}/host_interval_digest)
  # The core's own source list (relative names made absolute) and include directories.
  get_target_property(_core_dir explore_core SOURCE_DIR)
  get_target_property(_core_c explore_core SOURCES)
  list(FILTER _core_c INCLUDE REGEX "\\.c$")
  list(TRANSFORM _core_c PREPEND "${_core_dir}/" REGEX "^[^/]")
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
    COMMAND ${CMAKE_COMMAND}
      -DQEMU=${EXPLORE_QEMU} -DMACHINE=${EXPLORE_QEMU_MACHINE} -DCPU=${EXPLORE_QEMU_CPU}
      -DIMAGE=$<TARGET_FILE:explore_m_image> -DHOST_DIGEST=${_digest_host}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_qemu_selftest.cmake)
  add_test(NAME ${EXPLORE_CPU}_core_no_soft_float
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM}
      -DFILES=$<TARGET_FILE:explore_core>$<SEMICOLON>$<TARGET_FILE:explore_m_image>
      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_soft_float.cmake)
endif()
