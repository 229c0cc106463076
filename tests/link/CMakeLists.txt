# tests/link — cmocka tests of the serial link library (firmware/link, docs/LINK.md): CRC-32,
# COBS, packets and the receiver, every payload (the STATUS from a real explorer, the CONFIG
# accepted by explorer_init).
add_executable(test_link test_link.c)
target_link_libraries(test_link PRIVATE explore::link PkgConfig::CMOCKA explore_warnings)
add_test(NAME test_link COMMAND test_link)

# The library keeps the core's rules (no heap, no floating point, no platform headers), checked
# on its source text by the core's own check.
add_test(NAME link_rules
  COMMAND ${CMAKE_COMMAND} -DCORE_DIR=${PROJECT_SOURCE_DIR}/firmware/link
          -P ${PROJECT_SOURCE_DIR}/tests/core/check_core_rules.cmake)
