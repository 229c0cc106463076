# One cmocka executable per core module (STYLE §10).
function(explore_core_test name)
  add_executable(${name} ${ARGN} test_support.c)
  target_link_libraries(${name} PRIVATE explore_core PkgConfig::CMOCKA explore_warnings)
  add_test(NAME ${name} COMMAND ${name})
endfunction()

explore_core_test(test_interval test_interval.c)
explore_core_test(test_trig test_trig.c)
explore_core_test(test_explorer test_explorer.c)
