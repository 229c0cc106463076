# tests/fuzz — libFuzzer targets under AddressSanitizer and UndefinedBehaviorSanitizer
# (EXPLORE_FUZZ=ON, clang; instrument.cmake instruments the whole build). See README.md;
# tools/fuzz configures, builds and runs them.
#
#   fuzz_explorer_step    explorer_step over frame sequences in the core's units, the explorer's
#                         invariants checked after every step (frame_stream.h is the input)
#   fuzz_lcm_sensor_frame an EXPLORE_SENSOR packet through the host intake (LCM decode,
#                         frame_codec_to_core, frame_codec_peek_seq), the codec's contract checked
#   fuzz_lcm_messages     the other LCM decoders the programs run on the bus's bytes: motion_cmd_t
#                         (C: explore-link's replay; C++: hostsim) and explorer_status_t (C++: hostsim)
#   fuzz_world            hostsim's world loader (parse_world) on JSON text
#   fuzz_link_rx          the link's streaming receiver (link_rx_byte) on a byte stream built of
#                         raw bytes and well-formed packets, every packet's payload decoded
#   fuzz_link_payload     the link's payload decoders, each round-tripped; an accepted CONFIG
#                         and FRAME go to explorer_init and explorer_step
#   fuzz_make_corpus      not a fuzzer: writes the seed corpus from a recorded run (README.md)
#
# With EXPLORE_BUILD_TESTS, CTest (label fuzz) runs every target once over its seed corpus
# (fuzz_<name>_corpus) and over its crashers, the inputs of findings kept in the repository
# (fuzz_<name>_crashers), without fuzzing.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "EXPLORE_FUZZ needs clang++ as the C++ compiler too (-DCMAKE_CXX_COMPILER=clang++).")
endif()

set(_fuzz_dir "${CMAKE_CURRENT_SOURCE_DIR}")
set(EXPLORE_FUZZ_TARGETS "")

# explore_fuzz_target(NAME SOURCES... LIBS libs...): one libFuzzer executable.
function(explore_fuzz_target name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;LIBS")
  add_executable(${name} ${arg_SOURCES})
  target_include_directories(${name} PRIVATE "${_fuzz_dir}")
  target_link_libraries(${name} PRIVATE ${arg_LIBS} explore::warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(EXPLORE_FUZZ_TARGETS ${EXPLORE_FUZZ_TARGETS} ${name} PARENT_SCOPE)
endfunction()

explore_fuzz_target(fuzz_explorer_step
  SOURCES fuzz_explorer_step.c frame_stream.c LIBS explore::core)
explore_fuzz_target(fuzz_lcm_sensor_frame
  SOURCES fuzz_lcm_sensor_frame.c LIBS explore::host_intake explore::host_codec m)
explore_fuzz_target(fuzz_lcm_messages
  SOURCES fuzz_lcm_messages.cpp LIBS explore::lcmtypes_c explore::lcmtypes_cpp)
explore_fuzz_target(fuzz_world
  SOURCES fuzz_world.cpp LIBS explore::hostsim_lib)
explore_fuzz_target(fuzz_link_rx
  SOURCES fuzz_link_rx.c link_check.c LIBS explore::link explore::core)
explore_fuzz_target(fuzz_link_payload
  SOURCES fuzz_link_payload.c link_check.c LIBS explore::link explore::core)

add_executable(fuzz_make_corpus make_corpus.c frame_stream.c)
target_include_directories(fuzz_make_corpus PRIVATE "${_fuzz_dir}")
target_link_libraries(fuzz_make_corpus
  PRIVATE explore::host_codec explore::link explore::core explore::lcmtypes_c lcm m explore::warnings)

add_custom_target(explore_fuzz DEPENDS ${EXPLORE_FUZZ_TARGETS} fuzz_make_corpus)

if(EXPLORE_BUILD_TESTS)
  foreach(_t IN LISTS EXPLORE_FUZZ_TARGETS)
    string(REGEX REPLACE "^fuzz_" "" _name "${_t}")
    add_test(NAME ${_t}_corpus
      COMMAND ${_t} -runs=0 "${_fuzz_dir}/corpus/${_name}")
    file(GLOB _crashers "${_fuzz_dir}/crashers/${_name}/*")
    if(_crashers)
      add_test(NAME ${_t}_crashers COMMAND ${_t} ${_crashers})
    endif()
  endforeach()
  set_property(DIRECTORY PROPERTY LABELS fuzz)
endif()
