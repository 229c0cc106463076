# tests/host — cmocka tests of the host platform layer (firmware/platform/host).
add_executable(test_frame_codec test_frame_codec.c)
target_link_libraries(test_frame_codec PRIVATE explore_host_codec PkgConfig::CMOCKA explore_warnings)
add_test(NAME test_frame_codec COMMAND test_frame_codec)
