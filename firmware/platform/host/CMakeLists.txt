# firmware/platform/host — the core as an LCM process on a host (docs/DESIGN.md#parts).
#
#   explore_host_codec  frame_codec.c: wire (LCM C bindings) ⇄ core structs, pure; also used by
#                       the cmocka test tests/host/test_frame_codec.c
#   explore_host_telemetry  telemetry.c: explorer_status_t and relation_set_t filled from an
#                       explorer (through link_status_t, as explore-link fills them from a
#                       controller's STATUS), pure; also used by tests/host/test_telemetry.c
#   explore_host_intake intake.c: a sensor-channel packet decoded, checked, counted and, when
#                       refused, answered with a stop; shared by explore-firmware and explore-link
#   explore_host_options  options.c: the explorer's command-line options, shared likewise
#   explore-firmware    main.c + lcm_bridge.c: joins LCM, steps the core, publishes commands
#                       and the telemetry, runs the watchdog

add_library(explore_host_codec STATIC frame_codec.c)
add_library(explore::host_codec ALIAS explore_host_codec)
target_include_directories(explore_host_codec PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(explore_host_codec
  PUBLIC explore::core explore::lcmtypes_c m
  PRIVATE explore::warnings)

add_library(explore_host_telemetry STATIC telemetry.c)
add_library(explore::host_telemetry ALIAS explore_host_telemetry)
target_include_directories(explore_host_telemetry PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(explore_host_telemetry
  PUBLIC explore::host_codec explore::link explore::core explore::lcmtypes_c m
  PRIVATE explore::warnings)

add_library(explore_host_intake STATIC intake.c)
add_library(explore::host_intake ALIAS explore_host_intake)
target_include_directories(explore_host_intake PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(explore_host_intake
  PUBLIC explore::host_telemetry explore::host_codec explore::core explore::lcmtypes_c
  PRIVATE explore::warnings)

add_library(explore_host_options STATIC options.c)
add_library(explore::host_options ALIAS explore_host_options)
target_include_directories(explore_host_options PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(explore_host_options PUBLIC explore::core PRIVATE explore::warnings)

add_executable(explore-firmware main.c lcm_bridge.c)
# The wheel's shared liblcm (lcm-static would need a GLib2::glib target).
target_link_libraries(explore-firmware
  PRIVATE explore::host_intake explore::host_options explore::host_telemetry explore::host_codec
          explore::core lcm m explore::warnings)
install(TARGETS explore-firmware RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

#   explore_host_device link_device.c: the host's end of the serial link (tty, pty, unix and
#                       loopback TCP sockets) and its --device/--baud options, for explore-link
#                       and explore-controller
#   explore_host_link   link_bridge.c (LCM packets ⇄ the serial link's FRAME, CMD, STATUS) and
#                       link_replay.c (a recorded run's frames and commands); also used by
#                       tests/host/test_link_bridge.c
#   explore-link        explore_link_main.c: LCM ⇄ a controller on the serial link (docs/LINK.md),
#                       or --replay of a recorded run into it
#   explore-controller  explore_controller_main.c + port_host.c: the controller firmware
#                       (firmware/app's app_run) on this host, its link a tty, pty or socket
add_library(explore_host_device STATIC link_device.c)
add_library(explore::host_device ALIAS explore_host_device)
target_include_directories(explore_host_device PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(explore_host_device PUBLIC explore::host_options PRIVATE explore::warnings)

add_library(explore_host_link STATIC link_bridge.c link_replay.c)
add_library(explore::host_link ALIAS explore_host_link)
target_include_directories(explore_host_link PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(explore_host_link
  PUBLIC explore::host_intake explore::host_telemetry explore::host_codec explore::link
         explore::core explore::lcmtypes_c lcm
  PRIVATE explore::warnings)

add_executable(explore-link explore_link_main.c)
target_link_libraries(explore-link
  PRIVATE explore::host_link explore::host_device explore::host_options explore::host_intake
          explore::host_telemetry explore::host_codec explore::link explore::core lcm m
          explore::warnings)
install(TARGETS explore-link RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_executable(explore-controller explore_controller_main.c port_host.c)
target_link_libraries(explore-controller
  PRIVATE explore::app explore::host_device explore::host_options explore::link explore::core
          explore::warnings)
install(TARGETS explore-controller RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

#   explore-sizes       prints sizeof(explorer_t) part by part; run after every build
add_executable(explore-sizes sizes.c)
target_link_libraries(explore-sizes PRIVATE explore::core explore::warnings)
add_custom_command(TARGET explore-sizes POST_BUILD COMMAND explore-sizes VERBATIM)
