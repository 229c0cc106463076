# firmware/link — the serial link protocol between the controller and the computer beside it
# (docs/LINK.md): COBS framing, CRC-32, packets with version and sequence number, the streaming
# receiver, and the payloads (FRAME, CMD, STATUS, HELLO, CONFIG) in the core's integer units.
#
#   include/explore/link.h   the library's whole API
#   src/                     crc32.c, cobs.c, wire.c (little-endian fields), packet.c (packets
#                            and the receiver), messages.c (FRAME, CMD, HELLO, CONFIG),
#                            status.c (STATUS, link_status_from_explorer); link_wire.h private
#
# Freestanding C99 like the core (no heap, no floating point, no I/O; <stdint.h> <stddef.h>
# <stdbool.h> <string.h> only), built for the host and for the Cortex-M firmware alike.
add_library(explore_link STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/src/cobs.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/crc32.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/messages.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/packet.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/status.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/wire.c)
add_library(explore::link ALIAS explore_link)
target_include_directories(explore_link
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(explore_link PUBLIC explore::core PRIVATE explore::warnings)
target_compile_options(explore_link PRIVATE -ffreestanding -Wdouble-promotion -Wfloat-equal)

if(CMAKE_CROSSCOMPILING)
  # Print the library's footprint on every build (text = code + the CRC table).
  add_custom_command(TARGET explore_link POST_BUILD
    COMMAND ${CMAKE_SIZE} -t $<TARGET_FILE:explore_link>
    COMMENT "arm-none-eabi-size of the link library (${EXPLORE_CPU}):"
    VERBATIM)
endif()
