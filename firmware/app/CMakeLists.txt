# firmware/app — the controller firmware's application: the explorer behind the serial link
# (explore/link.h) on the platform hooks of explore/port.h. Platform-independent: the Cortex-M
# firmware (firmware/platform/cortex_m) and a host build link the same library and bring their
# own port.
#
#   include/explore/app.h    app_def_t, app_init, app_poll, app_run
#   include/explore/port.h   the hooks every platform implements
#   src/app.c                the session: HELLO, CONFIG, FRAME → STATUS, CMD; the watchdog
#   src/app_assert.c         explore_assert_fail → port_fault(PORT_FAULT_ASSERT)
add_library(explore_app STATIC src/app.c src/app_assert.c)
add_library(explore::app ALIAS explore_app)
target_include_directories(explore_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(explore_app PUBLIC explore::link explore::core PRIVATE explore::warnings)
# Like the core: freestanding, integer only.
target_compile_options(explore_app PRIVATE -ffreestanding -Wdouble-promotion -Wfloat-equal)

if(CMAKE_CROSSCOMPILING)
  add_custom_command(TARGET explore_app POST_BUILD
    COMMAND ${CMAKE_SIZE} -t $<TARGET_FILE:explore_app>
    COMMENT "arm-none-eabi-size of the application (${EXPLORE_CPU}):" VERBATIM)
endif()
