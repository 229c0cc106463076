# Install the build EXPLORE_BUILD_DIR into WORK_DIR/prefix, then configure, build and run the
# consumer project CONSUMER_SOURCE_DIR against that prefix only. Prints "install_consumer: ok".
foreach(var EXPLORE_BUILD_DIR CONSUMER_SOURCE_DIR WORK_DIR GENERATOR C_COMPILER EXPECT_VERSION)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_consumer.cmake: ${var} not given")
  endif()
endforeach()

set(prefix "${WORK_DIR}/prefix")
set(build "${WORK_DIR}/build")
file(REMOVE_RECURSE "${WORK_DIR}")

function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install_consumer: ${what} failed (${rc})\n${out}\n${err}")
  endif()
  set(step_output "${out}${err}" PARENT_SCOPE)
endfunction()

set(config_args "")
if(CONFIG)
  set(config_args --config "${CONFIG}")
endif()
step("cmake --install" ${CMAKE_COMMAND} --install "${EXPLORE_BUILD_DIR}" --prefix "${prefix}" ${config_args})

# What the package promises, file by file.
foreach(f
    lib/cmake/explore/exploreConfig.cmake
    lib/cmake/explore/exploreConfigVersion.cmake
    lib/cmake/explore/exploreCoreTargets.cmake
    lib/cmake/explore/exploreLcmTypesTargets.cmake
    include/explore/explorer.h
    include/explore_sensor_frame_t.h
    include/explore/sensor_frame_t.hpp
    bin/explore-firmware
    bin/hostsim)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "install_consumer: ${f} is not installed in ${prefix}")
  endif()
endforeach()
file(GLOB core_lib "${prefix}/lib*/libexplore_core.a")
file(GLOB types_lib "${prefix}/lib*/libexplore_lcmtypes_c.a")
if(NOT core_lib OR NOT types_lib)
  message(FATAL_ERROR "install_consumer: libexplore_core.a or libexplore_lcmtypes_c.a not installed")
endif()

# The installed programs start (their run path finds the wheel's liblcm).
step("installed explore-firmware --help" "${prefix}/bin/explore-firmware" --help)
step("installed hostsim --help" "${prefix}/bin/hostsim" --help)

# The consumer sees the prefix only: no package registry, no path into this source tree.
step("configuring the consumer" ${CMAKE_COMMAND} -S "${CONSUMER_SOURCE_DIR}" -B "${build}"
  -G "${GENERATOR}" "-DCMAKE_C_COMPILER=${C_COMPILER}" "-DCMAKE_C_FLAGS=${C_FLAGS}"
  "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
  -DCMAKE_BUILD_TYPE=Release "-DEXPECT_PREFIX=${prefix}" "-DEXPECT_VERSION=${EXPECT_VERSION}")
step("building the consumer" ${CMAKE_COMMAND} --build "${build}")
step("running the consumer" "${build}/consumer")
if(NOT step_output MATCHES "consumer: explorer_init ok")
  message(FATAL_ERROR "install_consumer: unexpected consumer output:\n${step_output}")
endif()
step("running the types consumer" "${build}/consumer_types")
if(NOT step_output MATCHES "consumer_types: round trip ok")
  message(FATAL_ERROR "install_consumer: unexpected consumer_types output:\n${step_output}")
endif()
message("install_consumer: ok (${prefix})")
