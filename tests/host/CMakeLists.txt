# tests/host — cmocka tests of the host platform layer (firmware/platform/host).
add_executable(test_frame_codec test_frame_codec.c)
target_link_libraries(test_frame_codec PRIVATE explore_host_codec PkgConfig::CMOCKA explore_warnings)
add_test(NAME test_frame_codec COMMAND test_frame_codec)

# The telemetry messages (explorer_status_t, relation_set_t) filled from a real explorer and
# decoded back with the generated bindings. The fixtures are set inside the explorer, through the
# core's private headers; the telemetry itself reads only the public views.
add_executable(test_telemetry test_telemetry.c)
target_link_libraries(test_telemetry
  PRIVATE explore_host_telemetry explore::core_internal PkgConfig::CMOCKA m explore_warnings)
add_test(NAME test_telemetry COMMAND test_telemetry)
