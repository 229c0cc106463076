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

# explore-link's bridge (link_bridge.c) against a fake controller running a real explorer behind
# the serial link, with explore-firmware's bridge (lcm_bridge.c, on LCM's in-process memq://) as
# the reference: the same command and status bytes for the same packets; the status through the
# link equals the local one; CMD matching, stops, refusals, the replay's comparison, socket
# addresses.
add_executable(test_link_bridge test_link_bridge.c ${PROJECT_SOURCE_DIR}/firmware/platform/host/lcm_bridge.c)
target_link_libraries(test_link_bridge
  PRIVATE explore_host_link explore_host_device explore_host_intake explore_host_telemetry
          explore_host_codec explore::link explore::core lcm PkgConfig::CMOCKA m explore_warnings)
add_test(NAME test_link_bridge COMMAND test_link_bridge)
