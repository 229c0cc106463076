# tests/install — the installed package, used the way another project uses it.
#
# install_consumer: `cmake --install` of this build into a fresh prefix, then configures, builds
# and runs tests/install/consumer against that prefix alone (find_package(explore CONFIG
# REQUIRED COMPONENTS lcmtypes), explore::core and explore::lcmtypes_c). Fails on any step: a
# missing file in the install, a broken exportConfig/targets file, a header or library the
# consumer cannot find.
set(_consumer_flags "")
if(EXPLORE_SANITIZE)
  # The installed libraries are instrumented; the consumer links the sanitizer runtimes.
  set(_consumer_flags "-fsanitize=address,undefined")
endif()
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DEXPLORE_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
    -DGENERATOR=${CMAKE_GENERATOR}
    -DC_COMPILER=${CMAKE_C_COMPILER}
    -DC_FLAGS=${_consumer_flags}
    -DEXPECT_VERSION=${PROJECT_VERSION}
    -DCONFIG=$<CONFIG>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 300
  PASS_REGULAR_EXPRESSION "install_consumer: ok")
