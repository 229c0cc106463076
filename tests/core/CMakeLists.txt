# One cmocka executable per core module (STYLE §10).
function(explore_core_test name)
  add_executable(${name} ${ARGN} test_support.c)
  target_link_libraries(${name} PRIVATE explore_core PkgConfig::CMOCKA explore_warnings)
  add_test(NAME ${name} COMMAND ${name})
endfunction()

explore_core_test(test_interval test_interval.c interval_digest.c ref_trig.c)
explore_core_test(test_trig test_trig.c ref_trig.c)
explore_core_test(test_explorer test_explorer.c)

# The core's rules, checked on its source text (the Cortex-M builds also check the objects).
add_test(NAME core_rules
  COMMAND ${CMAKE_COMMAND} -DCORE_DIR=${CMAKE_SOURCE_DIR}/firmware/core -P ${CMAKE_CURRENT_SOURCE_DIR}/check_core_rules.cmake)
